//! The ODE and DAE models: fixed point, stability, domain, parameters, geometry.

mod common;

use common::fd4;
use peel_model::{
    geometry, peel_force, peel_force_dv, Constants, JacobianDerivative, ModelError, OutOfDomain,
    Params, Problem, TapeDae, TapeModel,
};

fn model(i: f64, m: f64, vv: f64) -> TapeModel {
    TapeModel::new(Params::new(i, m, vv).unwrap()).unwrap()
}

#[test]
fn fixed_point_is_a_zero_of_the_rhs() {
    // Paper, after Eq. (9): the fixed point is alpha = 0, omega = V/R, u = f(V,V)/k, v = V.
    for &(i, m) in &[(1e-2, 0.1), (1e-3, 1e-4), (1e-5, 1e-4)] {
        for &vv in &[0.3, 1.0, 4.0, 6.0] {
            let tape = model(i, m, vv);
            let x = tape.fixed_point();
            assert_eq!(x[0], 0.0);
            assert!((x[1] - vv / 0.1).abs() < 1e-12 * x[1]);
            assert!((x[2] - peel_force(vv, vv).unwrap() / 1000.0).abs() < 1e-15);
            assert_eq!(x[3], vv);
            let mut dy = [f64::NAN; 4];
            tape.rhs_inplace(&x, &mut dy).unwrap();
            // Relative to the size of the terms that cancel in each equation.
            let f = peel_force(vv, vv).unwrap();
            let scale = [vv / 0.1, 0.1 * f / i, vv, f / m];
            for k in 0..4 {
                assert!(
                    dy[k].abs() <= 1e-9 * scale[k],
                    "dy[{k}] = {} at V = {vv}",
                    dy[k]
                );
            }
            let dae = TapeDae::new(*tape.params()).unwrap();
            assert_eq!(dae.fixed_point(), x);
            dae.rhs_inplace(&x, &mut dy).unwrap();
            let scale = [vv / 0.1, 0.1 * f / i, vv, f];
            for k in 0..4 {
                assert!(dy[k].abs() <= 1e-9 * scale[k], "DAE dy[{k}] = {}", dy[k]);
            }
        }
    }
}

#[test]
fn hopf_exactly_where_the_slope_is_negative() {
    // Paper, after Eq. (9): the fixed point "becomes unstable when V is such that f'(V,V) < 0
    // leading to a Hopf bifurcation". V = 1, 4 inside the window (0.579, 4.982); 0.3, 6 outside.
    // (Deep inside the window, e.g. I = 1e-3, m = 1e-4, V = 1, the unstable eigenvalues can
    // be real, so only the sign of the real parts is checked here; the crossing itself is
    // checked at the window's ends below.)
    for &(i, m) in &[(1e-2, 0.1), (1e-3, 1e-4)] {
        for &(vv, unstable) in &[(1.0, true), (4.0, true), (0.3, false), (6.0, false)] {
            assert_eq!(peel_force_dv(vv, vv).unwrap() < 0.0, unstable);
            let s = model(i, m, vv).stability().unwrap();
            assert_eq!(s.eigenvalues.len(), 4);
            assert_eq!(s.stable, !unstable, "I = {i}, m = {m}, V = {vv}: {s:?}");
            assert_eq!(s.stable, s.max_real_part() < 0.0);
            for w in s.eigenvalues.windows(2) {
                assert!(w[0].re >= w[1].re);
            }
        }
    }
}

#[test]
fn at_the_window_ends_all_four_eigenvalues_are_imaginary() {
    // At the fixed point the characteristic polynomial is
    // λ⁴ + φλ³ + (a + b/R + κ)λ² + φaλ + κa with φ = f'(V,V)/m (see the next test): at φ = 0
    // it is biquadratic with two negative roots λ², so *both* complex pairs sit on the
    // imaginary axis and cross it together — a double (Hopf–Hopf) point, derived by hand and
    // checked here with faer's eigenvalues.
    let (lo, hi) = peel_model::unstable_window();
    for &(i, m) in &[(1e-2, 0.1), (1e-3, 1e-4), (1e-5, 1e-4)] {
        for end in [lo, hi] {
            let s = model(i, m, end).stability().unwrap();
            for e in &s.eigenvalues {
                assert!(e.im.abs() > 0.0, "{e:?}");
                assert!(
                    e.re.abs() <= 1e-6 * e.im.abs(),
                    "I = {i}, m = {m}, V = {end}: {e:?}"
                );
            }
            // Just inside the window both pairs have moved right, just outside both left.
            let inside = if end == lo { end + 1e-3 } else { end - 1e-3 };
            let outside = if end == lo { end - 1e-3 } else { end + 1e-3 };
            let s_in = model(i, m, inside).stability().unwrap();
            let s_out = model(i, m, outside).stability().unwrap();
            assert!(
                s_in.eigenvalues.iter().all(|e| e.re > 0.0 && e.im != 0.0),
                "{s_in:?}"
            );
            assert!(
                s_out.eigenvalues.iter().all(|e| e.re < 0.0 && e.im != 0.0),
                "{s_out:?}"
            );
        }
    }
}

#[test]
fn eigenvalues_solve_the_characteristic_polynomial() {
    // At the fixed point, c = 0, adot = 0 and B = 0, and eliminating the eigenvector gives
    // λ⁴ + φλ³ + (a + b/R + κ)λ² + φaλ + κa = 0 with φ = f'/m, κ = k/m,
    // a = R f l/(I(l-R)), b = f l/(m(l-R)) (derived by hand from Eqs. (4)-(6), (8)).
    let (i, m, vv, r, l, k) = (1e-3, 1e-2, 2.0, 0.1, 1.0, 1000.0);
    let s = model(i, m, vv).stability().unwrap();
    let f = peel_force(vv, vv).unwrap();
    let phi = peel_force_dv(vv, vv).unwrap() / m;
    let kappa = k / m;
    let a = r * f * l / (i * (l - r));
    let b = f * l / (m * (l - r));
    let coeffs = [1.0, phi, a + b / r + kappa, phi * a, kappa * a];
    for e in &s.eigenvalues {
        // Horner in complex arithmetic.
        let (mut pr, mut pi) = (0.0_f64, 0.0_f64);
        for &cf in &coeffs {
            let (nr, ni) = (pr * e.re - pi * e.im + cf, pr * e.im + pi * e.re);
            (pr, pi) = (nr, ni);
        }
        let size = (e.re.hypot(e.im)).powi(4) + kappa * a;
        assert!(pr.hypot(pi) < 1e-9 * size, "{e:?}: residual {pr} + {pi}i");
    }
}

#[test]
fn outside_the_domain_is_an_error_never_a_nan() {
    let tape = model(1e-3, 1e-3, 1.0);
    let dae = TapeDae::new(*tape.params()).unwrap();
    let ok = [0.05, 10.0, 0.25, 1.0];
    let mut bad = vec![];
    for v in [0.0, -1.0, -0.0, f64::NAN, f64::INFINITY] {
        bad.push([0.05, 10.0, 0.25, v]);
    }
    for k in 0..3 {
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut y = ok;
            y[k] = x;
            bad.push(y);
        }
    }
    fn check<P: JacobianDerivative<4>>(p: &P, y: &[f64; 4]) {
        let mut dy = [1.0; 4];
        let mut jac = [[1.0; 4]; 4];
        let mut dj = [[[1.0; 4]; 4]; 4];
        assert_eq!(p.rhs_inplace(y, &mut dy), Err(OutOfDomain), "{y:?}");
        assert_eq!(p.jacobian_inplace(y, &mut jac), Err(OutOfDomain), "{y:?}");
        assert_eq!(
            p.jacobian_derivative_inplace(y, &mut dj),
            Err(OutOfDomain),
            "{y:?}"
        );
        // Nothing written: no NaN can leak out through the buffers.
        assert_eq!(dy, [1.0; 4]);
        assert_eq!(jac, [[1.0; 4]; 4]);
        assert_eq!(dj, [[[1.0; 4]; 4]; 4]);
    }
    for y in &bad {
        check(&tape, y);
        check(&dae, y);
    }
    // Where 1 - cos θ = 0 (l cos α = R, sin α < 0) the ODE has no value: Eqs. (5) and (8)
    // divide by 1 - cos θ. At α = -acos(R/l) the rounded cos θ is exactly 1 (checked below,
    // so that the state really is the singular one), and every method must refuse it with
    // `OutOfDomain` and write nothing, as at v ≤ 0. (From 1e-8 rad away on, the rounded
    // 1 - cos θ is 1e-16 or more and the equations have huge but finite values: inside the
    // domain.)
    let singular = [-(0.1_f64).acos(), 10.0, 0.25, 1.0];
    let g = geometry(singular[0], &tape.params().constants);
    assert!(1.0 - g.cos_theta <= f64::EPSILON, "cos θ = {}", g.cos_theta);
    check(&tape, &singular);
    check(&dae, &singular);
    assert_eq!(tape.jacobian_trace(&singular), Err(OutOfDomain));
    // And inside the domain everything is finite.
    let mut dy = [f64::NAN; 4];
    tape.rhs_inplace(&ok, &mut dy).unwrap();
    assert!(dy.iter().all(|x| x.is_finite()));
}

#[test]
fn params_errors_name_the_parameter() {
    let cases: [(Result<Params, ModelError>, &str); 8] = [
        (Params::new(-1.0, 0.1, 1.0), "inertia I"),
        (Params::new(1e-3, 0.0, 1.0), "mass m"),
        (Params::new(1e-3, 0.1, f64::NAN), "velocity V"),
        (Params::new(f64::INFINITY, 0.1, 1.0), "inertia I"),
        (
            Params::with_constants(
                1e-3,
                0.1,
                1.0,
                Constants {
                    k: -5.0,
                    ..Constants::default()
                },
            ),
            "stiffness k",
        ),
        (
            Params::with_constants(
                1e-3,
                0.1,
                1.0,
                Constants {
                    r: 0.0,
                    ..Constants::default()
                },
            ),
            "roll radius R",
        ),
        (
            Params::with_constants(
                1e-3,
                0.1,
                1.0,
                Constants {
                    l: f64::NAN,
                    ..Constants::default()
                },
            ),
            "distance l",
        ),
        (
            Params::with_constants(
                1e-3,
                0.1,
                1.0,
                Constants {
                    r: 2.0,
                    l: 1.0,
                    k: 1000.0,
                },
            ),
            "roll radius R",
        ),
    ];
    for (result, name) in cases {
        match result {
            Err(ModelError::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
            other => panic!("expected an error naming {name}, got {other:?}"),
        }
    }
    let err = Params::new(1e-3, -2.5, 1.0).unwrap_err().to_string();
    assert_eq!(err, "invalid mass m = -2.5: must be finite and > 0");
    // Hand-built params bypass the constructor but not the model's check.
    let raw = Params {
        inertia: 0.0,
        mass: 0.1,
        velocity: 1.0,
        constants: Constants::default(),
    };
    assert!(TapeModel::new(raw).is_err());
    assert!(TapeDae::new(raw).is_err());
    assert!(Params::new(1e-5, 1e-4, 0.5).is_ok());
}

#[test]
fn geometry_at_alpha_zero_and_dl_dt() {
    // From L = sqrt(l² - 2 l R cos α + R²) and cos θ = -l sin α / L (the crate docs): at
    // alpha = 0, L = l - R and cos θ = 0; dL/dα = l R sin α / L = -R cos θ.
    let c = Constants::default();
    let g = geometry(0.0, &c);
    assert!((g.length - (c.l - c.r)).abs() < 1e-15);
    assert_eq!(g.cos_theta.abs(), 0.0);
    assert!((g.sin_theta - 1.0).abs() < 1e-15);
    for &alpha in &[-0.3, -0.1, 0.0, 0.05, 0.3, 1.0] {
        let [dl] = fd4(|a| [geometry(a, &c).length], alpha, 1e-4);
        let want = -c.r * geometry(alpha, &c).cos_theta;
        assert!((dl - want).abs() < 1e-10, "alpha = {alpha}: {dl} vs {want}");
    }
}

#[test]
fn eq8_is_eq7_with_the_lagrange_equations_substituted() {
    // The paper's Eq. (8) comes from v̇ = -ü + R sin θ θ̇ α̇ - R cos θ α̈ (Eq. 7) with
    // α̈ = -v̇/R + (R/I) c/(1-c) f (Eq. 2) and m ü = [f - k u (1-c)]/(1-c) (Eq. 3).
    // Check the model's v̇ satisfies that relation, with θ̇ = (dθ/dα) α̇ by FD of θ(α).
    let (i, m, vv) = (2e-3, 3e-3, 1.7);
    let tape = model(i, m, vv);
    let consts = Constants::default();
    let (r, k) = (consts.r, consts.k);
    for y in [
        [0.17, 30.0, 0.3, 2.5],
        [-0.22, 5.0, 0.15, 0.2],
        [0.0, 12.0, 0.2, 1.0],
    ] {
        let mut dy = [0.0; 4];
        tape.rhs_inplace(&y, &mut dy).unwrap();
        let (alpha, u, v) = (y[0], y[2], y[3]);
        let adot = dy[0];
        let g = geometry(alpha, &consts);
        let c = g.cos_theta;
        let f = peel_force(v, vv).unwrap();
        let [dtheta] = fd4(|a| [geometry(a, &consts).theta()], alpha, 1e-4);
        let vdot = dy[3];
        let addot = -vdot / r + (r / i) * c / (1.0 - c) * f;
        let uddot = (f - k * u * (1.0 - c)) / ((1.0 - c) * m);
        let rhs = -uddot + r * g.sin_theta * dtheta * adot * adot - r * c * addot;
        assert!(
            (vdot - rhs).abs() < 1e-8 * (vdot.abs() + uddot.abs()),
            "{vdot} vs {rhs}"
        );
        // ω = α̇ + v/R (paper, before Eq. 1), so ω̇ = α̈ + v̇/R.
        assert!((dy[1] - (addot + vdot / r)).abs() < 1e-9 * dy[1].abs().max(1.0));
    }
}

#[test]
fn observables_and_mass_matrix() {
    let tape = model(1e-3, 1e-3, 1.0);
    assert_eq!(tape.pull_force(0.25), 250.0);
    let o = tape.observables(&[0.0, 10.0, 0.25, 1.0]);
    assert_eq!(o.force, 250.0);
    assert!((o.length - 0.9).abs() < 1e-15);
    assert!((o.theta - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    assert!(tape.mass_matrix().is_none());
    let dae = TapeDae::new(*tape.params()).unwrap();
    let mm = dae.mass_matrix().unwrap();
    for i in 0..4 {
        for j in 0..4 {
            let want = if i == j && i < 3 { 1.0 } else { 0.0 };
            assert_eq!(mm[i][j], want);
        }
    }
    // The DAE's constraint vanishes where k u (1 - cos θ) = f.
    let y = [0.1, 10.0, 0.0, 2.0];
    let c = geometry(0.1, &tape.params().constants).cos_theta;
    let u = peel_force(2.0, 1.0).unwrap() / (1000.0 * (1.0 - c));
    assert!(dae.constraint(&[y[0], y[1], u, y[3]]).unwrap().abs() < 1e-10);
}

#[test]
fn results_round_trip_through_json() {
    let tape = model(1e-2, 0.1, 1.0);
    let s = tape.stability().unwrap();
    let back: peel_model::Stability =
        serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
    assert_eq!(back, s);
    let p = *tape.params();
    let back: Params = serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap();
    assert_eq!(back, p);
}
