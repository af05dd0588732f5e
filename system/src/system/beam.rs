//! The assembled beam as everything above the element loops sees it: the
//! object-safe [`Beam`] and its owner [`BeamSystem`].
//!
//! Only the element loops ([`VariantSystem`]) are generic over the
//! generated kernels; the integrators, the stepper, the simulation, modes,
//! statics and the records are compiled once and reach the variant through
//! one virtual call per assembly or record, whatever the scene's variant.
//! The variant is chosen once, when the system is built from the model.

use super::{
    Assembly, EnergyBalance, LinearParts, MotionRateScratch, RootForces, TangentCoefficients,
    VariantSystem,
};
use crate::mesh::Mesh;
use crate::model::ModelSpec;
use crate::motion::{MotionProfile, Sample};
use crate::reference::{JointMotion, ReferenceError};
use crate::solve::banded::BandedMatrix;
use flexbeam_generated::{BeamElement, Dof, Field, Kinematics, Motion, with_variant_at};

/// Declares [`Beam`] from the signatures and documentation below and
/// implements it for every [`VariantSystem`] by its inherent method of the
/// same name (`&self` methods first, then `mut:` and the `&mut self` ones).
macro_rules! beam_interface {
    (
        $( $(#[$doc:meta])* fn $name:ident(&self $(, $arg:ident: $ty:ty)* $(,)?) $(-> $ret:ty)?; )*
        mut:
        $( $(#[$mdoc:meta])* fn $mname:ident(&mut self $(, $marg:ident: $mty:ty)* $(,)?) $(-> $mret:ty)?; )*
    ) => {
        /// The assembled beam: its matrices, residual and tangents, its
        /// hub, and the quantities a record reads, for any generated
        /// variant. Object-safe: held as a [`BeamSystem`].
        pub trait Beam: std::fmt::Debug + Send {
            $( $(#[$doc])* fn $name(&self $(, $arg: $ty)*) $(-> $ret)?; )*
            $( $(#[$mdoc])* fn $mname(&mut self $(, $marg: $mty)*) $(-> $mret)?; )*
        }

        impl<K: BeamElement> Beam for VariantSystem<K> {
            $(
                fn $name(&self $(, $arg: $ty)*) $(-> $ret)? {
                    VariantSystem::<K>::$name(self $(, $arg)*)
                }
            )*
            $(
                fn $mname(&mut self $(, $marg: $mty)*) $(-> $mret)? {
                    VariantSystem::<K>::$mname(self $(, $marg)*)
                }
            )*
        }
    };
}

beam_interface! {
    /// The unknowns of one element node by node, in the kernels' order
    /// (field, derivative, name).
    fn element_dofs(&self) -> &'static [Dof];
    /// Number of unknowns of one element.
    fn element_unknowns(&self) -> usize;
    /// Whether the strain model is nonlinear (model order above 2): the
    /// residual has a part beyond linear and its tangent varies with the
    /// state.
    fn nonlinear_strain(&self) -> bool;
    /// Whether the strain energy is a polynomial of degree at most 6 in
    /// the unknowns (every variant but the spatial measures exact in
    /// rotation, whose energy is a Gauss sum of a density that is not a
    /// polynomial): what the energy-conserving scheme's three-point average
    /// integrates exactly.
    fn polynomial_strain(&self) -> bool;
    /// The lateral field whose bending the root moment and the state-space
    /// output measure: the one lateral field of a planar variant, v for
    /// the spatial fields.
    fn bending_field(&self) -> Field;
    /// The mesh.
    fn mesh(&self) -> &Mesh;
    /// The reference motion.
    fn motion(&self) -> &JointMotion;
    /// Number of global unknowns: the mesh's, and the hub angle last.
    fn unknowns(&self) -> usize;
    /// Whether the matrices M, K_lin, D are constant in time.
    fn fixed_length(&self) -> bool;
    /// Whether every matrix of the linear parts is constant in time (fixed
    /// length and constant spin); the load may still vary.
    fn matrices_constant(&self) -> bool;
    /// Whether the equations are nonlinear in the state: a nonlinear strain
    /// model, or a hub (its rate enters the inertia forces quadratically).
    fn nonlinear(&self) -> bool;
    /// A banded matrix shaped for this system.
    fn new_matrix(&self) -> BandedMatrix;
    /// Zeroed linear parts shaped for this system.
    fn new_parts(&self) -> LinearParts;
    /// Current time of the element inputs.
    fn time(&self) -> f64;
    /// Whether nothing of the residual depends on time at a fixed state:
    /// fixed length, constant reference motion and loads, no hub.
    fn is_time_invariant(&self) -> bool;
    /// Tip displacement in joint components (u, v, w); 0 for a component
    /// the variant does not displace.
    fn tip_displacement(&self, q: &[f64]) -> [f64; 3];
    /// The deformed axis at the current time: each node's place
    /// `(x + u, v, w)` in joint components, root first (0 for a component
    /// the variant does not displace).
    fn deformed_axis(&self, q: &[f64]) -> Vec<[f64; 3]>;
    /// Twist φ of the tip section, rad (0 for fields without twist).
    fn tip_twist(&self, q: &[f64]) -> f64;
    /// Total exposed length at the current time.
    fn total_length(&self) -> f64;
    /// Whether the system has a hub (its angle the last unknown).
    fn has_hub(&self) -> bool;
    /// The hub's unknown, if there is a hub.
    fn hub_index(&self) -> Option<usize>;
    /// The hub's axis as a unit vector of the joint frame, with a hub.
    fn hub_axis(&self) -> Option<[f64; 3]>;
    /// A vector in joint components at `q`, in the base's components (the
    /// same without a hub).
    fn joint_to_base(&self, q: &[f64], v: [f64; 3]) -> [f64; 3];
    /// The torque on the hub at the current time and hub state, N m: the
    /// scene's profile and feedback law and the input set from outside.
    fn hub_torque(&self, q: &[f64], q_dot: &[f64]) -> Option<f64>;
    /// The exact rate of the joint motion at `t` when time enters the
    /// residual at a fixed state through the joint motion alone (a fixed
    /// length, constant loads, no hub) and the profiles give that rate;
    /// `None` otherwise.
    fn motion_rate(&self, t: f64) -> Option<Motion>;
    /// The torque set on the hub from outside ([`Beam::set_hub_input`]),
    /// N m; `None` without a hub.
    fn hub_input(&self) -> Option<f64>;
    mut:
    /// Sets the torque applied to the hub from outside, N m, added to the
    /// scene's torque profile and feedback law from the current time on
    /// (0 at the start); false without a hub. The state's accelerations
    /// are then no longer consistent: `flexbeam::solve::Stepper::set_hub_torque`
    /// makes them so.
    fn set_hub_input(&mut self, torque: f64) -> bool;
    /// Sets the scale of the scene's `[[load]]` table `table` (0 the
    /// first) from outside, in place of its `scale` profile, from the
    /// current time on (`None`: the profile again); false without such a
    /// table. See `flexbeam::solve::Stepper::set_load_scale`.
    fn set_load_scale(&mut self, table: usize, scale: Option<f64>) -> bool;
    /// Sets the next target of a joint the program drives
    /// ([`crate::model::DrivenJoint`]): from `now` on, the angle about its
    /// axis joins the motion at `now` to `target` (angle, rate,
    /// acceleration) at `time` ([`JointMotion::set_target`]); false, and
    /// nothing changed, when the joint is not driven. See
    /// `flexbeam::solve::Stepper::set_joint_motion`, which checks the
    /// numbers and makes the accelerations consistent.
    fn set_joint_target(&mut self, now: f64, time: f64, target: Sample) -> bool;
    /// Moves the element inputs to time `t`.
    fn set_time(&mut self, t: f64);
    /// Assembles the linear parts at time `t`: everything, or only what
    /// varies in time (see [`Assembly`]).
    fn assemble(&mut self, t: f64, parts: &mut LinearParts, what: Assembly);
    /// Scales the state-dependent part of the tip load (the moment of a
    /// nonlinear model) by `factor`, for load stepping; the state-independent
    /// loads are in [`LinearParts::load`], which the caller scales.
    fn set_load_factor(&mut self, factor: f64);
    /// Adds the strain residual beyond linear `r_nl(q)` into `r` and, if
    /// given, `factor·∂r_nl/∂q` into the matrix. Nothing for a linear model.
    fn add_nonlinear(&mut self, q: &[f64], r: &mut [f64], tangent: Option<(&mut BandedMatrix, f64)>);
    /// Adds the state-dependent loads' part of [`Beam::add_nonlinear`]
    /// alone (a follower or moment load of a nonlinear model), residual
    /// only.
    fn add_state_loads(&mut self, q: &[f64], r: &mut [f64]);
    /// Adds the strain part of [`Beam::add_nonlinear`] alone, `r_nl(q)`
    /// of the elements' strain energy without the loads, residual only:
    /// the gradient of [`Beam::strain_energy`] beyond `K_lin q`.
    fn add_strain_nonlinear(&mut self, q: &[f64], r: &mut [f64]);
    /// The residual `r = M q̈ + C q̇ + K q + r_nl(q) − f` with the parts at
    /// their time (the element inputs must be at the same time).
    fn residual(&mut self, parts: &LinearParts, q: &[f64], q_dot: &[f64], q_ddot: &[f64], r: &mut [f64]);
    /// Strain energy of the whole beam at `q`.
    fn strain_energy(&mut self, q: &[f64]) -> f64;
    /// The internal forces at the root (see [`RootForces`]): minus the
    /// clamp's reactions, which are the first element's whole residual at
    /// its clamped unknowns.
    fn root_forces(&mut self, q: &[f64], q_dot: &[f64], q_ddot: &[f64]) -> RootForces;
    /// Rotation of the tip section about the joint axes, rad: for planar
    /// fields `sign · atan2(s', 1 + u')` about the plane's normal (the slope
    /// s' for a linear model), from the last element's generated shape
    /// functions at ξ = 1; for spatial fields the rotation vector of the
    /// section frame (the smallest rotation taking x to the tangent, then
    /// the twist; `(φ, −w', v')` for a linear model).
    fn tip_rotation(&mut self, q: &[f64]) -> [f64; 3];
    /// Makes the beam's root slide along the joint's x axis to `place(t)`
    /// (see [`Mesh::slide_root`]); the element inputs are recomputed at once,
    /// at the current time.
    fn slide_root(&mut self, place: Option<MotionProfile>);
    /// The energy and the power flowing into the beam at the state
    /// `(q, q̇, q̈)` at time `t` (see [`EnergyBalance`]).
    fn energy_balance(&mut self, t: f64, q: &[f64], q_dot: &[f64], q_ddot: &[f64]) -> EnergyBalance;
    /// The kinetic energy of the beam at `(q, q̇)` at the current time of
    /// the element inputs ([`Beam::set_time`]): the generated
    /// `kinetic_energy` of every element (½∫ρA|ṗ|² dx relative to the joint
    /// frame, the sliding speeds and transport terms included) plus the tip
    /// mass's; the `kinetic` of [`Beam::energy_balance`]. For an
    /// element that neither slides nor changes length it is `½ q̇ᵀ M q̇`,
    /// and is computed so, from the generated element mass.
    fn kinetic_energy(&mut self, q: &[f64], q_dot: &[f64]) -> f64;
    /// The gradient with respect to the global unknowns of the elastic
    /// bending moment at the root, `−∂r_strain/∂q` of the first element's
    /// clamped slope row at `q` (the linear output of a state-space model).
    fn root_moment_gradient(&mut self, q: &[f64]) -> Vec<(usize, f64)>;
    /// Sets the element inputs' joint motion to the hub state of `q, q̇, q̈`
    /// (nothing without a hub).
    fn sync_hub(&mut self, q: &[f64], q_dot: &[f64], q_ddot: &[f64]);
    /// Adds the hub's tangents apart, `∂/∂q̈` into `mass`, `∂/∂q̇` into
    /// `rate` and `∂/∂q` into `stiffness` (its residual goes to `scratch`,
    /// discarded): the pieces of a linearization or of a frozen Jacobian.
    /// Nothing without a hub.
    fn add_hub_tangents(&mut self, state: (&[f64], &[f64], &[f64]), scratch: &mut [f64], matrices: [&mut BandedMatrix; 3]);
    /// Adds the hub's state-dependent terms into `r` and, if given, their
    /// tangent scaled by `c` into the matrix: the beam rows' reference-motion
    /// and flow terms at the hub's joint motion with their hub column, and
    /// the hub row's moment of the inertia, gravity and dead loads.
    /// Nothing without a hub. The element inputs must be at the state's
    /// time.
    fn add_hub(&mut self, q: &[f64], q_dot: &[f64], q_ddot: &[f64], r: &mut [f64], tangent: Option<(&mut BandedMatrix, TangentCoefficients)>);
    /// The torque the joint spends on the beam, joint components, N m: the
    /// moment about the joint origin of the inertia and gravity forces of
    /// the elements, the tip mass and the payload (the generated
    /// `joint_moment` kernels) less that of the dead loads — what a
    /// prescribed motion requires of its drive, from the equations of
    /// motion. With a hub, its component about the hub's axis is
    /// `τ − J_h θ̈ − c θ̇`. The element inputs must be at the state's time.
    fn joint_torque(&mut self, q: &[f64], q_dot: &[f64], q_ddot: &[f64]) -> [f64; 3];
    /// The beam's angular momentum about the joint origin and its kinetic
    /// energy, both relative to the base frame, at `q, q̇` and the hub
    /// state (with a hub, the hub's `J_h θ̇ e` and `½J_h θ̇²` included):
    /// `L = I ω + L_r`, `T = T_r + ω·L_r + ½ωᵀIω` with the inertia tensor
    /// `I = ∂H/∂ω̇` and the relative momentum `L_r = (∂H/∂q̈) q̇` from the
    /// generated joint moments, `T_r` the relative kinetic energy. Exact for a
    /// fixed length (the transport terms of a sliding beam are not in L_r).
    fn momentum(&mut self, q: &[f64], q_dot: &[f64]) -> ([f64; 3], f64);
    /// Adds `∂r/∂m · ṁ` at `(q, q̇)` into `out`, `ṁ = rate` (from
    /// [`Beam::motion_rate`]): the time derivative of the residual at
    /// the fixed state, for the elements, the tip mass and the payload. The
    /// element inputs must be at the state's time.
    fn add_motion_rate(&mut self, q: &[f64], q_dot: &[f64], rate: &Motion, out: &mut [f64], scratch: &mut MotionRateScratch);
}

/// A beam assembled from a model: the generated variant the model names,
/// behind [`Beam`] (whose methods it offers through `Deref`).
#[derive(Debug)]
pub struct BeamSystem(Box<dyn Beam>);

impl BeamSystem {
    /// Builds the system of a validated model, of the generated variant its
    /// fields, element, kinematics and order name.
    ///
    /// # Errors
    /// If no variant is generated for the model or its reference motion
    /// cannot be built.
    pub fn new(spec: &ModelSpec) -> Result<Self, SetupError> {
        with_variant_at!(spec.fields, spec.element, spec.kinematics, spec.measures_order(), spec.order, K => Self::of::<K>(spec))
            .ok_or_else(|| SetupError::no_variant(spec))?
    }

    /// Builds the system of a validated model with the generated variant `K`
    /// whatever the model names (tests and benchmarks that pin a variant).
    ///
    /// # Errors
    /// If the reference motion cannot be built.
    pub fn of<K: BeamElement>(spec: &ModelSpec) -> Result<Self, SetupError> {
        Ok(BeamSystem(Box::new(VariantSystem::<K>::new(spec)?)))
    }
}

/// How a system is built from a model: [`BeamSystem::new`] (the variant
/// the model names) or [`BeamSystem::of`] (a pinned one).
pub type Builder = fn(&ModelSpec) -> Result<BeamSystem, SetupError>;

impl std::ops::Deref for BeamSystem {
    type Target = dyn Beam;

    fn deref(&self) -> &Self::Target {
        &*self.0
    }
}

impl std::ops::DerefMut for BeamSystem {
    fn deref_mut(&mut self) -> &mut Self::Target {
        &mut *self.0
    }
}

/// Why a run could not start.
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// The reference motion cannot be built.
    #[error(transparent)]
    Reference(#[from] ReferenceError),
    /// The model's variant is generated but its kernel family is not in
    /// this build.
    #[error(transparent)]
    NotBuilt(#[from] NotBuilt),
    /// No generated variant for the model.
    #[error(
        "no generated variant for fields {fields}, element {element}, kinematics {kinematics}, order {order}"
    )]
    NoVariant {
        /// Fields.
        fields: flexbeam_generated::Fields,
        /// Element.
        element: flexbeam_generated::ElementKind,
        /// Strain measures.
        kinematics: Kinematics,
        /// Order.
        order: u8,
    },
}

/// A generated variant whose kernel family this build does not compile:
/// the cargo feature `planar` or `spatial` of flexbeam (both on by default)
/// is off.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "the variant {variant} ({name}) is not in this build: the `{feature}` feature of flexbeam builds its kernels and this build leaves it out (build with `--features {feature}`, or with the default features)"
)]
pub struct NotBuilt {
    /// The variant as it prints (`xyz cubic-axial small-strain order 4`).
    pub variant: String,
    /// The variant's type name (`XyzCubicAxialSmallStrainO4`).
    pub name: &'static str,
    /// The cargo feature that builds its kernels: `planar` or `spatial`.
    pub feature: &'static str,
}

impl NotBuilt {
    /// `Err` naming the variant and its feature when its family is not
    /// built, `Ok` when it is.
    ///
    /// # Errors
    /// [`NotBuilt`] when [`flexbeam_generated::is_built`] is false for the
    /// variant's fields.
    pub fn check(variant: &flexbeam_generated::Variant) -> Result<(), Self> {
        if flexbeam_generated::is_built(variant.fields) {
            return Ok(());
        }
        Err(NotBuilt {
            variant: variant.to_string(),
            name: variant.name,
            feature: flexbeam_generated::feature_of(variant.fields),
        })
    }
}

impl SetupError {
    /// The error of a model with no variant to dispatch to:
    /// [`SetupError::NotBuilt`] when its variant is generated but not
    /// built, else [`SetupError::NoVariant`].
    pub fn no_variant(spec: &ModelSpec) -> Self {
        if let Some(Err(e)) = spec.variant().map(NotBuilt::check) {
            return SetupError::NotBuilt(e);
        }
        SetupError::NoVariant {
            fields: spec.fields,
            element: spec.element,
            kinematics: spec.kinematics,
            order: spec.order,
        }
    }

    /// The name of the model's generated variant.
    ///
    /// # Errors
    /// [`SetupError::NoVariant`] when none is generated.
    pub fn variant_of(spec: &ModelSpec) -> Result<String, Self> {
        let variant = spec.variant().ok_or_else(|| Self::no_variant(spec))?;
        let off = spec.couplings_off();
        Ok(if off.is_empty() {
            variant.to_string()
        } else {
            format!("{variant} without the {} terms", off.join(", "))
        })
    }
}
