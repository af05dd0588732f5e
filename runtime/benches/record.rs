//! The cost of a record on the Kane spin-up as shipped
//! (`scenes/kane-spin-up.toml`: 12 cubic-axial elements, small-strain
//! measures at their whole energy, order 6, Radau IIA at a fixed step of
//! 0.1 s; docs/benchmarks.md):
//!
//! - `record/evaluate`: `Simulation::record` at the state of t = 20 s (the
//!   joint torque, root forces, energies, tip position and rotation).
//! - `record/csv-row` against `record/csv-row-std`: that record's row written
//!   to a CSV file by `TimeSeriesWriter`, and the same row laid out by Rust's
//!   own `{}` / `{:e}` (the text the writer prints, bit for bit) and written
//!   the same way: the cost of the number formatting, a ratio in one run.
//! - `whole-run/every-<s>`: the whole run, setup included, every record
//!   written to a CSV file as `flexbeam run` writes it, at a record every
//!   0.01 s (3001 records) and every 0.1 s (301).
//!
//! After the criterion runs a table prints, from the fastest of a few
//! direct repetitions in this run: the cost of each piece, the whole runs,
//! and the cost of a record from their difference.

use std::fs::File;
use std::hint::black_box;
use std::io::Write as _;
use std::ops::ControlFlow;
use std::path::PathBuf;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use flexbeam::model::ModelSpec;
use flexbeam::output::TimeSeriesWriter;
use flexbeam::simulate::{Record, RunOptions, Simulation, simulate};
use flexbeam::solve::Step;
use flexbeam_generated::{Kinematics, XyCubicAxialSmallStrainO6};
use flexbeam_tests::support::load_scene;

/// The state of the record benchmark, s: deflected, at the final spin.
const AT: f64 = 20.0;
/// Record intervals of the whole runs, s.
const EVERY: [f64; 2] = [0.01, 0.1];
/// Repetitions of the direct measurements for the table; the fastest
/// counts (the least disturbed by other work on the machine).
const REPEATS: usize = 7;

/// The shipped spin-up with a record every `every` s.
fn spin_up(every: f64) -> ModelSpec {
    let every = format!("{every:?}");
    let spec = load_scene("kane-spin-up.toml", &[("output.every", &every)]);
    assert_eq!(
        (spec.kinematics, spec.order, spec.segments[0].elements),
        (Kinematics::SmallStrain, 6, 12),
        "the benchmark's variant is the scene's"
    );
    spec
}

/// A scratch folder of this process for the CSV files.
fn scratch(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!(
        "flexbeam-bench-record-{}-{name}",
        std::process::id()
    ))
}

/// The fastest of [`REPEATS`] timings of `batch` calls of `f`, s per call.
fn fastest(batch: u32, mut f: impl FnMut()) -> f64 {
    (0..REPEATS)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..batch {
                f();
            }
            start.elapsed().as_secs_f64() / f64::from(batch)
        })
        .fold(f64::INFINITY, f64::min)
}

/// A row as Rust's `{}` (positional range) and `{:e}` print it, one line.
fn std_line(line: &mut String, values: &[f64]) {
    use std::fmt::Write as _;
    line.clear();
    for (k, &x) in values.iter().enumerate() {
        if k > 0 {
            line.push(',');
        }
        let a = x.abs();
        if !x.is_finite() || a == 0.0 || (1e-4..1e16).contains(&a) {
            let _ = write!(line, "{x}");
        } else {
            let _ = write!(line, "{x:e}");
        }
    }
    line.push('\n');
}

fn record(c: &mut Criterion) {
    let spec = spin_up(0.01);
    let mut sim = Simulation::of::<XyCubicAxialSmallStrainO6>(&spec).expect("the model sets up");
    sim.initialize(spec.initial)
        .expect("the initial state exists");
    while sim.state().t < AT - 1e-9 {
        let step = sim.stepper().step();
        assert!(matches!(step, Ok(Step::Accepted { .. })), "{step:?}");
    }
    let values = sim.record().values();
    let columns = Record::columns(false);
    let dir = scratch("rows");
    let mut writer = TimeSeriesWriter::create(&dir, &columns).expect("a scratch CSV");
    let mut file = File::create(dir.join("std.csv")).expect("a scratch CSV");
    let mut line = String::new();

    let mut group = c.benchmark_group("record");
    group.bench_function("evaluate", |b| b.iter(|| black_box(sim.record())));
    group.bench_function("csv-row", |b| {
        b.iter(|| writer.write_row(black_box(&values)).expect("written"))
    });
    group.bench_function("csv-row-std", |b| {
        b.iter(|| {
            std_line(&mut line, black_box(&values));
            file.write_all(line.as_bytes()).expect("written");
        })
    });
    group.finish();

    let evaluate = fastest(2000, || {
        black_box(sim.record());
    });
    let row = fastest(2000, || {
        writer.write_row(black_box(&values)).expect("written")
    });
    let row_std = fastest(2000, || {
        std_line(&mut line, black_box(&values));
        file.write_all(line.as_bytes()).expect("written");
    });

    let mut runs = Vec::new();
    let mut group = c.benchmark_group("whole-run");
    group.sample_size(10);
    for every in EVERY {
        let spec = spin_up(every);
        let dir = scratch(&format!("run-{every}"));
        let once = || {
            let mut w = TimeSeriesWriter::create(&dir, &columns).expect("a scratch CSV");
            let r = simulate(
                black_box(&spec),
                RunOptions::default(),
                &mut |r: &Record| {
                    w.write_row(&r.values()).expect("written");
                    ControlFlow::Continue(())
                },
            )
            .expect("the spin-up runs");
            w.finish().expect("written");
            r
        };
        let first = once();
        group.bench_function(format!("every-{every}"), |b| b.iter(once));
        let wall = fastest(1, || {
            black_box(once());
        });
        runs.push((every, wall, first.records, first.wall_time));
        let _ = std::fs::remove_dir_all(&dir);
    }
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);

    println!(
        "\nrecords of the spin-up (12 cubic-axial elements, small-strain 6, Radau IIA h = 0.1 s), this run, fastest of {REPEATS}:"
    );
    println!(
        "  evaluate a record (t = {AT} s):       {:>8.2} µs",
        evaluate * 1e6
    );
    println!(
        "  write its CSV row:                    {:>8.2} µs",
        row * 1e6
    );
    println!(
        "  the same row by Rust's {{}} / {{:e}}:    {:>8.2} µs  (ratio {:.2})",
        row_std * 1e6,
        row_std / row
    );
    for (every, wall, records, _) in &runs {
        println!(
            "  whole run, a record every {every} s: {:>8.2} ms ({records} records)",
            wall * 1e3
        );
    }
    let (_, w0, n0, _) = runs[0];
    let (_, w1, n1, _) = runs[1];
    println!(
        "  a record from the difference of the runs: {:.2} µs",
        (w0 - w1) / (n0 - n1) as f64 * 1e6
    );
}

criterion_group!(benches, record);
criterion_main!(benches);
