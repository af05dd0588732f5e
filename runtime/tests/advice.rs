//! `flexbeam check --accuracy`: following the advice reaches the accuracy
//! asked for. Each case runs the scene with the advised integrator, step
//! and mesh and compares its tip history with a refined reference (twice
//! the advised elements, Radau IIA at a quarter of the advised step or
//! less): the largest |tip_v − tip_v_ref| over max |tip_v_ref| must lie
//! within a factor 3 of the accuracy asked for, and not below a
//! hundredth of it (an advice that wasteful would be no advice).

use flexbeam::model::ModelSpec;
use flexbeam::report::accuracy::advise;
use flexbeam::simulate::{Outcome, RunOptions, simulate};
use flexbeam_tests::support::workspace_root;
use std::ops::ControlFlow;

fn load(scene: &str, overrides: &[(String, String)]) -> ModelSpec {
    let o: Vec<(&str, &str)> = overrides
        .iter()
        .map(|(k, v)| (k.as_str(), v.as_str()))
        .collect();
    flexbeam::load_scene(&workspace_root().join("scenes").join(scene), &o).unwrap()
}

/// `(t, tip_v)` at every record of a completed run.
fn tip_history(model: &ModelSpec) -> Vec<(f64, f64)> {
    let mut records = Vec::new();
    let r = simulate(model, RunOptions::default(), &mut |r| {
        records.push((r.t, r.tip[1]));
        ControlFlow::Continue(())
    })
    .unwrap();
    assert_eq!(r.outcome, Outcome::Completed, "{}", model.title);
    records
}

/// Runs the advice for `accuracy` on `scene` shortened to `t_end`, and
/// returns the error against the refined reference.
fn followed(scene: &str, t_end: f64, accuracy: f64) -> f64 {
    let base = vec![("solver.t_end".to_owned(), format!("{t_end}"))];
    let advice = advise(&load(scene, &base), accuracy).unwrap();
    println!(
        "{scene}, t_end = {t_end} s, accuracy {accuracy:e}:\n{}",
        advice.text()
    );
    let mut advised = base.clone();
    advised.extend(advice.overrides());
    let run = tip_history(&load(scene, &advised));

    let mut refined = base;
    refined.extend([
        ("solver.integrator".to_owned(), "radau5".to_owned()),
        ("solver.adaptive".to_owned(), "false".to_owned()),
        (
            "solver.dt".to_owned(),
            format!("{:e}", (advice.dt / 4.0).min(0.0125)),
        ),
    ]);
    for (k, n) in advice.elements.iter().enumerate() {
        refined.push((format!("segment.{k}.elements"), (2 * n).to_string()));
    }
    let reference = tip_history(&load(scene, &refined));
    assert_eq!(run.len(), reference.len());
    let peak = reference.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
    let error = run
        .iter()
        .zip(&reference)
        .map(|(a, b)| {
            assert!((a.0 - b.0).abs() < 1e-9);
            (a.1 - b.1).abs()
        })
        .fold(0.0, f64::max)
        / peak;
    println!(
        "  reached {error:.3e} ({:.2} × the accuracy asked for)",
        error / accuracy
    );
    error
}

fn assert_reached(error: f64, accuracy: f64) {
    assert!(
        error <= 3.0 * accuracy,
        "{error:e} is more than 3 × {accuracy:e}"
    );
    assert!(
        error >= accuracy / 100.0,
        "{error:e} is below a hundredth of {accuracy:e}: the advice wastes work"
    );
}

#[test]
fn the_spin_up_reaches_the_accuracy_asked_for() {
    // The spin-up's first 10 s: Ω rises from 0 to 2.7 rad/s.
    for accuracy in [1e-4, 1e-6] {
        assert_reached(followed("kane-spin-up.toml", 10.0, accuracy), accuracy);
    }
}

#[test]
fn the_telescopic_deployment_reaches_the_accuracy_asked_for() {
    // The deployment's first 8 s: tube 2 slides out, tube 3 starts.
    let accuracy = 1e-4;
    assert_reached(
        followed("telescopic-arm-deploy.toml", 8.0, accuracy),
        accuracy,
    );
}

#[test]
fn an_accuracy_out_of_range_is_refused_with_its_value() {
    let model = load("kane-spin-up.toml", &[]);
    for bad in [0.0, -1e-5, 1.5, f64::NAN] {
        let e = advise(&model, bad).unwrap_err().to_string();
        assert!(e.starts_with(&format!("--accuracy {bad}")), "{e}");
    }
}
