//! Reference-motion profiles with exact derivatives.
//!
//! A prescribed quantity of the reference motion (a hub angular velocity, a
//! joint acceleration, an exposed length, ...) is a scalar function of time.
//! The integrator needs its value, rate and acceleration at any t, and they
//! must be exact: finite differences would put their truncation error into
//! the forcing of a stiff system. This module supplies them in two steps:
//!
//! 1. [`Profile`] is what serde reads from a scene: plain parameters, not yet
//!    checked, a table only named by its file;
//! 2. [`Profile::build`] validates the parameters, reads a table and fits its
//!    interpolant, giving a [`MotionProfile`] that [`MotionProfile::sample`]s
//!    without allocating and without failing.
//!
//! [`MotionProfile::smoothness`] says where a profile is less than twice
//! continuously differentiable, so that a scene can be flagged before an
//! integrator meets the kink. This module knows nothing about frames or
//! mechanics: which quantity a profile drives is the scene's business.

use std::f64::consts::TAU;
use std::fmt;
use std::path::{Path, PathBuf};

/// A reference-motion profile as written in a scene (TOML), before validation.
///
/// The `kind` key selects the variant; the other keys are its parameters, in
/// the unit of the quantity it drives (rad/s for a spin rate, m for a length,
/// ...) and seconds. Unknown keys are an error. Turn it into something that
/// can be sampled with [`Profile::build`].
///
/// ```toml
/// kind = "spin-up"
/// final = 4.0      # Ωs
/// duration = 15.0  # Ts, s
/// ```
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Profile {
    /// The same value at all times.
    Constant {
        /// The value.
        value: f64,
    },
    /// The spin-up of Kane, Ryan & Banerjee (1987), from 0 at t = 0 to
    /// `final` at t = `duration`:
    /// `Ω(t) = (Ωs/Ts)(t − (Ts/2π) sin(2πt/Ts))` for `0 ≤ t < Ts`, `Ωs` after,
    /// 0 before. Its rate and acceleration vanish at both ends, so it is C²
    /// (the jerk jumps at 0 and Ts).
    SpinUp {
        /// Final value `Ωs`, reached at `duration` and held.
        #[serde(rename = "final")]
        final_value: f64,
        /// Duration `Ts` of the ramp, s, > 0.
        duration: f64,
    },
    /// A quintic step `from + (to − from)(10s³ − 15s⁴ + 6s⁵)`,
    /// `s = (t − start)/duration` clamped to [0, 1]: C², with zero rate and
    /// acceleration at both ends (the jerk jumps there).
    SmoothStep {
        /// Value before `start`.
        from: f64,
        /// Value from `start + duration` on.
        to: f64,
        /// Time the step begins, s.
        start: f64,
        /// Duration of the step, s, > 0.
        duration: f64,
    },
    /// `offset + amplitude · sin(2π · frequency · t + phase)`, for all t.
    Sine {
        /// Amplitude, in the unit of the quantity.
        amplitude: f64,
        /// Frequency, Hz, ≥ 0.
        frequency: f64,
        /// Phase, rad; default 0.
        #[serde(default)]
        phase: f64,
        /// Mean value; default 0.
        #[serde(default)]
        offset: f64,
    },
    /// Values read from a CSV file of `t,value` rows and interpolated as
    /// `interpolation` says (default: a natural cubic spline, C² inside the
    /// table's time range); outside the range the end value is held with
    /// zero rate and acceleration.
    ///
    /// The file has two comma-separated columns, time (s) and value, with t
    /// strictly increasing and at least two rows. The first line may be a
    /// header (a line none of whose fields is a number); blank lines and
    /// lines starting with `#` are skipped.
    Table {
        /// Path of the CSV file; a relative path is relative to the directory
        /// passed to [`Profile::build`] (the scene file's directory).
        file: PathBuf,
        /// How the rows are interpolated; default [`Interpolation::Spline`].
        #[serde(default, skip_serializing_if = "Interpolation::is_default")]
        interpolation: Interpolation,
    },
}

/// How a table profile passes through its rows. Each gives exact first and
/// second derivatives (piecewise polynomials).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Interpolation {
    /// The natural cubic spline (second derivative zero at both ends): C²,
    /// but it may overshoot the data between rows (a length table that
    /// rises in steps can dip below its data).
    #[default]
    Spline,
    /// Straight lines between the rows: never leaves the data's range, but
    /// its rate jumps at every row (C⁰).
    Linear,
    /// The monotone piecewise cubic Hermite interpolant of Fritsch & Carlson
    /// (1980), with Fritsch & Butland's weighted harmonic mean of the
    /// neighbouring slopes at the rows (as MATLAB's `pchip`): monotone
    /// between rows where the data is, no overshoot, a zero slope at every
    /// local extremum of the data; C¹, its acceleration jumps at the rows.
    Pchip,
}

impl Interpolation {
    /// The names as written in a scene, in the order the format lists them.
    pub const NAMES: &'static [&'static str] = &["spline", "linear", "pchip"];

    /// Its name in a scene.
    pub fn name(self) -> &'static str {
        match self {
            Interpolation::Spline => "spline",
            Interpolation::Linear => "linear",
            Interpolation::Pchip => "pchip",
        }
    }

    /// Whether it is the default, [`Interpolation::Spline`].
    pub fn is_default(&self) -> bool {
        *self == Interpolation::Spline
    }
}

/// Value and exact first and second time derivatives of a profile at one time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    /// Value of the quantity.
    pub value: f64,
    /// First time derivative, per second.
    pub rate: f64,
    /// Second time derivative, per second squared.
    pub acceleration: f64,
}

/// Why a [`Profile`] could not be built.
#[derive(Debug, thiserror::Error)]
pub enum ProfileError {
    /// A parameter is out of its allowed range or not a finite number.
    #[error("`{kind}` profile: `{parameter}` = {value} is not allowed; it must be {allowed}")]
    InvalidParameter {
        /// The profile's `kind`, as written in a scene.
        kind: &'static str,
        /// The parameter's key, as written in a scene.
        parameter: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed, as a phrase ("a finite number > 0").
        allowed: &'static str,
    },
    /// The table file could not be read.
    #[error("motion table {}: cannot read it: {source}", path.display())]
    TableRead {
        /// The file, as resolved against the base directory.
        path: PathBuf,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A row of the table is malformed or holds a non-finite number.
    #[error("motion table {table}, line {line}: {message}")]
    TableSyntax {
        /// The file's path, or `in-memory table`.
        table: String,
        /// Line in the file, from 1 (row from 1 for an in-memory table).
        line: usize,
        /// What is wrong and what is expected.
        message: String,
    },
    /// The table has fewer than two rows.
    #[error("motion table {table}: {rows} row(s); at least 2 rows `t,value` are needed")]
    TableTooShort {
        /// The file's path, or `in-memory table`.
        table: String,
        /// Number of data rows found.
        rows: usize,
    },
    /// The times of the table do not increase strictly.
    #[error(
        "motion table {table}, line {line}: t = {time} does not follow t = {previous}; \
         times must increase strictly"
    )]
    TableNotIncreasing {
        /// The file's path, or `in-memory table`.
        table: String,
        /// Line in the file, from 1 (row from 1 for an in-memory table).
        line: usize,
        /// Time of the previous row.
        previous: f64,
        /// Offending time.
        time: f64,
    },
}

impl Profile {
    /// The `kind` keys of the variants, as written in a scene, in the order
    /// the scene format lists them.
    pub const KINDS: &'static [&'static str] =
        &["constant", "spin-up", "smooth-step", "sine", "table"];

    /// The `kind` key of this variant, as written in a scene (one of
    /// [`Profile::KINDS`]).
    pub fn kind(&self) -> &'static str {
        match self {
            Profile::Constant { .. } => "constant",
            Profile::SpinUp { .. } => "spin-up",
            Profile::SmoothStep { .. } => "smooth-step",
            Profile::Sine { .. } => "sine",
            Profile::Table { .. } => "table",
        }
    }

    /// Validates the parameters and, for a table, reads the file (relative to
    /// `base_dir`) and fits its spline.
    ///
    /// # Errors
    /// [`ProfileError`] naming the parameter, its value and what is allowed,
    /// or the table file, line and problem.
    pub fn build(&self, base_dir: &Path) -> Result<MotionProfile, ProfileError> {
        let kind = self.kind();
        let shape = match *self {
            Profile::Constant { value } => {
                finite(kind, "value", value)?;
                Shape::Constant { value }
            }
            Profile::SpinUp {
                final_value,
                duration,
            } => {
                finite(kind, "final", final_value)?;
                positive(kind, "duration", duration)?;
                Shape::SpinUp {
                    final_value,
                    duration,
                }
            }
            Profile::SmoothStep {
                from,
                to,
                start,
                duration,
            } => {
                finite(kind, "from", from)?;
                finite(kind, "to", to)?;
                finite(kind, "start", start)?;
                positive(kind, "duration", duration)?;
                Shape::SmoothStep {
                    from,
                    to,
                    start,
                    duration,
                }
            }
            Profile::Sine {
                amplitude,
                frequency,
                phase,
                offset,
            } => {
                finite(kind, "amplitude", amplitude)?;
                if !(frequency.is_finite() && frequency >= 0.0) {
                    return Err(invalid(
                        kind,
                        "frequency",
                        frequency,
                        "a finite number ≥ 0 (Hz)",
                    ));
                }
                finite(kind, "phase", phase)?;
                finite(kind, "offset", offset)?;
                Shape::Sine {
                    amplitude,
                    angular_frequency: TAU * frequency,
                    phase,
                    offset,
                }
            }
            Profile::Table {
                ref file,
                interpolation,
            } => {
                let path = base_dir.join(file);
                let text =
                    std::fs::read_to_string(&path).map_err(|source| ProfileError::TableRead {
                        path: path.clone(),
                        source,
                    })?;
                let table = path.display().to_string();
                let rows = parse_table(&text, &table)?;
                table_shape(&rows, &table, interpolation)?
            }
        };
        Ok(MotionProfile { shape })
    }
}

/// The interpolant of checked rows `(line, t, value)`.
fn table_shape(
    rows: &[(usize, f64, f64)],
    table: &str,
    interpolation: Interpolation,
) -> Result<Shape, ProfileError> {
    Ok(match interpolation {
        Interpolation::Spline => Shape::Table(NaturalSpline::fit(rows, table)?),
        Interpolation::Linear | Interpolation::Pchip => {
            Shape::Piecewise(PiecewiseCubic::fit(rows, table, interpolation)?)
        }
    })
}

fn invalid(
    kind: &'static str,
    parameter: &'static str,
    value: f64,
    allowed: &'static str,
) -> ProfileError {
    ProfileError::InvalidParameter {
        kind,
        parameter,
        value,
        allowed,
    }
}

fn finite(kind: &'static str, parameter: &'static str, value: f64) -> Result<(), ProfileError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(invalid(kind, parameter, value, "a finite number"))
    }
}

fn positive(kind: &'static str, parameter: &'static str, value: f64) -> Result<(), ProfileError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(kind, parameter, value, "a finite number > 0 (s)"))
    }
}

/// Rows `(line, t, value)` of a CSV table; see [`Profile::Table`] for the format.
fn parse_table(text: &str, table: &str) -> Result<Vec<(usize, f64, f64)>, ProfileError> {
    let mut rows = Vec::new();
    let mut first = true;
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let content = raw.trim();
        if content.is_empty() || content.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = content.split(',').map(str::trim).collect();
        let numbers: Vec<Option<f64>> = fields.iter().map(|f| f.parse::<f64>().ok()).collect();
        // A header is only recognized as a line with no number in it, so that
        // a typo in the first data row is reported rather than skipped.
        if first && numbers.iter().all(Option::is_none) {
            first = false;
            continue;
        }
        first = false;
        let syntax = |message: String| ProfileError::TableSyntax {
            table: table.to_owned(),
            line,
            message,
        };
        if fields.len() != 2 {
            return Err(syntax(format!(
                "{} field(s); expected 2, `t,value`",
                fields.len()
            )));
        }
        let mut pair = [0.0; 2];
        for (k, name) in ["t", "value"].into_iter().enumerate() {
            match numbers[k] {
                Some(x) if x.is_finite() => pair[k] = x,
                Some(_) => {
                    return Err(syntax(format!(
                        "{name} = `{}` is not finite; expected a finite number",
                        fields[k]
                    )));
                }
                None => {
                    return Err(syntax(format!("{name} = `{}` is not a number", fields[k])));
                }
            }
        }
        rows.push((line, pair[0], pair[1]));
    }
    Ok(rows)
}

/// A validated profile, ready to be sampled; built by [`Profile::build`] or
/// [`MotionProfile::from_table`].
#[derive(Clone, Debug, PartialEq)]
pub struct MotionProfile {
    shape: Shape,
}

#[derive(Clone, Debug, PartialEq)]
enum Shape {
    Constant {
        value: f64,
    },
    SpinUp {
        final_value: f64,
        duration: f64,
    },
    SmoothStep {
        from: f64,
        to: f64,
        start: f64,
        duration: f64,
    },
    Sine {
        amplitude: f64,
        angular_frequency: f64,
        phase: f64,
        offset: f64,
    },
    Table(NaturalSpline),
    Piecewise(PiecewiseCubic),
}

impl MotionProfile {
    /// A table profile from times and values in memory: the natural cubic
    /// spline through the points `(times[i], values[i])`, held constant
    /// outside `[times[0], times[last]]`, as [`Profile::Table`] does for a file.
    ///
    /// # Errors
    /// Fewer than two points, non-finite numbers or times not strictly
    /// increasing; the row reported counts from 1.
    ///
    /// # Panics
    /// If `times` and `values` differ in length.
    pub fn from_table(times: &[f64], values: &[f64]) -> Result<Self, ProfileError> {
        Self::from_table_with(times, values, Interpolation::Spline)
    }

    /// [`MotionProfile::from_table`] with any [`Interpolation`].
    ///
    /// # Errors
    /// As [`MotionProfile::from_table`].
    ///
    /// # Panics
    /// If `times` and `values` differ in length.
    pub fn from_table_with(
        times: &[f64],
        values: &[f64],
        interpolation: Interpolation,
    ) -> Result<Self, ProfileError> {
        assert_eq!(
            times.len(),
            values.len(),
            "MotionProfile::from_table: {} times but {} values",
            times.len(),
            values.len()
        );
        let table = "in-memory table";
        let mut rows = Vec::with_capacity(times.len());
        for (k, (&t, &value)) in times.iter().zip(values).enumerate() {
            for (name, x) in [("t", t), ("value", value)] {
                if !x.is_finite() {
                    return Err(ProfileError::TableSyntax {
                        table: table.to_owned(),
                        line: k + 1,
                        message: format!("{name} = {x} is not finite; expected a finite number"),
                    });
                }
            }
            rows.push((k + 1, t, value));
        }
        Ok(MotionProfile {
            shape: table_shape(&rows, table, interpolation)?,
        })
    }

    /// Value, rate and acceleration at time `t` (s). Never fails; a NaN time
    /// gives NaN.
    pub fn sample(&self, t: f64) -> Sample {
        match self.shape {
            Shape::Constant { value } => Sample {
                value,
                rate: 0.0,
                acceleration: 0.0,
            },
            Shape::SpinUp {
                final_value,
                duration,
            } => spin_up(final_value, duration, t),
            Shape::SmoothStep {
                from,
                to,
                start,
                duration,
            } => smooth_step(from, to, start, duration, t),
            Shape::Sine {
                amplitude,
                angular_frequency,
                phase,
                offset,
            } => {
                let (sin, cos) = (angular_frequency * t + phase).sin_cos();
                Sample {
                    value: offset + amplitude * sin,
                    rate: amplitude * angular_frequency * cos,
                    acceleration: -amplitude * angular_frequency * angular_frequency * sin,
                }
            }
            Shape::Table(ref spline) => spline.sample(t),
            Shape::Piecewise(ref pieces) => pieces.sample(t),
        }
    }

    /// Where the profile is not C²: the times its rate or acceleration jump,
    /// and the times its pieces join (where a step-size controller may want to
    /// land even when the joint is smooth).
    pub fn smoothness(&self) -> Smoothness {
        match self.shape {
            Shape::Constant { .. } | Shape::Sine { .. } => Smoothness::default(),
            // Both are built with zero rate and acceleration at their ends:
            // C² joints, only the jerk jumps.
            Shape::SpinUp { duration, .. } => Smoothness {
                jumps: Vec::new(),
                breakpoints: vec![0.0, duration],
            },
            Shape::SmoothStep {
                start, duration, ..
            } => Smoothness {
                jumps: Vec::new(),
                breakpoints: vec![start, start + duration],
            },
            Shape::Table(ref spline) => spline.smoothness(),
            Shape::Piecewise(ref pieces) => pieces.smoothness(),
        }
    }

    /// The exact antiderivative `∫₀ᵗ value(τ) dτ` (negative for t < 0 when
    /// the value is positive), in closed form: the joint's rotation angle from
    /// a spin rate, for the direction of gravity in the joint frame. A table
    /// integrates its cubic pieces exactly and its held end values linearly.
    /// Never fails; a NaN time gives NaN.
    pub fn integral(&self, t: f64) -> f64 {
        match self.shape {
            Shape::Constant { value } => value * t,
            Shape::SpinUp {
                final_value,
                duration,
            } => spin_up_integral(final_value, duration, t),
            Shape::SmoothStep {
                from,
                to,
                start,
                duration,
            } => {
                smooth_step_integral(from, to, start, duration, t)
                    - smooth_step_integral(from, to, start, duration, 0.0)
            }
            Shape::Sine {
                amplitude,
                angular_frequency,
                phase,
                offset,
            } => {
                let oscillation = if angular_frequency == 0.0 {
                    amplitude * phase.sin() * t
                } else {
                    // cos φ − cos(ωt + φ), written as a product so that it
                    // keeps its relative accuracy for small ωt.
                    let half = 0.5 * angular_frequency * t;
                    2.0 * amplitude / angular_frequency * (phase + half).sin() * half.sin()
                };
                offset * t + oscillation
            }
            Shape::Table(ref spline) => {
                spline.integral_from_start(t) - spline.integral_from_start(0.0)
            }
            Shape::Piecewise(ref pieces) => {
                pieces.integral_from_start(t) - pieces.integral_from_start(0.0)
            }
        }
    }
}

/// `∫₀ᵗ` of the spin-up; see [`Profile::SpinUp`]. Zero before the ramp,
/// `ΩsTs/2` over it, then linear.
fn spin_up_integral(final_value: f64, duration: f64, t: f64) -> f64 {
    if t.is_nan() {
        f64::NAN
    } else if t <= 0.0 {
        0.0
    } else if t >= duration {
        final_value * (0.5 * duration + (t - duration))
    } else {
        // (Ωs/Ts)(t²/2 + (Ts/2π)²(cos(2πt/Ts) − 1)), with cos x − 1 = −2 sin²(x/2).
        let radius = duration / TAU;
        let half_sin = (0.5 * t / radius).sin();
        final_value / duration * (0.5 * t * t - 2.0 * radius * radius * half_sin * half_sin)
    }
}

/// An antiderivative of the quintic step, zero at `start`; see
/// [`Profile::SmoothStep`].
fn smooth_step_integral(from: f64, to: f64, start: f64, duration: f64, t: f64) -> f64 {
    let rise = to - from;
    let s = (t - start) / duration;
    // ∫₀ˢ (10σ³ − 15σ⁴ + 6σ⁵) dσ = 5/2 s⁴ − 3 s⁵ + s⁶, which is 1/2 at s = 1.
    let step = if s <= 0.0 {
        0.0
    } else if s >= 1.0 {
        duration * (0.5 + (s - 1.0))
    } else {
        duration * s * s * s * s * (2.5 + s * (-3.0 + s))
    };
    from * (t - start) + rise * step
}

/// Spin-up of Kane, Ryan & Banerjee (1987); see [`Profile::SpinUp`].
fn spin_up(final_value: f64, duration: f64, t: f64) -> Sample {
    if t <= 0.0 {
        Sample::default()
    } else if t >= duration {
        Sample {
            value: final_value,
            rate: 0.0,
            acceleration: 0.0,
        }
    } else {
        let slope = final_value / duration;
        let (sin, cos) = (TAU * t / duration).sin_cos();
        Sample {
            value: slope * (t - duration / TAU * sin),
            rate: slope * (1.0 - cos),
            acceleration: slope * TAU / duration * sin,
        }
    }
}

/// Quintic step; see [`Profile::SmoothStep`].
fn smooth_step(from: f64, to: f64, start: f64, duration: f64, t: f64) -> Sample {
    let s = (t - start) / duration;
    if s <= 0.0 {
        Sample {
            value: from,
            rate: 0.0,
            acceleration: 0.0,
        }
    } else if s >= 1.0 {
        Sample {
            value: to,
            rate: 0.0,
            acceleration: 0.0,
        }
    } else {
        let rise = to - from;
        let r = 1.0 - s;
        Sample {
            value: from + rise * s * s * s * (10.0 + s * (-15.0 + 6.0 * s)),
            rate: rise / duration * 30.0 * s * s * r * r,
            acceleration: rise / (duration * duration) * 60.0 * s * r * (1.0 - 2.0 * s),
        }
    }
}

/// Where a [`MotionProfile`] is less smooth than C², from
/// [`MotionProfile::smoothness`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Smoothness {
    /// Every jump of the rate or the acceleration, in increasing time.
    pub jumps: Vec<Jump>,
    /// Times at which the pieces of a piecewise profile join, in increasing
    /// time, whether the joint is smooth or not. A spline table's interior
    /// nodes are not listed (it is C² there); a linear or pchip table lists
    /// every node.
    pub breakpoints: Vec<f64>,
}

impl Smoothness {
    /// Whether value, rate and acceleration are continuous at all times.
    pub fn is_c2(&self) -> bool {
        self.jumps.is_empty()
    }

    /// Whether value and rate are continuous at all times.
    pub fn is_c1(&self) -> bool {
        self.jumps.iter().all(|j| j.derivative != Derivative::Rate)
    }

    /// Times of the kinks (jumps of the rate or the acceleration), increasing,
    /// each once.
    pub fn kink_times(&self) -> Vec<f64> {
        let mut times: Vec<f64> = self.jumps.iter().map(|j| j.time).collect();
        times.dedup();
        times
    }
}

/// A discontinuity of a profile's derivative.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jump {
    /// When, s.
    pub time: f64,
    /// Which derivative jumps.
    pub derivative: Derivative,
    /// Its value just after minus its value just before.
    pub size: f64,
}

/// A time derivative of a profile.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Derivative {
    /// The first derivative, [`Sample::rate`].
    Rate,
    /// The second derivative, [`Sample::acceleration`].
    Acceleration,
}

impl fmt::Display for Derivative {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Derivative::Rate => "rate",
            Derivative::Acceleration => "acceleration",
        })
    }
}

/// Natural cubic spline (second derivative zero at both ends) through
/// strictly increasing nodes, held constant outside them.
#[derive(Clone, Debug, PartialEq)]
struct NaturalSpline {
    t: Vec<f64>,
    y: Vec<f64>,
    /// Second derivative at each node; 0 at both ends.
    curvature: Vec<f64>,
    /// `∫` of the spline from the first node to each node.
    area: Vec<f64>,
}

impl NaturalSpline {
    /// Fits the spline to rows `(line, t, value)`, checking their number and
    /// order (values are already finite).
    fn fit(rows: &[(usize, f64, f64)], table: &str) -> Result<Self, ProfileError> {
        check_rows(rows, table)?;
        let t: Vec<f64> = rows.iter().map(|r| r.1).collect();
        let y: Vec<f64> = rows.iter().map(|r| r.2).collect();
        let n = t.len();
        // Continuity of the first derivative at the interior nodes gives the
        // tridiagonal system
        //   h[i-1] M[i-1] + 2 (h[i-1] + h[i]) M[i] + h[i] M[i+1]
        //     = 6 ((y[i+1] − y[i])/h[i] − (y[i] − y[i-1])/h[i-1]),
        // with M[0] = M[n-1] = 0; it is strictly diagonally dominant, so the
        // Thomas algorithm needs no pivoting.
        let mut curvature = vec![0.0; n];
        if n > 2 {
            let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
            let slope: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
            let m = n - 2;
            let mut upper = vec![0.0; m];
            let mut rhs = vec![0.0; m];
            for k in 0..m {
                let i = k + 1;
                let lower = if k > 0 { h[i - 1] } else { 0.0 };
                let mut diagonal = 2.0 * (h[i - 1] + h[i]);
                let mut r = 6.0 * (slope[i] - slope[i - 1]);
                if k > 0 {
                    diagonal -= lower * upper[k - 1];
                    r -= lower * rhs[k - 1];
                }
                upper[k] = h[i] / diagonal;
                rhs[k] = r / diagonal;
            }
            for k in (0..m).rev() {
                let next = if k + 1 < m { curvature[k + 2] } else { 0.0 };
                curvature[k + 1] = rhs[k] - upper[k] * next;
            }
        }
        let mut spline = NaturalSpline {
            t,
            y,
            curvature,
            area: vec![0.0; n],
        };
        for i in 0..n - 1 {
            spline.area[i + 1] = spline.area[i] + spline.integrate_piece(i, spline.t[i + 1]);
        }
        Ok(spline)
    }

    fn sample(&self, t: f64) -> Sample {
        let n = self.t.len();
        let (first, last) = (self.t[0], self.t[n - 1]);
        if t < first || t > last || t.is_nan() {
            let value = if t < first {
                self.y[0]
            } else if t > last {
                self.y[n - 1]
            } else {
                f64::NAN
            };
            return Sample {
                value,
                rate: 0.0,
                acceleration: 0.0,
            };
        }
        let i = self.t.partition_point(|&node| node <= t).clamp(1, n - 1) - 1;
        self.sample_piece(i, t)
    }

    /// The cubic of interval `[t[i], t[i+1]]` at `t` (also outside it).
    fn sample_piece(&self, i: usize, t: f64) -> Sample {
        let h = self.t[i + 1] - self.t[i];
        let (m0, m1) = (self.curvature[i], self.curvature[i + 1]);
        let a = self.t[i + 1] - t;
        let b = t - self.t[i];
        let c0 = self.y[i] / h - m0 * h / 6.0;
        let c1 = self.y[i + 1] / h - m1 * h / 6.0;
        Sample {
            value: (m0 * a * a * a + m1 * b * b * b) / (6.0 * h) + c0 * a + c1 * b,
            rate: (m1 * b * b - m0 * a * a) / (2.0 * h) + c1 - c0,
            acceleration: (m0 * a + m1 * b) / h,
        }
    }

    /// `∫` of the cubic of interval `[t[i], t[i+1]]` from `t[i]` to `t`.
    fn integrate_piece(&self, i: usize, t: f64) -> f64 {
        let h = self.t[i + 1] - self.t[i];
        let (m0, m1) = (self.curvature[i], self.curvature[i + 1]);
        let a = self.t[i + 1] - t;
        let b = t - self.t[i];
        let c0 = self.y[i] / h - m0 * h / 6.0;
        let c1 = self.y[i + 1] / h - m1 * h / 6.0;
        // As `a` runs down from h and `b` up from 0: ∫a³ = (h⁴ − a⁴)/4,
        // ∫b³ = b⁴/4, ∫a = (h² − a²)/2, ∫b = b²/2.
        let (a2, b2, h2) = (a * a, b * b, h * h);
        (m0 * (h2 * h2 - a2 * a2) + m1 * b2 * b2) / (24.0 * h) + 0.5 * (c0 * (h2 - a2) + c1 * b2)
    }

    /// `∫` of the spline, held constant outside its nodes, from the first
    /// node to `t` (negative before it).
    fn integral_from_start(&self, t: f64) -> f64 {
        let n = self.t.len();
        let (first, last) = (self.t[0], self.t[n - 1]);
        if t.is_nan() {
            f64::NAN
        } else if t <= first {
            self.y[0] * (t - first)
        } else if t >= last {
            self.area[n - 1] + self.y[n - 1] * (t - last)
        } else {
            let i = self.t.partition_point(|&node| node <= t).clamp(1, n - 1) - 1;
            self.area[i] + self.integrate_piece(i, t)
        }
    }

    fn smoothness(&self) -> Smoothness {
        let n = self.t.len();
        let (first, last) = (self.t[0], self.t[n - 1]);
        let start = self.sample_piece(0, first);
        let end = self.sample_piece(n - 2, last);
        // Relative tolerance: a flat table gives end slopes that are exactly
        // zero, a nearly flat one only rounding noise.
        let range = self.y.iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v))
            - self.y.iter().fold(f64::INFINITY, |m, &v| m.min(v));
        let span = last - first;
        let mut jumps = Vec::new();
        for (time, derivative, size, scale) in [
            (first, Derivative::Rate, start.rate, range / span),
            (
                first,
                Derivative::Acceleration,
                start.acceleration,
                range / (span * span),
            ),
            (last, Derivative::Rate, -end.rate, range / span),
            (
                last,
                Derivative::Acceleration,
                -end.acceleration,
                range / (span * span),
            ),
        ] {
            if size.abs() > 1e-12 * scale {
                jumps.push(Jump {
                    time,
                    derivative,
                    size,
                });
            }
        }
        Smoothness {
            jumps,
            breakpoints: vec![first, last],
        }
    }
}

/// A piecewise cubic through strictly increasing nodes, each piece
/// `y[i] + b[i] s + c[i] s² + d[i] s³` in `s = t − t[i]`, held constant
/// outside the nodes: the linear and the pchip interpolants of a table.
#[derive(Clone, Debug, PartialEq)]
struct PiecewiseCubic {
    t: Vec<f64>,
    y: Vec<f64>,
    /// Coefficients `[b, c, d]` of each piece.
    coefficients: Vec<[f64; 3]>,
    /// `∫` from the first node to each node.
    area: Vec<f64>,
}

impl PiecewiseCubic {
    /// Fits the interpolant to rows `(line, t, value)`, checking their number
    /// and order (values are already finite).
    fn fit(
        rows: &[(usize, f64, f64)],
        table: &str,
        interpolation: Interpolation,
    ) -> Result<Self, ProfileError> {
        check_rows(rows, table)?;
        let t: Vec<f64> = rows.iter().map(|r| r.1).collect();
        let y: Vec<f64> = rows.iter().map(|r| r.2).collect();
        let n = t.len();
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let secant: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
        let coefficients: Vec<[f64; 3]> = match interpolation {
            Interpolation::Linear | Interpolation::Spline => {
                secant.iter().map(|&s| [s, 0.0, 0.0]).collect()
            }
            Interpolation::Pchip => {
                let slopes = pchip_slopes(&h, &secant);
                (0..n - 1)
                    .map(|i| {
                        // The cubic Hermite piece of values y[i], y[i+1] and
                        // slopes d0, d1 over the width h.
                        let (d0, d1, s, w) = (slopes[i], slopes[i + 1], secant[i], h[i]);
                        [
                            d0,
                            (3.0 * s - 2.0 * d0 - d1) / w,
                            (d0 + d1 - 2.0 * s) / (w * w),
                        ]
                    })
                    .collect()
            }
        };
        let mut pieces = PiecewiseCubic {
            t,
            y,
            coefficients,
            area: vec![0.0; n],
        };
        for i in 0..n - 1 {
            pieces.area[i + 1] = pieces.area[i] + pieces.integrate_piece(i, h[i]);
        }
        Ok(pieces)
    }

    fn sample(&self, t: f64) -> Sample {
        let n = self.t.len();
        let (first, last) = (self.t[0], self.t[n - 1]);
        if t < first || t > last || t.is_nan() {
            let value = if t < first {
                self.y[0]
            } else if t > last {
                self.y[n - 1]
            } else {
                f64::NAN
            };
            return Sample {
                value,
                rate: 0.0,
                acceleration: 0.0,
            };
        }
        let i = self.t.partition_point(|&node| node <= t).clamp(1, n - 1) - 1;
        self.sample_piece(i, t)
    }

    /// The cubic of interval `[t[i], t[i+1]]` at `t` (also outside it).
    fn sample_piece(&self, i: usize, t: f64) -> Sample {
        let [b, c, d] = self.coefficients[i];
        let s = t - self.t[i];
        Sample {
            value: self.y[i] + s * (b + s * (c + s * d)),
            rate: b + s * (2.0 * c + 3.0 * s * d),
            acceleration: 2.0 * c + 6.0 * s * d,
        }
    }

    /// `∫` of piece `i` from `t[i]` to `t[i] + s`.
    fn integrate_piece(&self, i: usize, s: f64) -> f64 {
        let [b, c, d] = self.coefficients[i];
        s * (self.y[i] + s * (b / 2.0 + s * (c / 3.0 + s * d / 4.0)))
    }

    /// `∫` of the interpolant, held constant outside its nodes, from the
    /// first node to `t` (negative before it).
    fn integral_from_start(&self, t: f64) -> f64 {
        let n = self.t.len();
        let (first, last) = (self.t[0], self.t[n - 1]);
        if t.is_nan() {
            f64::NAN
        } else if t <= first {
            self.y[0] * (t - first)
        } else if t >= last {
            self.area[n - 1] + self.y[n - 1] * (t - last)
        } else {
            let i = self.t.partition_point(|&node| node <= t).clamp(1, n - 1) - 1;
            self.area[i] + self.integrate_piece(i, t - self.t[i])
        }
    }

    /// The jumps of rate and acceleration at every node (the held ends
    /// included), relative to the data's range: a linear table's rate jumps
    /// at its interior rows, a pchip table's acceleration.
    fn smoothness(&self) -> Smoothness {
        let n = self.t.len();
        let range = self.y.iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v))
            - self.y.iter().fold(f64::INFINITY, |m, &v| m.min(v));
        let span = self.t[n - 1] - self.t[0];
        let mut jumps = Vec::new();
        for k in 0..n {
            let before = if k == 0 {
                Sample::default()
            } else {
                self.sample_piece(k - 1, self.t[k])
            };
            let after = if k == n - 1 {
                Sample::default()
            } else {
                self.sample_piece(k, self.t[k])
            };
            for (derivative, size, scale) in [
                (Derivative::Rate, after.rate - before.rate, range / span),
                (
                    Derivative::Acceleration,
                    after.acceleration - before.acceleration,
                    range / (span * span),
                ),
            ] {
                if size.abs() > 1e-12 * scale {
                    jumps.push(Jump {
                        time: self.t[k],
                        derivative,
                        size,
                    });
                }
            }
        }
        Smoothness {
            jumps,
            breakpoints: self.t.clone(),
        }
    }
}

/// The slopes at the nodes of the monotone cubic Hermite interpolant
/// (Fritsch & Carlson 1980) from the widths `h` and secants `secant` of the
/// intervals: zero where the secants change sign or one is zero, else the
/// weighted harmonic mean of Fritsch & Butland (1984), which keeps every
/// piece monotone; at the ends the one-sided three-point estimate, limited
/// to keep its sign and magnitude monotone (Moler, *Numerical Computing with
/// MATLAB*, `pchip`). Two nodes: the straight line.
fn pchip_slopes(h: &[f64], secant: &[f64]) -> Vec<f64> {
    let intervals = secant.len();
    if intervals == 1 {
        return vec![secant[0]; 2];
    }
    let mut slopes = vec![0.0; intervals + 1];
    for k in 1..intervals {
        let (left, right) = (secant[k - 1], secant[k]);
        if left * right > 0.0 {
            let w1 = 2.0 * h[k] + h[k - 1];
            let w2 = h[k] + 2.0 * h[k - 1];
            slopes[k] = (w1 + w2) / (w1 / left + w2 / right);
        }
    }
    let end = |h0: f64, h1: f64, s0: f64, s1: f64| {
        let d = ((2.0 * h0 + h1) * s0 - h0 * s1) / (h0 + h1);
        if d.signum() != s0.signum() || s0 == 0.0 {
            0.0
        } else if s0.signum() != s1.signum() && d.abs() > (3.0 * s0).abs() {
            3.0 * s0
        } else {
            d
        }
    };
    slopes[0] = end(h[0], h[1], secant[0], secant[1]);
    slopes[intervals] = end(
        h[intervals - 1],
        h[intervals - 2],
        secant[intervals - 1],
        secant[intervals - 2],
    );
    slopes
}

/// Checks that rows `(line, t, value)` are at least two with strictly
/// increasing times.
fn check_rows(rows: &[(usize, f64, f64)], table: &str) -> Result<(), ProfileError> {
    if rows.len() < 2 {
        return Err(ProfileError::TableTooShort {
            table: table.to_owned(),
            rows: rows.len(),
        });
    }
    for pair in rows.windows(2) {
        let ((_, previous, _), (line, time, _)) = (pair[0], pair[1]);
        if time <= previous {
            return Err(ProfileError::TableNotIncreasing {
                table: table.to_owned(),
                line,
                previous,
                time,
            });
        }
    }
    Ok(())
}

impl MotionProfile {
    /// A constant profile.
    pub fn constant(value: f64) -> Self {
        MotionProfile {
            shape: Shape::Constant { value },
        }
    }

    /// Whether the profile has the same value at all times (a `constant`
    /// kind): a quantity it drives needs no update while simulating.
    pub fn is_constant(&self) -> bool {
        matches!(self.shape, Shape::Constant { .. })
    }

    /// The angular frequency of a `sine` profile with a non-zero
    /// amplitude, rad/s (`None` for the other kinds).
    pub fn angular_frequency(&self) -> Option<f64> {
        match self.shape {
            Shape::Sine {
                amplitude,
                angular_frequency,
                ..
            } if amplitude != 0.0 && angular_frequency != 0.0 => Some(angular_frequency.abs()),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    // A helper free of runtime types: the tests crate's copy of flexbeam is
    // another crate than this one, so only such helpers can be shared here.

    /// A fresh temporary directory of this process.
    fn temp_dir(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("flexbeam-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("the temporary directory is writable");
        dir
    }

    fn build(profile: Profile) -> MotionProfile {
        profile.build(Path::new(".")).expect("valid profile")
    }

    fn profiles() -> Vec<(&'static str, MotionProfile)> {
        vec![
            ("constant", build(Profile::Constant { value: 2.5 })),
            (
                "spin-up",
                build(Profile::SpinUp {
                    final_value: 4.0,
                    duration: 15.0,
                }),
            ),
            (
                "smooth-step",
                build(Profile::SmoothStep {
                    from: -1.0,
                    to: 3.0,
                    start: 2.0,
                    duration: 5.0,
                }),
            ),
            (
                "sine",
                build(Profile::Sine {
                    amplitude: 0.7,
                    frequency: 0.3,
                    phase: 0.4,
                    offset: 1.0,
                }),
            ),
            (
                "table",
                MotionProfile::from_table(
                    &[0.0, 1.0, 2.5, 3.0, 5.0, 8.0],
                    &[0.0, 0.5, 2.0, 1.5, 1.0, 3.0],
                )
                .unwrap(),
            ),
            (
                "linear table",
                MotionProfile::from_table_with(
                    &[0.0, 1.0, 2.5, 3.0, 5.0, 8.0],
                    &[0.0, 0.5, 2.0, 1.5, 1.0, 3.0],
                    Interpolation::Linear,
                )
                .unwrap(),
            ),
            (
                "pchip table",
                MotionProfile::from_table_with(
                    &[0.0, 1.0, 2.5, 3.0, 5.0, 8.0],
                    &[0.0, 0.5, 2.0, 1.5, 1.0, 3.0],
                    Interpolation::Pchip,
                )
                .unwrap(),
            ),
        ]
    }

    /// A length table that rises in steps: flat, a quick rise, flat.
    const STEP_TIMES: [f64; 8] = [0.0, 1.0, 2.0, 2.5, 3.0, 3.5, 5.0, 6.0];
    const STEP_VALUES: [f64; 8] = [2.0, 2.0, 2.0, 2.6, 5.0, 5.2, 5.2, 5.2];

    #[test]
    fn pchip_keeps_monotone_data_within_its_range_and_monotone() {
        let pchip = MotionProfile::from_table_with(&STEP_TIMES, &STEP_VALUES, Interpolation::Pchip)
            .unwrap();
        let (lo, hi) = (2.0, 5.2);
        for k in 0..=6000 {
            let t = -0.5 + 7.0 * k as f64 / 6000.0;
            let s = pchip.sample(t);
            assert!(
                (lo..=hi).contains(&s.value),
                "t = {t}: {} outside the data's range",
                s.value
            );
            assert!(s.rate >= 0.0, "t = {t}: rate {} < 0", s.rate);
        }
        // Between every two rows it stays between their values.
        for i in 0..STEP_TIMES.len() - 1 {
            let (a, b) = (STEP_VALUES[i], STEP_VALUES[i + 1]);
            for k in 0..=100 {
                let t = STEP_TIMES[i] + (STEP_TIMES[i + 1] - STEP_TIMES[i]) * k as f64 / 100.0;
                let v = pchip.sample(t).value;
                assert!(
                    a - 1e-14 <= v && v <= b + 1e-14,
                    "piece {i} at t = {t}: {v}"
                );
            }
        }
        // The natural spline through the same rows dips below them: the
        // reason for pchip.
        let spline = MotionProfile::from_table(&STEP_TIMES, &STEP_VALUES).unwrap();
        let lowest = (0..=6000)
            .map(|k| spline.sample(6.0 * k as f64 / 6000.0).value)
            .fold(f64::INFINITY, f64::min);
        assert!(lowest < lo - 1e-3, "spline minimum {lowest}");
        // Decreasing data: the mirror image.
        let falling: Vec<f64> = STEP_VALUES.iter().map(|v| -v).collect();
        let down =
            MotionProfile::from_table_with(&STEP_TIMES, &falling, Interpolation::Pchip).unwrap();
        for k in 0..=600 {
            let t = 6.0 * k as f64 / 600.0;
            assert!(down.sample(t).rate <= 0.0, "t = {t}");
            assert!((down.sample(t).value + pchip.sample(t).value).abs() < 1e-14);
        }
    }

    #[test]
    fn pchip_and_linear_reproduce_linear_data_exactly() {
        let t = [-1.0, 0.5, 0.75, 2.0, 4.0];
        let line = |t: f64| 3.0 - 1.5 * t;
        let y: Vec<f64> = t.iter().map(|&t| line(t)).collect();
        for interpolation in [Interpolation::Pchip, Interpolation::Linear] {
            let p = MotionProfile::from_table_with(&t, &y, interpolation).unwrap();
            for k in 0..=100 {
                let tk = -1.0 + 0.05 * k as f64;
                let s = p.sample(tk);
                assert!(
                    (s.value - line(tk)).abs() < 1e-13,
                    "{interpolation:?} t = {tk}"
                );
                assert!((s.rate + 1.5).abs() < 1e-13, "{interpolation:?} t = {tk}");
                assert!(s.acceleration.abs() < 1e-12, "{interpolation:?} t = {tk}");
            }
            // Inside the table only the held ends are kinks.
            assert_eq!(
                p.smoothness().kink_times(),
                vec![-1.0, 4.0],
                "{interpolation:?}"
            );
        }
    }

    #[test]
    fn pchip_is_c1_at_the_rows_and_linear_is_c0() {
        let t = [0.0, 1.0, 2.5, 3.0, 5.0, 8.0];
        let y = [0.0, 0.5, 2.0, 1.5, 1.0, 3.0];
        let Shape::Piecewise(pchip) = MotionProfile::from_table_with(&t, &y, Interpolation::Pchip)
            .unwrap()
            .shape
        else {
            unreachable!()
        };
        let mut acceleration_jumps = 0;
        for i in 1..t.len() - 1 {
            let left = pchip.sample_piece(i - 1, t[i]);
            let right = pchip.sample_piece(i, t[i]);
            assert!((left.value - y[i]).abs() < 1e-13 && (right.value - y[i]).abs() < 1e-13);
            assert!((left.rate - right.rate).abs() < 1e-13, "rate at row {i}");
            acceleration_jumps +=
                usize::from((left.acceleration - right.acceleration).abs() > 1e-9);
        }
        // The data's extrema (rows 2 and 4) get a zero slope.
        assert_eq!(pchip.sample_piece(2, 2.5).rate, 0.0);
        assert_eq!(pchip.sample_piece(4, 5.0).rate, 0.0);
        // C¹ but not C²: the smoothness report lists the acceleration jumps
        // at the rows and no rate jump inside the table.
        let smoothness = MotionProfile::from_table_with(&t, &y, Interpolation::Pchip)
            .unwrap()
            .smoothness();
        assert!(acceleration_jumps > 0);
        assert!(
            smoothness
                .jumps
                .iter()
                .all(|j| j.derivative == Derivative::Acceleration
                    || j.time == 0.0
                    || j.time == 8.0)
        );
        assert_eq!(smoothness.breakpoints, t.to_vec());
        // Linear: continuous values, the rate jumps at every interior row.
        let linear = MotionProfile::from_table_with(&t, &y, Interpolation::Linear).unwrap();
        let rate_jumps: Vec<f64> = linear
            .smoothness()
            .jumps
            .iter()
            .filter(|j| j.derivative == Derivative::Rate)
            .map(|j| j.time)
            .collect();
        assert_eq!(rate_jumps, t.to_vec());
        assert!((linear.sample(1.75).value - 1.25).abs() < 1e-14);
        assert_eq!(linear.sample(1.75).acceleration, 0.0);
    }

    #[test]
    fn table_interpolation_is_read_from_the_scene_table() {
        let dir = temp_dir("motion-interpolation");
        std::fs::write(dir.join("l.csv"), "0,1\n1,1\n2,3\n3,3\n").unwrap();
        let read = |text: &str| -> MotionProfile {
            let scene: Scene = toml::from_str(text).unwrap();
            scene.spin.build(&dir).unwrap()
        };
        let spline = read("spin = { kind = \"table\", file = \"l.csv\" }");
        let pchip =
            read("spin = { kind = \"table\", file = \"l.csv\", interpolation = \"pchip\" }");
        let linear =
            read("spin = { kind = \"table\", file = \"l.csv\", interpolation = \"linear\" }");
        // The spline overshoots the flat end rows, pchip and linear do not.
        assert!(spline.sample(2.5).value > 3.0 + 1e-3);
        assert!((pchip.sample(2.5).value - 3.0).abs() < 1e-14);
        assert!((linear.sample(1.5).value - 2.0).abs() < 1e-14);
        assert!(
            toml::from_str::<Scene>(
                "spin = { kind = \"table\", file = \"l.csv\", interpolation = \"cubic\" }"
            )
            .is_err()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Times in [-2, 20] avoiding a table's end nodes, where its rate jumps.
    fn times() -> impl Iterator<Item = f64> {
        (0..=440)
            .map(|k| -2.0 + 0.05 * k as f64 + 0.0123)
            .filter(|t| (t - 0.0f64).abs() > 1e-3 && (t - 8.0f64).abs() > 1e-3)
    }

    #[test]
    fn rate_and_acceleration_match_central_differences() {
        let h = 1e-5;
        for (name, profile) in profiles() {
            for t in times() {
                let s = profile.sample(t);
                let (before, after) = (profile.sample(t - h), profile.sample(t + h));
                let rate = (after.value - before.value) / (2.0 * h);
                let acceleration = (after.rate - before.rate) / (2.0 * h);
                assert!(
                    (rate - s.rate).abs() < 1e-6 * (1.0 + s.rate.abs()),
                    "{name} at t = {t}: rate {} but difference quotient {rate}",
                    s.rate
                );
                assert!(
                    (acceleration - s.acceleration).abs() < 1e-6 * (1.0 + s.acceleration.abs()),
                    "{name} at t = {t}: acceleration {} but difference quotient {acceleration}",
                    s.acceleration
                );
            }
        }
    }

    /// `∫₀ᵗ` of `sample(τ).value` by composite 5-point Gauss-Legendre,
    /// split at the profile's breakpoints so that every panel is smooth.
    fn quadrature(profile: &MotionProfile, t: f64) -> f64 {
        const NODES: [f64; 5] = [
            -0.906_179_845_938_664,
            -0.538_469_310_105_683,
            0.0,
            0.538_469_310_105_683,
            0.906_179_845_938_664,
        ];
        const WEIGHTS: [f64; 5] = [
            0.236_926_885_056_189,
            0.478_628_670_499_366,
            0.568_888_888_888_889,
            0.478_628_670_499_366,
            0.236_926_885_056_189,
        ];
        let (low, high) = (t.min(0.0), t.max(0.0));
        let mut cuts = vec![low, high];
        cuts.extend(
            profile
                .smoothness()
                .breakpoints
                .into_iter()
                .filter(|&b| low < b && b < high),
        );
        cuts.sort_by(f64::total_cmp);
        let mut sum = 0.0;
        for pair in cuts.windows(2) {
            let panels = 400;
            let width = (pair[1] - pair[0]) / panels as f64;
            for k in 0..panels {
                let middle = pair[0] + (k as f64 + 0.5) * width;
                for (x, w) in NODES.iter().zip(WEIGHTS) {
                    sum += w * 0.5 * width * profile.sample(middle + 0.5 * width * x).value;
                }
            }
        }
        if t < 0.0 { -sum } else { sum }
    }

    #[test]
    fn integral_matches_quadrature_of_the_value() {
        let mut profiles = profiles();
        profiles.push((
            "smooth-step starting before 0",
            build(Profile::SmoothStep {
                from: 2.0,
                to: -1.0,
                start: -1.5,
                duration: 4.0,
            }),
        ));
        profiles.push((
            "table starting after 0",
            MotionProfile::from_table(&[1.0, 2.0, 4.0, 4.5], &[5.0, 6.0, 4.0, 4.2]).unwrap(),
        ));
        profiles.push((
            "frozen sine",
            build(Profile::Sine {
                amplitude: 0.5,
                frequency: 0.0,
                phase: 1.0,
                offset: 0.25,
            }),
        ));
        for (name, profile) in &profiles {
            for t in [
                -3.0, -0.4, 0.0, 1e-3, 0.7, 2.5, 5.0, 7.5, 8.0, 11.3, 15.0, 19.9,
            ] {
                let exact = profile.integral(t);
                let numeric = quadrature(profile, t);
                assert!(
                    (exact - numeric).abs() < 1e-11 * (1.0 + numeric.abs()),
                    "{name} at t = {t}: integral {exact} but quadrature {numeric}"
                );
            }
        }
    }

    #[test]
    fn integral_rate_is_the_value() {
        let h = 1e-5;
        for (name, profile) in profiles() {
            for t in times() {
                let rate = (profile.integral(t + h) - profile.integral(t - h)) / (2.0 * h);
                let value = profile.sample(t).value;
                assert!(
                    (rate - value).abs() < 1e-8 * (1.0 + value.abs()),
                    "{name} at t = {t}: difference quotient {rate} but value {value}"
                );
            }
        }
    }

    #[test]
    fn spin_up_angle_is_half_the_final_rate_times_duration_at_the_end_of_the_ramp() {
        let p = build(Profile::SpinUp {
            final_value: 6.0,
            duration: 15.0,
        });
        assert!((p.integral(15.0) - 45.0).abs() < 1e-12);
        assert!((p.integral(20.0) - 75.0).abs() < 1e-12);
        assert_eq!(p.integral(-2.0), 0.0);
        assert!(p.integral(f64::NAN).is_nan());
        // Near the start the angle grows like (Ωs/Ts)(2π/Ts)² t⁴/24.
        let t: f64 = 1e-3;
        let leading = 6.0 / 15.0 * (TAU / 15.0).powi(2) * t.powi(4) / 24.0;
        assert!((p.integral(t) - leading).abs() < 1e-3 * leading);
    }

    #[test]
    fn spin_up_reaches_final_exactly_at_duration_and_stays() {
        let p = build(Profile::SpinUp {
            final_value: 6.0,
            duration: 15.0,
        });
        for t in [15.0, 15.0 + 1e-12, 16.0, 100.0, 1e9] {
            let s = p.sample(t);
            assert_eq!(
                s,
                Sample {
                    value: 6.0,
                    rate: 0.0,
                    acceleration: 0.0
                }
            );
        }
        for t in [-1.0, 0.0] {
            assert_eq!(p.sample(t), Sample::default());
        }
        // Kane, Ryan & Banerjee: Ω(Ts/2) = Ωs/2, with the steepest rate 2Ωs/Ts.
        let mid = p.sample(7.5);
        assert!((mid.value - 3.0).abs() < 1e-14);
        assert!((mid.rate - 2.0 * 6.0 / 15.0).abs() < 1e-14);
        assert!(mid.acceleration.abs() < 1e-14);
    }

    #[test]
    fn spin_up_is_c2_at_both_ends() {
        let p = build(Profile::SpinUp {
            final_value: 4.0,
            duration: 15.0,
        });
        for end in [0.0, 15.0] {
            let (before, after) = (p.sample(end - 1e-9), p.sample(end + 1e-9));
            assert!((before.value - after.value).abs() < 1e-12);
            assert!((before.rate - after.rate).abs() < 1e-12);
            assert!((before.acceleration - after.acceleration).abs() < 1e-9);
        }
        let smoothness = p.smoothness();
        assert!(smoothness.is_c2());
        assert_eq!(smoothness.breakpoints, vec![0.0, 15.0]);
    }

    #[test]
    fn smooth_step_holds_its_ends_with_zero_rate_and_acceleration() {
        let p = build(Profile::SmoothStep {
            from: -1.0,
            to: 3.0,
            start: 2.0,
            duration: 5.0,
        });
        let flat = |value| Sample {
            value,
            rate: 0.0,
            acceleration: 0.0,
        };
        assert_eq!(p.sample(2.0), flat(-1.0));
        assert_eq!(p.sample(-10.0), flat(-1.0));
        assert_eq!(p.sample(7.0), flat(3.0));
        assert_eq!(p.sample(70.0), flat(3.0));
        let mid = p.sample(4.5);
        assert!((mid.value - 1.0).abs() < 1e-14);
        assert!((mid.rate - 4.0 / 5.0 * 30.0 / 16.0).abs() < 1e-14);
        assert!(mid.acceleration.abs() < 1e-14);
        for end in [2.0, 7.0] {
            let near = p.sample(end + if end == 2.0 { 1e-7 } else { -1e-7 });
            assert!(near.rate.abs() < 1e-10 && near.acceleration.abs() < 1e-5);
        }
        assert!(p.smoothness().is_c2());
        assert_eq!(p.smoothness().breakpoints, vec![2.0, 7.0]);
    }

    #[test]
    fn sine_and_constant_are_smooth_everywhere() {
        for (name, p) in profiles() {
            if name == "sine" || name == "constant" {
                assert_eq!(p.smoothness(), Smoothness::default(), "{name}");
            }
        }
        let p = build(Profile::Sine {
            amplitude: 2.0,
            frequency: 0.25,
            phase: 0.0,
            offset: 1.0,
        });
        // A quarter period: the peak.
        let s = p.sample(1.0);
        assert!((s.value - 3.0).abs() < 1e-14 && s.rate.abs() < 1e-14);
        assert!((s.acceleration + 2.0 * (TAU * 0.25f64).powi(2)).abs() < 1e-13);
    }

    #[test]
    fn spline_passes_through_the_table_nodes() {
        let t = [0.0, 1.0, 2.5, 3.0, 5.0, 8.0];
        let y = [0.0, 0.5, 2.0, 1.5, 1.0, 3.0];
        let p = MotionProfile::from_table(&t, &y).unwrap();
        for (&ti, &yi) in t.iter().zip(&y) {
            assert!((p.sample(ti).value - yi).abs() < 1e-14, "node t = {ti}");
        }
    }

    #[test]
    fn spline_is_c2_at_interior_nodes() {
        let t = [0.0, 1.0, 2.5, 3.0, 5.0, 8.0];
        let y = [0.0, 0.5, 2.0, 1.5, 1.0, 3.0];
        let Shape::Table(spline) = MotionProfile::from_table(&t, &y).unwrap().shape else {
            unreachable!()
        };
        for i in 1..t.len() - 1 {
            let left = spline.sample_piece(i - 1, t[i]);
            let right = spline.sample_piece(i, t[i]);
            assert!(
                (left.value - right.value).abs() < 1e-13,
                "value at node {i}"
            );
            assert!((left.rate - right.rate).abs() < 1e-13, "rate at node {i}");
            assert!(
                (left.acceleration - right.acceleration).abs() < 1e-12,
                "acceleration at node {i}"
            );
        }
        // Natural end conditions.
        assert!(spline.sample_piece(0, 0.0).acceleration.abs() < 1e-14);
        assert!(spline.sample_piece(4, 8.0).acceleration.abs() < 1e-14);
    }

    #[test]
    fn spline_reproduces_linear_data_exactly() {
        let t = [-1.0, 0.5, 0.75, 2.0, 4.0];
        let line = |t: f64| 3.0 - 1.5 * t;
        let y: Vec<f64> = t.iter().map(|&t| line(t)).collect();
        let p = MotionProfile::from_table(&t, &y).unwrap();
        for k in 0..=100 {
            let tk = -1.0 + 0.05 * k as f64;
            let s = p.sample(tk);
            assert!((s.value - line(tk)).abs() < 1e-13, "t = {tk}");
            assert!((s.rate + 1.5).abs() < 1e-13, "t = {tk}");
            assert!(s.acceleration.abs() < 1e-12, "t = {tk}");
        }
    }

    #[test]
    fn spline_converges_to_a_smooth_function_inside_the_table() {
        // Away from the ends the natural end condition's error decays, and a
        // cubic spline is fourth-order accurate.
        let error = |nodes: usize| {
            let t: Vec<f64> = (0..nodes)
                .map(|k| 3.0 * k as f64 / (nodes - 1) as f64)
                .collect();
            let y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
            let p = MotionProfile::from_table(&t, &y).unwrap();
            (0..=100)
                .map(|k| 1.0 + 0.01 * k as f64)
                .map(|t| (p.sample(t).value - t.sin()).abs())
                .fold(0.0, f64::max)
        };
        let (coarse, fine) = (error(31), error(61));
        assert!(fine < 1e-6, "error {fine}");
        assert!(coarse / fine > 12.0, "ratio {}", coarse / fine);
    }

    #[test]
    fn table_holds_its_end_values_outside_its_range() {
        let p = MotionProfile::from_table(&[1.0, 2.0, 4.0], &[5.0, 6.0, 4.0]).unwrap();
        let flat = |value| Sample {
            value,
            rate: 0.0,
            acceleration: 0.0,
        };
        assert_eq!(p.sample(0.999), flat(5.0));
        assert_eq!(p.sample(-1e6), flat(5.0));
        assert_eq!(p.sample(4.001), flat(4.0));
        let smoothness = p.smoothness();
        assert!(!smoothness.is_c1() && !smoothness.is_c2());
        assert_eq!(smoothness.kink_times(), vec![1.0, 4.0]);
        assert!(
            smoothness
                .jumps
                .iter()
                .all(|j| j.derivative == Derivative::Rate)
        );
        let start = p.sample(1.0).rate;
        assert_eq!(smoothness.jumps[0].size, start);
        // A flat table has no kink at all.
        let flat_table = MotionProfile::from_table(&[0.0, 1.0, 2.0], &[3.0; 3]).unwrap();
        assert!(flat_table.smoothness().is_c2());
    }

    #[test]
    fn table_file_is_read_relative_to_the_base_directory() {
        let dir = temp_dir("motion-read");
        std::fs::write(
            dir.join("omega.csv"),
            "time, omega\n# spin rate\n0, 0\n\n1.0, 2.0\n3 ,2.0\n",
        )
        .unwrap();
        let p = Profile::Table {
            file: "omega.csv".into(),
            interpolation: Interpolation::Spline,
        }
        .build(&dir)
        .unwrap();
        assert!((p.sample(1.0).value - 2.0).abs() < 1e-14);
        assert_eq!(p.sample(5.0).value, 2.0);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn table_errors_name_file_line_and_problem() {
        let dir = temp_dir("motion-errors");
        let cases = [
            (
                "bad-number.csv",
                "t,value\n0,1\n1,x2\n",
                "line 3: value = `x2` is not a number",
            ),
            (
                "typo-first.csv",
                "0,1\n1.O,2\n",
                "line 2: t = `1.O` is not a number",
            ),
            ("three.csv", "0,1,2\n", "line 1: 3 field(s); expected 2"),
            (
                "nan.csv",
                "0,1\n1,nan\n",
                "line 2: value = `nan` is not finite",
            ),
            ("short.csv", "t,value\n0,1\n", "1 row(s); at least 2 rows"),
            (
                "order.csv",
                "0,1\n1,2\n1,3\n",
                "line 3: t = 1 does not follow t = 1; times must increase strictly",
            ),
        ];
        for (file, text, expected) in cases {
            std::fs::write(dir.join(file), text).unwrap();
            let error = Profile::Table {
                file: file.into(),
                interpolation: Interpolation::Spline,
            }
            .build(&dir)
            .unwrap_err()
            .to_string();
            assert!(error.contains(file), "{error}");
            assert!(error.contains(expected), "{file}: {error}");
        }
        let missing = Profile::Table {
            file: "missing.csv".into(),
            interpolation: Interpolation::Pchip,
        }
        .build(&dir)
        .unwrap_err();
        assert!(matches!(missing, ProfileError::TableRead { .. }));
        assert!(missing.to_string().contains("missing.csv"), "{missing}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn invalid_parameters_are_named_with_value_and_allowed_range() {
        let cases = [
            (
                Profile::SpinUp {
                    final_value: 4.0,
                    duration: 0.0,
                },
                "`spin-up` profile: `duration` = 0 is not allowed; it must be a finite number > 0",
            ),
            (
                Profile::SpinUp {
                    final_value: f64::NAN,
                    duration: 15.0,
                },
                "`spin-up` profile: `final` = NaN is not allowed; it must be a finite number",
            ),
            (
                Profile::SmoothStep {
                    from: 0.0,
                    to: 1.0,
                    start: 0.0,
                    duration: -2.0,
                },
                "`smooth-step` profile: `duration` = -2 is not allowed",
            ),
            (
                Profile::SmoothStep {
                    from: 0.0,
                    to: f64::INFINITY,
                    start: 0.0,
                    duration: 1.0,
                },
                "`to` = inf",
            ),
            (
                Profile::Sine {
                    amplitude: 1.0,
                    frequency: -1.0,
                    phase: 0.0,
                    offset: 0.0,
                },
                "`sine` profile: `frequency` = -1 is not allowed; it must be a finite number ≥ 0 (Hz)",
            ),
            (
                Profile::Constant { value: f64::NAN },
                "`constant` profile: `value` = NaN",
            ),
        ];
        for (profile, expected) in cases {
            let error = profile.build(Path::new(".")).unwrap_err().to_string();
            assert!(error.contains(expected), "{error}");
        }
        let error = MotionProfile::from_table(&[0.0, 1.0, 0.5], &[0.0; 3]).unwrap_err();
        assert!(
            error.to_string().contains("in-memory table, line 3"),
            "{error}"
        );
    }

    #[derive(Debug, PartialEq, serde::Deserialize, serde::Serialize)]
    struct Scene {
        spin: Profile,
    }

    #[test]
    fn every_kind_round_trips_through_toml() {
        let kinds = [
            Profile::Constant { value: 2.0 },
            Profile::SpinUp {
                final_value: 4.0,
                duration: 15.0,
            },
            Profile::SmoothStep {
                from: 0.0,
                to: 1.5,
                start: 1.0,
                duration: 2.0,
            },
            Profile::Sine {
                amplitude: 0.1,
                frequency: 2.0,
                phase: 0.5,
                offset: 0.25,
            },
            Profile::Table {
                file: "tables/omega.csv".into(),
                interpolation: Interpolation::Spline,
            },
            Profile::Table {
                file: "tables/length.csv".into(),
                interpolation: Interpolation::Pchip,
            },
            Profile::Table {
                file: "tables/length.csv".into(),
                interpolation: Interpolation::Linear,
            },
        ];
        for profile in kinds {
            let scene = Scene { spin: profile };
            let text = toml::to_string(&scene).unwrap();
            let back: Scene = toml::from_str(&text).unwrap();
            assert_eq!(back, scene, "{text}");
        }
    }

    #[test]
    fn toml_uses_kebab_case_kinds_final_and_defaults() {
        let scene: Scene =
            toml::from_str("[spin]\nkind = \"spin-up\"\nfinal = 6.0\nduration = 15.0\n").unwrap();
        assert_eq!(
            scene.spin,
            Profile::SpinUp {
                final_value: 6.0,
                duration: 15.0
            }
        );
        let scene: Scene =
            toml::from_str("spin = { kind = \"sine\", amplitude = 1.0, frequency = 0.5 }").unwrap();
        assert_eq!(
            scene.spin,
            Profile::Sine {
                amplitude: 1.0,
                frequency: 0.5,
                phase: 0.0,
                offset: 0.0
            }
        );
    }

    #[test]
    fn unknown_key_and_unknown_kind_are_named_in_the_error() {
        let error =
            toml::from_str::<Scene>("[spin]\nkind = \"spin-up\"\nfinal = 6.0\ndurration = 15.0\n")
                .unwrap_err()
                .to_string();
        assert!(error.contains("durration"), "{error}");
        let error = toml::from_str::<Scene>("[spin]\nkind = \"ramp\"\nvalue = 1.0\n")
            .unwrap_err()
            .to_string();
        assert!(error.contains("ramp"), "{error}");
        let error = toml::from_str::<Scene>("[spin]\nkind = \"spin-up\"\nfinal = 6.0\n")
            .unwrap_err()
            .to_string();
        assert!(error.contains("duration"), "{error}");
    }
}
