//! Line charts: the three history plots of a run (mid-span deflection, forces, energy budget)
//! and the shared drawing routine that `compare` uses as well.

use crate::error::{PostError, Result};
use crate::font::{ensure_registered, FAMILY};
use crate::history::{col, History};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Size of every line-chart PNG in pixels (width, height).
pub const PLOT_SIZE: (u32, u32) = (1200, 800);

/// Distinct line colours (the "tab10" set), cycled.
pub fn line_color(i: usize) -> RGBColor {
    const C: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(0, 0, 0),
        RGBColor(140, 86, 75),
        RGBColor(23, 190, 207),
    ];
    C[i % C.len()]
}

/// One curve: `x[k], y[k]` in plot units, with its legend label.
pub struct Curve {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

/// A range covering `values` with a 5% pad, never empty.
fn padded_range(values: impl Iterator<Item = f64>, pad: bool) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo > hi {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()) || span == 0.0 {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - d, hi + d);
    }
    let p = if pad { 0.05 * span } else { 0.0 };
    (lo - p, hi + p)
}

/// Decimals that tick labels over `lo..hi` need: none for steps of 1 and more.
pub fn tick_decimals(lo: f64, hi: f64) -> usize {
    let step = (hi - lo).abs() / 10.0;
    if step.is_finite() && step > 0.0 {
        (-step.log10()).ceil().clamp(0.0, 12.0) as usize
    } else {
        0
    }
}

/// Draws `curves` as lines into a [`PLOT_SIZE`] PNG with a title, axis labels and a legend.
pub fn line_chart(
    path: &Path,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    curves: &[Curve],
) -> Result<()> {
    ensure_registered().map_err(PostError::Output)?;
    let err =
        |e: &dyn std::fmt::Display| PostError::output(path, format!("cannot draw the plot: {e}"));
    let root = BitMapBackend::new(path, PLOT_SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (x0, x1) = padded_range(curves.iter().flat_map(|c| c.x.iter().copied()), false);
    // Keep zero in view: deflections, forces and energies are read against it.
    let (y0, y1) = padded_range(
        curves.iter().flat_map(|c| c.y.iter().copied()).chain([0.0]),
        true,
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(title, (FAMILY, 28))
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(90)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| err(&e))?;
    let (xd, yd) = (tick_decimals(x0, x1), tick_decimals(y0, y1));
    let x_fmt = move |v: &f64| format!("{v:.xd$}");
    let y_fmt = move |v: &f64| format!("{v:.yd$}");
    chart
        .configure_mesh()
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((FAMILY, 18))
        .axis_desc_style((FAMILY, 22))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| err(&e))?;
    for (i, c) in curves.iter().enumerate() {
        let color = line_color(i);
        let points =
            c.x.iter()
                .zip(&c.y)
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .map(|(&x, &y)| (x, y));
        chart
            .draw_series(LineSeries::new(points, color.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label(c.label.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(3))
            });
    }
    draw_legend(&mut chart, path)?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// The legend box every chart uses (upper right, white, framed); `path` names the figure in
/// the error.
pub fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    path: &Path,
) -> Result<()> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font((FAMILY, 20))
        .draw()
        .map_err(|e| PostError::output(path, format!("cannot draw the plot: {e}")))
}

fn scaled(v: &[f64], s: f64) -> Vec<f64> {
    v.iter().map(|x| x * s).collect()
}

/// Writes `deflection.png`, `forces.png` and `energy.png` into `dir`; returns their paths.
pub fn history_plots(h: &History, run_name: &str, dir: &Path) -> Result<Vec<PathBuf>> {
    let t_ms = scaled(h.time(), 1e3);
    let curve = |label: &str, name: &str, s: f64| Curve {
        label: label.into(),
        x: t_ms.clone(),
        y: scaled(h.column(name), s),
    };
    let mut out = Vec::new();

    // With the support line's own deflection in the history, the deflection relative to it too:
    // the two part when the beam lifts off its rollers.
    let mut deflection_curves = vec![curve("mid-span deflection", col::MIDSPAN, 1e3)];
    if let Some(rel) = h.get(col::RELATIVE) {
        deflection_curves.push(Curve {
            label: "relative to the support line".into(),
            x: t_ms.clone(),
            y: scaled(rel, 1e3),
        });
    }
    let p = dir.join("deflection.png");
    line_chart(
        &p,
        &format!("Mid-span deflection: {run_name}"),
        "time (ms)",
        "mid-span deflection (mm, downward positive)",
        &deflection_curves,
    )?;
    out.push(p);

    let p = dir.join("forces.png");
    line_chart(
        &p,
        &format!("Impact force and support reaction: {run_name}"),
        "time (ms)",
        "force (kN)",
        &[
            curve("impact force", col::IMPACT_FORCE, 1e-3),
            curve("support reaction", col::SUPPORT_FORCE, 1e-3),
        ],
    )?;
    out.push(p);

    let p = dir.join("energy.png");
    let parts = [
        ("kinetic", col::KINETIC),
        ("internal (elastic)", col::INTERNAL),
        ("dissipated", col::DISSIPATED),
        ("contact", col::CONTACT),
    ];
    let mut curves: Vec<Curve> = parts.iter().map(|&(l, n)| curve(l, n, 1.0)).collect();
    let total = (0..h.rows())
        .map(|k| parts.iter().map(|&(_, n)| h.column(n)[k]).sum())
        .collect();
    curves.push(Curve {
        label: "total (sum of the above)".into(),
        x: t_ms.clone(),
        y: total,
    });
    line_chart(
        &p,
        &format!("Energy budget: {run_name}"),
        "time (ms)",
        "energy (J)",
        &curves,
    )?;
    out.push(p);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_get_just_enough_decimals() {
        assert_eq!(tick_decimals(0.0, 3500.0), 0);
        assert_eq!(tick_decimals(0.0, 10.0), 0);
        assert_eq!(tick_decimals(0.0, 2.5), 1);
        assert_eq!(tick_decimals(-0.01, 0.02), 3);
        assert_eq!(tick_decimals(1.0, 1.0), 0);
    }
}
