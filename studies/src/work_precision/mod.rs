//! The work-precision study of the Kane spin-up: how much error each
//! integrator and element mesh buys per second of wall time.
//!
//! The beam of `scenes/kane-spin-up.toml` (L = 10 m, spun up to Ωs = 4 rad/s
//! in Ts = 15 s, held to t_end = 30 s, x-y fields, order 4) runs once as a
//! reference (cubic-axial, generalized-α at a fixed step: 128 elements and
//! dt = 1.25e-4 s, with `--quick` 64 elements and dt = 2.5e-4 s; checked
//! against a run at another step), then
//! once per integrator setting and mesh. The error of a run is the largest
//! |tip_v − tip_v_ref| over the output times (every 0.01 s: every run
//! records at the same times, so records align by index; the times are
//! checked). A run that fails, or exceeds the wall-time budget, is reported
//! with its outcome, never left out.
//!
//! Every run goes through [`flexbeam::simulate::simulate`], which is not
//! generic: it is compiled in the (optimized) runtime crate, so the study
//! runs at full speed although the studies crate is built unoptimized.
//!
//! [`mod@cases`] lists the runs, [`mod@run`] runs them and the reference,
//! [`mod@report`] writes and prints the results, [`mod@plot`] draws them.
//! [`mod@problems`] adds a telescopic deployment and a free vibration of
//! the third mode (phase error over 100 periods), each in a folder of its
//! own; [`mod@pareto`] finds the Pareto front every table marks.

mod cases;
mod pareto;
mod plot;
mod problems;
mod report;
mod run;

use cases::cases;
use report::{Row, print_front, print_ratios, print_table, write_csv, write_report};
use run::{Run, RunOutcome, deviation, reference, run};
use std::path::Path;
use std::time::Instant;

/// The problems of the study, by name: `spin-up` (this module's own),
/// `telescopic`, `free-vibration` and `spin-up-gravity`
/// ([`mod@problems`]).
pub const PROBLEMS: [&str; 4] = ["spin-up", "telescopic", "free-vibration", "spin-up-gravity"];

/// Runs the problems named in `which` (all when empty) and writes their
/// files to `out` (the spin-up's at its top, the others' in a folder each).
pub fn study(root: &Path, quick: bool, out: &Path, which: &[String]) -> Result<(), String> {
    if let Some(bad) = which.iter().find(|w| !PROBLEMS.contains(&w.as_str())) {
        return Err(format!(
            "--problem {bad}: not a problem of the study; the problems are {}",
            PROBLEMS.join(", ")
        ));
    }
    let wanted = |name: &str| which.is_empty() || which.iter().any(|w| w == name);
    let budget = if quick { 4.0 } else { 40.0 };
    if wanted("spin-up") {
        spin_up(root, quick, out)?;
    }
    for problem in problems::Problem::ALL {
        if wanted(problem.name()) && !crate::signals::interrupted() {
            // The further problems' budget is half the spin-up's: their
            // dearest families (rk45) only need to show where they stand.
            problems::study(problem, root, quick, budget / 2.0, out)?;
        }
    }
    Ok(())
}

/// The spin-up study, written to `out`.
fn spin_up(root: &Path, quick: bool, out: &Path) -> Result<(), String> {
    let scene_file = root.join("scenes").join("kane-spin-up.toml");
    let budget = if quick { 4.0 } else { 40.0 };
    let start = Instant::now();
    eprintln!(
        "work-precision study of the Kane spin-up ({} mode), wall-time budget {budget} s per run",
        if quick { "quick" } else { "full" }
    );
    eprintln!("reference and its checks ...");
    let reference = reference(&scene_file, quick)?;
    let (check_dt, check_difference, check_error) = reference.dt_check;
    eprintln!(
        "reference: cubic-axial ×{} dt = {:e} s: {:.2} s, max|tip_v| = {:.6} m",
        reference.elements, reference.dt, reference.wall_time, reference.max_abs_tip_v
    );

    let mut rows: Vec<Row> = Vec::new();
    for case in cases(quick) {
        let over = rows.iter().find(|r| {
            matches!(r.run.outcome, RunOutcome::OverBudget { .. })
                && case.at_least_as_costly_as(&r.case)
        });
        let run = match over {
            _ if crate::signals::interrupted() => Run::skipped("the study was interrupted".into()),
            Some(r) => Run::skipped(format!("{} already exceeded the budget", r.case.describe())),
            None => run(&case.model(&scene_file)?, Some(budget))?,
        };
        let deviation = if run.records.is_empty() {
            None
        } else {
            Some(
                deviation(&run.records, &reference.records)
                    .map_err(|e| format!("{}: {e}", case.describe()))?,
            )
        };
        let completed = run.outcome == RunOutcome::Completed;
        if completed && run.records.len() != reference.records.len() {
            return Err(format!(
                "{}: {} records, the reference has {}",
                case.describe(),
                run.records.len(),
                reference.records.len()
            ));
        }
        let row = Row {
            case,
            error: deviation.filter(|_| completed),
            partial_error: deviation.filter(|_| !completed),
            run,
        };
        eprintln!(
            "  {:<40} {:>8.2} s  {}",
            case.describe(),
            row.run.wall_time,
            row.outcome()
        );
        rows.push(row);
    }

    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    write_csv(&out.join("work-precision.csv"), &rows, &reference)?;
    write_report(out, quick, budget, &rows, &reference)?;
    plot::plot(out, &rows, &reference)?;

    print_table(&rows, &reference);
    println!();
    println!(
        "reference: cubic-axial ×{}, generalized-α ρ∞ = 0.9, dt = {:e} s: {} steps in {:.1} s; max|tip_v_ref| = {:.6} m",
        reference.elements,
        reference.dt,
        reference.steps,
        reference.wall_time,
        reference.max_abs_tip_v
    );
    println!(
        "  dt check: at dt = {check_dt:e} s tip_v differs by at most {check_difference:.2e} m; estimated error of the reference {check_error:.2e} m ({:.1e} relative)",
        check_error / reference.max_abs_tip_v
    );
    if let Some((n, d)) = reference.mesh_check {
        println!(
            "  mesh check: with {n} elements tip_v differs by at most {d:.2e} m ({:.1e} relative)",
            d / reference.max_abs_tip_v
        );
    }
    if let Some(best) = rows.iter().filter_map(|r| r.error).min_by(f64::total_cmp) {
        println!(
            "  smallest error in the study {best:.2e} m: {:.0}× the reference's estimated error",
            best / check_error
        );
    }
    print_ratios(&rows);
    print_front(&rows, &reference);
    println!(
        "\nwrote {}/work-precision.{{csv,json,png,svg}} and convergence.{{png,svg}} in {:.0} s",
        out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
