//! The stress scenes of `cargo studies stress` (docs/stress.md) in their
//! reduced versions ([`Length::Reduced`], seconds in all): each either
//! completes or stops with a located reason (the time, the step and what
//! to try), and its files are whole: every CSV row with as many numbers as
//! the header and as many rows as the summary's `records`, `summary.json`
//! valid with an outcome status.

use flexbeam::range_watch::RunWarningKind;
use flexbeam::simulate::Outcome;
use flexbeam_tests::stress::{Length, cases, check_files, run};
use flexbeam_tests::support::{temp_dir, workspace_root};

#[test]
fn the_reduced_stress_scenes_complete_or_stop_with_a_located_reason() {
    let out = temp_dir("stress-reduced");
    let all = cases(Length::Reduced);
    assert_eq!(all.len(), 9, "every scene of docs/stress.md");
    for case in &all {
        let dir = out.join(case.name);
        let ran = run(case, &workspace_root(), &out, &dir, &|| false).unwrap();
        let report = ran
            .report
            .unwrap_or_else(|e| panic!("{}: refused: {e}", case.name));
        // What `cargo studies stress` would show, for --nocapture.
        eprintln!(
            "{}: {:?} after {} steps, {:.2} s",
            case.name, report.result.outcome, report.result.counters.steps, ran.wall_time
        );
        match &report.result.outcome {
            Outcome::Completed => {}
            Outcome::Failed { time, failure } => {
                let reason = failure.to_string();
                // Located: the step's time in the reason, and a remedy.
                assert!(
                    reason.contains(&format!("t = {time} s")) && reason.contains("try "),
                    "{}: {reason}",
                    case.name
                );
            }
            other => panic!("{}: {other:?}", case.name),
        }
        check_files(&dir, &ran.summary).unwrap_or_else(|e| panic!("{}: {e}", case.name));
        assert_eq!(
            ran.summary["records"].as_u64(),
            Some(report.result.records),
            "{}",
            case.name
        );
        // What each stresses is met: the linear model above its critical
        // spin grows past the beam's length within the reduced run, and
        // the 1024 elements are there.
        match case.name {
            "spin-3x-linear" => assert!(
                report
                    .result
                    .warnings
                    .iter()
                    .any(|w| w.kind == RunWarningKind::UnboundedGrowth),
                "{:?}",
                report.result.warnings
            ),
            "elements-1024" => assert!(report.result.unknowns > 4000),
            _ => {}
        }
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// A broken row or a records count that disagrees is found.
#[test]
fn the_file_check_finds_a_cut_row_and_a_wrong_count() {
    let dir = temp_dir("stress-check");
    let summary = serde_json::json!({"outcome": {"status": "completed"}, "records": 2});
    std::fs::write(dir.join("timeseries.csv"), "t,a\n0,1\n0.1,2\n").unwrap();
    assert_eq!(check_files(&dir, &summary), Ok(()));
    std::fs::write(dir.join("timeseries.csv"), "t,a\n0,1\n0.1,").unwrap();
    assert!(
        check_files(&dir, &summary)
            .unwrap_err()
            .contains("not whole")
    );
    std::fs::write(dir.join("timeseries.csv"), "t,a\n0,1\n").unwrap();
    assert!(
        check_files(&dir, &summary)
            .unwrap_err()
            .contains("1 CSV rows")
    );
    let _ = std::fs::remove_dir_all(&dir);
}
