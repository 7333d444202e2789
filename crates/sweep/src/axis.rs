//! The axes of a sweep definition: each an explicit list of values, or `count` values
//! spaced logarithmically or linearly from `from` to `to` ([`Axis`], [`Range`]), and how
//! they are read from the definition's JSON.

use std::path::Path;

use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};
use serde_json::Value;

use crate::fields::{field_err, no_unknown, object, positive, render, type_name};
use crate::SweepError;

/// The most values one axis may have.
pub const MAX_AXIS_VALUES: u64 = 100_000;

/// `count` values from `from` to `to`, both included.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct Range {
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub from: f64,
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub to: f64,
    #[schemars(range(min = 1, max = MAX_AXIS_VALUES))]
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

/// A list of positive values, or `{"log": Range}`, or `{"linear": Range}`.
impl schemars::JsonSchema for Axis {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Axis".into()
    }

    fn json_schema(g: &mut schemars::SchemaGenerator) -> schemars::Schema {
        let range = g.subschema_for::<Range>();
        schemars::json_schema!({
            "oneOf": [
                {"type": "array", "minItems": 1, "maxItems": MAX_AXIS_VALUES,
                 "items": {"type": "number", "exclusiveMinimum": 0}},
                {"type": "object", "properties": {"log": range}, "required": ["log"],
                 "additionalProperties": false},
                {"type": "object", "properties": {"linear": range}, "required": ["linear"],
                 "additionalProperties": false},
            ]
        })
    }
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
pub(crate) fn round12(x: f64) -> f64 {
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

pub(crate) fn parse_axis(path: &Path, field: &str, v: &Value) -> Result<Axis, SweepError> {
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
