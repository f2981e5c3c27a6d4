//! What a `[model]` switch costs: the elastic block of `elastic_block.rs` (smaller, and slow
//! enough that the concrete model stays in its elastic range) stepped with the same numerics
//! and different materials and switches. The first row is the elastic scene with every switch
//! off; each further row is the same block with one thing changed, and its cost relative to the
//! first. Each case checks, after its timed steps, that it stayed elastic (no plastic or damage
//! dissipation, nothing cracked, crushed or eroded), so every row times the same physics.
//!
//! `cargo bench -p rcsph-solve --bench switch_cost` (env `RCSPH_BENCH_N` = particles per edge,
//! default 30; `RCSPH_BENCH_STEPS`, default 30; `RCSPH_BENCH_THREADS`, default 2;
//! `RCSPH_BENCH_REPEAT`, default 3: the rows are measured in turn that many times and the
//! fastest of each is kept, which takes out most of the noise of a shared machine).

#[path = "../tests/common/mod.rs"]
mod common;

use common::*;
use rcsph_exchange::scene::{Model, TensionDamage};
use rcsph_solve::run::Solver;
use std::time::Instant;

const NUMERICS: &str = r#"
[numerics]
dx = 0.01
eta = 1.3
gravity = [0.0, 0.0, 0.0]
"#;

const ELASTIC: &str = r#"
[materials.concrete]
model = "elastic"
density = 2350.0
youngs_modulus = 20.5e9
poisson_ratio = 0.17
"#;

/// K2000's concrete (workflows/k2000-4.4.toml).
const DPPC: &str = r#"
[materials.concrete]
model = "dppc"
density = 2350.0
youngs_modulus = 20.5e9
poisson_ratio = 0.17
compressive_strength = 31.68e6
tensile_strength = 3.16e6
fracture_energy = 50.0
"#;

/// Every `[model]` switch off.
fn all_off() -> Model {
    Model {
        cap: false,
        compression_damage: false,
        tension_damage: TensionDamage::Off,
        average_velocity: false,
        erosion: false,
        ..Model::default()
    }
}

/// (label, material, model switches).
fn cases() -> Vec<(&'static str, &'static str, Model)> {
    let off = all_off();
    let concrete = |tension_damage| Model {
        cap: true,
        compression_damage: true,
        tension_damage,
        ..off.clone()
    };
    vec![
        ("elastic, every switch off", ELASTIC, off.clone()),
        ("dppc, every switch off (cone only)", DPPC, off.clone()),
        (
            "dppc + cap",
            DPPC,
            Model {
                cap: true,
                ..off.clone()
            },
        ),
        (
            "dppc + cap + damages, crack",
            DPPC,
            concrete(TensionDamage::Crack),
        ),
        (
            "dppc + cap + damages, fixed crack (default)",
            DPPC,
            concrete(TensionDamage::FixedCrack),
        ),
        (
            "dppc + cap + damages, orthotropic",
            DPPC,
            concrete(TensionDamage::Orthotropic),
        ),
        (
            "dppc + cap + damages, scalar",
            DPPC,
            concrete(TensionDamage::Scalar),
        ),
        (
            "dppc + cap + damages, unilateral",
            DPPC,
            concrete(TensionDamage::Unilateral),
        ),
        (
            "elastic + average velocity (no rebar)",
            ELASTIC,
            Model {
                average_velocity: true,
                ..off.clone()
            },
        ),
        (
            "elastic + erosion",
            ELASTIC,
            Model {
                erosion: true,
                ..off.clone()
            },
        ),
        (
            "elastic + artificial stress",
            ELASTIC,
            Model {
                artificial_stress: true,
                ..off
            },
        ),
    ]
}

fn main() {
    let edge: usize = env("RCSPH_BENCH_N", 30);
    let steps: u64 = env("RCSPH_BENCH_STEPS", 30);
    let threads: usize = env("RCSPH_BENCH_THREADS", 2);
    let repeat: usize = env("RCSPH_BENCH_REPEAT", 3);
    let dx = 0.01;
    let side = edge as f64 * dx;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let cases = cases();
    let sets: Vec<_> = cases
        .iter()
        .map(|(_, mat, model)| {
            let mut sc = scene(&format!("{NUMERICS}{mat}"));
            sc.model = model.clone();
            // The smooth field of elastic_block.rs at a tenth of its speed: strains of order
            // 1e-5 over the run, a tenth of the cracking strain st/E = 1.5e-4.
            let set = particle_set(
                sc.clone(),
                vec![
                    Part::new(lattice([0.0; 3], [side; 3], dx), "concrete").velocity(move |p| {
                        let s = |x: f64| (std::f64::consts::PI * x / side).sin();
                        [0.05 * s(p[1]), -0.05 * s(p[2]), 0.05 * s(p[0])]
                    }),
                ],
            );
            (sc, set)
        })
        .collect();
    let n = sets[0].1.len();
    println!(
        "switch cost: elastic block of {n} particles ({edge}^3), eta 1.3, {threads} threads, \
         {steps} timed steps after 2 warm-up steps, fastest of {repeat}"
    );
    let mut best = vec![f64::INFINITY; cases.len()];
    for _ in 0..repeat {
        for (k, (sc, set)) in sets.iter().enumerate() {
            let per_step = pool.install(|| {
                let mut s = Solver::new(set, sc.clone()).unwrap();
                s.step();
                s.step();
                let t0 = Instant::now();
                for _ in 0..steps {
                    s.step();
                }
                let per_step = t0.elapsed().as_secs_f64() / steps as f64;
                let r = s.row();
                assert!(
                    r.material_dissipation == 0.0
                        && r.cracked == 0
                        && r.crushed == 0
                        && r.eroded == 0,
                    "case {:?} left the elastic range: {:?}",
                    cases[k].0,
                    (r.material_dissipation, r.cracked, r.crushed, r.eroded)
                );
                per_step
            });
            best[k] = best[k].min(per_step);
        }
    }
    println!(
        "{:<46} {:>10} {:>16} {:>9}",
        "case", "s/step", "particle-steps/s", "relative"
    );
    for (k, (label, _, _)) in cases.iter().enumerate() {
        println!(
            "{label:<46} {:>10.5} {:>16.3e} {:>9.3}",
            best[k],
            n as f64 / best[k],
            best[k] / best[0]
        );
    }
}
