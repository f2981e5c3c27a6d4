//! B2: colliding rubber rings (Gray, Monaghan and Swift 2001), in plane strain between two z
//! symmetry planes. Total momentum is conserved to round-off and no particle is torn off.
//!
//! Known wrong (docs/verification.md): the issue expects the rings to rebound; at dx = 1 mm with
//! the artificial stress they slow from 237.9 to about 76 m/s by 1.4e-4 s and then move on
//! together instead of separating. The `#[ignore]`d study reports both switches.

mod common;
use common::*;
use rcsph_solve::neighbours::Neighbours;
use rcsph_solve::run::Solver;

const U: f64 = 237.9;

fn scene_text(dx: f64, artificial: bool, corrected: bool) -> String {
    format!(
        r#"
[model]
average_velocity = false
artificial_stress = {artificial}
[numerics]
kernel_correction = {corrected}
dx = {dx}
end_time = 1.0
gravity = [0.0, 0.0, 0.0]
[materials.rubber]
model = "elastic"
density = 1.0
youngs_modulus = 1.0e7
poisson_ratio = 0.3975
[[symmetry_planes]]
axis = "z"
at = 0.0
keep = "positive"
[[symmetry_planes]]
axis = "z"
at = {w}
keep = "negative"
"#,
        w = 3.0 * dx
    )
}

struct Outcome {
    /// In-plane |sum m v| / sum m |v| at worst over the run. (The z planes are mirror walls, so
    /// they may exchange z momentum.)
    momentum: f64,
    /// Largest out-of-plane speed at the end over U: zero by symmetry, grows from round-off.
    out_of_plane: f64,
    /// Centre-of-mass x velocity of the left ring at the end (it started at +U).
    left_velocity: f64,
    /// Particles with no other particle within 1.5 dx at the end.
    isolated: usize,
    /// Largest distance of a left-ring particle from its ring's centre of mass, over the outer
    /// radius.
    spread: f64,
    particles: usize,
}

fn run(dx: f64, artificial: bool, corrected: bool, end: f64) -> Outcome {
    let sc = scene(&scene_text(dx, artificial, corrected));
    let ring = |cx: f64| {
        lattice([cx - 0.04, -0.04, 0.0], [cx + 0.04, 0.04, 3.0 * dx], dx)
            .into_iter()
            .filter(move |p| {
                let r = ((p[0] - cx).powi(2) + p[1].powi(2)).sqrt();
                (0.03..=0.04).contains(&r)
            })
            .collect::<Vec<_>>()
    };
    let set = particle_set(
        sc.clone(),
        vec![
            Part::new(ring(-0.041), "rubber").velocity(|_| [U, 0.0, 0.0]),
            Part::new(ring(0.041), "rubber").velocity(|_| [-U, 0.0, 0.0]),
        ],
    );
    let n = set.len();
    let mut s = Solver::new(&set, sc).unwrap();
    let left: Vec<bool> = (0..n).map(|i| s.state.pos0[i][0] < 0.0).collect();
    let mut worst: f64 = 0.0;
    while s.clock.time < end {
        s.step();
        let r = s.row();
        let scale: f64 = (0..n)
            .map(|i| s.state.mass[i] * s.state.vel[i].iter().map(|v| v * v).sum::<f64>().sqrt())
            .sum();
        let p = (r.momentum[0].powi(2) + r.momentum[1].powi(2)).sqrt();
        worst = worst.max(p / scale);
        assert!(r.energy_error.is_finite());
    }
    let (mut m, mut mv, mut mx) = (0.0, 0.0, [0.0; 2]);
    for i in (0..n).filter(|&i| left[i]) {
        m += s.state.mass[i];
        mv += s.state.mass[i] * s.state.vel[i][0];
        mx[0] += s.state.mass[i] * s.state.pos[i][0];
        mx[1] += s.state.mass[i] * s.state.pos[i][1];
    }
    let c = [mx[0] / m, mx[1] / m];
    let spread = (0..n)
        .filter(|&i| left[i])
        .map(|i| ((s.state.pos[i][0] - c[0]).powi(2) + (s.state.pos[i][1] - c[1]).powi(2)).sqrt())
        .fold(0.0, f64::max)
        / 0.04;
    let mut nb = Neighbours::default();
    nb.build(&s.state.pos, &vec![0.75 * dx; n], n, 0.0);
    let isolated = (0..n).filter(|&i| nb.of(i).is_empty()).count();
    let out_of_plane = s.state.vel.iter().map(|v| v[2].abs()).fold(0.0, f64::max) / U;
    Outcome {
        momentum: worst,
        out_of_plane,
        left_velocity: mv / m,
        isolated,
        spread,
        particles: n,
    }
}

#[test]
fn rings_conserve_momentum_and_stay_whole() {
    let o = run(0.001, true, false, 5e-5);
    eprintln!(
        "B2 dx 1 mm, artificial stress: {} particles, in-plane momentum error {:e}, max |v_z|/U {:.1e}, left ring velocity {:.1} m/s (started +{U}), isolated {}, spread {:.3}",
        o.particles, o.momentum, o.out_of_plane, o.left_velocity, o.isolated, o.spread
    );
    assert!(o.momentum < 1e-12, "momentum {}", o.momentum);
    assert!(
        o.left_velocity < 0.8 * U,
        "the rings have met and slowed each other: {}",
        o.left_velocity
    );
    assert_eq!(o.isolated, 0, "no particle torn off");
    assert!(
        o.spread < 1.25,
        "the ring keeps its shape: spread {}",
        o.spread
    );
}

#[test]
#[ignore = "the tensile instability without artificial stress, for docs/verification.md"]
fn rings_without_artificial_stress() {
    // The last row: the corrected kernel gradient (docs/model.md 15) with the artificial stress.
    for (dx, artificial, corrected) in [
        (0.001, false, false),
        (0.001, true, false),
        (0.001, true, true),
    ] {
        let o = run(dx, artificial, corrected, 2e-4);
        eprintln!(
            "B2 dx {dx}, artificial stress {artificial}, corrected {corrected}: {} particles, in-plane momentum error {:e}, max |v_z|/U {:.1e}, left ring velocity {:.1} m/s, isolated {}, spread {:.3}",
            o.particles, o.momentum, o.out_of_plane, o.left_velocity, o.isolated, o.spread
        );
        assert!(o.momentum < 1e-12);
    }
}
