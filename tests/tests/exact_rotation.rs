//! The spatial beam exact in rotation (`…SmallStrainExactO6`, the default
//! spatial variants): its strain kernels (generated point kernels summed
//! over a Gauss rule) against three independent references, and its
//! statics against the helix.
//!
//! Sources: the hand-typed oracle `oracle::exact_spatial` (forward
//! second-order jets of the same measures, typed in from their definition,
//! its own Gauss rule); differences of the residual; the planar
//! small-strain measures (the p = 3 spatial variant in a plane is the planar
//! one, docs/spatial.md); the helix of a cantilever under a tip moment alone
//! (`reference::helix`, derived from the Kirchhoff rod equations: with no
//! internal force the beam does not stretch and the measures are exact).

use flexbeam::equilibrium::{StaticOutcome, solve_static_of};
use flexbeam::model::{LoadPlace, LoadSpec, ModelSpec};
use flexbeam::simulate::Record;
use flexbeam_generated::{
    BeamElement, Dof, ElementInputs, ElementKind, Field, Kinematics, StrainModel,
    XyCubicAxialSmallStrainO6, XyPlainSmallStrainO6, XyzCubicAxialSmallStrainExactO6,
    XyzPlainSmallStrainExactO6, XzCubicAxialSmallStrainO6, XzPlainSmallStrainO6,
};
use flexbeam_tests::oracle::exact_spatial::{ExactSpatialElement, SpatialMeasures};
use flexbeam_tests::reference::helix::{
    HelixTip, angle_between, dead_moment, follower_as_dead, from_rotation_vector,
};
use flexbeam_tests::support::{Rng, max_abs, max_diff, random_inputs, unit_spatial_beam};

/// The rule the strain models sum (`flexbeam_kernel::quadrature`).
const POINTS: usize = flexbeam_generated::quadrature::DEFAULT_POINTS;

/// Strain energy, residual `K q + r_nl` and tangent `K + ∂r_nl/∂q` of a
/// variant.
fn strain_of<K: BeamElement>(e: &ElementInputs, q: &[f64]) -> (f64, Vec<f64>, Vec<f64>) {
    let n = K::NDOF;
    let mut k = vec![0.0; n * n];
    K::stiffness(e, &mut k);
    let mut r: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| k[i * n + j] * q[j]).sum())
        .collect();
    K::Strain::strain_nonlinear(e, q, &mut r, &mut k);
    let mut r_only: Vec<f64> = (0..n)
        .map(|i| {
            let mut kl = vec![0.0; n * n];
            K::stiffness(e, &mut kl);
            (0..n).map(|j| kl[i * n + j] * q[j]).sum()
        })
        .collect();
    K::Strain::strain_nonlinear_residual(e, q, &mut r_only);
    assert!(
        max_diff(&r, &r_only) <= 1e-14 * max_abs(&r),
        "the residual-only kernel"
    );
    (K::Strain::strain_energy(e, q), r, k)
}

/// A random state: slopes and twist rates of order `a`, twists of order
/// `3a` (up to a rotation of the section by about a radian at a = 0.3).
fn state(rng: &mut Rng, dofs: &[Dof], l: f64, a: f64) -> Vec<f64> {
    (0..2 * dofs.len())
        .map(|j| {
            let d = dofs[j % dofs.len()];
            let scale = match (d.field, d.derivative) {
                (Field::Phi, 0) => 3.0,
                (Field::Phi, _) => 1.0 / l,
                (_, 0) => l,
                _ => 1.0,
            };
            a * scale * rng.uniform(-1.0, 1.0)
        })
        .collect()
}

fn relative(a: &[f64], b: &[f64]) -> f64 {
    max_diff(a, b) / max_abs(b)
}

fn against_the_oracle<K: BeamElement>(kind: ElementKind) {
    let mut rng = Rng(0x5EED_0001);
    let oracle =
        ExactSpatialElement::with_points(kind, POINTS).with_measures(SpatialMeasures::SmallStrain);
    let mut worst = [0.0f64; 3];
    for _ in 0..20 {
        let e = random_inputs(&mut rng);
        let q = state(&mut rng, K::DOFS, e.l, 0.3);
        let (v, r, k) = strain_of::<K>(&e, &q);
        let n = K::NDOF;
        let (mut ro, mut ko) = (vec![0.0; n], vec![0.0; n * n]);
        oracle.add_strain_residual_and_tangent(&e, &q, &mut ro, &mut ko);
        let vo = oracle.strain_energy(&e, &q);
        worst[0] = worst[0].max((v - vo).abs() / vo.abs());
        worst[1] = worst[1].max(relative(&r, &ro));
        worst[2] = worst[2].max(relative(&k, &ko));
    }
    eprintln!("{kind:?}: energy, residual, tangent vs the oracle {worst:?}");
    // Measured: 3e-16, 6e-16, 1e-15 (round-off of two evaluations).
    assert!(worst.iter().all(|&w| w < 1e-13), "{worst:?}");
}

/// Energy, residual and tangent equal the oracle's jets of the same
/// measures on the same Gauss rule, at slopes up to 0.3 and section
/// rotations up to a radian.
#[test]
fn strain_kernels_equal_the_oracle() {
    against_the_oracle::<XyzCubicAxialSmallStrainExactO6>(ElementKind::CubicAxial);
    against_the_oracle::<XyzPlainSmallStrainExactO6>(ElementKind::Plain);
}

fn tangent_by_differences<K: BeamElement>() {
    let mut rng = Rng(0x5EED_0002);
    for _ in 0..5 {
        let e = random_inputs(&mut rng);
        let q = state(&mut rng, K::DOFS, e.l, 0.4);
        let (_, _, k) = strain_of::<K>(&e, &q);
        let n = K::NDOF;
        let h = 1e-6;
        let mut worst = 0.0f64;
        for j in 0..n {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[j] += h;
            qm[j] -= h;
            let (vp, rp, _) = strain_of::<K>(&e, &qp);
            let (vm, rm, _) = strain_of::<K>(&e, &qm);
            for i in 0..n {
                let fd = (rp[i] - rm[i]) / (2.0 * h);
                worst = worst.max((fd - k[i * n + j]).abs());
            }
            // The residual is the energy's gradient.
            let (_, r, _) = strain_of::<K>(&e, &q);
            assert!(((vp - vm) / (2.0 * h) - r[j]).abs() < 1e-7 * max_abs(&r));
        }
        assert!(worst < 1e-7 * max_abs(&k), "{worst:e} of {:e}", max_abs(&k));
        for i in 0..n {
            for j in 0..n {
                assert_eq!(k[i * n + j], k[j * n + i], "the tangent is symmetric");
            }
        }
    }
}

/// The tangent equals central differences of the residual, the residual
/// those of the energy, and the tangent is symmetric.
#[test]
fn tangents_equal_differences() {
    tangent_by_differences::<XyzCubicAxialSmallStrainExactO6>();
    tangent_by_differences::<XyzPlainSmallStrainExactO6>();
}

fn in_a_plane<K: BeamElement, P: BeamElement>(plane: Field) {
    // The planar variant of the same interpolation at the whole energy: in
    // a plane through the axis the measures exact in rotation are the
    // planar small-strain measures exactly, and the rule integrates that
    // degree-10 energy exactly. At amplitude 0.1 (slopes to 0.5): the
    // polynomial whole energy's round-off at larger states (docs/spatial.md,
    // Validation) would be compared otherwise.
    let mut rng = Rng(0x5EED_0003);
    // The planar element's unknowns among the spatial one's, node by node.
    let (dk, dp) = (K::DOFS.len(), P::DOFS.len());
    let keep: Vec<usize> = (0..P::NDOF)
        .map(|ip| {
            let d = P::DOFS[ip % dp];
            let jk = K::DOFS
                .iter()
                .position(|o| o.field == d.field && o.derivative == d.derivative)
                .expect("the planar unknown is a spatial one");
            (ip / dp) * dk + jk
        })
        .collect();
    assert!(
        P::DOFS
            .iter()
            .all(|d| d.field == Field::U || d.field == plane)
    );
    let mut worst = [0.0f64; 3];
    for _ in 0..20 {
        let e = random_inputs(&mut rng);
        let mut q = state(&mut rng, K::DOFS, e.l, 0.1);
        for i in 0..K::NDOF {
            if !keep.contains(&i) {
                q[i] = 0.0;
            }
        }
        let qp: Vec<f64> = keep.iter().map(|&i| q[i]).collect();
        let (v, r, k) = strain_of::<K>(&e, &q);
        let (vp, rp, kp) = strain_of::<P>(&e, &qp);
        let n = K::NDOF;
        let r: Vec<f64> = keep.iter().map(|&i| r[i]).collect();
        let k: Vec<f64> = keep
            .iter()
            .flat_map(|&i| keep.iter().map(|&j| (i, j)).collect::<Vec<_>>())
            .map(|(i, j)| k[i * n + j])
            .collect();
        worst[0] = worst[0].max((v - vp).abs() / vp.abs());
        worst[1] = worst[1].max(relative(&r, &rp));
        worst[2] = worst[2].max(relative(&k, &kp));
    }
    eprintln!("in the plane of {plane:?}: {worst:?}");
    assert!(worst.iter().all(|&w| w < 1e-12), "{worst:?}");
}

/// With the out-of-plane field and the twist at zero, energy, residual and
/// the in-plane tangent are the planar small-strain ones of the x-y and x-z
/// elements (to round-off), in both planes and for both interpolations.
#[test]
fn in_a_plane_the_measures_are_the_planar_ones() {
    in_a_plane::<XyzCubicAxialSmallStrainExactO6, XyCubicAxialSmallStrainO6>(Field::V);
    in_a_plane::<XyzCubicAxialSmallStrainExactO6, XzCubicAxialSmallStrainO6>(Field::W);
    in_a_plane::<XyzPlainSmallStrainExactO6, XyPlainSmallStrainO6>(Field::V);
    in_a_plane::<XyzPlainSmallStrainExactO6, XzPlainSmallStrainO6>(Field::W);
}

// ---------------------------------------------------------------------------
// The helix
// ---------------------------------------------------------------------------

/// Load steps of the static path.
const STEPS: usize = 24;

fn helix_spec(moment: [f64; 3], follower: bool, elements: usize) -> ModelSpec {
    let mut spec = unit_spatial_beam(Kinematics::SmallStrain, 6, elements);
    spec.segments[0].section.ea = 1e7;
    spec.solver.newton_tolerance = 1e-8;
    spec.loads = vec![LoadSpec {
        at: LoadPlace::Tip,
        force: [0.0; 3],
        moment,
        follower,
        scale: None,
    }];
    spec
}

fn equilibrium<K: BeamElement>(spec: &ModelSpec) -> Record {
    let result = solve_static_of::<K>(spec, "helix".to_owned(), STEPS, &mut |_| {}).expect("model");
    assert!(
        matches!(result.outcome, StaticOutcome::Converged),
        "{:?}",
        result.outcome
    );
    result.equilibrium.expect("the full-load equilibrium")
}

/// Tip displacement error over L and the angle between the tip frames.
fn helix_error(record: &Record, exact: &HelixTip) -> [f64; 2] {
    let d = (0..3).fold(0.0, |m: f64, k| {
        m.max((record.tip[k] - exact.displacement[k]).abs())
    });
    [
        d,
        angle_between(&from_rotation_vector(record.tip_rotation), &exact.frame),
    ]
}

/// The two helix loads at `scale`: the dead moment `s·(0.8, −0.6, 1.0)` and
/// the follower moment `s·(0.8, 0.5, −1.0)` EI/L, each with the closed-form
/// tip.
fn helix_loads(scale: f64) -> [([f64; 3], bool, HelixTip); 2] {
    let s = unit_spatial_beam(Kinematics::SmallStrain, 6, 1).segments[0].section;
    [([0.8, -0.6, 1.0], false), ([0.8, 0.5, -1.0], true)].map(|(m, follower)| {
        let moment = m.map(|c: f64| c * scale);
        let dead = if follower {
            follower_as_dead(moment, s.eiy, s.gj, 1.0)
        } else {
            moment
        };
        (moment, follower, dead_moment(dead, s.eiy, s.gj, 1.0))
    })
}

/// Tip displacement difference over L and the angle between the tip frames
/// of two equilibria.
fn difference(a: &Record, b: &Record) -> [f64; 2] {
    let d = (0..3).fold(0.0, |m: f64, k| m.max((a.tip[k] - b.tip[k]).abs()));
    let (fa, fb) = (
        from_rotation_vector(a.tip_rotation),
        from_rotation_vector(b.tip_rotation),
    );
    [d, angle_between(&fa, &fb)]
}

/// A dead moment `s·(0.8, −0.6, 1.0)` and a follower moment
/// `s·(0.8, 0.5, −1.0)` EI/L (GJ = 0.7 EI, EA L²/EI = 1e7) wind the beam
/// into the helix at tip rotations of 0.4, 0.8, 1.6, 3.1 and 6.3 rad
/// (s = 0.25 … 4), 16 elements. Against the exact kinematics on the same
/// mesh (its Gauss quadrature of the exact measures, 16 points) the
/// default measures differ by at most 1e-6 L and 1e-6 rad up to 1.6 rad:
/// the model error, the small-strain measures' (Green's strain, the
/// stretch factor of the curvature to first order) against the engineering
/// strain of the exact kinematics, which grows with the curvature squared
/// times EI/EA (3.7e-6 L at 6.3 rad). Against the closed form the error is
/// the discretization's beside it, within 1e-6 L up to 1.6 rad; beyond,
/// the mesh's error dominates (both models alike, the same to 2 %: 2.9e-6 L
/// at 3.1 rad and 9.3e-5 L at 6.3 rad, falling as h⁴ with the mesh:
/// `helix_against_the_mesh`).
#[test]
fn the_helix_at_every_rotation() {
    use flexbeam_tests::oracle::exact_spatial::ExactXyzCubicAxial;
    for scale in [0.25, 0.5, 1.0, 2.0, 4.0] {
        for (moment, follower, exact) in helix_loads(scale) {
            let angle = angle_between(&exact.frame, &from_rotation_vector([0.0; 3]));
            let spec = helix_spec(moment, follower, 16);
            let ours = equilibrium::<XyzCubicAxialSmallStrainExactO6>(&spec);
            let oracle = equilibrium::<ExactXyzCubicAxial>(&spec);
            let (err, model) = (helix_error(&ours, &exact), difference(&ours, &oracle));
            eprintln!(
                "scale {scale}, follower {follower}: tip rotation {angle:.2} rad, against the helix {:.2e} L, {:.2e} rad; against the exact kinematics {:.2e} L, {:.2e} rad",
                err[0], err[1], model[0], model[1]
            );
            if scale <= 1.0 {
                assert!(model[0] < 1e-6 && model[1] < 1e-6, "model error {model:?}");
                assert!(err[0] < 1e-6 && err[1] < 1e-6, "{err:?}");
            } else {
                // Measured: model error 6.7e-7 L, 1.6e-6 rad at 3.1 rad and
                // 3.7e-6 L, 1.5e-5 rad at 6.3 rad (the same with 8 Gauss
                // points: the measures, not the quadrature); the mesh's
                // error against the helix is the exact kinematics' own to
                // 2 %.
                let bound = if scale <= 2.0 {
                    [1e-6, 2.5e-6]
                } else {
                    [6e-6, 2.5e-5]
                };
                assert!(
                    model[0] < bound[0] && model[1] < bound[1],
                    "model error {model:?}"
                );
                let mesh = helix_error(&oracle, &exact);
                assert!(
                    err[0] < 1.1 * mesh[0] && err[1] < 1.1 * mesh[1],
                    "{err:?} vs {mesh:?}"
                );
            }
        }
    }
}

/// The helix's errors at the large rotations beside the exact kinematics'
/// on the same mesh (`cargo test --release -p flexbeam-tests --test
/// exact_rotation -- --ignored --nocapture`).
#[test]
#[ignore = "a study: prints the helix errors against the mesh"]
fn helix_against_the_mesh() {
    use flexbeam_tests::oracle::exact_spatial::ExactXyzCubicAxial;
    for scale in [1.0, 2.0, 4.0] {
        for (moment, follower, exact) in helix_loads(scale) {
            for n in [16, 24, 32] {
                let spec = helix_spec(moment, follower, n);
                let ours = helix_error(
                    &equilibrium::<XyzCubicAxialSmallStrainExactO6>(&spec),
                    &exact,
                );
                let oracle = helix_error(&equilibrium::<ExactXyzCubicAxial>(&spec), &exact);
                eprintln!(
                    "scale {scale} follower {follower} n {n}: default {:.2e} L {:.2e} rad, exact kinematics {:.2e} L {:.2e} rad",
                    ours[0], ours[1], oracle[0], oracle[1]
                );
            }
        }
    }
}
