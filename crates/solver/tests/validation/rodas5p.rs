//! Rodas5P (Steinebach, BIT Numer. Math. 63 (2023) 27): its classical order with fixed steps,
//! and the stiff reference problems at the tolerances the Rodas4 tests use, side by side with
//! Rodas4's work. The coefficients' order conditions are checked tree by tree in the
//! library's own tests (`tableau/conditions.rs`); these check the integrator that runs them.

use super::common::{max_of, rel_err, scd, sci, solve};
use peel_solver::problems::{DampedRotation, Hires, Robertson, VanDerPol, VanDerPolMu};
use peel_solver::{Method, RodasConfig};

fn r5() -> RodasConfig {
    RodasConfig::default().with_method(Method::Rodas5p)
}

/// Observed orders `log2(e(h)/e(h/2))` of fixed-step runs with `n` steps, for each pair.
fn observed_orders(errs: &[f64]) -> Vec<f64> {
    errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

/// The damped rotation (linear, closed form) with a fixed step over `[0, 2]`: on a linear
/// problem a step is `R(hA)`, and Rodas5P's stability function agrees with `e^z` through
/// `z⁶` (checked on the coefficients in `tableau/conditions.rs`), so the global error falls
/// by `2⁶` when `h` halves, one order above the method's. Measured: observed orders for
/// `h = 2/10 … 2/80` of 5.92, 5.99, 5.97, asserted in `[5.7, 6.3]`.
#[test]
fn fixed_step_order_is_six_on_the_linear_rotation() {
    let case = DampedRotation::default();
    let p = case.problem();
    let exact = case.exact(2.0);
    let ns = [10u32, 20, 40, 80];
    let errs: Vec<f64> = ns
        .iter()
        .map(|&n| {
            let (y, st) = solve(
                &p,
                r5().with_fixed_step(2.0 / n as f64),
                case.initial(),
                2.0,
            );
            assert!(st.n_accepted.abs_diff(n as u64) <= 1);
            ((y[0] - exact[0]).powi(2) + (y[1] - exact[1]).powi(2)).sqrt()
        })
        .collect();
    let orders = observed_orders(&errs);
    println!(
        "Rodas5P fixed step, rotation: errors {}, observed orders {orders:.3?}",
        sci(&errs)
    );
    assert!(orders.iter().all(|o| (5.7..=6.3).contains(o)), "{orders:?}");
}

/// Order 5 on a nonlinear problem, van der Pol with `μ = 1` over `[0, 2]` from `(2, 0)`,
/// where every elementary differential of order ≤ 5 enters (the rotation is linear and sees
/// only the tall trees). The reference is a Rodas4 run at `rtol = atol = 1e-14` (another
/// method: its error, about 1e-13, is below the finest fixed-step error here, 1.9e-10).
/// Measured: observed orders for `h = 2/20 … 2/160` in `[4.6, 5.4]`.
#[test]
fn fixed_step_order_is_five_on_van_der_pol() {
    let p = VanDerPolMu::new(1.0);
    let y0 = VanDerPolMu::Y0;
    let (reference, _) = solve(
        &p,
        RodasConfig::default().with_rtol(1e-14).with_atol(1e-14),
        y0,
        2.0,
    );
    let ns = [20u32, 40, 80, 160];
    let errs: Vec<f64> = ns
        .iter()
        .map(|&n| {
            let (y, _) = solve(&p, r5().with_fixed_step(2.0 / n as f64), y0, 2.0);
            max_of(&[(y[0] - reference[0]).abs(), (y[1] - reference[1]).abs()])
        })
        .collect();
    let orders = observed_orders(&errs);
    println!(
        "Rodas5P fixed step, van der Pol mu = 1: errors {}, orders {orders:.3?}",
        sci(&errs)
    );
    assert!(orders.iter().all(|o| (4.6..=5.4).contains(o)), "{orders:?}");
    assert!(
        errs[3] > 1e-12,
        "the reference's own error would spoil the last ratio"
    );
}

/// Robertson to `t = 40` (HW II Sect. IV.1; `Robertson::Y_REF_T40`) and to `1e11` (Test Set
/// ROBER): the accuracies the Rodas4 tests ask for (`≤ 1e-6` relative at `rtol = 1e-8`,
/// `scd ≥ 6` at `1e-10`) and the linear invariant to roundoff.
#[test]
fn robertson_matches_references() {
    let p = Robertson::default();
    let cfg = r5()
        .with_rtol(1e-8)
        .with_atol_vec(vec![1e-12, 1e-14, 1e-12]);
    let (y, st) = solve(&p, cfg, p.initial(), Robertson::T_40);
    let e = rel_err(&y, &Robertson::Y_REF_T40);
    println!(
        "Rodas5P Robertson t=40 rtol=1e-8: rel err {}, {st:?}",
        sci(&e)
    );
    assert!(max_of(&e) <= 1e-6, "{e:?}");
    assert!((y.iter().sum::<f64>() - 1.0).abs() < 1e-13);

    let cfg = r5()
        .with_rtol(1e-10)
        .with_atol_vec(vec![1e-18, 1e-24, 1e-12]);
    let (y, st) = solve(&p, cfg, p.initial(), Robertson::T_END);
    let digits = scd(&y, &Robertson::Y_REF_T_END);
    println!("Rodas5P Robertson t=1e11 rtol=1e-10: scd {digits:.2}, {st:?}");
    assert!(digits >= 6.0, "scd = {digits}");
    assert!((y.iter().sum::<f64>() - 1.0).abs() < 1e-12);
}

/// VDPOL, `ε = 1e-6`, over `[0, 2]` from the Test Set's `(2, 0)` against its reference
/// (`VanDerPol::Y_REF_T2`): `≤ 1e-6` relative at `rtol = atol = 1e-8`, `≤ 1e-10` at `1e-12`.
#[test]
fn van_der_pol_matches_test_set_reference() {
    let p = VanDerPol::default();
    for (tol, bound) in [(1e-8, 1e-6), (1e-12, 1e-10)] {
        let (y, st) = solve(
            &p,
            r5().with_rtol(tol).with_atol(tol),
            VanDerPol::Y0_TEST_SET,
            VanDerPol::T_END,
        );
        let e = rel_err(&y, &VanDerPol::Y_REF_T2);
        println!("Rodas5P VDPOL rtol={tol:e}: rel err {}, {st:?}", sci(&e));
        assert!(max_of(&e) <= bound, "rtol {tol:e}: {e:?}");
    }
}

/// HIRES (Test Set) with `atol = 1e-4 rtol`: `scd ≥ 6` at `rtol = 1e-8` and `≥ 9` at `1e-11`,
/// `y7 + y8` conserved; and at `1e-11` the order-5 method takes fewer steps than Rodas4 (the
/// reason it exists). Measured: 784 against 2100 accepted steps at `rtol = 1e-8`, 5304
/// against 26472 at `1e-11`.
#[test]
fn hires_matches_test_set_reference_in_fewer_steps() {
    let p = Hires;
    for (rtol, min_scd) in [(1e-8, 6.0), (1e-11, 9.0)] {
        let cfg = |m: Method| {
            RodasConfig::default()
                .with_method(m)
                .with_rtol(rtol)
                .with_atol(1e-4 * rtol)
        };
        let (y, st) = solve(&p, cfg(Method::Rodas5p), p.initial(), Hires::T_END);
        let (_, st4) = solve(&p, cfg(Method::Rodas4), p.initial(), Hires::T_END);
        let digits = scd(&y, &Hires::Y_REF);
        println!(
            "Rodas5P HIRES rtol={rtol:e}: scd {digits:.2}, accepted {} rejected {} (Rodas4: {} / {})",
            st.n_accepted, st.n_rejected, st4.n_accepted, st4.n_rejected
        );
        assert!(digits >= min_scd, "rtol {rtol:e}: scd = {digits}");
        assert!((y[6] + y[7] - 0.0057).abs() < 1e-15);
        if rtol == 1e-11 {
            assert!(st.n_accepted < st4.n_accepted, "{st:?} vs {st4:?}");
        }
    }
}
