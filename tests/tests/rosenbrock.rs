//! RODAS4 (`solver.integrator = "rodas4"`, docs/benchmarks.md): exact on a
//! linear mode to its stability function, fourth order on the nonlinear
//! spin-up with every output column, adaptive steps that end at the
//! spin-up's breakpoint, and the same solution as generalized-α refined on
//! a hub and on a deploying telescopic arm.
//!
//! Sources: the stability function of RODAS4 from its coefficients
//! (`flexbeam::solve::rosenbrock::stability`, checked against the order
//! conditions in the runtime's unit tests; Hairer & Wanner, *Solving ODEs
//! II*, sections IV.7 and VI.4); the method's order (4, ibid.); Radau IIA
//! of order 5 and the project's generalized-α, refined, for the same
//! equations.

use flexbeam::modal::modes;
use flexbeam::model::{IntegratorKind, ModelSpec};
use flexbeam::motion::Profile;
use flexbeam::simulate::{Outcome, Record, Simulation};
use flexbeam::solve::rosenbrock::stability;
use flexbeam::solve::{Step, Stepper};
use flexbeam::system::{Assembly, BeamSystem, MotionRateScratch};
use flexbeam_generated::{
    ElementKind, Fields, XyCubicAxialSecondOrderO2, XyCubicAxialSmallStrainO4,
};
use flexbeam_tests::support::{
    cantilever_model, kane_section, load_scene, run_records, simulate_records,
};
use nalgebra::Complex;

/// The linear Kane cantilever (8 cubic-axial elements, order 2) released at
/// rest from its first bending mode (1 cm at the tip), 16 steps per period
/// over 10 periods, a record every step. In the mode the state is a
/// two-dimensional linear system whose step map has the eigenvalues
/// `R(±iωh)` (for a constant mass the acceleration, an algebraic unknown of
/// the method, cancels from the displacement and velocity increments; see
/// the module documentation of `solve::rosenbrock`), so the tip after n
/// steps is `Re(R(iωh)ⁿ)` times its start and the energy `|R(iωh)|²ⁿ` times
/// its start. Measured: the tip within 6.0e-12 of the amplitude, the
/// energy ratio within 6.8e-13; the numerical damping over the 10 periods
/// 1 − |R|³²⁰ = 9.7e-5 and the period error +1.7e-5 at ωh = 0.39.
#[test]
fn a_linear_mode_turns_by_the_stability_function() {
    let mut spec = cantilever_model(Fields::Xy, ElementKind::CubicAxial, 2, 8, 10.0);
    spec.segments[0].section = kane_section();
    let mode = modes(&spec, 0.0, 1).expect("modes").modes[0].clone();
    let omega = mode.omega;
    let steps_per_period = 16.0;
    let h = std::f64::consts::TAU / omega / steps_per_period;
    spec.solver.integrator = IntegratorKind::Rodas4;
    spec.solver.dt = h;
    spec.solver.t_end = 10.0 * steps_per_period * h;
    spec.output.every = h;
    let mut sim = Simulation::of::<XyCubicAxialSecondOrderO2>(&spec).expect("model");
    let tip = sim
        .system()
        .mesh()
        .tip_unknown(flexbeam_generated::Field::V, 0)
        .unwrap();
    let scale = 0.01 / mode.shape[tip];
    let q0: Vec<f64> = mode.shape.iter().map(|x| x * scale).collect();
    sim.set_state(&q0, &vec![0.0; q0.len()]).expect("state");
    let (outcome, rows) = run_records(&mut sim, h);
    assert_eq!(outcome, Outcome::Completed);
    assert_eq!(rows.len(), 161);
    // A linear model with constant matrices: one factorization for the
    // run, and one of the mass for the consistent initial acceleration.
    assert_eq!(sim.counters().factorizations, 2, "{:?}", sim.counters());
    let r = stability(Complex::new(0.0, omega * h));
    let e0 = rows[0].kinetic_energy + rows[0].strain_energy;
    let (mut tip_error, mut energy_error) = (0.0f64, 0.0f64);
    for (n, row) in rows.iter().enumerate() {
        let rn = r.powu(n as u32);
        tip_error = tip_error.max((row.tip[1] - 0.01 * rn.re).abs() / 0.01);
        let energy = row.kinetic_energy + row.strain_energy;
        energy_error = energy_error.max((energy / e0 - rn.norm_sqr()).abs());
    }
    let steps = rows.len() as u32 - 1;
    eprintln!(
        "ωh = {:.3}: tip {tip_error:.1e} of the amplitude, energy ratio {energy_error:.1e}; damping over 10 periods {:.2e}, period error {:+.2e}",
        omega * h,
        1.0 - r.norm_sqr().powi(steps as i32),
        omega * h / r.arg() - 1.0
    );
    assert!(tip_error < 1e-9, "{tip_error:e}");
    assert!(energy_error < 1e-9, "{energy_error:e}");
}

/// The Kane spin-up (10 m, 8 cubic-axial elements, the small-strain
/// measures at order 4, spun to 4 rad/s in 15 s, to t = 20 s) at fixed
/// steps `h` (or adaptive from `h` at `tolerance`), every record at 0.1 s,
/// through the public run.
fn spin_up_model(integrator: IntegratorKind, h: f64) -> ModelSpec {
    let mut spec = cantilever_model(Fields::Xy, ElementKind::CubicAxial, 4, 8, 10.0);
    spec.segments[0].section = kane_section();
    let spin = Profile::SpinUp {
        final_value: 4.0,
        duration: 15.0,
    };
    spec.motion.omega[2] = Some(
        spin.build(std::path::Path::new("."))
            .expect("valid profile"),
    );
    spec.solver.integrator = integrator;
    spec.solver.dt = h;
    spec.solver.t_end = 20.0;
    // The reference's fixed Radau steps iterate to a tight Newton tolerance
    // (as in tests/tests/radau.rs); RODAS4 has no Newton iteration.
    spec.solver.newton_tolerance = 1e-13;
    spec.output.every = 0.1;
    spec
}

fn spin_up(integrator: IntegratorKind, h: f64) -> Vec<Record> {
    let spec = spin_up_model(integrator, h);
    let (result, rows) = simulate_records(&spec);
    assert_eq!(result.outcome, Outcome::Completed, "{integrator:?} h = {h}");
    rows
}

/// `1.2e-6, …`.
fn listed(values: &[f64]) -> String {
    let all: Vec<String> = values.iter().map(|v| format!("{v:.2e}")).collect();
    all.join(", ")
}

/// For every output column of a record (time excluded), the largest
/// difference of `a` from `b` over the peak of `b`'s column (0 for a
/// column that is zero throughout `b`, e.g. the plane's absent fields), with
/// its name.
fn column_deviations(a: &[Record], b: &[Record]) -> Vec<(&'static str, f64)> {
    assert_eq!(a.len(), b.len());
    let (va, vb): (Vec<Vec<f64>>, Vec<Vec<f64>>) = (
        a.iter().map(Record::values).collect(),
        b.iter().map(Record::values).collect(),
    );
    Record::COLUMNS
        .iter()
        .enumerate()
        .skip(1)
        .map(|(c, name)| {
            let peak = vb.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
            let diff = va
                .iter()
                .zip(&vb)
                .map(|(x, y)| {
                    assert!((x[0] - y[0]).abs() < 1e-9);
                    (x[c] - y[c]).abs()
                })
                .fold(0.0, f64::max);
            (*name, if peak > 0.0 { diff / peak } else { diff })
        })
        .collect()
}

/// The largest difference of the tip's lateral displacement over its peak.
fn deviation(a: &[Record], b: &[Record]) -> f64 {
    column_deviations(a, b)
        .into_iter()
        .find(|(name, _)| *name == "tip_v")
        .expect("a tip_v column")
        .1
}

/// Source: the method's order (4, Hairer & Wanner, *Solving ODEs II*,
/// section VI.4) and Radau IIA (order 5) refined as the reference. The
/// axial modes (760 rad/s and up) make the spin-up stiff; RODAS4 is
/// L-stable and stiffly accurate. The tip deviation from Radau at
/// h = 0.00625 s falls at an observed order near 4 (tested loosely, > 3.2),
/// and at h = 0.025 s every output column (the root axial force, which
/// carries the damped axial vibration, included) is within 1e-5 of the
/// reference's peak. Measured: RODAS4 h = 0.1, 0.05, 0.025 s: tip
/// 1.5e-5, 9.3e-7, 6.3e-8 (orders 3.98, 3.88); at 0.025 s the largest
/// column deviations 1.8e-6 (root axial force) and 1.2e-6 (kinetic
/// energy), the others below 3e-7.
#[test]
fn the_spin_up_converges_at_fourth_order_in_every_column() {
    let reference = spin_up(IntegratorKind::Radau5, 0.00625);
    let runs: Vec<Vec<Record>> = [0.1, 0.05, 0.025]
        .iter()
        .map(|h| spin_up(IntegratorKind::Rodas4, *h))
        .collect();
    let errors: Vec<f64> = runs.iter().map(|r| deviation(r, &reference)).collect();
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    let columns = column_deviations(&runs[2], &reference);
    let shown: Vec<String> = columns
        .iter()
        .map(|(name, d)| format!("{name} {d:.1e}"))
        .collect();
    eprintln!(
        "RODAS4 h = 0.1, 0.05, 0.025: tip {}, orders {orders:.2?}; columns at 0.025: {}",
        listed(&errors),
        shown.join(", ")
    );
    assert!(orders.iter().all(|p| *p > 3.2), "{orders:?}");
    assert!(errors[2] < 1e-7, "{errors:?}");
    for (name, d) in &columns {
        assert!(*d < 1e-5, "{name}: {d:e}");
    }
}

/// Adaptive RODAS4 on the spin-up ends a step exactly at the spin-up's end
/// (t = 15 s, where the jerk jumps), and its error against the reference
/// falls with the tolerance: by more than 10 over a factor 100 (the local
/// error is controlled, the global one follows it about proportionally).
/// Source: Radau IIA refined (as above). Measured: tolerance 1e-6, 1e-8:
/// tip deviation 3.6e-4 in 94 steps, 4.1e-6 in 256 (the absolute
/// tolerance is tol × 10 m).
#[test]
fn adaptive_steps_end_at_the_breakpoint_and_follow_the_tolerance() {
    let adaptive = |tolerance: f64| {
        let mut spec = spin_up_model(IntegratorKind::Rodas4, 0.01);
        spec.solver.adaptive = true;
        spec.solver.tolerance = tolerance;
        spec
    };
    let spec = adaptive(1e-6);
    let mut stepper = Stepper::of::<XyCubicAxialSmallStrainO4>(&spec).expect("model");
    stepper.initialize(spec.initial).expect("initial state");
    let mut ends = Vec::new();
    loop {
        match stepper.step().expect("a step") {
            Step::Accepted { to, .. } => ends.push(to),
            Step::Rejected { .. } => {}
            Step::AtStopTime => break,
        }
    }
    assert!(ends.contains(&15.0), "no step ends at 15 s");
    let reference = spin_up(IntegratorKind::Radau5, 0.00625);
    let errors: Vec<(f64, u64)> = [1e-6, 1e-8]
        .iter()
        .map(|tol| {
            let (result, rows) = simulate_records(&adaptive(*tol));
            assert_eq!(result.outcome, Outcome::Completed);
            (deviation(&rows, &reference), result.counters.steps)
        })
        .collect();
    eprintln!("adaptive RODAS4, tolerance 1e-6, 1e-8: tip (deviation, steps) {errors:?}");
    assert!(errors[0].0 > 10.0 * errors[1].0, "{errors:?}");
    assert!(errors[1].0 < 1e-4, "{errors:?}");
}

/// A scene on RODAS4 and on generalized-α at a fine step, through the
/// public run: the largest difference of `column` over its peak.
fn against_alpha(mut spec: ModelSpec, h: f64, dt: f64, column: fn(&Record) -> f64) -> f64 {
    spec.solver.integrator = IntegratorKind::GeneralizedAlpha;
    spec.solver.dt = dt;
    let (fine_result, fine) = simulate_records(&spec);
    assert_eq!(fine_result.outcome, Outcome::Completed);
    spec.solver.integrator = IntegratorKind::Rodas4;
    spec.solver.dt = h;
    let (result, rodas) = simulate_records(&spec);
    assert_eq!(result.outcome, Outcome::Completed);
    let peak = fine.iter().map(|r| column(r).abs()).fold(0.0, f64::max);
    rodas
        .iter()
        .zip(&fine)
        .map(|(a, b)| (column(a) - column(b)).abs())
        .fold(0.0, f64::max)
        / peak
}

/// Source: generalized-α refined (its error at the step used, about 1e-7
/// here, is below the bounds). With a torque-driven hub (the state-dependent
/// mass of the hub coupling, the shipped robot arm's PD slew) and with a
/// deploying telescopic arm (a time-dependent mass and the flow terms of a
/// varying length, whose time derivative the method takes by differences),
/// RODAS4 at a step 40 to 80 times larger gives the same hub angle and tip
/// history. Measured: robot arm hub angle 1.6e-7 of its peak at h = 0.01 s;
/// telescopic arm tip 6.8e-7 at h = 0.02 s.
#[test]
fn rodas4_agrees_with_generalized_alpha_on_a_hub_and_a_deploying_arm() {
    let arm = load_scene("robot-arm.toml", &[("solver.t_end", "3.0")]);
    let hub = against_alpha(arm, 0.01, 2.5e-4, |r| r.hub.expect("a hub")[0]);
    let telescope = load_scene("telescopic-arm-deploy.toml", &[]);
    let tip = against_alpha(telescope, 0.02, 2.5e-4, |r| r.tip[1]);
    eprintln!("robot arm hub angle {hub:.1e}, telescopic arm tip {tip:.1e}");
    assert!(hub < 1e-5, "{hub:e}");
    assert!(tip < 1e-5, "{tip:e}");
}

/// The residual at a fixed state and time `t`, with the parts assembled
/// at `t`.
fn residual_at(system: &mut BeamSystem, t: f64, (q, v, a): (&[f64], &[f64], &[f64])) -> Vec<f64> {
    let mut parts = system.new_parts();
    system.assemble(t, &mut parts, Assembly::Everything);
    system.set_time(t);
    let mut r = vec![0.0; q.len()];
    system.residual(&parts, q, v, a, &mut r);
    r
}

/// Source: the definition of the derivative. On the spin-up (a tip mass
/// and turning gravity added, so that every motion input moves) the exact
/// `∂r/∂t` at a fixed state, from the generated derivatives by the motion
/// inputs and the profile's exact derivatives, is the central difference
/// of the residual in time to its truncation and rounding (relative
/// 1e-6 of its largest entry at δ = 1e-4 s). Measured: 4.1e-9.
#[test]
fn the_exact_time_derivative_is_the_difference_of_the_residual() {
    let mut spec = spin_up_model(IntegratorKind::Rodas4, 0.05);
    spec.tip_mass = 2.0;
    spec.motion.gravity = [0.0, -9.81, 0.0];
    let mut system = BeamSystem::of::<XyCubicAxialSmallStrainO4>(&spec).expect("model");
    let n = system.unknowns();
    let wave =
        |k: f64| -> Vec<f64> { (0..n).map(|i| 1e-2 * (k + 0.37 * i as f64).sin()).collect() };
    let (q, v, a) = (wave(1.0), wave(2.0), wave(3.0));
    let t = 7.3;
    let delta = 1e-4;
    let plus = residual_at(&mut system, t + delta, (&q, &v, &a));
    let minus = residual_at(&mut system, t - delta, (&q, &v, &a));
    let difference: Vec<f64> = plus
        .iter()
        .zip(&minus)
        .map(|(p, m)| (p - m) / (2.0 * delta))
        .collect();
    let _ = residual_at(&mut system, t, (&q, &v, &a));
    let rate = system
        .motion_rate(t)
        .expect("an exact rate for the spin-up");
    let mut exact = vec![0.0; n];
    let mut scratch = MotionRateScratch::new(system.element_unknowns());
    system.add_motion_rate(&q, &v, &rate, &mut exact, &mut scratch);
    let peak = exact.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let error = exact
        .iter()
        .zip(&difference)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / peak;
    eprintln!("exact ∂r/∂t against the central difference: {error:.1e} of its peak {peak:.3e}");
    assert!(peak > 0.0);
    assert!(error < 1e-6, "{error:e}");
}
