//! The Rust printer: straight-line kernel functions from symbolic outputs.
//!
//! A kernel adds polynomials into output slices. Each polynomial is split
//! into its state part (monomials of q, or of the strain coordinates a in
//! the kernels written in them) and parameter part (length, section,
//! motion, flow); every distinct parameter monomial, variable power and state
//! monomial is computed once as a `let` and shared by all outputs of the
//! function; structural zeros are never emitted; long sums are cut into
//! chunks so the formatter's recursion stays shallow. Coefficients are the
//! correctly rounded f64 of the exact rationals, printed as the shortest
//! literal that reads back to the same f64. This module does no mechanics.

use crate::poly::{Monomial, Poly, Rational};
use crate::symbols::{Role, Var, VarSet};
use num_traits::{One, Signed, ToPrimitive};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;
use std::collections::BTreeMap;

/// Largest number of terms in one emitted sum before it is chunked.
const CHUNK: usize = 24;

/// An output slice of a kernel.
pub struct Output {
    /// Slice name (a parameter of the function).
    pub name: &'static str,
    /// Entries, row-major for matrices.
    pub entries: Vec<Poly>,
    /// `Some(n)` for a symmetric `n × n` matrix: only the upper triangle is
    /// computed, and each value is added to both places.
    pub symmetric: Option<usize>,
}

/// How a kernel reads its parameter variables.
pub type ParameterSource = dyn Fn(Var) -> TokenStream;

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

/// A Rust identifier for a variable name.
fn var_ident_text(v: Var) -> String {
    let n = v.name();
    let mut s: String = n
        .chars()
        .map(|c| match c {
            '\'' => 'p',
            c if c.is_ascii_alphanumeric() => c.to_ascii_lowercase(),
            _ => '_',
        })
        .collect();
    if s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    s
}

fn power_ident_text(v: Var, e: i32) -> String {
    let base = var_ident_text(v);
    match e {
        1 => base,
        e if e > 0 => format!("{base}_p{e}"),
        e => format!("{base}_m{}", -e),
    }
}

fn monomial_ident_text(m: &Monomial) -> String {
    m.pairs()
        .iter()
        .map(|&(v, e)| power_ident_text(v, e))
        .collect::<Vec<_>>()
        .join("_")
}

/// The shortest f64 literal of an exact rational's absolute value.
pub fn f64_literal(c: &Rational) -> Literal {
    let x = c.abs().to_f64().expect("coefficient fits in f64");
    assert!(x.is_finite(), "coefficient {c} is not finite in f64");
    Literal::f64_unsuffixed(x)
}

/// Sum of signed terms as tokens: `a + b - c`.
fn signed_sum(terms: &[(bool, TokenStream)]) -> TokenStream {
    let mut out = TokenStream::new();
    for (k, (negative, t)) in terms.iter().enumerate() {
        match (k, negative) {
            (0, false) => out.extend(t.clone()),
            (0, true) => out.extend(quote!(-#t)),
            (_, false) => out.extend(quote!(+ #t)),
            (_, true) => out.extend(quote!(- #t)),
        }
    }
    if terms.is_empty() {
        out.extend(quote!(0.0));
    }
    out
}

/// Collects the `let`s a function body needs, each once, in dependency order.
struct Lets {
    order: Vec<TokenStream>,
    known: BTreeMap<String, ()>,
}

impl Lets {
    fn new() -> Self {
        Lets {
            order: Vec::new(),
            known: BTreeMap::new(),
        }
    }
    fn bind(&mut self, name: &str, value: TokenStream) -> Ident {
        let id = ident(name);
        if self.known.insert(name.to_string(), ()).is_none() {
            self.order.push(quote!(let #id = #value;));
        }
        id
    }
}

/// Emits the body (the `let`s and the accumulations) of a kernel.
///
/// `state` maps a state variable to the expression that reads it.
pub fn kernel_body(
    outputs: &[Output],
    parameter: &ParameterSource,
    state: &dyn Fn(Var) -> TokenStream,
) -> TokenStream {
    kernel_body_with(outputs, parameter, state, None, false)
}

/// How a prepared kernel reads the coefficient of a state monomial that
/// depends on the parameters: a sign and the expression of the prepared
/// value (`c[k]`), registering the coefficient on first sight.
pub type CoefficientSource<'a> = &'a mut dyn FnMut(&Poly) -> (bool, TokenStream);

/// [`kernel_body`], with every parameter-dependent coefficient of a state
/// monomial read through `coefficient` (a prepared kernel) when given;
/// constant coefficients stay literals. With `fresh` the outputs are local
/// arrays the body writes once: it assigns their entries instead of adding.
pub fn kernel_body_with(
    outputs: &[Output],
    parameter: &ParameterSource,
    state: &dyn Fn(Var) -> TokenStream,
    mut coefficient: Option<CoefficientSource<'_>>,
    fresh: bool,
) -> TokenStream {
    let state_set = state_set_of(outputs);
    let mut lets = Lets::new();
    let mut params: Vec<TokenStream> = Vec::new();
    // Powers of one variable are built from the nearest lower power.
    let power = |lets: &mut Lets, v: Var, e: i32, is_state: bool| -> Ident {
        let read = if is_state { state(v) } else { parameter(v) };
        let base = lets.bind(&power_ident_text(v, 1), read);
        if e == 1 {
            return base;
        }
        if e < 0 {
            let inv = lets.bind(&power_ident_text(v, -1), quote!(1.0 / #base));
            let mut prev = inv.clone();
            for k in 2..=(-e) {
                let p = prev.clone();
                prev = lets.bind(&power_ident_text(v, -k), quote!(#p * #inv));
            }
            return prev;
        }
        let mut prev = base.clone();
        for k in 2..=e {
            let name = power_ident_text(v, k);
            let p = prev.clone();
            prev = lets.bind(&name, quote!(#p * #base));
        }
        prev
    };
    let mut monomial = |lets: &mut Lets, m: &Monomial, is_state: bool| -> Option<Ident> {
        if m.is_one() {
            return None;
        }
        let factors: Vec<Ident> = m
            .pairs()
            .iter()
            .map(|&(v, e)| power(lets, v, e, is_state))
            .collect();
        if factors.len() == 1 {
            return Some(factors[0].clone());
        }
        // Build left to right, sharing prefixes across monomials.
        let mut acc = factors[0].clone();
        let mut prefix = vec![m.pairs()[0]];
        for (k, f) in factors.iter().enumerate().skip(1) {
            prefix.push(m.pairs()[k]);
            let name = monomial_ident_text(&Monomial::from_pairs(&prefix));
            let a = acc.clone();
            acc = lets.bind(&name, quote!(#a * #f));
        }
        Some(acc)
    };
    let mut chunk_count = 0usize;
    for out in outputs {
        let slice = ident(out.name);
        for (index, poly) in out.entries.iter().enumerate() {
            if poly.is_zero() {
                continue;
            }
            if let Some(n) = out.symmetric
                && index / n > index % n
            {
                continue;
            }
            let mut terms: Vec<(bool, TokenStream)> = Vec::new();
            for (state_mono, param_poly) in poly.collect(&state_set) {
                let s = monomial(&mut lets, &state_mono, true);
                if let Some(prepared) = coefficient.as_mut()
                    && param_poly.terms().any(|(m, _)| !m.is_one())
                {
                    let (negative, c) = prepared(&param_poly);
                    terms.push((negative, s.map_or(c.clone(), |s| quote!(#c * #s))));
                    continue;
                }
                let mut coefficient = parameter_terms(&mut lets, &param_poly, &mut monomial);
                match s {
                    None => terms.append(&mut coefficient),
                    Some(s) if coefficient.len() == 1 => {
                        let (negative, c) = coefficient.pop().unwrap();
                        let is_one = param_poly
                            .terms()
                            .next()
                            .is_some_and(|(m, c)| m.is_one() && c.abs().is_one());
                        terms.push((negative, if is_one { quote!(#s) } else { quote!(#c * #s) }));
                    }
                    Some(s) => {
                        let sum = signed_sum(&coefficient);
                        terms.push((false, quote!((#sum) * #s)));
                    }
                }
            }
            let value = if terms.len() > CHUNK {
                let parts: Vec<(bool, TokenStream)> = terms
                    .chunks(CHUNK)
                    .map(|c| {
                        let sum = signed_sum(c);
                        chunk_count += 1;
                        let id = ident(&format!("sum_{chunk_count}"));
                        params.push(quote!(let #id = #sum;));
                        (false, quote!(#id))
                    })
                    .collect();
                signed_sum(&parts)
            } else {
                signed_sum(&terms)
            };
            match out.symmetric {
                Some(n) if index / n != index % n => {
                    let (i, j) = (index / n, index % n);
                    let (a, b) = (
                        Literal::usize_unsuffixed(i * n + j),
                        Literal::usize_unsuffixed(j * n + i),
                    );
                    chunk_count += 1;
                    let id = ident(&format!("entry_{chunk_count}"));
                    params.push(if fresh {
                        quote! {
                            let #id = #value;
                            #slice[#a] = #id;
                            #slice[#b] = #id;
                        }
                    } else {
                        quote! {
                            let #id = #value;
                            #slice[#a] += #id;
                            #slice[#b] += #id;
                        }
                    });
                }
                _ => {
                    let a = Literal::usize_unsuffixed(index);
                    params.push(if fresh {
                        quote!(#slice[#a] = #value;)
                    } else {
                        quote!(#slice[#a] += #value;)
                    });
                }
            }
        }
    }
    let lets = lets.order;
    quote! {
        #(#lets)*
        #(#params)*
    }
}

/// The terms `±c·(parameter monomial)` of one state monomial's coefficient.
fn parameter_terms(
    lets: &mut Lets,
    p: &Poly,
    monomial: &mut dyn FnMut(&mut Lets, &Monomial, bool) -> Option<Ident>,
) -> Vec<(bool, TokenStream)> {
    let mut terms: Vec<(bool, TokenStream)> = Vec::new();
    for (m, c) in p.terms() {
        let mono = monomial(lets, m, false);
        let t = match (c.abs().is_one(), mono) {
            (true, Some(id)) => quote!(#id),
            (true, None) => quote!(1.0),
            (false, Some(id)) => {
                let lit = f64_literal(c);
                quote!(#lit * #id)
            }
            (false, None) => {
                let lit = f64_literal(c);
                quote!(#lit)
            }
        };
        terms.push((c.is_negative(), t));
    }
    terms
}

fn state_set_of(outputs: &[Output]) -> VarSet {
    let mut s = VarSet::new();
    for o in outputs {
        for p in &o.entries {
            for (m, _) in p.terms() {
                for &(v, _) in m.pairs() {
                    if matches!(v.role(), Role::State { .. } | Role::Coordinate { .. }) {
                        s.insert(v);
                    }
                }
            }
        }
    }
    s
}

/// Formats a token stream as a Rust file with a leading notice.
pub fn format_file(notice: &str, tokens: TokenStream) -> Result<String, syn::Error> {
    let file: syn::File = syn::parse2(tokens)?;
    Ok(format!("{notice}\n{}", prettyplease::unparse(&file)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::poly::rat;
    use crate::symbols::{EA, L, q};

    #[test]
    fn shared_terms_are_bound_once_and_zeros_skipped() {
        let a = Poly::var(EA) * Poly::var_pow(L, -3) * Poly::var(q(0)) * Poly::var(q(1));
        let b = a.scale(&rat(-3, 2)) + Poly::var(q(1));
        let outputs = [Output {
            name: "r",
            entries: vec![a, Poly::zero(), b],
            symmetric: None,
        }];
        let body = kernel_body(
            &outputs,
            &|v| {
                let id = ident(&var_ident_text(v));
                quote!(e.#id)
            },
            &|v| {
                let i = Literal::usize_unsuffixed(match v.role() {
                    Role::State { index, .. } => index,
                    _ => unreachable!(),
                });
                quote!(q[#i])
            },
        );
        let text = format_file(
            "// test",
            quote! { fn k(e: &E, q: &[f64], r: &mut [f64]) { #body } },
        )
        .unwrap();
        assert_eq!(text.matches("let l_m3 =").count(), 1, "{text}");
        assert_eq!(text.matches("let q0_q1 =").count(), 1, "{text}");
        assert!(!text.contains("r[1]"), "{text}");
        assert!(
            text.contains("- 1.5 * l_m3_ea * q0_q1") || text.contains("-1.5 * l_m3_ea * q0_q1"),
            "{text}"
        );
    }
}
