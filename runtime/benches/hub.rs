//! What a torque-driven hub costs against the prescribed motion it
//! reproduces: the Kane beam (8 cubic-axial elements, the default measures)
//! spun up to 2 rad/s in 3 s, to 4 s, steps of 2 ms — once with the angle
//! prescribed, once on a hub (J_h = ρAL³/3) driven by the torque the
//! prescribed run required (plus J_h θ̈). Prints the wall time per step,
//! Newton iterations and factorizations per step of each (the best of three
//! runs, records every 0.01 s) and their ratio, measured in this run
//! (`cargo bench -p flexbeam --bench hub`).

use flexbeam::model::{HubSpec, ModelSpec};
use flexbeam::motion::{MotionProfile, Profile};
use flexbeam::simulate::{Outcome, RunOptions, RunResult, simulate};
use flexbeam_generated::{ElementKind, Fields};
use flexbeam_tests::support::cantilever_model;
use std::ops::ControlFlow;
use std::path::Path;

fn spin_up(dt: f64, every: f64) -> ModelSpec {
    let mut m = cantilever_model(Fields::Xy, ElementKind::CubicAxial, 6, 8, 10.0);
    let spin = Profile::SpinUp {
        final_value: 2.0,
        duration: 3.0,
    };
    m.motion.omega[2] = Some(spin.build(Path::new(".")).expect("valid profile"));
    m.solver.t_end = 4.0;
    m.solver.dt = dt;
    m.output.every = every;
    m
}

fn best_of_three(spec: &ModelSpec) -> RunResult {
    (0..3)
        .map(|_| {
            let r = simulate(spec, RunOptions::default(), &mut |_| {
                ControlFlow::Continue(())
            })
            .expect("model");
            assert_eq!(r.outcome, Outcome::Completed);
            r
        })
        .min_by(|a, b| a.wall_time.total_cmp(&b.wall_time))
        .expect("three runs")
}

fn main() {
    let dt = 2e-3;
    let prescribed = spin_up(dt, dt);
    let spin = prescribed.motion.omega[2].clone().expect("a spin");
    let s = &prescribed.segments[0];
    let inertia = s.section.rho_a * s.length.sample(0.0).value.powi(3) / 3.0;
    let (mut times, mut torque) = (Vec::new(), Vec::new());
    simulate(&prescribed, RunOptions::default(), &mut |r| {
        times.push(r.t);
        torque.push(r.joint_torque[2] + inertia * spin.sample(r.t).rate);
        ControlFlow::Continue(())
    })
    .expect("model");
    let mut hub = spin_up(dt, 0.01);
    hub.motion.omega = [None, None, None];
    hub.hub = Some(HubSpec {
        axis: 2,
        inertia,
        damping: 0.0,
        angle: 0.0,
        rate: 0.0,
        torque: Some(MotionProfile::from_table(&times, &torque).expect("a table")),
        control: None,
    });
    let rows = [
        ("prescribed angle", best_of_three(&spin_up(dt, 0.01))),
        ("torque-driven hub", best_of_three(&hub)),
    ];
    println!(
        "| run | unknowns | µs per step | Newton iterations per step | factorizations per step |"
    );
    println!("|---|---|---|---|---|");
    for (name, r) in &rows {
        let steps = r.counters.steps as f64;
        println!(
            "| {name} | {} | {:.1} | {:.2} | {:.2} |",
            r.unknowns,
            1e6 * r.wall_time / steps,
            r.counters.newton_iterations as f64 / steps,
            r.counters.factorizations as f64 / steps,
        );
    }
    println!(
        "hub / prescribed, wall time per step: {:.2}",
        rows[1].1.wall_time / rows[0].1.wall_time
    );
}
