//! Momentum: `dv_a/dt = sum_b m_b (sigma_a/rho_a^2 + sigma_b/rho_b^2 - Pi_ab I + R_ab f^n) . grad`.
//!
//! Callers pass `s = sigma_a/rho_a^2 + sigma_b/rho_b^2 (+ R_ab f^n)` as a Sym6 and `pi = Pi_ab`.

use rcsph_exchange::tensor::Sym6;

/// One neighbour's contribution to `dv_a/dt`.
#[inline]
pub fn acceleration(m_b: f64, s: &Sym6, pi: f64, grad: &[f64; 3]) -> [f64; 3] {
    let (g0, g1, g2) = (grad[0], grad[1], grad[2]);
    [
        m_b * ((s[0] - pi) * g0 + s[3] * g1 + s[5] * g2),
        m_b * (s[3] * g0 + (s[1] - pi) * g1 + s[4] * g2),
        m_b * (s[5] * g0 + s[4] * g1 + (s[2] - pi) * g2),
    ]
}

/// `sigma / rho^2`, the per-particle factor of the stress term.
#[inline]
pub fn stress_over_rho2(sigma: &Sym6, rho: f64) -> Sym6 {
    let f = 1.0 / (rho * rho);
    sigma.map(|s| s * f)
}
