//! What a scene costs (issue 7): the K2000 beam of `workflows/k2000-4.4.toml` (the default
//! model: DPPC, damage, average velocity, erosion) as its full, half and quarter model, run for
//! the same simulated time. Prints particles, steps, wall time and its ratio to the full model,
//! and how far the half and quarter mid-span histories stray from the full model's (the largest
//! difference over the run, relative to the full model's peak).
//!
//! `cargo bench -p rcsph-solve --bench scene_cost` (env `RCSPH_BENCH_DX`, default 0.025;
//! `RCSPH_BENCH_END`, simulated seconds, default 0.005; `RCSPH_BENCH_THREADS`, default 2).

#[path = "../tests/common/mod.rs"]
mod common;

use common::{at, env};
use rcsph_exchange::Scene;
use rcsph_solve::run::Solver;
use std::path::Path;
use std::time::Instant;

struct Run {
    particles: usize,
    steps: u64,
    wall: f64,
    history: Vec<(f64, f64)>,
}

fn run(symmetry: &str, dx: f64, end: f64) -> Run {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../workflows/k2000-4.4.toml");
    let sets = [
        format!("numerics.dx={dx}"),
        format!("numerics.end_time={end}"),
        format!("model.symmetry=\"{symmetry}\""),
    ];
    let scene = Scene::from_file(&path, &sets).unwrap_or_else(|e| panic!("{e}"));
    let set = rcsph_prep::prepare(&scene, &path.display().to_string())
        .unwrap_or_else(|e| panic!("{e}"))
        .set;
    let t0 = Instant::now();
    let mut s = Solver::new(&set, set.scene.clone()).unwrap();
    let mut history = vec![(0.0, 0.0)];
    while s.clock.time < end {
        s.step();
        history.push((s.clock.time, s.midspan_disp()));
    }
    Run {
        particles: set.len(),
        steps: s.clock.step,
        wall: t0.elapsed().as_secs_f64(),
        history,
    }
}

fn main() {
    let dx: f64 = env("RCSPH_BENCH_DX", 0.025);
    let end: f64 = env("RCSPH_BENCH_END", 0.005);
    let threads: usize = env("RCSPH_BENCH_THREADS", 2);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    println!("scene cost: K2000-4.4 at dx = {dx} m, {end} s simulated, {threads} threads");
    let runs: Vec<(&str, Run)> = ["none", "half", "quarter"]
        .into_iter()
        .map(|sym| (sym, pool.install(|| run(sym, dx, end))))
        .collect();
    let full = &runs[0].1;
    let peak = full.history.iter().map(|p| p.1).fold(0.0, f64::max);
    println!(
        "{:<8} {:>9} {:>7} {:>9} {:>10} {:>16} {:>22}",
        "model",
        "particles",
        "steps",
        "wall s",
        "wall/full",
        "particle-steps/s",
        "max |d - d_full|/peak"
    );
    for (sym, r) in &runs {
        let worst = full.history[1..]
            .iter()
            .filter(|p| p.0 <= r.history.last().unwrap().0)
            .map(|&(t, d)| (at(&r.history, t) - d).abs())
            .fold(0.0, f64::max);
        println!(
            "{sym:<8} {:>9} {:>7} {:>9.2} {:>10.3} {:>16.3e} {:>22.2e}",
            r.particles,
            r.steps,
            r.wall,
            r.wall / full.wall,
            r.particles as f64 * r.steps as f64 / r.wall,
            worst / peak
        );
    }
    println!("full-model peak mid-span deflection over the run: {peak:.4e} m");
}
