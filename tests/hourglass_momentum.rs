//! The bars' hourglass springs (`model.bar_hourglass`, docs/model.md 24) keep momentum in a
//! beam with links, as a user runs it: the z-impulse balance of the whole system closes.
//!
//! A link's vertical and horizontal legs are steel of one tag but of two material instances
//! with two axes. Until 2026-12-24 the springs grouped bar particles by tag, so a pair across a
//! corner of a link was along one particle's axis and not the other's: one side felt a spring,
//! the other not, a force without its reaction. In this scene that left the system's momentum
//! 2.10 N s (3.05 % of the impactor's momentum change) off its impulses by 8 ms, and the 16.7 mm
//! K2000 half model 634 N s by 40 ms; per instance it is 0.065 N s (0.10 %), the trapezoid sums'
//! error (0.082 N s, 0.13 %, with the springs off). The solver's own balance (`momentum_residual_z_n_s`
//! of summary.json, kept in half kicks) closes to round-off instead.

use rcsph_e2e::*;

#[test]
fn the_springs_keep_momentum_in_a_beam_with_links() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p.bin");
    let scene = root().join("tests/scenes/small-beam-links.toml");
    run_ok(
        "rcsph-prep",
        &[
            scene.to_str().unwrap(),
            "-o",
            p.to_str().unwrap(),
            "--set",
            "numerics.dx=0.0125",
            "--set",
            "model.bar_hourglass=1",
        ],
    );
    let run = dir.path().join("run");
    run_ok(
        "rcsph-solve",
        &[
            p.to_str().unwrap(),
            "-o",
            run.to_str().unwrap(),
            "--end-time",
            "0.008",
            "--threads",
            "2",
            "--quiet",
        ],
    );
    let set = rcsph_exchange::codec::read_file(rcsph_exchange::FileKind::ParticleSet, &p).unwrap();
    let b = impulse_balance(&run, &set);
    println!("{b:?}");
    // The solver's own z balance, kept in half kicks (summary.json): round-off here (1.5e-13 N s
    // measured at 8 ms); the grouping by tag left -0.577 N s at 4 ms and a warning.
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    let zres = summary["momentum_residual_z_n_s"]
        .as_f64()
        .expect("momentum residual");
    println!("momentum_residual_z_n_s {zres:.3e}");
    assert!(
        zres.abs() < 1e-9 * b.impactor_dp.abs(),
        "z momentum residual {zres} N s"
    );
    assert_eq!(
        summary["warnings"].as_array().map(Vec::len),
        Some(0),
        "{summary}"
    );
    assert!(
        b.impactor_residual.abs() < 0.01 * b.impactor_dp.abs(),
        "impactor impulse off by {} N s",
        b.impactor_residual
    );
    assert!(
        b.system_residual.abs() < 0.005 * b.impactor_dp.abs(),
        "system momentum off its impulses by {} N s (impactor dp {} N s)",
        b.system_residual,
        b.impactor_dp
    );
}
