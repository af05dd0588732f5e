//! Lanes of several elements: one value per element, laid out side by side
//! (structure of arrays), so that a kernel written once for [`Lanes`]
//! evaluates L elements in one call and the compiler packs the lanes into
//! SIMD registers (SSE2 holds two `f64`, AVX two registers' worth more).
//! Every operation acts lane by lane, in the order the scalar kernel does,
//! so lane j of a lane kernel's output is the scalar kernel's output for
//! element j, bit for bit.

use core::ops::{Add, AddAssign, Mul, Neg, Sub};

/// One `f64` per element of a batch of `L` elements.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lanes<const L: usize>(pub [f64; L]);

impl<const L: usize> Lanes<L> {
    /// Zero in every lane.
    pub const ZERO: Self = Lanes([0.0; L]);
    /// `x` in every lane.
    #[inline(always)]
    pub fn splat(x: f64) -> Self {
        Lanes([x; L])
    }
}

impl<const L: usize> Default for Lanes<L> {
    fn default() -> Self {
        Self::ZERO
    }
}

impl<const L: usize> Add for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn add(mut self, o: Self) -> Self {
        for i in 0..L {
            self.0[i] += o.0[i];
        }
        self
    }
}

impl<const L: usize> Sub for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn sub(mut self, o: Self) -> Self {
        for i in 0..L {
            self.0[i] -= o.0[i];
        }
        self
    }
}

impl<const L: usize> Mul for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn mul(mut self, o: Self) -> Self {
        for i in 0..L {
            self.0[i] *= o.0[i];
        }
        self
    }
}

impl<const L: usize> Mul<Lanes<L>> for f64 {
    type Output = Lanes<L>;
    #[inline(always)]
    fn mul(self, mut o: Lanes<L>) -> Lanes<L> {
        for i in 0..L {
            o.0[i] *= self;
        }
        o
    }
}

impl<const L: usize> Neg for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(mut self) -> Self {
        for i in 0..L {
            self.0[i] = -self.0[i];
        }
        self
    }
}

impl<const L: usize> AddAssign for Lanes<L> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        for i in 0..L {
            self.0[i] += o.0[i];
        }
    }
}

/// Lane `j` of `lanes` into `out`.
fn unpack<const L: usize>(lanes: &[Lanes<L>], j: usize, out: &mut [f64]) {
    for (o, x) in out.iter_mut().zip(lanes) {
        *o = x.0[j];
    }
}

/// Adds `values` into lane `j` of `lanes`.
fn add_into<const L: usize>(lanes: &mut [Lanes<L>], j: usize, values: &[f64]) {
    for (x, v) in lanes.iter_mut().zip(values) {
        x.0[j] += v;
    }
}

/// Evaluates a scalar kernel `kernel(j, c, q, r, k)` (which adds into `r`
/// and `k`) lane by lane: lane j of `c` and `q` unpacked, its additions
/// added into lane j of `r` and `k` (`k` empty for a residual-only kernel).
/// The lane kernels of a variant without generated ones; it allocates its
/// unpacked buffers, so callers use it only where speed does not matter.
pub fn lane_by_lane<const L: usize>(
    c: &[Lanes<L>],
    q: &[Lanes<L>],
    r: &mut [Lanes<L>],
    k: &mut [Lanes<L>],
    mut kernel: impl FnMut(usize, &[f64], &[f64], &mut [f64], &mut [f64]),
) {
    let (mut cj, mut qj) = (vec![0.0; c.len()], vec![0.0; q.len()]);
    let (mut rj, mut kj) = (vec![0.0; r.len()], vec![0.0; k.len()]);
    for j in 0..L {
        unpack(c, j, &mut cj);
        unpack(q, j, &mut qj);
        rj.fill(0.0);
        kj.fill(0.0);
        kernel(j, &cj, &qj, &mut rj, &mut kj);
        add_into(r, j, &rj);
        add_into(k, j, &kj);
    }
}
