//! Convergence on the linear problems with closed-form solutions: tolerance proportionality,
//! the classical order with a fixed step, and L-stability.

use super::common::{log_log_slope, max_of, rel_err, solve};
use peel_solver::problems::{DampedRotation, LinearStiff};
use peel_solver::{Problem, RodasConfig};

/// Integrates `p` from `y0` over `[0, t_end]` at `rtol = atol ∈ {1e-4, …, 1e-10}` and checks the
/// global error at `t_end` (max over components of `|y - exact| / |exact|`): each within
/// `100 × rtol`, and the least-squares log-log slope of error against tolerance in `[0.7, 1.3]`
/// (an error-per-step controller with local extrapolation gives a global error proportional to
/// the tolerance).
fn check_error_proportional_to_tolerance<P: Problem<N>, const N: usize>(
    name: &str,
    p: &P,
    y0: [f64; N],
    t_end: f64,
    exact: &[f64; N],
) {
    let tols = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];
    let mut errs = Vec::new();
    for &tol in &tols {
        let cfg = RodasConfig::default().with_rtol(tol).with_atol(tol);
        let (y, st) = solve(p, cfg, y0, t_end);
        let e = max_of(&rel_err(&y, exact));
        println!(
            "{name} tol={tol:e}: err = {e:.3e} (err/tol = {:.2}), accepted {} rejected {}",
            e / tol,
            st.n_accepted,
            st.n_rejected
        );
        assert!(e <= 100.0 * tol, "{name} tol {tol:e}: error {e:e}");
        errs.push(e);
    }
    let slope = log_log_slope(&tols, &errs);
    println!("{name}: log-log slope of error vs tolerance = {slope:.3}");
    assert!(
        (0.7..=1.3).contains(&slope),
        "{name}: slope {slope}, errors {errs:?}"
    );
}

/// Tolerance proportionality (see [`check_error_proportional_to_tolerance`]) on the stiff linear
/// problem (`λ = -1, -10, -1e3, -1e4`, closed-form solution) over `[0, 2]`.
#[test]
fn linear_stiff_error_is_proportional_to_tolerance() {
    let case = LinearStiff::default();
    let exact = case.exact(LinearStiff::T_END);
    check_error_proportional_to_tolerance(
        "LinearStiff",
        &case.problem(),
        case.initial(),
        LinearStiff::T_END,
        &exact,
    );
}

/// The same on the non-stiff damped rotation (`-0.1 ± 2i`) over `[0, 10]`, about three periods.
#[test]
fn damped_rotation_error_is_proportional_to_tolerance() {
    let case = DampedRotation::default();
    let exact = case.exact(DampedRotation::T_END);
    check_error_proportional_to_tolerance(
        "DampedRotation",
        &case.problem(),
        case.initial(),
        DampedRotation::T_END,
        &exact,
    );
}

/// Classical order with a fixed step (`with_fixed_step`, no error control) on the non-stiff
/// damped rotation over `[0, 2]`: Rodas4 has order 4 (HW II Sect. VI.4), so the global error at
/// `t = 2` must fall by `2⁴ = 16` when `h` halves. Measured: the observed orders
/// `log2(err(h)/err(h/2))` for `h = 2/20 … 2/160` lie in `[3.7, 4.3]`.
#[test]
fn fixed_step_order_is_four() {
    let case = DampedRotation::default();
    let p = case.problem();
    let t_end = 2.0;
    let exact = case.exact(t_end);
    let ns = [20u32, 40, 80, 160];
    let mut errs = Vec::new();
    for &n in &ns {
        let h = t_end / n as f64;
        let (y, st) = solve(
            &p,
            RodasConfig::default().with_fixed_step(h),
            case.initial(),
            t_end,
        );
        assert_eq!(st.n_rejected, 0);
        assert!(
            st.n_accepted.abs_diff(n as u64) <= 1,
            "{} steps for n = {n}",
            st.n_accepted
        );
        let e = ((y[0] - exact[0]).powi(2) + (y[1] - exact[1]).powi(2)).sqrt();
        errs.push(e);
    }
    for w in 0..ns.len() - 1 {
        let order = (errs[w] / errs[w + 1]).log2();
        println!(
            "fixed step h = 2/{} -> 2/{}: err {:.3e} -> {:.3e}, ratio {:.2}, observed order {order:.3}",
            ns[w],
            ns[w + 1],
            errs[w],
            errs[w + 1],
            errs[w] / errs[w + 1]
        );
        assert!(
            (3.7..=4.3).contains(&order),
            "observed order {order}, errors {errs:?}"
        );
    }
}

/// A fixed step on the stiff linear problem with `h |λ_max| = 1e4 · 0.02 = 200`: L-stability
/// keeps the stiff modes damped (no blow-up), and the error is set by the slow modes. Measured:
/// the error at `t = 2` with `h = 0.02` is below `1e-3` relative (stability, not order: stiff
/// components may show order reduction, HW II Sect. IV.15).
#[test]
fn fixed_step_is_stable_on_the_stiff_linear_problem() {
    let case = LinearStiff::default();
    let p = case.problem();
    let exact = case.exact(LinearStiff::T_END);
    let (y, _) = solve(
        &p,
        RodasConfig::default().with_fixed_step(0.02),
        case.initial(),
        LinearStiff::T_END,
    );
    let e = max_of(&rel_err(&y, &exact));
    println!("LinearStiff fixed h=0.02: err = {e:.3e}");
    assert!(e < 1e-3, "error {e:e}");
}
