//! The cost of simulating the Kane spin-up (`scenes/kane-spin-up.toml`:
//! L = 10 m, Ω from 0 to 4 rad/s in 15 s, x-y fields, cubic-axial element),
//! order 2 (linear: one solve per step, but the iteration matrix is still
//! assembled and factored every step, the spin varying) against order 4
//! (Newton on exact tangents):
//!
//! - `step/<variant>/<elements>`: one generalized-α step (dt = 2e-3 s) from a
//!   deflected state, during the spin-up (t in [5, 15) s), at 8 and 64
//!   elements: N calls of the public `Stepper::step`, criterion reporting
//!   the time per step (no records).
//! - `whole-run/<variant>`: `simulate` of the whole scene (8 elements,
//!   dt = 2e-3 s, t_end = 30 s, a record every 0.01 s), setup included. The
//!   order-2 model diverges at 4 rad/s (to |tip_v| ~ 1e10 m); the run
//!   still completes, and a linear step costs the same whatever the state.
//!
//! After the criterion runs, a table prints the time per step measured in
//! this run (the fastest of a few repetitions) and the ratio order 4 /
//! order 2.

use std::hint::black_box;
use std::marker::PhantomData;
use std::ops::ControlFlow;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use flexbeam::model::ModelSpec;
use flexbeam::simulate::{Record, RunOptions, Simulation, simulate};
use flexbeam::solve::Step;
use flexbeam_generated::{
    BeamElement, ElementKind, Fields, XyCubicAxialSecondOrderO2, XyCubicAxialSecondOrderO4,
    XyCubicAxialSmallStrainO6,
};
use flexbeam_tests::support::load_scene;

/// Step of every run, s (the scene's).
const DT: f64 = 2e-3;
/// The step benchmark starts from the state at this time, s: deflected,
/// spin 0.78 rad/s and rising.
const START: f64 = 5.0;
/// ... and stays before this time, s (the end of the spin-up: the order-2
/// model diverges at the final 4 rad/s, so its state would grow without
/// bound if the benchmark ran on).
const END: f64 = 15.0;
/// Element counts of the step benchmark.
const STEP_ELEMENTS: [usize; 2] = [8, 64];
/// Element count of the whole-run benchmark.
const RUN_ELEMENTS: usize = 8;

/// The spin-up scene with the measures `kinematics` at `order` with
/// `elements` elements, ending at `t_end`.
fn spin_up(kinematics: &str, order: u8, elements: usize, t_end: f64) -> ModelSpec {
    let (order, elements, dt, t_end) = (
        order.to_string(),
        elements.to_string(),
        format!("{DT:e}"),
        format!("{t_end:?}"),
    );
    load_scene(
        "kane-spin-up.toml",
        &[
            ("model.kinematics", kinematics),
            ("model.order", &order),
            ("model.element", "cubic-axial"),
            ("segment.0.elements", &elements),
            ("solver.integrator", "generalized-alpha"),
            ("solver.adaptive", "false"),
            ("solver.dt", &dt),
            ("solver.t_end", &t_end),
        ],
    )
}

/// Advances `sim` by `steps` accepted fixed steps.
fn advance(sim: &mut Simulation, steps: u64) {
    for _ in 0..steps {
        let step = sim.stepper().step();
        assert!(
            matches!(step, Ok(Step::Accepted { .. })),
            "a fixed step of the spin-up is accepted, got {step:?}"
        );
    }
}

/// A spin-up paused at [`START`], ready to step.
struct SpinUp<K: BeamElement> {
    spec: ModelSpec,
    sim: Simulation,
    _variant: PhantomData<K>,
}

impl<K: BeamElement> SpinUp<K> {
    fn new(elements: usize) -> Self {
        assert_eq!(
            (K::FIELDS, K::ELEMENT),
            (Fields::Xy, ElementKind::CubicAxial),
            "the spin-up scene's variant"
        );
        // t_end beyond END: the run never ends by itself.
        let spec = spin_up(K::KINEMATICS.name(), K::ORDER, elements, 2.0 * END);
        let sim = Self::started(&spec);
        SpinUp {
            spec,
            sim,
            _variant: PhantomData,
        }
    }

    fn started(spec: &ModelSpec) -> Simulation {
        let mut sim = Simulation::of::<K>(spec).expect("the model sets up");
        sim.initialize(spec.initial)
            .expect("the initial state exists");
        advance(&mut sim, (START / DT).round() as u64);
        sim
    }

    /// Wall time of `steps` steps, all within [START, END): a new
    /// simulation is set up (untimed) whenever the next chunk would pass END.
    fn time(&mut self, steps: u64) -> Duration {
        let room = ((END - START) / DT) as u64 - 1;
        let mut left = steps;
        let mut elapsed = Duration::ZERO;
        while left > 0 {
            let mut chunk = left.min(room);
            let ahead = ((END - self.sim.state().t) / DT) as u64;
            if ahead < chunk + 1 {
                self.sim = Self::started(&self.spec);
                chunk = left.min(room);
            }
            let start = Instant::now();
            advance(&mut self.sim, chunk);
            elapsed += start.elapsed();
            left -= chunk;
        }
        elapsed
    }
}

/// Repetitions of the direct measurements for the table; the fastest
/// counts (the least disturbed by other work on the machine).
const REPEATS: usize = 5;

/// Criterion's time per step, and a direct measurement of it for the table:
/// the fastest of [`REPEATS`] batches of about 0.1 s.
fn bench_step<K: BeamElement>(c: &mut Criterion, name: &str, elements: usize) -> f64 {
    let mut stepper = SpinUp::<K>::new(elements);
    c.benchmark_group(format!("step/{name}"))
        .bench_function(BenchmarkId::from_parameter(elements), |b| {
            b.iter_custom(|steps| stepper.time(steps))
        });
    let mut steps = 16;
    while stepper.time(steps).as_secs_f64() < 0.1 {
        steps *= 2;
    }
    (0..REPEATS)
        .map(|_| stepper.time(steps).as_secs_f64() / steps as f64)
        .fold(f64::INFINITY, f64::min)
}

/// Criterion's whole run, and for the table the fastest wall time of
/// [`REPEATS`] more, the steps and the outcome.
fn bench_whole_run(c: &mut Criterion, kinematics: &str, order: u8) -> (f64, u64, String) {
    let spec = spin_up(kinematics, order, RUN_ELEMENTS, 30.0);
    let once = || {
        simulate(
            black_box(&spec),
            RunOptions::default(),
            &mut |r: &Record| {
                black_box(r);
                ControlFlow::Continue(())
            },
        )
        .expect("the spin-up runs")
    };
    let first = once();
    let name = first.variant.clone();
    let mut group = c.benchmark_group("whole-run");
    group.sample_size(10);
    group.bench_function(name, |b| b.iter(once));
    group.finish();
    let wall = (0..REPEATS)
        .map(|_| {
            let start = Instant::now();
            once();
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min);
    let r = first;
    let outcome = format!(
        "{:?}, max|tip_v| = {:.3e} m",
        r.outcome, r.extremes.max_abs_tip_v
    );
    (wall, r.counters.steps, outcome)
}

fn run(c: &mut Criterion) {
    let mut steps = Vec::new();
    for elements in STEP_ELEMENTS {
        let o2 = bench_step::<XyCubicAxialSecondOrderO2>(c, "XyCubicAxialSecondOrderO2", elements);
        let o4 = bench_step::<XyCubicAxialSecondOrderO4>(c, "XyCubicAxialSecondOrderO4", elements);
        let o6 = bench_step::<XyCubicAxialSmallStrainO6>(c, "XyCubicAxialSmallStrainO6", elements);
        steps.push((elements, o2, o4, o6));
    }
    let models = [
        ("second-order", 2),
        ("second-order", 4),
        ("small-strain", 4),
        ("small-strain", 6),
    ];
    let runs: Vec<_> = models
        .iter()
        .map(|&(kinematics, order)| bench_whole_run(c, kinematics, order))
        .collect();

    println!(
        "\none generalized-α step (dt = {DT:e} s) from the deflected spin-up, t in [{START}, {END}) s, this run:"
    );
    println!(
        "{:>8} {:>22} {:>22} {:>22} {:>8} {:>8}",
        "elements",
        "second-order 2 [µs]",
        "second-order 4 [µs]",
        "small-strain 6 [µs]",
        "4 / 2",
        "6 / 2"
    );
    for (elements, o2, o4, o6) in steps {
        println!(
            "{elements:>8} {:>22.2} {:>22.2} {:>22.2} {:>8.2} {:>8.2}",
            o2 * 1e6,
            o4 * 1e6,
            o6 * 1e6,
            o4 / o2,
            o6 / o2
        );
    }
    println!(
        "\nwhole Kane spin-up ({RUN_ELEMENTS} elements, dt = {DT:e} s, t_end = 30 s), this run:"
    );
    println!(
        "{:>22} {:>10} {:>8} {:>12}  outcome",
        "model", "wall [s]", "steps", "µs / step"
    );
    for ((kinematics, order), (wall, n, outcome)) in models.iter().zip(&runs) {
        println!(
            "{:>22} {wall:>10.3} {n:>8} {:>12.2}  {outcome}",
            format!("{kinematics} {order}"),
            wall * 1e6 / *n as f64
        );
    }
    println!(
        "ratios to second-order 2: {:.2}, {:.2}, {:.2}",
        runs[1].0 / runs[0].0,
        runs[2].0 / runs[0].0,
        runs[3].0 / runs[0].0
    );
}

criterion_group!(benches, run);
criterion_main!(benches);
