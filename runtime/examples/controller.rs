//! A controller in the loop: the flexible single-link arm of
//! scenes/robot-arm.toml slewed through 90° by a feedback law written here
//! in Rust, computed every step from the hub angle and the tip deflection
//! and applied to the hub as its torque (a zero-order hold at the solver's
//! 1 kHz step), instead of the scene's own PD law.
//!
//! ```sh
//! cargo run --release -p flexbeam --example controller
//! ```
//!
//! It runs three slews and prints, for each, the hub's final angle and the
//! tip's vibration after the slew:
//!
//! 1. the scene's PD law, evaluated by flexbeam itself (continuous in time);
//! 2. the same PD law computed here every step: it must agree with 1 up to
//!    the zero-order hold;
//! 3. the PD law plus a feedback of the tip's deflection rate
//!    (`controller GAIN`, N s, default 0.5), which takes a little off the
//!    residual vibration; the tip and the hub are not collocated, and the
//!    loop goes unstable near 1 N s.

use flexbeam::model::ModelSpec;
use flexbeam::simulate::{Outcome, RunOptions, Simulation};
use flexbeam::solve::Step;
use std::f64::consts::FRAC_PI_2;
use std::ops::ControlFlow;
use std::path::PathBuf;
use std::process::ExitCode;

/// The slew: a quintic smooth step from 0 to π/2 in `DURATION` s (the
/// scene's reference), its angle and rate at `t`.
fn reference(t: f64) -> (f64, f64) {
    const DURATION: f64 = 2.0;
    let s = (t / DURATION).clamp(0.0, 1.0);
    let shape = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    let slope = 30.0 * s * s * (1.0 - s) * (1.0 - s) / DURATION;
    (FRAC_PI_2 * shape, FRAC_PI_2 * slope)
}

/// A feedback law on what a sensor would read: the hub angle and rate and
/// the tip's deflection (and its rate) in the arm's own frame.
struct Law {
    /// Proportional and derivative gains on the hub, N m/rad, N m s/rad
    /// (the scene's: ω_c = 3 rad/s, ζ = 0.7 for the arm's 0.285 kg m²).
    kp: f64,
    kd: f64,
    /// Gain on the tip's deflection rate, N s.
    tip_rate: f64,
}

impl Law {
    fn torque(&self, t: f64, angle: f64, rate: f64, tip_rate: f64) -> f64 {
        let (angle_ref, rate_ref) = reference(t);
        self.kp * (angle_ref - angle) + self.kd * (rate_ref - rate) - self.tip_rate * tip_rate
    }
}

/// What one slew gives.
struct Slew {
    final_angle: f64,
    /// The tip's deflection at every step, (t, v).
    tip: Vec<(f64, f64)>,
}

impl Slew {
    /// The largest |v| after `from` s.
    fn vibration_after(&self, from: f64) -> f64 {
        self.tip
            .iter()
            .filter(|(t, _)| *t >= from)
            .fold(0.0, |m, (_, v)| m.max(v.abs()))
    }

    /// The largest difference of the tip deflection from `other`'s at the
    /// same steps.
    fn difference(&self, other: &Slew) -> f64 {
        self.tip
            .iter()
            .zip(&other.tip)
            .fold(0.0, |m, ((_, a), (_, b))| m.max((a - b).abs()))
    }
}

/// The slew under the scene's own PD law.
fn scene_law(spec: &ModelSpec) -> Result<Slew, String> {
    let mut sim = Simulation::new(spec).map_err(|e| e.to_string())?;
    sim.initialize(spec.initial).map_err(|e| e.to_string())?;
    let mut tip = Vec::new();
    let mut final_angle = f64::NAN;
    let outcome = sim.run(RunOptions::default().every(spec.solver.dt), &mut |r| {
        tip.push((r.t, r.tip[1]));
        final_angle = r.hub.map_or(f64::NAN, |h| h[0]);
        ControlFlow::Continue(())
    });
    match outcome {
        Outcome::Completed => Ok(Slew { final_angle, tip }),
        other => Err(format!("the scene's law: {other:?}")),
    }
}

/// The slew under `law`, computed here before every step.
fn rust_law(spec: &ModelSpec, law: &Law) -> Result<Slew, String> {
    let mut spec = spec.clone();
    let hub = spec.hub.as_mut().ok_or("the scene has no hub")?;
    // The scene's feedback off: the torque is the program's alone.
    hub.control = None;
    let mut sim = Simulation::new(&spec).map_err(|e| e.to_string())?;
    sim.initialize(spec.initial).map_err(|e| e.to_string())?;
    let hub = sim.system().hub_index().ok_or("no hub unknown")?;
    let mut tip = Vec::new();
    loop {
        let (system, state) = sim.system_and_state();
        let (t, angle, rate) = (state.t, state.q[hub], state.q_dot[hub]);
        // The sensors: the tip's deflection and its rate in the arm's frame.
        let v = system.tip_displacement(&state.q)[1];
        let v_dot = system.tip_displacement(&state.q_dot)[1];
        tip.push((t, v));
        let torque = law.torque(t, angle, rate, v_dot);
        sim.set_hub_torque(torque).map_err(|e| e.to_string())?;
        match sim.step().map_err(|e| e.to_string())? {
            Step::AtStopTime => break,
            Step::Accepted { .. } | Step::Rejected { .. } => {}
        }
    }
    let final_angle = sim.state().q[hub];
    Ok(Slew { final_angle, tip })
}

fn main() -> ExitCode {
    match run(std::env::args().nth(1).as_deref()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}

/// The three slews, the third with the tip-rate gain `gain` (0.5 N s
/// without one); an error says what failed or what was unexpected.
fn run(gain: Option<&str>) -> Result<(), String> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/robot-arm.toml");
    let spec = flexbeam::load_scene(&path, &[]).map_err(|e| format!("{}: {e}", path.display()))?;
    let pd = Law {
        kp: 2.565,
        kd: 1.197,
        tip_rate: 0.0,
    };
    let tip_rate = gain
        .map_or(Ok(0.5), str::parse::<f64>)
        .map_err(|_| "the argument is the tip-rate gain, N s: a number")?;
    let damped = Law { tip_rate, ..pd };
    let scene = scene_law(&spec)?;
    let pd_here = rust_law(&spec, &pd).map_err(|e| format!("PD computed here: {e}"))?;
    let damped_here =
        rust_law(&spec, &damped).map_err(|e| format!("PD + tip-rate feedback: {e}"))?;
    let after = 3.0;
    println!("law                         final angle (rad)   tip vibration after {after} s (m)");
    for (name, slew) in [
        ("scene's PD (flexbeam)", &scene),
        ("PD computed here", &pd_here),
        ("PD + tip-rate feedback", &damped_here),
    ] {
        println!(
            "{name:<27} {:<19.6} {:.3e}",
            slew.final_angle,
            slew.vibration_after(after)
        );
    }
    let hold = pd_here.difference(&scene);
    let peak = scene.tip.iter().fold(0.0_f64, |m, (_, v)| m.max(v.abs()));
    println!(
        "PD here vs the scene's PD: tip deflections differ by at most {hold:.2e} m ({:.2e} of the peak {peak:.3e} m)",
        hold / peak
    );
    // The zero-order hold at 1 kHz of a law the scene evaluates
    // continuously changes the tip by a small fraction of its peak, and
    // the slew ends at 90° within 1 mrad.
    let agree = hold <= 1e-2 * peak;
    let arrived = [&scene, &pd_here, &damped_here]
        .iter()
        .all(|s| (s.final_angle - FRAC_PI_2).abs() < 1e-3);
    if agree && arrived {
        Ok(())
    } else {
        Err(format!(
            "unexpected: hold agreement {agree}, slews arrived {arrived}"
        ))
    }
}

/// `cargo test` runs the example with its default gain.
#[cfg(test)]
mod tests {
    /// The PD law computed here every step agrees with the scene's own
    /// within 1 % of the tip's peak, and all three slews end at 90° within
    /// 1 mrad (the reference is a smooth step to π/2).
    #[test]
    fn the_controller_closes_the_loop() {
        super::run(None).unwrap();
    }
}
