//! Gauss sums of a strain-energy density that is not a polynomial: the
//! strain kernels of the spatial beam exact in rotation (docs/spatial.md,
//! "Measures exact in rotation").
//!
//! The density `e(m)` depends on the state through eight field quantities
//! `m = [u', u'', v', v'', w', w'', φ, φ']`, each linear in the element
//! unknowns, `m = B(ξ) q`; the generator writes `e`, its gradient and its
//! Hessian in m at one point ([`PointDensity`]), and this module sums them
//! over a Gauss-Legendre rule: `V = l Σ w_g e`, `∂V/∂q = l Σ w_g Bᵀ ∂e/∂m`,
//! `∂²V/∂q² = l Σ w_g Bᵀ (∂²e/∂m²) B`, exact derivatives of the summed
//! energy. B is sparse: each quantity reads the four (or two) unknowns of
//! one field, so the sums run field by field.
//!
//! A [`StrainModel`](crate::StrainModel) returns the residual beyond the
//! linear part; the linear density `½EA u'² + ½EI_z v''² + ½EI_y w''² +
//! ½GJ φ'²` is taken off at each point, which is exactly the generated
//! linear stiffness whenever the rule integrates it exactly (three points
//! or more for the cubic-axial element).

use crate::{ElementInputs, ElementKind, Section};

/// Number of field quantities of the density.
pub const QUANTITIES: usize = 8;

/// Packed upper triangle of a symmetric 8 × 8 matrix, row by row: entry
/// (i, j), i ≤ j, at [`packed`]`(i, j)`.
pub const PACKED: usize = QUANTITIES * (QUANTITIES + 1) / 2;

/// Index of (i, j), `i ≤ j`, in a packed upper triangle.
pub const fn packed(i: usize, j: usize) -> usize {
    i * QUANTITIES - i * (i + 1) / 2 + j
}

/// The generated point kernels of one density.
#[derive(Clone, Copy, Debug)]
pub struct PointDensity {
    /// `e(m)`.
    pub value: fn(&Section, &[f64; QUANTITIES]) -> f64,
    /// `e(m)`, writing `∂e/∂m` into the array.
    pub gradient: fn(&Section, &[f64; QUANTITIES], &mut [f64; QUANTITIES]) -> f64,
    /// `e(m)`, writing `∂e/∂m` and the packed `∂²e/∂m²`.
    pub hessian:
        fn(&Section, &[f64; QUANTITIES], &mut [f64; QUANTITIES], &mut [f64; PACKED]) -> f64,
}

/// Gauss-Legendre points and weights on [0, 1].
pub type Rule = &'static [(f64, f64)];

/// The rules of 3 to 8 points (index n − 3).
pub const RULES: [Rule; 6] = [
    &[
        (0.1127016653792583, 0.2777777777777776),
        (0.5, 0.4444444444444444),
        (0.8872983346207417, 0.2777777777777776),
    ],
    &[
        (0.06943184420297371, 0.17392742256872687),
        (0.33000947820757187, 0.32607257743127305),
        (0.6699905217924281, 0.32607257743127305),
        (0.9305681557970262, 0.17392742256872687),
    ],
    &[
        (0.04691007703066802, 0.1184634425280945),
        (0.23076534494715845, 0.23931433524968324),
        (0.5, 0.28444444444444444),
        (0.7692346550528415, 0.23931433524968324),
        (0.9530899229693319, 0.1184634425280945),
    ],
    &[
        (0.033765242898423975, 0.08566224618958525),
        (0.1693953067668677, 0.1803807865240693),
        (0.3806904069584015, 0.23395696728634552),
        (0.6193095930415985, 0.23395696728634552),
        (0.8306046932331324, 0.1803807865240693),
        (0.966234757101576, 0.08566224618958525),
    ],
    &[
        (0.025446043828620757, 0.06474248308443484),
        (0.12923440720030277, 0.13985269574463835),
        (0.2970774243113014, 0.19091502525255952),
        (0.5, 0.2089795918367347),
        (0.7029225756886985, 0.19091502525255952),
        (0.8707655927996972, 0.13985269574463835),
        (0.9745539561713792, 0.06474248308443484),
    ],
    &[
        (0.019855071751231856, 0.05061426814518809),
        (0.10166676129318658, 0.11119051722668723),
        (0.2372337950418355, 0.1568533229389437),
        (0.4082826787521751, 0.181341891689181),
        (0.591717321247825, 0.181341891689181),
        (0.7627662049581645, 0.1568533229389437),
        (0.8983332387068135, 0.11119051722668723),
        (0.9801449282487682, 0.05061426814518809),
    ],
];

/// The Gauss-Legendre rule of `n` points, 3 ≤ n ≤ 8.
pub fn rule(n: usize) -> Rule {
    assert!((3..=8).contains(&n), "a rule of 3 to 8 points, not {n}");
    RULES[n - 3]
}

/// Points of the rule the strain models use: six, which integrate the
/// degree-10 planar small-strain energy of the cubic-axial element exactly
/// (so that a spatial element bent in a plane is the planar one to
/// round-off) and leave a quadrature error of the non-polynomial part far
/// below the discretization's (docs/spatial.md).
pub const DEFAULT_POINTS: usize = 6;

/// The unknowns of one field in an element: their indices and shape
/// polynomials `Σ c_k ξ^k`, a slope unknown's carrying the factor l.
#[derive(Clone, Copy, Debug)]
struct FieldShape {
    count: usize,
    dofs: [usize; 4],
    shapes: [[f64; 4]; 4],
    slope: [bool; 4],
    /// Axial derivative of the field's first quantity: 1 for u, v, w
    /// (u', u''), 0 for φ (φ, φ').
    first: i32,
}

const H1: [f64; 4] = [1.0, 0.0, -3.0, 2.0];
const H2: [f64; 4] = [0.0, 1.0, -2.0, 1.0];
const H3: [f64; 4] = [0.0, 0.0, 3.0, -2.0];
const H4: [f64; 4] = [0.0, 0.0, -1.0, 1.0];
const LA: [f64; 4] = [1.0, -1.0, 0.0, 0.0];
const LB: [f64; 4] = [0.0, 1.0, 0.0, 0.0];
const Z: [f64; 4] = [0.0; 4];

const fn hermite(first_dof: usize, stride: usize, first: i32) -> FieldShape {
    FieldShape {
        count: 4,
        dofs: [
            first_dof,
            first_dof + 1,
            first_dof + stride,
            first_dof + stride + 1,
        ],
        shapes: [H1, H2, H3, H4],
        slope: [false, true, false, true],
        first,
    }
}

const fn linear(first_dof: usize, stride: usize, first: i32) -> FieldShape {
    FieldShape {
        count: 2,
        dofs: [first_dof, first_dof + stride, 0, 0],
        shapes: [LA, LB, Z, Z],
        slope: [false; 4],
        first,
    }
}

/// Cubic-axial, per node `[u, u_x, v, v_x, w, w_x, φ, φ_x]`.
const CUBIC_AXIAL: [FieldShape; 4] = [
    hermite(0, 8, 1),
    hermite(2, 8, 1),
    hermite(4, 8, 1),
    hermite(6, 8, 0),
];

/// Plain, per node `[u, v, v_x, w, w_x, φ]`: u and φ linear.
const PLAIN: [FieldShape; 4] = [
    linear(0, 6, 1),
    hermite(1, 6, 1),
    hermite(3, 6, 1),
    linear(5, 6, 0),
];

fn shapes(kind: ElementKind) -> &'static [FieldShape; 4] {
    match kind {
        ElementKind::CubicAxial => &CUBIC_AXIAL,
        ElementKind::Plain => &PLAIN,
    }
}

/// The d-th ξ-derivative of `Σ c_k ξ^k`.
const fn poly(c: &[f64; 4], d: i32, xi: f64) -> f64 {
    match d {
        0 => c[0] + xi * (c[1] + xi * (c[2] + xi * c[3])),
        1 => c[1] + xi * (2.0 * c[2] + 3.0 * c[3] * xi),
        2 => 2.0 * c[2] + 6.0 * c[3] * xi,
        3 => 6.0 * c[3],
        _ => 0.0,
    }
}

/// The rows of an element of unit length at the points of a rule of P
/// points: `rows[p][f][s][a]` is `φ_a^(d)(ξ_p)`, d = `first_f + s`, the
/// coefficient of field f's a-th unknown in its quantity s before the
/// length's factor `l^(slope_a − d)`; computed at compile time.
struct Table<const P: usize> {
    rows: [[[[f64; 4]; 2]; 4]; P],
    weights: [f64; P],
}

const fn table<const P: usize>(fields: &[FieldShape; 4]) -> Table<P> {
    let rule = RULES[P - 3];
    let mut rows = [[[[0.0; 4]; 2]; 4]; P];
    let mut weights = [0.0; P];
    let mut p = 0;
    while p < P {
        let (xi, w) = rule[p];
        weights[p] = w;
        let mut f = 0;
        while f < 4 {
            let mut s = 0;
            while s < 2 {
                let mut a = 0;
                while a < fields[f].count {
                    rows[p][f][s][a] = poly(&fields[f].shapes[a], fields[f].first + s as i32, xi);
                    a += 1;
                }
                s += 1;
            }
            f += 1;
        }
        p += 1;
    }
    Table { rows, weights }
}

/// The tables of both interpolations at P points.
struct Tables<const P: usize>;

impl<const P: usize> Tables<P> {
    const CUBIC_AXIAL: Table<P> = table(&CUBIC_AXIAL);
    const PLAIN: Table<P> = table(&PLAIN);

    const fn of(kind: ElementKind) -> &'static Table<P> {
        match kind {
            ElementKind::CubicAxial => &Self::CUBIC_AXIAL,
            ElementKind::Plain => &Self::PLAIN,
        }
    }
}

/// What one element call needs besides the tables: the length factors of
/// the rows `l^(slope_a − d)` and the unknowns gathered field by field
/// (zero in a padded place).
struct Gathered {
    factors: [[[f64; 4]; 2]; 4],
    q: [[f64; 4]; 4],
}

impl Gathered {
    fn new(fields: &[FieldShape; 4], l: f64, q: &[f64]) -> Self {
        let inv = 1.0 / l;
        // l^k for k = −2 … 1.
        let powers = [inv * inv, inv, 1.0, l];
        let mut factors = [[[0.0; 4]; 2]; 4];
        let mut gathered = [[0.0; 4]; 4];
        for (f, shape) in fields.iter().enumerate() {
            for a in 0..shape.count {
                gathered[f][a] = q[shape.dofs[a]];
                for (s, row) in factors[f].iter_mut().enumerate() {
                    let k = i32::from(shape.slope[a]) - shape.first - s as i32;
                    row[a] = powers[(k + 2) as usize];
                }
            }
        }
        Gathered {
            factors,
            q: gathered,
        }
    }

    /// The rows at one point of the table, with their length factors.
    #[inline(always)]
    fn rows(&self, unit: &[[[f64; 4]; 2]; 4]) -> [[[f64; 4]; 2]; 4] {
        let mut b = [[[0.0; 4]; 2]; 4];
        for f in 0..4 {
            for s in 0..2 {
                for a in 0..4 {
                    b[f][s][a] = unit[f][s][a] * self.factors[f][s][a];
                }
            }
        }
        b
    }

    /// The field quantities `m = B q` at rows b.
    #[inline(always)]
    fn quantities(&self, b: &[[[f64; 4]; 2]; 4]) -> [f64; QUANTITIES] {
        let mut m = [0.0; QUANTITIES];
        for f in 0..4 {
            for s in 0..2 {
                let row = &b[f][s];
                let q = &self.q[f];
                m[2 * f + s] = row[0] * q[0] + row[1] * q[1] + row[2] * q[2] + row[3] * q[3];
            }
        }
        m
    }
}

/// `B` at one point, field by field: `rows[f][s][a]` is the coefficient of
/// field f's a-th unknown in its quantity s (`m[2f + s]`), at any ξ: the
/// energy and the energy flow read them at the rule's points and at the
/// element's ends (the tangent and the residual use the tables).
struct Rows {
    b: [[[f64; 4]; 2]; 4],
}

impl Rows {
    fn at(fields: &[FieldShape; 4], l: f64, xi: f64) -> Self {
        let mut b = [[[0.0; 4]; 2]; 4];
        let inv = 1.0 / l;
        let scales = [1.0, inv, inv * inv];
        for (f, shape) in fields.iter().enumerate() {
            for (s, row) in b[f].iter_mut().enumerate() {
                let d = shape.first + s as i32;
                let scale = scales[d as usize];
                for a in 0..shape.count {
                    let lift = if shape.slope[a] { l } else { 1.0 };
                    row[a] = poly(&shape.shapes[a], d, xi) * scale * lift;
                }
            }
        }
        Rows { b }
    }

    fn quantities(&self, fields: &[FieldShape; 4], q: &[f64]) -> [f64; QUANTITIES] {
        let mut m = [0.0; QUANTITIES];
        for (f, shape) in fields.iter().enumerate() {
            for s in 0..2 {
                m[2 * f + s] = (0..shape.count)
                    .map(|a| self.b[f][s][a] * q[shape.dofs[a]])
                    .sum();
            }
        }
        m
    }
}

/// Takes the linear density's gradient `diag(EA, 0, 0, EI_z, 0, EI_y, 0,
/// GJ) m` off `g`.
fn without_linear_gradient(s: &Section, m: &[f64; QUANTITIES], g: &mut [f64; QUANTITIES]) {
    g[0] -= s.ea * m[0];
    g[3] -= s.eiz * m[3];
    g[5] -= s.eiy * m[5];
    g[7] -= s.gj * m[7];
}

/// Strain energy `V = l Σ w_g e(B q)` of an element.
pub fn strain_energy(
    kind: ElementKind,
    rule: Rule,
    d: &PointDensity,
    e: &ElementInputs,
    q: &[f64],
) -> f64 {
    let fields = shapes(kind);
    let v: f64 = rule
        .iter()
        .map(|&(xi, w)| w * (d.value)(&e.section, &Rows::at(fields, e.l, xi).quantities(fields, q)))
        .sum();
    v * e.l
}

/// Adds the strain residual beyond the linear part, `∂V/∂q − K q`, summed
/// over the Gauss-Legendre rule of P points.
pub fn strain_nonlinear_residual<const P: usize>(
    kind: ElementKind,
    d: &PointDensity,
    e: &ElementInputs,
    q: &[f64],
    r: &mut [f64],
) {
    let fields = shapes(kind);
    let table = Tables::<P>::of(kind);
    let gathered = Gathered::new(fields, e.l, q);
    let s = &e.section;
    let mut residual = [[0.0; 4]; 4];
    for p in 0..P {
        let b = gathered.rows(&table.rows[p]);
        let m = gathered.quantities(&b);
        let mut g = [0.0; QUANTITIES];
        (d.gradient)(s, &m, &mut g);
        without_linear_gradient(s, &m, &mut g);
        let wl = table.weights[p] * e.l;
        for f in 0..4 {
            let (g0, g1) = (wl * g[2 * f], wl * g[2 * f + 1]);
            for a in 0..4 {
                residual[f][a] += b[f][0][a] * g0 + b[f][1][a] * g1;
            }
        }
    }
    for (f, shape) in fields.iter().enumerate() {
        for a in 0..shape.count {
            r[shape.dofs[a]] += residual[f][a];
        }
    }
}

/// Adds the strain residual beyond the linear part, `∂V/∂q − K q`, and its
/// tangent `∂²V/∂q² − K` (row-major, `n × n` with n = `q.len()`), summed
/// over the Gauss-Legendre rule of P points.
///
/// Per point, the tangent is summed field pair by field pair: the 4 × 4
/// block of fields f, g is `B_fᵀ H_fg B_g` with `B_f` the field's 2 × 4
/// rows and `H_fg` the 2 × 2 block of the density's Hessian; the ten blocks
/// of the upper triangle are scattered (and mirrored) once at the end. A
/// field of two unknowns (the plain element's u and φ) is padded with zero
/// rows.
pub fn strain_nonlinear<const P: usize>(
    kind: ElementKind,
    d: &PointDensity,
    e: &ElementInputs,
    q: &[f64],
    r: &mut [f64],
    k: &mut [f64],
) {
    let fields = shapes(kind);
    let table = Tables::<P>::of(kind);
    let n = q.len();
    assert!(r.len() == n && k.len() == n * n && n <= 16);
    let gathered = Gathered::new(fields, e.l, q);
    let s = &e.section;
    let mut blocks = [[[[0.0; 4]; 4]; 4]; 4];
    let mut residual = [[0.0; 4]; 4];
    for p in 0..P {
        let b = gathered.rows(&table.rows[p]);
        let m = gathered.quantities(&b);
        let (mut g, mut packed_h) = ([0.0; QUANTITIES], [0.0; PACKED]);
        (d.hessian)(s, &m, &mut g, &mut packed_h);
        without_linear_gradient(s, &m, &mut g);
        packed_h[packed(0, 0)] -= s.ea;
        packed_h[packed(3, 3)] -= s.eiz;
        packed_h[packed(5, 5)] -= s.eiy;
        packed_h[packed(7, 7)] -= s.gj;
        let wl = table.weights[p] * e.l;
        let mut h = [[0.0; QUANTITIES]; QUANTITIES];
        for i in 0..QUANTITIES {
            for j in i..QUANTITIES {
                let v = wl * packed_h[packed(i, j)];
                h[i][j] = v;
                h[j][i] = v;
            }
        }
        for f in 0..4 {
            let [b0, b1] = b[f];
            let (g0, g1) = (wl * g[2 * f], wl * g[2 * f + 1]);
            for a in 0..4 {
                residual[f][a] += b0[a] * g0 + b1[a] * g1;
            }
            for f2 in f..4 {
                let [c0, c1] = b[f2];
                let (h00, h01) = (h[2 * f][2 * f2], h[2 * f][2 * f2 + 1]);
                let (h10, h11) = (h[2 * f + 1][2 * f2], h[2 * f + 1][2 * f2 + 1]);
                let block = &mut blocks[f][f2];
                for a in 0..4 {
                    let t0 = b0[a] * h00 + b1[a] * h10;
                    let t1 = b0[a] * h01 + b1[a] * h11;
                    for bb in 0..4 {
                        block[a][bb] += t0 * c0[bb] + t1 * c1[bb];
                    }
                }
            }
        }
    }
    for (f, shape) in fields.iter().enumerate() {
        for a in 0..shape.count {
            r[shape.dofs[a]] += residual[f][a];
        }
        for (f2, shape2) in fields.iter().enumerate().skip(f) {
            for a in 0..shape.count {
                let i = shape.dofs[a];
                for b in 0..shape2.count {
                    // A diagonal block is symmetric: its upper triangle,
                    // mirrored, so that the tangent is symmetric exactly.
                    if f2 == f && b < a {
                        continue;
                    }
                    let j = shape2.dofs[b];
                    let v = blocks[f][f2][a][b];
                    k[i * n + j] += v;
                    if i != j {
                        k[j * n + i] += v;
                    }
                }
            }
        }
    }
}

/// Adds the strain parts of the energy flowing into a sliding,
/// length-variable element (see [`EnergyFlow`](crate::EnergyFlow)):
/// `out[0] += P_U = ∫ ∂e/∂m · δm dx` with the transport rate of the field
/// quantities at frozen unknowns `δm = (∂B/∂ξ (ξ_t + V/l) + ∂B/∂l l̇) q`,
/// `ξ_t = −(ẋ_a + ξ l̇)/l`, and `out[1] += e(0)(V − ẋ_a) − e(1)(V − ẋ_a − l̇)`.
/// For a row `φ^(d)(ξ) l^(s−d)`: `∂B/∂ξ = φ^(d+1) l^(s−d)`, `∂B/∂l =
/// (s − d) φ^(d) l^(s−d−1)`.
pub fn strain_energy_flow(
    kind: ElementKind,
    rule: Rule,
    d: &PointDensity,
    e: &ElementInputs,
    q: &[f64],
    out: &mut [f64],
) {
    let fields = shapes(kind);
    let (l, fl) = (e.l, &e.flow);
    let mut power = 0.0;
    for &(xi, w) in rule {
        let m = Rows::at(fields, l, xi).quantities(fields, q);
        let mut g = [0.0; QUANTITIES];
        (d.gradient)(&e.section, &m, &mut g);
        let xi_t = -(fl.x_a_dot + xi * fl.l_dot) / l;
        let mut rate = [0.0; QUANTITIES];
        for (f, shape) in fields.iter().enumerate() {
            for s in 0..2 {
                let order = shape.first + s as i32;
                for a in 0..shape.count {
                    let sl = i32::from(shape.slope[a]);
                    let c = &shape.shapes[a];
                    let b_xi = poly(c, order + 1, xi) * l.powi(sl - order);
                    let b_l = f64::from(sl - order) * poly(c, order, xi) * l.powi(sl - order - 1);
                    rate[2 * f + s] +=
                        (b_xi * (xi_t + fl.v / l) + b_l * fl.l_dot) * q[shape.dofs[a]];
                }
            }
        }
        power += w * l * g.iter().zip(&rate).map(|(a, b)| a * b).sum::<f64>();
    }
    let at = |xi: f64| (d.value)(&e.section, &Rows::at(fields, l, xi).quantities(fields, q));
    out[0] += power;
    out[1] += at(0.0) * (fl.v - fl.x_a_dot) - at(1.0) * (fl.v - fl.x_a_dot - fl.l_dot);
}
