//! The partition of a sweep's points into [`Shard`]s: by [`expected_cost`], most expensive
//! first, dealt round-robin ([`assign`]; see the module docs of `shard`).

use std::collections::BTreeMap;
use std::fmt;

use peel_model::Params;

use crate::SweepDefinition;

/// Shard `index` of `count` (0-based), written `I/N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

/// The most shards a sweep may be split into.
pub const MAX_SHARDS: usize = 100_000;

impl Shard {
    /// `index/count`, with `index < count` and `1 <= count <=` [`MAX_SHARDS`].
    pub fn new(index: usize, count: usize) -> Result<Shard, String> {
        if count == 0 {
            return Err("the number of shards must be at least 1".into());
        }
        if count > MAX_SHARDS {
            return Err(format!("at most {MAX_SHARDS} shards"));
        }
        if index >= count {
            return Err(format!(
                "shard {index} of {count} does not exist: shards are numbered from 0 to {} \
                 (0-based, as SLURM_ARRAY_TASK_ID of --array=0-{})",
                count - 1,
                count - 1
            ));
        }
        Ok(Shard { index, count })
    }

    /// Parses `I/N`.
    pub fn parse(s: &str) -> Result<Shard, String> {
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| "expected I/N, e.g. 0/4 (0-based)".to_string())?;
        let num = |x: &str, what: &str| {
            x.trim()
                .parse::<usize>()
                .map_err(|_| format!("the {what} {x:?} is not a non-negative integer"))
        };
        Shard::new(num(i, "shard index")?, num(n, "shard count")?)
    }

    /// The shard of a Slurm array task, from `SLURM_ARRAY_TASK_ID` and
    /// `SLURM_ARRAY_TASK_COUNT` as read by `var`: `None` unless both are set. The array must
    /// be `--array=0-(N-1)`.
    pub fn from_slurm_env(var: impl Fn(&str) -> Option<String>) -> Result<Option<Shard>, String> {
        let (Some(id), Some(count)) = (var("SLURM_ARRAY_TASK_ID"), var("SLURM_ARRAY_TASK_COUNT"))
        else {
            return Ok(None);
        };
        let parse = |name: &str, v: &str| {
            v.trim()
                .parse::<usize>()
                .map_err(|_| format!("{name}={v:?} is not a non-negative integer"))
        };
        let (i, n) = (
            parse("SLURM_ARRAY_TASK_ID", &id)?,
            parse("SLURM_ARRAY_TASK_COUNT", &count)?,
        );
        Shard::new(i, n)
            .map(Some)
            .map_err(|e| format!("SLURM_ARRAY_TASK_ID={i}, SLURM_ARRAY_TASK_COUNT={n}: {e}"))
    }

    /// `points.<I>.jsonl`.
    pub fn points_file(&self) -> String {
        format!("points.{}.jsonl", self.index)
    }

    /// `shard.<I>.json`.
    pub fn meta_file(&self) -> String {
        format!("shard.{}.json", self.index)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Shard::parse(s)
    }
}

/// The expected cost of classifying a point, in arbitrary units, for balancing shards: a
/// point outside the Hopf window of V only has to come back to its stable fixed point
/// (cost 1); inside it the classifier integrates to a section, a period or Lyapunov
/// exponents, with steps that shrink with the tape mass (cost 1/m, m in kg: 10 to 10⁴ for
/// the shipped grids).
pub fn expected_cost(p: &Params) -> f64 {
    static WINDOW: std::sync::OnceLock<(f64, f64)> = std::sync::OnceLock::new();
    let (lo, hi) = *WINDOW.get_or_init(peel_model::unstable_window);
    if p.velocity <= lo || p.velocity >= hi {
        1.0
    } else {
        1.0 / p.mass
    }
}

/// The shard (`0..count`) of each of `points`, in their order: ranked by
/// [`expected_cost`] (descending, ties by position) and dealt round-robin.
pub fn assign(points: &[Params], count: usize) -> Vec<usize> {
    let count = count.max(1);
    let cost: Vec<f64> = points.iter().map(expected_cost).collect();
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| cost[b].total_cmp(&cost[a]).then(a.cmp(&b)));
    let mut out = vec![0; points.len()];
    for (rank, &i) in order.iter().enumerate() {
        out[i] = rank % count;
    }
    out
}

/// The points of `shard`, in the order of [`SweepDefinition::points`].
pub fn shard_points(def: &SweepDefinition, shard: Shard) -> Vec<Params> {
    let all = def.points();
    let owner = assign(&all, shard.count);
    all.into_iter()
        .zip(owner)
        .filter(|&(_, s)| s == shard.index)
        .map(|(p, _)| p)
        .collect()
}

/// Counts per shard of a partition: for tests and for `peel slurm` to report the balance.
pub fn shard_sizes(def: &SweepDefinition, count: usize) -> BTreeMap<usize, (usize, f64)> {
    let all = def.points();
    let owner = assign(&all, count);
    let mut out: BTreeMap<usize, (usize, f64)> = (0..count).map(|i| (i, (0, 0.0))).collect();
    for (p, s) in all.iter().zip(owner) {
        let e = out.entry(s).or_default();
        e.0 += 1;
        e.1 += expected_cost(p);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_shards() {
        assert_eq!(Shard::parse("0/4").unwrap(), Shard { index: 0, count: 4 });
        assert_eq!(Shard::parse("3/4").unwrap().to_string(), "3/4");
        for bad in ["4/4", "1/0", "x/4", "1", "-1/4", "1/4/5", ""] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
        assert!(Shard::parse("4/4").unwrap_err().contains("0-based"));
    }

    #[test]
    fn slurm_env() {
        fn env(
            id: Option<&'static str>,
            n: Option<&'static str>,
        ) -> impl Fn(&str) -> Option<String> {
            move |k: &str| match k {
                "SLURM_ARRAY_TASK_ID" => id.map(String::from),
                "SLURM_ARRAY_TASK_COUNT" => n.map(String::from),
                _ => None,
            }
        }
        assert_eq!(Shard::from_slurm_env(env(None, None)).unwrap(), None);
        assert_eq!(Shard::from_slurm_env(env(Some("2"), None)).unwrap(), None);
        assert_eq!(
            Shard::from_slurm_env(env(Some("2"), Some("4"))).unwrap(),
            Some(Shard { index: 2, count: 4 })
        );
        // An array numbered from 1 is refused rather than silently missing shard 0.
        let e = Shard::from_slurm_env(env(Some("4"), Some("4"))).unwrap_err();
        assert!(e.contains("--array=0-3"), "{e}");
        assert!(Shard::from_slurm_env(env(Some("a"), Some("4"))).is_err());
    }

    #[test]
    fn round_robin_by_cost() {
        // Inside the Hopf window (V = 1, 4) cost 1/m; V = 6 is stable, cost 1.
        let pts: Vec<Params> = [
            (1e-2, 1.0),
            (0.1, 1.0),
            (1e-2, 4.0),
            (0.1, 4.0),
            (1e-2, 6.0),
        ]
        .iter()
        .map(|&(m, v)| Params::new(1e-2, m, v).unwrap())
        .collect();
        // Ranks: (1e-2,1) 0, (1e-2,4) 1, (0.1,1) 2, (0.1,4) 3, (1e-2,6) 4.
        assert_eq!(assign(&pts, 2), vec![0, 0, 1, 1, 0]);
        assert_eq!(assign(&pts, 1), vec![0; 5]);
        assert_eq!(assign(&pts, 8), vec![0, 2, 1, 3, 4]);
    }
}
