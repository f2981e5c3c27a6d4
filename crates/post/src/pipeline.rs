//! `rcsph-post RUNDIR`: the whole post-processing of one run, in order: check the directory,
//! convert frames to VTU (in parallel, one frame in memory per worker), write the series, draw
//! the crack maps at the frame of peak deflection and at the last frame, plot the histories.

use crate::cracks::{CrackState, Levels};
use crate::error::{PostError, Result};
use crate::history::{self, Peaks};
use crate::rundir::{read_frame, RunDir};
use crate::{crackmap, plots, vtk};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Which frames become VTU files.
#[derive(Debug, Clone, PartialEq)]
pub enum FrameSelection {
    All,
    Last,
    /// The frame nearest to each of these times (s).
    Times(Vec<f64>),
}

impl FrameSelection {
    /// Parses `all`, `last` or `t1,t2,...` (seconds).
    pub fn parse(s: &str) -> std::result::Result<FrameSelection, String> {
        match s.trim() {
            "all" => Ok(FrameSelection::All),
            "last" => Ok(FrameSelection::Last),
            list => list
                .split(',')
                .map(|p| match p.trim().parse::<f64>() {
                    Ok(t) if t.is_finite() => Ok(t),
                    _ => Err(format!(
                        "`{}` is not a time in seconds; --frames takes all, last or t1,t2,...",
                        p.trim()
                    )),
                })
                .collect::<std::result::Result<Vec<_>, _>>()
                .map(FrameSelection::Times),
        }
    }
}

#[derive(Debug, Clone)]
pub struct PostOptions {
    pub levels: Levels,
    pub frames: FrameSelection,
}

/// What a frame told us when it was read.
#[derive(Debug, Clone)]
pub struct FrameInfo {
    pub time: f64,
    pub particles: usize,
    pub material_names: Vec<String>,
}

/// What was written, for the command's report.
#[derive(Debug, Default)]
pub struct PostReport {
    /// The file numbers of the frames converted to VTU.
    pub vtu_frames: Vec<usize>,
    pub files: Vec<PathBuf>,
    pub crack_maps: Vec<CrackState>,
}

/// Runs `f` on every frame of `indices` in parallel, each frame read and checked by one worker
/// and dropped when `f` returns; results come back in `indices` order, and the first failing
/// frame in that order is the error reported.
fn map_frames<R: Send>(
    run: &RunDir,
    indices: &[usize],
    f: impl Fn(usize, &rcsph_exchange::Frame) -> Result<R> + Sync,
) -> Result<Vec<R>> {
    let results: Vec<Result<R>> = indices
        .par_iter()
        .map(|&i| {
            let frame = read_frame(&run.frames[i])?;
            f(i, &frame)
        })
        .collect();
    results.into_iter().collect()
}

fn info(frame: &rcsph_exchange::Frame) -> FrameInfo {
    FrameInfo {
        time: frame.time,
        particles: frame.len(),
        material_names: frame.material_names.clone(),
    }
}

/// Frames must be numbered in time order (a restarted solver that rewrote a frame wrongly would
/// otherwise give a series that jumps back).
fn check_time_order(run: &RunDir, infos: &[FrameInfo]) -> Result<()> {
    for k in 1..infos.len() {
        if infos[k].time < infos[k - 1].time {
            return Err(PostError::input(
                &run.frames[k],
                format!(
                    "time {} s is earlier than {} s of {}; frames must be numbered in time order",
                    infos[k].time,
                    infos[k - 1].time,
                    run.frames[k - 1].display()
                ),
            ));
        }
    }
    Ok(())
}

/// The frame whose time is nearest `t` (the earlier one on a tie).
pub fn nearest_frame(times: &[f64], t: f64) -> usize {
    (0..times.len()).fold(0, |best, k| {
        if (times[k] - t).abs() < (times[best] - t).abs() {
            k
        } else {
            best
        }
    })
}

/// Indices for a time selection: nearest frames, sorted, without repeats. A time more than half
/// the largest frame interval outside the run is refused.
fn select_times(times: &[f64], wanted: &[f64]) -> std::result::Result<Vec<usize>, String> {
    let gap = times.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    let (first, last) = (times[0], times[times.len() - 1]);
    let mut out = Vec::new();
    for &t in wanted {
        if t < first - 0.5 * gap || t > last + 0.5 * gap {
            return Err(format!(
                "--frames: time {t} s is outside the run's frames ({first} s to {last} s)"
            ));
        }
        out.push(nearest_frame(times, t));
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

fn create_dir(p: &Path) -> Result<()> {
    std::fs::create_dir_all(p)
        .map_err(|e| PostError::output(p, format!("cannot create folder: {e}")))
}

/// A name for titles: the run folder's name, with its parent's (`k2000/run`), since the
/// workflows name every run folder `run`.
fn run_name(root: &Path) -> String {
    let abs = root.canonicalize().unwrap_or_else(|_| root.to_path_buf());
    let names: Vec<String> = abs
        .components()
        .filter(|c| matches!(c, std::path::Component::Normal(_)))
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    match names.len() {
        0 => root.display().to_string(),
        n => names[n.saturating_sub(2)..].join("/"),
    }
}

/// Every frame's information (read and checked in time order) and the indices `sel` picks.
fn frames_and_choice(run: &RunDir, sel: &FrameSelection) -> Result<(Vec<FrameInfo>, Vec<usize>)> {
    let all: Vec<usize> = (0..run.frames.len()).collect();
    let infos = map_frames(run, &all, |_, f| Ok(info(f)))?;
    check_time_order(run, &infos)?;
    let times: Vec<f64> = infos.iter().map(|i| i.time).collect();
    let chosen = match sel {
        FrameSelection::All => all,
        FrameSelection::Times(t) => select_times(&times, t).map_err(PostError::Input)?,
        FrameSelection::Last => vec![all.len() - 1],
    };
    Ok((infos, chosen))
}

/// The indices of the frames `sel` picks, in time order.
pub fn selected_frames(run: &RunDir, sel: &FrameSelection) -> Result<Vec<usize>> {
    frames_and_choice(run, sel).map(|(_, chosen)| chosen)
}

pub fn post_run(root: &Path, opts: &PostOptions) -> Result<PostReport> {
    let run = RunDir::open(root)?;
    let vtk_dir = run.vtk_dir();
    create_dir(&vtk_dir)?;
    let all: Vec<usize> = (0..run.frames.len()).collect();
    let levels = &opts.levels;

    // Converting every frame needs one pass; any other selection needs the times first.
    let (infos, converted) = match &opts.frames {
        FrameSelection::All => {
            let infos = map_frames(&run, &all, |i, f| {
                vtk::write_frame(f, run.frame_number(i), levels, &vtk_dir)?;
                Ok(info(f))
            })?;
            check_time_order(&run, &infos)?;
            (infos, all.clone())
        }
        sel => {
            let (infos, chosen) = frames_and_choice(&run, sel)?;
            map_frames(&run, &chosen, |i, f| {
                vtk::write_frame(f, run.frame_number(i), levels, &vtk_dir).map(|_| ())
            })?;
            (infos, chosen)
        }
    };
    let mut report = PostReport {
        vtu_frames: converted.iter().map(|&i| run.frame_number(i)).collect(),
        ..Default::default()
    };
    report.files.extend(
        converted
            .iter()
            .map(|&i| vtk::frame_vtu_path(&vtk_dir, run.frame_number(i))),
    );
    let series: Vec<(usize, f64)> = converted
        .iter()
        .map(|&i| (run.frame_number(i), infos[i].time))
        .collect();
    report.files.push(vtk::write_series(&vtk_dir, &series)?);
    vtk::write_material_names(&vtk_dir, &infos[0].material_names)?;
    report.files.push(vtk_dir.join("materials.csv"));

    // Crack maps at the frame nearest the peak deflection, and at the last frame.
    let peaks = Peaks::of(&run.history).with_step_peak_force(run.step_peak_force);
    let times: Vec<f64> = infos.iter().map(|i| i.time).collect();
    let crack_dir = run.root.join("cracks");
    create_dir(&crack_dir)?;
    let maps = [
        (
            "peak",
            "peak deflection",
            nearest_frame(&times, peaks.time_to_peak),
        ),
        ("last", "the last frame", times.len() - 1),
    ];
    for (stem, what, index) in maps {
        let frame = read_frame(&run.frames[index])?;
        let state = CrackState::classify(&frame, run.frame_number(index), levels);
        let base = crack_dir.join(format!("crack_{stem}"));
        let (png, vtu, csv) = (
            base.with_extension("png"),
            base.with_extension("vtu"),
            base.with_extension("csv"),
        );
        crackmap::draw(&state, &frame, levels, what, &png)?;
        state.write_vtu(&frame, &vtu)?;
        state.write_csv(&csv, levels)?;
        report.files.extend([png, vtu, csv]);
        report.crack_maps.push(state);
    }

    // History plots and the run's summary numbers.
    let plot_dir = run.root.join("plots");
    create_dir(&plot_dir)?;
    let name = run_name(&run.root);
    report
        .files
        .extend(plots::history_plots(&run.history, &name, &plot_dir)?);
    let summary = plot_dir.join("summary.csv");
    let text = format!(
        "{}\n{}\n",
        history::PEAKS_CSV_HEADER,
        history::peaks_csv_row(&name, &peaks)
    );
    rcsph_exchange::codec::write_atomic(&summary, text.as_bytes())
        .map_err(|e| PostError::output(&summary, e))?;
    report.files.push(summary);
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_selection() {
        assert_eq!(FrameSelection::parse("all").unwrap(), FrameSelection::All);
        assert_eq!(FrameSelection::parse("last").unwrap(), FrameSelection::Last);
        assert_eq!(
            FrameSelection::parse("0.01, 0.02").unwrap(),
            FrameSelection::Times(vec![0.01, 0.02])
        );
        assert!(FrameSelection::parse("0.01,soon")
            .unwrap_err()
            .contains("`soon`"));
        let times = [0.0, 0.25, 0.5, 0.75];
        assert_eq!(
            select_times(&times, &[0.6, 0.1, 0.45, 0.0]).unwrap(),
            [0, 2]
        );
        assert_eq!(select_times(&times, &[0.8, 0.3]).unwrap(), [1, 3]);
        assert_eq!(
            nearest_frame(&times, 0.375),
            1,
            "a tie goes to the earlier frame"
        );
        assert!(select_times(&times, &[0.9])
            .unwrap_err()
            .contains("outside"));
        assert!(select_times(&times, &[-0.2])
            .unwrap_err()
            .contains("outside"));
    }
}
