//! Tangent columns on the NDF (`Bdf::set_tangents`, the staggered corrector of Caracotsios &
//! Stewart 1985): against the flow derivative by central differences, and the linearity that
//! re-orthonormalisation relies on (`Bdf::transform_tangents` carries the columns' history).

use super::common::against_flow_derivative;
use peel_solver::problems::{Lorenz, VanDerPolMu};
use peel_solver::{Bdf, Common, Problem, RodasConfig};

fn identity<const N: usize>() -> [[f64; N]; N] {
    let mut eye = [[0.0; N]; N];
    for (i, row) in eye.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    eye
}

/// `Y(t) = ∂φ_t(y0)/∂y0`, the derivative of the flow, by central differences (`δ = 1e-5`) of
/// two Rodas4 state integrations at rtol 1e-12, as the Rodas tangent test does. Lorenz over
/// `[0, 1]` and van der Pol `μ = 5` over `[0, 3]`, the NDF at rtol = tangent tol = 1e-10.
/// Measured: 1.7e-8 (Lorenz) and 2.4e-9 (VdP) relative to the largest entry; bound 1e-6, a
/// multistep code's global error being some tens of times its tolerance.
#[test]
fn ndf_tangents_equal_the_flow_derivative() {
    fn check<P: Problem<N>, const N: usize>(name: &str, p: &P, y0: [f64; N], t_end: f64) {
        let cfg = Common::default()
            .with_rtol(1e-10)
            .with_atol(1e-12)
            .with_tangent_tol(1e-10, 1e-10);
        let mut s = Bdf::ndf(p, cfg, 0.0, y0).unwrap();
        s.set_tangents(&identity::<N>()).unwrap();
        s.integrate_to(t_end).unwrap();
        let tight = || RodasConfig::default().with_rtol(1e-12).with_atol(1e-12);
        let (worst, scale) = against_flow_derivative(p, tight, y0, t_end, 1e-5, s.tangents());
        println!(
            "NDF {name}: max |Y - dφ/dy0| / max |dφ/dy0| = {:.2e} ({:?})",
            worst / scale,
            s.stats()
        );
        assert!(worst <= 1e-6 * scale, "{name}: {worst:e} (scale {scale:e})");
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

/// The variational equation is linear, so with the step sequence held fixed (tangents outside
/// the error control) recombining the columns by `T` half-way must give, at the end, the
/// unrecombined columns times `T`, up to roundoff. This is what lets a QR act on a multistep
/// method's columns without restarting their history.
#[test]
fn ndf_transform_carries_the_tangent_history() {
    let p = Lorenz::CLASSICAL;
    let cfg = Common::default()
        .with_rtol(1e-8)
        .with_atol(1e-10)
        .with_tangent_error_control(false);
    let y0 = p.initial();
    let cols = [[1.0, 0.2, -0.3], [0.1, 1.0, 0.4]];
    // An upper-triangular T, as QR's R⁻¹ is.
    let mut t = [[0.0; 3]; 3];
    t[0] = [0.7, -1.3, 0.0];
    t[1] = [0.0, 2.1, 0.0];
    let run = |transform: bool| {
        let mut s = Bdf::ndf(&p, cfg.clone(), 0.0, y0).unwrap();
        s.set_tangents(&cols).unwrap();
        s.integrate_to(0.5).unwrap();
        assert!(
            s.order() > 2,
            "the history must be in use: order {}",
            s.order()
        );
        if transform {
            s.transform_tangents(&t, None);
        }
        s.integrate_to(1.0).unwrap();
        (s.tangents().to_vec(), s.stats().n_accepted)
    };
    let (plain, n_plain) = run(false);
    let (moved, n_moved) = run(true);
    assert_eq!(n_plain, n_moved, "the state alone sets the steps");
    let mut worst = 0.0_f64;
    let mut scale = 0.0_f64;
    for c in 0..2 {
        for i in 0..3 {
            let want: f64 = (0..2).map(|j| t[j][c] * plain[j][i]).sum();
            worst = worst.max((moved[c][i] - want).abs());
            scale = scale.max(want.abs());
        }
    }
    println!(
        "NDF transform: max |Y_T − Y T| / max |Y T| = {:.2e}",
        worst / scale
    );
    assert!(worst <= 1e-11 * scale, "{worst:e} of {scale:e}");
}
