//! Every generated kernel checked three independent ways: against a run-time
//! Gauss quadrature of the same energy and virtual work (the oracle
//! `flexbeam_tests::oracle::quadrature`, written from FORMULATION.md without
//! the generator), against central finite differences of its own residual,
//! and against exact properties (symmetric strain tangents, the rigid axial
//! motion of a mesh that moves with its material).
//!
//! The quadrature oracle knows both measure families: the second-order
//! measures (FORMULATION.md section 2) with hand-written derivatives, the
//! small-strain ones (section 2a) as formulas differentiated by forward
//! second-order differentiation at the Gauss points; every variant of the
//! catalogue is compared with it.

use flexbeam_generated::StrainModel as _;
use flexbeam_generated::{
    BeamElement, ElementInputs, Flow, GENERATED, Motion, Variant, with_variant,
};
use flexbeam_tests::oracle::quadrature::QuadratureElement;
use flexbeam_tests::support::{
    each_planar_variant, max_abs, max_diff, random_inputs, state_amplitude,
};

struct Evaluation {
    r: Vec<f64>,
    d_q: Vec<f64>,
    d_qd: Vec<f64>,
    mass: Vec<f64>,
}

fn generated<K: BeamElement>(e: &ElementInputs, q: &[f64], qd: &[f64], qdd: &[f64]) -> Evaluation {
    let n = K::NDOF;
    let mut out = Evaluation {
        r: vec![0.0; n],
        d_q: vec![0.0; n * n],
        d_qd: vec![0.0; n * n],
        mass: vec![0.0; n * n],
    };
    K::residual(e, q, qd, qdd, &mut out.r);
    K::tangents(e, q, &mut out.d_q, &mut out.d_qd, &mut out.mass);
    out
}

fn quadrature(v: &Variant, e: &ElementInputs, q: &[f64], qd: &[f64], qdd: &[f64]) -> Evaluation {
    let el = QuadratureElement::with_kinematics(v.fields, v.element, v.kinematics, v.order);
    let n = el.ndof();
    let mut out = Evaluation {
        r: vec![0.0; n],
        d_q: vec![0.0; n * n],
        d_qd: vec![0.0; n * n],
        mass: vec![0.0; n * n],
    };
    el.residual(e, q, qd, qdd, &mut out.r);
    el.tangents(e, q, qd, &mut out.d_q, &mut out.d_qd, &mut out.mass);
    out
}

/// The catalogue the tests of this file and tests/tests/lane_kernels.rs
/// go through.
#[test]
fn the_catalogue_has_46_variants_28_of_them_planar() {
    assert_eq!(
        GENERATED.len(),
        46,
        "2 planar field sets × 2 elements × (4 small-strain + 3 second-order orders); spatial, 2 elements × (the small-strain series at orders 2, 3, 4 + 3 second-order orders, the series at p = 2 orders 3 and 4, and the whole energy exact in rotation)"
    );
    let mut planar = 0;
    each_planar_variant(|_, _| planar += 1);
    assert_eq!(planar, 28);
}

#[test]
fn generated_kernels_equal_the_run_time_quadrature() {
    each_planar_variant(|v, rng| {
        let n = with_variant!(v.fields, v.element, v.kinematics, v.order, K => K::NDOF).unwrap();
        for _ in 0..20 {
            let e = random_inputs(rng);
            let amplitude = state_amplitude(v);
            let (q, qd, qdd) = (rng.vec(n, amplitude), rng.vec(n, 0.5), rng.vec(n, 0.5));
            let g =
                with_variant!(v.fields, v.element, v.kinematics, v.order, K => generated::<K>(&e, &q, &qd, &qdd))
                    .unwrap();
            let h = quadrature(v, &e, &q, &qd, &qdd);
            let pairs = [
                ("residual", &g.r, &h.r),
                ("d_q", &g.d_q, &h.d_q),
                ("d_q_dot", &g.d_qd, &h.d_qd),
                ("mass", &g.mass, &h.mass),
            ];
            for (what, a, b) in pairs {
                let err = max_diff(a, b) / max_abs(b).max(1e-300);
                assert!(
                    err < 1e-12,
                    "{}: {what} differs from quadrature by {err:e} (relative)",
                    v.name
                );
            }
        }
    });
}

/// The tangents against finite differences of the residual, by the
/// five-point stencil `(8(r(+h) − r(−h)) − (r(+2h) − r(−2h)))/12h`: its
/// error is of order h⁴ (exact for the cubic residuals of the second-order
/// measures, 1e-9 of the tangent for the quintic ones of the whole
/// small-strain energy at these states, which lose up to 6e-7 to round-off
/// in a central difference at h = 1e-6).
#[test]
fn generated_tangents_equal_finite_differences_of_the_residual() {
    each_planar_variant(|v, rng| {
        let n = with_variant!(v.fields, v.element, v.kinematics, v.order, K => K::NDOF).unwrap();
        for _ in 0..5 {
            let e = random_inputs(rng);
            let (q, qd, qdd) = (rng.vec(n, 0.3), rng.vec(n, 0.5), rng.vec(n, 0.5));
            let g =
                with_variant!(v.fields, v.element, v.kinematics, v.order, K => generated::<K>(&e, &q, &qd, &qdd))
                    .unwrap();
            let h = 1e-3;
            for (which, exact) in [(0, &g.d_q), (1, &g.d_qd), (2, &g.mass)] {
                let mut fd = vec![0.0; n * n];
                for j in 0..n {
                    let at = |steps: f64| {
                        let mut x = [q.clone(), qd.clone(), qdd.clone()];
                        x[which][j] += steps * h;
                        with_variant!(v.fields, v.element, v.kinematics, v.order, K => generated::<K>(&e, &x[0], &x[1], &x[2]).r).unwrap()
                    };
                    let (p1, m1, p2, m2) = (at(1.0), at(-1.0), at(2.0), at(-2.0));
                    for i in 0..n {
                        fd[i * n + j] = (8.0 * (p1[i] - m1[i]) - (p2[i] - m2[i])) / (12.0 * h);
                    }
                }
                let err = max_diff(exact, &fd) / max_abs(exact).max(1e-300);
                assert!(
                    err < 1e-7,
                    "{}: tangent {which} vs finite differences: {err:e}",
                    v.name
                );
            }
        }
    });
}

#[test]
fn strain_tangents_are_symmetric() {
    each_planar_variant(|v, rng| {
        let n = with_variant!(v.fields, v.element, v.kinematics, v.order, K => K::NDOF).unwrap();
        let e = random_inputs(rng);
        let q = rng.vec(n, 0.3);
        let (mut k, mut r) = (vec![0.0; n * n], vec![0.0; n]);
        with_variant!(v.fields, v.element, v.kinematics, v.order, K => {
            K::stiffness(&e, &mut k);
            <K as BeamElement>::Strain::strain_nonlinear(&e, &q, &mut r, &mut k);
        })
        .unwrap();
        for i in 0..n {
            for j in 0..i {
                let (a, b) = (k[i * n + j], k[j * n + i]);
                assert!(
                    (a - b).abs() <= 1e-14 * (a.abs() + b.abs() + 1.0),
                    "{}: K[{i}][{j}] {a} vs {b}",
                    v.name
                );
            }
        }
    });
}

/// The prepared strain kernels (coefficients from `prepare_strain` at the
/// element's length and section, the Hessian by degree and the gradient
/// from it) against the ordinary ones to round-off, and against the
/// run-time quadrature: with no motion, no gravity, no flow and q̇ = q̈ = 0
/// the quadrature's residual is `K q + r_nl(q)` and its tangent
/// `K + ∂r_nl/∂q`. Every nonlinear planar variant has prepared kernels.
#[test]
fn prepared_strain_kernels_equal_the_ordinary_ones_and_the_quadrature() {
    each_planar_variant(|v, rng| {
        let (n, count) = with_variant!(v.fields, v.element, v.kinematics, v.order, K => (K::NDOF, <K as BeamElement>::Strain::STRAIN_COEFFICIENTS)).unwrap();
        if v.order == 2 {
            return;
        }
        assert!(count > 0, "{}: no prepared strain kernels", v.name);
        for _ in 0..10 {
            let mut e = random_inputs(rng);
            e.motion = Motion::default();
            e.flow = Flow::default();
            let q = rng.vec(n, state_amplitude(v));
            let zero = vec![0.0; n];
            let mut c = vec![f64::NAN; count];
            let (mut r, mut k, mut rp, mut kp, mut rr, mut rrp, mut k_lin) = (
                vec![0.0; n],
                vec![0.0; n * n],
                vec![0.0; n],
                vec![0.0; n * n],
                vec![0.0; n],
                vec![0.0; n],
                vec![0.0; n * n],
            );
            // The prepared kernels must not read the inputs they are given.
            let other = ElementInputs {
                l: f64::NAN,
                ..Default::default()
            };
            with_variant!(v.fields, v.element, v.kinematics, v.order, K => {
                <K as BeamElement>::Strain::prepare_strain(&e, &mut c);
                <K as BeamElement>::Strain::strain_nonlinear(&e, &q, &mut r, &mut k);
                <K as BeamElement>::Strain::strain_nonlinear_prepared(&other, &c, &q, &mut rp, &mut kp);
                <K as BeamElement>::Strain::strain_nonlinear_residual(&e, &q, &mut rr);
                <K as BeamElement>::Strain::strain_nonlinear_residual_prepared(&other, &c, &q, &mut rrp);
                K::stiffness(&e, &mut k_lin);
            })
            .unwrap();
            for (what, a, b) in [
                ("residual", &rp, &r),
                ("tangent", &kp, &k),
                ("residual alone", &rrp, &rr),
            ] {
                // Both sum the same exact polynomials, in other orders and
                // (the sparser coordinates) other bases: at these strains of
                // order one the plain order 4 differed by 1.6e-13 of the
                // largest entry; the bound is the quadrature comparison's.
                let err = max_diff(a, b) / max_abs(b).max(1e-300);
                assert!(
                    err < 1e-12,
                    "{}: prepared {what} differs from the ordinary kernel by {err:e} (relative)",
                    v.name
                );
            }
            let h = quadrature(v, &e, &q, &zero, &zero);
            let mut whole_r = rp.clone();
            for i in 0..n {
                for j in 0..n {
                    whole_r[i] += k_lin[i * n + j] * q[j];
                }
            }
            let whole_k: Vec<f64> = kp.iter().zip(&k_lin).map(|(a, b)| a + b).collect();
            for (what, a, b) in [("residual", &whole_r, &h.r), ("tangent", &whole_k, &h.d_q)] {
                let err = max_diff(a, b) / max_abs(b).max(1e-300);
                assert!(
                    err < 1e-12,
                    "{}: prepared {what} differs from quadrature by {err:e} (relative)",
                    v.name
                );
            }
        }
    });
}

/// With every flow input zero (a fixed length on a fixed place) the joint
/// coupling kernels emitted without the flow terms (`joint_moment_fixed`,
/// `joint_moment_value_fixed`, `motion_gradient_fixed`) give the general
/// kernels' values, the moment, its derivatives and the motion gradient,
/// to round-off; the general kernels are checked against the physics in
/// tests/tests/hub.rs.
#[test]
fn joint_kernels_without_flow_terms_equal_the_general_ones_at_a_fixed_length() {
    each_planar_variant(|v, rng| {
        let mut e = random_inputs(rng);
        e.flow = Flow::default();
        with_variant!(v.fields, v.element, v.kinematics, v.order, K => {
            let n = K::NDOF;
            let (q, qd, qdd) = (rng.vec(n, 0.3), rng.vec(n, 0.3), rng.vec(n, 0.3));
            let evaluate = |fixed: bool| {
                let sizes = [3, 3 * n, 3 * n, 3 * n, 36, n * 12, 3];
                let mut o: Vec<Vec<f64>> = sizes.iter().map(|m| vec![0.0; *m]).collect();
                let [h, h_q, h_qd, h_qdd, h_m, g, value] = &mut o[..] else { unreachable!() };
                if fixed {
                    K::joint_moment_fixed(&e, &q, &qd, &qdd, h, h_q, h_qd, h_qdd, h_m);
                    K::motion_gradient_fixed(&e, &q, &qd, g);
                    K::joint_moment_value_fixed(&e, &q, &qd, &qdd, value);
                } else {
                    K::joint_moment(&e, &q, &qd, &qdd, h, h_q, h_qd, h_qdd, h_m);
                    K::motion_gradient(&e, &q, &qd, g);
                    K::joint_moment_value(&e, &q, &qd, &qdd, value);
                }
                o
            };
            let (general, fixed) = (evaluate(false), evaluate(true));
            let names = ["h", "h_q", "h_q_dot", "h_q_ddot", "h_motion", "motion gradient", "value"];
            for ((name, a), b) in names.iter().zip(&general).zip(&fixed) {
                let scale = max_abs(a).max(1e-300);
                assert!(scale > 1e-6, "{}: {name} vanishes", v.name);
                assert!(max_diff(a, b) <= 1e-13 * scale, "{}: {name} {a:?} against {b:?}", v.name);
            }
            let moment = max_abs(&general[0]);
            assert!(max_diff(&general[0], &general[6]) <= 1e-13 * moment, "{}: the value is the moment", v.name);
        })
        .unwrap();
    });
}

/// With l̇ = 0 and ẋ_a = V the mesh moves with its material: nothing flows
/// through the element ends, so the deformation terms are those of the fixed
/// element and the flow part is the inertia of a rigid axial motion, the
/// uniform acceleration b = V̇ e_x + 2 ω × (V e_x) (FORMULATION.md section 4).
/// Its generalized force is −M b̂, b̂ the nodal values of the uniform field.
#[test]
fn flow_terms_of_a_mesh_moving_with_its_material_are_a_rigid_axial_motion() {
    each_planar_variant(|v, rng| {
        let mut e = random_inputs(rng);
        e.flow.l_dot = 0.0;
        e.flow.l_ddot = 0.0;
        e.flow.x_a_dot = e.flow.v;
        e.flow.x_a_ddot = e.flow.v_dot;
        with_variant!(v.fields, v.element, v.kinematics, v.order, K => {
            let n = K::NDOF;
            let (mut c, mut k, mut f) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n]);
            K::flow(&e, &mut c, &mut k, &mut f);
            let scale = e.section.rho_a * e.l.max(1.0).powi(3);
            assert!(max_abs(&c) < 1e-13 * scale, "{}: C_flow = {c:?}", v.name);
            assert!(max_abs(&k) < 1e-13 * scale, "{}: K_flow = {k:?}", v.name);
            let w = e.motion.omega;
            let b = [e.flow.v_dot, 2.0 * w[2] * e.flow.v, -2.0 * w[1] * e.flow.v];
            let per_node = n / 2;
            let mut nodal = vec![0.0; n];
            for (d, dof) in K::DOFS.iter().enumerate() {
                // The rigid motion moves the values, not the slopes.
                let value = match (dof.derivative, dof.field.component()) {
                    (0, Some(c)) => b[c],
                    _ => 0.0,
                };
                nodal[d] = value;
                nodal[per_node + d] = value;
            }
            let mut m = vec![0.0; n * n];
            K::mass(&e, &mut m);
            // f_flow enters the residual as −f_flow = +M b̂, so f_flow = −M b̂.
            for i in 0..n {
                let expect: f64 = -(0..n).map(|j| m[i * n + j] * nodal[j]).sum::<f64>();
                assert!((f[i] - expect).abs() < 1e-13 * scale, "{}: f_flow[{i}] = {} vs {expect}", v.name, f[i]);
            }
        })
        .unwrap();
    });
}

#[test]
fn generated_strain_energy_equals_quadrature_and_its_gradient_is_the_residual() {
    each_planar_variant(|v, rng| {
        let n = with_variant!(v.fields, v.element, v.kinematics, v.order, K => K::NDOF).unwrap();
        let mut e = random_inputs(rng);
        e.motion = Motion::default();
        e.flow = Flow::default();
        let q = rng.vec(n, 0.3);
        let (energy, r) = with_variant!(v.fields, v.element, v.kinematics, v.order, K => {
            let zero = vec![0.0; n];
            let mut r = vec![0.0; n];
            K::residual(&e, &q, &zero, &zero, &mut r);
            (<K as BeamElement>::Strain::strain_energy(&e, &q), r)
        })
        .unwrap();
        let el = QuadratureElement::with_kinematics(v.fields, v.element, v.kinematics, v.order);
        let expect = el.strain_energy(&e, &q);
        assert!(
            (energy - expect).abs() < 1e-13 * expect.abs().max(1e-300),
            "{}: {energy} vs {expect}",
            v.name
        );
        // With no motion, no gravity and q̇ = q̈ = 0 the residual is ∂V/∂q.
        let h = 1e-6;
        for i in 0..n {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[i] += h;
            qm[i] -= h;
            let vp = with_variant!(v.fields, v.element, v.kinematics, v.order, K => <K as BeamElement>::Strain::strain_energy(&e, &qp))
                .unwrap();
            let vm = with_variant!(v.fields, v.element, v.kinematics, v.order, K => <K as BeamElement>::Strain::strain_energy(&e, &qm))
                .unwrap();
            let fd = (vp - vm) / (2.0 * h);
            assert!(
                (fd - r[i]).abs() < 1e-6 * max_abs(&r),
                "{}: dV/dq{i} {fd} vs r {}",
                v.name,
                r[i]
            );
        }
    });
}

/// The strain parts of the energy flow: `drive_strain + strain_inflow` is
/// the rate of the strain energy at fixed unknowns, `∂U/∂l · l̇`, whatever
/// the sliding speeds (docs/telescopic.md; exact in the generator), checked
/// here on the emitted kernels of every variant against a five-point
/// difference of the emitted strain energy in l.
#[test]
fn strain_energy_flow_is_the_strain_energy_rate_at_fixed_unknowns() {
    each_planar_variant(|v, rng| {
        let n = with_variant!(v.fields, v.element, v.kinematics, v.order, K => K::NDOF).unwrap();
        for _ in 0..5 {
            let e = random_inputs(rng);
            let (q, qd, qdd) = (rng.vec(n, 0.3), rng.vec(n, 0.5), rng.vec(n, 0.5));
            let (flow, rate) = with_variant!(v.fields, v.element, v.kinematics, v.order, K => {
                let flow = K::energy_flow(&e, &q, &qd, &qdd);
                let h = 1e-3 * e.l;
                let at = |steps: f64| <K as BeamElement>::Strain::strain_energy(&ElementInputs { l: e.l + steps * h, ..e }, &q);
                let d = (8.0 * (at(1.0) - at(-1.0)) - (at(2.0) - at(-2.0))) / (12.0 * h);
                (flow.drive_strain + flow.strain_inflow, d * e.flow.l_dot)
            })
            .unwrap();
            let scale = flow.abs().max(rate.abs());
            assert!(
                (flow - rate).abs() < 1e-8 * scale.max(1e-300),
                "{}: drive + inflow {flow} vs dU/dl l_dot {rate}",
                v.name
            );
        }
    });
}

/// A point mass m at the axial place X on a joint spinning at Ω about z:
/// centrifugal load m Ω² X outwards, Coriolis 2 m Ω ẑ × ṗ, and with the place
/// moving at speed V the Coriolis force of that motion, 2 m Ω V on v
/// (elementary rigid-body kinematics in a rotating frame).
#[test]
fn point_mass_feels_centrifugal_and_coriolis_forces() {
    use flexbeam_generated::{PointInputs, point_mass};
    let (m, x, spin, speed) = (2.0, 3.0, 1.5, 0.4);
    let p = PointInputs {
        mass: m,
        x,
        x_dot: speed,
        x_ddot: 0.0,
        motion: Motion {
            omega: [0.0, 0.0, spin],
            ..Default::default()
        },
        rotary_inertia: [0.0; 3],
    };
    let (mut c, mut k, mut f) = ([0.0; 4], [0.0; 4], [0.0; 2]);
    point_mass::xy_reference_motion(&p, &mut c, &mut k, &mut f);
    assert!((f[0] - m * spin * spin * x).abs() < 1e-12);
    assert!(f[1].abs() < 1e-12);
    // r ∋ m(2ω × ṗ): x row −2mΩ v̇, y row +2mΩ u̇.
    assert!((c[1] + 2.0 * m * spin).abs() < 1e-12 && (c[2] - 2.0 * m * spin).abs() < 1e-12);
    // Centrifugal softening −mΩ² on u and v.
    assert!((k[0] + m * spin * spin).abs() < 1e-12 && (k[3] + m * spin * spin).abs() < 1e-12);
    let (mut c, mut k, mut f) = ([0.0; 4], [0.0; 4], [0.0; 2]);
    point_mass::xy_flow(&p, &mut c, &mut k, &mut f);
    assert!((f[1] + 2.0 * m * spin * speed).abs() < 1e-12, "{f:?}");
    assert!(c.iter().chain(&k).all(|x| *x == 0.0));
}

/// The generated shape functions at any ξ: they reproduce the fields their
/// interpolation holds exactly — a cubic for the Hermite fields, a line
/// for the plain element's linear u — from its nodal values and slopes
/// (with the element on [x_a, x_a + l]), and their axial derivatives are
/// the derivatives of those fields (Hermite and Lagrange interpolation,
/// FORMULATION.md section 3).
#[test]
fn shape_functions_reproduce_the_polynomials_of_their_interpolation() {
    each_planar_variant(|v, rng| {
        let n = with_variant!(v.fields, v.element, v.kinematics, v.order, K => K::NDOF).unwrap();
        let dofs = with_variant!(v.fields, v.element, v.kinematics, v.order, K => K::DOFS).unwrap();
        let (x_a, l) = (rng.uniform(0.0, 3.0), rng.uniform(0.3, 2.0));
        // Per field: g(x) = c0 + c1 x + c2 x² + c3 x³, cubic unless the
        // field is interpolated linearly (no slope unknown).
        let cubic = |field| dofs.iter().any(|d| d.field == field && d.derivative == 1);
        let coefficients: Vec<[f64; 4]> = dofs
            .iter()
            .map(|d| {
                let mut c = [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), 0.0, 0.0];
                if cubic(d.field) {
                    c[2] = rng.uniform(-1.0, 1.0);
                    c[3] = rng.uniform(-1.0, 1.0);
                }
                c
            })
            .collect();
        let field_index = |field| dofs.iter().position(|d| d.field == field).unwrap();
        let g = |field, x: f64| {
            let c = coefficients[field_index(field)];
            [
                c[0] + x * (c[1] + x * (c[2] + x * c[3])),
                c[1] + x * (2.0 * c[2] + 3.0 * x * c[3]),
            ]
        };
        let q: Vec<f64> = (0..n)
            .map(|j| {
                let d = dofs[j % dofs.len()];
                let x = if j < dofs.len() { x_a } else { x_a + l };
                g(d.field, x)[usize::from(d.derivative)]
            })
            .collect();
        for xi in [0.0, 0.17, 0.5, 0.83, 1.0] {
            let (mut shape, mut shape_x) = (vec![0.0; n], vec![0.0; n]);
            with_variant!(v.fields, v.element, v.kinematics, v.order, K => K::shape_functions(xi, l, &mut shape, &mut shape_x)).unwrap();
            for d in dofs {
                let on_field = |w: &[f64]| -> f64 {
                    (0..n)
                        .filter(|j| dofs[j % dofs.len()].field == d.field)
                        .map(|j| w[j] * q[j])
                        .sum()
                };
                let expect = g(d.field, x_a + xi * l);
                assert!(
                    (on_field(&shape) - expect[0]).abs() < 1e-12,
                    "{}: {} at ξ = {xi}",
                    v.name,
                    d.field
                );
                assert!(
                    (on_field(&shape_x) - expect[1]).abs() < 1e-11,
                    "{}: {}' at ξ = {xi}",
                    v.name,
                    d.field
                );
            }
        }
    });
}
