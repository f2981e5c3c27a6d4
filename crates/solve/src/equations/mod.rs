//! The SPH equations of METHOD.md section 2, each as a function of one neighbour pair.
//!
//! Pair quantities use `h_ab = (h_a + h_b)/2` and pair means, so every force term is
//! antisymmetric in a and b and momentum is conserved to round-off. `x_ab = x_a - x_b`,
//! `v_ab = v_a - v_b`, `grad = grad_a W(x_ab, h_ab)`.

pub mod artificial_stress;
pub mod average_velocity;
pub mod bar_line;
pub mod continuity;
pub mod hourglass;
pub mod kernel_correction;
pub mod momentum;
pub mod velocity_gradient;
pub mod viscosity;

#[inline]
pub fn sub(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline]
pub fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
