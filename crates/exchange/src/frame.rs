//! A state frame: what `rcsph-solve` writes every `output.frame_every` seconds for `rcsph-post`.
//!
//! A frame is self-contained (it carries material and tag per particle), so a post-processor can
//! convert frames one at a time, in parallel, without holding a whole run in memory.

use crate::tensor::Sym6;
use serde::{Deserialize, Serialize};

/// Bits of [`Frame::flags`].
pub mod flag {
    pub const CRACKED: u8 = 1;
    pub const CRUSHED: u8 = 2;
    pub const ERODED: u8 = 4;
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    pub time: f64,
    pub step: u64,
    pub position: Vec<[f64; 3]>,
    pub velocity: Vec<[f64; 3]>,
    /// Current minus initial position.
    pub displacement: Vec<[f64; 3]>,
    /// Cauchy stress (damaged), Pa.
    pub stress: Vec<Sym6>,
    /// Total strain integrated from the rate of deformation.
    pub strain: Vec<Sym6>,
    pub damage_tension: Vec<f64>,
    pub damage_compression: Vec<f64>,
    /// Equivalent (accumulated) plastic strain; zero for elastic materials.
    pub plastic_strain: Vec<f64>,
    /// Density of the continuity equation, kg/m^3 (an eroded particle keeps the one it eroded
    /// with). Set beside the volumetric strain of `strain`, it shows where the two part.
    pub density: Vec<f64>,
    /// [`flag`] bits.
    pub flags: Vec<u8>,
    pub material: Vec<u16>,
    pub tag: Vec<u8>,
    /// Names of the materials that `material` indexes.
    pub material_names: Vec<String>,
}

impl Frame {
    pub fn len(&self) -> usize {
        self.position.len()
    }
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Particle `p`'s initial position: where it sat on the lattice (current position minus
    /// displacement), which the post-processors group particles by.
    pub fn initial_position(&self, p: usize) -> [f64; 3] {
        [0, 1, 2].map(|k| self.position[p][k] - self.displacement[p][k])
    }

    /// Checks that every per-particle array has the same length; a decoded file that fails this
    /// was written by a broken producer.
    pub fn check_lengths(&self) -> Result<(), String> {
        let n = self.len();
        let lens = [
            ("velocity", self.velocity.len()),
            ("displacement", self.displacement.len()),
            ("stress", self.stress.len()),
            ("strain", self.strain.len()),
            ("damage_tension", self.damage_tension.len()),
            ("damage_compression", self.damage_compression.len()),
            ("plastic_strain", self.plastic_strain.len()),
            ("density", self.density.len()),
            ("flags", self.flags.len()),
            ("material", self.material.len()),
            ("tag", self.tag.len()),
        ];
        for (name, l) in lens {
            if l != n {
                return Err(format!("array `{name}` has {l} entries for {n} particles"));
            }
        }
        Ok(())
    }
}

/// The layout of a run directory, shared by the solver (writer) and post (reader).
pub mod rundir {
    use std::path::{Path, PathBuf};

    pub const HISTORY: &str = "history.csv";
    pub const SUMMARY: &str = "summary.json";
    pub const FRAMES: &str = "frames";
    pub const CHECKPOINTS: &str = "checkpoints";
    pub const VTK: &str = "vtk";

    /// `RUN/frames/frame_000042.bin`: frames are numbered from 0 in time order.
    pub fn frame_path(run: &Path, index: usize) -> PathBuf {
        run.join(FRAMES).join(format!("frame_{index:06}.bin"))
    }
    /// `RUN/checkpoints/ckpt_000012345.bin`, named by step so that lexical order is time order.
    pub fn checkpoint_path(run: &Path, step: u64) -> PathBuf {
        run.join(CHECKPOINTS).join(format!("ckpt_{step:09}.bin"))
    }
}
