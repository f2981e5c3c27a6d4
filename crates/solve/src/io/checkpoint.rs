//! Checkpoints: everything a run needs to continue bit-identically, in one atomically written,
//! checksummed file (`rcsph_exchange::codec`, kind `Checkpoint`).

use crate::contact::Impactor;
use crate::energy::Energy;
use crate::run::{Clock, Peaks};
use crate::state::State;
use rcsph_exchange::codec::{self, CodecError, FileKind};
use rcsph_exchange::frame::rundir;
use rcsph_exchange::{MaterialInstance, Scene};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    #[serde(with = "rcsph_exchange::scene::as_toml")]
    pub scene: Scene,
    pub materials: Vec<MaterialInstance>,
    pub state: State,
    pub impactor: Option<Impactor>,
    pub clock: Clock,
    pub energy: Energy,
    pub peaks: Peaks,
}

/// Writes `ckpt` as `RUN/checkpoints/ckpt_STEP.bin` and returns its path.
pub fn write(run: &Path, ckpt: &Checkpoint) -> Result<PathBuf, CodecError> {
    let path = rundir::checkpoint_path(run, ckpt.clock.step);
    codec::write_file(FileKind::Checkpoint, &path, ckpt)?;
    Ok(path)
}

/// Reads and verifies (magic, kind, version, length, checksum) a checkpoint.
pub fn read(path: &Path) -> Result<Checkpoint, CodecError> {
    let ckpt: Checkpoint = codec::read_file(FileKind::Checkpoint, path)?;
    Ok(ckpt)
}
