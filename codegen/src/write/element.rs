//! The element modules: one per fields × interpolation, with the kernels
//! shared by all its variants (mass, reference motion, flow, kinetic
//! energy and the inertia parts of the energy flow: they do not depend on
//! the strain measures), the plane's wrappers of the shared strain kernels,
//! and one `BeamElement` implementation per variant (measure family ×
//! model order).

use super::kernel::{
    Kernel, StateKernel, ident, joint_coupling_kernels, kernel, parameter_source, state_kernel,
    symmetric_output,
};
use super::point_mass::point_type_name;
use super::strain::{strain_wrappers, variant_strain_fn};
use super::{GenerateError, NOTICE, element_path, field_path, fields_path, kinematics_path};
use crate::catalogue::{element_type_name, strain_model_name, variant_name, variants_of};
use crate::element::{ElementSpec, EnergyEquations, InertiaEquations};
use crate::emit::{Output, format_file};
use crate::kinematics::ModelOrder;
use proc_macro2::{Literal, TokenStream};
use quote::quote;

pub(crate) fn element_module(
    s: &ElementSpec,
    inertia: &InertiaEquations,
    energy: &EnergyEquations,
) -> Result<String, GenerateError> {
    let n = s.ndof();
    let first_node: Vec<crate::element::Dof> =
        s.dofs().into_iter().filter(|d| d.node == 0).collect();
    let node_dofs: Vec<&str> = first_node.iter().map(|d| d.name.as_str()).collect();
    let dof_table: Vec<TokenStream> = first_node
        .iter()
        .map(|d| {
            let (name, field) = (&d.name, field_path(d.field));
            let derivative = Literal::u8_unsuffixed(d.derivative);
            let (clamped, shared) = (d.clamped, d.shared);
            quote!(Dof { name: #name, field: #field, derivative: #derivative, clamped: #clamped, shared: #shared })
        })
        .collect();
    let tip_mass = ident(&point_type_name(s.fields, "TipMass"));
    // A payload's rotation reads the tip's nodal slopes: cubic-axial only.
    let payload = if s.element == crate::element::ElementKind::CubicAxial {
        let payload = ident(&point_type_name(s.fields, "Payload"));
        quote!(crate::point_mass::#payload)
    } else {
        quote!(flexbeam_kernel::NoPoint)
    };
    let point_items = quote! {
        type TipMass = crate::point_mass::#tip_mass;
        type Payload = #payload;
    };
    let describe = format!(
        "{} fields, {} element: per node [{}], {} unknowns",
        s.fields.name(),
        s.element.name(),
        node_dofs.join(", "),
        n,
    );
    let module_doc = format!(" Element kernels: {describe}.");
    let mut items: Vec<TokenStream> = Vec::new();
    items.push(kernel(Kernel {
        name: "mass",
        doc: "Adds the mass matrix M = ∂r/∂q̈ (row-major).",
        reads_state: false,
        outputs: vec![symmetric_output("m", &inertia.mass, n)],
        n,
    }));
    let linear_part = |name: &'static str, doc: &'static str, part: &crate::element::LinearPart| {
        kernel(Kernel {
            name,
            doc,
            reads_state: false,
            outputs: vec![
                Output {
                    name: "c",
                    entries: part.c.clone(),
                    symmetric: None,
                },
                Output {
                    name: "k",
                    entries: part.k.clone(),
                    symmetric: None,
                },
                Output {
                    name: "f",
                    entries: part.f.clone(),
                    symmetric: None,
                },
            ],
            n,
        })
    };
    items.push(linear_part(
        "reference_motion",
        "Adds the fixed-length reference-motion terms: gyroscopic matrix (into c), reference stiffness (into k) and load f (r ∋ −f).",
        &inertia.reference,
    ));
    items.push(linear_part(
        "flow",
        "Adds the terms present only when the length varies or material slides: C_flow (into c), K_flow (into k), f_flow (r ∋ −f).",
        &inertia.flow,
    ));
    let element_input = || quote!(e: &ElementInputs);
    items.push(state_kernel(
        StateKernel {
            name: "kinetic_energy",
            doc: "Kinetic energy ½∫ρA|ṗ|² dx of the element's material relative to the joint frame, the sliding speed V and the transport terms of the material derivative included (½ q̇ᵀ M q̇ for a fixed, non-sliding element).",
            rates: 1,
            entries: vec![energy.kinetic.clone()],
            scalar: true,
            n,
        },
        element_input(),
        &parameter_source,
    ));
    items.push(state_kernel(
        StateKernel {
            name: "energy_flow",
            doc: "Adds the inertia parts of the element's energy flow (docs/telescopic.md): `out[0]` = ∫ρA (a − g)·w dx, w = ṗ − N q̇ the transport velocity (the drive power's inertia part); `out[1]` = `[½ρA|ṗ|²(V − ẋ)]` at ξ = 0 minus at ξ = 1, the kinetic energy carried in through the element's ends.",
            rates: 2,
            entries: vec![energy.drive_inertia.clone(), energy.kinetic_inflow.clone()],
            scalar: false,
            n,
        },
        element_input(),
        &parameter_source,
    ));
    let coupling = s.joint_coupling(inertia);
    items.extend(joint_coupling_kernels(
        ("", ""),
        "the element",
        &coupling,
        n,
        (element_input(), ""),
        &parameter_source,
    ));
    // The spatial elements keep the trait's fixed-length kernels, the
    // general ones: theirs would add a third to their modules' code.
    let flowless = !s.fields.is_spatial();
    if flowless {
        items.extend(joint_coupling_kernels(
        ("", "_fixed"),
        "the element",
        &coupling.without_flow(),
        n,
        (
            element_input(),
            " Its flow inputs (`e.flow`) must be zero: a fixed length on a fixed place, where the terms of a varying length and of sliding vanish and are left out.",
        ),
        &parameter_source,
    ));
    }
    let fixed_kernels = flowless.then(|| quote! {
        fn joint_moment_fixed(e: &ElementInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], h: &mut [f64], h_q: &mut [f64], h_q_dot: &mut [f64], h_q_ddot: &mut [f64], h_motion: &mut [f64]) { joint_moment_fixed(e, q, q_dot, q_ddot, h, h_q, h_q_dot, h_q_ddot, h_motion) }
        fn motion_gradient_fixed(e: &ElementInputs, q: &[f64], q_dot: &[f64], out: &mut [f64]) { motion_gradient_fixed(e, q, q_dot, out) }
        fn joint_moment_value_fixed(e: &ElementInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], h: &mut [f64]) { joint_moment_value_fixed(e, q, q_dot, q_ddot, h) }
    });
    items.extend(strain_wrappers(s));
    let fields = fields_path(s.fields);
    let kind = element_path(s.element);
    let strain_module = ident(&super::strain::strain_module_name(s));
    let ndof = Literal::usize_unsuffixed(n);
    let nn = Literal::usize_unsuffixed(n * n);
    let element_type = ident(&element_type_name(s));
    let element_doc = format!(
        " The {describe}, with the strain model `S` (one of this module's measure families at a model order): every variant of this module is this type with one of them."
    );
    items.push(quote! {
        #[doc = #element_doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct #element_type<S>(PhantomData<S>);
        impl<S: StrainModel> BeamElement for #element_type<S> {
            const NDOF: usize = #ndof;
            const DOFS: &'static [Dof] = &[#(#dof_table),*];
            const FIELDS: Fields = #fields;
            const ELEMENT: ElementKind = #kind;
            type Strain = S;
            #point_items
            fn shape_functions(xi: f64, l: f64, n: &mut [f64], n_x: &mut [f64]) { crate::#strain_module::shape_functions(xi, l, n, n_x) }
            fn mass(e: &ElementInputs, m: &mut [f64]) { mass(e, m) }
            fn stiffness(e: &ElementInputs, k: &mut [f64]) { stiffness(e, k) }
            fn reference_motion(e: &ElementInputs, g: &mut [f64], k: &mut [f64], f: &mut [f64]) { reference_motion(e, g, k, f) }
            fn flow(e: &ElementInputs, c: &mut [f64], k: &mut [f64], f: &mut [f64]) { flow(e, c, k, f) }
            fn kinetic_energy(e: &ElementInputs, q: &[f64], q_dot: &[f64]) -> f64 { kinetic_energy(e, q, q_dot) }
            fn joint_moment(e: &ElementInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], h: &mut [f64], h_q: &mut [f64], h_q_dot: &mut [f64], h_q_ddot: &mut [f64], h_motion: &mut [f64]) { joint_moment(e, q, q_dot, q_ddot, h, h_q, h_q_dot, h_q_ddot, h_motion) }
            fn motion_gradient(e: &ElementInputs, q: &[f64], q_dot: &[f64], out: &mut [f64]) { motion_gradient(e, q, q_dot, out) }
            fn joint_moment_value(e: &ElementInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], h: &mut [f64]) { joint_moment_value(e, q, q_dot, q_ddot, h) }
            #fixed_kernels
            fn energy_flow(e: &ElementInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64]) -> EnergyFlow {
                let (mut inertia, mut strain) = ([0.0; 2], [0.0; 2]);
                energy_flow(e, q, q_dot, q_ddot, &mut inertia);
                S::strain_energy_flow(e, q, &mut strain);
                EnergyFlow {
                    drive_inertia: inertia[0],
                    drive_strain: strain[0],
                    kinetic_inflow: inertia[1],
                    strain_inflow: strain[1],
                }
            }
            fn residual(e: &ElementInputs, q: &[f64], q_dot: &[f64], q_ddot: &[f64], r: &mut [f64]) {
                let (mut m, mut c, mut k, mut f) = ([0.0; #nn], [0.0; #nn], [0.0; #nn], [0.0; #ndof]);
                mass(e, &mut m);
                stiffness(e, &mut k);
                reference_motion(e, &mut c, &mut k, &mut f);
                flow(e, &mut c, &mut k, &mut f);
                add_linear_residual(#ndof, &m, &c, &k, &f, q, q_dot, q_ddot, r);
                S::strain_nonlinear_residual(e, q, r);
            }
            fn tangents(e: &ElementInputs, q: &[f64], d_q: &mut [f64], d_q_dot: &mut [f64], mass_matrix: &mut [f64]) {
                let mut f = [0.0; #ndof];
                let mut r = [0.0; #ndof];
                mass(e, mass_matrix);
                stiffness(e, d_q);
                reference_motion(e, d_q_dot, d_q, &mut f);
                flow(e, d_q_dot, d_q, &mut f);
                S::strain_nonlinear(e, q, &mut r, d_q);
            }
            fn residual_and_tangents(
                e: &ElementInputs,
                q: &[f64],
                q_dot: &[f64],
                q_ddot: &[f64],
                r: &mut [f64],
                d_q: &mut [f64],
                d_q_dot: &mut [f64],
                mass_matrix: &mut [f64],
            ) {
                let mut f = [0.0; #ndof];
                for buffer in [&mut *r, &mut *d_q, &mut *d_q_dot, &mut *mass_matrix] {
                    buffer.fill(0.0);
                }
                mass(e, mass_matrix);
                stiffness(e, d_q);
                reference_motion(e, d_q_dot, d_q, &mut f);
                flow(e, d_q_dot, d_q, &mut f);
                add_linear_residual(#ndof, mass_matrix, d_q_dot, d_q, &f, q, q_dot, q_ddot, r);
                S::strain_nonlinear(e, q, r, d_q);
            }
        }
    });
    for v in variants_of(*s) {
        let ty = ident(&variant_name(&v));
        let model = ident(&strain_model_name(&v));
        let (kinematics, order) = (v.measures.kinematics, v.order);
        let kinematics_value = kinematics_path(kinematics);
        let kin = Literal::u8_unsuffixed(v.measures.kinematic_order as u8);
        let order_number = Literal::u8_unsuffixed(order.number());
        let nonlinear = order != ModelOrder::Linear;
        let what = format!(
            "{} measures (kinematic order p = {}), model order N = {}{}",
            kinematics.name(),
            v.measures.kinematic_order,
            order.number(),
            if nonlinear {
                ""
            } else {
                " (the linear model, the same for both measure families)"
            }
        );
        let model_doc = format!(" Strain model: {what}.");
        let variant_doc = format!(" Variant: {describe}, {what}.");
        let f = |part: &str| ident(&variant_strain_fn(part, v.measures, order));
        let (strain_call, strain_residual_call) = if nonlinear {
            let (g, h) = (f("strain_nonlinear"), f("strain_nonlinear_residual"));
            (quote!(#g(e, q, r, k)), quote!(#h(e, q, r)))
        } else {
            (quote!(let _ = (e, q, r, k);), quote!(let _ = (e, q, r);))
        };
        let (energy_fn, strain_flow_fn) = (f("strain_energy"), f("strain_energy_flow"));
        let prepared = if nonlinear && !s.fields.is_spatial() {
            let family = ident(&super::strain::family_module_name(s, v.measures));
            let n = order.number();
            let (count, prepare, tangent, residual) = (
                ident(&format!("COEFFICIENTS_O{n}")),
                ident(&format!("prepare_o{n}")),
                ident(&format!("nonlinear_prepared_o{n}")),
                ident(&format!("nonlinear_residual_prepared_o{n}")),
            );
            let (tangent_lanes, residual_lanes) = (
                ident(&format!("nonlinear_prepared_o{n}_lanes")),
                ident(&format!("nonlinear_residual_prepared_o{n}_lanes")),
            );
            let ei = match s.fields.lateral()[..] {
                [lateral] => {
                    parameter_source(lateral.bending_stiffness().expect("a lateral field bends"))
                }
                _ => unreachable!("a planar element has one lateral field"),
            };
            quote! {
                const STRAIN_COEFFICIENTS: usize = crate::#family::#count;
                fn prepare_strain(e: &ElementInputs, c: &mut [f64]) { crate::#family::#prepare(e, #ei, c) }
                fn strain_nonlinear_prepared(_e: &ElementInputs, c: &[f64], q: &[f64], r: &mut [f64], k: &mut [f64]) { crate::#family::#tangent(c, q, r, k) }
                fn strain_nonlinear_residual_prepared(_e: &ElementInputs, c: &[f64], q: &[f64], r: &mut [f64]) { crate::#family::#residual(c, q, r) }
                const STRAIN_LANES: bool = true;
                fn strain_nonlinear_lanes<const L: usize>(_e: &[ElementInputs; L], c: &[Lanes<L>], q: &[Lanes<L>], r: &mut [Lanes<L>], k: &mut [Lanes<L>]) { crate::#family::#tangent_lanes(c, q, r, k) }
                fn strain_nonlinear_residual_lanes<const L: usize>(_e: &[ElementInputs; L], c: &[Lanes<L>], q: &[Lanes<L>], r: &mut [Lanes<L>]) { crate::#family::#residual_lanes(c, q, r) }
            }
        } else {
            quote!()
        };
        let coupled = if crate::element::COUPLING_ORDERS.contains(&order) {
            let [energy, flow, nl, res] = super::strain::coupled_fns(v.measures, order);
            let groups = Literal::u8_unsuffixed(crate::element::coupling_groups(s.fields));
            quote! {
                const COUPLING_GROUPS: u8 = #groups;
                fn strain_nonlinear_coupled(e: &ElementInputs, q: &[f64], enabled: u8, r: &mut [f64], k: &mut [f64]) { #nl(e, q, enabled, r, k) }
                fn strain_nonlinear_residual_coupled(e: &ElementInputs, q: &[f64], enabled: u8, r: &mut [f64]) { #res(e, q, enabled, r) }
                fn strain_energy_coupled(e: &ElementInputs, q: &[f64], enabled: u8) -> f64 { #energy(e, q, enabled) }
                fn strain_energy_flow_coupled(e: &ElementInputs, q: &[f64], enabled: u8, out: &mut [f64]) { #flow(e, q, enabled, out) }
            }
        } else {
            quote!()
        };
        items.push(quote! {
            #[doc = #model_doc]
            #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
            pub struct #model;
            impl StrainModel for #model {
                const KINEMATICS: Kinematics = #kinematics_value;
                const ORDER: u8 = #order_number;
                const KINEMATIC_ORDER: u8 = #kin;
                fn strain_nonlinear(e: &ElementInputs, q: &[f64], r: &mut [f64], k: &mut [f64]) { #strain_call }
                fn strain_nonlinear_residual(e: &ElementInputs, q: &[f64], r: &mut [f64]) { #strain_residual_call }
                fn strain_energy(e: &ElementInputs, q: &[f64]) -> f64 { #energy_fn(e, q) }
                fn strain_energy_flow(e: &ElementInputs, q: &[f64], out: &mut [f64]) { #strain_flow_fn(e, q, out) }
                #prepared
                #coupled
            }
            #[doc = #variant_doc]
            pub type #ty = #element_type<#model>;
        });
    }
    // The lane kernels are the planar strain models' (`prepared` above).
    let lanes = (!s.fields.is_spatial()).then(|| quote!(Lanes,));
    let tokens = quote! {
        #![doc = #module_doc]
        #![allow(clippy::too_many_lines, clippy::too_many_arguments, clippy::unreadable_literal, clippy::excessive_precision, unused_variables)]
        use flexbeam_kernel::{BeamElement, Dof, ElementInputs, ElementKind, EnergyFlow, Field, Fields, Kinematics, #lanes StrainModel, add_linear_residual};
        use std::marker::PhantomData;
        #(#items)*
    };
    format_file(NOTICE, tokens).map_err(|e| GenerateError::Syntax(e.to_string()))
}

/// `shape_functions(xi, l, n, n_x)`: every unknown's shape function
/// `N_j = l^p Σ c_k ξ^k` and its axial derivative `∂N_j/∂x = (1/l) ∂N_j/∂ξ`
/// at ξ, in Horner form, from the shape tables (the one home of the
/// interpolation).
pub(crate) fn shape_function_kernel(s: &ElementSpec) -> TokenStream {
    // Horner's form without zero terms: `(2.0 * xi - 3.0) * xi * xi + 1.0`.
    let horner = |coeffs: &[f64]| -> TokenStream {
        let Some(top) = coeffs.iter().rposition(|c| *c != 0.0) else {
            return quote!(0.0);
        };
        let lead = Literal::f64_unsuffixed(coeffs[top]);
        let mut expr = quote!(#lead);
        let mut is_sum = false;
        for (k, c) in coeffs[..top].iter().rev().enumerate() {
            let lead = coeffs[top];
            expr = if k == 0 && lead == 1.0 {
                // ±1 · ξ is ±ξ.
                quote!(xi)
            } else if k == 0 && lead == -1.0 {
                quote!(-xi)
            } else if is_sum {
                quote!((#expr) * xi)
            } else {
                quote!(#expr * xi)
            };
            is_sum = false;
            if *c != 0.0 {
                let magnitude = Literal::f64_unsuffixed(c.abs());
                expr = if *c > 0.0 {
                    quote!(#expr + #magnitude)
                } else {
                    quote!(#expr - #magnitude)
                };
                is_sum = true;
            }
        }
        expr
    };
    let lines: Vec<TokenStream> = s
        .shape_functions()
        .iter()
        .enumerate()
        .map(|(j, f)| {
            let c: Vec<f64> = f.coeffs.iter().map(|&(n, d)| n as f64 / d as f64).collect();
            let dc: Vec<f64> = c
                .iter()
                .enumerate()
                .skip(1)
                .map(|(k, c)| k as f64 * c)
                .collect();
            let (value, slope) = (horner(&c), horner(&dc));
            let j = Literal::usize_unsuffixed(j);
            // N = l^p φ(ξ), ∂N/∂x = l^(p−1) φ'(ξ), p ∈ {0, 1}.
            match f.l_power {
                0 => quote! { n[#j] = #value; n_x[#j] = (#slope) / l; },
                1 => quote! { n[#j] = l * (#value); n_x[#j] = #slope; },
                p => unreachable!("shape functions carry l⁰ or l¹, not l^{p}"),
            }
        })
        .collect();
    quote! {
        /// Writes the shape function `N_j(ξ, l)` of every unknown at `xi` into
        /// `n` and its axial derivative `∂N_j/∂x` into `n_x` (each unknown
        /// interpolates its own field, `Dof::field`).
        pub fn shape_functions(xi: f64, l: f64, n: &mut [f64], n_x: &mut [f64]) {
            #(#lines)*
        }
    }
}
