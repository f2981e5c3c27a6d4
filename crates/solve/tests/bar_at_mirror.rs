//! A bare steel bar one particle across (K2000's steel, perfectly plastic), pulled at 3 /s to
//! 5 % strain: half of it against a mirror plane at x = 0, and the whole of it. The half model's
//! gap to its mirror ghost is the full bar's middle spacing, with and without a Cowper-Symonds
//! law, and with the artificial stress the bar stays whole either way.
//!
//! Why: the K2000 half model at 16.7 mm with a Cowper-Symonds steel parts its bars at the
//! mirror plane (docs/model.md 22, docs/validation.md "What the residual deflection tracks").
//! This rules out the two simplest causes: the mirror ghosts do not treat the bar's middle
//! differently from a full model, and the rate law alone does not part a bar so pulled. What is
//! left is the beam: a strain rate localised at mid-span under the impactor, in a bar that the
//! cracked concrete around it pulls on.

mod common;
use common::*;
use rcsph_solve::run::Solver;

/// Half the bar's length (m), the strain rate (1/s) and the strain it is pulled to.
const HALF: f64 = 0.3;
const RATE: f64 = 3.0;
const STRAIN: f64 = 0.05;
const DX: f64 = 0.05 / 3.0;

/// The gap at the middle (to the mirror ghost, or between the two middle particles of the full
/// bar) and the largest spacing, both in dx, at the end.
fn pull(rate_law: bool, mirror: bool) -> (f64, f64) {
    let v0 = RATE * HALF;
    let law = if rate_law {
        "cowper_symonds_c = 40.4\ncowper_symonds_p = 5.0"
    } else {
        ""
    };
    // The half model: the plane x = 0 and the clamp at the far end; the full model: a clamp at
    // each end, pulling apart.
    let (lo, ends) = if mirror {
        (
            0.0,
            "[[symmetry_planes]]\naxis = \"x\"\nat = 0.0\nkeep = \"positive\"\n".to_string(),
        )
    } else {
        let left = -HALF + 2.0 * DX;
        (
            -HALF,
            format!(
                "[[clamps]]\nmin = [-1.0, -1.0, -1.0]\nmax = [{left}, 1.0, 1.0]\nvelocity = [-{v0}, 0.0, 0.0]\n"
            ),
        )
    };
    let text = format!(
        r#"
[model]
average_velocity = false
artificial_stress = true
[numerics]
dx = {DX}
end_time = 1.0
gravity = [0.0, 0.0, 0.0]
[materials.steel]
model = "von_mises"
density = 7850.0
youngs_modulus = 202e9
poisson_ratio = 0.3
yield_stress = 366e6
hardening_modulus = 0.0
{law}
{ends}
[[clamps]]
min = [{right}, -1.0, -1.0]
max = [1.0, 1.0, 1.0]
velocity = [{v0}, 0.0, 0.0]
"#,
        right = HALF - 2.0 * DX
    );
    let sc = scene(&text);
    let set = particle_set(
        sc.clone(),
        vec![
            Part::new(lattice([lo, 0.0, 0.0], [HALF, DX, DX], DX), "steel")
                .velocity(move |p| [v0 * p[0] / HALF, 0.0, 0.0]),
        ],
    );
    let mut s = Solver::new(&set, sc).unwrap();
    while s.clock.time < STRAIN / RATE {
        s.step();
        assert!(s.instability().is_none(), "{:?}", s.instability());
    }
    let mut x: Vec<f64> = s.state.pos.iter().map(|p| p[0]).collect();
    x.sort_by(f64::total_cmp);
    let widest = x.windows(2).map(|w| (w[1] - w[0]) / DX).fold(0.0, f64::max);
    let middle = if mirror {
        2.0 * x[0] / DX
    } else {
        (x[x.len() / 2] - x[x.len() / 2 - 1]) / DX
    };
    (middle, widest.max(middle))
}

#[test]
fn a_half_bar_at_its_mirror_reads_the_full_bars_middle_with_or_without_a_rate_law() {
    for rate_law in [false, true] {
        let (half, half_widest) = pull(rate_law, true);
        let (full, full_widest) = pull(rate_law, false);
        println!("rate law {rate_law}: middle gap {half:.6} (half) / {full:.6} (full) dx, widest {half_widest:.4} / {full_widest:.4} dx");
        // The same physics on each side of the middle: equal to round-off, not to a tolerance of
        // the method (the full bar's two halves are mirror images only up to summation order).
        assert!(
            (half - full).abs() < 1e-9,
            "rate law {rate_law}: the half bar's gap to its ghost {half} dx, the full bar's middle {full} dx"
        );
        // Stretched by 5 %, a whole bar's spacings read about 1.05 dx; a parted one reads 2 dx
        // and more (as the beam's did, 2.01 dx at 24 ms).
        for (what, w) in [("half", half_widest), ("full", full_widest)] {
            assert!(
                (1.0..1.15).contains(&w),
                "rate law {rate_law}, {what} bar: widest spacing {w} dx"
            );
        }
    }
}
