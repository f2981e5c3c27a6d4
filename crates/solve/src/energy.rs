//! The energy balance of METHOD.md section 3.
//!
//! `kinetic + internal + dissipated + contact = input`, where internal is the stress work minus
//! what the materials dissipate (minus the work of the artificial stress, which stores energy
//! like a stress when it is on), dissipated is that material dissipation (plastic and damage) plus
//! the work of the artificial viscosity, contact is the penalty energy stored in the contacts,
//! and input is the initial kinetic and contact energy plus the work of gravity and of clamps
//! that move. The accumulators are integrated step by step and travel in checkpoints.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Energy {
    pub initial_kinetic: f64,
    pub initial_contact: f64,
    pub gravity_work: f64,
    /// Work done by prescribed (clamp) velocities on the particles they hold.
    pub clamp_work: f64,
    /// Integral of `V sigma : D dt` over all particles.
    pub stress_work: f64,
    /// Plastic and damage dissipation returned by the materials.
    pub material_dissipation: f64,
    /// Work of the artificial viscosity.
    pub viscous: f64,
    /// Work done by the artificial-stress forces on the particles.
    pub artificial_stress_work: f64,
    /// Current kinetic energy (particles and impactor).
    pub kinetic: f64,
    /// Current penalty energy of all contacts.
    pub contact: f64,
}

impl Energy {
    pub fn internal(&self) -> f64 {
        self.stress_work - self.material_dissipation - self.artificial_stress_work
    }
    pub fn dissipated(&self) -> f64 {
        self.material_dissipation + self.viscous
    }
    pub fn input(&self) -> f64 {
        self.initial_kinetic + self.initial_contact + self.gravity_work + self.clamp_work
    }
    /// Energy balance error relative to the input energy.
    pub fn error(&self) -> f64 {
        let total = self.kinetic + self.internal() + self.dissipated() + self.contact;
        let scale = self
            .input()
            .abs()
            .max(self.kinetic + self.internal().abs() + self.contact);
        if scale > 0.0 {
            (total - self.input()).abs() / scale
        } else {
            0.0
        }
    }
}

/// `sum m |v|^2 / 2`, summed in index order.
pub fn kinetic(mass: &[f64], vel: &[[f64; 3]]) -> f64 {
    mass.iter()
        .zip(vel)
        .map(|(m, v)| 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn balanced_ledger_has_zero_error() {
        // 10 J in; 4 kinetic, 3 stored elastically (5 of stress work, 2 of it plastic), 1 viscous,
        // 0 contact: kinetic + internal + dissipated = 4 + 3 + 3 = 10.
        let e = Energy {
            initial_kinetic: 10.0,
            stress_work: 5.0,
            material_dissipation: 2.0,
            viscous: 1.0,
            kinetic: 4.0,
            ..Default::default()
        };
        assert_eq!(e.error(), 0.0);
        let off = Energy { kinetic: 5.0, ..e };
        assert!((off.error() - 0.1).abs() < 1e-15);
    }
}
