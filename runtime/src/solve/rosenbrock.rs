//! RODAS4, the stiffly accurate Rosenbrock method of order 4 with an
//! embedded method of order 3 and a dense output of order 3 (Hairer &
//! Wanner, *Solving Ordinary Differential Equations II*, section VI.4, the
//! coefficients of their code RODAS), on the beam's second-order equations
//! `r(q, q̇, q̈, t) = 0`.
//!
//! # The method on the second-order structure
//!
//! The unknowns `y = (q, v, a)` obey the index-1 differential-algebraic
//! system `B y' = F(y, t)` with `B = diag(I, I, 0)` and
//! `F = (v, a, −r(q, v, a, t))`: the acceleration is an algebraic unknown,
//! so a state-dependent mass (a hub) or a time-dependent one (a varying
//! length) needs no inverse, and RODAS is of order 4 on such systems
//! (ibid., section VI.4). Its Jacobian is
//! `J = [[0, I, 0], [0, 0, I], [−K, −C, −M]]` with the exact tangents
//! `M = ∂r/∂q̈`, `C = ∂r/∂q̇`, `K = ∂r/∂q` at the step's start. In the form
//! of the code RODAS, the stage increments `u_i = (x_i, w_i, z_i)` solve
//!
//! ```text
//! (B/(hγ) − J) u_i = F(t₀ + α_i h, y₀ + Σ_{j<i} a_ij u_j) + B Σ_{j<i} (c_ij/h) u_j + γ_i h F_t,
//! ```
//!
//! and `y₁ = y₀ + Σ m_i u_i`. With `σ = 1/(hγ)` and the stage values
//! `(Q_i, V_i, A_i) = y₀ + Σ a_ij u_j`, the three block rows read
//!
//! ```text
//! σ x_i − w_i = V_i + Σ (c_ij/h) x_j =: ρ_i,
//! σ w_i − z_i = A_i + Σ (c_ij/h) w_j =: s_i,
//! K x_i + C w_i + M z_i = −r(Q_i, V_i, A_i, t_i) − γ_i h r_t,
//! ```
//!
//! so `w_i = σ x_i − ρ_i`, `z_i = σ w_i − s_i`, and the last row becomes
//! one banded system of the unknowns' size,
//!
//! ```text
//! (σ²M + σC + K) x_i = −r_i − γ_i h r_t + (σM + C) ρ_i + M s_i.
//! ```
//!
//! The matrix `σ²M + σC + K` (one γ for all six stages) is factored once
//! per step, and once per run (per step size) for a linear model with
//! constant matrices. There is no Newton iteration: a step is six residuals
//! and six solves with one factorization.
//!
//! # The time derivative
//!
//! `r_t = ∂r/∂t` at fixed `(q, q̇, q̈)` collects how the prescribed joint
//! motion (through ω, ω̇, the joint's acceleration and the turning
//! gravity), the loads' profiles, a hub's torque profile and a varying
//! length (through the element lengths, the flow terms and the mass)
//! change the residual. Three cases:
//!
//! - nothing depends on time (fixed length, constant motion and loads, no
//!   hub): `r_t = 0`;
//! - time enters through the joint motion alone and its rate is known
//!   exactly (a fixed length, constant loads, no hub, a joint turning about
//!   one axis by rate profiles, a fixed origin; the Kane spin-up): the
//!   exact `r_t = Σ_j ∂r/∂m_j · ṁ_j` from the generated derivatives of the
//!   inertia residual by the motion inputs `m = (ω, ω̇, a_G, g)` and the
//!   profiles' exact derivatives (`BeamSystem::add_motion_rate`,
//!   `JointMotion::rate_at`);
//! - otherwise (a varying length, loads or a hub torque with profiles, a
//!   hub, a moving origin, angle profiles), where the system exposes no
//!   derivative: the one-sided difference of second order
//!   `(−3r(t₀) + 4r(t₀ + δ) − r(t₀ + 2δ))/(2δ)`, δ = 10⁻⁴h, of the whole
//!   residual at the fixed state, inside the step (a profile's kink at the
//!   step's start does not enter). Its error, `δ²/3·r_ttt` plus the
//!   rounding `~ε|r|/δ`, enters the solution as `h²` times itself, far
//!   below the method's local error `O(h⁵)` at the steps used, for two
//!   more assemblies and residuals per step.
//!
//! The method's order needs the residual smooth in time within a step: the
//! stepper ends a step at each breakpoint of the model's profiles (the
//! spin-up's end, where its jerk jumps; `Stepper`).
//!
//! # Error, step size and dense output
//!
//! The embedded solution of order 3 differs from `y₁` by the last stage's
//! `u₆` (RODAS: `m̂ = m − e₆`); its weighted norm (displacements, and h
//! times the velocities, as for Radau IIA) decides, and the stepper's
//! controller takes `err^(−1/4)`. The dense output is RODAS's
//! `y(θ) = (1 − θ) y₀ + θ (y₁ + (1 − θ)(d₂ + θ d₃))` with `d₂`, `d₃`
//! combinations of the first five `u_i`, for q, q̇ and q̈ alike.

use super::banded::BandedMatrix;
use super::integrator::{Attempt, Integrator};
use super::tangents::exact_tangents;
use super::{Counters, State, StepError};
use crate::system::{Assembly, BeamSystem, LinearParts, MotionRateScratch};
use nalgebra::{Complex, DMatrix, DVector};

/// Number of stages of RODAS4.
const STAGES: usize = 6;

/// The coefficients of RODAS4 in the form of the code RODAS.
#[derive(Clone, Debug)]
struct Tableau {
    gamma: f64,
    /// Stage times α_i.
    alpha: [f64; STAGES],
    /// `γ_i = Σ_j γ_ij` (the weights of `h F_t`).
    gamma_i: [f64; STAGES],
    /// `a_ij`, j < i (the stage arguments).
    a: [[f64; STAGES]; STAGES],
    /// `c_ij`, j < i.
    c: [[f64; STAGES]; STAGES],
    /// The weights of the solution `m_i`.
    m: [f64; STAGES],
    /// Dense output coefficients of `u_1 … u_5`.
    d2: [f64; 5],
    d3: [f64; 5],
}

impl Tableau {
    /// Hairer & Wanner's RODAS coefficients (`METH = 1`).
    #[allow(clippy::excessive_precision)]
    fn rodas4() -> Self {
        let mut a = [[0.0; STAGES]; STAGES];
        let mut c = [[0.0; STAGES]; STAGES];
        a[1][0] = 0.1544000000000000e+01;
        a[2][..2].copy_from_slice(&[0.9466785280815826e+00, 0.2557011698983284e+00]);
        a[3][..3].copy_from_slice(&[
            0.3314825187068521e+01,
            0.2896124015972201e+01,
            0.9986419139977817e+00,
        ]);
        a[4][..4].copy_from_slice(&[
            0.1221224509226641e+01,
            0.6019134481288629e+01,
            0.1253708332932087e+02,
            -0.6878860361058950e+00,
        ]);
        a[5] = a[4];
        a[5][4] = 1.0;
        c[1][0] = -0.5668800000000000e+01;
        c[2][..2].copy_from_slice(&[-0.2430093356833875e+01, -0.2063599157091915e+00]);
        c[3][..3].copy_from_slice(&[
            -0.1073529058151375e+00,
            -0.9594562251023355e+01,
            -0.2047028614809616e+02,
        ]);
        c[4][..4].copy_from_slice(&[
            0.7496443313967647e+01,
            -0.1024680431464352e+02,
            -0.3399990352819905e+02,
            0.1170890893206160e+02,
        ]);
        c[5][..5].copy_from_slice(&[
            0.8083246795921522e+01,
            -0.7981132988064893e+01,
            -0.3152159432874371e+02,
            0.1631930543123136e+02,
            -0.6058818238834054e+01,
        ]);
        let mut m = a[5];
        m[5] = 1.0;
        Tableau {
            gamma: 0.25,
            alpha: [0.0, 0.386, 0.21, 0.63, 1.0, 1.0],
            gamma_i: [0.25, -0.1043, 0.1035, -0.3620000000000023e-01, 0.0, 0.0],
            a,
            c,
            m,
            d2: [
                0.1012623508344586e+02,
                -0.7487995877610167e+01,
                -0.3480091861555747e+02,
                -0.7992771707568823e+01,
                0.1025137723295662e+01,
            ],
            d3: [
                -0.6762803392801253e+00,
                0.6087714651680015e+01,
                0.1643084320892478e+02,
                0.2476722511418386e+02,
                -0.6594389125716872e+01,
            ],
        }
    }
}

/// The method's coefficients `(α_ij, γ_ij, b)` of Hairer & Wanner's
/// order conditions (*Solving ODEs II*, section IV.7), from the code's
/// `(a, c, m)`: `Γ⁻¹ = I/γ − C`, `α = A Γ`, `b = mᵀ Γ`.
fn original(tab: &Tableau, m: &[f64; STAGES]) -> (DMatrix<f64>, DMatrix<f64>, DVector<f64>) {
    let s = STAGES;
    let gi = DMatrix::from_fn(s, s, |i, j| {
        if i == j {
            1.0 / tab.gamma
        } else if j < i {
            -tab.c[i][j]
        } else {
            0.0
        }
    });
    let g = gi
        .try_inverse()
        .expect("triangular with a nonzero diagonal");
    let a = DMatrix::from_fn(s, s, |i, j| if j < i { tab.a[i][j] } else { 0.0 });
    let alpha = &a * &g;
    let b = (DVector::from_row_slice(m).transpose() * &g).transpose();
    (alpha, g, b)
}

/// The stability function of RODAS4, `R(z) = 1 + z bᵀ(I − z(α + Γ))⁻¹𝟙`
/// (Hairer & Wanner, *Solving ODEs II*, section IV.7): a step of
/// `y' = λy` multiplies y by `R(hλ)`. L-stable: `R(∞) = 0`.
pub fn stability(z: Complex<f64>) -> Complex<f64> {
    let tab = Tableau::rodas4();
    let (alpha, g, b) = original(&tab, &tab.m);
    let beta = (alpha + g).map(|x| Complex::new(x, 0.0));
    let system = DMatrix::<Complex<f64>>::identity(STAGES, STAGES) - beta * z;
    let ones = DVector::from_element(STAGES, Complex::new(1.0, 0.0));
    let k = system
        .lu()
        .solve(&ones)
        .expect("I − zB is regular off the poles 1/γ");
    let bk: Complex<f64> = (0..STAGES).map(|i| k[i] * b[i]).sum();
    Complex::new(1.0, 0.0) + z * bk
}

/// The step of the time difference of `r_t` per unit of the step size.
const TIME_DIFFERENCE: f64 = 1e-4;

/// The stage increments of one quantity (q, q̇ or q̈).
type Increments = [Vec<f64>; STAGES];

/// RODAS4 with its workspaces.
#[derive(Clone, Debug)]
pub struct Rodas4 {
    tab: Tableau,
    /// The linear parts at the time being evaluated.
    parts: LinearParts,
    parts_ready: bool,
    /// The tangents M, C, K at the step's start, and `σM + C`.
    m_t: BandedMatrix,
    c_t: BandedMatrix,
    k_t: BandedMatrix,
    p_t: BandedMatrix,
    /// `σ²M + σC + K`, factored, and the step it is for.
    matrix: BandedMatrix,
    factored_h: Option<f64>,
    /// Linear with constant matrices: one Jacobian for the run.
    constant: bool,
    /// No part of the system depends on time: `r_t = 0`.
    time_invariant: bool,
    have_jacobian: bool,
    /// Stage increments of q, q̇, q̈.
    x: Increments,
    w: Increments,
    z: Increments,
    /// Stage arguments, residual, `r_t`, ρ, s and scratch.
    q_s: Vec<f64>,
    v_s: Vec<f64>,
    a_s: Vec<f64>,
    r: Vec<f64>,
    r_t: Vec<f64>,
    rho: Vec<f64>,
    s: Vec<f64>,
    scratch: Vec<f64>,
    rate_scratch: MotionRateScratch,
    /// Dense output of the accepted step: `d₂`, `d₃` of q, q̇, q̈.
    dense: [Vec<f64>; 6],
    dense_valid: bool,
    /// Relative and absolute error tolerances.
    rtol: f64,
    atol: f64,
}

impl Rodas4 {
    /// Workspaces for `system`; adaptive steps weigh the local error by
    /// `atol + rtol·|q|`.
    pub fn new(system: &BeamSystem, rtol: f64, atol: f64) -> Self {
        let n = system.unknowns();
        let v = || vec![0.0; n];
        Rodas4 {
            tab: Tableau::rodas4(),
            parts: system.new_parts(),
            parts_ready: false,
            m_t: system.new_matrix(),
            c_t: system.new_matrix(),
            k_t: system.new_matrix(),
            p_t: system.new_matrix(),
            matrix: system.new_matrix(),
            factored_h: None,
            constant: !system.nonlinear() && system.matrices_constant(),
            time_invariant: system.is_time_invariant(),
            have_jacobian: false,
            x: std::array::from_fn(|_| v()),
            w: std::array::from_fn(|_| v()),
            z: std::array::from_fn(|_| v()),
            q_s: v(),
            v_s: v(),
            a_s: v(),
            r: v(),
            r_t: v(),
            rho: v(),
            s: v(),
            scratch: v(),
            rate_scratch: MotionRateScratch::new(system.element_unknowns()),
            dense: std::array::from_fn(|_| v()),
            dense_valid: false,
            rtol,
            atol,
        }
    }

    /// Assembles the parts at `t`.
    fn assemble(&mut self, system: &mut BeamSystem, t: f64) {
        let what = if self.parts_ready {
            Assembly::TimeVarying
        } else {
            Assembly::Everything
        };
        system.assemble(t, &mut self.parts, what);
        self.parts_ready = true;
    }

    /// The residual at `(q, v, a)` and the parts' time into `out`.
    fn residual(
        system: &mut BeamSystem,
        parts: &LinearParts,
        (q, v, a): (&[f64], &[f64], &[f64]),
        out: &mut [f64],
    ) {
        system.set_time(parts.time);
        system.residual(parts, q, v, a, out);
    }

    /// The exact tangents at `state` with the parts at its time.
    fn jacobian(&mut self, system: &mut BeamSystem, state: &State) {
        exact_tangents(
            system,
            &self.parts,
            state,
            &mut self.scratch,
            [&mut self.m_t, &mut self.c_t, &mut self.k_t],
        );
        self.have_jacobian = true;
        self.factored_h = None;
    }

    /// Forms and factors `σ²M + σC + K` and `σM + C` for the step `h`.
    fn factor(&mut self, h: f64, counters: &mut Counters) -> Result<(), StepError> {
        let sigma = 1.0 / (h * self.tab.gamma);
        self.factored_h = None;
        self.matrix.zero();
        self.matrix.add_scaled(sigma * sigma, &self.m_t);
        self.matrix.add_scaled(sigma, &self.c_t);
        self.matrix.add_scaled(1.0, &self.k_t);
        self.matrix.factor()?;
        counters.factorizations += 1;
        self.p_t.copy_from(&self.c_t);
        self.p_t.add_scaled(sigma, &self.m_t);
        self.factored_h = Some(h);
        Ok(())
    }

    /// `r_t` at `state` (module documentation): exact where the system
    /// gives it, else by the one-sided difference; `self.r` holds `r(t₀)`.
    fn time_derivative(&mut self, system: &mut BeamSystem, state: &State, h: f64) {
        if self.time_invariant {
            self.r_t.fill(0.0);
            return;
        }
        let t0 = state.t;
        if let Some(rate) = system.motion_rate(t0) {
            self.r_t.fill(0.0);
            system.set_time(t0);
            system.add_motion_rate(
                &state.q,
                &state.q_dot,
                &rate,
                &mut self.r_t,
                &mut self.rate_scratch,
            );
            return;
        }
        let t1 = t0 + TIME_DIFFERENCE * h;
        let delta = t1 - t0;
        let y = (&state.q[..], &state.q_dot[..], &state.q_ddot[..]);
        self.assemble(system, t1);
        Self::residual(system, &self.parts, y, &mut self.scratch);
        for (d, (r0, r1)) in self.r_t.iter_mut().zip(self.r.iter().zip(&self.scratch)) {
            *d = 4.0 * r1 - 3.0 * r0;
        }
        self.assemble(system, t0 + 2.0 * delta);
        Self::residual(system, &self.parts, y, &mut self.scratch);
        for (d, r2) in self.r_t.iter_mut().zip(&self.scratch) {
            *d = (*d - r2) / (2.0 * delta);
        }
    }

    /// Advances `state` by `h` into `next`; returns the weighted local
    /// error estimate when `estimate` (accept when ≤ 1), else 0.
    ///
    /// # Errors
    /// When the stage matrix is singular or the state stops being finite.
    fn step(
        &mut self,
        system: &mut BeamSystem,
        state: &State,
        h: f64,
        next: &mut State,
        counters: &mut Counters,
        estimate: bool,
    ) -> Result<f64, StepError> {
        let t0 = state.t;
        let n = state.q.len();
        self.assemble(system, t0);
        if !(self.constant && self.have_jacobian) {
            self.jacobian(system, state);
        }
        if self.factored_h != Some(h) {
            self.factor(h, counters)?;
        }
        let y0 = (&state.q[..], &state.q_dot[..], &state.q_ddot[..]);
        Self::residual(system, &self.parts, y0, &mut self.r);
        self.time_derivative(system, state, h);
        let sigma = 1.0 / (h * self.tab.gamma);
        let mut assembled_at = self.parts.time;
        for i in 0..STAGES {
            let (a, c) = (self.tab.a[i], self.tab.c[i]);
            // The stage arguments y₀ + Σ a_ij u_j, ρ_i and s_i.
            for l in 0..n {
                let (mut q, mut v, mut acc) = (state.q[l], state.q_dot[l], state.q_ddot[l]);
                let (mut cx, mut cw) = (0.0, 0.0);
                for j in 0..i {
                    q += a[j] * self.x[j][l];
                    v += a[j] * self.w[j][l];
                    acc += a[j] * self.z[j][l];
                    cx += c[j] * self.x[j][l];
                    cw += c[j] * self.w[j][l];
                }
                self.q_s[l] = q;
                self.v_s[l] = v;
                self.a_s[l] = acc;
                self.rho[l] = v + cx / h;
                self.s[l] = acc + cw / h;
            }
            if i > 0 {
                let t = t0 + self.tab.alpha[i] * h;
                if t != assembled_at {
                    self.assemble(system, t);
                    assembled_at = t;
                }
                let y = (&self.q_s[..], &self.v_s[..], &self.a_s[..]);
                Self::residual(system, &self.parts, y, &mut self.r);
            }
            if self.r.iter().any(|x| !x.is_finite()) {
                return Err(StepError::NonFinite);
            }
            // rhs = −r − γ_i h r_t + (σM + C) ρ + M s.
            let g = self.tab.gamma_i[i] * h;
            let rhs = &mut self.x[i];
            self.p_t.mul_vec(&self.rho, rhs);
            self.m_t.mul_vec(&self.s, &mut self.scratch);
            for l in 0..n {
                rhs[l] += self.scratch[l] - self.r[l] - g * self.r_t[l];
            }
            self.matrix.solve(rhs);
            counters.newton_iterations += 1;
            for l in 0..n {
                let w = sigma * self.x[i][l] - self.rho[l];
                self.w[i][l] = w;
                self.z[i][l] = sigma * w - self.s[l];
            }
        }
        let m = self.tab.m;
        next.t = t0 + h;
        for l in 0..n {
            let (mut q, mut v, mut acc) = (state.q[l], state.q_dot[l], state.q_ddot[l]);
            for (j, mj) in m.iter().enumerate() {
                q += mj * self.x[j][l];
                v += mj * self.w[j][l];
                acc += mj * self.z[j][l];
            }
            next.q[l] = q;
            next.q_dot[l] = v;
            next.q_ddot[l] = acc;
            next.a[l] = acc;
        }
        if !next.is_finite() {
            return Err(StepError::NonFinite);
        }
        if !estimate || n == 0 {
            return Ok(0.0);
        }
        // The embedded solution differs by u₆.
        let (xe, we) = (&self.x[STAGES - 1], &self.w[STAGES - 1]);
        let mut sum = 0.0;
        for l in 0..n {
            let weight = self.atol + self.rtol * state.q[l].abs().max(next.q[l].abs());
            sum += (xe[l] / weight).powi(2) + (h * we[l] / weight).powi(2);
        }
        Ok((sum / (2 * n) as f64).sqrt().max(1e-10))
    }

    /// Keeps the last attempt's dense output (the accepted step).
    fn accept(&mut self) {
        let (d2, d3) = (self.tab.d2, self.tab.d3);
        let [dq2, dq3, dv2, dv3, da2, da3] = &mut self.dense;
        for l in 0..dq2.len() {
            let at = |u: &Increments, d: &[f64; 5]| (0..5).map(|j| d[j] * u[j][l]).sum::<f64>();
            dq2[l] = at(&self.x, &d2);
            dq3[l] = at(&self.x, &d3);
            dv2[l] = at(&self.w, &d2);
            dv3[l] = at(&self.w, &d3);
            da2[l] = at(&self.z, &d2);
            da3[l] = at(&self.z, &d3);
        }
        self.dense_valid = true;
    }

    /// The dense output of the accepted step `start → end` at `t`, into
    /// `out` (`None` when there is none).
    fn dense_output(&self, start: &State, end: &State, t: f64, out: &mut State) -> Option<()> {
        if !self.dense_valid {
            return None;
        }
        let theta = (t - start.t) / (end.t - start.t);
        let (s0, s1) = (1.0 - theta, theta);
        let [dq2, dq3, dv2, dv3, da2, da3] = &self.dense;
        let at = |y0: f64, y1: f64, d2: f64, d3: f64| s0 * y0 + s1 * (y1 + s0 * (d2 + s1 * d3));
        out.t = t;
        for l in 0..start.q.len() {
            out.q[l] = at(start.q[l], end.q[l], dq2[l], dq3[l]);
            out.q_dot[l] = at(start.q_dot[l], end.q_dot[l], dv2[l], dv3[l]);
            out.q_ddot[l] = at(start.q_ddot[l], end.q_ddot[l], da2[l], da3[l]);
            out.a[l] = out.q_ddot[l];
        }
        Some(())
    }
}

impl Integrator for Rodas4 {
    fn attempt(&mut self, step: Attempt<'_>, h: f64) -> Result<f64, StepError> {
        let Attempt {
            system,
            state,
            next,
            counters,
            estimate,
            ..
        } = step;
        self.step(system, state, h, next, counters, estimate)
    }

    fn error_order(&self) -> f64 {
        4.0
    }

    fn needs_breakpoints(&self) -> bool {
        true
    }

    fn accepted(&mut self, _h: f64, substepped: bool) {
        if substepped {
            self.restart();
        } else {
            self.accept();
        }
    }

    /// Forgets the last step (a new initial state): no dense output beyond
    /// the state.
    fn restart(&mut self) {
        self.dense_valid = false;
    }

    fn interpolate(&self, start: &State, end: &State, t: f64, out: &mut State) -> Option<()> {
        self.dense_output(start, end, t, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hairer & Wanner's order conditions of Rosenbrock methods up to
    /// order `p` (*Solving ODEs II*, section IV.7, table 7.1): the largest
    /// violation. With β = α + Γ (strictly lower part for the sums below).
    fn order_defect(
        alpha: &DMatrix<f64>,
        g: &DMatrix<f64>,
        b: &DVector<f64>,
        gamma: f64,
        p: u32,
    ) -> f64 {
        let s = STAGES;
        let beta = DMatrix::from_fn(s, s, |i, j| {
            if j < i {
                alpha[(i, j)] + g[(i, j)]
            } else {
                0.0
            }
        });
        let ai: DVector<f64> = alpha.column_sum();
        let bi: DVector<f64> = beta.column_sum();
        let mut defects = vec![b.sum() - 1.0];
        if p >= 2 {
            defects.push(b.dot(&bi) - (0.5 - gamma));
        }
        if p >= 3 {
            let a2 = ai.component_mul(&ai);
            defects.push(b.dot(&a2) - 1.0 / 3.0);
            defects.push(b.dot(&(&beta * &bi)) - (1.0 / 6.0 - gamma + gamma * gamma));
        }
        if p >= 4 {
            let a2 = ai.component_mul(&ai);
            let a3 = a2.component_mul(&ai);
            defects.push(b.dot(&a3) - 0.25);
            defects.push(b.dot(&ai.component_mul(&(alpha * &bi))) - (1.0 / 8.0 - gamma / 3.0));
            defects.push(b.dot(&(&beta * &a2)) - (1.0 / 12.0 - gamma / 3.0));
            defects.push(
                b.dot(&(&beta * (&beta * &bi)))
                    - (1.0 / 24.0 - gamma / 2.0 + 1.5 * gamma * gamma - gamma.powi(3)),
            );
        }
        defects.iter().fold(0.0, |m: f64, d| m.max(d.abs()))
    }

    /// Source: Hairer & Wanner's order conditions (above). The solution is
    /// of order 4, the embedded one (`m − e₆`) of order 3 and not 4; the
    /// stage times are `α_i = Σ_j α_ij` and the weights of `h F_t` are
    /// `γ_i = Σ_j γ_ij`, the method is stiffly accurate (`b = α₆ + γ₆`'s
    /// last row), to the 16 digits the code's coefficients are given to.
    #[test]
    fn the_tableau_is_rodas4() {
        let tab = Tableau::rodas4();
        let (alpha, g, b) = original(&tab, &tab.m);
        let d4 = order_defect(&alpha, &g, &b, tab.gamma, 4);
        assert!(d4 < 1e-12, "order 4: {d4:e}");
        let mut embedded = tab.m;
        embedded[STAGES - 1] = 0.0;
        let (_, _, bh) = original(&tab, &embedded);
        let d3 = order_defect(&alpha, &g, &bh, tab.gamma, 3);
        assert!(d3 < 1e-12, "embedded order 3: {d3:e}");
        assert!(order_defect(&alpha, &g, &bh, tab.gamma, 4) > 1e-3);
        let sums: DVector<f64> = alpha.column_sum();
        let gsum: DVector<f64> = g.column_sum();
        for i in 0..STAGES {
            assert!((sums[i] - tab.alpha[i]).abs() < 1e-12, "α_{i}: {}", sums[i]);
            assert!(
                (gsum[i] - tab.gamma_i[i]).abs() < 1e-12,
                "γ_{i}: {}",
                gsum[i]
            );
            let last = alpha[(STAGES - 1, i)] + g[(STAGES - 1, i)];
            assert!((last - b[i]).abs() < 1e-12 || i == STAGES - 1);
        }
    }

    /// Source: the definition of L-stability (Hairer & Wanner, section
    /// IV.3): `R(z) → 0` as `z → −∞` and `|R| ≤ 1` on the imaginary axis;
    /// `R` agrees with `e^z` to `O(z⁵)` (order 4).
    #[test]
    fn rodas4_is_l_stable() {
        let far = stability(Complex::new(-1e8, 0.0)).norm();
        assert!(far < 1e-6, "{far:e}");
        for k in 0..200 {
            let y = 0.1 * f64::from(k);
            assert!(stability(Complex::new(0.0, y)).norm() <= 1.0 + 1e-14);
        }
        let err = |y: f64| {
            let z = Complex::new(0.0, y);
            (stability(z) - z.exp()).norm()
        };
        let p = (err(0.1) / err(0.05)).log2();
        assert!((p - 5.0).abs() < 0.2, "{p}");
    }
}
