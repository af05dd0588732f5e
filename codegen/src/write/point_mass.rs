//! The point-mass module: the inertia, gravity and energy of a mass at a
//! node (a payload), per plane.

use super::kernel::{
    Kernel, StateKernel, ident, joint_coupling_kernels, kernel_with, point_source, state_kernel,
    symmetric_output,
};
use super::{GenerateError, NOTICE};
use crate::element::{Field, Fields, LinearPart, payload_unknowns, point_mass_fields};
use crate::emit::{Output, format_file};
use proc_macro2::TokenStream;
use quote::quote;

/// The unknowns of a plane's point-mass kernels, for their docs: `u, v`.
fn unknowns(fields: Fields) -> String {
    let names: Vec<&str> = point_mass_fields(fields).iter().map(|f| f.name()).collect();
    names.join(", ")
}

/// The point-mass kernels of every plane, `<plane>_<part>` (e.g.
/// `xy_mass`); each variant's `BeamElement::point_mass_*` calls its plane's.
pub(crate) fn point_mass_module() -> Result<String, GenerateError> {
    let mut items = Vec::new();
    for fields in Fields::ALL {
        let inertia = crate::element::point_mass_inertia(fields);
        let prefix = fields.name();
        let unknowns = unknowns(fields);
        let n = point_mass_fields(fields).len();
        let input = quote!(p: &PointInputs);
        let mass_doc =
            format!("Adds the mass matrix of a point mass on the unknowns [{unknowns}].");
        items.push(kernel_with(
            Kernel {
                name: &format!("{prefix}_mass"),
                doc: &mass_doc,
                reads_state: false,
                outputs: vec![symmetric_output("m", &inertia.mass, n)],
                n,
            },
            input.clone(),
            &point_source,
        ));
        for (part, what, lp) in [
            (
                "reference_motion",
                "fixed-place reference-motion terms",
                &inertia.reference,
            ),
            (
                "flow",
                "terms of a moving place (x_dot, x_ddot)",
                &inertia.flow,
            ),
        ] {
            let doc = format!(
                "Adds the {what} of a point mass on [{unknowns}]: c (of q̇), k (of q), load f (r ∋ −f)."
            );
            items.push(linear_part_kernel(&format!("{prefix}_{part}"), &doc, lp, n));
        }
    }
    for fields in Fields::ALL {
        let prefix = fields.name();
        let unknowns = unknowns(fields);
        let n = point_mass_fields(fields).len();
        let (kinetic, drive) = crate::element::point_mass_energy(fields);
        let doc = format!(
            "Adds the energy of a point mass on [{unknowns}]: `out[0]` = ½ m|ṗ|², its kinetic energy relative to the joint frame; `out[1]` = m (a − g)·(ẋ e_x), the drive power on it (docs/telescopic.md)."
        );
        items.push(state_kernel(
            StateKernel {
                name: &format!("{prefix}_energy"),
                doc: &doc,
                rates: 2,
                entries: vec![kinetic, drive],
                scalar: false,
                n,
            },
            quote!(p: &PointInputs),
            &point_source,
        ));
    }
    for fields in Fields::ALL {
        let prefix = fields.name();
        let n = point_mass_fields(fields).len();
        let (kinetic, _) = crate::element::point_mass_energy(fields);
        let doc = format!(
            "Kinetic energy ½ m|ṗ|² of a point mass on [{}] relative to the joint frame (`out[0]` of `{prefix}_energy`, without reading q̈).",
            unknowns(fields)
        );
        items.push(state_kernel(
            StateKernel {
                name: &format!("{prefix}_kinetic_energy"),
                doc: &doc,
                rates: 1,
                entries: vec![kinetic],
                scalar: true,
                n,
            },
            quote!(p: &PointInputs),
            &point_source,
        ));
    }
    for fields in Fields::ALL {
        let n = point_mass_fields(fields).len();
        items.extend(joint_coupling_kernels(
            (&format!("{}_", fields.name()), ""),
            &format!("a point mass on [{}]", unknowns(fields)),
            &crate::element::point_mass_joint_coupling(fields),
            n,
            (quote!(p: &PointInputs), ""),
            &point_source,
        ));
    }
    for fields in Fields::ALL {
        payload_kernels(fields, &mut items);
    }
    for fields in Fields::ALL {
        items.push(point_kernel_types(fields));
    }
    let tokens = quote! {
        #![doc = " Point-mass kernels (a payload at a node): the inertia and gravity of a"]
        #![doc = " mass at an axial place, on the node's unknowns [u, lateral], with the same"]
        #![doc = " absolute acceleration as the beam's particles; and a payload's rotary"]
        #![doc = " inertia on the tip section's rotation (`<plane>_payload_*`)."]
        #![allow(clippy::too_many_lines, clippy::too_many_arguments, clippy::unreadable_literal, clippy::excessive_precision, unused_variables)]
        use flexbeam_kernel::{Field, PointInputs, PointKernel, PointMassEnergy};
        #(#items)*
    };
    format_file(NOTICE, tokens).map_err(|e| GenerateError::Syntax(e.to_string()))
}

/// The name of a plane's point-kernel type `<Plane><what>`, e.g.
/// `XyTipMass`.
pub(crate) fn point_type_name(fields: Fields, what: &str) -> String {
    let plane = fields.name();
    let mut name = plane[..1].to_uppercase();
    name.push_str(&plane[1..]);
    name.push_str(what);
    name
}

/// A plane's two `PointKernel` types: `<Plane>TipMass` (a point mass at
/// the tip, on the node's displacement values) and `<Plane>Payload` (a
/// payload's rotary inertia, on the tip's slopes and twist), each calling
/// the plane's kernels above.
fn point_kernel_types(fields: Fields) -> TokenStream {
    let prefix = fields.name();
    let k = |part: &str| ident(&format!("{prefix}_{part}"));
    let tip = ident(&point_type_name(fields, "TipMass"));
    let payload = ident(&point_type_name(fields, "Payload"));
    let tip_unknowns = point_mass_fields(fields).into_iter().map(|f| {
        let f = super::field_path(f);
        quote!((#f, 0))
    });
    let payload_unknowns = payload_unknowns(fields).into_iter().map(|(f, d)| {
        let (f, d) = (super::field_path(f), proc_macro2::Literal::u8_unsuffixed(d));
        quote!((#f, #d))
    });
    let tip_doc =
        format!(" A point mass at the tip of a {prefix} element: the kernels `{prefix}_*` above.");
    let payload_doc = format!(
        " A payload's rotary inertia at the tip of a {prefix} element: the kernels `{prefix}_payload_*` above."
    );
    let (mass, reference, flow, kinetic, energy, joint, gradient, value) = (
        k("mass"),
        k("reference_motion"),
        k("flow"),
        k("kinetic_energy"),
        k("energy"),
        k("joint_moment"),
        k("motion_gradient"),
        k("joint_moment_value"),
    );
    let (p_mass, p_reference, p_kinetic, p_joint, p_gradient, p_value) = (
        k("payload_mass"),
        k("payload_reference_motion"),
        k("payload_kinetic_energy"),
        k("payload_joint_moment"),
        k("payload_motion_gradient"),
        k("payload_joint_moment_value"),
    );
    quote! {
        #[doc = #tip_doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct #tip;
        impl PointKernel for #tip {
            const UNKNOWNS: &'static [(Field, u8)] = &[#(#tip_unknowns),*];
            fn mass_matrix(p: &PointInputs, m: &mut [f64]) { #mass(p, m) }
            fn reference_motion(p: &PointInputs, c: &mut [f64], k: &mut [f64], f: &mut [f64]) { #reference(p, c, k, f) }
            fn flow(p: &PointInputs, c: &mut [f64], k: &mut [f64], f: &mut [f64]) { #flow(p, c, k, f) }
            fn kinetic_energy(p: &PointInputs, q: &[f64], q_dot: &[f64]) -> f64 { #kinetic(p, q, q_dot) }
            fn energy(p: &PointInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64]) -> PointMassEnergy {
                let mut out = [0.0; 2];
                #energy(p, q, q_dot, q_ddot, &mut out);
                PointMassEnergy { kinetic: out[0], drive_inertia: out[1] }
            }
            fn joint_moment(p: &PointInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], h: &mut [f64], h_q: &mut [f64], h_q_dot: &mut [f64], h_q_ddot: &mut [f64], h_motion: &mut [f64]) { #joint(p, q, q_dot, q_ddot, h, h_q, h_q_dot, h_q_ddot, h_motion) }
            fn motion_gradient(p: &PointInputs, q: &[f64], q_dot: &[f64], out: &mut [f64]) { #gradient(p, q, q_dot, out) }
            fn joint_moment_value(p: &PointInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], h: &mut [f64]) { #value(p, q, q_dot, q_ddot, h) }
        }
        #[doc = #payload_doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct #payload;
        impl PointKernel for #payload {
            const UNKNOWNS: &'static [(Field, u8)] = &[#(#payload_unknowns),*];
            fn mass_matrix(p: &PointInputs, m: &mut [f64]) { #p_mass(p, m) }
            fn reference_motion(p: &PointInputs, c: &mut [f64], k: &mut [f64], f: &mut [f64]) { #p_reference(p, c, k, f) }
            fn kinetic_energy(p: &PointInputs, q: &[f64], q_dot: &[f64]) -> f64 { #p_kinetic(p, q, q_dot) }
            fn joint_moment(p: &PointInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], h: &mut [f64], h_q: &mut [f64], h_q_dot: &mut [f64], h_q_ddot: &mut [f64], h_motion: &mut [f64]) { #p_joint(p, q, q_dot, q_ddot, h, h_q, h_q_dot, h_q_ddot, h_motion) }
            fn motion_gradient(p: &PointInputs, q: &[f64], q_dot: &[f64], out: &mut [f64]) { #p_gradient(p, q, q_dot, out) }
            fn joint_moment_value(p: &PointInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], h: &mut [f64]) { #p_value(p, q, q_dot, q_ddot, h) }
        }
    }
}

/// The unknowns of a plane's payload kernels, for their docs: `u_x, v_x`.
fn payload_names(fields: Fields) -> String {
    let names: Vec<String> = payload_unknowns(fields)
        .iter()
        .map(|(f, d)| match (f, d) {
            (Field::Phi, 0) => "phi".to_owned(),
            (f, _) => format!("{}_x", f.name()),
        })
        .collect();
    names.join(", ")
}

/// A plane's payload kernels: `<plane>_payload_mass`,
/// `<plane>_payload_reference_motion` and `<plane>_payload_kinetic_energy`
/// (the rotary inertia of a rigid payload at the tip, on the tip unknowns of
/// `element::payload_unknowns`).
fn payload_kernels(fields: Fields, items: &mut Vec<TokenStream>) {
    let inertia = crate::element::payload_inertia(fields);
    let prefix = fields.name();
    let unknowns = payload_names(fields);
    let n = payload_unknowns(fields).len();
    let input = quote!(p: &PointInputs);
    items.push(kernel_with(
        Kernel {
            name: &format!("{prefix}_payload_mass"),
            doc: &format!(
                "Adds the rotary mass matrix of a payload at the tip (principal moments `p.rotary_inertia` about the section axes) on the unknowns [{unknowns}]."
            ),
            reads_state: false,
            outputs: vec![symmetric_output("m", &inertia.mass, n)],
            n,
        },
        input.clone(),
        &point_source,
    ));
    items.push(linear_part_kernel(
        &format!("{prefix}_payload_reference_motion"),
        &format!(
            "Adds the reference-motion terms of a payload's rotary inertia on [{unknowns}]: c (of q̇), k (of q), load f (r ∋ −f)."
        ),
        &inertia.reference,
        n,
    ));
    assert!(
        inertia
            .flow
            .c
            .iter()
            .chain(&inertia.flow.k)
            .chain(&inertia.flow.f)
            .all(|e| e.is_zero()),
        "a payload's rotation has no flow terms"
    );
    items.push(state_kernel(
        StateKernel {
            name: &format!("{prefix}_payload_kinetic_energy"),
            doc: &format!(
                "Rotational kinetic energy ½ Ω_rᵀ J Ω_r of a payload on [{unknowns}] relative to the joint frame."
            ),
            rates: 1,
            entries: vec![crate::element::payload_kinetic_energy(fields)],
            scalar: true,
            n,
        },
        input,
        &point_source,
    ));
    items.extend(joint_coupling_kernels(
        (&format!("{prefix}_payload_"), ""),
        &format!("a payload's rotary inertia on [{unknowns}]"),
        &crate::element::payload_joint_coupling(fields),
        n,
        (quote!(p: &PointInputs), ""),
        &point_source,
    ));
}

/// A point kernel adding a linear part: `c` (of q̇), `k` (of q), load `f`.
fn linear_part_kernel(name: &str, doc: &str, lp: &LinearPart, n: usize) -> TokenStream {
    let output = |name: &'static str, entries: &[crate::poly::Poly]| Output {
        name,
        entries: entries.to_vec(),
        symmetric: None,
    };
    kernel_with(
        Kernel {
            name,
            doc,
            reads_state: false,
            outputs: vec![output("c", &lp.c), output("k", &lp.k), output("f", &lp.f)],
            n,
        },
        quote!(p: &PointInputs),
        &point_source,
    )
}
