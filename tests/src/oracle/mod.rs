//! Test oracles: mechanics derived and evaluated independently of the
//! runtime and the generator, for the tests and benchmarks to compare the
//! runtime and the generated kernels with. An oracle never feeds a
//! simulation of the product; the exact-kinematics element runs in the
//! runtime only as the reference model the tests measure the product's
//! models against.
//!
//! - [`quadrature`]: the element residual and tangents by Gauss quadrature
//!   at run time, written from FORMULATION.md without the generator.
//! - [`exact`]: the geometrically exact planar element (engineering strain,
//!   exact curvature, no truncation), the reference of the model error;
//!   [`exact_variants`]: it as runtime variants (`BeamElement`), its inertia
//!   from [`quadrature`].
//! - [`static_cantilever`]: a clamped beam assembled densely from the
//!   generated strain kernels, for load-deflection paths.

pub mod exact;
// The spatial exact model is built on the generated spatial elements.
#[cfg(feature = "spatial")]
pub mod exact_spatial;
pub mod exact_variants;
pub mod quadrature;
pub mod quadrature_spatial;
pub mod static_cantilever;
