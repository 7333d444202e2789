//! The singular model integrated up to its breakdown at a fold of `f`, and the ODE started
//! where the DAE starts, compared with it.

use peel_solver::{Rodas, RodasConfig, SolverError, StepOutcome};
use serde::Serialize;

use super::{folds, sample_all, Fold, Grid, Samples};
use crate::{Params, StudyError, TapeDae, TapeModel};

/// The state of the ODE at `params`, started from [`TapeModel::perturbed_start`], at the
/// accepted step of least `v` in `[t0, t1]`: the start of a stick phase, where the state is
/// closest to the singular model's constraint manifold. Returns `(t, state)`.
pub fn ode_state_at_min_v(
    params: Params,
    cfg: &RodasConfig,
    perturb: f64,
    t0: f64,
    t1: f64,
) -> Result<(f64, [f64; 4]), StudyError> {
    if !(t0.is_finite() && t0 >= 0.0 && t1 > t0 && t1.is_finite()) {
        return Err(StudyError::Invalid {
            field: "time window",
            reason: format!("need 0 <= t0 < t1, got [{t0}, {t1}]"),
        });
    }
    let model = TapeModel::new(params)?;
    let mut s = Rodas::new(&model, cfg.clone(), 0.0, model.perturbed_start(perturb))?;
    if t0 > 0.0 {
        s.integrate_to(t0)?;
    }
    s.set_stop_time(t1)?;
    let mut best = (s.t(), *s.y());
    while s.step()? == StepOutcome::Stepped {
        if s.y()[3] < best.1[3] {
            best = (s.t(), *s.y());
        }
    }
    Ok(best)
}

/// A consistent initial state of the DAE ([`TapeDae`]): `α`, `ω`, `u` as given and `v`
/// solving the constraint `f(v, V) = k u (1 - cos θ)` on the stable branch of `f` that holds
/// `v_guess` (the lower one when `v_guess` is on the falling branch).
pub fn dae_start(
    dae: &TapeDae,
    alpha: f64,
    omega: f64,
    u: f64,
    v_guess: f64,
) -> Result<[f64; 4], StudyError> {
    let p = dae.params();
    let target = p.constants.k * u * (1.0 - dae.geometry(alpha).cos_theta);
    let fl = folds(p.velocity)?;
    let (lo, hi) = match (
        fl.iter().find(|f| f.maximum),
        fl.iter().find(|f| !f.maximum),
    ) {
        (Some(_), Some(min)) if v_guess >= min.v => (min.v, 1e3),
        (Some(max), _) => (1e-12, max.v),
        _ => (1e-12, 1e3),
    };
    let force = dae.force();
    let g = |v: f64| force.value(v).map(|f| f - target).unwrap_or(f64::NAN);
    let (mut a, mut b) = (lo, hi);
    if !(g(a) <= 0.0 && g(b) >= 0.0) {
        return Err(StudyError::Invalid {
            field: "DAE start",
            reason: format!(
                "the constraint f(v, V) = {target:.4} N has no root on the branch v in [{lo:.4e}, {hi:.4e}]"
            ),
        });
    }
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if g(m) < 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    Ok([alpha, omega, u, 0.5 * (a + b)])
}

/// One accepted step of the DAE run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepRecord {
    /// End of the step (s).
    pub t: f64,
    /// Its size (s).
    pub h: f64,
    /// `v` at its end (m/s).
    pub v: f64,
    /// `∂f/∂v` there (N s/m): the derivative of the constraint in the algebraic variable.
    pub dfdv: f64,
}

/// Where and how the DAE integration stopped early.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Breakdown {
    pub error: String,
    /// Time of the last accepted step (s).
    pub t: f64,
    /// The step size that was refused, when the error names one (s).
    pub h_refused: Option<f64>,
    /// The largest accepted step of the run (s), for scale.
    pub h_max: f64,
    /// The last accepted step (s).
    pub h_last: f64,
    /// State there.
    pub v: f64,
    pub force: f64,
    /// `∂f/∂v` there (N s/m); 0 at a fold.
    pub dfdv: f64,
    /// `∂f/∂v` at the start, for scale.
    pub dfdv_start: f64,
    /// Constraint residual `f - k u (1 - cos θ)` there (N).
    pub residual: f64,
    /// The fold of `f` nearest to `v`.
    pub nearest_fold: Option<Fold>,
}

/// A run of the singular model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DaeRun {
    pub start: [f64; 4],
    /// The times it was sampled at, from 0.
    pub grid: Grid,
    pub samples: Samples,
    /// Every accepted step.
    pub steps: Vec<StepRecord>,
    pub folds: Vec<Fold>,
    /// `None` if the run reached the grid's end.
    pub breakdown: Option<Breakdown>,
}

/// Integrates the DAE ([`TapeDae`], mass matrix `diag(1, 1, 1, 0)`) with Rodas from the
/// consistent state `start`, sampled on `grid`, and records every step, so that a breakdown
/// at a fold of `f` (where `∂g/∂v = ∂f/∂v = 0` and the DAE stops being of index 1) shows as
/// the step size collapsing while `∂f/∂v → 0`.
pub fn dae_run(
    params: Params,
    cfg: &RodasConfig,
    start: [f64; 4],
    grid: Grid,
) -> Result<DaeRun, StudyError> {
    let dae = TapeDae::new(params)?;
    let force = *dae.force();
    let mut steps = Vec::new();
    let mut last_y = start;
    let (samples, err) = sample_all(
        &dae,
        params.constants.k,
        params.velocity,
        cfg,
        start,
        &grid,
        |s| {
            let v = s.y()[3];
            last_y = *s.y();
            steps.push(StepRecord {
                t: s.t(),
                h: s.t() - s.t_prev(),
                v,
                dfdv: force.dv(v).unwrap_or(f64::NAN),
            });
        },
    );
    let fl = folds(params.velocity)?;
    let breakdown = err.map(|e| {
        let v = last_y[3];
        Breakdown {
            error: e.to_string(),
            t: steps.last().map_or(0.0, |s| s.t),
            h_refused: refused_step(&e),
            h_max: steps.iter().map(|s| s.h).fold(0.0, f64::max),
            h_last: steps.last().map_or(0.0, |s| s.h),
            v,
            force: params.constants.k * last_y[2],
            dfdv: force.dv(v).unwrap_or(f64::NAN),
            dfdv_start: force.dv(start[3]).unwrap_or(f64::NAN),
            residual: dae.constraint(&last_y).unwrap_or(f64::NAN),
            nearest_fold: fl
                .iter()
                .copied()
                .min_by(|a, b| (a.v - v).abs().total_cmp(&(b.v - v).abs())),
        }
    });
    Ok(DaeRun {
        start,
        grid,
        samples,
        steps,
        folds: fl,
        breakdown,
    })
}

/// The step size a failure names, if it names one.
fn refused_step(e: &SolverError) -> Option<f64> {
    match e {
        SolverError::StepSizeTooSmall { h, .. } | SolverError::SingularMatrix { h, .. } => Some(*h),
        _ => None,
    }
}

/// The ODE started from the DAE's consistent state, against the DAE: how close the ODE
/// follows the singular model on the stick branch as `m → 0`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DaeComparison {
    pub mass: f64,
    /// Compared over `[0, t_compared]`: up to the DAE's breakdown or the ODE's first slip,
    /// whichever comes first (s).
    pub t_compared: f64,
    /// Largest `|F_ODE(t) − F_DAE(t)|` there (N).
    pub max_force_dev: f64,
    /// Largest `|v_ODE(t) − v_DAE(t)|` there (m/s).
    pub max_v_dev: f64,
    /// First upward crossing of `v = V` by the ODE: its slip (s).
    pub t_slip: Option<f64>,
    /// The DAE's breakdown (s), for comparison with `t_slip`.
    pub t_breakdown: Option<f64>,
}

/// Runs the ODE at `params` from `run.start` on the DAE run's grid and compares it with the
/// DAE sample by sample.
pub fn ode_from_dae_start(
    params: Params,
    cfg: &RodasConfig,
    run: &DaeRun,
) -> Result<(Samples, DaeComparison), StudyError> {
    let model = TapeModel::new(params)?;
    let (ode, err) = sample_all(
        &model,
        params.constants.k,
        params.velocity,
        cfg,
        run.start,
        &run.grid,
        |_| {},
    );
    if let Some(e) = err {
        return Err(e.into());
    }
    let d = &run.samples;
    let t_slip = ode.slips.first().copied();
    let t_breakdown = run.breakdown.as_ref().map(|b| b.t);
    let limit = t_slip
        .unwrap_or(f64::INFINITY)
        .min(t_breakdown.unwrap_or(f64::INFINITY))
        .min(d.t_reached);
    let (mut df, mut dv, mut t_compared) = (0.0f64, 0.0f64, 0.0);
    // The same grid, so sample i is at the same time in both.
    for i in 0..d.len().min(ode.len()) {
        if d.t[i] > limit {
            break;
        }
        df = df.max((ode.force[i] - d.force[i]).abs());
        dv = dv.max((ode.v[i] - d.v[i]).abs());
        t_compared = d.t[i];
    }
    Ok((
        ode,
        DaeComparison {
            mass: params.mass,
            t_compared,
            max_force_dev: df,
            max_v_dev: dv,
            t_slip,
            t_breakdown,
        },
    ))
}
