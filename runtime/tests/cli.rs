//! The `flexbeam` program end to end: run, check, compare, static, element, on
//! shipped scenes and on bad input.

mod common;

use std::process::{Command, Output, Stdio};

use common::{flexbeam, flexbeam_out, read_summary, stderr, stdout};
use flexbeam_tests::support::{temp_dir, workspace_root};

#[test]
fn run_writes_the_time_series_summary_and_plots() {
    let out = temp_dir("cli-run");
    let status = flexbeam()
        .args([
            "run",
            "scenes/kane-spin-up.toml",
            "--quiet",
            "--set",
            "solver.t_end=2.0",
            "--out",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().starts_with(
        "t,tip_u,tip_v,tip_w,root_axial_force,root_bending_moment,kinetic_energy,strain_energy"
    ));
    assert_eq!(lines.count(), 201, "rows at t = 0, 0.01, …, 2");
    let summary = read_summary(&out);
    assert_eq!(summary["outcome"]["status"], "completed");
    assert_eq!(summary["variant"], "xy cubic-axial small-strain order 6");
    // Radau IIA at the scene's fixed h = 0.1 s: 20 steps to t = 2 s.
    assert_eq!(summary["steps"].as_u64(), Some(20));
    assert!(summary["wall_time_s"].as_f64().unwrap() > 0.0);
    for f in ["tip.png", "tip.svg"] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 1000, "{f}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_failing_simulation_keeps_its_rows_and_says_when_and_why() {
    let out = temp_dir("cli-fail");
    let output = flexbeam_out(
        &["run", "scenes/kane-spin-up.toml", "--set", "model.order=3"],
        &out,
    );
    assert_eq!(
        output.status.code(),
        Some(3),
        "a failed simulation exits with 3"
    );
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(text.contains("FAILED at t = "), "{text}");
    let summary = read_summary(&out);
    assert_eq!(summary["outcome"]["status"], "failed");
    let time = summary["outcome"]["time"].as_f64().unwrap();
    assert!(time > 1.0 && time < 2.5);
    assert!(
        summary["outcome"]["reason"]
            .as_str()
            .unwrap()
            .contains("Newton")
    );
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let last: f64 = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (time - last).abs() < 0.011,
        "rows up to the failure: last {last}, failed {time}"
    );
    assert!(out.join("tip.png").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn bad_scenes_are_refused_with_the_key_the_value_and_the_line() {
    let dir = temp_dir("cli-bad");
    let scene = dir.join("bad.toml");
    std::fs::write(
        &scene,
        "[model]\nfields = \"xy\"\n[[segment]]\nlength = 10.0\nelements = 4\nE = 7e10\nrho = 3000.0\nA = 4e-4\nIz = 2e-7\n[solver]\ndt = 1e-3\nt_end = 1.0\nrho_inf = 1.5\n",
    )
    .unwrap();
    let output = flexbeam().args(["check"]).arg(&scene).output().unwrap();
    assert_eq!(
        output.status.code(),
        Some(1),
        "an invalid scene exits with 1"
    );
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(
        err.contains("solver.rho_inf") && err.contains("1.5") && err.contains(":13:"),
        "{err}"
    );
    // The error is rendered once, on one line of its own.
    assert!(
        err.starts_with("error: ") && err.matches("error").count() == 1 && err.lines().count() == 1,
        "{err}"
    );
    let output = flexbeam()
        .args(["run"])
        .arg(&scene)
        .args(["--set", "solver.rho_inf=0.5", "--set", "solver.dtt=1"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success() && err.contains("dtt"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn check_says_what_a_run_skips() {
    let output = flexbeam()
        .args([
            "check",
            "scenes/kane-spin-up.toml",
            "--set",
            "model.order=2",
        ])
        .output()
        .unwrap();
    assert!(output.status.success());
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        text.contains("skipped (fixed length)") && text.contains("linear model"),
        "{text}"
    );
    // The loads and how the joint's orientation is given.
    let output = flexbeam()
        .args(["check", "scenes/beck-column.toml"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        text.contains("follower at the tip") && text.contains("dead at the tip, scaled in time"),
        "{text}"
    );
    assert!(text.contains("rates about the joint axes"), "{text}");
}

#[test]
fn element_prints_the_matrices_as_json() {
    let dir = temp_dir("cli-element");
    let input = dir.join("case.json");
    std::fs::write(
        &input,
        r#"{"l": 2.0, "E": 7e10, "rho": 2700, "A": 4e-4, "Iz": 2e-7, "omega": [0, 0, 1.5]}"#,
    )
    .unwrap();
    let output = flexbeam()
        .args([
            "element",
            "--fields",
            "xy",
            "--order",
            "3",
            "--element",
            "plain",
            "--input",
        ])
        .arg(&input)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(v["dofs"].as_array().unwrap().len(), 6);
    // Bar mass ρAl/6·[2 1; 1 2] (consistent mass of a linear bar element).
    let m00 = v["mass"][0][0].as_f64().unwrap();
    assert!((m00 - 2700.0 * 4e-4 * 2.0 / 3.0).abs() < 1e-12);
    std::fs::write(&input, r#"{"l": 2.0, "E": 7e10, "rho": 2700, "A": 4e-4}"#).unwrap();
    let output = flexbeam()
        .args(["element", "--fields", "xy", "--order", "3", "--input"])
        .arg(&input)
        .output()
        .unwrap();
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("missing key `Iz`"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn modes_and_campbell_write_their_tables_and_diagram() {
    let out = temp_dir("cli-modes");
    let output = flexbeam_out(
        &[
            "modes",
            "scenes/kane-spin-up.toml",
            "--omega",
            "0",
            "--count",
            "3",
            "--state-space",
        ],
        &out,
    );
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let modes: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("modes.json")).unwrap()).unwrap();
    assert_eq!(modes["omega"], 0.0);
    let first = &modes["modes"][0];
    assert_eq!(first["index"], 1);
    assert_eq!(first["kind"], "in-plane");
    // (β₁L)² = 3.51602 (Euler-Bernoulli cantilever).
    assert!((first["nondimensional"].as_f64().unwrap() - 3.51602).abs() < 1e-3);
    let hz = first["hz"].as_f64().unwrap();
    assert!((hz * std::f64::consts::TAU - first["omega"].as_f64().unwrap()).abs() < 1e-12);
    assert!(
        std::fs::read_to_string(out.join("modes.csv"))
            .unwrap()
            .starts_with("index,omega,hz,nondimensional,kind")
    );
    let ss: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("statespace.json")).unwrap())
            .unwrap();
    assert_eq!(ss["inputs"][0], "omega_dot_z");
    let states = ss["states"].as_array().unwrap();
    assert_eq!(ss["A"].as_array().unwrap().len(), states.len());
    assert_eq!(states[0], "u_x[0]");
    assert!(states.last().unwrap().as_str().unwrap().ends_with("]_dot"));
    assert_eq!(ss["zeros"].as_array().unwrap().len(), 0, "no hub, no zeros");
    let output = flexbeam_out(
        &[
            "campbell",
            "scenes/kane-spin-up.toml",
            "--omega",
            "3:4.5:15",
            "--count",
            "2",
            "--set",
            "model.order=2",
        ],
        &out,
    );
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = String::from_utf8_lossy(&output.stdout);
    // The linear model buckles at Ω = ω₁ = 3.798 rad/s.
    assert!(text.contains("reaches zero at a spin of 3.79"), "{text}");
    for f in [
        "campbell.csv",
        "campbell.json",
        "campbell.png",
        "campbell.svg",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let bad = flexbeam()
        .args(["campbell", "scenes/kane-spin-up.toml", "--omega", "0:4"])
        .output()
        .unwrap();
    assert!(
        !bad.status.success() && String::from_utf8_lossy(&bad.stderr).contains("FROM:TO:STEPS")
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn element_takes_the_measure_family_and_its_default_order() {
    let dir = temp_dir("cli-element-kinematics");
    let input = dir.join("case.json");
    std::fs::write(
        &input,
        r#"{"l": 2.0, "E": 7e10, "rho": 2700, "A": 4e-4, "Iz": 2e-7}"#,
    )
    .unwrap();
    let variant = |args: &[&str]| {
        let output = flexbeam()
            .args(["element", "--fields", "xy"])
            .args(args)
            .arg("--input")
            .arg(&input)
            .output()
            .unwrap();
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
        v["variant"].as_str().unwrap().to_owned()
    };
    assert_eq!(variant(&[]), "xy cubic-axial small-strain order 6");
    assert_eq!(
        variant(&["--kinematics", "second-order"]),
        "xy cubic-axial second-order order 4"
    );
    assert_eq!(
        variant(&[
            "--kinematics",
            "second-order",
            "--order",
            "3",
            "--element",
            "plain"
        ]),
        "xy plain second-order order 3"
    );
    let output = flexbeam()
        .args([
            "element",
            "--fields",
            "xy",
            "--kinematics",
            "second-order",
            "--order",
            "6",
        ])
        .arg("--input")
        .arg(&input)
        .output()
        .unwrap();
    assert!(!output.status.success());
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(
        err.contains(
            "--order 6: the second-order measures (--kinematics second-order) have no order 6; \
             their orders are 2, 3 or 4"
        ),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `flexbeam static` on the Kane beam (16 elements, EA L²/EI = 2e5) under
/// a dead tip force PL²/EI = 3: the default measures put the tip within
/// 1e-4 L of the inextensible elastica (Bisshopp & Drucker 1945:
/// u/L = −0.254420, v/L = 0.603253), along a load path of 5 increments.
#[test]
fn static_solves_the_load_path_and_writes_it() {
    let out = temp_dir("cli-static");
    let output = flexbeam_out(
        &[
            "static",
            "scenes/kane-spin-up.toml",
            "--set",
            "motion.omega_z=0",
            "--set",
            "tip.force=[0.0, 420.0, 0.0]",
            "--set",
            "segment.0.elements=16",
            "--load-steps",
            "5",
        ],
        &out,
    );
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(text.contains("converged"), "{text}");
    let csv = std::fs::read_to_string(out.join("static.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .starts_with("load_factor,tip_u,tip_v,tip_w")
    );
    assert_eq!(lines.count(), 5);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("static.json")).unwrap()).unwrap();
    assert_eq!(summary["outcome"]["status"], "converged");
    assert_eq!(summary["variant"], "xy cubic-axial small-strain order 6");
    let tip = &summary["equilibrium"]["tip"];
    let (u, v) = (
        tip[0].as_f64().unwrap() / 10.0,
        tip[1].as_f64().unwrap() / 10.0,
    );
    assert!(
        (u + 0.254420).abs() < 1e-4 && (v - 0.603253).abs() < 1e-4,
        "{u}, {v}"
    );
    // The deformed axis ends at the tip's place, 17 nodes.
    let axis = summary["axis"].as_array().unwrap();
    assert_eq!(axis.len(), 17);
    assert_eq!(axis[16], summary["tip_position"]);
    assert_eq!(axis[0], serde_json::json!([0.0, 0.0, 0.0]));
    for f in [
        "static.png",
        "static.svg",
        "static_axis.png",
        "static_axis.svg",
    ] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 1000, "{f}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// `flexbeam static` on a spatial scene: the pitched blade at rest under a
/// small tip force in both bending planes deflects as the Euler-Bernoulli
/// cantilever in each, `F L³/(3EI)` (to the small nonlinearity of the
/// load), and `static.json` names the twist.
#[cfg(feature = "spatial")]
#[test]
fn static_of_a_spatial_scene_writes_both_planes_and_the_twist() {
    let out = temp_dir("cli-static-spatial");
    let output = flexbeam_out(
        &[
            "static",
            "scenes/spinning-blade.toml",
            "--set",
            "motion.omega_y=0",
            "--set",
            "motion.omega_z=0",
            "--set",
            "tip.force=[0.0, 5.0, 0.2]",
        ],
        &out,
    );
    assert!(
        output.status.success(),
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("static.json")).unwrap()).unwrap();
    assert_eq!(summary["variant"], "xyz cubic-axial small-strain order 6");
    let tip = &summary["tip"];
    let (v, w) = (tip["v"].as_f64().unwrap(), tip["w"].as_f64().unwrap());
    // E = 70 GPa, I_z = 1.08e-7 m⁴, I_y = 1.08e-9 m⁴, L = 1 m.
    let (v0, w0) = (
        5.0 / (3.0 * 7.0e10 * 1.08e-7),
        0.2 / (3.0 * 7.0e10 * 1.08e-9),
    );
    assert!(
        (v / v0 - 1.0).abs() < 1e-3 && (w / w0 - 1.0).abs() < 1e-3,
        "{v}, {w}"
    );
    assert!(tip["phi"].is_f64(), "{tip}");
    assert!(
        std::fs::metadata(out.join("static_axis.png"))
            .unwrap()
            .len()
            > 1000
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// A spatial scene that stays in a plane: the spin-up with `fields =
/// "xyz"` (and I_y = 4 I_z, so that the two bending planes' modes are
/// apart). A run takes the x-y kernels and says so on the screen and in the
/// summary; its modes and its static equilibrium are those of every field
/// the scene names, not of the plane's kernels: at rest the first
/// out-of-plane cantilever mode is (β₁L)² √(E I_y/(ρA L⁴)) with (β₁L)² =
/// 3.51602, the first torsion mode of the clamped-free shaft
/// (π/2L) √(GJ/(ρ I_p)) with the polar moment I_p = I_y + I_z, and the
/// equilibrium has its w and twist (zero under an in-plane load).
#[cfg(feature = "spatial")]
#[test]
fn a_spatial_scene_in_a_plane_runs_planar_kernels_but_has_every_fields_modes() {
    let dir = temp_dir("cli-planar-spatial");
    let kane = std::fs::read_to_string(workspace_root().join("scenes/kane-spin-up.toml")).unwrap();
    let scene = kane.replace("fields = \"xy\"", "fields = \"xyz\"").replace(
        "Iz = 2.0e-7",
        "Iz = 2.0e-7\nIy = 8.0e-7\nG = 2.6e10\nJ = 4.0e-7",
    );
    let path = dir.join("spatial-kane.toml");
    std::fs::write(&path, scene).unwrap();
    let scene = path.to_str().unwrap();
    let out = dir.join("run");
    let run = flexbeam_out(&["run", scene, "--set", "solver.t_end=0.5"], &out);
    let text = stdout(&run);
    assert!(run.status.success(), "{text}{}", stderr(&run));
    assert!(
        text.contains("note: the xyz scene stays in the xy plane, so the xy kernels run")
            && text.contains("`model.reduce_planar = false`"),
        "{text}"
    );
    let summary = read_summary(&out);
    assert_eq!(summary["variant"], "xy cubic-axial small-strain order 6");
    assert!(
        summary["plan"]["planar_reduction"]
            .as_str()
            .is_some_and(|n| n.contains("xy kernels")),
        "{}",
        summary["plan"]
    );
    let out = dir.join("modes");
    let modes = flexbeam_out(&["modes", scene, "--count", "14"], &out);
    assert!(modes.status.success(), "{}", stderr(&modes));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("modes.json")).unwrap()).unwrap();
    let first = |kind: &str| {
        json["modes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["kind"] == kind)
            .map_or(f64::NAN, |m| m["omega"].as_f64().unwrap())
    };
    let bending = |i: f64| 3.51602 * (7.0e10 * i / (1.2 * 1e4)).sqrt();
    let torsion =
        std::f64::consts::PI / 20.0 * (2.6e10_f64 * 4.0e-7 / (3000.0 * (8.0e-7 + 2.0e-7))).sqrt();
    for (kind, exact, tolerance) in [
        ("in-plane", bending(2.0e-7), 1e-4),
        ("out-of-plane", bending(8.0e-7), 1e-4),
        // The twist's cubic interpolation on 12 elements.
        ("torsion", torsion, 1e-3),
    ] {
        let omega = first(kind);
        assert!(
            (omega / exact - 1.0).abs() < tolerance,
            "{kind}: {omega} rad/s, exact {exact}"
        );
    }
    let out = dir.join("static");
    let statics = flexbeam_out(
        &["static", scene, "--set", "tip.force=[0.0, -1.0, 0.0]"],
        &out,
    );
    assert!(statics.status.success(), "{}", stderr(&statics));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("static.json")).unwrap()).unwrap();
    assert_eq!(json["variant"], "xyz cubic-axial small-strain order 6");
    let tip = &json["tip"];
    // F L³/(3EI): 1 N on 10 m, EI = 1.4e4 N m², to the small nonlinearity.
    let v0 = -1000.0 / (3.0 * 1.4e4);
    assert!(
        (tip["v"].as_f64().unwrap() / v0 - 1.0).abs() < 1e-3,
        "{tip}"
    );
    assert_eq!(
        (tip["w"].as_f64(), tip["phi"].as_f64()),
        (Some(0.0), Some(0.0)),
        "{tip}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn compare_puts_measure_families_side_by_side_and_refuses_missing_orders() {
    let out = temp_dir("cli-compare");
    let output = flexbeam_out(
        &[
            "compare",
            "scenes/kane-spin-up.toml",
            "--kinematics",
            "small-strain,second-order",
            "--set",
            "solver.t_end=0.5",
        ],
        &out,
    );
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    for dir in ["small-strain-order-6", "second-order-order-4"] {
        assert!(out.join(dir).join("timeseries.csv").exists(), "{dir}");
    }
    assert!(std::fs::metadata(out.join("orders.png")).unwrap().len() > 1000);
    let refused = temp_dir("cli-compare-refused");
    let output = flexbeam_out(
        &[
            "compare",
            "scenes/kane-spin-up.toml",
            "--kinematics",
            "second-order",
            "--orders",
            "2,6",
        ],
        &refused,
    );
    assert!(!output.status.success());
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(
        err.contains("the second-order measures have no order 6; their orders are 2, 3, 4"),
        "{err}"
    );
    assert!(
        !refused.join("order-2").exists(),
        "nothing runs before the check"
    );
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&refused);
}

#[test]
fn modes_take_the_spin_axis() {
    let out = temp_dir("cli-modes-axis");
    let output = flexbeam_out(
        &[
            "modes",
            "scenes/kane-spin-up.toml",
            "--axis",
            "x",
            "--omega",
            "1",
            "--count",
            "2",
        ],
        &out,
    );
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(
        text.contains("modes at a spin of 1 rad/s about x"),
        "{text}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("modes.json")).unwrap()).unwrap();
    assert_eq!(json["axis"], "x");
    let bad = flexbeam()
        .args(["modes", "scenes/kane-spin-up.toml", "--axis", "w"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("possible values: x, y, z"));
    let _ = std::fs::remove_dir_all(&out);
}

/// `modes --state-space` on the shipped robot arm prints the transfer zeros
/// from the hub torque (the hub angle's on the imaginary axis, the tip
/// position's real pairs) and writes them with named states.
#[test]
fn modes_of_the_robot_arm_report_its_transfer_zeros() {
    let out = temp_dir("cli-robot-arm-zeros");
    let output = flexbeam_out(
        &[
            "modes",
            "scenes/robot-arm.toml",
            "--count",
            "3",
            "--state-space",
        ],
        &out,
    );
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let stdout = String::from_utf8_lossy(&output.stdout);
    let angle = stdout
        .lines()
        .find(|l| l.starts_with("transfer zeros from hub_torque to hub_angle"))
        .unwrap_or_else(|| panic!("{stdout}"));
    assert_eq!(angle.matches("i,").count() + 1, 3, "{angle}");
    let tip = stdout
        .lines()
        .find(|l| l.starts_with("transfer zeros from hub_torque to tip_position"))
        .unwrap_or_else(|| panic!("{stdout}"));
    let (_, values) = tip.split_once(": ").unwrap();
    assert!(values.starts_with('±') && !values.contains('i'), "{tip}");
    let ss: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("statespace.json")).unwrap())
            .unwrap();
    assert_eq!(ss["inputs"][1], "hub_torque");
    assert_eq!(ss["outputs"][5], "tip_position");
    let states = ss["states"].as_array().unwrap();
    assert_eq!(states[states.len() / 2 - 1], "hub_angle");
    assert_eq!(ss["zeros"][1]["output"], "tip_position");
}

/// No internal type names in a message: the variants' and the enums' Rust
/// names.
#[cfg(feature = "spatial")]
fn assert_no_type_names(message: &str) {
    for name in [
        "CubicAxial",
        "SmallStrain",
        "SecondOrder",
        "XyCubic",
        "XyPlain",
        "Xyz",
        "Some(",
        "None",
        "usize",
        "u8",
        "f64",
    ] {
        assert!(!message.contains(name), "`{name}` in: {message}");
    }
}

#[test]
fn check_prints_json_only_when_asked_and_text_otherwise() {
    let output = flexbeam()
        .args(["check", "scenes/kane-spin-up.toml", "--json"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    // The whole of stdout is one JSON object.
    let json: serde_json::Value = serde_json::from_slice(&output.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", stdout(&output)));
    assert_eq!(json["valid"], true);
    assert_eq!(json["scene"], "scenes/kane-spin-up.toml");
    assert!(json["warnings"].is_array());
    assert_eq!(json["plan"]["flow_terms"], "skipped (fixed length)");
    assert_eq!(json["plan"]["fields"], "xy");
    // Without --json: lines of text, not JSON.
    let output = flexbeam()
        .args(["check", "scenes/kane-spin-up.toml"])
        .output()
        .unwrap();
    let text = stdout(&output);
    assert!(
        serde_json::from_str::<serde_json::Value>(&text).is_err(),
        "{text}"
    );
    assert!(
        text.starts_with("scenes/kane-spin-up.toml: valid\n")
            && text.contains("\nflow terms: skipped (fixed length)\n")
            && text.contains("\npoint loads: none\n"),
        "{text}"
    );
    assert!(!text.contains('{') && !text.contains('"'), "{text}");
    // Warnings go into the JSON, not beside it.
    let dir = temp_dir("cli-check-json-warnings");
    let kane = std::fs::read_to_string(workspace_root().join("scenes/kane-spin-up.toml")).unwrap();
    let scene = dir.join("ramp.toml");
    std::fs::write(dir.join("omega.csv"), "t,omega\n0,0\n10,4\n").unwrap();
    std::fs::write(
        &scene,
        kane.replace(
            "kind = \"spin-up\"\nfinal = 4.0\nduration = 15.0",
            "kind = \"table\"\nfile = \"omega.csv\"\ninterpolation = \"pchip\"",
        ),
    )
    .unwrap();
    let output = flexbeam()
        .args(["check", "--json"])
        .arg(&scene)
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", stdout(&output)));
    let warnings = json["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0]
            .as_str()
            .unwrap()
            .starts_with("`motion.omega_z`: not C² at t = 10 s"),
        "{warnings:?}"
    );
    // An invalid scene: valid = false and the error, in the JSON too.
    let output = flexbeam()
        .args(["check", "--json", "--set", "solver.rho_inf=2"])
        .arg(&scene)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", stdout(&output)));
    assert_eq!(json["valid"], false);
    let error = json["error"].as_str().unwrap();
    assert!(
        error.starts_with("--set solver.rho_inf=2: `solver.rho_inf` = 2 is not allowed"),
        "{error}"
    );
    assert_eq!(stderr(&output).trim(), format!("error: {error}"));
    let _ = std::fs::remove_dir_all(&dir);
    // --quiet: nothing, the status says it.
    let output = flexbeam()
        .args(["check", "scenes/kane-spin-up.toml", "--quiet"])
        .output()
        .unwrap();
    assert!(output.status.success() && output.stdout.is_empty());
    let output = flexbeam()
        .args([
            "check",
            "scenes/kane-spin-up.toml",
            "--quiet",
            "--set",
            "solver.dt=-1",
        ])
        .output()
        .unwrap();
    assert!(!output.status.success() && output.stdout.is_empty());
    assert!(stderr(&output).contains("solver.dt"));
}

#[test]
fn every_subcommand_takes_quiet() {
    let help = stdout(&flexbeam().arg("--help").output().unwrap());
    let commands: Vec<&str> = help
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .collect();
    assert!(commands.len() >= 7, "{help}");
    for command in &commands {
        let help = stdout(&flexbeam().args([command, "--help"]).output().unwrap());
        assert!(help.contains("--quiet"), "{command}: {help}");
    }
    // And quiet they are: nothing on stdout, the files written.
    let out = temp_dir("cli-quiet");
    let dir = out.to_str().unwrap();
    let input = out.join("case.json");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(
        &input,
        r#"{"l": 1.0, "E": 7e10, "rho": 2700, "A": 4e-4, "Iz": 2e-7}"#,
    )
    .unwrap();
    let kane = "scenes/kane-spin-up.toml";
    let short = "solver.t_end=0.2";
    // Each command clears the files of an earlier one in the folder, so
    // each command's own file is looked for right after it.
    let runs: [(&[&str], &str); 7] = [
        (
            &["run", kane, "--set", short, "--out", dir],
            "timeseries.csv",
        ),
        (
            &[
                "compare", kane, "--orders", "2", "--set", short, "--out", dir,
            ],
            "order-2/timeseries.csv",
        ),
        (
            &["static", kane, "--set", "motion.omega_z=0", "--out", dir],
            "static.json",
        ),
        (&["modes", kane, "--count", "2", "--out", dir], "modes.json"),
        (
            &[
                "campbell", kane, "--omega", "0:1:2", "--count", "2", "--out", dir,
            ],
            "campbell.json",
        ),
        (&["check", kane], ""),
        (
            &[
                "element",
                "--fields",
                "xy",
                "--input",
                input.to_str().unwrap(),
            ],
            "",
        ),
    ];
    for (args, written) in runs {
        let output = flexbeam().args(args).arg("--quiet").output().unwrap();
        assert!(output.status.success(), "{args:?}: {}", stderr(&output));
        assert!(output.stdout.is_empty(), "{args:?}: {}", stdout(&output));
        assert!(output.stderr.is_empty(), "{args:?}: {}", stderr(&output));
        if !written.is_empty() {
            assert!(out.join(written).exists(), "{args:?}: {written}");
        }
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn compare_takes_orders_with_commas_or_spaces_and_refuses_bad_ones_first() {
    for (form, name) in [("2,3", "commas"), ("2 3", "spaces"), (" 3, 2 ", "both")] {
        let out = temp_dir(&format!("cli-compare-{name}"));
        let output = flexbeam()
            .args(["compare", "scenes/kane-spin-up.toml", "--orders", form])
            .args(["--set", "solver.t_end=0.2", "--quiet", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(output.status.success(), "{form}: {}", stderr(&output));
        for dir in ["order-2", "order-3"] {
            assert!(
                out.join(dir).join("timeseries.csv").exists(),
                "{form}: {dir}"
            );
        }
        let _ = std::fs::remove_dir_all(&out);
    }
    for (orders, expected) in [
        (
            "2,x",
            "--orders x: `x` is not a model order; the orders are 2, 3, 4 or 6 (small-strain); \
             2, 3 or 4 (second-order)",
        ),
        (
            "2 5",
            "--orders 5: `5` is not a model order; the orders are 2, 3, 4 or 6",
        ),
        (",", "--orders \",\": no order given"),
    ] {
        let out = temp_dir("cli-compare-bad");
        let output = flexbeam_out(
            &["compare", "scenes/kane-spin-up.toml", "--orders", orders],
            &out,
        );
        assert_eq!(output.status.code(), Some(1), "{orders}");
        let err = stderr(&output);
        assert!(err.contains(expected), "{orders}: {err}");
        assert!(
            !out.join("order-2").exists(),
            "{orders}: nothing runs before the check"
        );
        let _ = std::fs::remove_dir_all(&out);
    }
}

/// Order 3 loses Newton convergence near t = 1.5 s on the spin-up: the
/// comparison runs every model, then exits with 3.
#[test]
fn compare_exits_non_zero_when_one_run_fails() {
    let out = temp_dir("cli-compare-fails");
    let output = flexbeam()
        .args(["compare", "scenes/kane-spin-up.toml", "--orders", "3 4"])
        .args(["--set", "solver.t_end=2.0", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(3), "{}", stderr(&output));
    let text = stdout(&output);
    // Quiet prints the failed run only.
    assert!(text.contains("FAILED at t = "), "{text}");
    assert!(
        text.contains("order 3") && !text.contains("order 4"),
        "{text}"
    );
    for dir in ["order-3", "order-4"] {
        assert!(out.join(dir).join("summary.json").exists(), "{dir}");
    }
    assert!(out.join("orders.png").exists());
    let _ = std::fs::remove_dir_all(&out);
}

/// A command whose standard output is a pipe already closed by its reader
/// (`| head -1` after the first line): no panic, the files still written.
fn run_with_closed_stdout(args: &[&str]) -> Output {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let child = flexbeam()
        .args(args)
        .stdout(writer)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.wait_with_output().unwrap()
}

#[test]
fn a_closed_stdout_does_not_panic() {
    let out = temp_dir("cli-closed-stdout");
    let dir = out.to_str().unwrap();
    let kane = "scenes/kane-spin-up.toml";
    for (args, written) in [
        (
            vec!["modes", kane, "--count", "3", "--state-space", "--out", dir],
            "statespace.json",
        ),
        (
            vec![
                "campbell", kane, "--omega", "0:2:2", "--count", "2", "--out", dir,
            ],
            "campbell.json",
        ),
        (vec!["check", kane, "--json"], ""),
        (
            vec!["run", kane, "--set", "solver.t_end=0.2", "--out", dir],
            "summary.json",
        ),
    ] {
        let output = run_with_closed_stdout(&args);
        let err = stderr(&output);
        assert!(
            !err.contains("panicked") && !err.contains("Broken pipe"),
            "{args:?}: {err}"
        );
        assert_eq!(output.status.code(), Some(0), "{args:?}: {err}");
        if !written.is_empty() {
            assert!(out.join(written).exists(), "{args:?}: {written}");
        }
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[cfg(feature = "spatial")]
#[test]
fn element_errors_blame_the_flag_or_key_at_fault() {
    let dir = temp_dir("cli-element-blame");
    let input = dir.join("el.json");
    std::fs::write(
        &input,
        r#"{"l": 1.0, "E": 7e10, "rho": 2700, "A": 4e-4, "Iz": 2e-7, "G": 2.6e10, "J": 1e-7, "Iy": 1e-7}"#,
    )
    .unwrap();
    let element = |args: &[&str]| {
        let output = flexbeam()
            .arg("element")
            .args(args)
            .arg("--input")
            .arg(&input)
            .output()
            .unwrap();
        // 1: refused by flexbeam, 2: by the command-line parser.
        assert!(matches!(output.status.code(), Some(1 | 2)), "{args:?}");
        let err = stderr(&output);
        assert_no_type_names(&err);
        err
    };
    let err = element(&["--fields", "xy", "--order", "5"]);
    assert!(
        err.starts_with(
            "error: --order 5: the small-strain measures (--kinematics small-strain) have no \
             order 5; their orders are 2, 3, 4 or 6"
        ),
        "{err}"
    );
    assert!(!err.contains("el.json"), "{err}");
    let err = element(&["--fields", "xy", "--order", "x"]);
    assert!(
        err.contains("'x'") && err.contains("--order") && err.contains("2, 3, 4 or 6"),
        "{err}"
    );
    let err = element(&["--fields", "xy", "--rotation-order", "2"]);
    assert!(
        err.starts_with("error: --rotation-order 2: only the spatial fields (--fields xyz)"),
        "{err}"
    );
    let err = element(&["--fields", "xyz", "--order", "2", "--rotation-order", "2"]);
    assert!(
        err.contains("--rotation-order 2:") && err.contains("rotation order 3 only"),
        "{err}"
    );
    // The spatial p = 2 variants exist at the nonlinear orders.
    let output = flexbeam()
        .args([
            "element",
            "--fields",
            "xyz",
            "--order",
            "4",
            "--rotation-order",
            "2",
            "--input",
        ])
        .arg(&input)
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    // A typo in the input: its key and the closest one.
    std::fs::write(
        &input,
        r#"{"l": 1.0, "E": 7e10, "rho": 2700, "A": 4e-4, "Iz": 2e-7, "omgea": [0, 0, 1]}"#,
    )
    .unwrap();
    let err = element(&["--fields", "xy"]);
    assert!(
        err.contains("el.json: unknown key `omgea` (did you mean `omega`?)"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn modes_refuse_a_count_beyond_the_unknowns() {
    let out = temp_dir("cli-modes-count");
    let modes = |count: &str| {
        flexbeam()
            .args([
                "modes",
                "scenes/kane-spin-up.toml",
                "--omega",
                "0",
                "--count",
                count,
            ])
            .args(["--quiet", "--out"])
            .arg(&out)
            .output()
            .unwrap()
    };
    let output = modes("1000");
    assert_eq!(output.status.code(), Some(1));
    let err = stderr(&output);
    assert!(
        err.starts_with("error: --count 1000: the model has "),
        "{err}"
    );
    let max: usize = err
        .split("ask for at most ")
        .nth(1)
        .and_then(|rest| rest.trim().parse().ok())
        .unwrap_or_else(|| panic!("{err}"));
    assert!(max > 6 && max < 1000, "{err}");
    // The maximum is allowed, one more is not.
    assert!(modes(&max.to_string()).status.success());
    assert!(!modes(&(max + 1).to_string()).status.success());
    let err = stderr(&modes("0"));
    assert!(err.contains("--count 0:"), "{err}");
    let output = flexbeam()
        .args([
            "campbell",
            "scenes/kane-spin-up.toml",
            "--omega",
            "0:1:1",
            "--count",
        ])
        .arg((max + 1).to_string())
        .output()
        .unwrap();
    assert!(stderr(&output).contains(&format!("--count {}:", max + 1)));
    let _ = std::fs::remove_dir_all(&out);
}

#[cfg(feature = "spatial")]
#[test]
fn modes_say_what_they_do_not_model() {
    let out = temp_dir("cli-modes-notes");
    let notes = |scene: &str, extra: &[&str]| {
        let output = flexbeam()
            .args(["modes", scene, "--count", "2", "--out"])
            .arg(&out)
            .args(extra)
            .output()
            .unwrap();
        assert!(output.status.success(), "{}", stderr(&output));
        stderr(&output)
    };
    // A length that varies: analysed at its t = 0 length.
    let err = notes("scenes/telescopic-arm-deploy.toml", &[]);
    assert!(
        err.contains("note: segment[1].length varies in time: the modes are those of the beam at its t = 0 length, 1 m"),
        "{err}"
    );
    // A planar beam spun about an axis in its plane.
    let err = notes("scenes/kane-spin-up.toml", &["--axis", "x", "--omega", "1"]);
    assert!(
        err.contains("note: the planar fields \"xy\" hold the beam in its plane: a spin about x")
            && err.contains("Coriolis"),
        "{err}"
    );
    // About the plane's normal at a constant spin: nothing left out.
    let err = notes(
        "scenes/kane-spin-up.toml",
        &["--omega", "1", "--set", "motion.omega_z=1"],
    );
    assert!(err.is_empty(), "{err}");
    // The spatial beam spins about any axis: no planar note.
    let err = notes(
        "scenes/spinning-blade.toml",
        &["--axis", "x", "--omega", "1"],
    );
    assert!(!err.contains("planar"), "{err}");
    let _ = std::fs::remove_dir_all(&out);
}

/// Every row of a time series written so far has as many fields as its
/// header and ends with a newline; returns the number of rows.
fn whole_rows(csv: &str) -> usize {
    assert!(
        csv.ends_with('\n'),
        "a cut-off last row: {:?}",
        csv.lines().last()
    );
    let mut lines = csv.lines();
    let columns = lines.next().expect("a header").split(',').count();
    let mut rows = 0;
    for line in lines {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields.len(), columns, "row {rows}: {line}");
        assert!(fields.iter().all(|f| f.parse::<f64>().is_ok()), "{line}");
        rows += 1;
    }
    rows
}

/// Starts `flexbeam run` on a Kane spin-up too long to finish, waits until
/// it has written `rows` rows, and sends it `signals` (`kill -s`) in turn.
fn interrupt_a_long_run(out: &std::path::Path, signals: &[&str]) -> std::process::Output {
    interrupt_a_long(&["run"], out, &out.join("timeseries.csv"), signals)
}

/// Starts `flexbeam <command…>` on a Kane spin-up too long to finish, waits
/// until `csv` has 50 rows, and sends it `signals` (`kill -s`) in turn.
fn interrupt_a_long(
    command: &[&str],
    out: &std::path::Path,
    csv: &std::path::Path,
    signals: &[&str],
) -> std::process::Output {
    let child = flexbeam()
        .args(command)
        .args([
            "scenes/kane-spin-up.toml",
            "--quiet",
            "--set",
            "solver.t_end=100000",
            // Generalized-α's steps of 2e-3 s, a row every fifth.
            "--set",
            "solver.integrator=generalized-alpha",
            "--set",
            "solver.dt=2e-3",
            "--out",
        ])
        .arg(out)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while std::fs::read_to_string(csv).map_or(0, |t| t.lines().count()) < 50 {
        assert!(started.elapsed().as_secs() < 60, "no rows written");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    for signal in signals {
        let status = Command::new("kill")
            .args(["-s", signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(status.success());
    }
    child.wait_with_output().unwrap()
}

/// SIGINT stops a run at a step boundary: exit status 130, the summary says
/// `interrupted` with the time reached and every counter, the CSV holds
/// whole rows up to that time, and the plots of what exists are drawn.
#[test]
fn sigint_stops_the_run_and_writes_its_summary() {
    let out = temp_dir("cli-sigint");
    let output = interrupt_a_long_run(&out, &["INT"]);
    assert_eq!(
        output.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(err.contains("interrupted at t = "), "{err}");
    let summary = read_summary(&out);
    assert_eq!(summary["outcome"]["status"], "interrupted");
    let time = summary["outcome"]["time"].as_f64().unwrap();
    for counter in [
        "steps",
        "rejected_steps",
        "newton_iterations",
        "factorizations",
        "function_evaluations",
        "records",
    ] {
        assert!(summary[counter].is_u64(), "{counter}: {summary}");
    }
    // Fixed steps: the steps taken reach the time reached.
    let steps = summary["steps"].as_u64().unwrap();
    let dt = summary["solver"]["dt"].as_f64().unwrap();
    assert!(
        time > 0.0 && (steps as f64 * dt - time).abs() < 1e-6,
        "{steps} {time}"
    );
    // The time to the step's resolution (dt = 2e-3: three decimals), on
    // stderr as in the summary.
    assert_eq!(dt, 2e-3);
    assert_eq!((time * 1e3).round() / 1e3, time, "{time}");
    assert!(
        err.contains(&format!("interrupted at t = {time} s")),
        "{err}"
    );
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let rows = whole_rows(&csv);
    assert_eq!(rows as u64, summary["records"].as_u64().unwrap());
    let last: f64 = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(last <= time && time - last < 0.01 + 1e-9, "{last} {time}");
    for f in ["tip.png", "tip.svg", "columns.json"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// `compare` takes signals as `run` does: SIGINT stops the model running at
/// a step boundary (exit 130), its summary says `interrupted`, its CSV
/// rows are whole, the models after it do not run and the combined figure
/// is drawn from what exists.
#[test]
fn an_interrupted_compare_leaves_valid_files() {
    let out = temp_dir("cli-compare-sigint");
    let first = out.join("order-4");
    let output = interrupt_a_long(
        &["compare", "--orders", "4,6"],
        &out,
        &first.join("timeseries.csv"),
        &["INT"],
    );
    let err = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted at t = "), "{err}");
    let summary = read_summary(&first);
    assert_eq!(summary["outcome"]["status"], "interrupted");
    let rows = whole_rows(&std::fs::read_to_string(first.join("timeseries.csv")).unwrap());
    assert_eq!(rows as u64, summary["records"].as_u64().unwrap());
    assert!(!out.join("order-6").exists());
    for f in ["orders.png", "orders.svg"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// SIGTERM ends a run as SIGINT does, with exit status 143; a second
/// signal aborts at once, still leaving whole rows.
#[test]
fn sigterm_exits_143_and_a_second_signal_aborts_with_whole_rows() {
    let out = temp_dir("cli-sigterm");
    let output = interrupt_a_long_run(&out, &["TERM"]);
    assert_eq!(output.status.code(), Some(143));
    let summary = read_summary(&out);
    assert_eq!(summary["outcome"]["status"], "interrupted");
    whole_rows(&std::fs::read_to_string(out.join("timeseries.csv")).unwrap());
    let again = temp_dir("cli-sigint-twice");
    let output = interrupt_a_long_run(&again, &["INT", "INT"]);
    assert_eq!(output.status.code(), Some(130));
    assert!(whole_rows(&std::fs::read_to_string(again.join("timeseries.csv")).unwrap()) >= 49);
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&again);
}

/// A run removes what earlier flexbeam commands left in its folder (a
/// modes table, a state space, an old summary), and `modes` removes a
/// run's files; files flexbeam does not write stay.
#[test]
fn an_output_folder_never_mixes_runs() {
    let out = temp_dir("cli-clean");
    for f in [
        "modes.json",
        "statespace.json",
        "summary.json",
        "campbell.png",
    ] {
        std::fs::write(out.join(f), "stale").unwrap();
    }
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let status = flexbeam()
        .args([
            "run",
            "scenes/kane-spin-up.toml",
            "--quiet",
            "--set",
            "solver.t_end=0.1",
            "--out",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    for f in ["modes.json", "statespace.json", "campbell.png"] {
        assert!(!out.join(f).exists(), "{f} survived");
    }
    assert_ne!(
        std::fs::read_to_string(out.join("summary.json")).unwrap(),
        "stale"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    let output = flexbeam()
        .args(["modes", "scenes/kane-spin-up.toml", "--count", "2", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(output.status.success());
    let mut left: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    left.sort();
    assert_eq!(left, ["modes.csv", "modes.json", "notes.txt"]);
    let _ = std::fs::remove_dir_all(&out);
}

/// With an output row only at t = 0 and t = 30 s, the summary's maxima are
/// still those of the whole history: the same as with rows every 0.01 s
/// (to the peak's place between rows), far above both coarse rows.
#[test]
fn maxima_are_taken_over_every_step_not_only_the_rows() {
    let run = |every: &str, name: &str| {
        let out = temp_dir(name);
        let status = flexbeam()
            .args([
                "run",
                "scenes/kane-spin-up.toml",
                "--quiet",
                "--set",
                &format!("output.every={every}"),
                // Generalized-α's steps (2e-3 s) are finer than the rows:
                // the maxima of both runs are the steps' alone. (With
                // Radau's 0.1 s, rows between the steps add samples.)
                "--set",
                "solver.integrator=generalized-alpha",
                "--set",
                "solver.dt=2e-3",
                "--out",
            ])
            .arg(&out)
            .status()
            .unwrap();
        assert!(status.success());
        let summary = read_summary(&out);
        let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
        let rows_max = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(2).unwrap().parse::<f64>().unwrap().abs())
            .fold(0.0, f64::max);
        let _ = std::fs::remove_dir_all(&out);
        (
            summary["maxima"]["max_abs_tip_v"].as_f64().unwrap(),
            rows_max,
            csv.lines().count() - 1,
        )
    };
    let (coarse, coarse_rows, n) = run("100", "cli-maxima-coarse");
    assert_eq!(n, 2, "rows at 0 and t_end");
    let (fine, fine_rows, _) = run("0.01", "cli-maxima-fine");
    assert_eq!(coarse, fine, "the same steps, the same maximum");
    assert!(
        fine >= fine_rows && fine < fine_rows * 1.01,
        "{fine} {fine_rows}"
    );
    assert!(coarse > 20.0 * coarse_rows, "{coarse} {coarse_rows}");
}

/// `--quiet` hides the summary, never a failure: the failure line (time,
/// reason, the remedy) is on standard error in both modes.
#[test]
fn quiet_runs_still_report_their_failure_on_stderr() {
    for quiet in [true, false] {
        let out = temp_dir(&format!("cli-quiet-fail-{quiet}"));
        let mut command = flexbeam();
        command.args([
            "run",
            "scenes/kane-spin-up.toml",
            "--set",
            "model.order=3",
            "--out",
        ]);
        command.arg(&out);
        if quiet {
            command.arg("--quiet");
        }
        let output = command.output().unwrap();
        assert_eq!(output.status.code(), Some(3));
        let err = String::from_utf8_lossy(&output.stderr);
        let line = err
            .lines()
            .find(|l| l.starts_with("flexbeam: simulation failed at t = "))
            .unwrap_or_else(|| panic!("quiet {quiet}: {err}"));
        assert!(
            line.contains("Newton") && line.contains("try model.order = 4"),
            "{line}"
        );
        assert_eq!(output.stdout.is_empty(), quiet);
        let _ = std::fs::remove_dir_all(&out);
    }
}

/// The summary records the program version, its git commit, the command
/// line, an RFC 3339 UTC timestamp, the scene after the overrides and the
/// scene file's hash; `columns.json` describes every CSV column, and times
/// print rounded to the output interval's decimals.
#[test]
fn a_run_records_its_provenance_columns_and_round_times() {
    let out = temp_dir("cli-provenance");
    let status = flexbeam()
        .args([
            "run",
            "scenes/kane-spin-up.toml",
            "--quiet",
            "--set",
            "solver.t_end=0.5",
            "--set",
            "output.every=0.03",
            "--out",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let summary = read_summary(&out);
    let p = &summary["provenance"];
    assert_eq!(p["version"], env!("CARGO_PKG_VERSION"));
    let commit = p["git_commit"].as_str().unwrap();
    assert!(
        commit == "unknown"
            || (commit.len() == 40 && commit.chars().all(|c| c.is_ascii_hexdigit())),
        "{commit}"
    );
    let args: Vec<&str> = p["command_line"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap())
        .collect();
    assert_eq!(args[1..4], ["run", "scenes/kane-spin-up.toml", "--quiet"]);
    let stamp = p["timestamp"].as_str().unwrap();
    assert!(
        stamp.len() == 20 && stamp.ends_with('Z') && &stamp[10..11] == "T",
        "{stamp}"
    );
    let scene = std::fs::read(workspace_root().join("scenes/kane-spin-up.toml")).unwrap();
    assert_eq!(
        p["scene_hash"],
        flexbeam::report::provenance::hash_text(&scene)
    );
    let resolved: toml::Table = p["resolved_scene"].as_str().unwrap().parse().unwrap();
    assert_eq!(resolved["solver"]["t_end"].as_float(), Some(0.5));
    assert_eq!(resolved["output"]["every"].as_float(), Some(0.03));

    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let times: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    // 0, 0.03, …, 0.48 and t_end; 3 · 0.03 is 0.09 in the file, not
    // 0.09000000000000001.
    let expected: Vec<String> = (0..=16)
        .map(|k| format!("{}", k as f64 * 3.0 / 100.0))
        .chain(["0.5".to_owned()])
        .collect();
    assert_eq!(times, expected);
    let columns: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("columns.json")).unwrap()).unwrap();
    let described: Vec<&str> = columns["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(described, header);
    for c in columns["columns"].as_array().unwrap() {
        assert!(!c["unit"].as_str().unwrap().is_empty(), "{c}");
        assert!(!c["meaning"].as_str().unwrap().is_empty(), "{c}");
    }
    assert_eq!(
        columns["columns"][1]["frame"]
            .as_str()
            .unwrap()
            .split(' ')
            .next(),
        Some("joint")
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// The model-range warnings of a run reach standard error while it runs,
/// `--quiet` included: a step of 0.1 s gives the first bending mode of
/// Kane's beam (T₁ = 1.65 s) 16.5 steps per period, fewer than the 20
/// generalized-α needs, and the warning arrives while the process is still
/// running; interrupted, its summary keeps the warning.
#[test]
fn a_run_warning_reaches_stderr_while_the_run_goes_on() {
    use std::io::BufRead;
    let out = temp_dir("cli-live-warning");
    let mut child = flexbeam()
        .args([
            "run",
            "scenes/kane-spin-up.toml",
            "--quiet",
            "--set",
            "solver.integrator=generalized-alpha",
            "--set",
            "solver.dt=0.1",
            "--set",
            "output.every=0.1",
            "--set",
            "solver.t_end=1e7",
            "--out",
        ])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let (send, lines) = std::sync::mpsc::channel();
    let stderr = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        for line in std::io::BufReader::new(stderr).lines() {
            let Ok(line) = line else { break };
            if send.send(line).is_err() {
                break;
            }
        }
    });
    let first = lines
        .recv_timeout(std::time::Duration::from_secs(60))
        .expect("a line on stderr within a minute");
    assert!(
        first.starts_with("flexbeam: warning: ")
            && first.contains("steps of solver.dt = 1e-1 s per period"),
        "{first}"
    );
    assert!(
        child.try_wait().unwrap().is_none(),
        "the warning came only after the run ended"
    );
    let status = Command::new("kill")
        .args(["-s", "INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    assert_eq!(child.wait().unwrap().code(), Some(130));
    reader.join().unwrap();
    let rest: Vec<String> = lines.try_iter().collect();
    assert!(
        rest.iter().all(|l| !l.contains("warning:")),
        "the warning is told once: {rest:?}"
    );
    assert!(
        rest.iter().any(|l| l.contains("interrupted at t = ")),
        "{rest:?}"
    );
    let summary = read_summary(&out);
    let kinds: Vec<&str> = summary["run_warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["steps-per-period"], "{summary}");
    let _ = std::fs::remove_dir_all(&out);
}

/// Each kind of model-range warning is told on standard error once, when
/// it arises, in the order raised, with and without `--quiet`: the linear
/// model spun to 4 rad/s, above its first bending frequency (3.80 rad/s,
/// docs/model-error.md), first leaves the 0.1 L range of its measures,
/// then grows past the length; the summary keeps both.
#[test]
fn each_kind_of_run_warning_is_told_once_as_it_arises() {
    for quiet in [true, false] {
        let out = temp_dir(&format!("cli-warning-kinds-{quiet}"));
        let mut command = flexbeam();
        command.args([
            "run",
            "scenes/kane-spin-up.toml",
            "--set",
            "model.order=2",
            "--out",
        ]);
        command.arg(&out);
        if quiet {
            command.arg("--quiet");
        }
        let output = command.output().unwrap();
        let err = stderr(&output);
        let told: Vec<&str> = err
            .lines()
            .filter(|l| l.starts_with("flexbeam: warning: "))
            .collect();
        assert_eq!(told.len(), 2, "quiet {quiet}: {err}");
        assert!(told[0].contains("beyond the 0.1 L"), "{}", told[0]);
        assert!(told[1].contains("grows without bound"), "{}", told[1]);
        let summary = read_summary(&out);
        let kept: Vec<String> = summary["run_warnings"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| format!("flexbeam: warning: {}", w["message"].as_str().unwrap()))
            .collect();
        assert_eq!(kept, told, "quiet {quiet}");
        // A failure line, if any, comes after the warnings it follows.
        if let Some(fail) = err.lines().position(|l| l.contains("simulation failed")) {
            let last = err.lines().position(|l| l == told[1]).unwrap();
            assert!(last < fail, "{err}");
        }
        let _ = std::fs::remove_dir_all(&out);
    }
}

/// The program carries its font once: the time-series plots and the
/// Campbell diagram draw with the same embedded DejaVu Sans (two copies
/// were 0.76 MB of the program each).
#[test]
fn the_program_embeds_its_font_once() {
    let program = std::fs::read(env!("CARGO_BIN_EXE_flexbeam")).unwrap();
    let font = std::fs::read(workspace_root().join("runtime/assets/DejaVuSans.ttf")).unwrap();
    // 64 bytes from the middle of the font's glyph data.
    let middle = font.len() / 2;
    let needle = &font[middle..middle + 64];
    let copies = program
        .windows(needle.len())
        .filter(|w| w[0] == needle[0] && *w == needle)
        .count();
    assert_eq!(copies, 1);
}
