//! The crate's one error type.

use std::path::PathBuf;

/// What can go wrong when reading a sweep definition, running a sweep or merging its shards.
///
/// Every message is one line and names the file (and, for a bad definition, the field), so
/// a front end can print it as it is. [`SweepError::is_usage`] tells the errors that are the
/// user's to fix (a bad or missing definition, an output directory holding another sweep)
/// from failures of the machine (I/O, a corrupt results file).
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A definition file (or a directory the user named) could not be read.
    #[error("{}: {source}", path.display())]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A definition file is not valid JSON.
    #[error("{}: invalid JSON at line {line}, column {column}: {message}", path.display())]
    Syntax {
        path: PathBuf,
        line: usize,
        column: usize,
        message: String,
    },
    /// A field of a definition file is missing, unknown, of the wrong type or out of range.
    /// `field` is a path like `axes.inertia[2]` or `axes.mass.log.count`.
    #[error("{}: field `{field}`: {message}", path.display())]
    Field {
        path: PathBuf,
        field: String,
        message: String,
    },
    /// The output directory holds the results of a different sweep definition.
    #[error(
        "{} holds a different sweep (fingerprint {found}, this definition has {expected}); \
         use a new output directory (--out DIR) or --force-new to move the old one aside",
        dir.display()
    )]
    Changed {
        dir: PathBuf,
        found: String,
        expected: String,
    },
    /// The output directory has a `points.jsonl` but no (readable) `sweep.json`, so it cannot
    /// be told whether the points belong to this definition.
    #[error(
        "{} has points but no valid sweep.json ({reason}); use a new output directory \
         (--out DIR) or --force-new to move it aside",
        dir.display()
    )]
    Unidentified { dir: PathBuf, reason: String },
    /// A shard's results belong to a different sweep definition (its `shard.<I>.json` has
    /// another fingerprint than the directory's `sweep.json` or this definition).
    #[error(
        "{} belongs to a different sweep (fingerprint {found}, expected {expected}); \
         refusing to mix it in",
        path.display()
    )]
    ForeignShard {
        path: PathBuf,
        found: String,
        expected: String,
    },
    /// A shard cannot be run or merged as asked (another partition of the same directory, a
    /// shard file without its `shard.<I>.json`, …).
    #[error("{}: {message}", path.display())]
    ShardConflict { path: PathBuf, message: String },
    /// A results file has a record that cannot be read (other than a torn last line).
    #[error("{}: line {line}: {message}", path.display())]
    Corrupt {
        path: PathBuf,
        line: usize,
        message: String,
    },
    /// Writing or reading the outputs failed.
    #[error("cannot {action} {}: {source}", path.display())]
    Io {
        action: &'static str,
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The thread pool could not be built.
    #[error("cannot start {threads} worker threads: {message}")]
    ThreadPool { threads: usize, message: String },
    /// A results directory has no points to summarise.
    #[error("{}: no points", path.display())]
    NoPoints { path: PathBuf },
}

impl SweepError {
    /// Whether the error is in what the user asked for (a definition file, an output
    /// directory), rather than a failure while doing it: front ends give these exit code 2.
    pub fn is_usage(&self) -> bool {
        matches!(
            self,
            SweepError::Read { .. }
                | SweepError::Syntax { .. }
                | SweepError::Field { .. }
                | SweepError::Changed { .. }
                | SweepError::Unidentified { .. }
                | SweepError::ForeignShard { .. }
                | SweepError::ShardConflict { .. }
                | SweepError::NoPoints { .. }
        )
    }

    pub(crate) fn io(
        action: &'static str,
        path: impl Into<PathBuf>,
        source: std::io::Error,
    ) -> Self {
        SweepError::Io {
            action,
            path: path.into(),
            source,
        }
    }
}
