//! Throughput of the elastic core: an elastic block of about 100 000 particles at eta = 1.3,
//! stepped at 1 and 2 threads. Prints particle-steps per second, pair interactions per second
//! (ordered neighbour pairs, each visited by both neighbour passes) and the neighbour count, first
//! with the Verlet lists reused (the steady state: this slow flow never uses up the skin, and an
//! impact run rebuilds every few hundred steps), then with a fresh search every step.
//!
//! `cargo bench -p rcsph-solve` (env `RCSPH_BENCH_N` = particles per edge, `RCSPH_BENCH_STEPS`,
//! `RCSPH_BENCH_FORM` = `volume` (default) or `density`, the `numerics.stress_form`).

#[path = "../tests/common/mod.rs"]
mod common;

use common::*;
use rcsph_solve::run::Solver;
use std::time::Instant;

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

fn main() {
    let edge: usize = env("RCSPH_BENCH_N", 46);
    let steps: u64 = env("RCSPH_BENCH_STEPS", 20);
    let dx = 0.01;
    let side = edge as f64 * dx;
    let form = std::env::var("RCSPH_BENCH_FORM").unwrap_or_else(|_| "volume".into());
    let text = SCENE.replace(
        "[numerics]\n",
        &format!("[numerics]\nstress_form = \"{form}\"\n"),
    );
    let sc = scene(&text);
    // A smooth velocity field so that every term (viscosity included) is active.
    let set = particle_set(
        sc.clone(),
        vec![
            Part::new(lattice([0.0; 3], [side, side, side], dx), "concrete").velocity(move |p| {
                let s = |x: f64| (std::f64::consts::PI * x / side).sin();
                [0.5 * s(p[1]), -0.5 * s(p[2]), 0.5 * s(p[0])]
            }),
        ],
    );
    let n = set.len();
    println!("elastic block: {n} particles ({edge}^3), eta 1.3, stress form {form}, {steps} timed steps after 2 warm-up steps");
    println!(
        "{:>7} {:>14} {:>16} {:>20} {:>11} {:>8}",
        "threads", "s/step", "particle-steps/s", "pair interactions/s", "neighbours", "scaling"
    );
    for fresh in [false, true] {
        println!(
            "{}",
            if fresh {
                "fresh neighbour search every step:"
            } else {
                "lists reused through the skin:"
            }
        );
        let mut base = None;
        for threads in [1usize, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let (per_step, nbrs) = pool.install(|| {
                let mut s = Solver::new(&set, sc.clone()).unwrap();
                s.step();
                s.step();
                let t0 = Instant::now();
                for _ in 0..steps {
                    if fresh {
                        s.invalidate_neighbours();
                    }
                    s.step();
                }
                (
                    t0.elapsed().as_secs_f64() / steps as f64,
                    s.neighbour_pairs() as f64 / n as f64,
                )
            });
            let ps = n as f64 / per_step;
            // Both passes visit every ordered pair once.
            let pairs = 2.0 * nbrs * n as f64 / per_step;
            let scaling = base.map_or(1.0, |b: f64| b / per_step);
            base.get_or_insert(per_step);
            println!(
            "{threads:>7} {per_step:>14.4} {ps:>16.3e} {pairs:>20.3e} {nbrs:>11.1} {scaling:>8.2}"
        );
        }
    }
}
