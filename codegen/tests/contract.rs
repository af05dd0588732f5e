//! The contract says what the generator knows: the enums of the
//! hand-written flexbeam-kernel (re-exported by flexbeam-generated) carry
//! the generator's names, fields, orders and axes, and every variant's
//! unknowns, lateral fields and point-mass unknowns are the generator's.

use flexbeam_codegen::catalogue::{variant_name, variants};
use flexbeam_codegen::element::{self as generator, payload_unknowns, point_mass_fields};
use flexbeam_codegen::kinematics::{self as measures, ModelOrder};
use flexbeam_codegen::symbols::{EIY, EIZ};
use flexbeam_generated as generated;
use flexbeam_generated::{BeamElement, PointKernel, with_variant, with_variant_at};

fn field(f: generator::Field) -> generated::Field {
    let found = generated::Field::ALL
        .iter()
        .copied()
        .find(|g| format!("{g:?}") == format!("{f:?}"));
    found.unwrap_or_else(|| panic!("no generated field {f:?}"))
}

#[test]
fn generated_enums_have_the_generators_names() {
    let debug = |v: &dyn std::fmt::Debug| format!("{v:?}");
    assert_eq!(generated::Fields::ALL.len(), generator::Fields::ALL.len());
    for (g, o) in generator::Fields::ALL.iter().zip(generated::Fields::ALL) {
        assert_eq!((debug(g), g.name()), (debug(o), o.name()));
        assert_eq!(o.to_string(), g.name());
        assert_eq!(g.name().parse::<generated::Fields>(), Ok(*o));
        let lateral: Vec<generated::Field> = g.lateral().into_iter().map(field).collect();
        assert_eq!(o.lateral(), lateral.as_slice());
        let all: Vec<generated::Field> = g.fields().into_iter().map(field).collect();
        assert_eq!(o.fields(), all.as_slice());
        assert_eq!(o.is_spatial(), g.is_spatial(), "{g:?}");
        assert_eq!(o.coupling_groups(), generator::coupling_groups(*g), "{g:?}");
    }
    assert_eq!(
        generated::ElementKind::ALL.len(),
        generator::ElementKind::ALL.len()
    );
    for (g, o) in generator::ElementKind::ALL
        .iter()
        .zip(generated::ElementKind::ALL)
    {
        assert_eq!((debug(g), g.name()), (debug(o), o.name()));
        assert_eq!(o.to_string(), g.name());
        assert_eq!(g.name().parse::<generated::ElementKind>(), Ok(*o));
    }
    assert_eq!(generated::Field::ALL.len(), generator::Field::ALL.len());
    for g in generator::Field::ALL {
        let o = field(g);
        assert_eq!((o.name(), o.component()), (g.name(), g.component()));
        // The axis of the stiffness the generator's strain energy gives the
        // field (EI_z = E∫y² dA bends about z).
        let axis = match g.bending_stiffness() {
            Some(EIY) => Some(generated::Axis::Y),
            Some(EIZ) => Some(generated::Axis::Z),
            Some(other) => panic!("{other} is no bending stiffness"),
            None => None,
        };
        assert_eq!(o.bending_axis(), axis, "{g:?}");
    }
    assert_eq!(
        generated::Kinematics::ALL.len(),
        measures::Kinematics::ALL.len()
    );
    for (g, o) in measures::Kinematics::ALL
        .iter()
        .zip(generated::Kinematics::ALL)
    {
        assert_eq!((debug(g), g.name()), (debug(o), o.name()));
        assert_eq!(o.to_string(), g.name());
        assert_eq!(g.name().parse::<generated::Kinematics>(), Ok(*o));
        let orders: Vec<u8> = g.model_orders().iter().map(|m| m.number()).collect();
        assert_eq!(o.orders(), orders.as_slice());
        assert_eq!(o.whole_energy_order(), g.whole_energy().number());
        assert_eq!(
            i32::from(o.default_rotation_order()),
            g.kinematic_order(),
            "{g:?}"
        );
    }
    assert_eq!(
        [
            generated::AXIAL_BENDING,
            generated::BENDING_BENDING,
            generated::BENDING_TORSION,
            generated::ALL_COUPLINGS
        ],
        [
            generator::AXIAL_BENDING,
            generator::BENDING_BENDING,
            generator::BENDING_TORSION,
            generator::ALL_COUPLINGS
        ]
    );
    // The default family is the generator's first (FORMULATION.md section 2a).
    assert_eq!(
        generated::Kinematics::default(),
        generated::Kinematics::ALL[0]
    );
    assert_eq!(generated::Kinematics::default().name(), "small-strain");
}

/// A name that is not kebab-case or not a variant is refused, naming the
/// value and every allowed one.
#[test]
fn unknown_names_are_refused_with_the_allowed_ones() {
    let e = "CubicAxial".parse::<generated::ElementKind>().unwrap_err();
    assert_eq!(
        e.to_string(),
        "unknown element `CubicAxial`; allowed: plain, cubic-axial"
    );
    let e = "yz".parse::<generated::Fields>().unwrap_err();
    assert_eq!(e.to_string(), "unknown fields `yz`; allowed: xy, xz, xyz");
    let e = "SmallStrain".parse::<generated::Kinematics>().unwrap_err();
    assert_eq!(
        e.to_string(),
        "unknown kinematics `SmallStrain`; allowed: small-strain, second-order"
    );
    let v = generated::CATALOGUE
        .iter()
        .find(|v| v.name == "XyCubicAxialSmallStrainO6")
        .unwrap();
    assert_eq!(v.to_string(), "xy cubic-axial small-strain order 6");
}

/// v bends about z and reads EI_z, w bends about y and reads EI_y (the
/// stiffness the strain kernels of each plane are given).
#[test]
fn each_lateral_field_reads_the_stiffness_of_its_plane() {
    let section = generated::Section {
        eiy: 3.0,
        eiz: 2.0,
        ..Default::default()
    };
    assert_eq!(generated::Field::V.bending_stiffness(&section), Some(2.0));
    assert_eq!(generated::Field::W.bending_stiffness(&section), Some(3.0));
    assert_eq!(generated::Field::U.bending_stiffness(&section), None);
}

fn check_variant<K: BeamElement>(v: &flexbeam_codegen::catalogue::VariantSpec) {
    let spec = &v.element;
    let kinematics = generated::Kinematics::ALL[measures::Kinematics::ALL
        .iter()
        .position(|k| *k == v.measures.kinematics)
        .unwrap()];
    assert_eq!(K::KINEMATICS, kinematics);
    assert_eq!(K::ORDER, v.order.number());
    assert_eq!(K::KINEMATIC_ORDER as i32, v.measures.kinematic_order);
    assert_eq!(K::NONLINEAR, v.order != ModelOrder::Linear);
    let dofs: Vec<_> = spec.dofs().into_iter().filter(|d| d.node == 0).collect();
    assert_eq!(K::DOFS.len(), dofs.len());
    for (o, g) in K::DOFS.iter().zip(&dofs) {
        assert_eq!(o.name, g.name);
        assert_eq!(o.field, field(g.field));
        assert_eq!(
            (o.derivative, o.clamped, o.shared),
            (g.derivative, g.clamped, g.shared)
        );
    }
    assert_eq!(K::LATERAL, K::FIELDS.lateral());
    let point: Vec<(generated::Field, u8)> = point_mass_fields(spec.fields)
        .into_iter()
        .map(|f| (field(f), 0))
        .collect();
    assert_eq!(K::TipMass::UNKNOWNS, point.as_slice());
    // A payload's rotation reads the tip's nodal slopes: cubic-axial only.
    let payload: Vec<(generated::Field, u8)> = match spec.element {
        generator::ElementKind::CubicAxial => payload_unknowns(spec.fields)
            .into_iter()
            .map(|(f, d)| (field(f), d))
            .collect(),
        generator::ElementKind::Plain => Vec::new(),
    };
    assert_eq!(K::Payload::UNKNOWNS, payload.as_slice());
}

#[test]
fn every_variant_has_the_generators_unknowns_and_measures() {
    let mut count = 0;
    for v in variants() {
        let spec = v.element;
        let fields = generated::Fields::ALL[generator::Fields::ALL
            .iter()
            .position(|f| *f == spec.fields)
            .unwrap()];
        let element = generated::ElementKind::ALL[generator::ElementKind::ALL
            .iter()
            .position(|k| *k == spec.element)
            .unwrap()];
        let kinematics = generated::Kinematics::ALL[measures::Kinematics::ALL
            .iter()
            .position(|k| *k == v.measures.kinematics)
            .unwrap()];
        let p = v.measures.kinematic_order as u8;
        with_variant_at!(fields, element, kinematics, p, v.order.number(), K => check_variant::<K>(&v))
            .expect("a generated variant");
        // `with_variant!` is the default rotation order's dispatch.
        let default =
            with_variant!(fields, element, kinematics, v.order.number(), K => K::KINEMATIC_ORDER);
        assert_eq!(
            default,
            Some(kinematics.default_rotation_order_of(fields, v.order.number()))
        );
        let entry = generated::CATALOGUE[count];
        assert_eq!(entry.name, variant_name(&v));
        assert_eq!(
            (
                entry.fields,
                entry.element,
                entry.kinematics,
                entry.rotation_order,
                entry.order
            ),
            (fields, element, kinematics, p, v.order.number())
        );
        count += 1;
    }
    // Then the spatial variants exact in rotation (not in the polynomial
    // catalogue: their strain kernels are Gauss sums of point kernels).
    for entry in &generated::CATALOGUE[count..] {
        assert_eq!(
            (
                entry.fields,
                entry.kinematics,
                entry.rotation_order,
                entry.order
            ),
            (
                generated::Fields::Xyz,
                generated::Kinematics::SmallStrain,
                generated::EXACT_ROTATION,
                6
            ),
            "{}",
            entry.name
        );
        count += 1;
    }
    assert_eq!(count, generated::CATALOGUE.len());
    // No variant beyond a family's whole energy.
    assert!(
        with_variant!(
            generated::Fields::Xy,
            generated::ElementKind::Plain,
            generated::Kinematics::SecondOrder,
            6,
            K => K::ORDER
        )
        .is_none()
    );
}
