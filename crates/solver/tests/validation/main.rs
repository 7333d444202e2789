//! Validation of the Rodas integrator on the standard test problems of
//! [`peel_solver::problems`], against published reference solutions and closed-form solutions.
//!
//! Every test names its reference and pins what it measures; the measured numbers are printed
//! (`cargo test -p peel-solver --test validation -- --nocapture`), one module per topic. The tests are sized to run in
//! well under a few seconds each in debug mode; CI runs them with `--profile ci`.
//!
//! References:
//! - Hairer & Wanner, *Solving ODEs II*, 2nd ed. 1996 ("HW II").
//! - Mazzia & Magherini, *Test Set for IVP Solvers*, release 2.4 ("Test Set").
//! - Closed-form solutions of the linear problems built in `src/problems/`.
//!
//! `tests/data/` records how the reference values that are not taken from a publication were
//! computed (independent SciPy Radau runs), and an independent NumPy Rodas4 with Hairer's
//! step-size controller used to judge the step counts.

mod bdf;
mod bdf_tangents;
mod common;
mod dense_output;
mod linear;
mod references;
mod rodas5p;
mod tangents;
