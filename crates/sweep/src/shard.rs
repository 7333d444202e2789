//! Sharding a sweep over many machines (e.g. a Slurm job array): the partition and the
//! files that say which partition a shard's points belong to. [`crate::merge()`] combines
//! the shards.
//!
//! # The partition
//!
//! [`Shard`] `I/N` (0-based: `0/4` … `3/4`, as `SLURM_ARRAY_TASK_ID` of `--array=0-3`) is
//! a deterministic part of the sweep's points: the points are ordered by their
//! [`expected_cost`], most expensive first (ties in the order of
//! [`SweepDefinition::points`]), and dealt round-robin, rank `r` to shard `r mod N`. Every
//! shard gets a mix of expensive and cheap points, the parts differ in size by at most one
//! point, and the partition depends only on the points and `N` (not on the machine, the
//! thread count or the classifier settings).
//!
//! # The files
//!
//! All shards write into the one output directory, which they share:
//!
//! - `sweep.json`: written by whichever shard starts first (created atomically: a temporary
//!   file hard-linked into place, so shards starting together never see a partial file;
//!   an identical existing file is accepted, a different one refused).
//! - `points.<I>.jsonl`: shard `I`'s results, with the append-and-flush and resume of
//!   `points.jsonl` (see [`crate::store`]); sorted when the shard finishes.
//! - `shard.<I>.json`: [`ShardFile`], which sweep (fingerprint) and which partition (`N`)
//!   `points.<I>.jsonl` belongs to. A shard rerun with a different `N` or definition into
//!   the same directory is refused.
//!
//! A shard writes neither `summary.json` nor the diagram: the merge does, from all shards.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::path::Path;

use peel_model::Params;
use serde::{Deserialize, Serialize};

use crate::jsonl::write_atomic;
use crate::store::read_json_file;
use crate::{SweepDefinition, SweepError};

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

/// What `shard.<I>.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardFile {
    /// The fingerprint of the sweep definition.
    pub fingerprint: String,
    /// This shard's index `I` …
    pub shard: usize,
    /// … of `N` shards.
    pub shards: usize,
    /// The number of points of this shard.
    pub points: usize,
    pub version: String,
}

/// Reads `shard.<index>.json` of `dir`.
pub fn read_shard_file(dir: &Path, index: usize) -> Result<ShardFile, SweepError> {
    read_json_file(dir.join(format!("shard.{index}.json")))
}

/// Checks `shard.<I>.json` against this run (same fingerprint, same `N`), or writes it.
/// Called by the runner before it touches `points.<I>.jsonl`.
pub(crate) fn claim(
    dir: &Path,
    def: &SweepDefinition,
    shard: Shard,
    n_points: usize,
) -> Result<(), SweepError> {
    let path = dir.join(shard.meta_file());
    let fingerprint = def.fingerprint();
    if path.exists() {
        let sf = read_shard_file(dir, shard.index)?;
        if sf.fingerprint != fingerprint {
            return Err(SweepError::ForeignShard {
                path,
                found: sf.fingerprint,
                expected: fingerprint,
            });
        }
        if sf.shards != shard.count || sf.shard != shard.index {
            return Err(SweepError::ShardConflict {
                path: dir.join(shard.points_file()),
                message: format!(
                    "belongs to shard {}/{} (see {}), not {shard}: run all shards of a \
                     directory with the same N, or use another --out",
                    sf.shard,
                    sf.shards,
                    shard.meta_file()
                ),
            });
        }
        return Ok(());
    }
    let points_path = dir.join(shard.points_file());
    if std::fs::metadata(&points_path).is_ok_and(|m| m.len() > 0) {
        return Err(SweepError::ShardConflict {
            path: points_path,
            message: format!(
                "has points but no {}: cannot tell which partition it belongs to",
                shard.meta_file()
            ),
        });
    }
    let sf = ShardFile {
        fingerprint,
        shard: shard.index,
        shards: shard.count,
        points: n_points,
        version: env!("CARGO_PKG_VERSION").to_string(),
    };
    let mut text = serde_json::to_string_pretty(&sf).expect("serialisable");
    text.push('\n');
    write_atomic(
        &path,
        &format!("shard.{}.json.tmp.{}", shard.index, std::process::id()),
        text.as_bytes(),
    )
}

/// The shard indices of `dir`: every `I` with a `points.<I>.jsonl` or a `shard.<I>.json`.
pub fn shard_indices(dir: &Path) -> Result<BTreeSet<usize>, SweepError> {
    let mut out = BTreeSet::new();
    let entries = std::fs::read_dir(dir).map_err(|e| SweepError::io("list", dir, e))?;
    for e in entries {
        let e = e.map_err(|e| SweepError::io("list", dir, e))?;
        let name = e.file_name();
        let Some(name) = name.to_str() else { continue };
        let index = name
            .strip_prefix("points.")
            .and_then(|s| s.strip_suffix(".jsonl"))
            .or_else(|| {
                name.strip_prefix("shard.")
                    .and_then(|s| s.strip_suffix(".json"))
            });
        if let Some(i) = index.and_then(|s| {
            (!s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()))
                .then(|| s.parse::<usize>().ok())
                .flatten()
        }) {
            out.insert(i);
        }
    }
    Ok(out)
}

/// The `N` of the shards already in `dir` (from their `shard.<I>.json`), checked against
/// `def`'s fingerprint: for refusing, before submitting, an array that the tasks would
/// refuse one by one.
pub fn existing_shard_counts(
    dir: &Path,
    def: &SweepDefinition,
) -> Result<BTreeSet<usize>, SweepError> {
    let mut counts = BTreeSet::new();
    if !dir.is_dir() {
        return Ok(counts);
    }
    let fingerprint = def.fingerprint();
    for i in shard_indices(dir)? {
        if !dir.join(format!("shard.{i}.json")).exists() {
            continue;
        }
        let sf = read_shard_file(dir, i)?;
        if sf.fingerprint != fingerprint {
            return Err(SweepError::ForeignShard {
                path: dir.join(format!("points.{i}.jsonl")),
                found: sf.fingerprint,
                expected: fingerprint,
            });
        }
        counts.insert(sf.shards);
    }
    Ok(counts)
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
