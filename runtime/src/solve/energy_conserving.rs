//! One step of the energy-conserving midpoint scheme: the averaged vector
//! field (discrete gradient) of the strain forces, everything else at the
//! step's midpoint (Gonzalez 1996, J. Nonlinear Sci. 6; McLachlan, Quispel
//! & Robidoux 1999, Phil. Trans. R. Soc. A 357; Simo & Tarnow 1992, ZAMP 43).
//!
//! With `Δ = q₁ − q₀`, the step `q₀, v₀ → q₁, v₁` of `h` solves
//!
//! ```text
//! q₁ − q₀ = h (v₀ + v₁)/2,
//! M a_m + (D + G) v_m + (K_lin + K_ref) q_m + ∫₀¹ r_nl(q₀ + sΔ) ds
//!     + hub(q_m, v_m, a_m) = f(t_m),
//! ```
//!
//! `q_m = (q₀ + q₁)/2`, `v_m = Δ/h = (v₀ + v₁)/2`, `a_m = (v₁ − v₀)/h`, the
//! linear parts and the load at `t_m = t₀ + h/2`. The generated strain
//! energies are polynomials in q of degree at most 6, so r_nl has degree at
//! most 5 along the segment and the three-point Gauss rule in s gives the
//! average exactly; so does it the Newton tangent
//! `∂/∂q₁ ∫₀¹ r_nl(q₀ + sΔ) ds = ∫₀¹ s K_T(q₀ + sΔ) ds`. The average is the
//! gradient of the strain energy V in the discrete sense,
//! `Δᵀ ∫₀¹ r_nl ds = V(q₁) − V(q₀)`. The energy of the spatial measures
//! exact in rotation is not a polynomial: there the three-point average is
//! corrected along `K_lin Δ` by what it misses of `V(q₁) − V(q₀)`, which
//! makes it a discrete gradient again (Gonzalez's condition; the
//! correction is the average's quadrature error, of the scheme's order).
//! With `Δᵀ M a_m = ½v₁ᵀMv₁ − ½v₀ᵀMv₀`, so
//! for an undamped, unforced beam on a fixed, non-rotating joint the step
//! conserves kinetic plus strain energy to the Newton tolerance and
//! round-off, at any step size: no energy growth as the trapezoidal rule's
//! in nonlinear elastodynamics (Simo & Tarnow 1992). The scheme is
//! symmetric (time-reversible) and of order 2; for a linear model it is the
//! trapezoidal rule (one solve per step, the iteration matrix factored once
//! when the matrices are constant). With a prescribed motion, a varying
//! length, a hub or loads it is the same symmetric second-order midpoint
//! scheme, the inertia terms at the midpoint; the energy then follows the
//! work of those terms, as the equations say.
//!
//! The Newton unknown is q₁ (v₁ follows); the full or the simplified Newton
//! of [`JacobianPolicy`] as for generalized-α. The end-of-step
//! acceleration, which the scheme does not use, is the consistent one of the
//! equations of motion at `t₁` (one solve with the mass matrix, factored
//! once for a fixed length without a hub), for the records. The steps are
//! fixed: the scheme has no error estimate.

use super::banded::BandedMatrix;
use super::integrator::{Attempt, Integrator};
use super::newton::{Newton, NewtonProblem, NewtonSettings, Restart, Reuse, weighted_norm};
use super::tangents::factor_mass;
use super::{Counters, State, StepError};
use crate::model::JacobianPolicy;
use crate::system::{Assembly, BeamSystem, LinearParts, TangentCoefficients};

/// The three-point Gauss-Legendre rule on [0, 1]: nodes and weights, exact
/// for polynomials of degree ≤ 5.
pub const GAUSS_3: [(f64, f64); 3] = [
    (0.5 - 0.387_298_334_620_741_7, 5.0 / 18.0),
    (0.5, 8.0 / 18.0),
    (0.5 + 0.387_298_334_620_741_7, 5.0 / 18.0),
];

/// The energy-conserving midpoint integrator with its workspaces.
#[derive(Clone, Debug)]
pub struct EnergyConserving {
    newton: Newton,
    policy: JacobianPolicy,
    /// Step the iteration matrix was factored for (linear models with
    /// constant matrices reuse it).
    factored_for: Option<f64>,
    /// The simplified Newton's held factors, and the step they are for.
    reuse: Reuse,
    reuse_h: f64,
    work: Work,
    /// The mass matrix (with a hub's mass coupling) factored for the
    /// end-of-step acceleration, and whether its factors hold for the next
    /// step (fixed length, no hub).
    mass: BandedMatrix,
    mass_factored: bool,
}

/// Global-size vectors of one step.
#[derive(Clone, Debug)]
struct Work {
    /// Midpoint displacement, rate and acceleration.
    q_m: Vec<f64>,
    v_m: Vec<f64>,
    a_m: Vec<f64>,
    /// A point of the segment q₀ → q₁.
    q_s: Vec<f64>,
    /// The strain residual at one Gauss point.
    nonlinear: Vec<f64>,
    /// A matrix-vector product.
    product: Vec<f64>,
    /// The three-point average of the strain residual beyond linear, and
    /// the step `Δ = q₁ − q₀`, of a strain energy that is not a
    /// polynomial (the discrete gradient's correction).
    strain_average: Vec<f64>,
    delta: Vec<f64>,
    /// Zero accelerations, for the end-of-step residual.
    zero: Vec<f64>,
}

impl Work {
    fn new(n: usize) -> Self {
        Work {
            q_m: vec![0.0; n],
            v_m: vec![0.0; n],
            a_m: vec![0.0; n],
            q_s: vec![0.0; n],
            nonlinear: vec![0.0; n],
            product: vec![0.0; n],
            strain_average: vec![0.0; n],
            delta: vec![0.0; n],
            zero: vec![0.0; n],
        }
    }

    /// The midpoint quantities of the step `state → next` of `h`.
    fn midpoint(&mut self, state: &State, next: &State, h: f64) {
        for i in 0..state.q.len() {
            self.q_m[i] = 0.5 * (state.q[i] + next.q[i]);
            self.v_m[i] = (next.q[i] - state.q[i]) / h;
            self.a_m[i] = (next.q_dot[i] - state.q_dot[i]) / h;
        }
    }

    /// The point `q₀ + s (q₁ − q₀)` into `q_s`.
    fn along(&mut self, state: &State, next: &State, s: f64) {
        for i in 0..state.q.len() {
            self.q_s[i] = state.q[i] + s * (next.q[i] - state.q[i]);
        }
    }
}

/// Newton's iterate of one step: the end-of-step state, moved by
/// corrections of q₁.
struct StepIterate<'a> {
    system: &'a mut BeamSystem,
    parts: &'a LinearParts,
    state: &'a State,
    next: &'a mut State,
    work: &'a mut Work,
    h: f64,
    /// Linear with constant matrices: the factors of one step serve all.
    constant: bool,
    factored_for: &'a mut Option<f64>,
    /// The strain energy at q₀ when it is not a polynomial (the discrete
    /// gradient's correction needs it), else NaN.
    start_energy: f64,
}

impl NewtonProblem for StepIterate<'_> {
    fn residual(&mut self, r: &mut [f64]) {
        let work = &mut *self.work;
        work.midpoint(self.state, self.next, self.h);
        let parts = self.parts;
        r.iter_mut().zip(&parts.load).for_each(|(r, f)| *r = -f);
        for (m, x) in [
            (&parts.mass, &work.a_m),
            (&parts.damping, &work.v_m),
            (&parts.gyroscopic, &work.v_m),
            (&parts.stiffness, &work.q_m),
            (&parts.reference_stiffness, &work.q_m),
        ] {
            m.mul_vec(x, &mut work.product);
            r.iter_mut().zip(&work.product).for_each(|(r, p)| *r += p);
        }
        if self.system.nonlinear_strain() {
            if self.system.polynomial_strain() {
                for (s, w) in GAUSS_3 {
                    work.along(self.state, self.next, s);
                    work.nonlinear.fill(0.0);
                    self.system
                        .add_nonlinear(&work.q_s, &mut work.nonlinear, None);
                    r.iter_mut()
                        .zip(&work.nonlinear)
                        .for_each(|(r, x)| *r += w * x);
                }
            } else {
                self.add_discrete_gradient(r);
            }
        }
        let work = &mut *self.work;
        self.system
            .add_hub(&work.q_m, &work.v_m, &work.a_m, r, None);
    }

    fn assemble_tangent(&mut self, matrix: &mut BandedMatrix, scratch: &mut [f64]) -> bool {
        if self.constant && *self.factored_for == Some(self.h) {
            return false;
        }
        let h = self.h;
        let parts = self.parts;
        // ∂/∂q₁ of the residual: a_m, v_m and q_m move by 2/h², 1/h and ½
        // per unit of q₁.
        let coefficients = TangentCoefficients {
            displacement: 0.5,
            rate: 1.0 / h,
            acceleration: 2.0 / (h * h),
        };
        matrix.zero();
        matrix.add_scaled(coefficients.acceleration, &parts.mass);
        matrix.add_scaled(coefficients.rate, &parts.damping);
        matrix.add_scaled(coefficients.rate, &parts.gyroscopic);
        matrix.add_scaled(0.5, &parts.stiffness);
        matrix.add_scaled(0.5, &parts.reference_stiffness);
        let work = &mut *self.work;
        if self.system.nonlinear_strain() {
            for (s, w) in GAUSS_3 {
                work.along(self.state, self.next, s);
                // The tangent's part; its residual contribution is discarded.
                scratch.fill(0.0);
                self.system
                    .add_nonlinear(&work.q_s, scratch, Some((matrix, w * s)));
            }
        }
        if self.system.has_hub() {
            work.midpoint(self.state, self.next, h);
            scratch.fill(0.0);
            self.system.add_hub(
                &work.q_m,
                &work.v_m,
                &work.a_m,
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
        let c_v = 2.0 / self.h;
        let next = &mut *self.next;
        for i in 0..d.len() {
            let d = fraction * d[i];
            next.q[i] += d;
            next.q_dot[i] += c_v * d;
        }
    }

    fn correction_norm(&self, d: &[f64], settings: &NewtonSettings) -> f64 {
        weighted_norm(
            d,
            &self.next.q,
            settings.tolerance,
            settings.tolerance * settings.scale,
        )
    }

    fn is_finite(&self) -> bool {
        self.next
            .q
            .iter()
            .chain(&self.next.q_dot)
            .all(|x| x.is_finite())
    }
}

impl StepIterate<'_> {
    /// Adds a discrete gradient of a strain energy V that is not a
    /// polynomial (Gonzalez 1996): the three-point average `ā` of the
    /// strain residual along the step, corrected along `K_lin Δ` by the
    /// part of `V(q₁) − V(q₀)` the average misses,
    /// `ā + (V(q₁) − V(q₀) − Δᵀ(K_lin q_m + ā)) K_lin Δ / (Δᵀ K_lin Δ)`,
    /// so that `Δᵀ(K_lin q_m + ·) = V(q₁) − V(q₀)` holds exactly; the
    /// state-dependent loads are averaged as for a polynomial energy. The
    /// defect is the quadrature error of the average, so the correction
    /// vanishes to the scheme's order and the Newton tangent (the average's)
    /// leaves it out. `K_lin` is the metric: in energy units, nothing on
    /// the hub angle, positive for any deformation of the clamped beam.
    fn add_discrete_gradient(&mut self, r: &mut [f64]) {
        let work = &mut *self.work;
        work.strain_average.fill(0.0);
        for (s, w) in GAUSS_3 {
            work.along(self.state, self.next, s);
            work.nonlinear.fill(0.0);
            self.system.add_state_loads(&work.q_s, &mut work.nonlinear);
            r.iter_mut()
                .zip(&work.nonlinear)
                .for_each(|(r, x)| *r += w * x);
            work.nonlinear.fill(0.0);
            self.system
                .add_strain_nonlinear(&work.q_s, &mut work.nonlinear);
            work.strain_average
                .iter_mut()
                .zip(&work.nonlinear)
                .for_each(|(a, x)| *a += w * x);
        }
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        for i in 0..work.delta.len() {
            work.delta[i] = self.next.q[i] - self.state.q[i];
        }
        let stiffness = &self.parts.stiffness;
        stiffness.mul_vec(&work.q_m, &mut work.product);
        let along = dot(&work.delta, &work.product) + dot(&work.delta, &work.strain_average);
        let defect = self.system.strain_energy(&self.next.q) - self.start_energy - along;
        stiffness.mul_vec(&work.delta, &mut work.product);
        let metric = dot(&work.delta, &work.product);
        let c = if metric > 0.0 && defect.is_finite() {
            defect / metric
        } else {
            0.0
        };
        for i in 0..r.len() {
            r[i] += work.strain_average[i] + c * work.product[i];
        }
    }
}

impl Restart for StepIterate<'_> {
    fn restart(&mut self) {
        predict(self.state, self.h, self.next);
    }
}

/// The predictor of the step `state → next` of `h`: constant acceleration
/// q̈₀, `q₁ = q₀ + h v₀ + ½h² q̈₀` and `v₁ = 2Δ/h − v₀ = v₀ + h q̈₀`.
fn predict(state: &State, h: f64, next: &mut State) {
    next.t = state.t + h;
    for i in 0..state.q.len() {
        next.q[i] = state.q[i] + h * state.q_dot[i] + 0.5 * h * h * state.q_ddot[i];
        next.q_dot[i] = state.q_dot[i] + h * state.q_ddot[i];
    }
}

impl EnergyConserving {
    /// Workspaces for `system`; corrections of full Newton that make the
    /// residual larger are backtracked (halved, up to 6 times). `policy`
    /// says when a nonlinear model forms its iteration matrix.
    pub fn new(system: &BeamSystem, newton: NewtonSettings, policy: JacobianPolicy) -> Self {
        EnergyConserving {
            newton: Newton::new(system.new_matrix(), newton, 6),
            policy,
            factored_for: None,
            reuse: Reuse::default(),
            reuse_h: f64::NAN,
            work: Work::new(system.unknowns()),
            mass: system.new_matrix(),
            mass_factored: false,
        }
    }

    /// Advances `state` by `h` into `next` (which is overwritten): the
    /// parts are assembled at the midpoint `t + h/2` for the step and at its
    /// end for the end-of-step acceleration, where they are left.
    ///
    /// # Errors
    /// When Newton fails (see [`Newton::solve`]), or the mass matrix of the
    /// end-of-step acceleration cannot be factored.
    fn step(
        &mut self,
        system: &mut BeamSystem,
        parts: &mut LinearParts,
        state: &State,
        h: f64,
        next: &mut State,
        counters: &mut Counters,
    ) -> Result<(), StepError> {
        system.assemble(state.t + 0.5 * h, parts, Assembly::TimeVarying);
        predict(state, h, next);
        let linear = !system.nonlinear();
        let constant = linear && system.matrices_constant();
        let start_energy = if system.nonlinear_strain() && !system.polynomial_strain() {
            system.strain_energy(&state.q)
        } else {
            f64::NAN
        };
        let mut iterate = StepIterate {
            system,
            parts,
            state,
            next,
            work: &mut self.work,
            h,
            constant,
            factored_for: &mut self.factored_for,
            start_energy,
        };
        if linear || self.policy == JacobianPolicy::EveryIteration {
            self.newton.solve(&mut iterate, linear, counters)?;
        } else {
            // The iteration matrix depends on h.
            if self.reuse_h != h {
                self.reuse.valid = false;
                self.reuse_h = h;
            }
            self.newton
                .solve_reusing(&mut iterate, counters, &mut self.reuse)?;
        }
        self.end_acceleration(system, parts, next, counters)
    }

    /// The acceleration of the equations of motion at the end of the step,
    /// `M q̈₁ = −r(q₁, v₁, 0)`, into `next.q_ddot` (and `next.a`).
    fn end_acceleration(
        &mut self,
        system: &mut BeamSystem,
        parts: &mut LinearParts,
        next: &mut State,
        counters: &mut Counters,
    ) -> Result<(), StepError> {
        system.assemble(next.t, parts, Assembly::TimeVarying);
        let work = &mut self.work;
        system.residual(parts, &next.q, &next.q_dot, &work.zero, &mut next.q_ddot);
        let mass_constant = system.fixed_length() && !system.has_hub();
        if !(self.mass_factored && mass_constant) {
            self.mass_factored = false;
            factor_mass(
                system,
                parts,
                (&next.q, &next.q_dot),
                &work.zero,
                &mut work.product,
                &mut self.mass,
            )?;
            counters.factorizations += 1;
            self.mass_factored = true;
        }
        next.q_ddot.iter_mut().for_each(|x| *x = -*x);
        self.mass.solve(&mut next.q_ddot);
        next.a.copy_from_slice(&next.q_ddot);
        if next.is_finite() {
            Ok(())
        } else {
            Err(StepError::NonFinite)
        }
    }
}

impl Integrator for EnergyConserving {
    fn attempt(&mut self, step: Attempt<'_>, h: f64) -> Result<f64, StepError> {
        let Attempt {
            system,
            parts,
            state,
            next,
            counters,
            ..
        } = step;
        self.step(system, parts, state, h, next, counters)?;
        Ok(0.0)
    }

    fn error_order(&self) -> f64 {
        3.0
    }

    /// None: its steps are fixed.
    fn estimates_error(&self) -> bool {
        false
    }

    fn needs_breakpoints(&self) -> bool {
        false
    }

    /// Forgets the held matrices (the state was set from outside): the
    /// next step forms new ones.
    fn restart(&mut self) {
        self.reuse = Reuse::default();
        self.mass_factored = false;
    }
}

#[cfg(test)]
mod tests {
    use super::GAUSS_3;

    /// The three-point rule integrates `s^k` over [0, 1] to `1/(k + 1)`
    /// for k ≤ 5 (the degree of the strain forces of a degree-6 energy,
    /// and of s times the tangent), and not for k = 6.
    #[test]
    fn gauss_rule_is_exact_to_degree_five() {
        for k in 0..=6 {
            let sum: f64 = GAUSS_3.iter().map(|(s, w)| w * s.powi(k)).sum();
            let exact = 1.0 / f64::from(k + 1);
            if k <= 5 {
                assert!((sum - exact).abs() < 1e-15, "s^{k}: {sum} vs {exact}");
            } else {
                assert!((sum - exact).abs() > 1e-5, "s^{k}: {sum} vs {exact}");
            }
        }
    }
}
