//! Neighbour search: a cell list with cells at least one support radius (plus skin) wide, and
//! per-particle candidate lists in preallocated buffers, reused through a Verlet skin.
//!
//! Every particle scans the 27 cells around its own in a fixed order and keeps the particles
//! within its pair support plus `skin`; its list is then sorted by index. Until some particle has
//! moved by more than `skin / 2` since the build, or a smoothing length has grown, every pair
//! inside the support is still in the lists; the passes draw from them the candidates within
//! the support and a thin margin (`passes::Pairs`), whose pairs outside the support add exact
//! zeros. Because lists are in index order and those zeros change no sum, the sums are the same
//! whichever step the lists were built at (a restart rebuilds them at once) and for any thread
//! count. Lists have a fixed stride; when a particle has more candidates than the stride, the
//! stride grows and the search runs again.

use crate::kernel::SUPPORT;
use rayon::prelude::*;

#[derive(Debug, Default)]
pub struct Neighbours {
    /// Slots per particle in `list`.
    stride: usize,
    count: Vec<u32>,
    list: Vec<u32>,
    cell_of: Vec<u32>,
    /// `cell_start[c]..cell_start[c + 1]` indexes `cell_items` for cell c.
    cell_start: Vec<u32>,
    cell_items: Vec<u32>,
    /// Fill position per cell during the counting sort.
    cell_cursor: Vec<u32>,
    /// `(x, y, z, h)` of `cell_items[k]` at `k`: the candidate scan reads memory in order.
    cell_xyzh: Vec<[f64; 4]>,
    /// Candidates of another body, moved out of `list` by [`Neighbours::split_bodies`]: slots
    /// `i * stride .. i * stride + cross_count[i]` (empty unless bodies are split).
    cross: Vec<u32>,
    cross_count: Vec<u32>,
    /// Positions and smoothing lengths of the real particles at the last build, and the skin of
    /// that build.
    ref_pos: Vec<[f64; 3]>,
    ref_h: Vec<f64>,
    skin: f64,
    /// Counts the builds and body splits, so that a list drawn from these
    /// ([`crate::passes::Pairs`]) knows when they changed under it.
    generation: u64,
    /// Coordinates for the grid's bulk box (reused between builds).
    scratch: Vec<f64>,
}

/// A uniform grid over a bounding box.
#[derive(Debug, Clone, Copy)]
struct Grid {
    origin: [f64; 3],
    inv_cell: f64,
    dims: [usize; 3],
}

/// The box of the finite positions (a non-finite one is left to the solver's guard); the
/// origin's point when there are none.
fn bounding_box(pos: &[[f64; 3]]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in pos {
        for k in 0..3 {
            if p[k].is_finite() {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
    }
    for k in 0..3 {
        if lo[k] > hi[k] {
            (lo[k], hi[k]) = (0.0, 0.0);
        }
    }
    (lo, hi)
}

impl Grid {
    /// Cells of side `min_cell` over the box of `pos`; when a few far-flung particles (debris)
    /// would make that more than a few cells per particle, over the box of the bulk instead, with
    /// the outliers in the edge cells; only when the bulk itself is that sparse, coarser cells.
    /// `scratch` is reused between builds.
    fn cover(pos: &[[f64; 3]], min_cell: f64, scratch: &mut Vec<f64>) -> Grid {
        let max_cells = 4 * pos.len() + 64;
        let (lo, hi) = bounding_box(pos);
        if let Some(g) = Grid::fit(lo, hi, min_cell, max_cells) {
            return g;
        }
        // Trim the k lowest and k highest coordinates on each axis. Clamping a particle into
        // the grid (`coords`) moves each of its cell coordinates towards the grid, never apart
        // from those of a particle within one cell of it, so the 27-cell scan still finds every
        // candidate: the lists are unchanged, only cheaper to find.
        let n = pos.len();
        for k in [n / 1000, n / 100, n / 10] {
            if k == 0 {
                continue;
            }
            let (mut tlo, mut thi) = ([0.0; 3], [0.0; 3]);
            for a in 0..3 {
                scratch.clear();
                scratch.extend(pos.iter().map(|p| p[a]).filter(|x| x.is_finite()));
                if scratch.len() <= 2 * k {
                    return Grid::coarsened(lo, hi, min_cell, max_cells);
                }
                let m = scratch.len();
                tlo[a] = *scratch.select_nth_unstable_by(k, f64::total_cmp).1;
                thi[a] = *scratch.select_nth_unstable_by(m - 1 - k, f64::total_cmp).1;
            }
            if let Some(g) = Grid::fit(tlo, thi, min_cell, max_cells) {
                return g;
            }
        }
        Grid::coarsened(lo, hi, min_cell, max_cells)
    }

    /// Cells of side `cell` over `[lo, hi]`, unless that makes more than `max_cells`.
    fn fit(lo: [f64; 3], hi: [f64; 3], cell: f64, max_cells: usize) -> Option<Grid> {
        let dims = [0, 1, 2].map(|k| ((hi[k] - lo[k]) / cell).floor() as usize + 1);
        let fits = dims
            .iter()
            .try_fold(1usize, |a, &d| a.checked_mul(d))
            .is_some_and(|c| c <= max_cells);
        fits.then(|| Grid {
            origin: lo,
            inv_cell: 1.0 / cell,
            dims,
        })
    }

    /// The finest cells, from `min_cell` up by factors of 1.5, that cover `[lo, hi]` in at most
    /// `max_cells`.
    fn coarsened(lo: [f64; 3], hi: [f64; 3], min_cell: f64, max_cells: usize) -> Grid {
        let mut cell = min_cell;
        loop {
            if let Some(g) = Grid::fit(lo, hi, cell, max_cells) {
                return g;
            }
            cell *= 1.5;
        }
    }

    #[inline]
    fn coords(&self, p: &[f64; 3]) -> [usize; 3] {
        [0, 1, 2]
            // `as` saturates: a particle below the grid (an outlier) lands in cell 0.
            .map(|k| (((p[k] - self.origin[k]) * self.inv_cell) as usize).min(self.dims[k] - 1))
    }
    #[inline]
    fn linear(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }
    fn n_cells(&self) -> usize {
        self.dims.iter().product()
    }
}

/// Whether a point of `pos` lies farther than `dist` from its place in `reference` (the two of
/// equal length); a position that is not a number counts as moved, so that lists drawn up
/// before it are drawn up again with it. A pair's distance changes by at most the sum of its
/// particles' displacements, so lists built with a skin of twice `dist` still hold every pair.
pub(crate) fn moved_beyond(pos: &[[f64; 3]], reference: &[[f64; 3]], dist: f64) -> bool {
    let lim = dist * dist;
    pos.par_iter()
        .zip(reference.par_iter())
        .with_min_len(4096)
        .any(|(p, q)| {
            let d = [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
            #[allow(clippy::neg_cmp_op_on_partial_ord)]
            let moved = !(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= lim);
            moved
        })
}

/// The permutation that sorts particles by cell (cells of side `cell`), stable in index order:
/// neighbours then sit close in memory.
pub fn cell_order(pos: &[[f64; 3]], cell: f64) -> Vec<usize> {
    let g = Grid::cover(pos, cell, &mut Vec::new());
    let mut order: Vec<usize> = (0..pos.len()).collect();
    order.sort_by_key(|&i| g.linear(g.coords(&pos[i])));
    order
}

impl Neighbours {
    /// Forgets the last build, so that the next step searches afresh.
    pub fn invalidate(&mut self) {
        self.ref_pos.clear();
    }

    /// Whether the lists may miss a pair at the real particles' positions `pos` and smoothing
    /// lengths `h`: a particle has moved by more than half the skin since the last build, or a
    /// smoothing length has grown (always true before the first build). The ghosts move and
    /// keep their lengths with their sources.
    pub fn stale(&self, pos: &[[f64; 3]], h: &[f64]) -> bool {
        if self.ref_pos.len() != pos.len() || self.ref_h.len() != h.len() {
            return true;
        }
        let grew = h
            .par_iter()
            .zip(self.ref_h.par_iter())
            .with_min_len(4096)
            // Grown, or not a number.
            .any(|(a, b)| a.partial_cmp(b).is_none_or(|o| o.is_gt()));
        grew || moved_beyond(pos, &self.ref_pos, 0.5 * self.skin)
    }

    /// Rebuilds the lists of the first `n_real` particles of `pos` (the rest are ghosts: they are
    /// found as neighbours but get no list). The candidates of i are the j with
    /// `|x_ij| < h_i + h_j + skin`, where `h_i + h_j` is the support `2 h_ab` of the pair.
    pub fn build(&mut self, pos: &[[f64; 3]], h: &[f64], n_real: usize, skin: f64) {
        let h_max = h.iter().fold(0.0f64, |a, &b| a.max(b));
        let grid = Grid::cover(pos, SUPPORT * h_max + skin, &mut self.scratch);
        self.skin = skin;
        self.generation += 1;
        self.cross_count.clear();
        self.ref_pos.clear();
        self.ref_pos.extend_from_slice(&pos[..n_real]);
        self.ref_h.clear();
        self.ref_h.extend_from_slice(&h[..n_real]);
        self.cell_of.clear();
        self.cell_of
            .extend(pos.iter().map(|p| grid.linear(grid.coords(p)) as u32));
        // Counting sort of particle indices by cell; stable, so each cell lists ascending indices.
        let nc = grid.n_cells();
        self.cell_start.clear();
        self.cell_start.resize(nc + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..nc {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.cell_items.clear();
        self.cell_items.resize(pos.len(), 0);
        self.cell_cursor.clear();
        self.cell_cursor.extend_from_slice(&self.cell_start[..nc]);
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut self.cell_cursor[c as usize];
            self.cell_items[*slot as usize] = i as u32;
            *slot += 1;
        }
        self.cell_xyzh.clear();
        self.cell_xyzh.extend(self.cell_items.iter().map(|&j| {
            let (p, hj) = (pos[j as usize], h[j as usize]);
            [p[0], p[1], p[2], hj]
        }));
        if self.stride == 0 {
            self.stride = 64;
        }
        loop {
            self.count.clear();
            self.count.resize(n_real, 0);
            self.list.resize(n_real * self.stride, 0);
            let stride = self.stride;
            let (cell_start, cell_items, xyzh) =
                (&self.cell_start, &self.cell_items, &self.cell_xyzh);
            self.list
                .par_chunks_mut(stride)
                .zip(self.count.par_iter_mut())
                .enumerate()
                .with_min_len(128)
                .for_each(|(i, (slots, count))| {
                    let pi = pos[i];
                    let hi = h[i];
                    let c = grid.coords(&pi);
                    let mut k = 0usize;
                    // For each (z, y) row the three x-neighbour cells are contiguous in
                    // `cell_items`, so one range covers them in the same order.
                    let x0 = c[0].saturating_sub(1);
                    let x1 = (c[0] + 1).min(grid.dims[0] - 1);
                    for z in c[2].saturating_sub(1)..=(c[2] + 1).min(grid.dims[2] - 1) {
                        for y in c[1].saturating_sub(1)..=(c[1] + 1).min(grid.dims[1] - 1) {
                            let a = cell_start[grid.linear([x0, y, z])] as usize;
                            let b = cell_start[grid.linear([x1, y, z]) + 1] as usize;
                            for (&j, q) in cell_items[a..b].iter().zip(&xyzh[a..b]) {
                                let j = j as usize;
                                let d = [pi[0] - q[0], pi[1] - q[1], pi[2] - q[2]];
                                let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                                let s = hi + q[3] + skin;
                                if r2 < s * s && j != i {
                                    if k < stride {
                                        slots[k] = j as u32;
                                    }
                                    k += 1;
                                }
                            }
                        }
                    }
                    if k <= stride {
                        slots[..k].sort_unstable();
                    }
                    *count = k as u32;
                });
            let most = self.count.iter().copied().max().unwrap_or(0) as usize;
            if most <= self.stride {
                return;
            }
            self.stride = most + most / 4 + 8;
        }
    }

    /// Moves each real particle's candidates of another body (`body[j] != body[i]`, `body` over
    /// reals and ghosts) out of its list into its contact list, both kept in index order: the
    /// SPH passes then never see a pair across bodies, and body contact reads [`Self::across`].
    pub fn split_bodies(&mut self, body: &[u16]) {
        let (n, stride) = (self.count.len(), self.stride);
        self.generation += 1;
        self.cross.resize(n * stride, 0);
        self.cross_count.clear();
        self.cross_count.resize(n, 0);
        (
            self.list.par_chunks_mut(stride),
            self.count.par_iter_mut(),
            self.cross.par_chunks_mut(stride),
            self.cross_count.par_iter_mut(),
        )
            .into_par_iter()
            .enumerate()
            .with_min_len(128)
            .for_each(|(i, (slots, count, cross, cross_count))| {
                let (mut keep, mut moved) = (0, 0);
                for s in 0..*count as usize {
                    let j = slots[s];
                    if body[j as usize] == body[i] {
                        slots[keep] = j;
                        keep += 1;
                    } else {
                        cross[moved] = j;
                        moved += 1;
                    }
                }
                *count = keep as u32;
                *cross_count = moved as u32;
            });
    }

    /// Candidates of particle `i` in other bodies, in index order (after [`Self::split_bodies`]).
    #[inline]
    pub fn across(&self, i: usize) -> &[u32] {
        match self.cross_count.get(i) {
            Some(&c) => &self.cross[i * self.stride..i * self.stride + c as usize],
            None => &[],
        }
    }

    /// The skin of the last build.
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// Changes with every build and body split: equal generations mean equal lists.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Slots per particle: no particle has more candidates.
    pub fn stride(&self) -> usize {
        self.stride
    }

    /// Candidates of particle `i` in increasing index order (a superset of its neighbours).
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.list[i * self.stride..i * self.stride + self.count[i] as usize]
    }

    /// Number of (ordered) candidate pairs in the lists.
    pub fn pair_count(&self) -> u64 {
        self.count.iter().map(|&c| c as u64).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every j within the pair support `h_i + h_j` of particle i, in index order.
    fn brute_force(pos: &[[f64; 3]], h: &[f64], i: usize) -> Vec<u32> {
        (0..pos.len())
            .filter(|&j| j != i)
            .filter(|&j| {
                let d: f64 = (0..3).map(|k| (pos[i][k] - pos[j][k]).powi(2)).sum();
                d < (h[i] + h[j]).powi(2)
            })
            .map(|j| j as u32)
            .collect()
    }

    #[test]
    fn matches_brute_force() {
        // A jittered lattice with varied smoothing lengths.
        let mut pos = Vec::new();
        let mut h = Vec::new();
        let mut s = 12345u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for i in 0..9 {
            for j in 0..7 {
                for k in 0..5 {
                    pos.push([
                        i as f64 + 0.3 * rnd(),
                        j as f64 + 0.3 * rnd(),
                        k as f64 + 0.3 * rnd(),
                    ]);
                    h.push(1.0 + 0.5 * rnd());
                }
            }
        }
        let mut nb = Neighbours::default();
        nb.build(&pos, &h, pos.len() - 10, 0.0);
        for i in 0..pos.len() - 10 {
            assert_eq!(nb.of(i), &brute_force(&pos, &h, i)[..], "particle {i}");
        }
    }

    /// Splitting by body partitions each list exactly: the same-body candidates stay, in order,
    /// the others move to the contact list, in order, and nothing is lost or duplicated.
    #[test]
    fn split_bodies_partitions_each_list() {
        let mut pos = Vec::new();
        for i in 0..8 {
            for j in 0..5 {
                for k in 0..4 {
                    pos.push([i as f64, j as f64 + 0.1 * i as f64, k as f64]);
                }
            }
        }
        let h = vec![0.8; pos.len()];
        let body: Vec<u16> = pos
            .iter()
            .map(|p| u16::from(p[0] > 3.5) + u16::from(p[2] > 2.5))
            .collect();
        let mut nb = Neighbours::default();
        let n_real = pos.len() - 6;
        nb.build(&pos, &h, n_real, 0.1);
        let before: Vec<Vec<u32>> = (0..n_real).map(|i| nb.of(i).to_vec()).collect();
        assert!(nb.across(0).is_empty(), "no contact list before a split");
        nb.split_bodies(&body);
        let mut moved = 0;
        for (i, all) in before.iter().enumerate() {
            let same: Vec<u32> = all
                .iter()
                .copied()
                .filter(|&j| body[j as usize] == body[i])
                .collect();
            let other: Vec<u32> = all
                .iter()
                .copied()
                .filter(|&j| body[j as usize] != body[i])
                .collect();
            assert_eq!(nb.of(i), &same[..], "particle {i}");
            assert_eq!(nb.across(i), &other[..], "particle {i}");
            moved += other.len();
        }
        assert!(moved > 0);
        // A fresh build forgets the split.
        nb.build(&pos, &h, n_real, 0.1);
        assert_eq!(nb.of(0), &before[0][..]);
        assert!(nb.across(0).is_empty());
    }
    /// A few particles thrown far out (debris) neither coarsen the cells of the bulk nor lose a
    /// pair: two clusters a kilometre off on either side, each a group of mutual neighbours, are
    /// clamped into the edge cells and still found, and the lattice keeps cells of the support.
    #[test]
    fn far_flung_particles_keep_fine_cells_and_every_pair() {
        let mut pos = Vec::new();
        for i in 0..20 {
            for j in 0..20 {
                for k in 0..10 {
                    pos.push([i as f64, j as f64, k as f64]);
                }
            }
        }
        for c in [[1.0e3, 3.0, 2.0], [-2.0e3, -5.0e2, 7.0e2]] {
            for d in 0..3 {
                pos.push([c[0] + 0.5 * d as f64, c[1], c[2] + 0.25 * d as f64]);
            }
        }
        let h = vec![0.7; pos.len()];
        let g = Grid::cover(&pos, 1.4, &mut Vec::new());
        assert_eq!(g.inv_cell, 1.0 / 1.4, "cells of the support, not coarsened");
        assert!(g.n_cells() <= 4 * pos.len() + 64);
        let mut nb = Neighbours::default();
        nb.build(&pos, &h, pos.len(), 0.0);
        for i in 0..pos.len() {
            assert_eq!(nb.of(i), &brute_force(&pos, &h, i)[..], "particle {i}");
        }
        let n = pos.len();
        assert_eq!(
            nb.of(n - 1),
            &[n as u32 - 3, n as u32 - 2],
            "the far cluster's pairs"
        );
        // Without the lattice, the sparse set still gets a grid (coarsened) and its pairs.
        let sparse = &pos[4000..];
        let g = Grid::cover(sparse, 1.4, &mut Vec::new());
        assert!(g.n_cells() <= 4 * sparse.len() + 64);
        nb.build(sparse, &h[4000..], sparse.len(), 0.0);
        assert_eq!(nb.of(0), &[1, 2]);
    }
}
