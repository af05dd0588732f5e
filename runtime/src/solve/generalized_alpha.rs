//! One generalized-α step (Chung & Hulbert 1993, in the form of Arnold &
//! Brüls 2007: equilibrium enforced at the step's end) with Newton
//! iterations on the exact generated tangents.
//!
//! The Newton unknown is the end-of-step acceleration q̈_{n+1}; q, q̇ and the
//! acceleration-like variable a follow it linearly. A linear model (N = 2)
//! solves once per step, and when its matrices are constant the iteration
//! matrix is factored once for the whole run. A nonlinear model iterates by
//! full Newton ([`JacobianPolicy::EveryIteration`], the default) or by
//! simplified Newton ([`JacobianPolicy::Reuse`], [`Newton::solve_reusing`]):
//! the factored iteration matrix `S = M + c_v C + c_q K_T` serves across
//! iterations and steps while the iterations contract fast and the step
//! size is the one it was formed for (c_q and c_v depend on h), and full
//! Newton forms it anew when the contraction slows or fails. The local error estimate of
//! adaptive steps is `h²(β − 1/6)(q̈_{n+1} − q̈_n)` (Zienkiewicz & Xie 1991).

use super::banded::BandedMatrix;
use super::integrator::{Attempt, Integrator};
use super::newton::{Newton, NewtonProblem, NewtonSettings, Restart, Reuse, weighted_norm};
use super::{Counters, State, StepError};
use crate::model::JacobianPolicy;
use crate::system::{Assembly, BeamSystem, LinearParts, TangentCoefficients};

/// Generalized-α coefficients for a spectral radius ρ∞ at infinite frequency.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlphaCoefficients {
    /// α_m.
    pub alpha_m: f64,
    /// α_f.
    pub alpha_f: f64,
    /// γ.
    pub gamma: f64,
    /// β.
    pub beta: f64,
}

impl AlphaCoefficients {
    /// Chung & Hulbert's optimal second-order choice for ρ∞ ∈ [0, 1]:
    /// `α_m = (2ρ∞ − 1)/(ρ∞ + 1)`, `α_f = ρ∞/(ρ∞ + 1)`, `γ = ½ − α_m + α_f`,
    /// `β = ¼(1 − α_m + α_f)²`.
    pub fn new(rho_inf: f64) -> Self {
        let alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
        let alpha_f = rho_inf / (rho_inf + 1.0);
        let gamma = 0.5 - alpha_m + alpha_f;
        let beta = 0.25 * (1.0 - alpha_m + alpha_f).powi(2);
        AlphaCoefficients {
            alpha_m,
            alpha_f,
            gamma,
            beta,
        }
    }
}

/// Generalized-α integrator with its workspaces.
#[derive(Clone, Debug)]
pub struct GeneralizedAlpha {
    coefficients: AlphaCoefficients,
    newton: Newton,
    /// Step the iteration matrix was factored for (linear models with
    /// constant matrices reuse it).
    factored_for: Option<f64>,
    policy: JacobianPolicy,
    /// The simplified Newton's held factors, and the step they are for.
    reuse: Reuse,
    reuse_h: f64,
}

/// Newton's iterate of one step: the end-of-step state, moved by
/// corrections of q̈_{n+1}.
struct StepIterate<'a> {
    system: &'a mut BeamSystem,
    parts: &'a mut LinearParts,
    /// The step's start, for [`Restart::restart`].
    state: &'a State,
    coefficients: AlphaCoefficients,
    next: &'a mut State,
    /// `(1 − α_f)/(1 − α_m)`: a per unit of q̈.
    ratio: f64,
    /// q per unit of q̈: `h²β·ratio`.
    c_q: f64,
    /// q̇ per unit of q̈: `hγ·ratio`.
    c_v: f64,
    h: f64,
    /// Linear with constant matrices: the factors of one step serve all.
    constant: bool,
    factored_for: &'a mut Option<f64>,
}

impl NewtonProblem for StepIterate<'_> {
    fn residual(&mut self, r: &mut [f64]) {
        self.system.residual(
            self.parts,
            &self.next.q,
            &self.next.q_dot,
            &self.next.q_ddot,
            r,
        );
    }

    fn assemble_tangent(&mut self, matrix: &mut BandedMatrix, scratch: &mut [f64]) -> bool {
        if self.constant && *self.factored_for == Some(self.h) {
            return false;
        }
        let (c_q, c_v, parts) = (self.c_q, self.c_v, &*self.parts);
        // S = M + c_v (D + G) + c_q (K_lin + K_ref + K_nl(q)).
        matrix.zero();
        matrix.add_scaled(1.0, &parts.mass);
        matrix.add_scaled(c_v, &parts.damping);
        matrix.add_scaled(c_v, &parts.gyroscopic);
        matrix.add_scaled(c_q, &parts.stiffness);
        matrix.add_scaled(c_q, &parts.reference_stiffness);
        if self.system.nonlinear_strain() {
            // The tangent's state part; its residual contribution is discarded.
            scratch.fill(0.0);
            self.system
                .add_nonlinear(&self.next.q, scratch, Some((matrix, c_q)));
        }
        if self.system.has_hub() {
            scratch.fill(0.0);
            let coefficients = TangentCoefficients {
                displacement: c_q,
                rate: c_v,
                acceleration: 1.0,
            };
            let next = &*self.next;
            self.system.add_hub(
                &next.q,
                &next.q_dot,
                &next.q_ddot,
                scratch,
                Some((matrix, coefficients)),
            );
        }
        true
    }

    fn factored(&mut self) {
        *self.factored_for = if self.constant { Some(self.h) } else { None };
    }

    fn apply(&mut self, fraction: f64, d: &[f64]) {
        let next = &mut *self.next;
        for i in 0..d.len() {
            let d = fraction * d[i];
            next.q_ddot[i] += d;
            next.a[i] += self.ratio * d;
            next.q[i] += self.c_q * d;
            next.q_dot[i] += self.c_v * d;
        }
    }

    fn correction_norm(&self, d: &[f64], settings: &NewtonSettings) -> f64 {
        // Weighted norm of the displacement correction c_q·Δq̈.
        self.c_q
            * weighted_norm(
                d,
                &self.next.q,
                settings.tolerance,
                settings.tolerance * settings.scale,
            )
    }

    fn is_finite(&self) -> bool {
        self.next.is_finite()
    }
}

impl Restart for StepIterate<'_> {
    fn restart(&mut self) {
        predict(self.coefficients, self.state, self.h, self.next);
    }
}

/// The predictor `q̈_{n+1} = q̈_n` of the step `state → next` of `h`, and
/// the a, q, q̇ that follow from it.
fn predict(coefficients: AlphaCoefficients, state: &State, h: f64, next: &mut State) {
    let AlphaCoefficients {
        alpha_m,
        alpha_f,
        gamma,
        beta,
    } = coefficients;
    let ratio = (1.0 - alpha_f) / (1.0 - alpha_m);
    next.t = state.t + h;
    for i in 0..state.q.len() {
        next.q_ddot[i] = state.q_ddot[i];
        next.a[i] = (alpha_f * state.q_ddot[i] - alpha_m * state.a[i]) / (1.0 - alpha_m)
            + ratio * next.q_ddot[i];
        next.q[i] = state.q[i]
            + h * state.q_dot[i]
            + h * h * ((0.5 - beta) * state.a[i] + beta * next.a[i]);
        next.q_dot[i] = state.q_dot[i] + h * ((1.0 - gamma) * state.a[i] + gamma * next.a[i]);
    }
}

impl GeneralizedAlpha {
    /// Workspaces for `system`; corrections of full Newton that make the
    /// residual larger are backtracked (halved, up to 6 times). `policy`
    /// says when a nonlinear model forms its iteration matrix.
    pub fn new(
        system: &BeamSystem,
        rho_inf: f64,
        newton: NewtonSettings,
        policy: JacobianPolicy,
    ) -> Self {
        GeneralizedAlpha {
            coefficients: AlphaCoefficients::new(rho_inf),
            newton: Newton::new(system.new_matrix(), newton, 6),
            factored_for: None,
            policy,
            reuse: Reuse::default(),
            reuse_h: f64::NAN,
        }
    }

    /// The last contraction rate measured by the simplified Newton (0
    /// when none since the last factorization).
    pub fn contraction(&self) -> f64 {
        self.reuse.theta
    }

    /// Advances `state` by `h` into `next` (which is overwritten). `parts`
    /// must hold M and K_lin assembled once (fixed length); the time-varying
    /// parts are assembled here at the step's end.
    ///
    /// # Errors
    /// When Newton fails (see [`Newton::solve`]).
    fn step(
        &mut self,
        system: &mut BeamSystem,
        parts: &mut LinearParts,
        state: &State,
        h: f64,
        next: &mut State,
        counters: &mut Counters,
    ) -> Result<(), StepError> {
        let AlphaCoefficients {
            alpha_m,
            alpha_f,
            gamma,
            beta,
        } = self.coefficients;
        system.assemble(state.t + h, parts, Assembly::TimeVarying);
        let ratio = (1.0 - alpha_f) / (1.0 - alpha_m);
        let (c_q, c_v) = (h * h * beta * ratio, h * gamma * ratio);
        predict(self.coefficients, state, h, next);
        let linear = !system.nonlinear();
        let constant = linear && system.matrices_constant();
        let mut iterate = StepIterate {
            system,
            parts,
            state,
            coefficients: self.coefficients,
            next,
            ratio,
            c_q,
            c_v,
            h,
            constant,
            factored_for: &mut self.factored_for,
        };
        if linear || self.policy == JacobianPolicy::EveryIteration {
            return self.newton.solve(&mut iterate, linear, counters);
        }
        // The iteration matrix depends on h through c_q and c_v.
        if self.reuse_h != h {
            self.reuse.valid = false;
            self.reuse_h = h;
        }
        self.newton
            .solve_reusing(&mut iterate, counters, &mut self.reuse)
    }

    /// The local error estimate of the step `state → next` (weighted norm,
    /// accept when ≤ 1).
    fn error_estimate(&self, state: &State, next: &State, h: f64, rtol: f64, atol: f64) -> f64 {
        let c = h * h * (self.coefficients.beta - 1.0 / 6.0);
        let n = state.q.len();
        if n == 0 {
            return 0.0;
        }
        let s: f64 = (0..n)
            .map(|i| {
                let e = c * (next.q_ddot[i] - state.q_ddot[i]);
                let w = atol + rtol * state.q[i].abs().max(next.q[i].abs());
                (e / w).powi(2)
            })
            .sum();
        (s / n as f64).sqrt()
    }
}

impl Integrator for GeneralizedAlpha {
    fn attempt(&mut self, step: Attempt<'_>, h: f64) -> Result<f64, StepError> {
        let Attempt {
            system,
            parts,
            state,
            next,
            counters,
            estimate,
            rtol,
            atol,
        } = step;
        self.step(system, parts, state, h, next, counters)?;
        Ok(if estimate {
            self.error_estimate(state, next, h, rtol, atol)
        } else {
            0.0
        })
    }

    fn error_order(&self) -> f64 {
        3.0
    }

    fn needs_breakpoints(&self) -> bool {
        false
    }

    /// Forgets the held iteration matrix (the state was set from outside):
    /// the next step forms a new one.
    fn restart(&mut self) {
        self.reuse = Reuse::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Chung & Hulbert (1993): ρ∞ = 1 gives the trapezoidal rule
    /// (α_m = α_f = ½, γ = ½, β = ¼); ρ∞ = 0 annihilates the highest modes.
    #[test]
    fn coefficients_of_the_limits() {
        let c = AlphaCoefficients::new(1.0);
        assert_eq!(
            (c.alpha_m, c.alpha_f, c.gamma, c.beta),
            (0.5, 0.5, 0.5, 0.25)
        );
        let c = AlphaCoefficients::new(0.0);
        assert_eq!((c.alpha_m, c.alpha_f, c.gamma), (-1.0, 0.0, 1.5));
        assert_eq!(c.beta, 1.0);
    }
}
