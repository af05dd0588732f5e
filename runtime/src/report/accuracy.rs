//! `flexbeam check --accuracy E`: an integrator, a step and a mesh that
//! should reach a relative error E of the tip history, with the reasoning.
//!
//! **The error model.** The error of a run is taken as the sum of a mesh
//! part and a time part, each given half of E:
//!
//! - mesh: `C_m (ω t_end) (β h_e)^q`, with h_e a segment's element length
//!   (at its longest) and β = (ω² ρA/EI)^¼ the bending wavenumber of the
//!   resolved frequency ω in that segment's section: the mesh's frequency
//!   error, of order q in β h_e, accumulated as a phase over the ω t_end
//!   radians of the run;
//! - time: `C_I (ω t_end) (ω h)^p` for the integrator I of order p at the
//!   step h: a phase error per radian of motion of order p, accumulated
//!   the same way.
//!
//! The resolved frequency ω is the first bending frequency of the model
//! ([`crate::modal::modes`]), the largest of those at the start and at
//! the end of the run (the spin and the exposed lengths at t = 0 and
//! t_end): the mode that carries the response of a manoeuvre, and the
//! one whose period the step must resolve.
//!
//! **The constants** come from `cargo studies work-precision`
//! (docs/benchmarks.md, "Work-precision: further problems and the advice"):
//! C_m and q from the cubic-axial element's mesh convergence on the Kane
//! spin-up (relative errors at 4, 8, 16 elements, β₁L = 1.875), C_I from
//! the spin-up at 16 elements, the largest of C over the steps where the
//! time error dominates (so the model errs on the safe side), p the
//! integrator's order there (2 for generalized-α, the stiff order 4 for
//! Radau IIA). The cost per step and element is the scaling study's, which
//! `cargo studies scaling --calibrate` writes to `costs.toml` beside this
//! file ([`COSTS`], read when the advice is made). The advice is a starting
//! point: the model knows one frequency, not the loads or the strain
//! measures.

use crate::model::{IntegratorKind, ModelSpec};
use crate::motion::MotionProfile;
use flexbeam_generated::{ElementKind, Fields};
use serde::Deserialize;
use serde_json::json;
use std::sync::OnceLock;

/// The measured cost per step and element of each integrator, s, as
/// `cargo studies scaling --calibrate` wrote it (TOML: `generalized_alpha`,
/// `radau5`, and `measured`, how).
pub const COSTS: &str = include_str!("costs.toml");

/// [`COSTS`], read.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Costs {
    /// How and where the costs were measured.
    pub measured: String,
    /// Generalized-α, s per step and element.
    pub generalized_alpha: f64,
    /// Radau IIA, s per step and element.
    pub radau5: f64,
}

impl Costs {
    /// Reads a costs file, each cost a finite number > 0.
    ///
    /// # Errors
    /// The TOML error, or the name of a cost that is not a number > 0.
    pub fn parse(text: &str) -> Result<Self, String> {
        let costs: Costs = toml::from_str(text).map_err(|e| e.to_string())?;
        for (name, c) in [
            ("generalized_alpha", costs.generalized_alpha),
            ("radau5", costs.radau5),
        ] {
            if !(c.is_finite() && c > 0.0) {
                return Err(format!("`{name}` = {c}: a cost must be a number > 0 (s)"));
            }
        }
        Ok(costs)
    }
}

/// The shipped [`COSTS`] (checked by a unit test, so reading cannot fail
/// in a build whose tests pass).
pub fn costs() -> &'static Costs {
    static COSTS_READ: OnceLock<Costs> = OnceLock::new();
    COSTS_READ.get_or_init(|| {
        Costs::parse(COSTS).unwrap_or_else(|e| panic!("runtime/src/report/costs.toml: {e}"))
    })
}

/// An integrator's calibration: order p, error constant C_I, the largest
/// ωh it is advised at, and its cost per step and element, s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Calibration {
    /// The integrator.
    pub integrator: IntegratorKind,
    /// Order of the global phase error in ωh.
    pub order: f64,
    /// C_I of `C_I (ω t_end) (ω h)^p`.
    pub constant: f64,
    /// The largest ωh advised (Newton's contraction, not accuracy, limits
    /// Radau beyond it: h = 0.2 s fails on the spin-up).
    pub max_omega_h: f64,
    /// Wall time per step and element, s (one Newton iteration a step).
    pub cost_per_step_element: f64,
}

/// Generalized-α, ρ∞ = 0.9, fixed step. C_I from the spin-up at 16
/// cubic-axial elements: relative errors 5.5e-5, 1.3e-5, 2.4e-6 at
/// dt = 4e-3, 2e-3, 1e-3 s (docs/benchmarks.md), ω₁ = 3.80 rad/s,
/// ω₁ t_end = 114 rad: C = e / (114 (ω₁ dt)²) = 2.1e-3, 2.0e-3, 1.5e-3.
/// The cost is [`Costs::generalized_alpha`].
pub fn generalized_alpha() -> Calibration {
    Calibration {
        integrator: IntegratorKind::GeneralizedAlpha,
        order: 2.0,
        constant: 2.1e-3,
        max_omega_h: 0.5,
        cost_per_step_element: costs().generalized_alpha,
    }
}

/// Radau IIA, fixed step. C_I from the spin-up at 16 cubic-axial
/// elements: relative error 9.8e-6 at h = 0.1 s (docs/benchmarks.md),
/// ω₁h = 0.380, (ω₁h)⁴ = 2.09e-2: C = 9.8e-6 / (114 · 2.09e-2) = 4.1e-6.
/// The cost is [`Costs::radau5`].
pub fn radau5() -> Calibration {
    Calibration {
        integrator: IntegratorKind::Radau5,
        order: 4.0,
        constant: 4.1e-6,
        max_omega_h: 0.4,
        cost_per_step_element: costs().radau5,
    }
}

/// C_m of the cubic-axial element's mesh error `C_m (ω t_end) (β h_e)^q`:
/// relative errors 7.3e-4, 1.7e-5, 3.7e-7 at 4, 8, 16 elements on the
/// spin-up (β₁h_e = 1.875/n, ω₁ t_end = 114 rad; docs/benchmarks.md):
/// C_m = 7.3e-4 (4/1.875)^5.4 / 114.
pub const MESH_CONSTANT: f64 = 3.8e-4;
/// q of the mesh error, the cubic-axial element's observed order (5.4 to
/// 5.5 on the spin-up).
pub const MESH_ORDER: f64 = 5.4;
/// The plain element locks (docs/benchmarks.md: order 1.4 to 1.9, 1.9e-2
/// at 32 elements): no mesh is advised for it, the advice switches to
/// cubic-axial.
const PLAIN_NOTE: &str = "the plain element locks in membrane (error order 1.4-1.9 in the mesh): \
                          the advice is for model.element = \"cubic-axial\"";

/// Why no advice can be given.
#[derive(Debug, thiserror::Error)]
pub enum AccuracyError {
    /// The accuracy asked for is not a number in (0, 1).
    #[error("--accuracy {0}: expected a relative error between 0 and 1, e.g. 1e-5")]
    Accuracy(f64),
    /// The model's modes cannot be computed.
    #[error("the first bending frequency cannot be computed: {0}")]
    Modal(#[from] crate::modal::ModalError),
    /// The model has no vibrating mode.
    #[error("the model has no mode of nonzero frequency to resolve")]
    NoFrequency,
}

/// What `check --accuracy` advises.
#[derive(Clone, Debug, PartialEq)]
pub struct Advice {
    /// The relative error asked for.
    pub accuracy: f64,
    /// The resolved frequency ω, rad/s, and at which time it was taken, s.
    pub omega: f64,
    /// The time ω was taken at, s (0 or t_end).
    pub omega_at: f64,
    /// The chosen integrator's calibration.
    pub calibration: Calibration,
    /// The step, s.
    pub dt: f64,
    /// Elements per segment.
    pub elements: Vec<usize>,
    /// The predicted mesh and time errors.
    pub predicted_mesh_error: f64,
    /// The predicted time error.
    pub predicted_time_error: f64,
    /// Predicted wall time of the run, s.
    pub predicted_wall_time: f64,
    /// The same for the integrator not chosen: (integrator, dt, wall time).
    pub alternative: (IntegratorKind, f64, f64),
    /// The reasoning, one line each.
    pub reasoning: Vec<String>,
}

impl Advice {
    /// The `--set` overrides that follow the advice.
    pub fn overrides(&self) -> Vec<(String, String)> {
        let mut o = vec![
            (
                "solver.integrator".to_owned(),
                self.calibration.integrator.name().to_owned(),
            ),
            ("solver.adaptive".to_owned(), "false".to_owned()),
            ("solver.dt".to_owned(), format!("{:e}", self.dt)),
            ("model.element".to_owned(), "cubic-axial".to_owned()),
        ];
        for (k, n) in self.elements.iter().enumerate() {
            o.push((format!("segment.{k}.elements"), n.to_string()));
        }
        o
    }

    /// The advice as JSON (`check --json`'s `advice`).
    pub fn to_json(&self) -> serde_json::Value {
        json!({
            "accuracy": self.accuracy,
            "integrator": self.calibration.integrator.name(),
            "dt": self.dt,
            "elements": self.elements,
            "resolved_frequency_rad_s": self.omega,
            "predicted_mesh_error": self.predicted_mesh_error,
            "predicted_time_error": self.predicted_time_error,
            "predicted_wall_time_s": self.predicted_wall_time,
            "set": self.overrides().iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>(),
            "reasoning": self.reasoning,
        })
    }

    /// The advice in words.
    pub fn text(&self) -> String {
        let mut s = format!(
            "advice for a relative error of {:e}: solver.integrator = \"{}\", solver.dt = {:e} s, elements per segment {:?}\n",
            self.accuracy,
            self.calibration.integrator.name(),
            self.dt,
            self.elements
        );
        s.push_str(&format!(
            "  --set {}\n",
            self.overrides()
                .iter()
                .map(|(k, v)| format!("{k}={v}"))
                .collect::<Vec<_>>()
                .join(" --set ")
        ));
        for line in &self.reasoning {
            s.push_str(&format!("  {line}\n"));
        }
        s
    }
}

/// The model with every exposed length and the spin fixed at time `t`.
fn frozen_at(model: &ModelSpec, t: f64) -> ModelSpec {
    let mut m = model.clone();
    for s in &mut m.segments {
        s.length = MotionProfile::constant(s.length.sample(t).value);
    }
    m
}

/// The spin about z at `t`, rad/s.
fn spin_at(model: &ModelSpec, t: f64) -> f64 {
    model.motion.omega[2]
        .as_ref()
        .map_or(0.0, |p| p.sample(t).value)
}

/// The first nonzero bending frequency at time `t`, rad/s.
fn first_frequency(model: &ModelSpec, t: f64) -> Result<Option<f64>, AccuracyError> {
    let frozen = frozen_at(model, t);
    let count = crate::modal::unknowns(&frozen)?.min(3);
    let modes = crate::modal::modes(&frozen, spin_at(model, t), count)?;
    Ok(modes
        .modes
        .iter()
        .map(|m| m.omega)
        .find(|w| *w > 1e-9 && w.is_finite()))
}

/// The largest step of the form {1, 2, 2.5, 5} × 10^k not above `h`.
fn round_step(h: f64) -> f64 {
    let decade = 10f64.powf(h.log10().floor());
    [10.0, 5.0, 2.5, 2.0, 1.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|s| *s <= h * (1.0 + 1e-12))
        .unwrap_or(decade)
}

/// The step of `c` for a time error `budget` at ω over `t_end`, rounded
/// down, and within `c.max_omega_h`.
fn step_for(c: &Calibration, omega: f64, t_end: f64, budget: f64) -> f64 {
    let omega_h = (budget / (c.constant * omega * t_end)).powf(1.0 / c.order);
    let h = omega_h.min(c.max_omega_h) / omega;
    round_step(h.min(t_end))
}

/// The time error `c` predicts at step `h`.
fn time_error(c: &Calibration, omega: f64, t_end: f64, h: f64) -> f64 {
    c.constant * omega * t_end * (omega * h).powf(c.order)
}

/// Advises an integrator, a step and elements per segment for a relative
/// error `accuracy` of the tip history of `model` (see the module
/// documentation for the error model and where its constants come from).
///
/// # Errors
/// If `accuracy` is not in (0, 1), or the model's first bending
/// frequency cannot be computed.
pub fn advise(model: &ModelSpec, accuracy: f64) -> Result<Advice, AccuracyError> {
    if !(accuracy > 0.0 && accuracy < 1.0) {
        return Err(AccuracyError::Accuracy(accuracy));
    }
    let t_end = model.solver.t_end;
    let mut omega = 0.0;
    let mut omega_at = 0.0;
    let times: &[f64] = if model.length_varies() || spin_at(model, 0.0) != spin_at(model, t_end) {
        &[0.0, t_end]
    } else {
        &[0.0]
    };
    for &t in times {
        if let Some(w) = first_frequency(model, t)?
            && w > omega
        {
            omega = w;
            omega_at = t;
        }
    }
    if omega == 0.0 {
        return Err(AccuracyError::NoFrequency);
    }
    let budget = 0.5 * accuracy;
    // The largest β h_e the mesh budget allows.
    let radians = omega * t_end;
    let x = (budget / (MESH_CONSTANT * radians)).powf(1.0 / MESH_ORDER);
    let mut elements = Vec::new();
    let mut mesh_error = 0.0_f64;
    let mut reasoning = vec![format!(
        "resolved frequency: the first bending mode, ω = {omega:.4} rad/s ({:.4} Hz, period {:.4} s) at t = {omega_at} s; ω t_end = {:.0} rad",
        omega / (2.0 * std::f64::consts::PI),
        2.0 * std::f64::consts::PI / omega,
        omega * t_end
    )];
    for (k, s) in model.segments.iter().enumerate() {
        let ei = match model.fields {
            Fields::Xz => s.section.eiy,
            Fields::Xy => s.section.eiz,
            Fields::Xyz => s.section.eiy.min(s.section.eiz),
        };
        let beta = (omega * omega * s.section.rho_a / ei).powf(0.25);
        let longest = times
            .iter()
            .map(|&t| s.length.sample(t).value)
            .fold(0.0, f64::max);
        let n = ((beta * longest / x).ceil() as usize).max(1);
        let e = MESH_CONSTANT * radians * (beta * longest / n as f64).powf(MESH_ORDER);
        mesh_error = mesh_error.max(e);
        reasoning.push(format!(
            "segment {k}: wavenumber β = (ω² ρA/EI)^¼ = {beta:.4} 1/m over {longest:.4} m: {n} elements (β h_e = {:.3} ≤ {x:.3}), mesh error C_m (ω t_end)(β h_e)^q = {e:.2e}",
            beta * longest / n as f64
        ));
        elements.push(n);
    }
    reasoning.push(format!(
        "mesh error model: C_m = {MESH_CONSTANT}, q = {MESH_ORDER} (cubic-axial on the Kane spin-up, cargo studies work-precision), half the error, {budget:.1e}, for the mesh"
    ));
    if model.element == ElementKind::Plain {
        reasoning.push(PLAIN_NOTE.to_owned());
    }
    let total: usize = elements.iter().sum();
    let options: Vec<(Calibration, f64, f64, f64)> = [generalized_alpha(), radau5()]
        .into_iter()
        .map(|c| {
            let h = step_for(&c, omega, t_end, budget);
            let steps = (t_end / h).ceil();
            let wall = steps * total as f64 * c.cost_per_step_element;
            (c, h, time_error(&c, omega, t_end, h), wall)
        })
        .collect();
    for (c, h, e, wall) in &options {
        reasoning.push(format!(
            "{}: order p = {}, C_I = {:.1e} (measured on the spin-up): dt = {h:e} s (ωh = {:.3}{}) predicts a time error C_I (ω t_end)(ωh)^p = {e:.2e}; {:.0} steps × {total} elements × {:.1} µs (costs.toml) = {wall:.3} s",
            c.integrator.name(),
            c.order,
            c.constant,
            omega * h,
            if omega * h >= c.max_omega_h * 0.999 {
                format!(", at the largest advised ωh, {}", c.max_omega_h)
            } else {
                String::new()
            },
            (t_end / h).ceil(),
            c.cost_per_step_element * 1e6
        ));
    }
    let best = options
        .iter()
        .min_by(|a, b| a.3.total_cmp(&b.3))
        .expect("two options");
    let other = options
        .iter()
        .find(|o| o.0.integrator != best.0.integrator)
        .expect("two options");
    reasoning.push(format!(
        "chosen: {}, the cheaper for the same predicted error ({:.3} s against {:.3} s)",
        best.0.integrator.name(),
        best.3,
        other.3
    ));
    Ok(Advice {
        accuracy,
        omega,
        omega_at,
        calibration: best.0,
        dt: best.1,
        elements,
        predicted_mesh_error: mesh_error,
        predicted_time_error: best.2,
        predicted_wall_time: best.3,
        alternative: (other.0.integrator, other.1, other.3),
        reasoning,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_costs_read_and_bad_ones_are_refused_by_name() {
        let c = Costs::parse(COSTS).unwrap();
        assert!(c.radau5 > c.generalized_alpha, "{c:?}");
        let bad = "measured = \"x\"\ngeneralized_alpha = 0.0\nradau5 = 1e-5\n";
        let e = Costs::parse(bad).unwrap_err();
        assert!(e.starts_with("`generalized_alpha` = 0"), "{e}");
        assert!(Costs::parse("generalized_alpha = 1e-6\nradau5 = 1e-5\n").is_err());
    }

    #[test]
    fn steps_round_down_to_plain_numbers() {
        assert_eq!(round_step(0.37), 0.25);
        assert_eq!(round_step(0.1), 0.1);
        assert_eq!(round_step(3.3e-3), 2.5e-3);
        assert_eq!(round_step(1.9e-3), 1e-3);
        assert_eq!(round_step(7.0), 5.0);
    }

    #[test]
    fn the_step_meets_the_time_budget_and_halving_the_budget_shrinks_it_by_its_order() {
        for c in [generalized_alpha(), radau5()] {
            let h = step_for(&c, 4.0, 30.0, 1e-6);
            assert!(time_error(&c, 4.0, 30.0, h) <= 1e-6);
            // Unrounded, the step goes as the budget to the 1/p.
            let raw = |b: f64| (b / (c.constant * 4.0 * 30.0)).powf(1.0 / c.order);
            assert!((raw(1e-8) / raw(1e-6) - 100f64.powf(-1.0 / c.order)).abs() < 1e-12);
        }
    }
}
