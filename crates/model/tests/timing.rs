//! A rough microbenchmark of the hot paths; ignored by default. Run with
//! `cargo test --release -p peel-model --test timing -- --ignored --nocapture`.

use peel_model::{Params, Problem, TapeModel};
use std::hint::black_box;
use std::time::Instant;

/// Nanoseconds this thread spent on a CPU (Linux's schedstat), so that other processes
/// competing for the cores do not inflate the figures; wall-clock time elsewhere.
fn cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

fn ns_per_call(n: u32, mut body: impl FnMut(u32)) -> f64 {
    for i in 0..n / 10 {
        body(i);
    }
    let (t, c) = (Instant::now(), cpu_ns());
    for i in 0..n {
        body(i);
    }
    let ns = match (c, cpu_ns()) {
        (Some(a), Some(b)) => (b - a) as f64,
        _ => t.elapsed().as_nanos() as f64,
    };
    ns / f64::from(n)
}

#[test]
#[ignore = "timing; run in release"]
fn hot_path_timing() {
    let model = TapeModel::new(Params::new(1e-3, 1e-2, 1.0).unwrap()).unwrap();
    // Vary the state a little so nothing is hoisted out of the loop.
    let state = |i: u32| {
        let t = f64::from(i % 1000) * 1e-3;
        [0.1 * t - 0.05, 10.0 + t, 0.25 + 0.01 * t, 0.5 + 5.0 * t]
    };
    let n = 2_000_000;
    let rhs = ns_per_call(n, |i| {
        let mut dy = [0.0; 4];
        model.rhs_inplace(black_box(&state(i)), &mut dy).unwrap();
        black_box(dy);
    });
    let jac = ns_per_call(n, |i| {
        let mut j = [[0.0; 4]; 4];
        model
            .jacobian_inplace(black_box(&state(i)), &mut j)
            .unwrap();
        black_box(j);
    });
    let dj = ns_per_call(n / 4, |i| {
        let mut d = [[[0.0; 4]; 4]; 4];
        model
            .jacobian_derivative_inplace(black_box(&state(i)), &mut d)
            .unwrap();
        black_box(d);
    });
    let trace = ns_per_call(n, |i| {
        black_box(model.jacobian_trace(black_box(&state(i))).unwrap());
    });
    let force = ns_per_call(n, |i| {
        black_box(model.force().value(black_box(state(i)[3])).unwrap());
    });
    println!(
        "rhs {rhs:.1} ns, jacobian {jac:.1} ns, jacobian derivative {dj:.1} ns, trace {trace:.1} ns, f {force:.1} ns"
    );
}
