//! Many runs at once, as `flexbeam run a.toml b.toml --sweep key=v1,v2`
//! does them: the grid of runs (every scene × every combination of the
//! swept values), one output folder per run, the runs spread over worker
//! threads (one run per core), and the table of how each one ended.
//!
//! Each run is [`super::run_scene_with`] into its own folder, so the runs
//! share nothing but the worker pool: one that fails (an invalid scene, a
//! simulation that stops) is reported in its row and the others go on.

use super::run::{RunError, RunOptions, run_scene_with};
use crate::output::{OutputError, format_number, write_csv_atomic};
use crate::scene::{SceneError, split_override};
use crate::simulate::Outcome;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// One run of a sweep: a scene, its overrides, its output folder.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRun {
    /// The scene file.
    pub scene: PathBuf,
    /// `KEY=VALUE` overrides: the common `--set` ones, then this run's swept values.
    pub overrides: Vec<String>,
    /// The swept `KEY=VALUE` pairs of this run alone (empty without `--sweep`).
    pub swept: Vec<String>,
    /// Output folder: `<out>/<scene stem>[/<key=value,...>]`.
    pub out_dir: PathBuf,
}

/// How one run of a sweep ended.
#[derive(Debug)]
pub enum SweepOutcome {
    /// The simulation ran; its outcome (completed, failed, interrupted).
    Ran {
        /// The simulation's outcome.
        outcome: Outcome,
        /// Accepted steps.
        steps: u64,
        /// Wall time of the simulation, s.
        wall_time: f64,
        /// Largest |tip v|, m, over every step.
        max_tip_v: f64,
    },
    /// The run could not be carried out (invalid scene, setup, output).
    Error(RunError),
}

/// A finished run of a sweep.
#[derive(Debug)]
pub struct SweepResult {
    /// What was run.
    pub run: SweepRun,
    /// How it ended.
    pub outcome: SweepOutcome,
}

impl SweepResult {
    /// Whether the run completed its simulation.
    pub fn completed(&self) -> bool {
        matches!(
            self.outcome,
            SweepOutcome::Ran {
                outcome: Outcome::Completed,
                ..
            }
        )
    }
}

/// A `--sweep` argument that is not `KEY=V1,V2,...`.
#[derive(Debug, thiserror::Error)]
#[error("--sweep {argument}: {problem}")]
pub struct SweepError {
    /// The argument as given.
    pub argument: String,
    /// What is wrong and what is expected.
    pub problem: String,
}

/// A swept key and its values, parsed from `KEY=V1,V2,...`.
///
/// # Errors
/// If there is no `=`, no key, or an empty value in the list.
pub fn parse_sweep(text: &str) -> Result<(String, Vec<String>), SweepError> {
    let Some((key, values)) = text.split_once('=').filter(|(k, _)| !k.trim().is_empty()) else {
        return Err(SweepError {
            argument: text.to_owned(),
            problem: "expected `key=value,value,...`, as in `solver.dt=1e-3,5e-4`".to_owned(),
        });
    };
    let key = key.trim();
    let values: Vec<String> = values.split(',').map(|v| v.trim().to_owned()).collect();
    if values.iter().any(String::is_empty) {
        return Err(SweepError {
            argument: text.to_owned(),
            problem: "a swept value is empty; list the values separated by commas, e.g. \
                      `solver.dt=1e-3,5e-4`"
                .to_owned(),
        });
    }
    Ok((key.to_owned(), values))
}

/// A folder name for `text`: path separators and other characters that
/// do not belong in a file name become `_`.
fn folder_name(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            '/' | '\\' | ':' | '*' | '?' | '"' | '<' | '>' | '|' | ' ' => '_',
            c => c,
        })
        .collect()
}

/// The runs of a sweep: every scene (in the order given) × every
/// combination of the swept values (the first sweep varying slowest), each
/// with the common overrides `set` before its swept ones, in
/// `out/<scene stem>/<key=value,...>` (`out/<scene stem>` without sweeps;
/// scenes of the same stem get `-2`, `-3`, … after it).
///
/// # Errors
/// If a `--sweep` is not `KEY=V1,V2,...` or sweeps a key twice.
pub fn sweep_runs(
    scenes: &[PathBuf],
    set: &[String],
    sweeps: &[String],
    out: &Path,
) -> Result<Vec<SweepRun>, SweepError> {
    let mut axes: Vec<(String, Vec<String>)> = Vec::new();
    for s in sweeps {
        let (key, values) = parse_sweep(s)?;
        if axes.iter().any(|(k, _)| *k == key) {
            return Err(SweepError {
                argument: s.clone(),
                problem: format!("`{key}` is swept twice; give all its values in one --sweep"),
            });
        }
        axes.push((key, values));
    }
    // Every combination, the last axis varying fastest.
    let mut combinations: Vec<Vec<String>> = vec![Vec::new()];
    for (key, values) in &axes {
        combinations = combinations
            .iter()
            .flat_map(|c| {
                values.iter().map(move |v| {
                    let mut next = c.clone();
                    next.push(format!("{key}={v}"));
                    next
                })
            })
            .collect();
    }
    let mut stems: Vec<String> = Vec::new();
    let mut runs = Vec::new();
    for scene in scenes {
        let stem = scene
            .file_stem()
            .map_or_else(|| "scene".into(), |s| s.to_string_lossy().into_owned());
        let same = stems.iter().filter(|s| **s == stem).count();
        stems.push(stem.clone());
        let folder = if same == 0 {
            stem
        } else {
            format!("{stem}-{}", same + 1)
        };
        for swept in &combinations {
            let mut out_dir = out.join(&folder);
            if !swept.is_empty() {
                out_dir = out_dir.join(folder_name(&swept.join(",")));
            }
            runs.push(SweepRun {
                scene: scene.clone(),
                overrides: set.iter().chain(swept).cloned().collect(),
                swept: swept.clone(),
                out_dir,
            });
        }
    }
    Ok(runs)
}

/// The number of worker threads for `runs` runs: `jobs` if given, else
/// the cores [`std::thread::available_parallelism`] reports, never more
/// than the runs.
pub fn worker_count(jobs: Option<usize>, runs: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    jobs.unwrap_or(cores).min(runs).max(1)
}

/// Runs every run of `runs` on `jobs` worker threads, each into its own
/// folder; `interrupted` is asked by every run after each step attempt
/// (runs not yet started when it says yes are not started: they are
/// reported as interrupted at t = 0). `done` is called once per finished
/// run, in the order they finish. Returns the results in the order of
/// `runs`.
pub fn run_sweep(
    runs: &[SweepRun],
    jobs: usize,
    interrupted: &(dyn Fn() -> bool + Sync),
    command_line: &[String],
    done: &(dyn Fn(&SweepResult) + Sync),
) -> Vec<SweepResult> {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<SweepResult>>> =
        Mutex::new((0..runs.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..jobs.max(1) {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(run) = runs.get(i) else { break };
                    let result = SweepResult {
                        run: run.clone(),
                        outcome: if interrupted() {
                            SweepOutcome::Ran {
                                outcome: Outcome::Interrupted { time: 0.0 },
                                steps: 0,
                                wall_time: 0.0,
                                max_tip_v: 0.0,
                            }
                        } else {
                            one_run(run, interrupted, command_line)
                        },
                    };
                    done(&result);
                    results.lock().expect("no worker panics holding the lock")[i] = Some(result);
                }
            });
        }
    });
    results
        .into_inner()
        .expect("no worker panics holding the lock")
        .into_iter()
        .map(|r| r.expect("every run is taken by a worker"))
        .collect()
}

fn one_run(
    run: &SweepRun,
    interrupted: &(dyn Fn() -> bool + Sync),
    command_line: &[String],
) -> SweepOutcome {
    let overrides: Result<Vec<(&str, &str)>, SceneError> =
        run.overrides.iter().map(|o| split_override(o)).collect();
    let overrides = match overrides {
        Ok(o) => o,
        Err(e) => return SweepOutcome::Error(e.into()),
    };
    let report = run_scene_with(
        &run.scene,
        &overrides,
        &run.out_dir,
        RunOptions {
            progress: &mut |_, _| {},
            interrupted: &|| interrupted(),
            warned: &mut |_| {},
            command_line: command_line.to_vec(),
        },
    );
    match report {
        Ok(r) => SweepOutcome::Ran {
            steps: r.result.counters.steps,
            wall_time: r.result.wall_time,
            max_tip_v: r.result.extremes.max_abs_tip_v,
            outcome: r.result.outcome,
        },
        Err(e) => SweepOutcome::Error(e),
    }
}

/// One line of the outcome column: `completed`, `failed at t = … s: …`,
/// `interrupted at t = … s`, `error: …`.
pub fn outcome_text(outcome: &SweepOutcome) -> String {
    match outcome {
        SweepOutcome::Ran { outcome, .. } => match outcome {
            Outcome::Completed => "completed".to_owned(),
            Outcome::Failed { time, failure } => format!("failed at t = {time} s: {failure}"),
            Outcome::Stopped { time } => format!("stopped at t = {time} s"),
            Outcome::Interrupted { time } => format!("interrupted at t = {time} s"),
        },
        SweepOutcome::Error(e) => format!("error: {e}"),
    }
}

/// The table of a sweep's runs: folder, steps, wall time, max |tip v|,
/// outcome; then a count of the completed runs.
pub fn sweep_table(results: &[SweepResult], jobs: usize, wall_time: f64) -> String {
    let name_width = results
        .iter()
        .map(|r| r.run.out_dir.display().to_string().chars().count())
        .max()
        .unwrap_or(0)
        .max(6);
    let mut text = format!(
        "{:<name_width$}  {:>8}  {:>9}  {:>12}  outcome\n",
        "output", "steps", "wall [s]", "max|tip_v| m"
    );
    for r in results {
        let (steps, wall, tip) = match &r.outcome {
            SweepOutcome::Ran {
                steps,
                wall_time,
                max_tip_v,
                ..
            } => (
                steps.to_string(),
                format!("{wall_time:.3}"),
                format!("{max_tip_v:.6e}"),
            ),
            SweepOutcome::Error(_) => ("-".into(), "-".into(), "-".into()),
        };
        text.push_str(&format!(
            "{:<name_width$}  {steps:>8}  {wall:>9}  {tip:>12}  {}\n",
            r.run.out_dir.display().to_string(),
            outcome_text(&r.outcome)
        ));
    }
    let completed = results.iter().filter(|r| r.completed()).count();
    text.push_str(&format!(
        "{completed} of {} runs completed ({jobs} at a time, {wall_time:.2} s)\n",
        results.len()
    ));
    text
}

/// The name of a sweep's table in its output folder.
pub const SWEEP_FILE: &str = "sweep.csv";

/// Writes `sweep.csv` in `out`: one row per run (scene, swept values,
/// folder, outcome, steps, wall time, max |tip v|), in the order of the runs.
///
/// # Errors
/// If the folder or the file cannot be written.
pub fn write_sweep_csv(out: &Path, results: &[SweepResult]) -> Result<PathBuf, OutputError> {
    std::fs::create_dir_all(out).map_err(|source| OutputError::Io {
        path: out.to_path_buf(),
        source,
    })?;
    let path = out.join(SWEEP_FILE);
    let header = [
        "scene",
        "swept",
        "out_dir",
        "outcome",
        "steps",
        "wall_time_s",
        "max_abs_tip_v",
    ]
    .map(str::to_owned)
    .to_vec();
    let rows = results.iter().map(|r| {
        let (steps, wall, tip) = match &r.outcome {
            SweepOutcome::Ran {
                steps,
                wall_time,
                max_tip_v,
                ..
            } => (
                steps.to_string(),
                format_number(*wall_time),
                format_number(*max_tip_v),
            ),
            SweepOutcome::Error(_) => (String::new(), String::new(), String::new()),
        };
        vec![
            r.run.scene.display().to_string(),
            r.run.swept.join(" "),
            r.run.out_dir.display().to_string(),
            outcome_text(&r.outcome),
            steps,
            wall,
            tip,
        ]
    });
    write_csv_atomic(&path, std::iter::once(header).chain(rows))?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strings(s: &[&str]) -> Vec<String> {
        s.iter().map(|s| (*s).to_owned()).collect()
    }

    #[test]
    fn the_grid_is_every_scene_times_every_combination() {
        let runs = sweep_runs(
            &[PathBuf::from("a/x.toml"), PathBuf::from("b/x.toml")],
            &strings(&["solver.t_end=1"]),
            &strings(&["solver.dt=1e-3, 5e-4", "model.order=2,4"]),
            Path::new("out"),
        )
        .unwrap();
        assert_eq!(runs.len(), 8);
        assert_eq!(
            runs[1].overrides,
            strings(&["solver.t_end=1", "solver.dt=1e-3", "model.order=4"])
        );
        assert_eq!(runs[2].swept, strings(&["solver.dt=5e-4", "model.order=2"]));
        assert_eq!(
            runs[0].out_dir,
            Path::new("out/x/solver.dt=1e-3,model.order=2")
        );
        // The second scene of the same stem gets a folder of its own.
        assert_eq!(
            runs[7].out_dir,
            Path::new("out/x-2/solver.dt=5e-4,model.order=4")
        );
        assert_eq!(runs[7].scene, Path::new("b/x.toml"));
    }

    #[test]
    fn without_sweeps_each_scene_runs_once() {
        let runs = sweep_runs(
            &[PathBuf::from("a.toml"), PathBuf::from("b.toml")],
            &[],
            &[],
            Path::new("o"),
        )
        .unwrap();
        let dirs: Vec<&Path> = runs.iter().map(|r| r.out_dir.as_path()).collect();
        assert_eq!(dirs, [Path::new("o/a"), Path::new("o/b")]);
    }

    #[test]
    fn a_value_with_a_path_separator_stays_one_folder() {
        let runs = sweep_runs(
            &[PathBuf::from("a.toml")],
            &[],
            &strings(&["title=x/y"]),
            Path::new("o"),
        )
        .unwrap();
        assert_eq!(runs[0].out_dir, Path::new("o/a/title=x_y"));
    }

    #[test]
    fn bad_sweeps_name_themselves() {
        let twice = sweep_runs(
            &[PathBuf::from("a.toml")],
            &[],
            &strings(&["solver.dt=1", "solver.dt=2"]),
            Path::new("o"),
        )
        .unwrap_err()
        .to_string();
        assert!(twice.contains("`solver.dt` is swept twice"), "{twice}");
        let empty = parse_sweep("solver.dt=1,").unwrap_err().to_string();
        assert!(empty.contains("solver.dt=1,"), "{empty}");
        assert!(empty.contains("a swept value is empty"), "{empty}");
    }

    #[test]
    fn workers_are_the_cores_or_the_jobs_never_more_than_the_runs() {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        assert_eq!(worker_count(None, 1000), cores);
        assert_eq!(worker_count(Some(3), 1000), 3);
        assert_eq!(worker_count(Some(8), 2), 2);
        assert_eq!(worker_count(None, 0), 1);
    }
}
