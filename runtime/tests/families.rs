//! The kernel families a build compiles (the cargo features `planar` and
//! `spatial` of flexbeam, both on by default): the catalogue and the
//! dispatch hold the families built, and a model whose variant is generated
//! but not built fails at set-up naming the variant and the feature.

use flexbeam::scene::Scene;
use flexbeam::system::{BeamSystem, SetupError};
use flexbeam_generated::{BeamElement, CATALOGUE, Fields, GENERATED, is_built, with_variant_at};
use std::path::Path;

/// A spatial cantilever at rest; `reduce_planar` as given.
fn spatial_scene(reduce_planar: bool) -> String {
    format!(
        r#"[model]
fields = "xyz"
reduce_planar = {reduce_planar}
[[segment]]
length = 2
elements = 4
E = 2.1e11
G = 8.1e10
rho = 7850
A = 1e-4
Iy = 8.3e-10
Iz = 8.3e-10
J = 1.6e-9
[solver]
dt = 0.002
t_end = 1
"#
    )
}

/// The catalogue is the generated variants of the families built, and
/// `with_variant_at!` dispatches to exactly those.
#[test]
fn the_catalogue_and_the_dispatch_hold_the_families_built() {
    for v in GENERATED {
        let built = is_built(v.fields);
        assert_eq!(CATALOGUE.contains(v), built, "{v}");
        let dispatched = with_variant_at!(v.fields, v.element, v.kinematics, v.rotation_order, v.order, K => K::NDOF);
        assert_eq!(dispatched.is_some(), built, "{v}");
    }
    assert!(!CATALOGUE.is_empty());
}

/// A spatial model runs when the spatial kernels are built; without them
/// its set-up names the variant and the feature that builds it.
#[test]
fn a_spatial_model_needs_the_spatial_feature_and_says_so() {
    let scene = Scene::from_str(&spatial_scene(false), Path::new(".")).expect("scene");
    let model = scene.to_model().expect("model");
    assert_eq!(model.fields, Fields::Xyz);
    match BeamSystem::new(&model) {
        Ok(_) => assert!(is_built(Fields::Xyz)),
        Err(e) => {
            assert!(!is_built(Fields::Xyz), "{e}");
            assert!(matches!(e, SetupError::NotBuilt(_)), "{e:?}");
            let message = e.to_string();
            for part in ["XyzCubicAxialSmallStrainExactO6", "`spatial` feature"] {
                assert!(message.contains(part), "{message:?} lacks {part:?}");
            }
        }
    }
}

/// A spatial scene that stays in a plane runs on the planar kernels, so a
/// planar build runs it too.
#[test]
fn a_spatial_scene_in_a_plane_runs_on_the_planar_kernels() {
    let scene = Scene::from_str(&spatial_scene(true), Path::new(".")).expect("scene");
    let model = scene.to_model().expect("model");
    assert_eq!(model.fields, Fields::Xy);
    if is_built(Fields::Xy) {
        BeamSystem::new(&model).expect("the planar kernels are built");
    }
}

/// Modes and statics undo a planar reduction where the spatial kernels are
/// built (every field's modes) and keep it where they are not, so a planar
/// build still finds the plane's modes of such a scene.
#[test]
fn modes_of_a_spatial_scene_in_a_plane_have_every_field_the_build_has() {
    let scene = Scene::from_str(&spatial_scene(true), Path::new(".")).expect("scene");
    let model = scene.to_model().expect("model");
    let expected = if is_built(Fields::Xyz) {
        Fields::Xyz
    } else {
        Fields::Xy
    };
    assert_eq!(model.unreduced().fields, expected);
    if is_built(Fields::Xy) {
        let modes = flexbeam::modal::modes(&model, 0.0, 2).expect("modes");
        assert_eq!(modes.modes.len(), 2);
    }
}
