//! The names of the enums of [`crate::interface`] (in scenes, on the
//! command line and in summaries) and what each value comprises: the fields
//! of a field set, the model orders of a measure family, the axis a field
//! bends about.
//!
//! They are the generator's (its enums of the same names in
//! flexbeam-codegen's `element` and `kinematics`), restated here because the
//! runtime reads them without the generator; codegen/tests/contract.rs
//! fails when the two disagree, so a change on one side is made on both.

use crate::interface::{
    ALL_COUPLINGS, AXIAL_BENDING, Axis, EXACT_ROTATION, ElementKind, Field, Fields, Kinematics,
};

impl Fields {
    /// Every field set.
    pub const ALL: &'static [Fields] = &[Fields::Xy, Fields::Xz, Fields::Xyz];

    /// Its name in scenes, on the command line and in summaries.
    pub const fn name(self) -> &'static str {
        match self {
            Fields::Xy => "xy",
            Fields::Xz => "xz",
            Fields::Xyz => "xyz",
        }
    }

    /// The fields of its variants, in their order within a node.
    pub const fn fields(self) -> &'static [Field] {
        match self {
            Fields::Xy => &[Field::U, Field::V],
            Fields::Xz => &[Field::U, Field::W],
            Fields::Xyz => &[Field::U, Field::V, Field::W, Field::Phi],
        }
    }

    /// Whether its variants are spatial (they carry the twist).
    pub const fn is_spatial(self) -> bool {
        matches!(self, Fields::Xyz)
    }

    /// The lateral (bending) fields of its variants.
    pub const fn lateral(self) -> &'static [Field] {
        match self {
            Fields::Xy => &[Field::V],
            Fields::Xz => &[Field::W],
            Fields::Xyz => &[Field::V, Field::W],
        }
    }

    /// The coupling groups of its strain energy (`AXIAL_BENDING`, …).
    pub const fn coupling_groups(self) -> u8 {
        match self {
            Fields::Xy | Fields::Xz => AXIAL_BENDING,
            Fields::Xyz => ALL_COUPLINGS,
        }
    }
}

impl ElementKind {
    /// Every interpolation.
    pub const ALL: &'static [ElementKind] = &[ElementKind::Plain, ElementKind::CubicAxial];

    /// Its name in scenes, on the command line and in summaries.
    pub const fn name(self) -> &'static str {
        match self {
            ElementKind::Plain => "plain",
            ElementKind::CubicAxial => "cubic-axial",
        }
    }
}

impl Kinematics {
    /// Every measure family, the default first.
    pub const ALL: &'static [Kinematics] = &[Kinematics::SmallStrain, Kinematics::SecondOrder];

    /// Its name in scenes, on the command line and in summaries.
    pub const fn name(self) -> &'static str {
        match self {
            Kinematics::SmallStrain => "small-strain",
            Kinematics::SecondOrder => "second-order",
        }
    }

    /// The model orders of its variants, cheapest first: the strain
    /// energy truncated at total degree N in the field quantities.
    pub const fn orders(self) -> &'static [u8] {
        match self {
            Kinematics::SmallStrain => &[2, 3, 4, 6],
            Kinematics::SecondOrder => &[2, 3, 4],
        }
    }

    /// The model order of its whole (untruncated) strain energy, the
    /// default order.
    pub const fn whole_energy_order(self) -> u8 {
        match self {
            Kinematics::SmallStrain => 6,
            Kinematics::SecondOrder => 4,
        }
    }

    /// The kinematic order p its variants are derived at unless a
    /// scene asks for another (`model.rotation_order`, the spatial
    /// small-strain measures only).
    pub const fn default_rotation_order(self) -> u8 {
        match self {
            Kinematics::SmallStrain => 3,
            Kinematics::SecondOrder => 2,
        }
    }

    /// The rotation order a variant of `fields` at model order `order` has
    /// unless a scene asks for another: [`EXACT_ROTATION`] for the spatial
    /// small-strain whole energy (the measures exact in rotation, the
    /// default spatial beam), [`Self::default_rotation_order`] otherwise
    /// (the series' truncations, the planar measures, which are exact in
    /// rotation at their own p).
    pub const fn default_rotation_order_of(self, fields: Fields, order: u8) -> u8 {
        if matches!(self, Kinematics::SmallStrain)
            && matches!(fields, Fields::Xyz)
            && order == self.whole_energy_order()
        {
            EXACT_ROTATION
        } else {
            self.default_rotation_order()
        }
    }
}

impl Field {
    /// Every field.
    pub const ALL: &'static [Field] = &[Field::U, Field::V, Field::W, Field::Phi];

    /// Its name, the stem of its unknowns' names.
    pub const fn name(self) -> &'static str {
        match self {
            Field::U => "u",
            Field::V => "v",
            Field::W => "w",
            Field::Phi => "phi",
        }
    }

    /// The component of the joint frame it displaces (0 x, 1 y,
    /// 2 z); `None` for the twist.
    pub const fn component(self) -> Option<usize> {
        match self {
            Field::U => Some(0),
            Field::V => Some(1),
            Field::W => Some(2),
            Field::Phi => None,
        }
    }

    /// The axis about which it bends the section (z for v, y for
    /// w); `None` for a field that does not bend it.
    pub const fn bending_axis(self) -> Option<Axis> {
        match self {
            Field::U => None,
            Field::V => Some(Axis::Z),
            Field::W => Some(Axis::Y),
            Field::Phi => None,
        }
    }
}
