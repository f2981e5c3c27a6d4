//! Erosion (METHOD.md section 6): an eroded particle keeps its mass and momentum, carries no
//! stress, has its smoothing length halved, keeps the density it eroded with (docs/model.md 16),
//! and still takes part in contact.

mod common;
use common::*;
use rcsph_exchange::Tag;
use rcsph_solve::run::Solver;
use rcsph_solve::state::flag;

/// The elastic block of the erosion scenes at dx = 10 mm, without viscosity or gravity, after
/// the scene's `[model]` table and its own `[numerics]` lines.
fn block_scene(model: &str, numerics: &str, rest: &str) -> rcsph_exchange::Scene {
    scene(&format!(
        r#"
[model]
average_velocity = false
erosion = true
{model}
[numerics]
dx = 0.01
gravity = [0.0, 0.0, 0.0]
viscosity_alpha = 0.0
viscosity_beta = 0.0
{numerics}
[materials.block]
model = "elastic"
density = 2350.0
youngs_modulus = 20.5e9
poisson_ratio = 0.17
{rest}"#
    ))
}

#[test]
fn eroded_particles_keep_mass_and_momentum_and_lose_stress() {
    let sc = block_scene(
        "erosion_strain = \"total\"\nerosion_limit = 2e-4",
        "",
        "[impactor]\nmass = 10.0\nvelocity = 20.0\nshape = \"flat\"\nsize = [0.04, 0.04]\nposition = [0.0, 0.0, 0.05]",
    );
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

/// A particle whose density falls below a fifth of its material's (docs/model.md 19) is torn
/// off: treated as eroded, also with erosion off. A cluster thrown apart (`v = k x`) loses its
/// neighbours; continuity then takes an interior particle's density down to about `m W(0)`,
/// 0.15 of the material's at eta 1.3 (and a particle beside a bar, whose average velocity moves
/// it off the continuity's velocities, through zero: the S800 run of docs/validation.md). Every
/// density stays above the limit, the torn-off particles keep theirs and lose their stress, mass
/// and momentum are kept, and the run completes.
#[test]
fn torn_off_particles_become_debris_before_their_density_fails() {
    let sc = scene(
        r#"
[model]
average_velocity = false
erosion = false
[numerics]
dx = 0.01
cfl = 0.05
gravity = [0.0, 0.0, 0.0]
# The rule guards the density form's continuity equation, which is additive and can take a
# density through zero; the volume form's is multiplicative (docs/model.md 20).
stress_form = "density"
[materials.soft]
model = "elastic"
density = 2000.0
youngs_modulus = 2.0e4
poisson_ratio = 0.2
"#,
    );
    let k = 1000.0;
    let set = particle_set(
        sc.clone(),
        vec![Part::new(lattice([-0.025; 3], [0.025; 3], 0.01), "soft")
            .velocity(move |p| p.map(|x| k * x))],
    );
    let mut s = Solver::new(&set, sc).unwrap();
    let (h0, rho0) = (s.state.h[0], 2000.0);
    let p_scale: f64 = (0..s.state.len())
        .map(|i| s.state.mass[i] * s.state.vel[i][0].abs())
        .sum();
    let mut frozen: Vec<Option<f64>> = vec![None; s.state.len()];
    // Until the spacing has grown threefold: every pair has left its support.
    while s.clock.time < 2.0 / k {
        s.step();
        assert_eq!(s.instability(), None, "at step {}", s.clock.step);
        let st = &s.state;
        for (i, f) in frozen.iter_mut().enumerate() {
            assert!(
                st.rho[i] >= 0.2 * rho0,
                "particle {i}: density {}",
                st.rho[i]
            );
            match *f {
                Some(r) => assert_eq!(st.rho[i], r, "torn-off particle {i} changed its density"),
                None if st.flags[i] & flag::ERODED != 0 => *f = Some(st.rho[i]),
                None => {}
            }
        }
        let r = s.row();
        for c in 0..3 {
            assert!(
                r.momentum[c].abs() <= 1e-12 * p_scale,
                "momentum {:?}",
                r.momentum
            );
        }
    }
    let st = &s.state;
    let torn: Vec<usize> = (0..st.len())
        .filter(|&i| st.flags[i] & flag::ERODED != 0)
        .collect();
    // The 27 interior particles of the 5^3 cluster had the fullest kernel sums, so the most to
    // lose; surface particles keep more than a fifth.
    assert!(
        torn.len() >= 27 && torn.len() < st.len(),
        "{} of {} torn off",
        torn.len(),
        st.len()
    );
    for &i in &torn {
        assert_eq!(st.stress[i], [0.0; 6]);
        assert_eq!(st.h[i], 0.5 * h0);
    }
    assert_eq!(s.row().eroded, torn.len());
}

/// The particles eroded by the first step of a 9^3 block stretched along x at the strain rate
/// `k` (v = (k x, 0, 0)), under the erosion reading `reading` and the step `cfl`.
/// Returns the eroded particles' indices, how many of them are among the 27 three layers inside
/// (whose supports are full, so that they see the rate exactly), and the step.
fn eroded_by_a_stretch(reading: &str, cfl: f64, k: f64) -> (Vec<usize>, usize, f64) {
    let sc = block_scene(
        &format!("erosion_strain = \"{reading}\"\nerosion_limit = 1e-4\nerosion_time = 1e-6"),
        &format!("cfl = {cfl}"),
        "",
    );
    let set = particle_set(
        sc.clone(),
        vec![Part::new(lattice([-0.045; 3], [0.045; 3], 0.01), "block")
            .velocity(move |p| [k * p[0], 0.0, 0.0])],
    );
    let mut s = Solver::new(&set, sc).unwrap();
    s.step();
    let st = &s.state;
    let eroded: Vec<usize> = (0..st.len())
        .filter(|&i| st.flags[i] & flag::ERODED != 0)
        .collect();
    let inner = eroded
        .iter()
        .filter(|&&i| st.pos[i].iter().all(|x| x.abs() < 0.015))
        .count();
    (eroded, inner, s.clock.dt)
}

/// The `rate` reading (docs/model.md 21) erodes by the strain rate, whatever the step; the
/// METHOD.md reading (`increment`, the strain of one step) erodes the same stretch at cfl 0.5
/// and not at cfl 0.1. Uniaxial strain at the rate k has the effective strain rate (2/3) k, so
/// with 1e-4 over 1 us the rate reading's threshold is k = 150 / s.
#[test]
fn the_rate_reading_erodes_the_same_stretch_at_any_step() {
    for (k, erodes) in [(120.0, false), (200.0, true)] {
        let (slow, inner, dt_slow) = eroded_by_a_stretch("rate", 0.1, k);
        let (fast, _, dt_fast) = eroded_by_a_stretch("rate", 0.5, k);
        assert!(dt_fast > 4.9 * dt_slow, "steps {dt_slow} and {dt_fast}");
        assert_eq!(slow, fast, "k = {k}: the rate reading depends on the step");
        assert_eq!(inner, if erodes { 27 } else { 0 }, "k = {k}: {slow:?}");
    }
    // The one-step increment: (2/3) k dt > 1e-4 needs dt > 0.75 us at k = 200.
    let (slow, _, dt_slow) = eroded_by_a_stretch("increment", 0.1, 200.0);
    let (fast, inner, dt_fast) = eroded_by_a_stretch("increment", 0.5, 200.0);
    assert!(
        dt_slow < 0.75e-6 && dt_fast > 0.75e-6,
        "steps {dt_slow} and {dt_fast}"
    );
    assert!(slow.is_empty(), "{} eroded at cfl 0.1", slow.len());
    assert_eq!(inner, 27, "{fast:?}");
}

/// An eroded bar particle leaves its bar's hourglass springs (`model.bar_hourglass`,
/// docs/model.md 24) as it leaves its stress. A free bar of 12 particles along x, stretched
/// (`v_x = k x`) with a zigzag on top (`+-u` alternately), erodes whole in its first step under
/// a tiny total-strain limit; from its third step on nothing acts on it (no stress, viscosity,
/// gravity or contact), so its velocities stay what they are, bit for bit. Springs left on
/// eroded particles would go on pulling the zigzag back (they did until this test).
#[test]
fn eroded_bar_particles_leave_their_springs() {
    let sc = scene(
        r#"
[model]
average_velocity = false
artificial_stress = false
bar_hourglass = 1.0
erosion = true
erosion_strain = "total"
erosion_limit = 1e-12
[numerics]
dx = 0.01
gravity = [0.0, 0.0, 0.0]
viscosity_alpha = 0.0
viscosity_beta = 0.0
[materials.steel]
model = "elastic"
density = 7850.0
youngs_modulus = 202e9
poisson_ratio = 0.3
"#,
    );
    let (k, u) = (10.0, 0.5);
    let bar: Vec<[f64; 3]> = (0..12)
        .map(|i| [0.01 * i as f64 - 0.055, 0.0, 0.0])
        .collect();
    let zigzag = move |p: &[f64; 3]| {
        let i = ((p[0] + 0.055) / 0.01).round() as i64;
        [k * p[0] + if i % 2 == 0 { u } else { -u }, 0.0, 0.0]
    };
    let mut set = particle_set(
        sc.clone(),
        vec![Part::new(bar, "steel").tag(Tag::MainBar).velocity(zigzag)],
    );
    set.materials[0].bar_axis = Some([1.0, 0.0, 0.0]);
    let mut s = Solver::new(&set, sc).unwrap();
    for _ in 0..3 {
        s.step();
    }
    assert!(
        s.state.flags.iter().all(|f| f & flag::ERODED != 0),
        "the whole bar erodes in its first step"
    );
    let vel = s.state.vel.clone();
    for _ in 0..200 {
        s.step();
    }
    assert_eq!(s.state.vel, vel, "a force acted on the eroded bar");
}
