//! Property: whatever numbers a user puts in a beam scene, prep returns a particle set or a
//! SceneError, never panics; a set it returns is consistent and keeps the symmetry subset.

mod common;

use common::*;
use proptest::prelude::*;
use rcsph_exchange::Scene;

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    #[test]
    fn random_beam_overrides_give_a_set_or_an_error(
        dx in prop::sample::select(vec![0.005, 0.0075, 0.01, 0.0125, 0.015, 0.02, 0.025, 0.03]),
        sym in prop::sample::select(vec!["none", "half", "quarter"]),
        y in -0.07f64..0.0,
        z in 0.0f64..0.12,
        d in 0.002f64..0.025,
        cover in 0.0f64..0.04,
        spacing in 0.02f64..0.25,
        width in prop::sample::select(vec![0.12, 0.15, 0.16, 0.2]),
    ) {
        let sets: Vec<String> = vec![
            format!("numerics.dx={dx}"),
            format!("model.symmetry={sym}"),
            format!("beam.bars.0.y={y}"),
            format!("beam.bars.0.z={z}"),
            format!("beam.bars.0.diameter={d}"),
            format!("beam.stirrups.cover={cover}"),
            format!("beam.stirrups.spacing={spacing}"),
            format!("beam.width={width}"),
        ];
        let path = workflow("k2000-4.4.toml");
        let outcome = Scene::from_file(&path, &sets).and_then(|s| rcsph_prep::prepare(&s, "k.toml"));
        match outcome {
            Ok(p) => {
                prop_assert!(p.set.check().is_ok());
                prop_assert!(!p.set.is_empty());
                let planes = &p.set.scene.symmetry_planes;
                prop_assert!(p.set.position.iter().all(|q| planes.iter().all(|pl| pl.keeps(q))));
                let frac = match sym { "half" => 2.0, "quarter" => 4.0, _ => 1.0 };
                prop_assert!((p.full_count as f64 / p.set.len() as f64 - frac).abs() < 1e-12);
            }
            Err(e) => {
                prop_assert!(!e.key.is_empty() || !e.expected.is_empty());
                prop_assert!(e.file == "k.toml" || e.file.contains("k2000") || e.file == "--set", "{}", e);
            }
        }
    }
}
