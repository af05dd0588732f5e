//! A uniform planar cantilever under a dead tip force and a tip moment,
//! solved statically by load stepping and Newton's method, for any element
//! whose strain residual and tangent are known: the exact-kinematics
//! element of [`crate::oracle::exact`] or a generated variant
//! ([`Generated`]).
//!
//! This is the tests crate's own static solver, written for the
//! large-deflection references (it needs nothing of the runtime's statics
//! and serves to check them). Loads and displacements are in the plane of
//! the element: `u` axial, `s` the lateral field (v for x-y, w for x-z).
//!
//! The tip moment is a true moment, conjugate to the rotation of the tip
//! section `θ = atan2(s', 1 + u')` (its potential is `−M θ`), not to the
//! slope `s'`: under it the exact beam rolls into a circle.

use crate::oracle::exact::{ExactElement, MAX_NDOF, derivative_rows};
use flexbeam::solve::BandedMatrix;
use flexbeam_generated::StrainModel as _;
use flexbeam_generated::{BeamElement, ElementInputs, ElementKind, Section};
use std::marker::PhantomData;

/// What the static solver needs of an element model.
pub trait StrainModel {
    /// Interpolation (decides the unknowns per node).
    fn element(&self) -> ElementKind;
    /// Adds the strain residual `∂V/∂q` into `r` and its tangent into `k`.
    fn add_strain(&self, e: &ElementInputs, q: &[f64], r: &mut [f64], k: &mut [f64]);
}

impl StrainModel for ExactElement {
    fn element(&self) -> ElementKind {
        ExactElement::element(self)
    }

    fn add_strain(&self, e: &ElementInputs, q: &[f64], r: &mut [f64], k: &mut [f64]) {
        self.add_strain_residual_and_tangent(e, q, r, k);
    }
}

/// A generated variant's strain kernels: `K q + r_nl(q)` and `K + ∂r_nl/∂q`.
pub struct Generated<K>(PhantomData<K>);

impl<K> Generated<K> {
    /// The adapter of variant `K`.
    pub fn new() -> Self {
        Generated(PhantomData)
    }
}

impl<K> Default for Generated<K> {
    fn default() -> Self {
        Self::new()
    }
}

impl<K: BeamElement> StrainModel for Generated<K> {
    fn element(&self) -> ElementKind {
        K::ELEMENT
    }

    fn add_strain(&self, e: &ElementInputs, q: &[f64], r: &mut [f64], k: &mut [f64]) {
        let n = K::NDOF;
        let mut linear = vec![0.0; n * n];
        K::stiffness(e, &mut linear);
        for i in 0..n {
            for j in 0..n {
                r[i] += linear[i * n + j] * q[j];
                k[i * n + j] += linear[i * n + j];
            }
        }
        K::Strain::strain_nonlinear(e, q, r, k);
    }
}

/// The tip loads in the element's plane, dead (fixed in direction and size).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TipLoad {
    /// Force along the undeformed axis, N.
    pub axial: f64,
    /// Force along the lateral axis (y for x-y, z for x-z), N.
    pub lateral: f64,
    /// Moment turning the tip from the axis towards the lateral axis, N m.
    pub moment: f64,
}

/// The tip of a solved cantilever.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TipState {
    /// Axial displacement, m.
    pub u: f64,
    /// Lateral displacement, m.
    pub s: f64,
    /// Rotation of the tip section `atan2(s', 1 + u')`, continued through
    /// the load steps (it may exceed π), rad.
    pub rotation: f64,
}

/// Why a static solution failed.
#[derive(Debug, thiserror::Error)]
pub enum StaticError {
    /// Newton did not converge at a load step.
    #[error(
        "no static equilibrium at load factor {factor}: Newton did not converge in {iterations} iterations (residual {residual:e})"
    )]
    NoConvergence {
        /// Load factor of the failing step.
        factor: f64,
        /// Iterations done.
        iterations: usize,
        /// Residual norm at the end.
        residual: f64,
    },
    /// The tangent is singular.
    #[error("singular tangent at load factor {factor}")]
    Singular {
        /// Load factor.
        factor: f64,
    },
}

/// A uniform cantilever of equal elements, clamped at x = 0 (u, s and s_x
/// held; the axial slope u_x, where the element has one, free: the clamp
/// does not fix the axial strain).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TipLoadedCantilever {
    /// Number of elements.
    pub elements: usize,
    /// Length, m.
    pub length: f64,
    /// Section constants.
    pub section: Section,
}

/// Unknowns per node.
fn per_node(kind: ElementKind) -> usize {
    match kind {
        ElementKind::CubicAxial => 4,
        ElementKind::Plain => 3,
    }
}

/// Place of u, s and of u_x (if any) in a node's unknowns (the slope s_x
/// follows s).
struct NodeLayout {
    u: usize,
    u_x: Option<usize>,
    s: usize,
}

fn layout(kind: ElementKind) -> NodeLayout {
    match kind {
        ElementKind::CubicAxial => NodeLayout {
            u: 0,
            u_x: Some(1),
            s: 2,
        },
        ElementKind::Plain => NodeLayout {
            u: 0,
            u_x: None,
            s: 1,
        },
    }
}

impl TipLoadedCantilever {
    /// Global unknowns: the root's free axial slope (if any), then every
    /// other node's unknowns in order (a band of two nodes' width).
    pub fn unknowns(&self, kind: ElementKind) -> usize {
        self.root_free(kind) + self.elements * per_node(kind)
    }

    fn root_free(&self, kind: ElementKind) -> usize {
        usize::from(layout(kind).u_x.is_some())
    }

    /// Global index of unknown `d` of node `node`, `None` where clamped.
    fn global(&self, kind: ElementKind, node: usize, d: usize) -> Option<usize> {
        if node == 0 {
            return (layout(kind).u_x == Some(d)).then_some(0);
        }
        Some(self.root_free(kind) + (node - 1) * per_node(kind) + d)
    }

    fn element_inputs(&self, el: usize) -> ElementInputs {
        let l = self.length / self.elements as f64;
        ElementInputs {
            l,
            x_a: el as f64 * l,
            section: self.section,
            ..Default::default()
        }
    }

    fn dofs(&self, kind: ElementKind, el: usize) -> Vec<Option<usize>> {
        let p = per_node(kind);
        (0..2 * p)
            .map(|d| self.global(kind, el + d / p, d % p))
            .collect()
    }

    /// The tip's displacements and rotation at the global state `q`; the
    /// rotation continued from `previous` (the branch of atan2 nearest it).
    pub fn tip(&self, kind: ElementKind, q: &[f64], previous: f64) -> TipState {
        let lay = layout(kind);
        let at = |d: usize| self.global(kind, self.elements, d).map_or(0.0, |g| q[g]);
        let (du, ds) = self.tip_slopes(kind, q);
        let raw = ds.atan2(1.0 + du);
        let turns = ((previous - raw) / std::f64::consts::TAU).round();
        TipState {
            u: at(lay.u),
            s: at(lay.s),
            rotation: raw + turns * std::f64::consts::TAU,
        }
    }

    /// `(u', s')` at the tip, from the last element's interpolation.
    fn tip_slopes(&self, kind: ElementKind, q: &[f64]) -> (f64, f64) {
        let el = self.elements - 1;
        let e = self.element_inputs(el);
        let qe = self.gather(kind, el, q);
        let m = ExactElement::field_derivatives_of(kind, e.l, 1.0, &qe);
        (m[0], m[2])
    }

    fn gather(&self, kind: ElementKind, el: usize, q: &[f64]) -> Vec<f64> {
        self.dofs(kind, el)
            .iter()
            .map(|g| g.map_or(0.0, |g| q[g]))
            .collect()
    }

    /// Residual `∂V/∂q − f(q)` and its tangent at the load `load`.
    fn assemble<M: StrainModel + ?Sized>(
        &self,
        model: &M,
        load: &TipLoad,
        q: &[f64],
        r: &mut [f64],
        k: &mut BandedMatrix,
    ) {
        let kind = model.element();
        let n_el = 2 * per_node(kind);
        r.iter_mut().for_each(|x| *x = 0.0);
        k.zero();
        let (mut re, mut ke) = (vec![0.0; n_el], vec![0.0; n_el * n_el]);
        for el in 0..self.elements {
            let e = self.element_inputs(el);
            let dofs = self.dofs(kind, el);
            let qe = self.gather(kind, el, q);
            re.iter_mut().for_each(|x| *x = 0.0);
            ke.iter_mut().for_each(|x| *x = 0.0);
            model.add_strain(&e, &qe, &mut re, &mut ke);
            if el + 1 == self.elements {
                add_tip_loads(kind, &e, load, &qe, &mut re, &mut ke);
            }
            for (i, gi) in dofs.iter().enumerate() {
                if let Some(gi) = gi {
                    r[*gi] += re[i];
                }
            }
            k.add_block(&dofs, &ke);
        }
    }

    /// Static equilibrium under `load`, reached in `steps` equal load
    /// increments from the straight beam, each solved by Newton's method
    /// until the increment is below 1e-12 L, or stops decreasing below
    /// 1e-7 L (the round-off floor of the residual).
    ///
    /// # Errors
    /// If a step does not converge in 50 iterations or the tangent is
    /// singular.
    pub fn solve<M: StrainModel + ?Sized>(
        &self,
        model: &M,
        load: TipLoad,
        steps: usize,
    ) -> Result<(Vec<f64>, TipState), StaticError> {
        let kind = model.element();
        let n = self.unknowns(kind);
        let band = 2 * per_node(kind);
        let mut k = BandedMatrix::new(n, band, band);
        let mut q = vec![0.0; n];
        let mut r = vec![0.0; n];
        let mut previous = vec![0.0; n];
        let mut rotation = 0.0;
        for step in 1..=steps {
            let factor = step as f64 / steps as f64;
            let scaled = TipLoad {
                axial: factor * load.axial,
                lateral: factor * load.lateral,
                moment: factor * load.moment,
            };
            // Predictor: linear extrapolation of the last two solutions.
            let guess: Vec<f64> = q
                .iter()
                .zip(&previous)
                .map(|(a, b)| if step > 1 { 2.0 * a - b } else { *a })
                .collect();
            previous.clone_from(&q);
            q = guess;
            let mut converged = false;
            let (mut norm, mut last) = (f64::INFINITY, f64::INFINITY);
            let mut iterations = 0;
            while iterations < 50 {
                iterations += 1;
                self.assemble(model, &scaled, &q, &mut r, &mut k);
                norm = r.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
                if !norm.is_finite() {
                    break;
                }
                k.factor().map_err(|_| StaticError::Singular { factor })?;
                let mut dq: Vec<f64> = r.iter().map(|x| -x).collect();
                k.solve(&mut dq);
                let size = dq.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
                for (a, d) in q.iter_mut().zip(&dq) {
                    *a += d;
                }
                // Quadratic convergence to 1e-12 L, or stagnation at the
                // round-off of the residual: the soft bending directions
                // (stiffness ~EI/L³) turn the rounding of the element
                // residuals (~1e-13 of their largest entry, the axial force,
                // for the generated expanded polynomials) into increments of
                // up to ~1e-8 L on fine meshes.
                if size <= 1e-12 * self.length
                    || (iterations > 2 && size > 0.25 * last && size <= 1e-7 * self.length)
                {
                    converged = true;
                    break;
                }
                last = size;
            }
            if !converged {
                return Err(StaticError::NoConvergence {
                    factor,
                    iterations,
                    residual: norm,
                });
            }
            rotation = self.tip(kind, &q, rotation).rotation;
        }
        let tip = self.tip(kind, &q, rotation);
        Ok((q, tip))
    }
}

/// Adds the tip loads' part of the residual (`−f`) and tangent to the last
/// element's (its second node is the tip): the dead force `−F·(u, s)` and
/// the moment's `−M θ(q)`, `θ = atan2(s', 1 + u')` at ξ = 1, with
/// `∂θ = (−b, a)/ρ²`, `∂²θ = [[2ab, b² − a²], [b² − a², −2ab]]/ρ⁴`
/// in `(u', s')`, `a = 1 + u'`, `b = s'`, `ρ² = a² + b²`.
fn add_tip_loads(
    kind: ElementKind,
    e: &ElementInputs,
    load: &TipLoad,
    qe: &[f64],
    r: &mut [f64],
    k: &mut [f64],
) {
    let p = per_node(kind);
    let lay = layout(kind);
    r[p + lay.u] -= load.axial;
    r[p + lay.s] -= load.lateral;
    if load.moment == 0.0 {
        return;
    }
    let n = 2 * p;
    let rows = derivative_rows(kind, e.l, 1.0);
    let (bu, bs): (&[f64; MAX_NDOF], &[f64; MAX_NDOF]) = (&rows[0], &rows[2]);
    let dot = |row: &[f64; MAX_NDOF]| (0..n).map(|j| row[j] * qe[j]).sum::<f64>();
    let (a, b) = (1.0 + dot(bu), dot(bs));
    let rho2 = a * a + b * b;
    let (ta, tb) = (-b / rho2, a / rho2);
    let rho4 = rho2 * rho2;
    let (taa, tab, tbb) = (
        2.0 * a * b / rho4,
        (b * b - a * a) / rho4,
        -2.0 * a * b / rho4,
    );
    for i in 0..n {
        r[i] -= load.moment * (ta * bu[i] + tb * bs[i]);
        for j in 0..n {
            k[i * n + j] -= load.moment
                * (taa * bu[i] * bu[j]
                    + tab * (bu[i] * bs[j] + bs[i] * bu[j])
                    + tbb * bs[i] * bs[j]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use flexbeam_generated::Fields;

    /// Source: the tangent is the derivative of the residual (central
    /// differences), with the moment's state-dependent part included.
    #[test]
    fn tangent_with_the_tip_moment_matches_finite_differences() {
        let beam = TipLoadedCantilever {
            elements: 3,
            length: 2.0,
            section: Section {
                ea: 300.0,
                eiz: 2.0,
                eiy: 2.0,
                ..Section::default()
            },
        };
        for kind in [ElementKind::CubicAxial, ElementKind::Plain] {
            let model = ExactElement::new(Fields::Xy, kind);
            let load = TipLoad {
                axial: 0.3,
                lateral: -0.7,
                moment: 1.3,
            };
            let n = beam.unknowns(kind);
            let q: Vec<f64> = (0..n).map(|i| 0.1 * ((i as f64) * 1.7).sin()).collect();
            let band = 2 * per_node(kind);
            let mut k = BandedMatrix::new(n, band, band);
            let mut r = vec![0.0; n];
            beam.assemble(&model, &load, &q, &mut r, &mut k);
            let h = 1e-6;
            let mut scratch = BandedMatrix::new(n, band, band);
            let mut worst = 0.0_f64;
            let mut size = 0.0_f64;
            for j in 0..n {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[j] += h;
                qm[j] -= h;
                let (mut rp, mut rm) = (vec![0.0; n], vec![0.0; n]);
                beam.assemble(&model, &load, &qp, &mut rp, &mut scratch);
                beam.assemble(&model, &load, &qm, &mut rm, &mut scratch);
                for i in 0..n {
                    let fd = (rp[i] - rm[i]) / (2.0 * h);
                    worst = worst.max((fd - k.get(i, j)).abs());
                    size = size.max(k.get(i, j).abs());
                }
            }
            assert!(worst <= 1e-7 * size, "{kind:?}: {worst:e} of {size:e}");
        }
    }
}
