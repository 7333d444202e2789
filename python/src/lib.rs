//! `peel._native`: the extension module under the Python package `peel` (`peel/__init__.py`
//! turns what it returns into numpy arrays, pandas frames and dicts).
//!
//! Every function takes the command line's parameters and has them checked by the
//! libraries, as the command line does (`peel_sweep::request`, `Params`), so a bad value
//! raises `ValueError` with the message `peel` prints, a setting named as its flag
//! ([`flag`]); a failed computation raises `RuntimeError`. Results cross as JSON text or
//! as raw `f64` bytes, which keeps this layer free of any list of fields: a field the
//! libraries add arrives in Python unchanged. Computations run off the GIL and stop on
//! Ctrl-C ([`worker`]).

mod point;
mod sweep;
mod worker;

use peel_sweep::request::RangeError;
use peel_sweep::SweepError;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

/// `ValueError` with `msg`'s first line: what `peel` prints after `peel: ` for the same
/// mistake.
pub(crate) fn value_error(msg: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(first_line(&msg.to_string()))
}

pub(crate) fn runtime_error(msg: impl std::fmt::Display) -> PyErr {
    PyRuntimeError::new_err(first_line(&msg.to_string()))
}

fn first_line(s: &str) -> String {
    s.lines().next().unwrap_or("").to_string()
}

/// The command line's flag of a library's setting (`t_end` is `--t-end`): the keyword
/// arguments are the flags' names, and a message names them as `peel` does.
fn flag(name: &str) -> String {
    format!("--{}", name.replace('_', "-"))
}

/// A setting out of range: `ValueError`, worded as `peel`'s.
pub(crate) fn range_error(e: RangeError) -> PyErr {
    value_error(e.message(flag))
}

/// A sweep error as the command line classes it: the user's (exit code 2) is a
/// `ValueError`, a failure (exit code 1) a `RuntimeError`.
pub(crate) fn sweep_error(e: SweepError) -> PyErr {
    Failure::from(e).into_err()
}

/// A failure inside a worker thread, carried back to become the Python exception.
#[derive(Debug)]
pub(crate) enum Failure {
    /// The user's mistake: `ValueError`.
    Value(String),
    /// The computation failed: `RuntimeError`.
    Runtime(String),
}

impl Failure {
    pub(crate) fn into_err(self) -> PyErr {
        match self {
            Failure::Value(m) => value_error(m),
            Failure::Runtime(m) => runtime_error(m),
        }
    }
}

impl Failure {
    /// The user's error or a failure, as the libraries tell them apart.
    fn classed(usage: bool, e: impl std::fmt::Display) -> Failure {
        if usage {
            Failure::Value(e.to_string())
        } else {
            Failure::Runtime(e.to_string())
        }
    }
}

impl From<SweepError> for Failure {
    fn from(e: SweepError) -> Self {
        match e {
            // The one error that names an argument, as `peel` names its flag.
            SweepError::ShardSpec { spec, message } => {
                Failure::Value(format!("{} {spec}: {message}", flag("shard")))
            }
            e => Failure::classed(e.is_usage(), e),
        }
    }
}

impl From<peel_figures::FigureError> for Failure {
    fn from(e: peel_figures::FigureError) -> Self {
        Failure::classed(e.is_usage(), e)
    }
}

pub(crate) fn json_text(v: &impl serde::Serialize) -> PyResult<String> {
    serde_json::to_string(v).map_err(runtime_error)
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(point::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(point::stability, m)?)?;
    m.add_function(wrap_pyfunction!(point::lyapunov, m)?)?;
    m.add_function(wrap_pyfunction!(point::classify, m)?)?;
    m.add_function(wrap_pyfunction!(point::cli_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::load, m)?)?;
    Ok(())
}
