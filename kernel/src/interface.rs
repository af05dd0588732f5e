//! The element contract: the inputs every kernel takes and the trait every
//! generated variant implements.
//!
//! Conventions (FORMULATION.md sections 3 and 6):
//! - unknowns are node-major: the element's first node, then its second;
//!   per node the variant's [`BeamElement::DOFS`], each saying which field
//!   and derivative it is and how a mesh treats it;
//! - matrices are row-major `NDOF × NDOF` slices;
//! - every kernel *adds* into its outputs, so parts can be accumulated into
//!   one buffer; callers zero the buffers they want fresh;
//! - the total virtual work is `δW_inertia+gravity − δV_strain = −δqᵀ r`, so
//!   `r = 0` is the element's part of the equations of motion, and
//!
//!   `r = M q̈ + (G + C_flow) q̇ + (K + K_ref + K_flow) q + r_nl(q) − f − f_flow`.

#![allow(clippy::too_many_arguments)]

use crate::lanes::Lanes;

/// Section constants of an element (SI units).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Section {
    /// Axial stiffness EA, N.
    pub ea: f64,
    /// Bending stiffness EI_y (bending in the x-z plane), N m².
    pub eiy: f64,
    /// Bending stiffness EI_z (bending in the x-y plane), N m².
    pub eiz: f64,
    /// Torsional stiffness GJ, N m².
    pub gj: f64,
    /// Mass per length ρA, kg/m.
    pub rho_a: f64,
    /// Polar rotary inertia per length ρI_p, kg m: the twist's mass
    /// (spatial variants; ρ(I_y + I_z) for a section without warping).
    pub rho_ip: f64,
    /// Rotary inertia per length ρI_y, kg m (the bending part of the
    /// section's rotary inertia; zero for an Euler-Bernoulli beam).
    pub rho_iy: f64,
    /// Rotary inertia per length ρI_z, kg m.
    pub rho_iz: f64,
}

/// Prescribed reference motion of the joint frame, in joint components.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Angular velocity ω, rad/s.
    pub omega: [f64; 3],
    /// Angular acceleration ω̇, rad/s².
    pub omega_dot: [f64; 3],
    /// Acceleration of the joint origin a_G, m/s².
    pub a_g: [f64; 3],
    /// Gravity g_G, m/s².
    pub g: [f64; 3],
}

/// Rates of a length-variable, sliding element (all zero for a fixed beam).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Flow {
    /// Rate of the element length l̇, m/s.
    pub l_dot: f64,
    /// Second rate of the element length l̈, m/s².
    pub l_ddot: f64,
    /// Speed of the element's first node along the axis ẋ_a, m/s.
    pub x_a_dot: f64,
    /// Acceleration of the element's first node ẍ_a, m/s².
    pub x_a_ddot: f64,
    /// Axial speed of the element's material relative to the joint, V, m/s.
    pub v: f64,
    /// Rate of the material speed V̇, m/s².
    pub v_dot: f64,
}

/// Everything an element kernel reads besides the state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ElementInputs {
    /// Element length l, m.
    pub l: f64,
    /// Place of the element's first node along the undeformed axis x_a, m.
    pub x_a: f64,
    /// Section constants.
    pub section: Section,
    /// Reference motion.
    pub motion: Motion,
    /// Length-variation and sliding rates.
    pub flow: Flow,
}

/// The energy that flows into an element of a sliding, length-variable
/// beam (docs/telescopic.md). With `w = ṗ − N q̇` the transport velocity
/// (the part of the material velocity the unknowns' rates do not carry),
/// the power of the drive (the reaction forces that impose the prescribed
/// sliding) is `drive_inertia + drive_strain`, and
/// `d(T + U)/dt = q̇ᵀ r + drive power + kinetic_inflow + strain_inflow`
/// holds exactly for every element (T its kinetic, U its strain energy;
/// for a spatial element T and the flow include the section's rotary
/// inertia, to the residual's degree), with a fixed, non-rotating joint
/// frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnergyFlow {
    /// `∫ρA (a − g)·w dx`: the power of the inertia and gravity forces on the
    /// transport velocity, plus for a spatial element
    /// `∫w_θ·(J_s Ω̇_s + Ω_s × J_s Ω_s) dx`, the section's inertia moments'
    /// power on the transport part `w_θ` of its rotation rate, W.
    pub drive_inertia: f64,
    /// The virtual strain work along the transport velocity, W.
    pub drive_strain: f64,
    /// Kinetic energy carried in through the element's ends by the material
    /// crossing them, `[½ρA|ṗ|²(V − ẋ)]` (plus `[½Ω_rᵀJ_sΩ_r(V − ẋ)]` for a
    /// spatial element) at the first end minus at the second, W.
    pub kinetic_inflow: f64,
    /// Strain energy carried in through the element's ends, `[e (V − ẋ)]` at
    /// the first end minus at the second, W.
    pub strain_inflow: f64,
}

/// Everything a point-mass kernel reads besides the state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointInputs {
    /// The mass, kg.
    pub mass: f64,
    /// Axial place of the point along the undeformed axis, m.
    pub x: f64,
    /// Its axial speed relative to the joint frame (the material speed), m/s.
    pub x_dot: f64,
    /// Its axial acceleration, m/s².
    pub x_ddot: f64,
    /// Reference motion.
    pub motion: Motion,
    /// A payload's principal moments of inertia about the tip section's
    /// x (tangent), y and z axes, kg m² (the payload kernels).
    pub rotary_inertia: [f64; 3],
}

/// Which elastic fields a variant carries. Names (`xy`, `xz`), the fields
/// and the lateral ones are in `names.rs`; [`std::fmt::Display`] and
/// [`std::str::FromStr`] use the names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Fields {
    /// Planar, in the x-y plane: u and v.
    Xy,
    /// Planar, in the x-z plane: u and w.
    Xz,
    /// Spatial: u, v, w and the twist φ.
    Xyz,
}

/// The element's interpolation. Names (`plain`, `cubic-axial`) are in
/// `names.rs`; [`std::fmt::Display`] and [`std::str::FromStr`] use them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ElementKind {
    /// Linear Lagrange u, cubic Hermite lateral field (FORMULATION.md section 3).
    Plain,
    /// Cubic Hermite u and lateral field, free of membrane locking.
    CubicAxial,
}

/// The strain measures a variant is built on (FORMULATION.md sections 2
/// and 2a). Names (`small-strain`, `second-order`), the model orders of
/// each and its whole energy are in `names.rs`; [`std::fmt::Display`]
/// and [`std::str::FromStr`] use the names.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Kinematics {
    /// Small strain, large rotation (section 2a), the default: Green's axial
    /// strain `E = u' + ½(u'² + v'²)` and the curvature
    /// `κ = v'' − u'v'' − u''v' − (u'² + v'²)v''` (in x-y; in x-z the same
    /// with w), exact when the beam does not stretch. Whole energy at model
    /// order 6.
    #[default]
    SmallStrain,
    /// The seed's second-order measures (section 2): `ε = u' + ½v'²`,
    /// `κ = v'' − u'v'' − u''v'`. Whole energy at model order 4.
    SecondOrder,
}

/// A displacement field of the beam axis. Its name, the joint component it
/// displaces and the axis about which it bends the section are in
/// `names.rs`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Field {
    /// Axial displacement u, along x.
    U,
    /// Lateral displacement v, along y: bending in the x-y plane.
    V,
    /// Lateral displacement w, along z: bending in the x-z plane.
    W,
    /// Twist φ about x.
    Phi,
}

/// An axis of the joint frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    /// x, the undeformed beam axis.
    X,
    /// y.
    Y,
    /// z.
    Z,
}

impl Section {
    /// The stiffness of the section turning about `axis`: GJ about x, EI_y,
    /// EI_z.
    pub fn bending_stiffness(&self, axis: Axis) -> f64 {
        match axis {
            Axis::X => self.gj,
            Axis::Y => self.eiy,
            Axis::Z => self.eiz,
        }
    }
}

impl Field {
    /// The bending stiffness of the section this field bends (EI_z for v,
    /// EI_y for w); `None` for a field that does not bend it.
    pub fn bending_stiffness(self, section: &Section) -> Option<f64> {
        Some(section.bending_stiffness(self.bending_axis()?))
    }
}

impl std::fmt::Display for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is none of the allowed ones.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} `{value}`; allowed: {}", .allowed.join(", "))]
pub struct UnknownName {
    /// What was named (`fields`, `element`, `kinematics`).
    pub what: &'static str,
    /// The name as given.
    pub value: String,
    /// The allowed names.
    pub allowed: Vec<&'static str>,
}

/// `Display` and `FromStr` by the names of `names.rs`.
macro_rules! named {
    ($t:ty, $what:literal) => {
        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $t {
            type Err = UnknownName;

            fn from_str(s: &str) -> Result<Self, UnknownName> {
                Self::ALL
                    .iter()
                    .copied()
                    .find(|v| v.name() == s)
                    .ok_or_else(|| UnknownName {
                        what: $what,
                        value: s.to_owned(),
                        allowed: Self::ALL.iter().map(|v| v.name()).collect(),
                    })
            }
        }
    };
}

named!(Fields, "fields");
named!(ElementKind, "element");
named!(Kinematics, "kinematics");

/// One unknown of a node: which field and derivative it is, and how a mesh
/// treats it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Dof {
    /// Its name, for display (`u`, `u_x`, `v`, `v_x`, …).
    pub name: &'static str,
    /// The field it interpolates.
    pub field: Field,
    /// Which nodal quantity of the field: 0 the value, 1 the slope ∂/∂x.
    pub derivative: u8,
    /// Whether the clamp at the root fixes it (the axial slope `u_x` of the
    /// cubic-axial element, the root's axial strain, stays free).
    pub clamped: bool,
    /// Whether the elements of adjacent segments share it at their interface
    /// node (`u_x` is not shared: the axial strain jumps where EA does).
    pub shared: bool,
}

/// The energy of a point mass and the power on it (docs/telescopic.md).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointMassEnergy {
    /// `½ m|ṗ|²`, its kinetic energy relative to the joint frame, J.
    pub kinetic: f64,
    /// `m (a − g)·(ẋ e_x)`, the drive power on it, W.
    pub drive_inertia: f64,
}

/// A generated element variant. Implemented only by generated code (and
/// the test oracles), by types without borrowed data: `'static`, so that a
/// system of any variant can be held as a trait object.
pub trait BeamElement: 'static {
    /// Number of element unknowns.
    const NDOF: usize;
    /// The unknowns of one node, in order.
    const DOFS: &'static [Dof];
    /// Active fields.
    const FIELDS: Fields;
    /// The lateral (bending) fields.
    const LATERAL: &'static [Field] = Self::FIELDS.lateral();
    /// Interpolation.
    const ELEMENT: ElementKind;
    /// The strain model: measures, model order and strain kernels (every
    /// strain kernel of the variant is this type's).
    type Strain: StrainModel;
    /// The kernels of a point mass at the tip (`ElementInputs`' tip mass,
    /// [`PointInputs`]): on the values of the element's displacement fields
    /// at the node.
    type TipMass: PointKernel;
    /// The kernels of a payload's rotary inertia at the tip, on the tip's
    /// nodal slopes (and twist); [`NoPoint`] for a variant that carries
    /// none (the plain element, whose axial slope is not a nodal unknown).
    type Payload: PointKernel;
    /// The strain measures (the strain model's).
    const KINEMATICS: Kinematics = <Self::Strain as StrainModel>::KINEMATICS;
    /// Model order N: the strain energy truncated at total degree N in the
    /// field quantities (2 linear, the same for both measure families; 3;
    /// 4; 6 the whole small-strain energy).
    const ORDER: u8 = <Self::Strain as StrainModel>::ORDER;
    /// Kinematic order p of the strain measures (2 for the second-order
    /// ones; 3 for the small-strain ones, counting u' and u'' as second
    /// order).
    const KINEMATIC_ORDER: u8 = <Self::Strain as StrainModel>::KINEMATIC_ORDER;
    /// Whether the strain energy has terms beyond quadratic (N > 2).
    const NONLINEAR: bool = Self::ORDER > 2;

    /// Writes the shape function `N_j(ξ, l)` of every element unknown at
    /// `ξ = xi` into `n` and its axial derivative `∂N_j/∂x` into `n_x`: a
    /// field at a place of the element is `Σ_j N_j q_j` over the unknowns
    /// of that field (`Dof::field`), in the order of the element's
    /// unknowns (node 0, then node 1, each as [`BeamElement::DOFS`]).
    fn shape_functions(xi: f64, l: f64, n: &mut [f64], n_x: &mut [f64]);
    /// Adds the mass matrix `M = ∂r/∂q̈` (depends on l and ρA only).
    fn mass(e: &ElementInputs, m: &mut [f64]);
    /// Adds the linear strain stiffness `K` (the quadratic energy's Hessian;
    /// depends on l and the section only).
    fn stiffness(e: &ElementInputs, k: &mut [f64]);
    /// Adds the fixed-length inertia of the reference motion: gyroscopic
    /// matrix `G` (of q̇), reference stiffness `K_ref` (of q) and load `f`
    /// (gravity, joint acceleration, centrifugal), with `r ∋ −f`.
    fn reference_motion(e: &ElementInputs, g: &mut [f64], k: &mut [f64], f: &mut [f64]);
    /// Adds the terms that exist only when the length varies or material
    /// slides (`Flow` nonzero): `C_flow` (of q̇), `K_flow` (of q), `f_flow`.
    fn flow(e: &ElementInputs, c: &mut [f64], k: &mut [f64], f: &mut [f64]);

    /// Kinetic energy `½∫ρA|ṗ|² dx` of the element's material relative to
    /// the joint frame, the sliding speed and the transport terms included
    /// (`½ q̇ᵀ M q̇` for a fixed, non-sliding element).
    fn kinetic_energy(e: &ElementInputs, q: &[f64], q_dot: &[f64]) -> f64;

    /// The energy flowing into the element at a state (see [`EnergyFlow`]).
    fn energy_flow(e: &ElementInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64]) -> EnergyFlow;

    /// Adds the moment about the joint origin of the element's inertia and
    /// gravity forces, in joint components, `h` = H = ∫ρA p × (a − g) dx +
    /// the sections' rotary inertia (the torque the joint spends on the
    /// element; a hub's row, docs/hub.md), and its derivatives, row-major:
    /// `h_q` = ∂H/∂q, `h_q_dot` = ∂H/∂q̇, `h_q_ddot` = ∂H/∂q̈ (3 × NDOF each),
    /// `h_motion` = ∂H/∂(ω, ω̇, a_G, g) (3 × 12).
    fn joint_moment(
        e: &ElementInputs,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
        h: &mut [f64],
        h_q: &mut [f64],
        h_q_dot: &mut [f64],
        h_q_ddot: &mut [f64],
        h_motion: &mut [f64],
    );
    /// [`Self::joint_moment`]'s `h` alone, without the derivatives (a
    /// record's joint torque).
    fn joint_moment_value(
        e: &ElementInputs,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
        h: &mut [f64],
    );
    /// [`Self::joint_moment`] of an element whose flow inputs (`e.flow`)
    /// are zero (a fixed length on a fixed place): the same values, the
    /// terms of a varying length and of sliding left out.
    /// Unless a variant has its own, the general kernel.
    #[allow(clippy::too_many_arguments)]
    fn joint_moment_fixed(
        e: &ElementInputs,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
        h: &mut [f64],
        h_q: &mut [f64],
        h_q_dot: &mut [f64],
        h_q_ddot: &mut [f64],
        h_motion: &mut [f64],
    ) {
        Self::joint_moment(e, q, q_dot, q_ddot, h, h_q, h_q_dot, h_q_ddot, h_motion)
    }
    /// [`Self::joint_moment_value`] of an element whose flow inputs are
    /// zero, as [`Self::joint_moment_fixed`].
    fn joint_moment_value_fixed(
        e: &ElementInputs,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
        h: &mut [f64],
    ) {
        Self::joint_moment_value(e, q, q_dot, q_ddot, h)
    }
    /// [`Self::motion_gradient`] of an element whose flow inputs are zero,
    /// as [`Self::joint_moment_fixed`].
    fn motion_gradient_fixed(e: &ElementInputs, q: &[f64], q_dot: &[f64], out: &mut [f64]) {
        Self::motion_gradient(e, q, q_dot, out)
    }
    /// Adds the derivatives of the element's inertia residual with respect
    /// to the motion inputs, `out` = ∂r/∂(ω, ω̇, a_G, g) (NDOF × 12,
    /// row-major): the hub's column, through ω and ω̇ (docs/hub.md).
    fn motion_gradient(e: &ElementInputs, q: &[f64], q_dot: &[f64], out: &mut [f64]);
    /// Adds the whole residual `r(q, q̇, q̈)`.
    fn residual(e: &ElementInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], r: &mut [f64]);

    /// Adds the exact tangents `∂r/∂q`, `∂r/∂q̇` and the mass `∂r/∂q̈`.
    fn tangents(
        e: &ElementInputs,
        q: &[f64],
        d_q: &mut [f64],
        d_q_dot: &mut [f64],
        mass: &mut [f64],
    );

    /// Overwrites `r`, `∂r/∂q`, `∂r/∂q̇` and `∂r/∂q̈` with their values at the
    /// state: every part evaluated once (the cheapest way to get all four).
    fn residual_and_tangents(
        e: &ElementInputs,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
        r: &mut [f64],
        d_q: &mut [f64],
        d_q_dot: &mut [f64],
        mass: &mut [f64],
    );
}

/// The kernels of a body at a node: a point mass (its inertia, gravity
/// and the terms of a moving place) or a payload's rotary inertia.
/// Implemented only by generated code (and the test oracles).
pub trait PointKernel: 'static {
    /// The node unknowns the kernels read, `(field, derivative)` in kernel
    /// order (empty: no body, [`NoPoint`]).
    const UNKNOWNS: &'static [(Field, u8)];
    /// Adds the mass matrix on [`Self::UNKNOWNS`].
    fn mass_matrix(p: &PointInputs, m: &mut [f64]);
    /// Adds the fixed-place reference-motion terms: `c` (of q̇), `k` (of
    /// q), load `f` (`r ∋ −f`).
    fn reference_motion(p: &PointInputs, c: &mut [f64], k: &mut [f64], f: &mut [f64]);
    /// Adds the terms of a body at a moving place (`x_dot`, `x_ddot`);
    /// nothing for one the sliding does not move (a payload's rotation
    /// reads the tip's slopes).
    fn flow(p: &PointInputs, c: &mut [f64], k: &mut [f64], f: &mut [f64]) {
        let _ = (p, c, k, f);
    }
    /// Kinetic energy relative to the joint frame.
    fn kinetic_energy(p: &PointInputs, q: &[f64], q_dot: &[f64]) -> f64;
    /// The kinetic energy and the drive power on the body (none unless
    /// the sliding moves it).
    fn energy(p: &PointInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64]) -> PointMassEnergy {
        let _ = q_ddot;
        PointMassEnergy {
            kinetic: Self::kinetic_energy(p, q, q_dot),
            drive_inertia: 0.0,
        }
    }
    /// [`BeamElement::joint_moment`] of the body.
    #[allow(clippy::too_many_arguments)]
    fn joint_moment(
        p: &PointInputs,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
        h: &mut [f64],
        h_q: &mut [f64],
        h_q_dot: &mut [f64],
        h_q_ddot: &mut [f64],
        h_motion: &mut [f64],
    );
    /// [`BeamElement::motion_gradient`] of the body.
    fn motion_gradient(p: &PointInputs, q: &[f64], q_dot: &[f64], out: &mut [f64]);
    /// [`BeamElement::joint_moment_value`] of the body.
    fn joint_moment_value(p: &PointInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], h: &mut [f64]);
}

/// No body: the payload of a variant that carries none.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NoPoint;

impl PointKernel for NoPoint {
    const UNKNOWNS: &'static [(Field, u8)] = &[];
    fn mass_matrix(_p: &PointInputs, _m: &mut [f64]) {}
    fn reference_motion(_p: &PointInputs, _c: &mut [f64], _k: &mut [f64], _f: &mut [f64]) {}
    fn kinetic_energy(_p: &PointInputs, _q: &[f64], _q_dot: &[f64]) -> f64 {
        0.0
    }
    fn joint_moment(
        _p: &PointInputs,
        _q: &[f64],
        _q_dot: &[f64],
        _q_ddot: &[f64],
        _h: &mut [f64],
        _h_q: &mut [f64],
        _h_q_dot: &mut [f64],
        _h_q_ddot: &mut [f64],
        _h_motion: &mut [f64],
    ) {
    }
    fn motion_gradient(_p: &PointInputs, _q: &[f64], _q_dot: &[f64], _out: &mut [f64]) {}
    fn joint_moment_value(
        _p: &PointInputs,
        _q: &[f64],
        _q_dot: &[f64],
        _q_ddot: &[f64],
        _h: &mut [f64],
    ) {
    }
}

/// The strain part of a variant: its measures, model order and strain
/// kernels. Each element module has one generic `BeamElement` type, the
/// element with a strain model `S`; its variants are that type with one of
/// the module's strain models (`XyCubicAxialSmallStrainO6 =
/// XyCubicAxial<SmallStrainO6>`), so what does not depend on the strain
/// measures (inertia, flow, point masses) is written once. Implemented only
/// by generated code.
pub trait StrainModel: 'static {
    /// The strain measures.
    const KINEMATICS: Kinematics;
    /// Model order N of the strain energy.
    const ORDER: u8;
    /// Kinematic order p of the strain measures.
    const KINEMATIC_ORDER: u8;
    /// Adds the strain residual beyond the linear part, `r_nl(q)`, and its
    /// tangent `∂r_nl/∂q` (nothing for N = 2).
    fn strain_nonlinear(e: &ElementInputs, q: &[f64], r: &mut [f64], k: &mut [f64]);
    /// Adds the strain residual beyond the linear part, `r_nl(q)`, without
    /// its tangent (nothing for N = 2).
    fn strain_nonlinear_residual(e: &ElementInputs, q: &[f64], r: &mut [f64]);

    /// Number of the strain kernels' prepared coefficients: the values that
    /// depend on the element's length and section alone, computed once per
    /// length by [`Self::prepare_strain`] so that
    /// [`Self::strain_nonlinear_prepared`] evaluates only the state
    /// polynomials. 0 for a variant without prepared kernels (the linear
    /// model, the spatial variants): its prepared methods evaluate the
    /// ordinary kernels from the inputs they are given.
    const STRAIN_COEFFICIENTS: usize = 0;
    /// Overwrites `c` (`STRAIN_COEFFICIENTS` entries) with the prepared
    /// strain coefficients at `e`'s length and section.
    fn prepare_strain(e: &ElementInputs, c: &mut [f64]) {
        let _ = (e, c);
    }
    /// [`Self::strain_nonlinear`] from coefficients `c` prepared at `e`'s
    /// length and section (the same values to round-off; `e` is read only
    /// by a variant without prepared kernels).
    fn strain_nonlinear_prepared(
        e: &ElementInputs,
        c: &[f64],
        q: &[f64],
        r: &mut [f64],
        k: &mut [f64],
    ) {
        let _ = c;
        Self::strain_nonlinear(e, q, r, k);
    }
    /// [`Self::strain_nonlinear_residual`] from prepared coefficients (see
    /// [`Self::strain_nonlinear_prepared`]).
    fn strain_nonlinear_residual_prepared(e: &ElementInputs, c: &[f64], q: &[f64], r: &mut [f64]) {
        let _ = c;
        Self::strain_nonlinear_residual(e, q, r);
    }
    /// Whether the variant has generated lane kernels: its
    /// [`Self::strain_nonlinear_lanes`] and
    /// [`Self::strain_nonlinear_residual_lanes`] evaluate L elements in one
    /// pass laid out for SIMD. Without them (false) those evaluate the
    /// prepared kernels lane by lane, allocating their buffers.
    const STRAIN_LANES: bool = false;
    /// [`Self::strain_nonlinear_prepared`] of L elements at once: `c`, `q`,
    /// `r` and `k` hold one [`Lanes`] per entry of the one-element slices
    /// (`STRAIN_COEFFICIENTS`, `NDOF`, `NDOF`, `NDOF²`), lane j for the
    /// element with inputs `e[j]`; the same values as the one-element
    /// kernel on each lane, bit for bit.
    fn strain_nonlinear_lanes<const L: usize>(
        e: &[ElementInputs; L],
        c: &[Lanes<L>],
        q: &[Lanes<L>],
        r: &mut [Lanes<L>],
        k: &mut [Lanes<L>],
    ) {
        crate::lanes::lane_by_lane(c, q, r, k, |j, c, q, r, k| {
            Self::strain_nonlinear_prepared(&e[j], c, q, r, k)
        });
    }
    /// [`Self::strain_nonlinear_residual_prepared`] of L elements at once
    /// (see [`Self::strain_nonlinear_lanes`]).
    fn strain_nonlinear_residual_lanes<const L: usize>(
        e: &[ElementInputs; L],
        c: &[Lanes<L>],
        q: &[Lanes<L>],
        r: &mut [Lanes<L>],
    ) {
        crate::lanes::lane_by_lane(c, q, r, &mut [], |j, c, q, r, _| {
            Self::strain_nonlinear_residual_prepared(&e[j], c, q, r)
        });
    }

    /// Strain energy of the element at `q`.
    fn strain_energy(e: &ElementInputs, q: &[f64]) -> f64;
    /// Adds the strain parts of the energy flow: `out[0]` the drive power's
    /// strain part, `out[1]` the strain inflow (see [`EnergyFlow`]).
    fn strain_energy_flow(e: &ElementInputs, q: &[f64], out: &mut [f64]);

    /// The coupling groups whose strain-energy terms this model can switch
    /// off ([`AXIAL_BENDING`], [`BENDING_BENDING`], [`BENDING_TORSION`]);
    /// 0 for none (the linear model, the whole energy of order 6).
    const COUPLING_GROUPS: u8 = 0;
    /// [`Self::strain_nonlinear`] with the groups of
    /// [`Self::COUPLING_GROUPS`] that are not in `enabled` switched off; the
    /// default (no switchable groups) is the whole energy.
    fn strain_nonlinear_coupled(
        e: &ElementInputs,
        q: &[f64],
        enabled: u8,
        r: &mut [f64],
        k: &mut [f64],
    ) {
        let _ = enabled;
        Self::strain_nonlinear(e, q, r, k);
    }
    /// [`Self::strain_nonlinear_residual`] with groups switched off.
    fn strain_nonlinear_residual_coupled(e: &ElementInputs, q: &[f64], enabled: u8, r: &mut [f64]) {
        let _ = enabled;
        Self::strain_nonlinear_residual(e, q, r);
    }
    /// [`Self::strain_energy`] with groups switched off.
    fn strain_energy_coupled(e: &ElementInputs, q: &[f64], enabled: u8) -> f64 {
        let _ = enabled;
        Self::strain_energy(e, q)
    }
    /// [`Self::strain_energy_flow`] with groups switched off.
    fn strain_energy_flow_coupled(e: &ElementInputs, q: &[f64], enabled: u8, out: &mut [f64]) {
        let _ = enabled;
        Self::strain_energy_flow(e, q, out);
    }
}

/// The rotation order of measures taken whole, exact in rotation: no series
/// in the rotation out of the plane (the spatial small-strain variants
/// `…SmallStrainExactO6`, docs/spatial.md).
pub const EXACT_ROTATION: u8 = 0;

/// Coupling group of the strain energy: its terms in u and a lateral field
/// (the geometric stiffening of bending by the axial strain).
pub const AXIAL_BENDING: u8 = 1;
/// Coupling group: the terms in both lateral fields v and w.
pub const BENDING_BENDING: u8 = 2;
/// Coupling group: the terms in the twist and a lateral field.
pub const BENDING_TORSION: u8 = 4;
/// Every coupling group.
pub const ALL_COUPLINGS: u8 = AXIAL_BENDING | BENDING_BENDING | BENDING_TORSION;

/// `r += M q̈ + C q̇ + K q − f` for row-major `n × n` matrices; the shared
/// tail of the generated `residual` methods.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn add_linear_residual(
    n: usize,
    m: &[f64],
    c: &[f64],
    k: &[f64],
    f: &[f64],
    q: &[f64],
    q_dot: &[f64],
    q_ddot: &[f64],
    r: &mut [f64],
) {
    assert!(m.len() == n * n && c.len() == n * n && k.len() == n * n);
    assert!(f.len() == n && q.len() == n && q_dot.len() == n && q_ddot.len() == n && r.len() == n);
    for i in 0..n {
        let mut s = -f[i];
        for j in 0..n {
            s += m[i * n + j] * q_ddot[j] + c[i * n + j] * q_dot[j] + k[i * n + j] * q[j];
        }
        r[i] += s;
    }
}
