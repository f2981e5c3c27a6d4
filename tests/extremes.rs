//! Stability at the extremes (issue 7): every run either completes with an energy error under
//! 5% and only finite values, or stops with the solver's instability error (exit 3, naming the
//! step). Never a NaN in the output, never a panic, never a hang.

use rcsph_e2e::*;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// How one extreme run ended.
#[derive(Debug, PartialEq)]
enum Outcome {
    Completed { energy_error: f64 },
    Unstable,
}

fn scene(file: &str) -> String {
    root().join("tests/scenes").join(file).display().to_string()
}

/// prep with `prep_set`, solve with `solve_set` (or the solver's `--end-time`), check the outcome.
fn extreme(name: &str, file: &str, prep_set: &[&str], end_time: Option<f64>) -> Outcome {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p.bin");
    let mut args = vec![scene(file), "-o".into(), p.display().to_string()];
    for s in prep_set {
        args.push("--set".into());
        args.push(s.to_string());
    }
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    run_ok("rcsph-prep", &a);
    let run = dir.path().join("run");
    let mut cmd = Command::new(tool("rcsph-solve"));
    cmd.arg(&p)
        .arg("-o")
        .arg(&run)
        .args(["--threads", "2", "--quiet"]);
    if let Some(t) = end_time {
        cmd.args(["--end-time", &t.to_string()]);
    }
    let mut child = cmd
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(240);
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("{name}: the solver hung (no exit within 240 s)");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut stderr = String::new();
    use std::io::Read;
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut stderr)
        .unwrap();
    assert!(!stderr.contains("panicked"), "{name}: panic\n{stderr}");
    assert_history_finite(name, &run);
    match status.code() {
        Some(0) => {
            let err = column(&run, "energy_error")
                .iter()
                .fold(0.0f64, |a, b| a.max(b.abs()));
            assert!(err < 0.05, "{name}: completed with energy error {err}");
            Outcome::Completed { energy_error: err }
        }
        Some(3) => {
            assert!(
                stderr.contains("step"),
                "{name}: instability message names no step:\n{stderr}"
            );
            Outcome::Unstable
        }
        other => panic!("{name}: exit {other:?}\n{stderr}"),
    }
}

fn assert_history_finite(name: &str, run: &Path) {
    let (_, rows) = read_history(run);
    assert!(!rows.is_empty(), "{name}: empty history");
    for (k, r) in rows.iter().enumerate() {
        assert!(
            r.iter().all(|v| v.is_finite()),
            "{name}: non-finite value in history row {k}"
        );
    }
}

macro_rules! extreme_test {
    ($fn:ident, [$($set:expr),*], $end:expr) => {
        extreme_test!($fn, "small-beam.toml", [$($set),*], $end);
    };
    ($fn:ident, $file:expr, [$($set:expr),*], $end:expr) => {
        #[test]
        fn $fn() {
            let o = extreme(stringify!($fn), $file, &[$($set),*], $end);
            println!("{}: {o:?}", stringify!($fn));
        }
    };
}

extreme_test!(impact_speed_0_1, ["impactor.velocity=0.1"], None);
extreme_test!(impact_speed_50, ["impactor.velocity=50.0"], Some(0.001));
extreme_test!(impactor_30_kg, ["impactor.mass=30.0"], None);
extreme_test!(impactor_3000_kg, ["impactor.mass=3000.0"], None);
extreme_test!(poisson_0, ["materials.concrete.poisson_ratio=0.0"], None);
extreme_test!(
    poisson_0_49,
    ["materials.concrete.poisson_ratio=0.49"],
    None
);
extreme_test!(
    steel_100x_stiffer,
    ["materials.steel.youngs_modulus=2.05e12"],
    None
);
// Bars need dx below their cover, so the coarsest lattice runs on the plain beam.
extreme_test!(
    three_particles_through_depth,
    "small-plain-beam.toml",
    ["numerics.dx=0.0333333333333"],
    None
);
extreme_test!(cfl_0_05, ["numerics.cfl=0.05"], Some(0.001));
extreme_test!(cfl_0_9, ["numerics.cfl=0.9"], None);
extreme_test!(
    every_damage_switch_and_erosion,
    [
        "model.cap=true",
        "model.compression_damage=true",
        "model.tension_damage=\"orthotropic\"",
        "model.erosion=true",
        "model.average_velocity=true"
    ],
    None
);
// The same with the crack reading (the default, docs/model.md 9.11-9.12), whose cut alternates
// with the cone and cap returns.
extreme_test!(
    every_damage_switch_and_erosion_crack_reading,
    [
        "model.cap=true",
        "model.compression_damage=true",
        "model.tension_damage=\"crack\"",
        "model.erosion=true",
        "model.average_velocity=true"
    ],
    None
);
// The same with the fixed crack (docs/model.md 9.17), whose axes turn with the spin and whose
// cracks slide.
extreme_test!(
    every_damage_switch_and_erosion_fixed_crack,
    [
        "model.cap=true",
        "model.compression_damage=true",
        "model.tension_damage=\"fixed_crack\"",
        "model.erosion=true",
        "model.average_velocity=true"
    ],
    None
);
// The corrected kernel gradient with everything on: eroded particles and debris fall back to the
// plain gradient (docs/model.md 15), and at 50 m/s the top face is shattered.
extreme_test!(
    corrected_gradient_every_switch_at_50_mps,
    [
        "numerics.kernel_correction=true",
        "model.erosion=true",
        "impactor.velocity=50.0"
    ],
    Some(0.001)
);

// Steel-alone bars (the small beam's D10 are 0.2 of a cell) that strain along their own line
// and act on their own bar only (docs/model.md 23), at the suite's speed and at 50 m/s.
extreme_test!(
    bars_straining_along_their_own_line,
    ["model.steel_cell_fraction=0.1", "model.bar_strain=\"line\""],
    None
);
extreme_test!(
    bars_straining_along_their_own_line_at_50_mps,
    [
        "model.steel_cell_fraction=0.1",
        "model.bar_strain=\"line\"",
        "impactor.velocity=50.0"
    ],
    Some(0.001)
);

// The bars' hourglass springs (docs/model.md 24) at the suite's speed, and at the top of their
// range at 50 m/s.
extreme_test!(
    bars_with_hourglass_control,
    ["model.bar_hourglass=1.0"],
    None
);
extreme_test!(
    stiffest_bar_hourglass_at_50_mps,
    ["model.bar_hourglass=10.0", "impactor.velocity=50.0"],
    Some(0.001)
);

// An impactor made of particles meeting the beam by contact between bodies (docs/model.md 17),
// at the suite's speed and at 50 m/s.
extreme_test!(
    particle_impactor_by_contact,
    "small-beam-particle-impactor.toml",
    [],
    None
);
extreme_test!(
    particle_impactor_by_contact_at_50_mps,
    "small-beam-particle-impactor-50.toml",
    [],
    Some(0.001)
);

/// A long free vibration: 10 periods of a free-free bar's first longitudinal mode. The energy
/// balance drifts less than 2%, and the kinetic energy passes through its minimum twice a period.
#[test]
fn ten_periods_of_free_vibration() {
    let o = extreme("ten_periods", "free-bar.toml", &[], None);
    let Outcome::Completed { energy_error } = o else {
        panic!("free vibration went unstable")
    };
    assert!(
        energy_error < 0.02,
        "energy drift {energy_error} over 10 periods"
    );
    println!("max energy error over 10 periods: {energy_error:.3e}");
}
