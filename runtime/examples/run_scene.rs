//! A shipped scene run from Rust: load it, set it up, run it to its end
//! with a record every output interval, and read what a user compares
//! with the published result.
//!
//! ```sh
//! cargo run --release -p flexbeam --example run_scene [SCENE.toml]
//! ```
//!
//! Without an argument it runs the Kane, Ryan & Banerjee (1987) spin-up
//! (scenes/kane-spin-up.toml), whose tip dips to about −0.40 m near 7 s.

use flexbeam::simulate::{Outcome, RunOptions, Simulation};
use std::ops::ControlFlow;
use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    match run(std::env::args_os().nth(1).map(PathBuf::from)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}

/// Runs the scene at `path` (the spin-up without one) and prints what it
/// gave; an error says what failed.
fn run(path: Option<PathBuf>) -> Result<(), String> {
    let path = path.unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/kane-spin-up.toml")
    });
    // The scene file read and checked: a key that is wrong is named here.
    let spec = flexbeam::load_scene(&path, &[]).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut sim = Simulation::new(&spec).map_err(|e| e.to_string())?;
    sim.initialize(spec.initial)
        .map_err(|e| format!("initial state: {e}"))?;
    // Every record of the run, as `flexbeam run` writes them to its CSV.
    let mut lowest = (0.0, f64::INFINITY);
    let mut records = 0;
    let outcome = sim.run(RunOptions::default().every(spec.output.every), &mut |r| {
        records += 1;
        if r.tip[1] < lowest.1 {
            lowest = (r.t, r.tip[1]);
        }
        ControlFlow::Continue(())
    });
    let counters = sim.counters();
    println!(
        "{}: {records} records, {} steps, {} Newton iterations",
        path.display(),
        counters.steps,
        counters.newton_iterations
    );
    println!(
        "lowest tip deflection v = {:.4} m at t = {:.2} s",
        lowest.1, lowest.0
    );
    let (system, state) = sim.system_and_state();
    let axis = system.deformed_axis(&state.q);
    let tip = axis.last().expect("a beam has nodes");
    println!(
        "at t = {} s the tip node is at ({:.4}, {:.4}, {:.4}) m in joint components",
        state.t, tip[0], tip[1], tip[2]
    );
    match outcome {
        Outcome::Completed => Ok(()),
        other => Err(format!("the run did not complete: {other:?}")),
    }
}

/// `cargo test` runs the example on its default scene.
#[cfg(test)]
mod tests {
    /// The spin-up completes; its tip dips to about −0.40 m near 7 s (Kane,
    /// Ryan & Banerjee 1987, Fig. 3), which the scene's own tests check.
    #[test]
    fn the_spin_up_runs_from_rust() {
        super::run(None).unwrap();
    }
}
