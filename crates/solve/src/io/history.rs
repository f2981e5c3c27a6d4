//! `history.csv`: one row per `output.history_every` seconds of simulated time.
//!
//! Numbers are written with Rust's shortest round-trip formatting (`{:e}`), so the file holds the
//! exact values and two runs can be compared byte for byte. Signs: `impactor_pos_m` is the height
//! of the impactor's lowest point and `impactor_vel_mps` its vertical velocity (both z up);
//! `impact_force_n` is the force of the particles on the impactor, upward positive (with no
//! rigid impactor and `model.body_interaction = "contact"`, the downward contact force of the
//! other bodies on the beam: the same force for an impactor made of particles);
//! `support_force_n` the vertical reaction of the supports on the particles, upward positive;
//! `midspan_disp_m` is positive downward (METHOD.md section 8), the mean over the soffit's
//! particles within dx of mid-span; `support_line_disp_m` is the same mean over the soffit
//! within dx of each support's x, and `relative_disp_m` the first less the second: the
//! deflection relative to the support line, which is the beam's bending deflection (and its
//! residual) also after it has lifted off its rollers (`uplift = "free"`). With symmetry planes, forces,
//! energies and momenta are those of the modelled part. `artificial_stress_j` is the work the
//! artificial stress has done on the particles; `internal_j` books it as stored energy (less
//! it), so `energy_error` cannot show it; a large value is energy that a numerical term, not the
//! load or the materials, put in or took out (the solver warns beyond 5 % of the input,
//! `io::summary`).

use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::Path;

pub const HEADER: &str =
    "step,time_s,dt_s,midspan_disp_m,impactor_pos_m,impactor_vel_mps,impact_force_n,\
support_force_n,kinetic_j,internal_j,dissipated_j,contact_j,energy_error,input_j,viscous_j,\
material_dissipation_j,momentum_x,momentum_y,momentum_z,impactor_momentum_z,cracked,crushed,eroded,artificial_stress_j,\
support_line_disp_m,relative_disp_m";

/// One row of the history.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Row {
    pub step: u64,
    pub time: f64,
    pub dt: f64,
    pub midspan_disp: f64,
    pub impactor_pos: f64,
    pub impactor_vel: f64,
    pub impact_force: f64,
    pub support_force: f64,
    pub kinetic: f64,
    pub internal: f64,
    pub dissipated: f64,
    pub contact: f64,
    pub energy_error: f64,
    pub input: f64,
    pub viscous: f64,
    pub material_dissipation: f64,
    pub momentum: [f64; 3],
    pub impactor_momentum_z: f64,
    pub cracked: usize,
    pub crushed: usize,
    pub eroded: usize,
    /// Work the artificial stress has done on the particles since t = 0, J.
    pub artificial_stress: f64,
    /// Deflection of the soffit over the supports (positive downward); the file's
    /// `relative_disp_m` is `midspan_disp` less it.
    pub support_line_disp: f64,
}

pub struct History {
    out: BufWriter<File>,
    /// How many of `HEADER`'s columns each row gets: all of them, or those of an older
    /// version's file that a restart continues (columns are only ever appended).
    columns: usize,
    /// The row being written, kept so that writing a row allocates nothing.
    line: String,
}

impl History {
    /// A fresh history file with its header.
    pub fn create(path: &Path) -> std::io::Result<History> {
        Self::create_with(path, HEADER)
    }

    fn create_with(path: &Path, header: &str) -> std::io::Result<History> {
        let mut out = BufWriter::new(File::create(path)?);
        writeln!(out, "{header}")?;
        Ok(History {
            out,
            columns: header.split(',').count(),
            line: String::new(),
        })
    }

    /// Continues `path` after a restart from `step`: rows past `step` (written after the
    /// checkpoint by the interrupted run) are dropped. A file of an older version, whose header
    /// is the start of this one's, goes on with its own columns (the returned note says which
    /// are left out; `summary.json` has the totals). A missing file starts afresh; so does one
    /// with other columns, which is first kept beside it as `history.csv.before-step-N` rather
    /// than lost, and the note says so.
    pub fn resume(path: &Path, step: u64) -> std::io::Result<(History, Option<String>)> {
        if !path.exists() {
            return Ok((Self::create(path)?, None));
        }
        let mut lines = BufReader::new(File::open(path)?).lines();
        let header = lines.next().transpose()?.unwrap_or_default();
        let older = header.len() < HEADER.len()
            && HEADER.starts_with(header.as_str())
            && HEADER.as_bytes()[header.len()] == b',';
        if header != HEADER && !older {
            let mut aside = path.as_os_str().to_owned();
            aside.push(format!(".before-step-{step}"));
            std::fs::rename(path, &aside)?;
            let note = format!(
                "{} has other columns than this version writes; kept it as {} and started a new \
                 history at step {step}",
                path.display(),
                Path::new(&aside).display()
            );
            return Ok((Self::create(path)?, Some(note)));
        }
        let mut keep = Vec::new();
        for line in lines {
            let line = line?;
            match line.split(',').next().and_then(|s| s.parse::<u64>().ok()) {
                Some(s) if s <= step => keep.push(line),
                _ => break,
            }
        }
        let note = older.then(|| {
            format!(
                "{} was written by an older version; it goes on without the columns {}",
                path.display(),
                &HEADER[header.len() + 1..]
            )
        });
        let mut h = Self::create_with(path, &header)?;
        for l in keep {
            writeln!(h.out, "{l}")?;
        }
        Ok((h, note))
    }

    pub fn write(&mut self, r: &Row) -> std::io::Result<()> {
        use std::fmt::Write as _;
        self.line.clear();
        let _ = write!(
            self.line,
            "{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{},{},{},{:e},{:e},{:e}",
            r.step,
            r.time,
            r.dt,
            r.midspan_disp,
            r.impactor_pos,
            r.impactor_vel,
            r.impact_force,
            r.support_force,
            r.kinetic,
            r.internal,
            r.dissipated,
            r.contact,
            r.energy_error,
            r.input,
            r.viscous,
            r.material_dissipation,
            r.momentum[0],
            r.momentum[1],
            r.momentum[2],
            r.impactor_momentum_z,
            r.cracked,
            r.crushed,
            r.eroded,
            r.artificial_stress,
            r.support_line_disp,
            r.midspan_disp - r.support_line_disp
        );
        // The row cut to the file's columns.
        let line = &self.line;
        let cut = line
            .match_indices(',')
            .nth(self.columns.saturating_sub(1))
            .map_or(line.len(), |(i, _)| i);
        writeln!(self.out, "{}", &line[..cut])
    }

    pub fn flush(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}

/// Reads a history file into its header names and numeric rows (for tests and tools).
pub fn read(path: &Path) -> std::io::Result<(Vec<String>, Vec<Vec<f64>>)> {
    let text = std::fs::read_to_string(path)?;
    let mut lines = text.lines();
    let names = lines
        .next()
        .unwrap_or_default()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    Ok((names, rows))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(path: &Path) -> Vec<String> {
        std::fs::read_to_string(path)
            .unwrap()
            .lines()
            .map(str::to_string)
            .collect()
    }

    #[test]
    fn resume_keeps_rows_to_the_step_and_an_older_versions_columns() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("history.csv");
        let mut h = History::create(&path).unwrap();
        for step in [0, 10, 20] {
            h.write(&Row {
                step,
                time: step as f64 * 1e-6,
                artificial_stress: 0.5,
                support_line_disp: 0.25,
                ..Default::default()
            })
            .unwrap();
        }
        h.flush().unwrap();
        drop(h);
        let (mut h, note) = History::resume(&path, 10).unwrap();
        assert!(note.is_none());
        h.flush().unwrap();
        let kept = rows(&path);
        assert_eq!(kept.len(), 3, "{kept:?}");
        assert!(
            kept[2].starts_with("10,") && kept[2].ends_with(",5e-1,2.5e-1,-2.5e-1"),
            "{kept:?}"
        );

        // An older version's file (one column fewer) goes on in its own columns.
        let older = HEADER.trim_end_matches(",relative_disp_m");
        let cut = |l: &str| l.trim_end_matches(",-2.5e-1").to_string();
        let old: Vec<String> = [older.to_string(), cut(&kept[1]), cut(&kept[2])].to_vec();
        std::fs::write(&path, old.join("\n") + "\n").unwrap();
        let (mut h, note) = History::resume(&path, 10).unwrap();
        assert!(
            note.unwrap()
                .ends_with("without the columns relative_disp_m"),
            "the note names what is left out"
        );
        h.write(&Row {
            step: 11,
            artificial_stress: 0.5,
            support_line_disp: 0.25,
            ..Default::default()
        })
        .unwrap();
        h.flush().unwrap();
        let now = rows(&path);
        assert_eq!(now[..3], old[..]);
        assert_eq!(
            now[3].split(',').count(),
            older.split(',').count(),
            "{now:?}"
        );
        assert!(
            now[3].starts_with("11,") && now[3].ends_with(",5e-1,2.5e-1"),
            "{now:?}"
        );

        // A file of other columns is not thrown away.
        let other = "step,time_s,something_else\n0,0e0,1\n";
        std::fs::write(&path, other).unwrap();
        let (mut h, note) = History::resume(&path, 10).unwrap();
        h.flush().unwrap();
        let aside = dir.path().join("history.csv.before-step-10");
        assert!(note.unwrap().contains("history.csv.before-step-10"));
        assert_eq!(std::fs::read_to_string(&aside).unwrap(), other);
        assert_eq!(rows(&path), vec![HEADER.to_string()]);
    }
}
