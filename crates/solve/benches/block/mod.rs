//! The elastic block the throughput benches step (`elastic_block`, `scaling`): `edge`^3
//! particles 10 mm apart at eta = 1.3, elastic concrete, no gravity, no average velocity, with a
//! smooth velocity field so that every term of the passes (the viscosity included) is active.

use crate::common::*;
use rcsph_exchange::{ParticleSet, Scene};

const SCENE: &str = r#"
[model]
average_velocity = false
[numerics]
dx = 0.01
eta = 1.3
gravity = [0.0, 0.0, 0.0]
[materials.concrete]
model = "elastic"
density = 2350.0
youngs_modulus = 20.5e9
poisson_ratio = 0.17
"#;

/// The block's scene and particles, the stresses in `form` (`numerics.stress_form`).
pub fn block(edge: usize, form: &str) -> (Scene, ParticleSet) {
    let dx = 0.01;
    let side = edge as f64 * dx;
    let text = SCENE.replace(
        "[numerics]\n",
        &format!("[numerics]\nstress_form = \"{form}\"\n"),
    );
    let sc = scene(&text);
    let set = particle_set(
        sc.clone(),
        vec![
            Part::new(lattice([0.0; 3], [side, side, side], dx), "concrete").velocity(move |p| {
                let s = |x: f64| (std::f64::consts::PI * x / side).sin();
                [0.5 * s(p[1]), -0.5 * s(p[2]), 0.5 * s(p[0])]
            }),
        ],
    );
    (sc, set)
}
