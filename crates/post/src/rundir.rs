//! Opening and checking a run directory written by `rcsph-solve`.
//!
//! Layout (from `rcsph_exchange::frame::rundir`): `RUN/history.csv`, `RUN/summary.json` once the
//! run is done (read for its peak impact force over every step), `RUN/frames/frame_NNNNNN.bin`
//! numbered in time order without gaps: from 0 for a run from the start, from the restart's
//! next frame for a run restarted into a fresh directory (`rcsph-solve --restart CKPT -o NEW`
//! carries the frame numbering on, so NEW's first frame may be frame 5). Everything is checked
//! before it is used, and every problem is reported as [`PostError::Input`] naming the file and
//! what is wrong with it.

use crate::error::{PostError, Result};
use crate::history::History;
use rcsph_exchange::frame::rundir;
use rcsph_exchange::{codec, FileKind, Frame, Tag};
use std::path::{Path, PathBuf};

/// A run directory whose history has been read and whose frame files have been listed.
#[derive(Debug)]
pub struct RunDir {
    pub root: PathBuf,
    pub history: History,
    /// `frames[i]` is the path of the directory's `i`-th frame, whose file number is
    /// `first_frame + i`; the numbering has no gaps.
    pub frames: Vec<PathBuf>,
    /// The file number of `frames[0]`: 0, or later in a directory a restart wrote.
    pub first_frame: usize,
    /// The solver's peak impact force over every step (`summary.json`), once the run is done.
    pub step_peak_force: Option<f64>,
}

impl RunDir {
    /// Opens `root`: reads `history.csv` and lists the frames (without reading them).
    pub fn open(root: &Path) -> Result<RunDir> {
        if !root.is_dir() {
            let what = if root.exists() {
                "is not a directory"
            } else {
                "does not exist"
            };
            return Err(PostError::input(root, format!("run directory {what}")));
        }
        let history = History::read(&root.join(rundir::HISTORY))?;
        let (first_frame, frames) = list_frames(root)?;
        Ok(RunDir {
            root: root.to_path_buf(),
            history,
            frames,
            first_frame,
            step_peak_force: step_peak_force(root)?,
        })
    }

    /// The file number of the directory's `i`-th frame (what its VTU file is named after, so
    /// that `frame_0005.vtu` is the solver's `frame_000005.bin` in any directory).
    pub fn frame_number(&self, i: usize) -> usize {
        self.first_frame + i
    }

    pub fn vtk_dir(&self) -> PathBuf {
        self.root.join(rundir::VTK)
    }
}

/// The frame files of `root` in index order and the number of the first, checked to be numbered
/// k, k + 1, k + 2, ... without gaps (k = 0 unless a restart wrote the directory).
fn list_frames(root: &Path) -> Result<(usize, Vec<PathBuf>)> {
    let dir = root.join(rundir::FRAMES);
    let entries = std::fs::read_dir(&dir).map_err(|e| {
        PostError::input(
            &dir,
            format!("cannot list the frames folder: {e} (rcsph-solve writes frames there)"),
        )
    })?;
    let mut indices = Vec::new();
    for entry in entries {
        let entry = entry
            .map_err(|e| PostError::input(&dir, format!("cannot list the frames folder: {e}")))?;
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        // Anything else in the folder (temporary files of an atomic write, notes) is not a frame.
        let Some(number) = name
            .strip_prefix("frame_")
            .and_then(|s| s.strip_suffix(".bin"))
        else {
            continue;
        };
        if let Ok(i) = number.parse::<usize>() {
            if rundir::frame_path(root, i).file_name() == Some(entry.file_name().as_os_str()) {
                indices.push(i);
            }
        }
    }
    if indices.is_empty() {
        return Err(PostError::input(
            &dir,
            "holds no frame files (frame_000000.bin, ...)",
        ));
    }
    indices.sort_unstable();
    let first = indices[0];
    for (k, &found) in indices.iter().enumerate() {
        let expected = first + k;
        if found != expected {
            return Err(PostError::input(
                &rundir::frame_path(root, expected),
                format!(
                    "missing: frames are numbered without gaps (this folder's from {first}), but \
                     the next one found is frame {found}"
                ),
            ));
        }
    }
    let paths = indices
        .iter()
        .map(|&i| rundir::frame_path(root, i))
        .collect();
    Ok((first, paths))
}

/// The solver's peak impact force over every step, from the run's `summary.json` (N): none
/// where the run has not finished (no summary yet) or the summary has no such field. Refused: a
/// summary that is not JSON.
pub fn step_peak_force(root: &Path) -> Result<Option<f64>> {
    let path = root.join(rundir::SUMMARY);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(PostError::input(&path, format!("cannot read: {e}"))),
    };
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        PostError::input(
            &path,
            format!("not the JSON rcsph-solve writes: {e} (delete it to read the history alone)"),
        )
    })?;
    Ok(v.get("peak_impact_force_n").and_then(|f| f.as_f64()))
}

/// Reads a frame and checks it is usable: the codec's header and checksum, equal array
/// lengths, at least one particle, a finite time, material indices within `material_names`,
/// known tags.
pub fn read_frame(path: &Path) -> Result<Frame> {
    let frame: Frame =
        codec::read_file(FileKind::Frame, path).map_err(|e| PostError::Input(e.to_string()))?;
    check_frame(&frame).map_err(|what| PostError::input(path, what))?;
    Ok(frame)
}

fn check_frame(frame: &Frame) -> std::result::Result<(), String> {
    frame.check_lengths()?;
    if frame.is_empty() {
        return Err("the frame holds no particles".into());
    }
    if !frame.time.is_finite() {
        return Err(format!("frame time {} is not finite", frame.time));
    }
    let nmat = frame.material_names.len();
    if let Some((i, m)) = frame
        .material
        .iter()
        .enumerate()
        .find(|(_, &m)| m as usize >= nmat)
    {
        return Err(format!(
            "particle {i} has material index {m}, but the frame names {nmat} materials"
        ));
    }
    if let Some((i, t)) = frame
        .tag
        .iter()
        .enumerate()
        .find(|(_, &t)| Tag::from_u8(t).is_none())
    {
        return Err(format!(
            "particle {i} has tag {t}; known tags are 0..={}",
            Tag::ALL.len() - 1
        ));
    }
    Ok(())
}
