//! The element loops' own checks (`flexbeam_system::system::checks`, the
//! crate's `checks` feature) on the shipped scenes: they need the scene
//! reader, which is here.

use crate::model::ModelSpec;
use flexbeam_system::system::checks;
use std::path::{Path, PathBuf};

fn scenes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes")
}

fn scene(name: &str, overrides: &[(&str, &str)]) -> ModelSpec {
    crate::scene::load(&scenes().join(format!("{name}.toml")), overrides).unwrap()
}

/// The lane kernels' assembly equals one element per call, bit for bit,
/// with five elements (one whole group of four and one left over).
#[test]
fn nonlinear_parts_by_lanes_equal_one_element_per_call() {
    for element in ["plain", "cubic-axial"] {
        let overrides = [("segment.0.elements", "5"), ("model.element", element)];
        checks::nonlinear_parts_by_lanes_equal_one_element_per_call(&scene(
            "kane-spin-up",
            &overrides,
        ));
    }
}

/// At a fixed length the records' kinetic energy, from the element
/// masses, is the general kernel's: the planar spin-up with a tip mass and
/// payload, and the spatial pitched blade with its sections' rotary
/// inertia, both mid spin-up.
#[test]
fn kinetic_energy_from_the_masses_is_the_general_kernels_on_a_turning_joint() {
    let scenes: &[(&str, f64)] = if cfg!(feature = "spatial") {
        &[("kane-spin-up", 8.0), ("spinning-blade", 2.5)]
    } else {
        &[("kane-spin-up", 8.0)]
    };
    for &(name, t) in scenes {
        for element in ["plain", "cubic-axial"] {
            let overrides = [("tip.mass", "2.0"), ("model.element", element)];
            let mut spec = scene(name, &overrides);
            if element == "cubic-axial" {
                spec.tip_rotary_inertia = [1e-3, 2e-3, 3e-3];
            }
            checks::kinetic_energy_from_the_masses_is_the_general_kernels_on_a_turning_joint(
                &spec, t,
            );
        }
    }
}

/// The kinetic energy is the energy balance's, and `½ q̇ᵀ M q̇` for a beam
/// that neither slides nor changes length (docs/telescopic.md).
#[test]
fn kinetic_energy_is_the_balance_one_and_the_mass_form_at_fixed_length() {
    for (name, sliding) in [("telescopic-arm-deploy", true), ("telescopic-arm", false)] {
        for element in ["plain", "cubic-axial"] {
            let overrides = [("tip.mass", "2.0"), ("model.element", element)];
            let spec = scene(name, &overrides);
            assert!(spec.tip_mass > 0.0);
            checks::kinetic_energy_is_the_balance_one_and_the_mass_form_at_fixed_length(
                &spec, sliding,
            );
        }
    }
}

/// The joint torque of the records, from the value-only kernels, is the
/// full kernels' value: the planar spin-up, the robot arm on its hub and
/// the spatial pitched blade, each with a tip mass and a payload.
#[cfg(feature = "spatial")]
#[test]
fn value_only_joint_moment_is_the_full_paths_value() {
    for (name, t) in [
        ("kane-spin-up", 8.0),
        ("robot-arm", 0.3),
        ("spinning-blade", 2.5),
    ] {
        let overrides = [("tip.mass", "0.5"), ("model.element", "cubic-axial")];
        let mut spec = scene(name, &overrides);
        spec.tip_rotary_inertia = [1e-3, 2e-3, 3e-3];
        checks::value_only_joint_moment_is_the_full_paths_value(&spec, t);
    }
}
