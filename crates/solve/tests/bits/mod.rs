//! For the tests that compare two ways of computing the same step bit for bit (`lanes.rs`,
//! `pairs.rs`): the K2000 beam at 25 mm built by rcsph-prep from the bundled scene, a solver
//! with one knob set and stepped, and every state array of a solver as bits.

use rcsph_exchange::{ParticleSet, Scene};
use rcsph_solve::run::Solver;
use std::path::Path;

/// The K2000 half model at dx = 25 mm with `sets` added to the bundled scene.
pub fn k2000(sets: &[&str]) -> ParticleSet {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../workflows/k2000-4.4.toml");
    let mut all = vec!["numerics.dx=0.025".to_string()];
    all.extend(sets.iter().map(|s| s.to_string()));
    let scene = Scene::from_file(&path, &all).unwrap_or_else(|e| panic!("{e}"));
    rcsph_prep::prepare(&scene, &path.display().to_string())
        .unwrap_or_else(|e| panic!("{e}"))
        .set
}

/// A solver of `set`, set up by `knob` (the passes' code, the pairs' margin) and stepped `steps`
/// times.
pub fn stepped(set: &ParticleSet, knob: impl FnOnce(&mut Solver), steps: u64) -> Solver {
    let mut s = Solver::new(set, set.scene.clone()).unwrap();
    knob(&mut s);
    for _ in 0..steps {
        s.step();
    }
    s
}

/// Positions, velocities, accelerations, average velocities, stresses, strains, densities,
/// smoothing lengths, material history and flags of every particle, the time and the energy
/// error, as bits; the solver must not have gone unstable.
pub fn state_bits(s: &Solver) -> Vec<u64> {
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

/// How many values of two states differ; the states must be of one set (equal lengths), so that
/// no value goes uncompared.
pub fn differing(a: &[u64], b: &[u64]) -> usize {
    assert_eq!(a.len(), b.len(), "states of different sets");
    a.iter().zip(b).filter(|(x, y)| x != y).count()
}
