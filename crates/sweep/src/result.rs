//! The record of one classified point: one JSON line of `points.jsonl`.

use peel_solver::Stats;
use serde::{Deserialize, Serialize};

use crate::ClassifierSettings;

/// The classes a point can get.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Class {
    /// Steady peeling is the attractor.
    FixedPoint,
    /// A limit cycle with a short period in section crossings.
    Periodic,
    /// A limit cycle whose period is many section crossings.
    LongPeriodic,
    /// Two zero exponents and no period: a torus.
    QuasiPeriodic,
    /// A positive exponent inside the marginal band.
    MarginallyChaotic,
    Chaotic,
    /// The evidence did not settle within the budget.
    Undecided,
    /// The integration failed; see `error`.
    Failed,
}

impl Class {
    pub const ALL: [Class; 8] = [
        Class::FixedPoint,
        Class::Periodic,
        Class::LongPeriodic,
        Class::QuasiPeriodic,
        Class::MarginallyChaotic,
        Class::Chaotic,
        Class::Undecided,
        Class::Failed,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            Class::FixedPoint => "fixed_point",
            Class::Periodic => "periodic",
            Class::LongPeriodic => "long_periodic",
            Class::QuasiPeriodic => "quasi_periodic",
            Class::MarginallyChaotic => "marginally_chaotic",
            Class::Chaotic => "chaotic",
            Class::Undecided => "undecided",
            Class::Failed => "failed",
        }
    }
}

impl std::fmt::Display for Class {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One classified point with its evidence. Field names are the `points.jsonl` keys.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointResult {
    pub inertia: f64,
    pub mass: f64,
    pub velocity: f64,
    pub class: Class,
    /// Leading exponents (1/s), descending: Floquet exponents for periodic points, the real
    /// parts of the Jacobian's eigenvalues at a stable fixed point, QR exponents otherwise.
    pub exponents: Vec<f64>,
    /// Standard errors of `exponents` (0 where exact, as for Floquet and fixed points).
    pub stderr: Vec<f64>,
    /// Period (s), for periodic and long-periodic points.
    pub period: Option<f64>,
    /// Distinct section points per period (periodic), or section points seen (otherwise).
    pub section_points: Option<usize>,
    /// Time until the attractor counted as reached (s).
    pub t_transient: f64,
    /// Time over which the evidence was measured (s).
    pub t_measured: f64,
    pub liouville_mismatch: Option<f64>,
    pub stats: Stats,
    pub wall_s: f64,
    pub settings: ClassifierSettings,
    pub version: String,
    pub error: Option<String>,
}

impl PointResult {
    /// The result with the fields that depend on the machine (wall time) cleared, for
    /// comparisons between runs.
    pub fn without_timing(&self) -> PointResult {
        PointResult {
            wall_s: 0.0,
            ..self.clone()
        }
    }
}
