//! Consistent initial accelerations and the static equilibrium
//! `r(q, 0, 0, t) = 0`, the latter with load stepping when a direct Newton
//! solve fails.

use super::banded::BandedMatrix;
use super::newton::{Newton, NewtonProblem, NewtonSettings, weighted_norm};
use super::tangents::factor_mass;
use super::{Counters, State, StepError};
use crate::system::{Assembly, BeamSystem, LinearParts, TangentCoefficients};

/// Consistent initial accelerations: `M q̈ = f − C q̇ − K q − r_nl(q)`, and
/// `a = q̈`. The mass matrix is factored by LDLᵀ (it is symmetric positive
/// definite).
///
/// # Errors
/// If the mass matrix is not positive definite or the result not finite.
pub fn initial_acceleration(
    system: &mut BeamSystem,
    parts: &mut LinearParts,
    state: &mut State,
    counters: &mut Counters,
) -> Result<(), StepError> {
    system.assemble(state.t, parts, Assembly::Everything);
    let n = state.q.len();
    let zero = vec![0.0; n];
    let mut r = vec![0.0; n];
    system.residual(parts, &state.q, &state.q_dot, &zero, &mut r);
    let mut m = system.new_matrix();
    let mut scratch = vec![0.0; n];
    factor_mass(
        system,
        parts,
        (&state.q, &state.q_dot),
        &zero,
        &mut scratch,
        &mut m,
    )?;
    counters.factorizations += 1;
    r.iter_mut().for_each(|x| *x = -*x);
    m.solve(&mut r);
    state.q_ddot.copy_from_slice(&r);
    state.a.copy_from_slice(&r);
    if state.is_finite() {
        Ok(())
    } else {
        Err(StepError::NonFinite)
    }
}

/// Newton's iterate of the static equilibrium: the unknowns q at rest, or
/// in a steady state: the mesh at rest, a hub turning at its rate.
struct StaticIterate<'a> {
    system: &'a mut BeamSystem,
    parts: &'a mut LinearParts,
    q: &'a mut [f64],
    /// The rates: zero but a hub's.
    rate: &'a [f64],
    zero: &'a [f64],
    /// An unknown held where it is (a free hub's angle): its residual is
    /// dropped and its row and column of the tangent are the identity's.
    hold: Option<usize>,
}

impl NewtonProblem for StaticIterate<'_> {
    fn residual(&mut self, r: &mut [f64]) {
        self.system
            .residual(self.parts, self.q, self.rate, self.zero, r);
        if let Some(h) = self.hold {
            r[h] = 0.0;
        }
    }

    fn assemble_tangent(&mut self, matrix: &mut BandedMatrix, scratch: &mut [f64]) -> bool {
        matrix.zero();
        matrix.add_scaled(1.0, &self.parts.stiffness);
        matrix.add_scaled(1.0, &self.parts.reference_stiffness);
        scratch.fill(0.0);
        self.system
            .add_nonlinear(self.q, scratch, Some((matrix, 1.0)));
        let statics = TangentCoefficients {
            displacement: 1.0,
            rate: 0.0,
            acceleration: 0.0,
        };
        scratch.fill(0.0);
        self.system.add_hub(
            self.q,
            self.rate,
            self.zero,
            scratch,
            Some((matrix, statics)),
        );
        if let Some(h) = self.hold {
            for j in 0..matrix.n() {
                let (row, column) = (matrix.get(h, j), matrix.get(j, h));
                matrix.add(h, j, -row);
                if j != h {
                    matrix.add(j, h, -column);
                }
            }
            matrix.add(h, h, 1.0);
        }
        true
    }

    fn apply(&mut self, fraction: f64, d: &[f64]) {
        self.q
            .iter_mut()
            .zip(d)
            .for_each(|(q, d)| *q += fraction * d);
    }

    fn correction_norm(&self, d: &[f64], settings: &NewtonSettings) -> f64 {
        weighted_norm(
            d,
            self.q,
            settings.tolerance,
            settings.tolerance * settings.scale,
        )
    }

    fn is_finite(&self) -> bool {
        self.q.iter().all(|x| x.is_finite())
    }
}

/// Static equilibrium `r(q, 0, 0, t) = 0` at the state's time, from the
/// state's q, with load stepping when a direct Newton solve fails; then
/// consistent accelerations.
///
/// # Errors
/// When Newton fails at every load increment down to 1e-6 of the load.
pub fn static_equilibrium(
    system: &mut BeamSystem,
    parts: &mut LinearParts,
    state: &mut State,
    newton: NewtonSettings,
    counters: &mut Counters,
) -> Result<(), StepError> {
    static_path(
        system,
        parts,
        state,
        newton,
        counters,
        &[1.0],
        &mut |_, _, _| {},
    )
    .map_err(|failure| failure.error)?;
    initial_acceleration(system, parts, state, counters)
}

/// Where a static load path stopped.
#[derive(Debug)]
pub struct PathFailure {
    /// The last load factor in equilibrium (0: none).
    pub load_factor: f64,
    /// The load factor that could not be reached.
    pub target: f64,
    /// Why Newton failed there.
    pub error: StepError,
}

/// The static equilibria at the load factors `factors` (increasing, each in
/// (0, 1]), in turn, from the state's q: λ multiplies the state-independent
/// loads (tip force, gravity, the joint motion's forces) and the
/// state-dependent tip moment; the reference-motion stiffness stays. Each
/// equilibrium starts from the previous one and, when a direct Newton solve
/// fails, steps its load from there (the increment grows by 1.5 on success
/// and halves on failure). `observe` receives each factor, its equilibrium
/// and the Newton iterations it took (failed attempts and intermediate
/// increments included); the state holds the last one, at rest (its
/// accelerations untouched; a hub keeps the state's rate, at which the
/// equilibrium is solved: see [`steady_state`]), and the loads are left at
/// their full value.
///
/// # Errors
/// When Newton fails at every increment down to 1e-6 of the load: the last
/// equilibrium reached is in the state.
pub fn static_path(
    system: &mut BeamSystem,
    parts: &mut LinearParts,
    state: &mut State,
    newton: NewtonSettings,
    counters: &mut Counters,
    factors: &[f64],
    observe: &mut dyn FnMut(f64, &[f64], u64),
) -> Result<(), PathFailure> {
    load_path(
        system, parts, state, newton, counters, factors, observe, false,
    )
}

/// The steady state `r(q, q̇, 0) = 0` at the state's time, from the state's
/// q: the mesh at rest, a hub turning at the state's hub rate (its rate
/// kept in the state, the mesh's rates zeroed). With `hold_hub`, the hub's
/// angle is held at the state's (a free hub, whose angle no stiffness
/// fixes: its row is the torque that holds the state, dropped); otherwise
/// it is solved for with the rest. Load stepping as in [`static_path`];
/// the accelerations are left untouched.
///
/// # Errors
/// As [`static_path`].
pub fn steady_state(
    system: &mut BeamSystem,
    parts: &mut LinearParts,
    state: &mut State,
    newton: NewtonSettings,
    counters: &mut Counters,
    hold_hub: bool,
) -> Result<(), StepError> {
    load_path(
        system,
        parts,
        state,
        newton,
        counters,
        &[1.0],
        &mut |_, _, _| {},
        hold_hub,
    )
    .map_err(|failure| failure.error)
}

/// [`static_path`] with the hub's rate from the state and, with
/// `hold_hub`, its angle held.
#[allow(clippy::too_many_arguments)]
fn load_path(
    system: &mut BeamSystem,
    parts: &mut LinearParts,
    state: &mut State,
    newton: NewtonSettings,
    counters: &mut Counters,
    factors: &[f64],
    observe: &mut dyn FnMut(f64, &[f64], u64),
    hold_hub: bool,
) -> Result<(), PathFailure> {
    system.assemble(state.t, parts, Assembly::Everything);
    let n = state.q.len();
    let full_load = parts.load.clone();
    // Static solves do not backtrack: load stepping takes its place.
    let mut solver = Newton::new(system.new_matrix(), newton, 0);
    let zero = vec![0.0; n];
    // At rest but for the hub, which turns at the state's rate.
    let mut rate = vec![0.0; n];
    let hub = system.hub_index();
    if let Some(h) = hub {
        rate[h] = state.q_dot[h];
    }
    let hold = hub.filter(|_| hold_hub);
    let mut solve_at = |lambda: f64,
                        q: &mut Vec<f64>,
                        system: &mut BeamSystem,
                        parts: &mut LinearParts,
                        counters: &mut Counters| {
        parts
            .load
            .iter_mut()
            .zip(&full_load)
            .for_each(|(p, f)| *p = lambda * f);
        system.set_load_factor(lambda);
        let linear = !system.nonlinear();
        let mut iterate = StaticIterate {
            system,
            parts,
            q,
            rate: &rate,
            zero: &zero,
            hold,
        };
        solver.solve(&mut iterate, linear, counters)
    };
    let mut q = state.q.clone();
    let mut reached = 0.0;
    let mut outcome = Ok(());
    'path: for &target in factors {
        let iterations_before = counters.newton_iterations;
        let mut trial = q.clone();
        if solve_at(target, &mut trial, system, parts, counters).is_err() {
            // Load stepping from the last equilibrium.
            let mut increment: f64 = (target - reached) / 4.0;
            let mut lambda = reached;
            while lambda < target {
                let next = (lambda + increment).min(target);
                trial.copy_from_slice(&q);
                match solve_at(next, &mut trial, system, parts, counters) {
                    Ok(()) => {
                        q.copy_from_slice(&trial);
                        lambda = next;
                        increment *= 1.5;
                    }
                    Err(error) => {
                        increment /= 2.0;
                        if increment < 1e-6 {
                            outcome = Err(PathFailure {
                                load_factor: reached,
                                target,
                                error,
                            });
                            break 'path;
                        }
                    }
                }
            }
        }
        q.copy_from_slice(&trial);
        reached = target;
        observe(target, &q, counters.newton_iterations - iterations_before);
    }
    parts.load.copy_from_slice(&full_load);
    system.set_load_factor(1.0);
    state.q.copy_from_slice(&q);
    state.q_dot.copy_from_slice(&rate);
    outcome
}
