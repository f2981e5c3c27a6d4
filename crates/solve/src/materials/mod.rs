//! Constitutive models behind one small trait, [`Material`].
//!
//! The particle dynamics (equations, integrator) know nothing of plasticity or damage: per
//! particle they hand a material the strain and spin increments of one step and get the new
//! Cauchy stress back. Whatever history a model needs (effective stress, plastic strains, damage)
//! lives in a per-particle slice of `history_len()` numbers that the model alone reads and writes;
//! a model that needs none (elastic) stores none.

pub mod elastic;

use rcsph_exchange::tensor::Sym6;
use rcsph_exchange::{scene::Model, MaterialInstance};
use nalgebra::Matrix3;

/// The deformation of one material point over one step.
#[derive(Debug, Clone, Copy)]
pub struct StrainStep {
    /// Strain increment `D dt` (symmetric part of the velocity gradient times dt).
    pub deps: Sym6,
    /// Spin increment `W dt` (skew part of the velocity gradient times dt), for the Jaumann rate.
    pub spin: Matrix3<f64>,
    /// Total strain after this step, integrated by the solver (tensile damage reads it).
    pub strain: Sym6,
    /// Particle size, for the crack-band regularisation.
    pub dx: f64,
}

/// Per-particle state a material reports for output, read from its history.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PointReport {
    pub damage_tension: f64,
    pub damage_compression: f64,
    pub plastic_strain: f64,
    /// [`rcsph_exchange::frame::flag`] bits (cracked, crushed).
    pub flags: u8,
}

/// A constitutive model. Implementations are immutable parameter sets, shared across threads.
pub trait Material: Send + Sync + std::fmt::Debug {
    /// Reference density (kg/m^3).
    fn density(&self) -> f64;
    /// P-wave modulus `K + 4G/3` (Pa): sets the sound speed, the time step and contact stiffness.
    fn p_wave_modulus(&self) -> f64;
    /// Number of history values per particle.
    fn history_len(&self) -> usize {
        0
    }
    /// Initial history of a virgin particle.
    fn init_history(&self, _history: &mut [f64]) {}
    /// Advances `stress` (Cauchy, in: start of step, out: end of step) by one step, including the
    /// Jaumann rotation `(W sigma - sigma W) dt`. Returns the energy dissipated in this step
    /// per unit volume (J/m^3): plastic work and damage.
    fn update(&self, stress: &mut Sym6, history: &mut [f64], step: &StrainStep) -> f64;
    /// What the history says for output.
    fn report(&self, _history: &[f64]) -> PointReport {
        PointReport::default()
    }
}

/// Jaumann co-rotation of a symmetric tensor: `t + W t - t W` for the spin increment `W dt`.
pub fn rotate(t: &Sym6, spin: &Matrix3<f64>) -> Sym6 {
    use rcsph_exchange::tensor::{from_matrix, to_matrix};
    let m = to_matrix(t);
    let r = spin * m - m * spin;
    let mut out = *t;
    let d = from_matrix(&r);
    for k in 0..6 {
        out[k] += d[k];
    }
    out
}

/// Lame constants `(lambda, mu)` from E and nu.
pub fn lame(e: f64, nu: f64) -> (f64, f64) {
    (e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), e / (2.0 * (1.0 + nu)))
}

/// Isotropic elastic stress increment `lambda tr(de) I + 2 mu de`.
pub fn hooke(lambda: f64, mu: f64, de: &Sym6) -> Sym6 {
    let tr = de[0] + de[1] + de[2];
    [
        lambda * tr + 2.0 * mu * de[0],
        lambda * tr + 2.0 * mu * de[1],
        lambda * tr + 2.0 * mu * de[2],
        2.0 * mu * de[3],
        2.0 * mu * de[4],
        2.0 * mu * de[5],
    ]
}

/// Builds the model for one material instance (its `scale` multiplies stiffness, strength and
/// density) under the scene's `[model]` switches.
pub fn build(instance: &MaterialInstance, _switches: &Model) -> Box<dyn Material> {
    use rcsph_exchange::scene::MaterialSpec;
    let s = instance.scale;
    match &instance.spec {
        MaterialSpec::Elastic(m) => Box::new(elastic::Elastic::new(m.density * s, m.youngs_modulus * s, m.poisson_ratio)),
        // Concrete and steel arrive with issue 4; until then they run elastic.
        other => Box::new(elastic::Elastic::new(other.density() * s, other.youngs_modulus() * s, other.poisson_ratio())),
    }
}
