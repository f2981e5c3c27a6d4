//! The side view of a crack map: concrete particles projected on the x-z plane (current
//! positions, millimetres, equal scale on both axes), coloured by crack level, higher levels
//! drawn last so that a crack anywhere across the width shows, with a legend of counts and a
//! scale bar.

use crate::cracks::{CrackState, Levels};
use crate::error::{PostError, Result};
use crate::font::{ensure_registered, FAMILY};
use crate::plots::tick_decimals;
use plotters::prelude::*;
use rcsph_exchange::Frame;
use std::path::Path;

/// Size of a crack-map PNG in pixels (width, height).
pub const CRACK_MAP_SIZE: (u32, u32) = (1600, 600);

/// Height of the strip under the chart that holds the legend and the scale bar.
const LEGEND_STRIP: u32 = 80;

/// Colour of crack level `k` out of `n` levels: light grey for uncracked, then yellow to red,
/// the highest level always red (with more than three levels, darker reds and purple follow).
pub fn level_color(k: usize, n: usize) -> RGBColor {
    const GREY: RGBColor = RGBColor(205, 205, 205);
    const RAMP: [RGBColor; 6] = [
        RGBColor(240, 190, 0),
        RGBColor(235, 110, 0),
        RGBColor(200, 20, 20),
        RGBColor(120, 0, 40),
        RGBColor(90, 0, 140),
        RGBColor(0, 0, 0),
    ];
    if k == 0 {
        return GREY;
    }
    // With fewer than three levels, skip the start of the ramp so the top one is red.
    let skip = 3usize.saturating_sub(n);
    RAMP[(k - 1 + skip).min(RAMP.len() - 1)]
}

/// Legend text of level `k`.
fn level_label(levels: &Levels, k: usize) -> String {
    let ue = |l: f64| format!("{}", (l * 1e6).round());
    let v = levels.values();
    if k == 0 {
        format!("below {} µε", ue(v[0]))
    } else if k < v.len() {
        format!("{}–{} µε", ue(v[k - 1]), ue(v[k]))
    } else {
        format!("above {} µε", ue(v[k - 1]))
    }
}

/// Lattice spacing of the particles, from their initial x (or z) coordinates: the median gap
/// between distinct values. Used only to size the markers.
fn lattice_spacing(frame: &Frame, particles: &[usize]) -> Option<f64> {
    let spacing = |axis: usize| {
        let mut v: Vec<f64> = particles
            .iter()
            .map(|&i| frame.initial_position(i)[axis])
            .collect();
        v.sort_by(f64::total_cmp);
        let span = v.last()? - v.first()?;
        let mut gaps: Vec<f64> = v
            .windows(2)
            .map(|w| w[1] - w[0])
            .filter(|&g| g > 1e-9 * span)
            .collect();
        gaps.sort_by(f64::total_cmp);
        gaps.get(gaps.len() / 2).copied().filter(|g| g.is_finite())
    };
    spacing(0).or_else(|| spacing(2))
}

/// A round length (mm) for the scale bar, about a tenth of `range_mm`.
fn scale_bar_mm(range_mm: f64) -> f64 {
    let steps = [
        1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0, 2000.0, 5000.0,
    ];
    steps
        .into_iter()
        .rev()
        .find(|&s| s <= 0.15 * range_mm)
        .unwrap_or(1.0)
}

/// Draws `state` (classified from `frame`) to `path`; `what` names the frame in the title.
pub fn draw(
    state: &CrackState,
    frame: &Frame,
    levels: &Levels,
    what: &str,
    path: &Path,
) -> Result<()> {
    ensure_registered().map_err(PostError::Output)?;
    let err = |e: &dyn std::fmt::Display| {
        PostError::output(path, format!("cannot draw the crack map: {e}"))
    };
    let (w, h) = CRACK_MAP_SIZE;
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let title = format!(
        "Crack map at {what}: frame {}, t = {:.3} ms ({} concrete particles, side view x-z)",
        state.frame_index,
        state.time * 1e3,
        state.particles.len()
    );
    let root = root.titled(&title, (FAMILY, 24)).map_err(|e| err(&e))?;
    let (_, th) = root.dim_in_pixel();
    let (upper, lower) = root.split_vertically(th.saturating_sub(LEGEND_STRIP));

    // Particle extents in mm (current positions).
    let xz: Vec<(f64, f64)> = state
        .particles
        .iter()
        .map(|&i| (frame.position[i][0] * 1e3, frame.position[i][2] * 1e3))
        .collect();
    let dx_mm = lattice_spacing(frame, &state.particles).map_or(1.0, |d| d * 1e3);
    let finite = xz.iter().filter(|(x, z)| x.is_finite() && z.is_finite());
    let (mut x0, mut x1, mut z0, mut z1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, z) in finite {
        (x0, x1, z0, z1) = (x0.min(x), x1.max(x), z0.min(z), z1.max(z));
    }
    if !(x0 <= x1 && z0 <= z1) {
        (x0, x1, z0, z1) = (0.0, 1.0, 0.0, 1.0);
    }
    let pad = dx_mm;
    (x0, x1, z0, z1) = (x0 - pad, x1 + pad, z0 - pad, z1 + pad);

    // Equal scale: widen the axis that has room to spare.
    let (margin, xlab, ylab) = (10u32, 45u32, 70u32);
    let (aw, ah) = upper.dim_in_pixel();
    let plot_w = aw.saturating_sub(2 * margin + ylab).max(1) as f64;
    let plot_h = ah.saturating_sub(2 * margin + xlab).max(1) as f64;
    let px_per_mm = (plot_w / (x1 - x0)).min(plot_h / (z1 - z0));
    let (xc, zc) = (0.5 * (x0 + x1), 0.5 * (z0 + z1));
    let (hx, hz) = (0.5 * plot_w / px_per_mm, 0.5 * plot_h / px_per_mm);

    let mut chart = ChartBuilder::on(&upper)
        .margin(margin)
        .x_label_area_size(xlab)
        .y_label_area_size(ylab)
        .build_cartesian_2d(xc - hx..xc + hx, zc - hz..zc + hz)
        .map_err(|e| err(&e))?;
    let (xd, zd) = (tick_decimals(x0, x1), tick_decimals(z0, z1));
    let x_fmt = move |v: &f64| format!("{v:.xd$}");
    let z_fmt = move |v: &f64| format!("{v:.zd$}");
    chart
        .configure_mesh()
        .disable_mesh()
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&z_fmt)
        .x_desc("x (mm)")
        .y_desc("z (mm)")
        .label_style((FAMILY, 16))
        .axis_desc_style((FAMILY, 18))
        .draw()
        .map_err(|e| err(&e))?;

    let half = 0.5 * dx_mm;
    for k in 0..=levels.len() {
        let color = level_color(k, levels.len()).filled();
        let squares = state
            .level
            .iter()
            .zip(&xz)
            .filter(|(&l, _)| l as usize == k)
            .map(|(_, &(x, z))| {
                Rectangle::new([(x - half, z - half), (x + half, z + half)], color)
            });
        chart.draw_series(squares).map_err(|e| err(&e))?;
    }

    // Legend and scale bar in the strip below the chart.
    let font = (FAMILY, 18).into_font();
    let mut x = ylab as i32 + margin as i32;
    let y = 22;
    for k in 0..=levels.len() {
        let label = format!("{}: {}", level_label(levels, k), state.counts[k]);
        lower
            .draw(&Rectangle::new(
                [(x, y - 8), (x + 18, y + 8)],
                level_color(k, levels.len()).filled(),
            ))
            .map_err(|e| err(&e))?;
        lower
            .draw(&Rectangle::new(
                [(x, y - 8), (x + 18, y + 8)],
                BLACK.stroke_width(1),
            ))
            .map_err(|e| err(&e))?;
        lower
            .draw(&Text::new(label.clone(), (x + 26, y - 9), font.clone()))
            .map_err(|e| err(&e))?;
        let (tw, _) = lower
            .estimate_text_size(&label, &TextStyle::from(font.clone()))
            .map_err(|e| err(&e))?;
        x += 26 + tw as i32 + 30;
    }
    let bar_mm = scale_bar_mm(x1 - x0);
    let bar_px = (bar_mm * px_per_mm).round() as i32;
    let bx = (w as i32 - margin as i32 - 20 - bar_px).max(x);
    lower
        .draw(&Rectangle::new(
            [(bx, y - 3), (bx + bar_px, y + 3)],
            BLACK.filled(),
        ))
        .map_err(|e| err(&e))?;
    lower
        .draw(&Text::new(
            format!("{bar_mm} mm"),
            (bx, y + 8),
            font.clone(),
        ))
        .map_err(|e| err(&e))?;
    lower
        .draw(&Text::new(
            "largest principal strain; x along the span, z up from the soffit".to_string(),
            (ylab as i32 + margin as i32, y + 26),
            (FAMILY, 16).into_font().color(&RGBColor(90, 90, 90)),
        ))
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cracks::tests::frame_with;

    #[test]
    fn a_frame_without_concrete_still_draws() {
        // Only steel: nothing to classify, the picture is axes and legend with zero counts.
        let frame = frame_with(&[[0.02, 0.0, 0.0, 0.0, 0.0, 0.0]; 3], &[1, 1, 1]);
        let levels = Levels::default();
        let state = CrackState::classify(&frame, 0, &levels);
        assert_eq!(state.counts, [0, 0, 0, 0]);
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("c.png");
        draw(&state, &frame, &levels, "test", &p).unwrap();
        assert!(std::fs::metadata(&p).unwrap().len() > 1000);
    }

    #[test]
    fn top_level_is_red_and_colours_differ() {
        let red = RGBColor(200, 20, 20);
        for n in 1..=3 {
            assert_eq!(level_color(n, n), red, "{n} levels");
            let all: Vec<RGBColor> = (0..=n).map(|k| level_color(k, n)).collect();
            for (i, c) in all.iter().enumerate() {
                assert!(!all[..i].contains(c), "{n} levels: colour {i} repeats");
            }
        }
        assert_ne!(level_color(5, 5), level_color(4, 5));
    }

    #[test]
    fn scale_bar_is_round_and_short() {
        assert_eq!(scale_bar_mm(600.0), 50.0);
        assert_eq!(scale_bar_mm(2400.0), 200.0);
        assert_eq!(scale_bar_mm(5.0), 1.0);
    }
}
