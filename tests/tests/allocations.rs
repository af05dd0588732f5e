//! A step allocates nothing: after a few warm-up steps (the workspaces are
//! allocated when the stepper is built and on the first steps), N further
//! calls of the public `Stepper::step` make no allocation, counted by a
//! counting global allocator, for every integrator with an iteration
//! matrix and each of its paths: generalized-α on a nonlinear model (the
//! reused iteration matrix and full Newton), on a linear model whose
//! matrices vary (factored every step) and on one whose matrices are
//! constant (factored once), on a hub and on a deploying arm; Radau IIA at
//! fixed and adaptive steps; the energy-conserving midpoint scheme on the
//! same nonlinear (both Newton policies), linear, hub and deploying cases;
//! RODAS4 at fixed and adaptive steps, linear with constant matrices, on a
//! hub and on a deploying arm. A record (`Simulation::record`: the joint
//! torque, root forces, energies, tip position and rotation) and the
//! writing of its CSV row allocate nothing either, on the spin-up with a
//! tip mass and a payload, on a hub and on a deploying arm.
//!
//! The allocator counts every thread's allocations, so this binary holds a
//! single test: nothing else runs while it counts. The harness's own thread
//! still books the test in while it starts (4 allocations counted in the
//! first case on a loaded machine), so each case is counted twice and the
//! smaller count is taken: an allocation made by a step shows in both.

use flexbeam::model::ModelSpec;
use flexbeam::output::TimeSeriesWriter;
use flexbeam::simulate::{Record, Simulation};
use flexbeam::solve::{Step, Stepper};
use flexbeam_generated::{BeamElement, XyCubicAxialSmallStrainO2, XyCubicAxialSmallStrainO4};
use flexbeam_tests::support::load_scene;
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};
use std::alloc::System;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// Steps before counting: the first steps size the workspaces that grow on
/// first use, and a new iteration matrix is formed on the first step.
const WARM_UP: usize = 20;
/// Steps counted.
const COUNTED: usize = 200;

/// What [`allocations_of`] counts: allocations, reallocations, accepted
/// steps, factorizations.
type Count = (usize, usize, u64, u64);

/// A case: its name, its model and the counting run of its variant.
type Case = (&'static str, ModelSpec, fn(&ModelSpec) -> Count);

/// The allocations (and reallocations) of `COUNTED` steps of `model` after
/// `WARM_UP` steps, with the steps accepted and rejected among them.
fn allocations_of<K: BeamElement>(model: &ModelSpec) -> Count {
    let mut stepper = Stepper::of::<K>(model).unwrap();
    stepper.initialize(model.initial).unwrap();
    stepper.set_stop_time(f64::INFINITY);
    for _ in 0..WARM_UP {
        stepper.step().unwrap();
    }
    let before = stepper.counters();
    let region = Region::new(GLOBAL);
    for _ in 0..COUNTED {
        let step = stepper.step();
        assert!(
            matches!(step, Ok(Step::Accepted { .. } | Step::Rejected { .. })),
            "{step:?}"
        );
    }
    let change = region.change();
    let after = stepper.counters();
    (
        change.allocations,
        change.reallocations,
        after.steps - before.steps,
        after.factorizations - before.factorizations,
    )
}

/// The allocations (and reallocations) of `COUNTED` records after
/// `WARM_UP` steps, each record's row written to a CSV file, with the
/// records made (in the place of the steps; no factorization).
fn record_allocations_of<K: BeamElement>(model: &ModelSpec) -> Count {
    let mut sim = Simulation::of::<K>(model).unwrap();
    sim.initialize(model.initial).unwrap();
    sim.stepper().set_stop_time(f64::INFINITY);
    for _ in 0..WARM_UP {
        sim.stepper().step().unwrap();
    }
    let dir = std::env::temp_dir().join(format!("flexbeam-allocations-{}", std::process::id()));
    let columns = Record::columns(sim.record().hub.is_some());
    let mut writer = TimeSeriesWriter::create(&dir, &columns).unwrap();
    let values = sim.record().values();
    let region = Region::new(GLOBAL);
    for _ in 0..COUNTED {
        std::hint::black_box(sim.record());
        writer.write_row(std::hint::black_box(&values)).unwrap();
    }
    let change = region.change();
    drop(writer);
    let _ = std::fs::remove_dir_all(&dir);
    (change.allocations, change.reallocations, COUNTED as u64, 0)
}

#[test]
fn steps_allocate_nothing_after_warm_up() {
    // The counter sees an allocation.
    let probe = Region::new(GLOBAL);
    let boxed = std::hint::black_box(vec![1.0f64; 16]);
    assert!(probe.change().allocations >= 1, "the allocator counts");
    drop(boxed);
    let spin_up = |overrides: &[(&str, &str)]| {
        // Generalized-α at dt = 2e-3 s unless a case says otherwise (the
        // scene ships Radau IIA).
        let mut all = vec![
            ("model.kinematics", "small-strain"),
            ("model.element", "cubic-axial"),
            ("segment.0.elements", "12"),
            ("solver.integrator", "generalized-alpha"),
            ("solver.rho_inf", "0.9"),
            ("solver.dt", "2e-3"),
        ];
        all.extend_from_slice(overrides);
        load_scene("kane-spin-up.toml", &all)
    };
    let cases: Vec<Case> = vec![
        (
            "generalized-α, order 4, reused iteration matrix",
            spin_up(&[("model.order", "4"), ("solver.jacobian", "reuse")]),
            allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
        (
            "generalized-α, order 4, full Newton",
            spin_up(&[("model.order", "4"), ("solver.jacobian", "every-iteration")]),
            allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
        (
            "generalized-α, adaptive, order 4",
            spin_up(&[
                ("model.order", "4"),
                ("solver.adaptive", "true"),
                ("solver.tolerance", "1e-6"),
            ]),
            allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
        (
            "generalized-α, linear, spin varying",
            spin_up(&[("model.order", "2")]),
            allocations_of::<XyCubicAxialSmallStrainO2>,
        ),
        (
            "generalized-α, linear, constant spin",
            spin_up(&[("model.order", "2"), ("motion.omega_z", "1.0")]),
            allocations_of::<XyCubicAxialSmallStrainO2>,
        ),
        (
            "Radau IIA, fixed steps",
            spin_up(&[
                ("model.order", "4"),
                ("solver.integrator", "radau5"),
                ("solver.dt", "0.05"),
            ]),
            allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
        (
            "Radau IIA, adaptive",
            spin_up(&[
                ("model.order", "4"),
                ("solver.integrator", "radau5"),
                ("solver.adaptive", "true"),
                ("solver.tolerance", "1e-8"),
                ("solver.dt", "0.01"),
            ]),
            allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
        (
            "RODAS4, fixed steps",
            spin_up(&[
                ("model.order", "4"),
                ("solver.integrator", "rodas4"),
                ("solver.dt", "0.05"),
            ]),
            allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
        (
            "RODAS4, adaptive",
            spin_up(&[
                ("model.order", "4"),
                ("solver.integrator", "rodas4"),
                ("solver.adaptive", "true"),
                ("solver.tolerance", "1e-7"),
                ("solver.dt", "0.01"),
            ]),
            allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
        (
            "RODAS4, linear, constant spin",
            spin_up(&[
                ("model.order", "2"),
                ("motion.omega_z", "1.0"),
                ("solver.integrator", "rodas4"),
                ("solver.dt", "0.05"),
            ]),
            allocations_of::<XyCubicAxialSmallStrainO2>,
        ),
        (
            "RODAS4, hub",
            load_scene(
                "robot-arm.toml",
                &[
                    ("model.kinematics", "small-strain"),
                    ("model.order", "4"),
                    ("solver.integrator", "rodas4"),
                ],
            ),
            allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
        (
            "RODAS4, deploying arm",
            load_scene(
                "telescopic-arm-deploy.toml",
                &[
                    ("model.order", "4"),
                    ("solver.t_end", "30.0"),
                    ("solver.integrator", "rodas4"),
                ],
            ),
            allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
        (
            "generalized-α, hub",
            load_scene(
                "robot-arm.toml",
                &[("model.kinematics", "small-strain"), ("model.order", "4")],
            ),
            allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
        (
            "generalized-α, deploying arm",
            load_scene(
                "telescopic-arm-deploy.toml",
                &[("model.order", "4"), ("solver.t_end", "30.0")],
            ),
            allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
        (
            "energy-conserving, order 4, full Newton",
            spin_up(&[
                ("model.order", "4"),
                ("solver.integrator", "energy-conserving"),
            ]),
            allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
        (
            "energy-conserving, order 4, reused iteration matrix",
            spin_up(&[
                ("model.order", "4"),
                ("solver.integrator", "energy-conserving"),
                ("solver.jacobian", "reuse"),
            ]),
            allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
        (
            "energy-conserving, linear, constant spin",
            spin_up(&[
                ("model.order", "2"),
                ("motion.omega_z", "1.0"),
                ("solver.integrator", "energy-conserving"),
            ]),
            allocations_of::<XyCubicAxialSmallStrainO2>,
        ),
        (
            "energy-conserving, hub",
            load_scene(
                "robot-arm.toml",
                &[
                    ("model.kinematics", "small-strain"),
                    ("model.order", "4"),
                    ("solver.integrator", "energy-conserving"),
                ],
            ),
            allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
        (
            "energy-conserving, deploying arm",
            load_scene(
                "telescopic-arm-deploy.toml",
                &[
                    ("model.order", "4"),
                    ("solver.t_end", "30.0"),
                    ("solver.integrator", "energy-conserving"),
                ],
            ),
            allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
        (
            "records, spin-up with a tip mass and a payload",
            {
                let mut spec = spin_up(&[("model.order", "4")]);
                spec.tip_mass = 2.0;
                spec.tip_rotary_inertia = [1e-3, 2e-3, 3e-3];
                spec
            },
            record_allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
        (
            "records, hub",
            load_scene(
                "robot-arm.toml",
                &[("model.kinematics", "small-strain"), ("model.order", "4")],
            ),
            record_allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
        (
            "records, deploying arm",
            load_scene(
                "telescopic-arm-deploy.toml",
                &[("model.order", "4"), ("solver.t_end", "30.0")],
            ),
            record_allocations_of::<XyCubicAxialSmallStrainO4>,
        ),
    ];
    let mut failures = Vec::new();
    for (name, model, count) in &cases {
        let first = count(model);
        let second = count(model);
        let (allocations, reallocations, steps, factorizations) =
            if second.0 + second.1 < first.0 + first.1 {
                second
            } else {
                first
            };
        assert!(steps > 0, "{name}: no step accepted");
        println!(
            "{name}: {allocations} allocations, {reallocations} reallocations in {COUNTED} attempts \
             ({steps} accepted, {factorizations} factorizations)"
        );
        if allocations + reallocations != 0 {
            failures.push(format!(
                "{name}: {allocations} allocations and {reallocations} reallocations"
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
