//! The model error of the generated spatial measure families: each
//! generated variant against the geometrically exact spatial element
//! (tests/src/oracle/exact_spatial.rs: engineering strain, the exact
//! curvature of the smallest-rotation section frame twisted by φ, no
//! truncation) run by the same runtime code on the same mesh, so the
//! difference is the error of the strain measures alone (the exact variant
//! is the generated element type with the exact strain model: its inertia,
//! loads and mesh are the generated ones). Beside it, the discretization
//! error of the default (small-strain, order 6, exact in rotation): 16
//! against 32 elements.
//!
//! Two cases with large three-dimensional motion:
//! - static: a cantilever under a dead tip force with components in y and
//!   z (tip rotations 0.6-0.7 rad), with equal and with unequal bending
//!   stiffnesses (the latter a space curve that twists);
//! - dynamic: the cantilever carried through a yaw-and-pitch maneuver of
//!   its joint under gravity.

use flexbeam::equilibrium::{StaticOutcome, solve_static_of};
use flexbeam::model::{ModelSpec, RotationSpec};
use flexbeam::simulate::{Outcome, Record, Simulation};
use flexbeam_generated::{
    BeamElement, Kinematics, XyzCubicAxialSecondOrderO4, XyzCubicAxialSmallStrainExactO6,
    XyzCubicAxialSmallStrainO4, XyzCubicAxialSmallStrainP2O4,
};
use flexbeam_tests::oracle::exact_spatial::ExactXyzCubicAxial;
use flexbeam_tests::support::{run_records, unit_spatial_beam};
use std::path::Path;

/// Elements of the model-error comparisons.
const ELEMENTS: usize = 16;
/// Elements of the refined mesh of the discretization error.
const REFINED: usize = 32;

fn beam(kinematics: Kinematics, order: u8, elements: usize) -> ModelSpec {
    unit_spatial_beam(kinematics, order, elements)
}

/// The tip quantities compared: u, v, w (over L = 1 m) and the twist φ.
const QUANTITIES: [&str; 4] = ["u", "v", "w", "phi"];

fn tip_of(r: &Record) -> [f64; 4] {
    [r.tip[0], r.tip[1], r.tip[2], r.tip_phi]
}

/// Largest magnitude of a rotation-vector component of the tip section.
fn rotation_of(r: &Record) -> f64 {
    r.tip_rotation.iter().fold(0.0, |m: f64, x| m.max(x.abs()))
}

/// `[1.2e-3, …]` for the logs.
fn sci(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:.2e}")).collect();
    format!("[{}]", items.join(", "))
}

/// The row of the table: the largest component of each comparison.
fn table_row(case: &str, columns: &[[f64; 4]; 4]) {
    let worst = |c: &[f64; 4]| c.iter().fold(0.0, |m: f64, x| m.max(*x));
    eprintln!(
        "| {case} | {:.2e} | {:.2e} | {:.2e} | {:.2e} |",
        worst(&columns[0]),
        worst(&columns[1]),
        worst(&columns[2]),
        worst(&columns[3])
    );
}

fn header() {
    eprintln!(
        "| case | small-strain O6, exact in rotation (default) | small-strain O4, series p = 3 | second-order O4 | discretization of the default (16 vs 32) |"
    );
    eprintln!("|---|---|---|---|---|");
}

// ---------------------------------------------------------------------------
// Static: a dead tip force in y and z
// ---------------------------------------------------------------------------

/// Load steps of the static path.
const STEPS: usize = 10;

/// The equilibrium under the tip force of variant `K` (its measures and
/// order set in the model as well), `[u, v, w, φ]` at the tip and the
/// tip's largest rotation component.
fn static_tip<K: BeamElement>(
    case: &StaticCase,
    kinematics: Kinematics,
    order: u8,
    elements: usize,
) -> ([f64; 4], f64) {
    let mut spec = beam(kinematics, order, elements);
    spec.segments[0].section.eiz = case.eiz;
    spec.tip_load.force = case.force;
    let name = format!("{kinematics} order {order}, {elements} elements");
    let result = solve_static_of::<K>(&spec, name.clone(), STEPS, &mut |_| {}).expect("model");
    assert!(
        matches!(result.outcome, StaticOutcome::Converged),
        "{name}: {:?}",
        result.outcome
    );
    let record = result.equilibrium.expect("the full-load equilibrium");
    (tip_of(&record), rotation_of(&record))
}

fn difference(a: &[f64; 4], b: &[f64; 4]) -> [f64; 4] {
    std::array::from_fn(|k| (a[k] - b[k]).abs())
}

/// A static case: the tip dead force (N, with EI_y = 1 N m², L = 1 m: in
/// units of EI_y/L²) and EI_z.
struct StaticCase {
    name: &'static str,
    force: [f64; 3],
    eiz: f64,
    /// Upper bounds of the four comparisons (model error of the default,
    /// O6 exact in rotation, of the series O4 and of second-order O4;
    /// discretization of the default), over L or rad.
    bounds: [f64; 4],
    /// Lower bound of the exact model's largest tip rotation component.
    rotation: f64,
}

/// The four comparisons of a static case; logs them and checks the bounds.
fn static_comparison(case: &StaticCase) {
    let ss = Kinematics::SmallStrain;
    let (exact, rotation) = static_tip::<ExactXyzCubicAxial>(case, ss, 6, ELEMENTS);
    // The default, exact in rotation: against the exact kinematics on the
    // same mesh (its model error) and against itself refined.
    let (er, _) = static_tip::<XyzCubicAxialSmallStrainExactO6>(case, ss, 6, ELEMENTS);
    let (er_fine, _) = static_tip::<XyzCubicAxialSmallStrainExactO6>(case, ss, 6, REFINED);
    let (er_model, er_disc) = (difference(&er, &exact), difference(&er, &er_fine));
    eprintln!(
        "static {}: exact in rotation (the default): model |Δ{QUANTITIES:?}| = {}, 16 vs 32 {}",
        case.name,
        sci(&er_model),
        sci(&er_disc)
    );
    assert!(er_model.iter().all(|d| *d < 1e-6), "{er_model:?}");
    assert!(er_disc.iter().all(|d| *d < case.bounds[3]), "{er_disc:?}");
    let (o4, _) = static_tip::<XyzCubicAxialSmallStrainO4>(case, ss, 4, ELEMENTS);
    let (so4, _) =
        static_tip::<XyzCubicAxialSecondOrderO4>(case, Kinematics::SecondOrder, 4, ELEMENTS);
    // The rotation order p = 2 of the series, beside p = 3.
    let (p2, _) = static_tip::<XyzCubicAxialSmallStrainP2O4>(case, ss, 4, ELEMENTS);
    let p2_error = difference(&p2, &exact);
    eprintln!(
        "static {}: small-strain O4, series p = 2: |Δ{QUANTITIES:?}| = {}",
        case.name,
        sci(&p2_error)
    );
    let columns = [
        er_model,
        difference(&o4, &exact),
        difference(&so4, &exact),
        er_disc,
    ];
    eprintln!(
        "static {}: F = {:?}, EI_z = {}: exact tip {QUANTITIES:?} = {}, largest tip rotation {rotation:.3} rad",
        case.name,
        case.force,
        case.eiz,
        sci(&exact)
    );
    for (name, c) in [
        "small-strain O6, exact in rotation",
        "small-strain O4, series p = 3",
        "second-order O4",
        "default 16 vs 32",
    ]
    .iter()
    .zip(&columns)
    {
        eprintln!("  {name}: |Δ{QUANTITIES:?}| = {}", sci(c));
    }
    header();
    table_row(case.name, &columns);
    assert!(rotation > case.rotation, "{rotation}");
    // The rotation order of the series: bent in a plane through the axis
    // (equal stiffnesses: n_x = 0) both orders are the same measures.
    if case.eiz == 1.0 {
        assert!(
            difference(&p2, &o4).iter().all(|d| *d < 1e-9),
            "{p2:?} vs {o4:?}"
        );
    }
    for (c, bound) in columns.iter().zip(case.bounds) {
        for x in c {
            assert!(*x < bound, "{c:?} above {bound}");
        }
    }
}

/// Compares with: the exact-kinematics element on the same 16-element mesh
/// (model error), and the same model on 32 elements (discretization), at
/// the tip (u, v, w over L, φ in rad).
///
/// EI_y = EI_z, dead force (0, 1, 1.5)·EI/L²: with a section of equal
/// bending stiffnesses a dead force bends the beam in the fixed plane
/// through the axis and the force (an elastica in an inclined plane, no
/// twist: n_x = 0 everywhere), where the small-strain curvature is exact
/// up to the stretch (docs/spatial.md). So the default's model error (O6,
/// exact in rotation) is the stretch effect, ~EI/(EA L²) times the
/// rotation squared (measured 1.3e-7), the O4 series' is its truncation of
/// the energy at degree 4 (2.0e-2),
/// the second-order measures' their missing u'² terms and their twist
/// measure `φ' + v''w'`, which twists the beam by 7e-2 rad where the exact
/// beam does not twist at all. The discretization error (2.2e-5 at 16
/// elements) is that of the planar elastica. Bounds: the measured values
/// rounded up by about half (a deterministic solve: they fail if the
/// measures, the exact oracle or the statics change).
#[test]
fn static_tip_force_in_an_inclined_plane() {
    static_comparison(&StaticCase {
        name: "static, EI_y = EI_z, F = (0, 1, 1.5)",
        force: [0.0, 1.0, 1.5],
        eiz: 1.0,
        bounds: [2e-7, 3e-2, 1e-1, 3.5e-5],
        rotation: 0.55,
    });
}

/// As [`static_tip_force_in_an_inclined_plane`] with EI_z = 4 EI_y and the
/// force (0, 2, 1.5)·EI_y/L²: the unequal stiffnesses turn the deflection
/// away from the force, and as the tip rotates the force's components in
/// the section axes change along the beam, so the axis becomes a space
/// curve (n_x ≠ 0) and twists: the truly three-dimensional case, where the
/// series' truncation of the twist reference showed (the retired O6 series
/// at p = 3: 1.97e-2 rad of twist error; the default, exact in rotation:
/// 9.4e-8 rad).
#[test]
fn static_tip_force_with_unequal_bending_stiffnesses() {
    static_comparison(&StaticCase {
        name: "static, EI_z = 4 EI_y, F = (0, 2, 1.5)",
        force: [0.0, 2.0, 1.5],
        eiz: 4.0,
        // Measured 1.8e-7, 2.53e-2, 6.85e-2, 1.7e-5; largest tip rotation
        // 0.687 rad, tip twist −0.206 rad.
        bounds: [3e-7, 4e-2, 1e-1, 2.5e-5],
        rotation: 0.6,
    });
}

// ---------------------------------------------------------------------------
// Dynamic: a yaw-and-pitch maneuver under gravity
// ---------------------------------------------------------------------------

/// The maneuver: the joint frame yaws (about z) by [`YAW`] and pitches
/// (about the new y) by [`PITCH`], both smooth steps over [`MANEUVER`] s
/// from t = 0, under gravity [`GRAVITY`] along −z (inertial).
const YAW: f64 = std::f64::consts::FRAC_PI_2;
/// Pitch angle, rad (negative: the beam's tip rises).
const PITCH: f64 = -std::f64::consts::FRAC_PI_6;
/// Duration of the maneuver, s.
const MANEUVER: f64 = 1.5;
/// Gravity, m/s².
const GRAVITY: f64 = 2.0;
/// End of the run, s.
const T_END: f64 = 3.0;

fn maneuver_model(kinematics: Kinematics, order: u8, elements: usize) -> ModelSpec {
    let mut m = beam(kinematics, order, elements);
    let step = |to: f64| {
        let profile = flexbeam::motion::Profile::SmoothStep {
            from: 0.0,
            to,
            start: 0.0,
            duration: MANEUVER,
        };
        profile.build(Path::new(".")).expect("valid profile")
    };
    let zero = flexbeam::motion::Profile::Constant { value: 0.0 }
        .build(Path::new("."))
        .expect("valid profile");
    m.motion.rotation = Some(RotationSpec {
        sequence: RotationSpec::sequence_of("zyx").expect("a sequence"),
        angles: [step(YAW), step(PITCH), zero],
    });
    m.motion.gravity = [0.0, 0.0, -GRAVITY];
    m.solver.t_end = T_END;
    m
}

/// The records of the maneuver run by the runtime with variant `K`.
fn maneuver_records<K: BeamElement>(
    kinematics: Kinematics,
    order: u8,
    elements: usize,
) -> Vec<Record> {
    let spec = maneuver_model(kinematics, order, elements);
    let mut sim = Simulation::of::<K>(&spec).expect("the maneuver model sets up");
    sim.initialize(spec.initial).expect("initial state");
    let (outcome, rows) = run_records(&mut sim, spec.output.every);
    assert_eq!(
        outcome,
        Outcome::Completed,
        "{kinematics} order {order}, {elements} elements"
    );
    rows
}

/// Per tip quantity, `max_t |x(t) − x_ref(t)| / max_t |x_ref(t)|` for u, v,
/// w, and `max_t |φ(t) − φ_ref(t)|` (rad) for the twist, whose peak is small
/// (an equal-stiffness section twists only through the twist reference).
fn history_errors(rows: &[Record], reference: &[Record]) -> [f64; 4] {
    assert_eq!(rows.len(), reference.len());
    std::array::from_fn(|k| {
        let (mut diff, mut peak): (f64, f64) = (0.0, 0.0);
        for (a, b) in rows.iter().zip(reference) {
            assert!((a.t - b.t).abs() < 1e-9);
            diff = diff.max((tip_of(a)[k] - tip_of(b)[k]).abs());
            peak = peak.max(tip_of(b)[k].abs());
        }
        if k == 3 { diff } else { diff / peak }
    })
}

/// Compares with: the exact-kinematics element on the same 16-element mesh
/// (model error) and the same model on 32 elements (discretization), the
/// tip histories `[u, v, w, φ]` relative to the reference's peak of each.
///
/// The beam (first bending frequency 3.52 rad/s) starts at rest and
/// undeformed while gravity 2 m/s² (a static sag of g L⁴/8EI = 0.25 L)
/// pulls along −z, and the joint yaws 90° and pitches 30° up in 1.5 s
/// (peak rate ~2 rad/s, peak acceleration ~6 rad/s²): the beam lags, droops
/// and swings in both planes with tip rotations of the order of a radian
/// (logged). Bounds: the measured values rounded up by about half
/// (deterministic runs; they fail if the measures, the exact oracle or the
/// stepper change). The history errors also accumulate the phase drift of
/// the vibration.
#[test]
fn yaw_and_pitch_maneuver_under_gravity() {
    let exact = maneuver_records::<ExactXyzCubicAxial>(Kinematics::SmallStrain, 6, ELEMENTS);
    let er =
        maneuver_records::<XyzCubicAxialSmallStrainExactO6>(Kinematics::SmallStrain, 6, ELEMENTS);
    let er_fine =
        maneuver_records::<XyzCubicAxialSmallStrainExactO6>(Kinematics::SmallStrain, 6, REFINED);
    let (er_model, er_disc) = (history_errors(&er, &exact), history_errors(&er, &er_fine));
    eprintln!(
        "maneuver: exact in rotation (the default): model {}, 16 vs 32 {}",
        sci(&er_model),
        sci(&er_disc)
    );
    let o4 = maneuver_records::<XyzCubicAxialSmallStrainO4>(Kinematics::SmallStrain, 4, ELEMENTS);
    let so4 = maneuver_records::<XyzCubicAxialSecondOrderO4>(Kinematics::SecondOrder, 4, ELEMENTS);
    let columns = [
        er_model,
        history_errors(&o4, &exact),
        history_errors(&so4, &exact),
        er_disc,
    ];
    let peaks: [f64; 4] =
        std::array::from_fn(|k| exact.iter().map(|r| tip_of(r)[k].abs()).fold(0.0, f64::max));
    let rotation = exact.iter().map(rotation_of).fold(0.0, f64::max);
    eprintln!(
        "maneuver yaw {YAW:.3}, pitch {PITCH:.3} rad over {MANEUVER} s, g = {GRAVITY} m/s² along −z, to {T_END} s: exact peak |tip {QUANTITIES:?}| = {}, peak tip rotation {rotation:.3} rad",
        sci(&peaks)
    );
    for (name, c) in [
        "small-strain O6, exact in rotation",
        "small-strain O4, series p = 3",
        "second-order O4",
        "default 16 vs 32",
    ]
    .iter()
    .zip(&columns)
    {
        eprintln!("  {name}: max|Δ{QUANTITIES:?}|/peak = {}", sci(c));
    }
    header();
    let row: Vec<String> = columns
        .iter()
        .map(|c| format!("{:.2e} (φ {:.1e} rad)", c[0].max(c[1]).max(c[2]), c[3]))
        .collect();
    eprintln!(
        "| maneuver: yaw 90°, pitch 30°, gravity | {} |",
        row.join(" | ")
    );
    // Measured: peak tip rotation 1.445 rad; u, v, w relative errors
    // (largest) 1.16 (O4), 1.77 (second-order O4), 2.45e-3 (discretization
    // of the retired O6 series, 2.5e-3 of the default's); twist errors
    // 0.078, 0.297 rad.
    assert!(rotation > 1.2, "{rotation}");
    let largest = |c: &[f64; 4]| c[0].max(c[1]).max(c[2]);
    // The default, exact in rotation. Measured: 1.9e-5 of the peak of the
    // exact kinematics (v; u 1.2e-5, w 1.4e-5) and 1.0e-6 rad of twist, the
    // same with 8 Gauss points (the small-strain measures against the
    // engineering strain of the exact kinematics, not the quadrature):
    // 2,500 times below the retired O6 series at p = 3 (4.67e-2, twist
    // 0.103 rad), beside a discretization error of 2.5e-3.
    assert!(
        largest(&er_model) < 3e-5 && er_model[3] < 2e-6,
        "{er_model:?}"
    );
    assert!(largest(&er_disc) < 4e-3, "{er_disc:?}");
    // The degree-4 energies lose the motion at these rotations: their tip
    // histories differ from the exact one by more than half its peak.
    assert!(largest(&columns[1]) > 0.5, "{:?}", columns[1]);
    assert!(largest(&columns[2]) > 0.5, "{:?}", columns[2]);
    assert!(columns[3][3] < 7e-4, "{:?}", columns[3]);
}
