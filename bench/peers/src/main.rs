//! The Rust side of the peer benchmark: peel's NDF (the default integrator, tool `peel`),
//! Rodas4 and Rodas5P (`peel-rodas4`, `peel-rodas5p`) and diffsol's BDF, TR-BDF2 and
//! ESDIRK34 on the tape model, state only and with k = 1 or 2 tangent columns (leading Lyapunov
//! exponents). One measurement per process call; `python/run.py` interleaves the calls and
//! collects the JSON each prints on stdout. Timing (wall and process CPU) is inside the call,
//! around solver construction + integration, so process start-up is excluded.
//!
//! ```text
//! peel-peers init <out.json>                        start states (peel: fixed point, v·1.01, 20 s)
//! peel-peers reference <init.json> <point> <t_end>  peel at rtol 1e-12 / 1e-13 (+ scales)
//! peel-peers modelcheck <init.json>                 bench model vs peel-model, rhs and Jacobian
//! peel-peers run <init.json> <tool> <point> <rtol> <t_end>
//! peel-peers lyap <init.json> <tool> <t_transient> <t_measure> <tau> <n_blocks> [k]
//! peel-peers diag <init.json> <point> <rtol> <span>  where peel's steps go (not timed)
//! ```
//! `tool`: `peel`, `peel-rodas4`, `peel-rodas5p`, `diffsol-bdf`, `diffsol-trbdf2`, `diffsol-esdirk34`, and `diffsol-bdf-peelrhs`
//! (diffsol BDF on peel-model's right-hand side and Jacobian, to separate solver from model
//! cost). Tolerances: `atol = rtol · 1e-2` for every component.

mod dsol;
mod model;

use cpu_time::ProcessTime;
use model::Tape;
use peel_lyapunov::{initial_tangents, spectrum, Integrator, Settings, ZeroMode};
use peel_model::{Params, Problem, TapeModel};
use peel_solver::{Bdf, Method, Rodas, RodasConfig};
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::time::Instant;

/// One parameter point and its start state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Point {
    pub name: String,
    pub inertia: f64,
    pub mass: f64,
    pub velocity: f64,
    pub k: f64,
    pub r: f64,
    pub l: f64,
    pub t0: f64,
    pub y0: [f64; 4],
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Init {
    pub points: Vec<Point>,
    /// Initial tangent vector for the Lyapunov runs (unit length).
    pub w0: [f64; 4],
    /// The two initial tangent columns of the k = 2 runs (orthonormal; peel's own start).
    #[serde(default)]
    pub w2: Vec<[f64; 4]>,
    pub transient: f64,
    pub transient_rtol: f64,
}

impl Point {
    fn peel_model(&self) -> TapeModel {
        let c = peel_model::Constants {
            k: self.k,
            r: self.r,
            l: self.l,
        };
        TapeModel::new(
            Params::with_constants(self.inertia, self.mass, self.velocity, c).expect("params"),
        )
        .expect("model")
    }
    fn tape(&self) -> Tape {
        Tape::new(
            self.inertia,
            self.mass,
            self.velocity,
            self.k,
            self.r,
            self.l,
        )
    }
}

/// `(I, m, V)` of the two benchmark points: chaotic, and stiff (small tape mass).
const POINTS: [(&str, f64, f64, f64); 2] =
    [("chaotic", 1e-2, 0.1, 1.0), ("stiff", 1e-3, 1e-4, 1.0)];
const TRANSIENT: f64 = 20.0;
const TRANSIENT_RTOL: f64 = 1e-8;

fn peel_config(rtol: f64) -> RodasConfig {
    RodasConfig::default().with_rtol(rtol).with_atol(rtol * 1e-2)
}

/// peel's Rosenbrock method for a `peel…` tool name: `peel-rodas4` Rodas4, `peel-rodas5p`
/// Rodas5P; `None` for `peel` itself, the default integrator (the NDF, as the classifier
/// uses it), and for the other tools.
fn peel_method(tool: &str) -> Option<Method> {
    match tool {
        "peel-rodas4" => Some(Method::Rodas4),
        "peel-rodas5p" => Some(Method::Rodas5p),
        _ => None,
    }
}

fn init(out: &str) {
    let mut points = Vec::new();
    for (name, i, m, v) in POINTS {
        let model = TapeModel::new(Params::new(i, m, v).unwrap()).unwrap();
        let mut y0 = model.fixed_point();
        y0[3] *= 1.01;
        let mut s = Rodas::new(&model, peel_config(TRANSIENT_RTOL), 0.0, y0).unwrap();
        let y = s.integrate_to(TRANSIENT).unwrap();
        let c = model.params().constants;
        points.push(Point {
            name: name.into(),
            inertia: i,
            mass: m,
            velocity: v,
            k: c.k,
            r: c.r,
            l: c.l,
            t0: TRANSIENT,
            y0: y,
        });
    }
    let w0 = initial_tangents::<4>(1)[0];
    let init = Init {
        points,
        w0,
        w2: initial_tangents::<4>(2),
        transient: TRANSIENT,
        transient_rtol: TRANSIENT_RTOL,
    };
    // serde_json writes f64 in shortest round-trip form: the exact bits come back.
    std::fs::write(out, serde_json::to_string_pretty(&init).unwrap()).unwrap();
}

fn load(path: &str) -> Init {
    serde_json::from_str(&std::fs::read_to_string(path).expect("read init")).expect("parse init")
}

fn point<'a>(init: &'a Init, name: &str) -> &'a Point {
    init.points
        .iter()
        .find(|p| p.name == name)
        .unwrap_or_else(|| panic!("no point {name}"))
}

/// Peel at rtol 1e-12 and 1e-13 (atol = rtol·1e-2) to `t0 + span`; the 1e-13 run also records
/// max |y_i| over its accepted steps (the error scale of component i).
fn reference(p: &Point, span: f64) -> serde_json::Value {
    let model = p.peel_model();
    let t1 = p.t0 + span;
    let mut runs = Vec::new();
    let mut scale = [0.0f64; 4];
    for rtol in [1e-11, 1e-12, 1e-13] {
        let mut s = Rodas::new(&model, peel_config(rtol), p.t0, p.y0).unwrap();
        s.set_stop_time(t1).unwrap();
        loop {
            let out = s.step().unwrap();
            for (sc, y) in scale.iter_mut().zip(s.y()) {
                *sc = sc.max(y.abs());
            }
            if out == peel_solver::StepOutcome::ReachedStop {
                break;
            }
        }
        runs.push(json!({"rtol": rtol, "y": s.y(), "steps": s.stats().n_accepted}));
    }
    json!({"point": p.name, "t_end": t1, "runs": runs, "scale": scale})
}

/// The bench's own model against peel-model's, on states along a trajectory.
fn modelcheck(init: &Init) -> serde_json::Value {
    let mut out = Vec::new();
    for p in &init.points {
        let model = p.peel_model();
        let tape = p.tape();
        let mut s = Rodas::new(&model, peel_config(1e-8), p.t0, p.y0).unwrap();
        let (mut drhs, mut djac) = (0.0f64, 0.0f64);
        let mut n = 0;
        for k in 1..=2000 {
            let y = s.integrate_to(p.t0 + k as f64 * 5e-4).unwrap();
            let mut a = [0.0; 4];
            let mut b = [0.0; 4];
            model.rhs_inplace(&y, &mut a).unwrap();
            tape.rhs(&y, &mut b);
            let mut ja = [[0.0; 4]; 4];
            model.jacobian_inplace(&y, &mut ja).unwrap();
            let jb = tape.jacobian(&y);
            let ns = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for i in 0..4 {
                drhs = drhs.max((a[i] - b[i]).abs() / ns.max(1e-300));
                let nj = ja[i].iter().fold(0.0f64, |m, x| m.max(x.abs()));
                for j in 0..4 {
                    djac = djac.max((ja[i][j] - jb[i][j]).abs() / nj.max(1e-300));
                }
            }
            n += 1;
        }
        out.push(json!({"point": p.name, "states": n,
            "rhs_max_rel_diff": drhs, "jac_max_rel_diff": djac}));
    }
    json!(out)
}

/// Wall and process-CPU seconds of `f`.
fn timed<T>(f: impl FnOnce() -> T) -> (T, f64, f64) {
    let c0 = ProcessTime::now();
    let w0 = Instant::now();
    let r = f();
    let wall = w0.elapsed().as_secs_f64();
    let cpu = c0.elapsed().as_secs_f64();
    (r, wall, cpu)
}

/// Work counters common to all tools.
#[derive(Debug, Default, Serialize)]
pub struct Work {
    pub steps: u64,
    pub attempts: u64,
    pub nfev: u64,
    pub njev: u64,
    pub nlu: u64,
}

impl Work {
    fn of(st: &peel_solver::Stats) -> Work {
        Work {
            steps: st.n_accepted,
            attempts: st.n_steps,
            nfev: st.n_rhs,
            njev: st.n_jac,
            nlu: st.n_lu,
        }
    }
}

fn run(init: &Init, tool: &str, name: &str, rtol: f64, span: f64) -> serde_json::Value {
    let p = point(init, name);
    let t1 = p.t0 + span;
    let atol = rtol * 1e-2;
    let ((y, work), wall, cpu) = match tool {
        "peel-rodas4" | "peel-rodas5p" => {
            let model = p.peel_model();
            let cfg = peel_config(rtol).with_method(peel_method(tool).unwrap());
            timed(|| {
                let mut s = Rodas::new(&model, cfg.clone(), p.t0, p.y0).unwrap();
                let y = s.integrate_to(t1).unwrap();
                (y.to_vec(), Work::of(s.stats()))
            })
        }
        "peel" => {
            let model = p.peel_model();
            let cfg = peel_config(rtol);
            timed(|| {
                let mut s = Bdf::ndf(&model, cfg.common.clone(), p.t0, p.y0).unwrap();
                let y = s.integrate_to(t1).unwrap();
                (y.to_vec(), Work::of(s.stats()))
            })
        }
        "diffsol-bdf-peelrhs" => {
            let model = p.peel_model();
            let m = dsol::PeelRhs(&model);
            timed(|| dsol::integrate(&m, "diffsol-bdf", p.t0, &p.y0, t1, rtol, atol))
        }
        _ => {
            let tape = p.tape();
            timed(|| dsol::integrate(&tape, tool, p.t0, &p.y0, t1, rtol, atol))
        }
    };
    json!({"tool": tool, "point": name, "rtol": rtol, "atol": atol, "t0": p.t0, "t_end": t1,
        "wall": wall, "cpu": cpu, "y": y, "work": work})
}

/// The `k` leading exponents at the chaotic point (`k` = 1: λ1; `k` = 2: λ1 and the flow's zero,
/// both measured).
#[allow(clippy::too_many_arguments)]
fn lyap(
    init: &Init,
    tool: &str,
    tt: f64,
    tm: f64,
    tau: f64,
    n_blocks: usize,
    k: usize,
) -> serde_json::Value {
    let p = point(init, "chaotic");
    let (rtol, atol, ttol) = (1e-8, 1e-10, 1e-6);
    let (res, wall, cpu) = match tool {
        "peel" | "peel-rodas4" | "peel-rodas5p" => {
            let model = p.peel_model();
            let (method, integrator) = match peel_method(tool) {
                Some(m) => (m, Integrator::Rosenbrock),
                None => (Method::Rodas4, Integrator::Ndf),
            };
            timed(|| {
                let cfg = peel_config(rtol)
                    .with_tangent_tol(ttol, ttol)
                    .with_method(method);
                // The columns the peers integrate: every exponent measured, not the exact zero.
                let settings = Settings {
                    k,
                    zero: ZeroMode::Measured,
                    transient: 0.0,
                    tangent_transient: tt,
                    t_measure: tm,
                    tau: 0.0,
                    n_blocks,
                    history_dt: 0.0,
                    last_from_trace: false,
                    integrator,
                };
                let sp = spectrum(&model, &cfg, p.t0, p.y0, &settings, None).unwrap();
                dsol::LyapOut {
                    lambdas: sp.exponents[..k].to_vec(),
                    stderrs: sp.stderr[..k].to_vec(),
                    steps: sp.stats.n_accepted,
                    attempts: sp.stats.n_steps,
                }
            })
        }
        _ => {
            let tape = p.tape();
            let w0 = match k {
                1 => vec![init.w0],
                _ => initial_tangents::<4>(k),
            };
            timed(|| {
                dsol::lyapunov(
                    &tape, tool, p.t0, &p.y0, &w0, tt, tm, tau, n_blocks, rtol, atol, ttol,
                )
            })
        }
    };
    let tau_used = if tool.starts_with("peel") { 0.0 } else { tau };
    json!({"tool": tool, "point": p.name, "rtol": rtol, "atol": atol, "tangent_tol": ttol,
        "tangent_transient": tt, "t_measure": tm, "tau": tau_used, "n_blocks": n_blocks,
        "wall": wall, "cpu": cpu, "k": k, "lambda1": res.lambdas[0], "stderr": res.stderrs[0],
        "exponents": res.lambdas, "stderrs": res.stderrs,
        "steps": res.steps, "attempts": res.attempts})
}

/// Hairer's scaled RMS norm of `e` (the norm of peel's error test).
fn scaled_rms(e: &[f64; 4], y0: &[f64; 4], y1: &[f64; 4], rtol: f64, atol: f64) -> f64 {
    let s: f64 = (0..4)
        .map(|i| (e[i] / (atol + rtol * y0[i].abs().max(y1[i].abs()))).powi(2))
        .sum();
    (s / 4.0).sqrt()
}

/// Where peel's steps go, against diffsol BDF on the same interval: (1) the true local error
/// of peel's accepted steps in the norm of its error test (each step redone from its start by
/// peel at rtol 1e-13), per component; (2) steps by phase (v < V: stick, v >= V: slip) for
/// both solvers; (3) the order of convergence of fixed-step Rodas4 over a short interval.
fn diag(init: &Init, name: &str, rtol: f64, span: f64) -> serde_json::Value {
    let p = point(init, name);
    let model = p.peel_model();
    let atol = rtol * 1e-2;
    let t1 = p.t0 + span;
    let mut s = Rodas::new(&model, peel_config(rtol), p.t0, p.y0).unwrap();
    s.set_stop_time(t1).unwrap();
    let mut local = Vec::new();
    let mut comp_dom = [0u64; 4];
    let (mut stick, mut slip) = (0u64, 0u64);
    let mut k = 0u64;
    loop {
        let out = s.step().unwrap();
        let (y0, y1, t0, h) = (*s.y_prev(), *s.y(), s.t_prev(), s.t() - s.t_prev());
        if y1[3] < p.velocity {
            stick += 1
        } else {
            slip += 1
        }
        if k.is_multiple_of(97) && out != peel_solver::StepOutcome::ReachedStop {
            let mut r = Rodas::new(&model, peel_config(1e-13), t0, y0).unwrap();
            let ye = r.integrate_to(t0 + h).unwrap();
            let e = [y1[0] - ye[0], y1[1] - ye[1], y1[2] - ye[2], y1[3] - ye[3]];
            let n = scaled_rms(&e, &y0, &y1, rtol, atol);
            let w: Vec<f64> = (0..4)
                .map(|i| (e[i] / (atol + rtol * y0[i].abs().max(y1[i].abs()))).abs())
                .collect();
            let imax = (0..4)
                .max_by(|&a, &b| w[a].partial_cmp(&w[b]).unwrap())
                .unwrap();
            comp_dom[imax] += 1;
            local.push(n);
        }
        k += 1;
        if out == peel_solver::StepOutcome::ReachedStop {
            break;
        }
    }
    local.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let q = |f: f64| local[((local.len() - 1) as f64 * f) as usize];
    // diffsol BDF over the same interval, steps by phase.
    let tape = p.tape();
    let (mut bstick, mut bslip) = (0u64, 0u64);
    {
        use diffsol::{
            NalgebraLU, NalgebraMat, OdeBuilder, OdeSolverMethod, OdeSolverStopReason, Vector,
        };
        let y0 = p.y0;
        let mut problem = OdeBuilder::<NalgebraMat<f64>>::new()
            .t0(p.t0)
            .rtol(rtol)
            .atol([atol; 4])
            .rhs_implicit(
                |x, _p, _t, y| tape.rhs(x, y),
                |x, _p, _t, v, y| {
                    let j = tape.jacobian(x);
                    for i in 0..4 {
                        y[i] = j[i][0] * v[0] + j[i][1] * v[1] + j[i][2] * v[2] + j[i][3] * v[3];
                    }
                },
            )
            .init(move |_p, _t, y| y.copy_from_slice(&y0), 4)
            .build()
            .unwrap();
        problem.ode_options.max_number_timesteps = usize::MAX;
        let mut b = problem.bdf::<NalgebraLU<f64>>().unwrap();
        b.set_stop_time(t1).unwrap();
        loop {
            let r = b.step().unwrap();
            if b.state().y.clone_as_vec()[3] < p.velocity {
                bstick += 1
            } else {
                bslip += 1
            }
            if r == OdeSolverStopReason::TstopReached {
                break;
            }
        }
    }
    // Fixed-step order over a short interval.
    let t_short = span / 50.0;
    let mut rr = Rodas::new(&model, peel_config(1e-13), p.t0, p.y0).unwrap();
    let yref = rr.integrate_to(p.t0 + t_short).unwrap();
    let mut order = Vec::new();
    for j in 0..6 {
        let n = 4u64 << j;
        let h = t_short / n as f64;
        let cfg = RodasConfig::default().with_fixed_step(h);
        let mut f = Rodas::new(&model, cfg, p.t0, p.y0).unwrap();
        let y = f.integrate_to(p.t0 + t_short).unwrap();
        let e = (0..4)
            .map(|i| (y[i] - yref[i]).abs() / (1e-300 + yref[i].abs()))
            .fold(0.0f64, f64::max);
        order.push(json!({"steps": n, "h": h, "max_rel_err": e}));
    }
    json!({"point": name, "rtol": rtol, "span": span,
        "peel_steps": s.stats().n_accepted, "peel_stick_steps": stick, "peel_slip_steps": slip,
        "bdf_stick_steps": bstick, "bdf_slip_steps": bslip,
        "true_local_error_norm": {"samples": local.len(), "p10": q(0.1), "median": q(0.5),
            "p90": q(0.9), "max": q(1.0)},
        "dominant_component_of_true_local_error": comp_dom,
        "fixed_step_convergence": {"t": t_short, "runs": order}})
}

fn arg(args: &[String], i: usize) -> &str {
    args.get(i)
        .map(|s| s.as_str())
        .unwrap_or_else(|| panic!("missing argument {i}; see the crate docs for usage"))
}

fn num(args: &[String], i: usize) -> f64 {
    arg(args, i).parse().expect("number")
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let out = match arg(&args, 1) {
        "init" => {
            init(arg(&args, 2));
            return;
        }
        "reference" => {
            let ini = load(arg(&args, 2));
            reference(point(&ini, arg(&args, 3)), num(&args, 4))
        }
        "modelcheck" => modelcheck(&load(arg(&args, 2))),
        "run" => run(
            &load(arg(&args, 2)),
            arg(&args, 3),
            arg(&args, 4),
            num(&args, 5),
            num(&args, 6),
        ),
        "lyap" => lyap(
            &load(arg(&args, 2)),
            arg(&args, 3),
            num(&args, 4),
            num(&args, 5),
            num(&args, 6),
            num(&args, 7) as usize,
            args.get(8).map_or(1, |a| a.parse().expect("k")),
        ),
        "diag" => diag(
            &load(arg(&args, 2)),
            arg(&args, 3),
            num(&args, 4),
            num(&args, 5),
        ),
        other => panic!("unknown command {other}"),
    };
    println!("{out}");
}
