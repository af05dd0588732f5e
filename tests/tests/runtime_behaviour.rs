//! What a run evaluates and skips, and the integrators against each other:
//! a linear scene with constant matrices factors its iteration matrix once
//! and runs no Newton loop; adaptive generalized-α and Dormand-Prince agree
//! with a fixed small step; Rayleigh damping decays as it should.

use flexbeam::model::{InitialState, IntegratorKind};
use flexbeam::motion::MotionProfile;
use flexbeam::simulate::{Outcome, Simulation};
use flexbeam_generated::{ElementKind, Fields, XyCubicAxialSecondOrderO2};
use flexbeam_tests::support::{
    cantilever_model, kane_spin_up, max_abs_tip_v, run_records, simulate_records, tip_v_difference,
};

#[test]
fn linear_scene_with_constant_matrices_factors_once_and_runs_no_newton_loop() {
    let mut m = cantilever_model(Fields::Xy, ElementKind::CubicAxial, 2, 8, 10.0);
    m.motion.omega[2] = Some(MotionProfile::constant(1.0));
    m.solver.t_end = 2.0;
    let (r, _) = simulate_records(&m);
    assert_eq!(r.outcome, Outcome::Completed);
    // One factorization of M for the initial accelerations, one of the
    // iteration matrix for the whole run; one solve per step.
    assert_eq!(r.counters.factorizations, 2, "{:?}", r.counters);
    assert_eq!(r.counters.newton_iterations, r.counters.steps);
    // The nonlinear model iterates on the exact tangent and refactors.
    m.order = 4;
    let (r, _) = simulate_records(&m);
    assert!(r.counters.factorizations > r.counters.steps);
}

#[test]
fn adaptive_integrators_agree_with_a_fixed_small_step() {
    let mut reference = kane_spin_up(4, ElementKind::CubicAxial, 4, 4.0);
    reference.solver.t_end = 20.0;
    reference.solver.dt = 2.5e-4;
    let (_, exact) = simulate_records(&reference);
    let peak = max_abs_tip_v(&exact);
    // Generalized-α with the local error estimate h²(β − 1/6)(q̈_{n+1} − q̈_n):
    // a tighter tolerance takes more steps and lands closer.
    let mut last = (0u64, f64::INFINITY);
    for tolerance in [1e-8, 1e-10] {
        let mut m = reference.clone();
        m.solver.adaptive = true;
        m.solver.tolerance = tolerance;
        m.solver.dt = 1e-3;
        m.solver.dt_max = 0.05;
        let (r, rows) = simulate_records(&m);
        let err = tip_v_difference(&rows, &exact) / peak;
        eprintln!(
            "adaptive generalized-α, tol {tolerance:e}: relative error {err:.2e}, {:?}",
            r.counters
        );
        assert_eq!(r.outcome, Outcome::Completed);
        assert!(
            r.counters.steps > last.0 && err < last.1,
            "tol {tolerance:e}: {err:e}, {:?}",
            r.counters
        );
        last = (r.counters.steps, err);
    }
    assert!(last.1 < 1e-4, "{:e}", last.1);
    // Dormand-Prince (explicit: its step is bounded by the highest axial
    // frequency, so only the first 2 s).
    let mut m = reference.clone();
    m.solver.integrator = IntegratorKind::RungeKutta45;
    m.solver.adaptive = true;
    m.solver.tolerance = 1e-8;
    m.solver.t_end = 2.0;
    let (r, rows) = simulate_records(&m);
    let err = tip_v_difference(&rows, &exact[..rows.len()]) / peak;
    eprintln!(
        "Dormand-Prince, tol 1e-8, to 2 s: relative error {err:.2e}, {:?}",
        r.counters
    );
    assert_eq!(r.outcome, Outcome::Completed);
    assert!(err < 1e-5, "{err:e}");
}

/// Mass-proportional damping D = a M damps every mode with ζ_k ω_k = a/2
/// (Rayleigh damping; e.g. Clough & Penzien, Dynamics of Structures, §12-5),
/// so the mechanical energy of a free vibration decays as e^{−a t}, whatever
/// the modes present, to ripples of relative size ζ.
#[test]
fn mass_proportional_damping_decays_the_energy_as_exp_minus_a_t() {
    // A deflected shape: the static deflection under a tip mass and gravity.
    let mut loaded = cantilever_model(Fields::Xy, ElementKind::CubicAxial, 2, 4, 10.0);
    loaded.tip_mass = 1.0;
    loaded.motion.gravity = [0.0, -9.81, 0.0];
    let mut sim = Simulation::of::<XyCubicAxialSecondOrderO2>(&loaded).unwrap();
    sim.initialize(InitialState::Static).unwrap();
    let shape = sim.state().q.clone();
    let a = 0.02;
    let mut free = cantilever_model(Fields::Xy, ElementKind::CubicAxial, 2, 4, 10.0);
    free.damping.mass = a;
    free.solver.rho_inf = 1.0;
    free.solver.dt = 1e-3;
    free.solver.t_end = 50.0;
    let mut sim = Simulation::of::<XyCubicAxialSecondOrderO2>(&free).unwrap();
    sim.set_state(&shape, &vec![0.0; shape.len()]).unwrap();
    let (_, rows) = run_records(&mut sim, 0.01);
    let energy: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.t, r.kinetic_energy + r.strain_energy))
        .collect();
    let e0 = energy[0].1;
    // Average over one first-mode period (1.65 s) to remove the ripple.
    let mean = |t0: f64| {
        let w: Vec<f64> = energy
            .iter()
            .filter(|(t, _)| *t >= t0 && *t < t0 + 1.654)
            .map(|x| x.1)
            .collect();
        w.iter().sum::<f64>() / w.len() as f64
    };
    let ratio = mean(40.0) / mean(0.0);
    let expect = (-a * 40.0f64).exp();
    eprintln!("energy ratio over 40 s: {ratio:.5} (e^(-a t) = {expect:.5}), e0 = {e0:.4e} J");
    assert!((ratio / expect - 1.0).abs() < 0.01, "{ratio} vs {expect}");
}
