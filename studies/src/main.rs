//! The studies of flexbeam, one module per study, run by `cargo studies`
//! (an alias of `cargo run --package flexbeam-studies --`):
//!
//! - `cargo studies work-precision [--quick] [--out DIR]` runs the
//!   work-precision study (the Kane spin-up, a telescopic deployment, a
//!   free vibration of the third mode) and writes CSVs, a JSON report and
//!   plots to DIR (default `target/work-precision`) ([`work_precision`]);
//! - `cargo studies scaling [--quick] [--calibrate]` measures the cost per element from 4 to
//!   1024 elements, against simulated time and against segments
//!   ([`scaling`]);
//! - `cargo studies stress [--quick] [--out DIR]` runs the stress scenes and
//!   writes their table to DIR (default `target/stress`) ([`stress`]).
//!
//! The studies take SIGINT and SIGTERM as `flexbeam run` does
//! ([`signals`]): the run in progress stops at a step boundary with its
//! files written, the rest is skipped, and the exit status is 130 or 143.
//!
//! They live apart from `cargo xtask` so that the generator builds without
//! the runtime it feeds. This file only reads the command line and reports
//! failures.

mod scaling;
mod signals;
mod stress;
mod work_precision;

use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(bin_name = "cargo studies", about = "Studies of flexbeam")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The work-precision study of the Kane spin-up.
    WorkPrecision {
        /// The smaller study (a coarser reference, fewer steps, a shorter budget).
        #[arg(long)]
        quick: bool,
        /// Output folder (default: target/work-precision).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Only these problems: spin-up, telescopic, free-vibration,
        /// spin-up-gravity (repeatable; default all).
        #[arg(long)]
        problem: Vec<String>,
    },
    /// The scaling study: cost per element from 4 to 1024 elements, against
    /// simulated time and against segments.
    Scaling {
        /// Fewer meshes, one run each instead of the fastest of three.
        #[arg(long)]
        quick: bool,
        /// Write the measured cost per step and element of each integrator
        /// to runtime/src/report/costs.toml, which `flexbeam check
        /// --accuracy` reads.
        #[arg(long)]
        calibrate: bool,
    },
    /// The stress scenes: each completes or stops with a located reason,
    /// with nothing lost.
    Stress {
        /// The shorter versions of the long scenes.
        #[arg(long)]
        quick: bool,
        /// Output folder (default: target/stress).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the studies live in the workspace")
        .to_path_buf()
}

fn main() -> ExitCode {
    let root = workspace_root();
    let result = match Cli::parse().command {
        Command::WorkPrecision {
            quick,
            out,
            problem,
        } => {
            let out = out.unwrap_or_else(|| root.join("target").join("work-precision"));
            signals::install().and_then(|()| work_precision::study(&root, quick, &out, &problem))
        }
        Command::Stress { quick, out } => {
            let out = out.unwrap_or_else(|| root.join("target").join("stress"));
            stress::report(&root, quick, &out)
        }
        Command::Scaling { quick, calibrate } => {
            signals::install().and_then(|()| scaling::scaling(&root, quick, calibrate))
        }
    };
    if let Some(code) = signals::status() {
        if let Err(e) = &result {
            eprintln!("{e}");
        }
        eprintln!("interrupted: the files of what ran are written");
        return ExitCode::from(code);
    }
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}
