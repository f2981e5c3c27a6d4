//! The corrected kernel gradient (Randles & Libersky 1996, Bonet & Lok 1999), an option
//! (`numerics.kernel_correction`, off by default; docs/model.md section 15).
//!
//! The plain gradient sum `sum_b V_b (f_b - f_a) grad W` misses the part of the support that lies
//! outside a free surface, so near a surface it underestimates a linear field's gradient (by about
//! 30 % in the surface layer at eta 1.3) and counts a rigid rotation as shear. The moment matrix
//! `M_a = (1/rho_a) sum_b m_b (x_b - x_a) (x) grad_a W_ab` is the identity in a full support; the
//! corrected gradient `B_a grad W` with `B_a = M_a^-1` is exact for linear fields everywhere.
//!
//! The same `B_a` multiplies particle a's stress in the momentum equation,
//! `dv_a/dt = sum_b m_b (sigma_a B_a / rho_a^2 + sigma_b B_b / rho_b^2) grad_a W_ab`, so that the
//! forces stay the work conjugate of the corrected strain rate (the energy balance holds) and each
//! pair's force stays antisymmetric (momentum is conserved to round-off). Every term of `M` is
//! `|f| x_ab (x) x_ab`, so `M` is symmetric positive semi-definite and `B` symmetric, which is
//! what lets `sigma B` stand for `sigma B^T` in the forces. Where `M` is nearly singular (a particle with neighbours on a line or a plane:
//! an eroded particle with its shrunken support, a lone debris particle) the correction would
//! amplify noise, and the particle keeps the plain gradient.

use nalgebra::Matrix3;

/// Smallest eigenvalue of `M` for which the correction is applied; an interior particle has 1,
/// a face of a lattice at eta 1.3 about 0.6, an edge 0.4, a corner 0.25.
pub const MIN_EIGENVALUE: f64 = 0.1;

/// `B = M^-1` of the row-major moment matrix `m`, or the identity where `M` is nearly singular.
pub fn correction(m: &[f64; 9]) -> [f64; 9] {
    let mat = Matrix3::from_row_slice(m);
    // M is symmetric up to round-off; symmetrise so that the eigenvalue test is well posed.
    let sym = (mat + mat.transpose()) * 0.5;
    // Every eigenvalue is above the bound exactly when `M - bound I` is positive definite, which
    // a Cholesky factorisation tells at a fraction of an eigen-solve's cost.
    if (sym - Matrix3::identity() * MIN_EIGENVALUE)
        .cholesky()
        .is_none()
    {
        return IDENTITY;
    }
    match sym.try_inverse() {
        Some(b) => row_major(&b),
        None => IDENTITY,
    }
}

pub const IDENTITY: [f64; 9] = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];

fn row_major(m: &Matrix3<f64>) -> [f64; 9] {
    let mut out = [0.0; 9];
    for r in 0..3 {
        for c in 0..3 {
            out[3 * r + c] = m[(r, c)];
        }
    }
    out
}

/// `a b` of two row-major 3x3 matrices.
#[inline]
pub fn mul(a: &[f64; 9], b: &[f64; 9]) -> [f64; 9] {
    let mut out = [0.0; 9];
    for r in 0..3 {
        for c in 0..3 {
            out[3 * r + c] = a[3 * r] * b[c] + a[3 * r + 1] * b[3 + c] + a[3 * r + 2] * b[6 + c];
        }
    }
    out
}

/// `sigma B / rho^2` (row-major) from the symmetric `sigma / rho^2` `[xx, yy, zz, xy, yz, zx]`.
#[inline]
pub fn stress_factor(sr2: &[f64; 6], b: &[f64; 9]) -> [f64; 9] {
    let s = [
        sr2[0], sr2[3], sr2[5], //
        sr2[3], sr2[1], sr2[4], //
        sr2[5], sr2[4], sr2[2],
    ];
    mul(&s, b)
}

/// Acceleration of a from b: `m_b (P_a + P_b - Pi I) grad`, with `P = sigma B / rho^2`.
#[inline]
pub fn acceleration(m_b: f64, pa: &[f64; 9], pb: &[f64; 9], pi: f64, grad: &[f64; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for r in 0..3 {
        let row = (pa[3 * r] + pb[3 * r]) * grad[0]
            + (pa[3 * r + 1] + pb[3 * r + 1]) * grad[1]
            + (pa[3 * r + 2] + pb[3 * r + 2]) * grad[2];
        out[r] = m_b * (row - pi * grad[r]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Cholesky test agrees with the eigenvalue bound: just above it the correction
    /// applies, just below it (in any direction) the particle keeps the plain gradient.
    #[test]
    fn fallback_is_the_eigenvalue_bound() {
        let rot = Matrix3::new(0.36, 0.48, -0.8, -0.8, 0.6, 0.0, 0.48, 0.64, 0.6);
        for (low, applies) in [(0.1001, true), (0.0999, false), (0.5, true), (-0.2, false)] {
            let d = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 0.7, low));
            let m = rot * d * rot.transpose();
            let b = correction(&row_major(&m));
            assert_eq!(b != IDENTITY, applies, "smallest eigenvalue {low}");
        }
    }

    #[test]
    fn inverse_of_a_face_moment_and_fallback_for_a_line() {
        let m = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.5];
        let b = correction(&m);
        assert_eq!(b, [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0]);
        let line = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        assert_eq!(correction(&line), IDENTITY);
    }

    #[test]
    fn stress_factor_with_identity_is_the_stress() {
        let s = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let p = stress_factor(&s, &IDENTITY);
        let g = [0.3, -0.2, 0.7];
        let a = acceleration(2.0, &p, &p, 0.0, &g);
        let plain = crate::equations::momentum::acceleration(2.0, &s.map(|x| 2.0 * x), 0.0, &g);
        for k in 0..3 {
            assert!((a[k] - plain[k]).abs() < 1e-15);
        }
    }
}
