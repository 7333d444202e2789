//! The files that say which partition a shard's points belong to: `shard.<I>.json`
//! ([`ShardFile`]), checked or written before a shard touches `points.<I>.jsonl` ([`claim`]),
//! and the shards a directory holds ([`shard_indices`]).

use std::collections::BTreeSet;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::Shard;
use crate::jsonl::write_atomic;
use crate::store::read_json_file;
use crate::{SweepDefinition, SweepError};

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
