//! The shape of a generated kernel function: how it reads its inputs and
//! the state, its arguments, the checks of their lengths, and the body from
//! [`crate::emit::kernel_body`]. Shared by the element, strain and
//! point-mass writers; no mechanics, no file layout.

use crate::element::is_symmetric;
use crate::emit::{Output, kernel_body};
use crate::symbols::*;
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

pub(crate) fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

/// How the generated kernels read each parameter from `e: &ElementInputs`.
pub fn parameter_source(v: Var) -> TokenStream {
    let idx = |k: usize| Literal::usize_unsuffixed(k);
    match v {
        L => quote!(e.l),
        X_A => quote!(e.x_a),
        EA => quote!(e.section.ea),
        EIY => quote!(e.section.eiy),
        EIZ => quote!(e.section.eiz),
        GJ => quote!(e.section.gj),
        RHO_A => quote!(e.section.rho_a),
        RHO_IP => quote!(e.section.rho_ip),
        RHO_IY => quote!(e.section.rho_iy),
        RHO_IZ => quote!(e.section.rho_iz),
        L_DOT => quote!(e.flow.l_dot),
        L_DDOT => quote!(e.flow.l_ddot),
        X_A_DOT => quote!(e.flow.x_a_dot),
        X_A_DDOT => quote!(e.flow.x_a_ddot),
        V => quote!(e.flow.v),
        V_DOT => quote!(e.flow.v_dot),
        _ => {
            let groups = [
                ([OMEGA_X, OMEGA_Y, OMEGA_Z], quote!(omega)),
                ([OMEGA_DOT_X, OMEGA_DOT_Y, OMEGA_DOT_Z], quote!(omega_dot)),
                ([A_G_X, A_G_Y, A_G_Z], quote!(a_g)),
                ([G_X, G_Y, G_Z], quote!(g)),
            ];
            for (vars, field) in groups {
                if let Some(k) = vars.iter().position(|&x| x == v) {
                    let k = idx(k);
                    return quote!(e.motion.#field[#k]);
                }
            }
            panic!("no kernel input for {v}")
        }
    }
}

pub(crate) fn state_source(v: Var) -> TokenStream {
    match v.role() {
        Role::State {
            derivative: 0,
            index,
        } => {
            let i = Literal::usize_unsuffixed(index);
            quote!(q[#i])
        }
        other => panic!("kernel reads only q, not {v} ({other:?})"),
    }
}

/// Reads q, q̇ and q̈ (the energy kernels).
pub(crate) fn full_state_source(v: Var) -> TokenStream {
    match v.role() {
        Role::State { derivative, index } => {
            let i = Literal::usize_unsuffixed(index);
            match derivative {
                0 => quote!(q[#i]),
                1 => quote!(q_dot[#i]),
                _ => quote!(q_ddot[#i]),
            }
        }
        other => panic!("{v} is not a state variable ({other:?})"),
    }
}

/// Reads the strain coordinates `a` (the kernels written in them).
pub(crate) fn coordinate_source(v: Var) -> TokenStream {
    match v.role() {
        Role::Coordinate { index } => {
            let i = Literal::usize_unsuffixed(index);
            quote!(a[#i])
        }
        other => panic!("coordinate kernel reads only a, not {v} ({other:?})"),
    }
}

/// A kernel of the strain coordinates: `fn name(input, a, outputs…)`
/// adding into its outputs, or returning the single entry of a scalar
/// output named `value`.
pub(crate) struct CoordinateKernel<'a> {
    pub(crate) name: &'a str,
    pub(crate) doc: &'a str,
    pub(crate) outputs: Vec<Output>,
    /// Number of coordinates.
    pub(crate) count: usize,
}

pub(crate) fn coordinate_kernel(
    k: CoordinateKernel<'_>,
    input: TokenStream,
    source: &crate::emit::ParameterSource,
) -> TokenStream {
    let name = ident(k.name);
    let doc = format!(" {}", k.doc);
    let body = kernel_body(&k.outputs, source, &coordinate_source);
    let scalar = matches!(&k.outputs[..], [o] if o.name == "value");
    let mut checks: Vec<(&str, usize)> = vec![("a", k.count)];
    if scalar {
        let checks = length_checks(&checks);
        return quote! {
            #[doc = #doc]
            pub fn #name(#input, a: &[f64]) -> f64 {
                #checks
                let mut value = [0.0];
                #body
                value[0]
            }
        };
    }
    let mut args = vec![input, quote!(a: &[f64])];
    for o in &k.outputs {
        let id = ident(o.name);
        args.push(quote!(#id: &mut [f64]));
        checks.push((o.name, o.entries.len()));
    }
    let checks = length_checks(&checks);
    quote! {
        #[doc = #doc]
        pub fn #name(#(#args),*) {
            #checks
            #body
        }
    }
}

/// A kernel of the state and its rates: `fn name(input, q, [q_dot, [q_ddot,]] out)`
/// adding `entries` into `out`, or returning the single entry when `scalar`.
pub(crate) struct StateKernel<'a> {
    pub(crate) name: &'a str,
    pub(crate) doc: &'a str,
    /// 0: reads q; 1: q and q̇; 2: q, q̇ and q̈.
    pub(crate) rates: usize,
    pub(crate) entries: Vec<crate::poly::Poly>,
    pub(crate) scalar: bool,
    pub(crate) n: usize,
}

pub(crate) fn state_kernel(
    k: StateKernel<'_>,
    input: TokenStream,
    source: &crate::emit::ParameterSource,
) -> TokenStream {
    let id = ident(k.name);
    let doc = format!(" {}", k.doc);
    let body = kernel_body(
        &[Output {
            name: if k.scalar { "value" } else { "out" },
            entries: k.entries.clone(),
            symmetric: None,
        }],
        source,
        &full_state_source,
    );
    let names = ["q", "q_dot", "q_ddot"];
    let mut args = vec![input];
    let mut checks: Vec<(&str, usize)> = Vec::new();
    for name in &names[..=k.rates] {
        let a = ident(name);
        args.push(quote!(#a: &[f64]));
        checks.push((name, k.n));
    }
    if k.scalar {
        let checks = length_checks(&checks);
        quote! {
            #[doc = #doc]
            pub fn #id(#(#args),*) -> f64 {
                #checks
                let mut value = [0.0];
                #body
                value[0]
            }
        }
    } else {
        args.push(quote!(out: &mut [f64]));
        checks.push(("out", k.entries.len()));
        let checks = length_checks(&checks);
        quote! {
            #[doc = #doc]
            pub fn #id(#(#args),*) {
                #checks
                #body
            }
        }
    }
}

/// A kernel of the state with several outputs:
/// `fn name(input, q, [q_dot, [q_ddot,]] outputs…)` adding into each.
pub(crate) fn state_kernel_outputs(
    name: &str,
    doc: &str,
    rates: usize,
    outputs: Vec<Output>,
    n: usize,
    input: TokenStream,
    source: &crate::emit::ParameterSource,
) -> TokenStream {
    let id = ident(name);
    let doc = format!(" {doc}");
    let body = kernel_body(&outputs, source, &full_state_source);
    let names = ["q", "q_dot", "q_ddot"];
    let mut args = vec![input];
    let mut checks: Vec<(&str, usize)> = Vec::new();
    for name in &names[..=rates] {
        let a = ident(name);
        args.push(quote!(#a: &[f64]));
        checks.push((name, n));
    }
    for o in &outputs {
        let a = ident(o.name);
        args.push(quote!(#a: &mut [f64]));
        checks.push((o.name, o.entries.len()));
    }
    let checks = length_checks(&checks);
    quote! {
        #[doc = #doc]
        pub fn #id(#(#args),*) {
            #checks
            #body
        }
    }
}

/// The kernels of a joint coupling (`element::JointCoupling`):
/// `<prefix>joint_moment(input, q, q_dot, q_ddot, h, h_q, h_q_dot, h_q_ddot,
/// h_motion)`, `<prefix>motion_gradient(input, q, q_dot, out)` and the
/// moment alone, `<prefix>joint_moment_value(input, q, q_dot, q_ddot, h)`
/// (a record's joint torque needs no derivatives). Each name ends in
/// `suffix`, and `note` ends each doc (the kernels of an element without
/// flow terms, [`crate::element::JointCoupling::without_flow`]).
pub(crate) fn joint_coupling_kernels(
    (prefix, suffix): (&str, &str),
    what: &str,
    coupling: &crate::element::JointCoupling,
    n: usize,
    (input, note): (TokenStream, &str),
    source: &crate::emit::ParameterSource,
) -> [TokenStream; 3] {
    let output = |name: &'static str, entries: &[crate::poly::Poly]| Output {
        name,
        entries: entries.to_vec(),
        symmetric: None,
    };
    let moment = state_kernel_outputs(
        &format!("{prefix}joint_moment{suffix}"),
        &format!(
            "Adds the moment about the joint origin of {what}'s inertia and gravity forces in joint components, `h` = H (the torque the joint spends on it), and its derivatives (row-major): `h_q` = ∂H/∂q, `h_q_dot` = ∂H/∂q̇, `h_q_ddot` = ∂H/∂q̈ (3 × {n}), `h_motion` = ∂H/∂(ω, ω̇, a_G, g) (3 × 12).{note}"
        ),
        2,
        vec![
            output("h", &coupling.moment),
            output("h_q", &coupling.moment_q),
            output("h_q_dot", &coupling.moment_q_dot),
            output("h_q_ddot", &coupling.moment_q_ddot),
            output("h_motion", &coupling.moment_motion),
        ],
        n,
        input.clone(),
        source,
    );
    let value = state_kernel_outputs(
        &format!("{prefix}joint_moment_value{suffix}"),
        &format!(
            "Adds the moment about the joint origin of {what}'s inertia and gravity forces in joint components, `h` = H (the torque the joint spends on it), without its derivatives.{note}"
        ),
        2,
        vec![output("h", &coupling.moment)],
        n,
        input.clone(),
        source,
    );
    let gradient = state_kernel_outputs(
        &format!("{prefix}motion_gradient{suffix}"),
        &format!(
            "Adds the derivatives of {what}'s inertia residual with respect to the motion inputs, `out` = ∂r/∂(ω, ω̇, a_G, g) ({n} × 12, row-major).{note}"
        ),
        1,
        vec![output("out", &coupling.residual_motion)],
        n,
        input,
        source,
    );
    [moment, gradient, value]
}

pub(crate) fn length_checks(checks: &[(&str, usize)]) -> TokenStream {
    let mut out = TokenStream::new();
    for (name, len) in checks {
        let id = ident(name);
        let n = Literal::usize_unsuffixed(*len);
        let msg = format!("{name} must hold {len} entries");
        out.extend(quote!(assert_eq!(#id.len(), #n, #msg);));
    }
    out
}

pub(crate) struct Kernel<'a> {
    pub(crate) name: &'a str,
    pub(crate) doc: &'a str,
    pub(crate) reads_state: bool,
    pub(crate) outputs: Vec<Output>,
    pub(crate) n: usize,
}

pub(crate) fn kernel(k: Kernel<'_>) -> TokenStream {
    kernel_with(k, quote!(e: &ElementInputs), &parameter_source)
}

/// How point-mass kernels read their parameters from `p: &PointInputs`.
pub fn point_source(v: Var) -> TokenStream {
    match v {
        POINT_MASS => quote!(p.mass),
        X_A => quote!(p.x),
        X_A_DOT => quote!(p.x_dot),
        X_A_DDOT => quote!(p.x_ddot),
        PAYLOAD_JX => quote!(p.rotary_inertia[0]),
        PAYLOAD_JY => quote!(p.rotary_inertia[1]),
        PAYLOAD_JZ => quote!(p.rotary_inertia[2]),
        other => {
            // Motion inputs read the same fields as the element kernels.
            let t = parameter_source(other).to_string();
            assert!(
                t.starts_with("e . motion"),
                "no point-mass input for {other}"
            );
            let rest: TokenStream = t.trim_start_matches("e . ").parse().unwrap();
            quote!(p.#rest)
        }
    }
}

pub(crate) fn kernel_with(
    k: Kernel<'_>,
    input: TokenStream,
    source: &crate::emit::ParameterSource,
) -> TokenStream {
    let name = ident(k.name);
    let doc = format!(" {}", k.doc);
    let body = kernel_body(&k.outputs, source, &state_source);
    let mut args = vec![input];
    let mut checks: Vec<(&str, usize)> = Vec::new();
    if k.reads_state {
        args.push(quote!(q: &[f64]));
        checks.push(("q", k.n));
    }
    for o in &k.outputs {
        let id = ident(o.name);
        args.push(quote!(#id: &mut [f64]));
        checks.push((o.name, o.entries.len()));
    }
    let checks = length_checks(&checks);
    quote! {
        #[doc = #doc]
        pub fn #name(#(#args),*) {
            #checks
            #body
        }
    }
}

pub(crate) fn symmetric_output(name: &'static str, m: &[crate::poly::Poly], n: usize) -> Output {
    let symmetric = is_symmetric(&m.to_vec(), n).then_some(n);
    Output {
        name,
        entries: m.to_vec(),
        symmetric,
    }
}
