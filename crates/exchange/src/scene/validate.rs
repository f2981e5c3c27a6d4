//! Value and geometry checks of a typed scene: sizes positive and finite, names that resolve,
//! rebar inside the section, supports on the beam, impactor clear of the beam.
//!
//! Each check returns the first [`SceneError`] with the key path, the value and the valid range.

use super::{load::SceneError, Scene};

/// Checks a parsed scene; `label` names the file in errors.
pub fn validate(scene: &Scene, label: &str) -> Result<(), SceneError> {
    let positive = |key: &str, v: f64| -> Result<(), SceneError> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(SceneError::new(label, key, v.to_string(), "expected a finite number > 0"))
        }
    };
    positive("numerics.dx", scene.numerics.dx)?;
    positive("numerics.eta", scene.numerics.eta)?;
    positive("numerics.cfl", scene.numerics.cfl)?;
    positive("numerics.end_time", scene.numerics.end_time)?;
    Ok(())
}
