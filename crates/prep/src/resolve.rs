//! Fills in what a scene leaves implicit, so the solver reads one explicit scene:
//! - a beam without `[[supports]]` gets two cylinder rollers (default radius, uplift free) with
//!   their tops at `x = +-span/2, z = 0`;
//! - an impactor without `position` starts with its lowest point on the top face at mid-span,
//!   `(0, 0, depth)`;
//! - `model.symmetry = "half"` adds the plane x = 0 keeping x >= 0, `"quarter"` also y = 0
//!   keeping y >= 0, to `symmetry_planes` (deduplicated, so resolving twice changes nothing).

use rcsph_exchange::scene::{Axis, Side, Support, Symmetry, SymmetryPlane};
use rcsph_exchange::Scene;

/// A support with every serde default except its position, so the defaults live in one place.
fn default_support(position: [f64; 3]) -> Support {
    let mut t = toml::Table::new();
    t.insert(
        "position".into(),
        toml::Value::Array(position.iter().map(|&v| toml::Value::Float(v)).collect()),
    );
    toml::Value::Table(t)
        .try_into()
        .expect("a support needs only its position")
}

pub fn resolve(scene: &Scene) -> Scene {
    let mut s = scene.clone();
    if let Some(b) = &s.beam {
        if s.supports.is_empty() {
            s.supports = vec![
                default_support([-0.5 * b.span, 0.0, 0.0]),
                default_support([0.5 * b.span, 0.0, 0.0]),
            ];
        }
        if let Some(imp) = &mut s.impactor {
            if imp.position.is_none() {
                imp.position = Some([0.0, 0.0, b.depth]);
            }
        }
    }
    let x0 = SymmetryPlane {
        axis: Axis::X,
        at: 0.0,
        keep: Side::Positive,
    };
    let y0 = SymmetryPlane {
        axis: Axis::Y,
        at: 0.0,
        keep: Side::Positive,
    };
    let implied: &[SymmetryPlane] = match s.model.symmetry {
        Symmetry::None => &[],
        Symmetry::Half => &[x0],
        Symmetry::Quarter => &[x0, y0],
    };
    for p in implied {
        if !s.symmetry_planes.contains(p) {
            s.symmetry_planes.push(*p);
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shorthand_planes_are_added_once() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../workflows/k2000-4.4.toml");
        let mut scene = Scene::from_file(&path, &["model.symmetry=quarter".into()]).unwrap();
        // An explicit plane equal to one the shorthand implies is not doubled.
        scene.symmetry_planes.push(SymmetryPlane {
            axis: Axis::X,
            at: 0.0,
            keep: Side::Positive,
        });
        let once = resolve(&scene);
        assert_eq!(once.symmetry_planes.len(), 2);
        assert_eq!(resolve(&once), once, "resolving is idempotent");
        assert_eq!(
            once.impactor.as_ref().unwrap().position,
            Some([0.0, 0.0, 0.25])
        );
        assert_eq!(
            once.supports, scene.supports,
            "given supports are kept as they are"
        );
    }
}
