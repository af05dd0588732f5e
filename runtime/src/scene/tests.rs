//! The scene reader end to end: from text (and overrides) to a model or to
//! an error naming the key, the value, the place and what is allowed.

use super::error::{closest, edit_distance, number};
use super::schema::{PROFILE_PARAMETERS, allowed};
use super::*;
use crate::model::{
    DampingSpec, InitialState, IntegratorKind, JacobianPolicy, LoadPlace, OutputSpec, SolverSpec,
    quoted_choices,
};
use crate::motion::Profile;
use flexbeam_generated::{
    ALL_COUPLINGS, BENDING_TORSION, ElementKind, Fields, Kinematics, Section,
};
use flexbeam_tests::support::temp_dir;
use serde::Deserialize;

const KANE: &str = r#"title = "Kane, Ryan & Banerjee (1987) spin-up"
[model]
fields = "xy"            # "xy" | "xz"
kinematics = "small-strain"  # default; or "second-order"
order = 4                # 2 | 3 | 4 | 6 (default: 6 small-strain, 4 second-order)
element = "cubic-axial"  # default; or "plain"
[[segment]]              # one or more, from the joint outwards
length = 10.0            # m
elements = 10
E = 7.0e10               # Pa
rho = 3000.0
A = 4.0e-4
Iz = 2.0e-7
[motion]
gravity = [0.0, 0.0, 0.0]          # m/s², inertial frame (optional)
[motion.omega_z]         # joint angular velocity about its z axis
kind = "spin-up"
final = 6.0
duration = 15.0
[damping]                          # optional: D = mass·M + stiffness·K_linear
mass = 0.0
stiffness = 0.0
[tip]                              # optional payload
mass = 0.0
[initial]
state = "rest"                     # "rest" | "static"
[solver]
integrator = "generalized-alpha"   # or "rk45"
rho_inf = 0.9                      # [0, 1]
dt = 1e-3                          # fixed step, or first step when adaptive
adaptive = false
tolerance = 1e-6
dt_min = 1e-9
t_end = 30.0
newton_tolerance = 1e-10
max_iterations = 25
jacobian = "reuse"                 # or "every-iteration" (default)
[output]
every = 0.01
"#;

/// The smallest scene: everything else defaulted.
const MINIMAL: &str = r#"[model]
fields = "xz"
[[segment]]
length = 2
elements = 4
E = 2.1e11
rho = 7850
A = 1e-4
Iy = 8.3e-10
[solver]
dt = 0.002
t_end = 1
"#;

fn model(text: &str) -> Result<ModelSpec, SceneError> {
    Scene::from_str(text, Path::new("."))?.to_model()
}

fn with_overrides(text: &str, overrides: &[(&str, &str)]) -> Result<ModelSpec, SceneError> {
    Scene::from_str_with_overrides(text, Path::new("."), overrides)?.to_model()
}

fn error(text: &str) -> String {
    model(text)
        .expect_err("the scene must be rejected")
        .to_string()
}

/// `text` with the first occurrence of `from` replaced.
fn edit(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "{from:?} is not in the scene");
    text.replacen(from, to, 1)
}

/// The 1-based line of the first occurrence of `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text[..text.find(needle).expect("needle in text")]
        .matches('\n')
        .count()
        + 1
}

fn assert_contains(message: &str, parts: &[&str]) {
    for part in parts {
        assert!(message.contains(part), "{part:?} missing from: {message}");
    }
}

#[test]
fn kane_example_parses_into_the_expected_model() {
    let m = model(KANE).unwrap();
    assert_eq!(m.title, "Kane, Ryan & Banerjee (1987) spin-up");
    assert_eq!(m.fields, Fields::Xy);
    assert_eq!(m.kinematics, Kinematics::SmallStrain);
    assert_eq!(m.order, 4);
    assert_eq!(m.element, ElementKind::CubicAxial);
    assert_eq!(m.segments.len(), 1);
    let segment = &m.segments[0];
    assert!(segment.fixed_length());
    assert_eq!(segment.elements, 10);
    assert_eq!(segment.length.sample(12.0).value, 10.0);
    assert_eq!(
        segment.section,
        Section {
            ea: 7.0e10 * 4.0e-4,
            eiy: 0.0,
            eiz: 7.0e10 * 2.0e-7,
            gj: 0.0,
            rho_a: 3000.0 * 4.0e-4,
            // The polar part always (read by spatial kernels only); the
            // bending parts with `model.rotary_inertia = true` only.
            rho_ip: 3000.0 * 2.0e-7,
            rho_iy: 0.0,
            rho_iz: 0.0,
        }
    );
    let spin = m.motion.omega[2].as_ref().expect("omega_z");
    assert!((spin.sample(7.5).value - 3.0).abs() < 1e-14);
    assert_eq!(spin.sample(20.0).value, 6.0);
    assert!(m.motion.omega[0].is_none() && m.motion.omega[1].is_none());
    assert!(m.motion.origin.iter().all(Option::is_none));
    assert_eq!(m.motion.gravity, [0.0; 3]);
    assert_eq!(m.damping, DampingSpec::default());
    assert_eq!(m.tip_mass, 0.0);
    assert_eq!(m.initial, InitialState::Rest);
    assert_eq!(
        m.solver,
        SolverSpec {
            integrator: IntegratorKind::GeneralizedAlpha,
            rho_inf: 0.9,
            dt: 1e-3,
            adaptive: false,
            tolerance: 1e-6,
            dt_min: 1e-9,
            dt_max: 30.0,
            t_end: 30.0,
            newton_tolerance: 1e-10,
            max_iterations: 25,
            jacobian: JacobianPolicy::Reuse,
        }
    );
    assert_eq!(m.output, OutputSpec { every: 0.01 });
}

#[test]
fn defaults_are_applied() {
    let m = model(MINIMAL).unwrap();
    assert_eq!(m.title, "untitled");
    assert_eq!(m.fields, Fields::Xz);
    assert_eq!(m.kinematics, Kinematics::SmallStrain);
    assert_eq!(m.order, 6);
    assert_eq!(m.element, ElementKind::CubicAxial);
    assert_eq!(m.motion.gravity, [0.0; 3]);
    assert!(m.motion.omega.iter().all(Option::is_none));
    assert_eq!(m.damping, DampingSpec::default());
    assert_eq!(m.tip_mass, 0.0);
    assert_eq!(m.initial, InitialState::Rest);
    assert_eq!(m.output.every, 0.01);
    let s = m.solver;
    assert_eq!(s.integrator, IntegratorKind::GeneralizedAlpha);
    assert_eq!(s.rho_inf, 0.9);
    assert!(!s.adaptive);
    assert_eq!(s.tolerance, 1e-6);
    assert_eq!(s.dt_min, 0.002 * 1e-6);
    assert_eq!(s.dt_max, 1.0);
    assert_eq!(s.newton_tolerance, 1e-10);
    assert_eq!(s.max_iterations, 25);
    assert_eq!(s.jacobian, JacobianPolicy::EveryIteration);
    // Integers are accepted for real numbers; the x-z section uses I_y.
    let section = m.segments[0].section;
    assert_eq!(section.eiy, 2.1e11 * 8.3e-10);
    assert_eq!(section.eiz, 0.0);
    assert_eq!(section.rho_a, 7850.0 * 1e-4);
    // dt_max never exceeds the simulated time.
    let short = model(&edit(MINIMAL, "t_end = 1", "t_end = 0.005")).unwrap();
    assert_eq!(short.solver.dt_max, 0.005);
}

#[test]
fn optional_section_constants_are_checked_and_multiplied() {
    let text = edit(
        KANE,
        "Iz = 2.0e-7",
        "Iz = 2.0e-7\nIy = 3.0e-7\nG = 2.6e10\nJ = 5e-7",
    );
    let section = model(&text).unwrap().segments[0].section;
    assert_eq!(section.eiy, 7.0e10 * 3.0e-7);
    assert_eq!(section.rho_ip, 3000.0 * (3.0e-7 + 2.0e-7));
    assert_eq!(section.gj, 2.6e10 * 5e-7);
    let message = error(&edit(&text, "G = 2.6e10", "G = -1"));
    assert_contains(
        &message,
        &[
            "`segment[0].G` = -1",
            "a number > 0 (Pa)",
            &format!(":{}:", line_of(&text, "G = ")),
        ],
    );
}

#[test]
fn unknown_key_is_named_with_its_line_and_the_closest_key() {
    let text = edit(KANE, "dt_min = 1e-9", "dt_mn = 1e-9");
    let message = error(&text);
    let line = line_of(&text, "dt_mn");
    assert_eq!(
        message.split(": unknown").next().unwrap(),
        format!("<scene>:{line}:1")
    );
    assert_contains(
        &message,
        &[
            "unknown key `solver.dt_mn`",
            "(did you mean `solver.dt_min`?)",
            "`t_end`",
        ],
    );
    // In an array of tables, and case-insensitively close.
    let text = edit(KANE, "Iz = 2.0e-7", "iz = 2.0e-7");
    let message = error(&text);
    assert_contains(
        &message,
        &[
            &format!("<scene>:{}:1", line_of(&text, "iz =")),
            "unknown key `segment[0].iz`",
            "did you mean `segment[0].Iz`?",
        ],
    );
    // A whole unknown section.
    let message = error(&edit(KANE, "[output]", "[outptu]"));
    assert_contains(
        &message,
        &["unknown key `outptu`", "did you mean `output`?"],
    );
    // Inside a profile: the profile's own keys.
    let text = edit(KANE, "duration = 15.0", "durration = 15.0");
    let message = error(&text);
    assert_contains(
        &message,
        &[
            &format!("<scene>:{}:1", line_of(&text, "durration")),
            "unknown key `motion.omega_z.durration`",
            "did you mean `motion.omega_z.duration`?",
        ],
    );
}

#[test]
fn wrong_type_names_key_value_and_line() {
    let cases = [
        (
            "elements = 10",
            "elements = \"ten\"",
            "`segment[0].elements` = \"ten\"",
            "an integer from 1 to 100000",
        ),
        (
            "elements = 10",
            "elements = 10.5",
            "`segment[0].elements` = 10.5",
            "an integer from 1 to 100000",
        ),
        (
            "rho_inf = 0.9",
            "rho_inf = \"high\"",
            "`solver.rho_inf` = \"high\"",
            "in [0, 1]",
        ),
        (
            "adaptive = false",
            "adaptive = 0",
            "`solver.adaptive` = 0",
            "true or false",
        ),
        (
            "fields = \"xy\"",
            "fields = 2",
            "`model.fields` = 2",
            "\"xy\", \"xz\" or \"xyz\"",
        ),
        (
            "gravity = [0.0, 0.0, 0.0]",
            "gravity = [0.0, 0.0, \"down\"]",
            "`motion.gravity[2]` = \"down\"",
            "3 finite numbers",
        ),
        (
            "length = 10.0",
            "length = \"long\"",
            "`segment[0].length` = \"long\"",
            "> 0 (m)",
        ),
        (
            "final = 6.0",
            "final = \"six\"",
            "`motion.omega_z.final` = \"six\"",
            "a number",
        ),
    ];
    for (from, to, key_and_value, allowed) in cases {
        let text = edit(KANE, from, to);
        let message = error(&text);
        let line = line_of(&text, to);
        assert_contains(
            &message,
            &[&format!("<scene>:{line}:"), key_and_value, allowed],
        );
    }
    let message = error(&format!(
        "output = 3\n{}",
        edit(KANE, "[output]\nevery = 0.01", "")
    ));
    assert_contains(
        &message,
        &["`output` = 3 is not allowed; it must be a table"],
    );
    let message = error(&edit(KANE, "[[segment]]", "[segment]"));
    assert_contains(&message, &["`segment` = a table", "[[segment]]"]);
}

#[test]
fn out_of_range_value_names_key_value_allowed_and_line() {
    let cases = [
        (
            "rho_inf = 0.9",
            "rho_inf = 1.5",
            "`solver.rho_inf` = 1.5 is not allowed; it must be a number in [0, 1]",
        ),
        (
            "elements = 10",
            "elements = 0",
            "`segment[0].elements` = 0 is not allowed; it must be an integer from 1 to 100000",
        ),
        (
            "E = 7.0e10",
            "E = -7.0e10",
            "`segment[0].E` = -7.0e10 is not allowed; it must be a number > 0 (Pa)",
        ),
        (
            "length = 10.0",
            "length = 0",
            "`segment[0].length` = 0 is not allowed; it must be a number > 0 (m)",
        ),
        (
            "order = 4",
            "order = 5",
            "`model.order` = 5 is not allowed; it must be 2, 3, 4 or 6 (6 with \"small-strain\" only)",
        ),
        ("dt = 1e-3", "dt = 0", "`solver.dt` = 0 is not allowed"),
        (
            "t_end = 30.0",
            "t_end = -1",
            "`solver.t_end` = -1 is not allowed",
        ),
        (
            "every = 0.01",
            "every = 0",
            "`output.every` = 0 is not allowed; it must be a number > 0 (s)",
        ),
        (
            "tolerance = 1e-6",
            "tolerance = -1e-6",
            "`solver.tolerance` = -1e-6",
        ),
        (
            "max_iterations = 25",
            "max_iterations = 0",
            "`solver.max_iterations` = 0",
        ),
        (
            "mass = 0.0\n[initial]",
            "mass = -2\n[initial]",
            "`tip.mass` = -2 is not allowed; it must be a number ≥ 0 (kg)",
        ),
        (
            "stiffness = 0.0",
            "stiffness = -1e-3",
            "`damping.stiffness` = -1e-3",
        ),
        (
            "gravity = [0.0, 0.0, 0.0]",
            "gravity = [0.0, -9.81]",
            "`motion.gravity` = [0.0, -9.81]",
        ),
        (
            "gravity = [0.0, 0.0, 0.0]",
            "gravity = [0.0, nan, 0.0]",
            "`motion.gravity` = [0.0, nan, 0.0]",
        ),
        (
            "state = \"rest\"",
            "state = \"resting\"",
            "`initial.state` = \"resting\" is not allowed; it must be \"rest\" or \"static\" (did you mean \"rest\"?)",
        ),
        (
            "integrator = \"generalized-alpha\"",
            "integrator = \"generalised-alpha\"",
            "(did you mean \"generalized-alpha\"?)",
        ),
        (
            "integrator = \"generalized-alpha\"",
            "integrator = \"rodas\"",
            "`solver.integrator` = \"rodas\" is not allowed; it must be \"generalized-alpha\", \"rk45\", \"radau5\", \"energy-conserving\" or \"rodas4\" (did you mean \"rodas4\"?)",
        ),
        (
            "jacobian = \"reuse\"",
            "jacobian = \"every-iteratoin\"",
            "`solver.jacobian` = \"every-iteratoin\" is not allowed; it must be \"reuse\" or \"every-iteration\" (did you mean \"every-iteration\"?)",
        ),
        (
            "jacobian = \"reuse\"",
            "jacobian = \"resue\"",
            "(did you mean \"reuse\"?)",
        ),
        (
            "element = \"cubic-axial\"",
            "element = \"hermite\"",
            "`model.element` = \"hermite\"",
        ),
        (
            "dt = 1e-3",
            "dt = 31",
            "`solver.dt` = 31 is not allowed; it must be a number > 0 and ≤ solver.t_end = 30 (s)",
        ),
    ];
    for (from, to, expected) in cases {
        let text = edit(KANE, from, to);
        let message = error(&text);
        let needle = to.lines().next().unwrap();
        assert_contains(
            &message,
            &[&format!("<scene>:{}:", line_of(&text, needle)), expected],
        );
    }
}

#[test]
fn adaptive_step_bounds_and_rk45() {
    let adaptive = edit(KANE, "adaptive = false", "adaptive = true");
    assert!(model(&adaptive).unwrap().solver.adaptive);
    let message = error(&edit(&adaptive, "dt = 1e-3", "dt = 50.0"));
    assert_contains(
        &message,
        &[
            "`solver.dt` = 50",
            "[solver.dt_min, solver.dt_max] = [1e-9, 30]",
            "defaulting",
        ],
    );
    let message = error(&edit(&adaptive, "dt_min = 1e-9", "dt_min = 0.1"));
    assert_contains(&message, &["`solver.dt_min` = 0.1", "≤ solver.dt = 0.001"]);
    let rk45 = edit(
        KANE,
        "integrator = \"generalized-alpha\"",
        "integrator = \"rk45\"",
    );
    let message = error(&rk45);
    assert_contains(&message, &["`solver.adaptive` = false", "always adapts"]);
    let rk45 = edit(&rk45, "adaptive = false\n", "");
    let solver = model(&rk45).unwrap().solver;
    assert_eq!(solver.integrator, IntegratorKind::RungeKutta45);
    assert!(solver.adaptive);
}

#[test]
fn missing_section_key_is_named_with_its_meaning() {
    let text = edit(KANE, "Iz = 2.0e-7\n", "");
    let message = error(&text);
    assert_contains(
        &message,
        &[
            &format!("<scene>:{}:", line_of(&text, "[[segment]]")),
            "segment[0] is missing `Iz`: bending in the x-y plane needs I_z (m⁴)",
        ],
    );
    let text = edit(MINIMAL, "Iy = 8.3e-10\n", "Iz = 1e-9\n");
    assert_contains(
        &error(&text),
        &["segment[0] is missing `Iy`: bending in the x-z plane"],
    );
    let message = error(&edit(KANE, "t_end = 30.0\n", ""));
    assert_contains(
        &message,
        &[
            &format!("<scene>:{}:", line_of(KANE, "[solver]")),
            "solver is missing `t_end`",
        ],
    );
    // A second segment without elements.
    let text =
        format!("{KANE}[[segment]]\nlength = 1.0\nE = 1e9\nrho = 1e3\nA = 1e-4\nIz = 1e-8\n");
    let message = error(&text);
    let second = text.rfind("[[segment]]").unwrap();
    let line = text[..second].matches('\n').count() + 1;
    assert_contains(
        &message,
        &[
            &format!("<scene>:{line}:"),
            "segment[1] is missing `elements`",
        ],
    );
    // No segments at all, no [model].
    assert_contains(
        &error("[solver]\ndt = 1\nt_end = 2\n[model]\nfields = \"xy\"\n"),
        &["the scene is missing `segment`"],
    );
    assert_contains(
        &error("[solver]\ndt = 1\nt_end = 2\n"),
        &["<scene>: model is missing `fields`"],
    );
    // A profile without its kind or a parameter.
    let text = edit(KANE, "kind = \"spin-up\"\n", "");
    assert_contains(
        &error(&text),
        &[
            &format!("<scene>:{}:", line_of(&text, "[motion.omega_z]")),
            "motion.omega_z is missing `kind`",
        ],
    );
    let text = edit(KANE, "duration = 15.0\n", "");
    assert_contains(
        &error(&text),
        &[
            "motion.omega_z is missing `duration`: the duration of the ramp or step, s (> 0), which a `spin-up` profile needs",
        ],
    );
}

#[test]
fn profile_parameters_are_checked_where_they_are() {
    let text = edit(KANE, "duration = 15.0", "duration = 0.0");
    let message = error(&text);
    assert_contains(
        &message,
        &[
            &format!("<scene>:{}:12", line_of(&text, "duration = 0.0")),
            "`motion.omega_z`: `spin-up` profile: `duration` = 0 is not allowed",
        ],
    );
    let message = error(&edit(KANE, "kind = \"spin-up\"", "kind = \"spinup\""));
    assert_contains(
        &message,
        &[
            "`motion.omega_z.kind` = \"spinup\"",
            "did you mean \"spin-up\"?",
        ],
    );
    // Two swapped letters are one typo.
    let message = error(&edit(KANE, "kind = \"spin-up\"", "kind = \"tabel\""));
    assert_contains(
        &message,
        &[
            "`motion.omega_z.kind` = \"tabel\"",
            "did you mean \"table\"?",
        ],
    );
    let message = error(&edit(KANE, "omega_z]", "omega_q]"));
    assert_contains(
        &message,
        &[
            "unknown key `motion.omega_q`",
            "did you mean `motion.omega_x`?",
        ],
    );
    let message = error(&edit(
        KANE,
        "[motion.omega_z]",
        "omega_y = true\n[motion.omega_z]",
    ));
    assert_contains(
        &message,
        &[
            "`motion.omega_y` = true",
            "a finite number (rad/s) or a profile table",
        ],
    );
    let message = error(&edit(
        KANE,
        "[motion]",
        "[motion]\norigin_x = { kind = \"table\", file = \"nowhere.csv\" }",
    ));
    assert_contains(
        &message,
        &[
            "<scene>:15:37:",
            "`motion.origin_x`: motion table",
            "nowhere.csv",
        ],
    );
    // A number is a constant.
    let m = model(&edit(
        KANE,
        "[motion]",
        "[motion]\nomega_y = 1.5\norigin_z = -2",
    ))
    .unwrap();
    assert_eq!(m.motion.omega[1].as_ref().unwrap().sample(3.0).value, 1.5);
    assert_eq!(m.motion.origin[2].as_ref().unwrap().sample(3.0).value, -2.0);
}

#[test]
fn length_profile_reaching_zero_reports_the_time() {
    let text = edit(
        KANE,
        "length = 10.0",
        "length = { kind = \"smooth-step\", from = 2.0, to = -2.0, start = 1.0, duration = 4.0 }",
    );
    let model_error = model(&text).unwrap_err();
    let SceneError::LengthNotPositive { time, .. } = model_error else {
        panic!("{model_error}")
    };
    // Symmetric step: zero at its middle.
    assert!((time - 3.0).abs() < 1e-9, "{time}");
    assert_contains(
        &model_error.to_string(),
        &[
            &format!("<scene>:{}:", line_of(&text, "length =")),
            "`segment[0].length` (a `smooth-step` profile) reaches 0 m at t = 3 s",
            "must stay > 0 over [0, solver.t_end] = [0, 30] s",
        ],
    );
    // Negative from the start.
    let text = edit(
        KANE,
        "length = 10.0",
        "length = { kind = \"sine\", amplitude = 1.0, frequency = 0.1, offset = -0.5 }",
    );
    assert_contains(&error(&text), &["(a `sine` profile) is -0.5 m at t = 0 s"]);
    // A length that only dips below zero after t_end is fine, and varies.
    let text = edit(
        KANE,
        "length = 10.0",
        "length = { kind = \"smooth-step\", from = 2.0, to = -2.0, start = 29.0, duration = 4.0 }",
    );
    let segment = &model(&text).unwrap().segments[0];
    assert!(!segment.fixed_length());
    // A constant profile is a fixed length; a non-positive one is an error at its value.
    let text = edit(
        KANE,
        "length = 10.0",
        "length = { kind = \"constant\", value = 3.0 }",
    );
    assert!(model(&text).unwrap().segments[0].fixed_length());
    let text = edit(
        KANE,
        "length = 10.0",
        "length = { kind = \"constant\", value = -3.0 }",
    );
    assert_contains(
        &error(&text),
        &["`segment[0].length.value` = -3.0 is not allowed; it must be a number > 0 (m)"],
    );
}

/// Two tubes: the second retracts from 4 m to `to` m over [2, 12] s.
fn two_tubes(to: f64, elements: [usize; 2]) -> String {
    format!(
        r#"[model]
fields = "xy"
[[segment]]
length = 4.0
elements = {}
E = 7e10
rho = 2700
A = 6e-4
Iz = 1.2e-6
[[segment]]
elements = {}
E = 7e10
rho = 2700
A = 4e-4
Iz = 6e-7
[segment.length]
kind = "smooth-step"
from = 4.0
to = {to}
start = 2.0
duration = 10.0
[solver]
dt = 1e-3
t_end = 20
"#,
        elements[0], elements[1]
    )
}

#[test]
fn element_ratio_of_adjacent_segments_is_limited() {
    // 4 m / 2 elements against 0.2 m / 2: a ratio of exactly 20 is allowed.
    assert!(model(&two_tubes(0.2, [2, 2])).is_ok());
    // Retracting to 0.1 m makes the second tube's elements 0.05 m, 40×
    // shorter than the first tube's 2 m: refused with the time the ratio
    // passes 20 (l₂ = 0.2 m) and the segments.
    let text = two_tubes(0.1, [2, 2]);
    let e = model(&text).unwrap_err();
    let SceneError::ElementRatio {
        short,
        long,
        time,
        worst_ratio,
        ..
    } = e
    else {
        panic!("{e}")
    };
    assert_eq!((short, long), (1, 0));
    assert!((worst_ratio - 40.0).abs() < 1e-9, "{worst_ratio}");
    // The ratio passes 20 where l₂ = 0.2 m.
    let step = Profile::SmoothStep {
        from: 4.0,
        to: 0.1,
        start: 2.0,
        duration: 10.0,
    }
    .build(Path::new("."))
    .unwrap();
    assert!((step.sample(time).value - 0.2).abs() < 1e-8, "{time}");
    let message = e.to_string();
    assert_contains(
        &message,
        &[
            &format!("<scene>:{}:", line_of(&text, "[segment.length]")),
            "the elements of `segment[1]`",
            "become 20× shorter than those of `segment[0]` (2 m)",
            &format!("at t = {} s", number(time)),
            "at most a factor 20 over [0, solver.t_end] = [0, 20] s",
            "the ratio reaches 40 at t = 12 s",
            "change `segment[1].elements` or `segment[0].elements`",
        ],
    );
    // More elements in the first tube keep the ratio at 20.
    assert!(model(&two_tubes(0.1, [4, 2])).is_ok());
    // A fixed mesh is checked at t = 0.
    let fixed = two_tubes(0.1, [1, 2]).replace(
        "[segment.length]\nkind = \"smooth-step\"\nfrom = 4.0\nto = 0.1\nstart = 2.0\nduration = 10.0\n",
        "length = 0.15\n",
    );
    assert_contains(
        &error(&fixed),
        &[
            "the elements of `segment[1]` (0.075 m = l/n) are 53.33× shorter than those of `segment[0]` (4 m) at t = 0 s",
        ],
    );
}

#[test]
fn profiles_that_are_not_twice_differentiable_are_warned_about() {
    let dir = std::env::temp_dir().join(format!("flexbeam-warn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A length table that starts and ends with a slope: its rate jumps
    // at t = 1 s and t = 5 s.
    std::fs::write(dir.join("deploy.csv"), "t,l\n1,2\n3,3\n5,4\n").unwrap();
    // A constant table is C².
    std::fs::write(dir.join("flat.csv"), "t,omega\n1,2\n2,2\n4,2\n").unwrap();
    let text = two_tubes(0.1, [2, 2]).replace(
        "kind = \"smooth-step\"\nfrom = 4.0\nto = 0.1\nstart = 2.0\nduration = 10.0\n",
        "kind = \"table\"\nfile = \"deploy.csv\"\n",
    ) + "[motion.omega_z]\nkind = \"table\"\nfile = \"flat.csv\"\n";
    std::fs::write(dir.join("scene.toml"), &text).unwrap();
    let m = load(&dir.join("scene.toml"), &[]).unwrap();
    let w = warnings(&m);
    assert_eq!(w.len(), 2, "{w:#?}");
    assert_contains(
        &w[0],
        &[
            "`segment[1].length`: not C² at t = 1 s: its rate jumps by 0.",
            "m/s (the sliding speed jumps",
        ],
    );
    assert_contains(
        &w[1],
        &["`segment[1].length`: not C² at t = 5 s: its rate jumps by -0."],
    );
    // Smooth profiles, and jumps outside (0, t_end), give none.
    assert!(warnings(&model(&two_tubes(0.2, [2, 2])).unwrap()).is_empty());
    let late = load(
        &dir.join("scene.toml"),
        &[("solver.t_end", "0.5"), ("solver.dt", "1e-3")],
    )
    .unwrap();
    assert!(warnings(&late).is_empty());
    // A linear table: a rate jump at every row, one warning for them all.
    std::fs::write(
        dir.join("steps.csv"),
        "t,l\n0,2\n1,2\n2,2.4\n3,3.0\n4,3.4\n5,4.0\n6,4.0\n",
    )
    .unwrap();
    let linear = text.replace(
        "file = \"deploy.csv\"\n",
        "file = \"steps.csv\"\ninterpolation = \"linear\"\n",
    );
    std::fs::write(dir.join("linear.toml"), &linear).unwrap();
    let w = warnings(&load(&dir.join("linear.toml"), &[]).unwrap());
    assert_eq!(w.len(), 1, "{w:#?}");
    assert_contains(
        &w[0],
        &[
            "`segment[1].length`: not C² at 5 times in (0, 20 s), from t = 1 s to t = 5 s: its rate jumps by up to",
            "with `\"linear\"` a rate jump",
        ],
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_table_names_its_interpolation_or_is_refused_with_the_choices() {
    let dir = temp_dir("scene-interpolation");
    std::fs::write(dir.join("w.csv"), "t,w\n0,0\n1,1\n2,1\n").unwrap();
    let scene = |interpolation: &str| {
        let text = edit(
            KANE,
            "kind = \"spin-up\"\nfinal = 6.0\nduration = 15.0",
            &format!("kind = \"table\"\nfile = \"w.csv\"\n{interpolation}"),
        );
        Scene::from_str(&text, &dir).and_then(|s| s.to_model())
    };
    for name in [
        "",
        "interpolation = \"spline\"",
        "interpolation = \"pchip\"",
        "interpolation = \"linear\"",
    ] {
        let model = scene(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        let omega = model.motion.omega[2].as_ref().unwrap();
        // Spline overshoots the flat end at 1 < t < 2, the others do not.
        let between = omega.sample(1.5).value;
        assert_eq!(
            between > 1.0 + 1e-6,
            name.is_empty() || name.contains("spline"),
            "{name}: {between}"
        );
    }
    let message = scene("interpolation = \"pchp\"").unwrap_err().to_string();
    assert_contains(
        &message,
        &[
            "`motion.omega_z.interpolation` = \"pchp\" is not allowed",
            "one of \"spline\", \"linear\", \"pchip\" (did you mean \"pchip\"?)",
        ],
    );
    let message = scene("interpolation = 3").unwrap_err().to_string();
    assert_contains(
        &message,
        &[
            "`motion.omega_z.interpolation` = 3",
            "\"spline\", \"linear\" or \"pchip\"",
        ],
    );
    let message = scene("interpolaton = \"pchip\"").unwrap_err().to_string();
    assert_contains(&message, &["did you mean `motion.omega_z.interpolation`?"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn spatial_fields_need_the_twist_constants() {
    let text = edit(KANE, "fields = \"xy\"", "fields = \"xyz\"");
    // Both bending axes and the twist need their constants.
    assert_contains(
        &error(&text),
        &["segment[0] is missing `G`", "shear modulus"],
    );
    let text = edit(&text, "Iz = 2.0e-7", "Iz = 2.0e-7\nG = 2.6e10");
    assert_contains(&error(&text), &["segment[0] is missing `Iy`", "I_y"]);
    let text = edit(&text, "G = 2.6e10", "G = 2.6e10\nIy = 2.0e-7");
    assert_contains(
        &error(&text),
        &["segment[0] is missing `J`", "torsion constant"],
    );
    let text = edit(&text, "Iy = 2.0e-7", "Iy = 2.0e-7\nJ = 4.0e-7");
    // The Kane spin-up stays in the x-y plane: it runs the planar kernels
    // unless told otherwise.
    let reduced = model(&text).unwrap();
    assert_eq!(reduced.fields, Fields::Xy);
    // It keeps what it replaced, says so, and can be undone.
    assert_eq!(
        reduced.reduced_from,
        Some(crate::model::ReducedFrom {
            fields: Fields::Xyz,
            rotation_order: None
        })
    );
    assert!(
        reduced
            .reduction_note()
            .is_some_and(|n| n.contains("`model.reduce_planar = false`")),
    );
    let whole = reduced.unreduced();
    assert_eq!((whole.fields, whole.reduced_from), (Fields::Xyz, None));
    let text = edit(
        &text,
        "element = \"cubic-axial\"",
        "element = \"cubic-axial\"\nreduce_planar = false",
    );
    let m = model(&text).unwrap();
    assert_eq!((m.fields, m.reduced_from), (Fields::Xyz, None));
    assert_eq!(m.reduction_note(), None);
    // Gravity along z leaves the plane: spatial kernels whatever the key.
    let out_of_plane = edit(
        &edit(&text, "reduce_planar = false", "reduce_planar = true"),
        "gravity = [0.0, 0.0, 0.0]",
        "gravity = [0.0, 0.0, -9.81]",
    );
    assert_eq!(model(&out_of_plane).unwrap().fields, Fields::Xyz);
    let section = m.segments[0].section;
    assert_eq!(section.gj, 2.6e10 * 4.0e-7);
    // The twist's polar inertia always; the bending part only when asked.
    assert_eq!(section.rho_ip, 3000.0 * 4.0e-7);
    assert_eq!((section.rho_iy, section.rho_iz), (0.0, 0.0));
    let rotary = edit(
        &text,
        "element = \"cubic-axial\"",
        "element = \"cubic-axial\"\nrotary_inertia = true",
    );
    let section = model(&rotary).unwrap().segments[0].section;
    assert_eq!(
        (section.rho_iy, section.rho_iz),
        (3000.0 * 2.0e-7, 3000.0 * 2.0e-7)
    );
    // Planar fields model no rotary inertia: asking for it is an error.
    let planar = edit(
        KANE,
        "element = \"cubic-axial\"",
        "element = \"cubic-axial\"\nrotary_inertia = true",
    );
    assert_contains(
        &error(&planar),
        &["`model.rotary_inertia`", "false with planar fields"],
    );
    // The rotation order of the spatial small-strain measures: 2 or 3.
    let p2 = edit(
        &text,
        "reduce_planar = false",
        "reduce_planar = false\nrotation_order = 2",
    );
    let m2 = model(&p2).unwrap();
    assert_eq!((m2.rotation_order, m2.measures_order()), (Some(2), 2));
    assert_eq!(m2.variant().unwrap().name, "XyzCubicAxialSmallStrainP2O4");
    assert_eq!(m.measures_order(), 3);
    let p4 = edit(
        &text,
        "reduce_planar = false",
        "reduce_planar = false\nrotation_order = 4",
    );
    assert_contains(&error(&p4), &["`model.rotation_order` = 4", "one of 2, 3"]);
    // At the whole energy the measures are exact in rotation (`"exact"`
    // says so; the series stop at order 4); "exact" is not a truncation
    // order.
    let whole = text.replacen("order = 4 ", "order = 6 ", 1);
    let m6 = model(&whole).unwrap();
    assert_eq!(m6.measures_order(), flexbeam_generated::EXACT_ROTATION);
    assert_eq!(
        m6.variant().unwrap().name,
        "XyzCubicAxialSmallStrainExactO6"
    );
    let rotation = |text: &str, value: &str| {
        edit(
            text,
            "reduce_planar = false",
            &format!("reduce_planar = false\nrotation_order = {value}"),
        )
    };
    let named = model(&rotation(&whole, "\"exact\"")).unwrap();
    assert_eq!(
        named.variant().unwrap().name,
        "XyzCubicAxialSmallStrainExactO6"
    );
    // The series stop at order 4: the whole energy is exact in rotation.
    assert_contains(
        &error(&rotation(&whole, "3")),
        &[
            "`model.rotation_order` = 3",
            "one of \"exact\" for",
            "at model order 6",
        ],
    );
    let series = model(&rotation(&text, "3")).unwrap();
    assert_eq!(series.variant().unwrap().name, "XyzCubicAxialSmallStrainO4");
    assert_contains(
        &error(&rotation(&text, "\"exact\"")),
        &[
            "`model.rotation_order` = \"exact\"",
            "one of 2, 3",
            "at model order 4",
            "whole energy only",
        ],
    );
    assert_contains(
        &error(&rotation(&whole, "0")),
        &["`model.rotation_order` = 0", "one of \"exact\" for"],
    );
    assert_contains(
        &error(&rotation(&whole, "\"whole\"")),
        &["`model.rotation_order` = \"whole\"", "one of \"exact\" for"],
    );
    let planar_p = edit(
        KANE,
        "element = \"cubic-axial\"",
        "element = \"cubic-axial\"\nrotation_order = 2",
    );
    assert_contains(
        &error(&planar_p),
        &["`model.rotation_order`", "only the spatial small-strain"],
    );
    // Moments and follower loads need the section rotation of cubic-axial.
    let moment = format!("{text}\n[[load]]\nat = \"tip\"\nmoment = [0.0, 1.0, 0.0]\n");
    let plain = moment.replace("element = \"cubic-axial\"", "element = \"plain\"");
    assert_contains(&error(&plain), &["`load[0].moment`", "cubic-axial"]);
    // A moment about the plane's normal and a follower force in it keep the
    // planar kernels; a moment about another axis does not.
    let reducible = edit(&text, "reduce_planar = false", "reduce_planar = true");
    let in_plane = format!(
        "{reducible}\n[[load]]\nat = \"tip\"\nmoment = [0.0, 0.0, 2.0]\n[[load]]\nat = \"tip\"\nforce = [1.0, 2.0, 0.0]\nfollower = true\n"
    );
    assert_eq!(model(&in_plane).unwrap().fields, Fields::Xy);
    let torque = format!("{reducible}\n[[load]]\nat = \"tip\"\nmoment = [1.0, 0.0, 0.0]\n");
    assert_eq!(model(&torque).unwrap().fields, Fields::Xyz);
    assert_contains(
        &error(&edit(KANE, "fields = \"xy\"", "fields = \"XY\"")),
        &["did you mean \"xy\"?"],
    );
}

#[test]
fn overrides_change_values() {
    let m = with_overrides(
        KANE,
        &[
            ("solver.dt", "5e-4"),
            ("segment.0.elements", "16"),
            ("model.order", "2"),
            ("motion.omega_z.final", "4.0"),
            ("solver.integrator", "rk45"),
            ("solver.adaptive", "true"),
            ("model.element", "\"plain\""),
            ("motion.gravity", "[0, 0, -9.81]"),
            ("damping.mass", "0.5"),
        ],
    )
    .unwrap();
    assert_eq!(m.solver.dt, 5e-4);
    assert_eq!(m.segments[0].elements, 16);
    assert_eq!(m.order, 2);
    assert_eq!(m.motion.omega[2].as_ref().unwrap().sample(100.0).value, 4.0);
    assert_eq!(m.solver.integrator, IntegratorKind::RungeKutta45);
    assert_eq!(m.element, ElementKind::Plain);
    assert_eq!(m.motion.gravity, [0.0, 0.0, -9.81]);
    assert_eq!(m.damping.mass, 0.5);
    // Bracket paths, missing tables created, a whole profile replaced.
    let m = with_overrides(
        MINIMAL,
        &[
            ("segment[0].elements", "8"),
            ("tip.mass", "1.25"),
            ("motion.omega_y", "{ kind = \"constant\", value = 2.0 }"),
            ("title", "from the command line"),
        ],
    )
    .unwrap();
    assert_eq!(m.segments[0].elements, 8);
    assert_eq!(m.tip_mass, 1.25);
    assert_eq!(m.motion.omega[1].as_ref().unwrap().sample(0.0).value, 2.0);
    assert_eq!(m.title, "from the command line");
    let table = apply_overrides(KANE, &[("solver.dt", "5e-4")]).unwrap();
    assert_eq!(table["solver"]["dt"].as_float(), Some(5e-4));
    assert_eq!(table["segment"][0]["elements"].as_integer(), Some(10));
}

#[test]
fn overridden_values_are_reported_as_the_override() {
    let message = with_overrides(KANE, &[("solver.rho_inf", "2")])
        .unwrap_err()
        .to_string();
    assert_eq!(
        message,
        "--set solver.rho_inf=2: `solver.rho_inf` = 2 is not allowed; it must be a number in [0, 1]"
    );
    let message = with_overrides(KANE, &[("solver.dt", "fast")])
        .unwrap_err()
        .to_string();
    assert_contains(
        &message,
        &[
            "--set solver.dt=fast: `solver.dt` = fast",
            "a number > 0 (s)",
        ],
    );
    let message = with_overrides(
        KANE,
        &[(
            "segment.0.length",
            "{ kind = \"spin-up\", final = 1, duration = -1 }",
        )],
    )
    .unwrap_err()
    .to_string();
    assert_contains(
        &message,
        &["--set segment.0.length=", "`duration` = -1 is not allowed"],
    );
}

#[test]
fn bad_override_path_is_an_error_naming_it() {
    let cases: [(&str, &str, &[&str]); 7] = [
        (
            "segment.5.elements",
            "16",
            &[
                "--set segment.5.elements=16",
                "`segment` has 1 entry (its only entry is 0); there is no `segment[5]`",
            ],
        ),
        (
            "solver.dt.first",
            "1",
            &[
                "--set solver.dt.first=1",
                "`solver.dt` is a float, not a table",
            ],
        ),
        (
            "solver.dtt",
            "5e-4",
            &["--set solver.dtt=5e-4: unknown key `solver.dtt` (did you mean `solver.dt`?)"],
        ),
        (
            "segment.first.elements",
            "16",
            &["`segment` is an array; `first` must be an entry number"],
        ),
        ("solver..dt", "1", &["`solver..dt` is not a key path"]),
        ("stages.0.length", "1", &["`stages` is not in the scene"]),
        (
            "motion.omega_q.final",
            "1",
            &["--set motion.omega_q.final=1: unknown key `motion.omega_q` (did you mean"],
        ),
    ];
    for (key, value, expected) in cases {
        let message = with_overrides(KANE, &[(key, value)])
            .unwrap_err()
            .to_string();
        assert_contains(&message, expected);
    }
    assert_eq!(
        split_override("solver.dt = 5e-4").unwrap(),
        ("solver.dt", "5e-4")
    );
    assert_contains(
        &split_override("solver.dt").unwrap_err().to_string(),
        &["--set solver.dt: expected `key=value`"],
    );
}

#[test]
fn syntax_error_has_line_and_column() {
    let text = edit(KANE, "fields = \"xy\"", "fields = xy");
    let message = error(&text);
    assert_contains(
        &message,
        &[&format!(
            "<scene>:{}:10: not valid TOML",
            line_of(&text, "fields")
        )],
    );
}

#[test]
fn table_profile_is_read_relative_to_the_scene_file() {
    let dir = std::env::temp_dir().join(format!("flexbeam-scene-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("tables")).unwrap();
    std::fs::write(dir.join("tables/length.csv"), "t,l\n0,1.0\n2,1.5\n4,2.0\n").unwrap();
    let scene = edit(
        KANE,
        "length = 10.0",
        "length = { kind = \"table\", file = \"tables/length.csv\" }",
    );
    let path = dir.join("telescope.toml");
    std::fs::write(&path, &scene).unwrap();
    let m = load(&path, &[]).unwrap();
    assert!(!m.segments[0].fixed_length());
    assert!((m.segments[0].length.sample(2.0).value - 1.5).abs() < 1e-14);
    // The file's name is the source of locations.
    let message = load(&path, &[("segment.0.elements", "0")])
        .unwrap_err()
        .to_string();
    assert_contains(
        &message,
        &["--set segment.0.elements=0", "`segment[0].elements` = 0"],
    );
    std::fs::write(&path, edit(&scene, "elements = 10", "elements = -1")).unwrap();
    let message = load(&path, &[]).unwrap_err().to_string();
    assert_contains(
        &message,
        &[&format!(
            "{}:{}:12",
            path.display(),
            line_of(&scene, "elements")
        )],
    );
    // The title defaults to the file's stem.
    std::fs::write(&path, scene.replacen("title = ", "# title = ", 1)).unwrap();
    assert_eq!(load(&path, &[]).unwrap().title, "telescope");
    std::fs::remove_dir_all(&dir).unwrap();
    let missing = load(&dir.join("absent.toml"), &[]).unwrap_err();
    assert!(matches!(missing, SceneError::Read { .. }), "{missing}");
}

#[test]
fn every_schema_key_is_documented() {
    let docs = include_str!("../../../docs/scenes.md");
    for (key, _) in SCHEMA {
        assert!(
            docs.contains(&format!("`{key}`")) || docs.contains(&format!("`[{key}]`")),
            "docs/scenes.md does not document `{key}`"
        );
    }
    for kind in Profile::KINDS {
        assert!(docs.contains(&format!("`{kind}`")), "profile kind {kind}");
        assert!(
            Profile::deserialize(toml::Value::Table(
                [("kind".to_owned(), toml::Value::String((*kind).to_owned()))]
                    .into_iter()
                    .collect()
            ))
            .map_or_else(|e| !e.message().contains("unknown variant"), |_| true),
            "{kind} is a kind of Profile"
        );
    }
    for (parameter, _) in PROFILE_PARAMETERS {
        assert!(
            docs.contains(&format!("`{parameter}`")),
            "profile parameter {parameter}"
        );
    }
}

#[test]
fn closest_key_suggestions() {
    assert_eq!(closest("dtt", ["dt", "dt_min", "t_end"]), Some("dt"));
    assert_eq!(closest("IZ", ["Iy", "Iz"]), Some("Iz"));
    assert_eq!(closest("frobnicate", ["dt", "t_end"]), None);
    assert_eq!(edit_distance("kitten", "sitting"), 3);
    // A swap of two adjacent letters is one edit, so a short name still
    // gets its suggestion.
    assert_eq!(edit_distance("tabel", "table"), 1);
    assert_eq!(edit_distance("ab", "ba"), 1);
    assert_eq!(edit_distance("", "abc"), 3);
    assert_eq!(
        closest("tabel", ["constant", "spin-up", "table"]),
        Some("table")
    );
}

/// The default column of `key`'s row in a table of docs/scenes.md.
fn documented_default<'d>(docs: &'d str, key: &str) -> &'d str {
    let row = docs
        .lines()
        .find(|line| line.starts_with(&format!("| `{key}` |")))
        .unwrap_or_else(|| panic!("docs/scenes.md has no row for `{key}`"));
    row.split('|').nth(3).expect("a default column").trim()
}

#[test]
fn names_and_defaults_are_those_of_the_model() {
    assert_eq!(
        allowed("solver.integrator"),
        Some(quoted_choices(IntegratorKind::NAMES).as_str())
    );
    assert_eq!(
        allowed("initial.state"),
        Some(quoted_choices(InitialState::NAMES).as_str())
    );
    assert_eq!(
        allowed("solver.jacobian"),
        Some(quoted_choices(JacobianPolicy::NAMES).as_str())
    );
    let docs = include_str!("../../../docs/scenes.md");
    let solver = SolverSpec::default();
    let expected = [
        (
            "model.kinematics",
            format!("`\"{}\"`", ModelSpec::DEFAULT_KINEMATICS),
        ),
        (
            "model.order",
            Kinematics::ALL
                .iter()
                .map(|k| format!("`{}` ({k})", k.whole_energy_order()))
                .collect::<Vec<_>>()
                .join(", "),
        ),
        ("solver.integrator", format!("`\"{}\"`", solver.integrator)),
        ("solver.rho_inf", format!("`{}`", solver.rho_inf)),
        ("solver.adaptive", format!("`{}`", solver.adaptive)),
        ("solver.tolerance", format!("`{:e}`", solver.tolerance)),
        (
            "solver.dt_min",
            format!("`solver.dt · {:e}`", SolverSpec::DT_MIN_PER_DT),
        ),
        ("solver.dt_max", "`solver.t_end`".to_owned()),
        (
            "solver.newton_tolerance",
            format!("`{:e}`", solver.newton_tolerance),
        ),
        (
            "solver.max_iterations",
            format!("`{}`", solver.max_iterations),
        ),
        ("solver.jacobian", format!("`\"{}\"`", solver.jacobian)),
        ("output.every", format!("`{}`", OutputSpec::default().every)),
        (
            "initial.state",
            format!("`\"{}\"`", InitialState::default()),
        ),
        (
            "damping.mass",
            format!("`{:?}`", DampingSpec::default().mass),
        ),
        (
            "damping.stiffness",
            format!("`{:?}`", DampingSpec::default().stiffness),
        ),
    ];
    for (key, default) in expected {
        let documented = documented_default(docs, key);
        assert!(
            documented.starts_with(&default),
            "docs/scenes.md gives `{key}` the default {documented}, the model {default}"
        );
    }
    // A scene's absent keys take exactly these defaults.
    let minimal = model(MINIMAL).unwrap();
    assert_eq!(minimal.solver, SolverSpec::new(0.002, 1.0));
    assert_eq!(minimal.output, OutputSpec::default());
    assert_eq!(minimal.damping, DampingSpec::default());
    assert_eq!(minimal.initial, InitialState::default());
}

#[test]
fn tip_loads_are_read_and_only_in_the_plane_of_the_fields() {
    let m = with_overrides(
        KANE,
        &[
            ("tip.force", "[1.0, -2.0, 0.0]"),
            ("tip.moment", "[0, 0, 3.5]"),
        ],
    )
    .unwrap();
    assert_eq!(m.tip_load.force, [1.0, -2.0, 0.0]);
    assert_eq!(m.tip_load.moment, [0.0, 0.0, 3.5]);
    assert!(model(KANE).unwrap().tip_load.is_zero());
    let reject = |overrides: &[(&str, &str)], parts: &[&str]| {
        let e = with_overrides(KANE, overrides)
            .expect_err("the load must be rejected")
            .to_string();
        assert_contains(&e, parts);
    };
    // The x-y fields carry no force along z and no moment about x or y.
    reject(
        &[("tip.force", "[0, 0, 5]")],
        &["`tip.force` = [0, 0, 5]", "no z component", "x-y fields"],
    );
    reject(
        &[("tip.moment", "[0, 1, 0]")],
        &["`tip.moment` = [0, 1, 0]", "only a z component"],
    );
    reject(
        &[("tip.force", "[1, 2]")],
        &["`tip.force` = [1, 2]", "an array of 3 finite numbers"],
    );
    reject(
        &[("tip.moment", "[0, 0, 1]"), ("model.element", "\"plain\"")],
        &["`tip.moment`", "cubic-axial"],
    );
    // The x-z fields: a force along z and a moment about y.
    let m = with_overrides(
        KANE,
        &[
            ("model.fields", "\"xz\""),
            ("segment.0.Iy", "2e-7"),
            ("tip.force", "[0, 0, 4]"),
            ("tip.moment", "[0, -1, 0]"),
        ],
    )
    .unwrap();
    assert_eq!(m.tip_load.force, [0.0, 0.0, 4.0]);
    assert_eq!(m.tip_load.moment, [0.0, -1.0, 0.0]);
}

/// The measure family and its orders: the default is small-strain at its
/// whole energy (6), second-order defaults to 4, and an order of the other
/// family is refused naming both keys.
#[test]
fn kinematics_selects_the_family_and_its_default_order() {
    let without_order = KANE.replace("order = 4 ", "# no order ");
    let m = model(&without_order).unwrap();
    assert_eq!((m.kinematics, m.order), (Kinematics::SmallStrain, 6));
    let second = without_order.replace(
        "kinematics = \"small-strain\"",
        "kinematics = \"second-order\"",
    );
    let m = model(&second).unwrap();
    assert_eq!((m.kinematics, m.order), (Kinematics::SecondOrder, 4));
    assert_eq!(m.variant().unwrap().name, "XyCubicAxialSecondOrderO4");
    let six = second.replace("# no order ", "order = 6 ");
    assert_contains(
        &model(&six).unwrap_err().to_string(),
        &[
            "`model.order` = 6 is not allowed",
            "with `model.kinematics` = \"second-order\" it must be 2, 3 or 4",
        ],
    );
    let typo = KANE.replace("\"small-strain\"", "\"small-strains\"");
    assert_contains(
        &model(&typo).unwrap_err().to_string(),
        &[
            "`model.kinematics` = \"small-strains\" is not allowed",
            "(did you mean \"small-strain\"?)",
        ],
    );
    assert_eq!(
        allowed("model.kinematics"),
        Some(
            Kinematics::ALL
                .iter()
                .map(|k| format!("\"{k}\""))
                .collect::<Vec<_>>()
                .join(" or ")
                .as_str()
        )
    );
}

/// `motion.rotation`: the sequence and three angle profiles; refused
/// together with rates, with a sequence that is not one, or with another
/// number of angles, each error naming the key.
#[test]
fn rotation_reads_a_sequence_and_three_angle_profiles() {
    let spin = "[motion.omega_z]         # joint angular velocity about its z axis\nkind = \"spin-up\"\nfinal = 6.0\nduration = 15.0\n";
    assert!(KANE.contains(spin));
    let rotation = "[motion.rotation]\nsequence = \"zyx\"\nangles = [{ kind = \"smooth-step\", from = 0.0, to = 1.5, start = 0.0, duration = 10.0 }, 0.2, 0.0]\n";
    let m = model(&KANE.replace(spin, rotation)).unwrap();
    let r = m.motion.rotation.as_ref().expect("rotation");
    assert_eq!(r.sequence, [2, 1, 0]);
    assert_eq!(r.angles[0].sample(10.0).value, 1.5);
    assert_eq!(r.angles[1].sample(3.0).value, 0.2);
    assert!(m.motion.omega.iter().all(Option::is_none));
    let both = KANE.replace(spin, &format!("{spin}{rotation}"));
    assert_contains(
        &error(&both),
        &[
            "`motion.rotation`",
            "the orientation or the rates, not both",
            "motion.omega_z",
        ],
    );
    assert_contains(
        &error(&KANE.replace(spin, &rotation.replace("\"zyx\"", "\"zzx\""))),
        &[
            "`motion.rotation.sequence` = \"zzx\" is not allowed",
            "adjacent ones different",
        ],
    );
    assert_contains(
        &error(&KANE.replace(spin, &rotation.replace(", 0.2, 0.0]", ", 0.2]"))),
        &["`motion.rotation.angles`", "an array of 3 angles"],
    );
    assert_contains(
        &error(&KANE.replace(
            spin,
            &rotation.replace("0.2, 0.0]", "0.2, { kind = \"sine\" }]"),
        )),
        &["motion.rotation.angles[2]"],
    );
    assert_contains(
        &error(&KANE.replace(spin, "[motion.rotation]\nangles = [0.0, 0.0, 0.0]\n")),
        &["sequence"],
    );
}

/// `[[load]]`: place, components, follower flag and scale; each error names
/// the entry's key.
#[test]
fn loads_are_read_with_their_place_components_and_scale() {
    let with = |entries: &str| format!("{KANE}{entries}");
    let m = model(&with(
        "[[load]]\nat = \"tip\"\nforce = [0.0, 5.0, 0.0]\n[[load]]\nat = 4.5\nmoment = [0.0, 0.0, 2.0]\nfollower = true\nscale = { kind = \"smooth-step\", from = 0.0, to = 1.0, start = 0.0, duration = 2.0 }\n",
    ))
    .unwrap();
    assert_eq!(m.loads.len(), 2);
    assert_eq!(m.loads[0].at, LoadPlace::Tip);
    assert_eq!(m.loads[0].force, [0.0, 5.0, 0.0]);
    assert!(!m.loads[0].follower && m.loads[0].is_constant());
    assert_eq!(m.loads[1].at, LoadPlace::At(4.5));
    assert!(m.loads[1].follower && !m.loads[1].is_constant());
    assert_eq!(m.loads[1].factor(2.0), 1.0);
    assert_contains(
        &error(&with("[[load]]\nat = 12.0\nforce = [0.0, 1.0, 0.0]\n")),
        &["`load[0].at` = 12.0 is not allowed", "(0, 10] m"],
    );
    assert_contains(
        &error(&with("[[load]]\nat = \"tip\"\nforce = [0.0, 0.0, 1.0]\n")),
        &["`load[0].force`", "no z component"],
    );
    assert_contains(
        &error(&with("[[load]]\nforce = [0.0, 1.0, 0.0]\n")),
        &["load[0]", "at"],
    );
    assert_contains(
        &error(&with("[[load]]\nat = \"tip\"\nfollowr = true\n")),
        &["followr"],
    );
    let plain = with("[[load]]\nat = \"tip\"\nforce = [0.0, 1.0, 0.0]\nfollower = true\n")
        .replace("element = \"cubic-axial\"", "element = \"plain\"");
    assert_contains(&error(&plain), &["`load[0].follower`", "cubic-axial"]);
}

/// `tip.rotary_inertia`: three moments ≥ 0, cubic-axial only.
#[test]
fn tip_rotary_inertia_takes_three_moments_with_the_cubic_axial_element() {
    let with = |value: &str| {
        edit(
            KANE,
            "mass = 0.0\n[initial]",
            &format!("mass = 0.0\nrotary_inertia = {value}\n[initial]"),
        )
    };
    let m = model(&with("[0.0, 0.0, 2.5]")).unwrap();
    assert_eq!(m.tip_rotary_inertia, [0.0, 0.0, 2.5]);
    assert_contains(
        &error(&with("[0.0, -1.0, 2.5]")),
        &["`tip.rotary_inertia`", "3 numbers ≥ 0"],
    );
    assert_contains(
        &error(&with("[1.0, 2.0]")),
        &["`tip.rotary_inertia`", "kg m²"],
    );
    let plain = edit(
        &with("[0.0, 0.0, 2.5]"),
        "element = \"cubic-axial\"",
        "element = \"plain\"",
    );
    assert_contains(&error(&plain), &["`tip.rotary_inertia`", "cubic-axial"]);
}

/// `model.couplings`: groups switched off where the fields have them and
/// the model order generates them apart; each refusal names the key.
#[test]
fn coupling_groups_are_switched_off_by_name() {
    let spatial = edit(KANE, "fields = \"xy\"", "fields = \"xyz\"");
    let spatial = edit(
        &spatial,
        "Iz = 2.0e-7",
        "Iz = 2.0e-7\nG = 2.6e10\nIy = 2.0e-7\nJ = 4.0e-7",
    );
    let with = |text: &str, couplings: &str| {
        edit(
            text,
            "element = \"cubic-axial\"",
            &format!("element = \"cubic-axial\"\ncouplings = {couplings}"),
        )
    };
    let m = model(&with(
        &spatial,
        "{ bending_torsion = false, axial_bending = true }",
    ))
    .unwrap();
    assert_eq!(m.couplings, ALL_COUPLINGS & !BENDING_TORSION);
    assert_eq!(model(&spatial).unwrap().couplings, ALL_COUPLINGS);
    // The planar fields have no bending-torsion terms.
    assert_contains(
        &error(&with(KANE, "{ bending_torsion = false }")),
        &[
            "`model.couplings.bending_torsion`",
            "no bending-torsion terms",
        ],
    );
    // The whole energy is kept whole.
    let order6 = edit(
        &with(KANE, "{ axial_bending = false }"),
        "order = 4",
        "order = 6",
    );
    assert_contains(
        &error(&order6),
        &["`model.couplings.axial_bending`", "model order 3 or 4"],
    );
    assert_contains(&error(&with(KANE, "{ axial = false }")), &["axial"]);
}

/// `[hub]`: the axis, inertia, damping, initial state, torque and PD law;
/// the hub's axis is not also prescribed, the integrator is implicit and
/// the loads are dead; each refusal names the key.
#[test]
fn hub_is_read_with_its_torque_and_control() {
    let base = edit(
        KANE,
        "[motion.omega_z]         # joint angular velocity about its z axis\nkind = \"spin-up\"\nfinal = 6.0\nduration = 15.0\n",
        "",
    );
    let with = |hub: &str| edit(&base, "[initial]", &format!("{hub}\n[initial]"));
    let m = model(&with(
        "[hub]\naxis = \"z\"\ninertia = 2.5\ndamping = 0.1\nangle = 0.2\nrate = -1.0\ntorque = 3.0\ncontrol = { kind = \"pd\", kp = 40.0, kd = 8.0, angle = 1.5 }",
    ))
    .unwrap();
    let hub = m.hub.expect("a hub");
    assert_eq!(
        (hub.axis, hub.inertia, hub.damping, hub.angle, hub.rate),
        (2, 2.5, 0.1, 0.2, -1.0)
    );
    // τ = 3 + 40 (1.5 − θ) + 8 (0 − θ̇).
    assert_eq!(hub.torque(0.0, 0.5, 1.0), 3.0 + 40.0 - 8.0);
    assert_eq!(hub.torque_parts(0.0), (3.0 + 60.0, 40.0, 8.0));
    assert!(model(&base).unwrap().hub.is_none());
    assert_contains(
        &error(&with("[hub]\ninertia = 1.0")),
        &["hub is missing `axis`", "\"x\", \"y\" or \"z\""],
    );
    assert_contains(
        &error(&with("[hub]\naxis = \"zz\"\ninertia = 1.0")),
        &["`hub.axis`", "did you mean \"z\""],
    );
    assert_contains(
        &error(&with("[hub]\naxis = \"z\"")),
        &["hub is missing `inertia`", "kg m²"],
    );
    assert_contains(
        &error(&with("[hub]\naxis = \"z\"\ninertia = -1.0")),
        &["`hub.inertia`", "≥ 0"],
    );
    assert_contains(
        &error(&with(
            "[hub]\naxis = \"z\"\ninertia = 1.0\ncontrol = { kind = \"pid\", angle = 1.0 }",
        )),
        &["`hub.control.kind`", "\"pd\""],
    );
    assert_contains(
        &error(&with(
            "[hub]\naxis = \"z\"\ninertia = 1.0\ncontrol = { kind = \"pd\", kp = 1.0 }",
        )),
        &["hub.control is missing `angle`"],
    );
    // The hub's axis is its unknown: the motion must not prescribe it.
    assert_contains(
        &error(&edit(
            KANE,
            "[initial]",
            "[hub]\naxis = \"z\"\ninertia = 1.0\n[initial]",
        )),
        &["`motion.omega_z`", "hub's unknown"],
    );
    let rk = edit(
        &with("[hub]\naxis = \"z\"\ninertia = 1.0"),
        "integrator = \"generalized-alpha\"",
        "integrator = \"rk45\"",
    );
    let rk = edit(&rk, "adaptive = false\n", "");
    assert_contains(&error(&rk), &["`solver.integrator`", "generalized-alpha"]);
    let follower = edit(
        &with("[hub]\naxis = \"z\"\ninertia = 1.0"),
        "[initial]",
        "[[load]]\nat = \"tip\"\nforce = [-1.0, 0.0, 0.0]\nfollower = true\n[initial]",
    );
    assert_contains(&error(&follower), &["`load[0].follower`", "dead"]);
}

/// `radau5` is a name of `solver.integrator`, adapts when asked, works with
/// a hub, and takes its own Newton tolerance by default
/// (`SolverSpec::RADAU_NEWTON_TOLERANCE`) while an explicit one holds.
#[test]
fn radau5_is_an_integrator_with_its_own_newton_default() {
    let m = with_overrides(MINIMAL, &[("solver.integrator", "radau5")]).unwrap();
    assert_eq!(m.solver.integrator, IntegratorKind::Radau5);
    assert!(!m.solver.adaptive);
    assert_eq!(
        m.solver.newton_tolerance,
        SolverSpec::RADAU_NEWTON_TOLERANCE
    );
    let m = with_overrides(
        MINIMAL,
        &[
            ("solver.integrator", "radau5"),
            ("solver.adaptive", "true"),
            ("solver.newton_tolerance", "1e-11"),
        ],
    )
    .unwrap();
    assert!(m.solver.adaptive);
    assert_eq!(m.solver.newton_tolerance, 1e-11);
    let m = with_overrides(MINIMAL, &[]).unwrap();
    assert_eq!(m.solver.newton_tolerance, 1e-10);
}

/// `energy-conserving` is a name of `solver.integrator` (a near miss gets
/// it suggested), steps with the fixed dt, and refuses `adaptive = true`
/// naming the key, the value and what is allowed.
#[test]
fn energy_conserving_is_a_fixed_step_integrator() {
    let m = with_overrides(MINIMAL, &[("solver.integrator", "energy-conserving")]).unwrap();
    assert_eq!(m.solver.integrator, IntegratorKind::EnergyConserving);
    assert!(!m.solver.adaptive);
    assert_eq!(m.solver.newton_tolerance, 1e-10);
    let refused = with_overrides(
        MINIMAL,
        &[
            ("solver.integrator", "energy-conserving"),
            ("solver.adaptive", "true"),
        ],
    )
    .unwrap_err()
    .to_string();
    assert_contains(
        &refused,
        &[
            "`solver.adaptive`",
            "true",
            "false or absent",
            "fixed solver.dt",
        ],
    );
    let typo = with_overrides(MINIMAL, &[("solver.integrator", "energy-conserve")])
        .unwrap_err()
        .to_string();
    assert_contains(
        &typo,
        &[
            "`solver.integrator`",
            "(did you mean \"energy-conserving\"?)",
        ],
    );
}

/// `rodas4` is a name of `solver.integrator` that steps fixed by default
/// and adapts when asked.
#[test]
fn rodas4_is_an_integrator_that_adapts_when_asked() {
    let m = with_overrides(MINIMAL, &[("solver.integrator", "rodas4")]).unwrap();
    assert_eq!(m.solver.integrator, IntegratorKind::Rodas4);
    assert!(!m.solver.adaptive);
    let m = with_overrides(
        MINIMAL,
        &[("solver.integrator", "rodas4"), ("solver.adaptive", "true")],
    )
    .unwrap();
    assert!(m.solver.adaptive);
}
