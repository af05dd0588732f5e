//! The non-rotating cantilever: statics, discrete and time-domain
//! frequencies, energy conservation of the time integrators, and the
//! energy-conserving midpoint scheme (its energy at large amplitude, its
//! order, its time reversibility).
//!
//! Beam of Kane, Ryan & Banerjee (1987) (VALIDATION.md): L = 10 m,
//! ρA = 1.2 kg/m, EA = 2.8e7 N, EI = 1.4e4 N m², clamped at x = 0.
//! Analytic references (VALIDATION.md, Euler-Bernoulli beam and bar):
//! - static: tip load P gives `PL³/(3EI)`, uniform load q gives `qL⁴/(8EI)`,
//!   an axial load gives the bar solution;
//! - bending: `ω_n = (β_n L)² √(EI/(ρA L⁴))`, β₁L = 1.875104, β₂L = 4.694091;
//! - axial: `ω_n = (2n−1)(π/2) √(EA/ρA) / L`.

use flexbeam::model::{InitialState, IntegratorKind, JacobianPolicy, ModelSpec, SolverSpec};
use flexbeam::simulate::{Outcome, Record, Simulation};
use flexbeam::solve::banded::BandedMatrix;
use flexbeam::system::Assembly;
use flexbeam_generated::{
    BeamElement, Dof, Field, XyCubicAxialSecondOrderO2, XyCubicAxialSecondOrderO4,
    XyPlainSecondOrderO2, XyPlainSecondOrderO4, XzCubicAxialSecondOrderO2,
    XzCubicAxialSecondOrderO4, XzPlainSecondOrderO2,
};
use flexbeam_tests::support::{
    cantilever_model, global_unknowns, kane_section, max_abs, run_records, simulate_records,
};

const L: f64 = 10.0;
const G: f64 = 9.81;
/// β_n L of VALIDATION.md, to the 7 digits given there.
const BETA_L_TABLE: [f64; 2] = [1.875104, 4.694091];

/// β_n L to full precision: the roots of the clamped-free frequency
/// equation `cos βL cosh βL + 1 = 0`, by Newton from the table's values (the
/// table's 7 digits would limit the reference to ~7e-8, the size of the
/// 16-element error of ω₁).
fn beta_l(n: usize) -> f64 {
    let mut x = BETA_L_TABLE[n];
    for _ in 0..8 {
        let f = x.cos() * x.cosh() + 1.0;
        let df = -x.sin() * x.cosh() + x.cos() * x.sinh();
        x -= f / df;
    }
    assert!((x - BETA_L_TABLE[n]).abs() < 1e-6, "β{}L = {x}", n + 1);
    x
}

fn ei() -> f64 {
    kane_section().eiz
}
fn ea() -> f64 {
    kane_section().ea
}
fn rho_a() -> f64 {
    kane_section().rho_a
}

/// Analytic bending frequency n (0-based) of the uniform cantilever.
fn bending_omega(n: usize) -> f64 {
    beta_l(n).powi(2) * (ei() / (rho_a() * L.powi(4))).sqrt()
}

/// Analytic axial frequency n (0-based) of the clamped-free bar.
fn axial_omega(n: usize) -> f64 {
    (2 * n + 1) as f64 * std::f64::consts::FRAC_PI_2 * (ea() / rho_a()).sqrt() / L
}

/// The model for variant `K`.
fn model<K: BeamElement>(elements: usize) -> ModelSpec {
    cantilever_model(K::FIELDS, K::ELEMENT, K::ORDER, elements, L)
}

/// Index of the lateral field (1 = v, 2 = w) in the record's tip.
fn lateral<K: BeamElement>() -> usize {
    K::LATERAL[0]
        .component()
        .expect("a lateral field has a direction")
}

/// Gravity of magnitude `g` along the variant's lateral axis, pointing to −y
/// (x-y) or −z (x-z).
fn lateral_gravity<K: BeamElement>(g: f64) -> [f64; 3] {
    let mut v = [0.0; 3];
    v[lateral::<K>()] = -g;
    v
}

/// The static equilibrium of `spec` through the public run: `simulate`
/// with `initial = Static` and t_end = 0 delivers the t = 0 record.
fn static_record(spec: &ModelSpec) -> Record {
    let mut spec = spec.clone();
    spec.initial = InitialState::Static;
    spec.solver.t_end = 0.0;
    let (result, rows) = simulate_records(&spec);
    assert_eq!(result.outcome, Outcome::Completed, "{}", result.variant);
    assert_eq!(rows.len(), 1);
    rows[0]
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The nodal unknown of every global unknown of the model's mesh.
fn unknown_dofs(sim: &mut Simulation) -> Vec<Dof> {
    global_unknowns(sim.system(), 0.0)
        .iter()
        .map(|u| u.dof)
        .collect()
}

fn is_axial(dof: &Dof) -> bool {
    dof.field == Field::U
}

// ---------------------------------------------------------------------------
// 1. Statics
// ---------------------------------------------------------------------------

/// Euler-Bernoulli cantilever (VALIDATION.md "Static"): a tip mass m and the
/// beam's own weight under gravity g across the beam give the tip deflection
/// `m g L³/(3EI) + ρA g L⁴/(8EI)` and the root moment `m g L + ρA g L²/2`
/// (hogging: EI s''(0) has the sign of the load). Cubic Hermite elements
/// with consistent loads are nodally exact for both loads (the exact
/// solution is a cubic plus the fixed-end solution of each element, whose
/// end forces the consistent load reproduces), and so is the clamp reaction:
/// the only error is round-off, ~1e-13 here, hence 1e-10.
fn check_static_lateral<K: BeamElement>(elements: usize, tip_mass: f64) {
    let mut spec = model::<K>(elements);
    spec.tip_mass = tip_mass;
    spec.motion.gravity = lateral_gravity::<K>(G);
    let r = static_record(&spec);
    let s = lateral::<K>();
    let deflection =
        tip_mass * G * L.powi(3) / (3.0 * ei()) + rho_a() * G * L.powi(4) / (8.0 * ei());
    let moment = tip_mass * G * L + rho_a() * G * L * L / 2.0;
    eprintln!(
        "static {:?} {:?} O{}, {elements} el: tip {:?} (expected lateral {:+.12e}), moment {:+.12e} (expected {:+.12e}), axial force {:e}",
        K::FIELDS,
        K::ELEMENT,
        K::ORDER,
        r.tip,
        -deflection,
        r.root_bending_moment,
        -moment,
        r.root_axial_force
    );
    // The load points to −y (−z), so does the deflection.
    assert!(relative(r.tip[s], -deflection) < 1e-10, "{:?}", r.tip);
    // Sagging from the root, the beam is concave towards the load: EI s''(0) < 0.
    assert!(relative(r.root_bending_moment, -moment) < 1e-10);
    // No axial load, no coupling at order 2: u and the axial force vanish.
    assert!(r.tip[0].abs() < 1e-14 * deflection, "{:?}", r.tip);
    assert!(r.root_axial_force.abs() < 1e-10 * moment / L);
    // The other lateral component does not exist in a planar variant.
    assert_eq!(r.tip[3 - s], 0.0);
}

#[test]
fn static_lateral_load_is_nodally_exact_at_order_two() {
    for elements in [1, 3, 8] {
        check_static_lateral::<XyPlainSecondOrderO2>(elements, 2.0);
        check_static_lateral::<XyCubicAxialSecondOrderO2>(elements, 2.0);
        check_static_lateral::<XzPlainSecondOrderO2>(elements, 2.0);
        check_static_lateral::<XzCubicAxialSecondOrderO2>(elements, 2.0);
    }
}

/// Bar under its weight and a tip mass, gravity along +x: `N(x) = m g +
/// ρA g (L − x)`, `u(L) = m g L/EA + ρA g L²/(2EA)`, root axial force
/// (tension) `m g + ρA g L`. The cubic-axial element holds the exact
/// quadratic u; the linear u of the plain element with consistent loads is
/// exact at the nodes (1-D Green's function argument), so both are exact up
/// to round-off: 1e-10.
fn check_static_axial<K: BeamElement>(elements: usize, tip_mass: f64) {
    let mut spec = model::<K>(elements);
    spec.tip_mass = tip_mass;
    spec.motion.gravity = [G, 0.0, 0.0];
    let r = static_record(&spec);
    let u_tip = tip_mass * G * L / ea() + rho_a() * G * L * L / (2.0 * ea());
    let force = tip_mass * G + rho_a() * G * L;
    eprintln!(
        "axial {:?} {:?}, {elements} el: u_tip {:+.12e} (expected {:+.12e}), N(0) {:+.12e} (expected {:+.12e})",
        K::FIELDS,
        K::ELEMENT,
        r.tip[0],
        u_tip,
        r.root_axial_force,
        force
    );
    assert!(relative(r.tip[0], u_tip) < 1e-10);
    assert!(relative(r.root_axial_force, force) < 1e-10);
    assert!(r.tip[1] == 0.0 && r.tip[2] == 0.0, "{:?}", r.tip);
    assert!(r.root_bending_moment.abs() < 1e-10 * force * L);
}

#[test]
fn static_axial_load_gives_the_bar_solution() {
    for elements in [1, 3, 8] {
        check_static_axial::<XyPlainSecondOrderO2>(elements, 2.0);
        check_static_axial::<XyCubicAxialSecondOrderO2>(elements, 2.0);
        check_static_axial::<XzPlainSecondOrderO2>(elements, 2.0);
        check_static_axial::<XzCubicAxialSecondOrderO2>(elements, 2.0);
    }
}

/// The plain element at order 2 is exact at every node, not only the tip:
/// the static axial state interpolates `u(x) = (m g x + ρA g (L x − x²/2))/EA`.
#[test]
fn static_axial_plain_element_is_exact_at_every_node() {
    let elements = 5;
    let tip_mass = 2.0;
    let mut spec = model::<XyPlainSecondOrderO2>(elements);
    spec.tip_mass = tip_mass;
    spec.motion.gravity = [G, 0.0, 0.0];
    let mut sim = Simulation::of::<XyPlainSecondOrderO2>(&spec).unwrap();
    sim.initialize(InitialState::Static).unwrap();
    let dofs = unknown_dofs(&mut sim);
    let q = sim.state().q.clone();
    let h = L / elements as f64;
    let mut node = 0;
    for (g, dof) in dofs.iter().enumerate() {
        if (dof.field, dof.derivative) == (Field::U, 0) {
            node += 1;
            let x = node as f64 * h;
            let exact = (tip_mass * G * x + rho_a() * G * (L * x - x * x / 2.0)) / ea();
            assert!(
                relative(q[g], exact) < 1e-10,
                "node {node}: {} vs {exact}",
                q[g]
            );
        }
    }
    assert_eq!(node, elements);
}

/// Order 4 against order 2 under the same lateral gravity `g` (tip mass
/// 2 kg): the relative difference of the tip deflections, and checks that
/// hold exactly at any load.
fn order_four_vs_linear<K4: BeamElement, K2: BeamElement>(elements: usize, g: f64) -> f64 {
    let tip_mass = 2.0;
    let mut spec = model::<K4>(elements);
    spec.tip_mass = tip_mass;
    spec.motion.gravity = lateral_gravity::<K4>(g);
    spec.solver.newton_tolerance = 1e-12;
    let nonlinear = static_record(&spec);
    let mut spec2 = model::<K2>(elements);
    spec2.tip_mass = tip_mass;
    spec2.motion.gravity = lateral_gravity::<K2>(g);
    let linear = static_record(&spec2);
    let s = lateral::<K4>();
    let d = relative(nonlinear.tip[s], linear.tip[s]);
    let dm = relative(nonlinear.root_bending_moment, linear.root_bending_moment);
    eprintln!(
        "O4 {:?} {:?}, g = {g}: tip {:+.10e} vs linear {:+.10e}, deflection/L {:.2e}, relative difference {d:.3e}; root moment {:+.6e} vs {:+.6e} ({dm:.3e}); axial force {:+.3e} N, u_tip {:+.3e} m",
        K4::FIELDS,
        K4::ELEMENT,
        nonlinear.tip[s],
        linear.tip[s],
        linear.tip[s].abs() / L,
        nonlinear.root_bending_moment,
        linear.root_bending_moment,
        nonlinear.root_axial_force,
        nonlinear.tip[0],
    );
    // The loads are lateral in a joint frame that does not turn: the strain
    // energy depends on u only through u', u'' (it is invariant under an
    // axial shift), so the clamp's axial reaction is the sum of the axial
    // loads, zero, up to round-off (the lateral load is ~10 N).
    assert!(nonlinear.root_axial_force.abs() < 1e-10 * (tip_mass + rho_a() * L) * g);
    // Foreshortening: the tip moves towards the root, u ≈ −½∫v'² dx < 0.
    assert!(nonlinear.tip[0] < 0.0);
    // A dead load on a bending cantilever: the lever arm shortens, the
    // deflection is below the linear one (elastica).
    assert!(nonlinear.tip[s].abs() < linear.tip[s].abs());
    assert_eq!(nonlinear.tip[s].signum(), linear.tip[s].signum());
    d
}

/// Order 4 at a small load (tip deflection/L = 1.5e-3 and 7.7e-3): the
/// geometric nonlinearity changes the linear tip deflection by a relative
/// amount of order (deflection/L)² (the elastica's first correction, e.g.
/// Bisshopp & Drucker 1945), so the difference to the linear solution is a
/// few parts in 1e4 at most and it grows with the square of the load: ×25
/// for 5× the load, to O((deflection/L)²) ≈ 1e-4 relative, plus Newton
/// tolerance (1e-12) and round-off on a difference of 6e-6: 2 % margin.
/// The cubic-axial element is nodally exact at order 2 (above) and free of
/// membrane locking, so the difference is the model's, not the mesh's; the
/// plain element locks (FORMULATION.md section 3): its difference at the
/// smaller load is far larger, and it is only reported.
#[test]
fn static_order_four_agrees_with_linear_at_small_load() {
    let xy = [
        order_four_vs_linear::<XyCubicAxialSecondOrderO4, XyCubicAxialSecondOrderO2>(8, 0.1),
        order_four_vs_linear::<XyCubicAxialSecondOrderO4, XyCubicAxialSecondOrderO2>(8, 0.5),
    ];
    let xz = [
        order_four_vs_linear::<XzCubicAxialSecondOrderO4, XzCubicAxialSecondOrderO2>(8, 0.1),
        order_four_vs_linear::<XzCubicAxialSecondOrderO4, XzCubicAxialSecondOrderO2>(8, 0.5),
    ];
    eprintln!(
        "O4 − O2 relative difference: {:.3e} and {:.3e} (ratio {:.3}, quadratic: 25)",
        xy[0],
        xy[1],
        xy[1] / xy[0]
    );
    // The two planes are the same problem.
    assert!((xy[0] - xz[0]).abs() < 1e-3 * xy[0] && (xy[1] - xz[1]).abs() < 1e-3 * xy[1]);
    assert!(xy[0] < 2e-5, "{xy:?}");
    assert!(xy[1] < 5e-4, "{xy:?}");
    assert!((xy[1] / xy[0] / 25.0 - 1.0).abs() < 0.02, "{xy:?}");
    let plain = order_four_vs_linear::<XyPlainSecondOrderO4, XyPlainSecondOrderO2>(8, 0.1);
    eprintln!(
        "O4 plain element (membrane locking), g = 0.1: relative difference {plain:.3e}, {:.0}× the cubic-axial element's",
        plain / xy[0]
    );
    assert!(
        plain > 10.0 * xy[0],
        "locking makes the plain element stiffer"
    );
}

// ---------------------------------------------------------------------------
// 2. Frequencies
// ---------------------------------------------------------------------------

/// Assembled K and M of a non-moving model, and the names of its unknowns.
struct Matrices {
    /// Global indices of the tip's u and lateral displacement.
    tip: [usize; 2],
    k: BandedMatrix,
    k_factored: BandedMatrix,
    m: BandedMatrix,
    dofs: Vec<Dof>,
}

fn matrices<K: BeamElement>(spec: &ModelSpec) -> Matrices {
    let mut sim = Simulation::of::<K>(spec).unwrap();
    let dofs = unknown_dofs(&mut sim);
    let system = sim.system();
    let tip = [
        system.mesh().tip_unknown(Field::U, 0).unwrap(),
        system.mesh().tip_unknown(K::LATERAL[0], 0).unwrap(),
    ];
    let mut parts = system.new_parts();
    system.assemble(0.0, &mut parts, Assembly::Everything);
    let mut k_factored = parts.stiffness.clone();
    k_factored.factor().expect("a clamped beam is not singular");
    Matrices {
        tip,
        k: parts.stiffness,
        k_factored,
        m: parts.mass,
        dofs,
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

impl Matrices {
    fn n(&self) -> usize {
        self.dofs.len()
    }

    fn m_dot(&self, a: &[f64], b: &[f64]) -> f64 {
        let mut mb = vec![0.0; self.n()];
        self.m.mul_vec(b, &mut mb);
        dot(a, &mb)
    }

    fn rayleigh(&self, x: &[f64]) -> f64 {
        let mut kx = vec![0.0; self.n()];
        self.k.mul_vec(x, &mut kx);
        dot(x, &kx) / self.m_dot(x, x)
    }

    /// Inverse iteration `x ← K⁻¹ M x` restricted to the unknowns `keep`
    /// selects, M-orthogonal to `deflate`: the lowest eigenpair (ω², x) of
    /// that subspace, x M-normalized.
    fn lowest(&self, keep: impl Fn(&Dof) -> bool, deflate: &[Vec<f64>]) -> (f64, Vec<f64>) {
        let n = self.n();
        let mask: Vec<bool> = self.dofs.iter().map(&keep).collect();
        // A start with a component in every mode: a smooth positive shape.
        let mut x: Vec<f64> = (0..n)
            .map(|i| {
                if mask[i] {
                    1.0 + i as f64 / n as f64
                } else {
                    0.0
                }
            })
            .collect();
        let mut lambda = f64::INFINITY;
        for _ in 0..2000 {
            for d in deflate {
                let c = self.m_dot(d, &x);
                x.iter_mut().zip(d).for_each(|(x, d)| *x -= c * d);
            }
            let norm = self.m_dot(&x, &x).sqrt();
            x.iter_mut().for_each(|x| *x /= norm);
            let next = self.rayleigh(&x);
            let converged = (next - lambda).abs() <= 1e-15 * next;
            lambda = next;
            if converged {
                break;
            }
            let mut y = vec![0.0; n];
            self.m.mul_vec(&x, &mut y);
            self.k_factored.solve(&mut y);
            for (i, y) in y.iter_mut().enumerate() {
                if !mask[i] {
                    // Exactly zero already when the blocks are uncoupled.
                    *y = 0.0;
                }
            }
            x = y;
        }
        for d in deflate {
            let c = self.m_dot(d, &x);
            x.iter_mut().zip(d).for_each(|(x, d)| *x -= c * d);
        }
        let norm = self.m_dot(&x, &x).sqrt();
        x.iter_mut().for_each(|x| *x /= norm);
        (self.rayleigh(&x), x)
    }

    /// At order 2 without motion the axial and lateral unknowns are
    /// uncoupled in K and M (FORMULATION.md section 2: N = 2 is the
    /// classical uncoupled beam): every entry between them is exactly zero.
    fn assert_uncoupled(&self) {
        for i in 0..self.n() {
            for j in 0..self.n() {
                if self.k.in_band(i, j) && is_axial(&self.dofs[i]) != is_axial(&self.dofs[j]) {
                    assert_eq!(self.k.get(i, j), 0.0, "K[{i}][{j}]");
                    assert_eq!(self.m.get(i, j), 0.0, "M[{i}][{j}]");
                }
            }
        }
    }
}

/// First two bending and the first axial discrete frequencies (rad/s).
fn discrete_frequencies<K: BeamElement>(elements: usize) -> ([f64; 2], f64) {
    let mats = matrices::<K>(&model::<K>(elements));
    mats.assert_uncoupled();
    let (l1, x1) = mats.lowest(|s| !is_axial(s), &[]);
    let (l2, _) = mats.lowest(|s| !is_axial(s), &[x1]);
    let (la, _) = mats.lowest(is_axial, &[]);
    ([l1.sqrt(), l2.sqrt()], la.sqrt())
}

fn rate(coarse: f64, fine: f64) -> f64 {
    (coarse / fine).log2()
}

/// Convergence of the discrete frequencies under mesh halving. Cubic Hermite
/// bending with consistent mass: the eigenvalue error is O(h^{2(k+1−m)}) with
/// polynomial degree k = 3 and derivative order m = 2, i.e. h⁴ (Strang & Fix,
/// "An Analysis of the Finite Element Method", ch. 6; VALIDATION.md), and
/// the relative error of ω is half that of ω², same rate. Axial (m = 1):
/// linear u (k = 1) gives h², cubic Hermite u (k = 3) h⁶. Consistent mass
/// makes every discrete frequency an upper bound (Rayleigh-Ritz).
///
/// Margins: the observed rates approach the asymptotic ones from below as
/// the mesh is refined; ±0.5 where the mesh resolves the mode (the second
/// bending mode is not resolved by 2 elements, whose 4 lateral unknowns make
/// its 2→4 rate 2.9, so its rates start at 4 elements; the 6th-order axial
/// error of the cubic element is pre-asymptotic at 2 elements, rate 5.4).
#[test]
fn discrete_frequencies_converge_at_the_element_rates() {
    let meshes = [2usize, 4, 8, 16];
    let mut bending_err = [[0.0; 4]; 2];
    let mut axial_plain = [0.0; 4];
    let mut axial_cubic = [0.0; 4];
    for (i, &n) in meshes.iter().enumerate() {
        let (bp, ap) = discrete_frequencies::<XyPlainSecondOrderO2>(n);
        let (bc, ac) = discrete_frequencies::<XyCubicAxialSecondOrderO2>(n);
        let (bz, az) = discrete_frequencies::<XzCubicAxialSecondOrderO2>(n);
        for mode in 0..2 {
            // The lateral field and its matrices are the same for both elements
            // and both planes (equal EI, same Hermite cubics).
            assert!(relative(bc[mode], bp[mode]) < 1e-12);
            assert!(relative(bz[mode], bp[mode]) < 1e-12);
            bending_err[mode][i] = bp[mode] / bending_omega(mode) - 1.0;
        }
        assert!(relative(az, ac) < 1e-12);
        axial_plain[i] = ap / axial_omega(0) - 1.0;
        axial_cubic[i] = ac / axial_omega(0) - 1.0;
        eprintln!(
            "{n:2} elements: bending ω₁ {:.10} ({:+.3e}), ω₂ {:.10} ({:+.3e}); axial plain {:.8} ({:+.3e}), cubic {:.10} ({:+.3e})",
            bp[0],
            bending_err[0][i],
            bp[1],
            bending_err[1][i],
            ap,
            axial_plain[i],
            ac,
            axial_cubic[i]
        );
        // Upper bounds.
        assert!(bending_err[0][i] > 0.0 && bending_err[1][i] > 0.0);
        assert!(axial_plain[i] > 0.0 && axial_cubic[i] > 0.0);
    }
    let mut rates = [[0.0; 3]; 4];
    for i in 0..3 {
        rates[0][i] = rate(bending_err[0][i], bending_err[0][i + 1]);
        rates[1][i] = rate(bending_err[1][i], bending_err[1][i + 1]);
        rates[2][i] = rate(axial_plain[i], axial_plain[i + 1]);
        rates[3][i] = rate(axial_cubic[i], axial_cubic[i + 1]);
        eprintln!(
            "rate {}→{}: bending ω₁ {:.3}, ω₂ {:.3}; axial plain {:.3}, cubic {:.3}",
            meshes[i],
            meshes[i + 1],
            rates[0][i],
            rates[1][i],
            rates[2][i],
            rates[3][i]
        );
    }
    // Bending ω₁: 2→4, 4→8, 8→16.
    assert!(
        rates[0].iter().all(|r| (r - 4.0).abs() < 0.5),
        "{:?}",
        rates[0]
    );
    // Bending ω₂ from 4 elements on.
    assert!(
        rates[1][1..].iter().all(|r| (r - 4.0).abs() < 0.5),
        "{:?}",
        rates[1]
    );
    assert!(rates[1][0] > 2.0, "{:?}", rates[1]);
    // Linear u: h², already asymptotic at 2 elements (2.006): ±0.1.
    assert!(
        rates[2].iter().all(|r| (r - 2.0).abs() < 0.1),
        "{:?}",
        rates[2]
    );
    // Cubic u: h⁶ from 4 elements on, approached from below.
    assert!(
        rates[3][1..].iter().all(|r| (r - 6.0).abs() < 0.5),
        "{:?}",
        rates[3]
    );
    assert!(rates[3][0] > 5.0 && rates[3][0] < rates[3][1] && rates[3][1] < rates[3][2]);
    // The absolute errors VALIDATION.md's users will look for: 4 elements
    // give ω₁ to 3.3e-5 and ω₂ to 1.2e-3.
    assert!(bending_err[0][1] < 4e-5 && bending_err[1][1] < 1.5e-3);
}

// ---------------------------------------------------------------------------
// 2b. Free vibration in time
// ---------------------------------------------------------------------------

/// Runs `spec` from `q0` at rest, delivering every record.
fn free_run<K: BeamElement>(spec: &ModelSpec, q0: &[f64]) -> Vec<Record> {
    let mut sim = Simulation::of::<K>(spec).unwrap();
    sim.set_state(q0, &vec![0.0; q0.len()]).unwrap();
    let (outcome, rows) = run_records(&mut sim, spec.output.every);
    assert_eq!(outcome, Outcome::Completed, "{:?}", K::ELEMENT);
    eprintln!("{:?}", sim.counters());
    rows
}

/// Times where component `c` of the tip changes sign, by linear interpolation.
fn zero_crossings(rows: &[Record], c: usize) -> Vec<f64> {
    rows.windows(2)
        .filter_map(|w| {
            let (a, b) = (w[0].tip[c], w[1].tip[c]);
            ((a < 0.0) != (b < 0.0) && a != b).then(|| w[0].t + (w[1].t - w[0].t) * a / (a - b))
        })
        .collect()
}

/// Angular frequency from the zero crossings (two per period).
fn crossing_frequency(crossings: &[f64]) -> f64 {
    let n = crossings.len();
    assert!(n >= 21, "at least 10 periods: {n} crossings");
    let period = 2.0 * (crossings[n - 1] - crossings[0]) / (n - 1) as f64;
    2.0 * std::f64::consts::PI / period
}

/// The trapezoidal rule (generalized-α with ρ∞ = 1: α_m = α_f = ½, β = ¼,
/// γ = ½) turns an undamped mode of frequency ω by exactly 2·atan(ωh/2) per
/// step (Hughes, "The Finite Element Method", section 9.3: relative period
/// error (ωh)²/12 to leading order).
fn trapezoidal_frequency(omega: f64, h: f64) -> f64 {
    2.0 / h * (omega * h / 2.0).atan()
}

/// Free vibration in the first bending (or axial) discrete mode, 1 cm at
/// the tip, 2000 steps per period, over 10.5 periods, every step recorded.
///
/// The state stays in the mode (linear, uncoupled), so the tip signal is a
/// sampled cosine of frequency 2·atan(ωh/2)/h exactly. Linear interpolation
/// of a zero crossing between samples a and b = h − a away is off by
/// a·b·(b − a)·ω²/6 ≤ 0.016 ω²h³, so over 10 periods the measured frequency
/// is within 0.032(ωh)³/(20π) = 1.6e-11 of it: asserted to 1e-10. Against
/// the discrete eigenfrequency the difference is the period error
/// (ωh)²/12 = 8.2e-7 (< 1e-6); against the analytic value it is that plus
/// the mesh's error.
fn check_free_vibration<K: BeamElement>(elements: usize, axial: bool) {
    let steps_per_period = 2000.0;
    let mats = matrices::<K>(&model::<K>(elements));
    let (lambda, mut shape) = mats.lowest(|s| is_axial(s) == axial, &[]);
    let omega = lambda.sqrt();
    let analytic = if axial {
        axial_omega(0)
    } else {
        bending_omega(0)
    };
    let c = if axial { 0 } else { lateral::<K>() };
    let tip = if axial { mats.tip[0] } else { mats.tip[1] };
    let scale = 0.01 / shape[tip];
    shape.iter_mut().for_each(|x| *x *= scale);
    let period = 2.0 * std::f64::consts::PI / omega;
    let h = period / steps_per_period;
    let mut spec = model::<K>(elements);
    spec.solver.rho_inf = 1.0;
    spec.solver.dt = h;
    spec.solver.t_end = 10.5 * period;
    spec.output.every = h;
    let rows = free_run::<K>(&spec, &shape);
    assert!((rows[0].tip[c] - 0.01).abs() < 1e-15);
    // Nothing but the mode moves: the other field stays at zero.
    let other = if axial { lateral::<K>() } else { 0 };
    assert!(rows.iter().all(|r| r.tip[other] == 0.0));
    let measured = crossing_frequency(&zero_crossings(&rows, c));
    let expected = trapezoidal_frequency(omega, h);
    let period_error = (omega * h).powi(2) / 12.0;
    eprintln!(
        "free vibration {:?} {:?} {}, {elements} el: ω measured {measured:.12}, discrete {omega:.12}, trapezoidal {expected:.12}; measured/discrete − 1 = {:+.3e} ((ωh)²/12 = {period_error:.3e}), measured/trapezoidal − 1 = {:+.3e}, measured/analytic − 1 = {:+.3e}, discrete/analytic − 1 = {:+.3e}",
        K::FIELDS,
        K::ELEMENT,
        if axial { "axial" } else { "bending" },
        measured / omega - 1.0,
        measured / expected - 1.0,
        measured / analytic - 1.0,
        omega / analytic - 1.0,
    );
    assert!(relative(measured, expected) < 1e-10);
    assert!(relative(measured, omega) < 1e-6);
    assert!((measured / omega - 1.0 + period_error).abs() < 1e-2 * period_error);
    assert!(
        (measured / analytic - 1.0).abs() <= (omega / analytic - 1.0).abs() + period_error + 1e-10
    );
}

#[test]
fn free_vibration_frequency_matches_the_discrete_mode() {
    check_free_vibration::<XyPlainSecondOrderO2>(4, false);
    check_free_vibration::<XzCubicAxialSecondOrderO2>(4, false);
    check_free_vibration::<XyPlainSecondOrderO2>(8, true);
    check_free_vibration::<XzCubicAxialSecondOrderO2>(8, true);
}

// ---------------------------------------------------------------------------
// 3. Energy
// ---------------------------------------------------------------------------

/// The static shape under lateral gravity `g` with a 1 kg tip mass: a mixed
/// initial shape (the tip-load and the uniform-load shapes together contain
/// every bending mode), and its tip deflection.
fn static_shape<K: BeamElement>(elements: usize, g: f64) -> (Vec<f64>, f64) {
    let mut spec = model::<K>(elements);
    spec.tip_mass = 1.0;
    spec.motion.gravity = lateral_gravity::<K>(g);
    spec.solver.newton_tolerance = 1e-12;
    let mut sim = Simulation::of::<K>(&spec).unwrap();
    sim.initialize(InitialState::Static).unwrap();
    let tip = sim.record().tip[lateral::<K>()];
    (sim.state().q.clone(), tip)
}

/// Relative deviation `(E − E₀)/E₀` of the total energy (kinetic + strain)
/// at every record of a free vibration from `q0` at rest, 1 kg tip mass, no
/// gravity, no motion, no damping; step T₁/`steps_per_period` (T₁ the first
/// discrete period of the linear model, 1.91 s), over `periods` periods, a
/// record every 1000 steps, Newton tolerance 1e-12. `Err` with the outcome
/// if the run stops early.
fn try_energy_history<K: BeamElement>(
    elements: usize,
    q0: &[f64],
    rho_inf: f64,
    periods: f64,
    steps_per_period: f64,
) -> Result<(Vec<f64>, flexbeam::solve::Counters), Outcome> {
    try_energy_history_every::<K>(elements, q0, rho_inf, periods, steps_per_period, 1000.0)
}

/// [`try_energy_history`] with a record every `every` steps.
fn try_energy_history_every<K: BeamElement>(
    elements: usize,
    q0: &[f64],
    rho_inf: f64,
    periods: f64,
    steps_per_period: f64,
    every: f64,
) -> Result<(Vec<f64>, flexbeam::solve::Counters), Outcome> {
    let solver = |s: &mut SolverSpec| s.rho_inf = rho_inf;
    try_energy_history_with::<K>(elements, q0, periods, steps_per_period, every, &solver)
}

/// [`try_energy_history_every`] with the solver settings made by
/// `configure` (from the defaults; the step, end time and Newton tolerance
/// are set after it).
fn try_energy_history_with<K: BeamElement>(
    elements: usize,
    q0: &[f64],
    periods: f64,
    steps_per_period: f64,
    every: f64,
    configure: &dyn Fn(&mut SolverSpec),
) -> Result<(Vec<f64>, flexbeam::solve::Counters), Outcome> {
    match energy_run::<K>(elements, q0, periods, steps_per_period, every, configure) {
        (Outcome::Completed, dev, counters) => Ok((dev, counters)),
        (outcome, _, _) => Err(outcome),
    }
}

/// The run of [`try_energy_history_with`], whatever its outcome, with the
/// energy deviation of every record it made.
fn energy_run<K: BeamElement>(
    elements: usize,
    q0: &[f64],
    periods: f64,
    steps_per_period: f64,
    every: f64,
    configure: &dyn Fn(&mut SolverSpec),
) -> (Outcome, Vec<f64>, flexbeam::solve::Counters) {
    let mut spec = model::<K>(elements);
    spec.tip_mass = 1.0;
    let mats = matrices::<K>(&spec);
    let (lambda, _) = mats.lowest(|s| !is_axial(s), &[]);
    let period = 2.0 * std::f64::consts::PI / lambda.sqrt();
    let h = period / steps_per_period;
    configure(&mut spec.solver);
    spec.solver.dt = h;
    spec.solver.t_end = periods * period;
    // An exact multiple of the step, so no step is cut short by an output time.
    spec.output.every = every * h;
    spec.solver.newton_tolerance = 1e-12;
    let mut sim = Simulation::of::<K>(&spec).unwrap();
    sim.set_state(q0, &vec![0.0; q0.len()]).unwrap();
    let (outcome, rows) = run_records(&mut sim, spec.output.every);
    let energy: Vec<f64> = rows
        .iter()
        .map(|r| r.kinetic_energy + r.strain_energy)
        .collect();
    let e0 = energy[0];
    assert!(e0 > 0.0);
    (
        outcome,
        energy.iter().map(|e| e / e0 - 1.0).collect(),
        sim.counters(),
    )
}

/// [`try_energy_history`] at T₁/20, which must complete.
fn energy_history<K: BeamElement>(
    elements: usize,
    q0: &[f64],
    rho_inf: f64,
    periods: f64,
) -> (Vec<f64>, flexbeam::solve::Counters) {
    try_energy_history::<K>(elements, q0, rho_inf, periods, 20.0)
        .unwrap_or_else(|outcome| panic!("{outcome:?}"))
}

/// Order 2, trapezoidal rule: for `M q̈ + K q = 0` Newmark's average
/// acceleration (β = ¼, γ = ½) conserves `½ q̇ᵀMq̇ + ½ qᵀKq` exactly at every
/// step, at any step size (Hughes, "The Finite Element Method", section 9.3,
/// energy method; Krenk 2006, "Energy conservation in Newmark based time
/// integration algorithms", CMAME 195). Over 2·10⁵ steps only round-off
/// remains: measured, a steady loss of 1.1e-11 in all (5.6e-17, a quarter of
/// an ulp, per step); 1e-10 allows 5e-16 (two ulps) per step.
#[test]
fn energy_is_conserved_by_the_trapezoidal_rule_at_order_two() {
    let elements = 4;
    let (q0, tip) = static_shape::<XyPlainSecondOrderO2>(elements, G);
    let (dev, counters) = energy_history::<XyPlainSecondOrderO2>(elements, &q0, 1.0, 1e4);
    eprintln!(
        "O2, tip {tip:+.3} m, ρ∞ = 1: max |ΔE/E₀| over 10⁴ periods {:.3e} ({} records, {:?})",
        max_abs(&dev),
        dev.len(),
        counters
    );
    eprintln!("{}", sampled(&dev));
    assert!(max_abs(&dev) < 1e-10);
}

fn sampled(dev: &[f64]) -> String {
    let n = dev.len();
    (0..=10)
        .map(|k| format!("{:+.2e}", dev[(k * (n - 1)) / 10]))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Max |ΔE/E₀| over the first and the second half of the records.
fn halves(dev: &[f64]) -> (f64, f64) {
    let half = dev.len() / 2;
    (max_abs(&dev[..half]), max_abs(&dev[half..]))
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|x| x * x).sum::<f64>() / x.len() as f64).sqrt()
}

/// Order 4 (XyCubicAxialSecondOrderO4, 4 elements), small amplitude: free vibration
/// from the static shape under g/100 (tip 1.3e-3 L), ρ∞ = 1, T₁/20, 10⁴
/// periods, and under g/1000 (1.3e-4 L) over 2000 periods.
///
/// The trapezoidal rule does not conserve the energy of a nonlinear system
/// (Simo & Tarnow 1992, ZAMP 43). It is symmetric and conjugate to the
/// symplectic midpoint rule (Hairer, Lubich & Wanner, "Geometric Numerical
/// Integration", VI.8), so by backward error analysis (ibid., IX) its energy
/// error is O(h²) and stays bounded, without drift, over long times, for
/// steps that resolve the motion (the stiff axial modes here, ωh ≈ 60, are
/// not resolved, which the theory does not cover). Asserted as: the largest error over the second half
/// is not 1.5× that over the first (a linear drift gives 2, a random walk
/// √2, a bounded error ≈ 1). The error comes from the non-quadratic part of
/// the strain energy, whose share grows as the amplitude squared: ×100
/// between the two, asserted on the RMS of the records within [50, 200]
/// (an oscillating error sampled every 50 periods).
#[test]
fn energy_at_order_four_small_amplitude_stays_bounded() {
    let elements = 4;
    let mut level = Vec::new();
    for (g, periods) in [(G / 1000.0, 2000.0), (G / 100.0, 1e4)] {
        let (q0, tip) = static_shape::<XyCubicAxialSecondOrderO4>(elements, g);
        let (dev, counters) =
            energy_history::<XyCubicAxialSecondOrderO4>(elements, &q0, 1.0, periods);
        let (first, second) = halves(&dev);
        eprintln!(
            "O4, tip {tip:+.4e} m ({:.2e} L), ρ∞ = 1, T₁/20, {periods} periods: max |ΔE/E₀| first half {first:.3e}, second half {second:.3e}, RMS {:.3e} ({} Newton iterations in {} steps)\n  {}",
            tip.abs() / L,
            rms(&dev),
            counters.newton_iterations,
            counters.steps,
            sampled(&dev)
        );
        assert!(second <= 1.5 * first, "{first:e} {second:e}");
        level.push(rms(&dev));
    }
    let ratio = level[1] / level[0];
    eprintln!("ratio of the RMS errors for 10× the amplitude: {ratio:.1}");
    assert!((50.0..=200.0).contains(&ratio), "{level:?}");
}

/// The large-amplitude shape: static under g with a 1 kg tip mass at order
/// 4, tip deflection 0.123 L.
fn large_shape() -> Vec<f64> {
    let (q0, tip) = static_shape::<XyCubicAxialSecondOrderO4>(4, G);
    assert!((0.1..0.2).contains(&(tip.abs() / L)), "{tip}");
    q0
}

/// Order 4, large amplitude (tip 0.123 L), ρ∞ = 1, over 100 periods at
/// T₁/320 and T₁/640 (T₁/20 fails, see
/// `large_amplitude_release_under_the_trapezoidal_rule_fails_naming_the_remedies`
/// below; the energy-conserving integrator runs it,
/// `large_amplitude_release_at_twenty_steps_per_period`). Bounded as
/// above, and second order: halving the step divides the error by 4
/// (asserted within [3, 5.3]; measured 3.84 over 10⁴ periods).
#[test]
fn energy_at_order_four_large_amplitude_stays_bounded() {
    let q0 = large_shape();
    let mut level = Vec::new();
    for steps_per_period in [320.0, 640.0] {
        let (dev, counters) =
            try_energy_history::<XyCubicAxialSecondOrderO4>(4, &q0, 1.0, 100.0, steps_per_period)
                .unwrap();
        let (first, second) = halves(&dev);
        eprintln!(
            "O4, tip 0.123 L, ρ∞ = 1, T₁/{steps_per_period}, 100 periods: max |ΔE/E₀| first half {first:.3e}, second half {second:.3e} ({} Newton iterations in {} steps)",
            counters.newton_iterations, counters.steps
        );
        assert!(second <= 1.5 * first, "{first:e} {second:e}");
        level.push(first.max(second));
    }
    let ratio = level[0] / level[1];
    eprintln!("ratio of the errors for half the step: {ratio:.2}");
    assert!((3.0..=5.3).contains(&ratio), "{level:?}");
}

/// The same over 10⁴ periods (3.2e6 steps, about a minute). Measured:
/// max |ΔE/E₀| 4.29e-6 over the first half, 4.26e-6 over the second at
/// T₁/320; at T₁/640 (two minutes) 1.1e-6 and 1.1e-6.
#[test]
#[ignore = "a minute; the 100-period version runs by default"]
fn energy_at_order_four_large_amplitude_over_ten_thousand_periods() {
    let q0 = large_shape();
    let (dev, _) =
        try_energy_history::<XyCubicAxialSecondOrderO4>(4, &q0, 1.0, 1e4, 320.0).unwrap();
    let (first, second) = halves(&dev);
    eprintln!(
        "T₁/320, 10⁴ periods: first half {first:.3e}, second half {second:.3e}\n  {}",
        sampled(&dev)
    );
    assert!(second <= 1.5 * first);
}

/// Released from the static shape at 0.123 L with steps of T₁/20 (0.096 s),
/// ρ∞ = 1, generalized-α fails. From the predictor q̈₁ = q̈₀ (the lateral
/// unknowns move, the axial ones do not, although the foreshortening must
/// change with the deflection, and EA is 2e5 × EI/L² here) the
/// exact-tangent Newton iteration oscillates on some steps (residual norms
/// 6.4e5, 8.4e3, 1.8e5, 2.6e3, 3.5e4 N after 1..5 corrections on the
/// first). The backtracking on the residual norm in
/// `GeneralizedAlpha::step` carried the run to t = 8.7 s; the stepper's
/// retry of a failed fixed step in 2, 4, … 64 substeps carries it to
/// t = 17.1 s (40 steps retried), where even 64 substeps fail. The limit
/// left is not Newton's but the scheme's: at ρ∞ = 1 and T₁/20 the energy of
/// this nonlinear beam grows, by 9 % within the first 4.4 periods (no step
/// retried yet) and to 160 × E₀ by 17 s (the trapezoidal rule's energy
/// instability in nonlinear elastodynamics, Simo & Tarnow, ZAMP 43 (1992)
/// 757-792), so no smaller Newton step can save it. Measured with the same
/// retries: T₁/40 at ρ∞ = 1 stops at 24 s, T₁/80 at ρ∞ = 1 runs the 100
/// periods (max |ΔE/E₀| 6.7e-5), T₁/40 at ρ∞ = 0.9 too (3.6e-3).
///
/// Asserted: the run stops before the 100 periods, its energy has grown by
/// more than 5 % before it stops, and the failure names the remedies (a
/// smaller step, `solver.rho_inf = 0.9`, the energy-conserving integrator,
/// which completes the run:
/// `large_amplitude_release_at_twenty_steps_per_period`). A second of run
/// time.
#[test]
fn large_amplitude_release_under_the_trapezoidal_rule_fails_naming_the_remedies() {
    let q0 = large_shape();
    let trapezoidal = |s: &mut SolverSpec| s.rho_inf = 1.0;
    let (outcome, dev, counters) =
        energy_run::<XyCubicAxialSecondOrderO4>(4, &q0, 100.0, 20.0, 1.0, &trapezoidal);
    let largest = dev.iter().fold(f64::MIN, |m, d| m.max(*d));
    eprintln!(
        "ρ∞ = 1, T₁/20: {outcome:?}; largest ΔE/E₀ {largest:.3e} over {} records ({counters:?})",
        dev.len()
    );
    let Outcome::Failed { time, failure } = outcome else {
        panic!("the trapezoidal rule completed the release: {outcome:?}");
    };
    let reason = failure.to_string();
    assert!(time < 100.0 * 1.91, "{time}");
    assert!(largest > 0.05, "{largest}");
    for remedy in [
        "solver.dt = ",
        "solver.rho_inf = 0.9",
        "solver.integrator = \"energy-conserving\"",
    ] {
        assert!(reason.contains(remedy), "{remedy} not in: {reason}");
    }
}

/// The same release (tip 0.123 L, T₁/20, 100 periods, 1 kg tip mass, no
/// damping, no load) with the energy-conserving midpoint scheme
/// (`solver.integrator = "energy-conserving"`): the strain forces averaged
/// along each step by the three-point Gauss rule, which is exact for the
/// order-4 energy (a polynomial of degree 4 in q), conserve kinetic plus
/// strain energy exactly up to the Newton tolerance (Gonzalez 1996, J.
/// Nonlinear Sci. 6, 449-467; Simo & Tarnow 1992). Asserted: the 2000
/// steps complete, and |ΔE/E₀| at every step stays below 1e-11 (Newton
/// tolerance 1e-12 on the weighted correction; measured 1.0e-12 with full
/// Newton and with the reused iteration matrix), where the trapezoidal rule
/// grows by 9 % in 4.4 periods and generalized-α at T₁/320 keeps 4e-6.
/// Newton from the constant-acceleration predictor meets the same
/// axial-lateral coupling as generalized-α's: some steps fail whole and
/// complete in substeps (measured 439 of the 2000, in 2 substeps but a
/// few), which the energy of every step, the substeps' included, keeps
/// too; asserted that some are, so the retry path is exercised. A few
/// seconds of run time.
#[test]
fn large_amplitude_release_at_twenty_steps_per_period() {
    let q0 = large_shape();
    for policy in [JacobianPolicy::EveryIteration, JacobianPolicy::Reuse] {
        let midpoint = |s: &mut SolverSpec| {
            s.integrator = IntegratorKind::EnergyConserving;
            s.jacobian = policy;
        };
        let (dev, counters) = try_energy_history_with::<XyCubicAxialSecondOrderO4>(
            4, &q0, 100.0, 20.0, 1.0, &midpoint,
        )
        .unwrap_or_else(|outcome| panic!("{policy:?}: {outcome:?}"));
        let worst = max_abs(&dev);
        eprintln!(
            "energy-conserving, {policy:?}, T₁/20, 100 periods: max |ΔE/E₀| {worst:.3e} over {} records ({counters:?})\n  {}",
            dev.len(),
            sampled(&dev)
        );
        assert_eq!(counters.steps, 2000);
        assert_eq!(dev.len(), 2001);
        assert!(counters.retried_steps > 0, "{counters:?}");
        assert!(worst < 1e-11, "{policy:?}: {worst:e}");
    }
}

/// The failing steps of the release at T₁/20 with ρ∞ = 0.9 are retried in
/// substeps and the run returns to T₁/20: over 8 periods one step is
/// retried where it failed whole before, the run completes with every one
/// of its 160 steps, and the energy at every step, which the undamped beam
/// conserves, stays within 2 % of E₀ (the dissipation of ρ∞ = 0.9 at
/// T₁/20 and the non-quadratic share; measured 9.6e-3 with 2 steps
/// retried in 2 substeps each).
#[test]
fn large_amplitude_release_retries_failed_steps_in_substeps() {
    let q0 = large_shape();
    let (dev, counters) =
        try_energy_history_every::<XyCubicAxialSecondOrderO4>(4, &q0, 0.9, 8.0, 20.0, 1.0)
            .unwrap_or_else(|outcome| panic!("{outcome:?}"));
    let worst = dev.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    eprintln!(
        "ρ∞ = 0.9, T₁/20, 8 periods: {} steps, {} retried ({} substeps), max |ΔE/E₀| {worst:.3e}",
        counters.steps, counters.retried_steps, counters.substeps
    );
    assert_eq!(counters.steps, 160);
    assert!(counters.retried_steps >= 1);
    assert!(worst < 0.02, "{worst}");
}

/// Energy `½q̇² + ½ω²q²` of one undamped mode `q̈ + ω²q = 0` under
/// generalized-α in the form of Arnold & Brüls (2007), the runtime's
/// documented scheme (integrate.rs), with Chung & Hulbert's (1993)
/// coefficients for ρ∞, from q = 1 at rest, every `every` steps.
fn alpha_mode_energy(omega: f64, h: f64, rho_inf: f64, steps: usize, every: usize) -> Vec<f64> {
    let alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
    let alpha_f = rho_inf / (rho_inf + 1.0);
    let gamma = 0.5 - alpha_m + alpha_f;
    let beta = 0.25 * (1.0 - alpha_m + alpha_f).powi(2);
    let w2 = omega * omega;
    let (mut q, mut v, mut acc, mut a) = (1.0, 0.0, -w2, -w2);
    let energy = |q: f64, v: f64| 0.5 * v * v + 0.5 * w2 * q * q;
    let e0 = energy(q, v);
    let mut out = vec![1.0];
    let ratio = (1.0 - alpha_f) / (1.0 - alpha_m);
    for n in 1..=steps {
        // a₁ = a₀' + ratio·x, q₁ = q̂ + h²β a₁, x + ω² q₁ = 0.
        let a_part = (alpha_f * acc - alpha_m * a) / (1.0 - alpha_m);
        let q_hat = q + h * v + h * h * (0.5 - beta) * a;
        let x = -w2 * (q_hat + h * h * beta * a_part) / (1.0 + w2 * h * h * beta * ratio);
        let a_next = a_part + ratio * x;
        q = q_hat + h * h * beta * a_next;
        v += h * ((1.0 - gamma) * a + gamma * a_next);
        acc = x;
        a = a_next;
        if n % every == 0 {
            out.push(energy(q, v) / e0);
        }
    }
    out
}

/// Generalized-α with ρ∞ = 0.9 (Chung & Hulbert 1993) dissipates: for a
/// linear system every mode's spectral radius is below 1 (down to 0.9 per
/// step for ωh → ∞), so the energy of the mixed initial shape decreases.
/// The scheme is linear and acts mode by mode, so the energy is the sum of
/// the modal energies, each following the scalar recursion above: after the
/// first record (1000 steps) only modes 1 and 2 are left (modes ≥ 3 have
/// ωh ≥ 5 and lose ≥ 5 % per step), and the record must equal
/// `share₁ e₁(t) + share₂ e₂(t)`, shares from the M-orthogonal projection
/// of the initial shape, to round-off and what is left of the higher modes
/// (bounded by their share times mode 3's decay).
#[test]
fn energy_decreases_with_numerical_dissipation() {
    let elements = 4;
    let rho_inf = 0.9;
    let (q0, _) = static_shape::<XyPlainSecondOrderO2>(elements, G);
    let (dev, _) = energy_history::<XyPlainSecondOrderO2>(elements, &q0, rho_inf, 1e4);
    eprintln!("O2, ρ∞ = 0.9: ΔE/E₀ {}", sampled(&dev));
    // Strictly decreasing from record to record (every 50 periods).
    let rises: Vec<f64> = dev.windows(2).map(|w| w[1] - w[0]).collect();
    let largest = rises.iter().fold(f64::MIN, |m, r| m.max(*r));
    eprintln!("largest change between records {largest:.3e}");
    assert!(largest < 0.0);
    // The modal prediction, with the model of energy_history (1 kg tip mass).
    let mut spec = model::<XyPlainSecondOrderO2>(elements);
    spec.tip_mass = 1.0;
    let mats = matrices::<XyPlainSecondOrderO2>(&spec);
    let (l1, x1) = mats.lowest(|s| !is_axial(s), &[]);
    let (l2, x2) = mats.lowest(|s| !is_axial(s), std::slice::from_ref(&x1));
    let (l3, _) = mats.lowest(|s| !is_axial(s), &[x1.clone(), x2.clone()]);
    let e0 = 0.5 * mats.rayleigh(&q0) * mats.m_dot(&q0, &q0);
    let share = |l: f64, x: &[f64]| 0.5 * l * mats.m_dot(x, &q0).powi(2) / e0;
    let (s1, s2) = (share(l1, &x1), share(l2, &x2));
    let rest = 1.0 - s1 - s2;
    let h = 2.0 * std::f64::consts::PI / l1.sqrt() / 20.0;
    let steps = 200_000;
    let e: Vec<Vec<f64>> = [l1, l2, l3]
        .iter()
        .map(|l| alpha_mode_energy(l.sqrt(), h, rho_inf, steps, 1000))
        .collect();
    assert_eq!(e[0].len(), dev.len());
    let mut worst: f64 = 0.0;
    for k in 1..dev.len() {
        let diff = 1.0 + dev[k] - s1 * e[0][k] - s2 * e[1][k];
        // Modes ≥ 3 hold `rest` at t = 0 and decay at least as fast as
        // mode 3 (the spectral radius falls with ωh; factor 2 for the
        // transient growth of the non-normal step map); round-off as at
        // ρ∞ = 1 (1.1e-11 measured): 1e-10.
        assert!(
            diff.abs() <= 2.0 * rest * e[2][k] + 1e-10,
            "record {k}: {diff:e}"
        );
        if e[2][k] * rest < 1e-13 {
            worst = worst.max(diff.abs());
        }
    }
    eprintln!(
        "mode shares {s1:.6} {s2:.3e}, rest {rest:.3e}; after 10⁴ periods mode 1 keeps {:.6} of its energy, mode 2 {:.1e}; mode 3 after 1000 steps {:.1e}; |E/E₀ − prediction| ≤ {worst:.3e} once modes ≥ 3 are gone",
        e[0][dev.len() - 1],
        e[1][dev.len() - 1],
        e[2][1],
    );
    assert!(worst < 1e-10);
}

// ---------------------------------------------------------------------------
// 4. The energy-conserving midpoint scheme
// ---------------------------------------------------------------------------

/// The phase advance θ per sample of the samples `x` of one undamped mode,
/// `x_n = A cos(nθ + φ)`, for which `x_{n+1} + x_{n−1} = 2 cos θ · x_n`
/// holds exactly: cos θ by least squares over the samples.
fn phase_per_sample(x: &[f64]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for n in 1..x.len() - 1 {
        num += x[n] * (x[n + 1] + x[n - 1]);
        den += 2.0 * x[n] * x[n];
    }
    (num / den).acos()
}

/// The linear cantilever (XyPlainSecondOrderO2, 16 elements, no tip mass)
/// released in its first discrete bending mode (1 cm at the tip), one
/// period with the energy-conserving integrator at T₁/20, /40, /80, /160,
/// every step recorded. For a linear model the scheme is the trapezoidal
/// rule: the mode turns by exactly θ = 2·atan(ωh/2) per step (Hughes, "The
/// Finite Element Method", section 9.3), asserted to 1e-9. The period of
/// the samples, 2πh/θ, against the Euler-Bernoulli period 2π/ω₁,
/// ω₁ = 1.875104² √(EI/(ρA L⁴)) (VALIDATION.md), converges at second order:
/// its relative error is (ω₁h)²/12 to leading order (the 16 elements' own
/// error is 7e-8), asserted within 2 % of it (the next term is −0.6 % at
/// T₁/20), and halving the step divides it by 4 (asserted within [3.9, 4.1];
/// 3.98 between T₁/20 and T₁/40, closer to 4 below).
#[test]
fn energy_conserving_first_period_converges_at_second_order() {
    type K = XyPlainSecondOrderO2;
    let elements = 16;
    let mats = matrices::<K>(&model::<K>(elements));
    let (lambda, mut shape) = mats.lowest(|s| !is_axial(s), &[]);
    let omega = lambda.sqrt();
    let analytic = bending_omega(0);
    let scale = 0.01 / shape[mats.tip[1]];
    shape.iter_mut().for_each(|x| *x *= scale);
    let period = 2.0 * std::f64::consts::PI / omega;
    let mut errors = Vec::new();
    for steps in [20.0, 40.0, 80.0, 160.0] {
        let h = period / steps;
        let mut spec = model::<K>(elements);
        spec.solver.integrator = IntegratorKind::EnergyConserving;
        spec.solver.dt = h;
        spec.solver.t_end = steps * h;
        spec.output.every = h;
        let rows = free_run::<K>(&spec, &shape);
        assert_eq!(rows.len(), steps as usize + 1);
        let tip: Vec<f64> = rows.iter().map(|r| r.tip[lateral::<K>()]).collect();
        let theta = phase_per_sample(&tip);
        let trapezoidal = 2.0 * (omega * h / 2.0).atan();
        // (2πh/θ) / (2π/ω₁) − 1.
        let error = h * analytic / theta - 1.0;
        let leading = (analytic * h).powi(2) / 12.0;
        eprintln!(
            "energy-conserving, T₁/{steps}: θ/θ_trapezoidal − 1 = {:+.3e}, period/period_EB − 1 = {error:.6e}, (ω₁h)²/12 = {leading:.6e}",
            theta / trapezoidal - 1.0
        );
        assert!(relative(theta, trapezoidal) < 1e-9, "{theta} {trapezoidal}");
        assert!(relative(error, leading) < 0.02, "{error:e} vs {leading:e}");
        errors.push(error);
    }
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        eprintln!("ratio for half the step: {ratio:.4}");
        assert!((3.9..=4.1).contains(&ratio), "{errors:?}");
    }
}

/// The state reached by `spec` from `(q, q̇)` at its t_end.
fn end_state<K: BeamElement>(spec: &ModelSpec, q: &[f64], q_dot: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut sim = Simulation::of::<K>(spec).unwrap();
    sim.set_state(q, q_dot).unwrap();
    let (outcome, _) = run_records(&mut sim, spec.solver.t_end);
    assert_eq!(outcome, Outcome::Completed);
    (sim.state().q.clone(), sim.state().q_dot.clone())
}

/// The energy-conserving midpoint scheme is symmetric: its step from
/// `(q₁, −v₁)` is `(q₀, −v₀)` (the averaged strain force of the segment is
/// the same both ways; McLachlan, Quispel & Robidoux 1999, Phil. Trans. R.
/// Soc. A 357, section 3). Released at 0.123 L (order 4, 4 elements, 1 kg
/// tip mass) for 2 periods at T₁/20, then run again from the end state with
/// the velocities reversed: the beam returns to its initial shape at rest,
/// to the Newton tolerance (1e-12 on the weighted correction) times the
/// growth of the errors over the 80 steps: measured 1.6e-14 of the largest
/// unknown for q and 1.8e-12 of the largest rate for q̇, asserted below
/// 1e-10. Generalized-α at ρ∞ = 0.9, dissipative and so not symmetric,
/// misses by more than 1e-2 in q̇ (measured 7.4e-4 in q, 7.7e-2 in q̇).
#[test]
fn energy_conserving_steps_are_time_reversible() {
    type K = XyCubicAxialSecondOrderO4;
    let q0 = large_shape();
    let mut spec = model::<K>(4);
    spec.tip_mass = 1.0;
    let mats = matrices::<K>(&spec);
    let (lambda, _) = mats.lowest(|s| !is_axial(s), &[]);
    let h = 2.0 * std::f64::consts::PI / lambda.sqrt() / 20.0;
    spec.solver.dt = h;
    spec.solver.t_end = 40.0 * h;
    spec.solver.newton_tolerance = 1e-12;
    let round_trip = |spec: &ModelSpec| {
        let (q1, v1) = end_state::<K>(spec, &q0, &vec![0.0; q0.len()]);
        let back: Vec<f64> = v1.iter().map(|v| -v).collect();
        let (q2, v2) = end_state::<K>(spec, &q1, &back);
        let dq: Vec<f64> = q2.iter().zip(&q0).map(|(a, b)| a - b).collect();
        (max_abs(&dq) / max_abs(&q0), max_abs(&v2) / max_abs(&v1))
    };
    spec.solver.integrator = IntegratorKind::EnergyConserving;
    let (dq, dv) = round_trip(&spec);
    spec.solver.integrator = IntegratorKind::GeneralizedAlpha;
    spec.solver.rho_inf = 0.9;
    let (dq_alpha, dv_alpha) = round_trip(&spec);
    eprintln!(
        "forward and back, 2 × 40 steps: energy-conserving |Δq|/|q₀| {dq:.3e}, |q̇|/|q̇₁| {dv:.3e}; generalized-α ρ∞ = 0.9 {dq_alpha:.3e}, {dv_alpha:.3e}"
    );
    assert!(dq < 1e-10 && dv < 1e-10, "{dq:e} {dv:e}");
    assert!(dv_alpha > 1e-2, "{dv_alpha:e}");
}
