//! End-to-end validation of flexbeam against analytic and published results.
//!
//! The library part serves the tests in `tests/tests/` and the runtime's
//! integration tests and benchmarks (a dev-dependency of `flexbeam`):
//! - [`oracle`]: mechanics derived independently of the runtime and the
//!   generator (run-time quadrature of the element, the exact-kinematics
//!   element, a dense static cantilever), to compare them with;
//! - [`reference`](mod@reference): published and analytic reference solutions (the
//!   large-deflection elastica and the elliptic integrals it needs);
//! - [`tip_load`]: the tests crate's own statics of a tip-loaded cantilever
//!   for any strain model, and [`model_error`]: the rows of the model-error
//!   table (docs/model-error.md);
//! - [`numerics`]: Gauss-Legendre rules of any order;
//! - [`examples`]: the docs' scene examples completed into whole scenes;
//! - [`support`]: the models, scenes, run helpers and measures the test
//!   files share;
//! - [`stress`]: the stress scenes of `cargo studies stress` and the check
//!   that nothing of their output is lost.
//!
//! It is no part of the product: the runtime's library and program never
//! depend on it.

pub mod examples;
pub mod model_error;
pub mod numerics;
pub mod oracle;
pub mod reference;
pub mod stress;
pub mod support;
pub mod tip_load;
