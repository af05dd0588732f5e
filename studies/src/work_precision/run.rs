//! Running the cases: one simulation under a wall-time budget, the error
//! of its tip history against the reference, and the reference itself with
//! its checks. Writes nothing.

use super::cases::{
    Case, EVERY, FULL_REFERENCE_DT, QUICK_REFERENCE_DT, TIME_MATCH, reference_case,
};
use flexbeam::model::ModelSpec;
use flexbeam::simulate::{Outcome, Record, RunOptions, simulate};
use flexbeam::solve::Counters;
use std::ops::ControlFlow;
use std::path::Path;
use std::time::Instant;

/// How a run of the study ended.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum RunOutcome {
    Completed,
    /// The simulation stopped (no Newton convergence, step below dt_min, …).
    Failed {
        time: f64,
        reason: String,
    },
    /// Stopped by the study at the first record past the wall-time budget.
    OverBudget {
        time: f64,
        budget: f64,
    },
    /// Not run: a cheaper case of the same family exceeded the budget.
    Skipped {
        because: String,
    },
}

impl std::fmt::Display for RunOutcome {
    /// The outcome in words, as the tables and CSV files print it.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunOutcome::Completed => f.write_str("completed"),
            RunOutcome::Failed { time, reason } => write!(f, "failed at t = {time} s: {reason}"),
            RunOutcome::OverBudget { time, budget } => {
                write!(
                    f,
                    "failed: over the {budget} s wall-time budget at t = {time} s"
                )
            }
            RunOutcome::Skipped { because } => write!(f, "skipped: {because}"),
        }
    }
}

/// What a run delivered.
#[derive(Clone, Debug)]
pub(super) struct Run {
    /// `(t, tip_v)` at every record.
    pub(super) records: Vec<(f64, f64)>,
    /// Wall time of setup and integration, s.
    pub(super) wall_time: f64,
    /// Counters (unknown for a run stopped by the budget: `simulate`
    /// returns no result then).
    pub(super) counters: Option<Counters>,
    pub(super) outcome: RunOutcome,
}

impl Run {
    pub(super) fn skipped(because: String) -> Self {
        Run {
            records: Vec::new(),
            wall_time: f64::NAN,
            counters: None,
            outcome: RunOutcome::Skipped { because },
        }
    }
}

/// Runs `model`, stopping it at the first record after `budget` seconds
/// of wall time.
pub(super) fn run(model: &ModelSpec, budget: Option<f64>) -> Result<Run, String> {
    let start = Instant::now();
    let mut records = Vec::with_capacity((model.solver.t_end / EVERY) as usize + 2);
    let result = {
        let mut observe = |r: &Record| {
            records.push((r.t, r.tip[1]));
            match budget {
                Some(b) if start.elapsed().as_secs_f64() > b => ControlFlow::Break(()),
                _ => ControlFlow::Continue(()),
            }
        };
        let options = RunOptions::default().interrupted(&crate::signals::interrupted);
        simulate(model, options, &mut observe)
    };
    match result {
        Ok(r) => Ok(Run {
            records,
            wall_time: r.wall_time,
            counters: Some(r.counters),
            outcome: run_outcome(r.outcome, budget),
        }),
        Err(e) => Err(e.to_string()),
    }
}

/// The study's outcome of a simulation stopped (if at all) by `budget`.
pub(super) fn run_outcome(outcome: Outcome, budget: Option<f64>) -> RunOutcome {
    match outcome {
        Outcome::Completed => RunOutcome::Completed,
        Outcome::Failed { time, failure } => RunOutcome::Failed {
            time,
            reason: failure.to_string(),
        },
        // SIGINT or SIGTERM: the study stops after this run.
        Outcome::Interrupted { time } => RunOutcome::Failed {
            time,
            reason: "interrupted".to_owned(),
        },
        Outcome::Stopped { time } => RunOutcome::OverBudget {
            time,
            budget: budget.unwrap_or(f64::INFINITY),
        },
    }
}

/// Largest |tip_v − tip_v_ref| over the records of `records` (a prefix of
/// the reference's times, checked).
pub(super) fn deviation(records: &[(f64, f64)], reference: &[(f64, f64)]) -> Result<f64, String> {
    if records.len() > reference.len() {
        return Err(format!(
            "{} records, the reference has {}",
            records.len(),
            reference.len()
        ));
    }
    let mut max = 0.0_f64;
    for (i, (&(t, v), &(t_ref, v_ref))) in records.iter().zip(reference).enumerate() {
        if (t - t_ref).abs() > TIME_MATCH {
            return Err(format!(
                "record {i} is at t = {t} s, the reference's at t = {t_ref} s"
            ));
        }
        max = max.max((v - v_ref).abs());
    }
    Ok(max)
}

/// The reference and how far it is from converged.
pub(super) struct Reference {
    pub(super) elements: usize,
    pub(super) dt: f64,
    pub(super) records: Vec<(f64, f64)>,
    pub(super) max_abs_tip_v: f64,
    pub(super) wall_time: f64,
    pub(super) steps: u64,
    /// The time-step check: the step of the check run, the largest
    /// difference to the reference, m, and the reference's estimated
    /// error, m.
    pub(super) dt_check: (f64, f64, f64),
    /// The mesh check (full mode): elements of the check run and the
    /// largest difference, m.
    pub(super) mesh_check: Option<(usize, f64)>,
}

/// Runs `case` with no budget; anything but completing is an error (the
/// reference and its checks must exist).
pub(super) fn run_completed(case: &Case, scene_file: &Path) -> Result<Run, String> {
    let model = case.model(scene_file)?;
    let r = run(&model, None)?;
    if r.outcome != RunOutcome::Completed {
        return Err(format!("{}: {}", case.describe(), r.outcome));
    }
    Ok(r)
}

/// The reference and its checks, on two threads (their wall times are
/// not part of the study, so running side by side costs nothing).
///
/// Full mode: 128 elements at 1.25e-4 s, checked against dt/2 and
/// against 64 elements. Quick mode: 64 elements at 2.5e-4 s, checked
/// against 2·dt (a quarter of the cost of dt/2, which would take half
/// the minute); generalized-α being second order, the reference's error
/// is then about a third of the difference.
pub(super) fn reference(scene_file: &Path, quick: bool) -> Result<Reference, String> {
    let (elements, dt) = if quick {
        (64, QUICK_REFERENCE_DT)
    } else {
        (128, FULL_REFERENCE_DT)
    };
    let check_dt = if quick { 2.0 * dt } else { 0.5 * dt };
    let (main, (check, mesh)) = std::thread::scope(|s| {
        let check = s.spawn(|| run_completed(&reference_case(elements, check_dt), scene_file));
        let main = run_completed(&reference_case(elements, dt), scene_file);
        let mesh = (!quick).then(|| run_completed(&reference_case(elements / 2, dt), scene_file));
        let check = check.join().expect("the reference check does not panic");
        (main, (check, mesh))
    });
    let (main, check) = (main?, check?);
    let dt_difference = deviation(&check.records, &main.records)?;
    if check.records.len() != main.records.len() {
        return Err("the reference check has a different number of records".into());
    }
    // e(dt) ≈ C dt²: against dt/2 the difference is ¾ e(dt), against 2·dt 3 e(dt).
    let dt_error = if quick {
        dt_difference / 3.0
    } else {
        dt_difference * 4.0 / 3.0
    };
    let mesh_check = match mesh {
        Some(m) => Some((elements / 2, deviation(&m?.records, &main.records)?)),
        None => None,
    };
    Ok(Reference {
        elements,
        dt,
        max_abs_tip_v: main.records.iter().map(|r| r.1.abs()).fold(0.0, f64::max),
        wall_time: main.wall_time,
        steps: main.counters.map_or(0, |c| c.steps),
        records: main.records,
        dt_check: (check_dt, dt_difference, dt_error),
        mesh_check,
    })
}
