//! Run-time Gauss-quadrature evaluation of the planar element residual and its
//! exact tangents (FORMULATION.md sections 2-4 and 6).
//!
//! This is the independent cross-check of the generated kernels and their
//! benchmark baseline, a test oracle: the product never evaluates it, and it
//! must not be used to simulate except as the inertia of the tests' exact
//! kinematics reference model (`crate::oracle::exact_variants`), which is
//! exact in every model. Nothing here comes from the generator: the
//! strain energy, the kinematics of the moving, length-variable element and
//! the generalized inertia and gravity forces are written out by hand from
//! the formulation and evaluated numerically at Gauss points. The tangents are the
//! exact derivatives (chain rule through the strain measures at each point, and
//! the kinematic coefficients of `p`, `ṗ`, `p̈`, which are affine in the state),
//! never finite differences.
//!
//! Conventions (the element contract of `flexbeam_kernel::interface`):
//! element on `[x_a, x_a + l]`, `ξ = (x − x_a)/l`, unknowns node-major,
//! matrices row-major `ndof × ndof`, everything *adds* into its outputs, and
//! `r = ∂V/∂q − Q`.
//!
//! Every call is allocation-free (fixed arrays of at most 8 unknowns).

use flexbeam_generated::{ElementInputs, ElementKind, Fields, Kinematics, Motion, PointInputs};

/// Largest number of element unknowns (cubic-axial element).
const MAX_NDOF: usize = 8;

/// A quadrature rule on `[0, 1]`: `(ξ_k, w_k)` with `Σ w_k = 1`.
type Rule = [(f64, f64)];

/// 5-point Gauss-Legendre rule on `[0, 1]`, exact for polynomials of degree
/// ≤ 9 in ξ.
///
/// Why 5 points suffice: every integrand is a polynomial in ξ of degree ≤ 8.
/// - Strain: for the cubic-axial element `u'`, `v'` are quadratic and `u''`,
///   `v''` linear in ξ (plain element: `u'` constant, `u'' = 0`). So
///   `ε = u' + ½v'²` has degree 4 and `κ = v'' − u'v'' − u''v'` degree 3, and
///   `e = ½EA ε² + ½EI κ²` degree ≤ 8 (N = 3 and N = 2 keep a subset of its
///   monomials). Each q-derivative of e replaces one measure factor, linear in
///   q, by its ξ-coefficient of the same degree, so the residual and tangent
///   integrands have degree ≤ 8 too.
/// - Inertia: shape functions are cubic; `ξ_t = −(ẋ_a + ξ l̇)/l` and `ξ_tt` are
///   linear in ξ, so every coefficient of `p`, `ṗ`, `p̈` (e.g. `N_ξξ ξ_t²`,
///   `N_ξl ξ_t l̇`, `V² N_ξξ / l²`, and `x = x_a + ξ l`) has degree ≤ 3, and
///   `N_i · a` has degree ≤ 6.
///
/// The test `five_points_equal_eight_points` confirms it numerically against
/// the 8-point rule (exact to degree 15).
const GAUSS_5: [(f64, f64); 5] = [
    (0.046910077030668004, 0.11846344252809454),
    (0.23076534494715845, 0.23931433524968324),
    (0.5, 0.28444444444444444),
    (0.7692346550528415, 0.23931433524968324),
    (0.953089922969332, 0.11846344252809454),
];

/// 8-point Gauss-Legendre rule on `[0, 1]`, exact to degree 15: the rule
/// of the small-strain energy, whose densities reach degree 10 in ξ
/// (`(u'² + v'²)² v''²` with quadratic slopes and linear curvatures).
const GAUSS_8: [(f64, f64); 8] = [
    (0.019855071751231884, 0.05061426814518813),
    (0.10166676129318664, 0.11119051722668724),
    (0.2372337950418355, 0.15685332293894363),
    (0.4082826787521751, 0.181341891689181),
    (0.591717321247825, 0.181341891689181),
    (0.7627662049581645, 0.15685332293894363),
    (0.8983332387068134, 0.11119051722668724),
    (0.9801449282487681, 0.05061426814518813),
];

/// Basis polynomials in ξ (FORMULATION.md section 3).
#[derive(Clone, Copy, Debug)]
enum Basis {
    /// `1 − ξ`.
    LinA,
    /// `ξ`.
    LinB,
    /// `H1 = 1 − 3ξ² + 2ξ³`.
    H1,
    /// `H2 = ξ − 2ξ² + ξ³` (multiplied by l).
    H2,
    /// `H3 = 3ξ² − 2ξ³`.
    H3,
    /// `H4 = −ξ² + ξ³` (multiplied by l).
    H4,
}

/// `[φ, dφ/dξ, d²φ/dξ²]` of a basis polynomial at ξ.
#[inline]
fn basis(b: Basis, xi: f64) -> [f64; 3] {
    let x2 = xi * xi;
    let x3 = x2 * xi;
    match b {
        Basis::LinA => [1.0 - xi, -1.0, 0.0],
        Basis::LinB => [xi, 1.0, 0.0],
        Basis::H1 => [
            1.0 - 3.0 * x2 + 2.0 * x3,
            6.0 * x2 - 6.0 * xi,
            12.0 * xi - 6.0,
        ],
        Basis::H2 => [
            xi - 2.0 * x2 + x3,
            1.0 - 4.0 * xi + 3.0 * x2,
            6.0 * xi - 4.0,
        ],
        Basis::H3 => [3.0 * x2 - 2.0 * x3, 6.0 * xi - 6.0 * x2, 6.0 - 12.0 * xi],
        Basis::H4 => [x3 - x2, 3.0 * x2 - 2.0 * xi, 6.0 * xi - 2.0],
    }
}

/// One element unknown: its field, its basis polynomial, and whether the
/// shape function carries the factor l (`N = l^p φ(ξ)`, p ∈ {0, 1}).
#[derive(Clone, Copy, Debug)]
struct Dof {
    /// Axial field u (else the lateral field v or w).
    axial: bool,
    /// Basis polynomial φ.
    basis: Basis,
    /// Whether `N = l φ` (a slope unknown) rather than `N = φ`.
    times_l: bool,
}

const fn dof(axial: bool, basis: Basis, times_l: bool) -> Dof {
    Dof {
        axial,
        basis,
        times_l,
    }
}

/// Plain element: per node `[u, s, s_x]`.
const PLAIN_DOFS: [Dof; 6] = [
    dof(true, Basis::LinA, false),
    dof(false, Basis::H1, false),
    dof(false, Basis::H2, true),
    dof(true, Basis::LinB, false),
    dof(false, Basis::H3, false),
    dof(false, Basis::H4, true),
];

/// Cubic-axial element: per node `[u, u_x, s, s_x]`.
const CUBIC_AXIAL_DOFS: [Dof; 8] = [
    dof(true, Basis::H1, false),
    dof(true, Basis::H2, true),
    dof(false, Basis::H1, false),
    dof(false, Basis::H2, true),
    dof(true, Basis::H3, false),
    dof(true, Basis::H4, true),
    dof(false, Basis::H3, false),
    dof(false, Basis::H4, true),
];

/// Shape functions `N_j(ξ, l)` of all unknowns at one point, and their
/// partial derivatives in ξ and l.
#[derive(Clone, Copy, Debug)]
struct Shapes {
    /// Number of unknowns.
    ndof: usize,
    /// Component of `p` the unknown moves: 0 (x) for u, 1 (y) for v, 2 (z) for w.
    comp: [usize; MAX_NDOF],
    /// Whether the unknown belongs to u.
    axial: [bool; MAX_NDOF],
    n: [f64; MAX_NDOF],
    n_xi: [f64; MAX_NDOF],
    n_xixi: [f64; MAX_NDOF],
    n_l: [f64; MAX_NDOF],
    n_xil: [f64; MAX_NDOF],
    n_ll: [f64; MAX_NDOF],
}

/// Coefficients of the material rates at one point: for a field
/// `f = Σ N_j q_j`,
/// `Df/Dt = Σ (N_j q̇_j + a1_j q_j)` and
/// `D²f/Dt² = Σ (N_j q̈_j + b1_j q̇_j + b2_j q_j)`.
#[derive(Clone, Copy, Debug)]
struct Rates {
    a1: [f64; MAX_NDOF],
    b1: [f64; MAX_NDOF],
    b2: [f64; MAX_NDOF],
}

/// Section stiffnesses of the active plane.
#[derive(Clone, Copy, Debug)]
struct Stiffness {
    /// EA.
    ea: f64,
    /// EI_z (x-y) or EI_y (x-z).
    ei: f64,
    /// Sign of the curvature: `κ_z = +(s'' − u's'' − u''s')` for x-y,
    /// `κ_y = −(…)` for x-z.
    sigma: f64,
}

/// The strain measures' arguments at a point, `m = [u', u'', s', s'']`.
type Measures = [f64; 4];

/// Strain energy density e(m) of model order N (FORMULATION.md section 2).
///
/// With `a = u'`, `b = u''`, `c = s'`, `d = s''`, `ε = a + ½c²`,
/// `κ = σ(d − a d − b c)`, σ² = 1:
/// - N = 4: `e = ½EA ε² + ½EI κ²`;
/// - N = 3 (degree ≤ 3, expanded by hand):
///   `ε² = a² + a c² + ¼c⁴`, `κ² = d² − 2a d² − 2b c d + (a d + b c)²`, so
///   `e₃ = ½EA (a² + a c²) + ½EI (d² − 2a d² − 2b c d)`;
/// - N = 2: `e₂ = ½EA a² + ½EI d²`.
#[inline]
fn density(order: u8, k: Stiffness, m: Measures) -> f64 {
    let [a, b, c, d] = m;
    match order {
        2 => 0.5 * k.ea * a * a + 0.5 * k.ei * d * d,
        3 => {
            0.5 * k.ea * (a * a + a * c * c)
                + 0.5 * k.ei * (d * d - 2.0 * a * d * d - 2.0 * b * c * d)
        }
        4 => {
            let eps = a + 0.5 * c * c;
            let kap = k.sigma * (d - a * d - b * c);
            0.5 * k.ea * eps * eps + 0.5 * k.ei * kap * kap
        }
        _ => panic!("model order {order} is not 2, 3 or 4"),
    }
}

/// Gradient `∂e/∂m` (see [`density`]).
#[inline]
fn density_gradient(order: u8, k: Stiffness, m: Measures) -> [f64; 4] {
    let [a, b, c, d] = m;
    match order {
        2 => [k.ea * a, 0.0, 0.0, k.ei * d],
        // ∂e₃/∂a = EA(a + ½c²) − EI d², ∂e₃/∂b = −EI c d,
        // ∂e₃/∂c = EA a c − EI b d,     ∂e₃/∂d = EI(d − 2a d − b c).
        3 => [
            k.ea * (a + 0.5 * c * c) - k.ei * d * d,
            -k.ei * c * d,
            k.ea * a * c - k.ei * b * d,
            k.ei * (d - 2.0 * a * d - b * c),
        ],
        4 => {
            // ∂e = EA ε ∂ε + EI κ ∂κ, ∂ε = (1, 0, c, 0), ∂κ = σ(−d, −c, −b, 1 − a).
            let eps = a + 0.5 * c * c;
            let kap = k.sigma * (d - a * d - b * c);
            let d_eps = [1.0, 0.0, c, 0.0];
            let d_kap = [
                -k.sigma * d,
                -k.sigma * c,
                -k.sigma * b,
                k.sigma * (1.0 - a),
            ];
            let mut g = [0.0; 4];
            for i in 0..4 {
                g[i] = k.ea * eps * d_eps[i] + k.ei * kap * d_kap[i];
            }
            g
        }
        _ => panic!("model order {order} is not 2, 3 or 4"),
    }
}

/// Hessian `∂²e/∂m²` (see [`density`]).
#[inline]
fn density_hessian(order: u8, k: Stiffness, m: Measures) -> [[f64; 4]; 4] {
    let [a, b, c, d] = m;
    let mut h = [[0.0; 4]; 4];
    match order {
        2 => {
            h[0][0] = k.ea;
            h[3][3] = k.ei;
        }
        3 => {
            h[0][0] = k.ea;
            h[0][2] = k.ea * c;
            h[0][3] = -2.0 * k.ei * d;
            h[1][2] = -k.ei * d;
            h[1][3] = -k.ei * c;
            h[2][2] = k.ea * a;
            h[2][3] = -k.ei * b;
            h[3][3] = k.ei * (1.0 - 2.0 * a);
            for i in 0..4 {
                for j in 0..i {
                    h[i][j] = h[j][i];
                }
            }
        }
        4 => {
            // ∂²e = EA(∂ε ∂εᵀ + ε ∂²ε) + EI(∂κ ∂κᵀ + κ ∂²κ),
            // ∂²ε: (c,c) = 1; ∂²κ: (a,d) = (b,c) = −σ.
            let eps = a + 0.5 * c * c;
            let kap = k.sigma * (d - a * d - b * c);
            let d_eps = [1.0, 0.0, c, 0.0];
            let d_kap = [
                -k.sigma * d,
                -k.sigma * c,
                -k.sigma * b,
                k.sigma * (1.0 - a),
            ];
            for i in 0..4 {
                for j in 0..4 {
                    h[i][j] = k.ea * d_eps[i] * d_eps[j] + k.ei * d_kap[i] * d_kap[j];
                }
            }
            h[2][2] += k.ea * eps;
            let t = -k.ei * kap * k.sigma;
            h[0][3] += t;
            h[3][0] += t;
            h[1][2] += t;
            h[2][1] += t;
        }
        _ => panic!("model order {order} is not 2, 3 or 4"),
    }
    h
}

/// A number with its gradient and Hessian in the four measures
/// `m = [u', u'', s', s'']`: second-order forward differentiation, so that
/// the small-strain densities below are written once, as formulas, and
/// their derivatives follow by the product rule (no finite differences).
#[derive(Clone, Copy, Debug)]
struct Jet {
    v: f64,
    g: [f64; 4],
    h: [[f64; 4]; 4],
}

impl Jet {
    fn constant(v: f64) -> Self {
        Jet {
            v,
            g: [0.0; 4],
            h: [[0.0; 4]; 4],
        }
    }

    fn variable(v: f64, k: usize) -> Self {
        let mut j = Jet::constant(v);
        j.g[k] = 1.0;
        j
    }

    fn add(self, o: Jet) -> Jet {
        let mut r = self;
        r.v += o.v;
        for i in 0..4 {
            r.g[i] += o.g[i];
            for j in 0..4 {
                r.h[i][j] += o.h[i][j];
            }
        }
        r
    }

    fn scale(self, c: f64) -> Jet {
        let mut r = self;
        r.v *= c;
        for i in 0..4 {
            r.g[i] *= c;
            for j in 0..4 {
                r.h[i][j] *= c;
            }
        }
        r
    }

    fn mul(self, o: Jet) -> Jet {
        let mut r = Jet::constant(self.v * o.v);
        for i in 0..4 {
            r.g[i] = self.g[i] * o.v + self.v * o.g[i];
            for j in 0..4 {
                r.h[i][j] = self.h[i][j] * o.v
                    + self.g[i] * o.g[j]
                    + self.g[j] * o.g[i]
                    + self.v * o.h[i][j];
            }
        }
        r
    }
}

/// Strain energy density of the small-strain measures (FORMULATION.md
/// section 2a) truncated at total degree N in `m = [a, b, c, d] =
/// [u', u'', s', s'']`, with its gradient and Hessian.
///
/// Green's strain `E = a + ½S`, `S = a² + c²`, and the curvature
/// `κ = σ(d − P − S d)`, `P = a d + b c`; `e = ½EA E² + ½EI κ²`, whose
/// homogeneous parts are, written out by hand:
/// - `E² = a² + a S + ¼S²` (degrees 2, 3, 4);
/// - `κ² = d² − 2dP + (P² − 2S d²) + 2P S d + S² d²` (degrees 2 … 6).
///
/// N = 6 keeps every part (the whole energy), N = 4 and N = 3 the parts up
/// to their degree, N = 2 the linear model.
fn small_strain_density(order: u8, k: Stiffness, m: Measures) -> Jet {
    assert!(
        matches!(order, 2 | 3 | 4 | 6),
        "small-strain model order {order} is not 2, 3, 4 or 6"
    );
    let [a, b, c, d] = [0, 1, 2, 3].map(|i| Jet::variable(m[i], i));
    let s = a.mul(a).add(c.mul(c));
    let p = a.mul(d).add(b.mul(c));
    // ½EA E² by degree, then ½EI κ² by degree (σ² = 1).
    let axial = [a.mul(a), a.mul(s), s.mul(s).scale(0.25)];
    let bending = [
        d.mul(d),
        d.mul(p).scale(-2.0),
        p.mul(p).add(s.mul(d).mul(d).scale(-2.0)),
        p.mul(s).mul(d).scale(2.0),
        s.mul(s).mul(d).mul(d),
    ];
    let mut e = Jet::constant(0.0);
    for (degree, term) in (2u8..).zip(axial) {
        if degree <= order {
            e = e.add(term.scale(0.5 * k.ea));
        }
    }
    for (degree, term) in (2u8..).zip(bending) {
        if degree <= order {
            e = e.add(term.scale(0.5 * k.ei * k.sigma * k.sigma));
        }
    }
    e
}

#[inline]
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Absolute acceleration in joint components,
/// `a = a_G + ω̇ × p + ω × (ω × p) + 2 ω × ṗ + p̈`.
#[inline]
fn acceleration(m: &Motion, p: [f64; 3], p_dot: [f64; 3], p_ddot: [f64; 3]) -> [f64; 3] {
    let w = m.omega;
    let t_ang = cross(m.omega_dot, p);
    let t_cen = cross(w, cross(w, p));
    let t_cor = cross(w, p_dot);
    let mut a = [0.0; 3];
    for k in 0..3 {
        a[k] = m.a_g[k] + t_ang[k] + t_cen[k] + 2.0 * t_cor[k] + p_ddot[k];
    }
    a
}

#[inline]
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The inertia and gravity forces on a point mass at a node of the planar
/// `fields` (a payload): `m (a − g)` in the components `[x, lateral]`, with
/// `p = (x + u, s)`, `ṗ = (ẋ + u̇, ṡ)`, `p̈ = (ẍ + ü, s̈)` and the absolute
/// acceleration of the beam's particles; `q = [u, s]`. It is affine in the
/// state, so its matrices are its differences at unit states.
pub fn point_mass_inertia(
    fields: Fields,
    p: &PointInputs,
    q: [f64; 2],
    q_dot: [f64; 2],
    q_ddot: [f64; 2],
) -> [f64; 2] {
    let lat = match fields {
        Fields::Xy => 1,
        Fields::Xz => 2,
        Fields::Xyz => panic!("the planar point-mass oracle has one lateral field"),
    };
    let place = |axial: f64, lateral: f64| {
        let mut v = [axial, 0.0, 0.0];
        v[lat] = lateral;
        v
    };
    let pos = place(p.x + q[0], q[1]);
    let vel = place(p.x_dot + q_dot[0], q_dot[1]);
    let acc = place(p.x_ddot + q_ddot[0], q_ddot[1]);
    let a = acceleration(&p.motion, pos, vel, acc);
    [
        p.mass * (a[0] - p.motion.g[0]),
        p.mass * (a[lat] - p.motion.g[lat]),
    ]
}

/// `∂a/∂p = [ω̇]× + [ω]×[ω]×` and `∂a/∂ṗ = 2[ω]×`, built column by column
/// from the cross products of [`acceleration`].
#[inline]
fn frame_matrices(m: &Motion) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
    let w = m.omega;
    let mut k_ref = [[0.0; 3]; 3];
    let mut gyro = [[0.0; 3]; 3];
    for c in 0..3 {
        let mut e = [0.0; 3];
        e[c] = 1.0;
        let a = cross(m.omega_dot, e);
        let b = cross(w, cross(w, e));
        let g = cross(w, e);
        for r in 0..3 {
            k_ref[r][c] = a[r] + b[r];
            gyro[r][c] = 2.0 * g[r];
        }
    }
    (k_ref, gyro)
}

/// A planar beam element evaluated by Gauss quadrature at run time: the
/// independent cross-check of the generated kernels and their benchmark
/// baseline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct QuadratureElement {
    /// Active fields: x-y (u, v) or x-z (u, w).
    pub fields: Fields,
    /// Interpolation: plain (linear u) or cubic-axial (Hermite u).
    pub element: ElementKind,
    /// Strain measures: second-order (section 2) or small-strain
    /// (section 2a).
    pub kinematics: Kinematics,
    /// Model order N of the strain energy: 2, 3 or 4 (second-order); 2, 3,
    /// 4 or 6 (small-strain).
    pub order: u8,
}

impl QuadratureElement {
    /// A quadrature element of the second-order measures with the given
    /// fields, interpolation and model order. Panics unless `order` is 2, 3
    /// or 4.
    pub fn new(fields: Fields, element: ElementKind, order: u8) -> Self {
        Self::with_kinematics(fields, element, Kinematics::SecondOrder, order)
    }

    /// A quadrature element of the given measures. Panics unless `order` is
    /// one of the family's (2, 3, 4; and 6 for small-strain).
    pub fn with_kinematics(
        fields: Fields,
        element: ElementKind,
        kinematics: Kinematics,
        order: u8,
    ) -> Self {
        let allowed: &[u8] = match kinematics {
            Kinematics::SecondOrder => &[2, 3, 4],
            Kinematics::SmallStrain => &[2, 3, 4, 6],
        };
        assert!(
            allowed.contains(&order),
            "model order {order} is not one of {allowed:?} of {kinematics:?}"
        );
        Self {
            fields,
            element,
            kinematics,
            order,
        }
    }

    /// The rule that integrates this element's strain energy exactly: 5
    /// points for the second-order measures (degree ≤ 8 in ξ), 8 for the
    /// small-strain ones (degree ≤ 10).
    fn rule(&self) -> &'static Rule {
        match self.kinematics {
            Kinematics::SecondOrder => &GAUSS_5,
            Kinematics::SmallStrain => &GAUSS_8,
        }
    }

    fn density(&self, k: Stiffness, m: Measures) -> f64 {
        match self.kinematics {
            Kinematics::SecondOrder => density(self.order, k, m),
            Kinematics::SmallStrain => small_strain_density(self.order, k, m).v,
        }
    }

    fn density_gradient(&self, k: Stiffness, m: Measures) -> [f64; 4] {
        match self.kinematics {
            Kinematics::SecondOrder => density_gradient(self.order, k, m),
            Kinematics::SmallStrain => small_strain_density(self.order, k, m).g,
        }
    }

    fn density_hessian(&self, k: Stiffness, m: Measures) -> [[f64; 4]; 4] {
        match self.kinematics {
            Kinematics::SecondOrder => density_hessian(self.order, k, m),
            Kinematics::SmallStrain => small_strain_density(self.order, k, m).h,
        }
    }

    /// Number of element unknowns: 6 for the plain element, 8 for the
    /// cubic-axial one.
    pub fn ndof(&self) -> usize {
        self.dofs().len()
    }

    /// Adds the whole residual `r(q, q̇, q̈) = ∂V/∂q − Q` (strain, inertia of
    /// the reference motion, gravity, and the flow terms of a
    /// length-variable, sliding element) into `r`.
    pub fn residual(
        &self,
        e: &ElementInputs,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
        r: &mut [f64],
    ) {
        self.residual_with(self.rule(), e, q, q_dot, q_ddot, r);
    }

    /// Adds the exact tangents `∂r/∂q`, `∂r/∂q̇` and the mass `∂r/∂q̈`
    /// (row-major `ndof × ndof`) into `d_q`, `d_q_dot` and `mass`.
    ///
    /// The residual is linear in `q̇` and `q̈` and its inertia part is linear
    /// in q, so the tangents depend on q only through the strain energy;
    /// `q_dot` is accepted for uniformity and only its length is checked.
    pub fn tangents(
        &self,
        e: &ElementInputs,
        q: &[f64],
        q_dot: &[f64],
        d_q: &mut [f64],
        d_q_dot: &mut [f64],
        mass: &mut [f64],
    ) {
        debug_assert_eq!(q_dot.len(), self.ndof());
        self.tangents_with(self.rule(), e, q, d_q, d_q_dot, mass);
    }

    /// Strain energy `V = ∫ e dx` of the element at q.
    pub fn strain_energy(&self, e: &ElementInputs, q: &[f64]) -> f64 {
        self.strain_energy_with(self.rule(), e, q)
    }

    /// Adds the inertia and gravity part of the residual, `−Q(q, q̇, q̈)`,
    /// without the strain part.
    pub fn add_inertia_residual(
        &self,
        e: &ElementInputs,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
        r: &mut [f64],
    ) {
        self.add_inertia_residual_with(&GAUSS_5, e, q, q_dot, q_ddot, r);
    }

    /// Adds the inertia part of the tangents `∂(−Q)/∂q`, `∂(−Q)/∂q̇` and the
    /// mass (they do not depend on the state).
    pub fn add_inertia_tangents(
        &self,
        e: &ElementInputs,
        d_q: &mut [f64],
        d_q_dot: &mut [f64],
        mass: &mut [f64],
    ) {
        self.add_inertia_tangents_with(&GAUSS_5, e, d_q, d_q_dot, mass);
    }

    /// Kinetic energy `T = ∫ ½ρA|ṗ|² dx` of the element's material relative
    /// to the joint frame, the sliding speed and the transport terms of a
    /// length-variable element included (`½q̇ᵀMq̇` for a fixed one). The
    /// integrand has degree ≤ 6 in ξ (ṗ's coefficients have degree ≤ 3), so
    /// the 5-point rule is exact.
    pub fn kinetic_energy(&self, e: &ElementInputs, q: &[f64], q_dot: &[f64]) -> f64 {
        let zero = [0.0; MAX_NDOF];
        let n = self.ndof();
        let mut t = 0.0;
        for &(xi, w) in &GAUSS_5 {
            let sh = self.shapes(xi, e.l);
            let rt = Self::rates(&sh, e, xi);
            let [_, p_dot, _] = Self::point_kinematics(&sh, &rt, e, xi, q, q_dot, &zero[..n]);
            t += w * dot(p_dot, p_dot);
        }
        0.5 * e.section.rho_a * e.l * t
    }

    /// The inertia parts of the energy flowing into a sliding,
    /// length-variable element (docs/telescopic.md section 4):
    /// `(∫ρA (a − g)·w dx, Φ_T)` with `w = ṗ − N q̇` the transport velocity
    /// and `Φ_T = [½ρA|ṗ|²(V − ẋ)]` at the first end minus at the second
    /// (`ẋ_a`, `ẋ_b = ẋ_a + l̇`). The first integrand has degree ≤ 6.
    pub fn inertia_energy_flow(
        &self,
        e: &ElementInputs,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
    ) -> (f64, f64) {
        let n = self.ndof();
        let g = e.motion.g;
        let at = |xi: f64| {
            let sh = self.shapes(xi, e.l);
            let rt = Self::rates(&sh, e, xi);
            let kin = Self::point_kinematics(&sh, &rt, e, xi, q, q_dot, q_ddot);
            // w: ṗ without the part the unknowns' rates carry.
            let mut w = kin[1];
            for j in 0..n {
                w[sh.comp[j]] -= sh.n[j] * q_dot[j];
            }
            (kin, w)
        };
        let mut drive = 0.0;
        for &(xi, weight) in &GAUSS_5 {
            let ([p, p_dot, p_ddot], w) = at(xi);
            let a = acceleration(&e.motion, p, p_dot, p_ddot);
            drive += weight * dot([a[0] - g[0], a[1] - g[1], a[2] - g[2]], w);
        }
        let rho_a = e.section.rho_a;
        let crossing = |xi: f64, x_dot: f64| {
            let ([_, p_dot, _], _) = at(xi);
            0.5 * rho_a * dot(p_dot, p_dot) * (e.flow.v - x_dot)
        };
        let inflow = crossing(0.0, e.flow.x_a_dot) - crossing(1.0, e.flow.x_a_dot + e.flow.l_dot);
        (rho_a * e.l * drive, inflow)
    }

    fn dofs(&self) -> &'static [Dof] {
        match self.element {
            ElementKind::Plain => &PLAIN_DOFS,
            ElementKind::CubicAxial => &CUBIC_AXIAL_DOFS,
        }
    }

    /// Component of `p` moved by the lateral field.
    fn lateral_component(&self) -> usize {
        match self.fields {
            Fields::Xy => 1,
            Fields::Xz => 2,
            Fields::Xyz => panic!("the planar oracle has one lateral field"),
        }
    }

    fn stiffness(&self, e: &ElementInputs) -> Stiffness {
        match self.fields {
            Fields::Xy => Stiffness {
                ea: e.section.ea,
                ei: e.section.eiz,
                sigma: 1.0,
            },
            Fields::Xz => Stiffness {
                ea: e.section.ea,
                ei: e.section.eiy,
                sigma: -1.0,
            },
            Fields::Xyz => panic!("the planar oracle has one plane"),
        }
    }

    /// Shape functions `N_j = l^p φ_j(ξ)` and their ξ and l derivatives.
    fn shapes(&self, xi: f64, l: f64) -> Shapes {
        let dofs = self.dofs();
        let lat = self.lateral_component();
        let mut s = Shapes {
            ndof: dofs.len(),
            comp: [0; MAX_NDOF],
            axial: [false; MAX_NDOF],
            n: [0.0; MAX_NDOF],
            n_xi: [0.0; MAX_NDOF],
            n_xixi: [0.0; MAX_NDOF],
            n_l: [0.0; MAX_NDOF],
            n_xil: [0.0; MAX_NDOF],
            n_ll: [0.0; MAX_NDOF],
        };
        for (j, d) in dofs.iter().enumerate() {
            let [f, f_xi, f_xixi] = basis(d.basis, xi);
            // l^p and its first and second l-derivatives (p = 0 or 1, so the
            // second vanishes: N_ll = 0, kept for completeness).
            let (lp, dlp, ddlp) = if d.times_l {
                (l, 1.0, 0.0)
            } else {
                (1.0, 0.0, 0.0)
            };
            s.comp[j] = if d.axial { 0 } else { lat };
            s.axial[j] = d.axial;
            s.n[j] = lp * f;
            s.n_xi[j] = lp * f_xi;
            s.n_xixi[j] = lp * f_xixi;
            s.n_l[j] = dlp * f;
            s.n_xil[j] = dlp * f_xi;
            s.n_ll[j] = ddlp * f;
        }
        s
    }

    /// Rows `B_k` with `m_k = B_k · q`, `m = [u', u'', s', s'']`:
    /// `f' = Σ N_ξ q / l`, `f'' = Σ N_ξξ q / l²`.
    fn measure_rows(sh: &Shapes, l: f64) -> [[f64; MAX_NDOF]; 4] {
        let mut b = [[0.0; MAX_NDOF]; 4];
        let il = 1.0 / l;
        let il2 = il * il;
        for j in 0..sh.ndof {
            let k = if sh.axial[j] { 0 } else { 2 };
            b[k][j] = sh.n_xi[j] * il;
            b[k + 1][j] = sh.n_xixi[j] * il2;
        }
        b
    }

    fn measures(b: &[[f64; MAX_NDOF]; 4], q: &[f64], n: usize) -> Measures {
        let mut m = [0.0; 4];
        for k in 0..4 {
            let mut s = 0.0;
            for j in 0..n {
                s += b[k][j] * q[j];
            }
            m[k] = s;
        }
        m
    }

    fn strain_energy_with(&self, rule: &Rule, e: &ElementInputs, q: &[f64]) -> f64 {
        let n = self.ndof();
        debug_assert_eq!(q.len(), n);
        let k = self.stiffness(e);
        let mut v = 0.0;
        for &(xi, w) in rule {
            let sh = self.shapes(xi, e.l);
            let b = Self::measure_rows(&sh, e.l);
            v += w * self.density(k, Self::measures(&b, q, n));
        }
        v * e.l
    }

    /// Adds `∂V/∂q = ∫ Σ_k (∂e/∂m_k) B_k dx`.
    fn add_strain_residual(&self, rule: &Rule, e: &ElementInputs, q: &[f64], r: &mut [f64]) {
        let n = self.ndof();
        let k = self.stiffness(e);
        for &(xi, w) in rule {
            let sh = self.shapes(xi, e.l);
            let b = Self::measure_rows(&sh, e.l);
            let g = self.density_gradient(k, Self::measures(&b, q, n));
            let wl = w * e.l;
            for i in 0..n {
                r[i] += wl * (g[0] * b[0][i] + g[1] * b[1][i] + g[2] * b[2][i] + g[3] * b[3][i]);
            }
        }
    }

    /// Adds `∂²V/∂q² = ∫ Σ_kl (∂²e/∂m_k∂m_l) B_k B_lᵀ dx` (the measures are
    /// linear in q, so there is no second-derivative term of theirs).
    fn add_strain_tangent(&self, rule: &Rule, e: &ElementInputs, q: &[f64], d_q: &mut [f64]) {
        let n = self.ndof();
        let k = self.stiffness(e);
        for &(xi, w) in rule {
            let sh = self.shapes(xi, e.l);
            let b = Self::measure_rows(&sh, e.l);
            let h = self.density_hessian(k, Self::measures(&b, q, n));
            // hb = h · B (4 × n)
            let mut hb = [[0.0; MAX_NDOF]; 4];
            for kk in 0..4 {
                for j in 0..n {
                    hb[kk][j] = h[kk][0] * b[0][j]
                        + h[kk][1] * b[1][j]
                        + h[kk][2] * b[2][j]
                        + h[kk][3] * b[3][j];
                }
            }
            let wl = w * e.l;
            for i in 0..n {
                let bi = [b[0][i], b[1][i], b[2][i], b[3][i]];
                for j in 0..n {
                    d_q[i * n + j] += wl
                        * (bi[0] * hb[0][j]
                            + bi[1] * hb[1][j]
                            + bi[2] * hb[2][j]
                            + bi[3] * hb[3][j]);
                }
            }
        }
    }

    /// Coefficients of the material rates (FORMULATION.md section 4).
    ///
    /// At fixed x, `ξ_t = −(ẋ_a + ξ l̇)/l` and, differentiating once more,
    /// `ξ_tt = −(ẍ_a + ξ l̈ + 2 ξ_t l̇)/l`. For `f = Σ N_j(ξ, l) q_j`:
    /// - `f_t  = Σ N q̇ + T1 q`, `T1 = N_ξ ξ_t + N_l l̇`;
    /// - `f_tt = Σ N q̈ + 2 T1 q̇ + T2 q`,
    ///   `T2 = N_ξξ ξ_t² + 2 N_ξl ξ_t l̇ + N_ll l̇² + N_ξ ξ_tt + N_l l̈`;
    /// - `f_x = Σ M q`, `M = N_ξ / l`, with `M_ξ = N_ξξ / l`,
    ///   `M_l = N_ξl / l − N_ξ / l²`;
    /// - `f_xt = Σ M q̇ + X1 q`, `X1 = M_ξ ξ_t + M_l l̇`;
    /// - `f_xx = Σ (N_ξξ / l²) q`.
    ///
    /// Then `Df/Dt = f_t + V f_x` and
    /// `D²f/Dt² = f_tt + 2V f_xt + V² f_xx + V̇ f_x`.
    fn rates(sh: &Shapes, e: &ElementInputs, xi: f64) -> Rates {
        let l = e.l;
        let fl = &e.flow;
        let (l_dot, l_ddot, v, v_dot) = (fl.l_dot, fl.l_ddot, fl.v, fl.v_dot);
        let xi_t = -(fl.x_a_dot + xi * l_dot) / l;
        let xi_tt = -(fl.x_a_ddot + xi * l_ddot + 2.0 * xi_t * l_dot) / l;
        let mut rt = Rates {
            a1: [0.0; MAX_NDOF],
            b1: [0.0; MAX_NDOF],
            b2: [0.0; MAX_NDOF],
        };
        for j in 0..sh.ndof {
            let (n_xi, n_xixi) = (sh.n_xi[j], sh.n_xixi[j]);
            let (n_l, n_xil, n_ll) = (sh.n_l[j], sh.n_xil[j], sh.n_ll[j]);
            let m = n_xi / l;
            let m_xi = n_xixi / l;
            let m_l = n_xil / l - n_xi / (l * l);
            let t1 = n_xi * xi_t + n_l * l_dot;
            let t2 = n_xixi * xi_t * xi_t
                + 2.0 * n_xil * xi_t * l_dot
                + n_ll * l_dot * l_dot
                + n_xi * xi_tt
                + n_l * l_ddot;
            let x1 = m_xi * xi_t + m_l * l_dot;
            let f_xx = n_xixi / (l * l);
            rt.a1[j] = t1 + v * m;
            rt.b1[j] = 2.0 * t1 + 2.0 * v * m;
            rt.b2[j] = t2 + 2.0 * v * x1 + v * v * f_xx + v_dot * m;
        }
        rt
    }

    /// `[p, ṗ, p̈]` of the axis particle at ξ, with `p = (x + u, v, w)`,
    /// `ṗ = (V + Du/Dt, Dv/Dt, Dw/Dt)`, `p̈ = (V̇ + D²u/Dt², D²v/Dt², D²w/Dt²)`.
    fn point_kinematics(
        sh: &Shapes,
        rt: &Rates,
        e: &ElementInputs,
        xi: f64,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
    ) -> [[f64; 3]; 3] {
        let mut p = [e.x_a + xi * e.l, 0.0, 0.0];
        let mut p_dot = [e.flow.v, 0.0, 0.0];
        let mut p_ddot = [e.flow.v_dot, 0.0, 0.0];
        for j in 0..sh.ndof {
            let c = sh.comp[j];
            p[c] += sh.n[j] * q[j];
            p_dot[c] += sh.n[j] * q_dot[j] + rt.a1[j] * q[j];
            p_ddot[c] += sh.n[j] * q_ddot[j] + rt.b1[j] * q_dot[j] + rt.b2[j] * q[j];
        }
        [p, p_dot, p_ddot]
    }

    /// Adds `−Q`, `Q_i = ∫ ρA N_i e_{c_i} · (g − a) dx`.
    fn add_inertia_residual_with(
        &self,
        rule: &Rule,
        e: &ElementInputs,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
        r: &mut [f64],
    ) {
        let n = self.ndof();
        let g = e.motion.g;
        for &(xi, w) in rule {
            let sh = self.shapes(xi, e.l);
            let rt = Self::rates(&sh, e, xi);
            let [p, p_dot, p_ddot] = Self::point_kinematics(&sh, &rt, e, xi, q, q_dot, q_ddot);
            let a = acceleration(&e.motion, p, p_dot, p_ddot);
            let f = w * e.l * e.section.rho_a;
            for i in 0..n {
                let c = sh.comp[i];
                r[i] += f * sh.n[i] * (a[c] - g[c]);
            }
        }
    }

    /// Adds the inertia tangents `∫ ρA N_i ∂a_{c_i}/∂(q, q̇, q̈)_j dx` with
    /// `∂a/∂q_j = ([ω̇]× + [ω]×²) e_{c_j} N_j + 2[ω]× e_{c_j} a1_j + e_{c_j} b2_j`,
    /// `∂a/∂q̇_j = 2[ω]× e_{c_j} N_j + e_{c_j} b1_j`, `∂a/∂q̈_j = e_{c_j} N_j`.
    fn add_inertia_tangents_with(
        &self,
        rule: &Rule,
        e: &ElementInputs,
        d_q: &mut [f64],
        d_q_dot: &mut [f64],
        mass: &mut [f64],
    ) {
        let n = self.ndof();
        let (k_ref, gyro) = frame_matrices(&e.motion);
        for &(xi, w) in rule {
            let sh = self.shapes(xi, e.l);
            let rt = Self::rates(&sh, e, xi);
            let f = w * e.l * e.section.rho_a;
            for i in 0..n {
                let fi = f * sh.n[i];
                let ci = sh.comp[i];
                for j in 0..n {
                    let cj = sh.comp[j];
                    let nj = sh.n[j];
                    let mut dq = k_ref[ci][cj] * nj + gyro[ci][cj] * rt.a1[j];
                    let mut dqd = gyro[ci][cj] * nj;
                    if ci == cj {
                        dq += rt.b2[j];
                        dqd += rt.b1[j];
                        mass[i * n + j] += fi * nj;
                    }
                    d_q[i * n + j] += fi * dq;
                    d_q_dot[i * n + j] += fi * dqd;
                }
            }
        }
    }

    fn residual_with(
        &self,
        rule: &Rule,
        e: &ElementInputs,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
        r: &mut [f64],
    ) {
        let n = self.ndof();
        debug_assert_eq!(q.len(), n);
        debug_assert_eq!(q_dot.len(), n);
        debug_assert_eq!(q_ddot.len(), n);
        debug_assert_eq!(r.len(), n);
        self.add_strain_residual(rule, e, q, r);
        self.add_inertia_residual_with(rule, e, q, q_dot, q_ddot, r);
    }

    fn tangents_with(
        &self,
        rule: &Rule,
        e: &ElementInputs,
        q: &[f64],
        d_q: &mut [f64],
        d_q_dot: &mut [f64],
        mass: &mut [f64],
    ) {
        let n = self.ndof();
        debug_assert_eq!(q.len(), n);
        debug_assert_eq!(d_q.len(), n * n);
        debug_assert_eq!(d_q_dot.len(), n * n);
        debug_assert_eq!(mass.len(), n * n);
        self.add_strain_tangent(rule, e, q, d_q);
        self.add_inertia_tangents_with(rule, e, d_q, d_q_dot, mass);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::support::{Rng, max_abs, max_diff, random_inputs};
    use flexbeam_generated::Flow;

    const FIELDS: [Fields; 2] = [Fields::Xy, Fields::Xz];
    const ELEMENTS: [ElementKind; 2] = [ElementKind::Plain, ElementKind::CubicAxial];

    fn all_variants() -> Vec<QuadratureElement> {
        let mut v = Vec::new();
        for f in FIELDS {
            for k in ELEMENTS {
                for order in 2..=4 {
                    v.push(QuadratureElement::new(f, k, order));
                }
            }
        }
        v
    }

    /// Unknown indices of u and of the lateral field.
    fn split(el: &QuadratureElement) -> (Vec<usize>, Vec<usize>) {
        match el.element {
            ElementKind::Plain => (vec![0, 3], vec![1, 2, 4, 5]),
            ElementKind::CubicAxial => (vec![0, 1, 4, 5], vec![2, 3, 6, 7]),
        }
    }

    fn place(mat: &mut [f64], n: usize, idx: &[usize], block: &[f64], scale: f64) {
        let k = idx.len();
        for a in 0..k {
            for b in 0..k {
                mat[idx[a] * n + idx[b]] += scale * block[a * k + b];
            }
        }
    }

    fn hermite_mass(l: f64) -> [f64; 16] {
        [
            156.0,
            22.0 * l,
            54.0,
            -13.0 * l, //
            22.0 * l,
            4.0 * l * l,
            13.0 * l,
            -3.0 * l * l, //
            54.0,
            13.0 * l,
            156.0,
            -22.0 * l, //
            -13.0 * l,
            -3.0 * l * l,
            -22.0 * l,
            4.0 * l * l,
        ]
    }

    fn hermite_bending(l: f64) -> [f64; 16] {
        [
            12.0,
            6.0 * l,
            -12.0,
            6.0 * l, //
            6.0 * l,
            4.0 * l * l,
            -6.0 * l,
            2.0 * l * l, //
            -12.0,
            -6.0 * l,
            12.0,
            -6.0 * l, //
            6.0 * l,
            2.0 * l * l,
            -6.0 * l,
            4.0 * l * l,
        ]
    }

    fn hermite_axial(l: f64) -> [f64; 16] {
        [
            36.0,
            3.0 * l,
            -36.0,
            3.0 * l, //
            3.0 * l,
            4.0 * l * l,
            -3.0 * l,
            -l * l, //
            -36.0,
            -3.0 * l,
            36.0,
            -3.0 * l, //
            3.0 * l,
            -l * l,
            -3.0 * l,
            4.0 * l * l,
        ]
    }

    /// Textbook linear mass and stiffness of the element, order 2.
    fn textbook(el: &QuadratureElement, e: &ElementInputs) -> (Vec<f64>, Vec<f64>) {
        let n = el.ndof();
        let l = e.l;
        let (ax, lat) = split(el);
        let ei = match el.fields {
            Fields::Xy => e.section.eiz,
            Fields::Xz => e.section.eiy,
            Fields::Xyz => panic!("the planar textbook matrices have one plane"),
        };
        let (ra, ea) = (e.section.rho_a, e.section.ea);
        let mut m = vec![0.0; n * n];
        let mut k = vec![0.0; n * n];
        match el.element {
            ElementKind::Plain => {
                place(&mut m, n, &ax, &[2.0, 1.0, 1.0, 2.0], ra * l / 6.0);
                place(&mut k, n, &ax, &[1.0, -1.0, -1.0, 1.0], ea / l);
            }
            ElementKind::CubicAxial => {
                place(&mut m, n, &ax, &hermite_mass(l), ra * l / 420.0);
                place(&mut k, n, &ax, &hermite_axial(l), ea / (30.0 * l));
            }
        }
        place(&mut m, n, &lat, &hermite_mass(l), ra * l / 420.0);
        place(&mut k, n, &lat, &hermite_bending(l), ei / (l * l * l));
        (m, k)
    }

    fn static_inputs(rng: &mut Rng) -> ElementInputs {
        let mut e = random_inputs(rng);
        e.motion = Motion::default();
        e.flow = Flow::default();
        e
    }

    /// Test 1. Source: the consistent bar mass ρAl/6·[[2,1],[1,2]] and
    /// stiffness EA/l·[[1,−1],[−1,1]]; the Euler-Bernoulli consistent mass
    /// ρAl/420·[…] and stiffness EI/l³·[…] (Przemieniecki, Theory of Matrix
    /// Structural Analysis, 1968; Cook et al., Concepts and Applications of
    /// FEA); for the cubic-axial u the same Hermite mass with ρA and the
    /// Hermite "geometric" matrix ∫N'ᵀN' dx = 1/(30l)·[…] with EA.
    ///
    /// x-z signs: the nodal w_x is the slope ∂w/∂x (not the rotation
    /// θ_y = −w_x) and κ_y² = w''² at N = 2, so the x-z matrices equal the
    /// x-y ones with EI_y in place of EI_z (a rotation-based convention would
    /// flip the signs of the θ rows and columns instead).
    #[test]
    fn order2_static_matrices_are_textbook() {
        let mut rng = Rng(0x1234_5678_9abc_def1);
        for f in FIELDS {
            for kind in ELEMENTS {
                for _ in 0..3 {
                    let el = QuadratureElement::new(f, kind, 2);
                    let e = static_inputs(&mut rng);
                    let n = el.ndof();
                    let q = rng.vec(n, 0.3);
                    let q_dot = rng.vec(n, 1.0);
                    let (mut dq, mut dqd, mut m) =
                        (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
                    el.tangents(&e, &q, &q_dot, &mut dq, &mut dqd, &mut m);
                    let (m_ref, k_ref) = textbook(&el, &e);
                    assert!(
                        max_diff(&m, &m_ref) <= 1e-12 * max_abs(&m_ref),
                        "{el:?} mass"
                    );
                    assert!(
                        max_diff(&dq, &k_ref) <= 1e-12 * max_abs(&k_ref),
                        "{el:?} stiffness"
                    );
                    assert_eq!(max_abs(&dqd), 0.0, "{el:?} damping without motion");
                    // The static residual is K q + M q̈ (gravity off).
                    let q_ddot = rng.vec(n, 2.0);
                    let mut r = vec![0.0; n];
                    el.residual(&e, &q, &q_dot, &q_ddot, &mut r);
                    let mut r_ref = vec![0.0; n];
                    for i in 0..n {
                        for j in 0..n {
                            r_ref[i] += k_ref[i * n + j] * q[j] + m_ref[i * n + j] * q_ddot[j];
                        }
                    }
                    assert!(
                        max_diff(&r, &r_ref) <= 1e-12 * max_abs(&r_ref),
                        "{el:?} residual"
                    );
                }
            }
        }
    }

    /// Central-difference Jacobian of the residual in q (`which = 0`),
    /// q̇ (1) or q̈ (2).
    fn fd_jacobian(
        el: &QuadratureElement,
        e: &ElementInputs,
        state: &[Vec<f64>; 3],
        which: usize,
        h: f64,
    ) -> Vec<f64> {
        let n = el.ndof();
        let mut jac = vec![0.0; n * n];
        for j in 0..n {
            let mut plus = state.clone();
            let mut minus = state.clone();
            plus[which][j] += h;
            minus[which][j] -= h;
            let (mut rp, mut rm) = (vec![0.0; n], vec![0.0; n]);
            el.residual(e, &plus[0], &plus[1], &plus[2], &mut rp);
            el.residual(e, &minus[0], &minus[1], &minus[2], &mut rm);
            for i in 0..n {
                jac[i * n + j] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        jac
    }

    /// Test 2. Source: definition of the tangent (central differences,
    /// error O(h²)); symmetry of the Hessian of the strain energy.
    #[test]
    fn tangents_match_finite_differences() {
        let mut rng = Rng(0x0bad_cafe_f00d_1234);
        for el in all_variants() {
            for _ in 0..5 {
                let e = random_inputs(&mut rng);
                let n = el.ndof();
                let state = [rng.vec(n, 0.3), rng.vec(n, 1.0), rng.vec(n, 2.0)];
                let (mut dq, mut dqd, mut m) =
                    (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
                el.tangents(&e, &state[0], &state[1], &mut dq, &mut dqd, &mut m);
                for (which, t) in [(0, &dq), (1, &dqd), (2, &m)] {
                    // r is cubic in q (step small against its curvature)
                    // and linear in q̇, q̈ (any step is exact up to rounding).
                    let h = if which == 0 { 1e-5 } else { 1e-1 };
                    let fd = fd_jacobian(&el, &e, &state, which, h);
                    let err = max_diff(t, &fd);
                    assert!(
                        err <= 1e-7 * max_abs(t),
                        "{el:?} tangent {which}: err {err:e}, norm {:e}",
                        max_abs(t)
                    );
                    assert!(max_abs(t) > 0.0);
                }
                // The tangent does not depend on q̇: same result with another q̇.
                let (mut dq2, mut dqd2, mut m2) =
                    (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
                el.tangents(
                    &e,
                    &state[0],
                    &rng.vec(n, 1.0),
                    &mut dq2,
                    &mut dqd2,
                    &mut m2,
                );
                assert_eq!(dq, dq2);
                // The strain tangent is symmetric.
                let mut ks = vec![0.0; n * n];
                el.add_strain_tangent(&GAUSS_5, &e, &state[0], &mut ks);
                for i in 0..n {
                    for j in 0..n {
                        let d = (ks[i * n + j] - ks[j * n + i]).abs();
                        assert!(
                            d <= 1e-13 * max_abs(&ks),
                            "{el:?} strain tangent not symmetric"
                        );
                    }
                }
                // The mass is symmetric and the residual linear in q̇, q̈:
                // r(q, q̇, q̈) = r(q, 0, 0) + D_q̇ q̇ + M q̈.
                let mut r = vec![0.0; n];
                el.residual(&e, &state[0], &state[1], &state[2], &mut r);
                let zero = vec![0.0; n];
                let mut r0 = vec![0.0; n];
                el.residual(&e, &state[0], &zero, &zero, &mut r0);
                for i in 0..n {
                    for j in 0..n {
                        r0[i] += dqd[i * n + j] * state[1][j] + m[i * n + j] * state[2][j];
                        assert!((m[i * n + j] - m[j * n + i]).abs() <= 1e-14 * max_abs(&m));
                    }
                }
                assert!(max_diff(&r, &r0) <= 1e-12 * max_abs(&r));
            }
        }
    }

    /// Test 3. Source: r_strain = ∂V/∂q (FORMULATION.md section 6), checked
    /// against central differences of the strain energy.
    #[test]
    fn strain_residual_is_energy_gradient() {
        let mut rng = Rng(0x5eed_0000_0000_0003);
        for el in all_variants() {
            for _ in 0..5 {
                let e = random_inputs(&mut rng);
                let n = el.ndof();
                let q = rng.vec(n, 0.3);
                let mut r = vec![0.0; n];
                el.add_strain_residual(&GAUSS_5, &e, &q, &mut r);
                // With ρA = 0 the whole residual is the strain residual.
                let mut e0 = e;
                e0.section.rho_a = 0.0;
                let mut r_all = vec![0.0; n];
                el.residual(&e0, &q, &rng.vec(n, 1.0), &rng.vec(n, 1.0), &mut r_all);
                assert!(max_diff(&r, &r_all) <= 1e-14 * max_abs(&r));
                let h = 1e-6;
                let mut g = vec![0.0; n];
                for j in 0..n {
                    let (mut qp, mut qm) = (q.clone(), q.clone());
                    qp[j] += h;
                    qm[j] -= h;
                    g[j] = (el.strain_energy(&e, &qp) - el.strain_energy(&e, &qm)) / (2.0 * h);
                }
                assert!(
                    max_diff(&r, &g) <= 1e-7 * max_abs(&r),
                    "{el:?}: {r:?} vs {g:?}"
                );
            }
        }
    }

    /// Test 4. Source: rigid-body modes store no strain energy. A rigid axial
    /// translation has u' = u'' = 0 and no lateral field, so every measure
    /// vanishes (any order). A rigid rotation s = s₀ + θ (x − x_a) has
    /// s'' = 0, so the linear (N = 2) bending energy ½EI s''² and its lateral
    /// residual vanish (at N ≥ 3 the second-order measures are not
    /// rotation-invariant: ε = ½θ² ≠ 0).
    #[test]
    fn rigid_modes_have_no_strain_residual() {
        let mut rng = Rng(0x77aa_1357_2468_0001);
        for el in all_variants() {
            let e = random_inputs(&mut rng);
            let n = el.ndof();
            let (ax, lat) = split(&el);
            let c = rng.uniform(-1.0, 1.0);
            let mut q = vec![0.0; n];
            // Translation dofs: the nodal values (u_a, u_b), slopes zero.
            q[ax[0]] = c;
            q[ax[ax.len() / 2]] = c;
            let mut r = vec![0.0; n];
            el.add_strain_residual(&GAUSS_5, &e, &q, &mut r);
            assert!(
                max_abs(&r) <= 1e-13 * e.section.ea,
                "{el:?} translation: {r:?}"
            );
            assert!(el.strain_energy(&e, &q).abs() <= 1e-26 * e.section.ea);

            if el.order == 2 {
                let (s0, th) = (rng.uniform(-1.0, 1.0), rng.uniform(-0.5, 0.5));
                let mut q = vec![0.0; n];
                // lat = [s_a, sx_a, s_b, sx_b]
                q[lat[0]] = s0;
                q[lat[1]] = th;
                q[lat[2]] = s0 + th * e.l;
                q[lat[3]] = th;
                let mut r = vec![0.0; n];
                el.add_strain_residual(&GAUSS_5, &e, &q, &mut r);
                let ei = e.section.eiy.max(e.section.eiz);
                for &i in &lat {
                    assert!(r[i].abs() <= 1e-13 * ei / e.l, "{el:?} rotation: {r:?}");
                }
                assert!(max_abs(&r) <= 1e-13 * ei / e.l, "{el:?} rotation: {r:?}");
            }
        }
    }

    /// The quadrature rules integrate monomials ξ^k exactly up to their
    /// degree 2m − 1, and 5 points equal 8 on every element quantity (all
    /// integrands have degree ≤ 8, see [`GAUSS_5`]).
    #[test]
    fn five_points_equal_eight_points() {
        for k in 0..=15 {
            let exact = 1.0 / (k as f64 + 1.0);
            let s8: f64 = GAUSS_8.iter().map(|&(x, w)| w * x.powi(k)).sum();
            assert!((s8 - exact).abs() <= 1e-15, "8-point rule, degree {k}");
            let s5: f64 = GAUSS_5.iter().map(|&(x, w)| w * x.powi(k)).sum();
            if k <= 9 {
                assert!((s5 - exact).abs() <= 1e-15, "5-point rule, degree {k}");
            } else {
                assert!(
                    (s5 - exact).abs() > 1e-9,
                    "5-point rule is exact beyond degree 9?"
                );
            }
        }
        let mut rng = Rng(0xfeed_beef_0000_0005);
        for el in all_variants() {
            for _ in 0..3 {
                let e = random_inputs(&mut rng);
                let n = el.ndof();
                let q = rng.vec(n, 0.5);
                let qd = rng.vec(n, 1.0);
                let qdd = rng.vec(n, 2.0);
                let (mut r5, mut r8) = (vec![0.0; n], vec![0.0; n]);
                el.residual_with(&GAUSS_5, &e, &q, &qd, &qdd, &mut r5);
                el.residual_with(&GAUSS_8, &e, &q, &qd, &qdd, &mut r8);
                assert!(
                    max_diff(&r5, &r8) <= 1e-13 * max_abs(&r8),
                    "{el:?} residual"
                );
                let mut t5 = [vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]];
                let mut t8 = t5.clone();
                {
                    let [a, b, c] = &mut t5;
                    el.tangents_with(&GAUSS_5, &e, &q, a, b, c);
                    let [a, b, c] = &mut t8;
                    el.tangents_with(&GAUSS_8, &e, &q, a, b, c);
                }
                for k in 0..3 {
                    assert!(
                        max_diff(&t5[k], &t8[k]) <= 1e-13 * max_abs(&t8[k]),
                        "{el:?} tangent {k}"
                    );
                }
                let (v5, v8) = (
                    el.strain_energy_with(&GAUSS_5, &e, &q),
                    el.strain_energy_with(&GAUSS_8, &e, &q),
                );
                assert!((v5 - v8).abs() <= 1e-13 * v8.abs());
            }
        }
    }

    /// The model orders are the truncations of one energy by degree
    /// (FORMULATION.md section 2): scaling q by t, V₂(tq) = t² V₂(q),
    /// V₃ − V₂ is the pure cubic part and V₄ − V₃ the pure quartic part.
    #[test]
    fn model_orders_are_degree_truncations() {
        let mut rng = Rng(0xabcd_ef01_2345_6789);
        for f in FIELDS {
            for kind in ELEMENTS {
                let [e2, e3, e4] = [2, 3, 4].map(|o| QuadratureElement::new(f, kind, o));
                let e = random_inputs(&mut rng);
                let q = rng.vec(e2.ndof(), 0.5);
                let v = |el: &QuadratureElement, t: f64| {
                    let qt: Vec<f64> = q.iter().map(|x| t * x).collect();
                    el.strain_energy(&e, &qt)
                };
                let (c2, c3, c4) = (
                    v(&e2, 1.0),
                    v(&e3, 1.0) - v(&e2, 1.0),
                    v(&e4, 1.0) - v(&e3, 1.0),
                );
                assert!(
                    c3.abs() > 1e-6 * c2 && c4.abs() > 1e-6 * c2,
                    "{f:?} {kind:?}: trivial parts"
                );
                for t in [0.3, 0.5, 1.7, 2.5] {
                    let scale = c2.abs() * t * t + c3.abs() * t.powi(3) + c4.abs() * t.powi(4);
                    assert!((v(&e2, t) - t * t * c2).abs() <= 1e-13 * scale);
                    assert!((v(&e3, t) - v(&e2, t) - t.powi(3) * c3).abs() <= 1e-13 * scale);
                    assert!((v(&e4, t) - v(&e3, t) - t.powi(4) * c4).abs() <= 1e-13 * scale);
                }
                assert!(v(&e4, 3.0) >= 0.0);
            }
        }
    }

    /// Rodrigues: exp([θ]×).
    fn rotation(theta: [f64; 3]) -> [[f64; 3]; 3] {
        let a = (theta[0] * theta[0] + theta[1] * theta[1] + theta[2] * theta[2]).sqrt();
        let k = [
            [0.0, -theta[2], theta[1]],
            [theta[2], 0.0, -theta[0]],
            [-theta[1], theta[0], 0.0],
        ];
        let (s, c) = if a < 1e-300 {
            (1.0, 0.5)
        } else {
            let h = (0.5 * a).sin();
            (a.sin() / a, 2.0 * h * h / (a * a))
        };
        let mut r = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let k2: f64 = (0..3).map(|m| k[i][m] * k[m][j]).sum();
                r[i][j] = if i == j { 1.0 } else { 0.0 } + s * k[i][j] + c * k2;
            }
        }
        r
    }

    /// The kinematics of the moving, length-variable element, checked
    /// against the definition. Source: FORMULATION.md section 4 (p is the
    /// position of the particle of undeformed place X(t), Ẋ = V, relative to
    /// the joint; the fields are N(ξ, l) q with ξ = (X − x_a)/l) and the
    /// rigid-body kinematics of a rotating, accelerating frame.
    ///
    /// The particle is tracked in time in an inertial frame, r(t) = o(t) +
    /// R(t) p(t), with polynomial histories of q, l, x_a, V, a frame rotation
    /// R = exp([ω t + ½ω̇ t²]×) (angular velocity ω and acceleration ω̇ at
    /// t = 0, in joint components) and origin o = b t + ½a_G t²; its velocity
    /// and acceleration by 5-point differences in t at t = 0 (where R = I)
    /// must equal b + ω × p + ṗ and the `a` the quadrature element integrates.
    /// Checks every flow term (ξ_t, ξ_tt, the l-dependence of the shape
    /// functions, V, V̇) independently of the hand derivation.
    #[test]
    fn kinematics_match_particle_tracking() {
        let mut rng = Rng(0x0123_4567_89ab_cdef);
        for f in FIELDS {
            for kind in ELEMENTS {
                for _ in 0..4 {
                    let el = QuadratureElement::new(f, kind, 4);
                    let e = random_inputs(&mut rng);
                    let n = el.ndof();
                    let (q0, q1, q2) = (rng.vec(n, 0.5), rng.vec(n, 1.0), rng.vec(n, 2.0));
                    let xi0 = rng.uniform(0.0, 1.0);
                    let b = rng.vec3(1.0);
                    let fl = e.flow;
                    let x0 = e.x_a + xi0 * e.l;
                    let track = |t: f64| -> [f64; 3] {
                        let l = e.l + fl.l_dot * t + 0.5 * fl.l_ddot * t * t;
                        let x_a = e.x_a + fl.x_a_dot * t + 0.5 * fl.x_a_ddot * t * t;
                        let x = x0 + fl.v * t + 0.5 * fl.v_dot * t * t;
                        let sh = el.shapes((x - x_a) / l, l);
                        let mut p = [x, 0.0, 0.0];
                        for j in 0..n {
                            p[sh.comp[j]] += sh.n[j] * (q0[j] + q1[j] * t + 0.5 * q2[j] * t * t);
                        }
                        let m = e.motion;
                        let rot = rotation(
                            [0, 1, 2].map(|k| m.omega[k] * t + 0.5 * m.omega_dot[k] * t * t),
                        );
                        let mut r = [0.0; 3];
                        for i in 0..3 {
                            r[i] = b[i] * t + 0.5 * m.a_g[i] * t * t;
                            for k in 0..3 {
                                r[i] += rot[i][k] * p[k];
                            }
                        }
                        r
                    };
                    let h = 1e-3;
                    let (rm2, rm1, r0, rp1, rp2) = (
                        track(-2.0 * h),
                        track(-h),
                        track(0.0),
                        track(h),
                        track(2.0 * h),
                    );
                    let sh = el.shapes(xi0, e.l);
                    let rt = QuadratureElement::rates(&sh, &e, xi0);
                    let [p, pd, pdd] =
                        QuadratureElement::point_kinematics(&sh, &rt, &e, xi0, &q0, &q1, &q2);
                    let a = acceleration(&e.motion, p, pd, pdd);
                    let wxp = cross(e.motion.omega, p);
                    for i in 0..3 {
                        assert!((r0[i] - p[i]).abs() <= 1e-14 * (1.0 + p[i].abs()));
                        let vel = (rm2[i] - 8.0 * rm1[i] + 8.0 * rp1[i] - rp2[i]) / (12.0 * h);
                        let acc = (-rm2[i] + 16.0 * rm1[i] - 30.0 * r0[i] + 16.0 * rp1[i] - rp2[i])
                            / (12.0 * h * h);
                        let v_model = b[i] + wxp[i] + pd[i];
                        assert!(
                            (vel - v_model).abs() <= 1e-8 * (1.0 + v_model.abs()),
                            "{el:?} v[{i}]: {vel} vs {v_model}"
                        );
                        assert!(
                            (acc - a[i]).abs() <= 1e-6 * (1.0 + a[i].abs()),
                            "{el:?} a[{i}]: {acc} vs {}",
                            a[i]
                        );
                    }
                }
            }
        }
    }

    /// Loads of the undeformed element as a rigid body (q = 0, fixed
    /// length). Source: statics of a uniform bar: the resultant of the
    /// inertia and gravity loads is ρA∫(a − g)dx with, for spin Ω about the
    /// lateral normal, a_x = a_Gx − Ω² x, a_s = a_Gs (elementary centripetal
    /// acceleration); the virtual rigid rotation δs = x − x_a gives the moment
    /// about the first node, ρA (a_Gs − g_s) l²/2.
    #[test]
    fn rigid_body_loads() {
        let mut rng = Rng(0x3141_5926_5358_9793);
        for f in FIELDS {
            for kind in ELEMENTS {
                for order in 2..=4 {
                    let el = QuadratureElement::new(f, kind, order);
                    let mut e = static_inputs(&mut rng);
                    let lat = el.lateral_component();
                    let normal = 3 - lat; // z for x-y, y for x-z
                    let om = rng.uniform(-3.0, 3.0);
                    e.motion.omega[normal] = om;
                    e.motion.a_g = rng.vec3(5.0);
                    e.motion.g = rng.vec3(10.0);
                    let n = el.ndof();
                    let zero = vec![0.0; n];
                    let mut r = vec![0.0; n];
                    el.residual(&e, &zero, &zero, &zero, &mut r);
                    let (ax, ls) = split(&el);
                    let (ra, l, xa) = (e.section.rho_a, e.l, e.x_a);
                    let fx = ra
                        * ((e.motion.a_g[0] - e.motion.g[0]) * l
                            - om * om * (xa * l + 0.5 * l * l));
                    let fs = ra * (e.motion.a_g[lat] - e.motion.g[lat]) * l;
                    let ms = ra * (e.motion.a_g[lat] - e.motion.g[lat]) * 0.5 * l * l;
                    let sum_x = r[ax[0]] + r[ax[ax.len() / 2]];
                    let sum_s = r[ls[0]] + r[ls[2]];
                    let mom_s = r[ls[1]] + l * r[ls[2]] + r[ls[3]];
                    let tol = 1e-13 * (fx.abs() + fs.abs() + 1.0);
                    assert!(
                        (sum_x - fx).abs() <= tol,
                        "{el:?} axial resultant {sum_x} vs {fx}"
                    );
                    assert!(
                        (sum_s - fs).abs() <= tol,
                        "{el:?} lateral resultant {sum_s} vs {fs}"
                    );
                    assert!((mom_s - ms).abs() <= tol, "{el:?} moment {mom_s} vs {ms}");
                    if kind == ElementKind::CubicAxial {
                        // The axial slope dofs see the load's rigid "moment"
                        // too: δu = x − x_a is a rigid stretch mode.
                        let m_x = ra
                            * ((e.motion.a_g[0] - e.motion.g[0]) * 0.5 * l * l
                                - om * om * (xa * 0.5 * l * l + l * l * l / 3.0));
                        let mom_x = r[ax[1]] + l * r[ax[2]] + r[ax[3]];
                        assert!(
                            (mom_x - m_x).abs() <= tol * (1.0 + l),
                            "{el:?} axial moment {mom_x} vs {m_x}"
                        );
                    }
                }
            }
        }
    }

    /// Fixed-length element under steady spin Ω about the plane's normal.
    /// Source: FORMULATION.md sections 2 and 4: K_ω = ∫ρA Nᵀ[ω]×²N = −Ω²M
    /// on the in-plane fields, G = 2∫ρA Nᵀ[ω]×N skew-symmetric. For spin
    /// about x (the beam axis) in the x-y plane, [ω]×² = −Ω² diag(0, 1, 1)
    /// softens only v and the gyroscopic coupling vanishes.
    #[test]
    fn steady_spin_softening_and_gyroscopic_skew() {
        let mut rng = Rng(0x2718_2818_2845_9045);
        for f in FIELDS {
            for kind in ELEMENTS {
                let el = QuadratureElement::new(f, kind, 2);
                let n = el.ndof();
                let (ax, lat) = split(&el);
                for axis in 0..3 {
                    let mut e = static_inputs(&mut rng);
                    let om = rng.uniform(0.5, 3.0);
                    e.motion.omega[axis] = om;
                    let (m_ref, k_ref) = textbook(&el, &e);
                    let (mut dq, mut dqd, mut m) =
                        (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
                    el.tangents(&e, &zero_vec(n), &zero_vec(n), &mut dq, &mut dqd, &mut m);
                    // Softened components: those perpendicular to the axis.
                    let soft = |c: usize| c != axis;
                    let mut k_exp = k_ref.clone();
                    for i in 0..n {
                        for j in 0..n {
                            let ci = if ax.contains(&i) {
                                0
                            } else {
                                el.lateral_component()
                            };
                            let cj = if ax.contains(&j) {
                                0
                            } else {
                                el.lateral_component()
                            };
                            if ci == cj && soft(ci) {
                                k_exp[i * n + j] -= om * om * m_ref[i * n + j];
                            }
                        }
                    }
                    assert!(
                        max_diff(&dq, &k_exp) <= 1e-12 * max_abs(&k_exp),
                        "{el:?} axis {axis}"
                    );
                    for i in 0..n {
                        for j in 0..n {
                            assert!(
                                (dqd[i * n + j] + dqd[j * n + i]).abs()
                                    <= 1e-14 * max_abs(&m_ref) * om
                            );
                        }
                    }
                    // Coupling u-s only for spin about the plane's normal.
                    let normal = 3 - el.lateral_component();
                    let mut coupled = 0.0_f64;
                    for &i in &ax {
                        for &j in &lat {
                            coupled = coupled.max(dqd[i * n + j].abs());
                        }
                    }
                    if axis == normal {
                        assert!(coupled > 0.1 * om * max_abs(&m_ref));
                    } else {
                        assert_eq!(max_abs(&dqd), 0.0);
                    }
                }
            }
        }
    }

    fn zero_vec(n: usize) -> Vec<f64> {
        vec![0.0; n]
    }

    /// Source: `T = ½q̇ᵀMq̇` for a fixed, non-sliding element (the mass is
    /// ∂r/∂q̈ of the same kinematics), and Reynolds' transport theorem for a
    /// sliding, length-variable element with a fixed joint frame
    /// (docs/telescopic.md section 4): `dT/dt = q̇ᵀ r_inertia + ∫ρA p̈·w + Φ_T`,
    /// dT/dt by a five-point difference along polynomial histories of q, l,
    /// x_a and V.
    #[test]
    fn kinetic_energy_and_its_transport_theorem() {
        let mut rng = Rng(0x4b1d_7e57_0000_0009);
        for el in all_variants().into_iter().filter(|el| el.order == 2) {
            for _ in 0..4 {
                let mut e = random_inputs(&mut rng);
                let n = el.ndof();
                let (q0, q1, q2) = (rng.vec(n, 0.5), rng.vec(n, 1.0), rng.vec(n, 2.0));
                let mut fixed = e;
                fixed.flow = Flow::default();
                let (mut dq, mut dqd, mut m) =
                    (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
                el.add_inertia_tangents(&fixed, &mut dq, &mut dqd, &mut m);
                let mut half = 0.0;
                for i in 0..n {
                    for j in 0..n {
                        half += 0.5 * q1[i] * m[i * n + j] * q1[j];
                    }
                }
                let t = el.kinetic_energy(&fixed, &q0, &q1);
                assert!((t - half).abs() <= 1e-13 * half, "{el:?}: {t} vs {half}");

                e.motion = Motion::default();
                let fl = e.flow;
                let at = |t: f64| {
                    let mut et = e;
                    et.l = e.l + fl.l_dot * t + 0.5 * fl.l_ddot * t * t;
                    et.x_a = e.x_a + fl.x_a_dot * t + 0.5 * fl.x_a_ddot * t * t;
                    et.flow.l_dot = fl.l_dot + fl.l_ddot * t;
                    et.flow.x_a_dot = fl.x_a_dot + fl.x_a_ddot * t;
                    et.flow.v = fl.v + fl.v_dot * t;
                    let q: Vec<f64> = (0..n)
                        .map(|j| q0[j] + q1[j] * t + 0.5 * q2[j] * t * t)
                        .collect();
                    let qd: Vec<f64> = (0..n).map(|j| q1[j] + q2[j] * t).collect();
                    el.kinetic_energy(&et, &q, &qd)
                };
                let h = 1e-3;
                let rate = (at(-2.0 * h) - 8.0 * at(-h) + 8.0 * at(h) - at(2.0 * h)) / (12.0 * h);
                let mut r = vec![0.0; n];
                el.add_inertia_residual(&e, &q0, &q1, &q2, &mut r);
                let power: f64 = q1.iter().zip(&r).map(|(a, b)| a * b).sum();
                let (drive, inflow) = el.inertia_energy_flow(&e, &q0, &q1, &q2);
                let total = power + drive + inflow;
                let scale = power.abs() + drive.abs() + inflow.abs();
                assert!(
                    (rate - total).abs() <= 1e-8 * scale,
                    "{el:?}: dT/dt = {rate} vs {total} (power {power}, drive {drive}, inflow {inflow})"
                );
                assert!(drive.abs() > 1e-3 * scale && inflow.abs() > 1e-3 * scale);
            }
        }
    }

    /// Source: the generated point-mass kernels (the same absolute
    /// acceleration written by the generator) and the rigid-body statics of
    /// a mass m at place x spinning at Ω about the plane's normal: the
    /// centrifugal force m Ω² x outwards (`r_x = −m Ω² x`).
    #[test]
    fn point_mass_inertia_is_the_particle_acceleration() {
        use flexbeam_generated::point_mass;
        let mut rng = Rng(0x9a55_0000_1111_2222);
        for fields in FIELDS {
            for _ in 0..10 {
                let e = random_inputs(&mut rng);
                let p = PointInputs {
                    mass: rng.uniform(0.5, 3.0),
                    x: rng.uniform(0.0, 5.0),
                    x_dot: rng.uniform(-1.0, 1.0),
                    x_ddot: rng.uniform(-2.0, 2.0),
                    motion: e.motion,
                    rotary_inertia: [0.0; 3],
                };
                let (q, qd, qdd) = (
                    [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)],
                    [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)],
                    [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)],
                );
                let r = point_mass_inertia(fields, &p, q, qd, qdd);
                let (mut m, mut c, mut k, mut f) = ([0.0; 4], [0.0; 4], [0.0; 4], [0.0; 2]);
                match fields {
                    Fields::Xy => {
                        point_mass::xy_mass(&p, &mut m);
                        point_mass::xy_reference_motion(&p, &mut c, &mut k, &mut f);
                        point_mass::xy_flow(&p, &mut c, &mut k, &mut f);
                    }
                    Fields::Xz => {
                        point_mass::xz_mass(&p, &mut m);
                        point_mass::xz_reference_motion(&p, &mut c, &mut k, &mut f);
                        point_mass::xz_flow(&p, &mut c, &mut k, &mut f);
                    }
                    Fields::Xyz => unreachable!("FIELDS are the planar ones"),
                }
                for i in 0..2 {
                    let g = (0..2)
                        .map(|j| m[2 * i + j] * qdd[j] + c[2 * i + j] * qd[j] + k[2 * i + j] * q[j])
                        .sum::<f64>()
                        - f[i];
                    assert!(
                        (g - r[i]).abs() <= 1e-12 * (1.0 + g.abs()),
                        "{fields:?}: {g} vs {}",
                        r[i]
                    );
                }
            }
            let spin = PointInputs {
                mass: 2.0,
                x: 3.0,
                motion: Motion {
                    omega: if fields == Fields::Xy {
                        [0.0, 0.0, 1.5]
                    } else {
                        [0.0, 1.5, 0.0]
                    },
                    ..Motion::default()
                },
                ..PointInputs::default()
            };
            let r = point_mass_inertia(fields, &spin, [0.0; 2], [0.0; 2], [0.0; 2]);
            assert!((r[0] + 2.0 * 1.5 * 1.5 * 3.0).abs() < 1e-12 && r[1].abs() < 1e-12);
        }
    }

    /// The small-strain densities against their definitions, written
    /// directly: the whole energy (N = 6) is `½EA E² + ½EI κ²` with
    /// `E = u' + ½(u'² + s'²)` and `κ = σ(s'' − u's'' − u''s' − (u'² + s'²)s'')`
    /// (FORMULATION.md section 2a); N = 2 is the linear model of both
    /// families; the truncations differ from the whole energy by terms of
    /// their degree + 1 (scaling m by t scales the difference by t^(N+1) at
    /// leading order); the gradient and Hessian equal central differences.
    #[test]
    fn small_strain_densities_follow_their_definitions() {
        let k = Stiffness {
            ea: 3.0,
            ei: 0.7,
            sigma: -1.0,
        };
        let m = [0.13, -0.41, 0.37, 0.29];
        let [a, b, c, d] = m;
        let big_e = a + 0.5 * (a * a + c * c);
        let kappa = k.sigma * (d - a * d - b * c - (a * a + c * c) * d);
        let whole = 0.5 * k.ea * big_e * big_e + 0.5 * k.ei * kappa * kappa;
        let six = small_strain_density(6, k, m);
        assert!((six.v - whole).abs() < 1e-15 * whole.abs().max(1.0));
        assert_eq!(small_strain_density(2, k, m).v, density(2, k, m));
        for order in [3u8, 4] {
            let gap = |t: f64| {
                let mt = m.map(|x| x * t);
                small_strain_density(6, k, mt).v - small_strain_density(order, k, mt).v
            };
            let rate = (gap(1e-2) / gap(1e-3)).abs().log10();
            assert!(
                (rate - f64::from(order + 1)).abs() < 0.05,
                "order {order}: the truncation error goes as t^{rate}"
            );
        }
        for order in [3u8, 4, 6] {
            let jet = small_strain_density(order, k, m);
            let h = 1e-5;
            for i in 0..4 {
                let at = |x: f64| {
                    let mut mm = m;
                    mm[i] += x;
                    small_strain_density(order, k, mm)
                };
                let (p, q) = (at(h), at(-h));
                let g = (p.v - q.v) / (2.0 * h);
                assert!(
                    (g - jet.g[i]).abs() < 1e-8,
                    "∂e/∂m_{i}: {g} vs {}",
                    jet.g[i]
                );
                for j in 0..4 {
                    let hij = (p.g[j] - q.g[j]) / (2.0 * h);
                    assert!((hij - jet.h[i][j]).abs() < 1e-8, "∂²e/∂m_{i}∂m_{j}");
                    assert_eq!(jet.h[i][j], jet.h[j][i]);
                }
            }
        }
    }
}
