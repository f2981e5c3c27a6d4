//! A particle set, with its embedded scene and material specs, survives the binary codec
//! exactly. (bincode is not self-describing: the scene's tagged enums and optional keys would
//! not decode without the TOML-text embedding in `particles.rs`.)

use rcsph_exchange::codec::{decode, encode, FileKind};
use rcsph_exchange::particles::NO_CLAMP;
use rcsph_exchange::{MaterialInstance, ParticleSet, Scene, Tag};
use std::path::Path;

#[test]
fn particle_set_with_scene_round_trips_exactly() {
    let k2000 = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../workflows/k2000-4.4.toml");
    let scene = Scene::from_file(&k2000, &[]).unwrap();
    let materials: Vec<MaterialInstance> = scene
        .materials
        .iter()
        .enumerate()
        .map(|(i, (name, spec))| MaterialInstance {
            name: name.clone(),
            spec: spec.clone(),
            // Steel (i = 1) as a composite cell: fraction below 1, concrete as matrix.
            scale: if i == 1 { 0.0226 } else { 1.0 + i as f64 / 3.0 },
            matrix: (i == 1).then(|| "concrete".to_string()),
            bar_axis: (i == 1).then_some([0.0, 0.0, 1.0]),
        })
        .collect();
    let n = 7;
    let set = ParticleSet {
        scene,
        materials,
        position: (0..n)
            .map(|i| [i as f64 * 0.1, -1.0 / 3.0, 1e-300])
            .collect(),
        velocity: vec![[0.0, 0.0, -4.4]; n],
        volume: vec![1e-6; n],
        mass: vec![2350e-6; n],
        material: (0..n).map(|i| (i % 2) as u16).collect(),
        tag: (0..n).map(|i| Tag::ALL[i % 5]).collect(),
        clamp: vec![NO_CLAMP; n],
    };
    set.check().unwrap();
    let bytes = encode(FileKind::ParticleSet, &set).unwrap();
    let back: ParticleSet = decode(FileKind::ParticleSet, &bytes, Path::new("p.bin")).unwrap();
    assert_eq!(back, set);
}
