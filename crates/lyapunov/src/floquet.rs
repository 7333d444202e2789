//! Floquet multipliers and exponents of a periodic orbit, with the checks that make a cycle a
//! cycle.
//!
//! The multipliers `μ_i` are the eigenvalues of the monodromy matrix `M = Y(T)`, the exponents
//! `ln|μ_i| / T`. On a periodic orbit one multiplier is exactly 1, with eigenvector the flow
//! direction (`M f(y0) = f(y(T)) = f(y0)`): the **trivial** one, found as the eigenvalue whose
//! eigenvector is most nearly parallel to `f(y0)`. What the computation makes of it measures
//! its own accuracy:
//! - the **Floquet error** `ε = |μ_trivial − 1|`; a cycle is only stable as computed when every
//!   other multiplier is below `1 − ε` in modulus, and the trivial exponent is reported as the
//!   exact 0;
//! - `|M f(y0) − f(y(T))| / |f(y(T))|`, the flow direction's mismatch;
//! - the **resolution**: `M`'s entries carry an absolute error of about the tangent tolerance
//!   times `‖M‖` (and never below a hundred roundoffs), so a multiplier smaller than
//!   `ρ = max(tangent_rtol, 100 ε_mach) · max(‖M‖_F, 1)` is not measured; its exponent is
//!   reported as the upper bound `ln ρ / T` (`resolved = false`), not as a value;
//! - **Liouville** (Abel's identity `det M = exp ∫ trace J dt`): `Σ ln|μ_i| / T = ⟨trace J⟩` over
//!   the period. With every multiplier resolved the mismatch is reported; with one unresolved
//!   its exponent is *given* by the identity, `⟨trace J⟩ − Σ_resolved`, which must lie below its
//!   bound; with more, their sum is, and it must lie below the sum of their bounds.

use crate::monodromy::{monodromy, Monodromy};
use crate::LyapunovError;
use peel_solver::events::Direction;
use peel_solver::{JacobianDerivative, RodasConfig, Stats};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The Liouville check of a monodromy matrix (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FloquetLiouville {
    /// `⟨trace J⟩` over the period (1/s).
    pub trace_mean: f64,
    /// `|Σ exponents − ⟨trace J⟩| / |⟨trace J⟩|` when every multiplier is resolved.
    pub mismatch: Option<f64>,
    /// `⟨trace J⟩ − Σ resolved exponents`: the sum of the unresolved exponents, by the identity.
    pub unresolved_sum: Option<f64>,
    /// Whether the unresolved exponents' sum lies below the sum of their bounds.
    pub consistent: bool,
}

/// Floquet multipliers and exponents of a periodic orbit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Floquet {
    pub period: f64,
    /// Eigenvalues of the monodromy matrix as `(re, im)`, by descending modulus.
    pub multipliers: Vec<(f64, f64)>,
    /// `ln|μ_i| / T` in the same order; the trivial one is the exact 0 and the unresolved ones
    /// are upper bounds (see `resolved`).
    pub exponents: Vec<f64>,
    /// Per exponent: measured (`true`) or an upper bound (`false`).
    pub resolved: Vec<bool>,
    /// Index of the trivial multiplier (eigenvector along the flow).
    pub trivial: usize,
    /// `|μ_trivial − 1|`.
    pub floquet_error: f64,
    /// `|cos|` of the angle between the trivial multiplier's eigenvector and `f(y0)`.
    pub trivial_alignment: f64,
    /// `|M f(y0) − f(y(T))| / |f(y(T))|`.
    pub flow_mismatch: f64,
    /// Multipliers below this modulus are not resolved.
    pub resolution: f64,
    pub liouville: FloquetLiouville,
    /// `|y(T) − y(0)|_∞ / max(1, |y(0)|_∞)`: how closely the orbit closes.
    pub closure: f64,
    pub stats: Stats,
}

impl Floquet {
    /// The largest modulus among the non-trivial multipliers.
    pub fn max_nontrivial_modulus(&self) -> f64 {
        self.multipliers
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != self.trivial)
            .map(|(_, &(re, im))| re.hypot(im))
            .fold(0.0, f64::max)
    }

    /// A stable cycle as computed: every non-trivial multiplier below `1 − ε` in modulus.
    pub fn is_stable_cycle(&self) -> bool {
        self.max_nontrivial_modulus() < 1.0 - self.floquet_error
    }
}

/// Floquet analysis of the periodic orbit through the attractor reached from `y0`.
///
/// From `(t0, y0)` (already on the attractor) the state runs to a crossing of the section
/// `g(y) = 0` in `direction`, then on over `crossings` further crossings, which fixes the
/// period `T`. The monodromy matrix is then `Y(T)` from `Y(0) = I`, integrated with the
/// tangent columns inside the error control; its eigenvalues and eigenvectors come from faer.
#[allow(clippy::too_many_arguments)]
pub fn floquet<P: JacobianDerivative<N>, G: Fn(&[f64; N]) -> f64 + Copy, const N: usize>(
    problem: &P,
    cfg: &RodasConfig,
    t0: f64,
    y0: [f64; N],
    g: G,
    direction: Direction,
    crossings: usize,
    t_max: f64,
) -> Result<Floquet, LyapunovError> {
    let mono = monodromy(problem, cfg, t0, y0, g, direction, crossings, t_max)?;
    analyse(&mono, cfg.common.tangent_rtol)
}

fn norm<const N: usize>(x: &[f64; N]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// A multiplier `(re, im)` and `|cos|` of its eigenvector with the flow direction.
type Aligned = ((f64, f64), f64);

/// Eigenvalues (descending modulus) and, for each, `|cos|` of its eigenvector with `f0`.
fn eigen_with_alignment<const N: usize>(
    mono: &Monodromy<N>,
) -> Result<Vec<Aligned>, LyapunovError> {
    let m = faer::Mat::<f64>::from_fn(N, N, |i, j| mono.m[i][j]);
    let e = m.eigen().map_err(|e| LyapunovError::InvalidSettings {
        field: "monodromy",
        reason: format!("eigen-decomposition failed: {e:?}"),
    })?;
    let (s, u) = (e.S(), e.U());
    let nf = norm(&mono.f0);
    let mut out: Vec<Aligned> = (0..N)
        .map(|i| {
            let (mut dot_re, mut dot_im, mut nv) = (0.0, 0.0, 0.0);
            for k in 0..N {
                let v = u[(k, i)];
                dot_re += v.re * mono.f0[k];
                dot_im += v.im * mono.f0[k];
                nv += v.re * v.re + v.im * v.im;
            }
            let cos = dot_re.hypot(dot_im) / (nv.sqrt() * nf);
            ((s[i].re, s[i].im), cos)
        })
        .collect();
    out.sort_by(|a, b| {
        let (ma, mb) = (a.0 .0.hypot(a.0 .1), b.0 .0.hypot(b.0 .1));
        mb.total_cmp(&ma).then(b.0 .1.total_cmp(&a.0 .1))
    });
    Ok(out)
}

/// The Floquet analysis of a computed monodromy (module docs).
pub(crate) fn analyse<const N: usize>(
    mono: &Monodromy<N>,
    tangent_rtol: f64,
) -> Result<Floquet, LyapunovError> {
    let eig = eigen_with_alignment(mono)?;
    let t = mono.period;
    let trivial = (0..N)
        .max_by(|&a, &b| eig[a].1.total_cmp(&eig[b].1))
        .unwrap_or(0);
    let frob = mono.m.iter().flatten().map(|x| x * x).sum::<f64>().sqrt();
    let resolution = tangent_rtol.max(100.0 * f64::EPSILON) * frob.max(1.0);
    let bound = resolution.ln() / t;
    let mut exponents = Vec::with_capacity(N);
    let mut resolved = Vec::with_capacity(N);
    for (i, &((re, im), _)) in eig.iter().enumerate() {
        let modulus = re.hypot(im);
        let ok = i == trivial || modulus >= resolution;
        resolved.push(ok);
        exponents.push(if i == trivial {
            0.0
        } else if ok {
            modulus.ln() / t
        } else {
            bound
        });
    }
    let ((tre, tim), alignment) = eig[trivial];
    let mut mf = [0.0; N];
    for i in 0..N {
        mf[i] = (0..N).map(|j| mono.m[i][j] * mono.f0[j]).sum();
    }
    let diff: [f64; N] = std::array::from_fn(|i| mf[i] - mono.f_end[i]);
    let trace_mean = mono.trace_integral / t;
    Ok(Floquet {
        period: t,
        multipliers: eig.iter().map(|e| e.0).collect(),
        liouville: liouville(&exponents, &resolved, trace_mean),
        exponents,
        resolved,
        trivial,
        floquet_error: (tre - 1.0).hypot(tim),
        trivial_alignment: alignment,
        flow_mismatch: norm(&diff) / norm(&mono.f_end),
        resolution,
        closure: mono.closure,
        stats: mono.stats,
    })
}

/// Abel's identity against the exponents (module docs); unresolved exponents are bounds.
fn liouville(exponents: &[f64], resolved: &[bool], trace_mean: f64) -> FloquetLiouville {
    let sum_resolved: f64 = exponents
        .iter()
        .zip(resolved)
        .filter(|(_, &r)| r)
        .map(|(e, _)| e)
        .sum();
    let bounds: f64 = exponents
        .iter()
        .zip(resolved)
        .filter(|(_, &r)| !r)
        .map(|(e, _)| e)
        .sum();
    let all = resolved.iter().all(|&r| r);
    let rest = trace_mean - sum_resolved;
    FloquetLiouville {
        trace_mean,
        mismatch: all.then(|| rest.abs() / trace_mean.abs().max(f64::MIN_POSITIVE)),
        unresolved_sum: (!all).then_some(rest),
        // A little slack: the resolved exponents carry their own error.
        consistent: all || rest <= bounds + 1e-6 * trace_mean.abs(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mono(m: [[f64; 2]; 2], f0: [f64; 2], trace_integral: f64) -> Monodromy<2> {
        Monodromy {
            period: 2.0,
            m,
            f0,
            f_end: f0,
            trace_integral,
            closure: 0.0,
            stats: Stats::default(),
        }
    }

    #[test]
    fn trivial_multiplier_error_and_bounds() {
        // Multipliers 0.98 (along f = e1) and 1e-9 (below the resolution of 1e-6).
        let a = analyse(
            &mono([[0.98, 0.0], [0.0, 1e-9]], [1.0, 0.0], (1e-9f64).ln()),
            1e-6,
        )
        .unwrap();
        assert_eq!(a.trivial, 0);
        assert!((a.floquet_error - 0.02).abs() < 1e-12);
        assert_eq!(a.exponents[0], 0.0);
        assert_eq!(a.resolved, vec![true, false]);
        assert!((a.exponents[1] - (a.resolution.ln() / 2.0)).abs() < 1e-12);
        assert!(
            a.exponents[1] > (1e-9f64).ln() / 2.0,
            "a bound above the true value"
        );
        // One unresolved exponent: Liouville gives it, here exactly ln(1e-9)/T.
        let rest = a.liouville.unresolved_sum.unwrap();
        assert!((rest - (1e-9f64).ln() / 2.0).abs() < 1e-12, "{rest}");
        assert!(a.liouville.consistent);
        assert!((a.flow_mismatch - 0.02).abs() < 1e-12);
        assert!(a.is_stable_cycle());
    }

    #[test]
    fn an_unstable_or_unresolved_cycle_is_not_accepted() {
        // The other multiplier 0.99 is within ε = 0.02 of 1: not a stable cycle as computed.
        let a = analyse(&mono([[1.02, 0.0], [0.0, 0.99]], [1.0, 0.0], 0.0), 1e-6).unwrap();
        assert!(!a.is_stable_cycle());
        assert_eq!(a.resolved, vec![true, true]);
        assert!(a.liouville.mismatch.is_some());
        // The trivial one is found by its eigenvector, not by being closest to 1.
        let a = analyse(&mono([[0.5, 0.0], [0.0, 0.9]], [1.0, 0.0], 0.0), 1e-6).unwrap();
        assert_eq!((a.trivial, a.floquet_error), (1, 0.5));
    }
}
