//! Composite (mixture) particles: a rebar cell that holds a fraction `f` of steel and `1 - f` of
//! the beam's concrete, bonded (iso-strain, rule of mixtures).
//!
//! Both parts see the particle's strain and spin increments (the steel part, under
//! `model.axial_bars`, an [`super::axial_bar::AxialBar`], takes only the strain along its bar
//! from them); the particle's stress is the sum
//! of the parts' stresses, each part built with its volume fraction as its `scale` (see
//! [`super::build`]), so the sum is `f sigma_steel + (1 - f) sigma_concrete`. Density and
//! P-wave modulus are the same mixtures. The steel part keeps the real bar's `E A`, `fy A` and
//! steel mass (prep's `scale = A_bar / (n dx^2)` is `f`), and the cell keeps its concrete.
//! Why: a cell of scaled steel alone (`f` down to 0.02 for D6 links at dx = 25 mm) is a
//! near-massless particle in heavy concrete, which the SPH momentum and continuity sums do not
//! tolerate (docs/model.md, "Rebar particles: composite cells").
//!
//! # History layout
//!
//! One block per part, steel first then the matrix: `[sigma (6), the part's own history]`, where
//! `sigma` is the part's own Cauchy stress (`[xx, yy, zz, xy, yz, zx]`, already multiplied by
//! its fraction). The part's model integrates that stress, not the particle's sum, so a model
//! that reads its incoming stress (von Mises, elastic) advances its own, and one that keeps its
//! state in its history (DPPC) is unaffected. Length `6 + len_steel + 6 + len_matrix`.
//!
//! The state is the history: `update` overwrites the particle's stress with the sum and ignores
//! the incoming value. A solver that zeroes a particle's stress (erosion) must stop calling
//! `update` for it.

use super::{Material, PointReport, StrainStep, SYM6_NAMES};
use rcsph_exchange::tensor::Sym6;

/// Steel (or any bar material) bonded to a matrix.
#[derive(Debug)]
pub struct Composite {
    /// `[bar, matrix]`, each built with its volume fraction as scale.
    parts: [Box<dyn Material>; 2],
    /// Start of each part's block in the history.
    start: [usize; 2],
    len: usize,
}

/// Length of the stored Cauchy stress at the start of a part's block.
const SIGMA: usize = 6;

impl Composite {
    /// The mixture of `bar` and `matrix`, each already scaled by its volume fraction.
    pub fn new(bar: Box<dyn Material>, matrix: Box<dyn Material>) -> Self {
        let first = SIGMA + bar.history_len();
        let len = first + SIGMA + matrix.history_len();
        Self {
            parts: [bar, matrix],
            start: [0, first],
            len,
        }
    }

    /// The bar part (index 0) or the matrix part (index 1).
    pub fn part(&self, k: usize) -> &dyn Material {
        self.parts[k].as_ref()
    }

    /// Part `k`'s own stress (scaled by its fraction) in the history `h`.
    pub fn part_stress(&self, k: usize, h: &[f64]) -> Sym6 {
        let s = &h[self.start[k]..self.start[k] + SIGMA];
        [s[0], s[1], s[2], s[3], s[4], s[5]]
    }

    /// Part `k`'s own history in `h`.
    pub fn part_history<'a>(&self, k: usize, h: &'a [f64]) -> &'a [f64] {
        &h[self.start[k] + SIGMA..self.end(k)]
    }

    fn end(&self, k: usize) -> usize {
        if k == 0 {
            self.start[1]
        } else {
            self.len
        }
    }
}

impl Material for Composite {
    fn density(&self) -> f64 {
        self.parts[0].density() + self.parts[1].density()
    }
    /// Iso-strain: the parts' moduli (already scaled by their fractions) add.
    fn p_wave_modulus(&self) -> f64 {
        self.parts[0].p_wave_modulus() + self.parts[1].p_wave_modulus()
    }
    fn history_len(&self) -> usize {
        self.len
    }
    /// Each part's names behind `steel.` and `matrix.`, its stored Cauchy stress first.
    fn history_names(&self) -> Vec<String> {
        let mut names = Vec::with_capacity(self.len);
        for (k, part) in ["steel", "matrix"].iter().enumerate() {
            names.extend(SYM6_NAMES.iter().map(|c| format!("{part}.stress_{c}")));
            names.extend(
                self.parts[k]
                    .history_names()
                    .into_iter()
                    .map(|n| format!("{part}.{n}")),
            );
        }
        names
    }
    fn init_history(&self, h: &mut [f64]) {
        for k in 0..2 {
            let (a, b) = (self.start[k], self.end(k));
            h[a..a + SIGMA].fill(0.0);
            self.parts[k].init_history(&mut h[a + SIGMA..b]);
        }
    }
    fn update(&self, stress: &mut Sym6, h: &mut [f64], step: &StrainStep) -> f64 {
        let mut sum = [0.0; 6];
        let mut dissipated = 0.0;
        for k in 0..2 {
            let (a, b) = (self.start[k], self.end(k));
            let mut own = self.part_stress(k, h);
            dissipated += self.parts[k].update(&mut own, &mut h[a + SIGMA..b], step);
            h[a..a + SIGMA].copy_from_slice(&own);
            for q in 0..6 {
                sum[q] += own[q];
            }
        }
        *stress = sum;
        dissipated
    }
    /// Cracking and crushing are the matrix's; plastic strain is the bar's.
    fn report(&self, h: &[f64]) -> PointReport {
        let bar = self.parts[0].report(self.part_history(0, h));
        let matrix = self.parts[1].report(self.part_history(1, h));
        PointReport {
            plastic_strain: bar.plastic_strain,
            ..matrix
        }
    }
    fn volumetric_plastic_strain(&self, h: &[f64]) -> f64 {
        self.parts[1].volumetric_plastic_strain(self.part_history(1, h))
    }
    /// The parts' stored energies, each of its own stress, add (the incoming sum is not needed).
    fn stored_energy(&self, _stress: &Sym6, h: &[f64]) -> f64 {
        (0..2)
            .map(|k| self.parts[k].stored_energy(&self.part_stress(k, h), self.part_history(k, h)))
            .sum()
    }
}
