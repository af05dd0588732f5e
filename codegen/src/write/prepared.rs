//! The prepared strain kernels of a planar element: the strain residual
//! beyond linear and its tangent at a fixed element length, with every
//! coefficient that depends on the length and the section alone (the
//! entries of `J = ∂a/∂q` and the coefficients of the gradient and Hessian
//! in the strain coordinates) computed once by `prepare_oN` into a plain
//! array, so that a call evaluates only the state polynomials.
//!
//! The tangent kernel evaluates the Hessian split by degree and takes the
//! gradient from it (Euler's identity for homogeneous polynomials: the
//! part `V_d` of degree d has `∂²V_d/∂a² · a = (d − 1) ∂V_d/∂a`), so the
//! residual costs one matrix-vector product on top of the tangent; the
//! residual-only kernel evaluates the gradient directly. Both map to the
//! unknowns through the structural nonzeros of J (`r += Jᵀ g`,
//! `k += Jᵀ H J` on the upper triangle), or, when the element has them
//! and they cost fewer operations, through sparser coordinates `b = B q`
//! with `a = T b`: the slopes themselves and the mean derivatives
//! `(f₂ − f₁)/l`, so that B holds only ±1 and ±1/l (the equations are
//! transformed exactly, `H_b = Tᵀ H(T b) T`).

use super::kernel::{ident, length_checks};
use crate::element::{CoordinateStrainEquations, StrainCoordinates};
use crate::emit::{Output, f64_literal, kernel_body, kernel_body_with};
use crate::poly::{Monomial, Poly, Rational, rat};
use crate::symbols::{L, VarSet, coordinate, generic};
use num_traits::{One, Signed};
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// The prepared values of one model order, in the order first met.
struct Slots {
    polys: Vec<Poly>,
}

impl Slots {
    /// `(negative, c[k])` for a parameter polynomial, sharing a slot with
    /// an equal or opposite one.
    fn read(&mut self, p: &Poly) -> (bool, TokenStream) {
        let negated = -p.clone();
        let (k, negative) = match self
            .polys
            .iter()
            .position(|s| s == p)
            .map(|k| (k, false))
            .or_else(|| {
                self.polys
                    .iter()
                    .position(|s| *s == negated)
                    .map(|k| (k, true))
            }) {
            Some(found) => found,
            None => {
                self.polys.push(p.clone());
                (self.polys.len() - 1, false)
            }
        };
        let k = Literal::usize_unsuffixed(k);
        (negative, quote!(c[#k]))
    }
}

/// `x · (an entry of J)`: the entry a literal when constant, else prepared.
fn times(slots: &mut Slots, entry: &Poly, x: TokenStream) -> (bool, TokenStream) {
    if entry.terms().all(|(m, _)| m.is_one()) {
        let c: Rational = entry.constant_term();
        if c.abs().is_one() {
            return (c.is_negative(), x);
        }
        let lit = f64_literal(&c);
        return (c.is_negative(), quote!(#lit * #x));
    }
    let (negative, c) = slots.read(entry);
    (negative, quote!(#c * #x))
}

/// Sum of signed terms; `None` for none.
fn sum(terms: &[(bool, TokenStream)]) -> Option<TokenStream> {
    let mut out = TokenStream::new();
    for (k, (negative, t)) in terms.iter().enumerate() {
        out.extend(match (k, negative) {
            (0, false) => quote!(#t),
            (0, true) => quote!(-#t),
            (_, false) => quote!(+ #t),
            (_, true) => quote!(- #t),
        });
    }
    (!terms.is_empty()).then_some(out)
}

/// Sparser strain coordinates `b = B q` with `a = T b` (T constant): per
/// unknown whose column of J is constant (a slope) the unknown itself, per
/// pair of unknowns whose columns are opposite and carry a power of l (the
/// nodal values of a field) their difference times that power (the mean
/// derivative `(f₂ − f₁)/l`). `None` unless these are exactly as many as
/// the coordinates and `J = T B` holds exactly.
fn sparse_coordinates(jac: &[Poly], na: usize, n: usize) -> Option<(Vec<Poly>, Vec<Poly>)> {
    let column = |j: usize| -> Vec<Poly> { (0..na).map(|i| jac[i * n + j].clone()).collect() };
    let constant = |p: &Poly| p.terms().all(|(m, _)| m.is_one());
    let mut rows: Vec<(Vec<Poly>, Vec<Poly>)> = Vec::new(); // (row of B, column of T)
    let mut used = vec![false; n];
    for j in 0..n {
        let col = column(j);
        if used[j] || col.iter().all(Poly::is_zero) {
            continue;
        }
        if col.iter().all(constant) {
            let mut b = vec![Poly::zero(); n];
            b[j] = Poly::one();
            rows.push((b, col));
            used[j] = true;
            continue;
        }
        let partner = (j + 1..n)
            .find(|&k| !used[k] && column(k).iter().zip(&col).all(|(x, y)| *x == -y.clone()))?;
        let first = col.iter().find(|p| !p.is_zero())?;
        let (m, _) = first.terms().next()?;
        let e = m.exponent(L);
        let scale = Monomial::power(L, e);
        let t: Vec<Poly> = column(partner)
            .iter()
            .map(|p| p.mul_monomial(&Monomial::power(L, -e)))
            .collect();
        if !t.iter().all(constant) {
            return None;
        }
        let mut b = vec![Poly::zero(); n];
        b[partner] = Poly::term(rat(1, 1), scale.clone());
        b[j] = Poly::term(rat(-1, 1), scale);
        rows.push((b, t));
        used[j] = true;
        used[partner] = true;
    }
    if rows.len() != na {
        return None;
    }
    let b: Vec<Poly> = rows.iter().flat_map(|(b, _)| b.clone()).collect();
    let mut t = vec![Poly::zero(); na * na];
    for (r, (_, col)) in rows.iter().enumerate() {
        for i in 0..na {
            t[i * na + r] = col[i].clone();
        }
    }
    for i in 0..na {
        for j in 0..n {
            let mut sum = Poly::zero();
            for r in 0..na {
                sum += &(&t[i * na + r] * &b[r * n + j]);
            }
            if sum != jac[i * n + j] {
                return None;
            }
        }
    }
    Some((b, t))
}

/// The equations in the coordinates b of `a = T b`: `g_b = Tᵀ g(T b)` and
/// `H_b = Tᵀ H(T b) T`.
fn in_coordinates(
    equations: &CoordinateStrainEquations,
    t: &[Poly],
    na: usize,
) -> (Vec<Poly>, Vec<Poly>) {
    let substitute = |p: &Poly| -> Poly {
        let mut out = p.clone();
        for i in 0..na {
            let mut value = Poly::zero();
            for j in 0..na {
                value += &(&t[i * na + j] * &Poly::var(generic(j)));
            }
            out = out.subs(coordinate(i), &value);
        }
        for j in 0..na {
            out = out.subs(generic(j), &Poly::var(coordinate(j)));
        }
        out
    };
    let g: Vec<Poly> = equations
        .nonlinear_gradient
        .iter()
        .map(substitute)
        .collect();
    let h: Vec<Poly> = equations.nonlinear_hessian.iter().map(substitute).collect();
    let mut gb = vec![Poly::zero(); na];
    let mut hb = vec![Poly::zero(); na * na];
    for p in 0..na {
        for i in 0..na {
            gb[p] += &(&t[i * na + p] * &g[i]);
        }
        for r in 0..na {
            for i in 0..na {
                for k in 0..na {
                    if t[i * na + p].is_zero() || t[k * na + r].is_zero() {
                        continue;
                    }
                    hb[p * na + r] += &(&(&t[i * na + p] * &h[i * na + k]) * &t[k * na + r]);
                }
            }
        }
    }
    (gb, hb)
}

/// The prepared kernels of one model order of a planar element:
/// `COEFFICIENTS_ON`, `prepare_oN`, `nonlinear_prepared_oN` and
/// `nonlinear_residual_prepared_oN`. They work in the sparser coordinates
/// b (see `sparse_coordinates`) when the element has them and they cost
/// fewer operations there (the chain rule through B is little more than
/// copies, but the Hessian in b may hold more terms), else in a.
pub(crate) fn prepared_kernels(
    coordinates: &StrainCoordinates,
    n: usize,
    equations: &CoordinateStrainEquations,
    what: &str,
    source: &crate::emit::ParameterSource,
) -> Vec<TokenStream> {
    let na = coordinates.count;
    let in_a = kernels_in(
        &coordinates.jacobian,
        &equations.nonlinear_gradient,
        &equations.nonlinear_hessian,
        na,
        n,
        equations.order.number(),
        what,
        source,
    );
    let Some((b, t)) = sparse_coordinates(&coordinates.jacobian, na, n) else {
        return vec![in_a];
    };
    let (g, h) = in_coordinates(equations, &t, na);
    let in_b = kernels_in(&b, &g, &h, na, n, equations.order.number(), what, source);
    let tangent_cost = |tokens: &TokenStream| {
        let file = format!("{tokens}");
        super::flops::count_tokens(
            &file,
            &format!("nonlinear_prepared_o{}", equations.order.number()),
        )
    };
    if tangent_cost(&in_b) <= tangent_cost(&in_a) {
        vec![in_b]
    } else {
        vec![in_a]
    }
}

/// The prepared kernels with the chain rule through `jac` (J or B) and the
/// gradient and Hessian in its coordinates.
fn kernels_in(
    jac: &[Poly],
    gradient: &[Poly],
    hessian: &[Poly],
    na: usize,
    n: usize,
    order: u8,
    what: &str,
    source: &crate::emit::ParameterSource,
) -> TokenStream {
    let lit = Literal::usize_unsuffixed;
    let coords = VarSet::of(&(0..na).map(coordinate).collect::<Vec<_>>());
    let mut slots = Slots { polys: Vec::new() };
    let a_q = |i: usize| ident(&format!("a_q{i}"));
    // a = J q over the structural nonzeros of J.
    let mut coordinate_lets = Vec::new();
    for i in 0..na {
        let terms: Vec<(bool, TokenStream)> = (0..n)
            .filter(|&j| !jac[i * n + j].is_zero())
            .map(|j| {
                let qj = lit(j);
                times(&mut slots, &jac[i * n + j], quote!(q[#qj]))
            })
            .collect();
        let id = a_q(i);
        let value = sum(&terms).unwrap_or(quote!(0.0));
        coordinate_lets.push(quote!(let #id = #value;));
    }
    let state = |v: crate::symbols::Var| match v.role() {
        crate::symbols::Role::Coordinate { index } => {
            let id = a_q(index);
            quote!(#id)
        }
        other => panic!("a prepared kernel reads only the coordinates, not {v} ({other:?})"),
    };
    let no_parameter = |v: crate::symbols::Var| -> TokenStream {
        panic!("a prepared kernel reads {v} from its coefficients")
    };
    // The Hessian by degree k in a, scaled by 1/(k + 1): P_k a is the
    // gradient of the energy's part of degree k + 2.
    let top = hessian
        .iter()
        .filter_map(|h| h.max_degree_in(&coords))
        .max()
        .unwrap_or(0);
    let degrees: Vec<i32> = (1..=top).collect();
    let parts: Vec<Vec<Poly>> = degrees
        .iter()
        .map(|&k| {
            hessian
                .iter()
                .map(|h| {
                    h.homogeneous_part(&coords, k)
                        .scale(&rat(1, (k + 1) as i64))
                })
                .collect()
        })
        .collect();
    for i in 0..na {
        let mut g = Poly::zero();
        for part in &parts {
            for j in 0..na {
                g += &(&part[i * na + j] * &Poly::var(coordinate(j)));
            }
        }
        assert_eq!(
            g, gradient[i],
            "the gradient of order {order} is the degree-scaled Hessian times a"
        );
        for part in &parts {
            for j in 0..na {
                assert!(
                    part[i * na + j] == part[j * na + i],
                    "the Hessian is symmetric"
                );
            }
        }
    }
    const PART_NAMES: [&str; 6] = ["p1", "p2", "p3", "p4", "p5", "p6"];
    assert!(
        degrees.len() <= PART_NAMES.len(),
        "a Hessian of degree {top}"
    );
    let part_names: Vec<&'static str> = PART_NAMES[..degrees.len()].to_vec();
    let outputs: Vec<Output> = parts
        .iter()
        .zip(&part_names)
        .map(|(entries, name)| Output {
            name,
            entries: entries.clone(),
            symmetric: Some(na),
        })
        .collect();
    let hessian_body = kernel_body_with(
        &outputs,
        &no_parameter,
        &state,
        Some(&mut |p: &Poly| slots.read(p)),
        true,
    );
    let part_arrays: Vec<TokenStream> = part_names
        .iter()
        .map(|name| {
            let id = ident(name);
            let nn = lit(na * na);
            quote!(let mut #id = [0.0; #nn];)
        })
        .collect();
    // S = Σ P_k and H = Σ (k + 1) P_k = 2 S + Σ_{k ≥ 2} (k − 1) P_k on the
    // upper triangle; g = S a.
    let mut combine = Vec::new();
    let nonzero = |i: usize, j: usize| parts.iter().any(|p| !p[i * na + j].is_zero());
    let (h_id, s_id) = (
        |i: usize, j: usize| ident(&format!("h_{}_{}", i.min(j), i.max(j))),
        |i: usize, j: usize| ident(&format!("s_{}_{}", i.min(j), i.max(j))),
    );
    for i in 0..na {
        for j in i..na {
            if !nonzero(i, j) {
                continue;
            }
            let index = lit(i * na + j);
            let (h, s) = (h_id(i, j), s_id(i, j));
            let mut h_terms = vec![(false, quote!(2.0 * #s))];
            let mut s_terms = Vec::new();
            for ((part, name), &k) in parts.iter().zip(&part_names).zip(&degrees) {
                if part[i * na + j].is_zero() {
                    continue;
                }
                let id = ident(name);
                s_terms.push((false, quote!(#id[#index])));
                match k {
                    1 => {}
                    2 => h_terms.push((false, quote!(#id[#index]))),
                    _ => {
                        let weight = f64_literal(&rat((k - 1) as i64, 1));
                        h_terms.push((false, quote!(#weight * #id[#index])));
                    }
                }
            }
            let (hv, sv) = (sum(&h_terms).unwrap(), sum(&s_terms).unwrap());
            combine.push(quote!(let #s = #sv; let #h = #hv;));
        }
    }
    let g_id = |i: usize| ident(&format!("g_{i}"));
    let mut gradient_from_hessian = Vec::new();
    for i in 0..na {
        let terms: Vec<(bool, TokenStream)> = (0..na)
            .filter(|&j| nonzero(i.min(j), i.max(j)))
            .map(|j| {
                let (s, a) = (s_id(i, j), a_q(j));
                (false, quote!(#s * #a))
            })
            .collect();
        let id = g_id(i);
        let value = sum(&terms).unwrap_or(quote!(0.0));
        gradient_from_hessian.push(quote!(let #id = #value;));
    }
    // r += Jᵀ g.
    let mut force = Vec::new();
    for m in 0..n {
        let terms: Vec<(bool, TokenStream)> = (0..na)
            .filter(|&a| !jac[a * n + m].is_zero())
            .map(|a| {
                let g = g_id(a);
                times(&mut slots, &jac[a * n + m], quote!(#g))
            })
            .collect();
        if let Some(value) = sum(&terms) {
            let ml = lit(m);
            force.push(quote!(r[#ml] += #value;));
        }
    }
    // k += Jᵀ (H J) on the upper triangle.
    let mut hj = Vec::new();
    let hj_id = |a: usize, m: usize| ident(&format!("hj_{a}_{m}"));
    let mut hj_known = vec![false; na * n];
    for a in 0..na {
        for m in 0..n {
            let terms: Vec<(bool, TokenStream)> = (0..na)
                .filter(|&b| !jac[b * n + m].is_zero() && nonzero(a.min(b), a.max(b)))
                .map(|b| {
                    let h = h_id(a, b);
                    times(&mut slots, &jac[b * n + m], quote!(#h))
                })
                .collect();
            if let Some(value) = sum(&terms) {
                let id = hj_id(a, m);
                hj.push(quote!(let #id = #value;));
                hj_known[a * n + m] = true;
            }
        }
    }
    let mut stiffness = Vec::new();
    for i in 0..n {
        for m in i..n {
            let terms: Vec<(bool, TokenStream)> = (0..na)
                .filter(|&a| !jac[a * n + i].is_zero() && hj_known[a * n + m])
                .map(|a| {
                    let h = hj_id(a, m);
                    times(&mut slots, &jac[a * n + i], quote!(#h))
                })
                .collect();
            let Some(value) = sum(&terms) else { continue };
            let (upper, lower) = (lit(i * n + m), lit(m * n + i));
            if i == m {
                stiffness.push(quote!(k[#upper] += #value;));
            } else {
                let id = ident(&format!("k_{i}_{m}"));
                stiffness.push(quote!(let #id = #value; k[#upper] += #id; k[#lower] += #id;));
            }
        }
    }
    // The residual alone: the gradient directly.
    let gradient_body = kernel_body_with(
        &[Output {
            name: "g",
            entries: gradient.to_vec(),
            symmetric: None,
        }],
        &no_parameter,
        &state,
        Some(&mut |p: &Poly| slots.read(p)),
        true,
    );
    let mut residual_force = Vec::new();
    for m in 0..n {
        let terms: Vec<(bool, TokenStream)> = (0..na)
            .filter(|&a| !jac[a * n + m].is_zero())
            .map(|a| {
                let al = lit(a);
                times(&mut slots, &jac[a * n + m], quote!(g[#al]))
            })
            .collect();
        if let Some(value) = sum(&terms) {
            let ml = lit(m);
            residual_force.push(quote!(r[#ml] += #value;));
        }
    }
    // The prepared values, from the element inputs.
    let count = slots.polys.len();
    let prepare_body = kernel_body(
        &[Output {
            name: "c",
            entries: slots.polys.clone(),
            symmetric: None,
        }],
        source,
        &|v| panic!("prepare reads no state, not {v}"),
    );
    let (count_id, prepare, tangent, residual) = (
        ident(&format!("COEFFICIENTS_O{order}")),
        ident(&format!("prepare_o{order}")),
        ident(&format!("nonlinear_prepared_o{order}")),
        ident(&format!("nonlinear_residual_prepared_o{order}")),
    );
    let count_lit = lit(count);
    let nal = lit(na);
    let input_checks = length_checks(&[("c", count), ("q", n), ("r", n)]);
    let k_check = length_checks(&[("k", n * n)]);
    let prepare_checks = length_checks(&[("c", count)]);
    let docs = [
        format!(
            " Number of prepared coefficients of model order {order}, {what}: the entries of J = ∂a/∂q that depend on l and every coefficient of the gradient and Hessian in the strain coordinates, functions of l and the section alone."
        ),
        format!(
            " Overwrites `c` with the coefficients of the prepared kernels of model order {order}, {what}, at the element's length and section (`c` holds `{}`).",
            count_id
        ),
        format!(
            " Adds the strain residual beyond linear r_nl(q) = Jᵀ g_nl(a) and its tangent Jᵀ H_nl(a) J from coefficients prepared by `{prepare}` (the same values as the unprepared kernels, to round-off), {what}, model order {order}: the Hessian by degree, the gradient from it."
        ),
        format!(
            " Adds the strain residual beyond linear r_nl(q) = Jᵀ g_nl(a) from coefficients prepared by `{prepare}`, without its tangent, {what}, model order {order}."
        ),
    ];
    let [d0, d1, d2, d3] = docs;
    quote! {
        #[doc = #d0]
        pub const #count_id: usize = #count_lit;
        #[doc = #d1]
        pub fn #prepare(e: &ElementInputs, ei: f64, c: &mut [f64]) {
            #prepare_checks
            c.fill(0.0);
            #prepare_body
        }
        #[doc = #d2]
        pub fn #tangent(c: &[f64], q: &[f64], r: &mut [f64], k: &mut [f64]) {
            #input_checks
            #k_check
            #(#coordinate_lets)*
            #(#part_arrays)*
            #hessian_body
            #(#combine)*
            #(#gradient_from_hessian)*
            #(#force)*
            #(#hj)*
            #(#stiffness)*
        }
        #[doc = #d3]
        pub fn #residual(c: &[f64], q: &[f64], r: &mut [f64]) {
            #input_checks
            #(#coordinate_lets)*
            let mut g = [0.0; #nal];
            #gradient_body
            #(#residual_force)*
        }
    }
}
