//! The JSON objects of a fixed point's stability and of a Lyapunov spectrum, as the front
//! ends print and return them (`peel stability --json`, `peel lyapunov --json`, Python's
//! `peel.stability` and `peel.lyapunov`): one definition of their keys for both.

use peel_lyapunov::Spectrum;
use peel_model::Stability;
use serde_json::{json, Value};

/// `fixed_point` (`alpha`, `omega`, `u`, `v`), `eigenvalues` (`[{"re", "im"}]`), `stable`.
pub fn stability(st: &Stability) -> Value {
    let fp = st.fixed_point;
    json!({
        "fixed_point": {"alpha": fp[0], "omega": fp[1], "u": fp[2], "v": fp[3]},
        "eigenvalues": st.eigenvalues,
        "stable": st.stable,
    })
}

/// The spectrum's numbers and the run's wall time (s).
pub fn lyapunov(sp: &Spectrum, wall_s: f64) -> Value {
    let mut v = json!({
        "exponents": sp.exponents, "stderr": sp.stderr, "zero_index": sp.zero_index,
        "trace_mean": sp.trace_mean, "liouville_mismatch": sp.liouville_mismatch,
        "kaplan_yorke": sp.kaplan_yorke, "flow_tangent_defect": sp.flow_defect,
        "t_measured": sp.t_measured, "stats": sp.stats, "wall_s": wall_s,
    });
    // Only when the last exponent was taken from the trace: its index of the exponent taken from the trace of J.
    if let Some(i) = sp.from_trace {
        v["from_trace"] = json!(i);
    }
    v
}
