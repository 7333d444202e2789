//! Solver settings, kept apart from the problem (diffsol-style).

use serde::{Deserialize, Serialize};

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

/// Settings of the Rodas integrator.
///
/// The local error of a step is measured in Hairer's scaled RMS norm
/// `err = sqrt(1/n Σ (e_i / (atol_i + rtol_i max(|y0_i|, |y1_i|)))²)` (Hairer & Wanner II,
/// Sect. IV.8, Eq. (8.21)) and a step is accepted when `err ≤ 1`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    /// The Rosenbrock method (Rodas4 unless set; left out of the serialised form when it is
    /// the default, so settings written before the choice existed read and hash the same).
    #[serde(skip_serializing_if = "Method::is_default")]
    pub method: Method,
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
    /// While tangents are integrated, keep `h · max(Re λ(J), 0) ≤ c` for this `c`: the steps
    /// resolve the fastest expansion. Rodas4's stability function follows `e^z` to a relative
    /// 2e-5 at `z = 0.5` and 6e-4 at `z = 1`, and its embedded error estimate over-estimates
    /// the error there; from `z ≈ 2` on it does not (it has a pole at `z = 1/γ = 4`, and for
    /// `z ≫ 1` it *damps* the direction that should grow by `e^z`), so an expanding tangent
    /// component too small to dominate the error norm would be damped unseen. `None`: no cap.
    /// `J`'s eigenvalues come from [`crate::growth`] (a balanced Gershgorin bound first, the QR
    /// eigenvalues only where the bound does not already satisfy the cap).
    pub tangent_growth_cap: Option<f64>,
    /// First step; `None` chooses it by Hairer's starting-step algorithm (Hairer, Nørsett &
    /// Wanner I, Sect. II.4).
    pub h0: Option<f64>,
    /// Smallest step allowed, relative to `max(1, |t|)`: below it the integration fails with
    /// [`SolverError::StepSizeTooSmall`].
    pub h_min_rel: f64,
    pub h_max: f64,
    /// Most step attempts over the solver's life.
    pub max_steps: u64,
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

impl Default for Config {
    fn default() -> Self {
        Config {
            method: Method::Rodas4,
            rtol: Tol::Scalar(1e-8),
            atol: Tol::Scalar(1e-10),
            tangent_rtol: 1e-6,
            tangent_atol: 1e-6,
            tangent_error_control: true,
            tangent_growth_cap: Some(0.5),
            h0: None,
            h_min_rel: 1e-14,
            h_max: f64::INFINITY,
            max_steps: 1_000_000_000,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 6.0,
            controller: Controller::Predictive,
            fixed_step: None,
        }
    }
}

impl Config {
    /// Everything an integrator checks before its first step: the settings, the
    /// per-component tolerances (rtol > 0), a finite start. Returns `(rtol, atol)`.
    pub(crate) fn checked_start<const N: usize>(
        &self,
        t0: f64,
        y0: &[f64; N],
    ) -> Result<([f64; N], [f64; N]), SolverError> {
        self.validate()?;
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
}

impl Config {
    pub fn with_method(mut self, method: Method) -> Self {
        self.method = method;
        self
    }
    pub fn with_rtol(mut self, rtol: f64) -> Self {
        self.rtol = Tol::Scalar(rtol);
        self
    }
    pub fn with_atol(mut self, atol: f64) -> Self {
        self.atol = Tol::Scalar(atol);
        self
    }
    pub fn with_rtol_vec(mut self, rtol: Vec<f64>) -> Self {
        self.rtol = Tol::Vector(rtol);
        self
    }
    pub fn with_atol_vec(mut self, atol: Vec<f64>) -> Self {
        self.atol = Tol::Vector(atol);
        self
    }
    pub fn with_tangent_tol(mut self, rtol: f64, atol: f64) -> Self {
        self.tangent_rtol = rtol;
        self.tangent_atol = atol;
        self
    }
    pub fn with_tangent_error_control(mut self, on: bool) -> Self {
        self.tangent_error_control = on;
        self
    }
    pub fn with_tangent_growth_cap(mut self, cap: Option<f64>) -> Self {
        self.tangent_growth_cap = cap;
        self
    }
    pub fn with_h0(mut self, h0: f64) -> Self {
        self.h0 = Some(h0);
        self
    }
    pub fn with_h_max(mut self, h_max: f64) -> Self {
        self.h_max = h_max;
        self
    }
    pub fn with_max_steps(mut self, n: u64) -> Self {
        self.max_steps = n;
        self
    }
    pub fn with_fixed_step(mut self, h: f64) -> Self {
        self.fixed_step = Some(h);
        self
    }

    pub(crate) fn validate(&self) -> Result<(), SolverError> {
        let bad =
            |field: &'static str, reason: String| Err(SolverError::InvalidConfig { field, reason });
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
        if let Some(c) = self.tangent_growth_cap {
            // Below the pole of the stability function at z = 4.
            if !(c > 0.0 && c < 4.0) {
                return bad("tangent_growth_cap", format!("must be in (0, 4), got {c}"));
            }
        }
        if let Some(h0) = self.h0 {
            if !pos(h0) {
                return bad("h0", format!("must be finite and > 0, got {h0}"));
            }
        }
        if let Some(h) = self.fixed_step {
            if !pos(h) {
                return bad("fixed_step", format!("must be finite and > 0, got {h}"));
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
        if self.max_steps == 0 {
            return bad("max_steps", "must be >= 1".into());
        }
        Ok(())
    }
}
