//! Adaptive stepping keeps to its bounds: no accepted step below
//! `solver.dt_min` (runtime/src/solve/stepper.rs), and a run that cannot go
//! on says which limit it hit and what to try (runtime/src/simulate.rs).

use flexbeam::model::{IntegratorKind, ModelSpec};
use flexbeam::simulate::{Outcome, RunOptions, Simulation};
use flexbeam::solve::{Step, StepFailure, Stepper};
use flexbeam_generated::{
    BeamElement, ElementKind, XyCubicAxialSecondOrderO3, XyCubicAxialSecondOrderO4,
};
use flexbeam_tests::support::{kane_spin_up, load_scene};
use std::ops::ControlFlow;

/// The Kane spin-up (4 elements) in Dormand-Prince steps to `t_end`.
fn explicit_spin_up(t_end: f64, dt_min: f64) -> ModelSpec {
    let mut m = kane_spin_up(4, ElementKind::CubicAxial, 4, 4.0);
    m.solver.integrator = IntegratorKind::RungeKutta45;
    m.solver.adaptive = true;
    // The first step within the bounds, as the scene's validation asks.
    m.solver.dt = dt_min.max(1e-3);
    m.solver.t_end = t_end;
    m.solver.dt_min = dt_min;
    m
}

/// Steps to the stop time; the accepted step sizes (all but one cut short
/// by the stop time), and the failure if any.
fn accepted_steps<K: BeamElement>(m: &ModelSpec) -> (Vec<f64>, Option<StepFailure>) {
    let mut stepper = Stepper::of::<K>(m).unwrap();
    stepper.initialize(m.initial).unwrap();
    let mut sizes = Vec::new();
    loop {
        match stepper.step() {
            Ok(Step::Accepted { from, to }) => {
                if to < m.solver.t_end {
                    sizes.push(to - from);
                }
                assert!(
                    stepper.next_step_size() >= m.solver.dt_min,
                    "next step {:e} below dt_min {:e}",
                    stepper.next_step_size(),
                    m.solver.dt_min
                );
            }
            Ok(Step::Rejected { .. }) => {}
            Ok(Step::AtStopTime) => return (sizes, None),
            Err(failure) => return (sizes, Some(failure)),
        }
    }
}

/// The order-3 flaw of the second-order measures (docs/FORMULATION.md
/// section 2) makes the Kane spin-up blow up near t = 1.45 s: adaptive
/// generalized-α steps shrink towards it while being accepted (they used
/// to reach 5e-75 s, far below dt_min = 2e-9 s, before the state became
/// infinite). No accepted step goes below dt_min, and the run stops at
/// that limit, saying so.
#[test]
fn adaptive_steps_never_go_below_dt_min() {
    let m = load_scene(
        "kane-spin-up.toml",
        &[
            ("model.kinematics", "second-order"),
            ("model.order", "3"),
            ("solver.integrator", "generalized-alpha"),
            ("solver.dt", "2e-3"),
            ("solver.adaptive", "true"),
            ("solver.t_end", "3"),
        ],
    );
    assert_eq!(m.solver.dt_min, 2e-9);
    let (steps, failure) = accepted_steps::<XyCubicAxialSecondOrderO3>(&m);
    assert!(steps.len() > 100);
    for h in &steps {
        // Measured as a difference of times near 1.45 s: to 1e-6 of 2e-9 s.
        assert!(
            *h >= m.solver.dt_min * (1.0 - 1e-6),
            "step {h:e} below dt_min"
        );
    }
    match failure {
        Some(StepFailure::BelowMinimumStep { time, dt_min, .. }) => {
            assert_eq!(dt_min, m.solver.dt_min);
            assert!(time > 1.4 && time < 1.5, "{time}");
        }
        other => panic!("{other:?}"),
    }
}

/// A run whose error tolerance asks for steps below dt_min fails naming
/// that limit and what to try.
#[test]
fn a_run_stopped_by_dt_min_says_so_and_what_to_try() {
    let mut m = explicit_spin_up(0.5, 5e-4);
    m.solver.tolerance = 1e-12;
    let mut sim = Simulation::of::<XyCubicAxialSecondOrderO4>(&m).unwrap();
    sim.initialize(m.initial).unwrap();
    let outcome = sim.run(RunOptions::default().every(m.output.every), &mut |_| {
        ControlFlow::Continue(())
    });
    let Outcome::Failed { failure, .. } = outcome else {
        panic!("{outcome:?}");
    };
    let reason = failure.to_string();
    assert!(
        reason.contains("fell below dt_min") && reason.contains("solver.dt_min = 5e-4"),
        "{reason}"
    );
    assert!(
        reason.contains("looser solver.tolerance") && reason.contains("generalized-alpha"),
        "{reason}"
    );
}
