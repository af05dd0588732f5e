//! The geometrically exact spatial beam element (`fields = xyz`: u, v, w
//! and the twist φ): the reference against which the model error of the
//! generated spatial measure families is measured, as [`super::exact`] is
//! for the planar ones.
//!
//! Kinematics with no truncation (docs/spatial.md, "Measures"): with
//! `r' = (1 + u', v', w')`, `r'' = (u'', v'', w'')`, `n = r' × r''`,
//! `ρ = |r'|`, the section frame `Λ = R(t) R_x(φ)` (R(t) the smallest
//! rotation taking e_x to the tangent `t = r'/ρ`, then the twist φ) has the
//! curvature `axial(ΛᵀΛ')`, exactly
//!
//! ```text
//! κ^R = (−n_x/(ρ(ρ + r'_x)),  n_y/ρ² − v' n_x/(ρ²(ρ + r'_x)),  n_z/ρ² − w' n_x/(ρ²(ρ + r'_x)))
//! κ_x = φ' + κ^R_x,  κ_y = cos φ κ^R_y + sin φ κ^R_z,  κ_z = −sin φ κ^R_y + cos φ κ^R_z
//! ```
//!
//! (the unit test `curvature_is_that_of_the_section_frame` rebuilds it from
//! the frame by differences along a curve). The axial strain is the
//! **engineering strain** `ε = |r'| − 1`, as in the planar exact element
//! ([`super::exact`]): so that the spatial exact model of a planar problem
//! is the planar exact model (unit test
//! `restricted_to_a_plane_it_is_the_planar_exact_element`). The
//! small-strain family's material law is Green's `E = ½(|r'|² − 1) =
//! ε + ½ε²` instead; the two energies `½EA ε²` and `½EA E²` differ by the
//! relative amount ε, ~1e-6 in the slender runs of the tests (EA L²/EI =
//! 1e6), far below the model errors measured against this element.
//!
//! The energy density `e = ½EA ε² + ½GJ κ_x² + ½EI_y κ_y² + ½EI_z κ_z²` is
//! evaluated with forward differentiation to second order in the eight
//! field quantities `m = [u', u'', v', v'', w', w'', φ, φ']` (the [`Jet8`]
//! of [`super::quadrature_spatial`], with the arithmetic, square root, sine
//! and cosine here) and integrated by Gauss-Legendre quadrature with
//! [`DEFAULT_POINTS`] points; the field quantities are linear in the
//! unknowns (`m = B q`), so `∂V/∂q = ∫ Bᵀ ∂e/∂m dx` and
//! `∂²V/∂q² = ∫ Bᵀ (∂²e/∂m²) B dx` exactly.
//!
//! Interpolation as everywhere in the project (docs/spatial.md,
//! "Unknowns"): cubic-axial per node `[u, u_x, v, v_x, w, w_x, φ, φ_x]`,
//! all cubic Hermite; plain per node `[u, v, v_x, w, w_x, φ]`, u and φ
//! linear.
//!
//! As runtime variants, [`ExactXyzCubicAxial`] and [`ExactXyzPlain`] are
//! the generated element types with this strain model ([`StrainModel`]):
//! every part but the strain energy (mass, the reference motion and flow
//! terms with the twist's polar inertia and the optional rotary inertia,
//! kinetic energy, point masses, shape functions, the unknowns' metadata)
//! is the generated element's, which is the same for every strain model of
//! that element — so the difference of two runs is the model error of the
//! strain measures alone. The generated element adds its linear stiffness
//! `K q` to the strain model's `r_nl`; the strain model here returns
//! `∂V/∂q − K q` with that same generated K, so the total strain residual
//! and tangent the runtime sees are this module's to round-off, whatever K
//! is (the unit test `linear_stiffness_is_the_generated_one` shows they
//! are also equal).

use std::ops::{Add, Div, Mul, Neg, Sub};
use std::sync::OnceLock;

use flexbeam_generated::xyz_cubic_axial::XyzCubicAxial;
use flexbeam_generated::xyz_plain::XyzPlain;
use flexbeam_generated::{ElementInputs, ElementKind, Kinematics, Section, StrainModel};

use super::exact_variants::EXACT_ORDER;
use super::quadrature_spatial::{Jet8, QUANTITIES};
use crate::numerics::gauss_legendre;

/// Gauss points per element of [`ExactSpatialElement::new`]: energy,
/// residual and tangent equal those of 32 points to round-off for elements
/// rotated by up to a radian whose slopes vary by up to 0.1 within the
/// element (unit test `sixteen_points_are_converged`, which also shows
/// the loss for more strongly bent elements).
pub const DEFAULT_POINTS: usize = 16;

/// Largest number of element unknowns (the cubic-axial element, 2 × 8).
pub const MAX_NDOF: usize = 16;

// ---------------------------------------------------------------------------
// Numbers: plain values and second-order jets
// ---------------------------------------------------------------------------

/// The arithmetic the exact measures need, for plain values (`f64`) and for
/// values with their gradient and Hessian ([`Ad`]).
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A constant.
    fn constant(x: f64) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
}

impl Scalar for f64 {
    fn constant(x: f64) -> Self {
        x
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
}

/// A [`Jet8`] (value, gradient and Hessian in the eight field quantities)
/// with the arithmetic of second-order forward differentiation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ad(pub Jet8);

impl Ad {
    /// The field quantity `m_k` at the value `v`.
    pub fn variable(v: f64, k: usize) -> Self {
        Ad(Jet8::variable(v, k))
    }

    /// `f(self)` from `f`, `f'` and `f''` at the value.
    fn chain(self, f: f64, d1: f64, d2: f64) -> Ad {
        let a = &self.0;
        let mut r = Jet8::ZERO;
        r.v = f;
        for i in 0..QUANTITIES {
            r.g[i] = d1 * a.g[i];
            for j in 0..QUANTITIES {
                r.h[i][j] = d1 * a.h[i][j] + d2 * a.g[i] * a.g[j];
            }
        }
        Ad(r)
    }

    fn recip(self) -> Ad {
        let r = 1.0 / self.0.v;
        self.chain(r, -r * r, 2.0 * r * r * r)
    }

    fn combine(self, o: Ad, s: f64) -> Ad {
        let (a, b) = (&self.0, &o.0);
        let mut r = Jet8::ZERO;
        r.v = a.v + s * b.v;
        for i in 0..QUANTITIES {
            r.g[i] = a.g[i] + s * b.g[i];
            for j in 0..QUANTITIES {
                r.h[i][j] = a.h[i][j] + s * b.h[i][j];
            }
        }
        Ad(r)
    }
}

impl Add for Ad {
    type Output = Ad;
    fn add(self, o: Ad) -> Ad {
        self.combine(o, 1.0)
    }
}

impl Sub for Ad {
    type Output = Ad;
    fn sub(self, o: Ad) -> Ad {
        self.combine(o, -1.0)
    }
}

impl Neg for Ad {
    type Output = Ad;
    fn neg(self) -> Ad {
        self.chain(-self.0.v, -1.0, 0.0)
    }
}

impl Mul for Ad {
    type Output = Ad;
    fn mul(self, o: Ad) -> Ad {
        let (a, b) = (&self.0, &o.0);
        let mut r = Jet8::ZERO;
        r.v = a.v * b.v;
        for i in 0..QUANTITIES {
            r.g[i] = a.g[i] * b.v + a.v * b.g[i];
            for j in 0..QUANTITIES {
                r.h[i][j] = a.h[i][j] * b.v + a.g[i] * b.g[j] + a.g[j] * b.g[i] + a.v * b.h[i][j];
            }
        }
        Ad(r)
    }
}

impl Div for Ad {
    type Output = Ad;
    fn div(self, o: Ad) -> Ad {
        Mul::mul(self, o.recip())
    }
}

impl Scalar for Ad {
    fn constant(x: f64) -> Self {
        let mut j = Jet8::ZERO;
        j.v = x;
        Ad(j)
    }
    fn sqrt(self) -> Self {
        let s = self.0.v.sqrt();
        self.chain(s, 0.5 / s, -0.25 / (s * self.0.v))
    }
    fn sin(self) -> Self {
        let (s, c) = self.0.v.sin_cos();
        self.chain(s, c, -s)
    }
    fn cos(self) -> Self {
        let (s, c) = self.0.v.sin_cos();
        self.chain(c, -s, -c)
    }
}

// ---------------------------------------------------------------------------
// Measures and density
// ---------------------------------------------------------------------------

/// The exact strain measures `[ε, κ_x, κ_y, κ_z]` at the field quantities
/// `m = [u', u'', v', v'', w', w'', φ, φ']`: the engineering strain
/// `ε = |r'| − 1` (evaluated as `(2u' + u'² + v'² + w'²)/(1 + |r'|)`, which
/// keeps its relative accuracy at small strain) and the curvature of the
/// section frame (module documentation).
pub fn exact_measures<T: Scalar>(m: &[T; QUANTITIES]) -> [T; 4] {
    let [du, ddu, dv, ddv, dw, ddw, phi, dphi] = *m;
    let one = T::constant(1.0);
    let a = one + du;
    let lateral = dv * dv + dw * dw;
    let sq = a * a + lateral;
    let rho = sq.sqrt();
    let eps = (du * (T::constant(2.0) + du) + lateral) / (one + rho);
    let nx = dv * ddw - dw * ddv;
    let ny = dw * ddu - a * ddw;
    let nz = a * ddv - dv * ddu;
    let c = nx / (rho + a);
    let inv_sq = one / sq;
    let kx = -(c / rho);
    let ky = (ny - dv * c) * inv_sq;
    let kz = (nz - dw * c) * inv_sq;
    let (s, co) = (phi.sin(), phi.cos());
    [eps, dphi + kx, co * ky + s * kz, co * kz - s * ky]
}

/// The small-strain measures exact in rotation `[E, κ_x, κ_y, κ_z]` of the
/// generated default spatial variants (docs/spatial.md, "Measures exact in
/// rotation"), typed in here from their definition: Green's strain
/// `E = ½(|r'|² − 1)` and the curvature of the section frame with its
/// factor `1/|r'|² = 1/(1 + 2E)` expanded to first order in E, the
/// correction taken with the leading part of the numerator, as the planar
/// small-strain measures do: `κ^R = ρ²κ^R_exact − 2E (−½n_x, −w'', v'')`.
pub fn small_strain_measures<T: Scalar>(m: &[T; QUANTITIES]) -> [T; 4] {
    let [du, ddu, dv, ddv, dw, ddw, phi, dphi] = *m;
    let one = T::constant(1.0);
    let half = T::constant(0.5);
    let a = one + du;
    let green = du + half * (du * du + dv * dv + dw * dw);
    let rho = (a * a + dv * dv + dw * dw).sqrt();
    let nx = dv * ddw - dw * ddv;
    let ny = dw * ddu - a * ddw;
    let nz = a * ddv - dv * ddu;
    // ρ² κ^R_exact of `exact_measures`, its factor 1/ρ² left out.
    let c = nx / (rho + a);
    let kx = -(c * rho) + green * nx;
    let two_e = T::constant(2.0) * green;
    let ky = ny - dv * c + two_e * ddw;
    let kz = nz - dw * c - two_e * ddv;
    let (s, co) = (phi.sin(), phi.cos());
    [green, dphi + kx, co * ky + s * kz, co * kz - s * ky]
}

/// Which measures an [`ExactSpatialElement`] integrates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpatialMeasures {
    /// [`exact_measures`]: the geometrically exact beam.
    Exact,
    /// [`small_strain_measures`]: the generated default spatial variants.
    SmallStrain,
}

/// The density of `measures`.
pub fn density_of<T: Scalar>(
    measures: SpatialMeasures,
    section: &Section,
    m: &[T; QUANTITIES],
) -> T {
    let [eps, kx, ky, kz] = match measures {
        SpatialMeasures::Exact => exact_measures(m),
        SpatialMeasures::SmallStrain => small_strain_measures(m),
    };
    let k = T::constant;
    k(0.5)
        * (k(section.ea) * eps * eps
            + k(section.gj) * kx * kx
            + k(section.eiy) * ky * ky
            + k(section.eiz) * kz * kz)
}

/// The energy density `e = ½EA ε² + ½GJ κ_x² + ½EI_y κ_y² + ½EI_z κ_z²` of
/// the exact measures.
pub fn exact_density<T: Scalar>(section: &Section, m: &[T; QUANTITIES]) -> T {
    density_of(SpatialMeasures::Exact, section, m)
}

/// The density with its gradient and Hessian in m.
pub fn exact_density_jet(section: &Section, m: &[f64; QUANTITIES]) -> Jet8 {
    density_jet(SpatialMeasures::Exact, section, m)
}

/// The density of `measures` with its gradient and Hessian in m.
pub fn density_jet(measures: SpatialMeasures, section: &Section, m: &[f64; QUANTITIES]) -> Jet8 {
    let vars: [Ad; QUANTITIES] = std::array::from_fn(|k| Ad::variable(m[k], k));
    density_of(measures, section, &vars).0
}

// ---------------------------------------------------------------------------
// The element
// ---------------------------------------------------------------------------

/// One element unknown: its field (0 u, 1 v, 2 w, 3 φ), its shape
/// polynomial `Σ c_k ξ^k` and whether the shape function carries the
/// factor l (a slope unknown).
#[derive(Clone, Copy, Debug)]
struct Unknown {
    field: usize,
    coefficients: [f64; 4],
    slope: bool,
}

const fn unknown(field: usize, coefficients: [f64; 4], slope: bool) -> Unknown {
    Unknown {
        field,
        coefficients,
        slope,
    }
}

/// Linear `1 − ξ`, `ξ`; cubic Hermite `H1 = 1 − 3ξ² + 2ξ³`,
/// `H2 = ξ − 2ξ² + ξ³`, `H3 = 3ξ² − 2ξ³`, `H4 = −ξ² + ξ³`.
const LINEAR_A: [f64; 4] = [1.0, -1.0, 0.0, 0.0];
const LINEAR_B: [f64; 4] = [0.0, 1.0, 0.0, 0.0];
const H1: [f64; 4] = [1.0, 0.0, -3.0, 2.0];
const H2: [f64; 4] = [0.0, 1.0, -2.0, 1.0];
const H3: [f64; 4] = [0.0, 0.0, 3.0, -2.0];
const H4: [f64; 4] = [0.0, 0.0, -1.0, 1.0];

/// Cubic-axial: per node `[u, u_x, v, v_x, w, w_x, φ, φ_x]`.
const CUBIC_AXIAL: [Unknown; 16] = [
    unknown(0, H1, false),
    unknown(0, H2, true),
    unknown(1, H1, false),
    unknown(1, H2, true),
    unknown(2, H1, false),
    unknown(2, H2, true),
    unknown(3, H1, false),
    unknown(3, H2, true),
    unknown(0, H3, false),
    unknown(0, H4, true),
    unknown(1, H3, false),
    unknown(1, H4, true),
    unknown(2, H3, false),
    unknown(2, H4, true),
    unknown(3, H3, false),
    unknown(3, H4, true),
];

/// Plain: per node `[u, v, v_x, w, w_x, φ]`, u and φ linear.
const PLAIN: [Unknown; 12] = [
    unknown(0, LINEAR_A, false),
    unknown(1, H1, false),
    unknown(1, H2, true),
    unknown(2, H1, false),
    unknown(2, H2, true),
    unknown(3, LINEAR_A, false),
    unknown(0, LINEAR_B, false),
    unknown(1, H3, false),
    unknown(1, H4, true),
    unknown(2, H3, false),
    unknown(2, H4, true),
    unknown(3, LINEAR_B, false),
];

/// The field quantities as (field, axial derivative):
/// `[u', u'', v', v'', w', w'', φ, φ']`.
const QUANTITY: [(usize, i32); QUANTITIES] = [
    (0, 1),
    (0, 2),
    (1, 1),
    (1, 2),
    (2, 1),
    (2, 2),
    (3, 0),
    (3, 1),
];

/// The d-th ξ-derivative of `Σ c_k ξ^k`.
fn poly(c: &[f64; 4], d: i32, xi: f64) -> f64 {
    match d {
        0 => c[0] + xi * (c[1] + xi * (c[2] + xi * c[3])),
        1 => c[1] + xi * (2.0 * c[2] + 3.0 * c[3] * xi),
        2 => 2.0 * c[2] + 6.0 * c[3] * xi,
        3 => 6.0 * c[3],
        _ => 0.0,
    }
}

/// Rows `B_k` with `m_k = B_k · q`, one per field quantity.
pub type Rows = [[f64; MAX_NDOF]; QUANTITIES];

/// The spatial element with the exact strain energy.
#[derive(Clone, Debug, PartialEq)]
pub struct ExactSpatialElement {
    element: ElementKind,
    rule: Vec<(f64, f64)>,
    measures: SpatialMeasures,
}

impl ExactSpatialElement {
    /// The element with [`DEFAULT_POINTS`] Gauss points.
    pub fn new(element: ElementKind) -> Self {
        Self::with_points(element, DEFAULT_POINTS)
    }

    /// The element with `points` Gauss points (at least one).
    pub fn with_points(element: ElementKind, points: usize) -> Self {
        ExactSpatialElement {
            element,
            rule: gauss_legendre(points.max(1)),
            measures: SpatialMeasures::Exact,
        }
    }

    /// The element integrating `measures` instead of the exact ones.
    pub fn with_measures(self, measures: SpatialMeasures) -> Self {
        ExactSpatialElement { measures, ..self }
    }

    /// Interpolation.
    pub fn element(&self) -> ElementKind {
        self.element
    }

    fn unknowns(&self) -> &'static [Unknown] {
        match self.element {
            ElementKind::CubicAxial => &CUBIC_AXIAL,
            ElementKind::Plain => &PLAIN,
        }
    }

    /// Number of element unknowns: 16 (cubic-axial) or 12 (plain).
    pub fn ndof(&self) -> usize {
        self.unknowns().len()
    }

    /// The rows of an element of length `l` at ξ: for a field quantity
    /// `f^(d)` (d axial derivatives) and an unknown of shape `l^s φ(ξ)`
    /// (s = 1 for a slope), `B = φ^(d)(ξ) l^(s − d)`.
    pub fn rows(&self, l: f64, xi: f64) -> Rows {
        let mut b = [[0.0; MAX_NDOF]; QUANTITIES];
        for (j, u) in self.unknowns().iter().enumerate() {
            let s = i32::from(u.slope);
            for (k, &(field, d)) in QUANTITY.iter().enumerate() {
                if field == u.field {
                    b[k][j] = poly(&u.coefficients, d, xi) * l.powi(s - d);
                }
            }
        }
        b
    }

    /// The field quantities `[u', u'', v', v'', w', w'', φ, φ']` at ξ.
    pub fn field_quantities(&self, l: f64, xi: f64, q: &[f64]) -> [f64; QUANTITIES] {
        apply(&self.rows(l, xi), q)
    }

    /// Strain energy `V = ∫ e dx` at q.
    pub fn strain_energy(&self, e: &ElementInputs, q: &[f64]) -> f64 {
        debug_assert_eq!(q.len(), self.ndof());
        let v: f64 = self
            .rule
            .iter()
            .map(|&(xi, w)| {
                w * density_of(
                    self.measures,
                    &e.section,
                    &self.field_quantities(e.l, xi, q),
                )
            })
            .sum();
        v * e.l
    }

    /// Adds the strain residual `∂V/∂q` into `r`.
    pub fn add_strain_residual(&self, e: &ElementInputs, q: &[f64], r: &mut [f64]) {
        self.accumulate(e, q, Some(r), None);
    }

    /// Adds the strain tangent `∂²V/∂q²` (row-major) into `k`.
    pub fn add_strain_tangent(&self, e: &ElementInputs, q: &[f64], k: &mut [f64]) {
        self.accumulate(e, q, None, Some(k));
    }

    /// Adds the strain residual and tangent in one pass.
    pub fn add_strain_residual_and_tangent(
        &self,
        e: &ElementInputs,
        q: &[f64],
        r: &mut [f64],
        k: &mut [f64],
    ) {
        self.accumulate(e, q, Some(r), Some(k));
    }

    /// The strain parts of the energy flowing into a sliding,
    /// length-variable element, `(P_U, Φ_U)`, with the conventions of the
    /// planar exact element ([`super::exact::ExactElement::strain_energy_flow`]):
    /// `P_U = ∫ Σ_k ∂e/∂m_k δm_k dx` with the transport rate at frozen
    /// unknowns `δm = (∂B/∂ξ (ξ_t + V/l) + ∂B/∂l l̇) q`,
    /// `ξ_t = −(ẋ_a + ξ l̇)/l`, and `Φ_U = e(0)(V − ẋ_a) − e(1)(V − ẋ_a − l̇)`.
    /// For a row `φ^(d) l^(s−d)`: `∂B/∂ξ = φ^(d+1) l^(s−d)`,
    /// `∂B/∂l = (s − d) φ^(d) l^(s−d−1)`.
    pub fn strain_energy_flow(&self, e: &ElementInputs, q: &[f64]) -> (f64, f64) {
        let (l, fl) = (e.l, &e.flow);
        let mut power = 0.0;
        for &(xi, w) in &self.rule {
            let d = density_jet(self.measures, &e.section, &self.field_quantities(l, xi, q));
            let xi_t = -(fl.x_a_dot + xi * fl.l_dot) / l;
            let mut rate = [0.0; QUANTITIES];
            for (j, u) in self.unknowns().iter().enumerate() {
                let s = i32::from(u.slope);
                for (k, &(field, order)) in QUANTITY.iter().enumerate() {
                    if field == u.field {
                        let c = &u.coefficients;
                        let b_xi = poly(c, order + 1, xi) * l.powi(s - order);
                        let b_l = f64::from(s - order) * poly(c, order, xi) * l.powi(s - order - 1);
                        rate[k] += (b_xi * (xi_t + fl.v / l) + b_l * fl.l_dot) * q[j];
                    }
                }
            }
            power += w * l * (0..QUANTITIES).map(|k| d.g[k] * rate[k]).sum::<f64>();
        }
        let at = |xi: f64| density_of(self.measures, &e.section, &self.field_quantities(l, xi, q));
        let inflow = at(0.0) * (fl.v - fl.x_a_dot) - at(1.0) * (fl.v - fl.x_a_dot - fl.l_dot);
        (power, inflow)
    }

    /// Adds the linear stiffness, the tangent at q = 0, where the density's
    /// Hessian is `diag(EA, 0, 0, EI_z, 0, EI_y, 0, GJ)` in m:
    /// `K = ∫ (EA B_{u'}ᵀB_{u'} + EI_z B_{v''}ᵀB_{v''} + EI_y B_{w''}ᵀB_{w''}
    /// + GJ B_{φ'}ᵀB_{φ'}) dx`.
    pub fn add_linear_stiffness(&self, e: &ElementInputs, k: &mut [f64]) {
        let n = self.ndof();
        let s = &e.section;
        for &(xi, w) in &self.rule {
            let b = self.rows(e.l, xi);
            let wl = w * e.l;
            for i in 0..n {
                for j in 0..n {
                    k[i * n + j] += wl
                        * (s.ea * b[0][i] * b[0][j]
                            + s.eiz * b[3][i] * b[3][j]
                            + s.eiy * b[5][i] * b[5][j]
                            + s.gj * b[7][i] * b[7][j]);
                }
            }
        }
    }

    fn accumulate(
        &self,
        e: &ElementInputs,
        q: &[f64],
        mut r: Option<&mut [f64]>,
        mut k: Option<&mut [f64]>,
    ) {
        let n = self.ndof();
        debug_assert_eq!(q.len(), n);
        for &(xi, w) in &self.rule {
            let b = self.rows(e.l, xi);
            let d = density_jet(self.measures, &e.section, &apply(&b, q));
            let wl = w * e.l;
            if let Some(r) = r.as_deref_mut() {
                for i in 0..n {
                    r[i] += wl * (0..QUANTITIES).map(|a| d.g[a] * b[a][i]).sum::<f64>();
                }
            }
            if let Some(k) = k.as_deref_mut() {
                let mut hb = [[0.0; MAX_NDOF]; QUANTITIES];
                for a in 0..QUANTITIES {
                    for j in 0..n {
                        hb[a][j] = (0..QUANTITIES).map(|c| d.h[a][c] * b[c][j]).sum();
                    }
                }
                for i in 0..n {
                    for j in 0..n {
                        k[i * n + j] +=
                            wl * (0..QUANTITIES).map(|a| b[a][i] * hb[a][j]).sum::<f64>();
                    }
                }
            }
        }
    }
}

/// `B q` for the rows.
fn apply(b: &Rows, q: &[f64]) -> [f64; QUANTITIES] {
    std::array::from_fn(|k| b[k].iter().zip(q).map(|(x, y)| x * y).sum())
}

// ---------------------------------------------------------------------------
// Runtime variants
// ---------------------------------------------------------------------------

/// Declares the exact strain model of one interpolation: a [`StrainModel`]
/// for the generated element type, with the generated linear stiffness
/// `$stiffness` subtracted (module documentation).
macro_rules! exact_strain_model {
    ($(#[$doc:meta])* $name:ident, $element:expr, $stiffness:path) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct $name;

        impl $name {
            /// The shared exact element of this interpolation.
            pub fn element() -> &'static ExactSpatialElement {
                static ELEMENT: OnceLock<ExactSpatialElement> = OnceLock::new();
                ELEMENT.get_or_init(|| ExactSpatialElement::new($element))
            }

            /// The generated linear stiffness K the element type adds.
            fn linear(e: &ElementInputs) -> [f64; MAX_NDOF * MAX_NDOF] {
                let n = Self::element().ndof();
                let mut k = [0.0; MAX_NDOF * MAX_NDOF];
                $stiffness(e, &mut k[..n * n]);
                k
            }
        }

        impl StrainModel for $name {
            // No generated family: the exact measures are the limit both
            // families approximate, small-strain the closer one; ORDER marks
            // the model as exact.
            const KINEMATICS: Kinematics = Kinematics::SmallStrain;
            const ORDER: u8 = EXACT_ORDER;
            const KINEMATIC_ORDER: u8 = EXACT_ORDER;

            fn strain_nonlinear(e: &ElementInputs, q: &[f64], r: &mut [f64], k: &mut [f64]) {
                let n = Self::element().ndof();
                let lin = Self::linear(e);
                Self::element().add_strain_residual_and_tangent(e, q, r, k);
                for i in 0..n {
                    for j in 0..n {
                        r[i] -= lin[i * n + j] * q[j];
                        k[i * n + j] -= lin[i * n + j];
                    }
                }
            }

            fn strain_nonlinear_residual(e: &ElementInputs, q: &[f64], r: &mut [f64]) {
                let n = Self::element().ndof();
                let lin = Self::linear(e);
                Self::element().add_strain_residual(e, q, r);
                for i in 0..n {
                    for j in 0..n {
                        r[i] -= lin[i * n + j] * q[j];
                    }
                }
            }

            fn strain_energy(e: &ElementInputs, q: &[f64]) -> f64 {
                Self::element().strain_energy(e, q)
            }

            fn strain_energy_flow(e: &ElementInputs, q: &[f64], out: &mut [f64]) {
                let (power, inflow) = Self::element().strain_energy_flow(e, q);
                out[0] += power;
                out[1] += inflow;
            }
        }
    };
}

exact_strain_model!(
    /// The exact strain model of the spatial cubic-axial element.
    ExactCubicAxialStrain,
    ElementKind::CubicAxial,
    flexbeam_generated::strain_xyz_cubic_axial::stiffness
);
exact_strain_model!(
    /// The exact strain model of the spatial plain element.
    ExactPlainStrain,
    ElementKind::Plain,
    flexbeam_generated::strain_xyz_plain::stiffness
);

/// Exact kinematics, xyz fields, cubic-axial element: the generated
/// element with the exact strain model.
pub type ExactXyzCubicAxial = XyzCubicAxial<ExactCubicAxialStrain>;

/// Exact kinematics, xyz fields, plain element (linear u and φ).
pub type ExactXyzPlain = XyzPlain<ExactPlainStrain>;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::exact::ExactElement;
    use crate::oracle::quadrature_spatial::strain_measures;
    use crate::support::{Rng, max_abs, max_diff, random_inputs};
    use flexbeam_generated::{BeamElement, Fields, XyzCubicAxialSmallStrainExactO6};

    const ELEMENTS: [ElementKind; 2] = [ElementKind::CubicAxial, ElementKind::Plain];

    type Mat3 = [[f64; 3]; 3];

    fn matmul(a: &Mat3, b: &Mat3) -> Mat3 {
        std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
    }

    /// The section frame `Λ = R(t) R_x(φ)` at the tangent direction `r1`
    /// (not normalized) and twist φ: `R(t) = c I + [k]× + k kᵀ/(1 + c)`,
    /// `k = e_x × t`, `c = t_x` (Rodrigues' formula for the rotation about
    /// k̂ through the angle between e_x and t).
    fn frame(r1: [f64; 3], phi: f64) -> Mat3 {
        let rho = (r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]).sqrt();
        let t = r1.map(|x| x / rho);
        let k = [0.0, -t[2], t[1]];
        let c = t[0];
        let cross = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
        let r: Mat3 = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                f64::from(u8::from(i == j)) * c + cross[i][j] + k[i] * k[j] / (1.0 + c)
            })
        });
        let (s, co) = phi.sin_cos();
        matmul(&r, &[[1.0, 0.0, 0.0], [0.0, co, -s], [0.0, s, co]])
    }

    /// Source: the definition of the curvature `axial(ΛᵀΛ')` of the section
    /// frame, evaluated by central differences (h = 1e-5, error ~1e-10)
    /// along random curves `r'(x)`, `φ(x)` (quadratic in x, slopes and
    /// twists up to ~1.5 rad, stretches up to ±30 %), against the closed
    /// form of [`exact_measures`].
    #[test]
    fn curvature_is_that_of_the_section_frame() {
        let mut rng = Rng(0xE5A7_0000_0000_0001);
        let mut worst: f64 = 0.0;
        for _ in 0..200 {
            let c: [[f64; 3]; 4] = std::array::from_fn(|_| rng.vec3(0.6));
            // r'(x) = (1, 0, 0) + c0 + c1 x + c2 x², φ(x) = φ0 + φ1 x + φ2 x².
            let at = |x: f64| -> ([f64; 3], [f64; 3], f64, f64) {
                let r1 = std::array::from_fn(|i| {
                    f64::from(u8::from(i == 0)) + c[0][i] + c[1][i] * x + c[2][i] * x * x
                });
                let r2 = std::array::from_fn(|i| c[1][i] + 2.0 * c[2][i] * x);
                let phi = 2.0 * c[3][0] + c[3][1] * x + c[3][2] * x * x;
                (r1, r2, phi, c[3][1] + 2.0 * c[3][2] * x)
            };
            let x = rng.uniform(-1.0, 1.0);
            let (r1, r2, phi, dphi) = at(x);
            let h = 1e-5;
            let (p, m) = (at(x + h), at(x - h));
            let (lp, lm, l0) = (frame(p.0, p.2), frame(m.0, m.2), frame(r1, phi));
            let d: Mat3 =
                std::array::from_fn(|i| std::array::from_fn(|j| (lp[i][j] - lm[i][j]) / (2.0 * h)));
            let lt: Mat3 = std::array::from_fn(|i| std::array::from_fn(|j| l0[j][i]));
            let k = matmul(&lt, &d);
            let fd = [k[2][1], k[0][2], k[1][0]];
            let mq = [r1[0] - 1.0, r2[0], r1[1], r2[1], r1[2], r2[2], phi, dphi];
            let exact = exact_measures(&mq);
            let rho = (r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]).sqrt();
            assert!((exact[0] - (rho - 1.0)).abs() < 1e-15);
            for i in 0..3 {
                let err = (exact[i + 1] - fd[i]).abs();
                worst = worst.max(err);
                assert!(err < 1e-8, "κ[{i}]: {} vs frame {}", exact[i + 1], fd[i]);
            }
        }
        eprintln!("exact curvature vs axial(ΛᵀΛ') by differences: worst {worst:.1e}");
    }

    /// Source: the derivation of the generated small-strain measures
    /// (docs/spatial.md): the exact curvature with ρ expanded to first
    /// order in Green's E and truncated at graded order 3 (u', u'' count
    /// 2; v', w', φ and their derivatives 1). So, at field quantities scaled
    /// gradedly by s (u', u'' by s², the others by s), the difference of the
    /// exact κ and the small-strain κ (the formulas of generated/equations/
    /// xyz_plain.snap, as typed into `quadrature_spatial::strain_measures`
    /// and checked there against every generated spatial kernel) is of
    /// graded order ≥ 4: it falls by at least 2⁴ per halving of s (checked
    /// from s = 0.1 to 0.00625, with 10 % margin for the next order's part;
    /// the measured exponents are printed). Two states: generic (E ≠ 0)
    /// and unstretched (u' chosen so that |r'| = 1, where the only
    /// truncation is of `1/(ρ + r'_x)` and of sin φ, cos φ). And in a plane
    /// through the axis without stretch (w = φ = 0, |r'| = 1) the
    /// small-strain κ_z is the exact one to round-off: the beam rolls into
    /// the exact circle. Green's E of the small-strain family is
    /// `ε + ½ε²` of the engineering ε here, to round-off.
    #[test]
    fn small_strain_measures_are_the_third_order_truncation() {
        let mut rng = Rng(0xE5A7_0000_0000_0002);
        let mut exponents: [f64; 2] = [f64::INFINITY; 2];
        for _ in 0..50 {
            let m0: [f64; QUANTITIES] = std::array::from_fn(|_| rng.uniform(-1.0, 1.0));
            for (case, unstretched) in [false, true].into_iter().enumerate() {
                let at = |s: f64| {
                    let mut m: [f64; QUANTITIES] =
                        std::array::from_fn(|k| if k < 2 { s * s * m0[k] } else { s * m0[k] });
                    if unstretched {
                        m[0] = (1.0 - m[2] * m[2] - m[4] * m[4]).sqrt() - 1.0;
                    }
                    let exact = exact_measures(&m);
                    let small = strain_measures(Kinematics::SmallStrain, &m);
                    let green = exact[0] + 0.5 * exact[0] * exact[0];
                    assert!((small[0] - green).abs() <= 1e-15 * (1.0 + green.abs()));
                    (1..4)
                        .map(|i| (exact[i] - small[i]).abs())
                        .fold(0.0, f64::max)
                };
                let errors: Vec<f64> = (0..5).map(|i| at(0.1 / 2f64.powi(i))).collect();
                for w in errors.windows(2) {
                    assert!(w[0] >= 0.9 * 16.0 * w[1], "{errors:?}");
                    exponents[case] = exponents[case].min((w[0] / w[1]).log2());
                }
            }
            // In the x-y plane, unstretched.
            let mut m = [0.0; QUANTITIES];
            m[2] = rng.uniform(-0.99, 0.99);
            m[0] = (1.0 - m[2] * m[2]).sqrt() - 1.0;
            m[1] = rng.uniform(-1.0, 1.0);
            m[3] = rng.uniform(-1.0, 1.0);
            let (exact, small) = (
                exact_measures(&m),
                strain_measures(Kinematics::SmallStrain, &m),
            );
            assert!(
                (exact[3] - small[3]).abs() < 1e-14,
                "{} vs {}",
                exact[3],
                small[3]
            );
            assert!(exact[1].abs() + exact[2].abs() + small[1].abs() + small[2].abs() < 1e-15);
        }
        eprintln!(
            "exact − small-strain κ falls as s^{:.2} (stretched) and s^{:.2} (unstretched) at least",
            exponents[0], exponents[1]
        );
    }

    /// A deformed state of an element of length `l`: the slopes (and the
    /// twist rate) random up to `scale`, the first node's values random, the
    /// second node's the first's plus `l` times a random chord slope up to
    /// `scale` (the axial ones at 0.6 of that, so that the axis never turns
    /// back: `1 + u' > 0`).
    fn state(rng: &mut Rng, el: &ExactSpatialElement, l: f64, scale: f64) -> Vec<f64> {
        let per_node = el.ndof() / 2;
        let units = el.unknowns();
        let mut q = vec![0.0; el.ndof()];
        for j in 0..el.ndof() {
            let u = units[j];
            let a = if u.field == 0 { 0.6 * scale } else { scale };
            q[j] = if u.slope || j < per_node {
                rng.uniform(-a, a)
            } else {
                q[j - per_node] + l * rng.uniform(-a, a)
            };
        }
        q
    }

    /// Source: the definition of the derivative: central differences of
    /// the energy (the residual) and of the residual (the tangent),
    /// h = 1e-6 (error O(h²) + O(ε_mach/h)), at random states with slopes
    /// up to 0.5 and random sections; the tangent is symmetric.
    #[test]
    fn residual_and_tangent_are_derivatives_of_the_energy() {
        let mut rng = Rng(0xE5A7_0000_0000_0003);
        for element in ELEMENTS {
            let el = ExactSpatialElement::new(element);
            let n = el.ndof();
            for _ in 0..5 {
                let e = random_inputs(&mut rng);
                let q = state(&mut rng, &el, e.l, 0.5);
                let (mut r, mut k) = (vec![0.0; n], vec![0.0; n * n]);
                el.add_strain_residual_and_tangent(&e, &q, &mut r, &mut k);
                let (mut r2, mut k2) = (vec![0.0; n], vec![0.0; n * n]);
                el.add_strain_residual(&e, &q, &mut r2);
                el.add_strain_tangent(&e, &q, &mut k2);
                assert_eq!(r, r2);
                assert_eq!(k, k2);
                let h = 1e-6;
                let (mut worst_r, mut worst_k): (f64, f64) = (0.0, 0.0);
                for j in 0..n {
                    let (mut qp, mut qm) = (q.clone(), q.clone());
                    qp[j] += h;
                    qm[j] -= h;
                    let fd = (el.strain_energy(&e, &qp) - el.strain_energy(&e, &qm)) / (2.0 * h);
                    worst_r = worst_r.max((fd - r[j]).abs());
                    let (mut rp, mut rm) = (vec![0.0; n], vec![0.0; n]);
                    el.add_strain_residual(&e, &qp, &mut rp);
                    el.add_strain_residual(&e, &qm, &mut rm);
                    for i in 0..n {
                        let fd = (rp[i] - rm[i]) / (2.0 * h);
                        worst_k = worst_k.max((fd - k[i * n + j]).abs());
                        assert!((k[i * n + j] - k[j * n + i]).abs() <= 1e-12 * max_abs(&k));
                    }
                }
                assert!(
                    worst_r <= 1e-7 * max_abs(&r),
                    "{element:?}: residual {worst_r:e}"
                );
                assert!(
                    worst_k <= 1e-7 * max_abs(&k),
                    "{element:?}: tangent {worst_k:e}"
                );
            }
        }
    }

    /// Source: the exactness of Gauss rules for smooth integrands (the
    /// density is analytic on the element; its nearest complex
    /// singularities, of `|r'|` and `1/(|r'| + r'_x)`, approach the element
    /// as the deformation varies more within it): 16 points equal 32 points
    /// to round-off (2e-13) at states rotated by up to a radian as a whole
    /// (common slopes up to 1, twists up to 1) whose slopes vary by up to
    /// 0.1 within the element, as in the runs (curvatures ~1.5/L over
    /// elements of L/16). Measured without the common rotation at
    /// variations 0.5, 0.3, 0.2, 0.1: 2.9e-4, 1.6e-8, 4.3e-12, 2.0e-14
    /// (cubic-axial); an element that bends through half a radian needs
    /// more points.
    #[test]
    fn sixteen_points_are_converged() {
        let mut rng = Rng(0xE5A7_0000_0000_0004);
        for element in ELEMENTS {
            let (a, b) = (
                ExactSpatialElement::new(element),
                ExactSpatialElement::with_points(element, 32),
            );
            let n = a.ndof();
            let per_node = n / 2;
            let mut worst: f64 = 0.0;
            for _ in 0..10 {
                let e = random_inputs(&mut rng);
                let mut q = state(&mut rng, &a, e.l, 0.1);
                let base = [
                    rng.uniform(-0.3, 0.0),
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-1.0, 1.0),
                ];
                for (j, u) in a.unknowns().iter().enumerate() {
                    if u.field < 3 {
                        if u.slope {
                            q[j] += base[u.field];
                        } else if j >= per_node {
                            q[j] += e.l * base[u.field];
                        }
                    }
                }
                let (mut ra, mut ka, mut rb, mut kb) = (
                    vec![0.0; n],
                    vec![0.0; n * n],
                    vec![0.0; n],
                    vec![0.0; n * n],
                );
                a.add_strain_residual_and_tangent(&e, &q, &mut ra, &mut ka);
                b.add_strain_residual_and_tangent(&e, &q, &mut rb, &mut kb);
                let (va, vb) = (a.strain_energy(&e, &q), b.strain_energy(&e, &q));
                worst = worst
                    .max((va - vb).abs() / vb.abs())
                    .max(max_diff(&ra, &rb) / max_abs(&rb))
                    .max(max_diff(&ka, &kb) / max_abs(&kb));
            }
            eprintln!("{element:?}: 16 vs 32 Gauss points: {worst:.1e}");
            assert!(worst < 2e-13, "{element:?}: {worst:e}");
        }
    }

    /// Source: the linear stiffness of a beam (bar, Euler-Bernoulli in both
    /// planes, Saint-Venant torsion): the exact tangent at q = 0 equals
    /// [`ExactSpatialElement::add_linear_stiffness`] and the generated
    /// element's K (which the strain models subtract).
    #[test]
    fn linear_stiffness_is_the_generated_one() {
        let mut rng = Rng(0xE5A7_0000_0000_0005);
        for element in ELEMENTS {
            let el = ExactSpatialElement::new(element);
            let n = el.ndof();
            for _ in 0..5 {
                let e = random_inputs(&mut rng);
                let (mut k0, mut kl, mut kg) =
                    (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
                el.add_strain_tangent(&e, &vec![0.0; n], &mut k0);
                el.add_linear_stiffness(&e, &mut kl);
                match element {
                    ElementKind::CubicAxial => {
                        flexbeam_generated::strain_xyz_cubic_axial::stiffness(&e, &mut kg)
                    }
                    ElementKind::Plain => {
                        flexbeam_generated::strain_xyz_plain::stiffness(&e, &mut kg)
                    }
                }
                assert!(max_diff(&k0, &kl) <= 1e-14 * max_abs(&kl));
                assert!(
                    max_diff(&kg, &kl) <= 1e-13 * max_abs(&kl),
                    "{}",
                    max_diff(&kg, &kl)
                );
            }
        }
    }

    /// Source: the planar exact element (tests/src/oracle/exact.rs, the
    /// reference of the planar model errors): the spatial element with
    /// w = φ = 0 is it in the x-y plane (EI_z), with v = φ = 0 in the x-z
    /// plane (EI_y): energy, residual and tangent of the planar unknowns.
    #[test]
    fn restricted_to_a_plane_it_is_the_planar_exact_element() {
        let mut rng = Rng(0xE5A7_0000_0000_0006);
        // The spatial unknowns of the planar ones, per element, and the
        // spatial field (v: 1, w: 2) of the planar lateral field.
        let maps: [(ElementKind, Fields, Vec<usize>); 4] = [
            (
                ElementKind::CubicAxial,
                Fields::Xy,
                vec![0, 1, 2, 3, 8, 9, 10, 11],
            ),
            (
                ElementKind::CubicAxial,
                Fields::Xz,
                vec![0, 1, 4, 5, 8, 9, 12, 13],
            ),
            (ElementKind::Plain, Fields::Xy, vec![0, 1, 2, 6, 7, 8]),
            (ElementKind::Plain, Fields::Xz, vec![0, 3, 4, 6, 9, 10]),
        ];
        for (element, fields, map) in maps {
            let spatial = ExactSpatialElement::new(element);
            let planar = ExactElement::new(fields, element);
            let (n, np) = (spatial.ndof(), planar.ndof());
            for _ in 0..5 {
                let e = random_inputs(&mut rng);
                let qp = rng.vec(np, 0.5);
                let mut q = vec![0.0; n];
                for (a, &b) in map.iter().enumerate() {
                    q[b] = qp[a];
                }
                let (mut r, mut k) = (vec![0.0; n], vec![0.0; n * n]);
                spatial.add_strain_residual_and_tangent(&e, &q, &mut r, &mut k);
                let (mut rp, mut kp) = (vec![0.0; np], vec![0.0; np * np]);
                planar.add_strain_residual_and_tangent(&e, &qp, &mut rp, &mut kp);
                let (v, vp) = (spatial.strain_energy(&e, &q), planar.strain_energy(&e, &qp));
                assert!((v - vp).abs() <= 1e-13 * vp.abs(), "{v} vs {vp}");
                let r_sub: Vec<f64> = map.iter().map(|&i| r[i]).collect();
                let k_sub: Vec<f64> = map
                    .iter()
                    .flat_map(|&i| map.iter().map(move |&j| (i, j)))
                    .map(|(i, j)| k[i * n + j])
                    .collect();
                assert!(max_diff(&r_sub, &rp) <= 1e-12 * max_abs(&rp));
                assert!(max_diff(&k_sub, &kp) <= 1e-12 * max_abs(&kp));
            }
        }
    }

    /// Source: the element contract (`flexbeam_kernel::interface`): the
    /// runtime variant's tangent `∂r/∂q` is the derivative of its residual
    /// (central differences), its strain energy the exact element's, and
    /// its inertia the generated element's (the same type): mass and
    /// kinetic energy equal `XyzCubicAxialSmallStrainExactO6`'s bit for bit.
    #[test]
    fn runtime_variant_keeps_the_element_contract() {
        type K = ExactXyzCubicAxial;
        type G = XyzCubicAxialSmallStrainExactO6;
        let mut rng = Rng(0xE5A7_0000_0000_0007);
        let n = K::NDOF;
        assert_eq!(K::ORDER, EXACT_ORDER);
        for _ in 0..3 {
            let e = random_inputs(&mut rng);
            let (q, qd, qdd) = (rng.vec(n, 0.3), rng.vec(n, 1.0), rng.vec(n, 2.0));
            let (mut dq, mut dqd, mut mm) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
            K::tangents(&e, &q, &mut dq, &mut dqd, &mut mm);
            let mut mg = vec![0.0; n * n];
            G::mass(&e, &mut mg);
            assert_eq!(mm, mg);
            assert_eq!(
                K::kinetic_energy(&e, &q, &qd),
                G::kinetic_energy(&e, &q, &qd)
            );
            let v = <K as BeamElement>::Strain::strain_energy(&e, &q);
            assert!((v - ExactCubicAxialStrain::element().strain_energy(&e, &q)).abs() == 0.0);
            let h = 1e-6;
            for j in 0..n {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[j] += h;
                qm[j] -= h;
                let (mut rp, mut rm) = (vec![0.0; n], vec![0.0; n]);
                K::residual(&e, &qp, &qd, &qdd, &mut rp);
                K::residual(&e, &qm, &qd, &qdd, &mut rm);
                for i in 0..n {
                    let fd = (rp[i] - rm[i]) / (2.0 * h);
                    assert!(
                        (fd - dq[i * n + j]).abs() <= 1e-6 * max_abs(&dq),
                        "[{i}][{j}]: {fd} vs {}",
                        dq[i * n + j]
                    );
                }
            }
        }
    }

    /// Source: the small-strain whole energy (order 6) approximates the
    /// exact one at small deformation: at unknowns of size 1e-4 the strain
    /// parts of the energy flow of a sliding, length-variable element
    /// (power and inflow) agree with the generated O6 ones to the relative
    /// size of the neglected terms (~ the strain, 1e-4), which checks the
    /// transport rates of the exact element against the generator's.
    #[test]
    fn energy_flow_matches_the_small_strain_one_at_small_states() {
        type G = XyzCubicAxialSmallStrainExactO6;
        let mut rng = Rng(0xE5A7_0000_0000_0008);
        let el = ExactCubicAxialStrain::element();
        let mut worst: f64 = 0.0;
        for _ in 0..10 {
            let e = random_inputs(&mut rng);
            let q = rng.vec(16, 1e-4);
            let (power, inflow) = el.strain_energy_flow(&e, &q);
            let flow = G::energy_flow(&e, &q, &[0.0; 16], &[0.0; 16]);
            let scale = flow.drive_strain.abs().max(flow.strain_inflow.abs());
            let err = (power - flow.drive_strain)
                .abs()
                .max((inflow - flow.strain_inflow).abs())
                / scale;
            worst = worst.max(err);
        }
        eprintln!("exact vs O6 strain energy flow at 1e-4: {worst:.1e}");
        assert!(worst < 1e-3, "{worst:e}");
    }
}
