//! The pairs the passes evaluate reach a margin beyond the support and are kept from step to
//! step (`passes::Pairs`): the pairs in the margin add exact zeros, so the results are those of
//! pairs filtered to the support every step, bit for bit. The K2000 beam at 25 mm (half model with
//! its mirror ghosts, rebar with the average velocity and the bars' hourglass springs, DPPC
//! concrete, impactor contact, erosion) is stepped with no margin (the pairs selected again at
//! every step), with the default margin and with a margin of the whole skin, and every state
//! value is compared; the default margin must also have kept its pairs over most steps, else the
//! test would compare the same selection three times.

use rcsph_exchange::{ParticleSet, Scene};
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

/// Every state array after `steps` steps with the pairs' margin at `margin` of the skin (None:
/// the default), as bits, and how many times the pairs were selected.
fn run(set: &ParticleSet, margin: Option<f64>, steps: u64) -> (Vec<u64>, u64) {
    let mut s = Solver::new(set, set.scene.clone()).unwrap();
    if let Some(m) = margin {
        s.set_pair_margin(m);
    }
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
    bits.push(s.neighbour_pairs());
    (bits, s.pair_selections())
}

fn margins_change_nothing(sets: &[&str], steps: u64) {
    let set = k2000(sets);
    let (exact, every) = run(&set, Some(0.0), steps);
    let (default, kept) = run(&set, None, steps);
    let (wide, _) = run(&set, Some(1.0), steps);
    println!(
        "{sets:?}: {} values after {steps} steps; selections: {every} without a margin, {kept} \
         with the default",
        exact.len()
    );
    // The force evaluation before the first step selects too.
    assert!(every >= steps, "{every} selections in {steps} steps");
    assert!(kept <= steps / 4, "{kept} selections in {steps} steps");
    for (name, other) in [("default", &default), ("whole skin", &wide)] {
        let differ = exact.iter().zip(other).filter(|(a, b)| a != b).count();
        assert_eq!(differ, 0, "{differ} values differ with the {name} margin");
    }
}

#[test]
fn the_pairs_in_the_margin_change_no_result() {
    margins_change_nothing(&[], 300);
}

// The artificial stress adds the kernel value to pass 2 (off in the scenes' defaults).
#[test]
fn the_pairs_in_the_margin_change_no_result_with_artificial_stress() {
    margins_change_nothing(&["model.artificial_stress=true"], 150);
}
