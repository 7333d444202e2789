//! The benchmarked trajectories: a post-transient state of the tape model and states, step
//! sizes and matrices sampled along the measured interval.

use peel_model::{Params, TapeModel};
use peel_solver::{Method, Problem, Rodas, RodasConfig, Stats, StepOutcome};
use std::hint::black_box;

/// `(label, I, m, V, measured interval T)`.
pub const POINTS: [(&str, f64, f64, f64, f64); 2] = [
    ("I1e-2_m1e-1_V1", 1e-2, 0.1, 1.0, 2.0),
    ("I1e-3_m1e-4_V1", 1e-3, 1e-4, 1.0, 0.2),
];
const T_TRANSIENT: f64 = 20.0;
/// Rodas4's `γ`, for the step's own `W = I/(hγ) − J`.
const GAMMA: f64 = 0.25;
/// States kept from the trajectory (a power of two, for cheap cycling).
pub const POOL: usize = 1024;

fn config() -> RodasConfig {
    RodasConfig::default().with_rtol(1e-8).with_atol(1e-10)
}

/// The model, the state after the transient, and states sampled along the next `t_int`
/// seconds with the step size taken from each, plus the work counters of that interval.
pub struct Setup {
    pub label: &'static str,
    pub model: TapeModel,
    /// Start of the measured interval (the end of the transient).
    pub t0: f64,
    pub t_int: f64,
    pub y_start: [f64; 4],
    pub pool_y: Vec<[f64; 4]>,
    pub pool_h: Vec<f64>,
    pub stats: Stats,
}

impl Setup {
    /// `full`: the bench run; otherwise (`cargo test --benches`) a short smoke version.
    pub fn new((label, i, m, v, t_int): (&'static str, f64, f64, f64, f64), full: bool) -> Self {
        let (t0, t_int) = if full {
            (T_TRANSIENT, t_int)
        } else {
            (0.2, t_int / 100.0)
        };
        let model = TapeModel::new(Params::new(i, m, v).unwrap()).unwrap();
        let mut y0 = model.fixed_point();
        y0[3] *= 1.01;
        let mut s = Rodas::new(&model, config(), 0.0, y0).unwrap();
        let y_start = s.integrate_to(t0).unwrap();
        // The measured interval once, from a fresh solver exactly as the bench does it.
        let mut s = Rodas::new(&model, config(), t0, y_start).unwrap();
        s.set_stop_time(t0 + t_int).unwrap();
        let mut ys = Vec::new();
        let mut hs = Vec::new();
        loop {
            let y = *s.y();
            let out = s.step().unwrap();
            ys.push(y);
            hs.push(s.t() - s.t_prev());
            if out == StepOutcome::ReachedStop {
                break;
            }
        }
        let stats = *s.stats();
        let n = ys.len();
        let pool_y: Vec<_> = (0..POOL).map(|k| ys[k * n / POOL]).collect();
        let pool_h: Vec<_> = (0..POOL).map(|k| hs[k * n / POOL]).collect();
        eprintln!(
            "[setup {label}] T = {t_int} s after {t0} s: {} accepted ({:.0} per simulated s), \
             {} attempts, {} rejected ({} domain), rhs {}, jac {}, lu {}, solve {}; h in [{:.2e}, {:.2e}]",
            stats.n_accepted,
            stats.n_accepted as f64 / t_int,
            stats.n_steps,
            stats.n_rejected,
            stats.n_domain_rejections,
            stats.n_rhs,
            stats.n_jac,
            stats.n_lu,
            stats.n_solve,
            hs.iter().cloned().fold(f64::INFINITY, f64::min),
            hs.iter().cloned().fold(0.0, f64::max),
        );
        Setup {
            label,
            model,
            t0,
            t_int,
            y_start,
            pool_y,
            pool_h,
            stats,
        }
    }

    pub fn integrate_interval(&self) -> u64 {
        let mut s = Rodas::new(&self.model, config(), self.t0, self.y_start).unwrap();
        black_box(s.integrate_to(self.t0 + self.t_int).unwrap());
        s.stats().n_accepted
    }

    /// A solver on the attractor that can step for ever.
    pub fn continuing_solver(&self) -> Rodas<'_, TapeModel, 4> {
        self.continuing_solver_with(Method::Rodas4)
    }

    /// The same with another method.
    pub fn continuing_solver_with(&self, method: Method) -> Rodas<'_, TapeModel, 4> {
        let cfg = config().with_method(method);
        let mut s = Rodas::new(&self.model, cfg, self.t0, self.y_start).unwrap();
        s.set_stop_time(1e15).unwrap();
        s
    }

    fn jacobians(&self) -> Vec<[[f64; 4]; 4]> {
        self.pool_y
            .iter()
            .map(|y| {
                let mut j = [[0.0; 4]; 4];
                self.model.jacobian_inplace(y, &mut j).unwrap();
                j
            })
            .collect()
    }

    /// The step's own iteration matrices `W = I/(hγ) − J`.
    pub fn w_matrices(&self) -> Vec<[[f64; 4]; 4]> {
        self.jacobians()
            .iter()
            .zip(&self.pool_h)
            .map(|(j, &h)| shifted(j, 1.0 / (h * GAMMA), 1.0))
            .collect()
    }

    /// `A = I − 0.05 J`, the matrices of the LU comparison.
    pub fn lu_matrices(&self) -> Vec<[[f64; 4]; 4]> {
        self.jacobians()
            .iter()
            .map(|j| shifted(j, 1.0, 0.05))
            .collect()
    }

    pub fn rhs_vectors(&self) -> Vec<[f64; 4]> {
        self.pool_y
            .iter()
            .map(|y| {
                let mut f = [0.0; 4];
                self.model.rhs_inplace(y, &mut f).unwrap();
                f
            })
            .collect()
    }
}

/// `d I − s J`.
fn shifted(j: &[[f64; 4]; 4], d: f64, s: f64) -> [[f64; 4]; 4] {
    let mut w = [[0.0; 4]; 4];
    for r in 0..4 {
        for c in 0..4 {
            w[r][c] = if r == c { d } else { 0.0 } - s * j[r][c];
        }
    }
    w
}
