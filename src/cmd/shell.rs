//! `peel schema`, `peel completions` and `peel man`: printed from the libraries' types
//! and the clap definition itself, so they never disagree with what peel does.

use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::CommandFactory;
use peel_sweep::schema::{schema, SchemaKind};

use crate::cli::{Cli, CompletionsArgs, ManArgs, SchemaArgs, SchemaKindArg};

pub fn schema_cmd(a: SchemaArgs) -> Result<ExitCode> {
    let kind = match a.kind {
        SchemaKindArg::Sweep => SchemaKind::Sweep,
        SchemaKindArg::Settings => SchemaKind::Settings,
        SchemaKindArg::Point => SchemaKind::Point,
        SchemaKindArg::Summary => SchemaKind::Summary,
    };
    println!("{}", serde_json::to_string_pretty(&schema(kind))?);
    Ok(ExitCode::SUCCESS)
}

pub fn completions(a: CompletionsArgs) -> Result<ExitCode> {
    clap_complete::generate(a.shell, &mut Cli::command(), "peel", &mut std::io::stdout());
    Ok(ExitCode::SUCCESS)
}

pub fn man(a: ManArgs) -> Result<ExitCode> {
    let cmd = Cli::command();
    match a.out {
        None => clap_mangen::Man::new(cmd).render(&mut std::io::stdout())?,
        Some(dir) => {
            std::fs::create_dir_all(&dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
            clap_mangen::generate_to(cmd, &dir)
                .with_context(|| format!("cannot write the pages into {}", dir.display()))?;
            eprintln!("peel man: wrote the pages into {}", dir.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}
