//! The K2000 beam at dx = 25 mm, half model, erosion off, where the D6 links' steel fraction is
//! 0.02-0.05 of a cell: with composite rebar cells (steel bonded to the cell's concrete) the
//! run is stable to 3 ms, its energy balances within 5 % and no steel particle outruns three
//! times the impact speed. With cells of scaled steel alone (the reading before, kept here as
//! an ignored regression reproduction) the links shoot off near step 166.

use rcsph_exchange::{ParticleSet, Scene, Tag};
use rcsph_solve::run::Solver;
use std::path::Path;
use std::time::Instant;

const IMPACT_SPEED: f64 = 4.4;

fn k2000(dx: f64) -> ParticleSet {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../workflows/k2000-4.4.toml");
    let sets = [
        format!("numerics.dx={dx}"),
        "model.erosion=false".to_string(),
    ];
    let scene = Scene::from_file(&path, &sets).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.model.symmetry, rcsph_exchange::scene::Symmetry::Half);
    rcsph_prep::prepare(&scene, &path.display().to_string())
        .unwrap_or_else(|e| panic!("{e}"))
        .set
}

/// What a run to `end` (or to its first instability) saw.
#[derive(Debug)]
struct Outcome {
    /// `Some(message)` when the solver flagged an instability.
    unstable: Option<String>,
    steps: u64,
    time: f64,
    energy_error: f64,
    /// Fastest main-bar and link particle over all steps (m/s).
    max_speed_bar: f64,
    max_speed_link: f64,
    /// Every velocity of every step was finite.
    finite: bool,
}

fn run(set: &ParticleSet, end: f64) -> Outcome {
    let mut s = Solver::new(set, set.scene.clone()).unwrap();
    let mut o = Outcome {
        unstable: None,
        steps: 0,
        time: 0.0,
        energy_error: 0.0,
        max_speed_bar: 0.0,
        max_speed_link: 0.0,
        finite: true,
    };
    while s.clock.time < end {
        s.step();
        let st = &s.state;
        for i in 0..st.len() {
            let v = st.vel[i];
            let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            o.finite &= speed.is_finite();
            match st.tag[i] {
                Tag::MainBar => o.max_speed_bar = o.max_speed_bar.max(speed),
                Tag::Stirrup => o.max_speed_link = o.max_speed_link.max(speed),
                _ => {}
            }
        }
        o.unstable = s.instability();
        if o.unstable.is_some() {
            break;
        }
    }
    o.steps = s.clock.step;
    o.time = s.clock.time;
    o.energy_error = s.energy.error();
    o
}

#[test]
fn k2000_at_25_mm_with_composite_rebar_cells_is_stable_to_3_ms() {
    let set = k2000(0.025);
    // The links and the main bars at 25 mm are composite cells.
    for (k, inst) in set.materials.iter().enumerate() {
        let rebar = set
            .material
            .iter()
            .zip(&set.tag)
            .any(|(&m, t)| m as usize == k && t.is_rebar());
        if rebar {
            assert!(
                inst.scale < 1.0 && inst.matrix.as_deref() == Some("concrete"),
                "{}",
                inst.label()
            );
        }
    }
    let started = Instant::now();
    let o = run(&set, 3e-3);
    println!(
        "composite cells, dx 25 mm: {o:?}; {:.1} s wall",
        started.elapsed().as_secs_f64()
    );
    assert!(o.unstable.is_none(), "{:?}", o.unstable);
    assert!(o.time >= 3e-3);
    assert!(o.finite);
    assert!(o.energy_error < 0.05, "energy error {}", o.energy_error);
    for (what, v) in [("main bar", o.max_speed_bar), ("link", o.max_speed_link)] {
        assert!(
            v < 3.0 * IMPACT_SPEED,
            "{what} particles reached {v} m/s (impact at {IMPACT_SPEED} m/s)"
        );
    }
}

/// The same particle set read the old way: each bar cell scaled steel alone (no matrix, mass
/// `scale rho_s dx^3`). Reproduces the instability the composite cells remove (links at
/// ~80 m/s near step 166, t = 0.27 ms). Ignored: it documents the bug, not the model in use.
/// Run with `cargo test -p rcsph-solve --test composite_beam -- --ignored --nocapture`.
#[test]
#[ignore]
fn k2000_at_25_mm_with_steel_only_cells_goes_unstable() {
    let mut set = k2000(0.025);
    for inst in &mut set.materials {
        inst.matrix = None;
    }
    for k in 0..set.len() {
        set.mass[k] = set.materials[set.material[k] as usize].density() * set.volume[k];
    }
    let started = Instant::now();
    let o = run(&set, 3e-3);
    println!(
        "steel-only cells, dx 25 mm: {o:?}; {:.1} s wall",
        started.elapsed().as_secs_f64()
    );
    assert!(
        o.unstable.is_some() || o.max_speed_link > 3.0 * IMPACT_SPEED,
        "{o:?}"
    );
}
