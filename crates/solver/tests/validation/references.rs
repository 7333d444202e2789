//! The stiff reference problems against published (Hairer & Wanner II; Test Set) and
//! independently computed reference solutions.

use super::common::{max_of, rel_err, scd, sci, solve};
use peel_solver::problems::{Hires, Robertson, VanDerPol, VanDerPolMu};
use peel_solver::{Controller, RodasConfig};

// ---------------------------------------------------------------------------------------------
// Robertson (HW II Sect. IV.1 / IV.10; Test Set ROBER)
// ---------------------------------------------------------------------------------------------

/// Robertson from `y(0)` to `t = 40`: the end state and its relative error against
/// `Robertson::Y_REF_T40`, printed.
fn robertson_t40(rtol: f64, atol: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let p = Robertson::default();
    let cfg = RodasConfig::default()
        .with_rtol(rtol)
        .with_atol_vec(atol.to_vec());
    let (y, st) = solve(&p, cfg, p.initial(), Robertson::T_40);
    let e = rel_err(&y, &Robertson::Y_REF_T40);
    println!(
        "Robertson t=40 rtol={rtol:e}: y = {y:?}, rel err = {}, {st:?}",
        sci(&e)
    );
    (y, e)
}

/// Robertson to `t = 40` at `rtol = 1e-8` against the reference `Robertson::Y_REF_T40` (HW II,
/// Sect. IV.1, extended here with an independent SciPy Radau run at `rtol = 1e-13`). Measured:
/// the relative error of every component must be `≤ 1e-6`; `atol` is `1e-14` on `y2`
/// (`y2 ~ 1e-5`) and `1e-12` on the others. The linear invariant `y1 + y2 + y3 = 1` holds to
/// roundoff (Rosenbrock methods preserve linear invariants).
#[test]
fn robertson_t40_matches_reference() {
    let (y, e) = robertson_t40(1e-8, [1e-12, 1e-14, 1e-12]);
    assert!(max_of(&e) <= 1e-6, "relative errors {e:?}");
    assert!((y.iter().sum::<f64>() - 1.0).abs() < 1e-13);
}

/// The reference at `t = 40` itself: a tight run (`rtol = 1e-12`) must reproduce every
/// component of `Robertson::Y_REF_T40` to `1e-9` relative, which also checks the
/// independently computed digits.
#[test]
fn robertson_t40_tight_run_confirms_reference() {
    let (_, e) = robertson_t40(1e-12, [1e-16, 1e-20, 1e-16]);
    assert!(max_of(&e) <= 1e-9, "relative errors {e:?}");
}

/// Robertson over the Test Set's span `[0, 1e11]` (HW II Sect. IV.10 integrates to `1e11` too)
/// against the Test Set reference `Robertson::Y_REF_T_END`, at `rtol = 1e-10` and absolute
/// tolerances below each component's final size (`y1 ~ 2e-8`, `y2 ~ 8e-14`). Measured: `scd`
/// (significant correct digits, min over components) `≥ 6`.
#[test]
fn robertson_to_1e11_matches_test_set() {
    let p = Robertson::default();
    let cfg = RodasConfig::default()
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
        RodasConfig::default().with_rtol(1e-8).with_atol(1e-8),
        y0,
        VanDerPol::T_END,
    );
    let (y12, st12) = solve(
        &p,
        RodasConfig::default().with_rtol(1e-12).with_atol(1e-12),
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
            RodasConfig::default().with_rtol(rtol).with_atol(rtol),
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
                RodasConfig {
                    controller: Controller::PI,
                    ..RodasConfig::default().with_rtol(rtol).with_atol(rtol)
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
        RodasConfig::default()
            .with_rtol(1e-8)
            .with_atol(1e-8 * 1e-3),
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
        let cfg = RodasConfig::default()
            .with_rtol(rtol)
            .with_atol(1e-4 * rtol);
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
