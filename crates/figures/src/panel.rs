//! The layout engine: one [`Plot`] drawn into a panel, its notes and legend placed in a band
//! above the data so that they never cover it.

use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::plot::{Corner, Plot, Scale, Style};
use crate::render::{DrawResult, FONT};
use crate::text::{linear_label, tick_label};

/// The symbol of a series in the legend.
enum LegendMark {
    Line(ShapeStyle),
    Dash(ShapeStyle),
    Dot(u32, RGBColor),
    Cross(u32, ShapeStyle),
}

fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

/// Where the notes and the legend go: the band above the data holds the notes (top left)
/// and the legend (top right), side by side when they fit, else the legend below the notes.
#[derive(Debug, Clone, Copy)]
struct Band {
    /// Height of the band (pixels).
    height: u32,
    /// Top of the legend when stacked below the notes (pixels from the plotting area's top).
    legend_top: Option<i32>,
    /// Width of the legend box (pixels).
    legend_w: i32,
}

const LINE_H: u32 = 17;

fn band_of<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    plot: &Plot,
    plot_w: u32,
) -> Result<Band, DrawingAreaErrorKind<DB::ErrorType>> {
    let font: TextStyle = (FONT, 13).into_font().into();
    let mut notes_w = 0;
    for n in &plot.notes {
        notes_w = notes_w.max(area.estimate_text_size(n, &font)?.0);
    }
    let (mut labels_w, mut n_labels) = (0, 0u32);
    for l in plot.labels() {
        labels_w = labels_w.max(area.estimate_text_size(l, &font)?.0);
        n_labels += 1;
    }
    // plotters' legend box: 30 px for the symbol and 10 px margins.
    let legend_w = labels_w + 50;
    let notes_h = if plot.notes.is_empty() {
        0
    } else {
        plot.notes.len() as u32 * LINE_H + 10
    };
    let legend_h = match plot.legend {
        Corner::UpperRight if n_labels > 0 => n_labels * LINE_H + 26,
        _ => 0,
    };
    let stacked = notes_h > 0 && legend_h > 0 && notes_w + legend_w + 30 > plot_w;
    Ok(Band {
        height: if stacked {
            notes_h + legend_h
        } else {
            notes_h.max(legend_h)
        },
        legend_top: stacked.then_some(notes_h as i32),
        legend_w: legend_w as i32,
    })
}

/// Draws `plot` into `area`: caption, axes, series, legend and notes.
pub(crate) fn draw_plot<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    plot: &Plot,
) -> DrawResult<DB> {
    // The plotting area: the panel less the caption, the axis labels and the margins.
    let (w, h) = area.dim_in_pixel();
    let band = band_of(area, plot, w.saturating_sub(90))?;
    let ((x0, x1), (y0, y1)) = plot.ranges(h.saturating_sub(100), band.height);
    let mut b = ChartBuilder::on(area);
    b.caption(&plot.title, (FONT, 17))
        .margin(8)
        .margin_right(16)
        .x_label_area_size(44)
        .y_label_area_size(64);
    match (plot.x_scale, plot.y_scale) {
        (Scale::Linear, Scale::Linear) => {
            fill(area, band, b.build_cartesian_2d(x0..x1, y0..y1)?, plot)
        }
        (Scale::Linear, Scale::Log) => fill(
            area,
            band,
            b.build_cartesian_2d(x0..x1, (y0..y1).log_scale())?,
            plot,
        ),
        (Scale::Log, Scale::Linear) => fill(
            area,
            band,
            b.build_cartesian_2d((x0..x1).log_scale(), y0..y1)?,
            plot,
        ),
        (Scale::Log, Scale::Log) => fill(
            area,
            band,
            b.build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())?,
            plot,
        ),
    }
}

/// The mesh, the series, the legend and the notes of `plot` on `chart`, inside `area`.
fn fill<'a, DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    band: Band,
    mut chart: ChartContext<'a, DB, Cartesian2d<X, Y>>,
    plot: &Plot,
) -> DrawResult<DB>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let fmt = |scale: Scale| -> fn(&f64) -> String {
        match scale {
            Scale::Linear => |v| linear_label(*v),
            Scale::Log => |v| tick_label(*v),
        }
    };
    let (xf, yf) = (fmt(plot.x_scale), fmt(plot.y_scale));
    chart
        .configure_mesh()
        .x_desc(plot.x_label.as_str())
        .y_desc(plot.y_label.as_str())
        .x_labels(7)
        .y_labels(7)
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(BLACK.mix(0.08))
        .draw()?;
    if draw_series(&mut chart, plot)? {
        let (plot_w, _) = chart.plotting_area().dim_in_pixel();
        chart
            .configure_series_labels()
            .position(match (plot.legend, band.legend_top) {
                (Corner::UpperRight, Some(top)) => {
                    SeriesLabelPosition::Coordinate(plot_w as i32 - band.legend_w - 5, top)
                }
                (Corner::UpperRight, None) => SeriesLabelPosition::UpperRight,
                (Corner::LowerRight, _) => SeriesLabelPosition::LowerRight,
            })
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font((FONT, 13))
            .draw()?;
    }
    if !plot.notes.is_empty() {
        let (ax, ay) = area.get_base_pixel();
        let (px, py) = chart.plotting_area().get_base_pixel();
        let (x, y) = (px - ax + 8, py - ay + 6);
        for (j, line) in plot.notes.iter().enumerate() {
            area.draw(&Text::new(
                line.clone(),
                (x, y + (LINE_H as usize * j) as i32),
                (FONT, 13).into_font().color(&BLACK),
            ))?;
        }
    }
    Ok(())
}

/// Draws the series of `plot` on `chart`, each in its style; whether any is in the legend.
fn draw_series<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    plot: &Plot,
) -> Result<bool, DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let mut legend = false;
    for s in &plot.series {
        let col = rgb(s.colour);
        let pts = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite());
        let (anno, mark) = match s.style {
            Style::Line(w) => {
                let st = ShapeStyle::from(&col).stroke_width(w);
                let a = chart.draw_series(LineSeries::new(pts, st))?;
                (a, LegendMark::Line(st))
            }
            Style::Dashed(w) => {
                let st = ShapeStyle::from(&col).stroke_width(w);
                let a = chart.draw_series(DashedLineSeries::new(pts, 7, 5, st))?;
                (a, LegendMark::Dash(st))
            }
            Style::Dots(r) => {
                let a = chart.draw_series(pts.map(|p| Circle::new(p, r, col.filled())))?;
                (a, LegendMark::Dot(r, col))
            }
            Style::Crosses(r) => {
                let st = ShapeStyle::from(&col).stroke_width(2);
                let a = chart.draw_series(pts.map(|p| Cross::new(p, r, st)))?;
                (a, LegendMark::Cross(r, st))
            }
        };
        if !s.label.is_empty() {
            let anno = anno.label(s.label.as_str());
            match mark {
                LegendMark::Line(st) => {
                    anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], st))
                }
                LegendMark::Dash(st) => {
                    anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 7, y)], st))
                }
                LegendMark::Dot(r, col) => {
                    anno.legend(move |(x, y)| Circle::new((x + 9, y), r, col.filled()))
                }
                LegendMark::Cross(r, st) => {
                    anno.legend(move |(x, y)| Cross::new((x + 9, y), r, st))
                }
            };
            legend = true;
        }
    }
    Ok(legend)
}
