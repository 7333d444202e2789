//! `peel plot paper`: every figure of the paper with its parameters into one directory,
//! and `figures.json`, the index of what was written.

use std::path::Path;
use std::time::Instant;

use peel_lyapunov::{Settings, ZeroMode};
use peel_model::Params;
use peel_solver::RodasConfig;
use serde_json::json;

use crate::history_figure::history_plot_of;
use crate::phase_figure::{letter, RETURN_MAP_POINTS};
use crate::text::num;
use crate::{
    dae_figure, diagram, force_figure, history_run, phase_plot, return_map_plot, time_plot,
    write_history, DaePlan, Figure, FigureError, Output, Plot, Sampling, Trajectory,
};

/// Run lengths of `peel plot paper`: the full figures, or short ones for the test.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PaperPlan {
    /// Fig. 2: the DAE's end, the ODE's transient and end; points per series.
    fig2: (f64, f64, f64),
    fig2_points: usize,
    /// Figs. 3(a)–(d) and 4: transient, end, and the v(t) windows for m = 1e-4 and 0.1.
    fig3: (f64, f64, [f64; 2]),
    fig4: (f64, f64, [f64; 2]),
    /// Fig. 3(e): transient, measured time, history interval.
    fig3e: (f64, f64, f64),
    max_points: usize,
}

impl PaperPlan {
    fn new(short: bool) -> Self {
        if short {
            Self {
                fig2: (0.2, 0.2, 0.4),
                fig2_points: 4000,
                fig3: (0.5, 1.0, [0.5, 0.5]),
                fig4: (0.2, 0.4, [0.05, 0.2]),
                fig3e: (1.0, 3.0, 0.02),
                max_points: 4000,
            }
        } else {
            Self {
                fig2: (0.2, 2.0, 3.0),
                fig2_points: 15_000,
                fig3: (100.0, 130.0, [3.0, 3.0]),
                // (1e-2, 1e-4, 4) spirals out for about 260 s before it reaches its attractor
                // (results/paper/REPRODUCTION.md, claim 3), so Fig. 4 starts at 400 s.
                fig4: (400.0, 405.0, [0.5, 0.5]),
                fig3e: (100.0, 1000.0, 1.0),
                max_points: Sampling::MAX_POINTS,
            }
        }
    }
}

/// Every figure of the paper at its parameters (the paper's constants), with `cfg`'s
/// tolerances: Fig. 1(b), Fig. 2, Figs. 3(a)–(d) and 4 with the return maps of their runs,
/// Fig. 3(e), and Fig. 5 from the sweep results in `sweep` (skipped, with a line, when it
/// has no points). `short`: seconds-long runs, the same figures.
pub fn paper(
    out: &Output,
    short: bool,
    sweep: &Path,
    cfg: &RodasConfig,
) -> Result<(), FigureError> {
    let plan = PaperPlan::new(short);
    let started = Instant::now();
    let mut index = Vec::new();

    out.figure(&force_figure(&[1.0, 4.0], 12.0)?, "fig1b")?;
    index.push(json!({"figure": "fig1b", "what": "f(v, V) for V = 1 and 4"}));

    let (dae_t_end, transient, t_end) = plan.fig2;
    let family = [1e-3, 1e-4, 1e-5]
        .into_iter()
        .map(|m| Params::new(1e-5, m, 1.0))
        .collect::<Result<_, _>>()?;
    let fig2_plan = DaePlan {
        ode: Params::new(1e-5, 1e-4, 1.0)?,
        family,
        dae_t_end,
        transient,
        t_end,
        max_points: plan.fig2_points,
        perturb: 0.01,
    };
    let (fig2, numbers2) = dae_figure(&fig2_plan, cfg, out)?;
    out.figure(&fig2, "fig2")?;
    out.json("fig2", &numbers2)?;
    index.push(json!({"figure": "fig2", "numbers": "fig2.json"}));

    phase_figures(out, &plan, cfg)?;
    index.push(
        json!({"figure": "sections", "what": "return maps F_n+1(F_n) of the Fig. 3 and 4 runs"}),
    );
    index.push(json!({"figure": "fig3", "numbers": "fig3-fig4.json"}));
    index.push(json!({"figure": "fig4", "numbers": "fig3-fig4.json"}));

    fig3e(out, &plan, cfg)?;
    index.push(json!({"figure": "fig3e", "numbers": "fig3e.json", "history": "fig3e.csv"}));

    match diagram::draw_sweep(sweep, out.dir(), "fig5")? {
        Some(files) => {
            out.log(&format!(
                "wrote {} and {} ({} points)",
                files.svg.display(),
                files.png.display(),
                files.points
            ));
            index.push(json!({"figure": "fig5", "sweep": sweep, "points": files.points}));
        }
        None => out.log(&format!(
            "no points in {}: fig5 skipped (run `peel sweep sweeps/paper-fig5.json`)",
            sweep.display()
        )),
    }
    out.json(
        "figures",
        &json!({
            "short": short, "rtol": cfg.common.rtol, "atol": cfg.common.atol,
            "figures": index, "wall_s": started.elapsed().as_secs_f64(),
        }),
    )
}

/// Figs. 3(a)–(d) and 4: `v`–`F` and `v(t)` at `I = 1e-2` for `m = 1e-4` and 0.1, at
/// `V = 1` and 4; the return maps of the four runs (`sections`); their numbers
/// (`fig3-fig4.json`).
fn phase_figures(out: &Output, plan: &PaperPlan, cfg: &RodasConfig) -> Result<(), FigureError> {
    let mut phase_json = Vec::new();
    let mut sections = Vec::new();
    for (fig, velocity, (transient, t_end, windows)) in
        [("fig3", 1.0, plan.fig3), ("fig4", 4.0, plan.fig4)]
    {
        let sampling = Sampling::new(transient, t_end, None, plan.max_points)?;
        let mut runs = Vec::new();
        for (j, m) in [1e-4, 0.1].into_iter().enumerate() {
            let p = Params::new(1e-2, m, velocity)?;
            let s = sampling.with_window(Some(windows[j]))?;
            runs.push((p, out.ode(p, cfg, 0.01, &s)?));
        }
        out.figure(&phase_figure(fig, velocity, &runs, t_end, windows)?, fig)?;
        for (p, tr) in &runs {
            phase_json.push(json!({"figure": fig, "run": tr.summary(p, sampling.transient, sampling.t_end, cfg)}));
            sections.push(return_map_plot(
                &format!("{fig}: m = {} kg, V = {} m/s", num(p.mass), num(p.velocity)),
                tr,
                RETURN_MAP_POINTS,
            ));
        }
    }
    let mut right = sections.split_off(2);
    let mut left = sections;
    for (j, p) in left.iter_mut().chain(right.iter_mut()).enumerate() {
        p.title = format!("({}) {}", letter(j), p.title);
    }
    out.figure(
        &Figure::new(
            "Return maps of the slips (section v = V, upward) at I = 1e-2 kg m²",
            vec![left, right],
        ),
        "sections",
    )?;
    out.json("fig3-fig4", &json!({ "runs": phase_json }))
}

/// Fig. 3(a)–(d) (`fig == "fig3"`) or Fig. 4 from the runs at `m = 1e-4` and 0.1.
fn phase_figure(
    fig: &str,
    velocity: f64,
    runs: &[(Params, Trajectory)],
    t_end: f64,
    windows: [f64; 2],
) -> Result<Figure, FigureError> {
    let vf = |j: usize, tag: char| -> Result<Plot, FigureError> {
        let (p, tr) = &runs[j];
        phase_plot(
            &format!("({tag}) v–F, m = {} kg", num(p.mass)),
            "trajectory",
            tr,
            velocity,
        )
    };
    let vt = |j: usize, tag: char| -> Plot {
        let (p, tr) = &runs[j];
        let w = Some((t_end - windows[j], t_end));
        time_plot(&format!("({tag}) v(t), m = {} kg", num(p.mass)), tr, w)
    };
    let title = format!("I = 1e-2 kg m², V = {velocity} m/s");
    Ok(if fig == "fig3" {
        Figure::new(
            format!("Fig. 3(a)–(d): {title}; f(v, 1) in red"),
            vec![vec![vf(0, 'a')?, vf(1, 'b')?], vec![vt(0, 'c'), vt(1, 'd')]],
        )
    } else {
        Figure::new(
            format!("Fig. 4: {title}; f(v, 4) in red"),
            vec![
                vec![vt(0, 'a')],
                vec![vt(1, 'b')],
                vec![vf(0, 'c')?, vf(1, 'd')?],
            ],
        )
    })
}

/// Fig. 3(e): the running largest exponent at `(1e-2, 0.1, 1)`, against the paper's 4.4 1/s.
fn fig3e(out: &Output, plan: &PaperPlan, cfg: &RodasConfig) -> Result<(), FigureError> {
    let (transient, t_measure, history_dt) = plan.fig3e;
    let hr = history_run(
        Params::new(1e-2, 0.1, 1.0)?,
        &cfg.clone().with_tangent_tol(1e-6, 1e-6),
        0.01,
        Settings {
            k: 1,
            zero: ZeroMode::Exact,
            transient,
            tangent_transient: 10.0f64.min(transient),
            t_measure,
            tau: 0.0,
            n_blocks: 20,
            history_dt,
            last_from_trace: false,
            ..Settings::default()
        },
        out,
    )?;
    let mut f3e = Figure::new(
        "Fig. 3(e): largest Lyapunov exponent, I = 1e-2 kg m², m = 0.1 kg, V = 1 m/s",
        vec![vec![history_plot_of(
            &hr,
            "(e) running λ1 (QR method)",
            Some((4.4, "paper: λ ≈ 4.4 1/s")),
        )]],
    );
    f3e.width = 1000;
    out.figure(&f3e, "fig3e")?;
    write_history(out, "fig3e", &hr)
}
