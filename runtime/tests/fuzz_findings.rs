//! Regressions of what the scene fuzzer (tests/tests/fuzz.rs in
//! flexbeam-tests) found: each a scene that once panicked, hung or was
//! refused without saying where, now refused with its place or run.

use flexbeam::scene::Scene;
use flexbeam_tests::support::{scene_path, temp_dir};
use std::path::Path;

/// The error of a scene file written into `dir`, which must be refused.
fn refusal(dir: &Path, text: &[u8]) -> String {
    let path = dir.join("scene.toml");
    std::fs::write(&path, text).unwrap();
    match Scene::from_file(&path).and_then(|s| s.to_model()) {
        Ok(_) => panic!("accepted: {}", String::from_utf8_lossy(text)),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_byte_that_is_not_utf8_is_located() {
    let dir = temp_dir("finding-utf8");
    let mut text = std::fs::read(scene_path("beck-column.toml")).unwrap();
    // Into `title = "Beck's column…"` (line 19), after `title = "`.
    let at = text.windows(9).position(|w| w == b"title = \"").unwrap() + 9;
    text.insert(at, 0xff);
    let e = refusal(&dir, &text);
    let expected = format!("{}:19:10: ", dir.join("scene.toml").display());
    assert!(e.starts_with(&expected), "{e}");
    assert!(e.contains("0xff") && e.contains("UTF-8"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_element_count_beyond_the_limit_is_refused_not_allocated() {
    let dir = temp_dir("finding-elements");
    let text = std::fs::read_to_string(scene_path("rotatory-maneuver.toml")).unwrap();
    for count in ["1287796742239985672", "100001", "0"] {
        let e = refusal(
            &dir,
            text.replace("elements = 8", &format!("elements = {count}"))
                .as_bytes(),
        );
        assert!(
            e.contains(&format!("`segment[0].elements` = {count} is not allowed"))
                && e.contains("from 1 to 100000"),
            "{e}"
        );
    }
    let most = text.replace(
        "elements = 8",
        &format!("elements = {}", flexbeam::scene::MAX_ELEMENTS),
    );
    let path = dir.join("most.toml");
    std::fs::write(&path, most).unwrap();
    assert!(Scene::from_file(&path).and_then(|s| s.to_model()).is_ok());
    let _ = std::fs::remove_dir_all(&dir);
}
