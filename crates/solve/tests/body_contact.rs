//! Contact between bodies of particles (`model.body_interaction`, docs/model.md 17): two equal
//! elastic bars, laterally confined by four symmetry planes (1-D strain), meet head-on at
//! +-v0. By 1-D wave theory the compression wave runs to the free ends, returns as a release
//! and arrives at the interface after `2 L / c_P`, when the bars part with their velocities
//! exactly reversed. Meeting by contact they do; through the SPH sums (the default) the
//! interface is bonded and holds them together.

mod common;
use common::*;
use rcsph_solve::run::Solver;

const L: f64 = 0.1;
const V0: f64 = 1.0;

fn scene_text(interaction: &str, dx: f64, alpha: f64) -> String {
    let w = 3.0 * dx;
    let planes = channel_planes(w);
    format!(
        r#"
[model]
average_velocity = false
body_interaction = "{interaction}"
[numerics]
dx = {dx}
viscosity_alpha = {alpha}
viscosity_beta = {alpha}
end_time = 1.0
gravity = [0.0, 0.0, 0.0]
[materials.bar]
model = "elastic"
density = 2350.0
youngs_modulus = 20.5e9
poisson_ratio = 0.17
[[bodies]]
material = "bar"
shape = {{ type = "box", min = [-{L}, 0.0, 0.0], max = [0.0, {w}, {w}] }}
[[bodies]]
material = "bar"
shape = {{ type = "box", min = [0.0, 0.0, 0.0], max = [{L}, {w}, {w}] }}
{planes}"#
    )
}

struct Outcome {
    /// Left bar's centre-of-mass velocity over v0 at the end (it started at +1).
    left: f64,
    /// Gap between the bars' facing particles at the end, over dx (1 = just touching).
    gap: f64,
    /// Worst |x momentum| over sum m |v| during the run.
    momentum: f64,
    /// Worst |energy_error|.
    energy: f64,
}

/// The two bars of `scene_text`, the left one at +v0, the right one at -v0.
fn bars(sc: &rcsph_exchange::Scene, dx: f64) -> rcsph_exchange::ParticleSet {
    let w = 3.0 * dx;
    particle_set(
        sc.clone(),
        vec![
            Part::new(lattice([-L, 0.0, 0.0], [0.0, w, w], dx), "bar").velocity(|_| [V0, 0.0, 0.0]),
            Part::new(lattice([0.0, 0.0, 0.0], [L, w, w], dx), "bar").velocity(|_| [-V0, 0.0, 0.0]),
        ],
    )
}

/// Runs to `periods` times the contact time `2 L / c_P`.
fn run(interaction: &str, dx: f64, alpha: f64, periods: f64) -> Outcome {
    let sc = scene(&scene_text(interaction, dx, alpha));
    let set = bars(&sc, dx);
    let n = set.len();
    let mut s = Solver::new(&set, sc).unwrap();
    let left: Vec<bool> = (0..n).map(|i| s.state.pos0[i][0] < 0.0).collect();
    let (e, nu, rho): (f64, f64, f64) = (20.5e9, 0.17, 2350.0);
    let c_p = (e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu) * rho)).sqrt();
    let end = periods * 2.0 * L / c_p;
    let (mut momentum, mut energy): (f64, f64) = (0.0, 0.0);
    while s.clock.time < end {
        s.step();
        let r = s.row();
        let scale: f64 = (0..n)
            .map(|i| s.state.mass[i] * s.state.vel[i][0].abs())
            .sum();
        momentum = momentum.max(r.momentum[0].abs() / scale);
        energy = energy.max(r.energy_error.abs());
    }
    let (mut m, mut mv) = (0.0, 0.0);
    let (mut front_left, mut front_right) = (f64::NEG_INFINITY, f64::INFINITY);
    for (i, &is_left) in left.iter().enumerate() {
        if is_left {
            m += s.state.mass[i];
            mv += s.state.mass[i] * s.state.vel[i][0];
            front_left = front_left.max(s.state.pos[i][0]);
        } else {
            front_right = front_right.min(s.state.pos[i][0]);
        }
    }
    Outcome {
        left: mv / m / V0,
        gap: (front_right - front_left) / dx,
        momentum,
        energy,
    }
}

fn report(label: &str, o: &Outcome) {
    eprintln!(
        "{label}: left bar {:+.4} v0, gap {:.3} dx, momentum {:.1e}, energy error {:.2e}",
        o.left, o.gap, o.momentum, o.energy
    );
}

/// Without viscosity (so no energy leaves the bars): restitution 1 by 1-D theory; what is
/// missing stays as the lattice's ringing. After they part the bars fly free, so the velocity
/// at 3 contact times is the one at 1.5.
#[test]
fn bars_meeting_by_contact_part_with_their_velocities_reversed() {
    let o = run("contact", 0.005, 0.0, 1.5);
    report("contact, dx 5 mm, no viscosity, 1.5 x 2L/c", &o);
    assert!(o.momentum < 1e-12, "momentum {}", o.momentum);
    assert!(o.energy < 0.01, "energy error {}", o.energy);
    assert!(
        o.left < -0.97 && o.left > -1.0 - o.energy,
        "restitution 1 within 3 %: {}",
        -o.left
    );
    assert!(o.gap > 1.0, "the bars have parted: gap {} dx", o.gap);
    let later = run("contact", 0.005, 0.0, 3.0);
    report("contact, dx 5 mm, no viscosity, 3 x 2L/c", &later);
    assert!(
        (later.left - o.left).abs() < 1e-3,
        "free flight after parting"
    );
    assert!(later.gap > o.gap);
}

/// Through the SPH sums the interface is bonded: when the release wave arrives the bars do
/// not part, and half a contact time later the left bar has not come back.
#[test]
fn bars_sharing_the_sph_sums_stay_bonded() {
    let o = run("kernel", 0.005, 0.0, 1.5);
    report("kernel, dx 5 mm, no viscosity, 1.5 x 2L/c", &o);
    assert!(o.momentum < 1e-12, "momentum {}", o.momentum);
    assert!(o.left.abs() < 0.1, "held at the interface: {}", o.left);
    assert!(
        (o.gap - 1.0).abs() < 1e-3,
        "the facing rows have not parted: {}",
        o.gap
    );
}

/// With the default viscosity (alpha = beta = 1) the compression front is smeared and some
/// energy dissipated, so the restitution falls short of 1; the shortfall shrinks as dx does.
#[test]
fn restitution_with_viscosity_converges_to_one() {
    let e: Vec<f64> = [0.005, 0.0025, 0.00125]
        .iter()
        .map(|&dx| {
            let o = run("contact", dx, 1.0, 1.5);
            report(&format!("contact, dx {dx}, viscosity 1, 1.5 x 2L/c"), &o);
            assert!(o.momentum < 1e-12 && o.energy < 0.01);
            -o.left
        })
        .collect();
    assert!(e[0] < e[1] && e[1] < e[2] && e[2] < 1.0, "{e:?}");
    assert!(1.0 - e[2] < 0.6 * (1.0 - e[0]), "{e:?}");
}

/// Contact between bodies keeps the determinism of the rest: 1 and 2 threads, and a restart
/// from a checkpoint (encoded and decoded as on disk) half way, give the same state bit for bit.
#[test]
fn contact_between_bodies_is_deterministic_and_restarts_exactly() {
    use rcsph_exchange::codec::{decode, encode, FileKind};
    let dx = 0.005;
    let sc = scene(&scene_text("contact", dx, 1.0));
    let set = bars(&sc, dx);
    let steps = 60;
    let on = |threads: usize, f: &(dyn Fn() -> Solver + Sync)| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(f)
    };
    let straight = || {
        let mut s = Solver::new(&set, sc.clone()).unwrap();
        for _ in 0..steps {
            s.step();
        }
        s
    };
    let a = on(1, &straight);
    let b = on(2, &straight);
    assert_eq!(a.state, b.state, "1 and 2 threads differ");
    let restarted = on(2, &|| {
        let mut s = Solver::new(&set, sc.clone()).unwrap();
        for _ in 0..steps / 2 {
            s.step();
        }
        let bytes = encode(FileKind::Checkpoint, &s.checkpoint()).unwrap();
        let ck = decode(FileKind::Checkpoint, &bytes, std::path::Path::new("ck.bin")).unwrap();
        let mut s = Solver::from_checkpoint(ck, sc.clone()).unwrap();
        for _ in 0..steps / 2 {
            s.step();
        }
        s
    });
    assert_eq!(a.state, restarted.state, "restart differs");
    // Mid-contact: behind the compression front the particles have stopped.
    let moved = a.state.vel.iter().any(|v| v[0].abs() < 0.5 * V0);
    assert!(moved);
}

/// An impactor made of particles: with no rigid impactor and contact between bodies,
/// `impact_force_n` is the downward contact force of the other bodies on the beam, so its
/// impulse (the leapfrog's trapezoid over the steps) is the momentum the box loses, to
/// round-off.
#[test]
fn a_box_of_particles_reports_its_impact_force_on_the_beam() {
    let dx = 0.02;
    let sc = scene(&format!(
        r#"
[model]
average_velocity = false
body_interaction = "contact"
[numerics]
dx = {dx}
end_time = 1.0
gravity = [0.0, 0.0, 0.0]
[materials.c]
model = "elastic"
density = 2350.0
youngs_modulus = 20.5e9
poisson_ratio = 0.17
[materials.s]
model = "elastic"
density = 7850.0
youngs_modulus = 206e9
poisson_ratio = 0.3
[beam]
length = 0.4
span = 0.3
width = 0.08
depth = 0.08
material = "c"
[[bodies]]
material = "s"
shape = {{ type = "box", min = [-0.04, -0.04, 0.08], max = [0.04, 0.04, 0.16] }}
"#
    ));
    let set = particle_set(
        sc.clone(),
        vec![
            Part::new(lattice([-0.2, -0.04, 0.0], [0.2, 0.04, 0.08], dx), "c"),
            Part::new(lattice([-0.04, -0.04, 0.08], [0.04, 0.04, 0.16], dx), "s")
                .velocity(|_| [0.0, 0.0, -2.0]),
        ],
    );
    let n = set.len();
    let mut s = Solver::new(&set, sc).unwrap();
    let is_box: Vec<bool> = (0..n).map(|i| s.state.pos0[i][2] > 0.08).collect();
    let box_pz = |s: &Solver| -> f64 {
        (0..n)
            .filter(|&i| is_box[i])
            .map(|i| s.state.mass[i] * s.state.vel[i][2])
            .sum()
    };
    let p0 = box_pz(&s);
    let (mut impulse, mut f_prev, mut peak) = (0.0, s.row().impact_force, 0.0f64);
    for _ in 0..150 {
        s.step();
        let r = s.row();
        impulse += 0.5 * r.dt * (f_prev + r.impact_force);
        f_prev = r.impact_force;
        peak = peak.max(r.impact_force);
    }
    let lost = box_pz(&s) - p0;
    eprintln!(
        "box of particles: peak impact force {peak:.4e} N, impulse {impulse:.6e} N s, box momentum gained {lost:.6e} N s"
    );
    assert!(peak > 0.0 && impulse > 0.1 * p0.abs(), "the box has struck");
    assert!(
        (impulse - lost).abs() < 1e-9 * p0.abs(),
        "impulse {impulse} against momentum {lost}"
    );
}
