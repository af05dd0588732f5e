//! The exact tangents of the assembled residual at a state, and the mass
//! matrix with a hub's coupling factored: each written once for the
//! integrators and the initial accelerations that need them. Neither
//! allocates.

use super::State;
use super::banded::{BandedMatrix, FactorError};
use crate::system::{BeamSystem, LinearParts, TangentCoefficients};

/// `∂r/∂q̈` alone: what [`crate::system::Beam::add_hub`] adds to a mass.
const MASS_ONLY: TangentCoefficients = TangentCoefficients {
    displacement: 0.0,
    rate: 0.0,
    acceleration: 1.0,
};

/// The exact tangents `M = ∂r/∂q̈`, `C = ∂r/∂q̇` and `K = ∂r/∂q` at `state`,
/// with `parts` assembled at its time, into `m`, `c` and `k` (overwritten):
/// the linear parts, the nonlinear strain's tangent and a hub's
/// state-dependent coupling. `scratch` (one value per unknown) is
/// overwritten.
pub fn exact_tangents(
    system: &mut BeamSystem,
    parts: &LinearParts,
    state: &State,
    scratch: &mut [f64],
    [m, c, k]: [&mut BandedMatrix; 3],
) {
    m.copy_from(&parts.mass);
    c.copy_from(&parts.damping);
    c.add_scaled(1.0, &parts.gyroscopic);
    k.copy_from(&parts.stiffness);
    k.add_scaled(1.0, &parts.reference_stiffness);
    if system.nonlinear_strain() {
        scratch.fill(0.0);
        system.add_nonlinear(&state.q, scratch, Some((&mut *k, 1.0)));
    }
    system.add_hub_tangents((&state.q, &state.q_dot, &state.q_ddot), scratch, [m, c, k]);
}

/// `∂r/∂q̈` at `(q, q̇)` into `mass`, factored by LDLᵀ (it is symmetric
/// positive definite): the parts' mass and a hub's coupling, which depends
/// on the state. `zero` holds zeros and `scratch` is overwritten, one value
/// per unknown each.
///
/// # Errors
/// If the mass matrix is not positive definite.
pub fn factor_mass(
    system: &mut BeamSystem,
    parts: &LinearParts,
    (q, q_dot): (&[f64], &[f64]),
    zero: &[f64],
    scratch: &mut [f64],
    mass: &mut BandedMatrix,
) -> Result<(), FactorError> {
    mass.copy_from(&parts.mass);
    scratch.fill(0.0);
    system.add_hub(q, q_dot, zero, scratch, Some((&mut *mass, MASS_ONLY)));
    mass.factor_ldlt()
}
