//! Linear stability of the steady-peeling fixed point, and the window of `V` where the paper
//! predicts it is unstable.

use crate::{peel_force_dv, ModelError};
use faer::Mat;
use serde::{Deserialize, Serialize};

/// One eigenvalue `re + i im`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Eigenvalue {
    /// Real part (1/s).
    pub re: f64,
    /// Imaginary part (1/s).
    pub im: f64,
}

/// The fixed point and the spectrum of the Jacobian there.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stability {
    /// `(α, ω, u, v) = (0, V/R, f(V,V)/k, V)`.
    pub fixed_point: [f64; 4],
    /// Sorted by descending real part, then descending imaginary part.
    pub eigenvalues: Vec<Eigenvalue>,
    /// Every eigenvalue has a strictly negative real part.
    pub stable: bool,
}

impl Stability {
    /// The largest real part: on a stable fixed point this is the largest Lyapunov exponent.
    pub fn max_real_part(&self) -> f64 {
        self.eigenvalues.first().map_or(f64::NAN, |e| e.re)
    }
}

pub(crate) fn stability_of(
    fixed_point: [f64; 4],
    jac: &[[f64; 4]; 4],
) -> Result<Stability, ModelError> {
    let m = Mat::<f64>::from_fn(4, 4, |i, j| jac[i][j]);
    let mut eigenvalues: Vec<Eigenvalue> = m
        .eigenvalues()
        .map_err(|e| ModelError::Eigen(format!("{e:?}")))?
        .into_iter()
        .map(|z| Eigenvalue { re: z.re, im: z.im })
        .collect();
    eigenvalues.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    let stable = eigenvalues.iter().all(|e| e.re < 0.0);
    Ok(Stability {
        fixed_point,
        eigenvalues,
        stable,
    })
}

/// The interval `(V_lo, V_hi)` of pull velocities where `∂f/∂v (V, V) < 0`, i.e. where the
/// steady state `v = V` sits on the falling branch of Eq. (9) and the fixed point is
/// unstable (Hopf). It depends on `f` only, not on `I`, `m` or the constants.
///
/// Both ends are found by bisection to an absolute 1e-12, after a scan that brackets them.
pub fn unstable_window() -> (f64, f64) {
    // Above zero, ∂f/∂v → +∞ as V → 0+, and the falling branch is gone well before V = 50
    // (at V ≈ 5.57, `tests/force.rs`); the scan step is fine enough not to miss a
    // narrow interval there.
    let slope = |vv: f64| peel_force_dv(vv, vv).expect("V > 0 is in the domain of f");
    let (lo, hi, n) = (0.05_f64, 50.0_f64, 4000);
    let ratio = (hi / lo).powf(1.0 / n as f64);
    let mut brackets = Vec::new();
    let mut a = lo;
    let mut fa = slope(a);
    for i in 1..=n {
        let b = lo * ratio.powi(i);
        let fb = slope(b);
        if (fa < 0.0) != (fb < 0.0) {
            brackets.push((a, b));
        }
        a = b;
        fa = fb;
    }
    assert!(
        brackets.len() == 2 && slope(brackets[0].1) < 0.0,
        "expected one falling branch of f(v, V) at v = V, found sign changes {brackets:?}"
    );
    (bisect(&slope, brackets[0]), bisect(&slope, brackets[1]))
}

fn bisect(g: &impl Fn(f64) -> f64, (mut a, mut b): (f64, f64)) -> f64 {
    let neg_at_a = g(a) < 0.0;
    while b - a > 1e-12 {
        let mid = 0.5 * (a + b);
        if (g(mid) < 0.0) == neg_at_a {
            a = mid;
        } else {
            b = mid;
        }
    }
    0.5 * (a + b)
}
