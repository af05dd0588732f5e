//! The committed generated crate against the generator, from one
//! generation shared by the tests of this file: every file of generated/
//! must be exactly what the generator writes now (the check of `cargo xtask
//! regenerate --check`, so a stale generated/ fails CI), and the readable
//! equations are reviewed as snapshots: every term the generator emits is
//! rendered into generated/equations/<module>.snap, and those committed
//! files are this test's insta snapshots (one copy, written by `cargo xtask
//! regenerate` in insta's format). Any change to the equations fails here
//! and shows up as a reviewable diff (`cargo insta review`); with `CI=true`
//! insta writes nothing and the test fails.

use flexbeam_codegen::GeneratedFile;
use flexbeam_codegen::write::equations::{SNAPSHOT_SOURCE, snapshot_rendering};
use std::sync::OnceLock;

/// The generator's files, generated once for the tests of this file (a
/// generation takes most of a minute).
fn generated() -> &'static [GeneratedFile] {
    static FILES: OnceLock<Vec<GeneratedFile>> = OnceLock::new();
    FILES.get_or_init(|| flexbeam_codegen::generate().expect("generation succeeds"))
}

#[test]
fn committed_generated_files_match_the_generator() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap();
    let files = generated();
    let stale = flexbeam_codegen::stale_files(root, files);
    let orphans = flexbeam_codegen::orphan_files(root, files);
    assert!(
        stale.is_empty() && orphans.is_empty(),
        "generated/ is stale, run `cargo xtask regenerate`; differs: {stale:?}, not generated any more: {orphans:?}"
    );
}

#[test]
fn generated_equations_are_reviewed() {
    let files = generated();
    let mut settings = insta::Settings::clone_current();
    // Relative to this file: the committed equation files are the snapshots.
    settings.set_snapshot_path("../../generated/equations");
    settings.set_prepend_module_to_snapshot(false);
    settings.set_omit_expression(true);
    let mut count = 0;
    settings.bind(|| {
        for f in files
            .iter()
            .filter(|f| f.path.starts_with("generated/equations/"))
        {
            let name = f
                .path
                .strip_prefix("generated/equations/")
                .and_then(|p| p.strip_suffix(".snap"))
                .unwrap_or_else(|| panic!("{} is not a snapshot file", f.path));
            let rendering = snapshot_rendering(&f.contents)
                .unwrap_or_else(|| panic!("{} is not in insta's snapshot format", f.path));
            insta::assert_snapshot!(name, rendering);
            count += 1;
        }
    });
    assert_eq!(
        count, 7,
        "one equations file per element module, and the measures exact in rotation"
    );
}

/// The equation files are written as insta writes an accepted snapshot of
/// this test, so accepting a review and regenerating give the same bytes.
#[test]
fn equation_files_are_in_the_snapshot_format_of_this_test() {
    assert_eq!(SNAPSHOT_SOURCE, file!());
    for f in generated()
        .iter()
        .filter(|f| f.path.starts_with("generated/equations/"))
    {
        let rendering = snapshot_rendering(&f.contents).expect("a snapshot file");
        assert!(!rendering.ends_with(char::is_whitespace), "{}", f.path);
        assert!(rendering.contains("<!-- @generated"), "{}", f.path);
    }
}

/// Every generated file says it is generated. (The generation is
/// deterministic: `committed_generated_files_match_the_generator` compares
/// this process's generation with files an earlier process wrote, so
/// output that depended on hash order or on anything of the run fails it;
/// the generator runs once per test run.)
#[test]
fn every_generated_file_carries_the_notice() {
    for f in generated() {
        let text = snapshot_rendering(&f.contents).unwrap_or(&f.contents);
        assert!(
            text.starts_with(flexbeam_codegen::write::NOTICE)
                || text.starts_with("<!-- @generated"),
            "{} lacks the generated notice",
            f.path
        );
    }
}
