//! The plausibility warnings: a material constant in the wrong unit, a huge
//! time series, a spin above the linear model's buckling spin. Each is
//! raised by a scene that has it and not by the shipped scene it is made
//! from; `check` (the warnings), `run` (its summary on screen) and
//! `summary.json` carry them.

mod common;

use flexbeam::scene::{self, warnings};
use flexbeam_tests::support::{scene_path, temp_dir, workspace_root};

/// The warnings of a shipped scene with overrides.
fn warned(name: &str, overrides: &[(&str, &str)]) -> Vec<String> {
    let model = scene::load(&scene_path(name), overrides).expect("a valid scene");
    warnings(&model)
}

/// The one warning that mentions `needle` (and that there is one only).
fn the_warning<'w>(all: &'w [String], needle: &str) -> &'w str {
    let found: Vec<&String> = all.iter().filter(|w| w.contains(needle)).collect();
    assert_eq!(found.len(), 1, "one warning with {needle:?} in {all:#?}");
    found[0]
}

#[test]
fn shipped_scenes_are_plausible() {
    let mut names: Vec<String> = std::fs::read_dir(workspace_root().join("scenes"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 10);
    for name in names {
        assert_eq!(warned(&name, &[]), Vec::<String>::new(), "{name}");
    }
}

#[test]
fn a_modulus_in_gpa_is_named_with_its_likely_unit() {
    let all = warned("rotatory-maneuver.toml", &[("segment.0.E", "70")]);
    let w = the_warning(&all, "`segment[0].E`");
    for part in ["= 70 Pa", "below", "Young's modulus", "GPa", "7e10 Pa"] {
        assert!(w.contains(part), "{part:?} in {w}");
    }
    // MPa (N/mm²) as well.
    let all = warned("rotatory-maneuver.toml", &[("segment.0.E", "70000.0")]);
    assert!(the_warning(&all, "`segment[0].E`").contains("MPa"));
    // A shear modulus in GPa, of the spatial blade.
    let all = warned("spinning-blade.toml", &[("segment.0.G", "26.0")]);
    let w = the_warning(&all, "`segment[0].G`");
    assert!(w.contains("GPa") && w.contains("2.6e10 Pa"), "{w}");
    // Far above any solid: no unit brings it into range, and none is named.
    let all = warned("rotatory-maneuver.toml", &[("segment.0.E", "7e15")]);
    let w = the_warning(&all, "`segment[0].E`");
    assert!(w.contains("above") && !w.contains("looks like"), "{w}");
}

#[test]
fn a_density_in_grams_per_cubic_centimetre_is_named() {
    let all = warned("telescopic-arm.toml", &[("segment.2.rho", "2.7")]);
    let w = the_warning(&all, "`segment[2].rho`");
    for part in ["= 2.7 kg/m³", "below", "density", "g/cm³", "2700 kg/m³"] {
        assert!(w.contains(part), "{part:?} in {w}");
    }
    assert_eq!(all.len(), 1, "the other tubes are plausible: {all:#?}");
}

#[test]
fn a_huge_time_series_states_its_size() {
    // 1e9 s with a row every 0.01 s: 1e11 rows.
    let all = warned("rotatory-maneuver.toml", &[("solver.t_end", "1e9")]);
    let w = the_warning(&all, "rows");
    let columns = flexbeam::simulate::Record::columns(false).len();
    for part in [
        "1e11 rows".to_owned(),
        format!("× {columns} columns"),
        "TB".to_owned(),
        "`output.every` = 0.01 s".to_owned(),
    ] {
        assert!(w.contains(&part), "{part:?} in {w}");
    }
    // 30 s at 0.01 s (the scene as shipped) and 1e5 s at 10 s are small.
    let small = warned(
        "rotatory-maneuver.toml",
        &[("solver.t_end", "1e5"), ("output.every", "10.0")],
    );
    assert_eq!(small, Vec::<String>::new());
}

/// The number after `above ` in a warning.
fn critical_spin(warning: &str) -> f64 {
    let rest = warning.split("above ").nth(1).expect("a spin named");
    rest.split(' ').next().unwrap().parse().expect("a number")
}

#[cfg(feature = "spatial")]
#[test]
fn the_linear_model_spun_above_its_first_in_plane_frequency_is_warned_of() {
    // The Kane beam: EI = 1.4e4 N m², ρA = 1.2 kg/m, L = 10 m; the first
    // clamped-free bending frequency (β₁L)² sqrt(EI/(ρA L⁴)) with
    // β₁L = 1.875104 (Blevins, Formulas for Natural Frequency and Mode
    // Shape, table 8-1) is 3.7977 rad/s, the spin at which the linear
    // model diverges (FORMULATION.md section 2; docs/model-error.md).
    let expected = 1.875104_f64.powi(2) * (1.4e4 / (1.2 * 10f64.powi(4))).sqrt();
    assert!((expected - 3.7977).abs() < 1e-4, "{expected}");
    let all = warned("kane-spin-up.toml", &[("model.order", "2")]);
    let w = the_warning(&all, "`motion.omega_z`");
    assert!(
        w.contains("reaches 4 rad/s") && w.contains("buckles"),
        "{w}"
    );
    let critical = critical_spin(w);
    // 12 cubic elements: the discretization moves it by less than 1e-4.
    assert!(
        ((critical - expected) / expected).abs() < 1e-4,
        "{critical} against {expected}"
    );
    // The nonlinear orders have the stiffening; 2 rad/s is below ω₁ of the
    // 11.8 m arm (4.32 rad/s) even for the linear model.
    assert_eq!(warned("kane-spin-up.toml", &[]), Vec::<String>::new());
    assert_eq!(
        warned("rotatory-maneuver.toml", &[("model.order", "2")]),
        Vec::<String>::new()
    );
    // The spatial blade's spins, 7.8 rad/s about y and 29 about z, lie
    // below its first flap (31 rad/s) and lag (310 rad/s) frequencies.
    assert_eq!(
        warned("spinning-blade.toml", &[("model.order", "2")]),
        Vec::<String>::new()
    );
    // Its flap buckles under 40 rad/s about y.
    let flap = warned(
        "spinning-blade.toml",
        &[("model.order", "2"), ("motion.omega_y.final", "40.0")],
    );
    let w = the_warning(&flap, "`motion.omega_y`");
    // EI_y = 75.6 N m², ρA = 0.972 kg/m, L = 1 m: (β₁L)² sqrt(EI/ρA) = 30.93 rad/s.
    let flap_expected = 1.875104_f64.powi(2) * (7.0e10 * 1.08e-9 / (2700.0 * 3.6e-4_f64)).sqrt();
    let critical = critical_spin(w);
    assert!(
        ((critical - flap_expected) / flap_expected).abs() < 1e-3,
        "{critical} against {flap_expected}"
    );
}

#[test]
fn run_prints_and_summary_json_lists_the_plausibility_warnings() {
    let out = temp_dir("plausibility-run");
    let report = flexbeam::run_scene(
        &scene_path("rotatory-maneuver.toml"),
        &[
            ("segment.0.rho", "2.7"),
            ("solver.t_end", "0.02"),
            ("output.every", "0.01"),
        ],
        &out,
        &mut |_| {},
    )
    .expect("the run is carried out");
    let text = flexbeam::report::summary_text(&report);
    assert!(
        text.contains("warning: `segment[0].rho` = 2.7 kg/m³"),
        "{text}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let listed = summary["warnings"].as_array().expect("a list");
    assert!(
        listed.iter().any(|w| w.as_str().unwrap().contains("g/cm³")),
        "{listed:?}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn check_prints_the_plausibility_warnings() {
    let output = common::flexbeam()
        .arg("check")
        .arg(scene_path("kane-spin-up.toml"))
        .args(["--set", "segment.0.E=70", "--set", "model.order=2"])
        .output()
        .unwrap();
    assert!(output.status.success());
    let text = String::from_utf8(output.stdout).unwrap();
    assert!(
        text.contains("warning: `segment[0].E` = 70 Pa is below"),
        "{text}"
    );
    // E = 70 Pa leaves the beam's first frequency far below the spin.
    assert!(
        text.contains("warning: `motion.omega_z` reaches 4 rad/s"),
        "{text}"
    );
}

/// The warnings of `name` with its `[motion…]` tables (from the first
/// `[motion` line to `[solver]`) replaced by `motion`, and overrides.
fn warned_with_motion(name: &str, motion: &str, overrides: &[(&str, &str)]) -> Vec<String> {
    let text = std::fs::read_to_string(scene_path(name)).unwrap();
    let (start, end) = (
        text.find("\n[motion").expect("a motion table"),
        text.find("\n[solver]").expect("a solver table"),
    );
    let dir = temp_dir("plausibility-motion");
    let path = dir.join(name);
    std::fs::write(
        &path,
        format!("{}\n{motion}\n{}", &text[..start], &text[end..]),
    )
    .unwrap();
    let model = scene::load(&path, overrides).expect("a valid scene");
    let _ = std::fs::remove_dir_all(&dir);
    warnings(&model)
}

/// The first clamped-free bending frequency (β₁L)² √(EI/(ρA L⁴)),
/// β₁L = 1.875104 (Blevins, table 8-1), rad/s.
fn first_bending(ei: f64, rho_a: f64, length: f64) -> f64 {
    1.875104_f64.powi(2) * (ei / (rho_a * length.powi(4))).sqrt()
}

/// A spin given as angles (`motion.rotation`) counts as one given as
/// rates: a yaw θ = A sin 2πft has the spin 2πfA at its peak. The linear
/// Kane beam (ω₁ = 3.7977 rad/s) yawed at A = 1 rad, f = 1 Hz (6.28
/// rad/s) is warned of, at A = 0.5 rad, f = 1 Hz (3.14 rad/s) not.
#[test]
fn a_spin_given_by_angle_profiles_is_checked_too() {
    let yaw = |amplitude: f64| {
        format!(
            "[motion.rotation]\nsequence = \"zyx\"\nangles = [{{ kind = \"sine\", amplitude = \
             {amplitude:?}, frequency = 1.0 }}, 0.0, 0.0]\n"
        )
    };
    let order2 = [("model.order", "2"), ("solver.t_end", "2.0")];
    let all = warned_with_motion("kane-spin-up.toml", &yaw(1.0), &order2);
    let w = the_warning(&all, "`motion.rotation`");
    assert!(
        w.contains("about the joint's z axis") && w.contains("buckles"),
        "{w}"
    );
    let spin: f64 = w
        .split("reaches ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap();
    assert!((spin - 2.0 * std::f64::consts::PI).abs() < 1e-3, "{w}");
    let expected = first_bending(1.4e4, 1.2, 10.0);
    assert!(
        ((critical_spin(w) - expected) / expected).abs() < 1e-4,
        "{w}"
    );
    assert_eq!(
        warned_with_motion("kane-spin-up.toml", &yaw(0.5), &order2),
        Vec::<String>::new()
    );
    // The nonlinear default holds the same yaw.
    assert_eq!(
        warned_with_motion("kane-spin-up.toml", &yaw(1.0), &[("solver.t_end", "2.0")]),
        Vec::<String>::new()
    );
}

/// A spin about the beam's own axis has no centrifugal tension: in a
/// plane every order buckles above ω₁. The modes under that spin show
/// the softening the warning rests on, ω(Ω)² = ω₁² − Ω² exactly (the
/// lateral centrifugal force ρAΩ²v and nothing else).
#[test]
fn a_planar_beam_spun_about_its_own_axis_buckles_at_every_order() {
    let expected = first_bending(1.4e4, 1.2, 10.0);
    for order in ["6", "4", "2"] {
        let all = warned_with_motion(
            "kane-spin-up.toml",
            "[motion]\nomega_x = 5.0\n",
            &[("model.order", order)],
        );
        let w = the_warning(&all, "`motion.omega_x`");
        assert!(
            w.contains("reaches 5 rad/s") && w.contains("whatever `model.order`"),
            "order {order}: {w}"
        );
        assert!(
            ((critical_spin(w) - expected) / expected).abs() < 1e-4,
            "{w}"
        );
        let below = warned_with_motion(
            "kane-spin-up.toml",
            "[motion]\nomega_x = 3.5\n",
            &[("model.order", order)],
        );
        assert_eq!(below, Vec::<String>::new(), "order {order}");
    }
    // The softening: the lowest bending frequency of the Kane beam under
    // Ω = 2 rad/s about x.
    let model = scene::load(&scene_path("kane-spin-up.toml"), &[]).unwrap();
    let modes = flexbeam::modal::modes_about(&model, flexbeam_generated::Axis::X, 2.0, 4).unwrap();
    let lowest = modes
        .modes
        .iter()
        .map(|m| m.omega)
        .filter(|w| *w > 0.0)
        .fold(f64::INFINITY, f64::min);
    let softened = (first_bending(1.4e4, 1.2, 10.0).powi(2) - 4.0).sqrt();
    assert!(
        ((lowest - softened) / softened).abs() < 1e-4,
        "{lowest} against {softened}"
    );
}

/// In space the Coriolis force couples the two lateral directions: the
/// blade (flap ω₁ = 30.93 rad/s, lag ω₁ = 309.3 rad/s, EI_z = 100 EI_y)
/// spun about its own axis is warned of inside the band between them or
/// when a spin-up passes through it, not below it nor wholly above it.
#[cfg(feature = "spatial")]
#[test]
fn a_spatial_beam_spun_about_its_own_axis_is_unstable_between_its_frequencies() {
    let (e, rho, a) = (7.0e10, 2700.0, 3.6e-4);
    let flap = first_bending(e * 1.08e-9, rho * a, 1.0);
    let lag = first_bending(e * 1.08e-7, rho * a, 1.0);
    let spin = |motion: &str| warned_with_motion("spinning-blade.toml", motion, &[]);
    let inside = spin("[motion]\nomega_x = 100.0\n");
    let w = the_warning(&inside, "`motion.omega_x`");
    let band: Vec<f64> = w
        .split("band from ")
        .nth(1)
        .unwrap()
        .split(' ')
        .filter_map(|s| s.parse().ok())
        .collect();
    assert!(
        ((band[0] - flap) / flap).abs() < 1e-3 && ((band[1] - lag) / lag).abs() < 1e-3,
        "{band:?} against {flap} and {lag}: {w}"
    );
    let through = spin("[motion.omega_x]\nkind = \"spin-up\"\nfinal = 400.0\nduration = 4.0\n");
    the_warning(&through, "through the band");
    assert_eq!(spin("[motion]\nomega_x = 20.0\n"), Vec::<String>::new());
    assert_eq!(spin("[motion]\nomega_x = 400.0\n"), Vec::<String>::new());
}
