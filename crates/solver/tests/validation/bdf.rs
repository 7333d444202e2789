//! The NDF/BDF integrator (`peel_solver::Bdf`, Shampine & Reichelt 1997) on the stiff
//! reference problems the Rodas tests use, against the same references, with its work beside
//! Rodas4's. A multistep code's global error is a larger multiple of the tolerance than a
//! one-step code's, so the bounds are looser than Rodas4's by the factors measured here.

use super::common::{max_of, rel_err, scd, sci, solve};
use peel_solver::problems::{Hires, Robertson, VanDerPol};
use peel_solver::{Bdf, Problem, RodasConfig, Stats};

fn bdf<P: Problem<N>, const N: usize>(
    p: &P,
    cfg: RodasConfig,
    y0: [f64; N],
    t_end: f64,
) -> ([f64; N], Stats) {
    let mut s = Bdf::ndf(p, cfg.common, 0.0, y0).expect("setup");
    let y = s.integrate_to(t_end).expect("integration");
    assert_eq!(s.t(), t_end, "integrate_to must stop exactly on t_end");
    (y, *s.stats())
}

/// Robertson to `t = 40` (HW II Sect. IV.1; `Robertson::Y_REF_T40`) and to `1e11` (Test Set
/// ROBER). Measured: relative error at most 3.0e-8 at `t = 40` (rtol 1e-8), 8.4 correct
/// digits at `1e11` (rtol 1e-10). The linear invariant holds to roundoff: every BDF step is a linear combination of
/// past states and `h f`, and `f` sums to zero.
#[test]
fn robertson_matches_references() {
    let p = Robertson::default();
    let cfg = RodasConfig::default()
        .with_rtol(1e-8)
        .with_atol_vec(vec![1e-12, 1e-14, 1e-12]);
    let (y, st) = bdf(&p, cfg.clone(), p.initial(), Robertson::T_40);
    let (_, st4) = solve(&p, cfg, p.initial(), Robertson::T_40);
    let e = rel_err(&y, &Robertson::Y_REF_T40);
    println!(
        "BDF Robertson t=40 rtol=1e-8: rel err {}, {st:?}; Rodas4 {} steps",
        sci(&e),
        st4.n_accepted
    );
    assert!(max_of(&e) <= 1e-6, "{e:?}");
    assert!((y.iter().sum::<f64>() - 1.0).abs() < 1e-13);

    let cfg = RodasConfig::default()
        .with_rtol(1e-10)
        .with_atol_vec(vec![1e-18, 1e-24, 1e-12]);
    let (y, st) = bdf(&p, cfg, p.initial(), Robertson::T_END);
    let digits = scd(&y, &Robertson::Y_REF_T_END);
    println!("BDF Robertson t=1e11 rtol=1e-10: scd {digits:.2}, {st:?}");
    assert!(digits >= 7.0, "scd = {digits}");
    assert!((y.iter().sum::<f64>() - 1.0).abs() < 1e-12);
}

/// VDPOL, `ε = 1e-6`, over `[0, 2]` from the Test Set's `(2, 0)` against its reference.
/// Measured: relative errors 2.7e-7 (rtol = atol = 1e-8) and 5.0e-10 (1e-11); at 1e-11
/// 7 993 steps and 18 009 right-hand sides against Rodas4's 86 221 and 517 358 (asserted:
/// fewer than a tenth of Rodas4's right-hand sides, the reason the method is here).
#[test]
fn van_der_pol_matches_test_set_reference() {
    let p = VanDerPol::default();
    for (tol, bound) in [(1e-8, 1e-6), (1e-11, 5e-9)] {
        let cfg = RodasConfig::default().with_rtol(tol).with_atol(tol);
        let (y, st) = bdf(&p, cfg.clone(), VanDerPol::Y0_TEST_SET, VanDerPol::T_END);
        let (_, st4) = solve(&p, cfg, VanDerPol::Y0_TEST_SET, VanDerPol::T_END);
        let e = rel_err(&y, &VanDerPol::Y_REF_T2);
        println!(
            "BDF VDPOL rtol={tol:e}: rel err {}, {st:?}; Rodas4 {} steps, {} RHS",
            sci(&e),
            st4.n_accepted,
            st4.n_rhs
        );
        assert!(max_of(&e) <= bound, "rtol {tol:e}: {e:?}");
        if tol == 1e-11 {
            assert!(10 * st.n_rhs < st4.n_rhs, "{st:?} vs {st4:?}");
        }
    }
}

/// HIRES (Test Set) with `atol = 1e-4 rtol`, `y7 + y8` conserved. Measured: 7.0 and 9.7
/// correct digits at rtol 1e-8 and 1e-11; at 1e-11 1 884 steps and 4 264 right-hand sides
/// against Rodas4's 26 472 and 158 834.
#[test]
fn hires_matches_test_set_reference() {
    let p = Hires;
    for (rtol, min_scd) in [(1e-8, 6.5), (1e-11, 9.0)] {
        let cfg = RodasConfig::default()
            .with_rtol(rtol)
            .with_atol(1e-4 * rtol);
        let (y, st) = bdf(&p, cfg.clone(), p.initial(), Hires::T_END);
        let (_, st4) = solve(&p, cfg, p.initial(), Hires::T_END);
        let digits = scd(&y, &Hires::Y_REF);
        println!(
            "BDF HIRES rtol={rtol:e}: scd {digits:.2}, {st:?}; Rodas4 {} steps, {} RHS",
            st4.n_accepted, st4.n_rhs
        );
        assert!(digits >= min_scd, "rtol {rtol:e}: scd = {digits}");
        assert!((y[6] + y[7] - 0.0057).abs() < 1e-14);
        if rtol == 1e-11 {
            assert!(10 * st.n_rhs < st4.n_rhs, "{st:?} vs {st4:?}");
        }
    }
}
