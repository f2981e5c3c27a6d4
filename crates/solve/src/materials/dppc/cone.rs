//! The Drucker-Prager cone (paper Eq. 6, METHOD.md section 4) and its return map.
//!
//! `f = sqrt(J2) + alpha I1 - k(kappa)`, associated flow `deps^p = dlambda (alpha I + s/(2 sqrt J2))`.
//! In invariants an elastic-predictor return is closed form: `sqrt(J2)` drops by `mu dlambda`
//! and `I1` by `9 K alpha dlambda`, and the volumetric plastic strain grows by `3 alpha dlambda`
//! (dilatancy).
//!
//! Hardening: `kappa` is the accumulated plastic strain measured as the axial plastic strain of
//! a uniaxial compression test, `d kappa = (1/sqrt3 - alpha) dlambda`, and
//! `k = k0 + (1/sqrt3 - alpha) H kappa`, so that `H` is the plastic modulus of uniaxial
//! compression (tangent `E H/(E + H)` there).

const INV_SQRT3: f64 = 0.577_350_269_189_625_8;

/// The cone's constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cone {
    pub alpha: f64,
    /// `k` of the virgin material.
    pub k0: f64,
    /// Plastic modulus H of uniaxial compression.
    pub hardening: f64,
}

/// Result of a return onto the cone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConeReturn {
    pub dlambda: f64,
    pub i1: f64,
    pub sqrt_j2: f64,
    /// True when the trial stress lay beyond the apex and returned to it.
    pub apex: bool,
}

impl Cone {
    /// Constants through uniaxial compression `-sc` and tension `st` (Eq. 6c).
    pub fn new(sc: f64, st: f64, hardening: f64) -> Self {
        let alpha = (sc - st) / (3f64.sqrt() * (sc + st));
        Self {
            alpha,
            k0: (alpha + INV_SQRT3) * st,
            hardening,
        }
    }

    /// `d kappa / d lambda`.
    pub fn kappa_rate(&self) -> f64 {
        INV_SQRT3 - self.alpha
    }

    /// `d k / d lambda`.
    pub fn k_rate(&self) -> f64 {
        self.kappa_rate() * self.kappa_rate() * self.hardening
    }

    pub fn k(&self, kappa: f64) -> f64 {
        self.k0 + self.kappa_rate() * self.hardening * kappa
    }

    pub fn f(&self, i1: f64, sqrt_j2: f64, kappa: f64) -> f64 {
        sqrt_j2 + self.alpha * i1 - self.k(kappa)
    }

    /// `I1` of the apex for the hardening state.
    pub fn apex_i1(&self, kappa: f64) -> f64 {
        self.k(kappa) / self.alpha
    }

    /// Return of a trial state with `f > 0` (bulk modulus `bulk`, shear modulus `mu`).
    pub fn ret(&self, bulk: f64, mu: f64, i1: f64, sqrt_j2: f64, kappa: f64) -> ConeReturn {
        let f = self.f(i1, sqrt_j2, kappa);
        let a = self.alpha;
        let dlambda = f / (mu + 9.0 * bulk * a * a + self.k_rate());
        if sqrt_j2 - mu * dlambda >= 0.0 {
            return ConeReturn {
                dlambda,
                i1: i1 - 9.0 * bulk * a * dlambda,
                sqrt_j2: sqrt_j2 - mu * dlambda,
                apex: false,
            };
        }
        // Beyond the apex: all of the deviator goes, and the volumetric flow (the same
        // 3 alpha dlambda per unit multiplier) brings I1 onto the hardened apex.
        let dlambda = (a * i1 - self.k(kappa)) / (9.0 * bulk * a * a + self.k_rate());
        ConeReturn {
            dlambda,
            i1: i1 - 9.0 * bulk * a * dlambda,
            sqrt_j2: 0.0,
            apex: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SC: f64 = 31.68e6;
    const ST: f64 = 3.16e6;

    #[test]
    fn passes_through_uniaxial_tension_and_compression() {
        let c = Cone::new(SC, ST, 0.0);
        // Uniaxial sigma: I1 = sigma, sqrt(J2) = |sigma|/sqrt3.
        assert!((c.f(ST, ST / 3f64.sqrt(), 0.0) / ST).abs() < 1e-9);
        assert!((c.f(-SC, SC / 3f64.sqrt(), 0.0) / SC).abs() < 1e-9);
        assert!(c.alpha > 0.0 && c.k0 > 0.0);
    }

    #[test]
    fn return_lands_on_cone_and_apex_return_on_apex() {
        let (bulk, mu) = (10e9, 8e9);
        for h in [0.0, 2e9] {
            let c = Cone::new(SC, ST, h);
            let r = c.ret(bulk, mu, -20e6, 30e6, 0.0);
            assert!(!r.apex && r.dlambda > 0.0);
            assert!(c.f(r.i1, r.sqrt_j2, c.kappa_rate() * r.dlambda).abs() < 1e-9 * SC);
            // Trial far out in hydrostatic tension with a small deviator: apex.
            let r = c.ret(bulk, mu, 50e6, 1e5, 0.0);
            assert!(r.apex && r.sqrt_j2 == 0.0);
            let kappa = c.kappa_rate() * r.dlambda;
            assert!((r.i1 - c.apex_i1(kappa)).abs() < 1e-9 * SC);
            assert!(c.f(r.i1, 0.0, kappa).abs() < 1e-9 * SC);
        }
    }
}
