//! Generators that read points side by side: `compare:<a>:<b>`, two results directories of
//! the same grid computed two ways (another integrator, another commit), point by point:
//! where the classes differ, and what each cost in accepted steps and point walls over the
//! points both hold; `attractors:<dir>`, the multistable points with their attractors;
//! `census-from:<dir>:<start>`, the census the grid would show had it been run from one
//! start alone (what the paper did); `where:<dir>:<class>`, the points of one class.

use std::collections::BTreeMap;

use anyhow::{anyhow, bail, Result};
use peel_sweep::{Class, PointKey, PointResult};

use super::report_blocks::{class_words, triple, Results};
use super::report_format::{grouped, median, row, secs, sig, table};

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
    let steps = Ratio::of(&pairs, |p| p.stats.n_accepted as f64);
    let walls = Ratio::of(&pairs, |p| p.wall_s);
    out.push_str(&format!(
        "\n{} points in both, {} with the same class. {} against {}: accepted steps {}× \
         ({} against {}; median per point {}×), point walls {}× ({} s against {} s; median \
         per point {}×).\n",
        pairs.len(),
        pairs.len() - differ.len(),
        args[1],
        args[0],
        sig(steps.b / steps.a, 3),
        sig(steps.b, 3),
        sig(steps.a, 3),
        sig(steps.median, 3),
        sig(walls.b / walls.a, 3),
        secs(walls.b),
        secs(walls.a),
        sig(walls.median, 3),
    ));
    Ok(out)
}

/// One quantity over the pairs: its sums on the `a` and `b` sides and the median of the
/// per-point ratios b/a (over the points where `a`'s is positive).
struct Ratio {
    a: f64,
    b: f64,
    median: f64,
}

impl Ratio {
    fn of(pairs: &[(&PointResult, &PointResult)], f: impl Fn(&PointResult) -> f64) -> Ratio {
        let per = pairs
            .iter()
            .filter(|(p, _)| f(p) > 0.0)
            .map(|(p, q)| f(q) / f(p))
            .collect();
        Ratio {
            a: pairs.iter().map(|(p, _)| f(p)).sum(),
            b: pairs.iter().map(|(_, q)| f(q)).sum(),
            median: median(per).unwrap_or(f64::NAN),
        }
    }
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
                let starts: Vec<&str> = a.starts.iter().map(|s| s.as_str()).collect();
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

/// The census of the classes reached from one start: per point the class of the attractor
/// that `start`'s run reached, the class itself where the point is not multistable. A point
/// whose run from `start` named no attractor (it failed, or the front came to rest out of
/// step with the roll) is counted as such.
pub(super) fn census_from(results: &Results, args: &[&str]) -> Result<String> {
    let d = results.dir(args[0])?;
    let start = args[1];
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut ran = false;
    for p in &d.points {
        let reached = p
            .attractors
            .iter()
            .find(|a| a.starts.iter().any(|s| s.as_str() == start));
        ran |= p.settings.starts.iter().any(|s| s.as_str() == start);
        let words = match reached {
            Some(a) => class_words(a.class),
            None => "without an attractor".to_string(),
        };
        *counts.entry(words).or_default() += 1;
    }
    if !ran {
        bail!(
            "{}: no point was run from the start `{start}`",
            d.path.display()
        );
    }
    let mut by_count: Vec<(String, usize)> = counts.into_iter().collect();
    by_count.sort_by_key(|(_, n)| std::cmp::Reverse(*n));
    let classes: Vec<String> = by_count.iter().map(|(c, n)| format!("{n} {c}")).collect();
    Ok(format!(
        "{} points from the `{start}` start: {}",
        d.points.len(),
        classes.join(", ")
    ))
}

/// The points of one class, in the directory's order: `(1e-4, 1e-4, 2), (1e-2, 1e-4, 2)`.
pub(super) fn where_class(results: &Results, args: &[&str]) -> Result<String> {
    let d = results.dir(args[0])?;
    let class = Class::ALL
        .into_iter()
        .find(|c| c.as_str() == args[1])
        .ok_or_else(|| {
            let names: Vec<&str> = Class::ALL.iter().map(|c| c.as_str()).collect();
            anyhow!(
                "report:where: `{}` is not a class ({})",
                args[1],
                names.join(", ")
            )
        })?;
    let at: Vec<String> = d
        .points
        .iter()
        .filter(|p| p.class == class)
        .map(triple)
        .collect();
    if at.is_empty() {
        bail!("{}: no point is {}", d.path.display(), args[1]);
    }
    Ok(at.join(", "))
}
