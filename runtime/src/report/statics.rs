//! `flexbeam static`: the equilibrium of a scene under its loads, written
//! as `static.csv` (the load path), `static.json` (`tip` with the fields'
//! components, `tip_position`, `load_steps` with each factor's Newton
//! iterations, the equilibrium's record, the deformed axis and the solve's
//! counts), `static.png/.svg` (tip displacements against the load factor)
//! and `static_axis.png/.svg` (the deformed axis).

use super::run::{RunError, summary_json, warnings_and_files};
use crate::equilibrium::{StaticOutcome, StaticPoint, StaticResult, solve_static};
use crate::model::ModelSpec;
use crate::output::{self, TimeSeriesWriter};
use crate::scene;
use serde_json::json;
use std::path::{Path, PathBuf};

/// File name of the load path inside an output folder.
pub const STATIC_PATH_FILE: &str = "static.csv";
/// File name of the static summary inside an output folder.
pub const STATIC_SUMMARY_FILE: &str = "static.json";

/// What a static solve produced.
#[derive(Debug)]
pub struct StaticReport {
    /// The validated model.
    pub model: ModelSpec,
    /// The solve's result.
    pub result: StaticResult,
    /// Output folder.
    pub out_dir: PathBuf,
    /// The files written.
    pub files: Vec<PathBuf>,
}

/// Solves the static equilibrium of a scene file with `--set` overrides
/// along `steps` equal load increments into `out_dir`.
///
/// # Errors
/// If the scene is invalid, the model cannot be set up or output fails. A
/// solve that fails on the way is not an error: the path so far and the
/// reason are written.
pub fn run_static(
    scene_path: &Path,
    overrides: &[(&str, &str)],
    out_dir: &Path,
    steps: usize,
) -> Result<StaticReport, RunError> {
    // Every field the scene names, a planar reduction undone (as
    // `solve_static` does): the equilibrium's w and twist are written too.
    let model = scene::load(scene_path, overrides)?.unreduced();
    output::remove_known_files(out_dir)?;
    let csv = out_dir.join(STATIC_PATH_FILE);
    let mut writer = TimeSeriesWriter::create_at(&csv, &StaticPoint::COLUMNS)?;
    let mut write_error = None;
    let result = solve_static(&model, steps, &mut |p| {
        if write_error.is_none() {
            write_error = writer.write_row(&p.values()).err();
        }
    })?;
    if let Some(e) = write_error {
        return Err(e.into());
    }
    writer.finish()?;
    let summary = summary_json(
        &model,
        scene_path,
        overrides,
        &result.variant,
        result.unknowns,
        json!({
        "tip_load": { "force": model.tip_load.force, "moment": model.tip_load.moment },
        "outcome": result.outcome,
        "tip": result.equilibrium.map(|e| {
            // The joint components of the fields the variant carries.
            let mut tip = serde_json::Map::new();
            for (k, name) in ["u", "v", "w"].iter().enumerate() {
                if k == 0 || model.fields.lateral().iter().any(|f| f.name() == *name) {
                    tip.insert((*name).to_owned(), json!(e.tip[k]));
                }
            }
            if model.fields.is_spatial() {
                tip.insert("phi".to_owned(), json!(e.tip_phi));
            }
            tip
        }),
        "tip_position": result.equilibrium.map(|e| e.tip_position),
        "load_steps": result
            .path
            .iter()
            .map(|p| json!({ "factor": p.load_factor, "iterations": p.iterations }))
            .collect::<Vec<_>>(),
        "equilibrium": result.equilibrium,
        "axis": result.axis,
        "newton_iterations": result.counters.newton_iterations,
        "factorizations": result.counters.factorizations,
        "wall_time_s": result.wall_time,
        }),
    );
    let json_path = out_dir.join(STATIC_SUMMARY_FILE);
    output::write_json_atomic(&json_path, &summary)?;
    let series: Vec<(String, Vec<(f64, f64)>)> = ["u", "v", "w"]
        .iter()
        .enumerate()
        .filter(|(k, _)| result.path.iter().any(|p| p.tip[*k] != 0.0))
        .map(|(k, name)| {
            let points = std::iter::once((0.0, 0.0))
                .chain(result.path.iter().map(|p| (p.load_factor, p.tip[k])))
                .collect();
            (format!("tip {name}"), points)
        })
        .collect();
    let mut files = vec![csv, json_path];
    if !series.is_empty() {
        let plots = output::plot_xy(
            &out_dir.join("static"),
            &format!("{}: static load path", model.title),
            "load factor",
            "tip displacement [m]",
            &series,
            false,
            false,
        )?;
        files.extend([plots.png, plots.svg]);
    }
    // The deformed axis in the plane of the fields (x against the lateral
    // component; both lateral components for the spatial fields), the
    // undeformed one beside it.
    let lateral: Vec<usize> = model
        .fields
        .lateral()
        .iter()
        .map(|f| f.component().unwrap_or(1))
        .collect();
    let length: f64 = model
        .segments
        .iter()
        .map(|s| s.length.sample(0.0).value)
        .sum();
    let mut curves = vec![("undeformed".to_owned(), vec![(0.0, 0.0), (length, 0.0)])];
    for &c in &lateral {
        let name = if lateral.len() == 1 {
            "deformed".to_owned()
        } else {
            format!("deformed, {}", ["x", "y", "z"][c])
        };
        curves.push((name, result.axis.iter().map(|p| (p[0], p[c])).collect()));
    }
    let vertical = if lateral.len() == 1 {
        format!("{} [m]", ["x", "y", "z"][lateral[0]])
    } else {
        "y, z [m]".to_owned()
    };
    let axis_plot = output::plot_xy(
        &out_dir.join("static_axis"),
        &format!("{}: deformed axis", model.title),
        "x [m]",
        &vertical,
        &curves,
        false,
        false,
    )?;
    files.extend([axis_plot.png, axis_plot.svg]);
    Ok(StaticReport {
        model,
        result,
        out_dir: out_dir.to_path_buf(),
        files,
    })
}

/// The one-screen summary printed after a static solve.
pub fn static_text(report: &StaticReport) -> String {
    let r = &report.result;
    let mut s = format!(
        "{}\n  variant {} with {} unknowns, static equilibrium in {} load step{}\n",
        report.model.title,
        r.variant,
        r.unknowns,
        r.path.len().max(1),
        if r.path.len() == 1 { "" } else { "s" }
    );
    match (&r.outcome, &r.equilibrium) {
        (StaticOutcome::Converged, Some(e)) => s.push_str(&format!(
            "  converged: tip u = {:.9e} m, v = {:.9e} m, w = {:.9e} m\n  root axial force = {:.6e} N, root moment = {:.6e} N m, strain energy = {:.6e} J\n",
            e.tip[0], e.tip[1], e.tip[2], e.root_axial_force, e.root_bending_moment, e.strain_energy
        )),
        (StaticOutcome::Failed { load_factor, target, reason }, _) => s.push_str(&format!(
            "  FAILED: no equilibrium found at load factor {target} (last equilibrium at {load_factor}): {reason}\n"
        )),
        (StaticOutcome::Converged, None) => {}
    }
    s.push_str(&format!(
        "  {} Newton iterations, {} factorizations, {:.3} s wall time\n",
        r.counters.newton_iterations, r.counters.factorizations, r.wall_time
    ));
    s.push_str(&warnings_and_files(
        &report.model,
        &report.out_dir,
        &report.files,
    ));
    s
}
