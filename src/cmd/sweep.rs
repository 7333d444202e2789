//! `peel classify`, `peel sweep`, `peel check` and `peel diagram`: the front end of
//! peel-sweep (`peel merge` and `peel slurm` are in `cluster`); the diagram is drawn by
//! peel-figures once a sweep has run.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Result;
use peel_figures::diagram;
use peel_model::Params;
use peel_sweep::refine::{RefineSummary, Stop};
use peel_sweep::store;
use peel_sweep::testing::Synthetic;
use peel_sweep::{
    Class, Classifier, ExponentKind, PointResult, Progress, RunOptions, Runner, Shard,
    SweepDefinition, SweepSummary, TapeClassifier,
};
use serde::Deserialize;

use super::fake;
use super::sweep_log::SweepLog;
use crate::cli::{classifier_settings, threads, CheckArgs, ClassifyArgs, DiagramArgs, SweepArgs};
use crate::report::{fig_err, fmt_duration, point_label, sweep_err, usage, LabelStyle};

/// The default sweep of `peel sweep` without a FILE.
const QUICK_SWEEP: &str = include_str!("../../sweeps/quick.json");
const QUICK_SWEEP_NAME: &str = "sweeps/quick.json (built in)";

/// The classifier of a run: the tape model's, or the hidden flags' synthetic one.
fn classifier(fake: &Option<Synthetic>) -> &dyn Classifier {
    match fake {
        Some(f) => f,
        None => &TapeClassifier,
    }
}

/// The evidence of a result in a few lines of text.
fn evidence(r: &PointResult) -> Vec<String> {
    let mut out = Vec::new();
    if !r.exponents.is_empty() {
        let e: Vec<String> = r
            .exponents
            .iter()
            .enumerate()
            .map(|(j, l)| match (r.exponent_kinds.get(j), r.stderr.get(j)) {
                (Some(ExponentKind::ExactZero), _) => "0 (exact)".to_string(),
                (Some(ExponentKind::UpperBound), _) => format!("< {l:.1}"),
                (_, Some(s)) if *s > 0.0 => format!("{l:+.4e} ± {s:.1e}"),
                _ => format!("{l:+.4e}"),
            })
            .collect();
        out.push(format!("exponents (1/s): {}", e.join(", ")));
    }
    let mut line = Vec::new();
    if let Some(p) = r.period {
        line.push(format!("period {p:.6} s"));
    }
    if let Some(n) = r.section_points {
        line.push(format!("section points {n}"));
    }
    line.push(format!("transient {:.1} s", r.t_transient));
    line.push(format!("measured {:.1} s", r.t_measured));
    if let Some(m) = r.liouville_mismatch {
        line.push(format!("Liouville mismatch {m:.1e}"));
    }
    out.push(line.join(", "));
    out.push(format!(
        "cost: {} steps ({} rejected), {:.2} s wall",
        r.stats.n_steps, r.stats.n_rejected, r.wall_s
    ));
    if let Some(d) = r.flow_tangent_defect {
        out.push(format!(
            "flow-direction defect {:+.2e} 1/s (largest relative error per step {:.1e})",
            d.rate, d.max_relative
        ));
    }
    if let Some(e) = &r.error {
        out.push(format!("error: {e}"));
    }
    out
}

pub fn classify_cmd(a: ClassifyArgs) -> Result<ExitCode> {
    let params = a.point.params()?;
    let settings = classifier_settings(a.settings.as_deref())?;
    let start = Instant::now();
    let mut r = peel_sweep::classify(&params, &settings);
    if r.wall_s == 0.0 {
        r.wall_s = start.elapsed().as_secs_f64();
    }
    if a.json {
        println!("{}", serde_json::to_string(&r)?);
    } else {
        println!(
            "{}: {}",
            point_label(r.inertia, r.mass, r.velocity, LabelStyle::Exact),
            r.class
        );
        for l in evidence(&r) {
            println!("  {l}");
        }
        if !r.evidence.chain.is_empty() {
            println!("  evidence:");
            for (i, l) in r.evidence.chain.iter().enumerate() {
                println!("  {}. {l}", i + 1);
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

pub fn sweep(a: SweepArgs) -> Result<ExitCode> {
    let def = match &a.file {
        Some(f) => SweepDefinition::from_file(f),
        None => SweepDefinition::from_json_str(QUICK_SWEEP, QUICK_SWEEP_NAME),
    }
    .map_err(sweep_err)?;
    let shard = a.shard()?;
    let opts = run_options(&a, &def, shard)?;
    let fake = fake::of_flags(&a.fake)?;
    let total = match shard {
        Some((s, _)) => peel_sweep::shard::shard_points(&def, s).len(),
        None => def.len(),
    };
    let log = SweepLog::new(a.quiet, total, opts.out_dir.clone());
    log.line(match shard {
        Some((s, from)) => format!(
            "peel sweep: {} shard {s} (from {from}): {} of {} points, fingerprint {} -> {}",
            def.name,
            total,
            def.len(),
            def.fingerprint(),
            opts.out_dir.join(s.points_file()).display()
        ),
        None => format!(
            "peel sweep: {} ({} points, fingerprint {}) -> {}",
            def.name,
            total,
            def.fingerprint(),
            opts.out_dir.display()
        ),
    });
    let result = Runner::new(&def, opts.clone())
        .classifier(classifier(&fake))
        .progress(|p: &Progress<'_>| log.on_progress(p))
        .run();
    log.finish();
    let summary = result.map_err(sweep_err)?;
    match shard {
        Some((s, _)) => report_shard(&summary, s, &opts.out_dir),
        None => report_sweep(&summary, &opts.out_dir)?,
    }
    print!("{}", summary.table());
    Ok(ExitCode::SUCCESS)
}

/// The run options of the flags, checked against the definition.
fn run_options(
    a: &SweepArgs,
    def: &SweepDefinition,
    shard: Option<(Shard, &'static str)>,
) -> Result<RunOptions> {
    if let (Some((s, from)), true) = (shard, a.force_new) {
        return Err(usage(format!(
            "--force-new cannot be used for shard {s} (from {from}): the other shards share \
             the directory"
        )));
    }
    if let Some(k) = a.level {
        match (&def.refine, shard) {
            (None, _) => return Err(usage("--level is for refined sweeps (a `refine` object)")),
            (_, None) => return Err(usage("--level runs one level of a shard: give --shard I/N")),
            (Some(r), _) if k > r.levels as usize => {
                return Err(usage(format!(
                    "--level {k}: the sweep has levels 0 to {}",
                    r.levels
                )))
            }
            _ => {}
        }
    }
    Ok(RunOptions {
        out_dir: a.out.clone().unwrap_or_else(|| def.default_output()),
        threads: threads(a.threads)?,
        force_new: a.force_new,
        shard: shard.map(|(s, _)| s),
        level: a.level,
    })
}

/// What a shard's run did and what to run next.
fn report_shard(summary: &SweepSummary, s: Shard, out_dir: &Path) {
    eprintln!(
        "peel sweep: shard {s}: {} points ({} computed, {} resumed) on {} threads in {}; \
         wrote {}; when all {} shards are done: peel merge {}",
        summary.points,
        summary.computed,
        summary.resumed,
        summary.threads,
        fmt_duration(summary.wall_s_run),
        out_dir.join(s.points_file()).display(),
        s.count,
        out_dir.display()
    );
    if let Some(r) = &summary.refine {
        eprintln!("peel sweep: {}", refine_note(r, Some(s)));
    }
}

/// Draws the diagram of a finished sweep and says what was written.
fn report_sweep(summary: &SweepSummary, out_dir: &Path) -> Result<()> {
    if let Some(r) = &summary.refine {
        eprintln!("peel sweep: {}", refine_note(r, None));
    }
    let files = diagram::draw_dir(out_dir).map_err(fig_err)?;
    eprintln!(
        "peel sweep: {} points ({} computed, {} resumed) on {} threads in {}; wrote {}, {}, {}, {}, {}",
        summary.points,
        summary.computed,
        summary.resumed,
        summary.threads,
        fmt_duration(summary.wall_s_run),
        out_dir.join(store::POINTS_FILE).display(),
        out_dir.join(store::SUMMARY_FILE).display(),
        files.svg.display(),
        files.png.display(),
        html_path(&files)
    );
    Ok(())
}

/// The page of a diagram, for the log line.
pub fn html_path(files: &diagram::DiagramFiles) -> String {
    files
        .html
        .as_ref()
        .map(|p| p.display().to_string())
        .unwrap_or_default()
}

fn view_name(v: diagram::View) -> &'static str {
    match v {
        diagram::View::Regions => "regions",
        _ => "symbols",
    }
}

/// How far a refined sweep went: points per level against a full grid at the finest
/// spacing, and why it stopped; for a shard, what to run next.
pub fn refine_note(r: &RefineSummary, shard: Option<Shard>) -> String {
    let points: usize = r.points_per_level.iter().sum();
    let levels = r.points_per_level.len();
    let per_level: Vec<String> = r.points_per_level.iter().map(usize::to_string).collect();
    let why = match r.stop {
        Stop::Pending => match shard {
            Some(_) => format!(
                "level {} is still being classified by other shards; when they are done, run \
                 the next level (or peel merge)",
                levels - 1
            ),
            None => format!("level {} is incomplete", levels - 1),
        },
        Stop::Finest => format!("reached the finest level, {}", r.levels),
        Stop::Resolved => format!("level {} splits no cell", levels - 1),
        Stop::MaxPoints => format!(
            "level {levels} would add {} points, past max_points",
            r.refused
        ),
    };
    format!(
        "refined: {points} points in levels 0..{} ({}), {:.2}% of the {} points of a full grid \
         at the finest spacing; {why}",
        levels - 1,
        per_level.join(" + "),
        100.0 * r.fraction_of_full_grid,
        r.full_grid_points
    )
}

/// One entry of a known-points file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Known {
    inertia: f64,
    mass: f64,
    velocity: f64,
    expected: Class,
    source: String,
}

pub fn check(a: CheckArgs) -> Result<ExitCode> {
    let path = &a.file;
    let text =
        std::fs::read_to_string(path).map_err(|e| usage(format!("{}: {e}", path.display())))?;
    let known: Vec<Known> =
        serde_json::from_str(&text).map_err(|e| usage(format!("{}: {e}", path.display())))?;
    if known.is_empty() {
        return Err(usage(format!("{}: no points", path.display())));
    }
    let mut params = Vec::with_capacity(known.len());
    for (j, k) in known.iter().enumerate() {
        let p = Params::new(k.inertia, k.mass, k.velocity)
            .map_err(|e| usage(format!("{}: entry {j}: {e}", path.display())))?;
        params.push(p);
    }
    let settings = classifier_settings(a.settings.as_deref())?;
    let threads = threads(a.threads)?;
    let fake = a.fake_classify_ms.map(|ms| Synthetic {
        sleep_ms: ms,
        circle: None,
    });
    eprintln!(
        "peel check: classifying {} known points from {}",
        params.len(),
        path.display()
    );
    let progress = |done: usize, n: usize, r: &PointResult| {
        eprintln!(
            "peel check: [{done}/{n}] {}: {} ({:.1} s)",
            point_label(r.inertia, r.mass, r.velocity, LabelStyle::Exact),
            r.class,
            r.wall_s
        )
    };
    let results =
        peel_sweep::classify_list(&params, &settings, classifier(&fake), threads, &progress)
            .map_err(sweep_err)?;
    let mut mismatches = 0;
    for (k, r) in known.iter().zip(&results) {
        let ok = r.class == k.expected;
        if !ok {
            mismatches += 1;
        }
        println!(
            "{} {}: expected {}, found {}  [{}]",
            if ok { "ok      " } else { "MISMATCH" },
            point_label(k.inertia, k.mass, k.velocity, LabelStyle::Exact),
            k.expected,
            r.class,
            k.source
        );
        if !ok {
            for l in evidence(r) {
                println!("           {l}");
            }
        }
    }
    println!(
        "peel check: {} of {} points as expected, {} mismatched",
        known.len() - mismatches,
        known.len(),
        mismatches
    );
    Ok(if mismatches == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

pub fn diagram(a: DiagramArgs) -> Result<ExitCode> {
    let dir: PathBuf = a.dir.clone();
    if !dir.is_dir() {
        return Err(usage(format!("{}: not a directory", dir.display())));
    }
    let files = diagram::draw_dir_with(&dir, &a.options()).map_err(fig_err)?;
    let points = store::read_points(&dir.join(store::POINTS_FILE)).map_err(sweep_err)?;
    let sf = store::read_sweep_file(&dir).ok();
    let name = sf
        .as_ref()
        .and_then(|s| {
            s.definition
                .get("name")
                .and_then(|n| n.as_str())
                .map(str::to_string)
        })
        .unwrap_or_default();
    let summary = SweepSummary::from_points(
        &name,
        sf.as_ref().map(|s| s.fingerprint.as_str()).unwrap_or(""),
        &points,
    );
    if a.summary {
        store::write_summary(&dir, &summary).map_err(sweep_err)?;
        peel_sweep::parquet::write_parquet(&dir, &points).map_err(sweep_err)?;
        eprintln!(
            "peel diagram: wrote {} and {} ({} points)",
            dir.join("summary.json").display(),
            dir.join("points.parquet").display(),
            points.len()
        );
    }
    eprintln!(
        "peel diagram: {} points in {} panels ({} view); wrote {}, {} and {}",
        files.points,
        files.panels,
        view_name(files.view),
        files.svg.display(),
        files.png.display(),
        html_path(&files)
    );
    print!("{}", summary.table());
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refine_note_as_the_readme_quotes_it() {
        let r = RefineSummary {
            levels: 2,
            points_per_level: vec![9, 16, 36],
            stop: Stop::Finest,
            refused: 0,
            full_grid_points: 81,
            fraction_of_full_grid: 61.0 / 81.0,
        };
        assert_eq!(
            refine_note(&r, None),
            "refined: 61 points in levels 0..2 (9 + 16 + 36), 75.31% of the 81 points of a \
             full grid at the finest spacing; reached the finest level, 2"
        );
        let pending = RefineSummary {
            stop: Stop::Pending,
            ..r
        };
        assert!(
            refine_note(&pending, Some(Shard::new(0, 4).unwrap())).ends_with(
                "level 2 is still being classified by other shards; when they are done, run the \
                 next level (or peel merge)"
            )
        );
    }
}
