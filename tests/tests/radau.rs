//! Radau IIA of order 5 (`solver.integrator = "radau5"`, docs/benchmarks.md):
//! exact on a linear mode to its stability function, fifth order on the
//! nonlinear spin-up, and the same solution as generalized-α refined on a
//! hub and on a deploying telescopic arm.
//!
//! Sources: the stability function of the three-stage Radau IIA method,
//! the (2, 3) Padé approximation of e^z,
//! `R(z) = (1 + 2z/5 + z²/20)/(1 − 3z/5 + 3z²/20 − z³/60)` (Hairer & Wanner,
//! *Solving ODEs II*, section IV.5, table 5.13); the order of the method
//! (5, ibid. section IV.5); and the project's own generalized-α, refined,
//! for the same equations.

use flexbeam::modal::modes;
use flexbeam::model::{IntegratorKind, ModelSpec};
use flexbeam::motion::Profile;
use flexbeam::simulate::{Outcome, Record, Simulation};
use flexbeam::solve::{Step, Stepper};
use flexbeam_generated::{
    ElementKind, Fields, XyCubicAxialSecondOrderO2, XyCubicAxialSmallStrainO4,
};
use flexbeam_tests::support::{cantilever_model, kane_section, run_records, simulate_records};
use nalgebra::Complex;

/// `R(z)` of three-stage Radau IIA.
fn stability(z: Complex<f64>) -> Complex<f64> {
    let one = Complex::new(1.0, 0.0);
    (one + z * 0.4 + z * z / 20.0) / (one - z * 0.6 + z * z * 0.15 - z * z * z / 60.0)
}

/// The linear Kane cantilever (8 cubic-axial elements, order 2) released at
/// rest from its first bending mode (1 cm at the tip), 16 steps per period
/// over 10 periods, a record every step. In the mode the state is a
/// two-dimensional linear system whose step map has the eigenvalues
/// `R(±iωh)`, so the tip after n steps is `Re(R(iωh)ⁿ)` times its start
/// and the energy `|R(iωh)|²ⁿ` times its start, exactly (the step map is
/// normal in (ωq, q̇)): checked to the Newton tolerance. Measured: the tip
/// within 5.3e-12 of the amplitude, the energy ratio within 4.1e-13; the
/// numerical damping over the 10 periods, 1 − |R|³²⁰ = 1.6e-4, and the
/// period error +8.7e-8 at ωh = 0.39.
#[test]
fn a_linear_mode_turns_by_the_stability_function() {
    let mut spec = cantilever_model(Fields::Xy, ElementKind::CubicAxial, 2, 8, 10.0);
    spec.segments[0].section = kane_section();
    let mode = modes(&spec, 0.0, 1).expect("modes").modes[0].clone();
    let omega = mode.omega;
    let steps_per_period = 16.0;
    let h = std::f64::consts::TAU / omega / steps_per_period;
    spec.solver.integrator = IntegratorKind::Radau5;
    spec.solver.dt = h;
    spec.solver.t_end = 10.0 * steps_per_period * h;
    spec.solver.newton_tolerance = 1e-12;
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
/// steps `h`, every record at 0.1 s, through the public run.
fn spin_up(integrator: IntegratorKind, h: f64) -> Vec<Record> {
    let (result, rows) = simulate_records(&spin_up_model(integrator, h, 15.0));
    assert_eq!(result.outcome, Outcome::Completed, "{integrator:?} h = {h}");
    rows
}

/// The model of [`spin_up`], spun up in `duration` seconds.
fn spin_up_model(integrator: IntegratorKind, h: f64, duration: f64) -> ModelSpec {
    let mut spec = cantilever_model(Fields::Xy, ElementKind::CubicAxial, 4, 8, 10.0);
    spec.segments[0].section = kane_section();
    let spin = Profile::SpinUp {
        final_value: 4.0,
        duration,
    };
    spec.motion.omega[2] = Some(
        spin.build(std::path::Path::new("."))
            .expect("valid profile"),
    );
    spec.solver.integrator = integrator;
    spec.solver.dt = h;
    spec.solver.t_end = 20.0;
    // Fixed steps iterate to the Newton tolerance: its default (1e-10 of
    // the unknowns, 1e-9 m) leaves about 1e-7 of the peak over the run's
    // 3200 steps at h = 0.00625 s, which would hide the order.
    spec.solver.newton_tolerance = 1e-13;
    spec.output.every = 0.1;
    spec
}

/// `1.2e-6, …`.
fn listed(values: &[f64]) -> String {
    let all: Vec<String> = values.iter().map(|v| format!("{v:.2e}")).collect();
    all.join(", ")
}

/// Largest difference of the tip's lateral displacement over its peak.
fn deviation(a: &[Record], b: &[Record]) -> f64 {
    assert_eq!(a.len(), b.len());
    let peak = b.iter().map(|r| r.tip[1].abs()).fold(0.0, f64::max);
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            assert!((x.t - y.t).abs() < 1e-9);
            (x.tip[1] - y.tip[1]).abs()
        })
        .fold(0.0, f64::max)
        / peak
}

/// Source: the method's orders (Hairer & Wanner, *Solving ODEs II*: 5 on
/// smooth problems, the stage order plus one, 4, on stiff ones, sections
/// IV.5 and VI.7) and generalized-α (order 2) refined. The beam's axial
/// modes (EA = 2.8e7 N, 760 rad/s and up against ωh ≈ 0.4 for the bending
/// mode at h = 0.1 s) make the spin-up stiff: the tip deviation from Radau
/// at h = 0.00625 s falls at an observed order near 4, and generalized-α
/// converges to the same solution at its second order. Measured: Radau
/// h = 0.1, 0.05, 0.025 s: 1.5e-6, 1.4e-7, 9.3e-9 (orders 3.4, 3.9);
/// generalized-α dt = 2e-3, 1e-3 s: 3.0e-6, 7.6e-7 (order 2.0).
#[test]
fn the_spin_up_converges_at_the_stiff_order() {
    let reference = spin_up(IntegratorKind::Radau5, 0.00625);
    let errors: Vec<f64> = [0.1, 0.05, 0.025]
        .iter()
        .map(|h| deviation(&spin_up(IntegratorKind::Radau5, *h), &reference))
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    let alpha: Vec<f64> = [2e-3, 1e-3]
        .iter()
        .map(|h| deviation(&spin_up(IntegratorKind::GeneralizedAlpha, *h), &reference))
        .collect();
    let alpha_order = (alpha[0] / alpha[1]).log2();
    eprintln!(
        "Radau h = 0.1, 0.05, 0.025: {}, orders {orders:.2?}; generalized-α dt = 2e-3, 1e-3: {}, order {alpha_order:.2}",
        listed(&errors),
        listed(&alpha)
    );
    assert!(orders.iter().all(|p| *p > 3.2), "{orders:?}");
    assert!(errors[2] < 3e-8, "{errors:?}");
    assert!((alpha_order - 2.0).abs() < 0.3, "{alpha:?}");
}

/// The spin-up ending at Ts = 15.05 s, between the fixed steps' grid
/// points: every step, fixed (h = 0.1 and 0.05 s) and adaptive, ends at Ts,
/// where the profile's jerk jumps (Dormand-Prince on a spin-up of 50.5 ms),
/// and the fixed steps keep the order of
/// the on-grid spin-up above. Source: the method's stiff order 4 (Hairer &
/// Wanner, as above) against Radau at h = 0.00625 s (2408 steps to Ts).
/// Measured: 1.53e-6 and 1.45e-7 at h = 0.1, 0.05 s (order 3.40), the
/// figures of the spin-up on its grid.
#[test]
fn steps_end_at_a_breakpoint_between_grid_points() {
    let duration = 15.05;
    let ends = |spec: &ModelSpec| {
        let mut stepper = Stepper::of::<XyCubicAxialSmallStrainO4>(spec).expect("model");
        stepper.initialize(spec.initial).expect("initial state");
        let mut ends = Vec::new();
        loop {
            match stepper.step().expect("a step") {
                Step::Accepted { to, .. } => ends.push(to),
                Step::Rejected { .. } => {}
                Step::AtStopTime => break,
            }
        }
        ends
    };
    let fixed = ends(&spin_up_model(IntegratorKind::Radau5, 0.1, duration));
    assert!(
        fixed.contains(&duration),
        "fixed steps: no step ends at {duration} s"
    );
    // The grid starts anew at the breakpoint.
    let after = fixed.iter().position(|t| *t == duration).unwrap();
    assert!(
        (fixed[after + 1] - (duration + 0.1)).abs() < 1e-9,
        "{:?}",
        &fixed[after..]
    );
    let mut adaptive = spin_up_model(IntegratorKind::Radau5, 0.01, duration);
    adaptive.solver.adaptive = true;
    adaptive.solver.tolerance = 1e-6;
    assert!(
        ends(&adaptive).contains(&duration),
        "adaptive steps: no step ends at {duration} s"
    );
    // Dormand-Prince steps at its stability limit (about 5e-5 s here): a
    // spin-up of 50.5 ms shows its breakpoint in a thousand steps.
    let mut explicit = spin_up_model(IntegratorKind::RungeKutta45, 1e-5, 0.0505);
    explicit.solver.t_end = 0.06;
    explicit.solver.tolerance = 1e-6;
    assert!(
        ends(&explicit).contains(&0.0505),
        "rk45: no step ends at 0.0505 s"
    );
    let run = |h: f64| {
        let (result, rows) = simulate_records(&spin_up_model(IntegratorKind::Radau5, h, duration));
        assert_eq!(result.outcome, Outcome::Completed, "h = {h}");
        rows
    };
    let reference = run(0.00625);
    let errors = [
        deviation(&run(0.1), &reference),
        deviation(&run(0.05), &reference),
    ];
    let order = (errors[0] / errors[1]).log2();
    eprintln!(
        "Ts = {duration} s: Radau h = 0.1, 0.05: {}, order {order:.2}",
        listed(&errors)
    );
    assert!(order > 3.2, "{errors:?}");
    assert!(errors[1] < 1e-6, "{errors:?}");
}

/// A scene on Radau and on generalized-α at a fine step, through the
/// public run: the largest difference of `column` (a record's value) over
/// its peak.
fn against_alpha(mut spec: ModelSpec, h: f64, dt: f64, column: fn(&Record) -> f64) -> f64 {
    spec.solver.integrator = IntegratorKind::GeneralizedAlpha;
    spec.solver.dt = dt;
    let (fine_result, fine) = simulate_records(&spec);
    assert_eq!(fine_result.outcome, Outcome::Completed);
    spec.solver.integrator = IntegratorKind::Radau5;
    spec.solver.dt = h;
    let (result, radau) = simulate_records(&spec);
    assert_eq!(result.outcome, Outcome::Completed);
    let peak = fine.iter().map(|r| column(r).abs()).fold(0.0, f64::max);
    radau
        .iter()
        .zip(&fine)
        .map(|(a, b)| (column(a) - column(b)).abs())
        .fold(0.0, f64::max)
        / peak
}

/// Source: generalized-α refined (its error at the step used, about 1e-7
/// here, is below the bounds). With a torque-driven hub (the state-dependent
/// mass of the hub coupling: the shipped robot arm's PD slew) and with a
/// deploying telescopic arm (the flow terms of a varying length, the shipped
/// scene), Radau at a step 40 to 50 times larger gives the same hub angle
/// and tip history. Measured: robot arm hub angle 1.4e-8 of its peak at
/// h = 0.01 s; telescopic arm tip 5.1e-7 at h = 0.02 s.
#[test]
fn radau_agrees_with_generalized_alpha_on_a_hub_and_a_deploying_arm() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let load = |name: &str, overrides: &[(&str, &str)]| {
        flexbeam::load_scene(&root.join("scenes").join(name), overrides).expect(name)
    };
    let arm = load("robot-arm.toml", &[("solver.t_end", "3.0")]);
    let hub = against_alpha(arm, 0.01, 2.5e-4, |r| r.hub.expect("a hub")[0]);
    let telescope = load("telescopic-arm-deploy.toml", &[]);
    let tip = against_alpha(telescope, 0.02, 2.5e-4, |r| r.tip[1]);
    eprintln!("robot arm hub angle {hub:.1e}, telescopic arm tip {tip:.1e}");
    assert!(hub < 1e-5, "{hub:e}");
    assert!(tip < 1e-5, "{tip:e}");
}
