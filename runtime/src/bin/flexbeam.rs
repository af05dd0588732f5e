//! The `flexbeam` program: parses the command line, runs the command and
//! renders its error, once, in `main`. The work itself is the library's.

use clap::builder::TypedValueParser;
use clap::{Args, Parser, Subcommand};
use flexbeam::inspect::{self, InspectError};
use flexbeam::modal::ModalError;
use flexbeam::simulate::Outcome;
use flexbeam::{OutputError, RunError, SceneError};
use flexbeam_generated::{Axis, ElementKind, Fields, Kinematics};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

#[derive(Parser)]
#[command(
    name = "flexbeam",
    version,
    about = "Moving, length-variable, nonlinear elastic beams"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene: timeseries.csv, summary.json and tip plots in the output folder.
    ///
    /// Several scenes, or `--sweep`, make a sweep: every scene × every
    /// combination of the swept values, one run per core (`--jobs`), each
    /// in its own folder `<out>/<scene name>[/<key=value,...>]`, then a
    /// table of the runs (also `sweep.csv` in the output folder).
    Run(RunArgs),
    /// Run a scene once per model order (and measure family) and plot the tip deflections side by side.
    Compare(CompareArgs),
    /// Static equilibrium under the scene's loads at t = 0: static.csv (the
    /// load path), static.json and a plot of the tip against the load.
    Static(StaticArgs),
    /// Modes at a constant spin about a joint axis (default z): a table, modes.csv and modes.json.
    Modes(ModesArgs),
    /// Frequencies against spin: campbell.csv and a Campbell diagram (PNG, SVG).
    Campbell(CampbellArgs),
    /// Validate a scene and say what a run would evaluate.
    Check(CheckArgs),
    /// Evaluate one element kernel at a state: residual, tangents and mass as JSON.
    Element(ElementArgs),
}

// The arguments of `flexbeam run`.
#[derive(Args)]
struct RunArgs {
    /// Scene files (TOML).
    #[arg(required = true, num_args = 1..)]
    scene: Vec<PathBuf>,
    /// Output folder (default: out/<scene name>; for a sweep out/sweep).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Override a scene key, e.g. `--set solver.dt=5e-4` (repeatable; every run of a sweep).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Sweep a scene key over values, e.g. `--sweep solver.dt=1e-3,5e-4`
    /// (repeatable: the grid of every combination).
    #[arg(long = "sweep", value_name = "KEY=V1,V2,...")]
    sweep: Vec<String>,
    /// Runs at a time in a sweep (default: the cores available).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    jobs: Option<u32>,
    /// No progress bar, no summary on the terminal (a failure and the
    /// model-range warnings are still reported on standard error).
    #[arg(long)]
    quiet: bool,
}

// The arguments of `flexbeam compare`.
#[derive(Args)]
struct CompareArgs {
    /// Scene file (TOML).
    scene: PathBuf,
    /// Model orders to run, e.g. `2,3,4` or `"2 3 4"` (default: every
    /// order of the scene's measures; each family's whole energy with
    /// several `--kinematics`).
    #[arg(long, action = clap::ArgAction::Append)]
    orders: Vec<String>,
    /// Measure families to run, e.g. `small-strain,second-order`
    /// (default: the scene's).
    #[arg(long, value_delimiter = ',', value_parser = name_parser(Kinematics::ALL, |k| k.name()))]
    kinematics: Option<Vec<Kinematics>>,
    /// Output folder (default: out/<scene name>); each model in
    /// order-N/ (several families: <family>-order-N/).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Override a scene key (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Print only the summaries of failed runs.
    #[arg(long)]
    quiet: bool,
}

// The arguments of `flexbeam static`.
#[derive(Args)]
struct StaticArgs {
    /// Scene file (TOML).
    scene: PathBuf,
    /// Equal load increments of the path (each solved from the last,
    /// with load stepping where Newton fails).
    #[arg(long = "load-steps", default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..))]
    load_steps: u32,
    /// Output folder (default: out/<scene name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Override a scene key (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// No summary on the terminal.
    #[arg(long)]
    quiet: bool,
}

// The arguments of `flexbeam modes`.
#[derive(Args)]
struct ModesArgs {
    /// Scene file (TOML).
    scene: PathBuf,
    /// Spin W, rad/s (default: the scene's spin about the axis at t = 0).
    #[arg(long)]
    omega: Option<f64>,
    /// The joint axis of the spin: x, y or z.
    #[arg(long, default_value = "z", value_parser = axis_parser())]
    axis: Axis,
    /// Number of modes (at most the model's number of unknowns).
    #[arg(long, default_value_t = 6)]
    count: usize,
    /// Output folder (default: out/<scene name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also write statespace.json (A, B, C, D; input ω̇_z; outputs tip u,
    /// tip lateral displacement, root bending moment).
    #[arg(long)]
    state_space: bool,
    /// Override a scene key (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// No table and no notes on the terminal (the files are written).
    #[arg(long)]
    quiet: bool,
}

// The arguments of `flexbeam campbell`.
#[derive(Args)]
struct CampbellArgs {
    /// Scene file (TOML).
    scene: PathBuf,
    /// Spins as FROM:TO:STEPS, rad/s (STEPS intervals).
    #[arg(long)]
    omega: String,
    /// The joint axis of the spin: x, y or z.
    #[arg(long, default_value = "z", value_parser = axis_parser())]
    axis: Axis,
    /// Number of modes per spin (at most the model's number of unknowns).
    #[arg(long, default_value_t = 6)]
    count: usize,
    /// Output folder (default: out/<scene name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Override a scene key (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// No report and no notes on the terminal (the files are written).
    #[arg(long)]
    quiet: bool,
}

// The arguments of `flexbeam check`.
#[derive(Args)]
struct CheckArgs {
    /// Scene file (TOML).
    scene: PathBuf,
    /// Override a scene key (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Print the result as one JSON object and nothing else: `scene`,
    /// `valid`, then `warnings` and `plan`, or for an invalid scene
    /// `error` (also on standard error; the status is 1).
    #[arg(long, conflicts_with = "quiet")]
    json: bool,
    /// Print nothing; the exit status says whether the scene is valid.
    #[arg(long)]
    quiet: bool,
    /// Advise an integrator, a step and elements per segment for this
    /// relative error of the tip history (e.g. 1e-5), with the reasoning
    /// (`advice` in the JSON).
    #[arg(long, value_name = "RELATIVE_ERROR")]
    accuracy: Option<f64>,
}

// The arguments of `flexbeam element`.
#[derive(Args)]
struct ElementArgs {
    /// Active fields: xy (u, v), xz (u, w) or xyz (u, v, w and the
    /// twist; the section needs G, J, Iy and Iz).
    #[arg(long, value_parser = name_parser(Fields::ALL, |f| f.name()))]
    fields: Fields,
    /// Add the sections' bending rotary inertia ρI_y, ρI_z to the twist's
    /// polar part (spatial fields).
    #[arg(long)]
    rotary_inertia: bool,
    /// Rotation order of the spatial small-strain measures: exact (no
    /// series, order 6 only) or the series' p, 2 or 3 (default: exact at
    /// order 6, 3 at orders 3 and 4).
    #[arg(long, value_parser = rotation_order_value)]
    rotation_order: Option<u8>,
    /// Strain measures: small-strain (section 2a of the formulation) or
    /// second-order (the seed's).
    #[arg(long, value_parser = name_parser(Kinematics::ALL, |k| k.name()), default_value = "small-strain")]
    kinematics: Kinematics,
    /// Model order N: 2 linear, 3, 4, and 6 the whole small-strain
    /// energy (default: the family's whole energy, 6 or 4).
    #[arg(long, value_parser = order_number)]
    order: Option<u8>,
    /// Interpolation: cubic-axial (cubic Hermite u, free of membrane
    /// locking) or plain (linear u).
    #[arg(long, value_parser = name_parser(ElementKind::ALL, |e| e.name()), default_value = "cubic-axial")]
    element: ElementKind,
    /// JSON file with the element state (`-` for standard input).
    #[arg(long)]
    input: PathBuf,
    /// Evaluate the element but print nothing; the exit status says
    /// whether the input is valid.
    #[arg(long)]
    quiet: bool,
}

/// Why a command could not do its work. A simulation that fails is not one
/// of these: it is reported ([`Finished::SimulationFailed`]).
#[derive(Debug, thiserror::Error)]
enum CommandError {
    /// The scene or an override is invalid.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A run could not be carried out.
    #[error(transparent)]
    Run(#[from] RunError),
    /// An output file could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The modal analysis failed.
    #[error(transparent)]
    Modal(#[from] ModalError),
    /// `compare` asks for a model that is not generated.
    #[error(transparent)]
    Choice(#[from] flexbeam::report::ChoiceError),
    /// A command-line value is out of range or does not fit the others.
    #[error("{flag} {value}: {problem}")]
    Flag {
        /// The flag, `--order`.
        flag: &'static str,
        /// The value as given.
        value: String,
        /// What is wrong and what is allowed.
        problem: String,
    },
    /// Standard output cannot be written (other than a closed pipe, which
    /// is not an error: the output is dropped).
    #[error("cannot write to standard output: {0}")]
    Stdout(std::io::Error),
    /// `--omega` of `campbell` is not a range of spins.
    #[error(
        "--omega {text}: expected FROM:TO:STEPS, e.g. 0:10:50 (numbers, STEPS a positive integer)"
    )]
    SpinRange {
        /// The argument as given.
        text: String,
    },
    /// The element input cannot be read.
    #[error("{}: {source}", input_name(path))]
    ReadInput {
        /// The file (`-`: standard input).
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The element input is not JSON.
    #[error("{}: not valid JSON: {source}", input_name(path))]
    InputJson {
        /// The file (`-`: standard input).
        path: PathBuf,
        /// The parser's error.
        source: serde_json::Error,
    },
    /// The signal handlers of `run` could not be installed.
    #[error("cannot catch SIGINT and SIGTERM: {0}")]
    Signals(std::io::Error),
    /// `check --accuracy` cannot advise.
    #[error(transparent)]
    Accuracy(#[from] flexbeam::report::accuracy::AccuracyError),
    /// A `--sweep` is malformed.
    #[error(transparent)]
    SweepFlag(#[from] flexbeam::report::SweepError),
    /// Runs of a sweep could not be carried out (each is named in the table).
    #[error(
        "{errors} of {runs} runs could not be carried out ({failed} more failed in simulation); see the table"
    )]
    Sweep {
        /// Runs that could not be carried out (invalid scene, setup, output).
        errors: usize,
        /// Runs whose simulation failed.
        failed: usize,
        /// Runs of the sweep.
        runs: usize,
    },
    /// The element input is not a valid element state.
    #[error("{}: {source}", input_name(path))]
    Element {
        /// The file (`-`: standard input).
        path: PathBuf,
        /// What is wrong with it.
        source: InspectError,
    },
}

/// How the element input is named in a message.
fn input_name(path: &Path) -> String {
    if path.as_os_str() == "-" {
        "standard input".to_owned()
    } else {
        path.display().to_string()
    }
}

/// How a command that did its work ended.
enum Finished {
    /// Everything asked for was done.
    Completed,
    /// The simulation failed; its results so far and the reason are written.
    SimulationFailed,
    /// A signal stopped the run; its results so far are written. The exit
    /// status: 128 + the signal's number (130 SIGINT, 143 SIGTERM).
    Interrupted(u8),
}

impl Finished {
    /// `SimulationFailed` if `failed`, else `Completed`.
    fn failed_if(failed: bool) -> Self {
        if failed {
            Finished::SimulationFailed
        } else {
            Finished::Completed
        }
    }
}

/// The exit status of a run stopped by SIGINT: 128 + 2.
const EXIT_SIGINT: u8 = 130;
/// The exit status of a run stopped by SIGTERM: 128 + 15.
const EXIT_SIGTERM: u8 = 143;

/// SIGINT and SIGTERM ask a run to stop at its next step boundary (it then
/// writes its summary and plots); a second one ends the process at once,
/// which still leaves whole CSV rows (each row is one write). Returns the
/// exit status the first signal asks for (0 while none came).
fn catch_interrupts() -> std::io::Result<std::sync::Arc<std::sync::atomic::AtomicUsize>> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, AtomicUsize};
    let stop = Arc::new(AtomicBool::new(false));
    let code = Arc::new(AtomicUsize::new(0));
    for (signal, status) in [(SIGINT, EXIT_SIGINT), (SIGTERM, EXIT_SIGTERM)] {
        // Registered first, so it runs before the flag is set: it exits
        // only on a signal after the first.
        signal_hook::flag::register_conditional_shutdown(signal, status.into(), stop.clone())?;
        signal_hook::flag::register(signal, stop.clone())?;
        signal_hook::flag::register_usize(signal, code.clone(), status.into())?;
    }
    Ok(code)
}

/// The progress bar's message: the simulated time, of the end time, and the
/// rate in simulated seconds per wall-clock second.
fn progress_message(t: f64, t_end: f64, elapsed: f64) -> String {
    let rate = if elapsed > 0.0 { t / elapsed } else { 0.0 };
    format!("t = {t:.3} / {t_end} s, {rate:.3} sim-s/s")
}

/// A clap parser of the kebab-case names of `all` (their `FromStr`),
/// listing them as the possible values.
fn name_parser<T>(
    all: &'static [T],
    name: fn(&T) -> &'static str,
) -> impl TypedValueParser<Value = T>
where
    T: std::str::FromStr + Clone + Send + Sync + 'static,
{
    let names: Vec<&'static str> = all.iter().map(name).collect();
    clap::builder::PossibleValuesParser::new(names).map(|name: String| {
        name.parse::<T>()
            .unwrap_or_else(|_| unreachable!("a possible value parses"))
    })
}

/// A clap parser of the joint axes `x`, `y`, `z`.
fn axis_parser() -> impl TypedValueParser<Value = Axis> {
    clap::builder::PossibleValuesParser::new(["x", "y", "z"]).map(|name: String| {
        match name.as_str() {
            "x" => Axis::X,
            "y" => Axis::Y,
            _ => Axis::Z,
        }
    })
}

fn overrides(set: &[String]) -> Result<Vec<(&str, &str)>, SceneError> {
    set.iter()
        .map(|a| flexbeam::scene::split_override(a))
        .collect()
}

/// Set once standard output turns out to be a closed pipe (`| head -1`):
/// later output is dropped, the work goes on.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Writes `text` to standard output. A closed pipe is not an error: the
/// text and everything printed after it are dropped, and the command goes
/// on to write its files and exit normally.
fn say(text: &str) -> Result<(), CommandError> {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
            Ok(())
        }
        Err(e) => Err(CommandError::Stdout(e)),
    }
}

/// [`say`] with a newline.
fn say_line(text: &str) -> Result<(), CommandError> {
    say(&format!("{text}\n"))
}

/// Writes a line to standard error, ignoring a closed or failing stream
/// (there is nowhere left to report it).
fn tell(text: &str) {
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "{text}");
}

/// `2, 3, 4 or 6`.
fn listed(orders: &[u8]) -> String {
    let names: Vec<String> = orders.iter().map(u8::to_string).collect();
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => names.concat(),
    }
}

/// Every family's orders, for a message: `2, 3, 4 or 6 (small-strain);
/// 2, 3 or 4 (second-order)`.
fn every_family_orders() -> String {
    Kinematics::ALL
        .iter()
        .map(|k| format!("{} ({k})", listed(k.orders())))
        .collect::<Vec<_>>()
        .join("; ")
}

/// A clap parser of a model or rotation order: a small integer.
fn order_number(text: &str) -> Result<u8, String> {
    text.trim().parse::<u8>().map_err(|_| {
        format!(
            "not an order; the model orders are {}",
            every_family_orders()
        )
    })
}

/// `--rotation-order`: `exact` or a number.
fn rotation_order_value(text: &str) -> Result<u8, String> {
    match text.trim() {
        "exact" => Ok(flexbeam_generated::EXACT_ROTATION),
        t => t
            .parse::<u8>()
            .ok()
            .filter(|&p| p != flexbeam_generated::EXACT_ROTATION)
            .ok_or_else(|| "not a rotation order; exact, 2 or 3".to_owned()),
    }
}

/// A rotation order as a scene or a flag names it.
fn rotation_order_name(p: u8) -> String {
    if p == flexbeam_generated::EXACT_ROTATION {
        "exact".to_owned()
    } else {
        p.to_string()
    }
}

/// The orders of `compare --orders`, each argument a list separated by
/// commas and/or spaces (`2,3,4`, `"2 3 4"`, `--orders 2 --orders 3`).
fn parse_orders(arguments: &[String]) -> Result<Option<Vec<u8>>, CommandError> {
    if arguments.is_empty() {
        return Ok(None);
    }
    let mut orders = Vec::new();
    for argument in arguments {
        let words: Vec<&str> = argument
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|w| !w.is_empty())
            .collect();
        if words.is_empty() {
            return Err(CommandError::Flag {
                flag: "--orders",
                value: format!("{argument:?}"),
                problem: format!(
                    "no order given; list model orders, e.g. `2,3,4` or \"2 3 4\": {}",
                    every_family_orders()
                ),
            });
        }
        for word in words {
            let order = word
                .parse::<u8>()
                .ok()
                .filter(|n| Kinematics::ALL.iter().any(|k| k.orders().contains(n)));
            match order {
                Some(n) => orders.push(n),
                None => {
                    return Err(CommandError::Flag {
                        flag: "--orders",
                        value: word.to_owned(),
                        problem: format!(
                            "`{word}` is not a model order; the orders are {}",
                            every_family_orders()
                        ),
                    });
                }
            }
        }
    }
    Ok(Some(orders))
}

/// Refuses a `--count` of modes the model cannot have: 0, or more than its
/// unknowns.
fn check_count(model: &flexbeam::model::ModelSpec, count: usize) -> Result<(), CommandError> {
    let max = flexbeam::modal::unknowns(model)?;
    if count == 0 || count > max {
        return Err(CommandError::Flag {
            flag: "--count",
            value: count.to_string(),
            problem: format!(
                "the model has {max} unknowns, so it has 1 to {max} modes; ask for at most {max}"
            ),
        });
    }
    Ok(())
}

/// The element flags checked against the generated catalogue, so that a
/// missing variant is blamed on the flag that asks for it.
fn check_element_flags(
    fields: Fields,
    element: ElementKind,
    kinematics: Kinematics,
    order: u8,
    rotation_order: Option<u8>,
) -> Result<(), CommandError> {
    if !kinematics.orders().contains(&order) {
        return Err(CommandError::Flag {
            flag: "--order",
            value: order.to_string(),
            problem: format!(
                "the {kinematics} measures (--kinematics {kinematics}) have no order {order}; \
                 their orders are {}",
                listed(kinematics.orders())
            ),
        });
    }
    let Some(p) = rotation_order else {
        return Ok(());
    };
    let mut available: Vec<u8> = flexbeam_generated::GENERATED
        .iter()
        .filter(|v| {
            v.fields == fields
                && v.element == element
                && v.kinematics == kinematics
                && v.order == order
        })
        .map(|v| v.rotation_order)
        .collect();
    available.sort_unstable();
    available.dedup();
    if available.contains(&p) {
        return Ok(());
    }
    let problem = if fields != Fields::Xyz {
        format!(
            "only the spatial fields (--fields xyz) with the small-strain measures take a \
             rotation order; --fields {fields} has the planar measures"
        )
    } else {
        format!(
            "--fields {fields} --kinematics {kinematics} --order {order} is generated at \
             rotation order {} only",
            {
                let names: Vec<String> =
                    available.iter().map(|&p| rotation_order_name(p)).collect();
                match names.split_last() {
                    Some((last, rest)) if !rest.is_empty() => {
                        format!("{} or {last}", rest.join(", "))
                    }
                    _ => names.concat(),
                }
            }
        )
    };
    Err(CommandError::Flag {
        flag: "--rotation-order",
        value: rotation_order_name(p),
        problem,
    })
}

/// `check`'s plan in words, one `key: value` line each.
fn plan_text(plan: &serde_json::Value) -> String {
    let mut text = String::new();
    if let Some(entries) = plan.as_object() {
        for (key, value) in entries {
            let shown = match value {
                serde_json::Value::String(s) => s.clone(),
                serde_json::Value::Array(items) if items.is_empty() => "none".to_owned(),
                serde_json::Value::Array(items) => items
                    .iter()
                    .map(|i| i.as_str().map_or_else(|| i.to_string(), str::to_owned))
                    .collect::<Vec<_>>()
                    .join("; "),
                other => other.to_string(),
            };
            text.push_str(&format!("{}: {shown}\n", key.replace('_', " ")));
        }
    }
    text
}

/// `FROM:TO:STEPS` → STEPS + 1 evenly spaced values.
fn parse_range(text: &str) -> Result<Vec<f64>, CommandError> {
    let bad = || CommandError::SpinRange {
        text: text.to_owned(),
    };
    let parts: Vec<&str> = text.split(':').collect();
    let [from, to, steps] = parts.as_slice() else {
        return Err(bad());
    };
    let (from, to): (f64, f64) = (
        from.parse().map_err(|_| bad())?,
        to.parse().map_err(|_| bad())?,
    );
    let steps: usize = steps.parse().map_err(|_| bad())?;
    if steps == 0 || !from.is_finite() || !to.is_finite() {
        return Err(bad());
    }
    Ok((0..=steps)
        .map(|k| from + (to - from) * k as f64 / steps as f64)
        .collect())
}

/// `flexbeam run` over several scenes or a `--sweep` grid: the runs on
/// `jobs` threads, a line per finished run on standard error (unless
/// `quiet`), the table on standard output and in `sweep.csv`.
fn run_sweep(
    scenes: &[PathBuf],
    out: Option<PathBuf>,
    set: &[String],
    sweep: &[String],
    jobs: Option<u32>,
    quiet: bool,
) -> Result<Finished, CommandError> {
    // The common overrides are checked once, before any run starts.
    overrides(set)?;
    let out = out.unwrap_or_else(|| PathBuf::from("out").join("sweep"));
    let runs = flexbeam::report::sweep_runs(scenes, set, sweep, &out)?;
    let jobs = flexbeam::report::worker_count(jobs.map(|j| j as usize), runs.len());
    let signal = catch_interrupts().map_err(CommandError::Signals)?;
    let interrupted = || signal.load(Ordering::Relaxed) != 0;
    let start = std::time::Instant::now();
    let total = runs.len();
    let finished = std::sync::atomic::AtomicUsize::new(0);
    let done = |r: &flexbeam::report::SweepResult| {
        let k = finished.fetch_add(1, Ordering::Relaxed) + 1;
        if !quiet || !r.completed() {
            tell(&format!(
                "[{k}/{total}] {}: {}",
                r.run.out_dir.display(),
                flexbeam::report::outcome_text(&r.outcome)
            ));
        }
    };
    let command_line: Vec<String> = std::env::args().collect();
    let results = flexbeam::report::run_sweep(&runs, jobs, &interrupted, &command_line, &done);
    flexbeam::report::write_sweep_csv(&out, &results)?;
    if !quiet {
        say(&flexbeam::report::sweep_table(
            &results,
            jobs,
            start.elapsed().as_secs_f64(),
        ))?;
    }
    let code = signal.load(Ordering::Relaxed);
    if code != 0 {
        return Ok(Finished::Interrupted(
            u8::try_from(code).unwrap_or(EXIT_SIGINT),
        ));
    }
    let errors = results
        .iter()
        .filter(|r| matches!(r.outcome, flexbeam::report::SweepOutcome::Error(_)))
        .count();
    let failed = results.iter().filter(|r| !r.completed()).count();
    if errors > 0 {
        return Err(CommandError::Sweep {
            errors,
            failed: failed - errors,
            runs: results.len(),
        });
    }
    if failed > 0 {
        tell(&format!(
            "flexbeam: {failed} of {} runs failed",
            results.len()
        ));
    }
    Ok(Finished::failed_if(failed > 0))
}

fn run(cli: Cli) -> Result<Finished, CommandError> {
    match cli.command {
        Command::Run(args) => run_command(args),
        Command::Compare(args) => compare_command(args),
        Command::Static(args) => static_command(args),
        Command::Modes(args) => modes_command(args),
        Command::Campbell(args) => campbell_command(args),
        Command::Check(args) => check_command(args),
        Command::Element(args) => element_command(args),
    }
}

/// `flexbeam run`.
fn run_command(args: RunArgs) -> Result<Finished, CommandError> {
    let RunArgs {
        scene,
        out,
        set,
        sweep,
        jobs,
        quiet,
    } = args;
    if scene.len() > 1 || !sweep.is_empty() {
        return run_sweep(&scene, out, &set, &sweep, jobs, quiet);
    }
    let scene = scene.into_iter().next().expect("clap requires a scene");
    let overrides = overrides(&set)?;
    let out = out.unwrap_or_else(|| flexbeam::report::default_out_dir(&scene));
    let signal = catch_interrupts().map_err(CommandError::Signals)?;
    let show = !quiet && std::io::stderr().is_terminal();
    let bar = show.then(|| {
        let bar = indicatif::ProgressBar::new(1000);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {wide_bar} {percent:>3}% {msg}, ETA {eta}",
            )
            .expect("progress template"),
        );
        bar
    });
    let start = std::time::Instant::now();
    let mut progress = |t: f64, t_end: f64| {
        if let Some(b) = &bar {
            b.set_position((t / t_end * 1000.0) as u64);
            b.set_message(progress_message(t, t_end, start.elapsed().as_secs_f64()));
        }
    };
    let interrupted = || signal.load(std::sync::atomic::Ordering::Relaxed) != 0;
    // A model-range warning goes to standard error when it is
    // raised, in every mode (--quiet hides progress, not what the
    // user should know about the results), above the progress bar.
    let mut warned = |w: &flexbeam::range_watch::RunWarning| {
        let line = format!("flexbeam: warning: {}", w.message);
        match &bar {
            Some(b) => b.suspend(|| eprintln!("{line}")),
            None => eprintln!("{line}"),
        }
    };
    let report = flexbeam::report::run_scene_with(
        &scene,
        &overrides,
        &out,
        flexbeam::report::RunOptions {
            progress: &mut progress,
            interrupted: &interrupted,
            warned: &mut warned,
            command_line: std::env::args().collect(),
        },
    )?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if !quiet {
        say(&flexbeam::report::summary_text(&report))?;
    }
    // A run that did not complete says so on standard error in
    // every mode, --quiet included.
    Ok(match &report.result.outcome {
        Outcome::Completed => Finished::Completed,
        Outcome::Failed { time, failure } => {
            eprintln!(
                "flexbeam: simulation failed at t = {time} s: {failure} (results so far in {})",
                out.display()
            );
            Finished::SimulationFailed
        }
        Outcome::Stopped { time } => {
            eprintln!("flexbeam: simulation stopped at t = {time} s");
            Finished::SimulationFailed
        }
        Outcome::Interrupted { time } => {
            let code = signal.load(std::sync::atomic::Ordering::Relaxed);
            let code = u8::try_from(code).unwrap_or(EXIT_SIGINT);
            eprintln!(
                "flexbeam: interrupted at t = {time} s (results so far in {})",
                out.display()
            );
            Finished::Interrupted(code)
        }
    })
}

/// `flexbeam compare`.
fn compare_command(args: CompareArgs) -> Result<Finished, CommandError> {
    let CompareArgs {
        scene,
        orders,
        kinematics,
        out,
        set,
        quiet,
    } = args;
    let overrides = overrides(&set)?;
    let orders = parse_orders(&orders)?;
    let model = flexbeam::load_scene(&scene, &overrides)?;
    let choices = flexbeam::report::choices(&model, kinematics.as_deref(), orders.as_deref())?;
    let out = out.unwrap_or_else(|| flexbeam::report::default_out_dir(&scene));
    let signal = catch_interrupts().map_err(CommandError::Signals)?;
    let interrupted = || signal.load(std::sync::atomic::Ordering::Relaxed) != 0;
    let reports = flexbeam::report::compare_models_until(
        &scene,
        &overrides,
        &choices,
        &out,
        &mut |_| {},
        &interrupted,
    )?;
    let mut failed = false;
    for r in &reports {
        let this_failed = r.result.outcome != Outcome::Completed;
        if !quiet || this_failed {
            say(&flexbeam::report::summary_text(r))?;
        }
        failed |= this_failed;
    }
    if !quiet {
        say_line(&format!("wrote {}", out.join("orders.png").display()))?;
    }
    if let Some(Outcome::Interrupted { time }) = reports.last().map(|r| &r.result.outcome) {
        let code = signal.load(std::sync::atomic::Ordering::Relaxed);
        let code = u8::try_from(code).unwrap_or(EXIT_SIGINT);
        eprintln!(
            "flexbeam: interrupted at t = {time} s of order {}, {} of {} models run (results so far in {})",
            reports.last().map_or(0, |r| r.model.order),
            reports.len(),
            choices.len(),
            out.display()
        );
        return Ok(Finished::Interrupted(code));
    }
    Ok(Finished::failed_if(failed))
}

/// `flexbeam static`.
fn static_command(args: StaticArgs) -> Result<Finished, CommandError> {
    let StaticArgs {
        scene,
        load_steps,
        out,
        set,
        quiet,
    } = args;
    let overrides = overrides(&set)?;
    let out = out.unwrap_or_else(|| flexbeam::report::default_out_dir(&scene));
    let report = flexbeam::report::run_static(&scene, &overrides, &out, load_steps as usize)?;
    let failed = report.result.outcome != flexbeam::equilibrium::StaticOutcome::Converged;
    if !quiet || failed {
        say(&flexbeam::report::static_text(&report))?;
    }
    Ok(Finished::failed_if(failed))
}

/// `flexbeam modes`.
fn modes_command(args: ModesArgs) -> Result<Finished, CommandError> {
    let ModesArgs {
        scene,
        omega,
        axis,
        count,
        out,
        state_space,
        set,
        quiet,
    } = args;
    let overrides = overrides(&set)?;
    let model = flexbeam::load_scene(&scene, &overrides)?;
    check_count(&model, count)?;
    let out = out.unwrap_or_else(|| flexbeam::report::default_out_dir(&scene));
    let w = omega.unwrap_or_else(|| flexbeam::modal::initial_spin_about(&model, axis));
    if !quiet {
        for note in flexbeam::modal::limitations(&model, axis) {
            tell(&format!("note: {note}"));
        }
    }
    let result = flexbeam::modal::modes_about(&model, axis, w, count)?;
    flexbeam::output::remove_known_files(&out)?;
    let table = flexbeam::report::write_modes(&out, &result)?;
    if !quiet {
        say(&table)?;
    }
    if state_space {
        let ss = flexbeam::modal::state_space_about(&model, axis, w)?;
        let text = flexbeam::report::write_state_space(&out, &ss, count)?;
        if !quiet {
            say(&text)?;
        }
    }
    if !quiet {
        say_line(&format!("wrote {}", out.display()))?;
    }
    Ok(Finished::Completed)
}

/// `flexbeam campbell`.
fn campbell_command(args: CampbellArgs) -> Result<Finished, CommandError> {
    let CampbellArgs {
        scene,
        omega,
        axis,
        count,
        out,
        set,
        quiet,
    } = args;
    let overrides = overrides(&set)?;
    let model = flexbeam::load_scene(&scene, &overrides)?;
    let spins = parse_range(&omega)?;
    check_count(&model, count)?;
    let out = out.unwrap_or_else(|| flexbeam::report::default_out_dir(&scene));
    if !quiet {
        for note in flexbeam::modal::limitations(&model, axis) {
            tell(&format!("note: {note}"));
        }
    }
    let results = flexbeam::modal::campbell_about(&model, axis, &spins, count)?;
    flexbeam::output::remove_known_files(&out)?;
    let zeros = flexbeam::report::write_campbell(&out, &model.title, &results)?;
    if quiet {
        return Ok(Finished::Completed);
    }
    if zeros.is_empty() {
        say_line(&format!(
            "no in-plane frequency reaches zero between {} and {} rad/s",
            spins[0],
            spins[spins.len() - 1]
        ))?;
    }
    for z in zeros {
        say_line(&format!(
            "an in-plane frequency reaches zero at a spin of {z:.6} rad/s (buckling of the linearized model)"
        ))?;
    }
    say_line(&format!("wrote {}", out.display()))?;
    Ok(Finished::Completed)
}

/// `flexbeam check`.
fn check_command(args: CheckArgs) -> Result<Finished, CommandError> {
    let CheckArgs {
        scene,
        set,
        json,
        quiet,
        accuracy,
    } = args;
    let loaded = overrides(&set).and_then(|o| flexbeam::load_scene(&scene, &o));
    let model = match loaded {
        Ok(model) => model,
        Err(e) => {
            // A script reading the JSON learns it too; the error
            // still goes to standard error, and the status is 1.
            if json {
                let report = serde_json::json!({
                    "scene": scene.display().to_string(),
                    "valid": false,
                    "error": e.to_string(),
                });
                say_line(&serde_json::to_string_pretty(&report).expect("JSON prints"))?;
            }
            return Err(e.into());
        }
    };
    let warnings = flexbeam::scene::warnings(&model);
    let plan = flexbeam::report::plan(&model);
    let advice = accuracy
        .map(|a| flexbeam::report::accuracy::advise(&model, a))
        .transpose()?;
    if json {
        let mut report = serde_json::json!({
            "scene": scene.display().to_string(),
            "valid": true,
            "warnings": warnings,
            "plan": plan,
        });
        if let Some(a) = &advice {
            report["advice"] = a.to_json();
        }
        say_line(&serde_json::to_string_pretty(&report).expect("JSON prints"))?;
    } else if !quiet {
        let mut text = format!("{}: valid\n", scene.display());
        for warning in &warnings {
            text.push_str(&format!("warning: {warning}\n"));
        }
        text.push_str(&plan_text(&plan));
        if let Some(a) = &advice {
            text.push_str(&a.text());
        }
        say(&text)?;
    }
    Ok(Finished::Completed)
}

/// `flexbeam element`.
fn element_command(args: ElementArgs) -> Result<Finished, CommandError> {
    let ElementArgs {
        fields,
        kinematics,
        order,
        element,
        rotary_inertia,
        rotation_order,
        input,
        quiet,
    } = args;
    let order = order.unwrap_or_else(|| kinematics.whole_energy_order());
    check_element_flags(fields, element, kinematics, order, rotation_order)?;
    let read_error = |source| CommandError::ReadInput {
        path: input.clone(),
        source,
    };
    let text = if input.as_os_str() == "-" {
        std::io::read_to_string(std::io::stdin()).map_err(read_error)?
    } else {
        std::fs::read_to_string(&input).map_err(read_error)?
    };
    let value: serde_json::Value =
        serde_json::from_str(&text).map_err(|source| CommandError::InputJson {
            path: input.clone(),
            source,
        })?;
    let out = inspect::inspect_with(
        fields,
        element,
        kinematics,
        order,
        rotation_order,
        rotary_inertia,
        &value,
    )
    .map_err(|source| CommandError::Element {
        path: input.clone(),
        source,
    })?;
    if !quiet {
        say_line(&serde_json::to_string_pretty(&out).expect("JSON prints"))?;
    }
    Ok(Finished::Completed)
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(Finished::Completed) => ExitCode::SUCCESS,
        Ok(Finished::SimulationFailed) => ExitCode::from(3),
        Ok(Finished::Interrupted(code)) => ExitCode::from(code),
        Err(e) => {
            tell(&format!("error: {e}"));
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::progress_message;

    #[test]
    fn progress_shows_the_simulated_time_and_rate() {
        assert_eq!(
            progress_message(12.5, 30.0, 5.0),
            "t = 12.500 / 30 s, 2.500 sim-s/s"
        );
        assert_eq!(
            progress_message(0.0, 2.0, 0.0),
            "t = 0.000 / 2 s, 0.000 sim-s/s"
        );
    }
}
