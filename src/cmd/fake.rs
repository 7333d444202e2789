//! The test-only classifiers behind the hidden `--fake-classify-ms N` and `--fake-circle`:
//! cheap, deterministic results that depend only on the point, so that the sweep machinery
//! (resume, shards, refinement, Slurm) can be tested without the cost of the real classifier.

use std::time::Duration;

use anyhow::Result;
use peel_model::Params;
use peel_sweep::{Class, ClassifierSettings, ClassifyError, PointResult};

use crate::cli::FakeArgs;
use crate::report::usage;

/// A circle in the (log10 I, log10 m) plane: the known boundary that refinement must find.
#[derive(Debug, Clone, Copy)]
pub struct Circle {
    pub log_inertia: f64,
    pub log_mass: f64,
    pub radius: f64,
}

impl Circle {
    /// `--fake-circle LOG10_I,LOG10_M,RADIUS` (decades).
    pub fn parse(s: &str) -> Result<Circle> {
        let parts: Vec<f64> = s
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| {
                usage(format!(
                    "--fake-circle {s:?}: expected LOG10_I,LOG10_M,RADIUS"
                ))
            })?;
        match parts[..] {
            [i, m, r] if i.is_finite() && m.is_finite() && r.is_finite() && r > 0.0 => Ok(Circle {
                log_inertia: i,
                log_mass: m,
                radius: r,
            }),
            _ => Err(usage(format!(
                "--fake-circle {s:?}: expected LOG10_I,LOG10_M,RADIUS with RADIUS > 0"
            ))),
        }
    }

    /// Strictly inside.
    pub fn contains(&self, p: &Params) -> bool {
        let (di, dm) = (
            p.inertia.log10() - self.log_inertia,
            p.mass.log10() - self.log_mass,
        );
        di * di + dm * dm < self.radius * self.radius
    }
}

/// The fake classifier: sleeps `ms` per point, then returns a synthetic result: a fixed
/// point outside the unstable window of V; inside it, with a `circle`, chaotic inside the
/// circle and periodic outside, else one of the four oscillating classes by position in the
/// I–m plane.
#[derive(Debug, Clone, Copy)]
pub struct Fake {
    pub ms: u64,
    pub circle: Option<Circle>,
}

impl Fake {
    pub fn classify(&self, p: &Params, settings: &ClassifierSettings) -> PointResult {
        std::thread::sleep(Duration::from_millis(self.ms));
        static WINDOW: std::sync::OnceLock<(f64, f64)> = std::sync::OnceLock::new();
        let (lo, hi) = *WINDOW.get_or_init(peel_model::unstable_window);
        let class = if p.velocity <= lo || p.velocity >= hi {
            Class::FixedPoint
        } else if let Some(c) = self.circle {
            if c.contains(p) {
                Class::Chaotic
            } else {
                Class::Periodic
            }
        } else {
            let k = (-(p.inertia.log10() + p.mass.log10()) + p.velocity).round() as i64;
            [
                Class::Periodic,
                Class::LongPeriodic,
                Class::MarginallyChaotic,
                Class::Chaotic,
            ][k.rem_euclid(4) as usize]
        };
        let note = match self.circle {
            Some(c) => format!(
                "fake classifier (--fake-classify-ms {} --fake-circle {},{},{})",
                self.ms, c.log_inertia, c.log_mass, c.radius
            ),
            None => format!("fake classifier (--fake-classify-ms {})", self.ms),
        };
        PointResult {
            class,
            exponents: vec![0.0, -p.velocity, -1.0 / p.mass],
            stderr: vec![0.0; 3],
            period: (class == Class::Periodic).then_some(1.0 / p.velocity),
            section_points: Some(1),
            t_transient: 1.0,
            t_measured: 2.0,
            error: Some(ClassifyError::Synthetic { note }.into()),
            ..PointResult::empty(p, settings)
        }
    }

    /// The fake of the flags, if any: `--fake-circle` alone sleeps 0 ms.
    pub fn of_flags(a: &FakeArgs) -> Result<Option<Fake>> {
        let circle = a.fake_circle.as_deref().map(Circle::parse).transpose()?;
        Ok(match (a.fake_classify_ms, circle) {
            (None, None) => None,
            (ms, circle) => Some(Fake {
                ms: ms.unwrap_or(0),
                circle,
            }),
        })
    }

    /// The flags that give this fake to another `peel` (the Slurm tasks).
    pub fn flags(&self) -> String {
        let mut s = format!(" --fake-classify-ms {}", self.ms);
        if let Some(c) = self.circle {
            s.push_str(&format!(
                " --fake-circle {},{},{}",
                c.log_inertia, c.log_mass, c.radius
            ));
        }
        s
    }
}
