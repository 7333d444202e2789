//! The points of a sweep as a table of named, typed columns: what `points.parquet` holds
//! and what the Python package's `peel.load` hands to pandas.
//!
//! The columns are derived from the JSON of the records, not from a list of fields, so a
//! field the record gains (the classifier's evidence, say) becomes a column without a
//! change here:
//!
//! - a nested object is flattened, its keys joined by dots (`stats.n_steps`,
//!   `error.kind`); a row where the object is `null` has `null` in each of its columns;
//! - a column's type is the one its values share: integers (`Int`), numbers (`Float`;
//!   integers mixed with other numbers widen to it), booleans, strings, or lists of numbers
//!   (`FloatList`, e.g. `exponents`); a column whose values are all `null` is `Null`; any
//!   other mix (lists of objects, values of different types) is kept as one JSON text per
//!   row (`Json`);
//! - the coordinates and the class come first (`inertia`, `mass`, `velocity`, `class`),
//!   the other columns follow in the order of their names.

use std::collections::BTreeMap;

use serde_json::Value;

use crate::PointResult;

/// The columns that lead, in this order.
const LEADING: [&str; 4] = ["inertia", "mass", "velocity", "class"];

/// One column: a name and a value per row.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub name: String,
    pub values: Values,
}

/// The values of a column, one per row, `None` for a `null`.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    Int(Vec<Option<i64>>),
    Float(Vec<Option<f64>>),
    Bool(Vec<Option<bool>>),
    Text(Vec<Option<String>>),
    FloatList(Vec<Option<Vec<f64>>>),
    /// Values of no single type, each as JSON text.
    Json(Vec<Option<String>>),
    /// Every value `null`: the number of rows.
    Null(usize),
}

/// The kinds of value found at one path.
#[derive(Debug, Default, Clone, Copy)]
struct Kinds {
    int: bool,
    float: bool,
    boolean: bool,
    text: bool,
    num_list: bool,
    other: bool,
}

impl Kinds {
    fn add(&mut self, v: &Value) {
        match v {
            Value::Null | Value::Object(_) => {}
            Value::Bool(_) => self.boolean = true,
            Value::Number(n) if n.as_i64().is_some() => self.int = true,
            Value::Number(_) => self.float = true,
            Value::String(_) => self.text = true,
            Value::Array(a) if a.iter().all(Value::is_number) => self.num_list = true,
            Value::Array(_) => self.other = true,
        }
    }
}

/// Every leaf path of `v` (dot-joined below `prefix`) with the kinds of value found there,
/// in `paths`; an object is walked into, anything else is a leaf.
fn walk(prefix: &str, v: &Value, paths: &mut BTreeMap<String, Kinds>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                walk(&p, x, paths);
            }
        }
        // A null at a path that is an object in other rows adds no column of its own.
        Value::Null => {
            paths.entry(prefix.to_string()).or_default();
        }
        _ => paths.entry(prefix.to_string()).or_default().add(v),
    }
}

/// The value at a dot-joined `path` of `v`, `None` where it or an object above it is
/// missing or `null`.
fn at<'a>(v: &'a Value, path: &str) -> Option<&'a Value> {
    let mut cur = v;
    for k in path.split('.') {
        cur = cur.as_object()?.get(k)?;
    }
    (!cur.is_null()).then_some(cur)
}

/// The points as columns (see the module docs). Rows are in the order given.
pub fn columns(points: &[PointResult]) -> Vec<Column> {
    let rows: Vec<Value> = points
        .iter()
        .map(|p| serde_json::to_value(p).expect("a record serialises"))
        .collect();
    columns_of(&rows)
}

/// [`columns`] of JSON records.
pub fn columns_of(rows: &[Value]) -> Vec<Column> {
    let mut paths = BTreeMap::new();
    for r in rows {
        walk("", r, &mut paths);
    }
    // A path that is an object somewhere has its own columns below it; the rows where it
    // is null were recorded as a leaf, which is dropped.
    let parents: Vec<String> = paths
        .keys()
        .filter_map(|p| p.rsplit_once('.').map(|(a, _)| a.to_string()))
        .collect();
    for p in parents {
        let mut prefix = String::new();
        for part in p.split('.') {
            if !prefix.is_empty() {
                prefix.push('.');
            }
            prefix.push_str(part);
            if paths.get(&prefix).is_some_and(is_empty) {
                paths.remove(&prefix);
            }
        }
    }
    let mut names: Vec<&String> = paths.keys().collect();
    names.sort_by_key(|n| {
        (
            LEADING.iter().position(|l| l == n).unwrap_or(LEADING.len()),
            n.to_string(),
        )
    });
    names
        .into_iter()
        .map(|name| Column {
            name: name.clone(),
            values: values(rows, name, paths[name]),
        })
        .collect()
}

fn is_empty(k: &Kinds) -> bool {
    !(k.int || k.float || k.boolean || k.text || k.num_list || k.other)
}

/// The values of the column at `path`, of the type its kinds allow.
fn values(rows: &[Value], path: &str, k: Kinds) -> Values {
    let get = |r| at(r, path);
    let single = [k.int || k.float, k.boolean, k.text, k.num_list]
        .iter()
        .filter(|&&b| b)
        .count()
        == 1
        && !k.other;
    if is_empty(&k) {
        Values::Null(rows.len())
    } else if single && k.int && !k.float {
        Values::Int(
            rows.iter()
                .map(|r| get(r).and_then(Value::as_i64))
                .collect(),
        )
    } else if single && (k.int || k.float) {
        Values::Float(
            rows.iter()
                .map(|r| get(r).and_then(Value::as_f64))
                .collect(),
        )
    } else if single && k.boolean {
        Values::Bool(
            rows.iter()
                .map(|r| get(r).and_then(Value::as_bool))
                .collect(),
        )
    } else if single && k.text {
        Values::Text(
            rows.iter()
                .map(|r| get(r).and_then(Value::as_str).map(str::to_string))
                .collect(),
        )
    } else if single && k.num_list {
        Values::FloatList(
            rows.iter()
                .map(|r| {
                    get(r)
                        .and_then(Value::as_array)
                        .map(|a| a.iter().filter_map(Value::as_f64).collect())
                })
                .collect(),
        )
    } else {
        Values::Json(rows.iter().map(|r| get(r).map(Value::to_string)).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn col<'a>(cols: &'a [Column], name: &str) -> &'a Values {
        &cols
            .iter()
            .find(|c| c.name == name)
            .unwrap_or_else(|| panic!("no column {name}"))
            .values
    }

    #[test]
    fn nested_objects_flatten_and_types_follow_the_values() {
        let rows = vec![
            json!({"class": "periodic", "velocity": 1.0, "inertia": 0.1, "mass": 1e-3,
                   "n": 3, "x": 2, "exponents": [0.5, -1.0], "error": null, "all_null": null,
                   "evidence": {"test01": {"k": 0.1, "ok": true}, "windows": [{"a": 1}]},
                   "mixed": "a"}),
            json!({"class": "chaotic", "velocity": 2.0, "inertia": 0.2, "mass": 1e-2,
                   "n": 4, "x": 2.5, "exponents": [1.0], "error": {"kind": "solver", "message": "m"},
                   "all_null": null, "evidence": null, "mixed": 1}),
        ];
        let cols = columns_of(&rows);
        let names: Vec<&str> = cols.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "inertia",
                "mass",
                "velocity",
                "class",
                "all_null",
                "error.kind",
                "error.message",
                "evidence.test01.k",
                "evidence.test01.ok",
                "evidence.windows",
                "exponents",
                "mixed",
                "n",
                "x"
            ]
        );
        assert_eq!(col(&cols, "n"), &Values::Int(vec![Some(3), Some(4)]));
        assert_eq!(col(&cols, "x"), &Values::Float(vec![Some(2.0), Some(2.5)]));
        assert_eq!(col(&cols, "all_null"), &Values::Null(2));
        assert_eq!(
            col(&cols, "error.kind"),
            &Values::Text(vec![None, Some("solver".into())])
        );
        assert_eq!(
            col(&cols, "evidence.test01.ok"),
            &Values::Bool(vec![Some(true), None])
        );
        assert_eq!(
            col(&cols, "evidence.windows"),
            &Values::Json(vec![Some(r#"[{"a":1}]"#.into()), None])
        );
        assert_eq!(
            col(&cols, "exponents"),
            &Values::FloatList(vec![Some(vec![0.5, -1.0]), Some(vec![1.0])])
        );
        assert_eq!(
            col(&cols, "mixed"),
            &Values::Json(vec![Some("\"a\"".into()), Some("1".into())])
        );
    }
}
