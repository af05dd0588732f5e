//! Inputs changed between steps from a program (runtime/src/solve/stepper.rs,
//! `Stepper::set_hub_torque` and `Stepper::set_load_scale`): an input held
//! at a value is the scene's constant profile of that value, and an input
//! the model cannot take is refused with a reason.

use flexbeam::model::ModelSpec;
use flexbeam::motion::MotionProfile;
use flexbeam::simulate::Simulation;
use flexbeam::solve::{InputError, State, Step};
use flexbeam_tests::support::load_scene;

/// Steps `sim` to its end, calling `before` before every step; the states
/// after every accepted step.
fn states(
    sim: &mut Simulation,
    mut before: impl FnMut(&mut Simulation) -> Result<(), InputError>,
) -> Vec<State> {
    let mut out = Vec::new();
    loop {
        before(sim).expect("the input is taken");
        match sim.step().expect("the step converges") {
            Step::AtStopTime => return out,
            Step::Accepted { .. } => out.push(sim.state().clone()),
            Step::Rejected { .. } => {}
        }
    }
}

/// The largest difference of the unknowns between two runs, relative to
/// the largest unknown.
fn difference(a: &[State], b: &[State]) -> f64 {
    assert_eq!(a.len(), b.len(), "the same steps");
    let peak = a
        .iter()
        .flat_map(|s| &s.q)
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    let diff = a
        .iter()
        .zip(b)
        .flat_map(|(x, y)| x.q.iter().zip(&y.q))
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    diff / peak
}

/// The robot arm of scenes/robot-arm.toml without its PD law, 1 s.
fn open_loop_arm() -> ModelSpec {
    let mut spec = load_scene("robot-arm.toml", &[("solver.t_end", "1.0")]);
    spec.hub.as_mut().expect("the arm has a hub").control = None;
    spec
}

/// A hub torque set by the program and held is the scene's constant torque
/// profile of the same value: the same sum `profile + input` enters the
/// hub's row, so the runs agree to the last bit.
#[test]
fn a_held_hub_torque_is_the_constant_torque_profile() {
    let torque = 0.3;
    let mut profiled = open_loop_arm();
    profiled.hub.as_mut().unwrap().torque = Some(MotionProfile::constant(torque));
    let mut sim = Simulation::new(&profiled).unwrap();
    sim.initialize(profiled.initial).unwrap();
    let by_profile = states(&mut sim, |_| Ok(()));

    let driven = open_loop_arm();
    let mut sim = Simulation::new(&driven).unwrap();
    sim.initialize(driven.initial).unwrap();
    let by_input = states(&mut sim, |sim| sim.set_hub_torque(torque));

    assert!(
        by_profile.last().unwrap().q.iter().any(|q| q.abs() > 1e-3),
        "the torque turns the arm"
    );
    assert_eq!(by_profile, by_input);
}

/// A torque that changes between steps is taken as a zero-order hold: the
/// arm driven by `τ = k_p (θ_ref − θ) + k_d (θ̇_ref − θ̇)` computed before
/// every step of 1 ms follows the scene's own PD law (evaluated continuously)
/// to the hold's error, well below the tip's deflection.
#[test]
fn a_feedback_law_in_the_loop_follows_the_same_law_in_the_scene() {
    let scene = load_scene("robot-arm.toml", &[("solver.t_end", "1.0")]);
    let control = scene.hub.as_ref().unwrap().control.clone().unwrap();
    let mut sim = Simulation::new(&scene).unwrap();
    sim.initialize(scene.initial).unwrap();
    let in_scene = states(&mut sim, |_| Ok(()));

    let open = open_loop_arm();
    let mut sim = Simulation::new(&open).unwrap();
    sim.initialize(open.initial).unwrap();
    let hub = sim.system().hub_index().unwrap();
    let in_loop = states(&mut sim, |sim| {
        let s = sim.state();
        let reference = control.angle.sample(s.t);
        let torque = control.kp * (reference.value - s.q[hub])
            + control.kd * (reference.rate - s.q_dot[hub]);
        sim.set_hub_torque(torque)
    });
    let error = difference(&in_scene, &in_loop);
    // The hold delays the torque by half a step on average: a relative
    // error of the order of ω·dt/2 with the slew's ω ≈ 3 rad/s.
    assert!(error > 0.0 && error < 5e-3, "relative difference {error:e}");
}

/// A `[[load]]` table's scale set and held is its constant profile of that
/// value (the runs differ only in the order of the same sums: the scale
/// from outside makes the load's matrices time-varying to the stepper).
#[test]
fn a_held_load_scale_is_the_constant_scale_profile() {
    let overrides = [("solver.t_end", "0.2")];
    let mut profiled = load_scene("beck-column.toml", &overrides);
    profiled.loads[1].scale = Some(MotionProfile::constant(0.5));
    let mut sim = Simulation::new(&profiled).unwrap();
    sim.initialize(profiled.initial).unwrap();
    let by_profile = states(&mut sim, |_| Ok(()));

    let mut driven = load_scene("beck-column.toml", &overrides);
    driven.loads[1].scale = None;
    let mut sim = Simulation::new(&driven).unwrap();
    // Set before the static initial state, which it loads.
    sim.set_load_scale(1, Some(0.5)).unwrap();
    sim.initialize(driven.initial).unwrap();
    let by_input = states(&mut sim, |_| Ok(()));
    let error = difference(&by_profile, &by_input);
    assert!(error < 1e-10, "relative difference {error:e}");
}

/// What the model cannot take is refused, naming what is missing.
#[test]
fn inputs_the_model_cannot_take_are_refused() {
    let spin_up = load_scene("kane-spin-up.toml", &[]);
    let mut sim = Simulation::new(&spin_up).unwrap();
    assert_eq!(sim.set_hub_torque(1.0), Err(InputError::NoHub));
    assert_eq!(
        sim.set_load_scale(0, Some(1.0)),
        Err(InputError::NoLoad {
            table: 0,
            available: 0
        })
    );
    let arm = open_loop_arm();
    let mut sim = Simulation::new(&arm).unwrap();
    let refused = sim.set_hub_torque(f64::NAN).unwrap_err();
    assert!(
        refused.to_string().contains("hub torque = NaN"),
        "{refused}"
    );
}
