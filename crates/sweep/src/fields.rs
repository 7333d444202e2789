//! Reading JSON input files with errors that name the file and the field: the helpers
//! behind the sweep definition ([`crate::definition`]), its axes ([`crate::axis`]) and
//! classifier settings files ([`crate::record`]).

use std::path::Path;

use serde_json::{Map, Value};

use crate::SweepError;

/// Parses `text` as JSON; a syntax error names `path` with its line and column.
pub(crate) fn parse_json(text: &str, path: &Path) -> Result<Value, SweepError> {
    serde_json::from_str(text).map_err(|e| SweepError::Syntax {
        path: path.to_path_buf(),
        line: e.line(),
        column: e.column(),
        message: strip_position(&e.to_string()),
    })
}

/// Reads the file at `path` as text.
pub(crate) fn read_text(path: &Path) -> Result<String, SweepError> {
    std::fs::read_to_string(path).map_err(|cause| SweepError::Read {
        path: path.to_path_buf(),
        cause,
    })
}

/// Key `key` of the object at `prefix`: `prefix.key`, or `key` alone at the top level. A
/// key that is not a plain name is quoted as in JSON, so that an empty key shows and a
/// control character cannot break the one-line message.
pub(crate) fn join(prefix: &str, key: &str) -> String {
    let plain = !key.is_empty()
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-'));
    let key = if plain {
        key.to_string()
    } else {
        Value::String(key.to_string()).to_string()
    };
    if prefix.is_empty() {
        key
    } else {
        format!("{prefix}.{key}")
    }
}

pub(crate) fn field_err(
    path: &Path,
    field: impl Into<String>,
    message: impl Into<String>,
) -> SweepError {
    SweepError::Field {
        path: path.to_path_buf(),
        field: field.into(),
        message: one_line(&message.into()),
    }
}

/// `s` with its control characters escaped: serde's messages quote unknown keys and
/// variants as they are, and a newline in one would break the one-line message.
pub(crate) fn one_line(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

pub(crate) fn type_name(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "a list",
        Value::Object(_) => "an object",
    }
}

/// Checks that `obj` has only the keys in `allowed`.
pub(crate) fn no_unknown(
    path: &Path,
    at: &str,
    obj: &Map<String, Value>,
    allowed: &[&str],
) -> Result<(), SweepError> {
    for k in obj.keys() {
        if !allowed.contains(&k.as_str()) {
            return Err(field_err(
                path,
                join(at, k),
                format!("unknown field; expected one of {}", allowed.join(", ")),
            ));
        }
    }
    Ok(())
}

pub(crate) fn object<'a>(
    path: &Path,
    field: &str,
    v: &'a Value,
) -> Result<&'a Map<String, Value>, SweepError> {
    v.as_object().ok_or_else(|| {
        field_err(
            path,
            field,
            format!("expected an object, found {}", type_name(v)),
        )
    })
}

/// A finite number > 0.
pub(crate) fn positive(path: &Path, field: &str, v: &Value) -> Result<f64, SweepError> {
    let x = v.as_f64().ok_or_else(|| {
        field_err(
            path,
            field,
            format!("expected a number, found {}", type_name(v)),
        )
    })?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(field_err(
            path,
            field,
            format!("must be finite and > 0, got {x}"),
        ))
    }
}

pub(crate) fn render(v: &Value) -> String {
    match v {
        Value::Number(n) => n.to_string(),
        other => type_name(other).to_string(),
    }
}

/// serde_json's messages end with " at line L column C", which the error already says.
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg.to_string(),
    }
}
