//! The public stepper: one step at a time, dense output, stop times,
//! counters, and a run composed of them (runtime/src/solve/stepper.rs,
//! runtime/src/simulate.rs). These pin down the integration API, not
//! physics: every comparison is with the same computation done another way.

use flexbeam::model::ModelSpec;
use flexbeam::simulate::{Outcome, Record, RunOptions, Simulation};
use flexbeam::solve::{State, Step, StepFailure, Stepper};
use flexbeam_generated::{
    BeamElement, ElementKind, XyCubicAxialSecondOrderO3, XyCubicAxialSecondOrderO4,
};
use flexbeam_tests::support::kane_spin_up;
use std::ops::ControlFlow;

fn spin_up(order: u8, t_end: f64) -> ModelSpec {
    let mut m = kane_spin_up(order, ElementKind::CubicAxial, 4, 4.0);
    m.solver.dt = 2e-3;
    m.solver.t_end = t_end;
    m
}

fn records<K: BeamElement>(m: &ModelSpec) -> (Outcome, Vec<Record>) {
    let mut sim = Simulation::of::<K>(m).unwrap();
    sim.initialize(m.initial).unwrap();
    let mut rows = Vec::new();
    let outcome = sim.run(RunOptions::default().every(m.output.every), &mut |r| {
        rows.push(*r);
        ControlFlow::Continue(())
    });
    (outcome, rows)
}

/// Stepping by hand to each output time (a stop time there) gives the same
/// states, bit for bit, as the run with its interpolated records: the
/// uniform grid of fixed steps does not depend on where a run stops.
#[test]
fn stepping_to_stop_times_reproduces_the_run() {
    let m = spin_up(4, 1.0);
    let (outcome, rows) = records::<XyCubicAxialSecondOrderO4>(&m);
    assert_eq!(outcome, Outcome::Completed);
    let mut stepper = Stepper::of::<XyCubicAxialSecondOrderO4>(&m).unwrap();
    stepper.initialize(m.initial).unwrap();
    // Output times 0.01 s apart are 5 steps of 2e-3 s.
    for (k, row) in rows.iter().enumerate().skip(1).step_by(10) {
        stepper.set_stop_time(k as f64 * m.output.every);
        let mut accepted = 0;
        loop {
            match stepper.step().unwrap() {
                Step::Accepted { from, to } => {
                    assert!(to > from);
                    accepted += 1;
                }
                other @ Step::Rejected { .. } => panic!(
                    "a fixed step is never rejected: {other:?} at {}",
                    stepper.state().t
                ),
                Step::AtStopTime => break,
            }
        }
        assert!(accepted > 0);
        assert!(stepper.at_stop_time());
        let q = stepper.state().q.clone();
        let tip = stepper.system().tip_displacement(&q);
        assert_eq!(tip, row.tip, "t = {}", row.t);
    }
    assert_eq!(
        stepper.counters().steps,
        (0.91f64 / m.solver.dt).round() as u64
    );
}

/// `interpolate` within the last step equals the record the run made at an
/// output time inside that step.
#[test]
fn interpolation_within_the_last_step_matches_the_run_records() {
    let mut m = spin_up(4, 0.2);
    // Output times fall between steps of 3e-3 s.
    m.solver.dt = 3e-3;
    let (_, rows) = records::<XyCubicAxialSecondOrderO4>(&m);
    let mut stepper = Stepper::of::<XyCubicAxialSecondOrderO4>(&m).unwrap();
    stepper.initialize(m.initial).unwrap();
    let mut dense = State::rest(stepper.state().q.len(), 0.0);
    let mut checked = 0;
    let mut next = 1;
    while let Step::Accepted { from, to } = stepper.step().unwrap() {
        while next < rows.len() && rows[next].t <= to + 1e-12 {
            let t = rows[next].t;
            assert!(t >= from - 1e-12);
            stepper.interpolate(t, &mut dense);
            let tip = stepper.system().tip_displacement(&dense.q);
            if (t - to).abs() > 1e-12 {
                assert_eq!(tip, rows[next].tip, "t = {t}");
                checked += 1;
            }
            next += 1;
        }
    }
    assert!(checked > 10, "{checked} interpolated records checked");
}

/// The observer stops a run with `ControlFlow::Break`; the outcome says
/// when, and the counters stay readable.
#[test]
fn the_observer_stops_a_run() {
    let m = spin_up(4, 1.0);
    let mut sim = Simulation::of::<XyCubicAxialSecondOrderO4>(&m).unwrap();
    sim.initialize(m.initial).unwrap();
    let mut seen = 0;
    let outcome = sim.run(RunOptions::default().every(m.output.every), &mut |r| {
        seen += 1;
        if r.t >= 0.5 - 1e-12 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    match outcome {
        Outcome::Stopped { time } => assert!((time - 0.5).abs() < 1e-12, "{time}"),
        other => panic!("{other:?}"),
    }
    assert_eq!(seen, 51);
    assert_eq!(sim.counters().steps, 250);
}

/// A step that fails (the third-order model loses Newton convergence in the
/// spin-up, docs/FORMULATION.md section 2) is a `StepFailure` naming the
/// time of the last accepted state, which the stepper keeps, after the
/// step was retried in substeps.
#[test]
fn a_failing_step_keeps_the_last_accepted_state() {
    let m = spin_up(3, 30.0);
    let mut stepper = Stepper::of::<XyCubicAxialSecondOrderO3>(&m).unwrap();
    stepper.initialize(m.initial).unwrap();
    let failure = loop {
        match stepper.step() {
            Ok(Step::Accepted { .. }) => {}
            Ok(other) => panic!("{other:?}"),
            Err(failure) => break failure,
        }
    };
    let StepFailure::Step {
        time, h, substeps, ..
    } = &failure
    else {
        panic!("{failure:?}");
    };
    // The time to the step's resolution (the decimals of dt).
    assert_eq!(*time, stepper.time_at_resolution(stepper.state().t));
    assert!((time - stepper.state().t).abs() <= 1e-12);
    // Retried in 2, 4, … substeps before it gave up.
    assert_eq!(*substeps, flexbeam::solve::MAX_SUBSTEPS);
    assert!(failure.to_string().contains("retried in 2, 4"), "{failure}");
    assert_eq!(*h, m.solver.dt);
    assert!(stepper.state().is_finite());
    assert!((1.0..2.5).contains(time), "failed at {time}");
    assert!(failure.to_string().contains("Newton"), "{failure}");
}

/// The tip deflection of every accepted step of `m` (fixed steps), with
/// the factorizations counted up to each step.
fn tip_history<K: BeamElement>(m: &ModelSpec) -> Vec<(f64, f64, u64)> {
    let mut stepper = Stepper::of::<K>(m).unwrap();
    stepper.initialize(m.initial).unwrap();
    let mut out = Vec::new();
    while let Step::Accepted { to, .. } = stepper.step().unwrap() {
        let q = stepper.state().q.clone();
        let v = stepper.system().tip_displacement(&q)[1];
        out.push((to, v, stepper.counters().factorizations));
    }
    out
}

/// A large tip force applied within two steps (200 N lateral on the Kane
/// beam at rest: a static deflection PL³/3EI = 4.8 m of the 10 m beam,
/// far into large rotation) makes the iteration matrix of the straight beam
/// useless as the beam deflects: the steps after it refactor, where the
/// steps at rest before it factor nothing. Both
/// policies converge to the same steps: the tip deflections differ by no
/// more than the steps times the Newton tolerance on the scaled
/// correction (tol · L per step, accumulated).
#[test]
fn a_sudden_large_load_refactors_and_matches_full_newton() {
    use flexbeam::model::{JacobianPolicy, LoadPlace, LoadSpec};
    use flexbeam::motion::Profile;
    use flexbeam_generated::XyCubicAxialSmallStrainO4;
    use flexbeam_tests::support::cantilever_model;
    let mut m = cantilever_model(
        flexbeam_generated::Fields::Xy,
        ElementKind::CubicAxial,
        4,
        8,
        10.0,
    );
    let onset = 0.1;
    let ramp = Profile::SmoothStep {
        from: 0.0,
        to: 1.0,
        start: onset,
        duration: 4e-3,
    };
    m.loads.push(LoadSpec {
        at: LoadPlace::Tip,
        force: [0.0, 200.0, 0.0],
        moment: [0.0; 3],
        follower: false,
        scale: Some(ramp.build(std::path::Path::new(".")).unwrap()),
    });
    m.solver.dt = 2e-3;
    m.solver.t_end = 1.0;
    m.solver.jacobian = JacobianPolicy::Reuse;
    let reuse = tip_history::<XyCubicAxialSmallStrainO4>(&m);
    m.solver.jacobian = JacobianPolicy::EveryIteration;
    let full = tip_history::<XyCubicAxialSmallStrainO4>(&m);
    assert_eq!(reuse.len(), full.len());
    // At rest before the load: no factorization after the first step's.
    let before: Vec<_> = reuse.iter().filter(|(t, ..)| *t < onset).collect();
    let rest = before.last().unwrap().2;
    assert_eq!(rest, before[0].2, "factorizations at rest: {rest}");
    // The load: new factorizations as the beam deflects.
    let (reused, formed) = (reuse.last().unwrap().2, full.last().unwrap().2);
    assert!(
        reused > rest && reused < formed,
        "{reused} factorizations reused, {formed} formed every iteration"
    );
    let peak = full.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
    assert!(peak > 1.0, "a large deflection: {peak} m");
    let bound = full.len() as f64 * m.solver.newton_tolerance * 10.0;
    let worst = reuse
        .iter()
        .zip(&full)
        .map(|(a, b)| (a.1 - b.1).abs())
        .fold(0.0, f64::max);
    assert!(
        worst <= bound,
        "tip deflections differ by {worst:.3e} m (bound {bound:.1e} m, peak {peak:.3} m)"
    );
    println!(
        "reuse: {reused} factorizations, full Newton {formed}; tip deflections differ by {worst:.3e} m of {peak:.3} m"
    );
}
/// Radau IIA at its iteration limit (one iteration allowed, a 280 N tip
/// force applied at once to Kane's beam at rest: the first correction is
/// far above the tolerance) says the correction it reached, a finite
/// number, not NaN; the substeps tried fail the same way and say so.
#[test]
fn radau_at_its_iteration_limit_names_the_correction_reached() {
    let mut m = kane_spin_up(4, ElementKind::CubicAxial, 4, 0.0);
    m.motion.omega[2] = None;
    m.kinematics = flexbeam_generated::Kinematics::SecondOrder;
    m.tip_load.force = [0.0, 280.0, 0.0];
    m.solver.integrator = flexbeam::model::IntegratorKind::Radau5;
    m.solver.max_iterations = 1;
    m.solver.dt = 0.05;
    m.solver.t_end = 0.1;
    let mut stepper = Stepper::of::<XyCubicAxialSecondOrderO4>(&m).unwrap();
    stepper.initialize(m.initial).unwrap();
    let failure = stepper.step().unwrap_err();
    let text = failure.to_string();
    assert!(!text.contains("NaN"), "{text}");
    let StepFailure::Step {
        cause: flexbeam::solve::StepError::NoConvergence { correction, .. },
        ..
    } = &failure
    else {
        panic!("{failure:?}");
    };
    assert!(correction.is_finite() && *correction > 1.0, "{text}");
    assert!(
        text.contains("in 1 iterations (last scaled correction")
            && text.contains("retried in 2, 4"),
        "{text}"
    );
}

/// A fixed step whose Newton fails whole is retried in substeps and the run
/// returns to the scene's step: the release of a 280 N tip force on Kane's
/// beam with 3 Newton iterations allowed, too few for a whole step of
/// 0.08 s (measured: every step retried, down to 64 substeps), completes in
/// its 10 steps; the records at the output times inside the retried steps,
/// interpolated between their substeps, agree with a run at a quarter of
/// the step and 25 iterations to 3 % of the peak tip deflection (measured
/// 0.105 m of 7.04 m: the scheme's error at 0.08 s).
#[test]
fn a_failed_fixed_step_is_retried_in_substeps_and_the_step_returns() {
    let mut m = kane_spin_up(4, ElementKind::CubicAxial, 4, 0.0);
    m.motion.omega[2] = None;
    m.kinematics = flexbeam_generated::Kinematics::SecondOrder;
    m.tip_load.force = [0.0, 280.0, 0.0];
    m.solver.max_iterations = 3;
    m.solver.dt = 0.08;
    m.solver.t_end = 0.8;
    m.output.every = 0.02;
    let mut sim = Simulation::of::<XyCubicAxialSecondOrderO4>(&m).unwrap();
    sim.initialize(m.initial).unwrap();
    let mut rows = Vec::new();
    let outcome = sim.run(RunOptions::default().every(m.output.every), &mut |r| {
        rows.push(*r);
        ControlFlow::Continue(())
    });
    assert_eq!(outcome, Outcome::Completed);
    let c = sim.counters();
    eprintln!(
        "{} steps, {} retried ({} substeps), smallest {:?}",
        c.steps,
        c.retried_steps,
        c.substeps,
        sim.stepper().smallest_substep()
    );
    assert_eq!(c.steps, 10);
    assert!(c.retried_steps > 0);
    let smallest = sim.stepper().smallest_substep().unwrap();
    assert!((0.08 / 64.0..=0.04).contains(&smallest), "{smallest}");
    assert_eq!(rows.len(), 41);
    // The same at a quarter of the step with the iterations it needs.
    let mut fine = m.clone();
    fine.solver.dt = 0.02;
    fine.solver.max_iterations = 25;
    let mut sim = Simulation::of::<XyCubicAxialSecondOrderO4>(&fine).unwrap();
    sim.initialize(fine.initial).unwrap();
    let mut reference = Vec::new();
    assert_eq!(
        sim.run(RunOptions::default().every(fine.output.every), &mut |r| {
            reference.push(*r);
            ControlFlow::Continue(())
        }),
        Outcome::Completed
    );
    let peak = reference.iter().map(|r| r.tip[1].abs()).fold(0.0, f64::max);
    let worst = rows
        .iter()
        .zip(&reference)
        .map(|(a, b)| (a.tip[1] - b.tip[1]).abs())
        .fold(0.0, f64::max);
    eprintln!("largest tip difference to dt/4: {worst:.3e} m of {peak:.3e} m");
    assert!(worst < 0.03 * peak, "{worst} {peak}");
}
