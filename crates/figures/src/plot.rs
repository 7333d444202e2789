//! A panel's content: [`Plot`] (axes with units, [`Series`], notes, legend) and how its axis
//! ranges are fitted to the data. [`crate::panel`] draws it.

/// An axis scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    Linear,
    Log,
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    /// Joined by straight lines of this width (pixels).
    Line(u32),
    /// Dashed line of this width.
    Dashed(u32),
    /// Filled dots of this radius.
    Dots(u32),
    /// Crosses of this half-size.
    Crosses(u32),
}

/// One data series of a [`Plot`].
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// In the legend; empty: not in the legend.
    pub label: String,
    pub colour: [u8; 3],
    pub style: Style,
    pub points: Vec<(f64, f64)>,
}

impl Series {
    pub fn new(
        label: impl Into<String>,
        colour: [u8; 3],
        style: Style,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Self {
            label: label.into(),
            colour,
            style,
            points,
        }
    }
}

/// Colours: trajectories black as in the paper, `f(v, V)` red, then distinct hues.
pub const BLACK_: [u8; 3] = [0, 0, 0];
pub const RED_: [u8; 3] = [200, 30, 30];
pub const PALETTE: [[u8; 3]; 5] = [
    [20, 80, 200],
    [230, 120, 0],
    [0, 140, 70],
    [130, 50, 170],
    [120, 120, 120],
];

/// One panel: axes with units, series, and lines of notes in its upper-left corner.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_scale: Scale,
    pub y_scale: Scale,
    /// Fixed ranges; `None`: fitted to the data.
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    pub series: Vec<Series>,
    pub notes: Vec<String>,
    /// Where the legend goes (the notes go top left).
    pub legend: Corner,
}

/// A corner of the plotting area.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Corner {
    UpperRight,
    LowerRight,
}

impl Plot {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            x_range: None,
            y_range: None,
            series: Vec::new(),
            notes: Vec::new(),
            legend: Corner::UpperRight,
        }
    }

    pub(crate) fn labels(&self) -> impl Iterator<Item = &str> {
        self.series
            .iter()
            .map(|s| s.label.as_str())
            .filter(|l| !l.is_empty())
    }

    /// The axis ranges: the fixed ones, else the data's, padded, with `band` pixels of room
    /// above the data (for the notes and legend) when the plotting area is `height` pixels
    /// tall.
    pub(crate) fn ranges(&self, height: u32, band: u32) -> ((f64, f64), (f64, f64)) {
        let usable = |s: Scale, v: f64| v.is_finite() && (s == Scale::Linear || v > 0.0);
        let fit = |scale: Scale, fixed: Option<(f64, f64)>, pick: &dyn Fn(&(f64, f64)) -> f64| {
            if let Some(r) = fixed {
                return r;
            }
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for s in &self.series {
                for p in &s.points {
                    let v = pick(p);
                    if usable(scale, v) {
                        lo = lo.min(v);
                        hi = hi.max(v);
                    }
                }
            }
            pad_range(scale, lo, hi)
        };
        let x = fit(self.x_scale, self.x_range, &|p| p.0);
        let mut y = fit(self.y_scale, self.y_range, &|p| p.1);
        if self.y_range.is_none() && band > 0 && height > 0 {
            // The data keep the lower (1 - room) of the height.
            let room = (band as f64 / height as f64).min(0.6);
            let grow = room / (1.0 - room);
            y = match self.y_scale {
                Scale::Linear => (y.0, y.1 + (y.1 - y.0) * grow),
                Scale::Log => {
                    let (a, b) = (y.0.log10(), y.1.log10());
                    (y.0, 10f64.powf(b + (b - a) * grow))
                }
            };
        }
        (x, y)
    }
}

fn pad_range(scale: Scale, lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return match scale {
            Scale::Linear => (0.0, 1.0),
            Scale::Log => (0.1, 10.0),
        };
    }
    match scale {
        Scale::Linear => {
            // Data constant to 1e-4 of their magnitude (a periodic orbit's section points,
            // equal up to rounding) get ±5 %, so they show as one point, not as noise.
            let mag = lo.abs().max(hi.abs());
            if hi - lo <= 1e-4 * mag || hi <= lo {
                let mid = 0.5 * (lo + hi);
                let d = if mag > 0.0 { 0.05 * mag } else { 0.05 };
                (mid - d, mid + d)
            } else {
                let d = 0.04 * (hi - lo);
                (lo - d, hi + d)
            }
        }
        Scale::Log => {
            let (a, b) = (lo.log10(), hi.log10());
            let d = if b - a <= 0.0 { 0.3 } else { 0.05 * (b - a) };
            (10f64.powf(a - d), 10f64.powf(b + d))
        }
    }
}
