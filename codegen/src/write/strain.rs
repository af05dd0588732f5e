//! The strain modules. Per interpolation, `strain_<element>` holds what the
//! x-y and x-z variants and both measure families share: the linear
//! stiffness, the strain and transport coordinates (`a = J q`, `b = T q`),
//! the linear model (the same for both families, checked), and the strain
//! kernels of every variant in the unknowns, which go through the
//! coordinates; `strain_<element>_<family>` holds a family's energy, the
//! gradient and Hessian beyond linear and the end densities in the
//! coordinates, per model order. The planes share them with EI_y → EI_z
//! (checked before sharing); each element module's wrappers pass its
//! plane's bending stiffness.

use super::kernel::{
    CoordinateKernel, Kernel, coordinate_kernel, ident, kernel_with, parameter_source,
    symmetric_output,
};
use super::{GenerateError, NOTICE};
use crate::catalogue::{measures_of, model_orders_of, rotation_order_tag, snake};
use crate::element::{
    COUPLING_ORDERS, CoordinateStrainEquations, CoordinateStrainFlow, CouplingPart, ElementSpec,
    PolyMatrix, StrainCoordinates,
};
use crate::emit::{Output, format_file};
use crate::kinematics::{Kinematics, Measures, ModelOrder, StrainMeasures};
use crate::poly::Poly;
use crate::symbols::*;
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// A family's strain equations in an element's coordinates.
pub(crate) struct FamilyStrain {
    /// The measures.
    pub(crate) measures: Measures,
    /// The measures themselves, for the readable equations.
    pub(crate) strain_measures: StrainMeasures,
    /// Every model order above 2: the equations and the flow.
    pub(crate) orders: Vec<(CoordinateStrainEquations, CoordinateStrainFlow)>,
    /// The coupling parts of the orders whose groups can be switched off
    /// (`element::COUPLING_ORDERS`).
    pub(crate) couplings: Vec<(ModelOrder, Vec<CouplingPart>)>,
}

/// The strain equations of one element module, in its strain coordinates:
/// what its strain kernels are written from.
pub(crate) struct ElementStrain {
    /// The element.
    pub(crate) spec: ElementSpec,
    /// Its strain and transport coordinates.
    pub(crate) coordinates: StrainCoordinates,
    /// The linear stiffness K, in the unknowns.
    pub(crate) stiffness: PolyMatrix,
    /// Model order 2, the same for every family.
    pub(crate) linear: CoordinateStrainEquations,
    /// Its energy flow.
    pub(crate) linear_flow: CoordinateStrainFlow,
    /// Every family of the catalogue, the default first.
    pub(crate) families: Vec<FamilyStrain>,
}

impl ElementStrain {
    /// Derives the strain equations of an element for every family.
    pub(crate) fn derive(spec: ElementSpec) -> Result<Self, GenerateError> {
        let families = measures_of(spec.fields);
        let first = families[0];
        let linear = spec.strain_in_coordinates(first, ModelOrder::Linear)?;
        let linear_flow = spec.strain_flow_in_coordinates(first, ModelOrder::Linear)?;
        let mut out = Vec::new();
        for measures in families {
            let other = spec.strain_flow_in_coordinates(measures, ModelOrder::Linear)?;
            if spec
                .strain_in_coordinates(measures, ModelOrder::Linear)?
                .energy
                != linear.energy
                || other.end_density != linear_flow.end_density
            {
                return Err(GenerateError::UnsharedLinear {
                    element: spec.element.name(),
                });
            }
            let mut orders = Vec::new();
            let mut couplings = Vec::new();
            for order in model_orders_of(spec.fields, measures) {
                if order == ModelOrder::Linear {
                    continue;
                }
                let equations = spec.strain_in_coordinates(measures, order)?;
                let flow = spec.strain_flow_in_coordinates(measures, order)?;
                // The emitted flow adds the linear gradient to the nonlinear one.
                for (k, g) in flow.gradient.iter().enumerate() {
                    let split = &linear_flow.gradient[k] + &equations.nonlinear_gradient[k];
                    assert_eq!(*g, split, "gradient of order {order:?} splits at degree 2");
                }
                if COUPLING_ORDERS.contains(&order) {
                    let parts = spec.coupling_parts(&equations, &flow);
                    // The parts sum to the whole, term by term.
                    let mut sum = Poly::zero();
                    for part in &parts {
                        sum += &part.energy;
                        assert!(
                            part.mask == 0
                                || part.energy.filter(|t| t.total_degree() <= 2).is_zero(),
                            "a coupled term is nonlinear"
                        );
                    }
                    assert_eq!(
                        sum, equations.energy,
                        "the coupling parts sum to the energy"
                    );
                    couplings.push((order, parts));
                }
                orders.push((equations, flow));
            }
            out.push(FamilyStrain {
                measures,
                strain_measures: spec.strain_measures(measures)?,
                orders,
                couplings,
            });
        }
        Ok(ElementStrain {
            spec,
            coordinates: spec.strain_coordinates(),
            stiffness: spec.strain(first, ModelOrder::Linear)?.stiffness,
            linear,
            linear_flow,
            families: out,
        })
    }

    /// Whether `other` (the x-z element) has these (the x-y) strain
    /// equations with EI_y for EI_z: the condition for sharing kernels.
    pub(crate) fn same_as(&self, other: &ElementStrain) -> bool {
        let same = |a: &Poly, b: &Poly| *a == b.subs(EIY, &Poly::var(EIZ));
        let all =
            |a: &[Poly], b: &[Poly]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| same(x, y));
        let equations = |a: &CoordinateStrainEquations, b: &CoordinateStrainEquations| {
            same(&a.energy, &b.energy)
                && all(&a.nonlinear_gradient, &b.nonlinear_gradient)
                && all(&a.nonlinear_hessian, &b.nonlinear_hessian)
        };
        let flows = |a: &CoordinateStrainFlow, b: &CoordinateStrainFlow| {
            all(&a.gradient, &b.gradient) && all(&a.end_density, &b.end_density)
        };
        let (c, d) = (&self.coordinates, &other.coordinates);
        c.count == d.count
            && all(&c.jacobian, &d.jacobian)
            && all(&c.transport, &d.transport)
            && all(&self.stiffness, &other.stiffness)
            && equations(&self.linear, &other.linear)
            && flows(&self.linear_flow, &other.linear_flow)
            && self.families.len() == other.families.len()
            && self.families.iter().zip(&other.families).all(|(a, b)| {
                a.measures == b.measures
                    && a.orders.len() == b.orders.len()
                    && a.orders.iter().zip(&b.orders).all(|((ea, fa), (eb, fb))| {
                        ea.order == eb.order && equations(ea, eb) && flows(fa, fb)
                    })
                    && a.couplings.len() == b.couplings.len()
                    && a.couplings
                        .iter()
                        .zip(&b.couplings)
                        .all(|((oa, pa), (ob, pb))| {
                            oa == ob
                                && pa.len() == pb.len()
                                && pa.iter().zip(pb).all(|(x, y)| {
                                    x.mask == y.mask
                                        && same(&x.energy, &y.energy)
                                        && all(&x.nonlinear_gradient, &y.nonlinear_gradient)
                                        && all(&x.nonlinear_hessian, &y.nonlinear_hessian)
                                        && all(&x.end_density, &y.end_density)
                                })
                        })
            })
    }
}

/// Reads the element inputs, except the bending stiffness EI_z, which the
/// shared strain kernels take as their argument `ei` (EI_z for x-y, EI_y
/// for x-z: the planes' strain equations are the same with EI_y → EI_z).
pub(crate) fn shared_strain_source(v: Var) -> TokenStream {
    assert!(v != EIY, "shared strain kernels are written in EI_z");
    if v == EIZ {
        quote!(ei)
    } else {
        parameter_source(v)
    }
}

/// How a strain module is shared, ending a sentence of its doc.
fn sharing(s: &ElementSpec) -> &'static str {
    if s.fields.is_spatial() {
        ": the spatial variants' own, reading EI_y and EI_z from the section."
    } else {
        ", shared by the x-y and x-z variants: `ei` is the bending stiffness of the plane (EI_z for x-y, EI_y for x-z)."
    }
}

/// Module name of the strain kernels of an element: per interpolation,
/// shared by both planes (`strain_cubic_axial`), or the spatial element's
/// own (`strain_xyz_cubic_axial`).
pub(crate) fn strain_module_name(s: &ElementSpec) -> String {
    if s.fields.is_spatial() {
        format!("strain_{}_{}", s.fields.name(), snake(s.element.name()))
    } else {
        format!("strain_{}", snake(s.element.name()))
    }
}

/// Module name of a family's strain kernels of an element (at a rotation
/// order other than the family's default, e.g. `…_small_strain_p2`).
pub(crate) fn family_module_name(s: &ElementSpec, m: Measures) -> String {
    let tag = rotation_order_tag(m);
    let tag = if tag.is_empty() {
        tag
    } else {
        format!("_{tag}")
    };
    format!(
        "{}_{}{tag}",
        strain_module_name(s),
        snake(m.kinematics.name())
    )
}

/// How an element's strain kernels take the bending stiffness: the planar
/// ones share kernels written in EI_z and take the plane's as `ei`; the
/// spatial ones read both from the section.
pub(crate) struct Plane {
    /// The extra parameter of the strain kernels (`, ei: f64`), or nothing.
    pub(crate) params: TokenStream,
    /// The argument passed along to them (`ei,`), or nothing.
    pub(crate) arg: TokenStream,
    /// How the kernels read each parameter.
    pub(crate) source: fn(Var) -> TokenStream,
}

impl Plane {
    /// The plane convention of an element's strain kernels.
    pub(crate) fn of(s: &ElementSpec) -> Self {
        if s.fields.is_spatial() {
            Plane {
                params: TokenStream::new(),
                arg: TokenStream::new(),
                source: parameter_source,
            }
        } else {
            Plane {
                params: quote!(, ei: f64),
                arg: quote!(ei,),
                source: shared_strain_source,
            }
        }
    }
}

/// The name of a variant's strain function `part` (`strain_energy`,
/// `strain_energy_flow`, `strain_nonlinear`, `strain_nonlinear_residual`):
/// `strain_energy_o2` for the linear model both families share,
/// `strain_energy_small_strain_o6` and the like above it.
pub(crate) fn variant_strain_fn(part: &str, measures: Measures, order: ModelOrder) -> String {
    let tag = rotation_order_tag(measures);
    let tag = if tag.is_empty() {
        tag
    } else {
        format!("_{tag}")
    };
    match order {
        ModelOrder::Linear => format!("{part}_o2"),
        _ => format!(
            "{part}_{}{tag}_o{}",
            snake(measures.kinematics.name()),
            order.number()
        ),
    }
}

/// The names of the strain kernels with coupling groups switched off, in
/// the unknowns: `(strain_energy, strain_energy_flow, strain_nonlinear,
/// strain_nonlinear_residual)`, each `…_coupled`.
pub(crate) fn coupled_fns(measures: Measures, order: ModelOrder) -> [proc_macro2::Ident; 4] {
    [
        "strain_energy",
        "strain_energy_flow",
        "strain_nonlinear",
        "strain_nonlinear_residual",
    ]
    .map(|part| {
        ident(&format!(
            "{}_coupled",
            variant_strain_fn(part, measures, order)
        ))
    })
}

/// The coordinate kernels of one model order (`energy_oN`, `gradient_oN`,
/// `hessian_oN`, `end_density_oN`).
fn order_kernels(
    equations: &CoordinateStrainEquations,
    flow: &CoordinateStrainFlow,
    count: usize,
    what: &str,
    plane: &Plane,
) -> Vec<TokenStream> {
    let params = &plane.params;
    let input = || quote!(e: &ElementInputs #params);
    let n = equations.order.number();
    let kernel = |name: String, doc: String, outputs: Vec<Output>| {
        coordinate_kernel(
            CoordinateKernel {
                name: &name,
                doc: &doc,
                outputs,
                count,
            },
            input(),
            &plane.source,
        )
    };
    let mut items = vec![kernel(
        format!("energy_o{n}"),
        format!(
            "Strain energy V(a) of the element in its strain coordinates a, {what}, model order {n}."
        ),
        vec![Output {
            name: "value",
            entries: vec![equations.energy.clone()],
            symmetric: None,
        }],
    )];
    if equations.order == ModelOrder::Linear {
        items.push(kernel(
            "gradient_o2".into(),
            "Adds ∂V/∂a of the linear model (the same for both measure families); the linear part of every model order's gradient.".into(),
            vec![Output {
                name: "g",
                entries: flow.gradient.clone(),
                symmetric: None,
            }],
        ));
    } else {
        items.push(kernel(
            format!("gradient_o{n}"),
            format!("Adds ∂V/∂a beyond its linear part, {what}, model order {n}."),
            vec![Output {
                name: "g",
                entries: equations.nonlinear_gradient.clone(),
                symmetric: None,
            }],
        ));
        items.push(kernel(
            format!("hessian_o{n}"),
            format!("Adds ∂²V/∂a² beyond its constant part (row-major, symmetric), {what}, model order {n}."),
            vec![symmetric_output("h", &equations.nonlinear_hessian, count)],
        ));
    }
    items.push(kernel(
        format!("end_density_o{n}"),
        format!("Adds the strain energy density at the element's ends, `out[0]` at ξ = 0 and `out[1]` at ξ = 1, {what}, model order {n}."),
        vec![Output {
            name: "out",
            entries: flow.end_density.to_vec(),
            symmetric: None,
        }],
    ));
    items
}

/// The name of a coupling part's kernel: `gradient_o4_c5` (mask 5).
pub(crate) fn coupling_kernel_name(part: &str, order: ModelOrder, mask: u8) -> String {
    format!("{part}_o{}_c{mask}", order.number())
}

/// What a coupling mask couples, for the docs.
fn coupling_words(mask: u8) -> String {
    use crate::element::{AXIAL_BENDING, BENDING_BENDING, BENDING_TORSION};
    let words: Vec<&str> = [
        (AXIAL_BENDING, "axial-bending"),
        (BENDING_BENDING, "bending-bending"),
        (BENDING_TORSION, "bending-torsion"),
    ]
    .into_iter()
    .filter(|(bit, _)| mask & bit != 0)
    .map(|(_, w)| w)
    .collect();
    if words.is_empty() {
        "uncoupled (each field alone)".to_owned()
    } else {
        words.join(" and ")
    }
}

/// The coordinate kernels of one coupling part (`energy_oN_cM`,
/// `gradient_oN_cM`, `hessian_oN_cM`, `end_density_oN_cM`).
fn coupling_kernels(
    order: ModelOrder,
    part: &CouplingPart,
    count: usize,
    what: &str,
    plane: &Plane,
) -> Vec<TokenStream> {
    let params = &plane.params;
    let input = || quote!(e: &ElementInputs #params);
    let n = order.number();
    let terms = coupling_words(part.mask);
    let kernel = |kind: &str, doc: String, outputs: Vec<Output>| {
        coordinate_kernel(
            CoordinateKernel {
                name: &coupling_kernel_name(kind, order, part.mask),
                doc: &doc,
                outputs,
                count,
            },
            input(),
            &plane.source,
        )
    };
    let output = |name: &'static str, entries: Vec<Poly>| Output {
        name,
        entries,
        symmetric: None,
    };
    vec![
        kernel(
            "energy",
            format!("Strain energy of the {terms} terms, {what}, model order {n}."),
            vec![output("value", vec![part.energy.clone()])],
        ),
        kernel(
            "gradient",
            format!(
                "Adds ∂V/∂a of the {terms} terms beyond its linear part, {what}, model order {n}."
            ),
            vec![output("g", part.nonlinear_gradient.clone())],
        ),
        kernel(
            "hessian",
            format!(
                "Adds ∂²V/∂a² of the {terms} terms beyond its constant part, {what}, model order {n}."
            ),
            vec![symmetric_output("h", &part.nonlinear_hessian, count)],
        ),
        kernel(
            "end_density",
            format!(
                "Adds the end densities of the {terms} terms (`out[0]` at ξ = 0, `out[1]` at ξ = 1), {what}, model order {n}."
            ),
            vec![output("out", part.end_density.to_vec())],
        ),
    ]
}

fn format_module(
    doc: &str,
    uses: TokenStream,
    items: Vec<TokenStream>,
) -> Result<String, GenerateError> {
    let doc = format!(" {doc}");
    let tokens = quote! {
        #![doc = #doc]
        #![allow(clippy::too_many_lines, clippy::unreadable_literal, clippy::excessive_precision, unused_variables)]
        #uses
        #(#items)*
    };
    format_file(NOTICE, tokens).map_err(|e| GenerateError::Syntax(e.to_string()))
}

/// A family's coordinate kernels of one interpolation.
pub(crate) fn family_module(
    s: &ElementStrain,
    family: &FamilyStrain,
) -> Result<String, GenerateError> {
    let name = family.measures.kinematics.name();
    let what = format!("{name} measures");
    let mut items = Vec::new();
    for (equations, flow) in &family.orders {
        items.extend(order_kernels(
            equations,
            flow,
            s.coordinates.count,
            &what,
            &Plane::of(&s.spec),
        ));
        if !s.spec.fields.is_spatial() {
            let prepared = super::prepared::prepared_kernels(
                &s.coordinates,
                s.spec.ndof(),
                equations,
                &what,
                &Plane::of(&s.spec).source,
            );
            let lanes = super::lanes::lane_kernels(&prepared, equations.order.number(), &what);
            items.extend(prepared);
            items.extend(lanes);
        }
    }
    for (order, parts) in &family.couplings {
        for part in parts {
            items.extend(coupling_kernels(
                *order,
                part,
                s.coordinates.count,
                &what,
                &Plane::of(&s.spec),
            ));
        }
    }
    let doc = format!(
        "Strain kernels of the {} element with the {name} measures (kinematic order p = {}), in its strain coordinates a (see `crate::{}`){}",
        s.spec.element.name(),
        family.measures.kinematic_order,
        strain_module_name(&s.spec),
        sharing(&s.spec),
    );
    format_module(
        &doc,
        quote!(
            use flexbeam_kernel::ElementInputs;
        ),
        items,
    )
}

/// The shared strain kernels of one interpolation.
pub(crate) fn strain_module(s: &ElementStrain) -> Result<String, GenerateError> {
    let n = s.spec.ndof();
    let na = s.coordinates.count;
    let plane = Plane::of(&s.spec);
    let (params, arg) = (&plane.params, &plane.arg);
    let input = || quote!(e: &ElementInputs #params);
    let matrix_kernel = |name: &str, doc: &str, out: &'static str, entries: &PolyMatrix| {
        kernel_with(
            Kernel {
                name,
                doc,
                reads_state: false,
                outputs: vec![Output {
                    name: out,
                    entries: entries.clone(),
                    symmetric: None,
                }],
                n,
            },
            quote!(e: &ElementInputs),
            &parameter_source,
        )
    };
    let mut items = vec![
        kernel_with(
            Kernel {
                name: "stiffness",
                doc: "Adds the linear strain stiffness K (the quadratic strain energy's Hessian).",
                reads_state: false,
                outputs: vec![symmetric_output("k", &s.stiffness, n)],
                n,
            },
            input(),
            &plane.source,
        ),
        matrix_kernel(
            "strain_jacobian",
            &format!(
                "Adds J = ∂a/∂q (row-major {na} × {n}): the strain coordinates a = J q are the coefficients of the fields' first axial derivatives as polynomials in ξ, u' then the lateral field's."
            ),
            "j",
            &s.coordinates.jacobian,
        ),
        matrix_kernel(
            "transport_jacobian",
            &format!(
                "Adds T = ∂b/∂q (row-major {na} × {n}): the transport coordinates b = T q are the coefficients in ξ of the first axial derivatives of the fields' transport rates δf = Df/Dt − N q̇."
            ),
            "t",
            &s.coordinates.transport,
        ),
    ];
    // The interpolation's shape functions: the unknowns' order within a
    // node is the same in both planes (u, then the lateral field).
    items.push(super::element::shape_function_kernel(&s.spec));
    items.extend(order_kernels(
        &s.linear,
        &s.linear_flow,
        na,
        "both measure families",
        &plane,
    ));
    let (na_lit, jn) = (
        Literal::usize_unsuffixed(na),
        Literal::usize_unsuffixed(na * n),
    );
    items.extend(chain_rule(&s.coordinates, n));
    items.push(quote! {
        /// J and the strain coordinates a = J q at q.
        fn coordinates(e: &ElementInputs, q: &[f64]) -> ([f64; #jn], [f64; #na_lit]) {
            let mut j = [0.0; #jn];
            strain_jacobian(e, &mut j);
            let a = strain_coordinates_of(&j, q);
            (j, a)
        }
        /// Adds the strain parts of the energy flow from the whole gradient
        /// g = ∂V/∂a and the end densities: `out[0]` += bᵀ g (b = T q),
        /// `out[1]` += (V − ẋ_a) e(0) − (V − ẋ_a − l̇) e(1).
        fn add_energy_flow(e: &ElementInputs, q: &[f64], g: &[f64; #na_lit], ends: &[f64; 2], out: &mut [f64]) {
            assert_eq!(out.len(), 2, "out must hold 2 entries");
            let mut t = [0.0; #jn];
            transport_jacobian(e, &mut t);
            let b = transport_coordinates_of(&t, q);
            out[0] += b.iter().zip(g).map(|(b, g)| b * g).sum::<f64>();
            let ahead = e.flow.v - e.flow.x_a_dot;
            out[1] += ahead * ends[0] - (ahead - e.flow.l_dot) * ends[1];
        }
        /// Strain energy V(q) of the element, model order 2 (both measure families).
        pub fn strain_energy_o2(e: &ElementInputs #params, q: &[f64]) -> f64 {
            let (_, a) = coordinates(e, q);
            energy_o2(e, #arg &a)
        }
        /// Adds the strain parts of the element's energy flow, model order 2 (both measure families): `out[0]` = the virtual strain work along the transport velocity (the drive power's strain part); `out[1]` = `[e (V − ẋ)]` at ξ = 0 minus at ξ = 1, the strain energy carried in through the element's ends.
        pub fn strain_energy_flow_o2(e: &ElementInputs #params, q: &[f64], out: &mut [f64]) {
            let (_, a) = coordinates(e, q);
            let mut g = [0.0; #na_lit];
            gradient_o2(e, #arg &a, &mut g);
            let mut ends = [0.0; 2];
            end_density_o2(e, #arg &a, &mut ends);
            add_energy_flow(e, q, &g, &ends, out);
        }
    });
    for family in &s.families {
        let kinematics = family.measures.kinematics;
        let m = ident(&family_module_name(&s.spec, family.measures));
        let name = kinematics.name();
        for (equations, _) in &family.orders {
            let order = equations.order;
            let k = order.number();
            let f = |part: &str| ident(&variant_strain_fn(part, family.measures, order));
            let (energy_fn, flow_fn, nl_fn, res_fn) = (
                f("strain_energy"),
                f("strain_energy_flow"),
                f("strain_nonlinear"),
                f("strain_nonlinear_residual"),
            );
            let (energy, gradient, hessian, ends) = (
                ident(&format!("energy_o{k}")),
                ident(&format!("gradient_o{k}")),
                ident(&format!("hessian_o{k}")),
                ident(&format!("end_density_o{k}")),
            );
            let nn = Literal::usize_unsuffixed(na * na);
            let d1 =
                format!(" Strain energy V(q) of the element, {name} measures, model order {k}.");
            let d2 = format!(
                " Adds the strain parts of the element's energy flow, {name} measures, model order {k} (see `strain_energy_flow_o2`)."
            );
            let d3 = format!(
                " Adds the strain residual beyond linear, r_nl(q) = Jᵀ g_nl(a), and its tangent Jᵀ H_nl(a) J, {name} measures, model order {k}."
            );
            let d4 = format!(
                " Adds the strain residual beyond linear, r_nl(q) = Jᵀ g_nl(a), without its tangent, {name} measures, model order {k}."
            );
            items.push(quote! {
                #[doc = #d1]
                pub fn #energy_fn(e: &ElementInputs #params, q: &[f64]) -> f64 {
                    let (_, a) = coordinates(e, q);
                    crate::#m::#energy(e, #arg &a)
                }
                #[doc = #d2]
                pub fn #flow_fn(e: &ElementInputs #params, q: &[f64], out: &mut [f64]) {
                    let (_, a) = coordinates(e, q);
                    let mut g = [0.0; #na_lit];
                    gradient_o2(e, #arg &a, &mut g);
                    crate::#m::#gradient(e, #arg &a, &mut g);
                    let mut ends = [0.0; 2];
                    crate::#m::#ends(e, #arg &a, &mut ends);
                    add_energy_flow(e, q, &g, &ends, out);
                }
                #[doc = #d3]
                pub fn #nl_fn(e: &ElementInputs #params, q: &[f64], r: &mut [f64], k: &mut [f64]) {
                    let (j, a) = coordinates(e, q);
                    let (mut g, mut h) = ([0.0; #na_lit], [0.0; #nn]);
                    crate::#m::#gradient(e, #arg &a, &mut g);
                    crate::#m::#hessian(e, #arg &a, &mut h);
                    add_force_on_unknowns(&j, &g, r);
                    add_stiffness_on_unknowns(&j, &h, k);
                }
                #[doc = #d4]
                pub fn #res_fn(e: &ElementInputs #params, q: &[f64], r: &mut [f64]) {
                    let (j, a) = coordinates(e, q);
                    let mut g = [0.0; #na_lit];
                    crate::#m::#gradient(e, #arg &a, &mut g);
                    add_force_on_unknowns(&j, &g, r);
                }
            });
        }
    }
    for family in &s.families {
        for (order, parts) in &family.couplings {
            items.push(coupled_wrappers(s, family, *order, parts, &plane));
        }
    }
    let doc = format!(
        "Strain kernels and shape functions of the {} element{}, shared by both measure families{} The strain energy is written in the element's {na} strain coordinates a = J q; the linear model (model order 2) is the same for both families; each family's orders above it are in `crate::{}` and `crate::{}`.",
        s.spec.element.name(),
        if s.spec.fields.is_spatial() {
            " of the spatial beam"
        } else {
            ""
        },
        sharing(&s.spec),
        family_module_name(&s.spec, Measures::of(Kinematics::ALL[0])),
        family_module_name(&s.spec, Measures::of(Kinematics::ALL[1])),
    );
    format_module(
        &doc,
        quote!(
            use flexbeam_kernel::ElementInputs;
        ),
        items,
    )
}

/// The strain kernels in the unknowns of one family and model order with
/// some coupling groups switched off: `<kernel>_coupled(…, enabled, …)`
/// sums the coupling parts whose groups are all in `enabled` (bits
/// `element::AXIAL_BENDING`, …); a switched-off part is not evaluated.
fn coupled_wrappers(
    s: &ElementStrain,
    family: &FamilyStrain,
    order: ModelOrder,
    parts: &[CouplingPart],
    plane: &Plane,
) -> TokenStream {
    let (params, arg) = (&plane.params, &plane.arg);
    let na = s.coordinates.count;
    let (na_lit, nn) = (
        Literal::usize_unsuffixed(na),
        Literal::usize_unsuffixed(na * na),
    );
    let m = ident(&family_module_name(&s.spec, family.measures));
    let [energy_fn, flow_fn, nl_fn, res_fn] = coupled_fns(family.measures, order);
    // `if kept { calls }` per part: the uncoupled part always.
    let guarded = |calls: &dyn Fn(&CouplingPart) -> TokenStream| -> Vec<TokenStream> {
        parts
            .iter()
            .map(|part| {
                let body = calls(part);
                if part.mask == 0 {
                    body
                } else {
                    let mask = Literal::u8_unsuffixed(part.mask);
                    quote!(if #mask & !enabled == 0 { #body })
                }
            })
            .collect()
    };
    let kernel =
        |kind: &str, part: &CouplingPart| ident(&coupling_kernel_name(kind, order, part.mask));
    let energy = guarded(&|p| {
        let k = kernel("energy", p);
        quote!(v += crate::#m::#k(e, #arg &a);)
    });
    let flow = guarded(&|p| {
        let (g, d) = (kernel("gradient", p), kernel("end_density", p));
        quote!(crate::#m::#g(e, #arg &a, &mut g); crate::#m::#d(e, #arg &a, &mut ends);)
    });
    let tangent = guarded(&|p| {
        let (g, h) = (kernel("gradient", p), kernel("hessian", p));
        quote!(crate::#m::#g(e, #arg &a, &mut g); crate::#m::#h(e, #arg &a, &mut h);)
    });
    let residual = guarded(&|p| {
        let g = kernel("gradient", p);
        quote!(crate::#m::#g(e, #arg &a, &mut g);)
    });
    let (name, k) = (family.measures.kinematics.name(), order.number());
    let what = format!(
        "{name} measures, model order {k}, the coupling groups not in `enabled` switched off"
    );
    let (d1, d2, d3, d4) = (
        format!(" Strain energy V(q), {what}."),
        format!(" Adds the strain parts of the energy flow, {what}."),
        format!(" Adds the strain residual beyond linear and its tangent, {what}."),
        format!(" Adds the strain residual beyond linear, {what}."),
    );
    quote! {
        #[doc = #d1]
        pub fn #energy_fn(e: &ElementInputs #params, q: &[f64], enabled: u8) -> f64 {
            let (_, a) = coordinates(e, q);
            let mut v = 0.0;
            #(#energy)*
            v
        }
        #[doc = #d2]
        pub fn #flow_fn(e: &ElementInputs #params, q: &[f64], enabled: u8, out: &mut [f64]) {
            let (_, a) = coordinates(e, q);
            let mut g = [0.0; #na_lit];
            gradient_o2(e, #arg &a, &mut g);
            let mut ends = [0.0; 2];
            #(#flow)*
            add_energy_flow(e, q, &g, &ends, out);
        }
        #[doc = #d3]
        pub fn #nl_fn(e: &ElementInputs #params, q: &[f64], enabled: u8, r: &mut [f64], k: &mut [f64]) {
            let (j, a) = coordinates(e, q);
            let (mut g, mut h) = ([0.0; #na_lit], [0.0; #nn]);
            #(#tangent)*
            add_force_on_unknowns(&j, &g, r);
            add_stiffness_on_unknowns(&j, &h, k);
        }
        #[doc = #d4]
        pub fn #res_fn(e: &ElementInputs #params, q: &[f64], enabled: u8, r: &mut [f64]) {
            let (j, a) = coordinates(e, q);
            let mut g = [0.0; #na_lit];
            #(#residual)*
            add_force_on_unknowns(&j, &g, r);
        }
    }
}

/// Where a row-major matrix of polynomials with `n` columns is not zero.
fn nonzero(m: &PolyMatrix, n: usize) -> Vec<(usize, usize)> {
    (0..m.len())
        .filter(|&k| !m[k].is_zero())
        .map(|k| (k / n, k % n))
        .collect()
}

/// `fn name(m, x) -> [f64; rows]`: `M x` over the structural nonzeros of
/// `M` (row-major `rows × n`, its values read from the array `m`).
fn matrix_times(name: &str, doc: &str, m: &PolyMatrix, rows: usize, n: usize) -> TokenStream {
    let id = ident(name);
    let doc = format!(" {doc}");
    let pattern = nonzero(m, n);
    let lit = Literal::usize_unsuffixed;
    let entries = (0..rows).map(|r| {
        let terms: Vec<TokenStream> = pattern
            .iter()
            .filter(|&&(row, _)| row == r)
            .map(|&(row, col)| {
                let (k, c) = (lit(row * n + col), lit(col));
                quote!(m[#k] * x[#c])
            })
            .collect();
        if terms.is_empty() {
            quote!(0.0)
        } else {
            quote!(#(#terms)+*)
        }
    });
    let (mn, nn, rn) = (lit(rows * n), lit(n), lit(rows));
    let msg = format!("x must hold {n} entries");
    quote! {
        #[doc = #doc]
        fn #id(m: &[f64; #mn], x: &[f64]) -> [f64; #rn] {
            assert_eq!(x.len(), #nn, #msg);
            [#(#entries),*]
        }
    }
}

/// The chain rule through the strain coordinates `a = J q`, written over
/// the structural nonzeros of J (each coordinate belongs to one field, so
/// about half of J is zero): `a = J q`, `b = T q`, `r += Jᵀ g` and
/// `k += Jᵀ H J`, computed as `Jᵀ (H J)` on the upper triangle.
fn chain_rule(c: &StrainCoordinates, n: usize) -> Vec<TokenStream> {
    let na = c.count;
    let pattern = nonzero(&c.jacobian, n);
    let column = |m: usize| pattern.iter().filter(move |p| p.1 == m).map(|p| p.0);
    let lit = Literal::usize_unsuffixed;
    let mut force = Vec::new();
    for i in 0..n {
        let terms: Vec<TokenStream> = column(i)
            .map(|a| {
                let (k, al) = (lit(a * n + i), lit(a));
                quote!(j[#k] * g[#al])
            })
            .collect();
        if !terms.is_empty() {
            let il = lit(i);
            force.push(quote!(r[#il] += #(#terms)+*;));
        }
    }
    let mut hj = Vec::new();
    for a in 0..na {
        for m in 0..n {
            let terms: Vec<TokenStream> = column(m)
                .map(|b| {
                    let (h, k) = (lit(a * na + b), lit(b * n + m));
                    quote!(h[#h] * j[#k])
                })
                .collect();
            if !terms.is_empty() {
                let id = ident(&format!("hj_{a}_{m}"));
                hj.push(quote!(let #id = #(#terms)+*;));
            }
        }
    }
    let mut stiffness = Vec::new();
    for i in 0..n {
        for m in i..n {
            if column(m).next().is_none() {
                continue;
            }
            let terms: Vec<TokenStream> = column(i)
                .map(|a| {
                    let (k, id) = (lit(a * n + i), ident(&format!("hj_{a}_{m}")));
                    quote!(j[#k] * #id)
                })
                .collect();
            if terms.is_empty() {
                continue;
            }
            let (upper, lower) = (lit(i * n + m), lit(m * n + i));
            if i == m {
                stiffness.push(quote!(k[#upper] += #(#terms)+*;));
            } else {
                let id = ident(&format!("k_{i}_{m}"));
                stiffness.push(quote! {
                    let #id = #(#terms)+*;
                    k[#upper] += #id;
                    k[#lower] += #id;
                });
            }
        }
    }
    let (jn, nal, hn) = (lit(na * n), lit(na), lit(na * na));
    let (rn, kn) = (lit(n), lit(n * n));
    let (rmsg, kmsg) = (
        format!("r must hold {n} entries"),
        format!("k must hold {} entries", n * n),
    );
    vec![
        matrix_times(
            "strain_coordinates_of",
            "The strain coordinates a = J q (J from `strain_jacobian`).",
            &c.jacobian,
            na,
            n,
        ),
        matrix_times(
            "transport_coordinates_of",
            "The transport coordinates b = T q (T from `transport_jacobian`).",
            &c.transport,
            na,
            n,
        ),
        quote! {
            /// `r += Jᵀ g`: a generalized force on the strain coordinates as
            /// a force on the unknowns.
            fn add_force_on_unknowns(j: &[f64; #jn], g: &[f64; #nal], r: &mut [f64]) {
                assert_eq!(r.len(), #rn, #rmsg);
                #(#force)*
            }
            /// `k += Jᵀ H J` for a symmetric H (row-major): a stiffness on the
            /// strain coordinates as a stiffness on the unknowns.
            fn add_stiffness_on_unknowns(j: &[f64; #jn], h: &[f64; #hn], k: &mut [f64]) {
                assert_eq!(k.len(), #kn, #kmsg);
                #(#hj)*
                #(#stiffness)*
            }
        },
    ]
}

/// The element module's strain kernels: the shared ones with its plane's
/// EI, one set per variant.
pub(crate) fn strain_wrappers(s: &ElementSpec) -> Vec<TokenStream> {
    let m = ident(&strain_module_name(s));
    let ei = match s.fields.lateral()[..] {
        [lateral] => {
            let ei = parameter_source(lateral.bending_stiffness().expect("a lateral field bends"));
            quote!(#ei,)
        }
        _ => TokenStream::new(),
    };
    let mut items = vec![quote! {
        #[doc = " Adds the linear strain stiffness K (the quadratic strain energy's Hessian)."]
        pub fn stiffness(e: &ElementInputs, k: &mut [f64]) { crate::#m::stiffness(e, #ei k) }
        #[doc = " Strain energy V(q) of the element, model order 2 (both measure families)."]
        pub fn strain_energy_o2(e: &ElementInputs, q: &[f64]) -> f64 { crate::#m::strain_energy_o2(e, #ei q) }
        #[doc = " Adds the strain parts of the element's energy flow, model order 2 (both measure families)."]
        pub fn strain_energy_flow_o2(e: &ElementInputs, q: &[f64], out: &mut [f64]) { crate::#m::strain_energy_flow_o2(e, #ei q, out) }
    }];
    for measures in measures_of(s.fields) {
        let kinematics = measures.kinematics;
        let name = kinematics.name();
        for order in model_orders_of(s.fields, measures) {
            if order == ModelOrder::Linear {
                continue;
            }
            let k = order.number();
            let f = |part: &str| ident(&variant_strain_fn(part, measures, order));
            let (energy, flow, nl, res) = (
                f("strain_energy"),
                f("strain_energy_flow"),
                f("strain_nonlinear"),
                f("strain_nonlinear_residual"),
            );
            let d1 =
                format!(" Strain energy V(q) of the element, {name} measures, model order {k}.");
            let d2 = format!(
                " Adds the strain parts of the element's energy flow, {name} measures, model order {k}."
            );
            let d3 = format!(
                " Adds the strain residual beyond linear and its tangent, {name} measures, model order {k}."
            );
            let d4 = format!(
                " Adds the strain residual beyond linear, without its tangent, {name} measures, model order {k}."
            );
            items.push(quote! {
                #[doc = #d1]
                pub fn #energy(e: &ElementInputs, q: &[f64]) -> f64 { crate::#m::#energy(e, #ei q) }
                #[doc = #d2]
                pub fn #flow(e: &ElementInputs, q: &[f64], out: &mut [f64]) { crate::#m::#flow(e, #ei q, out) }
                #[doc = #d3]
                pub fn #nl(e: &ElementInputs, q: &[f64], r: &mut [f64], k: &mut [f64]) { crate::#m::#nl(e, #ei q, r, k) }
                #[doc = #d4]
                pub fn #res(e: &ElementInputs, q: &[f64], r: &mut [f64]) { crate::#m::#res(e, #ei q, r) }
            });
            if COUPLING_ORDERS.contains(&order) {
                let [energy, flow, nl, res] = coupled_fns(measures, order);
                let doc = format!(
                    " Strain kernels with coupling groups switched off, {name} measures, model order {k}: see the strain module's `*_coupled`."
                );
                items.push(quote! {
                    #[doc = #doc]
                    pub fn #energy(e: &ElementInputs, q: &[f64], enabled: u8) -> f64 { crate::#m::#energy(e, #ei q, enabled) }
                    #[doc = #doc]
                    pub fn #flow(e: &ElementInputs, q: &[f64], enabled: u8, out: &mut [f64]) { crate::#m::#flow(e, #ei q, enabled, out) }
                    #[doc = #doc]
                    pub fn #nl(e: &ElementInputs, q: &[f64], enabled: u8, r: &mut [f64], k: &mut [f64]) { crate::#m::#nl(e, #ei q, enabled, r, k) }
                    #[doc = #doc]
                    pub fn #res(e: &ElementInputs, q: &[f64], enabled: u8, r: &mut [f64]) { crate::#m::#res(e, #ei q, enabled, r) }
                });
            }
        }
    }
    items
}
