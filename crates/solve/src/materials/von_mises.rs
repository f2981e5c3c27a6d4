//! von Mises plasticity with linear isotropic hardening (METHOD.md section 5): rebar and links.
//!
//! Radial return on `q = sqrt(3 J2) <= fy + H eps_p`, where `eps_p` is the equivalent plastic
//! strain (`d eps_p = sqrt(2/3 deps^p : deps^p)`, equal to the axial plastic strain in uniaxial
//! stress). `H` is therefore the plastic modulus `d sigma / d eps^p` of a uniaxial test, and the
//! elastic-plastic tangent there is `E H / (E + H)`.
//!
//! With `rate` (Cowper-Symonds, docs/model.md 22) the flow stress is scaled by
//! `1 + (rate / C)^(1/P)` at the step's effective strain rate `sqrt(2/3 e:e) / dt`, `e` the
//! deviatoric strain increment.
//!
//! History: `[eps_p]`, one number.

use super::rate::CowperSymonds;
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
    /// Strain-rate hardening; `None` is rate-independent (METHOD.md).
    pub rate: Option<CowperSymonds>,
}

#[derive(Debug, Clone)]
pub struct VonMises {
    density: f64,
    lambda: f64,
    mu: f64,
    yield_stress: f64,
    hardening: f64,
    rate: Option<CowperSymonds>,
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
            rate: p.rate,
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
        // Without a rate law `k` is 1 and the products below are exact. The effective strain
        // increment `sqrt(2/3 e:e)` is `sqrt(4/3 J2)` of the increment.
        let k = self.rate.map_or(1.0, |law| {
            law.step_factor((4.0 / 3.0 * j2(&step.deps)).sqrt(), step.dt)
        });
        let excess = q - k * self.flow_stress(history);
        if excess <= 0.0 {
            *stress = trial;
            return 0.0;
        }
        // Radial return: q shrinks by 3 G dgamma while the flow stress grows by k H dgamma.
        let dgamma = excess / (3.0 * self.mu + k * self.hardening);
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
            rate: None,
        })
    }

    fn step(deps: Sym6) -> StrainStep {
        StrainStep {
            deps,
            spin: Matrix3::zeros(),
            strain: [0.0; 6],
            dx: 0.01,
            dt: 1e-6,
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

    /// docs/model.md 22: isochoric extension `[e, -e/2, -e/2]` per step of `dt` has the
    /// effective strain rate `e / dt`; with Cowper-Symonds (C = 40.4 /s, P = 5) and no hardening
    /// the stress settles on `q = fy (1 + (rate / C)^(1/P))` (1.4772 fy at 1 /s, 1.3011 at 0.1
    /// /s); without the law on `fy`, whatever the step's `dt`.
    #[test]
    fn cowper_symonds_scales_the_flow_stress_at_the_steps_strain_rate() {
        let with = |rate: Option<CowperSymonds>| {
            VonMises::new(&VonMisesParams {
                density: 7850.0,
                youngs_modulus: 202e9,
                poisson_ratio: 0.3,
                yield_stress: 366e6,
                hardening_modulus: 0.0,
                rate,
            })
        };
        let law = Some(CowperSymonds { c: 40.4, p: 5.0 });
        let e = 1e-6;
        for (rate, want) in [(1.0, 1.4772256), (0.1, 1.3011090)] {
            let m = with(law);
            let (mut s, mut h) = ([0.0; 6], [0.0]);
            let st = StrainStep {
                dt: e / rate,
                ..step([e, -0.5 * e, -0.5 * e, 0.0, 0.0, 0.0])
            };
            for _ in 0..20_000 {
                m.update(&mut s, &mut h, &st);
            }
            assert!(h[0] > 0.0);
            let q = (3.0 * j2(&s)).sqrt();
            assert!(
                (q / 366e6 - want).abs() < 1e-6,
                "rate {rate}: q/fy {}",
                q / 366e6
            );
        }
        // No law: on fy, and the step's dt changes nothing, to the bit.
        let (a, b) = (with(None), with(None));
        let (mut sa, mut ha, mut sb, mut hb) = ([0.0; 6], [0.0], [0.0; 6], [0.0]);
        let st = step([e, -0.5 * e, -0.5 * e, 3e-7, 0.0, 0.0]);
        for _ in 0..5000 {
            a.update(&mut sa, &mut ha, &st);
            b.update(&mut sb, &mut hb, &StrainStep { dt: 1.0, ..st });
        }
        assert_eq!(sa, sb);
        assert!(((3.0 * j2(&sa)).sqrt() / 366e6 - 1.0).abs() < 1e-12);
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
