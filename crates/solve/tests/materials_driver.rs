//! The material-point driver as users run it: the example paths in workflows/material-point,
//! the CSV it writes, and the errors that bad input gives.

mod materials_common;
use materials_common::*;
use rcsph_solve::material_point::{load, run, simulate, write_csv, HEADER};
use std::path::{Path, PathBuf};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../workflows/material-point")
        .join(name)
}

#[test]
fn example_paths_run_and_show_their_physics() {
    let dir = tempfile::tempdir().unwrap();
    for name in [
        "uniaxial_compression.toml",
        "uniaxial_tension.toml",
        "hydrostatic_compression.toml",
        "turning_crack.toml",
        "turning_fixed_crack.toml",
    ] {
        let mut config = load(&example(name)).unwrap();
        let steps: usize = config.segments.iter().map(|s| s.steps).sum();
        config.output = dir.path().join(name).with_extension("csv");
        let rows = simulate(&config).unwrap();
        assert_eq!(rows.len(), steps + 1);
        write_csv(&config.output, &rows).unwrap();
        let text = std::fs::read_to_string(&config.output).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next().unwrap(), HEADER);
        let parsed: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        assert_eq!(parsed.len(), steps + 1);
        assert!(parsed.iter().all(|r| r.len() == 20));
        // The CSV round-trips the rows exactly (shortest round-trip formatting).
        for (r, p) in rows.iter().zip(&parsed) {
            assert_eq!(p[7], r.stress[0]);
            assert_eq!(p[19], r.dissipated);
        }
        let sxx: Vec<f64> = rows.iter().map(|r| r.stress[0]).collect();
        match name {
            "uniaxial_compression.toml" => {
                let min = sxx.iter().cloned().fold(f64::MAX, f64::min);
                assert!((min / -K2000_SC - 1.0).abs() < 1e-9);
                // Elastic unloading by 1e-3: the stress rises by E x 1e-3.
                let top = rows[500];
                let last = rows.last().unwrap();
                assert!(
                    ((last.stress[0] - top.stress[0]) - K2000_E * 1e-3).abs() < 1e-6 * K2000_SC
                );
            }
            "uniaxial_tension.toml" => {
                let max = sxx.iter().cloned().fold(f64::MIN, f64::max);
                assert!(max <= S800_ST * (1.0 + 1e-9) && max > 0.99 * S800_ST);
                assert!(rows.last().unwrap().stress[0].abs() < 1e-6 * S800_ST);
                let g = rows.last().unwrap().dissipated * config.dx;
                assert!((g / 50.0 - 1.0).abs() < 0.02, "{g}");
            }
            "turning_crack.toml" => {
                // Tensile in every direction, compressed beyond sc (docs/model.md 9.16).
                let last = rows.last().unwrap();
                let eps = rcsph_exchange::tensor::principal_values(&last.strain);
                let sig = rcsph_exchange::tensor::principal_values(&last.stress);
                assert!(eps[0] > 0.99e-4, "{eps:?}");
                assert!(sig[0] < -K2000_SC, "{sig:?}");
            }
            "turning_fixed_crack.toml" => {
                // The same path with the fixed crack (docs/model.md 9.17): no compression beyond
                // st (measured -2.95 MPa); the largest principal stress, 3.96 MPa, lies between
                // the crack axes, where nothing cuts it (the limit of fixed orthogonal cracks).
                let last = rows.last().unwrap();
                let sig = rcsph_exchange::tensor::principal_values(&last.stress);
                assert!(sig[0] > -K2000_ST && sig[2] < 1.5 * K2000_ST, "{sig:?}");
            }
            _ => {
                let last = rows.last().unwrap();
                assert_eq!(last.stress, [0.0; 6], "crushed");
                assert_eq!(last.damage_compression, 1.0);
            }
        }
    }
}

/// K2000's steel as a driver's `[material]` (hardening E / 100 unless more keys follow).
const STEEL: &str = r#"
[material]
model = "von_mises"
density = 7850.0
youngs_modulus = 202e9
poisson_ratio = 0.3
yield_stress = 366e6
"#;

/// Writes `toml` (a file `NAME.toml` in `dir`), runs the driver on it and returns the last row
/// of the CSV it writes next to it by default, and the CSV's line count.
fn run_and_read_last_row(dir: &Path, name: &str, toml: &str) -> (Vec<f64>, usize) {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, toml).unwrap();
    run(&path).unwrap();
    let text = std::fs::read_to_string(dir.join(format!("{name}.csv"))).unwrap();
    let last = text.lines().last().unwrap();
    let row = last.split(',').map(|v| v.parse().unwrap()).collect();
    (row, text.lines().count())
}

#[test]
fn run_writes_the_csv_next_to_the_toml_by_default() {
    let dir = tempfile::tempdir().unwrap();
    let seg =
        "\n[[segment]]\nsteps = 10\nstrain = [4e-3, 0, 0, 0, 0, 0]\nfree = [\"yy\", \"zz\"]\n";
    let (last, lines) = run_and_read_last_row(dir.path(), "steel", &format!("{STEEL}{seg}"));
    assert_eq!(lines, 12);
    // Past yield (fy/E = 1.8e-3) the last row's stress is fy + tangent x (eps - fy/E).
    let (e, h) = (202e9, 202e9 / 100.0);
    let want = 366e6 + e * h / (e + h) * (4e-3 - 366e6 / e);
    assert!(
        (last[7] - want).abs() < 1e-6 * 366e6,
        "{} vs {want}",
        last[7]
    );
}

/// A segment's `duration` gives its steps a time, and a Cowper-Symonds steel its rate: uniaxial
/// tension at 1 and 0.1 /s, perfectly plastic, flows on `fy (1 + (rate / C)^(1/P))` = 1.4772 and
/// 1.3011 `fy` (C 40.4 /s, P 5) within 1e-6, as the scene's steel does in a run
/// (docs/model.md 22); without `duration` the same path flows on `fy`.
#[test]
fn a_segments_duration_gives_a_rate_law_its_rate() {
    let dir = tempfile::tempdir().unwrap();
    let law_keys = "hardening_modulus = 0.0\ncowper_symonds_c = 40.4\ncowper_symonds_p = 5.0\n";
    let flow = |duration: Option<f64>| {
        let time = duration.map_or(String::new(), |d| format!("duration = {d:e}\n"));
        let seg = format!(
            "\n[[segment]]\nsteps = 400\nstrain = [2e-2, 0, 0, 0, 0, 0]\nfree = [\"yy\", \"zz\"]\n{time}"
        );
        let (last, _) = run_and_read_last_row(dir.path(), "cs", &format!("{STEEL}{law_keys}{seg}"));
        last[7] / 366e6
    };
    let law = |rate: f64| 1.0 + (rate / 40.4f64).powf(1.0 / 5.0);
    for rate in [1.0, 0.1] {
        let k = flow(Some(2e-2 / rate));
        assert!(
            (k - law(rate)).abs() < 1e-6,
            "at {rate} /s: {k} fy, want {}",
            law(rate)
        );
    }
    assert!((flow(None) - 1.0).abs() < 1e-9);
}

fn error_of(body: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let toml = dir.path().join("bad.toml");
    std::fs::write(&toml, body).unwrap();
    let e = format!("{:#}", run(&toml).unwrap_err());
    assert!(e.contains("bad.toml"), "the error names the file: {e}");
    e
}

const CONCRETE: &str = r#"
[material]
model = "dppc"
density = 2350.0
youngs_modulus = 20.5e9
poisson_ratio = 0.17
compressive_strength = 31.68e6
tensile_strength = 3.16e6
"#;

#[test]
fn bad_input_names_file_key_and_value() {
    let seg = "\n[[segment]]\nsteps = 5\nstrain = [1e-4, 0, 0, 0, 0, 0]\n";
    let e = error_of(&format!("{CONCRETE}tensile_strenght = 3e6\n{seg}"));
    assert!(e.contains("tensile_strenght"), "{e}");
    let e =
        error_of(&(CONCRETE.replace("tensile_strength = 3.16e6", "tensile_strength = 40e6") + seg));
    assert!(
        e.contains("material.") && e.contains("tensile_strength") && e.contains("40000000"),
        "{e}"
    );
    let e = error_of(&format!("{CONCRETE}{seg}free = [\"qq\"]\n"));
    assert!(
        e.contains("segment[0].free") && e.contains("qq") && e.contains("xx"),
        "{e}"
    );
    let e = error_of(&format!(
        "{CONCRETE}\n[[segment]]\nsteps = 0\nstrain = [0, 0, 0, 0, 0, 0]\n"
    ));
    assert!(e.contains("segment[0].steps") && e.contains("= 0"), "{e}");
    let e = error_of(&format!("dx = -1.0\n{CONCRETE}{seg}"));
    assert!(e.contains("`dx`") && e.contains("-1"), "{e}");
    let e = error_of(CONCRETE);
    assert!(e.contains("segment"), "{e}");
    let e = error_of(&format!("{CONCRETE}{seg}duration = -1e-3\n"));
    assert!(
        e.contains("segment[0].duration") && e.contains("-0.001"),
        "{e}"
    );
    let e = error_of(&format!("{CONCRETE}\n[model]\ncap = 3\n{seg}"));
    assert!(e.contains("cap"), "{e}");
}
