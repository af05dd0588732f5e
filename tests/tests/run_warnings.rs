//! The model-range warnings a run raises (`flexbeam::range_watch`): each is
//! triggered by a scene made for it, and the shipped scenes raise none.

use flexbeam::model::{InitialState, ModelSpec};
use flexbeam::range_watch::RunWarningKind;
use flexbeam::simulate::Outcome;
use flexbeam_generated::{ElementKind, Kinematics};
use flexbeam_tests::support::{kane_spin_up, simulate_records};
#[cfg(feature = "spatial")]
use flexbeam_tests::support::{load_scene, workspace_root};

/// Kane's beam (EI = 1.4e4 N m², L = 10 m) in static equilibrium under a
/// dead tip force of PL²/EI = 2 (280 N): the inextensible elastica puts
/// the tip at v = 0.493 L (Bisshopp & Drucker 1945; docs/model-error.md),
/// beyond the 0.2 L of the second-order measures but within the whole
/// small-strain energy's range (no limit).
fn bent_kane_beam(kinematics: Kinematics, order: u8) -> ModelSpec {
    let mut m = kane_spin_up(order, ElementKind::CubicAxial, 8, 0.0);
    m.motion.omega[2] = None;
    m.kinematics = kinematics;
    m.tip_load.force = [0.0, 280.0, 0.0];
    m.initial = InitialState::Static;
    m.solver.t_end = 0.05;
    m
}

fn run_kinds(spec: &ModelSpec) -> (Outcome, Vec<RunWarningKind>, Vec<String>) {
    let (result, _) = simulate_records(spec);
    let kinds = result.warnings.iter().map(|w| w.kind).collect();
    let texts = result.warnings.iter().map(|w| w.message.clone()).collect();
    (result.outcome, kinds, texts)
}

/// A tip deflection of 0.49 L warns with the second-order measures (their
/// range is 0.2 L), naming the measures, the fraction and the page of the
/// evidence; the whole small-strain energy stays quiet.
#[test]
fn a_deflection_beyond_the_measures_range_warns() {
    let (outcome, kinds, texts) = run_kinds(&bent_kane_beam(Kinematics::SecondOrder, 4));
    assert_eq!(outcome, Outcome::Completed);
    assert_eq!(kinds, [RunWarningKind::Deflection], "{texts:?}");
    let text = &texts[0];
    assert!(
        text.contains("at t = 0 s")
            && text.contains("beyond the 0.2 L that the second-order measures")
            && text.contains("docs/model-error.md"),
        "{text}"
    );
    let (outcome, kinds, texts) = run_kinds(&bent_kane_beam(Kinematics::SmallStrain, 6));
    assert_eq!(outcome, Outcome::Completed);
    assert!(kinds.is_empty(), "{texts:?}");
}

/// The linear model spun up to 3× its critical spin (the first bending
/// frequency 3.516 √(EI/ρAL⁴) = 3.80 rad/s, above which its chordwise
/// stiffness is negative: docs/model-error.md) grows without bound: the
/// run warns of it before it stops or ends.
#[test]
fn a_linear_model_above_its_critical_spin_warns_of_unbounded_growth() {
    let mut m = kane_spin_up(2, ElementKind::CubicAxial, 8, 11.4);
    m.solver.t_end = 15.0;
    let (_, kinds, texts) = run_kinds(&m);
    assert!(
        kinds.contains(&RunWarningKind::UnboundedGrowth),
        "{kinds:?} {texts:?}"
    );
    let text = texts
        .iter()
        .find(|t| t.contains("grows without bound"))
        .unwrap();
    assert!(text.contains("try model.order = 4"), "{text}");
    // The same spin with the nonlinear model: no growth.
    let mut m = kane_spin_up(6, ElementKind::CubicAxial, 8, 11.4);
    m.solver.t_end = 15.0;
    let (outcome, kinds, texts) = run_kinds(&m);
    assert_eq!(outcome, Outcome::Completed);
    assert!(
        !kinds.contains(&RunWarningKind::UnboundedGrowth),
        "{texts:?}"
    );
}

/// A fixed step of 0.1 s gives Kane's beam's first mode (ω₁ = 3.80 rad/s,
/// T₁ = 1.65 s) 16.5 steps per period, fewer than the 20 generalized-α
/// needs: a warning at t = 0 naming the mode, the count and a step that
/// would do; at 0.05 s (33 steps) none.
#[test]
fn too_few_steps_per_period_of_the_lowest_mode_warn() {
    let mut m = kane_spin_up(6, ElementKind::CubicAxial, 8, 4.0);
    m.solver.dt = 0.1;
    m.solver.t_end = 0.2;
    m.output.every = 0.1;
    let (_, kinds, texts) = run_kinds(&m);
    assert_eq!(kinds, [RunWarningKind::StepsPerPeriod], "{texts:?}");
    let text = &texts[0];
    // ω₁ from the linearized model to 1 %: 3.80 rad/s (Euler-Bernoulli).
    let omega: f64 = text
        .split("ω = ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap();
    assert!((omega / 3.80 - 1.0).abs() < 0.01, "{text}");
    assert!(
        text.contains("the lowest mode") && text.contains("16.") && text.contains("needs 20"),
        "{text}"
    );
    m.solver.dt = 0.05;
    let (_, kinds, texts) = run_kinds(&m);
    assert!(kinds.is_empty(), "{texts:?}");
}

/// Every shipped scene runs to its end without a model-range warning.
// Every shipped scene, the spatial ones among them.
#[cfg(feature = "spatial")]
#[test]
fn the_shipped_scenes_raise_no_run_warning() {
    let mut names: Vec<String> = std::fs::read_dir(workspace_root().join("scenes"))
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 10, "{names:?}");
    for name in &names {
        let m = load_scene(name, &[]);
        let (result, _) = simulate_records(&m);
        assert_eq!(result.outcome, Outcome::Completed, "{name}");
        assert!(result.warnings.is_empty(), "{name}: {:?}", result.warnings);
    }
}
