//! `rcsph-solve scene FILE`: the scene a particle set or a checkpoint was made from, as a user
//! reads it to see what settings made a run. The printed TOML is the resolved scene, so prepping
//! it again gives the same particle set byte for byte; a run's checkpoint prints the same scene;
//! a file of another kind is refused naming it and the kinds accepted.

use rcsph_e2e::*;

#[test]
fn a_runs_scene_preps_to_the_same_particle_set() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).display().to_string();
    let scene = root()
        .join("workflows/k2000-4.4.toml")
        .display()
        .to_string();
    // Settings away from the scene file's, so the check is not one of defaults.
    run_ok(
        "rcsph-prep",
        &[
            &scene,
            "-o",
            &path("p.bin"),
            "--set",
            "numerics.dx=0.025",
            "--set",
            "materials.steel.yield_stress=457.5e6",
            "--set",
            "impactor.velocity=3.111",
            "--set",
            "numerics.end_time=0.0002",
            "--set",
            "output.checkpoint_every=0.0001",
        ],
    );
    let printed = run_ok("rcsph-solve", &["scene", &path("p.bin")]).stdout;
    let text = String::from_utf8(printed).unwrap();
    assert!(text.contains("yield_stress = 457500000.0"), "{text}");
    assert!(text.contains("velocity = 3.111"), "{text}");
    std::fs::write(path("s.toml"), &text).unwrap();
    run_ok("rcsph-prep", &[&path("s.toml"), "-o", &path("q.bin")]);
    assert!(
        std::fs::read(path("p.bin")).unwrap() == std::fs::read(path("q.bin")).unwrap(),
        "the printed scene preps to another particle set"
    );

    run_ok(
        "rcsph-solve",
        &[
            &path("p.bin"),
            "-o",
            &path("run"),
            "--threads",
            "1",
            "--quiet",
        ],
    );
    let mut checkpoints: Vec<_> = std::fs::read_dir(dir.path().join("run/checkpoints"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    checkpoints.sort();
    let last = checkpoints.last().unwrap().display().to_string();
    let from_checkpoint = run_ok("rcsph-solve", &["scene", &last]).stdout;
    assert_eq!(String::from_utf8(from_checkpoint).unwrap(), text);

    let frame = path("run/frames/frame_000000.bin");
    let refused = run("rcsph-solve", &["scene", &frame]);
    assert_eq!(refused.status.code(), Some(2));
    let e = String::from_utf8_lossy(&refused.stderr);
    assert!(
        e.contains("frame_000000.bin") && e.contains("state frame") && e.contains("particle set"),
        "{e}"
    );
}
