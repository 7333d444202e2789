//! One point of the model: `simulate`, `stability`, `lyapunov`, `classify`, each the
//! command of the same name with its flags as arguments (their defaults are the Python
//! wrapper's, checked against the command line's by `cli_defaults`).

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

use peel_lyapunov::{spectrum, ZeroMode};
use peel_model::dae_study::sample_run;
use peel_model::{Constants, Params, TapeModel};
use peel_sweep::request::{self, json, parse_integrator, Lyapunov, Simulate, Tolerances};
use peel_sweep::ClassifierSettings;
use pyo3::prelude::*;
use pyo3::types::PyBytes;

use crate::worker::{self, Cancel, Watched};
use crate::{json_text, range_error, runtime_error, value_error, Failure};

/// The validated parameters, as `peel` checks `-I -m -V` and the constants.
fn params(i: f64, m: f64, v: f64, constants: (f64, f64, f64)) -> PyResult<Params> {
    let (k, r, l) = constants;
    Params::with_constants(i, m, v, Constants { k, r, l }).map_err(value_error)
}

fn tolerances(rtol: f64, atol: f64, method: &str) -> PyResult<Tolerances> {
    Ok(Tolerances {
        rtol,
        atol,
        method: method.parse().map_err(value_error)?,
    })
}

/// The trajectory's columns `t, alpha, omega, u, v, F` as native `f64` bytes, and the run's
/// statistics as JSON.
#[pyfunction]
#[pyo3(signature = (inertia, mass, velocity, t_end, dt, transient, perturb, rtol, atol, method, stiffness, radius, distance))]
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    py: Python<'_>,
    inertia: f64,
    mass: f64,
    velocity: f64,
    t_end: f64,
    dt: f64,
    transient: f64,
    perturb: f64,
    rtol: f64,
    atol: f64,
    method: &str,
    stiffness: f64,
    radius: f64,
    distance: f64,
) -> PyResult<(Vec<Py<PyBytes>>, String)> {
    // The method's name first: the command line's parser refuses it before any check.
    let tol = tolerances(rtol, atol, method)?;
    let params = params(inertia, mass, velocity, (stiffness, radius, distance))?;
    let request = Simulate {
        t_end,
        transient,
        dt,
        perturb,
        tol,
    };
    let run = request.validated(params).map_err(range_error)?;
    let model = TapeModel::new(run.params).map_err(value_error)?;
    let out = worker::run(py, None, move |cancel: Cancel, _| {
        let start = Instant::now();
        let mut cols: [Vec<f64>; 6] = Default::default();
        let watched = Watched {
            problem: &model,
            cancel: &cancel,
        };
        let end = sample_run(
            &watched,
            &run.config,
            model.perturbed_start(run.perturb),
            &run.grid,
            |_| {},
            |t, y| {
                cols[0].push(t);
                for j in 0..4 {
                    cols[j + 1].push(y[j]);
                }
                cols[5].push(model.pull_force(y[2]));
            },
        );
        if let Some(e) = end.error {
            // The message of `peel simulate` for the same failure.
            return Err(Failure::Runtime(format!(
                "integration stopped at t = {}: {e}",
                end.t_reached
            )));
        }
        let info = serde_json::json!({
            "rows": end.samples, "t_end": end.t_reached, "stats": end.stats,
            "wall_s": start.elapsed().as_secs_f64(),
        });
        Ok((cols, info.to_string()))
    })?;
    let (cols, info) = out.map_err(Failure::into_err)?;
    let bytes = cols
        .iter()
        .map(|c| {
            let raw: Vec<u8> = c.iter().flat_map(|x| x.to_ne_bytes()).collect();
            PyBytes::new(py, &raw).unbind()
        })
        .collect();
    Ok((bytes, info))
}

/// `peel stability --json`.
#[pyfunction]
#[pyo3(signature = (inertia, mass, velocity, stiffness, radius, distance))]
pub fn stability(
    inertia: f64,
    mass: f64,
    velocity: f64,
    stiffness: f64,
    radius: f64,
    distance: f64,
) -> PyResult<String> {
    let params = params(inertia, mass, velocity, (stiffness, radius, distance))?;
    let model = TapeModel::new(params).map_err(value_error)?;
    let st = model.stability().map_err(runtime_error)?;
    Ok(json::stability(&st).to_string())
}

/// `peel lyapunov --json`, with the running estimates under `history` when asked for.
#[pyfunction]
#[pyo3(signature = (inertia, mass, velocity, t_end, transient, tangent_transient, k, tau, blocks, rtol, atol, method, tangent_tol, tangent_control, growth_cap, measured_zero, last_from_trace, integrator, perturb, history_dt, stiffness, radius, distance))]
#[allow(clippy::too_many_arguments)]
pub fn lyapunov(
    py: Python<'_>,
    inertia: f64,
    mass: f64,
    velocity: f64,
    t_end: f64,
    transient: f64,
    tangent_transient: f64,
    k: usize,
    tau: f64,
    blocks: usize,
    rtol: f64,
    atol: f64,
    method: &str,
    tangent_tol: f64,
    tangent_control: bool,
    growth_cap: Option<f64>,
    measured_zero: bool,
    last_from_trace: bool,
    integrator: &str,
    perturb: f64,
    history_dt: Option<f64>,
    stiffness: f64,
    radius: f64,
    distance: f64,
) -> PyResult<String> {
    // The names first: the command line's parser refuses them before any check.
    let tol = tolerances(rtol, atol, method)?;
    let integrator = parse_integrator(integrator).map_err(value_error)?;
    let params = params(inertia, mass, velocity, (stiffness, radius, distance))?;
    let request = Lyapunov {
        t_end,
        transient,
        tangent_transient,
        k,
        tau,
        blocks,
        tol,
        tangent_tol,
        tangent_control,
        growth_cap,
        zero: if measured_zero {
            ZeroMode::Measured
        } else {
            ZeroMode::Exact
        },
        last_from_trace,
        integrator,
        perturb,
        history_dt: history_dt.unwrap_or(0.0),
        history: history_dt.is_some(),
    };
    let run = request.validated(params).map_err(range_error)?;
    let model = TapeModel::new(run.params).map_err(value_error)?;
    let out = worker::run(py, None, move |cancel: Cancel, _| {
        let start = Instant::now();
        let watched = Watched {
            problem: &model,
            cancel: &cancel,
        };
        let sp = spectrum(
            &watched,
            &run.config,
            0.0,
            model.perturbed_start(perturb),
            &run.settings,
            None,
        )
        .map_err(|e| Failure::classed(e.is_usage(), e))?;
        let mut v = json::lyapunov(&sp, start.elapsed().as_secs_f64());
        v["history"] = serde_json::to_value(&sp.history).expect("serialisable");
        Ok(v.to_string())
    })?;
    out.map_err(Failure::into_err)
}

/// `peel classify --json`: a `points.jsonl` line. `settings_file` is read as
/// `--settings FILE` is; `settings_json` (a dict from Python) is parsed the same way and
/// named `origin` in messages.
#[pyfunction]
#[pyo3(signature = (inertia, mass, velocity, settings_file, settings_json, origin, stiffness, radius, distance))]
#[allow(clippy::too_many_arguments)]
pub fn classify(
    py: Python<'_>,
    inertia: f64,
    mass: f64,
    velocity: f64,
    settings_file: Option<PathBuf>,
    settings_json: Option<String>,
    origin: String,
    stiffness: f64,
    radius: f64,
    distance: f64,
) -> PyResult<String> {
    let params = params(inertia, mass, velocity, (stiffness, radius, distance))?;
    let settings = match settings_json {
        Some(text) => ClassifierSettings::from_json_str(&text, &origin).map_err(value_error)?,
        // Every error in a settings file is the user's, as for `peel classify --settings`.
        None => match settings_file {
            Some(f) => ClassifierSettings::from_file(f).map_err(value_error)?,
            None => ClassifierSettings::default(),
        },
    };
    worker::run(py, None, move |_, _| {
        let start = Instant::now();
        let mut r = peel_sweep::classify(&params, &settings);
        if r.wall_s == 0.0 {
            r.wall_s = start.elapsed().as_secs_f64();
        }
        r
    })
    .and_then(|r| json_text(&r))
}

/// The defaults of `peel COMMAND`'s flags, by argument name (`t_end`): the libraries' table,
/// which the command line's flags are tested against, and the Python wrapper's defaults here.
#[pyfunction]
pub fn cli_defaults(command: &str) -> PyResult<BTreeMap<String, String>> {
    let table =
        request::defaults(command).ok_or_else(|| value_error(format!("no command {command:?}")))?;
    Ok(table.into_iter().map(|(k, v)| (k.to_string(), v)).collect())
}
