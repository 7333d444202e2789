//! The bifurcation diagram's two files as types: its definition, [`BifurcationDef`] (the
//! line along a [`ParamAxis`], the recorded [`Variable`], the times and tolerances;
//! `bifurcation.json`), and one value of one leg, [`BifurcationPoint`] with its [`Band`] (a
//! line of `bifurcation.jsonl`).

use peel_model::Params;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::continuation::Leg;

/// The parameter walked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ParamAxis {
    Inertia,
    Mass,
    Velocity,
}

impl ParamAxis {
    pub fn symbol(self) -> &'static str {
        match self {
            ParamAxis::Inertia => "I (kg m²)",
            ParamAxis::Mass => "m (kg)",
            ParamAxis::Velocity => "V (m/s)",
        }
    }
}

/// The state variable recorded at the section.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Variable {
    /// The pull force `F = k u` (N).
    Force,
    Alpha,
    Omega,
    U,
    /// The peel velocity at the section is `V` by construction; recorded for completeness.
    V,
}

impl Variable {
    pub fn label(self) -> &'static str {
        match self {
            Variable::Force => "F (N)",
            Variable::Alpha => "α (rad)",
            Variable::Omega => "ω (1/s)",
            Variable::U => "u (m)",
            Variable::V => "v (m/s)",
        }
    }

    /// Its value at state `y` with elastic constant `k`.
    pub fn of(self, y: &[f64; 4], k: f64) -> f64 {
        match self {
            Variable::Force => k * y[2],
            Variable::Alpha => y[0],
            Variable::Omega => y[1],
            Variable::U => y[2],
            Variable::V => y[3],
        }
    }
}

/// A quick indication of what a point's numbers look like (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Band {
    FixedPoint,
    Periodic,
    Aperiodic,
    Chaotic,
    Failed,
}

impl Band {
    pub const ALL: [Band; 5] = [
        Band::FixedPoint,
        Band::Periodic,
        Band::Aperiodic,
        Band::Chaotic,
        Band::Failed,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            Band::FixedPoint => "fixed_point",
            Band::Periodic => "periodic",
            Band::Aperiodic => "aperiodic",
            Band::Chaotic => "chaotic",
            Band::Failed => "failed",
        }
    }
}

/// A bifurcation diagram's definition: the line, what is recorded, for how long, how
/// accurately. Written to `bifurcation.json`; a directory holding another is refused.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BifurcationDef {
    pub axis: ParamAxis,
    pub from: f64,
    pub to: f64,
    /// Values along the line, `from` and `to` included.
    pub steps: usize,
    /// Log-spaced values (else linear).
    pub log: bool,
    /// A down leg as well as the up leg.
    pub both_ways: bool,
    /// The point the line goes through (its `axis` entry is replaced by the line's values).
    pub inertia: f64,
    pub mass: f64,
    pub velocity: f64,
    pub variable: Variable,
    /// State-only time before recording (s), at every value seeded by its neighbour …
    pub transient: f64,
    /// … and at each leg's first value, which starts from the perturbed fixed point and may
    /// need longer (a slow spiral: 260 s at (1e-2, 1e-4, 4)).
    pub first_transient: f64,
    /// Time over which the section is recorded (s).
    pub record: f64,
    /// Time over which `λ1` is measured after the record (s); 0: not measured.
    pub lyapunov: f64,
    pub rtol: f64,
    pub atol: f64,
    pub tangent_tol: f64,
    /// At most this many section values kept per point (the last ones).
    pub max_points: usize,
    /// Start of each leg's first point: the fixed point with `v` raised by this fraction.
    pub perturb: f64,
}

impl BifurcationDef {
    /// What is out of range, if anything.
    pub fn invalid(&self) -> Option<String> {
        let pos = |x: f64| x.is_finite() && x > 0.0;
        let checks = [
            (
                "from",
                self.from.is_finite() && (!self.log || self.from > 0.0),
            ),
            (
                "to",
                self.to.is_finite() && self.to != self.from && (!self.log || self.to > 0.0),
            ),
            ("steps", self.steps >= 2),
            ("record", pos(self.record)),
            (
                "transient",
                self.transient.is_finite() && self.transient >= 0.0,
            ),
            (
                "lyapunov",
                self.lyapunov.is_finite() && self.lyapunov >= 0.0,
            ),
            ("rtol", pos(self.rtol)),
            ("atol", pos(self.atol)),
            ("tangent_tol", pos(self.tangent_tol)),
            ("max_points", self.max_points >= 1),
            ("perturb", self.perturb.is_finite()),
        ];
        if let Some((name, _)) = checks.iter().find(|c| !c.1) {
            return Some(format!("bifurcation setting `{name}` is out of range"));
        }
        self.values()
            .iter()
            .find_map(|&x| self.params_at(x).err())
            .map(|e| format!("the line leaves the model's domain: {e}"))
    }

    /// The values along the line, ascending.
    pub fn values(&self) -> Vec<f64> {
        let (lo, hi) = (self.from.min(self.to), self.from.max(self.to));
        let n = self.steps.max(2);
        (0..n)
            .map(|i| {
                let f = i as f64 / (n - 1) as f64;
                if i == n - 1 {
                    hi
                } else if self.log {
                    10f64.powf(lo.log10() + f * (hi.log10() - lo.log10()))
                } else {
                    lo + f * (hi - lo)
                }
            })
            .collect()
    }

    /// The model's parameters at `value` of the line.
    pub fn params_at(&self, value: f64) -> Result<Params, peel_model::ModelError> {
        let (mut i, mut m, mut v) = (self.inertia, self.mass, self.velocity);
        match self.axis {
            ParamAxis::Inertia => i = value,
            ParamAxis::Mass => m = value,
            ParamAxis::Velocity => v = value,
        }
        Params::new(i, m, v)
    }
}

/// One value of one leg: a line of `bifurcation.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct BifurcationPoint {
    pub leg: Leg,
    /// The value's index along the line (ascending) and the value.
    pub index: usize,
    pub value: f64,
    pub band: Band,
    /// The recorded variable at the last (at most `max_points`) section crossings.
    pub section: Vec<f64>,
    /// Crossings during the record, and the distinct section values among them (16 at most
    /// are counted; `null` above).
    pub crossings: usize,
    pub distinct: Option<usize>,
    /// `λ1` with its standard error (1/s): for a fixed point the largest real part of its
    /// eigenvalues (stderr 0).
    pub lambda1: Option<f64>,
    pub lambda1_stderr: Option<f64>,
    /// Where the record ended: the next point's start.
    pub final_state: [f64; 4],
    pub error: Option<String>,
    pub steps: u64,
}
