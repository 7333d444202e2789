//! The commands, one file per family: validated settings in, library calls, output out.

mod bifurcation;
mod cluster;
mod fake;
mod model;
mod plot;
mod report;
mod report_blocks;
mod report_compare;
mod report_format;
mod report_runs;
mod shell;
mod slurm_script;
mod submit;
mod sweep;
mod sweep_log;
mod writer;

use std::process::ExitCode;

use anyhow::Result;

use crate::cli::{Cli, Command};

pub fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Simulate(a) => model::simulate(a),
        Command::Stability(a) => model::stability(a),
        Command::Lyapunov(a) => model::lyapunov(a),
        Command::Floquet(a) => model::floquet_cmd(a),
        Command::Classify(a) => sweep::classify_cmd(a),
        Command::Bifurcation(a) => bifurcation::bifurcation(a),
        Command::Sweep(a) => sweep::sweep(a),
        Command::Check(a) => sweep::check(a),
        Command::Diagram(a) => sweep::diagram(a),
        Command::Merge(a) => cluster::merge(a),
        Command::Slurm(a) => cluster::slurm(a),
        Command::Plot(a) => plot::run(a),
        Command::Report(a) => report::report(a),
        Command::Schema(a) => shell::schema_cmd(a),
        Command::Completions(a) => shell::completions(a),
        Command::Man(a) => shell::man(a),
    }
}
