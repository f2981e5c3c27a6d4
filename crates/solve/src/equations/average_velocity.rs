//! Average velocity (XSPH, paper Eq. 22 with Monaghan's smoothing sign, METHOD.md section 2):
//! rebar positions move with `v_a + psi sum_b (m_b/rho_b) (v_b - v_a) W_ab`.

/// One neighbour's contribution to the sum (before the factor psi).
#[inline]
pub fn term(vol_b: f64, v_ab: &[f64; 3], w: f64) -> [f64; 3] {
    let f = -vol_b * w;
    [f * v_ab[0], f * v_ab[1], f * v_ab[2]]
}
