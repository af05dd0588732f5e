//! The study's results: the rows, the CSV and JSON files, and the tables
//! printed at the end. Runs nothing.

use super::cases::{
    CUBIC_AXIAL_ELEMENTS, Case, EVERY, FIXED_DT, Integrator, PLAIN_ELEMENTS, T_END,
};
use super::pareto;
use super::run::{Reference, Run, RunOutcome};
use flexbeam::output::{format_number, write_json_atomic};
use flexbeam_generated::ElementKind;
use serde_json::json;
use std::path::Path;

/// One row of the results.
pub(super) struct Row {
    pub(super) case: Case,
    pub(super) run: Run,
    /// Largest |tip_v − tip_v_ref|, m (completed runs only).
    pub(super) error: Option<f64>,
    /// The same over the records before a failure, m.
    pub(super) partial_error: Option<f64>,
}

impl Row {
    pub(super) fn relative_error(&self, reference: &Reference) -> Option<f64> {
        self.error.map(|e| e / reference.max_abs_tip_v)
    }

    pub(super) fn outcome(&self) -> String {
        match (&self.run.outcome, self.partial_error) {
            (RunOutcome::Failed { .. } | RunOutcome::OverBudget { .. }, Some(e)) => {
                format!("{} (error until then {e:.3e} m)", self.run.outcome)
            }
            (outcome, _) => outcome.to_string(),
        }
    }

    pub(super) fn completed(&self) -> bool {
        self.run.outcome == RunOutcome::Completed
    }
}

pub(super) fn optional(x: Option<f64>) -> String {
    x.filter(|v| v.is_finite())
        .map_or_else(String::new, format_number)
}

pub(super) fn optional_count(x: Option<u64>) -> String {
    x.map_or_else(String::new, |v| v.to_string())
}

pub(super) fn write_csv(path: &Path, rows: &[Row], reference: &Reference) -> Result<(), String> {
    let fail = |e: csv::Error| format!("{}: {e}", path.display());
    let mut w = csv::Writer::from_path(path).map_err(fail)?;
    w.write_record([
        "integrator",
        "element",
        "elements",
        "dt_or_tol",
        "wall_time_s",
        "steps",
        "rejected",
        "newton_iterations",
        "max_abs_error",
        "relative_error",
        "pareto",
        "outcome",
    ])
    .map_err(fail)?;
    let front = pareto::front(&points(rows, reference));
    for (r, on) in rows.iter().zip(front) {
        let c = r.run.counters;
        w.write_record([
            r.case.integrator.name().to_owned(),
            r.case.element.name().to_owned(),
            r.case.elements.to_string(),
            format_number(r.case.parameter),
            optional(Some(r.run.wall_time)),
            optional_count(c.map(|c| c.steps)),
            optional_count(c.map(|c| c.rejected_steps)),
            optional_count(c.map(|c| c.newton_iterations)),
            optional(r.error),
            optional(r.relative_error(reference)),
            on.to_string(),
            r.outcome(),
        ])
        .map_err(fail)?;
    }
    w.flush().map_err(|e| format!("{}: {e}", path.display()))
}

pub(super) fn write_report(
    out: &Path,
    quick: bool,
    budget: f64,
    rows: &[Row],
    reference: &Reference,
) -> Result<(), String> {
    let (check_dt, check_difference, check_error) = reference.dt_check;
    let report = json!({
        "scene": "scenes/kane-spin-up.toml",
        "mode": if quick { "quick" } else { "full" },
        "wall_time_budget_s": budget,
        "output_every_s": EVERY,
        "reference": {
            "element": "cubic-axial",
            "elements": reference.elements,
            "integrator": "generalized-alpha",
            "rho_inf": 0.9,
            "dt": reference.dt,
            "steps": reference.steps,
            "wall_time_s": reference.wall_time,
            "max_abs_tip_v": reference.max_abs_tip_v,
            "dt_check": {
                "dt": check_dt,
                "max_abs_difference": check_difference,
                "estimated_error": check_error,
            },
            "mesh_check": reference.mesh_check.map(|(n, d)| json!({
                "elements": n,
                "max_abs_difference": d,
            })),
        },
        "runs": rows.iter().map(|r| json!({
            "integrator": r.case.integrator.name(),
            "element": r.case.element.name(),
            "elements": r.case.elements,
            "dt_or_tol": r.case.parameter,
            "wall_time_s": r.run.wall_time.is_finite().then_some(r.run.wall_time),
            "counters": r.run.counters,
            "max_abs_error": r.error,
            "relative_error": r.relative_error(reference),
            "outcome": r.outcome(),
        })).collect::<Vec<_>>(),
    });
    let path = out.join("work-precision.json");
    write_json_atomic(&path, &report).map_err(|e| e.to_string())
}

/// `(wall time, relative error)` of every row (NaN where there is none),
/// the points of the Pareto front.
pub(super) fn points(rows: &[Row], reference: &Reference) -> Vec<(f64, f64)> {
    rows.iter()
        .map(|r| {
            (
                r.run.wall_time,
                r.relative_error(reference).unwrap_or(f64::NAN),
            )
        })
        .collect()
}

/// The Pareto front of the spin-up, cheapest first.
pub(super) fn print_front(rows: &[Row], reference: &Reference) {
    let points = points(rows, reference);
    let front = pareto::front(&points);
    let mut on: Vec<usize> = (0..rows.len()).filter(|&i| front[i]).collect();
    on.sort_by(|&a, &b| points[a].0.total_cmp(&points[b].0));
    println!();
    let describe = |i: usize| format!("{} ({:.3} s)", rows[i].case.describe(), points[i].0);
    pareto::print_cheapest(&points, &pareto::TARGETS, &describe);
    println!("Pareto front of the spin-up (cheapest first; relative error):");
    for i in on {
        println!(
            "  {:<44} {:>8.3} s  {:.3e}",
            rows[i].case.describe(),
            points[i].0,
            points[i].1
        );
    }
}

pub(super) fn print_table(rows: &[Row], reference: &Reference) {
    let front = pareto::front(&points(rows, reference));
    println!(
        "{:<26} {:<11} {:>3} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>10} {:>9} {:>5}  outcome",
        "integrator",
        "element",
        "n",
        "dt/tol",
        "wall [s]",
        "steps",
        "rejected",
        "newton",
        "µs/step",
        "error [m]",
        "rel.error",
        "front",
    );
    let count = |x: Option<u64>| x.map_or_else(|| "-".into(), |v| v.to_string());
    let sci = |x: Option<f64>| x.map_or_else(|| "-".into(), |v| format!("{v:.3e}"));
    for (r, on) in rows.iter().zip(front) {
        let c = r.run.counters;
        let per_step = c
            .filter(|c| c.steps > 0)
            .map(|c| 1e6 * r.run.wall_time / c.steps as f64);
        let outcome = match r.run.outcome {
            RunOutcome::Completed => "completed".to_owned(),
            _ => r.outcome(),
        };
        println!(
            "{:<26} {:<11} {:>3} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>10} {:>9} {:>5}  {outcome}",
            r.case.integrator.name(),
            r.case.element.name(),
            r.case.elements,
            format!("{:e}", r.case.parameter),
            if r.run.wall_time.is_finite() {
                format!("{:.2}", r.run.wall_time)
            } else {
                "-".into()
            },
            count(c.map(|c| c.steps)),
            count(c.map(|c| c.rejected_steps)),
            count(c.map(|c| c.newton_iterations)),
            per_step.map_or_else(|| "-".into(), |v| format!("{v:.1}")),
            sci(r.error),
            sci(r.relative_error(reference)),
            if on { "*" } else { "" },
        );
    }
}

/// Wall time per accepted step and per attempted step, s, over the
/// completed runs of one family and mesh.
pub(super) fn time_per_step(
    rows: &[Row],
    integrator: Integrator,
    element: ElementKind,
    n: usize,
) -> Option<(f64, f64)> {
    let (mut wall, mut steps, mut attempts) = (0.0, 0u64, 0u64);
    for r in rows.iter().filter(|r| {
        r.completed()
            && r.case.integrator == integrator
            && r.case.element == element
            && r.case.elements == n
    }) {
        let c = r.run.counters?;
        wall += r.run.wall_time;
        steps += c.steps;
        attempts += c.steps + c.rejected_steps;
    }
    (steps > 0).then(|| (wall / steps as f64, wall / attempts as f64))
}

pub(super) fn print_ratios(rows: &[Row]) {
    let meshes = CUBIC_AXIAL_ELEMENTS
        .map(|n| (ElementKind::CubicAxial, n))
        .into_iter()
        .chain(PLAIN_ELEMENTS.map(|n| (ElementKind::Plain, n)));
    println!("\nwall time per accepted step (completed runs), µs; rk45 also per attempted step:");
    println!(
        "  {:<16} {:>12} {:>15} {:>8} {:>10} {:>19}",
        "mesh", "gen-α fixed", "gen-α adaptive", "rk45", "(attempt)", "rk45 / gen-α fixed"
    );
    for (element, n) in meshes.clone() {
        let fixed = time_per_step(rows, Integrator::AlphaFixed, element, n);
        let adaptive = time_per_step(rows, Integrator::AlphaAdaptive, element, n);
        let rk = time_per_step(rows, Integrator::Rk45, element, n);
        let us = |x: Option<f64>| x.map_or_else(|| "-".into(), |v| format!("{:.2}", v * 1e6));
        println!(
            "  {:<16} {:>12} {:>15} {:>8} {:>10} {:>19}",
            format!("{} ×{n}", element.name()),
            us(fixed.map(|t| t.0)),
            us(adaptive.map(|t| t.0)),
            us(rk.map(|t| t.0)),
            us(rk.map(|t| t.1)),
            match (fixed, rk) {
                (Some(f), Some(r)) => format!("{:.1}", r.0 / f.0),
                _ => "-".into(),
            }
        );
    }

    println!(
        "\nspeed, simulated seconds per wall-clock second (to where the run ended, so also for runs over the budget):"
    );
    println!(
        "  {:<16} {:>18} {:>22} {:>14} {:>20}",
        "mesh", "gen-α fixed 2e-3", "gen-α adaptive 1e-3", "rk45 1e-4", "gen-α fixed / rk45"
    );
    for (element, n) in meshes.clone() {
        let speed = |integrator, parameter| {
            rows.iter()
                .find(|r| {
                    r.case.integrator == integrator
                        && r.case.element == element
                        && r.case.elements == n
                        && r.case.parameter == parameter
                        && !matches!(r.run.outcome, RunOutcome::Skipped { .. })
                })
                .and_then(|r| Some(r.run.records.last()?.0 / r.run.wall_time))
        };
        let fixed = speed(Integrator::AlphaFixed, 2e-3);
        let adaptive = speed(Integrator::AlphaAdaptive, 1e-3);
        let rk = speed(Integrator::Rk45, 1e-4);
        let show = |x: Option<f64>| x.map_or_else(|| "-".into(), |v| format!("{v:.1}"));
        println!(
            "  {:<16} {:>18} {:>22} {:>14} {:>20}",
            format!("{} ×{n}", element.name()),
            show(fixed),
            show(adaptive),
            show(rk),
            match (fixed, rk) {
                (Some(f), Some(r)) => format!("{:.0}", f / r),
                _ => "-".into(),
            }
        );
    }

    println!("\nfixed steps are uniform (records at output times are interpolated), steps taken:");
    for dt in FIXED_DT {
        let steps = rows
            .iter()
            .filter(|r| r.completed() && r.case.integrator == Integrator::AlphaFixed)
            .filter(|r| r.case.parameter == dt)
            .find_map(|r| r.run.counters)
            .map(|c| c.steps);
        if let Some(steps) = steps {
            println!(
                "  dt = {dt:e} s: {steps} steps (t_end / dt = {:.0})",
                T_END / dt
            );
        }
    }

    println!("\nNewton iterations per step, generalized-α fixed step (all meshes):");
    for dt in FIXED_DT {
        let (its, steps) = rows
            .iter()
            .filter(|r| {
                r.completed()
                    && r.case.integrator == Integrator::AlphaFixed
                    && r.case.parameter == dt
            })
            .filter_map(|r| r.run.counters)
            .fold((0, 0), |(i, s), c| (i + c.newton_iterations, s + c.steps));
        if steps > 0 {
            println!("  dt = {dt:e} s: {:.2}", its as f64 / steps as f64);
        }
    }

    println!(
        "\nmembrane locking: error of the plain element / the cubic-axial element, same mesh and step:"
    );
    for n in CUBIC_AXIAL_ELEMENTS
        .iter()
        .filter(|n| PLAIN_ELEMENTS.contains(n))
    {
        for dt in FIXED_DT {
            let error = |element| {
                rows.iter()
                    .find(|r| {
                        r.case.integrator == Integrator::AlphaFixed
                            && r.case.element == element
                            && r.case.elements == *n
                            && r.case.parameter == dt
                    })
                    .and_then(|r| r.error)
            };
            if let (Some(p), Some(c)) = (error(ElementKind::Plain), error(ElementKind::CubicAxial))
            {
                println!("  ×{n}, dt = {dt:e} s: {p:.3e} / {c:.3e} = {:.1}", p / c);
            }
        }
    }

    println!(
        "\ncheapest completed run within 10 % of the smallest error on its mesh, per integrator:"
    );
    for (element, n) in meshes {
        let on_mesh: Vec<&Row> = rows
            .iter()
            .filter(|r| r.case.element == element && r.case.elements == n && r.error.is_some())
            .collect();
        let Some(floor) = on_mesh
            .iter()
            .filter_map(|r| r.error)
            .min_by(f64::total_cmp)
        else {
            continue;
        };
        let mut line = format!(
            "  {:<16} floor {floor:.3e} m:",
            format!("{} ×{n}", element.name())
        );
        let mut fixed_time = None;
        for integrator in Integrator::ALL {
            let best = on_mesh
                .iter()
                .filter(|r| {
                    r.case.integrator == integrator && r.error.is_some_and(|e| e <= 1.1 * floor)
                })
                .min_by(|a, b| a.run.wall_time.total_cmp(&b.run.wall_time));
            match best {
                Some(r) => {
                    if integrator == Integrator::AlphaFixed {
                        fixed_time = Some(r.run.wall_time);
                    }
                    let vs = match fixed_time {
                        Some(f) if integrator != Integrator::AlphaFixed => {
                            format!(", {:.1}× gen-α fixed", r.run.wall_time / f)
                        }
                        _ => String::new(),
                    };
                    line.push_str(&format!(
                        "  {} {}={:e} {:.2} s{vs};",
                        integrator.label(),
                        integrator.parameter(),
                        r.case.parameter,
                        r.run.wall_time
                    ));
                }
                None => line.push_str(&format!("  {} none;", integrator.label())),
            }
        }
        println!("{}", line.trim_end_matches(';'));
    }
}
