//! The bodies at the tip: a point mass and a payload's rotary inertia, both
//! through the variant's point kernels ([`PointKernel`], `K::TipMass` and
//! `K::Payload`), so every loop over them is one path.

use flexbeam_generated::{BeamElement, PointInputs, PointKernel, PointMassEnergy};

/// A point kernel's joint moment and its derivatives
/// ([`PointKernel::joint_moment`]).
type JointMoment = fn(
    &PointInputs,
    &[f64],
    &[f64],
    &[f64],
    &mut [f64],
    &mut [f64],
    &mut [f64],
    &mut [f64],
    &mut [f64],
);

/// A point kernel's terms of a linear part: `c`, `k` and `f`
/// ([`PointKernel::reference_motion`], [`PointKernel::flow`]).
type LinearTerms = fn(&PointInputs, &mut [f64], &mut [f64], &mut [f64]);

/// A point kernel's joint moment alone
/// ([`PointKernel::joint_moment_value`]).
type JointMomentValue = fn(&PointInputs, &[f64], &[f64], &[f64], &mut [f64]);

/// The kernels of one body, as functions.
pub(super) struct PointKernels {
    pub(super) mass: fn(&PointInputs, &mut [f64]),
    pub(super) reference_motion: LinearTerms,
    pub(super) flow: LinearTerms,
    pub(super) kinetic_energy: fn(&PointInputs, &[f64], &[f64]) -> f64,
    pub(super) energy: fn(&PointInputs, &[f64], &[f64], &[f64]) -> PointMassEnergy,
    pub(super) joint_moment: JointMoment,
    pub(super) motion_gradient: fn(&PointInputs, &[f64], &[f64], &mut [f64]),
    pub(super) joint_moment_value: JointMomentValue,
}

impl PointKernels {
    /// The kernels of `P`.
    fn of<P: PointKernel>() -> Self {
        PointKernels {
            mass: P::mass_matrix,
            reference_motion: P::reference_motion,
            flow: P::flow,
            kinetic_energy: P::kinetic_energy,
            energy: P::energy,
            joint_moment: P::joint_moment,
            motion_gradient: P::motion_gradient,
            joint_moment_value: P::joint_moment_value,
        }
    }
}

/// One of the bodies at the tip.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum TipBody {
    /// The tip mass (`tip_mass`), on the node's displacement values.
    Mass,
    /// The payload's rotary inertia (`tip_rotary_inertia`), on the tip's
    /// slopes and twist.
    Payload,
}

impl TipBody {
    /// Both bodies, the tip mass first.
    pub(super) const BOTH: [TipBody; 2] = [TipBody::Mass, TipBody::Payload];

    /// The body's kernels in the variant `K`.
    pub(super) fn kernels<K: BeamElement>(self) -> PointKernels {
        match self {
            TipBody::Mass => PointKernels::of::<K::TipMass>(),
            TipBody::Payload => PointKernels::of::<K::Payload>(),
        }
    }

    /// The body's global unknowns, of the tip mass's and the payload's.
    pub(super) fn dofs<'a>(
        self,
        tip: &'a [Option<usize>],
        payload: &'a [Option<usize>],
    ) -> &'a [Option<usize>] {
        match self {
            TipBody::Mass => tip,
            TipBody::Payload => payload,
        }
    }
}
