//! The two neighbour passes in AVX2: four consecutive particles at a time, one per lane of a
//! 256-bit register, each lane summing its own pairs in its own list order.
//!
//! Why lanes over particles: the scalar passes are bound by scalar arithmetic, not by memory
//! (docs/performance.md, 2026-12-22 11:46), and four lanes do four pairs' arithmetic per
//! instruction without reordering any sum. Lanes over one particle's pairs would need a
//! horizontal sum per pair to keep the list order.
//!
//! Every lane does the scalar code's operations in the scalar code's order (no fused
//! multiply-add; both sides of a piecewise formula evaluated and the scalar's choice blended in,
//! with the same comparison, NaN included), and a lane past the end of its list keeps its sums
//! by a blend, not by adding zero (which would turn a sum of `-0.0` into `+0.0`). So the results
//! are the scalar passes' bit for bit (`crates/solve/tests/lanes.rs`); the
//! scalar code stays the reference, the fallback without AVX2 and the corrected gradient's path.
//!
//! Both passes run over the same [`Pairs`] as the scalar ones, pairs in the margin outside the
//! support included (their terms are exact zeros, `super::pairs`).

use super::{Ext, ForceModel, Pairs, Rates};
use crate::equations::dot;
use rayon::prelude::*;
use rcsph_exchange::Tag;
use std::arch::x86_64::*;
use std::f64::consts::PI;

type F = __m256d;
const LANES: usize = 4;
/// Blocks of four particles per rayon task at least.
const MIN_BLOCKS: usize = 16;

/// Whether this CPU runs the code of this module.
pub fn available() -> bool {
    is_x86_feature_detected!("avx2")
}

/// Whether this CPU also has AVX-512VL, whose 32 vector registers the wide build of the blocks
/// uses (`blocks!`).
pub fn wide_available() -> bool {
    available() && is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("avx512vl")
}

// Thin names for the intrinsics, so that the formulas below read like the scalar ones.
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn splat(x: f64) -> F {
    _mm256_set1_pd(x)
}
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn add(a: F, b: F) -> F {
    _mm256_add_pd(a, b)
}
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn sbt(a: F, b: F) -> F {
    _mm256_sub_pd(a, b)
}
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn mul(a: F, b: F) -> F {
    _mm256_mul_pd(a, b)
}
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn div(a: F, b: F) -> F {
    _mm256_div_pd(a, b)
}
/// `a >= b` (false where either is NaN, as in the scalar `>=`).
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn ge(a: F, b: F) -> F {
    _mm256_cmp_pd::<_CMP_GE_OQ>(a, b)
}
/// `a < b` (false where either is NaN).
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn lt(a: F, b: F) -> F {
    _mm256_cmp_pd::<_CMP_LT_OQ>(a, b)
}
/// `a != b` (true where either is NaN, as in the scalar `!=`).
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn ne(a: F, b: F) -> F {
    _mm256_cmp_pd::<_CMP_NEQ_UQ>(a, b)
}
/// Per lane, `yes` where `mask` is set, else `no`.
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn select(mask: F, yes: F, no: F) -> F {
    _mm256_blendv_pd(no, yes, mask)
}
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn to_array(a: F) -> [f64; 4] {
    let mut out = [0.0; 4];
    _mm256_storeu_pd(out.as_mut_ptr(), a);
    out
}
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn from_array(a: [f64; 4]) -> F {
    _mm256_loadu_pd(a.as_ptr())
}
/// Component `k` of `N`-component rows `idx` of `data`. The indices are in bounds: the callers
/// take them from the neighbour lists or the block's own particles.
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn gather<const N: usize>(data: &[[f64; N]], idx: &[usize; LANES], k: usize) -> F {
    let p = data.as_ptr() as *const f64;
    _mm256_set_pd(
        *p.add(idx[3] * N + k),
        *p.add(idx[2] * N + k),
        *p.add(idx[1] * N + k),
        *p.add(idx[0] * N + k),
    )
}
/// All `N` components of rows `idx` of `data`, one vector each: two neighbouring components
/// come from one 128-bit load per lane and an unpack, fewer instructions than four scalar loads
/// each (the passes are bound by instruction count once in lanes).
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn rows<const N: usize>(data: &[[f64; N]], idx: &[usize; LANES]) -> [F; N] {
    let p = data.as_ptr() as *const f64;
    let mut out = [splat(0.0); N];
    let mut k = 0;
    while k + 1 < N {
        let half = |l: usize| _mm_loadu_pd(p.add(idx[l] * N + k));
        // [lane 0: k, k+1 | lane 2: k, k+1] and [lane 1 | lane 3].
        let a = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(half(0)), half(2));
        let b = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(half(1)), half(3));
        out[k] = _mm256_unpacklo_pd(a, b);
        out[k + 1] = _mm256_unpackhi_pd(a, b);
        k += 2;
    }
    if k < N {
        out[k] = gather(data, idx, k);
    }
    out
}
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn gather1(data: &[f64], idx: &[usize; LANES]) -> F {
    let p = data.as_ptr();
    _mm256_set_pd(
        *p.add(idx[3]),
        *p.add(idx[2]),
        *p.add(idx[1]),
        *p.add(idx[0]),
    )
}
/// All-ones in the lanes whose list has an entry `k` (`k < count`).
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn active(count: &[usize; LANES], k: usize) -> F {
    let c = _mm256_set_epi64x(
        count[3] as i64,
        count[2] as i64,
        count[1] as i64,
        count[0] as i64,
    );
    _mm256_castsi256_pd(_mm256_cmpgt_epi64(c, _mm256_set1_epi64x(k as i64)))
}
/// `acc + term` where `mask` is set; `MASKED = false` means every lane is active.
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn accumulate<const MASKED: bool>(acc: &mut F, term: F, mask: F) {
    let sum = add(*acc, term);
    *acc = if MASKED { select(mask, sum, *acc) } else { sum };
}

/// `1 / h_ab` with `h_ab = (h_a + h_b) / 2`: where the four pairs' smoothing lengths are equal
/// (most pairs of most scenes) that is `1 / h_a` exactly, computed once per block, and the
/// division leaves the pair's chain.
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn inv_h_ab(ha: F, inv_ha: F, hb: F, h_ab: F) -> F {
    if _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_EQ_OQ>(ha, hb)) == 0xF {
        inv_ha
    } else {
        div(splat(1.0), h_ab)
    }
}

/// `kernel::grad_factor`, lane by lane, from `1 / h` (the scalar code's first step).
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn grad_factor(r: F, inv_h: F) -> F {
    const A: f64 = 3.0 / (2.0 * PI);
    let q = mul(r, inv_h);
    let ih2 = mul(inv_h, inv_h);
    let a = mul(mul(splat(A), ih2), ih2);
    let inner = add(mul(splat(-2.0), q), mul(mul(splat(1.5), q), q));
    let t = sbt(splat(2.0), q);
    let outer = mul(mul(splat(-0.5), t), t);
    let dwdq = select(lt(q, splat(1.0)), inner, outer);
    select(ge(q, splat(2.0)), splat(0.0), div(mul(a, dwdq), r))
}

/// `kernel::w`, lane by lane, from `1 / h`.
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn kernel_w(r: F, inv_h: F) -> F {
    const A: f64 = 3.0 / (2.0 * PI);
    let q = mul(r, inv_h);
    let a = mul(mul(mul(splat(A), inv_h), inv_h), inv_h);
    let poly = add(
        sbt(splat(2.0 / 3.0), mul(q, q)),
        mul(mul(mul(splat(0.5), q), q), q),
    );
    let inner = mul(a, poly);
    let t = sbt(splat(2.0), q);
    let outer = div(mul(mul(mul(a, t), t), t), splat(6.0));
    select(
        lt(q, splat(1.0)),
        inner,
        select(lt(q, splat(2.0)), outer, splat(0.0)),
    )
}

#[inline]
#[target_feature(enable = "avx2")]
unsafe fn dot3(a: &[F; 3], b: &[F; 3]) -> F {
    add(add(mul(a[0], b[0]), mul(a[1], b[1])), mul(a[2], b[2]))
}

/// `momentum::acceleration`, lane by lane.
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn acceleration(m_b: F, s: &[F; 6], pi: F, g: &[F; 3]) -> [F; 3] {
    [
        mul(
            m_b,
            add(
                add(mul(sbt(s[0], pi), g[0]), mul(s[3], g[1])),
                mul(s[5], g[2]),
            ),
        ),
        mul(
            m_b,
            add(
                add(mul(s[3], g[0]), mul(sbt(s[1], pi), g[1])),
                mul(s[4], g[2]),
            ),
        ),
        mul(
            m_b,
            add(
                add(mul(s[5], g[0]), mul(s[4], g[1])),
                mul(sbt(s[2], pi), g[2]),
            ),
        ),
    ]
}

/// `[e(0), e(1), .., e(N-1)]` as a plain loop. Written so that no intrinsic sits in a closure
/// outside the `target_feature` function; with rustc 1.95 `std::array::from_fn` compiled to the
/// same speed (bench, 2026-12-22 17:1x), so this is caution, not a measured need.
macro_rules! each {
    ($n:literal, $k:ident => $e:expr) => {{
        let mut out = [splat(0.0); $n];
        for $k in 0..$n {
            out[$k] = $e;
        }
        out
    }};
}

/// The block's own particles: `first .. first + m`, the missing lanes of the last block
/// standing in with the first particle (their results are never written).
fn own(first: usize, m: usize) -> [usize; LANES] {
    std::array::from_fn(|l| if l < m { first + l } else { first })
}

/// Pass 1 (`super::rates_impl` without the gradient correction), in the wide build of the
/// blocks where `wide`.
pub fn rates<const XSPH: bool, const VOL: bool>(
    e: &Ext,
    out: Rates,
    psi: f64,
    tags: &[Tag],
    pairs: &Pairs,
    wide: bool,
) {
    assert!(if wide { wide_available() } else { available() });
    let block = if wide {
        avx512vl::rates_block::<VOL>
    } else {
        avx2::rates_block::<VOL>
    };
    let stride = pairs.stride;
    out.drho
        .par_chunks_mut(LANES)
        .zip(out.lgrad.par_chunks_mut(LANES))
        .zip(out.xsph.par_chunks_mut(LANES))
        .zip(out.count.par_chunks_mut(LANES))
        .zip(pairs.j.par_chunks(LANES * stride))
        .zip(pairs.n.par_chunks(LANES))
        .enumerate()
        .with_min_len(MIN_BLOCKS)
        .for_each(|(b, (((((drho, l), xs), count), pj), pn))| {
            let first = b * LANES;
            let m = drho.len();
            let n: [usize; LANES] = std::array::from_fn(|l| if l < m { pn[l] as usize } else { 0 });
            let smooth: [bool; LANES] =
                std::array::from_fn(|l| XSPH && l < m && tags[first + l].is_rebar());
            // SAFETY: the block's CPU features were checked above.
            let (sums, inside) =
                unsafe { block(e, first, m, &n, pj, stride, smooth.iter().any(|&s| s)) };
            for lane in 0..m {
                let i = first + lane;
                count[lane] = inside[lane] as u32;
                let [d, lg @ .., s0, s1, s2] = sums[lane];
                if VOL {
                    drho[lane] = e.rho[i] * d;
                    l[lane] = lg;
                } else {
                    let inv_rho = 1.0 / e.rho[i];
                    drho[lane] = d;
                    l[lane] = lg.map(|x| x * inv_rho);
                }
                xs[lane] = if smooth[lane] {
                    [psi * s0, psi * s1, psi * s2]
                } else {
                    [0.0; 3]
                };
            }
        });
}

/// The block functions of both passes, compiled for a set of CPU features into a module of
/// their own: `avx2`, and `avx2` with AVX-512VL, whose 32 vector registers (against 16) the same
/// 256-bit code uses to keep pass 1's thirteen sums and a block's own data in registers rather
/// than on the stack. The operations, and so the results, are the same bit for bit
/// (`crates/solve/tests/lanes.rs` checks both against the scalar passes); the helpers they call
/// are inlined into each and compiled with its features.
macro_rules! blocks {
    ($module:ident, $feat:literal) => {
        mod $module {
            use super::*;

            /// Pass 1's sums of one block, per lane `[drho sum, L (9), average-velocity sum (3)]`,
            /// and per lane the number of its pairs inside their support.
            #[target_feature(enable = $feat)]
            #[allow(clippy::too_many_arguments)]
            pub(super) unsafe fn rates_block<const VOL: bool>(
                e: &Ext,
                first: usize,
                m: usize,
                n: &[usize; LANES],
                pj: &[u32],
                stride: usize,
                smooth: bool,
            ) -> ([[f64; 13]; LANES], [i64; LANES]) {
                let me = own(first, m);
                let pi = each!(3, k => gather(e.pos, &me, k));
                let vi = each!(3, k => gather(e.vel, &me, k));
                let hi = gather1(e.h, &me);
                let inv_hi = div(splat(1.0), hi);
                let mut acc = [splat(0.0); 13];
                // Per lane minus the number of pairs inside (a set mask is -1 as an integer).
                let mut inside = _mm256_setzero_si256();
                // Every lane is active below the shortest list (a short last block has none such).
                let full = if m == LANES {
                    n.iter().copied().min().unwrap_or(0)
                } else {
                    0
                };
                let longest = n.iter().copied().max().unwrap_or(0);
                let all = splat(f64::from_bits(u64::MAX));
                // Below `full`, no lane test and no bounds test per lane: `k < n[l] <= stride`.
                for k in 0..full {
                    let j: [usize; LANES] =
                        std::array::from_fn(|l| *pj.get_unchecked(l * stride + k) as usize);
                    let h = [hi, inv_hi];
                    let kept = rates_pair::<VOL, false>(e, &pi, &vi, h, &j, all, smooth, &mut acc);
                    inside = _mm256_add_epi64(inside, _mm256_castpd_si256(kept));
                }
                for k in full..longest {
                    let mask = active(n, k);
                    let j: [usize; LANES] = std::array::from_fn(|l| {
                        if k < n[l] {
                            pj[l * stride + k] as usize
                        } else {
                            me[l]
                        }
                    });
                    let h = [hi, inv_hi];
                    let kept = rates_pair::<VOL, true>(e, &pi, &vi, h, &j, mask, smooth, &mut acc);
                    let counted = _mm256_castpd_si256(_mm256_and_pd(mask, kept));
                    inside = _mm256_add_epi64(inside, counted);
                }
                let mut minus = [0i64; LANES];
                _mm256_storeu_si256(minus.as_mut_ptr() as *mut __m256i, inside);
                (transpose(&acc), minus.map(|c| -c))
            }

            /// Pass 2's sums of one block, per lane `[acceleration (3), viscous power sum,
            /// artificial-stress acceleration (3)]`.
            #[target_feature(enable = $feat)]
            #[allow(clippy::too_many_arguments)]
            pub(super) unsafe fn acc_block<const AS: bool, const VOL: bool>(
                pairs: &Pairs,
                e: &Ext,
                m: ForceModel,
                w_dx: f64,
                n_exp: f64,
                first: usize,
                lanes: usize,
                n: &[usize; LANES],
            ) -> [[f64; 7]; LANES] {
                let me = own(first, lanes);
                let o = Own {
                    pos: each!(3, k => gather(e.pos, &me, k)),
                    vel: each!(3, k => gather(e.vel, &me, k)),
                    h: gather1(e.h, &me),
                    inv_h: div(splat(1.0), gather1(e.h, &me)),
                    sfac: each!(6, k => gather(e.sfac, &me, k)),
                    c: gather1(e.c, &me),
                    rho: gather1(e.rho, &me),
                    irho: if VOL {
                        gather1(e.irho, &me)
                    } else {
                        splat(1.0)
                    },
                    rs: if AS {
                        each!(6, k => gather(e.rs, &me, k))
                    } else {
                        [splat(0.0); 6]
                    },
                };
                let mut acc = [splat(0.0); 7];
                let full = if lanes == LANES {
                    n.iter().copied().min().unwrap_or(0)
                } else {
                    0
                };
                let longest = n.iter().copied().max().unwrap_or(0);
                let all = splat(f64::from_bits(u64::MAX));
                let base: [usize; LANES] = std::array::from_fn(|l| (first + l) * pairs.stride);
                // SAFETY (both loops): particle i has `n[i] <= stride` pairs from `i * stride`.
                for k in 0..full {
                    let j: [usize; LANES] =
                        std::array::from_fn(|l| *pairs.j.get_unchecked(base[l] + k) as usize);
                    acc_pair::<AS, VOL, false>(e, &o, &m, w_dx, n_exp, &j, all, &mut acc);
                }
                for k in full..longest {
                    let mask = active(n, k);
                    let mut j = me;
                    for l in 0..LANES {
                        if k < n[l] {
                            j[l] = *pairs.j.get_unchecked(base[l] + k) as usize;
                        }
                    }
                    acc_pair::<AS, VOL, true>(e, &o, &m, w_dx, n_exp, &j, mask, &mut acc);
                }
                transpose(&acc)
            }
        }
    };
}
blocks!(avx2, "avx2");
blocks!(avx512vl, "avx2,avx512f,avx512vl");

/// Per lane, the sums of `acc` in order.
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn transpose<const Q: usize>(acc: &[F; Q]) -> [[f64; Q]; LANES] {
    let mut out = [[0.0; Q]; LANES];
    for q in 0..Q {
        let a = to_array(acc[q]);
        for l in 0..LANES {
            out[l][q] = a[l];
        }
    }
    out
}

/// One pair per lane of pass 1: adds to `acc` and returns the lanes whose pair is inside its
/// support (`!(r2 >= support^2)`, as the scalar pass: a distance
/// that is not a number counts as inside).
#[inline]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
unsafe fn rates_pair<const VOL: bool, const MASKED: bool>(
    e: &Ext,
    pi: &[F; 3],
    vi: &[F; 3],
    [hi, inv_hi]: [F; 2],
    j: &[usize; LANES],
    mask: F,
    smooth: bool,
    acc: &mut [F; 13],
) -> F {
    let pj = rows(e.pos, j);
    let x = each!(3, k => sbt(pi[k], pj[k]));
    let r2 = dot3(&x, &x);
    let hj = gather1(e.h, j);
    let r = _mm256_sqrt_pd(r2);
    let support = add(hi, hj);
    let kept = _mm256_cmp_pd::<_CMP_NGE_UQ>(r2, mul(support, support));
    let h_ab = mul(splat(0.5), support);
    let inv_h = inv_h_ab(hi, inv_hi, hj, h_ab);
    let f = grad_factor(r, inv_h);
    let grad = each!(3, k => mul(f, x[k]));
    let vj = rows(e.vel, j);
    let v = each!(3, k => sbt(vi[k], vj[k]));
    let vol = gather1(e.vol, j);
    let weight = if VOL { vol } else { gather1(e.mass, j) };
    accumulate::<MASKED>(&mut acc[0], mul(weight, dot3(&v, &grad)), mask);
    let neg = _mm256_xor_pd(weight, splat(-0.0));
    for r in 0..3 {
        let dv = mul(neg, v[r]);
        for c in 0..3 {
            accumulate::<MASKED>(&mut acc[1 + 3 * r + c], mul(dv, grad[c]), mask);
        }
    }
    if smooth {
        let w = kernel_w(r, inv_h);
        let fw = mul(_mm256_xor_pd(vol, splat(-0.0)), w);
        for k in 0..3 {
            accumulate::<MASKED>(&mut acc[10 + k], mul(fw, v[k]), mask);
        }
    }
    kept
}

/// Pass 2 (`super::acc_impl` without the gradient correction), in the wide build of the blocks
/// where `wide`. `n_exp` is the artificial stress's exponent, `w_dx` its `W(dx)`.
#[allow(clippy::too_many_arguments)]
pub fn accelerations<const AS: bool, const VOL: bool>(
    pairs: &Pairs,
    e: &Ext,
    m: ForceModel,
    w_dx: f64,
    n_exp: f64,
    acc: &mut [[f64; 3]],
    visc: &mut [[f64; 2]],
    wide: bool,
) {
    assert!(if wide { wide_available() } else { available() });
    let block = if wide {
        avx512vl::acc_block::<AS, VOL>
    } else {
        avx2::acc_block::<AS, VOL>
    };
    acc.par_chunks_mut(LANES)
        .zip(visc.par_chunks_mut(LANES))
        .enumerate()
        .with_min_len(MIN_BLOCKS)
        .for_each(|(b, (a_out, p_out))| {
            let first = b * LANES;
            let lanes = a_out.len();
            let n: [usize; LANES] = std::array::from_fn(|l| {
                if l < lanes {
                    pairs.n[first + l] as usize
                } else {
                    0
                }
            });
            // SAFETY: the block's CPU features were checked above.
            let sums = unsafe { block(pairs, e, m, w_dx, n_exp, first, lanes, &n) };
            for l in 0..lanes {
                let i = first + l;
                let [a0, a1, a2, power, r0, r1, r2] = sums[l];
                a_out[l] = [a0, a1, a2];
                let p_r = if AS {
                    e.mass[i] * dot(&e.vel[i], &[r0, r1, r2])
                } else {
                    0.0
                };
                p_out[l] = [0.5 * e.mass[i] * power, p_r];
            }
        });
}

/// The per-lane data of a block's own particles in pass 2.
struct Own {
    pos: [F; 3],
    vel: [F; 3],
    h: F,
    inv_h: F,
    sfac: [F; 6],
    c: F,
    rho: F,
    irho: F,
    rs: [F; 6],
}

/// One pair per lane of pass 2, added to `acc`.
#[inline]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
unsafe fn acc_pair<const AS: bool, const VOL: bool, const MASKED: bool>(
    e: &Ext,
    o: &Own,
    m: &ForceModel,
    w_dx: f64,
    n_exp: f64,
    j: &[usize; LANES],
    mask: F,
    acc: &mut [F; 7],
) {
    let pj = rows(e.pos, j);
    let x = each!(3, k => sbt(o.pos[k], pj[k]));
    let r2 = dot3(&x, &x);
    let hj = gather1(e.h, j);
    let h_ab = mul(splat(0.5), add(o.h, hj));
    // The kernel gradient again, as pass 1 evaluated it from the same positions and smoothing
    // lengths (the same bits): cheaper than storing it there and reading it back here.
    let r = _mm256_sqrt_pd(r2);
    let inv_h = inv_h_ab(o.h, o.inv_h, hj, h_ab);
    let f = grad_factor(r, inv_h);
    let grad = each!(3, k => mul(f, x[k]));
    let mj = gather1(e.mass, j);
    let mut r_ab = [splat(0.0); 6];
    if AS {
        let w = kernel_w(r, inv_h);
        let ratio = div(w, splat(w_dx));
        let fac = if n_exp == 4.0 {
            let f2 = mul(ratio, ratio);
            mul(f2, f2)
        } else {
            from_array(to_array(ratio).map(|x| x.powf(n_exp)))
        };
        let rj = rows(e.rs, j);
        for k in 0..6 {
            r_ab[k] = mul(fac, add(o.rs[k], rj[k]));
        }
        let dr = acceleration(mj, &r_ab, splat(0.0), &grad);
        for k in 0..3 {
            accumulate::<MASKED>(&mut acc[4 + k], dr[k], mask);
        }
    }
    let vj = rows(e.vel, j);
    let v = each!(3, k => sbt(o.vel[k], vj[k]));
    let vx = dot3(&v, &x);
    // `viscosity::pi`: zero for separating pairs.
    let c_ab = mul(splat(0.5), add(o.c, gather1(e.c, j)));
    let rho_ab = mul(splat(0.5), add(o.rho, gather1(e.rho, j)));
    let mu = div(mul(h_ab, vx), add(r2, mul(mul(splat(0.01), h_ab), h_ab)));
    let p = div(
        add(
            mul(mul(splat(-m.alpha), c_ab), mu),
            mul(mul(splat(m.beta), mu), mu),
        ),
        rho_ab,
    );
    let p = select(ge(vx, splat(0.0)), splat(0.0), p);
    let mut s = [splat(0.0); 6];
    let irho_j = if VOL { gather1(e.irho, j) } else { splat(1.0) };
    let sfac_j = rows(e.sfac, j);
    for k in 0..6 {
        let sj = sfac_j[k];
        s[k] = if VOL {
            add(mul(irho_j, o.sfac[k]), mul(o.irho, sj))
        } else {
            add(o.sfac[k], sj)
        };
        if AS {
            s[k] = add(s[k], r_ab[k]);
        }
    }
    let da = acceleration(mj, &s, p, &grad);
    for k in 0..3 {
        accumulate::<MASKED>(&mut acc[k], da[k], mask);
    }
    let power = add(acc[3], mul(mul(mj, p), dot3(&v, &grad)));
    acc[3] = select(_mm256_and_pd(mask, ne(p, splat(0.0))), power, acc[3]);
}
