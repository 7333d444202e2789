//! What the front ends (the `peel` command line, the Python package) ask of the libraries,
//! checked here once so that both refuse a bad value with the same error.
//!
//! - [`RangeError`]: a setting out of its [`Bound`], named by the library's name for it
//!   (`t_end`); [`RangeError::message`] names it in a front end's words. [`positive`],
//!   [`non_negative`] and [`perturbation`] are the checks.
//! - [`Tolerances`]: the solver's state tolerances and method, checked into a `RodasConfig`.
//! - [`Simulate`] → [`SimulateRun`]: a sampled trajectory; [`Lyapunov`] → [`LyapunovRun`]:
//!   a Lyapunov spectrum; [`parse_integrator`] its integrator by name.
//! - [`threads`] and [`shard`] ([`ShardSource`]): how a sweep is run.
//! - [`json`]: the JSON of a fixed point's stability and of a spectrum.
//! - [`defaults`]: the point commands' defaults, one table for both front ends.

mod defaults;
pub mod json;
mod point;
mod range;
mod sweep;

pub use defaults::defaults;
pub use point::{parse_integrator, Lyapunov, LyapunovRun, Simulate, SimulateRun, Tolerances};
pub use range::{non_negative, perturbation, positive, Bound, RangeError};
pub use sweep::{shard, threads, ShardSource};
