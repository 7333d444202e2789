//! `--method`: the computing commands run Rodas4 (the default) or Rodas5P, and refuse any
//! other name with a usage error.

mod common;

use common::{peel, stderr, stdout};
use serde_json::Value;

fn simulate(method: &str) -> Value {
    let o = peel(&[
        "simulate",
        "-I",
        "1e-2",
        "-m",
        "0.1",
        "-V",
        "4",
        "--t-end",
        "2",
        "--rtol",
        "1e-10",
        "--atol",
        "1e-12",
        "--json",
        "-o",
        "/dev/null",
        "--method",
        method,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_str(&stdout(&o)).unwrap()
}

/// On the paper's cycle (1e-2, 0.1, 4), 2 s at rtol 1e-10: both methods end in the same state
/// (to 1e-7 of each component's size; the cycle attracts, so the errors do not grow) and
/// Rodas5P takes fewer steps.
#[test]
fn both_methods_agree_and_rodas5p_takes_fewer_steps() {
    let (a, b) = (simulate("rodas4"), simulate("rodas5p"));
    let (ya, yb) = (
        a["final_state"].as_array().unwrap(),
        b["final_state"].as_array().unwrap(),
    );
    for (x, y) in ya.iter().zip(yb) {
        let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
        assert!((x - y).abs() <= 1e-7 * x.abs().max(1.0), "{ya:?} vs {yb:?}");
    }
    let steps = |v: &Value| v["stats"]["n_accepted"].as_u64().unwrap();
    assert!(
        steps(&b) < steps(&a),
        "rodas5p {} vs rodas4 {}",
        steps(&b),
        steps(&a)
    );
}

#[test]
fn an_unknown_method_is_a_usage_error() {
    let o = peel(&[
        "simulate", "-I", "1e-2", "-m", "0.1", "-V", "4", "--method", "rk4",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("rk4") && e.contains("rodas5p"), "{e}");
}
