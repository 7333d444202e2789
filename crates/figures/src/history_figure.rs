//! `peel plot lyapunov-history` and Fig. 3(e): the running Lyapunov exponents of one point,
//! computed or read back from a `peel lyapunov --history` file, with the estimates from the
//! first 1/16, 1/8, … of the run and their block errors; and that CSV format.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;
use std::time::Instant;

use peel_lyapunov::{kaplan_yorke, spectrum, HistoryPoint, Settings, Spectrum};
use peel_model::{Params, TapeModel};
use peel_solver::RodasConfig;
use serde_json::json;

use crate::plot::PALETTE;
use crate::text::{point_label, LabelStyle};
use crate::RunningEstimate;
use crate::{error_bars, history_plot, running_estimates, Figure, FigureError, Output, Plot};

/// A run of the spectrum with its history, and how it was made.
#[derive(Debug, Clone)]
pub struct HistoryRun {
    pub params: Params,
    pub settings: Settings,
    /// The solver's settings, the tangent tolerance included.
    pub cfg: RodasConfig,
    pub spectrum: Spectrum,
    pub wall_s: f64,
}

/// Computes the spectrum at `params` from the perturbed fixed point, with the running
/// estimates every `settings.history_dt`.
pub fn history_run(
    params: Params,
    cfg: &RodasConfig,
    perturb: f64,
    settings: Settings,
    out: &Output,
) -> Result<HistoryRun, FigureError> {
    let model = TapeModel::new(params)?;
    let start = Instant::now();
    let sp = spectrum(
        &model,
        cfg,
        0.0,
        model.perturbed_start(perturb),
        &settings,
        None,
    )?;
    let wall_s = start.elapsed().as_secs_f64();
    out.log(&format!(
        "{}: λ1 = {:.4} ± {:.4} 1/s over {} s, {} steps, {:.1} s wall",
        point_label(
            params.inertia,
            params.mass,
            params.velocity,
            LabelStyle::Short
        ),
        sp.exponents[0],
        sp.stderr[0],
        sp.t_measured,
        sp.stats.n_steps,
        wall_s
    ));
    Ok(HistoryRun {
        params,
        settings,
        cfg: cfg.clone(),
        spectrum: sp,
        wall_s,
    })
}

/// A run read back from a `peel lyapunov --history` file (`t,lambda1,…`): the exponents
/// are its last row, their errors from the blocks of the history (`settings.n_blocks`).
pub fn history_from_csv(
    path: &Path,
    params: Params,
    cfg: &RodasConfig,
    mut settings: Settings,
) -> Result<HistoryRun, FigureError> {
    let history = read_csv(path)?;
    let Some(last) = history.last().cloned() else {
        return Err(FigureError::input(path, "no history rows"));
    };
    settings.k = last.exponents.len();
    settings.t_measure = last.t;
    let full = running_estimates(&history, &[last.t], settings.n_blocks);
    let stderr = full
        .first()
        .map_or(vec![f64::NAN; settings.k], |r| r.stderr.clone());
    let spectrum = Spectrum {
        kaplan_yorke: kaplan_yorke(&last.exponents),
        exponents: last.exponents.clone(),
        stderr,
        // A history file does not say which exponent, if any, was the exact zero.
        zero_index: None,
        flow_defect: None,
        trace_mean: f64::NAN,
        liouville_mismatch: None,
        from_trace: None,
        t_measured: last.t,
        stats: Default::default(),
        history,
        final_state: Vec::new(),
        final_t: f64::NAN,
    };
    Ok(HistoryRun {
        params,
        settings,
        cfg: cfg.clone(),
        spectrum,
        wall_s: 0.0,
    })
}

/// The rows of a history CSV (a header, then `t,lambda1,…`).
fn read_csv(path: &Path) -> Result<Vec<HistoryPoint>, FigureError> {
    let text =
        std::fs::read_to_string(path).map_err(|e| FigureError::input(path, e.to_string()))?;
    let mut history = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        if line.trim().is_empty() {
            continue;
        }
        let vals: Vec<f64> = line
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| FigureError::input(path, format!("line {}: {e}", i + 1)))?;
        if vals.len() < 2 {
            return Err(FigureError::input(
                path,
                format!("line {}: expected t,lambda1,...", i + 1),
            ));
        }
        history.push(HistoryPoint {
            t: vals[0],
            exponents: vals[1..].to_vec(),
        });
    }
    Ok(history)
}

/// Writes `history` as CSV, `t,lambda1,…,lambda<k>`, every number in `{:e}`.
pub fn write_csv(path: &Path, k: usize, history: &[HistoryPoint]) -> Result<(), FigureError> {
    let file = File::create(path).map_err(|e| FigureError::io("create", path, e))?;
    let mut w = BufWriter::new(file);
    let mut rows = || -> std::io::Result<()> {
        write!(w, "t")?;
        for j in 0..k {
            write!(w, ",lambda{}", j + 1)?;
        }
        writeln!(w)?;
        for h in history {
            write!(w, "{:e}", h.t)?;
            for l in &h.exponents {
                write!(w, ",{l:e}")?;
            }
            writeln!(w)?;
        }
        w.flush()
    };
    rows().map_err(|e| FigureError::io("write", path, e))
}

/// The estimates from the first 1/16, 1/8, …, all of the measured time, with block errors.
fn estimates_of(r: &HistoryRun) -> Vec<RunningEstimate> {
    let t = r.spectrum.history.last().map_or(0.0, |h| h.t);
    let lengths: Vec<f64> = [16.0, 8.0, 4.0, 2.0, 1.0].iter().map(|d| t / d).collect();
    running_estimates(&r.spectrum.history, &lengths, r.settings.n_blocks)
}

/// The running exponents of `r` with the error bars of λ1, and `reference` as a dashed line.
pub(crate) fn history_plot_of(r: &HistoryRun, title: &str, reference: Option<(f64, &str)>) -> Plot {
    let mut p = history_plot(
        title,
        &r.spectrum.history,
        &r.spectrum.exponents,
        &r.spectrum.stderr,
        reference,
    );
    p.series.extend(error_bars(&estimates_of(r), 0, PALETTE[0]));
    p
}

/// The numbers of a run: its history as `<stem>.csv`, its settings, exponents and running
/// estimates as `<stem>.json`.
pub fn write_history(out: &Output, stem: &str, r: &HistoryRun) -> Result<(), FigureError> {
    let dir = out.dir();
    std::fs::create_dir_all(dir).map_err(|e| FigureError::io("create", dir, e))?;
    write_csv(
        &dir.join(format!("{stem}.csv")),
        r.settings.k,
        &r.spectrum.history,
    )?;
    let p = &r.params;
    out.json(
        stem,
        &json!({
            "inertia": p.inertia, "mass": p.mass, "velocity": p.velocity,
            "settings": r.settings, "rtol": r.cfg.common.rtol, "atol": r.cfg.common.atol,
            "tangent_tol": r.cfg.common.tangent_rtol,
            "exponents": r.spectrum.exponents, "stderr": r.spectrum.stderr,
            "t_measured": r.spectrum.t_measured, "stats": r.spectrum.stats, "wall_s": r.wall_s,
            "running_estimates": estimates_of(r),
        }),
    )
}

/// `peel plot lyapunov-history`: the figure of `r` (with `reference` as a dashed line and
/// the λ axis fixed to `y_range`), then [`write_history`].
pub fn write_history_figure(
    out: &Output,
    stem: &str,
    r: &HistoryRun,
    reference: Option<f64>,
    y_range: Option<(f64, f64)>,
) -> Result<(), FigureError> {
    let mut plot = history_plot_of(
        r,
        "running Lyapunov exponents (QR method)",
        reference.map(|v| (v, "reference")),
    );
    plot.y_range = y_range;
    let p = &r.params;
    let mut fig = Figure::new(
        point_label(p.inertia, p.mass, p.velocity, LabelStyle::Short),
        vec![vec![plot]],
    );
    fig.width = 1000;
    out.figure(&fig, stem)?;
    write_history(out, stem, r)
}
