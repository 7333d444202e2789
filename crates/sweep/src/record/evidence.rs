//! The evidence behind a verdict, recorded with it (the `evidence` object of a points.jsonl
//! line): what each stage measured and how it decided, and the chain of it in words.

use peel_lyapunov::psd::SpectrumSummary;
use peel_lyapunov::zero_one::ZeroOne;
use peel_lyapunov::{Birkhoff, FloquetLiouville, FlowDefect};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use peel_lyapunov::LyapunovError;
use peel_solver::SolverError;

use crate::{Class, ClassifyError, REST_V_REL};

/// Everything the stages found; a stage that did not run leaves its entry out.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct Evidence {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stability: Option<StabilityEvidence>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub transient: Option<TransientEvidence>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub period: Option<PeriodEvidence>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exponents: Option<ExponentEvidence>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub zero_one: Option<IndicatorEvidence<ZeroOne>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spectrum: Option<IndicatorEvidence<SpectrumSummary>>,
    /// The weighted Birkhoff averages of the section points at the measurement's end.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub birkhoff: Option<IndicatorEvidence<Birkhoff>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub recheck: Option<RecheckEvidence>,
    /// The chain of evidence in words, stage by stage.
    pub chain: Vec<String>,
}

impl Evidence {
    pub(crate) fn say(&mut self, s: impl Into<String>) {
        self.chain.push(s.into());
    }
}

/// Linear stability and the decay of the perturbation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct StabilityEvidence {
    /// All eigenvalues of the Jacobian at the fixed point have negative real parts.
    pub stable: bool,
    /// The largest real part (1/s).
    pub max_real_part: f64,
    /// How long the run from the perturbed start was followed (s), and the most it could be.
    pub t_followed: f64,
    pub t_allowed: f64,
    /// The decay rate of the distance's envelope over the last windows (1/s), if measured.
    pub envelope_rate: Option<f64>,
    /// `(t, largest scaled distance)` per window.
    pub envelope: Vec<(f64, f64)>,
    /// Whether the run came back to the fixed point.
    pub returned: bool,
}

/// The transient: windows and the trend test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct TransientEvidence {
    /// Window length (s) and the windows completed.
    pub window_s: f64,
    pub windows: usize,
    /// When the attractor counted as reached (s), and whether the trend test passed.
    pub t_end: f64,
    pub stationary: bool,
    /// The trend test that ended the transient (or the last one tried).
    pub trend: Option<Trend>,
    /// Times (s) at which the measurement found the attractor changed and started again.
    pub restarts: Vec<f64>,
}

/// The trend test's result over some windows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Trend {
    pub stationary: bool,
    /// The statistic whose drift is largest against what is allowed, with that drift and
    /// the allowance.
    pub worst: String,
    pub drift: f64,
    pub allowed: f64,
}

/// A period in the section and the Floquet analysis of the cycle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PeriodEvidence {
    /// Period in crossings, distinct section points of one period, period (s).
    pub crossings: usize,
    pub distinct: usize,
    pub period: f64,
    /// `|μ_trivial − 1|`, and `|cos|` of the trivial eigenvector with the flow.
    pub floquet_error: f64,
    pub trivial_alignment: f64,
    /// `|M f − f| / |f|` over the period.
    pub flow_mismatch: f64,
    pub max_nontrivial_modulus: f64,
    /// Multipliers below this are not resolved; `resolved[i]` says which were.
    pub resolution: f64,
    pub resolved: Vec<bool>,
    pub liouville: FloquetLiouville,
    /// Whether the cycle was accepted, and why not if not.
    pub accepted: bool,
    pub rejected_because: Option<String>,
    /// The Newton certificate of the cycle (absent in records of a classifier that accepted
    /// cycles by a repeat of the section alone).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub certificate: Option<CycleCertificate>,
}

/// A cycle solved for by Newton's method on the Poincaré map (`peel_lyapunov::shoot`) and
/// solved again at a tighter tolerance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct CycleCertificate {
    /// The trajectory's time when the certificate was made.
    pub t: f64,
    /// The near-repeat of the section that seeded Newton: its lag in crossings and scaled
    /// distance.
    pub seed_lag: usize,
    pub seed_distance: f64,
    /// Shooting tolerance, the scaled residual after each iteration (the seed's first) and
    /// the period (s) found there.
    pub rtol: f64,
    pub residuals: Vec<f64>,
    pub period: f64,
    /// The non-trivial multipliers of the Poincaré map `(re, im)` by descending modulus, at
    /// the tighter tolerance.
    pub multipliers: Vec<(f64, f64)>,
    /// The largest scaled distance between a segment's tangent run and its located crossing.
    pub mismatch: f64,
    /// The same cycle at the tighter tolerance: crossings, period (s), residual, leading
    /// multiplier's modulus.
    pub confirm_rtol: f64,
    pub confirm_crossings: usize,
    pub confirm_period: f64,
    pub confirm_residual: f64,
    pub confirm_leading_modulus: f64,
    /// The median scaled distance of the trajectory's section points to the cycle over each
    /// of its last two periods (older first), the second as the leading multiplier predicts
    /// it from the first, and the largest distance over both periods.
    pub approach: Vec<f64>,
    pub approach_predicted: f64,
    pub approach_largest: f64,
    /// Where the trajectory was still far from the cycle: its slow spiral onto it, followed
    /// until the distance had shrunk as the leading multiplier predicts
    /// (`classify::spiral`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spiral: Option<SpiralEvidence>,
}

/// A trajectory's approach to a certified cycle along its slow spiral: the largest scaled
/// distance over one turn (`turn` crossings) at `t0` and at `t`, and the logarithm of their
/// ratio observed and predicted from the leading multiplier's Floquet exponent `rate` (1/s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct SpiralEvidence {
    pub t0: f64,
    pub d0: f64,
    pub t: f64,
    pub d: f64,
    pub rate: f64,
    pub observed_log: f64,
    pub predicted_log: f64,
    pub turn: usize,
}

/// One look of the sequential test at a horizon.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Look {
    /// The horizon (s) and the measured time of the block boundary it was taken at.
    pub horizon: f64,
    pub t: f64,
    /// Non-trivial exponents, descending, and their confidence half-widths.
    pub exponents: Vec<f64>,
    pub bounds: Vec<f64>,
    /// Standard errors from the section-aligned and the fixed-time blocks (the latter absent
    /// with too few blocks).
    pub stderr_section: Vec<f64>,
    pub stderr_time: Vec<Option<f64>>,
    /// What these numbers decided, if anything.
    pub decided: Option<Class>,
    /// The least Birkhoff digits of the section points at this look, and the points per half.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub birkhoff_digits: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub birkhoff_n: Option<usize>,
}

/// The Lyapunov exponents and how they decided.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ExponentEvidence {
    /// The flow's zero is exact (the first tangent column is `f`); the non-trivial columns.
    pub zero: String,
    pub columns: usize,
    /// Batches per estimate, the critical value per look (Student's t with `n_batches − 1`
    /// degrees of freedom at `alpha / looks`, two-sided), and the number of looks planned.
    pub n_batches: usize,
    pub z: f64,
    pub looks_planned: usize,
    pub looks: Vec<Look>,
    /// The flow-direction defect over the measurement.
    pub flow_defect: Option<FlowDefect>,
    /// The horizon that decided, if one did.
    pub decided_at: Option<f64>,
    /// The class was decided by the torus certificate (super-convergent Birkhoff averages
    /// with the leading exponent consistent with 0), not by the exponents' band.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub torus_certificate: bool,
}

/// What an indicator says.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Indication {
    Chaotic,
    Regular,
    Inconclusive,
}

/// A second indicator's numbers and what they indicate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct IndicatorEvidence<T> {
    pub value: T,
    pub indicates: Indication,
}

/// The re-check at tighter tolerances.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct RecheckEvidence {
    pub rtol: f64,
    pub tangent_tol: f64,
    /// The class the exponents gave there, and the last look.
    pub class: Option<Class>,
    pub look: Option<Look>,
    pub agrees: bool,
}

/// Where an orbit ran into `v = 0` (class [`Class::Arrest`]): the peel front stops, and the
/// model, whose force Eq. (9) holds for `v > 0` only and has an infinite slope at 0 (the
/// `v^0.16` term), ends there. The integrator's steps shrink to nothing as `v → 0`; the last
/// accepted state is the record.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ArrestEvidence {
    /// The time of the last accepted step (s), from the start of the run that arrested.
    pub t: f64,
    /// The state `(α, ω, u, v)` there.
    pub state: [f64; 4],
    /// The step size that was refused (s).
    pub h: f64,
    /// `v / V` there.
    pub v_rel: f64,
}

impl ArrestEvidence {
    /// The arrest an error shows: a stalled step (`StepSizeTooSmall`, of the state's run or
    /// of a tangent run) at `v ≤ REST_V_REL · V`. `None` for every other error, a stall at
    /// larger `v` among them.
    pub fn of(e: &ClassifyError, velocity: f64) -> Option<ArrestEvidence> {
        let (ClassifyError::Solver(stalled)
        | ClassifyError::Lyapunov(LyapunovError::Solver(stalled))) = e
        else {
            return None;
        };
        let SolverError::StepSizeTooSmall { t, h, y } = stalled else {
            return None;
        };
        let state: [f64; 4] = y.get(..4)?.try_into().ok()?;
        let v = state[peel_model::V];
        (v <= REST_V_REL * velocity).then_some(ArrestEvidence {
            t: *t,
            state,
            h: *h,
            v_rel: v / velocity,
        })
    }
}

impl std::fmt::Display for ArrestEvidence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the orbit runs into v = 0 at t = {} s (v = {:e} m/s, {:.3e} V; step size {:e} s): \
             the front stops, where the peel force of Eq. (9), defined for v > 0 only, ends \
             the model",
            self.t,
            self.state[peel_model::V],
            self.v_rel,
            self.h
        )
    }
}
