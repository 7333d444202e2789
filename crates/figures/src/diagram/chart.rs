//! The diagram as a drawing: panels of the I–m plane (one per V) on log axes and the
//! legend, in either view.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::region_view::{class_colour, dot, draw_regions, swatch};
use super::regions::PanelRegions;
use super::symbols::{colour, label, mark};
use crate::render::{write_svg_png, DrawResult, Drawing, FONT};
use crate::text::tick_label;
use crate::FigureError;
use peel_sweep::{Class, PointResult};
use std::path::Path;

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
pub(crate) fn velocities(points: &[PointResult]) -> Vec<f64> {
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

/// The size (pixels) of the diagram of `points` under `title`: wide enough for the title
/// (about 12.5 pixels a character at 22 px) even with a single panel.
fn figure_size(points: &[PointResult], title: &str) -> (u32, u32) {
    let n = velocities(points).len().max(1);
    let cols = columns(n) as u32;
    let rows = n.div_ceil(cols as usize) as u32;
    let title_w = (title.chars().count() as f64 * 12.5) as u32 + 40;
    let width = (cols * PANEL_W).max(2 * LEGEND_ITEM_W + 40).max(title_w);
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

/// The diagram of `points` under `title`; with `regions`, the regions view.
struct PhaseDiagram<'a> {
    points: &'a [PointResult],
    title: &'a str,
    regions: Option<&'a [PanelRegions]>,
    paper_symbols: bool,
}

impl PhaseDiagram<'_> {
    /// The point or legend mark of class `c` at `at`.
    fn mark<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        at: (i32, i32),
        p: &PointResult,
        r: i32,
    ) -> DrawResult<DB> {
        match (self.regions, self.paper_symbols) {
            (None, _) => mark(area, at, p, r, colour),
            (Some(_), true) => mark(area, at, p, r, class_colour),
            (Some(_), false) => dot(area, at, p, (r - 2).max(2)),
        }
    }
}

impl Drawing for PhaseDiagram<'_> {
    fn size(&self) -> (u32, u32) {
        figure_size(self.points, self.title)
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
            self.draw_panel(&root, &panels[k], *v, (x, y))?;
        }
        self.draw_legend(&root, &legend_area, per_row as usize)?;
        root.present()
    }
}

impl PhaseDiagram<'_> {
    /// The panel of velocity `v`: its regions (in the regions view) and its points on the I–m
    /// axes of ranges `(x, y)`.
    fn draw_panel<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        area: &DrawingArea<DB, Shift>,
        v: f64,
        ((xlo, xhi), (ylo, yhi)): ((f64, f64), (f64, f64)),
    ) -> DrawResult<DB> {
        let points = self.points;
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
        if let Some(panel) = self
            .regions
            .and_then(|rs| rs.iter().find(|r| r.velocity.to_bits() == v.to_bits()))
        {
            draw_regions(&mut chart, panel)?;
        }
        let r = symbol_radius(points);
        for p in &here {
            let at = chart.backend_coord(&(p.mass, p.inertia));
            self.mark(root, at, p, r)?;
        }
        Ok(())
    }

    /// The legend under the panels: every class, with its count, `per_row` to a row (and the
    /// colour of its regions, in the regions view).
    fn draw_legend<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        legend_area: &DrawingArea<DB, Shift>,
        per_row: usize,
    ) -> DrawResult<DB> {
        let points = self.points;
        let (width, _) = root.dim_in_pixel();
        let (lx0, ly0) = legend_area.get_base_pixel();
        let used_cols = per_row.min(Class::ALL.len());
        let total_w = used_cols as i32 * LEGEND_ITEM_W as i32;
        let x_start = lx0 + ((width as i32 - total_w) / 2).max(10);
        for (j, &c) in Class::ALL.iter().enumerate() {
            let (row, col) = ((j / per_row) as i32, (j % per_row) as i32);
            let x = x_start + col * LEGEND_ITEM_W as i32;
            let y = ly0 + 12 + row * LEGEND_ROW_H as i32 + LEGEND_ROW_H as i32 / 2;
            if self.regions.is_some() {
                swatch(root, (x + 8, y), c)?;
            }
            let example = PointResult {
                class: c,
                ..points[0].clone()
            };
            self.mark(root, (x + 8, y), &example, 6)?;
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
}

/// Draws the diagram of `points` to `svg` and `png`.
pub fn draw(
    points: &[PointResult],
    title: &str,
    svg: &Path,
    png: &Path,
) -> Result<(), FigureError> {
    draw_with(points, title, None, false, svg, png)
}

/// [`draw`] in the regions view when `regions` are given, the points as the paper's
/// symbols with `paper_symbols`.
pub(crate) fn draw_with(
    points: &[PointResult],
    title: &str,
    regions: Option<&[PanelRegions]>,
    paper_symbols: bool,
    svg: &Path,
    png: &Path,
) -> Result<(), FigureError> {
    let d = PhaseDiagram {
        points,
        title,
        regions,
        paper_symbols,
    };
    write_svg_png(&d, svg, png)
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
