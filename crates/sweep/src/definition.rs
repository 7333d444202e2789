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
//! An optional `refine` object (`{"axes": ["inertia", "mass"], "levels": L, "max_points":
//! N}`) makes the grid the coarse level of a refined sweep ([`crate::refine`]).
//!
//! Unknown fields and bad values are errors that name the field and the file
//! ([`SweepError::Field`]).

use std::path::{Path, PathBuf};

use peel_model::Params;
use schemars::JsonSchema;
use serde::Serialize;
use serde_json::Value;

use crate::axis::parse_axis;
pub use crate::axis::{Axis, Range, MAX_AXIS_VALUES};
use crate::bifurcation::ParamAxis;
use crate::fields::{field_err, no_unknown, object, parse_json, read_text, type_name};
use crate::record::parse_settings;
use crate::refine::spec::{parse_refine, Refine};
use crate::{ClassifierSettings, SweepError};

/// The most points a sweep may have.
pub const MAX_POINTS: usize = 10_000_000;

/// The three swept parameters, in the order of the `axes` object.
const AXIS_NAMES: [&str; 3] = ["inertia", "mass", "velocity"];

/// The `axes` of a definition.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct Axes {
    /// Moment of inertia of the roll I (kg m²).
    pub inertia: Axis,
    /// Mass of the stretched tape m (kg).
    pub mass: Axis,
    /// Pull velocity V (m/s).
    pub velocity: Axis,
}

/// A parsed and validated sweep definition.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct SweepDefinition {
    /// The sweep's name, also its default output directory `results/<name>`.
    #[schemars(regex(pattern = r"^[A-Za-z0-9_-][A-Za-z0-9_.-]{0,99}$"))]
    pub name: String,
    pub axes: Axes,
    /// The classifier settings, with defaults filled in.
    #[schemars(default)]
    pub classifier: ClassifierSettings,
    /// The output directory given in the file, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub output: Option<PathBuf>,
    /// Refinement of the grid where the classes change; the axes are then its coarse level.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub refine: Option<Refine>,
    /// A continuation sweep: the lines along an axis walked up and down, each point
    /// seeded by its neighbour's final state (see `lines`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub continuation: Option<Continuation>,
    /// Where the definition was read from (for messages); not part of the definition.
    #[serde(skip)]
    pub origin: PathBuf,
}

/// `"continuation": {"axis": "mass"}`: the axis whose lines are walked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct Continuation {
    pub axis: ParamAxis,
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

impl SweepDefinition {
    /// Reads and validates a definition file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, SweepError> {
        let path = path.as_ref();
        Self::from_json_str(&read_text(path)?, path)
    }

    /// Parses a definition recorded by peel (the `definition` of a directory's `sweep.json`).
    /// A recorded classifier without `integrator` is a Rosenbrock one (recorded settings
    /// leave `rosenbrock` out, and every definition written while it was the default left
    /// it out), so the key is put back before the definition is read as a user's, where a
    /// missing `integrator` is the default, the NDF.
    pub fn from_recorded(definition: &Value, origin: impl AsRef<Path>) -> Result<Self, SweepError> {
        let mut def = definition.clone();
        if let Some(Value::Object(c)) = def.get_mut("classifier") {
            c.entry("integrator")
                .or_insert_with(|| Value::String("rosenbrock".into()));
        }
        Self::from_json_str(&def.to_string(), origin)
    }

    /// Parses and validates a definition; `origin` names it in error messages.
    pub fn from_json_str(text: &str, origin: impl AsRef<Path>) -> Result<Self, SweepError> {
        let path = origin.as_ref();
        let root = parse_json(text, path)?;
        let obj = root.as_object().ok_or_else(|| {
            field_err(
                path,
                "(top level)",
                format!("expected an object, found {}", type_name(&root)),
            )
        })?;
        no_unknown(
            path,
            "",
            obj,
            &[
                "name",
                "axes",
                "classifier",
                "output",
                "refine",
                "continuation",
            ],
        )?;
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
        let classifier = match obj.get("classifier") {
            Some(v) => parse_settings(path, "classifier", v)?,
            None => ClassifierSettings::default(),
        };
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
        let mut def = SweepDefinition {
            name,
            axes: Axes {
                inertia,
                mass,
                velocity,
            },
            classifier,
            output,
            refine: None,
            continuation: None,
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
        if let Some(v) = obj.get("refine").filter(|v| !v.is_null()) {
            let axes = [&def.axes.inertia, &def.axes.mass];
            def.refine = Some(parse_refine(path, "refine", v, axes, n)?);
        }
        if let Some(v) = obj.get("continuation").filter(|v| !v.is_null()) {
            let axis = parse_continuation(path, v, def.refine.is_some())?;
            def.continuation = Some(Continuation { axis });
        }
        Ok(def)
    }

    /// The number of points (of the coarse grid, for a refined sweep).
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
    /// also the order of the final `points.jsonl`. For a refined sweep, the coarse grid:
    /// the later levels depend on its results ([`crate::refine::Plan`]).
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

    /// The canonical JSON that the fingerprint hashes: the expanded axis values, the full
    /// classifier settings (defaults filled in) and the refinement if any, keys sorted, no
    /// whitespace. The name and output are left out, and so is the way the axes were written
    /// (a list and a range giving the same values are the same sweep).
    pub fn canonical_json(&self) -> String {
        let axes = serde_json::json!({
            "inertia": self.axes.inertia.values(),
            "mass": self.axes.mass.values(),
            "velocity": self.axes.velocity.values(),
        });
        let classifier = serde_json::to_value(&self.classifier).unwrap_or(Value::Null);
        let mut canonical = serde_json::json!({"axes": axes, "classifier": classifier});
        // Only when present, so that a grid keeps the fingerprint it always had.
        if let Some(r) = &self.refine {
            canonical["refine"] = serde_json::to_value(r).unwrap_or(Value::Null);
        }
        if let Some(a) = &self.continuation {
            canonical["continuation"] = serde_json::to_value(a).unwrap_or(Value::Null);
        }
        let mut out = String::new();
        write_canonical(&canonical, &mut out);
        out
    }

    /// A stable fingerprint of the definition: FNV-1a (64 bit) of [`Self::canonical_json`],
    /// as 16 hex digits. Equal across runs, machines and thread counts.
    pub fn fingerprint(&self) -> String {
        format!("{:016x}", fnv1a64(self.canonical_json().as_bytes()))
    }
}

/// `{"axis": "inertia" | "mass" | "velocity"}`; not with a refinement (the refined points
/// of a level are not lines).
fn parse_continuation(path: &Path, v: &Value, refined: bool) -> Result<ParamAxis, SweepError> {
    let obj = object(path, "continuation", v)?;
    no_unknown(path, "continuation", obj, &["axis"])?;
    if refined {
        return Err(field_err(
            path,
            "continuation",
            "a continuation sweep cannot be refined (leave out one of `refine`, `continuation`)",
        ));
    }
    match obj.get("axis").and_then(Value::as_str) {
        Some("inertia") => Ok(ParamAxis::Inertia),
        Some("mass") => Ok(ParamAxis::Mass),
        Some("velocity") => Ok(ParamAxis::Velocity),
        Some(other) => Err(field_err(
            path,
            "continuation.axis",
            format!("{other:?}: expected \"inertia\", \"mass\" or \"velocity\""),
        )),
        None => Err(field_err(
            path,
            "continuation.axis",
            "missing (a string: \"inertia\", \"mass\" or \"velocity\")",
        )),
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
    fn canonical_sorts_keys() {
        let mut s = String::new();
        write_canonical(
            &serde_json::json!({"b": [1, 2.5], "a": {"z": null, "y": "x"}}),
            &mut s,
        );
        assert_eq!(s, r#"{"a":{"y":"x","z":null},"b":[1,2.5]}"#);
    }
}
