//! The pairs the two passes evaluate: each real particle's Verlet candidates that lie within the
//! pair support `h_a + h_b` plus a thin margin, kept from step to step.
//!
//! Why a second, thinner list: filtering the Verlet candidates to the support every step was 14 %
//! of a step (docs/performance.md). A pair in the margin lies outside its support, where the
//! kernel and its gradient are exactly zero, so each of its terms in the passes is a zero; and a
//! sum that starts at `+0.0` never becomes `-0.0` (in round-to-nearest `x + y` is `-0.0` only
//! when both are), so adding a zero leaves it unchanged bit for bit. The passes therefore give the
//! filtered sums exactly while they evaluate a few per cent more pairs, and the selection runs
//! only when it may have missed a pair: when the candidate lists change (they are rebuilt, among
//! other times, when a smoothing length grows) or a real particle has moved by half the margin
//! since the selection (ghosts move with their sources). Which step selected the pairs then
//! changes no result, as with the Verlet lists (`crate::neighbours`).

use crate::equations::{dot, sub};
use crate::neighbours::{moved_beyond, Neighbours};
use rayon::prelude::*;
use std::ops::Range;

/// The margin as a share of the Verlet skin (0.3 dx, so 0.019 dx): the smaller, the fewer pairs
/// in the margin (about three times the margin over the support, 2 % at eta 1.3) but the more
/// often the selection runs, each costing about what the filter did per step. On the README's
/// quick run it selected 246 times in 25 101 steps at this share, 128 times at twice it (this
/// constant changed and rebuilt; docs/performance.md, the 2026-12-25 entry on the kept pairs).
const MARGIN_OF_SKIN: f64 = 0.0625;

/// For particle i, slots `i * stride .. i * stride + n[i]` hold its selected neighbours in list
/// order. Buffers grow with the Verlet stride and are reused.
#[derive(Debug)]
pub struct Pairs {
    pub(super) stride: usize,
    pub(super) j: Vec<u32>,
    pub(super) n: Vec<u32>,
    /// The generation of the Verlet lists the selection was drawn from (None before the first).
    from: Option<u64>,
    /// The margin's share of the Verlet skin.
    share: f64,
    /// Positions of the real particles at the selection.
    ref_pos: Vec<[f64; 3]>,
    selections: u64,
}

impl Default for Pairs {
    fn default() -> Self {
        Pairs {
            stride: 0,
            j: Vec::new(),
            n: Vec::new(),
            from: None,
            share: MARGIN_OF_SKIN,
            ref_pos: Vec::new(),
            selections: 0,
        }
    }
}

impl Pairs {
    /// The slots of particle `i`.
    #[inline]
    pub(super) fn slots(&self, i: usize) -> Range<usize> {
        i * self.stride..i * self.stride + self.n[i] as usize
    }

    /// Sets the margin's share of the Verlet skin (0: the pairs inside the support only, selected
    /// again whenever a particle moved) and forgets the selection. Results do not depend on it
    /// (`tests/pairs.rs`); its cost does (`benches/elastic_block.rs`).
    pub fn set_margin_of_skin(&mut self, share: f64) {
        self.share = share;
        self.from = None;
    }

    /// How many times the pairs were selected.
    pub fn selections(&self) -> u64 {
        self.selections
    }

    /// Selects the pairs again where they may miss one at `pos` and `h` (reals followed by
    /// ghosts; the first `n_real` have lists), from `nb`'s lists, which are current.
    pub(super) fn refresh(&mut self, nb: &Neighbours, pos: &[[f64; 3]], h: &[f64], n_real: usize) {
        let covered = self.from == Some(nb.generation())
            && !moved_beyond(&pos[..n_real], &self.ref_pos, 0.5 * self.margin(nb));
        if !covered {
            self.select(nb, pos, h, n_real);
        }
    }

    /// The margin beyond the support, for `nb`'s skin.
    fn margin(&self, nb: &Neighbours) -> f64 {
        self.share * nb.skin()
    }

    /// Keeps each real particle's candidates within its pair support plus the margin, in list
    /// order; a pair whose distance is not a number stays in, as the passes' sums should see it.
    fn select(&mut self, nb: &Neighbours, pos: &[[f64; 3]], h: &[f64], n_real: usize) {
        self.stride = nb.stride().max(1);
        self.j.resize(n_real * self.stride, 0);
        self.n.resize(n_real, 0);
        let margin = self.margin(nb);
        self.j
            .par_chunks_mut(self.stride)
            .zip(self.n.par_iter_mut())
            .enumerate()
            .with_min_len(64)
            .for_each(|(i, (slots, n))| {
                let (pi, hi) = (pos[i], h[i]);
                let mut k = 0;
                for &j in nb.of(i) {
                    let x = sub(&pi, &pos[j as usize]);
                    let r2 = dot(&x, &x);
                    let reach = hi + h[j as usize] + margin;
                    slots[k] = j;
                    #[allow(clippy::neg_cmp_op_on_partial_ord)]
                    let kept = !(r2 >= reach * reach);
                    k += kept as usize;
                }
                *n = k as u32;
            });
        self.ref_pos.clear();
        self.ref_pos.extend_from_slice(&pos[..n_real]);
        self.from = Some(nb.generation());
        self.selections += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Particles 0 and 1 on the x axis, h = 1 (support 2), Verlet skin 0.4 (margin 0.025):
    /// the pairs of particle 0.
    fn pairs_of_0(p: &Pairs) -> Vec<u32> {
        p.j[p.slots(0)].to_vec()
    }

    #[test]
    fn a_pair_that_may_have_entered_the_support_is_selected_again() {
        let h = vec![1.0; 2];
        let mut pos = vec![[0.0; 3], [2.1, 0.0, 0.0]];
        let mut nb = Neighbours::default();
        nb.build(&pos, &h, 2, 0.4);
        let mut p = Pairs::default();
        p.refresh(&nb, &pos, &h, 2);
        // Beyond support and margin: a candidate, not a pair.
        assert_eq!(nb.of(0), &[1]);
        assert!(pairs_of_0(&p).is_empty());
        assert_eq!(p.selections(), 1);
        // Moved by less than half the margin: still covered, no selection.
        pos[1][0] -= 0.01;
        p.refresh(&nb, &pos, &h, 2);
        assert_eq!(p.selections(), 1);
        // Moved by more: selected again, and now inside the support plus the margin.
        pos[1][0] = 2.01;
        p.refresh(&nb, &pos, &h, 2);
        assert_eq!(p.selections(), 2);
        assert_eq!(pairs_of_0(&p), vec![1]);
        // A grown smoothing length may reach a candidate: the Verlet lists are stale, and the
        // pairs drawn from their rebuild hold it.
        pos[1][0] = 2.1;
        p.refresh(&nb, &pos, &h, 2);
        assert_eq!(p.selections(), 3);
        assert!(pairs_of_0(&p).is_empty());
        let grown = [1.1, 1.0];
        assert!(!nb.stale(&pos, &h) && nb.stale(&pos, &grown));
        nb.build(&pos, &grown, 2, 0.4);
        p.refresh(&nb, &pos, &grown, 2);
        assert_eq!(p.selections(), 4);
        assert_eq!(pairs_of_0(&p), vec![1]);
        // A position that is not a number counts as moved: lists and pairs are drawn up again,
        // the pair kept as the passes' sums should see it.
        let mut nan = pos.clone();
        nan[1][0] = f64::NAN;
        assert!(nb.stale(&nan, &grown));
        p.refresh(&nb, &nan, &grown, 2);
        assert_eq!(p.selections(), 5);
        assert_eq!(pairs_of_0(&p), vec![1]);
    }
}
