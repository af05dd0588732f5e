//! The strain Newton part of several elements per call: groups of
//! [`WIDTH`] consecutive elements through the variant's lane kernels
//! (`BeamElement::strain_nonlinear_lanes`), their prepared coefficients
//! kept in lanes, their unknowns gathered into lanes per call and the
//! outputs spread back to each element's unknowns (the tangent straight
//! from its lanes into the iteration matrix). The same values as one
//! element per call, bit for bit (the lane kernels are the one-element
//! kernels lane by lane).

use crate::mesh::Mesh;
use crate::solve::banded::BandedMatrix;
use flexbeam_generated::StrainModel as _;
use flexbeam_generated::{BeamElement, ElementInputs, Lanes};

/// Elements per group: the lane count `L` at which the system runs the
/// lane kernels.
pub const WIDTH: usize = 4;

/// The lanes of the element groups and their scratch, allocated once.
#[derive(Clone, Debug, Default)]
pub(super) struct StrainLanes {
    /// Prepared coefficients per group (`K::Strain::STRAIN_COEFFICIENTS` lanes).
    c: Vec<Lanes<WIDTH>>,
    q: Vec<Lanes<WIDTH>>,
    r: Vec<Lanes<WIDTH>>,
    k: Vec<Lanes<WIDTH>>,
}

impl StrainLanes {
    /// Packs the prepared coefficients (`K::Strain::STRAIN_COEFFICIENTS` per
    /// element, in element order) of every whole group into lanes.
    pub(super) fn prepare<K: BeamElement>(&mut self, coefficients: &[f64]) {
        let nc = K::Strain::STRAIN_COEFFICIENTS;
        let n = K::NDOF;
        let groups = coefficients.len() / nc / WIDTH;
        self.c.resize(groups * nc, Lanes::ZERO);
        for g in 0..groups {
            for i in 0..nc {
                for j in 0..WIDTH {
                    self.c[g * nc + i].0[j] = coefficients[(g * WIDTH + j) * nc + i];
                }
            }
        }
        self.q.resize(n, Lanes::ZERO);
        self.r.resize(n, Lanes::ZERO);
        self.k.resize(n * n, Lanes::ZERO);
    }

    /// Adds the strain residual beyond linear of the elements of every
    /// whole group into `r` and, if given, `factor·∂r_nl/∂q` into the
    /// matrix; returns how many elements it covered (the first ones).
    pub(super) fn add<K: BeamElement>(
        &mut self,
        mesh: &Mesh,
        inputs: &[ElementInputs],
        q: &[f64],
        r: &mut [f64],
        mut tangent: Option<(&mut BandedMatrix, f64)>,
    ) -> usize {
        let nc = K::Strain::STRAIN_COEFFICIENTS;
        let groups = self.c.len() / nc;
        for g in 0..groups {
            let first = g * WIDTH;
            for j in 0..WIDTH {
                for (i, d) in mesh.dofs(first + j).iter().enumerate() {
                    self.q[i].0[j] = d.map_or(0.0, |d| q[d]);
                }
            }
            let e: [ElementInputs; WIDTH] = std::array::from_fn(|j| inputs[first + j]);
            let c = &self.c[g * nc..(g + 1) * nc];
            self.r.fill(Lanes::ZERO);
            match tangent.as_mut() {
                Some(_) => {
                    self.k.fill(Lanes::ZERO);
                    K::Strain::strain_nonlinear_lanes(&e, c, &self.q, &mut self.r, &mut self.k);
                }
                None => K::Strain::strain_nonlinear_residual_lanes(&e, c, &self.q, &mut self.r),
            }
            for j in 0..WIDTH {
                let dofs = mesh.dofs(first + j);
                for (i, d) in dofs.iter().enumerate() {
                    if let Some(d) = d {
                        r[*d] += self.r[i].0[j];
                    }
                }
                if let Some((matrix, factor)) = tangent.as_mut() {
                    // Lane j of the tangent, read in place.
                    let k = &self.k;
                    matrix.add_scaled_block_with(dofs, *factor, |p| k[p].0[j]);
                }
            }
        }
        groups * WIDTH
    }
}
