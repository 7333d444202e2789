//! Sweeps: `sweep` (the runner of `peel sweep`, resumable, with the phase diagram) and
//! `load` (a results directory's points as typed columns, for pandas).

use std::path::PathBuf;

use peel_sweep::request;
use peel_sweep::store::{read_points, POINTS_FILE, SWEEP_FILE};
use peel_sweep::table::{columns, Values};
use peel_sweep::{Progress, SweepDefinition};
use peel_sweep::{RunOptions, Runner};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyList};

use crate::worker::{self, Cancel, Reporter};
use crate::{range_error, sweep_error, value_error, Failure};

/// Runs a sweep definition (a file, or JSON text named `origin`) as `peel sweep` does:
/// resumable `points.jsonl`, then the sorted file, `points.parquet`, `summary.json` and the
/// phase diagram. Returns the summary (JSON, with `out_dir`). `progress` gets a JSON object
/// per finished point (`done`, `total`, `resumed`, `counts`, `last`).
#[pyfunction]
#[pyo3(signature = (definition_file, definition_json, origin, out, threads, force_new, shard, progress))]
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    py: Python<'_>,
    definition_file: Option<PathBuf>,
    definition_json: Option<String>,
    origin: String,
    out: Option<PathBuf>,
    threads: Option<usize>,
    force_new: bool,
    shard: Option<String>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<String> {
    let def = match (&definition_file, definition_json) {
        (Some(f), _) => SweepDefinition::from_file(f),
        (None, Some(text)) => SweepDefinition::from_json_str(&text, &origin),
        (None, None) => return Err(value_error("no sweep definition given")),
    }
    .map_err(sweep_error)?;
    let threads = request::threads(threads).map_err(range_error)?;
    let shard = request::shard(shard.as_deref(), |k| std::env::var(k).ok())
        .map_err(sweep_error)?
        .map(|(s, _)| s);
    let out_dir = out.unwrap_or_else(|| def.default_output());
    let mut opts = RunOptions::new(&out_dir);
    opts.threads = threads;
    opts.force_new = force_new;
    opts.shard = shard;
    let out = worker::run(
        py,
        progress.as_ref(),
        move |cancel: Cancel, report: Reporter<_>| -> Result<String, Failure> {
            let on_progress = |p: &Progress<'_>| {
                report.send(
                    serde_json::json!({
                        "done": p.done, "total": p.total, "resumed": p.resumed,
                        "counts": p.counts, "last": p.last,
                    })
                    .to_string(),
                )
            };
            // The tape model's classifier, seeded along a continuation's lines.
            let summary = Runner::new(&def, opts.clone())
                .cancel(cancel.flag())
                .progress(on_progress)
                .run()?;
            if opts.shard.is_none() {
                peel_figures::diagram::draw_dir(&opts.out_dir)?;
            }
            let mut v = serde_json::to_value(&summary).expect("serialisable");
            v["out_dir"] = opts.out_dir.display().to_string().into();
            Ok(v.to_string())
        },
    )?;
    out.map_err(Failure::into_err)
}

/// One column for Python: name, kind, values.
type Column = (String, String, Py<PyAny>);

/// The points of a results directory as columns `(name, kind, values)` (see
/// `peel_sweep::table`): `float` as native `f64` bytes (NaN for null), `int`, `bool`,
/// `text`, `json`, `float_list` as lists (None for null), `null` as the row count; and the
/// text of `sweep.json`, if there is one.
#[pyfunction]
pub fn load(py: Python<'_>, dir: PathBuf) -> PyResult<(Vec<Column>, Option<String>)> {
    let points = py
        .detach(|| read_points(&dir.join(POINTS_FILE)))
        .map_err(sweep_error)?;
    let mut out = Vec::new();
    for c in columns(&points) {
        let (kind, values): (&str, Py<PyAny>) = match c.values {
            Values::Float(v) => {
                let raw: Vec<u8> = v
                    .iter()
                    .flat_map(|x| x.unwrap_or(f64::NAN).to_ne_bytes())
                    .collect();
                ("float", PyBytes::new(py, &raw).into_any().unbind())
            }
            Values::Int(v) => ("int", PyList::new(py, v)?.into_any().unbind()),
            Values::Bool(v) => ("bool", PyList::new(py, v)?.into_any().unbind()),
            Values::Text(v) => ("text", PyList::new(py, v)?.into_any().unbind()),
            Values::Json(v) => ("json", PyList::new(py, v)?.into_any().unbind()),
            Values::FloatList(v) => ("float_list", PyList::new(py, v)?.into_any().unbind()),
            Values::Null(n) => ("null", n.into_pyobject(py)?.into_any().unbind()),
        };
        out.push((c.name, kind.to_string(), values));
    }
    let sweep = std::fs::read_to_string(dir.join(SWEEP_FILE)).ok();
    Ok((out, sweep))
}
