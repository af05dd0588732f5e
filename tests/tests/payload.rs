//! A rigid payload's rotary inertia at the tip (`tip.rotary_inertia`).
//!
//! Sources: the clamped shaft with a disk at its free end (e.g. Meirovitch,
//! Fundamentals of Vibrations, 2001, §8.6): `φ = sin βx`, the disk's
//! `GJ φ'(L) = J_x ω² φ(L)` with `ω = β√(GJ/ρI_p)` give
//! `βL tan βL = ρI_p L/J_x`; the cantilever with a rotary inertia at its
//! tip (Meirovitch §8.5, the boundary term of `½J ẇ'(L)²` in Hamilton's
//! principle): `EI w'''(L) = 0` and `EI w''(L) = J ω² w'(L)`, solved below
//! for β with `ω² = β⁴EI/ρA`; it tends to the clamped-free beam as J → 0
//! and to the clamped-guided one (`tan βL + tanh βL = 0`) as J → ∞.

use flexbeam::modal::{ModeKind, modes_about};
use flexbeam_generated::{Axis, Fields};
use flexbeam_tests::support::unit_beam;
// What the tests of the payload on the spatial fields use.
#[cfg(feature = "spatial")]
use {
    flexbeam::system::{Assembly, BeamSystem},
    flexbeam_generated::{BeamElement, PointInputs, PointKernel, XyzCubicAxialSmallStrainExactO6},
    flexbeam_tests::support::Rng,
};

/// The angular frequencies of the modes of `kind`, lowest first.
fn frequencies(r: &flexbeam::modal::ModalResult, kind: ModeKind) -> Vec<f64> {
    r.modes
        .iter()
        .filter(|mode| mode.kind == kind)
        .map(|mode| mode.omega)
        .collect()
}

/// The smallest root above `from` of `f` (scan, then bisection).
fn root(f: impl Fn(f64) -> f64, from: f64) -> f64 {
    let step = 1e-3;
    let mut a = from;
    while f(a).signum() == f(a + step).signum() {
        a += step;
    }
    let mut b = a + step;
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if f(a).signum() == f(m).signum() {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// The payload kernels' mass matrix at rest is the textbook one: `J_z` on
/// the slope v', `J_y` on w', `J_x` on the twist.
#[cfg(feature = "spatial")]
#[test]
fn the_payload_mass_is_its_principal_moments_on_the_tip_rotations() {
    type K = <XyzCubicAxialSmallStrainExactO6 as BeamElement>::Payload;
    let p = PointInputs {
        rotary_inertia: [0.3, 0.5, 0.7],
        ..PointInputs::default()
    };
    let n = K::UNKNOWNS.len();
    let mut m = vec![0.0; n * n];
    K::mass_matrix(&p, &mut m);
    let expect = [0.0, 0.7, 0.5, 0.3];
    for i in 0..n {
        for j in 0..n {
            let e = if i == j { expect[i] } else { 0.0 };
            assert_eq!(m[i * n + j], e, "{i} {j}");
        }
    }
}

/// The twist of a clamped shaft with a disk at its tip: the first three
/// torsion frequencies for `J_x/(ρI_p L)` = 0.1, 1, 10.
#[cfg(feature = "spatial")]
#[test]
fn a_shaft_with_a_tip_disk_has_the_textbook_torsion_frequencies() {
    let mut m = unit_beam(Fields::Xyz, 2, 16);
    let s = &mut m.segments[0].section;
    s.gj = 1.0;
    s.rho_ip = 0.1;
    let (gj, rho_ip) = (s.gj, s.rho_ip);
    for ratio in [0.1, 1.0, 10.0] {
        m.tip_rotary_inertia = [ratio * rho_ip, 0.0, 0.0];
        let r = modes_about(&m, Axis::Z, 0.0, 16).expect("modes");
        let torsion = frequencies(&r, ModeKind::Torsion);
        assert!(torsion.len() >= 3, "{ratio}: {torsion:?}");
        let mut from = 1e-6;
        for (k, got) in torsion.iter().take(3).enumerate() {
            let b = root(|b| b * b.tan() - 1.0 / ratio, from);
            // Past the pole of tan at (k + ½)π.
            from = (k as f64 + 0.5) * std::f64::consts::PI + 1e-9;
            let exact = b * (gj / rho_ip).sqrt();
            eprintln!(
                "J_x/ρI_pL = {ratio}: torsion {} {got:.6} (exact {exact:.6})",
                k + 1
            );
            assert!(
                (got / exact - 1.0).abs() < 1e-5,
                "{ratio}, mode {}: {got} vs {exact}",
                k + 1
            );
        }
    }
}

/// A cantilever with a rotary inertia J at its tip (x-y bending, `J_z`):
/// the first two bending frequencies for `J/(ρA L³)` = 0.01, 0.1, 1.
#[test]
fn a_cantilever_with_a_tip_rotary_inertia_has_the_exact_frequencies() {
    let mut m = unit_beam(Fields::Xy, 2, 16);
    let (ei, rho_a) = (1.0, 1.0);
    for ratio in [0.01, 0.1, 1.0_f64] {
        m.tip_rotary_inertia = [0.0, 0.0, ratio];
        let r = modes_about(&m, Axis::Z, 0.0, 6).expect("modes");
        let bending = frequencies(&r, ModeKind::InPlane);
        // With w = A(cosh − cos) + B(sinh − sin) (clamped at 0), the tip
        // conditions are a 2 × 2 system in (A, B); its determinant at βL = b.
        let determinant = |b: f64| {
            let (ch, sh, c, s) = (b.cosh(), b.sinh(), b.cos(), b.sin());
            // w', w'', w''' of each basis function at L = 1, divided by the
            // powers of β.
            let (d1a, d1b) = (sh + s, ch - c);
            let (d2a, d2b) = (ch + c, sh + s);
            let (d3a, d3b) = (sh - s, ch + c);
            // EI β² w'' − J ω² β w' with ω² = β⁴ EI/ρA, over EI β².
            let k = ratio * b.powi(3) / rho_a;
            let (m_a, m_b) = (d2a - k * d1a, d2b - k * d1b);
            m_a * d3b - m_b * d3a
        };
        let mut from = 0.5;
        for (k, got) in bending.iter().take(2).enumerate() {
            let b = root(determinant, from);
            from = b + 1e-6;
            let exact = b * b * (ei / rho_a).sqrt();
            eprintln!(
                "J/ρAL³ = {ratio}: bending {} {got:.6} (exact {exact:.6}, βL {b:.6})",
                k + 1
            );
            assert!(
                (got / exact - 1.0).abs() < 1e-5,
                "{ratio}, mode {}: {got} vs {exact}",
                k + 1
            );
        }
    }
}

/// The payload's kinetic energy kernel is `½ q̇ᵀ M q̇` of its mass kernel
/// in the assembled system (joint at rest, fixed length).
#[cfg(feature = "spatial")]
#[test]
fn the_payload_kinetic_energy_is_the_mass_form() {
    let mut m = unit_beam(Fields::Xyz, 6, 4);
    m.segments[0].section.rho_ip = 0.01;
    m.tip_rotary_inertia = [0.2, 0.3, 0.5];
    let mut system = BeamSystem::of::<XyzCubicAxialSmallStrainExactO6>(&m).expect("system");
    let mut parts = system.new_parts();
    system.assemble(0.0, &mut parts, Assembly::Everything);
    let n = system.unknowns();
    let mut rng = Rng(3);
    let q_dot = rng.vec(n, 1.0);
    let mut product = vec![0.0; n];
    parts.mass.mul_vec(&q_dot, &mut product);
    let form: f64 = 0.5 * q_dot.iter().zip(&product).map(|(a, b)| a * b).sum::<f64>();
    let kinetic = system.kinetic_energy(&vec![0.0; n], &q_dot);
    assert!((kinetic / form - 1.0).abs() < 1e-13, "{kinetic} vs {form}");
    // Without the payload the energy is lower by its ½ J ω_s² at the tip.
    let mut bare = m.clone();
    bare.tip_rotary_inertia = [0.0; 3];
    let mut bare = BeamSystem::of::<XyzCubicAxialSmallStrainExactO6>(&bare).expect("system");
    assert!(bare.kinetic_energy(&vec![0.0; n], &q_dot) < kinetic);
}
