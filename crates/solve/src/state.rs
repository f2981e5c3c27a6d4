//! Particle state as structure of arrays, in the solver's (cell-sorted) order.
//!
//! `orig[i]` is the index particle `i` had in the input [`ParticleSet`]; frames are written in that
//! original order. Material history is one flat vector with per-particle offsets, so a particle
//! whose material keeps no history (elastic) stores nothing.

use crate::materials::Material;
use rcsph_exchange::tensor::Sym6;
use rcsph_exchange::{ParticleSet, Tag};
use serde::{Deserialize, Serialize};

/// Bits of [`State::flags`]; the same bits as `rcsph_exchange::frame::flag`.
pub use rcsph_exchange::frame::flag;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct State {
    pub pos: Vec<[f64; 3]>,
    pub vel: Vec<[f64; 3]>,
    /// Acceleration of the last force evaluation (the leapfrog carries it to the next step).
    pub acc: Vec<[f64; 3]>,
    /// Average-velocity (XSPH) correction added to the drift of rebar particles.
    pub xsph: Vec<[f64; 3]>,
    pub rho: Vec<f64>,
    pub h: Vec<f64>,
    pub mass: Vec<f64>,
    pub stress: Vec<Sym6>,
    pub strain: Vec<Sym6>,
    pub mat: Vec<u16>,
    pub tag: Vec<Tag>,
    pub clamp: Vec<u16>,
    pub flags: Vec<u8>,
    /// Material history, `history[hist_off[i]..hist_off[i + 1]]` for particle i.
    pub history: Vec<f64>,
    pub hist_off: Vec<usize>,
    pub pos0: Vec<[f64; 3]>,
    pub orig: Vec<u32>,
}

impl State {
    /// State of `set` with particles taken in the order `order` (a permutation of 0..n).
    pub fn from_particles(
        set: &ParticleSet,
        order: &[usize],
        h0: f64,
        materials: &[Box<dyn Material>],
    ) -> State {
        let n = set.len();
        let pick3 = |v: &[[f64; 3]]| order.iter().map(|&i| v[i]).collect::<Vec<_>>();
        let mut hist_off = Vec::with_capacity(n + 1);
        hist_off.push(0);
        for &i in order {
            let len = materials[set.material[i] as usize].history_len();
            hist_off.push(hist_off.last().unwrap() + len);
        }
        let mut history = vec![0.0; *hist_off.last().unwrap()];
        for (k, &i) in order.iter().enumerate() {
            materials[set.material[i] as usize]
                .init_history(&mut history[hist_off[k]..hist_off[k + 1]]);
        }
        State {
            pos: pick3(&set.position),
            vel: pick3(&set.velocity),
            acc: vec![[0.0; 3]; n],
            xsph: vec![[0.0; 3]; n],
            rho: order.iter().map(|&i| set.mass[i] / set.volume[i]).collect(),
            h: vec![h0; n],
            mass: order.iter().map(|&i| set.mass[i]).collect(),
            stress: vec![[0.0; 6]; n],
            strain: vec![[0.0; 6]; n],
            mat: order.iter().map(|&i| set.material[i]).collect(),
            tag: order.iter().map(|&i| set.tag[i]).collect(),
            clamp: order.iter().map(|&i| set.clamp[i]).collect(),
            flags: vec![0; n],
            history,
            hist_off,
            pos0: pick3(&set.position),
            orig: order.iter().map(|&i| i as u32).collect(),
        }
    }

    pub fn len(&self) -> usize {
        self.pos.len()
    }
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Scatters a per-particle array back into the input order.
    pub fn to_original<T: Copy + Default>(&self, v: &[T]) -> Vec<T> {
        let mut out = vec![T::default(); v.len()];
        for (i, &o) in self.orig.iter().enumerate() {
            out[o as usize] = v[i];
        }
        out
    }
}

/// Disjoint mutable access to each particle's history slice from several threads.
pub struct HistorySlices<'a> {
    ptr: *mut f64,
    off: &'a [usize],
    _borrow: std::marker::PhantomData<&'a mut [f64]>,
}

// SAFETY: the slices handed out by `get` are disjoint (offsets are non-decreasing), so sharing the
// base pointer between threads is sound as long as each particle index is used by one thread,
// which the per-particle parallel loops guarantee.
unsafe impl Send for HistorySlices<'_> {}
unsafe impl Sync for HistorySlices<'_> {}

impl<'a> HistorySlices<'a> {
    /// Every history slice of `history` (split by `off`) at once, for a parallel update.
    pub fn new(history: &'a mut [f64], off: &'a [usize]) -> Self {
        assert_eq!(
            off.last().copied(),
            Some(history.len()),
            "history offsets cover the history"
        );
        HistorySlices {
            ptr: history.as_mut_ptr(),
            off,
            _borrow: std::marker::PhantomData,
        }
    }

    /// The history of particle `i`.
    ///
    /// # Safety
    /// At most one live slice per index `i` at a time.
    #[allow(clippy::mut_from_ref)]
    pub unsafe fn get(&self, i: usize) -> &mut [f64] {
        let (a, b) = (self.off[i], self.off[i + 1]);
        std::slice::from_raw_parts_mut(self.ptr.add(a), b - a)
    }
}
