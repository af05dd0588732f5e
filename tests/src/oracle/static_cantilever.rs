//! A static cantilever assembled densely from the generated strain kernels,
//! without the runtime's numbering, assembly and solvers: load-deflection
//! paths under displacement control, which the runtime's static equilibrium
//! (it holds loads, not displacements) cannot follow past a limit point.
//! Besides the element contract it takes only the runtime's clamp rule
//! (`Dof::clamped` of the variant); it must not grow into a second runtime.

use flexbeam_generated::StrainModel as _;
use flexbeam_generated::{BeamElement, ElementInputs, Section};

/// Solves `a x = b` by Gaussian elimination with partial pivoting (dense,
/// row-major `n × n`). Returns `None` for a singular matrix.
fn solve_dense(a: &[f64], b: &[f64]) -> Option<Vec<f64>> {
    let n = b.len();
    let mut m = a.to_vec();
    let mut x = b.to_vec();
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| m[i * n + k].abs().total_cmp(&m[j * n + k].abs()))?;
        if m[p * n + k] == 0.0 {
            return None;
        }
        if p != k {
            for j in 0..n {
                m.swap(k * n + j, p * n + j);
            }
            x.swap(k, p);
        }
        for i in k + 1..n {
            let f = m[i * n + k] / m[k * n + k];
            if f != 0.0 {
                for j in k..n {
                    m[i * n + j] -= f * m[k * n + j];
                }
                x[i] -= f * x[k];
            }
        }
    }
    for k in (0..n).rev() {
        let mut s = x[k];
        for j in k + 1..n {
            s -= m[k * n + j] * x[j];
        }
        x[k] = s / m[k * n + k];
    }
    Some(x)
}

/// A uniform cantilever of `elements` equal elements, clamped at x = 0,
/// loaded statically: the strain residual assembled densely.
pub struct StaticCantilever {
    /// Number of elements.
    pub elements: usize,
    /// Total length.
    pub length: f64,
    /// Section constants.
    pub section: Section,
}

impl StaticCantilever {
    /// Global unknowns: the nodal unknowns of nodes 1..=elements (node 0
    /// clamped; its axial slope `u_x`, where the element has one, is free).
    pub fn unknowns<K: BeamElement>(&self) -> usize {
        self.elements * K::NDOF / 2 + Self::root_free::<K>().len()
    }

    fn root_free<K: BeamElement>() -> Vec<usize> {
        (0..K::NDOF / 2).filter(|&d| !K::DOFS[d].clamped).collect()
    }

    /// Strain residual `∂V/∂q` and its tangent over the free unknowns.
    pub fn strain<K: BeamElement>(&self, q: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let per_node = K::NDOF / 2;
        let n = self.unknowns::<K>();
        let (mut r, mut k) = (vec![0.0; n], vec![0.0; n * n]);
        let l = self.length / self.elements as f64;
        for el in 0..self.elements {
            let e = ElementInputs {
                l,
                x_a: el as f64 * l,
                section: self.section,
                ..Default::default()
            };
            // Global index of element dof d, or None where clamped; the
            // root's free unknowns come last.
            let root_free = Self::root_free::<K>();
            let global = |d: usize| -> Option<usize> {
                let node = el + d / per_node;
                if node == 0 {
                    return root_free
                        .iter()
                        .position(|&f| f == d)
                        .map(|k| self.elements * per_node + k);
                }
                Some((node - 1) * per_node + d % per_node)
            };
            let qe: Vec<f64> = (0..K::NDOF)
                .map(|d| global(d).map_or(0.0, |g| q[g]))
                .collect();
            let mut re = vec![0.0; K::NDOF];
            let mut ke = vec![0.0; K::NDOF * K::NDOF];
            K::stiffness(&e, &mut ke);
            for i in 0..K::NDOF {
                for j in 0..K::NDOF {
                    re[i] += ke[i * K::NDOF + j] * qe[j];
                }
            }
            K::Strain::strain_nonlinear(&e, &qe, &mut re, &mut ke);
            for i in 0..K::NDOF {
                let Some(gi) = global(i) else { continue };
                r[gi] += re[i];
                for j in 0..K::NDOF {
                    if let Some(gj) = global(j) {
                        k[gi * n + gj] += ke[i * K::NDOF + j];
                    }
                }
            }
        }
        (r, k)
    }

    /// Displacement control: the lateral tip unknown held at `tip` (global
    /// index `tip_dof`), every other unknown in equilibrium with no load. Returns the
    /// converged state and the reaction at the tip (the tip load that holds
    /// it), or `None` if Newton does not converge from `guess`.
    pub fn hold_tip<K: BeamElement>(
        &self,
        tip_dof: usize,
        tip: f64,
        guess: &[f64],
    ) -> Option<(Vec<f64>, f64)> {
        let n = self.unknowns::<K>();
        let mut q = guess.to_vec();
        q[tip_dof] = tip;
        let free: Vec<usize> = (0..n).filter(|&i| i != tip_dof).collect();
        for _ in 0..50 {
            let (r, k) = self.strain::<K>(&q);
            let rf: Vec<f64> = free.iter().map(|&i| -r[i]).collect();
            let norm = rf.iter().map(|x| x * x).sum::<f64>().sqrt();
            let scale = self.section.ea.max(1.0) * 1e-13;
            if norm < scale {
                return Some((q.clone(), r[tip_dof]));
            }
            let m = free.len();
            let mut kf = vec![0.0; m * m];
            for (a, &i) in free.iter().enumerate() {
                for (b, &j) in free.iter().enumerate() {
                    kf[a * m + b] = k[i * n + j];
                }
            }
            let dx = solve_dense(&kf, &rf)?;
            for (a, &i) in free.iter().enumerate() {
                q[i] += dx[a];
            }
        }
        None
    }
}
