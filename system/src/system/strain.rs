//! How a system evaluates its strain kernels, chosen once at set-up
//! ([`StrainPath`]): the whole energy's kernels from coefficients prepared
//! per element length, in groups of elements through lane kernels where
//! the variant has them, or the kept coupling groups of the energy when
//! some are switched off. [`Strain`] owns the path, the prepared
//! coefficients and the lanes.

use super::lanes::StrainLanes;
use crate::mesh::Mesh;
use crate::solve::banded::BandedMatrix;
use flexbeam_generated::{ALL_COUPLINGS, BeamElement, ElementInputs, Section, StrainModel};
use std::marker::PhantomData;

/// The way the strain kernels are called.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum StrainPath {
    /// The whole energy, one element per call, the Newton terms from
    /// coefficients prepared at the element's length and section.
    Whole,
    /// [`StrainPath::Whole`] with the elements of every whole group of
    /// [`super::lanes::WIDTH`] through the variant's lane kernels.
    Lanes,
    /// Coupling groups switched off: the kept ones (`enabled`), one element
    /// per call from its inputs.
    Coupled {
        /// The coupling groups kept.
        enabled: u8,
    },
}

impl StrainPath {
    /// The path of the variant `K` with the coupling groups `disabled`
    /// switched off.
    fn of<K: BeamElement>(disabled: u8) -> Self {
        type S<K> = <K as BeamElement>::Strain;
        if disabled != 0 {
            StrainPath::Coupled {
                enabled: ALL_COUPLINGS & !disabled,
            }
        } else if S::<K>::STRAIN_LANES && S::<K>::STRAIN_COEFFICIENTS > 0 {
            StrainPath::Lanes
        } else {
            StrainPath::Whole
        }
    }
}

/// The strain kernels of a system of the variant `K` along their path,
/// with the prepared coefficients and the lanes they read.
pub(super) struct Strain<K: BeamElement> {
    path: StrainPath,
    /// Each element's prepared coefficients (`STRAIN_COEFFICIENTS` per
    /// element, in element order), and the length and section they were
    /// prepared at: recomputed only when these change (once per run for a
    /// fixed length).
    coefficients: Vec<f64>,
    prepared_at: Vec<(f64, Section)>,
    /// The prepared coefficients in lanes ([`StrainPath::Lanes`]).
    lanes: StrainLanes,
    // `fn() -> K`: `Send` whatever the kernel type.
    _variant: PhantomData<fn() -> K>,
}

impl<K: BeamElement> Strain<K> {
    /// The strain of the variant with the coupling groups `disabled`
    /// switched off (0: the whole energy).
    pub(super) fn new(disabled: u8) -> Self {
        Strain {
            path: StrainPath::of::<K>(disabled),
            coefficients: Vec::new(),
            prepared_at: Vec::new(),
            lanes: StrainLanes::default(),
            _variant: PhantomData,
        }
    }

    /// The path chosen.
    #[cfg(any(test, feature = "checks"))]
    pub(super) fn path(&self) -> StrainPath {
        self.path
    }

    /// The coupling groups kept, `None` for the whole energy.
    pub(super) fn enabled(&self) -> Option<u8> {
        match self.path {
            StrainPath::Coupled { enabled } => Some(enabled),
            StrainPath::Whole | StrainPath::Lanes => None,
        }
    }

    /// Prepares the coefficients of the elements whose length or section
    /// changed since they were last prepared.
    pub(super) fn prepare(&mut self, inputs: &[ElementInputs]) {
        let nc = K::Strain::STRAIN_COEFFICIENTS;
        self.coefficients.resize(inputs.len() * nc, 0.0);
        self.prepared_at
            .resize(inputs.len(), (f64::NAN, Section::default()));
        let mut changed = false;
        for (e, input) in inputs.iter().enumerate() {
            let at = (input.l, input.section);
            if self.prepared_at[e] != at {
                K::Strain::prepare_strain(input, &mut self.coefficients[e * nc..(e + 1) * nc]);
                self.prepared_at[e] = at;
                changed = true;
            }
        }
        if changed && self.path == StrainPath::Lanes {
            self.lanes.prepare::<K>(&self.coefficients);
        }
    }

    /// The element `e`'s prepared coefficients.
    fn coefficients(&self, e: usize) -> &[f64] {
        let nc = K::Strain::STRAIN_COEFFICIENTS;
        &self.coefficients[e * nc..(e + 1) * nc]
    }

    /// The Newton terms of the elements of whole lane groups: adds their
    /// residual beyond linear into `r` and, with a tangent `(matrix, c)`,
    /// `c·∂r_nl/∂q`; how many elements it covered (the first ones; none
    /// off [`StrainPath::Lanes`]).
    pub(super) fn add_lanes(
        &mut self,
        mesh: &Mesh,
        inputs: &[ElementInputs],
        q: &[f64],
        r: &mut [f64],
        tangent: Option<(&mut BandedMatrix, f64)>,
    ) -> usize {
        if self.path != StrainPath::Lanes {
            return 0;
        }
        self.lanes.add::<K>(mesh, inputs, q, r, tangent)
    }

    /// Element `e`'s residual beyond linear into `r` and its tangent into
    /// `k` for the Newton iteration (from its prepared coefficients).
    pub(super) fn newton(
        &self,
        e: usize,
        input: &ElementInputs,
        q: &[f64],
        r: &mut [f64],
        k: &mut [f64],
    ) {
        match self.path {
            StrainPath::Whole | StrainPath::Lanes => {
                K::Strain::strain_nonlinear_prepared(input, self.coefficients(e), q, r, k)
            }
            StrainPath::Coupled { enabled } => {
                K::Strain::strain_nonlinear_coupled(input, q, enabled, r, k)
            }
        }
    }

    /// [`Strain::newton`]'s residual alone.
    pub(super) fn newton_residual(
        &self,
        e: usize,
        input: &ElementInputs,
        q: &[f64],
        r: &mut [f64],
    ) {
        match self.path {
            StrainPath::Whole | StrainPath::Lanes => {
                K::Strain::strain_nonlinear_residual_prepared(input, self.coefficients(e), q, r)
            }
            StrainPath::Coupled { enabled } => {
                K::Strain::strain_nonlinear_residual_coupled(input, q, enabled, r)
            }
        }
    }

    /// The residual beyond linear into `r` and its tangent into `k` from
    /// the element's inputs (not the prepared coefficients).
    pub(super) fn nonlinear(&self, input: &ElementInputs, q: &[f64], r: &mut [f64], k: &mut [f64]) {
        match self.enabled() {
            None => K::Strain::strain_nonlinear(input, q, r, k),
            Some(enabled) => K::Strain::strain_nonlinear_coupled(input, q, enabled, r, k),
        }
    }

    /// [`Strain::nonlinear`]'s residual alone.
    pub(super) fn nonlinear_residual(&self, input: &ElementInputs, q: &[f64], r: &mut [f64]) {
        match self.enabled() {
            None => K::Strain::strain_nonlinear_residual(input, q, r),
            Some(enabled) => K::Strain::strain_nonlinear_residual_coupled(input, q, enabled, r),
        }
    }

    /// The element's strain energy at `q`.
    pub(super) fn energy(&self, input: &ElementInputs, q: &[f64]) -> f64 {
        match self.enabled() {
            None => K::Strain::strain_energy(input, q),
            Some(enabled) => K::Strain::strain_energy_coupled(input, q, enabled),
        }
    }
}
