//! `rcsph-post pareto TABLE.csv -o FIG.png`: the speed-accuracy chart of a study. Each row of the
//! table is a run (`case,wall_s,error`, error as a fraction of a reference answer, signed); the
//! chart puts wall time against |error| on log axes, labels every point and joins the Pareto
//! front (the runs no other run beats on both time and error), which is the answer to "what does
//! a minute of computing buy". Beside the figure, `FIG.front.csv` lists the front (not `FIG.csv`,
//! which is what a study calls its table).

use crate::error::{PostError, Result};
use crate::font::{ensure_registered, FAMILY};
use crate::plots::{draw_legend, line_color, PLOT_SIZE};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// One run of the study.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub case: String,
    pub wall_s: f64,
    /// Signed relative error against the reference.
    pub error: f64,
}

/// Reads `case,wall_s,error` rows (a header line naming those columns, in any order).
pub fn read_table(path: &Path) -> Result<Vec<Point>> {
    let text = std::fs::read_to_string(path).map_err(|e| PostError::input(path, e))?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| PostError::input(path, "empty file: expected a header case,wall_s,error"))?
        .split(',')
        .map(str::trim)
        .collect();
    let find = |name: &str| {
        header.iter().position(|h| *h == name).ok_or_else(|| {
            PostError::input(
                path,
                format!("no column `{name}` in the header (need case, wall_s, error)"),
            )
        })
    };
    let (ic, iw, ie) = (find("case")?, find("wall_s")?, find("error")?);
    let mut points = Vec::new();
    for (k, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        let row = k + 2;
        let num = |i: usize, name: &str| -> Result<f64> {
            let s = f.get(i).copied().unwrap_or("");
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    PostError::input(
                        path,
                        format!("line {row}: `{name}` = `{s}` is not a finite number"),
                    )
                })
        };
        let wall_s = num(iw, "wall_s")?;
        if wall_s <= 0.0 {
            return Err(PostError::input(
                path,
                format!("line {row}: `wall_s` = {wall_s} must be positive"),
            ));
        }
        points.push(Point {
            case: f.get(ic).copied().unwrap_or("").to_string(),
            wall_s,
            error: num(ie, "error")?,
        });
    }
    if points.is_empty() {
        return Err(PostError::input(path, "no rows after the header"));
    }
    Ok(points)
}

/// Indices of the Pareto front, fastest first: a run is on it when no other run is at least as
/// fast and at least as accurate and strictly better in one of the two.
pub fn front(points: &[Point]) -> Vec<usize> {
    let dominated = |i: usize| {
        let (a, ea) = (&points[i], points[i].error.abs());
        points.iter().any(|b| {
            let eb = b.error.abs();
            b.wall_s <= a.wall_s && eb <= ea && (b.wall_s < a.wall_s || eb < ea)
        })
    };
    let mut idx: Vec<usize> = (0..points.len()).filter(|&i| !dominated(i)).collect();
    idx.sort_by(|&i, &j| points[i].wall_s.total_cmp(&points[j].wall_s));
    idx
}

/// `case` with every number of more than four significant digits shortened to four
/// (`dx0.0166666666666667_eta1.3` becomes `dx0.01667_eta1.3`).
pub fn short_label(case: &str) -> String {
    case.split('_')
        .map(|part| {
            let start = part
                .find(|c: char| c.is_ascii_digit() || c == '.')
                .unwrap_or(part.len());
            let (name, digits) = part.split_at(start);
            match digits.parse::<f64>() {
                Ok(v) if digits.len() > 6 && v != 0.0 => {
                    let decimals = (3 - v.abs().log10().floor() as i32).max(0) as usize;
                    let s = format!("{v:.decimals$}");
                    let s = if s.contains('.') {
                        s.trim_end_matches('0').trim_end_matches('.').to_string()
                    } else {
                        s
                    };
                    format!("{name}{s}")
                }
                _ => part.to_string(),
            }
        })
        .collect::<Vec<_>>()
        .join("_")
}

/// Decade bounds `[10^floor(log lo), 10^ceil(log hi)]` around positive values.
fn decades(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| *v > 0.0 && v.is_finite())
        .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    if lo > hi {
        return (1e-3, 1.0);
    }
    let (a, b) = (lo.log10().floor(), hi.log10().ceil());
    (10f64.powf(a), 10f64.powf(if b > a { b } else { a + 1.0 }))
}

/// Draws the chart and writes the CSV of the front next to it; returns the CSV's path.
pub fn pareto(table: &Path, fig: &Path) -> Result<PathBuf> {
    if fig.extension().and_then(|e| e.to_str()) != Some("png") {
        return Err(PostError::input(fig, "the figure must be a .png file"));
    }
    let points = read_table(table)?;
    if front_csv_path(fig) == table || fig == table {
        return Err(PostError::input(
            fig,
            "would overwrite the table it reads: name the figure otherwise",
        ));
    }
    let on_front = front(&points);
    // An exact answer (error 0) has no place on a log axis: draw it at a tenth of the smallest
    // non-zero error, and say so in the CSV through its true error.
    let floor = points
        .iter()
        .map(|p| p.error.abs())
        .filter(|e| *e > 0.0)
        .fold(f64::INFINITY, f64::min);
    let floor = if floor.is_finite() { 0.1 * floor } else { 1e-3 };
    let y = |p: &Point| p.error.abs().max(floor);
    let (x0, x1) = decades(points.iter().map(|p| p.wall_s));
    let (y0, y1) = decades(points.iter().map(|p| 100.0 * y(p)));

    ensure_registered().map_err(PostError::Output)?;
    if let Some(dir) = fig.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| PostError::output(dir, e))?;
    }
    let err =
        |e: &dyn std::fmt::Display| PostError::output(fig, format!("cannot draw the plot: {e}"));
    let root = BitMapBackend::new(fig, PLOT_SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption("Wall time against error", (FAMILY, 28))
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(90)
        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("wall time (s)")
        .y_desc("|error| against the reference (%)")
        .x_label_formatter(&|v| format!("{v}"))
        .y_label_formatter(&|v| format!("{v}"))
        .label_style((FAMILY, 18))
        .axis_desc_style((FAMILY, 22))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| err(&e))?;
    let (blue, red) = (line_color(0), line_color(1));
    chart
        .draw_series(LineSeries::new(
            on_front
                .iter()
                .map(|&i| (points[i].wall_s, 100.0 * y(&points[i]))),
            red.stroke_width(2),
        ))
        .map_err(|e| err(&e))?
        .label("Pareto front")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], red.stroke_width(3)));
    // Labels alternate above and below their points in order of wall time, so that runs of
    // similar cost do not write over each other.
    let mut by_time: Vec<usize> = (0..points.len()).collect();
    by_time.sort_by(|&i, &j| points[i].wall_s.total_cmp(&points[j].wall_s));
    for (rank, &i) in by_time.iter().enumerate() {
        let p = &points[i];
        let c = if on_front.contains(&i) { red } else { blue };
        let at = (p.wall_s, 100.0 * y(p));
        let dy = if rank % 2 == 0 { -24 } else { 8 };
        chart
            .draw_series([EmptyElement::at(at)
                + Circle::new((0, 0), 6, c.filled())
                + Text::new(
                    short_label(&p.case),
                    (8, dy),
                    (FAMILY, 15).into_font().color(&BLACK),
                )])
            .map_err(|e| err(&e))?;
    }
    draw_legend(&mut chart, fig)?;
    root.present().map_err(|e| err(&e))?;

    let mut csv = String::from("case,wall_s,error\n");
    for &i in &on_front {
        let p = &points[i];
        csv += &format!("{},{},{}\n", p.case, p.wall_s, p.error);
    }
    let csv_path = front_csv_path(fig);
    rcsph_exchange::codec::write_atomic(&csv_path, csv.as_bytes())
        .map_err(|e| PostError::output(&csv_path, e))?;
    Ok(csv_path)
}

/// Where the front's CSV goes: `FIG.front.csv`.
pub fn front_csv_path(fig: &Path) -> PathBuf {
    fig.with_extension("front.csv")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(case: &str, wall_s: f64, error: f64) -> Point {
        Point {
            case: case.into(),
            wall_s,
            error,
        }
    }

    #[test]
    fn the_front_keeps_only_runs_nothing_beats_on_both_counts() {
        let pts = [
            p("slow-exact", 100.0, 0.01),
            p("fast-rough", 1.0, -0.30),
            p("dominated", 50.0, 0.20), // "mid" is faster and closer
            p("mid", 10.0, -0.10),
            p("tie", 10.0, 0.10),
        ];
        // "tie" has the same time and |error| as "mid": neither beats the other, both stay.
        assert_eq!(front(&pts), vec![1, 3, 4, 0]);
        let pts = [p("a", 5.0, 0.1), p("b", 6.0, 0.1)];
        assert_eq!(front(&pts), vec![0], "equal error, slower: dominated");
    }

    #[test]
    fn long_numbers_in_labels_are_cut_to_four_digits() {
        assert_eq!(
            short_label("dx0.0166666666666667_eta1.3_cfl0.3"),
            "dx0.01667_eta1.3_cfl0.3"
        );
        assert_eq!(
            short_label("dx0.025_eta1.3_cfl0.3_quarter"),
            "dx0.025_eta1.3_cfl0.3_quarter"
        );
        assert_eq!(short_label("n123456789"), "n123456789");
    }

    #[test]
    fn a_table_with_a_bad_number_names_the_line_and_the_column() {
        let dir = tempfile::tempdir().unwrap();
        let t = dir.path().join("t.csv");
        std::fs::write(&t, "case,wall_s,error\na,12.5,0.1\nb,abc,0.2\n").unwrap();
        let e = read_table(&t).unwrap_err().to_string();
        assert!(
            e.contains("line 3") && e.contains("wall_s") && e.contains("abc"),
            "{e}"
        );
        std::fs::write(&t, "case,error\na,0.1\n").unwrap();
        let e = read_table(&t).unwrap_err().to_string();
        assert!(e.contains("wall_s"), "{e}");
    }

    #[test]
    fn the_chart_and_the_front_csv_are_written() {
        let dir = tempfile::tempdir().unwrap();
        let t = dir.path().join("t.csv");
        std::fs::write(
            &t,
            "case,wall_s,error,peak_mm\nq,60,-0.25,50\nh,240,-0.22,55\nf,3600,-0.11,63\nx,900,0,70\n",
        )
        .unwrap();
        let fig = dir.path().join("pareto.png");
        let csv = pareto(&t, &fig).unwrap();
        assert_eq!(csv, dir.path().join("pareto.front.csv"));
        // A figure whose front CSV would be the table itself is refused.
        let q = dir.path().join("q.front.csv");
        std::fs::copy(&t, &q).unwrap();
        let e = pareto(&q, &dir.path().join("q.png"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("overwrite"), "{e}");
        assert_eq!(std::fs::read(&q).unwrap(), std::fs::read(&t).unwrap());
        let png = std::fs::read(&fig).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let front = std::fs::read_to_string(csv).unwrap();
        // "f" is slower than "x" and less accurate: off the front; "x" (exact) ends it.
        assert_eq!(
            front,
            "case,wall_s,error\nq,60,-0.25\nh,240,-0.22\nx,900,0\n"
        );
    }
}
