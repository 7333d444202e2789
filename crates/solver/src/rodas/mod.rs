//! The adaptive Rodas integrator, with optional tangent columns.
//!
//! [`Rodas`] and its set-up are in `integrator`; the other files add to it: `step` the step
//! loop and the acceptance of a step, `attempt` one try of a step size (stages, solution,
//! error estimate), `controller` the step-size choice, `tangents` the variational columns
//! (their storage in `tangent_state`), `dense` the continuous solution. Each uses only files
//! below it.

mod attempt;
mod controller;
mod dense;
mod integrator;
mod step;
mod tangent_state;
mod tangents;
#[cfg(test)]
mod tests;

pub use integrator::Rodas;
