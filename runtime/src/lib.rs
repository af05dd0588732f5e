//! flexbeam: simulation of moving, length-variable, nonlinear elastic beams.
//!
//! The runtime links the generated element kernels (`flexbeam-generated`),
//! assembles them, integrates in time and writes results. It never derives
//! mechanics itself: the formulation lives in the generator.

pub mod equilibrium;
pub mod inspect;
pub mod mesh;
pub mod modal;
pub mod model;
pub mod motion;
pub mod output;
pub mod range_watch;
pub mod reference;
pub mod report;
pub mod scene;
pub mod simulate;
pub mod solve;
pub mod system;

pub use model::{InitialState, IntegratorKind, ModelSpec, SolverSpec};
pub use output::OutputError;
pub use report::{RunError, RunReport, run_scene};
pub use scene::{Scene, SceneError, load as load_scene};
