//! `peel`: the command-line front end. Raw flags are turned into validated settings in
//! [`cli`], then the library crates do the work; errors are mapped to exit codes here only.

mod cli;
mod cluster_cmd;
mod commands;
mod output;
mod plot_cmd;
mod sweep_cmd;

use std::process::ExitCode;

/// An error in what the user asked for (flags, parameters, files): exit code 2.
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

fn main() -> ExitCode {
    let args = match cli::parse() {
        Ok(a) => a,
        Err(e) => {
            // clap prints its own help/usage; exit 0 for --help/--version, 2 otherwise.
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match commands::run(args) {
        Ok(code) => code,
        Err(e) => {
            let usage = e.downcast_ref::<UsageError>().is_some()
                || e.downcast_ref::<peel_model::ModelError>().is_some();
            let msg = format!("{e:#}");
            eprintln!("peel: {}", msg.lines().next().unwrap_or(""));
            ExitCode::from(if usage { 2 } else { 1 })
        }
    }
}
