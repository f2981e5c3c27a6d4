//! The `rcsph-prep` command: overrides, the broken-scene corpus (exit 2, the key path in one
//! message, never a panic), unreadable and unwritable files, and the VTU read back by meshio
//! and pyvista.

mod common;

use common::*;
use rcsph_exchange::Tag;
use std::path::{Path, PathBuf};

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit 2, one line on stderr that contains every `needle`, no panic.
fn assert_bad_input(o: &std::process::Output, needles: &[&str], ctx: &str) {
    let err = stderr(o);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{ctx}: exit {:?}, stderr: {err}",
        o.status.code()
    );
    assert!(!err.contains("panicked"), "{ctx}: {err}");
    assert_eq!(err.trim().lines().count(), 1, "{ctx}: one message: {err}");
    for n in needles {
        assert!(err.contains(n), "{ctx}: expected {n:?} in: {err}");
    }
}

#[test]
fn set_overrides_reach_the_particle_set() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("k.bin");
    let o = run_prep(&[
        "workflows/k2000-4.4.toml",
        "-o",
        out.to_str().unwrap(),
        "--set",
        "numerics.dx=0.0125",
        "--set",
        "model.symmetry=quarter",
        "--set",
        "impactor.mass=150",
        "--set",
        "beam.bars.1.diameter=0.010",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let set = read_set(&out);
    assert_eq!(set.scene.numerics.dx, 0.0125);
    assert_eq!(set.scene.impactor.as_ref().unwrap().mass, 150.0);
    assert_eq!(set.scene.symmetry_planes.len(), 2);
    assert_eq!(set.len(), 192 * 12 * 20 / 4);
    assert_eq!(set.scene.beam.as_ref().unwrap().bars[1].diameter, 0.010);
    let summary = String::from_utf8_lossy(&o.stdout);
    assert!(
        summary
            .lines()
            .any(|l| l.contains("beam.bars[1]") && l.contains(" 10.0 ")),
        "the summary lists the D10 bar: {summary}"
    );
    // The overridden bar (kept: y > 0) is scaled for its own area (at 12.5 mm one particle holds it).
    let scales: Vec<f64> = set
        .materials
        .iter()
        .filter(|m| m.name == "steel")
        .map(|m| m.scale)
        .collect();
    let d10 = std::f64::consts::PI * 0.010f64.powi(2) / 4.0 / 0.0125f64.powi(2);
    assert!(
        scales.iter().any(|&s| (s - d10).abs() < 1e-12),
        "{scales:?} lacks {d10}"
    );
}

/// Each file of `tests/broken/` says what it expects on its first line (`# expect: TEXT`) and,
/// optionally, its extra arguments on the second (`# args: --set KEY=VALUE`).
#[test]
fn broken_scene_corpus_gives_exit_2_and_names_the_key() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/broken");
    let out = tempfile::tempdir().unwrap();
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(files.len() >= 20, "{} broken scenes", files.len());
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let mut lines = text.lines();
        let expect = lines
            .next()
            .and_then(|l| l.strip_prefix("# expect: "))
            .unwrap_or_else(|| panic!("{}: no `# expect:` line", f.display()));
        let args: Vec<String> = lines
            .next()
            .and_then(|l| l.strip_prefix("# args: "))
            .map(|a| a.split_whitespace().map(String::from).collect())
            .unwrap_or_default();
        let bin = out.path().join("p.bin");
        let mut argv = vec![
            f.to_str().unwrap().to_string(),
            "-o".into(),
            bin.to_str().unwrap().into(),
        ];
        argv.extend(args);
        let refs: Vec<&str> = argv.iter().map(|s| s.as_str()).collect();
        let o = run_prep(&refs);
        let name = f.file_name().unwrap().to_str().unwrap();
        assert_bad_input(&o, &[expect, name], name);
        assert!(!bin.exists(), "{name}: nothing is written for a bad scene");
    }
}

#[test]
fn unreadable_and_unwritable_files_give_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let empty = d.join("empty.toml");
    std::fs::write(&empty, b"").unwrap();
    let binary = d.join("binary.toml");
    std::fs::write(&binary, [0u8, 159, 146, 150, 255, 1, 2]).unwrap();
    let out = d.join("p.bin");
    let o = out.to_str().unwrap();
    let cases: Vec<(Vec<String>, Vec<&str>)> = vec![
        (
            vec![empty.display().to_string(), "-o".into(), o.into()],
            vec!["empty.toml", "`numerics`"],
        ),
        (
            vec![binary.display().to_string(), "-o".into(), o.into()],
            vec!["binary.toml", "cannot read"],
        ),
        (
            vec![
                d.join("missing.toml").display().to_string(),
                "-o".into(),
                o.into(),
            ],
            vec!["missing.toml", "cannot read"],
        ),
        (
            vec![d.display().to_string(), "-o".into(), o.into()],
            vec!["cannot read"],
        ),
        (
            vec![
                "workflows/s800-3.5.toml".into(),
                "-o".into(),
                d.join("no/such/dir/p.bin").display().to_string(),
            ],
            vec!["p.bin", "cannot write"],
        ),
        (
            vec![
                "workflows/s800-3.5.toml".into(),
                "-o".into(),
                o.into(),
                "--vtk".into(),
                d.join("no/dir/p.vtu").display().to_string(),
            ],
            vec!["p.vtu", "cannot write"],
        ),
        (
            vec![
                "workflows/s800-3.5.toml".into(),
                "-o".into(),
                o.into(),
                "--set".into(),
                "numerics".into(),
            ],
            vec!["--set", "KEY=VALUE"],
        ),
        (vec!["workflows/s800-3.5.toml".into()], vec!["--output"]),
    ];
    for (args, needles) in cases {
        let refs: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
        let o = run_prep(&refs);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        for n in needles {
            assert!(err.contains(n), "{args:?}: expected {n:?} in {err}");
        }
    }
}

/// The interpreter with meshio and pyvista: `RCSPH_PYTHON` (set by `make test`); on CI it must
/// be set; elsewhere the workspace venv, which `make venv` creates.
fn python() -> PathBuf {
    if let Some(p) = std::env::var_os("RCSPH_PYTHON").filter(|p| !p.is_empty()) {
        return PathBuf::from(p);
    }
    let on_ci = std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
    assert!(
        !on_ci,
        "RCSPH_PYTHON is unset on CI: the VTU read-back test must run there (`make test` sets it)"
    );
    let venv = workspace().join(".venv/bin/python");
    assert!(
        venv.exists(),
        "no Python with meshio and pyvista at {}: run `make venv` (or set RCSPH_PYTHON)",
        venv.display()
    );
    venv
}

fn expectations(set: &rcsph_exchange::ParticleSet) -> serde_json::Value {
    use serde_json::json;
    let n = set.len();
    let idx = [0, n / 3, n / 2, n - 1];
    let pick =
        |f: &dyn Fn(usize) -> serde_json::Value| -> serde_json::Map<String, serde_json::Value> {
            idx.iter().map(|&i| (i.to_string(), f(i))).collect()
        };
    json!({
        "points": {"count": n, "samples": pick(&|i| json!(set.position[i]))},
        "cells": n,
        "arrays": {
            "material": {"kind": "i", "sum": set.material.iter().map(|&m| m as f64).sum::<f64>(), "samples": pick(&|i| json!(set.material[i]))},
            "tag": {"kind": "i", "sum": set.tag.iter().map(|&t| t as u8 as f64).sum::<f64>(), "samples": pick(&|i| json!(set.tag[i] as u8))},
            "volume": {"kind": "f", "sum": set.volume.iter().sum::<f64>(), "samples": pick(&|i| json!(set.volume[i]))},
            "mass": {"kind": "f", "sum": set.total_mass(), "samples": pick(&|i| json!(set.mass[i]))},
            "velocity": {"kind": "f", "components": 3, "sum": set.velocity.iter().flatten().sum::<f64>(), "samples": pick(&|i| json!(set.velocity[i]))},
        }
    })
}

#[test]
fn vtu_is_read_back_by_meshio_and_pyvista() {
    let py = python();
    let script = workspace().join("tests/python/read_vtu.py");
    let dir = tempfile::tempdir().unwrap();
    for scene in [
        "workflows/k2000-4.4.toml",
        "workflows/verification/oscillating-plate.toml",
    ] {
        let (bin, vtu, json) = (
            dir.path().join("p.bin"),
            dir.path().join("p.vtu"),
            dir.path().join("p.json"),
        );
        let o = run_prep(&[
            scene,
            "-o",
            bin.to_str().unwrap(),
            "--vtk",
            vtu.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let set = read_set(&bin);
        if scene.contains("k2000") {
            for t in [Tag::Concrete, Tag::MainBar, Tag::Stirrup] {
                assert!(set.tag.contains(&t), "the VTU shows {t:?}");
            }
        }
        let mut exp = expectations(&set);
        std::fs::write(&json, serde_json::to_string_pretty(&exp).unwrap()).unwrap();
        let run = |json: &Path| {
            std::process::Command::new(&py)
                .arg(&script)
                .arg(&vtu)
                .arg(json)
                .output()
                .expect("python runs")
        };
        let r = run(&json);
        assert!(
            r.status.success(),
            "{scene}: {}{}",
            String::from_utf8_lossy(&r.stdout),
            stderr(&r)
        );
        // The checker can fail: a wrong mass sample and a missing array are both reported.
        exp["arrays"]["mass"]["samples"]["0"] = serde_json::json!(set.mass[0] * 1.001);
        exp["arrays"]["density"] = serde_json::json!({});
        std::fs::write(&json, serde_json::to_string(&exp).unwrap()).unwrap();
        let r = run(&json);
        let err = stderr(&r);
        assert_eq!(r.status.code(), Some(1), "{scene}: {err}");
        assert!(
            err.contains("meshio") && err.contains("pyvista") && err.contains("mass[0]"),
            "{err}"
        );
    }
}
