//! The one place a simulation advances in time: [`Stepper`] owns the
//! assembled system, the integrator and its workspaces, the state and the
//! counters, and offers a step at a time.
//!
//! - [`Stepper::step`] makes one attempt and says what happened
//!   ([`Step`]): accepted, rejected (the next attempt is smaller) or
//!   already at the stop time; a step that cannot be retried is a
//!   [`StepFailure`] with the time and the reason, the state left at the
//!   last accepted step;
//! - fixed steps are uniform, `t = t₀ + n·h` free of summed rounding, so a
//!   constant iteration matrix stays valid and output times that are
//!   multiples of h fall on steps; adaptive steps grow and shrink with the
//!   local error estimate; no step passes the stop time
//!   ([`Stepper::set_stop_time`]);
//! - [`Stepper::interpolate`] gives the state at any time within the last
//!   accepted step (cubic Hermite dense output);
//! - [`Stepper::counters`] are readable at any time.
//!
//! A run that records results composes these (`simulate::Simulation::run`);
//! tests and benchmarks step directly. New integrators plug in behind
//! [`Integrator`].

use super::integrator::{Attempt, Integrator, integrator_for};
use super::newton::NewtonSettings;
use super::statics::{initial_acceleration, static_equilibrium};
use super::{Counters, State, StepError};
use crate::model::{InitialState, ModelSpec, SolverSpec};
use crate::motion::Sample;
use crate::system::{BeamSystem, LinearParts, SetupError};
use flexbeam_generated::BeamElement;

/// What one call of [`Stepper::step`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Step {
    /// The step was accepted: the state advanced from `from` to `to`.
    Accepted {
        /// Time at the step's start, s.
        from: f64,
        /// Time at its end (the current time), s.
        to: f64,
    },
    /// The attempt was rejected (local error above the tolerance or, when
    /// adaptive, Newton failed); the state is unchanged.
    Rejected {
        /// The step tried, s.
        h: f64,
        /// The step the next attempt will try, s.
        next_h: f64,
    },
    /// The state is at the stop time; nothing was done.
    AtStopTime,
}

/// A step that failed and cannot be retried; the state stays at `time`
/// (to the step's resolution).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StepFailure {
    /// The integrator failed on a step: an adaptive step is retried at a
    /// quarter (Radau: a half) until that is below dt_min; a fixed step is
    /// retried in 2, 4, … up to [`MAX_SUBSTEPS`] substeps (none below
    /// dt_min), and this is the failure of them all.
    #[error("step from t = {time} s with dt = {h:e} s: {cause}{}", retried(*substeps, *h, substep_failure.as_ref()))]
    Step {
        /// Time of the last accepted state, s, rounded to the step's
        /// resolution ([`Stepper::time_at_resolution`]).
        time: f64,
        /// The step tried, s.
        h: f64,
        /// Why it failed.
        #[source]
        cause: StepError,
        /// The finest division of the step tried after it failed whole
        /// (0: not retried in substeps).
        substeps: u32,
        /// Where and why the finest division failed.
        substep_failure: Option<SubstepFailure>,
    },
    /// The step the error tolerance asks for fell below dt_min.
    #[error(
        "the step needed for the error tolerance fell below dt_min = {dt_min:e} s (local error {error:.3e} with a step of {h:e} s)"
    )]
    BelowMinimumStep {
        /// Time of the last accepted state, s, rounded to the step's
        /// resolution ([`Stepper::time_at_resolution`]).
        time: f64,
        /// The smallest step allowed, s.
        dt_min: f64,
        /// The weighted local error of the last attempt (accept when ≤ 1).
        error: f64,
        /// The step of the last attempt, s.
        h: f64,
    },
}

/// Why an input could not be changed between steps.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum InputError {
    /// The model has no hub to apply a torque to.
    #[error("the model has no hub ([hub]) to apply a torque to")]
    NoHub,
    /// The model has no such `[[load]]` table.
    #[error(
        "the model has no [[load]] table {table} (they are numbered from 0 in the scene's order; it has {available})"
    )]
    NoLoad {
        /// The table asked for.
        table: usize,
        /// How many the model has.
        available: usize,
    },
    /// The joint's motion is not driven by the program: the model has no
    /// [`DrivenJoint`](crate::model::DrivenJoint) (`motion.driven`).
    #[error(
        "the joint's motion is not driven by the program: it needs motion.driven (a DrivenJoint) in place of rate or angle profiles"
    )]
    NotDriven,
    /// A joint target's time is not after the current time.
    #[error("the joint target's time t = {time} s is not after the current time t = {now} s")]
    TargetNotAhead {
        /// The target's time, s.
        time: f64,
        /// The current time, s.
        now: f64,
    },
    /// The value is not a finite number.
    #[error("{what} = {value}: expected a finite number")]
    NotFinite {
        /// What was set.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// The accelerations consistent with the new input could not be
    /// computed (a singular mass or a state no longer finite): the run
    /// cannot go on from this state.
    #[error("the accelerations after the input changed: {0}")]
    Step(#[from] StepError),
}

/// Where the finest division of a failed fixed step failed.
#[derive(Clone, Debug, PartialEq)]
pub struct SubstepFailure {
    /// Start of the substep that failed, s.
    pub time: f64,
    /// Which substep failed (1-based).
    pub index: u32,
    /// Why it failed.
    pub cause: StepError,
}

/// The most substeps a failed fixed step is divided into (2, 4, … up to
/// this) before the run stops.
pub const MAX_SUBSTEPS: u32 = 64;

/// What a failure message says of the substeps tried.
fn retried(substeps: u32, h: f64, failure: Option<&SubstepFailure>) -> String {
    if substeps < 2 {
        return String::new();
    }
    let tried: Vec<String> = std::iter::successors(Some(2u32), |n| Some(n * 2))
        .take_while(|&n| n <= substeps)
        .map(|n| n.to_string())
        .collect();
    let mut s = format!("; retried in {} substeps", tried.join(", "));
    if let Some(f) = failure {
        s.push_str(&format!(
            ", and the finest (dt = {:e} s) failed at substep {} of {substeps}, from t = {} s: {}",
            h / f64::from(substeps),
            f.index,
            f.time,
            f.cause
        ));
    }
    s
}

impl StepFailure {
    /// Time of the last accepted state, s.
    pub fn time(&self) -> f64 {
        match self {
            StepFailure::Step { time, .. } | StepFailure::BelowMinimumStep { time, .. } => *time,
        }
    }
}

/// A beam, its integrator and its state, advanced one step at a time.
pub struct Stepper {
    system: BeamSystem,
    parts: LinearParts,
    solver: SolverSpec,
    newton: NewtonSettings,
    integrator: Box<dyn Integrator>,
    /// The current state (the end of the last accepted step).
    state: State,
    /// The start of the last accepted step.
    previous: State,
    /// Where an attempt is computed.
    candidate: State,
    counters: Counters,
    /// Length scale of the absolute tolerances.
    scale: f64,
    /// The step the next attempt tries.
    h: f64,
    /// Start of the uniform grid of fixed steps, and steps taken on it.
    grid_start: f64,
    grid_steps: u64,
    stop_time: f64,
    /// The states at the ends of the substeps of the last accepted step,
    /// its start first, when it was retried in substeps (else empty).
    substates: Vec<State>,
    /// The smallest substep a retried fixed step took, s (∞: none).
    smallest_substep: f64,
    /// Times a step must end at (the joint profiles' breakpoints, for the
    /// methods of order above two, whose order needs a residual smooth
    /// within a step: Radau IIA, RODAS4, Dormand-Prince), increasing.
    breakpoints: Vec<f64>,
    /// How many `[[load]]` tables the model has.
    tables: usize,
    /// The last target of a driven joint, its time and value
    /// ([`Stepper::set_joint_motion`]): a step ends at that time.
    joint_target: Option<(f64, Sample)>,
}

impl Stepper {
    /// Sets up a model at t = 0 (the initial state is not yet computed: call
    /// [`initialize`](Self::initialize) or [`set_state`](Self::set_state)).
    /// The stop time is the model's t_end. An integrator without an error
    /// estimate (the energy-conserving one) steps with a fixed dt
    /// (`solver.adaptive` is taken as false).
    ///
    /// # Errors
    /// If no variant is generated for the model or its reference motion
    /// cannot be built.
    pub fn new(spec: &ModelSpec) -> Result<Self, SetupError> {
        Ok(Self::with_system(spec, BeamSystem::new(spec)?))
    }

    /// [`Stepper::new`] with the generated variant `K` whatever the model
    /// names ([`BeamSystem::of`]).
    ///
    /// # Errors
    /// If the reference motion cannot be built.
    pub fn of<K: BeamElement>(spec: &ModelSpec) -> Result<Self, SetupError> {
        Ok(Self::with_system(spec, BeamSystem::of::<K>(spec)?))
    }

    /// [`Stepper::new`] on a system built from `spec` already.
    pub fn with_system(spec: &ModelSpec, mut system: BeamSystem) -> Self {
        let parts = system.new_parts();
        system.set_time(0.0);
        let scale = system.total_length().max(1e-3);
        let newton = NewtonSettings {
            tolerance: spec.solver.newton_tolerance,
            scale,
            max_iterations: spec.solver.max_iterations,
        };
        let integrator = integrator_for(&spec.solver, &system, newton, scale);
        let mut solver = spec.solver;
        if !integrator.estimates_error() {
            // Fixed steps (a scene refuses adaptive = true).
            solver.adaptive = false;
        }
        let breakpoints = if integrator.needs_breakpoints() {
            profile_breakpoints(spec)
        } else {
            Vec::new()
        };
        let n = system.unknowns();
        let mut state = State::rest(n, 0.0);
        if let (Some(i), Some(hub)) = (system.hub_index(), &spec.hub) {
            state.q[i] = hub.angle;
            state.q_dot[i] = hub.rate;
        }
        Stepper {
            system,
            parts,
            solver,
            newton,
            integrator,
            previous: state.clone(),
            state,
            candidate: State::rest(n, 0.0),
            counters: Counters::default(),
            scale,
            h: spec.solver.dt.min(spec.solver.dt_max),
            grid_start: 0.0,
            grid_steps: 0,
            stop_time: spec.solver.t_end,
            substates: Vec::new(),
            smallest_substep: f64::INFINITY,
            breakpoints,
            tables: spec.loads.len(),
            joint_target: None,
        }
    }

    /// The assembled system.
    pub fn system(&mut self) -> &mut BeamSystem {
        &mut self.system
    }

    /// The assembled system, its linear parts at their last time, and the
    /// current state, borrowed together.
    pub fn system_and_parts(&mut self) -> (&mut BeamSystem, &mut LinearParts, &State) {
        (&mut self.system, &mut self.parts, &self.state)
    }

    /// The assembled system, read only, and the current state, borrowed
    /// together (what a controller reads between steps: the tip through
    /// [`Beam::tip_displacement`](crate::system::Beam::tip_displacement),
    /// the deformed axis, the hub's unknown).
    pub fn system_and_state(&self) -> (&BeamSystem, &State) {
        (&self.system, &self.state)
    }

    /// The current state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The start of the last accepted step (equal to the state before any).
    pub fn previous(&self) -> &State {
        &self.previous
    }

    /// Counters so far.
    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// The smallest substep a fixed step retried in substeps took, s
    /// (`None` when no step was retried).
    pub fn smallest_substep(&self) -> Option<f64> {
        self.smallest_substep
            .is_finite()
            .then_some(self.smallest_substep)
    }

    /// `t` rounded to the resolution of the steps, for messages: to the
    /// decimals of the fixed step (of dt_min when adaptive), at most 12,
    /// so a time on the grid `t₀ + n·h` reads `3.4844`, not
    /// `3.4844000000000004`.
    pub fn time_at_resolution(&self, t: f64) -> f64 {
        let step = if self.adaptive() {
            self.solver.dt_min
        } else {
            self.h
        };
        round_to_resolution(t, step)
    }

    /// The solver settings in use.
    pub fn solver(&self) -> &SolverSpec {
        &self.solver
    }

    /// The step the next attempt will try, s.
    pub fn next_step_size(&self) -> f64 {
        self.h
    }

    /// No step will pass `t` (the last one before it is cut to land on it);
    /// `f64::INFINITY` steps on without end.
    pub fn set_stop_time(&mut self, t: f64) {
        self.stop_time = t;
    }

    /// The stop time, s.
    pub fn stop_time(&self) -> f64 {
        self.stop_time
    }

    /// Tolerance for "at the same time": 1e-12 of the stop time (at least of
    /// 1 s); none without a stop time.
    fn time_epsilon(&self) -> f64 {
        if self.stop_time.is_finite() {
            1e-12 * self.stop_time.max(1.0)
        } else {
            0.0
        }
    }

    /// Whether the state is at the stop time.
    pub fn at_stop_time(&self) -> bool {
        self.state.t >= self.stop_time - self.time_epsilon()
    }

    /// Whether steps are adaptive: by the settings, or by the integrator.
    fn adaptive(&self) -> bool {
        self.solver.adaptive || self.integrator.always_adaptive()
    }

    fn restart_from_state(&mut self) {
        self.integrator.restart();
        self.previous.clone_from(&self.state);
        self.grid_start = self.state.t;
        self.grid_steps = 0;
        self.substates.clear();
    }

    /// Replaces the state (e.g. to start a free vibration from a given shape);
    /// the accelerations are made consistent.
    ///
    /// # Errors
    /// If the mass matrix is singular or the state not finite.
    pub fn set_state(&mut self, q: &[f64], q_dot: &[f64]) -> Result<(), StepError> {
        self.state.q.copy_from_slice(q);
        self.state.q_dot.copy_from_slice(q_dot);
        self.accelerations_made_consistent()
    }

    /// Sets the torque the program applies to the hub from the current time
    /// on, N m, added to the scene's torque profile and feedback law (0 at
    /// the start): a zero-order hold, changed between steps, as a digital
    /// controller drives the hub. The accelerations jump with the torque:
    /// those of the current state are made consistent at once and the
    /// integrator restarts from it (as after [`Stepper::set_state`]).
    /// Nothing is done when the torque is the one already set.
    ///
    /// # Errors
    /// Without a hub, for a torque that is not finite, or if the consistent
    /// accelerations cannot be computed.
    pub fn set_hub_torque(&mut self, torque: f64) -> Result<(), InputError> {
        if !torque.is_finite() {
            return Err(InputError::NotFinite {
                what: "hub torque",
                value: torque,
            });
        }
        match self.system.hub_input() {
            None => return Err(InputError::NoHub),
            Some(held) if held == torque => return Ok(()),
            Some(_) => {}
        }
        self.system.set_hub_input(torque);
        self.input_changed()
    }

    /// Sets the scale of the scene's `[[load]]` table `table` (0 the first,
    /// in the scene's order) from the current time on, in place of its
    /// `scale` profile (`None`: the profile again), as
    /// [`Stepper::set_hub_torque`] does for the hub: a zero-order hold with
    /// the accelerations made consistent at once.
    ///
    /// # Errors
    /// Without such a table, for a scale that is not finite, or if the
    /// consistent accelerations cannot be computed.
    pub fn set_load_scale(&mut self, table: usize, scale: Option<f64>) -> Result<(), InputError> {
        if let Some(value) = scale.filter(|s| !s.is_finite()) {
            return Err(InputError::NotFinite {
                what: "load scale",
                value,
            });
        }
        if !self.system.set_load_scale(table, scale) {
            return Err(InputError::NoLoad {
                table,
                available: self.tables,
            });
        }
        self.input_changed()
    }

    /// Sets the next target of the joint's rotation, when the program
    /// drives it ([`DrivenJoint`](crate::model::DrivenJoint)): at `time` (s,
    /// after the current time) the angle about the driven axis is
    /// `target.value` (rad), its rate `target.rate` (rad/s) and its
    /// acceleration `target.acceleration` (rad/s²).
    ///
    /// Between now and `time` the angle is the quintic polynomial in t that
    /// keeps the angle, rate and acceleration the motion has now and takes
    /// the target's at `time` (the Hermite interpolant of both ends); after
    /// `time`, until the next target, it goes on at the target's
    /// acceleration, `θ₁ + θ̇₁ (t − time) + ½ θ̈₁ (t − time)²`. So the angle
    /// is twice continuously differentiable at all times: the joint's
    /// angular velocity and its rate, which load the beam, are continuous
    /// within and across steps, and only the jerk jumps, where a target is
    /// set or reached. A step ends at `time` (as at the stop time): a
    /// fixed step `dt` keeps its size for targets set at `t + dt`, and the
    /// state at `time` is there to read before the next target. A target
    /// set at every step is the usual use; a new one replaces the last.
    ///
    /// The integrator restarts from the current state with its
    /// accelerations made consistent (as after
    /// [`Stepper::set_hub_torque`]); nothing is done when the target is the
    /// one already set. The motion at the current time is unchanged by a
    /// new target, so the accelerations are those the state had.
    ///
    /// The angle's rounding enters the acceleration over a step h as about
    /// `60 · ulp(θ) / h²`: small next to the motion's own for the angles
    /// and steps of a beam's maneuver, it grows for small steps at large
    /// angles.
    ///
    /// ```no_run
    /// use flexbeam::model::DrivenJoint;
    /// use flexbeam::motion::Sample;
    /// use flexbeam::simulate::Simulation;
    /// use flexbeam::solve::Step;
    /// # fn main() -> Result<(), Box<dyn std::error::Error>> {
    /// let mut spec = flexbeam::load_scene(std::path::Path::new("scenes/kane-spin-up.toml"), &[])?;
    /// // The spin about z from the program instead of the scene's profile.
    /// spec.motion.omega = [None, None, None];
    /// spec.motion.driven = Some(DrivenJoint { axis: 2, start: Sample::default() });
    /// let mut sim = Simulation::new(&spec)?;
    /// sim.initialize(spec.initial)?;
    /// let dt = spec.solver.dt;
    /// for k in 1.. {
    ///     // Up to 2 rad/s at 0.5 rad/s², then held.
    ///     let t = k as f64 * dt;
    ///     let (rate, acceleration) = if t < 4.0 { (0.5 * t, 0.5) } else { (2.0, 0.0) };
    ///     let angle = if t < 4.0 { 0.25 * t * t } else { 4.0 + 2.0 * (t - 4.0) };
    ///     sim.set_joint_motion(t, Sample { value: angle, rate, acceleration })?;
    ///     if let Step::AtStopTime = sim.step()? {
    ///         break;
    ///     }
    /// }
    /// # Ok(())
    /// # }
    /// ```
    ///
    /// # Errors
    /// [`InputError::NotDriven`] when the model's joint is not driven by
    /// the program, [`InputError::NotFinite`] for a time or value that is
    /// not finite, [`InputError::TargetNotAhead`] for a time not after
    /// the current one, or if the consistent accelerations cannot be
    /// computed.
    pub fn set_joint_motion(&mut self, time: f64, target: Sample) -> Result<(), InputError> {
        for (what, value) in [
            ("joint target time", time),
            ("joint angle", target.value),
            ("joint rate", target.rate),
            ("joint acceleration", target.acceleration),
        ] {
            if !value.is_finite() {
                return Err(InputError::NotFinite { what, value });
            }
        }
        if !self.system.motion().is_driven() {
            return Err(InputError::NotDriven);
        }
        let now = self.state.t;
        if time <= now + self.time_epsilon() {
            return Err(InputError::TargetNotAhead { time, now });
        }
        if self.joint_target == Some((time, target)) {
            return Ok(());
        }
        self.system.set_joint_target(now, time, target);
        self.joint_target = Some((time, target));
        self.input_changed()
    }

    /// The accelerations made consistent with an input just changed, and
    /// the integrator restarted from the state.
    fn input_changed(&mut self) -> Result<(), InputError> {
        Ok(self.accelerations_made_consistent()?)
    }

    /// Makes the current state's accelerations consistent with its
    /// positions, rates and inputs, and restarts the integrator from it.
    fn accelerations_made_consistent(&mut self) -> Result<(), StepError> {
        let result = initial_acceleration(
            &mut self.system,
            &mut self.parts,
            &mut self.state,
            &mut self.counters,
        );
        self.restart_from_state();
        result
    }

    /// Computes the initial state the model asks for.
    ///
    /// # Errors
    /// If the static equilibrium or the initial accelerations fail.
    pub fn initialize(&mut self, initial: InitialState) -> Result<(), StepError> {
        let result = match initial {
            InitialState::Rest => initial_acceleration(
                &mut self.system,
                &mut self.parts,
                &mut self.state,
                &mut self.counters,
            ),
            InitialState::Static => static_equilibrium(
                &mut self.system,
                &mut self.parts,
                &mut self.state,
                self.newton,
                &mut self.counters,
            ),
        };
        self.restart_from_state();
        result
    }

    /// The state at `t` within the last accepted step, into `out` (cubic
    /// Hermite in q and q̇; Radau IIA's collocation polynomial; `t` outside
    /// the step extrapolates).
    pub fn interpolate(&self, t: f64, out: &mut State) {
        if self.substates.len() >= 2 {
            // A step retried in substeps: between the ends of the substep
            // holding t.
            let k = self.substates[1..]
                .iter()
                .position(|s| t <= s.t)
                .unwrap_or(self.substates.len() - 2);
            State::interpolate(&self.substates[k], &self.substates[k + 1], t, out);
        } else if t == self.state.t || self.previous.t == self.state.t {
            out.clone_from(&self.state);
            out.t = t;
        } else if self
            .integrator
            .interpolate(&self.previous, &self.state, t, out)
            .is_none()
        {
            State::interpolate(&self.previous, &self.state, t, out);
        }
    }

    /// Tries one step of `h` into the candidate. Returns the error estimate
    /// (0 where not estimated).
    fn attempt(&mut self, h: f64) -> Result<f64, StepError> {
        let rtol = self.solver.tolerance;
        let step = Attempt {
            system: &mut self.system,
            parts: &mut self.parts,
            state: &self.state,
            next: &mut self.candidate,
            counters: &mut self.counters,
            estimate: self.solver.adaptive,
            rtol,
            atol: rtol * self.scale,
        };
        self.integrator.attempt(step, h)
    }

    /// Makes one attempt to advance the state towards the stop time.
    ///
    /// # Errors
    /// A [`StepFailure`] when the step fails and cannot be retried (a fixed
    /// step whose Newton iterations fail, or an adaptive step below dt_min);
    /// the state stays at the last accepted step.
    pub fn step(&mut self) -> Result<Step, StepFailure> {
        let adaptive = self.adaptive();
        let order = self.integrator.error_order();
        let eps = self.time_epsilon();
        // The next breakpoint (if any, before the stop time) ends a step
        // like the stop time does.
        // So does a driven joint's target ahead.
        let joint = self
            .joint_target
            .map(|(time, _)| time)
            .filter(|time| *time > self.state.t + eps);
        let target = self
            .breakpoints
            .iter()
            .copied()
            .find(|b| *b > self.state.t + eps)
            .into_iter()
            .chain(joint)
            .fold(self.stop_time, f64::min);
        if self.state.t >= target - eps {
            return Ok(Step::AtStopTime);
        }
        let h = self.h;
        let remaining = target - self.state.t;
        // A step that lands on the target to rounding keeps its size (so a
        // constant iteration matrix stays valid); a longer one is cut.
        let lands = (remaining - h).abs() <= 1e-9 * h;
        let h_try = if lands || h < remaining - eps {
            h
        } else {
            remaining
        };
        let mut result = self.attempt(h_try);
        let mut substepped = false;
        if let (Err(cause), false) = (&result, adaptive) {
            let cause = cause.clone();
            match self.retry_in_substeps(h_try) {
                Ok(()) => {
                    result = Ok(0.0);
                    substepped = true;
                }
                Err((substeps, failure)) => {
                    return Err(StepFailure::Step {
                        time: self.time_at_resolution(self.state.t),
                        h: h_try,
                        cause,
                        substeps,
                        substep_failure: failure,
                    });
                }
            }
        }
        match result {
            Ok(err) if err <= 1.0 => {
                let from = self.state.t;
                std::mem::swap(&mut self.previous, &mut self.state);
                std::mem::swap(&mut self.state, &mut self.candidate);
                self.counters.steps += 1;
                self.integrator.accepted(h_try, substepped);
                if !substepped {
                    self.substates.clear();
                }
                if !adaptive {
                    if h_try == h {
                        self.grid_steps += 1;
                    } else {
                        // A step cut short by the stop time starts a new grid there.
                        self.grid_start = target;
                        self.grid_steps = 0;
                    }
                }
                if lands || h_try == remaining {
                    self.state.t = target;
                } else if !adaptive {
                    self.state.t = self.grid_start + self.grid_steps as f64 * h;
                }
                let proposal = if adaptive {
                    self.integrator.propose(h_try, err, true)
                } else {
                    None
                };
                if let Some(proposal) = proposal {
                    // A step cut short by the stop time does not shrink the next one.
                    self.h = if h_try < h { h.max(proposal) } else { proposal }
                        .min(self.solver.dt_max)
                        .max(self.solver.dt_min);
                } else if adaptive {
                    let grow = if err > 0.0 {
                        0.9 * err.powf(-1.0 / order)
                    } else {
                        2.0
                    };
                    // A step cut short by the stop time does not shrink the next one.
                    let base = if h_try < h { h } else { h_try };
                    // Accepted steps shrink too: never below dt_min, where the
                    // next attempt either passes or fails naming the limit.
                    self.h = (base * grow.clamp(0.2, 2.0))
                        .min(self.solver.dt_max)
                        .max(self.solver.dt_min);
                }
                Ok(Step::Accepted {
                    from,
                    to: self.state.t,
                })
            }
            Ok(err) => {
                self.counters.rejected_steps += 1;
                self.h = match self.integrator.propose(h_try, err, false) {
                    Some(proposal) => proposal.min(0.9 * h_try),
                    None => h_try * (0.9 * err.powf(-1.0 / order)).clamp(0.1, 0.9),
                };
                if self.h < self.solver.dt_min {
                    return Err(StepFailure::BelowMinimumStep {
                        time: self.time_at_resolution(self.state.t),
                        dt_min: self.solver.dt_min,
                        error: err,
                        h: h_try,
                    });
                }
                Ok(Step::Rejected {
                    h: h_try,
                    next_h: self.h,
                })
            }
            Err(cause) => {
                let cut = self.integrator.failure_cut();
                if adaptive && h_try * cut >= self.solver.dt_min {
                    self.counters.rejected_steps += 1;
                    self.h = h_try * cut;
                    return Ok(Step::Rejected {
                        h: h_try,
                        next_h: self.h,
                    });
                }
                Err(StepFailure::Step {
                    time: self.time_at_resolution(self.state.t),
                    h: h_try,
                    cause,
                    substeps: 0,
                    substep_failure: None,
                })
            }
        }
    }

    /// Retries a fixed step of `h` that failed whole in 2, 4, … up to
    /// [`MAX_SUBSTEPS`] substeps (none below dt_min). On success the
    /// candidate holds the state at the step's end, the state is unchanged
    /// and [`Self::substates`] the ends of the substeps; on failure the
    /// state is unchanged and the error says the finest division tried and
    /// where it failed.
    fn retry_in_substeps(&mut self, h: f64) -> Result<(), (u32, Option<SubstepFailure>)> {
        let start = self.state.clone();
        let mut finest = (0, None);
        let mut n = 2u32;
        while n <= MAX_SUBSTEPS && h / f64::from(n) >= self.solver.dt_min {
            let hs = h / f64::from(n);
            self.substates.clear();
            self.substates.push(start.clone());
            let mut failed = None;
            for i in 0..n {
                match self.attempt(hs) {
                    Ok(_) => {
                        self.candidate.t = start.t + f64::from(i + 1) * hs;
                        std::mem::swap(&mut self.state, &mut self.candidate);
                        self.substates.push(self.state.clone());
                        self.integrator.accepted(hs, false);
                    }
                    Err(cause) => {
                        failed = Some(SubstepFailure {
                            time: self.time_at_resolution(self.state.t),
                            index: i + 1,
                            cause,
                        });
                        break;
                    }
                }
            }
            self.counters.substeps += u64::from(n);
            match failed {
                None => {
                    self.counters.retried_steps += 1;
                    self.smallest_substep = self.smallest_substep.min(hs);
                    self.candidate.clone_from(&self.state);
                    self.state.clone_from(&start);
                    return Ok(());
                }
                Some(f) => {
                    self.state.clone_from(&start);
                    self.integrator.substeps_failed();
                    finest = (n, Some(f));
                }
            }
            n *= 2;
        }
        self.substates.clear();
        Err(finest)
    }
}

/// The breakpoints and kink times of the model's time profiles after
/// t = 0, increasing, each once: the joint's (rates, angles, origin), the
/// segments' lengths, the hub's torque and reference angle, and the loads'
/// scales.
fn profile_breakpoints(spec: &ModelSpec) -> Vec<f64> {
    let motion = &spec.motion;
    let angles = motion.rotation.iter().flat_map(|r| r.angles.iter());
    let lengths = spec.segments.iter().map(|s| &s.length);
    let hub = spec
        .hub
        .iter()
        .flat_map(|h| h.torque.iter().chain(h.control.as_ref().map(|c| &c.angle)));
    let loads = spec.loads.iter().filter_map(|l| l.scale.as_ref());
    let mut times: Vec<f64> = motion
        .omega
        .iter()
        .chain(&motion.origin)
        .flatten()
        .chain(angles)
        .chain(lengths)
        .chain(hub)
        .chain(loads)
        .flat_map(|p| {
            let s = p.smoothness();
            let kinks = s.kink_times();
            s.breakpoints.into_iter().chain(kinks)
        })
        .filter(|t| *t > 0.0 && t.is_finite())
        .collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    times
}

/// `t` rounded to the decimals of `step` (at most 12; `t` itself when the
/// step has none, e.g. 1/3).
pub fn round_to_resolution(t: f64, step: f64) -> f64 {
    match (0..=12).find(|&d| {
        let scaled = step.abs() * 10f64.powi(d);
        scaled >= 0.5 && (scaled - scaled.round()).abs() <= 1e-6 * scaled
    }) {
        Some(d) => {
            let p = 10f64.powi(d);
            let r = (t * p).round() / p;
            if r.is_finite() { r } else { t }
        }
        None => t,
    }
}

#[cfg(test)]
mod tests {
    use super::round_to_resolution;

    /// A time summed on the grid of dt = 4e-4 reads at dt's decimals; a
    /// step without decimals (1/3) leaves the time as it is.
    #[test]
    fn times_round_to_the_decimals_of_the_step() {
        let t = 8711.0 * 4e-4;
        assert_eq!(t.to_string(), "3.4844000000000004");
        assert_eq!(round_to_resolution(t, 4e-4).to_string(), "3.4844");
        assert_eq!(round_to_resolution(2.5, 1.0 / 3.0), 2.5);
        // A step far below one (dt_min = 2e-9) keeps its nine decimals.
        assert_eq!(round_to_resolution(1.452_367_891_234, 2e-9), 1.452_367_891);
        assert_eq!(round_to_resolution(0.1 + 0.2, 0.1).to_string(), "0.3");
        assert_eq!(round_to_resolution(1e300, 1e-3), 1e300);
    }
}
