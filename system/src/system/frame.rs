//! The section frame of the spatial fields at one point and its exact first
//! and second derivatives, for the point loads: a moment's virtual work
//! needs the section's virtual rotation, a follower load the frame itself.
//!
//! The frame is the one of the spatial small-strain measures (FORMULATION.md
//! section 2a): `Λ = S(t) R_x(φ)`, `S(t)` the smallest rotation taking the
//! joint x axis to the tangent `t = r'/|r'|`, then the twist φ about t. A
//! point load needs no length integration, so the frame is evaluated
//! exactly (not as the measures' series): the planar loads take the exact
//! `atan2` likewise. Its derivatives with respect to the four point
//! quantities `a = (1 + u', v', w', φ)` come from a second-order forward
//! jet ([`Jet`]), so the load tangents are exact.

use std::ops::{Add, Div, Mul, Sub};

/// A 3 × 3 matrix, row-major.
pub type Matrix<T> = [[T; 3]; 3];

/// The arithmetic the frame needs, for `f64` and [`Jet`].
pub trait Real:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    /// A constant.
    fn constant(value: f64) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
}

impl Real for f64 {
    fn constant(value: f64) -> Self {
        value
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
}

/// The section frame `S(t) R_x(φ)` of the tangent `r' = r1` and the twist
/// φ: its columns are the section's axes in joint components.
///
/// `S(t)` has the columns `t`, `e_y − t_y (e_x + t)/(1 + t_x)` and
/// `e_z − t_z (e_x + t)/(1 + t_x)`; it is singular only for a tangent
/// pointing back along −x.
pub fn section_frame<T: Real>(r1: [T; 3], phi: T) -> Matrix<T> {
    let norm = (r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]).sqrt();
    let t = r1.map(|c| c / norm);
    let one = T::constant(1.0);
    let zero = T::constant(0.0);
    let k = one / (one + t[0]);
    let plus = [one + t[0], t[1], t[2]];
    let unit = |i: usize, j: usize| if i == j { one } else { zero };
    let s: Matrix<T> = std::array::from_fn(|i| {
        [
            t[i],
            unit(i, 1) - t[1] * k * plus[i],
            unit(i, 2) - t[2] * k * plus[i],
        ]
    });
    let (c, sn) = (phi.cos(), phi.sin());
    // S R_x(φ): the first column stays, the others turn by φ.
    std::array::from_fn(|i| {
        [
            s[i][0],
            s[i][1] * c + s[i][2] * sn,
            s[i][2] * c - s[i][1] * sn,
        ]
    })
}

/// Number of independent variables of a [`Jet`].
pub const VARIABLES: usize = 4;

/// A value with its exact gradient and Hessian in [`VARIABLES`] variables.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet {
    /// The value.
    pub value: f64,
    /// `∂/∂a_i`.
    pub gradient: [f64; VARIABLES],
    /// `∂²/∂a_i∂a_j` (symmetric).
    pub hessian: [[f64; VARIABLES]; VARIABLES],
}

impl Jet {
    /// The variable `a_i` at `value`.
    pub fn variable(i: usize, value: f64) -> Self {
        let mut jet = Self::constant(value);
        jet.gradient[i] = 1.0;
        jet
    }

    /// `f(self)` by the chain rule, from `f`, `f'` and `f''` at the value.
    fn chain(self, f: f64, df: f64, ddf: f64) -> Self {
        let g = self.gradient;
        Jet {
            value: f,
            gradient: g.map(|gi| df * gi),
            hessian: std::array::from_fn(|i| {
                std::array::from_fn(|j| df * self.hessian[i][j] + ddf * g[i] * g[j])
            }),
        }
    }

    fn recip(self) -> Self {
        let x = self.value;
        self.chain(1.0 / x, -1.0 / (x * x), 2.0 / (x * x * x))
    }
}

impl Add for Jet {
    type Output = Jet;
    fn add(self, b: Jet) -> Jet {
        Jet {
            value: self.value + b.value,
            gradient: std::array::from_fn(|i| self.gradient[i] + b.gradient[i]),
            hessian: std::array::from_fn(|i| {
                std::array::from_fn(|j| self.hessian[i][j] + b.hessian[i][j])
            }),
        }
    }
}

impl Sub for Jet {
    type Output = Jet;
    fn sub(self, b: Jet) -> Jet {
        self + b * Jet::constant(-1.0)
    }
}

impl Mul for Jet {
    type Output = Jet;
    // The product rule adds.
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn mul(self, b: Jet) -> Jet {
        let (a, ga, gb) = (self.value, self.gradient, b.gradient);
        Jet {
            value: a * b.value,
            gradient: std::array::from_fn(|i| ga[i] * b.value + a * gb[i]),
            hessian: std::array::from_fn(|i| {
                std::array::from_fn(|j| {
                    self.hessian[i][j] * b.value
                        + a * b.hessian[i][j]
                        + ga[i] * gb[j]
                        + gb[i] * ga[j]
                })
            }),
        }
    }
}

impl Div for Jet {
    type Output = Jet;
    // A quotient is the product with the reciprocal.
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn div(self, b: Jet) -> Jet {
        self * b.recip()
    }
}

impl Real for Jet {
    fn constant(value: f64) -> Self {
        Jet {
            value,
            gradient: [0.0; VARIABLES],
            hessian: [[0.0; VARIABLES]; VARIABLES],
        }
    }
    fn sqrt(self) -> Self {
        let r = self.value.sqrt();
        self.chain(r, 0.5 / r, -0.25 / (r * self.value))
    }
    fn sin(self) -> Self {
        let (s, c) = self.value.sin_cos();
        self.chain(s, c, -s)
    }
    fn cos(self) -> Self {
        let (s, c) = self.value.sin_cos();
        self.chain(c, -s, -c)
    }
}

/// The section frame at `a = (1 + u', v', w', φ)` with its virtual
/// rotations: `Λ`, its derivatives `∂Λ/∂a_i`, the spins
/// `g_i = axial(∂Λ/∂a_i Λᵀ)` (the virtual rotation of the section, joint
/// components, per unit `δa_i`) and their derivatives `∂g_i/∂a_l`.
#[derive(Clone, Copy, Debug)]
pub struct FrameRates {
    /// `Λ`.
    pub frame: Matrix<f64>,
    /// `∂Λ/∂a_i`.
    pub frame_rate: [Matrix<f64>; VARIABLES],
    /// `g_i`.
    pub spin: [[f64; 3]; VARIABLES],
    /// `∂g_i/∂a_l`, indexed `[i][l]`.
    pub spin_rate: [[[f64; 3]; VARIABLES]; VARIABLES],
}

impl FrameRates {
    /// Evaluates the frame and its rates at `a`.
    pub fn at(a: [f64; VARIABLES]) -> Self {
        let jets: [Jet; VARIABLES] = std::array::from_fn(|i| Jet::variable(i, a[i]));
        let lambda = section_frame([jets[0], jets[1], jets[2]], jets[3]);
        let frame: Matrix<f64> = lambda.map(|row| row.map(|x| x.value));
        let frame_rate: [Matrix<f64>; VARIABLES] =
            std::array::from_fn(|i| lambda.map(|row| row.map(|x| x.gradient[i])));
        let second =
            |i: usize, l: usize| -> Matrix<f64> { lambda.map(|row| row.map(|x| x.hessian[i][l])) };
        // axial(A Bᵀ) of the antisymmetric part of A Bᵀ.
        let axial_of = |a: &Matrix<f64>, b: &Matrix<f64>| -> [f64; 3] {
            let p = |r: usize, c: usize| (0..3).map(|k| a[r][k] * b[c][k]).sum::<f64>();
            [
                0.5 * (p(2, 1) - p(1, 2)),
                0.5 * (p(0, 2) - p(2, 0)),
                0.5 * (p(1, 0) - p(0, 1)),
            ]
        };
        let spin = std::array::from_fn(|i| axial_of(&frame_rate[i], &frame));
        let spin_rate = std::array::from_fn(|i| {
            std::array::from_fn(|l| {
                let first = axial_of(&second(i, l), &frame);
                let product = axial_of(&frame_rate[i], &frame_rate[l]);
                std::array::from_fn(|c| first[c] + product[c])
            })
        });
        FrameRates {
            frame,
            frame_rate,
            spin,
            spin_rate,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The jet's derivatives of the frame equal central differences of the
    /// `f64` frame, and the frame is a rotation.
    #[test]
    fn frame_rates_match_differences_and_the_frame_is_a_rotation() {
        let a = [1.13, -0.31, 0.47, 0.62];
        let rates = FrameRates::at(a);
        let f = |a: [f64; 4]| section_frame([a[0], a[1], a[2]], a[3]);
        let lam = rates.frame;
        for r in 0..3 {
            for c in 0..3 {
                let dot: f64 = (0..3).map(|k| lam[k][r] * lam[k][c]).sum();
                assert!((dot - f64::from(u8::from(r == c))).abs() < 1e-15);
            }
        }
        let h = 1e-5;
        for i in 0..4 {
            let (mut ap, mut am) = (a, a);
            ap[i] += h;
            am[i] -= h;
            let (fp, fm) = (f(ap), f(am));
            let (gp, gm) = (FrameRates::at(ap).spin, FrameRates::at(am).spin);
            for r in 0..3 {
                for c in 0..3 {
                    let diff = (fp[r][c] - fm[r][c]) / (2.0 * h);
                    assert!(
                        (diff - rates.frame_rate[i][r][c]).abs() < 1e-9,
                        "{i} {r} {c}"
                    );
                }
            }
            for k in 0..4 {
                for c in 0..3 {
                    let diff = (gp[k][c] - gm[k][c]) / (2.0 * h);
                    assert!(
                        (diff - rates.spin_rate[k][i][c]).abs() < 1e-9,
                        "{k} {i} {c}"
                    );
                }
            }
        }
        // The twist turns the section about its tangent; stretching r'
        // along itself turns it not at all.
        let t: Vec<f64> = (0..3).map(|k| lam[k][0]).collect();
        for c in 0..3 {
            assert!((rates.spin[3][c] - t[c]).abs() < 1e-15);
            let stretch: f64 = (0..3).map(|i| a[i] * rates.spin[i][c]).sum();
            assert!(stretch.abs() < 1e-15);
        }
    }
}
