//! The hand-derived Jacobians, their dual-number derivatives and `∂f/∂v` against finite
//! differences, at random states and parameters over the paper's ranges.

mod common;

use common::{fd4, log_uniform, typical, REL_STEP};
use peel_model::{JacobianDerivative, Params, PeelForce, Problem, TapeDae, TapeModel};
use proptest::prelude::*;

const TOL: f64 = 1e-6;

/// Random `(I, m, V)`, log-uniform over the paper's ranges (its Fig. 5: I in [1e-5, 1e-2],
/// m in [1e-4, 0.1]; V in [0.5, 5] covers the unstable window).
fn params() -> impl Strategy<Value = Params> {
    (0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64).prop_map(|(a, b, c)| {
        Params::new(
            log_uniform(1e-5, 1e-2, a),
            log_uniform(1e-4, 0.1, b),
            log_uniform(0.5, 5.0, c),
        )
        .unwrap()
    })
}

/// Random states over the region trajectories visit: alpha in [-0.3, 0.3], omega in [0, 60],
/// u in [0.1, 0.4], v in [0.01, 20] (log-uniform, to sample the steep small-v part of f).
fn state() -> impl Strategy<Value = [f64; 4]> {
    (-0.3..0.3f64, 0.0..60.0f64, 0.1..0.4f64, 0.0..1.0f64)
        .prop_map(|(a, w, u, t)| [a, w, u, log_uniform(0.01, 20.0, t)])
}

fn rhs<P: Problem<4>>(p: &P, y: &[f64; 4]) -> [f64; 4] {
    let mut dy = [0.0; 4];
    p.rhs_inplace(y, &mut dy).unwrap();
    dy
}

fn jac<P: Problem<4>>(p: &P, y: &[f64; 4]) -> [[f64; 4]; 4] {
    let mut j = [[0.0; 4]; 4];
    p.jacobian_inplace(y, &mut j).unwrap();
    j
}

fn along(y: &[f64; 4], k: usize, t: f64) -> [f64; 4] {
    let mut z = *y;
    z[k] = t;
    z
}

/// `|J - J_fd| <= TOL (|J| + scale)` entrywise, where `scale_ij = (max_k |J_ik| s_k + |F_i|)/s_j`
/// with `s` the typical size of each component: the error of a column is judged against the
/// size of the row in scaled variables, which is also what bounds the rounding in the FD.
fn check_jacobian<P: Problem<4>>(p: &P, y: &[f64; 4]) -> Result<(), TestCaseError> {
    let s = typical(y);
    let j = jac(p, y);
    let f = rhs(p, y);
    let mut fd = [[0.0; 4]; 4];
    for k in 0..4 {
        let col = fd4(|t| rhs(p, &along(y, k, t)), y[k], REL_STEP * s[k]);
        for i in 0..4 {
            fd[i][k] = col[i];
        }
    }
    for i in 0..4 {
        let row = (0..4).map(|k| j[i][k].abs() * s[k]).fold(0.0, f64::max) + f[i].abs();
        for k in 0..4 {
            let tol = TOL * (j[i][k].abs() + row / s[k]);
            prop_assert!(
                (j[i][k] - fd[i][k]).abs() <= tol,
                "J[{i}][{k}] = {} vs FD {} (tol {tol}) at y = {y:?}",
                j[i][k],
                fd[i][k]
            );
        }
    }
    Ok(())
}

/// The same for `dj[k][i][j] = ∂J_ij/∂y_k` against FD of the Jacobian along `y_k`, with
/// `scale_kij = (max_k' |dj[k'][i][j]| s_k' + |J_ij|)/s_k`.
fn check_derivative<P: JacobianDerivative<4>>(p: &P, y: &[f64; 4]) -> Result<(), TestCaseError> {
    let s = typical(y);
    let j = jac(p, y);
    let mut dj = [[[0.0; 4]; 4]; 4];
    p.jacobian_derivative_inplace(y, &mut dj).unwrap();
    let fd: [[[f64; 4]; 4]; 4] = std::array::from_fn(|k| {
        let flat = fd4(
            |t| {
                let m = jac(p, &along(y, k, t));
                std::array::from_fn::<f64, 16, _>(|n| m[n / 4][n % 4])
            },
            y[k],
            REL_STEP * s[k],
        );
        std::array::from_fn(|i| std::array::from_fn(|jj| flat[4 * i + jj]))
    });
    for i in 0..4 {
        for jj in 0..4 {
            let spread = (0..4)
                .map(|k| dj[k][i][jj].abs() * s[k])
                .fold(0.0, f64::max)
                + j[i][jj].abs();
            for k in 0..4 {
                let tol = TOL * (dj[k][i][jj].abs() + spread / s[k]);
                prop_assert!(
                    (dj[k][i][jj] - fd[k][i][jj]).abs() <= tol,
                    "dJ[{i}][{jj}]/dy{k} = {} vs FD {} (tol {tol}) at y = {y:?}",
                    dj[k][i][jj],
                    fd[k][i][jj]
                );
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn ode_jacobian_matches_fd(p in params(), y in state()) {
        check_jacobian(&TapeModel::new(p).unwrap(), &y)?;
    }

    #[test]
    fn ode_jacobian_derivative_matches_fd(p in params(), y in state()) {
        check_derivative(&TapeModel::new(p).unwrap(), &y)?;
    }

    #[test]
    fn dae_jacobian_matches_fd(p in params(), y in state()) {
        check_jacobian(&TapeDae::new(p).unwrap(), &y)?;
    }

    #[test]
    fn dae_jacobian_derivative_matches_fd(p in params(), y in state()) {
        check_derivative(&TapeDae::new(p).unwrap(), &y)?;
    }

    #[test]
    fn force_derivatives_match_fd(t in 0.0..1.0f64, vv in 0.5..5.0f64) {
        let v = log_uniform(0.01, 20.0, t);
        let force = PeelForce::new(vv).unwrap();
        let [f, df, d2f] = force.derivatives(v).unwrap();
        let h = REL_STEP * v;
        let [df_fd] = fd4(|x| [force.value(x).unwrap()], v, h);
        let [d2f_fd] = fd4(|x| [force.dv(x).unwrap()], v, h);
        // Scales: f/v bounds the FD rounding of f, |df|/v that of df.
        prop_assert!((df - df_fd).abs() <= TOL * (df.abs() + f.abs() / v), "{df} vs {df_fd}");
        prop_assert!((d2f - d2f_fd).abs() <= TOL * (d2f.abs() + df.abs() / v), "{d2f} vs {d2f_fd}");
        prop_assert_eq!(force.dv(v).unwrap(), df);
        prop_assert_eq!(peel_model::peel_force_dv(v, vv).unwrap(), df);
        prop_assert_eq!(peel_model::peel_force_dv2(v, vv).unwrap(), d2f);
    }
}

/// A fixed, hand-picked point where every term of Eq. (8) matters (alpha != 0, adot != 0), so a
/// regression shows up even with proptest's cases shuffled.
#[test]
fn jacobian_at_a_generic_point() {
    let p = Params::new(1e-3, 1e-2, 2.0).unwrap();
    let y = [0.2, 40.0, 0.3, 1.5];
    check_jacobian(&TapeModel::new(p).unwrap(), &y).unwrap();
    check_derivative(&TapeModel::new(p).unwrap(), &y).unwrap();
    check_jacobian(&TapeDae::new(p).unwrap(), &y).unwrap();
    check_derivative(&TapeDae::new(p).unwrap(), &y).unwrap();
}
