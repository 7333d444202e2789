//! A results directory's diagram: the points read back, the view chosen, the regions of its
//! mesh computed, the images and the page written.

use std::path::Path;

use peel_sweep::refine::Lattice;
use peel_sweep::store::{read_points, read_sweep_file, POINTS_FILE};
use peel_sweep::{PointResult, SweepDefinition};

use super::chart::{draw_with, velocities};
use super::options::{DiagramFiles, DiagramOptions, View, HTML_FILE};
use super::page::write_page;
use super::regions::{regions, PanelRegions};
use crate::FigureError;

/// The definition recorded in `dir/sweep.json`, if it can be read.
fn definition(dir: &Path) -> Option<SweepDefinition> {
    let sf = read_sweep_file(dir).ok()?;
    SweepDefinition::from_recorded(&sf.definition, dir.join("sweep.json")).ok()
}

/// What is drawn: the title, the view, and the regions when the view has them.
struct Plan {
    title: String,
    view: View,
    regions: Option<Vec<PanelRegions>>,
    lattice: Option<Lattice>,
}

fn plan(dir: &Path, points: &[PointResult], view: View) -> Plan {
    let def = definition(dir);
    let lattice = def.as_ref().map(Lattice::of);
    let refined = def.as_ref().is_some_and(|d| d.refine.is_some());
    // Regions need the lattice of sweep.json; without it only symbols can be drawn.
    let view = match (view, &lattice) {
        (View::Auto, Some(_)) if refined => View::Regions,
        (View::Regions, Some(_)) => View::Regions,
        _ => View::Symbols,
    };
    let regions = match (&lattice, view) {
        (Some(l), View::Regions) => Some(regions(l, points)),
        _ => None,
    };
    let n = points.len();
    Plan {
        title: format!(
            "{}: phase diagram in the I–m plane ({n} points)",
            sweep_name(dir)
        ),
        view,
        regions,
        lattice,
    }
}

/// Draws the diagram of the sweep in `dir` to `out/<stem>.svg` and `.png`, titled with the
/// sweep's name.
fn draw_named(
    dir: &Path,
    points: &[PointResult],
    out: &Path,
    stem: &str,
    opts: &DiagramOptions,
) -> Result<(DiagramFiles, Plan), FigureError> {
    let plan = plan(dir, points, opts.view);
    let files = DiagramFiles {
        svg: out.join(format!("{stem}.svg")),
        png: out.join(format!("{stem}.png")),
        html: None,
        points: points.len(),
        panels: velocities(points).len(),
        view: plan.view,
    };
    draw_with(
        points,
        &plan.title,
        plan.regions.as_deref(),
        opts.paper_symbols,
        &files.svg,
        &files.png,
    )?;
    Ok((files, plan))
}

/// [`draw_dir_with`] in the default view.
pub fn draw_dir(dir: &Path) -> Result<DiagramFiles, FigureError> {
    draw_dir_with(dir, &DiagramOptions::default())
}

/// Redraws `phase-diagram.svg` and `.png` of a results directory from its `points.jsonl`
/// (nothing is recomputed; a torn last line is skipped), and writes the interactive page
/// `phase-diagram.html` beside them. The title is the sweep's name from `sweep.json`, or
/// the directory's name.
pub fn draw_dir_with(dir: &Path, opts: &DiagramOptions) -> Result<DiagramFiles, FigureError> {
    let points_path = dir.join(POINTS_FILE);
    let points = read_points(&points_path)?;
    if points.is_empty() {
        return Err(FigureError::NoPoints { path: points_path });
    }
    let (mut files, plan) = draw_named(dir, &points, dir, "phase-diagram", opts)?;
    // The page always offers the regions, when the lattice is known, as a layer to switch.
    let page_regions = match (plan.regions, &plan.lattice) {
        (Some(r), _) => Some(r),
        (None, Some(l)) => Some(regions(l, &points)),
        (None, None) => None,
    };
    let html = dir.join(HTML_FILE);
    write_page(
        &html,
        &plan.title,
        &points,
        page_regions.as_deref(),
        plan.view == View::Regions,
    )?;
    files.html = Some(html);
    Ok(files)
}

/// The diagram of the sweep in `dir` as a figure, `out/<stem>.svg` and `.png` (creating
/// `out`), in the default view; `None` when `dir` has no points.
pub fn draw_sweep(dir: &Path, out: &Path, stem: &str) -> Result<Option<DiagramFiles>, FigureError> {
    let path = dir.join(POINTS_FILE);
    if !path.is_file() {
        return Ok(None);
    }
    let points = read_points(&path)?;
    if points.is_empty() {
        return Ok(None);
    }
    std::fs::create_dir_all(out).map_err(|e| FigureError::io("create", out, e))?;
    draw_named(dir, &points, out, stem, &DiagramOptions::default()).map(|(f, _)| Some(f))
}

/// The sweep's name: the `name` of `DIR/sweep.json`, else the directory's name.
pub fn sweep_name(dir: &Path) -> String {
    read_sweep_file(dir)
        .ok()
        .and_then(|sf| {
            sf.definition
                .get("name")
                .and_then(|n| n.as_str())
                .map(str::to_string)
        })
        .or_else(|| dir.file_name().map(|n| n.to_string_lossy().into_owned()))
        .unwrap_or_else(|| "sweep".into())
}
