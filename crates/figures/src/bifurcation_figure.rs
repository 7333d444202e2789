//! `peel bifurcation`'s figure: the orbit diagram (the section values at every parameter
//! value, the up leg and the down leg in two colours) over `λ1` along the line (each leg a
//! line, each point's band a coloured mark on it).

use peel_sweep::bifurcation::{Band, BifurcationDef, BifurcationPoint};
use peel_sweep::continuation::Leg;

use crate::{Figure, Plot, Scale, Series, Style, BLACK_, PALETTE};

/// The colour of a leg: blue up, orange down.
fn leg_colour(l: Leg) -> [u8; 3] {
    match l {
        Leg::Up => PALETTE[0],
        Leg::Down => PALETTE[1],
    }
}

/// The colour of a band's marks (the diagram's palette for the classes they indicate).
fn band_colour(b: Band) -> [u8; 3] {
    match b {
        Band::FixedPoint => [0, 114, 178],
        Band::Periodic => [0, 158, 115],
        Band::Aperiodic => [240, 200, 0],
        Band::Chaotic => [213, 94, 0],
        Band::Failed => [0, 0, 0],
    }
}

/// The figure of `points` (any order) of `def`.
pub fn bifurcation_figure(def: &BifurcationDef, points: &[BifurcationPoint]) -> Figure {
    let x_scale = if def.log { Scale::Log } else { Scale::Linear };
    let fixed = |name: &str, v: f64| format!("{name} = {v}");
    let others: Vec<String> = [
        (
            "I",
            def.inertia,
            peel_sweep::bifurcation::ParamAxis::Inertia,
        ),
        ("m", def.mass, peel_sweep::bifurcation::ParamAxis::Mass),
        (
            "V",
            def.velocity,
            peel_sweep::bifurcation::ParamAxis::Velocity,
        ),
    ]
    .iter()
    .filter(|(_, _, a)| *a != def.axis)
    .map(|(n, v, _)| fixed(n, *v))
    .collect();
    let mut orbit = Plot::new(
        format!("{} at the upward crossings of v = V", def.variable.label()),
        def.axis.symbol(),
        def.variable.label(),
    );
    orbit.x_scale = x_scale;
    let mut lyap = Plot::new(
        "λ1 (the flow's zero exact); marks: band",
        def.axis.symbol(),
        "λ1 (1/s)",
    );
    lyap.x_scale = x_scale;
    for leg in [Leg::Up, Leg::Down] {
        let mut mine: Vec<&BifurcationPoint> = points.iter().filter(|p| p.leg == leg).collect();
        if mine.is_empty() {
            continue;
        }
        mine.sort_by_key(|p| p.index);
        let dots: Vec<(f64, f64)> = mine
            .iter()
            .flat_map(|p| p.section.iter().map(move |&y| (p.value, y)))
            .collect();
        orbit.series.push(Series::new(
            format!("{} leg", leg.as_str()),
            leg_colour(leg),
            Style::Dots(1),
            dots,
        ));
        let line: Vec<(f64, f64)> = mine
            .iter()
            .filter_map(|p| p.lambda1.map(|l| (p.value, l)))
            .collect();
        lyap.series.push(Series::new(
            format!("{} leg", leg.as_str()),
            leg_colour(leg),
            Style::Line(2),
            line,
        ));
    }
    for band in Band::ALL {
        let marks: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.band == band)
            .filter_map(|p| p.lambda1.map(|l| (p.value, l)))
            .collect();
        if !marks.is_empty() {
            lyap.series.push(Series::new(
                band.as_str(),
                band_colour(band),
                Style::Dots(3),
                marks,
            ));
        }
    }
    let xs: Vec<f64> = points.iter().map(|p| p.value).collect();
    if let (Some(lo), Some(hi)) = (
        xs.iter().copied().reduce(f64::min),
        xs.iter().copied().reduce(f64::max),
    ) {
        lyap.series.push(Series::new(
            "",
            BLACK_,
            Style::Dashed(1),
            vec![(lo, 0.0), (hi, 0.0)],
        ));
    }
    let mut f = Figure::new(
        format!(
            "Bifurcation diagram along {}, {}",
            def.axis.symbol(),
            others.join(", ")
        ),
        vec![vec![orbit], vec![lyap]],
    );
    f.width = 1000;
    f.row_height = 420;
    f
}
