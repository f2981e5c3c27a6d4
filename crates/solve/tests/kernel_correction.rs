//! The corrected kernel gradient (`numerics.kernel_correction`, docs/model.md section 15): on a
//! free block with a linear velocity field, every particle's strain increment of the first step
//! is `sym(G) dt` to round-off, corners, edges and faces included, and a rigid rotation strains
//! nothing; the plain gradient of METHOD.md misses a third of the surface particles' strain rate
//! and reads a rotation as shear there.

mod common;
use common::*;
use rcsph_solve::run::Solver;

fn scene_text(corrected: bool) -> String {
    format!(
        r#"
[model]
average_velocity = false
[numerics]
dx = 0.01
end_time = 1e-3
gravity = [0.0, 0.0, 0.0]
# No viscosity: its forces at the start would bend the field before the first strain update.
viscosity_alpha = 0.0
viscosity_beta = 0.0
kernel_correction = {corrected}
[materials.block]
model = "elastic"
density = 2350.0
youngs_modulus = 20.5e9
poisson_ratio = 0.17
"#
    )
}

/// Largest deviation of the first step's strain increment from `sym(g) dt`, over all particles,
/// relative to the largest component of `sym(g) dt` (or of `g dt` for a pure rotation).
fn worst_strain_error(g: [[f64; 3]; 3], corrected: bool) -> f64 {
    let sc = scene(&scene_text(corrected));
    let pts = lattice([0.0, 0.0, 0.0], [0.07, 0.06, 0.05], 0.01);
    let field =
        move |p: &[f64; 3]| [0, 1, 2].map(|r| g[r][0] * p[0] + g[r][1] * p[1] + g[r][2] * p[2]);
    let set = particle_set(sc.clone(), vec![Part::new(pts, "block").velocity(field)]);
    let mut s = Solver::new(&set, sc).unwrap();
    s.step();
    let dt = s.clock.time;
    // [xx, yy, zz, xy, yz, zx] of sym(g) dt.
    let exact = [
        g[0][0],
        g[1][1],
        g[2][2],
        0.5 * (g[0][1] + g[1][0]),
        0.5 * (g[1][2] + g[2][1]),
        0.5 * (g[2][0] + g[0][2]),
    ]
    .map(|x| x * dt);
    let scale = g.iter().flatten().fold(0.0f64, |a, &b| a.max(b.abs())) * dt;
    let mut worst: f64 = 0.0;
    for e in &s.state.strain {
        for k in 0..6 {
            worst = worst.max((e[k] - exact[k]).abs() / scale);
        }
    }
    worst
}

#[test]
fn linear_fields_are_exact_at_free_surfaces() {
    // A general gradient (stretch, shear and spin) and a rigid rotation about an oblique axis.
    let general = [[1.0, 0.3, -0.2], [-0.5, -0.7, 0.4], [0.25, 0.6, 0.9]];
    let rotation = [[0.0, -0.3, 0.8], [0.3, 0.0, -0.5], [-0.8, 0.5, 0.0]];
    for (name, g) in [("general", general), ("rotation", rotation)] {
        let plain = worst_strain_error(g, false);
        let corrected = worst_strain_error(g, true);
        eprintln!("{name}: worst strain error plain {plain:.3e}, corrected {corrected:.3e}");
        // The positions move by v dt within the step, so the field the second half sees is
        // G (I + G dt)^-1: exact to about |G| dt = 1e-6 relative.
        assert!(corrected < 1e-5, "{name}: corrected {corrected}");
        assert!(
            plain > 0.1,
            "{name}: the plain gradient should miss at the surface ({plain})"
        );
    }
}
