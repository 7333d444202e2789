//! One point of the model: `simulate`, `stability`, `lyapunov`, `classify`, each the
//! command of the same name with its flags as arguments (their defaults are the Python
//! wrapper's, checked against the command line's by `cli_defaults`).

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

use clap::CommandFactory;
use peel::cli::{
    classifier_settings, ConstArgs, Format, IntegratorArg, LyapunovArgs, PointArgs, SimulateArgs,
    TolArgs,
};
use peel_lyapunov::{spectrum, LyapunovError};
use peel_model::dae_study::sample_run;
use peel_model::{Params, TapeModel};
use peel_sweep::ClassifierSettings;
use pyo3::prelude::*;
use pyo3::types::PyBytes;

use crate::worker::{self, Cancel, Watched};
use crate::{json_text, runtime_error, value_error, Failure};

fn point(inertia: f64, mass: f64, velocity: f64, constants: (f64, f64, f64)) -> PointArgs {
    PointArgs {
        inertia,
        mass,
        velocity,
        constants: ConstArgs {
            stiffness: constants.0,
            radius: constants.1,
            distance: constants.2,
        },
    }
}

/// The validated parameters, as `peel` checks `-I -m -V` and the constants.
fn params(i: f64, m: f64, v: f64, constants: (f64, f64, f64)) -> PyResult<Params> {
    point(i, m, v, constants).params().map_err(value_error)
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
    let args = SimulateArgs {
        point: point(inertia, mass, velocity, (stiffness, radius, distance)),
        t_end,
        transient,
        dt,
        perturb,
        tol: TolArgs {
            rtol,
            atol,
            method: method.parse().map_err(value_error)?,
        },
        out: None,
        format: Format::Csv,
        json: false,
    };
    let run = args.validated().map_err(value_error)?;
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
    Ok(peel::json::stability(&st).to_string())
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
    let args = LyapunovArgs {
        point: point(inertia, mass, velocity, (stiffness, radius, distance)),
        t_end,
        transient,
        tangent_transient,
        k,
        tau,
        blocks,
        tol: TolArgs {
            rtol,
            atol,
            method: method.parse().map_err(value_error)?,
        },
        tangent_tol,
        no_tangent_control: !tangent_control,
        growth_cap: growth_cap.unwrap_or(0.5),
        no_growth_cap: growth_cap.is_none(),
        measured_zero,
        last_from_trace,
        integrator: <IntegratorArg as clap::ValueEnum>::from_str(integrator, false)
            .map_err(value_error)?,
        perturb,
        history: None,
        history_dt: history_dt.unwrap_or(0.0),
        json: true,
        quiet: true,
    };
    let run = args.validated(history_dt.is_some()).map_err(value_error)?;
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
        .map_err(|e| match e {
            // What the command line reports as a usage error (exit code 2).
            LyapunovError::InvalidSettings { .. }
            | LyapunovError::NoFlow { .. }
            | LyapunovError::Solver(peel_solver::SolverError::InvalidConfig { .. }) => {
                Failure::Value(e.to_string())
            }
            e => Failure::Runtime(e.to_string()),
        })?;
        let mut v = peel::json::lyapunov(&sp, start.elapsed().as_secs_f64());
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
        None => classifier_settings(settings_file.as_deref()).map_err(value_error)?,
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

/// The defaults of `peel COMMAND`'s flags, by argument name (`t_end`), as the command line
/// prints them: what the Python wrapper's defaults are tested against.
#[pyfunction]
pub fn cli_defaults(command: &str) -> PyResult<BTreeMap<String, String>> {
    let cli = peel::cli::Cli::command();
    let sub = cli
        .find_subcommand(command)
        .ok_or_else(|| value_error(format!("no command {command:?}")))?;
    Ok(sub
        .get_arguments()
        .filter(|a| !a.get_default_values().is_empty())
        .map(|a| {
            let v: Vec<String> = a
                .get_default_values()
                .iter()
                .map(|v| v.to_string_lossy().into_owned())
                .collect();
            (a.get_id().to_string(), v.join(","))
        })
        .collect())
}
