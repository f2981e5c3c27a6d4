//! von Mises plasticity with linear isotropic hardening (METHOD.md section 5): rebar and links.
//!
//! Radial return on `q = sqrt(3 J2) <= fy + H eps_p`, where `eps_p` is the equivalent plastic
//! strain (`d eps_p = sqrt(2/3 deps^p : deps^p)`, equal to the axial plastic strain in uniaxial
//! stress). `H` is therefore the plastic modulus `d sigma / d eps^p` of a uniaxial test, and the
//! elastic-plastic tangent there is `E H / (E + H)`.
//!
//! History: `[eps_p]`, one number.

use super::{compliance, dissipation, hooke, lame, rotate, Material, PointReport, StrainStep};
use rcsph_exchange::tensor::{deviator, j2, trace, Sym6};

/// Parameters after `scale` (see [`super::build`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VonMisesParams {
    pub density: f64,
    pub youngs_modulus: f64,
    pub poisson_ratio: f64,
    pub yield_stress: f64,
    /// Plastic modulus H (Pa).
    pub hardening_modulus: f64,
}

#[derive(Debug, Clone)]
pub struct VonMises {
    density: f64,
    lambda: f64,
    mu: f64,
    yield_stress: f64,
    hardening: f64,
}

/// Index of the equivalent plastic strain in the history.
const EPS_P: usize = 0;

impl VonMises {
    pub fn new(p: &VonMisesParams) -> Self {
        let (lambda, mu) = lame(p.youngs_modulus, p.poisson_ratio);
        Self {
            density: p.density,
            lambda,
            mu,
            yield_stress: p.yield_stress,
            hardening: p.hardening_modulus,
        }
    }

    /// Current yield stress `fy + H eps_p`.
    pub fn flow_stress(&self, history: &[f64]) -> f64 {
        self.yield_stress + self.hardening * history[EPS_P]
    }

    /// `sqrt(3 J2) - (fy + H eps_p)`: zero on the surface, negative inside.
    pub fn yield_function(&self, stress: &Sym6, history: &[f64]) -> f64 {
        (3.0 * j2(stress)).sqrt() - self.flow_stress(history)
    }
}

impl Material for VonMises {
    fn density(&self) -> f64 {
        self.density
    }
    fn p_wave_modulus(&self) -> f64 {
        self.lambda + 2.0 * self.mu
    }
    fn stored_energy(&self, stress: &Sym6, _history: &[f64]) -> f64 {
        0.5 * rcsph_exchange::tensor::ddot(stress, &super::compliance(self.lambda, self.mu, stress))
    }
    fn history_len(&self) -> usize {
        1
    }
    fn history_names(&self) -> Vec<String> {
        vec!["plastic_strain".into()]
    }
    fn init_history(&self, history: &mut [f64]) {
        history[EPS_P] = 0.0;
    }
    fn update(&self, stress: &mut Sym6, history: &mut [f64], step: &StrainStep) -> f64 {
        let inc = hooke(self.lambda, self.mu, &step.deps);
        let mut trial = rotate(stress, &step.spin);
        for k in 0..6 {
            trial[k] += inc[k];
        }
        let q = (3.0 * j2(&trial)).sqrt();
        let excess = q - self.flow_stress(history);
        if excess <= 0.0 {
            *stress = trial;
            return 0.0;
        }
        // Radial return: q shrinks by 3 G dgamma while the flow stress grows by H dgamma.
        let dgamma = excess / (3.0 * self.mu + self.hardening);
        let shrink = 1.0 - 3.0 * self.mu * dgamma / q;
        let s = deviator(&trial);
        let p = trace(&trial) / 3.0;
        for k in 0..6 {
            stress[k] = shrink * s[k] + if k < 3 { p } else { 0.0 };
        }
        history[EPS_P] += dgamma;
        // deps^p = C^-1 (trial - sigma); no damage.
        let back = [0, 1, 2, 3, 4, 5].map(|k| trial[k] - stress[k]);
        dissipation(
            stress,
            &compliance(self.lambda, self.mu, &back),
            stress,
            &[0.0; 6],
        )
    }
    fn report(&self, history: &[f64]) -> PointReport {
        PointReport {
            plastic_strain: history[EPS_P],
            ..PointReport::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;

    fn steel() -> VonMises {
        VonMises::new(&VonMisesParams {
            density: 7850.0,
            youngs_modulus: 202e9,
            poisson_ratio: 0.3,
            yield_stress: 366e6,
            hardening_modulus: 2.02e9,
        })
    }

    fn step(deps: Sym6) -> StrainStep {
        StrainStep {
            deps,
            spin: Matrix3::zeros(),
            strain: [0.0; 6],
            dx: 0.01,
        }
    }

    #[test]
    fn pure_shear_yields_at_fy_over_sqrt3_and_stays_on_surface() {
        let m = steel();
        let mut s = [0.0; 6];
        let mut h = [0.0];
        let mut dissipated = 0.0;
        for _ in 0..400 {
            dissipated += m.update(&mut s, &mut h, &step([0.0, 0.0, 0.0, 1e-5, 0.0, 0.0]));
            assert!(m.yield_function(&s, &h) < 1e-9 * 366e6);
        }
        assert!(h[0] > 0.0);
        // On the surface at the end: tau = (fy + H eps_p)/sqrt(3).
        assert!((s[3] - m.flow_stress(&h) / 3f64.sqrt()).abs() < 1e-9 * 366e6);
        // Plastic work of pure shear: sum of tau * 2 deps^p_xy, positive and of the order fy eps_p.
        assert!(
            dissipated > 0.9 * 366e6 * h[0] && dissipated < 1.1 * m.flow_stress(&h) * h[0],
            "{dissipated}"
        );
    }

    #[test]
    fn stress_work_is_stored_plus_dissipated_energy() {
        // Cyclic shear with tension: elastic, plastic and reverse-plastic steps.
        let m = steel();
        let mut s = [0.0; 6];
        let mut h = [0.0];
        let (mut work, mut dissipated) = (0.0, 0.0);
        for (total, n) in [
            ([3e-3, 0.0, 0.0, 4e-3, 0.0, 0.0], 2000),
            ([-5e-3, 1e-3, 0.0, -6e-3, 2e-3, 0.0], 2000),
        ] {
            let deps = total.map(|v: f64| v / n as f64);
            for _ in 0..n {
                let s0 = s;
                dissipated += m.update(&mut s, &mut h, &step(deps));
                let mid = [0, 1, 2, 3, 4, 5].map(|k| 0.5 * (s0[k] + s[k]));
                work += rcsph_exchange::tensor::ddot(&mid, &deps);
            }
        }
        let stored = m.stored_energy(&s, &h);
        assert!(dissipated > 0.5 * work);
        assert!(
            (work - stored - dissipated).abs() < 1e-3 * work,
            "{work} {stored} {dissipated}"
        );
    }

    #[test]
    fn elastic_steps_dissipate_nothing() {
        let m = steel();
        let mut s = [0.0; 6];
        let mut h = [0.0];
        assert_eq!(
            m.update(&mut s, &mut h, &step([1e-4, -3e-5, 0.0, 2e-5, 0.0, 0.0])),
            0.0
        );
        assert_eq!(h[0], 0.0);
    }
}
