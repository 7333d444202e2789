//! One point classified under guard: the one place a classifier's panic becomes a failed
//! record, the record gets its point's parameters bit for bit and the call's wall time, and
//! a number JSON cannot hold is caught before it reaches a file.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

use peel_model::Params;

use crate::classifier::Classifier;
use crate::{Class, ClassifierSettings, ClassifyError, PointResult};

/// Classifies `p` by `classifier`: a panic becomes a failed record, the parameters are the
/// point's bit for bit, `wall_s` is the time the call took, and the record is
/// [`json_safe`].
pub(crate) fn classify_point(
    classifier: &dyn Classifier,
    p: &Params,
    settings: &ClassifierSettings,
    seed: Option<[f64; 4]>,
) -> PointResult {
    let start = Instant::now();
    let out = catch_unwind(AssertUnwindSafe(|| classifier.classify(p, settings, seed)));
    let wall = start.elapsed().as_secs_f64();
    let mut r = out
        .unwrap_or_else(|payload| failed_record(p, settings, ClassifyError::from_panic(&*payload)));
    (r.inertia, r.mass, r.velocity) = (p.inertia, p.mass, p.velocity);
    r.wall_s = wall;
    json_safe(r)
}

/// The record of a point that could not be classified.
pub fn failed_record(
    params: &Params,
    settings: &ClassifierSettings,
    error: ClassifyError,
) -> PointResult {
    PointResult {
        class: Class::Failed,
        error: Some(error.into()),
        ..PointResult::empty(params, settings)
    }
}

/// JSON writes a non-finite number as `null`, which would not read back into an `f64`: such
/// a result is recorded as failed, with the offending fields named and cleared.
pub(crate) fn json_safe(mut r: PointResult) -> PointResult {
    let mut bad: Vec<&'static str> = Vec::new();
    let vec_ok = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if !vec_ok(&r.exponents) {
        bad.push("exponents");
        r.exponents.clear();
    }
    if !vec_ok(&r.stderr) {
        bad.push("stderr");
        r.stderr.clear();
    }
    for (name, x) in [
        ("t_transient", &mut r.t_transient),
        ("t_measured", &mut r.t_measured),
        ("wall_s", &mut r.wall_s),
    ] {
        if !x.is_finite() {
            bad.push(name);
            *x = 0.0;
        }
    }
    for (name, x) in [
        ("period", &mut r.period),
        ("liouville_mismatch", &mut r.liouville_mismatch),
    ] {
        if x.is_some_and(|v| !v.is_finite()) {
            bad.push(name);
            *x = None;
        }
    }
    if r.flow_tangent_defect.is_some_and(|d| {
        ![d.rate, d.max_relative, d.rms_relative, d.flow_norm_rate]
            .iter()
            .all(|x| x.is_finite())
    }) {
        bad.push("flow_tangent_defect");
        r.flow_tangent_defect = None;
    }
    drop_evidence_numbers_if_unsafe(&mut r);
    if bad.is_empty() {
        return r;
    }
    let error = ClassifyError::NonFinite {
        fields: bad,
        class: r.class,
        earlier: r.error.take().map(|e| e.message),
    };
    r.class = Class::Failed;
    r.error = Some(error.into());
    r
}

/// The evidence is detail: a number in it that JSON cannot hold drops its numbers (the
/// chain of evidence in words stays) rather than the point.
fn drop_evidence_numbers_if_unsafe(r: &mut PointResult) {
    let round_trips = serde_json::to_value(&r.evidence)
        .ok()
        .and_then(|v| serde_json::from_value::<crate::classify::Evidence>(v).ok())
        .is_some();
    if !round_trips {
        let mut chain = std::mem::take(&mut r.evidence.chain);
        chain.push("(the evidence held non-finite numbers; they were dropped)".into());
        r.evidence = crate::classify::Evidence {
            chain,
            ..Default::default()
        };
    }
}
