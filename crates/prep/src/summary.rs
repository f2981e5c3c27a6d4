//! The text prep prints after building: particles by material and tag, total mass against the
//! specimen's nominal mass, and for each bar its discretised `E A`, `fy A` and mass against the
//! real bar (links summarised as one line per link size).

use crate::rebar::{RebarKind, RebarReport};
use crate::Prepared;
use rcsph_exchange::scene::{Axis, Side};
use rcsph_exchange::Tag;
use std::collections::BTreeMap;
use std::fmt::Write;

/// A mass with six significant digits, whatever its size.
fn kg(m: f64) -> String {
    if m.abs() >= 0.1 || m == 0.0 {
        format!("{m:.4} kg")
    } else {
        format!("{m:.5e} kg")
    }
}

fn pct(e: f64) -> String {
    format!("{:+.2} %", 100.0 * e)
}

/// Engineering notation with a unit: 26.8 MN, 4.86 kN.
fn eng(v: f64, unit: &str) -> String {
    let (s, p) = match v.abs() {
        a if a >= 1e9 => (v / 1e9, "G"),
        a if a >= 1e6 => (v / 1e6, "M"),
        a if a >= 1e3 => (v / 1e3, "k"),
        _ => (v, ""),
    };
    format!("{s:.4} {p}{unit}")
}

/// The line a material instance is counted under: `steel (von_mises)`, and for composite
/// rebar cells `steel (von_mises) + concrete` (their mass includes the cell's concrete).
fn group(inst: &rcsph_exchange::MaterialInstance) -> String {
    let own = format!("{} ({})", inst.name, inst.spec.model_name());
    match &inst.matrix {
        Some(m) => format!("{own} + {m}"),
        None => own,
    }
}

pub fn render(p: &Prepared) -> String {
    let set = &p.set;
    let sc = &set.scene;
    let mut out = String::new();
    let w = &mut out;
    if !sc.title.is_empty() {
        let _ = writeln!(w, "scene: {}", sc.title);
    }
    let _ = writeln!(
        w,
        "lattice: dx = {} m, h = {} dx; {} particles in the full model",
        sc.numerics.dx, sc.numerics.eta, p.full_count
    );
    if sc.symmetry_planes.is_empty() {
        let _ = writeln!(w, "symmetry: none");
    } else {
        let planes: Vec<String> = sc
            .symmetry_planes
            .iter()
            .map(|pl| {
                let a = match pl.axis {
                    Axis::X => "x",
                    Axis::Y => "y",
                    Axis::Z => "z",
                };
                let k = if pl.keep == Side::Positive {
                    ">="
                } else {
                    "<="
                };
                format!("keep {a} {k} {}", pl.at)
            })
            .collect();
        let _ = writeln!(
            w,
            "symmetry: {} -> {} particles kept",
            planes.join(", "),
            set.len()
        );
    }

    let _ = writeln!(w, "particles by material (kept):");
    let mut by_mat: BTreeMap<String, (usize, usize, f64)> = BTreeMap::new();
    for (k, &m) in set.material.iter().enumerate() {
        let inst = &set.materials[m as usize];
        let e = by_mat.entry(group(inst)).or_default();
        e.0 += 1;
        e.2 += set.mass[k];
    }
    for inst in &set.materials {
        by_mat.entry(group(inst)).or_default().1 += 1;
    }
    for (name, (n, inst, m)) in &by_mat {
        let _ = writeln!(
            w,
            "  {name:<24} {n:>9} particles {:>14}  ({inst} material instance{})",
            kg(*m),
            if *inst == 1 { "" } else { "s" }
        );
    }
    let _ = writeln!(w, "particles by tag (kept):");
    for t in Tag::ALL {
        let n = set.tag.iter().filter(|&&x| x == t).count();
        if n > 0 {
            let _ = writeln!(w, "  {:<24} {n:>9}", t.name());
        }
    }
    if sc.model.body_interaction == rcsph_exchange::scene::BodyInteraction::Contact {
        // The bodies the solver will keep apart by contact (docs/model.md 17).
        let mut count = vec![0usize; sc.bodies.len() + 1];
        for p in &set.position {
            count[sc.body_of(p) as usize] += 1;
        }
        let _ = writeln!(w, "bodies (kept), meeting by contact:");
        if sc.beam.is_some() || count[0] > 0 {
            let _ = writeln!(w, "  {:<24} {:>9}", "beam", count[0]);
        }
        for (i, b) in sc.bodies.iter().enumerate() {
            let name = if b.name.is_empty() {
                format!("bodies[{i}]")
            } else {
                format!("bodies[{i}] \"{}\"", b.name)
            };
            let _ = writeln!(w, "  {name:<24} {:>9}", count[i + 1]);
        }
    }
    let _ = writeln!(
        w,
        "mass: full model {} against the nominal {} ({}); kept {}",
        kg(p.full_mass),
        kg(p.nominal_mass),
        pct(p.full_mass / p.nominal_mass - 1.0),
        kg(set.total_mass())
    );
    if !p.rebar.is_empty() {
        let _ = writeln!(
            w,
            "rebar (full model): each bar and link leg has its own steel instance with scale = A_bar / (n dx^2),\n\
             \x20 n = particles in its cross-section; E, strengths and density of the steel are scaled, so E A, fy A\n\
             \x20 and steel mass per length are the real bar's. Where scale < {} (model.steel_cell_fraction) the\n\
             \x20 rest of each cell is the beam's concrete, bonded to the steel (composite particle: stress, density\n\
             \x20 and stiffness by the rule of mixtures); from it on the cell is scaled steel alone. EA and fyA:\n\
             \x20 weakest cross-section; mass: the steel part.",
            sc.model.steel_cell_fraction
        );
        let _ = writeln!(
            w,
            "  {:<22} {:>6} {:>5} {:>8}   {:<34} {:<34} mass: lattice / real",
            "bar", "D (mm)", "n", "scale", "E A: lattice / real", "fy A: lattice / real",
        );
        let line = |w: &mut String,
                    label: &str,
                    r: &RebarReport,
                    n: String,
                    scale: String,
                    mass: (f64, f64)| {
            let fya = match (r.fya, r.fya_real) {
                (Some(a), Some(b)) => {
                    format!("{} / {} ({})", eng(a, "N"), eng(b, "N"), pct(a / b - 1.0))
                }
                _ => "(elastic)".to_string(),
            };
            let _ = writeln!(
                w,
                "  {:<22} {:>6.1} {:>5} {:>8}   {:<34} {:<34} {} / {} ({})",
                label,
                r.diameter * 1e3,
                n,
                scale,
                format!(
                    "{} / {} ({})",
                    eng(r.ea, "N"),
                    eng(r.ea_real, "N"),
                    pct(r.ea_error())
                ),
                fya,
                kg(mass.0),
                kg(mass.1),
                pct(mass.0 / mass.1 - 1.0)
            );
        };
        for r in p.rebar.iter().filter(|r| r.kind == RebarKind::MainBar) {
            line(
                w,
                &r.label,
                r,
                r.n_section.0.to_string(),
                format!("{:.4}", r.scale.0),
                (r.mass, r.mass_real),
            );
        }
        let links: Vec<&RebarReport> = p
            .rebar
            .iter()
            .filter(|r| r.kind == RebarKind::Stirrup)
            .collect();
        if let Some(first) = links.first() {
            // Summarise the links: weakest leg over all links, total mass.
            let weakest = links
                .iter()
                .min_by(|a, b| a.ea.total_cmp(&b.ea))
                .expect("non-empty");
            let weakest_fy = links
                .iter()
                .filter_map(|r| r.fya)
                .fold(f64::INFINITY, f64::min);
            let n = format!(
                "{}-{}",
                links.iter().map(|r| r.n_section.0).min().unwrap_or(0),
                links.iter().map(|r| r.n_section.1).max().unwrap_or(0)
            );
            let s = format!(
                "{:.3}-{:.3}",
                links
                    .iter()
                    .map(|r| r.scale.0)
                    .fold(f64::INFINITY, f64::min),
                links.iter().map(|r| r.scale.1).fold(0.0, f64::max)
            );
            let mut agg = (*weakest).clone();
            agg.fya = first.fya.map(|_| weakest_fy);
            let mass = (
                links.iter().map(|r| r.mass).sum(),
                links.iter().map(|r| r.mass_real).sum(),
            );
            line(
                w,
                &format!("{} links (all legs)", links.len()),
                &agg,
                n,
                s,
                mass,
            );
        }
    }
    for n in &p.notes {
        let _ = writeln!(w, "note: {n}");
    }
    out
}
