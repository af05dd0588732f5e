//! flexbeam: simulation of moving, length-variable, nonlinear elastic beams.
//!
//! The runtime links the generated element kernels (`flexbeam-generated`),
//! assembles them, integrates in time and writes results. It never derives
//! mechanics itself: the formulation lives in the generator.
//!
//! As a library: load a scene (or build a [`ModelSpec`] in code), set up a
//! [`simulate::Simulation`] and either run it to its end with a record every
//! output interval or step it yourself, changing its inputs between steps
//! (the hub torque, a load's scale) and reading its state:
//!
//! ```
//! use flexbeam::simulate::Simulation;
//! use flexbeam::solve::Step;
//! use std::path::Path;
//!
//! let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/kane-spin-up.toml");
//! // The first second of the spin-up.
//! let spec = flexbeam::load_scene(&scene, &[("solver.t_end", "1.0")])?;
//! let mut sim = Simulation::new(&spec)?;
//! sim.initialize(spec.initial)?;
//! while sim.step()? != Step::AtStopTime {}
//! let (system, state) = sim.system_and_state();
//! let tip = system.tip_displacement(&state.q);
//! assert_eq!(state.t, 1.0);
//! // The hub starts turning: the tip lags behind (v < 0).
//! assert!(tip[1] < 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! `runtime/examples/` has a whole run and a controller in the loop.

pub use flexbeam_system::{mesh, model, motion, reference, system};

pub mod equilibrium;
pub mod inspect;
pub mod modal;
pub mod output;
pub mod range_watch;
pub mod report;
pub mod scene;
pub mod simulate;
pub mod solve;

pub use model::{InitialState, IntegratorKind, ModelSpec, SolverSpec};
pub use output::OutputError;
pub use report::{RunError, RunReport, run_scene};
pub use scene::{Scene, SceneError, load as load_scene};

#[cfg(test)]
mod system_checks;
