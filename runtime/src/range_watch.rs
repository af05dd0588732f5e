//! Warnings a run raises while it goes, when the model leaves the range it
//! is accurate for (the scene's own plausibility warnings are
//! [`crate::scene::warnings`], raised before a run):
//!
//! - the tip deflection exceeds the fraction of the length the chosen strain
//!   measures and model order are accurate for ([`deflection_range`], from
//!   the model errors of docs/model-error.md);
//! - a linear model's (order 2) response grows without bound (its tip
//!   passes the beam's length: a linear beam has no geometric stiffening to
//!   hold a spin above its first bending frequency);
//! - a fixed step gives the lowest bending mode or the excitation too few
//!   steps per period for the integrator ([`min_steps_per_period`]).
//!
//! Each is raised once per run, with the simulated time it was found at.

use crate::model::{IntegratorKind, ModelSpec};
use crate::system::{Assembly, BeamSystem};
use flexbeam_generated::Kinematics;

/// What a run-time warning is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RunWarningKind {
    /// The tip deflection left the range of the chosen measures.
    Deflection,
    /// A linear model's response grows without bound.
    UnboundedGrowth,
    /// Too few steps per period of a mode or of the excitation.
    StepsPerPeriod,
}

/// One warning of a run.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RunWarning {
    /// What it is about.
    pub kind: RunWarningKind,
    /// Simulated time it was raised at, s.
    pub time: f64,
    /// What was found and what to try.
    pub message: String,
}

/// The tip deflection, as a fraction of the length, up to which a measure
/// family at a model order keeps its model error near or below 1 % of the
/// length, with the evidence (docs/model-error.md, the large-deflection
/// cantilever: transverse tip deflections 0.16 L, 0.30 L, 0.49 L at
/// PL²/EI = 0.5, 1, 2 against the exact-kinematics model).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeflectionRange {
    /// The largest accurate |tip deflection| / length.
    pub fraction: f64,
    /// The measures and order, in words.
    pub measures: &'static str,
    /// The measured model error it rests on.
    pub evidence: &'static str,
}

/// The accurate range of the model's measures and order ([`DeflectionRange`]);
/// `None` for the whole small-strain energy (orders 5 and 6: model error
/// below 1e-5 L up to 0.81 L).
pub fn deflection_range(kinematics: Kinematics, order: u8) -> Option<DeflectionRange> {
    let range = |fraction, measures, evidence| {
        Some(DeflectionRange {
            fraction,
            measures,
            evidence,
        })
    };
    match (kinematics, order) {
        (_, 2) => range(
            0.1,
            "the linear model (model.order = 2)",
            "model error 1.6e-2 L at a deflection of 0.16 L, 5.6e-2 L at 0.30 L",
        ),
        (Kinematics::SecondOrder, 3) => range(
            0.05,
            "the second-order measures at order 3",
            "model error 1.7e-1 L at 0.16 L, no equilibrium at 0.30 L",
        ),
        (Kinematics::SmallStrain, 3) => range(
            0.05,
            "the small-strain measures at order 3",
            "no equilibrium at 0.16 L",
        ),
        (Kinematics::SecondOrder, _) => range(
            0.2,
            "the second-order measures (model.kinematics = \"second-order\")",
            "model error 7.0e-3 L at 0.16 L, 3.0e-2 L at 0.30 L",
        ),
        (Kinematics::SmallStrain, 4) => range(
            0.4,
            "the small-strain measures at order 4",
            "model error 5.6e-3 L at 0.30 L, 2.9e-2 L at 0.49 L",
        ),
        (Kinematics::SmallStrain, _) => None,
    }
}

/// Where a linear model's tip is taken to grow without bound: past the
/// beam's length.
pub const UNBOUNDED_FRACTION: f64 = 1.0;

/// The fewest fixed steps per period of the lowest bending mode or of the
/// excitation an integrator is taken to resolve it with: generalized-α and
/// the energy-conserving midpoint scheme 20 (their relative period error is
/// about (ωh)²/12, 0.8 % at 20 steps), Radau
/// IIA 8 (order 5: a period error below 1e-4), RODAS4 10 (order 4);
/// `None` for adaptive steps,
/// which follow the error estimate.
pub fn min_steps_per_period(spec: &ModelSpec) -> Option<f64> {
    if spec.solver.adaptive {
        return None;
    }
    match spec.solver.integrator {
        IntegratorKind::GeneralizedAlpha | IntegratorKind::EnergyConserving => Some(20.0),
        IntegratorKind::Radau5 => Some(8.0),
        IntegratorKind::Rodas4 => Some(10.0),
        IntegratorKind::RungeKutta45 => None,
    }
}

/// The largest angular frequency of the scene's `sine` profiles (the joint's
/// rates, angles and origin, the loads' scales, the hub's torque), rad/s.
pub fn excitation_frequency(spec: &ModelSpec) -> Option<f64> {
    let motion = &spec.motion;
    motion
        .omega
        .iter()
        .chain(&motion.origin)
        .flatten()
        .chain(motion.rotation.iter().flat_map(|r| r.angles.iter()))
        .chain(spec.loads.iter().filter_map(|l| l.scale.as_ref()))
        .chain(spec.hub.iter().filter_map(|h| h.torque.as_ref()))
        .chain(spec.segments.iter().map(|s| &s.length))
        .filter_map(|p| p.angular_frequency())
        .reduce(f64::max)
}

/// The lowest natural frequency of the model linearized about the
/// undeformed state at time `t` (mass, linear and reference stiffness;
/// inverse iteration on the banded matrices), rad/s; `None` when the
/// stiffness is singular (a free hub) or not positive (a spin beyond a
/// linear model's limit).
pub fn lowest_frequency(system: &mut BeamSystem, t: f64) -> Option<f64> {
    let n = system.unknowns();
    if n == 0 {
        return None;
    }
    let mut parts = system.new_parts();
    system.set_time(t);
    system.assemble(t, &mut parts, Assembly::Everything);
    let mut k = parts.stiffness.clone();
    k.add_scaled(1.0, &parts.reference_stiffness);
    let stiffness = k.clone();
    k.factor().ok()?;
    // A start that is not orthogonal to the lowest mode.
    let mut x: Vec<f64> = (0..n).map(|i| 1.0 + 0.3 * (i as f64).sin()).collect();
    let mut y = vec![0.0; n];
    let mut lambda = f64::NAN;
    for _ in 0..60 {
        parts.mass.mul_vec(&x, &mut y);
        k.solve(&mut y);
        let norm = y.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        for (xi, yi) in x.iter_mut().zip(&y) {
            *xi = yi / norm;
        }
        stiffness.mul_vec(&x, &mut y);
        let kxx: f64 = x.iter().zip(&y).map(|(a, b)| a * b).sum();
        parts.mass.mul_vec(&x, &mut y);
        let mxx: f64 = x.iter().zip(&y).map(|(a, b)| a * b).sum();
        let next = kxx / mxx;
        let settled = (next - lambda).abs() <= 1e-10 * next.abs();
        lambda = next;
        if settled {
            break;
        }
    }
    (lambda.is_finite() && lambda > 0.0).then(|| lambda.sqrt())
}

/// The range checks of one run.
#[derive(Clone, Debug)]
pub struct RangeWatch {
    range: Option<DeflectionRange>,
    linear: bool,
    /// When a linear model's tip first passed its accurate range.
    left_range_at: Option<(f64, f64)>,
    deflection_warned: bool,
    growth_warned: bool,
    warnings: Vec<RunWarning>,
}

impl RangeWatch {
    /// The checks of a model.
    pub fn new(spec: &ModelSpec) -> Self {
        Self::of_measures(spec.kinematics, spec.order)
    }

    /// The checks of a measure family at a model order.
    pub fn of_measures(kinematics: Kinematics, order: u8) -> Self {
        RangeWatch {
            range: deflection_range(kinematics, order),
            linear: order == 2,
            left_range_at: None,
            deflection_warned: false,
            growth_warned: false,
            warnings: Vec::new(),
        }
    }

    /// The warnings raised so far.
    pub fn warnings(&self) -> &[RunWarning] {
        &self.warnings
    }

    /// Takes the tip displacement (u, v, w) at `t` of a beam of exposed
    /// length `length` into the checks of deflection and growth.
    pub fn observe(&mut self, t: f64, tip: [f64; 3], length: f64) {
        if length.is_nan() || length <= 0.0 {
            return;
        }
        let lateral = tip[1].hypot(tip[2]);
        let ratio = lateral / length;
        if !ratio.is_finite() {
            return;
        }
        if let Some(range) = self.range.filter(|r| ratio > r.fraction) {
            if self.linear && self.left_range_at.is_none() {
                self.left_range_at = Some((t, ratio));
            }
            if !self.deflection_warned {
                self.deflection_warned = true;
                self.warnings.push(RunWarning {
                    kind: RunWarningKind::Deflection,
                    time: t,
                    message: format!(
                        "at t = {t} s the tip deflection {lateral:.4e} m is {ratio:.3} of the \
                         length {length} m, beyond the {} L that {} is accurate for \
                         (docs/model-error.md: {}); the whole small-strain energy \
                         (model.kinematics = \"small-strain\", model.order = 6) is accurate \
                         there",
                        range.fraction, range.measures, range.evidence
                    ),
                });
            }
        }
        if self.linear && !self.growth_warned && ratio > UNBOUNDED_FRACTION {
            self.growth_warned = true;
            let since = self.left_range_at.map_or_else(String::new, |(t0, r0)| {
                format!(" (from {r0:.3} L at t = {t0} s)")
            });
            self.warnings.push(RunWarning {
                kind: RunWarningKind::UnboundedGrowth,
                time: t,
                message: format!(
                    "the linear model's response grows without bound: at t = {t} s the tip \
                     deflection is {ratio:.3} times the length{since}; a linear beam has no \
                     geometric stiffening, so a spin above its first bending frequency \
                     diverges: try model.order = 4 or the default"
                ),
            });
        }
    }

    /// The check of the steps per period at the run's start `t`: the lowest
    /// bending mode of the model linearized at `t` ([`lowest_frequency`])
    /// and the excitation ([`excitation_frequency`]) against
    /// [`min_steps_per_period`].
    pub fn check_steps_per_period(&mut self, system: &mut BeamSystem, spec: &ModelSpec, t: f64) {
        let Some(needed) = min_steps_per_period(spec) else {
            return;
        };
        let dt = spec.solver.dt;
        let integrator = spec.solver.integrator.name();
        let mut check = |what: String, omega: f64| {
            let period = 2.0 * std::f64::consts::PI / omega;
            let steps = period / dt;
            if steps < needed {
                self.warnings.push(RunWarning {
                    kind: RunWarningKind::StepsPerPeriod,
                    time: t,
                    message: format!(
                        "{what} (ω = {omega:.4e} rad/s, period {period:.4e} s) gets {steps:.1} \
                         steps of solver.dt = {dt:e} s per period; fixed-step {integrator} \
                         needs {needed} or more to follow it: try solver.dt = {:.1e} or \
                         adaptive stepping (solver.adaptive = true)",
                        period / needed
                    ),
                });
            }
        };
        if let Some(omega) = lowest_frequency(system, t) {
            check(
                format!("the lowest mode of the model linearized at t = {t} s"),
                omega,
            );
        }
        if let Some(omega) = excitation_frequency(spec) {
            check(
                "the excitation (a sine profile of the scene)".to_owned(),
                omega,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every family and order has a range but the whole small-strain
    /// energy, and a range never widens when the order falls.
    #[test]
    fn each_truncation_has_a_range_and_the_whole_energy_none() {
        assert!(deflection_range(Kinematics::SmallStrain, 6).is_none());
        let second: Vec<f64> = [2, 3, 4]
            .iter()
            .map(|&o| {
                deflection_range(Kinematics::SecondOrder, o)
                    .unwrap()
                    .fraction
            })
            .collect();
        assert_eq!(second, [0.1, 0.05, 0.2]);
        assert_eq!(
            deflection_range(Kinematics::SmallStrain, 4)
                .unwrap()
                .fraction,
            0.4
        );
    }

    /// A linear model's tip passing its range and then the length raises
    /// the deflection warning, then the growth warning, each once.
    #[test]
    fn a_linear_tip_past_the_length_warns_of_growth_once() {
        let mut watch = RangeWatch::of_measures(Kinematics::SmallStrain, 2);
        watch.observe(1.0, [0.0, 0.5, 0.0], 10.0);
        assert!(watch.warnings().is_empty());
        watch.observe(2.0, [0.0, 2.0, 0.0], 10.0);
        assert_eq!(watch.warnings().len(), 1);
        assert_eq!(watch.warnings()[0].kind, RunWarningKind::Deflection);
        watch.observe(3.0, [0.0, -12.0, 0.0], 10.0);
        watch.observe(4.0, [0.0, 40.0, 0.0], 10.0);
        let kinds: Vec<_> = watch.warnings().iter().map(|w| w.kind).collect();
        assert_eq!(
            kinds,
            [RunWarningKind::Deflection, RunWarningKind::UnboundedGrowth]
        );
        let growth = &watch.warnings()[1].message;
        assert!(
            growth.contains("t = 3 s") && growth.contains("from 0.200 L at t = 2 s"),
            "{growth}"
        );
    }
}
