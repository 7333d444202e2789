//! Classifier settings files (`peel classify --settings FILE`, and the `classifier` object
//! of a sweep definition): a JSON object of [`ClassifierSettings`] fields, missing fields
//! taking their defaults. A bad value is an error naming the file and the field.

use std::path::Path;

use serde_json::{Map, Value};

use crate::fields::{field_err, join, object, parse_json, read_text};
use crate::{ClassifierSettings, SweepError};

impl ClassifierSettings {
    /// Reads a settings file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, SweepError> {
        let path = path.as_ref();
        Self::from_json_str(&read_text(path)?, path)
    }

    /// Parses settings; `origin` names them in error messages.
    pub fn from_json_str(text: &str, origin: impl AsRef<Path>) -> Result<Self, SweepError> {
        let path = origin.as_ref();
        parse_settings(path, "", &parse_json(text, path)?)
    }
}

/// Deserialises the settings object `v`, found at `prefix` of the file at `path` (`""` for
/// a whole file), naming the offending key when one can be found.
pub(crate) fn parse_settings(
    path: &Path,
    prefix: &str,
    v: &Value,
) -> Result<ClassifierSettings, SweepError> {
    let at = if prefix.is_empty() {
        "(top level)"
    } else {
        prefix
    };
    let obj = object(path, at, v)?;
    match serde_json::from_value::<ClassifierSettings>(v.clone()) {
        Ok(s) => Ok(s),
        Err(e) => {
            // The settings have serde defaults, so each key can be tried alone to find the
            // one that fails.
            for (k, val) in obj {
                let mut one = Map::new();
                one.insert(k.clone(), val.clone());
                if let Err(e1) = serde_json::from_value::<ClassifierSettings>(Value::Object(one)) {
                    return Err(field_err(path, join(prefix, k), e1.to_string()));
                }
            }
            Err(field_err(path, at, e.to_string()))
        }
    }
}
