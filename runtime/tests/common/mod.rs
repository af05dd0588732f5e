//! What the tests that run the `flexbeam` program share: the command, its
//! output as text and the summary a run writes. Each test file uses a part
//! of it (`mod common;`).
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

use flexbeam_tests::support::workspace_root;

/// The `flexbeam` program, started in the workspace root (where the
/// scenes' paths `scenes/….toml` start).
pub fn flexbeam() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_flexbeam"));
    command.current_dir(workspace_root());
    command
}

/// Runs `flexbeam ARGS… --out OUT` to its end.
pub fn flexbeam_out(args: &[&str], out: &Path) -> Output {
    flexbeam()
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .expect("flexbeam starts")
}

/// Standard output, as text.
pub fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// Standard error, as text.
pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// The `summary.json` of a run's folder.
pub fn read_summary(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json"))
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
}
