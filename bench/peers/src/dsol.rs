//! diffsol runs: state only (`integrate`) and state + one tangent vector (`lyapunov`), with the
//! closure API (`OdeBuilder::rhs_implicit`), nalgebra dense matrices and LU. diffsol takes the
//! Jacobian as its action `J(x) v`; the closures below compute the analytic `J(x)` and multiply.

use crate::model::Tape;
use crate::Work;
use diffsol::{NalgebraLU, NalgebraMat, OdeBuilder, OdeSolverMethod, OdeSolverStopReason, Vector};
use peel_model::{Problem, TapeModel};
use std::cell::Cell;

type M = NalgebraMat<f64>;
type LS = NalgebraLU<f64>;

/// A right-hand side and its Jacobian on slices.
pub trait Rhs {
    fn rhs(&self, y: &[f64], dy: &mut [f64]);
    fn jacobian(&self, y: &[f64]) -> [[f64; 4]; 4];
}

impl Rhs for Tape {
    #[inline]
    fn rhs(&self, y: &[f64], dy: &mut [f64]) {
        Tape::rhs(self, y, dy)
    }
    #[inline]
    fn jacobian(&self, y: &[f64]) -> [[f64; 4]; 4] {
        Tape::jacobian(self, y)
    }
}

/// peel-model's own right-hand side and Jacobian (NaN outside the domain).
pub struct PeelRhs<'a>(pub &'a TapeModel);

impl Rhs for PeelRhs<'_> {
    #[inline]
    fn rhs(&self, y: &[f64], dy: &mut [f64]) {
        let x = [y[0], y[1], y[2], y[3]];
        let mut d = [f64::NAN; 4];
        let _ = self.0.rhs_inplace(&x, &mut d);
        dy[..4].copy_from_slice(&d);
    }
    #[inline]
    fn jacobian(&self, y: &[f64]) -> [[f64; 4]; 4] {
        let x = [y[0], y[1], y[2], y[3]];
        let mut j = [[f64::NAN; 4]; 4];
        let _ = self.0.jacobian_inplace(&x, &mut j);
        j
    }
}

#[inline]
fn matvec(j: &[[f64; 4]; 4], v: &[f64], out: &mut [f64]) {
    for (row, o) in j.iter().zip(out.iter_mut()) {
        *o = row[0] * v[0] + row[1] * v[1] + row[2] * v[2] + row[3] * v[3];
    }
}

/// Steps a diffsol solver to its stop time.
macro_rules! drive {
    ($solver:expr, $t1:expr) => {{
        let mut s = $solver;
        s.set_stop_time($t1).unwrap();
        loop {
            match s.step().unwrap() {
                OdeSolverStopReason::TstopReached => break,
                OdeSolverStopReason::InternalTimestep => {}
                OdeSolverStopReason::RootFound(..) => unreachable!(),
            }
        }
        let st = s.get_statistics().clone();
        (s.state().y.clone_as_vec(), st)
    }};
}

pub fn integrate<R: Rhs>(
    m: &R,
    tool: &str,
    t0: f64,
    y0: &[f64; 4],
    t1: f64,
    rtol: f64,
    atol: f64,
) -> (Vec<f64>, Work) {
    let y0 = *y0;
    let nfev = Cell::new(0u64);
    let njev = Cell::new(0u64);
    let mut problem = OdeBuilder::<M>::new()
        .t0(t0)
        .rtol(rtol)
        .atol([atol; 4])
        .rhs_implicit(
            |x, _p, _t, y| {
                nfev.set(nfev.get() + 1);
                m.rhs(x, y)
            },
            |x, _p, _t, v, y| {
                njev.set(njev.get() + 1);
                matvec(&m.jacobian(x), v, y)
            },
        )
        .init(move |_p, _t, y| y.copy_from_slice(&y0), 4)
        .build()
        .unwrap();
    // diffsol stops after 5000 steps by default; everything else stays at its defaults.
    problem.ode_options.max_number_timesteps = usize::MAX;
    let (y, st) = match tool {
        "diffsol-bdf" => drive!(problem.bdf::<LS>().unwrap(), t1),
        "diffsol-trbdf2" => drive!(problem.tr_bdf2::<LS>().unwrap(), t1),
        "diffsol-esdirk34" => drive!(problem.esdirk34::<LS>().unwrap(), t1),
        other => panic!("unknown tool {other}"),
    };
    let work = Work {
        steps: st.number_of_steps as u64,
        attempts: (st.number_of_steps
            + st.number_of_error_test_failures
            + st.number_of_nonlinear_solver_fails) as u64,
        nfev: nfev.get(),
        // Jacobian-vector products (diffsol assembles the 4x4 Jacobian from 4 of them).
        njev: njev.get(),
        nlu: st.number_of_linear_solver_setups as u64,
    };
    (y, work)
}

/// Result of a Lyapunov run: the `k` leading exponents and their standard errors.
#[derive(Debug)]
pub struct LyapOut {
    pub lambdas: Vec<f64>,
    pub stderrs: Vec<f64>,
    pub steps: u64,
    pub attempts: u64,
}

/// Gram–Schmidt of the `k` columns stored after the state in `y` (modified, in order): the
/// columns become orthonormal and the logs of the removed norms are returned.
fn gram_schmidt(y: &mut [f64], k: usize) -> Vec<f64> {
    let mut logs = Vec::with_capacity(k);
    for c in 0..k {
        for p in 0..c {
            let d: f64 = (0..4).map(|i| y[4 + 4 * c + i] * y[4 + 4 * p + i]).sum();
            for i in 0..4 {
                y[4 + 4 * c + i] -= d * y[4 + 4 * p + i];
            }
        }
        let n = (0..4).map(|i| y[4 + 4 * c + i].powi(2)).sum::<f64>().sqrt();
        for i in 0..4 {
            y[4 + 4 * c + i] /= n;
        }
        logs.push(n.ln());
    }
    logs
}

/// Mean and standard error of `logs` (one row per interval `tau`) from `n_blocks` block means.
fn block_stats(logs: &[f64], tau: f64, n_blocks: usize) -> (f64, f64) {
    let per_block = (logs.len() / n_blocks).max(1);
    let lambda = logs.iter().sum::<f64>() / (logs.len() as f64 * tau);
    let blocks: Vec<f64> = logs
        .chunks(per_block)
        .map(|c| c.iter().sum::<f64>() / (c.len() as f64 * tau))
        .collect();
    let nb = blocks.len() as f64;
    let mean = blocks.iter().sum::<f64>() / nb;
    let var = blocks.iter().map(|b| (b - mean).powi(2)).sum::<f64>() / (nb - 1.0);
    (lambda, (var / nb).sqrt())
}

/// The `k` leading exponents from the `4 + 4k`-variable system `x' = f(x)`, `w_c' = J(x) w_c`,
/// re-orthonormalising the columns every `tau` by Gram–Schmidt (Benettin et al. 1980):
/// `λ_c = Σ log r_c(t_j) / T` over the measured window, with standard errors from `n_blocks`
/// block means. The Newton matrix of the augmented system needs `∂(J(x) w)/∂x`, taken here by
/// a forward difference of the analytic `J` (the solvers only need it approximately; the
/// tangents themselves are integrated exactly).
#[allow(clippy::too_many_arguments)]
pub fn lyapunov<R: Rhs>(
    m: &R,
    tool: &str,
    t0: f64,
    y0: &[f64; 4],
    w0: &[[f64; 4]],
    t_transient: f64,
    t_measure: f64,
    tau: f64,
    n_blocks: usize,
    rtol: f64,
    atol: f64,
    tangent_tol: f64,
) -> LyapOut {
    let k = w0.len();
    let n = 4 + 4 * k;
    let mut z0 = vec![0.0; n];
    z0[..4].copy_from_slice(y0);
    for (c, w) in w0.iter().enumerate() {
        z0[4 + 4 * c..8 + 4 * c].copy_from_slice(w);
    }
    let mut atols = vec![atol; n];
    atols[4..].fill(tangent_tol);
    let mut problem = OdeBuilder::<M>::new()
        .t0(t0)
        .rtol(rtol)
        .atol(atols)
        .rhs_implicit(
            move |z, _p, _t, dz| {
                m.rhs(&z[..4], &mut dz[..4]);
                let j = m.jacobian(&z[..4]);
                for c in 0..k {
                    let r = 4 + 4 * c..8 + 4 * c;
                    matvec(&j, &z[r.clone()], &mut dz[r]);
                }
            },
            move |z, _p, _t, v, out| {
                let x = &z[..4];
                let j = m.jacobian(x);
                matvec(&j, &v[..4], &mut out[..4]);
                for c in 0..k {
                    let r = 4 + 4 * c..8 + 4 * c;
                    matvec(&j, &v[r.clone()], &mut out[r]);
                }
                let nv = v[..4].iter().map(|a| a * a).sum::<f64>().sqrt();
                if nv > 0.0 || nv.is_nan() {
                    let nx = x.iter().map(|a| a * a).sum::<f64>().sqrt();
                    let eps = 1.5e-8 * nx.max(1.0) / nv;
                    let xp = [
                        x[0] + eps * v[0],
                        x[1] + eps * v[1],
                        x[2] + eps * v[2],
                        x[3] + eps * v[3],
                    ];
                    let jp = m.jacobian(&xp);
                    for c in 0..k {
                        let w = &z[4 + 4 * c..8 + 4 * c];
                        let mut a = [0.0; 4];
                        let mut b = [0.0; 4];
                        matvec(&jp, w, &mut a);
                        matvec(&j, w, &mut b);
                        for i in 0..4 {
                            out[4 + 4 * c + i] += (a[i] - b[i]) / eps;
                        }
                    }
                }
            },
        )
        .init(move |_p, _t, y| y.copy_from_slice(&z0), n)
        .build()
        .unwrap();
    // diffsol stops after 5000 steps by default; everything else stays at its defaults.
    problem.ode_options.max_number_timesteps = usize::MAX;
    macro_rules! go {
        ($solver:expr) => {{
            let mut s = $solver;
            let n_tr = (t_transient / tau).round() as usize;
            let n_meas = (t_measure / tau).round() as usize;
            let mut logs: Vec<Vec<f64>> = vec![Vec::with_capacity(n_meas); k];
            for j in 1..=(n_tr + n_meas) {
                s.set_stop_time(t0 + j as f64 * tau).unwrap();
                while s.step().unwrap() != OdeSolverStopReason::TstopReached {}
                let mut y = s.state().y.clone_as_vec();
                let l = gram_schmidt(&mut y, k);
                if j > n_tr {
                    for c in 0..k {
                        logs[c].push(l[c]);
                    }
                }
                // The derivative of the recombined columns is the same recombination of the
                // old derivatives; diffsol restarts its history from (y, dy) after a change.
                let f = m.jacobian(&y[..4]);
                let mut dy = s.state().dy.clone_as_vec();
                for c in 0..k {
                    let r = 4 + 4 * c..8 + 4 * c;
                    matvec(&f, &y[r.clone()], &mut dy[r]);
                }
                let st = s.state_mut();
                for i in 4..n {
                    st.y.set_index(i, y[i]);
                    st.dy.set_index(i, dy[i]);
                }
            }
            let (lambdas, stderrs) = logs.iter().map(|l| block_stats(l, tau, n_blocks)).unzip();
            let st = s.get_statistics();
            LyapOut {
                lambdas,
                stderrs,
                steps: st.number_of_steps as u64,
                attempts: (st.number_of_steps
                    + st.number_of_error_test_failures
                    + st.number_of_nonlinear_solver_fails) as u64,
            }
        }};
    }
    match tool {
        "diffsol-bdf" => go!(problem.bdf::<LS>().unwrap()),
        "diffsol-trbdf2" => go!(problem.tr_bdf2::<LS>().unwrap()),
        "diffsol-esdirk34" => go!(problem.esdirk34::<LS>().unwrap()),
        other => panic!("unknown tool {other}"),
    }
}
