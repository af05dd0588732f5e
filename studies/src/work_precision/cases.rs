//! The cases of the study: the settings of every run (integrator, element,
//! mesh, step or tolerance) and the model each one runs. Runs nothing.

use flexbeam::model::ModelSpec;
use flexbeam::scene;
use flexbeam_generated::ElementKind;
use std::path::Path;

/// Time between records of every run, s.
pub(super) const EVERY: f64 = 0.01;
/// End time of every run, s.
pub(super) const T_END: f64 = 30.0;
/// Fixed step of the reference in quick mode, s.
pub(super) const QUICK_REFERENCE_DT: f64 = 2.5e-4;
/// Fixed step of the reference in full mode, s: half the quick one, so
/// that its time-step error stays far below the smallest error of the
/// study (16 cubic-axial elements at dt = 5e-4 s).
pub(super) const FULL_REFERENCE_DT: f64 = 1.25e-4;
/// Fixed steps of the generalized-α study, s (largest first).
pub(super) const FIXED_DT: [f64; 5] = [8e-3, 4e-3, 2e-3, 1e-3, 5e-4];
/// Tolerances of adaptive generalized-α (loosest first). The last three
/// extend the range to where the adaptive run matches the error of the
/// fixed steps (the local error estimate is weighted against an absolute
/// tolerance of tol × L = tol × 10 m).
pub(super) const ALPHA_TOLERANCES: [f64; 7] = [1e-3, 1e-4, 1e-5, 1e-6, 1e-8, 1e-10, 1e-12];
/// Tolerances of Dormand-Prince (loosest first).
pub(super) const RK45_TOLERANCES: [f64; 3] = [1e-4, 1e-6, 1e-8];
/// Fixed steps of Radau IIA, s (largest first): order 5 (4 on this stiff
/// problem) takes steps 25 to 400 times generalized-α's.
pub(super) const RADAU_DT: [f64; 4] = [0.2, 0.1, 0.05, 0.025];
/// Tolerances of adaptive Radau IIA (loosest first).
pub(super) const RADAU_TOLERANCES: [f64; 4] = [1e-6, 1e-8, 1e-10, 1e-12];
/// Fixed steps of RODAS4, s (largest first): order 4 with six stages and
/// one factorization per step, no Newton iteration.
pub(super) const RODAS_DT: [f64; 4] = [0.1, 0.05, 0.025, 0.0125];
/// Tolerances of adaptive RODAS4 (loosest first).
pub(super) const RODAS_TOLERANCES: [f64; 4] = [1e-5, 1e-6, 1e-7, 1e-8];
/// First step of adaptive Radau IIA, s.
pub(super) const RADAU_FIRST_DT: f64 = 1e-2;
/// First step of adaptive generalized-α, s.
pub(super) const ALPHA_FIRST_DT: f64 = 1e-3;
/// First step of Dormand-Prince, s (its step is limited by the axial
/// frequencies, far below the bending time scale, and adapts down at once).
pub(super) const RK45_FIRST_DT: f64 = 1e-4;
/// Element counts of the cubic-axial element.
pub(super) const CUBIC_AXIAL_ELEMENTS: [usize; 3] = [4, 8, 16];
/// Element counts of the plain element.
pub(super) const PLAIN_ELEMENTS: [usize; 3] = [8, 16, 32];
/// Records of two runs at the same index must be this close in time, s.
pub(super) const TIME_MATCH: f64 = 1e-9;

/// The time integrator of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Integrator {
    /// Generalized-α, ρ∞ = 0.9, fixed step (the parameter is dt).
    AlphaFixed,
    /// Generalized-α, ρ∞ = 0.9, adaptive (the parameter is the tolerance).
    AlphaAdaptive,
    /// Dormand-Prince 5(4), always adaptive (the parameter is the tolerance).
    Rk45,
    /// Radau IIA of order 5, fixed step (the parameter is dt).
    RadauFixed,
    /// Radau IIA of order 5, adaptive (the parameter is the tolerance).
    RadauAdaptive,
    /// RODAS4, fixed step (the parameter is dt).
    RodasFixed,
    /// RODAS4, adaptive (the parameter is the tolerance).
    RodasAdaptive,
}

impl Integrator {
    pub(super) const ALL: [Integrator; 7] = [
        Integrator::AlphaFixed,
        Integrator::AlphaAdaptive,
        Integrator::Rk45,
        Integrator::RadauFixed,
        Integrator::RadauAdaptive,
        Integrator::RodasFixed,
        Integrator::RodasAdaptive,
    ];

    /// Name in the CSV.
    pub(super) fn name(self) -> &'static str {
        match self {
            Integrator::AlphaFixed => "generalized-alpha",
            Integrator::AlphaAdaptive => "generalized-alpha-adaptive",
            Integrator::Rk45 => "rk45",
            Integrator::RadauFixed => "radau5",
            Integrator::RadauAdaptive => "radau5-adaptive",
            Integrator::RodasFixed => "rodas4",
            Integrator::RodasAdaptive => "rodas4-adaptive",
        }
    }

    /// Name in tables and legends.
    pub(super) fn label(self) -> &'static str {
        match self {
            Integrator::AlphaFixed => "gen-α fixed",
            Integrator::AlphaAdaptive => "gen-α adaptive",
            Integrator::Rk45 => "rk45",
            Integrator::RadauFixed => "radau5 fixed",
            Integrator::RadauAdaptive => "radau5 adaptive",
            Integrator::RodasFixed => "rodas4 fixed",
            Integrator::RodasAdaptive => "rodas4 adaptive",
        }
    }

    /// What the parameter of a run is.
    pub(super) fn parameter(self) -> &'static str {
        match self {
            Integrator::AlphaFixed | Integrator::RadauFixed | Integrator::RodasFixed => "dt",
            Integrator::AlphaAdaptive
            | Integrator::Rk45
            | Integrator::RadauAdaptive
            | Integrator::RodasAdaptive => "tol",
        }
    }
}

/// One run of the study.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Case {
    pub(super) integrator: Integrator,
    pub(super) element: ElementKind,
    pub(super) elements: usize,
    /// The fixed step, s, or the relative tolerance.
    pub(super) parameter: f64,
}

impl Case {
    /// Whether this case costs at least as much as `other` of the same
    /// family: as many elements or more, as small a step or tolerance or
    /// smaller.
    pub(super) fn at_least_as_costly_as(&self, other: &Case) -> bool {
        self.integrator == other.integrator
            && self.element == other.element
            && self.elements >= other.elements
            && self.parameter <= other.parameter
    }

    pub(super) fn describe(&self) -> String {
        format!(
            "{} {} ×{} {}={:e}",
            self.integrator.label(),
            self.element.name(),
            self.elements,
            self.integrator.parameter(),
            self.parameter
        )
    }

    /// The model: the scene file with the study's settings as overrides
    /// (the beam and motion are restated, so an edit of the scene's
    /// defaults does not silently change the study).
    pub(super) fn model(&self, scene_file: &Path) -> Result<ModelSpec, String> {
        let mut overrides: Vec<(&str, String)> = vec![
            ("model.fields", "xy".into()),
            // The study's figures (docs/benchmarks.md) are of the seed's
            // second-order measures at order 4.
            ("model.kinematics", "second-order".into()),
            ("model.order", "4".into()),
            ("model.element", self.element.name().into()),
            ("segment.0.length", "10.0".into()),
            ("segment.0.elements", self.elements.to_string()),
            ("motion.omega_z.kind", "spin-up".into()),
            ("motion.omega_z.final", "4.0".into()),
            ("motion.omega_z.duration", "15.0".into()),
            ("solver.t_end", format!("{T_END:?}")),
            ("output.every", format!("{EVERY:e}")),
        ];
        overrides.extend(self.solver_overrides());
        let overrides: Vec<(&str, &str)> =
            overrides.iter().map(|(k, v)| (*k, v.as_str())).collect();
        scene::load(scene_file, &overrides).map_err(|e| e.to_string())
    }

    /// The solver's overrides of this case: integrator, step or tolerance
    /// (and the first step of an adaptive run), ρ∞ = 0.9 for generalized-α.
    pub(super) fn solver_overrides(&self) -> Vec<(&'static str, String)> {
        let p = format!("{:e}", self.parameter);
        let mut overrides = Vec::new();
        match self.integrator {
            Integrator::AlphaFixed => overrides.extend([
                ("solver.integrator", "generalized-alpha".into()),
                ("solver.rho_inf", "0.9".into()),
                ("solver.adaptive", "false".into()),
                ("solver.dt", p),
            ]),
            Integrator::AlphaAdaptive => overrides.extend([
                ("solver.integrator", "generalized-alpha".into()),
                ("solver.rho_inf", "0.9".into()),
                ("solver.adaptive", "true".into()),
                ("solver.tolerance", p),
                ("solver.dt", format!("{ALPHA_FIRST_DT:e}")),
            ]),
            Integrator::Rk45 => overrides.extend([
                ("solver.integrator", "rk45".into()),
                ("solver.tolerance", p),
                ("solver.dt", format!("{RK45_FIRST_DT:e}")),
            ]),
            Integrator::RadauFixed => overrides.extend([
                ("solver.integrator", "radau5".into()),
                ("solver.adaptive", "false".into()),
                ("solver.dt", p),
            ]),
            Integrator::RadauAdaptive => overrides.extend([
                ("solver.integrator", "radau5".into()),
                ("solver.adaptive", "true".into()),
                ("solver.tolerance", p),
                ("solver.dt", format!("{RADAU_FIRST_DT:e}")),
            ]),
            Integrator::RodasFixed => overrides.extend([
                ("solver.integrator", "rodas4".into()),
                ("solver.adaptive", "false".into()),
                ("solver.dt", p),
            ]),
            Integrator::RodasAdaptive => overrides.extend([
                ("solver.integrator", "rodas4".into()),
                ("solver.adaptive", "true".into()),
                ("solver.tolerance", p),
                ("solver.dt", format!("{RADAU_FIRST_DT:e}")),
            ]),
        }
        overrides
    }
}

/// A case at a fixed step of cubic-axial elements, for the reference
/// and its checks.
pub(super) fn reference_case(elements: usize, dt: f64) -> Case {
    Case {
        integrator: Integrator::AlphaFixed,
        element: ElementKind::CubicAxial,
        elements,
        parameter: dt,
    }
}

/// The cases of the study, each family from its cheapest case up (the
/// order the budget rule relies on).
pub(super) fn cases(quick: bool) -> Vec<Case> {
    let mut out = Vec::new();
    for (element, counts) in [
        (ElementKind::CubicAxial, CUBIC_AXIAL_ELEMENTS),
        (ElementKind::Plain, PLAIN_ELEMENTS),
    ] {
        for elements in counts {
            for integrator in Integrator::ALL {
                let parameters: &[f64] = match integrator {
                    // The smallest step would double the fixed-step part.
                    Integrator::AlphaFixed if quick => &FIXED_DT[..4],
                    Integrator::AlphaFixed => &FIXED_DT,
                    Integrator::AlphaAdaptive => &ALPHA_TOLERANCES,
                    Integrator::Rk45 => &RK45_TOLERANCES,
                    Integrator::RadauFixed if quick => &RADAU_DT[..3],
                    Integrator::RadauFixed => &RADAU_DT,
                    Integrator::RadauAdaptive => &RADAU_TOLERANCES,
                    Integrator::RodasFixed if quick => &RODAS_DT[..3],
                    Integrator::RodasFixed => &RODAS_DT,
                    Integrator::RodasAdaptive if quick => &RODAS_TOLERANCES[..3],
                    Integrator::RodasAdaptive => &RODAS_TOLERANCES,
                };
                out.extend(parameters.iter().map(|&parameter| Case {
                    integrator,
                    element,
                    elements,
                    parameter,
                }));
            }
        }
    }
    out
}
