//! Radau IIA of order 5 (three stages; Hairer & Wanner, *Solving Ordinary
//! Differential Equations II*, section IV.8, and their code RADAU5) on the
//! beam's second-order equations `r(q, q̇, q̈, t) = 0`.
//!
//! # The stage system on the second-order structure
//!
//! Applied to `y = (q, v)`, `y' = (v, a)`, the collocation method of the
//! nodes `c = ((4 − √6)/10, (4 + √6)/10, 1)` with stage accelerations
//! `A_j` (the unknowns) has stage velocities and displacements
//!
//! ```text
//! V_i = v₀ + h Σ_j a_ij A_j,   Q_i = q₀ + c_i h v₀ + h² Σ_j (a²)_ij A_j,
//! ```
//!
//! and the stage equations are the beam's own residual at the stage times,
//! `r(Q_i, V_i, A_i, t₀ + c_i h) = 0`: no inverse of the mass matrix, so a
//! state-dependent mass (a hub) is as welcome as a constant one. Simplified
//! Newton freezes `M = ∂r/∂q̈`, `C = ∂r/∂q̇`, `K = ∂r/∂q` (exact tangents at
//! one state) and solves `(I⊗M + h a⊗C + h² a²⊗K) ΔA = −r`. Multiplying by
//! `(h a)⁻²` and changing to `ΔA = (T⊗I) ΔW`, where `T⁻¹ a⁻¹ T =
//! diag(γ, [[α, −β], [β, α]])`, splits it into
//!
//! ```text
//! (σ²M + σC + K) ΔW₁ = −σ² R₁,              σ = γ/h (real),
//! (σ²M + σC + K) (ΔW₂ + iΔW₃) = −σ² (R₂ + iR₃),  σ = (α + iβ)/h (complex),
//! ```
//!
//! with `R = (T⁻¹⊗I) r`: one real and one complex banded matrix of the form
//! `σ²M + σC + K`, the complex one solved in its real form
//! ([`ComplexBandedMatrix`]). Both are factored once per Jacobian and step
//! size and reused across iterations and steps (RADAU5's rules: a new
//! Jacobian only when the last step's contraction θ exceeded 10⁻³ or a step
//! failed, a new factorization only when the step changes by more than 20 %
//! up or any amount down).
//!
//! # Convergence, error, step size
//!
//! Newton stops when `θ/(1 − θ)·‖ΔZ‖ ≤ κ` (θ the contraction rate of
//! successive corrections, ‖ΔZ‖ the weighted norm of the stage
//! displacement corrections and h times the velocity corrections,
//! κ = max(10ε/rtol′, min(0.03, √rtol′))) and gives up when θ ≥ 0.99 or the
//! rate predicts no convergence within the iterations left. The tolerance is
//! RADAU5's transformation of the user's: `rtol′ = 0.1·tol^(2/3)`,
//! `atol′ = rtol′·L`. The local error is RADAU5's embedded estimate of
//! order 3 filtered by the real stage matrix, `(σB − J)⁻¹(f(y₀) +
//! B Σ e_i Z_i/h)` with `B = diag(I, M)`, `J = [[0, I], [−K, −C]]`,
//! reduced to one banded solve: `(σ²M + σC + K) x_q = c_v + (σM + C) c_q`,
//! `x_v = σ x_q − c_q`. Its weighted norm (displacements, and h times the
//! velocities) decides, and the next step is `h·(0.9…)·err^(−1/4)`, within
//! ×8 and ÷5.
//!
//! # Dense output and predictor
//!
//! The collocation polynomial of the accepted step: `a(t₀ + θh) = Σ ℓ_j(θ)
//! A_j` (ℓ_j the Lagrange basis on c), integrated exactly once for v and
//! twice for q, so that q̇ = v along it and it meets the step's end (the
//! simplifying condition D(1) of Radau IIA). Extrapolated beyond the step,
//! it predicts the next step's stage accelerations.

use super::banded::BandedMatrix;
use super::complex_banded::ComplexBandedMatrix;
use super::integrator::{Attempt, Integrator};
use super::tangents::exact_tangents;
use super::{Counters, STALL_ITERATIONS, State, StepError};
use crate::system::{Assembly, BeamSystem, LinearParts};
use nalgebra::{Complex, Matrix3, Vector3};

/// The Radau IIA tableau and its transformation.
#[derive(Clone, Debug)]
struct Tableau {
    c: [f64; 3],
    a: [[f64; 3]; 3],
    /// `a²`.
    a2: [[f64; 3]; 3],
    /// The eigenvalues of `a⁻¹`: γ real, α ± iβ.
    gamma: f64,
    alpha: f64,
    beta: f64,
    /// `T` and `T⁻¹`.
    t: [[f64; 3]; 3],
    ti: [[f64; 3]; 3],
    /// The error estimate's weights of the stage increments, `e_i`.
    e: [f64; 3],
    /// Monomial coefficients of the Lagrange basis on c:
    /// `ℓ_j(θ) = p[j][0] + p[j][1] θ + p[j][2] θ²`.
    p: [[f64; 3]; 3],
}

fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

impl Tableau {
    fn new() -> Self {
        let s6 = 6f64.sqrt();
        let c = [(4.0 - s6) / 10.0, (4.0 + s6) / 10.0, 1.0];
        let a = Matrix3::new(
            (88.0 - 7.0 * s6) / 360.0,
            (296.0 - 169.0 * s6) / 1800.0,
            (-2.0 + 3.0 * s6) / 225.0,
            (296.0 + 169.0 * s6) / 1800.0,
            (88.0 + 7.0 * s6) / 360.0,
            (-2.0 - 3.0 * s6) / 225.0,
            (16.0 - s6) / 36.0,
            (16.0 + s6) / 36.0,
            1.0 / 9.0,
        );
        // Eigenvalues of a⁻¹ in closed form (RADAU5).
        let (c81, c9) = (81f64.cbrt(), 9f64.cbrt());
        let u1 = (6.0 + c81 - c9) / 30.0;
        let (alph, beta) = ((12.0 - c81 + c9) / 60.0, (c81 + c9) * 3f64.sqrt() / 60.0);
        let cno = alph * alph + beta * beta;
        let (gamma, alpha, beta) = (1.0 / u1, alph / cno, beta / cno);
        let inv = a.try_inverse().expect("the Radau IIA matrix is regular");
        // Null vectors of a⁻¹ − λI: the cross product of two of its rows.
        let real = {
            let m = inv - Matrix3::identity() * gamma;
            let v = m.row(0).transpose().cross(&m.row(1).transpose());
            v / v.norm()
        };
        let mu = Complex::new(alpha, -beta);
        let mc = inv.map(|x| Complex::new(x, 0.0)) - Matrix3::identity() * mu;
        let (r0, r1) = (mc.row(0), mc.row(1));
        let cross = Vector3::new(
            r0[1] * r1[2] - r0[2] * r1[1],
            r0[2] * r1[0] - r0[0] * r1[2],
            r0[0] * r1[1] - r0[1] * r1[0],
        );
        let t = Matrix3::from_columns(&[real, cross.map(|z| z.re), cross.map(|z| z.im)]);
        let ti = t.try_inverse().expect("the eigenvectors are independent");
        let a2 = a * a;
        // ℓ_j: solve the Vandermonde system V p_j = e_j.
        let v = Matrix3::from_fn(|i, k| c[i].powi(k as i32));
        let vi = v.try_inverse().expect("distinct nodes");
        let p = std::array::from_fn(|j| std::array::from_fn(|k| vi[(k, j)]));
        Tableau {
            c,
            a: rows(&a),
            a2: rows(&a2),
            gamma,
            alpha,
            beta,
            t: rows(&t),
            ti: rows(&ti),
            e: [
                -(13.0 + 7.0 * s6) / 3.0,
                (-13.0 + 7.0 * s6) / 3.0,
                -1.0 / 3.0,
            ],
            p,
        }
    }

    /// `(ℓ_j(θ), ∫₀^θ ℓ_j, ∫₀^θ ∫₀^s ℓ_j)` for j = 1, 2, 3.
    fn basis(&self, theta: f64) -> [[f64; 3]; 3] {
        let (t2, t3, t4) = (theta * theta, theta.powi(3), theta.powi(4));
        std::array::from_fn(|j| {
            let p = self.p[j];
            [
                p[0] + p[1] * theta + p[2] * t2,
                p[0] * theta + p[1] * t2 / 2.0 + p[2] * t3 / 3.0,
                p[0] * t2 / 2.0 + p[1] * t3 / 6.0 + p[2] * t4 / 12.0,
            ]
        })
    }
}

/// The contraction rate below which the Jacobian (and with an unchanged
/// step its factorization) is kept for the next step. RADAU5's parameter
/// THET, whose documented range is 0.001 (cheap Jacobians) to 0.1 (costly
/// ones): here a new Jacobian means two new factorizations, the complex one
/// of twice the size. Measured on the Kane spin-up (12 elements, h = 0.1 s,
/// a record every 0.1 s): 0.001 refactors at 274 of 300 steps, 27.7 ms;
/// 0.1 at 45, 21.9 ms, 12 % more Newton iterations, the same error
/// (2.6e-6 and 2.8e-6 of the peak tip deflection).
const KEEP_JACOBIAN: f64 = 0.1;
/// The step changes by at most ×[`MAX_GROWTH`] and ÷5 in one step.
const MAX_GROWTH: f64 = 8.0;
/// A new step within `[1, 1.2]` times the last keeps the factorization.
const KEEP_STEP: (f64, f64) = (1.0, 1.2);

/// The tolerances of [`Radau5::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadauTolerances {
    /// The local error tolerance of adaptive steps (relative).
    pub tolerance: f64,
    /// The Newton tolerance of fixed steps (relative).
    pub newton_tolerance: f64,
    /// Length scale of the absolute tolerances, m.
    pub scale: f64,
    /// Whether the step adapts.
    pub adaptive: bool,
}

/// Newton iterations per adaptive step: RADAU5's default is 7; measured on
/// the Kane spin-up, 10 halves the steps rejected for slow convergence
/// (79 → 53 of about 170 at tolerance 1e-8) at no cost in iterations.
pub const ADAPTIVE_ITERATIONS: usize = 10;

/// The accepted step the dense output and the predictor read.
#[derive(Clone, Debug)]
struct Accepted {
    acc: [Vec<f64>; 3],
    h: f64,
    valid: bool,
}

/// Radau IIA (order 5) with its workspaces.
#[derive(Clone, Debug)]
pub struct Radau5 {
    tab: Tableau,
    /// The linear parts at the three stage times.
    stages: [LinearParts; 3],
    stages_ready: bool,
    /// The frozen tangents M, C, K.
    m_t: BandedMatrix,
    c_t: BandedMatrix,
    k_t: BandedMatrix,
    have_jacobian: bool,
    /// Whether the next attempt must compute a new Jacobian.
    jacobian_stale: bool,
    /// Whether the Jacobian was computed for the current attempt's start.
    jacobian_fresh: bool,
    real: BandedMatrix,
    complex: ComplexBandedMatrix,
    factored_h: Option<f64>,
    /// Stage accelerations, displacements, velocities and residuals.
    acc: [Vec<f64>; 3],
    q_s: [Vec<f64>; 3],
    v_s: [Vec<f64>; 3],
    r_s: [Vec<f64>; 3],
    /// Transformed corrections, and scratch.
    w: [Vec<f64>; 3],
    scratch: Vec<f64>,
    scratch2: Vec<f64>,
    accepted: Accepted,
    /// `θ/(1 − θ)` carried between steps (RADAU5's FACCON).
    faccon: f64,
    /// The last attempt's contraction rate and iterations.
    theta: f64,
    iterations: usize,
    max_iterations: usize,
    /// Relative and absolute tolerance (RADAU5's transformed ones) and the
    /// Newton bound κ.
    rtol: f64,
    atol: f64,
    kappa: f64,
    adaptive: bool,
}

impl Radau5 {
    /// Workspaces for `system`. Adaptive steps (`tolerance`, relative;
    /// absolute `tolerance·scale`) take RADAU5's transformed tolerance for
    /// the error and the Newton bound κ; fixed steps iterate until the
    /// estimated remaining correction is within `newton_tolerance` (relative;
    /// absolute `newton_tolerance·scale`), κ = 1. At most `max_iterations`
    /// Newton iterations per step.
    pub fn new(system: &BeamSystem, tolerances: RadauTolerances, max_iterations: usize) -> Self {
        let n = system.unknowns();
        let v = || vec![0.0; n];
        let RadauTolerances {
            tolerance,
            newton_tolerance,
            scale,
            adaptive,
        } = tolerances;
        let (rtol, kappa) = if adaptive {
            let rtol = 0.1 * tolerance.powf(2.0 / 3.0);
            (
                rtol,
                (10.0 * f64::EPSILON / rtol).max(0.03f64.min(rtol.sqrt())),
            )
        } else {
            (newton_tolerance, 1.0)
        };
        let real = system.new_matrix();
        Radau5 {
            tab: Tableau::new(),
            stages: std::array::from_fn(|_| system.new_parts()),
            stages_ready: false,
            m_t: system.new_matrix(),
            c_t: system.new_matrix(),
            k_t: system.new_matrix(),
            have_jacobian: false,
            jacobian_stale: true,
            jacobian_fresh: false,
            complex: ComplexBandedMatrix::like(&real),
            real,
            factored_h: None,
            acc: std::array::from_fn(|_| v()),
            q_s: std::array::from_fn(|_| v()),
            v_s: std::array::from_fn(|_| v()),
            r_s: std::array::from_fn(|_| v()),
            w: std::array::from_fn(|_| v()),
            scratch: v(),
            scratch2: v(),
            accepted: Accepted {
                acc: std::array::from_fn(|_| v()),
                h: 0.0,
                valid: false,
            },
            faccon: 1.0,
            theta: 1.0,
            iterations: 0,
            max_iterations: max_iterations.max(1),
            rtol,
            atol: rtol * scale,
            kappa,
            adaptive,
        }
    }

    /// The frozen tangents at `state`, the system at the time of the last
    /// stage (its parts `self.stages[2]`).
    fn jacobian(&mut self, system: &mut BeamSystem, state: &State) {
        exact_tangents(
            system,
            &self.stages[2],
            state,
            &mut self.scratch,
            [&mut self.m_t, &mut self.c_t, &mut self.k_t],
        );
        self.have_jacobian = true;
        self.jacobian_stale = false;
        self.jacobian_fresh = true;
        self.factored_h = None;
    }

    /// Factors the real and the complex stage matrix for the step `h`.
    fn factor(&mut self, h: f64, counters: &mut Counters) -> Result<(), StepError> {
        let tab = &self.tab;
        let sr = tab.gamma / h;
        self.real.zero();
        self.real.add_scaled(sr * sr, &self.m_t);
        self.real.add_scaled(sr, &self.c_t);
        self.real.add_scaled(1.0, &self.k_t);
        self.factored_h = None;
        self.real.factor()?;
        let sc = Complex::new(tab.alpha, tab.beta) / h;
        self.complex.assemble(&[
            (sc * sc, &self.m_t),
            (sc, &self.c_t),
            (Complex::new(1.0, 0.0), &self.k_t),
        ]);
        self.complex.factor()?;
        counters.factorizations += 2;
        self.factored_h = Some(h);
        Ok(())
    }

    /// The stage displacements and velocities of the stage accelerations.
    fn stage_states(&mut self, state: &State, h: f64) {
        let tab = &self.tab;
        for i in 0..3 {
            let (a, a2, c) = (tab.a[i], tab.a2[i], tab.c[i]);
            let (q_s, v_s) = (&mut self.q_s[i], &mut self.v_s[i]);
            for l in 0..state.q.len() {
                let (x0, x1, x2) = (self.acc[0][l], self.acc[1][l], self.acc[2][l]);
                v_s[l] = state.q_dot[l] + h * (a[0] * x0 + a[1] * x1 + a[2] * x2);
                q_s[l] = state.q[l]
                    + c * h * state.q_dot[l]
                    + h * h * (a2[0] * x0 + a2[1] * x1 + a2[2] * x2);
            }
        }
    }

    /// Advances `state` by `h` into `next`; returns the weighted local
    /// error estimate when `estimate` (accept when ≤ 1), else 0.
    ///
    /// # Errors
    /// When Newton diverges, is predicted not to converge in the iterations
    /// allowed, a stage matrix is singular or the state stops being finite.
    #[allow(clippy::too_many_arguments)]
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
        let c = self.tab.c;
        for (i, parts) in self.stages.iter_mut().enumerate() {
            let what = if self.stages_ready {
                Assembly::TimeVarying
            } else {
                Assembly::Everything
            };
            system.assemble(t0 + c[i] * h, parts, what);
        }
        self.stages_ready = true;
        self.jacobian_fresh = false;
        if self.jacobian_stale || !self.have_jacobian {
            self.jacobian(system, state);
        }
        if self.factored_h != Some(h) {
            self.factor(h, counters)?;
        }
        self.predict(state, h);
        // RADAU5 trusts the last step's contraction for a first iteration
        // (`faccon^0.8`); without error control (fixed steps) nothing would
        // catch a first iteration accepted too early, so there it counts
        // as not contracting.
        self.faccon = if self.adaptive {
            self.faccon.max(f64::EPSILON).powf(0.8)
        } else {
            1.0
        };
        let faccon = self.faccon;
        if let Err(e) = self.newton(system, state, h, counters) {
            // A Jacobian of an earlier state gets one more chance, fresh.
            if self.jacobian_fresh || !matches!(e, StepError::NoConvergence { .. }) {
                return Err(e);
            }
            self.jacobian(system, state);
            self.factor(h, counters)?;
            self.predict(state, h);
            self.faccon = faccon;
            self.newton(system, state, h, counters)?;
        }
        self.stage_states(state, h);
        next.t = t0 + h;
        next.q.copy_from_slice(&self.q_s[2]);
        next.q_dot.copy_from_slice(&self.v_s[2]);
        next.q_ddot.copy_from_slice(&self.acc[2]);
        next.a.copy_from_slice(&self.acc[2]);
        if !next.is_finite() {
            return Err(StepError::NonFinite);
        }
        if !estimate {
            return Ok(0.0);
        }
        Ok(self.error_estimate(state, next, h))
    }

    /// The predictor: the last step's collocation polynomial extrapolated,
    /// or the current acceleration.
    fn predict(&mut self, state: &State, h: f64) {
        let (n, c) = (state.q.len(), self.tab.c);
        if self.accepted.valid {
            for i in 0..3 {
                let b = self.tab.basis(1.0 + c[i] * h / self.accepted.h);
                for l in 0..n {
                    self.acc[i][l] = (0..3).map(|j| b[j][0] * self.accepted.acc[j][l]).sum();
                }
            }
        } else {
            for acc in &mut self.acc {
                acc.copy_from_slice(&state.q_ddot);
            }
        }
    }

    /// Simplified Newton on the stage accelerations (module documentation).
    fn newton(
        &mut self,
        system: &mut BeamSystem,
        state: &State,
        h: f64,
        counters: &mut Counters,
    ) -> Result<(), StepError> {
        let (n, t0, c) = (state.q.len(), state.t, self.tab.c);
        // One iteration measures no contraction: RADAU5 counts it as the
        // bound that keeps the Jacobian.
        self.theta = KEEP_JACOBIAN.min(1e-3);
        let mut ratio_before = 0.0;
        let (gamma, alpha, beta) = (self.tab.gamma, self.tab.alpha, self.tab.beta);
        let sr2 = (gamma / h).powi(2);
        let sc2 = (Complex::new(alpha, beta) / h).powi(2);
        let mut previous = 0.0;
        let mut converged = false;
        // The last scaled corrections, for an honest failure message.
        let mut recent = [0.0f64; STALL_ITERATIONS];
        for k in 0..self.max_iterations {
            self.stage_states(state, h);
            for i in 0..3 {
                system.set_time(t0 + c[i] * h);
                system.residual(
                    &self.stages[i],
                    &self.q_s[i],
                    &self.v_s[i],
                    &self.acc[i],
                    &mut self.r_s[i],
                );
            }
            if self.r_s.iter().flatten().any(|x| !x.is_finite()) {
                return Err(StepError::NonFinite);
            }
            // R = (T⁻¹ ⊗ I) r, scaled by −σ².
            let ti = self.tab.ti;
            for l in 0..n {
                let r = [self.r_s[0][l], self.r_s[1][l], self.r_s[2][l]];
                let t = |k: usize| ti[k][0] * r[0] + ti[k][1] * r[1] + ti[k][2] * r[2];
                let (r1, r2, r3) = (t(0), t(1), t(2));
                self.w[0][l] = -sr2 * r1;
                self.w[1][l] = -(sc2.re * r2 - sc2.im * r3);
                self.w[2][l] = -(sc2.im * r2 + sc2.re * r3);
            }
            self.real.solve(&mut self.w[0]);
            let [_, w1, w2] = &mut self.w;
            self.complex.solve(w1, w2);
            counters.newton_iterations += 1;
            // ΔA = (T ⊗ I) ΔW; the norm of the stage displacement
            // corrections and h times the velocity ones.
            let (t, a, a2) = (self.tab.t, self.tab.a, self.tab.a2);
            let mut sum = 0.0;
            for l in 0..n {
                let dw = [self.w[0][l], self.w[1][l], self.w[2][l]];
                let da: [f64; 3] =
                    std::array::from_fn(|i| t[i][0] * dw[0] + t[i][1] * dw[1] + t[i][2] * dw[2]);
                let weight = self.atol + self.rtol * state.q[l].abs();
                for i in 0..3 {
                    self.acc[i][l] += da[i];
                    let dq = h * h * (a2[i][0] * da[0] + a2[i][1] * da[1] + a2[i][2] * da[2]);
                    let dv = h * h * (a[i][0] * da[0] + a[i][1] * da[1] + a[i][2] * da[2]);
                    sum += (dq / weight).powi(2) + (dv / weight).powi(2);
                }
            }
            let norm = if n == 0 {
                0.0
            } else {
                (sum / (6 * n) as f64).sqrt()
            };
            if !norm.is_finite() {
                return Err(StepError::NonFinite);
            }
            self.iterations = k + 1;
            recent[k % STALL_ITERATIONS] = norm / self.kappa;
            if k > 0 {
                let ratio = norm / previous;
                // From the third iteration on, the geometric mean of the
                // last two contraction rates (RADAU5).
                self.theta = if k == 1 {
                    ratio
                } else {
                    (ratio * ratio_before).sqrt()
                };
                ratio_before = ratio;
                let fail = |iterations| StepError::NoConvergence {
                    iterations,
                    correction: norm / self.kappa,
                    recent: norm / self.kappa,
                };
                if self.theta >= 0.99 {
                    return Err(fail(k + 1));
                }
                self.faccon = self.theta / (1.0 - self.theta);
                let left = self.max_iterations - 1 - k;
                // Predicted too slow: only where a smaller step can follow.
                if self.adaptive
                    && left > 0
                    && self.faccon * norm * self.theta.powi(left as i32) / self.kappa >= 1.0
                {
                    return Err(fail(k + 1));
                }
            }
            previous = norm.max(f64::EPSILON);
            if self.faccon * norm <= self.kappa {
                converged = true;
                break;
            }
        }
        if !converged {
            // The last correction reached (a non-finite one returned
            // NonFinite above), and the largest of the last few.
            return Err(StepError::NoConvergence {
                iterations: self.iterations,
                correction: previous / self.kappa,
                recent: recent.iter().fold(0.0, |m: f64, x| m.max(*x)),
            });
        }
        Ok(())
    }

    /// RADAU5's filtered embedded error estimate (module documentation).
    fn error_estimate(&mut self, state: &State, next: &State, h: f64) -> f64 {
        let n = state.q.len();
        if n == 0 {
            return 0.0;
        }
        let e = self.tab.e;
        let sr = self.tab.gamma / h;
        // c_q = Σ e_i Zq_i / h + v₀ into scratch, F2v + a₀ into scratch2.
        for l in 0..n {
            let zq = |i: usize| self.q_s[i][l] - state.q[l];
            let zv = |i: usize| self.v_s[i][l] - state.q_dot[l];
            self.scratch[l] = (e[0] * zq(0) + e[1] * zq(1) + e[2] * zq(2)) / h + state.q_dot[l];
            self.scratch2[l] = (e[0] * zv(0) + e[1] * zv(1) + e[2] * zv(2)) / h + state.q_ddot[l];
        }
        // rhs = M (F2v + a₀) + (σM + C) c_q.
        let [rhs, tmp, _] = &mut self.w;
        self.m_t.mul_vec(&self.scratch2, rhs);
        self.m_t.mul_vec(&self.scratch, tmp);
        for l in 0..n {
            rhs[l] += sr * tmp[l];
        }
        self.c_t.mul_vec(&self.scratch, tmp);
        for l in 0..n {
            rhs[l] += tmp[l];
        }
        self.real.solve(rhs);
        let mut sum = 0.0;
        for l in 0..n {
            let xq = rhs[l];
            let xv = sr * xq - self.scratch[l];
            let weight = self.atol + self.rtol * state.q[l].abs().max(next.q[l].abs());
            sum += (xq / weight).powi(2) + (h * xv / weight).powi(2);
        }
        (sum / (2 * n) as f64).sqrt().max(1e-10)
    }

    /// The step after an attempt of `h` with error `error` (accepted when
    /// ≤ 1), RADAU5's controller: `h·fac·err^(−1/4)` with fac = 0.9 less
    /// for many Newton iterations, within ×8 and ÷5; an accepted step whose
    /// successor would be 1 to 1.2 times as large keeps its size (and its
    /// factorization). Also settles whether the next step needs a new
    /// Jacobian.
    fn next_step(&mut self, h: f64, error: f64, accepted: bool) -> f64 {
        let nit = self.max_iterations as f64;
        let fac = 0.9f64.min(0.9 * (1.0 + 2.0 * nit) / (self.iterations as f64 + 2.0 * nit));
        let quot = (1.0 / MAX_GROWTH).max(5f64.min(error.powf(0.25) / fac));
        let proposal = h / quot;
        if accepted {
            let ratio = proposal / h;
            if self.theta <= KEEP_JACOBIAN && (KEEP_STEP.0..=KEEP_STEP.1).contains(&ratio) {
                return h;
            }
            proposal
        } else {
            // A rejected step with a Jacobian of an earlier step gets a new
            // one.
            if !self.jacobian_fresh {
                self.jacobian_stale = true;
            }
            proposal
        }
    }

    /// Keeps the last attempt as the accepted step (for the dense output
    /// and the predictor).
    fn accept(&mut self, h: f64) {
        // RADAU5: a slow contraction asks for a new Jacobian next step.
        self.jacobian_stale = self.theta > KEEP_JACOBIAN;
        for (kept, acc) in self.accepted.acc.iter_mut().zip(&self.acc) {
            kept.copy_from_slice(acc);
        }
        self.accepted.h = h;
        self.accepted.valid = true;
    }

    /// The collocation polynomial of the accepted step `start → start + h`
    /// at `t`, into `out` (`None` when there is no accepted step).
    fn dense_output(&self, start: &State, t: f64, out: &mut State) -> Option<()> {
        if !self.accepted.valid {
            return None;
        }
        let h = self.accepted.h;
        let theta = (t - start.t) / h;
        let b = self.tab.basis(theta);
        out.t = t;
        let acc = &self.accepted.acc;
        for l in 0..start.q.len() {
            let (x0, x1, x2) = (acc[0][l], acc[1][l], acc[2][l]);
            let at = |k: usize| b[0][k] * x0 + b[1][k] * x1 + b[2][k] * x2;
            out.q_ddot[l] = at(0);
            out.a[l] = out.q_ddot[l];
            out.q_dot[l] = start.q_dot[l] + h * at(1);
            out.q[l] = start.q[l] + theta * h * start.q_dot[l] + h * h * at(2);
        }
        Some(())
    }
}

impl Integrator for Radau5 {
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

    fn accepted(&mut self, h: f64, substepped: bool) {
        if substepped {
            // Its polynomial is the last substep's: no predictor from it for
            // a whole step.
            self.restart();
        } else {
            self.accept(h);
        }
    }

    /// Forgets the last step (a new initial state): no predictor, no dense
    /// output beyond the state, a new Jacobian.
    fn restart(&mut self) {
        self.accepted.valid = false;
        self.jacobian_stale = true;
    }

    fn substeps_failed(&mut self) {
        self.restart();
    }

    fn propose(&mut self, h: f64, error: f64, accepted: bool) -> Option<f64> {
        Some(self.next_step(h, error, accepted))
    }

    /// Newton failures halve the step (RADAU5).
    fn failure_cut(&self) -> f64 {
        0.5
    }

    fn interpolate(&self, start: &State, _end: &State, t: f64, out: &mut State) -> Option<()> {
        self.dense_output(start, t, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The transformation diagonalizes a⁻¹ into (γ, [[α, −β], [β, α]]), the
    /// nodes are the Radau points, a's last row is the weights b with
    /// Σ b = 1 and the order conditions B(5) hold, D(1) holds (so the
    /// collocation polynomial meets the step's end), and the Lagrange basis
    /// and its integrals reproduce a's rows at the nodes.
    #[test]
    fn the_tableau_is_radau_iia_of_order_five() {
        let tab = Tableau::new();
        let a = Matrix3::from_fn(|i, j| tab.a[i][j]);
        let t = Matrix3::from_fn(|i, j| tab.t[i][j]);
        let ti = Matrix3::from_fn(|i, j| tab.ti[i][j]);
        let block = ti * a.try_inverse().unwrap() * t;
        let want = Matrix3::new(
            tab.gamma, 0.0, 0.0, 0.0, tab.alpha, -tab.beta, 0.0, tab.beta, tab.alpha,
        );
        assert!((block - want).norm() < 1e-12, "{block}");
        assert!(
            (tab.gamma - 3.637_834_252_744_496).abs() < 1e-12,
            "{}",
            tab.gamma
        );
        let b = tab.a[2];
        for k in 1..=5 {
            let quadrature: f64 = (0..3).map(|j| b[j] * tab.c[j].powi(k - 1)).sum();
            assert!((quadrature - 1.0 / f64::from(k)).abs() < 1e-14, "B({k})");
        }
        for j in 0..3 {
            let d1: f64 = (0..3).map(|i| b[i] * tab.a[i][j]).sum();
            assert!((d1 - b[j] * (1.0 - tab.c[j])).abs() < 1e-14, "D(1)");
            assert!((tab.a2[2][j] - b[j] * (1.0 - tab.c[j])).abs() < 1e-14);
        }
        for (i, &c) in tab.c.iter().enumerate() {
            let basis = tab.basis(c);
            for j in 0..3 {
                let delta = if i == j { 1.0 } else { 0.0 };
                assert!((basis[j][0] - delta).abs() < 1e-12);
                assert!((basis[j][1] - tab.a[i][j]).abs() < 1e-12);
            }
        }
        let end = tab.basis(1.0);
        for j in 0..3 {
            assert!((end[j][2] - tab.a2[2][j]).abs() < 1e-12);
        }
    }
}
