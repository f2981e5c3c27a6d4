//! meshio and pyvista (through its PVD reader) open what `rcsph-post` wrote, and see the
//! particle count, array names, times and values of the frames that went in
//! (`tests/python/read_pvd.py` does the reading).
//!
//! The Python interpreter comes from `RCSPH_PYTHON` (set by `make test`). Without it the test
//! fails in CI (`CI=true`), and elsewhere falls back to the workspace's `.venv` (`make venv`).

mod common;
use common::*;
use rcsph_exchange::frame::flag;
use rcsph_exchange::Frame;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

fn python() -> PathBuf {
    if let Some(p) = std::env::var_os("RCSPH_PYTHON").filter(|p| !p.is_empty()) {
        return PathBuf::from(p);
    }
    let ci = std::env::var("CI").unwrap_or_default().to_ascii_lowercase();
    if ci == "true" || ci == "1" {
        panic!("RCSPH_PYTHON is not set: in CI the VTK reader test must run (use `make test`, which sets it)");
    }
    let venv = workspace().join(".venv/bin/python");
    assert!(
        venv.exists(),
        "no Python with meshio and pyvista at {}: run `make venv` (or set RCSPH_PYTHON)",
        venv.display()
    );
    venv
}

fn array(ncomp: usize, values: Vec<f64>, atol: f64) -> Value {
    json!({ "ncomp": ncomp, "values": values, "atol": atol })
}

/// What a frame's VTU must hold, built from the frame and the beam's closed form (not from
/// post's code).
fn expected_frame(beam: Beam, frame: &Frame, file: &Path) -> Value {
    let n = frame.len();
    let flat3 = |v: &[[f64; 3]]| v.iter().flatten().copied().collect::<Vec<f64>>();
    let full9 = |v: &[[f64; 6]]| {
        v.iter()
            .flat_map(|t| [t[0], t[3], t[5], t[3], t[1], t[4], t[5], t[4], t[2]])
            .collect::<Vec<f64>>()
    };
    let ints = |f: &dyn Fn(usize) -> i64| (0..n).map(|p| f(p) as f64).collect::<Vec<f64>>();
    let bit = |b: u8| ints(&|p| i64::from(frame.flags[p] & b != 0));
    let principal: Vec<f64> = (0..n).map(|p| beam.principal(p, frame.time)).collect();
    // Every particle gets a crack level in the frame VTU, steel included.
    let level = |p: usize| {
        LEVELS
            .iter()
            .filter(|&&l| beam.principal(p, frame.time) > l)
            .count() as i64
    };
    json!({
        "file": file,
        "time": frame.time,
        "points": frame.position,
        "arrays": {
            "velocity": array(3, flat3(&frame.velocity), 0.0),
            "displacement": array(3, flat3(&frame.displacement), 0.0),
            "stress": array(9, full9(&frame.stress), 0.0),
            "strain": array(9, full9(&frame.strain), 0.0),
            "max_principal_strain": array(1, principal, 1e-12),
            "damage_tension": array(1, frame.damage_tension.clone(), 0.0),
            "damage_compression": array(1, frame.damage_compression.clone(), 0.0),
            "plastic_strain": array(1, frame.plastic_strain.clone(), 0.0),
            "crack_level": array(1, ints(&level), 0.0),
            "cracked": array(1, bit(flag::CRACKED), 0.0),
            "crushed": array(1, bit(flag::CRUSHED), 0.0),
            "eroded": array(1, bit(flag::ERODED), 0.0),
            "material": array(1, ints(&|p| frame.material[p] as i64), 0.0),
            "tag": array(1, ints(&|p| frame.tag[p] as i64), 0.0),
            "density": array(1, frame.density.clone(), 0.0),
        }
    })
}

fn run_reader(expect: &Value, dir: &Path) -> std::process::Output {
    let json_path = dir.join("expect.json");
    std::fs::write(&json_path, serde_json::to_string(expect).unwrap()).unwrap();
    let script = workspace().join("tests/python/read_pvd.py");
    let py = python();
    std::process::Command::new(&py)
        .arg(&script)
        .arg(&json_path)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e} (run `make venv`?)", py.display()))
}

#[test]
fn meshio_and_pyvista_read_frames_and_series() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run");
    let beam = Beam::SMALL;
    write_run(&run, beam);
    let o = post(&[run.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));

    let frames: Vec<Value> = (0..FRAME_TIMES.len())
        .map(|i| {
            expected_frame(
                beam,
                &beam.frame(i),
                &run.join(format!("vtk/frame_{i:04}.vtu")),
            )
        })
        .collect();
    let expect = json!({ "pvd": run.join("vtk/series.pvd"), "frames": frames });
    let out = run_reader(&expect, dir.path());
    let (so, se) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(out.status.success(), "read_pvd.py failed:\n{so}\n{se}");
    assert!(so.contains("ok: 5 frames, 15 arrays each"), "{so}");

    // The checker is not a rubber stamp: a wrong value, a wrong time and a missing array fail.
    let mut wrong = expect.clone();
    wrong["frames"][3]["arrays"]["damage_compression"]["values"][4] = json!(0.123);
    let out = run_reader(&wrong, dir.path());
    let se = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{se}");
    assert!(
        se.contains("'damage_compression' differs at point 4"),
        "{se}"
    );

    let mut wrong = expect.clone();
    wrong["frames"][2]["time"] = json!(0.0045);
    let out = run_reader(&wrong, dir.path());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("times"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    let mut wrong = expect.clone();
    wrong["frames"][0]["arrays"]
        .as_object_mut()
        .unwrap()
        .remove("tag");
    let out = run_reader(&wrong, dir.path());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("point arrays"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
