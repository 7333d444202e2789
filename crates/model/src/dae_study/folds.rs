//! The folds of the peel force: where `∂f/∂v = 0` and a stable branch of `f(·, V)` ends.

use serde::Serialize;

use crate::{ModelError, PeelForce};

/// A fold of `f(·, V)`: where `∂f/∂v = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fold {
    /// `v` (m/s).
    pub v: f64,
    /// `f(v, V)` (N).
    pub force: f64,
    /// A local maximum (the end of the lower stable branch) or minimum (of the upper one).
    pub maximum: bool,
}

/// The folds of `f(·, V)` for `v` in `(1e-6, 100)` m/s, ascending: for `V = 1` the maximum
/// 280.8 N at 0.673 m/s and the minimum 198.3 N at 8.24 m/s; none above `V ≈ 5.57` (the
/// falling branch outlives the Hopf window, which ends at 4.98, where the branch stops
/// containing `v = V`).
pub fn folds(velocity: f64) -> Result<Vec<Fold>, ModelError> {
    let force = PeelForce::new(velocity)?;
    let slope = |v: f64| force.dv(v).unwrap_or(f64::NAN);
    let n = 4000;
    let at = |i: usize| 1e-6 * 1e8f64.powf(i as f64 / n as f64);
    let mut out = Vec::new();
    let (mut a, mut sa) = (at(0), slope(at(0)));
    for i in 1..=n {
        let b = at(i);
        let sb = slope(b);
        if sa.is_finite() && sb.is_finite() && (sa > 0.0) != (sb > 0.0) {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if (slope(mid) > 0.0) == (sa > 0.0) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let v = 0.5 * (lo + hi);
            out.push(Fold {
                v,
                force: force.value(v).unwrap_or(f64::NAN),
                maximum: sa > 0.0,
            });
        }
        (a, sa) = (b, sb);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folds_of_the_paper() {
        let f = folds(1.0).unwrap();
        assert_eq!(f.len(), 2, "{f:?}");
        assert!(f[0].maximum && !f[1].maximum);
        assert!(
            (f[0].v - 0.673).abs() < 1e-3 && (f[0].force - 280.8).abs() < 0.1,
            "{f:?}"
        );
        assert!(
            (f[1].v - 8.24).abs() < 1e-2 && (f[1].force - 198.3).abs() < 0.1,
            "{f:?}"
        );
        assert_eq!(folds(5.5).unwrap().len(), 2);
        assert!(folds(5.6).unwrap().is_empty());
    }
}
