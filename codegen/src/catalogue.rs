//! The catalogue of element variants: which element modules exist (fields
//! × interpolation), which strain measures and model orders their variants
//! have, and their names. A variant is a value (element × measures × model
//! order), never a copy of code; what is written for the variants is in
//! [`crate::write`].

use crate::element::{ElementKind, ElementSpec, Fields};
use crate::kinematics::{Kinematics, Measures, ModelOrder};

/// The element modules: every field set with every interpolation.
pub fn elements() -> Vec<ElementSpec> {
    let mut out = Vec::new();
    for fields in Fields::ALL {
        for element in ElementKind::ALL {
            out.push(ElementSpec { fields, element });
        }
    }
    out
}

/// The measure families of the catalogue, each at the kinematic order it is
/// derived at, the default first.
pub fn measures() -> Vec<Measures> {
    Kinematics::ALL.into_iter().map(Measures::of).collect()
}

/// The rotation orders p of the spatial small-strain measures the catalogue
/// emits besides the family's default p = 3 (docs/spatial.md).
pub const SPATIAL_ROTATION_ORDERS: [i32; 1] = [2];

/// The measures of an element's variants: every family at its default
/// kinematic order, and for the spatial fields the small-strain family at
/// the other rotation orders of [`SPATIAL_ROTATION_ORDERS`] too (after the
/// defaults).
pub fn measures_of(fields: Fields) -> Vec<Measures> {
    let mut out = measures();
    if fields.is_spatial() {
        out.extend(SPATIAL_ROTATION_ORDERS.map(|p| Measures {
            kinematics: Kinematics::SmallStrain,
            kinematic_order: p,
        }));
    }
    out
}

/// The model orders of a measure family at a kinematic order on a field
/// set: the family's orders, without the linear model at a kinematic order
/// other than the family's default (the linear model does not depend on it,
/// and the default's is emitted once), and without the whole small-strain
/// energy of the spatial fields, whose variants are the measures exact in
/// rotation ([`crate::write::exact`]): they dominate the rotation series on
/// every case measured (docs/spatial.md), so the series stop at order 4.
pub fn model_orders_of(fields: Fields, m: Measures) -> Vec<ModelOrder> {
    m.kinematics
        .model_orders()
        .iter()
        .copied()
        .filter(|&o| o != ModelOrder::Linear || m.is_default())
        .filter(|&o| !(is_exact_in_rotation(fields, m.kinematics, o)))
        .collect()
}

/// Whether the variants of `kinematics` at model order `order` on `fields`
/// are the measures exact in rotation rather than a polynomial series: the
/// whole small-strain energy of the spatial fields.
pub fn is_exact_in_rotation(fields: Fields, kinematics: Kinematics, order: ModelOrder) -> bool {
    fields.is_spatial() && kinematics == Kinematics::SmallStrain && order == ModelOrder::Sixth
}

/// One variant: an element, the strain measures it is built on, and the
/// model order of its strain energy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct VariantSpec {
    /// The element.
    pub element: ElementSpec,
    /// The strain measures.
    pub measures: Measures,
    /// The model order.
    pub order: ModelOrder,
}

/// The variants of one element module: every family at each of its model
/// orders, in catalogue order.
pub fn variants_of(element: ElementSpec) -> Vec<VariantSpec> {
    let mut out = Vec::new();
    for measures in measures_of(element.fields) {
        for order in model_orders_of(element.fields, measures) {
            out.push(VariantSpec {
                element,
                measures,
                order,
            });
        }
    }
    out
}

/// Every variant, element module by element module.
pub fn variants() -> Vec<VariantSpec> {
    elements().into_iter().flat_map(variants_of).collect()
}

/// Module name of an element, e.g. `xy_cubic_axial`.
pub fn module_name(s: &ElementSpec) -> String {
    format!("{}_{}", s.fields.name(), snake(s.element.name()))
}

/// `cubic-axial` → `cubic_axial`.
pub fn snake(name: &str) -> String {
    name.replace('-', "_")
}

/// `cubic-axial` → `CubicAxial`.
fn camel(name: &str) -> String {
    name.split(['-', '_'])
        .map(|w| {
            let mut c = w.chars();
            c.next()
                .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
                .unwrap_or_default()
        })
        .collect()
}

/// Name of an element module's generic element type, e.g. `XyCubicAxial`.
pub fn element_type_name(s: &ElementSpec) -> String {
    camel(&module_name(s))
}

/// Name of a variant's strain model within its element module, e.g.
/// `SmallStrainO6`.
pub fn strain_model_name(v: &VariantSpec) -> String {
    format!(
        "{}{}O{}",
        camel(v.measures.kinematics.name()),
        rotation_order_tag(v.measures).to_uppercase(),
        v.order.number()
    )
}

/// `p2` for measures at a kinematic order other than their family's
/// default, empty at the default: the part of the names that tells a
/// rotation order.
pub fn rotation_order_tag(m: Measures) -> String {
    if m.is_default() {
        String::new()
    } else {
        format!("p{}", m.kinematic_order)
    }
}

/// Type name of a variant, e.g. `XyCubicAxialSmallStrainO6`.
pub fn variant_name(v: &VariantSpec) -> String {
    format!("{}{}", element_type_name(&v.element), strain_model_name(v))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variants_are_named_by_element_family_and_order() {
        let names: Vec<String> = variants().iter().map(variant_name).collect();
        // Planar: 4 small-strain and 3 second-order orders; spatial: the
        // small-strain series at orders 2, 3 and 4 (the whole energy is
        // exact in rotation, written apart) and at p = 2 orders 3 and 4.
        assert_eq!(names.len(), 2 * 2 * (4 + 3) + 2 * (3 + 3) + 2 * 2);
        assert!(names.contains(&"XyzCubicAxialSmallStrainP2O4".to_string()));
        assert!(!names.contains(&"XyzCubicAxialSmallStrainP2O6".to_string()));
        assert!(!names.contains(&"XyzCubicAxialSmallStrainO6".to_string()));
        assert!(!names.contains(&"XyzCubicAxialSmallStrainP2O2".to_string()));
        assert_eq!(names[0], "XyPlainSmallStrainO2");
        assert!(names.contains(&"XyCubicAxialSmallStrainO6".to_string()));
        assert!(names.contains(&"XzPlainSecondOrderO4".to_string()));
        assert!(!names.contains(&"XzPlainSecondOrderO6".to_string()));
    }
}
