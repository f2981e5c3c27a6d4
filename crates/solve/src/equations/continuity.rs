//! Continuity: `drho_a/dt = sum_b m_b v_ab . grad`.

/// One neighbour's contribution to `drho_a/dt`.
#[inline]
pub fn density_rate(m_b: f64, v_ab: &[f64; 3], grad: &[f64; 3]) -> f64 {
    m_b * super::dot(v_ab, grad)
}
