//! What the commands write: a scene run from start to finish (`run`: the
//! streamed `timeseries.csv`, `summary.json`, the tip plots, the one-screen
//! summary, and what a run will evaluate), model orders and measure
//! families side by side (`compare`), the static equilibrium (`static`), and the modal writers (`modes`: `modes.csv`/`.json`;
//! `campbell`: `campbell.csv`/`.json` and the Campbell diagram).
//!
//! A failing simulation is not an error here: the run keeps every row
//! written so far and says in the summary when and why it stopped. This
//! module composes scenes, simulations and output files; it computes no
//! mechanics and formats no files of its own (that is [`crate::output`]).

pub mod accuracy;
mod campbell;
mod compare;
mod modes;
pub mod provenance;
mod run;
mod statics;
mod sweep;

pub use campbell::write_campbell;
pub use compare::{Choice, ChoiceError, choice_dir, choices, compare_models, compare_models_until};
pub use modes::{write_modes, write_state_space};
pub use run::{
    RunError, RunOptions, RunReport, default_out_dir, plan, run_scene, run_scene_with, summary_text,
};
pub use statics::{STATIC_PATH_FILE, STATIC_SUMMARY_FILE, StaticReport, run_static, static_text};
pub use sweep::{
    SWEEP_FILE, SweepError, SweepOutcome, SweepResult, SweepRun, outcome_text, parse_sweep,
    run_sweep, sweep_runs, sweep_table, worker_count, write_sweep_csv,
};
