//! The generated crate's `lib.rs` (module declarations and re-exports, the
//! hand-written contract of flexbeam-kernel among them) and `catalogue.rs`
//! (the list of variants and the `with_variant!` dispatch). The names of
//! the contract's enums are flexbeam-kernel's own; codegen/tests/contract.rs
//! checks that they are the generator's.
//!
//! The kernels come in two families, each behind a cargo feature of the
//! generated crate: `planar` (the x-y and x-z fields) and `spatial` (x-y-z).
//! Every module and re-export of a family carries its `#[cfg(feature = …)]`;
//! `CATALOGUE` holds the variants built, filtered at compile time from
//! `GENERATED` (every variant, for the lookups a scene's validation makes
//! whatever the build); the dispatch arms of `with_variant!` go through a
//! macro the generated crate defines per feature state, because a `#[cfg]`
//! inside an exported macro would test the features of the calling crate.

use super::kernel::ident;
use super::strain::{family_module_name, strain_module_name};
use super::{GenerateError, NOTICE, element_path, fields_path, kinematics_path};
use crate::catalogue::{measures_of, module_name, variant_name, variants_of};
use crate::element::{ElementSpec, Fields};
use crate::emit::format_file;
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

/// The cargo feature of the generated crate that compiles the kernels of a
/// field set: `planar` for the x-y and x-z fields, `spatial` for x-y-z.
pub(crate) fn feature_of(fields: Fields) -> &'static str {
    if fields.is_spatial() {
        "spatial"
    } else {
        "planar"
    }
}

/// `#[cfg(feature = …)]` of the family of a field set.
fn family_cfg(fields: Fields) -> TokenStream {
    let feature = feature_of(fields);
    quote!(#[cfg(feature = #feature)])
}

/// The generated crate's macro that expands a dispatch arm of the family
/// `feature` builds to its block when the family is built and to `None`
/// when not: `__planar_arm` or `__spatial_arm`.
fn arm_macro(feature: &str) -> proc_macro2::Ident {
    ident(&format!("__{feature}_arm"))
}

/// The two definitions of the arm macro of the family `feature` builds: the
/// block when the feature is on, `None` when off.
fn arm_macro_definitions(feature: &str) -> TokenStream {
    let name = arm_macro(feature);
    let on =
        format!(" A dispatch arm of the {feature} kernels: built (the `{feature}` feature is on).");
    let off = format!(
        " A dispatch arm of the {feature} kernels: not built (the `{feature}` feature is off)."
    );
    quote! {
        #[doc = #on]
        #[cfg(feature = #feature)]
        #[doc(hidden)]
        #[macro_export]
        macro_rules! #name {
            ($arm:block) => { $arm };
        }
        #[doc = #off]
        #[cfg(not(feature = #feature))]
        #[doc(hidden)]
        #[macro_export]
        macro_rules! #name {
            ($arm:block) => { ::core::option::Option::None };
        }
    }
}

pub(crate) fn lib_file(specs: &[ElementSpec]) -> Result<(String, String), GenerateError> {
    // lib.rs holds only declarations, which prettyplease and rustfmt print
    // alike; every module is `#[rustfmt::skip]` so `cargo fmt` leaves the
    // generator's formatting alone.
    let skip: TokenStream = "#[rustfmt::skip]".parse().expect("attribute tokens");
    let mut mods = vec![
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
        let cfg = family_cfg(strain_spec.fields);
        mods.push(quote!(#[doc = #doc] #cfg #skip pub mod #m;));
        for measures in measures_of(strain_spec.fields) {
            let m = ident(&family_module_name(&strain_spec, measures));
            let doc = format!(
                " Strain kernels of the {} element with the {} measures (p = {}), {whose}.",
                strain_spec.element.name(),
                measures.kinematics.name(),
                measures.kinematic_order
            );
            mods.push(quote!(#[doc = #doc] #cfg #skip pub mod #m;));
        }
    }
    // rustfmt sorts `use` items by path; emit them in that order.
    let mut uses: Vec<(String, TokenStream)> = vec![
        (
            "flexbeam_kernel::*".into(),
            quote!(
                pub use flexbeam_kernel::*;
            ),
        ),
        (
            "catalogue::{CATALOGUE, GENERATED, Variant, feature_of, is_built}".into(),
            quote!(
                pub use catalogue::{CATALOGUE, GENERATED, Variant, feature_of, is_built};
            ),
        ),
    ];
    let (mut arms, mut arms_at) = (Vec::new(), Vec::new());
    let mut catalogue = Vec::new();
    for s in specs {
        let m = ident(&module_name(s));
        let doc = format!(" {} fields, {} element.", s.fields.name(), s.element.name());
        let cfg = family_cfg(s.fields);
        mods.push(quote!(#[doc = #doc] #cfg #skip pub mod #m;));
        let fields = fields_path(s.fields);
        let kind = element_path(s.element);
        let arm = arm_macro(feature_of(s.fields));
        for v in variants_of(*s) {
            let name = variant_name(&v);
            let ty = ident(&name);
            let kinematics = kinematics_path(v.measures.kinematics);
            let o = Literal::u8_unsuffixed(v.order.number());
            let p = Literal::u8_unsuffixed(v.measures.kinematic_order as u8);
            uses.push((format!("{m}::{ty}"), quote!(#cfg pub use #m::#ty;)));
            let block = quote!($crate::#arm!({
                type $t = $crate::#m::#ty;
                ::core::option::Option::Some($body)
            }));
            if v.measures.is_default() {
                arms.push(quote! {
                    ($crate::#fields, $crate::#kind, $crate::#kinematics, #o) => #block,
                });
            }
            arms_at.push(quote! {
                ($crate::#fields, $crate::#kind, $crate::#kinematics, #p, #o) => #block,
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
    if specs.iter().any(|s| s.fields.is_spatial()) {
        let m = ident(super::exact::MODULE);
        let cfg = family_cfg(Fields::Xyz);
        let doc = " xyz fields: the strain models exact in rotation (Gauss sums of generated point kernels).";
        mods.push(quote!(#[doc = #doc] #cfg #skip pub mod #m;));
        let fields = fields_path(Fields::Xyz);
        let kinematics = kinematics_path(crate::kinematics::Kinematics::SmallStrain);
        let arm = arm_macro(feature_of(Fields::Xyz));
        for (kind, _, _, _, name) in super::exact::VARIANTS {
            let kind_path = ident(kind);
            let ty = ident(name);
            uses.push((format!("{m}::{ty}"), quote!(#cfg pub use #m::#ty;)));
            let block = quote!($crate::#arm!({
                type $t = $crate::#m::#ty;
                ::core::option::Option::Some($body)
            }));
            arms.push(quote! {
                ($crate::#fields, $crate::ElementKind::#kind_path, $crate::#kinematics, 6) => #block,
            });
            arms_at.push(quote! {
                ($crate::#fields, $crate::ElementKind::#kind_path, $crate::#kinematics, 0, 6) => #block,
            });
            catalogue.push(quote! {
                Variant { name: #name, fields: #fields, element: ElementKind::#kind_path, kinematics: #kinematics, rotation_order: 0, order: 6, coupling_groups: 0 }
            });
        }
    }
    uses.sort_by(|a, b| a.0.cmp(&b.0));
    let uses = uses.into_iter().map(|u| u.1);
    // One arm macro per family, and what builds and names each field set.
    let mut features: Vec<&str> = specs.iter().map(|s| feature_of(s.fields)).collect();
    features.sort_unstable();
    features.dedup();
    let arm_macros = features.iter().map(|f| arm_macro_definitions(f));
    let all_fields: Vec<Fields> = Fields::ALL
        .into_iter()
        .filter(|f| specs.iter().any(|s| s.fields == *f))
        .collect();
    let feature_arms = all_fields.iter().map(|&f| {
        let path = fields_path(f);
        let feature = feature_of(f);
        quote!(#path => #feature,)
    });
    let built_arms = all_fields.iter().map(|&f| {
        let path = fields_path(f);
        let feature = feature_of(f);
        quote!(#path => cfg!(feature = #feature),)
    });
    let lib = quote! {
        #![doc = " Element kernels of flexbeam, written by `cargo xtask regenerate` from flexbeam-codegen."]
        #![doc = ""]
        #![doc = " Never edit these files: change the generator and regenerate. The readable"]
        #![doc = " equations of every kernel are under `generated/equations/`."]
        #![doc = ""]
        #![doc = " The element contract the kernels implement (flexbeam-kernel, written by"]
        #![doc = " hand) is re-exported whole: `flexbeam_generated::BeamElement` is"]
        #![doc = " `flexbeam_kernel::BeamElement`."]
        #![doc = ""]
        #![doc = " Two cargo features, both on by default, choose the kernel families"]
        #![doc = " compiled: `planar` (the x-y and x-z fields) and `spatial` (x-y-z);"]
        #![doc = " [`CATALOGUE`] and `with_variant!` hold the variants built, [`GENERATED`]"]
        #![doc = " all of them; [`is_built`] and [`feature_of`] say which family a build"]
        #![doc = " has and what builds it."]
        #[cfg(not(any(feature = "planar", feature = "spatial")))]
        compile_error!("flexbeam-generated without kernels: enable its `planar` or `spatial` feature (or both, the default)");
        #(#mods)*
        #(#uses)*
    };
    let cat = quote! {
        #![doc = " The catalogue of generated variants and the dispatch from a runtime"]
        #![doc = " choice of (fields, element, kinematics, order) to a monomorphized"]
        #![doc = " variant type."]
        use flexbeam_kernel::{ElementKind, Fields, Kinematics};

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
            /// rotation order of the spatial small-strain measures;
            /// `EXACT_ROTATION`, 0, for the measures exact in rotation).
            pub rotation_order: u8,
            /// Model order N.
            pub order: u8,
            /// The coupling groups of the strain energy a scene can switch
            /// off with this variant (`AXIAL_BENDING`, …; 0 for none).
            pub coupling_groups: u8,
        }

        impl std::fmt::Display for Variant {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                if self.rotation_order == self.kinematics.default_rotation_order_of(self.fields, self.order) {
                    write!(f, "{} {} {} order {}", self.fields, self.element, self.kinematics, self.order)
                } else if self.rotation_order == flexbeam_kernel::EXACT_ROTATION {
                    write!(f, "{} {} {} exact in rotation order {}", self.fields, self.element, self.kinematics, self.order)
                } else {
                    write!(f, "{} {} {} p = {} order {}", self.fields, self.element, self.kinematics, self.rotation_order, self.order)
                }
            }
        }

        /// Every generated variant, of the families this build compiles and
        /// of those it does not ([`is_built`]); [`CATALOGUE`] holds the ones
        /// built.
        pub const GENERATED: &[Variant] = &[#(#catalogue),*];

        /// Every generated variant of the families this build compiles (the
        /// `planar` and `spatial` features): the ones `with_variant!`
        /// dispatches to.
        pub const CATALOGUE: &[Variant] = &BUILT;

        /// [`GENERATED`] of the families built, in its order.
        const BUILT: [Variant; built_count()] = {
            let mut out = [GENERATED[0]; built_count()];
            let (mut i, mut n) = (0, 0);
            while i < GENERATED.len() {
                if is_built(GENERATED[i].fields) {
                    out[n] = GENERATED[i];
                    n += 1;
                }
                i += 1;
            }
            out
        };

        /// How many variants of [`GENERATED`] are built.
        const fn built_count() -> usize {
            let (mut i, mut n) = (0, 0);
            while i < GENERATED.len() {
                if is_built(GENERATED[i].fields) {
                    n += 1;
                }
                i += 1;
            }
            n
        }

        /// The cargo feature of flexbeam-generated that compiles the kernels
        /// of `fields` (flexbeam forwards it): `planar` for the x-y and x-z
        /// fields, `spatial` for the x-y-z ones.
        pub const fn feature_of(fields: Fields) -> &'static str {
            match fields {
                #(#feature_arms)*
            }
        }

        /// Whether this build compiles the kernels of `fields` (whether the
        /// feature [`feature_of`] names is on).
        pub const fn is_built(fields: Fields) -> bool {
            match fields {
                #(#built_arms)*
            }
        }

        #(#arm_macros)*

        /// Runs `$body` with `$t` bound to the variant type for `(fields,
        /// element, kinematics, order)` at the measures' default rotation
        /// order, monomorphized; `None` if no such variant exists or its
        /// family is not built ([`is_built`]).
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
