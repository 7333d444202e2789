//! Which Lyapunov exponent belongs to the flow direction? Covariant Lyapunov vectors by
//! Ginelli et al., Phys. Rev. Lett. 99, 130601 (2007).
//!
//! Forward: `k` tangent columns, re-orthonormalised every `τ` (`Y = Q R`), the `Q`s and `R`s
//! stored over a window. Backward: a random upper-triangular `C` iterated as
//! `C_{n−1} = R_n⁻¹ C_n` (columns normalised) converges to the coordinates of the covariant
//! vectors in the `Q` basis, `v_j(t_n) = Q_n C_n e_j`, and the log of the column norms removed at
//! each step averages to `λ_j`. The flow direction `f(y)` is the covariant vector of the zero
//! exponent, so the angle between `f` and each `v_j` tells which exponent is the zero, with no
//! assumption on the others: if it is `v_3`, two exponents are positive.
//!
//! `cargo run --release -p peel-lyapunov --example covariant_vectors -- I m V [T] [rtol]`
//! (100 s state transient; 30 s forward transient, a window of T s (default 200), 30 s backward
//! transient; k = 3, τ = 1 ms).

use peel_lyapunov::{initial_tangents, qr::qr_in_place};
use peel_model::{Params, TapeModel};
use peel_solver::{Problem, Rodas, RodasConfig, StepOutcome};

const K: usize = 3;
const TAU: f64 = 1e-3;
const T_FORWARD: f64 = 30.0;
const T_BACKWARD: f64 = 30.0;

/// One re-orthonormalisation: the orthonormal columns and the upper-triangular `R` (row-major).
struct Qr {
    t: f64,
    q: [[f64; 4]; K],
    r: [[f64; K]; K],
    f: [f64; 4],
}

fn qr_full(cols: &mut [[f64; 4]]) -> [[f64; K]; K] {
    let a = cols.to_vec();
    let mut d = [0.0; K];
    qr_in_place(cols, &mut d);
    let mut r = [[0.0; K]; K];
    for i in 0..K {
        for j in i..K {
            r[i][j] = (0..4).map(|n| cols[i][n] * a[j][n]).sum();
        }
    }
    r
}

fn forward(model: &TapeModel, cfg: RodasConfig, y: [f64; 4], t_window: f64) -> Vec<Qr> {
    let mut s = Rodas::new(model, cfg, 0.0, y).expect("solver");
    s.set_tangents(&initial_tangents::<4>(K)).expect("tangents");
    s.set_stop_time(T_FORWARD + t_window + T_BACKWARD)
        .expect("stop");
    let mut out = Vec::new();
    let mut next = TAU;
    loop {
        let step = s.step().expect("step");
        if s.t() >= next || step == StepOutcome::ReachedStop {
            let r = qr_full(s.tangents_mut());
            if s.t() > T_FORWARD {
                let t = s.tangents();
                let mut f = [0.0; 4];
                model.rhs_inplace(s.y(), &mut f).expect("rhs");
                out.push(Qr {
                    t: s.t(),
                    q: [t[0], t[1], t[2]],
                    r,
                    f,
                });
            }
            next = s.t() + TAU;
        }
        if step == StepOutcome::ReachedStop {
            return out;
        }
    }
}

/// `C ← R⁻¹ C` with the columns normalised; returns the log of each column's norm.
fn backward_step(r: &[[f64; K]; K], c: &mut [[f64; K]; K]) -> [f64; K] {
    let mut x = [[0.0; K]; K];
    for j in 0..K {
        for i in (0..=j).rev() {
            let s: f64 = c[i][j] - (i + 1..=j).map(|l| r[i][l] * x[l][j]).sum::<f64>();
            x[i][j] = s / r[i][i];
        }
    }
    let mut logs = [0.0; K];
    for j in 0..K {
        let n = (0..=j).map(|i| x[i][j] * x[i][j]).sum::<f64>().sqrt();
        for row in x.iter_mut().take(j + 1) {
            row[j] /= n;
        }
        logs[j] = n.ln();
    }
    *c = x;
    logs
}

fn angle_to_flow(qr: &Qr, c: &[[f64; K]; K], j: usize) -> f64 {
    let mut v = [0.0; 4];
    for i in 0..=j {
        for n in 0..4 {
            v[n] += c[i][j] * qr.q[i][n];
        }
    }
    let nv = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let nf = qr.f.iter().map(|x| x * x).sum::<f64>().sqrt();
    let cos = (0..4).map(|n| v[n] * qr.f[n]).sum::<f64>() / (nv * nf);
    cos.abs().min(1.0).acos()
}

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().expect("numbers: I m V [T] [rtol]"))
        .collect();
    assert!(a.len() >= 3, "usage: covariant_vectors I m V [T] [rtol]");
    let t_window = a.get(3).copied().unwrap_or(200.0);
    let rtol = a.get(4).copied().unwrap_or(1e-8);
    let model = TapeModel::new(Params::new(a[0], a[1], a[2]).expect("parameters")).expect("model");
    let cfg = RodasConfig::default()
        .with_rtol(rtol)
        .with_atol(rtol * 1e-2);
    let mut s = Rodas::new(&model, cfg.clone(), 0.0, model.perturbed_start(0.01)).expect("solver");
    let y = s.integrate_to(100.0).expect("transient");
    let qrs = forward(&model, cfg, y, t_window);
    let window_end = T_FORWARD + t_window;
    let mut c = [[1.0, 0.3, 0.2], [0.0, 1.0, 0.5], [0.0, 0.0, 1.0]];
    let mut growth = [0.0; K];
    let mut angles: [Vec<f64>; K] = Default::default();
    for n in (1..qrs.len()).rev() {
        let logs = backward_step(&qrs[n].r, &mut c);
        if qrs[n - 1].t <= window_end {
            for j in 0..K {
                growth[j] -= logs[j];
                angles[j].push(angle_to_flow(&qrs[n - 1], &c, j));
            }
        }
    }
    println!(
        "(I, m, V) = ({}, {}, {}), rtol {rtol:e}, window {t_window} s:",
        a[0], a[1], a[2]
    );
    for j in 0..K {
        let v = &mut angles[j];
        v.sort_by(f64::total_cmp);
        let q = |p: f64| v[((v.len() - 1) as f64 * p) as usize];
        println!(
            "  v{}: exponent {:+.4} 1/s; angle to f: 10% {:.2e}, median {:.2e}, 90% {:.2e} rad",
            j + 1,
            growth[j] / t_window,
            q(0.1),
            q(0.5),
            q(0.9)
        );
    }
}
