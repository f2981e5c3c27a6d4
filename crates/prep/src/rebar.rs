//! Rebar on a lattice: the material scale that keeps a bar's real `E A`, `fy A` and mass, and
//! the measurement of what the particle set actually holds.
//!
//! A bar of area `A` is stood for by the `n` lattice particles of its cross-section (see
//! [`crate::lattice::bar_section`]), whose area is `n dx^2`, rarely `A`. Each bar (and each
//! link leg) therefore gets its own material instance with `scale = A / (n dx^2)`: the solver
//! multiplies E, the strengths and the density of the steel by it, so the section's steel
//! `E A`, `fy A` and mass per length are the real bar's.
//!
//! That scale is the steel area fraction of the bar's cells. Where it is below 1 the rest of
//! each cell is the beam's concrete: the instance names it as its `matrix` ([`matrix`]) and the
//! solver treats the particle as a bonded mixture (docs/model.md, "Rebar particles: composite
//! cells"), so the cell keeps its concrete and its density and wave speed stay near the
//! concrete's around it. (Pure scaled steel, the reading before, made D6 links at dx = 25 mm
//! particles of density ~180 kg/m^3 in 2350 kg/m^3 concrete, which went unstable.)
//! [`report`] measures the steel part from the particle arrays alone, so a test of it checks the
//! whole chain (selection, scale, no gaps, no particles lost to other bars).

use rcsph_exchange::ParticleSet;
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// Main bar or shear link.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RebarKind {
    MainBar,
    Stirrup,
}

/// One straight run of steel with its own material instance.
#[derive(Debug, Clone)]
pub struct Leg {
    pub instance: u16,
    /// Axis index the leg runs along (0 for main bars).
    pub along: usize,
    /// Along-coordinates of the first and last lattice slice away from corners; the section is
    /// measured there.
    pub interior: (f64, f64),
}

/// A bar or a link as designed.
#[derive(Debug, Clone)]
pub struct Rebar {
    /// E.g. `beam.bars[2]` or `link at x = 0.1`.
    pub label: String,
    pub kind: RebarKind,
    pub diameter: f64,
    pub material: String,
    pub legs: Vec<Leg>,
    /// Real centreline length: the beam length for a main bar, the perimeter for a link.
    pub real_length: f64,
}

/// Real bar area.
pub fn area(diameter: f64) -> f64 {
    0.25 * PI * diameter * diameter
}

/// `A / (n dx^2)`.
pub fn scale(diameter: f64, n_section: usize, dx: f64) -> f64 {
    area(diameter) / (n_section as f64 * dx * dx)
}

/// The matrix of a bar cell of steel fraction `scale`: the beam material `beam_material` where
/// the steel fills less than `steel_from` of the cell (`model.steel_cell_fraction`, at most 1),
/// none where it fills more (then the particle is scaled steel alone: a bar larger than a cell
/// has no concrete inside, and a cell that is mostly axial steel is too soft across the bar to
/// hold it, docs/model.md 9.19).
pub fn matrix(scale: f64, steel_from: f64, beam_material: &str) -> Option<&str> {
    (scale < steel_from.min(1.0)).then_some(beam_material)
}

/// Unit vector of lattice axis `along` (0 = x, 1 = y, 2 = z): the direction of a main bar
/// (x) or a link leg (y or z), stored with its instance as `bar_axis`.
pub fn axis(along: usize) -> [f64; 3] {
    let mut a = [0.0; 3];
    a[along] = 1.0;
    a
}

/// Discretised against real, for one bar or link.
#[derive(Debug, Clone)]
pub struct RebarReport {
    pub label: String,
    pub kind: RebarKind,
    pub diameter: f64,
    /// Fewest and most particles in a cross-section over the legs.
    pub n_section: (usize, usize),
    /// Smallest and largest material scale over the legs.
    pub scale: (f64, f64),
    /// Weakest section over the legs: `sum E scale dx^2` over its particles.
    pub ea: f64,
    pub ea_real: f64,
    pub fya: Option<f64>,
    pub fya_real: Option<f64>,
    /// Steel mass: `scale rho_steel dx^3` summed over the particles (a composite cell's concrete
    /// is not counted).
    pub mass: f64,
    pub mass_real: f64,
}

impl RebarReport {
    pub fn ea_error(&self) -> f64 {
        self.ea / self.ea_real - 1.0
    }
    pub fn fya_error(&self) -> Option<f64> {
        Some(self.fya? / self.fya_real? - 1.0)
    }
    pub fn mass_error(&self) -> f64 {
        self.mass / self.mass_real - 1.0
    }
}

/// Measures every bar in `set` (the full model, before any symmetry cut).
pub fn report(set: &ParticleSet, rebars: &[Rebar]) -> Vec<RebarReport> {
    let dx = set.scene.numerics.dx;
    let mut by_instance: Vec<Vec<usize>> = vec![Vec::new(); set.materials.len()];
    for (k, &m) in set.material.iter().enumerate() {
        by_instance[m as usize].push(k);
    }
    rebars
        .iter()
        .map(|bar| {
            let spec = &set.scene.materials[&bar.material];
            let a = area(bar.diameter);
            let (mut ea, mut fya, mut mass) = (f64::INFINITY, f64::INFINITY, 0.0);
            let (mut nmin, mut nmax, mut smin, mut smax) = (usize::MAX, 0, f64::INFINITY, 0.0f64);
            for leg in &bar.legs {
                let inst = &set.materials[leg.instance as usize];
                let mut slices: BTreeMap<i64, usize> = BTreeMap::new();
                let (lo, hi) = leg.interior;
                for &k in &by_instance[leg.instance as usize] {
                    mass += inst.density() * set.volume[k];
                    let c = set.position[k][leg.along];
                    if c >= lo - 1e-9 * dx && c <= hi + 1e-9 * dx {
                        *slices.entry(((c - lo) / dx).round() as i64).or_default() += 1;
                    }
                }
                // A slice with no particle at all is missing from the map: count it as 0.
                let expected = ((hi - lo) / dx).round() as usize + 1;
                let n = if slices.len() < expected {
                    0
                } else {
                    slices.values().copied().min().unwrap_or(0)
                };
                let area_disc = n as f64 * dx * dx * inst.scale;
                ea = ea.min(inst.spec.youngs_modulus() * area_disc);
                fya = fya.min(inst.spec.yield_strength().unwrap_or(f64::NAN) * area_disc);
                nmin = nmin.min(n);
                nmax = nmax.max(n);
                smin = smin.min(inst.scale);
                smax = smax.max(inst.scale);
            }
            let fy = spec.yield_strength();
            RebarReport {
                label: bar.label.clone(),
                kind: bar.kind,
                diameter: bar.diameter,
                n_section: (nmin, nmax),
                scale: (smin, smax),
                ea,
                ea_real: spec.youngs_modulus() * a,
                fya: fy.map(|_| fya),
                fya_real: fy.map(|f| f * a),
                mass,
                mass_real: spec.density() * a * bar.real_length,
            }
        })
        .collect()
}
