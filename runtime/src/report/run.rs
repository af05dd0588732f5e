//! A scene run from start to finish, as `flexbeam run` does it: load and
//! validate the scene, stream `timeseries.csv` row by row while the run goes,
//! then write `summary.json` and the tip plots.

use super::provenance;
use crate::model::{IntegratorKind, JacobianPolicy, LoadPlace, ModelSpec};
use crate::output::{self, OutputError, Panel, TimeSeriesWriter};
use crate::range_watch::RunWarning;
use crate::scene::{self, SceneError};
use crate::simulate::{self, Outcome, Record, RunResult, SetupError, StartError};
use serde_json::json;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

/// Why a run could not be carried out (a simulation that fails is not an
/// error: it is reported in the result).
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scene is invalid.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The model cannot be set up.
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// The run cannot start where it was asked.
    #[error(transparent)]
    Start(#[from] StartError),
    /// Output could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

impl From<simulate::RunError> for RunError {
    fn from(e: simulate::RunError) -> Self {
        match e {
            simulate::RunError::Setup(e) => RunError::Setup(e),
            simulate::RunError::Start(e) => RunError::Start(e),
        }
    }
}

/// What a finished run produced.
#[derive(Debug)]
pub struct RunReport {
    /// The validated model.
    pub model: ModelSpec,
    /// The simulation's result.
    pub result: RunResult,
    /// Output folder.
    pub out_dir: PathBuf,
    /// The files written.
    pub files: Vec<PathBuf>,
}

/// The default output folder of a scene: `out/<scene file stem>`.
pub fn default_out_dir(scene: &Path) -> PathBuf {
    let stem = scene
        .file_stem()
        .map_or_else(|| "scene".into(), |s| s.to_string_lossy().into_owned());
    PathBuf::from("out").join(stem)
}

/// What the run evaluates and what it skips, in words (for `check` and the summary).
pub fn plan(model: &ModelSpec) -> serde_json::Value {
    let fixed = !model.length_varies();
    let spin_constant = model.motion.omega.iter().flatten().all(|p| p.is_constant())
        && model
            .motion
            .rotation
            .as_ref()
            .is_none_or(|r| r.angles.iter().all(|p| p.is_constant()));
    let elements: usize = model.segments.iter().map(|s| s.elements).sum();
    // The energy-conserving scheme forms its iteration matrix as generalized-α does.
    let generalized_alpha = matches!(
        model.solver.integrator,
        IntegratorKind::GeneralizedAlpha | IntegratorKind::EnergyConserving
    );
    json!({
        "fields": model.fields.to_string(),
        "planar_reduction": model.reduction_note(),
        "kinematics": model.kinematics.to_string(),
        "order": model.order,
        "element": model.element.to_string(),
        "segments": model.segments.len(),
        "elements": elements,
        "flow_terms": if fixed { "skipped (fixed length)" } else { "evaluated (length varies)" },
        "newton": if model.order == 2 { "none (linear model: one solve per step)" } else { "exact tangents" },
        "iteration_matrix": if model.order == 2 && fixed && spin_constant && generalized_alpha {
            "factored once"
        } else if !generalized_alpha || (model.order == 2 && model.hub.is_none()) {
            "refactored as needed"
        } else if model.solver.jacobian == JacobianPolicy::EveryIteration {
            "factored every Newton iteration"
        } else {
            "kept while Newton contracts fast, refactored when it slows"
        },
        "integrator": model.solver.integrator.name(),
        "adaptive": model.solver.adaptive || model.solver.integrator == IntegratorKind::RungeKutta45,
        "joint_orientation": match &model.motion.rotation {
            Some(r) => format!(
                "angle profiles, sequence {}",
                r.sequence.iter().map(|&k| ["x", "y", "z"][k]).collect::<String>()
            ),
            None => "rates about the joint axes".to_owned(),
        },
        "point_loads": model
            .loads
            .iter()
            .map(|l| format!(
                "{} at {}{}",
                if l.follower { "follower" } else { "dead" },
                match l.at {
                    LoadPlace::Tip => "the tip".to_owned(),
                    LoadPlace::At(x) => format!("{x} m"),
                },
                if l.is_constant() { "" } else { ", scaled in time" }
            ))
            .collect::<Vec<_>>(),
    })
}

/// How [`run_scene_with`] reports, stops and records a run.
pub struct RunOptions<'a> {
    /// Called after each record with the simulated time and the end time, s.
    pub progress: &'a mut dyn FnMut(f64, f64),
    /// Asked after every step attempt and every row written: a yes stops
    /// the run there ([`Outcome::Interrupted`]), and its results so far are
    /// written as for any other end.
    pub interrupted: &'a dyn Fn() -> bool,
    /// Given each model-range warning of the run as soon as it is raised
    /// (each kind once; the summary keeps them all, `run_warnings`).
    pub warned: &'a mut dyn FnMut(&RunWarning),
    /// The command line the summary records (`provenance.command_line`).
    pub command_line: Vec<String>,
}

/// Runs a scene file with `--set` overrides into `out_dir`; `progress`
/// receives the fraction done after each record. The summary records this
/// process's command line. See [`run_scene_with`].
///
/// # Errors
/// If the scene is invalid, the model cannot be set up or output fails.
pub fn run_scene(
    scene_path: &Path,
    overrides: &[(&str, &str)],
    out_dir: &Path,
    progress: &mut dyn FnMut(f64),
) -> Result<RunReport, RunError> {
    let mut fraction = |t: f64, t_end: f64| progress(t / t_end);
    run_scene_with(
        scene_path,
        overrides,
        out_dir,
        RunOptions {
            progress: &mut fraction,
            interrupted: &|| false,
            warned: &mut |_| {},
            command_line: std::env::args().collect(),
        },
    )
}

/// Runs a scene file with `--set` overrides into `out_dir`: removes the
/// files an earlier flexbeam command left there
/// ([`output::remove_known_files`]; nothing else), writes `columns.json`,
/// streams `timeseries.csv`, then writes `summary.json` (the outcome, every
/// counter, the extremes over every step, the provenance) and the tip plots
/// of what was computed, however the run ended.
///
/// # Errors
/// If the scene is invalid, the model cannot be set up or output fails.
pub fn run_scene_with(
    scene_path: &Path,
    overrides: &[(&str, &str)],
    out_dir: &Path,
    options: RunOptions<'_>,
) -> Result<RunReport, RunError> {
    let RunOptions {
        progress,
        interrupted,
        warned,
        command_line,
    } = options;
    let model = scene::load(scene_path, overrides)?;
    let provenance = provenance::provenance(scene_path, overrides, &command_line)?;
    output::remove_known_files(out_dir)?;
    let hub = model.hub.is_some();
    let columns_path = out_dir.join(output::COLUMNS_FILE);
    output::write_json_atomic(
        &columns_path,
        &json!({
            "file": output::TIMESERIES_FILE,
            "columns": Record::table(hub),
        }),
    )?;
    let mut writer = TimeSeriesWriter::create(out_dir, &Record::columns(hub))?;
    let t_end = model.solver.t_end;
    let mut write_error = None;
    // Asked after every row too: one step can pass many output times (an
    // `output.every` far below the step), and an interrupt stops there.
    let mut interrupted_at_row = false;
    let options = simulate::RunOptions::default()
        .interrupted(interrupted)
        .warned(warned);
    let mut result = simulate::simulate(&model, options, &mut |r: &Record| match writer
        .write_row(&r.values())
    {
        Ok(()) => {
            progress(r.t, t_end);
            if interrupted() {
                interrupted_at_row = true;
                return ControlFlow::Break(());
            }
            ControlFlow::Continue(())
        }
        Err(e) => {
            write_error = Some(e);
            ControlFlow::Break(())
        }
    })?;
    if let Some(e) = write_error {
        return Err(e.into());
    }
    if let (true, Outcome::Stopped { time }) = (interrupted_at_row, &result.outcome) {
        result.outcome = Outcome::Interrupted { time: *time };
    }
    let csv = writer.path().to_path_buf();
    writer.finish()?;
    let summary = summary_json(
        &model,
        scene_path,
        overrides,
        &result.variant,
        result.unknowns,
        json!({
        "solver": {
            "integrator": model.solver.integrator.name(),
            "rho_inf": model.solver.rho_inf,
            "dt": model.solver.dt,
            "adaptive": model.solver.adaptive,
            "tolerance": model.solver.tolerance,
            "dt_min": model.solver.dt_min,
            "dt_max": model.solver.dt_max,
            "t_end": model.solver.t_end,
            "newton_tolerance": model.solver.newton_tolerance,
            "jacobian": model.solver.jacobian.name(),
        },
        "outcome": result.outcome,
        "wall_time_s": result.wall_time,
        "steps": result.counters.steps,
        "rejected_steps": result.counters.rejected_steps,
        "newton_iterations": result.counters.newton_iterations,
        "factorizations": result.counters.factorizations,
        "function_evaluations": result.counters.function_evaluations,
        "retried_steps": result.counters.retried_steps,
        "substeps": result.counters.substeps,
        "smallest_substep_s": result.smallest_substep,
        "records": result.records,
        "run_warnings": result.warnings,
        "maxima": result.extremes,
        "provenance": provenance,
        }),
    );
    let mut summary = summary;
    if let Some(list) = summary["warnings"].as_array_mut() {
        list.extend(result.warnings.iter().map(|w| json!(w.message)));
    }
    let summary_path = output::write_summary(out_dir, &summary)?;
    let mut panels = vec![
        Panel::new("deflection [m]", &[("tip_v", "tip v"), ("tip_w", "tip w")]),
        Panel::new("axial [m]", &[("tip_u", "tip u")]),
    ];
    if model.fields.is_spatial() {
        panels.push(Panel::new("twist [rad]", &[("tip_phi", "tip φ")]));
    }
    if model.length_varies() {
        panels.push(Panel::new("length [m]", &[("length", "exposed length")]));
    }
    let title = match &result.outcome {
        Outcome::Completed => model.title.clone(),
        Outcome::Failed { time, .. } | Outcome::Stopped { time } => {
            format!("{} (stopped at t = {time:.3} s)", model.title)
        }
        Outcome::Interrupted { time } => {
            format!("{} (interrupted at t = {time:.3} s)", model.title)
        }
    };
    let plots = output::plot_time_series(out_dir, "tip", &title, &csv, &panels)?;
    Ok(RunReport {
        model,
        result,
        out_dir: out_dir.to_path_buf(),
        files: vec![csv, columns_path, summary_path, plots.png, plots.svg],
    })
}

/// A summary file's JSON: what every command's summary starts with (the
/// scene, its overrides, the variant and the plan), the command's own
/// `body` (an object), and the scene's warnings.
pub(super) fn summary_json(
    model: &ModelSpec,
    scene_path: &Path,
    overrides: &[(&str, &str)],
    variant: &str,
    unknowns: usize,
    body: serde_json::Value,
) -> serde_json::Value {
    let mut out = json!({
        "title": model.title,
        "scene": scene_path.display().to_string(),
        "overrides": overrides.iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>(),
        "variant": variant,
        "unknowns": unknowns,
        "plan": plan(model),
    });
    if let (Some(head), serde_json::Value::Object(body)) = (out.as_object_mut(), body) {
        head.extend(body);
    }
    out["warnings"] = json!(scene::warnings(model));
    out
}

/// The one-screen summary printed after a run.
pub fn summary_text(report: &RunReport) -> String {
    let r = &report.result;
    let c = r.counters;
    let mut s = format!(
        "{}\n  variant {} with {} unknowns, {}\n",
        report.model.title, r.variant, r.unknowns, report.model.solver.integrator
    );
    match &r.outcome {
        Outcome::Completed => {
            s.push_str(&format!("  completed t = {} s", report.model.solver.t_end))
        }
        Outcome::Failed { time, failure } => {
            s.push_str(&format!("  FAILED at t = {time} s: {failure}"))
        }
        Outcome::Stopped { time } => s.push_str(&format!("  stopped at t = {time} s")),
        Outcome::Interrupted { time } => s.push_str(&format!("  interrupted at t = {time} s")),
    }
    s.push_str(&format!(
        " in {:.3} s wall time\n  {} steps ({} rejected), {} Newton iterations, {} factorizations\n",
        r.wall_time, c.steps, c.rejected_steps, c.newton_iterations, c.factorizations
    ));
    if let Some(smallest) = r.smallest_substep {
        s.push_str(&format!(
            "  {} fixed steps failed whole and were retried in substeps (smallest {smallest:e} s, {} substeps in all)\n",
            c.retried_steps, c.substeps
        ));
    }
    let e = r.extremes;
    s.push_str(&format!(
        "  max |tip v| = {:.6e} m, max |tip w| = {:.6e} m, tip u in [{:.6e}, {:.6e}] m\n  max |root moment| = {:.6e} N m, max root axial force = {:.6e} N\n",
        e.max_abs_tip_v, e.max_abs_tip_w, e.min_tip_u, e.max_tip_u, e.max_abs_root_bending_moment, e.max_root_axial_force
    ));
    for w in &r.warnings {
        s.push_str(&format!("  warning: {}\n", w.message));
    }
    s.push_str(&warnings_and_files(
        &report.model,
        &report.out_dir,
        &report.files,
    ));
    s
}

/// The end of a one-screen summary: the scene's warnings and the files
/// written.
pub(super) fn warnings_and_files(model: &ModelSpec, out_dir: &Path, files: &[PathBuf]) -> String {
    let mut s = String::new();
    if let Some(note) = model.reduction_note() {
        s.push_str(&format!("  note: {note}\n"));
    }
    for warning in scene::warnings(model) {
        s.push_str(&format!("  warning: {warning}\n"));
    }
    s.push_str(&format!("  wrote {}\n", out_dir.display()));
    for f in files {
        s.push_str(&format!(
            "    {}\n",
            f.file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
        ));
    }
    s
}
