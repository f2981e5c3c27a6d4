//! Test-only scene builders: a scene from TOML text and particle sets filled on a cubic lattice.
//! The solver's own tests build their scenes here, by hand, so that each test controls every
//! particle and a change in rcsph-prep cannot move a solver verification number. Only
//! `composite_beam.rs`, which is about prep's rebar cells, builds its set with rcsph-prep.
#![allow(dead_code)]

use rcsph_exchange::particles::NO_CLAMP;
use rcsph_exchange::{MaterialInstance, ParticleSet, Scene, Tag};

pub fn scene(toml: &str) -> Scene {
    Scene::from_toml_str(toml, "test scene", &[]).unwrap_or_else(|e| panic!("{e}"))
}

/// Four symmetry planes, `y` and `z` at 0 and at `w`, around a bar along `x` of section
/// `w x w`: its particles see mirror images on every side, a laterally confined (1-D strain) bar.
pub fn channel_planes(w: f64) -> String {
    let plane = |axis: &str, at: f64, keep: &str| {
        format!("[[symmetry_planes]]\naxis = \"{axis}\"\nat = {at:?}\nkeep = \"{keep}\"\n")
    };
    [
        ("y", 0.0, "positive"),
        ("y", w, "negative"),
        ("z", 0.0, "positive"),
        ("z", w, "negative"),
    ]
    .map(|(axis, at, keep)| plane(axis, at, keep))
    .concat()
}

/// Cell centres of a lattice of spacing `dx` filling the box `[min, max]`.
pub fn lattice(min: [f64; 3], max: [f64; 3], dx: f64) -> Vec<[f64; 3]> {
    let n = [0, 1, 2].map(|k| ((max[k] - min[k]) / dx).round() as usize);
    let mut out = Vec::with_capacity(n[0] * n[1] * n[2]);
    for i in 0..n[0] {
        for j in 0..n[1] {
            for k in 0..n[2] {
                out.push([
                    min[0] + (i as f64 + 0.5) * dx,
                    min[1] + (j as f64 + 0.5) * dx,
                    min[2] + (k as f64 + 0.5) * dx,
                ]);
            }
        }
    }
    out
}

type VelocityField = Box<dyn Fn(&[f64; 3]) -> [f64; 3]>;
type ClampOf = Box<dyn Fn(&[f64; 3]) -> u16>;

/// One group of particles of a particle set.
pub struct Part {
    pub pos: Vec<[f64; 3]>,
    pub material: &'static str,
    pub tag: Tag,
    pub vel: VelocityField,
    /// Index into `scene.clamps` for particles inside the clamp's box, else none.
    pub clamp_of: ClampOf,
}

impl Part {
    pub fn new(pos: Vec<[f64; 3]>, material: &'static str) -> Part {
        Part {
            pos,
            material,
            tag: Tag::Body,
            vel: Box::new(|_| [0.0; 3]),
            clamp_of: Box::new(|_| NO_CLAMP),
        }
    }
    pub fn velocity(mut self, f: impl Fn(&[f64; 3]) -> [f64; 3] + 'static) -> Part {
        self.vel = Box::new(f);
        self
    }
    pub fn tag(mut self, t: Tag) -> Part {
        self.tag = t;
        self
    }
}

/// A particle set with mass `rho dx^3` per particle; clamps from `scene.clamps` by box.
pub fn particle_set(scene: Scene, parts: Vec<Part>) -> ParticleSet {
    let dx = scene.numerics.dx;
    let names: Vec<String> = scene.materials.keys().cloned().collect();
    let materials: Vec<MaterialInstance> = scene
        .materials
        .iter()
        .map(|(name, spec)| MaterialInstance {
            name: name.clone(),
            spec: spec.clone(),
            scale: 1.0,
            matrix: None,
            bar_axis: None,
        })
        .collect();
    let mut set = ParticleSet {
        scene: scene.clone(),
        materials: materials.clone(),
        position: vec![],
        velocity: vec![],
        volume: vec![],
        mass: vec![],
        material: vec![],
        tag: vec![],
        clamp: vec![],
    };
    for part in parts {
        let m = names
            .iter()
            .position(|n| n == part.material)
            .expect("material in scene");
        for p in &part.pos {
            let inside = scene
                .clamps
                .iter()
                .position(|c| (0..3).all(|k| p[k] >= c.min[k] && p[k] <= c.max[k]));
            let clamp = inside.map_or((part.clamp_of)(p), |c| c as u16);
            set.position.push(*p);
            set.velocity.push(match inside {
                Some(c) => scene.clamps[c].velocity,
                None => (part.vel)(p),
            });
            set.volume.push(dx * dx * dx);
            set.mass.push(materials[m].density() * dx * dx * dx);
            set.material.push(m as u16);
            set.tag.push(if clamp != NO_CLAMP {
                Tag::Clamped
            } else {
                part.tag
            });
            set.clamp.push(clamp);
        }
    }
    set.check().unwrap();
    set
}

/// Path of the solver binary built for the integration tests.
pub fn solver_bin() -> &'static str {
    env!("CARGO_BIN_EXE_rcsph-solve")
}

/// Linear interpolation of a `(time, value)` history at `t` (clamped to its first and last
/// intervals).
pub fn at(h: &[(f64, f64)], t: f64) -> f64 {
    let k = h.partition_point(|p| p.0 < t).clamp(1, h.len() - 1);
    let (a, b) = (h[k - 1], h[k]);
    a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0)
}

/// A benchmark setting from the environment variable `name`, else `default`.
pub fn env<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}
