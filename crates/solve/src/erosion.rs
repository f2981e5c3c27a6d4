//! Erosion (METHOD.md section 6, paper Eq. 23).
//!
//! `eps_eff = (2/3) sqrt(max(0, e11^2 + e22^2 + e33^2 + 5 (e11 e22 + e22 e33 + e33 e11)
//! + 3 (e12^2 + e23^2 + e31^2)))` of the one-step strain increment (default), of the total
//! strain, or of the strain rate times a fixed time (`rate`, docs/model.md 21). A particle
//! beyond the limit is eroded: it keeps mass and momentum, its stress is zero from then on, its
//! smoothing length shrinks by `erosion_h_factor`, and it stays in contact.

use rcsph_exchange::scene::{ErosionStrain, Model};
use rcsph_exchange::tensor::Sym6;

/// The effective strain of Eq. 23, with the expression under the root clamped at zero.
pub fn effective_strain(e: &Sym6) -> f64 {
    let normal = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    let cross = e[0] * e[1] + e[1] * e[2] + e[2] * e[0];
    let shear = e[3] * e[3] + e[4] * e[4] + e[5] * e[5];
    (2.0 / 3.0) * (normal + 5.0 * cross + 3.0 * shear).max(0.0).sqrt()
}

/// Erodes a particle: no stress from now on and its smoothing length shrunk by
/// `erosion_h_factor`; the flag keeps it so (its density is frozen by the caller, docs/model.md
/// 16). Also what a torn-off particle becomes (docs/model.md 19).
pub fn erode(flags: &mut u8, stress: &mut Sym6, h: &mut f64, model: &Model) {
    *flags |= crate::state::flag::ERODED;
    *stress = [0.0; 6];
    *h *= model.erosion_h_factor;
}

/// Whether a particle with this step's strain increment (over the step `dt`) and total strain
/// erodes now.
pub fn erodes(model: &Model, increment: &Sym6, total: &Sym6, dt: f64) -> bool {
    let e = match model.erosion_strain {
        ErosionStrain::Increment => effective_strain(increment),
        ErosionStrain::Total => effective_strain(total),
        // `effective_strain` is homogeneous of degree one, so this is the effective strain of
        // the increment over `erosion_time` at this step's rate.
        ErosionStrain::Rate => effective_strain(increment) * (model.erosion_time / dt),
    };
    e > model.erosion_limit
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq23_values() {
        // Uniaxial strain e: (2/3) e. Equal biaxial compression-tension e, -e: 5 e1 e2 < 0 gives
        // 2 - 5 = -3 under the root, clamped to 0.
        assert!((effective_strain(&[3e-4, 0.0, 0.0, 0.0, 0.0, 0.0]) - 2e-4).abs() < 1e-18);
        assert_eq!(effective_strain(&[1e-3, -1e-3, 0.0, 0.0, 0.0, 0.0]), 0.0);
        // Pure shear e12 = g: (2/3) sqrt(3) g.
        assert!(
            (effective_strain(&[0.0, 0.0, 0.0, 1e-3, 0.0, 0.0]) - 2.0 / 3.0 * 3f64.sqrt() * 1e-3)
                .abs()
                < 1e-15
        );
        let m = Model {
            erosion_limit: 1e-4,
            ..Model::default()
        };
        assert!(erodes(
            &m,
            &[2e-4, 0.0, 0.0, 0.0, 0.0, 0.0],
            &[0.0; 6],
            1e-6
        ));
        assert!(!erodes(
            &m,
            &[1e-4, 0.0, 0.0, 0.0, 0.0, 0.0],
            &[1.0; 6],
            1e-6
        ));
        // The rate reading: an increment of 1.2e-4 (effective 0.8e-4) over 0.5 us is a rate
        // whose increment over erosion_time = 1 us is 1.6e-4 effective: beyond the limit; over
        // 2 us it is 0.4e-4, below it.
        let r = Model {
            erosion_strain: ErosionStrain::Rate,
            erosion_time: 1e-6,
            ..m.clone()
        };
        let e = [1.2e-4, 0.0, 0.0, 0.0, 0.0, 0.0];
        assert!(erodes(&r, &e, &[0.0; 6], 0.5e-6));
        assert!(!erodes(&r, &e, &[0.0; 6], 2e-6));
        assert!(!erodes(&m, &e, &[0.0; 6], 0.5e-6));
    }
}
