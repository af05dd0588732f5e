//! Developer chores of flexbeam:
//!
//! - `cargo xtask regenerate` writes the generated crate from the generator;
//!   `cargo xtask regenerate --check` writes nothing and fails, naming the
//!   stale files, if the committed output differs from what the generator
//!   produces now ([`regenerate`]).
//!
//! xtask depends on the generator only, so it builds (and can repair
//! generated/) when the crates it writes, or the runtime linking them, do
//! not. The studies and benchmark reports are `cargo studies` (the
//! `flexbeam-studies` crate).
//!
//! This file only reads the command line and reports failures.

mod regenerate;

use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(bin_name = "cargo xtask", about = "Developer chores of flexbeam")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Rewrite generated/ from the generator.
    Regenerate {
        /// Write nothing; fail, naming the stale files, if generated/ is not
        /// what the generator writes.
        #[arg(long)]
        check: bool,
    },
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

fn main() -> ExitCode {
    let root = workspace_root();
    let result = match Cli::parse().command {
        Command::Regenerate { check } => regenerate::regenerate(
            &root,
            if check {
                regenerate::Mode::Check
            } else {
                regenerate::Mode::Write
            },
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}
