//! flexbeam-codegen: the symbolic engine and the code emitter.
//!
//! Exact polynomial algebra ([`poly`], [`series`]), the beam kinematics of
//! FORMULATION.md ([`kinematics`]), shape functions as data ([`shapes`]),
//! element integrals ([`element`]), the variant catalogue ([`catalogue`]),
//! two printers of the same symbolic result: Rust ([`emit`]) and readable
//! equations ([`render`]), and the writer of the generated crate
//! ([`mod@write`]). Never linked by the runtime.

pub mod catalogue;
pub mod element;
pub mod emit;
pub mod kinematics;
pub mod pointwise;
pub mod poly;
pub mod render;
pub mod series;
pub mod shapes;
pub mod symbols;
pub mod write;

pub use write::{GeneratedFile, generate, orphan_files, stale_files};
