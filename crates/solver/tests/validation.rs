//! Validation of the Rodas integrator on the standard test problems of
//! [`peel_solver::problems`], against published reference solutions and closed-form solutions.
//!
//! Every test names its reference and pins what it measures; the measured numbers are printed
//! (`cargo test -p peel-solver --test validation -- --nocapture`). The tests are sized to run in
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

use peel_solver::problems::{
    DampedRotation, Hires, LinearDae, LinearStiff, Lorenz, Robertson, VanDerPol, VanDerPolMu,
};
use peel_solver::{Config, Controller, JacobianDerivative, Problem, Rodas, Stats, StepOutcome};

/// Relative error `|a - b| / |b|`, per component.
fn rel_err<const N: usize>(y: &[f64; N], reference: &[f64; N]) -> [f64; N] {
    let mut e = [0.0; N];
    for i in 0..N {
        e[i] = (y[i] - reference[i]).abs() / reference[i].abs();
    }
    e
}

/// `[1.23e-7, …]`.
fn sci(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.2e}")).collect();
    format!("[{}]", parts.join(", "))
}

fn max_of(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(*x))
}

/// Significant correct digits, the Test Set's measure: `min_i -log10(|y_i - ref_i| / |ref_i|)`.
fn scd<const N: usize>(y: &[f64; N], reference: &[f64; N]) -> f64 {
    -max_of(&rel_err(y, reference)).log10()
}

/// Integrate `p` from `(0, y0)` to `t_end` with `cfg`; the end state and the work counters.
fn solve<P: Problem<N>, const N: usize>(
    p: &P,
    cfg: Config,
    y0: [f64; N],
    t_end: f64,
) -> ([f64; N], Stats) {
    let mut s = Rodas::new(p, cfg, 0.0, y0).expect("setup");
    let y = s.integrate_to(t_end).expect("integration");
    assert_eq!(s.t(), t_end, "integrate_to must stop exactly on t_end");
    (y, *s.stats())
}

/// Least-squares slope of `log10(b)` against `log10(a)`.
fn log_log_slope(a: &[f64], b: &[f64]) -> f64 {
    let x: Vec<f64> = a.iter().map(|v| v.log10()).collect();
    let y: Vec<f64> = b.iter().map(|v| v.log10()).collect();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

// ---------------------------------------------------------------------------------------------
// Robertson (HW II Sect. IV.1 / IV.10; Test Set ROBER)
// ---------------------------------------------------------------------------------------------

/// Robertson to `t = 40` at `rtol = 1e-8` against the reference `Robertson::Y_REF_T40` (HW II,
/// Sect. IV.1, extended here with an independent SciPy Radau run at `rtol = 1e-13`). Measured:
/// the relative error of every component must be `≤ 1e-6`; `atol` is `1e-14` on `y2`
/// (`y2 ~ 1e-5`) and `1e-12` on the others. The linear invariant `y1 + y2 + y3 = 1` holds to
/// roundoff (Rosenbrock methods preserve linear invariants).
#[test]
fn robertson_t40_matches_reference() {
    let p = Robertson::default();
    let cfg = Config::default()
        .with_rtol(1e-8)
        .with_atol_vec(vec![1e-12, 1e-14, 1e-12]);
    let (y, st) = solve(&p, cfg, p.initial(), Robertson::T_40);
    let e = rel_err(&y, &Robertson::Y_REF_T40);
    println!(
        "Robertson t=40 rtol=1e-8: y = {y:?}, rel err = {}, {st:?}",
        sci(&e)
    );
    assert!(max_of(&e) <= 1e-6, "relative errors {e:?}");
    assert!((y.iter().sum::<f64>() - 1.0).abs() < 1e-13);
}

/// The reference at `t = 40` itself: a tight run (`rtol = 1e-12`) must reproduce every
/// component of `Robertson::Y_REF_T40` to `1e-9` relative, which also checks the
/// independently computed digits.
#[test]
fn robertson_t40_tight_run_confirms_reference() {
    let p = Robertson::default();
    let cfg = Config::default()
        .with_rtol(1e-12)
        .with_atol_vec(vec![1e-16, 1e-20, 1e-16]);
    let (y, st) = solve(&p, cfg, p.initial(), Robertson::T_40);
    let e = rel_err(&y, &Robertson::Y_REF_T40);
    println!(
        "Robertson t=40 rtol=1e-12: y = {y:?}, rel err = {}, {st:?}",
        sci(&e)
    );
    assert!(max_of(&e) <= 1e-9, "relative errors {e:?}");
}

/// Robertson over the Test Set's span `[0, 1e11]` (HW II Sect. IV.10 integrates to `1e11` too)
/// against the Test Set reference `Robertson::Y_REF_T_END`, at `rtol = 1e-10` and absolute
/// tolerances below each component's final size (`y1 ~ 2e-8`, `y2 ~ 8e-14`). Measured: `scd`
/// (significant correct digits, min over components) `≥ 6`.
#[test]
fn robertson_to_1e11_matches_test_set() {
    let p = Robertson::default();
    let cfg = Config::default()
        .with_rtol(1e-10)
        .with_atol_vec(vec![1e-18, 1e-24, 1e-12]);
    let (y, st) = solve(&p, cfg, p.initial(), Robertson::T_END);
    let digits = scd(&y, &Robertson::Y_REF_T_END);
    println!(
        "Robertson t=1e11 rtol=1e-10: y = {y:?}, rel err = {}, scd = {digits:.2}, {st:?}",
        sci(&rel_err(&y, &Robertson::Y_REF_T_END))
    );
    assert!(digits >= 6.0, "scd = {digits}");
    assert!((y.iter().sum::<f64>() - 1.0).abs() < 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Van der Pol (HW II Sect. IV.10, VDPOL; Test Set VDPOL)
// ---------------------------------------------------------------------------------------------

/// VDPOL with `ε = 1e-6` over `[0, 2]` from the Test Set's `y(0) = (2, 0)` against the Test
/// Set reference `VanDerPol::Y_REF_T2` (its unscaled `μ = 1000` values, `y2` scaled by `μ`).
/// Measured: relative error `≤ 1e-6` per component at `rtol = atol = 1e-8`, and a tight run
/// (`rtol = atol = 1e-12`) agrees with the reference to `1e-10` and with the `1e-8` run to
/// `1e-6`.
#[test]
fn van_der_pol_matches_test_set_reference() {
    let p = VanDerPol::default();
    let y0 = VanDerPol::Y0_TEST_SET;
    let (y8, st8) = solve(
        &p,
        Config::default().with_rtol(1e-8).with_atol(1e-8),
        y0,
        VanDerPol::T_END,
    );
    let (y12, st12) = solve(
        &p,
        Config::default().with_rtol(1e-12).with_atol(1e-12),
        y0,
        VanDerPol::T_END,
    );
    let (e8, e12, e8_12) = (
        rel_err(&y8, &VanDerPol::Y_REF_T2),
        rel_err(&y12, &VanDerPol::Y_REF_T2),
        rel_err(&y8, &y12),
    );
    println!(
        "VDPOL y0=(2,0) rtol=1e-8: y = {y8:?}, rel err = {}, {st8:?}",
        sci(&e8)
    );
    println!(
        "VDPOL y0=(2,0) rtol=1e-12: y = {y12:?}, rel err = {}, {st12:?}",
        sci(&e12)
    );
    assert!(max_of(&e8) <= 1e-6, "rtol 1e-8: relative errors {e8:?}");
    assert!(max_of(&e12) <= 1e-10, "rtol 1e-12: relative errors {e12:?}");
    assert!(max_of(&e8_12) <= 1e-6, "rtol 1e-8 vs 1e-12: {e8_12:?}");
}

/// VDPOL with `ε = 1e-6` over `[0, 2]` from Hairer's `y(0) = (2, -0.66)` (HW II Sect. IV.10;
/// the setting of Hairer's RODAS driver) against `VanDerPol::Y_REF_T2_HAIRER` (independent
/// SciPy Radau runs). Measured: the relative error at `rtol = atol = 1e-6, 1e-8` (bounded by
/// `300 × rtol`), and the step counts at `rtol = atol = 1e-6` with the default controller
/// (`Controller::Predictive`, Hairer's): 1041 accepted / 14 rejected, the 1041 / 11 of a
/// literal transcription of Hairer's RODAS step and controller
/// (`tests/data/rodas_hairer_controller.py`). Pinned exactly for the accepted steps (±1 for
/// rounding), the rejected within 10..=20. The PI controller (`Controller::PI`) takes
/// 1294 / 8, kept within its old range.
#[test]
fn van_der_pol_hairer_initial_value_and_step_counts() {
    let p = VanDerPol::default();
    let y0 = p.initial();
    for rtol in [1e-6, 1e-8] {
        let (y, st) = solve(
            &p,
            Config::default().with_rtol(rtol).with_atol(rtol),
            y0,
            VanDerPol::T_END,
        );
        let e = rel_err(&y, &VanDerPol::Y_REF_T2_HAIRER);
        println!(
            "VDPOL y0=(2,-0.66) rtol={rtol:e}: y = {y:?}, rel err = {}, accepted {} rejected {}, {st:?}",
            sci(&e),
            st.n_accepted, st.n_rejected
        );
        assert!(
            max_of(&e) <= 300.0 * rtol,
            "rtol {rtol:e}: relative errors {e:?}"
        );
        if rtol == 1e-6 {
            assert!(
                st.n_accepted.abs_diff(1041) <= 1,
                "accepted steps {} (Hairer's controller: 1041)",
                st.n_accepted
            );
            assert!(
                (10..=20).contains(&st.n_rejected),
                "rejected steps {} out of the expected range",
                st.n_rejected
            );
            let (_, pi) = solve(
                &p,
                Config {
                    controller: Controller::PI,
                    ..Config::default().with_rtol(rtol).with_atol(rtol)
                },
                y0,
                VanDerPol::T_END,
            );
            assert!(
                (1200..=1400).contains(&pi.n_accepted) && pi.n_rejected <= 40,
                "PI controller: {pi:?}"
            );
        }
    }
}

/// The unscaled form with `μ = 1000` over `[0, 2000]` from `(2, 0)` is the Test Set's VDPOL
/// itself: reference `VanDerPolMu::Y_REF_MU1000_T2000`. Measured: relative error `≤ 1e-6` at
/// `rtol = atol = 1e-8` (the same problem as the scaled one, in other units).
#[test]
fn van_der_pol_unscaled_matches_test_set_reference() {
    let p = VanDerPolMu::new(1000.0);
    let (y, st) = solve(
        &p,
        Config::default().with_rtol(1e-8).with_atol(1e-8 * 1e-3),
        VanDerPolMu::Y0,
        VanDerPolMu::T_END_MU1000,
    );
    let e = rel_err(&y, &VanDerPolMu::Y_REF_MU1000_T2000);
    println!(
        "VDPOL mu=1000 rtol=1e-8: y = {y:?}, rel err = {}, {st:?}",
        sci(&e)
    );
    assert!(max_of(&e) <= 1e-6, "relative errors {e:?}");
}

// ---------------------------------------------------------------------------------------------
// HIRES (Test Set HIRES; HW II Sect. IV.10)
// ---------------------------------------------------------------------------------------------

/// HIRES at `t = 321.8122` against the Test Set reference `Hires::Y_REF`, with the Test Set's
/// convention `atol = 1e-4 · rtol`. Measured: `scd ≥ 6` at `rtol = 1e-8`, `scd ≥ 9` at
/// `rtol = 1e-11`; `y7 + y8 = 0.0057` is conserved to roundoff.
#[test]
fn hires_matches_test_set_reference() {
    let p = Hires;
    for (rtol, min_scd) in [(1e-8, 6.0), (1e-11, 9.0)] {
        let cfg = Config::default().with_rtol(rtol).with_atol(1e-4 * rtol);
        let (y, st) = solve(&p, cfg, p.initial(), Hires::T_END);
        let digits = scd(&y, &Hires::Y_REF);
        println!(
            "HIRES rtol={rtol:e}: scd = {digits:.2}, rel err = {}, accepted {} rejected {}, {st:?}",
            sci(&rel_err(&y, &Hires::Y_REF)),
            st.n_accepted,
            st.n_rejected
        );
        assert!(digits >= min_scd, "rtol {rtol:e}: scd = {digits}");
        assert!((y[6] + y[7] - 0.0057).abs() < 1e-15);
    }
}

// ---------------------------------------------------------------------------------------------
// Linear problems with closed-form solutions
// ---------------------------------------------------------------------------------------------

/// Tolerance proportionality on the stiff linear problem (`λ = -1, -10, -1e3, -1e4`, closed-form
/// solution): the global error at `t = 2` (max over components of `|y - exact| / |exact|`)
/// against `rtol = atol ∈ {1e-4, …, 1e-10}`. Measured: the least-squares log-log slope of error
/// against tolerance lies in `[0.7, 1.3]` (an error-per-step controller with local extrapolation
/// gives a global error proportional to the tolerance), and each error is within `100 × rtol`.
#[test]
fn linear_stiff_error_is_proportional_to_tolerance() {
    let case = LinearStiff::default();
    let p = case.problem();
    let exact = case.exact(LinearStiff::T_END);
    let tols = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];
    let mut errs = Vec::new();
    for &tol in &tols {
        let (y, st) = solve(
            &p,
            Config::default().with_rtol(tol).with_atol(tol),
            case.initial(),
            LinearStiff::T_END,
        );
        let e = max_of(&rel_err(&y, &exact));
        println!(
            "LinearStiff tol={tol:e}: err = {e:.3e} (err/tol = {:.2}), accepted {} rejected {}",
            e / tol,
            st.n_accepted,
            st.n_rejected
        );
        assert!(e <= 100.0 * tol, "tol {tol:e}: error {e:e}");
        errs.push(e);
    }
    let slope = log_log_slope(&tols, &errs);
    println!("LinearStiff: log-log slope of error vs tolerance = {slope:.3}");
    assert!(
        (0.7..=1.3).contains(&slope),
        "slope {slope}, errors {errs:?}"
    );
}

/// The same on the non-stiff damped rotation (`-0.1 ± 2i`) over `[0, 10]`, about three periods.
#[test]
fn damped_rotation_error_is_proportional_to_tolerance() {
    let case = DampedRotation::default();
    let p = case.problem();
    let exact = case.exact(DampedRotation::T_END);
    let tols = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];
    let mut errs = Vec::new();
    for &tol in &tols {
        let (y, st) = solve(
            &p,
            Config::default().with_rtol(tol).with_atol(tol),
            case.initial(),
            DampedRotation::T_END,
        );
        let e = max_of(&rel_err(&y, &exact));
        println!(
            "DampedRotation tol={tol:e}: err = {e:.3e} (err/tol = {:.2}), accepted {} rejected {}",
            e / tol,
            st.n_accepted,
            st.n_rejected
        );
        assert!(e <= 100.0 * tol, "tol {tol:e}: error {e:e}");
        errs.push(e);
    }
    let slope = log_log_slope(&tols, &errs);
    println!("DampedRotation: log-log slope of error vs tolerance = {slope:.3}");
    assert!(
        (0.7..=1.3).contains(&slope),
        "slope {slope}, errors {errs:?}"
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
            Config::default().with_fixed_step(h),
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
        Config::default().with_fixed_step(0.02),
        case.initial(),
        LinearStiff::T_END,
    );
    let e = max_of(&rel_err(&y, &exact));
    println!("LinearStiff fixed h=0.02: err = {e:.3e}");
    assert!(e < 1e-3, "error {e:e}");
}

// ---------------------------------------------------------------------------------------------
// Dense output
// ---------------------------------------------------------------------------------------------

/// Checks the dense output of every step of an integration of `p` from `y0` to `t_end`, given
/// the exact flow `flow(dt, y)` (the exact solution after time `dt` from `y`; the problems are
/// autonomous). At `θ = 0.1, 0.3, 0.5, 0.7, 0.9` of each step:
/// - global: the componentwise error against the exact solution from `y0` must be within
///   the larger of the integrator's own global errors at the step's two ends plus
///   `10 (rtol |y_i| + atol)`: interpolating adds at most a local error to what the steps
///   have accumulated (a fixed multiple of the tolerance would instead depend on the
///   controller and on how close the oscillating components come to zero);
/// - local: the error against the exact flow from the step's own start `y_prev` (the
///   interpolation error plus this step's local error) must be within `10 (rtol |y_i| + atol)`.
///
/// At the step ends the dense output must equal the step values bit for bit. Returns the worst
/// global and local ratios of error to `rtol |y_i| + atol`.
fn check_dense_output<P: Problem<N>, const N: usize>(
    name: &str,
    p: &P,
    y0: [f64; N],
    t_end: f64,
    rtol: f64,
    atol: f64,
    flow: impl Fn(f64, &[f64; N]) -> [f64; N],
) -> (f64, f64) {
    let cfg = Config::default().with_rtol(rtol).with_atol(atol);
    let mut s = Rodas::new(p, cfg, 0.0, y0).unwrap();
    s.set_stop_time(t_end).unwrap();
    let (mut worst_global, mut worst_local, mut worst_excess): (f64, f64, f64) =
        (0.0, 0.0, f64::NEG_INFINITY);
    let mut steps = 0;
    loop {
        let outcome = s.step().unwrap();
        steps += 1;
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
        worst_excess <= 10.0,
        "{name}: global dense output error exceeds the step ends' by {worst_excess} × tolerance"
    );
    assert!(
        worst_local <= 10.0,
        "{name}: local dense output error {worst_local} × tolerance"
    );
    (worst_global, worst_local)
}

/// Dense output (order 3, HW II Sect. VI.4) against the closed-form solutions: the non-stiff
/// rotation over `[0, 10]` and the stiff linear problem over `[0, 2]` (including the initial
/// layer of the `-1e4` mode), at `rtol = 1e-8`, `atol = 1e-10`. Measured: at interior points
/// the error exceeds the global error at the step ends by at most `0.5 (rtol |y| + atol)` and
/// lies within `10 (rtol |y| + atol)` of the exact flow from the step's start; exact equality
/// at step ends.
#[test]
fn dense_output_matches_exact_solutions() {
    let rot = DampedRotation::default();
    check_dense_output(
        "DampedRotation",
        &rot.problem(),
        rot.initial(),
        DampedRotation::T_END,
        1e-8,
        1e-10,
        |t, y| rot.exact_from(t, y),
    );
    let lin = LinearStiff::default();
    check_dense_output(
        "LinearStiff",
        &lin.problem(),
        lin.initial(),
        LinearStiff::T_END,
        1e-8,
        1e-10,
        |t, y| lin.exact_from(t, y),
    );
}

// ---------------------------------------------------------------------------------------------
// Index-1 DAE with a singular mass matrix
// ---------------------------------------------------------------------------------------------

/// The linear index-1 DAE `LinearDae` (`M = diag(1, 1, 0)`; HW II Sect. VI.1 and VI.4: Rodas
/// integrates `M y' = f(y)` with singular `M`) over `[0, 20]` against its closed-form solution.
/// Measured: at `rtol = atol = 1e-6, 1e-8, 1e-10` the error at `t = 20` (all three components,
/// including the algebraic `y3`) is within `100 × tol` absolute (the solution is `O(1)`), the
/// algebraic constraint `y1 + y2 - 2 y3 = 0` holds to `1e-12` at every step end (Rodas is
/// stiffly accurate, so the end of each step satisfies it up to the linear solve), and the
/// dense output (at `rtol = 1e-8`, `atol = 1e-10`) stays within `100 (rtol |y| + atol)` of the
/// exact solution and within `10 (rtol |y| + atol)` of the exact flow from each step's start.
/// (The global error grows over the three undamped periods to about 50 × tol; the local
/// dense-output error is about 0.2 × tol.)
#[test]
fn linear_dae_matches_exact_solution() {
    let case = LinearDae;
    let p = case.problem();
    let exact = case.exact(LinearDae::T_END);
    for tol in [1e-6, 1e-8, 1e-10] {
        let mut s = Rodas::new(
            &p,
            Config::default().with_rtol(tol).with_atol(tol),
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
            "LinearDae tol={tol:e}: y(20) = {y:?}, exact {exact:?}, max abs err = {err:.3e}, \
             worst constraint residual {worst_constraint:.1e}, {:?}",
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
        &p,
        case.initial(),
        LinearDae::T_END,
        1e-8,
        1e-10,
        |t, y| case.exact_from(t, y),
    );
}

// ---------------------------------------------------------------------------------------------
// Tangent (variational) integration with the exact Jacobian derivative
// ---------------------------------------------------------------------------------------------

/// The tangent columns integrated with the state (`set_tangents`; they need the Jacobian
/// derivative the catalogue provides) equal the derivative of the flow,
/// `Y(t) = ∂φ_t(y0)/∂y0`, computed here by central differences of two state integrations at
/// `rtol = 1e-12` with `δ = 1e-5`. Problems: Lorenz over `[0, 1]` (chaotic: the flow derivative
/// grows to `O(10)`) and van der Pol `μ = 5` over `[0, 3]`. Measured: agreement to `1e-5`
/// relative to the largest entry.
#[test]
fn tangents_equal_the_flow_derivative() {
    fn check<P: JacobianDerivative<N>, const N: usize>(
        name: &str,
        p: &P,
        y0: [f64; N],
        t_end: f64,
    ) {
        let tight = || Config::default().with_rtol(1e-12).with_atol(1e-12);
        let mut s = Rodas::new(p, tight().with_tangent_tol(1e-12, 1e-12), 0.0, y0).unwrap();
        let mut eye = [[0.0; N]; N];
        for (i, row) in eye.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        s.set_tangents(&eye).unwrap();
        s.integrate_to(t_end).unwrap();
        let tangents = s.tangents().to_vec();
        let delta = 1e-5;
        let mut worst: f64 = 0.0;
        let mut scale: f64 = 0.0;
        for j in 0..N {
            let (mut yp, mut ym) = (y0, y0);
            yp[j] += delta;
            ym[j] -= delta;
            let (fp, _) = solve(p, tight(), yp, t_end);
            let (fm, _) = solve(p, tight(), ym, t_end);
            for i in 0..N {
                let fd = (fp[i] - fm[i]) / (2.0 * delta);
                worst = worst.max((tangents[j][i] - fd).abs());
                scale = scale.max(fd.abs());
            }
        }
        println!("{name}: max |Y - dφ/dy0| = {worst:.2e}, max |dφ/dy0| = {scale:.2e}");
        assert!(
            worst <= 1e-5 * scale,
            "{name}: tangent error {worst:e} (scale {scale:e})"
        );
    }
    let lorenz = Lorenz::CLASSICAL;
    check("Lorenz", &lorenz, lorenz.initial(), 1.0);
    check(
        "VanDerPolMu(5)",
        &VanDerPolMu::new(5.0),
        VanDerPolMu::Y0,
        3.0,
    );
}
