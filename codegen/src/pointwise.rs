//! Straight-line code for functions that are not polynomials: an expression
//! graph with square roots, reciprocals, sines and cosines, its exact
//! derivatives, and a printer that binds every shared subexpression once.
//!
//! The polynomial engine ([`crate::poly`]) integrates shape-function
//! products exactly; where the integrand is not a polynomial (the section
//! frame of the spatial beam exact in rotation, [`crate::write::exact`])
//! the generator instead writes the integrand and its first and second
//! derivatives at one point, and the runtime sums a Gauss rule. Nodes are
//! hash-consed (an expression built twice is one node), constants are
//! folded, and a derivative is memoized per node and variable, so the
//! gradient and the Hessian share the value's subexpressions.

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};
use std::collections::HashMap;

/// A node of a [`Graph`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(u32);

/// One operation. Constants are held by their bits so that nodes hash.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Node {
    Const(u64),
    Input(u16),
    Add(Id, Id),
    Sub(Id, Id),
    Mul(Id, Id),
    Neg(Id),
    Recip(Id),
    Sqrt(Id),
    Sin(Id),
    Cos(Id),
}

/// An expression graph over named inputs.
#[derive(Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    index: HashMap<Node, Id>,
    derivatives: HashMap<(Id, u16), Id>,
    inputs: Vec<TokenStream>,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    fn node(&mut self, n: Node) -> Id {
        if let Some(&id) = self.index.get(&n) {
            return id;
        }
        let id = Id(u32::try_from(self.nodes.len()).expect("fewer than 2^32 nodes"));
        self.nodes.push(n);
        self.index.insert(n, id);
        id
    }

    fn value(&self, id: Id) -> Option<f64> {
        match self.nodes[id.0 as usize] {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// An input, printed as `path` (e.g. `m[3]`, `s.ea`); its index is the
    /// variable [`Self::derivative`] differentiates by.
    pub fn input(&mut self, path: TokenStream) -> Id {
        let k = u16::try_from(self.inputs.len()).expect("fewer than 2^16 inputs");
        self.inputs.push(path);
        self.node(Node::Input(k))
    }

    /// A constant (negative zero is zero).
    pub fn constant(&mut self, x: f64) -> Id {
        assert!(x.is_finite(), "a finite constant");
        self.node(Node::Const((x + 0.0).to_bits()))
    }

    /// `a + b`.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        match (self.value(a), self.value(b)) {
            (Some(x), Some(y)) => self.constant(x + y),
            (Some(0.0), _) => b,
            (_, Some(0.0)) => a,
            _ => self.node(Node::Add(a.min(b), a.max(b))),
        }
    }

    /// `a − b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        match (self.value(a), self.value(b)) {
            (Some(x), Some(y)) => self.constant(x - y),
            (Some(0.0), _) => self.neg(b),
            (_, Some(0.0)) => a,
            _ if a == b => self.constant(0.0),
            _ => self.node(Node::Sub(a, b)),
        }
    }

    /// `a b`.
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        match (self.value(a), self.value(b)) {
            (Some(x), Some(y)) => self.constant(x * y),
            (Some(0.0), _) | (_, Some(0.0)) => self.constant(0.0),
            (Some(1.0), _) => b,
            (_, Some(1.0)) => a,
            (Some(-1.0), _) => self.neg(b),
            (_, Some(-1.0)) => self.neg(a),
            _ => self.node(Node::Mul(a.min(b), a.max(b))),
        }
    }

    /// `−a`.
    pub fn neg(&mut self, a: Id) -> Id {
        if let Some(x) = self.value(a) {
            return self.constant(-x);
        }
        match self.nodes[a.0 as usize] {
            Node::Neg(b) => b,
            Node::Sub(x, y) => self.sub(y, x),
            _ => self.node(Node::Neg(a)),
        }
    }

    /// `1/a`.
    pub fn recip(&mut self, a: Id) -> Id {
        match self.value(a) {
            Some(x) => self.constant(1.0 / x),
            None => self.node(Node::Recip(a)),
        }
    }

    /// `a/b`.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        let r = self.recip(b);
        self.mul(a, r)
    }

    /// `√a`.
    pub fn sqrt(&mut self, a: Id) -> Id {
        match self.value(a) {
            Some(x) => self.constant(x.sqrt()),
            None => self.node(Node::Sqrt(a)),
        }
    }

    /// `sin a`.
    pub fn sin(&mut self, a: Id) -> Id {
        match self.value(a) {
            Some(x) => self.constant(x.sin()),
            None => self.node(Node::Sin(a)),
        }
    }

    /// `cos a`.
    pub fn cos(&mut self, a: Id) -> Id {
        match self.value(a) {
            Some(x) => self.constant(x.cos()),
            None => self.node(Node::Cos(a)),
        }
    }

    /// `Σ terms`.
    pub fn sum(&mut self, terms: &[Id]) -> Id {
        let zero = self.constant(0.0);
        terms.iter().fold(zero, |acc, &t| self.add(acc, t))
    }

    /// The exact derivative of `f` by the input `var` (its index in input
    /// order).
    pub fn derivative(&mut self, f: Id, var: u16) -> Id {
        if let Some(&d) = self.derivatives.get(&(f, var)) {
            return d;
        }
        let d = match self.nodes[f.0 as usize] {
            Node::Const(_) => self.constant(0.0),
            Node::Input(k) => self.constant(if k == var { 1.0 } else { 0.0 }),
            Node::Add(a, b) => {
                let (da, db) = (self.derivative(a, var), self.derivative(b, var));
                self.add(da, db)
            }
            Node::Sub(a, b) => {
                let (da, db) = (self.derivative(a, var), self.derivative(b, var));
                self.sub(da, db)
            }
            Node::Mul(a, b) => {
                let (da, db) = (self.derivative(a, var), self.derivative(b, var));
                let (x, y) = (self.mul(da, b), self.mul(a, db));
                self.add(x, y)
            }
            Node::Neg(a) => {
                let da = self.derivative(a, var);
                self.neg(da)
            }
            Node::Recip(a) => {
                // (1/a)' = −a'/a² = −a' (1/a)².
                let da = self.derivative(a, var);
                let sq = self.mul(f, f);
                let t = self.mul(da, sq);
                self.neg(t)
            }
            Node::Sqrt(a) => {
                // (√a)' = a' / (2√a).
                let da = self.derivative(a, var);
                let half = self.constant(0.5);
                let r = self.recip(f);
                let t = self.mul(half, r);
                self.mul(da, t)
            }
            Node::Sin(a) => {
                let da = self.derivative(a, var);
                let c = self.cos(a);
                self.mul(da, c)
            }
            Node::Cos(a) => {
                let da = self.derivative(a, var);
                let s = self.sin(a);
                let t = self.mul(da, s);
                self.neg(t)
            }
        };
        self.derivatives.insert((f, var), d);
        d
    }

    /// Evaluates `f` at input values `x` (in input order): the graph's own
    /// arithmetic, for the generator's checks.
    pub fn eval(&self, f: Id, x: &[f64]) -> f64 {
        let mut v = vec![0.0; f.0 as usize + 1];
        for (i, n) in self.nodes[..=f.0 as usize].iter().enumerate() {
            let at = |id: Id| v[id.0 as usize];
            v[i] = match *n {
                Node::Const(bits) => f64::from_bits(bits),
                Node::Input(k) => x[k as usize],
                Node::Add(a, b) => at(a) + at(b),
                Node::Sub(a, b) => at(a) - at(b),
                Node::Mul(a, b) => at(a) * at(b),
                Node::Neg(a) => -at(a),
                Node::Recip(a) => 1.0 / at(a),
                Node::Sqrt(a) => at(a).sqrt(),
                Node::Sin(a) => at(a).sin(),
                Node::Cos(a) => at(a).cos(),
            };
        }
        v[f.0 as usize]
    }

    /// The statements that compute `outputs` (each `(place, id)`, e.g.
    /// `(quote!(g[3]), id)`): one `let` per operation node the outputs
    /// need, in dependency order, then the assignments. Returns the
    /// statements and the number of operations, by kind `[add/sub, mul,
    /// neg, recip, sqrt, sin/cos]`.
    pub fn statements(&self, outputs: &[(TokenStream, Id)]) -> (TokenStream, [usize; 6]) {
        let mut needed = vec![false; self.nodes.len()];
        for &(_, id) in outputs {
            needed[id.0 as usize] = true;
        }
        for i in (0..self.nodes.len()).rev() {
            if !needed[i] {
                continue;
            }
            for c in self.children(self.nodes[i]) {
                needed[c.0 as usize] = true;
            }
        }
        let mut counts = [0usize; 6];
        let mut body = TokenStream::new();
        for (i, n) in self.nodes.iter().enumerate() {
            if !needed[i] || matches!(n, Node::Const(_) | Node::Input(_)) {
                continue;
            }
            let t = format_ident!("t{}", i);
            let r = |id: Id| self.operand(id);
            let (expr, kind) = match *n {
                Node::Add(a, b) => {
                    let (a, b) = (r(a), r(b));
                    (quote!(#a + #b), 0)
                }
                Node::Sub(a, b) => {
                    let (a, b) = (r(a), r(b));
                    (quote!(#a - #b), 0)
                }
                Node::Mul(a, b) => {
                    let (a, b) = (r(a), r(b));
                    (quote!(#a * #b), 1)
                }
                Node::Neg(a) => {
                    let a = r(a);
                    (quote!(-#a), 2)
                }
                Node::Recip(a) => {
                    let a = r(a);
                    (quote!(1.0 / #a), 3)
                }
                Node::Sqrt(a) => {
                    let a = r(a);
                    (quote!(#a.sqrt()), 4)
                }
                Node::Sin(a) => {
                    let a = r(a);
                    (quote!(#a.sin()), 5)
                }
                Node::Cos(a) => {
                    let a = r(a);
                    (quote!(#a.cos()), 5)
                }
                Node::Const(_) | Node::Input(_) => unreachable!("skipped above"),
            };
            counts[kind] += 1;
            body.extend(quote!(let #t = #expr;));
        }
        for (place, id) in outputs {
            let v = self.operand(*id);
            body.extend(quote!(#place = #v;));
        }
        (body, counts)
    }

    fn children(&self, n: Node) -> Vec<Id> {
        match n {
            Node::Const(_) | Node::Input(_) => vec![],
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) => vec![a, b],
            Node::Neg(a) | Node::Recip(a) | Node::Sqrt(a) | Node::Sin(a) | Node::Cos(a) => vec![a],
        }
    }

    /// How an operand is written: a literal, an input's path, or the `let`
    /// of its node.
    fn operand(&self, id: Id) -> TokenStream {
        match self.nodes[id.0 as usize] {
            Node::Const(bits) => {
                let x = f64::from_bits(bits);
                let lit = Literal::f64_unsuffixed(x.abs());
                if x < 0.0 {
                    quote!((-#lit))
                } else {
                    quote!(#lit)
                }
            }
            Node::Input(k) => {
                let p = &self.inputs[k as usize];
                quote!(#p)
            }
            _ => {
                let t = format_ident!("t{}", id.0);
                quote!(#t)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_of_the_elementary_functions_are_exact() {
        let mut g = Graph::new();
        let x = g.input(quote!(x));
        let y = g.input(quote!(y));
        // f = sin(x) cos(y) / √(x² + y²) + x y
        let (s, c) = (g.sin(x), g.cos(y));
        let (xx, yy) = (g.mul(x, x), g.mul(y, y));
        let r2 = g.add(xx, yy);
        let r = g.sqrt(r2);
        let sc = g.mul(s, c);
        let q = g.div(sc, r);
        let xy = g.mul(x, y);
        let f = g.add(q, xy);
        let (a, b) = (0.7_f64, -0.4_f64);
        let rr = (a * a + b * b).sqrt();
        let fx = a.cos() * b.cos() / rr - a.sin() * b.cos() * a / rr.powi(3) + b;
        let fy = -a.sin() * b.sin() / rr - a.sin() * b.cos() * b / rr.powi(3) + a;
        let dfx = g.derivative(f, 0);
        let dfy = g.derivative(f, 1);
        assert!((g.eval(dfx, &[a, b]) - fx).abs() < 1e-15);
        assert!((g.eval(dfy, &[a, b]) - fy).abs() < 1e-15);
        // The mixed second derivative, against differences of the first.
        let dxy = g.derivative(dfx, 1);
        let h = 1e-5;
        let fd = (g.eval(dfx, &[a, b + h]) - g.eval(dfx, &[a, b - h])) / (2.0 * h);
        assert!((g.eval(dxy, &[a, b]) - fd).abs() < 1e-9);
        let dyx = g.derivative(dfy, 0);
        assert!((g.eval(dxy, &[a, b]) - g.eval(dyx, &[a, b])).abs() < 1e-14);
    }

    #[test]
    fn shared_subexpressions_are_one_node_and_constants_fold() {
        let mut g = Graph::new();
        let x = g.input(quote!(x));
        let two = g.constant(2.0);
        let a = g.mul(x, two);
        let b = g.mul(two, x);
        assert_eq!(a, b);
        let zero = g.sub(a, b);
        assert_eq!(g.value(zero), Some(0.0));
        let one = g.constant(1.0);
        assert_eq!(g.mul(x, one), x);
        let n = g.neg(x);
        assert_eq!(g.neg(n), x);
        let (body, counts) = g.statements(&[(quote!(out), a)]);
        assert_eq!(counts, [0, 1, 0, 0, 0, 0]);
        assert!(body.to_string().contains("out ="));
    }
}
