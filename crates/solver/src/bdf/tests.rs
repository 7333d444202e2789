use super::differences::MAX_ORDER;
use super::*;
use crate::problems::DampedRotation;
use crate::{BdfConfig, Common, SolverError, Stats};

fn run(rtol: f64, t_end: f64) -> ([f64; 2], [f64; 2], Stats) {
    let case = DampedRotation::default();
    let p = case.problem();
    let cfg = Common::default().with_rtol(rtol).with_atol(rtol);
    let mut s = Bdf::ndf(&p, cfg, 0.0, case.initial()).unwrap();
    let y = s.integrate_to(t_end).unwrap();
    (y, case.exact(t_end), *s.stats())
}

/// The global error of a variable-order multistep code falls with the tolerance (roughly in
/// proportion; the order climbs as the tolerance tightens): over five decades of `rtol` on
/// the damped rotation (closed form) the error falls by at least four decades and stays
/// within two decades of the tolerance.
#[test]
fn error_follows_the_tolerance_on_the_rotation() {
    let mut errs = vec![];
    for rtol in [1e-5, 1e-7, 1e-9, 1e-10] {
        let (y, exact, st) = run(rtol, 2.0);
        let e = ((y[0] - exact[0]).powi(2) + (y[1] - exact[1]).powi(2)).sqrt();
        println!("BDF rotation rtol {rtol:e}: error {e:.2e}, {st:?}");
        assert!(e < 100.0 * rtol && e > 1e-4 * rtol, "rtol {rtol:e}: {e:e}");
        errs.push(e);
    }
    assert!(errs[0] / errs[3] > 1e4, "{errs:?}");
}

/// The order rises to 5 at a tight tolerance on a smooth problem (the step counts show it:
/// a fixed low order would need far more steps), and the Jacobian is reused: far fewer
/// Jacobians than steps on this linear problem.
#[test]
fn order_rises_and_the_jacobian_is_reused() {
    let case = DampedRotation::default();
    let p = case.problem();
    let cfg = Common::default().with_rtol(1e-10).with_atol(1e-10);
    let mut s = Bdf::ndf(&p, cfg, 0.0, case.initial()).unwrap();
    let mut max_order = 0;
    while s.t() < 2.0 {
        s.step_until(2.0).unwrap();
        max_order = max_order.max(s.order());
    }
    let st = *s.stats();
    println!("{st:?}, max order {max_order}");
    assert_eq!(max_order, MAX_ORDER);
    assert!(st.n_jac * 20 < st.n_accepted, "{st:?}");
}

/// [`BdfConfig::max_order`] bounds the order selection, for both formulas, and an order
/// outside 1–5 is refused.
#[test]
fn the_highest_order_is_honoured() {
    let case = DampedRotation::default();
    let p = case.problem();
    let common = Common::default().with_rtol(1e-10).with_atol(1e-10);
    for cfg in [
        BdfConfig::ndf(common.clone()),
        BdfConfig::bdf(common.clone()),
    ] {
        let mut s = Bdf::new(&p, cfg.with_max_order(2), 0.0, case.initial()).unwrap();
        let mut max_order = 0;
        while s.t() < 2.0 {
            s.step_until(2.0).unwrap();
            max_order = max_order.max(s.order());
        }
        assert_eq!(max_order, 2);
    }
    let r = Bdf::new(
        &p,
        BdfConfig::ndf(common).with_max_order(6),
        0.0,
        case.initial(),
    );
    assert!(matches!(
        r,
        Err(SolverError::InvalidConfig {
            field: "max_order",
            ..
        })
    ));
}

/// The dense output between steps against the closed form, to a few tolerances.
#[test]
fn dense_output_inside_the_last_step() {
    let case = DampedRotation::default();
    let p = case.problem();
    let cfg = Common::default().with_rtol(1e-9).with_atol(1e-9);
    let mut s = Bdf::ndf(&p, cfg, 0.0, case.initial()).unwrap();
    let mut worst: f64 = 0.0;
    while s.t() < 1.5 {
        let t0 = s.t();
        s.step_until(1.5).unwrap();
        let tm = 0.5 * (t0 + s.t());
        let (y, ex) = (s.dense_output(tm), case.exact(tm));
        worst = worst.max((y[0] - ex[0]).abs().max((y[1] - ex[1]).abs()));
    }
    println!("dense output worst error {worst:.2e}");
    assert!(worst < 1e-6, "{worst:e}");
}

#[test]
fn a_mass_matrix_is_refused() {
    use crate::problems::LinearDae;
    let p = LinearDae.problem();
    let r = Bdf::ndf(&p, Common::default(), 0.0, LinearDae::Y0);
    assert!(matches!(
        r,
        Err(SolverError::InvalidConfig {
            field: "mass_matrix",
            ..
        })
    ));
}
