//! Linear isotropic elasticity with the Jaumann rate: the reference path of the solver.

use super::{hooke, lame, rotate, Material, StrainStep};
use rcsph_exchange::tensor::Sym6;

#[derive(Debug, Clone)]
pub struct Elastic {
    density: f64,
    lambda: f64,
    mu: f64,
}

impl Elastic {
    pub fn new(density: f64, youngs_modulus: f64, poisson_ratio: f64) -> Self {
        let (lambda, mu) = lame(youngs_modulus, poisson_ratio);
        Self {
            density,
            lambda,
            mu,
        }
    }
}

impl Material for Elastic {
    fn density(&self) -> f64 {
        self.density
    }
    fn p_wave_modulus(&self) -> f64 {
        self.lambda + 2.0 * self.mu
    }
    fn stored_energy(&self, stress: &Sym6, _history: &[f64]) -> f64 {
        0.5 * rcsph_exchange::tensor::ddot(stress, &super::compliance(self.lambda, self.mu, stress))
    }
    fn update(&self, stress: &mut Sym6, _history: &mut [f64], step: &StrainStep) -> f64 {
        let rotated = rotate(stress, &step.spin);
        let inc = hooke(self.lambda, self.mu, &step.deps);
        for k in 0..6 {
            stress[k] = rotated[k] + inc[k];
        }
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;

    #[test]
    fn uniaxial_strain_gives_p_wave_modulus() {
        let m = Elastic::new(2350.0, 20.5e9, 0.17);
        let mut s = [0.0; 6];
        let step = StrainStep {
            deps: [1e-4, 0.0, 0.0, 0.0, 0.0, 0.0],
            spin: Matrix3::zeros(),
            strain: [0.0; 6],
            dx: 0.01,
            dt: 1e-6,
        };
        m.update(&mut s, &mut [], &step);
        assert!((s[0] / 1e-4 - m.p_wave_modulus()).abs() < 1e-3);
        // Stored energy of uniaxial strain: M eps^2 / 2.
        let want = 0.5 * m.p_wave_modulus() * 1e-8;
        assert!((m.stored_energy(&s, &[]) - want).abs() < 1e-9 * want);
    }
}
