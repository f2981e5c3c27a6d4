//! Throughput of the elastic core: an elastic block of about 100 000 particles at eta = 1.3,
//! stepped at 1 and 2 threads. Prints particle-steps per second, pair interactions per second
//! (ordered neighbour pairs, each visited by both neighbour passes) and the neighbour count, first
//! with the Verlet lists reused (the steady state: this slow flow never uses up the skin, and an
//! impact run rebuilds every few hundred steps), then with a fresh search every step.
//!
//! `cargo bench -p rcsph-solve` (env `RCSPH_BENCH_N` = particles per edge, `RCSPH_BENCH_STEPS`,
//! `RCSPH_BENCH_FORM` = `volume` (default) or `density`, the `numerics.stress_form`,
//! `RCSPH_BENCH_MODES` = `reused`, `fresh` or `both`, `RCSPH_BENCH_CODE` = the passes' code,
//! `scalar`, `avx2`, `avx512vl` or `fastest` (default; `passes::Code`), `RCSPH_BENCH_THREADS` =
//! `1`, `2` or `both`, `RCSPH_BENCH_MARGIN` = the passes' pair margin as a share of the skin
//! (`passes::Pairs`) or `default`; 0 selects the pairs inside the support again at every step).
//! Several codes or margins, comma-separated, make one solver for each combination; they step in
//! turn, one step each, each timed on its own, so that the machine's drift (+-30 % between runs
//! here) falls on all of them alike.
//!
//! Each row gives the mean step (the throughput and the first scaling column), then the fastest
//! and the median of its timed steps and the fastest step's scaling: the host's noise only adds
//! time, so the fastest step of a run is the least disturbed figure of the code's speed. The last
//! two columns split the mean step: the two neighbour passes with the material update between
//! them (`Solver::pass_seconds`), and the rest of the step.

mod block;
#[path = "../tests/common/mod.rs"]
mod common;

use common::*;
use rcsph_solve::passes::Code;
use rcsph_solve::run::Solver;
use std::time::Instant;

fn main() {
    let edge: usize = env("RCSPH_BENCH_N", 46);
    let steps: u64 = env("RCSPH_BENCH_STEPS", 20);
    let form = std::env::var("RCSPH_BENCH_FORM").unwrap_or_else(|_| "volume".into());
    let (sc, set) = block::block(edge, &form);
    let n = set.len();
    let margins = list("RCSPH_BENCH_MARGIN", "default", |m| match m {
        "default" => None,
        x => Some(x.parse().expect("RCSPH_BENCH_MARGIN: numbers or `default`")),
    });
    let codes = list("RCSPH_BENCH_CODE", "fastest", |c| match c {
        "scalar" => Code::Scalar,
        "avx2" => Code::Avx2,
        "avx512vl" => Code::Avx512Vl,
        "fastest" => Code::fastest(),
        x => panic!("RCSPH_BENCH_CODE: {x} is none of scalar, avx2, avx512vl, fastest"),
    });
    let variants: Vec<(Code, Option<f64>)> = codes
        .iter()
        .flat_map(|&c| margins.iter().map(move |&m| (c, m)))
        .collect();
    let margin_name = |m: &Option<f64>| m.map_or("default".to_string(), |m| format!("{m}"));
    println!("elastic block: {n} particles ({edge}^3), eta 1.3, stress form {form}, {steps} timed steps after 2 warm-up steps");
    println!(
        "{:>7} {:>14} {:>16} {:>20} {:>11} {:>8} {:>10} {:>8} {:>9} {:>9} {:>9} {:>8} {:>9} {:>9}",
        "threads",
        "s/step",
        "particle-steps/s",
        "pair interactions/s",
        "neighbours",
        "scaling",
        "selections",
        "margin",
        "passes",
        "fastest",
        "median",
        "scaling",
        "passes",
        "rest"
    );
    // `RCSPH_BENCH_MODES` = `reused`, `fresh` or `both` (default): which of the two to run, so
    // that a profile of one is not mixed with the other.
    let modes = std::env::var("RCSPH_BENCH_MODES").unwrap_or_else(|_| "both".into());
    let fresh_modes: &[bool] = match modes.as_str() {
        "reused" => &[false],
        "fresh" => &[true],
        _ => &[false, true],
    };
    // `RCSPH_BENCH_THREADS` = `1`, `2` or `both` (default): which pools to run, so that a
    // profile of one thread count is not mixed with the other.
    let thread_counts: Vec<usize> = match std::env::var("RCSPH_BENCH_THREADS").as_deref() {
        Ok("1") => vec![1],
        Ok("2") => vec![2],
        _ => vec![1, 2],
    };
    for &fresh in fresh_modes {
        println!(
            "{}",
            if fresh {
                "fresh neighbour search every step:"
            } else {
                "lists reused through the skin:"
            }
        );
        // Per variant, the 1-thread run's mean, fastest and median step, for the scaling columns.
        let mut base: Vec<Option<[f64; 3]>> = vec![None; variants.len()];
        for &threads in &thread_counts {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let rows = pool.install(|| {
                let mut solvers: Vec<Solver> = variants
                    .iter()
                    .map(|(code, m)| {
                        let mut s = Solver::new(&set, sc.clone()).unwrap();
                        s.set_pass_code(*code);
                        if let Some(m) = m {
                            s.set_pair_margin(*m);
                        }
                        s.step();
                        s.step();
                        s
                    })
                    .collect();
                let before: Vec<(u64, f64)> = solvers
                    .iter()
                    .map(|s| (s.pair_selections(), s.pass_seconds()))
                    .collect();
                let mut wall = vec![Vec::with_capacity(steps as usize); solvers.len()];
                for _ in 0..steps {
                    for (s, w) in solvers.iter_mut().zip(&mut wall) {
                        if fresh {
                            s.invalidate_neighbours();
                        }
                        let t0 = Instant::now();
                        s.step();
                        w.push(t0.elapsed().as_secs_f64());
                    }
                }
                solvers
                    .iter()
                    .zip(wall)
                    .zip(before)
                    .map(|((s, mut w), (selections, passes))| {
                        let mean = w.iter().sum::<f64>() / w.len() as f64;
                        let passes = (s.pass_seconds() - passes) / w.len() as f64;
                        w.sort_by(f64::total_cmp);
                        (
                            [mean, w[0], w[w.len() / 2], passes],
                            s.neighbour_pairs() as f64 / n as f64,
                            s.pair_selections() - selections,
                        )
                    })
                    .collect::<Vec<_>>()
            });
            for (k, ([per_step, fastest, median, passes], nbrs, selections)) in
                rows.into_iter().enumerate()
            {
                let ps = n as f64 / per_step;
                // Both passes visit every ordered pair once.
                let pairs = 2.0 * nbrs * n as f64 / per_step;
                let scaling = base[k].map_or(1.0, |b: [f64; 3]| b[0] / per_step);
                let fastest_scaling = base[k].map_or(1.0, |b| b[1] / fastest);
                let rest = per_step - passes;
                base[k].get_or_insert([per_step, fastest, median]);
                let (code, m) = &variants[k];
                let (m, code) = (margin_name(m), code.ran(false, false));
                println!(
                    "{threads:>7} {per_step:>14.4} {ps:>16.3e} {pairs:>20.3e} {nbrs:>11.1} {scaling:>8.2} {selections:>10} {m:>8} {code:>9} {fastest:>9.4} {median:>9.4} {fastest_scaling:>8.2} {passes:>9.4} {rest:>9.5}"
                );
            }
        }
    }
}

/// The comma-separated values of the variable `var` (or of `default`), each parsed.
fn list<T>(var: &str, default: &str, parse: impl Fn(&str) -> T) -> Vec<T> {
    std::env::var(var)
        .unwrap_or_else(|_| default.into())
        .split(',')
        .map(|v| parse(v.trim()))
        .collect()
}
