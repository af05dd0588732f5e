//! The generated spatial kernels (`fields = xyz`: u, v, w and the twist φ)
//! checked against what is known independently of the generator:
//! - the run-time Gauss quadrature of the spatial strain energy
//!   (`flexbeam_tests::oracle::quadrature_spatial`, written from the strain
//!   measures without generated code);
//! - central finite differences of the kernels' own residuals, and the
//!   symmetry of the strain tangent;
//! - the planar variants: the spatial element without the out-of-plane
//!   fields is the planar one;
//! - the textbook consistent matrices of the linear element.

use flexbeam_generated::StrainModel as _;
use flexbeam_generated::{
    BeamElement, CATALOGUE, Dof, ElementInputs, ElementKind, Field, Fields, Flow, Kinematics,
    Motion, Section, Variant, with_variant_at,
};
use flexbeam_tests::oracle::quadrature_spatial::SpatialQuadrature;
use flexbeam_tests::support::{Rng, max_abs, max_diff, random_inputs};

/// A variant by its catalogue coordinates.
/// (fields, element, kinematics, rotation order p, model order).
type Id = (Fields, ElementKind, Kinematics, u8, u8);

fn id(v: &Variant) -> Id {
    (v.fields, v.element, v.kinematics, v.rotation_order, v.order)
}

/// Everything the kernels of a variant give at one state.
struct Kernels {
    dofs: &'static [Dof],
    energy: f64,
    /// `K q + r_nl(q)`.
    r_strain: Vec<f64>,
    /// `K + ∂r_nl/∂q`.
    k_strain: Vec<f64>,
    /// `r_nl` from `strain_nonlinear` and from `strain_nonlinear_residual`.
    r_nl_pair: (Vec<f64>, Vec<f64>),
    stiffness: Vec<f64>,
    mass: Vec<f64>,
    /// `reference_motion`: G, K_ref, f.
    reference: [Vec<f64>; 3],
    /// `flow`: C_flow, K_flow, f_flow.
    flow: [Vec<f64>; 3],
    /// `residual(q, q̇, q̈)`.
    residual: Vec<f64>,
    /// `tangents`: ∂r/∂q, ∂r/∂q̇, ∂r/∂q̈.
    tangents: [Vec<f64>; 3],
}

fn kernels<K: BeamElement>(e: &ElementInputs, q: &[f64], qd: &[f64], qdd: &[f64]) -> Kernels {
    let n = K::NDOF;
    let zeros = |k: usize| vec![0.0; k];
    let mut stiffness = zeros(n * n);
    K::stiffness(e, &mut stiffness);
    let mut r_nl = zeros(n);
    K::Strain::strain_nonlinear_residual(e, q, &mut r_nl);
    let (mut r_nl_t, mut k_nl) = (zeros(n), zeros(n * n));
    K::Strain::strain_nonlinear(e, q, &mut r_nl_t, &mut k_nl);
    let r_strain = (0..n)
        .map(|i| r_nl[i] + (0..n).map(|j| stiffness[i * n + j] * q[j]).sum::<f64>())
        .collect();
    let k_strain = (0..n * n).map(|i| stiffness[i] + k_nl[i]).collect();
    let mut mass = zeros(n * n);
    K::mass(e, &mut mass);
    let mut reference = [zeros(n * n), zeros(n * n), zeros(n)];
    {
        let [g, k, f] = &mut reference;
        K::reference_motion(e, g, k, f);
    }
    let mut flow = [zeros(n * n), zeros(n * n), zeros(n)];
    {
        let [c, k, f] = &mut flow;
        K::flow(e, c, k, f);
    }
    let mut residual = zeros(n);
    K::residual(e, q, qd, qdd, &mut residual);
    let mut tangents = [zeros(n * n), zeros(n * n), zeros(n * n)];
    {
        let [a, b, c] = &mut tangents;
        K::tangents(e, q, a, b, c);
    }
    Kernels {
        dofs: K::DOFS,
        energy: K::Strain::strain_energy(e, q),
        r_strain,
        k_strain,
        r_nl_pair: (r_nl_t, r_nl),
        stiffness,
        mass,
        reference,
        flow,
        residual,
        tangents,
    }
}

fn evaluate(v: Id, e: &ElementInputs, q: &[f64], qd: &[f64], qdd: &[f64]) -> Kernels {
    with_variant_at!(v.0, v.1, v.2, v.3, v.4, K => kernels::<K>(e, q, qd, qdd)).expect("a variant")
}

/// The strain residual `K q + r_nl(q)` and the whole `residual(q, q̇, q̈)`.
fn residuals_of<K: BeamElement>(
    e: &ElementInputs,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> [Vec<f64>; 2] {
    let n = K::NDOF;
    let mut k = vec![0.0; n * n];
    K::stiffness(e, &mut k);
    let mut strain: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| k[i * n + j] * q[j]).sum())
        .collect();
    K::Strain::strain_nonlinear_residual(e, q, &mut strain);
    let mut whole = vec![0.0; n];
    K::residual(e, q, qd, qdd, &mut whole);
    [strain, whole]
}

fn residuals(v: Id, e: &ElementInputs, q: &[f64], qd: &[f64], qdd: &[f64]) -> [Vec<f64>; 2] {
    with_variant_at!(v.0, v.1, v.2, v.3, v.4, K => residuals_of::<K>(e, q, qd, qdd))
        .expect("a variant")
}

fn ndof(v: Id) -> usize {
    with_variant_at!(v.0, v.1, v.2, v.3, v.4, K => K::NDOF).expect("a variant")
}

fn spatial_variants() -> Vec<&'static Variant> {
    // The variants exact in rotation are not polynomials; their strain
    // kernels have their own oracle (tests/tests/exact_rotation.rs).
    let v: Vec<_> = CATALOGUE
        .iter()
        .filter(|v| {
            v.fields == Fields::Xyz && v.rotation_order != flexbeam_generated::EXACT_ROTATION
        })
        .collect();
    assert_eq!(
        v.len(),
        16,
        "2 elements × (3 small-strain series orders + 3 second-order orders + 2 small-strain orders at p = 2)"
    );
    v
}

/// `max |a − b| / max |b|` (0 when both vanish).
fn relative(a: &[f64], b: &[f64]) -> f64 {
    let d = max_diff(a, b);
    if d == 0.0 {
        0.0
    } else {
        d / max_abs(b).max(1e-300)
    }
}

/// Section constants and length only (no motion, no flow).
fn static_inputs(rng: &mut Rng) -> ElementInputs {
    let mut e = random_inputs(rng);
    e.motion = Motion::default();
    e.flow = Flow::default();
    e
}

/// A random state of rotations of the given amplitude on an element of
/// length l: displacement values `amplitude·l·r`, slopes and twists
/// `amplitude·r`, twist rates `amplitude·r/l`, r uniform in [−1, 1), so
/// that the slopes, strains and twists are of order `amplitude` and the
/// curvatures of order `amplitude/l` whatever the length.
fn rotations(rng: &mut Rng, dofs: &[Dof], l: f64, amplitude: f64) -> Vec<f64> {
    (0..2 * dofs.len())
        .map(|j| {
            let d = dofs[j % dofs.len()];
            let scale = match (d.field, d.derivative) {
                (Field::Phi, 0) => 1.0,
                (Field::Phi, _) => 1.0 / l,
                (_, 0) => l,
                _ => 1.0,
            };
            amplitude * scale * rng.uniform(-1.0, 1.0)
        })
        .collect()
}

/// Random inputs with every inertia constant nonzero.
fn inputs_with_rotary_inertia(rng: &mut Rng) -> ElementInputs {
    let mut e = random_inputs(rng);
    e.section.rho_ip = rng.uniform(0.05, 0.5);
    e.section.rho_iy = rng.uniform(0.05, 0.5);
    e.section.rho_iz = rng.uniform(0.05, 0.5);
    e
}

/// Compares the generated strain energy, strain residual `K q + r_nl` and
/// strain tangent `K + ∂r_nl/∂q` of every spatial variant with the run-time
/// quadrature oracle (`oracle::quadrature_spatial`) at random states of the
/// given amplitude; returns the worst relative differences (energy,
/// residual, tangent) per variant.
fn worst_against_quadrature(
    amplitude: f64,
    scaled: bool,
    samples: usize,
) -> Vec<(&'static str, [f64; 3])> {
    let mut out = Vec::new();
    for (k, v) in spatial_variants().into_iter().enumerate() {
        let mut rng = Rng(0x5EA7_1A1C_0000_0001 ^ ((k as u64 + 1) << 8));
        let oracle = SpatialQuadrature::new(v.element, v.kinematics, v.order)
            .at_rotation_order(v.rotation_order);
        let n = oracle.ndof();
        assert_eq!(ndof(id(v)), n, "{}", v.name);
        let mut worst = [0.0f64; 3];
        for _ in 0..samples {
            let e = static_inputs(&mut rng);
            let dofs =
                with_variant_at!(v.fields, v.element, v.kinematics, v.rotation_order, v.order, K => K::DOFS).unwrap();
            let q = if scaled {
                rotations(&mut rng, dofs, e.l, amplitude)
            } else {
                rng.vec(n, amplitude)
            };
            let g = evaluate(id(v), &e, &q, &vec![0.0; n], &vec![0.0; n]);
            let layout: Vec<(Field, u8)> = g.dofs.iter().map(|d| (d.field, d.derivative)).collect();
            assert_eq!(
                layout,
                oracle.layout(),
                "{}: the unknowns of a node",
                v.name
            );
            let h = oracle.strain(&e, &q);
            worst[0] = worst[0].max((g.energy - h.energy).abs() / h.energy.abs());
            worst[1] = worst[1].max(relative(&g.r_strain, &h.residual));
            worst[2] = worst[2].max(relative(&g.k_strain, &h.tangent));
            // The residual of `strain_nonlinear` is `strain_nonlinear_residual`.
            let (a, b) = &g.r_nl_pair;
            assert!(
                max_diff(a, b) <= 1e-14 * max_abs(b),
                "{}: r_nl of strain_nonlinear vs strain_nonlinear_residual",
                v.name
            );
        }
        out.push((v.name, worst));
    }
    out
}

/// (a) Every spatial variant's `strain_energy`, strain residual
/// (`stiffness`·q + `strain_nonlinear_residual`) and strain tangent
/// (`stiffness` + the tangent of `strain_nonlinear`) against the run-time
/// quadrature oracle `oracle::quadrature_spatial` (the measures as
/// formulas, the density truncated by degree, derivatives by forward
/// differentiation, 10 Gauss points), at random lengths and sections,
/// relative to the largest entry, to 1e-12:
/// - every variant at rotations of amplitude 0.1 ([`rotations`]: slopes,
///   twists and strains up to 0.1, curvatures up to 0.1/l);
/// - the variants of order ≤ 4 also at raw unknowns uniform in ±0.3 (on
///   elements of 0.3-2 m: slopes near 1, curvatures up to 10).
///
/// Measured (10 states each): worst 5.8e-14 at rotations of 0.1; at raw
/// ±0.3 worst 8.9e-13 (plain small-strain order 4 energy). The whole
/// small-strain energy (order 6) at raw ±0.3 differs by up to 1.1e-11
/// (raw ±0.1: 5.2e-12; rotations 0.3: 7.8e-12): its degree-5 and -6 parts
/// alone (order 6 minus order 4) agree to 1e-12 of themselves where they
/// are large and the relative difference grows as they shrink, the
/// signature of round-off in sums of large monomials, not of a wrong
/// coefficient; so order 6 is held to 1e-12 only at the smaller states.
#[test]
fn spatial_strain_kernels_equal_the_run_time_quadrature() {
    for (amplitude, scaled) in [(0.1, true), (0.3, false)] {
        for (name, [energy, residual, tangent]) in worst_against_quadrature(amplitude, scaled, 10) {
            eprintln!(
                "quadrature, amplitude {amplitude} (rotations: {scaled}): {name}: energy \
                 {energy:.1e}, residual {residual:.1e}, tangent {tangent:.1e}"
            );
            if !scaled && name.ends_with("O6") {
                continue;
            }
            if !scaled && name.contains("P2") {
                // The rotation order p = 2 at raw ±0.3: residual and tangent
                // to 1.5e-13, the energy to 3.5e-12 (plain, order 4) — the
                // energy alone is a sum of large cancelling monomials there,
                // and its gradient, derived from the same polynomial, agrees
                // 30 times closer, so the coefficients are right.
                assert!(
                    energy < 1e-11 && residual < 1e-12 && tangent < 1e-12,
                    "{name} at amplitude {amplitude}: energy {energy:e}, residual \
                     {residual:e}, tangent {tangent:e}"
                );
                continue;
            }
            assert!(
                energy < 1e-12 && residual < 1e-12 && tangent < 1e-12,
                "{name} at amplitude {amplitude}: energy {energy:e}, residual {residual:e}, \
                 tangent {tangent:e}"
            );
        }
    }
}

/// Five-point central differences `(8(f(+h) − f(−h)) − (f(+2h) − f(−2h)))/12h`
/// of `f` in every entry of `x`, column by column (row-major `m × n`).
fn jacobian(x: &[f64], h: f64, f: impl Fn(&[f64]) -> Vec<f64>) -> Vec<f64> {
    let n = x.len();
    let mut columns = Vec::new();
    for j in 0..n {
        let at = |steps: f64| {
            let mut y = x.to_vec();
            y[j] += steps * h;
            f(&y)
        };
        let (p1, m1, p2, m2) = (at(1.0), at(-1.0), at(2.0), at(-2.0));
        columns.push(
            (0..p1.len())
                .map(|i| (8.0 * (p1[i] - m1[i]) - (p2[i] - m2[i])) / (12.0 * h))
                .collect::<Vec<f64>>(),
        );
    }
    let m = columns[0].len();
    (0..m * n).map(|k| columns[k % n][k / n]).collect()
}

/// (b) The generated tangents against five-point central differences of the
/// generated residuals (h = 1e-3, error of order h⁴): the strain tangent
/// against the strain residual, the strain residual against the strain
/// energy, and the whole `tangents` (∂r/∂q, ∂r/∂q̇, ∂r/∂q̈) against the whole
/// `residual` with every motion, flow and inertia input nonzero (ρI_p,
/// ρI_y, ρI_z too); and the symmetry of the strain tangent.
#[test]
fn spatial_tangents_equal_finite_differences_and_are_symmetric() {
    let mut worst = [0.0f64; 5];
    for (k, v) in spatial_variants().into_iter().enumerate() {
        let mut rng = Rng(0xF1D1_FF00_0000_0001 ^ ((k as u64 + 1) << 8));
        let n = ndof(id(v));
        for _ in 0..2 {
            let e = inputs_with_rotary_inertia(&mut rng);
            let (q, qd, qdd) = (rng.vec(n, 0.3), rng.vec(n, 0.5), rng.vec(n, 0.5));
            let g = evaluate(id(v), &e, &q, &qd, &qdd);
            let h = 1e-3;
            let fd = jacobian(&q, h, |x| residuals(id(v), &e, x, &qd, &qdd)[0].clone());
            let err = relative(&g.k_strain, &fd);
            worst[0] = worst[0].max(err);
            assert!(
                err < 1e-7,
                "{}: strain tangent vs differences: {err:e}",
                v.name
            );
            let fd = jacobian(&q, h, |x| {
                vec![with_variant_at!(v.fields, v.element, v.kinematics, v.rotation_order, v.order, K => <K as BeamElement>::Strain::strain_energy(&e, x)).unwrap()]
            });
            let err = relative(&g.r_strain, &fd);
            worst[1] = worst[1].max(err);
            assert!(err < 1e-7, "{}: strain residual vs dV/dq: {err:e}", v.name);
            let states = [&q, &qd, &qdd];
            for (which, exact) in g.tangents.iter().enumerate() {
                let fd = jacobian(states[which], h, |x| {
                    let mut s = [q.clone(), qd.clone(), qdd.clone()];
                    s[which] = x.to_vec();
                    residuals(id(v), &e, &s[0], &s[1], &s[2])[1].clone()
                });
                let err = relative(exact, &fd);
                worst[2 + which] = worst[2 + which].max(err);
                assert!(
                    err < 1e-7,
                    "{}: tangent {which} vs differences: {err:e}",
                    v.name
                );
            }
            for i in 0..n {
                for j in 0..i {
                    let (a, b) = (g.k_strain[i * n + j], g.k_strain[j * n + i]);
                    assert!(
                        (a - b).abs() <= 1e-14 * max_abs(&g.k_strain),
                        "{}: strain tangent [{i}][{j}] {a} vs {b}",
                        v.name
                    );
                }
            }
        }
    }
    eprintln!(
        "finite differences, worst relative: strain tangent {:.1e}, strain residual {:.1e}, \
         d_q {:.1e}, d_q_dot {:.1e}, mass {:.1e}",
        worst[0], worst[1], worst[2], worst[3], worst[4]
    );
}

/// Indices in the spatial element of the unknowns of a planar one: the same
/// field, derivative and node.
fn embedding(spatial: &[Dof], planar: &[Dof]) -> Vec<usize> {
    (0..2 * planar.len())
        .map(|j| {
            let d = planar[j % planar.len()];
            let at = spatial
                .iter()
                .position(|s| s.field == d.field && s.derivative == d.derivative)
                .expect("the spatial element has every planar unknown");
            (j / planar.len()) * spatial.len() + at
        })
        .collect()
}

fn pick(x: &[f64], idx: &[usize]) -> Vec<f64> {
    idx.iter().map(|&i| x[i]).collect()
}

fn block(m: &[f64], n: usize, rows: &[usize], cols: &[usize]) -> Vec<f64> {
    rows.iter()
        .flat_map(|&i| cols.iter().map(move |&j| m[i * n + j]))
        .collect()
}

/// The worst relative differences of a spatial evaluation restricted to
/// the planar unknowns from the planar evaluation, by what is compared.
fn restriction_differences(s: &Kernels, p: &Kernels, idx: &[usize]) -> Vec<(&'static str, f64)> {
    let n = s.r_strain.len();
    let others: Vec<usize> = (0..n).filter(|i| !idx.contains(i)).collect();
    let mut d = vec![
        (
            "strain energy",
            (s.energy - p.energy).abs() / p.energy.abs(),
        ),
        (
            "strain residual",
            relative(&pick(&s.r_strain, idx), &p.r_strain),
        ),
        (
            "strain tangent",
            relative(&block(&s.k_strain, n, idx, idx), &p.k_strain),
        ),
        (
            "strain residual off the plane",
            max_abs(&pick(&s.r_strain, &others)) / max_abs(&p.r_strain),
        ),
        ("mass", relative(&block(&s.mass, n, idx, idx), &p.mass)),
        ("residual", relative(&pick(&s.residual, idx), &p.residual)),
    ];
    let names = [["G", "K_ref", "f"], ["C_flow", "K_flow", "f_flow"]];
    for (part, (sp, pp)) in [(&s.reference, &p.reference), (&s.flow, &p.flow)]
        .into_iter()
        .enumerate()
    {
        for k in 0..3 {
            let a = if k == 2 {
                pick(&sp[k], idx)
            } else {
                block(&sp[k], n, idx, idx)
            };
            d.push((names[part][k], relative(&a, &pp[k])));
        }
    }
    for (k, name) in ["d_q", "d_q_dot", "d_q_ddot"].into_iter().enumerate() {
        d.push((
            name,
            relative(&block(&s.tangents[k], n, idx, idx), &p.tangents[k]),
        ));
    }
    d
}

/// (c) The spatial variants against the planar ones of the same
/// interpolation, family and order: with w = w_x = φ (= φ_x) = 0 (and
/// their rates) the spatial element is the x-y one, with v = v_x = φ = 0
/// the x-z one. Compared on the planar unknowns, to 1e-12 relative: the
/// strain energy, residual and tangent (the off-plane rows of the strain
/// residual vanish: the energy is even in (w, φ) and in (v, φ)), and with
/// ρI_y = ρI_z = 0 (the planar elements have no rotary inertia) the mass,
/// `reference_motion` (G, K_ref, f), `flow` (C, K, f), the whole residual
/// and `tangents`, at random motion and flow:
/// - with ρI_p = 0 at any joint motion;
/// - with ρI_p ≠ 0 for spin about the plane's normal (z for x-y, y for
///   x-z; ω and ω̇ along it, the joint acceleration and gravity any).
///
/// With ρI_p ≠ 0 and a general ω the planar rows differ (the twist inertia
/// couples, measured and printed, not asserted).
#[test]
fn spatial_variants_without_the_out_of_plane_fields_are_the_planar_ones() {
    let mut worst: Vec<(String, f64)> = Vec::new();
    let mut general: f64 = 0.0;
    let note = |what: String, x: f64, worst: &mut Vec<(String, f64)>| match worst
        .iter_mut()
        .find(|(w, _)| *w == what)
    {
        Some(entry) => entry.1 = entry.1.max(x),
        None => worst.push((what, x)),
    };
    for (k, v) in spatial_variants().into_iter().enumerate() {
        let mut rng = Rng(0x9A4E_0000_0000_0001 ^ ((k as u64 + 1) << 8));
        for (plane, normal) in [(Fields::Xy, 2), (Fields::Xz, 1)] {
            // The planar variant of the same family (in a plane every
            // rotation order gives the planar measures).
            let pid = (
                plane,
                v.element,
                v.kinematics,
                v.kinematics.default_rotation_order(),
                v.order,
            );
            let (n, m) = (ndof(id(v)), ndof(pid));
            for case in 0..3 {
                let mut e = random_inputs(&mut rng);
                e.section.rho_ip = if case == 0 {
                    0.0
                } else {
                    rng.uniform(0.05, 0.5)
                };
                if case == 1 {
                    let (spin, rate) = (rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
                    e.motion.omega = [0.0; 3];
                    e.motion.omega_dot = [0.0; 3];
                    e.motion.omega[normal] = spin;
                    e.motion.omega_dot[normal] = rate;
                }
                // The whole energy (order 6) at raw ±0.3 (slopes near 1)
                // loses up to 3e-12 of the tangent to round-off in both
                // evaluations (as in the comparison with the quadrature):
                // it is compared at ±0.1.
                let amplitude = if v.order == 6 { 0.1 } else { 0.3 };
                let (q, qd, qdd) = (rng.vec(m, amplitude), rng.vec(m, 0.5), rng.vec(m, 0.5));
                let p = evaluate(pid, &e, &q, &qd, &qdd);
                let spatial_dofs =
                    with_variant_at!(v.fields, v.element, v.kinematics, v.rotation_order, v.order, K => K::DOFS)
                        .unwrap();
                let idx = embedding(spatial_dofs, p.dofs);
                let embed = |x: &[f64]| {
                    let mut y = vec![0.0; n];
                    for (a, &i) in idx.iter().enumerate() {
                        y[i] = x[a];
                    }
                    y
                };
                let s = evaluate(id(v), &e, &embed(&q), &embed(&qd), &embed(&qdd));
                for (what, d) in restriction_differences(&s, &p, &idx) {
                    if case == 2 {
                        general = general.max(d);
                        note(
                            format!("{what}, rho_ip, general omega (not asserted)"),
                            d,
                            &mut worst,
                        );
                        continue;
                    }
                    let label = format!("{what}, {}", ["rho_ip = 0", "rho_ip, normal spin"][case]);
                    assert!(d < 1e-12, "{} vs {plane}: {label}: {d:e}", v.name);
                    note(label, d, &mut worst);
                }
            }
        }
    }
    for (what, d) in worst {
        eprintln!("restriction to the planar variants, worst: {what}: {d:.1e}");
    }
    eprintln!(
        "restriction with rho_ip != 0 and a general omega: worst {general:.1e} (not asserted)"
    );
}

/// The unknowns of `field`, node-major: `[value_a, (slope_a), value_b, (slope_b)]`.
fn field_indices(dofs: &[Dof], field: Field) -> Vec<usize> {
    (0..2 * dofs.len())
        .filter(|&j| dofs[j % dofs.len()].field == field)
        .collect()
}

/// `scale · block` placed on `idx`, in an `n × n` zero matrix.
fn placed(n: usize, idx: &[usize], block: &[f64], scale: f64) -> Vec<f64> {
    let mut m = vec![0.0; n * n];
    for (a, &i) in idx.iter().enumerate() {
        for (b, &j) in idx.iter().enumerate() {
            m[i * n + j] = scale * block[a * idx.len() + b];
        }
    }
    m
}

fn hermite_mass(l: f64) -> [f64; 16] {
    let l2 = l * l;
    [
        156.0,
        22.0 * l,
        54.0,
        -13.0 * l, //
        22.0 * l,
        4.0 * l2,
        13.0 * l,
        -3.0 * l2, //
        54.0,
        13.0 * l,
        156.0,
        -22.0 * l, //
        -13.0 * l,
        -3.0 * l2,
        -22.0 * l,
        4.0 * l2,
    ]
}

fn hermite_bending(l: f64) -> [f64; 16] {
    let l2 = l * l;
    [
        12.0,
        6.0 * l,
        -12.0,
        6.0 * l, //
        6.0 * l,
        4.0 * l2,
        -6.0 * l,
        2.0 * l2, //
        -12.0,
        -6.0 * l,
        12.0,
        -6.0 * l, //
        6.0 * l,
        2.0 * l2,
        -6.0 * l,
        4.0 * l2,
    ]
}

fn hermite_axial(l: f64) -> [f64; 16] {
    let l2 = l * l;
    [
        36.0,
        3.0 * l,
        -36.0,
        3.0 * l, //
        3.0 * l,
        4.0 * l2,
        -3.0 * l,
        -l2, //
        -36.0,
        -3.0 * l,
        36.0,
        -3.0 * l, //
        3.0 * l,
        -l2,
        -3.0 * l,
        4.0 * l2,
    ]
}

/// The consistent matrices of a field: `(mass per unit density ∫NᵀN dx,
/// ∫N'ᵀN' dx, ∫N''ᵀN'' dx)` for a linear (2 unknowns) or Hermite (4) field.
fn consistent(l: f64, unknowns: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    if unknowns == 2 {
        let m = [2.0, 1.0, 1.0, 2.0].map(|x| x * l / 6.0).to_vec();
        let k = [1.0, -1.0, -1.0, 1.0].map(|x| x / l).to_vec();
        (m, k, vec![])
    } else {
        (
            hermite_mass(l).map(|x| x * l / 420.0).to_vec(),
            hermite_axial(l).map(|x| x / (30.0 * l)).to_vec(),
            hermite_bending(l).map(|x| x / (l * l * l)).to_vec(),
        )
    }
}

/// A section constant: its name, how to set it, and the (field, consistent
/// matrix: 0 mass, 1 `∫N'ᵀN' dx`, 2 `∫N''ᵀN'' dx`) it multiplies.
type Constant = (
    &'static str,
    fn(&mut Section, f64),
    &'static [(Field, usize)],
);

/// (d) The linear matrices of every spatial variant against the textbook
/// consistent matrices (Przemieniecki, Theory of Matrix Structural
/// Analysis, 1968; Cook et al., Concepts and Applications of FEA): one
/// section constant nonzero at a time, fixed length, no motion.
/// - Twist mass, only ρI_p: `ρI_p l/6·[[2,1],[1,2]]` on φ (plain, linear
///   φ) or the Hermite `ρI_p l/420·[…]` on (φ, φ_x) (cubic-axial), zero
///   elsewhere; likewise ρA on u (linear or Hermite), v and w (Hermite), and
///   the rotary inertia ρI_z on v, ρI_y on w: `ρI/(30l)·[36, 3l, …]`
///   (`ρI ∫N'ᵀN' dx`).
/// - Stiffness: GJ on φ (`GJ/l·[[1,−1],[−1,1]]` or the Hermite
///   `GJ/(30l)·[36, 3l, …]`), EA on u the same, EI_z on v and EI_y on w the
///   Euler-Bernoulli `EI/l³·[12, 6l, …]` (slopes as unknowns, so the x-z
///   matrix has the x-y signs); and no nonlinear strain terms at order 2.
#[test]
fn linear_spatial_matrices_are_textbook() {
    let mut worst: f64 = 0.0;
    for (k, v) in spatial_variants().into_iter().enumerate() {
        let mut rng = Rng(0x7E47_B00C_0000_0001 ^ ((k as u64 + 1) << 8));
        let dofs = with_variant_at!(v.fields, v.element, v.kinematics, v.rotation_order, v.order, K => K::DOFS).unwrap();
        let n = 2 * dofs.len();
        let l = rng.uniform(0.3, 2.0);
        let x = rng.uniform(0.5, 3.0);
        let masses: [Constant; 4] = [
            ("rho_ip", |s, x| s.rho_ip = x, &[(Field::Phi, 0)]),
            (
                "rho_a",
                |s, x| s.rho_a = x,
                &[(Field::U, 0), (Field::V, 0), (Field::W, 0)],
            ),
            ("rho_iz", |s, x| s.rho_iz = x, &[(Field::V, 1)]),
            ("rho_iy", |s, x| s.rho_iy = x, &[(Field::W, 1)]),
        ];
        let stiffnesses: [Constant; 4] = [
            ("gj", |s, x| s.gj = x, &[(Field::Phi, 1)]),
            ("ea", |s, x| s.ea = x, &[(Field::U, 1)]),
            ("eiz", |s, x| s.eiz = x, &[(Field::V, 2)]),
            ("eiy", |s, x| s.eiy = x, &[(Field::W, 2)]),
        ];
        for (is_mass, list) in [(true, masses), (false, stiffnesses)] {
            for (name, set, parts) in list {
                let mut e = ElementInputs {
                    l,
                    x_a: 1.0,
                    ..Default::default()
                };
                set(&mut e.section, x);
                let mut expect = vec![0.0; n * n];
                for &(field, which) in parts {
                    let idx = field_indices(dofs, field);
                    let c = consistent(l, idx.len());
                    let b = [c.0, c.1, c.2][which].clone();
                    let p = placed(n, &idx, &b, x);
                    for i in 0..n * n {
                        expect[i] += p[i];
                    }
                }
                let q = rng.vec(n, 0.3);
                let z = vec![0.0; n];
                let g = evaluate(id(v), &e, &q, &z, &z);
                let got = if is_mass { &g.mass } else { &g.stiffness };
                let err = relative(got, &expect);
                worst = worst.max(err);
                assert!(
                    err < 1e-13,
                    "{}: {name} alone: {err:e}\n{got:?}\nvs\n{expect:?}",
                    v.name
                );
                if v.order == 2 && !is_mass {
                    assert!(
                        g.r_nl_pair.1.iter().all(|r| *r == 0.0),
                        "{}: nonlinear strain terms at order 2",
                        v.name
                    );
                }
            }
        }
    }
    eprintln!("textbook linear matrices, worst relative difference {worst:.1e}");
}
