//! The two neighbour passes of a step, each a parallel gather: every particle sums over its own
//! neighbours in list order and writes only its own outputs, so there are no locks or atomics and
//! the result does not depend on the thread count.
//!
//! Pass 1 (rates) gives the density rate, the velocity gradient and the average-velocity
//! correction; pass 2 (accelerations) the stress, viscosity and artificial-stress forces. Pass 1
//! skips the candidates of the Verlet lists that lie outside the pair support `h_a + h_b` and
//! keeps the pairs inside it, with their kernel-gradient factors, in [`Pairs`]; pass 2 runs at the
//! same positions and smoothing lengths and reads them back instead of filtering and evaluating
//! the kernel again (docs/performance.md). With `numerics.kernel_correction` pass 1 also sums the
//! moment matrix and corrects the velocity gradient, and pass 2 takes the stresses through the
//! same correction (`equations::kernel_correction`). The switches are const generics, so a term
//! that is off costs nothing in the loop.

use crate::equations::{
    artificial_stress, average_velocity, continuity, dot, kernel_correction, momentum, sub,
    velocity_gradient, viscosity,
};
use crate::kernel;
use crate::neighbours::Neighbours;
use rayon::prelude::*;
use rcsph_exchange::tensor::Sym6;
use rcsph_exchange::Tag;

/// Per-particle inputs of the passes over real particles followed by ghosts.
pub struct Ext<'a> {
    pub pos: &'a [[f64; 3]],
    pub vel: &'a [[f64; 3]],
    pub rho: &'a [f64],
    pub h: &'a [f64],
    pub mass: &'a [f64],
    /// `m / rho` (pass 1 only; empty in pass 2).
    pub vol: &'a [f64],
    /// Sound speed.
    pub c: &'a [f64],
    /// `sigma / rho^2`.
    pub sr2: &'a [Sym6],
    /// Artificial-stress tensors `R` (empty when off).
    pub rs: &'a [Sym6],
    /// `sigma B / rho^2` of the corrected gradient (pass 2; empty when the correction is off).
    pub pr2: &'a [[f64; 9]],
}

/// Outputs of pass 1 for the real particles.
pub struct Rates<'a> {
    pub drho: &'a mut [f64],
    pub lgrad: &'a mut [[f64; 9]],
    pub xsph: &'a mut [[f64; 3]],
    /// Neighbours inside the support.
    pub count: &'a mut [u32],
    /// The gradient correction `B`, one per real particle, written only when the correction is on
    /// (`lgrad` is then corrected with it). Kept allocated when off, so that the pass allocates
    /// nothing per step.
    pub corr: &'a mut [[f64; 9]],
}

const MIN_LEN: usize = 64;

/// The pairs of pass 1 inside their support, in list order, for pass 2 of the same step: for
/// particle i, slots `i * stride .. i * stride + count[i]` hold the neighbour and the factor `f`
/// of `grad_i W_ij = f x_ij`. Buffers grow with the Verlet stride and are reused every step.
#[derive(Debug, Default)]
pub struct Pairs {
    stride: usize,
    j: Vec<u32>,
    f: Vec<f64>,
}

impl Pairs {
    fn prepare(&mut self, n: usize, stride: usize) {
        self.stride = stride.max(1);
        self.j.resize(n * self.stride, 0);
        self.f.resize(n * self.stride, 0.0);
    }
}

/// Kernel of a pair inside its support (pass 1).
struct Pair {
    /// `x_ab = x_a - x_b`.
    x: [f64; 3],
    /// `W_ab`; zero unless asked for.
    w: f64,
    /// `grad_a W_ab`.
    grad: [f64; 3],
    /// `grad_a W_ab = f x_ab`.
    f: f64,
}

/// The pair of particle a (at `pa`, smoothing length `ha`) with candidate b, or None when b lies
/// outside the support `h_a + h_b`. `with_w` also evaluates the kernel value.
#[inline(always)]
fn pair(e: &Ext, pa: &[f64; 3], ha: f64, b: usize, with_w: bool) -> Option<Pair> {
    let x = sub(pa, &e.pos[b]);
    let r2 = dot(&x, &x);
    let support = ha + e.h[b];
    if r2 >= support * support {
        return None;
    }
    let r = r2.sqrt();
    let h_ab = 0.5 * support;
    // Pass 2 reads `f` back from `Pairs`, so both passes see the same gradient of a pair.
    let f = kernel::grad_factor(r, h_ab);
    let w = if with_w { kernel::w(r, h_ab) } else { 0.0 };
    Some(Pair {
        x,
        w,
        grad: [f * x[0], f * x[1], f * x[2]],
        f,
    })
}

/// Pass 1. `xsph = Some((psi, tags))` switches the average velocity on for rebar particles;
/// `correct` the corrected gradient. The pairs inside the support go to `pairs` (their number to
/// `out.count`) for pass 2.
pub fn rates(
    nb: &Neighbours,
    e: &Ext,
    out: Rates,
    xsph: Option<(f64, &[Tag])>,
    correct: bool,
    pairs: &mut Pairs,
) {
    pairs.prepare(out.count.len(), nb.stride());
    match (xsph, correct) {
        (Some((psi, tags)), false) => rates_impl::<true, false>(nb, e, out, psi, tags, pairs),
        (None, false) => rates_impl::<false, false>(nb, e, out, 0.0, &[], pairs),
        (Some((psi, tags)), true) => rates_impl::<true, true>(nb, e, out, psi, tags, pairs),
        (None, true) => rates_impl::<false, true>(nb, e, out, 0.0, &[], pairs),
    }
}

fn rates_impl<const XSPH: bool, const CORR: bool>(
    nb: &Neighbours,
    e: &Ext,
    out: Rates,
    psi: f64,
    tags: &[Tag],
    pairs: &mut Pairs,
) {
    let stride = pairs.stride;
    out.drho
        .par_iter_mut()
        .zip(out.lgrad.par_iter_mut())
        .zip(out.xsph.par_iter_mut())
        .zip(out.count.par_iter_mut())
        .zip(pairs.j.par_chunks_mut(stride))
        .zip(pairs.f.par_chunks_mut(stride))
        .zip(out.corr.par_iter_mut())
        .enumerate()
        .with_min_len(MIN_LEN)
        .for_each(|(i, ((((((drho, l), xs), count), pj), pf), b))| {
            let (pi, vi, hi) = (e.pos[i], e.vel[i], e.h[i]);
            let smooth = XSPH && tags[i].is_rebar();
            let mut d = 0.0;
            let mut lg = [0.0; 9];
            let mut mm = [0.0; 9];
            let mut s = [0.0; 3];
            let mut k = 0u32;
            for &j in nb.of(i) {
                let j = j as usize;
                let Some(Pair { x, w, grad, f }) = pair(e, &pi, hi, j, smooth) else {
                    continue;
                };
                pj[k as usize] = j as u32;
                pf[k as usize] = f;
                k += 1;
                let v = sub(&vi, &e.vel[j]);
                let mj = e.mass[j];
                let vol = e.vol[j];
                d += continuity::density_rate(mj, &v, &grad);
                // Weight m_b, divided by rho_a below: the work conjugate of the momentum
                // equation (docs/model.md section 12), not METHOD.md's m_b/rho_b.
                velocity_gradient::accumulate(&mut lg, mj, &v, &grad);
                if CORR {
                    // The moment matrix is the same sum with x_ab for v_ab.
                    velocity_gradient::accumulate(&mut mm, mj, &x, &grad);
                }
                if smooth {
                    let t = average_velocity::term(vol, &v, w);
                    for k in 0..3 {
                        s[k] += t[k];
                    }
                }
            }
            *drho = d;
            *count = k;
            let inv_rho = 1.0 / e.rho[i];
            *l = lg.map(|x| x * inv_rho);
            if CORR {
                *b = kernel_correction::correction(&mm.map(|x| x * inv_rho));
                *l = kernel_correction::mul(l, b);
            }
            *xs = if smooth {
                [psi * s[0], psi * s[1], psi * s[2]]
            } else {
                [0.0; 3]
            };
        });
}

/// Settings of pass 2.
#[derive(Debug, Clone, Copy)]
pub struct ForceModel {
    pub alpha: f64,
    pub beta: f64,
    /// `(W(dx), n)` when the artificial stress is on.
    pub artificial_stress: Option<(f64, f64)>,
}

/// Pass 2: SPH acceleration of each real particle, and its powers `[viscous, artificial]`: its
/// share `sum_b m_a m_b Pi v_ab.grad / 2` of the viscous dissipation rate, and the power
/// `m_a v_a . a_R` of the artificial-stress force on it (zero when that is off).
/// `pairs` and `count` are pass 1's of the same step.
pub fn accelerations(
    pairs: &Pairs,
    count: &[u32],
    e: &Ext,
    m: ForceModel,
    acc: &mut [[f64; 3]],
    visc: &mut [[f64; 2]],
) {
    let corr = !e.pr2.is_empty();
    match (m.artificial_stress, corr) {
        (Some((w_dx, n)), false) => acc_impl::<true, false>(pairs, count, e, m, w_dx, n, acc, visc),
        (None, false) => acc_impl::<false, false>(pairs, count, e, m, 1.0, 0.0, acc, visc),
        (Some((w_dx, n)), true) => acc_impl::<true, true>(pairs, count, e, m, w_dx, n, acc, visc),
        (None, true) => acc_impl::<false, true>(pairs, count, e, m, 1.0, 0.0, acc, visc),
    }
}

#[allow(clippy::too_many_arguments)]
fn acc_impl<const AS: bool, const CORR: bool>(
    pairs: &Pairs,
    count: &[u32],
    e: &Ext,
    m: ForceModel,
    w_dx: f64,
    n_exp: f64,
    acc: &mut [[f64; 3]],
    visc: &mut [[f64; 2]],
) {
    acc.par_iter_mut()
        .zip(visc.par_iter_mut())
        .enumerate()
        .with_min_len(MIN_LEN)
        .for_each(|(i, (a_out, p_out))| {
            let (pi, vi, hi, si, ci, rhoi) =
                (e.pos[i], e.vel[i], e.h[i], e.sr2[i], e.c[i], e.rho[i]);
            let mut a = [0.0; 3];
            let mut a_r = [0.0; 3];
            let mut power = 0.0;
            let slots = i * pairs.stride..i * pairs.stride + count[i] as usize;
            for (&j, &f) in pairs.j[slots.clone()].iter().zip(&pairs.f[slots]) {
                let j = j as usize;
                let x = sub(&pi, &e.pos[j]);
                let r2 = dot(&x, &x);
                let h_ab = 0.5 * (hi + e.h[j]);
                let grad = [f * x[0], f * x[1], f * x[2]];
                let w = if AS { kernel::w(r2.sqrt(), h_ab) } else { 0.0 };
                let v = sub(&vi, &e.vel[j]);
                // Artificial stress `R_ab f^n` of the pair and its acceleration.
                let mut r = [0.0; 6];
                let mut dr = [0.0; 3];
                if AS {
                    let fac = artificial_stress::pair_factor(w, w_dx, n_exp);
                    let (ri, rj) = (&e.rs[i], &e.rs[j]);
                    for k in 0..6 {
                        r[k] = fac * (ri[k] + rj[k]);
                    }
                    dr = momentum::acceleration(e.mass[j], &r, 0.0, &grad);
                    for k in 0..3 {
                        a_r[k] += dr[k];
                    }
                }
                let vx = dot(&v, &x);
                let p = viscosity::pi(
                    m.alpha,
                    m.beta,
                    vx,
                    r2,
                    h_ab,
                    0.5 * (ci + e.c[j]),
                    0.5 * (rhoi + e.rho[j]),
                );
                let mj = e.mass[j];
                let da = if CORR {
                    // The stresses through the corrected gradient; viscosity and artificial
                    // stress keep the plain one (the viscous term stays dissipative pair by pair).
                    let mut da =
                        kernel_correction::acceleration(mj, &e.pr2[i], &e.pr2[j], p, &grad);
                    for k in 0..3 {
                        da[k] += dr[k];
                    }
                    da
                } else {
                    let sj = &e.sr2[j];
                    let mut s = [0.0; 6];
                    for k in 0..6 {
                        s[k] = si[k] + sj[k];
                        if AS {
                            s[k] += r[k];
                        }
                    }
                    momentum::acceleration(mj, &s, p, &grad)
                };
                for k in 0..3 {
                    a[k] += da[k];
                }
                if p != 0.0 {
                    power += mj * p * dot(&v, &grad);
                }
            }
            *a_out = a;
            let p_r = if AS { e.mass[i] * dot(&vi, &a_r) } else { 0.0 };
            *p_out = [0.5 * e.mass[i] * power, p_r];
        });
}
