//! The flags of `peel classify`, `peel sweep`, `peel check` and `peel diagram`, and their
//! validation: the thread count, the shard, the classifier settings.

use std::path::{Path, PathBuf};

use clap::Args;
use peel_figures::diagram::{DiagramOptions, View};
use peel_sweep::request::{self, ShardSource};
use peel_sweep::{ClassifierSettings, Shard};

use super::point::PointArgs;
use crate::report::{self, UsageError};

#[derive(Debug, Args)]
pub struct ClassifyArgs {
    #[command(flatten)]
    pub point: PointArgs,
    /// Classifier settings (JSON object; missing fields take their defaults).
    #[arg(long, value_name = "FILE")]
    pub settings: Option<PathBuf>,
    /// Print the result as one JSON object (the keys of a points.jsonl line).
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Sweep definition (JSON); default: the built-in sweeps/quick.json.
    pub file: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, short = 'j', value_name = "N")]
    pub threads: Option<usize>,
    /// Plain log lines instead of the progress bar.
    #[arg(long, short = 'q')]
    pub quiet: bool,
    /// Output directory (default: the definition's `output`, else results/<name>).
    #[arg(long, short = 'o', value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Move an existing output directory aside (to DIR.old-N) and start afresh.
    #[arg(long)]
    pub force_new: bool,
    /// Classify only shard I of N (0-based, 0 <= I < N) into DIR/points.<I>.jsonl; combine
    /// the shards with `peel merge DIR`. Default: from SLURM_ARRAY_TASK_ID and
    /// SLURM_ARRAY_TASK_COUNT when both are set (an --array=0-(N-1) job array).
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// A refined sweep's shard: classify only level K (0 = the coarse grid); the levels
    /// before it must be complete in the directory. Default: every level in turn, as far as
    /// the other shards' results allow.
    #[arg(long, value_name = "K")]
    pub level: Option<usize>,
    #[command(flatten)]
    pub fake: FakeArgs,
}

/// The hidden flags of the test classifiers (`peel sweep`, and `peel slurm` for its tasks).
#[derive(Debug, Args)]
pub struct FakeArgs {
    /// Testing only: replace the classifier by a fake that sleeps N ms per point and
    /// returns a synthetic, deterministic result.
    #[arg(long, hide = true, value_name = "N")]
    pub fake_classify_ms: Option<u64>,
    /// Testing only: the fake classifier with a known boundary: chaotic inside the circle of
    /// RADIUS decades around (LOG10_I, LOG10_M), periodic outside (inside the Hopf window).
    #[arg(
        long,
        hide = true,
        value_name = "LOG10_I,LOG10_M,RADIUS",
        allow_hyphen_values = true
    )]
    pub fake_circle: Option<String>,
}

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Known points: a JSON list of {inertia, mass, velocity, expected, source}.
    #[arg(default_value = "tests/known.json")]
    pub file: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long, short = 'j', value_name = "N")]
    pub threads: Option<usize>,
    /// Classifier settings (JSON object; missing fields take their defaults).
    #[arg(long, value_name = "FILE")]
    pub settings: Option<PathBuf>,
    /// Testing only: the fake classifier of `peel sweep --fake-classify-ms`.
    #[arg(long, hide = true, value_name = "N")]
    pub fake_classify_ms: Option<u64>,
}

#[derive(Debug, Args)]
pub struct DiagramArgs {
    /// Results directory (with points.jsonl).
    pub dir: PathBuf,
    /// symbols: one symbol per point, as in the paper; regions: the cells of the mesh
    /// filled by class with the boundaries and the points on top. Default: regions for a
    /// refined sweep, symbols for a grid.
    #[arg(long, value_enum)]
    pub view: Option<ViewArg>,
    /// In the regions view, draw the points as the paper's symbols (in their class's
    /// colour) rather than dots.
    #[arg(long)]
    pub paper_symbols: bool,
    /// Also write summary.json and points.parquet from points.jsonl, as a finished run
    /// does: for a run stopped part-way, whose summary then counts the points it holds.
    #[arg(long)]
    pub summary: bool,
}

/// `--view`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum ViewArg {
    Symbols,
    Regions,
}

impl DiagramArgs {
    /// The drawing options of the flags.
    pub fn options(&self) -> DiagramOptions {
        DiagramOptions {
            view: match self.view {
                None => View::Auto,
                Some(ViewArg::Symbols) => View::Symbols,
                Some(ViewArg::Regions) => View::Regions,
            },
            paper_symbols: self.paper_symbols,
        }
    }
}

/// `--threads`: `None` for all cores (0 to the runner), else at least 1.
pub fn threads(t: Option<usize>) -> Result<usize, UsageError> {
    Ok(request::threads(t)?)
}

/// `--settings FILE`: the classifier's settings, missing fields at their defaults.
pub fn classifier_settings(path: Option<&Path>) -> Result<ClassifierSettings, UsageError> {
    let Some(path) = path else {
        return Ok(ClassifierSettings::default());
    };
    // The reader names the file and the bad field; every error in a settings file is the user's.
    ClassifierSettings::from_file(path).map_err(|e| UsageError(e.to_string()))
}

impl SweepArgs {
    /// The shard of this run: `--shard I/N`, else the Slurm array task's, else none; with
    /// where it came from.
    pub fn shard(&self) -> Result<Option<(Shard, &'static str)>, UsageError> {
        let found = request::shard(self.shard.as_deref(), |k| std::env::var(k).ok())
            .map_err(|e| UsageError(report::sweep_message(&e)))?;
        Ok(found.map(|(s, from)| {
            let from = match from {
                ShardSource::Spec => "--shard",
                ShardSource::SlurmArray => "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT",
            };
            (s, from)
        }))
    }
}
