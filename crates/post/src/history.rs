//! Reading `RUN/history.csv`, the solver's time series, by column name.
//!
//! The solver may add columns after the fixed ones, so nothing here depends on a column's
//! position: a [`History`] keeps every numeric column under its header name, and the quantities
//! post needs are looked up (and checked for) by name when the file is read.

use crate::error::{PostError, Result};
use std::path::{Path, PathBuf};

/// Column names post reads (a subset of what the solver writes).
pub mod col {
    pub const TIME: &str = "time_s";
    pub const MIDSPAN: &str = "midspan_disp_m";
    pub const IMPACT_FORCE: &str = "impact_force_n";
    pub const SUPPORT_FORCE: &str = "support_force_n";
    pub const KINETIC: &str = "kinetic_j";
    pub const INTERNAL: &str = "internal_j";
    pub const DISSIPATED: &str = "dissipated_j";
    pub const CONTACT: &str = "contact_j";
    /// Optional (written since 2026-12-23): the mid-span deflection less that of the soffit
    /// over the supports.
    pub const RELATIVE: &str = "relative_disp_m";
    pub const REQUIRED: [&str; 8] = [
        TIME,
        MIDSPAN,
        IMPACT_FORCE,
        SUPPORT_FORCE,
        KINETIC,
        INTERNAL,
        DISSIPATED,
        CONTACT,
    ];
}

/// Every column of a history file, as `f64`, column-major.
#[derive(Debug, Clone)]
pub struct History {
    pub path: PathBuf,
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
}

impl History {
    /// Reads and checks a history file: a header of unique names including [`col::REQUIRED`],
    /// at least two rows, every field a finite number, time never decreasing.
    pub fn read(path: &Path) -> Result<History> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            let hint = if e.kind() == std::io::ErrorKind::NotFound {
                " (every run directory has one; is this the output folder of rcsph-solve?)"
            } else {
                ""
            };
            PostError::input(path, format!("cannot read the history file: {e}{hint}"))
        })?;
        Self::parse(&text, path)
    }

    /// Parses the text of a history file; `path` is only used in messages.
    pub fn parse(text: &str, path: &Path) -> Result<History> {
        // The solver ends every row with a newline; text after the last one is a row it is
        // writing now, so a run being watched while it goes reads up to its last whole row.
        let text = match text.rfind('\n') {
            Some(end) if end + 1 < text.len() => &text[..end + 1],
            _ => text,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let Some((_, header)) = lines.next() else {
            return Err(PostError::input(
                path,
                "the history file is empty (no header line)",
            ));
        };
        let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        for (i, n) in names.iter().enumerate() {
            if n.is_empty() {
                return Err(PostError::input(
                    path,
                    format!("header column {} has no name", i + 1),
                ));
            }
            if names[..i].contains(n) {
                return Err(PostError::input(
                    path,
                    format!("header names column `{n}` twice"),
                ));
            }
        }
        for want in col::REQUIRED {
            if !names.iter().any(|n| n == want) {
                return Err(PostError::input(
                    path,
                    format!(
                        "no column `{want}` in the header; found: {}",
                        names.join(",")
                    ),
                ));
            }
        }
        let mut columns = vec![Vec::new(); names.len()];
        for (lineno, line) in lines {
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != names.len() {
                return Err(PostError::input(
                    path,
                    format!(
                        "line {}: {} fields, the header has {}",
                        lineno + 1,
                        fields.len(),
                        names.len()
                    ),
                ));
            }
            for ((field, column), name) in fields.iter().zip(&mut columns).zip(&names) {
                let v: f64 = field.trim().parse().map_err(|_| {
                    PostError::input(
                        path,
                        format!(
                            "line {}, column `{name}`: `{}` is not a number",
                            lineno + 1,
                            field.trim()
                        ),
                    )
                })?;
                if !v.is_finite() {
                    return Err(PostError::input(
                        path,
                        format!(
                            "line {}, column `{name}`: value {v} is not finite",
                            lineno + 1
                        ),
                    ));
                }
                column.push(v);
            }
        }
        let rows = columns[0].len();
        if rows < 2 {
            return Err(PostError::input(
                path,
                format!("{rows} data rows; a history needs at least 2"),
            ));
        }
        let h = History {
            path: path.to_path_buf(),
            names,
            columns,
        };
        let t = h.column(col::TIME);
        if let Some(k) = (1..rows).find(|&k| t[k] < t[k - 1]) {
            return Err(PostError::input(
                path,
                format!(
                    "time goes backwards at data row {} ({} s after {} s)",
                    k + 1,
                    t[k],
                    t[k - 1]
                ),
            ));
        }
        Ok(h)
    }

    pub fn rows(&self) -> usize {
        self.columns[0].len()
    }

    /// The column called `name`. Panics if absent: call it only with [`col::REQUIRED`] names,
    /// which [`History::parse`] has checked; use [`History::get`] for optional ones.
    pub fn column(&self, name: &str) -> &[f64] {
        self.get(name)
            .unwrap_or_else(|| panic!("required column {name} checked at parse time"))
    }

    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }

    pub fn time(&self) -> &[f64] {
        self.column(col::TIME)
    }
}

/// The numbers a deflection history is judged by.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peaks {
    /// Largest mid-span deflection (m, downward positive) and the time it occurs (s).
    pub peak_deflection: f64,
    pub time_to_peak: f64,
    /// Mean deflection over the last 10% of the history's duration (m): the residual deflection
    /// once the beam has stopped moving, if the run lasted that long.
    pub residual_deflection: f64,
    /// The same mean of `relative_disp_m`, the deflection relative to the support line, where
    /// the history has that column: the residual also when the beam has left its supports,
    /// which moves `midspan_disp_m` with it.
    pub residual_relative: Option<f64>,
    /// Largest impact (impactor contact) force (N).
    pub peak_force: f64,
}

/// Fraction of the history, at its end, averaged for the residual deflection.
pub const RESIDUAL_TAIL: f64 = 0.1;

impl Peaks {
    pub fn of(h: &History) -> Peaks {
        let t = h.time();
        let d = h.column(col::MIDSPAN);
        // First maximum: with a plateau the peak time is when it is first reached.
        let ipeak = (0..d.len()).fold(0, |best, k| if d[k] > d[best] { k } else { best });
        let (t0, t1) = (t[0], t[t.len() - 1]);
        let tail_start = t1 - RESIDUAL_TAIL * (t1 - t0);
        let tail_mean = |d: &[f64]| {
            let tail: Vec<f64> = t
                .iter()
                .zip(d)
                .filter(|(&tk, _)| tk >= tail_start)
                .map(|(_, &dk)| dk)
                .collect();
            tail.iter().sum::<f64>() / tail.len() as f64
        };
        let residual = tail_mean(d);
        let residual_relative = h.get(col::RELATIVE).map(tail_mean);
        let f = h.column(col::IMPACT_FORCE);
        let peak_force = f.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Peaks {
            peak_deflection: d[ipeak],
            time_to_peak: t[ipeak],
            residual_deflection: residual,
            residual_relative,
            peak_force,
        }
    }

    /// The peak force made the larger of the history rows' and `step_peak`, the solver's
    /// maximum over every step (`summary.json`): the rows sample the force, and an impact's
    /// spike can fall between two of them (a 10 mm K2000 run: 119.4 kN in the rows, 130.3 kN
    /// over the steps).
    pub fn with_step_peak_force(mut self, step_peak: Option<f64>) -> Peaks {
        if let Some(f) = step_peak {
            self.peak_force = self.peak_force.max(f);
        }
        self
    }
}

/// Header of the per-run summary CSV (`compare` and `RUN/plots/summary.csv`).
pub const PEAKS_CSV_HEADER: &str =
    "run,peak_deflection_mm,time_to_peak_ms,residual_deflection_mm_mean_of_last_10pct,peak_impact_force_kn,\
residual_relative_to_supports_mm_mean_of_last_10pct";

/// One line of that CSV (no newline); the last field is empty for a history without
/// `relative_disp_m`.
pub fn peaks_csv_row(run: &str, p: &Peaks) -> String {
    format!(
        "{},{},{},{},{},{}",
        csv_field(run),
        p.peak_deflection * 1e3,
        p.time_to_peak * 1e3,
        p.residual_deflection * 1e3,
        p.peak_force * 1e-3,
        p.residual_relative
            .map_or(String::new(), |r| (r * 1e3).to_string())
    )
}

/// Quotes a CSV field when it needs it.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "step,time_s,dt_s,midspan_disp_m,impactor_pos_m,impactor_vel_mps,impact_force_n,support_force_n,kinetic_j,internal_j,dissipated_j,contact_j,energy_error";

    fn row(step: usize, t: f64, d: f64, f: f64) -> String {
        format!("{step},{t},1e-6,{d},0,0,{f},0,1,2,3,4,0")
    }

    #[test]
    fn columns_are_found_by_name_and_extra_columns_kept() {
        // Columns reordered and one extra: nothing may depend on position.
        let text = "time_s,extra_col,midspan_disp_m,impact_force_n,support_force_n,kinetic_j,internal_j,dissipated_j,contact_j\n\
                    0,7,0.0,1,2,3,4,5,6\n0.001,8,0.002,1,2,3,4,5,6\n";
        let h = History::parse(text, Path::new("h.csv")).unwrap();
        assert_eq!(h.column(col::MIDSPAN), &[0.0, 0.002]);
        assert_eq!(h.get("extra_col").unwrap(), &[7.0, 8.0]);
        assert_eq!(h.rows(), 2);
    }

    #[test]
    fn a_row_being_written_is_left_out_and_a_short_whole_row_is_named() {
        let whole = format!(
            "{HEADER}\n{}\n{}\n",
            row(0, 0.0, 0.0, 0.0),
            row(1, 1e-3, 0.002, 5.0)
        );
        let live = format!("{whole}2,2e-3,1e-6,0.0");
        let h = History::parse(&live, Path::new("h.csv")).unwrap();
        assert_eq!(h.rows(), 2);
        assert_eq!(h.column(col::MIDSPAN), &[0.0, 0.002]);
        // The same short row ended by a newline is a broken file, and the message says where.
        let broken = format!("{live}\n");
        let e = History::parse(&broken, Path::new("h.csv"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 4: 4 fields, the header has 13"), "{e}");
    }

    #[test]
    fn peaks_of_a_known_history() {
        // Rise linearly to 30 mm at 10 ms, fall to a 12 mm plateau from 20 ms to 100 ms.
        let mut text = format!("{HEADER}\n");
        for k in 0..=100 {
            let t = k as f64 * 1e-3;
            let d = if k <= 10 {
                0.003 * k as f64
            } else if k <= 20 {
                0.03 - 0.0018 * (k - 10) as f64
            } else {
                0.012
            };
            let f = if k == 3 { 250e3 } else { 1e3 * k as f64 };
            text += &row(k, t, d, f);
            text.push('\n');
        }
        let h = History::parse(&text, Path::new("h.csv")).unwrap();
        let p = Peaks::of(&h);
        assert!((p.peak_deflection - 0.03).abs() < 1e-15);
        assert!((p.time_to_peak - 0.010).abs() < 1e-15);
        assert!(
            (p.residual_deflection - 0.012).abs() < 1e-15,
            "{}",
            p.residual_deflection
        );
        assert_eq!(p.peak_force, 250e3);
    }

    #[test]
    fn the_residual_relative_to_the_supports_leaves_out_the_beams_rise() {
        // A beam bent to 20 mm that then rises 5 mm off its supports in the last half:
        // mid-span's residual is 15 mm, the bending deflection's 20 mm.
        let mut text = format!("{HEADER},relative_disp_m\n");
        for k in 0..=100 {
            let rise = if k > 50 { 0.005 } else { 0.0 };
            text += &format!("{},0.02\n", row(k, k as f64 * 1e-3, 0.02 - rise, 0.0));
        }
        let p = Peaks::of(&History::parse(&text, Path::new("h.csv")).unwrap());
        assert!((p.residual_deflection - 0.015).abs() < 1e-15);
        assert!((p.residual_relative.unwrap() - 0.02).abs() < 1e-15);
        let csv = peaks_csv_row("r", &p);
        let last: f64 = csv.rsplit(',').next().unwrap().parse().unwrap();
        assert!((last - 20.0).abs() < 1e-12, "{csv}");
        // Without the column the CSV's field is empty, not a made-up number.
        let old = Peaks::of(
            &History::parse(&text.replace(",relative_disp_m", ",x"), Path::new("h.csv")).unwrap(),
        );
        assert_eq!(old.residual_relative, None);
        assert!(peaks_csv_row("r", &old).ends_with(','));
    }

    #[test]
    fn bad_histories_are_named() {
        let p = Path::new("run/history.csv");
        let err = |t: &str| History::parse(t, p).unwrap_err().to_string();
        assert!(err("").contains("empty"));
        let no_force = HEADER.replace("impact_force_n", "force");
        let e = err(&format!(
            "{no_force}\n{}\n{}\n",
            row(0, 0.0, 0.0, 0.0),
            row(1, 1.0, 0.0, 0.0)
        ));
        assert!(
            e.contains("run/history.csv") && e.contains("`impact_force_n`"),
            "{e}"
        );
        let e = err(&format!("{HEADER}\n{}\n0,abc\n", row(0, 0.0, 0.0, 0.0)));
        assert!(e.contains("line 3") && e.contains("fields"), "{e}");
        let bad = row(1, 1.0, 0.0, 0.0).replacen("1,1,", "1,x1,", 1);
        let e = err(&format!("{HEADER}\n{}\n{bad}\n", row(0, 0.0, 0.0, 0.0)));
        assert!(
            e.contains("line 3, column `time_s`") && e.contains("`x1`"),
            "{e}"
        );
        let e = err(&format!("{HEADER}\n{}\n", row(0, 0.0, 0.0, 0.0)));
        assert!(e.contains("at least 2"), "{e}");
        let e = err(&format!(
            "{HEADER}\n{}\n{}\n",
            row(0, 1.0, 0.0, 0.0),
            row(1, 0.5, 0.0, 0.0)
        ));
        assert!(e.contains("backwards"), "{e}");
        let e = err(&format!(
            "{HEADER}\n{}\n{}\n",
            row(0, 0.0, 0.0, 0.0),
            row(1, 1.0, f64::NAN, 0.0)
        ));
        assert!(e.contains("not finite"), "{e}");
    }
}
