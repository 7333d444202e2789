//! What a sweep run is asked for besides its definition: the worker threads and the shard.

use crate::{Shard, SweepError};

use super::range::{Bound, RangeError};

/// Worker threads: `None` for all cores (0 to the runner), else at least 1.
pub fn threads(t: Option<usize>) -> Result<usize, RangeError> {
    match t {
        None => Ok(0),
        Some(0) => Err(RangeError {
            name: "threads",
            value: 0.0,
            bound: Bound::AtLeastOne,
        }),
        Some(n) => Ok(n),
    }
}

/// Where the shard of a run came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShardSource {
    /// The caller's `I/N`.
    Spec,
    /// The Slurm array task's `SLURM_ARRAY_TASK_ID` and `SLURM_ARRAY_TASK_COUNT`.
    SlurmArray,
}

/// The shard of a run: `spec` (`I/N`) when given, else the Slurm array task's as read by
/// `var` ([`Shard::from_slurm_env`]), else none.
pub fn shard(
    spec: Option<&str>,
    var: impl Fn(&str) -> Option<String>,
) -> Result<Option<(Shard, ShardSource)>, SweepError> {
    if let Some(s) = spec {
        return Shard::parse(s)
            .map(|sh| Some((sh, ShardSource::Spec)))
            .map_err(|message| SweepError::ShardSpec {
                spec: s.to_string(),
                message,
            });
    }
    Shard::from_slurm_env(var)
        .map(|s| s.map(|s| (s, ShardSource::SlurmArray)))
        .map_err(|message| SweepError::SlurmShard { message })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn threads_and_shards() {
        assert_eq!(threads(None), Ok(0));
        assert_eq!(threads(Some(3)), Ok(3));
        assert_eq!(
            threads(Some(0)).unwrap_err().to_string(),
            "threads must be at least 1"
        );
        let none = |_: &str| None;
        assert_eq!(
            shard(Some("1/4"), none).unwrap(),
            Some((Shard::new(1, 4).unwrap(), ShardSource::Spec))
        );
        let e = shard(Some("3/2"), none).unwrap_err();
        assert!(
            e.is_usage() && e.to_string().starts_with("shard 3/2: "),
            "{e}"
        );
        let env = |k: &str| Some(if k == "SLURM_ARRAY_TASK_ID" { "2" } else { "3" }.to_string());
        assert_eq!(
            shard(None, env).unwrap(),
            Some((Shard::new(2, 3).unwrap(), ShardSource::SlurmArray))
        );
        assert_eq!(shard(None, none).unwrap(), None);
    }
}
