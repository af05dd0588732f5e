//! The element contract of flexbeam, written by hand: what the generated
//! kernels (flexbeam-generated) implement and the runtime calls.
//!
//! - [`interface`]: the inputs of every kernel ([`ElementInputs`],
//!   [`Section`], [`Motion`], [`Flow`], …), the trait each generated variant
//!   implements ([`BeamElement`], [`StrainModel`]) and the enums that name a
//!   variant ([`Fields`], [`ElementKind`], [`Kinematics`], [`Field`]);
//! - [`quadrature`]: the Gauss sums of a strain-energy density that is not
//!   a polynomial (the spatial beam exact in rotation);
//! - [`lanes`]: [`Lanes`], one value per element of a batch, that the lane
//!   kernels compute in;
//! - `names`: the names of those enums in scenes and on the command line,
//!   and what each field set, interpolation and measure family comprises.
//!
//! The generator emits code against this crate and never writes it; the
//! generated crate re-exports all of it, so `flexbeam_generated::BeamElement`
//! and `flexbeam_kernel::BeamElement` are one trait. That the names here
//! are the generator's is checked by the generator's contract test
//! (codegen/tests/contract.rs).

pub mod interface;
pub mod lanes;
mod names;
pub mod quadrature;

pub use interface::*;
pub use lanes::Lanes;
