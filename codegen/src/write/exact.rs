//! The spatial beam exact in rotation (docs/spatial.md, "Measures exact in
//! rotation"): the small-strain measures with the section frame taken
//! whole instead of as a series in the rotation out of the plane, whose
//! strain-energy density is not a polynomial. The generator writes the
//! density and its exact gradient and Hessian in the eight field quantities
//! at one point ([`crate::pointwise`]), and the strain models that sum them
//! over a Gauss rule (`flexbeam_kernel::quadrature`); everything else of the
//! variants (mass, reference motion, flow, payload) is the element's own,
//! exact integrals as for every variant.
//!
//! The measures, with `r' = (1 + u', v', w')`, `r'' = (u'', v'', w'')`,
//! `n = r' × r''`, `ρ = |r'|`, Green's strain `E = u' + ½(u'² + v'² + w'²)`
//! and `d = n_x/(ρ + 1 + u')`:
//!
//! ```text
//! N   = (−ρ d,  n_y − v' d,  n_z − w' d)        (= ρ² κ^R, the exact curvature of R(t))
//! N⁰  = (−½ n_x,  −w'',  v'')                     (its leading part)
//! κ^R = N − 2E N⁰
//! κ_x = φ' + κ^R_x,  κ_y = cos φ κ^R_y + sin φ κ^R_z,  κ_z = −sin φ κ^R_y + cos φ κ^R_z
//! e   = ½EA E² + ½GJ κ_x² + ½EI_y κ_y² + ½EI_z κ_z²
//! ```
//!
//! `1/ρ² = 1/(1 + 2E)` is expanded to first order in E as the planar
//! measures do (FORMULATION.md section 2a): exact when the beam does not
//! stretch, at any rotation, and in the x-y and x-z planes the planar
//! small-strain measures exactly.

use super::kernel::ident;
use super::{GenerateError, NOTICE};
use crate::emit::format_file;
use crate::pointwise::{Graph, Id};
use proc_macro2::TokenStream;
use quote::quote;

/// Module name of the exact-rotation kernels.
pub const MODULE: &str = "xyz_exact_rotation";

/// The interpolations with exact-rotation variants: (element kind path,
/// element module, element type, strain model type, variant type).
pub const VARIANTS: [(&str, &str, &str, &str, &str); 2] = [
    (
        "Plain",
        "xyz_plain",
        "XyzPlain",
        "PlainExactRotation",
        "XyzPlainSmallStrainExactO6",
    ),
    (
        "CubicAxial",
        "xyz_cubic_axial",
        "XyzCubicAxial",
        "CubicAxialExactRotation",
        "XyzCubicAxialSmallStrainExactO6",
    ),
];

/// The density graph: its value and the inputs `m[0..8]` (then the section
/// constants, never differentiated).
pub struct Density {
    /// The graph.
    pub graph: Graph,
    /// `e(m)`.
    pub value: Id,
    /// The measures `[E, κ_x, κ_y, κ_z]`.
    pub measures: [Id; 4],
    /// `κ^R`, functions of the first six quantities only.
    pub frame: [Id; 3],
    /// `(sin φ, cos φ)`.
    pub twist: (Id, Id),
    /// `[EA, GJ, EI_y, EI_z]`.
    pub section: [Id; 4],
}

/// Builds the density of the module documentation.
pub fn density() -> Density {
    let mut g = Graph::new();
    let m: Vec<Id> = (0..8usize).map(|k| g.input(quote!(m[#k]))).collect();
    let ea = g.input(quote!(s.ea));
    let gj = g.input(quote!(s.gj));
    let eiy = g.input(quote!(s.eiy));
    let eiz = g.input(quote!(s.eiz));
    let [du, ddu, dv, ddv, dw, ddw, phi, dphi] = [m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7]];
    let (one, half, two) = (g.constant(1.0), g.constant(0.5), g.constant(2.0));
    let a = g.add(one, du);
    let (du2, dv2, dw2) = (g.mul(du, du), g.mul(dv, dv), g.mul(dw, dw));
    let lateral = g.add(dv2, dw2);
    let sum = g.add(du2, lateral);
    let half_sum = g.mul(half, sum);
    let strain = g.add(du, half_sum);
    let a2 = g.mul(a, a);
    let sq = g.add(a2, lateral);
    let rho = g.sqrt(sq);
    let cross = |g: &mut Graph, p: Id, q: Id, r: Id, s: Id| {
        let (x, y) = (g.mul(p, q), g.mul(r, s));
        g.sub(x, y)
    };
    let nx = cross(&mut g, dv, ddw, dw, ddv);
    let ny = cross(&mut g, dw, ddu, a, ddw);
    let nz = cross(&mut g, a, ddv, dv, ddu);
    let denominator = g.add(rho, a);
    let d = g.div(nx, denominator);
    let rho_d = g.mul(rho, d);
    let n_x = g.neg(rho_d);
    let dv_d = g.mul(dv, d);
    let n_y = g.sub(ny, dv_d);
    let dw_d = g.mul(dw, d);
    let n_z = g.sub(nz, dw_d);
    let two_e = g.mul(two, strain);
    // κ^R = N − 2E N⁰, N⁰ = (−½n_x, −w'', v''): the x part adds E n_x.
    let e_nx = g.mul(strain, nx);
    let kr_x = g.add(n_x, e_nx);
    let e_ddw = g.mul(two_e, ddw);
    let kr_y = g.add(n_y, e_ddw);
    let e_ddv = g.mul(two_e, ddv);
    let kr_z = g.sub(n_z, e_ddv);
    let (sn, cs) = (g.sin(phi), g.cos(phi));
    let kx = g.add(dphi, kr_x);
    let (cy, sz) = (g.mul(cs, kr_y), g.mul(sn, kr_z));
    let ky = g.add(cy, sz);
    let (cz, sy) = (g.mul(cs, kr_z), g.mul(sn, kr_y));
    let kz = g.sub(cz, sy);
    let square = |g: &mut Graph, k: Id, x: Id| {
        let xx = g.mul(x, x);
        g.mul(k, xx)
    };
    let terms = [
        square(&mut g, ea, strain),
        square(&mut g, gj, kx),
        square(&mut g, eiy, ky),
        square(&mut g, eiz, kz),
    ];
    let total = g.sum(&terms);
    let value = g.mul(half, total);
    Density {
        graph: g,
        value,
        measures: [strain, kx, ky, kz],
        frame: [kr_x, kr_y, kr_z],
        twist: (sn, cs),
        section: [ea, gj, eiy, eiz],
    }
}

/// The packed index of (i, j), i ≤ j, of an 8 × 8 upper triangle.
fn packed(i: usize, j: usize) -> usize {
    i * 8 - i * (i + 1) / 2 + j
}

/// The gradient and packed Hessian of the density, by the chain rule
/// through the measures: with `e = ½ Σ k_i μ_i²` (μ = E, κ_x, κ_y, κ_z),
/// `∂e/∂m = Σ k_i μ_i ∇μ_i` and `∂²e/∂m² = Σ k_i (∇μ_i ∇μ_iᵀ + μ_i ∇²μ_i)`.
/// The graph differentiates only E and κ^R (functions of the six
/// quantities before φ); the twist enters by the rotation of (κ^R_y,
/// κ^R_z): `∂κ_y/∂φ = κ_z`, `∂κ_z/∂φ = −κ_y`, and κ_x by `∂κ_x/∂φ' = 1`.
/// Differentiating e itself would expand every product of the squares
/// again (measured: 1,080 operations for the Hessian against this one's).
fn derivatives(d: &mut Density) -> (Vec<Id>, Vec<Id>) {
    let gr = &mut d.graph;
    let [strain, kx, ky, kz] = d.measures;
    let [kr_x, kr_y, kr_z] = d.frame;
    let (sn, cs) = d.twist;
    let zero = gr.constant(0.0);
    let one = gr.constant(1.0);
    // First and second derivatives of a function of the first six
    // quantities, as 8-vectors and 8 × 8 (zero in φ, φ').
    let grad_of = |gr: &mut Graph, f: Id| -> Vec<Id> {
        (0..8u16)
            .map(|k| if k < 6 { gr.derivative(f, k) } else { zero })
            .collect()
    };
    let hess_of = |gr: &mut Graph, grad: &[Id]| -> Vec<Vec<Id>> {
        (0..8)
            .map(|i| {
                (0..8u16)
                    .map(|j| {
                        if i < 6 && j < 6 {
                            gr.derivative(grad[i], j)
                        } else {
                            zero
                        }
                    })
                    .collect()
            })
            .collect()
    };
    let (de, dx, da, db) = (
        grad_of(gr, strain),
        grad_of(gr, kr_x),
        grad_of(gr, kr_y),
        grad_of(gr, kr_z),
    );
    let (he, hx, ha, hb) = (
        hess_of(gr, &de),
        hess_of(gr, &dx),
        hess_of(gr, &da),
        hess_of(gr, &db),
    );
    // κ_x = φ' + κ^R_x.
    let mut dkx = dx.clone();
    dkx[7] = one;
    // κ_y = c a + s b, κ_z = −s a + c b.
    let turn = |gr: &mut Graph, p: Id, q: Id, sign: f64| {
        // sign +1: c p + s q; −1: −s p + c q.
        if sign > 0.0 {
            let (x, y) = (gr.mul(cs, p), gr.mul(sn, q));
            gr.add(x, y)
        } else {
            let (x, y) = (gr.mul(cs, q), gr.mul(sn, p));
            gr.sub(x, y)
        }
    };
    let mut dky: Vec<Id> = (0..8).map(|k| turn(gr, da[k], db[k], 1.0)).collect();
    let mut dkz: Vec<Id> = (0..8).map(|k| turn(gr, da[k], db[k], -1.0)).collect();
    dky[6] = kz;
    dkz[6] = gr.neg(ky);
    let mut hky: Vec<Vec<Id>> = (0..8)
        .map(|i| (0..8).map(|j| turn(gr, ha[i][j], hb[i][j], 1.0)).collect())
        .collect();
    let mut hkz: Vec<Vec<Id>> = (0..8)
        .map(|i| (0..8).map(|j| turn(gr, ha[i][j], hb[i][j], -1.0)).collect())
        .collect();
    for k in 0..6 {
        // ∂²κ_y/∂m_k∂φ = ∂κ_z/∂m_k, ∂²κ_z/∂m_k∂φ = −∂κ_y/∂m_k.
        let (y, z) = (dkz[k], gr.neg(dky[k]));
        hky[k][6] = y;
        hky[6][k] = y;
        hkz[k][6] = z;
        hkz[6][k] = z;
    }
    hky[6][6] = gr.neg(ky);
    hkz[6][6] = gr.neg(kz);
    let [ea, gj, eiy, eiz] = d.section;
    let parts = [
        (ea, strain, de, he),
        (gj, kx, dkx, hx),
        (eiy, ky, dky, hky),
        (eiz, kz, dkz, hkz),
    ];
    // k μ, shared by the gradient and the Hessian's curvature part.
    let scaled: Vec<Id> = parts.iter().map(|(k, mu, _, _)| gr.mul(*k, *mu)).collect();
    let g: Vec<Id> = (0..8)
        .map(|a| {
            let terms: Vec<Id> = parts
                .iter()
                .zip(&scaled)
                .map(|((_, _, dm, _), &kmu)| gr.mul(kmu, dm[a]))
                .collect();
            gr.sum(&terms)
        })
        .collect();
    // k ∇μ, for the outer products.
    let weighted: Vec<Vec<Id>> = parts
        .iter()
        .map(|(k, _, dm, _)| dm.iter().map(|&x| gr.mul(*k, x)).collect())
        .collect();
    let mut h = vec![zero; 36];
    for a in 0..8 {
        for b in a..8 {
            let mut terms = Vec::new();
            for (((_, _, dm, hm), &kmu), kd) in parts.iter().zip(&scaled).zip(&weighted) {
                let t = gr.mul(kd[a], dm[b]);
                terms.push(t);
                let curvature = gr.mul(kmu, hm[a][b]);
                terms.push(curvature);
            }
            h[packed(a, b)] = gr.sum(&terms);
        }
    }
    (g, h)
}

/// The operation counts of the three point kernels (value, gradient,
/// Hessian), by kind `[add/sub, mul, neg, recip, sqrt, sin/cos]`.
pub type Counts = [[usize; 6]; 3];

/// The module `generated/src/xyz_exact_rotation.rs` and its operation counts.
pub fn module() -> Result<(String, Counts), GenerateError> {
    let mut d = density();
    let (grad, hess) = derivatives(&mut d);
    let e = quote!(e);
    let value_out = [(quote!(let #e), d.value)];
    let (value_body, c0) = d.graph.statements(&value_out);
    let mut gradient_out: Vec<(TokenStream, Id)> = vec![(quote!(let #e), d.value)];
    gradient_out.extend(grad.iter().enumerate().map(|(k, &id)| (quote!(g[#k]), id)));
    let (gradient_body, c1) = d.graph.statements(&gradient_out);
    let mut hessian_out = gradient_out.clone();
    hessian_out.extend(hess.iter().enumerate().map(|(k, &id)| (quote!(h[#k]), id)));
    let (hessian_body, c2) = d.graph.statements(&hessian_out);
    let strains = VARIANTS.iter().map(|(kind, module, element, strain, variant)| {
        let name = if *kind == "Plain" { "plain" } else { "cubic-axial" };
        let (kind, module, element, strain, variant) =
            (ident(kind), ident(module), ident(element), ident(strain), ident(variant));
        let doc_strain = format!(
            " Strain model: the small-strain measures exact in rotation, the whole energy, summed over Gauss points ({} element).",
            name
        );
        let doc_variant = format!(
            " Variant: xyz fields, {} element, small-strain measures exact in rotation (no series), the whole energy (model order 6).",
            name
        );
        quote! {
            #[doc = #doc_strain]
            #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
            pub struct #strain;
            impl StrainModel for #strain {
                const KINEMATICS: Kinematics = Kinematics::SmallStrain;
                const ORDER: u8 = 6;
                const KINEMATIC_ORDER: u8 = EXACT_ROTATION;
                fn strain_nonlinear(e: &ElementInputs, q: &[f64], r: &mut [f64], k: &mut [f64]) {
                    quadrature::strain_nonlinear::<DEFAULT_POINTS>(ElementKind::#kind, &DENSITY, e, q, r, k)
                }
                fn strain_nonlinear_residual(e: &ElementInputs, q: &[f64], r: &mut [f64]) {
                    quadrature::strain_nonlinear_residual::<DEFAULT_POINTS>(ElementKind::#kind, &DENSITY, e, q, r)
                }
                fn strain_energy(e: &ElementInputs, q: &[f64]) -> f64 {
                    quadrature::strain_energy(ElementKind::#kind, RULE, &DENSITY, e, q)
                }
                fn strain_energy_flow(e: &ElementInputs, q: &[f64], out: &mut [f64]) {
                    quadrature::strain_energy_flow(ElementKind::#kind, RULE, &DENSITY, e, q, out)
                }
            }
            #[doc = #doc_variant]
            pub type #variant = crate::#module::#element<#strain>;
        }
    });
    let tokens = quote! {
        #![doc = " The spatial beam exact in rotation: the small-strain measures with the"]
        #![doc = " whole section frame (no series in the rotation), whose strain-energy"]
        #![doc = " density is written at one point with its exact gradient and Hessian in"]
        #![doc = " the field quantities `m = [u', u'', v', v'', w', w'', φ, φ']` and summed"]
        #![doc = " over a Gauss rule by `flexbeam_kernel::quadrature`. The measures are in"]
        #![doc = " `generated/equations/xyz_exact_rotation.snap`."]
        use flexbeam_kernel::quadrature::{self, PointDensity, DEFAULT_POINTS};
        use flexbeam_kernel::{ElementInputs, ElementKind, Kinematics, Section, StrainModel, EXACT_ROTATION};

        /// The Gauss rule the strain models sum.
        const RULE: quadrature::Rule = quadrature::RULES[DEFAULT_POINTS - 3];

        /// The density's point kernels.
        pub const DENSITY: PointDensity = PointDensity {
            value: density,
            gradient: density_gradient,
            hessian: density_hessian,
        };

        /// The strain-energy density `e(m)` at the field quantities m.
        #[allow(clippy::all)]
        pub fn density(s: &Section, m: &[f64; 8]) -> f64 {
            #value_body
            e
        }

        /// `e(m)`, writing `∂e/∂m` into `g`.
        #[allow(clippy::all)]
        pub fn density_gradient(s: &Section, m: &[f64; 8], g: &mut [f64; 8]) -> f64 {
            #gradient_body
            e
        }

        /// `e(m)`, writing `∂e/∂m` into `g` and the upper triangle of
        /// `∂²e/∂m²`, row by row, into `h` (`flexbeam_kernel::quadrature::packed`).
        #[allow(clippy::all)]
        pub fn density_hessian(s: &Section, m: &[f64; 8], g: &mut [f64; 8], h: &mut [f64; 36]) -> f64 {
            #hessian_body
            e
        }

        #(#strains)*
    };
    let text = format_file(NOTICE, tokens).map_err(|e| GenerateError::Syntax(e.to_string()))?;
    Ok((text, [c0, c1, c2]))
}

/// The readable equations of the module: the measures and the operation
/// counts of its point kernels.
pub fn equations(counts: &Counts) -> String {
    let mut out = String::from(
        "<!-- @generated by `cargo xtask regenerate` (flexbeam-codegen); do not edit. -->\n\
         # The spatial beam exact in rotation\n\n\
         Field quantities `m = [u', u'', v', v'', w', w'', φ, φ']`; `r' = (1 + u', v', w')`,\n\
         `r'' = (u'', v'', w'')`, `n = r' × r''`, `ρ = |r'|`.\n\n\
         ```text\n\
         E   = u' + ½(u'² + v'² + w'²)\n\
         d   = n_x / (ρ + 1 + u')\n\
         κ^R = (−ρ d + E n_x,  n_y − v' d + 2E w'',  n_z − w' d − 2E v'')\n\
         κ_x = φ' + κ^R_x\n\
         κ_y = cos φ κ^R_y + sin φ κ^R_z\n\
         κ_z = −sin φ κ^R_y + cos φ κ^R_z\n\
         e   = ½EA E² + ½GJ κ_x² + ½EI_y κ_y² + ½EI_z κ_z²\n\
         ```\n\n\
         Operations of the point kernels (add/sub, mul, neg, reciprocal, square root, sin/cos):\n\n\
         | kernel | add/sub | mul | neg | recip | sqrt | sin/cos |\n|---|---|---|---|---|---|---|\n",
    );
    for (name, c) in ["density", "density_gradient", "density_hessian"]
        .iter()
        .zip(counts)
    {
        out.push_str(&format!(
            "| `{name}` | {} | {} | {} | {} | {} | {} |\n",
            c[0], c[1], c[2], c[3], c[4], c[5]
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The measures, typed in again from the module documentation.
    fn measures_by_hand(m: &[f64; 8]) -> [f64; 4] {
        let [du, ddu, dv, ddv, dw, ddw, phi, dphi] = *m;
        let a = 1.0 + du;
        let e = du + 0.5 * (du * du + dv * dv + dw * dw);
        let rho = (a * a + dv * dv + dw * dw).sqrt();
        let n = [dv * ddw - dw * ddv, dw * ddu - a * ddw, a * ddv - dv * ddu];
        let d = n[0] / (rho + a);
        let big = [-rho * d, n[1] - dv * d, n[2] - dw * d];
        let lead = [-0.5 * n[0], -ddw, ddv];
        let kr: Vec<f64> = (0..3).map(|i| big[i] - 2.0 * e * lead[i]).collect();
        let (s, c) = phi.sin_cos();
        [
            e,
            dphi + kr[0],
            c * kr[1] + s * kr[2],
            -s * kr[1] + c * kr[2],
        ]
    }

    #[test]
    fn the_graph_is_the_measures_of_the_documentation() {
        let d = density();
        let m = [0.01, -0.2, 0.4, 0.7, -0.3, 0.5, 0.9, -0.6];
        let mut x = m.to_vec();
        x.extend([1.0, 2.0, 3.0, 4.0]);
        let by_hand = measures_by_hand(&m);
        for (id, want) in d.measures.iter().zip(by_hand) {
            assert!((d.graph.eval(*id, &x) - want).abs() < 1e-15);
        }
        let [e, kx, ky, kz] = by_hand;
        let want = 0.5 * (e * e + 2.0 * kx * kx + 3.0 * ky * ky + 4.0 * kz * kz);
        assert!((d.graph.eval(d.value, &x) - want).abs() < 1e-14);
    }

    #[test]
    fn the_chain_rule_derivatives_are_the_graphs_own() {
        let mut d = density();
        let (g, h) = derivatives(&mut d);
        let mut x = vec![0.02, -0.3, 0.5, 0.6, -0.4, 0.8, 1.1, -0.7];
        x.extend([1.5, 0.7, 1.3, 2.1]);
        for a in 0..8u16 {
            let direct = d.graph.derivative(d.value, a);
            let (want, got) = (d.graph.eval(direct, &x), d.graph.eval(g[a as usize], &x));
            assert!((want - got).abs() < 1e-13 * want.abs().max(1.0), "g[{a}]");
            for b in a..8u16 {
                let direct = d.graph.derivative(direct, b);
                let want = d.graph.eval(direct, &x);
                let got = d.graph.eval(h[packed(a as usize, b as usize)], &x);
                assert!(
                    (want - got).abs() < 1e-13 * want.abs().max(1.0),
                    "h[{a}][{b}]"
                );
            }
        }
    }

    #[test]
    fn without_stretch_the_curvature_is_that_of_the_section_frame() {
        // An inextensible tangent (E = 0) at 1.2 rad out of the x-y plane:
        // κ^R is the exact curvature `N/ρ²` with ρ = 1 (the frame's, as the
        // oracle of the tests crate rebuilds it by differences).
        let (th, ps) = (1.2_f64, 0.7_f64);
        let t = [th.cos() * ps.cos(), th.cos() * ps.sin(), th.sin()];
        let dt = [0.3, -0.1, 0.2];
        // Keep r'' normal to r' so that |r'| stays 1 along the curve.
        let dot: f64 = (0..3).map(|i| t[i] * dt[i]).sum();
        let b: Vec<f64> = (0..3).map(|i| dt[i] - dot * t[i]).collect();
        let m = [t[0] - 1.0, b[0], t[1], b[1], t[2], b[2], 0.0, 0.0];
        let [e, kx, ky, kz] = measures_by_hand(&m);
        assert!(e.abs() < 1e-15);
        let n = [
            t[1] * b[2] - t[2] * b[1],
            t[2] * b[0] - t[0] * b[2],
            t[0] * b[1] - t[1] * b[0],
        ];
        let c = n[0] / (1.0 + t[0]);
        let exact = [-c, n[1] - t[1] * c, n[2] - t[2] * c];
        for (got, want) in [kx, ky, kz].iter().zip(exact) {
            assert!((got - want).abs() < 1e-15);
        }
        // |κ| is the curvature of the axis when the frame does not twist
        // about it beyond the smallest rotation: |κ_y, κ_z| = |r''|.
        let bend = (ky * ky + kz * kz).sqrt();
        let norm = (b.iter().map(|x| x * x).sum::<f64>()).sqrt();
        assert!((bend - norm).abs() < 1e-14);
    }
}
