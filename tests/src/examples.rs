//! The scene examples of the docs (the ```toml blocks of the README and
//! docs/scenes.md), completed into whole scenes: what the docs test
//! checks (runtime/tests/docs.rs) and the fuzzer mutates
//! (tests/tests/fuzz.rs).

/// What a fragment of a scene lacks is taken from this one: a 10 m planar
/// cantilever, no motion.
pub const BASE: &str = r#"
[model]
fields = "xy"
[[segment]]
length = 10.0
elements = 4
E = 7.0e10
rho = 2700.0
A = 4.0e-4
Iz = 2.0e-7
[solver]
dt = 1e-3
t_end = 20.0
"#;

/// The table file an example's `file = "…"` names: smooth, positive values
/// over the docs' times.
pub const TABLE: &str = "t,value\n0,1.0\n5,1.5\n20,2.0\n";

/// The ```toml blocks of a Markdown text, with the line each starts on.
pub fn toml_blocks(text: &str) -> Vec<(usize, String)> {
    let mut blocks = Vec::new();
    let mut current: Option<(usize, String)> = None;
    for (n, line) in text.lines().enumerate() {
        match &mut current {
            None if line.trim_start().starts_with("```toml") => {
                current = Some((n + 2, String::new()))
            }
            Some(_) if line.trim_start().starts_with("```") => blocks.extend(current.take()),
            Some((_, block)) => {
                block.push_str(line);
                block.push('\n');
            }
            None => {}
        }
    }
    blocks
}

/// Every `file = "…"` value in a TOML value, in the order met.
pub fn table_files(value: &toml::Value, out: &mut Vec<String>) {
    match value {
        toml::Value::Table(table) => {
            for (key, v) in table {
                if key == "file"
                    && let Some(name) = v.as_str()
                {
                    out.push(name.to_owned());
                }
                table_files(v, out);
            }
        }
        toml::Value::Array(items) => items.iter().for_each(|v| table_files(v, out)),
        _ => {}
    }
}

/// An example completed into a whole scene.
#[derive(Clone, Debug)]
pub struct Example {
    /// The scene's text: the example's top-level tables over [`BASE`]'s.
    pub scene: String,
    /// The table files it reads, each to be written with [`TABLE`].
    pub tables: Vec<String>,
}

/// Completes an example: its top-level tables replace those of [`BASE`].
///
/// # Errors
/// When the example is not TOML.
pub fn complete(example: &str) -> Result<Example, String> {
    let fragment: toml::Table = example.parse().map_err(|e| format!("not TOML: {e}"))?;
    let mut scene: toml::Table = BASE.parse().expect("the base is TOML");
    for (key, value) in fragment {
        scene.insert(key, value);
    }
    let scene = toml::Value::Table(scene);
    let mut tables = Vec::new();
    table_files(&scene, &mut tables);
    Ok(Example {
        scene: toml::to_string(&scene).expect("a table prints as TOML"),
        tables,
    })
}
