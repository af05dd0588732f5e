//! The studies take SIGINT as `flexbeam run` does: the run in progress
//! stops at a step boundary, the rest is skipped, what was written stays
//! and the exit status is 130.

use std::io::{BufRead, BufReader, Read};
use std::process::{Child, ChildStderr, ChildStdout, Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

fn studies(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_flexbeam-studies"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the studies start")
}

/// The lines of a stream, as they come.
fn lines(stream: impl Read + Send + 'static) -> mpsc::Receiver<String> {
    let (send, receive) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stream).lines() {
            let Ok(line) = line else { break };
            if send.send(line).is_err() {
                break;
            }
        }
    });
    receive
}

/// Waits (up to five minutes) for a line that `wanted` accepts.
fn wait_for(lines: &mpsc::Receiver<String>, wanted: impl Fn(&str) -> bool) -> String {
    loop {
        let line = lines
            .recv_timeout(Duration::from_secs(300))
            .expect("the line waited for");
        if wanted(&line) {
            return line;
        }
    }
}

fn interrupt(child: &Child) {
    let status = Command::new("kill")
        .args(["-s", "INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

fn streams(child: &mut Child) -> (ChildStdout, ChildStderr) {
    (child.stdout.take().unwrap(), child.stderr.take().unwrap())
}

/// `cargo studies scaling`: after its first row, SIGINT stops the study; the
/// rows printed stay and it says it was interrupted.
#[test]
fn an_interrupted_scaling_study_keeps_its_rows_and_exits_130() {
    let mut child = studies(&["scaling", "--quick"]);
    let (out, err) = streams(&mut child);
    let (out, err) = (lines(out), lines(err));
    let first = wait_for(&out, |l| l.trim_start().starts_with("4 "));
    interrupt(&child);
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "{status:?}");
    let rest: Vec<String> = out.iter().collect();
    let said: Vec<String> = err.iter().collect();
    assert!(first.contains("step/elem"), "{first}");
    assert!(
        said.iter().any(|l| l.contains("interrupted")),
        "{said:?} {rest:?}"
    );
}

/// `cargo studies work-precision --problem free-vibration`: after the first
/// case, SIGINT stops the case running at a step boundary and skips the
/// rest; the CSV of the cases is written and says so.
#[test]
fn an_interrupted_free_vibration_study_writes_what_ran() {
    let dir = std::env::temp_dir().join(format!("studies-signals-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out_arg = dir.display().to_string();
    let mut child = studies(&[
        "work-precision",
        "--quick",
        "--problem",
        "free-vibration",
        "--out",
        &out_arg,
    ]);
    let (out, err) = streams(&mut child);
    let (_out, err) = (lines(out), lines(err));
    // A case line: two spaces, the case, its wall time in seconds.
    wait_for(&err, |l| l.starts_with("  ") && l.contains(" s  "));
    interrupt(&child);
    let status = child.wait().unwrap();
    let said: Vec<String> = err.iter().collect();
    assert_eq!(status.code(), Some(130), "{said:?}");
    let csv = std::fs::read_to_string(dir.join("free-vibration").join("work-precision.csv"))
        .unwrap_or_else(|e| panic!("{e}: {said:?}"));
    assert!(
        csv.lines().skip(1).any(|l| l.contains("interrupted")),
        "{csv}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
