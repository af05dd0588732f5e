//! The assembled beam of flexbeam: the model a scene becomes
//! ([`model`]), its joint's motion profiles ([`motion`]), the mesh
//! ([`mesh`]), the reference motion ([`mod@reference`]) and the element loops
//! over the generated kernels ([`system`]), with the banded matrices they
//! assemble into ([`solve::banded`]).
//!
//! This is the only crate above the generated kernels that is generic over
//! them: [`system::BeamSystem`] holds one monomorphized copy of the element
//! loops per variant, behind the object-safe [`system::Beam`]. Everything
//! above it — the integrators, the stepper, statics, modes, scenes, output
//! and the program — is in the `flexbeam` crate, compiled once, which
//! re-exports these modules under the same paths (`flexbeam::model`,
//! `flexbeam::system`, `flexbeam::solve::banded`, …), so that an edit
//! there does not recompile the copies.

pub mod mesh;
pub mod model;
pub mod motion;
pub mod reference;
pub mod system;

/// The linear algebra the element loops assemble into.
pub mod solve {
    pub mod banded;
}
