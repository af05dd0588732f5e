//! Moments and follower loads on the spatial fields.
//!
//! Sources: the helix of a cantilever under a tip moment alone
//! (`reference::helix`, derived there from the Kirchhoff rod equations and
//! checked by integrating them); Euler-Bernoulli and Saint-Venant statics
//! for the linear model (tip deflection `ML²/(2EI)`, twist `M_x L/GJ`); the
//! planar runs of the same problems, rotated.

use flexbeam::equilibrium::{StaticOutcome, solve_static, solve_static_of};
use flexbeam::model::{LoadPlace, LoadSpec, ModelSpec};
use flexbeam::simulate::Record;
use flexbeam::system::BeamSystem;
use flexbeam_generated::{
    BeamElement, Fields, Kinematics, XyzCubicAxialSecondOrderO4, XyzCubicAxialSmallStrainExactO6,
    XyzCubicAxialSmallStrainO4, XyzCubicAxialSmallStrainP2O4,
};
use flexbeam_tests::oracle::exact_spatial::ExactXyzCubicAxial;
use flexbeam_tests::reference::helix::{
    HelixTip, angle_between, dead_moment, follower_as_dead, from_rotation_vector,
};
use flexbeam_tests::support::{Rng, unit_spatial_beam};

const SS: Kinematics = Kinematics::SmallStrain;
/// Load steps of the static path.
const STEPS: usize = 10;

fn tip_load(moment: [f64; 3], force: [f64; 3], follower: bool) -> LoadSpec {
    LoadSpec {
        at: LoadPlace::Tip,
        force,
        moment,
        follower,
        scale: None,
    }
}

/// The full-load equilibrium of variant `K` (the model's measures and order
/// set to match), or why the load path ended before it.
fn try_equilibrium<K: BeamElement>(spec: &ModelSpec, name: &str) -> Result<Record, String> {
    let result = solve_static_of::<K>(spec, name.to_owned(), STEPS, &mut |_| {}).expect("model");
    match result.outcome {
        StaticOutcome::Converged => Ok(result.equilibrium.expect("the full-load equilibrium")),
        other => Err(format!("{other:?}")),
    }
}

fn equilibrium<K: BeamElement>(spec: &ModelSpec, name: &str) -> Record {
    try_equilibrium::<K>(spec, name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The generalized forces of moments and follower loads and their tangents
/// equal central differences of the residual, with dead and follower
/// moments and forces at the tip and inside an element.
#[test]
fn spatial_load_tangents_equal_differences() {
    let mut spec = unit_spatial_beam(SS, 4, 4);
    // A soft axial stiffness keeps the strain residual, subtracted below,
    // from drowning the differences in its round-off.
    spec.segments[0].section.ea = 1.0;
    spec.tip_load.moment = [0.3, -0.5, 0.7];
    spec.loads = vec![
        LoadSpec {
            at: LoadPlace::At(0.37),
            ..tip_load([0.5, 0.2, -0.3], [0.2, -0.4, 0.6], true)
        },
        tip_load([-0.4, 0.6, 0.25], [0.3, 0.1, -0.2], true),
    ];
    // The loads' part alone: the system with them minus the one without.
    let mut unloaded = spec.clone();
    unloaded.tip_load.moment = [0.0; 3];
    unloaded.loads.clear();
    let mut loaded = BeamSystem::of::<XyzCubicAxialSmallStrainO4>(&spec).expect("system");
    let mut bare = BeamSystem::of::<XyzCubicAxialSmallStrainO4>(&unloaded).expect("system");
    let n = loaded.unknowns();
    let mut rng = Rng(7);
    let q = rng.vec(n, 0.2);
    let residual = |loaded: &mut BeamSystem, bare: &mut BeamSystem, q: &[f64]| {
        let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
        loaded.add_nonlinear(q, &mut a, None);
        bare.add_nonlinear(q, &mut b, None);
        a.iter().zip(&b).map(|(a, b)| a - b).collect::<Vec<f64>>()
    };
    let mut matrix = loaded.new_matrix();
    let mut r = vec![0.0; n];
    loaded.add_nonlinear(&q, &mut r, Some((&mut matrix, 1.0)));
    bare.add_nonlinear(&q, &mut r, Some((&mut matrix, -1.0)));
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    let mut scale: f64 = 0.0;
    let mut asymmetry: f64 = 0.0;
    for j in 0..n {
        let (mut qp, mut qm) = (q.clone(), q.clone());
        qp[j] += h;
        qm[j] -= h;
        let (rp, rm) = (
            residual(&mut loaded, &mut bare, &qp),
            residual(&mut loaded, &mut bare, &qm),
        );
        for i in 0..n {
            let difference = (rp[i] - rm[i]) / (2.0 * h);
            let k = if matrix.in_band(i, j) {
                matrix.get(i, j)
            } else {
                0.0
            };
            worst = worst.max((difference - k).abs());
            scale = scale.max(k.abs());
            if matrix.in_band(j, i) {
                asymmetry = asymmetry.max((k - matrix.get(j, i)).abs());
            }
        }
    }
    eprintln!(
        "load tangent vs differences: {worst:.2e} (largest entry {scale:.2e}); asymmetry {asymmetry:.2e}"
    );
    assert!(worst < 1e-7 * scale, "{worst} of {scale}");
    // Neither a dead nor a follower moment is conservative in 3-D.
    assert!(asymmetry > 1e-3, "{asymmetry}");
}

/// The linear model under a dead tip moment: `v = M_z L²/(2EI_z)`,
/// `w = −M_y L²/(2EI_y)`, `φ = M_x L/GJ`; cubic Hermite bending and the
/// cubic twist reproduce them exactly.
#[test]
fn the_linear_model_takes_the_textbook_moment_deflections() {
    let mut spec = unit_spatial_beam(SS, 2, 4);
    let s = spec.segments[0].section;
    let m = [0.03, -0.02, 0.05];
    spec.tip_load.moment = m;
    let result = solve_static(&spec, 1, &mut |_| {}).expect("model");
    let e = result.equilibrium.expect("equilibrium");
    let exact = [m[2] / (2.0 * s.eiz), -m[1] / (2.0 * s.eiy), m[0] / s.gj];
    let got = [e.tip[1], e.tip[2], e.tip_phi];
    for k in 0..3 {
        assert!(
            (got[k] / exact[k] - 1.0).abs() < 1e-10,
            "{k}: {got:?} vs {exact:?}"
        );
    }
    assert!(e.tip[0].abs() < 1e-15);
}

/// A moment about an axis in the y-z plane bends the spatial beam (equal
/// stiffnesses) in the plane normal to it into the same shape as the planar
/// beam under that moment, turned about x: the spatial measures are the
/// planar ones in any plane through the axis, the twist stays zero (to the
/// static Newton tolerance, 1e-10 of the scaled correction). At
/// β = 0 with an in-plane follower force besides, the spatial run equals the
/// planar one, and the spatial scene reduces to the planar kernels.
#[test]
fn a_moment_about_an_inclined_axis_bends_the_planar_shape_turned() {
    let moment = 2.0; // ML/EI = 2 rad
    let mut planar = unit_spatial_beam(SS, 6, 8);
    planar.fields = Fields::Xy;
    planar.tip_load.moment = [0.0, 0.0, moment];
    let reference = solve_static(&planar, STEPS, &mut |_| {})
        .expect("model")
        .equilibrium
        .expect("equilibrium");
    for beta in [0.0, 0.4, 2.1_f64] {
        let (s, c) = beta.sin_cos();
        let mut spec = unit_spatial_beam(SS, 6, 8);
        spec.tip_load.moment = [0.0, -moment * s, moment * c];
        let e = equilibrium::<XyzCubicAxialSmallStrainExactO6>(&spec, "spatial");
        let v = reference.tip[1];
        let expect = [reference.tip[0], v * c, v * s];
        let error = (0..3).fold(e.tip_phi.abs(), |m: f64, k| {
            m.max((e.tip[k] - expect[k]).abs())
        });
        eprintln!("β = {beta}: spatial vs turned planar {error:.2e} (tip v {v:.4})");
        assert!(
            error < 2e-9,
            "β = {beta}: {:?} φ {} vs {expect:?}",
            e.tip,
            e.tip_phi
        );
    }
    // Both ways: the spatial kernels on a planar problem with an in-plane
    // follower force, and the same scene picking the planar kernels.
    // Newton iterates to round-off here (a softer axial stiffness lowers
    // its floor), so the two runs can be compared to 1e-12.
    let follower = tip_load([0.0; 3], [0.3, -0.8, 0.0], true);
    planar.loads = vec![follower.clone()];
    planar.segments[0].section.ea = 1e3;
    planar.solver.newton_tolerance = 1e-14;
    let reference = solve_static(&planar, STEPS, &mut |_| {}).expect("model");
    let mut spec = unit_spatial_beam(SS, 6, 8);
    spec.segments[0].section.ea = 1e3;
    spec.solver.newton_tolerance = 1e-14;
    spec.tip_load.moment = [0.0, 0.0, moment];
    spec.loads = vec![follower];
    assert_eq!(spec.planar_reduction(), Some(Fields::Xy));
    let spatial = solve_static(&spec, STEPS, &mut |_| {}).expect("model");
    assert!(spatial.variant.starts_with("xyz"), "{}", spatial.variant);
    let (a, b) = (
        spatial.equilibrium.expect("spatial"),
        reference.equilibrium.expect("planar"),
    );
    for k in 0..3 {
        assert!(
            (a.tip[k] - b.tip[k]).abs() < 1e-12,
            "{:?} vs {:?}",
            a.tip,
            b.tip
        );
        assert!((a.tip_rotation[k] - b.tip_rotation[k]).abs() < 1e-12);
    }
    assert_eq!(a.tip_phi, 0.0);
}

/// A helix case: the load, its analytic tip, the bounds of the comparisons.
struct HelixCase {
    name: &'static str,
    /// Tip moment: joint components (dead) or section components (follower).
    moment: [f64; 3],
    follower: bool,
    /// Bounds on the exact-kinematics model's error (the discretization,
    /// 16 elements) and on the default model's (p = 3), tip displacement
    /// over L and frame angle in rad.
    exact_bound: f64,
    default_bound: f64,
}

fn helix_spec(case: &HelixCase, kinematics: Kinematics, order: u8, elements: usize) -> ModelSpec {
    let mut spec = unit_spatial_beam(kinematics, order, elements);
    // The whole small-strain energy's residual (EA L²/EI = 1e6) has a
    // round-off floor a little above the default tolerance here.
    spec.solver.newton_tolerance = 1e-8;
    spec.loads = vec![tip_load(case.moment, [0.0; 3], case.follower)];
    spec
}

/// The largest tip displacement error (over L = 1 m) and the angle between
/// the tip section frames, rad.
fn helix_error(record: &Record, exact: &HelixTip) -> [f64; 2] {
    let displacement = (0..3).fold(0.0, |m: f64, k| {
        m.max((record.tip[k] - exact.displacement[k]).abs())
    });
    let frame = from_rotation_vector(record.tip_rotation);
    [displacement, angle_between(&frame, &exact.frame)]
}

/// One model's errors on a helix case, or why it found no equilibrium.
fn helix_row<K: BeamElement>(
    case: &HelixCase,
    kinematics: Kinematics,
    order: u8,
    elements: usize,
    exact: &HelixTip,
) -> Result<[f64; 2], String> {
    let spec = helix_spec(case, kinematics, order, elements);
    try_equilibrium::<K>(&spec, case.name).map(|record| helix_error(&record, exact))
}

fn helix_comparison(case: &HelixCase) {
    let s = unit_spatial_beam(SS, 6, 1).segments[0].section;
    let dead = if case.follower {
        follower_as_dead(case.moment, s.eiy, s.gj, 1.0)
    } else {
        case.moment
    };
    let exact = dead_moment(dead, s.eiy, s.gj, 1.0);
    let so = Kinematics::SecondOrder;
    let rows = [
        (
            "exact kinematics, 16 elements",
            helix_row::<ExactXyzCubicAxial>(case, SS, 6, 16, &exact),
        ),
        (
            "exact kinematics, 32 elements",
            helix_row::<ExactXyzCubicAxial>(case, SS, 6, 32, &exact),
        ),
        (
            "small-strain O6, exact in rotation (the default)",
            helix_row::<XyzCubicAxialSmallStrainExactO6>(case, SS, 6, 16, &exact),
        ),
        (
            "small-strain O4, series p = 3",
            helix_row::<XyzCubicAxialSmallStrainO4>(case, SS, 4, 16, &exact),
        ),
        (
            "small-strain O4, series p = 2",
            helix_row::<XyzCubicAxialSmallStrainP2O4>(case, SS, 4, 16, &exact),
        ),
        (
            "second-order O4",
            helix_row::<XyzCubicAxialSecondOrderO4>(case, so, 4, 16, &exact),
        ),
    ];
    eprintln!(
        "{} {:?}: exact tip displacement {:?}, tip frame angle {:.3} rad",
        case.name,
        case.moment,
        exact.displacement,
        angle_between(&exact.frame, &from_rotation_vector([0.0; 3]))
    );
    for (name, row) in &rows {
        match row {
            Ok([d, a]) => eprintln!("  {name}: tip {d:.2e} L, frame {a:.2e} rad"),
            Err(e) => eprintln!("  {name}: no equilibrium: {e}"),
        }
    }
    let exact16 = rows[0]
        .1
        .clone()
        .expect("the exact kinematics reach the load");
    assert!(
        exact16[0] < case.exact_bound && exact16[1] < case.exact_bound,
        "{exact16:?}"
    );
    // The exact kinematics converge to the helix with the mesh.
    let exact32 = rows[1]
        .1
        .clone()
        .expect("the exact kinematics reach the load");
    assert!(exact32[0] < exact16[0] / 8.0, "{exact32:?} vs {exact16:?}");
    if case.default_bound.is_finite() {
        let default = rows[2]
            .1
            .clone()
            .expect("the default measures reach the load");
        assert!(
            default[0] < case.default_bound && default[1] < case.default_bound,
            "{default:?}"
        );
    }
}

/// The helix cases: a dead and a follower moment inclined to the axis at
/// two sizes (tip frame rotations of about 0.4 and 0.8 rad).
fn helix_cases(scale: f64) -> [HelixCase; 2] {
    // The default measures are exact in rotation: what is left is their
    // small-strain stretch, ~EI κ²/EA (here EA L²/EI = 1e6; measured 2.1e-9
    // L at 0.4 rad, 3.0e-8 L at 0.8 rad; tests/tests/exact_rotation.rs
    // goes to 6.3 rad at 1e7).
    let default_bound = if scale <= 0.25 { 4e-9 } else { 5e-8 };
    [
        HelixCase {
            name: "dead moment",
            moment: [0.8, -0.6, 1.0].map(|c| c * scale),
            follower: false,
            exact_bound: 1e-8,
            default_bound,
        },
        HelixCase {
            name: "follower moment",
            moment: [0.8, 0.5, -1.0].map(|c| c * scale),
            follower: true,
            exact_bound: 1e-8,
            default_bound,
        },
    ]
}

/// A dead or follower tip moment inclined to the axis winds the beam into
/// a helix about the moment (all three tip displacements and the twist):
/// the exact kinematics and the default small-strain measures (exact in
/// rotation) meet it to the discretization error (falling as h⁴); the
/// series of orders 3 and 4 (printed) with a model error that falls with
/// the rotation order p and grows fast with the rotation (the truncated
/// twist coupling out of the plane, docs/spatial.md).
#[test]
fn a_tip_moment_winds_the_beam_into_the_helix() {
    for scale in [0.25, 0.5] {
        for case in helix_cases(scale) {
            helix_comparison(&case);
        }
    }
}

/// The same at a tip frame rotation of 1.6 rad, where the small-strain
/// series at p = 3 are far from the helix or find no equilibrium
/// (`cargo test --release -p flexbeam-tests --test spatial_loads -- --ignored --nocapture`).
#[test]
#[ignore = "a study: prints the model errors at a large rotation"]
fn helix_at_a_large_rotation() {
    for mut case in helix_cases(1.0) {
        // Measured: the exact kinematics 1.3e-7 at 16 elements here.
        case.exact_bound = 1e-6;
        case.default_bound = 1e-6;
        helix_comparison(&case);
    }
}

/// The root's moment vector balances the loads' moments about the root
/// (statics of the linear model: `M_root = Σ r × F + Σ M`), with a tip
/// load and a load inside the second element.
#[test]
fn the_root_moment_balances_the_loads() {
    let mut spec = unit_spatial_beam(SS, 2, 4);
    let (f_tip, m_tip) = ([0.0, 0.02, -0.03], [0.01, 0.02, -0.015]);
    let (a, f_in, m_in) = (0.37, [0.0, -0.01, 0.04], [-0.02, 0.0, 0.01]);
    spec.tip_load.force = f_tip;
    spec.tip_load.moment = m_tip;
    spec.loads = vec![LoadSpec {
        at: LoadPlace::At(a),
        ..tip_load(m_in, f_in, false)
    }];
    let e = solve_static(&spec, 1, &mut |_| {})
        .expect("model")
        .equilibrium
        .expect("equilibrium");
    // r × F with r = (x, 0, 0): (0, −x F_z, x F_y).
    let about_root = |x: f64, f: [f64; 3], m: [f64; 3]| [m[0], m[1] - x * f[2], m[2] + x * f[1]];
    let (tip, inner) = (about_root(1.0, f_tip, m_tip), about_root(a, f_in, m_in));
    for k in 0..3 {
        let expect = tip[k] + inner[k];
        assert!(
            (e.root_moment[k] - expect).abs() < 1e-12,
            "{k}: {:?} vs {expect}",
            e.root_moment
        );
    }
    assert_eq!(e.root_moment[2], e.root_bending_moment);
}
