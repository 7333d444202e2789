//! Which QR exponent is the flow's zero? The flow direction f(y(t)) is the covariant
//! Lyapunov vector of the zero exponent, and the covariant vector of exponent λ_j lies in
//! span(Q_1 … Q_j) of the QR (backward Gram–Schmidt) vectors (Ginelli et al., PRL 99,
//! 130601, 2007). So with k = 2 columns: if λ2 is the zero, f(y) ∈ span(Q1, Q2) once the
//! tangents have converged and the residual |f − Q Qᵀ f| / |f| goes to 0; if the zero is λ3
//! (λ2 > 0, two positive exponents), the residual stays O(1).
//!
//! `cargo run --release -p peel-lyapunov --example flow_direction -- I m V [T]`
//! (rtol 1e-8; 100 s state transient, 50 s tangent transient, then T s, default 200).

use peel_lyapunov::Tracker;
use peel_model::{Params, TapeModel};
use peel_solver::{Config, Problem, Rodas, StepOutcome};

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().expect("numbers: I m V [T]"))
        .collect();
    assert!(a.len() >= 3, "usage: flow_direction I m V [T]");
    let t_meas = a.get(3).copied().unwrap_or(200.0);
    let model = TapeModel::new(Params::new(a[0], a[1], a[2]).expect("parameters")).expect("model");
    let cfg = Config::default().with_rtol(1e-8).with_atol(1e-10);
    let mut y0 = model.fixed_point();
    y0[3] *= 1.01;
    let mut s = Rodas::new(&model, cfg.clone(), 0.0, y0).expect("solver");
    let y = s.integrate_to(100.0).expect("transient");
    let solver = Rodas::new(&model, cfg, 0.0, y).expect("solver");
    let mut tr = Tracker::new(solver, 2, 0.0, f64::INFINITY).expect("tracker");
    tr.set_stop_time(50.0).expect("stop");
    while tr.step().expect("tangent transient") != StepOutcome::ReachedStop {}
    tr.start_measuring();
    tr.set_stop_time(50.0 + t_meas).expect("stop");
    // Time-weighted mean of the residual, and its distribution over sampled steps.
    let (mut wsum, mut tsum) = (0.0, 0.0);
    let mut samples = Vec::new();
    let mut f = [0.0; 4];
    let mut t_prev = tr.solver().t();
    loop {
        let out = tr.step().expect("step");
        let t = tr.solver().t();
        model.rhs_inplace(tr.solver().y(), &mut f).expect("rhs");
        let nf = f.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut res = f;
        for q in tr.solver().tangents() {
            let d: f64 = q.iter().zip(&f).map(|(a, b)| a * b).sum();
            for i in 0..4 {
                res[i] -= d * q[i];
            }
        }
        let r = res.iter().map(|x| x * x).sum::<f64>().sqrt() / nf;
        wsum += r * (t - t_prev);
        tsum += t - t_prev;
        t_prev = t;
        samples.push(r);
        if out == StepOutcome::ReachedStop {
            break;
        }
    }
    samples.sort_by(f64::total_cmp);
    let q = |p: f64| samples[((samples.len() - 1) as f64 * p) as usize];
    let est = tr.estimate();
    println!(
        "(I, m, V) = ({}, {}, {}): λ = {:?} over {:.0} s; residual |f − QQᵀf|/|f|: time mean {:.3e}, \
         step quantiles 10% {:.2e}, 50% {:.2e}, 90% {:.2e}, max {:.2e} ({} steps)",
        a[0], a[1], a[2], est.exponents, tsum, wsum / tsum, q(0.1), q(0.5), q(0.9), q(1.0), samples.len()
    );
}
