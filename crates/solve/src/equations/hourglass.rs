//! Hourglass control of the bars' own pairs (`model.bar_hourglass`, docs/model.md 24).
//!
//! Why: a particle's own velocity drops out of its SPH velocity gradient where its neighbourhood
//! is full (`sum_b V_b grad_a W_ab = 0`), so a bar whose particles alternate along it (the
//! period-2 "zigzag") strains nothing and no stress resists it: a zero-energy mode. At 10 and
//! 5 mm the K2000 and S800 bars' particles drift into pairs through the runs and the bar ends up
//! longer than its strain says (docs/validation.md, "The bars' strain and their own length").
//! This is Ganzenmüller's (2015) idea in the updated-Lagrangian setting and on a bar's pairs
//! only: each bar particle `a` measures the stretch of its bar from its bar neighbours `b`
//! along the bar (reference lengths `R_ab = |X_a - X_b|`, current `r_ab = |x_a - x_b|`, kernel
//! weights `W_ab`),
//!
//! `lambda_a = sum_b W_ab r_ab R_ab / sum_b W_ab R_ab^2` (the least-squares stretch),
//!
//! and a pair whose length departs from `lambda_ab R_ab`, `lambda_ab = (lambda_a + lambda_b)/2`,
//! is pulled back along itself by
//!
//! `f_a = -gamma M_ab V_a V_b W_ab (r_ab - lambda_ab R_ab) / R_ab^2 x_ab / r_ab`,
//!
//! `M_ab = (rho_a c_a^2 + rho_b c_b^2) / 2` the pair's P-wave modulus: zero for a bar stretched
//! uniformly, antisymmetric and central, so momentum and angular momentum are kept. It is a
//! spring, not a damper: a pairing that has drifted in slowly is pushed back too. Its work is
//! booked with the artificial stress's (stored energy). The pairs are a bar's own: one group per
//! material instance (`passes::Hourglass::group`), so both particles of a pair share the axis
//! the pair is tested against. In the K2000 beam at 16.7 mm, in place of the artificial stress,
//! they lower the residual deflection from 1.49 to 1.31 times Kishi's D1 (docs/model.md 24).

use super::dot;

/// Whether the pair with reference separation `x0_ab` lies along the bar axis `axis` (unit):
/// within about 25 degrees, so a bar's neighbours along it count and a bundle's side neighbours
/// or a link crossing it do not.
#[inline]
pub fn along(x0_ab: &[f64; 3], axis: &[f64; 3]) -> bool {
    let d = dot(x0_ab, axis);
    d * d >= 0.81 * dot(x0_ab, x0_ab)
}

/// The terms `(W r R, W R^2)` of a pair in the sums of `lambda_a`.
#[inline]
pub fn stretch_terms(w: f64, r: f64, r0: f64) -> (f64, f64) {
    (w * r * r0, w * r0 * r0)
}

/// `lambda = num / den`; 1 for a bar particle with no bar neighbour.
#[inline]
pub fn stretch(num: f64, den: f64) -> f64 {
    if den > 0.0 {
        num / den
    } else {
        1.0
    }
}

/// The acceleration of `a` (`f_a / m_a`) from the pair with `x_ab` (current, length `r`),
/// reference length `r0`, kernel `w`, stretches `lambda_a, lambda_b`, modulus `m_ab`, the
/// neighbour's volume `v_b` and `rho_a`.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn acceleration(
    gamma: f64,
    x: &[f64; 3],
    r: f64,
    r0: f64,
    w: f64,
    lambda: (f64, f64),
    m_ab: f64,
    v_b: f64,
    rho_a: f64,
) -> [f64; 3] {
    let e = r - 0.5 * (lambda.0 + lambda.1) * r0;
    let s = -gamma * m_ab * v_b * w * e / (rho_a * r0 * r0 * r);
    [s * x[0], s * x[1], s * x[2]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel;

    /// A straight bar of 9 particles along x at spacing 1 (h = 1.3), positions `x`: each
    /// particle's stretch and its hourglass acceleration (gamma = 1, M = 1, V = 1, rho = 1).
    fn bar(x: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = x.len();
        let pairs = |a: usize| (0..n).filter(move |&b| b != a && (x[a] - x[b]).abs() < 2.6);
        let lambda: Vec<f64> = (0..n)
            .map(|a| {
                let (mut num, mut den) = (0.0, 0.0);
                for b in pairs(a) {
                    let (r, r0) = ((x[a] - x[b]).abs(), (a as f64 - b as f64).abs());
                    let (p, q) = stretch_terms(kernel::w(r, 1.3), r, r0);
                    num += p;
                    den += q;
                }
                stretch(num, den)
            })
            .collect();
        let acc = (0..n)
            .map(|a| {
                pairs(a)
                    .map(|b| {
                        let xab = [x[a] - x[b], 0.0, 0.0];
                        let (r, r0) = (xab[0].abs(), (a as f64 - b as f64).abs());
                        let w = kernel::w(r, 1.3);
                        acceleration(1.0, &xab, r, r0, w, (lambda[a], lambda[b]), 1.0, 1.0, 1.0)[0]
                    })
                    .sum()
            })
            .collect();
        (lambda, acc)
    }

    #[test]
    fn a_uniformly_stretched_bar_feels_no_hourglass_force() {
        for s in [1.0, 1.003, 0.97] {
            let x: Vec<f64> = (0..9).map(|k| s * k as f64).collect();
            let (lambda, acc) = bar(&x);
            for (l, a) in lambda.iter().zip(&acc) {
                assert!((l - s).abs() < 1e-15, "stretch {l} for {s}");
                assert!(a.abs() < 1e-15, "acceleration {a} at stretch {s}");
            }
        }
    }

    #[test]
    fn a_zigzag_is_pulled_back_and_momentum_is_kept() {
        // Period 2 along the bar: x_k = k + (-1)^k u, on top of a 0.2 % stretch.
        let u = 0.05;
        let x: Vec<f64> = (0..9)
            .map(|k| 1.002 * k as f64 + if k % 2 == 0 { u } else { -u })
            .collect();
        let (_, acc) = bar(&x);
        // The interior particles (two neighbours each side) are pushed against their offset.
        for k in 2..7 {
            let offset = if k % 2 == 0 { u } else { -u };
            assert!(acc[k] * offset < 0.0, "particle {k}: {}", acc[k]);
        }
        let total: f64 = acc.iter().sum();
        let scale = acc.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        assert!(total.abs() < 1e-14 * scale, "net force {total}");
    }

    /// docs/model.md 24's scale: with gamma = 1 the spring of a pair at dx (V = dx^3, h = 1.3 dx,
    /// M the P-wave modulus of a steel of nu = 0.3) is 0.089 of the bar particle's axial
    /// stiffness E dx^2 / dx, from the force of a small length error.
    #[test]
    fn a_pair_spring_at_dx_is_about_a_tenth_of_the_bars_axial_stiffness() {
        let (e_mod, nu) = (202e9, 0.3);
        let m = e_mod * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
        let de = 1e-6;
        let (r, r0) = (1.0 + de, 1.0);
        let w = kernel::w(r, 1.3);
        let a = acceleration(1.0, &[r, 0.0, 0.0], r, r0, w, (1.0, 1.0), m, 1.0, 1.0);
        // Force on a (m_a = rho_a V_a = 1) per unit length error, against E A / dx with dx = 1.
        let ratio = -a[0] / de / e_mod;
        println!("pair spring / (E A / dx) = {ratio:.4}");
        assert!((ratio - 0.0885).abs() < 5e-4, "{ratio}");
    }

    #[test]
    fn only_pairs_along_the_bar_count() {
        let axis = [1.0, 0.0, 0.0];
        assert!(along(&[1.0, 0.0, 0.0], &axis));
        assert!(along(&[-2.0, 0.4, 0.0], &axis));
        assert!(!along(&[0.0, 1.0, 0.0], &axis));
        assert!(!along(&[1.0, 1.0, 0.0], &axis));
    }
}
