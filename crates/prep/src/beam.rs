//! The RC beam specimen on the lattice: concrete box, main bars, closed rectangular links.
//!
//! Axes (METHOD.md 0): x in [-L/2, L/2] along the span, y in [-w/2, w/2], z in [0, depth].
//! Main bars run the whole length; their cross-section particles are picked by
//! [`lattice::bar_section`] and become steel (tag MainBar). Links sit in y-z planes at
//! `x = k * spacing` for |x| <= extent (default span/2), their centreline `cover + D/2` inside
//! each face; each of the four legs picks its (x, normal) cross-section the same way and runs
//! between the outermost lines of the legs across it. A particle claimed by a main bar stays a
//! main bar. Every bar and every leg has its own material instance scaled by [`rebar::scale`];
//! where that steel fraction is below 1 the cell keeps the beam's concrete as the instance's
//! matrix ([`rebar::matrix`]).

use crate::draft::Draft;
use crate::lattice::{self, bar_section};
use crate::rebar::{self, Leg, Rebar, RebarKind};
use rcsph_exchange::scene::{Beam, MaterialSpec, SceneError};
use rcsph_exchange::{Scene, Tag};

pub struct Built {
    pub rebars: Vec<Rebar>,
    /// Concrete and steel of the real specimen (bars and links at their real areas).
    pub nominal_mass: f64,
    pub notes: Vec<String>,
}

const NO_LINK: u32 = u32::MAX;

/// The note for a main bar one steel-alone particle across whose steel has a Cowper-Symonds
/// law, without the bars' hourglass springs: the one case in which that option is known to fail
/// (docs/model.md 22).
fn rate_law_on_a_thin_bar(
    spec: &MaterialSpec,
    across: usize,
    alone: bool,
    springs: bool,
) -> Option<String> {
    let MaterialSpec::VonMises(v) = spec else {
        return None;
    };
    (v.cowper_symonds_c.is_some() && across == 1 && alone && !springs).then(|| {
        "a Cowper-Symonds rate law on a bar one steel-alone particle across, without the bars' \
         hourglass springs: the K2000 half model's bars of this kind parted at mid-span with it \
         and the artificial stress at dx = 16.7 mm, and stayed whole with the springs in the \
         artificial stress's place (model.bar_hourglass = 1, model.artificial_stress = false; docs/model.md 22, \
         experimental options); check the bars with `rcsph-post bars` (mirror_gap_dx)"
            .to_string()
    })
}

pub fn build(b: &Beam, scene: &Scene, draft: &mut Draft, label: &str) -> Result<Built, SceneError> {
    let dx = scene.numerics.dx;
    let xs = lattice::axis_centres(-0.5 * b.length, 0.5 * b.length, dx);
    let ys = lattice::axis_centres(-0.5 * b.width, 0.5 * b.width, dx);
    let zs = lattice::axis_centres(0.0, b.depth, dx);
    let (nx, ny, nz) = (xs.len(), ys.len(), zs.len());
    let idx = |ix: usize, iy: usize, iz: usize| (ix * ny + iy) * nz + iz;
    let mut notes = Vec::new();
    for (name, len) in [("length", b.length), ("width", b.width), ("depth", b.depth)] {
        if !lattice::is_multiple(len, dx) {
            let n = lattice::layers(len, dx);
            notes.push(format!(
                "beam.{name} = {len} is not a multiple of dx = {dx}: {n} layers span {}",
                n as f64 * dx
            ));
        }
    }

    let concrete = draft.instance(&b.material, &scene.materials[&b.material], 1.0);
    let mut mat = vec![concrete; nx * ny * nz];
    let mut tag = vec![Tag::Concrete; nx * ny * nz];
    let mut rebars = Vec::new();
    let rho_c = scene.materials[&b.material].density();
    let mut steel_volume_mass = (0.0, 0.0); // (real steel volume, real steel mass)

    // Main bars.
    let mut owner: Vec<Option<usize>> = vec![None; ny * nz];
    for (i, bar) in b.bars.iter().enumerate() {
        let sec = bar_section(
            &ys,
            &zs,
            bar.y,
            bar.z,
            0.5 * bar.diameter,
            dx,
            (0.0, 0.5 * b.depth),
        );
        for &(iy, iz) in &sec {
            if let Some(j) = owner[iy * nz + iz] {
                return Err(SceneError::new(
                    label,
                    format!("beam.bars[{i}]"),
                    format!("y = {}, z = {}", bar.y, bar.z),
                    format!("at dx = {dx} this bar takes the same lattice particles as beam.bars[{j}]: use a smaller numerics.dx or move the bars apart"),
                ));
            }
            owner[iy * nz + iz] = Some(i);
        }
        let spec = &scene.materials[&bar.material];
        let f = rebar::scale(bar.diameter, sec.len(), dx);
        let matrix = rebar::matrix(f, scene.model.steel_cell_fraction, &b.material);
        if let Some(n) = rate_law_on_a_thin_bar(
            spec,
            sec.len(),
            matrix.is_none(),
            scene.model.bar_hourglass > 0.0,
        ) {
            notes.push(format!("beam.bars[{i}] ({}): {n}", bar.material));
        }
        let inst = draft.own_instance(&bar.material, spec, f, matrix, Some(rebar::axis(0)));
        for ix in 0..nx {
            for &(iy, iz) in &sec {
                mat[idx(ix, iy, iz)] = inst;
                tag[idx(ix, iy, iz)] = Tag::MainBar;
            }
        }
        let a = rebar::area(bar.diameter);
        steel_volume_mass.0 += a * b.length;
        steel_volume_mass.1 += a * b.length * spec.density();
        rebars.push(Rebar {
            label: format!("beam.bars[{i}]"),
            kind: RebarKind::MainBar,
            diameter: bar.diameter,
            material: bar.material.clone(),
            legs: vec![Leg {
                instance: inst,
                along: 0,
                interior: (xs[0], xs[nx - 1]),
            }],
            real_length: b.length,
        });
    }

    // Links.
    if let Some(s) = &b.stirrups {
        let r = 0.5 * s.diameter;
        let spec = &scene.materials[&s.material];
        let (yr, zb) = (0.5 * b.width - s.cover - r, s.cover + r);
        let (yl, zt) = (-yr, b.depth - s.cover - r);
        let extent = s.extent.unwrap_or(0.5 * b.span);
        let k_max = (extent / s.spacing + 1e-9).floor() as i64;
        if draft.materials.len() + 4 * (2 * k_max as usize + 1) > u16::MAX as usize {
            return Err(SceneError::new(
                label,
                "beam.stirrups.spacing",
                s.spacing.to_string(),
                "too many links for one particle set (at most about 16000)",
            ));
        }
        let perimeter = 2.0 * ((yr - yl) + (zt - zb));
        let mut link_of = vec![NO_LINK; nx * ny * nz];
        for (link, k) in (-k_max..=k_max).enumerate() {
            let x0 = k as f64 * s.spacing;
            let bottom = bar_section(&xs, &zs, x0, zb, r, dx, (0.0, 0.5 * b.depth));
            let top = bar_section(&xs, &zs, x0, zt, r, dx, (0.0, 0.5 * b.depth));
            let left = bar_section(&xs, &ys, x0, yl, r, dx, (0.0, 0.0));
            let right = bar_section(&xs, &ys, x0, yr, r, dx, (0.0, 0.0));
            let lo = |s: &[(usize, usize)]| s.iter().map(|p| p.1).min().unwrap_or(0);
            let hi = |s: &[(usize, usize)]| s.iter().map(|p| p.1).max().unwrap_or(0);
            let (y_lo, y_hi, z_lo, z_hi) = (lo(&left), hi(&right), lo(&bottom), hi(&top));
            // Interior slices: strictly between the legs across (fall back to the whole run).
            let interior =
                |last_before: usize, first_after: usize, run: (usize, usize), c: &[f64]| {
                    if last_before + 1 < first_after {
                        (c[last_before + 1], c[first_after - 1])
                    } else {
                        (c[run.0], c[run.1])
                    }
                };
            let y_in = interior(hi(&left), lo(&right), (y_lo, y_hi), &ys);
            let z_in = interior(hi(&bottom), lo(&top), (z_lo, z_hi), &zs);
            let mut legs = Vec::new();
            // Bottom and top run along y; left and right along z. Horizontal legs claim corners.
            for (sec, along) in [(&bottom, 1usize), (&top, 1), (&left, 2), (&right, 2)] {
                let f = rebar::scale(s.diameter, sec.len(), dx);
                let inst = draft.own_instance(
                    &s.material,
                    spec,
                    f,
                    rebar::matrix(f, scene.model.steel_cell_fraction, &b.material),
                    Some(rebar::axis(along)),
                );
                for &(ix, n) in sec.iter() {
                    let run = if along == 1 { y_lo..=y_hi } else { z_lo..=z_hi };
                    for a in run {
                        let q = if along == 1 {
                            idx(ix, a, n)
                        } else {
                            idx(ix, n, a)
                        };
                        match tag[q] {
                            Tag::Concrete => {
                                tag[q] = Tag::Stirrup;
                                mat[q] = inst;
                                link_of[q] = link as u32;
                            }
                            Tag::Stirrup if link_of[q] != link as u32 => {
                                return Err(SceneError::new(
                                    label,
                                    "beam.stirrups.spacing",
                                    s.spacing.to_string(),
                                    format!("at dx = {dx} neighbouring links share lattice particles: use a smaller numerics.dx"),
                                ));
                            }
                            _ => {}
                        }
                    }
                }
                legs.push(Leg {
                    instance: inst,
                    along,
                    interior: if along == 1 { y_in } else { z_in },
                });
            }
            rebars.push(Rebar {
                label: format!("link at x = {x0}"),
                kind: RebarKind::Stirrup,
                diameter: s.diameter,
                material: s.material.clone(),
                legs,
                real_length: perimeter,
            });
            let a = rebar::area(s.diameter);
            steel_volume_mass.0 += a * perimeter;
            steel_volume_mass.1 += a * perimeter * spec.density();
        }
    }

    for (ix, &x) in xs.iter().enumerate() {
        for (iy, &y) in ys.iter().enumerate() {
            for (iz, &z) in zs.iter().enumerate() {
                let q = idx(ix, iy, iz);
                draft.push([x, y, z], [0.0; 3], mat[q], tag[q]);
            }
        }
    }
    let nominal_mass =
        rho_c * (b.length * b.width * b.depth - steel_volume_mass.0) + steel_volume_mass.1;
    Ok(Built {
        rebars,
        nominal_mass,
        notes,
    })
}
