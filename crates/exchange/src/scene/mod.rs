//! The scene: everything a user says about a simulation, as read from TOML.
//!
//! Field names are the scene-file keys (`docs/scene.md` documents each with its default).
//! Every struct denies unknown keys, so a typo is an error that names it, not a silent default.
//! [`load`] reads files and applies `--set` overrides; [`validate`] checks values and geometry.

pub mod load;
pub mod validate;

pub use load::{apply_overrides, parse_override, Override, SceneError};

/// Serde adapter that stores a scene type as its TOML text. The binary codec (bincode) is not
/// self-describing, so it cannot decode the scene's optional keys (`skip_serializing_if`) or its
/// internally tagged enums (`model = ...`, `type = ...`); TOML text round-trips them exactly.
/// Use as `#[serde(with = "crate::scene::as_toml")]` on a field embedded in a binary file.
pub mod as_toml {
    use serde::{de::DeserializeOwned, Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<T: Serialize, S: Serializer>(value: &T, s: S) -> Result<S::Ok, S::Error> {
        let text = toml::to_string(value).map_err(serde::ser::Error::custom)?;
        s.serialize_str(&text)
    }

    pub fn deserialize<'de, T: DeserializeOwned, D: Deserializer<'de>>(
        d: D,
    ) -> Result<T, D::Error> {
        let text = String::deserialize(d)?;
        toml::from_str(&text).map_err(serde::de::Error::custom)
    }
}

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub title: String,
    #[serde(default)]
    pub model: Model,
    pub numerics: Numerics,
    #[serde(default)]
    pub output: Output,
    /// Materials by name; bodies refer to them by that name.
    pub materials: BTreeMap<String, MaterialSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beam: Option<Beam>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<Body>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub impactor: Option<Impactor>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub supports: Vec<Support>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub clamps: Vec<Clamp>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub symmetry_planes: Vec<SymmetryPlane>,
}

impl Scene {
    /// Which body the particle that prep placed at `p0` belongs to: 0 for the beam (and for a
    /// particle no shape claims), `i + 1` for `bodies[i]`. Prep fills each shape with its own
    /// lattice and refuses overlaps, so the initial position decides it; the solver keeps the
    /// initial positions, so a restart finds the same bodies without anything stored per particle.
    pub fn body_of(&self, p0: &[f64; 3]) -> u16 {
        let tol = 1e-9 * self.numerics.dx;
        if let Some(b) = &self.beam {
            if b.outline().contains(p0, tol) {
                return 0;
            }
        }
        self.bodies
            .iter()
            .position(|body| body.shape.contains(p0, tol))
            .map_or(0, |i| i as u16 + 1)
    }
}

// ---------------------------------------------------------------- [model]

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Symmetry {
    #[default]
    None,
    /// Keep x >= 0 (plane x = 0).
    Half,
    /// Keep x >= 0 and y >= 0.
    Quarter,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum TensionDamage {
    Off,
    /// `phi_t = phi_x phi_y phi_z` scales the whole stress (METHOD.md's default reading).
    Scalar,
    /// Each principal tensile stress scaled by its own `phi_i^2`; compression and shear kept
    /// (docs/model.md 9.10; it makes energy under confinement, section 6).
    Orthotropic,
    /// Cracks close under compression: the tensile principal values of the effective stress
    /// are scaled by `phi_t`, the compressive ones kept (docs/model.md 9).
    Unilateral,
    /// A smeared crack: the normal stress across each cracked direction of the strain frame is
    /// cut to the softened strength `(1 - d) st` by a plastic flow along the crack normal, on
    /// the stress itself, so plasticity and damage see one stress and every step dissipates
    /// (docs/model.md 9.11; the default from 9.12 until 9.18).
    Crack,
    /// A fixed smeared crack: the crack axes are set once, by the principal frame of the stress
    /// where the particle first reaches its tensile strength, and turn with the material; the
    /// normal stress across each cracked axis is cut to `(1 - d) st` as in `Crack`, the opening
    /// is kept, and an open crack also slides, its shear held at the aggregate-interlock
    /// strength of its width (docs/model.md 9.17; the default here, 9.18).
    #[default]
    FixedCrack,
}

/// When a crack of the crack readings (`tension_damage = "crack"` or `"fixed_crack"`) carries
/// compression again.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum CrackClosure {
    /// As soon as the strain across it decreases: the opening is a plastic strain that is never
    /// given back, so any unloading of an open crack is stiff compression (the reading until
    /// 2026-12-19).
    #[default]
    Immediate,
    /// Once its opening is taken back: the opening strain across each cracked direction is
    /// kept, and a compressive normal stress closes the crack at zero stress until that opening
    /// is used up (docs/model.md 9.15).
    Opening,
}

/// How particles of different bodies (the beam, each `[[bodies]]` entry) act on each other.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum BodyInteraction {
    /// Through the same SPH sums as particles of one body (METHOD.md's default, LS-DYNA's
    /// `CONT = 0`): the bodies are bonded where they touch.
    #[default]
    Kernel,
    /// No SPH sums across bodies; particles of different bodies closer than dx repel by a
    /// frictionless penalty force (LS-DYNA's `CONT = 1` with a contact; docs/model.md 17).
    Contact,
}

/// Which particles carry the artificial stress's tensor `R`; a pair's term is `(R_a + R_b) f^n`,
/// so a pair with one such particle still feels that particle's `R`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ArtificialStressOn {
    /// Every particle (Gray et al. 2001; METHOD.md 2).
    #[default]
    All,
    /// The main bars and the links only: the particles whose tensile instability the
    /// specimen scenes switch the artificial stress on for (docs/model.md 9.13, 9.20).
    Bars,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ErosionStrain {
    /// Strain increment of one step (METHOD.md default reading).
    #[default]
    Increment,
    /// Total strain.
    Total,
    /// The strain rate times `erosion_time`: the increment over a fixed time instead of over
    /// the step, so that the criterion does not depend on the step (docs/model.md 21).
    Rate,
}

/// At which plastic compaction a concrete particle crushes: how Eq. 16 relates the compressive
/// damage to the crushing strain limit `eps_cru` of Eq. 17 (docs/model.md 25).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum CrushingStrain {
    /// METHOD.md's reading of Eq. 16 as printed: `D = (eps_v^p)^2 / eps_cru`, so `D = 1` at
    /// `|eps_v^p| = sqrt(eps_cru)` (0.254 for K2000).
    #[default]
    SqrtEpsCru,
    /// `D = (eps_v^p / eps_cru)^2`: `D = 1` when the compaction reaches `eps_cru` itself, as the
    /// paper's text says ("when eps_v^p reaches the crushing strain limit eps_cru ... phi
    /// becomes almost zero").
    EpsCru,
}

impl CrushingStrain {
    fn is_default(&self) -> bool {
        *self == CrushingStrain::default()
    }
}

/// Where a steel-alone bar particle takes its strain from (docs/model.md 23).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum BarStrain {
    /// The SPH velocity gradient over all its neighbours, concrete included (METHOD.md 2): a
    /// 3-D von Mises particle.
    #[default]
    Neighbourhood,
    /// Its own bar: a 1-D bar along its axis whose strain rate is the relative velocity of its
    /// bar neighbours along it, and whose stress acts on them only; the concrete holds it
    /// through the concrete's own stress.
    Line,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

impl BarStrain {
    fn is_default(&self) -> bool {
        *self == BarStrain::default()
    }
}

/// Physics switches. Each costs nothing when off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Model {
    /// Beam shorthand for symmetry planes: `none`, `half` (x = 0), `quarter` (x = 0 and y = 0).
    pub symmetry: Symmetry,
    /// Plane cap on the Drucker-Prager cone.
    pub cap: bool,
    pub compression_damage: bool,
    /// Where the compressive damage reaches 1 (docs/model.md 25). Left out of the written
    /// scene at its default, so files without the option read as before.
    #[serde(skip_serializing_if = "CrushingStrain::is_default")]
    pub crushing_strain: CrushingStrain,
    pub tension_damage: TensionDamage,
    /// When a crack of the crack reading carries compression again.
    pub crack_closure: CrackClosure,
    /// XSPH average velocity for rebar particles (paper Eq. 22).
    pub average_velocity: bool,
    /// Its constant psi.
    pub psi: f64,
    pub erosion: bool,
    pub erosion_strain: ErosionStrain,
    /// `(eps_eff)_lim` of Eq. 23.
    pub erosion_limit: f64,
    /// The time the `rate` reading takes its increment over, in seconds.
    pub erosion_time: f64,
    /// Smoothing-length factor of an eroded particle.
    pub erosion_h_factor: f64,
    /// Monaghan's artificial stress (Gray et al. 2001).
    pub artificial_stress: bool,
    pub artificial_stress_epsilon: f64,
    pub artificial_stress_n: f64,
    /// Which particles carry the artificial stress's tensor `R` (docs/model.md 9.20).
    pub artificial_stress_on: ArtificialStressOn,
    /// The steel part of a composite rebar cell (steel fraction below 1) carries stress along
    /// its bar only, as a bar does (1-D von Mises); off, it takes the cell's full strain tensor
    /// (iso-strain 3-D von Mises, the reading before; docs/model.md 9.14).
    pub axial_bars: bool,
    /// The steel fraction from which a rebar cell is scaled steel alone instead of a composite
    /// with the beam's concrete (docs/model.md 9.19); 1 keeps every cell that the bar does not
    /// fill a composite, the reading before. The default 0.3 is about where scaled steel
    /// becomes as heavy as the concrete it replaces (2350 / 7850 = 0.30 for K2000).
    pub steel_cell_fraction: f64,
    /// Where a steel-alone bar particle's strain comes from (docs/model.md 23). Left out of the
    /// written scene at its default, so files without the option read as before.
    #[serde(skip_serializing_if = "BarStrain::is_default")]
    pub bar_strain: BarStrain,
    /// Hourglass stiffness factor `gamma` of the bars' own pairs (docs/model.md 24): a pair of
    /// particles of one bar, along it, whose length departs from what the two particles' own
    /// stretch of the bar predicts, is pulled back by a spring of `gamma` times the SPH
    /// stiffness of the pair. 0 (the default) is off and left out of the written scene.
    #[serde(skip_serializing_if = "is_zero")]
    pub bar_hourglass: f64,
    /// How the beam and the bodies act on each other.
    pub body_interaction: BodyInteraction,
    /// Plane strain across this axis: no particle moves along it. For a slab between two
    /// symmetry planes on the axis (docs/model.md 18).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plane_strain: Option<Axis>,
}

impl Default for Model {
    fn default() -> Self {
        Self {
            symmetry: Symmetry::None,
            cap: true,
            compression_damage: true,
            crushing_strain: CrushingStrain::SqrtEpsCru,
            tension_damage: TensionDamage::FixedCrack,
            crack_closure: CrackClosure::Immediate,
            average_velocity: true,
            psi: 0.3,
            erosion: false,
            erosion_strain: ErosionStrain::Increment,
            erosion_limit: 100e-6,
            erosion_time: 1e-6,
            erosion_h_factor: 0.5,
            artificial_stress: false,
            artificial_stress_epsilon: 0.3,
            artificial_stress_n: 4.0,
            artificial_stress_on: ArtificialStressOn::All,
            axial_bars: true,
            steel_cell_fraction: 0.3,
            bar_strain: BarStrain::Neighbourhood,
            bar_hourglass: 0.0,
            body_interaction: BodyInteraction::Kernel,
            plane_strain: None,
        }
    }
}

// ---------------------------------------------------------------- [numerics]

fn d_eta() -> f64 {
    1.3
}
fn d_cfl() -> f64 {
    0.3
}
fn d_end() -> f64 {
    0.05
}
fn d_one() -> f64 {
    1.0
}
fn d_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}
fn d_max_err() -> f64 {
    0.2
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Numerics {
    /// Lattice spacing (m). Required.
    pub dx: f64,
    /// Smoothing length over dx.
    #[serde(default = "d_eta")]
    pub eta: f64,
    /// Courant number C of `dt = C min h/(c + |v|)`.
    #[serde(default = "d_cfl")]
    pub cfl: f64,
    /// Simulated time (s).
    #[serde(default = "d_end")]
    pub end_time: f64,
    /// Monaghan artificial viscosity, linear term.
    #[serde(default = "d_one")]
    pub viscosity_alpha: f64,
    /// Monaghan artificial viscosity, quadratic term.
    #[serde(default = "d_one")]
    pub viscosity_beta: f64,
    #[serde(default = "d_gravity")]
    pub gravity: [f64; 3],
    /// Stop when the energy balance error exceeds this fraction of the input energy.
    #[serde(default = "d_max_err")]
    pub max_energy_error: f64,
    /// Contact stiffness factor kappa (METHOD.md section 7).
    #[serde(default = "d_one")]
    pub contact_kappa: f64,
    /// Corrected kernel gradient in the strain rate and the stress forces (not in METHOD.md;
    /// docs/model.md section 15).
    #[serde(default)]
    pub kernel_correction: bool,
    /// How a pair carries the two particles' stresses, with the velocity gradient and continuity
    /// equation that are its work conjugates (docs/model.md 20).
    #[serde(default)]
    pub stress_form: StressForm,
}

/// The SPH form of the stress term of a pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum StressForm {
    /// `m_b (sigma_a + sigma_b) / (rho_a rho_b)`, velocity gradient `sum_b V_b v_ba (x) grad`
    /// (METHOD.md's), continuity `rho_a sum_b V_b v_ab . grad`: a uniform stress exerts no force
    /// across a density contrast, so a dense rebar cell passes its whole force to the lighter
    /// concrete around it.
    #[default]
    Volume,
    /// METHOD.md 2's `m_b (sigma_a / rho_a^2 + sigma_b / rho_b^2)`, velocity gradient
    /// `(1 / rho_a) sum_b m_b v_ba (x) grad`, continuity `sum_b m_b v_ab . grad`: a pair of a
    /// bar cell (density rho_a) and cracked concrete (rho_b) carries the cell's stress times
    /// `rho_b / rho_a`.
    Density,
}

// ---------------------------------------------------------------- [output]

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Output {
    /// Interval between rows of history.csv (s); 0 writes every step.
    pub history_every: f64,
    /// Interval between state frames (s).
    pub frame_every: f64,
    /// Interval between checkpoints (s).
    pub checkpoint_every: f64,
}

impl Default for Output {
    fn default() -> Self {
        Self {
            history_every: 1e-5,
            frame_every: 1e-3,
            checkpoint_every: 5e-3,
        }
    }
}

// ---------------------------------------------------------------- [materials.NAME]

fn d_gf() -> f64 {
    50.0
}
fn d_zero() -> f64 {
    0.0
}
fn d_cap_factor() -> f64 {
    2.5
}
fn d_cap_initial() -> f64 {
    1.25
}
fn d_aggregate_size() -> f64 {
    0.02
}

/// A material by its model. `model = "elastic" | "dppc" | "von_mises"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum MaterialSpec {
    Elastic(ElasticSpec),
    Dppc(DppcSpec),
    VonMises(VonMisesSpec),
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElasticSpec {
    pub density: f64,
    pub youngs_modulus: f64,
    pub poisson_ratio: f64,
}

/// Drucker-Prager cone with a plane cap, damage in tension and compression (METHOD.md 4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DppcSpec {
    pub density: f64,
    pub youngs_modulus: f64,
    pub poisson_ratio: f64,
    /// Uniaxial compressive strength sc (positive, Pa).
    pub compressive_strength: f64,
    /// Uniaxial tensile strength st (positive, Pa).
    pub tensile_strength: f64,
    /// Fracture energy G_f (N/m) of the crack band.
    #[serde(default = "d_gf")]
    pub fracture_energy: f64,
    /// Linear hardening modulus of the cone (Pa); 0 is perfectly plastic.
    #[serde(default = "d_zero")]
    pub hardening_modulus: f64,
    /// Cap asymptote h' over sc.
    #[serde(default = "d_cap_factor")]
    pub cap_factor: f64,
    /// Initial cap position -I1^pc(0) over sc (Eq. 9a as printed gives cap_factor / 2).
    #[serde(default = "d_cap_initial")]
    pub cap_initial: f64,
    /// Largest aggregate size (m): sets how a crack's shear strength falls as it opens under
    /// `tension_damage = "fixed_crack"` (docs/model.md 9.17).
    #[serde(default = "d_aggregate_size")]
    pub aggregate_size: f64,
}

/// von Mises plasticity, linear isotropic hardening (METHOD.md 5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VonMisesSpec {
    pub density: f64,
    pub youngs_modulus: f64,
    pub poisson_ratio: f64,
    pub yield_stress: f64,
    /// Hardening modulus H_s (Pa); default E/100.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hardening_modulus: Option<f64>,
    /// Cowper-Symonds strain-rate hardening `fy (1 + (rate / C)^(1/P))`, LS-DYNA's SRC (1/s):
    /// given with `cowper_symonds_p` or not at all; without them the steel is rate-independent,
    /// as in METHOD.md (docs/model.md 22).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cowper_symonds_c: Option<f64>,
    /// The Cowper-Symonds exponent P (LS-DYNA's SRP).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cowper_symonds_p: Option<f64>,
}

impl MaterialSpec {
    pub fn density(&self) -> f64 {
        match self {
            MaterialSpec::Elastic(m) => m.density,
            MaterialSpec::Dppc(m) => m.density,
            MaterialSpec::VonMises(m) => m.density,
        }
    }
    pub fn youngs_modulus(&self) -> f64 {
        match self {
            MaterialSpec::Elastic(m) => m.youngs_modulus,
            MaterialSpec::Dppc(m) => m.youngs_modulus,
            MaterialSpec::VonMises(m) => m.youngs_modulus,
        }
    }
    pub fn poisson_ratio(&self) -> f64 {
        match self {
            MaterialSpec::Elastic(m) => m.poisson_ratio,
            MaterialSpec::Dppc(m) => m.poisson_ratio,
            MaterialSpec::VonMises(m) => m.poisson_ratio,
        }
    }
    /// P-wave modulus `K + 4G/3 = E(1-nu)/((1+nu)(1-2nu))`.
    pub fn p_wave_modulus(&self) -> f64 {
        let (e, nu) = (self.youngs_modulus(), self.poisson_ratio());
        e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu))
    }
    /// Yield (or tensile) strength used for the bar capacity report; None for elastic.
    pub fn yield_strength(&self) -> Option<f64> {
        match self {
            MaterialSpec::Elastic(_) => None,
            MaterialSpec::Dppc(m) => Some(m.tensile_strength),
            MaterialSpec::VonMises(m) => Some(m.yield_stress),
        }
    }
    pub fn model_name(&self) -> &'static str {
        match self {
            MaterialSpec::Elastic(_) => "elastic",
            MaterialSpec::Dppc(_) => "dppc",
            MaterialSpec::VonMises(_) => "von_mises",
        }
    }
}

// ---------------------------------------------------------------- [beam]

/// An RC beam specimen. Axes (METHOD.md 0): x along the span with x = 0 at mid-span, y across
/// the width with y = 0 at mid-width, z up with z = 0 at the soffit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Beam {
    /// Total length (m).
    pub length: f64,
    /// Clear span between supports (m).
    pub span: f64,
    pub width: f64,
    pub depth: f64,
    /// Material name of the concrete.
    pub material: String,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bars: Vec<Bar>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stirrups: Option<Stirrups>,
}

impl Beam {
    /// The box the beam fills: mid-span at x = 0, mid-width at y = 0, the soffit at z = 0.
    pub fn outline(&self) -> Shape {
        Shape::Box {
            min: [-0.5 * self.length, -0.5 * self.width, 0.0],
            max: [0.5 * self.length, 0.5 * self.width, self.depth],
        }
    }
}

/// A straight longitudinal bar along the whole beam length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bar {
    pub diameter: f64,
    /// Axis position across the width (m, y = 0 mid-width).
    pub y: f64,
    /// Axis height above the soffit (m).
    pub z: f64,
    pub material: String,
}

/// Closed rectangular links in y-z planes, at `spacing` from mid-span outwards.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stirrups {
    pub diameter: f64,
    pub spacing: f64,
    /// Clear cover from each face to the link's outer surface (m).
    pub cover: f64,
    /// Links are placed for |x| <= extent (m); default span / 2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extent: Option<f64>,
    pub material: String,
}

// ---------------------------------------------------------------- [[bodies]]

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    X,
    Y,
    #[default]
    Z,
}

impl Axis {
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
    /// `(axial index, the two cross-section indices)` of a round shape along this axis.
    pub fn frame(self) -> (usize, usize, usize) {
        match self {
            Axis::X => (0, 1, 2),
            Axis::Y => (1, 2, 0),
            Axis::Z => (2, 0, 1),
        }
    }
}

/// A plain primitive filled with lattice particles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub name: String,
    pub material: String,
    pub shape: Shape,
    /// Uniform initial velocity (m/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<[f64; 3]>,
    /// Initial velocity as expressions of x, y, z (evaluated by prep).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_expr: Option<VelocityExpr>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Shape {
    /// Axis-aligned box.
    Box {
        min: [f64; 3],
        max: [f64; 3],
    },
    /// Circular cylinder; `centre` is the centre of its axis.
    Cylinder {
        centre: [f64; 3],
        radius: f64,
        length: f64,
        #[serde(default)]
        axis: Axis,
    },
    Sphere {
        centre: [f64; 3],
        radius: f64,
    },
    /// Annulus of `inner_radius..outer_radius` and `thickness` along `axis`.
    Ring {
        centre: [f64; 3],
        inner_radius: f64,
        outer_radius: f64,
        thickness: f64,
        #[serde(default)]
        axis: Axis,
    },
}

impl Shape {
    /// True when `p` lies inside the shape, its boundary included within `tol`.
    pub fn contains(&self, p: &[f64; 3], tol: f64) -> bool {
        let t = tol;
        // Distance from a round shape's axis and from its mid-plane along the axis.
        let polar = |centre: &[f64; 3], axis: Axis| {
            let (ax, u, v) = axis.frame();
            let rr = ((p[u] - centre[u]).powi(2) + (p[v] - centre[v]).powi(2)).sqrt();
            (rr, (p[ax] - centre[ax]).abs())
        };
        match self {
            Shape::Box { min, max } => (0..3).all(|k| p[k] >= min[k] - t && p[k] <= max[k] + t),
            Shape::Sphere { centre, radius } => {
                (0..3)
                    .map(|k| (p[k] - centre[k]).powi(2))
                    .sum::<f64>()
                    .sqrt()
                    <= radius + t
            }
            Shape::Cylinder {
                centre,
                radius,
                length,
                axis,
            } => {
                let (rr, along) = polar(centre, *axis);
                rr <= radius + t && along <= 0.5 * length + t
            }
            Shape::Ring {
                centre,
                inner_radius,
                outer_radius,
                thickness,
                axis,
            } => {
                let (rr, along) = polar(centre, *axis);
                rr <= outer_radius + t && rr >= inner_radius - t && along <= 0.5 * thickness + t
            }
        }
    }

    /// Axis-aligned bounding box `(min, max)`.
    pub fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        match self {
            Shape::Box { min, max } => (*min, *max),
            Shape::Sphere { centre, radius } => {
                (centre.map(|c| c - radius), centre.map(|c| c + radius))
            }
            Shape::Cylinder {
                centre,
                radius,
                length,
                axis,
            }
            | Shape::Ring {
                centre,
                outer_radius: radius,
                thickness: length,
                axis,
                ..
            } => {
                let mut half = [*radius; 3];
                half[axis.index()] = 0.5 * length;
                (
                    [0, 1, 2].map(|k| centre[k] - half[k]),
                    [0, 1, 2].map(|k| centre[k] + half[k]),
                )
            }
        }
    }
}

/// Component expressions in x, y, z; a missing component is 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct VelocityExpr {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<String>,
}

// ---------------------------------------------------------------- rigid bodies

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ImpactorShape {
    /// Flat rectangular face `size` = [x extent, y extent].
    Flat,
    /// Cylinder with its axis along y (`radius`, `size[1]` its length).
    #[default]
    Cylinder,
    /// Sphere of `radius`.
    Sphere,
}

fn d_imp_radius() -> f64 {
    0.05
}
fn d_imp_size() -> [f64; 2] {
    [0.1, 1.0]
}

/// The rigid impactor. It moves along -z; its lowest point starts at `position`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Impactor {
    /// Mass (kg).
    pub mass: f64,
    /// Downward speed at first contact (m/s, positive down).
    pub velocity: f64,
    #[serde(default)]
    pub shape: ImpactorShape,
    /// Radius of a cylinder or sphere (m).
    #[serde(default = "d_imp_radius")]
    pub radius: f64,
    /// Flat face [x, y] extent, or [-, length] of a cylinder (m).
    #[serde(default = "d_imp_size")]
    pub size: [f64; 2],
    /// Lowest point at the start (m); for a beam, default the top face at mid-span.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<[f64; 3]>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Uplift {
    /// A roller: pushes up only.
    #[default]
    Free,
    /// Also pulls down (hold-down against rebound).
    Prevented,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SupportShape {
    /// Cylinder with its axis along y; its top at `position`.
    #[default]
    Cylinder,
    /// Half-space z <= position.z (a rigid floor or wall).
    Flat,
}

fn d_sup_radius() -> f64 {
    0.025
}

/// A fixed rigid support. Its highest point is at `position`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Support {
    pub position: [f64; 3],
    #[serde(default)]
    pub shape: SupportShape,
    #[serde(default = "d_sup_radius")]
    pub radius: f64,
    #[serde(default)]
    pub uplift: Uplift,
}

/// Particles inside the box get the prescribed velocity for the whole run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Clamp {
    pub min: [f64; 3],
    pub max: [f64; 3],
    #[serde(default)]
    pub velocity: [f64; 3],
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    #[default]
    Positive,
    Negative,
}

/// A mirror plane `x[axis] = at`; the model keeps the `keep` side.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SymmetryPlane {
    pub axis: Axis,
    #[serde(default)]
    pub at: f64,
    #[serde(default)]
    pub keep: Side,
}

impl SymmetryPlane {
    /// True when `p` lies on the kept side (the plane itself included).
    pub fn keeps(&self, p: &[f64; 3]) -> bool {
        let d = p[self.axis.index()] - self.at;
        match self.keep {
            Side::Positive => d >= 0.0,
            Side::Negative => d <= 0.0,
        }
    }
}

#[cfg(test)]
mod shape_tests {
    use super::{Axis, Shape};

    #[test]
    fn bounds_follow_the_axis_of_a_cylinder_and_a_ring() {
        let c = Shape::Cylinder {
            centre: [1.0, 2.0, 3.0],
            radius: 0.5,
            length: 4.0,
            axis: Axis::Y,
        };
        assert_eq!(c.bounds(), ([0.5, 0.0, 2.5], [1.5, 4.0, 3.5]));
        let r = Shape::Ring {
            centre: [0.0; 3],
            inner_radius: 0.2,
            outer_radius: 0.3,
            thickness: 0.1,
            axis: Axis::Z,
        };
        assert_eq!(r.bounds(), ([-0.3, -0.3, -0.05], [0.3, 0.3, 0.05]));
        let s = Shape::Sphere {
            centre: [1.0, 1.0, 1.0],
            radius: 1.0,
        };
        assert_eq!(s.bounds(), ([0.0; 3], [2.0; 3]));
    }

    /// The beam is body 0, `bodies[i]` body i + 1, a particle no shape claims body 0.
    #[test]
    fn body_of_names_the_shape_a_particle_was_placed_in() {
        let text = r#"
[numerics]
dx = 0.01
[materials.c]
model = "elastic"
density = 2350.0
youngs_modulus = 2.05e10
poisson_ratio = 0.17
[beam]
length = 1.0
span = 0.8
width = 0.1
depth = 0.2
material = "c"
[[bodies]]
material = "c"
shape = { type = "box", min = [-0.05, -0.05, 0.2], max = [0.05, 0.05, 0.3] }
[[bodies]]
material = "c"
shape = { type = "sphere", centre = [0.0, 0.0, 0.5], radius = 0.1 }
"#;
        let scene = super::Scene::from_toml_str(text, "t", &[]).unwrap();
        assert_eq!(scene.body_of(&[0.4, 0.0, 0.005]), 0);
        assert_eq!(scene.body_of(&[0.0, 0.0, 0.195]), 0);
        assert_eq!(scene.body_of(&[0.0, 0.0, 0.205]), 1);
        assert_eq!(scene.body_of(&[0.0, 0.09, 0.5]), 2);
        assert_eq!(scene.body_of(&[2.0, 0.0, 0.0]), 0);
    }
}
