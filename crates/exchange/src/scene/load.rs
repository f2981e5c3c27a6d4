//! Reading scene files: TOML text -> table -> `--set` overrides -> typed [`Scene`].
//!
//! Every failure becomes one [`SceneError`] that names the file, the dotted key path, the value
//! found and what would be valid, so a user can fix the file without reading our code.

use super::Scene;
use std::fmt;
use std::path::Path;

/// One problem in one scene file.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The file (or `--set` for an override).
    pub file: String,
    /// Dotted key path, e.g. `beam.bars[1].diameter`; empty for a syntax error of the whole file.
    pub key: String,
    /// The offending value as written, or `(missing)`.
    pub value: String,
    /// What would be valid.
    pub expected: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.key.is_empty() {
            write!(f, "{}: {}", self.file, self.expected)
        } else {
            write!(
                f,
                "{}: `{}` = {}: {}",
                self.file, self.key, self.value, self.expected
            )
        }
    }
}

impl std::error::Error for SceneError {}

impl SceneError {
    pub fn new(
        file: &str,
        key: impl Into<String>,
        value: impl Into<String>,
        expected: impl Into<String>,
    ) -> Self {
        Self {
            file: file.to_string(),
            key: key.into(),
            value: value.into(),
            expected: expected.into(),
        }
    }
}

/// One `--set` override: a dotted key path and its new value, or `None` to remove the key
/// (`KEY=` with nothing after the `=`), so that its default applies again: the way to turn off
/// an option a scene file sets, such as the steel's `cowper_symonds_c` / `_p`.
pub type Override = (String, Option<toml::Value>);

/// Splits `key=value` into a key path and a TOML value. A value that is not valid TOML
/// (`half`, `steel`) is taken as a string, so `--set model.symmetry=half` works unquoted; an
/// empty value removes the key (`--set materials.steel.cowper_symonds_c=`; `KEY=""` is the
/// empty string).
pub fn parse_override(text: &str) -> Result<Override, SceneError> {
    let Some((key, raw)) = text.split_once('=') else {
        return Err(SceneError::new(
            "--set",
            text,
            "(no `=`)",
            "expected KEY=VALUE, e.g. numerics.dx=0.01",
        ));
    };
    let key = key.trim();
    if key.is_empty() || key.split('.').any(|p| p.is_empty()) {
        return Err(SceneError::new(
            "--set",
            key,
            raw,
            "expected a dotted key such as numerics.end_time",
        ));
    }
    let raw = raw.trim();
    if raw.is_empty() {
        return Ok((key.to_string(), None));
    }
    let value = match toml::from_str::<toml::Table>(&format!("v = {raw}")) {
        Ok(mut t) => t.remove("v").expect("parsed table has v"),
        Err(_) => toml::Value::String(raw.to_string()),
    };
    Ok((key.to_string(), Some(value)))
}

/// Sets each dotted key in `root` (a table), creating intermediate tables, or removes it (an
/// override without a value; a key that is not there is left so). A numeric component indexes
/// an array (`bodies.0.velocity`).
pub fn apply_overrides(root: &mut toml::Value, overrides: &[Override]) -> Result<(), SceneError> {
    for (key, value) in overrides {
        let parts: Vec<&str> = key.split('.').collect();
        let mut cur: &mut toml::Value = root;
        for (i, part) in parts.iter().enumerate() {
            let last = i + 1 == parts.len();
            let here = parts[..=i].join(".");
            cur = match cur {
                toml::Value::Table(t) => {
                    if last {
                        match value {
                            Some(v) => t.insert(part.to_string(), v.clone()),
                            None => t.remove(*part),
                        };
                        break;
                    }
                    t.entry(part.to_string())
                        .or_insert_with(|| toml::Value::Table(toml::Table::new()))
                }
                toml::Value::Array(a) => {
                    let idx: usize = part.parse().map_err(|_| {
                        SceneError::new(
                            "--set",
                            &here,
                            part.to_string(),
                            "expected an array index (0, 1, ...)",
                        )
                    })?;
                    let len = a.len();
                    let slot = a.get_mut(idx).ok_or_else(|| {
                        SceneError::new(
                            "--set",
                            &here,
                            idx.to_string(),
                            format!("index out of range: the array has {len} entries"),
                        )
                    })?;
                    if last {
                        let Some(v) = value else {
                            return Err(SceneError::new(
                                "--set",
                                &here,
                                "(no value)",
                                "an array entry cannot be removed; give a value",
                            ));
                        };
                        *slot = v.clone();
                        break;
                    }
                    slot
                }
                other => {
                    return Err(SceneError::new(
                        "--set",
                        &here,
                        other.to_string(),
                        "cannot set a key below a plain value",
                    ))
                }
            };
        }
    }
    Ok(())
}

impl Scene {
    /// Reads a scene file and applies `key=value` overrides.
    pub fn from_file(path: &Path, overrides: &[String]) -> Result<Scene, SceneError> {
        let label = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| {
            SceneError::new(&label, "", "", format!("cannot read the scene file: {e}"))
        })?;
        Scene::from_toml_str(&text, &label, overrides)
    }

    /// Parses scene text (`label` names it in errors), applies overrides, and checks values.
    pub fn from_toml_str(
        text: &str,
        label: &str,
        overrides: &[String],
    ) -> Result<Scene, SceneError> {
        let table: toml::Table = toml::from_str(text).map_err(|e| syntax_error(label, text, &e))?;
        let parsed = overrides
            .iter()
            .map(|o| parse_override(o))
            .collect::<Result<Vec<_>, _>>()?;
        Scene::from_table(table, label, &parsed)
    }

    /// Typed scene from a TOML table after overrides; runs [`super::validate`].
    pub fn from_table(
        table: toml::Table,
        label: &str,
        overrides: &[Override],
    ) -> Result<Scene, SceneError> {
        let mut value = toml::Value::Table(table);
        apply_overrides(&mut value, overrides)?;
        let snapshot = value.clone();
        let scene: Scene = serde_path_to_error::deserialize(value).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            typed_error(label, &snapshot, &path, &inner.to_string())
        })?;
        super::validate::validate(&scene, label)?;
        Ok(scene)
    }

    /// The scene as TOML text; parsing it back gives an equal scene.
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a scene always serializes to TOML")
    }
}

fn syntax_error(label: &str, text: &str, e: &toml::de::Error) -> SceneError {
    let msg = e.message().to_string();
    let loc = e.span().map(|s| {
        let before = &text[..s.start.min(text.len())];
        let line = before.matches('\n').count() + 1;
        let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
        format!("line {line}, column {col}: ")
    });
    SceneError::new(
        label,
        "",
        "",
        format!(
            "{}{msg} (the file is not valid TOML)",
            loc.unwrap_or_default()
        ),
    )
}

/// Turns a serde error at `path` into a SceneError with the key and value spelled out.
fn typed_error(label: &str, root: &toml::Value, path: &str, msg: &str) -> SceneError {
    let path = if path == "." {
        String::new()
    } else {
        path.to_string()
    };
    // toml appends "in `table`" on a second line; the path already says where.
    let msg = msg.lines().next().unwrap_or_default();
    let join = |field: &str| {
        if path.is_empty() {
            field.to_string()
        } else if path == field || path.ends_with(&format!(".{field}")) {
            path.clone()
        } else {
            format!("{path}.{field}")
        }
    };
    if let Some(field) = backticked(msg, "unknown field `") {
        let key = join(&field);
        let value = lookup(root, &key).map_or("(missing)".to_string(), |v| v.to_string());
        let valid = msg
            .split_once(", expected ")
            .map(|(_, r)| r.to_string())
            .unwrap_or_default();
        return SceneError::new(
            label,
            key,
            value,
            format!("unknown key; valid keys here: {valid}"),
        );
    }
    if let Some(field) = backticked(msg, "missing field `") {
        return SceneError::new(label, join(&field), "(missing)", "this key is required");
    }
    if let Some(variant) = backticked(msg, "unknown variant `") {
        let valid = msg
            .split_once(", expected ")
            .map(|(_, r)| r.to_string())
            .unwrap_or_default();
        return SceneError::new(
            label,
            path,
            format!("\"{variant}\""),
            format!("not a valid choice; expected {valid}"),
        );
    }
    let value = lookup(root, &path).map_or("(missing)".to_string(), |v| v.to_string());
    SceneError::new(label, path, value, msg.to_string())
}

fn backticked(msg: &str, prefix: &str) -> Option<String> {
    let start = msg.find(prefix)? + prefix.len();
    let rest = &msg[start..];
    Some(rest[..rest.find('`')?].to_string())
}

/// Finds `a.b[2].c` (or `a.b.2.c`) in a TOML value.
fn lookup<'a>(root: &'a toml::Value, path: &str) -> Option<&'a toml::Value> {
    let mut cur = root;
    for part in path
        .replace('[', ".")
        .replace(']', "")
        .split('.')
        .filter(|p| !p.is_empty())
    {
        cur = match cur {
            toml::Value::Table(t) => t.get(part)?,
            toml::Value::Array(a) => a.get(part.parse::<usize>().ok()?)?,
            _ => return None,
        };
    }
    Some(cur)
}
