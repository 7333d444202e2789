//! A variable-order, quasi-constant-step NDF/BDF integrator (orders 1–5) with Jacobian
//! reuse: the form of Shampine & Reichelt, "The MATLAB ODE suite", SIAM J. Sci. Comput. 18
//! (1997) 1, Sect. 2 (ode15s), the family LSODE and diffsol's BDF belong to, for `M = I`.
//! It exists to measure whether a multistep method
//! beats the Rosenbrock methods on the tape at tight tolerances (BENCHMARKS.md), and for
//! the leading exponents with tangent columns.
//!
//! With `∇` the backward difference, `y⁽⁰⁾ = Σ_{j≤k} ∇^j y_n` the prediction and
//! `γ_k = Σ_{j≤k} 1/j`, a step of order `k` solves (Eq. 2.4 there, `κ_k` the NDF constant)
//!
//! ```text
//! Σ_{m=1..k} (1/m) ∇^m y_{n+1} − κ_k γ_k (y_{n+1} − y⁽⁰⁾) = h f(y_{n+1}),
//! i.e. (1 − κ_k) γ_k d = h f(y⁽⁰⁾ + d) − Σ_{m=1..k} γ_m ∇^m y_n,   d = y_{n+1} − y⁽⁰⁾,
//! ```
//!
//! by a simplified Newton iteration with `I − h/((1 − κ_k) γ_k) J`, `J` kept from step to
//! step and refreshed only when the iteration fails to converge (with tangents: at every
//! step, the tangents' own Jacobian; the LU is refactored after
//! a change of step size or order). The local error is `(κ_k γ_k + 1/(k+1)) d`; after an
//! accepted step the orders `k − 1`, `k`, `k + 1` are compared through `∇^k y_{n+1}` and
//! `∇^{k+2} y_{n+1}` and the one allowing the largest step is taken. A change of step size
//! rescales the difference array by `(R U)ᵀ` (Eqs. 2.8–2.9; `differences.rs`).
//!
//! The files, each using only those below it: `differences` (the coefficients, the orders'
//! limits and the difference array's rescaling), `tangent_state` (the columns' storage),
//! `integrator` ([`Bdf`] and its set-up), `step` and `tangents` (the step and the columns'
//! part in it).
//!
//! Tangent columns `Y' = J Y` can ride along (`tangents.rs`): the same formula, solved
//! exactly after the state's corrector with the Jacobian at the new state, in the error test
//! when [`Common::tangent_error_control`] is on, and re-orthonormalised through
//! [`Bdf::transform_tangents`], which carries the columns' history with them.

pub(crate) mod differences;
mod integrator;
mod step;
mod tangent_state;
mod tangents;

pub use integrator::Bdf;
#[cfg(test)]
mod tests;
