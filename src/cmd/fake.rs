//! The hidden `--fake-classify-ms N` and `--fake-circle` flags: the synthetic classifier of
//! the library ([`peel_sweep::testing::Synthetic`]), so that the sweep machinery (resume,
//! shards, refinement, continuation, Slurm) can be tested through the command line without
//! the cost of the real classifier.

use anyhow::Result;
use peel_sweep::testing::{Circle, Synthetic};

use crate::cli::FakeArgs;
use crate::report::usage;

/// `--fake-circle LOG10_I,LOG10_M,RADIUS` (decades).
fn parse_circle(s: &str) -> Result<Circle> {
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
            // The synthetic classifier's fixed points come from the model's window of V.
            fixed_above: f64::INFINITY,
        }),
        _ => Err(usage(format!(
            "--fake-circle {s:?}: expected LOG10_I,LOG10_M,RADIUS with RADIUS > 0"
        ))),
    }
}

/// The fake of the flags, if any: `--fake-circle` alone sleeps 0 ms.
pub fn of_flags(a: &FakeArgs) -> Result<Option<Synthetic>> {
    let circle = a.fake_circle.as_deref().map(parse_circle).transpose()?;
    Ok(match (a.fake_classify_ms, circle) {
        (None, None) => None,
        (ms, circle) => Some(Synthetic {
            sleep_ms: ms.unwrap_or(0),
            circle,
        }),
    })
}

/// The flags that give this fake to another `peel` (the Slurm tasks).
pub fn flags(f: &Synthetic) -> String {
    let mut s = format!(" --fake-classify-ms {}", f.sleep_ms);
    if let Some(c) = f.circle {
        s.push_str(&format!(
            " --fake-circle {},{},{}",
            c.log_inertia, c.log_mass, c.radius
        ));
    }
    s
}
