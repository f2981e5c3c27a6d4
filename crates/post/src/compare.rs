//! `rcsph-post compare RUN... -o FIG.png`: mid-span histories of several runs on one chart, and
//! a CSV beside the figure (same stem, `.csv`) of each run's peak deflection, time to peak,
//! residual deflection (mean over the last 10% of the history's duration) and peak impact force.

use crate::error::{PostError, Result};
use crate::history::{self, col, History, Peaks};
use crate::plots::{line_chart, Curve};
use rcsph_exchange::frame::rundir;
use std::path::{Component, Path, PathBuf};

/// Legend names for `runs`: the shortest path suffix (last folder names) that tells them apart,
/// so `out/k2000_dp/run` and `out/k2000_avg/run` become `k2000_dp/run` and `k2000_avg/run`. Paths
/// are made absolute first where they exist, so `.` gets its real name.
pub fn run_labels(runs: &[PathBuf]) -> Vec<String> {
    let parts: Vec<Vec<String>> = runs
        .iter()
        .map(|r| {
            let abs = r.canonicalize().unwrap_or_else(|_| r.clone());
            let names: Vec<String> = abs
                .components()
                .filter(|c| matches!(c, Component::Normal(_)))
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            if names.is_empty() {
                vec![r.display().to_string()]
            } else {
                names
            }
        })
        .collect();
    let longest = parts.iter().map(Vec::len).max().unwrap_or(1);
    let suffix = |p: &Vec<String>, d: usize| p[p.len().saturating_sub(d)..].join("/");
    let depth = (1..=longest)
        .find(|&d| {
            let labels: Vec<String> = parts.iter().map(|p| suffix(p, d)).collect();
            labels
                .iter()
                .enumerate()
                .all(|(i, l)| !labels[..i].contains(l))
        })
        .unwrap_or(longest);
    parts.iter().map(|p| suffix(p, depth)).collect()
}

/// Reads each run's history, draws the overlay to `fig` and writes the CSV; returns the CSV path.
pub fn compare(runs: &[PathBuf], fig: &Path) -> Result<PathBuf> {
    if fig
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
        != Some("png")
    {
        return Err(PostError::input(fig, "the figure must be a .png file"));
    }
    let mut histories = Vec::with_capacity(runs.len());
    for r in runs {
        if !r.is_dir() {
            return Err(PostError::input(r, "run directory does not exist"));
        }
        histories.push((
            History::read(&r.join(rundir::HISTORY))?,
            crate::rundir::step_peak_force(r)?,
        ));
    }
    let labels = run_labels(runs);
    let curves: Vec<Curve> = histories
        .iter()
        .zip(&labels)
        .map(|((h, _), l)| Curve {
            label: l.clone(),
            x: h.time().iter().map(|t| t * 1e3).collect(),
            y: h.column(col::MIDSPAN).iter().map(|d| d * 1e3).collect(),
        })
        .collect();
    if let Some(dir) = fig.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| PostError::output(dir, e))?;
    }
    line_chart(
        fig,
        "Mid-span deflection",
        "time (ms)",
        "mid-span deflection (mm, downward positive)",
        &curves,
    )?;
    let mut csv = format!("{}\n", history::PEAKS_CSV_HEADER);
    for ((h, step_peak), l) in histories.iter().zip(&labels) {
        csv += &history::peaks_csv_row(l, &Peaks::of(h).with_step_peak_force(*step_peak));
        csv.push('\n');
    }
    let csv_path = fig.with_extension("csv");
    rcsph_exchange::codec::write_atomic(&csv_path, csv.as_bytes())
        .map_err(|e| PostError::output(&csv_path, e))?;
    Ok(csv_path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_are_the_shortest_unique_suffix() {
        let runs = [
            PathBuf::from("no/such/a/coarse"),
            PathBuf::from("no/such/b/fine"),
        ];
        assert_eq!(run_labels(&runs), ["coarse", "fine"]);
        let runs = [
            PathBuf::from("no/out/dp/run"),
            PathBuf::from("no/out/avg/run"),
        ];
        assert_eq!(run_labels(&runs), ["dp/run", "avg/run"]);
        let runs = [
            PathBuf::from("x/a/run"),
            PathBuf::from("y/a/run"),
            PathBuf::from("z/b/run"),
        ];
        assert_eq!(run_labels(&runs), ["x/a/run", "y/a/run", "z/b/run"]);
    }
}
