//! The `refine` object of a sweep definition ([`Refine`]) and how it is read. The definition
//! reads it through this file, which uses nothing of the definition (only `axis` and
//! `fields`), while the rest of `refine` works on a read definition.

use std::path::Path;

use schemars::JsonSchema;
use serde::Serialize;
use serde_json::Value;

use crate::axis::Axis;
use crate::fields::{field_err, no_unknown, object, render, type_name};
use crate::SweepError;

/// The most refinement levels: each level halves the spacing, so 10 levels are 1/1024 of
/// the coarse spacing, far below what the classifier resolves.
pub const MAX_LEVELS: u32 = 10;

/// The axes a refinement may split, in the order of the `axes` object: the I–m plane of
/// the phase diagram.
pub const REFINED_AXES: [&str; 2] = ["inertia", "mass"];

/// Adjacent values at the finest level must differ by at least this much relatively, so
/// that rounding to 12 significant digits keeps every point distinct.
const MIN_RELATIVE_STEP: f64 = 1e-9;

/// How a sweep is refined where the classes change: `{"axes": ["inertia", "mass"],
/// "levels": L, "max_points": N}`.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct Refine {
    /// The refined axes: always `["inertia", "mass"]` (the I–m plane, in log coordinates).
    pub axes: Vec<String>,
    /// Levels after the coarse grid: level `ℓ` halves the spacing `ℓ` times.
    pub levels: u32,
    /// The most points of all levels together; the refinement stops before the first level
    /// that would exceed it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_points: Option<usize>,
}

/// Reads and checks `refine` (at `field` of the definition at `path`) against the axes it
/// refines and the number of coarse points.
pub(crate) fn parse_refine(
    path: &Path,
    field: &str,
    v: &Value,
    axes: [&Axis; 2],
    coarse_points: usize,
) -> Result<Refine, SweepError> {
    let obj = object(path, field, v)?;
    no_unknown(path, field, obj, &["axes", "levels", "max_points"])?;
    let axes_field = format!("{field}.axes");
    let names = match obj.get("axes") {
        None => return Err(field_err(path, &axes_field, "missing")),
        Some(Value::Array(items)) => items
            .iter()
            .map(|x| x.as_str().map(str::to_string))
            .collect::<Option<Vec<String>>>(),
        Some(_) => None,
    };
    let mut sorted = names.clone().unwrap_or_default();
    sorted.sort();
    if sorted != REFINED_AXES {
        return Err(field_err(
            path,
            &axes_field,
            "refinement is in the I–m plane of the phase diagram: expected [\"inertia\", \"mass\"]",
        ));
    }
    let levels_field = format!("{field}.levels");
    let levels_v = obj
        .get("levels")
        .ok_or_else(|| field_err(path, &levels_field, "missing"))?;
    let levels = levels_v
        .as_u64()
        .filter(|&l| l <= MAX_LEVELS as u64)
        .ok_or_else(|| {
            field_err(
                path,
                &levels_field,
                format!(
                    "expected an integer from 0 to {MAX_LEVELS}, found {}",
                    render(levels_v)
                ),
            )
        })? as u32;
    let max_points = match obj.get("max_points") {
        None | Some(Value::Null) => None,
        Some(n) => {
            let f = format!("{field}.max_points");
            let n = n.as_u64().ok_or_else(|| {
                field_err(
                    path,
                    &f,
                    format!("expected a positive integer, found {}", type_name(n)),
                )
            })? as usize;
            if n < coarse_points {
                return Err(field_err(
                    path,
                    f,
                    format!("{n} is fewer than the {coarse_points} points of the coarse grid"),
                ));
            }
            Some(n)
        }
    };
    for (name, axis) in REFINED_AXES.iter().zip(axes) {
        check_axis(path, name, axis, levels)?;
    }
    Ok(Refine {
        axes: REFINED_AXES.iter().map(|s| s.to_string()).collect(),
        levels,
        max_points,
    })
}

/// A refined axis needs two values to have a cell, and a finest spacing that 12 significant
/// digits still tell apart.
fn check_axis(path: &Path, name: &str, axis: &Axis, levels: u32) -> Result<(), SweepError> {
    let values = axis.values();
    let field = format!("axes.{name}");
    if values.len() < 2 {
        return Err(field_err(
            path,
            field,
            "a refined axis needs at least two values (the corners of a cell)",
        ));
    }
    let steps = (1u64 << levels) as f64;
    let smallest = values
        .windows(2)
        .map(|w| (w[1] / w[0]).ln())
        .fold(f64::INFINITY, f64::min);
    if smallest / steps < MIN_RELATIVE_STEP {
        return Err(field_err(
            path,
            field,
            format!(
                "values too close for {levels} levels: the finest spacing would be below \
                 {MIN_RELATIVE_STEP:e} relative"
            ),
        ));
    }
    Ok(())
}
