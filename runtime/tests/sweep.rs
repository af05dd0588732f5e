//! `flexbeam run` over several scenes and a `--sweep` grid: one folder per
//! run, the runs spread over worker threads, a failing run reported
//! without stopping the others, and the table of the runs.

mod common;

use common::{flexbeam, read_summary as summary};
use flexbeam_tests::support::temp_dir;

#[test]
fn two_scenes_times_two_steps_run_in_four_folders() {
    let out = temp_dir("sweep-grid");
    let output = flexbeam()
        .args([
            "run",
            "scenes/kane-spin-up.toml",
            "scenes/telescopic-arm-deploy.toml",
            "--set",
            "solver.t_end=0.2",
            "--sweep",
            "solver.dt=2e-3,1e-3",
            "--jobs",
            "2",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    for (scene, title_part) in [
        ("kane-spin-up", "Kane"),
        ("telescopic-arm-deploy", "Telescopic"),
    ] {
        for (dt, steps) in [("2e-3", 100), ("1e-3", 200)] {
            let dir = out.join(scene).join(format!("solver.dt={dt}"));
            let s = summary(&dir);
            assert_eq!(s["outcome"]["status"], "completed", "{}", dir.display());
            assert_eq!(s["solver"]["dt"].as_f64(), dt.parse::<f64>().ok());
            assert_eq!(s["solver"]["t_end"].as_f64(), Some(0.2));
            assert_eq!(s["steps"].as_u64(), Some(steps), "{}", dir.display());
            assert!(s["title"].as_str().unwrap().contains(title_part));
            let rows = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
            assert_eq!(rows.lines().count(), 22, "header and t = 0, 0.01, …, 0.2");
        }
    }
    let table = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let lines: Vec<&str> = table.lines().collect();
    assert_eq!(lines.len(), 5, "{table}");
    assert!(lines[0].starts_with("scene,swept,out_dir,outcome,steps"));
    // The order of the grid: scenes as given, the swept values as listed.
    assert!(lines[1].contains("kane-spin-up.toml,solver.dt=2e-3,"));
    assert!(lines[2].contains("kane-spin-up.toml,solver.dt=1e-3,"));
    assert!(lines[3].contains("telescopic-arm-deploy.toml,solver.dt=2e-3,"));
    assert!(lines[4].contains("completed,200,"));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_failing_run_is_reported_and_the_others_complete() {
    let out = temp_dir("sweep-failure");
    // The third-order truncation loses stability within two seconds of
    // the spin-up (scenes/kane-spin-up.toml); order 4 stays bounded.
    let output = flexbeam()
        .args([
            "run",
            "scenes/kane-spin-up.toml",
            "--set",
            "solver.t_end=4.0",
            "--sweep",
            "model.order=3,4",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(
        output.status.code(),
        Some(3),
        "a failed simulation: status 3"
    );
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stdout.contains("1 of 2 runs completed"), "{stdout}");
    assert!(stderr.contains("model.order=3: failed at t = "), "{stderr}");
    assert_eq!(
        summary(&out.join("kane-spin-up/model.order=4"))["outcome"]["status"],
        "completed"
    );
    assert_eq!(
        summary(&out.join("kane-spin-up/model.order=3"))["outcome"]["status"],
        "failed"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn an_invalid_value_fails_its_run_alone_and_names_the_key() {
    let out = temp_dir("sweep-invalid");
    let output = flexbeam()
        .args([
            "run",
            "scenes/kane-spin-up.toml",
            "--set",
            "solver.t_end=0.1",
            "--sweep",
            "solver.dt=-1,1e-3",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(
        output.status.code(),
        Some(1),
        "a run not carried out: status 1"
    );
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stdout.contains("error: "), "{stdout}");
    assert!(stderr.contains("solver.dt"), "{stderr}");
    assert!(
        stderr.contains("1 of 2 runs could not be carried out"),
        "{stderr}"
    );
    assert_eq!(
        summary(&out.join("kane-spin-up/solver.dt=1e-3"))["outcome"]["status"],
        "completed"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_malformed_sweep_is_refused_before_any_run() {
    let out = temp_dir("sweep-malformed");
    for (sweep, expected) in [
        (
            "solver.dt",
            "--sweep solver.dt: expected `key=value,value,...`",
        ),
        ("solver.dt=1e-3,,5e-4", "a swept value is empty"),
    ] {
        let output = flexbeam()
            .args(["run", "scenes/kane-spin-up.toml", "--sweep", sweep, "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(output.status.code(), Some(1));
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(expected), "{sweep}: {stderr}");
        assert!(!out.join("sweep.csv").exists(), "nothing is written");
        assert!(!out.join("kane-spin-up").exists(), "nothing is run");
    }
}

#[test]
fn one_scene_without_a_sweep_runs_as_before_into_its_folder() {
    let out = temp_dir("sweep-single");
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
    assert_eq!(summary(&out)["outcome"]["status"], "completed");
    assert!(!out.join("sweep.csv").exists());
    let _ = std::fs::remove_dir_all(&out);
}
