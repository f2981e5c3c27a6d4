//! Section forces along a beam: the axial force and bending moment that the particles' stresses
//! carry across cross-sections `x = const` of the undeformed beam, split into main bars and
//! concrete (what LS-DYNA's `*DATABASE_CROSS_SECTION` writes to SECFORC).
//!
//! A section at `x` is the lattice column of beam particles (concrete, main bars, links) whose
//! initial `x` is nearest to it; each particle stands for the area `dx^2` of its column, `dx`
//! being the lattice spacing, read off the initial positions (the smallest gap between columns).
//! Then `N = sum sigma_xx dx^2` and the sagging moment `M = -sum sigma_xx dx^2 (z - z_c)` about
//! the column's current mean height `z_c`: positive when the soffit is in tension. Both are the
//! force and moment of `sigma_xx` on a plane normal to x, so they hold while the section turns
//! by a few degrees at most (cos 5 deg = 0.996), which covers a beam's deflection up to a span/20.
//!
//! Why: a beam that loses its resistance does so in its sections. The split says which part
//! gave way: the bars' force (`bar_force_n`), the concrete's compression and tension, and the
//! heights of the bar force and of the concrete compression, whose distance is the lever arm of
//! the section's plastic moment.

use crate::error::{PostError, Result};
use rcsph_exchange::{Frame, Tag};
use std::fmt::Write as _;

/// One section of one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    pub time: f64,
    /// The column's initial x (m).
    pub x: f64,
    pub particles: usize,
    /// `sum sigma_xx dx^2` (N), tension positive.
    pub axial: f64,
    /// Sagging moment about the column's mean height (N m).
    pub moment: f64,
    /// The main bars' share of `axial`.
    pub bar_force: f64,
    /// Its tensile part: the sum over the bars that pull. With the top bars in compression and
    /// the bottom ones in tension the net `bar_force` can be near zero while the bottom bars
    /// carry the section's tension; this is that tension.
    pub bar_tension: f64,
    /// The compressive (negative) and tensile parts of the rest of the column.
    pub concrete_compression: f64,
    pub concrete_tension: f64,
    /// The same two of the lower half of the column (initial z below the middle of its initial
    /// depth): compression there beside a bar in tension is concrete that the bar's pull does
    /// not crack, the sign of a cell that does not let its bar go.
    pub lower_compression: f64,
    pub lower_tension: f64,
    /// Heights (current z, m) of the bars' tension and of the concrete compression: each force's
    /// centroid, `None` where that force is zero. (Not the centroid of the net bar force: with
    /// bars of both signs that can lie outside the section.)
    pub bar_tension_z: Option<f64>,
    pub compression_z: Option<f64>,
}

/// The lattice spacing of the beam particles: the smallest gap between their columns.
pub fn lattice_spacing(frame: &Frame) -> Option<f64> {
    spacing(&columns(frame))
}

fn spacing(columns: &[f64]) -> Option<f64> {
    columns.windows(2).map(|w| w[1] - w[0]).reduce(f64::min)
}

fn is_beam(tag: u8) -> bool {
    matches!(
        Tag::from_u8(tag),
        Some(Tag::Concrete | Tag::MainBar | Tag::Stirrup)
    )
}

fn initial_x(frame: &Frame, p: usize) -> f64 {
    frame.initial_position(p)[0]
}

/// The distinct initial x of the beam particles (their lattice columns), increasing.
fn columns(frame: &Frame) -> Vec<f64> {
    let mut xs: Vec<f64> = (0..frame.len())
        .filter(|&p| is_beam(frame.tag[p]))
        .map(|p| initial_x(frame, p))
        .collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    xs
}

/// The sections of `frame` nearest to each of `stations` (initial x, m). A station more than one
/// spacing outside the beam's columns is refused with the range that is valid.
pub fn sections(frame: &Frame, stations: &[f64]) -> std::result::Result<Vec<Section>, String> {
    let cols = columns(frame);
    let dx =
        spacing(&cols).ok_or("the frame has fewer than two columns of beam particles along x")?;
    let (first, last) = (cols[0], cols[cols.len() - 1]);
    let mut out = Vec::with_capacity(stations.len());
    for &s in stations {
        if !(first - dx..=last + dx).contains(&s) {
            return Err(format!(
                "section at x = {s} m is outside the beam's particle columns (x from {first} to \
                 {last} m)"
            ));
        }
        // The nearest column, the lower one on a tie.
        let col = cols
            .iter()
            .copied()
            .min_by(|a, b| (a - s).abs().total_cmp(&(b - s).abs()))
            .expect("at least two columns");
        out.push(section_at(frame, col, dx));
    }
    Ok(out)
}

fn section_at(frame: &Frame, col: f64, dx: f64) -> Section {
    let a = dx * dx;
    let members: Vec<usize> = (0..frame.len())
        .filter(|&p| is_beam(frame.tag[p]) && (initial_x(frame, p) - col).abs() < 0.5 * dx)
        .collect();
    let z = |p: usize| frame.position[p][2];
    let z_c = members.iter().map(|&p| z(p)).sum::<f64>() / members.len() as f64;
    let mut s = Section {
        time: frame.time,
        x: col,
        particles: members.len(),
        axial: 0.0,
        moment: 0.0,
        bar_force: 0.0,
        bar_tension: 0.0,
        concrete_compression: 0.0,
        concrete_tension: 0.0,
        lower_compression: 0.0,
        lower_tension: 0.0,
        bar_tension_z: None,
        compression_z: None,
    };
    let z0 = |p: usize| frame.initial_position(p)[2];
    let (lo, hi) = members
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &p| {
            (lo.min(z0(p)), hi.max(z0(p)))
        });
    let middle = 0.5 * (lo + hi);
    let (mut bar_fz, mut comp_fz) = (0.0, 0.0);
    for &p in &members {
        let lower = z0(p) < middle;
        let f = frame.stress[p][0] * a;
        s.axial += f;
        s.moment -= f * (z(p) - z_c);
        if frame.tag[p] == Tag::MainBar as u8 {
            s.bar_force += f;
            if f > 0.0 {
                s.bar_tension += f;
                bar_fz += f * z(p);
            }
        } else if f < 0.0 {
            s.concrete_compression += f;
            comp_fz += f * z(p);
            if lower {
                s.lower_compression += f;
            }
        } else {
            s.concrete_tension += f;
            if lower {
                s.lower_tension += f;
            }
        }
    }
    s.bar_tension_z = (s.bar_tension != 0.0).then(|| bar_fz / s.bar_tension);
    s.compression_z = (s.concrete_compression != 0.0).then(|| comp_fz / s.concrete_compression);
    s
}

pub const CSV_HEADER: &str = "time_s,x_m,particles,axial_n,moment_nm,bar_force_n,\
bar_tension_n,concrete_compression_n,concrete_tension_n,bar_tension_z_m,compression_z_m,\
lower_compression_n,lower_tension_n";

/// The CSV of `rows`, one line per section (an undefined height is an empty field).
pub fn to_csv(rows: &[Section]) -> String {
    let mut out = format!("{CSV_HEADER}\n");
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    for r in rows {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.time,
            r.x,
            r.particles,
            r.axial,
            r.moment,
            r.bar_force,
            r.bar_tension,
            r.concrete_compression,
            r.concrete_tension,
            opt(r.bar_tension_z),
            opt(r.compression_z),
            r.lower_compression,
            r.lower_tension
        );
    }
    out
}

/// The stations of `--at x1,x2,...` (m), one clap value.
#[derive(Debug, Clone, PartialEq)]
pub struct Stations(pub Vec<f64>);

impl Stations {
    pub fn parse(s: &str) -> std::result::Result<Stations, String> {
        parse_stations(s).map(Stations)
    }
}

/// Parses `--at x1,x2,...` (m).
pub fn parse_stations(s: &str) -> std::result::Result<Vec<f64>, String> {
    s.split(',')
        .map(|p| match p.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(format!(
                "`{}` is not a position in metres; --at takes x1,x2,...",
                p.trim()
            )),
        })
        .collect()
}

/// Sections of a whole run: every selected frame at every station, in frame order.
pub fn run_sections(
    run: &crate::rundir::RunDir,
    frames: &crate::pipeline::FrameSelection,
    stations: &[f64],
) -> Result<Vec<Section>> {
    let mut rows = Vec::new();
    for i in crate::pipeline::selected_frames(run, frames)? {
        let frame = crate::rundir::read_frame(&run.frames[i])?;
        rows.extend(
            sections(&frame, stations).map_err(|what| PostError::input(&run.frames[i], what))?,
        );
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A lattice column beam, `nx` columns of `ny x nz` particles of spacing `dx`, bent by a
    /// known field: `sigma_xx = n0 - k (z - z_mid)` in the concrete and `fb` in the bars (the
    /// middle row, second layer), displaced down by `w` everywhere.
    fn beam(k: f64, n0: f64, fb: f64, w: f64) -> (Frame, f64) {
        let (nx, ny, nz, dx) = (4, 3, 10, 0.01);
        let n = nx * ny * nz;
        let mut f = crate::cracks::tests::frame_with(&vec![[0.0; 6]; n], &vec![0; n]);
        f.displacement = vec![[0.0, 0.0, -w]; n];
        f.position.clear();
        f.stress.clear();
        f.tag.clear();
        let z_mid = 0.5 * nz as f64 * dx;
        for kz in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    let (x, z) = ((i as f64 + 0.5) * dx, (kz as f64 + 0.5) * dx);
                    f.position.push([x, (j as f64 - 1.0) * dx, z - w]);
                    let bar = j == 1 && kz == 1;
                    f.tag
                        .push(if bar { Tag::MainBar } else { Tag::Concrete } as u8);
                    let sxx = if bar { fb } else { n0 - k * (z - z_mid) };
                    f.stress.push([sxx, 0.0, 0.0, 0.0, 0.0, 0.0]);
                }
            }
        }
        (f, z_mid)
    }

    #[test]
    fn a_linear_stress_gives_its_moment_and_the_bars_their_force() {
        // n0 puts the neutral axis below the middle: the lower half has both signs.
        let (k, n0, fb, w) = (2e9, -3e7, 300e6, 0.05);
        let (f, z_mid) = beam(k, n0, fb, w);
        assert!((lattice_spacing(&f).unwrap() - 0.01).abs() < 1e-15);
        let s = sections(&f, &[0.0, 0.016, 0.04]).unwrap();
        assert_eq!(
            s.iter().map(|s| s.x).collect::<Vec<_>>(),
            [0.005, 0.015, 0.035]
        );
        let a = 1e-4;
        // The column: 3 x 10 particles, one of them a bar at z = 0.015.
        let zs: Vec<f64> = (0..10).map(|k| (k as f64 + 0.5) * 0.01).collect();
        let mut want_m = 0.0;
        let mut want_n = fb * a;
        let (mut comp, mut tens, mut lower) = (0.0, 0.0, [0.0; 2]);
        for (kz, &z) in zs.iter().enumerate() {
            for j in 0..3 {
                let sxx = if j == 1 && kz == 1 {
                    fb
                } else {
                    n0 - k * (z - z_mid)
                };
                // The mean height of the column is z_mid (shifted by -w, as every z).
                want_m -= sxx * a * (z - z_mid);
                if !(j == 1 && kz == 1) {
                    want_n += sxx * a;
                    if sxx < 0.0 {
                        comp += sxx * a;
                    } else {
                        tens += sxx * a;
                    }
                    // The lower half: the five rows below z_mid.
                    if kz < 5 {
                        lower[(sxx >= 0.0) as usize] += sxx * a;
                    }
                }
            }
        }
        assert!(lower[0] < 0.0 && lower[1] > 0.0, "{lower:?}");
        for r in &s {
            assert_eq!(r.particles, 30);
            assert!((r.axial - want_n).abs() < 1e-9 * want_n.abs(), "{r:?}");
            assert!((r.moment - want_m).abs() < 1e-9 * want_m.abs(), "{r:?}");
            assert!((r.bar_force - fb * a).abs() < 1e-6, "{r:?}");
            assert!((r.concrete_compression - comp).abs() < 1e-6 * comp.abs());
            assert!((r.concrete_tension - tens).abs() < 1e-6 * tens.abs());
            assert!(
                (r.lower_compression - lower[0]).abs() < 1e-6 * comp.abs(),
                "{r:?}"
            );
            assert!(
                (r.lower_tension - lower[1]).abs() < 1e-6 * tens.abs(),
                "{r:?}"
            );
            assert_eq!(r.bar_tension, r.bar_force);
            assert!((r.bar_tension_z.unwrap() - (0.015 - w)).abs() < 1e-12);
        }
        // Bending alone (k > 0: the top in compression, the soffit in tension) is a sagging
        // moment k I, I = sum a (z - z_mid)^2 over the 30 particles (the bar's share aside).
        let (f, _) = beam(k, 0.0, 0.0, 0.0);
        let r = sections(&f, &[0.0]).unwrap()[0];
        let i: f64 = zs
            .iter()
            .map(|z| 3.0 * a * (z - z_mid).powi(2))
            .sum::<f64>()
            - a * (0.015 - z_mid).powi(2);
        assert!(
            (r.moment - k * i).abs() < 1e-9 * k * i,
            "{} vs {}",
            r.moment,
            k * i
        );
        // Its axial force is minus that of the concrete missing at the bar, -k a (z_mid - z_bar).
        let n_missing = -k * a * (z_mid - 0.015);
        assert!(r.moment > 0.0 && (r.axial - n_missing).abs() < 1e-9 * n_missing.abs());
        assert!(r.bar_tension_z.is_none());
    }

    #[test]
    fn the_bars_tension_and_its_height_leave_out_the_bars_in_compression() {
        // Bending: the bottom bar (z = 15 mm) pulls with fb; a top particle (z = 85 mm) made a
        // bar keeps the bending stress, a compression. The net force nearly cancels, and its
        // centroid would lie far outside the 100 mm section; the tension's is the bottom bar.
        let (k, fb, w) = (2e9, 69e6, 0.0);
        let (mut f, z_mid) = beam(k, 0.0, fb, w);
        let top = (0..f.len())
            .find(|&p| {
                f.position[p][0] < 0.01
                    && f.position[p][1].abs() < 1e-12
                    && (f.position[p][2] - 0.085).abs() < 1e-12
            })
            .unwrap();
        f.tag[top] = Tag::MainBar as u8;
        let s_top = -k * (0.085 - z_mid);
        assert_eq!(f.stress[top][0], s_top);
        let r = sections(&f, &[0.005]).unwrap()[0];
        let a = 1e-4;
        assert!((r.bar_force - (fb + s_top) * a).abs() < 1e-9, "{r:?}");
        assert!((r.bar_tension - fb * a).abs() < 1e-9, "{r:?}");
        assert!((r.bar_tension_z.unwrap() - 0.015).abs() < 1e-12, "{r:?}");
        let net_z = (fb * 0.015 + s_top * 0.085) / (fb + s_top);
        assert!(!(0.0..=0.1).contains(&net_z), "{net_z}");
    }

    #[test]
    fn stations_outside_the_beam_are_refused_with_the_valid_range() {
        let (f, _) = beam(1e9, 0.0, 0.0, 0.0);
        let e = sections(&f, &[0.2]).unwrap_err();
        assert!(e.contains("x = 0.2") && e.contains("0.005 to 0.035"), "{e}");
        assert!(parse_stations("0.1,abc").unwrap_err().contains("`abc`"));
        assert_eq!(parse_stations("0.1, 0.3").unwrap(), [0.1, 0.3]);
    }
}
