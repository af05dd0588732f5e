//! Run-time Gauss-quadrature evaluation of the strain energy of the spatial
//! element (`fields = xyz`: u, v, w and the twist φ), its gradient (the
//! strain residual `∂V/∂q`) and Hessian (the strain tangent `∂²V/∂q²`), for
//! both interpolations, both measure families and every model order.
//!
//! A test oracle, written from the formulation without the generator: the
//! strain measures are typed in below as formulas, the energy density
//! `e = ½EA E² + ½GJ κ_x² + ½EI_y κ_y² + ½EI_z κ_z²` is evaluated at each
//! Gauss point as a truncated power series in a scale t of all field
//! quantities (every field quantity `m_k → t m_k`, so the coefficient of
//! `t^d` is the homogeneous part of degree d), each coefficient carrying its
//! gradient and Hessian in the eight field quantities by second-order
//! forward differentiation. The model order N keeps the parts of degree ≤ N.
//! No finite differences, no generated code.
//!
//! The field quantities at a point are
//! `m = [u', u'', v', v'', w', w'', φ, φ']`, linear in the unknowns through
//! the shape functions, so `∂V/∂q = ∫ Σ_k ∂e/∂m_k B_k dx` and
//! `∂²V/∂q² = ∫ Bᵀ (∂²e/∂m²) B dx` exactly.
//!
//! Conventions (the element contract of `flexbeam_kernel::interface`):
//! element on `[x_a, x_a + l]`, `ξ = (x − x_a)/l`, unknowns node-major,
//! per node plain `[u, v, v_x, w, w_x, φ]` (u and φ linear Lagrange, v and w
//! cubic Hermite) and cubic-axial `[u, u_x, v, v_x, w, w_x, φ, φ_x]` (all
//! cubic Hermite), slope unknowns the axial derivatives (their shape
//! functions carry the factor l), matrices row-major `ndof × ndof`.

use std::ops::{Add, Mul, Sub};

use flexbeam_generated::{ElementInputs, ElementKind, Field, Kinematics, Section};

use crate::numerics::gauss_legendre;

/// Number of field quantities a density depends on:
/// `[u', u'', v', v'', w', w'', φ, φ']`.
pub const QUANTITIES: usize = 8;

/// Highest total degree of any density part (the whole small-strain energy).
const MAX_DEGREE: usize = 6;

/// Number of Gauss points of the strain integrals.
///
/// The densities are polynomials in ξ of degree ≤ 14: for the cubic-axial
/// element u', v', w', φ' are quadratic, u'', v'', w'' linear and φ cubic,
/// so the small-strain `κ_y ∋ ½w''φ²` has degree 7 and `κ_y²` degree 14
/// (everything else is lower); every q-derivative replaces a factor by its
/// shape-function row of the same degree. 8 points are exact to degree 15;
/// 10 (exact to 19) leave a margin, and the unit test
/// `ten_points_equal_sixteen_points` confirms it.
const GAUSS_POINTS: usize = 10;

// ---------------------------------------------------------------------------
// Second-order forward differentiation in the eight field quantities
// ---------------------------------------------------------------------------

/// A number with its gradient and Hessian in the eight field quantities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet8 {
    /// Value.
    pub v: f64,
    /// Gradient `∂/∂m_k`.
    pub g: [f64; QUANTITIES],
    /// Hessian `∂²/∂m_k∂m_l`.
    pub h: [[f64; QUANTITIES]; QUANTITIES],
}

impl Jet8 {
    /// Zero, with zero derivatives.
    pub const ZERO: Jet8 = Jet8 {
        v: 0.0,
        g: [0.0; QUANTITIES],
        h: [[0.0; QUANTITIES]; QUANTITIES],
    };

    /// The field quantity `m_k` at the value `v`.
    pub fn variable(v: f64, k: usize) -> Self {
        let mut j = Jet8::ZERO;
        j.v = v;
        j.g[k] = 1.0;
        j
    }

    /// `self += a b` (product rule up to second derivatives).
    fn add_product(&mut self, a: &Jet8, b: &Jet8) {
        self.v += a.v * b.v;
        for i in 0..QUANTITIES {
            self.g[i] += a.g[i] * b.v + a.v * b.g[i];
        }
        for i in 0..QUANTITIES {
            for j in 0..QUANTITIES {
                self.h[i][j] +=
                    a.h[i][j] * b.v + a.g[i] * b.g[j] + a.g[j] * b.g[i] + a.v * b.h[i][j];
            }
        }
    }

    /// `self += c a`.
    fn add_scaled(&mut self, a: &Jet8, c: f64) {
        self.v += c * a.v;
        for i in 0..QUANTITIES {
            self.g[i] += c * a.g[i];
            for j in 0..QUANTITIES {
                self.h[i][j] += c * a.h[i][j];
            }
        }
    }
}

/// A polynomial in the scale t of the field quantities, truncated above
/// degree [`MAX_DEGREE`]: `Σ_d c_d t^d`, each coefficient a [`Jet8`]; the
/// coefficient of `t^d` is the homogeneous part of degree d. Only the
/// degrees `lo..=hi` may be nonzero (none when `lo > hi`).
#[derive(Clone, Copy, Debug)]
struct Series {
    c: [Jet8; MAX_DEGREE + 1],
    lo: usize,
    hi: usize,
}

impl Series {
    /// The field quantity `m_k = x`: homogeneous of degree 1.
    fn quantity(x: f64, k: usize) -> Self {
        let mut c = [Jet8::ZERO; MAX_DEGREE + 1];
        c[1] = Jet8::variable(x, k);
        Series { c, lo: 1, hi: 1 }
    }

    /// The sum of the homogeneous parts of degree ≤ n: the density
    /// truncated at total degree n.
    fn truncated(&self, n: usize) -> Jet8 {
        let mut r = Jet8::ZERO;
        for d in self.lo..=self.hi.min(n) {
            r.add_scaled(&self.c[d], 1.0);
        }
        r
    }
}

impl Add for Series {
    type Output = Series;
    fn add(self, o: Series) -> Series {
        if o.lo > o.hi {
            return self;
        }
        if self.lo > self.hi {
            return o;
        }
        let mut r = self;
        for d in o.lo..=o.hi {
            r.c[d].add_scaled(&o.c[d], 1.0);
        }
        r.lo = self.lo.min(o.lo);
        r.hi = self.hi.max(o.hi);
        r
    }
}

impl Mul<f64> for Series {
    type Output = Series;
    fn mul(self, s: f64) -> Series {
        let mut r = self;
        for d in r.lo..=r.hi {
            r.c[d] = Jet8::ZERO;
            r.c[d].add_scaled(&self.c[d], s);
        }
        r
    }
}

impl Sub for Series {
    type Output = Series;
    fn sub(self, o: Series) -> Series {
        self + o * -1.0
    }
}

impl Mul for Series {
    type Output = Series;
    fn mul(self, o: Series) -> Series {
        let mut c = [Jet8::ZERO; MAX_DEGREE + 1];
        let lo = self.lo + o.lo;
        let hi = (self.hi + o.hi).min(MAX_DEGREE);
        if self.lo > self.hi || o.lo > o.hi || lo > MAX_DEGREE {
            return Series { c, lo: 1, hi: 0 };
        }
        for i in self.lo..=self.hi {
            for j in o.lo..=o.hi {
                if i + j <= MAX_DEGREE {
                    c[i + j].add_product(&self.c[i], &o.c[j]);
                }
            }
        }
        Series { c, lo, hi }
    }
}

// ---------------------------------------------------------------------------
// Strain measures and density
// ---------------------------------------------------------------------------

/// The strain measures `[E, κ_x, κ_y, κ_z]` of a family at the field
/// quantities `m = [u', u'', v', v'', w', w'', φ, φ']` = `[a, b, c, d, g, h,
/// p, s]`, each as a [`Series`] of its homogeneous parts:
///
/// - second-order (kinematic order p = 2): `E = a + ½(c² + g²)`,
///   `κ_x = s + d g`, `κ_y = a h + b g + d p − h`,
///   `κ_z = −a d − b c + d + h p`;
/// - small-strain (p = 3): `E = a + ½(a² + c² + g²)` (Green),
///   `κ_x = s + ½(d g − c h)`,
///   `κ_y = −h + a h + b g + a² h + ½c d g + ½c² h + g² h + d p + ½h p²`,
///   `κ_z = d − a d − b c − a² d − ½c g h − c² d − ½d g² − ½d p² + h p`
///   (the smallest-rotation section frame twisted by φ, truncated at graded
///   order 3; the unit test `small_strain_measures_follow_their_derivation`
///   derives them again numerically).
///
/// At rotation order p = 2 the small-strain curvatures lose their terms of
/// graded order 3 that are not planar (both lateral fields, or the twist)
/// before Green's strain is substituted: the twist's `½h p²` (κ_y) and
/// `−½d p²` (κ_z), and the smallest rotation's cross terms `−v' n_x/2` and
/// `−w' n_x/2` (n_x = c h − g d), that is `½c d g − ½c² h` of κ_y and
/// `−½c g h + ½d g²` of κ_z. (The planar `2E·κ` keeps all of E, so
/// `c² h` and `d g²` stay with coefficient 1.)
fn measures(kinematics: Kinematics, rotation_order: u8, m: &[f64; QUANTITIES]) -> [Series; 4] {
    let [a, b, c, d, g, h, p, s] = std::array::from_fn(|k| Series::quantity(m[k], k));
    if kinematics == Kinematics::SmallStrain && rotation_order == 2 {
        let [e, kx, ky, kz] = measures(kinematics, 3, m);
        return [
            e,
            kx,
            ky - (c * d * g - c * c * h + h * p * p) * 0.5,
            kz + (c * g * h - d * g * g + d * p * p) * 0.5,
        ];
    }
    match kinematics {
        Kinematics::SecondOrder => [
            a + (c * c + g * g) * 0.5,
            s + d * g,
            a * h + b * g + d * p - h,
            d - a * d - b * c + h * p,
        ],
        Kinematics::SmallStrain => {
            let a2 = a * a;
            [
                a + (a2 + c * c + g * g) * 0.5,
                s + (d * g - c * h) * 0.5,
                a * h + b * g + a2 * h + (c * d * g + c * c * h) * 0.5 + g * g * h + d * p - h
                    + h * p * p * 0.5,
                d - a * d
                    - b * c
                    - a2 * d
                    - c * g * h * 0.5
                    - c * c * d
                    - d * g * g * 0.5
                    - d * p * p * 0.5
                    + h * p,
            ]
        }
    }
}

/// The values `[E, κ_x, κ_y, κ_z]` of the (untruncated) strain measures of
/// a family at the field quantities `m = [u', u'', v', v'', w', w'', φ, φ']`
/// (see the formulas at the top of this module's source, `measures`).
pub fn strain_measures(kinematics: Kinematics, m: &[f64; QUANTITIES]) -> [f64; 4] {
    measures(kinematics, kinematics.default_rotation_order(), m).map(|s| s.truncated(MAX_DEGREE).v)
}

/// The model orders of a family: 2, 3, 4 (second-order); 2, 3, 4, 6
/// (small-strain).
fn orders(kinematics: Kinematics) -> &'static [u8] {
    match kinematics {
        Kinematics::SecondOrder => &[2, 3, 4],
        Kinematics::SmallStrain => &[2, 3, 4, 6],
    }
}

/// The strain energy density per length of a family at model order N,
/// `e = ½EA E² + ½GJ κ_x² + ½EI_y κ_y² + ½EI_z κ_z²` truncated at total
/// degree N in the field quantities `m = [u', u'', v', v'', w', w'', φ, φ']`
/// (each counting 1), with its gradient and Hessian in m.
///
/// # Panics
/// If `order` is not one of the family's model orders.
pub fn strain_density(
    kinematics: Kinematics,
    order: u8,
    section: &Section,
    m: &[f64; QUANTITIES],
) -> Jet8 {
    strain_density_at(
        kinematics,
        kinematics.default_rotation_order(),
        order,
        section,
        m,
    )
}

/// [`strain_density`] of the measures at rotation order `rotation_order`.
///
/// # Panics
/// If `order` is not one of the family's model orders.
pub fn strain_density_at(
    kinematics: Kinematics,
    rotation_order: u8,
    order: u8,
    section: &Section,
    m: &[f64; QUANTITIES],
) -> Jet8 {
    assert!(
        orders(kinematics).contains(&order),
        "model order {order} is not one of {:?} of {kinematics:?}",
        orders(kinematics)
    );
    let [eps, kx, ky, kz] = measures(kinematics, rotation_order, m);
    let e = eps * eps * (0.5 * section.ea)
        + kx * kx * (0.5 * section.gj)
        + ky * ky * (0.5 * section.eiy)
        + kz * kz * (0.5 * section.eiz);
    e.truncated(usize::from(order))
}

// ---------------------------------------------------------------------------
// The element
// ---------------------------------------------------------------------------

/// The unknowns of a node of the plain spatial element: (field, derivative).
const PLAIN_LAYOUT: [(Field, u8); 6] = [
    (Field::U, 0),
    (Field::V, 0),
    (Field::V, 1),
    (Field::W, 0),
    (Field::W, 1),
    (Field::Phi, 0),
];

/// The unknowns of a node of the cubic-axial spatial element.
const CUBIC_AXIAL_LAYOUT: [(Field, u8); 8] = [
    (Field::U, 0),
    (Field::U, 1),
    (Field::V, 0),
    (Field::V, 1),
    (Field::W, 0),
    (Field::W, 1),
    (Field::Phi, 0),
    (Field::Phi, 1),
];

/// Largest number of element unknowns (cubic-axial: 2 × 8).
const MAX_NDOF: usize = 16;

/// The strain energy, its gradient and its Hessian at one state.
#[derive(Clone, Debug, PartialEq)]
pub struct StrainEvaluation {
    /// Strain energy `V = ∫ e dx`, J.
    pub energy: f64,
    /// Strain residual `∂V/∂q`.
    pub residual: Vec<f64>,
    /// Strain tangent `∂²V/∂q²`, row-major `ndof × ndof`.
    pub tangent: Vec<f64>,
}

/// The spatial beam element's strain energy by Gauss quadrature at run
/// time: the independent cross-check of the generated spatial strain
/// kernels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SpatialQuadrature {
    /// Interpolation: plain (linear u and φ) or cubic-axial (all Hermite).
    pub element: ElementKind,
    /// Strain measures: second-order or small-strain.
    pub kinematics: Kinematics,
    /// Model order N: 2, 3, 4 (second-order); 2, 3, 4, 6 (small-strain).
    pub order: u8,
    /// Rotation order p of the measures (the family's default unless
    /// [`SpatialQuadrature::at_rotation_order`]).
    pub rotation_order: u8,
}

impl SpatialQuadrature {
    /// The oracle of a spatial variant.
    ///
    /// # Panics
    /// If `order` is not one of the family's model orders.
    pub fn new(element: ElementKind, kinematics: Kinematics, order: u8) -> Self {
        assert!(
            orders(kinematics).contains(&order),
            "model order {order} is not one of {:?} of {kinematics:?}",
            orders(kinematics)
        );
        Self {
            element,
            kinematics,
            order,
            rotation_order: kinematics.default_rotation_order(),
        }
    }

    /// The same oracle with the measures at rotation order `p`.
    pub fn at_rotation_order(self, p: u8) -> Self {
        Self {
            rotation_order: p,
            ..self
        }
    }

    /// The unknowns of one node, in order: (field, derivative), derivative 0
    /// the value and 1 the axial slope.
    pub fn layout(&self) -> &'static [(Field, u8)] {
        match self.element {
            ElementKind::Plain => &PLAIN_LAYOUT,
            ElementKind::CubicAxial => &CUBIC_AXIAL_LAYOUT,
        }
    }

    /// Number of element unknowns: 12 (plain) or 16 (cubic-axial).
    pub fn ndof(&self) -> usize {
        2 * self.layout().len()
    }

    /// Strain energy `V = ∫ e dx` at q.
    pub fn strain_energy(&self, e: &ElementInputs, q: &[f64]) -> f64 {
        self.strain(e, q).energy
    }

    /// Strain energy, residual `∂V/∂q` and tangent `∂²V/∂q²` at q.
    ///
    /// # Panics
    /// If `q` does not have [`SpatialQuadrature::ndof`] entries.
    pub fn strain(&self, e: &ElementInputs, q: &[f64]) -> StrainEvaluation {
        self.strain_with(&gauss_legendre(GAUSS_POINTS), e, q)
    }

    /// Rows `B_k` with `m_k = B_k · q` at ξ: `f' = Σ N_ξ q / l`,
    /// `f'' = Σ N_ξξ q / l²` for u, v, w, and `φ = Σ N q`, `φ' = Σ N_ξ q / l`.
    fn rows(&self, xi: f64, l: f64) -> [[f64; MAX_NDOF]; QUANTITIES] {
        let layout = self.layout();
        let mut b = [[0.0; MAX_NDOF]; QUANTITIES];
        for j in 0..self.ndof() {
            let node = j / layout.len();
            let (field, derivative) = layout[j % layout.len()];
            let cubic = layout.iter().any(|&(f, d)| f == field && d == 1);
            let [n, n_xi, n_xixi] = shape(cubic, node, derivative, xi, l);
            let (first, second) = (n_xi / l, n_xixi / (l * l));
            match field {
                Field::U => {
                    b[0][j] = first;
                    b[1][j] = second;
                }
                Field::V => {
                    b[2][j] = first;
                    b[3][j] = second;
                }
                Field::W => {
                    b[4][j] = first;
                    b[5][j] = second;
                }
                Field::Phi => {
                    b[6][j] = n;
                    b[7][j] = first;
                }
            }
        }
        b
    }

    fn strain_with(&self, rule: &[(f64, f64)], e: &ElementInputs, q: &[f64]) -> StrainEvaluation {
        let n = self.ndof();
        assert_eq!(q.len(), n, "the state has {} entries, not {n}", q.len());
        let mut out = StrainEvaluation {
            energy: 0.0,
            residual: vec![0.0; n],
            tangent: vec![0.0; n * n],
        };
        for &(xi, weight) in rule {
            let b = self.rows(xi, e.l);
            let m: [f64; QUANTITIES] =
                std::array::from_fn(|k| (0..n).map(|j| b[k][j] * q[j]).sum());
            let d = strain_density_at(
                self.kinematics,
                self.rotation_order,
                self.order,
                &e.section,
                &m,
            );
            let wl = weight * e.l;
            out.energy += wl * d.v;
            // hb = H B (8 × n).
            let mut hb = [[0.0; MAX_NDOF]; QUANTITIES];
            for k in 0..QUANTITIES {
                for j in 0..n {
                    hb[k][j] = (0..QUANTITIES).map(|s| d.h[k][s] * b[s][j]).sum();
                }
            }
            for i in 0..n {
                out.residual[i] += wl * (0..QUANTITIES).map(|k| d.g[k] * b[k][i]).sum::<f64>();
                for j in 0..n {
                    out.tangent[i * n + j] +=
                        wl * (0..QUANTITIES).map(|k| b[k][i] * hb[k][j]).sum::<f64>();
                }
            }
        }
        out
    }
}

/// `[N, N_ξ, N_ξξ]` of the shape function of a nodal unknown at ξ: for a
/// linear (Lagrange) field `1 − ξ` or `ξ`; for a cubic (Hermite) field the
/// value functions `1 − 3ξ² + 2ξ³`, `3ξ² − 2ξ³` and the slope functions
/// `l(ξ − 2ξ² + ξ³)`, `l(−ξ² + ξ³)`.
fn shape(cubic: bool, node: usize, derivative: u8, xi: f64, l: f64) -> [f64; 3] {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    match (cubic, node, derivative) {
        (false, 0, 0) => [1.0 - xi, -1.0, 0.0],
        (false, 1, 0) => [xi, 1.0, 0.0],
        (true, 0, 0) => [
            1.0 - 3.0 * x2 + 2.0 * x3,
            6.0 * x2 - 6.0 * xi,
            12.0 * xi - 6.0,
        ],
        (true, 0, 1) => [
            l * (xi - 2.0 * x2 + x3),
            l * (1.0 - 4.0 * xi + 3.0 * x2),
            l * (6.0 * xi - 4.0),
        ],
        (true, 1, 0) => [3.0 * x2 - 2.0 * x3, 6.0 * xi - 6.0 * x2, 6.0 - 12.0 * xi],
        (true, 1, 1) => [
            l * (x3 - x2),
            l * (3.0 * x2 - 2.0 * xi),
            l * (6.0 * xi - 2.0),
        ],
        _ => panic!("no shape function for node {node}, derivative {derivative}, cubic {cubic}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::support::{Rng, max_abs, max_diff, random_inputs};

    const ELEMENTS: [ElementKind; 2] = [ElementKind::Plain, ElementKind::CubicAxial];
    const FAMILIES: [Kinematics; 2] = [Kinematics::SmallStrain, Kinematics::SecondOrder];

    fn section(rng: &mut Rng) -> Section {
        random_inputs(rng).section
    }

    /// A polynomial in a graded scale t, truncated above degree 3.
    #[derive(Clone, Copy, Debug)]
    struct Graded([f64; 4]);

    impl Graded {
        fn at(x: f64, grade: usize) -> Self {
            let mut c = [0.0; 4];
            c[grade] = x;
            Graded(c)
        }
        fn one() -> Self {
            Graded::at(1.0, 0)
        }
        fn add(self, o: Graded) -> Graded {
            Graded(std::array::from_fn(|k| self.0[k] + o.0[k]))
        }
        fn scale(self, s: f64) -> Graded {
            Graded(self.0.map(|x| s * x))
        }
        fn sub(self, o: Graded) -> Graded {
            self.add(o.scale(-1.0))
        }
        fn mul(self, o: Graded) -> Graded {
            Graded(std::array::from_fn(|k| {
                (0..=k).map(|i| self.0[i] * o.0[k - i]).sum()
            }))
        }
        /// `1/self`, for a nonzero constant part.
        fn inv(self) -> Graded {
            let mut c = [0.0; 4];
            c[0] = 1.0 / self.0[0];
            for k in 1..4 {
                c[k] = -(1..=k).map(|j| self.0[j] * c[k - j]).sum::<f64>() / self.0[0];
            }
            Graded(c)
        }
        fn value(self) -> f64 {
            self.0.iter().sum()
        }
    }

    /// Source: the derivation of the small-strain measures (the brief of
    /// the spatial element, after FORMULATION.md section 2a): the section
    /// frame is the smallest rotation taking e_x to the tangent, then the
    /// twist φ; with `n = r' × r''`, `r' = (1 + u', v', w')`, `ρ = |r'|`,
    /// `κ^R = (−n_x/(ρ(ρ + r'_x)), n_y/ρ² − v'n_x/(ρ²(ρ + r'_x)),
    /// n_z/ρ² − w'n_x/(ρ²(ρ + r'_x)))`, `κ_x = φ' + κ^R_x`,
    /// `κ_y = cos φ κ^R_y + sin φ κ^R_z`, `κ_z = −sin φ κ^R_y + cos φ κ^R_z`;
    /// `1/ρ² → 1 − 2E`, `ρ → 1 + E`, everything truncated at graded order 3
    /// (u', u'', E count 2; v', w', φ and their derivatives 1), E substituted
    /// last. Evaluated here numerically as graded series at random
    /// quantities and compared with the formulas the oracle is written from.
    #[test]
    fn small_strain_measures_follow_their_derivation() {
        let mut rng = Rng(0x51A7_01A1_0000_0001);
        let mut worst: f64 = 0.0;
        for _ in 0..200 {
            let m: [f64; QUANTITIES] = std::array::from_fn(|_| rng.uniform(-0.4, 0.4));
            let [a, b, c, d, g, h, p, s] = m;
            let green = a + 0.5 * (a * a + c * c + g * g);
            let (a, b) = (Graded::at(a, 2), Graded::at(b, 2));
            let [c, d, g, h, p, s] = [c, d, g, h, p, s].map(|x| Graded::at(x, 1));
            let e = Graded::at(green, 2);
            let r1 = [Graded::one().add(a), c, g];
            let r2 = [b, d, h];
            let n = [
                r1[1].mul(r2[2]).sub(r1[2].mul(r2[1])),
                r1[2].mul(r2[0]).sub(r1[0].mul(r2[2])),
                r1[0].mul(r2[1]).sub(r1[1].mul(r2[0])),
            ];
            let inv_rho2 = Graded::one().sub(e.scale(2.0));
            let rho = Graded::one().add(e);
            let rho_plus = rho.add(r1[0]);
            let den1 = rho.mul(rho_plus).inv();
            let den2 = inv_rho2.mul(rho_plus.inv());
            let kx_r = n[0].mul(den1).scale(-1.0);
            let ky_r = n[1].mul(inv_rho2).sub(c.mul(n[0]).mul(den2));
            let kz_r = n[2].mul(inv_rho2).sub(g.mul(n[0]).mul(den2));
            let cos = Graded::one().sub(p.mul(p).scale(0.5));
            let sin = p.sub(p.mul(p).mul(p).scale(1.0 / 6.0));
            let derived = [
                s.add(kx_r).value(),
                cos.mul(ky_r).add(sin.mul(kz_r)).value(),
                cos.mul(kz_r).sub(sin.mul(ky_r)).value(),
            ];
            let formulas = strain_measures(Kinematics::SmallStrain, &m);
            assert!((formulas[0] - green).abs() < 1e-15);
            for k in 0..3 {
                let err = (derived[k] - formulas[k + 1]).abs();
                worst = worst.max(err);
                assert!(
                    err < 1e-14,
                    "κ[{k}]: derived {} vs formula {}",
                    derived[k],
                    formulas[k + 1]
                );
            }
        }
        eprintln!("small-strain measures vs their derivation: worst {worst:e}");
    }

    /// Source: the definition of the whole energy (no truncation:
    /// small-strain order 6, second-order order 4, equal to
    /// `½EA E² + ½GJ κ_x² + ½EI_y κ_y² + ½EI_z κ_z²` of the measures), and
    /// of the order-N truncation: the homogeneous parts of the whole
    /// density in the field quantities, found here independently of the
    /// series arithmetic by interpolating `e(t m)` at seven values of t (a
    /// polynomial of degree ≤ 6 in t), summed up to degree N.
    #[test]
    fn densities_are_degree_truncations_of_the_whole_energy() {
        let mut rng = Rng(0x51A7_01A1_0000_0002);
        for kinematics in FAMILIES {
            let whole = *orders(kinematics).last().unwrap();
            for _ in 0..20 {
                let sec = section(&mut rng);
                let m: [f64; QUANTITIES] = std::array::from_fn(|_| rng.uniform(-0.5, 0.5));
                let direct = |m: &[f64; QUANTITIES]| {
                    let [eps, kx, ky, kz] = strain_measures(kinematics, m);
                    0.5 * (sec.ea * eps * eps
                        + sec.gj * kx * kx
                        + sec.eiy * ky * ky
                        + sec.eiz * kz * kz)
                };
                let value = strain_density(kinematics, whole, &sec, &m).v;
                assert!((value - direct(&m)).abs() < 1e-14 * direct(&m).abs().max(1e-300));
                let ts: Vec<f64> = (0..7).map(|i| -1.5 + 0.5 * i as f64).collect();
                let vander = nalgebra::DMatrix::from_fn(7, 7, |i, j| ts[i].powi(j as i32));
                let rhs = nalgebra::DVector::from_fn(7, |i, _| direct(&m.map(|x| ts[i] * x)));
                let parts = vander.lu().solve(&rhs).unwrap();
                for &order in orders(kinematics) {
                    let expect: f64 = (0..=usize::from(order)).map(|d| parts[d]).sum();
                    let got = strain_density(kinematics, order, &sec, &m).v;
                    let scale = parts.iter().fold(0.0f64, |s, x| s.max(x.abs()));
                    assert!(
                        (got - expect).abs() < 1e-11 * scale,
                        "{kinematics:?} N = {order}: {got} vs {expect}"
                    );
                }
            }
        }
    }

    /// Source: the definition of the derivatives; central differences of
    /// the density value (gradient) and of the gradient (Hessian).
    #[test]
    fn density_derivatives_are_finite_differences() {
        let mut rng = Rng(0x51A7_01A1_0000_0003);
        for kinematics in FAMILIES {
            for &order in orders(kinematics) {
                let sec = section(&mut rng);
                let m: [f64; QUANTITIES] = std::array::from_fn(|_| rng.uniform(-0.3, 0.3));
                let d = strain_density(kinematics, order, &sec, &m);
                let h = 1e-5;
                for k in 0..QUANTITIES {
                    let (mut mp, mut mm) = (m, m);
                    mp[k] += h;
                    mm[k] -= h;
                    let (dp, dm) = (
                        strain_density(kinematics, order, &sec, &mp),
                        strain_density(kinematics, order, &sec, &mm),
                    );
                    let g = (dp.v - dm.v) / (2.0 * h);
                    assert!((g - d.g[k]).abs() < 1e-8, "{kinematics:?} {order} ∂e/∂m{k}");
                    for j in 0..QUANTITIES {
                        let hk = (dp.g[j] - dm.g[j]) / (2.0 * h);
                        assert!(
                            (hk - d.h[j][k]).abs() < 1e-8,
                            "{kinematics:?} {order} H{j}{k}"
                        );
                    }
                }
            }
        }
    }

    /// Source: the exactness of Gauss rules (n points are exact to degree
    /// 2n − 1): the 10-point rule of the oracle against the 16-point one.
    #[test]
    fn ten_points_equal_sixteen_points() {
        let mut rng = Rng(0x51A7_01A1_0000_0004);
        let fine = gauss_legendre(16);
        for element in ELEMENTS {
            for kinematics in FAMILIES {
                for &order in orders(kinematics) {
                    let el = SpatialQuadrature::new(element, kinematics, order);
                    let e = random_inputs(&mut rng);
                    let q = rng.vec(el.ndof(), 0.3);
                    let (a, b) = (el.strain(&e, &q), el.strain_with(&fine, &e, &q));
                    assert!((a.energy - b.energy).abs() < 1e-14 * b.energy.abs());
                    assert!(max_diff(&a.residual, &b.residual) < 1e-14 * max_abs(&b.residual));
                    assert!(max_diff(&a.tangent, &b.tangent) < 1e-14 * max_abs(&b.tangent));
                }
            }
        }
    }
}
