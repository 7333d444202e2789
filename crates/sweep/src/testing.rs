//! Synthetic classifiers for testing the sweep machinery (resume, shards, refinement,
//! continuation, Slurm, the diagrams) without the cost of the real one. Each is a
//! deterministic [`Classifier`] whose answer is known in advance:
//!
//! - [`Mosaic`]: the six oscillating and fixed classes in stripes of the (log I, log m, V)
//!   space, every field of the record a function of the point (a full record to compare).
//! - [`Circle`]: chaotic inside a circle of the (log10 I, log10 m) plane, periodic outside,
//!   a fixed point above a velocity: the known boundary refinement must find.
//! - [`Bautin`]: the attractors of the Bautin normal form along m (a focus stable below
//!   μ = 0 and a cycle that exists above μ = −1/2, μ = log10(m / 1e-2)), so a continuation's
//!   up and down legs disagree exactly on (−1/2, 0).
//! - [`Synthetic`]: the command line's hidden `--fake-classify-ms N [--fake-circle ...]`: it
//!   sleeps, then answers like [`Circle`] or by position, a fixed point outside the
//!   model's unstable window of V; its final state is the point itself, so a continuation's
//!   records show which neighbour seeded them.
//!
//! [`ignoring_seed`] makes a classifier of any `Fn(&Params) -> PointResult`.

use std::time::Duration;

use peel_model::Params;

use crate::classify::{Fingerprint, StartKind};
use crate::{Attractor, Class, Classifier, ClassifierSettings, ClassifyError, PointResult};

/// A classifier of `f`, which sees the point only (settings and seed ignored).
pub fn ignoring_seed<F>(f: F) -> impl Classifier
where
    F: Fn(&Params) -> PointResult + Sync,
{
    move |p: &Params, _: &ClassifierSettings, _: Option<[f64; 4]>| f(p)
}

/// Six classes in stripes; see the module docs.
#[derive(Debug, Clone, Copy, Default)]
pub struct Mosaic;

impl Mosaic {
    /// The stripe of `p`: 0..6.
    pub fn stripe(p: &Params) -> usize {
        ((p.inertia.log10() * 7.0 + p.mass.log10() * 3.0 + p.velocity)
            .abs()
            .round() as usize)
            % 6
    }

    /// The class of `p`.
    pub fn class(p: &Params) -> Class {
        [
            Class::FixedPoint,
            Class::Periodic,
            Class::LongPeriodic,
            Class::QuasiPeriodic,
            Class::MarginallyChaotic,
            Class::Chaotic,
        ][Self::stripe(p)]
    }
}

impl Classifier for Mosaic {
    fn classify(&self, p: &Params, _: &ClassifierSettings, _: Option<[f64; 4]>) -> PointResult {
        let k = Self::stripe(p);
        PointResult {
            class: Self::class(p),
            exponents: vec![p.inertia.ln(), -p.mass, 1.0 / 3.0],
            stderr: vec![1e-3, 0.0, 0.1],
            period: Some(p.velocity.sqrt()),
            section_points: Some(k),
            t_transient: 100.0 * p.mass,
            t_measured: 1000.0 / 7.0,
            liouville_mismatch: Some(1e-9 * p.velocity),
            error: None,
            ..PointResult::empty(p, &ClassifierSettings::default())
        }
    }
}

/// A circle in the (log10 I, log10 m) plane: chaotic strictly inside, periodic outside, a
/// fixed point at `V > fixed_above`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    pub log_inertia: f64,
    pub log_mass: f64,
    pub radius: f64,
    pub fixed_above: f64,
}

impl Circle {
    /// Strictly inside.
    pub fn contains(&self, p: &Params) -> bool {
        let (di, dm) = (
            p.inertia.log10() - self.log_inertia,
            p.mass.log10() - self.log_mass,
        );
        di * di + dm * dm < self.radius * self.radius
    }

    /// The class of `p`.
    pub fn class(&self, p: &Params) -> Class {
        if p.velocity > self.fixed_above {
            Class::FixedPoint
        } else if self.contains(p) {
            Class::Chaotic
        } else {
            Class::Periodic
        }
    }
}

impl Classifier for Circle {
    fn classify(&self, p: &Params, s: &ClassifierSettings, _: Option<[f64; 4]>) -> PointResult {
        PointResult {
            class: self.class(p),
            exponents: vec![0.5, -1.0],
            stderr: vec![0.01, 0.0],
            t_transient: 3.0,
            ..PointResult::empty(p, s)
        }
    }
}

/// The Bautin normal form's attractors along m; see the module docs. The state is x = 0
/// (the focus) or 1 (the cycle) in `final_state[0]`; without a seed the settings' starts
/// begin at the focus.
#[derive(Debug, Clone, Copy, Default)]
pub struct Bautin;

impl Bautin {
    /// Where the cycle folds: it exists for μ above this.
    pub const FOLD: f64 = -0.5;

    /// μ of a point.
    pub fn mu(p: &Params) -> f64 {
        (p.mass / 1e-2).log10()
    }
}

impl Classifier for Bautin {
    fn classify(&self, p: &Params, s: &ClassifierSettings, seed: Option<[f64; 4]>) -> PointResult {
        let mu = Self::mu(p);
        let on_cycle = match seed {
            Some(y) if y[0] != 0.0 => mu > Self::FOLD,
            _ => mu >= 0.0,
        };
        let mut a = Attractor::of_class(if on_cycle {
            Class::Periodic
        } else {
            Class::FixedPoint
        });
        a.starts = vec![if seed.is_some() {
            StartKind::Seed
        } else {
            StartKind::FixedPoint
        }];
        a.final_state = [if on_cycle { 1.0 } else { 0.0 }, 0.0, 0.0, 1.0];
        a.fingerprint = if on_cycle {
            a.period = Some(1.0);
            Fingerprint::from_windows(&[vec![1.0]], vec![1.0])
        } else {
            Fingerprint::fixed_point(&[0.0], 1e-6)
        };
        let mut r = PointResult::empty(p, s);
        r.class = a.class;
        r.period = a.period;
        r.final_state = Some(a.final_state);
        r.attractors = vec![a];
        r
    }
}

/// The command line's fake classifier; see the module docs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Synthetic {
    /// Milliseconds to sleep per point (a stand-in for the work).
    pub sleep_ms: u64,
    /// Classes by a circle instead of by position.
    pub circle: Option<Circle>,
}

impl Synthetic {
    fn class(&self, p: &Params) -> Class {
        static WINDOW: std::sync::OnceLock<(f64, f64)> = std::sync::OnceLock::new();
        let (lo, hi) = *WINDOW.get_or_init(peel_model::unstable_window);
        if p.velocity <= lo || p.velocity >= hi {
            return Class::FixedPoint;
        }
        if let Some(c) = self.circle {
            return if c.contains(p) {
                Class::Chaotic
            } else {
                Class::Periodic
            };
        }
        let k = (-(p.inertia.log10() + p.mass.log10()) + p.velocity).round() as i64;
        [
            Class::Periodic,
            Class::LongPeriodic,
            Class::MarginallyChaotic,
            Class::Chaotic,
        ][k.rem_euclid(4) as usize]
    }

    /// What the record's note says made it.
    fn note(&self) -> String {
        match self.circle {
            Some(c) => format!(
                "fake classifier (--fake-classify-ms {} --fake-circle {},{},{})",
                self.sleep_ms, c.log_inertia, c.log_mass, c.radius
            ),
            None => format!("fake classifier (--fake-classify-ms {})", self.sleep_ms),
        }
    }
}

impl Classifier for Synthetic {
    fn classify(&self, p: &Params, s: &ClassifierSettings, _: Option<[f64; 4]>) -> PointResult {
        std::thread::sleep(Duration::from_millis(self.sleep_ms));
        let class = self.class(p);
        PointResult {
            class,
            exponents: vec![0.0, -p.velocity, -1.0 / p.mass],
            stderr: vec![0.0; 3],
            period: (class == Class::Periodic).then_some(1.0 / p.velocity),
            section_points: Some(1),
            t_transient: 1.0,
            t_measured: 2.0,
            final_state: Some([p.inertia, p.mass, p.velocity, 0.0]),
            error: Some(ClassifyError::Synthetic { note: self.note() }.into()),
            ..PointResult::empty(p, s)
        }
    }
}
