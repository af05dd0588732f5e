//! From the deserialized sections to a [`ModelSpec`]: every range and
//! combination checked, every absent key given its default (the defaults of
//! [`crate::model`]), the profiles built and the segment lengths and element
//! ratios guarded over the simulated time. Each error names the key, its
//! value and what is allowed. This module decides nothing about mechanics.

use super::Scene;
use super::document::backticked;
use super::error::{SceneError, closest, number};
use super::schema::{PROFILE_PARAMETERS, RawRotation, RawRotationOrder, RawSegment, allowed};
use crate::model::{
    DampingSpec, HubControl, HubSpec, IntegratorKind, LoadPlace, LoadSpec, Material, ModelSpec,
    OutputSpec, ReducedFrom, ReferenceMotionSpec, RotationSpec, SegmentSpec, SolverSpec, TipLoad,
    UnknownName,
};
use crate::motion::{Interpolation, MotionProfile, Profile, ProfileError};
use flexbeam_generated::{
    ALL_COUPLINGS, AXIAL_BENDING, Axis, BENDING_BENDING, BENDING_TORSION, EXACT_ROTATION,
    ElementKind, Fields, GENERATED, Kinematics, Section, is_built,
};
use serde::Deserialize;
use std::str::FromStr;

/// Samples over [0, t_end] of the checks of varying profiles (a length that
/// must stay positive, an element ratio that must stay bounded); a failure
/// found between two samples is then located by bisection.
const SAMPLES: usize = 20_000;

/// The largest ratio allowed between the element lengths `l_k/n_k` of two
/// adjacent segments at any time in [0, t_end]. The elements of one segment
/// are equal; across an interface a much shorter element makes the mass and
/// stiffness matrices badly scaled (their entries go as l and 1/l³) and,
/// while a length varies, the short element's flow terms (l̇/l) dominate
/// the step: a segment that retracts into its neighbour is refused before
/// its elements become that small (docs/telescopic.md, guards).
pub const ELEMENT_RATIO_LIMIT: f64 = 20.0;

/// The most elements a segment may have. A beam of 1024 elements runs
/// (docs/benchmarks.md); far beyond, the unknowns' memory, not the scene,
/// decides whether a run starts (an element count near 2⁶⁴ overflowed the
/// mesh's allocation).
pub const MAX_ELEMENTS: usize = 100_000;

/// `2, 3 or 4`.
fn listed_orders(orders: &[u8]) -> String {
    let names: Vec<String> = orders.iter().map(u8::to_string).collect();
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => names.concat(),
    }
}

impl Scene {
    /// Checks every value, applies the defaults and builds the model: the
    /// one constructor of a [`ModelSpec`] from a scene.
    ///
    /// # Errors
    /// The first problem found, as a [`SceneError`] naming the key, its value
    /// and what is allowed.
    pub fn to_model(&self) -> Result<ModelSpec, SceneError> {
        let (fields, kinematics, order, element) = self.model()?;
        let output = OutputSpec {
            every: self.positive_or(
                "output.every",
                self.raw.output.every,
                OutputSpec::default().every,
            )?,
        };
        let solver = self.solver()?;
        let rotary_inertia = self.rotary_inertia(fields)?;
        let rotation_order = self.rotation_order(fields, kinematics, order)?;
        let segments = self.segments(fields, rotary_inertia, solver.t_end)?;
        let motion = self.motion()?;
        let none = DampingSpec::default();
        let raw = &self.raw.damping;
        let damping = DampingSpec {
            mass: self.non_negative_or("damping.mass", raw.mass, none.mass)?,
            stiffness: self.non_negative_or("damping.stiffness", raw.stiffness, none.stiffness)?,
        };
        let tip_mass = self.non_negative_or("tip.mass", self.raw.tip.mass, 0.0)?;
        let tip_rotary_inertia = self.tip_rotary_inertia(element)?;
        let tip_load = self.tip_load(fields, element)?;
        let loads = self.loads(fields, element, &segments)?;
        let initial = self.named("initial.state", self.raw.initial.state.as_deref())?;
        let mut model = ModelSpec {
            title: self
                .raw
                .title
                .clone()
                .unwrap_or_else(|| self.default_title.clone()),
            fields,
            kinematics,
            order,
            element,
            rotation_order,
            rotary_inertia,
            segments,
            motion,
            damping,
            couplings: ALL_COUPLINGS,
            tip_mass,
            tip_rotary_inertia,
            tip_load,
            loads,
            hub: None,
            initial,
            solver,
            output,
            reduced_from: None,
        };
        model.couplings = self.couplings(&model)?;
        model.hub = self.hub(&model)?;
        // A spatial scene that stays in a plane runs the planar kernels
        // (the same result, FORMULATION.md section 2a) unless told not to
        // or the build has none (a build of the spatial feature alone).
        if self.raw.model.reduce_planar != Some(false)
            && let Some(plane) = model.planar_reduction()
            && is_built(plane)
        {
            model.reduced_from = Some(ReducedFrom {
                fields: model.fields,
                rotation_order: model.rotation_order,
            });
            // In a plane every rotation order gives the planar measures.
            model.fields = plane;
            model.rotation_order = None;
        }
        Ok(model)
    }

    /// `[hub]`: the axis, inertia, damping, initial state, torque and
    /// feedback law; the joint's rotation about the axis is then not
    /// prescribed, the integrator is implicit and the loads are dead.
    fn hub(&self, model: &ModelSpec) -> Result<Option<HubSpec>, SceneError> {
        let Some(raw) = &self.raw.hub else {
            return Ok(None);
        };
        let axes = ["x", "y", "z"];
        let axis = match raw.axis.as_deref() {
            None => {
                return Err(self.missing(
                    "hub",
                    "axis",
                    "the joint axis the hub turns about, \"x\", \"y\" or \"z\"",
                ));
            }
            Some(name) => axes
                .iter()
                .position(|a| *a == name)
                .ok_or_else(|| self.choice("hub.axis", name, &axes))?,
        };
        let Some(inertia) = raw.inertia else {
            return Err(self.missing(
                "hub",
                "inertia",
                "the hub's moment of inertia about its axis, kg m² (0 for a pinned root)",
            ));
        };
        let inertia = self.non_negative_or("hub.inertia", Some(inertia), 0.0)?;
        let damping = self.non_negative_or("hub.damping", raw.damping, 0.0)?;
        let finite = |key: &str, v: Option<f64>| match v {
            None => Ok(0.0),
            Some(x) if x.is_finite() => Ok(x),
            Some(_) => Err(self.invalid_by_schema(key)),
        };
        let angle = finite("hub.angle", raw.angle)?;
        let rate = finite("hub.rate", raw.rate)?;
        let torque = match &raw.torque {
            None => None,
            Some(v) => Some(self.profile("hub.torque", v)?.motion),
        };
        let control = match &raw.control {
            None => None,
            Some(c) => {
                match c.kind.as_deref() {
                    None => {
                        return Err(self.missing("hub.control", "kind", "the law, \"pd\""));
                    }
                    Some("pd") => {}
                    Some(other) => return Err(self.choice("hub.control.kind", other, &["pd"])),
                }
                let kp = self.non_negative_or("hub.control.kp", c.kp, 0.0)?;
                let kd = self.non_negative_or("hub.control.kd", c.kd, 0.0)?;
                let Some(reference) = &c.angle else {
                    return Err(self.missing(
                        "hub.control",
                        "angle",
                        "the reference angle, rad: a number or a profile table",
                    ));
                };
                let angle = self.profile("hub.control.angle", reference)?.motion;
                Some(HubControl { kp, kd, angle })
            }
        };
        if model.motion.omega[axis].is_some() {
            return Err(self.invalid(
                &format!("motion.omega_{}", axes[axis]),
                format!(
                    "absent with a hub about {0}: the joint's rotation about {0} is the hub's unknown (the motion describes the base the hub turns on)",
                    axes[axis]
                ),
            ));
        }
        if model.solver.integrator == IntegratorKind::RungeKutta45 {
            return Err(self.invalid(
                "solver.integrator",
                "\"generalized-alpha\", \"radau5\", \"energy-conserving\" or \"rodas4\" with a hub: the hub's mass coupling depends on the state, which the explicit integrator's constant mass matrix does not allow",
            ));
        }
        if let Some(k) = model.loads.iter().position(|l| l.follower) {
            return Err(self.invalid(
                &format!("load[{k}].follower"),
                "false with a hub: the hub row takes the moment of dead loads (follower loads with a hub are not modelled)",
            ));
        }
        Ok(Some(HubSpec {
            axis,
            inertia,
            damping,
            angle,
            rate,
            torque,
            control,
        }))
    }

    /// The dead tip load: three finite components each, and only those the
    /// fields carry (a load the model cannot feel is an error, not ignored).
    /// The `[[load]]` entries: place, components in the plane of the
    /// fields, follower flag and scale.
    fn loads(
        &self,
        fields: Fields,
        element: ElementKind,
        segments: &[SegmentSpec],
    ) -> Result<Vec<LoadSpec>, SceneError> {
        let Some(raw) = &self.raw.load else {
            return Ok(Vec::new());
        };
        let fixed = segments.iter().all(SegmentSpec::fixed_length);
        let length: f64 = segments.iter().map(|s| s.length.sample(0.0).value).sum();
        let mut out = Vec::with_capacity(raw.len());
        for (k, load) in raw.iter().enumerate() {
            let key = |name: &str| format!("load[{k}].{name}");
            let at = match &load.at {
                None => {
                    return Err(self.missing(
                        &format!("load[{k}]"),
                        "at",
                        "where the load acts: \"tip\" or a distance from the joint (m)",
                    ));
                }
                Some(toml::Value::String(s)) if s == "tip" => LoadPlace::Tip,
                Some(value) => {
                    let x = value
                        .as_float()
                        .or_else(|| value.as_integer().map(|i| i as f64));
                    match x {
                        Some(x) if x.is_finite() && x > 0.0 && x <= length && fixed => {
                            LoadPlace::At(x)
                        }
                        Some(x) if x.is_finite() && x > 0.0 && !fixed => {
                            return Err(self.invalid(
                                &key("at"),
                                "\"tip\": a load at a fixed distance needs fixed segment lengths (the material under it would move)",
                            ));
                        }
                        _ => {
                            return Err(self.invalid(
                                &key("at"),
                                format!(
                                    "\"tip\" or a distance from the joint in (0, {}] m, the beam's length",
                                    number(length)
                                ),
                            ));
                        }
                    }
                }
            };
            let mut force = [0.0; 3];
            let mut moment = [0.0; 3];
            for (name, value, out) in [
                ("force", &load.force, &mut force),
                ("moment", &load.moment, &mut moment),
            ] {
                if let Some(v) = value {
                    match v[..] {
                        [x, y, z] if v.iter().all(|c| c.is_finite()) => *out = [x, y, z],
                        _ => return Err(self.invalid_by_schema(&key(name))),
                    }
                }
            }
            let follower = load.follower.unwrap_or(false);
            self.planar_components(&key("force"), &key("moment"), fields, &force, &moment)?;
            if (moment.iter().any(|m| *m != 0.0) || follower) && element != ElementKind::CubicAxial
            {
                return Err(self.invalid(
                    &key(if follower { "follower" } else { "moment" }),
                    "a moment or a follower load needs the rotation of the section, which needs the axial slope of model.element = \"cubic-axial\"",
                ));
            }
            let scale = match &load.scale {
                None => None,
                Some(value) => Some(self.profile(&key("scale"), value)?.motion),
            };
            out.push(LoadSpec {
                at,
                force,
                moment,
                follower,
                scale,
            });
        }
        Ok(out)
    }

    /// Refuses force and moment components the planar fields do not carry.
    fn planar_components(
        &self,
        force_key: &str,
        moment_key: &str,
        fields: Fields,
        force: &[f64; 3],
        moment: &[f64; 3],
    ) -> Result<(), SceneError> {
        let (lateral, normal, plane) = match fields {
            Fields::Xy => (1, 2, "x-y"),
            Fields::Xz => (2, 1, "x-z"),
            Fields::Xyz => return Ok(()),
        };
        let axis = ["x", "y", "z"];
        if let Some(k) = (0..3).find(|&k| k != 0 && k != lateral && force[k] != 0.0) {
            return Err(self.invalid(
                force_key,
                format!(
                    "an array of 3 finite numbers (N) with no {} component: the {plane} fields carry no load along {}",
                    axis[k], axis[k]
                ),
            ));
        }
        if let Some(k) = (0..3).find(|&k| k != normal && moment[k] != 0.0) {
            return Err(self.invalid(
                moment_key,
                format!(
                    "an array of 3 finite numbers (N m) with only a {} component: the {plane} fields carry no moment about {}",
                    axis[normal], axis[k]
                ),
            ));
        }
        Ok(())
    }

    /// `tip.rotary_inertia`: three finite moments ≥ 0; a payload's rotation
    /// reads the tip's nodal slopes, which need the cubic-axial element.
    fn tip_rotary_inertia(&self, element: ElementKind) -> Result<[f64; 3], SceneError> {
        let key = "tip.rotary_inertia";
        let Some(v) = &self.raw.tip.rotary_inertia else {
            return Ok([0.0; 3]);
        };
        let moments = match v[..] {
            [x, y, z] if v.iter().all(|c| c.is_finite() && *c >= 0.0) => [x, y, z],
            _ => return Err(self.invalid_by_schema(key)),
        };
        if moments.iter().any(|j| *j != 0.0) && element != ElementKind::CubicAxial {
            return Err(self.invalid(
                key,
                "[0, 0, 0] with model.element = \"plain\": a payload's rotation reads the tip section's slopes, nodal unknowns of model.element = \"cubic-axial\" only",
            ));
        }
        Ok(moments)
    }

    fn tip_load(&self, fields: Fields, element: ElementKind) -> Result<TipLoad, SceneError> {
        let raw = &self.raw.tip;
        let mut load = TipLoad::default();
        for (key, value, out) in [
            ("tip.force", &raw.force, &mut load.force),
            ("tip.moment", &raw.moment, &mut load.moment),
        ] {
            if let Some(v) = value {
                match v[..] {
                    [x, y, z] if v.iter().all(|c| c.is_finite()) => *out = [x, y, z],
                    _ => return Err(self.invalid_by_schema(key)),
                }
            }
        }
        self.planar_components("tip.force", "tip.moment", fields, &load.force, &load.moment)?;
        if load.moment.iter().any(|m| *m != 0.0) && element != ElementKind::CubicAxial {
            return Err(self.invalid(
                "tip.moment",
                "[0, 0, 0] with model.element = \"plain\": a tip moment needs the tip section's rotation, which needs the nodal axial slope of model.element = \"cubic-axial\"",
            ));
        }
        Ok(load)
    }

    // -- errors -------------------------------------------------------------

    fn invalid(&self, key: &str, allowed: impl Into<String>) -> SceneError {
        SceneError::InvalidValue {
            location: self.locator.value_location(key),
            key: key.to_owned(),
            value: self.locator.value_text(key),
            allowed: allowed.into(),
        }
    }

    fn invalid_by_schema(&self, key: &str) -> SceneError {
        self.invalid(key, allowed(key).unwrap_or("a valid value"))
    }

    fn missing(&self, table: &str, key: &str, meaning: impl Into<String>) -> SceneError {
        SceneError::MissingKey {
            location: if table.is_empty() {
                self.locator.file_only()
            } else {
                self.locator.key_location(table)
            },
            table: if table.is_empty() {
                "the scene".to_owned()
            } else {
                table.to_owned()
            },
            key: key.to_owned(),
            meaning: meaning.into(),
        }
    }

    /// A name (`solver.integrator = "rk45"`) turned into its enum, the
    /// enum's default when absent.
    fn named<T>(&self, key: &str, value: Option<&str>) -> Result<T, SceneError>
    where
        T: FromStr<Err = UnknownName> + Default,
    {
        value.map_or(Ok(T::default()), |name| {
            name.parse()
                .map_err(|unknown: UnknownName| self.choice(key, name, unknown.allowed))
        })
    }

    /// A string that is none of `choices`.
    fn choice(&self, key: &str, value: &str, choices: &[&str]) -> SceneError {
        let mut allowed = allowed(key)
            .unwrap_or("one of the listed values")
            .to_owned();
        if let Some(close) = closest(value, choices.iter().copied()) {
            allowed.push_str(&format!(" (did you mean \"{close}\"?)"));
        }
        self.invalid(key, allowed)
    }

    // -- value checks -------------------------------------------------------

    fn positive(&self, key: &str, value: f64) -> Result<f64, SceneError> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(self.invalid_by_schema(key))
        }
    }

    fn positive_or(&self, key: &str, value: Option<f64>, default: f64) -> Result<f64, SceneError> {
        value.map_or(Ok(default), |v| self.positive(key, v))
    }

    fn non_negative_or(
        &self,
        key: &str,
        value: Option<f64>,
        default: f64,
    ) -> Result<f64, SceneError> {
        match value {
            None => Ok(default),
            Some(v) if v.is_finite() && v >= 0.0 => Ok(v),
            Some(_) => Err(self.invalid_by_schema(key)),
        }
    }

    fn at_least_one(&self, key: &str, value: i64) -> Result<usize, SceneError> {
        usize::try_from(value)
            .ok()
            .filter(|&n| n >= 1)
            .ok_or_else(|| self.invalid_by_schema(key))
    }

    // -- sections -----------------------------------------------------------

    fn model(&self) -> Result<(Fields, Kinematics, u8, ElementKind), SceneError> {
        let raw = &self.raw.model;
        let fields = match raw.fields.as_deref() {
            None => {
                return Err(self.missing(
                    "model",
                    "fields",
                    "the active elastic fields, \"xy\" (u, v: bending in the x-y plane), \
                     \"xz\" (u, w: bending in the x-z plane) or \"xyz\" (u, v, w and the twist)",
                ));
            }
            Some("xy") => Fields::Xy,
            Some("xz") => Fields::Xz,
            Some("xyz") => Fields::Xyz,
            Some(other) => return Err(self.choice("model.fields", other, &["xy", "xz", "xyz"])),
        };
        let kinematics = match raw.kinematics.as_deref() {
            None => ModelSpec::DEFAULT_KINEMATICS,
            Some(name) => name
                .parse::<Kinematics>()
                .map_err(|unknown| self.choice("model.kinematics", name, &unknown.allowed))?,
        };
        let order = match raw.order {
            None => kinematics.whole_energy_order(),
            Some(n) => match u8::try_from(n) {
                Ok(n) if kinematics.orders().contains(&n) => n,
                _ if Kinematics::ALL
                    .iter()
                    .any(|k| u8::try_from(n).is_ok_and(|n| k.orders().contains(&n))) =>
                {
                    return Err(self.invalid(
                        "model.order",
                        format!(
                            "with `model.kinematics` = \"{kinematics}\" it must be {} \
                             (order {n} belongs to another measure family)",
                            listed_orders(kinematics.orders())
                        ),
                    ));
                }
                _ => return Err(self.invalid_by_schema("model.order")),
            },
        };
        let element = match raw.element.as_deref() {
            None => ModelSpec::DEFAULT_ELEMENT,
            Some("cubic-axial") => ElementKind::CubicAxial,
            Some("plain") => ElementKind::Plain,
            Some(other) => {
                return Err(self.choice("model.element", other, &["cubic-axial", "plain"]));
            }
        };
        Ok((fields, kinematics, order, element))
    }

    fn solver(&self) -> Result<SolverSpec, SceneError> {
        let raw = &self.raw.solver;
        let integrator = self.named("solver.integrator", raw.integrator.as_deref())?;
        let rho_inf = match raw.rho_inf {
            None => None,
            Some(r) if (0.0..=1.0).contains(&r) => Some(r),
            Some(_) => return Err(self.invalid_by_schema("solver.rho_inf")),
        };
        let t_end = raw.t_end.ok_or_else(|| {
            self.missing("solver", "t_end", "the end time of the simulation, s (> 0)")
        })?;
        let t_end = self.positive("solver.t_end", t_end)?;
        let dt = raw.dt.ok_or_else(|| {
            self.missing(
                "solver",
                "dt",
                "the time step, s (> 0): the fixed step, or the first step when the step adapts",
            )
        })?;
        let dt = self.positive("solver.dt", dt)?;
        let defaults = SolverSpec::new(dt, t_end);
        let rho_inf = rho_inf.unwrap_or(defaults.rho_inf);
        let adaptive = match (integrator, raw.adaptive) {
            (IntegratorKind::RungeKutta45, Some(false)) => {
                return Err(self.invalid(
                    "solver.adaptive",
                    "true or absent with integrator = \"rk45\", which always adapts its step",
                ));
            }
            (IntegratorKind::RungeKutta45, _) => true,
            (IntegratorKind::EnergyConserving, Some(true)) => {
                return Err(self.invalid(
                    "solver.adaptive",
                    "false or absent with integrator = \"energy-conserving\", which steps with \
                     the fixed solver.dt (it has no error estimate)",
                ));
            }
            (IntegratorKind::EnergyConserving, _) => false,
            (
                IntegratorKind::GeneralizedAlpha | IntegratorKind::Radau5 | IntegratorKind::Rodas4,
                adaptive,
            ) => adaptive.unwrap_or(defaults.adaptive),
        };
        let tolerance = self.positive_or("solver.tolerance", raw.tolerance, defaults.tolerance)?;
        let dt_min = self.positive_or("solver.dt_min", raw.dt_min, defaults.dt_min)?;
        let dt_max = self.positive_or("solver.dt_max", raw.dt_max, defaults.dt_max)?;
        // Radau's simplified Newton stops on the contraction-rate estimate of
        // the remaining correction; fixed steps of the Kane spin-up at 1e-10
        // met the stage residual's round-off (corrections stalling at
        // 2e-9 of L, t = 12.1 s at h = 0.1 s), 1e-9 converges.
        let newton_default = if integrator == IntegratorKind::Radau5 {
            SolverSpec::RADAU_NEWTON_TOLERANCE
        } else {
            defaults.newton_tolerance
        };
        let newton_tolerance = self.positive_or(
            "solver.newton_tolerance",
            raw.newton_tolerance,
            newton_default,
        )?;
        let max_iterations = match raw.max_iterations {
            None => defaults.max_iterations,
            Some(n) => self.at_least_one("solver.max_iterations", n)?,
        };
        let jacobian = self.named("solver.jacobian", raw.jacobian.as_deref())?;
        if adaptive {
            if dt_min > dt {
                return Err(self.invalid(
                    "solver.dt_min",
                    format!(
                        "a number > 0 and ≤ solver.dt = {} (s) when the step adapts",
                        number(dt)
                    ),
                ));
            }
            if dt > dt_max {
                let default = if raw.dt_max.is_none() {
                    ", dt_max defaulting to solver.t_end"
                } else {
                    ""
                };
                return Err(self.invalid(
                    "solver.dt",
                    format!(
                        "a number in [solver.dt_min, solver.dt_max] = [{}, {}] (s) when the \
                         step adapts{default}",
                        number(dt_min),
                        number(dt_max)
                    ),
                ));
            }
        } else if dt > t_end {
            return Err(self.invalid(
                "solver.dt",
                format!("a number > 0 and ≤ solver.t_end = {} (s)", number(t_end)),
            ));
        }
        Ok(SolverSpec {
            integrator,
            rho_inf,
            dt,
            adaptive,
            tolerance,
            dt_min,
            dt_max,
            t_end,
            newton_tolerance,
            max_iterations,
            jacobian,
        })
    }

    /// `model.rotation_order`: the rotation order of the spatial
    /// small-strain measures, `"exact"` (no series: the default at the whole
    /// energy, order 6) or the series' order p, 2 or 3 (the default at
    /// orders 3 and 4); `None` when not given.
    fn rotation_order(
        &self,
        fields: Fields,
        kinematics: Kinematics,
        order: u8,
    ) -> Result<Option<u8>, SceneError> {
        let Some(raw) = &self.raw.model.rotation_order else {
            return Ok(None);
        };
        let key = "model.rotation_order";
        let of_family: std::collections::BTreeSet<u8> = GENERATED
            .iter()
            .filter(|v| v.fields == fields && v.kinematics == kinematics)
            .map(|v| v.rotation_order)
            .collect();
        if of_family.len() < 2 {
            return Err(self.invalid(
                key,
                format!(
                    "not given: only the spatial small-strain measures (model.fields = \"xyz\", \
                     model.kinematics = \"small-strain\") have a choice of rotation order, not the {} measures of the {} fields",
                    kinematics, fields
                ),
            ));
        }
        let at_order: Vec<u8> = GENERATED
            .iter()
            .filter(|v| v.fields == fields && v.kinematics == kinematics && v.order == order)
            .map(|v| v.rotation_order)
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect();
        let name = |p: u8| {
            if p == EXACT_ROTATION {
                "\"exact\"".to_owned()
            } else {
                p.to_string()
            }
        };
        let wanted = match raw {
            RawRotationOrder::Name(n) if n == "exact" => Some(EXACT_ROTATION),
            RawRotationOrder::Number(p) => u8::try_from(*p).ok().filter(|&p| p != EXACT_ROTATION),
            RawRotationOrder::Name(_) => None,
        };
        match wanted {
            Some(p) if at_order.contains(&p) => Ok(Some(p)),
            _ => Err(self.invalid(
                key,
                format!(
                    "one of {} for the {} measures of the {} fields at model order {order} \
                     (\"exact\": the measures exact in rotation, whole energy only; 2, 3: the series in the rotation, model orders 3 and 4)",
                    at_order.iter().map(|&p| name(p)).collect::<Vec<_>>().join(", "),
                    kinematics,
                    fields
                ),
            )),
        }
    }

    /// `model.couplings`: the coupling groups kept. A group can be switched
    /// off when the fields have it and the variant generates its terms
    /// apart (model orders 3 and 4).
    fn couplings(&self, model: &ModelSpec) -> Result<u8, SceneError> {
        let Some(raw) = &self.raw.model.couplings else {
            return Ok(ALL_COUPLINGS);
        };
        let available = model.variant().map_or(0, |v| v.coupling_groups);
        let mut enabled = ALL_COUPLINGS;
        for (name, group, flag) in [
            ("axial_bending", AXIAL_BENDING, raw.axial_bending),
            ("bending_bending", BENDING_BENDING, raw.bending_bending),
            ("bending_torsion", BENDING_TORSION, raw.bending_torsion),
        ] {
            if flag != Some(false) {
                continue;
            }
            let key = format!("model.couplings.{name}");
            if model.fields.coupling_groups() & group == 0 {
                return Err(self.invalid(
                    &key,
                    format!(
                        "true: the {} fields have no {} terms (they need fields = \"xyz\")",
                        model.fields,
                        name.replace('_', "-")
                    ),
                ));
            }
            if available & group == 0 {
                return Err(self.invalid(
                    &key,
                    format!(
                        "true with model.order = {}: coupling groups can be switched off at model order 3 or 4 (the linear model has none; the whole energy, order 6, is kept whole)",
                        model.order
                    ),
                ));
            }
            enabled &= !group;
        }
        Ok(enabled)
    }

    /// `model.rotary_inertia`: the bending part of the section's rotary
    /// inertia, for the spatial fields only (their twist always has its
    /// polar part; the planar fields model none).
    fn rotary_inertia(&self, fields: Fields) -> Result<bool, SceneError> {
        match self.raw.model.rotary_inertia {
            None => Ok(false),
            Some(true) if !fields.is_spatial() => Err(self.invalid(
                "model.rotary_inertia",
                "false with planar fields: only the spatial fields \"xyz\" model the sections' rotary inertia".to_owned(),
            )),
            Some(flag) => Ok(flag),
        }
    }

    fn segments(
        &self,
        fields: Fields,
        rotary_inertia: bool,
        t_end: f64,
    ) -> Result<Vec<SegmentSpec>, SceneError> {
        let Some(raw) = &self.raw.segment else {
            return Err(self.missing(
                "",
                "segment",
                "at least one `[[segment]]` table (length, elements, section), \
                 from the joint outwards",
            ));
        };
        if raw.is_empty() {
            return Err(self.invalid_by_schema("segment"));
        }
        let segments = raw
            .iter()
            .enumerate()
            .map(|(k, segment)| self.segment(k, segment, fields, rotary_inertia, t_end))
            .collect::<Result<Vec<_>, _>>()?;
        self.element_ratios(&segments, t_end)?;
        Ok(segments)
    }

    /// Refuses adjacent segments whose element lengths `l_k/n_k` differ by
    /// more than [`ELEMENT_RATIO_LIMIT`] at some time in [0, t_end]: sampled
    /// densely, the first crossing located by bisection (the lengths are
    /// already known to stay positive).
    fn element_ratios(&self, segments: &[SegmentSpec], t_end: f64) -> Result<(), SceneError> {
        let element = |s: &SegmentSpec, t: f64| s.length.sample(t).value / s.elements as f64;
        for k in 0..segments.len().saturating_sub(1) {
            let (a, b) = (&segments[k], &segments[k + 1]);
            let ratio = |t: f64| {
                let (ha, hb) = (element(a, t), element(b, t));
                (ha / hb).max(hb / ha)
            };
            let samples = if a.fixed_length() && b.fixed_length() {
                0
            } else {
                SAMPLES
            };
            let Some(bad) = first_failure(t_end, samples, |t| ratio(t) > ELEMENT_RATIO_LIMIT)
            else {
                continue;
            };
            let (mut worst, mut worst_time) = (ratio(0.0), 0.0);
            for t in sample_times(t_end, samples) {
                let r = ratio(t);
                if r > worst {
                    (worst, worst_time) = (r, t);
                }
            }
            let (ha, hb) = (element(a, bad), element(b, bad));
            let (short, long, short_element, long_element) = if ha < hb {
                (k, k + 1, ha, hb)
            } else {
                (k + 1, k, hb, ha)
            };
            let round = |x: f64| rounded(x, 3);
            return Err(SceneError::ElementRatio {
                location: self
                    .locator
                    .value_location(&format!("segment[{short}].length")),
                short,
                long,
                time: rounded(bad, 9),
                ratio: round(long_element / short_element),
                short_element: round(short_element),
                long_element: round(long_element),
                worst_ratio: round(worst),
                worst_time: rounded(worst_time, 6),
                t_end,
            });
        }
        Ok(())
    }

    fn segment(
        &self,
        k: usize,
        raw: &RawSegment,
        fields: Fields,
        rotary_inertia: bool,
        t_end: f64,
    ) -> Result<SegmentSpec, SceneError> {
        let table = format!("segment[{k}]");
        let key = |name: &str| format!("{table}.{name}");
        let required = |value: Option<f64>, name: &str, meaning: &str| match value {
            Some(v) => self.positive(&key(name), v),
            None => Err(self.missing(&table, name, meaning)),
        };
        let optional = |value: Option<f64>, name: &str| {
            value.map(|v| self.positive(&key(name), v)).transpose()
        };
        let length = raw.length.as_ref().ok_or_else(|| {
            self.missing(
                &table,
                "length",
                "the segment's exposed length l_k(t), m: a number or a profile table",
            )
        })?;
        let elements = raw.elements.ok_or_else(|| {
            self.missing(
                &table,
                "elements",
                "the number of equal elements the segment is divided into (an integer ≥ 1)",
            )
        })?;
        let elements = usize::try_from(elements)
            .ok()
            .filter(|n| (1..=MAX_ELEMENTS).contains(n))
            .ok_or_else(|| self.invalid_by_schema(&key("elements")))?;
        let young = required(
            raw.young,
            "E",
            "the axial and bending stiffness need Young's modulus E (Pa)",
        )?;
        let shear = if fields.is_spatial() {
            Some(required(
                raw.shear,
                "G",
                "the twist of the spatial fields needs the shear modulus G (Pa)",
            )?)
        } else {
            optional(raw.shear, "G")?
        };
        let rho = required(
            raw.rho,
            "rho",
            "the mass per length needs the density rho (kg/m³)",
        )?;
        let area = required(
            raw.area,
            "A",
            "the axial stiffness and the mass per length need the cross-section area A (m²)",
        )?;
        // The second moment of each bending axis the fields bend about is
        // required (I_z bends v in the x-y plane, I_y bends w in x-z).
        let bends = |axis: Axis| {
            fields
                .lateral()
                .iter()
                .any(|f| f.bending_axis() == Some(axis))
        };
        let (iy, iz) = (
            if bends(Axis::Y) {
                Some(required(
                    raw.iy,
                    "Iy",
                    "bending in the x-z plane needs I_y (m⁴)",
                )?)
            } else {
                optional(raw.iy, "Iy")?
            },
            if bends(Axis::Z) {
                Some(required(
                    raw.iz,
                    "Iz",
                    "bending in the x-y plane needs I_z (m⁴)",
                )?)
            } else {
                optional(raw.iz, "Iz")?
            },
        );
        let torsion = if fields.is_spatial() {
            Some(required(
                raw.torsion,
                "J",
                "the twist of the spatial fields needs the torsion constant J (m⁴)",
            )?)
        } else {
            optional(raw.torsion, "J")?
        };
        let length = self.length(&key("length"), length, t_end)?;
        let (iy, iz) = (iy.unwrap_or(0.0), iz.unwrap_or(0.0));
        Ok(SegmentSpec {
            length,
            elements,
            section: Section {
                ea: young * area,
                eiy: young * iy,
                eiz: young * iz,
                gj: shear.zip(torsion).map_or(0.0, |(g, j)| g * j),
                rho_a: rho * area,
                rho_ip: rho * (iy + iz),
                rho_iy: if rotary_inertia { rho * iy } else { 0.0 },
                rho_iz: if rotary_inertia { rho * iz } else { 0.0 },
            },
            material: Some(Material { young, shear, rho }),
        })
    }

    /// A segment length: positive, and for a varying profile positive over
    /// [0, t_end].
    fn length(
        &self,
        key: &str,
        value: &toml::Value,
        t_end: f64,
    ) -> Result<MotionProfile, SceneError> {
        let built = self.profile(key, value)?;
        if let Some(constant) = built.constant {
            if constant > 0.0 {
                return Ok(built.motion);
            }
            let at = if built.shorthand {
                key.to_owned()
            } else {
                format!("{key}.value")
            };
            return Err(self.invalid(&at, "a number > 0 (m)"));
        }
        let length_at = |t: f64| built.motion.sample(t).value;
        let not_positive = |t: f64| {
            let l = length_at(t);
            l.is_nan() || l <= 0.0
        };
        if let Some(bad) = first_failure(t_end, SAMPLES, not_positive) {
            return Err(SceneError::LengthNotPositive {
                location: self.locator.value_location(key),
                key: key.to_owned(),
                kind: built.kind,
                time: rounded(bad, 9),
                value: length_at(bad),
                t_end,
            });
        }
        Ok(built.motion)
    }

    fn motion(&self) -> Result<ReferenceMotionSpec, SceneError> {
        let raw = &self.raw.motion;
        let mut spec = ReferenceMotionSpec::default();
        let axes = ["x", "y", "z"];
        let omega = [&raw.omega_x, &raw.omega_y, &raw.omega_z];
        let origin = [&raw.origin_x, &raw.origin_y, &raw.origin_z];
        for axis in 0..3 {
            if let Some(value) = omega[axis] {
                let key = format!("motion.omega_{}", axes[axis]);
                spec.omega[axis] = Some(self.profile(&key, value)?.motion);
            }
            if let Some(value) = origin[axis] {
                let key = format!("motion.origin_{}", axes[axis]);
                spec.origin[axis] = Some(self.profile(&key, value)?.motion);
            }
        }
        if let Some(gravity) = &raw.gravity {
            match gravity[..] {
                [x, y, z] if gravity.iter().all(|g| g.is_finite()) => spec.gravity = [x, y, z],
                _ => return Err(self.invalid_by_schema("motion.gravity")),
            }
        }
        if let Some(rotation) = &raw.rotation {
            spec.rotation = Some(self.rotation(rotation)?);
            if let Some(axis) = (0..3).find(|&k| omega[k].is_some()) {
                return Err(self.invalid(
                    "motion.rotation",
                    format!(
                        "the orientation or the rates, not both: `motion.rotation` gives ω and ω̇ \
                         exactly, so remove `motion.omega_{}`",
                        axes[axis]
                    ),
                ));
            }
        }
        Ok(spec)
    }

    /// `motion.rotation`: the sequence and its three angle profiles.
    fn rotation(&self, raw: &RawRotation) -> Result<RotationSpec, SceneError> {
        let sequence = match raw.sequence.as_deref() {
            None => {
                return Err(self.missing(
                    "motion.rotation",
                    "sequence",
                    "the axes of the three rotations, e.g. \"zyx\" (yaw, pitch, roll)",
                ));
            }
            Some(name) => RotationSpec::sequence_of(name).ok_or_else(|| {
                self.choice("motion.rotation.sequence", name, RotationSpec::SEQUENCES)
            })?,
        };
        let Some(values) = &raw.angles else {
            return Err(self.missing(
                "motion.rotation",
                "angles",
                "the three angles (rad) about the sequence's axes, numbers or profile tables",
            ));
        };
        let [a, b, c] = values.as_slice() else {
            return Err(self.invalid_by_schema("motion.rotation.angles"));
        };
        let angle = |k: usize, v: &toml::Value| {
            self.profile(&format!("motion.rotation.angles[{k}]"), v)
                .map(|p| p.motion)
        };
        Ok(RotationSpec {
            sequence,
            angles: [angle(0, a)?, angle(1, b)?, angle(2, c)?],
        })
    }

    /// A profile-valued key: a number (a constant) or a profile table.
    fn profile(&self, key: &str, value: &toml::Value) -> Result<BuiltProfile, SceneError> {
        let table = match value {
            toml::Value::Integer(_) | toml::Value::Float(_) => {
                let constant = value
                    .as_float()
                    .or_else(|| value.as_integer().map(|i| i as f64))
                    .unwrap_or(f64::NAN);
                if !constant.is_finite() {
                    return Err(self.invalid_by_schema(key));
                }
                return Ok(BuiltProfile {
                    motion: Profile::Constant { value: constant }
                        .build(&self.base_dir)
                        .expect("a finite constant is a valid profile"),
                    kind: "constant",
                    constant: Some(constant),
                    shorthand: true,
                });
            }
            toml::Value::Table(table) => table,
            _ => return Err(self.invalid_by_schema(key)),
        };
        let kinds = Profile::KINDS
            .iter()
            .map(|k| format!("\"{k}\""))
            .collect::<Vec<_>>()
            .join(", ");
        let kind = match table.get("kind") {
            None => {
                return Err(self.missing(
                    key,
                    "kind",
                    format!("a profile table names its kind, one of {kinds}"),
                ));
            }
            Some(toml::Value::String(kind)) => kind.as_str(),
            Some(_) => return Err(self.invalid(&format!("{key}.kind"), format!("one of {kinds}"))),
        };
        if !Profile::KINDS.contains(&kind) {
            return Err(self.choice_of(&format!("{key}.kind"), kind, Profile::KINDS, &kinds));
        }
        let profile = Profile::deserialize(value.clone())
            .map_err(|error| self.profile_format_error(key, kind, table, error.message()))?;
        let motion = profile.build(&self.base_dir).map_err(|problem| {
            let at = match &problem {
                ProfileError::InvalidParameter { parameter, .. } => format!("{key}.{parameter}"),
                _ => format!("{key}.file"),
            };
            SceneError::Profile {
                location: self.locator.value_location(&at),
                key: key.to_owned(),
                problem: Box::new(problem),
            }
        })?;
        Ok(BuiltProfile {
            motion,
            kind: profile.kind(),
            constant: match profile {
                Profile::Constant { value } => Some(value),
                _ => None,
            },
            shorthand: false,
        })
    }

    fn choice_of(&self, key: &str, value: &str, choices: &[&str], listed: &str) -> SceneError {
        let mut allowed = format!("one of {listed}");
        if let Some(close) = closest(value, choices.iter().copied()) {
            allowed.push_str(&format!(" (did you mean \"{close}\"?)"));
        }
        self.invalid(key, allowed)
    }

    /// Turns serde's complaint about a profile table into a located error.
    fn profile_format_error(
        &self,
        key: &str,
        kind: &str,
        table: &toml::Table,
        message: &str,
    ) -> SceneError {
        let names = backticked(message);
        if message.starts_with("unknown field") && !names.is_empty() {
            let unknown = names[0];
            let mut allowed: Vec<String> = vec!["kind".to_owned()];
            allowed.extend(names[1..].iter().map(|s| (*s).to_owned()));
            let path = format!("{key}.{unknown}");
            return SceneError::UnknownKey {
                location: self.locator.key_location(&path),
                suggestion: closest(unknown, allowed.iter().map(String::as_str))
                    .map(|s| format!("{key}.{s}")),
                key: path,
                allowed,
            };
        }
        if message.starts_with("missing field") && !names.is_empty() {
            let parameter = names[0];
            let meaning = PROFILE_PARAMETERS
                .iter()
                .find(|(name, _)| *name == parameter)
                .map_or("a parameter of the profile", |(_, meaning)| meaning);
            return self.missing(
                key,
                parameter,
                format!("{meaning}, which a `{kind}` profile needs"),
            );
        }
        // A wrong type: find the parameter that is not what it must be.
        for (name, value) in table {
            let path = format!("{key}.{name}");
            if name == "interpolation" {
                match value.as_str() {
                    Some(given) if Interpolation::NAMES.contains(&given) => continue,
                    Some(given) => {
                        let listed = Interpolation::NAMES
                            .iter()
                            .map(|n| format!("\"{n}\""))
                            .collect::<Vec<_>>()
                            .join(", ");
                        return self.choice_of(&path, given, Interpolation::NAMES, &listed);
                    }
                    None => {
                        return self.invalid(&path, "\"spline\", \"linear\" or \"pchip\"");
                    }
                }
            }
            let wrong = match name.as_str() {
                "kind" => false,
                "file" => !value.is_str(),
                _ => !(value.is_integer() || value.is_float()),
            };
            if wrong {
                let allowed = if name == "file" {
                    "a string, the path of a CSV file relative to the scene"
                } else {
                    "a number"
                };
                return self.invalid(&path, allowed);
            }
        }
        SceneError::Schema {
            location: self.locator.value_location(key),
            message: format!("`{key}`: {message}"),
        }
    }
}

/// A profile-valued key, built.
struct BuiltProfile {
    motion: MotionProfile,
    kind: &'static str,
    /// The value, for a number or a `constant` profile.
    constant: Option<f64>,
    /// Whether it was written as a plain number.
    shorthand: bool,
}

/// The `samples + 1` equal times 0, t_end/samples, …, t_end (only 0 when
/// `samples` is 0).
fn sample_times(t_end: f64, samples: usize) -> impl Iterator<Item = f64> {
    (0..=samples).map(move |i| {
        if samples == 0 {
            0.0
        } else {
            t_end * i as f64 / samples as f64
        }
    })
}

/// The first time in [0, t_end] at which `fails` holds, looked for at the
/// [`sample_times`]: 0 if it fails at t = 0, else the first failing sample
/// moved back by bisection against the passing sample before it, to
/// round-off. `None` if no sample fails (a failure that starts and ends
/// between two samples goes unseen; [`SAMPLES`] makes that unlikely for the
/// smooth profiles of a scene).
fn first_failure(t_end: f64, samples: usize, fails: impl Fn(f64) -> bool) -> Option<f64> {
    let mut passed = None;
    for t in sample_times(t_end, samples) {
        if !fails(t) {
            passed = Some(t);
            continue;
        }
        let Some(mut good) = passed else {
            return Some(t);
        };
        let mut bad = t;
        for _ in 0..100 {
            let middle = 0.5 * (good + bad);
            if middle <= good || middle >= bad {
                break;
            }
            if fails(middle) {
                bad = middle;
            } else {
                good = middle;
            }
        }
        return Some(bad);
    }
    None
}

/// `x` with `digits` digits after the first significant one, as `{:e}`
/// rounds it: a time or ratio for a message, free of bisection noise.
fn rounded(x: f64, digits: usize) -> f64 {
    format!("{x:.digits$e}").parse().unwrap_or(x)
}
