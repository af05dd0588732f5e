//! A joint driven by the program: the Kane beam of scenes/kane-spin-up.toml
//! slewed through 90° about z in 3 s by a trajectory computed here, in
//! Rust — the rest-to-rest quintic θ(t) = Θ s³ (10 − 15 s + 6 s²), s = t/T —
//! handed to the joint before every step as the angle, rate and
//! acceleration it must have at the step's end
//! (`Simulation::set_joint_motion`), as a motion controller streams its
//! set points.
//!
//! ```sh
//! cargo run --release -p flexbeam --example driven_joint
//! ```
//!
//! The same slew written into the scene as the joint's angle profile
//! (`motion.rotation`, a `smooth-step` about z) runs too, for comparison:
//! between two set points the joint follows the quintic through both ends'
//! angle, rate and acceleration, which is the slew itself, so the two runs
//! differ only by what restarting the integrator at every set point does
//! (a fresh iteration matrix and Newton's first guess). The example prints
//! that difference beside the step's own error (the scene's run against
//! one at half the step) and checks that it is below half of it.

use flexbeam::model::{DrivenJoint, ModelSpec, RotationSpec};
use flexbeam::motion::{MotionProfile, Profile, Sample};
use flexbeam::simulate::{Outcome, RunOptions, Simulation};
use flexbeam::solve::Step;
use std::f64::consts::FRAC_PI_2;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The slew's angle, rad, and its duration, s.
const SLEW: f64 = FRAC_PI_2;
const DURATION: f64 = 3.0;

/// The trajectory: the slew's angle, rate and acceleration at `t`.
fn set_point(t: f64) -> Sample {
    let s = (t / DURATION).clamp(0.0, 1.0);
    Sample {
        value: SLEW * s * s * s * (10.0 - 15.0 * s + 6.0 * s * s),
        rate: SLEW * 30.0 * s * s * (1.0 - s) * (1.0 - s) / DURATION,
        acceleration: SLEW * 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / (DURATION * DURATION),
    }
}

/// The tip's deflection in the joint frame, (t, v), at every step.
type Tip = Vec<(f64, f64)>;

/// The slew driven by the program, one set point per step.
fn by_the_program(scene: &ModelSpec) -> Result<(Tip, f64), String> {
    let mut spec = scene.clone();
    spec.motion.omega = [None, None, None];
    spec.motion.driven = Some(DrivenJoint {
        axis: 2,
        start: Sample::default(),
    });
    let mut sim = Simulation::new(&spec).map_err(|e| e.to_string())?;
    sim.initialize(spec.initial).map_err(|e| e.to_string())?;
    let dt = spec.solver.dt;
    let mut tip = Vec::new();
    loop {
        let (system, state) = sim.system_and_state();
        tip.push((state.t, system.tip_displacement(&state.q)[1]));
        // The set point at the end of the next step.
        let next = ((state.t / dt).round() + 1.0) * dt;
        sim.set_joint_motion(next, set_point(next))
            .map_err(|e| e.to_string())?;
        match sim.step().map_err(|e| e.to_string())? {
            Step::AtStopTime => break,
            Step::Accepted { .. } | Step::Rejected { .. } => {}
        }
    }
    let end = sim.state().t;
    let angle = sim
        .system()
        .motion()
        .driven_angle(end)
        .ok_or("the joint is not driven")?;
    Ok((tip, angle.value))
}

/// The slew as the scene's angle profile about z, at the scene's step
/// divided by `refine`, recorded at the scene's step.
fn by_the_scene(scene: &ModelSpec, refine: f64) -> Result<Tip, String> {
    let mut spec = scene.clone();
    spec.solver.dt /= refine;
    spec.motion.omega = [None, None, None];
    let slew = Profile::SmoothStep {
        from: 0.0,
        to: SLEW,
        start: 0.0,
        duration: DURATION,
    }
    .build(Path::new("."))
    .map_err(|e| e.to_string())?;
    spec.motion.rotation = Some(RotationSpec {
        sequence: [2, 1, 0],
        angles: [
            slew,
            MotionProfile::constant(0.0),
            MotionProfile::constant(0.0),
        ],
    });
    let mut sim = Simulation::new(&spec).map_err(|e| e.to_string())?;
    sim.initialize(spec.initial).map_err(|e| e.to_string())?;
    let mut tip = Vec::new();
    let outcome = sim.run(RunOptions::default().every(scene.solver.dt), &mut |r| {
        tip.push((r.t, r.tip[1]));
        ControlFlow::Continue(())
    });
    match outcome {
        Outcome::Completed => Ok(tip),
        other => Err(format!("the scene's slew: {other:?}")),
    }
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}

/// Both slews, printed and compared; an error says what failed or what was
/// unexpected.
fn run() -> Result<(), String> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/kane-spin-up.toml");
    // The slew and three seconds of the vibration it leaves.
    let overrides = [("solver.t_end", "6.0")];
    let scene =
        flexbeam::load_scene(&path, &overrides).map_err(|e| format!("{}: {e}", path.display()))?;
    let (program, angle) = by_the_program(&scene)?;
    let profile = by_the_scene(&scene, 1.0)?;
    let halved = by_the_scene(&scene, 2.0)?;
    if program.len() != profile.len() || halved.len() != profile.len() {
        return Err(format!(
            "{} steps driven by the program, {} and {} records of the scene's runs",
            program.len(),
            profile.len(),
            halved.len()
        ));
    }
    let largest_difference = |a: &Tip, b: &Tip| {
        a.iter()
            .zip(b)
            .fold(0.0_f64, |m, ((_, x), (_, y))| m.max((x - y).abs()))
    };
    let peak = profile.iter().fold(0.0_f64, |m, (_, v)| m.max(v.abs()));
    let after = program
        .iter()
        .filter(|(t, _)| *t >= DURATION)
        .fold(0.0_f64, |m, (_, v)| m.max(v.abs()));
    let difference = largest_difference(&program, &profile);
    let step_error = largest_difference(&profile, &halved);
    println!("final joint angle {angle:.12} rad (the slew: {SLEW:.12} rad)");
    println!("largest tip deflection {peak:.4e} m, after the slew {after:.4e} m");
    println!(
        "the program's set points against the scene's profile: tip deflections differ by at most {difference:.2e} m ({:.2e} of the peak)",
        difference / peak
    );
    println!(
        "the scene's profile at h = {} s against h/2: {step_error:.2e} m ({:.2e} of the peak)",
        scene.solver.dt,
        step_error / peak
    );
    // The joint ends where the trajectory does, and restarting the
    // integrator at every set point changes the tip by less than half the
    // step's own error.
    let arrived = (angle - SLEW).abs() < 1e-12;
    let agree = difference <= 0.5 * step_error;
    if arrived && agree {
        Ok(())
    } else {
        Err(format!("unexpected: arrived {arrived}, agree {agree}"))
    }
}

/// `cargo test` runs the example.
#[cfg(test)]
mod tests {
    /// The joint ends at 90°, and the program's slew is the scene's to less
    /// than half the step's own error.
    #[test]
    fn the_program_drives_the_joint() {
        super::run().unwrap();
    }
}
