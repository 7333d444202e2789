//! `peel`: the command-line front end. The flags are parsed in [`cli`] and checked by the
//! libraries, the commands in [`cmd`] call the library crates, and [`report`] maps errors to
//! exit codes (2 for the user's, 1 for failures). `cli` and `report` are the package's
//! library (`src/lib.rs`).

mod cmd;

use peel::{cli, report};

use std::process::ExitCode;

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
    match cmd::run(args) {
        Ok(code) => code,
        Err(e) => report::fail(&e),
    }
}
