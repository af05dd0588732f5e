//! Element integrals: the strain energy and the virtual work of inertia and
//! gravity of one element, integrated exactly over ξ, turned into the
//! residual parts of the element contract (kernel/src/interface.rs).
//!
//! Everything here is mechanics on exact polynomials; nothing prints code.

use crate::kinematics::{
    Kinematics, Mat3, Measures, ModelOrder, StrainMeasures, absolute_acceleration,
    kinematic_truncation, mat_mul, material_derivative, section_frame, strain_energy_density,
    transpose,
};
use crate::poly::{Poly, cross, rat};
use crate::series::SeriesError;
use crate::shapes::{HERMITE_CUBIC, LAGRANGE_LINEAR, ShapeTable};
use crate::symbols::*;

/// Which elastic fields an element carries (the generated `Fields`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Fields {
    /// Planar x-y: u and v.
    Xy,
    /// Planar x-z: u and w.
    Xz,
    /// Spatial: u, v, w and the twist φ.
    Xyz,
}

impl Fields {
    /// Every field set, in catalogue order.
    pub const ALL: [Fields; 3] = [Fields::Xy, Fields::Xz, Fields::Xyz];

    /// The planar field sets.
    pub const PLANAR: [Fields; 2] = [Fields::Xy, Fields::Xz];

    /// Name in scenes, on the command line and in file names: `xy`, `xz`.
    pub fn name(self) -> &'static str {
        match self {
            Fields::Xy => "xy",
            Fields::Xz => "xz",
            Fields::Xyz => "xyz",
        }
    }

    /// The lateral (bending) fields, in their order within a node.
    pub fn lateral(self) -> Vec<Field> {
        match self {
            Fields::Xy => vec![Field::V],
            Fields::Xz => vec![Field::W],
            Fields::Xyz => vec![Field::V, Field::W],
        }
    }

    /// The fields, in their order within a node: u, the lateral ones, then
    /// the twist of a spatial beam.
    pub fn fields(self) -> Vec<Field> {
        let mut out = vec![Field::U];
        out.extend(self.lateral());
        if self == Fields::Xyz {
            out.push(Field::Phi);
        }
        out
    }

    /// Whether the beam is spatial (carries the twist).
    pub fn is_spatial(self) -> bool {
        self == Fields::Xyz
    }
}

/// The element's interpolation (FORMULATION.md section 3; the generated
/// `ElementKind`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ElementKind {
    /// Linear Lagrange u, cubic Hermite lateral field.
    Plain,
    /// Cubic Hermite u and lateral field (free of membrane locking).
    CubicAxial,
}

impl ElementKind {
    /// Every interpolation, in catalogue order.
    pub const ALL: [ElementKind; 2] = [ElementKind::Plain, ElementKind::CubicAxial];

    /// Name in scenes, on the command line and in file names: `plain`,
    /// `cubic-axial`.
    pub fn name(self) -> &'static str {
        match self {
            ElementKind::Plain => "plain",
            ElementKind::CubicAxial => "cubic-axial",
        }
    }
}

/// A displacement field of the beam axis (the generated `Field`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Field {
    /// Axial displacement u, along x.
    U,
    /// Lateral displacement v, along y (bending in the x-y plane).
    V,
    /// Lateral displacement w, along z (bending in the x-z plane).
    W,
    /// Twist φ about x.
    Phi,
}

impl Field {
    /// Every field.
    pub const ALL: [Field; 4] = [Field::U, Field::V, Field::W, Field::Phi];

    /// Its name, the stem of its unknowns' names: `u`, `v`, `w`, `phi`.
    pub fn name(self) -> &'static str {
        match self {
            Field::U => "u",
            Field::V => "v",
            Field::W => "w",
            Field::Phi => "phi",
        }
    }

    /// The component of the joint frame it displaces (0 x, 1 y, 2 z);
    /// `None` for the twist.
    pub fn component(self) -> Option<usize> {
        match self {
            Field::U => Some(0),
            Field::V => Some(1),
            Field::W => Some(2),
            Field::Phi => None,
        }
    }

    /// The bending stiffness of the section it bends: EI_z for v (its
    /// curvature κ_z), EI_y for w (κ_y); `None` for u and φ.
    pub fn bending_stiffness(self) -> Option<Var> {
        match self {
            Field::V => Some(EIZ),
            Field::W => Some(EIY),
            Field::U | Field::Phi => None,
        }
    }
}

/// One field of an element: which field, its shape table and the kinematic
/// symbols of its derivatives.
#[derive(Clone, Debug)]
pub struct ElementField {
    /// The field.
    pub field: Field,
    /// Shape functions.
    pub table: ShapeTable,
    /// The symbol of the field itself where the measures depend on it (the
    /// twist), else `None`.
    pub value: Option<Var>,
    /// Symbols of its first, second (and third) axial derivatives.
    pub derivatives: &'static [Var],
}

impl ElementField {
    /// The field quantities of this field with their values for the field's
    /// interpolant `value`: the value itself (the twist), then the axial
    /// derivatives `(1/l) d/dξ`.
    pub fn quantities(&self, value: &Poly) -> Vec<(Var, Poly)> {
        let inv_l = Poly::var_pow(L, -1);
        let mut out = Vec::new();
        if let Some(sym) = self.value {
            out.push((sym, value.clone()));
        }
        let mut d = value.clone();
        for &sym in self.derivatives {
            d = d.diff(XI) * &inv_l;
            out.push((sym, d.clone()));
        }
        out
    }
}

/// An element: fields and interpolation. Its inertia depends on nothing
/// else; its strain equations also on the [`Measures`] they are built on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ElementSpec {
    /// Active fields.
    pub fields: Fields,
    /// Interpolation.
    pub element: ElementKind,
}

/// Nodal unknown of an element.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Dof {
    /// Node, 0 or 1.
    pub node: usize,
    /// Name within the node, e.g. "v_x".
    pub name: String,
    /// The field it interpolates.
    pub field: Field,
    /// Which nodal quantity: 0 the value, 1 the slope ∂/∂x.
    pub derivative: u8,
    /// Whether a clamp at the node fixes it.
    pub clamped: bool,
    /// Whether the elements of adjacent segments share it at their
    /// interface node.
    pub shared: bool,
}

/// A square matrix of polynomials, row-major.
pub type PolyMatrix = Vec<Poly>;

/// Terms linear in the state of one part of the inertia residual:
/// `r ∋ C q̇ + K q − f`.
#[derive(Clone, Debug, Default)]
pub struct LinearPart {
    /// Coefficients of q̇ (row-major).
    pub c: PolyMatrix,
    /// Coefficients of q (row-major).
    pub k: PolyMatrix,
    /// Load (enters the residual with a minus sign).
    pub f: Vec<Poly>,
}

/// The inertia and gravity residual of an element, split into its parts.
#[derive(Clone, Debug)]
pub struct InertiaEquations {
    /// Mass matrix `∂r/∂q̈`.
    pub mass: PolyMatrix,
    /// Fixed-length reference-motion part.
    pub reference: LinearPart,
    /// Terms with a flow input (length rate, material speed, …).
    pub flow: LinearPart,
    /// The whole inertia residual, `−Q`.
    pub residual: Vec<Poly>,
}

/// The strain residual of an element at one model order, split.
#[derive(Clone, Debug)]
pub struct StrainEquations {
    /// Model order.
    pub order: ModelOrder,
    /// Element strain energy `V(q)`.
    pub energy: Poly,
    /// Linear stiffness (the quadratic energy's Hessian).
    pub stiffness: PolyMatrix,
    /// Residual beyond the linear part.
    pub nonlinear_residual: Vec<Poly>,
    /// Its tangent `∂r_nl/∂q` (row-major).
    pub nonlinear_tangent: PolyMatrix,
}

impl ElementSpec {
    /// The element's fields, in their order within a node.
    pub fn field_list(&self) -> Vec<ElementField> {
        let axial_table = match self.element {
            ElementKind::Plain => LAGRANGE_LINEAR,
            ElementKind::CubicAxial => HERMITE_CUBIC,
        };
        self.fields
            .fields()
            .into_iter()
            .map(|field| match field {
                Field::U => ElementField {
                    field,
                    table: axial_table,
                    value: None,
                    derivatives: &[U1, U2, U3],
                },
                Field::V => ElementField {
                    field,
                    table: HERMITE_CUBIC,
                    value: None,
                    derivatives: &[V1, V2, V3],
                },
                Field::W => ElementField {
                    field,
                    table: HERMITE_CUBIC,
                    value: None,
                    derivatives: &[W1, W2, W3],
                },
                // The twist has the axial field's interpolation: linear in
                // the plain element, cubic Hermite in the cubic-axial one.
                Field::Phi => ElementField {
                    field,
                    table: axial_table,
                    value: Some(PHI),
                    derivatives: &[PHI1, PHI2],
                },
            })
            .collect()
    }

    /// The element unknowns, node-major.
    ///
    /// The axial slope `u_x` of a cubic Hermite u is the axial strain: a
    /// clamp leaves it free (the root's axial strain), and it jumps where EA
    /// does, so adjacent segments do not share it. Every other unknown (the
    /// displacements and the lateral slopes) is fixed by a clamp and shared
    /// at an interface.
    pub fn dofs(&self) -> Vec<Dof> {
        let mut out = Vec::new();
        for node in 0..2 {
            for f in self.field_list() {
                for s in f.table.at_node(node) {
                    let stem = f.field.name();
                    let name = match s.derivative {
                        0 => stem.to_string(),
                        1 => format!("{stem}_x"),
                        d => format!("{stem}_{}", "x".repeat(d as usize)),
                    };
                    // The slope of a cubic u is the axial strain, of a
                    // cubic φ the twist rate: free at a clamp, jumping
                    // where EA or GJ do.
                    let axial_strain =
                        matches!(f.field, Field::U | Field::Phi) && s.derivative == 1;
                    out.push(Dof {
                        node,
                        name,
                        field: f.field,
                        derivative: s.derivative,
                        clamped: !axial_strain,
                        shared: !axial_strain,
                    });
                }
            }
        }
        out
    }

    /// The shape function of each element unknown, in the order of
    /// [`ElementSpec::dofs`].
    pub fn shape_functions(&self) -> Vec<crate::shapes::ShapeFunction> {
        let fields = self.field_list();
        let mut out = Vec::new();
        for node in 0..2 {
            for f in &fields {
                out.extend(f.table.at_node(node).copied());
            }
        }
        out
    }

    /// Number of element unknowns.
    pub fn ndof(&self) -> usize {
        self.dofs().len()
    }

    /// Each field's interpolant `Σ N_i(ξ, l) q_i`, with the field.
    pub fn interpolants(&self) -> Vec<(ElementField, Poly)> {
        let fields = self.field_list();
        let mut sums: Vec<Poly> = vec![Poly::zero(); fields.len()];
        let mut index = 0;
        for node in 0..2 {
            for (k, f) in fields.iter().enumerate() {
                for s in f.table.at_node(node) {
                    sums[k] += &(s.poly() * Poly::var(q(index)));
                    index += 1;
                }
            }
        }
        fields.into_iter().zip(sums).collect()
    }

    /// The field quantities that do not exist in this variant.
    fn absent_field_quantities(&self) -> VarSet {
        match self.fields {
            Fields::Xy => VarSet::of(&[W1, W2, W3, PHI, PHI1, PHI2]),
            Fields::Xz => VarSet::of(&[V1, V2, V3, PHI, PHI1, PHI2]),
            Fields::Xyz => VarSet::new(),
        }
    }

    /// The strain measures of this element's fields (absent fields zero).
    pub fn strain_measures(&self, measures: Measures) -> Result<StrainMeasures, SeriesError> {
        measures.derive(&self.absent_field_quantities())
    }

    /// Strain energy and its residual parts for the given measures at model
    /// order `order`.
    pub fn strain(
        &self,
        measures: Measures,
        order: ModelOrder,
    ) -> Result<StrainEquations, SeriesError> {
        let measures = self.strain_measures(measures)?;
        let density = strain_energy_density(&measures, order);
        let mut e = density;
        for (field, value) in self.interpolants() {
            for (sym, d) in field.quantities(&value) {
                e = e.subs(sym, &d);
            }
        }
        let energy = e.integrate_unit(XI) * Poly::var(L);
        let n = self.ndof();
        let states = state_vars(n);
        let residual: Vec<Poly> = (0..n).map(|i| energy.diff(q(i))).collect();
        let linear: Vec<Poly> = residual
            .iter()
            .map(|r| r.homogeneous_part(&states, 1))
            .collect();
        for r in &residual {
            assert!(
                r.homogeneous_part(&states, 0).is_zero(),
                "strain residual at q = 0 must vanish"
            );
        }
        let stiffness = matrix(n, |i, j| linear[i].diff(q(j)));
        let nonlinear_residual: Vec<Poly> = residual
            .iter()
            .map(|r| r.filter(|m| m.degree_in(&states) >= 2))
            .collect();
        let nonlinear_tangent = matrix(n, |i, j| nonlinear_residual[i].diff(q(j)));
        Ok(StrainEquations {
            order,
            energy,
            stiffness,
            nonlinear_residual,
            nonlinear_tangent,
        })
    }

    /// The position of an axis particle relative to the joint, `p = (x + u, v, w)`.
    pub fn position(&self) -> [Poly; 3] {
        let mut p: [Poly; 3] = std::array::from_fn(|_| Poly::zero());
        p[0] = Poly::var(X_A) + Poly::var(XI) * Poly::var(L);
        for (field, value) in self.interpolants() {
            // The twist rotates the section; it does not move the axis.
            if let Some(c) = field.field.component() {
                p[c] += &value;
            }
        }
        p
    }

    /// The rotary inertia of the section (FORMULATION.md section 4), its
    /// part of the residual `−Q`: `∫ δθ_sᵀ (J_s Ω̇_s + Ω_s × J_s Ω_s) dx` with
    /// `Ω_s = Λᵀω + axial(ΛᵀΛ̇)`, `δθ_s = axial(ΛᵀδΛ)`, `Λ̇` the material
    /// rate, `J_s = diag(ρI_p, ρI_y, ρI_z)`. Λ is the smallest-rotation frame
    /// with the twist (the small-strain measures' frame, for both families:
    /// to the order kept here the families' frames differ by a second-order
    /// rotation about the axis only); the residual is kept linear in the
    /// state (the integrand to degree 2, the variation counting 1), the
    /// reference motion and the flow whole. Zero for a planar element, which
    /// has no twist (its bending rotary inertia is not modelled).
    pub fn rotary_inertia(&self) -> Vec<Poly> {
        let n = self.ndof();
        let Some(section) = self.section_rotation() else {
            return vec![Poly::zero(); n];
        };
        let inertia = [RHO_IP, RHO_IY, RHO_IZ].map(Poly::var);
        let length = Poly::var(L);
        rotary_residual(&section, &inertia, n)
            .into_iter()
            .map(|integrand| integrand.integrate_unit(XI) * &length)
            .collect()
    }

    /// The section's frame Λ in the unknowns (to degree 2 in the state) and
    /// its angular velocity `Ω_s = Λᵀω + axial(ΛᵀΛ̇)` in section axes (to
    /// degree 1), for a spatial element; `None` for a planar one.
    fn section_rotation(&self) -> Option<SectionRotation> {
        self.section_rotation_to(1)
    }

    /// [`Self::section_rotation`] with `Ω_s` to `degree` (1 or 2) in the state.
    fn section_rotation_to(&self, degree: i32) -> Option<SectionRotation> {
        if !self.fields.is_spatial() {
            return None;
        }
        let n = self.ndof();
        let t2 = crate::poly::Truncation::total(state_vars(n), 2);
        let frame = section_frame(Kinematics::SmallStrain, &kinematic_truncation(2))
            .expect("the smallest-rotation frame is a convergent series");
        let interpolants = self.interpolants();
        let in_unknowns = |p: &Poly| {
            let mut out = p.clone();
            for (field, value) in &interpolants {
                for (sym, d) in field.quantities(value) {
                    out = out.subs_trunc(sym, &d, Some(&t2));
                }
            }
            out
        };
        let lambda: Mat3 = frame.map(|row| row.map(|e| in_unknowns(&e)));
        Some(SectionRotation::to_degree(lambda, n, degree))
    }

    /// The section's rotational kinetic energy relative to the joint frame,
    /// `½∫Ω_rᵀ J_s Ω_r dx` with `Ω_r = axial(ΛᵀΛ̇)`, to degree 2 in the state
    /// (for a joint at rest and a fixed length, the energy whose Lagrange
    /// equations are [`ElementSpec::rotary_inertia`]); zero for a planar
    /// element.
    pub fn rotary_kinetic_energy(&self) -> Poly {
        let Some(section) = self.section_rotation() else {
            return Poly::zero();
        };
        let inertia = [RHO_IP, RHO_IY, RHO_IZ].map(Poly::var);
        rotary_kinetic_density(&section, &inertia, self.ndof()).integrate_unit(XI) * Poly::var(L)
    }

    /// Inertia and gravity residual `−Q`, split into mass, reference and flow
    /// parts: the axis's translation and, for a spatial element, the
    /// section's rotary inertia ([`ElementSpec::rotary_inertia`]).
    pub fn inertia(&self) -> InertiaEquations {
        let n = self.ndof();
        let p = self.position();
        let p_dot = p.clone().map(|c| material_derivative(&c, n));
        let p_ddot = p_dot.clone().map(|c| material_derivative(&c, n));
        let a = absolute_acceleration(&p, &p_dot, &p_ddot);
        let gravity = [G_X, G_Y, G_Z].map(Poly::var);
        let rho_a_l = Poly::var(RHO_A) * Poly::var(L);
        let residual: Vec<Poly> = (0..n)
            .map(|i| {
                let mut integrand = Poly::zero();
                for c in 0..3 {
                    let dp = p[c].diff(q(i));
                    if !dp.is_zero() {
                        integrand += &(dp * (&gravity[c] - &a[c]));
                    }
                }
                -(integrand.integrate_unit(XI) * &rho_a_l)
            })
            .collect();
        let residual = residual
            .into_iter()
            .zip(self.rotary_inertia())
            .map(|(a, b)| &a + &b)
            .collect();
        split_inertia(residual, n)
    }

    /// The element's coupling with a joint whose rotation is an unknown (a
    /// driven hub, docs/hub.md): the moment about the joint origin of its
    /// inertia and gravity forces, in joint components,
    /// `H = ∫ρA p × (a − g) dx + ∫ Λ(J_s Ω̇_s + Ω_s × J_s Ω_s) dx` — the
    /// virtual work of [`ElementSpec::inertia`] along a virtual rotation δθ
    /// of the joint frame (`δp = δθ × p`, `δθ_s = Λᵀδθ`), so that a hub row
    /// `e·H` and the beam rows share one virtual work — and the derivatives
    /// of the inertia residual with respect to the motion inputs. The
    /// translation is exact (H is quadratic in the state); the rotary part
    /// is kept to degree 2, the degree at which its beam rows (linear in the
    /// state, the variation counting 1) are the Lagrange equations of one
    /// kinetic energy, so that `∂H/∂q̈ = (∂r/∂ω̇)ᵀ` holds exactly.
    pub fn joint_coupling(&self, inertia: &InertiaEquations) -> JointCoupling {
        let n = self.ndof();
        let p = self.position();
        let p_dot = p.clone().map(|c| material_derivative(&c, n));
        let p_ddot = p_dot.clone().map(|c| material_derivative(&c, n));
        let a = absolute_acceleration(&p, &p_dot, &p_ddot);
        let gravity = [G_X, G_Y, G_Z].map(Poly::var);
        let force: [Poly; 3] = std::array::from_fn(|c| &a[c] - &gravity[c]);
        let rho_a_l = Poly::var(RHO_A) * Poly::var(L);
        let mut moment = cross(&p, &force).map(|c| c.integrate_unit(XI) * &rho_a_l);
        if let Some(section) = self.section_rotation_to(2) {
            let inertia = [RHO_IP, RHO_IY, RHO_IZ].map(Poly::var);
            let rotary = rotary_moment(&section, &inertia, n);
            for (m, r) in moment.iter_mut().zip(rotary) {
                *m += &(r.integrate_unit(XI) * Poly::var(L));
            }
        }
        JointCoupling::of(moment, &inertia.residual, n)
    }
}

/// The motion inputs a joint coupling differentiates by, in this order:
/// ω, ω̇, a_G, g (joint components).
pub const MOTION_INPUTS: [Var; 12] = [
    OMEGA_X,
    OMEGA_Y,
    OMEGA_Z,
    OMEGA_DOT_X,
    OMEGA_DOT_Y,
    OMEGA_DOT_Z,
    A_G_X,
    A_G_Y,
    A_G_Z,
    G_X,
    G_Y,
    G_Z,
];

/// How an element, a point mass or a payload couples with a joint whose
/// motion is partly unknown ([`ElementSpec::joint_coupling`]).
#[derive(Clone, Debug)]
pub struct JointCoupling {
    /// The moment H about the joint origin of the inertia and gravity
    /// forces, joint components.
    pub moment: [Poly; 3],
    /// Its derivatives `∂H_k/∂q_j` (`3 × n`, row-major).
    pub moment_q: Vec<Poly>,
    /// `∂H_k/∂q̇_j`.
    pub moment_q_dot: Vec<Poly>,
    /// `∂H_k/∂q̈_j`.
    pub moment_q_ddot: Vec<Poly>,
    /// `∂H_k/∂m_j` for the motion inputs m of [`MOTION_INPUTS`] (`3 × 12`).
    pub moment_motion: Vec<Poly>,
    /// `∂r_i/∂m_j` of the inertia residual r (`n × 12`, row-major).
    pub residual_motion: Vec<Poly>,
}

impl JointCoupling {
    /// The coupling of an element through whose ends nothing flows (the
    /// flow inputs l̇, l̈, ẋ_a, ẍ_a, V, V̇ zero: a fixed length on a fixed
    /// place): every term holding one of them left out, the same values
    /// there in fewer operations.
    pub fn without_flow(&self) -> Self {
        let flows = flow_inputs();
        let reduce = |p: &Vec<Poly>| p.iter().map(|x| x.zero_vars(&flows)).collect();
        JointCoupling {
            moment: self.moment.clone().map(|x| x.zero_vars(&flows)),
            moment_q: reduce(&self.moment_q),
            moment_q_dot: reduce(&self.moment_q_dot),
            moment_q_ddot: reduce(&self.moment_q_ddot),
            moment_motion: reduce(&self.moment_motion),
            residual_motion: reduce(&self.residual_motion),
        }
    }

    fn of(moment: [Poly; 3], residual: &[Poly], n: usize) -> Self {
        let by = |v: &dyn Fn(usize) -> Var, count: usize| -> Vec<Poly> {
            moment
                .iter()
                .flat_map(|h| (0..count).map(move |j| h.diff(v(j))))
                .collect()
        };
        let moment_q = by(&q, n);
        let moment_q_dot = by(&qd, n);
        let moment_q_ddot = by(&qdd, n);
        let moment_motion = by(&|j| MOTION_INPUTS[j], 12);
        let residual_motion = residual
            .iter()
            .flat_map(|r| MOTION_INPUTS.iter().map(move |&m| r.diff(m)))
            .collect();
        JointCoupling {
            moment,
            moment_q,
            moment_q_dot,
            moment_q_ddot,
            moment_motion,
            residual_motion,
        }
    }
}

/// The moment in joint components of a section's rotary inertia forces,
/// `Λ(J Ω̇_s + Ω_s × J Ω_s)`, to degree 2 in the state (the section's
/// angular velocity given to degree 2).
fn rotary_moment(section: &SectionRotation, inertia: &[Poly; 3], n: usize) -> [Poly; 3] {
    let t2 = crate::poly::Truncation::total(state_vars(n), 2);
    let force = section.inertia_moment(inertia, n, 2);
    std::array::from_fn(|r| {
        let mut out = Poly::zero();
        for c in 0..3 {
            out += &section.frame[r][c].mul_trunc(&force[c], Some(&t2));
        }
        out
    })
}

/// The rotation of an element's section.
struct SectionRotation {
    /// Λ, its columns the section's directors in joint components.
    frame: Mat3,
    /// `Ω_s` in section axes.
    angular_velocity: [Poly; 3],
}

impl SectionRotation {
    /// A frame Λ (to degree 2 in the `n` unknowns) with its angular velocity
    /// `Ω_s = Λᵀω + axial(ΛᵀΛ̇)` in section axes, to `degree` (1 or 2).
    fn to_degree(lambda: Mat3, n: usize, degree: i32) -> Self {
        let t = |d: i32| crate::poly::Truncation::total(state_vars(n), d);
        let (t1, t2) = (t(degree), t(2));
        let lambda_t = transpose(&lambda);
        let lambda_dot: Mat3 = lambda
            .clone()
            .map(|row| row.map(|e| material_derivative(&e, n).truncate(&t2)));
        let m = mat_mul(&lambda_t, &lambda_dot, &t1);
        let relative = [&m[2][1], &m[0][2], &m[1][0]];
        let omega = [OMEGA_X, OMEGA_Y, OMEGA_Z].map(Poly::var);
        let angular_velocity: [Poly; 3] = std::array::from_fn(|i| {
            let mut s = relative[i].clone();
            for (k, w) in omega.iter().enumerate() {
                s += &lambda_t[i][k].mul_trunc(w, Some(&t1));
            }
            s
        });
        SectionRotation {
            frame: lambda,
            angular_velocity,
        }
    }

    /// The inertia moment `J Ω̇_s + Ω_s × J Ω_s` in section axes
    /// (`J = diag(inertia)`), to `degree` (1 or 2) in the state.
    fn inertia_moment(&self, inertia: &[Poly; 3], n: usize, degree: i32) -> [Poly; 3] {
        let t1 = crate::poly::Truncation::total(state_vars(n), degree);
        let omega_s_dot = self
            .angular_velocity
            .clone()
            .map(|c| material_derivative(&c, n).truncate(&t1));
        let momentum: [Poly; 3] =
            std::array::from_fn(|i| self.angular_velocity[i].mul_trunc(&inertia[i], None));
        let gyroscopic = cross(&self.angular_velocity, &momentum);
        std::array::from_fn(|i| {
            &omega_s_dot[i].mul_trunc(&inertia[i], None) + &gyroscopic[i].truncate(&t1)
        })
    }
}

/// The rotary inertia's residual `δθ_sᵀ(J Ω̇_s + Ω_s × J Ω_s)` per unknown
/// (`δθ_s = axial(ΛᵀδΛ)`, `J = diag(inertia)` in section axes), linear in
/// the state: the integrand of [`ElementSpec::rotary_inertia`], and the
/// whole residual of a payload ([`payload_inertia`]).
fn rotary_residual(section: &SectionRotation, inertia: &[Poly; 3], n: usize) -> Vec<Poly> {
    let t1 = crate::poly::Truncation::total(state_vars(n), 1);
    let force = section.inertia_moment(inertia, n, 1);
    let lambda_t = transpose(&section.frame);
    (0..n)
        .map(|i| {
            let variation: Mat3 = section.frame.clone().map(|row| row.map(|e| e.diff(q(i))));
            let m = mat_mul(&lambda_t, &variation, &t1);
            let dtheta = [&m[2][1], &m[0][2], &m[1][0]];
            let mut out = Poly::zero();
            for c in 0..3 {
                out += &dtheta[c].mul_trunc(&force[c], Some(&t1));
            }
            out
        })
        .collect()
}

/// The rotary inertia's parts of the energy flow per unit length, to degree
/// 2 in the state: `w_θ · (J Ω̇_s + Ω_s × J Ω_s)` with
/// `w_θ = axial(ΛᵀΛ̇)|_{q̇ = 0}` the transport part of the section's angular
/// velocity relative to the joint frame (the rate the section has at a fixed
/// x because the mesh and the material move, at frozen nodal values), the
/// drive's density; and `½ Ω_rᵀ J Ω_r (V − ẋ)`, the kinetic energy the
/// material carries past the point ξ, whose end values are the inflow.
/// `Ω_r = Σ δθ_i q̇_i + w_θ` (`δθ_i = axial(Λᵀ ∂Λ/∂q_i)`), so
/// `q̇ᵀ(−Q_rot) + drive = [Ω_r · (J Ω̇_s + Ω_s × J Ω_s)]` to degree 2, the
/// power of the section's inertia moments on its relative rotation rate.
fn rotary_flow_density(section: &SectionRotation, inertia: &[Poly; 3], n: usize) -> (Poly, Poly) {
    let t2 = crate::poly::Truncation::total(state_vars(n), 2);
    let rates = VarSet::of(&(0..n).map(qd).collect::<Vec<_>>());
    let lambda_t = transpose(&section.frame);
    let transport_rate: Mat3 = section
        .frame
        .clone()
        .map(|row| row.map(|e| material_derivative(&e, n).truncate(&t2).zero_vars(&rates)));
    let m = mat_mul(&lambda_t, &transport_rate, &t2);
    let transport = [&m[2][1], &m[0][2], &m[1][0]];
    let moment = section.inertia_moment(inertia, n, 1);
    let mut drive = Poly::zero();
    for c in 0..3 {
        drive += &transport[c].mul_trunc(&moment[c], Some(&t2));
    }
    let carried = rotary_kinetic_density(section, inertia, n) * relative_flow_speed();
    (drive, carried)
}

/// `½ Ω_rᵀ J Ω_r`, `Ω_r = axial(ΛᵀΛ̇)` (relative to the joint frame), to
/// degree 2 in the state.
fn rotary_kinetic_density(section: &SectionRotation, inertia: &[Poly; 3], n: usize) -> Poly {
    let t2 = crate::poly::Truncation::total(state_vars(n), 2);
    let joint = VarSet::of(&[OMEGA_X, OMEGA_Y, OMEGA_Z]);
    let relative = section
        .angular_velocity
        .clone()
        .map(|w| w.zero_vars(&joint));
    let mut density = Poly::zero();
    for (w, j) in relative.iter().zip(inertia) {
        density += &w.mul_trunc(w, Some(&t2)).mul_trunc(j, None);
    }
    density.scale(&rat(1, 2))
}

/// The strain coordinates of an element: the coefficients `a_k` of its
/// fields' first axial derivatives as polynomials in ξ,
/// `f'(ξ) = Σ_j a_{f,j} ξ^j` (higher derivatives are `(1/l) d/dξ` of it).
/// Every strain measure, and so the strain energy, is a polynomial in ξ and
/// the coordinates, and they are linear in the unknowns, `a = J q`; the
/// energy integrated exactly in them is the seed's exact integral written
/// through the quantities the measures share (a plain element has 4, a
/// cubic-axial one 6, against 6 and 8 unknowns).
///
/// The transport part `δf = Df/Dt − N q̇` of a field's material rate has
/// axial derivatives of the same form, `∂_x δf = Σ_j b_{f,j} ξ^j`: the
/// transport coordinates `b = T q`, with which the strain part of the drive
/// power is `bᵀ ∂V/∂a` (see [`CoordinateStrainFlow`]).
#[derive(Clone, Debug)]
pub struct StrainCoordinates {
    /// Number of coordinates.
    pub count: usize,
    /// `J = ∂a/∂q`, row-major `count × ndof`, entries polynomials in l.
    pub jacobian: PolyMatrix,
    /// `T = ∂b/∂q`, row-major `count × ndof`, entries polynomials in l and
    /// the flow inputs.
    pub transport: PolyMatrix,
    /// Every field derivative symbol (u', u'', …) with its value, a
    /// polynomial in ξ, l and the coordinates.
    pub derivatives: Vec<(Var, Poly)>,
}

/// `M q` for a row-major matrix with `rows` rows, as polynomials.
fn times_unknowns(m: &PolyMatrix, rows: usize) -> Vec<Poly> {
    let n = m.len() / rows.max(1);
    (0..rows)
        .map(|k| {
            let mut out = Poly::zero();
            for i in 0..n {
                out += &(&m[k * n + i] * &Poly::var(q(i)));
            }
            out
        })
        .collect()
}

impl StrainCoordinates {
    /// `a = J q` as polynomials in the unknowns.
    pub fn of_unknowns(&self) -> Vec<Poly> {
        times_unknowns(&self.jacobian, self.count)
    }

    /// A polynomial in the coordinates written in the unknowns (a := J q).
    pub fn in_unknowns(&self, p: &Poly) -> Poly {
        let a = self.of_unknowns();
        let mut out = p.clone();
        for (k, ak) in a.iter().enumerate() {
            out = out.subs(coordinate(k), ak);
        }
        out
    }

    /// `b = T q` as polynomials in the unknowns.
    pub fn transport_of_unknowns(&self) -> Vec<Poly> {
        times_unknowns(&self.transport, self.count)
    }
}

/// The strain parts of an element's energy flow at one model order in its
/// strain coordinates: with `b = T q` the transport coordinates,
/// `drive_strain = bᵀ g` and
/// `strain_inflow = (V − ẋ_a) e(ξ = 0) − (V − ẋ_a − l̇) e(ξ = 1)`.
#[derive(Clone, Debug)]
pub struct CoordinateStrainFlow {
    /// Model order.
    pub order: ModelOrder,
    /// The whole gradient `∂V/∂a` (its linear part included).
    pub gradient: Vec<Poly>,
    /// The energy density at the element's ends, `[e(ξ = 0), e(ξ = 1)]`.
    pub end_density: [Poly; 2],
}

impl CoordinateStrainFlow {
    /// `drive_strain` and `strain_inflow` as polynomials in the coordinates
    /// `a_k` and transport coordinates `b_k`, given as polynomials.
    pub fn drive_and_inflow(&self, b: &[Poly]) -> (Poly, Poly) {
        let mut drive = Poly::zero();
        for (g, b) in self.gradient.iter().zip(b) {
            drive += &(g * b);
        }
        let ahead = &Poly::var(V) - &Poly::var(X_A_DOT);
        let inflow = &(&self.end_density[0] * &ahead)
            - &(&self.end_density[1] * &(&ahead - &Poly::var(L_DOT)));
        (drive, inflow)
    }
}

/// The strain energy of an element at one model order written in its
/// strain coordinates: `V(a)`, and the parts beyond linear of its gradient
/// and Hessian, so that `r_nl = Jᵀ g_nl(a)` and `∂r_nl/∂q = Jᵀ H_nl(a) J`
/// (a = J q: J does not depend on the state).
#[derive(Clone, Debug)]
pub struct CoordinateStrainEquations {
    /// Model order.
    pub order: ModelOrder,
    /// `V(a)`.
    pub energy: Poly,
    /// `∂V/∂a` beyond its linear part.
    pub nonlinear_gradient: Vec<Poly>,
    /// `∂²V/∂a²` beyond its constant part (row-major, symmetric).
    pub nonlinear_hessian: PolyMatrix,
}

impl ElementSpec {
    /// The element's strain coordinates (see [`StrainCoordinates`]).
    pub fn strain_coordinates(&self) -> StrainCoordinates {
        let n = self.ndof();
        let inv_l = Poly::var_pow(L, -1);
        let rates = VarSet::of(&(0..n).map(qd).collect::<Vec<_>>());
        let by_power = |p: &Poly| {
            let mut out: std::collections::BTreeMap<i32, Poly> = Default::default();
            for (m, c) in p.terms() {
                out.entry(m.exponent(XI))
                    .or_default()
                    .add_term(m.without(XI), c.clone());
            }
            out
        };
        let mut jacobian = Vec::new();
        let mut transport = Vec::new();
        let mut derivatives = Vec::new();
        let mut count = 0;
        for (field, value) in self.interpolants() {
            // The coordinates of a field are the coefficients of its first
            // axial derivative, or of the field itself where the measures
            // depend on it (the twist).
            let by_value = field.value.is_some();
            let local_of = |p: Poly| if by_value { p } else { p.diff(XI) * &inv_l };
            let first = local_of(value.clone());
            let moving = local_of(material_derivative(&value, n).zero_vars(&rates));
            let mut moving = by_power(&moving);
            let mut local = Poly::zero();
            for (power, coefficient) in by_power(&first) {
                jacobian.extend((0..n).map(|i| coefficient.diff(q(i))));
                let b = moving.remove(&power).unwrap_or_default();
                transport.extend((0..n).map(|i| b.diff(q(i))));
                local += &(Poly::var(coordinate(count)) * Poly::var_pow(XI, power));
                count += 1;
            }
            assert!(
                moving.is_empty(),
                "the transport rate of {} has powers of ξ its derivative lacks",
                field.field.name()
            );
            let mut d = local;
            let symbols = field
                .value
                .into_iter()
                .chain(field.derivatives.iter().copied());
            for (k, sym) in symbols.enumerate() {
                if k > 0 {
                    d = d.diff(XI) * &inv_l;
                }
                derivatives.push((sym, d.clone()));
            }
        }
        StrainCoordinates {
            count,
            jacobian,
            transport,
            derivatives,
        }
    }

    /// The strain energy density in the element's strain coordinates (a
    /// polynomial in ξ, l, the section and the coordinates).
    fn density_in_coordinates(
        &self,
        coordinates: &StrainCoordinates,
        measures: Measures,
        order: ModelOrder,
    ) -> Result<Poly, SeriesError> {
        let mut e = strain_energy_density(&self.strain_measures(measures)?, order);
        for (sym, value) in &coordinates.derivatives {
            e = e.subs(*sym, value);
        }
        Ok(e)
    }

    /// The strain parts of the element's energy flow for the given measures
    /// at model order `order` in its strain coordinates (see
    /// [`CoordinateStrainFlow`]).
    pub fn strain_flow_in_coordinates(
        &self,
        measures: Measures,
        order: ModelOrder,
    ) -> Result<CoordinateStrainFlow, SeriesError> {
        let coordinates = self.strain_coordinates();
        let e = self.density_in_coordinates(&coordinates, measures, order)?;
        let energy = e.integrate_unit(XI) * Poly::var(L);
        Ok(CoordinateStrainFlow {
            order,
            gradient: (0..coordinates.count)
                .map(|k| energy.diff(coordinate(k)))
                .collect(),
            end_density: [e.subs(XI, &Poly::zero()), e.subs(XI, &Poly::one())],
        })
    }

    /// The strain energy for the given measures at model order `order` in
    /// the element's strain coordinates (see [`CoordinateStrainEquations`]).
    pub fn strain_in_coordinates(
        &self,
        measures: Measures,
        order: ModelOrder,
    ) -> Result<CoordinateStrainEquations, SeriesError> {
        let coordinates = self.strain_coordinates();
        let e = self.density_in_coordinates(&coordinates, measures, order)?;
        let energy = e.integrate_unit(XI) * Poly::var(L);
        let na = coordinates.count;
        let vars = VarSet::of(&(0..na).map(coordinate).collect::<Vec<_>>());
        let nonlinear_gradient: Vec<Poly> = (0..na)
            .map(|k| {
                energy
                    .diff(coordinate(k))
                    .filter(|m| m.degree_in(&vars) >= 2)
            })
            .collect();
        let nonlinear_hessian = matrix(na, |i, j| nonlinear_gradient[i].diff(coordinate(j)));
        Ok(CoordinateStrainEquations {
            order,
            energy,
            nonlinear_gradient,
            nonlinear_hessian,
        })
    }
}

/// Coupling group of the strain energy: terms in u and a lateral field.
pub const AXIAL_BENDING: u8 = 1;
/// Coupling group: terms in both lateral fields v and w.
pub const BENDING_BENDING: u8 = 2;
/// Coupling group: terms in the twist and a lateral field.
pub const BENDING_TORSION: u8 = 4;
/// Every coupling group.
pub const ALL_COUPLINGS: u8 = AXIAL_BENDING | BENDING_BENDING | BENDING_TORSION;
/// The model orders whose coupling groups can be switched off (the whole
/// energy, order 6, is kept whole).
pub const COUPLING_ORDERS: [ModelOrder; 2] = [ModelOrder::Third, ModelOrder::Fourth];

/// The coupling groups an element's fields have.
pub fn coupling_groups(fields: Fields) -> u8 {
    match fields {
        Fields::Xy | Fields::Xz => AXIAL_BENDING,
        Fields::Xyz => ALL_COUPLINGS,
    }
}

/// The strain energy's terms of one set of coupling groups (`mask`): the
/// terms that couple exactly these groups' fields (`mask = 0`: the terms of
/// one field alone, the quadratic energy among them), with the gradient
/// and Hessian beyond linear and the end densities of those terms. A scene
/// that switches groups off keeps the parts whose mask they do not touch.
#[derive(Clone, Debug, PartialEq)]
pub struct CouplingPart {
    /// The coupling groups of its terms.
    pub mask: u8,
    /// Its energy `V_mask(a)`.
    pub energy: Poly,
    /// `∂V_mask/∂a` beyond its linear part.
    pub nonlinear_gradient: Vec<Poly>,
    /// `∂²V_mask/∂a²` beyond its constant part (row-major).
    pub nonlinear_hessian: PolyMatrix,
    /// Its energy density at the element's ends.
    pub end_density: [Poly; 2],
}

impl ElementSpec {
    /// The field of each strain coordinate (each is the coefficient of one
    /// field's first axial derivative).
    pub fn coordinate_fields(&self, coordinates: &StrainCoordinates) -> Vec<Field> {
        let n = self.ndof();
        let dofs = self.dofs();
        (0..coordinates.count)
            .map(|k| {
                let column = (0..n)
                    .find(|&i| !coordinates.jacobian[k * n + i].is_zero())
                    .expect("every coordinate reads an unknown");
                dofs[column].field
            })
            .collect()
    }

    /// The coupling parts of a model order's strain energy (see
    /// [`CouplingPart`]), the empty ones left out; they sum to the whole.
    pub fn coupling_parts(
        &self,
        equations: &CoordinateStrainEquations,
        flow: &CoordinateStrainFlow,
    ) -> Vec<CouplingPart> {
        let coordinates = self.strain_coordinates();
        let fields = self.coordinate_fields(&coordinates);
        let na = coordinates.count;
        let of = |wanted: &[Field]| {
            VarSet::of(
                &(0..na)
                    .filter(|&k| wanted.contains(&fields[k]))
                    .map(coordinate)
                    .collect::<Vec<_>>(),
            )
        };
        let (axial, v, w, twist) = (
            of(&[Field::U]),
            of(&[Field::V]),
            of(&[Field::W]),
            of(&[Field::Phi]),
        );
        let mask = |m: &crate::poly::Monomial| {
            let (has_u, has_v, has_w, has_phi) = (
                m.contains_any(&axial),
                m.contains_any(&v),
                m.contains_any(&w),
                m.contains_any(&twist),
            );
            let lateral = has_v || has_w;
            u8::from(has_u && lateral) * AXIAL_BENDING
                + u8::from(has_v && has_w) * BENDING_BENDING
                + u8::from(has_phi && lateral) * BENDING_TORSION
        };
        let all = VarSet::of(&(0..na).map(coordinate).collect::<Vec<_>>());
        let mut parts = Vec::new();
        for m in 0..=ALL_COUPLINGS {
            let energy = equations.energy.filter(|t| mask(t) == m);
            if energy.is_zero() {
                continue;
            }
            let nonlinear_gradient: Vec<Poly> = (0..na)
                .map(|k| {
                    energy
                        .diff(coordinate(k))
                        .filter(|t| t.degree_in(&all) >= 2)
                })
                .collect();
            let nonlinear_hessian = matrix(na, |i, j| nonlinear_gradient[i].diff(coordinate(j)));
            let end_density = flow.end_density.clone().map(|e| e.filter(|t| mask(t) == m));
            parts.push(CouplingPart {
                mask: m,
                energy,
                nonlinear_gradient,
                nonlinear_hessian,
                end_density,
            });
        }
        parts
    }
}

/// The energy of an element's material and the power that flows into it
/// when the element slides and changes length (docs/telescopic.md, the
/// energy balance). With `w = ṗ − N q̇` the part of the material velocity
/// that the unknowns' rates do not carry (the sliding speed V and the
/// transport terms of the material derivative):
#[derive(Clone, Debug)]
pub struct EnergyEquations {
    /// Kinetic energy `½∫ρA|ṗ|² dx` of the material now in the element
    /// (plus, for a spatial element, the rotary part to degree 2,
    /// [`ElementSpec::rotary_kinetic_energy`]),
    /// ṗ relative to the joint frame (V and the transport terms included).
    pub kinetic: Poly,
    /// `∫ρA (a − g)·w dx`: the power of the inertia and gravity forces on
    /// the transport velocity, the inertia part of the drive power; for a
    /// spatial element plus the section's inertia moments' power on the
    /// transport part of its rotation rate,
    /// `∫ w_θ·(J_s Ω̇_s + Ω_s × J_s Ω_s) dx` to degree 2 in the state (see
    /// `rotary_flow_density`).
    pub drive_inertia: Poly,
    /// `[½ρA|ṗ|²(V − ẋ)]` at ξ = 0 minus at ξ = 1, ẋ = ẋ_a + ξ l̇ the speed of
    /// the element end: the kinetic energy the material carries in through
    /// the element's ends; for a spatial element plus the rotational part
    /// `[½Ω_rᵀ J_s Ω_r (V − ẋ)]` (to degree 2).
    pub kinetic_inflow: Poly,
}

/// The strain part of an element's energy flow at one model order.
#[derive(Clone, Debug)]
pub struct StrainFlowEquations {
    /// Model order.
    pub order: ModelOrder,
    /// `∫ Σ_s ∂e/∂s · ∂_x^k δf dx`, δf = Df/Dt − N q̇ the transport part of a
    /// field's material rate and s = ∂_x^k f: the virtual strain work along
    /// the transport velocity, the strain part of the drive power.
    pub drive_strain: Poly,
    /// `[e (V − ẋ)]` at ξ = 0 minus at ξ = 1: the strain energy the material
    /// carries in through the element's ends (e is discontinuous at nodes,
    /// so this does not cancel between the elements of a segment).
    pub strain_inflow: Poly,
}

/// `V − ẋ(ξ)`, ẋ = ẋ_a + ξ l̇: the material's speed relative to the point
/// of the element at ξ (positive: material passes it towards the tip).
fn relative_flow_speed() -> Poly {
    &(&Poly::var(V) - &Poly::var(X_A_DOT)) - &(Poly::var(XI) * Poly::var(L_DOT))
}

/// `f(ξ = 0) − f(ξ = 1)`.
fn inflow(f: &Poly) -> Poly {
    &f.subs(XI, &Poly::zero()) - &f.subs(XI, &Poly::one())
}

impl ElementSpec {
    /// The element's kinetic energy and the inertia parts of its energy
    /// flow (see [`EnergyEquations`]).
    pub fn energy(&self) -> EnergyEquations {
        let n = self.ndof();
        let p = self.position();
        let p_dot = p.clone().map(|c| material_derivative(&c, n));
        let p_ddot = p_dot.clone().map(|c| material_derivative(&c, n));
        let a = absolute_acceleration(&p, &p_dot, &p_ddot);
        let gravity = [G_X, G_Y, G_Z].map(Poly::var);
        let rates = VarSet::of(&(0..n).map(qd).collect::<Vec<_>>());
        let rho_a = Poly::var(RHO_A);
        let mut speed_squared = Poly::zero();
        let mut power = Poly::zero();
        for c in 0..3 {
            speed_squared += &(&p_dot[c] * &p_dot[c]);
            let w = p_dot[c].zero_vars(&rates);
            if !w.is_zero() {
                power += &((&a[c] - &gravity[c]) * w);
            }
        }
        let density = speed_squared.scale(&rat(1, 2)) * &rho_a;
        let mut drive_inertia = power.integrate_unit(XI) * (&rho_a * &Poly::var(L));
        let mut kinetic_inflow = inflow(&(&density * &relative_flow_speed()));
        if let Some(section) = self.section_rotation() {
            let inertia = [RHO_IP, RHO_IY, RHO_IZ].map(Poly::var);
            let (drive, carried) = rotary_flow_density(&section, &inertia, n);
            drive_inertia += &(drive.integrate_unit(XI) * Poly::var(L));
            kinetic_inflow += &inflow(&carried);
        }
        EnergyEquations {
            kinetic: &(density.integrate_unit(XI) * Poly::var(L)) + &self.rotary_kinetic_energy(),
            drive_inertia,
            kinetic_inflow,
        }
    }

    /// The strain parts of the element's energy flow for the given measures
    /// at model order `order` (see [`StrainFlowEquations`]): they depend on
    /// the energy density only.
    pub fn strain_flow(
        &self,
        measures: Measures,
        order: ModelOrder,
    ) -> Result<StrainFlowEquations, SeriesError> {
        let n = self.ndof();
        let density = strain_energy_density(&self.strain_measures(measures)?, order);
        let rates = VarSet::of(&(0..n).map(qd).collect::<Vec<_>>());
        // (s, ∂_x^k f, ∂_x^k δf) for every field derivative s = ∂_x^k f.
        let mut derivatives = Vec::new();
        for (field, value) in self.interpolants() {
            let transport = material_derivative(&value, n).zero_vars(&rates);
            let rates = field.quantities(&transport);
            for ((sym, d), (_, t)) in field.quantities(&value).into_iter().zip(rates) {
                derivatives.push((sym, d, t));
            }
        }
        let substitute = |p: &Poly| {
            let mut e = p.clone();
            for (sym, d, _) in &derivatives {
                e = e.subs(*sym, d);
            }
            e
        };
        let mut power = Poly::zero();
        for (sym, _, transport) in &derivatives {
            let de = density.diff(*sym);
            if !de.is_zero() {
                power += &(substitute(&de) * transport);
            }
        }
        Ok(StrainFlowEquations {
            order,
            drive_strain: power.integrate_unit(XI) * Poly::var(L),
            strain_inflow: inflow(&(substitute(&density) * relative_flow_speed())),
        })
    }
}

/// The unknowns of a point mass at a node: the values of the element's
/// fields there (u, then the lateral ones), in this order.
pub fn point_mass_fields(fields: Fields) -> Vec<Field> {
    fields
        .fields()
        .into_iter()
        .filter(|f| f.component().is_some())
        .collect()
}

/// Position, velocity and absolute acceleration of a point mass at the
/// axial place `x_a` displaced by the values of [`point_mass_fields`], and
/// how many unknowns it has.
fn point_mass_motion(fields: Fields) -> ([Poly; 3], [Poly; 3], [Poly; 3], usize) {
    let unknowns = point_mass_fields(fields);
    let n = unknowns.len();
    let mut p: [Poly; 3] = std::array::from_fn(|_| Poly::zero());
    p[0] = Poly::var(X_A);
    for (i, f) in unknowns.into_iter().enumerate() {
        p[f.component().expect("a displacement field")] += &Poly::var(q(i));
    }
    let p_dot = p.clone().map(|c| material_derivative(&c, n));
    let p_ddot = p_dot.clone().map(|c| material_derivative(&c, n));
    let a = absolute_acceleration(&p, &p_dot, &p_ddot);
    (p, p_dot, a, n)
}

/// Kinetic energy and drive power of a point mass (see [`point_mass_inertia`]):
/// `½ m_p|ṗ|²` and `m_p (a − g)·w`, w = ṗ − ∂p/∂q q̇ = (ẋ_a, 0, 0). Nothing
/// flows through a point.
pub fn point_mass_energy(fields: Fields) -> (Poly, Poly) {
    let (_, p_dot, a, n) = point_mass_motion(fields);
    let gravity = [G_X, G_Y, G_Z].map(Poly::var);
    let rates = VarSet::of(&(0..n).map(qd).collect::<Vec<_>>());
    let (mut speed_squared, mut power) = (Poly::zero(), Poly::zero());
    for c in 0..3 {
        speed_squared += &(&p_dot[c] * &p_dot[c]);
        power += &((&a[c] - &gravity[c]) * p_dot[c].zero_vars(&rates));
    }
    let mass = Poly::var(POINT_MASS);
    (speed_squared.scale(&rat(1, 2)) * &mass, power * mass)
}

/// The tip unknowns a payload's rotation reads, `(field, derivative)` in
/// this order: the axial and lateral slopes and the twist, nodal unknowns of
/// the cubic-axial element only (the plain element's u' is not nodal).
pub fn payload_unknowns(fields: Fields) -> Vec<(Field, u8)> {
    let mut out = vec![(Field::U, 1)];
    out.extend(fields.lateral().into_iter().map(|f| (f, 1)));
    if fields.is_spatial() {
        out.push((Field::Phi, 0));
    }
    out
}

/// The tip section's rotation in the payload's unknowns
/// ([`payload_unknowns`]): the small-strain measures' frame `R(t) R_x(φ)`
/// to degree 2, its angular velocity to degree 1; the fields a plane lacks
/// are zero (its frame turns about the plane's normal only).
fn payload_rotation(fields: Fields) -> (SectionRotation, usize) {
    payload_rotation_to(fields, 1)
}

/// [`payload_rotation`] with the angular velocity to `degree` (1 or 2).
fn payload_rotation_to(fields: Fields, degree: i32) -> (SectionRotation, usize) {
    let unknowns = payload_unknowns(fields);
    let n = unknowns.len();
    let t2 = crate::poly::Truncation::total(state_vars(n), 2);
    let frame = section_frame(Kinematics::SmallStrain, &kinematic_truncation(2))
        .expect("the smallest-rotation frame is a convergent series");
    let symbol = |field: Field| match field {
        Field::U => U1,
        Field::V => V1,
        Field::W => W1,
        Field::Phi => PHI,
    };
    let in_unknowns = |p: &Poly| {
        let mut out = p.clone();
        for field in [Field::U, Field::V, Field::W, Field::Phi] {
            let value = unknowns
                .iter()
                .position(|(f, _)| *f == field)
                .map_or_else(Poly::zero, |i| Poly::var(q(i)));
            out = out.subs_trunc(symbol(field), &value, Some(&t2));
        }
        out
    };
    let lambda: Mat3 = frame.map(|row| row.map(|e| in_unknowns(&e)));
    (SectionRotation::to_degree(lambda, n, degree), n)
}

/// The principal moments of inertia of a payload, `diag(J_x, J_y, J_z)` in
/// the tip section's axes.
fn payload_moments() -> [Poly; 3] {
    [PAYLOAD_JX, PAYLOAD_JY, PAYLOAD_JZ].map(Poly::var)
}

/// The rotary inertia of a rigid payload at the tip (principal moments
/// `J_x, J_y, J_z` about the tip section's axes): the residual
/// `δθ_sᵀ(J Ω̇_s + Ω_s × J Ω_s)` of the element's section rotary inertia
/// ([`ElementSpec::rotary_inertia`]) at one section, linear in the state,
/// with the reference motion whole, split into mass, reference and flow
/// parts (no flow: the tip section's frame reads only the tip's nodal
/// unknowns). In a plane only the moment about its normal acts.
pub fn payload_inertia(fields: Fields) -> InertiaEquations {
    let (section, n) = payload_rotation(fields);
    split_inertia(rotary_residual(&section, &payload_moments(), n), n)
}

/// The payload's rotational kinetic energy relative to the joint frame,
/// `½ Ω_rᵀ J Ω_r` (see [`payload_inertia`]), to degree 2 in the state.
pub fn payload_kinetic_energy(fields: Fields) -> Poly {
    let (section, n) = payload_rotation(fields);
    rotary_kinetic_density(&section, &payload_moments(), n)
}

/// Splits an inertia residual (linear in the state) into mass, reference and
/// flow parts.
fn split_inertia(residual: Vec<Poly>, n: usize) -> InertiaEquations {
    let states = state_vars(n);
    let mass = matrix(n, |i, j| residual[i].diff(qdd(j)));
    let flow_vars = flow_inputs();
    let accel_vars = VarSet::of(&(0..n).map(qdd).collect::<Vec<_>>());
    let split = |keep_flow: bool| -> LinearPart {
        let part: Vec<Poly> = residual
            .iter()
            .map(|r| {
                r.filter(|m| {
                    !m.contains_any(&accel_vars) && m.contains_any(&flow_vars) == keep_flow
                })
            })
            .collect();
        for r in &part {
            assert!(
                r.max_degree_in(&states).unwrap_or(0) <= 1,
                "inertia residual must be linear in the state"
            );
        }
        LinearPart {
            c: matrix(n, |i, j| part[i].diff(qd(j))),
            k: matrix(n, |i, j| part[i].diff(q(j))),
            f: part.iter().map(|r| -r.zero_vars(&states)).collect(),
        }
    };
    InertiaEquations {
        mass,
        reference: split(false),
        flow: split(true),
        residual,
    }
}

/// Inertia and gravity of a point mass `m_p` at the axial place `x_a` (moving
/// with `ẋ_a`), displaced by the unknowns of [`point_mass_fields`] (`[u, s]`,
/// s = v for x-y, w for x-z): `r = −m_p (g − a)·∂p/∂q`, the same
/// acceleration as the beam's particles.
pub fn point_mass_inertia(fields: Fields) -> InertiaEquations {
    let (p, _, a, n) = point_mass_motion(fields);
    let gravity = [G_X, G_Y, G_Z].map(Poly::var);
    let residual = (0..n)
        .map(|i| {
            let mut s = Poly::zero();
            for c in 0..3 {
                s += &(p[c].diff(q(i)) * (&gravity[c] - &a[c]));
            }
            -(s * Poly::var(POINT_MASS))
        })
        .collect();
    split_inertia(residual, n)
}

/// A point mass's coupling with a joint whose rotation is an unknown (see
/// [`ElementSpec::joint_coupling`]): `H = m_p p × (a − g)`, exact.
pub fn point_mass_joint_coupling(fields: Fields) -> JointCoupling {
    let (p, _, a, n) = point_mass_motion(fields);
    let gravity = [G_X, G_Y, G_Z].map(Poly::var);
    let force: [Poly; 3] = std::array::from_fn(|c| &a[c] - &gravity[c]);
    let mass = Poly::var(POINT_MASS);
    let moment = cross(&p, &force).map(|c| c * &mass);
    JointCoupling::of(moment, &point_mass_inertia(fields).residual, n)
}

/// A payload's coupling with a joint whose rotation is an unknown (see
/// [`ElementSpec::joint_coupling`]): `H = Λ(J Ω̇ + Ω × J Ω)` of the tip
/// section, to degree 2 in the state.
pub fn payload_joint_coupling(fields: Fields) -> JointCoupling {
    let (section, n) = payload_rotation_to(fields, 2);
    let moment = rotary_moment(&section, &payload_moments(), n);
    JointCoupling::of(moment, &payload_inertia(fields).residual, n)
}

/// Builds an `n × n` row-major matrix.
pub fn matrix(n: usize, mut entry: impl FnMut(usize, usize) -> Poly) -> PolyMatrix {
    let mut m = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            m.push(entry(i, j));
        }
    }
    m
}

/// Whether a row-major matrix is symmetric.
pub fn is_symmetric(m: &PolyMatrix, n: usize) -> bool {
    (0..n).all(|i| (0..i).all(|j| m[i * n + j] == m[j * n + i]))
}

/// `½` as a polynomial (handy in tests).
pub fn half() -> Poly {
    Poly::constant(rat(1, 2))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::Kinematics;
    use crate::poly::Monomial;

    const SECOND: Measures = Measures {
        kinematics: Kinematics::SecondOrder,
        kinematic_order: 2,
    };

    fn spec(fields: Fields, element: ElementKind) -> ElementSpec {
        ElementSpec { fields, element }
    }

    /// The coupling parts of the seed's third-order planar energy: the
    /// quadratic and single-field terms, and the axial-bending ones (each
    /// holding an axial and a lateral coordinate, the `u' v'²` of the
    /// geometric stiffening among them); together the whole energy.
    #[test]
    fn coupling_parts_sort_the_terms_by_their_fields() {
        let s = spec(Fields::Xy, ElementKind::Plain);
        let eq = s.strain_in_coordinates(SECOND, ModelOrder::Third).unwrap();
        let flow = s
            .strain_flow_in_coordinates(SECOND, ModelOrder::Third)
            .unwrap();
        let parts = s.coupling_parts(&eq, &flow);
        assert_eq!(
            parts.iter().map(|p| p.mask).collect::<Vec<_>>(),
            vec![0, AXIAL_BENDING]
        );
        let coordinates = s.strain_coordinates();
        let fields = s.coordinate_fields(&coordinates);
        let of = |f: Field| {
            VarSet::of(
                &(0..coordinates.count)
                    .filter(|&k| fields[k] == f)
                    .map(coordinate)
                    .collect::<Vec<_>>(),
            )
        };
        let (u, v) = (of(Field::U), of(Field::V));
        assert!(!parts[1].energy.is_zero());
        for (m, _) in parts[1].energy.terms() {
            assert!(m.contains_any(&u) && m.contains_any(&v), "{m:?}");
        }
        for (m, _) in parts[0].energy.terms() {
            assert!(!(m.contains_any(&u) && m.contains_any(&v)), "{m:?}");
        }
        assert_eq!(&parts[0].energy + &parts[1].energy, eq.energy);
    }

    /// Coefficient of `c·l^k` in an entry that must be exactly that.
    fn single(p: &Poly, c: Var, k: i32) -> crate::poly::Rational {
        assert_eq!(p.len(), 1, "{p}");
        p.coeff(&Monomial::from_pairs(&[(c, 1), (L, k)]))
    }

    /// Textbook bar and Euler-Bernoulli matrices (e.g. Przemieniecki, Theory of
    /// Matrix Structural Analysis, 1968): EA/l [1 −1; −1 1], EI/l³ [12 6l …],
    /// ρAl/6 [2 1; 1 2], ρAl/420 [156 22l 54 −13l; …].
    #[test]
    fn order_two_plain_matrices_are_the_textbook_ones() {
        let s = spec(Fields::Xy, ElementKind::Plain);
        let st = s.strain(SECOND, ModelOrder::Linear).unwrap();
        let k = &st.stiffness;
        let n = 6;
        assert_eq!(single(&k[0], EA, -1), rat(1, 1));
        assert_eq!(single(&k[3], EA, -1), rat(-1, 1));
        let bend = [
            [12, 6, -12, 6],
            [6, 4, -6, 2],
            [-12, -6, 12, -6],
            [6, 2, -6, 4],
        ];
        let lat = [1, 2, 4, 5];
        for (a, &i) in lat.iter().enumerate() {
            for (b, &j) in lat.iter().enumerate() {
                let slope_powers = (i % 3 == 2) as i32 + (j % 3 == 2) as i32;
                assert_eq!(
                    single(&k[i * n + j], EIZ, slope_powers - 3),
                    rat(bend[a][b], 1),
                    "K[{i}][{j}]"
                );
            }
        }
        assert!(st.nonlinear_residual.iter().all(Poly::is_zero));
        let m = s.inertia().mass;
        assert_eq!(single(&m[0], RHO_A, 1), rat(2, 6));
        assert_eq!(single(&m[3], RHO_A, 1), rat(1, 6));
        let cm = [
            [156, 22, 54, -13],
            [22, 4, 13, -3],
            [54, 13, 156, -22],
            [-13, -3, -22, 4],
        ];
        for (a, &i) in lat.iter().enumerate() {
            for (b, &j) in lat.iter().enumerate() {
                let slope_powers = (i % 3 == 2) as i32 + (j % 3 == 2) as i32;
                assert_eq!(
                    single(&m[i * n + j], RHO_A, 1 + slope_powers),
                    rat(cm[a][b], 420),
                    "M[{i}][{j}]"
                );
            }
        }
    }

    #[test]
    fn strain_tangents_are_symmetric_and_order_independent_when_linear() {
        for fields in Fields::ALL {
            for interp in ElementKind::ALL {
                let s = spec(fields, interp);
                let n = s.ndof();
                let k2 = s.strain(SECOND, ModelOrder::Linear).unwrap().stiffness;
                for kinematics in Kinematics::ALL {
                    let m = Measures::of(kinematics);
                    for order in crate::catalogue::model_orders_of(fields, m) {
                        let st = s.strain(m, order).unwrap();
                        assert_eq!(st.stiffness, k2, "{kinematics} {order:?}");
                        assert!(is_symmetric(&st.nonlinear_tangent, n));
                    }
                }
                assert!(is_symmetric(&k2, n));
                assert!(is_symmetric(&s.inertia().mass, n));
            }
        }
    }

    /// The linear model (N = 2) is the same for both measure families, so
    /// it is emitted once; above it they differ.
    #[test]
    fn both_families_share_the_linear_strain_equations_only() {
        for fields in Fields::ALL {
            for interp in ElementKind::ALL {
                let s = spec(fields, interp);
                let of = |k: Kinematics, order| s.strain(Measures::of(k), order).unwrap();
                let (a, b) = (
                    of(Kinematics::SmallStrain, ModelOrder::Linear),
                    of(Kinematics::SecondOrder, ModelOrder::Linear),
                );
                assert_eq!(a.energy, b.energy);
                assert!(a.nonlinear_residual.iter().all(Poly::is_zero));
                let (a, b) = (
                    of(Kinematics::SmallStrain, ModelOrder::Third),
                    of(Kinematics::SecondOrder, ModelOrder::Third),
                );
                assert_ne!(a.energy, b.energy);
            }
        }
    }

    /// The strain equations in coordinates, composed with `a = J q`, are
    /// exactly the direct ones: the energy, `r_nl = Jᵀ g_nl` and
    /// `∂r_nl/∂q = Jᵀ H_nl J`, and the linear stiffness `K = Jᵀ ∇²V₂ J`.
    #[test]
    fn strain_in_coordinates_composes_to_the_direct_strain_equations() {
        for fields in Fields::ALL {
            for interp in ElementKind::ALL {
                let s = spec(fields, interp);
                let n = s.ndof();
                let c = s.strain_coordinates();
                let na = c.count;
                let planar = if interp == ElementKind::Plain { 4 } else { 6 };
                // The spatial element adds w' (3 coefficients, as v') and the
                // twist's values.
                let twist = if interp == ElementKind::Plain { 2 } else { 4 };
                let spatial = planar + 3 + twist;
                assert_eq!(na, if fields.is_spatial() { spatial } else { planar });
                let j = |k: usize, i: usize| &c.jacobian[k * n + i];
                for kinematics in Kinematics::ALL {
                    let m = Measures::of(kinematics);
                    for order in crate::catalogue::model_orders_of(fields, m) {
                        let what = format!("{fields:?} {interp:?} {kinematics} {order:?}");
                        let direct = s.strain(m, order).unwrap();
                        let coords = s.strain_in_coordinates(m, order).unwrap();
                        assert_eq!(c.in_unknowns(&coords.energy), direct.energy, "{what}");
                        assert!(is_symmetric(&coords.nonlinear_hessian, na));
                        let g: Vec<Poly> = coords
                            .nonlinear_gradient
                            .iter()
                            .map(|g| c.in_unknowns(g))
                            .collect();
                        let h: Vec<Poly> = coords
                            .nonlinear_hessian
                            .iter()
                            .map(|h| c.in_unknowns(h))
                            .collect();
                        for i in 0..n {
                            let mut r = Poly::zero();
                            for k in 0..na {
                                r += &(j(k, i) * &g[k]);
                            }
                            assert_eq!(r, direct.nonlinear_residual[i], "{what} r[{i}]");
                            for m in i..n {
                                let mut t = Poly::zero();
                                for k in 0..na {
                                    for l in 0..na {
                                        t += &(&(j(k, i) * &h[k * na + l]) * j(l, m));
                                    }
                                }
                                assert_eq!(
                                    t,
                                    direct.nonlinear_tangent[i * n + m],
                                    "{what} k[{i}][{m}]"
                                );
                            }
                        }
                        if order == ModelOrder::Linear {
                            let quadratic = &coords.energy;
                            for i in 0..n {
                                for m in 0..n {
                                    let mut k2 = Poly::zero();
                                    for k in 0..na {
                                        for l in 0..na {
                                            let h =
                                                quadratic.diff(coordinate(k)).diff(coordinate(l));
                                            k2 += &(&(j(k, i) * &h) * j(l, m));
                                        }
                                    }
                                    assert_eq!(k2, direct.stiffness[i * n + m], "{what} K");
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    /// The strain parts of the energy flow in coordinates, composed with
    /// `a = J q` and `b = T q`, are exactly the direct ones.
    #[test]
    fn strain_flow_in_coordinates_composes_to_the_direct_flow() {
        for fields in Fields::ALL {
            for interp in ElementKind::ALL {
                let s = spec(fields, interp);
                let c = s.strain_coordinates();
                let b = c.transport_of_unknowns();
                for kinematics in Kinematics::ALL {
                    let m = Measures::of(kinematics);
                    for order in crate::catalogue::model_orders_of(fields, m) {
                        let what = format!("{fields:?} {interp:?} {kinematics} {order:?}");
                        let direct = s.strain_flow(m, order).unwrap();
                        let coords = s.strain_flow_in_coordinates(m, order).unwrap();
                        let (drive, inflow) = coords.drive_and_inflow(&b);
                        assert_eq!(c.in_unknowns(&drive), direct.drive_strain, "{what}");
                        assert_eq!(c.in_unknowns(&inflow), direct.strain_inflow, "{what}");
                    }
                }
            }
        }
    }

    /// The motion inputs, set to zero where a balance holds only relative
    /// to an inertial joint frame.
    fn motion_inputs() -> VarSet {
        VarSet::of(&[
            OMEGA_X,
            OMEGA_Y,
            OMEGA_Z,
            OMEGA_DOT_X,
            OMEGA_DOT_Y,
            OMEGA_DOT_Z,
            A_G_X,
            A_G_Y,
            A_G_Z,
            G_X,
            G_Y,
            G_Z,
        ])
    }

    /// `dT/dt` and `q̇ᵀ(−Q) + flow` with the joint frame inertial (the
    /// motion inputs zero), for a kinetic energy T, the inertia residual −Q
    /// of the same `n` unknowns and the power `flow` of what else moves.
    fn energy_rate_and_power(
        kinetic: &Poly,
        inertia: &InertiaEquations,
        flow: &Poly,
        n: usize,
    ) -> (Poly, Poly) {
        let rate = crate::kinematics::material_derivative(kinetic, n);
        let mut power = flow.clone();
        for i in 0..n {
            power += &(&inertia.residual[i] * &Poly::var(qd(i)));
        }
        let still = motion_inputs();
        (rate.zero_vars(&still), power.zero_vars(&still))
    }

    /// Reynolds' transport theorem over the element, exactly: with the joint
    /// frame inertial, `dT/dt = q̇ᵀ(−Q) + drive_inertia + kinetic_inflow`,
    /// −Q being the inertia residual (docs/telescopic.md), the section's
    /// rotary inertia included. The rotary parts are truncated to degree 2
    /// in the state, yet the balance is exact: at degree 2 the rotational
    /// energy is `½∫(Dθ/Dt)ᵀ J_s (Dθ/Dt) dx` with θ linear in q, and the
    /// truncated residual is exactly its Lagrange/d'Alembert term
    /// `∫ ∂θ/∂q_iᵀ J_s D²θ/Dt² dx` (with the joint at rest the gyroscopic
    /// term starts at degree 2 and the frame's second-order part enters
    /// neither), so nothing beyond the truncation is left to compare.
    #[test]
    fn kinetic_energy_rate_is_the_inertia_power_plus_the_inflow() {
        for fields in Fields::ALL {
            for interp in ElementKind::ALL {
                let s = spec(fields, interp);
                let n = s.ndof();
                let energy = s.energy();
                let inertia = s.inertia();
                let flow = &energy.drive_inertia + &energy.kinetic_inflow;
                let (rate, power) = energy_rate_and_power(&energy.kinetic, &inertia, &flow, n);
                assert_eq!(rate, power, "{fields:?} {interp:?}");
                let still = motion_inputs();
                // The rotary parts are there and carry flow terms: without
                // them the balance fails for a spatial element.
                let rotary = VarSet::of(&[RHO_IP, RHO_IY, RHO_IZ]);
                let rotary_flow =
                    |p: &Poly| p.zero_vars(&still).filter(|m| m.contains_any(&rotary));
                assert_eq!(
                    rotary_flow(&energy.drive_inertia).is_zero(),
                    !fields.is_spatial(),
                    "{fields:?} {interp:?}"
                );
                assert_eq!(
                    rotary_flow(&energy.kinetic_inflow).is_zero(),
                    !fields.is_spatial(),
                    "{fields:?} {interp:?}"
                );
                // A fixed, non-sliding element: T = ½ q̇ᵀ M q̇.
                let flows = flow_inputs();
                let mut half_m = Poly::zero();
                for i in 0..n {
                    for j in 0..n {
                        half_m +=
                            &(&inertia.mass[i * n + j] * &(Poly::var(qd(i)) * Poly::var(qd(j))));
                    }
                }
                assert_eq!(energy.kinetic.zero_vars(&flows), half_m.scale(&rat(1, 2)));
                assert!(energy.drive_inertia.zero_vars(&flows).is_zero());
                assert!(energy.kinetic_inflow.zero_vars(&flows).is_zero());
            }
        }
    }

    /// The joint coupling's moment and the inertia residual come from one
    /// virtual work: the mass coupling is symmetric, `∂H_k/∂q̈_j = ∂r_j/∂ω̇_k`,
    /// the rigid inertia `∂H/∂ω̇` is symmetric, and with the joint turning
    /// freely (no gravity, joint origin at rest, fixed length) the inertia
    /// forces' power on the unknowns and on the joint's rotation is the
    /// rate of the inertial kinetic energy, `q̇ᵀr + ω·H = dT/dt` — exactly for
    /// the translation, to the rotary inertia's degree 2 for the sections.
    #[test]
    fn joint_coupling_shares_the_inertia_virtual_work() {
        let still = VarSet::of(&[A_G_X, A_G_Y, A_G_Z, G_X, G_Y, G_Z]);
        let flows = flow_inputs();
        let check =
            |what: &str, coupling: &JointCoupling, n: usize, kinetic: Poly, residual: &[Poly]| {
                for k in 0..3 {
                    for j in 0..n {
                        assert_eq!(
                            coupling.moment_q_ddot[k * n + j],
                            coupling.residual_motion[j * 12 + 3 + k],
                            "{what}: mass coupling ({k}, {j})"
                        );
                    }
                    for j in 0..3 {
                        assert_eq!(
                            coupling.moment_motion[k * 12 + 3 + j],
                            coupling.moment_motion[j * 12 + 3 + k],
                            "{what}: rigid inertia ({k}, {j})"
                        );
                    }
                }
                let t2 = crate::poly::Truncation::total(state_vars(n), 2);
                let omega = [OMEGA_X, OMEGA_Y, OMEGA_Z].map(Poly::var);
                let mut power = Poly::zero();
                for (i, r) in residual.iter().enumerate() {
                    power += &(r * &Poly::var(qd(i)));
                }
                for (w, h) in omega.iter().zip(&coupling.moment) {
                    power += &(w * h);
                }
                let rate = material_derivative(&kinetic, n);
                let reduce = |p: &Poly| p.zero_vars(&still).zero_vars(&flows).truncate(&t2);
                assert_eq!(reduce(&rate), reduce(&power), "{what}: power balance");
            };
        for fields in Fields::ALL {
            for interp in ElementKind::ALL {
                let s = spec(fields, interp);
                let n = s.ndof();
                let inertia = s.inertia();
                let coupling = s.joint_coupling(&inertia);
                // T = ½∫ρA|ṗ + ω × p|² dx + ½∫Ω_sᵀ J_s Ω_s dx.
                let p = s.position();
                let p_dot = p.clone().map(|c| material_derivative(&c, n));
                let omega = [OMEGA_X, OMEGA_Y, OMEGA_Z].map(Poly::var);
                let turn = cross(&omega, &p);
                let mut density = Poly::zero();
                for c in 0..3 {
                    let v = &p_dot[c] + &turn[c];
                    density += &(&v * &v);
                }
                let mut kinetic = density.integrate_unit(XI)
                    * Poly::var(RHO_A)
                    * Poly::var(L)
                    * Poly::constant(rat(1, 2));
                if let Some(section) = s.section_rotation_to(2) {
                    let t2 = crate::poly::Truncation::total(state_vars(n), 2);
                    let j = [RHO_IP, RHO_IY, RHO_IZ];
                    let mut rotary = Poly::zero();
                    for (w, j) in section.angular_velocity.iter().zip(j) {
                        rotary += &w.mul_trunc(w, Some(&t2)).mul_trunc(&Poly::var(j), None);
                    }
                    kinetic +=
                        &(rotary.integrate_unit(XI) * Poly::var(L) * Poly::constant(rat(1, 2)));
                }
                check(
                    &format!("{fields:?} {interp:?}"),
                    &coupling,
                    n,
                    kinetic,
                    &inertia.residual,
                );
            }
        }
        for fields in Fields::ALL {
            let (p, p_dot, _, n) = point_mass_motion(fields);
            let omega = [OMEGA_X, OMEGA_Y, OMEGA_Z].map(Poly::var);
            let turn = cross(&omega, &p);
            let mut kinetic = Poly::zero();
            for c in 0..3 {
                let v = &p_dot[c] + &turn[c];
                kinetic += &(&v * &v);
            }
            let kinetic = kinetic * Poly::var(POINT_MASS) * Poly::constant(rat(1, 2));
            let coupling = point_mass_joint_coupling(fields);
            check(
                &format!("{fields:?} point mass"),
                &coupling,
                n,
                kinetic,
                &point_mass_inertia(fields).residual,
            );
            let (section, n) = payload_rotation_to(fields, 2);
            let t2 = crate::poly::Truncation::total(state_vars(n), 2);
            let mut kinetic = Poly::zero();
            for (w, j) in section.angular_velocity.iter().zip(payload_moments()) {
                kinetic += &w.mul_trunc(w, Some(&t2)).mul_trunc(&j, None);
            }
            let kinetic = kinetic * Poly::constant(rat(1, 2));
            check(
                &format!("{fields:?} payload"),
                &payload_joint_coupling(fields),
                n,
                kinetic,
                &payload_inertia(fields).residual,
            );
        }
    }

    /// A tip payload needs no drive or inflow part: its frame reads the tip's
    /// nodal slopes and twist only, whose rates are the unknowns' rates, so
    /// its rotation rate has no transport part and, with the joint frame
    /// inertial, `dT_p/dt = q̇ᵀ(−Q_p)` exactly (to the residual's degree, as
    /// for the section above).
    #[test]
    fn payload_kinetic_energy_rate_is_its_inertia_power() {
        for fields in Fields::ALL {
            let n = payload_unknowns(fields).len();
            let energy = payload_kinetic_energy(fields);
            let inertia = payload_inertia(fields);
            assert!(!energy.is_zero(), "{fields:?}");
            let flows = flow_inputs();
            assert_eq!(energy.zero_vars(&flows), energy, "{fields:?}");
            for r in &inertia.residual {
                assert_eq!(r.zero_vars(&flows), *r, "{fields:?}");
            }
            let (rate, power) = energy_rate_and_power(&energy, &inertia, &Poly::zero(), n);
            assert_eq!(rate, power, "{fields:?}");
        }
    }

    /// The same for the strain energy: `dU/dt = q̇ᵀ ∂U/∂q + ∂U/∂l l̇` and
    /// `∫ De/Dt dx = q̇ᵀ ∂U/∂q + drive_strain`, so
    /// `drive_strain + strain_inflow = ∂U/∂l · l̇` exactly.
    #[test]
    fn strain_energy_rate_is_the_strain_power_plus_the_inflow() {
        for fields in Fields::ALL {
            for interp in ElementKind::ALL {
                let s = spec(fields, interp);
                for kinematics in Kinematics::ALL {
                    let m = Measures::of(kinematics);
                    for order in crate::catalogue::model_orders_of(fields, m) {
                        let st = s.strain(m, order).unwrap();
                        let flow = s.strain_flow(m, order).unwrap();
                        assert!(st.energy.diff(X_A).is_zero());
                        assert_eq!(
                            &flow.drive_strain + &flow.strain_inflow,
                            st.energy.diff(L) * Poly::var(L_DOT),
                            "{fields:?} {interp:?} {kinematics} {order:?}"
                        );
                    }
                }
            }
        }
    }

    /// The clamp and a segment interface treat every unknown alike, except
    /// the axial slope of a cubic u, the axial strain (see [`ElementSpec::dofs`]).
    #[test]
    fn only_the_axial_strain_is_free_at_a_clamp_and_unshared_at_an_interface() {
        for fields in Fields::ALL {
            for element in ElementKind::ALL {
                for d in spec(fields, element).dofs() {
                    let strain = d.name == "u_x" || d.name == "phi_x";
                    assert_eq!(
                        strain,
                        element == ElementKind::CubicAxial
                            && matches!(d.field, Field::U | Field::Phi)
                            && d.derivative == 1
                    );
                    assert_eq!((d.clamped, d.shared), (!strain, !strain), "{d:?}");
                }
            }
        }
    }

    #[test]
    fn dof_layout_is_node_major() {
        let names = |s: ElementSpec| s.dofs().into_iter().map(|d| d.name).collect::<Vec<_>>();
        assert_eq!(
            names(spec(Fields::Xy, ElementKind::Plain)),
            ["u", "v", "v_x", "u", "v", "v_x"]
        );
        assert_eq!(
            names(spec(Fields::Xz, ElementKind::CubicAxial)),
            ["u", "u_x", "w", "w_x", "u", "u_x", "w", "w_x"]
        );
    }
}
