//! The pairs the passes evaluate reach a margin beyond the support and are kept from step to
//! step (`passes::Pairs`): the pairs in the margin add exact zeros, so the results are those of
//! pairs filtered to the support every step, bit for bit. The K2000 beam at 25 mm (half model with
//! its mirror ghosts, rebar with the average velocity and the bars' hourglass springs, DPPC
//! concrete, impactor contact, erosion) is stepped with no margin (the pairs selected again at
//! every step), with the default margin and with a margin of the whole skin, and every state
//! value is compared; the default margin must also have kept its pairs over most steps, else the
//! test would compare the same selection three times.

mod bits;

use bits::{differing, k2000, state_bits, stepped};
use rcsph_exchange::ParticleSet;
use rcsph_solve::run::Solver;

/// The state after `steps` steps with the pairs' margin at `margin` of the skin (None: the
/// default), as bits with the count of neighbours inside the support, and how many times the
/// pairs were selected.
fn run(set: &ParticleSet, margin: Option<f64>, steps: u64) -> (Vec<u64>, u64) {
    let knob = |s: &mut Solver| {
        if let Some(m) = margin {
            s.set_pair_margin(m);
        }
    };
    let s = stepped(set, knob, steps);
    let mut bits = state_bits(&s);
    bits.push(s.neighbour_pairs());
    (bits, s.pair_selections())
}

fn margins_change_nothing(sets: &[&str], steps: u64) {
    let set = k2000(sets);
    let (exact, every) = run(&set, Some(0.0), steps);
    let (default, kept) = run(&set, None, steps);
    let (wide, _) = run(&set, Some(1.0), steps);
    println!(
        "{sets:?}: {} values after {steps} steps; selections: {every} without a margin, {kept} \
         with the default",
        exact.len()
    );
    // The force evaluation before the first step selects too.
    assert!(every >= steps, "{every} selections in {steps} steps");
    assert!(kept <= steps / 4, "{kept} selections in {steps} steps");
    for (name, other) in [("default", &default), ("whole skin", &wide)] {
        let differ = differing(&exact, other);
        assert_eq!(differ, 0, "{differ} values differ with the {name} margin");
    }
}

#[test]
fn the_pairs_in_the_margin_change_no_result() {
    margins_change_nothing(&[], 300);
}

// The artificial stress adds the kernel value to pass 2 (off in the scenes' defaults).
#[test]
fn the_pairs_in_the_margin_change_no_result_with_artificial_stress() {
    margins_change_nothing(&["model.artificial_stress=true"], 150);
}
