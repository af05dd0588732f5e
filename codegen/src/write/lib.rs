//! The generated crate's `lib.rs` (module declarations and re-exports) and
//! `catalogue.rs` (the list of variants, the `with_variant!` dispatch, and
//! what the names of the generator's enums are: the fields, field sets and
//! interpolations, printed from [`crate::element`]'s).

use super::kernel::ident;
use super::strain::{family_module_name, strain_module_name};
use super::{GenerateError, NOTICE, element_path, field_path, fields_path, kinematics_path};
use crate::catalogue::{measures_of, module_name, variant_name, variants_of};
use crate::element::{ElementKind, ElementSpec, Field, Fields};
use crate::emit::format_file;
use crate::kinematics::Kinematics;
use crate::symbols::{EIY, EIZ};
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// One element of each strain module, in module order: the x-y element of
/// each interpolation (its kernels shared with x-z) and the spatial ones.
fn strain_specs(specs: &[ElementSpec]) -> Vec<ElementSpec> {
    let mut out: Vec<ElementSpec> = specs
        .iter()
        .copied()
        .filter(|s| s.fields != Fields::Xz)
        .collect();
    out.sort_by_key(|s| (s.element, s.fields));
    out
}

pub(crate) fn lib_file(specs: &[ElementSpec]) -> Result<(String, String), GenerateError> {
    // lib.rs holds only declarations, which prettyplease and rustfmt print
    // alike; every module is `#[rustfmt::skip]` so `cargo fmt` leaves the
    // generator's formatting alone.
    let skip: TokenStream = "#[rustfmt::skip]".parse().expect("attribute tokens");
    let mut mods = vec![
        quote!(#skip pub mod interface;),
        quote!(#skip pub mod lanes;),
        quote!(#skip pub mod catalogue;),
        quote!(#skip pub mod point_mass;),
    ];
    for strain_spec in strain_specs(specs) {
        let m = ident(&strain_module_name(&strain_spec));
        let whose = if strain_spec.fields.is_spatial() {
            "of the spatial beam"
        } else {
            "shared by both planes"
        };
        let doc = format!(
            " Strain kernels of the {} element, {whose}, both measure families.",
            strain_spec.element.name()
        );
        mods.push(quote!(#[doc = #doc] #skip pub mod #m;));
        for measures in measures_of(strain_spec.fields) {
            let m = ident(&family_module_name(&strain_spec, measures));
            let doc = format!(
                " Strain kernels of the {} element with the {} measures (p = {}), {whose}.",
                strain_spec.element.name(),
                measures.kinematics.name(),
                measures.kinematic_order
            );
            mods.push(quote!(#[doc = #doc] #skip pub mod #m;));
        }
    }
    // rustfmt sorts `use` items by path; emit them in that order.
    let mut uses: Vec<(String, TokenStream)> = vec![
        (
            "interface::*".into(),
            quote!(
                pub use interface::*;
            ),
        ),
        (
            "lanes::Lanes".into(),
            quote!(
                pub use lanes::Lanes;
            ),
        ),
        (
            "catalogue::{CATALOGUE, Variant}".into(),
            quote!(
                pub use catalogue::{CATALOGUE, Variant};
            ),
        ),
    ];
    let (mut arms, mut arms_at) = (Vec::new(), Vec::new());
    let mut catalogue = Vec::new();
    for s in specs {
        let m = ident(&module_name(s));
        let doc = format!(" {} fields, {} element.", s.fields.name(), s.element.name());
        mods.push(quote!(#[doc = #doc] #skip pub mod #m;));
        let fields = fields_path(s.fields);
        let kind = element_path(s.element);
        for v in variants_of(*s) {
            let name = variant_name(&v);
            let ty = ident(&name);
            let kinematics = kinematics_path(v.measures.kinematics);
            let o = Literal::u8_unsuffixed(v.order.number());
            let p = Literal::u8_unsuffixed(v.measures.kinematic_order as u8);
            uses.push((format!("{m}::{ty}"), quote!(pub use #m::#ty;)));
            if v.measures.is_default() {
                arms.push(quote! {
                    ($crate::#fields, $crate::#kind, $crate::#kinematics, #o) => {
                        type $t = $crate::#m::#ty;
                        ::core::option::Option::Some($body)
                    }
                });
            }
            arms_at.push(quote! {
                ($crate::#fields, $crate::#kind, $crate::#kinematics, #p, #o) => {
                    type $t = $crate::#m::#ty;
                    ::core::option::Option::Some($body)
                }
            });
            let groups =
                Literal::u8_unsuffixed(if crate::element::COUPLING_ORDERS.contains(&v.order) {
                    crate::element::coupling_groups(v.element.fields)
                } else {
                    0
                });
            catalogue.push(quote! {
                Variant { name: #name, fields: #fields, element: #kind, kinematics: #kinematics, rotation_order: #p, order: #o, coupling_groups: #groups }
            });
        }
    }
    uses.sort_by(|a, b| a.0.cmp(&b.0));
    let uses = uses.into_iter().map(|u| u.1);
    let lib = quote! {
        #![doc = " Element kernels of flexbeam, written by `cargo xtask regenerate` from flexbeam-codegen."]
        #![doc = ""]
        #![doc = " Never edit these files: change the generator and regenerate. The readable"]
        #![doc = " equations of every kernel are under `generated/equations/`."]
        #(#mods)*
        #(#uses)*
    };
    let names = names();
    let cat = quote! {
        #![doc = " The catalogue of generated variants, the dispatch from a runtime"]
        #![doc = " choice of (fields, element, kinematics, order) to a monomorphized"]
        #![doc = " variant type, and what the generator knows of the fields,"]
        #![doc = " interpolations and measure families: their names, the fields of each"]
        #![doc = " field set, the axis each field bends about, the model orders of each"]
        #![doc = " family."]
        use crate::interface::{Axis, ElementKind, Field, Fields, Kinematics};

        #names

        /// A generated variant, for listing and lookup; it prints as
        /// `xy cubic-axial small-strain order 6`.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub struct Variant {
            /// Type name of the variant.
            pub name: &'static str,
            /// Active fields.
            pub fields: Fields,
            /// Interpolation.
            pub element: ElementKind,
            /// Strain measures.
            pub kinematics: Kinematics,
            /// The kinematic order p the measures are derived at (the
            /// rotation order of the spatial small-strain measures).
            pub rotation_order: u8,
            /// Model order N.
            pub order: u8,
            /// The coupling groups of the strain energy a scene can switch
            /// off with this variant (`AXIAL_BENDING`, …; 0 for none).
            pub coupling_groups: u8,
        }

        impl std::fmt::Display for Variant {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                if self.rotation_order == self.kinematics.default_rotation_order() {
                    write!(f, "{} {} {} order {}", self.fields, self.element, self.kinematics, self.order)
                } else {
                    write!(f, "{} {} {} p = {} order {}", self.fields, self.element, self.kinematics, self.rotation_order, self.order)
                }
            }
        }

        /// Every generated variant.
        pub const CATALOGUE: &[Variant] = &[#(#catalogue),*];

        /// Runs `$body` with `$t` bound to the variant type for `(fields,
        /// element, kinematics, order)` at the measures' default rotation
        /// order, monomorphized; `None` if no such variant exists.
        #[macro_export]
        macro_rules! with_variant {
            ($fields:expr, $element:expr, $kinematics:expr, $order:expr, $t:ident => $body:expr) => {
                match ($fields, $element, $kinematics, $order) {
                    #(#arms)*
                    _ => ::core::option::Option::None,
                }
            };
        }

        /// [`with_variant!`] at a rotation order `$p` (the measures'
        /// kinematic order; [`Kinematics::default_rotation_order`] selects
        /// what `with_variant!` does).
        #[macro_export]
        macro_rules! with_variant_at {
            ($fields:expr, $element:expr, $kinematics:expr, $p:expr, $order:expr, $t:ident => $body:expr) => {
                match ($fields, $element, $kinematics, $p, $order) {
                    #(#arms_at)*
                    _ => ::core::option::Option::None,
                }
            };
        }
    };
    let fmt =
        |t| format_file(NOTICE, t).map_err(|e: syn::Error| GenerateError::Syntax(e.to_string()));
    Ok((fmt(lib)?, fmt(cat)?))
}

/// The generated enums' names, fields and axes, from the generator's enums
/// of the same names.
fn names() -> TokenStream {
    let fields_all = Fields::ALL.map(fields_path);
    let (mut fields_names, mut fields_lists, mut lateral_lists) = (vec![], vec![], vec![]);
    let mut fields_groups = vec![];
    let spatial: Vec<TokenStream> = Fields::ALL
        .into_iter()
        .filter(|f| f.is_spatial())
        .map(fields_path)
        .collect();
    for f in Fields::ALL {
        let (p, name) = (fields_path(f), f.name());
        let all = f.fields().into_iter().map(field_path);
        let lateral = f.lateral().into_iter().map(field_path);
        fields_names.push(quote!(#p => #name));
        fields_lists.push(quote!(#p => &[#(#all),*]));
        lateral_lists.push(quote!(#p => &[#(#lateral),*]));
        let groups = Literal::u8_unsuffixed(crate::element::coupling_groups(f));
        fields_groups.push(quote!(#p => #groups));
    }
    let element_all = ElementKind::ALL.map(element_path);
    let element_names = ElementKind::ALL.map(|k| {
        let (p, name) = (element_path(k), k.name());
        quote!(#p => #name)
    });
    let kinematics_all = Kinematics::ALL.map(kinematics_path);
    let (mut kinematics_names, mut kinematics_orders, mut kinematics_whole) =
        (vec![], vec![], vec![]);
    let mut kinematics_p = vec![];
    for k in Kinematics::ALL {
        let (path, p) = (
            kinematics_path(k),
            Literal::u8_unsuffixed(k.kinematic_order() as u8),
        );
        kinematics_p.push(quote!(#path => #p));
        let (p, name) = (kinematics_path(k), k.name());
        let orders = k
            .model_orders()
            .iter()
            .map(|o| Literal::u8_unsuffixed(o.number()));
        let whole = Literal::u8_unsuffixed(k.whole_energy().number());
        kinematics_names.push(quote!(#p => #name));
        kinematics_orders.push(quote!(#p => &[#(#orders),*]));
        kinematics_whole.push(quote!(#p => #whole));
    }
    let field_all = Field::ALL.map(field_path);
    let (mut field_names, mut components, mut axes) = (vec![], vec![], vec![]);
    for f in Field::ALL {
        let (p, name) = (field_path(f), f.name());
        field_names.push(quote!(#p => #name));
        components.push(match f.component() {
            Some(c) => {
                let c = Literal::usize_unsuffixed(c);
                quote!(#p => Some(#c))
            }
            None => quote!(#p => None),
        });
        // The axis of the stiffness the generator's strain energy gives the
        // field (EI_z = E∫y² dA bends about z).
        axes.push(match f.bending_stiffness() {
            Some(EIY) => quote!(#p => Some(Axis::Y)),
            Some(EIZ) => quote!(#p => Some(Axis::Z)),
            Some(other) => panic!("{other} is no bending stiffness"),
            None => quote!(#p => None),
        });
    }
    quote! {
        impl Fields {
            /// Every field set.
            pub const ALL: &'static [Fields] = &[#(#fields_all),*];

            /// Its name in scenes, on the command line and in summaries.
            pub const fn name(self) -> &'static str {
                match self { #(#fields_names),* }
            }

            /// The fields of its variants, in their order within a node.
            pub const fn fields(self) -> &'static [Field] {
                match self { #(#fields_lists),* }
            }

            /// Whether its variants are spatial (they carry the twist).
            pub const fn is_spatial(self) -> bool {
                matches!(self, #(#spatial)|*)
            }
            /// The lateral (bending) fields of its variants.
            pub const fn lateral(self) -> &'static [Field] {
                match self { #(#lateral_lists),* }
            }
            /// The coupling groups of its strain energy (`AXIAL_BENDING`, …).
            pub const fn coupling_groups(self) -> u8 {
                match self { #(#fields_groups),* }
            }
        }

        impl ElementKind {
            /// Every interpolation.
            pub const ALL: &'static [ElementKind] = &[#(#element_all),*];

            /// Its name in scenes, on the command line and in summaries.
            pub const fn name(self) -> &'static str {
                match self { #(#element_names),* }
            }
        }

        impl Kinematics {
            /// Every measure family, the default first.
            pub const ALL: &'static [Kinematics] = &[#(#kinematics_all),*];

            /// Its name in scenes, on the command line and in summaries.
            pub const fn name(self) -> &'static str {
                match self { #(#kinematics_names),* }
            }

            /// The model orders of its variants, cheapest first: the strain
            /// energy truncated at total degree N in the field quantities.
            pub const fn orders(self) -> &'static [u8] {
                match self { #(#kinematics_orders),* }
            }

            /// The model order of its whole (untruncated) strain energy, the
            /// default order.
            pub const fn whole_energy_order(self) -> u8 {
                match self { #(#kinematics_whole),* }
            }

            /// The kinematic order p its variants are derived at unless a
            /// scene asks for another (`model.rotation_order`, the spatial
            /// small-strain measures only).
            pub const fn default_rotation_order(self) -> u8 {
                match self { #(#kinematics_p),* }
            }
        }

        impl Field {
            /// Every field.
            pub const ALL: &'static [Field] = &[#(#field_all),*];

            /// Its name, the stem of its unknowns' names.
            pub const fn name(self) -> &'static str {
                match self { #(#field_names),* }
            }

            /// The component of the joint frame it displaces (0 x, 1 y,
            /// 2 z); `None` for the twist.
            pub const fn component(self) -> Option<usize> {
                match self { #(#components),* }
            }

            /// The axis about which it bends the section (z for v, y for
            /// w); `None` for a field that does not bend it.
            pub const fn bending_axis(self) -> Option<Axis> {
                match self { #(#axes),* }
            }
        }
    }
}
