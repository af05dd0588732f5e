//! Newton iterations on exact tangents, shared by the implicit time steps
//! and the static equilibrium.
//!
//! A [`NewtonProblem`] says what the iterate is: its residual, how to build
//! the iteration matrix (or that the factors from before still hold), how a
//! correction moves the iterate and how large a correction is. [`Newton`]
//! owns the workspaces (the banded iteration matrix, residual, correction)
//! and the loop: backtracking a correction that makes the residual larger,
//! one solve for a linear problem, convergence on a weighted norm of the
//! correction. It allocates nothing after [`Newton::new`].
//!
//! [`Newton::solve_reusing`] is the simplified Newton of the time steps: it
//! keeps the factored iteration matrix across iterations and calls while
//! the iterations contract fast, decides convergence on the contraction
//! estimate, and falls back to full Newton from the starting iterate when
//! the contraction slows or fails (see [`Reuse`]).

use super::banded::BandedMatrix;
use super::{Counters, StepError};

/// Tolerances of the Newton iterations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonSettings {
    /// Relative tolerance on the correction.
    pub tolerance: f64,
    /// Absolute scale (a length) of the unknowns.
    pub scale: f64,
    /// Iterations before failing.
    pub max_iterations: usize,
}

/// Weighted RMS norm `sqrt(mean((x_i / (atol + rtol |y_i|))²))`.
pub fn weighted_norm(x: &[f64], y: &[f64], rtol: f64, atol: f64) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    let s: f64 = x
        .iter()
        .zip(y)
        .map(|(x, y)| {
            let w = x / (atol + rtol * y.abs());
            w * w
        })
        .sum();
    (s / x.len() as f64).sqrt()
}

/// One nonlinear system `r(x) = 0` as Newton sees it.
pub trait NewtonProblem {
    /// The residual at the current iterate, into `r`.
    fn residual(&mut self, r: &mut [f64]);
    /// Builds the iteration matrix `∂r/∂x` at the current iterate into
    /// `matrix` and returns `true`, or returns `false` when the factors the
    /// matrix holds are still valid. `scratch` (one entry per unknown) may be
    /// overwritten.
    fn assemble_tangent(&mut self, matrix: &mut BandedMatrix, scratch: &mut [f64]) -> bool;
    /// Called after the matrix built by [`assemble_tangent`](Self::assemble_tangent)
    /// was factored.
    fn factored(&mut self) {}
    /// Moves the iterate by `fraction · d`.
    fn apply(&mut self, fraction: f64, d: &[f64]);
    /// Weighted norm of the correction `d` just applied (converged when ≤ 1).
    fn correction_norm(&self, d: &[f64], settings: &NewtonSettings) -> f64;
    /// Whether the iterate is finite.
    fn is_finite(&self) -> bool;
}

/// A [`NewtonProblem`] whose iterate can go back to where it started, for
/// [`Newton::solve_reusing`]'s retry with a fresh iteration matrix.
pub trait Restart: NewtonProblem {
    /// Moves the iterate back to its starting value (the predictor).
    fn restart(&mut self);
}

/// The contraction rate `θ = ‖Δ_k‖/‖Δ_{k−1}‖` above which a factored
/// iteration matrix is given up: the next [`Newton::solve_reusing`] starts
/// with a new one.
pub const REFACTOR_CONTRACTION: f64 = 0.25;

/// The simplified Newton has converged when its estimate of the error left,
/// `η‖Δ‖`, is at most this fraction of the tolerance. A stale matrix leaves
/// its remainders with the same sign step after step, where they add up:
/// on the Kane spin-up (dt = 2e-3 s, 15 000 steps) accepting `η‖Δ‖ ≤ 1`
/// moved the tip history by a third of its time-step error.
pub const REUSE_KAPPA: f64 = 0.1;

/// What [`Newton::solve_reusing`] keeps between calls.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reuse {
    /// Whether the matrix of the [`Newton`] holds factors that may serve
    /// as the iteration matrix. The caller clears it when the matrix
    /// changes in form (a new step size, a new state set from outside);
    /// [`Newton::solve_reusing`] sets it once it has factored one.
    pub valid: bool,
    /// The last contraction rate measured with these factors (0 before
    /// any: a fresh factorization is an exact Newton matrix).
    pub theta: f64,
    /// The error estimate per unit of correction, `η = θ/(1 − θ)` of the
    /// last measured θ (1 after a new factorization: not trusted to
    /// contract before it is measured).
    pub eta: f64,
}

/// Newton's method with its workspaces.
#[derive(Clone, Debug)]
pub struct Newton {
    settings: NewtonSettings,
    max_backtracks: usize,
    matrix: BandedMatrix,
    residual: Vec<f64>,
    correction: Vec<f64>,
}

impl Newton {
    /// Workspaces for problems whose iteration matrix is shaped like
    /// `matrix`. A correction that makes the residual norm larger is halved
    /// up to `max_backtracks` times before the next iteration (0: never).
    pub fn new(matrix: BandedMatrix, settings: NewtonSettings, max_backtracks: usize) -> Self {
        let n = matrix.n();
        Newton {
            settings,
            max_backtracks,
            matrix,
            residual: vec![0.0; n],
            correction: vec![0.0; n],
        }
    }

    /// The tolerances in use.
    pub fn settings(&self) -> NewtonSettings {
        self.settings
    }

    /// Iterates from the problem's current iterate until the weighted
    /// correction is ≤ 1; a `linear` problem is solved by one correction.
    ///
    /// # Errors
    /// [`StepError::NoConvergence`] after `max_iterations` corrections,
    /// [`StepError::Singular`] if the iteration matrix cannot be factored,
    /// [`StepError::NonFinite`] if the iterate stops being finite.
    pub fn solve(
        &mut self,
        problem: &mut impl NewtonProblem,
        linear: bool,
        counters: &mut Counters,
    ) -> Result<(), StepError> {
        let mut last = f64::INFINITY;
        // The last few weighted corrections, for telling a stall from a
        // wandering Newton.
        let mut recent = [f64::INFINITY; super::STALL_ITERATIONS];
        let (mut previous_residual, mut applied, mut backtracks) = (f64::INFINITY, 0.0f64, 0);
        let mut iteration = 0;
        while iteration < self.settings.max_iterations {
            problem.residual(&mut self.residual);
            let residual_norm = self.residual.iter().map(|r| r * r).sum::<f64>().sqrt();
            if !linear && residual_norm > previous_residual && backtracks < self.max_backtracks {
                let back = 0.5 * applied;
                problem.apply(-back, &self.correction);
                applied -= back;
                backtracks += 1;
                continue;
            }
            previous_residual = residual_norm;
            backtracks = 0;
            iteration += 1;
            if problem.assemble_tangent(&mut self.matrix, &mut self.correction) {
                self.matrix.factor()?;
                counters.factorizations += 1;
                problem.factored();
            }
            self.correction
                .iter_mut()
                .zip(&self.residual)
                .for_each(|(d, r)| *d = -r);
            self.matrix.solve(&mut self.correction);
            counters.newton_iterations += 1;
            applied = 1.0;
            problem.apply(1.0, &self.correction);
            if linear {
                // One solve is exact for a linear problem.
                return if problem.is_finite() {
                    Ok(())
                } else {
                    Err(StepError::NonFinite)
                };
            }
            let norm = problem.correction_norm(&self.correction, &self.settings);
            if !norm.is_finite() {
                return Err(StepError::NonFinite);
            }
            if norm <= 1.0 {
                return Ok(());
            }
            last = norm;
            recent[iteration % recent.len()] = norm;
        }
        Err(StepError::NoConvergence {
            iterations: self.settings.max_iterations,
            correction: last,
            recent: recent.iter().fold(0.0, |m: f64, x| m.max(*x)),
        })
    }

    /// Simplified Newton from the problem's current iterate, reusing the
    /// factors the matrix holds while `reuse` says they are valid and their
    /// last contraction θ was at most [`REFACTOR_CONTRACTION`]:
    ///
    /// - each iteration solves with the held factors; from the second on,
    ///   θ = ‖Δ_k‖/‖Δ_{k−1}‖ (weighted norms) estimates the contraction,
    ///   and the iteration has converged when `η‖Δ_k‖ ≤ κ` ([`REUSE_KAPPA`]) with
    ///   `η = θ/(1 − θ)`, the estimate of the error left; the first
    ///   correction takes the η of the last call raised to the power 0.8
    ///   (RADAU5's rule, Hairer & Wanner 1996, IV.8: an estimate not
    ///   measured again drifts towards 1 call by call, so a second
    ///   iteration measures θ anew), and η = 1 after a new factorization;
    /// - a θ ≥ 1 (diverging), a convergence predicted not to come within
    ///   the iterations allowed (`η‖Δ_k‖θ^left > κ`), or an iterate that is
    ///   not finite gives the held factors up: the iterate goes back to its
    ///   start ([`Restart::restart`]) and full Newton ([`Newton::solve`],
    ///   a new matrix every iteration) solves the problem, its last
    ///   factorization then held for the next calls. So does a call
    ///   without valid factors.
    ///
    /// A θ above [`REFACTOR_CONTRACTION`] in a converged iteration keeps
    /// this solution and makes the next call start fresh.
    ///
    /// # Errors
    /// As [`Newton::solve`], when full Newton fails too.
    pub fn solve_reusing(
        &mut self,
        problem: &mut impl Restart,
        counters: &mut Counters,
        reuse: &mut Reuse,
    ) -> Result<(), StepError> {
        if reuse.valid && reuse.theta <= REFACTOR_CONTRACTION {
            if self.simplified(problem, counters, reuse) {
                return Ok(());
            }
            problem.restart();
        }
        reuse.valid = false;
        reuse.theta = 0.0;
        reuse.eta = 1.0;
        self.solve(problem, false, counters)?;
        // The matrix holds the factors of the last tangent.
        reuse.valid = true;
        Ok(())
    }

    /// The iterations of [`Newton::solve_reusing`] with the held factors;
    /// whether they converged.
    fn simplified(
        &mut self,
        problem: &mut impl Restart,
        counters: &mut Counters,
        reuse: &mut Reuse,
    ) -> bool {
        let max = self.settings.max_iterations;
        let mut eta = reuse.eta.max(f64::EPSILON).powf(0.8);
        reuse.eta = eta;
        let mut previous = f64::INFINITY;
        for k in 0..max {
            problem.residual(&mut self.residual);
            self.correction
                .iter_mut()
                .zip(&self.residual)
                .for_each(|(d, r)| *d = -r);
            self.matrix.solve(&mut self.correction);
            counters.newton_iterations += 1;
            problem.apply(1.0, &self.correction);
            let norm = problem.correction_norm(&self.correction, &self.settings);
            if !norm.is_finite() || !problem.is_finite() {
                return false;
            }
            if k > 0 {
                let theta = norm / previous;
                reuse.theta = theta;
                if theta >= 1.0 {
                    return false;
                }
                eta = theta / (1.0 - theta);
                reuse.eta = eta;
                let left = (max - 1 - k) as i32;
                if eta * norm * theta.powi(left) > REUSE_KAPPA {
                    return false;
                }
            }
            if eta * norm <= REUSE_KAPPA {
                return true;
            }
            previous = norm.max(f64::MIN_POSITIVE);
        }
        false
    }
}
