//! The stress scenes: runs at the edges of what flexbeam models, each of
//! which must either complete or stop with a located reason, with nothing
//! lost. `cargo studies stress` (studies/src/stress.rs, docs/stress.md) runs
//! them in full and prints their table; `tests/tests/stress.rs` runs
//! [`Length::Reduced`] versions of them in seconds.

use flexbeam::report::{RunError, RunOptions, RunReport, run_scene_with};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Kane's beam (L = 10 m, EI = 1.4e4 N m², ρA = 1.2 kg/m, first bending
/// frequency 3.516 √(EI/ρAL⁴) = 3.80 rad/s), released at rest from its
/// static shape under a tip force `force` N that vanishes within 0.01 s,
/// at a fixed step of `dt` s.
pub fn release_scene(force: f64, kinematics: &str, dt: f64) -> String {
    format!(
        r#"title = "Kane's beam released from its static shape under a {force} N tip force"
[model]
fields = "xy"
kinematics = "{kinematics}"
element = "cubic-axial"
[[segment]]
length = 10.0
elements = 8
E = 7.0e10
rho = 3000.0
A = 4.0e-4
Iz = 2.0e-7
[[load]]
at = "tip"
force = [0.0, {force}, 0.0]
scale = {{ kind = "smooth-step", from = 1.0, to = 0.0, start = 0.0, duration = 0.01 }}
[initial]
state = "static"
[solver]
integrator = "generalized-alpha"
rho_inf = 1.0
dt = {dt}
t_end = 30.0
[output]
every = 0.08
"#
    )
}

/// A 10 m arm retracting to 0.5 m (5 % of its length) in 10 s while it
/// turns at 1 rad/s.
pub const RETRACT_SCENE: &str = r#"title = "A 10 m arm retracting to 0.5 m (5 %) while turning at 1 rad/s"
[model]
fields = "xy"
kinematics = "small-strain"
element = "cubic-axial"
[[segment]]
elements = 8
E = 7.0e10
rho = 2700.0
A = 1.8519e-3
Iz = 3.0604e-6
[segment.length]
kind = "smooth-step"
from = 10.0
to = 0.5
start = 1.0
duration = 10.0
[motion.omega_z]
kind = "spin-up"
final = 1.0
duration = 1.0
[solver]
dt = 2e-3
t_end = 15.0
[output]
every = 0.01
"#;

/// How long the scenes run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Length {
    /// As docs/stress.md reports them.
    Full,
    /// `cargo studies stress --quick`: the two long scenes shortened
    /// (1024 elements to 0.2 s, 10⁵ steps instead of 10⁶).
    Quick,
    /// Seconds in all, for the default test suite: every scene cut to a
    /// few hundred steps, its motion faster where it would not otherwise
    /// reach its edge (the spin-ups in 1.5 s, the retraction in 1 s), so
    /// each still meets what it stresses.
    Reduced,
}

/// One stress scene: a shipped scene with overrides, or a scene of its own.
pub struct Case {
    /// Its name, the folder its files go to.
    pub name: &'static str,
    /// What it is, in words.
    pub what: &'static str,
    /// A shipped scene (under scenes/), or the text of one.
    pub scene: Scene,
    /// `--set` overrides, as key and value.
    pub overrides: Vec<(&'static str, String)>,
}

/// Where a stress scene comes from.
pub enum Scene {
    /// A file under scenes/.
    Shipped(&'static str),
    /// The text of a scene of its own.
    Own(String),
}

/// The linear model's critical spin: the first bending frequency of Kane's
/// beam, 3.516 √(EI/ρAL⁴), rad/s.
pub fn kane_critical_spin() -> f64 {
    let (ei, rho_a, l) = (7.0e10 * 2.0e-7, 3000.0 * 4.0e-4, 10.0f64);
    3.516 * (ei / (rho_a * l.powi(4))).sqrt()
}

/// The stress scenes at a [`Length`].
pub fn cases(length: Length) -> Vec<Case> {
    let quick = length == Length::Quick;
    let spin = format!("{:.3}", 3.0 * kane_critical_spin());
    let kane = Scene::Shipped("kane-spin-up.toml");
    // The Kane scenes stress generalized-α at 8 elements and dt = 2e-3 s,
    // the settings docs/stress.md was measured with (the shipped scene
    // runs Radau IIA at 0.1 s on 12 elements); a case's own overrides come
    // after these and win.
    let case = |name, what, scene: Scene, overrides: &[(&'static str, &str)]| {
        let base: &[(&'static str, &str)] = match scene {
            Scene::Shipped("kane-spin-up.toml") => &[
                ("solver.integrator", "generalized-alpha"),
                ("solver.rho_inf", "0.9"),
                ("solver.dt", "2e-3"),
                ("segment.0.elements", "8"),
            ],
            _ => &[],
        };
        Case {
            name,
            what,
            scene,
            overrides: base
                .iter()
                .chain(overrides)
                .map(|(k, v)| (*k, (*v).to_owned()))
                .collect(),
        }
    };
    let mut all = vec![
        case(
            "spin-3x-linear",
            "Kane spin-up to 3× the linear model's critical spin (11.4 rad/s), order 2",
            Scene::Shipped("kane-spin-up.toml"),
            &[("model.order", "2"), ("motion.omega_z.final", &spin)],
        ),
        case(
            "spin-3x-nonlinear",
            "the same spin, the whole small-strain energy (order 6)",
            Scene::Shipped("kane-spin-up.toml"),
            &[("motion.omega_z.final", &spin)],
        ),
        case(
            "ea-ei-1e7",
            "Kane spin-up with EA L²/EI = 1e7 (Iz = 4e-9 m⁴)",
            Scene::Shipped("kane-spin-up.toml"),
            &[("segment.0.Iz", "4e-9")],
        ),
        case(
            "ea-ei-1e9",
            "Kane spin-up with EA L²/EI = 1e9 (Iz = 4e-11 m⁴)",
            Scene::Shipped("kane-spin-up.toml"),
            &[("segment.0.Iz", "4e-11")],
        ),
        case(
            "retract-to-5pc",
            "a 10 m arm retracting to 0.5 m in 10 s, turning at 1 rad/s",
            Scene::Own(RETRACT_SCENE.to_owned()),
            &[],
        ),
        case(
            "elements-1024",
            if quick {
                "Kane spin-up with 1024 elements, to t = 0.2 s"
            } else {
                "Kane spin-up with 1024 elements, to t = 2 s"
            },
            Scene::Shipped("kane-spin-up.toml"),
            &[
                ("segment.0.elements", "1024"),
                ("solver.t_end", if quick { "0.2" } else { "2" }),
            ],
        ),
        case(
            "steps-1e6",
            if quick {
                "Kane spin-up at dt = 3e-5 s to t = 3 s: 10⁵ steps"
            } else {
                "Kane spin-up at dt = 3e-5 s to t = 30 s: 10⁶ steps"
            },
            kane,
            &[
                ("solver.dt", "3e-5"),
                ("solver.t_end", if quick { "3" } else { "30" }),
            ],
        ),
        case(
            "release-large",
            "released from a 0.49 L deflection (PL²/EI = 2) at T₁/20, small-strain order 6",
            Scene::Own(release_scene(280.0, "small-strain", 0.08)),
            &[],
        ),
        case(
            "release-large-second-order",
            "the same with the second-order measures (order 4)",
            Scene::Own(release_scene(280.0, "second-order", 0.08)),
            &[],
        ),
    ];
    if length == Length::Reduced {
        for case in &mut all {
            let cut = reduced(case.name)
                .iter()
                .map(|(k, v)| (*k, (*v).to_owned()));
            case.overrides.extend(cut);
        }
    }
    all
}

/// The overrides that cut a scene to its [`Length::Reduced`] version.
fn reduced(name: &str) -> &'static [(&'static str, &'static str)] {
    match name {
        "spin-3x-linear" | "spin-3x-nonlinear" => {
            &[("motion.omega_z.duration", "1.5"), ("solver.t_end", "2.5")]
        }
        "ea-ei-1e7" | "ea-ei-1e9" => &[("solver.t_end", "0.6")],
        "retract-to-5pc" => &[
            ("segment.0.length.start", "0.1"),
            ("segment.0.length.duration", "1.0"),
            ("motion.omega_z.duration", "0.1"),
            ("solver.t_end", "1.2"),
        ],
        "elements-1024" => &[("solver.t_end", "0.01")],
        "steps-1e6" => &[("solver.t_end", "0.03")],
        _ => &[("solver.t_end", "2.4")],
    }
}

/// One scene run: what `run_scene_with` returned and the summary it wrote.
pub struct Run {
    /// The report, or the located error that refused the scene.
    pub report: Result<RunReport, RunError>,
    /// Wall time of the call, s.
    pub wall_time: f64,
    /// `summary.json`, `Null` when the scene was refused.
    pub summary: serde_json::Value,
}

/// Runs `case` as `flexbeam run` does into `dir` (a scene of its own is
/// written to `scenes_dir` first), asking `interrupted` after every step.
///
/// # Errors
/// If a file cannot be written or `summary.json` is not valid JSON.
pub fn run(
    case: &Case,
    root: &Path,
    scenes_dir: &Path,
    dir: &Path,
    interrupted: &dyn Fn() -> bool,
) -> Result<Run, String> {
    let scene_path: PathBuf = match &case.scene {
        Scene::Shipped(file) => root.join("scenes").join(file),
        Scene::Own(text) => {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            let path = scenes_dir.join(format!("{}.toml", case.name));
            std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
            path
        }
    };
    let overrides: Vec<(&str, &str)> = case
        .overrides
        .iter()
        .map(|(k, v)| (*k, v.as_str()))
        .collect();
    let start = Instant::now();
    let report = run_scene_with(
        &scene_path,
        &overrides,
        dir,
        RunOptions {
            progress: &mut |_, _| {},
            interrupted,
            warned: &mut |_| {},
            command_line: std::env::args().collect(),
        },
    );
    let wall_time = start.elapsed().as_secs_f64();
    let summary = if report.is_ok() {
        let path = dir.join("summary.json");
        std::fs::read_to_string(&path)
            .map_err(|e| format!("{}: {e}", path.display()))
            .and_then(|t| {
                serde_json::from_str(&t).map_err(|e| format!("{}: {e}", path.display()))
            })?
    } else {
        serde_json::Value::Null
    };
    Ok(Run {
        report,
        wall_time,
        summary,
    })
}

/// Nothing lost in `dir`: `summary.json` has an outcome status (a failure
/// its time and reason), every CSV row is whole and there are `records` of
/// them.
///
/// # Errors
/// What is lost or broken.
pub fn check_files(dir: &Path, summary: &serde_json::Value) -> Result<(), String> {
    if summary.is_null() {
        // Refused before running: no files are expected.
        return Ok(());
    }
    let status = summary["outcome"]["status"]
        .as_str()
        .ok_or("summary.json has no outcome status")?;
    if !["completed", "failed", "interrupted", "stopped"].contains(&status) {
        return Err(format!("unknown status {status}"));
    }
    if status == "failed"
        && (!summary["outcome"]["time"].is_number() || !summary["outcome"]["reason"].is_string())
    {
        return Err("a failure without its time and reason".to_owned());
    }
    let csv_path: PathBuf = dir.join("timeseries.csv");
    let csv =
        std::fs::read_to_string(&csv_path).map_err(|e| format!("{}: {e}", csv_path.display()))?;
    let mut lines = csv.lines();
    let columns = lines.next().ok_or("an empty CSV")?.split(',').count();
    let mut rows = 0u64;
    for (k, line) in lines.enumerate() {
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != columns || fields.iter().any(|f| f.parse::<f64>().is_err()) {
            return Err(format!("CSV row {} is not whole: {line}", k + 1));
        }
        rows += 1;
    }
    let records = summary["records"].as_u64().ok_or("no records count")?;
    if rows != records {
        return Err(format!("{rows} CSV rows, the summary says {records}"));
    }
    Ok(())
}
