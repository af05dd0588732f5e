//! Models side by side, as `flexbeam compare` does it: one run per model
//! order and measure family, each in its own folder, and the tip deflections
//! of all of them in one figure.

use super::run::{RunError, RunOptions, RunReport, run_scene_with};
use crate::model::ModelSpec;
use crate::output;
use crate::simulate::Outcome;
use flexbeam_generated::Kinematics;
use std::path::{Path, PathBuf};

/// One model of a comparison: a measure family and a model order of it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Choice {
    /// Strain measures.
    pub kinematics: Kinematics,
    /// Model order N, one of `kinematics.orders()`.
    pub order: u8,
}

/// A comparison that asks for a model that is not generated.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "--orders {order}: the {kinematics} measures have no order {order}; their orders are {}",
    listed(kinematics.orders())
)]
pub struct ChoiceError {
    /// The family asked for.
    pub kinematics: Kinematics,
    /// The order asked for.
    pub order: u8,
}

fn listed(orders: &[u8]) -> String {
    orders
        .iter()
        .map(u8::to_string)
        .collect::<Vec<_>>()
        .join(", ")
}

/// The models a comparison runs, checked before anything runs: every
/// family of `kinematics` (the scene's family when `None`) at every order
/// of `orders` (when `None`: every order of the family when one family is
/// compared, each family's whole energy when several are).
///
/// # Errors
/// When an order is not one of a family's orders.
pub fn choices(
    model: &ModelSpec,
    kinematics: Option<&[Kinematics]>,
    orders: Option<&[u8]>,
) -> Result<Vec<Choice>, ChoiceError> {
    let families = kinematics.unwrap_or(std::slice::from_ref(&model.kinematics));
    let mut out = Vec::new();
    for &family in families {
        let wanted: Vec<u8> = match orders {
            Some(orders) => orders.to_vec(),
            None if families.len() > 1 => vec![family.whole_energy_order()],
            None => family.orders().to_vec(),
        };
        for order in wanted {
            if !family.orders().contains(&order) {
                return Err(ChoiceError {
                    kinematics: family,
                    order,
                });
            }
            let choice = Choice {
                kinematics: family,
                order,
            };
            if !out.contains(&choice) {
                out.push(choice);
            }
        }
    }
    Ok(out)
}

/// The folder of one model in a comparison: `order-N/` when one family is
/// compared, `<family>-order-N/` when several are.
pub fn choice_dir(out_dir: &Path, choice: Choice, several_families: bool) -> PathBuf {
    if several_families {
        out_dir.join(format!("{}-order-{}", choice.kinematics, choice.order))
    } else {
        out_dir.join(format!("order-{}", choice.order))
    }
}

/// Runs a scene once per model of `choices` (see [`choices`]) into its
/// folder ([`choice_dir`]) and draws the tip deflections of all of them in
/// one figure, `out_dir/orders.png/.svg`: the linear and nonlinear
/// responses, or the measure families, side by side. Returns the reports.
///
/// # Errors
/// As [`run_scene`](super::run::run_scene), or if the combined plot cannot be written.
pub fn compare_models(
    scene_path: &Path,
    overrides: &[(&str, &str)],
    choices: &[Choice],
    out_dir: &Path,
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<RunReport>, RunError> {
    compare_models_until(scene_path, overrides, choices, out_dir, progress, &|| false)
}

/// [`compare_models`], asking `interrupted` after every step attempt: a
/// yes stops the model running at its next step boundary (its files are
/// written as for any other end, its summary with `"status":
/// "interrupted"`), the models after it are not run, and the combined
/// figure shows what was computed. The reports end with the interrupted
/// one.
///
/// # Errors
/// As [`compare_models`].
pub fn compare_models_until(
    scene_path: &Path,
    overrides: &[(&str, &str)],
    choices: &[Choice],
    out_dir: &Path,
    progress: &mut dyn FnMut(f64),
    interrupted: &dyn Fn() -> bool,
) -> Result<Vec<RunReport>, RunError> {
    output::remove_known_files(out_dir)?;
    let several = choices
        .iter()
        .any(|c| c.kinematics != choices[0].kinematics);
    let mut reports = Vec::new();
    let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let mut title = String::new();
    for (k, &choice) in choices.iter().enumerate() {
        let order_text = choice.order.to_string();
        let kinematics_text = choice.kinematics.to_string();
        let mut with_choice = overrides.to_vec();
        with_choice.push(("model.kinematics", &kinematics_text));
        with_choice.push(("model.order", &order_text));
        let dir = choice_dir(out_dir, choice, several);
        let mut inner =
            |t: f64, t_end: f64| progress((k as f64 + t / t_end) / choices.len() as f64);
        let report = run_scene_with(
            scene_path,
            &with_choice,
            &dir,
            RunOptions {
                progress: &mut inner,
                interrupted,
                warned: &mut |_| {},
                command_line: std::env::args().collect(),
            },
        )?;
        let (columns, rows) = output::read_time_series(&dir.join(output::TIMESERIES_FILE))?;
        let col = |name: &str| {
            columns
                .iter()
                .position(|c| c == name)
                .expect("record column")
        };
        let lateral = format!("tip_{}", report.model.fields.lateral()[0]);
        let (t, v) = (col("t"), col(&lateral));
        // A diverging linear run is clipped to a window around the bounded ones.
        let points = rows.iter().map(|r| (r[t], r[v])).collect();
        let name = if several {
            format!("{} order {}", choice.kinematics, choice.order)
        } else {
            format!("order {}", choice.order)
        };
        let label = match &report.result.outcome {
            Outcome::Completed => name,
            Outcome::Failed { time, .. }
            | Outcome::Stopped { time }
            | Outcome::Interrupted { time } => {
                format!("{name} (stopped at {time:.2} s)")
            }
        };
        series.push((label, points));
        title = report.model.title.clone();
        let stop = matches!(report.result.outcome, Outcome::Interrupted { .. });
        reports.push(report);
        if stop {
            break;
        }
    }
    // Clip each series to ±3 × the largest bounded (completed) peak so a
    // diverging model does not flatten the others.
    let bounded = reports
        .iter()
        .zip(&series)
        .filter(|(r, _)| r.result.outcome == Outcome::Completed && r.model.order > 2)
        .map(|(_, s)| s.1.iter().map(|p| p.1.abs()).fold(0.0, f64::max))
        .fold(0.0, f64::max);
    if bounded > 0.0 {
        let limit = 3.0 * bounded;
        for s in &mut series {
            if let Some(k) = s.1.iter().position(|p| p.1.abs() > limit) {
                s.1.truncate(k);
                s.0.push_str(" (leaves the window)");
            }
        }
    }
    output::plot_xy(
        &out_dir.join("orders"),
        &format!(
            "{title}: {}",
            if several {
                "measures and orders"
            } else {
                "model orders"
            }
        ),
        "t [s]",
        "tip deflection [m]",
        &series,
        false,
        false,
    )?;
    Ok(reports)
}
