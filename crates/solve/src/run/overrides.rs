//! `--set key=value` overrides of the scene a particle set or checkpoint carries.

use super::*;

/// Scene keys that the particle set already embodies; changing them at solve time would not
/// change the particles.
const FIXED_AT_PREP: [&str; 6] = [
    "numerics.dx",
    "materials",
    "beam",
    "bodies",
    "model.symmetry",
    "symmetry_planes",
];

/// Applies `--set` overrides (and `--end-time`) to the scene embedded in a particle set or
/// checkpoint.
pub fn apply_overrides(
    scene: &Scene,
    overrides: &[String],
    end_time: Option<f64>,
) -> Result<Scene, RunError> {
    let mut parsed = Vec::new();
    for o in overrides {
        let (key, value) =
            rcsph_exchange::scene::parse_override(o).map_err(|e| RunError::Input(e.to_string()))?;
        if let Some(fixed) = FIXED_AT_PREP
            .iter()
            .find(|f| key == **f || key.starts_with(&format!("{f}.")))
        {
            return Err(RunError::Input(format!(
                "--set {key}: `{fixed}` is fixed when rcsph-prep builds the particles; change it in the scene file and run rcsph-prep again"
            )));
        }
        parsed.push((key, value));
    }
    if let Some(t) = end_time {
        parsed.push(("numerics.end_time".to_string(), Some(toml::Value::Float(t))));
    }
    if parsed.is_empty() {
        return Ok(scene.clone());
    }
    let table: toml::Table =
        toml::from_str(&scene.to_toml_string()).expect("a scene round-trips through TOML");
    Scene::from_table(table, "--set", &parsed).map_err(|e| RunError::Input(e.to_string()))
}
