//! A whole run: the variant picked from the model and run monomorphized, a
//! [`Stepper`] advanced to the end time, a record produced at every output
//! time, and a failure (no Newton convergence, a non-finite state) stopping
//! the run with its time and reason after every record so far has been
//! delivered. The observer of the records may stop the run early.

use crate::model::{InitialState, IntegratorKind, ModelSpec, SolverSpec};
use crate::range_watch::{RangeWatch, RunWarning};
use crate::solve::{Counters, InputError, State, Step, StepError, StepFailure, Stepper};
use crate::system::BeamSystem;
pub use crate::system::SetupError;
use flexbeam_generated::BeamElement;
use std::ops::ControlFlow;
use std::time::Instant;

/// What is recorded at each output time.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Record {
    /// Time, s.
    pub t: f64,
    /// Tip displacement in joint components (u, v, w), m.
    pub tip: [f64; 3],
    /// Internal axial force at the root (tension positive), N.
    pub root_axial_force: f64,
    /// Internal bending moment EI s'' of the active plane at the root, N m.
    pub root_bending_moment: f64,
    /// Kinetic energy of the material relative to the joint frame, `½∫ρA|ṗ|² dx`
    /// with the sliding and transport terms (the tip mass included), J: the
    /// energy balance's kinetic energy, `½ q̇ᵀ M q̇` for a fixed length.
    pub kinetic_energy: f64,
    /// Strain energy, J.
    pub strain_energy: f64,
    /// Total exposed length, m.
    pub length: f64,
    /// Absolute (inertial) position of the tip, m.
    pub tip_position: [f64; 3],
    /// Twist φ of the tip section, rad (0 for the planar fields).
    pub tip_phi: f64,
    /// Rotation of the tip section about the joint axes x, y, z, rad: for
    /// planar fields its one component about the plane's normal,
    /// `atan2(s', 1 + u')` (z for x-y; −atan2(w', 1 + u') about y for x-z;
    /// the slope s' for a linear model).
    pub tip_rotation: [f64; 3],
    /// The internal moment at the root in joint components (torque, about
    /// y, about z), N m (`system::RootForces::moment`).
    pub root_moment: [f64; 3],
    /// The torque the joint spends on the beam about the joint axes x, y,
    /// z, N m (`BeamSystem::joint_torque`): what the motion requires.
    pub joint_torque: [f64; 3],
    /// With a hub: its angle (rad), rate (rad/s) and the torque on it (N m).
    pub hub: Option<[f64; 3]>,
}

/// The frame of the joint components.
const JOINT: &str = "joint frame (with a hub: the frame turning with the hub)";

/// Every column of the time series, in order, the hub's three last
/// (written only with a hub): the one table the CSV header, its values and
/// `columns.json` are read from.
pub const COLUMNS: [Column; 25] = [
    Column {
        name: "t",
        unit: "s",
        frame: "",
        meaning: "simulated time, rounded to the decimals of output.every",
        value: |r| Some(r.t),
    },
    Column {
        name: "tip_u",
        unit: "m",
        frame: JOINT,
        meaning: "axial displacement of the tip along the joint x axis (negative: foreshortening), \
                 relative to the undeformed tip at the exposed length",
        value: |r| Some(r.tip[0]),
    },
    Column {
        name: "tip_v",
        unit: "m",
        frame: JOINT,
        meaning: "lateral displacement of the tip along the joint y axis (0 for fields x-z)",
        value: |r| Some(r.tip[1]),
    },
    Column {
        name: "tip_w",
        unit: "m",
        frame: JOINT,
        meaning: "lateral displacement of the tip along the joint z axis (0 for fields x-y)",
        value: |r| Some(r.tip[2]),
    },
    Column {
        name: "root_axial_force",
        unit: "N",
        frame: JOINT,
        meaning: "internal axial force at the root, tension positive (minus the clamp's axial \
                 reaction: the beam's inertia, gravity and loads included)",
        value: |r| Some(r.root_axial_force),
    },
    Column {
        name: "root_bending_moment",
        unit: "N m",
        frame: JOINT,
        meaning: "internal bending moment EI s'' at the root of the plane's lateral field s \
                 (v for x-y and the spatial fields, w for x-z): minus the clamp's reaction \
                 at the root slope",
        value: |r| Some(r.root_bending_moment),
    },
    Column {
        name: "kinetic_energy",
        unit: "J",
        frame: "relative to the joint frame",
        meaning: "kinetic energy of the beam's velocity field relative to the moving joint frame, \
                 1/2 integral of rho A |dp/dt|^2 dx with the sliding and transport terms and the \
                 tip mass (not the inertial kinetic energy): 1/2 q_dot^T M q_dot for a fixed \
                 length; the energy balance's kinetic energy",
        value: |r| Some(r.kinetic_energy),
    },
    Column {
        name: "strain_energy",
        unit: "J",
        frame: "",
        meaning: "strain energy of the whole beam under the model's measures and order",
        value: |r| Some(r.strain_energy),
    },
    Column {
        name: "length",
        unit: "m",
        frame: "",
        meaning: "total exposed length of the beam (constant unless a segment length varies)",
        value: |r| Some(r.length),
    },
    Column {
        name: "tip_x",
        unit: "m",
        frame: "inertial frame",
        meaning: "absolute position of the tip, x component (joint origin plus the deformed tip)",
        value: |r| Some(r.tip_position[0]),
    },
    Column {
        name: "tip_y",
        unit: "m",
        frame: "inertial frame",
        meaning: "absolute position of the tip, y component",
        value: |r| Some(r.tip_position[1]),
    },
    Column {
        name: "tip_z",
        unit: "m",
        frame: "inertial frame",
        meaning: "absolute position of the tip, z component",
        value: |r| Some(r.tip_position[2]),
    },
    Column {
        name: "tip_phi",
        unit: "rad",
        frame: "about the tip tangent",
        meaning: "twist of the tip section (0 for the planar fields)",
        value: |r| Some(r.tip_phi),
    },
    Column {
        name: "tip_rot_x",
        unit: "rad",
        frame: JOINT,
        meaning: "rotation vector of the tip section, x component (spatial fields; 0 when planar)",
        value: |r| Some(r.tip_rotation[0]),
    },
    Column {
        name: "tip_rot_y",
        unit: "rad",
        frame: JOINT,
        meaning: "rotation of the tip section about the joint y axis: -atan2(w', 1 + u') for \
                 fields x-z, the rotation vector's y component for spatial fields",
        value: |r| Some(r.tip_rotation[1]),
    },
    Column {
        name: "tip_rot_z",
        unit: "rad",
        frame: JOINT,
        meaning: "rotation of the tip section about the joint z axis: atan2(v', 1 + u') for \
                 fields x-y, the rotation vector's z component for spatial fields (the slope \
                 for a linear model)",
        value: |r| Some(r.tip_rotation[2]),
    },
    Column {
        name: "root_moment_x",
        unit: "N m",
        frame: JOINT,
        meaning: "internal moment at the root about x, the torque (the twist's reaction; 0 \
                 without twist): minus the clamp's reaction, balancing the beam's inertia, \
                 gravity and loads",
        value: |r| Some(r.root_moment[0]),
    },
    Column {
        name: "root_moment_y",
        unit: "N m",
        frame: JOINT,
        meaning: "internal moment at the root about y, -EI_y w'' to first order (the generalized \
                 reaction of the root slope w' for a nonlinear model)",
        value: |r| Some(r.root_moment[1]),
    },
    Column {
        name: "root_moment_z",
        unit: "N m",
        frame: JOINT,
        meaning: "internal moment at the root about z, EI_z v'' to first order (the generalized \
                 reaction of the root slope v' for a nonlinear model)",
        value: |r| Some(r.root_moment[2]),
    },
    Column {
        name: "joint_torque_x",
        unit: "N m",
        frame: JOINT,
        meaning: "torque the joint spends on the beam about x: the moment about the joint origin \
                 of the beam's inertia and gravity forces (tip mass and payload included) less \
                 that of the loads; what a prescribed motion requires of its drive",
        value: |r| Some(r.joint_torque[0]),
    },
    Column {
        name: "joint_torque_y",
        unit: "N m",
        frame: JOINT,
        meaning: "as joint_torque_x, about y",
        value: |r| Some(r.joint_torque[1]),
    },
    Column {
        name: "joint_torque_z",
        unit: "N m",
        frame: JOINT,
        meaning: "as joint_torque_x, about z (with a hub about z: tau - J_h theta_ddot - c theta_dot)",
        value: |r| Some(r.joint_torque[2]),
    },
    Column {
        name: "hub_angle",
        unit: "rad",
        frame: "about the hub axis, relative to the base",
        meaning: "the hub's angle",
        value: |r| r.hub.map(|h| h[0]),
    },
    Column {
        name: "hub_rate",
        unit: "rad/s",
        frame: "about the hub axis, relative to the base",
        meaning: "the hub's rate",
        value: |r| r.hub.map(|h| h[1]),
    },
    Column {
        name: "hub_torque",
        unit: "N m",
        frame: "about the hub axis",
        meaning: "the torque driving the hub (prescribed and controller)",
        value: |r| r.hub.map(|h| h[2]),
    },
];

impl Record {
    /// Column names, in the order of [`Record::values`] without a hub.
    pub const COLUMNS: [&'static str; 22] = names(0);

    /// The columns a hub adds after [`Record::COLUMNS`].
    pub const HUB_COLUMNS: [&'static str; 3] = names(Self::COLUMNS.len());

    /// The columns of a run with or without a hub, in order: their names,
    /// units, frames and meanings (the `columns.json` beside
    /// `timeseries.csv`).
    pub fn table(hub: bool) -> &'static [Column] {
        let hub_columns = if hub { Self::HUB_COLUMNS.len() } else { 0 };
        &COLUMNS[..Self::COLUMNS.len() + hub_columns]
    }

    /// The column names of a run with or without a hub.
    pub fn columns(hub: bool) -> Vec<&'static str> {
        Self::table(hub).iter().map(|c| c.name).collect()
    }

    /// The values, in the order of [`Record::columns`] (with the hub's
    /// when the record has a hub).
    pub fn values(&self) -> Vec<f64> {
        Self::table(self.hub.is_some())
            .iter()
            .filter_map(|c| (c.value)(self))
            .collect()
    }
}

/// The names of the `N` columns of [`COLUMNS`] from `first` on.
const fn names<const N: usize>(first: usize) -> [&'static str; N] {
    let mut out = [""; N];
    let mut i = 0;
    while i < N {
        out[i] = COLUMNS[first + i].name;
        i += 1;
    }
    out
}

/// One column of the time series: what `columns.json` says of it, and
/// where its value comes from.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct Column {
    /// The column's name in the CSV header.
    pub name: &'static str,
    /// Its unit (`m`, `N m`, …).
    pub unit: &'static str,
    /// The frame its components are in (empty for a scalar).
    pub frame: &'static str,
    /// What it is.
    pub meaning: &'static str,
    /// Its value in a record (`None`: a hub column of a record without a
    /// hub).
    #[serde(skip)]
    pub value: fn(&Record) -> Option<f64>,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "status", rename_all = "kebab-case")]
pub enum Outcome {
    /// Reached t_end.
    Completed,
    /// The observer asked to stop.
    Stopped {
        /// Time of the last record, s.
        time: f64,
    },
    /// Stopped at a step boundary because the run was interrupted (a
    /// signal): the records so far are whole.
    Interrupted {
        /// Simulated time reached (the last accepted step), s.
        time: f64,
    },
    /// Stopped early: the start could not be set up or a step failed.
    Failed {
        /// Time of the last accepted state, s.
        time: f64,
        /// Why (written as its message, `reason`, in a summary).
        #[serde(rename = "reason", serialize_with = "as_message")]
        failure: Box<RunFailure>,
    },
}

/// Serializes a failure as its message.
fn as_message<S: serde::Serializer>(failure: &RunFailure, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(failure)
}

/// Why a run stopped early ([`Outcome::Failed`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RunFailure {
    /// The state to start from could not be set up.
    #[error(transparent)]
    Start(#[from] StartError),
    /// A step failed and could not be retried.
    #[error("{failure}{}", .remedy.as_ref().map_or_else(String::new, |r| format!("; {r}")))]
    Step {
        /// The failing step.
        failure: StepFailure,
        /// What to try, where it is clear: the limit hit and the setting
        /// that moves it.
        remedy: Option<String>,
    },
}

/// Why a run cannot start where it was asked to ([`Start`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StartError {
    /// The model's initial state cannot be computed.
    #[error("initial state (initial.state = \"{initial}\"): {error}")]
    Initial {
        /// The initial state asked for.
        initial: InitialState,
        /// Why it failed.
        error: StepError,
    },
    /// The modes cannot be computed.
    #[error(transparent)]
    Modal(#[from] crate::modal::ModalError),
    /// The mode asked for is not one of the model's.
    #[error("mode {mode}: the model has modes 1 to {available}")]
    NoMode {
        /// The mode asked for.
        mode: usize,
        /// How many modes the model has.
        available: usize,
    },
    /// The tip amplitude is not a finite number > 0.
    #[error("tip amplitude {0} m: expected a finite number > 0")]
    Amplitude(f64),
    /// The mode leaves the tip where it is, so no amplitude scales it.
    #[error("initial state (a mode shape): the mode does not move the tip")]
    StillTip,
    /// The mode's state cannot be set (its accelerations).
    #[error("initial state (a mode shape): {0}")]
    Shape(StepError),
}

/// Why [`simulate`] could not run a model.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The model cannot be set up.
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// The start asked for is not possible (a mode the model lacks, an
    /// amplitude that is not a number > 0, modes that cannot be computed).
    #[error(transparent)]
    Start(#[from] StartError),
}

impl From<crate::modal::ModalError> for RunError {
    fn from(e: crate::modal::ModalError) -> Self {
        RunError::Start(e.into())
    }
}

/// Where a run starts.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Start {
    /// The model's initial state (`initial.state`: at rest, or the static
    /// equilibrium).
    #[default]
    Initial,
    /// Released at rest at t = 0 from the model's mode `mode` (1 the
    /// lowest, at the model's initial spin about z,
    /// [`crate::modal::modes_of`]), scaled so that the tip's largest
    /// displacement component is `tip_amplitude` m: a free vibration. For a
    /// linear model (order 2) without motion or damping the exact response
    /// is the mode turning at its own frequency, `q(t) = φ cos ωt`: what
    /// the phase error of an integrator is measured against.
    Mode {
        /// The mode, 1 the lowest.
        mode: usize,
        /// The tip's largest displacement component, m.
        tip_amplitude: f64,
    },
}

/// How a run goes, besides its model: where it starts, how often it
/// records, and what it asks and tells while it runs. The default starts
/// from the model's initial state (a [`Simulation`]: from the state it
/// holds), records every `output.every` and is never interrupted.
///
/// ```
/// # use flexbeam::simulate::{RunOptions, Start};
/// let stop = || false;
/// let options = RunOptions::default()
///     .start(Start::Mode { mode: 1, tip_amplitude: 0.01 })
///     .every(1e-3)
///     .interrupted(&stop);
/// # let _ = options;
/// ```
#[derive(Default)]
pub struct RunOptions<'a> {
    /// Where the run starts (`None`: [`Start::Initial`] for [`simulate`];
    /// the state it holds for [`Simulation::run`]).
    pub start: Option<Start>,
    /// The record interval, s (`None`: the model's `output.every`).
    pub every: Option<f64>,
    /// Asked after every step attempt: a yes stops the run there, at a
    /// step boundary, as [`Outcome::Interrupted`] at the last accepted time.
    pub interrupted: Option<&'a dyn Fn() -> bool>,
    /// Given each model-range warning ([`crate::range_watch`]) as soon as
    /// it is raised (each kind once per run; [`RunResult::warnings`] and
    /// [`Simulation::warnings`] keep them all).
    pub warned: Option<&'a mut dyn FnMut(&RunWarning)>,
}

impl<'a> RunOptions<'a> {
    /// Starts the run at `start`.
    #[must_use]
    pub fn start(mut self, start: Start) -> Self {
        self.start = Some(start);
        self
    }

    /// Records every `every` s.
    #[must_use]
    pub fn every(mut self, every: f64) -> Self {
        self.every = Some(every);
        self
    }

    /// Asks `interrupted` after every step attempt.
    #[must_use]
    pub fn interrupted(mut self, interrupted: &'a dyn Fn() -> bool) -> Self {
        self.interrupted = Some(interrupted);
        self
    }

    /// Hands each model-range warning to `warned` as it is raised.
    #[must_use]
    pub fn warned(mut self, warned: &'a mut dyn FnMut(&RunWarning)) -> Self {
        self.warned = Some(warned);
        self
    }
}

/// A start made ready: a mode resolved to its shape.
enum Prepared {
    /// The model's initial state.
    Initial,
    /// At rest in this shape (by global unknown), scaled to a tip amplitude, m.
    Shape { shape: Vec<f64>, tip_amplitude: f64 },
}

impl Prepared {
    /// `start` made ready for `spec`: a mode's shape computed.
    fn new(spec: &ModelSpec, start: Start) -> Result<Self, StartError> {
        let Start::Mode {
            mode,
            tip_amplitude,
        } = start
        else {
            return Ok(Prepared::Initial);
        };
        if !(tip_amplitude.is_finite() && tip_amplitude > 0.0) {
            return Err(StartError::Amplitude(tip_amplitude));
        }
        let omega = crate::modal::initial_spin(spec);
        let available = crate::modal::unknowns(spec)?;
        if mode == 0 || mode > available {
            return Err(StartError::NoMode { mode, available });
        }
        let mut modes = crate::modal::modes(spec, omega, mode)?;
        let shape = std::mem::take(&mut modes.modes[mode - 1].shape);
        Ok(Prepared::Shape {
            shape,
            tip_amplitude,
        })
    }
}

/// Extremes over the history: every accepted step and every record (so a
/// coarse output interval does not hide a peak between rows).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Extremes {
    /// Largest |tip_v|, m.
    pub max_abs_tip_v: f64,
    /// Largest |tip_w|, m.
    pub max_abs_tip_w: f64,
    /// Smallest tip_u (most negative: foreshortening), m.
    pub min_tip_u: f64,
    /// Largest tip_u, m.
    pub max_tip_u: f64,
    /// Largest |root bending moment|, N m.
    pub max_abs_root_bending_moment: f64,
    /// Largest root axial force, N.
    pub max_root_axial_force: f64,
}

impl Extremes {
    /// Takes a record into the extremes.
    pub fn update(&mut self, r: &Record) {
        self.update_with(r.tip, r.root_axial_force, r.root_bending_moment);
    }

    /// Takes a tip displacement (u, v, w) and the root's axial force and
    /// bending moment into the extremes.
    pub fn update_with(&mut self, tip: [f64; 3], axial: f64, bending: f64) {
        self.max_abs_tip_v = self.max_abs_tip_v.max(tip[1].abs());
        self.max_abs_tip_w = self.max_abs_tip_w.max(tip[2].abs());
        self.min_tip_u = self.min_tip_u.min(tip[0]);
        self.max_tip_u = self.max_tip_u.max(tip[0]);
        self.max_abs_root_bending_moment = self.max_abs_root_bending_moment.max(bending.abs());
        self.max_root_axial_force = self.max_root_axial_force.max(axial);
    }
}

/// The result of a run.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RunResult {
    /// How it ended.
    pub outcome: Outcome,
    /// Variant that ran.
    pub variant: String,
    /// Number of global unknowns.
    pub unknowns: usize,
    /// Step, iteration and factorization counts.
    pub counters: Counters,
    /// Wall time of the integration, s.
    pub wall_time: f64,
    /// Extremes over every accepted step and every record.
    pub extremes: Extremes,
    /// Number of records delivered.
    pub records: u64,
    /// The smallest substep of a fixed step retried in substeps, s (`None`:
    /// no step was retried; their number is `counters.retried_steps`).
    pub smallest_substep: Option<f64>,
    /// The model-range warnings raised during the run.
    pub warnings: Vec<RunWarning>,
}

/// A simulation: a [`Stepper`] and the records it produces.
pub struct Simulation {
    stepper: Stepper,
    /// Where interpolated states are built.
    dense: State,
    /// Extremes over the accepted steps and records of [`Simulation::run`].
    extremes: Extremes,
    /// What a failure's remedy depends on beyond the solver.
    model: ModelHints,
    /// The model's range checks ([`crate::range_watch`]).
    watch: RangeWatch,
    /// The model, for the checks at a run's start.
    spec: ModelSpec,
    /// How many of the watch's warnings were handed on while running.
    warnings_told: usize,
}

/// What the remedies of a failure depend on: the model's order and mesh.
#[derive(Clone, Copy, Debug)]
struct ModelHints {
    order: u8,
    elements: usize,
}

impl Simulation {
    /// Sets up a model at t = 0 (the initial state is not yet computed).
    ///
    /// # Errors
    /// If no variant is generated for the model or its reference motion
    /// cannot be built.
    pub fn new(spec: &ModelSpec) -> Result<Self, SetupError> {
        Ok(Self::with_stepper(spec, Stepper::new(spec)?))
    }

    /// [`Simulation::new`] with the generated variant `K` whatever the model
    /// names ([`BeamSystem::of`]).
    ///
    /// # Errors
    /// If the reference motion cannot be built.
    pub fn of<K: BeamElement>(spec: &ModelSpec) -> Result<Self, SetupError> {
        Ok(Self::with_stepper(spec, Stepper::of::<K>(spec)?))
    }

    /// A simulation of `spec` driven by `stepper`, set up from it.
    fn with_stepper(spec: &ModelSpec, stepper: Stepper) -> Self {
        let dense = stepper.state().clone();
        Simulation {
            stepper,
            dense,
            extremes: Extremes::default(),
            model: ModelHints {
                order: spec.order,
                elements: spec.segments.iter().map(|s| s.elements).sum(),
            },
            watch: RangeWatch::new(spec),
            spec: spec.clone(),
            warnings_told: 0,
        }
    }

    /// Extremes over every accepted step and every record of the runs so far.
    pub fn extremes(&self) -> Extremes {
        self.extremes
    }

    /// The model-range warnings raised so far ([`crate::range_watch`]).
    pub fn warnings(&self) -> &[RunWarning] {
        self.watch.warnings()
    }

    /// Hands each warning raised since the last call to `warned`.
    fn tell_warnings(&mut self, warned: &mut dyn FnMut(&RunWarning)) {
        for w in &self.watch.warnings()[self.warnings_told..] {
            warned(w);
        }
        self.warnings_told = self.watch.warnings().len();
    }

    /// Takes the current state (the end of an accepted step) into the
    /// extremes: the tip and the root forces only, cheaper than a record.
    fn watch_step(&mut self) {
        let (system, _, s) = self.stepper.system_and_parts();
        system.set_time(s.t);
        system.sync_hub(&s.q, &s.q_dot, &s.q_ddot);
        let root = system.root_forces(&s.q, &s.q_dot, &s.q_ddot);
        let tip = system.tip_displacement(&s.q);
        let length = system.total_length();
        let t = s.t;
        self.extremes.update_with(tip, root.axial, root.bending);
        let t = self.stepper.time_at_resolution(t);
        self.watch.observe(t, tip, length);
    }

    /// The stepper: one step at a time, interpolation, stop time, counters.
    pub fn stepper(&mut self) -> &mut Stepper {
        &mut self.stepper
    }

    /// The assembled system.
    pub fn system(&mut self) -> &mut BeamSystem {
        self.stepper.system()
    }

    /// The assembled system, read only, and the current state, borrowed
    /// together ([`Stepper::system_and_state`]).
    pub fn system_and_state(&self) -> (&BeamSystem, &State) {
        self.stepper.system_and_state()
    }

    /// The current state.
    pub fn state(&self) -> &State {
        self.stepper.state()
    }

    /// Replaces the state (e.g. to start a free vibration from a given shape);
    /// the accelerations are made consistent.
    ///
    /// # Errors
    /// If the mass matrix is singular or the state not finite.
    pub fn set_state(&mut self, q: &[f64], q_dot: &[f64]) -> Result<(), StepError> {
        self.stepper.set_state(q, q_dot)
    }

    /// Makes one attempt to advance the state towards the stop time
    /// ([`Stepper::step`]).
    ///
    /// # Errors
    /// A [`StepFailure`] when the step fails and cannot be retried.
    pub fn step(&mut self) -> Result<Step, StepFailure> {
        self.stepper.step()
    }

    /// Sets the torque the program applies to the hub from now on
    /// ([`Stepper::set_hub_torque`]).
    ///
    /// # Errors
    /// As [`Stepper::set_hub_torque`].
    pub fn set_hub_torque(&mut self, torque: f64) -> Result<(), InputError> {
        self.stepper.set_hub_torque(torque)
    }

    /// Sets the scale of a `[[load]]` table from now on
    /// ([`Stepper::set_load_scale`]).
    ///
    /// # Errors
    /// As [`Stepper::set_load_scale`].
    pub fn set_load_scale(&mut self, table: usize, scale: Option<f64>) -> Result<(), InputError> {
        self.stepper.set_load_scale(table, scale)
    }

    /// Sets the next target of a joint the program drives: its angle, rate
    /// and acceleration about the driven axis at `time`, reached along a
    /// quintic ([`Stepper::set_joint_motion`], which has an example).
    ///
    /// # Errors
    /// As [`Stepper::set_joint_motion`].
    pub fn set_joint_motion(
        &mut self,
        time: f64,
        target: crate::motion::Sample,
    ) -> Result<(), InputError> {
        self.stepper.set_joint_motion(time, target)
    }

    /// Computes the initial state the model asks for.
    ///
    /// # Errors
    /// If the static equilibrium or the initial accelerations fail.
    pub fn initialize(&mut self, initial: crate::model::InitialState) -> Result<(), StepError> {
        self.stepper.initialize(initial)
    }

    /// The record of the current state.
    pub fn record(&mut self) -> Record {
        let (system, _, state) = self.stepper.system_and_parts();
        record_of(system, state)
    }

    /// Counters so far.
    pub fn counters(&self) -> Counters {
        self.stepper.counters()
    }

    /// The record at `t` within the last accepted step.
    fn record_at(&mut self, t: f64) -> Record {
        self.stepper.interpolate(t, &mut self.dense);
        let (system, _, _) = self.stepper.system_and_parts();
        record_of(system, &self.dense)
    }

    /// Integrates to the model's t_end, calling `observe` at the current
    /// time and at every multiple of the record interval after it (and at
    /// t_end); with [`RunOptions::start`] the state is set there first.
    /// Steps go their own way (fixed ones stay uniform); records in between
    /// are interpolated. `observe` returns [`ControlFlow::Break`] to stop
    /// the run ([`Outcome::Stopped`]); a failing step ends it as
    /// [`Outcome::Failed`], after every record before it was delivered.
    ///
    /// Record times are `k · every` rounded to the decimals of `every` (so
    /// `2999 · 0.01` is recorded as `29.99`, not `29.990000000000002`), and
    /// `t_end` itself.
    pub fn run(
        &mut self,
        mut options: RunOptions<'_>,
        observe: &mut dyn FnMut(&Record) -> ControlFlow<()>,
    ) -> Outcome {
        let Some(start) = options.start.take() else {
            return self.run_from_here(options, observe);
        };
        let started = Prepared::new(&self.spec, start).and_then(|s| self.begin(s));
        self.run_started(started, options, observe)
    }

    /// Sets the state where `start` says.
    fn begin(&mut self, start: Prepared) -> Result<(), StartError> {
        match start {
            Prepared::Initial => {
                let initial = self.spec.initial;
                self.initialize(initial)
                    .map_err(|error| StartError::Initial { initial, error })
            }
            Prepared::Shape {
                shape,
                tip_amplitude,
            } => self.start_from_shape(&shape, tip_amplitude),
        }
    }

    /// Runs on from a start that was just set up (or failed): a failed
    /// start fails the run at t = 0, an interruption before the first
    /// record stops it there.
    fn run_started(
        &mut self,
        started: Result<(), StartError>,
        options: RunOptions<'_>,
        observe: &mut dyn FnMut(&Record) -> ControlFlow<()>,
    ) -> Outcome {
        match started {
            Err(e) => Outcome::Failed {
                time: 0.0,
                failure: Box::new(e.into()),
            },
            Ok(()) if options.interrupted.is_some_and(|i| i()) => {
                Outcome::Interrupted { time: 0.0 }
            }
            Ok(()) => self.run_from_here(options, observe),
        }
    }

    /// [`Simulation::run`] from the state the simulation holds.
    fn run_from_here(
        &mut self,
        options: RunOptions<'_>,
        observe: &mut dyn FnMut(&Record) -> ControlFlow<()>,
    ) -> Outcome {
        let every = options.every.unwrap_or(self.spec.output.every);
        let interrupted = options.interrupted.unwrap_or(&|| false);
        let mut ignore = |_: &RunWarning| {};
        let warned = options.warned.unwrap_or(&mut ignore);
        let t_end = self.stepper.solver().t_end;
        self.stepper.set_stop_time(t_end);
        let eps = 1e-12 * t_end.max(1.0);
        let decimals = decimal_places(every);
        let t0 = self.stepper.state().t;
        let (system, _, _) = self.stepper.system_and_parts();
        self.watch.check_steps_per_period(system, &self.spec, t0);
        let first = self.record();
        self.extremes.update(&first);
        self.watch.observe(first.t, first.tip, first.length);
        self.tell_warnings(warned);
        if observe(&first).is_break() {
            return Outcome::Stopped { time: first.t };
        }
        let mut k_out = 1u64;
        let mut last_recorded = self.stepper.state().t;
        loop {
            if interrupted() {
                return Outcome::Interrupted {
                    time: self.stepper.time_at_resolution(self.stepper.state().t),
                };
            }
            match self.stepper.step() {
                Ok(Step::AtStopTime) => return Outcome::Completed,
                Ok(Step::Rejected { .. }) => {}
                Ok(Step::Accepted { to, .. }) => {
                    self.watch_step();
                    self.tell_warnings(warned);
                    // Every output time passed by this step, and t_end itself
                    // if it is not a multiple of `every`.
                    loop {
                        let mut t_out = k_out as f64 * every;
                        if let Some(d) = decimals {
                            t_out = round_to_decimals(t_out, d);
                        }
                        if t_out > t_end + eps {
                            if last_recorded >= t_end - eps {
                                break;
                            }
                            t_out = t_end;
                        }
                        if t_out > to + eps {
                            break;
                        }
                        let mut r = if (t_out - to).abs() <= eps {
                            self.record()
                        } else {
                            self.record_at(t_out)
                        };
                        r.t = t_out;
                        self.extremes.update(&r);
                        if observe(&r).is_break() {
                            return Outcome::Stopped { time: r.t };
                        }
                        last_recorded = t_out;
                        k_out += 1;
                    }
                }
                Err(failure) => {
                    return Outcome::Failed {
                        time: failure.time(),
                        failure: Box::new(RunFailure::Step {
                            remedy: remedy(&failure, self.stepper.solver(), self.model),
                            failure,
                        }),
                    };
                }
            }
        }
    }
}

/// The fewest decimals (up to 12) that write `x` to a millionth of their
/// last digit, if any: the resolution of the output times `k · x`.
fn decimal_places(x: f64) -> Option<i32> {
    (0..=12).find(|&d| {
        let scaled = x * 10f64.powi(d);
        (scaled - scaled.round()).abs() <= 1e-6
    })
}

/// `x` rounded to `d` decimals: the `f64` nearest the decimal number.
fn round_to_decimals(x: f64, d: i32) -> f64 {
    let p = 10f64.powi(d);
    (x * p).round() / p
}

/// What to try after a failing step, where it is clear: the limit hit and
/// the setting that moves it.
fn remedy(failure: &StepFailure, solver: &SolverSpec, model: ModelHints) -> Option<String> {
    let adaptive = solver.adaptive || solver.integrator == IntegratorKind::RungeKutta45;
    let order_hint = match model.order {
        3 => Some(
            "order 3 keeps a flaw at large deflection (docs/FORMULATION.md section 2): \
             try model.order = 4 or the whole energy (the default)",
        ),
        2 => Some(
            "the linear model (order 2) diverges where the response is nonlinear (a spin above \
             the first bending frequency): try model.order = 4 or the default",
        ),
        _ => None,
    };
    let text = match failure {
        StepFailure::BelowMinimumStep { dt_min, .. } => {
            let integrator = if solver.integrator == IntegratorKind::RungeKutta45 {
                ", or the implicit solver.integrator = \"generalized-alpha\" for a stiff beam"
            } else {
                ""
            };
            let cause = order_hint.map_or_else(
                || "the response changes faster than the tolerance allows".to_owned(),
                |h| format!("the response may be blowing up: {h}"),
            );
            format!(
                "the limit hit is solver.dt_min = {dt_min:e} s; {cause}; else try a looser \
                 solver.tolerance (now {:e}) or a smaller solver.dt_min{integrator}",
                solver.tolerance
            )
        }
        StepFailure::Step { h, cause, .. } => {
            let fatal = match cause {
                StepError::NoConvergence { .. } | StepError::NonFinite => true,
                StepError::Singular(_) => false,
            };
            if adaptive {
                format!(
                    "the adaptive step was cut to {h:e} s, within a quarter of the limit \
                     solver.dt_min = {:e} s{}",
                    solver.dt_min,
                    order_hint.map_or_else(
                        || {
                            format!(
                                ": the beam's response is not resolved; try more elements \
                                 (now {}) or a smaller solver.dt_min",
                                model.elements
                            )
                        },
                        |h| format!("; {h}")
                    )
                )
            } else if fatal {
                // The trapezoidal rule's energy can grow on a nonlinear beam
                // (Simo & Tarnow 1992), which no Newton step cures.
                let energy = if solver.integrator == IntegratorKind::GeneralizedAlpha
                    && solver.rho_inf == 1.0
                    && model.order > 2
                {
                    "; at solver.rho_inf = 1 the energy of a nonlinear beam can grow \
                     step by step (the trapezoidal rule's instability): try \
                     solver.rho_inf = 0.9 or solver.integrator = \"energy-conserving\""
                } else {
                    ""
                };
                format!(
                    "try a smaller step (solver.dt = {:e}) or adaptive stepping \
                     (solver.adaptive = true){energy}{}",
                    solver.dt / 4.0,
                    order_hint.map_or_else(String::new, |h| format!("; {h}"))
                )
            } else {
                return order_hint.map(str::to_owned);
            }
        }
    };
    Some(text)
}

/// The record of a state (the system's inputs are moved to its time).
pub(crate) fn record_of(system: &mut BeamSystem, s: &State) -> Record {
    let t = s.t;
    system.set_time(t);
    system.sync_hub(&s.q, &s.q_dot, &s.q_ddot);
    let root = system.root_forces(&s.q, &s.q_dot, &s.q_ddot);
    let joint_torque = system.joint_torque(&s.q, &s.q_dot, &s.q_ddot);
    let hub = system.hub_index().map(|i| {
        let torque = system.hub_torque(&s.q, &s.q_dot).unwrap_or(0.0);
        [s.q[i], s.q_dot[i], torque]
    });
    let kinetic = system.kinetic_energy(&s.q, &s.q_dot);
    let tip = system.tip_displacement(&s.q);
    let length = system.total_length();
    let strain = system.strain_energy(&s.q);
    let motion = system.motion();
    let origin = motion.origin(t);
    let relative = motion.to_inertial(
        t,
        system.joint_to_base(&s.q, [length + tip[0], tip[1], tip[2]]),
    );
    Record {
        t,
        tip,
        root_axial_force: root.axial,
        root_bending_moment: root.bending,
        root_moment: root.moment,
        kinetic_energy: kinetic,
        strain_energy: strain,
        length,
        tip_position: std::array::from_fn(|k| origin[k] + relative[k]),
        tip_phi: system.tip_twist(&s.q),
        tip_rotation: system.tip_rotation(&s.q),
        joint_torque,
        hub,
    }
}

/// Runs a model with its generated variant from `options.start` (the
/// model's initial state by default), delivering every record to
/// `observe` as it is produced ([`Simulation::run`]).
///
/// ```no_run
/// # use flexbeam::simulate::{simulate, RunOptions};
/// # use std::ops::ControlFlow;
/// let spec = flexbeam::scene::load(std::path::Path::new("scenes/kane-spin-up.toml"), &[])?;
/// let mut peak = 0.0_f64;
/// let result = simulate(&spec, RunOptions::default(), &mut |r| {
///     peak = peak.max(r.tip[1].abs());
///     ControlFlow::Continue(())
/// })?;
/// println!("{:?}: largest |tip_v| {peak} m", result.outcome);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// If the model cannot be set up, or the start asked for is not possible
/// (a mode the model lacks, an amplitude that is not a number > 0).
pub fn simulate(
    spec: &ModelSpec,
    mut options: RunOptions<'_>,
    observe: &mut dyn FnMut(&Record) -> ControlFlow<()>,
) -> Result<RunResult, RunError> {
    let variant = SetupError::variant_of(spec)?;
    let start = Prepared::new(spec, options.start.take().unwrap_or_default())?;
    let started = Instant::now();
    let mut sim = Simulation::new(spec)?;
    let mut records = 0u64;
    let mut counted = |r: &Record| {
        records += 1;
        observe(r)
    };
    let begun = sim.begin(start);
    let outcome = sim.run_started(begun, options, &mut counted);
    Ok(RunResult {
        outcome,
        variant,
        unknowns: sim.system().unknowns(),
        counters: sim.counters(),
        wall_time: started.elapsed().as_secs_f64(),
        extremes: sim.extremes(),
        records,
        smallest_substep: sim.stepper().smallest_substep(),
        warnings: sim.warnings().to_vec(),
    })
}

impl Simulation {
    /// Sets the state to `shape` scaled so that its largest tip
    /// displacement component is `tip_amplitude`, at rest.
    fn start_from_shape(&mut self, shape: &[f64], tip_amplitude: f64) -> Result<(), StartError> {
        let tip = self.system().tip_displacement(shape);
        let largest = tip.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        if largest == 0.0 {
            return Err(StartError::StillTip);
        }
        let q: Vec<f64> = shape.iter().map(|x| x * tip_amplitude / largest).collect();
        let q_dot = vec![0.0; q.len()];
        self.set_state(&q, &q_dot).map_err(StartError::Shape)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_column_reads_its_own_field_in_order() {
        let r = Record {
            t: 1.0,
            tip: [2.0, 3.0, 4.0],
            root_axial_force: 5.0,
            root_bending_moment: 6.0,
            kinetic_energy: 7.0,
            strain_energy: 8.0,
            length: 9.0,
            tip_position: [10.0, 11.0, 12.0],
            tip_phi: 13.0,
            tip_rotation: [14.0, 15.0, 16.0],
            root_moment: [17.0, 18.0, 19.0],
            joint_torque: [20.0, 21.0, 22.0],
            hub: Some([23.0, 24.0, 25.0]),
        };
        let expected: Vec<f64> = (1..=25).map(f64::from).collect();
        assert_eq!(r.values(), expected);
        assert_eq!(Record { hub: None, ..r }.values(), expected[..22]);
        assert_eq!(Record::columns(true).len(), 25);
        assert_eq!(Record::columns(false), Record::COLUMNS);
        assert_eq!(Record::columns(true)[22..], Record::HUB_COLUMNS);
        let mut names = Record::columns(true);
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), 25, "column names are unique");
        for c in &COLUMNS {
            assert!(!c.unit.is_empty() && !c.meaning.is_empty(), "{}", c.name);
        }
    }

    #[test]
    fn output_times_round_to_the_decimals_of_the_interval() {
        assert_eq!(decimal_places(0.01), Some(2));
        assert_eq!(decimal_places(2.0), Some(0));
        assert_eq!(decimal_places(2.5e-4), Some(5));
        assert_eq!(decimal_places(1.0 / 3.0), None);
        assert_ne!(2999.0 * 0.01, 29.99);
        assert_eq!(round_to_decimals(2999.0 * 0.01, 2), 29.99);
        assert_eq!(round_to_decimals(3.0 * 0.1, 1).to_string(), "0.3");
    }

    #[test]
    fn a_failed_fixed_step_suggests_a_smaller_or_adaptive_step() {
        let solver = SolverSpec::new(2e-3, 30.0);
        let hints = ModelHints {
            order: 6,
            elements: 10,
        };
        let failure = StepFailure::Step {
            time: 1.0,
            h: 2e-3,
            cause: StepError::NonFinite,
            substeps: 0,
            substep_failure: None,
        };
        let text = remedy(&failure, &solver, hints).unwrap();
        assert!(
            text.contains("solver.dt = 5e-4") && text.contains("solver.adaptive = true"),
            "{text}"
        );
        let mut adaptive = solver;
        adaptive.adaptive = true;
        let text = remedy(&failure, &adaptive, hints).unwrap();
        assert!(text.contains("more elements (now 10)"), "{text}");
        let text = remedy(&failure, &solver, ModelHints { order: 3, ..hints }).unwrap();
        assert!(text.contains("try model.order = 4"), "{text}");
        assert!(!text.contains("energy-conserving"), "{text}");
        // At ρ∞ = 1 a nonlinear model is pointed to the dissipative and the
        // energy-conserving schemes as well; a linear one is not.
        let mut trapezoidal = solver;
        trapezoidal.rho_inf = 1.0;
        let text = remedy(&failure, &trapezoidal, hints).unwrap();
        assert!(
            text.contains("solver.dt = 5e-4")
                && text.contains("solver.rho_inf = 0.9")
                && text.contains("solver.integrator = \"energy-conserving\""),
            "{text}"
        );
        let text = remedy(&failure, &trapezoidal, ModelHints { order: 2, ..hints }).unwrap();
        assert!(!text.contains("energy-conserving"), "{text}");
    }
}
