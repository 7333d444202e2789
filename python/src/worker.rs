//! Long computations with the GIL released and Ctrl-C honoured.
//!
//! Python handles a signal only when the thread holding the GIL asks it to, so a
//! computation that ran on the calling thread with the GIL released would not see Ctrl-C
//! until it ended. [`run`] therefore runs the job on a thread of its own and waits for it
//! with the GIL released, waking every [`POLL`] to let Python run its signal handlers
//! (`Python::check_signals`). When a handler raises (KeyboardInterrupt), the job's
//! [`Cancel`] flag is set and the exception is returned to Python at once.
//!
//! How soon the job itself stops depends on the library it calls: a sweep starts no new
//! point once the flag is up (the points in flight finish and are recorded, so the results
//! directory resumes); a trajectory or a Lyapunov run stops at its next evaluation of the
//! equations ([`Watched`]); a single classification, which builds its model inside the
//! library, runs to its end in the background and its result is dropped.

use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Duration;

use peel_solver::{JacobianDerivative, OutOfDomain, Problem};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

/// How often the waiting thread takes the GIL back to let Python handle signals.
const POLL: Duration = Duration::from_millis(50);

/// Worker stack: the classifier's rayon pools use the same.
const STACK: usize = 16 << 20;

/// Set when the caller was interrupted; the job's hooks look at it.
#[derive(Debug, Clone, Default)]
pub struct Cancel(Arc<AtomicBool>);

/// The unwinding payload of [`Cancel::check`].
struct Cancelled;

impl Cancel {
    pub fn flag(&self) -> &AtomicBool {
        &self.0
    }

    /// Unwinds out of a library loop that has no stop of its own (the trajectory sampler,
    /// the Lyapunov spectrum): `std::panic::resume_unwind` runs no panic hook, so nothing is
    /// printed, and [`run`]'s thread catches it.
    pub fn check(&self) {
        if self.0.load(Ordering::Relaxed) {
            resume_unwind(Box::new(Cancelled));
        }
    }
}

/// A problem that unwinds ([`Cancel::check`]) at its next right-hand side once cancelled,
/// and is otherwise the problem itself: every method delegates, so the numbers are the
/// same bit for bit. The check is one relaxed atomic load per evaluation.
#[derive(Debug)]
pub struct Watched<'a, P> {
    pub problem: &'a P,
    pub cancel: &'a Cancel,
}

impl<P: Problem<N>, const N: usize> Problem<N> for Watched<'_, P> {
    fn rhs_inplace(&self, y: &[f64; N], dy: &mut [f64; N]) -> Result<(), OutOfDomain> {
        self.cancel.check();
        self.problem.rhs_inplace(y, dy)
    }

    fn jacobian_inplace(&self, y: &[f64; N], jac: &mut [[f64; N]; N]) -> Result<(), OutOfDomain> {
        self.problem.jacobian_inplace(y, jac)
    }

    fn jacobian_trace(&self, y: &[f64; N]) -> Result<f64, OutOfDomain> {
        self.problem.jacobian_trace(y)
    }

    fn mass_matrix(&self) -> Option<[[f64; N]; N]> {
        self.problem.mass_matrix()
    }
}

impl<P: JacobianDerivative<N>, const N: usize> JacobianDerivative<N> for Watched<'_, P> {
    fn jacobian_derivative_inplace(
        &self,
        y: &[f64; N],
        dj: &mut [[[f64; N]; N]; N],
    ) -> Result<(), OutOfDomain> {
        self.problem.jacobian_derivative_inplace(y, dj)
    }
}

/// What a job sends to the waiting thread.
enum Msg<T> {
    /// A progress message for the Python callback (JSON text).
    Progress(String),
    Done(std::thread::Result<T>),
}

/// Sends progress messages from a job to the Python callback given to [`run`].
#[derive(Debug)]
pub struct Reporter<T>(mpsc::Sender<Msg<T>>);

impl<T> Reporter<T> {
    pub fn send(&self, json: String) {
        // The caller may have gone (interrupted): nobody to tell.
        let _ = self.0.send(Msg::Progress(json));
    }
}

/// Runs `job` on its own thread while this one waits with the GIL released, handing each
/// progress message to `progress` (with the GIL) as it comes. See the module docs for
/// Ctrl-C.
pub fn run<T, F>(py: Python<'_>, progress: Option<&Bound<'_, PyAny>>, job: F) -> PyResult<T>
where
    T: Send + 'static,
    F: FnOnce(Cancel, Reporter<T>) -> T + Send + 'static,
{
    let cancel = Cancel::default();
    let (tx, mut rx) = mpsc::channel::<Msg<T>>();
    let (job_cancel, done_tx) = (cancel.clone(), tx.clone());
    std::thread::Builder::new()
        .name("peel-python".into())
        .stack_size(STACK)
        .spawn(move || {
            let out = catch_unwind(AssertUnwindSafe(|| job(job_cancel, Reporter(tx))));
            let _ = done_tx.send(Msg::Done(out));
        })
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start a worker thread: {e}")))?;
    loop {
        // The receiver is Send but not Sync: it goes into the GIL-free closure and back.
        let (got, back) = py.detach(move || (rx.recv_timeout(POLL), rx));
        rx = back;
        match got {
            Ok(Msg::Done(Ok(v))) => return Ok(v),
            Ok(Msg::Done(Err(payload))) => return Err(panic_error(payload)),
            Ok(Msg::Progress(json)) => {
                if let Some(cb) = progress {
                    if let Err(e) = cb.call1((json,)) {
                        cancel.flag().store(true, Ordering::Relaxed);
                        return Err(e);
                    }
                }
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(PyRuntimeError::new_err(
                    "the worker thread ended without a result",
                ))
            }
        }
        if let Err(e) = py.check_signals() {
            cancel.flag().store(true, Ordering::Relaxed);
            return Err(e);
        }
    }
}

/// A panic of the job as a Python exception (a [`Cancelled`] job is never waited for).
fn panic_error(payload: Box<dyn std::any::Any + Send>) -> PyErr {
    let msg = if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else if payload.is::<Cancelled>() {
        "cancelled".to_string()
    } else {
        "(no message)".to_string()
    };
    PyRuntimeError::new_err(format!("peel panicked: {msg}"))
}
