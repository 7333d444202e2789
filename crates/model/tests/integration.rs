//! The tape model through the integrator.

use peel_model::{Params, TapeModel};
use peel_solver::Rodas;
use peel_solver::RodasConfig;

/// The integration is converged at the paper's periodic point: at (I, m, V) = (1e-2, 0.1, 4),
/// 2 s from the fixed point with v raised by 1%, rtol 1e-8 and rtol 1e-11 agree to 1e-6
/// relative (components below 1e-3 absolute) at t = 2.
#[test]
fn two_tolerances_agree_at_the_periodic_point() {
    let m = TapeModel::new(Params::new(1e-2, 0.1, 4.0).unwrap()).unwrap();
    let mut y0 = m.fixed_point();
    y0[3] *= 1.01;
    let run = |rtol: f64| {
        let mut s = Rodas::new(
            &m,
            RodasConfig::default()
                .with_rtol(rtol)
                .with_atol(rtol * 1e-2),
            0.0,
            y0,
        )
        .unwrap();
        (s.integrate_to(2.0).unwrap(), *s.stats())
    };
    let (a, sa) = run(1e-8);
    let (b, sb) = run(1e-11);
    eprintln!(
        "rtol 1e-8: {a:?} ({} steps); rtol 1e-11: {b:?} ({} steps)",
        sa.n_steps, sb.n_steps
    );
    for i in 0..4 {
        let scale = b[i].abs().max(1e-3);
        assert!(
            (a[i] - b[i]).abs() <= 1e-6 * scale,
            "component {i}: {} vs {}",
            a[i],
            b[i]
        );
    }
}

/// Out of the domain, the integrator does not hand back NaN: a start with v <= 0 is refused.
#[test]
fn start_outside_the_domain_is_an_error() {
    let m = TapeModel::new(Params::new(1e-2, 0.1, 1.0).unwrap()).unwrap();
    let mut y0 = m.fixed_point();
    y0[3] = -0.1;
    let e = Rodas::new(&m, RodasConfig::default(), 0.0, y0).unwrap_err();
    assert!(
        matches!(e, peel_solver::SolverError::OutOfDomain { .. }),
        "{e}"
    );
}
