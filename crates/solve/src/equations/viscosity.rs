//! Monaghan (1985) artificial viscosity with pair means (METHOD.md section 2).

/// `Pi_ab`: zero for separating pairs, else `(-alpha c_ab mu + beta mu^2) / rho_ab` with
/// `mu = h_ab v_ab.x_ab / (|x_ab|^2 + 0.01 h_ab^2)`.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn pi(alpha: f64, beta: f64, vx: f64, r2: f64, h_ab: f64, c_ab: f64, rho_ab: f64) -> f64 {
    if vx >= 0.0 {
        return 0.0;
    }
    let mu = h_ab * vx / (r2 + 0.01 * h_ab * h_ab);
    (-alpha * c_ab * mu + beta * mu * mu) / rho_ab
}
