//! What the length variation costs per step: the deploying telescopic arm
//! (`scenes/telescopic-arm-deploy.toml`: three tubes of 4 elements, tubes 2
//! and 3 sliding out while the joint spins up to 2 rad/s) against the same
//! arm at fixed length (`scenes/telescopic-arm.toml`), one generalized-α
//! step (dt = 2e-3 s) at a time, during the deployment (t in [6, 10) s,
//! both tubes moving), orders 2 and 4.
//!
//! A varying length makes every step reassemble the mass and the linear
//! stiffness (they depend on the element lengths) and evaluate the flow
//! kernels; a fixed length assembles the mass and stiffness once. Both
//! refactor the iteration matrix every step (the spin varies).
//!
//! `telescopic/<order>/<fixed|deploying>` time single steps of the public
//! `Stepper` (each sample a run of steps from the state reached at t = 6 s, a fresh start whenever
//! the next steps would pass t = 10 s); after the criterion runs a table
//! prints the time per step measured here (the fastest of a few
//! repetitions of 500 steps) and the ratio deploying / fixed.

use std::hint::black_box;
use std::marker::PhantomData;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use flexbeam::model::{InitialState, ModelSpec};
use flexbeam::solve::{Step, Stepper};
use flexbeam_generated::{BeamElement, XyCubicAxialSecondOrderO2, XyCubicAxialSecondOrderO4};
use flexbeam_tests::support::load_scene;

/// Step, s (the scenes').
const DT: f64 = 2e-3;
/// The steps timed lie in [START, END), s: both outer tubes slide there.
const START: f64 = 6.0;
/// See [`START`].
const END: f64 = 10.0;

fn load(name: &str, order: u8) -> ModelSpec {
    let order = order.to_string();
    load_scene(name, &[("model.order", &order), ("solver.dt", "2e-3")])
}

/// A run of the scene, advanced with the public stepper.
struct Arm<K: BeamElement> {
    spec: ModelSpec,
    stepper: Stepper,
    _variant: PhantomData<K>,
}

impl<K: BeamElement> Arm<K> {
    fn new(spec: &ModelSpec) -> Self {
        assert!(!spec.solver.adaptive, "the benchmark times fixed steps");
        let mut stepper = Stepper::of::<K>(spec).expect("the model sets up");
        stepper
            .initialize(InitialState::Rest)
            .expect("the initial state exists");
        let mut s = Arm {
            spec: spec.clone(),
            stepper,
            _variant: PhantomData,
        };
        while s.stepper.state().t < START - 0.5 * DT {
            s.step();
        }
        s
    }

    fn step(&mut self) {
        let step = self.stepper.step();
        assert!(
            matches!(step, Ok(Step::Accepted { .. })),
            "the step converges, got {step:?}"
        );
    }

    /// Wall time of `steps` steps within [START, END): a fresh run
    /// (untimed) whenever the next chunk would pass END.
    fn time(&mut self, steps: u64) -> Duration {
        let mut total = Duration::ZERO;
        let mut left = steps;
        while left > 0 {
            let room = ((END - self.stepper.state().t) / DT).floor() as u64;
            if room == 0 {
                *self = Arm::new(&self.spec);
                continue;
            }
            let chunk = left.min(room);
            let start = Instant::now();
            for _ in 0..chunk {
                self.step();
            }
            total += start.elapsed();
            black_box(&self.stepper.state().q);
            left -= chunk;
        }
        total
    }
}

/// Seconds per step: the fastest of five runs of 500 steps.
fn per_step<K: BeamElement>(spec: &ModelSpec) -> f64 {
    let mut s = Arm::<K>::new(spec);
    (0..5)
        .map(|_| s.time(500).as_secs_f64() / 500.0)
        .fold(f64::INFINITY, f64::min)
}

fn bench_variant<K: BeamElement>(c: &mut Criterion, table: &mut Vec<(u8, f64, f64)>) {
    let fixed = load("telescopic-arm.toml", K::ORDER);
    let deploying = load("telescopic-arm-deploy.toml", K::ORDER);
    let mut group = c.benchmark_group(format!("telescopic/order-{}", K::ORDER));
    for (name, spec) in [("fixed", &fixed), ("deploying", &deploying)] {
        let mut s = Arm::<K>::new(spec);
        group.bench_function(name, |b| b.iter_custom(|iters| s.time(iters)));
    }
    group.finish();
    table.push((K::ORDER, per_step::<K>(&fixed), per_step::<K>(&deploying)));
}

fn benches(c: &mut Criterion) {
    let mut table = Vec::new();
    bench_variant::<XyCubicAxialSecondOrderO2>(c, &mut table);
    bench_variant::<XyCubicAxialSecondOrderO4>(c, &mut table);
    println!(
        "\ntelescopic arm, 12 elements, dt = {DT} s, steps in t = [{START}, {END}) s:\n\
         order  fixed [µs/step]  deploying [µs/step]  deploying / fixed"
    );
    for (order, fixed, deploying) in table {
        println!(
            "{order:>5}  {:>15.2}  {:>19.2}  {:>17.2}",
            fixed * 1e6,
            deploying * 1e6,
            deploying / fixed
        );
    }
}

criterion_group!(telescopic, benches);
criterion_main!(telescopic);
