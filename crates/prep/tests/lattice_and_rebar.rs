//! The particle model: exact counts and masses, symmetric models as exact subsets, rebar that
//! keeps the real bar's E A, fy A and mass.

mod common;

use common::*;
use rcsph_exchange::{ParticleSet, Tag};
use rcsph_prep::rebar::RebarKind;
use std::f64::consts::PI;

const MATS: &str = r#"
[materials.block]
model = "elastic"
density = 2500.0
youngs_modulus = 30e9
poisson_ratio = 0.2
"#;

#[test]
fn box_holds_exactly_n_cubed_particles_and_its_mass() {
    let dx = 0.01;
    let (min, n) = ([0.1, -0.2, 0.3], [5usize, 7, 3]);
    let max: Vec<f64> = (0..3).map(|k| min[k] + n[k] as f64 * dx).collect();
    let text = format!(
        "[numerics]\ndx = {dx}\n{MATS}\n[[bodies]]\nmaterial = \"block\"\nshape = {{ type = \"box\", min = {min:?}, max = {max:?} }}\n"
    );
    let p = prep_text(&text).unwrap();
    let s = &p.set;
    assert_eq!(s.len(), 5 * 7 * 3);
    let vol: f64 = (0..3).map(|k| max[k] - min[k]).product();
    assert!(
        (s.total_mass() - 2500.0 * vol).abs() < 1e-12 * 2500.0 * vol,
        "mass {} vs {}",
        s.total_mass(),
        2500.0 * vol
    );
    assert!((s.volume.iter().sum::<f64>() - vol).abs() < 1e-12 * vol);
    assert!(s.volume.iter().all(|&v| (v - dx * dx * dx).abs() < 1e-20));
    // Centres at min + (i + 1/2) dx, x outermost.
    for (k, p) in s.position.iter().enumerate() {
        let (i, j, l) = (k / 21, (k / 3) % 7, k % 3);
        let want = [
            min[0] + (i as f64 + 0.5) * dx,
            min[1] + (j as f64 + 0.5) * dx,
            min[2] + (l as f64 + 0.5) * dx,
        ];
        for a in 0..3 {
            assert!(
                (p[a] - want[a]).abs() < 1e-12,
                "particle {k}: {p:?} vs {want:?}"
            );
        }
    }
    assert!((p.nominal_mass - 2500.0 * vol).abs() < 1e-9);
    s.check().unwrap();
}

#[test]
fn plain_beam_is_a_full_box_of_concrete() {
    let p = prep(
        "k2000-4.4.toml",
        &["model.symmetry=none", "numerics.dx=0.0125", "beam.bars=[]"],
    );
    let s = &p.set;
    assert_eq!(s.len(), 192 * 12 * 20);
    assert!(s.tag.iter().filter(|&&t| t == Tag::Concrete).count() > 0);
    assert_eq!(s.tag.iter().filter(|&&t| t == Tag::MainBar).count(), 0);
    let (min, max) = s
        .position
        .iter()
        .fold(([f64::MAX; 3], [f64::MIN; 3]), |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1]), lo[2].min(p[2])],
                [hi[0].max(p[0]), hi[1].max(p[1]), hi[2].max(p[2])],
            )
        });
    let h = 0.0125 / 2.0;
    for (a, b) in [
        (min[0], -1.2 + h),
        (max[0], 1.2 - h),
        (min[1], -0.075 + h),
        (max[1], 0.075 - h),
        (min[2], h),
        (max[2], 0.25 - h),
    ] {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
}

/// The particles of `full` on the kept side of every plane of `part`, in order, must be `part`.
fn assert_exact_subset(full: &ParticleSet, part: &ParticleSet, fraction: usize) {
    let planes = &part.scene.symmetry_planes;
    assert!(!planes.is_empty());
    let kept: Vec<usize> = (0..full.len())
        .filter(|&k| planes.iter().all(|p| p.keeps(&full.position[k])))
        .collect();
    assert_eq!(kept.len(), part.len());
    assert_eq!(
        full.len(),
        fraction * part.len(),
        "a symmetric specimen splits evenly"
    );
    for (j, &k) in kept.iter().enumerate() {
        assert_eq!(full.position[k], part.position[j]);
        assert_eq!(full.mass[k], part.mass[j]);
        assert_eq!(full.volume[k], part.volume[j]);
        assert_eq!(full.tag[k], part.tag[j]);
        assert_eq!(full.velocity[k], part.velocity[j]);
        assert_eq!(
            full.materials[full.material[k] as usize],
            part.materials[part.material[j] as usize]
        );
    }
    let (mf, mp) = (full.total_mass(), part.total_mass());
    assert!(
        (mf - fraction as f64 * mp).abs() < 1e-9 * mf,
        "mass {mf} vs {fraction} x {mp}"
    );
    part.check().unwrap();
}

#[test]
fn half_and_quarter_models_are_exact_subsets() {
    let full = prep(
        "k2000-4.4.toml",
        &["model.symmetry=none", "numerics.dx=0.0125"],
    )
    .set;
    let half = prep(
        "k2000-4.4.toml",
        &["model.symmetry=half", "numerics.dx=0.0125"],
    )
    .set;
    let quarter = prep(
        "k2000-4.4.toml",
        &["model.symmetry=quarter", "numerics.dx=0.0125"],
    )
    .set;
    assert_exact_subset(&full, &half, 2);
    assert_exact_subset(&full, &quarter, 4);
    assert_eq!(half.scene.symmetry_planes.len(), 1);
    assert_eq!(quarter.scene.symmetry_planes.len(), 2);
    // Every rebar particle kind survives the cut.
    for t in [Tag::Concrete, Tag::MainBar, Tag::Stirrup] {
        assert!(quarter.tag.contains(&t), "{t:?}");
    }
    let s800 = prep("s800-3.5.toml", &["model.symmetry=none"]).set;
    let s800q = prep("s800-3.5.toml", &[]).set;
    assert_exact_subset(&s800, &s800q, 4);
}

#[test]
fn a_row_of_particles_on_a_plane_is_refused() {
    let scene = rcsph_exchange::Scene::from_file(
        &workflow("k2000-4.4.toml"),
        &["model.symmetry=quarter".into()],
    )
    .unwrap();
    let e = rcsph_prep::prepare(&scene, "k.toml")
        .err()
        .expect("15 rows across the width: one is on y = 0");
    assert_eq!(e.key, "model.symmetry");
    assert!(e.expected.contains("mirror"), "{e}");
}

/// Bars D13 and D6 at dx = 5, 10, 12.5 mm: E A, fy A and mass of every main bar within 1 % of
/// the real bar, measured from the particle arrays.
#[test]
fn bars_keep_ea_fya_and_mass_within_one_percent() {
    for d in [0.013, 0.006] {
        for dx in [0.005, 0.01, 0.0125] {
            let mut sets = vec![
                format!("numerics.dx={dx}"),
                "model.symmetry=none".to_string(),
            ];
            for i in 0..4 {
                sets.push(format!("beam.bars.{i}.diameter={d}"));
            }
            let refs: Vec<&str> = sets.iter().map(|s| s.as_str()).collect();
            let p = prep("k2000-4.4.toml", &refs);
            let mains: Vec<_> = p
                .rebar
                .iter()
                .filter(|r| r.kind == RebarKind::MainBar)
                .collect();
            assert_eq!(mains.len(), 4);
            let a = PI * d * d / 4.0;
            for r in &mains {
                let ctx = format!("D{} at dx {dx}: {}", d * 1e3, r.label);
                assert!((r.ea_real - 202e9 * a).abs() < 1e-6 * r.ea_real, "{ctx}");
                assert!(
                    r.ea_error().abs() < 0.01,
                    "{ctx}: EA {} vs {}",
                    r.ea,
                    r.ea_real
                );
                assert!(
                    r.fya_error().unwrap().abs() < 0.01,
                    "{ctx}: fyA {:?} vs {:?}",
                    r.fya,
                    r.fya_real
                );
                assert!(
                    r.mass_error().abs() < 0.01,
                    "{ctx}: mass {} vs {}",
                    r.mass,
                    r.mass_real
                );
                assert!((r.mass_real - 7850.0 * a * 2.4).abs() < 1e-9, "{ctx}");
            }
            // Independently of the report, from tags and arrays alone: all main-bar steel has
            // 4 bars' mass and, spread over the length, 4 bars' E A.
            let s = &p.set;
            let (mut mass, mut ea_len) = (0.0, 0.0);
            for k in (0..s.len()).filter(|&k| s.tag[k] == Tag::MainBar) {
                let inst = &s.materials[s.material[k] as usize];
                // The steel part of the cell (a composite cell also holds concrete).
                mass += inst.density() * s.volume[k];
                ea_len += inst.spec.youngs_modulus() * inst.scale * s.volume[k];
            }
            let ctx = format!("D{} at dx {dx}", d * 1e3);
            assert!(
                (mass / (4.0 * 7850.0 * a * 2.4) - 1.0).abs() < 0.01,
                "{ctx}: main-bar mass {mass}"
            );
            assert!(
                (ea_len / 2.4 / (4.0 * 202e9 * a) - 1.0).abs() < 0.01,
                "{ctx}: mean E A {}",
                ea_len / 2.4
            );
        }
    }
}

/// The D6 links of K2000: every leg keeps E A and fy A within 1 %; a link's mass is the real
/// one up to the snapping of its centreline to the lattice (each side moves by at most dx/2,
/// so the perimeter by at most 4 dx).
#[test]
fn links_keep_ea_and_fya_per_leg() {
    for dx in [0.005, 0.01, 0.0125] {
        let p = prep("k2000-4.4.toml", &[&format!("numerics.dx={dx}")]);
        let links: Vec<_> = p
            .rebar
            .iter()
            .filter(|r| r.kind == RebarKind::Stirrup)
            .collect();
        assert_eq!(links.len(), 21, "links at 0, +-0.1, ..., +-1.0");
        let perimeter = 2.0 * ((0.15 - 2.0 * 0.030) + (0.25 - 2.0 * 0.030));
        for r in &links {
            let ctx = format!("dx {dx}: {}", r.label);
            assert!(
                r.ea_error().abs() < 0.01,
                "{ctx}: EA {} vs {}",
                r.ea,
                r.ea_real
            );
            assert!(
                r.fya_error().unwrap().abs() < 0.01,
                "{ctx}: fyA {:?} vs {:?}",
                r.fya,
                r.fya_real
            );
            assert!((r.mass_real - 7850.0 * PI * 0.006f64.powi(2) / 4.0 * perimeter).abs() < 1e-12);
            assert!(
                r.mass_error().abs() <= 4.0 * dx / perimeter + 1e-12,
                "{ctx}: mass {} vs {}",
                r.mass,
                r.mass_real
            );
        }
        // Link particles lie within dx of the centreline rectangle, in the plane of their link.
        let s = &p.set;
        let (yl, zb, zt) = (0.075 - 0.03, 0.03, 0.25 - 0.03);
        for k in (0..s.len()).filter(|&k| s.tag[k] == Tag::Stirrup) {
            let q = s.position[k];
            let dxk = (q[0] / 0.1).round() * 0.1 - q[0];
            assert!(
                dxk.abs() <= dx,
                "link particle {q:?} is {dxk} from its link plane"
            );
            let to_side = (q[1].abs() - yl)
                .abs()
                .min((q[2] - zb).abs())
                .min((q[2] - zt).abs());
            assert!(
                to_side <= dx,
                "link particle {q:?} is {to_side} from the link centreline"
            );
        }
    }
}

/// Bars sit where the scene puts them: the steel centroid of each bar is within dx/sqrt(2) of
/// its axis (the section is picked nearest to the axis, inwards on a tie).
#[test]
fn bars_are_on_their_axes() {
    for dx in [0.005, 0.01, 0.0125] {
        let p = prep(
            "k2000-4.4.toml",
            &[&format!("numerics.dx={dx}"), "model.symmetry=none"],
        );
        let s = &p.set;
        for (y, z) in [(-0.035, 0.04), (0.035, 0.04), (-0.035, 0.21), (0.035, 0.21)] {
            let pts: Vec<[f64; 3]> = (0..s.len())
                .filter(|&k| s.tag[k] == Tag::MainBar)
                .map(|k| s.position[k])
                .filter(|q| (q[1] - y).abs() < 0.02 && (q[2] - z).abs() < 0.02)
                .collect();
            let n = pts.len() as f64;
            let (cy, cz) = (
                pts.iter().map(|q| q[1]).sum::<f64>() / n,
                pts.iter().map(|q| q[2]).sum::<f64>() / n,
            );
            let off = ((cy - y).powi(2) + (cz - z).powi(2)).sqrt();
            assert!(
                off <= dx / 2f64.sqrt() + 1e-12,
                "dx {dx}: bar at ({y}, {z}) has its centroid at ({cy}, {cz})"
            );
            assert!(
                cy.abs() <= y.abs() + 1e-12 && (cz - 0.125).abs() <= (z - 0.125f64).abs() + 1e-12,
                "moved inwards, not into the cover"
            );
        }
    }
}

/// The whole K2000 beam (full model) weighs its nominal mass, concrete plus real steel, within
/// 2 %, also on lattices coarse enough that every bar and link cell is mostly concrete
/// (D6 links at dx = 25 mm have a steel fraction of 0.02-0.05): those cells are composite and
/// keep their concrete. (Cells of scaled steel alone made the beam 11 % light at 25 mm.)
#[test]
fn beam_keeps_its_nominal_mass_with_composite_rebar_cells() {
    for dx in [0.025, 0.0125, 0.01] {
        let p = prep(
            "k2000-4.4.toml",
            &[&format!("numerics.dx={dx}"), "model.symmetry=none"],
        );
        let err = p.full_mass / p.nominal_mass - 1.0;
        // What the cells of steel alone (no matrix) would have weighed, for the record (the set
        // is the full model: no symmetry cut).
        let s = &p.set;
        let matrix: f64 = (0..s.len())
            .filter_map(|k| {
                let inst = &s.materials[s.material[k] as usize];
                inst.matrix
                    .as_ref()
                    .map(|m| (1.0 - inst.scale) * s.scene.materials[m].density() * s.volume[k])
            })
            .sum();
        println!(
            "dx {dx}: full mass {:.4} kg, nominal {:.4} kg, {:+.3} % (steel-only cells: {:+.3} %)",
            p.full_mass,
            p.nominal_mass,
            100.0 * err,
            100.0 * ((p.full_mass - matrix) / p.nominal_mass - 1.0)
        );
        assert!(
            err.abs() < 0.02,
            "dx {dx}: mass {} vs nominal {}",
            p.full_mass,
            p.nominal_mass
        );
        // Every bar and link cell below the steel fraction model.steel_cell_fraction is steel
        // plus the beam's concrete.
        let from = s.scene.model.steel_cell_fraction;
        for k in (0..s.len()).filter(|&k| s.tag[k].is_rebar()) {
            let inst = &s.materials[s.material[k] as usize];
            assert_eq!(
                inst.matrix.as_deref(),
                (inst.scale < from).then_some("concrete"),
                "dx {dx}: {}",
                inst.label()
            );
        }
    }
}

/// `model.steel_cell_fraction` (default 0.3, docs/model.md 9.19): the K2000 D13 bars, steel
/// fraction 0.85 at dx = 12.5 mm, are scaled steel alone by default and composite cells with
/// the fraction at 1 (the reading before 2026-12-21); at 16.7 mm (0.48) they are steel alone by
/// default and composite with the fraction at 0.5 (the default of 2026-12-21), at 25 mm (0.21)
/// composite; the links (at most 0.18) always composite; the bars' E A, fy A and steel mass do
/// not change.
#[test]
fn mostly_steel_cells_are_steel_alone_from_the_steel_cell_fraction() {
    // The distinct (steel fraction, matrix) of the main-bar cells.
    let bars = |p: &rcsph_prep::Prepared| -> Vec<(f64, Option<String>)> {
        let s = &p.set;
        let mut seen: Vec<(f64, Option<String>)> = Vec::new();
        for k in (0..s.len()).filter(|&k| s.tag[k] == Tag::MainBar) {
            let inst = &s.materials[s.material[k] as usize];
            let row = (inst.scale, inst.matrix.clone());
            if !seen.contains(&row) {
                seen.push(row);
            }
        }
        seen
    };
    let bars_ea = |p: &rcsph_prep::Prepared| -> f64 {
        p.rebar
            .iter()
            .filter(|b| b.kind == RebarKind::MainBar)
            .map(|b| b.ea)
            .sum()
    };
    let links_composite = |p: &rcsph_prep::Prepared| {
        let s = &p.set;
        (0..s.len()).filter(|&k| s.tag[k] == Tag::Stirrup).all(|k| {
            let inst = &s.materials[s.material[k] as usize];
            inst.scale < 0.2 && inst.matrix.as_deref() == Some("concrete")
        })
    };
    let at = |dx: &str, extra: &[&str]| {
        let mut set = vec![format!("numerics.dx={dx}")];
        set.extend(extra.iter().map(|s| s.to_string()));
        let refs: Vec<&str> = set.iter().map(|s| s.as_str()).collect();
        prep("k2000-4.4.toml", &refs)
    };
    let default = at("0.0125", &[]);
    let before = at("0.0125", &["model.steel_cell_fraction=1.0"]);
    let coarse = at("0.0166666666666667", &[]);
    let coarse_half = at("0.0166666666666667", &["model.steel_cell_fraction=0.5"]);
    let coarsest = at("0.025", &[]);
    let (d, b, c) = (bars(&default), bars(&before), bars(&coarse));
    let (ch, cc) = (bars(&coarse_half), bars(&coarsest));
    assert_eq!(d.len(), 1, "{d:?}");
    assert!((d[0].0 - 0.8495).abs() < 1e-4 && d[0].1.is_none(), "{d:?}");
    assert_eq!(b.len(), 1, "{b:?}");
    assert!(
        b[0].0 == d[0].0 && b[0].1.as_deref() == Some("concrete"),
        "{b:?}"
    );
    assert_eq!(bars_ea(&default), bars_ea(&before), "E A of the bars");
    assert_eq!(c.len(), 1, "{c:?}");
    assert!((c[0].0 - 0.4778).abs() < 1e-4 && c[0].1.is_none(), "{c:?}");
    assert_eq!(ch.len(), 1, "{ch:?}");
    assert!(
        ch[0].0 == c[0].0 && ch[0].1.as_deref() == Some("concrete"),
        "{ch:?}"
    );
    assert_eq!(bars_ea(&coarse), bars_ea(&coarse_half), "E A of the bars");
    assert_eq!(cc.len(), 1, "{cc:?}");
    assert!(
        cc[0].0 < 0.3 && cc[0].1.as_deref() == Some("concrete"),
        "{cc:?}"
    );
    for p in [&default, &before, &coarse, &coarse_half, &coarsest] {
        assert!(links_composite(p));
    }
}

/// A Cowper-Symonds law on bars one steel-alone particle across is the case in which that
/// option parted the K2000 beam's bars at mid-span (docs/model.md 22): prep says so for each
/// such bar, at 16.7, 12.5 and 10 mm, with the artificial stress and without the bars'
/// hourglass springs; at 25 mm (composite cells), without the law, and with the springs in the
/// artificial stress's place (which kept those bars whole) it says nothing.
#[test]
fn a_rate_law_on_one_particle_bars_is_noted() {
    // The law with the artificial stress and no springs, the case that parted the bars; the
    // same with the springs; no law (`KEY=` removes the scene's keys, if it has them).
    let cs = [
        "materials.steel.cowper_symonds_c=40.4",
        "materials.steel.cowper_symonds_p=5",
    ];
    let no_cs = [
        "materials.steel.cowper_symonds_c=",
        "materials.steel.cowper_symonds_p=",
    ];
    let noted = |dx: &str, law: bool, springs: bool| {
        let mut set = vec![
            format!("numerics.dx={dx}"),
            format!("model.artificial_stress={}", !springs),
            format!("model.bar_hourglass={}", if springs { 1.0 } else { 0.0 }),
        ];
        set.extend(if law { cs } else { no_cs }.iter().map(|s| s.to_string()));
        let refs: Vec<&str> = set.iter().map(|s| s.as_str()).collect();
        let p = prep("k2000-4.4.toml", &refs);
        p.notes
            .iter()
            .filter(|n| n.contains("Cowper-Symonds") && n.starts_with("beam.bars["))
            .count()
    };
    assert_eq!(noted("0.0166666666666667", true, false), 4);
    assert_eq!(noted("0.0125", true, false), 4);
    assert_eq!(noted("0.01", true, false), 4);
    assert_eq!(noted("0.025", true, false), 0);
    assert_eq!(noted("0.0166666666666667", false, false), 0);
    assert_eq!(noted("0.01", true, true), 0);
}
