//! Inputs changed between steps from a program (runtime/src/solve/stepper.rs,
//! `Stepper::set_hub_torque`, `Stepper::set_load_scale` and
//! `Stepper::set_joint_motion`): an input held at a value is the scene's
//! constant profile of that value, a joint driven by the values of a
//! profile is that profile, and an input the model cannot take is refused
//! with a reason.

use flexbeam::model::{DrivenJoint, ModelSpec, ReferenceMotionSpec};
use flexbeam::motion::{MotionProfile, Sample};
use flexbeam::reference::{JointMotion, ReferenceError};
use flexbeam::simulate::Simulation;
use flexbeam::solve::{InputError, State, Step};
use flexbeam::system::SetupError;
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

/// The Kane spin-up (radau5, dt = 0.1 s) to 20 s, through the end of the
/// ramp at 15 s, to `final` rad/s, with `gravity` in the plane of the spin,
/// and Newton's tolerance at 1e-12 (1e-10 in the scene) so that its
/// remainders, which add up step after step, stay below what is compared.
fn spin_up(final_rate: &str, gravity: [f64; 3]) -> ModelSpec {
    let mut spec = load_scene(
        "kane-spin-up.toml",
        &[
            ("solver.t_end", "20.0"),
            ("motion.omega_z.final", final_rate),
            ("solver.newton_tolerance", "1e-12"),
            ("solver.max_iterations", "60"),
        ],
    );
    spec.motion.gravity = gravity;
    spec
}

/// `spec` with its spin about z taken from the program, from rest.
fn driven(spec: &ModelSpec) -> ModelSpec {
    let mut driven = spec.clone();
    driven.motion.omega = [None, None, None];
    driven.motion.driven = Some(DrivenJoint {
        axis: 2,
        start: Sample::default(),
    });
    driven
}

/// The spin-up's angle, rate and acceleration at `t`: the exact integral
/// of its rate profile, the profile, its derivative.
fn spin_up_angle(profile: &MotionProfile, t: f64) -> Sample {
    let rate = profile.sample(t);
    Sample {
        value: profile.integral(t),
        rate: rate.value,
        acceleration: rate.rate,
    }
}

/// A joint driven by the program with the angle, rate and acceleration of
/// the scene's spin-up at the end of every step is the scene's spin-up. The
/// quintic between two steps' ends is the profile's Hermite interpolant,
/// off it by `(h/2)⁶/720 · |θ⁽⁶⁾|` ≈ 2e-16 rad at h = 0.1 s (θ⁽⁶⁾ =
/// (Ωs/Ts)(2π/Ts)⁴ ≈ 8e-3 rad/s⁶), its rate by ≈ 1e-14 rad/s. Every target
/// restarts the integrator (as every input does), so the reference is the
/// scene run restarted at the same steps (`set_state` with its own state):
/// the two differ by Newton's remainders, measured 8e-11 of the largest
/// unknown; 1e-9 leaves a margin. Against the scene run without restarts
/// they differ by what Radau's restarts do themselves (a fresh Jacobian and
/// the state's acceleration as Newton's first guess: 2e-7, measured), below
/// 1e-6 and five times below the scene's own time-step error (4.9e-6 of the
/// tip's peak, kane-spin-up.toml). With gravity in the plane the joint's
/// angle turns it in the joint frame, so the angle itself is compared too
/// (at 2 rad/s, below the first bending frequency: at 4 rad/s gravity
/// bends the beam further than the step resolves).
#[test]
fn a_joint_driven_by_the_spin_up_values_is_the_spin_up() {
    for (final_rate, gravity) in [("4.0", [0.0; 3]), ("2.0", [0.0, -0.5, 0.0])] {
        let scene = spin_up(final_rate, gravity);
        let profile = scene.motion.omega[2].clone().expect("omega_z");
        let dt = scene.solver.dt;
        let mut sim = Simulation::new(&scene).unwrap();
        sim.initialize(scene.initial).unwrap();
        let by_profile = states(&mut sim, |_| Ok(()));
        let mut sim = Simulation::new(&scene).unwrap();
        sim.initialize(scene.initial).unwrap();
        let restarted = states(&mut sim, |sim| {
            let s = sim.state().clone();
            Ok(sim.set_state(&s.q, &s.q_dot)?)
        });

        let spec = driven(&scene);
        let mut sim = Simulation::new(&spec).unwrap();
        sim.initialize(spec.initial).unwrap();
        let by_program = states(&mut sim, |sim| {
            let next = ((sim.state().t / dt).round() + 1.0) * dt;
            sim.set_joint_motion(next, spin_up_angle(&profile, next))
        });

        for (a, b) in by_profile.iter().zip(&by_program) {
            assert!((a.t - b.t).abs() < 1e-12, "steps at {} and {}", a.t, b.t);
        }
        let error = difference(&restarted, &by_program);
        assert!(
            error < 1e-9,
            "{final_rate} rad/s: relative difference {error:e}"
        );
        let error = difference(&by_profile, &by_program);
        assert!(error < 1e-6, "{final_rate} rad/s, no restarts: {error:e}");
        let end = sim.state().t;
        let angle = sim.system().motion().driven_angle(end).unwrap();
        assert_eq!(angle, spin_up_angle(&profile, end));
    }
}

/// A step ends at a joint target's time, wherever it falls: targets 2.5
/// steps ahead cut the third step short, the angle there is the target's,
/// and past the target the angle goes on at the target's acceleration.
#[test]
fn a_step_ends_at_the_joint_targets_time() {
    let spec = driven(&spin_up("4.0", [0.0; 3]));
    let mut sim = Simulation::new(&spec).unwrap();
    sim.initialize(spec.initial).unwrap();
    let target = Sample {
        value: 0.01,
        rate: 0.1,
        acceleration: 0.4,
    };
    sim.set_joint_motion(0.25, target).unwrap();
    let mut ends = Vec::new();
    while ends.len() < 4 {
        if let Step::Accepted { to, .. } = sim.step().unwrap() {
            ends.push(to);
        }
    }
    assert_eq!(ends[..3], [0.1, 0.2, 0.25]);
    assert!((ends[3] - 0.35).abs() < 1e-12, "{ends:?}");
    let motion = sim.system().motion();
    assert_eq!(motion.driven_angle(0.25), Some(target));
    let later = motion.driven_angle(0.35).unwrap();
    assert!((later.value - (0.01 + 0.1 * 0.1 + 0.5 * 0.4 * 0.01)).abs() < 1e-15);
    assert!((later.rate - (0.1 + 0.4 * 0.1)).abs() < 1e-15);
    assert_eq!(later.acceleration, 0.4);
}

/// The driven angle is C² where a target is set in the middle of the last
/// plan (its value, rate and acceleration kept there), reaches each target
/// exactly, and is what the joint's ω, ω̇ and the exact rate of the motion
/// (`rate_at`, the jerk) say, against central differences (of step 1e-5 s:
/// their truncation error, h²/6 times the next derivative, is ≈ 1e-9 for
/// the rate, 1e-8 for the acceleration and 1e-7 for the jerk).
#[test]
fn the_driven_angle_is_twice_continuously_differentiable() {
    let mut motion = JointMotion::new(&ReferenceMotionSpec {
        driven: Some(DrivenJoint {
            axis: 1,
            start: Sample {
                value: 0.3,
                rate: -0.2,
                acceleration: 0.1,
            },
        }),
        ..ReferenceMotionSpec::default()
    })
    .unwrap();
    assert!(motion.is_driven() && !motion.is_constant());
    let angle = |m: &JointMotion, t: f64| m.driven_angle(t).unwrap();
    let first = Sample {
        value: 1.0,
        rate: 0.5,
        acceleration: -2.0,
    };
    assert!(motion.set_target(0.0, 0.8, first));
    assert_eq!(angle(&motion, 0.8), first);
    let before = angle(&motion, 0.5);
    let second = Sample {
        value: 0.7,
        rate: 0.0,
        acceleration: 0.0,
    };
    assert!(motion.set_target(0.5, 1.1, second));
    assert_eq!(
        angle(&motion, 0.5),
        before,
        "the motion at the splice is kept"
    );
    assert_eq!(angle(&motion, 1.1), second);
    let h = 1e-5;
    for t in [0.6, 0.9, 1.05] {
        let s = angle(&motion, t);
        let (p, m) = (angle(&motion, t + h), angle(&motion, t - h));
        assert!(
            ((p.value - m.value) / (2.0 * h) - s.rate).abs() < 1e-8,
            "t = {t}"
        );
        assert!(((p.rate - m.rate) / (2.0 * h) - s.acceleration).abs() < 1e-7);
        let joint = motion.at(t);
        assert_eq!(
            (joint.omega[1], joint.omega_dot[1]),
            (s.rate, s.acceleration)
        );
        let jerk = motion.rate_at(t).unwrap().omega_dot[1];
        assert!(((p.acceleration - m.acceleration) / (2.0 * h) - jerk).abs() < 1e-6);
    }
}

/// The joint's motion takes a target only when the program drives it, with
/// finite numbers and a time ahead; a driven joint with profiles of its
/// own, or about no axis, is refused when the model is set up.
#[test]
fn joint_targets_the_model_cannot_take_are_refused() {
    let target = Sample {
        value: 0.1,
        rate: 0.0,
        acceleration: 0.0,
    };
    let scene = spin_up("4.0", [0.0; 3]);
    let mut sim = Simulation::new(&scene).unwrap();
    assert_eq!(
        sim.set_joint_motion(0.1, target),
        Err(InputError::NotDriven)
    );

    let spec = driven(&scene);
    let mut sim = Simulation::new(&spec).unwrap();
    sim.initialize(spec.initial).unwrap();
    assert_eq!(
        sim.set_joint_motion(0.0, target),
        Err(InputError::TargetNotAhead {
            time: 0.0,
            now: 0.0
        })
    );
    let nan = Sample {
        rate: f64::NAN,
        ..target
    };
    let refused = sim.set_joint_motion(0.1, nan).unwrap_err();
    assert!(
        refused.to_string().contains("joint rate = NaN"),
        "{refused}"
    );
    assert!(matches!(
        sim.set_joint_motion(f64::INFINITY, target),
        Err(InputError::NotFinite {
            what: "joint target time",
            ..
        })
    ));
    // Nothing was taken: the joint is still at rest.
    assert_eq!(
        sim.system().motion().driven_angle(0.1),
        Some(Sample::default())
    );

    let mut both = spec.clone();
    both.motion.omega = scene.motion.omega.clone();
    let refused = Simulation::new(&both).map(|_| ()).unwrap_err();
    assert!(
        matches!(
            refused,
            SetupError::Reference(ReferenceError::DrivenAndProfiled { axis: "z" })
        ),
        "{refused}"
    );
    let mut nowhere = spec.clone();
    nowhere.motion.driven.as_mut().unwrap().axis = 3;
    assert!(matches!(
        Simulation::new(&nowhere).map(|_| ()),
        Err(SetupError::Reference(ReferenceError::DrivenAxis {
            axis: 3
        }))
    ));
}
