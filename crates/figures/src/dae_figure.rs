//! Fig. 2: the singular `m → 0` model (a DAE) beside the ODE, where the DAE breaks down,
//! and the ODE as `m` decreases; the study itself is `peel_model::dae_study`.

use peel_model::dae_study::{
    dae_run, dae_start, ode_from_dae_start, ode_state_at_min_v, DaeComparison, DaeRun, Grid,
};
use peel_model::{Params, TapeDae};
use peel_solver::RodasConfig;
use serde_json::json;

use crate::plot::{Plot, Scale, Series, Style, BLACK_, PALETTE, RED_};
use crate::text::num;
use crate::{force_curve, phase_plot, Figure, FigureError, Output, Sampling, Trajectory};

/// What Fig. 2 is computed from.
#[derive(Debug, Clone, PartialEq)]
pub struct DaePlan {
    /// The point of the ODE drawn beside the DAE; the DAE starts where a stick phase of its
    /// run starts.
    pub ode: Params,
    /// The ODE's points as `m` decreases (the same `I`, `V` and constants).
    pub family: Vec<Params>,
    /// End of the DAE run (s); it stops earlier where it breaks down.
    pub dae_t_end: f64,
    /// Transient and end of the ODE runs (s).
    pub transient: f64,
    pub t_end: f64,
    /// Most points per series of the ODE runs.
    pub max_points: usize,
    /// Relative perturbation of `v` at the fixed point, the ODE's start.
    pub perturb: f64,
}

/// The ODE runs of the figure.
struct OdeRuns {
    sampling: Sampling,
    main: Trajectory,
    family: Vec<(Params, Trajectory)>,
}

/// Fig. 2: the DAE beside the ODE at `plan.ode`, and the ODE for each of `plan.family`.
///
/// The DAE starts where a stick phase of the ODE starts, at the ODE's least `v` after the
/// transient, projected onto the constraint: `α`, `ω`, `u` kept, `v` solving
/// `f(v, V) = k u (1 - cos θ)` on the lower branch. From there the DAE climbs the lower
/// branch to the fold of `f`, where it breaks down. Returns the figure and its numbers.
pub fn dae_figure(
    plan: &DaePlan,
    cfg: &RodasConfig,
    out: &Output,
) -> Result<(Figure, serde_json::Value), FigureError> {
    let p = plan.ode;
    let sampling = Sampling::new(plan.transient, plan.t_end, None, plan.max_points)?;
    let main = out.ode(p, cfg, plan.perturb, &sampling)?;
    let mut family = Vec::new();
    for &q in &plan.family {
        family.push((q, out.ode(q, cfg, plan.perturb, &sampling)?));
    }
    let runs = OdeRuns {
        sampling,
        main,
        family,
    };

    let (t_from, y_from) = ode_state_at_min_v(p, cfg, plan.perturb, plan.transient, plan.t_end)?;
    let start = dae_start(
        &TapeDae::new(p)?,
        y_from[0],
        y_from[1],
        y_from[2],
        y_from[3],
    )?;
    // 20 000 samples, every one kept, so that the ODE from the same start compares sample by
    // sample.
    let grid = Grid::new(0.0, plan.dae_t_end, plan.dae_t_end / 20_000.0)?;
    let run = dae_run(p, cfg, start, grid)?;
    log_breakdown(out, &p, &run);

    let mut comparisons = Vec::new();
    let mut d = from_dae_start_plot(&run);
    let t_show = d_window(&run, plan.dae_t_end);
    for (j, q) in plan.family.iter().enumerate() {
        let (ode, cmp) = ode_from_dae_start(*q, cfg, &run)?;
        d.series.push(Series::new(
            format!("ODE, m = {} kg", num(q.mass)),
            PALETTE[j % PALETTE.len()],
            Style::Line(1),
            // Every few samples: the curves are smooth, and the figure stays light.
            ode.force_points()
                .into_iter()
                .filter(|(t, _)| *t <= t_show)
                .step_by(4)
                .collect(),
        ));
        d.notes.push(format!(
            "m = {}: |ΔF| ≤ {:.1e} N to t = {:.4} s; slip at {}",
            num(q.mass),
            cmp.max_force_dev,
            cmp.t_compared,
            cmp.t_slip.map_or("-".to_string(), |t| format!("{t:.4} s"))
        ));
        comparisons.push(cmp);
    }
    if let Some(b) = &run.breakdown {
        d.notes.push(format!("DAE breaks down at {:.4} s", b.t));
    }
    let mut fig = Figure::new(
        format!(
            "Fig. 2: DAE and ODE at I = {} kg m², V = {} m/s",
            num(p.inertia),
            num(p.velocity)
        ),
        vec![
            vec![
                dae_phase_plot(&p, &run, &runs)?,
                phase_plot(
                    &format!("(b) ODE, m = {} kg", num(p.mass)),
                    "ODE",
                    &runs.main,
                    p.velocity,
                )?,
            ],
            vec![family_plot(&runs.family), d],
            vec![
                dae_step_plot("(e) DAE: step size", &run),
                dae_slope_plot("(f) DAE: ∂f/∂v along the run", &run),
            ],
        ],
    );
    fig.width = 1100;
    fig.row_height = 420;
    let numbers = dae_numbers(plan, cfg, &runs, &run, (t_from, y_from), &comparisons);
    Ok((fig, numbers))
}

/// `peel plot dae`: [`dae_figure`] as `<stem>.svg|png` and `<stem>.json`.
pub fn write_dae(
    out: &Output,
    stem: &str,
    plan: &DaePlan,
    cfg: &RodasConfig,
) -> Result<(), FigureError> {
    let (fig, numbers) = dae_figure(plan, cfg, out)?;
    out.figure(&fig, stem)?;
    out.json(stem, &numbers)
}

fn log_breakdown(out: &Output, p: &Params, run: &DaeRun) {
    match &run.breakdown {
        Some(b) => out.log(&format!(
            "DAE at I = {}, V = {}: broke down at t = {:.6} s (v = {:.5} m/s, ∂f/∂v = {:.3e} N s/m, h {:.1e} → {:.1e} s): {}",
            num(p.inertia),
            num(p.velocity),
            b.t,
            b.v,
            b.dfdv,
            b.h_max,
            b.h_refused.unwrap_or(b.h_last),
            b.error
        )),
        None => out.log(&format!("DAE reached t = {} s", run.samples.t_reached)),
    }
}

/// The end of panel (d): a quarter past the breakdown, within the run.
fn d_window(run: &DaeRun, dae_t_end: f64) -> f64 {
    run.breakdown
        .as_ref()
        .map_or(dae_t_end, |b| (1.25 * b.t).min(dae_t_end))
}

/// (a) The DAE as far as it goes, over the ODE at the smallest mass (grey).
fn dae_phase_plot(p: &Params, run: &DaeRun, runs: &OdeRuns) -> Result<Plot, FigureError> {
    let (lo, hi) = runs.main.v_range;
    let mut a = Plot::new(
        format!(
            "(a) DAE (m → 0), I = {} kg m², V = {} m/s",
            num(p.inertia),
            num(p.velocity)
        ),
        "v [m/s]",
        "F [N]",
    );
    if let Some((q, tr)) = runs
        .family
        .iter()
        .min_by(|x, y| x.0.mass.total_cmp(&y.0.mass))
    {
        a.series.push(Series::new(
            format!("ODE, m = {} kg", num(q.mass)),
            [175, 175, 175],
            Style::Line(1),
            tr.phase_points(),
        ));
    }
    a.series.push(Series::new(
        format!("f(v, {})", num(p.velocity)),
        RED_,
        Style::Line(2),
        force_curve(p.velocity, lo.max(1e-6), hi, 800)?,
    ));
    a.series.push(Series::new(
        "DAE",
        BLACK_,
        Style::Line(2),
        run.samples.phase_points(),
    ));
    a.series.push(Series::new(
        "DAE start",
        PALETTE[0],
        Style::Dots(5),
        vec![(run.start[3], p.constants.k * run.start[2])],
    ));
    if let Some(b) = &run.breakdown {
        a.series.push(Series::new(
            "DAE breakdown",
            RED_,
            Style::Crosses(7),
            vec![(b.v, b.force)],
        ));
        a.notes.push(format!(
            "DAE stops at t = {:.5} s: v = {:.4} m/s, F = {:.2} N",
            b.t, b.v, b.force
        ));
        a.notes.push(format!(
            "∂f/∂v = {:.2e} N s/m there ({:.1} at the start)",
            b.dfdv, b.dfdv_start
        ));
        a.notes
            .push("it cannot jump to the upper branch".to_string());
    }
    Ok(a)
}

/// (c) The ODE's `v`–`F` for each mass, with its period and ranges.
fn family_plot(family: &[(Params, Trajectory)]) -> Plot {
    let mut c = Plot::new("(c) ODE as m decreases: v–F", "v [m/s]", "F [N]");
    for (j, (p, tr)) in family.iter().enumerate() {
        c.series.push(Series::new(
            format!("m = {} kg", num(p.mass)),
            if j + 1 == family.len() {
                BLACK_
            } else {
                PALETTE[j % PALETTE.len()]
            },
            Style::Line(1),
            tr.phase_points(),
        ));
        c.notes.push(match tr.slip_interval() {
            Some((mean, sd)) => format!(
                "m = {}: period {:.5} ± {:.1e} s, F in [{:.2}, {:.2}] N, v ≤ {:.2} m/s",
                num(p.mass),
                mean,
                sd,
                tr.force_range.0,
                tr.force_range.1,
                tr.v_range.1
            ),
            None => format!(
                "m = {}: F in [{:.2}, {:.2}] N ({} slips)",
                num(p.mass),
                tr.force_range.0,
                tr.force_range.1,
                tr.slips.len()
            ),
        });
    }
    c
}

/// (d) `F(t)` from the DAE's start: the DAE; the ODE's curves are added per mass.
fn from_dae_start_plot(run: &DaeRun) -> Plot {
    let mut d = Plot::new(
        "(d) from the DAE's start: F(t), DAE and ODE",
        "t [s]",
        "F [N]",
    );
    d.series.push(Series::new(
        "DAE",
        BLACK_,
        Style::Line(2),
        run.samples.force_points(),
    ));
    d
}

/// The DAE's accepted step sizes against `t` (log scale), the breakdown marked.
pub fn dae_step_plot(title: &str, run: &DaeRun) -> Plot {
    let mut p = Plot::new(title, "t [s]", "step size h [s]");
    p.y_scale = Scale::Log;
    p.series.push(Series::new(
        "accepted steps",
        BLACK_,
        Style::Line(1),
        run.steps.iter().map(|s| (s.t, s.h)).collect(),
    ));
    if let Some(b) = &run.breakdown {
        if let Some(h) = b.h_refused {
            p.series.push(Series::new(
                "refused (breakdown)",
                RED_,
                Style::Crosses(6),
                vec![(b.t, h)],
            ));
        }
        p.notes.push(format!("breakdown at t = {:.6} s", b.t));
        p.notes.push(format!(
            "h: {:.1e} s (largest) → {:.1e} s",
            b.h_max,
            b.h_refused.unwrap_or(b.h_last)
        ));
    }
    p
}

/// `∂f/∂v` along the DAE run (the constraint's derivative in `v`), the folds' zero marked.
pub fn dae_slope_plot(title: &str, run: &DaeRun) -> Plot {
    let mut p = Plot::new(title, "t [s]", "∂f/∂v [N s/m]");
    let pts: Vec<(f64, f64)> = run.steps.iter().map(|s| (s.t, s.dfdv)).collect();
    if let (Some(a), Some(b)) = (pts.first(), pts.last()) {
        p.series.push(Series::new(
            "",
            RED_,
            Style::Dashed(1),
            vec![(a.0, 0.0), (b.0, 0.0)],
        ));
    }
    p.series
        .push(Series::new("∂f/∂v(v(t), V)", BLACK_, Style::Line(1), pts));
    if let Some(b) = &run.breakdown {
        p.notes.push(format!(
            "at breakdown: v = {:.5} m/s, ∂f/∂v = {:.3e} N s/m",
            b.v, b.dfdv
        ));
        if let Some(f) = b.nearest_fold {
            p.notes.push(format!(
                "fold of f: v = {:.5} m/s, f = {:.2} N",
                f.v, f.force
            ));
        }
    }
    p
}

/// The numbers behind Fig. 2: the DAE's start, folds, breakdown, last steps and the ODE
/// against it; the ODE runs' summaries.
fn dae_numbers(
    plan: &DaePlan,
    cfg: &RodasConfig,
    runs: &OdeRuns,
    run: &DaeRun,
    (t_from, y_from): (f64, [f64; 4]),
    comparisons: &[DaeComparison],
) -> serde_json::Value {
    let p = &plan.ode;
    let fam: Vec<_> = runs
        .family
        .iter()
        .map(|(q, tr)| tr.summary(q, runs.sampling.transient, runs.sampling.t_end, cfg))
        .collect();
    let last_steps: Vec<_> = run.steps.iter().rev().take(12).rev().collect();
    json!({
        "dae": {
            "inertia": p.inertia, "velocity": p.velocity, "t_end": plan.dae_t_end,
            "rtol": cfg.common.rtol, "atol": cfg.common.atol,
            "start_from_ode": {"mass": p.mass, "t": t_from, "state": y_from},
            "start": run.start, "folds": run.folds, "breakdown": run.breakdown,
            "accepted_steps": run.steps.len(), "last_steps": last_steps,
            "stats": run.samples.stats,
            "ode_from_dae_start": comparisons,
        },
        "ode": runs.main.summary(p, runs.sampling.transient, runs.sampling.t_end, cfg),
        "ode_family": fam,
    })
}
