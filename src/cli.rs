//! Flag definitions (clap) and their validation into the settings the libraries take.

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

#[derive(Debug, Parser)]
#[command(
    name = "peel",
    version,
    about = "Stick-slip dynamics of adhesive-tape peeling (De & Ananthakrishna 2005): integrate, Lyapunov spectra, phase diagrams"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Integrate the model at one (I, m, V) and stream the trajectory.
    Simulate(SimulateArgs),
    /// The steady-peeling fixed point, its eigenvalues, and whether it is stable.
    Stability(StabilityArgs),
    /// Lyapunov spectrum by QR of the tangent flow.
    Lyapunov(LyapunovArgs),
    /// Floquet multipliers and exponents of a periodic orbit.
    Floquet(FloquetArgs),
    /// Classify one (I, m, V) point: fixed point, periodic, chaotic, ...
    Classify(ClassifyArgs),
    /// Classify every point of a sweep definition in parallel (resumable) and draw the phase diagram.
    Sweep(SweepArgs),
    /// Classify the points of a file of known answers and compare.
    Check(CheckArgs),
    /// Redraw the phase diagram of a results directory from its points.jsonl.
    Diagram(DiagramArgs),
    /// Merge the shards (points.<I>.jsonl) of a results directory into points.jsonl, the summary and the diagram.
    Merge(MergeArgs),
    /// Write (and with --submit, submit) a Slurm job array that runs a sweep as shards, and its merge.
    Slurm(SlurmArgs),
    /// Figures of the paper, for any point or sweep: force, phase, lyapunov-history, dae, diagram, paper.
    Plot(crate::plot_cmd::PlotArgs),
}

/// One parameter point; the constants default to the paper's.
#[derive(Debug, Clone, Args)]
pub struct PointArgs {
    /// Moment of inertia of the roll I (kg m^2).
    #[arg(long, short = 'I')]
    pub inertia: f64,
    /// Mass of the stretched tape m (kg).
    #[arg(long, short = 'm')]
    pub mass: f64,
    /// Pull velocity V (m/s).
    #[arg(long, short = 'V')]
    pub velocity: f64,
    #[command(flatten)]
    pub constants: ConstArgs,
}

impl PointArgs {
    pub fn params(&self) -> Result<peel_model::Params, peel_model::ModelError> {
        self.constants
            .params(self.inertia, self.mass, self.velocity)
    }
}

/// The constants, defaulting to the paper's (shared by every command that takes a point).
#[derive(Debug, Clone, Args)]
pub struct ConstArgs {
    /// Elastic constant of the tape k (N/m).
    #[arg(long, default_value_t = 1000.0)]
    pub stiffness: f64,
    /// Roll radius R (m).
    #[arg(long, default_value_t = 0.1)]
    pub radius: f64,
    /// Distance l from the roll axis to the motor (m).
    #[arg(long, default_value_t = 1.0)]
    pub distance: f64,
}

impl ConstArgs {
    /// The validated parameters of a point with these constants.
    pub fn params(
        &self,
        inertia: f64,
        mass: f64,
        velocity: f64,
    ) -> Result<peel_model::Params, peel_model::ModelError> {
        peel_model::Params::with_constants(
            inertia,
            mass,
            velocity,
            peel_model::Constants {
                k: self.stiffness,
                r: self.radius,
                l: self.distance,
            },
        )
    }
}

#[derive(Debug, Clone, Args)]
pub struct TolArgs {
    /// Relative tolerance of the state.
    #[arg(long, default_value_t = 1e-8)]
    pub rtol: f64,
    /// Absolute tolerance of the state.
    #[arg(long, default_value_t = 1e-10)]
    pub atol: f64,
}

#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum Format {
    Csv,
    Jsonl,
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub point: PointArgs,
    /// End time (s).
    #[arg(long, default_value_t = 100.0)]
    pub t_end: f64,
    /// Time discarded before output starts (s).
    #[arg(long, default_value_t = 0.0)]
    pub transient: f64,
    /// Output sampling interval (s), from the dense output.
    #[arg(long, default_value_t = 1e-3)]
    pub dt: f64,
    /// Relative perturbation of v at the fixed point, the initial state.
    #[arg(long, default_value_t = 0.01)]
    pub perturb: f64,
    #[command(flatten)]
    pub tol: TolArgs,
    /// Trajectory file (default: standard output, unless --json).
    #[arg(long, short = 'o')]
    pub out: Option<PathBuf>,
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    pub format: Format,
    /// Print the solver statistics as one JSON object on standard output.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct StabilityArgs {
    #[command(flatten)]
    pub point: PointArgs,
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct LyapunovArgs {
    #[command(flatten)]
    pub point: PointArgs,
    /// Measured time (s) after the transients.
    #[arg(long, default_value_t = 1000.0)]
    pub t_end: f64,
    /// State-only transient (s).
    #[arg(long, default_value_t = 100.0)]
    pub transient: f64,
    /// Tangent transient (s): tangents align before they are counted.
    #[arg(long, default_value_t = 10.0)]
    pub tangent_transient: f64,
    /// Number of exponents.
    #[arg(long, short = 'k', default_value_t = 4)]
    pub k: usize,
    /// Re-orthonormalisation interval (s); 0 = every step.
    #[arg(long, default_value_t = 0.0)]
    pub tau: f64,
    /// Blocks for the standard errors.
    #[arg(long, default_value_t = 20)]
    pub blocks: usize,
    #[command(flatten)]
    pub tol: TolArgs,
    /// Relative (and absolute) tolerance of the tangent columns.
    #[arg(long, default_value_t = 1e-6)]
    pub tangent_tol: f64,
    /// Leave the tangent columns out of the error control (wrong where stiff; for comparison).
    #[arg(long)]
    pub no_tangent_control: bool,
    /// Relative perturbation of v at the fixed point, the initial state.
    #[arg(long, default_value_t = 0.01)]
    pub perturb: f64,
    /// Write the running estimates (CSV: t,lambda1,...).
    #[arg(long)]
    pub history: Option<PathBuf>,
    /// Interval of the running estimates in --history (s).
    #[arg(long, default_value_t = 1.0)]
    pub history_dt: f64,
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct FloquetArgs {
    #[command(flatten)]
    pub point: PointArgs,
    /// Transient before the orbit is followed (s).
    #[arg(long, default_value_t = 100.0)]
    pub transient: f64,
    /// Section crossings (v = V, upward) per period.
    #[arg(long, default_value_t = 1)]
    pub crossings: usize,
    /// Longest time to wait for the crossings (s).
    #[arg(long, default_value_t = 1000.0)]
    pub t_max: f64,
    #[command(flatten)]
    pub tol: TolArgs,
    #[arg(long, default_value_t = 1e-8)]
    pub tangent_tol: f64,
    #[arg(long, default_value_t = 0.01)]
    pub perturb: f64,
    #[arg(long)]
    pub json: bool,
}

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
    /// Testing only: replace the classifier by a fake that sleeps N ms per point and
    /// returns a synthetic, deterministic result.
    #[arg(long, hide = true, value_name = "N")]
    pub fake_classify_ms: Option<u64>,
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
}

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
    /// Testing only: the tasks run `peel sweep --fake-classify-ms N`.
    #[arg(long, hide = true, value_name = "N")]
    pub fake_classify_ms: Option<u64>,
}

pub fn parse() -> Result<Cli, clap::Error> {
    Cli::try_parse()
}
