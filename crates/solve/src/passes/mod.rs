//! The two neighbour passes of a step, each a parallel gather: every particle sums over its own
//! neighbours in list order and writes only its own outputs, so there are no locks or atomics and
//! the result does not depend on the thread count.
//!
//! Pass 1 (rates) gives the density rate, the velocity gradient and the average-velocity
//! correction; pass 2 (accelerations) the stress, viscosity and artificial-stress forces. Both
//! run over [`Pairs`]: the Verlet candidates within the pair support `h_a + h_b` plus a thin
//! margin, whose pairs outside the support add exact zeros (`pairs`). Pass 2 runs at the same
//! positions and smoothing lengths as pass 1 and evaluates each pair's kernel gradient again,
//! to the same bits, which costs less than storing it in pass 1 and reading it back
//! (docs/performance.md). `volume` picks the volume form of the stress term with
//! its conjugate velocity gradient and continuity equation (`numerics.stress_form`, docs/model.md
//! 20) over METHOD.md's density form. With `numerics.kernel_correction` pass 1 also sums the
//! moment matrix and corrects the velocity gradient, and pass 2 takes the stresses through the
//! same correction (`equations::kernel_correction`). The switches are const generics, so a term
//! that is off costs nothing in the loop.
//!
//! This module holds the scalar passes, the reference; `lanes` evaluates the same sums four
//! particles at a time in AVX2 where the CPU has it, with the same results bit for bit
//! ([`Code`]).

#[cfg(target_arch = "x86_64")]
mod lanes;
mod pairs;

pub use pairs::Pairs;

use crate::equations::{
    artificial_stress, average_velocity, bar_line, continuity, dot, hourglass, kernel_correction,
    momentum, sub, velocity_gradient, viscosity,
};
use crate::kernel;
use crate::neighbours::Neighbours;
use rayon::prelude::*;
use rcsph_exchange::tensor::Sym6;
use rcsph_exchange::Tag;

/// Which code evaluates the passes. All give the same results bit for bit. `Avx2` runs where the
/// CPU has AVX2, `Avx512Vl` (the same four lanes with 32 vector registers) where it also has
/// AVX-512VL; where the CPU lacks what is asked for, and with the corrected gradient, the scalar
/// code runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Code {
    Scalar,
    Avx2,
    Avx512Vl,
}

impl Code {
    /// The fastest code this CPU runs.
    pub fn fastest() -> Code {
        #[cfg(target_arch = "x86_64")]
        if lanes::wide_available() {
            return Code::Avx512Vl;
        }
        #[cfg(target_arch = "x86_64")]
        if lanes::available() {
            return Code::Avx2;
        }
        Code::Scalar
    }

    /// The code that runs the two neighbour passes when this one is asked for (its name in
    /// `summary.json`): `avx2` or `avx512vl` where asked for and available; the corrected gradient
    /// makes both passes scalar, the bars' own line strain (`model.bar_strain = "line"`) the
    /// force pass.
    pub fn ran(self, corrected: bool, bar_lines: bool) -> &'static str {
        let wide = self.wide();
        match (
            self.rates_in_lanes(corrected),
            self.forces_in_lanes(corrected, bar_lines),
        ) {
            (true, true) if wide => "avx512vl",
            (true, true) => "avx2",
            (true, false) if wide => "avx512vl rates, scalar forces",
            (true, false) => "avx2 rates, scalar forces",
            _ => "scalar",
        }
    }

    /// Whether pass 1 runs in lanes: they have no corrected gradient.
    fn rates_in_lanes(self, corrected: bool) -> bool {
        self.lanes() && !corrected
    }

    /// Whether pass 2 runs in lanes: they have neither the corrected gradient nor the bars'
    /// line strain.
    fn forces_in_lanes(self, corrected: bool, bar_lines: bool) -> bool {
        self.rates_in_lanes(corrected) && !bar_lines
    }

    /// Whether the lanes run: asked for and available.
    fn lanes(self) -> bool {
        #[cfg(target_arch = "x86_64")]
        match self {
            Code::Avx2 => return lanes::available(),
            Code::Avx512Vl => return lanes::wide_available(),
            Code::Scalar => {}
        }
        false
    }

    /// Whether the lanes run in their wide build (`Avx512Vl`, available).
    fn wide(self) -> bool {
        self == Code::Avx512Vl && self.lanes()
    }
}

/// Calls `f::<A, B, C>(args)` with the three runtime flags as const generics, so that each
/// switch of a pass is compiled out where it is off.
macro_rules! const_dispatch {
    (($a:expr, $b:expr, $c:expr), $f:ident($($arg:expr),*)) => {
        match ($a, $b, $c) {
            (true, true, true) => $f::<true, true, true>($($arg),*),
            (true, true, false) => $f::<true, true, false>($($arg),*),
            (true, false, true) => $f::<true, false, true>($($arg),*),
            (true, false, false) => $f::<true, false, false>($($arg),*),
            (false, true, true) => $f::<false, true, true>($($arg),*),
            (false, true, false) => $f::<false, true, false>($($arg),*),
            (false, false, true) => $f::<false, false, true>($($arg),*),
            (false, false, false) => $f::<false, false, false>($($arg),*),
        }
    };
}

/// Calls `f::<A, B>(args)` with two runtime flags as const generics (the lanes' switches).
#[cfg(target_arch = "x86_64")]
macro_rules! const_dispatch2 {
    (($a:expr, $b:expr), $($f:ident)::+($($arg:expr),*)) => {
        match ($a, $b) {
            (true, true) => $($f)::+::<true, true>($($arg),*),
            (true, false) => $($f)::+::<true, false>($($arg),*),
            (false, true) => $($f)::+::<false, true>($($arg),*),
            (false, false) => $($f)::+::<false, false>($($arg),*),
        }
    };
}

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
    /// The stress factor of pass 2: `sigma / rho^2` in the density form, `sigma / rho` in the
    /// volume form (`numerics.stress_form`).
    pub sfac: &'a [Sym6],
    /// `1 / rho` (pass 2 of the volume form; empty otherwise).
    pub irho: &'a [f64],
    /// Artificial-stress tensors `R` (empty when off).
    pub rs: &'a [Sym6],
    /// `sfac B` of the corrected gradient (pass 2; empty when the correction is off).
    pub pr2: &'a [[f64; 9]],
    /// Under `model.bar_strain = "line"` (else both empty): each particle's bar group (0: not a
    /// bar of its own) and, in pass 2, its axial correction `c` (`equations::bar_line`).
    pub group: &'a [u8],
    pub line_c: &'a [f64],
}

/// Inputs of the bars' hourglass control (`equations::hourglass`).
#[derive(Clone, Copy)]
pub struct Hourglass<'a> {
    pub gamma: f64,
    /// Bar group of reals and ghosts (0: not a bar; else 1 + its material instance, so that
    /// the two particles of a pair share one axis and each finds the other: a link's legs are
    /// instances of their own, and a corner pair between two legs is no pair here).
    pub group: &'a [u32],
    /// Each real particle's bar axis (unit; zero where not a bar).
    pub axis: &'a [[f64; 3]],
    /// Initial positions of reals and ghosts.
    pub pos0: &'a [[f64; 3]],
    /// The bars' stretch `lambda` of reals and ghosts ([`bar_stretch`]; pass 2 only).
    pub stretch: &'a [f64],
}

impl Hourglass<'_> {
    /// Real particle a's bar neighbours along its bar among pass 1's pairs, in list order, each
    /// with the pair's initial separation `X_a - X_b`.
    fn bar_pairs<'s>(
        &'s self,
        pairs: &'s Pairs,
        a: usize,
    ) -> impl Iterator<Item = (usize, [f64; 3])> + 's {
        let g = self.group[a];
        pairs.j[pairs.slots(a)].iter().filter_map(move |&b| {
            let b = b as usize;
            if g == 0 || self.group[b] != g {
                return None;
            }
            let x0 = sub(&self.pos0[a], &self.pos0[b]);
            hourglass::along(&x0, &self.axis[a]).then_some((b, x0))
        })
    }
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

/// Kernel of a pair (pass 1).
struct Pair {
    /// `x_ab = x_a - x_b`.
    x: [f64; 3],
    /// `W_ab`; zero unless asked for.
    w: f64,
    /// `grad_a W_ab`.
    grad: [f64; 3],
    /// Whether b lies inside the support `h_a + h_b` (else `w` and `grad` are zero; a
    /// distance that is not a number counts as inside).
    inside: bool,
}

/// The pair of particle a (at `pa`, smoothing length `ha`) with b, one of its [`Pairs`].
/// `with_w` also evaluates the kernel value.
#[inline(always)]
fn pair(e: &Ext, pa: &[f64; 3], ha: f64, b: usize, with_w: bool) -> Pair {
    let x = sub(pa, &e.pos[b]);
    let r2 = dot(&x, &x);
    let support = ha + e.h[b];
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    let inside = !(r2 >= support * support);
    let r = r2.sqrt();
    let h_ab = 0.5 * support;
    // Pass 2 and the bars' rates take the gradient from `grad_factor` too, so every sum sees
    // the same gradient of a pair.
    let f = kernel::grad_factor(r, h_ab);
    let w = if with_w { kernel::w(r, h_ab) } else { 0.0 };
    Pair {
        x,
        w,
        grad: [f * x[0], f * x[1], f * x[2]],
        inside,
    }
}

/// Pass 1 over `pairs`, selected first from `nb`'s candidates where they may miss a pair.
/// `xsph = Some((psi, tags))` switches the average velocity on for rebar particles; `correct`
/// the corrected gradient. The number of each particle's neighbours inside its support goes to
/// `out.count`.
#[allow(clippy::too_many_arguments)]
pub fn rates(
    nb: &Neighbours,
    e: &Ext,
    out: Rates,
    xsph: Option<(f64, &[Tag])>,
    correct: bool,
    volume: bool,
    pairs: &mut Pairs,
    code: Code,
) {
    pairs.refresh(nb, e.pos, e.h, out.count.len());
    let (psi, tags) = xsph.unwrap_or((0.0, &[]));
    #[cfg(target_arch = "x86_64")]
    if code.rates_in_lanes(correct) {
        const_dispatch2!(
            (xsph.is_some(), volume),
            lanes::rates(e, out, psi, tags, pairs, code.wide())
        );
        return;
    }
    let _ = code;
    const_dispatch!(
        (xsph.is_some(), correct, volume),
        rates_impl(e, out, psi, tags, pairs)
    );
}

fn rates_impl<const XSPH: bool, const CORR: bool, const VOL: bool>(
    e: &Ext,
    out: Rates,
    psi: f64,
    tags: &[Tag],
    pairs: &Pairs,
) {
    out.drho
        .par_iter_mut()
        .zip(out.lgrad.par_iter_mut())
        .zip(out.xsph.par_iter_mut())
        .zip(out.count.par_iter_mut())
        .zip(pairs.j.par_chunks(pairs.stride))
        .zip(pairs.n.par_iter())
        .zip(out.corr.par_iter_mut())
        .enumerate()
        .with_min_len(MIN_LEN)
        .for_each(|(i, ((((((drho, l), xs), count), pj), &n), b))| {
            let (pi, vi, hi) = (e.pos[i], e.vel[i], e.h[i]);
            let smooth = XSPH && tags[i].is_rebar();
            let mut d = 0.0;
            let mut lg = [0.0; 9];
            let mut mm = [0.0; 9];
            let mut s = [0.0; 3];
            let mut k = 0u32;
            for &j in &pj[..n as usize] {
                let j = j as usize;
                let Pair { x, w, grad, inside } = pair(e, &pi, hi, j, smooth);
                k += inside as u32;
                let v = sub(&vi, &e.vel[j]);
                let vol = e.vol[j];
                // The work conjugates of the momentum equation's stress term: weight V_b in the
                // volume form; m_b, divided by rho_a below, in the density form (docs/model.md
                // sections 12 and 20).
                let weight = if VOL { vol } else { e.mass[j] };
                d += continuity::density_rate(weight, &v, &grad);
                velocity_gradient::accumulate(&mut lg, weight, &v, &grad);
                if CORR {
                    // The moment matrix is the same sum with x_ab for v_ab.
                    velocity_gradient::accumulate(&mut mm, weight, &x, &grad);
                }
                if smooth {
                    let t = average_velocity::term(vol, &v, w);
                    for k in 0..3 {
                        s[k] += t[k];
                    }
                }
            }
            *count = k;
            if VOL {
                *drho = e.rho[i] * d;
                *l = lg;
            } else {
                let inv_rho = 1.0 / e.rho[i];
                *drho = d;
                *l = lg.map(|x| x * inv_rho);
                mm = mm.map(|x| x * inv_rho);
            }
            if CORR {
                *b = kernel_correction::correction(&mm);
                *l = kernel_correction::mul(l, b);
            }
            *xs = if smooth {
                [psi * s[0], psi * s[1], psi * s[2]]
            } else {
                [0.0; 3]
            };
        });
}

/// The strain rate of the bars of their own under `model.bar_strain = "line"`, after pass 1 and
/// from its pairs: for each real particle of a bar group (`group[i] != 0`) the velocity gradient
/// over its own bar's neighbours times the axial correction `c` along its initial `axis`
/// (`equations::bar_line`), into `l` and `c`; zero for the others. In the volume form only
/// (`Scene` validation), so the weight is `V_b`.
pub fn line_rates(pairs: &Pairs, e: &Ext, axis: &[[f64; 3]], l: &mut [[f64; 9]], c: &mut [f64]) {
    l.par_iter_mut()
        .zip(c.par_iter_mut())
        .enumerate()
        .with_min_len(MIN_LEN)
        .for_each(|(i, (li, ci))| {
            let g = e.group[i];
            *li = [0.0; 9];
            *ci = 0.0;
            if g == 0 {
                return;
            }
            let (pi, vi) = (e.pos[i], e.vel[i]);
            let mut lg = [0.0; 9];
            let mut mm = [0.0; 9];
            for &j in &pairs.j[pairs.slots(i)] {
                let j = j as usize;
                if e.group[j] != g {
                    continue;
                }
                let x = sub(&pi, &e.pos[j]);
                let f = kernel::grad_factor(dot(&x, &x).sqrt(), 0.5 * (e.h[i] + e.h[j]));
                let grad = [f * x[0], f * x[1], f * x[2]];
                let vol = e.vol[j];
                velocity_gradient::accumulate(&mut lg, vol, &sub(&vi, &e.vel[j]), &grad);
                velocity_gradient::accumulate(&mut mm, vol, &x, &grad);
            }
            *ci = bar_line::axial_correction(&mm, &axis[i]);
            *li = lg.map(|v| *ci * v);
        });
}

/// The stretch `lambda` of each real bar particle along its bar, from pass 1's pairs
/// (`equations::hourglass`); 1 for the others.
pub fn bar_stretch(pairs: &Pairs, e: &Ext, hg: &Hourglass, out: &mut [f64]) {
    out.par_iter_mut()
        .enumerate()
        .with_min_len(MIN_LEN)
        .for_each(|(i, lambda)| {
            *lambda = 1.0;
            if hg.group[i] == 0 {
                return;
            }
            let (mut num, mut den) = (0.0, 0.0);
            for (j, x0) in hg.bar_pairs(pairs, i) {
                let x = sub(&e.pos[i], &e.pos[j]);
                let r = dot(&x, &x).sqrt();
                let w = kernel::w(r, 0.5 * (e.h[i] + e.h[j]));
                let (p, q) = hourglass::stretch_terms(w, r, dot(&x0, &x0).sqrt());
                num += p;
                den += q;
            }
            *lambda = hourglass::stretch(num, den);
        });
}

/// After pass 2: adds the bars' hourglass springs (`equations::hourglass`) to the accelerations
/// of the real bar particles, and their power to the artificial-stress power `visc[.][1]` (the
/// springs store energy as that stress does). `e` is pass 2's, `hg.stretch` [`bar_stretch`]'s.
pub fn bar_hourglass(
    pairs: &Pairs,
    e: &Ext,
    hg: &Hourglass,
    acc: &mut [[f64; 3]],
    visc: &mut [[f64; 2]],
) {
    acc.par_iter_mut()
        .zip(visc.par_iter_mut())
        .enumerate()
        .with_min_len(MIN_LEN)
        .for_each(|(i, (a_out, p_out))| {
            if hg.group[i] == 0 {
                return;
            }
            let (pi, rhoi, ci) = (e.pos[i], e.rho[i], e.c[i]);
            let mut a = [0.0; 3];
            for (j, x0) in hg.bar_pairs(pairs, i) {
                let x = sub(&pi, &e.pos[j]);
                let r = dot(&x, &x).sqrt();
                let m_ab = 0.5 * (rhoi * ci * ci + e.rho[j] * e.c[j] * e.c[j]);
                let da = hourglass::acceleration(
                    hg.gamma,
                    &x,
                    r,
                    dot(&x0, &x0).sqrt(),
                    kernel::w(r, 0.5 * (e.h[i] + e.h[j])),
                    (hg.stretch[i], hg.stretch[j]),
                    m_ab,
                    e.mass[j] / e.rho[j],
                    rhoi,
                );
                for k in 0..3 {
                    a[k] += da[k];
                }
            }
            for k in 0..3 {
                a_out[k] += a[k];
            }
            p_out[1] += e.mass[i] * dot(&e.vel[i], &a);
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
/// `pairs` are pass 1's of the same step.
pub fn accelerations(
    pairs: &Pairs,
    e: &Ext,
    m: ForceModel,
    acc: &mut [[f64; 3]],
    visc: &mut [[f64; 2]],
    code: Code,
) {
    let corr = !e.pr2.is_empty();
    let volume = !e.irho.is_empty();
    let (w_dx, n) = m.artificial_stress.unwrap_or((1.0, 0.0));
    #[cfg(target_arch = "x86_64")]
    if code.forces_in_lanes(corr, !e.group.is_empty()) {
        const_dispatch2!(
            (m.artificial_stress.is_some(), volume),
            lanes::accelerations(pairs, e, m, w_dx, n, acc, visc, code.wide())
        );
        return;
    }
    let _ = code;
    const_dispatch!(
        (m.artificial_stress.is_some(), corr, volume),
        acc_impl(pairs, e, m, w_dx, n, acc, visc)
    );
}

#[allow(clippy::too_many_arguments)]
fn acc_impl<const AS: bool, const CORR: bool, const VOL: bool>(
    pairs: &Pairs,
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
                (e.pos[i], e.vel[i], e.h[i], e.sfac[i], e.c[i], e.rho[i]);
            let line = !e.group.is_empty();
            let mut a = [0.0; 3];
            let mut a_r = [0.0; 3];
            let mut power = 0.0;
            for &j in &pairs.j[pairs.slots(i)] {
                let j = j as usize;
                let x = sub(&pi, &e.pos[j]);
                let r2 = dot(&x, &x);
                let h_ab = 0.5 * (hi + e.h[j]);
                let r = r2.sqrt();
                // Pass 1's gradient of the pair, from the same positions and lengths.
                let f = kernel::grad_factor(r, h_ab);
                let grad = [f * x[0], f * x[1], f * x[2]];
                let w = if AS { kernel::w(r, h_ab) } else { 0.0 };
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
                    let mut da = if VOL {
                        // Volume form: (sigma_a / rho_a) B_a / rho_b + (sigma_b / rho_b) B_b / rho_a.
                        let (ca, cb) = (e.irho[j], e.irho[i]);
                        let pa = e.pr2[i].map(|x| ca * x);
                        let pb = e.pr2[j].map(|x| cb * x);
                        kernel_correction::acceleration(mj, &pa, &pb, p, &grad)
                    } else {
                        kernel_correction::acceleration(mj, &e.pr2[i], &e.pr2[j], p, &grad)
                    };
                    for k in 0..3 {
                        da[k] += dr[k];
                    }
                    da
                } else {
                    let sj = &e.sfac[j];
                    let mut s = [0.0; 6];
                    // Volume form: (sigma_a / rho_a) / rho_b + (sigma_b / rho_b) / rho_a.
                    let (mut wa, mut wb) = if VOL {
                        (e.irho[j], e.irho[i])
                    } else {
                        (1.0, 1.0)
                    };
                    if line {
                        // A bar of its own acts on its own bar only (equations::bar_line).
                        let (fa, fb) = bar_line::pair_factors(
                            e.group[i],
                            e.group[j],
                            e.line_c[i],
                            e.line_c[j],
                        );
                        wa *= fa;
                        wb *= fb;
                    }
                    for k in 0..6 {
                        s[k] = if VOL {
                            wa * si[k] + wb * sj[k]
                        } else {
                            si[k] + sj[k]
                        };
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

#[cfg(test)]
mod tests {
    use super::*;

    /// `summary.json` names what the dispatch in `rates` and `accelerations` runs: the lanes
    /// have neither the corrected gradient nor, in the force pass, the bars' line strain.
    #[test]
    fn the_reported_code_is_the_one_the_passes_dispatch_to() {
        assert_eq!(Code::Scalar.ran(false, false), "scalar");
        for code in [Code::Avx2, Code::Avx512Vl] {
            assert_eq!(code.ran(true, false), "scalar");
            assert_eq!(code.ran(true, true), "scalar");
        }
        // Asked for without its CPU features, a lanes code falls back to the scalar one (the
        // wide lanes not to AVX2).
        for (code, name) in [(Code::Avx2, "avx2"), (Code::Avx512Vl, "avx512vl")] {
            let (plain, lines) = if code.lanes() {
                (name.to_string(), format!("{name} rates, scalar forces"))
            } else {
                ("scalar".to_string(), "scalar".to_string())
            };
            assert_eq!(code.ran(false, false), plain);
            assert_eq!(code.ran(false, true), lines);
        }
        assert!(Code::fastest().ran(false, false) != "scalar" || !Code::Avx2.lanes());
    }

    /// A 9^3 lattice (dx = 1, h = 1.3) whose half x < 4.5 has density `rho_left` and the rest
    /// 2350, under the uniform stress `sigma` and the linear velocity `v = G x`: the velocity
    /// gradient and acceleration of the particle at lattice point (ix, 4, 4), in either form.
    fn interface(rho_left: f64, volume: bool, ix: usize) -> ([f64; 9], [f64; 3]) {
        let n = 9;
        let sigma: Sym6 = [3e6, -1e6, 0.5e6, 2e6, 0.0, -1e6];
        let g = [1e-3, 2e-3, 0.0, -1e-3, 0.0, 0.0, 0.0, 0.0, 5e-4];
        let (mut pos, mut vel, mut rho) = (Vec::new(), Vec::new(), Vec::new());
        for k in 0..n {
            for j in 0..n {
                for i in 0..n {
                    let x = [i as f64, j as f64, k as f64];
                    pos.push(x);
                    vel.push([0, 1, 2].map(|r| (0..3).map(|c| g[3 * r + c] * x[c]).sum()));
                    rho.push(if x[0] < 4.5 { rho_left } else { 2350.0 });
                }
            }
        }
        let m = pos.len();
        let h = vec![1.3; m];
        let mass = rho.clone(); // V = 1
        let vol: Vec<f64> = mass.iter().zip(&rho).map(|(m, r)| m / r).collect();
        let c = vec![1.0; m];
        let mut nb = Neighbours::default();
        nb.build(&pos, &h, m, 0.0);
        let sfac: Vec<Sym6> = rho
            .iter()
            .map(|r| {
                if volume {
                    sigma.map(|s| s / r)
                } else {
                    momentum::stress_over_rho2(&sigma, *r)
                }
            })
            .collect();
        let irho: Vec<f64> = if volume {
            rho.iter().map(|r| 1.0 / r).collect()
        } else {
            Vec::new()
        };
        let e = Ext {
            pos: &pos,
            vel: &vel,
            rho: &rho,
            h: &h,
            mass: &mass,
            vol: &vol,
            c: &c,
            sfac: &sfac,
            irho: &irho,
            rs: &[],
            pr2: &[],
            group: &[],
            line_c: &[],
        };
        let (mut drho, mut lgrad, mut xsph) = (vec![0.0; m], vec![[0.0; 9]; m], vec![[0.0; 3]; m]);
        let (mut count, mut corr) = (vec![0u32; m], vec![[0.0; 9]; m]);
        let mut pairs = Pairs::default();
        let out = Rates {
            drho: &mut drho,
            lgrad: &mut lgrad,
            xsph: &mut xsph,
            count: &mut count,
            corr: &mut corr,
        };
        rates(&nb, &e, out, None, false, volume, &mut pairs, Code::Scalar);
        let (mut acc, mut visc) = (vec![[0.0; 3]; m], vec![[0.0; 2]; m]);
        let fm = ForceModel {
            alpha: 0.0,
            beta: 0.0,
            artificial_stress: None,
        };
        accelerations(&pairs, &e, fm, &mut acc, &mut visc, Code::Scalar);
        let a = (4 * n + 4) * n + ix;
        (lgrad[a], acc[a])
    }

    /// docs/model.md 20. Across a density contrast (a bar cell of 3 times the concrete's
    /// density beside concrete) the volume form sees the same velocity gradient and the same
    /// (zero) net force of a uniform stress as a lattice of one density; the density form sees
    /// neither. Particles at x = 4 (dense side) and 5 (light side), 4 dx inside the lattice.
    #[test]
    fn the_volume_form_does_not_see_a_density_contrast() {
        for ix in [4, 5] {
            let (l_uniform, a_uniform) = interface(2350.0, true, ix);
            let (l_vol, a_vol) = interface(3.0 * 2350.0, true, ix);
            let (l_den, a_den) = interface(3.0 * 2350.0, false, ix);
            let (l_den_uniform, _) = interface(2350.0, false, ix);
            let scale_l = l_uniform.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            let scale_a = 3e6 / 2350.0; // sigma / (rho dx)
            for k in 0..9 {
                assert!(
                    (l_vol[k] - l_uniform[k]).abs() < 1e-12 * scale_l,
                    "L[{k}] at {ix}"
                );
                // The two forms agree where the density is uniform.
                assert!((l_den_uniform[k] - l_uniform[k]).abs() < 1e-12 * scale_l);
            }
            let l_err = (0..9).fold(0.0f64, |a, k| a.max((l_den[k] - l_uniform[k]).abs()));
            assert!(
                l_err > 0.1 * scale_l,
                "density form L error {l_err} at {ix}"
            );
            for k in 0..3 {
                assert!(a_uniform[k].abs() < 1e-9 * scale_a, "{a_uniform:?}");
                assert!(
                    a_vol[k].abs() < 1e-9 * scale_a,
                    "volume form {a_vol:?} at {ix}"
                );
            }
            let a_den_max = a_den.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            println!(
                "x = {ix}: density form |L - L_uniform| {:.3} of |L|, |a| {:.3} sigma/(rho dx)",
                l_err / scale_l,
                a_den_max / scale_a
            );
            assert!(a_den_max > 0.05 * scale_a, "density form {a_den:?} at {ix}");
        }
    }
}
