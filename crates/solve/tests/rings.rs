//! B2: colliding rubber rings (Gray, Monaghan and Swift 2001), in plane strain between two z
//! symmetry planes. Total momentum is conserved to round-off and no particle is torn off.
//!
//! Through the SPH sums (`body_interaction = "kernel"`, the default) the rings are bonded where
//! they meet: at dx = 1 mm with the artificial stress they slow from 237.9 to about 76 m/s by
//! 1.4e-4 s and then move on together instead of separating. With contact between bodies
//! (`"contact"`, docs/model.md 17) they rebound. docs/verification.md has the numbers.

mod common;
use common::*;
use rcsph_solve::neighbours::Neighbours;
use rcsph_solve::run::Solver;

const U: f64 = 237.9;

/// How a run is set up: the artificial stress, the corrected gradient, and whether the two rings
/// meet by contact between bodies instead of sharing the SPH sums.
#[derive(Clone, Copy, Debug)]
struct Setup {
    artificial: bool,
    corrected: bool,
    contact: bool,
    /// `model.plane_strain = "z"`: nothing moves along z (docs/model.md 18).
    plane_strain: bool,
}

fn scene_text(dx: f64, s: Setup) -> String {
    let Setup {
        artificial,
        corrected,
        contact,
        plane_strain,
    } = s;
    let interaction = if contact { "contact" } else { "kernel" };
    let plane_strain = if plane_strain {
        "plane_strain = \"z\""
    } else {
        ""
    };
    // The 3-layer slab between its mirror planes grows out of plane until particles leave it,
    // and then the planes stop conserving the in-plane momentum (the ignored
    // `rings_to_8e_4_s_without_plane_strain`). In the volume form (docs/model.md 20) that
    // happens before 6.2e-4 s (in-plane momentum error 2.1e-3 there); the contact runs without
    // plane strain keep the density form that their numbers were taken with, and the plane
    // strain runs, where nothing leaves the slab, take the default volume form.
    let form = if contact && plane_strain.is_empty() {
        "stress_form = \"density\""
    } else {
        ""
    };
    format!(
        r#"
[model]
average_velocity = false
body_interaction = "{interaction}"
artificial_stress = {artificial}
{plane_strain}
[numerics]
kernel_correction = {corrected}
{form}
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
[[bodies]]
material = "rubber"
shape = {{ type = "ring", centre = [-0.041, 0.0, {c}], inner_radius = 0.03, outer_radius = 0.04, thickness = {w} }}
[[bodies]]
material = "rubber"
shape = {{ type = "ring", centre = [0.041, 0.0, {c}], inner_radius = 0.03, outer_radius = 0.04, thickness = {w} }}
"#,
        w = 3.0 * dx,
        c = 1.5 * dx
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
    /// Worst |energy_error| over the run.
    energy: f64,
    /// Smallest distance between a particle of one ring and one of the other at the end, over dx.
    gap: f64,
}

/// Runs to `end`; with `trace` prints the left ring's velocity every 2e-5 s.
fn run(dx: f64, setup: Setup, end: f64, trace: bool) -> Outcome {
    let sc = scene(&scene_text(dx, setup));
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
    let left_velocity = |s: &Solver| {
        let (mut m, mut mv) = (0.0, 0.0);
        for i in (0..n).filter(|&i| left[i]) {
            m += s.state.mass[i];
            mv += s.state.mass[i] * s.state.vel[i][0];
        }
        mv / m
    };
    let (mut worst, mut energy, mut next_trace): (f64, f64, f64) = (0.0, 0.0, 0.0);
    while s.clock.time < end {
        s.step();
        let r = s.row();
        energy = energy.max(r.energy_error.abs());
        if trace && s.clock.time >= next_trace {
            let front = |want_left: bool, sign: f64| {
                (0..n)
                    .filter(|&i| left[i] == want_left)
                    .map(|i| sign * s.state.pos[i][0])
                    .fold(f64::NEG_INFINITY, f64::max)
                    * sign
            };
            eprintln!(
                "  t {:.2e} s: left ring {:+.1} m/s, fronts {:+.2} / {:+.2} mm, energy error {:.1e}",
                s.clock.time,
                left_velocity(&s),
                1e3 * front(true, 1.0),
                1e3 * front(false, -1.0),
                r.energy_error
            );
            next_trace += 2e-5;
        }
        let scale: f64 = (0..n)
            .map(|i| s.state.mass[i] * s.state.vel[i].iter().map(|v| v * v).sum::<f64>().sqrt())
            .sum();
        let p = (r.momentum[0].powi(2) + r.momentum[1].powi(2)).sqrt();
        worst = worst.max(p / scale);
        assert!(r.energy_error.is_finite());
    }
    // The rings' slab is bounded by symmetry planes across z, whose ghosts push in z without
    // a reaction: the solver keeps no z balance here (summary.json leaves it out).
    assert!(s.momentum_residual_z().is_none());
    let (mut m, mut mx) = (0.0, [0.0; 2]);
    for i in (0..n).filter(|&i| left[i]) {
        m += s.state.mass[i];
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
    let mut gap = f64::INFINITY;
    for i in (0..n).filter(|&i| left[i]) {
        for j in (0..n).filter(|&j| !left[j]) {
            let d: f64 = (0..3)
                .map(|k| (s.state.pos[i][k] - s.state.pos[j][k]).powi(2))
                .sum();
            gap = gap.min(d);
        }
    }
    let gap = gap.sqrt() / dx;
    let out_of_plane = s.state.vel.iter().map(|v| v[2].abs()).fold(0.0, f64::max) / U;
    Outcome {
        momentum: worst,
        out_of_plane,
        left_velocity: left_velocity(&s),
        isolated,
        spread,
        particles: n,
        energy,
        gap,
    }
}

const KERNEL_AS: Setup = Setup {
    artificial: true,
    corrected: false,
    contact: false,
    plane_strain: false,
};

const CONTACT_AS: Setup = Setup {
    artificial: true,
    corrected: false,
    contact: true,
    plane_strain: false,
};

const CONTACT_AS_PLANE_STRAIN: Setup = Setup {
    plane_strain: true,
    ..CONTACT_AS
};

fn report(label: &str, o: &Outcome) {
    eprintln!(
        "B2 {label}: {} particles, in-plane momentum error {:e}, max |v_z|/U {:.1e}, left ring velocity {:+.1} m/s (started +{U}), isolated {}, spread {:.3}, worst energy error {:.2e}, gap {:.3} dx",
        o.particles, o.momentum, o.out_of_plane, o.left_velocity, o.isolated, o.spread, o.energy, o.gap
    );
}

/// With contact between bodies (docs/model.md 17) the rings are not bonded where they meet:
/// they flatten, and the left ring comes back at more than a tenth of its impact speed, with
/// momentum to round-off and the energy balance within 1 %. dx = 2 mm (five particles through
/// the wall), so the rebound takes 6.2e-4 s; the ignored test below shows the 1 mm rings
/// separating.
#[test]
fn rings_rebound_when_they_meet_by_contact() {
    let o = run(0.002, CONTACT_AS, 6.2e-4, false);
    report("dx 2 mm, contact, artificial stress, to 6.2e-4 s", &o);
    assert!(o.momentum < 1e-12, "momentum {}", o.momentum);
    assert!(
        o.left_velocity < -0.1 * U,
        "the left ring rebounds: {} m/s",
        o.left_velocity
    );
    assert_eq!(o.isolated, 0, "no particle torn off");
    assert!(o.energy < 0.01, "energy error {}", o.energy);
}

/// With plane strain across the slab (docs/model.md 18) nothing can leave it, so the 2 mm
/// rings run on to 8e-4 s (they part at about 7.5e-4 s and bump again as their shapes ring)
/// with momentum to round-off, where without it the out-of-plane growth costs 4e-3 (the ignored
/// `rings_to_8e_4_s_without_plane_strain`).
#[test]
fn plane_strain_rings_part_and_keep_momentum_to_round_off() {
    let o = run(0.002, CONTACT_AS_PLANE_STRAIN, 8e-4, false);
    report(
        "dx 2 mm, contact, artificial stress, plane strain, to 8e-4 s",
        &o,
    );
    assert_eq!(o.out_of_plane, 0.0, "nothing moves along z");
    assert!(o.momentum < 1e-12, "momentum {}", o.momentum);
    assert!(o.left_velocity < -0.1 * U, "rebound: {}", o.left_velocity);
    assert_eq!(o.isolated, 0, "no particle torn off");
    assert!(o.energy < 0.01, "energy error {}", o.energy);
}

#[test]
#[ignore = "B2 with contact to 8e-4 s without plane strain, for docs/verification.md (about 5 minutes)"]
fn rings_to_8e_4_s_without_plane_strain() {
    // What plane strain removes: the out-of-plane growth of the 3-layer slab, until particles
    // leave it and the mirror planes stop conserving the in-plane momentum.
    for dx in [0.002, 0.001] {
        let o = run(dx, CONTACT_AS, 8e-4, false);
        report(
            &format!("dx {dx}, contact, artificial stress, to 8e-4 s"),
            &o,
        );
        assert!(o.left_velocity < -0.1 * U, "rebound: {}", o.left_velocity);
    }
}

#[test]
#[ignore = "B2 at dx = 1 mm with contact between bodies, for docs/verification.md (about 8 minutes)"]
fn rings_separate_at_1_mm_with_contact() {
    let o = run(0.001, CONTACT_AS, 3.6e-4, true);
    report("dx 1 mm, contact, artificial stress, to 3.6e-4 s", &o);
    assert!(o.momentum < 1e-12, "momentum {}", o.momentum);
    assert!(o.left_velocity < -0.1 * U, "rebound: {}", o.left_velocity);
    assert!(o.gap > 1.0, "the rings have separated: gap {} dx", o.gap);
    // Plane strain (docs/model.md 18): the same rings run on to 8e-4 s with nothing leaving
    // the slab.
    let o = run(0.001, CONTACT_AS_PLANE_STRAIN, 8e-4, false);
    report(
        "dx 1 mm, contact, artificial stress, plane strain, to 8e-4 s",
        &o,
    );
    assert!(o.momentum < 1e-12, "momentum {}", o.momentum);
    assert!(o.gap > 1.0, "the rings have separated: gap {} dx", o.gap);
    // Without the artificial stress, meeting by contact: the tensile instability alone.
    let no_as = Setup {
        artificial: false,
        ..CONTACT_AS
    };
    let o = run(0.001, no_as, 3.6e-4, true);
    report("dx 1 mm, contact, no artificial stress, to 3.6e-4 s", &o);
    assert!(o.momentum < 1e-12, "momentum {}", o.momentum);
    // The same coarse run as the CI test, with the bodies bonded instead: for comparison.
    let o = run(0.002, KERNEL_AS, 6.2e-4, true);
    report(
        "dx 2 mm, kernel (bonded), artificial stress, to 6.2e-4 s",
        &o,
    );
    assert!(o.momentum < 1e-12, "momentum {}", o.momentum);
}

#[test]
fn rings_conserve_momentum_and_stay_whole() {
    let o = run(0.001, KERNEL_AS, 5e-5, false);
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
        let setup = Setup {
            artificial,
            corrected,
            contact: false,
            plane_strain: false,
        };
        let o = run(dx, setup, 2e-4, false);
        eprintln!(
            "B2 dx {dx}, artificial stress {artificial}, corrected {corrected}: {} particles, in-plane momentum error {:e}, max |v_z|/U {:.1e}, left ring velocity {:.1} m/s, isolated {}, spread {:.3}",
            o.particles, o.momentum, o.out_of_plane, o.left_velocity, o.isolated, o.spread
        );
        assert!(o.momentum < 1e-12);
    }
}
