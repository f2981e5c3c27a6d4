//! Main-bar spacings: how far apart consecutive particles of each main bar are, in lattice
//! spacings, frame by frame.
//!
//! A main bar is drawn as lines of particles along x, one line per lattice row `(y, z)` of its
//! cross-section. For each line the particles are taken in the order of their initial x, and the
//! spacing of two consecutive ones is their current distance over `dx` (the lattice spacing,
//! [`crate::sections::lattice_spacing`]). Three numbers per line and frame:
//! - `min_spacing`, `max_spacing`: a bar that comes apart shows a long spacing (a gap);
//! - `pairing`, the largest difference of two consecutive spacings: the tensile instability
//!   draws a stretched bar's particles together in pairs, so its spacings read short, long,
//!   short, long (docs/model.md 9.13, 9.20), where a bar that merely stretches reads the same
//!   spacing along a length of a few particles.
//!
//! A line that ends at the mid-span plane x = 0 of a half or quarter model (its first particle
//! starts within one spacing of it, none before it) continues in its mirror image: the first
//! spacing is then the one to the mirror ghost, `2 x / dx` of the first particle, also given on
//! its own as `mirror_gap`. A bar that parts at mid-span in a half model parts there, and no
//! spacing between real particles shows it (the 16.7 mm Cowper-Symonds beam of
//! docs/validation.md, "What the residual deflection tracks").
//!
//! Why: neither shows in the stresses or the deflection. A paired-up bar still carries its
//! force through the pairs for a while, and the artificial stress that stops the pairing does
//! work of its own (docs/model.md 9.20); this is the reading that says whether a run's bars
//! stayed whole.

use crate::error::{PostError, Result};
use rcsph_exchange::{Frame, Tag};
use std::fmt::Write as _;

/// One line of bar particles in one frame. Spacings in lattice spacings `dx`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarLine {
    pub time: f64,
    /// The line's initial y and z (m): the mean of its particles'.
    pub y: f64,
    pub z: f64,
    pub particles: usize,
    pub min_spacing: f64,
    pub max_spacing: f64,
    pub pairing: f64,
    /// The first particle's distance to its mirror image across x = 0, for a line that ends
    /// there; none for a line that crosses mid-span (a full model).
    pub mirror_gap: Option<f64>,
}

/// Two particles are on the same line when their initial y and z differ by less than this many
/// lattice spacings (the rows of a bar's section are `dx` apart).
const SAME_ROW: f64 = 0.25;

/// A line being gathered: its initial y and z, and its members as (initial x, particle).
type Row = (f64, f64, Vec<(f64, usize)>);

/// The main-bar lines of `frame`, ordered by initial z, then y. Lines of fewer than two
/// particles have no spacing and are left out. Refused: a frame without two columns of beam
/// particles (no lattice spacing).
pub fn bar_lines(frame: &Frame) -> std::result::Result<Vec<BarLine>, String> {
    let dx = crate::sections::lattice_spacing(frame)
        .ok_or("the frame has fewer than two columns of beam particles along x")?;
    let mut rows: Vec<Row> = Vec::new();
    for p in (0..frame.len()).filter(|&p| frame.tag[p] == Tag::MainBar as u8) {
        let x0 = frame.initial_position(p);
        let near =
            |r: &Row| (r.0 - x0[1]).abs() < SAME_ROW * dx && (r.1 - x0[2]).abs() < SAME_ROW * dx;
        match rows.iter_mut().find(|r| near(r)) {
            Some(r) => r.2.push((x0[0], p)),
            None => rows.push((x0[1], x0[2], vec![(x0[0], p)])),
        }
    }
    rows.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.total_cmp(&b.0)));
    let mut out = Vec::with_capacity(rows.len());
    for (_, _, mut members) in rows {
        if members.len() < 2 {
            continue;
        }
        members.sort_by(|a, b| a.0.total_cmp(&b.0));
        // Beam axes put mid-span at x = 0 (METHOD.md 0), so a line whose first particle starts
        // within a spacing of it, on its positive side, was cut there by the half model's plane.
        let (x_first, first) = members[0];
        let mirror_gap =
            (x_first >= 0.0 && x_first < dx).then(|| 2.0 * frame.position[first][0].abs() / dx);
        let spacings: Vec<f64> = mirror_gap
            .into_iter()
            .chain(members.windows(2).map(|w| {
                let (a, b) = (frame.position[w[0].1], frame.position[w[1].1]);
                let d2: f64 = (0..3).map(|k| (b[k] - a[k]).powi(2)).sum();
                d2.sqrt() / dx
            }))
            .collect();
        let n = members.len() as f64;
        let mean = |k: usize| {
            members
                .iter()
                .map(|&(_, p)| frame.initial_position(p)[k])
                .sum::<f64>()
                / n
        };
        out.push(BarLine {
            time: frame.time,
            y: mean(1),
            z: mean(2),
            particles: members.len(),
            min_spacing: spacings.iter().copied().fold(f64::INFINITY, f64::min),
            max_spacing: spacings.iter().copied().fold(0.0, f64::max),
            pairing: spacings
                .windows(2)
                .map(|w| (w[1] - w[0]).abs())
                .fold(0.0, f64::max),
            mirror_gap,
        });
    }
    Ok(out)
}

pub const CSV_HEADER: &str =
    "time_s,y_m,z_m,particles,min_spacing_dx,max_spacing_dx,pairing_dx,mirror_gap_dx";

/// The CSV of `rows`, one line per bar line and frame; `mirror_gap_dx` is empty for a line that
/// does not end at a mirror plane.
pub fn to_csv(rows: &[BarLine]) -> String {
    let mut out = format!("{CSV_HEADER}\n");
    for r in rows {
        let mirror = r.mirror_gap.map_or(String::new(), |g| g.to_string());
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{mirror}",
            r.time, r.y, r.z, r.particles, r.min_spacing, r.max_spacing, r.pairing
        );
    }
    out
}

/// The bar lines of a whole run: every selected frame, in frame order.
pub fn run_bars(
    run: &crate::rundir::RunDir,
    frames: &crate::pipeline::FrameSelection,
) -> Result<Vec<BarLine>> {
    let mut rows = Vec::new();
    for i in crate::pipeline::selected_frames(run, frames)? {
        let frame = crate::rundir::read_frame(&run.frames[i])?;
        rows.extend(bar_lines(&frame).map_err(|what| PostError::input(&run.frames[i], what))?);
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Ten columns of concrete at `dx` = 0.01 m, and two bar lines: at z = 0.02 one paired up
    /// (spacings 0.9, 1.1, 0.9, ... dx) and at z = 0.03 one stretched uniformly by 1 %, both
    /// carried down 5 mm (the displacement keeps their initial positions on the lattice).
    fn frame() -> Frame {
        let (n, dx, w) = (10, 0.01, 0.005);
        let mut f = crate::cracks::tests::frame_with(&[], &[]);
        let mut push = |x: [f64; 3], x0: [f64; 3], tag: Tag| {
            f.position.push(x);
            f.displacement.push([0, 1, 2].map(|k| x[k] - x0[k]));
            f.tag.push(tag as u8);
        };
        for i in 0..n {
            let x0 = (i as f64 + 0.5) * dx;
            push([x0, 0.0, -w], [x0, 0.0, 0.0], Tag::Concrete);
            let paired = x0 + if i % 2 == 1 { -0.1 * dx } else { 0.0 };
            push([paired, 0.0, 0.02 - w], [x0, 0.0, 0.02], Tag::MainBar);
            push([1.01 * x0, 0.0, 0.03 - w], [x0, 0.0, 0.03], Tag::MainBar);
        }
        f.time = 0.004;
        f
    }

    #[test]
    fn a_paired_bar_reads_short_long_and_a_stretched_one_even() {
        let lines = bar_lines(&frame()).unwrap();
        assert_eq!(lines.len(), 2);
        let (paired, even) = (lines[0], lines[1]);
        assert!((paired.z - 0.02).abs() < 1e-15 && (even.z - 0.03).abs() < 1e-15);
        assert_eq!((paired.particles, even.particles), (10, 10));
        assert!((paired.min_spacing - 0.9).abs() < 1e-12, "{paired:?}");
        assert!((paired.max_spacing - 1.1).abs() < 1e-12, "{paired:?}");
        assert!((paired.pairing - 0.2).abs() < 1e-12, "{paired:?}");
        assert!((even.min_spacing - 1.01).abs() < 1e-12, "{even:?}");
        assert!((even.max_spacing - 1.01).abs() < 1e-12, "{even:?}");
        assert!(even.pairing < 1e-12, "{even:?}");
        assert_eq!(paired.time, 0.004);
    }

    /// A half model's bar line (starting at dx / 2 from the mid-span plane) whose first particle
    /// has moved 0.6 dx away from the plane with its neighbours spaced evenly: the gap is the
    /// one to the mirror ghost, 2.2 dx; the same line shifted to cross x = 0 (a full model)
    /// has no mirror and reads its real spacings only.
    #[test]
    fn a_bar_parting_at_the_mirror_plane_reads_its_gap_to_the_ghost() {
        let dx = 0.01;
        let line = |x0_first: f64, shift: f64| {
            let mut f = frame();
            f.position.clear();
            f.displacement.clear();
            f.tag.clear();
            for i in 0..10 {
                let x0 = x0_first + i as f64 * dx;
                // Concrete below the bar on the same columns keeps the lattice spacing readable.
                f.position.push([x0, 0.0, 0.0]);
                f.displacement.push([0.0; 3]);
                f.tag.push(Tag::Concrete as u8);
                f.position.push([x0 + shift, 0.0, 0.02]);
                f.displacement.push([shift, 0.0, 0.0]);
                f.tag.push(Tag::MainBar as u8);
            }
            bar_lines(&f).unwrap()[0]
        };
        let half = line(0.5 * dx, 0.6 * dx);
        let gap = half.mirror_gap.unwrap();
        assert!((gap - 2.2).abs() < 1e-12, "{half:?}");
        assert!((half.max_spacing - 2.2).abs() < 1e-12, "{half:?}");
        assert!((half.min_spacing - 1.0).abs() < 1e-12, "{half:?}");
        assert!((half.pairing - 1.2).abs() < 1e-12, "{half:?}");
        let full = line(-4.5 * dx, 0.6 * dx);
        assert_eq!(full.mirror_gap, None);
        assert!((full.max_spacing - 1.0).abs() < 1e-12, "{full:?}");
        assert!(full.pairing < 1e-12, "{full:?}");
        let csv = to_csv(&[half, full]);
        let rows: Vec<&str> = csv.lines().collect();
        assert!(rows[1].ends_with(&format!(",{gap}")), "{csv}");
        assert!(rows[2].ends_with(','), "{csv}");
    }

    #[test]
    fn the_csv_has_a_row_per_line() {
        let csv = to_csv(&bar_lines(&frame()).unwrap());
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], CSV_HEADER);
        assert_eq!(lines.len(), 3);
        assert_eq!(lines[1].split(',').count(), CSV_HEADER.split(',').count());
    }
}
