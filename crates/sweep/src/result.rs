//! The record of one classified point: one JSON line of `points.jsonl` ([`PointResult`]),
//! with what went wrong, if anything, as a [`PointError`] (`{"kind", "message"}`).

use peel_solver::Stats;
use schemars::{json_schema, JsonSchema, Schema, SchemaGenerator};
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use crate::{Class, ClassifierSettings, ClassifyError, ErrorKind};

/// One classified point with its evidence. Field names are the `points.jsonl` keys.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PointResult {
    pub inertia: f64,
    pub mass: f64,
    pub velocity: f64,
    pub class: Class,
    /// Leading exponents (1/s), descending: Floquet exponents for periodic points, the real
    /// parts of the Jacobian's eigenvalues at a stable fixed point, QR exponents otherwise.
    pub exponents: Vec<f64>,
    /// Standard errors of `exponents` (0 where exact, as for Floquet and fixed points).
    pub stderr: Vec<f64>,
    /// Period (s), for periodic and long-periodic points.
    pub period: Option<f64>,
    /// Distinct section points per period (periodic), or section points seen (otherwise).
    pub section_points: Option<usize>,
    /// Time until the attractor counted as reached (s).
    pub t_transient: f64,
    /// Time over which the evidence was measured (s).
    pub t_measured: f64,
    pub liouville_mismatch: Option<f64>,
    pub stats: Stats,
    pub wall_s: f64,
    #[schemars(schema_with = "settings_schema")]
    pub settings: ClassifierSettings,
    pub version: String,
    /// Why the point failed, or what is doubtful about its class.
    pub error: Option<PointError>,
}

impl PointResult {
    /// The result with the fields that depend on the machine (wall time) cleared, for
    /// comparisons between runs.
    pub fn without_timing(&self) -> PointResult {
        PointResult {
            wall_s: 0.0,
            ..self.clone()
        }
    }
}

/// The `error` of a [`PointResult`]: a [`ClassifyError`] as recorded, `{"kind": ...,
/// "message": ...}`, so that a points file can be queried by kind.
///
/// Files written before errors had kinds hold the message alone, as a string; it reads
/// back with the kind its text shows ([`ErrorKind::of_message`]).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(from = "ErrorRecord")]
pub struct PointError {
    pub kind: ErrorKind,
    /// The error's message, one line.
    pub message: String,
}

impl From<ClassifyError> for PointError {
    fn from(e: ClassifyError) -> Self {
        PointError {
            kind: e.kind(),
            message: e.to_string(),
        }
    }
}

impl std::fmt::Display for PointError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

/// The two shapes an `error` is read from.
#[derive(Deserialize, JsonSchema)]
#[serde(
    untagged,
    expecting = "`error` must be a string or an object {\"kind\": ..., \"message\": ...}"
)]
enum ErrorRecord {
    Message(String),
    Typed(TypedRecord),
}

#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
struct TypedRecord {
    kind: ErrorKind,
    message: String,
}

impl From<ErrorRecord> for PointError {
    fn from(r: ErrorRecord) -> Self {
        match r {
            ErrorRecord::Message(message) => PointError {
                kind: ErrorKind::of_message(&message),
                message,
            },
            ErrorRecord::Typed(TypedRecord { kind, message }) => PointError { kind, message },
        }
    }
}

/// The JSON Schema of a settings object, built from [`ClassifierSettings::default`]'s JSON:
/// each field with the type and the default its default value has, no other field allowed
/// (the reader refuses unknown ones), so a new setting is in the schema by itself. The
/// `schema_with` of the fields that hold settings, and `peel schema settings`.
pub fn settings_schema(_: &mut SchemaGenerator) -> Schema {
    let defaults = serde_json::to_value(ClassifierSettings::default()).expect("serialisable");
    let props: Map<String, Value> = defaults
        .as_object()
        .expect("settings are an object")
        .iter()
        .map(|(k, v)| {
            let ty = match v {
                Value::Number(n) if n.is_u64() => {
                    serde_json::json!({"type": "integer", "minimum": 0})
                }
                Value::Number(n) if n.is_i64() => serde_json::json!({"type": "integer"}),
                Value::Number(_) => serde_json::json!({"type": "number"}),
                Value::Bool(_) => serde_json::json!({"type": "boolean"}),
                Value::String(_) => serde_json::json!({"type": "string"}),
                _ => serde_json::json!({}),
            };
            let mut ty = ty.as_object().cloned().unwrap_or_default();
            ty.insert("default".into(), v.clone());
            (k.clone(), Value::Object(ty))
        })
        .collect();
    json_schema!({
        "type": "object",
        "description": "Classifier settings: every field optional, missing fields take their defaults.",
        "properties": props,
        "additionalProperties": false,
    })
}
