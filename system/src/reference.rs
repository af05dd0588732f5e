//! The reference motion of the joint frame at time t, in joint components:
//! angular velocity and acceleration, the origin's acceleration and gravity
//! turned into joint components by the frame's orientation (FORMULATION.md
//! section 1).
//!
//! The orientation is known exactly in two cases: the joint turns about one
//! of its axes (the angle is the exact integral of that spin profile), or
//! the scene gives it as three angle profiles of an intrinsic sequence
//! (`motion.rotation`), whose derivatives give ω and ω̇ exactly. A scene that
//! gives spin rates about several axes may still simulate as long as
//! nothing needs the orientation (no gravity, no origin motion); otherwise
//! it is refused when the motion is built, with the angle profiles as the
//! remedy.
//!
//! A third way is the program's: a joint turned about one axis by targets
//! set between steps ([`crate::model::DrivenJoint`],
//! [`JointMotion::set_target`]), its angle a C² chain of quintics.

use crate::model::{DrivenJoint, ReferenceMotionSpec, RotationSpec};
use crate::motion::{MotionProfile, Sample};
use flexbeam_generated::Motion;

/// Why a reference motion cannot be built.
#[derive(Clone, Debug, thiserror::Error, PartialEq, Eq)]
pub enum ReferenceError {
    /// Orientation needed but not available in closed form.
    #[error(
        "the joint spins about more than one axis ({axes}) and the scene has gravity or a moving origin: \
         the orientation of the joint frame is not known from rates about several axes; \
         give it as angle profiles, `motion.rotation = {{ sequence = \"zyx\", angles = [yaw, pitch, roll] }}`, \
         or spin about one of x, y, z"
    )]
    SeveralSpinAxes {
        /// The axes with a spin profile.
        axes: String,
    },
    /// A joint driven by the program that also has rate or angle profiles.
    #[error(
        "the joint is turned about {axis} by the program (motion.driven) and also by profiles \
         (motion.omega_x/y/z or motion.rotation): give its rotation one way; profiles of the \
         origin and gravity may go with it"
    )]
    DrivenAndProfiled {
        /// The driven axis, `x`, `y` or `z`.
        axis: &'static str,
    },
    /// A driven joint's axis is not 0, 1 or 2.
    #[error("motion.driven: axis {axis} is not a joint axis; it must be 0 (x), 1 (y) or 2 (z)")]
    DrivenAxis {
        /// The axis given.
        axis: usize,
    },
    /// A driven joint's start is not finite.
    #[error("motion.driven: the start's {what} = {value}: expected a finite number")]
    DrivenStart {
        /// `angle`, `rate` or `acceleration`.
        what: &'static str,
        /// The value given, as written by `{}`.
        value: String,
    },
}

/// A 3 × 3 rotation, row-major: the joint axes' inertial components are
/// its columns.
type Matrix = [[f64; 3]; 3];

/// The rotation by `angle` about the axis `k` (0 = x).
fn elementary(k: usize, angle: f64) -> Matrix {
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let (c, s) = (angle.cos(), angle.sin());
    let mut r = [[0.0; 3]; 3];
    r[k][k] = 1.0;
    r[i][i] = c;
    r[j][j] = c;
    r[i][j] = -s;
    r[j][i] = s;
    r
}

/// The rotation vector (axis × angle, joint components) of the section
/// frame `R(t) R_x(φ)` of a tangent `r' = r1` and a twist φ: `R(t)` the
/// smallest rotation taking x to `t = r'/|r'|` (the spatial small-strain
/// measures' frame, FORMULATION.md section 2a), then φ about t.
pub fn section_rotation_vector(r1: [f64; 3], phi: f64) -> [f64; 3] {
    rotation_vector(&crate::system::frame::section_frame(r1, phi))
}

/// The rotation vector of a rotation matrix (the logarithm; angle in
/// [0, π]).
fn rotation_vector(r: &Matrix) -> [f64; 3] {
    let trace = r[0][0] + r[1][1] + r[2][2];
    let cos = ((trace - 1.0) / 2.0).clamp(-1.0, 1.0);
    let angle = cos.acos();
    let axial = [r[2][1] - r[1][2], r[0][2] - r[2][0], r[1][0] - r[0][1]];
    let sin = (axial.iter().map(|c| c * c).sum::<f64>()).sqrt() / 2.0;
    if sin < 1e-12 && cos > 0.0 {
        return axial.map(|c| c / 2.0);
    }
    if sin < 1e-6 {
        // Near π: the axis from the diagonal of (R + I)/2 = a aᵀ.
        let k = (0..3)
            .max_by(|&a, &b| r[a][a].total_cmp(&r[b][b]))
            .unwrap_or(0);
        let ak = ((r[k][k] + 1.0) / 2.0).max(0.0).sqrt();
        let mut a = [0.0; 3];
        for (i, ai) in a.iter_mut().enumerate() {
            *ai = if i == k {
                ak
            } else {
                (r[i][k] + r[k][i]) / (4.0 * ak)
            };
        }
        return a.map(|c| c * angle);
    }
    axial.map(|c| c * angle / (2.0 * sin))
}

fn multiply(a: &Matrix, b: &Matrix) -> Matrix {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

/// `R v`.
fn apply(r: &Matrix, v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| (0..3).map(|k| r[i][k] * v[k]).sum())
}

/// `Rᵀ v`.
fn apply_transpose(r: &Matrix, v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| (0..3).map(|k| r[k][i] * v[k]).sum())
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|k| a[k] + b[k])
}

/// How the joint frame's orientation is known.
#[derive(Clone, Debug)]
enum Orientation {
    /// It does not turn, or turns about several axes with nothing needing
    /// the orientation (taken as fixed).
    Fixed,
    /// It turns about its axis `k`: the angle is the integral of ω_k.
    Axis(usize),
    /// Three angle profiles of an intrinsic sequence.
    Angles(Box<RotationSpec>),
    /// It turns about its axis `axis` by the angle the program drives.
    Driven {
        /// The axis, 0 = x.
        axis: usize,
        /// The angle about it.
        angle: DrivenAngle,
    },
}

/// The angle of a driven joint: on `[start, end)` the quintic
/// `θ(start + τ) = Σ c_k τ^k` that joins the motion at `start` (value,
/// rate, acceleration) to the target at `end`; from `end` on, the target
/// with its acceleration held, `θ₁ + θ̇₁ τ + ½θ̈₁ τ²`, `τ = t − end`.
/// Before `start` the quintic is extrapolated (a step never starts there:
/// the stepper restarts at `start`).
#[derive(Clone, Debug, PartialEq)]
struct DrivenAngle {
    start: f64,
    end: f64,
    quintic: [f64; 6],
    target: Sample,
}

/// Angle, rate, acceleration and jerk.
type AngleDerivatives = [f64; 4];

impl DrivenAngle {
    /// The angle starting at t = 0 from `start`, its acceleration held.
    fn new(start: Sample) -> Self {
        DrivenAngle {
            start: 0.0,
            end: 0.0,
            quintic: [0.0; 6],
            target: start,
        }
    }

    /// θ, θ̇, θ̈ and the jerk at `t`.
    fn at(&self, t: f64) -> AngleDerivatives {
        if t >= self.end {
            let tau = t - self.end;
            let Sample {
                value,
                rate,
                acceleration,
            } = self.target;
            return [
                value + tau * (rate + 0.5 * tau * acceleration),
                rate + tau * acceleration,
                acceleration,
                0.0,
            ];
        }
        let tau = t - self.start;
        let c = &self.quintic;
        [
            c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5])))),
            c[1] + tau * (2.0 * c[2] + tau * (3.0 * c[3] + tau * (4.0 * c[4] + tau * 5.0 * c[5]))),
            2.0 * c[2] + tau * (6.0 * c[3] + tau * (12.0 * c[4] + tau * 20.0 * c[5])),
            6.0 * c[3] + tau * (24.0 * c[4] + tau * 60.0 * c[5]),
        ]
    }

    /// Re-plans from `now` (the motion there kept: value, rate and
    /// acceleration) to `target` at `end > now`: the quintic Hermite
    /// interpolant of the two.
    fn plan(&mut self, now: f64, end: f64, target: Sample) {
        let [value, rate, acceleration, _] = self.at(now);
        let h = end - now;
        let c2 = 0.5 * acceleration;
        // What the end conditions miss with the cubic and higher terms zero.
        let d0 = target.value - (value + h * (rate + h * c2));
        let d1 = (target.rate - (rate + 2.0 * h * c2)) * h;
        let d2 = (target.acceleration - acceleration) * h * h;
        let h3 = h * h * h;
        self.quintic = [
            value,
            rate,
            c2,
            (20.0 * d0 - 8.0 * d1 + d2) / (2.0 * h3),
            (-30.0 * d0 + 14.0 * d1 - 2.0 * d2) / (2.0 * h3 * h),
            (12.0 * d0 - 6.0 * d1 + d2) / (2.0 * h3 * h * h),
        ];
        self.start = now;
        self.end = end;
        self.target = target;
    }
}

/// Reference motion, ready to sample.
#[derive(Clone, Debug)]
pub struct JointMotion {
    omega: [Option<MotionProfile>; 3],
    origin: [Option<MotionProfile>; 3],
    gravity: [f64; 3],
    orientation: Orientation,
}

impl JointMotion {
    /// Builds the reference motion.
    ///
    /// # Errors
    /// If the orientation is needed (gravity or origin motion) while the joint
    /// spins about more than one axis given by rates.
    pub fn new(spec: &ReferenceMotionSpec) -> Result<Self, ReferenceError> {
        if let Some(driven) = spec.driven {
            return Self::driven(spec, driven);
        }
        let spinning: Vec<usize> = (0..3)
            .filter(|&k| {
                spec.omega[k]
                    .as_ref()
                    .is_some_and(|p| !(p.is_constant() && p.sample(0.0).value == 0.0))
            })
            .collect();
        let needs_orientation =
            spec.gravity.iter().any(|g| *g != 0.0) || spec.origin.iter().any(Option::is_some);
        if spinning.len() > 1 && needs_orientation {
            let axes = spinning
                .iter()
                .map(|k| ["x", "y", "z"][*k])
                .collect::<Vec<_>>()
                .join(", ");
            return Err(ReferenceError::SeveralSpinAxes { axes });
        }
        let orientation = match (&spec.rotation, spinning.as_slice()) {
            (Some(rotation), _) => Orientation::Angles(Box::new(rotation.clone())),
            (None, [k]) => Orientation::Axis(*k),
            (None, _) => Orientation::Fixed,
        };
        Ok(JointMotion {
            omega: spec.omega.clone(),
            origin: spec.origin.clone(),
            gravity: spec.gravity,
            orientation,
        })
    }

    /// The motion of a joint turned by the program (`spec.driven`).
    fn driven(spec: &ReferenceMotionSpec, driven: DrivenJoint) -> Result<Self, ReferenceError> {
        let DrivenJoint { axis, start } = driven;
        let Some(name) = ["x", "y", "z"].get(axis) else {
            return Err(ReferenceError::DrivenAxis { axis });
        };
        if spec.rotation.is_some() || spec.omega.iter().any(Option::is_some) {
            return Err(ReferenceError::DrivenAndProfiled { axis: name });
        }
        for (what, value) in [
            ("angle", start.value),
            ("rate", start.rate),
            ("acceleration", start.acceleration),
        ] {
            if !value.is_finite() {
                return Err(ReferenceError::DrivenStart {
                    what,
                    value: value.to_string(),
                });
            }
        }
        Ok(JointMotion {
            omega: [None, None, None],
            origin: spec.origin.clone(),
            gravity: spec.gravity,
            orientation: Orientation::Driven {
                axis,
                angle: DrivenAngle::new(start),
            },
        })
    }

    /// Whether the program drives the joint's rotation
    /// ([`crate::model::DrivenJoint`]).
    pub fn is_driven(&self) -> bool {
        matches!(self.orientation, Orientation::Driven { .. })
    }

    /// Sets the driven joint's next target: from `now` on, the angle about
    /// its axis is the quintic that keeps the angle, rate and acceleration
    /// it has at `now` and reaches `target` (angle, rate, acceleration) at
    /// `time`, then goes on at the target's acceleration. `time` must be
    /// after `now` and every number finite (the stepper checks; see
    /// `flexbeam::solve::Stepper::set_joint_motion`). False, and nothing
    /// changed, when the joint is not driven.
    ///
    /// The motion before `now` is not kept.
    pub fn set_target(&mut self, now: f64, time: f64, target: Sample) -> bool {
        match &mut self.orientation {
            Orientation::Driven { angle, .. } => {
                angle.plan(now, time, target);
                true
            }
            _ => false,
        }
    }

    /// The driven joint's angle about its axis at `t` (value, rate,
    /// acceleration); `None` when the joint is not driven.
    pub fn driven_angle(&self, t: f64) -> Option<Sample> {
        match &self.orientation {
            Orientation::Driven { angle, .. } => {
                let [value, rate, acceleration, _] = angle.at(t);
                Some(Sample {
                    value,
                    rate,
                    acceleration,
                })
            }
            _ => None,
        }
    }

    /// Whether ω and ω̇ are the same at all times (so the gyroscopic and
    /// reference-stiffness matrices are constant).
    pub fn spin_is_constant(&self) -> bool {
        let angles_constant = match &self.orientation {
            Orientation::Angles(r) => r.angles.iter().all(MotionProfile::is_constant),
            Orientation::Driven { .. } => false,
            _ => true,
        };
        angles_constant && self.omega.iter().flatten().all(MotionProfile::is_constant)
    }

    /// Whether the whole reference motion in joint components (ω, ω̇, a_G,
    /// g_G) is the same at all times, so that nothing of it needs updating.
    pub fn is_constant(&self) -> bool {
        let gravity_turns = match &self.orientation {
            Orientation::Fixed => false,
            Orientation::Axis(k) => {
                let spin = self.omega[*k].as_ref().map_or(0.0, |p| p.sample(0.0).value);
                spin != 0.0 && (0..3).any(|j| j != *k && self.gravity[j] != 0.0)
            }
            // Constant angles (checked by `spin_is_constant`) keep gravity
            // fixed; a driven joint is never constant.
            Orientation::Angles(_) | Orientation::Driven { .. } => false,
        };
        self.spin_is_constant()
            && self.origin.iter().flatten().all(MotionProfile::is_constant)
            && !gravity_turns
    }

    /// The orientation at `t`: the joint axes' inertial components are the
    /// columns.
    fn rotation(&self, t: f64) -> Matrix {
        match &self.orientation {
            Orientation::Fixed => elementary(0, 0.0),
            Orientation::Axis(k) => {
                let angle = self.omega[*k].as_ref().map_or(0.0, |p| p.integral(t));
                elementary(*k, angle)
            }
            Orientation::Angles(r) => {
                let [a, b, c] = r.sequence;
                let [t1, t2, t3] = [0, 1, 2].map(|i| r.angles[i].sample(t).value);
                multiply(
                    &multiply(&elementary(a, t1), &elementary(b, t2)),
                    &elementary(c, t3),
                )
            }
            Orientation::Driven { axis, angle } => elementary(*axis, angle.at(t)[0]),
        }
    }

    /// ω and ω̇ in joint components at `t`.
    fn angular(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        match &self.orientation {
            Orientation::Angles(r) => {
                // R = R₁R₂R₃, each elementary R_k with the body rate
                // ω_k = e θ̇_k: ω = R₃ᵀ(R₂ᵀω₁ + ω₂) + ω₃, and with
                // d(Rᵀx)/dt = Rᵀẋ − ω_R × Rᵀx the exact ω̇.
                let samples = [0, 1, 2].map(|i| r.angles[i].sample(t));
                let unit = |k: usize, x: f64| {
                    let mut v = [0.0; 3];
                    v[k] = x;
                    v
                };
                let w: [[f64; 3]; 3] =
                    std::array::from_fn(|i| unit(r.sequence[i], samples[i].rate));
                let w_dot: [[f64; 3]; 3] =
                    std::array::from_fn(|i| unit(r.sequence[i], samples[i].acceleration));
                let r2 = elementary(r.sequence[1], samples[1].value);
                let r3 = elementary(r.sequence[2], samples[2].value);
                let w1_in_2 = apply_transpose(&r2, w[0]);
                let w12 = add(w1_in_2, w[1]);
                let w12_dot = add(
                    add(apply_transpose(&r2, w_dot[0]), cross(w1_in_2, w[1])),
                    w_dot[1],
                );
                let w12_in_3 = apply_transpose(&r3, w12);
                let omega = add(w12_in_3, w[2]);
                let omega_dot = add(
                    add(apply_transpose(&r3, w12_dot), cross(w12_in_3, w[2])),
                    w_dot[2],
                );
                (omega, omega_dot)
            }
            Orientation::Driven { axis, angle } => {
                let [_, rate, acceleration, _] = angle.at(t);
                let (mut omega, mut omega_dot) = ([0.0; 3], [0.0; 3]);
                omega[*axis] = rate;
                omega_dot[*axis] = acceleration;
                (omega, omega_dot)
            }
            _ => {
                let mut omega = [0.0; 3];
                let mut omega_dot = [0.0; 3];
                for k in 0..3 {
                    if let Some(p) = &self.omega[k] {
                        let s = p.sample(t);
                        omega[k] = s.value;
                        omega_dot[k] = s.rate;
                    }
                }
                (omega, omega_dot)
            }
        }
    }

    /// Inertial position of the joint origin at `t`.
    pub fn origin(&self, t: f64) -> [f64; 3] {
        std::array::from_fn(|k| self.origin[k].as_ref().map_or(0.0, |p| p.sample(t).value))
    }

    /// A vector given in joint components, in inertial components at `t`.
    pub fn to_inertial(&self, t: f64, v: [f64; 3]) -> [f64; 3] {
        apply(&self.rotation(t), v)
    }

    /// The time derivative of [`JointMotion::at`] at `t` in its fields
    /// `(ω̇, ω̈, ȧ_G, ġ)`, exactly from the profiles' derivatives, where they
    /// give it: a joint that turns about one axis (or not at all) by rate
    /// profiles (or by the program, `ω̈` its angle's jerk), `ω̈` their second
    /// derivative and `ġ = −ω × g` (the joint's
    /// turning carries gravity round, `d(Rᵀx)/dt = −ω × Rᵀx`), with a fixed
    /// origin (`a_G = 0`). `None` where it would need a derivative the
    /// profiles do not give: a moving origin (the jerk of its profile) or
    /// turning angle profiles (their third derivatives).
    pub fn rate_at(&self, t: f64) -> Option<Motion> {
        let origin_fixed = self.origin.iter().flatten().all(MotionProfile::is_constant);
        let angles_fixed = match &self.orientation {
            Orientation::Angles(r) => r.angles.iter().all(MotionProfile::is_constant),
            _ => true,
        };
        if !(origin_fixed && angles_fixed) {
            return None;
        }
        let mut rate = Motion::default();
        let mut omega = [0.0; 3];
        for k in 0..3 {
            if let Some(p) = &self.omega[k] {
                let s = p.sample(t);
                omega[k] = s.value;
                rate.omega[k] = s.rate;
                rate.omega_dot[k] = s.acceleration;
            }
        }
        if let Orientation::Driven { axis, angle } = &self.orientation {
            let [_, spin, acceleration, jerk] = angle.at(t);
            omega[*axis] = spin;
            rate.omega[*axis] = acceleration;
            rate.omega_dot[*axis] = jerk;
        }
        let g = self.at(t).g;
        let turn = cross(omega, g);
        rate.g = [-turn[0], -turn[1], -turn[2]];
        Some(rate)
    }

    /// The reference motion in joint components at `t`.
    pub fn at(&self, t: f64) -> Motion {
        let (omega, omega_dot) = self.angular(t);
        let r = self.rotation(t);
        let a_inertial: [f64; 3] = std::array::from_fn(|k| {
            self.origin[k]
                .as_ref()
                .map_or(0.0, |p| p.sample(t).acceleration)
        });
        Motion {
            omega,
            omega_dot,
            a_g: apply_transpose(&r, a_inertial),
            g: apply_transpose(&r, self.gravity),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gravity_turns_with_the_joint() {
        // After a quarter turn about z, R = R_z(π/2) maps joint x to inertial
        // y, so inertial gravity (0, −g, 0) is g_G = Rᵀ(0, −g, 0) = (−g, 0, 0).
        let spec = ReferenceMotionSpec {
            omega: [
                None,
                None,
                Some(MotionProfile::constant(std::f64::consts::FRAC_PI_2)),
            ],
            origin: [None, None, None],
            rotation: None,
            gravity: [0.0, -9.81, 0.0],
            driven: None,
        };
        let m = JointMotion::new(&spec).unwrap();
        let g = m.at(1.0).g;
        assert!((g[0] + 9.81).abs() < 1e-12 && g[1].abs() < 1e-12, "{g:?}");
        assert_eq!(m.at(1.0).omega, [0.0, 0.0, std::f64::consts::FRAC_PI_2]);
        let back = m.to_inertial(1.0, g);
        assert!((back[1] + 9.81).abs() < 1e-12 && back[0].abs() < 1e-12);
        assert!(m.spin_is_constant());
    }

    #[test]
    fn constant_motion_is_recognized() {
        let spin = |w: f64| ReferenceMotionSpec {
            omega: [None, None, Some(MotionProfile::constant(w))],
            origin: [None, None, None],
            rotation: None,
            gravity: [0.0, -9.81, 0.0],
            driven: None,
        };
        // Gravity perpendicular to a nonzero spin turns in the joint frame.
        assert!(!JointMotion::new(&spin(1.0)).unwrap().is_constant());
        assert!(JointMotion::new(&spin(0.0)).unwrap().is_constant());
        let along_axis = ReferenceMotionSpec {
            gravity: [0.0, 0.0, -9.81],
            ..spin(1.0)
        };
        assert!(JointMotion::new(&along_axis).unwrap().is_constant());
        let ramp = ReferenceMotionSpec {
            omega: [
                None,
                None,
                Some(MotionProfile::from_table(&[0.0, 1.0], &[0.0, 1.0]).unwrap()),
            ],
            ..along_axis
        };
        assert!(!JointMotion::new(&ramp).unwrap().is_constant());
    }

    #[test]
    fn several_spin_axes_with_gravity_are_refused() {
        let spec = ReferenceMotionSpec {
            omega: [
                Some(MotionProfile::constant(1.0)),
                None,
                Some(MotionProfile::constant(1.0)),
            ],
            origin: [None, None, None],
            rotation: None,
            gravity: [0.0, 0.0, -9.81],
            driven: None,
        };
        let e = JointMotion::new(&spec).unwrap_err();
        assert!(e.to_string().contains("x, z"), "{e}");
        let free = ReferenceMotionSpec {
            gravity: [0.0; 3],
            ..spec
        };
        assert!(JointMotion::new(&free).is_ok());
    }

    fn sine(amplitude: f64, frequency: f64, phase: f64, offset: f64) -> MotionProfile {
        crate::motion::Profile::Sine {
            amplitude,
            frequency,
            phase,
            offset,
        }
        .build(std::path::Path::new("."))
        .unwrap()
    }

    fn angles(sequence: &str, angles: [MotionProfile; 3], gravity: [f64; 3]) -> JointMotion {
        JointMotion::new(&ReferenceMotionSpec {
            omega: [None, None, None],
            rotation: Some(RotationSpec {
                sequence: RotationSpec::sequence_of(sequence).unwrap(),
                angles,
            }),
            origin: [None, None, None],
            gravity,
            driven: None,
        })
        .unwrap()
    }

    /// The angular velocity from angle profiles is the body rate of the
    /// orientation, `[ω]× = RᵀṘ` (rigid-body kinematics), and ω̇ its
    /// derivative: both against central differences of the exact R(t) and
    /// ω(t), for Tait-Bryan and proper Euler sequences.
    #[test]
    fn angle_profiles_give_the_body_rates_of_the_orientation() {
        for sequence in ["zyx", "xyz", "zxz", "yzy"] {
            let m = angles(
                sequence,
                [
                    sine(0.9, 0.3, 0.2, 0.4),
                    sine(0.6, 0.5, 1.1, -0.3),
                    sine(1.2, 0.2, -0.7, 0.1),
                ],
                [0.0; 3],
            );
            let h = 1e-5;
            for t in [0.0, 0.7, 2.3] {
                let (omega, omega_dot) = m.angular(t);
                let (r, rp, rm) = (m.rotation(t), m.rotation(t + h), m.rotation(t - h));
                // RᵀṘ by central differences; its skew part is [ω]×.
                let w: [[f64; 3]; 3] = std::array::from_fn(|i| {
                    std::array::from_fn(|j| {
                        (0..3)
                            .map(|k| r[k][i] * (rp[k][j] - rm[k][j]) / (2.0 * h))
                            .sum()
                    })
                });
                let from_r = [w[2][1], w[0][2], w[1][0]];
                let (wp, _) = m.angular(t + h);
                let (wm, _) = m.angular(t - h);
                for k in 0..3 {
                    assert!(
                        (from_r[k] - omega[k]).abs() < 1e-8,
                        "{sequence} t = {t}: ω {omega:?} vs {from_r:?}"
                    );
                    let rate = (wp[k] - wm[k]) / (2.0 * h);
                    assert!(
                        (rate - omega_dot[k]).abs() < 1e-8,
                        "{sequence} t = {t}: ω̇_{k}"
                    );
                }
                // R is a rotation.
                for i in 0..3 {
                    for j in 0..3 {
                        let dot: f64 = (0..3).map(|k| r[k][i] * r[k][j]).sum();
                        assert!((dot - f64::from(u8::from(i == j))).abs() < 1e-14);
                    }
                }
            }
        }
    }

    /// One varying angle about z is the spin about z whose rate is the
    /// angle's derivative: the same ω, ω̇ and gravity in joint components as
    /// a `motion.omega_z` profile (θ = A sin(2πft) against
    /// Ω = 2πfA cos(2πft)).
    #[test]
    fn one_angle_is_the_spin_about_its_axis() {
        let (a, f) = (0.8, 0.25);
        let g = [0.0, -9.81, 0.0];
        let by_angle = angles(
            "zyx",
            [
                sine(a, f, 0.0, 0.0),
                MotionProfile::constant(0.0),
                MotionProfile::constant(0.0),
            ],
            g,
        );
        let by_rate = JointMotion::new(&ReferenceMotionSpec {
            omega: [
                None,
                None,
                Some(sine(
                    2.0 * std::f64::consts::PI * f * a,
                    f,
                    std::f64::consts::FRAC_PI_2,
                    0.0,
                )),
            ],
            rotation: None,
            origin: [None, None, None],
            gravity: g,
            driven: None,
        })
        .unwrap();
        for t in [0.3, 1.1, 3.7] {
            let (x, y) = (by_angle.at(t), by_rate.at(t));
            for k in 0..3 {
                assert!((x.omega[k] - y.omega[k]).abs() < 1e-12);
                assert!((x.omega_dot[k] - y.omega_dot[k]).abs() < 1e-12);
                assert!((x.g[k] - y.g[k]).abs() < 1e-9, "{:?} vs {:?}", x.g, y.g);
            }
        }
    }

    /// Gravity with rotations about several axes: pitching the joint by
    /// θ about y (sequence zyx, yaw 0) turns inertial gravity (0, 0, −g) into
    /// joint components Rᵀ g = (g sin θ, 0, −g cos θ); a yaw of π/2 first
    /// takes joint x to inertial y.
    #[test]
    fn gravity_follows_the_orientation_of_several_angles() {
        let g = 9.81;
        let theta = 0.4f64;
        let m = angles(
            "zyx",
            [
                MotionProfile::constant(0.0),
                MotionProfile::constant(theta),
                MotionProfile::constant(0.0),
            ],
            [0.0, 0.0, -g],
        );
        let joint = m.at(2.0).g;
        assert!((joint[0] - g * theta.sin()).abs() < 1e-12, "{joint:?}");
        assert!(joint[1].abs() < 1e-12 && (joint[2] + g * theta.cos()).abs() < 1e-12);
        assert!(m.is_constant() && m.spin_is_constant());
        let yawed = angles(
            "zyx",
            [
                MotionProfile::constant(std::f64::consts::FRAC_PI_2),
                MotionProfile::constant(theta),
                sine(0.1, 0.5, 0.0, 0.0),
            ],
            [0.0, 0.0, -g],
        );
        let x = yawed.to_inertial(0.0, [1.0, 0.0, 0.0]);
        assert!(
            x[0].abs() < 1e-12
                && (x[1] - theta.cos()).abs() < 1e-12
                && (x[2] + theta.sin()).abs() < 1e-12,
            "{x:?}"
        );
        assert!(!yawed.is_constant());
    }
}
