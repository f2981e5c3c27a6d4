//! The particle set that `rcsph-prep` writes and `rcsph-solve` starts from.
//!
//! Structure of arrays: one vector per field, indexed by particle. The resolved scene travels
//! inside, so the solver needs no other input file.

use crate::scene::{MaterialSpec, Scene};
use serde::{Deserialize, Serialize};

/// What a particle is part of. Stored as `u8` in files and VTU arrays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
#[repr(u8)]
pub enum Tag {
    /// Concrete or mortar of a beam.
    Concrete = 0,
    /// Longitudinal reinforcement.
    MainBar = 1,
    /// Shear links.
    Stirrup = 2,
    /// Velocity prescribed by a clamp region.
    Clamped = 3,
    /// A plain primitive body (box, cylinder, sphere, ring).
    Body = 4,
}

impl Tag {
    pub const ALL: [Tag; 5] = [
        Tag::Concrete,
        Tag::MainBar,
        Tag::Stirrup,
        Tag::Clamped,
        Tag::Body,
    ];
    pub fn name(self) -> &'static str {
        match self {
            Tag::Concrete => "concrete",
            Tag::MainBar => "main bar",
            Tag::Stirrup => "stirrup",
            Tag::Clamped => "clamped",
            Tag::Body => "body",
        }
    }
    pub fn from_u8(v: u8) -> Option<Tag> {
        Tag::ALL.get(v as usize).copied()
    }
    /// Rebar particles get the average velocity (METHOD.md section 2).
    pub fn is_rebar(self) -> bool {
        matches!(self, Tag::MainBar | Tag::Stirrup)
    }
}

/// A material as the solver instantiates it: a named scene material, with every stiffness,
/// strength and density multiplied by `scale`, optionally bonded to a `matrix` material that
/// fills the rest of the particle's cell.
///
/// `scale` is how a bar keeps its real `E A`, `fy A` and mass on a lattice whose particle area
/// `dx^2` differs from the bar's area (METHOD.md section 5): prep sets
/// `scale = A_bar / (n_section * dx^2)`, the steel area fraction of the bar's cells.
///
/// Where that fraction is below 1 the cell also holds the beam's concrete: prep then names the
/// beam material in `matrix`, and the particle is a composite (rule of mixtures, iso-strain):
/// stress `scale sigma_spec + (1 - scale) sigma_matrix`, density and P-wave modulus the same
/// mixture, so the steel part keeps the real bar's `E A`, `fy A` and steel mass while the cell
/// keeps its concrete (docs/model.md, "Rebar particles: composite cells"). Without a matrix
/// (`None`, every instance but such rebar, and bars with `scale >= 1`) the particle is the spec
/// alone scaled by `scale`; its wave speed, hence the time step, is unchanged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MaterialInstance {
    /// Scene material name, e.g. `steel`.
    pub name: String,
    #[serde(with = "crate::scene::as_toml")]
    pub spec: MaterialSpec,
    pub scale: f64,
    /// Name of the scene material (in the embedded scene's `materials`) that fills the fraction
    /// `1 - scale` of the cell, bonded to `spec`; `None` for a plain instance.
    #[serde(default)]
    pub matrix: Option<String>,
    /// Unit vector along which a bar instance runs (prep sets it for every main bar and link
    /// leg): with a matrix and `model.axial_bars` on, the steel part of the cell carries stress
    /// along it only (docs/model.md 9.14). `None` for everything that is not a bar.
    #[serde(default)]
    pub bar_axis: Option<[f64; 3]>,
}

impl MaterialInstance {
    /// Name with the scale, e.g. `steel x1.327`, when scaled, and the matrix of a composite,
    /// e.g. `steel x0.0230 + concrete`.
    pub fn label(&self) -> String {
        let own = if self.scale == 1.0 {
            self.name.clone()
        } else {
            format!("{} x{:.4}", self.name, self.scale)
        };
        match &self.matrix {
            Some(m) => format!("{own} + {m}"),
            None => own,
        }
    }
    /// Density of the instance's own part: the spec's density times `scale` (for a composite,
    /// the steel part's mass per cell volume).
    pub fn density(&self) -> f64 {
        self.spec.density() * self.scale
    }
    /// Density of the whole cell: [`Self::density`] plus, for a composite, `(1 - scale)` times
    /// the density of `matrix` (the spec of the material named by [`Self::matrix`]).
    pub fn cell_density(&self, matrix: Option<&MaterialSpec>) -> f64 {
        self.density() + matrix.map_or(0.0, |m| (1.0 - self.scale) * m.density())
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParticleSet {
    /// The scene after prep resolved it (defaults filled, symmetry shorthand expanded into
    /// `symmetry_planes`, beam supports and impactor placed).
    #[serde(with = "crate::scene::as_toml")]
    pub scene: Scene,
    pub materials: Vec<MaterialInstance>,
    pub position: Vec<[f64; 3]>,
    pub velocity: Vec<[f64; 3]>,
    pub volume: Vec<f64>,
    pub mass: Vec<f64>,
    /// Index into `materials`.
    pub material: Vec<u16>,
    pub tag: Vec<Tag>,
    /// Index into `scene.clamps` for clamped particles, [`NO_CLAMP`] otherwise.
    pub clamp: Vec<u16>,
}

pub const NO_CLAMP: u16 = u16::MAX;

impl ParticleSet {
    pub fn len(&self) -> usize {
        self.position.len()
    }
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }

    /// Every per-particle array has the same length and every index is in range.
    pub fn check(&self) -> Result<(), String> {
        let n = self.len();
        for (name, l) in [
            ("velocity", self.velocity.len()),
            ("volume", self.volume.len()),
            ("mass", self.mass.len()),
            ("material", self.material.len()),
            ("tag", self.tag.len()),
            ("clamp", self.clamp.len()),
        ] {
            if l != n {
                return Err(format!("array `{name}` has {l} entries for {n} particles"));
            }
        }
        if let Some(m) = self
            .material
            .iter()
            .find(|&&m| m as usize >= self.materials.len())
        {
            return Err(format!(
                "material index {m} out of range (0..{})",
                self.materials.len()
            ));
        }
        for (i, inst) in self.materials.iter().enumerate() {
            if let Some(m) = inst
                .matrix
                .as_deref()
                .filter(|m| !self.scene.materials.contains_key(*m))
            {
                return Err(format!(
                    "material instance {i} (`{}`): matrix `{m}` is not one of the scene's materials",
                    inst.label()
                ));
            }
            if let Some(a) = inst.bar_axis {
                let norm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
                // A NaN component fails too.
                if norm.is_nan() || (norm - 1.0).abs() >= 1e-9 {
                    return Err(format!(
                        "material instance {i} (`{}`): bar axis {a:?} is not a unit vector",
                        inst.label()
                    ));
                }
            }
            if inst.matrix.is_some() && !(inst.scale > 0.0 && inst.scale < 1.0) {
                return Err(format!(
                    "material instance {i} (`{}`): scale {} of a composite must be in (0, 1)",
                    inst.label(),
                    inst.scale
                ));
            }
        }
        if let Some(c) = self
            .clamp
            .iter()
            .find(|&&c| c != NO_CLAMP && c as usize >= self.scene.clamps.len())
        {
            return Err(format!(
                "clamp index {c} out of range (0..{})",
                self.scene.clamps.len()
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::codec::{decode, encode, FileKind};

    /// One elastic sphere: the smallest valid scene.
    fn one_sphere_scene() -> Scene {
        let text = "title = \"t\"\n[numerics]\ndx = 0.01\n[materials.c]\nmodel = \"elastic\"\ndensity = 2350.0\n\
                    youngs_modulus = 2.05e10\npoisson_ratio = 0.17\n[[bodies]]\nmaterial = \"c\"\n\
                    shape = { type = \"sphere\", centre = [0.0, 0.0, 0.1], radius = 0.1 }\n";
        Scene::from_toml_str(text, "t", &[]).unwrap()
    }

    #[test]
    fn particle_set_round_trips_through_the_codec() {
        let scene = one_sphere_scene();
        let spec = scene.materials["c"].clone();
        let set = ParticleSet {
            scene,
            materials: vec![MaterialInstance {
                name: "c".into(),
                spec,
                scale: 1.0 / 3.0,
                matrix: Some("c".into()),
                bar_axis: Some([0.0, 0.6, 0.8]),
            }],
            position: vec![[0.1, 0.2, 0.3]],
            velocity: vec![[0.0; 3]],
            volume: vec![1e-6],
            mass: vec![2.35e-3],
            material: vec![0],
            tag: vec![Tag::Body],
            clamp: vec![NO_CLAMP],
        };
        let bytes = encode(FileKind::ParticleSet, &set).unwrap();
        let back: ParticleSet =
            decode(FileKind::ParticleSet, &bytes, std::path::Path::new("p.bin")).unwrap();
        assert_eq!(back, set);
    }

    #[test]
    fn check_rejects_an_unknown_matrix_and_a_composite_scale_outside_0_1() {
        let scene = one_sphere_scene();
        let inst = MaterialInstance {
            name: "c".into(),
            spec: scene.materials["c"].clone(),
            scale: 0.25,
            matrix: Some("c".into()),
            bar_axis: Some([1.0, 0.0, 0.0]),
        };
        // Cell density of a composite: own part plus (1 - scale) of the matrix.
        assert_eq!(inst.cell_density(Some(&scene.materials["c"])), 2350.0);
        let set = |inst: MaterialInstance| ParticleSet {
            scene: scene.clone(),
            materials: vec![inst],
            position: vec![[0.0; 3]],
            velocity: vec![[0.0; 3]],
            volume: vec![1e-6],
            mass: vec![2.35e-3],
            material: vec![0],
            tag: vec![Tag::Body],
            clamp: vec![NO_CLAMP],
        };
        assert_eq!(set(inst.clone()).check(), Ok(()));
        let e = set(MaterialInstance {
            matrix: Some("mortar".into()),
            ..inst.clone()
        })
        .check();
        assert!(e.unwrap_err().contains("matrix `mortar`"));
        let e = set(MaterialInstance {
            bar_axis: Some([1.0, 1.0, 0.0]),
            ..inst.clone()
        })
        .check();
        assert!(e.unwrap_err().contains("not a unit vector"));
        let e = set(MaterialInstance { scale: 1.5, ..inst }).check();
        assert!(e.unwrap_err().contains("must be in (0, 1)"));
    }
}
