//! The AVX2 neighbour passes (`passes::lanes`), in either build (16 or, with AVX-512VL, 32
//! vector registers), give the scalar passes' results bit for bit: the
//! K2000 beam at 25 mm (half model with its mirror ghosts, rebar with the average
//! velocity and the bars' hourglass springs, DPPC concrete, impactor contact, erosion) stepped
//! with either code, in each stress form, and with the artificial stress at its exponent 4 and at
//! 3 (the lanes' `powf` path), has the same positions, velocities, stresses, densities and
//! material history in every bit. On a CPU without AVX2 (or AVX-512VL) those runs are scalar and
//! the test checks only determinism.

mod bits;

use bits::{differing, k2000, state_bits, stepped};
use rcsph_exchange::ParticleSet;
use rcsph_solve::passes::Code;

/// The state after `steps` steps with `code`, as bits.
fn run(set: &ParticleSet, code: Code, steps: u64) -> Vec<u64> {
    state_bits(&stepped(set, |s| s.set_pass_code(code), steps))
}

/// Each lanes code against the scalar passes (a code the CPU lacks runs the scalar passes).
fn same_bits(sets: &[&str], steps: u64) {
    let set = k2000(sets);
    let scalar = run(&set, Code::Scalar, steps);
    for code in [Code::Avx2, Code::Avx512Vl] {
        let lanes = run(&set, code, steps);
        let differ = differing(&scalar, &lanes);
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
