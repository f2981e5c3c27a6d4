//! The plane cap (paper Eq. 8-12, METHOD.md section 4): `f_pc = I1^pc(eps_v^p) - I1 <= 0`, its
//! hardening law and the returns onto the cap alone and onto the cone-cap corner.
//!
//! Hardening, Eq. 9a with compression negative, generalised by the initial cap position:
//! `I1^pc(eps_v^p) = -h' / (1 + a exp(eps_v^p))`, `h' = cap_factor sc`,
//! `a = cap_factor / cap_initial - 1`. Then `I1^pc(0) = -cap_initial sc` and the asymptote of
//! compaction is `-h'`; `a = 1` (`cap_initial = cap_factor / 2`) is Eq. 9a as printed.
//!
//! The cap's flow is `deps^p = -dlambda_c I` (pure compaction): a cap return changes `I1` only,
//! `I1 = I1_trial + 9 K dlambda_c`, `deps_v^p = -3 dlambda_c`.

use super::cone::Cone;

/// Iteration limit of the scalar and 2x2 Newton solves; they converge in a handful because the
/// hardening slope is tiny next to 9K.
const MAX_ITER: usize = 60;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cap {
    /// Asymptote `h' = cap_factor sc` (positive).
    pub h: f64,
    /// `a = cap_factor / cap_initial - 1` (> 0).
    pub a: f64,
    /// Absolute tolerance on `f` (Pa of I1).
    pub tol: f64,
}

/// A return that involves the cap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CapReturn {
    pub i1: f64,
    pub sqrt_j2: f64,
    pub eps_v_p: f64,
    /// Cone multiplier (0 for the cap alone).
    pub dlambda_cone: f64,
    pub dlambda_cap: f64,
}

impl Cap {
    pub fn new(sc: f64, cap_factor: f64, cap_initial: f64) -> Self {
        Self {
            h: cap_factor * sc,
            a: cap_factor / cap_initial - 1.0,
            tol: 1e-13 * sc,
        }
    }

    /// `I1^pc(eps_v^p)`.
    pub fn i1(&self, eps_v_p: f64) -> f64 {
        -self.h / (1.0 + self.a * eps_v_p.exp())
    }

    /// `d I1^pc / d eps_v^p` (positive: compaction, eps_v^p < 0, pushes the cap outwards).
    pub fn slope(&self, eps_v_p: f64) -> f64 {
        let e = self.a * eps_v_p.exp();
        self.h * e / ((1.0 + e) * (1.0 + e))
    }

    pub fn f(&self, i1: f64, eps_v_p: f64) -> f64 {
        self.i1(eps_v_p) - i1
    }

    /// Return onto the cap alone from a trial `I1 < I1^pc(eps_v_p)`: solves
    /// `I1_tr + 9K x - I1^pc(eps_v_p - 3x) = 0` for `x = dlambda_c >= 0` by Newton, which is
    /// safe here: the residual increases with x and is nearly linear (slope 9K).
    pub fn ret(&self, bulk: f64, i1: f64, sqrt_j2: f64, eps_v_p: f64) -> CapReturn {
        let mut x = 0.0;
        for _ in 0..MAX_ITER {
            let ev = eps_v_p - 3.0 * x;
            let g = i1 + 9.0 * bulk * x - self.i1(ev);
            if g.abs() <= self.tol {
                break;
            }
            x -= g / (9.0 * bulk + 3.0 * self.slope(ev));
        }
        CapReturn {
            i1: i1 + 9.0 * bulk * x,
            sqrt_j2,
            eps_v_p: eps_v_p - 3.0 * x,
            dlambda_cone: 0.0,
            dlambda_cap: x,
        }
    }

    /// Return onto the corner of cone and cap: both multipliers at once, a 2x2 Newton on
    /// `f_dp = 0`, `f_pc = 0`. `kappa` is the cone's hardening variable at the start.
    #[allow(clippy::too_many_arguments)]
    pub fn corner(
        &self,
        cone: &Cone,
        bulk: f64,
        mu: f64,
        i1: f64,
        sqrt_j2: f64,
        kappa: f64,
        eps_v_p: f64,
    ) -> CapReturn {
        let a = cone.alpha;
        let (mut x, mut y) = (0.0, 0.0);
        let state = |x: f64, y: f64| {
            let i1n = i1 - 9.0 * bulk * a * x + 9.0 * bulk * y;
            let ev = eps_v_p + 3.0 * a * x - 3.0 * y;
            let sj = sqrt_j2 - mu * x;
            (i1n, ev, sj)
        };
        for _ in 0..MAX_ITER {
            let (i1n, ev, sj) = state(x, y);
            let f1 = cone.f(i1n, sj, kappa + cone.kappa_rate() * x);
            let f2 = i1n - self.i1(ev);
            if f1.abs() <= self.tol && f2.abs() <= self.tol {
                break;
            }
            let sl = self.slope(ev);
            let j11 = -mu - 9.0 * bulk * a * a - cone.k_rate();
            let j12 = 9.0 * bulk * a;
            let j21 = -9.0 * bulk * a - 3.0 * a * sl;
            let j22 = 9.0 * bulk + 3.0 * sl;
            let det = j11 * j22 - j12 * j21;
            x -= (j22 * f1 - j12 * f2) / det;
            y -= (-j21 * f1 + j11 * f2) / det;
        }
        let (i1n, ev, sj) = state(x, y);
        CapReturn {
            i1: i1n,
            sqrt_j2: sj,
            eps_v_p: ev,
            dlambda_cone: x,
            dlambda_cap: y,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SC: f64 = 31.68e6;

    #[test]
    fn hardening_law_is_eq_9a_generalised() {
        // a = 1 is Eq. 9a as printed: -h'/(1 + exp(ev)).
        let printed = Cap::new(SC, 2.5, 1.25);
        for ev in [0.0, -1e-3, -0.1, -2.0] {
            let want = -2.5 * SC / (1.0 + f64::exp(ev));
            assert!((printed.i1(ev) - want).abs() < 1e-12 * SC);
        }
        let c = Cap::new(SC, 2.5, 1.8);
        assert!((c.i1(0.0) + 1.8 * SC).abs() < 1e-9 * SC);
        assert!((c.i1(-50.0) + 2.5 * SC).abs() < 1e-6 * SC);
        let d = 1e-6;
        assert!(
            ((c.i1(-0.1 + d) - c.i1(-0.1 - d)) / (2.0 * d) - c.slope(-0.1)).abs()
                < 1e-6 * c.slope(-0.1)
        );
    }

    #[test]
    fn cap_return_changes_i1_only_and_lands_on_cap() {
        let c = Cap::new(SC, 2.5, 1.25);
        let r = c.ret(10e9, -80e6, 7e6, 0.0);
        assert_eq!(r.sqrt_j2, 7e6);
        assert!(r.dlambda_cap > 0.0 && r.eps_v_p < 0.0);
        assert!(c.f(r.i1, r.eps_v_p).abs() < 1e-9 * SC);
        assert!((r.eps_v_p + 3.0 * r.dlambda_cap).abs() < 1e-18);
    }

    #[test]
    fn corner_return_lands_on_both_surfaces() {
        let c = Cap::new(SC, 2.5, 1.25);
        for h in [0.0, 3e9] {
            let cone = Cone::new(SC, 3.16e6, h);
            let r = c.corner(&cone, 10e9, 8e9, -120e6, 90e6, 0.0, 0.0);
            assert!(r.dlambda_cone > 0.0 && r.dlambda_cap > 0.0, "{r:?}");
            assert!(c.f(r.i1, r.eps_v_p).abs() < 1e-9 * SC);
            let kappa = cone.kappa_rate() * r.dlambda_cone;
            assert!(cone.f(r.i1, r.sqrt_j2, kappa).abs() < 1e-9 * SC);
        }
    }
}
