//! [`ClassifierSettings`]: every threshold the classifier uses, recorded with each verdict,
//! and the reader of a settings file (`peel classify --settings FILE`, and the `classifier`
//! object of a sweep definition): a JSON object of its fields, missing fields taking their
//! defaults. A bad value is an error naming the file and the field.

use std::path::Path;

use peel_lyapunov::birkhoff::Thresholds;
use peel_lyapunov::Integrator;
use peel_solver::{Method, RodasConfig};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use super::StartKind;
use crate::fields::{field_err, join, object, parse_json, read_text};
use crate::SweepError;

/// Every threshold the classifier uses; recorded with each verdict. The stages that use each
/// group are described in the module docs of `classify`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ClassifierSettings {
    /// The Rosenbrock integrator's method, `rodas4` (the default) or `rodas5p` (fewer steps
    /// at tight tolerances, BENCHMARKS.md); also the method of the fixed point's stability
    /// run and of the Floquet monodromy, whatever `integrator` says. Left out of the recorded settings
    /// when it is the default, so sweeps written before the choice existed resume and hash
    /// as they did.
    #[serde(skip_serializing_if = "Method::is_default")]
    #[schemars(schema_with = "method_schema")]
    pub method: Method,
    /// The integrator of the transient and of the measurement with tangents (exponents,
    /// indicators, re-check): `ndf` (the default: the variable-order NDF, `peel_solver::Bdf`,
    /// the flow column carried with its history) or `rosenbrock` (with `method`). The fixed
    /// point's stability run and the Floquet monodromy stay on the Rosenbrock method. One
    /// integrator from the transient on, because the window statistics are sums over the
    /// steps and must continue over the same kind of steps. docs/classifier.md says how the
    /// default was chosen (the paper grid on both).
    ///
    /// Left out of the recorded settings when it is `rosenbrock`: every record and recorded
    /// definition written before the NDF became the default left it out then, so recorded
    /// settings without it are Rosenbrock ones (the serde default here) and keep their
    /// fingerprint. What a user writes (a settings file, a definition's `classifier`) takes
    /// the default, the NDF, for a missing key instead: [`parse_settings`] puts it in.
    #[serde(
        default = "recorded_default_integrator",
        skip_serializing_if = "unchanged::rosenbrock"
    )]
    #[schemars(schema_with = "integrator_schema")]
    pub integrator: Integrator,
    /// State tolerances of the integrator.
    pub rtol: f64,
    pub atol: f64,
    /// Tolerance of the tangent columns (relative and absolute; they are normalised at each QR).
    pub tangent_tol: f64,
    /// `h · max(Re λ(J), 0) ≤ c` while tangents are integrated (`null`: no cap).
    pub tangent_growth_cap: Option<f64>,
    /// The starts of a point's runs, in order (the first decides the point's fields; each
    /// other's run is classified in full only when it reaches an attractor not seen yet).
    /// Empty only with a seed (a continuation's down leg).
    pub starts: Vec<StartKind>,
    /// Start `fixed_point`: the fixed point with `v` raised by this fraction.
    pub perturb: f64,
    /// Two runs reached the same attractor when their fingerprints agree within this
    /// fraction of each statistic's amplitude …
    pub attractor_rel: f64,
    /// … plus this many combined standard errors of the window means.
    pub attractor_z: f64,

    /// Stable fixed point: the run from the perturbed start is followed for at least this long
    /// (s) …
    pub fixed_point_t: f64,
    /// … and at most this long, or three times the time linear decay needs to reach
    /// `fixed_point_tol`, whichever is shorter (s).
    pub fixed_point_t_max: f64,
    /// Scaled distance to the fixed point that counts as "back".
    pub fixed_point_tol: f64,

    /// Stationarity windows: at least this long (s), …
    pub window_s: f64,
    /// … at least this many periods of the fixed point's slowest oscillation, …
    pub window_periods: f64,
    /// … and at least this many section crossings.
    pub window_crossings: usize,
    /// Consecutive windows the trend test looks at.
    pub stationary_windows: usize,
    /// A drift of a window statistic over the tested windows below this fraction of the
    /// signal's amplitude passes the trend test whatever its significance.
    pub drift_rel: f64,
    /// Longest transient (s): after it the measurement starts even if not stationary (and
    /// the point is then at best `undecided`).
    pub t_transient_max: f64,

    /// Scaled distance under which two section points are the same.
    pub section_tol: f64,
    /// Longest period (in crossings) still called `periodic`.
    pub max_period: usize,
    /// Longest period (in crossings) looked for; longer cycles are `long_periodic` by exponents.
    pub max_long_period: usize,
    /// Largest error of the Floquet multipliers with which a cycle is accepted: their change
    /// between the certificate's two tolerances (`classify::certify`).
    pub floquet_error_max: f64,
    /// The Newton certificate of a cycle (`classify::certify`): a near-repeat of the section
    /// within this scaled distance seeds Newton's method, …
    #[serde(skip_serializing_if = "unchanged::shoot_seed_tol")]
    pub shoot_seed_tol: f64,
    /// … which has converged when the scaled residual is at most this, …
    #[serde(skip_serializing_if = "unchanged::shoot_tol")]
    pub shoot_tol: f64,
    /// … at `rtol` times this; the cycle is confirmed at `rtol` times its square, where its
    /// crossings must be the same, its period within `shoot_period_rel`, its multipliers within
    /// `floquet_error_max` and it stable by that margin.
    #[serde(skip_serializing_if = "unchanged::shoot_rtol_factor")]
    pub shoot_rtol_factor: f64,
    #[serde(skip_serializing_if = "unchanged::shoot_period_rel")]
    pub shoot_period_rel: f64,
    /// The seed tolerance of a second try, made only where the exponents say `long_periodic`
    /// and the 0–1 test alone says chaotic: a stable cycle whose section scatters about it
    /// because a slow passage amplifies the integrator's error (docs/long-cycle.md). The
    /// trajectory must then stay within this median distance of the certified cycle.
    #[serde(skip_serializing_if = "unchanged::shoot_scatter_tol")]
    pub shoot_scatter_tol: f64,
    /// Near-repeats tried, the shortest lags first.
    #[serde(skip_serializing_if = "unchanged::shoot_candidates")]
    pub shoot_candidates: usize,
    /// Try the certificate at the end of every stationarity window of the transient, and
    /// decide there when it holds.
    #[serde(skip_serializing_if = "unchanged::certify_early")]
    pub certify_early: bool,
    /// A certified stable cycle the trajectory is still far from is followed
    /// (`classify::spiral`) and accepted once its leading multiplier predicts a shrink of
    /// the distance by `spiral_shrink` and the observed shrink's logarithm is within
    /// `spiral_rel` of the predicted one; while it is followed, a stationary transient goes
    /// on (up to `t_transient_max`). `spiral_shrink` = 0 turns this off.
    #[serde(skip_serializing_if = "unchanged::spiral_shrink")]
    pub spiral_shrink: f64,
    #[serde(skip_serializing_if = "unchanged::spiral_rel")]
    pub spiral_rel: f64,

    /// Non-trivial Lyapunov exponents computed (the zero is exact, on top of these).
    pub k: usize,
    /// Tangent transient before exponents are counted (s).
    pub tangent_transient: f64,
    /// Block length for the standard errors (s).
    pub block_s: f64,
    /// Batches of blocks for the standard errors (batch means).
    pub n_batches: usize,
    /// First and last decision horizon (s of measured time); the horizons in between double.
    pub lyap_min_s: f64,
    pub lyap_max_s: f64,
    /// Two-sided false-call probability of the whole sequential test, shared out over the
    /// horizons (Bonferroni).
    pub alpha: f64,
    /// Exponents within this of 0 (1/s) count as zero.
    pub zero_tol: f64,
    /// A positive exponent below this (1/s) is marginal chaos; above, chaos.
    pub marginal_max: f64,
    /// Largest flow-direction defect rate (1/s) with which exponents decide a class: a bias
    /// of this size in an exponent would move the zero/positive boundary at `zero_tol` by a
    /// fifth. Above it the measurement is repeated with every tolerance divided by
    /// `recheck_factor`, at most `max_escalations` times.
    pub defect_max: f64,
    pub max_escalations: usize,
    /// Restarts of the measurement allowed when the attractor changes.
    pub max_restarts: usize,

    /// 0–1 test on the section series: shortest series it decides on, and the series cap.
    pub zero_one_min_points: usize,
    pub zero_one_max_points: usize,
    /// `K` at or above this is chaotic, at or below `zero_one_regular` regular, when the
    /// interquartile range over the frequencies is at most `zero_one_iqr_max`.
    pub zero_one_chaotic: f64,
    pub zero_one_regular: f64,
    pub zero_one_iqr_max: f64,
    /// Power spectrum of F: samples per mean crossing interval and segment length.
    pub psd_samples_per_crossing: f64,
    pub psd_segment: usize,
    /// Broadband fraction below which the spectrum is lines, above which broadband.
    pub broadband_lines: f64,
    pub broadband_chaotic: f64,
    /// Weighted Birkhoff averages of the section points since the measurement started
    /// (`peel_lyapunov::birkhoff`): super-convergent when the least digits of convergence
    /// reach `birkhoff_torus_digits` (and did not fall from N/2 to N), slow at or below
    /// `birkhoff_chaos_digits` (and not growing by a digit from N/2 to N), no verdict below
    /// `birkhoff_min_points` points per half. The torus digits sit below what the section
    /// points' own accuracy allows at the default tolerances and far above what chaos
    /// reaches (about `log10 √N`, 2–3 digits at the sizes measured).
    #[serde(skip_serializing_if = "unchanged::birkhoff_torus_digits")]
    pub birkhoff_torus_digits: f64,
    #[serde(skip_serializing_if = "unchanged::birkhoff_chaos_digits")]
    pub birkhoff_chaos_digits: f64,
    #[serde(skip_serializing_if = "unchanged::birkhoff_min_points")]
    pub birkhoff_min_points: usize,
    /// Whether super-convergence decides `quasi_periodic` at a look whose leading non-trivial
    /// exponent's confidence interval contains 0 (the torus certificate); off, the exponents
    /// alone decide and the Birkhoff digits are only a second indicator.
    #[serde(skip_serializing_if = "unchanged::torus_certificate")]
    pub torus_certificate: bool,

    /// Non-periodic verdicts are re-checked with every tolerance divided by this (0: no
    /// re-check).
    pub recheck_factor: f64,
    /// Safety net on wall time per point (s).
    pub wall_budget_s: f64,
}

/// `method`'s schema: the names `Method` reads (peel-solver does not derive schemas).
fn method_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
    let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
    schemars::json_schema!({"type": "string", "enum": names, "default": Method::default().name()})
}

/// The integrator of recorded settings that leave it out (see `integrator`).
fn recorded_default_integrator() -> Integrator {
    Integrator::Rosenbrock
}

/// `integrator`'s schema: the names it reads, and the default of what a user writes.
fn integrator_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
    schemars::json_schema!({"type": "string", "enum": ["ndf", "rosenbrock"], "default": "ndf"})
}

impl Default for ClassifierSettings {
    fn default() -> Self {
        ClassifierSettings {
            method: Method::Rodas4,
            integrator: Integrator::Ndf,
            rtol: 1e-8,
            atol: 1e-10,
            tangent_tol: 1e-6,
            tangent_growth_cap: Some(0.5),
            starts: vec![
                StartKind::FixedPoint,
                StartKind::Slip,
                StartKind::Stick,
                StartKind::SlipSteadyRoll,
            ],
            perturb: 0.01,
            attractor_rel: 0.01,
            attractor_z: 5.0,
            fixed_point_t: 50.0,
            fixed_point_t_max: 2000.0,
            fixed_point_tol: 1e-6,
            window_s: 20.0,
            window_periods: 50.0,
            window_crossings: 200,
            stationary_windows: 5,
            drift_rel: 2e-3,
            t_transient_max: 2000.0,
            section_tol: 1e-5,
            max_period: 8,
            max_long_period: 200,
            floquet_error_max: 0.05,
            shoot_seed_tol: 1e-3,
            shoot_tol: 1e-6,
            shoot_rtol_factor: 0.1,
            shoot_period_rel: 1e-3,
            shoot_scatter_tol: 0.1,
            shoot_candidates: 3,
            certify_early: true,
            spiral_shrink: 2.0,
            spiral_rel: 0.1,
            k: 2,
            tangent_transient: 10.0,
            block_s: 10.0,
            n_batches: 10,
            lyap_min_s: 200.0,
            lyap_max_s: 6400.0,
            alpha: 2.7e-3,
            zero_tol: 0.01,
            marginal_max: 0.1,
            defect_max: 2e-3,
            max_escalations: 1,
            max_restarts: 3,
            zero_one_min_points: 2000,
            zero_one_max_points: 50_000,
            zero_one_chaotic: 0.75,
            zero_one_regular: 0.25,
            zero_one_iqr_max: 0.25,
            psd_samples_per_crossing: 16.0,
            psd_segment: 4096,
            broadband_lines: 1e-2,
            broadband_chaotic: 3e-2,
            birkhoff_torus_digits: 10.0,
            birkhoff_chaos_digits: 4.0,
            birkhoff_min_points: 200,
            torus_certificate: true,
            recheck_factor: 10.0,
            wall_budget_s: 14400.0,
        }
    }
}

impl ClassifierSettings {
    /// The Birkhoff verdict's thresholds.
    pub fn birkhoff_thresholds(&self) -> Thresholds {
        Thresholds {
            torus_digits: self.birkhoff_torus_digits,
            chaos_digits: self.birkhoff_chaos_digits,
            min_n: self.birkhoff_min_points,
        }
    }

    pub(crate) fn solver_config(&self) -> RodasConfig {
        RodasConfig::default()
            .with_method(self.method)
            .with_rtol(self.rtol)
            .with_atol(self.atol)
            .with_tangent_tol(self.tangent_tol, self.tangent_tol)
            .with_tangent_growth_cap(self.tangent_growth_cap)
            // The horizons and `wall_budget_s` bound the work; the solver's own step cap
            // (1e9) would end a long measurement at a tight tolerance early: at rtol 1e-9,
            // (1e-3, 1e-4, 1) takes 2.3e5 steps per second and reaches it at 4300 s.
            .with_max_steps(u64::MAX)
    }

    /// The decision horizons: `lyap_min_s`, doubling, up to and including `lyap_max_s`.
    pub fn horizons(&self) -> Vec<f64> {
        let mut h = vec![];
        let mut t = self.lyap_min_s;
        while t < self.lyap_max_s * (1.0 - 1e-9) {
            h.push(t);
            t *= 2.0;
        }
        h.push(self.lyap_max_s);
        h
    }

    /// The same settings with every tolerance divided by `recheck_factor`.
    pub(crate) fn tightened(&self) -> ClassifierSettings {
        let f = self.recheck_factor;
        ClassifierSettings {
            rtol: self.rtol / f,
            atol: self.atol / f,
            tangent_tol: self.tangent_tol / f,
            ..self.clone()
        }
    }

    /// A one-line description of the first field out of range, if any.
    pub fn invalid(&self) -> Option<String> {
        let pos = |x: f64| x.is_finite() && x > 0.0;
        let checks: [(&str, bool); 24] = [
            (
                "starts",
                self.starts.iter().all(|&k| {
                    matches!(
                        k,
                        StartKind::FixedPoint
                            | StartKind::Slip
                            | StartKind::Stick
                            | StartKind::SlipSteadyRoll
                    )
                }),
            ),
            ("attractor_rel", self.attractor_rel >= 0.0),
            ("attractor_z", self.attractor_z >= 0.0),
            ("rtol", pos(self.rtol)),
            ("atol", pos(self.atol)),
            ("tangent_tol", pos(self.tangent_tol)),
            ("window_s", pos(self.window_s)),
            ("block_s", pos(self.block_s)),
            ("lyap_min_s", pos(self.lyap_min_s)),
            (
                "lyap_max_s",
                self.lyap_max_s >= self.lyap_min_s && self.lyap_max_s.is_finite(),
            ),
            ("alpha", self.alpha > 0.0 && self.alpha < 1.0),
            ("shoot_seed_tol", pos(self.shoot_seed_tol)),
            (
                "shoot_scatter_tol",
                pos(self.shoot_scatter_tol) && self.shoot_scatter_tol >= self.shoot_seed_tol,
            ),
            ("shoot_tol", pos(self.shoot_tol)),
            (
                "shoot_rtol_factor",
                self.shoot_rtol_factor > 0.0 && self.shoot_rtol_factor <= 1.0,
            ),
            ("shoot_period_rel", pos(self.shoot_period_rel)),
            (
                "spiral_shrink",
                self.spiral_shrink == 0.0 || self.spiral_shrink > 1.0,
            ),
            ("spiral_rel", pos(self.spiral_rel)),
            ("stationary_windows", self.stationary_windows >= 3),
            ("n_batches", self.n_batches >= 2),
            (
                "birkhoff_torus_digits",
                self.birkhoff_torus_digits > self.birkhoff_chaos_digits,
            ),
            ("birkhoff_min_points", self.birkhoff_min_points >= 4),
            ("k", self.k >= 1 && self.k <= 3),
            (
                "recheck_factor",
                self.recheck_factor == 0.0 || self.recheck_factor > 1.0,
            ),
        ];
        checks
            .iter()
            .find(|c| !c.1)
            .map(|c| format!("classifier setting `{}` is out of range", c.0))
    }
}

impl ClassifierSettings {
    /// Reads a settings file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, SweepError> {
        let path = path.as_ref();
        Self::from_json_str(&read_text(path)?, path)
    }

    /// Parses settings; `origin` names them in error messages.
    pub fn from_json_str(text: &str, origin: impl AsRef<Path>) -> Result<Self, SweepError> {
        let path = origin.as_ref();
        parse_settings(path, "", &parse_json(text, path)?)
    }
}

/// Deserialises the settings object `v`, found at `prefix` of the file at `path` (`""` for
/// a whole file), naming the offending key when one can be found.
pub(crate) fn parse_settings(
    path: &Path,
    prefix: &str,
    v: &Value,
) -> Result<ClassifierSettings, SweepError> {
    let at = if prefix.is_empty() {
        "(top level)"
    } else {
        prefix
    };
    let obj = object(path, at, v)?;
    let mut v = v.clone();
    if let Value::Object(o) = &mut v {
        o.entry("integrator").or_insert_with(|| {
            serde_json::to_value(ClassifierSettings::default().integrator).unwrap_or(Value::Null)
        });
    }
    match serde_json::from_value::<ClassifierSettings>(v) {
        Ok(s) => Ok(s),
        Err(e) => {
            // The settings have serde defaults, so each key can be tried alone to find the
            // one that fails.
            for (k, val) in obj {
                let mut one = Map::new();
                one.insert(k.clone(), val.clone());
                if let Err(e1) = serde_json::from_value::<ClassifierSettings>(Value::Object(one)) {
                    return Err(field_err(path, join(prefix, k), e1.to_string()));
                }
            }
            Err(field_err(path, at, e.to_string()))
        }
    }
}

/// The settings added after the committed grids were written are serialized only where they
/// differ from their defaults (as `method` and `integrator` are), so that a definition written
/// before them reads back with the fingerprint it was stored with.
mod unchanged {
    use super::{ClassifierSettings, Integrator};

    pub(super) fn rosenbrock(x: &Integrator) -> bool {
        *x == Integrator::Rosenbrock
    }

    pub(super) fn shoot_seed_tol(x: &f64) -> bool {
        *x == ClassifierSettings::default().shoot_seed_tol
    }

    pub(super) fn shoot_tol(x: &f64) -> bool {
        *x == ClassifierSettings::default().shoot_tol
    }

    pub(super) fn shoot_rtol_factor(x: &f64) -> bool {
        *x == ClassifierSettings::default().shoot_rtol_factor
    }

    pub(super) fn shoot_period_rel(x: &f64) -> bool {
        *x == ClassifierSettings::default().shoot_period_rel
    }

    pub(super) fn shoot_scatter_tol(x: &f64) -> bool {
        *x == ClassifierSettings::default().shoot_scatter_tol
    }

    pub(super) fn spiral_shrink(x: &f64) -> bool {
        *x == ClassifierSettings::default().spiral_shrink
    }

    pub(super) fn spiral_rel(x: &f64) -> bool {
        *x == ClassifierSettings::default().spiral_rel
    }

    pub(super) fn shoot_candidates(x: &usize) -> bool {
        *x == ClassifierSettings::default().shoot_candidates
    }

    pub(super) fn certify_early(x: &bool) -> bool {
        *x == ClassifierSettings::default().certify_early
    }

    pub(super) fn birkhoff_torus_digits(x: &f64) -> bool {
        *x == ClassifierSettings::default().birkhoff_torus_digits
    }

    pub(super) fn birkhoff_chaos_digits(x: &f64) -> bool {
        *x == ClassifierSettings::default().birkhoff_chaos_digits
    }

    pub(super) fn birkhoff_min_points(x: &usize) -> bool {
        *x == ClassifierSettings::default().birkhoff_min_points
    }

    pub(super) fn torus_certificate(x: &bool) -> bool {
        *x == ClassifierSettings::default().torus_certificate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn horizons_double_up_to_the_last() {
        let s = ClassifierSettings::default();
        assert_eq!(
            s.horizons(),
            vec![200.0, 400.0, 800.0, 1600.0, 3200.0, 6400.0]
        );
        let s = ClassifierSettings {
            lyap_min_s: 150.0,
            lyap_max_s: 500.0,
            ..s
        };
        assert_eq!(s.horizons(), vec![150.0, 300.0, 500.0]);
        let s = ClassifierSettings {
            lyap_max_s: 150.0,
            ..s
        };
        assert_eq!(s.horizons(), vec![150.0]);
        assert!(s.invalid().is_none());
        assert!(ClassifierSettings { k: 4, ..s }
            .invalid()
            .unwrap()
            .contains("`k`"));
    }

    /// What a user writes without `integrator` gets the NDF; recorded settings without it
    /// (every record written while Rosenbrock was the default) are Rosenbrock ones, and the
    /// Rosenbrock choice is still left out when written, so their fingerprints stay.
    #[test]
    fn a_missing_integrator_is_the_ndf_when_written_and_rosenbrock_when_recorded() {
        let user = ClassifierSettings::from_json_str("{}", "s.json").unwrap();
        assert_eq!(user.integrator, Integrator::Ndf);
        assert_eq!(user, ClassifierSettings::default());
        let recorded: ClassifierSettings = serde_json::from_str("{}").unwrap();
        assert_eq!(recorded.integrator, Integrator::Rosenbrock);
        let explicit =
            ClassifierSettings::from_json_str(r#"{"integrator": "rosenbrock"}"#, "s.json").unwrap();
        let v = serde_json::to_value(&explicit).unwrap();
        assert!(v.get("integrator").is_none(), "{v}");
        let back: ClassifierSettings = serde_json::from_value(v).unwrap();
        assert_eq!(back, explicit);
        let v = serde_json::to_value(&user).unwrap();
        assert_eq!(v["integrator"], "ndf");
        let back: ClassifierSettings = serde_json::from_value(v).unwrap();
        assert_eq!(back, user);
    }
}
