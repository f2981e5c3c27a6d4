//! The AVX2 neighbour passes (`passes::lanes`), in either build (16 or, with AVX-512VL, 32
//! vector registers), give the scalar passes' results bit for bit: the
//! K2000 beam at 25 mm (half model with its mirror ghosts, rebar with the average
//! velocity and the bars' hourglass springs, DPPC concrete, impactor contact, erosion) stepped
//! with either code, in each stress form, and with the artificial stress at its exponent 4 and at
//! 3 (the lanes' `powf` path), has the same positions, velocities, stresses, densities and
//! material history in every bit. On a CPU without AVX2 (or AVX-512VL) those runs are scalar and
//! the test checks only determinism.

use rcsph_exchange::{ParticleSet, Scene};
use rcsph_solve::passes::Code;
use rcsph_solve::run::Solver;
use std::path::Path;

fn k2000(sets: &[&str]) -> ParticleSet {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../workflows/k2000-4.4.toml");
    let mut all = vec!["numerics.dx=0.025".to_string()];
    all.extend(sets.iter().map(|s| s.to_string()));
    let scene = Scene::from_file(&path, &all).unwrap_or_else(|e| panic!("{e}"));
    rcsph_prep::prepare(&scene, &path.display().to_string())
        .unwrap_or_else(|e| panic!("{e}"))
        .set
}

/// Every state array of a solver after `steps` steps with `code`, as bits.
fn state_bits(set: &ParticleSet, code: Code, steps: u64) -> Vec<u64> {
    let mut s = Solver::new(set, set.scene.clone()).unwrap();
    s.set_pass_code(code);
    for _ in 0..steps {
        s.step();
    }
    assert!(s.instability().is_none(), "{:?}", s.instability());
    let st = &s.state;
    let mut bits = Vec::new();
    for v in [&st.pos, &st.vel, &st.acc, &st.xsph] {
        bits.extend(v.iter().flatten().map(|x| x.to_bits()));
    }
    for v in [&st.stress, &st.strain] {
        bits.extend(v.iter().flatten().map(|x| x.to_bits()));
    }
    for v in [&st.rho, &st.h, &st.history] {
        bits.extend(v.iter().map(|x| x.to_bits()));
    }
    bits.extend(st.flags.iter().map(|&f| f as u64));
    bits.push(s.clock.time.to_bits());
    bits.push(s.energy.error().to_bits());
    bits
}

/// Each lanes code against the scalar passes (a code the CPU lacks runs the scalar passes).
fn same_bits(sets: &[&str], steps: u64) {
    let set = k2000(sets);
    let scalar = state_bits(&set, Code::Scalar, steps);
    for code in [Code::Avx2, Code::Avx512Vl] {
        let lanes = state_bits(&set, code, steps);
        assert_eq!(scalar.len(), lanes.len());
        let differ = scalar.iter().zip(&lanes).filter(|(a, b)| a != b).count();
        println!(
            "{sets:?}: {} values after {steps} steps, {differ} differ ({} against scalar)",
            scalar.len(),
            code.ran(false, false)
        );
        assert_eq!(differ, 0, "{code:?}");
    }
}

#[test]
fn lanes_match_the_scalar_passes_bit_for_bit_in_the_volume_form() {
    same_bits(&[], 300);
}

#[test]
fn lanes_match_the_scalar_passes_bit_for_bit_in_the_density_form() {
    same_bits(&["numerics.stress_form=\"density\""], 150);
}

// The scenes' defaults leave the artificial stress off (the bars' springs instead), so the two
// tests below switch it on: without it they would step the same passes as the first test.
#[test]
fn lanes_match_the_scalar_passes_bit_for_bit_with_artificial_stress() {
    same_bits(&["model.artificial_stress=true"], 150);
}

#[test]
fn lanes_match_the_scalar_passes_bit_for_bit_with_artificial_stress_exponent_3() {
    same_bits(
        &[
            "model.artificial_stress=true",
            "model.artificial_stress_n=3.0",
        ],
        150,
    );
}
