//! The driver: sets a run up from a particle set or a checkpoint, advances it step by step, and
//! writes history, frames, checkpoints and the summary.
//!
//! A step (see [`integrator`]): kick, drift, ghosts and neighbours at the new positions, pass 1
//! (rates), the material update, pass 2 (forces), contact, kick. All reductions (energies, contact
//! force, momentum) are serial sums over per-particle arrays in index order, so a run is
//! bit-identical for any thread count, and a checkpoint holds everything the next step reads.
//!
//! The driver is split by what each part owns: `setup` builds a solver from a particle set or
//! a checkpoint, `forces` evaluates one force field (ghosts, neighbours, both passes, the
//! material update, contact), `stepping` advances one step and checks it, `driver` runs to
//! the end time and writes the run directory, and `overrides` applies `--set` to a scene.

mod driver;
mod forces;
mod overrides;
mod setup;
mod stepping;

pub use driver::{read_particles, run_particles, run_restart};
pub use overrides::apply_overrides;

// The submodules take these through `use super::*`.
use crate::boundaries::Mirrors;
use crate::contact::{self, Impactor, ParticleContact};
use crate::energy::{self, Energy};
use crate::equations::{kernel_correction, momentum, velocity_gradient};
use crate::integrator;
use crate::io::checkpoint::{self, Checkpoint};
use crate::io::frames;
use crate::io::history::{History, Row};
use crate::io::progress::Progress;
use crate::io::summary::{self, Summary};
use crate::materials::{self, Material, StrainStep};
use crate::neighbours::{cell_order, Neighbours};
use crate::passes::{self, Ext, ForceModel, Rates};
use crate::state::{flag, HistorySlices, State};
use crate::{erosion, kernel, signals};
use rayon::prelude::*;
use rcsph_exchange::codec::{self, FileKind};
use rcsph_exchange::frame::rundir;
use rcsph_exchange::scene::StressForm;
use rcsph_exchange::scene::{ArtificialStressOn, BarStrain, BodyInteraction};
use rcsph_exchange::tensor::{ddot, Sym6};
use rcsph_exchange::{MaterialInstance, ParticleSet, Scene};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Why a run stopped early; each maps to an exit status.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// Bad input: unreadable or inconsistent files, bad overrides (exit 2).
    #[error("{0}")]
    Input(String),
    /// A non-finite value or an energy error beyond the limit (exit 3).
    #[error("{0}")]
    Unstable(String),
    /// SIGINT, SIGTERM or SIGHUP; a checkpoint was written (exit 130).
    #[error("{0}")]
    Interrupted(String),
    /// Cannot write the run directory (exit 1).
    #[error("{0}")]
    Output(String),
}

impl RunError {
    pub fn exit_code(&self) -> i32 {
        match self {
            RunError::Input(_) => 2,
            RunError::Unstable(_) => 3,
            RunError::Interrupted(_) => 130,
            RunError::Output(_) => 1,
        }
    }
}

fn out_err(e: impl std::fmt::Display) -> RunError {
    RunError::Output(e.to_string())
}

/// Simulated time, step count and the output schedule.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    pub time: f64,
    pub step: u64,
    /// Time step of the last step.
    pub dt: f64,
    pub next_history: f64,
    pub next_frame: f64,
    pub next_checkpoint: f64,
    /// Index of the next frame file.
    pub frame_index: usize,
}

/// Peaks reported in the summary.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Peaks {
    pub midspan: f64,
    pub midspan_time: f64,
    pub force: f64,
    pub force_time: f64,
}

/// How to run.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Worker threads (default: all cores).
    pub threads: Option<usize>,
    /// Overrides `numerics.end_time`.
    pub end_time: Option<f64>,
    /// `--set key=value` overrides of the embedded scene.
    pub overrides: Vec<String>,
    /// No progress output.
    pub quiet: bool,
    /// The scalar neighbour passes even where the CPU has AVX2 (`--scalar`).
    pub scalar: bool,
}

/// Quantities that follow from the scene and the state, rebuilt after a restart.
struct Derived {
    dx: f64,
    /// P-wave speed per material.
    sound: Vec<f64>,
    /// Penalty stiffness `kappa M dx` per material.
    k_contact: Vec<f64>,
    /// Bit s: held down by support s.
    held: Vec<u8>,
    /// Body of each particle (`Scene::body_of` its initial position) when bodies meet by
    /// contact (`model.body_interaction = "contact"`); empty when they share the SPH sums.
    body: Vec<u16>,
    /// Particles on the soffit at mid-span (METHOD.md section 8).
    midspan: Vec<usize>,
    midspan_z0: f64,
    /// Particles on the soffit over the supports, the same disc about each support's x: their
    /// mean deflection is how far the beam has risen or sunk there, so the mid-span deflection
    /// less it is the bending deflection even when the beam leaves its rollers.
    support_line: Vec<usize>,
    support_line_z0: f64,
    dt_contact: f64,
    /// `W(dx, h0)` for the artificial stress.
    w_dx: f64,
    /// Whether any particle is a main bar or a link: with `artificial_stress_on = "bars"` and
    /// none, the artificial stress has no `R` to carry and its pass is skipped.
    any_rebar: bool,
    /// Under `model.bar_strain = "line"`, each real particle's bar group (0: none; else 1 +
    /// its tag, for a particle whose material is a bar of its own) and that bar's initial axis;
    /// empty otherwise (docs/model.md 23).
    group: Vec<u8>,
    axis: Vec<[f64; 3]>,
    /// With `model.bar_hourglass > 0`, each real particle's bar group for the hourglass control
    /// (0: none; else 1 + its material instance, for a rebar particle whose instance runs along
    /// an axis) and that axis; empty otherwise (docs/model.md 24).
    hg_group: Vec<u32>,
    hg_axis: Vec<[f64; 3]>,
    /// Verlet skin of the neighbour lists.
    skin: f64,
    /// Particles' and impactor's mass, for the gravity impulse of `Solver::zbal`.
    total_mass: f64,
    names: Vec<String>,
}

/// Per-step buffers, reused from step to step.
#[derive(Default)]
struct Workspace {
    pos: Vec<[f64; 3]>,
    vel: Vec<[f64; 3]>,
    rho: Vec<f64>,
    h: Vec<f64>,
    mass: Vec<f64>,
    /// `m / rho` at the start of the step (pass 1).
    vol: Vec<f64>,
    c: Vec<f64>,
    sfac: Vec<Sym6>,
    irho: Vec<f64>,
    rs: Vec<Sym6>,
    /// Gradient corrections `B` and `sigma B / rho^2` (only with `numerics.kernel_correction`).
    corr: Vec<[f64; 9]>,
    pr2: Vec<[f64; 9]>,
    drho: Vec<f64>,
    lgrad: Vec<[f64; 9]>,
    /// Neighbours inside the support, per particle (pass 1).
    count: Vec<u32>,
    /// Those neighbours and their kernel-gradient factors, for pass 2.
    pairs: passes::Pairs,
    visc: Vec<[f64; 2]>,
    work: Vec<f64>,
    diss: Vec<f64>,
    contact: Vec<ParticleContact>,
    /// Body and penalty stiffness of reals and ghosts (only with contact between bodies).
    body: Vec<u16>,
    k_ext: Vec<f64>,
    /// Bar groups of reals and ghosts, the bars' own velocity gradients (reals) and axial
    /// corrections (reals and ghosts), only with `model.bar_strain = "line"`.
    group: Vec<u8>,
    line_l: Vec<[f64; 9]>,
    line_c: Vec<f64>,
    /// The hourglass control's groups and initial positions (reals and ghosts) and the bars'
    /// stretch, only with `model.bar_hourglass > 0`.
    hg_group: Vec<u32>,
    pos0: Vec<[f64; 3]>,
    stretch: Vec<f64>,
}

/// The vertical momentum balance of one invocation of the solver, kept in half kicks: the z
/// momentum of the particles and the rigid impactor just after this invocation's first half
/// kick, and the support and gravity impulses of every half kick since. Every other force
/// (pairs, mirror ghosts, contact between the impactor or bodies and the beam) acts in equal and
/// opposite pairs, so at the end `momentum - start - supports - gravity` is round-off; a force
/// term without its reaction shows here, where the energy balance may book its work and close
/// (the bars' hourglass springs did so before 3c20e0e). Not checked where clamps prescribe
/// velocities or z is not free (`Solver::momentum_residual_z`), and not checkpointed: a
/// restarted run checks its own steps.
#[derive(Debug, Clone, Copy, Default)]
struct ZBalance {
    start: Option<f64>,
    supports: f64,
    gravity: f64,
}

/// Sums of one force evaluation.
#[derive(Debug, Clone, Copy, Default)]
struct Totals {
    impact_force: f64,
    support_force: f64,
    contact_energy: f64,
    viscous_power: f64,
    /// Power of the artificial-stress forces.
    artificial_power: f64,
    stress_work: f64,
    dissipation: f64,
}

pub struct Solver {
    pub scene: Scene,
    pub instances: Vec<MaterialInstance>,
    materials: Vec<Box<dyn Material>>,
    pub state: State,
    pub impactor: Option<Impactor>,
    pub clock: Clock,
    pub energy: Energy,
    pub peaks: Peaks,
    d: Derived,
    mirrors: Mirrors,
    nb: Neighbours,
    ws: Workspace,
    last: Totals,
    zbal: ZBalance,
    /// Ordered neighbour pairs summed over the steps of this session.
    pairs: u64,
    /// Wall seconds in the two neighbour passes and the material update between them, summed
    /// over this session: the bench splits a step with it (docs/performance.md).
    pass_seconds: f64,
    /// The code of the neighbour passes.
    code: passes::Code,
}
