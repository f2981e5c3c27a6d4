//! Keeps the part of the full model on the kept side of every symmetry plane.
//!
//! The cut is applied to the finished full model, after the rebar scales were computed on it,
//! so a half or quarter model is exactly the full model's particles with `plane.keeps(p)`: same
//! positions, masses and materials. A particle exactly on a plane would be doubled by its mirror
//! ghost in the solver, so that is an error (pick a dx that puts the plane between layers).

use rcsph_exchange::scene::SceneError;
use rcsph_exchange::ParticleSet;

pub fn cut(full: ParticleSet, label: &str) -> Result<ParticleSet, SceneError> {
    let planes = full.scene.symmetry_planes.clone();
    if planes.is_empty() {
        return Ok(full);
    }
    let dx = full.scene.numerics.dx;
    for (i, plane) in planes.iter().enumerate() {
        let a = plane.axis.index();
        let on = full
            .position
            .iter()
            .filter(|p| (p[a] - plane.at).abs() < 1e-9 * dx)
            .count();
        if on > 0 {
            let axis = ["x", "y", "z"][a];
            let key = if full.scene.model.symmetry != rcsph_exchange::scene::Symmetry::None
                && plane.at == 0.0
                && a < 2
            {
                "model.symmetry".to_string()
            } else {
                format!("symmetry_planes[{i}]")
            };
            return Err(SceneError::new(
                label,
                key,
                format!("plane {axis} = {}", plane.at),
                format!(
                    "{on} particles lie exactly on this symmetry plane and would be doubled by their mirror images: \
                     choose dx so that the extent across the plane is an even number of dx (dx = {dx} now), or move the plane"
                ),
            ));
        }
    }
    let keep: Vec<bool> = full
        .position
        .iter()
        .map(|p| planes.iter().all(|pl| pl.keeps(p)))
        .collect();
    // Drop material instances no kept particle uses, renumbering the rest in order.
    let mut used = vec![false; full.materials.len()];
    for (k, &m) in full.material.iter().enumerate() {
        if keep[k] {
            used[m as usize] = true;
        }
    }
    let mut remap = vec![u16::MAX; full.materials.len()];
    let mut materials = Vec::new();
    for (i, m) in full.materials.into_iter().enumerate() {
        if used[i] {
            remap[i] = materials.len() as u16;
            materials.push(m);
        }
    }
    fn pick<T: Copy>(v: &[T], keep: &[bool]) -> Vec<T> {
        v.iter()
            .zip(keep)
            .filter(|(_, &k)| k)
            .map(|(x, _)| *x)
            .collect()
    }
    Ok(ParticleSet {
        position: pick(&full.position, &keep),
        velocity: pick(&full.velocity, &keep),
        volume: pick(&full.volume, &keep),
        mass: pick(&full.mass, &keep),
        material: pick(&full.material, &keep)
            .into_iter()
            .map(|m| remap[m as usize])
            .collect(),
        tag: pick(&full.tag, &keep),
        clamp: pick(&full.clamp, &keep),
        materials,
        scene: full.scene,
    })
}
