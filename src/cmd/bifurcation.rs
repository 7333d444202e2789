//! `peel bifurcation`: the orbit diagram along one parameter, up and down, resumable.

use std::io::IsTerminal;
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};
use peel_sweep::bifurcation::{self, BIFURCATION_FILE};

use crate::cli::BifurcationArgs;
use crate::report::usage;

pub fn bifurcation(a: BifurcationArgs) -> Result<ExitCode> {
    let def = a.definition()?;
    if a.draw_only {
        return draw_only(&a, &def);
    }
    let n = def.steps * if def.both_ways { 2 } else { 1 };
    let bar = (!a.quiet && std::io::stderr().is_terminal()).then(|| {
        let pb = ProgressBar::new(n as u64);
        pb.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} points, ETA {eta}",
            )
            .expect("valid template"),
        );
        pb.enable_steady_tick(Duration::from_millis(200));
        pb
    });
    eprintln!(
        "peel bifurcation: {} values of {} from {} to {}{} -> {}",
        def.steps,
        def.axis.symbol(),
        def.from,
        def.to,
        if def.both_ways { ", up and down" } else { "" },
        a.out.display()
    );
    let progress = |done: usize, total: usize| match &bar {
        Some(pb) => pb.set_position(done as u64),
        None if a.quiet => {}
        None => eprintln!("peel bifurcation: {done}/{total} points"),
    };
    let never = AtomicBool::new(false);
    let points = bifurcation::run(&def, &a.out, a.force_new, &progress, &never).map_err(|e| {
        if e.is_usage() {
            usage(e.to_string())
        } else {
            anyhow::Error::from(e)
        }
    })?;
    if let Some(pb) = &bar {
        pb.finish_and_clear();
    }
    let fig = peel_figures::bifurcation_figure(&def, &points);
    let files = fig.save(&a.out, "bifurcation")?;
    let failed = points.iter().filter(|p| p.error.is_some()).count();
    eprintln!(
        "peel bifurcation: {} points in {}, figure {} and {}{}",
        points.len(),
        a.out.join(BIFURCATION_FILE).display(),
        files.svg.display(),
        files.png.display(),
        if failed > 0 {
            format!("; {failed} points failed (their `error`)")
        } else {
            String::new()
        }
    );
    Ok(ExitCode::SUCCESS)
}

/// The figure of the points in `a.out`, which must hold this line.
fn draw_only(a: &BifurcationArgs, def: &bifurcation::BifurcationDef) -> Result<ExitCode> {
    let file = a.out.join(bifurcation::DEFINITION_FILE);
    let text =
        std::fs::read_to_string(&file).map_err(|e| usage(format!("{}: {e}", file.display())))?;
    let held: bifurcation::BifurcationDef =
        serde_json::from_str(&text).map_err(|e| usage(format!("{}: {e}", file.display())))?;
    if &held != def {
        return Err(usage(format!(
            "{} holds another line than these flags give",
            a.out.display()
        )));
    }
    let points = bifurcation::read_points(&a.out.join(BIFURCATION_FILE))?;
    let files = peel_figures::bifurcation_figure(def, &points).save(&a.out, "bifurcation")?;
    eprintln!(
        "peel bifurcation: {} of {} points drawn to {}",
        points.len(),
        def.steps * if def.both_ways { 2 } else { 1 },
        files.svg.display()
    );
    Ok(ExitCode::SUCCESS)
}
