//! The flow-direction defect (see `peel_lyapunov::FlowDefect`): the tangent map carries
//! `f(y)` onto `f(y(t))` for the exact flow, so the computed map's deviation from that, per QR
//! interval, measures its local accuracy. It must be at the level of the tangent tolerance and
//! shrink with it wherever the integration is right: on Lorenz, on a stiff Van der Pol
//! relaxation cycle (μ = 100, whose fast jumps cross the repelling branch), and on the tape
//! model at (I, m, V) = (1e-2, 0.1, 1) (chaotic) and (1e-2, 0.1, 4) (a limit cycle), where J's
//! positive real parts stay below ~270 1/s and the steps resolve them.

use peel_lyapunov::{spectrum, FlowDefect, Settings};
use peel_model::{Params, TapeModel};
use peel_solver::problems::{Lorenz, VanDerPolMu};
use peel_solver::{JacobianDerivative, RodasConfig};

fn defect_at<P: JacobianDerivative<N>, const N: usize>(
    p: &P,
    y0: [f64; N],
    transient: f64,
    t_measure: f64,
    tol: f64,
) -> FlowDefect {
    let cfg = RodasConfig::default()
        .with_rtol(tol)
        .with_atol(tol * 1e-2)
        .with_tangent_tol(tol, tol);
    let s = Settings {
        k: 1,
        transient,
        tangent_transient: 0.0,
        t_measure,
        ..Settings::default()
    };
    let sp = spectrum(p, &cfg, 0.0, y0, &s, None).unwrap();
    sp.flow_defect.expect("exact-zero runs report the defect")
}

/// At two tolerances a decade and a half apart: the relative error per interval stays within
/// `c_max` times the tolerance in the mean square (and `10 c_max` at worst), and both it and the
/// defect rate shrink. Measured at 1e-7 and 3e-9 (rms relative error): Lorenz 6.1e-10 and
/// 7.6e-12, Van der Pol 1.3e-11 and 1.6e-13, the tape at V = 1 3.5e-8 and 1.2e-9, at V = 4
/// 7.4e-10 and 8.9e-12.
fn check<P: JacobianDerivative<N>, const N: usize>(
    name: &str,
    p: &P,
    y0: [f64; N],
    transient: f64,
    t_measure: f64,
    c_max: f64,
) {
    let (loose, tight) = (1e-7, 3e-9);
    let a = defect_at(p, y0, transient, t_measure, loose);
    let b = defect_at(p, y0, transient, t_measure, tight);
    eprintln!("{name}: {loose:e}: {a:?}\n{name}: {tight:e}: {b:?}");
    assert!(a.rms_relative <= c_max * loose, "{name}: {a:?}");
    assert!(b.rms_relative <= c_max * tight, "{name}: {b:?}");
    assert!(a.max_relative <= 10.0 * c_max * loose, "{name}: {a:?}");
    assert!(b.max_relative <= 10.0 * c_max * tight, "{name}: {b:?}");
    assert!(
        b.rms_relative < 0.5 * a.rms_relative,
        "{name}: {a:?} vs {b:?}"
    );
    assert!(
        b.rate.abs() < a.rate.abs().max(1e-12),
        "{name}: {a:?} vs {b:?}"
    );
}

#[test]
fn lorenz_defect_is_at_the_tolerance() {
    check("Lorenz", &Lorenz::CLASSICAL, Lorenz::Y0, 20.0, 100.0, 10.0);
}

#[test]
fn stiff_van_der_pol_defect_is_at_the_tolerance() {
    let p = VanDerPolMu::new(100.0);
    check("VdP μ=100", &p, p.initial(), 200.0, 400.0, 10.0);
}

#[test]
fn tape_defect_is_at_the_tolerance() {
    for v in [1.0, 4.0] {
        let m = TapeModel::new(Params::new(1e-2, 0.1, v).unwrap()).unwrap();
        check(
            &format!("tape V = {v}"),
            &m,
            m.perturbed_start(0.01),
            50.0,
            20.0,
            10.0,
        );
    }
}
