//! Monaghan's artificial stress (Gray, Monaghan and Swift 2001): a repulsive term that acts only
//! where a principal stress is tensile and so suppresses the tensile instability.
//!
//! Per particle `R_a = Q diag(r_i) Q^T` with `r_i = -epsilon sigma_i / rho^2` for tensile
//! principal stresses `sigma_i > 0` and 0 otherwise; the pair term is `(R_a + R_b) f^n` with
//! `f = W(r_ab) / W(dx)`.

use rcsph_exchange::tensor::{tensile_part, Sym6};

/// `R_a` from the stress and density of one particle: `-epsilon / rho^2` times the tensile
/// part of `sigma`, in closed form (`tensor::tensile_part`; nalgebra's iterative eigen-solver
/// here took a quarter of a beam run, docs/performance.md).
pub fn particle_term(sigma: &Sym6, rho: f64, epsilon: f64) -> Sym6 {
    let k = -epsilon / (rho * rho);
    tensile_part(sigma).map(|v| k * v)
}

/// `f^n` with `f = W(r)/W(dx)`.
#[inline]
pub fn pair_factor(w: f64, w_dx: f64, n: f64) -> f64 {
    let f = w / w_dx;
    if n == 4.0 {
        let f2 = f * f;
        f2 * f2
    } else {
        f.powf(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn acts_only_on_tension() {
        // Uniaxial tension along x rotated is a tensile term along the same axis, opposite sign.
        let r = particle_term(&[2.0, -1.0, 0.0, 0.0, 0.0, 0.0], 1.0, 0.3);
        assert!((r[0] + 0.6).abs() < 1e-12 && r[1].abs() < 1e-12);
        assert_eq!(
            particle_term(&[-2.0, -1.0, -3.0, 0.0, 0.0, 0.0], 1.0, 0.3),
            [0.0; 6]
        );
    }
}
