//! The lane kernels of a planar element: the prepared strain kernels
//! (`nonlinear_prepared_oN`, `nonlinear_residual_prepared_oN`, see
//! [`super::prepared`]) over `L` elements at once, every coefficient,
//! unknown and output a `Lanes<L>` (one `f64` per element, structure of
//! arrays), so that the compiler packs the elements into SIMD registers.
//!
//! A lane kernel is its scalar kernel's tokens with the slices' element
//! type `Lanes<L>` and the zero literals that start its buffers and empty
//! sums `Lanes::ZERO`: the same operations in the same order, lane by lane,
//! so lane j equals the scalar kernel on element j bit for bit.

use proc_macro2::{Delimiter, Group, TokenStream, TokenTree};
use quote::quote;

/// The kinds of prepared kernel a lane kernel is made of.
const KERNELS: [(&str, &str); 2] = [
    (
        "nonlinear_prepared",
        "the strain residual beyond linear and its tangent",
    ),
    (
        "nonlinear_residual_prepared",
        "the strain residual beyond linear without its tangent",
    ),
];

/// The lane kernels `nonlinear_prepared_oN_lanes` and
/// `nonlinear_residual_prepared_oN_lanes` of the scalar prepared kernels in
/// `items` (the output of [`super::prepared::prepared_kernels`] for model
/// order `order`).
pub(crate) fn lane_kernels(items: &[TokenStream], order: u8, what: &str) -> Vec<TokenStream> {
    let mut out = Vec::new();
    for (kind, doing) in KERNELS {
        let name = format!("{kind}_o{order}");
        let (params, body) = items
            .iter()
            .find_map(|item| find_fn(item, &name))
            .unwrap_or_else(|| panic!("the prepared kernels hold `{name}`"));
        let lanes_name = super::kernel::ident(&format!("{name}_lanes"));
        let params = in_lanes(params, false);
        let body = in_lanes(body.stream(), true);
        let doc = format!(
            " `{name}` over L elements at once, {doing}, {what}, model order {order}: every slice holds one `Lanes<L>` per entry of the scalar kernel's (lane j is element j), and lane j of the outputs is `{name}` of lane j's inputs bit for bit."
        );
        out.push(quote! {
            #[doc = #doc]
            pub fn #lanes_name<const L: usize>(#params) { #body }
        });
    }
    out
}

/// The parameter list and body of the function `name` among the tokens.
fn find_fn(item: &TokenStream, name: &str) -> Option<(TokenStream, Group)> {
    let tokens: Vec<TokenTree> = item.clone().into_iter().collect();
    tokens.windows(4).find_map(|w| match w {
        [
            TokenTree::Ident(f),
            TokenTree::Ident(n),
            TokenTree::Group(params),
            TokenTree::Group(body),
        ] if f == "fn"
            && n == name
            && params.delimiter() == Delimiter::Parenthesis
            && body.delimiter() == Delimiter::Brace =>
        {
            Some((params.stream(), body.clone()))
        }
        _ => None,
    })
}

/// The tokens of a scalar prepared kernel in lanes: `f64` becomes
/// `Lanes<L>` and, in a body, a zero that starts a buffer (`[0.0; n]`) or
/// stands for an empty sum (`= 0.0;`) becomes `Lanes::ZERO`.
fn in_lanes(tokens: TokenStream, body: bool) -> TokenStream {
    let lanes = quote!(flexbeam_kernel::Lanes<L>);
    let zero = quote!(flexbeam_kernel::Lanes::<L>::ZERO);
    let tokens: Vec<TokenTree> = tokens.into_iter().collect();
    let is_zero =
        |t: Option<&TokenTree>| matches!(t, Some(TokenTree::Literal(l)) if l.to_string() == "0.0");
    let is_punct =
        |t: Option<&TokenTree>, c: char| matches!(t, Some(TokenTree::Punct(p)) if p.as_char() == c);
    let mut out = TokenStream::new();
    for (k, t) in tokens.iter().enumerate() {
        match t {
            TokenTree::Ident(i) if i == "f64" => out.extend(lanes.clone()),
            TokenTree::Group(g) => {
                let mut inner = in_lanes(g.stream(), body);
                // `[0.0; n]`: a buffer of zeros.
                let parts: Vec<TokenTree> = g.stream().into_iter().collect();
                if body
                    && g.delimiter() == Delimiter::Bracket
                    && is_zero(parts.first())
                    && is_punct(parts.get(1), ';')
                {
                    inner = zero.clone();
                    inner.extend(parts[1..].iter().cloned());
                }
                let mut group = Group::new(g.delimiter(), inner);
                group.set_span(g.span());
                out.extend([TokenTree::Group(group)]);
            }
            // `= 0.0;`: an empty sum.
            TokenTree::Literal(_)
                if body
                    && is_zero(Some(t))
                    && k > 0
                    && is_punct(tokens.get(k - 1), '=')
                    && is_punct(tokens.get(k + 1), ';') =>
            {
                out.extend(zero.clone())
            }
            other => out.extend([other.clone()]),
        }
    }
    out
}
