//! Stress scenes: runs at the edges of what flexbeam models, each of which
//! must either complete or stop with a located reason, with nothing lost.
//!
//! Every scene runs as `flexbeam run` does ([`flexbeam::report::run_scene_with`],
//! the files in `OUT/<name>/`), then its files are checked: every CSV row
//! whole (as many fields as the header, each a number) and as many as the
//! summary's `records`, `summary.json` valid JSON with an outcome status,
//! and a failure naming its time. A scene that breaks one of these fails
//! the report. The table (scene, what happened, steps, wall time, what the
//! user sees) is printed and written to `OUT/stress.md`, the details to
//! `OUT/stress.json`; docs/stress.md holds the table of a full run.
//!
//! `--quick` shortens the long scenes (1024 elements to 0.2 s, 10⁶ steps
//! to 10⁵). SIGINT or SIGTERM stops the scene running at a step boundary
//! (its files written), skips the rest and writes the table of what ran.

use flexbeam::report::{RunOptions, run_scene_with};
use flexbeam::simulate::Outcome;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Kane's beam (L = 10 m, EI = 1.4e4 N m², ρA = 1.2 kg/m, first bending
/// frequency 3.516 √(EI/ρAL⁴) = 3.80 rad/s), released at rest from its
/// static shape under a tip force `force` N that vanishes within 0.01 s,
/// at a fixed step of `dt` s.
fn release_scene(force: f64, kinematics: &str, dt: f64) -> String {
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
const RETRACT_SCENE: &str = r#"title = "A 10 m arm retracting to 0.5 m (5 %) while turning at 1 rad/s"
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

/// One stress scene: a shipped scene with overrides, or a scene of its own.
struct Case {
    name: &'static str,
    what: &'static str,
    /// A shipped scene (under scenes/), or the text of one.
    scene: Scene,
    overrides: Vec<(&'static str, String)>,
}

enum Scene {
    Shipped(&'static str),
    Own(String),
}

/// The linear model's critical spin: the first bending frequency of Kane's
/// beam, 3.516 √(EI/ρAL⁴), rad/s.
fn kane_critical_spin() -> f64 {
    let (ei, rho_a, l) = (7.0e10 * 2.0e-7, 3000.0 * 4.0e-4, 10.0f64);
    3.516 * (ei / (rho_a * l.powi(4))).sqrt()
}

fn cases(quick: bool) -> Vec<Case> {
    let spin = format!("{:.3}", 3.0 * kane_critical_spin());
    let kane = Scene::Shipped("kane-spin-up.toml");
    let case = |name, what, scene, overrides: &[(&'static str, &str)]| Case {
        name,
        what,
        scene,
        overrides: overrides
            .iter()
            .map(|(k, v)| (*k, (*v).to_owned()))
            .collect(),
    };
    vec![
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
    ]
}

/// What one scene did.
struct Row {
    name: &'static str,
    what: &'static str,
    happened: String,
    steps: Option<u64>,
    wall_time: f64,
    sees: String,
    summary: serde_json::Value,
}

/// Runs the stress scenes into `out` and writes the table.
pub fn report(root: &Path, quick: bool, out: &Path) -> Result<(), String> {
    crate::signals::install()?;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut rows = Vec::new();
    let mut lost = Vec::new();
    for case in cases(quick) {
        if crate::signals::interrupted() {
            break;
        }
        eprintln!("{} ({}) ...", case.name, case.what);
        let dir = out.join(case.name);
        let scene_path = match &case.scene {
            Scene::Shipped(file) => root.join("scenes").join(file),
            Scene::Own(text) => {
                std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
                let path = out.join(format!("{}.toml", case.name));
                std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
                path
            }
        };
        let row = run_case(&case, &scene_path, &dir)?;
        if let Err(e) = check_files(&dir, &row.summary) {
            lost.push(format!("{}: {e}", case.name));
        }
        eprintln!("  {} ({:.1} s)", row.happened, row.wall_time);
        rows.push(row);
    }
    let table = table(&rows);
    println!("{table}");
    let md = out.join("stress.md");
    std::fs::write(&md, &table).map_err(|e| format!("{}: {e}", md.display()))?;
    let details = json!({
        "quick": quick,
        "scenes": rows.iter().map(|r| json!({
            "name": r.name,
            "scene": r.what,
            "happened": r.happened,
            "steps": r.steps,
            "wall_time_s": r.wall_time,
            "user_sees": r.sees,
        })).collect::<Vec<_>>(),
    });
    let js = out.join("stress.json");
    std::fs::write(
        &js,
        serde_json::to_string_pretty(&details).unwrap_or_default(),
    )
    .map_err(|e| format!("{}: {e}", js.display()))?;
    eprintln!("wrote {} and {}", md.display(), js.display());
    if lost.is_empty() {
        Ok(())
    } else {
        Err(format!("files lost or broken:\n  {}", lost.join("\n  ")))
    }
}

fn run_case(case: &Case, scene_path: &Path, dir: &Path) -> Result<Row, String> {
    let overrides: Vec<(&str, &str)> = case
        .overrides
        .iter()
        .map(|(k, v)| (*k, v.as_str()))
        .collect();
    let start = Instant::now();
    let report = run_scene_with(
        scene_path,
        &overrides,
        dir,
        RunOptions {
            progress: &mut |_, _| {},
            interrupted: &crate::signals::interrupted,
            command_line: std::env::args().collect(),
        },
    );
    let wall_time = start.elapsed().as_secs_f64();
    let report = match report {
        Ok(r) => r,
        // Refused before running: the located error is what the user sees.
        Err(e) => {
            return Ok(Row {
                name: case.name,
                what: case.what,
                happened: "refused before running".to_owned(),
                steps: None,
                wall_time,
                sees: e.to_string(),
                summary: serde_json::Value::Null,
            });
        }
    };
    let summary_path = dir.join("summary.json");
    let summary: serde_json::Value = std::fs::read_to_string(&summary_path)
        .map_err(|e| format!("{}: {e}", summary_path.display()))
        .and_then(|t| {
            serde_json::from_str(&t).map_err(|e| format!("{}: {e}", summary_path.display()))
        })?;
    let r = &report.result;
    let happened = match &r.outcome {
        Outcome::Completed => "completed".to_owned(),
        Outcome::Failed { time, .. } => format!("stopped at t = {time} s"),
        Outcome::Stopped { time } => format!("stopped by the observer at t = {time} s"),
        Outcome::Interrupted { time } => format!("interrupted at t = {time} s"),
    };
    let mut sees = Vec::new();
    if let Outcome::Failed { reason, .. } = &r.outcome {
        sees.push(format!("failure: {reason}"));
    }
    if let Some(smallest) = r.smallest_substep {
        sees.push(format!(
            "{} steps retried in substeps (smallest {smallest:e} s)",
            r.counters.retried_steps
        ));
    }
    sees.extend(r.warnings.iter().map(|w| format!("warning: {}", w.message)));
    if let Some(list) = summary["warnings"].as_array() {
        // The scene's own warnings (the run's are above).
        let run_messages: Vec<&str> = r.warnings.iter().map(|w| w.message.as_str()).collect();
        sees.extend(
            list.iter()
                .filter_map(|w| w.as_str())
                .filter(|w| !run_messages.contains(w))
                .map(|w| format!("scene warning: {w}")),
        );
    }
    if sees.is_empty() {
        sees.push("no warning".to_owned());
    }
    Ok(Row {
        name: case.name,
        what: case.what,
        happened,
        steps: Some(r.counters.steps),
        wall_time: r.wall_time,
        sees: sees.join("; "),
        summary,
    })
}

/// Nothing lost: `summary.json` has an outcome status (a failure its time
/// and reason), every CSV row is whole and there are `records` of them.
fn check_files(dir: &Path, summary: &serde_json::Value) -> Result<(), String> {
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

/// The table in Markdown.
fn table(rows: &[Row]) -> String {
    let mut s = String::from(
        "| scene | what happened | steps | wall time | what the user sees |\n|---|---|---|---|---|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| `{}`: {} | {} | {} | {:.1} s | {} |\n",
            r.name,
            r.what,
            r.happened,
            r.steps.map_or_else(|| "–".to_owned(), |n| n.to_string()),
            r.wall_time,
            r.sees.replace('|', "\\|")
        ));
    }
    s
}
