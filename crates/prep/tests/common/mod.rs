//! Helpers shared by the prep integration tests.
#![allow(dead_code)]

use rcsph_exchange::{ParticleSet, Scene};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

pub fn workflow(name: &str) -> PathBuf {
    workspace().join("workflows").join(name)
}

/// Scene from a workflow file with overrides, prepared.
pub fn prep(name: &str, sets: &[&str]) -> rcsph_prep::Prepared {
    let path = workflow(name);
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let scene = Scene::from_file(&path, &sets).unwrap_or_else(|e| panic!("{e}"));
    rcsph_prep::prepare(&scene, &path.display().to_string()).unwrap_or_else(|e| panic!("{e}"))
}

pub fn prep_text(text: &str) -> Result<rcsph_prep::Prepared, rcsph_exchange::SceneError> {
    let scene = Scene::from_toml_str(text, "test.toml", &[])?;
    rcsph_prep::prepare(&scene, "test.toml")
}

pub fn run_prep(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rcsph-prep"))
        .args(args)
        .current_dir(workspace())
        .output()
        .expect("runs rcsph-prep")
}

pub fn read_set(path: &Path) -> ParticleSet {
    rcsph_exchange::codec::read_file(rcsph_exchange::FileKind::ParticleSet, path).unwrap()
}

/// Every workflow and verification scene.
pub fn all_workflows() -> Vec<PathBuf> {
    let mut out = Vec::new();
    for dir in ["workflows", "workflows/verification"] {
        for e in std::fs::read_dir(workspace().join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "toml") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}
