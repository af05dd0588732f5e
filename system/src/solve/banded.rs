//! Banded matrices with an optional dense border, and their factorization,
//! at a cost linear in the number of unknowns.
//!
//! A beam's element matrices couple only the unknowns of neighbouring nodes,
//! so every global matrix (tangent, mass, effective Newton matrix) is banded
//! with a bandwidth fixed by the unknowns per node, whatever the number of
//! elements. A few unknowns may couple to all the others (a hub angle does):
//! they are the *border*, the last `b` unknowns, whose rows and columns are
//! dense, so the matrix is an "arrow"
//!
//! ```text
//!     A = [ B  C ]    B: (n − b) × (n − b), banded (kl, ku)
//!         [ R  D ]    C: (n − b) × b,  R: b × (n − b),  D: b × b, dense
//! ```
//!
//! [`BandedMatrix`] stores only the band and the border, assembles element
//! blocks into them ([`BandedMatrix::add_block`] routes each entry), and
//! factors in place:
//!
//! - [`BandedMatrix::factor`]: LU of B with partial pivoting restricted to the
//!   band, the algorithm of LAPACK's `dgbtf2`; for any nonsingular B;
//!   `(n − b)·kl·(kl+ku)` multiply-adds;
//! - [`BandedMatrix::factor_ldlt`]: LDLᵀ of B without pivoting, for symmetric
//!   positive definite matrices (a mass matrix, a static stiffness); about
//!   `(n − b)·kl²/2` multiply-adds.
//!
//! With a border, both continue with the Schur complement: `Y = B⁻¹·C` (one
//! banded solve per border column, about `(n − b)·(2·kl + ku)` multiply-adds
//! each), `S = D − R·Y` (`(n − b)·b²`), and a dense factorization of the
//! `b × b` matrix S (LU with partial pivoting, or LDLᵀ: S is symmetric
//! positive definite when A is). [`BandedMatrix::solve`] then computes
//! `x_b = S⁻¹·(r_b − R·B⁻¹·r_a)` and `x_a = B⁻¹·r_a − Y·x_b`: one banded
//! solve and `O((n − b)·b)` more for the border. Without a border (`b = 0`,
//! [`BandedMatrix::new`]) none of this runs.
//!
//! Pivoting never crosses the border: B must be nonsingular by itself. A
//! matrix whose B is singular is reported singular (at B's unknown) even if
//! the whole matrix is not, as `[[0, 1], [1, 0]]` with a border of one. For a
//! beam coupled to a hub this happens only if the beam, with the border
//! unknowns held fixed, has a mechanism of its own: a beam not attached to
//! the hub, or one held only through the equations of the border unknowns
//! (as when they are Lagrange multipliers of its supports). A beam clamped
//! to the hub has a nonsingular B for every tangent, mass and effective
//! matrix that is nonsingular without the hub. A B close to singular
//! likewise amplifies round-off in S even when A is well conditioned.
//!
//! All storage, the pivot lists included, is allocated by
//! [`BandedMatrix::with_border`] (or [`BandedMatrix::new`]); assembly,
//! factorization and solution never allocate, so one matrix serves as the
//! workspace of a whole run. A matrix is in one of two states: *assembling*
//! (after construction or [`BandedMatrix::zero`]), where it holds A and can
//! be read, added to and multiplied; and *factored*, where it holds the
//! factors and can only [`BandedMatrix::solve`]. Using it in the wrong state
//! is a programming error and panics. This module knows no mechanics and no
//! degrees of freedom: element blocks come with their global indices.
//!
//! # Storage
//!
//! With `m = n − b` banded unknowns, B is in row-major band storage: row
//! `i < m` keeps the columns `i − kl ..= i + ku + kl`, so entry `(i, j)` sits
//! at `data[i·w + (j + kl − i)]` with row width `w = 2·kl + ku + 1`. The `kl`
//! columns beyond the upper bandwidth are the room that row interchanges fill
//! in `U` (LAPACK's `dgbtrf` keeps the same room in column-major layout).
//! Row-major storage makes both the row interchanges and the elimination
//! updates of the factorization contiguous slices. Entries whose column lies
//! outside `0..m` (at the first and last rows) are padding and stay zero.
//!
//! The border is dense, in three arrays: C column by column (`m·b` values;
//! column `k` is contiguous, so that the factorization overwrites it with
//! column `k` of Y by one banded solve), R row by row (`b·m`), and D row by
//! row (`b²`, overwritten by the factors of S), with `b` pivot indices for
//! S's LU.

use std::fmt;

/// Why a factorization failed; `index` is the unknown (row and column,
/// from 0) at which elimination stopped: below `n − b` in the banded block,
/// `n − b + k` at the `k`-th border unknown (the factorization of the Schur
/// complement).
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum FactorError {
    /// LU: every candidate pivot in column `index` is zero, so the matrix is
    /// singular (its first `index + 1` columns are linearly dependent; with
    /// a border, for an `index` below `n − b`, the banded block is).
    #[error("banded LU: no nonzero pivot for unknown {index}: the matrix is singular")]
    SingularPivot {
        /// Unknown (column) whose pivot is zero.
        index: usize,
    },
    /// The pivot for unknown `index` is infinite or NaN: the matrix holds a
    /// non-finite entry.
    #[error("banded factorization: the pivot for unknown {index} is not finite")]
    NonFinitePivot {
        /// Unknown (column) whose pivot is not finite.
        index: usize,
    },
    /// LDLᵀ: the pivot for unknown `index` is not positive, so the matrix is
    /// not positive definite (or not symmetric).
    #[error(
        "banded LDLᵀ: the pivot for unknown {index} is not positive: \
         the matrix is not positive definite"
    )]
    NotPositiveDefinite {
        /// Unknown whose pivot is zero or negative.
        index: usize,
    },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum State {
    Assembling,
    Lu,
    Ldlt,
    /// A factorization failed part way; only [`BandedMatrix::zero`] helps.
    Spoiled,
}

impl fmt::Display for State {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            State::Assembling => "being assembled",
            State::Lu => "LU-factored",
            State::Ldlt => "LDLᵀ-factored",
            State::Spoiled => "spoiled by a failed factorization",
        })
    }
}

/// A square `n × n` matrix whose entries vanish outside `kl` subdiagonals and
/// `ku` superdiagonals, except in the rows and columns of its last `border`
/// unknowns, which are dense; with room to be factored in place. See the
/// [module documentation](self) for the layout, the border and the states.
#[derive(Clone, Debug)]
pub struct BandedMatrix {
    n: usize,
    kl: usize,
    ku: usize,
    /// Row width `2·kl + ku + 1`.
    width: usize,
    /// The band of B, `(n − border)` rows of `width`.
    data: Vec<f64>,
    /// LU: the row interchanged with row `j` at step `j`.
    pivots: Vec<usize>,
    /// Number `b` of border unknowns (the last ones).
    border: usize,
    /// C, column-major (`(n − b) × b`); Y = B⁻¹·C once factored.
    right: Vec<f64>,
    /// R, row-major (`b × (n − b)`).
    bottom: Vec<f64>,
    /// D, row-major (`b × b`); the factors of S = D − R·Y once factored.
    corner: Vec<f64>,
    /// LU of S: the row interchanged with row `k` at step `k`.
    corner_pivots: Vec<usize>,
    state: State,
}

impl BandedMatrix {
    /// A zero `n × n` matrix with `kl` subdiagonals and `ku` superdiagonals,
    /// ready for assembly: [`with_border`](Self::with_border) without a
    /// border. This allocates all the storage the matrix will ever use:
    /// `n·(2·kl + ku + 1)` values and `n` pivot indices.
    pub fn new(n: usize, kl: usize, ku: usize) -> Self {
        Self::with_border(n, kl, ku, 0)
    }

    /// A zero `n × n` matrix, ready for assembly, whose first `n − border`
    /// unknowns form a band of `kl` subdiagonals and `ku` superdiagonals and
    /// whose last `border` unknowns have dense rows and columns. `n` counts
    /// all unknowns. This allocates all the storage the matrix will ever use:
    /// `(n − b)·(2·kl + ku + 1) + 2·(n − b)·b + b²` values and `n` pivot
    /// indices, with `b = border`.
    ///
    /// # Panics
    /// If `border > n`.
    pub fn with_border(n: usize, kl: usize, ku: usize, border: usize) -> Self {
        assert!(
            border <= n,
            "banded with_border: a border of {border} in a {n}×{n} matrix"
        );
        let width = 2 * kl + ku + 1;
        let m = n - border;
        BandedMatrix {
            n,
            kl,
            ku,
            width,
            data: vec![0.0; m * width],
            pivots: vec![0; m],
            border,
            right: vec![0.0; m * border],
            bottom: vec![0.0; border * m],
            corner: vec![0.0; border * border],
            corner_pivots: vec![0; border],
            state: State::Assembling,
        }
    }

    /// Number of rows and columns.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of border unknowns: the last `border()` unknowns have dense
    /// rows and columns.
    pub fn border(&self) -> usize {
        self.border
    }

    /// Whether `(i, j)` lies inside the band or the border (and inside the
    /// matrix): whether the matrix stores the entry.
    pub fn in_band(&self, i: usize, j: usize) -> bool {
        let m = self.n - self.border;
        if i < m && j < m {
            self.band_contains(i, j)
        } else {
            i < self.n && j < self.n
        }
    }

    /// The numbers of subdiagonals and superdiagonals of the band, `(kl, ku)`.
    pub fn bandwidths(&self) -> (usize, usize) {
        (self.kl, self.ku)
    }

    /// Calls `f(i, j, a_ij)` for every entry the matrix stores (the band,
    /// row by row, then the border's columns, rows and corner), zeros
    /// included.
    ///
    /// # Panics
    /// If the matrix is factored.
    pub fn for_each_entry(&self, mut f: impl FnMut(usize, usize, f64)) {
        self.assert_assembling("for_each_entry");
        let (b, m) = (self.border, self.n - self.border);
        for i in 0..m {
            let first = i.saturating_sub(self.kl);
            let last = (i + self.ku).min(m - 1);
            for j in first..=last {
                f(i, j, self.data[self.position(i, j)]);
            }
        }
        for k in 0..b {
            for i in 0..m {
                f(i, m + k, self.right[k * m + i]);
                f(m + k, i, self.bottom[k * m + i]);
            }
            for l in 0..b {
                f(m + k, m + l, self.corner[k * b + l]);
            }
        }
    }

    /// Whether the matrix holds a factorization (LU or LDLᵀ) ready to
    /// [`solve`](Self::solve).
    pub fn is_factored(&self) -> bool {
        matches!(self.state, State::Lu | State::Ldlt)
    }

    /// Sets every entry to zero and returns to assembly, whatever the state.
    pub fn zero(&mut self) {
        self.data.fill(0.0);
        self.right.fill(0.0);
        self.bottom.fill(0.0);
        self.corner.fill(0.0);
        self.state = State::Assembling;
    }

    /// Makes `self` an exact copy of `other` (entries, factors and state),
    /// without allocating: for instance, to start each assembly from a
    /// constant part assembled once.
    ///
    /// # Panics
    /// If the shapes (`n`, `kl`, `ku`, `border`) differ.
    pub fn copy_from(&mut self, other: &BandedMatrix) {
        self.assert_same_shape(other, "copy_from");
        self.data.copy_from_slice(&other.data);
        self.pivots.copy_from_slice(&other.pivots);
        if self.border > 0 {
            self.right.copy_from_slice(&other.right);
            self.bottom.copy_from_slice(&other.bottom);
            self.corner.copy_from_slice(&other.corner);
            self.corner_pivots.copy_from_slice(&other.corner_pivots);
        }
        self.state = other.state;
    }

    /// `self += factor · other`, entry by entry: for instance, an effective
    /// Newton matrix `K + c₁·C + c₂·M` from matrices assembled separately.
    ///
    /// # Panics
    /// If the shapes differ or either matrix is not being assembled.
    pub fn add_scaled(&mut self, factor: f64, other: &BandedMatrix) {
        self.assert_same_shape(other, "add_scaled");
        self.assert_assembling("add_scaled");
        other.assert_assembling("add_scaled (argument)");
        for (a, &b) in self.data.iter_mut().zip(&other.data) {
            *a += factor * b;
        }
        if self.border > 0 {
            let mine = self
                .right
                .iter_mut()
                .chain(&mut self.bottom)
                .chain(&mut self.corner);
            let theirs = other.right.iter().chain(&other.bottom).chain(&other.corner);
            for (a, &b) in mine.zip(theirs) {
                *a += factor * b;
            }
        }
    }

    /// Entry `(i, j)`: the stored value inside the band or the border, 0
    /// elsewhere.
    ///
    /// # Panics
    /// If `i` or `j` is not below `n`, or the matrix is factored.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.assert_assembling("get");
        assert!(
            i < self.n && j < self.n,
            "banded get: ({i}, {j}) outside the {n}×{n} matrix",
            n = self.n
        );
        let m = self.n - self.border;
        if i < m && j < m {
            if self.band_contains(i, j) {
                self.data[self.position(i, j)]
            } else {
                0.0
            }
        } else {
            self.border_entry(i, j, m)
        }
    }

    /// Adds `value` to entry `(i, j)`.
    ///
    /// # Panics
    /// If `(i, j)` is outside the band and the border (a wrong bandwidth is a
    /// bug, and dropping the entry would hide it), or the matrix is factored.
    pub fn add(&mut self, i: usize, j: usize, value: f64) {
        self.assert_assembling("add");
        self.add_entry(i, j, value);
    }

    /// Adds a dense square block, row-major, at the global indices `dofs`:
    /// `A[dofs[r], dofs[c]] += block[r·m + c]` with `m = dofs.len()`. A `None`
    /// index is a clamped unknown: its rows and columns of the block are
    /// skipped. The indices may mix banded and border unknowns: each entry
    /// goes to the band or to the border.
    ///
    /// # Panics
    /// If `block.len() != dofs.len()²`, an entry falls outside the band and
    /// the border, or the matrix is factored.
    pub fn add_block(&mut self, dofs: &[Option<usize>], block: &[f64]) {
        self.add_scaled_block(dofs, 1.0, block);
    }

    /// [`add_block`](Self::add_block) of `factor · block`.
    ///
    /// # Panics
    /// As [`add_block`](Self::add_block).
    pub fn add_scaled_block(&mut self, dofs: &[Option<usize>], factor: f64, block: &[f64]) {
        self.assert_assembling("add_block");
        let m = dofs.len();
        assert_eq!(
            block.len(),
            m * m,
            "banded add_block: {} indices need a block of {} entries, got {}",
            m,
            m * m,
            block.len()
        );
        self.add_scaled_block_with(dofs, factor, |p| block[p]);
    }

    /// [`add_scaled_block`](Self::add_scaled_block) of a block given entry
    /// by entry: `entry(r · m + c)` is its row `r`, column `c` (`m` the
    /// number of indices), read where the block lives, e.g. one lane of a
    /// lane kernel's tangent, without copying it into a buffer first.
    ///
    /// # Panics
    /// If an entry falls outside the band and the border, or the matrix is
    /// factored.
    pub fn add_scaled_block_with(
        &mut self,
        dofs: &[Option<usize>],
        factor: f64,
        entry: impl Fn(usize) -> f64,
    ) {
        self.assert_assembling("add_block");
        let m = dofs.len();
        let banded = self.n - self.border;
        for (r, &row) in dofs.iter().enumerate() {
            let Some(i) = row else { continue };
            for (c, &column) in dofs.iter().enumerate() {
                let Some(j) = column else { continue };
                let value = factor * entry(r * m + c);
                if i < banded && j < banded && self.band_contains(i, j) {
                    let p = self.position(i, j);
                    self.data[p] += value;
                } else {
                    self.add_entry(i, j, value);
                }
            }
        }
    }

    /// `y = A·x`.
    ///
    /// # Panics
    /// If `x` or `y` does not have length `n`, or the matrix is factored.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        self.assert_assembling("mul_vec");
        assert_eq!(x.len(), self.n, "banded mul_vec: x has the wrong length");
        assert_eq!(y.len(), self.n, "banded mul_vec: y has the wrong length");
        let (b, m) = (self.border, self.n - self.border);
        let (x_band, x_border) = x.split_at(m);
        let (y_band, y_border) = y.split_at_mut(m);
        for (i, yi) in y_band.iter_mut().enumerate() {
            let first = i.saturating_sub(self.kl);
            let last = (i + self.ku).min(m - 1);
            let row = &self.data[self.position(i, first)..=self.position(i, last)];
            *yi = row
                .iter()
                .zip(&x_band[first..=last])
                .map(|(a, x)| a * x)
                .sum();
        }
        if b > 0 {
            // y_a += C·x_b, column by column; y_b = R·x_a + D·x_b.
            if m > 0 {
                for (column, &xk) in self.right.chunks_exact(m).zip(x_border) {
                    for (yi, c) in y_band.iter_mut().zip(column) {
                        *yi += c * xk;
                    }
                }
            }
            for (k, yk) in y_border.iter_mut().enumerate() {
                let r = &self.bottom[k * m..(k + 1) * m];
                let d = &self.corner[k * b..(k + 1) * b];
                *yk = r.iter().zip(x_band).map(|(a, x)| a * x).sum::<f64>()
                    + d.iter().zip(x_border).map(|(a, x)| a * x).sum::<f64>();
            }
        }
    }

    /// `y += A₁·x₁ + A₂·x₂ + …` for `K` matrices of one shape, in one pass
    /// over the rows: each row's `K` products are summed side by side (one
    /// accumulator each, in the order of [`mul_vec`](Self::mul_vec)) and
    /// then added to `y` term by term, without a product vector per matrix
    /// (the residual `M q̈ + D q̇ + G q̇ + K q + K_ref q` is five such terms).
    /// The result is bit for bit that of `mul_vec` of each term added to
    /// `y` in turn: each product keeps its own rounding, so a row whose
    /// stiffness terms cancel (short, stiff elements) does not round the
    /// mass terms at the stiffness's magnitude.
    ///
    /// # Panics
    /// If the matrices differ in shape, a vector does not have length `n`,
    /// or a matrix is factored.
    pub fn add_mul_vecs<const K: usize>(terms: [(&BandedMatrix, &[f64]); K], y: &mut [f64]) {
        let Some((first_matrix, _)) = terms.first() else {
            return;
        };
        let (n, kl, ku, b) = first_matrix.shape();
        for (a, x) in &terms {
            a.assert_assembling("add_mul_vecs");
            first_matrix.assert_same_shape(a, "add_mul_vecs");
            assert_eq!(x.len(), n, "banded add_mul_vecs: x has the wrong length");
        }
        assert_eq!(y.len(), n, "banded add_mul_vecs: y has the wrong length");
        let m = n - b;
        let (y_band, y_border) = y.split_at_mut(m);
        for (i, yi) in y_band.iter_mut().enumerate() {
            let first = i.saturating_sub(kl);
            let last = (i + ku).min(m - 1);
            let start = first_matrix.position(i, first);
            let len = last + 1 - first;
            let rows: [&[f64]; K] = std::array::from_fn(|k| &terms[k].0.data[start..start + len]);
            let xs: [&[f64]; K] = std::array::from_fn(|k| &terms[k].1[first..=last]);
            let mut sums = [0.0; K];
            for j in 0..len {
                for k in 0..K {
                    sums[k] += rows[k][j] * xs[k][j];
                }
            }
            if b > 0 {
                // + C·x_b, column by column.
                for (k, (a, x)) in terms.iter().enumerate() {
                    for (column, &xc) in a.right.chunks_exact(m).zip(&x[m..]) {
                        sums[k] += column[i] * xc;
                    }
                }
            }
            for s in sums {
                *yi += s;
            }
        }
        // The border rows: R·x_a + D·x_b.
        for (k, yk) in y_border.iter_mut().enumerate() {
            for (a, x) in &terms {
                let (x_band, x_border) = x.split_at(m);
                let r = &a.bottom[k * m..(k + 1) * m];
                let d = &a.corner[k * b..(k + 1) * b];
                *yk += r.iter().zip(x_band).map(|(a, x)| a * x).sum::<f64>()
                    + d.iter().zip(x_border).map(|(a, x)| a * x).sum::<f64>();
            }
        }
    }

    /// Factors the matrix in place, without allocating: `P·B = L·U` with
    /// partial pivoting within the band (LAPACK's `dgbtf2`), then, with a
    /// border, `Y = B⁻¹·C` and the LU with partial pivoting of the Schur
    /// complement `S = D − R·Y`. Afterwards [`solve`](Self::solve) can be
    /// called any number of times.
    ///
    /// Rows are never interchanged across the border: a singular B is
    /// reported even if the whole matrix is nonsingular (see the
    /// [module documentation](self)).
    ///
    /// # Errors
    /// [`FactorError::SingularPivot`] if a column has no nonzero pivot (of B
    /// at its index, of S at `n − b + k`), [`FactorError::NonFinitePivot`]
    /// if a pivot is infinite or NaN (any non-finite border entry is
    /// reported at a border index); the matrix is then spoiled until
    /// [`zero`](Self::zero).
    ///
    /// # Panics
    /// If the matrix is not being assembled (already factored, or spoiled).
    pub fn factor(&mut self) -> Result<(), FactorError> {
        self.assert_assembling("factor");
        self.state = State::Spoiled;
        self.factor_band_lu()?;
        if self.border > 0 {
            self.factor_border(State::Lu)?;
        }
        self.state = State::Lu;
        Ok(())
    }

    /// LU of the banded block B in place (`dgbtf2`).
    fn factor_band_lu(&mut self) -> Result<(), FactorError> {
        let (n, kl, w) = (self.n - self.border, self.kl, self.width);
        // The last column that row operations have reached so far: beyond it
        // the rows of U are still zero.
        let mut reach = 0;
        for j in 0..n {
            let below = kl.min(n - 1 - j);
            // Column j, rows j..=j+below, lies at stride w − 1 from (j, j).
            let diagonal = j * w + kl;
            let mut best = 0;
            let mut best_size = self.data[diagonal].abs();
            for q in 1..=below {
                let size = self.data[diagonal + q * (w - 1)].abs();
                if size > best_size {
                    best = q;
                    best_size = size;
                }
            }
            self.pivots[j] = j + best;
            let pivot = self.data[diagonal + best * (w - 1)];
            if pivot == 0.0 {
                return Err(FactorError::SingularPivot { index: j });
            }
            if !pivot.is_finite() {
                return Err(FactorError::NonFinitePivot { index: j });
            }
            reach = reach.max((j + self.ku + best).min(n - 1));
            let length = reach - j + 1;
            if best != 0 {
                // Swap rows j and j+best over the columns j..=reach; the
                // multipliers of earlier steps (columns < j) stay in place,
                // as in LAPACK, and solve applies the interchanges in order.
                let (top, bottom) = self.data.split_at_mut((j + best) * w);
                let from = kl - best;
                top[diagonal..diagonal + length].swap_with_slice(&mut bottom[from..from + length]);
            }
            // Eliminate below the pivot; row j's part right of the diagonal
            // is contiguous, and so is each lower row's.
            let (upper, lower) = self.data.split_at_mut((j + 1) * w);
            let pivot_row = &upper[diagonal + 1..diagonal + length];
            for q in 1..=below {
                let row = &mut lower[(q - 1) * w..q * w];
                let multiplier = row[kl - q] / pivot;
                row[kl - q] = multiplier;
                if multiplier != 0.0 {
                    for (a, &u) in row[kl - q + 1..kl - q + length].iter_mut().zip(pivot_row) {
                        *a -= multiplier * u;
                    }
                }
            }
        }
        Ok(())
    }

    /// Factors a symmetric positive definite matrix in place as `A = L·D·Lᵀ`
    /// (L unit lower triangular, D diagonal), without pivoting or allocating:
    /// with a border, by the LDLᵀ of B, `Y = B⁻¹·Rᵀ` and the LDLᵀ of the
    /// Schur complement `S = D − R·Y` (positive definite when A is). Only the
    /// diagonal and the subdiagonals are read (the band's lower part, the
    /// border rows R and D's lower triangle): the superdiagonals are taken to
    /// be their transpose.
    ///
    /// # Errors
    /// [`FactorError::NotPositiveDefinite`] if a pivot is zero or negative
    /// (of B at its index, of S at `n − b + k`),
    /// [`FactorError::NonFinitePivot`] if one is infinite or NaN; the matrix
    /// is then spoiled until [`zero`](Self::zero).
    ///
    /// # Panics
    /// If `kl != ku`, or the matrix is not being assembled.
    pub fn factor_ldlt(&mut self) -> Result<(), FactorError> {
        self.assert_assembling("factor_ldlt");
        assert_eq!(
            self.kl, self.ku,
            "banded factor_ldlt: a symmetric matrix has kl = ku, here kl = {} and ku = {}",
            self.kl, self.ku
        );
        self.state = State::Spoiled;
        self.factor_band_ldlt()?;
        if self.border > 0 {
            // C is taken to be Rᵀ: column k of C is row k of R.
            self.right.copy_from_slice(&self.bottom);
            self.factor_border(State::Ldlt)?;
        }
        self.state = State::Ldlt;
        Ok(())
    }

    /// LDLᵀ of the banded block B in place.
    fn factor_band_ldlt(&mut self) -> Result<(), FactorError> {
        let (n, k, w) = (self.n - self.border, self.kl, self.width);
        for i in 0..n {
            let first = i.saturating_sub(k);
            let (done, rest) = self.data.split_at_mut(i * w);
            let row = &mut rest[..w];
            // Row i of L·D, overwriting A's row i in place:
            //   (L·D)[i][j] = A[i][j] − Σ_{m<j} (L·D)[i][m] · L[j][m].
            for j in first..i {
                let row_j = &done[j * w..(j + 1) * w];
                let m0 = first.max(j.saturating_sub(k));
                let mut s = row[j + k - i];
                for m in m0..j {
                    s -= row[m + k - i] * row_j[m + k - j];
                }
                row[j + k - i] = s;
            }
            // Then L[i][j] = (L·D)[i][j] / D[j] and D[i] = A[i][i] − Σ L·(L·D).
            let mut d = row[k];
            for j in first..i {
                let scaled = row[j + k - i];
                let l = scaled / done[j * w + k];
                row[j + k - i] = l;
                d -= l * scaled;
            }
            if !d.is_finite() {
                return Err(FactorError::NonFinitePivot { index: i });
            }
            if d <= 0.0 {
                return Err(FactorError::NotPositiveDefinite { index: i });
            }
            row[k] = d;
        }
        Ok(())
    }

    /// The border's part of a factorization, B being factored as `method`
    /// says: `right` becomes Y = B⁻¹·C, `corner` the factors of S = D − R·Y.
    fn factor_border(&mut self, method: State) -> Result<(), FactorError> {
        let (b, m) = (self.border, self.n - self.border);
        if m > 0 {
            // One banded solve per border column (no allocation: `take`
            // leaves an empty vector in place while the band is read).
            let mut right = std::mem::take(&mut self.right);
            for column in right.chunks_exact_mut(m) {
                match method {
                    State::Lu => self.solve_band_lu(column),
                    _ => self.solve_band_ldlt(column),
                }
            }
            self.right = right;
        }
        // S = D − R·Y (for the LDLᵀ, its lower triangle only).
        for k in 0..b {
            let r = &self.bottom[k * m..(k + 1) * m];
            let columns = if method == State::Lu { b } else { k + 1 };
            for l in 0..columns {
                let y = &self.right[l * m..(l + 1) * m];
                let ry: f64 = r.iter().zip(y).map(|(r, y)| r * y).sum();
                self.corner[k * b + l] -= ry;
            }
        }
        match method {
            State::Lu => dense_lu(&mut self.corner, &mut self.corner_pivots, b),
            _ => dense_ldlt(&mut self.corner, b),
        }
        .map_err(|error| match error {
            FactorError::SingularPivot { index } => FactorError::SingularPivot { index: m + index },
            FactorError::NonFinitePivot { index } => {
                FactorError::NonFinitePivot { index: m + index }
            }
            FactorError::NotPositiveDefinite { index } => {
                FactorError::NotPositiveDefinite { index: m + index }
            }
        })
    }

    /// Solves `A·x = rhs` in place (`rhs` becomes `x`) with the factors of
    /// [`factor`](Self::factor) or [`factor_ldlt`](Self::factor_ldlt),
    /// without allocating: one banded solve, and with a border
    /// `x_b = S⁻¹·(r_b − R·B⁻¹·r_a)`, `x_a = B⁻¹·r_a − Y·x_b` in
    /// `O((n − b)·b)` more.
    ///
    /// # Panics
    /// If the matrix is not factored or `rhs` does not have length `n`.
    pub fn solve(&self, rhs: &mut [f64]) {
        assert!(
            self.is_factored(),
            "banded solve: the matrix is {}, not factored",
            self.state
        );
        assert_eq!(rhs.len(), self.n, "banded solve: rhs has the wrong length");
        if self.n == 0 {
            return;
        }
        let (b, m) = (self.border, self.n - self.border);
        let (band, border) = rhs.split_at_mut(m);
        match self.state {
            State::Lu => self.solve_band_lu(band),
            _ => self.solve_band_ldlt(band),
        }
        if b == 0 {
            return;
        }
        // band = B⁻¹·r_a now: border = S⁻¹·(r_b − R·band), band −= Y·border.
        for (k, xk) in border.iter_mut().enumerate() {
            let r = &self.bottom[k * m..(k + 1) * m];
            *xk -= r.iter().zip(band.iter()).map(|(r, z)| r * z).sum::<f64>();
        }
        match self.state {
            State::Lu => dense_lu_solve(&self.corner, &self.corner_pivots, border),
            _ => dense_ldlt_solve(&self.corner, border),
        }
        if m > 0 {
            for (column, &xk) in self.right.chunks_exact(m).zip(border.iter()) {
                for (x, y) in band.iter_mut().zip(column) {
                    *x -= y * xk;
                }
            }
        }
    }

    /// `b ← B⁻¹·b` with B's LU factors; `b` has length `n − border`.
    fn solve_band_lu(&self, b: &mut [f64]) {
        let (n, kl, w) = (b.len(), self.kl, self.width);
        // L: the interchanges and eliminations in the order they were made.
        for j in 0..n {
            let p = self.pivots[j];
            b.swap(j, p);
            let bj = b[j];
            if bj != 0.0 {
                for q in 1..=kl.min(n - 1 - j) {
                    b[j + q] -= self.data[(j + q) * w + kl - q] * bj;
                }
            }
        }
        // U, whose rows reach kl + ku columns right of the diagonal.
        for i in (0..n).rev() {
            let last = (i + kl + self.ku).min(n - 1);
            let row = &self.data[i * w + kl..i * w + kl + (last - i) + 1];
            let mut s = b[i];
            for (u, x) in row[1..].iter().zip(&b[i + 1..=last]) {
                s -= u * x;
            }
            b[i] = s / row[0];
        }
    }

    /// `b ← B⁻¹·b` with B's LDLᵀ factors; `b` has length `n − border`.
    fn solve_band_ldlt(&self, b: &mut [f64]) {
        let (n, k, w) = (b.len(), self.kl, self.width);
        for i in 0..n {
            let first = i.saturating_sub(k);
            let row = &self.data[i * w + first + k - i..i * w + k];
            let mut s = b[i];
            for (l, x) in row.iter().zip(&b[first..i]) {
                s -= l * x;
            }
            b[i] = s;
        }
        for i in 0..n {
            b[i] /= self.data[i * w + k];
        }
        for i in (0..n).rev() {
            let first = i.saturating_sub(k);
            let row = &self.data[i * w + first + k - i..i * w + k];
            let xi = b[i];
            for (x, l) in b[first..i].iter_mut().zip(row) {
                *x -= l * xi;
            }
        }
    }

    fn position(&self, i: usize, j: usize) -> usize {
        i * self.width + j + self.kl - i
    }

    /// Whether `(i, j)`, both below `n − border`, lies inside the band.
    fn band_contains(&self, i: usize, j: usize) -> bool {
        j + self.kl >= i && j <= i + self.ku
    }

    /// Entry `(i, j)` with `i` or `j` in the border (`≥ m = n − border`),
    /// both below `n`.
    fn border_entry(&self, i: usize, j: usize, m: usize) -> f64 {
        if i < m {
            self.right[(j - m) * m + i]
        } else if j < m {
            self.bottom[(i - m) * m + j]
        } else {
            self.corner[(i - m) * self.border + (j - m)]
        }
    }

    /// Adds `value` to entry `(i, j)`, in the band or in the border: the
    /// band inline, the border out of line (touching the border arrays
    /// only), so that the border costs a banded assembly one untaken branch
    /// per entry.
    ///
    /// # Panics
    /// If the matrix does not store `(i, j)`.
    #[inline(always)]
    fn add_entry(&mut self, i: usize, j: usize, value: f64) {
        let m = self.n - self.border;
        if i < m && j < m && self.band_contains(i, j) {
            let p = self.position(i, j);
            self.data[p] += value;
        } else {
            if (i < m && j < m) || i >= self.n || j >= self.n {
                self.outside_the_band(i, j);
            }
            add_to_border(
                (&mut self.right, &mut self.bottom, &mut self.corner),
                (m, self.border),
                (i, j),
                value,
            );
        }
    }

    #[cold]
    #[inline(never)]
    fn outside_the_band(&self, i: usize, j: usize) -> ! {
        panic!(
            "banded matrix: ({i}, {j}) is outside the band of the {n}×{n} matrix \
             with kl = {kl}, ku = {ku} and a border of {b}",
            n = self.n,
            kl = self.kl,
            ku = self.ku,
            b = self.border
        );
    }

    fn assert_assembling(&self, operation: &str) {
        assert!(
            self.state == State::Assembling,
            "banded {operation}: the matrix is {}; call zero() to assemble again",
            self.state
        );
    }

    fn assert_same_shape(&self, other: &BandedMatrix, operation: &str) {
        assert!(
            self.shape() == other.shape(),
            "banded {operation}: shapes differ, (n, kl, ku, border) = {:?} and {:?}",
            self.shape(),
            other.shape()
        );
    }

    fn shape(&self) -> (usize, usize, usize, usize) {
        (self.n, self.kl, self.ku, self.border)
    }
}

/// Adds `value` to the border entry `(i, j)` (`i` or `j` at least `m`, both
/// below `n = m + b`) in the arrays `(C, R, D)`, out of line: a banded assembly does
/// not carry this code in its loop.
#[cold]
#[inline(never)]
fn add_to_border(
    (right, bottom, corner): (&mut [f64], &mut [f64], &mut [f64]),
    (m, b): (usize, usize),
    (i, j): (usize, usize),
    value: f64,
) {
    let entry = if i < m {
        &mut right[(j - m) * m + i]
    } else if j < m {
        &mut bottom[(i - m) * m + j]
    } else {
        &mut corner[(i - m) * b + (j - m)]
    };
    *entry += value;
}

/// LU with partial pivoting (the first largest candidate) of the dense
/// `b × b` row-major matrix `a`, in place; interchanges as in the band (the
/// multipliers stay in place, `pivots[k]` is the row swapped with row `k` at
/// step `k`). Every product is made, zeros included, so that a non-finite
/// entry reaches a pivot candidate. Error indices are from 0 within `a`.
fn dense_lu(a: &mut [f64], pivots: &mut [usize], b: usize) -> Result<(), FactorError> {
    for j in 0..b {
        let mut p = j;
        for r in j..b {
            let candidate = a[r * b + j];
            if !candidate.is_finite() {
                return Err(FactorError::NonFinitePivot { index: j });
            }
            if candidate.abs() > a[p * b + j].abs() {
                p = r;
            }
        }
        pivots[j] = p;
        if a[p * b + j] == 0.0 {
            return Err(FactorError::SingularPivot { index: j });
        }
        if p != j {
            for c in j..b {
                a.swap(j * b + c, p * b + c);
            }
        }
        let pivot = a[j * b + j];
        for r in j + 1..b {
            let l = a[r * b + j] / pivot;
            a[r * b + j] = l;
            for c in j + 1..b {
                let u = a[j * b + c];
                a[r * b + c] -= l * u;
            }
        }
    }
    Ok(())
}

/// `x ← S⁻¹·x` with the factors of [`dense_lu`].
fn dense_lu_solve(lu: &[f64], pivots: &[usize], x: &mut [f64]) {
    let b = x.len();
    for j in 0..b {
        x.swap(j, pivots[j]);
        for r in j + 1..b {
            x[r] -= lu[r * b + j] * x[j];
        }
    }
    for i in (0..b).rev() {
        let mut s = x[i];
        for c in i + 1..b {
            s -= lu[i * b + c] * x[c];
        }
        x[i] = s / lu[i * b + i];
    }
}

/// LDLᵀ of the dense symmetric `b × b` row-major matrix `a` (its lower
/// triangle read), in place: L below the diagonal, D on it. Error indices
/// are from 0 within `a`.
fn dense_ldlt(a: &mut [f64], b: usize) -> Result<(), FactorError> {
    for i in 0..b {
        // (L·D)[i][j] = A[i][j] − Σ_{q<j} (L·D)[i][q]·L[j][q], then L and D.
        for j in 0..i {
            let mut s = a[i * b + j];
            for q in 0..j {
                s -= a[i * b + q] * a[j * b + q];
            }
            a[i * b + j] = s;
        }
        let mut d = a[i * b + i];
        for j in 0..i {
            let scaled = a[i * b + j];
            let l = scaled / a[j * b + j];
            a[i * b + j] = l;
            d -= l * scaled;
        }
        if !d.is_finite() {
            return Err(FactorError::NonFinitePivot { index: i });
        }
        if d <= 0.0 {
            return Err(FactorError::NotPositiveDefinite { index: i });
        }
        a[i * b + i] = d;
    }
    Ok(())
}

/// `x ← S⁻¹·x` with the factors of [`dense_ldlt`].
fn dense_ldlt_solve(ldl: &[f64], x: &mut [f64]) {
    let b = x.len();
    for i in 0..b {
        for j in 0..i {
            x[i] -= ldl[i * b + j] * x[j];
        }
    }
    for i in 0..b {
        x[i] /= ldl[i * b + i];
    }
    for i in (0..b).rev() {
        for j in 0..i {
            x[j] -= ldl[i * b + j] * x[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Small deterministic generator (xorshift64*), so failures reproduce.
    struct Rng(u64);

    impl Rng {
        fn uniform(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            let bits = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
            2.0 * (bits as f64 / (1u64 << 53) as f64) - 1.0
        }
    }

    /// Dense Gaussian elimination with partial pivoting on `[A | b]`, taking
    /// the first largest candidate as pivot, as the banded LU does.
    fn dense_solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Result<Vec<f64>, usize> {
        let n = b.len();
        for j in 0..n {
            let mut p = j;
            for r in j + 1..n {
                if a[r][j].abs() > a[p][j].abs() {
                    p = r;
                }
            }
            if a[p][j] == 0.0 {
                return Err(j);
            }
            a.swap(j, p);
            b.swap(j, p);
            for r in j + 1..n {
                let l = a[r][j] / a[j][j];
                for c in j + 1..n {
                    let u = a[j][c];
                    a[r][c] -= l * u;
                }
                b[r] -= l * b[j];
            }
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for c in i + 1..n {
                s -= a[i][c] * b[c];
            }
            b[i] = s / a[i][i];
        }
        Ok(b)
    }

    fn banded_from(entries: &[Vec<f64>], kl: usize, ku: usize) -> BandedMatrix {
        let n = entries.len();
        let mut m = BandedMatrix::new(n, kl, ku);
        for i in 0..n {
            for j in 0..n {
                if m.in_band(i, j) {
                    m.add(i, j, entries[i][j]);
                } else {
                    assert_eq!(entries[i][j], 0.0, "test matrix not banded");
                }
            }
        }
        m
    }

    fn random_banded(n: usize, kl: usize, ku: usize, rng: &mut Rng) -> Vec<Vec<f64>> {
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        if j + kl >= i && j <= i + ku {
                            rng.uniform()
                        } else {
                            0.0
                        }
                    })
                    .collect()
            })
            .collect()
    }

    fn max_abs(v: &[f64]) -> f64 {
        v.iter().fold(0.0, |m, x| m.max(x.abs()))
    }

    fn assert_solves(a: &[Vec<f64>], x: &[f64], b: &[f64], context: &str) {
        let norm_a = a
            .iter()
            .map(|row| row.iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let residual: Vec<f64> = a
            .iter()
            .zip(b)
            .map(|(row, bi)| row.iter().zip(x).map(|(a, x)| a * x).sum::<f64>() - bi)
            .collect();
        let bound = 1e-12 * (norm_a * max_abs(x) + max_abs(b)) * a.len() as f64;
        assert!(
            max_abs(&residual) <= bound,
            "{context}: residual {} > {bound}",
            max_abs(&residual)
        );
    }

    const SHAPES: [(usize, usize); 9] = [
        (0, 0),
        (1, 0),
        (0, 1),
        (1, 1),
        (2, 3),
        (3, 2),
        (5, 5),
        (7, 7),
        (0, 6),
    ];

    #[test]
    fn lu_matches_dense_elimination_on_random_banded_matrices() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        for n in [1, 2, 3, 5, 10, 37, 100] {
            for (kl, ku) in SHAPES {
                let a = random_banded(n, kl, ku, &mut rng);
                let b: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
                let context = format!("n = {n}, kl = {kl}, ku = {ku}");
                let dense = dense_solve(a.clone(), b.clone()).expect("nonsingular");
                let mut m = banded_from(&a, kl, ku);
                m.factor().unwrap();
                let mut x = b.clone();
                m.solve(&mut x);
                assert_solves(&a, &x, &b, &context);
                let difference: Vec<f64> = x.iter().zip(&dense).map(|(x, d)| x - d).collect();
                assert!(
                    max_abs(&difference) <= 1e-10 * max_abs(&dense),
                    "{context}: differs from dense elimination by {}",
                    max_abs(&difference)
                );
                // Factors are reusable.
                let mut again = b.clone();
                m.solve(&mut again);
                assert_eq!(again, x);
            }
        }
    }

    #[test]
    fn lu_pivots_when_the_diagonal_is_zero() {
        // Zero diagonal, ones beside it: elimination without interchanges
        // would stop at the first pivot.
        let n: usize = 9;
        let a: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        if i.abs_diff(j) == 1 {
                            1.0 + 0.1 * (i + 2 * j) as f64
                        } else {
                            0.0
                        }
                    })
                    .collect()
            })
            .collect();
        // n odd: the tridiagonal matrix with zero diagonal is singular, so
        // make the last diagonal entry nonzero.
        let mut a = a;
        a[n - 1][n - 1] = 2.0;
        let x_true: Vec<f64> = (0..n).map(|i| i as f64 - 3.5).collect();
        let b: Vec<f64> = a
            .iter()
            .map(|row| row.iter().zip(&x_true).map(|(a, x)| a * x).sum())
            .collect();
        let mut m = banded_from(&a, 1, 1);
        m.factor().unwrap();
        assert!(
            m.pivots.iter().enumerate().any(|(j, &p)| p != j),
            "expected row interchanges"
        );
        let mut x = b.clone();
        m.solve(&mut x);
        for (x, t) in x.iter().zip(&x_true) {
            assert!((x - t).abs() < 1e-13, "{x} vs {t}");
        }
    }

    #[test]
    fn zero_column_is_reported_at_its_index() {
        let mut rng = Rng(7);
        let mut a = random_banded(8, 2, 2, &mut rng);
        for row in a.iter_mut() {
            row[3] = 0.0;
        }
        let mut m = banded_from(&a, 2, 2);
        assert_eq!(m.factor(), Err(FactorError::SingularPivot { index: 3 }));
        assert!(!m.is_factored());
        let error = FactorError::SingularPivot { index: 3 }.to_string();
        assert!(
            error.contains("unknown 3") && error.contains("singular"),
            "{error}"
        );
    }

    #[test]
    fn singular_trailing_block_is_reported_at_its_last_unknown() {
        // Block diagonal: a nonsingular 4×4 block, then [[1, 2], [2, 4]].
        let mut m = BandedMatrix::new(6, 1, 1);
        for i in 0..4 {
            m.add(i, i, 3.0);
            if i + 1 < 4 {
                m.add(i, i + 1, 1.0);
                m.add(i + 1, i, -1.0);
            }
        }
        m.add_block(&[Some(4), Some(5)], &[1.0, 2.0, 2.0, 4.0]);
        assert_eq!(m.factor(), Err(FactorError::SingularPivot { index: 5 }));
    }

    #[test]
    fn zero_matrix_is_singular_at_the_first_unknown() {
        let mut m = BandedMatrix::new(4, 1, 2);
        assert_eq!(m.factor(), Err(FactorError::SingularPivot { index: 0 }));
    }

    #[test]
    fn nan_entry_is_reported_as_non_finite_pivot() {
        let mut m = BandedMatrix::new(3, 1, 1);
        for i in 0..3 {
            m.add(i, i, 1.0);
        }
        m.add(1, 1, f64::NAN);
        assert_eq!(m.factor(), Err(FactorError::NonFinitePivot { index: 1 }));
    }

    #[test]
    fn zero_returns_a_spoiled_or_factored_matrix_to_assembly() {
        let mut m = BandedMatrix::new(3, 1, 1);
        assert!(m.factor().is_err());
        m.zero();
        for i in 0..3 {
            m.add(i, i, 2.0);
        }
        m.factor().unwrap();
        assert!(m.is_factored());
        let mut x = vec![2.0, 4.0, 6.0];
        m.solve(&mut x);
        assert_eq!(x, vec![1.0, 2.0, 3.0]);
        m.zero();
        assert_eq!(m.get(1, 1), 0.0);
    }

    #[test]
    fn mul_vec_and_get_match_the_dense_matrix() {
        let mut rng = Rng(11);
        for (kl, ku) in SHAPES {
            let n = 13;
            let a = random_banded(n, kl, ku, &mut rng);
            let m = banded_from(&a, kl, ku);
            let x: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
            let mut y = vec![f64::NAN; n];
            m.mul_vec(&x, &mut y);
            for i in 0..n {
                let expected: f64 = (0..n).map(|j| a[i][j] * x[j]).sum();
                assert!((y[i] - expected).abs() < 1e-14, "row {i}");
                for j in 0..n {
                    assert_eq!(m.get(i, j), a[i][j]);
                }
            }
        }
    }

    /// The one-pass sum of products against `mul_vec` of each term added
    /// in turn, bit for bit, on band-only and bordered matrices of every
    /// test shape.
    #[test]
    fn add_mul_vecs_is_the_sum_of_the_products() {
        let mut rng = Rng(23);
        for (kl, ku) in SHAPES {
            for border in [0, 2] {
                let n = 13;
                let matrices: Vec<BandedMatrix> = (0..3)
                    .map(|_| {
                        let a = random_bordered(n, kl, ku, border, Diagonal::Random, &mut rng);
                        bordered_from(&a, kl, ku, border)
                    })
                    .collect();
                let xs: Vec<Vec<f64>> = (0..3)
                    .map(|_| (0..n).map(|_| rng.uniform()).collect())
                    .collect();
                let y0: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
                let mut expected = y0.clone();
                let mut product = vec![0.0; n];
                for (a, x) in matrices.iter().zip(&xs) {
                    a.mul_vec(x, &mut product);
                    expected.iter_mut().zip(&product).for_each(|(e, p)| *e += p);
                }
                let mut y = y0.clone();
                BandedMatrix::add_mul_vecs(
                    [
                        (&matrices[0], &xs[0][..]),
                        (&matrices[1], &xs[1][..]),
                        (&matrices[2], &xs[2][..]),
                    ],
                    &mut y,
                );
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(&y),
                    bits(&expected),
                    "kl {kl}, ku {ku}, border {border}"
                );
                assert!(y.iter().zip(&y0).all(|(y, y0)| y != y0));
            }
        }
    }

    #[test]
    #[should_panic(expected = "shapes differ")]
    fn add_mul_vecs_refuses_matrices_of_different_shapes() {
        let (a, b) = (BandedMatrix::new(5, 1, 1), BandedMatrix::new(5, 2, 1));
        let (x, mut y) = (vec![1.0; 5], vec![0.0; 5]);
        BandedMatrix::add_mul_vecs([(&a, &x[..]), (&b, &x[..])], &mut y);
    }

    #[test]
    fn add_block_skips_clamped_unknowns() {
        // A 2-node beam element with (v, v_x) per node, the first node clamped.
        let block: Vec<f64> = (0..16).map(|k| k as f64).collect();
        let mut m = BandedMatrix::new(4, 3, 3);
        m.add_block(&[None, None, Some(0), Some(1)], &block);
        m.add_scaled_block(&[Some(0), Some(1), Some(2), Some(3)], 2.0, &block);
        assert_eq!(m.get(0, 0), 10.0 + 0.0);
        assert_eq!(m.get(0, 1), 11.0 + 2.0);
        assert_eq!(m.get(1, 0), 14.0 + 8.0);
        assert_eq!(m.get(1, 1), 15.0 + 10.0);
        assert_eq!(m.get(3, 2), 2.0 * 14.0);
        assert_eq!(m.get(0, 3), 2.0 * 3.0);
    }

    #[test]
    fn copy_from_and_add_scaled_combine_matrices() {
        let mut rng = Rng(5);
        let a = random_banded(6, 2, 1, &mut rng);
        let b = random_banded(6, 2, 1, &mut rng);
        let (ma, mb) = (banded_from(&a, 2, 1), banded_from(&b, 2, 1));
        let mut sum = BandedMatrix::new(6, 2, 1);
        sum.copy_from(&ma);
        sum.add_scaled(-3.0, &mb);
        for i in 0..6 {
            for j in 0..6 {
                assert_eq!(sum.get(i, j), a[i][j] + -3.0 * b[i][j]);
            }
        }
    }

    #[test]
    #[should_panic(expected = "(0, 2) is outside the band")]
    fn entry_outside_the_band_panics() {
        BandedMatrix::new(4, 1, 1).add(0, 2, 1.0);
    }

    #[test]
    #[should_panic(expected = "not factored")]
    fn solve_before_factor_panics() {
        BandedMatrix::new(2, 0, 0).solve(&mut [1.0, 2.0]);
    }

    #[test]
    #[should_panic(expected = "LU-factored")]
    fn add_after_factor_panics() {
        let mut m = BandedMatrix::new(1, 0, 0);
        m.add(0, 0, 1.0);
        m.factor().unwrap();
        m.add(0, 0, 1.0);
    }

    #[test]
    fn empty_matrix_factors_and_solves() {
        let mut m = BandedMatrix::new(0, 2, 2);
        m.factor().unwrap();
        m.solve(&mut []);
        m.zero();
        m.factor_ldlt().unwrap();
        m.solve(&mut []);
    }

    /// `L·Lᵀ` of a random lower band with a dominant positive diagonal.
    fn random_spd(n: usize, k: usize, rng: &mut Rng) -> Vec<Vec<f64>> {
        let mut l = random_banded(n, k, 0, rng);
        for (i, row) in l.iter_mut().enumerate() {
            row[i] = 1.0 + row[i].abs();
        }
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| (0..n).map(|m| l[i][m] * l[j][m]).sum())
                    .collect()
            })
            .collect()
    }

    #[test]
    fn ldlt_solves_symmetric_positive_definite_matrices_like_lu() {
        let mut rng = Rng(3);
        for n in [1, 2, 7, 40] {
            for k in [0, 1, 3, 7] {
                let a = random_spd(n, k, &mut rng);
                let b: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
                let context = format!("n = {n}, k = {k}");
                let mut ldlt = banded_from(&a, k, k);
                let mut lu = ldlt.clone();
                ldlt.factor_ldlt().unwrap();
                lu.factor().unwrap();
                let (mut x, mut y) = (b.clone(), b.clone());
                ldlt.solve(&mut x);
                lu.solve(&mut y);
                assert_solves(&a, &x, &b, &context);
                for (x, y) in x.iter().zip(&y) {
                    assert!((x - y).abs() <= 1e-10 * (1.0 + y.abs()), "{context}");
                }
            }
        }
    }

    #[test]
    fn ldlt_reports_the_first_non_positive_pivot() {
        let mut m = BandedMatrix::new(5, 1, 1);
        for (i, d) in [2.0, 3.0, -1.0, 4.0, 5.0].into_iter().enumerate() {
            m.add(i, i, d);
        }
        assert_eq!(
            m.factor_ldlt(),
            Err(FactorError::NotPositiveDefinite { index: 2 })
        );
        // [[1, 2], [2, 1]] is symmetric but indefinite: the second pivot is −3.
        let mut m = BandedMatrix::new(2, 1, 1);
        m.add_block(&[Some(0), Some(1)], &[1.0, 2.0, 2.0, 1.0]);
        assert_eq!(
            m.factor_ldlt(),
            Err(FactorError::NotPositiveDefinite { index: 1 })
        );
    }

    /// The matrix `entries` with its last `border` unknowns as the border.
    fn bordered_from(entries: &[Vec<f64>], kl: usize, ku: usize, border: usize) -> BandedMatrix {
        let n = entries.len();
        let mut m = BandedMatrix::with_border(n, kl, ku, border);
        for i in 0..n {
            for j in 0..n {
                if m.in_band(i, j) {
                    m.add(i, j, entries[i][j]);
                } else {
                    assert_eq!(entries[i][j], 0.0, "test matrix not banded");
                }
            }
        }
        m
    }

    /// How the diagonal of a random banded block is made.
    #[derive(Clone, Copy, Debug)]
    enum Diagonal {
        /// As the other entries.
        Random,
        /// Dominant: elimination needs no row interchange.
        Dominant,
        /// A thousand times smaller than the others: elimination
        /// interchanges rows wherever it can.
        Weak,
    }

    /// A random `n × n` matrix banded (kl, ku) in its first `n − border`
    /// unknowns, dense in the last `border` rows and columns.
    fn random_bordered(
        n: usize,
        kl: usize,
        ku: usize,
        border: usize,
        diagonal: Diagonal,
        rng: &mut Rng,
    ) -> Vec<Vec<f64>> {
        let m = n - border;
        let mut a = random_banded(n, kl, ku, rng);
        for i in 0..n {
            for j in 0..n {
                if i >= m || j >= m {
                    a[i][j] = rng.uniform();
                } else if i == j {
                    match diagonal {
                        Diagonal::Random => {}
                        Diagonal::Dominant => a[i][i] = (kl + ku + border + 1) as f64 + 1.0,
                        Diagonal::Weak => a[i][i] *= 1e-3,
                    }
                }
            }
        }
        a
    }

    fn assert_close(x: &[f64], expected: &[f64], tolerance: f64, context: &str) {
        let difference: Vec<f64> = x.iter().zip(expected).map(|(x, e)| x - e).collect();
        assert!(
            max_abs(&difference) <= tolerance * max_abs(expected),
            "{context}: differs from dense elimination by {}",
            max_abs(&difference)
        );
    }

    #[test]
    fn bordered_lu_matches_dense_elimination() {
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        for border in 1..=3 {
            for n in [1, 2, 3, 4, 6, 10, 37, 100, 400] {
                if border > n {
                    continue;
                }
                for (kl, ku) in SHAPES {
                    for diagonal in [Diagonal::Random, Diagonal::Dominant, Diagonal::Weak] {
                        let m = n - border;
                        // A weak diagonal keeps B well conditioned only if
                        // the band has room for a permutation off the
                        // diagonal (a swap of neighbours, or a 3-cycle);
                        // otherwise B itself is nearly singular, which the
                        // Schur scheme does not cure (see the module
                        // documentation).
                        let room = kl >= 1 && ku >= 1 && (kl + ku >= 3 || m % 2 == 0);
                        if matches!(diagonal, Diagonal::Weak) && !(room && m >= 2) {
                            continue;
                        }
                        // Random band entries make B (and A) ill conditioned
                        // as they grow, exponentially so for a triangular B
                        // (no subdiagonals).
                        if matches!(diagonal, Diagonal::Random) && (n > 100 || kl == 0 && m > 3) {
                            continue;
                        }
                        let context =
                            format!("n = {n}, kl = {kl}, ku = {ku}, b = {border}, {diagonal:?}");
                        let a = random_bordered(n, kl, ku, border, diagonal, &mut rng);
                        let b: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
                        let dense = dense_solve(a.clone(), b.clone()).expect("nonsingular");
                        let mut m = bordered_from(&a, kl, ku, border);
                        assert_eq!(m.border(), border);
                        m.factor().unwrap();
                        let interchanges = m.pivots.iter().enumerate().any(|(j, &p)| p != j);
                        match diagonal {
                            Diagonal::Dominant => assert!(!interchanges, "{context}"),
                            Diagonal::Weak => assert!(interchanges, "{context}"),
                            _ => {}
                        }
                        let mut x = b.clone();
                        m.solve(&mut x);
                        assert_solves(&a, &x, &b, &context);
                        // Random band entries (Random, Weak) condition
                        // large matrices worse: a forward error of 1e-6 at
                        // n = 400 means a condition number near 1e10.
                        let tolerance = match diagonal {
                            Diagonal::Weak if n > 100 => 1e-6,
                            _ => 1e-9,
                        };
                        assert_close(&x, &dense, tolerance, &context);
                        // Factors are reusable.
                        let mut again = b.clone();
                        m.solve(&mut again);
                        assert_eq!(again, x);
                    }
                }
            }
        }
    }

    /// `L·Lᵀ` of a random lower band with dense last `border` rows and a
    /// dominant positive diagonal: symmetric positive definite, banded with
    /// a border.
    fn random_bordered_spd(n: usize, k: usize, border: usize, rng: &mut Rng) -> Vec<Vec<f64>> {
        let mut l = random_banded(n, k, 0, rng);
        for (i, row) in l.iter_mut().enumerate() {
            if i >= n - border {
                for value in row[..i].iter_mut() {
                    *value = rng.uniform();
                }
            }
            row[i] = 1.0 + row[i].abs();
        }
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| (0..n).map(|m| l[i][m] * l[j][m]).sum())
                    .collect()
            })
            .collect()
    }

    #[test]
    fn bordered_ldlt_solves_symmetric_positive_definite_matrices_like_lu() {
        let mut rng = Rng(17);
        for border in 1..=3 {
            for n in [1, 2, 3, 7, 40, 200] {
                if border > n {
                    continue;
                }
                for k in [0, 1, 3, 7] {
                    let a = random_bordered_spd(n, k, border, &mut rng);
                    let b: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
                    let context = format!("n = {n}, k = {k}, b = {border}");
                    let dense = dense_solve(a.clone(), b.clone()).expect("nonsingular");
                    let mut ldlt = bordered_from(&a, k, k, border);
                    let mut lu = ldlt.clone();
                    // The LDLᵀ reads the lower part only: C and D's upper
                    // triangle are taken to be the transpose of R and of D's
                    // lower triangle.
                    if n > 1 {
                        ldlt.add(0, n - 1, 1e3);
                    }
                    ldlt.factor_ldlt().unwrap();
                    lu.factor().unwrap();
                    let (mut x, mut y) = (b.clone(), b.clone());
                    ldlt.solve(&mut x);
                    lu.solve(&mut y);
                    assert_solves(&a, &x, &b, &context);
                    assert_close(&x, &dense, 1e-10, &context);
                    for (x, y) in x.iter().zip(&y) {
                        assert!((x - y).abs() <= 1e-10 * (1.0 + y.abs()), "{context}");
                    }
                }
            }
        }
    }

    #[test]
    fn bordered_mul_vec_get_and_in_band_match_the_dense_matrix() {
        let mut rng = Rng(23);
        for border in 0..=3 {
            for (kl, ku) in SHAPES {
                let n = 13;
                let a = random_bordered(n, kl, ku, border, Diagonal::Random, &mut rng);
                let m = bordered_from(&a, kl, ku, border);
                let x: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
                let mut y = vec![f64::NAN; n];
                m.mul_vec(&x, &mut y);
                for i in 0..n {
                    let expected: f64 = (0..n).map(|j| a[i][j] * x[j]).sum();
                    assert!((y[i] - expected).abs() < 1e-14, "row {i}");
                    for j in 0..n {
                        assert_eq!(m.get(i, j), a[i][j]);
                        let band = j + kl >= i && j <= i + ku;
                        assert_eq!(m.in_band(i, j), band || i.max(j) >= n - border);
                    }
                }
                assert!(!m.in_band(n, 0) && !m.in_band(0, n));
            }
        }
        // Only a border: a dense matrix.
        let a = random_bordered(3, 0, 0, 3, Diagonal::Random, &mut rng);
        let m = bordered_from(&a, 0, 0, 3);
        let mut y = [0.0; 3];
        m.mul_vec(&[1.0, 0.0, 0.0], &mut y);
        assert_eq!(y, [a[0][0], a[1][0], a[2][0]]);
    }

    #[test]
    fn add_block_routes_band_and_border_entries() {
        // Unknowns 0..=5 banded (kl = ku = 1), 6 and 7 the border; the block
        // couples the band unknowns 2 and 3, a clamped one and both border
        // unknowns.
        let dofs = [Some(2), None, Some(7), Some(3), Some(6)];
        let block: Vec<f64> = (0..25).map(|k| 1.0 + k as f64).collect();
        let mut m = BandedMatrix::with_border(8, 1, 1, 2);
        m.add_block(&dofs, &block);
        m.add_scaled_block(&dofs, -0.5, &block);
        let mut expected = vec![vec![0.0; 8]; 8];
        for (r, &i) in dofs.iter().enumerate() {
            for (c, &j) in dofs.iter().enumerate() {
                if let (Some(i), Some(j)) = (i, j) {
                    expected[i][j] += 0.5 * block[r * 5 + c];
                }
            }
        }
        for i in 0..8 {
            for j in 0..8 {
                assert_eq!(m.get(i, j), expected[i][j], "({i}, {j})");
            }
        }
        assert_eq!(m.get(7, 2), 0.5 * 11.0);
        assert_eq!(m.get(2, 6), 0.5 * 5.0);
        assert_eq!(m.get(6, 7), 0.5 * 23.0);
        assert_eq!(m.get(3, 2), 0.5 * 16.0);
        // Outside the band within the banded block, add_block still panics.
        let mut m = BandedMatrix::with_border(8, 1, 1, 2);
        let result = std::panic::catch_unwind(move || {
            m.add_block(&[Some(0), Some(2), Some(7)], &[1.0; 9]);
        });
        let message = *result.unwrap_err().downcast::<String>().unwrap();
        assert!(message.contains("(0, 2) is outside the band"), "{message}");
    }

    #[test]
    #[should_panic(expected = "(1, 3) is outside the band")]
    fn band_entry_outside_the_band_panics_with_a_border() {
        let mut m = BandedMatrix::with_border(5, 1, 1, 1);
        m.add(1, 4, 1.0);
        m.add(4, 1, 1.0);
        m.add(1, 3, 1.0);
    }

    #[test]
    #[should_panic(expected = "(5, 0) is outside the band")]
    fn entry_outside_a_bordered_matrix_panics() {
        BandedMatrix::with_border(5, 1, 1, 2).add(5, 0, 1.0);
    }

    #[test]
    #[should_panic(expected = "a border of 3 in a 2×2 matrix")]
    fn border_larger_than_the_matrix_panics() {
        BandedMatrix::with_border(2, 1, 1, 3);
    }

    #[test]
    fn copy_from_add_scaled_and_zero_include_the_border() {
        let mut rng = Rng(29);
        let a = random_bordered(7, 2, 1, 2, Diagonal::Random, &mut rng);
        let b = random_bordered(7, 2, 1, 2, Diagonal::Random, &mut rng);
        let (ma, mb) = (bordered_from(&a, 2, 1, 2), bordered_from(&b, 2, 1, 2));
        let mut sum = BandedMatrix::with_border(7, 2, 1, 2);
        sum.copy_from(&ma);
        sum.add_scaled(-3.0, &mb);
        for i in 0..7 {
            for j in 0..7 {
                assert_eq!(sum.get(i, j), a[i][j] + -3.0 * b[i][j]);
            }
        }
        // A factored copy solves as the original does.
        let mut factored = ma.clone();
        factored.factor().unwrap();
        sum.copy_from(&factored);
        let (mut x, mut y) = (vec![1.0; 7], vec![1.0; 7]);
        factored.solve(&mut x);
        sum.solve(&mut y);
        assert_eq!(x, y);
        sum.zero();
        for i in 0..7 {
            for j in 0..7 {
                assert_eq!(sum.get(i, j), 0.0);
            }
        }
        let shapes = std::panic::catch_unwind(|| {
            BandedMatrix::with_border(7, 2, 1, 1).copy_from(&ma);
        });
        assert!(shapes.is_err(), "a different border is a different shape");
    }

    #[test]
    fn border_zero_is_the_plain_banded_matrix() {
        let mut rng = Rng(31);
        for (kl, ku) in SHAPES {
            let n = 20;
            let a = random_banded(n, kl, ku, &mut rng);
            let b: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
            let mut plain = banded_from(&a, kl, ku);
            let mut bordered = bordered_from(&a, kl, ku, 0);
            assert_eq!(bordered.border(), 0);
            assert_eq!(format!("{plain:?}"), format!("{bordered:?}"));
            plain.factor().unwrap();
            bordered.factor().unwrap();
            assert_eq!(format!("{plain:?}"), format!("{bordered:?}"));
            let (mut x, mut y) = (b.clone(), b.clone());
            plain.solve(&mut x);
            bordered.solve(&mut y);
            assert_eq!(x, y);
        }
    }

    #[test]
    fn singular_schur_complement_is_reported_at_its_border_unknown() {
        // B = 2·I, C and R ones, D = m/2: S = D − R·B⁻¹·C = 0 exactly.
        let (n, m) = (9, 8);
        let mut a = BandedMatrix::with_border(n, 1, 1, 1);
        for i in 0..m {
            a.add(i, i, 2.0);
            a.add(i, m, 1.0);
            a.add(m, i, 1.0);
        }
        a.add(m, m, m as f64 / 2.0);
        let mut ldlt = a.clone();
        assert_eq!(a.factor(), Err(FactorError::SingularPivot { index: m }));
        assert!(!a.is_factored());
        assert_eq!(
            ldlt.factor_ldlt(),
            Err(FactorError::NotPositiveDefinite { index: m })
        );
        // Two equal border rows: S has two equal rows, the second pivot of
        // its LU vanishes.
        let mut rng = Rng(37);
        let mut entries = random_bordered(12, 2, 2, 2, Diagonal::Dominant, &mut rng);
        entries[11] = entries[10].clone();
        let mut a = bordered_from(&entries, 2, 2, 2);
        assert_eq!(a.factor(), Err(FactorError::SingularPivot { index: 11 }));
        // A zero border column: S's first column is zero.
        let mut entries = random_bordered(12, 2, 2, 2, Diagonal::Dominant, &mut rng);
        for row in entries.iter_mut() {
            row[10] = 0.0;
        }
        let mut a = bordered_from(&entries, 2, 2, 2);
        assert_eq!(a.factor(), Err(FactorError::SingularPivot { index: 10 }));
    }

    #[test]
    fn ldlt_reports_a_non_positive_schur_complement_at_its_border_unknown() {
        // B = I, R = (2, 0, …), D = 1: S = 1 − 4 = −3.
        let mut a = BandedMatrix::with_border(4, 1, 1, 1);
        for i in 0..4 {
            a.add(i, i, 1.0);
        }
        a.add(3, 0, 2.0);
        assert_eq!(
            a.factor_ldlt(),
            Err(FactorError::NotPositiveDefinite { index: 3 })
        );
        // With a border of two, the second Schur pivot.
        let mut a = BandedMatrix::with_border(4, 1, 1, 2);
        a.add_block(
            &[Some(0), Some(1), Some(2), Some(3)],
            &[
                4.0, 1.0, 1.0, 0.0, //
                1.0, 4.0, 0.0, 1.0, //
                1.0, 0.0, 2.0, 3.0, //
                0.0, 1.0, 3.0, 2.0,
            ],
        );
        assert_eq!(
            a.factor_ldlt(),
            Err(FactorError::NotPositiveDefinite { index: 3 })
        );
    }

    #[test]
    fn singular_banded_block_is_reported_even_if_the_matrix_is_not() {
        // [[0, 1], [1, 0]] is nonsingular, but its banded block [0] is not:
        // pivoting does not cross the border.
        let mut a = BandedMatrix::with_border(2, 0, 0, 1);
        a.add(0, 1, 1.0);
        a.add(1, 0, 1.0);
        assert_eq!(a.factor(), Err(FactorError::SingularPivot { index: 0 }));
    }

    #[test]
    fn non_finite_border_entries_are_reported_at_a_border_index() {
        let mut rng = Rng(41);
        let n = 10;
        let entries = random_bordered(n, 2, 2, 1, Diagonal::Dominant, &mut rng);
        // A non-finite entry of C, of R or of D: S is not finite.
        for (i, j, value) in [
            (3, 9, f64::NAN),
            (9, 0, f64::INFINITY),
            (9, 9, f64::NEG_INFINITY),
        ] {
            let mut a = bordered_from(&entries, 2, 2, 1);
            a.add(i, j, value);
            let mut ldlt = a.clone();
            assert_eq!(
                a.factor(),
                Err(FactorError::NonFinitePivot { index: 9 }),
                "({i}, {j})"
            );
            if i >= j {
                assert_eq!(
                    ldlt.factor_ldlt(),
                    Err(FactorError::NonFinitePivot { index: 9 }),
                    "({i}, {j})"
                );
            }
        }
        // Two border unknowns: NaN at the last diagonal entry reaches only
        // the last pivot; an infinite R entry of the last row spoils S's
        // whole last row, so the first border pivot's column.
        let entries = random_bordered(n, 1, 2, 2, Diagonal::Dominant, &mut rng);
        let mut a = bordered_from(&entries, 1, 2, 2);
        a.add(9, 9, f64::NAN);
        assert_eq!(a.factor(), Err(FactorError::NonFinitePivot { index: 9 }));
        let mut a = bordered_from(&entries, 1, 2, 2);
        a.add(9, 4, f64::INFINITY);
        assert_eq!(a.factor(), Err(FactorError::NonFinitePivot { index: 8 }));
        // A NaN in U's part of S (above the diagonal) still reaches a pivot.
        let mut a = bordered_from(&entries, 1, 2, 2);
        a.add(8, 9, f64::NAN);
        assert_eq!(a.factor(), Err(FactorError::NonFinitePivot { index: 9 }));
        // A non-finite entry of the banded block is reported there, as
        // without a border.
        let mut a = bordered_from(&entries, 1, 2, 2);
        a.add(4, 4, f64::NAN);
        assert_eq!(a.factor(), Err(FactorError::NonFinitePivot { index: 4 }));
    }

    /// The bordered LU's operations done densely: B⁻¹ by [`dense_solve`]
    /// (which makes the banded LU's operations), then the Schur complement in
    /// the order of the banded code. Errors at the unknown of the whole
    /// matrix.
    fn dense_schur_solve(a: &[Vec<f64>], rhs: &[f64], border: usize) -> Result<Vec<f64>, usize> {
        let n = rhs.len();
        let m = n - border;
        let block: Vec<Vec<f64>> = a[..m].iter().map(|row| row[..m].to_vec()).collect();
        let z = dense_solve(block.clone(), rhs[..m].to_vec())?;
        let y: Vec<Vec<f64>> = (0..border)
            .map(|k| dense_solve(block.clone(), (0..m).map(|i| a[i][m + k]).collect()))
            .collect::<Result<_, _>>()?;
        let s: Vec<Vec<f64>> = (0..border)
            .map(|k| {
                (0..border)
                    .map(|l| {
                        let ry: f64 = a[m + k][..m].iter().zip(&y[l]).map(|(r, y)| r * y).sum();
                        a[m + k][m + l] - ry
                    })
                    .collect()
            })
            .collect();
        let r_b: Vec<f64> = (0..border)
            .map(|k| {
                let rz: f64 = a[m + k][..m].iter().zip(&z).map(|(r, z)| r * z).sum();
                rhs[m + k] - rz
            })
            .collect();
        let x_b = dense_solve(s, r_b).map_err(|k| m + k)?;
        let mut x = z;
        for (k, &xk) in x_b.iter().enumerate() {
            for (x, y) in x.iter_mut().zip(&y[k]) {
                *x -= y * xk;
            }
        }
        x.extend(x_b);
        Ok(x)
    }

    /// Entries that are often exactly zero, so that zero pivots, row
    /// interchanges and exactly singular matrices all occur.
    fn entry() -> impl Strategy<Value = f64> {
        prop_oneof![2 => Just(0.0), 1 => Just(1.0), 5 => -1.0..1.0f64]
    }

    fn banded_case() -> impl Strategy<Value = (usize, usize, Vec<Vec<f64>>, Vec<f64>)> {
        (1usize..24, 0usize..5, 0usize..5).prop_flat_map(|(n, kl, ku)| {
            (
                Just(kl),
                Just(ku),
                proptest::collection::vec(proptest::collection::vec(entry(), n), n),
                proptest::collection::vec(-1.0..1.0f64, n),
            )
        })
    }

    fn bordered_case() -> impl Strategy<Value = (usize, usize, usize, Vec<Vec<f64>>, Vec<f64>)> {
        (1usize..24, 0usize..5, 0usize..5).prop_flat_map(|(n, kl, ku)| {
            (
                Just(kl),
                Just(ku),
                0..=n.min(3),
                proptest::collection::vec(proptest::collection::vec(entry(), n), n),
                proptest::collection::vec(-1.0..1.0f64, n),
            )
        })
    }

    proptest! {
        /// The banded LU makes the dense elimination's operations minus the
        /// ones on zeros outside the band, so it fails at the same unknown or
        /// gives the same solution.
        #[test]
        fn lu_agrees_with_dense_elimination((kl, ku, full, b) in banded_case()) {
            let n = b.len();
            let a: Vec<Vec<f64>> = (0..n)
                .map(|i| (0..n)
                    .map(|j| if j + kl >= i && j <= i + ku { full[i][j] } else { 0.0 })
                    .collect())
                .collect();
            let mut m = banded_from(&a, kl, ku);
            let dense = dense_solve(a.clone(), b.clone());
            match (m.factor(), dense) {
                (Ok(()), Ok(expected)) => {
                    let mut x = b.clone();
                    m.solve(&mut x);
                    for (x, e) in x.iter().zip(&expected) {
                        prop_assert!((x - e).abs() <= 1e-12 * (1.0 + e.abs()), "{x} vs {e}");
                    }
                }
                (Err(FactorError::SingularPivot { index }), Err(dense_index)) => {
                    prop_assert_eq!(index, dense_index);
                }
                (banded, dense) => {
                    prop_assert!(false, "banded {banded:?} but dense {dense:?}");
                }
            }
        }
        /// With a border, the banded LU and the Schur complement make the
        /// operations of the same scheme done densely (B by dense
        /// elimination), so they fail at the same unknown or give the same
        /// solution; and the product with the matrix is the dense one.
        #[test]
        fn bordered_lu_agrees_with_the_dense_schur_scheme(
            (kl, ku, border, full, b) in bordered_case()
        ) {
            let n = b.len();
            let m = n - border;
            let a: Vec<Vec<f64>> = (0..n)
                .map(|i| (0..n)
                    .map(|j| {
                        let band = j + kl >= i && j <= i + ku;
                        if band || i >= m || j >= m { full[i][j] } else { 0.0 }
                    })
                    .collect())
                .collect();
            let mut matrix = bordered_from(&a, kl, ku, border);
            let mut y = vec![0.0; n];
            matrix.mul_vec(&b, &mut y);
            let product: Vec<f64> = a.iter().map(|row| row.iter().zip(&b).map(|(a, b)| a * b).sum()).collect();
            for (y, p) in y.iter().zip(&product) {
                prop_assert!((y - p).abs() <= 1e-14 * (1.0 + p.abs()));
            }
            let dense = dense_schur_solve(&a, &b, border);
            match (matrix.factor(), dense) {
                (Ok(()), Ok(expected)) => {
                    let mut x = b.clone();
                    matrix.solve(&mut x);
                    for (x, e) in x.iter().zip(&expected) {
                        prop_assert!((x - e).abs() <= 1e-12 * (1.0 + e.abs()), "{x} vs {e}");
                    }
                }
                (Err(FactorError::SingularPivot { index }), Err(dense_index)) => {
                    prop_assert_eq!(index, dense_index);
                }
                (banded, dense) => {
                    prop_assert!(false, "banded {banded:?} but dense {dense:?}");
                }
            }
        }
    }
}
