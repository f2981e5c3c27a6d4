//! What the three rcsph stages exchange, and how it is stored on disk.
//!
//! `rcsph-prep` writes a [`ParticleSet`] that embeds the resolved
//! [`Scene`]; `rcsph-solve` reads it and writes [`Frame`]s and
//! checkpoints; `rcsph-post` reads frames. Every binary file goes through [`codec`], so the
//! on-disk format changes in one place. [`tensor`] holds the symmetric-tensor helpers that the
//! solver and the post-processor both need, and [`vtu`] the point-cloud VTU writer they share.

pub mod codec;
pub mod frame;
pub mod particles;
pub mod scene;
pub mod tensor;
pub mod vtu;

pub use codec::{CodecError, FileKind};
pub use frame::Frame;
pub use particles::{MaterialInstance, ParticleSet, Tag};
pub use scene::{Scene, SceneError};
