//! The torque-driven hub (docs/hub.md): the joint frame's rotation θ about
//! one of its own axes e is an unknown, the last of the system's.
//!
//! The scene's motion is the base's; the joint frame is the base frame
//! turned by θ about e, so in joint components (R = R_e(θ), w = Rᵀω_B,
//! ẇ = Rᵀω̇_B)
//!
//! ```text
//! ω = w + θ̇ e,   ω̇ = ẇ − θ̇ e × w + θ̈ e,   a_G = Rᵀa_B,   g = Rᵀg_B,
//! ```
//!
//! and `∂(Rᵀv)/∂θ = −e × Rᵀv`. The beam rows are the generated inertia
//! residual at this motion, their hub column its generated derivatives by
//! the motion inputs times `∂m/∂(θ, θ̇, θ̈)`; the hub row is
//! `J_h θ̈ + c θ̇ − τ + e·(H − M_loads)`, H the generated moment about the
//! joint origin of the inertia and gravity forces of every element, the tip
//! mass and the payload, `M_loads` the moment of the dead loads.

use super::VariantSystem;
use super::point::TipBody;
use crate::model::HubSpec;
use crate::solve::banded::BandedMatrix;
use flexbeam_generated::{BeamElement, ElementInputs, Flow, Motion};

/// A joint-moment kernel: `(input, q, q̇, q̈, h, h_q, h_q̇, h_q̈, h_motion)`.
pub(super) type Moment = fn(
    &ElementInputs,
    &[f64],
    &[f64],
    &[f64],
    &mut [f64],
    &mut [f64],
    &mut [f64],
    &mut [f64],
    &mut [f64],
);
/// A motion-gradient kernel: `(input, q, q̇, out)`.
pub(super) type Gradient = fn(&ElementInputs, &[f64], &[f64], &mut [f64]);

/// Whether nothing flows through the element's ends (every flow input zero:
/// a fixed length on a fixed place), where the kernels emitted without the
/// flow terms (`*_fixed`) give the same values in fewer operations.
pub(super) fn without_flow(input: &ElementInputs) -> bool {
    input.flow == Flow::default()
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The hub's spec, its place among the unknowns and the joint motion of
/// its current state.
#[derive(Clone, Debug)]
pub(super) struct Hub {
    pub(super) spec: HubSpec,
    /// Its unknown (the last).
    pub(super) index: usize,
    /// The base's motion at the current time, base components.
    base: Motion,
    /// The hub state (θ, θ̇, θ̈) the joint motion is for.
    state: [f64; 3],
    /// The joint motion, joint components.
    pub(super) joint: Motion,
    /// `∂m/∂θ`, `∂m/∂θ̇`, `∂m/∂θ̈` of the motion inputs m.
    pub(super) rates: [[f64; 12]; 3],
    /// A torque set from outside between steps, N m, added to the spec's
    /// profile and feedback (0 unless set).
    pub(super) input: f64,
}

impl Hub {
    pub(super) fn new(spec: HubSpec, index: usize) -> Self {
        let mut hub = Hub {
            spec,
            index,
            base: Motion::default(),
            state: [f64::NAN; 3],
            joint: Motion::default(),
            rates: [[0.0; 12]; 3],
            input: 0.0,
        };
        let start = [hub.spec.angle, hub.spec.rate, 0.0];
        hub.update(start);
        hub
    }

    /// The axis as a unit vector.
    pub(super) fn axis(&self) -> [f64; 3] {
        let mut e = [0.0; 3];
        e[self.spec.axis] = 1.0;
        e
    }

    /// `Rᵀv`: v in base components to joint components.
    fn to_joint(&self, angle: f64, v: [f64; 3]) -> [f64; 3] {
        let (s, c) = angle.sin_cos();
        let k = self.spec.axis;
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let mut out = v;
        out[i] = c * v[i] + s * v[j];
        out[j] = -s * v[i] + c * v[j];
        out
    }

    /// `R v`: v in joint components to base components.
    pub(super) fn to_base(&self, angle: f64, v: [f64; 3]) -> [f64; 3] {
        self.to_joint(-angle, v)
    }

    /// The base's angular acceleration about the hub's axis, rad/s² (the
    /// hub's own inertia turns with it: its absolute angular acceleration
    /// is `θ̈ + e·ω̇_B`).
    pub(super) fn base_acceleration(&self) -> f64 {
        self.base.omega_dot[self.spec.axis]
    }

    /// Moves the base motion (base components) to a new time.
    pub(super) fn set_base(&mut self, base: Motion) {
        self.base = base;
        let state = self.state;
        self.state = [f64::NAN; 3];
        self.update(state);
    }

    /// Sets the hub state; whether the joint motion changed.
    pub(super) fn set_state(&mut self, state: [f64; 3]) -> bool {
        if state == self.state {
            return false;
        }
        self.update(state);
        true
    }

    fn update(&mut self, state: [f64; 3]) {
        let [angle, rate, acceleration] = state;
        let e = self.axis();
        let w = self.to_joint(angle, self.base.omega);
        let w_dot = self.to_joint(angle, self.base.omega_dot);
        let a_g = self.to_joint(angle, self.base.a_g);
        let g = self.to_joint(angle, self.base.g);
        let e_w = cross(e, w);
        self.joint = Motion {
            omega: std::array::from_fn(|k| w[k] + rate * e[k]),
            omega_dot: std::array::from_fn(|k| w_dot[k] - rate * e_w[k] + acceleration * e[k]),
            a_g,
            g,
        };
        let turn = |v: [f64; 3]| cross(e, v).map(|x| -x);
        let e_e_w = cross(e, e_w);
        let (d_w, d_w_dot, d_a, d_g) = (turn(w), turn(w_dot), turn(a_g), turn(g));
        let mut by_angle = [0.0; 12];
        let mut by_rate = [0.0; 12];
        let mut by_acceleration = [0.0; 12];
        for k in 0..3 {
            by_angle[k] = d_w[k];
            by_angle[3 + k] = d_w_dot[k] + rate * e_e_w[k];
            by_angle[6 + k] = d_a[k];
            by_angle[9 + k] = d_g[k];
            by_rate[k] = e[k];
            by_rate[3 + k] = -e_w[k];
            by_acceleration[3 + k] = e[k];
        }
        self.rates = [by_angle, by_rate, by_acceleration];
        self.state = state;
    }

    /// `Σ_j g_j (c·∂m_j/∂x)` over the hub state x with the coefficients
    /// `c = (c_q, c_v, c_a)` of θ, θ̇, θ̈.
    fn along(&self, gradient: &[f64], c: [f64; 3]) -> f64 {
        (0..12)
            .map(|j| {
                gradient[j]
                    * (c[0] * self.rates[0][j] + c[1] * self.rates[1][j] + c[2] * self.rates[2][j])
            })
            .sum()
    }
}

/// Coefficients of a tangent: the derivatives by the displacements,
/// the rates and the accelerations enter scaled by these (generalized-α:
/// `(c_q, c_v, 1)`, statics `(1, 0, 0)`, the mass `(0, 0, 1)`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TangentCoefficients {
    /// Of ∂/∂q.
    pub displacement: f64,
    /// Of ∂/∂q̇.
    pub rate: f64,
    /// Of ∂/∂q̈.
    pub acceleration: f64,
}

impl TangentCoefficients {
    fn as_array(self) -> [f64; 3] {
        [self.displacement, self.rate, self.acceleration]
    }
}

impl<K: BeamElement> VariantSystem<K> {
    pub fn has_hub(&self) -> bool {
        self.hub.is_some()
    }

    pub fn hub_index(&self) -> Option<usize> {
        self.hub.as_ref().map(|h| h.index)
    }

    pub fn hub_axis(&self) -> Option<[f64; 3]> {
        self.hub.as_ref().map(Hub::axis)
    }

    pub fn sync_hub(&mut self, q: &[f64], q_dot: &[f64], q_ddot: &[f64]) {
        let Some(hub) = &mut self.hub else {
            return;
        };
        let i = hub.index;
        if hub.set_state([q[i], q_dot[i], q_ddot[i]]) {
            let joint = hub.joint;
            for input in &mut self.inputs {
                input.motion = joint;
            }
        }
    }

    pub fn joint_to_base(&self, q: &[f64], v: [f64; 3]) -> [f64; 3] {
        match &self.hub {
            Some(h) => h.to_base(q[h.index], v),
            None => v,
        }
    }

    pub fn hub_torque(&self, q: &[f64], q_dot: &[f64]) -> Option<f64> {
        self.hub.as_ref().map(|h| {
            let i = h.index;
            h.spec.torque(self.time, q[i], q_dot[i]) + h.input
        })
    }

    pub fn set_hub_input(&mut self, torque: f64) -> bool {
        match &mut self.hub {
            Some(hub) => {
                hub.input = torque;
                true
            }
            None => false,
        }
    }

    pub fn hub_input(&self) -> Option<f64> {
        self.hub.as_ref().map(|h| h.input)
    }

    /// Gathers an element's q, q̇, q̈ into the element scratch.
    fn gather_state(&mut self, e: usize, q: &[f64], q_dot: &[f64], q_ddot: &[f64]) {
        for (i, d) in self.mesh.dofs(e).iter().enumerate() {
            self.q_e[i] = d.map_or(0.0, |g| q[g]);
            self.hub_scratch.q_dot[i] = d.map_or(0.0, |g| q_dot[g]);
            self.hub_scratch.q_ddot[i] = d.map_or(0.0, |g| q_ddot[g]);
        }
    }

    pub fn add_hub_tangents(
        &mut self,
        (q, q_dot, q_ddot): (&[f64], &[f64], &[f64]),
        scratch: &mut [f64],
        [mass, rate, stiffness]: [&mut BandedMatrix; 3],
    ) {
        if self.hub.is_none() {
            return;
        }
        for (matrix, [displacement, rate, acceleration]) in [
            (mass, [0.0, 0.0, 1.0]),
            (rate, [0.0, 1.0, 0.0]),
            (stiffness, [1.0, 0.0, 0.0]),
        ] {
            scratch.fill(0.0);
            let c = TangentCoefficients {
                displacement,
                rate,
                acceleration,
            };
            self.add_hub(q, q_dot, q_ddot, scratch, Some((matrix, c)));
        }
    }

    pub fn add_hub(
        &mut self,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
        r: &mut [f64],
        mut tangent: Option<(&mut BandedMatrix, TangentCoefficients)>,
    ) {
        if self.hub.is_none() {
            return;
        }
        self.sync_hub(q, q_dot, q_ddot);
        let hub_index = self.hub.as_ref().map_or(0, |h| h.index);
        let e_axis = self.hub.as_ref().map_or([0.0; 3], Hub::axis);
        let n = K::NDOF;
        let flow = !self.fixed_length();
        let mut hub_row = 0.0;
        let mut hub_diagonal = 0.0;
        for e in 0..self.inputs.len() {
            let input = self.inputs[e];
            self.gather_state(e, q, q_dot, q_ddot);
            let (c, k, f) = (&mut self.a_e, &mut self.b_e, &mut self.f_e);
            c.fill(0.0);
            k.fill(0.0);
            f.fill(0.0);
            K::reference_motion(&input, c, k, f);
            if flow {
                K::flow(&input, c, k, f);
            }
            let s = &mut self.hub_scratch;
            s.clear(n);
            let (gradient, moment) = if without_flow(&input) {
                (
                    K::motion_gradient_fixed as Gradient,
                    K::joint_moment_fixed as Moment,
                )
            } else {
                (K::motion_gradient as Gradient, K::joint_moment as Moment)
            };
            gradient(&input, &self.q_e, &s.q_dot[..n], &mut s.gradient[..n * 12]);
            moment(
                &input,
                &self.q_e,
                &s.q_dot[..n],
                &s.q_ddot[..n],
                &mut s.h,
                &mut s.h_q[..3 * n],
                &mut s.h_q_dot[..3 * n],
                &mut s.h_q_ddot[..3 * n],
                &mut s.h_motion,
            );
            let contribution = add_coupling(
                &self.hub,
                e_axis,
                self.mesh.dofs(e),
                Local {
                    c,
                    k,
                    f,
                    q: &self.q_e,
                    q_dot: &s.q_dot[..n],
                    gradient: &s.gradient[..n * 12],
                    h: s.h,
                    h_q: &s.h_q[..3 * n],
                    h_q_dot: &s.h_q_dot[..3 * n],
                    h_q_ddot: &s.h_q_ddot[..3 * n],
                    h_motion: &s.h_motion,
                },
                r,
                &mut tangent,
            );
            hub_row += contribution.0;
            hub_diagonal += contribution.1;
        }
        for body in TipBody::BOTH {
            if !self.has_body(body) {
                continue;
            }
            let p = self.tip_inputs();
            let kernels = body.kernels::<K>();
            let dofs = body.dofs(&self.tip_point, &self.payload_point);
            let np = dofs.len();
            let s = &mut self.hub_scratch;
            s.clear(np);
            for (i, d) in dofs.iter().enumerate() {
                s.point_q[i] = d.map_or(0.0, |g| q[g]);
                s.q_dot[i] = d.map_or(0.0, |g| q_dot[g]);
                s.q_ddot[i] = d.map_or(0.0, |g| q_ddot[g]);
            }
            let (c, k, f) = (
                &mut self.a_e[..np * np],
                &mut self.b_e[..np * np],
                &mut self.f_e[..np],
            );
            c.fill(0.0);
            k.fill(0.0);
            f.fill(0.0);
            let (pq, pv, pa) = (&s.point_q[..np], &s.q_dot[..np], &s.q_ddot[..np]);
            (kernels.reference_motion)(&p, c, k, f);
            if flow {
                (kernels.flow)(&p, c, k, f);
            }
            (kernels.motion_gradient)(&p, pq, pv, &mut s.gradient[..np * 12]);
            (kernels.joint_moment)(
                &p,
                pq,
                pv,
                pa,
                &mut s.h,
                &mut s.h_q[..3 * np],
                &mut s.h_q_dot[..3 * np],
                &mut s.h_q_ddot[..3 * np],
                &mut s.h_motion,
            );
            let contribution = add_coupling(
                &self.hub,
                e_axis,
                dofs,
                Local {
                    c,
                    k,
                    f,
                    q: pq,
                    q_dot: pv,
                    gradient: &s.gradient[..np * 12],
                    h: s.h,
                    h_q: &s.h_q[..3 * np],
                    h_q_dot: &s.h_q_dot[..3 * np],
                    h_q_ddot: &s.h_q_ddot[..3 * np],
                    h_motion: &s.h_motion,
                },
                r,
                &mut tangent,
            );
            hub_row += contribution.0;
            hub_diagonal += contribution.1;
        }
        // The dead loads' moment about the joint origin, −e·Σ(p × F + M).
        for load in self.loads.iter() {
            let (p, force, moment) = self.loads.at(load, &self.geometry, &self.mesh, q);
            let m = cross(p, force);
            hub_row -= (0..3).map(|k| e_axis[k] * (m[k] + moment[k])).sum::<f64>();
            if let Some((matrix, c)) = tangent.as_mut() {
                let dofs = self.mesh.dofs(load.element);
                for (j, d) in dofs.iter().enumerate() {
                    if let (Some(g), Some(k)) = (d, self.loads.layout.components[j]) {
                        let mut dp = [0.0; 3];
                        dp[k] = load.n[j];
                        let dm = cross(dp, force);
                        let value: f64 = (0..3).map(|i| e_axis[i] * dm[i]).sum();
                        matrix.add(hub_index, *g, -c.displacement * value);
                    }
                }
            }
        }
        r[hub_index] += hub_row;
        if let Some((matrix, _)) = tangent.as_mut() {
            matrix.add(hub_index, hub_index, hub_diagonal);
        }
    }
}

impl<K: BeamElement> VariantSystem<K> {
    pub fn joint_torque(&mut self, q: &[f64], q_dot: &[f64], q_ddot: &[f64]) -> [f64; 3] {
        self.sync_hub(q, q_dot, q_ddot);
        let mut total = [0.0; 3];
        for e in 0..self.inputs.len() {
            self.element_joint_moment(e, q, q_dot, q_ddot, true);
            (0..3).for_each(|k| total[k] += self.hub_scratch.h[k]);
        }
        for body in TipBody::BOTH {
            if self
                .point_joint_moment(body, q, q_dot, q_ddot, true)
                .is_some()
            {
                (0..3).for_each(|k| total[k] += self.hub_scratch.h[k]);
            }
        }
        let loads = self.load_moment(q);
        std::array::from_fn(|k| total[k] - loads[k])
    }

    /// Element `e`'s joint moment and (unless `value_only`) its derivatives
    /// at `q, q̇, q̈` into the hub scratch (its q̇, q̈ gathered there, q in
    /// `q_e`).
    fn element_joint_moment(
        &mut self,
        e: usize,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
        value_only: bool,
    ) {
        let n = K::NDOF;
        let input = self.inputs[e];
        self.gather_state(e, q, q_dot, q_ddot);
        let s = &mut self.hub_scratch;
        if value_only {
            // The value kernel adds into `h` alone.
            s.h = [0.0; 3];
            let value = if without_flow(&input) {
                K::joint_moment_value_fixed
            } else {
                K::joint_moment_value
            };
            value(&input, &self.q_e, &s.q_dot[..n], &s.q_ddot[..n], &mut s.h);
            return;
        }
        s.clear(n);
        let moment = if without_flow(&input) {
            K::joint_moment_fixed as Moment
        } else {
            K::joint_moment as Moment
        };
        moment(
            &input,
            &self.q_e,
            &s.q_dot[..n],
            &s.q_ddot[..n],
            &mut s.h,
            &mut s.h_q[..3 * n],
            &mut s.h_q_dot[..3 * n],
            &mut s.h_q_ddot[..3 * n],
            &mut s.h_motion,
        );
    }

    /// A body's joint moment at the tip (and unless `value_only` its
    /// derivatives) into the hub scratch, its unknowns' q, q̇, q̈ gathered
    /// there; their count, `None` when the model has none.
    fn point_joint_moment(
        &mut self,
        body: TipBody,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
        value_only: bool,
    ) -> Option<usize> {
        if !self.has_body(body) {
            return None;
        }
        let p = self.tip_inputs();
        let kernels = body.kernels::<K>();
        let dofs = body.dofs(&self.tip_point, &self.payload_point);
        let np = dofs.len();
        let s = &mut self.hub_scratch;
        for (i, d) in dofs.iter().enumerate() {
            s.point_q[i] = d.map_or(0.0, |g| q[g]);
            s.q_dot[i] = d.map_or(0.0, |g| q_dot[g]);
            s.q_ddot[i] = d.map_or(0.0, |g| q_ddot[g]);
        }
        if value_only {
            // The value kernels add into `h` alone.
            s.h = [0.0; 3];
            (kernels.joint_moment_value)(
                &p,
                &s.point_q[..np],
                &s.q_dot[..np],
                &s.q_ddot[..np],
                &mut s.h,
            );
            return Some(np);
        }
        s.clear(np);
        (kernels.joint_moment)(
            &p,
            &s.point_q[..np],
            &s.q_dot[..np],
            &s.q_ddot[..np],
            &mut s.h,
            &mut s.h_q[..3 * np],
            &mut s.h_q_dot[..3 * np],
            &mut s.h_q_ddot[..3 * np],
            &mut s.h_motion,
        );
        Some(np)
    }

    pub fn momentum(&mut self, q: &[f64], q_dot: &[f64]) -> ([f64; 3], f64) {
        let zero_acceleration = vec![0.0; q.len()];
        self.sync_hub(q, q_dot, &zero_acceleration);
        let omega = self.inputs[0].motion.omega;
        let mut inertia = [[0.0; 3]; 3];
        let mut relative = [0.0; 3];
        let mut add = |s: &HubScratch, n: usize| {
            for k in 0..3 {
                for j in 0..3 {
                    inertia[k][j] += s.h_motion[k * 12 + 3 + j];
                }
                relative[k] += (0..n)
                    .map(|j| s.h_q_ddot[k * n + j] * s.q_dot[j])
                    .sum::<f64>();
            }
        };
        for e in 0..self.inputs.len() {
            self.element_joint_moment(e, q, q_dot, &zero_acceleration, false);
            add(&self.hub_scratch, K::NDOF);
        }
        for body in TipBody::BOTH {
            if let Some(np) = self.point_joint_moment(body, q, q_dot, &zero_acceleration, false) {
                add(&self.hub_scratch, np);
            }
        }
        let relative_energy = self.kinetic_energy(q, q_dot);
        let mut momentum = [0.0; 3];
        let mut energy = relative_energy;
        for k in 0..3 {
            let i_omega: f64 = (0..3).map(|j| inertia[k][j] * omega[j]).sum();
            momentum[k] = i_omega + relative[k];
            energy += omega[k] * relative[k] + 0.5 * omega[k] * i_omega;
        }
        if let Some(h) = &self.hub {
            let rate = q_dot[h.index];
            momentum[h.spec.axis] += h.spec.inertia * rate;
            energy += 0.5 * h.spec.inertia * rate * rate;
        }
        (momentum, energy)
    }

    /// The moment about the joint origin of the dead loads at `q`, joint
    /// components: `Σ(p × F + M)`.
    fn load_moment(&self, q: &[f64]) -> [f64; 3] {
        let mut total = [0.0; 3];
        for load in self.loads.iter() {
            let (p, force, moment) = self.loads.at(load, &self.geometry, &self.mesh, q);
            let m = cross(p, force);
            (0..3).for_each(|k| total[k] += m[k] + moment[k]);
        }
        total
    }
}

/// One element's (or point's) generated coupling terms.
struct Local<'a> {
    /// Reference-motion and flow terms at the joint motion: c (of q̇), k
    /// (of q), f.
    c: &'a [f64],
    k: &'a [f64],
    f: &'a [f64],
    q: &'a [f64],
    q_dot: &'a [f64],
    /// ∂r/∂m (n × 12).
    gradient: &'a [f64],
    h: [f64; 3],
    h_q: &'a [f64],
    h_q_dot: &'a [f64],
    h_q_ddot: &'a [f64],
    h_motion: &'a [f64; 36],
}

/// Adds one element's beam-row terms and hub column into `r` and the
/// matrix; returns its hub-row residual `e·H` and hub-diagonal tangent.
fn add_coupling(
    hub: &Option<Hub>,
    e_axis: [f64; 3],
    dofs: &[Option<usize>],
    local: Local<'_>,
    r: &mut [f64],
    tangent: &mut Option<(&mut BandedMatrix, TangentCoefficients)>,
) -> (f64, f64) {
    let hub = hub.as_ref().expect("a hub");
    let n = dofs.len();
    for (i, d) in dofs.iter().enumerate() {
        let Some(gi) = d else { continue };
        let mut value = -local.f[i];
        for j in 0..n {
            value += local.c[i * n + j] * local.q_dot[j] + local.k[i * n + j] * local.q[j];
        }
        r[*gi] += value;
    }
    let row: f64 = (0..3).map(|k| e_axis[k] * local.h[k]).sum();
    let Some((matrix, coefficients)) = tangent.as_mut() else {
        return (row, 0.0);
    };
    let c = coefficients.as_array();
    for (i, d) in dofs.iter().enumerate() {
        let Some(gi) = d else { continue };
        for (j, dj) in dofs.iter().enumerate() {
            if let Some(gj) = dj {
                let v = c[1] * local.c[i * n + j] + c[0] * local.k[i * n + j];
                if v != 0.0 {
                    matrix.add(*gi, *gj, v);
                }
            }
        }
        // The hub column: ∂r_i/∂m · ∂m/∂(θ, θ̇, θ̈).
        matrix.add(
            *gi,
            hub.index,
            hub.along(&local.gradient[i * 12..i * 12 + 12], c),
        );
        // The hub row: e·∂H/∂(q, q̇, q̈).
        let mut v = 0.0;
        for k in 0..3 {
            v += e_axis[k]
                * (c[0] * local.h_q[k * n + i]
                    + c[1] * local.h_q_dot[k * n + i]
                    + c[2] * local.h_q_ddot[k * n + i]);
        }
        matrix.add(hub.index, *gi, v);
    }
    let mut by_motion = [0.0; 12];
    for j in 0..12 {
        by_motion[j] = (0..3).map(|k| e_axis[k] * local.h_motion[k * 12 + j]).sum();
    }
    (row, hub.along(&by_motion, c))
}

/// Scratch of the hub's kernels, allocated once for the largest of an
/// element, the tip mass and the payload.
#[derive(Clone, Debug)]
pub(super) struct HubScratch {
    q_dot: Vec<f64>,
    q_ddot: Vec<f64>,
    point_q: Vec<f64>,
    gradient: Vec<f64>,
    h: [f64; 3],
    h_q: Vec<f64>,
    h_q_dot: Vec<f64>,
    h_q_ddot: Vec<f64>,
    h_motion: [f64; 36],
}

impl HubScratch {
    pub(super) fn new(n: usize) -> Self {
        HubScratch {
            q_dot: vec![0.0; n],
            q_ddot: vec![0.0; n],
            point_q: vec![0.0; n],
            gradient: vec![0.0; 12 * n],
            h: [0.0; 3],
            h_q: vec![0.0; 3 * n],
            h_q_dot: vec![0.0; 3 * n],
            h_q_ddot: vec![0.0; 3 * n],
            h_motion: [0.0; 36],
        }
    }

    /// Zeroes the outputs for `n` unknowns.
    fn clear(&mut self, n: usize) {
        self.gradient[..12 * n].fill(0.0);
        self.h = [0.0; 3];
        self.h_q[..3 * n].fill(0.0);
        self.h_q_dot[..3 * n].fill(0.0);
        self.h_q_ddot[..3 * n].fill(0.0);
        self.h_motion = [0.0; 36];
    }
}

/// The hub's checks on a scene's model, run by the runtime's tests on the
/// shipped scenes (which are read there).
#[cfg(feature = "checks")]
#[doc(hidden)]
pub mod checks {
    use super::*;
    use crate::model::ModelSpec;
    use flexbeam_generated::with_variant_at;

    /// A bent, moving, accelerating state, different in every unknown.
    fn state(n: usize, seed: f64, amplitude: f64) -> Vec<f64> {
        (0..n)
            .map(|i| amplitude * (seed + 0.43 * i as f64).sin())
            .collect()
    }

    /// Whether `a` and `b` agree to rounding, relative to `scale`.
    fn close(a: [f64; 3], b: [f64; 3], scale: f64) -> bool {
        (0..3).all(|k| (a[k] - b[k]).abs() <= 1e-12 * scale)
    }

    fn value_matches_the_full_path<K: BeamElement>(spec: &ModelSpec, t: f64) {
        let mut system = VariantSystem::<K>::new(spec).unwrap();
        system.set_time(t);
        let n = system.unknowns();
        let (q, q_dot, q_ddot) = (state(n, 0.3, 0.05), state(n, 1.1, 0.8), state(n, 2.9, 3.0));
        system.sync_hub(&q, &q_dot, &q_ddot);
        let mut full_total = [0.0; 3];
        let mut scale = 0.0f64;
        // Each value follows a full evaluation, whose outputs (the value
        // and every derivative) are left in the scratch.
        for e in 0..system.inputs.len() {
            system.element_joint_moment(e, &q, &q_dot, &q_ddot, false);
            let full = system.hub_scratch.h;
            system.element_joint_moment(e, &q, &q_dot, &q_ddot, true);
            let value = system.hub_scratch.h;
            scale = scale.max(full.iter().fold(0.0, |m, h| m.max(h.abs())));
            assert!(
                close(value, full, scale),
                "element {e}: {value:?} vs {full:?}"
            );
            (0..3).for_each(|k| full_total[k] += full[k]);
        }
        let mut points = 0;
        for body in TipBody::BOTH {
            let Some(_) = system.point_joint_moment(body, &q, &q_dot, &q_ddot, false) else {
                continue;
            };
            let full = system.hub_scratch.h;
            system.point_joint_moment(body, &q, &q_dot, &q_ddot, true);
            let value = system.hub_scratch.h;
            assert!(full.iter().any(|h| *h != 0.0));
            scale = scale.max(full.iter().fold(0.0, |m, h| m.max(h.abs())));
            assert!(close(value, full, scale), "{body:?}: {value:?} vs {full:?}");
            (0..3).for_each(|k| full_total[k] += full[k]);
            points += 1;
        }
        assert_eq!(points, 2, "the tip mass and the payload are there");
        let loads = system.load_moment(&q);
        let full_torque: [f64; 3] = std::array::from_fn(|k| full_total[k] - loads[k]);
        let torque = system.joint_torque(&q, &q_dot, &q_ddot);
        assert!(
            close(torque, full_torque, scale),
            "{torque:?} vs the full path's {full_torque:?}"
        );
    }

    /// The joint torque of the records, from the value-only kernels (which
    /// write the value alone), is the full kernels' value: per element, tip
    /// mass and payload, each evaluated right after a full evaluation left
    /// its derivatives in the scratch, and summed, for `spec` at time `t`.
    pub fn value_only_joint_moment_is_the_full_paths_value(spec: &ModelSpec, t: f64) {
        with_variant_at!(spec.fields, spec.element, spec.kinematics, spec.measures_order(), spec.order, K => value_matches_the_full_path::<K>(spec, t))
            .expect("the variant is built");
    }
}
