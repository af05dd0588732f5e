//! The documentation against the program: every scene file the README and
//! docs/ name exists, and every TOML example of docs/scenes.md (and of the
//! README) is a valid scene, or a valid part of one, so that an example
//! that rots fails here.

mod common;

use std::path::Path;

use flexbeam::scene::Scene;
use flexbeam_tests::examples;
use flexbeam_tests::support::{temp_dir, workspace_root};

/// The Markdown files that show scenes: the README and docs/*.md.
fn documents() -> Vec<(String, String)> {
    let root = workspace_root();
    let mut files = vec![root.join("README.md")];
    let mut docs: Vec<_> = std::fs::read_dir(root.join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    files.extend(docs);
    files
        .into_iter()
        .map(|p| {
            let name = p.strip_prefix(&root).unwrap().display().to_string();
            (name, std::fs::read_to_string(&p).unwrap())
        })
        .collect()
}

/// Every `scenes/….toml` path in `text`, with its line.
fn scene_paths(text: &str) -> Vec<(usize, String)> {
    let mut found = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let mut rest = line;
        while let Some(start) = rest.find("scenes/") {
            let tail = &rest[start..];
            let end = tail
                .find(|c: char| !(c.is_ascii_alphanumeric() || "/._-".contains(c)))
                .unwrap_or(tail.len());
            let path = tail[..end].trim_end_matches('.');
            if path.ends_with(".toml") {
                found.push((n + 1, path.to_owned()));
            }
            rest = &tail[end..];
        }
    }
    found
}

#[test]
fn every_scene_file_the_docs_name_exists() {
    let root = workspace_root();
    let mut named = 0;
    let mut missing = Vec::new();
    for (name, text) in documents() {
        for (line, path) in scene_paths(&text) {
            named += 1;
            if !root.join(&path).is_file() {
                missing.push(format!("{name}:{line}: {path}"));
            }
        }
    }
    assert!(named > 10, "the docs name {named} scene files");
    assert!(missing.is_empty(), "named but absent: {missing:#?}");
}

#[test]
fn the_scene_path_finder_finds_paths_in_prose_and_commands() {
    let found = scene_paths(
        "run `scenes/a-b.toml`, then flexbeam check scenes/c_d.toml --set x=1; see scenes/.\n\
         scenes/e.toml.",
    );
    let paths: Vec<&str> = found.iter().map(|(_, p)| p.as_str()).collect();
    assert_eq!(
        paths,
        ["scenes/a-b.toml", "scenes/c_d.toml", "scenes/e.toml"]
    );
}

/// Checks one example: its top-level tables completed from the base
/// scene ([`examples::complete`]), its table files written (positive
/// rows), then read and validated as a scene.
fn check_example(example: &str, dir: &Path) -> Result<(), String> {
    let example = examples::complete(example)?;
    for file in &example.tables {
        std::fs::write(dir.join(file), examples::TABLE).unwrap();
    }
    Scene::from_str(&example.scene, dir)
        .and_then(|s| s.to_model())
        .map(|_| ())
        .map_err(|e| e.to_string())
}

#[test]
fn every_toml_example_of_the_scene_docs_is_a_valid_scene() {
    let dir = temp_dir("docs-examples");
    let mut checked = 0;
    let mut failures = Vec::new();
    for (name, text) in documents() {
        if name != "README.md" && name != "docs/scenes.md" {
            continue;
        }
        for (line, block) in examples::toml_blocks(&text) {
            checked += 1;
            if let Err(e) = check_example(&block, &dir) {
                failures.push(format!("{name}:{line}: {e}"));
            }
        }
    }
    assert!(checked >= 6, "{checked} examples");
    assert!(failures.is_empty(), "{failures:#?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The check fails on a rotten example: a misspelt key, a bad value, TOML
/// that does not parse.
#[test]
fn a_rotten_example_fails_the_check() {
    let dir = temp_dir("docs-rotten");
    let good = "[solver]\ndt = 1e-3\nt_end = 2.0\n";
    assert_eq!(check_example(good, &dir), Ok(()));
    for (bad, expected) in [
        ("[solver]\ndt = 1e-3\nt_ned = 2.0\n", "t_ned"),
        ("[solver]\ndt = -1e-3\nt_end = 2.0\n", "solver.dt"),
        ("[solver\ndt = 1e-3\n", "not TOML"),
        (
            "[motion.omega_z]\nkind = \"tabel\"\nfile = \"w.csv\"\n",
            "did you mean \"table\"",
        ),
    ] {
        let error = check_example(bad, &dir).unwrap_err();
        assert!(error.contains(expected), "{bad}: {error}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The ```sh blocks of `text`: their command lines, continuation lines
/// (ending in `\`) joined and `#` comments dropped.
fn sh_commands(text: &str) -> Vec<(usize, String)> {
    let mut commands = Vec::new();
    let mut inside = false;
    let mut pending: Option<(usize, String)> = None;
    for (n, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            inside = line.trim_start().starts_with("```sh");
            continue;
        }
        if !inside {
            continue;
        }
        let code = line.split(" #").next().unwrap_or("").trim_end();
        let (start, mut command) = pending.take().unwrap_or((n + 1, String::new()));
        let continued = code.ends_with('\\');
        command.push_str(code.trim_end_matches('\\'));
        command.push(' ');
        if continued {
            pending = Some((start, command));
        } else if !command.trim().is_empty() {
            commands.push((start, command.trim().to_owned()));
        }
    }
    commands
}

/// Splits a command line into words as a shell does for the plain cases:
/// whitespace separates, single and double quotes group.
fn words(command: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut word = String::new();
    let mut quote = None;
    let mut any = false;
    for c in command.chars() {
        match (quote, c) {
            (None, '\'' | '"') => {
                quote = Some(c);
                any = true;
            }
            (Some(q), c) if c == q => quote = None,
            (None, c) if c.is_whitespace() => {
                if any {
                    out.push(std::mem::take(&mut word));
                    any = false;
                }
            }
            (_, c) => {
                word.push(c);
                any = true;
            }
        }
    }
    if any {
        out.push(word);
    }
    out
}

/// The scene and the `--set` overrides of a documented `flexbeam` command
/// on a shipped scene (`None` for other commands and for synopses such as
/// `flexbeam run SCENE …`).
fn scene_command(command: &str) -> Option<(String, Vec<String>)> {
    const SUBCOMMANDS: [&str; 6] = ["run", "check", "static", "modes", "campbell", "compare"];
    let words = words(command);
    // `flexbeam run …` or `cargo run … -p flexbeam -- run …`.
    let at = words.windows(2).position(|w| {
        (w[0] == "flexbeam" || w[0] == "--") && SUBCOMMANDS.contains(&w[1].as_str())
    })?;
    let rest = &words[at + 1..];
    let scene = rest.get(1).filter(|s| s.starts_with("scenes/"))?.clone();
    let sets = rest
        .windows(2)
        .filter(|w| w[0] == "--set")
        .map(|w| w[1].clone())
        .collect();
    Some((scene, sets))
}

#[test]
fn the_command_words_are_split_as_a_shell_does() {
    assert_eq!(
        words("flexbeam modes scenes/b.toml --set 'load.0.force=[-2600.0, 0.0]' --set \"a=b c\""),
        [
            "flexbeam",
            "modes",
            "scenes/b.toml",
            "--set",
            "load.0.force=[-2600.0, 0.0]",
            "--set",
            "a=b c"
        ]
    );
    assert_eq!(
        scene_command("cargo run --release -p flexbeam -- run scenes/k.toml --set a=1 --out o"),
        Some(("scenes/k.toml".to_owned(), vec!["a=1".to_owned()]))
    );
    assert_eq!(
        scene_command("flexbeam run SCENE [--set key=value ...]"),
        None
    );
    let joined = sh_commands(
        "```sh\nflexbeam run scenes/k.toml --set a=1 \\\n    --set b=2   # note\n```\nflexbeam x\n",
    );
    assert_eq!(joined.len(), 1, "{joined:?}");
    assert_eq!(joined[0].0, 2);
    assert_eq!(
        words(&joined[0].1),
        [
            "flexbeam",
            "run",
            "scenes/k.toml",
            "--set",
            "a=1",
            "--set",
            "b=2"
        ]
    );
}

/// Every documented command on a shipped scene names a valid scene with
/// valid overrides: `flexbeam check` accepts it.
#[test]
fn every_documented_command_checks() {
    let mut checked = 0;
    let mut failures = Vec::new();
    for (name, text) in documents() {
        for (line, command) in sh_commands(&text) {
            let Some((scene, sets)) = scene_command(&command) else {
                continue;
            };
            let mut check = common::flexbeam();
            check.args(["check", "--quiet", &scene]);
            for set in &sets {
                check.args(["--set", set]);
            }
            let output = check.output().unwrap();
            checked += 1;
            if !output.status.success() {
                failures.push(format!(
                    "{name}:{line}: {command}\n  {}",
                    String::from_utf8_lossy(&output.stderr).trim()
                ));
            }
        }
    }
    assert!(checked >= 10, "{checked} commands");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The README's first command, as a new user types it, runs to its end and
/// writes what the README says it writes (into a temporary folder in place
/// of its `--out`; the program is this test build's, not a release build).
#[test]
fn the_readmes_first_command_runs_and_writes_its_files() {
    let readme = std::fs::read_to_string(workspace_root().join("README.md")).unwrap();
    let (_, first) = sh_commands(&readme).into_iter().next().expect("a command");
    let words = words(&first);
    assert_eq!(
        words[..6],
        ["cargo", "run", "--release", "-p", "flexbeam", "--"],
        "{first}"
    );
    let mut args = words[6..].to_vec();
    let at = args.iter().position(|w| w == "--out").expect("--out") + 1;
    let out = temp_dir("readme-first-command");
    args[at] = out.display().to_string();
    let output = common::flexbeam().args(&args).output().unwrap();
    assert!(
        output.status.success(),
        "{first}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    for file in ["timeseries.csv", "summary.json", "tip.png", "tip.svg"] {
        assert!(
            readme.contains(&format!("`{file}`")),
            "the README names {file}"
        );
        let size = std::fs::metadata(out.join(file)).map_or(0, |m| m.len());
        assert!(size > 0, "{file} written");
    }
    assert_eq!(common::read_summary(&out)["outcome"]["status"], "completed");
    let _ = std::fs::remove_dir_all(&out);
}
