//! Erosion (METHOD.md section 6): an eroded particle keeps its mass and momentum, carries no
//! stress, has its smoothing length halved, keeps the density it eroded with (docs/model.md 16),
//! and still takes part in contact.

mod common;
use common::*;
use rcsph_solve::run::Solver;
use rcsph_solve::state::flag;

const SCENE: &str = r#"
[model]
average_velocity = false
erosion = true
erosion_strain = "total"
erosion_limit = 2e-4
[numerics]
dx = 0.01
gravity = [0.0, 0.0, 0.0]
viscosity_alpha = 0.0
viscosity_beta = 0.0
[materials.block]
model = "elastic"
density = 2350.0
youngs_modulus = 20.5e9
poisson_ratio = 0.17
[impactor]
mass = 10.0
velocity = 20.0
shape = "flat"
size = [0.04, 0.04]
position = [0.0, 0.0, 0.05]
"#;

#[test]
fn eroded_particles_keep_mass_and_momentum_and_lose_stress() {
    let sc = scene(SCENE);
    let set = particle_set(
        sc.clone(),
        vec![Part::new(
            lattice([-0.05, -0.05, 0.0], [0.05, 0.05, 0.05], 0.01),
            "block",
        )],
    );
    let mass0 = set.total_mass();
    let mut s = Solver::new(&set, sc).unwrap();
    let p0 = s.row().impactor_momentum_z;
    let h0 = s.state.h[0];
    // The density each particle had when it eroded, which it keeps from then on.
    let mut frozen: Vec<Option<f64>> = vec![None; s.state.len()];
    while s.clock.time < 1e-4 {
        s.step();
        for (i, f) in frozen.iter_mut().enumerate() {
            let rho = s.state.rho[i];
            match *f {
                Some(r) => assert_eq!(rho, r, "eroded particle {i} changed its density"),
                None if s.state.flags[i] & flag::ERODED != 0 => *f = Some(rho),
                None => {}
            }
        }
        let r = s.row();
        let total = r.momentum[2] + r.impactor_momentum_z;
        assert!(
            (total - p0).abs() <= 1e-12 * p0.abs(),
            "momentum {total} vs {p0}"
        );
    }
    let st = &s.state;
    let eroded: Vec<usize> = (0..st.len())
        .filter(|&i| st.flags[i] & flag::ERODED != 0)
        .collect();
    assert!(
        !eroded.is_empty() && eroded.len() < st.len(),
        "{} of {} eroded",
        eroded.len(),
        st.len()
    );
    assert_eq!(s.row().eroded, eroded.len());
    for &i in &eroded {
        assert_eq!(st.stress[i], [0.0; 6]);
        assert_eq!(st.h[i], 0.5 * h0);
    }
    assert_eq!(st.mass.iter().sum::<f64>(), mass0);
    // The struck face erodes first and is still pushed by the impactor: the impactor has slowed.
    assert!(s.row().impactor_vel > -20.0);
}
