//! The flags of `peel merge` and `peel slurm`.

use std::path::PathBuf;

use clap::Args;

use super::sweep::FakeArgs;

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Results directory of a sharded sweep (sweep.json, points.<I>.jsonl, shard.<I>.json).
    pub dir: PathBuf,
}

#[derive(Debug, Args)]
pub struct SlurmArgs {
    /// Sweep definition (JSON).
    pub file: PathBuf,
    /// Array tasks: the sweep is split into this many shards, task I running shard I/N.
    #[arg(long, short = 'n', value_name = "N")]
    pub tasks: usize,
    /// Slurm partition (sbatch --partition).
    #[arg(long)]
    pub partition: Option<String>,
    /// Time limit of each task and of the merge (sbatch --time, e.g. 2:00:00).
    #[arg(long)]
    pub time: Option<String>,
    /// Slurm account (sbatch --account).
    #[arg(long)]
    pub account: Option<String>,
    /// CPUs per task (sbatch --cpus-per-task); each task classifies on this many threads.
    #[arg(long, value_name = "C", default_value_t = 1)]
    pub cpus_per_task: usize,
    /// Job name (default: peel-<sweep name>; the merge job adds -merge).
    #[arg(long)]
    pub job_name: Option<String>,
    /// Any other sbatch option, as an extra #SBATCH line (repeatable), e.g. --sbatch-option=--mem=4G.
    #[arg(long, value_name = "OPTION", allow_hyphen_values = true)]
    pub sbatch_option: Vec<String>,
    /// Output directory (default: the definition's `output`, else results/<name>); the
    /// scripts and job logs go to DIR/slurm/.
    #[arg(long, short = 'o', value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Submit the array, then the merge with --dependency=afterok:<array job id>.
    #[arg(long)]
    pub submit: bool,
    /// Testing only: the tasks run `peel sweep` with these test-classifier flags.
    #[command(flatten)]
    pub fake: FakeArgs,
}
