//! Strain-rate hardening of the steel's flow stress (Cowper-Symonds), an option beyond
//! METHOD.md (docs/model.md 22).
//!
//! `sigma_y(rate) = sigma_y (1 + (rate / C)^(1 / P))`, the form and the parameters `C` (1/s)
//! and `P` of LS-DYNA's `*MAT_PIECEWISE_LINEAR_PLASTICITY` (SRC, SRP) with its default reading
//! (VP = 0): the rate is the total effective strain rate of the step, and the factor scales the
//! whole flow stress, hardening included. Why it is here: METHOD.md's steel is rate-independent,
//! while the bars of a drop-weight test yield at 1-3 /s, where reinforcing steel's yield stress
//! is 1.3-1.5 times its static value; Kishi's residual-deflection formula (refdata D1) is fitted
//! to such beams (docs/validation.md, "What the residual deflection tracks").
//!
//! Off (`None`), the models take the factor as exactly 1 and the step's arithmetic is that of
//! the rate-independent model bit for bit. The specimen scenes set it since 2026-12-24 evening,
//! with the bars' hourglass springs: without them, at 16.7 mm, where the bars are one
//! steel-alone 3-D particle across, it parted the K2000 half model's bars at the mirror plane
//! (docs/model.md 22), and `rcsph-prep` notes a law on such bars when the springs are off.

/// Cowper-Symonds parameters: `C` (1/s) and the exponent `P`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CowperSymonds {
    pub c: f64,
    pub p: f64,
}

impl CowperSymonds {
    /// `1 + (rate / C)^(1 / P)` for a rate (1/s) of at least 0.
    pub fn factor(&self, rate: f64) -> f64 {
        if rate > 0.0 {
            1.0 + (rate / self.c).powf(1.0 / self.p)
        } else {
            1.0
        }
    }

    /// The factor at the rate `strain_increment / dt` of a step (1 for a step without time).
    pub fn step_factor(&self, strain_increment: f64, dt: f64) -> f64 {
        if dt > 0.0 {
            self.factor(strain_increment / dt)
        } else {
            1.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Jones's mild steel (C = 40.4 /s, P = 5): 1 + (rate / 40.4)^0.2, here at 40.4 /s (2),
    /// 1 /s (1.4772) and 0.1 /s (1.3011); no rate or a step without time leaves the factor 1.
    #[test]
    fn the_factor_is_cowper_symonds() {
        let law = CowperSymonds { c: 40.4, p: 5.0 };
        assert!((law.factor(40.4) - 2.0).abs() < 1e-12);
        assert!((law.factor(1.0) - 1.4772).abs() < 1e-4);
        assert!((law.factor(0.1) - 1.3011).abs() < 1e-4);
        assert_eq!(law.step_factor(0.0, 1e-6), 1.0);
        assert_eq!(law.step_factor(1e-3, 0.0), 1.0);
        assert!((law.step_factor(1e-6, 1e-6) - 1.4772).abs() < 1e-4);
    }
}
