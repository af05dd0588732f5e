//! The exact time derivative of the residual at a fixed state, where time
//! enters it through the joint motion alone: `∂r/∂t = Σ_j ∂r/∂m_j · ṁ_j`
//! over the motion inputs `m = (ω, ω̇, a_G, g)`, with the generated
//! derivatives of the inertia residual by the motion inputs (the kernels a
//! hub's column uses) and the motion's exact rate
//! ([`crate::reference::JointMotion::rate_at`]).

use super::VariantSystem;
use super::point::TipBody;
use flexbeam_generated::{BeamElement, Motion};

/// The workspace of [`Beam::add_motion_rate`](super::Beam::add_motion_rate), allocated once.
#[derive(Clone, Debug)]
pub struct MotionRateScratch {
    q_dot: Vec<f64>,
    point_q: Vec<f64>,
    gradient: Vec<f64>,
}

impl MotionRateScratch {
    /// A workspace for elements of `element_unknowns` unknowns
    /// ([`Beam::element_unknowns`](super::Beam::element_unknowns)).
    pub fn new(element_unknowns: usize) -> Self {
        let n = element_unknowns.max(6);
        MotionRateScratch {
            q_dot: vec![0.0; n],
            point_q: vec![0.0; n],
            gradient: vec![0.0; 12 * n],
        }
    }
}

/// The motion inputs in the kernels' order `(ω, ω̇, a_G, g)`.
fn inputs(m: &Motion) -> [f64; 12] {
    let mut out = [0.0; 12];
    out[..3].copy_from_slice(&m.omega);
    out[3..6].copy_from_slice(&m.omega_dot);
    out[6..9].copy_from_slice(&m.a_g);
    out[9..].copy_from_slice(&m.g);
    out
}

impl<K: BeamElement> VariantSystem<K> {
    pub fn motion_rate(&self, t: f64) -> Option<Motion> {
        if !(self.fixed_length() && self.loads_constant() && self.hub.is_none()) {
            return None;
        }
        self.motion.rate_at(t)
    }

    pub fn add_motion_rate(
        &mut self,
        q: &[f64],
        q_dot: &[f64],
        rate: &Motion,
        out: &mut [f64],
        scratch: &mut MotionRateScratch,
    ) {
        let m_dot = inputs(rate);
        let n = K::NDOF;
        let add = |dofs: &[Option<usize>], gradient: &[f64], out: &mut [f64]| {
            for (i, d) in dofs.iter().enumerate() {
                if let Some(g) = d {
                    out[*g] += (0..12)
                        .map(|j| gradient[i * 12 + j] * m_dot[j])
                        .sum::<f64>();
                }
            }
        };
        for e in 0..self.inputs.len() {
            self.gather(e, q);
            for (i, d) in self.mesh.dofs(e).iter().enumerate() {
                scratch.q_dot[i] = d.map_or(0.0, |g| q_dot[g]);
            }
            let gradient = &mut scratch.gradient[..n * 12];
            gradient.fill(0.0);
            let kernel = if super::hub::without_flow(&self.inputs[e]) {
                K::motion_gradient_fixed as super::hub::Gradient
            } else {
                K::motion_gradient
            };
            kernel(&self.inputs[e], &self.q_e, &scratch.q_dot[..n], gradient);
            add(self.mesh.dofs(e), gradient, out);
        }
        for body in TipBody::BOTH {
            if !self.has_body(body) {
                continue;
            }
            let p = self.tip_inputs();
            let kernels = body.kernels::<K>();
            let dofs = body.dofs(&self.tip_point, &self.payload_point);
            let np = dofs.len();
            for (i, d) in dofs.iter().enumerate() {
                scratch.point_q[i] = d.map_or(0.0, |g| q[g]);
                scratch.q_dot[i] = d.map_or(0.0, |g| q_dot[g]);
            }
            let (pq, pv) = (&scratch.point_q[..np], &scratch.q_dot[..np]);
            let gradient = &mut scratch.gradient[..np * 12];
            gradient.fill(0.0);
            (kernels.motion_gradient)(&p, pq, pv, gradient);
            add(dofs, gradient, out);
        }
    }
}
