//! Generators that read points side by side: `compare:<a>:<b>`, two results directories of
//! the same grid computed two ways (another integrator, another commit), point by point:
//! where the classes differ, and what each cost in accepted steps and point walls over the
//! points both hold; `attractors:<dir>`, the multistable points with their attractors.

use std::collections::BTreeMap;

use anyhow::Result;
use peel_sweep::{PointKey, PointResult};

use super::report_blocks::{triple, Results};
use super::report_format::{grouped, row, secs, sig, table};

/// The points whose classes differ (a table, or a sentence that none do), then a line: the
/// points both directories hold, how many have the same class, and `b`'s accepted steps and
/// point walls against `a`'s, as the ratio of the sums and the median of the per-point ratios.
pub(super) fn compare(results: &Results, args: &[&str]) -> Result<String> {
    let (a, b) = (results.dir(args[0])?, results.dir(args[1])?);
    let in_b: BTreeMap<PointKey, &PointResult> = b
        .points
        .iter()
        .map(|p| (PointKey::of_record(p), p))
        .collect();
    let pairs: Vec<(&PointResult, &PointResult)> = a
        .points
        .iter()
        .filter_map(|p| in_b.get(&PointKey::of_record(p)).map(|q| (p, *q)))
        .collect();
    let differ: Vec<&(&PointResult, &PointResult)> =
        pairs.iter().filter(|(p, q)| p.class != q.class).collect();
    let mut out = String::new();
    if differ.is_empty() {
        out.push_str("Every point that both hold has the same class in both.\n");
    } else {
        let (sa, sb) = (format!("steps {}", args[0]), format!("steps {}", args[1]));
        let mut rows = vec![row(&["(I, m, V)", args[0], args[1], &sa, &sb])];
        for (p, q) in &differ {
            rows.push(row(&[
                &triple(p),
                p.class.as_str(),
                q.class.as_str(),
                &grouped(p.stats.n_accepted),
                &grouped(q.stats.n_accepted),
            ]));
        }
        out.push_str(&table(&rows));
    }
    let steps = |p: &PointResult| p.stats.n_accepted as f64;
    let wall = |p: &PointResult| p.wall_s;
    out.push_str(&format!(
        "\n{} points in both, {} with the same class. {} against {}: accepted steps {} \
         ({} against {}; median per point {}), point walls {} ({} s against {} s; median per \
         point {}).\n",
        pairs.len(),
        pairs.len() - differ.len(),
        args[1],
        args[0],
        ratio_text(&pairs, steps).0,
        sig(sum(&pairs, steps, true), 3),
        sig(sum(&pairs, steps, false), 3),
        ratio_text(&pairs, steps).1,
        ratio_text(&pairs, wall).0,
        secs(sum(&pairs, wall, true)),
        secs(sum(&pairs, wall, false)),
        ratio_text(&pairs, wall).1,
    ));
    Ok(out)
}

type Pair<'a> = (&'a PointResult, &'a PointResult);

/// The sum of `f` over the `b` side (`second`) or the `a` side of the pairs.
fn sum(pairs: &[Pair<'_>], f: impl Fn(&PointResult) -> f64, second: bool) -> f64 {
    pairs
        .iter()
        .map(|(p, q)| if second { f(q) } else { f(p) })
        .sum()
}

/// `b`'s total of `f` over `a`'s as `0.66×`, and the median of the per-point ratios.
fn ratio_text(pairs: &[Pair<'_>], f: impl Fn(&PointResult) -> f64) -> (String, String) {
    let total = sum(pairs, &f, true) / sum(pairs, &f, false);
    let mut per: Vec<f64> = pairs
        .iter()
        .filter(|(p, _)| f(p) > 0.0)
        .map(|(p, q)| f(q) / f(p))
        .collect();
    per.sort_by(f64::total_cmp);
    let median = match per.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => per[n / 2],
        n => 0.5 * (per[n / 2 - 1] + per[n / 2]),
    };
    (
        format!("{}×", sig(total, 3)),
        format!("{}×", sig(median, 3)),
    )
}

/// The points with more than one attractor: per attractor its class, its period and section
/// points where it is a cycle, and the starts that reached it.
pub(super) fn attractors(results: &Results, args: &[&str]) -> Result<String> {
    let d = results.dir(args[0])?;
    let mut rows = vec![row(&[
        "(I, m, V)",
        "attractors: class, T (s), section points; starts",
    ])];
    for p in d.points.iter().filter(|p| p.attractors.len() > 1) {
        let each: Vec<String> = p
            .attractors
            .iter()
            .map(|a| {
                let mut parts = vec![a.class.as_str().to_string()];
                if let Some(t) = a.period {
                    parts.push(sig(t, 5));
                }
                if let Some(n) = a.section_points {
                    parts.push(n.to_string());
                }
                let starts: Vec<String> = a
                    .starts
                    .iter()
                    .map(|s| {
                        serde_json::to_value(s)
                            .ok()
                            .and_then(|v| v.as_str().map(str::to_string))
                            .unwrap_or_else(|| format!("{s:?}"))
                    })
                    .collect();
                format!("{}; {}", parts.join(", "), starts.join(", "))
            })
            .collect();
        rows.push(row(&[&triple(p), &each.join(" / ")]));
    }
    if rows.len() == 1 {
        return Ok("No point has more than one attractor.\n".into());
    }
    Ok(table(&rows))
}
