//! The assembled beam: element kernels summed into global banded matrices,
//! the root clamped, a point mass at the tip.
//!
//! The equations are `M q̈ + C q̇ + K q + r_nl(q) = f` with
//! `M` the mass, `C = D + G + C_flow` (damping, gyroscopic, flow),
//! `K = K_lin + K_ref + K_flow` and `r_nl` the strain residual beyond linear.
//! What does not change is not recomputed: for a fixed length the mass, the
//! linear stiffness and the damping are assembled once; the reference-motion
//! terms are assembled once per time; only `r_nl` and its tangent depend on
//! the state. This module calls kernels; it derives no mechanics, and what
//! an unknown is (its field, derivative, clamp) it reads from the variant.

use crate::mesh::{ElementGeometry, Mesh};
use crate::model::{DampingSpec, ModelSpec};
use crate::motion::Sample;
use crate::reference::{JointMotion, ReferenceError};
use crate::solve::banded::BandedMatrix;
use flexbeam_generated::{BeamElement, Dof, ElementInputs, Field, PointInputs};
use flexbeam_generated::{PointKernel as _, StrainModel as _};
use std::marker::PhantomData;

mod beam;
pub mod frame;
mod hub;
mod lanes;
mod loads;
mod point;
mod probe;
mod strain;
mod time_rate;

pub use beam::{Beam, BeamSystem, Builder, NotBuilt, SetupError};
pub use hub::TangentCoefficients;
pub use lanes::WIDTH as LANE_WIDTH;
pub use time_rate::MotionRateScratch;

use loads::Loads;
use point::TipBody;

/// The state-independent matrices and load at one time.
#[derive(Clone, Debug)]
pub struct LinearParts {
    /// Mass M.
    pub mass: BandedMatrix,
    /// Linear strain stiffness K_lin.
    pub stiffness: BandedMatrix,
    /// Damping D = a M + b K_lin.
    pub damping: BandedMatrix,
    /// Gyroscopic and flow terms of q̇: G + C_flow.
    pub gyroscopic: BandedMatrix,
    /// Reference and flow stiffness: K_ref + K_flow.
    pub reference_stiffness: BandedMatrix,
    /// Load f (gravity, joint acceleration, centrifugal, flow).
    pub load: Vec<f64>,
    /// Time the parts were assembled for.
    pub time: f64,
}

/// The energy of the beam and the power flowing into it at one state: the
/// sums of the generated energy kernels over the elements and the tip mass
/// (docs/telescopic.md, the energy balance). With a fixed, non-rotating
/// joint frame and no damping, the equations of motion make
/// `d(kinetic + strain)/dt = drive_power() + kinetic_inflow + strain_inflow`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnergyBalance {
    /// Kinetic energy `½∫ρA|ṗ|² dx` (+ a spatial beam's sections' and the
    /// payload's rotational energy, + the tip mass's), relative to the joint
    /// frame, the sliding speeds included, J.
    pub kinetic: f64,
    /// Strain energy, J.
    pub strain: f64,
    /// Inertia part of the drive power: `∫ρA (a − g)·w dx` (+ a spatial
    /// beam's sections' inertia moments on the transport part of their
    /// rotation rate, + the tip mass's), w the transport velocity, W.
    pub drive_inertia: f64,
    /// Strain part of the drive power: the virtual strain work along w, W.
    pub drive_strain: f64,
    /// Kinetic energy carried into the elements through their ends by the
    /// material crossing them, W.
    pub kinetic_inflow: f64,
    /// Strain energy carried in the same way, W.
    pub strain_inflow: f64,
}

impl EnergyBalance {
    /// Kinetic plus strain energy, J.
    pub fn energy(&self) -> f64 {
        self.kinetic + self.strain
    }

    /// Power of the drive, the reaction forces that impose the prescribed
    /// sliding, W.
    pub fn drive_power(&self) -> f64 {
        self.drive_inertia + self.drive_strain
    }
}

/// What [`Beam::assemble`] assembles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Assembly {
    /// Every part, the mass, linear stiffness and damping included.
    Everything,
    /// Only what varies in time: everything but the mass, linear stiffness
    /// and damping for a fixed length, and nothing at all when neither the
    /// length nor the reference motion varies (what was assembled holds).
    TimeVarying,
}

/// The internal forces at the root, from the clamp's reactions.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RootForces {
    /// Axial force, tension positive, N.
    pub axial: f64,
    /// Bending moment `EI s''` of [`Beam::bending_field`] (the plane's lateral
    /// field; v for the spatial fields), N m.
    pub bending: f64,
    /// The moment vector in joint components, N m: the torque about x (the
    /// twist's reaction; 0 without twist), `−EI_y w''` about y and
    /// `EI_z v''` about z (0 for a plane's absent field), to first order;
    /// for a nonlinear model the generalized reactions of the root's
    /// slopes and twist.
    pub moment: [f64; 3],
}

/// A beam assembled from the generated variant `K`: the element loops,
/// the one part of the runtime generic over the kernels. Everything above
/// sees it as a [`Beam`] (its inherent methods implement the trait; their
/// documentation is the trait's).
pub(crate) struct VariantSystem<K: BeamElement> {
    mesh: Mesh,
    motion: JointMotion,
    damping: DampingSpec,
    tip_mass: f64,
    /// A payload's principal moments of inertia at the tip, kg m².
    tip_rotary: [f64; 3],
    /// The strain kernels along the path chosen at set-up, with their
    /// prepared coefficients.
    strain: strain::Strain<K>,
    geometry: Vec<ElementGeometry>,
    inputs: Vec<ElementInputs>,
    time: f64,
    /// Global unknowns of the tip mass (the tip's unknowns of
    /// `K::TipMass`).
    tip_point: Vec<Option<usize>>,
    /// Global unknowns of the payload's rotation (the tip's
    /// `K::Payload`).
    payload_point: Vec<Option<usize>>,
    /// The point loads (the tip load and `[[load]]`), placed at the
    /// current time.
    loads: Loads,
    // Element scratch, allocated once.
    q_e: Vec<f64>,
    /// An element's q̇ and q̈ (the records' kinetic energy and root forces).
    qd_e: Vec<f64>,
    qdd_e: Vec<f64>,
    r_e: Vec<f64>,
    a_e: Vec<f64>,
    b_e: Vec<f64>,
    c_e: Vec<f64>,
    f_e: Vec<f64>,
    /// The torque-driven hub, its angle the last unknown.
    hub: Option<hub::Hub>,
    hub_scratch: hub::HubScratch,
    // `fn() -> K`: the system is `Send` whatever the kernel type.
    _variant: PhantomData<fn() -> K>,
}

impl<K: BeamElement> std::fmt::Debug for VariantSystem<K> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("VariantSystem")
            .field("variant", &std::any::type_name::<K>())
            .field("mesh", &self.mesh)
            .field("time", &self.time)
            .finish_non_exhaustive()
    }
}

impl<K: BeamElement> VariantSystem<K> {
    /// Builds the system of a validated model.
    ///
    /// # Errors
    /// If the reference motion cannot be built.
    pub fn new(spec: &ModelSpec) -> Result<Self, ReferenceError> {
        let mesh = Mesh::new(K::DOFS, &spec.segments);
        let mesh_unknowns = mesh.unknowns();
        let motion = JointMotion::new(&spec.motion)?;
        let n = K::NDOF;
        let tip_point = K::TipMass::UNKNOWNS
            .iter()
            .map(|&(f, d)| mesh.tip_unknown(f, d))
            .collect();
        let disabled = K::FIELDS.coupling_groups() & !spec.couplings;
        assert_eq!(
            K::Strain::COUPLING_GROUPS & disabled,
            disabled,
            "{}: the variant cannot switch off the coupling groups {disabled:#b} (the scene reader admits only those it can)",
            K::FIELDS
        );
        let payload_point = K::Payload::UNKNOWNS
            .iter()
            .map(|&(f, d)| mesh.tip_unknown(f, d))
            .collect();
        assert!(
            K::TipMass::UNKNOWNS.len() <= POINT_UNKNOWNS
                && K::Payload::UNKNOWNS.len() <= POINT_UNKNOWNS,
            "{}: a point reads at most {POINT_UNKNOWNS} unknowns",
            K::FIELDS
        );
        let mut s = VariantSystem {
            mesh,
            motion,
            damping: spec.damping,
            tip_mass: spec.tip_mass,
            tip_rotary: spec.tip_rotary_inertia,
            strain: strain::Strain::new(disabled),
            geometry: Vec::new(),
            inputs: Vec::new(),
            time: f64::NAN,
            tip_point,
            payload_point,
            loads: Loads::new::<K>(spec),
            q_e: vec![0.0; n],
            qd_e: vec![0.0; n],
            qdd_e: vec![0.0; n],
            r_e: vec![0.0; n],
            a_e: vec![0.0; n * n],
            b_e: vec![0.0; n * n],
            c_e: vec![0.0; n * n],
            f_e: vec![0.0; n],
            hub: spec.hub.clone().map(|h| hub::Hub::new(h, mesh_unknowns)),
            hub_scratch: hub::HubScratch::new(n.max(6)),
            _variant: PhantomData,
        };
        s.set_time(0.0);
        Ok(s)
    }

    pub fn element_dofs(&self) -> &'static [Dof] {
        K::DOFS
    }

    pub fn element_unknowns(&self) -> usize {
        K::NDOF
    }

    pub fn nonlinear_strain(&self) -> bool {
        K::NONLINEAR
    }

    pub fn polynomial_strain(&self) -> bool {
        K::Strain::KINEMATIC_ORDER != flexbeam_generated::EXACT_ROTATION
    }

    pub fn bending_field(&self) -> Field {
        K::LATERAL[0]
    }

    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    pub fn motion(&self) -> &JointMotion {
        &self.motion
    }

    pub fn unknowns(&self) -> usize {
        self.mesh.unknowns() + usize::from(self.hub.is_some())
    }

    pub fn fixed_length(&self) -> bool {
        self.mesh.fixed_length()
    }

    pub fn matrices_constant(&self) -> bool {
        // A linear model's follower load is a load stiffness.
        let load_stiffness_constant = self
            .loads
            .iter()
            .all(|l| !l.spec.follower || l.is_constant());
        self.fixed_length()
            && self.motion.spin_is_constant()
            && load_stiffness_constant
            && self.hub.is_none()
    }

    pub fn nonlinear(&self) -> bool {
        K::NONLINEAR || self.hub.is_some()
    }

    pub fn new_matrix(&self) -> BandedMatrix {
        let b = self.mesh.bandwidth();
        BandedMatrix::with_border(self.unknowns(), b, b, usize::from(self.hub.is_some()))
    }

    pub fn new_parts(&self) -> LinearParts {
        LinearParts {
            mass: self.new_matrix(),
            stiffness: self.new_matrix(),
            damping: self.new_matrix(),
            gyroscopic: self.new_matrix(),
            reference_stiffness: self.new_matrix(),
            load: vec![0.0; self.unknowns()],
            time: f64::NAN,
        }
    }

    pub fn set_time(&mut self, t: f64) {
        if t == self.time {
            return;
        }
        self.time = t;
        self.mesh.geometry(t, &mut self.geometry);
        let mut motion = self.motion.at(t);
        if let Some(hub) = &mut self.hub {
            hub.set_base(motion);
            motion = hub.joint;
        }
        self.inputs.clear();
        for (e, g) in self.geometry.iter().enumerate() {
            let section = self.mesh.segments()[self.mesh.segment_of(e)].section;
            self.inputs.push(ElementInputs {
                l: g.l,
                x_a: g.x_a,
                section,
                motion,
                flow: g.flow,
            });
        }
        self.strain.prepare(&self.inputs);
        self.place_loads(t);
    }

    /// Finds each load's element and its shape functions at time `t`.
    fn place_loads(&mut self, t: f64) {
        self.loads.place::<K>(&self.geometry, t);
    }

    /// Whether every load is the same at all times.
    fn loads_constant(&self) -> bool {
        self.loads.constant()
    }

    pub fn set_load_scale(&mut self, table: usize, scale: Option<f64>) -> bool {
        if !self.loads.set_scale(table, scale) {
            return false;
        }
        let t = self.time;
        if t.is_finite() {
            self.place_loads(t);
        }
        true
    }

    pub fn set_joint_target(&mut self, now: f64, time: f64, target: Sample) -> bool {
        if !self.motion.set_target(now, time, target) {
            return false;
        }
        // The element inputs at the current time are moved again, from the
        // new plan (which keeps the motion at `now`).
        let t = self.time;
        if t.is_finite() {
            self.time = f64::NAN;
            self.set_time(t);
        }
        true
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    fn tip_inputs(&self) -> PointInputs {
        let last = self.geometry.last().expect("at least one element");
        PointInputs {
            mass: self.tip_mass,
            x: last.x_a + last.l,
            x_dot: last.flow.v,
            x_ddot: last.flow.v_dot,
            motion: self.inputs[0].motion,
            rotary_inertia: self.tip_rotary,
        }
    }

    /// Whether a payload's rotary inertia sits at the tip.
    fn has_payload(&self) -> bool {
        self.tip_rotary.iter().any(|j| *j != 0.0)
    }

    /// Whether the body is at the tip: a tip mass > 0, a payload's rotary
    /// inertia.
    fn has_body(&self, body: TipBody) -> bool {
        match body {
            TipBody::Mass => self.tip_mass > 0.0,
            TipBody::Payload => self.has_payload(),
        }
    }

    pub fn is_time_invariant(&self) -> bool {
        self.fixed_length()
            && self.motion.is_constant()
            && self.loads_constant()
            && self.hub.is_none()
    }

    pub fn assemble(&mut self, t: f64, parts: &mut LinearParts, what: Assembly) {
        let all = what == Assembly::Everything;
        // Nothing changes in time: what was assembled holds.
        if !all && parts.time.is_finite() && self.is_time_invariant() {
            parts.time = t;
            self.set_time(t);
            return;
        }
        self.set_time(t);
        let n = K::NDOF;
        // With a varying length the mass, stiffness and damping vary too.
        let what = if all || !self.fixed_length() {
            Assembly::Everything
        } else {
            Assembly::TimeVarying
        };
        let refresh_constant = what == Assembly::Everything;
        if refresh_constant {
            parts.mass.zero();
            parts.stiffness.zero();
            parts.damping.zero();
        }
        parts.gyroscopic.zero();
        parts.reference_stiffness.zero();
        parts.load.fill(0.0);
        let flow = !self.fixed_length();
        for e in 0..self.inputs.len() {
            let input = self.inputs[e];
            let dofs = self.mesh.dofs(e);
            if refresh_constant {
                self.a_e.fill(0.0);
                self.b_e.fill(0.0);
                K::mass(&input, &mut self.a_e);
                K::stiffness(&input, &mut self.b_e);
                parts.mass.add_block(dofs, &self.a_e);
                parts.stiffness.add_block(dofs, &self.b_e);
                if self.damping.mass != 0.0 {
                    parts
                        .damping
                        .add_scaled_block(dofs, self.damping.mass, &self.a_e);
                }
                if self.damping.stiffness != 0.0 {
                    parts
                        .damping
                        .add_scaled_block(dofs, self.damping.stiffness, &self.b_e);
                }
            }
            if self.hub.is_some() {
                // At the hub's joint motion, a function of its state:
                // `add_hub`.
                continue;
            }
            self.a_e.fill(0.0);
            self.b_e.fill(0.0);
            self.f_e.fill(0.0);
            K::reference_motion(&input, &mut self.a_e, &mut self.b_e, &mut self.f_e);
            if flow {
                K::flow(&input, &mut self.a_e, &mut self.b_e, &mut self.f_e);
            }
            parts.gyroscopic.add_block(dofs, &self.a_e);
            parts.reference_stiffness.add_block(dofs, &self.b_e);
            for (i, d) in dofs.iter().enumerate() {
                if let Some(g) = d {
                    parts.load[*g] += self.f_e[i];
                }
            }
            debug_assert_eq!(self.f_e.len(), n);
        }
        for body in TipBody::BOTH {
            if self.has_body(body) {
                self.assemble_point(parts, what, body);
            }
        }
        if let Some(hub) = &self.hub {
            let i = hub.index;
            let (torque, kp, kd) = hub.spec.torque_parts(t);
            let torque = torque + hub.input;
            if refresh_constant {
                parts.mass.add(i, i, hub.spec.inertia);
                parts.damping.add(i, i, hub.spec.damping + kd);
                parts.stiffness.add(i, i, kp);
            }
            // The hub's inertia about its axis turns with the base too:
            // `J_h (θ̈ + e·ω̇_B)`.
            parts.load[i] += torque - hub.spec.inertia * hub.base_acceleration();
        }
        self.loads
            .assemble::<K>(&self.mesh, &mut parts.load, &mut parts.reference_stiffness);
        parts.time = t;
    }

    pub fn set_load_factor(&mut self, factor: f64) {
        self.loads.factor = factor;
    }

    /// Adds a body at the tip: its mass (and mass-proportional damping)
    /// with [`Assembly::Everything`], always its reference-motion terms, and
    /// its flow terms for a varying length (none for a payload's rotation,
    /// which reads the tip's nodal slopes only).
    fn assemble_point(&mut self, parts: &mut LinearParts, what: Assembly, body: TipBody) {
        let p = self.tip_inputs();
        let kernels = body.kernels::<K>();
        let dofs = body.dofs(&self.tip_point, &self.payload_point);
        let np = dofs.len();
        // The element scratch is at least as large as the point's.
        let (m, c, k, f) = (
            &mut self.a_e[..np * np],
            &mut self.b_e[..np * np],
            &mut self.c_e[..np * np],
            &mut self.f_e[..np],
        );
        for buffer in [&mut *m, &mut *c, &mut *k, &mut *f] {
            buffer.fill(0.0);
        }
        if what == Assembly::Everything {
            (kernels.mass)(&p, m);
            parts.mass.add_block(dofs, m);
            if self.damping.mass != 0.0 {
                parts.damping.add_scaled_block(dofs, self.damping.mass, m);
            }
        }
        if self.hub.is_some() {
            // At the hub's joint motion: `add_hub`.
            return;
        }
        (kernels.reference_motion)(&p, c, k, f);
        if !self.mesh.fixed_length() {
            (kernels.flow)(&p, c, k, f);
        }
        parts.gyroscopic.add_block(dofs, c);
        parts.reference_stiffness.add_block(dofs, k);
        for (i, d) in dofs.iter().enumerate() {
            if let Some(g) = d {
                parts.load[*g] += f[i];
            }
        }
    }

    fn gather(&mut self, e: usize, q: &[f64]) {
        for (i, d) in self.mesh.dofs(e).iter().enumerate() {
            self.q_e[i] = d.map_or(0.0, |g| q[g]);
        }
    }

    /// Element `e`'s rates into `qd_e` and `qdd_e`.
    fn gather_rates(&mut self, e: usize, q_dot: &[f64], q_ddot: &[f64]) {
        for (i, d) in self.mesh.dofs(e).iter().enumerate() {
            self.qd_e[i] = d.map_or(0.0, |g| q_dot[g]);
            self.qdd_e[i] = d.map_or(0.0, |g| q_ddot[g]);
        }
    }

    pub fn add_nonlinear(
        &mut self,
        q: &[f64],
        r: &mut [f64],
        mut tangent: Option<(&mut BandedMatrix, f64)>,
    ) {
        if !K::NONLINEAR {
            return;
        }
        self.loads.add_nonlinear(&self.mesh, q, r, &mut tangent);
        self.add_strain_part(q, r, tangent);
    }

    pub fn add_state_loads(&mut self, q: &[f64], r: &mut [f64]) {
        if K::NONLINEAR {
            self.loads.add_nonlinear(&self.mesh, q, r, &mut None);
        }
    }

    pub fn add_strain_nonlinear(&mut self, q: &[f64], r: &mut [f64]) {
        if K::NONLINEAR {
            self.add_strain_part(q, r, None);
        }
    }

    /// The strain part of [`Self::add_nonlinear`].
    fn add_strain_part(
        &mut self,
        q: &[f64],
        r: &mut [f64],
        mut tangent: Option<(&mut BandedMatrix, f64)>,
    ) {
        let lanes_tangent = tangent.as_mut().map(|(m, f)| (&mut **m, *f));
        let grouped = self
            .strain
            .add_lanes(&self.mesh, &self.inputs, q, r, lanes_tangent);
        for e in grouped..self.inputs.len() {
            self.gather(e, q);
            self.r_e.fill(0.0);
            let input = self.inputs[e];
            match tangent.as_mut() {
                Some((matrix, factor)) => {
                    self.c_e.fill(0.0);
                    self.strain
                        .newton(e, &input, &self.q_e, &mut self.r_e, &mut self.c_e);
                    matrix.add_scaled_block(self.mesh.dofs(e), *factor, &self.c_e);
                }
                None => self
                    .strain
                    .newton_residual(e, &input, &self.q_e, &mut self.r_e),
            }
            for (i, d) in self.mesh.dofs(e).iter().enumerate() {
                if let Some(g) = d {
                    r[*g] += self.r_e[i];
                }
            }
        }
    }

    pub fn residual(
        &mut self,
        parts: &LinearParts,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
        r: &mut [f64],
    ) {
        r.iter_mut().zip(&parts.load).for_each(|(r, f)| *r = -f);
        // The five linear terms in one pass over the band.
        BandedMatrix::add_mul_vecs(
            [
                (&parts.mass, q_ddot),
                (&parts.damping, q_dot),
                (&parts.gyroscopic, q_dot),
                (&parts.stiffness, q),
                (&parts.reference_stiffness, q),
            ],
            r,
        );
        self.add_nonlinear(q, r, None);
        self.add_hub(q, q_dot, q_ddot, r, None);
    }

    pub fn slide_root(&mut self, place: Option<crate::motion::MotionProfile>) {
        self.mesh.slide_root(place);
        let t = self.time;
        self.time = f64::NAN;
        self.set_time(if t.is_finite() { t } else { 0.0 });
    }
}

/// Most unknowns a point mass or a payload reads (`K::TipMass`,
/// `K::Payload`: at most the three displacements or slopes and the
/// twist).
const POINT_UNKNOWNS: usize = 6;

/// A point's unknowns of a global vector, on the stack.
struct PointValues {
    values: [f64; POINT_UNKNOWNS],
    len: usize,
}

impl PointValues {
    fn as_slice(&self) -> &[f64] {
        &self.values[..self.len]
    }
}

/// The unknowns `dofs` of a global vector (0 where clamped).
fn at_point(dofs: &[Option<usize>], x: &[f64]) -> PointValues {
    let mut values = [0.0; POINT_UNKNOWNS];
    for (v, d) in values.iter_mut().zip(dofs) {
        *v = d.map_or(0.0, |g| x[g]);
    }
    PointValues {
        values,
        len: dofs.len(),
    }
}

impl<K: BeamElement> VariantSystem<K> {
    pub fn root_moment_gradient(&mut self, q: &[f64]) -> Vec<(usize, f64)> {
        let n = K::NDOF;
        self.gather(0, q);
        let input = self.inputs[0];
        let mut k = vec![0.0; n * n];
        let mut r = vec![0.0; n];
        K::stiffness(&input, &mut k);
        self.strain.nonlinear(&input, &self.q_e, &mut r, &mut k);
        let slope = self.bending_slope();
        self.mesh
            .dofs(0)
            .iter()
            .enumerate()
            .filter_map(|(j, d)| d.map(|g| (g, -k[slope * n + j])))
            .collect()
    }
}

/// The element loops' checks on a scene's model, run by the runtime's
/// tests on the shipped scenes (which are read there).
#[cfg(feature = "checks")]
#[doc(hidden)]
pub mod checks {
    use super::*;
    use flexbeam_generated::with_variant_at;

    pub use super::hub::checks::value_only_joint_moment_is_the_full_paths_value;

    /// A deterministic state with every unknown nonzero.
    fn state(n: usize, seed: f64) -> Vec<f64> {
        (0..n)
            .map(|i| 1e-3 * (seed + 0.37 * i as f64).sin())
            .collect()
    }

    fn check<K: BeamElement>(spec: &ModelSpec, sliding: bool) {
        let mut system = VariantSystem::<K>::new(spec).unwrap();
        let n = system.unknowns();
        let (q, q_dot, zero) = (state(n, 1.0), state(n, 2.0), vec![0.0; n]);
        let t = 5.0;
        let balance = system.energy_balance(t, &q, &q_dot, &zero);
        let kinetic = system.kinetic_energy(&q, &q_dot);
        assert!(
            (kinetic - balance.kinetic).abs() <= 1e-14 * balance.kinetic,
            "{kinetic} vs the balance's {}",
            balance.kinetic
        );
        let mut parts = system.new_parts();
        system.assemble(t, &mut parts, Assembly::Everything);
        let mut m_qd = vec![0.0; n];
        parts.mass.mul_vec(&q_dot, &mut m_qd);
        let quadratic = 0.5 * m_qd.iter().zip(&q_dot).map(|(a, b)| a * b).sum::<f64>();
        if sliding {
            // The material's sliding speed carries kinetic energy of its own.
            assert!(
                kinetic > 2.0 * quadratic,
                "{kinetic} vs ½ q̇ᵀMq̇ = {quadratic}"
            );
        } else {
            assert!(
                (kinetic - quadratic).abs() <= 1e-13 * quadratic,
                "{kinetic} vs ½ q̇ᵀMq̇ = {quadratic}"
            );
        }
    }

    /// [`Beam::add_nonlinear`] over groups of elements through the
    /// lane kernels against one element per call of the prepared kernel,
    /// the same assembly written out here: equal bit for bit, the residual
    /// and the iteration matrix, with a last element outside every group.
    fn nonlinear_by_lanes_equals_one_element_per_call<K: BeamElement>(spec: &ModelSpec) {
        let mut system = VariantSystem::<K>::new(spec).unwrap();
        assert_eq!(system.strain.path(), strain::StrainPath::Lanes);
        let n = system.unknowns();
        let q = state(n, 0.3).iter().map(|x| 100.0 * x).collect::<Vec<_>>();
        let (mut r, mut matrix) = (vec![0.0; n], system.new_matrix());
        system.add_nonlinear(&q, &mut r, Some((&mut matrix, 0.7)));
        let mut r_alone = vec![0.0; n];
        system.add_nonlinear(&q, &mut r_alone, None);
        let (mut r_one, mut matrix_one) = (vec![0.0; n], system.new_matrix());
        let mut r_alone_one = vec![0.0; n];
        let (nd, nc) = (K::NDOF, K::Strain::STRAIN_COEFFICIENTS);
        for e in 0..system.inputs.len() {
            let mut c = vec![0.0; nc];
            K::Strain::prepare_strain(&system.inputs[e], &mut c);
            let dofs = system.mesh.dofs(e);
            let q_e: Vec<f64> = dofs.iter().map(|d| d.map_or(0.0, |g| q[g])).collect();
            let (mut r_e, mut k_e) = (vec![0.0; nd], vec![0.0; nd * nd]);
            K::Strain::strain_nonlinear_prepared(&system.inputs[e], &c, &q_e, &mut r_e, &mut k_e);
            matrix_one.add_scaled_block(dofs, 0.7, &k_e);
            let mut rr_e = vec![0.0; nd];
            K::Strain::strain_nonlinear_residual_prepared(&system.inputs[e], &c, &q_e, &mut rr_e);
            for (i, d) in dofs.iter().enumerate() {
                if let Some(g) = d {
                    r_one[*g] += r_e[i];
                    r_alone_one[*g] += rr_e[i];
                }
            }
        }
        assert!(r.iter().any(|x| *x != 0.0));
        assert_eq!(r, r_one);
        assert_eq!(r_alone, r_alone_one);
        for i in 0..n {
            for j in 0..n {
                assert_eq!(
                    matrix.get(i, j).to_bits(),
                    matrix_one.get(i, j).to_bits(),
                    "({i}, {j})"
                );
            }
        }
    }

    /// [`nonlinear_by_lanes_equals_one_element_per_call`] for `spec`'s
    /// variant.
    pub fn nonlinear_parts_by_lanes_equal_one_element_per_call(spec: &ModelSpec) {
        with_variant_at!(spec.fields, spec.element, spec.kinematics, spec.measures_order(), spec.order, K => nonlinear_by_lanes_equals_one_element_per_call::<K>(spec))
            .expect("the variant is built");
    }

    /// A bent, moving state: every unknown of order `amplitude`, the rates
    /// of order `rate`, different in each unknown.
    fn bent(n: usize, amplitude: f64, rate: f64) -> (Vec<f64>, Vec<f64>) {
        let q = (0..n)
            .map(|i| amplitude * (0.7 + 0.41 * i as f64).sin())
            .collect();
        let q_dot = (0..n)
            .map(|i| rate * (1.3 + 0.29 * i as f64).cos())
            .collect();
        (q, q_dot)
    }

    fn mass_form_matches_the_general_kernel<K: BeamElement>(spec: &ModelSpec, t: f64) {
        let mut system = VariantSystem::<K>::new(spec).unwrap();
        system.set_time(t);
        assert!(system.fixed_length());
        let omega = system.inputs[0].motion.omega;
        assert!(
            omega.iter().any(|w| w.abs() > 0.1),
            "the joint turns: {omega:?}"
        );
        let (q, q_dot) = bent(system.unknowns(), 0.05, 0.8);
        let shortcut = system.kinetic_energy(&q, &q_dot);
        let general = system.kinetic_energy_of(&q, &q_dot, false);
        assert!(general > 0.0);
        assert!(
            (shortcut - general).abs() <= 1e-12 * general,
            "{}: ½ q̇ᵀMq̇ = {shortcut} vs the general kernel's {general}",
            K::FIELDS
        );
    }

    /// At a fixed length the records' kinetic energy, from the element
    /// masses, is the general kernel's `½∫ρA|ṗ|² dx` (and the spatial
    /// sections' rotary part) to rounding, on a bent, moving beam whose
    /// joint turns: the energy relative to the joint frame carries no
    /// transport terms without sliding (FORMULATION.md section 4). The
    /// planar spin-up with a tip mass and payload, and the spatial pitched
    /// blade with its sections' rotary inertia, both mid spin-up.
    pub fn kinetic_energy_from_the_masses_is_the_general_kernels_on_a_turning_joint(
        spec: &ModelSpec,
        t: f64,
    ) {
        with_variant_at!(spec.fields, spec.element, spec.kinematics, spec.measures_order(), spec.order, K => mass_form_matches_the_general_kernel::<K>(spec, t))
            .expect("the variant is built");
    }

    /// The kinetic energy is the energy balance's (the generated kernels of
    /// the elements and the tip mass), and `½ q̇ᵀ M q̇` for a beam that
    /// neither slides nor changes length (docs/telescopic.md).
    pub fn kinetic_energy_is_the_balance_one_and_the_mass_form_at_fixed_length(
        spec: &ModelSpec,
        sliding: bool,
    ) {
        with_variant_at!(spec.fields, spec.element, spec.kinematics, spec.measures_order(), spec.order, K => check::<K>(spec, sliding))
            .expect("the variant is built");
    }
}
