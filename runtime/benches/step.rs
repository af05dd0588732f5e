//! The cost of one step against the cost of its parts, on the Kane spin-up
//! (`scenes/kane-spin-up.toml`, 12 cubic-axial elements, small-strain
//! measures at order 4, the setting), from the state at t = 5 s
//! (deflected, spinning at 0.78 rad/s and rising):
//!
//! - `step/generalized-alpha-reuse` and `step/generalized-alpha-every-iteration`:
//!   one fixed generalized-α step of 2e-3 s (`Stepper::step`), with the
//!   iteration matrix reused (simplified Newton, the default) and formed
//!   every iteration (full Newton);
//! - `step/radau5`: one fixed Radau IIA step of 0.05 s;
//! - `parts/...`: the parts a generalized-α step cannot do without, each
//!   alone: the element loop of the state-dependent kernels with the
//!   tangent (`BeamSystem::add_nonlinear` with a matrix: every element's
//!   nonlinear strain residual and tangent, scattered), the same loop
//!   without the tangent (residual only), the assembly of the time-varying
//!   parts at a new time (reference-motion kernels of every element), the
//!   full residual (`BeamSystem::residual`: the banded products and the
//!   residual-only loop), the banded LU factorization of the iteration
//!   matrix and one solve with it.
//!
//! - the whole spin-up (30 s, a record every 0.01 s) at dt = 2e-3 s with
//!   each Jacobian policy, against a full-Newton reference run at
//!   dt = 2.5e-4 s (its
//!   time-step error (1/8)² of the runs'): wall time (the fastest of a few
//!   runs), steps, Newton iterations, factorizations and, for every output
//!   column, the largest deviation from the reference relative to the
//!   column's largest magnitude, and between the two policies.
//!
//! After the criterion runs a table prints the times measured in this run
//! (the fastest of a few batches) and the ratio of a step to the sum of
//! its necessary parts: for full Newton per iteration (time-varying
//! assembly + element loop with tangent + residual + factor + solve), for
//! the reused matrix (time-varying assembly + residual + solve per
//! iteration, and the factorizations as counted).

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use flexbeam::model::ModelSpec;
use flexbeam::simulate::{Outcome, Record, RunOptions, RunResult, simulate};
use flexbeam::solve::{Step, Stepper};
use flexbeam::system::Assembly;
use flexbeam_generated::XyCubicAxialSmallStrainO4 as Variant;
use flexbeam_tests::support::load_scene;
use std::ops::ControlFlow;

/// The state every measurement starts from, s.
const START: f64 = 5.0;
/// Generalized-α's step, s.
const DT: f64 = 2e-3;
/// Radau IIA's step, s.
const RADAU_DT: f64 = 0.05;
/// Elements of the mesh.
const ELEMENTS: usize = 12;
/// Batches per direct measurement; the fastest counts.
const REPEATS: usize = 5;

fn spin_up(integrator: &str, dt: f64, jacobian: &str) -> ModelSpec {
    let (dt, elements) = (format!("{dt:e}"), ELEMENTS.to_string());
    load_scene(
        "kane-spin-up.toml",
        &[
            ("model.kinematics", "small-strain"),
            ("model.order", "4"),
            ("model.element", "cubic-axial"),
            ("segment.0.elements", &elements),
            ("solver.integrator", integrator),
            ("solver.adaptive", "false"),
            ("solver.dt", &dt),
            ("solver.jacobian", jacobian),
            ("solver.t_end", "1000.0"),
        ],
    )
}

/// A stepper at [`START`].
fn started(spec: &ModelSpec) -> Stepper {
    let mut stepper = Stepper::of::<Variant>(spec).expect("the model sets up");
    stepper.initialize(spec.initial).expect("the initial state");
    stepper.set_stop_time(START);
    while !stepper.at_stop_time() {
        stepper.step().expect("the spin-up steps");
    }
    stepper.set_stop_time(f64::INFINITY);
    stepper
}

fn step(stepper: &mut Stepper) {
    let step = stepper.step();
    assert!(matches!(step, Ok(Step::Accepted { .. })), "{step:?}");
}

/// The fastest of [`REPEATS`] batches of about 0.05 s of `f`, per call, s.
fn fastest(mut f: impl FnMut()) -> f64 {
    let mut calls = 8;
    loop {
        let start = Instant::now();
        for _ in 0..calls {
            f();
        }
        if start.elapsed().as_secs_f64() > 0.05 {
            break;
        }
        calls *= 2;
    }
    (0..REPEATS)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..calls {
                f();
            }
            start.elapsed().as_secs_f64() / calls as f64
        })
        .fold(f64::INFINITY, f64::min)
}

/// A step's time and its Newton iterations and factorizations per step,
/// over the steps the measurement took.
struct StepCost {
    time: f64,
    iterations: f64,
    factorizations: f64,
}

fn bench_step(c: &mut Criterion, name: &str, spec: &ModelSpec) -> StepCost {
    let mut stepper = started(spec);
    c.bench_function(&format!("step/{name}"), |b| b.iter(|| step(&mut stepper)));
    let before = stepper.counters();
    let time = fastest(|| step(&mut stepper));
    let after = stepper.counters();
    let steps = (after.steps - before.steps) as f64;
    StepCost {
        time,
        iterations: (after.newton_iterations - before.newton_iterations) as f64 / steps,
        factorizations: (after.factorizations - before.factorizations) as f64 / steps,
    }
}

/// The parts' times, s: element loop with tangent, without, time-varying
/// assembly, residual, factor, solve.
struct Parts {
    loop_with_tangent: f64,
    loop_residual: f64,
    assembly: f64,
    residual: f64,
    factor: f64,
    solve: f64,
}

fn bench_parts(c: &mut Criterion, spec: &ModelSpec) -> Parts {
    let mut stepper = started(spec);
    let (system, parts, state) = stepper.system_and_parts();
    let state = state.clone();
    let n = state.q.len();
    let mut r = vec![0.0; n];
    let mut matrix = system.new_matrix();
    let c_q = 1e-6;
    let mut with_tangent = || {
        matrix.zero();
        r.fill(0.0);
        system.add_nonlinear(black_box(&state.q), &mut r, Some((&mut matrix, c_q)));
    };
    c.bench_function("parts/element-loop-with-tangent", |b| {
        b.iter(&mut with_tangent)
    });
    let loop_with_tangent = fastest(&mut with_tangent);
    let mut residual_only = || {
        r.fill(0.0);
        system.add_nonlinear(black_box(&state.q), &mut r, None);
    };
    c.bench_function("parts/element-loop-residual", |b| {
        b.iter(&mut residual_only)
    });
    let loop_residual = fastest(&mut residual_only);
    // Two times in turn, so that every call assembles.
    let mut k = 0u64;
    let mut assemble = || {
        k += 1;
        let t = state.t + DT * (k % 2) as f64;
        system.assemble(t, parts, Assembly::TimeVarying);
    };
    c.bench_function("parts/assemble-time-varying", |b| b.iter(&mut assemble));
    let assembly = fastest(&mut assemble);
    system.assemble(state.t, parts, Assembly::TimeVarying);
    let mut full_residual = || {
        system.residual(
            parts,
            black_box(&state.q),
            &state.q_dot,
            &state.q_ddot,
            &mut r,
        );
    };
    c.bench_function("parts/residual", |b| b.iter(&mut full_residual));
    let residual = fastest(&mut full_residual);
    // The iteration matrix S = M + c_v (D + G) + c_q (K + K_ref + K_nl).
    let (c_v, c_q) = (1e-3, 1e-6);
    let mut s = system.new_matrix();
    s.add_scaled(1.0, &parts.mass);
    s.add_scaled(c_v, &parts.damping);
    s.add_scaled(c_v, &parts.gyroscopic);
    s.add_scaled(c_q, &parts.stiffness);
    s.add_scaled(c_q, &parts.reference_stiffness);
    system.add_nonlinear(&state.q, &mut r, Some((&mut s, c_q)));
    let mut work = s.clone();
    let mut factor = || {
        work.copy_from(&s);
        work.factor().expect("the iteration matrix factors");
    };
    c.bench_function("parts/factor", |b| b.iter(&mut factor));
    let factor_time = fastest(&mut factor);
    let copy_time = fastest(|| work.copy_from(black_box(&s)));
    work.copy_from(&s);
    work.factor().unwrap();
    let rhs: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
    let mut x = rhs.clone();
    let mut solve = || {
        x.copy_from_slice(&rhs);
        work.solve(&mut x);
    };
    c.bench_function("parts/solve", |b| b.iter(&mut solve));
    let solve = fastest(&mut solve);
    Parts {
        loop_with_tangent,
        loop_residual,
        assembly,
        residual,
        factor: (factor_time - copy_time).max(0.0),
        solve,
    }
}

fn us(x: f64) -> String {
    format!("{:8.2} µs", x * 1e6)
}

fn steps(c: &mut Criterion) {
    let reuse = bench_step(
        c,
        "generalized-alpha-reuse",
        &spin_up("generalized-alpha", DT, "reuse"),
    );
    let full = bench_step(
        c,
        "generalized-alpha-every-iteration",
        &spin_up("generalized-alpha", DT, "every-iteration"),
    );
    let radau = bench_step(c, "radau5", &spin_up("radau5", RADAU_DT, "reuse"));
    let p = bench_parts(c, &spin_up("generalized-alpha", DT, "reuse"));
    println!(
        "\nOne step of the Kane spin-up, {ELEMENTS} cubic-axial elements, small-strain order 4, from t = {START} s (measured in this run):"
    );
    println!(
        "  element loop, residual + tangent  {}",
        us(p.loop_with_tangent)
    );
    println!(
        "  element loop, residual only       {}",
        us(p.loop_residual)
    );
    println!("  time-varying assembly             {}", us(p.assembly));
    println!("  residual (products + loop)        {}", us(p.residual));
    println!("  banded LU factorization           {}", us(p.factor));
    println!("  banded solve                      {}", us(p.solve));
    let full_parts =
        p.assembly + full.iterations * (p.loop_with_tangent + p.residual + p.factor + p.solve);
    println!(
        "  gen-α every iteration: {} per step, {:.2} iterations, {:.3} factorizations; necessary parts {}: ratio {:.2}",
        us(full.time),
        full.iterations,
        full.factorizations,
        us(full_parts),
        full.time / full_parts
    );
    let reuse_parts = p.assembly
        + reuse.iterations * (p.residual + p.solve)
        + reuse.factorizations * (p.loop_with_tangent + p.factor);
    println!(
        "  gen-α reuse:           {} per step, {:.2} iterations, {:.3} factorizations; necessary parts {}: ratio {:.2}",
        us(reuse.time),
        reuse.iterations,
        reuse.factorizations,
        us(reuse_parts),
        reuse.time / reuse_parts
    );
    println!(
        "  against the kernels and the banded solver alone (element loop with tangent + factor + solve = {}): every iteration {:.2}, reuse {:.2}",
        us(p.loop_with_tangent + p.factor + p.solve),
        full.time / (p.loop_with_tangent + p.factor + p.solve),
        reuse.time / (p.loop_with_tangent + p.factor + p.solve)
    );
    println!(
        "  radau5 (h = {RADAU_DT} s): {} per step, {:.2} iterations, {:.3} factorizations (real + complex); {:.1} gen-α reuse steps cover one",
        us(radau.time),
        radau.iterations,
        radau.factorizations,
        RADAU_DT / DT
    );
}

/// The spin-up's records and its result.
fn whole_run(spec: &ModelSpec) -> (Vec<Vec<f64>>, RunResult) {
    let mut rows = Vec::new();
    let result = simulate(spec, RunOptions::default(), &mut |r: &Record| {
        rows.push(r.values());
        ControlFlow::Continue(())
    })
    .expect("the spin-up sets up");
    assert_eq!(result.outcome, Outcome::Completed);
    (rows, result)
}

/// For each column, the largest |a − b| over the records relative to the
/// largest |b| (None for a column that is 0 throughout).
fn deviations(a: &[Vec<f64>], b: &[Vec<f64>]) -> Vec<Option<f64>> {
    assert_eq!(a.len(), b.len(), "the runs record at the same times");
    (0..b[0].len())
        .map(|c| {
            let scale = b.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
            let worst = a
                .iter()
                .zip(b)
                .map(|(x, y)| (x[c] - y[c]).abs())
                .fold(0.0, f64::max);
            (scale > 0.0).then_some(worst / scale)
        })
        .collect()
}

fn whole_runs() {
    let whole = |dt: f64, jacobian: &str| {
        let mut spec = spin_up("generalized-alpha", dt, jacobian);
        spec.solver.t_end = 30.0;
        spec.solver.dt_max = 30.0;
        spec
    };
    let (reference, ref_result) = whole_run(&whole(2.5e-4, "every-iteration"));
    println!(
        "\nThe whole spin-up (30 s, {ELEMENTS} cubic-axial elements, small-strain order 4), dt = {DT} s, against dt = 2.5e-4 s ({} steps, {:.2} s):",
        ref_result.counters.steps, ref_result.wall_time
    );
    let mut runs = Vec::new();
    for jacobian in ["every-iteration", "reuse"] {
        let spec = whole(DT, jacobian);
        let (rows, first) = whole_run(&spec);
        let wall = (0..3)
            .map(|_| whole_run(&spec).1.wall_time)
            .fold(first.wall_time, f64::min);
        let c = first.counters;
        let error = deviations(&rows, &reference);
        println!(
            "  {jacobian:<16} {:7.3} s wall, {} steps, {} Newton iterations, {} factorizations; tip_v error {:.3e}",
            wall,
            c.steps,
            c.newton_iterations,
            c.factorizations,
            error[2].unwrap_or(0.0)
        );
        runs.push((jacobian, rows, wall, error));
    }
    println!(
        "  wall time every-iteration / reuse: {:.2}",
        runs[0].2 / runs[1].2
    );
    let between = deviations(&runs[1].1, &runs[0].1);
    println!(
        "  column                 error every-iteration   error reuse   reuse vs every-iteration"
    );
    for (c, name) in Record::COLUMNS.iter().enumerate().skip(1) {
        let show = |x: Option<f64>| x.map_or("—".to_owned(), |x| format!("{x:.3e}"));
        if runs[0].3[c].is_none() && between[c].is_none() {
            continue;
        }
        println!(
            "  {name:<22} {:>22} {:>13} {:>26}",
            show(runs[0].3[c]),
            show(runs[1].3[c]),
            show(between[c])
        );
    }
}

fn runs(_: &mut Criterion) {
    whole_runs();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = steps, runs
}
criterion_main!(benches);
