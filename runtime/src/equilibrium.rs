//! The static equilibrium of a model under its loads at t = 0, as
//! `flexbeam static` computes it: the tip force and moment, gravity and the
//! joint motion's forces (a steady spin's centrifugal load with its
//! stiffness), reached along a load path with load stepping.

use crate::model::ModelSpec;
use crate::simulate::{Record, SetupError, record_of};
use crate::solve::statics::{PathFailure, static_path};
use crate::solve::{Counters, State};
use crate::system::BeamSystem;
use flexbeam_generated::BeamElement;
use std::time::Instant;

/// One equilibrium of a load path.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StaticPoint {
    /// The load factor λ: the fraction of the loads applied.
    pub load_factor: f64,
    /// Tip displacement in joint components (u, v, w), m.
    pub tip: [f64; 3],
    /// Tip position, inertial, m.
    pub tip_position: [f64; 3],
    /// Strain energy, J.
    pub strain_energy: f64,
    /// Newton iterations this equilibrium took from the previous one.
    pub iterations: u64,
}

impl StaticPoint {
    /// Column names of a path table, in the order of [`StaticPoint::values`].
    pub const COLUMNS: [&'static str; 8] = [
        "load_factor",
        "tip_u",
        "tip_v",
        "tip_w",
        "tip_x",
        "tip_y",
        "tip_z",
        "strain_energy",
    ];

    /// The values, in the order of [`StaticPoint::COLUMNS`].
    pub fn values(&self) -> [f64; 8] {
        [
            self.load_factor,
            self.tip[0],
            self.tip[1],
            self.tip[2],
            self.tip_position[0],
            self.tip_position[1],
            self.tip_position[2],
            self.strain_energy,
        ]
    }
}

/// How a static solve ended.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "status", rename_all = "kebab-case")]
pub enum StaticOutcome {
    /// Equilibrium under the full loads.
    Converged,
    /// Newton failed on the way: the last equilibrium is at `load_factor`.
    Failed {
        /// The last load factor in equilibrium.
        load_factor: f64,
        /// The load factor that could not be reached.
        target: f64,
        /// Why.
        reason: String,
    },
}

/// The result of a static solve.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StaticResult {
    /// How it ended.
    pub outcome: StaticOutcome,
    /// Variant that ran.
    pub variant: String,
    /// Number of global unknowns.
    pub unknowns: usize,
    /// The equilibria of the load path, in order.
    pub path: Vec<StaticPoint>,
    /// The record (tip, root forces, energies) of the equilibrium under the
    /// full loads; `None` when it was not reached.
    pub equilibrium: Option<Record>,
    /// The deformed axis of the last equilibrium reached: each node's place
    /// `(x + u, v, w)` in joint components, root first.
    pub axis: Vec<[f64; 3]>,
    /// Newton iteration and factorization counts.
    pub counters: Counters,
    /// Wall time, s.
    pub wall_time: f64,
}

/// Solves the static equilibrium of `spec` at t = 0 along the load path
/// λ = 1/steps, 2/steps, …, 1 (`steps` ≥ 1), each equilibrium from the
/// previous one with load stepping where Newton fails; `observe` receives
/// each equilibrium as it is found. A planar reduction is undone
/// ([`ModelSpec::unreduced`]): the equilibrium has every field the scene
/// names.
///
/// # Errors
/// If the model cannot be set up.
pub fn solve_static(
    spec: &ModelSpec,
    steps: usize,
    observe: &mut dyn FnMut(&StaticPoint),
) -> Result<StaticResult, SetupError> {
    let spec = &spec.unreduced();
    let variant = SetupError::variant_of(spec)?;
    solve_static_with(BeamSystem::new(spec)?, spec, variant, steps, observe)
}

/// [`solve_static`] with the element `K` (any implementation of the
/// element contract, generated or not), reported under the name `variant`.
///
/// # Errors
/// If the model cannot be set up.
pub fn solve_static_of<K: BeamElement>(
    spec: &ModelSpec,
    variant: String,
    steps: usize,
    observe: &mut dyn FnMut(&StaticPoint),
) -> Result<StaticResult, SetupError> {
    solve_static_with(BeamSystem::of::<K>(spec)?, spec, variant, steps, observe)
}

/// [`solve_static`] on `system`, built from `spec`.
fn solve_static_with(
    mut system: BeamSystem,
    spec: &ModelSpec,
    variant: String,
    steps: usize,
    observe: &mut dyn FnMut(&StaticPoint),
) -> Result<StaticResult, SetupError> {
    let steps = steps.max(1);
    let started = Instant::now();
    let mut parts = system.new_parts();
    system.set_time(0.0);
    let n = system.unknowns();
    let mut state = State::rest(n, 0.0);
    let mut counters = Counters::default();
    let newton = crate::solve::newton::NewtonSettings {
        tolerance: spec.solver.newton_tolerance,
        scale: system.total_length().max(1e-3),
        max_iterations: spec.solver.max_iterations,
    };
    let factors: Vec<f64> = (1..=steps).map(|k| k as f64 / steps as f64).collect();
    let mut path = Vec::with_capacity(steps);
    let point_at = |system: &mut BeamSystem, load_factor: f64, q: &[f64], iterations: u64| {
        let tip = system.tip_displacement(q);
        let length = system.total_length();
        let motion = system.motion();
        let origin = motion.origin(0.0);
        let relative = motion.to_inertial(0.0, [length + tip[0], tip[1], tip[2]]);
        StaticPoint {
            load_factor,
            tip,
            tip_position: std::array::from_fn(|k| origin[k] + relative[k]),
            strain_energy: system.strain_energy(q),
            iterations,
        }
    };
    let mut found = Vec::new();
    let result = static_path(
        &mut system,
        &mut parts,
        &mut state,
        newton,
        &mut counters,
        &factors,
        &mut |lambda, q, iterations| found.push((lambda, q.to_vec(), iterations)),
    );
    for (lambda, q, iterations) in found {
        let point = point_at(&mut system, lambda, &q, iterations);
        observe(&point);
        path.push(point);
    }
    let (outcome, equilibrium) = match result {
        // At rest under the full loads: the record's root forces are the
        // clamp's reactions to them.
        Ok(()) => (
            StaticOutcome::Converged,
            Some(record_of(&mut system, &state)),
        ),
        Err(PathFailure {
            load_factor,
            target,
            error,
        }) => (
            StaticOutcome::Failed {
                load_factor,
                target,
                reason: error.to_string(),
            },
            None,
        ),
    };
    let axis = system.deformed_axis(&state.q);
    Ok(StaticResult {
        outcome,
        variant,
        unknowns: n,
        path,
        equilibrium,
        axis,
        counters,
        wall_time: started.elapsed().as_secs_f64(),
    })
}
