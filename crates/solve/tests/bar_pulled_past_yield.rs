//! A bare steel bar (von Mises, S800's steel) pulled from both ends at +-1 m/s to 3 % strain, with
//! and without the artificial stress, at 1, 2 and 4 particles across (dx = 10, 5, 2.5 mm): how
//! much of the bar's tension the artificial stress carries (its work A against the stress work W;
//! the clamps then do less work), and whether the bar pairs up without it. A study for
//! docs/model.md 9.20, ignored in CI (about two minutes alone):
//! `cargo test --release -p rcsph-solve --test bar_pulled_past_yield -- --ignored --nocapture`.
//! It asserts the energy balance (within 1e-3 of the clamp work) and finite values.

mod common;
use common::*;
use rcsph_solve::run::Solver;

const LEN: f64 = 0.2;
const V0: f64 = 1.0;

struct Outcome {
    stress_work: f64,
    artificial: f64,
    clamp_work: f64,
    viscous: f64,
    /// Largest difference of consecutive spacings along the bar's first row, over dx.
    pairing: f64,
    energy_error: f64,
}

fn run(dx: f64, across: usize, artificial: bool) -> Outcome {
    let w = across as f64 * dx;
    let text = format!(
        r#"
[model]
average_velocity = false
artificial_stress = {artificial}
[numerics]
dx = {dx}
end_time = 1.0
gravity = [0.0, 0.0, 0.0]
[materials.steel]
model = "von_mises"
density = 7800.0
youngs_modulus = 206e9
poisson_ratio = 0.3
yield_stress = 300e6
[[clamps]]
min = [-1.0, -1.0, -1.0]
max = [{a}, 1.0, 1.0]
velocity = [-{V0}, 0.0, 0.0]
[[clamps]]
min = [{b}, -1.0, -1.0]
max = [1.0, 1.0, 1.0]
velocity = [{V0}, 0.0, 0.0]
"#,
        a = 2.0 * dx,
        b = LEN - 2.0 * dx
    );
    let sc = scene(&text);
    let set = particle_set(
        sc.clone(),
        vec![
            Part::new(lattice([0.0, 0.0, 0.0], [LEN, w, w], dx), "steel")
                .velocity(|p| [V0 * (2.0 * p[0] / LEN - 1.0), 0.0, 0.0]),
        ],
    );
    let mut s = Solver::new(&set, sc).unwrap();
    let end = 0.03 * LEN / (2.0 * V0);
    while s.clock.time < end {
        s.step();
        assert!(s.instability().is_none(), "{:?}", s.instability());
    }
    let mut row: Vec<f64> = (0..s.state.len())
        .filter(|&i| s.state.pos0[i][1] < dx && s.state.pos0[i][2] < dx)
        .map(|i| s.state.pos[i][0])
        .collect();
    row.sort_by(f64::total_cmp);
    let spacing: Vec<f64> = row.windows(2).map(|p| (p[1] - p[0]) / dx).collect();
    let e = &s.energy;
    Outcome {
        stress_work: e.stress_work,
        artificial: e.artificial_stress_work,
        clamp_work: e.clamp_work,
        viscous: e.viscous,
        pairing: spacing
            .windows(2)
            .map(|p| (p[1] - p[0]).abs())
            .fold(0.0, f64::max),
        energy_error: e.error(),
    }
}

#[test]
#[ignore]
fn bar_pulled_past_yield_study() {
    println!("| dx (mm) | across | artificial stress | W (J) | A (J) | A / W | clamp work (J) | viscous (J) | pairing (dx) |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for (dx, across) in [(0.01, 1), (0.005, 2), (0.0025, 4)] {
        for artificial in [false, true] {
            let o = run(dx, across, artificial);
            println!(
                "| {} | {across} | {} | {:.2} | {:.2} | {:.3} | {:.2} | {:.2} | {:.3} |",
                1e3 * dx,
                if artificial { "on" } else { "off" },
                o.stress_work,
                o.artificial,
                o.artificial / o.stress_work,
                o.clamp_work,
                o.viscous,
                o.pairing
            );
            assert!(o.stress_work.is_finite() && o.artificial.is_finite());
            assert!(
                o.energy_error.abs() < 1e-3,
                "energy error {}",
                o.energy_error
            );
        }
    }
}
