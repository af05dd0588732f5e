//! Coupling groups of the strain energy (`model.couplings`): axial-bending,
//! bending-bending and bending-torsion terms switched off at model orders
//! 3 and 4.
//!
//! Sources: the rotating cantilever's flapwise frequencies (Wright et al.
//! 1982, `reference::rotating`) and the non-rotating cantilever's
//! `β₁L = 1.875104` (VALIDATION.md): the rise of the flap frequency with the
//! spin is the geometric stiffening that the axial-bending terms carry
//! (Kane, Ryan & Banerjee 1987), so without them it stays the non-rotating
//! one, while the in-plane (chordwise) frequency keeps the centrifugal
//! softening of the reference motion, `λ_c² = λ₀² − γ²`. With every group
//! off the fields are independent: a spatial beam under a tip force is the
//! two planar ones, and bending twists nothing.

use flexbeam::equilibrium::{StaticOutcome, solve_static};
use flexbeam::modal::{ModeKind, modes_about};
use flexbeam::model::ModelSpec;
use flexbeam_generated::StrainModel as _;
use flexbeam_generated::{
    ALL_COUPLINGS, AXIAL_BENDING, Axis, BENDING_BENDING, BENDING_TORSION, BeamElement, CATALOGUE,
    Field, Fields, Kinematics, with_variant_at,
};
use flexbeam_tests::reference::rotating::FLAPWISE;
use flexbeam_tests::support::{Rng, random_inputs, unit_spatial_beam};

/// Every subset of `groups`.
fn subsets(groups: u8) -> impl Iterator<Item = u8> {
    (0..=ALL_COUPLINGS).filter(move |m| m & !groups == 0)
}

/// The coupled kernels with every group kept are the whole energy's; for
/// every subset of groups kept the residual is the gradient of that
/// subset's energy and the residual-only kernel agrees; and a group's terms
/// are those of its fields (they vanish with them).
fn check_variant<K: BeamElement>() {
    let n = K::NDOF;
    let mut rng = Rng(11);
    for _ in 0..3 {
        let mut e = random_inputs(&mut rng);
        e.flow = Default::default();
        let q = rng.vec(n, 0.3);
        let (mut r, mut k) = (vec![0.0; n], vec![0.0; n * n]);
        K::Strain::strain_nonlinear(&e, &q, &mut r, &mut k);
        let (mut rc, mut kc) = (vec![0.0; n], vec![0.0; n * n]);
        K::Strain::strain_nonlinear_coupled(&e, &q, ALL_COUPLINGS, &mut rc, &mut kc);
        let scale = r.iter().chain(&k).fold(1.0_f64, |m, x| m.max(x.abs()));
        for (a, b) in r.iter().chain(&k).zip(rc.iter().chain(&kc)) {
            assert!((a - b).abs() < 1e-12 * scale, "all kept: {a} vs {b}");
        }
        let whole = K::Strain::strain_energy(&e, &q);
        assert!(
            (K::Strain::strain_energy_coupled(&e, &q, ALL_COUPLINGS) - whole).abs()
                < 1e-12 * whole.abs().max(1.0)
        );
        let residual = |kept: u8| {
            let mut r = vec![0.0; n];
            K::Strain::strain_nonlinear_residual_coupled(&e, &q, kept, &mut r);
            r
        };
        for kept in subsets(K::Strain::COUPLING_GROUPS) {
            let (mut r1, mut k1) = (vec![0.0; n], vec![0.0; n * n]);
            K::Strain::strain_nonlinear_coupled(&e, &q, kept, &mut r1, &mut k1);
            let r2 = residual(kept);
            for (a, b) in r1.iter().zip(&r2) {
                assert!((a - b).abs() < 1e-13 * scale);
            }
            // The residual is the energy's gradient (central differences).
            let h = 1e-6;
            for j in 0..n {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[j] += h;
                qm[j] -= h;
                let diff = (K::Strain::strain_energy_coupled(&e, &qp, kept)
                    - K::Strain::strain_energy_coupled(&e, &qm, kept))
                    / (2.0 * h);
                let mut kq = vec![0.0; n * n];
                K::stiffness(&e, &mut kq);
                let linear: f64 = (0..n).map(|i| kq[j * n + i] * q[i]).sum();
                assert!(
                    (diff - linear - r1[j]).abs() < 1e-6 * scale,
                    "kept {kept:#b}, row {j}: {diff} vs {}",
                    linear + r1[j]
                );
            }
        }
        // A group's terms vanish with the fields it couples: with u zero,
        // switching the axial-bending terms off changes nothing; likewise
        // w for bending-bending and φ for bending-torsion.
        for (group, field) in [
            (AXIAL_BENDING, Field::U),
            (BENDING_BENDING, Field::W),
            (BENDING_TORSION, Field::Phi),
        ] {
            if K::Strain::COUPLING_GROUPS & group == 0 {
                continue;
            }
            let mut q0 = q.clone();
            for (j, value) in q0.iter_mut().enumerate() {
                if K::DOFS[j % K::DOFS.len()].field == field {
                    *value = 0.0;
                }
            }
            let (a, b) = (
                K::Strain::strain_energy_coupled(&e, &q0, ALL_COUPLINGS),
                K::Strain::strain_energy_coupled(&e, &q0, ALL_COUPLINGS & !group),
            );
            assert!(
                (a - b).abs() < 1e-13 * a.abs().max(1.0),
                "{group:#b}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn coupled_kernels_keep_exactly_the_kept_groups() {
    let mut count = 0;
    for v in CATALOGUE.iter().filter(|v| v.coupling_groups != 0) {
        with_variant_at!(v.fields, v.element, v.kinematics, v.rotation_order, v.order, K => check_variant::<K>())
            .expect("a catalogue variant");
        count += 1;
    }
    // Both families at orders 3 and 4, both interpolations, three field
    // sets; the spatial small-strain ones at both rotation orders.
    assert_eq!(count, 2 * 2 * 3 * 2 + 2 * 2);
}

fn flap_and_lag(m: &ModelSpec, gamma: f64) -> (f64, f64) {
    let r = modes_about(m, Axis::Z, gamma, 8).expect("modes");
    let first = |kind: ModeKind| {
        r.modes
            .iter()
            .find(|mode| mode.kind == kind)
            .map(|mode| mode.nondimensional)
            .expect("a mode of the kind")
    };
    (first(ModeKind::OutOfPlane), first(ModeKind::InPlane))
}

/// Without the axial-bending terms the spinning cantilever loses its
/// geometric stiffening: the flap frequency stays the non-rotating one and
/// the lag frequency falls as `√(λ₀² − γ²)`; with them, the published table.
#[test]
fn the_axial_bending_terms_are_the_geometric_stiffening() {
    let lambda0 = 1.875104_f64.powi(2);
    for kinematics in [Kinematics::SmallStrain, Kinematics::SecondOrder] {
        let mut m = unit_spatial_beam(kinematics, 4, 16);
        m.segments[0].section.ea = 1e8;
        m.segments[0].section.rho_ip = 1e-9;
        for (gamma, l1, _) in FLAPWISE
            .into_iter()
            .filter(|row| row.0 > 0.0 && row.0 < 3.0)
        {
            let (flap, _) = flap_and_lag(&m, gamma);
            assert!(
                (flap / l1 - 1.0).abs() < 2e-5,
                "{kinematics}: {flap} vs {l1}"
            );
            let mut off = m.clone();
            off.couplings = ALL_COUPLINGS & !AXIAL_BENDING;
            let (flap, lag) = flap_and_lag(&off, gamma);
            let lag_expect = (lambda0 * lambda0 - gamma * gamma).sqrt();
            eprintln!(
                "{kinematics}, γ = {gamma}: axial-bending off: flap {flap:.6} (non-rotating {lambda0:.6}), lag {lag:.6} ({lag_expect:.6}); on: {l1}"
            );
            assert!((flap / lambda0 - 1.0).abs() < 1e-6, "{flap} vs {lambda0}");
            assert!(
                (lag / lag_expect - 1.0).abs() < 1e-6,
                "{lag} vs {lag_expect}"
            );
        }
    }
}

fn static_tip(m: &ModelSpec) -> ([f64; 3], f64) {
    let result = solve_static(m, 10, &mut |_| {}).expect("model");
    assert!(
        matches!(result.outcome, StaticOutcome::Converged),
        "{:?}",
        result.outcome
    );
    let e = result.equilibrium.expect("equilibrium");
    (e.tip, e.tip_phi)
}

/// With every group off the fields do not feel each other: a spatial beam
/// under a tip force in y and z deflects as the planar x-y beam under the y
/// part and the x-z beam under the z part (both without axial-bending
/// terms), and does not twist; with the bending-bending terms back it
/// deflects differently, and with the bending-torsion ones back (unequal
/// stiffnesses) it twists.
#[test]
fn with_every_group_off_the_fields_are_independent() {
    let force = [0.0, 1.0, 1.5];
    let mut spatial = unit_spatial_beam(Kinematics::SmallStrain, 4, 8);
    spatial.segments[0].section.eiz = 4.0;
    spatial.tip_load.force = force;
    spatial.couplings = 0;
    let (tip, phi) = static_tip(&spatial);
    for (fields, component) in [(Fields::Xy, 1), (Fields::Xz, 2)] {
        let mut planar = spatial.clone();
        planar.fields = fields;
        planar.tip_load.force = [0.0; 3];
        planar.tip_load.force[component] = force[component];
        let (planar_tip, _) = static_tip(&planar);
        eprintln!(
            "{fields}: spatial {} planar {}",
            tip[component], planar_tip[component]
        );
        assert!(
            (tip[component] - planar_tip[component]).abs() < 1e-9,
            "{tip:?} vs {planar_tip:?}"
        );
        assert!(planar_tip[0].abs() < 1e-12);
    }
    assert!(
        phi.abs() < 1e-12 && tip[0].abs() < 1e-12,
        "{tip:?}, φ {phi}"
    );
    let mut bending = spatial.clone();
    bending.couplings = BENDING_BENDING;
    let (coupled, _) = static_tip(&bending);
    assert!((coupled[1] - tip[1]).abs() > 1e-4, "{coupled:?} vs {tip:?}");
    let mut torsion = spatial.clone();
    torsion.couplings = BENDING_TORSION | BENDING_BENDING;
    let (_, twist) = static_tip(&torsion);
    eprintln!("twist with bending-torsion terms {twist:.3e}");
    assert!(twist.abs() > 1e-5, "{twist}");
}
