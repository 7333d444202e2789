//! Sweep definitions: which (I, m, V) points to classify, with which classifier settings,
//! and where the results go.
//!
//! A definition is a JSON file:
//!
//! ```json
//! {
//!   "name": "paper-fig5",
//!   "axes": {
//!     "inertia":  {"log": {"from": 1e-5, "to": 1e-2, "count": 4}},
//!     "mass":     [1e-4, 1e-3, 1e-2, 0.1],
//!     "velocity": {"linear": {"from": 1, "to": 4, "count": 4}}
//!   },
//!   "classifier": {"rtol": 1e-8},
//!   "output": "results/paper-fig5"
//! }
//! ```
//!
//! Each axis is an explicit list of values, or `count` values spaced logarithmically or
//! linearly from `from` to `to` (both included). Generated values are rounded to 12
//! significant digits, so that `{"log": {"from": 1e-5, "to": 1e-2, "count": 4}}` gives
//! exactly `1e-5, 1e-4, 1e-3, 1e-2` and the values print cleanly. `classifier` is a
//! [`ClassifierSettings`] (missing fields take their defaults); `output` defaults to
//! `results/<name>/` (relative to the working directory).
//!
//! Unknown fields and bad values are errors that name the field and the file
//! ([`SweepError::Field`]).

use std::path::{Path, PathBuf};

use peel_model::Params;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};
use serde_json::{Map, Value};

use crate::{ClassifierSettings, SweepError};

/// The most values one axis may have, and the most points a sweep may have.
pub const MAX_AXIS_VALUES: u64 = 100_000;
pub const MAX_POINTS: usize = 10_000_000;

/// The three swept parameters, in the order of the `axes` object.
const AXIS_NAMES: [&str; 3] = ["inertia", "mass", "velocity"];

/// `count` values from `from` to `to`, both included.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Range {
    pub from: f64,
    pub to: f64,
    pub count: u64,
}

/// The values of one swept parameter, as written in the definition.
#[derive(Debug, Clone, PartialEq)]
pub enum Axis {
    /// Explicit values.
    List(Vec<f64>),
    /// Logarithmically spaced values.
    Log(Range),
    /// Linearly spaced values.
    Linear(Range),
}

impl Serialize for Axis {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Axis::List(v) => v.serialize(s),
            Axis::Log(r) | Axis::Linear(r) => {
                let key = if matches!(self, Axis::Log(_)) {
                    "log"
                } else {
                    "linear"
                };
                let mut m = s.serialize_map(Some(1))?;
                m.serialize_entry(key, r)?;
                m.end()
            }
        }
    }
}

/// Rounds to 12 significant digits (through the decimal representation, so deterministic).
fn round12(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}

impl Axis {
    /// The values, ascending, without duplicates (checked when the definition is read).
    pub fn values(&self) -> Vec<f64> {
        let mut v = match self {
            Axis::List(v) => v.clone(),
            Axis::Log(r) => spaced(r, |x| x.ln(), f64::exp),
            Axis::Linear(r) => spaced(r, |x| x, |x| x),
        };
        v.sort_by(f64::total_cmp);
        v
    }
}

fn spaced(r: &Range, to_lin: impl Fn(f64) -> f64, from_lin: impl Fn(f64) -> f64) -> Vec<f64> {
    if r.count <= 1 {
        return vec![r.from];
    }
    let (a, b) = (to_lin(r.from), to_lin(r.to));
    let last = r.count - 1;
    (0..r.count)
        .map(|i| {
            if i == 0 {
                r.from
            } else if i == last {
                r.to
            } else {
                let s = i as f64 / last as f64;
                round12(from_lin(a + s * (b - a)))
            }
        })
        .collect()
}

/// The `axes` of a definition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Axes {
    /// Moment of inertia of the roll I (kg m²).
    pub inertia: Axis,
    /// Mass of the stretched tape m (kg).
    pub mass: Axis,
    /// Pull velocity V (m/s).
    pub velocity: Axis,
}

/// A parsed and validated sweep definition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepDefinition {
    pub name: String,
    pub axes: Axes,
    /// The classifier settings, with defaults filled in.
    pub classifier: ClassifierSettings,
    /// The output directory given in the file, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub output: Option<PathBuf>,
    /// Where the definition was read from (for messages); not part of the definition.
    #[serde(skip)]
    pub origin: PathBuf,
}

fn field_err(path: &Path, field: impl Into<String>, message: impl Into<String>) -> SweepError {
    SweepError::Field {
        path: path.to_path_buf(),
        field: field.into(),
        message: message.into(),
    }
}

fn type_name(v: &Value) -> &'static str {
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
fn no_unknown(
    path: &Path,
    at: &str,
    obj: &Map<String, Value>,
    allowed: &[&str],
) -> Result<(), SweepError> {
    for k in obj.keys() {
        if !allowed.contains(&k.as_str()) {
            let field = if at.is_empty() {
                k.clone()
            } else {
                format!("{at}.{k}")
            };
            return Err(field_err(
                path,
                field,
                format!("unknown field; expected one of {}", allowed.join(", ")),
            ));
        }
    }
    Ok(())
}

fn object<'a>(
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
fn positive(path: &Path, field: &str, v: &Value) -> Result<f64, SweepError> {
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

fn parse_range(path: &Path, field: &str, v: &Value) -> Result<Range, SweepError> {
    let obj = object(path, field, v)?;
    no_unknown(path, field, obj, &["from", "to", "count"])?;
    let get = |k: &str| {
        obj.get(k)
            .ok_or_else(|| field_err(path, format!("{field}.{k}"), "missing"))
    };
    let from = positive(path, &format!("{field}.from"), get("from")?)?;
    let to = positive(path, &format!("{field}.to"), get("to")?)?;
    let count_v = get("count")?;
    let count_field = format!("{field}.count");
    let count = count_v.as_u64().ok_or_else(|| {
        field_err(
            path,
            &count_field,
            format!("expected a positive integer, found {}", render(count_v)),
        )
    })?;
    if count == 0 {
        return Err(field_err(path, count_field, "must be at least 1"));
    }
    if count > MAX_AXIS_VALUES {
        return Err(field_err(
            path,
            count_field,
            format!("must be at most {MAX_AXIS_VALUES}"),
        ));
    }
    if count == 1 && from != to {
        return Err(field_err(
            path,
            count_field,
            format!("is 1 but from ({from}) and to ({to}) differ"),
        ));
    }
    if count > 1 && from == to {
        return Err(field_err(
            path,
            count_field,
            format!("is {count} but from = to = {from}: the values would repeat"),
        ));
    }
    Ok(Range { from, to, count })
}

fn render(v: &Value) -> String {
    match v {
        Value::Number(n) => n.to_string(),
        other => type_name(other).to_string(),
    }
}

fn parse_axis(path: &Path, field: &str, v: &Value) -> Result<Axis, SweepError> {
    let axis = match v {
        Value::Array(items) => {
            if items.is_empty() {
                return Err(field_err(path, field, "empty list: an axis needs at least one value"));
            }
            if items.len() as u64 > MAX_AXIS_VALUES {
                return Err(field_err(path, field, format!("more than {MAX_AXIS_VALUES} values")));
            }
            let mut vals = Vec::with_capacity(items.len());
            for (i, item) in items.iter().enumerate() {
                vals.push(positive(path, &format!("{field}[{i}]"), item)?);
            }
            Axis::List(vals)
        }
        Value::Object(obj) => {
            no_unknown(path, field, obj, &["log", "linear"])?;
            match (obj.get("log"), obj.get("linear")) {
                (Some(r), None) => Axis::Log(parse_range(path, &format!("{field}.log"), r)?),
                (None, Some(r)) => Axis::Linear(parse_range(path, &format!("{field}.linear"), r)?),
                (Some(_), Some(_)) => {
                    return Err(field_err(path, field, "give either `log` or `linear`, not both"))
                }
                (None, None) => {
                    return Err(field_err(
                        path,
                        field,
                        "empty object: expected a list of values, {\"log\": {...}} or {\"linear\": {...}}",
                    ))
                }
            }
        }
        other => {
            return Err(field_err(
                path,
                field,
                format!(
                    "expected a list of values, {{\"log\": {{...}}}} or {{\"linear\": {{...}}}}, found {}",
                    type_name(other)
                ),
            ))
        }
    };
    // Duplicates would make two identical points, which resume could not tell apart.
    let mut vals: Vec<(f64, usize)> = match &axis {
        Axis::List(v) => v.iter().copied().zip(0..).collect(),
        _ => axis.values().into_iter().zip(0..).collect(),
    };
    vals.sort_by(|a, b| a.0.total_cmp(&b.0));
    if let Some(w) = vals.windows(2).find(|w| w[0].0 == w[1].0) {
        let (a, b) = (w[0].1.min(w[1].1), w[0].1.max(w[1].1));
        let at = match &axis {
            Axis::List(_) => format!("{field}[{b}]"),
            _ => field.to_string(),
        };
        let msg = match &axis {
            Axis::List(_) => format!("duplicate value {} (same as [{a}])", w[0].0),
            _ => format!(
                "the spacing gives the value {} twice (too many values for the range)",
                w[0].0
            ),
        };
        return Err(field_err(path, at, msg));
    }
    Ok(axis)
}

/// Only safe characters, since the name becomes a directory name.
fn check_name(path: &Path, name: &str) -> Result<(), SweepError> {
    let ok = !name.is_empty()
        && !name.starts_with('.')
        && name.len() <= 100
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
    if ok {
        Ok(())
    } else {
        Err(field_err(
            path,
            "name",
            format!("{name:?}: must be 1 to 100 of the characters A-Z a-z 0-9 - _ . and not start with a dot"),
        ))
    }
}

/// Deserialises the `classifier` object, naming the offending key when one can be found.
fn parse_classifier(path: &Path, v: Option<&Value>) -> Result<ClassifierSettings, SweepError> {
    let Some(v) = v else {
        return Ok(ClassifierSettings::default());
    };
    let obj = object(path, "classifier", v)?;
    match serde_json::from_value::<ClassifierSettings>(v.clone()) {
        Ok(s) => Ok(s),
        Err(e) => {
            // The settings have serde defaults, so each key can be tried alone to find the
            // one that fails.
            for (k, val) in obj {
                let mut one = Map::new();
                one.insert(k.clone(), val.clone());
                if let Err(e1) = serde_json::from_value::<ClassifierSettings>(Value::Object(one)) {
                    return Err(field_err(path, format!("classifier.{k}"), e1.to_string()));
                }
            }
            Err(field_err(path, "classifier", e.to_string()))
        }
    }
}

impl SweepDefinition {
    /// Reads and validates a definition file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, SweepError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| SweepError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_json_str(&text, path)
    }

    /// Parses and validates a definition; `origin` names it in error messages.
    pub fn from_json_str(text: &str, origin: impl AsRef<Path>) -> Result<Self, SweepError> {
        let path = origin.as_ref();
        let root: Value = serde_json::from_str(text).map_err(|e| SweepError::Syntax {
            path: path.to_path_buf(),
            line: e.line(),
            column: e.column(),
            message: strip_position(&e.to_string()),
        })?;
        let obj = root.as_object().ok_or_else(|| {
            field_err(
                path,
                "(top level)",
                format!("expected an object, found {}", type_name(&root)),
            )
        })?;
        no_unknown(path, "", obj, &["name", "axes", "classifier", "output"])?;
        let name = match obj.get("name") {
            None => return Err(field_err(path, "name", "missing")),
            Some(Value::String(s)) => s.clone(),
            Some(other) => {
                return Err(field_err(
                    path,
                    "name",
                    format!("expected a string, found {}", type_name(other)),
                ))
            }
        };
        check_name(path, &name)?;
        let axes_v = obj
            .get("axes")
            .ok_or_else(|| field_err(path, "axes", "missing"))?;
        let axes_obj = object(path, "axes", axes_v)?;
        no_unknown(path, "axes", axes_obj, &AXIS_NAMES)?;
        let mut parsed = Vec::with_capacity(3);
        for a in AXIS_NAMES {
            let field = format!("axes.{a}");
            let v = axes_obj
                .get(a)
                .ok_or_else(|| field_err(path, &field, "missing"))?;
            parsed.push(parse_axis(path, &field, v)?);
        }
        let velocity = parsed.pop().expect("three axes");
        let mass = parsed.pop().expect("three axes");
        let inertia = parsed.pop().expect("three axes");
        let classifier = parse_classifier(path, obj.get("classifier"))?;
        let output = match obj.get("output") {
            None | Some(Value::Null) => None,
            Some(Value::String(s)) if !s.is_empty() => Some(PathBuf::from(s)),
            Some(Value::String(_)) => return Err(field_err(path, "output", "empty path")),
            Some(other) => {
                return Err(field_err(
                    path,
                    "output",
                    format!("expected a string, found {}", type_name(other)),
                ))
            }
        };
        let def = SweepDefinition {
            name,
            axes: Axes {
                inertia,
                mass,
                velocity,
            },
            classifier,
            output,
            origin: path.to_path_buf(),
        };
        let n = def.len();
        if n > MAX_POINTS {
            return Err(field_err(
                path,
                "axes",
                format!("{n} points: at most {MAX_POINTS} allowed"),
            ));
        }
        Ok(def)
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        let n = |a: &Axis| match a {
            Axis::List(v) => v.len(),
            Axis::Log(r) | Axis::Linear(r) => r.count as usize,
        };
        n(&self.axes.inertia)
            .saturating_mul(n(&self.axes.mass))
            .saturating_mul(n(&self.axes.velocity))
    }

    /// Never true for a validated definition (every axis has a value).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The points, in a fixed order: V outermost, then I, then m, each ascending. This is
    /// also the order of the final `points.jsonl`.
    pub fn points(&self) -> Vec<Params> {
        let (is, ms, vs) = (
            self.axes.inertia.values(),
            self.axes.mass.values(),
            self.axes.velocity.values(),
        );
        let mut out = Vec::with_capacity(is.len() * ms.len() * vs.len());
        for &v in &vs {
            for &i in &is {
                for &m in &ms {
                    // Validated at parse time: every value is finite and > 0.
                    out.push(Params::new(i, m, v).expect("validated axis values"));
                }
            }
        }
        out
    }

    /// The output directory: the file's `output`, or `results/<name>`.
    pub fn default_output(&self) -> PathBuf {
        self.output
            .clone()
            .unwrap_or_else(|| Path::new("results").join(&self.name))
    }

    /// The canonical JSON that the fingerprint hashes: the expanded axis values and the full
    /// classifier settings (defaults filled in), keys sorted, no whitespace. The name and
    /// output are left out, and so is the way the axes were written (a list and a range
    /// giving the same values are the same sweep).
    pub fn canonical_json(&self) -> String {
        let axes = serde_json::json!({
            "inertia": self.axes.inertia.values(),
            "mass": self.axes.mass.values(),
            "velocity": self.axes.velocity.values(),
        });
        let classifier = serde_json::to_value(&self.classifier).unwrap_or(Value::Null);
        let mut out = String::new();
        write_canonical(
            &serde_json::json!({"axes": axes, "classifier": classifier}),
            &mut out,
        );
        out
    }

    /// A stable fingerprint of the definition: FNV-1a (64 bit) of [`Self::canonical_json`],
    /// as 16 hex digits. Equal across runs, machines and thread counts.
    pub fn fingerprint(&self) -> String {
        format!("{:016x}", fnv1a64(self.canonical_json().as_bytes()))
    }
}

/// serde_json's messages end with " at line L column C", which the error already says.
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg.to_string(),
    }
}

/// JSON with object keys sorted and no whitespace, whatever serde_json's map order.
fn write_canonical(v: &Value, out: &mut String) {
    match v {
        Value::Object(m) => {
            let mut keys: Vec<&String> = m.keys().collect();
            keys.sort();
            out.push('{');
            for (i, k) in keys.into_iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                out.push_str(&Value::String(k.clone()).to_string());
                out.push(':');
                write_canonical(&m[k], out);
            }
            out.push('}');
        }
        Value::Array(a) => {
            out.push('[');
            for (i, x) in a.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_canonical(x, out);
            }
            out.push(']');
        }
        other => out.push_str(&other.to_string()),
    }
}

/// FNV-1a, 64 bit.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv_reference_values() {
        // Published FNV-1a 64 test vectors.
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn log_axis_hits_the_decades() {
        let a = Axis::Log(Range {
            from: 1e-5,
            to: 1e-2,
            count: 4,
        });
        assert_eq!(a.values(), vec![1e-5, 1e-4, 1e-3, 1e-2]);
        let a = Axis::Linear(Range {
            from: 1.0,
            to: 4.0,
            count: 4,
        });
        assert_eq!(a.values(), vec![1.0, 2.0, 3.0, 4.0]);
    }

    #[test]
    fn canonical_sorts_keys() {
        let mut s = String::new();
        write_canonical(
            &serde_json::json!({"b": [1, 2.5], "a": {"z": null, "y": "x"}}),
            &mut s,
        );
        assert_eq!(s, r#"{"a":{"y":"x","z":null},"b":[1,2.5]}"#);
    }
}
