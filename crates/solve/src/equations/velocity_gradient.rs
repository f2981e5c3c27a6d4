//! Velocity gradient `L_a = sum_b (m_b/rho_b) (v_b - v_a) (x) grad`; `D = sym(L)`, `W = skew(L)`.

use nalgebra::Matrix3;
use rcsph_exchange::tensor::Sym6;

/// Adds one neighbour's contribution, `vol_b = m_b / rho_b`, to the row-major gradient `l`.
#[inline]
pub fn accumulate(l: &mut [f64; 9], vol_b: f64, v_ab: &[f64; 3], grad: &[f64; 3]) {
    for r in 0..3 {
        let dv = -vol_b * v_ab[r];
        for c in 0..3 {
            l[3 * r + c] += dv * grad[c];
        }
    }
}

/// Strain increment `sym(L) dt` and spin increment `skew(L) dt`.
pub fn split(l: &[f64; 9], dt: f64) -> (Sym6, Matrix3<f64>) {
    let m = Matrix3::from_row_slice(l) * dt;
    let w = (m - m.transpose()) * 0.5;
    (rcsph_exchange::tensor::from_matrix(&m), w)
}
