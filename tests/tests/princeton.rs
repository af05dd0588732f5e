//! The Princeton beam: a thin aluminium strip, clamped with its section
//! turned by an angle β about the axis, under a vertical tip weight
//! (Dowell & Traybar 1975, the experiment; the model data as in Obrezkov,
//! Mikkola, Matikainen et al., "Performance review of locking alleviation
//! methods for continuum ANCF beam elements", Nonlinear Dynamics 109 (2022),
//! whose ANSYS beam-element tip deflections at the loads F2 = 8.896 N and
//! F3 = 13.345 N for β = 0°, 15°, …, 90° are the published reference here).
//!
//! L = 0.508 m, a section of 12.3777 mm (chordwise, y) by 3.2024 mm (flap,
//! z), E = 71.7 GPa, ν = 0.31; the tip load `[0, −F cos β, F sin β]` in the
//! clamp's frame (β = 0: along the stiff chord, β = 90°: across the thin
//! flap direction). The chordwise and flapwise stiffnesses differ 15-fold,
//! so the bent beam twists: the coupled flap-lag-twist response of large
//! deflections (0.20 L at F3).
//!
//! The reference is a shear-deformable beam; shear adds 3EI_z/(κGA L²) =
//! 4.7e-4 to the chordwise deflection (κ = 5/6), and the published models'
//! torsion constant is not printed (here the exact Saint-Venant constant of
//! the rectangle). The comparison therefore states the model error of each
//! measure against the published values and against this project's
//! exact-kinematics model (`oracle::exact_spatial`), whose difference from
//! the published values bounds what the section modelling explains.

use flexbeam::equilibrium::{StaticOutcome, solve_static_of};
use flexbeam::model::{LoadPlace, LoadSpec, ModelSpec};
use flexbeam_generated::{
    BeamElement, Kinematics, XyzCubicAxialSecondOrderO4, XyzCubicAxialSmallStrainExactO6,
    XyzCubicAxialSmallStrainO4, XyzCubicAxialSmallStrainP2O4,
};
use flexbeam_tests::oracle::exact_spatial::ExactXyzCubicAxial;
use flexbeam_tests::support::unit_spatial_beam;

const LENGTH: f64 = 0.508;
/// Chordwise (y) and flapwise (z) dimensions of the section, m.
const CHORD: f64 = 12.3777e-3;
const THICKNESS: f64 = 3.2024e-3;
const YOUNG: f64 = 71.7e9;
const POISSON: f64 = 0.31;
const STEPS: usize = 10;
/// Load angles β, degrees.
const ANGLES: [f64; 7] = [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0];

/// One published load case: F (N) and the ANSYS beam model's tip
/// deflections, chordwise |v| and flapwise w (m), for each angle
/// (Obrezkov et al. 2022).
struct Published {
    force: f64,
    chordwise: [f64; 7],
    flapwise: [f64; 7],
}

const F2: Published = Published {
    force: 8.896,
    chordwise: [
        1.071417630e-2,
        1.061328706e-2,
        1.011169630e-2,
        8.837226265e-3,
        6.604665004e-3,
        3.538889001e-3,
        0.0,
    ],
    flapwise: [
        0.0,
        4.208232124e-2,
        7.939482948e-2,
        0.108987937,
        0.129887616,
        0.142194370,
        0.146245978,
    ],
};

const F3: Published = Published {
    force: 13.345,
    chordwise: [
        1.606423724e-2,
        1.645825752e-2,
        1.665873206e-2,
        1.518618440e-2,
        1.157837500e-2,
        6.248967384e-3,
        0.0,
    ],
    flapwise: [
        0.0,
        6.435812858e-2,
        0.117735994,
        0.156467239,
        0.181861627,
        0.196097131,
        0.200677707,
    ],
};

/// Saint-Venant's torsion constant of a b × t rectangle (b ≥ t):
/// `J = b t³/3 [1 − (192/π⁵)(t/b) Σ_{n odd} tanh(nπb/2t)/n⁵]`
/// (Timoshenko & Goodier, Theory of Elasticity, §109).
fn rectangle_torsion_constant(b: f64, t: f64) -> f64 {
    use std::f64::consts::PI;
    let sum: f64 = (0..50)
        .map(|k| {
            let n = (2 * k + 1) as f64;
            (n * PI * b / (2.0 * t)).tanh() / n.powi(5)
        })
        .sum();
    b * t.powi(3) / 3.0 * (1.0 - 192.0 / PI.powi(5) * t / b * sum)
}

/// The Princeton beam with the tip load of `force` at angle `beta` (deg).
fn princeton(
    kinematics: Kinematics,
    order: u8,
    elements: usize,
    force: f64,
    beta: f64,
) -> ModelSpec {
    let mut spec = unit_spatial_beam(kinematics, order, elements);
    spec.segments[0].length = flexbeam::motion::MotionProfile::constant(LENGTH);
    let area = CHORD * THICKNESS;
    let shear = YOUNG / (2.0 * (1.0 + POISSON));
    let s = &mut spec.segments[0].section;
    s.ea = YOUNG * area;
    s.eiz = YOUNG * THICKNESS * CHORD.powi(3) / 12.0;
    s.eiy = YOUNG * CHORD * THICKNESS.powi(3) / 12.0;
    s.gj = shear * rectangle_torsion_constant(CHORD, THICKNESS);
    let b = beta.to_radians();
    spec.loads = vec![LoadSpec {
        at: LoadPlace::Tip,
        force: [0.0, -force * b.cos(), force * b.sin()],
        moment: [0.0; 3],
        follower: false,
        scale: None,
    }];
    // The residual of EA = 2.8e6 N against forces of 10 N: the default
    // tolerance sits at its round-off floor.
    spec.solver.newton_tolerance = 1e-8;
    spec
}

/// The tip deflection (chordwise |v|, flapwise w) of variant `K` at load
/// `force`, angle `beta`, or why the load path ended early.
fn tip<K: BeamElement>(
    kinematics: Kinematics,
    order: u8,
    elements: usize,
    force: f64,
    beta: f64,
) -> Result<[f64; 2], String> {
    let spec = princeton(kinematics, order, elements, force, beta);
    let result =
        solve_static_of::<K>(&spec, format!("β = {beta}°"), STEPS, &mut |_| {}).expect("model");
    match result.outcome {
        StaticOutcome::Converged => {
            let r = result.equilibrium.expect("the full-load equilibrium");
            Ok([-r.tip[1], r.tip[2]])
        }
        other => Err(format!("β = {beta}°: {other:?}")),
    }
}

/// Tip deflections of variant `K` at every angle.
fn deflections<K: BeamElement>(
    kinematics: Kinematics,
    order: u8,
    elements: usize,
    case: &Published,
) -> Result<Vec<[f64; 2]>, String> {
    ANGLES
        .iter()
        .map(|&beta| tip::<K>(kinematics, order, elements, case.force, beta))
        .collect()
}

/// The largest difference over the angles, relative to the largest
/// deflection of the case (the flapwise one at β = 90°).
fn largest_difference(a: &[[f64; 2]], b: &[[f64; 2]], scale: f64) -> f64 {
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| [(x[0] - y[0]).abs(), (x[1] - y[1]).abs()])
        .fold(0.0, f64::max)
        / scale
}

fn published(case: &Published) -> Vec<[f64; 2]> {
    (0..7)
        .map(|k| [case.chordwise[k], case.flapwise[k]])
        .collect()
}

/// Every model against the published deflections and the exact
/// kinematics; returns (exact vs published, the order-4 series at p = 3 vs
/// exact, at p = 2 vs exact, the default vs exact).
fn compare(case: &Published) -> [f64; 4] {
    const SS: Kinematics = Kinematics::SmallStrain;
    let reference = published(case);
    let scale = case.flapwise[6];
    let exact32 = deflections::<ExactXyzCubicAxial>(SS, 6, 32, case).expect("exact kinematics");
    let exact16 = deflections::<ExactXyzCubicAxial>(SS, 6, 16, case).expect("exact kinematics");
    let rows = [
        (
            "small-strain O4, series p = 3",
            deflections::<XyzCubicAxialSmallStrainO4>(SS, 4, 16, case),
        ),
        (
            "small-strain O4, series p = 2",
            deflections::<XyzCubicAxialSmallStrainP2O4>(SS, 4, 16, case),
        ),
        (
            "small-strain O6, exact in rotation (default)",
            deflections::<XyzCubicAxialSmallStrainExactO6>(SS, 6, 16, case),
        ),
        (
            "second-order O4",
            deflections::<XyzCubicAxialSecondOrderO4>(Kinematics::SecondOrder, 4, 16, case),
        ),
    ];
    eprintln!(
        "F = {} N (differences over the largest deflection {scale} m):",
        case.force
    );
    eprintln!(
        "  exact kinematics vs published {:.2e}",
        largest_difference(&exact32, &reference, scale)
    );
    for (k, beta) in ANGLES.iter().enumerate() {
        eprintln!(
            "    β = {beta:>2}°: |v| {:.6e} (published {:.6e}), w {:.6e} (published {:.6e})",
            exact32[k][0], reference[k][0], exact32[k][1], reference[k][1]
        );
    }
    let mut errors = Vec::new();
    for (name, row) in &rows {
        match row {
            Ok(d) => {
                let model = largest_difference(d, &exact32, scale);
                eprintln!(
                    "  {name}: vs exact kinematics {model:.2e}, vs published {:.2e}",
                    largest_difference(d, &reference, scale)
                );
                errors.push(model);
            }
            Err(e) => {
                eprintln!("  {name}: no equilibrium: {e}");
                errors.push(f64::INFINITY);
            }
        }
    }
    // The default's model error on its own mesh.
    let default_model = match &rows[2].1 {
        Ok(d) => largest_difference(d, &exact16, scale),
        Err(_) => f64::INFINITY,
    };
    eprintln!(
        "  exact in rotation (default) vs exact kinematics, both 16 elements: {default_model:.2e}"
    );
    [
        largest_difference(&exact32, &reference, scale),
        errors[0],
        errors[1],
        default_model,
    ]
}

/// The exact kinematics meet the published deflections to the section
/// modelling's difference (shear, torsion constant), the default
/// small-strain measures (exact in rotation) meet the exact kinematics, and
/// the order-4 series' model error grows with the load and falls with the
/// rotation order p.
#[test]
fn the_princeton_beam_deflects_as_published() {
    let two = compare(&F2);
    let three = compare(&F3);
    for [published, p3, p2, exact_rotation] in [two, three] {
        // The default, exact in rotation, against the exact kinematics on
        // the same 16 elements (its model error; against 32 elements it
        // differs by 7.3e-6 and 1.4e-5, the 16-element mesh's error).
        assert!(exact_rotation < 1e-6, "{exact_rotation:e}");
        // Shear (not in Euler-Bernoulli) and the torsion constant (the
        // published one is not printed) explain 3.7e-4 (F2) and 7.8e-4 (F3)
        // measured; GJ 10 % off moves them to 1.6e-3 / 3.4e-3, so a wrong
        // flap-lag-twist coupling fails here.
        assert!(published < 1e-3, "{published:e}");
        // The order-4 series are far off at these deflections (0.29 L and
        // 0.40 L; measured 1.60e-2 and 3.81e-2 at either p: the truncation
        // of the energy at degree 4, not the rotation order, dominates).
        // The retired order-6 series were 6.4e-4 / 2.5e-3 at p = 3 and
        // 7.2e-4 / 2.8e-3 at p = 2 (docs/spatial.md).
        assert!(
            p3.min(p2) > 1e3 * exact_rotation,
            "p = 3 {p3:e}, p = 2 {p2:e}"
        );
    }
    // The model error grows with the load.
    assert!(three[1] > two[1] && three[2] > two[2], "{two:?} {three:?}");
}

/// The exact kinematics converge with the mesh far below the comparisons
/// above (F3, β = 45°, where the twist coupling is strongest). Measured:
/// differences from 64 elements 3.0e-4, 6.1e-6, 1.1e-7 of the largest
/// deflection at 8, 16, 32 elements (rate ≈ h^5.7 here).
#[test]
fn the_exact_kinematics_converge_on_the_princeton_beam() {
    let at = |n| {
        tip::<ExactXyzCubicAxial>(Kinematics::SmallStrain, 6, n, F3.force, 45.0)
            .expect("exact kinematics")
    };
    let fine = at(64);
    let error = |n| {
        let d = at(n);
        (d[0] - fine[0]).abs().max((d[1] - fine[1]).abs()) / F3.flapwise[6]
    };
    let errors = [error(8), error(16), error(32)];
    eprintln!("differences from 64 elements at 8, 16, 32: {errors:?}");
    assert!(errors[2] < 1e-6, "{errors:?}");
    assert!(
        errors[0] > 16.0 * errors[1] && errors[1] > 16.0 * errors[2],
        "{errors:?}"
    );
}
