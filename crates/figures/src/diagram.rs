//! The phase diagram of a sweep: one panel per pull velocity V, the I–m plane on log axes
//! (x = m, y = I, as in the paper's Fig. 5), one symbol per class, drawn by the crate's
//! renderer to SVG and PNG.
//!
//! Symbols: the paper's for its four classes (periodic ●, long periodic ×, marginally
//! chaotic ○, chaotic ∗, the asterisk drawn as three strokes), and for the others fixed
//! point □, quasi-periodic △, undecided ◇ (grey) and failed ■ (red). Every class is in the
//! legend, with its count.

use std::path::{Path, PathBuf};

use peel_sweep::store::{read_points, read_sweep_file, POINTS_FILE};
use peel_sweep::{Class, PointResult};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::render::{write_svg_png, DrawResult, Drawing, FONT};
use crate::text::tick_label;
use crate::FigureError;

/// File names of the diagram in a results directory.
pub const SVG_FILE: &str = "phase-diagram.svg";
pub const PNG_FILE: &str = "phase-diagram.png";

/// The files written by [`draw_dir`] and [`draw_sweep`].
#[derive(Debug, Clone)]
pub struct DiagramFiles {
    pub svg: PathBuf,
    pub png: PathBuf,
    /// Points drawn.
    pub points: usize,
    /// Panels (distinct V).
    pub panels: usize,
}

/// The symbol's name in the legend.
pub fn label(c: Class) -> &'static str {
    match c {
        Class::FixedPoint => "fixed point",
        Class::Periodic => "periodic",
        Class::LongPeriodic => "long periodic",
        Class::QuasiPeriodic => "quasi-periodic",
        Class::MarginallyChaotic => "marginally chaotic",
        Class::Chaotic => "chaotic",
        Class::Undecided => "undecided",
        Class::Failed => "failed",
    }
}

fn colour(c: Class) -> RGBColor {
    match c {
        Class::Periodic | Class::LongPeriodic | Class::MarginallyChaotic | Class::Chaotic => BLACK,
        Class::FixedPoint => RGBColor(0, 90, 200),
        Class::QuasiPeriodic => RGBColor(0, 140, 60),
        Class::Undecided => RGBColor(140, 140, 140),
        Class::Failed => RGBColor(210, 0, 0),
    }
}

/// Draws the symbol of class `c` centred at `(x, y)` (pixels of `area`), `r` its radius.
fn symbol<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    c: Class,
    r: i32,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let col = colour(c);
    let line = ShapeStyle::from(&col).stroke_width(2);
    let stroke = |pts: Vec<(i32, i32)>| area.draw(&PathElement::new(pts, line));
    match c {
        Class::Periodic => area.draw(&Circle::new((x, y), r, col.filled())),
        Class::MarginallyChaotic => area.draw(&Circle::new((x, y), r, line)),
        Class::LongPeriodic => {
            stroke(vec![(x - r, y - r), (x + r, y + r)])?;
            stroke(vec![(x - r, y + r), (x + r, y - r)])
        }
        Class::Chaotic => {
            // ∗: three strokes through the centre, at 90°, 30° and 150°.
            let rf = r as f64 * 1.15;
            for deg in [90.0f64, 30.0, 150.0] {
                let (s, co) = deg.to_radians().sin_cos();
                let (dx, dy) = ((rf * co).round() as i32, (rf * s).round() as i32);
                stroke(vec![(x - dx, y - dy), (x + dx, y + dy)])?;
            }
            Ok(())
        }
        Class::FixedPoint => {
            let h = r * 4 / 5;
            stroke(vec![
                (x - h, y - h),
                (x + h, y - h),
                (x + h, y + h),
                (x - h, y + h),
                (x - h, y - h),
            ])
        }
        Class::QuasiPeriodic => stroke(vec![
            (x, y - r),
            (x + r, y + r * 3 / 4),
            (x - r, y + r * 3 / 4),
            (x, y - r),
        ]),
        Class::Undecided => stroke(vec![
            (x, y - r),
            (x + r, y),
            (x, y + r),
            (x - r, y),
            (x, y - r),
        ]),
        Class::Failed => {
            let h = r * 3 / 4;
            area.draw(&Rectangle::new(
                [(x - h, y - h), (x + h, y + h)],
                col.filled(),
            ))
        }
    }
}

/// The log-axis range of a set of values: padded, and holding at least one power of ten so
/// that the axis has a labelled tick.
fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && *v > 0.0) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.1, 10.0);
    }
    let (a, b) = (lo.log10(), hi.log10());
    let pad = if b - a <= 0.0 {
        0.5
    } else {
        ((b - a) * 0.08).max(0.2)
    };
    let (mut a, mut b) = (a - pad, b + pad);
    if b.floor() < a.ceil() {
        a = a.floor();
        b = b.ceil();
    }
    (10f64.powf(a), 10f64.powf(b))
}

/// The distinct velocities, ascending.
fn velocities(points: &[PointResult]) -> Vec<f64> {
    let mut vs: Vec<f64> = points.iter().map(|p| p.velocity).collect();
    vs.sort_by(f64::total_cmp);
    vs.dedup_by(|a, b| a.to_bits() == b.to_bits());
    vs
}

/// Symbols shrink on dense grids so that neighbours do not overlap.
fn symbol_radius(points: &[PointResult]) -> i32 {
    let distinct = |f: fn(&PointResult) -> f64| {
        let mut v: Vec<u64> = points.iter().map(|p| f(p).to_bits()).collect();
        v.sort_unstable();
        v.dedup();
        v.len().max(1) as f64
    };
    let (nm, ni) = (distinct(|p| p.mass), distinct(|p| p.inertia));
    ((330.0 / (3.0 * nm.max(ni))).floor() as i32).clamp(2, 6)
}

/// Panels per row for `n` panels.
fn columns(n: usize) -> usize {
    match n {
        0..=3 => n.max(1),
        _ => (n as f64).sqrt().ceil() as usize,
    }
}

const PANEL_W: u32 = 430;
const PANEL_H: u32 = 400;
const TITLE_H: u32 = 44;
const LEGEND_ROW_H: u32 = 30;
const LEGEND_ITEM_W: u32 = 215;

/// The size (pixels) of the diagram of `points`.
fn figure_size(points: &[PointResult]) -> (u32, u32) {
    let n = velocities(points).len().max(1);
    let cols = columns(n) as u32;
    let rows = n.div_ceil(cols as usize) as u32;
    let width = (cols * PANEL_W).max(2 * LEGEND_ITEM_W + 40);
    let (_, legend_rows) = legend_layout(width);
    (
        width,
        TITLE_H + rows * PANEL_H + legend_rows * LEGEND_ROW_H + 16,
    )
}

/// Legend items per row and rows, balanced: 8 items in rows of 4 rather than 7 + 1.
fn legend_layout(width: u32) -> (u32, u32) {
    let n = Class::ALL.len() as u32;
    let max_per_row = ((width.saturating_sub(20)) / LEGEND_ITEM_W).clamp(1, n);
    let rows = n.div_ceil(max_per_row);
    (n.div_ceil(rows), rows)
}

/// The diagram of `points` under `title`.
struct PhaseDiagram<'a> {
    points: &'a [PointResult],
    title: &'a str,
}

impl Drawing for PhaseDiagram<'_> {
    fn size(&self) -> (u32, u32) {
        figure_size(self.points)
    }

    fn render<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> DrawResult<DB> {
        root.fill(&WHITE)?;
        let (width, height) = root.dim_in_pixel();
        let points = self.points;
        let vs = velocities(points);
        let n = vs.len().max(1);
        let cols = columns(n);
        let rows = n.div_ceil(cols);
        let (per_row, legend_rows) = legend_layout(width);
        let legend_h = legend_rows * LEGEND_ROW_H + 16;

        let body = root.titled(self.title, (FONT, 22))?;
        let (panels_area, legend_area) = body.split_vertically(height - TITLE_H - legend_h);
        let x = log_range(points.iter().map(|p| p.mass));
        let y = log_range(points.iter().map(|p| p.inertia));
        let panels = panels_area.split_evenly((rows, cols));
        for (k, v) in vs.iter().enumerate() {
            draw_panel(&root, &panels[k], points, *v, (x, y))?;
        }
        draw_legend(&root, &legend_area, points, per_row as usize)?;
        root.present()
    }
}

/// The panel of velocity `v`: its points' symbols on the I–m axes of ranges `(x, y)`.
fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    area: &DrawingArea<DB, Shift>,
    points: &[PointResult],
    v: f64,
    ((xlo, xhi), (ylo, yhi)): ((f64, f64), (f64, f64)),
) -> DrawResult<DB> {
    let here: Vec<&PointResult> = points
        .iter()
        .filter(|p| p.velocity.to_bits() == v.to_bits())
        .collect();
    let caption = format!("V = {v} m/s ({} points)", here.len());
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, 17))
        .margin(10)
        .margin_right(18)
        .x_label_area_size(44)
        .y_label_area_size(62)
        .build_cartesian_2d((xlo..xhi).log_scale(), (ylo..yhi).log_scale())?;
    let x_fmt = |v: &f64| tick_label(*v);
    let y_fmt = |v: &f64| tick_label(*v);
    chart
        .configure_mesh()
        .x_desc("m (kg)")
        .y_desc("I (kg m²)")
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(BLACK.mix(0.12))
        .draw()?;
    let r = symbol_radius(points);
    for p in &here {
        let at = chart.backend_coord(&(p.mass, p.inertia));
        symbol(root, at, p.class, r)?;
    }
    Ok(())
}

/// The legend under the panels: every class, with its count, `per_row` to a row.
fn draw_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    legend_area: &DrawingArea<DB, Shift>,
    points: &[PointResult],
    per_row: usize,
) -> DrawResult<DB> {
    let (width, _) = root.dim_in_pixel();
    let (lx0, ly0) = legend_area.get_base_pixel();
    let used_cols = per_row.min(Class::ALL.len());
    let total_w = used_cols as i32 * LEGEND_ITEM_W as i32;
    let x_start = lx0 + ((width as i32 - total_w) / 2).max(10);
    for (j, &c) in Class::ALL.iter().enumerate() {
        let (row, col) = ((j / per_row) as i32, (j % per_row) as i32);
        let x = x_start + col * LEGEND_ITEM_W as i32;
        let y = ly0 + 12 + row * LEGEND_ROW_H as i32 + LEGEND_ROW_H as i32 / 2;
        symbol(root, (x + 8, y), c, 6)?;
        let count = points.iter().filter(|p| p.class == c).count();
        let text = format!("{} ({count})", label(c));
        root.draw(&Text::new(
            text,
            (x + 22, y - 8),
            (FONT, 15).into_font().color(&BLACK),
        ))?;
    }
    Ok(())
}

/// Draws the diagram of `points` to `svg` and `png`.
pub fn draw(
    points: &[PointResult],
    title: &str,
    svg: &Path,
    png: &Path,
) -> Result<(), FigureError> {
    write_svg_png(&PhaseDiagram { points, title }, svg, png)
}

/// Draws the diagram of the sweep in `dir` to `out/<stem>.svg` and `.png`, titled with the
/// sweep's name.
fn draw_named(
    dir: &Path,
    points: &[PointResult],
    out: &Path,
    stem: &str,
) -> Result<DiagramFiles, FigureError> {
    let title = format!(
        "{}: phase diagram in the I–m plane ({} points)",
        sweep_name(dir),
        points.len()
    );
    let files = DiagramFiles {
        svg: out.join(format!("{stem}.svg")),
        png: out.join(format!("{stem}.png")),
        points: points.len(),
        panels: velocities(points).len(),
    };
    draw(points, &title, &files.svg, &files.png)?;
    Ok(files)
}

/// Redraws `phase-diagram.svg` and `.png` of a results directory from its `points.jsonl`
/// (nothing is recomputed; a torn last line is skipped). The title is the sweep's name from
/// `sweep.json`, or the directory's name.
pub fn draw_dir(dir: &Path) -> Result<DiagramFiles, FigureError> {
    let points_path = dir.join(POINTS_FILE);
    let points = read_points(&points_path)?;
    if points.is_empty() {
        return Err(FigureError::NoPoints { path: points_path });
    }
    draw_named(dir, &points, dir, "phase-diagram")
}

/// The diagram of the sweep in `dir` as a figure, `out/<stem>.svg` and `.png` (creating
/// `out`); `None` when `dir` has no points.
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
    draw_named(dir, &points, out, stem).map(Some)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_hold_a_decade() {
        let (lo, hi) = log_range([2e-3, 5e-3].into_iter());
        assert!(lo <= 1e-3 + 1e-18 || hi >= 1e-2 - 1e-15, "{lo} {hi}");
        let (lo, hi) = log_range([1e-5, 1e-2].into_iter());
        assert!(lo < 1e-5 && hi > 1e-2);
    }
}
