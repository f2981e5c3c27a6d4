//! Rigid flat impactor on an elastic block, no viscosity, no gravity (issue 3 verification):
//! total energy is conserved within 1% and the impactor's momentum loss is the block's gain to
//! round-off; with the plain kernel gradient and with the corrected one (docs/model.md 15).

mod common;
use common::*;
use rcsph_solve::run::Solver;

const SCENE: &str = r#"
[model]
average_velocity = false
[numerics]
dx = 0.01
end_time = 2e-4
viscosity_alpha = 0.0
viscosity_beta = 0.0
gravity = [0.0, 0.0, 0.0]
[materials.block]
model = "elastic"
density = 2350.0
youngs_modulus = 20.5e9
poisson_ratio = 0.17
[impactor]
mass = 10.0
velocity = 5.0
shape = "flat"
size = [0.06, 0.06]
position = [0.0, 0.0, 0.05]
"#;

#[test]
fn energy_and_momentum_exchange() {
    exchange(false);
}

#[test]
fn energy_and_momentum_exchange_with_the_corrected_gradient() {
    exchange(true);
}

fn exchange(corrected: bool) {
    let text = SCENE.replace(
        "[numerics]\n",
        &format!("[numerics]\nkernel_correction = {corrected}\n"),
    );
    let scene = scene(&text);
    let set = particle_set(
        scene.clone(),
        vec![Part::new(
            lattice([-0.05, -0.05, 0.0], [0.05, 0.05, 0.05], 0.01),
            "block",
        )],
    );
    let mut s = Solver::new(&set, scene).unwrap();
    let p0 = s.row().impactor_momentum_z;
    assert!((p0 + 50.0).abs() < 1e-12);
    let mut max_err: f64 = 0.0;
    let mut max_force: f64 = 0.0;
    while s.clock.time < 2e-4 {
        s.step();
        let r = s.row();
        max_err = max_err.max(r.energy_error);
        max_force = max_force.max(r.impact_force);
        let total = r.momentum[2] + r.impactor_momentum_z;
        assert!(
            (total - p0).abs() <= 1e-12 * p0.abs(),
            "step {}: momentum {total} vs {p0}",
            r.step
        );
        // The block moves only along z overall: x and y momentum stay zero to round-off.
        assert!(r.momentum[0].abs() < 1e-12 * p0.abs() && r.momentum[1].abs() < 1e-12 * p0.abs());
    }
    // The solver's own z balance (summary.json's momentum_residual_z_n_s): no supports and no
    // gravity here, so it is the momentum's conservation again, to round-off.
    let (res, scale) = s.momentum_residual_z().expect("no clamps: a balance");
    assert!(
        res.abs() <= 1e-12 * scale,
        "z momentum residual {res} of {scale}"
    );
    let r = s.row();
    eprintln!("corrected {corrected}: steps {}, max energy error {max_err:e}, impactor v {} m/s, block p_z {}, peak force {max_force} N", r.step, r.impactor_vel, r.momentum[2]);
    assert!(
        max_force > 0.0 && r.momentum[2] < -1.0,
        "the impactor pushed the block"
    );
    assert!(max_err < 0.01, "energy error {max_err}");
}
