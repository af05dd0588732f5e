//! Stress scenes: runs at the edges of what flexbeam models, each of which
//! must either complete or stop with a located reason, with nothing lost.
//!
//! The scenes are [`flexbeam_tests::stress`]'s (shared with the quick test
//! of the default suite, tests/tests/stress.rs). Every scene runs as
//! `flexbeam run` does ([`flexbeam::report::run_scene_with`], the files in
//! `OUT/<name>/`), then its files are checked: every CSV row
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

use flexbeam::simulate::Outcome;
use flexbeam_tests::stress::{Case, Length, check_files, run};
use serde_json::json;
use std::path::Path;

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
    let length = if quick { Length::Quick } else { Length::Full };
    for case in flexbeam_tests::stress::cases(length) {
        if crate::signals::interrupted() {
            break;
        }
        eprintln!("{} ({}) ...", case.name, case.what);
        let dir = out.join(case.name);
        let ran = run(&case, root, out, &dir, &crate::signals::interrupted)?;
        let row = row(&case, ran);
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

/// The table row of a scene's run.
fn row(case: &Case, ran: flexbeam_tests::stress::Run) -> Row {
    let (wall_time, summary) = (ran.wall_time, ran.summary);
    let report = match ran.report {
        Ok(r) => r,
        // Refused before running: the located error is what the user sees.
        Err(e) => {
            return Row {
                name: case.name,
                what: case.what,
                happened: "refused before running".to_owned(),
                steps: None,
                wall_time,
                sees: e.to_string(),
                summary,
            };
        }
    };
    let r = &report.result;
    let happened = match &r.outcome {
        Outcome::Completed => "completed".to_owned(),
        Outcome::Failed { time, .. } => format!("stopped at t = {time} s"),
        Outcome::Stopped { time } => format!("stopped by the observer at t = {time} s"),
        Outcome::Interrupted { time } => format!("interrupted at t = {time} s"),
    };
    let mut sees = Vec::new();
    if let Outcome::Failed { failure, .. } = &r.outcome {
        sees.push(format!("failure: {failure}"));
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
    Row {
        name: case.name,
        what: case.what,
        happened,
        steps: Some(r.counters.steps),
        wall_time: r.wall_time,
        sees: sees.join("; "),
        summary,
    }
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
