//! The exact-kinematics reference model (tests/src/oracle/exact.rs) against
//! the large-deflection references, and the model error of the generated
//! measure families against it.
//!
//! Sources: the elastica of a cantilever under a dead transverse tip force
//! (Bisshopp & Drucker 1945; Mattiasson 1981; tests/src/reference/
//! elastica.rs), the circle of a pure tip moment, and docs/FORMULATION.md
//! section 2a for the model errors of the second-order measures
//! (3.0e-2 / 7.2e-2 of L in the tip deflection at PL²/EI = 1 / 3, 16
//! cubic-axial elements, EA L²/EI = 2e5).

use flexbeam::modal::modes_of;
use flexbeam_generated::{
    ElementKind, Fields, XyCubicAxialSecondOrderO2, XyCubicAxialSecondOrderO4,
    XyCubicAxialSmallStrainO2, XyCubicAxialSmallStrainO4, XyCubicAxialSmallStrainO6,
    XzCubicAxialSecondOrderO4, XzCubicAxialSmallStrainO6,
};
use flexbeam_tests::model_error::{kane_frequencies, spin_up_records};
use flexbeam_tests::oracle::exact::ExactElement;
use flexbeam_tests::oracle::exact_variants::{ExactXyCubicAxial, ExactXzCubicAxial};
use flexbeam_tests::reference::elastica::{
    Tip, tip_force_extensible, tip_force_inextensible, tip_moment,
};
use flexbeam_tests::reference::rotating::FLAPWISE;
use flexbeam_tests::support::kane_section;
use flexbeam_tests::support::{cantilever_model, history_error, max_abs_tip_v, unit_beam};
use flexbeam_tests::tip_load::{Generated, StrainModel, TipLoad, TipLoadedCantilever, TipState};

/// Kane's beam, L = 10 m: EA L²/EI = 2e5.
const LENGTH: f64 = 10.0;

fn cantilever(elements: usize) -> TipLoadedCantilever {
    TipLoadedCantilever {
        elements,
        length: LENGTH,
        section: kane_section(),
    }
}

fn slenderness() -> f64 {
    let s = kane_section();
    s.ea * LENGTH * LENGTH / s.eiz
}

/// The tip under PL²/EI = `load` (transverse) or ML/EI = `moment`, over L.
fn solve<M: StrainModel + ?Sized>(
    model: &M,
    elements: usize,
    load: f64,
    moment: f64,
    steps: usize,
) -> Tip {
    let ei = kane_section().eiz;
    let tip_load = TipLoad {
        axial: 0.0,
        lateral: load * ei / (LENGTH * LENGTH),
        moment: moment * ei / LENGTH,
    };
    let (_, TipState { u, s, rotation }) = cantilever(elements)
        .solve(model, tip_load, steps)
        .expect("static equilibrium");
    Tip {
        u: u / LENGTH,
        v: s / LENGTH,
        rotation,
    }
}

/// `[1.2e-3, 4.5e-6]`-style list for the logs.
fn sci(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:.2e}")).collect();
    format!("[{}]", items.join(", "))
}

fn distance(a: &Tip, b: &Tip) -> f64 {
    (a.u - b.u).abs().max((a.v - b.v).abs())
}

/// The exact model converges to the extensible elastica (its own
/// continuum limit, EA L²/EI = 2e5, shooting solution) at the element's
/// rate or faster, and at 16 elements it lies within twice the
/// extensibility effect (~P/EA) of the inextensible elliptic-integral
/// values.
#[test]
fn exact_model_follows_the_elastica_under_a_tip_force() {
    let model = ExactElement::new(Fields::Xy, ElementKind::CubicAxial);
    for load in [1.0, 3.0] {
        let continuum = tip_force_extensible(load, slenderness(), 2000);
        let inextensible = tip_force_inextensible(load);
        let errors: Vec<f64> = [8, 16, 32]
            .iter()
            .map(|&n| distance(&solve(&model, n, load, 0.0, 10), &continuum))
            .collect();
        let at16 = solve(&model, 16, load, 0.0, 10);
        eprintln!(
            "PL²/EI = {load}: exact model − extensible elastica at 8/16/32 elements: {}; 16 elements − inextensible: {:.2e}",
            sci(&errors),
            distance(&at16, &inextensible)
        );
        // The nodal tip converges faster than h⁴ (measured ratios 37-60 per
        // halving from 8 elements on).
        for w in errors.windows(2) {
            assert!(w[0] > 16.0 * w[1], "{errors:?}");
        }
        assert!(errors[2] < 1e-6, "{errors:?}");
        assert!(distance(&at16, &inextensible) < 2.0 * load / slenderness());
    }
}

/// The pure tip moment: the exact model rolls the beam into the circle of
/// radius EI/M (tip at L(sin t/t, (1 − cos t)/t), t = ML/EI), the full
/// circle included, with the error falling at the element's rate as the
/// mesh is refined; it does not depend on the extensibility (no axial
/// force).
#[test]
fn exact_model_rolls_into_the_circle_under_a_tip_moment() {
    let model = ExactElement::new(Fields::Xy, ElementKind::CubicAxial);
    for t in [0.5, 1.0, 2.0, std::f64::consts::PI, std::f64::consts::TAU] {
        let circle = tip_moment(t);
        let steps = (4.0 * t).ceil() as usize;
        let errors: Vec<f64> = [4, 8, 16, 32]
            .iter()
            .map(|&n| distance(&solve(&model, n, 0.0, t, steps), &circle))
            .collect();
        let tip = solve(&model, 16, 0.0, t, steps);
        eprintln!(
            "ML/EI = {t:.4}: tip error / L at 4/8/16/32 elements {}; rotation {:.12} (t)",
            sci(&errors),
            tip.rotation
        );
        assert!((tip.rotation - t).abs() < 1e-3 * t.max(1.0));
        for w in errors.windows(2) {
            assert!(w[0] > 12.0 * w[1], "{errors:?}");
        }
        assert!(errors[2] < 1e-5 * t * t, "{errors:?}");
    }
}

/// Model error of the second-order measures (the generated order 4, full
/// squares) in statics: 16 cubic-axial elements, EA L²/EI = 2e5, against
/// the exact-kinematics model of the same mesh (model error) and the
/// inextensible elastica. Source: docs/FORMULATION.md section 2a,
/// transverse tip deflection off by 3.0e-2 L at PL²/EI = 1 and 7.2e-2 L at
/// PL²/EI = 3.
#[test]
fn second_order_measures_miss_the_large_deflection_elastica() {
    let exact = ExactElement::new(Fields::Xy, ElementKind::CubicAxial);
    let second_order = Generated::<XyCubicAxialSecondOrderO4>::new();
    for (load, published) in [(1.0, 3.0e-2), (3.0, 7.2e-2)] {
        let elastica = tip_force_inextensible(load);
        let reference = solve(&exact, 16, load, 0.0, 10);
        let model = solve(&second_order, 16, load, 0.0, 10);
        let deflection_error = (model.v - elastica.v).abs();
        eprintln!(
            "PL²/EI = {load}: second-order order 4: v/L = {:.6}, u/L = {:.6}; exact model v/L = {:.6}, u/L = {:.6}; elastica v/L = {:.6}: |Δv|/L = {deflection_error:.2e} (FORMULATION {published:.1e}), model error {:.2e}",
            model.v,
            model.u,
            reference.v,
            reference.u,
            elastica.v,
            distance(&model, &reference)
        );
        // Two significant digits as published.
        assert!(
            (deflection_error / published - 1.0).abs() < 0.05,
            "{deflection_error} vs {published}"
        );
    }
}

/// Model error of both measure families on the Kane spin-up: the runtime
/// runs the generated variants and the exact-kinematics variant (16
/// cubic-axial elements, dt = 1e-3, the same generalized-α steps), and the
/// tip histories differ, relative to the peak tip deflection, by:
/// - the second-order measures (order 4, full squares): 7.6e-4, 2.5e-3 and
///   4.2e-3 at Ωs = 2, 4, 6 rad/s. Source: docs/FORMULATION.md section 2a
///   (measured there against a geometrically exact ANCF peer); agreement to
///   3 % of each value (two published digits and a different exact
///   reference);
/// - the small-strain measures, the default (order 6, their whole energy):
///   within 5e-6 (Ωs = 2, 4) and 1e-5 (Ωs = 6); truncated at order 4 within
///   1e-5 (Ωs = 2, 4) and 5e-5 (Ωs = 6). FORMULATION.md section 2a measured
///   an independent implementation of these measures at 6e-7, 8e-7, 1.7e-6
///   (order 6) and 6e-7, 6e-6, 2.3e-5 (order 4).
#[test]
fn spin_up_model_error_of_both_measure_families() {
    let bounds = [
        (2.0, 7.6e-4, 5e-6, 1e-5),
        (4.0, 2.5e-3, 5e-6, 1e-5),
        (6.0, 4.2e-3, 1e-5, 5e-5),
    ];
    for (spin, published, whole_bound, truncated_bound) in bounds {
        let exact = spin_up_records::<ExactXyCubicAxial>(spin, 16, 1e-3);
        let second_order = spin_up_records::<XyCubicAxialSecondOrderO4>(spin, 16, 1e-3);
        let whole = spin_up_records::<XyCubicAxialSmallStrainO6>(spin, 16, 1e-3);
        let truncated = spin_up_records::<XyCubicAxialSmallStrainO4>(spin, 16, 1e-3);
        let error = history_error(&second_order, &exact);
        let whole_error = history_error(&whole, &exact);
        let truncated_error = history_error(&truncated, &exact);
        eprintln!(
            "Ωs = {spin}: peak tip deflection {:.4} m; model error: second-order {error:.3e} (FORMULATION {published:.1e}), small-strain order 6 {whole_error:.2e}, order 4 {truncated_error:.2e}",
            max_abs_tip_v(&exact)
        );
        assert!(
            (error / published - 1.0).abs() < 0.03,
            "{error:e} vs {published:e}"
        );
        assert!(whole_error < whole_bound, "Ωs = {spin}: {whole_error:e}");
        assert!(
            truncated_error < truncated_bound,
            "Ωs = {spin}: {truncated_error:e}"
        );
    }
}

/// The runtime's modal analysis with the exact-kinematics variants: the
/// flapwise frequencies of a nearly inextensible unit beam (EA = 1e8 N,
/// 16 elements) match the published table to five digits, the chordwise
/// ones with Coriolis coupling follow `λ_c² = λ_f² − γ²` (the inextensible
/// relation, VALIDATION.md) to 1e-6; on Kane's extensible beam
/// (EA L²/EI = 2e5) the second-order measures' first chordwise frequency is
/// 3.9e-4 too high at γ = 10 (docs/FORMULATION.md section 2a), their
/// flapwise one closer.
#[test]
fn rotating_frequencies_of_the_exact_model() {
    let (flap, chord) = (unit_beam(Fields::Xz, 4, 16), unit_beam(Fields::Xy, 4, 16));
    for (gamma, l1, l2) in FLAPWISE {
        let f = modes_of::<ExactXzCubicAxial>(&flap, gamma, 2).expect("modes");
        let c = modes_of::<ExactXyCubicAxial>(&chord, gamma, 2).expect("modes");
        let (a, b) = (f.modes[0].nondimensional, f.modes[1].nondimensional);
        eprintln!("γ = {gamma:4}: exact model flapwise λ₁ = {a:.5} ({l1}), λ₂ = {b:.5} ({l2})");
        assert!((a / l1 - 1.0).abs() < 2e-5 && (b / l2 - 1.0).abs() < 2e-5);
        for k in 0..2 {
            let expect = (f.modes[k].omega.powi(2) - gamma * gamma).sqrt();
            assert!(
                (c.modes[k].omega / expect - 1.0).abs() < 1e-6,
                "γ = {gamma}, mode {}",
                k + 1
            );
        }
    }
    let exact = kane_frequencies::<ExactXyCubicAxial>(10.0, 16)[0];
    let second_order = kane_frequencies::<XyCubicAxialSecondOrderO4>(10.0, 16)[0];
    let error = second_order / exact - 1.0;
    let flap_error = kane_frequencies::<XzCubicAxialSecondOrderO4>(10.0, 16)[0]
        / kane_frequencies::<ExactXzCubicAxial>(10.0, 16)[0]
        - 1.0;
    eprintln!(
        "Kane's beam, γ = 10: chordwise λ₁ exact {exact:.7}, second-order {second_order:.7}: {error:.2e}; flapwise λ₁ {flap_error:.2e}"
    );
    assert!((error / 3.9e-4 - 1.0).abs() < 0.03, "{error:e}");
    assert!(flap_error.abs() < error);
    // The small-strain default: within 3e-5 of the exact model in both
    // planes (FORMULATION.md section 2a: within 2e-5 in an independent
    // implementation).
    let whole = kane_frequencies::<XyCubicAxialSmallStrainO6>(10.0, 16)[0] / exact - 1.0;
    let whole_flap = kane_frequencies::<XzCubicAxialSmallStrainO6>(10.0, 16)[0]
        / kane_frequencies::<ExactXzCubicAxial>(10.0, 16)[0]
        - 1.0;
    eprintln!(
        "γ = 10: small-strain order 6: chordwise λ₁ {whole:.2e}, flapwise λ₁ {whole_flap:.2e}"
    );
    assert!(
        whole.abs() < 3e-5 && whole_flap.abs() < 3e-5,
        "{whole:e}, {whole_flap:e}"
    );
    // The linear model is one for both families: the same kernels, so the
    // same frequencies bit for bit (and no stiffening: Euler-Bernoulli's
    // 3.51602 at any spin, tests/tests/rotating_modes.rs).
    assert_eq!(
        kane_frequencies::<XyCubicAxialSmallStrainO2>(10.0, 16),
        kane_frequencies::<XyCubicAxialSecondOrderO2>(10.0, 16)
    );
}

/// The runtime's statics (`InitialState::Static`, the scene's tip load,
/// load stepping) with the exact-kinematics variant and with the generated
/// order 4 agree with the tests crate's own static solver of the same
/// elements (tests/src/tip_load.rs), under the tip force PL²/EI = 3 and the
/// tip moment ML/EI = π: two independent assemblies, load paths and Newton
/// solvers of one equilibrium (the runtime's moment works on the rotation
/// of the tip section, as the tests crate's).
#[test]
fn runtime_statics_agree_with_the_tests_crate_statics() {
    use flexbeam::model::InitialState;
    use flexbeam::simulate::Simulation;
    use flexbeam_generated::BeamElement;
    fn runtime_tip<K: BeamElement>(force: f64, moment: f64) -> Option<Tip> {
        let ei = kane_section().eiz;
        let mut spec = cantilever_model(Fields::Xy, ElementKind::CubicAxial, 4, 16, LENGTH);
        spec.initial = InitialState::Static;
        spec.tip_load.force = [0.0, force * ei / (LENGTH * LENGTH), 0.0];
        spec.tip_load.moment = [0.0, 0.0, moment * ei / LENGTH];
        let mut sim = Simulation::of::<K>(&spec).expect("model");
        sim.initialize(spec.initial).ok()?;
        let tip = sim.record().tip;
        Some(Tip {
            u: tip[0] / LENGTH,
            v: tip[1] / LENGTH,
            rotation: f64::NAN,
        })
    }
    let exact = ExactElement::new(Fields::Xy, ElementKind::CubicAxial);
    let second_order = Generated::<XyCubicAxialSecondOrderO4>::new();
    for (force, moment, steps) in [(3.0, 0.0, 10), (0.0, std::f64::consts::PI, 26)] {
        let ours = solve(&exact, 16, force, moment, steps);
        let runtime = runtime_tip::<ExactXyCubicAxial>(force, moment).expect("runtime statics");
        let d = distance(&ours, &runtime);
        eprintln!(
            "PL²/EI = {force}, ML/EI = {moment:.4}: exact model, runtime − tests crate statics {d:.1e} (tip u/L {:.6}, v/L {:.6})",
            ours.u, ours.v
        );
        assert!(d < 1e-9, "{d:e}");
    }
    let ours = solve(&second_order, 16, 3.0, 0.0, 10);
    let runtime = runtime_tip::<XyCubicAxialSecondOrderO4>(3.0, 0.0).expect("runtime statics");
    let d = distance(&ours, &runtime);
    eprintln!("PL²/EI = 3: second-order order 4, runtime − tests crate statics {d:.1e}");
    assert!(d < 1e-9, "{d:e}");
}

/// Prints the model-error table (docs/model-error.md): each generated
/// measure family and order against the exact-kinematics model on the same
/// mesh (16 elements), and against itself refined (64 elements). Run with
/// `cargo test -p flexbeam-tests --test exact_kinematics model_error_table -- --ignored --nocapture`
/// (a few minutes). A new variant is added with one line per helper:
/// `static_rows`, `spin_up_rows`, `chordwise_rows`, `flapwise_rows`. The
/// linear model (order 2) is one for both families: its rows are listed
/// once, as the second-order family's.
#[test]
#[ignore = "minutes: prints the model-error table of docs/model-error.md"]
fn model_error_table() {
    use flexbeam_generated::{
        XyCubicAxialSecondOrderO3, XyCubicAxialSmallStrainO3, XzCubicAxialSecondOrderO2,
        XzCubicAxialSecondOrderO3, XzCubicAxialSmallStrainO3, XzCubicAxialSmallStrainO4,
    };
    use flexbeam_tests::model_error::{
        chordwise_rows, exact_spin_up_rows, flapwise_rows, markdown, spin_up_references,
        spin_up_rows, static_rows,
    };
    let exact = ExactElement::new(Fields::Xy, ElementKind::CubicAxial);
    let mut rows = Vec::new();
    rows.extend(static_rows("exact kinematics", &exact));
    rows.extend(static_rows(
        "second-order, order 2",
        &Generated::<XyCubicAxialSecondOrderO2>::new(),
    ));
    rows.extend(static_rows(
        "second-order, order 3",
        &Generated::<XyCubicAxialSecondOrderO3>::new(),
    ));
    rows.extend(static_rows(
        "second-order, order 4",
        &Generated::<XyCubicAxialSecondOrderO4>::new(),
    ));
    rows.extend(static_rows(
        "small-strain, order 3",
        &Generated::<XyCubicAxialSmallStrainO3>::new(),
    ));
    rows.extend(static_rows(
        "small-strain, order 4",
        &Generated::<XyCubicAxialSmallStrainO4>::new(),
    ));
    rows.extend(static_rows(
        "small-strain, order 6",
        &Generated::<XyCubicAxialSmallStrainO6>::new(),
    ));
    let references = spin_up_references();
    rows.extend(exact_spin_up_rows(&references));
    rows.extend(spin_up_rows::<XyCubicAxialSecondOrderO2>(
        "second-order, order 2",
        &references,
    ));
    rows.extend(spin_up_rows::<XyCubicAxialSecondOrderO3>(
        "second-order, order 3",
        &references,
    ));
    rows.extend(spin_up_rows::<XyCubicAxialSecondOrderO4>(
        "second-order, order 4",
        &references,
    ));
    rows.extend(spin_up_rows::<XyCubicAxialSmallStrainO3>(
        "small-strain, order 3",
        &references,
    ));
    rows.extend(spin_up_rows::<XyCubicAxialSmallStrainO4>(
        "small-strain, order 4",
        &references,
    ));
    rows.extend(spin_up_rows::<XyCubicAxialSmallStrainO6>(
        "small-strain, order 6",
        &references,
    ));
    rows.extend(chordwise_rows::<ExactXyCubicAxial>("exact kinematics"));
    rows.extend(chordwise_rows::<XyCubicAxialSecondOrderO2>(
        "second-order, order 2",
    ));
    rows.extend(chordwise_rows::<XyCubicAxialSecondOrderO3>(
        "second-order, order 3",
    ));
    rows.extend(chordwise_rows::<XyCubicAxialSecondOrderO4>(
        "second-order, order 4",
    ));
    rows.extend(chordwise_rows::<XyCubicAxialSmallStrainO3>(
        "small-strain, order 3",
    ));
    rows.extend(chordwise_rows::<XyCubicAxialSmallStrainO4>(
        "small-strain, order 4",
    ));
    rows.extend(chordwise_rows::<XyCubicAxialSmallStrainO6>(
        "small-strain, order 6",
    ));
    rows.extend(flapwise_rows::<ExactXzCubicAxial>("exact kinematics"));
    rows.extend(flapwise_rows::<XzCubicAxialSecondOrderO2>(
        "second-order, order 2",
    ));
    rows.extend(flapwise_rows::<XzCubicAxialSecondOrderO3>(
        "second-order, order 3",
    ));
    rows.extend(flapwise_rows::<XzCubicAxialSecondOrderO4>(
        "second-order, order 4",
    ));
    rows.extend(flapwise_rows::<XzCubicAxialSmallStrainO3>(
        "small-strain, order 3",
    ));
    rows.extend(flapwise_rows::<XzCubicAxialSmallStrainO4>(
        "small-strain, order 4",
    ));
    rows.extend(flapwise_rows::<XzCubicAxialSmallStrainO6>(
        "small-strain, order 6",
    ));
    println!("{}", markdown(&rows));
}
