//! A whole run: the variant picked from the model and run monomorphized, a
//! [`Stepper`] advanced to the end time, a record produced at every output
//! time, and a failure (no Newton convergence, a non-finite state) stopping
//! the run with its time and reason after every record so far has been
//! delivered. The observer of the records may stop the run early.

use crate::model::{IntegratorKind, ModelSpec, SolverSpec};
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

impl Record {
    /// Column names, in the order of [`Record::values`] without a hub.
    pub const COLUMNS: [&'static str; 22] = [
        "t",
        "tip_u",
        "tip_v",
        "tip_w",
        "root_axial_force",
        "root_bending_moment",
        "kinetic_energy",
        "strain_energy",
        "length",
        "tip_x",
        "tip_y",
        "tip_z",
        "tip_phi",
        "tip_rot_x",
        "tip_rot_y",
        "tip_rot_z",
        "root_moment_x",
        "root_moment_y",
        "root_moment_z",
        "joint_torque_x",
        "joint_torque_y",
        "joint_torque_z",
    ];

    /// The columns a hub adds after [`Record::COLUMNS`].
    pub const HUB_COLUMNS: [&'static str; 3] = ["hub_angle", "hub_rate", "hub_torque"];

    /// The column names of a run with or without a hub.
    pub fn columns(hub: bool) -> Vec<&'static str> {
        let mut c = Self::COLUMNS.to_vec();
        if hub {
            c.extend(Self::HUB_COLUMNS);
        }
        c
    }

    /// What each column of [`Record::columns`] is, in the same order: its
    /// unit, the frame of its components and its meaning (the
    /// `columns.json` beside `timeseries.csv`).
    pub fn column_descriptions(hub: bool) -> Vec<ColumnDescription> {
        const JOINT: &str = "joint frame (with a hub: the frame turning with the hub)";
        let c = |name, unit, frame, meaning| ColumnDescription {
            name,
            unit,
            frame,
            meaning,
        };
        let mut out = vec![
            c(
                "t",
                "s",
                "",
                "simulated time, rounded to the decimals of output.every",
            ),
            c(
                "tip_u",
                "m",
                JOINT,
                "axial displacement of the tip along the joint x axis (negative: foreshortening), \
                 relative to the undeformed tip at the exposed length",
            ),
            c(
                "tip_v",
                "m",
                JOINT,
                "lateral displacement of the tip along the joint y axis (0 for fields x-z)",
            ),
            c(
                "tip_w",
                "m",
                JOINT,
                "lateral displacement of the tip along the joint z axis (0 for fields x-y)",
            ),
            c(
                "root_axial_force",
                "N",
                JOINT,
                "internal axial force at the root, tension positive (minus the clamp's axial \
                 reaction: the beam's inertia, gravity and loads included)",
            ),
            c(
                "root_bending_moment",
                "N m",
                JOINT,
                "internal bending moment EI s'' at the root of the plane's lateral field s \
                 (v for x-y and the spatial fields, w for x-z): minus the clamp's reaction \
                 at the root slope",
            ),
            c(
                "kinetic_energy",
                "J",
                "relative to the joint frame",
                "kinetic energy of the beam's velocity field relative to the moving joint frame, \
                 1/2 integral of rho A |dp/dt|^2 dx with the sliding and transport terms and the \
                 tip mass (not the inertial kinetic energy): 1/2 q_dot^T M q_dot for a fixed \
                 length; the energy balance's kinetic energy",
            ),
            c(
                "strain_energy",
                "J",
                "",
                "strain energy of the whole beam under the model's measures and order",
            ),
            c(
                "length",
                "m",
                "",
                "total exposed length of the beam (constant unless a segment length varies)",
            ),
            c(
                "tip_x",
                "m",
                "inertial frame",
                "absolute position of the tip, x component (joint origin plus the deformed tip)",
            ),
            c(
                "tip_y",
                "m",
                "inertial frame",
                "absolute position of the tip, y component",
            ),
            c(
                "tip_z",
                "m",
                "inertial frame",
                "absolute position of the tip, z component",
            ),
            c(
                "tip_phi",
                "rad",
                "about the tip tangent",
                "twist of the tip section (0 for the planar fields)",
            ),
            c(
                "tip_rot_x",
                "rad",
                JOINT,
                "rotation vector of the tip section, x component (spatial fields; 0 when planar)",
            ),
            c(
                "tip_rot_y",
                "rad",
                JOINT,
                "rotation of the tip section about the joint y axis: -atan2(w', 1 + u') for \
                 fields x-z, the rotation vector's y component for spatial fields",
            ),
            c(
                "tip_rot_z",
                "rad",
                JOINT,
                "rotation of the tip section about the joint z axis: atan2(v', 1 + u') for \
                 fields x-y, the rotation vector's z component for spatial fields (the slope \
                 for a linear model)",
            ),
            c(
                "root_moment_x",
                "N m",
                JOINT,
                "internal moment at the root about x, the torque (the twist's reaction; 0 \
                 without twist): minus the clamp's reaction, balancing the beam's inertia, \
                 gravity and loads",
            ),
            c(
                "root_moment_y",
                "N m",
                JOINT,
                "internal moment at the root about y, -EI_y w'' to first order (the generalized \
                 reaction of the root slope w' for a nonlinear model)",
            ),
            c(
                "root_moment_z",
                "N m",
                JOINT,
                "internal moment at the root about z, EI_z v'' to first order (the generalized \
                 reaction of the root slope v' for a nonlinear model)",
            ),
            c(
                "joint_torque_x",
                "N m",
                JOINT,
                "torque the joint spends on the beam about x: the moment about the joint origin \
                 of the beam's inertia and gravity forces (tip mass and payload included) less \
                 that of the loads; what a prescribed motion requires of its drive",
            ),
            c("joint_torque_y", "N m", JOINT, "as joint_torque_x, about y"),
            c(
                "joint_torque_z",
                "N m",
                JOINT,
                "as joint_torque_x, about z (with a hub about z: tau - J_h theta_ddot - c theta_dot)",
            ),
        ];
        if hub {
            out.extend([
                c(
                    "hub_angle",
                    "rad",
                    "about the hub axis, relative to the base",
                    "the hub's angle",
                ),
                c(
                    "hub_rate",
                    "rad/s",
                    "about the hub axis, relative to the base",
                    "the hub's rate",
                ),
                c(
                    "hub_torque",
                    "N m",
                    "about the hub axis",
                    "the torque driving the hub (prescribed and controller)",
                ),
            ]);
        }
        out
    }

    /// The values, in the order of [`Record::columns`].
    pub fn values(&self) -> Vec<f64> {
        let mut v = vec![
            self.t,
            self.tip[0],
            self.tip[1],
            self.tip[2],
            self.root_axial_force,
            self.root_bending_moment,
            self.kinetic_energy,
            self.strain_energy,
            self.length,
            self.tip_position[0],
            self.tip_position[1],
            self.tip_position[2],
            self.tip_phi,
            self.tip_rotation[0],
            self.tip_rotation[1],
            self.tip_rotation[2],
            self.root_moment[0],
            self.root_moment[1],
            self.root_moment[2],
            self.joint_torque[0],
            self.joint_torque[1],
            self.joint_torque[2],
        ];
        if let Some(hub) = self.hub {
            v.extend(hub);
        }
        v
    }
}

/// One column of the time series: what `columns.json` says of it.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ColumnDescription {
    /// The column's name in the CSV header.
    pub name: &'static str,
    /// Its unit (`m`, `N m`, …).
    pub unit: &'static str,
    /// The frame its components are in (empty for a scalar).
    pub frame: &'static str,
    /// What it is.
    pub meaning: &'static str,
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
    /// Stopped early by a failing step.
    Failed {
        /// Time of the last accepted state, s.
        time: f64,
        /// Why.
        reason: String,
    },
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
    /// time and at every multiple of `every` after it (and at t_end). Steps
    /// go their own way (fixed ones stay uniform); records in between are
    /// interpolated. `observe` returns [`ControlFlow::Break`] to stop the run
    /// ([`Outcome::Stopped`]); a failing step ends it as
    /// [`Outcome::Failed`], after every record before it was delivered.
    pub fn run(
        &mut self,
        every: f64,
        observe: &mut dyn FnMut(&Record) -> ControlFlow<()>,
    ) -> Outcome {
        self.run_until(every, observe, &|| false)
    }

    /// [`Simulation::run`], asking `interrupted` after every step attempt:
    /// when it says yes the run stops there, at a step boundary, as
    /// [`Outcome::Interrupted`] at the last accepted time.
    ///
    /// Record times are `k · every` rounded to the decimals of `every` (so
    /// `2999 · 0.01` is recorded as `29.99`, not `29.990000000000002`), and
    /// `t_end` itself.
    pub fn run_until(
        &mut self,
        every: f64,
        observe: &mut dyn FnMut(&Record) -> ControlFlow<()>,
        interrupted: &dyn Fn() -> bool,
    ) -> Outcome {
        self.run_watched(every, observe, interrupted, &mut |_| {})
    }

    /// [`Simulation::run_until`], handing each model-range warning
    /// ([`crate::range_watch`]) to `warned` as soon as it is raised (each
    /// kind once per run; [`Simulation::warnings`] keeps them all).
    pub fn run_watched(
        &mut self,
        every: f64,
        observe: &mut dyn FnMut(&Record) -> ControlFlow<()>,
        interrupted: &dyn Fn() -> bool,
        warned: &mut dyn FnMut(&RunWarning),
    ) -> Outcome {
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
                    let mut reason = failure.to_string();
                    if let Some(remedy) = remedy(&failure, self.stepper.solver(), self.model) {
                        reason.push_str("; ");
                        reason.push_str(&remedy);
                    }
                    return Outcome::Failed {
                        time: failure.time(),
                        reason,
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

/// Runs a model with its generated variant, delivering every record to
/// `observe` as it is produced.
///
/// # Errors
/// If the model cannot be set up.
pub fn simulate(
    spec: &ModelSpec,
    observe: &mut dyn FnMut(&Record) -> ControlFlow<()>,
) -> Result<RunResult, SetupError> {
    simulate_until(spec, observe, &|| false)
}

/// What a run asks and tells while it goes, besides its records.
pub struct RunHooks<'a> {
    /// Asked after every step attempt: a yes stops the run there
    /// ([`Outcome::Interrupted`]).
    pub interrupted: &'a dyn Fn() -> bool,
    /// Given each model-range warning as soon as it is raised
    /// ([`Simulation::run_watched`]).
    pub warned: &'a mut dyn FnMut(&RunWarning),
}

/// [`simulate`], asking `interrupted` after every step attempt (see
/// [`Simulation::run_until`]): a yes ends the run as
/// [`Outcome::Interrupted`] with every record so far delivered.
///
/// # Errors
/// If the model cannot be set up.
pub fn simulate_until(
    spec: &ModelSpec,
    observe: &mut dyn FnMut(&Record) -> ControlFlow<()>,
    interrupted: &dyn Fn() -> bool,
) -> Result<RunResult, SetupError> {
    simulate_with(
        spec,
        observe,
        RunHooks {
            interrupted,
            warned: &mut |_| {},
        },
    )
}

/// [`simulate_until`] with the warnings of the run handed on as they are
/// raised ([`RunHooks`]).
///
/// # Errors
/// If the model cannot be set up.
pub fn simulate_with(
    spec: &ModelSpec,
    observe: &mut dyn FnMut(&Record) -> ControlFlow<()>,
    hooks: RunHooks<'_>,
) -> Result<RunResult, SetupError> {
    let variant = SetupError::variant_of(spec)?;
    let started = Instant::now();
    let sim = Simulation::new(spec)?;
    Ok(run(
        started,
        sim,
        spec,
        &variant,
        observe,
        hooks,
        Start::Initial,
    ))
}

/// Why a free vibration from a mode cannot start.
#[derive(Debug, thiserror::Error)]
pub enum FreeVibrationError {
    /// The model cannot be set up.
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// Its modes cannot be computed.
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
}

/// Runs a free vibration of `spec`: the beam released at rest at t = 0
/// from its mode `mode` (1 the lowest, at the model's initial spin about
/// z, [`crate::modal::modes_of`]), scaled so that the tip's largest
/// displacement component is `tip_amplitude` m, instead of the initial
/// state the model names. Records go to `observe` as in [`simulate`].
///
/// For a linear model (order 2) without motion or damping the exact
/// response is the mode turning at its own frequency, `q(t) = φ cos ωt`:
/// what the phase error of an integrator is measured against.
///
/// # Errors
/// If the model cannot be set up, its modes cannot be computed, it has no
/// mode `mode`, or the amplitude is not a finite number > 0.
pub fn simulate_from_mode(
    spec: &ModelSpec,
    mode: usize,
    tip_amplitude: f64,
    observe: &mut dyn FnMut(&Record) -> ControlFlow<()>,
) -> Result<RunResult, FreeVibrationError> {
    simulate_from_mode_until(spec, mode, tip_amplitude, observe, &|| false)
}

/// [`simulate_from_mode`], asking `interrupted` after every step attempt
/// as [`simulate_until`] does.
///
/// # Errors
/// As [`simulate_from_mode`].
pub fn simulate_from_mode_until(
    spec: &ModelSpec,
    mode: usize,
    tip_amplitude: f64,
    observe: &mut dyn FnMut(&Record) -> ControlFlow<()>,
    interrupted: &dyn Fn() -> bool,
) -> Result<RunResult, FreeVibrationError> {
    if !(tip_amplitude.is_finite() && tip_amplitude > 0.0) {
        return Err(FreeVibrationError::Amplitude(tip_amplitude));
    }
    let variant = SetupError::variant_of(spec)?;
    let omega = crate::modal::initial_spin(spec);
    let available = crate::modal::unknowns(spec)?;
    if mode == 0 || mode > available {
        return Err(FreeVibrationError::NoMode { mode, available });
    }
    let modes = crate::modal::modes(spec, omega, mode)?;
    let shape = modes.modes[mode - 1].shape.clone();
    let hooks = RunHooks {
        interrupted,
        warned: &mut |_| {},
    };
    let from = Start::Shape {
        shape,
        tip_amplitude,
    };
    let started = Instant::now();
    let sim = Simulation::new(spec)?;
    Ok(run(started, sim, spec, &variant, observe, hooks, from))
}

/// Where a run starts.
enum Start {
    /// The model's initial state (`initial.state`).
    Initial,
    /// At rest in this shape (by global unknown), scaled to a tip amplitude, m.
    Shape { shape: Vec<f64>, tip_amplitude: f64 },
}

impl Simulation {
    /// Sets the state to `shape` scaled so that its largest tip
    /// displacement component is `tip_amplitude`, at rest.
    fn start_from_shape(&mut self, shape: &[f64], tip_amplitude: f64) -> Result<(), String> {
        let tip = self.system().tip_displacement(shape);
        let largest = tip.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        if largest == 0.0 {
            return Err("the mode does not move the tip".to_owned());
        }
        let q: Vec<f64> = shape.iter().map(|x| x * tip_amplitude / largest).collect();
        let q_dot = vec![0.0; q.len()];
        self.set_state(&q, &q_dot).map_err(|e| e.to_string())
    }
}

/// Runs `sim`, set up from `spec` since `started`, from `from` to the end,
/// recording every `spec.output.every`.
fn run(
    started: Instant,
    mut sim: Simulation,
    spec: &ModelSpec,
    variant: &str,
    observe: &mut dyn FnMut(&Record) -> ControlFlow<()>,
    hooks: RunHooks<'_>,
    from: Start,
) -> RunResult {
    let RunHooks {
        interrupted,
        warned,
    } = hooks;
    let mut records = 0u64;
    let mut watch = |r: &Record| {
        records += 1;
        observe(r)
    };
    let initialized = match &from {
        Start::Initial => sim
            .initialize(spec.initial)
            .map_err(|e| format!("initial state (initial.state = \"{}\"): {e}", spec.initial)),
        Start::Shape {
            shape,
            tip_amplitude,
        } => sim
            .start_from_shape(shape, *tip_amplitude)
            .map_err(|e| format!("initial state (a mode shape): {e}")),
    };
    let outcome = match initialized {
        Ok(()) if interrupted() => Outcome::Interrupted { time: 0.0 },
        Ok(()) => sim.run_watched(spec.output.every, &mut watch, interrupted, warned),
        Err(reason) => Outcome::Failed { time: 0.0, reason },
    };
    RunResult {
        outcome,
        variant: variant.to_owned(),
        unknowns: sim.system().unknowns(),
        counters: sim.counters(),
        wall_time: started.elapsed().as_secs_f64(),
        extremes: sim.extremes(),
        records,
        smallest_substep: sim.stepper().smallest_substep(),
        warnings: sim.warnings().to_vec(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_column_is_described_in_its_order() {
        for hub in [false, true] {
            let names: Vec<&str> = Record::column_descriptions(hub)
                .iter()
                .map(|c| c.name)
                .collect();
            assert_eq!(names, Record::columns(hub));
            assert_eq!(
                names.len(),
                Record::default().values().len() + 3 * usize::from(hub)
            );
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
