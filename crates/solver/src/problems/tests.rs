//! The catalogue's derivatives, closed forms and reference data checked against each other.

use super::*;
use crate::linalg::mat_vec;
use crate::problem::{JacobianDerivative, OutOfDomain, Problem};

const REL_TOL: f64 = 1e-6;

/// Central-difference step for component `j` of `y`.
fn step(yj: f64, scale: f64) -> f64 {
    1e-5 * yj.abs().max(scale)
}

/// `|a - b| <= tol · max(|a|, |b|, floor)`.
fn close(a: f64, b: f64, floor: f64) -> bool {
    (a - b).abs() <= REL_TOL * a.abs().max(b.abs()).max(floor)
}

/// Checks the Jacobian and its derivative against central finite differences of the right
/// side and of the Jacobian at `y`. `scale` is the typical size of a component (the smallest
/// step used); the comparison floor of each row is its largest entry.
fn check_derivatives<P: JacobianDerivative<N>, const N: usize>(
    name: &str,
    p: &P,
    y: &[f64; N],
    scale: f64,
) {
    let mut jac = [[f64::NAN; N]; N];
    p.jacobian_inplace(y, &mut jac).unwrap();
    let mut dj = [[[f64::NAN; N]; N]; N];
    p.jacobian_derivative_inplace(y, &mut dj).unwrap();

    // Jacobian: column j from (f(y + h e_j) - f(y - h e_j)) / 2h.
    let mut fd = [[0.0; N]; N];
    for j in 0..N {
        let h = step(y[j], scale);
        let (mut yp, mut ym) = (*y, *y);
        yp[j] += h;
        ym[j] -= h;
        let (mut fp, mut fm) = ([0.0; N], [0.0; N]);
        p.rhs_inplace(&yp, &mut fp).unwrap();
        p.rhs_inplace(&ym, &mut fm).unwrap();
        for i in 0..N {
            fd[i][j] = (fp[i] - fm[i]) / (yp[j] - ym[j]);
        }
    }
    for i in 0..N {
        let floor = jac[i].iter().fold(1e-300_f64, |m, x| m.max(x.abs()));
        for j in 0..N {
            assert!(
                close(jac[i][j], fd[i][j], floor),
                "{name}: J[{i}][{j}] = {} but finite differences give {} at y = {y:?}",
                jac[i][j],
                fd[i][j]
            );
        }
    }

    // Jacobian derivative: dj[k] from (J(y + h e_k) - J(y - h e_k)) / 2h.
    for k in 0..N {
        let h = step(y[k], scale);
        let (mut yp, mut ym) = (*y, *y);
        yp[k] += h;
        ym[k] -= h;
        let (mut jp, mut jm) = ([[0.0; N]; N], [[0.0; N]; N]);
        p.jacobian_inplace(&yp, &mut jp).unwrap();
        p.jacobian_inplace(&ym, &mut jm).unwrap();
        for i in 0..N {
            let floor = (0..N)
                .flat_map(|kk| dj[kk][i].iter())
                .fold(1e-300_f64, |m, x| m.max(x.abs()));
            for j in 0..N {
                let d = (jp[i][j] - jm[i][j]) / (yp[k] - ym[k]);
                assert!(
                    close(dj[k][i][j], d, floor),
                    "{name}: dJ[{k}][{i}][{j}] = {} but finite differences give {d} at y = {y:?}",
                    dj[k][i][j]
                );
                // Symmetry of second derivatives: ∂²f_i/∂y_j∂y_k = ∂²f_i/∂y_k∂y_j.
                assert_eq!(dj[k][i][j], dj[j][i][k], "{name}: dJ not symmetric");
            }
        }
    }
}

/// Every problem's Jacobian and Jacobian derivative agree with central finite differences at a
/// couple of points (relative tolerance 1e-6).
#[test]
fn jacobians_and_their_derivatives_match_finite_differences() {
    let rob = Robertson::default();
    check_derivatives("Robertson y0", &rob, &rob.initial(), 1e-3);
    check_derivatives("Robertson ref", &rob, &Robertson::Y_REF_T40, 1e-6);
    check_derivatives("Robertson mid", &rob, &[0.9, 3e-5, 0.1], 1e-6);

    let vdp = VanDerPol::default();
    check_derivatives("VanDerPol y0", &vdp, &vdp.initial(), 1e-2);
    check_derivatives("VanDerPol ref", &vdp, &VanDerPol::Y_REF_T2, 1e-2);
    let vdp = VanDerPol::new(0.1);
    check_derivatives("VanDerPol eps=0.1", &vdp, &[-1.3, 0.7], 1e-2);

    let vdm = VanDerPolMu::default();
    check_derivatives("VanDerPolMu y0", &vdm, &[2.0, 0.1], 1e-2);
    let vdm = VanDerPolMu::new(1000.0);
    check_derivatives(
        "VanDerPolMu 1000",
        &vdm,
        &VanDerPolMu::Y_REF_MU1000_T2000,
        1e-4,
    );

    let hires = Hires;
    check_derivatives(
        "HIRES y0",
        &hires,
        &[1.0, 1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3, 0.0057],
        1e-4,
    );
    check_derivatives("HIRES ref", &hires, &Hires::Y_REF, 1e-5);

    let lin = LinearStiff::default();
    check_derivatives("LinearStiff y0", &lin.problem(), &lin.initial(), 1e-2);
    check_derivatives("LinearStiff t=1", &lin.problem(), &lin.exact(1.0), 1e-2);

    let rot = DampedRotation::default();
    check_derivatives("DampedRotation y0", &rot.problem(), &rot.initial(), 1e-2);
    check_derivatives("DampedRotation t=3", &rot.problem(), &rot.exact(3.0), 1e-2);

    let dae = LinearDae;
    check_derivatives("LinearDae y0", &dae.problem(), &dae.initial(), 1e-2);
    check_derivatives("LinearDae t=2", &dae.problem(), &dae.exact(2.0), 1e-2);

    let lor = Lorenz::CLASSICAL;
    check_derivatives("Lorenz y0", &lor, &lor.initial(), 1e-2);
    check_derivatives("Lorenz", &lor, &[-7.1, 3.3, 24.0], 1e-2);
    let lor = Lorenz {
        sigma: 16.0,
        rho: 45.92,
        beta: 4.0,
    };
    check_derivatives("Lorenz other", &lor, &[2.0, -5.0, 30.0], 1e-2);

    let ros = Rossler::CLASSICAL;
    check_derivatives("Rossler y0", &ros, &ros.initial(), 1e-2);
    check_derivatives("Rossler", &ros, &[-4.0, 6.5, 0.03], 1e-2);
    let b = Bautin::new(-0.16, 2.0);
    check_derivatives("Bautin", &b, &[0.6, -0.3], 1e-2);
    check_derivatives("Bautin far", &b, &[-1.1, 0.7], 1e-2);
}

/// A problem whose Jacobian derivative is deliberately wrong (a sign flipped), to show that
/// the finite-difference check above has teeth.
struct WrongDerivative;
impl Problem<2> for WrongDerivative {
    fn rhs_inplace(&self, y: &[f64; 2], dy: &mut [f64; 2]) -> Result<(), OutOfDomain> {
        *dy = [y[0] * y[1], y[1]];
        Ok(())
    }
    fn jacobian_inplace(&self, y: &[f64; 2], jac: &mut [[f64; 2]; 2]) -> Result<(), OutOfDomain> {
        *jac = [[y[1], y[0]], [0.0, 1.0]];
        Ok(())
    }
}
impl JacobianDerivative<2> for WrongDerivative {
    fn jacobian_derivative_inplace(
        &self,
        _y: &[f64; 2],
        dj: &mut [[[f64; 2]; 2]; 2],
    ) -> Result<(), OutOfDomain> {
        *dj = [[[0.0; 2]; 2]; 2];
        dj[0][0][1] = 1.0;
        dj[1][0][0] = -1.0; // should be +1
        Ok(())
    }
}

#[test]
#[should_panic(expected = "dJ")]
fn derivative_check_catches_a_wrong_jacobian_derivative() {
    check_derivatives("wrong", &WrongDerivative, &[0.3, 0.7], 1e-2);
}

/// `(e(t + h) - e(t - h)) / 2h`.
fn time_derivative<const N: usize>(e: impl Fn(f64) -> [f64; N], t: f64) -> [f64; N] {
    let h = 1e-5;
    let (p, m) = (e(t + h), e(t - h));
    let mut d = [0.0; N];
    for i in 0..N {
        d[i] = (p[i] - m[i]) / (2.0 * h);
    }
    d
}

/// The closed-form solutions satisfy `M y' = f(y)`, and start from `Y0`.
#[test]
fn exact_solutions_solve_their_equations() {
    let lin = LinearStiff::default();
    assert_eq!(lin.exact(0.0), LinearStiff::Y0);
    // A is S D S⁻¹ exactly; S S⁻¹ = I exactly.
    for i in 0..4 {
        for j in 0..4 {
            let sij: f64 = (0..4)
                .map(|k| LinearStiff::S[i][k] * LinearStiff::S_INV[k][j])
                .sum();
            assert_eq!(sij, if i == j { 1.0 } else { 0.0 });
        }
    }
    assert_eq!(lin.matrix()[0], [-5000.5, -4999.5, -4000.5, 4000.5]);
    assert_eq!(lin.matrix()[3], [-4.5, 4.5, 985.5, -995.5]);
    // Away from t = 0 the fastest modes have died out, so a plain FD in t is accurate.
    for t in [0.01, 0.3, 1.7] {
        let d = time_derivative(|t| lin.exact(t), t);
        let mut f = [0.0; 4];
        lin.problem().rhs_inplace(&lin.exact(t), &mut f).unwrap();
        for i in 0..4 {
            assert!(
                (d[i] - f[i]).abs() <= 1e-6 * f[i].abs().max(1.0),
                "LinearStiff t={t}"
            );
        }
    }

    let rot = DampedRotation::default();
    assert_eq!(rot.exact(0.0), DampedRotation::Y0);
    assert_eq!(rot.matrix(), [[-2.1, 4.0], [-2.0, 1.9]]);
    for t in [0.0, 0.9, 5.5] {
        let d = time_derivative(|t| rot.exact(t), t);
        let mut f = [0.0; 2];
        rot.problem().rhs_inplace(&rot.exact(t), &mut f).unwrap();
        for i in 0..2 {
            assert!((d[i] - f[i]).abs() <= 1e-8, "DampedRotation t={t}");
        }
    }

    let dae = LinearDae;
    assert_eq!(dae.exact(0.0), LinearDae::Y0);
    for t in [0.0, 1.1, 7.3] {
        let y = dae.exact(t);
        let d = time_derivative(|t| dae.exact(t), t);
        let mut f = [0.0; 3];
        dae.problem().rhs_inplace(&y, &mut f).unwrap();
        let md = mat_vec(&LinearDae::M, &d);
        for i in 0..3 {
            assert!((md[i] - f[i]).abs() <= 1e-8, "LinearDae t={t}");
        }
        assert!(f[2].abs() <= 1e-15, "LinearDae constraint at t={t}");
    }
}

#[test]
fn invariants_and_reference_data_are_consistent() {
    // Robertson's y1 + y2 + y3 = 1 and HIRES' y7 + y8 = 0.0057 are linear invariants; the
    // reference values respect them (a check on the transcription of the digits).
    let s: f64 = Robertson::Y_REF_T40.iter().sum();
    assert!((s - 1.0).abs() < 1e-12, "Robertson t=40 sum {s}");
    let s: f64 = Robertson::Y_REF_T_END.iter().sum();
    assert!((s - 1.0).abs() < 1e-12, "Robertson t=1e11 sum {s}");
    let s = Hires::Y_REF[6] + Hires::Y_REF[7];
    assert!((s - 0.0057).abs() < 1e-15, "HIRES y7 + y8 = {s}");
    // Bautin's cycles are the roots of g: r− = √0.2, r+ = √0.8 at μ = −0.16 (1 + 4μ = 0.36);
    // past the fold only the focus, past the Hopf point only the outer cycle.
    let (lo, hi) = Bautin::new(-0.16, 1.0).cycle_radii();
    assert!(
        (lo.unwrap() - 0.2f64.sqrt()).abs() < 1e-15 && (hi.unwrap() - 0.8f64.sqrt()).abs() < 1e-15
    );
    assert_eq!(Bautin::new(-0.3, 1.0).cycle_radii(), (None, None));
    assert!(Bautin::new(0.1, 1.0).cycle_radii().0.is_none());
    // The scaled and unscaled van der Pol references are the same point.
    assert_eq!(VanDerPol::Y_REF_T2[0], VanDerPolMu::Y_REF_MU1000_T2000[0]);
    assert!((VanDerPol::Y_REF_T2[1] - 1000.0 * VanDerPolMu::Y_REF_MU1000_T2000[1]).abs() < 1e-15);
    // On the slow manifold of VDPOL, y2 ≈ y1 / (1 - y1²) up to O(ε).
    let [y1, y2] = VanDerPol::Y_REF_T2;
    assert!((y2 - y1 / (1.0 - y1 * y1)).abs() < 1e-4);
    let [y1, y2] = VanDerPol::Y_REF_T2_HAIRER;
    assert!((y2 - y1 / (1.0 - y1 * y1)).abs() < 1e-4);
    // The Lorenz exponents sum to the trace of the Jacobian.
    let l = Lorenz::CLASSICAL;
    let s: f64 = Lorenz::LYAPUNOV_CLASSICAL.iter().sum();
    assert!((s + l.sigma + 1.0 + l.beta).abs() < 1e-3);
}

/// The closed-form traces agree with the trace of the Jacobian.
#[test]
fn jacobian_traces_match_the_jacobian() {
    fn trace_of_jacobian<P: Problem<N>, const N: usize>(p: &P, y: &[f64; N]) -> f64 {
        let mut j = [[0.0; N]; N];
        p.jacobian_inplace(y, &mut j).unwrap();
        (0..N).map(|i| j[i][i]).sum()
    }
    fn check<P: Problem<N>, const N: usize>(name: &str, p: &P, y: &[f64; N]) {
        let (a, b) = (p.jacobian_trace(y).unwrap(), trace_of_jacobian(p, y));
        assert!(
            (a - b).abs() <= 1e-12 * b.abs().max(1.0),
            "{name}: {a} vs {b}"
        );
    }
    check("VanDerPol", &VanDerPol::default(), &[1.7, -0.9]);
    check("VanDerPolMu", &VanDerPolMu::new(3.0), &[-0.4, 2.0]);
    check("Lorenz", &Lorenz::CLASSICAL, &[-7.1, 3.3, 24.0]);
    check("Rossler", &Rossler::CLASSICAL, &[-4.0, 6.5, 0.03]);
    check("Bautin", &Bautin::new(-0.16, 2.0), &[0.6, -0.3]);
}

#[test]
fn rhs_reports_non_finite_values() {
    let mut dy = [0.0; 3];
    assert_eq!(
        Lorenz::CLASSICAL.rhs_inplace(&[f64::NAN, 0.0, 0.0], &mut dy),
        Err(OutOfDomain)
    );
    assert_eq!(
        Robertson::default().rhs_inplace(&[1.0, f64::INFINITY, 0.0], &mut dy),
        Err(OutOfDomain)
    );
    assert!(Robertson::default()
        .rhs_inplace(&Robertson::Y0, &mut dy)
        .is_ok());
}
