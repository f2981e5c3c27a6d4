//! rcsph-prep: turns a scene (TOML) into the particle set that `rcsph-solve` starts from.
//!
//! The pipeline, one module per step:
//! [`resolve`] fills what the scene leaves implicit (beam supports, impactor position, symmetry
//! planes); [`beam`] cuts the RC specimen from the lattice of [`lattice`] and places the rebar,
//! whose per-bar material scale comes from [`rebar`]; plain bodies are filled here, with initial
//! velocities from [`velocity`]; clamps are tagged; [`symmetry`] keeps the chosen part;
//! [`summary`] says what was built. [`prepare`] runs it all and never panics on user input:
//! every problem is a [`SceneError`] naming the file, key path, value and what is valid.

pub mod beam;
pub mod draft;
pub mod lattice;
pub mod rebar;
pub mod resolve;
pub mod summary;
pub mod symmetry;
pub mod velocity;

use draft::Draft;
use rcsph_exchange::particles::NO_CLAMP;
use rcsph_exchange::scene::SceneError;
use rcsph_exchange::{ParticleSet, Scene, Tag};

/// What prep built: the particle set to write, and the facts the summary reports.
pub struct Prepared {
    pub set: ParticleSet,
    /// Per bar and per link, measured on the full model before the symmetry cut.
    pub rebar: Vec<rebar::RebarReport>,
    /// Mass and count of the full model (before the symmetry cut) and its nominal mass.
    pub full_mass: f64,
    pub full_count: usize,
    pub nominal_mass: f64,
    /// Lattice notes worth a user's attention (extents that are not a multiple of dx).
    pub notes: Vec<String>,
}

/// Builds the particle set of a validated scene. `label` names the scene file in errors.
pub fn prepare(scene: &Scene, label: &str) -> Result<Prepared, SceneError> {
    let resolved = resolve::resolve(scene);
    rcsph_exchange::scene::validate::validate(&resolved, label)?;
    rcsph_exchange::scene::validate::require_geometry(&resolved, label)?;
    let dx = resolved.numerics.dx;
    let mut draft = Draft::new(dx);
    let mut notes = Vec::new();
    let mut nominal_mass = 0.0;
    let mut rebars = Vec::new();
    if let Some(b) = &resolved.beam {
        let built = beam::build(b, &resolved, &mut draft, label)?;
        nominal_mass += built.nominal_mass;
        notes.extend(built.notes);
        rebars = built.rebars;
    }
    for (i, body) in resolved.bodies.iter().enumerate() {
        nominal_mass += resolved.materials[&body.material].density() * lattice::volume(&body.shape);
        let first = draft.len();
        let mat = draft.instance(&body.material, &resolved.materials[&body.material], 1.0);
        let points = lattice::fill(&body.shape, dx);
        if points.is_empty() {
            return Err(SceneError::new(
                label,
                format!("bodies[{i}].shape"),
                "(no particles)",
                format!("the shape holds no lattice particle at dx = {dx}: make it larger than dx"),
            ));
        }
        notes.extend(lattice_notes(&body.shape, i, dx));
        let vel = body_velocity(body, i, &points, label)?;
        for (p, v) in points.into_iter().zip(vel) {
            draft.push(p, v, mat, Tag::Body);
        }
        check_overlap(&resolved, &draft, i, first, label)?;
    }
    tag_clamps(&resolved, &mut draft);
    let full = draft.finish(resolved.clone());
    let rebar_report = rebar::report(&full, &rebars);
    let (full_mass, full_count) = (full.total_mass(), full.len());
    let set = symmetry::cut(full, label)?;
    Ok(Prepared {
        set,
        rebar: rebar_report,
        full_mass,
        full_count,
        nominal_mass,
        notes,
    })
}

fn body_velocity(
    body: &rcsph_exchange::scene::Body,
    i: usize,
    points: &[[f64; 3]],
    label: &str,
) -> Result<Vec<[f64; 3]>, SceneError> {
    if let Some(e) = &body.velocity_expr {
        let mut ev = velocity::Evaluator::new();
        let comps = [("x", &e.x), ("y", &e.y), ("z", &e.z)];
        let mut out = vec![[0.0; 3]; points.len()];
        for (c, (name, text)) in comps.iter().enumerate() {
            let Some(text) = text else { continue };
            let key = format!("bodies[{i}].velocity_expr.{name}");
            let bad = |msg: String| {
                SceneError::new(
                    label,
                    &key,
                    format!("\"{text}\""),
                    format!("not a valid expression of x, y, z: {msg}"),
                )
            };
            let expr = velocity::Expr::parse(text).map_err(bad)?;
            for (o, p) in out.iter_mut().zip(points) {
                o[c] = expr.eval(&mut ev, *p).map_err(bad)?;
            }
        }
        Ok(out)
    } else {
        Ok(vec![body.velocity.unwrap_or([0.0; 3]); points.len()])
    }
}

/// Bodies may not overlap the beam or an earlier body: two lattices in one place would double
/// the mass there.
fn check_overlap(
    scene: &Scene,
    draft: &Draft,
    i: usize,
    first: usize,
    label: &str,
) -> Result<(), SceneError> {
    let dx = scene.numerics.dx;
    let mine = &draft.position[first..];
    if let Some(b) = &scene.beam {
        let beam_box = b.outline();
        if let Some(p) = mine.iter().find(|p| lattice::contains(&beam_box, p, dx)) {
            return Err(SceneError::new(
                label,
                format!("bodies[{i}].shape"),
                format!("{p:?}"),
                "this body overlaps the beam; move it clear of the beam",
            ));
        }
    }
    for (j, other) in scene.bodies[..i].iter().enumerate() {
        if let Some(p) = mine.iter().find(|p| lattice::contains(&other.shape, p, dx)) {
            return Err(SceneError::new(
                label,
                format!("bodies[{i}].shape"),
                format!("{p:?}"),
                format!("this body overlaps bodies[{j}]; bodies must not share space"),
            ));
        }
    }
    Ok(())
}

/// Particles inside a clamp box take the clamp's tag, index and velocity (first clamp wins).
fn tag_clamps(scene: &Scene, draft: &mut Draft) {
    let dx = scene.numerics.dx;
    for (c, clamp) in scene.clamps.iter().enumerate() {
        let boxed = rcsph_exchange::scene::Shape::Box {
            min: clamp.min,
            max: clamp.max,
        };
        for k in 0..draft.len() {
            if draft.clamp[k] == NO_CLAMP && lattice::contains(&boxed, &draft.position[k], dx) {
                draft.clamp[k] = c as u16;
                draft.tag[k] = Tag::Clamped;
                draft.velocity[k] = clamp.velocity;
            }
        }
    }
}

/// Extents the lattice cannot hold exactly (a box side, a cylinder's length, a ring's thickness
/// that is not a multiple of dx).
fn lattice_notes(shape: &rcsph_exchange::scene::Shape, i: usize, dx: f64) -> Vec<String> {
    use rcsph_exchange::scene::Shape;
    let extents: Vec<(&str, f64)> = match shape {
        Shape::Box { min, max } => vec![
            ("x extent", max[0] - min[0]),
            ("y extent", max[1] - min[1]),
            ("z extent", max[2] - min[2]),
        ],
        Shape::Cylinder { length, .. } => vec![("length", *length)],
        Shape::Ring { thickness, .. } => vec![("thickness", *thickness)],
        Shape::Sphere { .. } => vec![],
    };
    extents
        .into_iter()
        .filter(|(_, len)| !lattice::is_multiple(*len, dx))
        .map(|(what, len)| {
            let n = lattice::layers(len, dx);
            format!("bodies[{i}].shape: {what} {len} is not a multiple of dx = {dx}: {n} layers span {}", n as f64 * dx)
        })
        .collect()
}
