//! The particle set while it is being built: structure of arrays plus the material instances.
//! Volumes and masses are filled in one place, [`Draft::finish`], from `dx^3` and each
//! instance's cell density (scaled density, plus the matrix of a composite rebar cell).

use rcsph_exchange::particles::NO_CLAMP;
use rcsph_exchange::scene::MaterialSpec;
use rcsph_exchange::{MaterialInstance, ParticleSet, Scene, Tag};

pub struct Draft {
    pub dx: f64,
    pub materials: Vec<MaterialInstance>,
    pub position: Vec<[f64; 3]>,
    pub velocity: Vec<[f64; 3]>,
    pub material: Vec<u16>,
    pub tag: Vec<Tag>,
    pub clamp: Vec<u16>,
}

impl Draft {
    pub fn new(dx: f64) -> Self {
        Self {
            dx,
            materials: Vec::new(),
            position: Vec::new(),
            velocity: Vec::new(),
            material: Vec::new(),
            tag: Vec::new(),
            clamp: Vec::new(),
        }
    }
    pub fn len(&self) -> usize {
        self.position.len()
    }
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
    /// The shared unscaled instance of a scene material (concrete, a plain body).
    pub fn instance(&mut self, name: &str, spec: &MaterialSpec, scale: f64) -> u16 {
        if let Some(i) = self
            .materials
            .iter()
            .position(|m| m.name == name && m.scale == scale)
        {
            return i as u16;
        }
        self.own_instance(name, spec, scale, None, None)
    }
    /// A new instance of its own (one per bar and per link leg, so their particles can be told
    /// apart by material index), with the scene material `matrix` filling the rest of the cell
    /// of a composite and `bar_axis` the unit vector a bar runs along (see [`MaterialInstance`]).
    pub fn own_instance(
        &mut self,
        name: &str,
        spec: &MaterialSpec,
        scale: f64,
        matrix: Option<&str>,
        bar_axis: Option<[f64; 3]>,
    ) -> u16 {
        self.materials.push(MaterialInstance {
            name: name.to_string(),
            spec: spec.clone(),
            scale,
            matrix: matrix.map(str::to_string),
            bar_axis,
        });
        (self.materials.len() - 1) as u16
    }
    pub fn push(&mut self, p: [f64; 3], v: [f64; 3], material: u16, tag: Tag) {
        self.position.push(p);
        self.velocity.push(v);
        self.material.push(material);
        self.tag.push(tag);
        self.clamp.push(NO_CLAMP);
    }
    /// The finished particle set: volume `dx^3`, mass `rho * scale * dx^3`, plus
    /// `rho_matrix * (1 - scale) * dx^3` for a composite (the matrix named in `scene`).
    pub fn finish(self, scene: Scene) -> ParticleSet {
        let v = self.dx.powi(3);
        let cell: Vec<f64> = self
            .materials
            .iter()
            .map(|m| m.cell_density(m.matrix.as_ref().map(|k| &scene.materials[k])))
            .collect();
        let mass = self
            .material
            .iter()
            .map(|&m| cell[m as usize] * v)
            .collect();
        ParticleSet {
            scene,
            volume: vec![v; self.position.len()],
            mass,
            materials: self.materials,
            position: self.position,
            velocity: self.velocity,
            material: self.material,
            tag: self.tag,
            clamp: self.clamp,
        }
    }
}
