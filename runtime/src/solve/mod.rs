//! Solvers of the assembled beam: banded factorizations, one Newton solver,
//! the time integrators, static equilibrium, and the [`Stepper`] that
//! composes them into a run.
//!
//! - [`banded`]: banded LU and LDLᵀ, cost linear in the number of elements;
//! - [`newton`]: Newton iterations on the exact generated tangents, shared by
//!   the implicit steps and the static equilibrium;
//! - [`integrator`]: the [`Integrator`] trait every time integrator
//!   implements, and the registry that makes the one a model names;
//! - [`generalized_alpha`], [`dormand_prince`], [`radau`],
//!   [`energy_conserving`], [`rosenbrock`]: one integrator each
//!   ([`complex_banded`]: the complex stage matrix of Radau IIA);
//! - [`tangents`]: the exact tangents at a state and the factored mass
//!   with a hub's coupling, shared by the integrators and the initial
//!   accelerations;
//! - [`statics`]: consistent initial accelerations and static equilibrium
//!   with load stepping;
//! - [`stepper`]: step-size control, uniform fixed steps, dense output,
//!   stop times and counters: the one place a run advances in time.
//!
//! Workspaces are allocated once per run; a step allocates nothing. This
//! module knows the equations' shape (`M q̈ + C q̇ + K q + r_nl(q) = f`), not
//! the mechanics: residuals and tangents come from [`crate::system`].

pub use flexbeam_system::solve::banded;
pub mod complex_banded;
pub mod dormand_prince;
pub mod energy_conserving;
pub mod generalized_alpha;
pub mod integrator;
pub mod newton;
pub mod radau;
pub mod rosenbrock;
pub mod statics;
pub mod stepper;
pub mod tangents;

pub use banded::{BandedMatrix, FactorError};
pub use dormand_prince::DormandPrince;
pub use energy_conserving::EnergyConserving;
pub use generalized_alpha::{AlphaCoefficients, GeneralizedAlpha};
pub use integrator::{Attempt, Integrator, integrator_for};
pub use newton::{Newton, NewtonProblem, NewtonSettings, weighted_norm};
pub use radau::{Radau5, RadauTolerances};
pub use rosenbrock::Rodas4;
pub use statics::{initial_acceleration, static_equilibrium, steady_state};
pub use stepper::{InputError, MAX_SUBSTEPS, Step, StepFailure, Stepper, SubstepFailure};

/// Why a step (or a static solve) failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// Newton did not converge.
    #[error(
        "Newton did not converge in {iterations} iterations (last scaled correction {correction:.3e}){}",
        stall_hint(*recent)
    )]
    NoConvergence {
        /// Iterations done.
        iterations: usize,
        /// Last weighted correction norm (converged when ≤ 1).
        correction: f64,
        /// The largest weighted correction of the last
        /// [`STALL_ITERATIONS`] iterations: small when the corrections
        /// stall near the tolerance, large when Newton wanders.
        recent: f64,
    },
    /// The iteration matrix could not be factored.
    #[error("the iteration matrix is singular ({0})")]
    Singular(#[from] FactorError),
    /// The state stopped being finite.
    #[error("the state is not finite")]
    NonFinite,
}

/// The state of the beam: unknowns, their rates and accelerations, and the
/// generalized-α acceleration-like variable.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Time, s.
    pub t: f64,
    /// Unknowns q.
    pub q: Vec<f64>,
    /// Rates q̇.
    pub q_dot: Vec<f64>,
    /// Accelerations q̈.
    pub q_ddot: Vec<f64>,
    /// Generalized-α acceleration-like variable a.
    pub a: Vec<f64>,
}

impl State {
    /// Rest at time `t` with `n` unknowns.
    pub fn rest(n: usize, t: f64) -> Self {
        State {
            t,
            q: vec![0.0; n],
            q_dot: vec![0.0; n],
            q_ddot: vec![0.0; n],
            a: vec![0.0; n],
        }
    }

    /// Whether every number is finite.
    pub fn is_finite(&self) -> bool {
        self.q
            .iter()
            .chain(&self.q_dot)
            .chain(&self.q_ddot)
            .all(|x| x.is_finite())
    }

    /// The state at `t` within the step `a → b`, into `out`: cubic Hermite
    /// interpolation of q from q and q̇ at both ends (its derivative for q̇),
    /// linear for q̈ and a.
    pub fn interpolate(a: &State, b: &State, t: f64, out: &mut State) {
        let h = b.t - a.t;
        let x = (t - a.t) / h;
        let (x2, x3) = (x * x, x * x * x);
        let (h00, h10, h01, h11) = (
            2.0 * x3 - 3.0 * x2 + 1.0,
            x3 - 2.0 * x2 + x,
            -2.0 * x3 + 3.0 * x2,
            x3 - x2,
        );
        let (d00, d10, d01, d11) = (
            6.0 * x2 - 6.0 * x,
            3.0 * x2 - 4.0 * x + 1.0,
            -6.0 * x2 + 6.0 * x,
            3.0 * x2 - 2.0 * x,
        );
        out.t = t;
        for i in 0..a.q.len() {
            out.q[i] = h00 * a.q[i] + h10 * h * a.q_dot[i] + h01 * b.q[i] + h11 * h * b.q_dot[i];
            out.q_dot[i] = (d00 * a.q[i] + d01 * b.q[i]) / h + d10 * a.q_dot[i] + d11 * b.q_dot[i];
            out.q_ddot[i] = (1.0 - x) * a.q_ddot[i] + x * b.q_ddot[i];
            out.a[i] = (1.0 - x) * a.a[i] + x * b.a[i];
        }
    }
}

/// How many of the last iterations must stay near the tolerance for a
/// failure to count as a stall.
pub const STALL_ITERATIONS: usize = 5;

/// What to try when Newton's corrections stall a little above the
/// tolerance: the residual's round-off (generated polynomials of a stiff
/// section sum large terms) sets a floor on the corrections that a very
/// tight tolerance cannot pass. `recent` is the largest scaled correction of
/// the last [`STALL_ITERATIONS`] iterations: a Newton that wanders (no
/// equilibrium near, or a load step too large) gets no such hint.
fn stall_hint(recent: f64) -> &'static str {
    if recent.is_finite() && recent < 100.0 {
        "; the corrections stall near the tolerance, as the residual's round-off does for stiff \
         sections: a looser `solver.newton_tolerance` (e.g. 1e-8) accepts the equilibrium"
    } else {
        ""
    }
}

/// Counters of a run, readable at any time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Counters {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (error too large or Newton failure, retried smaller).
    pub rejected_steps: u64,
    /// Newton iterations (solves with the iteration matrix).
    pub newton_iterations: u64,
    /// Factorizations of a matrix.
    pub factorizations: u64,
    /// Evaluations of the right-hand side (explicit method).
    pub function_evaluations: u64,
    /// Fixed steps whose Newton failed whole and that were retried and
    /// completed in substeps (2, 4, …; each counted once in `steps`).
    pub retried_steps: u64,
    /// Substeps attempted by those retries, the failed divisions included.
    pub substeps: u64,
}

#[cfg(test)]
mod stall_tests {
    use super::StepError;

    /// A stall within a hundred times the tolerance names the remedy; a
    /// diverging Newton, or one whose last correction is small but whose
    /// recent ones were not, does not.
    #[test]
    fn a_stalled_newton_suggests_a_looser_tolerance() {
        let stalled = StepError::NoConvergence {
            iterations: 25,
            correction: 14.9,
            recent: 26.0,
        };
        assert!(
            stalled.to_string().contains("`solver.newton_tolerance`"),
            "{stalled}"
        );
        let diverged = StepError::NoConvergence {
            iterations: 25,
            correction: 3e5,
            recent: 3e5,
        };
        assert!(
            !diverged.to_string().contains("newton_tolerance"),
            "{diverged}"
        );
        let wandering = StepError::NoConvergence {
            iterations: 25,
            correction: 23.0,
            recent: 1.5e4,
        };
        assert!(
            !wandering.to_string().contains("newton_tolerance"),
            "{wandering}"
        );
    }
}
