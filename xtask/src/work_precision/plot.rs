//! The study's plots: work-precision and convergence in the mesh.

use super::cases::{CUBIC_AXIAL_ELEMENTS, Integrator, PLAIN_ELEMENTS};
use super::pareto;
use super::report::{Row, points};
use super::run::Reference;
use flexbeam::output::plot_xy;
use flexbeam_generated::ElementKind;
use std::path::Path;

pub(super) fn plot(out: &Path, rows: &[Row], reference: &Reference) -> Result<(), String> {
    // Work-precision: one curve per integrator and mesh, completed runs
    // only. The palette has ten colours; the cubic-axial curves come
    // first, so a colour used twice marks a plain curve, orders of
    // magnitude higher.
    let mut series: Vec<(String, Vec<(f64, f64)>)> = vec![(
        "Pareto front".to_owned(),
        pareto::front_curve(&points(rows, reference)),
    )];
    for (element, counts) in [
        (ElementKind::CubicAxial, CUBIC_AXIAL_ELEMENTS),
        (ElementKind::Plain, PLAIN_ELEMENTS),
    ] {
        for integrator in Integrator::ALL {
            for n in counts {
                let points: Vec<(f64, f64)> = rows
                    .iter()
                    .filter(|r| {
                        r.case.integrator == integrator
                            && r.case.element == element
                            && r.case.elements == n
                    })
                    .filter_map(|r| Some((r.run.wall_time, r.relative_error(reference)?)))
                    .collect();
                if !points.is_empty() {
                    series.push((
                        format!("{}, {} ×{n}", integrator.label(), element.name()),
                        points,
                    ));
                }
            }
        }
    }
    plot_xy(
        &out.join("work-precision"),
        "Kane spin-up (4 rad/s, order 4): work-precision",
        "wall time [s]",
        "max |tip_v − tip_v_ref| / max |tip_v_ref|",
        &series,
        true,
        true,
    )
    .map_err(|e| e.to_string())?;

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
