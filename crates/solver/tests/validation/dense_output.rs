//! The dense output against closed-form solutions, and the index-1 DAE with a singular mass
//! matrix.

use peel_solver::problems::{DampedRotation, LinearDae, LinearStiff};
use peel_solver::{Method, Problem, Rodas, RodasConfig, StepOutcome};

/// Checks the dense output of every step of an integration of `p` from `y0` to `t_end`, given
/// the exact flow `flow(dt, y)` (the exact solution after time `dt` from `y`; the problems are
/// autonomous). At `θ = 0.1, 0.3, 0.5, 0.7, 0.9` of each step, in units of
/// `rtol |y_i| + atol`:
/// - global: the componentwise error against the exact solution from `y0` may exceed the
///   larger of the integrator's own global errors at the step's two ends by at most
///   `max_excess`: interpolating adds at most a local error to what the steps have
///   accumulated (a fixed multiple of the tolerance would instead depend on the controller
///   and on how close the oscillating components come to zero);
/// - local: the error against the exact flow from the step's own start `y_prev` (the
///   interpolation error plus this step's local error) must be within `max_local`.
///
/// At the step ends the dense output must equal the step values bit for bit.
#[allow(clippy::too_many_arguments)]
fn check_dense_output<P: Problem<N>, const N: usize>(
    name: &str,
    method: Method,
    p: &P,
    y0: [f64; N],
    t_end: f64,
    (rtol, atol): (f64, f64),
    (max_excess, max_local): (f64, f64),
    flow: impl Fn(f64, &[f64; N]) -> [f64; N],
) {
    let name = format!("{name} ({})", method.name());
    let cfg = RodasConfig::default()
        .with_method(method)
        .with_rtol(rtol)
        .with_atol(atol);
    let mut s = Rodas::new(p, cfg, 0.0, y0).unwrap();
    s.set_stop_time(t_end).unwrap();
    let (mut worst_global, mut worst_local, mut worst_excess): (f64, f64, f64) =
        (0.0, 0.0, f64::NEG_INFINITY);
    let mut steps = 0;
    loop {
        let outcome = s.step().unwrap();
        steps += 1;
        assert_eq!(s.dense_output(s.t()), *s.y(), "{name}: dense output at t");
        assert_eq!(s.dense_output(s.t_prev()), *s.y_prev(), "{name}: at t_prev");
        let (at_start, at_end) = (flow(s.t_prev(), &y0), flow(s.t(), &y0));
        let mut node_err = [0.0; N];
        for i in 0..N {
            node_err[i] = (s.y_prev()[i] - at_start[i])
                .abs()
                .max((s.y()[i] - at_end[i]).abs());
        }
        for th in [0.1, 0.3, 0.5, 0.7, 0.9] {
            let t = s.t_prev() + th * (s.t() - s.t_prev());
            let y = s.dense_output(t);
            let global = flow(t, &y0);
            let local = flow(t - s.t_prev(), s.y_prev());
            for i in 0..N {
                let sc = rtol * global[i].abs() + atol;
                worst_global = worst_global.max((y[i] - global[i]).abs() / sc);
                worst_local = worst_local.max((y[i] - local[i]).abs() / sc);
                worst_excess = worst_excess.max(((y[i] - global[i]).abs() - node_err[i]) / sc);
            }
        }
        if outcome == StepOutcome::ReachedStop {
            break;
        }
    }
    println!(
        "{name}: {steps} steps, worst dense-output error / (rtol |y| + atol): \
         global {worst_global:.2} (beyond the step ends' {worst_excess:.2}), local {worst_local:.2}"
    );
    assert!(
        worst_excess <= max_excess,
        "{name}: global dense output error exceeds the step ends' by {worst_excess} × tolerance"
    );
    assert!(
        worst_local <= max_local,
        "{name}: local dense output error {worst_local} × tolerance"
    );
}

/// Dense output (order 3 for Rodas4, HW II Sect. VI.4; order 4 for Rodas5P, Steinebach 2023)
/// against the closed-form solutions, for both methods: the non-stiff
/// rotation over `[0, 10]` and the stiff linear problem over `[0, 2]` (including the initial
/// layer of the `-1e4` mode), at `rtol = 1e-8`, `atol = 1e-10`. Checked (see
/// [`check_dense_output`]): at interior points the error exceeds the global error at the step
/// ends by at most `1 × (rtol |y| + atol)` (measured 0.24 and 0.44) and lies within
/// `10 (rtol |y| + atol)` of the exact flow from the step's start (measured 0.72 and 0.51
/// with Rodas4); exact equality at step ends. Rodas5P's interpolant is one order below its
/// steps (4 against 5) and its steps are 3.6× longer here, so it may exceed the step ends by
/// 2 (measured 1.35 on the rotation, its local error 1.80).
#[test]
fn dense_output_matches_exact_solutions() {
    for method in Method::ALL {
        let excess = match method {
            Method::Rodas4 => 1.0,
            Method::Rodas5p => 2.0,
        };
        let rot = DampedRotation::default();
        check_dense_output(
            "DampedRotation",
            method,
            &rot.problem(),
            rot.initial(),
            DampedRotation::T_END,
            (1e-8, 1e-10),
            (excess, 10.0),
            |t, y| rot.exact_from(t, y),
        );
        let lin = LinearStiff::default();
        check_dense_output(
            "LinearStiff",
            method,
            &lin.problem(),
            lin.initial(),
            LinearStiff::T_END,
            (1e-8, 1e-10),
            (excess, 10.0),
            |t, y| lin.exact_from(t, y),
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Index-1 DAE with a singular mass matrix
// ---------------------------------------------------------------------------------------------

/// The linear index-1 DAE `LinearDae` (`M = diag(1, 1, 0)`; HW II Sect. VI.1 and VI.4: Rodas
/// integrates `M y' = f(y)` with singular `M`) over `[0, 20]` against its closed-form solution.
/// Checked: at `rtol = atol = 1e-6, 1e-8, 1e-10` the error at `t = 20` (all three components,
/// including the algebraic `y3`) is within `100 × tol` absolute (the solution is `O(1)`;
/// measured about `5 × tol`), the algebraic constraint `y1 + y2 - 2 y3 = 0` holds to `1e-12` at
/// every step end (Rodas is stiffly accurate, so the end of each step satisfies it up to the
/// linear solve; measured 2.2e-16), and the dense output (at `rtol = 1e-8`, `atol = 1e-10`)
/// exceeds the step ends' global errors by at most `10 (rtol |y| + atol)` (measured 0.21) and
/// stays within `10 (rtol |y| + atol)` of the exact flow from each step's start (measured 0.69).
/// Both methods (Rodas5P is stiffly accurate too).
#[test]
fn linear_dae_matches_exact_solution() {
    for method in Method::ALL {
        linear_dae_with(method);
    }
}

fn linear_dae_with(method: Method) {
    let case = LinearDae;
    let p = case.problem();
    let exact = case.exact(LinearDae::T_END);
    for tol in [1e-6, 1e-8, 1e-10] {
        let mut s = Rodas::new(
            &p,
            RodasConfig::default()
                .with_method(method)
                .with_rtol(tol)
                .with_atol(tol),
            0.0,
            case.initial(),
        )
        .unwrap();
        s.set_stop_time(LinearDae::T_END).unwrap();
        let mut worst_constraint: f64 = 0.0;
        while s.step().unwrap() == StepOutcome::Stepped {
            let y = s.y();
            worst_constraint = worst_constraint.max((y[0] + y[1] - 2.0 * y[2]).abs());
        }
        let y = *s.y();
        assert_eq!(s.t(), LinearDae::T_END);
        let err = (0..3).fold(0.0_f64, |m, i| m.max((y[i] - exact[i]).abs()));
        println!(
            "LinearDae {} tol={tol:e}: y(20) = {y:?}, exact {exact:?}, max abs err = {err:.3e}, \
             worst constraint residual {worst_constraint:.1e}, {:?}",
            method.name(),
            s.stats()
        );
        assert!(err <= 100.0 * tol, "tol {tol:e}: error {err:e}");
        assert!(
            worst_constraint <= 1e-12,
            "constraint residual {worst_constraint:e}"
        );
    }
    check_dense_output(
        "LinearDae",
        method,
        &p,
        case.initial(),
        LinearDae::T_END,
        (1e-8, 1e-10),
        (10.0, 10.0),
        |t, y| case.exact_from(t, y),
    );
}
