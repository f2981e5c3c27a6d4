//! The one place that knows how rcsph files are laid out on disk.
//!
//! Every file is `header | payload`. The header is 24 bytes:
//! magic `RCSPH\0` (6), file kind (1), reserved (1), format version (u32 LE),
//! payload length (u64 LE), CRC-32 of the payload (u32 LE). The payload is bincode 2 (serde,
//! standard config). A reader checks all of it before decoding, so a truncated, foreign or
//! corrupted file gives a named error instead of garbage. Writes are atomic: a temporary file in
//! the same folder, flushed and synced, then renamed over the target.

use serde::{de::DeserializeOwned, Serialize};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// First bytes of every rcsph binary file.
pub const MAGIC: &[u8; 6] = b"RCSPH\0";
/// Version of the payload layout. Bump it whenever a serialized type changes.
pub const FORMAT_VERSION: u32 = 4;
const HEADER_LEN: usize = 24;

/// What a file holds; stored in the header so a frame is never read as a checkpoint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum FileKind {
    ParticleSet = 1,
    Frame = 2,
    Checkpoint = 3,
}

impl FileKind {
    fn from_byte(b: u8) -> Option<Self> {
        match b {
            1 => Some(Self::ParticleSet),
            2 => Some(Self::Frame),
            3 => Some(Self::Checkpoint),
            _ => None,
        }
    }
    pub fn describe(self) -> &'static str {
        match self {
            Self::ParticleSet => "particle set (rcsph-prep output)",
            Self::Frame => "state frame (rcsph-solve output)",
            Self::Checkpoint => "checkpoint (rcsph-solve output)",
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum CodecError {
    #[error("{path}: cannot read: {source}")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: cannot write: {source}")]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: not an rcsph file (bad magic bytes); expected a {expected}")]
    NotRcsph {
        path: PathBuf,
        expected: &'static str,
    },
    #[error("{path}: holds a {found}, expected a {expected}")]
    WrongKind {
        path: PathBuf,
        found: String,
        expected: &'static str,
    },
    #[error(
        "{path}: format version {found} is not supported; this build reads version {supported}"
    )]
    Version {
        path: PathBuf,
        found: u32,
        supported: u32,
    },
    #[error("{path}: truncated: header promises {expected} payload bytes, file has {found}")]
    Truncated {
        path: PathBuf,
        expected: u64,
        found: u64,
    },
    #[error("{path}: checksum mismatch (stored {stored:08x}, computed {computed:08x}): the file is corrupted")]
    Checksum {
        path: PathBuf,
        stored: u32,
        computed: u32,
    },
    #[error("{path}: cannot decode payload: {message}")]
    Decode { path: PathBuf, message: String },
    #[error("cannot encode {what}: {message}")]
    Encode { what: &'static str, message: String },
}

fn config() -> bincode::config::Configuration {
    bincode::config::standard()
}

/// Serializes `value` with its header into a byte vector.
pub fn encode<T: Serialize>(kind: FileKind, value: &T) -> Result<Vec<u8>, CodecError> {
    let payload =
        bincode::serde::encode_to_vec(value, config()).map_err(|e| CodecError::Encode {
            what: kind.describe(),
            message: e.to_string(),
        })?;
    let mut out = Vec::with_capacity(HEADER_LEN + payload.len());
    out.extend_from_slice(MAGIC);
    out.push(kind as u8);
    out.push(0);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
    out.extend_from_slice(&payload);
    Ok(out)
}

/// Checks the header of `bytes` (read from `path`) and decodes the payload.
pub fn decode<T: DeserializeOwned>(
    kind: FileKind,
    bytes: &[u8],
    path: &Path,
) -> Result<T, CodecError> {
    let (_, payload) = checked_payload(bytes, path, &[kind], kind.describe())?;
    let (value, used) = decode_prefix(payload, path)?;
    if used != payload.len() {
        return Err(CodecError::Decode {
            path: path.to_path_buf(),
            message: format!("{} trailing bytes after the payload", payload.len() - used),
        });
    }
    Ok(value)
}

/// The payload of `bytes` once its magic, kind (one of `kinds`, `expected` naming them),
/// version, length and checksum are checked, with the kind found.
fn checked_payload<'a>(
    bytes: &'a [u8],
    path: &Path,
    kinds: &[FileKind],
    expected: &'static str,
) -> Result<(FileKind, &'a [u8]), CodecError> {
    let path_buf = || path.to_path_buf();
    if bytes.len() < HEADER_LEN || &bytes[..6] != MAGIC {
        if bytes.len() >= 6 && &bytes[..6] == MAGIC {
            return Err(CodecError::Truncated {
                path: path_buf(),
                expected: HEADER_LEN as u64,
                found: bytes.len() as u64,
            });
        }
        return Err(CodecError::NotRcsph {
            path: path_buf(),
            expected,
        });
    }
    let found_kind = FileKind::from_byte(bytes[6]);
    let Some(kind) = found_kind.filter(|k| kinds.contains(k)) else {
        return Err(CodecError::WrongKind {
            path: path_buf(),
            found: found_kind.map_or_else(
                || format!("file of unknown kind {}", bytes[6]),
                |k| k.describe().to_string(),
            ),
            expected,
        });
    };
    let version = u32::from_le_bytes(bytes[8..12].try_into().unwrap());
    if version != FORMAT_VERSION {
        return Err(CodecError::Version {
            path: path_buf(),
            found: version,
            supported: FORMAT_VERSION,
        });
    }
    let len = u64::from_le_bytes(bytes[12..20].try_into().unwrap());
    let stored = u32::from_le_bytes(bytes[20..24].try_into().unwrap());
    let payload = &bytes[HEADER_LEN..];
    if payload.len() as u64 != len {
        return Err(CodecError::Truncated {
            path: path_buf(),
            expected: len,
            found: payload.len() as u64,
        });
    }
    let computed = crc32fast::hash(payload);
    if computed != stored {
        return Err(CodecError::Checksum {
            path: path_buf(),
            stored,
            computed,
        });
    }
    Ok((kind, payload))
}

/// Decodes a value from the start of `payload`; returns it and the bytes it took.
fn decode_prefix<T: DeserializeOwned>(
    payload: &[u8],
    path: &Path,
) -> Result<(T, usize), CodecError> {
    bincode::serde::decode_from_slice(payload, config()).map_err(|e| CodecError::Decode {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// The scene embedded in a particle set or a checkpoint, as the TOML text it is stored as
/// (both files put it first, `crate::scene::as_toml`), and the file's kind. Only that field
/// is decoded, after the whole file's checks: a user's way to see what settings made a run.
pub fn read_scene_text(path: &Path) -> Result<(FileKind, String), CodecError> {
    let bytes = fs::read(path).map_err(|source| CodecError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let (kind, payload) = checked_payload(
        &bytes,
        path,
        &[FileKind::ParticleSet, FileKind::Checkpoint],
        "particle set (rcsph-prep output) or a checkpoint (rcsph-solve output)",
    )?;
    let (text, _): (String, usize) = decode_prefix(payload, path)?;
    Ok((kind, text))
}

/// Reads and decodes a file of the given kind.
pub fn read_file<T: DeserializeOwned>(kind: FileKind, path: &Path) -> Result<T, CodecError> {
    let bytes = fs::read(path).map_err(|source| CodecError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    decode(kind, &bytes, path)
}

/// Encodes `value` and writes it atomically to `path`.
pub fn write_file<T: Serialize>(kind: FileKind, path: &Path, value: &T) -> Result<(), CodecError> {
    let bytes = encode(kind, value)?;
    write_atomic(path, &bytes).map_err(|source| CodecError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes `bytes` to `path` so that a reader sees either the old file or the whole new one:
/// write a temporary sibling, fsync it, rename it over the target, fsync the folder.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    if let Err(e) = fs::rename(&tmp, path) {
        let _ = fs::remove_file(&tmp);
        return Err(e);
    }
    if let Ok(d) = fs::File::open(&dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<[f64; 3]> {
        (0..100)
            .map(|i| [i as f64 * 0.1, -1.0 / (i as f64 + 1.0), f64::MIN_POSITIVE])
            .collect()
    }

    #[test]
    fn round_trip_is_exact() {
        let v = sample();
        let bytes = encode(FileKind::Frame, &v).unwrap();
        let back: Vec<[f64; 3]> = decode(FileKind::Frame, &bytes, Path::new("x")).unwrap();
        assert_eq!(v, back);
    }

    #[test]
    fn every_corruption_is_named() {
        let bytes = encode(FileKind::Frame, &sample()).unwrap();
        let p = Path::new("f.bin");
        let err = |b: &[u8], k| decode::<Vec<[f64; 3]>>(k, b, p).unwrap_err();
        assert!(matches!(
            err(&bytes[..bytes.len() - 1], FileKind::Frame),
            CodecError::Truncated { .. }
        ));
        assert!(matches!(
            err(&bytes[..10], FileKind::Frame),
            CodecError::Truncated { .. }
        ));
        assert!(matches!(
            err(b"hello world, not ours", FileKind::Frame),
            CodecError::NotRcsph { .. }
        ));
        assert!(matches!(
            err(&bytes, FileKind::Checkpoint),
            CodecError::WrongKind { .. }
        ));
        let mut flipped = bytes.clone();
        *flipped.last_mut().unwrap() ^= 1;
        assert!(matches!(
            err(&flipped, FileKind::Frame),
            CodecError::Checksum { .. }
        ));
        let mut newer = bytes.clone();
        newer[8] = 99;
        let e = err(&newer, FileKind::Frame);
        assert!(matches!(e, CodecError::Version { found: 99, .. }));
        assert!(e.to_string().contains("f.bin"));
    }

    #[test]
    fn atomic_write_replaces_whole_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("c.bin");
        write_file(FileKind::Checkpoint, &p, &vec![1u32; 1000]).unwrap();
        write_file(FileKind::Checkpoint, &p, &vec![2u32; 10]).unwrap();
        let back: Vec<u32> = read_file(FileKind::Checkpoint, &p).unwrap();
        assert_eq!(back, vec![2u32; 10]);
        let leftovers: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(leftovers.len(), 1, "no temporary file is left behind");
    }
}
