//! Modal analysis of a spinning cantilever (hub radius zero) against the
//! published tables, and the linearization against a time-domain run.
//!
//! γ = Ω·sqrt(ρAL⁴/EI), λ = ω·sqrt(ρAL⁴/EI). Flapwise: bending out of the
//! plane of rotation (x-z fields, spin about z); chordwise: in it (x-y).

use flexbeam::modal::{ModeKind, campbell, in_plane_zero_crossings, modes, state_space};
use flexbeam::model::{InitialState, ModelSpec};
use flexbeam::motion::MotionProfile;
use flexbeam::simulate::Simulation;
use flexbeam_generated::{Fields, Kinematics, XzCubicAxialSecondOrderO4};
use flexbeam_tests::reference::rotating::FLAPWISE;
use flexbeam_tests::support::{run_records, unit_beam};

#[test]
fn flapwise_frequencies_match_the_published_tables() {
    let m = unit_beam(Fields::Xz, 4, 16);
    for (gamma, l1, l2) in FLAPWISE {
        let r = modes(&m, gamma, 2).unwrap();
        let (a, b) = (r.modes[0].nondimensional, r.modes[1].nondimensional);
        eprintln!("γ = {gamma:4}: λ₁ = {a:.5} (table {l1}), λ₂ = {b:.5} (table {l2})");
        assert!(r.modes.iter().all(|m| m.kind == ModeKind::OutOfPlane));
        // The tables' last digit plus 16 cubic elements' discretization
        // error (5e-6 relative for λ₂): agreement to five digits.
        assert!(
            (a / l1 - 1.0).abs() < 2e-5,
            "λ₁ at γ = {gamma}: {a} vs {l1}"
        );
        assert!(
            (b / l2 - 1.0).abs() < 2e-5,
            "λ₂ at γ = {gamma}: {b} vs {l2}"
        );
    }
}

/// Chordwise: for an inextensible beam λ_c² = λ_f² − γ² mode by mode; an
/// extensible beam with Coriolis coupling lies slightly below (Yoo & Shin
/// 1998, J. Sound Vib. 212:807-828). The first chordwise frequency equals
/// the spin near γ ≈ 3.88.
#[test]
fn chordwise_frequencies_follow_the_flapwise_ones() {
    let flap = unit_beam(Fields::Xz, 4, 16);
    let chord = unit_beam(Fields::Xy, 4, 16);
    for (gamma, _, _) in FLAPWISE {
        let f = modes(&flap, gamma, 2).unwrap();
        let c = modes(&chord, gamma, 2).unwrap();
        assert!(c.modes.iter().all(|m| m.kind == ModeKind::InPlane));
        for k in 0..2 {
            let expect = (f.modes[k].omega.powi(2) - gamma * gamma).sqrt();
            let got = c.modes[k].omega;
            eprintln!(
                "γ = {gamma}: chordwise λ{} = {got:.5}, sqrt(λ_f² − γ²) = {expect:.5}",
                k + 1
            );
            // EA = 1e8 N: extensibility and Coriolis coupling lower it by
            // less than 1e-6 (they grow as γ²·EI/(EA L²)).
            assert!(got <= expect * (1.0 + 1e-9), "{got} above {expect}");
            assert!((got / expect - 1.0).abs() < 1e-6, "{got} vs {expect}");
        }
    }
    // An extensible beam (EA = 1e6 N) lies slightly below the relation.
    let mut soft = chord.clone();
    soft.segments[0].section.ea = 1e6;
    let mut soft_flap = flap.clone();
    soft_flap.segments[0].section.ea = 1e6;
    let (c, f) = (
        modes(&soft, 2.0, 1).unwrap(),
        modes(&soft_flap, 2.0, 1).unwrap(),
    );
    let expect = (f.modes[0].omega.powi(2) - 4.0).sqrt();
    let below = 1.0 - c.modes[0].omega / expect;
    eprintln!("EA = 1e6 N, γ = 2: chordwise λ₁ lies {below:.2e} (relative) below sqrt(λ_f² − γ²)");
    assert!(below > 1e-7 && below < 1e-4, "{below}");
    // λ_c(γ) = γ: bisection on λ_c − γ.
    let (mut lo, mut hi) = (3.5, 4.2);
    let gap = |g: f64| modes(&chord, g, 1).unwrap().modes[0].omega - g;
    assert!(gap(lo) > 0.0 && gap(hi) < 0.0);
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if gap(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    eprintln!("first chordwise frequency equals the spin at γ = {lo:.4}");
    assert!((lo - 3.88).abs() < 0.01, "{lo}");
}

/// Order 2 has no geometric stiffening: its flapwise frequencies stay at the
/// non-rotating values; orders 3 and 4 stiffen alike. About the
/// undeflected, stretched state (u' ≤ γ²ρAL²/(2EA) = 5e-7 at γ = 10 on
/// this beam) the second-order measures' tangents of orders 3 and 4 differ
/// by terms of order EI u'² (1e-9 and below); the small-strain ones by
/// EA u'² from `¼EA(u'² + w'²)²`, u' times the stiffening itself, so their
/// orders 3, 4 and 6 agree to 1e-6.
#[test]
fn geometric_stiffening_is_what_raises_the_flapwise_frequencies() {
    for kinematics in [Kinematics::SecondOrder, Kinematics::SmallStrain] {
        let model = |order: u8| {
            let mut m = unit_beam(Fields::Xz, order, 16);
            m.kinematics = kinematics;
            m
        };
        let orders: Vec<ModelSpec> = kinematics.orders().iter().map(|&o| model(o)).collect();
        let tolerance = match kinematics {
            Kinematics::SecondOrder => 1e-9,
            Kinematics::SmallStrain => 1e-6,
        };
        for (gamma, l1, _) in FLAPWISE {
            let l: Vec<f64> = orders
                .iter()
                .map(|m| modes(m, gamma, 1).unwrap().modes[0].nondimensional)
                .collect();
            eprintln!(
                "{kinematics}, γ = {gamma}: λ₁ of orders {:?}: {l:.7?} (table {l1})",
                kinematics.orders()
            );
            assert!(
                (l[0] / 3.51602 - 1.0).abs() < 1e-5,
                "order 2 must not stiffen: {}",
                l[0]
            );
            for w in l[1..].windows(2) {
                assert!(
                    (w[0] / w[1] - 1.0).abs() < tolerance,
                    "{kinematics}: {} vs {}",
                    w[0],
                    w[1]
                );
            }
        }
    }
}

/// The linear model's in-plane frequency vanishes at Ω equal to the
/// non-rotating first frequency: with K_ref = −Ω²M for spin about z, the
/// quadratic problem has λ = 0 exactly when det(K − Ω²M) = 0.
#[test]
fn the_linear_in_plane_frequency_vanishes_at_the_first_bending_frequency() {
    let m = unit_beam(Fields::Xy, 2, 16);
    let spins: Vec<f64> = (0..=40).map(|k| k as f64 * 0.1).collect();
    let results = campbell(&m, &spins, 3).unwrap();
    let zeros = in_plane_zero_crossings(&results);
    let omega_1 = modes(&m, 0.0, 1).unwrap().modes[0].omega;
    eprintln!("linear in-plane frequency reaches zero at Ω = {zeros:?} (ω₁ = {omega_1:.5})");
    assert_eq!(zeros.len(), 1);
    // Linear interpolation of ω² across a 0.1 rad/s step.
    assert!(
        (zeros[0] / omega_1 - 1.0).abs() < 1e-3,
        "{} vs {omega_1}",
        zeros[0]
    );
    // Past it the mode diverges.
    let past = results.iter().find(|r| r.omega > 3.6).unwrap();
    assert!(past.modes.iter().any(|m| m.growth_rate > 0.0));
}

/// Non-rotating: the Euler-Bernoulli values (β₁L)² = 3.51602, (β₂L)² = 22.0345,
/// (β₃L)² = 61.6972, converging as h⁴ (cubic Hermite, consistent mass), and
/// the first axial mode (π/2)·sqrt(EA/ρA)/L, classified as axial.
#[test]
fn non_rotating_frequencies_are_the_euler_bernoulli_and_bar_values() {
    let exact = [3.516015, 22.034492, 61.697214];
    let errors: Vec<f64> = [4, 8, 16]
        .iter()
        .map(|&n| {
            let r = modes(&unit_beam(Fields::Xy, 2, n), 0.0, 3).unwrap();
            (r.modes[2].omega / exact[2] - 1.0).abs()
        })
        .collect();
    let rates: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    eprintln!("third bending mode errors for 4/8/16 elements: {errors:?}, rates {rates:?}");
    // ω² converges as h⁴, so ω as well (the relative errors are halved).
    assert!(rates.iter().all(|r| (3.5..4.5).contains(r)), "{rates:?}");
    let r = modes(&unit_beam(Fields::Xy, 2, 16), 0.0, 3).unwrap();
    // Errors of 16 elements at the h⁴ rate above: 1e-7, 5e-6, 4e-5.
    for (k, tol) in [1e-6, 1e-5, 5e-5].into_iter().enumerate() {
        let err = (r.modes[k].omega / exact[k] - 1.0).abs();
        assert!(err < tol, "mode {}: {} ({err:e})", k + 1, r.modes[k].omega);
    }
    // A bar mode among the bending modes: EA = 100 N gives (π/2)·10 = 15.708 rad/s.
    let mut bar = unit_beam(Fields::Xy, 2, 16);
    bar.segments[0].section.ea = 100.0;
    let r = modes(&bar, 0.0, 3).unwrap();
    let axial = r
        .modes
        .iter()
        .find(|m| m.kind == ModeKind::Axial)
        .expect("an axial mode");
    let expect = std::f64::consts::FRAC_PI_2 * 10.0;
    assert!(
        (axial.omega / expect - 1.0).abs() < 1e-6,
        "{} vs {expect}",
        axial.omega
    );
    assert_eq!(axial.index, 2, "between the first and second bending modes");
}

/// A small free vibration about the steady spin, integrated in time, has the
/// frequency of the first flapwise mode of the linearization.
#[test]
fn free_vibration_about_the_steady_spin_has_the_modal_frequency() {
    let gamma = 6.0;
    let mut m = unit_beam(Fields::Xz, 4, 8);
    let modal = modes(&m, gamma, 1).unwrap();
    let mode = &modal.modes[0];
    m.motion.omega[2] = Some(MotionProfile::constant(gamma));
    m.solver.rho_inf = 1.0;
    let period = std::f64::consts::TAU / mode.omega;
    m.solver.dt = period / 400.0;
    m.solver.t_end = 12.0 * period;
    let mut sim = Simulation::of::<XzCubicAxialSecondOrderO4>(&m).unwrap();
    sim.initialize(InitialState::Static).unwrap();
    let steady = sim.state().q.clone();
    let q: Vec<f64> = steady
        .iter()
        .zip(&mode.shape)
        .map(|(s, x)| s + 1e-6 * x)
        .collect();
    sim.set_state(&q, &vec![0.0; q.len()]).unwrap();
    let w0 = modal.steady_tip[2];
    let (_, rows) = run_records(&mut sim, m.solver.dt);
    let samples: Vec<(f64, f64)> = rows.iter().map(|r| (r.t, r.tip[2] - w0)).collect();
    let crossings: Vec<f64> = samples
        .windows(2)
        .filter(|w| w[0].1 > 0.0 && w[1].1 <= 0.0)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * w[0].1 / (w[0].1 - w[1].1))
        .collect();
    let measured = std::f64::consts::TAU * (crossings.len() - 1) as f64
        / (crossings.last().unwrap() - crossings[0]);
    // Trapezoidal period elongation (ωh)²/12 = 2e-5 at 400 steps a period.
    eprintln!("time domain ω = {measured:.6}, modal ω = {:.6}", mode.omega);
    assert!(
        (measured / mode.omega - 1.0).abs() < 1e-4,
        "{measured} vs {}",
        mode.omega
    );
}

/// The state-space model about the steady spin: the frequencies of its A
/// are the modal frequencies, and the input (the joint's angular
/// acceleration) drives the beam.
#[test]
fn state_space_model_has_the_modal_frequencies() {
    // EA = 1e3 N keeps the axial frequencies near the bending ones, so that a
    // plain dense eigensolver on A is accurate to 1e-6.
    let mut m = unit_beam(Fields::Xy, 4, 6);
    m.segments[0].section.ea = 1e3;
    let ss = state_space(&m, 1.0).unwrap();
    let n = ss.a.len();
    assert_eq!(ss.b.len(), n);
    assert_eq!(ss.c.len(), 3);
    assert_eq!(ss.outputs, ["tip_u", "tip_v", "root_bending_moment"]);
    let a = frequencies_of(&ss.a);
    let r = modes(&m, 1.0, 2).unwrap();
    for mode in &r.modes {
        let close = a.iter().any(|w| (w - mode.omega).abs() < 1e-6 * mode.omega);
        assert!(
            close,
            "mode at {} not among A's frequencies {a:?}",
            mode.omega
        );
    }
    // The input enters the lateral accelerations: the Euler force −ρA ω̇ x
    // pushes every lateral unknown the same way.
    assert!(ss.b.iter().any(|row| row[0] != 0.0));
}

/// The frequencies (positive imaginary parts of the eigenvalues) of a dense matrix.
fn frequencies_of(a: &[Vec<f64>]) -> Vec<f64> {
    let n = a.len();
    let m = nalgebra::DMatrix::from_fn(n, n, |i, j| a[i][j]);
    m.complex_eigenvalues()
        .iter()
        .filter(|z| z.im > 0.0)
        .map(|z| z.im)
        .collect()
}

/// Mass-proportional damping D = aM shifts every eigenvalue to
/// λ = −a/2 ± i·sqrt(ω² − a²/4), so |λ| = ω and the damping ratio is
/// exactly a/(2ω) mode by mode (e.g. Clough & Penzien, Dynamics of
/// Structures, §12-5).
#[test]
fn damping_ratios_of_mass_proportional_damping() {
    let mut m = unit_beam(Fields::Xy, 2, 8);
    let a = 0.4;
    m.damping.mass = a;
    let r = modes(&m, 0.0, 3).unwrap();
    for mode in &r.modes {
        let zeta = a / (2.0 * mode.omega);
        let damped = (mode.omega.powi(2) - a * a / 4.0).sqrt();
        assert!(
            (mode.damping_ratio / zeta - 1.0).abs() < 1e-6,
            "{} vs {zeta}",
            mode.damping_ratio
        );
        assert!(
            (mode.omega_damped / damped - 1.0).abs() < 1e-6,
            "{} vs {damped}",
            mode.omega_damped
        );
    }
}

/// The spin axis is any joint axis (`flexbeam modes --axis`): an x-z beam
/// spinning about y is the x-y beam spinning about z seen in another plane
/// (the same chordwise frequencies with Coriolis coupling, in-plane), and a
/// beam spinning about its own axis x feels only the centrifugal softening
/// of its lateral motion, `ρA Ω² s` with no Coriolis coupling in one plane,
/// so its discrete frequencies are `ω² = ω₀² − Ω²` exactly (rigid-body
/// kinematics of the rotating frame), in-plane, until they vanish at Ω = ω₀.
#[test]
fn the_spin_may_be_about_any_joint_axis() {
    use flexbeam::modal::modes_about;
    use flexbeam_generated::Axis;
    for order in [2u8, 6] {
        let xy = unit_beam(Fields::Xy, order, 16);
        let xz = unit_beam(Fields::Xz, order, 16);
        for gamma in [2.0, 5.0] {
            let a = modes_about(&xy, Axis::Z, gamma, 3).unwrap();
            let b = modes_about(&xz, Axis::Y, gamma, 3).unwrap();
            assert_eq!(b.axis, "y");
            // (A divergent mode of the linear model above γ = 3.516 has
            // ω = 0 and its growth rate.)
            let close = |x: f64, y: f64| (x - y).abs() <= 1e-10 * x.abs().max(y.abs());
            for (ma, mb) in a.modes.iter().zip(&b.modes) {
                assert!(
                    close(ma.omega, mb.omega) && close(ma.growth_rate, mb.growth_rate),
                    "order {order}, γ = {gamma}: {ma:?} vs {mb:?}"
                );
                assert_eq!(ma.kind, mb.kind);
            }
            assert_eq!(b.modes[0].kind, ModeKind::InPlane);
        }
    }
    let beam = unit_beam(Fields::Xy, 2, 16);
    let still = modes_about(&beam, flexbeam_generated::Axis::X, 0.0, 2).unwrap();
    for spin in [1.0, 3.0] {
        let spinning = modes_about(&beam, flexbeam_generated::Axis::X, spin, 2).unwrap();
        let lateral = |r: &flexbeam::modal::ModalResult| {
            r.modes
                .iter()
                .find(|m| m.kind == ModeKind::InPlane)
                .unwrap()
                .omega
        };
        let expect = (lateral(&still).powi(2) - spin * spin).sqrt();
        let got = lateral(&spinning);
        eprintln!("spin {spin} about x: lateral ω {got:.9} (√(ω₀² − Ω²) = {expect:.9})");
        assert!((got / expect - 1.0).abs() < 1e-9, "{got} vs {expect}");
    }
}

/// `modes.json` gives each mode's shape as nodal amplitudes per field: the
/// first bending mode of the non-rotating cantilever is the Euler-Bernoulli
/// shape `cosh βx − cos βx − σ(sinh βx − sin βx)`, βL = 1.875104,
/// σ = 0.734096 (any vibration text, e.g. Blevins, Formulas for Natural
/// Frequency and Mode Shape, table 8-1), here normalized at the tip.
#[test]
fn mode_shapes_are_nodal_amplitudes_per_field() {
    let beam = unit_beam(Fields::Xz, 2, 16);
    let result = modes(&beam, 0.0, 1).unwrap();
    let mode = &result.modes[0];
    assert_eq!(result.nodes.len(), 17);
    assert!(mode.amplitudes["u"].iter().all(|u| u.abs() < 1e-9));
    let w = &mode.amplitudes["w"];
    let (beta, sigma) = (1.875_104_068_7, 0.734_095_514_4);
    let exact = |x: f64| {
        let b = beta * x;
        b.cosh() - b.cos() - sigma * (b.sinh() - b.sin())
    };
    let tip = w[16];
    for (k, &x) in result.nodes.iter().enumerate() {
        let error = (w[k] / tip - exact(x) / exact(1.0)).abs();
        assert!(
            error < 1e-5,
            "node {k} at x = {x}: {} vs {}",
            w[k] / tip,
            exact(x) / exact(1.0)
        );
    }
    assert_eq!(w[0], 0.0, "the clamp holds w");
    let json = serde_json::to_value(&result).unwrap();
    assert_eq!(json["modes"][0]["shape"]["w"].as_array().unwrap().len(), 17);
    assert_eq!(json["nodes"].as_array().unwrap().len(), 17);
}
