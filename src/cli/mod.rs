//! The command line (clap), split by command family. The flags are parsed here and checked
//! by the libraries that take them: a point by `Params`, the tolerances, a trajectory's or
//! a spectrum's settings, the threads and the shard by `peel_sweep::request`, whose errors
//! [`crate::report`] names by their flags.
//!
//! Every option that takes a value accepts a negative number as that value (`-V -1`,
//! `-I -1e-3`), so that it reaches the check that names the problem, rather than clap taking
//! it for a flag.

mod bifurcation;
mod cluster;
mod model;
mod plot;
mod point;
mod report;
mod shell;
mod sweep;

use std::any::TypeId;

use clap::{Command as ClapCommand, CommandFactory, FromArgMatches, Parser, Subcommand};

pub use bifurcation::BifurcationArgs;
pub use cluster::{MergeArgs, SlurmArgs};
pub use model::{FloquetArgs, Format, IntegratorArg, LyapunovArgs, SimulateArgs, StabilityArgs};
pub use plot::{
    DaeArgs, ForceArgs, HistoryArgs, PaperArgs, PhaseArgs, PlotArgs, PlotCommand, SweepPlotArgs,
};
pub use point::{non_negative, perturb, positive, ConstArgs, PointArgs, TolArgs};
pub use report::ReportArgs;
pub use shell::{CompletionsArgs, ManArgs, SchemaArgs, SchemaKindArg};
pub use sweep::{
    classifier_settings, threads, CheckArgs, ClassifyArgs, DiagramArgs, FakeArgs, SweepArgs,
};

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
    /// Orbit diagram along one parameter (section values and λ1), walked up and down as a continuation (resumable).
    Bifurcation(BifurcationArgs),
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
    Plot(PlotArgs),
    /// Rewrite the generated blocks of the docs (`<!-- report:NAME -->`) from the committed results, or with --check compare them.
    Report(ReportArgs),
    /// Print the JSON Schema of a sweep definition, classifier settings, a points.jsonl line or summary.json.
    Schema(SchemaArgs),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell).
    Completions(CompletionsArgs),
    /// Print the man page (roff), or write one page per command with --out DIR.
    Man(ManArgs),
}

/// Parses the command line.
pub fn parse() -> Result<Cli, clap::Error> {
    let mut cmd = negative_numbers(Cli::command());
    let mut matches = cmd.try_get_matches_from_mut(std::env::args_os())?;
    Cli::from_arg_matches_mut(&mut matches).map_err(|e| e.format(&mut cmd))
}

/// `cmd` with every option that takes a value, in every subcommand, accepting a negative
/// number as its value. Options of real numbers accept any value that starts with `-`:
/// clap's test for a negative number knows no negative exponent (`-1e-3`), and their parser
/// still refuses what is not a number.
fn negative_numbers(cmd: ClapCommand) -> ClapCommand {
    cmd.mut_args(|a| {
        if !a.get_action().takes_values() {
            a
        } else if a.get_value_parser().type_id() == TypeId::of::<f64>() {
            a.allow_hyphen_values(true)
        } else {
            a.allow_negative_numbers(true)
        }
    })
    .mut_subcommands(negative_numbers)
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use super::*;

    /// The defaults of the point commands' flags are the libraries' table, which the Python
    /// package's defaults are tested against: the two front ends agree.
    #[test]
    fn point_defaults_are_the_libraries() {
        let cli = Cli::command();
        for command in ["simulate", "lyapunov", "stability", "classify"] {
            let sub = cli.find_subcommand(command).expect("a command");
            let flags: BTreeMap<String, String> = sub
                .get_arguments()
                .filter(|a| !a.get_default_values().is_empty() && a.get_id() != "format")
                .map(|a| {
                    let v = a.get_default_values()[0].to_string_lossy().into_owned();
                    (a.get_id().to_string(), v)
                })
                .collect();
            let table: BTreeMap<String, String> = peel_sweep::request::defaults(command)
                .expect("a point command")
                .into_iter()
                .map(|(k, v)| (k.to_string(), v))
                .collect();
            assert_eq!(flags, table, "{command}");
        }
    }
}
