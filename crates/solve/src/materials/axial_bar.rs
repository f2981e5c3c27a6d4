//! The steel of a composite rebar cell as a bar: stress along its axis only, 1-D von Mises
//! with linear isotropic hardening (docs/model.md 9.14).
//!
//! Why: a bar of steel fraction `f < 1` in a cell of concrete carries load along itself; across
//! itself it is a thin rod that the concrete flows around. Under iso-strain 3-D von Mises the
//! steel part also takes the cell's lateral strain, and where the concrete has cracked that
//! strain is large: at dx = 12.5 mm the bar cells' steel carried 250-380 MPa across the bar and,
//! on its confined 3-D yield surface, 690-780 MPa along it, twice `fy` (docs/validation.md). Here
//! the axial stress `s` obeys `|s| <= fy + H eps_p`, the uniaxial reading of the von Mises model
//! of METHOD.md section 5 (same `E`, `fy`, `H`), and the part's stress is `s d (x) d`.
//!
//! The axis `d` is a material line: each step turns it by the spin increment,
//! `d <- (d + W dt d) / |...|`, which is the Jaumann rotation of `s d (x) d` that every other
//! model applies to its stress, so a rigid rotation carries the bar's stress with it.
//!
//! With a rate law (docs/model.md 22) the flow stress is scaled at the axial strain rate
//! `|d . deps . d| / dt`, as the 3-D model scales it at its effective rate.
//!
//! History: `[s, eps_p, d_x, d_y, d_z]`.

use super::rate::CowperSymonds;
use super::{Material, PointReport, StrainStep};
use rcsph_exchange::tensor::Sym6;

/// A bar of (scaled) steel along a unit axis.
#[derive(Debug, Clone)]
pub struct AxialBar {
    density: f64,
    youngs_modulus: f64,
    yield_stress: f64,
    hardening: f64,
    rate: Option<CowperSymonds>,
    axis: [f64; 3],
}

const S: usize = 0;
const EPS_P: usize = 1;
const D: usize = 2;

impl AxialBar {
    /// The von Mises parameters (already scaled by the steel fraction) along `axis`, a unit
    /// vector (the particle set's check guarantees it).
    pub fn new(p: &super::von_mises::VonMisesParams, axis: [f64; 3]) -> Self {
        Self {
            density: p.density,
            youngs_modulus: p.youngs_modulus,
            yield_stress: p.yield_stress,
            hardening: p.hardening_modulus,
            rate: p.rate,
            axis,
        }
    }

    /// Current yield stress `fy + H eps_p`.
    pub fn flow_stress(&self, history: &[f64]) -> f64 {
        self.yield_stress + self.hardening * history[EPS_P]
    }

    /// The axial stress `s` and the current axis in the history.
    pub fn axial(history: &[f64]) -> (f64, [f64; 3]) {
        (history[S], [history[D], history[D + 1], history[D + 2]])
    }
}

/// `s d (x) d` as `[xx, yy, zz, xy, yz, zx]`.
fn dyad(s: f64, d: &[f64; 3]) -> Sym6 {
    [
        s * d[0] * d[0],
        s * d[1] * d[1],
        s * d[2] * d[2],
        s * d[0] * d[1],
        s * d[1] * d[2],
        s * d[2] * d[0],
    ]
}

impl Material for AxialBar {
    fn density(&self) -> f64 {
        self.density
    }
    /// A bar's wave modulus is `E` (the rod speed `sqrt(E / rho)`).
    fn p_wave_modulus(&self) -> f64 {
        self.youngs_modulus
    }
    fn history_len(&self) -> usize {
        5
    }
    fn history_names(&self) -> Vec<String> {
        [
            "axial_stress",
            "plastic_strain",
            "axis_x",
            "axis_y",
            "axis_z",
        ]
        .map(String::from)
        .to_vec()
    }
    fn init_history(&self, h: &mut [f64]) {
        h[S] = 0.0;
        h[EPS_P] = 0.0;
        h[D..D + 3].copy_from_slice(&self.axis);
    }
    fn update(&self, stress: &mut Sym6, h: &mut [f64], step: &StrainStep) -> f64 {
        let (s0, d0) = Self::axial(h);
        let w = &step.spin;
        let mut d = [0.0; 3];
        for (i, di) in d.iter_mut().enumerate() {
            *di = d0[i] + w[(i, 0)] * d0[0] + w[(i, 1)] * d0[1] + w[(i, 2)] * d0[2];
        }
        let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        d = d.map(|v| v / n);
        // Axial strain increment d . deps . d (shear components are tensor, not engineering).
        let e = &step.deps;
        let de = e[0] * d[0] * d[0]
            + e[1] * d[1] * d[1]
            + e[2] * d[2] * d[2]
            + 2.0 * (e[3] * d[0] * d[1] + e[4] * d[1] * d[2] + e[5] * d[2] * d[0]);
        let trial = s0 + self.youngs_modulus * de;
        // Without a rate law `k` is 1 and the products below are exact.
        let k = self
            .rate
            .map_or(1.0, |law| law.step_factor(de.abs(), step.dt));
        let excess = trial.abs() - k * self.flow_stress(h);
        let (s, dissipated) = if excess <= 0.0 {
            (trial, 0.0)
        } else {
            // Return: |s| shrinks by E dgamma while the flow stress grows by k H dgamma.
            let dgamma = excess / (self.youngs_modulus + k * self.hardening);
            let s = trial - trial.signum() * self.youngs_modulus * dgamma;
            h[EPS_P] += dgamma;
            (s, s.abs() * dgamma)
        };
        h[S] = s;
        h[D..D + 3].copy_from_slice(&d);
        *stress = dyad(s, &d);
        dissipated
    }
    fn report(&self, h: &[f64]) -> PointReport {
        PointReport {
            plastic_strain: h[EPS_P],
            ..PointReport::default()
        }
    }
    fn stored_energy(&self, _stress: &Sym6, h: &[f64]) -> f64 {
        0.5 * h[S] * h[S] / self.youngs_modulus
    }
    fn bar_axis(&self) -> Option<[f64; 3]> {
        Some(self.axis)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::materials::rate::CowperSymonds;
    use crate::materials::von_mises::VonMisesParams;
    use nalgebra::Matrix3;

    const E: f64 = 202e9;
    const FY: f64 = 366e6;
    const H: f64 = 2.02e9;

    fn bar(axis: [f64; 3]) -> (AxialBar, [f64; 5]) {
        bar_with(axis, None)
    }

    fn bar_with(axis: [f64; 3], rate: Option<CowperSymonds>) -> (AxialBar, [f64; 5]) {
        let m = AxialBar::new(
            &VonMisesParams {
                density: 7850.0,
                youngs_modulus: E,
                poisson_ratio: 0.3,
                yield_stress: FY,
                hardening_modulus: H,
                rate,
            },
            axis,
        );
        let mut h = [0.0; 5];
        m.init_history(&mut h);
        (m, h)
    }

    fn step(deps: Sym6, spin: Matrix3<f64>) -> StrainStep {
        StrainStep {
            deps,
            spin,
            strain: [0.0; 6],
            dx: 0.01,
            dt: 1e-6,
        }
    }

    /// docs/model.md 22: pulled along its axis (here y) at `de / dt` = 1 /s with Cowper-Symonds
    /// (C = 40.4 /s, P = 5), the bar's axial stress flows on `k (fy + H eps_p)`, `k = 1.4772`.
    #[test]
    fn cowper_symonds_scales_the_bars_flow_stress() {
        let law = CowperSymonds { c: 40.4, p: 5.0 };
        let (m, mut h) = bar_with([0.0, 1.0, 0.0], Some(law));
        let mut s = [0.0; 6];
        let de = 1e-6;
        let st = StrainStep {
            dt: de,
            ..step([0.0, de, 0.0, 0.0, 0.0, 0.0], Matrix3::zeros())
        };
        for _ in 0..10_000 {
            m.update(&mut s, &mut h, &st);
        }
        let (axial, _) = AxialBar::axial(&h);
        let k = 1.0 + (1.0f64 / 40.4).powf(0.2);
        assert!(h[EPS_P] > 0.0);
        assert!(
            (axial - k * m.flow_stress(&h)).abs() < 1e-9 * FY,
            "{axial} against {}",
            k * m.flow_stress(&h)
        );
        assert!((s[1] - axial).abs() < 1e-6 * FY);
    }

    #[test]
    fn tension_along_the_bar_follows_the_bilinear_curve() {
        let (m, mut h) = bar([1.0, 0.0, 0.0]);
        let mut s = [0.0; 6];
        let n = 1000;
        let total = 5e-3;
        for _ in 0..n {
            m.update(
                &mut s,
                &mut h,
                &step(
                    [total / n as f64, 0.0, 0.0, 0.0, 0.0, 0.0],
                    Matrix3::zeros(),
                ),
            );
        }
        // Bilinear: fy + E H / (E + H) (eps - fy / E), exact for any step size past yield.
        let expected = FY + E * H / (E + H) * (total - FY / E);
        assert!((s[0] / expected - 1.0).abs() < 1e-12, "{} {expected}", s[0]);
        assert!(s[1..].iter().all(|&v| v == 0.0));
        assert!((h[EPS_P] - (total - s[0] / E)).abs() < 1e-15);
    }

    #[test]
    fn strain_across_the_bar_and_shear_carry_no_steel_stress() {
        let (m, mut h) = bar([1.0, 0.0, 0.0]);
        let mut s = [0.0; 6];
        // What cracked concrete does to a bar cell: large lateral strains and shear.
        for _ in 0..100 {
            m.update(
                &mut s,
                &mut h,
                &step([0.0, 4e-5, -2e-5, 0.0, 3e-5, 0.0], Matrix3::zeros()),
            );
        }
        assert_eq!(s, [0.0; 6]);
        assert_eq!(h[EPS_P], 0.0);
    }

    #[test]
    fn an_inclined_bar_takes_the_strain_along_itself() {
        // Axis (3, 4, 0)/5 under uniaxial strain e along x: axial strain e * 9/25.
        let (m, mut h) = bar([0.6, 0.8, 0.0]);
        let mut s = [0.0; 6];
        m.update(
            &mut s,
            &mut h,
            &step([1e-4, 0.0, 0.0, 0.0, 0.0, 0.0], Matrix3::zeros()),
        );
        let axial = E * 1e-4 * 0.36;
        assert!((h[S] / axial - 1.0).abs() < 1e-12);
        assert!((s[3] / (axial * 0.48) - 1.0).abs() < 1e-12);
        // A pure shear strain along the axis pair: d.deps.d = 2 e_xy dx dy.
        let (m, mut h) = bar([0.6, 0.8, 0.0]);
        m.update(
            &mut s,
            &mut h,
            &step([0.0, 0.0, 0.0, 1e-4, 0.0, 0.0], Matrix3::zeros()),
        );
        assert!((h[S] / (E * 2e-4 * 0.48) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_rigid_rotation_carries_the_stress_with_the_bar() {
        // Stretch along x, then turn about z by 90 degrees in small spin steps with no strain:
        // the stress lies along y, with the same magnitude.
        let (m, mut h) = bar([1.0, 0.0, 0.0]);
        let mut s = [0.0; 6];
        m.update(
            &mut s,
            &mut h,
            &step([1e-3, 0.0, 0.0, 0.0, 0.0, 0.0], Matrix3::zeros()),
        );
        let s_axial = h[S];
        let n = 2000;
        let a = std::f64::consts::FRAC_PI_2 / n as f64;
        // W dt for a rotation rate about z: W_xy = -a, W_yx = a.
        let w = Matrix3::new(0.0, -a, 0.0, a, 0.0, 0.0, 0.0, 0.0, 0.0);
        for _ in 0..n {
            m.update(&mut s, &mut h, &step([0.0; 6], w));
        }
        assert_eq!(h[S], s_axial);
        // The forward-Euler turn with renormalisation lags by O(a): angle atan(a) per step.
        let turned = (n as f64 * a.atan()).sin();
        assert!(
            (s[1] / (s_axial * turned * turned) - 1.0).abs() < 1e-9,
            "{s:?}"
        );
        assert!(s[0].abs() < 1e-6 * s_axial);
    }

    #[test]
    fn cyclic_stress_work_is_stored_plus_dissipated() {
        let (m, mut h) = bar([0.0, 0.0, 1.0]);
        let mut s = [0.0; 6];
        let (mut work, mut dissipated) = (0.0, 0.0);
        for (total, n) in [(4e-3, 2000), (-7e-3, 3000), (2e-3, 1000)] {
            let deps = [0.0, 1e-5 / n as f64, total / n as f64, 0.0, 0.0, 0.0];
            for _ in 0..n {
                let s0 = s;
                dissipated += m.update(&mut s, &mut h, &step(deps, Matrix3::zeros()));
                let mid = [0, 1, 2, 3, 4, 5].map(|k| 0.5 * (s0[k] + s[k]));
                work += rcsph_exchange::tensor::ddot(&mid, &deps);
            }
        }
        let stored = m.stored_energy(&s, &h);
        assert!(dissipated > 0.5 * work);
        assert!(
            (work - stored - dissipated).abs() < 2e-3 * work,
            "{work} {stored} {dissipated}"
        );
    }
}
