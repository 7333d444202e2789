//! Solver settings, kept apart from the problem (diffsol-style): [`Common`], what both
//! integrators read (tolerances, step limits); [`RodasConfig`] and [`BdfConfig`], each that
//! and what only its integrator reads, so that no setting is given to a method that ignores it.

use serde::{Deserialize, Serialize};

use crate::bdf::differences::MAX_ORDER;
use crate::{Method, SolverError};

/// A tolerance: one value for every component, or one per component.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Tol {
    Scalar(f64),
    Vector(Vec<f64>),
}

impl Tol {
    pub(crate) fn resolve<const N: usize>(
        &self,
        field: &'static str,
    ) -> Result<[f64; N], SolverError> {
        let out = match self {
            Tol::Scalar(x) => [*x; N],
            Tol::Vector(v) => {
                if v.len() != N {
                    return Err(SolverError::InvalidConfig {
                        field,
                        reason: format!("has {} components, the problem has {N}", v.len()),
                    });
                }
                let mut a = [0.0; N];
                a.copy_from_slice(v);
                a
            }
        };
        if out.iter().any(|x| !x.is_finite() || *x < 0.0) {
            return Err(SolverError::InvalidConfig {
                field,
                reason: format!("must be finite and >= 0, got {self:?}"),
            });
        }
        Ok(out)
    }
}

/// The step-size controller after an accepted step (a rejected step always shrinks by
/// `clamp(safety · err^(-1/4), fac_min, 1)`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Controller {
    /// Hairer's RODAS controller (`rodas.f`; Hairer & Wanner II, Sect. IV.8, "predictive
    /// controller" of Gustafsson 1994): the smaller of the standard proposal
    /// `safety · err_n^(-1/4)` and the predictive one
    /// `safety · (h_n / h_{n-1}) · (err_{n-1} / err_n²)^(1/4)`, with `err_{n-1} ≥ 1e-2`.
    /// The default: on the catalogue and the tape model it takes 1.2–1.5× fewer steps than
    /// [`Controller::Pi`] at equal tolerance (BENCHMARKS.md).
    Predictive,
    /// The PI controller `safety · err_n^(-β1) · err_{n-1}^(β2)` (Gustafsson 1991; Söderlind
    /// 2002); `β1 = 0.7/4`, `β2 = 0.4/4` is the usual choice for an `O(h⁴)` estimate.
    Pi { beta1: f64, beta2: f64 },
}

impl Controller {
    /// The PI controller with `β1 = 0.7/4`, `β2 = 0.4/4`.
    pub const PI: Controller = Controller::Pi {
        beta1: 0.7 / 4.0,
        beta2: 0.4 / 4.0,
    };
}

/// The settings both integrators read.
///
/// The local error of a step is measured in Hairer's scaled RMS norm
/// `err = sqrt(1/n Σ (e_i / (atol_i + rtol_i max(|y0_i|, |y1_i|)))²)` (Hairer & Wanner II,
/// Sect. IV.8, Eq. (8.21)) and a step is accepted when `err ≤ 1`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Common {
    pub rtol: Tol,
    pub atol: Tol,
    /// Relative tolerance on the tangent columns (integrated with the state when tangents are
    /// attached). Tangents are re-normalised often, so their entries are O(1).
    pub tangent_rtol: f64,
    pub tangent_atol: f64,
    /// Put the tangent columns inside the error norm. Without it, an L-stable method damps
    /// fast unstable tangent directions that the state's error never sees: for the tape model's
    /// full spectrum the Liouville mismatch is then 0.37 and 0.97 at the two benchmarked points
    /// and λ4 is wrong (BENCHMARKS.md).
    pub tangent_error_control: bool,
    /// First step; `None` chooses it by Hairer's starting-step algorithm (Hairer, Nørsett &
    /// Wanner I, Sect. II.4).
    pub h0: Option<f64>,
    /// Smallest step allowed, relative to `max(1, |t|)`: below it the integration fails with
    /// [`SolverError::StepSizeTooSmall`]. The floor guards the time's rounding (a step must
    /// move `t` by several units in its last place), not the accuracy, which the error test
    /// guards: 10 ε, as RADAU5 stops when `0.1 |h| ≤ |t| · uround` (Hairer & Wanner II,
    /// Sect. IV.8, the code's step-size test) and scipy's BDF at ten spacings of `t`. A
    /// floor of 1e-14 |t| (45 ε) refused the NDF's order-1 starting step of 1.1e-11 s when
    /// a measurement restarted at t = 1514 s in a slip at (4.22e-2, 1e-4, 4), though the
    /// same start at t = 0 integrates through (`tests/restart.rs`).
    pub h_min_rel: f64,
    pub h_max: f64,
    /// Most step attempts over the solver's life.
    pub max_steps: u64,
}

impl Default for Common {
    fn default() -> Self {
        Common {
            rtol: Tol::Scalar(1e-8),
            atol: Tol::Scalar(1e-10),
            tangent_rtol: 1e-6,
            tangent_atol: 1e-6,
            tangent_error_control: true,
            h0: None,
            h_min_rel: 10.0 * f64::EPSILON,
            h_max: f64::INFINITY,
            max_steps: 1_000_000_000,
        }
    }
}

/// Settings of the Rodas integrator ([`crate::Rodas`]): the [`Common`] ones and the
/// Rosenbrock method's own.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RodasConfig {
    /// The Rosenbrock method (Rodas4 unless set; left out of the serialised form when it is
    /// the default, so settings written before the choice existed read and hash the same).
    #[serde(skip_serializing_if = "Method::is_default")]
    pub method: Method,
    pub common: Common,
    /// While tangents are integrated, keep `h · max(Re λ(J), 0) ≤ c` for this `c`: the steps
    /// resolve the fastest expansion. Rodas4's stability function follows `e^z` to a relative
    /// 2e-5 at `z = 0.5` and 6e-4 at `z = 1`, and its embedded error estimate over-estimates
    /// the error there; from `z ≈ 2` on it does not (it has a pole at `z = 1/γ = 4`, and for
    /// `z ≫ 1` it *damps* the direction that should grow by `e^z`), so an expanding tangent
    /// component too small to dominate the error norm would be damped unseen. `None`: no cap.
    /// `J`'s eigenvalues come from [`crate::growth`] (a balanced Gershgorin bound first, the QR
    /// eigenvalues only where the bound does not already satisfy the cap).
    pub tangent_growth_cap: Option<f64>,
    /// Step-size limits of every controller: `h_new = h · clamp(fac, fac_min, fac_max)`, with
    /// `fac` built around `safety · err^(-1/4)` (Rodas4's error estimate is `O(h⁴)`).
    pub safety: f64,
    pub fac_min: f64,
    pub fac_max: f64,
    /// How the next step size follows from the accepted step's error.
    pub controller: Controller,
    /// Take every step with this size and no error control (for convergence-order tests).
    pub fixed_step: Option<f64>,
}

impl Default for RodasConfig {
    fn default() -> Self {
        RodasConfig {
            method: Method::Rodas4,
            common: Common::default(),
            tangent_growth_cap: Some(0.5),
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 6.0,
            controller: Controller::Predictive,
            fixed_step: None,
        }
    }
}

/// The multistep formulas of [`crate::Bdf`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Formula {
    /// The numerical differentiation formulas (Klopfenstein's `κ_k`, as ode15s has them).
    #[default]
    Ndf,
    /// The plain backward differentiation formulas (`κ = 0`).
    Bdf,
}

/// Settings of the multistep integrator ([`crate::Bdf`]): the [`Common`] ones and the
/// formulas' own. Its step-size constants are fixed (`bdf/step.rs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BdfConfig {
    pub common: Common,
    pub formula: Formula,
    /// The highest order the order selection may choose (1–5).
    pub max_order: usize,
}

impl Default for BdfConfig {
    fn default() -> Self {
        BdfConfig {
            common: Common::default(),
            formula: Formula::Ndf,
            max_order: MAX_ORDER,
        }
    }
}

impl BdfConfig {
    /// The NDFs up to order 5 with `common`.
    pub fn ndf(common: Common) -> Self {
        BdfConfig {
            common,
            ..BdfConfig::default()
        }
    }
    /// The BDFs up to order 5 with `common`.
    pub fn bdf(common: Common) -> Self {
        BdfConfig {
            common,
            formula: Formula::Bdf,
            ..BdfConfig::default()
        }
    }
    pub fn with_max_order(mut self, k: usize) -> Self {
        self.max_order = k;
        self
    }

    pub(crate) fn validate(&self) -> Result<(), SolverError> {
        self.common.validate()?;
        if !(1..=MAX_ORDER).contains(&self.max_order) {
            return Err(SolverError::InvalidConfig {
                field: "max_order",
                reason: format!("must be in 1..={MAX_ORDER}, got {}", self.max_order),
            });
        }
        Ok(())
    }
}

impl Common {
    /// Everything an integrator checks of the start once its settings are valid: the
    /// per-component tolerances (rtol > 0), a finite start. Returns `(rtol, atol)`.
    pub(crate) fn checked_start<const N: usize>(
        &self,
        t0: f64,
        y0: &[f64; N],
    ) -> Result<([f64; N], [f64; N]), SolverError> {
        let rtol = self.rtol.resolve::<N>("rtol")?;
        let atol = self.atol.resolve::<N>("atol")?;
        if rtol.iter().any(|&r| r <= 0.0) {
            return Err(SolverError::InvalidConfig {
                field: "rtol",
                reason: "every component must be > 0".into(),
            });
        }
        if !t0.is_finite() {
            return Err(SolverError::InvalidTime {
                reason: format!("t0 = {t0} is not finite"),
            });
        }
        if let Some((index, &value)) = y0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(SolverError::InvalidInitialState { index, value });
        }
        Ok((rtol, atol))
    }

    pub(crate) fn validate(&self) -> Result<(), SolverError> {
        let pos = |x: f64| x.is_finite() && x > 0.0;
        if let Tol::Scalar(r) = self.rtol {
            if !pos(r) {
                return bad("rtol", format!("must be finite and > 0, got {r}"));
            }
        }
        if !pos(self.tangent_rtol) {
            return bad(
                "tangent_rtol",
                format!("must be finite and > 0, got {}", self.tangent_rtol),
            );
        }
        if !(self.tangent_atol.is_finite() && self.tangent_atol >= 0.0) {
            return bad(
                "tangent_atol",
                format!("must be finite and >= 0, got {}", self.tangent_atol),
            );
        }
        if let Some(h0) = self.h0 {
            if !pos(h0) {
                return bad("h0", format!("must be finite and > 0, got {h0}"));
            }
        }
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return bad("h_max", format!("must be > 0, got {}", self.h_max));
        }
        if !(self.h_min_rel.is_finite() && self.h_min_rel > 0.0) {
            return bad(
                "h_min_rel",
                format!("must be finite and > 0, got {}", self.h_min_rel),
            );
        }
        if self.max_steps == 0 {
            return bad("max_steps", "must be >= 1".into());
        }
        Ok(())
    }
}

impl RodasConfig {
    pub fn with_method(mut self, method: Method) -> Self {
        self.method = method;
        self
    }
    pub fn with_tangent_growth_cap(mut self, cap: Option<f64>) -> Self {
        self.tangent_growth_cap = cap;
        self
    }
    pub fn with_fixed_step(mut self, h: f64) -> Self {
        self.fixed_step = Some(h);
        self
    }

    pub(crate) fn validate(&self) -> Result<(), SolverError> {
        self.common.validate()?;
        let pos = |x: f64| x.is_finite() && x > 0.0;
        if let Some(c) = self.tangent_growth_cap {
            // Below the pole of the stability function at z = 4.
            if !(c > 0.0 && c < 4.0) {
                return bad("tangent_growth_cap", format!("must be in (0, 4), got {c}"));
            }
        }
        if let Some(h) = self.fixed_step {
            if !pos(h) {
                return bad("fixed_step", format!("must be finite and > 0, got {h}"));
            }
        }
        if !(self.safety > 0.0 && self.safety <= 1.0) {
            return bad("safety", format!("must be in (0, 1], got {}", self.safety));
        }
        if !(self.fac_min > 0.0
            && self.fac_min < 1.0
            && self.fac_max > 1.0
            && self.fac_max.is_finite())
        {
            return bad(
                "fac_min/fac_max",
                format!(
                    "need 0 < fac_min < 1 < fac_max, got {} and {}",
                    self.fac_min, self.fac_max
                ),
            );
        }
        Ok(())
    }
}

fn bad(field: &'static str, reason: String) -> Result<(), SolverError> {
    Err(SolverError::InvalidConfig { field, reason })
}

/// The builders of the [`Common`] settings, on `Common` and on each configuration that holds
/// one, so that `RodasConfig::default().with_rtol(..)` reads as `Common::default().with_rtol(..)`.
macro_rules! common_builders {
    ($ty:ty, $this:ident => $common:expr) => {
        impl $ty {
            pub fn with_rtol(mut self, rtol: f64) -> Self {
                let $this = &mut self;
                $common.rtol = Tol::Scalar(rtol);
                self
            }
            pub fn with_atol(mut self, atol: f64) -> Self {
                let $this = &mut self;
                $common.atol = Tol::Scalar(atol);
                self
            }
            pub fn with_rtol_vec(mut self, rtol: Vec<f64>) -> Self {
                let $this = &mut self;
                $common.rtol = Tol::Vector(rtol);
                self
            }
            pub fn with_atol_vec(mut self, atol: Vec<f64>) -> Self {
                let $this = &mut self;
                $common.atol = Tol::Vector(atol);
                self
            }
            pub fn with_tangent_tol(mut self, rtol: f64, atol: f64) -> Self {
                let $this = &mut self;
                $common.tangent_rtol = rtol;
                $common.tangent_atol = atol;
                self
            }
            pub fn with_tangent_error_control(mut self, on: bool) -> Self {
                let $this = &mut self;
                $common.tangent_error_control = on;
                self
            }
            pub fn with_h0(mut self, h0: f64) -> Self {
                let $this = &mut self;
                $common.h0 = Some(h0);
                self
            }
            pub fn with_h_max(mut self, h_max: f64) -> Self {
                let $this = &mut self;
                $common.h_max = h_max;
                self
            }
            pub fn with_max_steps(mut self, n: u64) -> Self {
                let $this = &mut self;
                $common.max_steps = n;
                self
            }
        }
    };
}

common_builders!(Common, c => c);
common_builders!(RodasConfig, c => c.common);
common_builders!(BdfConfig, c => c.common);
