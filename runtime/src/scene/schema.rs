//! The scene format itself: every key with what it allows ([`SCHEMA`], which
//! `docs/scenes.md` documents key by key), the profiles' parameters, and the
//! sections as serde reads them (types checked, values not yet). Ranges,
//! defaults and combinations are the validation's.

use serde::Deserialize;

/// Every key of the scene format, by path (`[k]` standing for any index),
/// with what it allows. Error messages take their "it must be …" from here,
/// and `docs/scenes.md` documents each path.
pub const SCHEMA: &[(&str, &str)] = &[
    ("title", "a string"),
    ("model", "a table"),
    ("model.fields", "\"xy\", \"xz\" or \"xyz\""),
    ("model.rotary_inertia", "true or false (with \"xyz\" only)"),
    ("model.reduce_planar", "true or false"),
    (
        "model.rotation_order",
        "\"exact\" (order 6, the default there), 2 or 3 (with \"xyz\" and \"small-strain\" only)",
    ),
    (
        "model.couplings",
        "a table of the strain energy's coupling groups, each true (kept, the default) or false (switched off)",
    ),
    ("model.couplings.axial_bending", "true or false"),
    ("model.couplings.bending_bending", "true or false"),
    ("model.couplings.bending_torsion", "true or false"),
    ("model.kinematics", "\"small-strain\" or \"second-order\""),
    ("model.order", "2, 3, 4 or 6 (6 with \"small-strain\" only)"),
    ("model.element", "\"cubic-axial\" or \"plain\""),
    (
        "segment",
        "an array of one or more tables `[[segment]]`, from the joint outwards",
    ),
    (
        "segment[k].length",
        "a finite number > 0 (m) or a profile table that stays > 0",
    ),
    ("segment[k].elements", "an integer from 1 to 100000"),
    ("segment[k].E", "a number > 0 (Pa)"),
    ("segment[k].G", "a number > 0 (Pa)"),
    ("segment[k].rho", "a number > 0 (kg/m³)"),
    ("segment[k].A", "a number > 0 (m²)"),
    ("segment[k].Iy", "a number > 0 (m⁴)"),
    ("segment[k].Iz", "a number > 0 (m⁴)"),
    ("segment[k].J", "a number > 0 (m⁴)"),
    ("motion", "a table"),
    ("motion.gravity", "an array of 3 finite numbers (m/s²)"),
    (
        "motion.omega_x",
        "a finite number (rad/s) or a profile table",
    ),
    (
        "motion.omega_y",
        "a finite number (rad/s) or a profile table",
    ),
    (
        "motion.omega_z",
        "a finite number (rad/s) or a profile table",
    ),
    (
        "motion.rotation",
        "a table with `sequence` and `angles`: the joint frame's orientation (instead of `motion.omega_x/y/z`)",
    ),
    (
        "motion.rotation.sequence",
        "an intrinsic sequence of three axes, adjacent ones different: \"zyx\", \"zxy\", \"yxz\", \"yzx\", \"xyz\", \"xzy\", \"zxz\", \"zyz\", \"yxy\", \"yzy\", \"xyx\" or \"xzx\"",
    ),
    (
        "motion.rotation.angles",
        "an array of 3 angles (rad), each a finite number or a profile table",
    ),
    ("motion.origin_x", "a finite number (m) or a profile table"),
    ("motion.origin_y", "a finite number (m) or a profile table"),
    ("motion.origin_z", "a finite number (m) or a profile table"),
    ("damping", "a table"),
    ("damping.mass", "a number ≥ 0 (1/s)"),
    ("damping.stiffness", "a number ≥ 0 (s)"),
    ("tip", "a table"),
    ("tip.mass", "a number ≥ 0 (kg)"),
    (
        "tip.rotary_inertia",
        "an array of 3 numbers ≥ 0 (kg m²): a payload's principal moments of inertia about the tip section's x (tangent), y and z axes",
    ),
    (
        "tip.force",
        "an array of 3 finite numbers (N, joint components): all three with the spatial fields, only those in the plane with planar fields",
    ),
    (
        "tip.moment",
        "an array of 3 finite numbers (N m, joint components): any components with the spatial fields, only the one about the plane's normal with planar fields",
    ),
    (
        "hub",
        "a table: a hub whose rotation about one joint axis is an unknown, driven by a torque (docs/hub.md)",
    ),
    (
        "hub.axis",
        "\"x\", \"y\" or \"z\": the joint axis the hub turns about",
    ),
    (
        "hub.inertia",
        "a number ≥ 0 (kg m²): the hub's moment of inertia about its axis (0: a pinned root)",
    ),
    (
        "hub.damping",
        "a number ≥ 0 (N m s): viscous damping of the hub's bearing",
    ),
    (
        "hub.angle",
        "a finite number (rad): the hub's initial angle",
    ),
    (
        "hub.rate",
        "a finite number (rad/s): the hub's initial rate",
    ),
    (
        "hub.torque",
        "a finite number (N m) or a profile table: the torque on the hub (a feed-forward with `hub.control`)",
    ),
    (
        "hub.control",
        "a table `{ kind = \"pd\", kp, kd, angle }`: a feedback law on the hub's angle",
    ),
    ("hub.control.kind", "\"pd\""),
    ("hub.control.kp", "a number ≥ 0 (N m/rad)"),
    ("hub.control.kd", "a number ≥ 0 (N m s/rad)"),
    (
        "hub.control.angle",
        "a finite number (rad) or a profile table: the reference angle (its derivative the reference rate)",
    ),
    ("load", "an array of tables `[[load]]`, each a point load"),
    (
        "load[k].at",
        "\"tip\" or a distance from the joint along the undeformed axis, a number > 0 (m) and not beyond the tip (a fixed length)",
    ),
    (
        "load[k].force",
        "an array of 3 finite numbers (N): joint components, or section components with `follower = true`; only those in the plane with planar fields",
    ),
    (
        "load[k].moment",
        "an array of 3 finite numbers (N m): joint components, or section components with `follower = true`; only the one about the plane's normal with planar fields",
    ),
    ("load[k].follower", "true or false"),
    (
        "load[k].scale",
        "a finite number or a profile table: the load's factor in time",
    ),
    ("initial", "a table"),
    ("initial.state", "\"rest\" or \"static\""),
    ("solver", "a table"),
    (
        "solver.integrator",
        "\"generalized-alpha\", \"rk45\", \"radau5\", \"energy-conserving\" or \"rodas4\"",
    ),
    ("solver.rho_inf", "a number in [0, 1]"),
    ("solver.dt", "a number > 0 (s)"),
    ("solver.adaptive", "true or false"),
    ("solver.tolerance", "a number > 0"),
    ("solver.dt_min", "a number > 0 (s)"),
    ("solver.dt_max", "a number > 0 (s)"),
    ("solver.t_end", "a number > 0 (s)"),
    ("solver.newton_tolerance", "a number > 0"),
    ("solver.max_iterations", "an integer ≥ 1"),
    ("solver.jacobian", "\"reuse\" or \"every-iteration\""),
    ("output", "a table"),
    ("output.every", "a number > 0 (s)"),
];

/// The keys of the profiles' tables, with what each is.
pub(super) const PROFILE_PARAMETERS: &[(&str, &str)] = &[
    ("value", "the constant value"),
    ("final", "the final value, reached at `duration` and held"),
    ("duration", "the duration of the ramp or step, s (> 0)"),
    ("from", "the value before the step"),
    ("to", "the value after the step"),
    ("start", "the time the step begins, s"),
    ("amplitude", "the amplitude of the sine"),
    ("frequency", "the frequency of the sine, Hz"),
    (
        "file",
        "the CSV file of `t,value` rows, relative to the scene",
    ),
    (
        "interpolation",
        "how a table passes through its rows, \"spline\", \"linear\" or \"pchip\"",
    ),
];

/// What `path` allows, from [`SCHEMA`]: indices match `[k]`; an array element
/// without an entry of its own takes its array's.
pub(super) fn allowed(path: &str) -> Option<&'static str> {
    let mut pattern = String::with_capacity(path.len());
    let mut chars = path.chars().peekable();
    while let Some(c) = chars.next() {
        pattern.push(c);
        if c == '[' {
            while chars.next_if(|c| *c != ']').is_some() {}
            pattern.push('k');
        }
    }
    loop {
        if let Some((_, allowed)) = SCHEMA.iter().find(|(key, _)| *key == pattern) {
            return Some(allowed);
        }
        match pattern.strip_suffix("[k]") {
            Some(parent) => pattern = parent.to_owned(),
            None => return None,
        }
    }
}

// The sections as serde reads them: types checked, values not yet.

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScene {
    pub(super) title: Option<String>,
    #[serde(default)]
    pub(super) model: RawModel,
    pub(super) segment: Option<Vec<RawSegment>>,
    #[serde(default)]
    pub(super) motion: RawMotion,
    #[serde(default)]
    pub(super) damping: RawDamping,
    #[serde(default)]
    pub(super) tip: RawTip,
    pub(super) load: Option<Vec<RawLoad>>,
    pub(super) hub: Option<RawHub>,
    #[serde(default)]
    pub(super) initial: RawInitial,
    #[serde(default)]
    pub(super) solver: RawSolver,
    #[serde(default)]
    pub(super) output: RawOutput,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLoad {
    /// `"tip"` or a number; read in `to_model`.
    pub(super) at: Option<toml::Value>,
    pub(super) force: Option<Vec<f64>>,
    pub(super) moment: Option<Vec<f64>>,
    pub(super) follower: Option<bool>,
    /// A number or a profile table.
    pub(super) scale: Option<toml::Value>,
}

/// `model.rotation_order`: a number (the series' order p) or a name
/// (`"exact"`).
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum RawRotationOrder {
    Number(i64),
    Name(String),
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawModel {
    pub(super) fields: Option<String>,
    pub(super) kinematics: Option<String>,
    pub(super) order: Option<i64>,
    pub(super) element: Option<String>,
    pub(super) rotary_inertia: Option<bool>,
    pub(super) reduce_planar: Option<bool>,
    pub(super) rotation_order: Option<RawRotationOrder>,
    pub(super) couplings: Option<RawCouplings>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCouplings {
    pub(super) axial_bending: Option<bool>,
    pub(super) bending_bending: Option<bool>,
    pub(super) bending_torsion: Option<bool>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSegment {
    /// A number or a profile table; read as a profile in `to_model`, where
    /// its keys are checked against its kind.
    pub(super) length: Option<toml::Value>,
    pub(super) elements: Option<i64>,
    #[serde(rename = "E")]
    pub(super) young: Option<f64>,
    #[serde(rename = "G")]
    pub(super) shear: Option<f64>,
    pub(super) rho: Option<f64>,
    #[serde(rename = "A")]
    pub(super) area: Option<f64>,
    #[serde(rename = "Iy")]
    pub(super) iy: Option<f64>,
    #[serde(rename = "Iz")]
    pub(super) iz: Option<f64>,
    #[serde(rename = "J")]
    pub(super) torsion: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMotion {
    pub(super) gravity: Option<Vec<f64>>,
    pub(super) omega_x: Option<toml::Value>,
    pub(super) omega_y: Option<toml::Value>,
    pub(super) omega_z: Option<toml::Value>,
    pub(super) origin_x: Option<toml::Value>,
    pub(super) origin_y: Option<toml::Value>,
    pub(super) origin_z: Option<toml::Value>,
    pub(super) rotation: Option<RawRotation>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRotation {
    pub(super) sequence: Option<String>,
    /// Numbers or profile tables; read as profiles in `to_model`.
    pub(super) angles: Option<Vec<toml::Value>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawDamping {
    pub(super) mass: Option<f64>,
    pub(super) stiffness: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTip {
    pub(super) mass: Option<f64>,
    pub(super) rotary_inertia: Option<Vec<f64>>,
    pub(super) force: Option<Vec<f64>>,
    pub(super) moment: Option<Vec<f64>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawHub {
    pub(super) axis: Option<String>,
    pub(super) inertia: Option<f64>,
    pub(super) damping: Option<f64>,
    pub(super) angle: Option<f64>,
    pub(super) rate: Option<f64>,
    /// A number or a profile table.
    pub(super) torque: Option<toml::Value>,
    pub(super) control: Option<RawControl>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawControl {
    pub(super) kind: Option<String>,
    pub(super) kp: Option<f64>,
    pub(super) kd: Option<f64>,
    /// A number or a profile table.
    pub(super) angle: Option<toml::Value>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawInitial {
    pub(super) state: Option<String>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSolver {
    pub(super) integrator: Option<String>,
    pub(super) rho_inf: Option<f64>,
    pub(super) dt: Option<f64>,
    pub(super) adaptive: Option<bool>,
    pub(super) tolerance: Option<f64>,
    pub(super) dt_min: Option<f64>,
    pub(super) dt_max: Option<f64>,
    pub(super) t_end: Option<f64>,
    pub(super) newton_tolerance: Option<f64>,
    pub(super) max_iterations: Option<i64>,
    pub(super) jacobian: Option<String>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawOutput {
    pub(super) every: Option<f64>,
}
