//! Reading a scene: RON parsing with file:line:column errors, `--set` overrides by field path,
//! then validation. Nothing is written anywhere until a scene has passed all three.

use super::spec::SceneSpec;
pub use super::field_error::FieldError;
use super::validate::validate;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Why a scene could not be used.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("cannot read scene {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}:{line}:{col}: {message}")]
    Syntax {
        path: PathBuf,
        line: usize,
        col: usize,
        message: String,
    },
    #[error("{path}: `{field}`: {reason}")]
    Invalid {
        path: PathBuf,
        field: String,
        reason: String,
    },
    #[error("--set {assignment}: {reason}")]
    Override { assignment: String, reason: String },
}

/// Loads, overrides and validates the scene at `path`.
pub fn load_scene(path: &Path, overrides: &[String]) -> Result<SceneSpec, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_scene(&text, path, overrides)
}

/// Parses scene text; `path` only labels errors.
pub fn parse_scene(text: &str, path: &Path, overrides: &[String]) -> Result<SceneSpec, SceneError> {
    let mut spec: SceneSpec =
        ron::Options::default()
            .from_str(text)
            .map_err(|e| SceneError::Syntax {
                path: path.to_owned(),
                line: e.span.start.line,
                col: e.span.start.col,
                message: e.code.to_string(),
            })?;
    for assignment in overrides {
        spec = apply_override(&spec, assignment)?;
    }
    validate(&spec).map_err(|e| SceneError::Invalid {
        path: path.to_owned(),
        field: e.field,
        reason: e.reason,
    })?;
    Ok(spec)
}

/// Applies `key.path=value` to a scene. The value is JSON (numbers, `[..]` lists, `true`, `null`,
/// `{"Tait":{"gamma":7}}`); anything that is not JSON is taken as a string, so enum names such as
/// `kernel=WendlandC2` need no quotes.
pub fn apply_override(spec: &SceneSpec, assignment: &str) -> Result<SceneSpec, SceneError> {
    let err = |reason: String| SceneError::Override {
        assignment: assignment.to_owned(),
        reason,
    };
    let (key, raw) = assignment
        .split_once('=')
        .ok_or_else(|| err("expected key=value".into()))?;
    let mut tree = serde_json::to_value(spec).map_err(|e| err(e.to_string()))?;
    let mut node = &mut tree;
    let segments: Vec<&str> = key.trim().split('.').collect();
    for (k, &seg) in segments.iter().enumerate() {
        node = match node {
            // An optional field left out of the serialised scene (e.g. `periodic`) may be set:
            // the scene's own parser then refuses names that are not fields.
            Value::Object(map) => {
                if k + 1 == segments.len()
                    && !map.contains_key(seg)
                    && SceneSpec::optional_field(seg)
                {
                    map.insert(seg.to_owned(), Value::Null);
                }
                let keys: Vec<String> = map.keys().cloned().collect();
                map.get_mut(seg).ok_or_else(|| {
                    err(format!(
                        "no field `{seg}` here; fields are {}",
                        keys.join(", ")
                    ))
                })?
            }
            Value::Array(items) => {
                let len = items.len();
                let idx: usize = seg
                    .parse()
                    .map_err(|_| err(format!("`{seg}` is not an index into a list")))?;
                items
                    .get_mut(idx)
                    .ok_or_else(|| err(format!("index {idx} out of range (list has {len})")))?
            }
            _ => {
                return Err(err(format!(
                    "`{seg}`: the field before it has no sub-fields"
                )));
            }
        };
    }
    *node =
        serde_json::from_str(raw.trim()).unwrap_or_else(|_| Value::String(raw.trim().to_owned()));
    serde_json::from_value(tree).map_err(|e| err(format!("the scene no longer reads: {e}")))
}

/// Writes `spec` back as RON (pretty, round-trips through [`parse_scene`]).
pub fn to_ron(spec: &SceneSpec) -> String {
    ron::ser::to_string_pretty(spec, ron::ser::PrettyConfig::default().struct_names(true))
        .expect("a scene always serialises")
}
