//! Frames as VTK files for ParaView and pyvista: one `RUN/vtk/frame_NNNN.vtu` per frame (through
//! the shared point-cloud writer, zlib-compressed) and a `RUN/vtk/series.pvd` collection that
//! gives each file its time.

use crate::cracks::{largest_principal_strains, Levels};
use crate::error::{PostError, Result};
use rcsph_exchange::frame::flag;
use rcsph_exchange::vtu::{Compression, PointCloud};
use rcsph_exchange::Frame;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The point arrays of a frame VTU, in the order they are written.
pub const ARRAY_NAMES: [&str; 15] = [
    "velocity",
    "displacement",
    "stress",
    "strain",
    "max_principal_strain",
    "damage_tension",
    "damage_compression",
    "plastic_strain",
    "crack_level",
    "cracked",
    "crushed",
    "eroded",
    "material",
    "tag",
    "density",
];

/// `frame_0042.vtu`.
pub fn frame_file_name(index: usize) -> String {
    format!("frame_{index:04}.vtu")
}

pub fn frame_vtu_path(vtk_dir: &Path, index: usize) -> PathBuf {
    vtk_dir.join(frame_file_name(index))
}

/// Every per-particle quantity of `frame`, plus the derived largest principal strain and crack
/// level (which, unlike the crack maps, is given to every particle, steel included).
pub fn frame_cloud(frame: &Frame, levels: &Levels) -> PointCloud {
    let principal = largest_principal_strains(frame);
    let crack_level = principal
        .iter()
        .map(|&e| levels.level_of(e) as i32)
        .collect();
    let bit = |b: u8| {
        frame
            .flags
            .iter()
            .map(|&f| i32::from(f & b != 0))
            .collect::<Vec<i32>>()
    };
    let mut pc = PointCloud::new(&frame.position);
    pc.vectors(ARRAY_NAMES[0], &frame.velocity)
        .vectors(ARRAY_NAMES[1], &frame.displacement)
        .tensors(ARRAY_NAMES[2], &frame.stress)
        .tensors(ARRAY_NAMES[3], &frame.strain)
        .scalars(ARRAY_NAMES[4], principal)
        .scalars(ARRAY_NAMES[5], frame.damage_tension.clone())
        .scalars(ARRAY_NAMES[6], frame.damage_compression.clone())
        .scalars(ARRAY_NAMES[7], frame.plastic_strain.clone())
        .ints(ARRAY_NAMES[8], crack_level)
        .ints(ARRAY_NAMES[9], bit(flag::CRACKED))
        .ints(ARRAY_NAMES[10], bit(flag::CRUSHED))
        .ints(ARRAY_NAMES[11], bit(flag::ERODED))
        .ints(
            ARRAY_NAMES[12],
            frame.material.iter().map(|&m| m as i32).collect(),
        )
        .ints(
            ARRAY_NAMES[13],
            frame.tag.iter().map(|&t| t as i32).collect(),
        )
        .scalars(ARRAY_NAMES[14], frame.density.clone());
    pc
}

/// Writes `frame` (number `index`) as `vtk_dir/frame_NNNN.vtu`.
pub fn write_frame(
    frame: &Frame,
    index: usize,
    levels: &Levels,
    vtk_dir: &Path,
) -> Result<PathBuf> {
    let path = frame_vtu_path(vtk_dir, index);
    frame_cloud(frame, levels)
        .write(&path, Compression::Zlib(6))
        .map_err(PostError::Output)?;
    Ok(path)
}

/// The text of a ParaView collection listing `(time, file name)` pairs. Times are written with
/// Rust's shortest round-trip formatting, so a reader gets the frame's `f64` time back exactly.
pub fn pvd_text(entries: &[(f64, String)]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (time, file) in entries {
        let _ = writeln!(
            s,
            "    <DataSet timestep=\"{time:?}\" group=\"\" part=\"0\" file=\"{}\"/>",
            xml_escape(file)
        );
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    s
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Writes `vtk_dir/series.pvd` for the frames `(index, time)` already converted.
pub fn write_series(vtk_dir: &Path, frames: &[(usize, f64)]) -> Result<PathBuf> {
    let path = vtk_dir.join("series.pvd");
    let entries: Vec<(f64, String)> = frames
        .iter()
        .map(|&(i, t)| (t, frame_file_name(i)))
        .collect();
    rcsph_exchange::codec::write_atomic(&path, pvd_text(&entries).as_bytes())
        .map_err(|e| PostError::output(&path, e))?;
    Ok(path)
}

/// Writes `vtk_dir/materials.csv`: the names that the `material` array indexes (VTU point
/// arrays are numeric, so the names travel beside them).
pub fn write_material_names(vtk_dir: &Path, names: &[String]) -> Result<()> {
    let path = vtk_dir.join("materials.csv");
    let mut s = String::from("material,name\n");
    for (i, n) in names.iter().enumerate() {
        let _ = writeln!(s, "{i},{}", crate::history::csv_field(n));
    }
    rcsph_exchange::codec::write_atomic(&path, s.as_bytes())
        .map_err(|e| PostError::output(&path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pvd_times_round_trip() {
        let t = [0.0, 0.002, 1.0 / 3.0, 6e-2];
        let entries: Vec<(f64, String)> = t
            .iter()
            .enumerate()
            .map(|(i, &t)| (t, frame_file_name(i)))
            .collect();
        let text = pvd_text(&entries);
        let back: Vec<f64> = text
            .split("timestep=\"")
            .skip(1)
            .map(|s| s.split('"').next().unwrap().parse().unwrap())
            .collect();
        assert_eq!(back, t);
        assert!(text.contains("file=\"frame_0002.vtu\""));
    }
}
