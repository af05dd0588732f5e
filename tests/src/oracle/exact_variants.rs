//! The exact-kinematics reference model as runtime variants: types that
//! implement the generated contract [`BeamElement`], so that the runtime's
//! [`Simulation`](flexbeam::simulate::Simulation), stepper, statics and
//! modal analysis run the geometrically exact beam exactly as they run a
//! generated variant, and the model error of a generated variant is the
//! difference of two runs of the same code.
//!
//! Each kernel comes from an independent hand-written oracle, never from
//! the generated kernels:
//! - the strain parts from [`ExactElement`] (engineering strain, exact
//!   curvature, Gauss quadrature): `stiffness` is its tangent at q = 0 (the
//!   linear part), `strain_nonlinear` the residual and tangent beyond it;
//! - the inertia parts (mass, reference motion, flow, kinetic energy, the
//!   energy flow, point masses) from the quadrature oracle
//!   ([`QuadratureElement`], [`point_mass_inertia`]): the position
//!   `p = (x + u, v, w)` is exact in every model, so these are the same for
//!   the exact beam. The matrices of the terms that are affine in the state
//!   (reference motion, flow, point masses) are read off the oracle's exact
//!   tangents or, for the point mass, its differences at unit states.
//!
//! Only the per-unknown metadata (`DOFS`, `POINT_MASS_FIELDS`: which field
//! and derivative each unknown is, what the clamp holds) is taken from the
//! generated variant of the same interpolation: it describes the mesh, not
//! the mechanics.

use super::exact::{ExactElement, MAX_NDOF};
use super::quadrature::{QuadratureElement, point_mass_inertia};
use flexbeam_generated::{
    BeamElement, Dof, ElementInputs, ElementKind, EnergyFlow, Field, Fields, Flow, Kinematics,
    NoPoint, PointInputs, PointKernel, PointMassEnergy, StrainModel, XyCubicAxialSecondOrderO4,
    XyPlainSecondOrderO4, XzCubicAxialSecondOrderO4, XzPlainSecondOrderO4,
};
use std::sync::OnceLock;

/// The `ORDER` (and `KINEMATIC_ORDER`) of the exact variants: no truncation.
pub const EXACT_ORDER: u8 = u8::MAX;

/// Square scratch matrix of the largest element.
type Block = [f64; MAX_NDOF * MAX_NDOF];

/// The two oracles of one planar variant.
#[derive(Clone, Debug)]
pub struct ExactModel {
    fields: Fields,
    strain: ExactElement,
    inertia: QuadratureElement,
}

impl ExactModel {
    /// The model of `fields` and `element` with the default quadrature.
    pub fn new(fields: Fields, element: ElementKind) -> Self {
        ExactModel {
            fields,
            strain: ExactElement::new(fields, element),
            // The inertia does not depend on the strain order.
            inertia: QuadratureElement::new(fields, element, 2),
        }
    }

    /// The strain oracle.
    pub fn strain(&self) -> &ExactElement {
        &self.strain
    }

    fn ndof(&self) -> usize {
        self.strain.ndof()
    }

    /// `e` without length variation or sliding.
    fn fixed(e: &ElementInputs) -> ElementInputs {
        ElementInputs {
            flow: Flow::default(),
            ..*e
        }
    }

    /// Inertia tangents `(∂(−Q)/∂q, ∂(−Q)/∂q̇, M)` and the load `f = Q(0)`.
    fn inertia_parts(&self, e: &ElementInputs) -> (Block, Block, Block, [f64; MAX_NDOF]) {
        let n = self.ndof();
        let (mut k, mut c, mut m) = (
            [0.0; MAX_NDOF * MAX_NDOF],
            [0.0; MAX_NDOF * MAX_NDOF],
            [0.0; MAX_NDOF * MAX_NDOF],
        );
        self.inertia
            .add_inertia_tangents(e, &mut k[..n * n], &mut c[..n * n], &mut m[..n * n]);
        let zero = [0.0; MAX_NDOF];
        let mut r = [0.0; MAX_NDOF];
        self.inertia
            .add_inertia_residual(e, &zero[..n], &zero[..n], &zero[..n], &mut r[..n]);
        let mut f = [0.0; MAX_NDOF];
        for i in 0..n {
            f[i] = -r[i];
        }
        (k, c, m, f)
    }

    fn linear_stiffness(&self, e: &ElementInputs) -> Block {
        let n = self.ndof();
        let mut k = [0.0; MAX_NDOF * MAX_NDOF];
        self.strain.add_linear_stiffness(e, &mut k[..n * n]);
        k
    }

    /// Adds `M`.
    pub fn mass(&self, e: &ElementInputs, m: &mut [f64]) {
        let (_, _, mass, _) = self.inertia_parts(&Self::fixed(e));
        add(m, &mass[..m.len()]);
    }

    /// Adds the linear strain stiffness (the exact tangent at q = 0).
    pub fn stiffness(&self, e: &ElementInputs, k: &mut [f64]) {
        self.strain.add_linear_stiffness(e, k);
    }

    /// Adds `r_nl = ∂V/∂q − K q` and `∂r_nl/∂q = ∂²V/∂q² − K`.
    pub fn strain_nonlinear(&self, e: &ElementInputs, q: &[f64], r: &mut [f64], k: &mut [f64]) {
        let n = self.ndof();
        let lin = self.linear_stiffness(e);
        self.strain.add_strain_residual_and_tangent(e, q, r, k);
        for i in 0..n {
            for j in 0..n {
                r[i] -= lin[i * n + j] * q[j];
                k[i * n + j] -= lin[i * n + j];
            }
        }
    }

    /// Adds `r_nl = ∂V/∂q − K q`.
    pub fn strain_nonlinear_residual(&self, e: &ElementInputs, q: &[f64], r: &mut [f64]) {
        let n = self.ndof();
        let lin = self.linear_stiffness(e);
        self.strain.add_strain_residual(e, q, r);
        for i in 0..n {
            for j in 0..n {
                r[i] -= lin[i * n + j] * q[j];
            }
        }
    }

    /// Adds the fixed-length reference-motion terms `G`, `K_ref`, `f`.
    pub fn reference_motion(&self, e: &ElementInputs, g: &mut [f64], k: &mut [f64], f: &mut [f64]) {
        let (k0, c0, _, f0) = self.inertia_parts(&Self::fixed(e));
        add(g, &c0[..g.len()]);
        add(k, &k0[..k.len()]);
        add(f, &f0[..f.len()]);
    }

    /// Adds the flow terms: the inertia with the element's flow minus
    /// without it.
    pub fn flow(&self, e: &ElementInputs, c: &mut [f64], k: &mut [f64], f: &mut [f64]) {
        let (k0, c0, _, f0) = self.inertia_parts(&Self::fixed(e));
        let (k1, c1, _, f1) = self.inertia_parts(e);
        for i in 0..c.len() {
            c[i] += c1[i] - c0[i];
            k[i] += k1[i] - k0[i];
        }
        for i in 0..f.len() {
            f[i] += f1[i] - f0[i];
        }
    }

    /// The energy flowing into the element: the inertia parts from the
    /// quadrature oracle, the strain parts from the exact element.
    pub fn energy_flow(
        &self,
        e: &ElementInputs,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
    ) -> EnergyFlow {
        let (drive_inertia, kinetic_inflow) = self.inertia.inertia_energy_flow(e, q, q_dot, q_ddot);
        let (drive_strain, strain_inflow) = self.strain.strain_energy_flow(e, q);
        EnergyFlow {
            drive_inertia,
            drive_strain,
            kinetic_inflow,
            strain_inflow,
        }
    }

    /// Adds the whole residual.
    pub fn residual(
        &self,
        e: &ElementInputs,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
        r: &mut [f64],
    ) {
        self.strain.add_strain_residual(e, q, r);
        self.inertia.add_inertia_residual(e, q, q_dot, q_ddot, r);
    }

    /// Adds the tangents.
    pub fn tangents(
        &self,
        e: &ElementInputs,
        q: &[f64],
        d_q: &mut [f64],
        d_q_dot: &mut [f64],
        mass: &mut [f64],
    ) {
        self.strain.add_strain_tangent(e, q, d_q);
        self.inertia.add_inertia_tangents(e, d_q, d_q_dot, mass);
    }

    /// The point mass's inertia at `p` with the state `[u, s]`.
    fn point(&self, p: &PointInputs, q: [f64; 2], q_dot: [f64; 2], q_ddot: [f64; 2]) -> [f64; 2] {
        point_mass_inertia(self.fields, p, q, q_dot, q_ddot)
    }

    /// The matrices `(∂r/∂q, ∂r/∂q̇, ∂r/∂q̈)` and `r(0)` of the point mass
    /// (affine in the state: differences at unit states).
    fn point_parts(&self, p: &PointInputs) -> ([f64; 4], [f64; 4], [f64; 4], [f64; 2]) {
        let z = [0.0; 2];
        let r0 = self.point(p, z, z, z);
        let (mut k, mut c, mut m) = ([0.0; 4], [0.0; 4], [0.0; 4]);
        for j in 0..2 {
            let mut unit = [0.0; 2];
            unit[j] = 1.0;
            let (rk, rc, rm) = (
                self.point(p, unit, z, z),
                self.point(p, z, unit, z),
                self.point(p, z, z, unit),
            );
            for i in 0..2 {
                k[2 * i + j] = rk[i] - r0[i];
                c[2 * i + j] = rc[i] - r0[i];
                m[2 * i + j] = rm[i] - r0[i];
            }
        }
        (k, c, m, r0)
    }

    fn fixed_point(p: &PointInputs) -> PointInputs {
        PointInputs {
            x_dot: 0.0,
            x_ddot: 0.0,
            ..*p
        }
    }

    /// Adds the point mass's mass matrix.
    pub fn point_mass_matrix(&self, p: &PointInputs, m: &mut [f64]) {
        let (_, _, mass, _) = self.point_parts(&Self::fixed_point(p));
        add(m, &mass);
    }

    /// Adds the point mass's fixed-place reference-motion terms.
    pub fn point_mass_reference_motion(
        &self,
        p: &PointInputs,
        c: &mut [f64],
        k: &mut [f64],
        f: &mut [f64],
    ) {
        let (k0, c0, _, r0) = self.point_parts(&Self::fixed_point(p));
        add(c, &c0);
        add(k, &k0);
        add(f, &[-r0[0], -r0[1]]);
    }

    /// Adds the point mass's terms of a moving place.
    pub fn point_mass_flow(&self, p: &PointInputs, c: &mut [f64], k: &mut [f64], f: &mut [f64]) {
        let (k0, c0, _, r0) = self.point_parts(&Self::fixed_point(p));
        let (k1, c1, _, r1) = self.point_parts(p);
        for i in 0..4 {
            c[i] += c1[i] - c0[i];
            k[i] += k1[i] - k0[i];
        }
        for i in 0..2 {
            f[i] -= r1[i] - r0[i];
        }
    }

    /// `½ m |ṗ|²`, `ṗ = (ẋ + u̇, ṡ)`.
    pub fn point_mass_kinetic_energy(&self, p: &PointInputs, q_dot: &[f64]) -> f64 {
        let vx = p.x_dot + q_dot[0];
        0.5 * p.mass * (vx * vx + q_dot[1] * q_dot[1])
    }

    /// The point mass's kinetic energy and the drive power `m(a − g)·ẋ e_x`.
    pub fn point_mass_energy(
        &self,
        p: &PointInputs,
        q: &[f64],
        q_dot: &[f64],
        q_ddot: &[f64],
    ) -> PointMassEnergy {
        let r = self.point(
            p,
            [q[0], q[1]],
            [q_dot[0], q_dot[1]],
            [q_ddot[0], q_ddot[1]],
        );
        PointMassEnergy {
            kinetic: self.point_mass_kinetic_energy(p, q_dot),
            drive_inertia: r[0] * p.x_dot,
        }
    }
}

fn add(to: &mut [f64], from: &[f64]) {
    for (a, b) in to.iter_mut().zip(from) {
        *a += b;
    }
}

/// Declares an exact variant: a unit type whose kernels delegate to one
/// shared [`ExactModel`].
macro_rules! exact_variant {
    ($(#[$doc:meta])* $name:ident, $tip:ident, $fields:expr, $element:expr, $meta:ty) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct $name;

        impl $name {
            /// The shared oracles of this variant.
            pub fn model() -> &'static ExactModel {
                static MODEL: OnceLock<ExactModel> = OnceLock::new();
                MODEL.get_or_init(|| ExactModel::new($fields, $element))
            }
        }

        /// The tip mass of the exact variant: the quadrature oracle's
        /// inertia, the generated element's joint coupling.
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct $tip;

        impl PointKernel for $tip {
            const UNKNOWNS: &'static [(Field, u8)] =
                <<$meta as BeamElement>::TipMass as PointKernel>::UNKNOWNS;
            fn mass_matrix(p: &PointInputs, m: &mut [f64]) {
                $name::model().point_mass_matrix(p, m)
            }
            fn reference_motion(p: &PointInputs, c: &mut [f64], k: &mut [f64], f: &mut [f64]) {
                $name::model().point_mass_reference_motion(p, c, k, f)
            }
            fn flow(p: &PointInputs, c: &mut [f64], k: &mut [f64], f: &mut [f64]) {
                $name::model().point_mass_flow(p, c, k, f)
            }
            fn kinetic_energy(p: &PointInputs, _q: &[f64], q_dot: &[f64]) -> f64 {
                $name::model().point_mass_kinetic_energy(p, q_dot)
            }
            fn energy(p: &PointInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64]) -> PointMassEnergy {
                $name::model().point_mass_energy(p, q, q_dot, q_ddot)
            }
            fn joint_moment(p: &PointInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], h: &mut [f64], h_q: &mut [f64], h_q_dot: &mut [f64], h_q_ddot: &mut [f64], h_motion: &mut [f64]) {
                <<$meta as BeamElement>::TipMass as PointKernel>::joint_moment(p, q, q_dot, q_ddot, h, h_q, h_q_dot, h_q_ddot, h_motion)
            }
            fn motion_gradient(p: &PointInputs, q: &[f64], q_dot: &[f64], out: &mut [f64]) {
                <<$meta as BeamElement>::TipMass as PointKernel>::motion_gradient(p, q, q_dot, out)
            }
            fn joint_moment_value(p: &PointInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], h: &mut [f64]) {
                <<$meta as BeamElement>::TipMass as PointKernel>::joint_moment_value(p, q, q_dot, q_ddot, h)
            }
        }

        impl StrainModel for $name {
            // No generated family: the exact measures are the limit both
            // families approximate, small-strain the closer one; ORDER marks
            // the variant as exact.
            const KINEMATICS: Kinematics = Kinematics::SmallStrain;
            const ORDER: u8 = EXACT_ORDER;
            const KINEMATIC_ORDER: u8 = EXACT_ORDER;
            fn strain_nonlinear(e: &ElementInputs, q: &[f64], r: &mut [f64], k: &mut [f64]) {
                Self::model().strain_nonlinear(e, q, r, k)
            }
            fn strain_nonlinear_residual(e: &ElementInputs, q: &[f64], r: &mut [f64]) {
                Self::model().strain_nonlinear_residual(e, q, r)
            }
            fn strain_energy(e: &ElementInputs, q: &[f64]) -> f64 {
                Self::model().strain().strain_energy(e, q)
            }
            fn strain_energy_flow(e: &ElementInputs, q: &[f64], out: &mut [f64]) {
                let (drive, inflow) = Self::model().strain().strain_energy_flow(e, q);
                out[0] += drive;
                out[1] += inflow;
            }
        }

        impl BeamElement for $name {
            const NDOF: usize = <$meta as BeamElement>::NDOF;
            const DOFS: &'static [Dof] = <$meta as BeamElement>::DOFS;
            const FIELDS: Fields = $fields;
            const ELEMENT: ElementKind = $element;
            type Strain = Self;
            type TipMass = $tip;
            type Payload = NoPoint;

            // The interpolation is the generated element's.
            fn shape_functions(xi: f64, l: f64, n: &mut [f64], n_x: &mut [f64]) {
                <$meta as BeamElement>::shape_functions(xi, l, n, n_x)
            }
            fn mass(e: &ElementInputs, m: &mut [f64]) {
                Self::model().mass(e, m)
            }
            fn stiffness(e: &ElementInputs, k: &mut [f64]) {
                Self::model().stiffness(e, k)
            }
            fn reference_motion(e: &ElementInputs, g: &mut [f64], k: &mut [f64], f: &mut [f64]) {
                Self::model().reference_motion(e, g, k, f)
            }
            fn flow(e: &ElementInputs, c: &mut [f64], k: &mut [f64], f: &mut [f64]) {
                Self::model().flow(e, c, k, f)
            }
            fn kinetic_energy(e: &ElementInputs, q: &[f64], q_dot: &[f64]) -> f64 {
                Self::model().inertia.kinetic_energy(e, q, q_dot)
            }
            fn energy_flow(e: &ElementInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64]) -> EnergyFlow {
                Self::model().energy_flow(e, q, q_dot, q_ddot)
            }
            // The inertia is the generated elements' (the quadrature oracle
            // checks it): the joint coupling is theirs.
            fn joint_moment(e: &ElementInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], h: &mut [f64], h_q: &mut [f64], h_q_dot: &mut [f64], h_q_ddot: &mut [f64], h_motion: &mut [f64]) {
                <$meta as BeamElement>::joint_moment(e, q, q_dot, q_ddot, h, h_q, h_q_dot, h_q_ddot, h_motion)
            }
            fn motion_gradient(e: &ElementInputs, q: &[f64], q_dot: &[f64], out: &mut [f64]) {
                <$meta as BeamElement>::motion_gradient(e, q, q_dot, out)
            }
            fn joint_moment_value(e: &ElementInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], h: &mut [f64]) {
                <$meta as BeamElement>::joint_moment_value(e, q, q_dot, q_ddot, h)
            }
            fn joint_moment_fixed(e: &ElementInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], h: &mut [f64], h_q: &mut [f64], h_q_dot: &mut [f64], h_q_ddot: &mut [f64], h_motion: &mut [f64]) {
                <$meta as BeamElement>::joint_moment_fixed(e, q, q_dot, q_ddot, h, h_q, h_q_dot, h_q_ddot, h_motion)
            }
            fn joint_moment_value_fixed(e: &ElementInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], h: &mut [f64]) {
                <$meta as BeamElement>::joint_moment_value_fixed(e, q, q_dot, q_ddot, h)
            }
            fn motion_gradient_fixed(e: &ElementInputs, q: &[f64], q_dot: &[f64], out: &mut [f64]) {
                <$meta as BeamElement>::motion_gradient_fixed(e, q, q_dot, out)
            }
            fn residual(e: &ElementInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], r: &mut [f64]) {
                Self::model().residual(e, q, q_dot, q_ddot, r)
            }
            fn tangents(e: &ElementInputs, q: &[f64], d_q: &mut [f64], d_q_dot: &mut [f64], mass: &mut [f64]) {
                Self::model().tangents(e, q, d_q, d_q_dot, mass)
            }
            fn residual_and_tangents(
                e: &ElementInputs,
                q: &[f64],
                q_dot: &[f64],
                q_ddot: &[f64],
                r: &mut [f64],
                d_q: &mut [f64],
                d_q_dot: &mut [f64],
                mass: &mut [f64],
            ) {
                for out in [&mut *r, &mut *d_q, &mut *d_q_dot, &mut *mass] {
                    out.iter_mut().for_each(|x| *x = 0.0);
                }
                let model = Self::model();
                model.residual(e, q, q_dot, q_ddot, r);
                model.tangents(e, q, d_q, d_q_dot, mass);
            }
        }
    };
}

exact_variant!(
    /// Exact kinematics, x-y fields (u, v), cubic-axial element.
    ExactXyCubicAxial,
    ExactXyCubicAxialTipMass,
    Fields::Xy,
    ElementKind::CubicAxial,
    XyCubicAxialSecondOrderO4
);
exact_variant!(
    /// Exact kinematics, x-z fields (u, w), cubic-axial element.
    ExactXzCubicAxial,
    ExactXzCubicAxialTipMass,
    Fields::Xz,
    ElementKind::CubicAxial,
    XzCubicAxialSecondOrderO4
);
exact_variant!(
    /// Exact kinematics, x-y fields (u, v), plain element (linear u).
    ExactXyPlain,
    ExactXyPlainTipMass,
    Fields::Xy,
    ElementKind::Plain,
    XyPlainSecondOrderO4
);
exact_variant!(
    /// Exact kinematics, x-z fields (u, w), plain element (linear u).
    ExactXzPlain,
    ExactXzPlainTipMass,
    Fields::Xz,
    ElementKind::Plain,
    XzPlainSecondOrderO4
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::support::{Rng, max_abs, max_diff, random_inputs};
    use flexbeam_generated::add_linear_residual;

    fn state(rng: &mut Rng, n: usize, scale: f64) -> [Vec<f64>; 3] {
        [rng.vec(n, scale), rng.vec(n, 1.0), rng.vec(n, 2.0)]
    }

    /// Source: the contract of `flexbeam_kernel::interface`:
    /// `r = M q̈ + (G + C_flow) q̇ + (K + K_ref + K_flow) q + r_nl(q) − f − f_flow`,
    /// `residual_and_tangents` = `residual` and `tangents`, and the tangents
    /// the derivatives of the residual (central differences).
    fn check_contract<K: BeamElement>() {
        let mut rng = Rng(0xe8ac_7000_0000_0001);
        let n = K::NDOF;
        for _ in 0..5 {
            let e = random_inputs(&mut rng);
            let [q, qd, qdd] = state(&mut rng, n, 0.3);
            let mut r = vec![0.0; n];
            K::residual(&e, &q, &qd, &qdd, &mut r);
            let (mut m, mut c, mut k, mut f) = (
                vec![0.0; n * n],
                vec![0.0; n * n],
                vec![0.0; n * n],
                vec![0.0; n],
            );
            K::mass(&e, &mut m);
            K::stiffness(&e, &mut k);
            K::reference_motion(&e, &mut c, &mut k, &mut f);
            K::flow(&e, &mut c, &mut k, &mut f);
            let mut parts = vec![0.0; n];
            K::Strain::strain_nonlinear_residual(&e, &q, &mut parts);
            add_linear_residual(n, &m, &c, &k, &f, &q, &qd, &qdd, &mut parts);
            assert!(max_diff(&r, &parts) <= 1e-12 * max_abs(&r), "decomposition");

            let (mut dq, mut dqd, mut mm) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
            K::tangents(&e, &q, &mut dq, &mut dqd, &mut mm);
            let (mut r2, mut dq2, mut dqd2, mut mm2) = (
                vec![1.0; n],
                vec![1.0; n * n],
                vec![1.0; n * n],
                vec![1.0; n * n],
            );
            K::residual_and_tangents(&e, &q, &qd, &qdd, &mut r2, &mut dq2, &mut dqd2, &mut mm2);
            assert_eq!(r, r2);
            assert_eq!(dq, dq2);
            assert_eq!(dqd, dqd2);
            assert_eq!(mm, mm2);
            assert!(max_diff(&mm, &m) <= 1e-14 * max_abs(&m));

            let h = 1e-6;
            for (which, t) in [(0, &dq), (1, &dqd), (2, &mm)] {
                for j in 0..n {
                    let mut plus = [q.clone(), qd.clone(), qdd.clone()];
                    let mut minus = plus.clone();
                    plus[which][j] += h;
                    minus[which][j] -= h;
                    let (mut rp, mut rm) = (vec![0.0; n], vec![0.0; n]);
                    K::residual(&e, &plus[0], &plus[1], &plus[2], &mut rp);
                    K::residual(&e, &minus[0], &minus[1], &minus[2], &mut rm);
                    for i in 0..n {
                        let fd = (rp[i] - rm[i]) / (2.0 * h);
                        assert!(
                            (fd - t[i * n + j]).abs() <= 1e-6 * max_abs(t),
                            "tangent {which} [{i}][{j}]: {fd} vs {}",
                            t[i * n + j]
                        );
                    }
                }
            }
        }
    }

    /// A kernel with three outputs (a matrix, a matrix, a vector), run as
    /// the exact variant (`true`) or the generated one.
    type Kernel<'a> = &'a dyn Fn(&mut [f64], &mut [f64], &mut [f64], bool);

    /// Source: the inertia of every model is that of the exact position
    /// `p = (x + u, v, w)`: the exact variant's mass, reference-motion and
    /// flow terms, kinetic energy, inertia power and kinetic inflow, and its
    /// point-mass kernels equal the generated variant's (which the generator
    /// derived separately); its linear stiffness equals theirs (the bar and
    /// Euler-Bernoulli matrices).
    fn check_inertia_against<K: BeamElement, G: BeamElement>() {
        let mut rng = Rng(0xe8ac_7000_0000_0002);
        let n = K::NDOF;
        assert_eq!(n, G::NDOF);
        for _ in 0..5 {
            let e = random_inputs(&mut rng);
            let [q, qd, qdd] = state(&mut rng, n, 0.3);
            let pair = |kernel: Kernel| {
                let mut a = [vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n]];
                let mut b = a.clone();
                let [a0, a1, a2] = &mut a;
                kernel(a0, a1, a2, true);
                let [b0, b1, b2] = &mut b;
                kernel(b0, b1, b2, false);
                for k in 0..3 {
                    assert!(
                        max_diff(&a[k], &b[k]) <= 1e-12 * (1.0 + max_abs(&b[k])),
                        "part {k}"
                    );
                }
            };
            pair(&|c, k, f, exact| {
                if exact {
                    K::reference_motion(&e, c, k, f)
                } else {
                    G::reference_motion(&e, c, k, f)
                }
            });
            pair(&|c, k, f, exact| {
                if exact {
                    K::flow(&e, c, k, f)
                } else {
                    G::flow(&e, c, k, f)
                }
            });
            pair(&|m, k, _, exact| {
                if exact {
                    K::mass(&e, m);
                    K::stiffness(&e, k)
                } else {
                    G::mass(&e, m);
                    G::stiffness(&e, k)
                }
            });
            let (tk, tg) = (
                K::kinetic_energy(&e, &q, &qd),
                G::kinetic_energy(&e, &q, &qd),
            );
            assert!((tk - tg).abs() <= 1e-12 * tg.abs());
            let (fk, fg) = (
                K::energy_flow(&e, &q, &qd, &qdd),
                G::energy_flow(&e, &q, &qd, &qdd),
            );
            assert!(
                (fk.drive_inertia - fg.drive_inertia).abs()
                    <= 1e-12 * (1.0 + fg.drive_inertia.abs())
            );
            assert!(
                (fk.kinetic_inflow - fg.kinetic_inflow).abs()
                    <= 1e-12 * (1.0 + fg.kinetic_inflow.abs())
            );

            let p = PointInputs {
                mass: rng.uniform(0.5, 2.0),
                x: rng.uniform(0.0, 4.0),
                x_dot: rng.uniform(-1.0, 1.0),
                x_ddot: rng.uniform(-1.0, 1.0),
                motion: e.motion,
                rotary_inertia: [0.0; 3],
            };
            let (mut a, mut b) = ([[0.0; 4]; 3], [[0.0; 4]; 3]);
            let (mut fa, mut fb) = ([0.0; 2], [0.0; 2]);
            K::TipMass::mass_matrix(&p, &mut a[0]);
            G::TipMass::mass_matrix(&p, &mut b[0]);
            {
                let [_, a1, a2] = &mut a;
                K::TipMass::reference_motion(&p, a1, a2, &mut fa);
                K::TipMass::flow(&p, a1, a2, &mut fa);
                let [_, b1, b2] = &mut b;
                G::TipMass::reference_motion(&p, b1, b2, &mut fb);
                G::TipMass::flow(&p, b1, b2, &mut fb);
            }
            for k in 0..3 {
                assert!(
                    max_diff(&a[k], &b[k]) <= 1e-12 * (1.0 + max_abs(&b[k])),
                    "point mass part {k}"
                );
            }
            assert!(max_diff(&fa, &fb) <= 1e-12 * (1.0 + max_abs(&fb)));
            let (pq, pqd, pqdd) = (&q[..2], &qd[..2], &qdd[..2]);
            let (ek, eg) = (
                K::TipMass::energy(&p, pq, pqd, pqdd),
                G::TipMass::energy(&p, pq, pqd, pqdd),
            );
            assert!((ek.kinetic - eg.kinetic).abs() <= 1e-12 * (1.0 + eg.kinetic.abs()));
            assert!(
                (ek.drive_inertia - eg.drive_inertia).abs()
                    <= 1e-12 * (1.0 + eg.drive_inertia.abs())
            );
            assert!(
                (K::TipMass::kinetic_energy(&p, pq, pqd) - ek.kinetic).abs() <= 1e-15 * ek.kinetic
            );
        }
    }

    #[test]
    fn exact_variants_keep_the_element_contract() {
        check_contract::<ExactXyCubicAxial>();
        check_contract::<ExactXzCubicAxial>();
        check_contract::<ExactXyPlain>();
        check_contract::<ExactXzPlain>();
    }

    #[test]
    fn exact_variants_share_the_inertia_of_every_model() {
        check_inertia_against::<ExactXyCubicAxial, XyCubicAxialSecondOrderO4>();
        check_inertia_against::<ExactXzCubicAxial, XzCubicAxialSecondOrderO4>();
        check_inertia_against::<ExactXyPlain, XyPlainSecondOrderO4>();
        check_inertia_against::<ExactXzPlain, XzPlainSecondOrderO4>();
    }
}
