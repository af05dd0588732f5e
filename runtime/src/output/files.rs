//! Files put in place whole: the one atomic writer (a temporary file next
//! to the target, renamed over it) that every output file but the streamed
//! time series goes through, and the JSON and CSV tables written with it.
//! Nothing here knows what a file holds.

use super::{OutputError, SUMMARY_FILE};
use std::ffi::OsString;
use std::fs::{self, File};
use std::io::{self, Write as _};
use std::path::{Path, PathBuf};

pub(super) fn io_error(path: &Path) -> impl FnOnce(io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// `path` with `suffix` appended to its file name (`a/b.json` + `.tmp` is
/// `a/b.json.tmp`); unlike `Path::with_extension` it keeps dots in the stem.
pub(super) fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    let mut name = OsString::from(path.as_os_str());
    name.push(suffix);
    PathBuf::from(name)
}

/// Creates the folder holding `path`, and its parents, if missing.
pub(super) fn ensure_parent(path: &Path) -> Result<(), OutputError> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => fs::create_dir_all(dir).map_err(io_error(dir)),
        _ => Ok(()),
    }
}

/// Puts a file at `path` atomically: `write` creates it under the temporary
/// name `tmp` (next to `path`), which is then renamed over `path`. A reader
/// sees the previous file or the new one, never a partial one; if `write` or
/// the rename fails, `tmp` is removed. Creates the parent folder if needed.
pub(super) fn replace_atomically(
    path: &Path,
    tmp: &Path,
    write: impl FnOnce(&Path) -> Result<(), OutputError>,
) -> Result<(), OutputError> {
    ensure_parent(path)?;
    if let Err(error) = write(tmp) {
        let _ = fs::remove_file(tmp);
        return Err(error);
    }
    fs::rename(tmp, path).map_err(|source| {
        let _ = fs::remove_file(tmp);
        OutputError::Io {
            path: path.to_path_buf(),
            source,
        }
    })
}

/// Writes `bytes` to `path` atomically: to `path.tmp` first, synced to
/// disk, then renamed over `path` (see the module's rules). Creates the
/// parent folder if needed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    replace_atomically(path, &with_suffix(path, ".tmp"), |tmp| {
        File::create(tmp)
            .and_then(|mut file| {
                file.write_all(bytes)?;
                file.sync_all()
            })
            .map_err(io_error(tmp))
    })
}

/// Writes `value` as pretty JSON (with a final newline) to `path`,
/// atomically ([`write_atomic`]).
pub fn write_json_atomic<T: serde::Serialize + ?Sized>(
    path: &Path,
    value: &T,
) -> Result<(), OutputError> {
    let mut text = serde_json::to_string_pretty(value).map_err(|source| OutputError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    text.push('\n');
    write_atomic(path, text.as_bytes())
}

/// Writes `dir/summary.json` atomically (see [`write_json_atomic`]) and
/// returns its path.
pub fn write_summary(dir: &Path, summary: &serde_json::Value) -> Result<PathBuf, OutputError> {
    let path = dir.join(SUMMARY_FILE);
    write_json_atomic(&path, summary)?;
    Ok(path)
}

/// Writes a CSV table to `path` atomically ([`write_atomic`]): `records`
/// are its lines, the header first, all of the same length. Fields are
/// quoted only where CSV needs it; callers format numbers (with
/// [`format_number`](super::format_number) for exact round trips).
pub fn write_csv_atomic<R>(
    path: &Path,
    records: impl IntoIterator<Item = R>,
) -> Result<(), OutputError>
where
    R: IntoIterator,
    R::Item: AsRef<[u8]>,
{
    let csv_error = |source| OutputError::Csv {
        path: path.to_path_buf(),
        source,
    };
    let mut table = csv::Writer::from_writer(Vec::new());
    for record in records {
        table.write_record(record).map_err(csv_error)?;
    }
    let bytes = table
        .into_inner()
        .map_err(|e| csv_error(csv::Error::from(e.into_error())))?;
    write_atomic(path, &bytes)
}

/// Every file a flexbeam command writes into its output folder: `run`'s
/// time series, columns, summary and tip plots, `static`'s load path,
/// summary and plots, `modes`' tables and state space, `campbell`'s table,
/// summary and diagram, and `compare`'s combined plot.
pub const KNOWN_FILES: &[&str] = &[
    "timeseries.csv",
    "columns.json",
    "summary.json",
    "tip.png",
    "tip.svg",
    "static.csv",
    "static.json",
    "static.png",
    "static.svg",
    "static_axis.png",
    "static_axis.svg",
    "modes.csv",
    "modes.json",
    "statespace.json",
    "campbell.csv",
    "campbell.json",
    "campbell.png",
    "campbell.svg",
    "orders.png",
    "orders.svg",
];

/// The temporary names the atomic writers use for `name`: `name.tmp`, and
/// `stem.tmp.png` / `stem.tmp.svg` for a plot.
fn temporary_names(name: &str) -> Vec<String> {
    let mut names = vec![format!("{name}.tmp")];
    for ext in [".png", ".svg"] {
        if let Some(stem) = name.strip_suffix(ext) {
            names.push(format!("{stem}.tmp{ext}"));
        }
    }
    names
}

/// Removes from `dir` every file of [`KNOWN_FILES`] and their temporary
/// files left by an interrupted write, so that what a command writes next
/// is not mixed with an earlier run's results. Only regular files of those
/// names go (not folders, nor any other file); a missing `dir` is fine.
/// Returns the files removed.
///
/// # Errors
/// [`OutputError::Io`] naming the file that could not be removed.
pub fn remove_known_files(dir: &Path) -> Result<Vec<PathBuf>, OutputError> {
    let mut removed = Vec::new();
    for name in KNOWN_FILES {
        let mut names = vec![(*name).to_owned()];
        names.extend(temporary_names(name));
        for name in names {
            let path = dir.join(name);
            match fs::symlink_metadata(&path) {
                Ok(meta) if meta.is_file() => {
                    fs::remove_file(&path).map_err(io_error(&path))?;
                    removed.push(path);
                }
                _ => {}
            }
        }
    }
    Ok(removed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::testing::TempDir;

    #[test]
    fn summary_is_written_atomically_and_leaves_no_tmp() {
        let dir = TempDir::new("summary");
        let first = serde_json::json!({"steps": 10, "ok": true});
        let second = serde_json::json!({"steps": 20, "max_tip_v": 1.25e-3, "name": "x"});
        let path = write_summary(&dir.0, &first).unwrap();
        let path2 = write_summary(&dir.0, &second).unwrap();
        assert_eq!(path, path2);
        assert_eq!(path, dir.0.join(SUMMARY_FILE));
        let text = fs::read_to_string(&path).unwrap();
        assert!(text.contains("\n  \"steps\": 20"), "not pretty: {text}");
        let back: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(back, second);
        assert!(!dir.0.join("summary.json.tmp").exists());
        let names: Vec<_> = fs::read_dir(&dir.0)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, [OsString::from(SUMMARY_FILE)]);
    }

    /// A summary's numbers read back as the numbers written, to the last
    /// bit (serde_json's `float_roundtrip`; its default parser reads
    /// 0.40011549257722323, a maximum of the Kane spin-up, one ulp low).
    #[test]
    fn summary_numbers_read_back_exactly() {
        let dir = TempDir::new("exact");
        let values: [f64; 5] = [0.40011549257722323, 0.1, 1.0 / 3.0, 6.02214076e23, 5e-324];
        let path = write_summary(&dir.0, &serde_json::json!({ "values": values })).unwrap();
        let back: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(path).unwrap()).unwrap();
        for (i, x) in values.iter().enumerate() {
            let read = back["values"][i].as_f64().unwrap();
            assert_eq!(read.to_bits(), x.to_bits(), "{x:e} read back as {read:e}");
        }
    }

    #[test]
    fn removing_known_files_keeps_every_other_file() {
        let dir = TempDir::new("known");
        for name in [
            "summary.json",
            "modes.json",
            "tip.tmp.png",
            "statespace.json.tmp",
        ] {
            fs::write(dir.0.join(name), b"old").unwrap();
        }
        fs::write(dir.0.join("notes.txt"), b"mine").unwrap();
        fs::write(dir.0.join("summary.json.bak"), b"mine").unwrap();
        fs::create_dir(dir.0.join("tip.png")).unwrap();
        let mut removed = remove_known_files(&dir.0).unwrap();
        removed.sort();
        let mut expected: Vec<PathBuf> = [
            "modes.json",
            "statespace.json.tmp",
            "summary.json",
            "tip.tmp.png",
        ]
        .iter()
        .map(|n| dir.0.join(n))
        .collect();
        expected.sort();
        assert_eq!(removed, expected);
        let mut left: Vec<_> = fs::read_dir(&dir.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        left.sort();
        assert_eq!(left, ["notes.txt", "summary.json.bak", "tip.png"]);
        assert!(
            remove_known_files(&dir.0.join("missing"))
                .unwrap()
                .is_empty()
        );
    }

    #[test]
    fn a_failed_write_keeps_the_previous_file_and_no_tmp() {
        let dir = TempDir::new("atomic");
        let path = dir.0.join("table.csv");
        write_atomic(&path, b"a,b\n1,2\n").unwrap();
        let failed = replace_atomically(&path, &with_suffix(&path, ".tmp"), |tmp| {
            fs::write(tmp, b"half").map_err(io_error(tmp))?;
            Err(OutputError::Plot {
                path: path.clone(),
                message: "drawing failed".into(),
            })
        });
        assert!(matches!(failed, Err(OutputError::Plot { .. })));
        assert_eq!(fs::read(&path).unwrap(), b"a,b\n1,2\n");
        assert!(!dir.0.join("table.csv.tmp").exists());
    }

    #[test]
    fn csv_tables_quote_only_where_needed_and_keep_their_shape() {
        let dir = TempDir::new("table");
        let path = dir.0.join("sub/modes.csv");
        let rows = [
            vec!["index", "kind", "note"],
            vec!["1", "in-plane", ""],
            vec!["2", "axial", "a, b"],
        ];
        write_csv_atomic(&path, rows).unwrap();
        assert_eq!(
            fs::read_to_string(&path).unwrap(),
            "index,kind,note\n1,in-plane,\n2,axial,\"a, b\"\n"
        );
        let ragged = write_csv_atomic(&path, [vec!["a", "b"], vec!["1"]]);
        assert!(matches!(ragged, Err(OutputError::Csv { .. })), "{ragged:?}");
    }
}
