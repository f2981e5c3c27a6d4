//! The 1-to-2-thread scaling of the elastic core measured beside what the host gives two threads
//! at the same moment. The host's speed drifts by tens of percent within minutes (see
//! docs/performance.md), so a 1-thread run and a 2-thread run minutes apart compare two hosts. Here
//! one process holds a 1-thread and a 2-thread solver of the block of `elastic_block` and, in
//! every round, steps each once and runs four control loops at each thread count:
//! - `compute`: a chain of dependent square roots per particle, all in registers, split over the
//!   particles as the passes are: it would scale by 2 on two cores of their own, so its ratio
//!   is the host's ceiling for compute-bound work that round;
//! - `lanes`: 16 independent multiply-add chains per block of particles, in registers: bound by
//!   the core's floating-point units' throughput, which a host's second hardware thread on the
//!   same core would take a share of (the `compute` chain, bound by latency, barely notices);
//! - `stream`: `y = a x + y` over arrays much larger than the caches: the ceiling for work bound
//!   by the memory bandwidth both cores share;
//! - `chase`: 16 chains of dependent loads through a random cycle of 32 MB, about the size of
//!   the step's particle arrays and pair lists: each load waits for the memory's latency, which
//!   other tenants of the host's caches and memory move and which the compute loop does not see.
//!
//! Besides the ratios the bench prints the correlation over the rounds between the 1-thread
//! step's time and each control's 1-thread time: which of the host's resources the step's own
//! drift follows.
//!
//! Between any two timed pieces the process sleeps (`RCSPH_BENCH_GAP_MS`, 20 ms by default) so
//! that the idle pool's threads have gone to sleep and do not spin on the cores the timed piece
//! needs (with no gap, a prototype's 1-thread steps were slowed by the other pool's threads; the
//! 10:58 and 14:50 entries of docs/performance.md). The order within a round alternates between
//! rounds. Each round gives five ratios (1-thread time over 2-thread time); the bench prints
//! their medians and ranges and the median of the solver's ratio over the compute ratio of its
//! round, the share of the host's ceiling the code reaches. At the end the two solvers'
//! positions must agree bit for bit.
//!
//! `cargo bench -p rcsph-solve --bench scaling` (env `RCSPH_BENCH_N` = particles per edge,
//! `RCSPH_BENCH_STEPS` = rounds, `RCSPH_BENCH_GAP_MS`, `RCSPH_BENCH_ROUNDS_PRINTED` = `all` to
//! print every round, `RCSPH_BENCH_CONTROLS` = `0` to time the steps alone).

mod block;
#[path = "../tests/common/mod.rs"]
mod common;

use common::*;
use rayon::prelude::*;
use rayon::ThreadPool;
use rcsph_solve::run::Solver;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Square roots per particle in the compute control: a piece of the order of a 1-thread step.
const ROOTS: usize = 100;
/// Length of each stream array: 2 x 128 MB, far past any cache.
const STREAM_LEN: usize = 16 << 20;
/// Entries of the chase's cycle (4-byte indices, 32 MB), its chains and each chain's loads.
const CHASE_LEN: usize = 8 << 20;
const CHAINS: usize = 16;
const HOPS: usize = 40_000;
/// The pieces timed each round.
const PIECES: [&str; 5] = ["step", "compute", "lanes", "stream", "chase"];
/// Rounds of the lanes control's 16 multiply-adds per block of 64 particles.
const LANE_ROUNDS: usize = 20_000;

fn main() {
    let edge: usize = env("RCSPH_BENCH_N", 46);
    let rounds: usize = env("RCSPH_BENCH_STEPS", 30);
    let gap = Duration::from_millis(env("RCSPH_BENCH_GAP_MS", 20));
    // `RCSPH_BENCH_CONTROLS=0` times the steps alone (to check that the controls between them
    // do not change the steps' times).
    let pieces = if std::env::var("RCSPH_BENCH_CONTROLS").as_deref() == Ok("0") {
        1
    } else {
        PIECES.len()
    };
    let all_rounds = std::env::var("RCSPH_BENCH_ROUNDS_PRINTED").as_deref() == Ok("all");
    let (sc, set) = block::block(edge, "volume");
    let n = set.len();
    let pools: Vec<ThreadPool> = [1, 2]
        .iter()
        .map(|&t| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap()
        })
        .collect();
    let mut solvers: Vec<Solver> = pools
        .iter()
        .map(|p| {
            p.install(|| {
                let mut s = Solver::new(&set, sc.clone()).unwrap();
                s.step();
                s.step();
                s
            })
        })
        .collect();
    let mut roots_out = vec![0.0f64; n];
    let x = vec![1.0f64; STREAM_LEN];
    let mut y = vec![0.0f64; STREAM_LEN];
    let cycle = random_cycle(CHASE_LEN);
    let mut ends = [0u32; CHAINS];
    // One untimed run of each control per pool: the arrays' pages are mapped on first touch.
    for pool in &pools {
        pool.install(|| {
            roots(&mut roots_out);
            lanes(&mut roots_out);
            stream(&x, &mut y);
            chase(&cycle, &mut ends);
        });
    }
    println!(
        "scaling: {n} particles ({edge}^3), eta 1.3, {rounds} rounds, {} ms between timed pieces",
        gap.as_millis()
    );
    if all_rounds {
        print!("{:>5}", "round");
        for name in &PIECES[..pieces] {
            print!(
                " {:>11} {:>11} {:>6}",
                format!("{name} 1t"),
                format!("{name} 2t"),
                "ratio"
            );
        }
        println!();
    }
    // Per round: PIECES x [1 thread, 2 threads], seconds.
    let mut times: Vec<[[f64; 2]; 5]> = Vec::with_capacity(rounds);
    for r in 0..rounds {
        let mut t = [[0.0; 2]; 5];
        let order: [usize; 2] = if r % 2 == 0 { [0, 1] } else { [1, 0] };
        for &k in &order {
            let pool = &pools[k];
            let solver = &mut solvers[k];
            t[0][k] = timed(gap, || pool.install(|| solver.step()));
            if pieces > 1 {
                t[1][k] = timed(gap, || pool.install(|| roots(&mut roots_out)));
                t[2][k] = timed(gap, || pool.install(|| lanes(&mut roots_out)));
                t[3][k] = timed(gap, || pool.install(|| stream(&x, &mut y)));
                t[4][k] = timed(gap, || pool.install(|| chase(&cycle, &mut ends)));
            }
        }
        if all_rounds {
            print!("{r:>5}");
            for [t1, t2] in &t[..pieces] {
                print!(" {t1:>11.4} {t2:>11.4} {:>6.2}", t1 / t2);
            }
            println!();
        }
        times.push(t);
    }
    black_box(&roots_out);
    black_box(&y);
    black_box(&ends);
    println!(
        "{:>8} {:>12} {:>12} {:>8} {:>13} {:>14}",
        "piece", "1t median s", "2t median s", "ratio", "ratio range", "r with step 1t"
    );
    let step1: Vec<f64> = times.iter().map(|t| t[0][0]).collect();
    for (i, name) in PIECES[..pieces].iter().enumerate() {
        let t1 = median(times.iter().map(|t| t[i][0]).collect());
        let t2 = median(times.iter().map(|t| t[i][1]).collect());
        let ratios: Vec<f64> = times.iter().map(|t| t[i][0] / t[i][1]).collect();
        let lo = ratios.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = ratios.iter().copied().fold(0.0, f64::max);
        let r = correlation(&step1, &times.iter().map(|t| t[i][0]).collect::<Vec<_>>());
        println!(
            "{name:>8} {t1:>12.4} {t2:>12.4} {:>8.2} {:>6.2}-{:<6.2} {r:>14.2}",
            median(ratios),
            lo,
            hi
        );
    }
    if pieces > 1 {
        let share = median(
            times
                .iter()
                .map(|t| (t[0][0] / t[0][1]) / (t[1][0] / t[1][1]))
                .collect(),
        );
        println!("step ratio over compute ratio, median of rounds: {share:.3}");
    }
    let step2 = median(times.iter().map(|t| t[0][1]).collect());
    println!(
        "2 threads, median step: {:.3e} particle-steps/s, {:.3e} pair interactions/s ({:.1} neighbours, both passes)",
        n as f64 / step2,
        2.0 * solvers[1].neighbour_pairs() as f64 / step2,
        solvers[1].neighbour_pairs() as f64 / n as f64
    );
    let bits =
        |s: &Solver| -> Vec<u64> { s.state.pos.iter().flatten().map(|v| v.to_bits()).collect() };
    assert_eq!(
        bits(&solvers[0]),
        bits(&solvers[1]),
        "the 1-thread and 2-thread solvers' positions differ"
    );
    println!(
        "1-thread and 2-thread positions bit-identical after {} steps",
        rounds + 2
    );
}

/// Seconds `f` took, after a sleep of `gap` that lets the other pool's threads go idle.
fn timed(gap: Duration, f: impl FnOnce()) -> f64 {
    std::thread::sleep(gap);
    let t0 = Instant::now();
    f();
    t0.elapsed().as_secs_f64()
}

/// The compute control: per particle a dependent chain of `ROOTS` square roots in registers.
fn roots(out: &mut [f64]) {
    out.par_iter_mut().enumerate().for_each(|(i, o)| {
        let mut v = 1.0 + i as f64 * 1e-6;
        for _ in 0..ROOTS {
            v = v.mul_add(0.75, 0.5).sqrt() + 0.25;
        }
        *o = v;
    });
}

/// The lanes control: per block of 64 particles, `LANE_ROUNDS` rounds of 16 independent
/// multiply-adds (separate multiplies and adds, as the baseline target has no fused one).
fn lanes(out: &mut [f64]) {
    out.par_chunks_mut(64).enumerate().for_each(|(c, block)| {
        let mut acc = [0.0f64; 16];
        for (k, a) in acc.iter_mut().enumerate() {
            *a = (c * 16 + k) as f64 * 1e-9;
        }
        for _ in 0..LANE_ROUNDS {
            for a in acc.iter_mut() {
                *a = *a * 0.999_999 + 1e-6;
            }
        }
        let sum: f64 = acc.iter().sum();
        block.iter_mut().for_each(|o| *o = sum);
    });
}

/// The stream control: `y = 0.5 x + y` in chunks over both arrays.
fn stream(x: &[f64], y: &mut [f64]) {
    y.par_chunks_mut(1 << 14)
        .zip(x.par_chunks(1 << 14))
        .for_each(|(y, x)| {
            for (y, x) in y.iter_mut().zip(x) {
                *y = 0.5f64.mul_add(*x, *y);
            }
        });
}

/// The chase control: `CHAINS` chains of `HOPS` dependent loads through `cycle`, each from its
/// own start, split over the chains.
fn chase(cycle: &[u32], ends: &mut [u32; CHAINS]) {
    ends.par_iter_mut().enumerate().for_each(|(c, end)| {
        let mut at = (c * cycle.len() / CHAINS) as u32;
        for _ in 0..HOPS {
            at = cycle[at as usize];
        }
        *end = at;
    });
}

/// A random cyclic permutation of `0..len` (Sattolo's shuffle with a fixed 64-bit LCG, so every
/// run chases the same cycle): from any entry the chase visits all of them before it repeats.
fn random_cycle(len: usize) -> Vec<u32> {
    let mut p: Vec<u32> = (0..len as u32).collect();
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    for i in (1..len).rev() {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let j = ((state >> 33) as usize) % i;
        p.swap(i, j);
    }
    p
}

/// Pearson's correlation of two equally long series (NaN where either is constant).
fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}
