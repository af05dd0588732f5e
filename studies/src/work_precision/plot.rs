//! The study's plots: work-precision and convergence in the mesh.

use super::cases::Integrator;
use super::pareto;
use super::report::Row;
use super::run::Reference;
use flexbeam::output::plot_xy;
use flexbeam_generated::ElementKind;
use std::path::Path;

pub(super) fn plot(out: &Path, rows: &[Row], reference: &Reference) -> Result<(), String> {
    // Work-precision: the front of all runs and each integrator's own
    // front (one colour each), the cubic-axial runs in one plot and the
    // plain ones, orders of magnitude less accurate, in another.
    for (element, stem, title) in [
        (
            ElementKind::CubicAxial,
            "work-precision",
            "Kane spin-up (4 rad/s, order 4), cubic-axial element: work-precision",
        ),
        (
            ElementKind::Plain,
            "work-precision-plain",
            "Kane spin-up (4 rad/s, order 4), plain element: work-precision",
        ),
    ] {
        let runs: Vec<(Integrator, (f64, f64))> = rows
            .iter()
            .filter(|r| r.case.element == element)
            .map(|r| {
                let error = r.relative_error(reference).unwrap_or(f64::NAN);
                (r.case.integrator, (r.run.wall_time, error))
            })
            .collect();
        plot_xy(
            &out.join(stem),
            title,
            "wall time [s]",
            "max |tip_v − tip_v_ref| / max |tip_v_ref|",
            &pareto::plot_curves(&runs),
            true,
            true,
        )
        .map_err(|e| e.to_string())?;
    }

    // Convergence in the mesh at the smallest fixed step of the study.
    let dt = rows
        .iter()
        .filter(|r| r.case.integrator == Integrator::AlphaFixed)
        .map(|r| r.case.parameter)
        .fold(f64::INFINITY, f64::min);
    let series: Vec<(String, Vec<(f64, f64)>)> = [ElementKind::CubicAxial, ElementKind::Plain]
        .into_iter()
        .map(|element| {
            let points = rows
                .iter()
                .filter(|r| {
                    r.case.integrator == Integrator::AlphaFixed
                        && r.case.element == element
                        && r.case.parameter == dt
                })
                .filter_map(|r| Some((r.case.elements as f64, r.relative_error(reference)?)))
                .collect();
            (format!("{} element", element.name()), points)
        })
        .collect();
    plot_xy(
        &out.join("convergence"),
        &format!("Kane spin-up: error against elements, generalized-α dt = {dt:e} s"),
        "elements",
        "max |tip_v − tip_v_ref| / max |tip_v_ref|",
        &series,
        true,
        true,
    )
    .map_err(|e| e.to_string())?;
    Ok(())
}
