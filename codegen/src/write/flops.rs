//! The operation counts of the generated kernels (`generated/FLOPS.md`):
//! per function of every kernel module, the floating-point additions
//! (subtractions and `+=` included), multiplications and divisions as
//! written, and the total with the functions it calls in the crate.
//! Straight-line code executes each operation once, so the written count
//! is the executed count; negations are not counted (they fold into an
//! add, a subtract or a literal's sign). Counted from the emitted Rust
//! itself, so the table is of exactly what the compiler sees.

use super::GeneratedFile;
use std::collections::BTreeMap;
use syn::visit::Visit;

/// The operations of one function.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Flops {
    /// Additions and subtractions.
    pub adds: usize,
    /// Multiplications.
    pub muls: usize,
    /// Divisions.
    pub divs: usize,
}

impl Flops {
    /// All three.
    pub fn total(&self) -> usize {
        self.adds + self.muls + self.divs
    }
}

impl std::ops::AddAssign for Flops {
    fn add_assign(&mut self, o: Flops) {
        self.adds += o.adds;
        self.muls += o.muls;
        self.divs += o.divs;
    }
}

/// A function's own operations and the crate functions it calls.
#[derive(Default)]
struct Counter {
    own: Flops,
    calls: Vec<(Option<String>, String)>,
    /// Whether it loops or holds a closure (its count is then per written
    /// operation, not per executed one).
    loops: bool,
}

impl<'ast> Visit<'ast> for Counter {
    fn visit_expr_binary(&mut self, e: &'ast syn::ExprBinary) {
        use syn::BinOp::*;
        match e.op {
            Add(_) | Sub(_) | AddAssign(_) | SubAssign(_) => self.own.adds += 1,
            Mul(_) | MulAssign(_) => self.own.muls += 1,
            Div(_) | DivAssign(_) => self.own.divs += 1,
            _ => {}
        }
        syn::visit::visit_expr_binary(self, e);
    }
    fn visit_expr_call(&mut self, e: &'ast syn::ExprCall) {
        if let syn::Expr::Path(p) = &*e.func {
            let segments: Vec<String> = p
                .path
                .segments
                .iter()
                .map(|s| s.ident.to_string())
                .collect();
            match &segments[..] {
                [f] => self.calls.push((None, f.clone())),
                [first, module, f] if first == "crate" => {
                    self.calls.push((Some(module.clone()), f.clone()))
                }
                _ => {}
            }
        }
        syn::visit::visit_expr_call(self, e);
    }
    fn visit_expr_for_loop(&mut self, e: &'ast syn::ExprForLoop) {
        self.loops = true;
        syn::visit::visit_expr_for_loop(self, e);
    }
    fn visit_expr_closure(&mut self, e: &'ast syn::ExprClosure) {
        self.loops = true;
        syn::visit::visit_expr_closure(self, e);
    }
}

/// Every free function of a module: its counter, in the file's order.
fn module_functions(contents: &str) -> Vec<(String, Counter)> {
    let file = syn::parse_file(contents).expect("a generated file parses");
    file.items
        .iter()
        .filter_map(|item| match item {
            syn::Item::Fn(f) => {
                let mut c = Counter::default();
                c.visit_block(&f.block);
                Some((f.sig.ident.to_string(), c))
            }
            _ => None,
        })
        .collect()
}

/// The operations of function `name` (with no callees) in Rust source
/// `tokens`; 0 when it is absent.
pub(crate) fn count_tokens(tokens: &str, name: &str) -> usize {
    module_functions(tokens)
        .iter()
        .find(|(n, _)| n == name)
        .map_or(0, |(_, c)| c.own.total())
}

/// The module name of a kernel file (`generated/src/xy_plain.rs`), `None`
/// for the crate's other files.
fn kernel_module(path: &str) -> Option<&str> {
    let name = path.strip_prefix("generated/src/")?.strip_suffix(".rs")?;
    (!matches!(name, "lib" | "catalogue")).then_some(name)
}

/// Operation counts per (module, function): own and with the callees.
pub fn count(files: &[GeneratedFile]) -> Vec<(String, String, Flops, Flops, bool)> {
    let mut functions: BTreeMap<(String, String), Counter> = BTreeMap::new();
    let mut order = Vec::new();
    for f in files {
        let Some(module) = kernel_module(&f.path) else {
            continue;
        };
        for (name, c) in module_functions(&f.contents) {
            order.push((module.to_owned(), name.clone()));
            functions.insert((module.to_owned(), name), c);
        }
    }
    fn inclusive(
        functions: &BTreeMap<(String, String), Counter>,
        key: &(String, String),
        depth: usize,
    ) -> (Flops, bool) {
        let c = &functions[key];
        let (mut sum, mut loops) = (c.own, c.loops);
        assert!(depth < 16, "generated functions call each other in a cycle");
        for (module, f) in &c.calls {
            let callee = (module.clone().unwrap_or_else(|| key.0.clone()), f.clone());
            if functions.contains_key(&callee) {
                let (s, l) = inclusive(functions, &callee, depth + 1);
                sum += s;
                loops |= l;
            }
        }
        (sum, loops)
    }
    order
        .into_iter()
        .map(|key| {
            let (all, loops) = inclusive(&functions, &key, 0);
            let own = functions[&key].own;
            (key.0, key.1, own, all, loops)
        })
        .collect()
}

/// `generated/FLOPS.md`: the table of [`count`], one section per module.
pub fn flops_file(files: &[GeneratedFile]) -> String {
    let mut out = String::from(
        "<!-- @generated by `cargo xtask regenerate` (flexbeam-codegen); do not edit. -->\n\
         # Operation counts of the generated kernels\n\n\
         Floating-point operations per call as emitted, counted from the Rust source of each \
         function: additions (subtractions and `+=` included), multiplications, divisions; \
         negations are not counted. *With callees* adds the functions of this crate it calls. \
         A function marked † loops or holds a closure: its counts are of the written \
         operations, not of the executed ones. The prepared strain kernels \
         (`nonlinear_prepared_oN`, `nonlinear_residual_prepared_oN`) read their length-only \
         coefficients from `prepare_oN`, counted apart. Their lane kernels (`…_lanes`) evaluate \
         L elements per call with the same operations on `Lanes<L>` values: their counts are \
         per element.\n",
    );
    let mut current = String::new();
    for (module, name, own, all, loops) in count(files) {
        if own.total() == 0 && all.total() == 0 {
            continue;
        }
        if module != current {
            out.push_str(&format!(
                "\n## `{module}`\n\n| function | adds | muls | divs | total | with callees |\n|---|---:|---:|---:|---:|---:|\n"
            ));
            current = module;
        }
        let mark = if loops { " †" } else { "" };
        out.push_str(&format!(
            "| `{name}`{mark} | {} | {} | {} | {} | {} |\n",
            own.adds,
            own.muls,
            own.divs,
            own.total(),
            all.total()
        ));
    }
    out
}
