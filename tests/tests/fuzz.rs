//! A property-based fuzzer of scene files and their table files: every
//! shipped scene, every TOML example of the README and docs/scenes.md and a
//! few scenes that read tables, mutated (values of the wrong type, sign or
//! size, NaN and infinities, lines removed or repeated, unknown keys,
//! Unicode, sections swapped, files truncated or emptied; table rows
//! broken the same ways) and then checked and run in-process the way
//! `flexbeam check` and `flexbeam run` do it.
//!
//! A case may also carry `--set key=value` overrides, as typed on the
//! command line: keys of the scene format ([`SCHEMA`], array indices in
//! both spellings), misspelt ones and arbitrary text; values of the wrong
//! type, NaN and infinities, huge and tiny numbers, empty and Unicode
//! text.
//!
//! Each case must end in one of two ways: the scene is refused with an
//! error that is located (it starts with the scene file and a line, or
//! names the key or the table file and line; an error of an override
//! starts with `--set` and the override, naming its key), or it is accepted, its
//! warnings and plan are built, and a short run (at most [`MAX_ATTEMPTS`]
//! step attempts, then interrupted) writes its summary and plots, with
//! finite extremes unless it reports a failure. A panic anywhere, or a case
//! that takes longer than [`CASE_LIMIT`], fails the property.
//!
//! The default suite runs [`DEFAULT_CASES`] cases; the campaign is
//! `FLEXBEAM_FUZZ_CASES=20000 cargo test -p flexbeam-tests --test fuzz --
//! --ignored --nocapture` (it prints the cases, time and verdicts).

use flexbeam::report::{RunOptions, run_scene_with};
use flexbeam::scene::{SCHEMA, Scene, split_override, warnings};
use flexbeam::simulate::Outcome;
use flexbeam_tests::examples;
use flexbeam_tests::support::{temp_dir, workspace_root};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use std::cell::Cell;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Cases of the default suite.
#[cfg(feature = "spatial")]
const DEFAULT_CASES: u32 = 500;
/// Step attempts of a run before it is interrupted.
const MAX_ATTEMPTS: usize = 40;
/// Wall time after which a run is interrupted at its next step attempt.
const RUN_BUDGET: Duration = Duration::from_secs(3);
/// Wall time of a case (check and run) beyond which it is a hang.
const CASE_LIMIT: Duration = Duration::from_secs(60);

/// How a finding that is a hang starts.
const HANG: &str = "a hang";

/// A valid scene and the table files it reads.
#[derive(Clone, Debug)]
struct Seed {
    name: String,
    scene: String,
    tables: BTreeMap<String, String>,
}

/// The files of a case.
#[derive(Clone, Debug)]
struct Files {
    scene: Vec<u8>,
    tables: BTreeMap<String, String>,
    /// The `--set` arguments the scene is read with.
    overrides: Vec<String>,
}

/// Scenes that read tables, one per interpolation, each read by a length,
/// a spin and a load's scale.
fn table_seeds() -> Vec<Seed> {
    ["spline", "linear", "pchip"]
        .iter()
        .map(|interpolation| {
            let scene = format!(
                r#"title = "table-driven arm"
[model]
fields = "xy"
[[segment]]
length = 2.0
elements = 3
E = 7.0e10
rho = 2700.0
A = 1.5e-3
Iz = 1.7e-6
[[segment]]
elements = 3
E = 7.0e10
rho = 2700.0
A = 1.2e-3
Iz = 8.0e-7
[segment.length]
kind = "table"
file = "length.csv"
interpolation = "{interpolation}"
[motion.omega_z]
kind = "table"
file = "spin.csv"
interpolation = "{interpolation}"
[[load]]
at = "tip"
force = [0.0, 10.0, 0.0]
scale = {{ kind = "table", file = "scale.csv", interpolation = "{interpolation}" }}
[solver]
dt = 1e-3
t_end = 2.0
[output]
every = 0.01
"#
            );
            let tables = [
                ("length.csv", "t,value\n0,1.0\n0.5,1.0\n1.5,1.8\n2,1.8\n"),
                ("spin.csv", "# spin, rad/s\nt,omega\n0,0\n1,0.5\n2,1.0\n"),
                ("scale.csv", "0,0\n1,1\n2,1\n"),
            ]
            .iter()
            .map(|(name, text)| ((*name).to_owned(), (*text).to_owned()))
            .collect();
            Seed {
                name: format!("tables ({interpolation})"),
                scene,
                tables,
            }
        })
        .collect()
}

/// Every shipped scene, every docs example completed
/// ([`examples::complete`]), and the
/// [`table_seeds`].
fn seeds() -> Vec<Seed> {
    let root = workspace_root();
    let mut seeds = Vec::new();
    let mut shipped: Vec<PathBuf> = std::fs::read_dir(root.join("scenes"))
        .expect("scenes/ is readable")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    shipped.sort();
    for path in shipped {
        seeds.push(Seed {
            name: path.display().to_string(),
            scene: std::fs::read_to_string(&path).expect("a shipped scene is readable"),
            tables: BTreeMap::new(),
        });
    }
    for doc in ["README.md", "docs/scenes.md"] {
        let text = std::fs::read_to_string(root.join(doc)).expect("the docs are readable");
        for (k, (_, block)) in examples::toml_blocks(&text).into_iter().enumerate() {
            let example = examples::complete(&block).expect("a docs example is TOML");
            seeds.push(Seed {
                name: format!("{doc}, example {}", k + 1),
                scene: example.scene,
                tables: example
                    .tables
                    .into_iter()
                    .map(|f| (f, examples::TABLE.to_owned()))
                    .collect(),
            });
        }
    }
    seeds.extend(table_seeds());
    seeds
}

/// A value written in place of another.
#[derive(Clone, Debug)]
enum Replacement {
    /// TOML text as is.
    Text(&'static str),
    /// The number that was there times a factor (the text as is when it
    /// was no number).
    Scaled(f64),
    /// Any float, printed as TOML prints it (`nan`, `inf`, exponents).
    Float(f64),
    /// Any integer.
    Integer(i64),
    /// A string of arbitrary characters.
    String(String),
}

/// An index into whatever there is to pick from: a line, a character, a
/// section, a seed (taken modulo their number, so that it shrinks to the
/// first).
type Index = usize;

/// One change to a scene or a table file. The indices pick a line, a
/// character or a section among those there are.
#[derive(Clone, Debug)]
enum Mutation {
    /// The value of a `key = value` line replaced.
    Value(Index, Replacement),
    /// A line removed (a key missing, a header lost).
    DeleteLine(Index),
    /// A line repeated (a key or a table given twice).
    DuplicateLine(Index),
    /// Two lines swapped.
    SwapLines(Index, Index),
    /// Two sections (from one `[header]` to the next) swapped.
    SwapSections(Index, Index),
    /// A key the format does not have, after a line.
    UnknownKey(Index, String),
    /// The key of a `key = value` line misspelt (two letters swapped).
    Misspell(Index),
    /// Arbitrary characters inserted at a character.
    Insert(Index, String),
    /// The text cut at a character.
    Truncate(Index),
    /// Nothing left.
    Empty,
}

/// A case: a seed, changes to its scene and changes to one of its tables,
/// and perhaps a byte that is not UTF-8 written into the scene at a
/// character.
#[derive(Clone, Debug)]
struct Case {
    seed: Index,
    scene: Vec<Mutation>,
    table: Index,
    table_mutations: Vec<Mutation>,
    bad_byte: Option<Index>,
    /// `--set` arguments, as typed.
    overrides: Vec<String>,
}

/// TOML values written in place of others: wrong types, NaN and
/// infinities, extremes of the number types, empty and Unicode strings,
/// profiles with bad parameters.
const TEXTS: &[&str] = &[
    "nan",
    "-nan",
    "inf",
    "-inf",
    "0",
    "0.0",
    "-0.0",
    "-1",
    "-1.0",
    "1e308",
    "-1e308",
    "1e-308",
    "5e-324",
    "1e-12",
    "1e12",
    "9223372036854775807",
    "-9223372036854775808",
    "4294967297",
    "\"\"",
    "\"ünïcødé ☃ 日本\"",
    "true",
    "[]",
    "[1.0, 2.0]",
    "[nan, inf, 1.0]",
    "[1.0, 2.0, 3.0, 4.0]",
    "{}",
    "{ kind = \"table\", file = \"missing.csv\" }",
    "{ kind = \"table\", file = \"\" }",
    "{ kind = \"table\", file = \"/\" }",
    "{ kind = \"sine\", amplitude = 1e300, frequency = 1e300 }",
    "{ kind = \"spin-up\", final = 1e200, duration = 1e-300 }",
    "{ kind = \"smooth-step\", from = 1.0, to = -1.0, start = 0.0, duration = 1.0 }",
    "{ kind = \"smooth-step\", from = 1.0, to = 1e-9, start = 0.0, duration = 1e-9 }",
    "{ kind = \"constant\", value = nan }",
    "{ kind = \"tabel\" }",
    "1979-05-27T07:32:00Z",
    "\"tip\"",
    "\"static\"",
    "\"rk45\"",
    "\"radau5\"",
    "\"xyz\"",
    "\"plain\"",
    "\"second-order\"",
];

fn replacement() -> impl Strategy<Value = Replacement> {
    prop_oneof![
        4 => prop::sample::select(TEXTS).prop_map(Replacement::Text),
        2 => prop::sample::select(&[1e9, 1e-9, -1.0, 1e3, 1e-3, 1e300, 1e-300, 0.0, 2.0, 0.5][..])
            .prop_map(Replacement::Scaled),
        1 => any::<f64>().prop_map(Replacement::Float),
        1 => any::<i64>().prop_map(Replacement::Integer),
        1 => "\\PC{0,12}".prop_map(Replacement::String),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        6 => (any::<Index>(), replacement()).prop_map(|(i, r)| Mutation::Value(i, r)),
        2 => any::<Index>().prop_map(Mutation::DeleteLine),
        2 => any::<Index>().prop_map(Mutation::DuplicateLine),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::SwapSections(a, b)),
        1 => (any::<Index>(), "[a-z_]{1,10}|\"\\PC{1,6}\"")
            .prop_map(|(i, k)| Mutation::UnknownKey(i, k)),
        1 => any::<Index>().prop_map(Mutation::Misspell),
        1 => (any::<Index>(), "\\PC{1,6}|[\\[\\]{}=,\"#.\\n]{1,3}")
            .prop_map(|(i, s)| Mutation::Insert(i, s)),
        1 => any::<Index>().prop_map(Mutation::Truncate),
        1 => Just(Mutation::Empty),
    ]
}

/// The keys of the scene format, `[k]` filled with an index from 0 to 2
/// in either spelling (`segment.1.E`, `segment[1].E`).
fn schema_key() -> impl Strategy<Value = String> {
    let paths: Vec<&'static str> = SCHEMA.iter().map(|(path, _)| *path).collect();
    (prop::sample::select(paths), 0..3usize, any::<bool>()).prop_map(|(path, k, dotted)| {
        let index = if dotted {
            format!(".{k}")
        } else {
            format!("[{k}]")
        };
        path.replace("[k]", &index)
    })
}

/// Keys a user may type: the scene format's, misspelt ones (two
/// neighbouring characters swapped), malformed paths and arbitrary text.
fn override_key() -> impl Strategy<Value = String> {
    let malformed: &[&str] = &[
        "",
        " ",
        ".",
        "solver.",
        ".dt",
        "solver..dt",
        "segment.9.E",
        "segment.-1.E",
        "segment[x].E",
        "segment.99999999999999999999.E",
        "solver.dt.x",
        "title.x",
        "motion.omega_z.final.more",
        "SOLVER.DT",
        "sölver.dt",
    ];
    prop_oneof![
        6 => schema_key(),
        2 => (schema_key(), any::<Index>()).prop_map(|(key, at)| {
            let mut chars: Vec<char> = key.chars().collect();
            if chars.len() > 1 {
                let at = at % (chars.len() - 1);
                chars.swap(at, at + 1);
            }
            chars.into_iter().collect()
        }),
        1 => prop::sample::select(malformed).prop_map(str::to_owned),
        1 => "\\PC{0,10}",
    ]
}

/// Values a user may type after `=`: TOML values of every kind
/// ([`TEXTS`]), any float or integer, text that is no TOML, and nothing.
fn override_value() -> impl Strategy<Value = String> {
    let raw: &[&str] = &[
        "",
        " ",
        "=",
        "1=2",
        "rk45",
        "1e400",
        "-1e400",
        "0x10",
        "1_000",
        "[",
        "{",
        "\"unterminated",
        "1,2",
        "NaN",
        "Infinity",
        "∞",
    ];
    prop_oneof![
        4 => prop::sample::select(TEXTS).prop_map(str::to_owned),
        2 => any::<f64>().prop_map(toml_float),
        1 => any::<i64>().prop_map(|n| n.to_string()),
        1 => prop::sample::select(raw).prop_map(str::to_owned),
        1 => "\\PC{0,12}",
    ]
}

/// A `--set` argument: `key=value`, now and then without the `=`.
fn override_argument() -> impl Strategy<Value = String> {
    prop_oneof![
        19 => (override_key(), override_value()).prop_map(|(k, v)| format!("{k}={v}")),
        1 => override_key(),
    ]
}

fn case() -> impl Strategy<Value = Case> {
    (
        any::<Index>(),
        prop::collection::vec(mutation(), 0..=3),
        any::<Index>(),
        prop::collection::vec(mutation(), 0..=2),
        prop::option::weighted(0.03, any::<Index>()),
        prop::collection::vec(override_argument(), 0..=2),
    )
        .prop_map(
            |(seed, scene, table, table_mutations, bad_byte, overrides)| Case {
                seed,
                scene,
                table,
                table_mutations,
                bad_byte,
                overrides,
            },
        )
}

/// A float as TOML writes it.
fn toml_float(x: f64) -> String {
    if x.is_nan() {
        "nan".to_owned()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.to_owned()
    } else {
        format!("{x:e}")
    }
}

impl Replacement {
    fn text(&self, old: &str) -> String {
        match self {
            Replacement::Text(t) => (*t).to_owned(),
            Replacement::Scaled(factor) => match old.trim().parse::<f64>() {
                Ok(x) => toml_float(x * factor),
                Err(_) => old.to_owned(),
            },
            Replacement::Float(x) => toml_float(*x),
            Replacement::Integer(n) => n.to_string(),
            Replacement::String(s) => format!("{s:?}"),
        }
    }
}

/// The lines of `text` that hold `key = value` or `key,value` (a table
/// row): where a value can be replaced.
fn value_lines(lines: &[String]) -> Vec<usize> {
    (0..lines.len())
        .filter(|&k| {
            let l = lines[k].trim_start();
            !l.starts_with('#') && !l.starts_with('[') && (l.contains('=') || l.contains(','))
        })
        .collect()
}

/// The character offset `index` picks in `text`, as a byte offset.
fn char_boundary(text: &str, index: &Index) -> usize {
    let count = text.chars().count();
    text.char_indices()
        .nth(index % (count + 1))
        .map_or(text.len(), |(b, _)| b)
}

fn apply(text: &str, mutation: &Mutation) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let pick = |index: &Index, n: usize| (n > 0).then(|| index % n);
    match mutation {
        Mutation::Value(index, replacement) => {
            let candidates = value_lines(&lines);
            if let Some(k) = pick(index, candidates.len()) {
                let line = &mut lines[candidates[k]];
                // `key = value`, or the last field of a table row.
                let split = line.find('=').or_else(|| line.rfind(','));
                if let Some(at) = split {
                    let old = line[at + 1..].to_owned();
                    let new = replacement.text(&old);
                    line.replace_range(at + 1.., &format!(" {new}"));
                }
            }
        }
        Mutation::DeleteLine(index) => {
            if let Some(k) = pick(index, lines.len()) {
                lines.remove(k);
            }
        }
        Mutation::DuplicateLine(index) => {
            if let Some(k) = pick(index, lines.len()) {
                let line = lines[k].clone();
                lines.insert(k, line);
            }
        }
        Mutation::SwapLines(a, b) => {
            if let (Some(a), Some(b)) = (pick(a, lines.len()), pick(b, lines.len())) {
                lines.swap(a, b);
            }
        }
        Mutation::SwapSections(a, b) => {
            let mut sections: Vec<Vec<String>> = vec![Vec::new()];
            for line in lines.drain(..) {
                if line.trim_start().starts_with('[') {
                    sections.push(Vec::new());
                }
                sections.last_mut().expect("a section").push(line);
            }
            if let (Some(a), Some(b)) = (pick(a, sections.len()), pick(b, sections.len())) {
                sections.swap(a, b);
            }
            lines = sections.concat();
        }
        Mutation::UnknownKey(index, key) => {
            let k = pick(index, lines.len() + 1).unwrap_or(0);
            lines.insert(k, format!("{key} = 1.0"));
        }
        Mutation::Misspell(index) => {
            let candidates = value_lines(&lines);
            if let Some(k) = pick(index, candidates.len()) {
                let line = &mut lines[candidates[k]];
                let mut chars: Vec<char> = line.chars().collect();
                if let Some(eq) = chars.iter().position(|&c| c == '=')
                    && let Some(at) = chars[..eq].iter().rposition(|c| c.is_alphanumeric())
                    && at > 0
                {
                    chars.swap(at - 1, at);
                    *line = chars.into_iter().collect();
                }
            }
        }
        Mutation::Insert(index, inserted) => {
            let mut text = text.to_owned();
            text.insert_str(char_boundary(&text, index), inserted);
            return text;
        }
        Mutation::Truncate(index) => return text[..char_boundary(text, index)].to_owned(),
        Mutation::Empty => return String::new(),
    }
    let mut out = lines.join("\n");
    out.push('\n');
    out
}

/// What a case did, for the campaign's counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Verdict {
    /// Refused with a located error.
    Refused,
    /// Refused with the error of a `--set` override, naming it.
    OverrideRefused,
    /// Accepted; the run completed, was interrupted after its attempts, or
    /// reported its failure.
    Ran,
    /// Accepted, then the run refused it (a located error).
    RunRefused,
}

/// Whether an error message is located: it starts with the scene file
/// followed by a line (`scene.toml:12:3: …`), or with the file and names a
/// key in backticks or a table file's line.
fn located(message: &str, scene: &Path) -> bool {
    let file = scene.display().to_string();
    let Some(rest) = message.strip_prefix(&file) else {
        return false;
    };
    let line = rest
        .strip_prefix(':')
        .and_then(|r| r.chars().next())
        .is_some_and(|c| c.is_ascii_digit());
    line || rest.contains('`') || rest.contains(", line ")
}

/// Whether an error message is located ([`located`]) or is an override's
/// error: it starts with `--set` and one of the `overrides` as given, so it
/// names the key.
fn located_with(message: &str, scene: &Path, overrides: &[String]) -> bool {
    located(message, scene)
        || overrides.iter().any(|o| {
            message
                .strip_prefix("--set ")
                .and_then(|rest| rest.strip_prefix(o.as_str()))
                .is_some_and(|rest| rest.starts_with(':'))
        })
}

/// The verdict of a located refusal: an override's or the files'.
fn refusal(message: &str) -> Verdict {
    if message.starts_with("--set ") {
        Verdict::OverrideRefused
    } else {
        Verdict::Refused
    }
}

/// Checks and runs the scene at `path` with the `--set` arguments
/// `overrides` as `flexbeam check` and `flexbeam run` do, the run into
/// `out` and cut short. `Err` is a finding.
fn check_and_run(path: &Path, overrides: &[String], out: &Path) -> Result<Verdict, String> {
    let split: Result<Vec<(&str, &str)>, _> = overrides.iter().map(|o| split_override(o)).collect();
    let split = match split {
        Ok(split) => split,
        Err(e) => {
            let message = e.to_string();
            return if located_with(&message, path, overrides) {
                Ok(refusal(&message))
            } else {
                Err(format!("an unlocated error of an override: {message}"))
            };
        }
    };
    // The messages quote an override as `key=value`, both trimmed.
    let quoted: Vec<String> = overrides
        .iter()
        .cloned()
        .chain(split.iter().map(|(k, v)| format!("{k}={v}")))
        .collect();
    let overrides = &quoted;
    let model = match Scene::from_file_with_overrides(path, &split).and_then(|s| s.to_model()) {
        Ok(model) => model,
        Err(e) => {
            let message = e.to_string();
            return if located_with(&message, path, overrides) {
                Ok(refusal(&message))
            } else {
                Err(format!("an unlocated error: {message}"))
            };
        }
    };
    let _ = warnings(&model);
    let _ = flexbeam::report::plan(&model);
    let attempts = Cell::new(0usize);
    let start = Instant::now();
    let interrupted = || {
        attempts.set(attempts.get() + 1);
        attempts.get() > MAX_ATTEMPTS || start.elapsed() > RUN_BUDGET
    };
    let report = match run_scene_with(
        path,
        &split,
        out,
        RunOptions {
            progress: &mut |_, _| {},
            interrupted: &interrupted,
            warned: &mut |_| {},
            command_line: vec!["flexbeam".into(), "run".into()],
        },
    ) {
        Ok(report) => report,
        Err(e) => {
            let message = e.to_string();
            return if located_with(&message, path, overrides) {
                Ok(Verdict::RunRefused)
            } else {
                Err(format!("the run's error is unlocated: {message}"))
            };
        }
    };
    let r = &report.result;
    let e = r.extremes;
    let extremes = [
        e.max_abs_tip_v,
        e.max_abs_tip_w,
        e.min_tip_u,
        e.max_tip_u,
        e.max_abs_root_bending_moment,
        e.max_root_axial_force,
    ];
    match &r.outcome {
        Outcome::Failed { failure, .. } if failure.to_string().trim().is_empty() => {
            Err("a failed run gives no reason".to_owned())
        }
        Outcome::Failed { .. } => Ok(Verdict::Ran),
        _ if extremes.iter().any(|x| !x.is_finite()) => Err(format!(
            "the run did not fail ({:?}) but its extremes are not finite: {e:?}",
            r.outcome
        )),
        _ => Ok(Verdict::Ran),
    }
}

/// The files of a case: the seed's scene and tables with the mutations.
fn materialize(seeds: &[Seed], case: &Case) -> (Files, String) {
    let seed = &seeds[case.seed % seeds.len()];
    let mut scene = seed.scene.clone();
    for m in &case.scene {
        scene = apply(&scene, m);
    }
    let mut tables = seed.tables.clone();
    if !tables.is_empty() {
        let names: Vec<String> = tables.keys().cloned().collect();
        let name = names[case.table % names.len()].clone();
        let mut text = tables[&name].clone();
        for m in &case.table_mutations {
            text = apply(&text, m);
        }
        tables.insert(name, text);
    }
    let mut bytes = scene.clone().into_bytes();
    if let Some(at) = &case.bad_byte {
        bytes.insert(char_boundary(&scene, at), 0xff);
    }
    let files = Files {
        scene: bytes,
        tables,
        overrides: case.overrides.clone(),
    };
    (files, seed.name.clone())
}

/// Runs one case in its own directory, on a thread with a deadline.
fn run_case(root: &Path, number: usize, files: &Files) -> Result<Verdict, String> {
    let dir = root.join(format!("case-{number}"));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    for (name, text) in &files.tables {
        std::fs::write(dir.join(name), text).map_err(|e| e.to_string())?;
    }
    let path = dir.join("scene.toml");
    std::fs::write(&path, &files.scene).map_err(|e| e.to_string())?;
    let (send, receive) = mpsc::channel();
    let (thread_path, out) = (path.clone(), dir.join("out"));
    let overrides = files.overrides.clone();
    std::thread::spawn(move || {
        let result = std::panic::catch_unwind(|| check_and_run(&thread_path, &overrides, &out));
        let _ = send.send(result.unwrap_or_else(|payload| {
            let message = payload
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| payload.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                .unwrap_or_default();
            Err(format!("a panic: {message}"))
        }));
    });
    let verdict = match receive.recv_timeout(CASE_LIMIT) {
        Ok(verdict) => verdict,
        Err(_) => Err(format!("{HANG}: no verdict within {CASE_LIMIT:?}")),
    };
    if verdict.is_ok() {
        let _ = std::fs::remove_dir_all(&dir);
    }
    verdict
}

/// Runs `cases` cases; returns the count of each verdict.
fn campaign(cases: u32, name: &str) -> BTreeMap<Verdict, usize> {
    let seeds = seeds();
    assert!(seeds.len() >= 15, "{} seeds", seeds.len());
    let root = temp_dir(name);
    let counter = AtomicUsize::new(0);
    let counts = std::sync::Mutex::new(BTreeMap::new());
    let config = Config {
        cases,
        max_shrink_iters: 100,
        max_shrink_time: 120_000,
        failure_persistence: None,
        ..Config::default()
    };
    // A hang is not shrunk (each try would wait out the limit): it is
    // kept, the remaining cases are skipped, and it fails the campaign.
    let hang = std::sync::Mutex::new(None);
    let mut runner = TestRunner::new(config);
    let result = runner.run(&case(), |case| {
        if hang.lock().unwrap().is_some() {
            return Ok(());
        }
        let number = counter.fetch_add(1, Ordering::Relaxed);
        let (files, seed) = materialize(&seeds, &case);
        let describe = |finding: &str| {
            format!(
                "{finding}\nseed: {seed}\nscene:\n{}\ntables: {:#?}\noverrides: {:?}",
                String::from_utf8_lossy(&files.scene),
                files.tables,
                files.overrides
            )
        };
        match run_case(&root, number, &files) {
            Ok(verdict) => {
                *counts.lock().unwrap().entry(verdict).or_insert(0) += 1;
                Ok(())
            }
            Err(finding) if finding.starts_with(HANG) => {
                *hang.lock().unwrap() = Some(describe(&finding));
                Ok(())
            }
            Err(finding) => Err(TestCaseError::fail(describe(&finding))),
        }
    });
    if let Some(finding) = hang.into_inner().unwrap() {
        panic!("{finding}");
    }
    if let Err(e) = result {
        panic!("{e}");
    }
    let _ = std::fs::remove_dir_all(&root);
    counts.into_inner().unwrap()
}

// The seeds are every shipped scene, the spatial ones among them.
#[cfg(feature = "spatial")]
#[test]
fn mutated_scenes_and_tables_are_refused_with_a_location_or_run() {
    let counts = campaign(DEFAULT_CASES, "fuzz");
    // The mutations reach both sides: scenes refused and scenes run.
    assert!(
        counts.get(&Verdict::Refused).copied().unwrap_or(0) > 20,
        "{counts:?}"
    );
    assert!(
        counts.get(&Verdict::Ran).copied().unwrap_or(0) > 20,
        "{counts:?}"
    );
    // And the overrides are read: some refused as overrides.
    assert!(
        counts.get(&Verdict::OverrideRefused).copied().unwrap_or(0) > 20,
        "{counts:?}"
    );
}

/// The long campaign: `FLEXBEAM_FUZZ_CASES` cases (default 5000).
#[test]
#[ignore = "a long fuzzing campaign; run with --ignored, FLEXBEAM_FUZZ_CASES=N"]
fn fuzzing_campaign() {
    let cases = std::env::var("FLEXBEAM_FUZZ_CASES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(5000);
    let start = Instant::now();
    let counts = campaign(cases, "fuzz-campaign");
    println!(
        "{cases} cases in {:.1} s: {counts:?}",
        start.elapsed().as_secs_f64()
    );
}

/// The mutations do what they say on a small scene.
#[test]
fn mutations_change_what_they_name() {
    let text = "[a]\nx = 1.0\n[b]\nyz = 2\n";
    let first: Index = 0;
    let zero = |m: Mutation| apply(text, &m);
    assert_eq!(
        zero(Mutation::Value(first, Replacement::Text("nan"))),
        "[a]\nx = nan\n[b]\nyz = 2\n"
    );
    assert_eq!(
        zero(Mutation::Value(first, Replacement::Scaled(1e9))),
        "[a]\nx = 1e9\n[b]\nyz = 2\n"
    );
    assert_eq!(zero(Mutation::DeleteLine(first)), "x = 1.0\n[b]\nyz = 2\n");
    assert_eq!(
        zero(Mutation::SwapSections(1, 2)),
        "[b]\nyz = 2\n[a]\nx = 1.0\n"
    );
    assert_eq!(zero(Mutation::Misspell(1)), "[a]\nx = 1.0\n[b]\nzy = 2\n");
    assert_eq!(zero(Mutation::Empty), "");
    assert!(located("s.toml:3:1: `x` = nan", Path::new("s.toml")));
    assert!(!located("cannot do it", Path::new("s.toml")));
    let set = ["solver.dt=nan".to_owned()];
    assert!(located_with(
        "--set solver.dt=nan: `solver.dt` = nan is not allowed",
        Path::new("s.toml"),
        &set
    ));
    assert!(!located_with(
        "--set solver.t_end=1: no",
        Path::new("s.toml"),
        &set
    ));
}
