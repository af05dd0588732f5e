//! What the records read of a system: the tip's displacement, rotation
//! and twist, the forces at the root, the energies and their balance, the
//! deformed axis.

use super::point::TipBody;
use super::{RootForces, VariantSystem, at_point};
use crate::system::EnergyBalance;
use flexbeam_generated::{BeamElement, Field, StrainModel};

impl<K: BeamElement> VariantSystem<K> {
    pub fn strain_energy(&mut self, q: &[f64]) -> f64 {
        let mut v = 0.0;
        for e in 0..self.inputs.len() {
            self.gather(e, q);
            v += self.strain.energy(&self.inputs[e], &self.q_e);
        }
        v
    }

    pub fn root_forces(&mut self, q: &[f64], q_dot: &[f64], q_ddot: &[f64]) -> RootForces {
        self.gather_rates(0, q_dot, q_ddot);
        self.gather(0, q);
        self.r_e.fill(0.0);
        let mut input = self.inputs[0];
        if self.fixed_length() {
            input.flow = Default::default();
        }
        K::residual(&input, &self.q_e, &self.qd_e, &self.qdd_e, &mut self.r_e);
        if self.strain.enabled().is_some() {
            // The whole energy's nonlinear residual out, the kept parts' in.
            let whole = &mut self.f_e;
            whole.fill(0.0);
            K::Strain::strain_nonlinear_residual(&input, &self.q_e, whole);
            self.strain
                .nonlinear_residual(&input, &self.q_e, &mut self.r_e);
            self.r_e.iter_mut().zip(&*whole).for_each(|(r, w)| *r -= w);
        }
        // Point loads on the first element act on its clamped unknowns too:
        // the internal forces at the root balance them as well.
        self.loads.remove_at_root::<K>(&self.q_e, &mut self.r_e);
        let u = self
            .mesh
            .local_unknown(Field::U, 0)
            .expect("every variant has u");
        let slope = self.bending_slope();
        // The clamp's reaction on a field's root unknown, negated; 0 for a
        // field the variant does not have.
        let row = |f: Field, d: u8| self.mesh.local_unknown(f, d).map_or(0.0, |i| -self.r_e[i]);
        RootForces {
            axial: -self.r_e[u],
            bending: -self.r_e[slope],
            // The rotation about y is −w': its moment is minus w's.
            moment: [row(Field::Phi, 0), -row(Field::W, 1), row(Field::V, 1)],
        }
    }

    /// Index within an element of the slope of [`Beam::bending_field`], the
    /// unknown whose residual at the root is the bending moment.
    pub(super) fn bending_slope(&self) -> usize {
        self.mesh
            .local_unknown(self.bending_field(), 1)
            .expect("a lateral field has a slope unknown")
    }

    pub fn tip_displacement(&self, q: &[f64]) -> [f64; 3] {
        let mut out = [0.0; 3];
        for d in K::DOFS.iter().filter(|d| d.derivative == 0) {
            if let (Some(c), Some(g)) = (d.field.component(), self.mesh.tip_unknown(d.field, 0)) {
                out[c] = q[g];
            }
        }
        out
    }

    pub fn deformed_axis(&self, q: &[f64]) -> Vec<[f64; 3]> {
        let per_node = K::DOFS.len();
        let mut nodes: Vec<[f64; 3]> = self.geometry.iter().map(|g| [g.x_a, 0.0, 0.0]).collect();
        if let Some(g) = self.geometry.last() {
            nodes.push([g.x_a + g.l, 0.0, 0.0]);
        }
        let mut done = vec![[false; 3]; nodes.len()];
        for e in 0..self.geometry.len() {
            for (i, d) in self.mesh.dofs(e).iter().enumerate() {
                let dof = K::DOFS[i % per_node];
                let node = e + i / per_node;
                if let (0, Some(c)) = (dof.derivative, dof.field.component())
                    && !done[node][c]
                {
                    nodes[node][c] += d.map_or(0.0, |g| q[g]);
                    done[node][c] = true;
                }
            }
        }
        nodes
    }

    pub fn tip_twist(&self, q: &[f64]) -> f64 {
        self.mesh.tip_unknown(Field::Phi, 0).map_or(0.0, |g| q[g])
    }

    pub fn tip_rotation(&mut self, q: &[f64]) -> [f64; 3] {
        let e = self.geometry.len() - 1;
        // The element scratch holds the shape functions and their slopes.
        K::shape_functions(1.0, self.geometry[e].l, &mut self.r_e, &mut self.f_e);
        let (shape, shape_x) = (&self.r_e, &self.f_e);
        if K::FIELDS.is_spatial() {
            // r' = (1 + u', v', w') and the twist at the tip.
            let (mut r1, mut phi) = ([1.0, 0.0, 0.0], 0.0);
            for (j, d) in self.mesh.dofs(e).iter().enumerate() {
                let value = d.map_or(0.0, |g| q[g]);
                match self.loads.layout.components[j] {
                    Some(c) => r1[c] += shape_x[j] * value,
                    None => phi += shape[j] * value,
                }
            }
            return if K::NONLINEAR {
                crate::reference::section_rotation_vector(r1, phi)
            } else {
                [phi, -r1[2], r1[1]]
            };
        }
        let (mut a, mut b) = (1.0, 0.0);
        for (j, d) in self.mesh.dofs(e).iter().enumerate() {
            let value = d.map_or(0.0, |g| q[g]);
            if self.loads.layout.axial[j] {
                a += shape_x[j] * value;
            } else if self.loads.layout.lateral[j] {
                b += shape_x[j] * value;
            }
        }
        let mut out = [0.0; 3];
        // A linear model's rotation is its lateral slope.
        let angle = if K::NONLINEAR { b.atan2(a) } else { b };
        out[self.loads.layout.normal] = self.loads.layout.sign * angle;
        out
    }

    pub fn total_length(&self) -> f64 {
        self.geometry.last().map_or(0.0, |g| g.x_a + g.l)
    }

    pub fn energy_balance(
        &mut self,
        t: f64,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
    ) -> EnergyBalance {
        self.set_time(t);
        let mut sum = EnergyBalance::default();
        for e in 0..self.inputs.len() {
            self.gather(e, q);
            self.gather_rates(e, q_dot, q_ddot);
            let input = &self.inputs[e];
            sum.kinetic += K::kinetic_energy(input, &self.q_e, &self.qd_e);
            sum.strain += self.strain.energy(input, &self.q_e);
            let mut flow = K::energy_flow(input, &self.q_e, &self.qd_e, &self.qdd_e);
            if let Some(enabled) = self.strain.enabled() {
                let mut strain = [0.0; 2];
                K::Strain::strain_energy_flow_coupled(input, &self.q_e, enabled, &mut strain);
                (flow.drive_strain, flow.strain_inflow) = (strain[0], strain[1]);
            }
            sum.drive_inertia += flow.drive_inertia;
            sum.drive_strain += flow.drive_strain;
            sum.kinetic_inflow += flow.kinetic_inflow;
            sum.strain_inflow += flow.strain_inflow;
        }
        // The payload's rotation reads the tip's nodal slopes, which the
        // sliding does not move: no drive power on it.
        for body in TipBody::BOTH.into_iter().filter(|&b| self.has_body(b)) {
            let dofs = body.dofs(&self.tip_point, &self.payload_point);
            let (tq, tqd, tqdd) = (
                at_point(dofs, q),
                at_point(dofs, q_dot),
                at_point(dofs, q_ddot),
            );
            let energy = (body.kernels::<K>().energy)(
                &self.tip_inputs(),
                tq.as_slice(),
                tqd.as_slice(),
                tqdd.as_slice(),
            );
            sum.kinetic += energy.kinetic;
            if body == TipBody::Mass {
                sum.drive_inertia += energy.drive_inertia;
            }
        }
        sum
    }

    pub fn kinetic_energy(&mut self, q: &[f64], q_dot: &[f64]) -> f64 {
        self.kinetic_energy_of(q, q_dot, true)
    }

    /// [`Beam::kinetic_energy`], from the element masses where
    /// `mass_form` and the element's flow inputs are zero, from the general
    /// kernel everywhere otherwise.
    ///
    /// The general kernel's `ṗ` is the velocity relative to the joint frame
    /// (FORMULATION.md section 4, `p = (x + u, v, w)` in joint components):
    /// the joint's rotation and acceleration do not enter it, only the
    /// flow inputs (`V`, `l̇`, `ẋ_a`) do, through the transport velocity
    /// `w = ṗ − N q̇` (docs/telescopic.md section 4). With them zero, `w = 0`
    /// and `ṗ = N q̇`, so the energy is `½ q̇ᵀ M q̇` exactly, on a rotating
    /// joint too (and for a spatial element its rotary part, kept to degree
    /// 2, is `½ q̇ᵀ M_θ q̇` with the rotary part `M_θ` of the same mass).
    pub(super) fn kinetic_energy_of(&mut self, q: &[f64], q_dot: &[f64], mass_form: bool) -> f64 {
        let n = K::NDOF;
        let mut kinetic = 0.0;
        for e in 0..self.inputs.len() {
            for (i, d) in self.mesh.dofs(e).iter().enumerate() {
                self.qd_e[i] = d.map_or(0.0, |g| q_dot[g]);
            }
            let input = &self.inputs[e];
            let flow = &input.flow;
            if mass_form && flow.v == 0.0 && flow.l_dot == 0.0 && flow.x_a_dot == 0.0 {
                self.a_e.fill(0.0);
                K::mass(input, &mut self.a_e);
                let qd = &self.qd_e;
                let form: f64 = self
                    .a_e
                    .chunks_exact(n)
                    .zip(qd)
                    .map(|(row, &qi)| qi * row.iter().zip(qd).map(|(m, &qj)| m * qj).sum::<f64>())
                    .sum();
                kinetic += 0.5 * form;
            } else {
                self.gather(e, q);
                kinetic += K::kinetic_energy(&self.inputs[e], &self.q_e, &self.qd_e);
            }
        }
        for body in TipBody::BOTH.into_iter().filter(|&b| self.has_body(b)) {
            let dofs = body.dofs(&self.tip_point, &self.payload_point);
            let (tq, tqd) = (at_point(dofs, q), at_point(dofs, q_dot));
            kinetic += (body.kernels::<K>().kinetic_energy)(
                &self.tip_inputs(),
                tq.as_slice(),
                tqd.as_slice(),
            );
        }
        kinetic
    }
}
