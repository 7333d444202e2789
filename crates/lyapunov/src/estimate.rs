//! [`Spectrum`]: the exponents of a run with their errors and checks, and how it is built
//! from the measured columns' rates.

use crate::kaplan_yorke::kaplan_yorke;
use crate::FlowDefect;
use peel_solver::Stats;
use serde::{Deserialize, Serialize};

/// How the flow's zero exponent is obtained.
///
/// On a bounded orbit away from equilibria one Lyapunov exponent is exactly 0: the flow
/// direction `f(y)` is carried by the tangent flow onto `f(y(t))`, whose length stays bounded.
/// - `Exact`: the first tangent column is replaced by `f(y)` at every re-orthonormalisation, so
///   the QR columns after it are orthogonal to the flow and carry the *other* exponents (the
///   growth of the `j`-volume spanned by `f` and `j − 1` generic vectors is `0` plus the `j − 1`
///   largest other exponents), with no zero mixed in; the zero is reported in its place, exactly.
///   The column is still integrated between replacements, which measures the
///   [`FlowDefect`] of the tangent map. Wrong on an orbit falling into an equilibrium (there
///   `f → 0`; see [`FlowDefect::flow_norm_rate`]).
/// - `Measured`: every column is a generic vector (Benettin et al. 1980), the zero is measured
///   like the others, with the bias of a finite run and of the tangent integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ZeroMode {
    #[default]
    Exact,
    Measured,
}

/// The result of a spectrum run, or an estimate of one so far.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Spectrum {
    /// Descending; with [`ZeroMode::Exact`] the exact zero is one of them (at `zero_index`).
    pub exponents: Vec<f64>,
    /// Standard error of each exponent from batch means (0 for the exact zero).
    pub stderr: Vec<f64>,
    /// Where the exact zero stands in `exponents` (`None`: every exponent was measured).
    pub zero_index: Option<usize>,
    /// Time average of trace(J) over the measured window.
    pub trace_mean: f64,
    /// `|Σλ − ⟨tr J⟩| / |⟨tr J⟩|` when the full spectrum was computed. With the exact zero
    /// the finite-time growth of the flow direction, `ln(|f(T)|/|f(0)|)/T` (which the zero
    /// stands for and which vanishes only as `T → ∞`), is added to `Σλ`, so the check stays the
    /// exact identity `Σ log|R_jj| = ∫ trace J dt` of the computed tangent map.
    pub liouville_mismatch: Option<f64>,
    /// Which exponent came from the trace (`Σλ = ⟨trace J⟩`) instead of a tangent column
    /// ([`crate::Tracker::last_from_trace`]); absent when every one was measured.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub from_trace: Option<usize>,
    pub kaplan_yorke: f64,
    pub t_measured: f64,
    /// The flow-direction defect of the tangent map (with [`ZeroMode::Exact`]).
    pub flow_defect: Option<FlowDefect>,
    pub stats: Stats,
    #[serde(skip_serializing_if = "Vec::is_empty", default)]
    pub history: Vec<HistoryPoint>,
    /// State at the end of the run.
    pub final_state: Vec<f64>,
    pub final_t: f64,
}

/// One running estimate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HistoryPoint {
    pub t: f64,
    pub exponents: Vec<f64>,
}

/// The measured columns' rates and errors as the reported list: sorted descending, with the
/// exact zero (error 0) inserted after the positive ones when `zero` is `Exact`. Returns the
/// exponents, their errors and the zero's index.
pub(crate) fn ordered(rates: &[(f64, f64)], zero: ZeroMode) -> (Vec<f64>, Vec<f64>, Option<usize>) {
    let mut pairs = rates.to_vec();
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let zero_index = match zero {
        ZeroMode::Exact => {
            let i = pairs.iter().take_while(|p| p.0 > 0.0).count();
            pairs.insert(i, (0.0, 0.0));
            Some(i)
        }
        ZeroMode::Measured => None,
    };
    (
        pairs.iter().map(|p| p.0).collect(),
        pairs.iter().map(|p| p.1).collect(),
        zero_index,
    )
}

/// What the reported exponents imply besides themselves.
pub(crate) struct Derived {
    pub kaplan_yorke: f64,
    pub liouville_mismatch: Option<f64>,
}

/// The Kaplan–Yorke dimension, and the Liouville mismatch when `full` (all `N` exponents);
/// `flow_rate` is the finite-time growth rate of the flow direction in exact-zero mode (else 0).
pub(crate) fn derived(exponents: &[f64], trace_mean: f64, full: bool, flow_rate: f64) -> Derived {
    Derived {
        kaplan_yorke: kaplan_yorke(exponents),
        liouville_mismatch: full.then(|| {
            let sum: f64 = exponents.iter().sum::<f64>() + flow_rate;
            (sum - trace_mean).abs() / trace_mean.abs().max(f64::MIN_POSITIVE)
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_exact_zero_stands_after_the_positive_exponents() {
        let (e, s, z) = ordered(&[(-2.0, 0.1), (4.4, 0.05), (0.3, 0.04)], ZeroMode::Exact);
        assert_eq!(e, vec![4.4, 0.3, 0.0, -2.0]);
        assert_eq!(s, vec![0.05, 0.04, 0.0, 0.1]);
        assert_eq!(z, Some(2));
        let (e, _, z) = ordered(&[(-2.0, 0.1), (-7.0, 0.2)], ZeroMode::Exact);
        assert_eq!((e, z), (vec![0.0, -2.0, -7.0], Some(0)));
        let (e, _, z) = ordered(&[(-2.0, 0.1), (0.01, 0.2)], ZeroMode::Measured);
        assert_eq!((e, z), (vec![0.01, -2.0], None));
    }

    #[test]
    fn liouville_only_for_the_full_spectrum() {
        let d = derived(&[1.0, 0.0, -3.0], -2.0, true, 0.0);
        assert_eq!(d.liouville_mismatch, Some(0.0));
        assert!((d.kaplan_yorke - (2.0 + 1.0 / 3.0)).abs() < 1e-15);
        assert!(derived(&[1.0, 0.0], -2.0, false, 0.0)
            .liouville_mismatch
            .is_none());
        assert_eq!(
            derived(&[1.0, 0.0, -3.5], -2.0, true, 0.5).liouville_mismatch,
            Some(0.0)
        );
    }
}
