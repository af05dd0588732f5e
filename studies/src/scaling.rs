//! The scaling study: how the cost of a run grows with the mesh, with the
//! simulated time and with the number of segments.
//!
//! Every run is `scenes/kane-spin-up.toml` (small-strain measures at order
//! 6, cubic-axial, 8 elements unless the study varies them) with
//! generalized-α ρ∞ = 0.9 at dt = 2e-3 s (the scene ships Radau IIA at
//! h = 0.1 s; the study sets [`BASE`]) or Radau IIA at a fixed h = 0.05 s,
//! with overrides, through the
//! non-generic [`flexbeam::simulate::simulate`] (compiled optimized, see
//! the work-precision study). Each time is the fastest of `repeats` runs.
//!
//! - **Mesh**: 4 to 1024 elements. The cost of one step is the difference
//!   of two runs, to t = T and t = 3T (T = 0.1 s, 50 steps, for
//!   generalized-α; 0.5 s, 10 steps, for Radau), over their difference in
//!   steps: setup and records cancel. The whole run is the run to 3T,
//!   setup included. Both are printed per element.
//! - **Simulated time**: 8 elements to t_end = 1, 2, 4, 8, 16, 30 s:
//!   wall time per simulated second and per step (the spin-up's rising
//!   spin changes the Newton iterations a step takes, so these are
//!   printed too).
//! - **Segments**: 48 elements in 1, 2, 3, 4, 6, 8, 12, 16 equal fixed
//!   segments of the same section (the same beam): cost per step.

use flexbeam::model::{ModelSpec, SegmentSpec};
use flexbeam::motion::MotionProfile;
use flexbeam::scene;
use flexbeam::simulate::{Outcome, RunOptions, RunResult, simulate};
use std::ops::ControlFlow;
use std::path::Path;

/// Scene overrides, `(key, value)`.
type Overrides = &'static [(&'static str, &'static str)];

/// The integrators of the mesh study: name, overrides, the short end time.
const INTEGRATORS: [(&str, Overrides, f64); 2] = [
    (
        "generalized-alpha dt=2e-3",
        &[
            ("solver.integrator", "generalized-alpha"),
            ("solver.adaptive", "false"),
            ("solver.dt", "2e-3"),
        ],
        0.1,
    ),
    (
        "radau5 h=0.05",
        &[
            ("solver.integrator", "radau5"),
            ("solver.adaptive", "false"),
            ("solver.dt", "0.05"),
        ],
        0.5,
    ),
];

/// The settings every run starts from, before its own overrides.
const BASE: Overrides = &[
    ("solver.integrator", "generalized-alpha"),
    ("solver.rho_inf", "0.9"),
    ("solver.dt", "2e-3"),
    ("segment.0.elements", "8"),
];

fn model(root: &Path, overrides: &[(&str, String)]) -> Result<ModelSpec, String> {
    let overrides: Vec<(&str, &str)> = BASE
        .iter()
        .copied()
        .chain(overrides.iter().map(|(k, v)| (*k, v.as_str())))
        .collect();
    scene::load(&root.join("scenes").join("kane-spin-up.toml"), &overrides)
        .map_err(|e| e.to_string())
}

/// The fastest of `repeats` runs of `model`; a run that does not complete
/// is an error.
fn fastest(model: &ModelSpec, repeats: usize) -> Result<RunResult, String> {
    let mut best: Option<RunResult> = None;
    for _ in 0..repeats {
        let options = RunOptions::default().interrupted(&crate::signals::interrupted);
        let r = simulate(model, options, &mut |_| ControlFlow::Continue(()))
            .map_err(|e| e.to_string())?;
        if let Outcome::Interrupted { time } = r.outcome {
            return Err(format!(
                "{}: interrupted at t = {time} s; the tables above are complete",
                model.title
            ));
        }
        if r.outcome != Outcome::Completed {
            return Err(format!("{}: {:?}", model.title, r.outcome));
        }
        if best.as_ref().is_none_or(|b| r.wall_time < b.wall_time) {
            best = Some(r);
        }
    }
    best.ok_or_else(|| "no run".to_owned())
}

/// The median of `costs` (not empty).
fn median(costs: &mut [f64]) -> f64 {
    costs.sort_by(f64::total_cmp);
    let n = costs.len();
    if n % 2 == 1 {
        costs[n / 2]
    } else {
        0.5 * (costs[n / 2 - 1] + costs[n / 2])
    }
}

/// The text of runtime/src/report/costs.toml for the measured costs per
/// step and element, s (generalized-α, Radau IIA).
fn costs_toml(quick: bool, generalized_alpha: f64, radau5: f64) -> String {
    format!(
        "# Wall time per step and element, s, of each integrator of `flexbeam check\n\
         # --accuracy`: the median over 16 to 256 elements of the Kane spin-up\n\
         # (small-strain, order 6, cubic-axial; generalized-α at dt = 2e-3 s, Radau IIA\n\
         # at h = 0.05 s), one step's cost being the difference of two runs over their\n\
         # difference in steps. Written by `cargo studies scaling --calibrate`; edit it\n\
         # only through that command.\n\
         measured = \"cargo studies scaling{} --calibrate\"\n\
         generalized_alpha = {generalized_alpha:.2e}\n\
         radau5 = {radau5:.2e}\n",
        if quick { " --quick" } else { "" }
    )
}

/// Runs the study and prints its tables; with `calibrate`, writes the
/// costs per step and element to runtime/src/report/costs.toml.
pub fn scaling(root: &Path, quick: bool, calibrate: bool) -> Result<(), String> {
    let repeats = if quick { 1 } else { 3 };
    let meshes: &[usize] = if quick {
        &[4, 16, 64, 256]
    } else {
        &[4, 8, 16, 32, 64, 128, 256, 512, 1024]
    };
    println!(
        "scaling study of scenes/kane-spin-up.toml (small-strain, order 6, cubic-axial), the fastest of {repeats} run(s) each; a shared machine: compare within one run"
    );
    // The median cost per step and element over 16 to 256 elements, in
    // the order of INTEGRATORS (generalized-α, Radau IIA).
    let mut medians = Vec::new();
    for (name, solver, t_short) in INTEGRATORS {
        println!("\n{name}: cost per element against the mesh");
        println!(
            "  {:>5} {:>9} {:>7} {:>12} {:>14} {:>12} {:>16}",
            "n", "unknowns", "steps", "µs/step", "ns/step/elem", "run [ms]", "µs/run/elem"
        );
        let mut first: Option<f64> = None;
        let mut calibrating = Vec::new();
        for &n in meshes {
            let run_to = |t_end: f64| -> Result<RunResult, String> {
                let mut o: Vec<(&str, String)> =
                    solver.iter().map(|(k, v)| (*k, (*v).to_owned())).collect();
                o.push(("segment.0.elements", n.to_string()));
                o.push(("solver.t_end", format!("{t_end:e}")));
                fastest(&model(root, &o)?, repeats)
            };
            let short = run_to(t_short)?;
            let long = run_to(3.0 * t_short)?;
            let steps = long.counters.steps - short.counters.steps;
            let per_step = (long.wall_time - short.wall_time) / steps as f64;
            let per_element = per_step / n as f64;
            if (16..=256).contains(&n) {
                calibrating.push(per_element);
            }
            let ratio = first.get_or_insert(per_element);
            println!(
                "  {n:>5} {:>9} {:>7} {:>12.2} {:>14.1} {:>12.2} {:>16.2}   step/elem ×{:.2} of n = {}",
                long.unknowns,
                long.counters.steps,
                per_step * 1e6,
                per_element * 1e9,
                long.wall_time * 1e3,
                long.wall_time / n as f64 * 1e6,
                per_element / *ratio,
                meshes[0]
            );
        }
        medians.push(median(&mut calibrating));
    }
    if calibrate {
        let path = root.join("runtime/src/report/costs.toml");
        let text = costs_toml(quick, medians[0], medians[1]);
        flexbeam::report::accuracy::Costs::parse(&text)
            .map_err(|e| format!("the measured costs: {e}"))?;
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
        println!(
            "\nwrote {}: generalized-alpha {:.2e} s, radau5 {:.2e} s per step and element",
            path.display(),
            medians[0],
            medians[1]
        );
    }

    println!(
        "\ngeneralized-alpha dt=2e-3, 8 elements: cost against simulated time (the spin-up, Ω → 4 rad/s in 15 s)"
    );
    println!(
        "  {:>6} {:>7} {:>8} {:>10} {:>12} {:>14}",
        "t_end", "steps", "newton", "wall [s]", "µs/step", "ms/sim-second"
    );
    let ends: &[f64] = if quick {
        &[1.0, 4.0, 16.0]
    } else {
        &[1.0, 2.0, 4.0, 8.0, 16.0, 30.0]
    };
    for &t_end in ends {
        let r = fastest(
            &model(
                root,
                &[
                    ("solver.t_end", format!("{t_end:e}")),
                    ("model.order", "6".into()),
                ],
            )?,
            repeats,
        )?;
        println!(
            "  {t_end:>6} {:>7} {:>8} {:>10.3} {:>12.2} {:>14.2}",
            r.counters.steps,
            r.counters.newton_iterations,
            r.wall_time,
            r.wall_time / r.counters.steps as f64 * 1e6,
            r.wall_time / t_end * 1e3
        );
    }

    println!(
        "\ngeneralized-alpha dt=2e-3, 48 elements to t = 1 s: cost against segments (equal fixed segments, one beam)"
    );
    println!(
        "  {:>8} {:>9} {:>7} {:>10} {:>12}",
        "segments", "unknowns", "steps", "wall [s]", "µs/step"
    );
    let counts: &[usize] = if quick {
        &[1, 4, 16]
    } else {
        &[1, 2, 3, 4, 6, 8, 12, 16]
    };
    for &k in counts {
        let mut m = model(root, &[("solver.t_end", "1.0".into())])?;
        let base = m.segments[0].clone();
        let length = 10.0 / k as f64;
        m.segments = (0..k)
            .map(|_| SegmentSpec {
                length: MotionProfile::constant(length),
                elements: 48 / k,
                ..base.clone()
            })
            .collect();
        let r = fastest(&m, repeats)?;
        println!(
            "  {k:>8} {:>9} {:>7} {:>10.3} {:>12.2}",
            r.unknowns,
            r.counters.steps,
            r.wall_time,
            r.wall_time / r.counters.steps as f64 * 1e6
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_written_costs_read_back() {
        let text = costs_toml(true, 1.234e-6, 2.5e-5);
        let c = flexbeam::report::accuracy::Costs::parse(&text).unwrap();
        assert_eq!((c.generalized_alpha, c.radau5), (1.23e-6, 2.5e-5));
        assert_eq!(c.measured, "cargo studies scaling --quick --calibrate");
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), 2.5);
    }
}
