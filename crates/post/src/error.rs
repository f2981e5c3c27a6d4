//! The two ways `rcsph-post` fails, and the exit status of each.
//!
//! Bad input (a run directory that is missing files, a corrupted frame, a bad option value) is the
//! user's to fix and exits with 2, like a command-line usage error; failing to write an output
//! exits with 1.

use std::path::Path;

#[derive(Debug, thiserror::Error)]
pub enum PostError {
    /// Something we were asked to read is missing or malformed. The message names the file.
    #[error("{0}")]
    Input(String),
    /// An output could not be produced (disk full, permission denied, ...).
    #[error("{0}")]
    Output(String),
}

impl PostError {
    pub fn exit_code(&self) -> i32 {
        match self {
            PostError::Input(_) => 2,
            PostError::Output(_) => 1,
        }
    }

    /// An input error about `path`.
    pub fn input(path: &Path, what: impl std::fmt::Display) -> Self {
        PostError::Input(format!("{}: {what}", path.display()))
    }

    /// An output error about `path`.
    pub fn output(path: &Path, what: impl std::fmt::Display) -> Self {
        PostError::Output(format!("{}: {what}", path.display()))
    }
}

pub type Result<T> = std::result::Result<T, PostError>;
