//! The torque-driven hub (docs/hub.md): the joint angle as an unknown.
//!
//! Sources: the equations themselves, two ways. A prescribed spin-up's joint
//! torque, fed back as the hub's torque, reproduces the prescribed motion
//! (the hub row is the moment balance the prescribed run's joint torque
//! comes from); and a free hub conserves the total energy and the angular
//! momentum about its axis (no gravity, no damping), both to the
//! integrator's accuracy, shown falling with the step.

use flexbeam::modal::{ModeKind, modes, state_space};
use flexbeam::model::{HubControl, HubSpec, ModelSpec};
use flexbeam::motion::{MotionProfile, Profile};
use flexbeam::simulate::{Outcome, Record, RunOptions, simulate};
use flexbeam::solve::{Step, Stepper};
use flexbeam_generated::{ElementKind, Fields, XyCubicAxialSmallStrainO6};
use flexbeam_tests::reference::hub_arm;
use flexbeam_tests::support::{cantilever_model, unit_beam};
use nalgebra::{Complex, DMatrix, DVector};
use std::ops::ControlFlow;
use std::path::Path;

/// The Kane beam (10 m, 8 cubic-axial elements, the default measures) on a
/// joint spun up about z to `final_spin` in `duration` s, to `t_end`, steps
/// of `dt`, a record every step.
fn spun_beam(final_spin: f64, duration: f64, t_end: f64, dt: f64) -> ModelSpec {
    let mut m = cantilever_model(Fields::Xy, ElementKind::CubicAxial, 6, 8, 10.0);
    let spin = Profile::SpinUp {
        final_value: final_spin,
        duration,
    };
    m.motion.omega[2] = Some(spin.build(Path::new(".")).expect("valid profile"));
    m.solver.t_end = t_end;
    m.solver.dt = dt;
    m.output.every = dt;
    m
}

fn run(spec: &ModelSpec) -> Vec<Record> {
    let mut records = Vec::new();
    let result = simulate(spec, RunOptions::default(), &mut |r| {
        records.push(*r);
        ControlFlow::Continue(())
    })
    .expect("model");
    assert_eq!(result.outcome, Outcome::Completed, "{}", spec.title);
    records
}

/// The beam's inertia about the joint axis, `ρA L³/3`.
fn beam_inertia(spec: &ModelSpec) -> f64 {
    let s = &spec.segments[0];
    let l = s.length.sample(0.0).value;
    s.section.rho_a * l.powi(3) / 3.0
}

/// The same beam on a free hub of inertia `inertia` about z driven by
/// `torque`, starting at rest.
fn on_hub(spec: &ModelSpec, inertia: f64, torque: MotionProfile) -> ModelSpec {
    let mut m = spec.clone();
    m.motion.omega = [None, None, None];
    m.hub = Some(HubSpec {
        axis: 2,
        inertia,
        damping: 0.0,
        angle: 0.0,
        rate: 0.0,
        torque: Some(torque),
        control: None,
    });
    m
}

/// Round trip: the largest differences of the hub angle (rad) and of the
/// tip's lateral deflection (over its peak) between a prescribed spin about
/// z (`prescribed`, a record every step) and a hub of inertia `inertia`
/// driven by the torque it required plus `J_h θ̈`.
fn round_trip(prescribed: &ModelSpec, inertia: f64) -> [f64; 2] {
    let reference = run(prescribed);
    let spin = prescribed.motion.omega[2].clone().expect("a spin");
    let times: Vec<f64> = reference.iter().map(|r| r.t).collect();
    let torque: Vec<f64> = reference
        .iter()
        .map(|r| r.joint_torque[2] + inertia * spin.sample(r.t).rate)
        .collect();
    let profile = MotionProfile::from_table(&times, &torque).expect("a table");
    let hub = run(&on_hub(prescribed, inertia, profile));
    assert_eq!(hub.len(), reference.len());
    let peak = reference.iter().map(|r| r.tip[1].abs()).fold(0.0, f64::max);
    let mut angle: f64 = 0.0;
    let mut tip: f64 = 0.0;
    for (a, b) in reference.iter().zip(&hub) {
        let state = b.hub.expect("hub columns");
        angle = angle.max((state[0] - spin.integral(a.t)).abs());
        tip = tip.max((a.tip[1] - b.tip[1]).abs() / peak);
    }
    eprintln!(
        "{}, dt = {}: hub angle {angle:.2e} rad, tip v {tip:.2e} of its peak {peak:.3} m",
        prescribed.title, prescribed.solver.dt
    );
    [angle, tip]
}

/// The hub driven by the torque a prescribed spin-up required reproduces
/// it, to the integrator's error (second order in the step).
#[test]
fn a_hub_driven_by_the_required_torque_follows_the_prescribed_motion() {
    let kane = |dt| spun_beam(2.0, 3.0, 4.0, dt);
    let inertia = beam_inertia(&kane(1e-3));
    let coarse = round_trip(&kane(4e-3), inertia);
    let fine = round_trip(&kane(2e-3), inertia);
    for k in 0..2 {
        assert!(fine[k] < coarse[k] / 3.0, "{coarse:?} → {fine:?}");
    }
    assert!(fine[0] < 1e-4 && fine[1] < 1e-3, "{fine:?}");
}

/// The same for the telescopic arm deploying its second tube (1 → 4 m in
/// 2..10 s) while spun up: the sliding material's flow terms at the hub's
/// motion, on a hub of 10 kg m².
#[test]
fn a_hub_follows_a_deploying_arm_prescribed_spin() {
    let deploy = |dt: f64| {
        let dt_text = dt.to_string();
        let mut m = flexbeam_tests::support::load_scene(
            "telescopic-arm-deploy.toml",
            &[
                ("solver.t_end", "10"),
                ("solver.dt", &dt_text),
                ("output.every", &dt_text),
            ],
        );
        m.title = "deploying arm".into();
        m
    };
    let coarse = round_trip(&deploy(4e-3), 10.0);
    let fine = round_trip(&deploy(2e-3), 10.0);
    for k in 0..2 {
        assert!(fine[k] < coarse[k] / 3.0, "{coarse:?} → {fine:?}");
    }
    assert!(fine[0] < 1e-4 && fine[1] < 1e-3, "{fine:?}");
}

/// Energy and angular momentum of a free hub after a torque pulse, over
/// the free run: their largest changes (relative to their values after
/// the pulse) at step `dt`, trapezoidal rule (ρ∞ = 1).
fn free_run(dt: f64) -> [f64; 2] {
    let mut spec = spun_beam(0.0, 1.0, 12.0, dt);
    spec.motion.omega = [None, None, None];
    spec.solver.rho_inf = 1.0;
    let pulse = Profile::SmoothStep {
        from: 2000.0,
        to: 0.0,
        start: 0.5,
        duration: 0.5,
    }
    .build(Path::new("."))
    .expect("valid profile");
    let inertia = beam_inertia(&spec);
    let spec = on_hub(&spec, inertia, pulse);
    let mut stepper = Stepper::of::<XyCubicAxialSmallStrainO6>(&spec).expect("model");
    stepper.initialize(spec.initial).expect("initial state");
    let hub = stepper.system().hub_index().expect("a hub");
    let mut first: Option<([f64; 3], f64)> = None;
    let mut drift = [0.0f64; 2];
    let mut peak_rate = 0.0f64;
    loop {
        match stepper.step().expect("the free run") {
            Step::AtStopTime => break,
            Step::Rejected { .. } => continue,
            Step::Accepted { to, .. } => {
                let s = stepper.state().clone();
                peak_rate = peak_rate.max(s.q_dot[hub].abs());
                if to < 1.0 - 1e-9 {
                    continue;
                }
                let (momentum, kinetic) = stepper.system().momentum(&s.q, &s.q_dot);
                let energy = kinetic + stepper.system().strain_energy(&s.q);
                let (m0, e0) = *first.get_or_insert((momentum, energy));
                drift[0] = drift[0].max((energy - e0).abs() / e0);
                drift[1] = drift[1].max((momentum[2] - m0[2]).abs() / m0[2].abs());
            }
        }
    }
    eprintln!(
        "dt = {dt}: energy {:.2e}, angular momentum {:.2e} (peak hub rate {peak_rate:.3} rad/s)",
        drift[0], drift[1]
    );
    drift
}

/// With no torque after the pulse, no damping and no gravity, the total
/// energy (hub and beam) and the angular momentum about the hub's axis stay
/// constant to the integrator's accuracy.
#[test]
fn a_free_hub_conserves_energy_and_angular_momentum() {
    let coarse = free_run(4e-3);
    let fine = free_run(2e-3);
    for k in 0..2 {
        assert!(
            fine[k] < 1e-4 && fine[k] < coarse[k] / 3.0,
            "{coarse:?} → {fine:?}"
        );
    }
}

/// The shipped `scenes/robot-arm.toml`: the PD slew brings the hub to 90°,
/// and the hub follows the rigid arm's closed loop (the same gains on the
/// total inertia J_h + ρAL³/3 + m_p L², integrated here by RK4) up to the
/// link's flexibility, whose first mode (15.5 rad/s) lies five times above
/// the loop's 3 rad/s. Measured: the hub within 1.3e-2 rad of the rigid
/// loop (the arm's vibration, 0.8 % of the slew), 5.4e-4 rad from the
/// target at 5 s.
#[test]
fn the_shipped_robot_arm_slews_through_ninety_degrees() {
    let spec = flexbeam_tests::support::load_scene("robot-arm.toml", &[]);
    let hub = spec.hub.clone().expect("a hub");
    let control = hub.control.clone().expect("a PD law");
    let records = run(&spec);
    let total = hub.inertia + beam_inertia(&spec) + spec.tip_mass * 1.0f64.powi(2);
    // The rigid loop: J θ̈ = k_p(θ_ref − θ) + k_d(θ̇_ref − θ̇).
    let rigid = |t: f64, x: [f64; 2]| {
        let r = control.angle.sample(t);
        [
            x[1],
            (control.kp * (r.value - x[0]) + control.kd * (r.rate - x[1])) / total,
        ]
    };
    let (mut x, mut t, h) = ([0.0f64, 0.0], 0.0, 1e-3);
    let mut largest: f64 = 0.0;
    let mut k = 0;
    for r in &records {
        while t < r.t - 1e-12 {
            let k1 = rigid(t, x);
            let k2 = rigid(
                t + h / 2.0,
                [x[0] + h / 2.0 * k1[0], x[1] + h / 2.0 * k1[1]],
            );
            let k3 = rigid(
                t + h / 2.0,
                [x[0] + h / 2.0 * k2[0], x[1] + h / 2.0 * k2[1]],
            );
            let k4 = rigid(t + h, [x[0] + h * k3[0], x[1] + h * k3[1]]);
            for i in 0..2 {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            t += h;
        }
        largest = largest.max((r.hub.expect("hub columns")[0] - x[0]).abs());
        k += 1;
    }
    let last = records.last().expect("records").hub.expect("hub columns");
    let target = std::f64::consts::FRAC_PI_2;
    eprintln!(
        "{k} records: final hub angle {:.6} rad (target {target:.6}), largest difference from the rigid loop {largest:.2e} rad",
        last[0]
    );
    assert!((last[0] - target).abs() < 1e-3, "{last:?}");
    assert!(largest < 0.02, "{largest:e}");
}

/// The flexible links of De Luca & Siciliano (1991), numerical example
/// (`reference::hub_arm::DE_LUCA_SICILIANO_1991`: ρA = 0.2 kg/m, L = 0.5 m,
/// EI = 1 N m², each link's modes clamped at its hub with the mass and
/// inertia beyond its tip as a payload): the printed frequencies 0.48, 1.80
/// Hz (link 1) and 2.18, 15.91 Hz (link 2) to their printed digits, with
/// the tip mass and the payload's rotary inertia (16 elements, the linear
/// model).
#[test]
fn the_published_links_vibrate_at_their_printed_frequencies() {
    use flexbeam_tests::reference::hub_arm::DE_LUCA_SICILIANO_1991;
    for link in DE_LUCA_SICILIANO_1991 {
        let mut spec = flexbeam_tests::support::unit_beam(Fields::Xy, 2, 16);
        spec.segments[0].length = MotionProfile::constant(link.length);
        spec.segments[0].section.eiz = link.ei;
        spec.segments[0].section.rho_a = link.rho_a;
        spec.tip_mass = link.tip_mass;
        spec.tip_rotary_inertia = [0.0, 0.0, link.tip_inertia];
        let result = flexbeam::modal::modes(&spec, 0.0, 2).expect("modes");
        let hz: Vec<f64> = result.modes.iter().map(|m| m.hz).collect();
        eprintln!(
            "{}: {hz:?} Hz, printed {:?}",
            link.source, link.frequencies_hz
        );
        for (f, printed) in hz.iter().zip(link.frequencies_hz) {
            assert!((f - printed).abs() <= link.resolution, "{f} vs {printed}");
        }
    }
}

/// A free spatial beam with a tip mass and payload on a hub about z, set
/// spinning at 2 rad/s with its tip moving in and out of the plane and
/// twisting (the tip's v, w, slopes and twist given rates): the largest
/// changes of the total energy and of the angular momentum about the axis
/// over 1 s,
/// relative to their initial values, at step `dt` (trapezoidal rule).
#[cfg(feature = "spatial")]
fn spatial_free_run<K: flexbeam_generated::BeamElement>(
    kinematics: flexbeam_generated::Kinematics,
    order: u8,
    dt: f64,
) -> [f64; 2] {
    spatial_free_run_with::<K>(
        kinematics,
        order,
        dt,
        flexbeam::model::IntegratorKind::GeneralizedAlpha,
        true,
        1.0,
    )
}

/// [`spatial_free_run`] with `integrator`, on the hub or on a fixed joint
/// (`hub` false: the angular momentum is not conserved then, its change
/// NaN), the tip's rates scaled by `scale`.
#[cfg(feature = "spatial")]
fn spatial_free_run_with<K: flexbeam_generated::BeamElement>(
    kinematics: flexbeam_generated::Kinematics,
    order: u8,
    dt: f64,
    integrator: flexbeam::model::IntegratorKind,
    hub: bool,
    scale: f64,
) -> [f64; 2] {
    let mut spec = flexbeam_tests::support::unit_spatial_beam(kinematics, order, 4);
    spec.solver.integrator = integrator;
    spec.rotary_inertia = true;
    let s = &mut spec.segments[0].section;
    s.rho_iy = 1e-3;
    s.rho_iz = 2e-3;
    spec.tip_mass = 0.1;
    spec.tip_rotary_inertia = [1e-3, 2e-3, 3e-3];
    spec.solver.rho_inf = 1.0;
    spec.solver.dt = dt;
    spec.solver.t_end = 1.0;
    spec.solver.newton_tolerance = 1e-12;
    spec.hub = Some(HubSpec {
        axis: 2,
        inertia: 0.2,
        damping: 0.0,
        angle: 0.0,
        rate: 2.0,
        torque: None,
        control: None,
    });
    if !hub {
        spec.hub = None;
    }
    let mut stepper = Stepper::of::<K>(&spec).expect("model");
    let n = stepper.system().unknowns();
    let q = vec![0.0; n];
    let mut q_dot = vec![0.0; n];
    if let Some(hub) = stepper.system().hub_index() {
        q_dot[hub] = 2.0;
    }
    use flexbeam_generated::Field;
    for (field, derivative, rate) in [
        (Field::V, 0, 0.3),
        (Field::V, 1, -0.2),
        (Field::W, 0, 0.5),
        (Field::W, 1, 0.4),
        (Field::Phi, 0, 0.6),
    ] {
        let i = stepper
            .system()
            .mesh()
            .tip_unknown(field, derivative)
            .expect("a tip unknown");
        q_dot[i] = scale * rate;
    }
    stepper.set_state(&q, &q_dot).expect("initial state");
    let measure = |stepper: &mut Stepper| {
        let s = stepper.state().clone();
        let (momentum, kinetic) = stepper.system().momentum(&s.q, &s.q_dot);
        (momentum[2], kinetic + stepper.system().strain_energy(&s.q))
    };
    let (m0, e0) = measure(&mut stepper);
    let mut drift = [0.0f64; 2];
    let mut rotation = 0.0f64;
    loop {
        match stepper.step().expect("the free run") {
            Step::AtStopTime => break,
            Step::Rejected { .. } => continue,
            Step::Accepted { .. } => {
                let (m, e) = measure(&mut stepper);
                drift[0] = drift[0].max((e - e0).abs() / e0);
                drift[1] = if hub {
                    drift[1].max((m - m0).abs() / m0.abs())
                } else {
                    f64::NAN
                };
                let q = stepper.state().q.clone();
                let tip = stepper.system().tip_rotation(&q);
                rotation = tip.iter().fold(rotation, |r, x| r.max(x.abs()));
            }
        }
    }
    eprintln!(
        "{kinematics} order {order}, dt = {dt}: energy {:.2e}, angular momentum {:.2e}, largest tip rotation {rotation:.2} rad",
        drift[0], drift[1]
    );
    drift
}

/// The spatial beam, both measure families, with the sections' and the
/// payload's rotary inertia, on a free hub: energy and angular momentum
/// about the axis conserved to the integrator's accuracy.
#[cfg(feature = "spatial")]
#[test]
fn a_free_spatial_beam_on_a_hub_conserves_energy_and_angular_momentum() {
    use flexbeam_generated::{
        Kinematics, XyzCubicAxialSecondOrderO4, XyzCubicAxialSmallStrainExactO6,
    };
    let families: [fn(f64) -> [f64; 2]; 2] = [
        |dt| spatial_free_run::<XyzCubicAxialSmallStrainExactO6>(Kinematics::SmallStrain, 6, dt),
        |dt| spatial_free_run::<XyzCubicAxialSecondOrderO4>(Kinematics::SecondOrder, 4, dt),
    ];
    for family in families {
        // Measured (energy, momentum): 1.2e-5, 2.0e-7 at 1 ms; 2.5e-6,
        // 4.5e-8 at 0.5 ms (from 2 ms the energy falls by 3 only: not yet
        // asymptotic).
        let coarse = family(1e-3);
        let fine = family(5e-4);
        for k in 0..2 {
            assert!(
                fine[k] < coarse[k] / 3.0 && fine[k] < 1e-5,
                "{coarse:?} → {fine:?}"
            );
        }
    }
}

/// The same free run with the energy-conserving midpoint scheme and the
/// default spatial measures, exact in rotation, whose strain energy is not
/// a polynomial (a Gauss sum of a density with square roots and the
/// twist's sines), so that the three-point average of the strain forces
/// along a step is not exact: the scheme corrects it into a discrete
/// gradient (Gonzalez 1996, J. Nonlinear Sci. 6; docs of
/// `solve::energy_conserving`). On a fixed joint, with the tip's rates
/// eight times those above (tip rotations to 1.4 rad in and out of the
/// plane and in twist), kinetic plus strain energy is conserved to the
/// Newton tolerance at every step size (measured 1.0e-12 to 3.8e-12 at
/// 0.02 to 0.001 s; the uncorrected average drifts by 5.3e-10 at 0.02 s
/// and fails to converge at 0.01 s). On the free hub the hub's inertia
/// terms at the midpoint leave a drift of the scheme's second order
/// (measured energy 2.9e-7, 1.3e-9 and angular momentum about the axis
/// 3.9e-8, 4.6e-10 at 0.01 s, 0.001 s; generalized-α at ρ∞ = 1: 1.2e-5,
/// 2.0e-7 at 0.001 s).
#[cfg(feature = "spatial")]
#[test]
fn a_free_spatial_beam_keeps_its_energy_with_the_energy_conserving_scheme() {
    use flexbeam_generated::{Kinematics, XyzCubicAxialSmallStrainExactO6};
    let run = |dt: f64, hub: bool, scale: f64| {
        spatial_free_run_with::<XyzCubicAxialSmallStrainExactO6>(
            Kinematics::SmallStrain,
            6,
            dt,
            flexbeam::model::IntegratorKind::EnergyConserving,
            hub,
            scale,
        )
    };
    for dt in [2e-2, 1e-2, 5e-3, 1e-3] {
        let [energy, _] = run(dt, false, 8.0);
        assert!(energy < 1e-10, "dt {dt}: {energy:e}");
    }
    let coarse = run(1e-2, true, 1.0);
    let fine = run(1e-3, true, 1.0);
    for k in 0..2 {
        // Second order: 100 for a tenth of the step (measured 213, 85).
        assert!(
            fine[k] < coarse[k] / 30.0 && fine[k] < 1e-8,
            "{coarse:?} → {fine:?}"
        );
    }
}

/// The unit arm (L = 1 m, ρA = 1 kg/m, EI = 1 N m², EA = 1e8 N: the
/// linear model, order 2) in the x-y plane on a free hub about z of
/// inertia `ratio · J_beam`, `elements` cubic elements.
fn arm_on_free_hub(ratio: f64, elements: usize) -> ModelSpec {
    let mut m = unit_beam(Fields::Xy, 2, elements);
    let s = &m.segments[0].section;
    let inertia = ratio * hub_arm::beam_inertia(s.rho_a, 1.0);
    m.hub = Some(HubSpec {
        axis: 2,
        inertia,
        damping: 0.0,
        angle: 0.0,
        rate: 0.0,
        torque: None,
        control: None,
    });
    m
}

/// The lowest `count` angular frequencies of `spec` at rest, rad/s.
fn frequencies_at_rest(spec: &ModelSpec, count: usize) -> Vec<f64> {
    let r = modes(spec, 0.0, count).expect("modes");
    assert_eq!(r.modes.len(), count, "{:?}", r.modes);
    r.modes.iter().map(|m| m.omega).collect()
}

/// Relative errors for a message, `1.2e-6, …`.
fn listed(errors: &[f64]) -> String {
    let all: Vec<String> = errors.iter().map(|e| format!("{e:.1e}")).collect();
    all.join(", ")
}

/// The reference's angular frequencies of the unit arm, rad/s.
fn exact(beta_l: &[f64]) -> Vec<f64> {
    beta_l
        .iter()
        .map(|b| hub_arm::angular_frequency(*b, 1.0, 1.0, 1.0))
        .collect()
}

/// The elements the frequency checks use: cubic Hermite frequencies
/// converge as h⁴; measured, the fourth mode's error at J_h = 0 is
/// 3.3e-4 (16 elements), 2.1e-5 (32), 4.1e-6 (48).
const ELEMENTS: usize = 48;

/// Source: `reference::hub_arm::frequencies`, the arm clamped to a free hub
/// (Hamilton's principle, the characteristic equation
/// `μλ³(1 + cos λ cosh λ) + sin λ cosh λ − cos λ sinh λ = 0`, μ = J_h/(ρA L³)),
/// J_h/J_beam = 0 (pinned-free), 0.1, 1, 10. The free hub's rigid mode is
/// dropped, the four lowest elastic modes are in the plane (the hub angle
/// is not a mesh unknown). Measured with 48 elements (relative error of
/// ω₁..ω₄): J_h = 0: 3.1e-8, 3.3e-7, 1.4e-6, 4.1e-6; 0.1: 5.4e-9, 6.2e-8,
/// 5.0e-7, 1.9e-6; 1 and 10: 1.9e-9, 6.3e-8, 5.0e-7, 1.9e-6.
#[test]
fn frequencies_on_a_free_hub_match_the_characteristic_equation() {
    for ratio in [0.0, 0.1, 1.0, 10.0] {
        let spec = arm_on_free_hub(ratio, ELEMENTS);
        let r = modes(&spec, 0.0, 4).expect("modes");
        assert!(
            r.modes
                .iter()
                .all(|m| m.kind == ModeKind::InPlane && m.hub_angle.is_some())
        );
        let got: Vec<f64> = r.modes.iter().map(|m| m.omega).collect();
        let want = exact(&hub_arm::frequencies(ratio, 4));
        let errors: Vec<f64> = got.iter().zip(&want).map(|(g, w)| g / w - 1.0).collect();
        eprintln!("J_h/J_beam = {ratio}: relative errors {}", listed(&errors));
        assert_eq!(got.len(), 4);
        for e in errors {
            assert!(e.abs() < 1e-5, "J_h/J_beam = {ratio}: {got:?} vs {want:?}");
        }
    }
}

/// `f0 + μ λ³ f1` of the characteristic equation (`reference::hub_arm`
/// module documentation) from its scaled form: `f0` at μ = 0, `f1` at
/// μ = ∞.
fn unscaled_characteristic(beta_l: f64, mu: f64) -> f64 {
    let none = hub_arm::Payload::default();
    let f0 = hub_arm::characteristic(beta_l, 0.0, none);
    let f1 = hub_arm::characteristic(beta_l, f64::INFINITY, none);
    f0 + mu * beta_l.powi(3) * f1
}

/// Source: the hub row with a PD law, `J_h θ̈ = −k_p θ + EI y''(0)`: in
/// harmonic motion at ω a hub of inertia `J_h − k_p/ω²`, so each frequency
/// is a root of the characteristic equation of `reference::hub_arm` with
/// `μ = (J_h − k_p/ω²)/(ρA L³)`; and as k_p → ∞ the hub is a clamp: the
/// clamped-free frequencies (`hub_arm::clamped_free`). The spring's own
/// mode (no rigid mode now) is the lowest at k_p = 10 N m/rad. Measured
/// (48 elements), k_p = 10: the roots of the equation nearest the computed
/// frequencies differ from them by 1.1e-9, 9.9e-10, 6.3e-8, 5.0e-7;
/// k_p = 1e9: the clamped-free frequencies to 1.0e-10, 6.1e-8, 5.0e-7,
/// 1.9e-6.
#[test]
fn a_pd_hub_is_a_torsional_spring_at_the_root() {
    let spring = |kp: f64| {
        let mut spec = arm_on_free_hub(1.0, ELEMENTS);
        let hub = spec.hub.as_mut().expect("a hub");
        hub.control = Some(HubControl {
            kp,
            kd: 0.0,
            angle: MotionProfile::constant(0.0),
        });
        spec
    };
    let j_h = hub_arm::beam_inertia(1.0, 1.0);
    let free = exact(&hub_arm::frequencies(1.0, 4));
    let got = frequencies_at_rest(&spring(10.0), 4);
    eprintln!("k_p = 10 N m/rad: {got:?} (free hub {free:?})");
    for w in &got {
        // λ = βL = √ω for the unit arm: bracket the root near it.
        let l = w.sqrt();
        let h = |x: f64| unscaled_characteristic(x, j_h - 10.0 / (x.powi(4)));
        let (mut a, mut b) = (l * (1.0 - 1e-4), l * (1.0 + 1e-4));
        assert!((h(a) < 0.0) != (h(b) < 0.0), "no root near λ = {l}");
        for _ in 0..100 {
            let m = 0.5 * (a + b);
            if (h(m) < 0.0) == (h(a) < 0.0) {
                a = m
            } else {
                b = m
            }
        }
        let root = 0.5 * (a + b);
        let error = w / (root * root) - 1.0;
        eprintln!(
            "  ω = {w:.6}: root {:.6}, relative {error:.1e}",
            root * root
        );
        assert!(error.abs() < 1e-5, "{w} vs {}", root * root);
    }
    // The spring raises the elastic modes above the free hub's.
    assert!(got[1] > free[0] && got[2] > free[1]);
    let stiff = frequencies_at_rest(&spring(1e9), 4);
    let clamped = exact(&hub_arm::clamped_free(4));
    let errors: Vec<f64> = stiff
        .iter()
        .zip(&clamped)
        .map(|(g, w)| g / w - 1.0)
        .collect();
    eprintln!(
        "k_p = 1e9 N m/rad: relative to clamped-free {}",
        listed(&errors)
    );
    assert!(
        errors.iter().all(|e| e.abs() < 1e-5),
        "{stiff:?} vs {clamped:?}"
    );
}

/// Source: the hub's angular momentum. A free hub spinning at Ω carries
/// the arm as a prescribed spin would only if its inertia is so large that
/// the arm's vibration cannot change its rate: as J_h → ∞ the frequencies
/// about a free hub turning at Ω tend to those of the same arm on a joint
/// prescribed to spin at Ω (`modes` without a hub). J_h = 1e8 J_beam: the
/// same to 1e-6 (measured 4.9e-9 and below; 16 elements, order 4, Ω = 3
/// rad/s); J_h = J_beam: the first in-plane frequency differs by 0.40 (the
/// hub takes part). Also: the spin is the hub's initial rate
/// when `omega` is not given (`initial_spin`).
#[test]
fn a_heavy_free_hub_spinning_is_a_prescribed_spin() {
    let omega = 3.0;
    let beam = unit_beam(Fields::Xy, 4, 16);
    let prescribed: Vec<f64> = modes(&beam, omega, 4)
        .expect("modes")
        .modes
        .iter()
        .map(|m| m.omega)
        .collect();
    let on_hub = |ratio: f64| {
        let mut spec = beam.clone();
        spec.hub = arm_on_free_hub(ratio, 16).hub;
        spec.hub.as_mut().expect("a hub").rate = omega;
        assert_eq!(flexbeam::modal::initial_spin(&spec), omega);
        let r = modes(&spec, omega, 4).expect("modes");
        assert!(r.modes.iter().all(|m| m.kind == ModeKind::InPlane));
        r.modes.iter().map(|m| m.omega).collect::<Vec<f64>>()
    };
    let heavy = on_hub(1e8);
    let errors: Vec<f64> = heavy
        .iter()
        .zip(&prescribed)
        .map(|(g, w)| g / w - 1.0)
        .collect();
    eprintln!(
        "Ω = {omega}: J_h = 1e8 J_beam vs the prescribed spin {}",
        listed(&errors)
    );
    assert!(
        errors.iter().all(|e| e.abs() < 1e-6),
        "{heavy:?} vs {prescribed:?}"
    );
    let light = on_hub(1.0);
    let apart = light[0] / prescribed[0] - 1.0;
    eprintln!("J_h = J_beam: first frequency {apart:.2e} from the prescribed spin's");
    assert!(apart.abs() > 1e-3, "{light:?} vs {prescribed:?}");
}

/// `C (sI − A)⁻¹ B` at `s = iω` of a state-space model, output `row`,
/// input `column`.
fn transfer(
    ss: &flexbeam::modal::StateSpace,
    row: usize,
    column: usize,
    omega: f64,
) -> Complex<f64> {
    transfer_at(ss, row, column, Complex::new(0.0, omega))
}

/// `C (sI − A)⁻¹ B` at a complex `s`.
fn transfer_at(
    ss: &flexbeam::modal::StateSpace,
    row: usize,
    column: usize,
    s: Complex<f64>,
) -> Complex<f64> {
    let n = ss.a.len();
    let m = DMatrix::from_fn(n, n, |i, j| {
        let diagonal = if i == j { s } else { Complex::new(0.0, 0.0) };
        diagonal - Complex::new(ss.a[i][j], 0.0)
    });
    let b = DVector::from_fn(n, |i, _| Complex::new(ss.b[i][column], 0.0));
    let x = m.lu().solve(&b).expect("s not an eigenvalue");
    (0..n).map(|i| x[i] * ss.c[row][i]).sum()
}

/// Source: `reference::hub_arm` (transfer zeros) and the angular momentum.
/// With a hub the state space takes the hub torque as an input and gives
/// the hub's angle and rate; from torque to angle, a free hub is a rigid
/// body of the total inertia at low frequency, `θ/τ → 1/((J_h + J_beam)s²)`,
/// and the collocated zeros are the clamped-free frequencies
/// (`hub_arm::hub_angle_zeros`): there the response vanishes. Measured (16
/// elements, J_h = J_beam): `s²(J_h + J_beam) θ/τ` at s = 0.01i is 1 to
/// 3.9e-6; |θ/τ| at the first zero is 1.3e-5 of its value 1 % above it.
#[test]
fn the_state_space_with_a_hub_has_its_torque_and_angle() {
    let spec = arm_on_free_hub(1.0, 16);
    let ss = state_space(&spec, 0.0).expect("state space");
    assert_eq!(ss.inputs, ["omega_dot_z", "hub_torque"]);
    assert_eq!(
        ss.outputs,
        [
            "tip_u",
            "tip_v",
            "root_bending_moment",
            "hub_angle",
            "hub_rate",
            "tip_position"
        ]
    );
    assert!(ss.b.iter().all(|r| r.len() == 2) && ss.d.len() == 6 && ss.c.len() == 6);
    let total = 2.0 * hub_arm::beam_inertia(1.0, 1.0);
    let low = 0.01;
    let rigid = transfer(&ss, 3, 1, low) * Complex::new(-low * low * total, 0.0);
    let zero = exact(&hub_arm::hub_angle_zeros(1))[0];
    let at = transfer(&ss, 3, 1, zero).norm();
    let near = transfer(&ss, 3, 1, 1.01 * zero).norm();
    eprintln!(
        "s²J θ/τ at s = {low}i: {rigid:.8}; |θ/τ| at the zero {at:.2e}, 1 % above {near:.2e}"
    );
    assert!((rigid - 1.0).norm() < 1e-4, "{rigid}");
    assert!(at < 1e-3 * near, "{at} vs {near}");
    // The rate is the angle's derivative: s θ/τ.
    let rate = transfer(&ss, 4, 1, low);
    let angle = transfer(&ss, 3, 1, low);
    assert!((rate - angle * Complex::new(0.0, low)).norm() < 1e-9 * rate.norm());
}

/// A free hub starts at its `hub.angle` and `hub.rate`, and turning its base
/// about the hub's own axis changes nothing of its absolute motion: a
/// frictionless bearing passes only the drive's torque (a pulse, the same
/// in both), so the hub angle plus the base's
/// yaw ψ(t) (a smooth 1 rad step in 0.5..2.5 s) follows the hub on a fixed
/// base, and the beam deflects alike (the base's angular acceleration
/// reaches the hub's own inertia, `J_h (θ̈ + ψ̈)`, and the beam's through
/// the joint's ω̇).
#[test]
fn a_free_hub_ignores_its_base_turning_about_its_axis() {
    use flexbeam::model::RotationSpec;
    let mut fixed = spun_beam(0.0, 1.0, 3.0, 2e-3);
    fixed.motion.omega = [None, None, None];
    let inertia = beam_inertia(&fixed);
    fixed.hub = Some(HubSpec {
        axis: 2,
        inertia,
        damping: 0.0,
        angle: 0.3,
        rate: 0.5,
        torque: Some(
            Profile::SmoothStep {
                from: 2000.0,
                to: 0.0,
                start: 0.5,
                duration: 0.5,
            }
            .build(Path::new("."))
            .expect("valid profile"),
        ),
        control: None,
    });
    let mut turning = fixed.clone();
    let yaw = Profile::SmoothStep {
        from: 0.0,
        to: 1.0,
        start: 0.5,
        duration: 2.0,
    }
    .build(Path::new("."))
    .expect("valid profile");
    turning.motion.rotation = Some(RotationSpec {
        sequence: RotationSpec::sequence_of("zyx").expect("a sequence"),
        angles: [
            yaw.clone(),
            MotionProfile::constant(0.0),
            MotionProfile::constant(0.0),
        ],
    });
    let a = run(&fixed);
    let b = run(&turning);
    let first = a[0].hub.expect("hub columns");
    assert_eq!([first[0], first[1]], [0.3, 0.5]);
    let peak = a.iter().map(|r| r.tip[1].abs()).fold(0.0, f64::max);
    let (mut angle, mut tip): (f64, f64) = (0.0, 0.0);
    for (x, y) in a.iter().zip(&b) {
        let absolute = y.hub.expect("hub columns")[0] + yaw.sample(y.t).value;
        angle = angle.max((absolute - x.hub.expect("hub columns")[0]).abs());
        tip = tip.max((x.tip[1] - y.tip[1]).abs() / peak);
    }
    eprintln!("absolute hub angle {angle:.2e} rad, tip {tip:.2e} of its peak {peak:.3e} m");
    assert!(angle < 1e-5 && tip < 1e-4, "{angle:e} {tip:e}");
}

/// Source: `reference::hub_arm` (module documentation: the transfer zeros
/// of the arm on a hub, derived there from the Euler-Bernoulli equations
/// and checked against an independent Hermite model). From the hub torque,
/// the hub angle's zeros are the clamped-free frequencies `s = ±iλ_n²/T`
/// (with a tip mass, the clamped arm with that mass,
/// `frequencies_with_payload` at J_h = ∞), and the tip position's
/// `y = Lθ + v(L)` are real pairs `s = ±σ_n`, `σ_n T = 2p_n²`,
/// `tan p = −tanh p`, one of each in the right half-plane (non-minimum
/// phase), whatever J_h and the tip mass. The reported zeros are those of
/// the state space: the tip position's transfer vanishes at σ₁ and is the
/// rigid body `L/((J_h + J_beam)s²)` at low frequency. Measured, 48
/// elements, J_h = J_beam (relative errors): hub angle 1.9e-9, 6.3e-8,
/// 5.0e-7, 1.9e-6; tip 1.6e-8, 4.8e-7, 2.9e-6 (and 1.0e-5 for the fourth,
/// not checked).
#[test]
fn the_transfer_zeros_from_the_hub_torque_are_the_clamped_arm_and_real_tip_pairs() {
    for (ratio, tip_mass) in [(1.0, 0.0), (0.1, 0.0), (1.0, 0.5)] {
        let mut spec = arm_on_free_hub(ratio, ELEMENTS);
        spec.tip_mass = tip_mass;
        let ss = state_space(&spec, 0.0).expect("state space");
        let n = ss.a.len() / 2;
        assert_eq!(ss.states.len(), 2 * n);
        assert_eq!(ss.states[n - 1], "hub_angle");
        assert_eq!(ss.states[2 * n - 1], "hub_angle_dot");
        assert_eq!(ss.states[0], "u_x[0]");
        assert_eq!(ss.states[n], "u_x[0]_dot");
        let names: std::collections::BTreeSet<&String> = ss.states.iter().collect();
        assert_eq!(names.len(), 2 * n, "state names are unique");
        let zeros = |output: &str| -> Vec<Complex<f64>> {
            let z = ss
                .zeros
                .iter()
                .find(|z| z.input == "hub_torque" && z.output == output)
                .unwrap_or_else(|| panic!("no zeros for {output}"));
            z.zeros
                .iter()
                .map(|[re, im]| Complex::new(*re, *im))
                .collect()
        };
        // The hub angle: ±i ω_n, listed once (Im ≥ 0).
        let angle = zeros("hub_angle");
        let payload = hub_arm::Payload {
            mass: tip_mass,
            rotary_inertia: 0.0,
        };
        let want = exact(&hub_arm::frequencies_with_payload(
            f64::INFINITY,
            payload,
            4,
        ));
        let errors: Vec<f64> = angle
            .iter()
            .zip(&want)
            .map(|(z, w)| {
                assert!(z.re.abs() < 1e-8 * z.norm(), "{z}");
                z.im / w - 1.0
            })
            .collect();
        eprintln!(
            "J_h/J_beam = {ratio}, tip mass {tip_mass}: hub-angle zeros {}",
            listed(&errors)
        );
        assert!(
            errors.iter().all(|e| e.abs() < 1e-5),
            "{angle:?} vs {want:?}"
        );
        // The tip position: real pairs ±σ_n, both listed.
        let tip = zeros("tip_position");
        // The fourth converges more slowly (1.0e-5 at 48 elements).
        let want = hub_arm::tip_zeros(3);
        let mut errors = Vec::new();
        for (k, sigma) in want.iter().enumerate() {
            let (a, b) = (tip[2 * k], tip[2 * k + 1]);
            assert!(a.im.abs() < 1e-8 * a.norm() && b.im.abs() < 1e-8 * b.norm());
            assert!((a.re + b.re).abs() < 1e-6 * a.norm(), "{a} {b}: a ± pair");
            errors.push(a.re.abs() / sigma - 1.0);
        }
        eprintln!("tip-position zeros {}", listed(&errors));
        assert!(errors.iter().all(|e| e.abs() < 1e-5), "{tip:?} vs {want:?}");
        let row = ss.outputs.iter().position(|o| o == "tip_position").unwrap();
        let at = transfer_at(&ss, row, 1, Complex::new(want[0], 0.0)).norm();
        let near = transfer_at(&ss, row, 1, Complex::new(1.01 * want[0], 0.0)).norm();
        assert!(at < 1e-4 * near, "{at} vs {near}");
        let total = (1.0 + ratio) * hub_arm::beam_inertia(1.0, 1.0) + tip_mass;
        let low = 0.01;
        let rigid = transfer(&ss, row, 1, low) * Complex::new(-low * low * total, 0.0);
        assert!((rigid - 1.0).norm() < 1e-4, "{rigid}");
    }
}
