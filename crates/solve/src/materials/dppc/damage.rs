//! Damage of the concrete (METHOD.md section 4): compressive damage and crushing (paper Eq.
//! 15-18), tensile damage with the crack-band limit (Eq. 19-21).
//!
//! Compression: `D = (eps_v^p)^2 / eps_cru`, `eps_cru = (E/sc)/10000`, `phi_c^2 = 1 - D`, a
//! history maximum; at `D >= 1` the particle is crushed.
//!
//! Tension, the linear-softening reading (a deviation from METHOD.md's `d_i = eps_i/eps_crc`,
//! see docs/model.md): in each principal direction of the total strain the fraction of strength
//! lost is `d_i = (eps_i - eps_0)/(eps_crc - eps_0)` clamped to [0, 1], `eps_0 = st/E`,
//! `eps_crc = 2 G_f/(st dx)`, a history maximum. With the effective stress held at `st` by the
//! cone, the Cauchy stress of a uniaxial test then falls linearly from `(eps_0, st)` to
//! `(eps_crc, 0)`, and the work to full separation is `st eps_crc / 2 = G_f / dx`.
//! Directions are not tracked: `d` is kept by rank of the principal strain (largest first).
//! Scalar reading: `sigma = prod_i (1 - d_i) sigma_bar` (so METHOD.md's `phi_i = 1 - d_i`).
//! Orthotropic reading (METHOD.md's, literally): in the principal frame of the total strain,
//! each normal effective stress that is tensile (an open crack) is scaled by its own
//! `1 - d_k`; compressive normal stresses and every shear component are kept, so a crack loses
//! its normal tensile stiffness only and still carries compression and shear across it.
//! Crack reading (docs/model.md 9.11): the damage is not a scaling of the effective stress but
//! a cut of the stress itself, the normal stress across each cracked direction held at
//! `(1 - d_k) st` by a plastic flow along the crack normal ([`Tension::cut`]), so that the cone
//! and the crack act on one stress and every step dissipates.

use crate::materials::StrainStep;
use nalgebra::Matrix3;
use rcsph_exchange::scene::CrushingStrain;
use rcsph_exchange::tensor::{from_matrix, principal_frame, to_matrix, Sym6};

/// A principal direction takes tensile damage only where the effective stress across it is
/// tensile by more than this fraction of st: the lateral directions of a uniaxial tension test
/// (zero stress, but positive strain from the cone's dilatancy) stay intact.
pub const TENSILE_FRACTION: f64 = 1e-3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Compression {
    pub eps_cru: f64,
    /// `D = (eps_v^p / eps_cru)^2` (crushing at `eps_cru`) instead of METHOD.md's
    /// `(eps_v^p)^2 / eps_cru` (crushing at `sqrt(eps_cru)`; docs/model.md 25).
    pub at_eps_cru: bool,
}

impl Compression {
    pub fn new(youngs_modulus: f64, sc: f64, crushing: CrushingStrain) -> Self {
        Self {
            eps_cru: youngs_modulus / sc / 10000.0,
            at_eps_cru: crushing == CrushingStrain::EpsCru,
        }
    }
    /// `D` of a volumetric plastic strain, capped at 1.
    pub fn damage(&self, eps_v_p: f64) -> f64 {
        let d = if self.at_eps_cru {
            let r = eps_v_p / self.eps_cru;
            r * r
        } else {
            eps_v_p * eps_v_p / self.eps_cru
        };
        d.min(1.0)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reading {
    Scalar,
    Orthotropic,
    Unilateral,
    Crack,
    /// The fixed crack of [`super::crack`].
    FixedCrack,
}

impl Reading {
    /// The readings that cut the stress itself instead of scaling the effective stress.
    pub fn cuts(self) -> bool {
        matches!(self, Self::Crack | Self::FixedCrack)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tension {
    pub st: f64,
    /// Strain at the peak, `st/E`.
    pub eps_0: f64,
    /// `2 G_f / st`: `eps_crc` times the particle size.
    pub crack_band: f64,
    pub reading: Reading,
}

impl Tension {
    pub fn new(youngs_modulus: f64, st: f64, fracture_energy: f64, reading: Reading) -> Self {
        Self {
            st,
            eps_0: st / youngs_modulus,
            crack_band: 2.0 * fracture_energy / st,
            reading,
        }
    }

    /// `eps_crc = 2 G_f / (st dx)`.
    pub fn eps_crc(&self, dx: f64) -> f64 {
        self.crack_band / dx
    }

    /// Fraction of the strength lost at a principal strain `eps`. Where `eps_crc <= eps_0` (a
    /// particle too large for its fracture energy) the softening branch is vertical.
    pub fn loss(&self, eps: f64, dx: f64) -> f64 {
        if eps <= self.eps_0 {
            return 0.0;
        }
        let span = self.eps_crc(dx) - self.eps_0;
        if span <= 0.0 {
            1.0
        } else {
            ((eps - self.eps_0) / span).min(1.0)
        }
    }

    /// Raises the ranked damages `d` (3 values, largest principal strain first) from the total
    /// strain of the step, in the directions where `sigma_bar` is tensile. Returns whether any
    /// grew.
    #[allow(clippy::needless_range_loop)] // rank indexes d and, reversed, the eigenpairs
    pub fn grow(&self, d: &mut [f64], sigma_bar: &Sym6, step: &StrainStep) -> bool {
        let (vals, vecs) = principal_frame(&step.strain);
        let sb = to_matrix(sigma_bar);
        let mut grew = false;
        for rank in 0..3 {
            let k = 2 - rank;
            if vals[k] <= self.eps_0 {
                break;
            }
            let n = vecs.column(k);
            if (n.transpose() * sb * n)[0] <= TENSILE_FRACTION * self.st {
                continue;
            }
            let loss = self.loss(vals[k], step.dx);
            if loss > d[rank] {
                d[rank] = loss;
                grew = true;
            }
        }
        grew
    }

    /// The Cauchy stress of an effective stress under the ranked damages `d`; `strain` (the
    /// total strain) gives the damage directions of the orthotropic reading.
    pub fn apply(&self, d: &[f64], sigma_bar: &Sym6, strain: &Sym6) -> Sym6 {
        match self.reading {
            Reading::Scalar => {
                let phi = (1.0 - d[0]) * (1.0 - d[1]) * (1.0 - d[2]);
                sigma_bar.map(|v| phi * v)
            }
            // The crack readings have already cut the stress they keep (`cut`, `crack::cut`).
            Reading::Crack | Reading::FixedCrack => *sigma_bar,
            Reading::Orthotropic => {
                if d.iter().all(|&v| v == 0.0) {
                    return *sigma_bar;
                }
                // In the principal frame of the strain (column c holds the c-th smallest
                // principal strain, whose damage is d[2 - c]): a tensile normal stress is
                // scaled by 1 - d, a compressive one kept, and the shear is kept (a crack keeps
                // its shear transfer; scaling it too let the K2000 beam's cracked hinge carry
                // no shear and collapse, docs/model.md 9.5).
                let (_, v) = principal_frame(strain);
                let mut m = v.transpose() * to_matrix(sigma_bar) * v;
                for c in 0..3 {
                    if m[(c, c)] > 0.0 {
                        m[(c, c)] *= 1.0 - d[2 - c];
                    }
                }
                from_matrix(&(v * m * v.transpose()))
            }
            Reading::Unilateral => {
                let phi = (1.0 - d[0]) * (1.0 - d[1]) * (1.0 - d[2]);
                if phi == 1.0 {
                    return *sigma_bar;
                }
                // sigma = phi <sigma_bar>+ + <sigma_bar>-, the spectral split of the effective
                // stress: a crack (of any direction) transmits compression as if intact.
                let (vals, v) = principal_frame(sigma_bar);
                if vals.iter().all(|&s| s <= 0.0) {
                    return *sigma_bar;
                }
                let scaled =
                    nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::from_fn(|k, _| {
                        if vals[k] > 0.0 {
                            phi * vals[k]
                        } else {
                            vals[k]
                        }
                    }));
                from_matrix(&(v * scaled * v.transpose()))
            }
        }
    }

    /// The crack reading's cut: in the principal frame of the strain (column c holds the c-th
    /// smallest principal strain, whose damage is `d[2 - c]`), a cracked direction `n` whose
    /// normal stress exceeds the softened strength `(1 - d) st` returns onto it by a plastic
    /// strain `dlambda n n`, so `sigma -= dlambda (lambda I + 2 mu n n)` with
    /// `dlambda = (sigma_nn - (1 - d) st)/(lambda + 2 mu)`. Its dissipation is
    /// `(1 - d) st dlambda >= 0`, and a crack opening leaves the lateral stresses at the
    /// Poisson share of the cut instead of building compression from the cone's dilatancy.
    /// `frame` is the principal frame of the strain (`principal_frame(strain).1`), computed
    /// once per step by the caller, which cuts several times in a step.
    ///
    /// With `opening` (the ranked opening strains of `crack_closure = "opening"`) each cut's
    /// `dlambda` is added to its direction's opening, and a cracked direction whose normal
    /// stress is compressive while it is open closes first: the same flow with `dlambda < 0`
    /// brings `sigma_nn` back to 0 (dissipating `sigma_nn dlambda >= 0`) until the opening is
    /// used up, so an open crack carries no compression and a closed one carries it as intact
    /// concrete. Without it the opening is never given back: any unloading of a crack is stiff
    /// compression at once.
    ///
    /// Returns the cut stress and its plastic work, each direction's flow read at the normal
    /// stress it leaves (`(1 - d) st dlambda`, `0` for a closure, never negative).
    pub fn cut(
        &self,
        d: &[f64],
        sigma: &Sym6,
        frame: &Matrix3<f64>,
        lambda: f64,
        mu: f64,
        mut opening: Option<&mut [f64]>,
    ) -> (Sym6, f64) {
        let mut m = to_matrix(sigma);
        let stiff = lambda + 2.0 * mu;
        let mut work = 0.0;
        for c in (0..3).rev() {
            let rank = 2 - c;
            if d[rank] <= 0.0 {
                continue;
            }
            let n = frame.column(c);
            let snn = (n.transpose() * m * n)[0];
            let excess = snn - self.st * (1.0 - d[rank]);
            let dl = match opening.as_deref() {
                _ if excess > 0.0 => excess / stiff,
                // An open crack under compression closes first.
                Some(o) if o[rank] > 0.0 && snn < 0.0 => (snn / stiff).max(-o[rank]),
                _ => continue,
            };
            m -= Matrix3::identity() * (lambda * dl) + n * n.transpose() * (2.0 * mu * dl);
            work += (n.transpose() * m * n)[0] * dl;
            if let Some(o) = opening.as_deref_mut() {
                o[rank] = (o[rank] + dl).max(0.0);
            }
        }
        (from_matrix(&m), work)
    }

    /// Whether [`Self::cut`] acts on `sigma`: a cracked direction of `frame` whose normal stress
    /// exceeds its softened strength. Until the first direction is cut the stress is unchanged,
    /// so this is the cut's own test on its input, without the returns.
    pub fn cut_acts(&self, d: &[f64], sigma: &Sym6, frame: &Matrix3<f64>) -> bool {
        let m = to_matrix(sigma);
        (0..3).any(|c| self.excess(d[2 - c], &m, frame, c).is_some())
    }

    /// `sigma_nn - (1 - d) st` across column `c` of `frame` where it is positive and `d > 0`.
    fn excess(&self, d: f64, m: &Matrix3<f64>, frame: &Matrix3<f64>, c: usize) -> Option<f64> {
        if d <= 0.0 {
            return None;
        }
        let n = frame.column(c);
        let excess = (n.transpose() * m * n)[0] - self.st * (1.0 - d);
        (excess > 0.0).then_some(excess)
    }

    /// Share of the tensile capacity lost, for output: `1 - prod (1 - d_i)`.
    pub fn reported(d: &[f64]) -> f64 {
        1.0 - (1.0 - d[0]) * (1.0 - d[1]) * (1.0 - d[2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;

    #[test]
    fn crack_band_strain_matches_method_example() {
        // METHOD.md: G_f = 50 N/m for the mortar gives about 8400 microstrain at dx = 5 mm.
        let t = Tension::new(16.6e9, 2.37e6, 50.0, Reading::Scalar);
        assert!((t.eps_crc(0.005) - 8439e-6).abs() < 1e-6);
        assert_eq!(t.loss(t.eps_0, 0.005), 0.0);
        assert_eq!(t.loss(t.eps_crc(0.005), 0.005), 1.0);
        let mid = 0.5 * (t.eps_0 + t.eps_crc(0.005));
        assert!((t.loss(mid, 0.005) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn crushing_strain_is_sqrt_eps_cru() {
        let c = Compression::new(20.5e9, 31.68e6, CrushingStrain::SqrtEpsCru);
        assert!((c.eps_cru - 0.064709595959596).abs() < 1e-12);
        assert!((c.damage(-c.eps_cru.sqrt()) - 1.0).abs() < 1e-12);
        assert!(c.damage(-0.5 * c.eps_cru.sqrt()) < 0.26);
        // METHOD.md's law at the crushing strain limit itself: D = eps_cru, far from 1.
        assert!((c.damage(-c.eps_cru) - c.eps_cru).abs() < 1e-15);
    }

    #[test]
    fn the_eps_cru_reading_crushes_at_eps_cru() {
        let c = Compression::new(20.5e9, 31.68e6, CrushingStrain::EpsCru);
        assert_eq!(c.damage(-c.eps_cru), 1.0);
        assert_eq!(c.damage(-0.5 * c.eps_cru), 0.25);
        assert_eq!(c.damage(-2.0 * c.eps_cru), 1.0, "capped at 1");
    }

    #[test]
    fn orthotropic_reading_spares_compression() {
        let t = Tension::new(20.5e9, 3.16e6, 50.0, Reading::Orthotropic);
        // Crack across x (the largest principal strain): the tensile xx shrinks; the
        // compressive zz, the uncracked yy and the shear xz do not.
        let strain = [1e-3, 0.0, -1e-4, 0.0, 0.0, 0.0];
        let s = t.apply(&[0.5, 0.0, 0.0], &[2e6, 1e6, -10e6, 0.0, 0.0, 3e6], &strain);
        assert!(
            (s[0] - 1e6).abs() < 1e-6 && (s[1] - 1e6).abs() < 1e-6,
            "{s:?}"
        );
        assert!((s[2] + 10e6).abs() < 1e-6, "{s:?}");
        assert!((s[5] - 3e6).abs() < 1e-6, "{s:?}");
        let step = StrainStep {
            deps: [0.0; 6],
            spin: Matrix3::zeros(),
            strain: [1e-3, -2e-4, -2e-4, 0.0, 0.0, 0.0],
            dx: 0.01,
            dt: 1e-6,
        };
        // Uniaxial tension: only the axial direction is damaged.
        let mut d = [0.0; 3];
        assert!(t.grow(&mut d, &[3.16e6, 0.0, 0.0, 0.0, 0.0, 0.0], &step));
        assert!(d[0] > 0.0 && d[1] == 0.0 && d[2] == 0.0);
        // No tensile effective stress, no damage, whatever the strain.
        let mut d = [0.0; 3];
        assert!(!t.grow(&mut d, &[-1e6, 0.0, 0.0, 0.0, 0.0, 0.0], &step));
    }

    #[test]
    fn unilateral_reading_keeps_compression_and_scales_tension() {
        let t = Tension::new(20.5e9, 3.16e6, 50.0, Reading::Unilateral);
        let strain = [1e-3, 0.0, 0.0, 0.0, 0.0, 0.0];
        // Principal stresses 2 MPa (x) and -10 MPa (z): only the tensile one scales, by
        // phi_t = (1 - 0.5)(1 - 0.2) = 0.4.
        let s = t.apply(&[0.5, 0.2, 0.0], &[2e6, 0.0, -10e6, 0.0, 0.0, 0.0], &strain);
        assert!(
            (s[0] - 0.8e6).abs() < 1e-6 && (s[2] + 10e6).abs() < 1e-6,
            "{s:?}"
        );
        // A fully cracked particle carries all of a compressive state and nothing in tension.
        let c = [-3e6, -1e6, -2e6, 0.5e6, 0.2e6, -0.3e6];
        let s = t.apply(&[1.0, 1.0, 1.0], &c, &strain);
        assert!(c.iter().zip(&s).all(|(a, b)| (a - b).abs() < 1e-6), "{s:?}");
        let s = t.apply(
            &[1.0, 0.0, 0.0],
            &[1e6, 2e6, 3e6, 0.4e6, 0.0, 0.1e6],
            &strain,
        );
        assert!(s.iter().all(|v| v.abs() < 1e-6), "{s:?}");
        // A pure shear (principal +tau, -tau) keeps its compressive half: the result is the
        // uniaxial compression -tau along the compressive direction (1, -1)/sqrt2.
        let s = t.apply(&[1.0, 0.0, 0.0], &[0.0, 0.0, 0.0, 2e6, 0.0, 0.0], &strain);
        let want = [-1e6, -1e6, 0.0, 1e6, 0.0, 0.0];
        assert!(
            want.iter().zip(&s).all(|(a, b)| (a - b).abs() < 1e-6),
            "{s:?}"
        );
    }
}
