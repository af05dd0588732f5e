//! Dormand-Prince 5(4), explicit and adaptive, on the first-order form
//! `y = (q, q̇)`, for comparison with the implicit integrator. The mass
//! matrix is factored (LDLᵀ: it is symmetric positive definite) once for a
//! fixed length, at every stage when the length varies.

use super::banded::BandedMatrix;
use super::integrator::{Attempt, Integrator};
use super::{Counters, State, StepError};
use crate::system::{Assembly, BeamSystem, LinearParts};

/// Dormand-Prince 5(4) with its workspaces, on `y = (q, q̇)`,
/// `ẏ = (q̇, M⁻¹(f − C q̇ − K q − r_nl(q)))`.
#[derive(Clone, Debug)]
pub struct DormandPrince {
    mass: BandedMatrix,
    mass_factored: bool,
    stages: Vec<Vec<f64>>,
    y_stage: Vec<f64>,
    y_next: Vec<f64>,
    scratch: Vec<f64>,
    zero: Vec<f64>,
}

const DP_C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const DP_A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth-order weights (the last stage row) minus the fourth-order ones.
const DP_E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

impl DormandPrince {
    /// Workspaces for `system`.
    pub fn new(system: &BeamSystem) -> Self {
        let n = system.unknowns();
        DormandPrince {
            mass: system.new_matrix(),
            mass_factored: false,
            stages: vec![vec![0.0; 2 * n]; 7],
            y_stage: vec![0.0; 2 * n],
            y_next: vec![0.0; 2 * n],
            scratch: vec![0.0; n],
            zero: vec![0.0; n],
        }
    }

    fn rhs(
        &mut self,
        system: &mut BeamSystem,
        parts: &mut LinearParts,
        t: f64,
        stage: usize,
        counters: &mut Counters,
    ) -> Result<(), StepError> {
        system.assemble(t, parts, Assembly::TimeVarying);
        if !self.mass_factored || !system.fixed_length() {
            self.mass.copy_from(&parts.mass);
            // The mass matrix is symmetric positive definite.
            self.mass.factor_ldlt()?;
            counters.factorizations += 1;
            self.mass_factored = true;
        }
        let n = self.scratch.len();
        let (q, v) = self.y_stage.split_at(n);
        // r(q, q̇, 0) = C q̇ + K q + r_nl − f, so M q̈ = −r.
        system.residual(parts, q, v, &self.zero, &mut self.scratch);
        self.scratch.iter_mut().for_each(|x| *x = -*x);
        self.mass.solve(&mut self.scratch);
        let k = &mut self.stages[stage];
        k[..n].copy_from_slice(v);
        k[n..].copy_from_slice(&self.scratch);
        counters.function_evaluations += 1;
        Ok(())
    }

    /// Attempts a step of `h` from `state`; returns the weighted error norm
    /// (accept when ≤ 1) and leaves the candidate in `next`.
    fn step(
        &mut self,
        system: &mut BeamSystem,
        parts: &mut LinearParts,
        state: &State,
        h: f64,
        rtol: f64,
        atol: f64,
        next: &mut State,
        counters: &mut Counters,
    ) -> Result<f64, StepError> {
        let n = state.q.len();
        let mut y0 = std::mem::take(&mut self.y_next);
        y0[..n].copy_from_slice(&state.q);
        y0[n..].copy_from_slice(&state.q_dot);
        for s in 0..7 {
            for i in 0..2 * n {
                let mut x = y0[i];
                for j in 0..s {
                    x += h * DP_A[s][j] * self.stages[j][i];
                }
                self.y_stage[i] = x;
            }
            self.rhs(system, parts, state.t + DP_C[s] * h, s, counters)?;
        }
        // The seventh stage is evaluated at the fifth-order solution.
        let mut err = 0.0;
        for i in 0..2 * n {
            let mut e = 0.0;
            for s in 0..7 {
                e += DP_E[s] * self.stages[s][i];
            }
            let w = atol + rtol * y0[i].abs().max(self.y_stage[i].abs());
            err += (h * e / w).powi(2);
        }
        let err = if n == 0 {
            0.0
        } else {
            (err / (2 * n) as f64).sqrt()
        };
        next.t = state.t + h;
        next.q.copy_from_slice(&self.y_stage[..n]);
        next.q_dot.copy_from_slice(&self.y_stage[n..]);
        next.q_ddot.copy_from_slice(&self.stages[6][n..]);
        next.a.copy_from_slice(&next.q_ddot);
        self.y_next = y0;
        if !next.is_finite() || !err.is_finite() {
            return Err(StepError::NonFinite);
        }
        Ok(err)
    }
}

impl Integrator for DormandPrince {
    fn attempt(&mut self, step: Attempt<'_>, h: f64) -> Result<f64, StepError> {
        let Attempt {
            system,
            parts,
            state,
            next,
            counters,
            rtol,
            atol,
            ..
        } = step;
        self.step(system, parts, state, h, rtol, atol, next, counters)
    }

    fn error_order(&self) -> f64 {
        5.0
    }

    /// Explicit: stable only at the steps its error control finds.
    fn always_adaptive(&self) -> bool {
        true
    }

    fn needs_breakpoints(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dormand_prince_weights_are_consistent() {
        for s in 0..7 {
            let row: f64 = DP_A[s].iter().sum();
            assert!((row - DP_C[s]).abs() < 1e-15, "row {s}");
        }
        assert!(DP_E.iter().sum::<f64>().abs() < 1e-15);
    }
}
