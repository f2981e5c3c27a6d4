//! Every workflow and verification scene parses, round-trips through TOML, and preps into a
//! consistent particle set whose resolved scene is itself a fixed point of resolution.

mod common;

use common::*;
use rcsph_exchange::codec::{self, FileKind};
use rcsph_exchange::{ParticleSet, Scene, Tag};

#[test]
fn every_workflow_round_trips_through_toml() {
    let files = all_workflows();
    assert!(
        files.len() >= 6,
        "k2000, s800 and the four verification scenes: {files:?}"
    );
    for f in files {
        let s = Scene::from_file(&f, &[]).unwrap_or_else(|e| panic!("{e}"));
        let text = s.to_toml_string();
        let back = Scene::from_toml_str(&text, "round trip", &[])
            .unwrap_or_else(|e| panic!("{}: {e}\n{text}", f.display()));
        assert_eq!(s, back, "{}", f.display());
    }
}

#[test]
fn every_workflow_preps_and_its_particle_set_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    for f in all_workflows() {
        let name = f.display().to_string();
        let s = Scene::from_file(&f, &[]).unwrap();
        let p = rcsph_prep::prepare(&s, &name).unwrap_or_else(|e| panic!("{e}"));
        let set = &p.set;
        set.check().unwrap();
        assert!(!set.is_empty(), "{name}");
        assert!(set.mass.iter().all(|&m| m > 0.0 && m.is_finite()), "{name}");
        assert!(
            set.velocity.iter().flatten().all(|v| v.is_finite()),
            "{name}"
        );
        // Within 4 % of the nominal mass (the coarse K2000 links and round bodies cost most).
        assert!(
            (p.full_mass / p.nominal_mass - 1.0).abs() < 0.04,
            "{name}: {} vs {}",
            p.full_mass,
            p.nominal_mass
        );
        // The resolved scene is explicit: resolving again changes nothing, and it is valid TOML.
        let resolved = &set.scene;
        assert_eq!(&rcsph_prep::resolve::resolve(resolved), resolved, "{name}");
        let again = Scene::from_toml_str(&resolved.to_toml_string(), "resolved", &[]).unwrap();
        assert_eq!(&again, resolved, "{name}");
        if resolved.beam.is_some() {
            assert!(
                resolved.supports.len() >= 2
                    && resolved.impactor.as_ref().unwrap().position.is_some(),
                "{name}"
            );
        }
        let path = dir.path().join("p.bin");
        codec::write_file(FileKind::ParticleSet, &path, set).unwrap();
        let back: ParticleSet = codec::read_file(FileKind::ParticleSet, &path).unwrap();
        assert_eq!(&back, set, "{name}");
        // And the summary names what a user checks.
        let text = rcsph_prep::summary::render(&p);
        assert!(text.contains("mass: full model"), "{text}");
        if resolved.beam.is_some() {
            assert!(
                text.contains("E A: lattice / real") && text.contains("links"),
                "{text}"
            );
        }
    }
}

#[test]
fn beam_without_supports_gets_rollers_at_the_span_ends_and_the_impactor_on_top() {
    let text = std::fs::read_to_string(workflow("s800-3.5.toml")).unwrap();
    let cut = text.find("[[supports]]").unwrap();
    let s = Scene::from_toml_str(&text[..cut], "s800 without supports", &[]).unwrap();
    assert!(s.supports.is_empty() && s.impactor.as_ref().unwrap().position.is_none());
    let set = rcsph_prep::prepare(&s, "s800").unwrap().set;
    let sup: Vec<[f64; 3]> = set.scene.supports.iter().map(|s| s.position).collect();
    assert_eq!(sup, vec![[-0.4, 0.0, 0.0], [0.4, 0.0, 0.0]]);
    assert!(set
        .scene
        .supports
        .iter()
        .all(|s| s.radius == 0.025 && s.uplift == rcsph_exchange::scene::Uplift::Free));
    assert_eq!(
        set.scene.impactor.as_ref().unwrap().position,
        Some([0.0, 0.0, 0.1])
    );
    // Beam particles start at rest: the impactor's speed is the rigid body's.
    assert!(set.velocity.iter().all(|v| *v == [0.0; 3]));
}

/// The oscillating plate starts in its first cantilever mode: each particle's v_z is the mode
/// shape of Gray et al. (2001) at its x, clamped particles at rest; the shape is 1 at the tip.
#[test]
fn oscillating_plate_starts_in_its_mode_shape() {
    let p = prep("verification/oscillating-plate.toml", &[]);
    let s = &p.set;
    let (l, vf) = (0.2f64, 0.01);
    let c0 = (2.0e6f64 / (3.0 * (1.0 - 2.0 * 0.3975) * 1000.0)).sqrt();
    let k = 1.875 / l;
    let kl = k * l;
    let (m, n) = (kl.sin() + kl.sinh(), kl.cos() + kl.cosh());
    let q = 2.0 * (kl.cos() * kl.sinh() - kl.sin() * kl.cosh());
    let shape =
        |x: f64| (m * ((k * x).cos() - (k * x).cosh()) - n * ((k * x).sin() - (k * x).sinh())) / q;
    assert!((shape(l) - 1.0).abs() < 1e-3, "tip value {}", shape(l));
    assert!((c0 - 57.03).abs() < 0.01);
    let mut clamped = 0;
    for i in 0..s.len() {
        let x = s.position[i][0];
        if s.tag[i] == Tag::Clamped {
            clamped += 1;
            assert!(x < 0.0 && s.velocity[i] == [0.0; 3]);
        } else {
            let want = vf * c0 * shape(x);
            assert!(
                (s.velocity[i][2] - want).abs() < 1e-12 * (vf * c0),
                "x = {x}: {} vs {want}",
                s.velocity[i][2]
            );
            assert_eq!((s.velocity[i][0], s.velocity[i][1]), (0.0, 0.0));
        }
    }
    assert_eq!(clamped, 25 * 4 * 10, "x in [-0.05, 0]: 25 layers of 4 x 10");
    assert_eq!(s.len(), 125 * 4 * 10);
    assert_eq!(s.scene.symmetry_planes.len(), 2);
}

#[test]
fn verification_bodies_have_their_initial_velocities() {
    let rings = prep("verification/colliding-rings.toml", &[]).set;
    let p: [f64; 3] = (0..rings.len()).fold([0.0; 3], |a, i| {
        [0, 1, 2].map(|c| a[c] + rings.mass[i] * rings.velocity[i][c])
    });
    let m = rings.total_mass();
    assert!(
        p.iter().all(|c| c.abs() < 1e-12 * m * 237.9),
        "zero total momentum: {p:?}"
    );
    assert!(
        rings
            .position
            .iter()
            .zip(&rings.velocity)
            .all(|(x, v)| (x[0] < 0.0) == (v[0] > 0.0)),
        "they approach"
    );
    let taylor = prep("verification/taylor-bar.toml", &[]).set;
    assert!(taylor.velocity.iter().all(|v| *v == [0.0, 0.0, -227.0]));
    assert!(taylor
        .position
        .iter()
        .all(|q| q[0] > 0.0 && q[1] > 0.0 && q[2] > 0.0));
    let bar = prep("verification/elastic-bar.toml", &[]).set;
    let driven = (0..bar.len())
        .filter(|&i| bar.tag[i] == Tag::Clamped)
        .count();
    assert_eq!(driven, 2 * 8 * 8, "two layers of 8 x 8 driven at 1 m/s");
    assert!((0..bar.len())
        .all(|i| (bar.tag[i] == Tag::Clamped) == (bar.velocity[i] == [1.0, 0.0, 0.0])));
}

/// With contact between bodies the summary counts the particles of each body the solver keeps
/// apart (`Scene::body_of`): the half beam and the half of the steel box above it.
#[test]
fn summary_counts_the_bodies_that_meet_by_contact() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/scenes/small-beam-particle-impactor.toml");
    let s = Scene::from_file(&path, &[]).unwrap();
    let p = rcsph_prep::prepare(&s, "small-beam-particle-impactor.toml").unwrap();
    let text = rcsph_prep::summary::render(&p);
    // 1.0 x 0.1 x 0.1 m at dx = 20 mm, half kept: 25 x 5 x 5; the box 2 x 5 x 40 of 4 x 5 x 40.
    assert!(
        text.contains("bodies (kept), meeting by contact:"),
        "{text}"
    );
    assert!(
        text.contains(&format!("  {:<24} {:>9}", "beam", 625)),
        "{text}"
    );
    assert!(
        text.contains(&format!("  {:<24} {:>9}", "bodies[0] \"impactor\"", 400)),
        "{text}"
    );
    let bodies: Vec<u16> = p
        .set
        .position
        .iter()
        .map(|x| p.set.scene.body_of(x))
        .collect();
    assert!(bodies
        .iter()
        .zip(&p.set.tag)
        .all(|(&b, &t)| (b == 1) == (t == Tag::Body)));
}
