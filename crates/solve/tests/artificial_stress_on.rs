//! `model.artificial_stress_on = "bars"` (docs/model.md 9.20): only main-bar and link particles
//! carry the artificial stress's tensor `R`. A block stretched along a bar at its middle: after a
//! few steps the particles too far from the bar for its `R` to have reached them move exactly as
//! with the artificial stress off, where with `"all"` they do not; the bar's own particles differ
//! from the run without it in both.

mod common;
use common::*;
use rcsph_exchange::Tag;
use rcsph_solve::run::Solver;

const DX: f64 = 0.01;
/// Steps taken. A step's acceleration reads the stresses within the pair support (`2 h` =
/// 2.6 dx), and those stresses the velocities within it again, so what `R` changes spreads at
/// most 5.2 dx a step.
const STEPS: u64 = 3;
/// Particles this far (in y) from the bar are out of its reach after `STEPS` steps.
const FAR: f64 = 20.0 * DX;

fn scene_text(artificial: bool, on: &str) -> String {
    format!(
        r#"
[model]
average_velocity = false
artificial_stress = {artificial}
artificial_stress_on = "{on}"
[numerics]
dx = {DX}
end_time = 1.0
gravity = [0.0, 0.0, 0.0]
[materials.block]
model = "elastic"
density = 2400.0
youngs_modulus = 3.0e10
poisson_ratio = 0.2
"#
    )
}

/// Velocities after `STEPS` steps, and whether each particle is a bar particle, of the block
/// `|x| <= 5 dx`, `|y| <= 25 dx`, `|z| <= 3 dx` stretched along x at 20 /s; the particles on the
/// line y = z = 0 are tagged main bar.
fn run(artificial: bool, on: &str) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    run_block(artificial, on, Tag::MainBar)
}

/// [`run`] with the line's particles tagged `line_tag`.
fn run_block(artificial: bool, on: &str, line_tag: Tag) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let sc = scene(&scene_text(artificial, on));
    // Cell centres of the box `[-5.5, 5.5] x [-25.5, 25.5] x [-3.5, 3.5] dx`: lattice points
    // at whole multiples of dx, the line y = z = 0 among them.
    let all = lattice(
        [-5.5 * DX, -25.5 * DX, -3.5 * DX],
        [5.5 * DX, 25.5 * DX, 3.5 * DX],
        DX,
    );
    let on_bar = |p: &[f64; 3]| p[1].abs() < 0.5 * DX && p[2].abs() < 0.5 * DX;
    let (bar, rest): (Vec<_>, Vec<_>) = all.into_iter().partition(on_bar);
    let stretch = |p: &[f64; 3]| [20.0 * p[0], 0.0, 0.0];
    let set = particle_set(
        sc.clone(),
        vec![
            Part::new(bar, "block").tag(line_tag).velocity(stretch),
            Part::new(rest, "block")
                .tag(Tag::Concrete)
                .velocity(stretch),
        ],
    );
    let mut s = Solver::new(&set, sc).unwrap();
    for _ in 0..STEPS {
        s.step();
    }
    (s.state.pos0.clone(), s.state.vel.clone())
}

#[test]
fn bars_only_leaves_the_concrete_far_from_the_bars_as_without_the_artificial_stress() {
    let (pos0, off) = run(false, "all");
    let (_, all) = run(true, "all");
    let (_, bars) = run(true, "bars");
    let far: Vec<usize> = (0..pos0.len())
        .filter(|&i| pos0[i][1].abs() > FAR)
        .collect();
    let bar: Vec<usize> = (0..pos0.len())
        .filter(|&i| pos0[i][1].abs() < 0.5 * DX && pos0[i][2].abs() < 0.5 * DX)
        .collect();
    assert!(far.len() > 100 && bar.len() == 11);
    let differ = |a: &[[f64; 3]], b: &[[f64; 3]], which: &[usize]| {
        which.iter().filter(|&&i| a[i] != b[i]).count()
    };
    // Far from the bar: "bars" is the run without the artificial stress, value for value.
    assert_eq!(differ(&bars, &off, &far), 0);
    // With "all" the far particles carry R too (they are in tension): nearly all of them differ.
    let moved = differ(&all, &off, &far);
    assert!(
        moved > far.len() / 2,
        "{moved} of {} far particles differ",
        far.len()
    );
    // The bar particles carry R in both.
    assert_eq!(differ(&bars, &off, &bar), bar.len());
    assert_eq!(differ(&all, &off, &bar), bar.len());
}

/// A block without bars: `"bars"` leaves the artificial stress nothing to carry, and its pass is
/// skipped (it would add zeros); every particle moves exactly as with the artificial stress off.
#[test]
fn bars_only_without_bars_is_the_run_without_the_artificial_stress() {
    let (_, off) = run_block(false, "all", Tag::Concrete);
    let (_, bars) = run_block(true, "bars", Tag::Concrete);
    let (_, all) = run_block(true, "all", Tag::Concrete);
    assert_eq!(bars, off);
    assert_ne!(all, off);
}
