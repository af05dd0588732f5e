//! The validated description of what to simulate, independent of how it was
//! written: a scene file turns into a [`ModelSpec`] through one constructor
//! (`scene::Scene::to_model`) that checks everything, and the simulation
//! reads nothing else.
//!
//! Every default of the scene format that is a plain value lives here, once:
//! in the [`Default`] impls of the specs (and [`SolverSpec::new`], whose
//! step bounds follow the step and the end time), each documented on its
//! field with its unit. The names users write for the enums (`rk45`,
//! `static`) live here too, in their [`FromStr`] and [`fmt::Display`] impls.
//! This module checks no ranges: the scene reader does.

use crate::motion::MotionProfile;
use flexbeam_generated::{ElementKind, Fields, GENERATED, Kinematics, Section, Variant};
use std::fmt;
use std::str::FromStr;

/// A name that is none of the names of an enum of the model
/// ([`IntegratorKind`], [`InitialState`]).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("\"{value}\" is not {what}; it must be {}", quoted_choices(allowed))]
pub struct UnknownName {
    /// What the name should name (`an integrator`).
    pub what: &'static str,
    /// The name as given.
    pub value: String,
    /// The names allowed.
    pub allowed: &'static [&'static str],
}

/// `"a"`, `"a" or "b"`, `"a", "b" or "c"`: a list of allowed names as the
/// error texts print it.
pub fn quoted_choices(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

/// Gives a fieldless enum its kebab-case names: `ALL`, `NAMES`, `name()`,
/// [`fmt::Display`] and [`FromStr`] (failing with [`UnknownName`]).
macro_rules! kebab_names {
    ($ty:ident, $what:literal, { $($variant:ident => $name:literal),+ $(,)? }) => {
        impl $ty {
            /// Every variant, in the order the scene format lists them.
            pub const ALL: &'static [$ty] = &[$($ty::$variant),+];
            /// The names of [`Self::ALL`], as scenes, summaries and the
            /// command line write them.
            pub const NAMES: &'static [&'static str] = &[$($name),+];

            /// The name, as scenes, summaries and the command line write it.
            pub const fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name),+
                }
            }
        }

        impl fmt::Display for $ty {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }

        impl FromStr for $ty {
            type Err = UnknownName;

            fn from_str(s: &str) -> Result<Self, UnknownName> {
                match s {
                    $($name => Ok($ty::$variant),)+
                    _ => Err(UnknownName {
                        what: $what,
                        value: s.to_owned(),
                        allowed: Self::NAMES,
                    }),
                }
            }
        }
    };
}

/// One segment (tube) of the beam, from the joint outwards.
#[derive(Clone, Debug)]
pub struct SegmentSpec {
    /// Exposed length l_k(t), m (a constant profile for a fixed segment).
    pub length: MotionProfile,
    /// Number of equal elements.
    pub elements: usize,
    /// Section constants (EA, EI, ρA, …).
    pub section: Section,
    /// The material constants the scene gave, as written (`None` for a
    /// segment built in code from its section): what the plausibility
    /// warnings read.
    pub material: Option<Material>,
}

/// A segment's material constants as a scene gives them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Young's modulus E, Pa.
    pub young: f64,
    /// The shear modulus G, Pa, when given.
    pub shear: Option<f64>,
    /// The density ρ, kg/m³.
    pub rho: f64,
}

impl SegmentSpec {
    /// Whether the exposed length is constant (its profile is a `constant`),
    /// so that the segment needs no flow terms of its own. The beam as a
    /// whole may still move along its axis (a sliding root).
    pub fn fixed_length(&self) -> bool {
        self.length.is_constant()
    }
}

/// The orientation of the joint frame as three angle profiles about the
/// axes of an intrinsic sequence: `sequence = [a, b, c]` (axis indices, 0 =
/// x) gives `R(t) = R_a(θ₁(t)) R_b(θ₂(t)) R_c(θ₃(t))`, the joint frame's axes
/// in inertial components; `"zyx"` is yaw about z, then pitch about the new
/// y, then roll about the newest x. Adjacent axes differ.
#[derive(Clone, Debug)]
pub struct RotationSpec {
    /// The axes of the three elementary rotations, in order.
    pub sequence: [usize; 3],
    /// The angles θ₁, θ₂, θ₃, rad.
    pub angles: [MotionProfile; 3],
}

impl RotationSpec {
    /// The names of the sequences accepted (adjacent axes differ): the six
    /// Tait-Bryan and the six proper Euler sequences.
    pub const SEQUENCES: &'static [&'static str] = &[
        "zyx", "zxy", "yxz", "yzx", "xyz", "xzy", "zxz", "zyz", "yxy", "yzy", "xyx", "xzx",
    ];

    /// The axis indices of a sequence name (`"zyx"` → `[2, 1, 0]`), if it is
    /// one of [`RotationSpec::SEQUENCES`].
    pub fn sequence_of(name: &str) -> Option<[usize; 3]> {
        if !Self::SEQUENCES.contains(&name) {
            return None;
        }
        let axis = |c: u8| usize::from(c - b'x');
        let b = name.as_bytes();
        Some([axis(b[0]), axis(b[1]), axis(b[2])])
    }
}

/// The prescribed motion of the joint frame. Default: at rest, no gravity.
#[derive(Clone, Debug, Default)]
pub struct ReferenceMotionSpec {
    /// Angular velocity of the joint frame about its own x, y, z axes, rad/s
    /// (`None`: zero). Default: zero. Not given together with `rotation`.
    pub omega: [Option<MotionProfile>; 3],
    /// The joint frame's orientation as angle profiles; ω and ω̇ follow
    /// exactly from their derivatives. Default: none.
    pub rotation: Option<RotationSpec>,
    /// Inertial position of the joint origin, x, y, z, m (`None`: zero).
    /// Default: at the inertial origin.
    pub origin: [Option<MotionProfile>; 3],
    /// Gravity in inertial components, m/s². Default: none, `[0, 0, 0]`.
    pub gravity: [f64; 3],
    /// The joint turned about one of its axes by the program between steps
    /// (`flexbeam::solve::Stepper::set_joint_motion`) instead of by
    /// profiles; not given together with `omega` or `rotation`. Built in
    /// code only: a scene has no key for it. Default: none.
    pub driven: Option<DrivenJoint>,
}

/// A joint whose rotation about one of its axes the program gives, a
/// target at a time, between steps
/// (`flexbeam::solve::Stepper::set_joint_motion`): the angle θ about the
/// axis is the quintic that joins the angle, rate and acceleration of the
/// motion at the time the target is set to those of the target at its
/// time, and after the target's time θ goes on at the target's
/// acceleration. θ is C²
/// throughout: the angular velocity θ̇ and its rate θ̈, which load the beam,
/// are continuous; the jerk jumps where a target is set or reached.
/// Gravity and the tip's inertial position turn with θ.
///
/// ```
/// use flexbeam_system::model::{DrivenJoint, ReferenceMotionSpec};
/// use flexbeam_system::motion::Sample;
///
/// // Turned about z by the program, from rest at θ = 0.
/// let motion = ReferenceMotionSpec {
///     driven: Some(DrivenJoint { axis: 2, start: Sample::default() }),
///     ..ReferenceMotionSpec::default()
/// };
/// # assert!(flexbeam_system::reference::JointMotion::new(&motion).is_ok());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DrivenJoint {
    /// The axis turned about: 0 = x, 1 = y, 2 = z.
    pub axis: usize,
    /// The angle (rad), rate (rad/s) and acceleration (rad/s²) at t = 0;
    /// until the first target the angle goes on at that acceleration.
    pub start: crate::motion::Sample,
}

/// Rayleigh damping `D = mass·M + stiffness·K_linear`. Default: none.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DampingSpec {
    /// Mass-proportional coefficient, 1/s. Default 0.
    pub mass: f64,
    /// Stiffness-proportional coefficient, s. Default 0.
    pub stiffness: f64,
}

/// The initial state. Default: [`InitialState::Rest`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum InitialState {
    /// Undeformed and at rest relative to the joint frame (`rest`).
    #[default]
    Rest,
    /// Static equilibrium under the loads at t = 0, at rest (`static`).
    Static,
}

kebab_names!(InitialState, "an initial state", {
    Rest => "rest",
    Static => "static",
});

/// The time integrator. Default: [`IntegratorKind::GeneralizedAlpha`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum IntegratorKind {
    /// Generalized-α (Chung & Hulbert 1993) with Newton on exact tangents
    /// (`generalized-alpha`).
    #[default]
    GeneralizedAlpha,
    /// Explicit adaptive Runge-Kutta (Dormand-Prince 5(4)), for comparison
    /// (`rk45`). It always adapts its step.
    RungeKutta45,
    /// Radau IIA of order 5 (three implicit stages, L-stable) with
    /// simplified Newton on exact tangents, error control and its
    /// collocation polynomial as dense output (`radau5`).
    Radau5,
    /// The energy-conserving midpoint scheme (the strain forces averaged
    /// along the step, Gonzalez 1996) with Newton on exact tangents, fixed
    /// steps (`energy-conserving`): an undamped, unforced beam keeps its
    /// energy at any step size.
    EnergyConserving,
    /// RODAS4, the stiffly accurate Rosenbrock method of order 4 (six
    /// linearly implicit stages with one factorization of exact tangents
    /// per step, no Newton iteration, an embedded error estimate of order 3
    /// and a dense output of order 3; `rodas4`).
    Rodas4,
}

kebab_names!(IntegratorKind, "an integrator", {
    GeneralizedAlpha => "generalized-alpha",
    RungeKutta45 => "rk45",
    Radau5 => "radau5",
    EnergyConserving => "energy-conserving",
    Rodas4 => "rodas4",
});

/// When generalized-α forms and factors its iteration matrix. Default:
/// [`JacobianPolicy::EveryIteration`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum JacobianPolicy {
    /// Simplified Newton: the factored matrix of exact tangents is kept
    /// across iterations and steps while the iterations contract fast, and
    /// formed anew when the contraction slows, the step size changes or
    /// the iterations fail (`reuse`).
    Reuse,
    /// Full Newton: a new matrix every iteration (`every-iteration`).
    #[default]
    EveryIteration,
}

kebab_names!(JacobianPolicy, "a Jacobian policy", {
    Reuse => "reuse",
    EveryIteration => "every-iteration",
});

/// Solver settings. A scene must give `dt` and `t_end`; every other field
/// has the default documented on it, as [`SolverSpec::new`] sets it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverSpec {
    /// Integrator. Default generalized-α.
    pub integrator: IntegratorKind,
    /// Spectral radius at infinite frequency ρ∞ ∈ [0, 1] (generalized-α).
    /// Default 0.9.
    pub rho_inf: f64,
    /// Step (fixed stepping) or first step (adaptive), s. No default in a
    /// scene; 1e-3 s in [`SolverSpec::default`].
    pub dt: f64,
    /// Whether the step adapts to a local error estimate. Default false
    /// (always true for [`IntegratorKind::RungeKutta45`]).
    pub adaptive: bool,
    /// Relative local error tolerance (adaptive stepping). Default 1e-6.
    pub tolerance: f64,
    /// Smallest step before an adaptive run gives up, s. Default
    /// `dt` · [`SolverSpec::DT_MIN_PER_DT`] = `dt` · 1e-6.
    pub dt_min: f64,
    /// Largest step, s. Default `t_end`.
    pub dt_max: f64,
    /// End time, s. No default in a scene; 1 s in [`SolverSpec::default`].
    pub t_end: f64,
    /// Newton tolerance on the scaled correction. Default 1e-10 (in a scene
    /// with `radau5`, [`SolverSpec::RADAU_NEWTON_TOLERANCE`]).
    pub newton_tolerance: f64,
    /// Newton iterations per step before the step fails. Default 25.
    pub max_iterations: usize,
    /// When generalized-α forms its iteration matrix. Default
    /// [`JacobianPolicy::EveryIteration`] (Radau IIA always follows RADAU5's reuse
    /// rules; rk45 has none).
    pub jacobian: JacobianPolicy,
}

impl SolverSpec {
    /// The default Newton tolerance of a scene with `radau5` (fixed steps
    /// iterate to it): 1e-9, above the round-off floor of its stage
    /// residual on stiff sections.
    pub const RADAU_NEWTON_TOLERANCE: f64 = 1e-9;

    /// The default `dt_min` as a fraction of `dt`.
    pub const DT_MIN_PER_DT: f64 = 1e-6;

    /// The settings of a run to `t_end` s with the step (or first step)
    /// `dt` s, every other field at its default (see the fields): the step
    /// bounds `dt_min = dt · 1e-6` and `dt_max = t_end`.
    pub fn new(dt: f64, t_end: f64) -> Self {
        SolverSpec {
            integrator: IntegratorKind::default(),
            rho_inf: 0.9,
            dt,
            adaptive: false,
            tolerance: 1e-6,
            dt_min: dt * Self::DT_MIN_PER_DT,
            dt_max: t_end,
            t_end,
            newton_tolerance: 1e-10,
            max_iterations: 25,
            jacobian: JacobianPolicy::EveryIteration,
        }
    }
}

impl Default for SolverSpec {
    /// A run of 1 s in fixed steps of 1 ms: `SolverSpec::new(1e-3, 1.0)`.
    fn default() -> Self {
        Self::new(1e-3, 1.0)
    }
}

/// Output settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutputSpec {
    /// Time between output rows, s. Default 0.01 s.
    pub every: f64,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec { every: 0.01 }
    }
}

/// A dead load at the tip, in joint components: a force of fixed direction
/// in the joint frame and a conservative moment about a fixed joint axis.
/// Both default to zero.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TipLoad {
    /// Force, N.
    pub force: [f64; 3],
    /// Moment, N m: its work is the moment times the rotation of the tip
    /// section about the moment's axis.
    pub moment: [f64; 3],
}

impl TipLoad {
    /// Whether the load is zero.
    pub fn is_zero(&self) -> bool {
        self.force.iter().chain(&self.moment).all(|c| *c == 0.0)
    }
}

/// Where a point load acts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LoadPlace {
    /// At the tip, wherever it is (it follows a varying length).
    Tip,
    /// At a distance from the joint along the undeformed axis, m (fixed
    /// lengths only).
    At(f64),
}

/// A hub (`[hub]`): the joint frame's rotation about one of its own axes is
/// an unknown, the angle θ of a rigid hub driven by a torque (docs/hub.md).
/// The scene's motion then describes the base the hub turns on; the joint
/// frame is the base frame turned by θ about `axis`.
#[derive(Clone, Debug)]
pub struct HubSpec {
    /// The joint axis the hub turns about: 0, 1, 2 for x, y, z.
    pub axis: usize,
    /// The hub's moment of inertia about its axis J_h, kg m² (≥ 0; 0: a
    /// pinned root).
    pub inertia: f64,
    /// Viscous damping of the hub's bearing, N m s (≥ 0).
    pub damping: f64,
    /// Initial angle θ(0), rad.
    pub angle: f64,
    /// Initial rate θ̇(0), rad/s.
    pub rate: f64,
    /// A prescribed torque τ(t) on the hub, N m (feed-forward with a
    /// controller).
    pub torque: Option<MotionProfile>,
    /// A feedback law on the hub's angle.
    pub control: Option<HubControl>,
}

/// A PD law on the hub: `τ = k_p (θ_ref − θ) + k_d (θ̇_ref − θ̇)`, added to
/// the prescribed torque.
#[derive(Clone, Debug)]
pub struct HubControl {
    /// Proportional gain k_p, N m/rad (≥ 0).
    pub kp: f64,
    /// Derivative gain k_d, N m s/rad (≥ 0).
    pub kd: f64,
    /// The reference angle θ_ref(t), rad (its rate is the profile's
    /// derivative).
    pub angle: MotionProfile,
}

impl HubSpec {
    /// The torque on the hub at `t` for the hub state (θ, θ̇): the profile
    /// plus the feedback, N m.
    pub fn torque(&self, t: f64, angle: f64, rate: f64) -> f64 {
        let profile = self.torque.as_ref().map_or(0.0, |p| p.sample(t).value);
        let feedback = self.control.as_ref().map_or(0.0, |c| {
            let reference = c.angle.sample(t);
            c.kp * (reference.value - angle) + c.kd * (reference.rate - rate)
        });
        profile + feedback
    }

    /// The state-independent part of [`Self::torque`] at `t` and the
    /// feedback gains (k_p, k_d): `τ = τ₀ − k_p θ − k_d θ̇`.
    pub fn torque_parts(&self, t: f64) -> (f64, f64, f64) {
        let (kp, kd) = self.control.as_ref().map_or((0.0, 0.0), |c| (c.kp, c.kd));
        (self.torque(t, 0.0, 0.0), kp, kd)
    }
}

/// A point load `[[load]]`: a force and a moment at a place of the beam,
/// dead (joint components, fixed direction) or follower (section
/// components: they turn with the section), scaled in time by a profile.
#[derive(Clone, Debug)]
pub struct LoadSpec {
    /// Where it acts.
    pub at: LoadPlace,
    /// Force, N: joint components (dead) or section components (follower).
    pub force: [f64; 3],
    /// Moment, N m, in the same components as the force; its work is the
    /// moment times the rotation of the section about the moment's axis.
    pub moment: [f64; 3],
    /// Whether the load turns with the section.
    pub follower: bool,
    /// Factor in time (`None`: 1).
    pub scale: Option<MotionProfile>,
}

impl LoadSpec {
    /// The dead tip load of `tip.force` and `tip.moment`.
    pub fn tip(load: &TipLoad) -> Self {
        LoadSpec {
            at: LoadPlace::Tip,
            force: load.force,
            moment: load.moment,
            follower: false,
            scale: None,
        }
    }

    /// Whether the load's factor is the same at all times.
    pub fn is_constant(&self) -> bool {
        self.scale.as_ref().is_none_or(MotionProfile::is_constant)
    }

    /// The factor at `t`.
    pub fn factor(&self, t: f64) -> f64 {
        self.scale.as_ref().map_or(1.0, |p| p.sample(t).value)
    }
}

/// Everything a simulation needs, validated.
#[derive(Clone, Debug)]
pub struct ModelSpec {
    /// Title of the scene.
    pub title: String,
    /// Active fields. No default.
    pub fields: Fields,
    /// Strain measures. Default [`ModelSpec::DEFAULT_KINEMATICS`],
    /// small-strain.
    pub kinematics: Kinematics,
    /// Model order N, one of [`Kinematics::orders`] of `kinematics` (2, 3,
    /// 4; 6 for small-strain). Default the family's whole energy,
    /// [`Kinematics::whole_energy_order`]: 6 for small-strain, 4 for
    /// second-order.
    pub order: u8,
    /// Interpolation. Default [`ModelSpec::DEFAULT_ELEMENT`], cubic-axial.
    pub element: ElementKind,
    /// The rotation order p of the measures (`model.rotation_order`: 2 or 3
    /// for the spatial small-strain series at orders 3 and 4,
    /// `EXACT_ROTATION` for the whole energy); `None`, the default, is
    /// [`Kinematics::default_rotation_order_of`] the fields and order.
    pub rotation_order: Option<u8>,
    /// Whether the sections' bending rotary inertia ρI_y, ρI_z is modelled
    /// (`model.rotary_inertia`, spatial fields only; default false, an
    /// Euler-Bernoulli beam). The twist's polar part ρI_p is always there.
    pub rotary_inertia: bool,
    /// Segments from the joint outwards (at least one).
    pub segments: Vec<SegmentSpec>,
    /// Reference motion.
    pub motion: ReferenceMotionSpec,
    /// Damping.
    pub damping: DampingSpec,
    /// Point mass at the tip, kg. Default 0.
    pub tip_mass: f64,
    /// The coupling groups of the strain energy kept
    /// (`flexbeam_generated::AXIAL_BENDING`, `BENDING_BENDING`,
    /// `BENDING_TORSION`; `model.couplings`). Default all.
    pub couplings: u8,
    /// A payload's principal moments of inertia at the tip about the tip
    /// section's x (tangent), y and z axes, kg m². Default zero.
    pub tip_rotary_inertia: [f64; 3],
    /// Dead load at the tip (`tip.force`, `tip.moment`). Default zero.
    pub tip_load: TipLoad,
    /// Point loads (`[[load]]`), besides the tip load. Default none.
    pub loads: Vec<LoadSpec>,
    /// A torque-driven hub (`[hub]`): the joint's rotation about one axis
    /// is an unknown. Default none (the joint motion is prescribed).
    pub hub: Option<HubSpec>,
    /// Initial state.
    pub initial: InitialState,
    /// Solver.
    pub solver: SolverSpec,
    /// Output.
    pub output: OutputSpec,
    /// The spatial model a planar reduction replaced (`model.reduce_planar`,
    /// [`ModelSpec::planar_reduction`]): `fields` then names the plane's
    /// fields and this the scene's own; `None` when nothing was reduced.
    pub reduced_from: Option<ReducedFrom>,
}

/// What a planar reduction of a spatial scene replaced: the scene's
/// fields (`"xyz"`) and rotation order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReducedFrom {
    /// The scene's fields.
    pub fields: Fields,
    /// The scene's `model.rotation_order`.
    pub rotation_order: Option<u8>,
}

impl ModelSpec {
    /// The model with a planar reduction undone: the scene's spatial fields
    /// and rotation order again. Modes, Campbell diagrams, the state space
    /// and statics use it, since a plane's kernels have neither the twist
    /// nor the bending out of the plane (the modes and the equilibrium's
    /// components along them). A model that was not reduced is returned as
    /// it is, and so is one whose spatial kernels are not built (a build of
    /// the `planar` feature alone), which has the plane's kernels only.
    pub fn unreduced(&self) -> ModelSpec {
        let mut model = self.clone();
        if let Some(from) = model
            .reduced_from
            .filter(|from| flexbeam_generated::is_built(from.fields))
        {
            model.fields = from.fields;
            model.rotation_order = from.rotation_order;
            model.reduced_from = None;
        }
        model
    }

    /// The note the screen and the summary give of a planar reduction
    /// (`None` without one).
    pub fn reduction_note(&self) -> Option<String> {
        self.reduced_from.map(|from| {
            format!(
                "the {} scene stays in the {} plane, so the {} kernels run (the spatial ones give the same result to round-off at several times the cost; `model.reduce_planar = false` keeps them)",
                from.fields, self.fields, self.fields
            )
        })
    }

    /// The strain measures when a scene does not give them: small strain,
    /// large rotation (FORMULATION.md section 2a).
    pub const DEFAULT_KINEMATICS: Kinematics = Kinematics::SmallStrain;
    /// The interpolation when a scene does not give one: cubic Hermite u,
    /// free of membrane locking.
    pub const DEFAULT_ELEMENT: ElementKind = ElementKind::CubicAxial;

    /// The generated variant of the model's fields, interpolation,
    /// measures and order; `None` when none is generated (the scene reader
    /// admits only generated combinations). It may be of a kernel family
    /// this build leaves out ([`flexbeam_generated::is_built`]).
    pub fn variant(&self) -> Option<&'static Variant> {
        GENERATED.iter().find(|v| {
            v.fields == self.fields
                && v.element == self.element
                && v.kinematics == self.kinematics
                && v.rotation_order == self.measures_order()
                && v.order == self.order
        })
    }

    /// The kinematic order p of the measures: `rotation_order`, or the
    /// default of the family at the model's fields and order
    /// ([`Kinematics::default_rotation_order_of`]: exact in rotation for the
    /// spatial small-strain whole energy).
    pub fn measures_order(&self) -> u8 {
        self.rotation_order.unwrap_or(
            self.kinematics
                .default_rotation_order_of(self.fields, self.order),
        )
    }

    /// The plane a spatial model's problem stays in, if it does: the x-y
    /// fields when nothing moves, pushes or accelerates it along z and the
    /// joint turns about z only; the x-z fields likewise with y. `None` for
    /// a planar model, with the bending rotary inertia (the planar variants
    /// have none), or when the problem leaves every plane. In such a plane
    /// the spatial measures are the planar ones exactly, so the planar
    /// kernels give the same result at a fraction of the cost.
    pub fn planar_reduction(&self) -> Option<Fields> {
        if !self.fields.is_spatial() || self.rotary_inertia || self.motion.rotation.is_some() {
            return None;
        }
        let m = &self.motion;
        // Dead and follower alike: a follower load's section components
        // stay in the plane of a section that stays in it.
        let forces = std::iter::once(self.tip_load.force)
            .chain(self.loads.iter().map(|l| l.force))
            .collect::<Vec<_>>();
        let moments = std::iter::once(self.tip_load.moment)
            .chain(self.loads.iter().map(|l| l.moment))
            .collect::<Vec<_>>();
        // (fields, its normal component, the spin axis it allows)
        [(Fields::Xy, 2, 2), (Fields::Xz, 1, 1)]
            .into_iter()
            .find(|&(_, normal, spin)| {
                (0..3).all(|k| k == spin || m.omega[k].is_none())
                    && m.driven.is_none_or(|d| d.axis == spin)
                    && self.hub.as_ref().is_none_or(|h| h.axis == spin)
                    && m.origin[normal].is_none()
                    && m.gravity[normal] == 0.0
                    && forces.iter().all(|f| f[normal] == 0.0)
                    && moments
                        .iter()
                        .all(|mm| (0..3).all(|k| k == normal || mm[k] == 0.0))
            })
            .map(|(fields, _, _)| fields)
    }

    /// The names of the coupling groups switched off (of those the fields
    /// have), e.g. `["bending-torsion"]`.
    pub fn couplings_off(&self) -> Vec<&'static str> {
        use flexbeam_generated::{AXIAL_BENDING, BENDING_BENDING, BENDING_TORSION};
        let off = self.fields.coupling_groups() & !self.couplings;
        [
            (AXIAL_BENDING, "axial-bending"),
            (BENDING_BENDING, "bending-bending"),
            (BENDING_TORSION, "bending-torsion"),
        ]
        .into_iter()
        .filter(|(group, _)| off & group != 0)
        .map(|(_, name)| name)
        .collect()
    }

    /// Whether some segment's exposed length varies in time.
    pub fn length_varies(&self) -> bool {
        !self.segments.iter().all(SegmentSpec::fixed_length)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_list_the_allowed() {
        for &kind in IntegratorKind::ALL {
            assert_eq!(kind.to_string().parse::<IntegratorKind>(), Ok(kind));
        }
        for &state in InitialState::ALL {
            assert_eq!(state.to_string().parse::<InitialState>(), Ok(state));
        }
        assert_eq!(IntegratorKind::RungeKutta45.to_string(), "rk45");
        assert_eq!(
            "GeneralizedAlpha"
                .parse::<IntegratorKind>()
                .unwrap_err()
                .to_string(),
            "\"GeneralizedAlpha\" is not an integrator; it must be \"generalized-alpha\", \"rk45\", \"radau5\", \"energy-conserving\" or \"rodas4\""
        );
        assert_eq!(quoted_choices(&["a", "b", "c"]), "\"a\", \"b\" or \"c\"");
    }

    #[test]
    fn solver_defaults_follow_the_step_and_the_end_time() {
        let s = SolverSpec::new(0.002, 3.0);
        assert_eq!((s.dt_min, s.dt_max), (0.002 * 1e-6, 3.0));
        assert_eq!(SolverSpec::default(), SolverSpec::new(1e-3, 1.0));
        assert_eq!(SolverSpec::default().dt_min, 1e-9);
    }
}
