//! Velocity gradient `L_a = (1/rho_a) sum_b m_b (v_b - v_a) (x) grad`; `D = sym(L)`, `W = skew(L)`.
//!
//! METHOD.md writes the weight `m_b/rho_b`. That is not the work conjugate of its momentum
//! equation `sum_b m_b (sigma_a/rho_a^2 + sigma_b/rho_b^2) grad`, and where neighbours differ in
//! density (rebar cells in concrete) the strain rate the materials see then does not match the
//! work the forces do: the K2000 beam's energy error grew 0.8 %/ms. With `m_b / rho_a` it is
//! conserved to 1e-4 (docs/model.md sections 11-12; `tests/pipeline.rs`). The two agree where
//! `rho_a = rho_b`. The caller passes the weight `m_b` and divides the sum by `rho_a`.

use nalgebra::Matrix3;
use rcsph_exchange::tensor::Sym6;

/// Adds one neighbour's contribution with weight `vol_b` (the caller's choice) to the row-major
/// gradient `l`.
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
