//! The one seam between the [`Stepper`](super::Stepper) and the time
//! integrators: [`Integrator`], implemented once per file (generalized-α,
//! Dormand-Prince, Radau IIA, RODAS4, the energy-conserving midpoint rule),
//! and [`integrator_for`], the registry that makes the one a model names.
//!
//! An integrator attempts a step and says how good it was; the stepper owns
//! everything else, once for all of them: step-size control, the uniform
//! grid of fixed steps, breakpoints, the retry of a failed fixed step in
//! substeps, stop times and dense output. Adding an integrator is one file
//! implementing the trait and one line in [`integrator_for`].

use super::dormand_prince::DormandPrince;
use super::energy_conserving::EnergyConserving;
use super::generalized_alpha::GeneralizedAlpha;
use super::newton::NewtonSettings;
use super::radau::{ADAPTIVE_ITERATIONS, Radau5, RadauTolerances};
use super::rosenbrock::Rodas4;
use super::{Counters, State, StepError};
use crate::model::{IntegratorKind, SolverSpec};
use crate::system::{BeamSystem, LinearParts};

/// What one attempted step works on.
pub struct Attempt<'a> {
    /// The assembled beam.
    pub system: &'a mut BeamSystem,
    /// The linear parts the stepper keeps between steps (an integrator
    /// with parts of its own at its stages may ignore them).
    pub parts: &'a mut LinearParts,
    /// The state at the step's start.
    pub state: &'a State,
    /// Where the state at the step's end is written (overwritten whole).
    pub next: &'a mut State,
    /// The run's counters (iterations, factorizations, evaluations).
    pub counters: &'a mut Counters,
    /// Whether the local error is to be estimated (adaptive steps).
    pub estimate: bool,
    /// The relative tolerance of the weighted error norm.
    pub rtol: f64,
    /// Its absolute tolerance, m (the length scale of the model times rtol).
    pub atol: f64,
}

/// A time integrator of `M q̈ + C q̇ + K q + r_nl(q) = f` behind the
/// [`Stepper`](super::Stepper).
pub trait Integrator: Send {
    /// Attempts a step of `h` from `step.state` into `step.next`; returns
    /// the weighted local error estimate (accept when ≤ 1; 0 when not
    /// estimated).
    ///
    /// # Errors
    /// When the step cannot be computed (Newton fails, a matrix is
    /// singular, the state stops being finite).
    fn attempt(&mut self, step: Attempt<'_>, h: f64) -> Result<f64, StepError>;

    /// The order of the local error estimate's leading term: the step
    /// control scales a step by `error^(−1/order)`.
    fn error_order(&self) -> f64;

    /// Whether the integrator estimates its local error at all (without an
    /// estimate its steps are fixed whatever the settings say).
    fn estimates_error(&self) -> bool {
        true
    }

    /// Whether every step is adaptive whatever the settings say (an
    /// explicit method, stable only below a step it finds itself).
    fn always_adaptive(&self) -> bool {
        false
    }

    /// Whether a step must end at the breakpoints of the model's time
    /// profiles: a method of order above two loses its order over a step
    /// across a jump in a derivative; a second-order one loses nothing its
    /// global error does not already have, and keeps its uniform grid.
    fn needs_breakpoints(&self) -> bool;

    /// The attempt just made was accepted (`substepped`: it was the last of
    /// a step retried in substeps, each of which was accepted as it went).
    fn accepted(&mut self, _h: f64, _substepped: bool) {}

    /// The state was replaced from outside: what the integrator keeps of
    /// the previous steps (predictors, held matrices, dense output) no
    /// longer holds.
    fn restart(&mut self) {}

    /// A division of a failed fixed step into substeps failed; the state
    /// is back at the step's start.
    fn substeps_failed(&mut self) {}

    /// The integrator's own proposal for the next step after an adaptive
    /// attempt of `h` with weighted error `error` (`None`: the stepper's
    /// standard controller).
    fn propose(&mut self, _h: f64, _error: f64, _accepted: bool) -> Option<f64> {
        None
    }

    /// The factor an adaptive step is cut by when an attempt fails.
    fn failure_cut(&self) -> f64 {
        0.25
    }

    /// The state at `t` within the last accepted step `start → end` from the
    /// integrator's own dense output, into `out` (`None`: it has none, and
    /// the stepper interpolates by cubic Hermite).
    fn interpolate(&self, _start: &State, _end: &State, _t: f64, _out: &mut State) -> Option<()> {
        None
    }
}

/// The integrator `solver` names, with its workspaces for `system`
/// (`newton`: the Newton settings of the implicit steps; `scale`: the length
/// scale of the absolute tolerances, m).
pub fn integrator_for(
    solver: &SolverSpec,
    system: &BeamSystem,
    newton: NewtonSettings,
    scale: f64,
) -> Box<dyn Integrator> {
    match solver.integrator {
        IntegratorKind::GeneralizedAlpha => Box::new(GeneralizedAlpha::new(
            system,
            solver.rho_inf,
            newton,
            solver.jacobian,
        )),
        IntegratorKind::RungeKutta45 => Box::new(DormandPrince::new(system)),
        IntegratorKind::Radau5 => Box::new(Radau5::new(
            system,
            RadauTolerances {
                tolerance: solver.tolerance,
                newton_tolerance: solver.newton_tolerance,
                scale,
                adaptive: solver.adaptive,
            },
            if solver.adaptive {
                ADAPTIVE_ITERATIONS
            } else {
                solver.max_iterations
            },
        )),
        IntegratorKind::EnergyConserving => {
            Box::new(EnergyConserving::new(system, newton, solver.jacobian))
        }
        IntegratorKind::Rodas4 => Box::new(Rodas4::new(
            system,
            solver.tolerance,
            solver.tolerance * scale,
        )),
    }
}
