//! The study's two further problems, each a grid of integrator × mesh ×
//! step (or tolerance) measured as error against wall time, its Pareto
//! front marked:
//!
//! - **telescopic**: `scenes/telescopic-arm-deploy.toml` as shipped (three
//!   tubes deploying from 6.0 to 11.8 m while spun up to 2 rad/s, the
//!   default small-strain measures at order 6), 2, 4 or 8 cubic-axial
//!   elements per tube; error: the largest |tip_v − tip_v_ref| over
//!   max |tip_v_ref| at the records (every 0.01 s), the root axial force's
//!   the same way as a second column; reference: 16 elements per tube (8
//!   with `--quick`), generalized-α at a fixed step of 2.5e-4 s (5e-4 s),
//!   checked against adaptive Radau IIA at tolerance 1e-12 on the same
//!   mesh (another method: their difference bounds the reference's time
//!   error).
//! - **spin-up under gravity**: `scenes/kane-spin-up-gravity.toml` as
//!   shipped (the Kane beam, spatial, spun up about z while gravity pulls
//!   along −z: it drops about 2.1 m and swings out of the plane in 10 s;
//!   the default spatial measures, exact in rotation), 8, 16 or 32
//!   cubic-axial elements; error: the largest |tip_w − tip_w_ref| over
//!   max |tip_w_ref| at the records (every 0.01 s), the root axial force's
//!   as a second column; reference: 64 elements (32 with `--quick`),
//!   adaptive Radau IIA at tolerance 1e-12, checked against adaptive RODAS4
//!   at 1e-10 on the same mesh (generalized-α at 2.5e-4 s is 1e-4 off).
//! - **free vibration**: the Kane beam (L = 10 m, EI = 1.4e4 N m²,
//!   ρA = 1.2 kg/m, clamped, no motion) as a linear model (order 2, where
//!   the exact response of a released mode is known), released at rest
//!   from its third bending mode (tip amplitude 0.01 m) and run for 100
//!   periods of the Euler-Bernoulli frequency ω₃ = (β₃L)² √(EI/ρAL⁴) =
//!   66.64 rad/s; error: the phase error after 100 periods, rad, as the
//!   sum of two shares: the integrator's, the measured phase against the
//!   discretized model's own ω₃,h (from [`flexbeam::modal::modes`]: for a
//!   linear model the exact response is the mode turning at ω₃,h, so this
//!   share is the time integration's alone), and the mesh's,
//!   (ω₃,h − ω₃)·t against Euler-Bernoulli (the mesh is one of the
//!   study's choices, so the beam's own frequency is the goal). Their sum
//!   of magnitudes, not the phase against ω₃ directly: the mesh makes the
//!   beam stiff (ahead) and the implicit integrators lag, so the signed
//!   phase cancels by luck at some steps (4 elements, gen-α adaptive 1e-6:
//!   4.5 rad of lag against 4.9 rad of lead) and would put lucky runs on
//!   the front.
//!
//! The phase is measured period by period: a least-squares fit of
//! a cos ω₃t + b sin ω₃t to the tip deflection over each period, its
//! phase atan2(−b, a) unwrapped from one period to the next; the last
//! period's phase, taken at the end time, is the error (with the amplitude
//! ratio √(a² + b²)/A₀ beside it: what an integrator's damping costs).

use super::cases::{Case, Integrator};
use super::pareto;
use super::run::{RunOutcome, run_outcome};
use flexbeam::model::{ModelSpec, ReferenceMotionSpec};
use flexbeam::output::{format_number, plot_xy};
use flexbeam::scene;
use flexbeam::simulate::{Record, RunOptions, Start, simulate};
use flexbeam::solve::Counters;
use flexbeam_generated::ElementKind;
use std::ops::ControlFlow;
use std::path::Path;

/// One of the further problems.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Problem {
    /// The telescopic deployment.
    Telescopic,
    /// The free vibration of the third mode.
    FreeVibration,
    /// The spatial spin-up under gravity.
    SpinUpGravity,
}

/// β₃L of the clamped-free Euler-Bernoulli beam, the third root of
/// 1 + cos βL cosh βL = 0 (Blevins, Formulas for Natural Frequency and
/// Mode Shape, table 8-1).
const BETA3_L: f64 = 7.854_757_438_237_61;
/// The released mode.
const MODE: usize = 3;
/// The tip amplitude of the released mode, m.
const AMPLITUDE: f64 = 0.01;
/// Periods of the free vibration.
const PERIODS: f64 = 100.0;
/// Record interval of the free vibration, s (37.7 records a period).
const FREE_EVERY: f64 = 2.5e-3;

impl Problem {
    pub(super) const ALL: [Problem; 3] = [
        Problem::Telescopic,
        Problem::FreeVibration,
        Problem::SpinUpGravity,
    ];

    /// Name on the command line and of the output folder.
    pub(super) fn name(self) -> &'static str {
        match self {
            Problem::Telescopic => "telescopic",
            Problem::FreeVibration => "free-vibration",
            Problem::SpinUpGravity => "spin-up-gravity",
        }
    }

    fn title(self) -> &'static str {
        match self {
            Problem::Telescopic => "telescopic arm deploying 6.0 → 11.8 m at 2 rad/s",
            Problem::FreeVibration => "Kane beam released from mode 3, 100 periods (linear)",
            Problem::SpinUpGravity => "Kane spin-up under gravity along the spin axis (spatial)",
        }
    }

    fn error_label(self) -> &'static str {
        match self {
            Problem::Telescopic => "max |tip_v − tip_v_ref| / max |tip_v_ref|",
            Problem::FreeVibration => {
                "|phase error| after 100 periods, integrator's + mesh's [rad]"
            }
            Problem::SpinUpGravity => "max |tip_w − tip_w_ref| / max |tip_w_ref|",
        }
    }

    /// The errors the table names the cheapest run for: relative errors,
    /// or phase errors in rad (the 16-element mesh alone is 0.025 rad off).
    fn targets(self) -> &'static [f64] {
        match self {
            Problem::Telescopic | Problem::SpinUpGravity => &pareto::TARGETS,
            Problem::FreeVibration => &[1.0, 0.5, 0.1, 0.03],
        }
    }

    /// The mesh: elements per tube, or elements of the beam.
    fn meshes(self) -> [usize; 3] {
        match self {
            Problem::Telescopic => [2, 4, 8],
            Problem::FreeVibration => [4, 8, 16],
            Problem::SpinUpGravity => [8, 16, 32],
        }
    }

    /// The parameters of each integrator (largest first, the order the
    /// budget rule relies on).
    fn parameters(self, integrator: Integrator, quick: bool) -> Vec<f64> {
        let all: Vec<f64> = match (self, integrator) {
            (Problem::Telescopic, Integrator::AlphaFixed) => vec![8e-3, 4e-3, 2e-3, 1e-3, 5e-4],
            (Problem::FreeVibration, Integrator::AlphaFixed) => {
                vec![2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4]
            }
            (Problem::SpinUpGravity, Integrator::AlphaFixed) => vec![8e-3, 4e-3, 2e-3, 1e-3, 5e-4],
            (_, Integrator::AlphaAdaptive) => vec![1e-6, 1e-8, 1e-10, 1e-12],
            (_, Integrator::Rk45) => vec![1e-6, 1e-8],
            (Problem::Telescopic | Problem::SpinUpGravity, Integrator::RadauFixed) => {
                vec![0.1, 0.05, 0.025, 0.0125]
            }
            (Problem::FreeVibration, Integrator::RadauFixed) => {
                vec![0.01, 0.005, 0.0025, 0.00125]
            }
            (_, Integrator::RadauAdaptive) => vec![1e-6, 1e-8, 1e-10, 1e-12],
            (Problem::Telescopic | Problem::SpinUpGravity, Integrator::RodasFixed) => {
                vec![0.1, 0.05, 0.025, 0.0125]
            }
            (Problem::FreeVibration, Integrator::RodasFixed) => {
                vec![0.01, 0.005, 0.0025, 0.00125]
            }
            (_, Integrator::RodasAdaptive) => vec![1e-6, 1e-7, 1e-8, 1e-9],
        };
        match integrator {
            // rk45's step is set by the axial frequencies (docs/benchmarks.md):
            // a smoke test leaves it out.
            Integrator::Rk45 if quick => Vec::new(),
            Integrator::AlphaFixed | Integrator::RadauFixed | Integrator::RodasFixed if quick => {
                all[..all.len() - 1].to_vec()
            }
            Integrator::AlphaAdaptive | Integrator::RadauAdaptive | Integrator::RodasAdaptive
                if quick =>
            {
                all[..3].to_vec()
            }
            _ => all,
        }
    }

    /// The cases, each family from its cheapest up.
    fn cases(self, quick: bool) -> Vec<Case> {
        let meshes = self.meshes();
        let meshes = if quick { &meshes[..2] } else { &meshes[..] };
        let mut out = Vec::new();
        for &elements in meshes {
            for integrator in Integrator::ALL {
                out.extend(
                    self.parameters(integrator, quick)
                        .into_iter()
                        .map(|parameter| Case {
                            integrator,
                            element: ElementKind::CubicAxial,
                            elements,
                            parameter,
                        }),
                );
            }
        }
        out
    }

    /// The model of a case.
    fn model(self, root: &Path, case: &Case) -> Result<ModelSpec, String> {
        let mut overrides: Vec<(&str, String)> = Vec::new();
        let scene_file = match self {
            Problem::Telescopic => {
                for k in 0..3 {
                    overrides.push((
                        [
                            "segment.0.elements",
                            "segment.1.elements",
                            "segment.2.elements",
                        ][k],
                        case.elements.to_string(),
                    ));
                }
                root.join("scenes").join("telescopic-arm-deploy.toml")
            }
            Problem::FreeVibration => {
                overrides.extend([
                    ("model.order", "2".to_owned()),
                    ("segment.0.elements", case.elements.to_string()),
                    ("solver.t_end", format!("{:e}", PERIODS * free_period())),
                    ("output.every", format!("{FREE_EVERY:e}")),
                ]);
                root.join("scenes").join("kane-spin-up.toml")
            }
            Problem::SpinUpGravity => {
                overrides.push(("segment.0.elements", case.elements.to_string()));
                root.join("scenes").join("kane-spin-up-gravity.toml")
            }
        };
        overrides.extend(case.solver_overrides());
        let overrides: Vec<(&str, &str)> =
            overrides.iter().map(|(k, v)| (*k, v.as_str())).collect();
        let mut model = scene::load(&scene_file, &overrides).map_err(|e| e.to_string())?;
        if self == Problem::FreeVibration {
            // Clamped and still: no spin-up.
            model.motion = ReferenceMotionSpec::default();
        }
        Ok(model)
    }
}

/// √(EI/ρAL⁴) of the Kane beam, 1/s.
fn kane_scale() -> f64 {
    let (e, i, rho, a, l) = (7.0e10, 2.0e-7, 3000.0, 4.0e-4, 10.0_f64);
    (e * i / (rho * a * l.powi(4))).sqrt()
}

/// ω₃ of the Euler-Bernoulli cantilever, rad/s.
fn free_omega() -> f64 {
    BETA3_L * BETA3_L * kane_scale()
}

/// The period of ω₃, s.
fn free_period() -> f64 {
    2.0 * std::f64::consts::PI / free_omega()
}

/// What a run of a further problem delivered: `(t, tip_v, root axial
/// force)` at every record (`tip_w` for the spin-up under gravity).
struct Run {
    records: Vec<[f64; 3]>,
    wall_time: f64,
    counters: Option<Counters>,
    outcome: RunOutcome,
}

fn run(problem: Problem, model: &ModelSpec, budget: Option<f64>) -> Result<Run, String> {
    let start = std::time::Instant::now();
    let mut records = Vec::new();
    let result = {
        let lateral = if problem == Problem::SpinUpGravity {
            2
        } else {
            1
        };
        let mut observe = |r: &Record| {
            records.push([r.t, r.tip[lateral], r.root_axial_force]);
            match budget {
                Some(b) if start.elapsed().as_secs_f64() > b => ControlFlow::Break(()),
                _ => ControlFlow::Continue(()),
            }
        };
        // SIGINT or SIGTERM stops the run at a step boundary; the study
        // then writes what ran.
        let options = RunOptions::default().interrupted(&crate::signals::interrupted);
        let options = match problem {
            Problem::Telescopic | Problem::SpinUpGravity => options,
            Problem::FreeVibration => options.start(Start::Mode {
                mode: MODE,
                tip_amplitude: AMPLITUDE,
            }),
        };
        simulate(model, options, &mut observe).map_err(|e| e.to_string())
    }?;
    Ok(Run {
        records,
        wall_time: result.wall_time,
        counters: Some(result.counters),
        outcome: run_outcome(result.outcome, budget),
    })
}

/// The measures of a completed run.
#[derive(Clone, Copy, Debug)]
struct Measure {
    /// The error the front is drawn on.
    error: f64,
    /// Telescopic: the root axial force's relative error. Free vibration:
    /// the integrator's share of the phase error (the mesh's removed), rad.
    second: f64,
    /// Free vibration: the amplitude ratio after 100 periods.
    third: Option<f64>,
}

/// The phase of `records` against cos ω t at the end, unwrapped period by
/// period, rad (positive: ahead), and the amplitude of the last period.
fn phase_and_amplitude(records: &[[f64; 3]], omega: f64) -> Result<(f64, f64), String> {
    let period = 2.0 * std::f64::consts::PI / omega;
    let t_end = records.last().ok_or("no records")?[0];
    let periods = (t_end / period + 1e-9).floor() as usize;
    if periods == 0 {
        return Err("less than one period recorded".into());
    }
    let mut phase: Option<f64> = None;
    let mut amplitude = 0.0;
    let mut t_mid = 0.0;
    for k in 0..periods {
        let (t0, t1) = (k as f64 * period, (k + 1) as f64 * period);
        // Least squares on the window: [cc cs; cs ss] (a, b) = (xc, xs).
        let (mut cc, mut cs, mut ss, mut xc, mut xs) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for r in records.iter().filter(|r| r[0] >= t0 && r[0] < t1) {
            let (c, s) = ((omega * r[0]).cos(), (omega * r[0]).sin());
            cc += c * c;
            cs += c * s;
            ss += s * s;
            xc += r[1] * c;
            xs += r[1] * s;
        }
        let det = cc * ss - cs * cs;
        if det <= 0.0 {
            return Err(format!("period {k} has too few records"));
        }
        let a = (xc * ss - xs * cs) / det;
        let b = (xs * cc - xc * cs) / det;
        // x = A cos(ωt + δ) = A cos δ cos ωt − A sin δ sin ωt.
        let raw = (-b).atan2(a);
        phase = Some(match phase {
            None => raw,
            Some(p) => {
                let two_pi = 2.0 * std::f64::consts::PI;
                p + (raw - p + std::f64::consts::PI).rem_euclid(two_pi) - std::f64::consts::PI
            }
        });
        amplitude = a.hypot(b);
        t_mid = 0.5 * (t0 + t1);
    }
    // The phase grows linearly: carry the last window's to the end time.
    let phase = phase.expect("at least one period") * t_end / t_mid;
    Ok((phase, amplitude))
}

/// The reference of a problem: records (telescopic) or the discretized
/// model's ω₃ per mesh (free vibration), with a line describing it.
enum Reference {
    Records {
        records: Vec<[f64; 3]>,
        max_tip_v: f64,
        max_axial: f64,
        description: String,
    },
    Frequencies {
        /// (elements, ω₃ of the discretized model, rad/s).
        discrete: Vec<(usize, f64)>,
        description: String,
    },
}

impl Reference {
    fn description(&self) -> &str {
        match self {
            Reference::Records { description, .. } | Reference::Frequencies { description, .. } => {
                description
            }
        }
    }
}

fn largest_difference(a: &[[f64; 3]], b: &[[f64; 3]], column: usize) -> Result<f64, String> {
    if a.len() != b.len() {
        return Err(format!("{} records against {}", a.len(), b.len()));
    }
    let mut max = 0.0_f64;
    for (x, y) in a.iter().zip(b) {
        if (x[0] - y[0]).abs() > super::cases::TIME_MATCH {
            return Err(format!("record at t = {} s against t = {} s", x[0], y[0]));
        }
        max = max.max((x[column] - y[column]).abs());
    }
    Ok(max)
}

fn reference(problem: Problem, root: &Path, quick: bool) -> Result<Reference, String> {
    match problem {
        Problem::Telescopic | Problem::SpinUpGravity => {
            // The telescopic reference: generalized-α at a small fixed step,
            // checked by adaptive Radau IIA. The spin-up under gravity: the
            // second-order scheme at 2.5e-4 s is 1e-4 off there, so adaptive
            // Radau IIA at 1e-12 is the reference, checked by adaptive
            // RODAS4 at 1e-10 (another method).
            let (elements, main_case, check_case) = if problem == Problem::Telescopic {
                let (elements, dt) = if quick { (8, 5e-4) } else { (16, 2.5e-4) };
                let main = Case {
                    integrator: Integrator::AlphaFixed,
                    element: ElementKind::CubicAxial,
                    elements,
                    parameter: dt,
                };
                let check = Case {
                    integrator: Integrator::RadauAdaptive,
                    parameter: 1e-12,
                    ..main
                };
                (elements, main, check)
            } else {
                let elements = if quick { 32 } else { 64 };
                let main = Case {
                    integrator: Integrator::RadauAdaptive,
                    element: ElementKind::CubicAxial,
                    elements,
                    parameter: 1e-12,
                };
                let check = Case {
                    integrator: Integrator::RodasAdaptive,
                    parameter: 1e-10,
                    ..main
                };
                (elements, main, check)
            };
            let (per, lateral) = if problem == Problem::Telescopic {
                (" per tube", "tip_v")
            } else {
                ("", "tip_w")
            };
            let (main_model, check_model) = (
                problem.model(root, &main_case)?,
                problem.model(root, &check_case)?,
            );
            let (main, check) = std::thread::scope(|s| {
                let check = s.spawn(|| run(problem, &check_model, None));
                let main = run(problem, &main_model, None);
                (
                    main,
                    check.join().expect("the reference check does not panic"),
                )
            });
            let (main, check) = (main?, check?);
            for (case, r) in [(&main_case, &main), (&check_case, &check)] {
                if r.outcome != RunOutcome::Completed {
                    return Err(format!("{}: {}", case.describe(), r.outcome));
                }
            }
            let max_tip_v = main.records.iter().map(|r| r[1].abs()).fold(0.0, f64::max);
            let max_axial = main.records.iter().map(|r| r[2].abs()).fold(0.0, f64::max);
            let difference = largest_difference(&main.records, &check.records, 1)?;
            Ok(Reference::Records {
                description: format!(
                    "reference: {elements} cubic-axial elements{per}, {} ({:.1} s); {} on the same mesh \
                     differs by {:.2e} relative in {lateral}; max|{lateral}_ref| = {max_tip_v:.6} m",
                    main_case.describe(),
                    main.wall_time,
                    check_case.describe(),
                    difference / max_tip_v
                ),
                records: main.records,
                max_tip_v,
                max_axial,
            })
        }
        Problem::FreeVibration => {
            let mut discrete = Vec::new();
            for n in problem.meshes() {
                let case = Case {
                    integrator: Integrator::RadauFixed,
                    element: ElementKind::CubicAxial,
                    elements: n,
                    parameter: 0.01,
                };
                let model = problem.model(root, &case)?;
                let modes = flexbeam::modal::modes(&model, 0.0, MODE).map_err(|e| e.to_string())?;
                discrete.push((n, modes.modes[MODE - 1].omega));
            }
            let mut description = format!(
                "reference: Euler-Bernoulli ω3 = (β3 L)² √(EI/ρAL⁴) = {:.6} rad/s, 100 periods = {:.4} s; \
                 the discretized model's ω3:",
                free_omega(),
                PERIODS * free_period()
            );
            for (n, w) in &discrete {
                description.push_str(&format!(
                    " ×{n} {w:.6} rad/s (phase after 100 periods {:+.3e} rad);",
                    (w - free_omega()) * PERIODS * free_period()
                ));
            }
            Ok(Reference::Frequencies {
                discrete,
                description: description.trim_end_matches(';').to_owned(),
            })
        }
    }
}

fn measure(run: &Run, reference: &Reference, case: &Case) -> Result<Measure, String> {
    match reference {
        Reference::Records {
            records,
            max_tip_v,
            max_axial,
            ..
        } => Ok(Measure {
            error: largest_difference(&run.records, records, 1)? / max_tip_v,
            second: largest_difference(&run.records, records, 2)? / max_axial,
            third: None,
        }),
        Reference::Frequencies { discrete, .. } => {
            let (phase, amplitude) = phase_and_amplitude(&run.records, free_omega())?;
            let t_end = run.records.last().map_or(0.0, |r| r[0]);
            let omega_h = discrete
                .iter()
                .find(|(n, _)| *n == case.elements)
                .map(|(_, w)| *w)
                .ok_or("no discrete frequency for the mesh")?;
            let mesh_share = (omega_h - free_omega()) * t_end;
            let integrator_share = phase - mesh_share;
            Ok(Measure {
                error: integrator_share.abs() + mesh_share.abs(),
                second: integrator_share.abs(),
                third: Some(amplitude / AMPLITUDE),
            })
        }
    }
}

/// One row of a further problem.
struct Row {
    case: Case,
    run: Run,
    measure: Option<Measure>,
}

impl Row {
    fn point(&self) -> (f64, f64) {
        (
            self.run.wall_time,
            self.measure.map_or(f64::NAN, |m| m.error),
        )
    }
}

/// The problem's runs, written to `out/<name>/` and printed. Returns the
/// rows' `(case, wall time, error)` of completed runs, for the advice.
pub(super) fn study(
    problem: Problem,
    root: &Path,
    quick: bool,
    budget: f64,
    out: &Path,
) -> Result<Vec<(Case, f64, f64)>, String> {
    eprintln!("{}: reference ...", problem.name());
    let reference = reference(problem, root, quick)?;
    eprintln!("  {}", reference.description());
    let mut rows: Vec<Row> = Vec::new();
    for case in problem.cases(quick) {
        let over = rows.iter().any(|r| {
            matches!(r.run.outcome, RunOutcome::OverBudget { .. })
                && case.at_least_as_costly_as(&r.case)
        });
        let skipped = |because: &str| Run {
            records: Vec::new(),
            wall_time: f64::NAN,
            counters: None,
            outcome: RunOutcome::Skipped {
                because: because.into(),
            },
        };
        let run = if crate::signals::interrupted() {
            skipped("the study was interrupted")
        } else if over {
            skipped("a cheaper case of its family exceeded the budget")
        } else {
            run(problem, &problem.model(root, &case)?, Some(budget))?
        };
        let measure = if run.outcome == RunOutcome::Completed {
            Some(
                measure(&run, &reference, &case)
                    .map_err(|e| format!("{}: {e}", case.describe()))?,
            )
        } else {
            None
        };
        eprintln!(
            "  {:<40} {:>8.2} s  {}",
            case.describe(),
            run.wall_time,
            measure.map_or_else(|| run.outcome.to_string(), |m| format!("{:.3e}", m.error))
        );
        rows.push(Row { case, run, measure });
    }
    let dir = out.join(problem.name());
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let points: Vec<(f64, f64)> = rows.iter().map(Row::point).collect();
    let front = pareto::front(&points);
    write_csv(problem, &dir.join("work-precision.csv"), &rows, &front)?;
    plot(problem, &dir, &rows)?;
    print_table(problem, &rows, &front, &reference);
    Ok(rows
        .iter()
        .filter_map(|r| Some((r.case, r.run.wall_time, r.measure?.error)))
        .collect())
}

fn second_name(problem: Problem) -> &'static str {
    match problem {
        Problem::Telescopic | Problem::SpinUpGravity => "root_axial_relative_error",
        Problem::FreeVibration => "integrator_phase_error_rad",
    }
}

fn write_csv(problem: Problem, path: &Path, rows: &[Row], front: &[bool]) -> Result<(), String> {
    let fail = |e: csv::Error| format!("{}: {e}", path.display());
    let mut w = csv::Writer::from_path(path).map_err(fail)?;
    w.write_record([
        "integrator",
        "element",
        "elements",
        "dt_or_tol",
        "wall_time_s",
        "steps",
        "rejected",
        "newton_iterations",
        "factorizations",
        "error",
        second_name(problem),
        "amplitude_ratio",
        "pareto",
        "outcome",
    ])
    .map_err(fail)?;
    let number = |x: Option<f64>| {
        x.filter(|v| v.is_finite())
            .map_or_else(String::new, format_number)
    };
    let count = |x: Option<u64>| x.map_or_else(String::new, |v| v.to_string());
    for (r, on) in rows.iter().zip(front) {
        let c = r.run.counters;
        w.write_record([
            r.case.integrator.name().to_owned(),
            r.case.element.name().to_owned(),
            r.case.elements.to_string(),
            format_number(r.case.parameter),
            number(Some(r.run.wall_time)),
            count(c.map(|c| c.steps)),
            count(c.map(|c| c.rejected_steps)),
            count(c.map(|c| c.newton_iterations)),
            count(c.map(|c| c.factorizations)),
            number(r.measure.map(|m| m.error)),
            number(r.measure.map(|m| m.second)),
            number(r.measure.and_then(|m| m.third)),
            on.to_string(),
            r.run.outcome.to_string(),
        ])
        .map_err(fail)?;
    }
    w.flush().map_err(|e| format!("{}: {e}", path.display()))
}

fn plot(problem: Problem, dir: &Path, rows: &[Row]) -> Result<(), String> {
    // The front of all runs and each integrator's own front, one colour each.
    let runs: Vec<(Integrator, (f64, f64))> = rows
        .iter()
        .map(|r| (r.case.integrator, r.point()))
        .collect();
    let series = pareto::plot_curves(&runs);
    plot_xy(
        &dir.join("work-precision"),
        &format!("{}: work-precision", problem.title()),
        "wall time [s]",
        problem.error_label(),
        &series,
        true,
        true,
    )
    .map(|_| ())
    .map_err(|e| e.to_string())
}

fn print_table(problem: Problem, rows: &[Row], front: &[bool], reference: &Reference) {
    println!("\n{} — {}", problem.name(), problem.title());
    println!(
        "{:<26} {:>3} {:>8} {:>8} {:>7} {:>7} {:>7} {:>10} {:>10} {:>6}  front",
        "integrator",
        "n",
        "dt/tol",
        "wall [s]",
        "steps",
        "newton",
        "factor",
        "error",
        match problem {
            Problem::Telescopic | Problem::SpinUpGravity => "axial err",
            Problem::FreeVibration => "integrator",
        },
        "ampl."
    );
    for (r, on) in rows.iter().zip(front) {
        let c = r.run.counters;
        let count = |x: Option<u64>| x.map_or_else(|| "-".into(), |v| v.to_string());
        let (error, second, third) = match r.measure {
            Some(m) => (
                format!("{:.3e}", m.error),
                format!("{:.3e}", m.second),
                m.third.map_or_else(|| "-".into(), |a| format!("{a:.4}")),
            ),
            None => (r.run.outcome.to_string(), String::new(), String::new()),
        };
        println!(
            "{:<26} {:>3} {:>8} {:>8} {:>7} {:>7} {:>7} {:>10} {:>10} {:>6}  {}",
            r.case.integrator.name(),
            r.case.elements,
            format!("{:e}", r.case.parameter),
            if r.run.wall_time.is_finite() {
                format!("{:.3}", r.run.wall_time)
            } else {
                "-".into()
            },
            count(c.map(|c| c.steps)),
            count(c.map(|c| c.newton_iterations)),
            count(c.map(|c| c.factorizations)),
            error,
            second,
            third,
            if *on { "*" } else { "" }
        );
    }
    println!("{}", reference.description());
    let points: Vec<(f64, f64)> = rows.iter().map(Row::point).collect();
    let describe = |i: usize| format!("{} ({:.3} s)", rows[i].case.describe(), points[i].0);
    pareto::print_cheapest(&points, problem.targets(), &describe);
    println!("Pareto front (cheapest first):");
    let mut on: Vec<usize> = (0..rows.len()).filter(|&i| front[i]).collect();
    on.sort_by(|&a, &b| points[a].0.total_cmp(&points[b].0));
    for i in on {
        let r = &rows[i];
        println!(
            "  {:<40} {:>8.3} s  error {:.3e}",
            r.case.describe(),
            r.run.wall_time,
            points[i].1
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_phase_of_a_shifted_cosine_is_its_shift_at_the_end() {
        // x = A cos(ω' t) with ω' = ω (1 + 1e-4): the phase after 100
        // periods is 100 · 2π · 1e-4 ahead.
        let omega = 10.0;
        let omega_num = omega * (1.0 + 1e-4);
        let period = 2.0 * std::f64::consts::PI / omega;
        let t_end = 100.0 * period;
        let records: Vec<[f64; 3]> = (0..=((t_end / 1e-3) as usize))
            .map(|k| {
                let t = k as f64 * 1e-3;
                [t, 0.5 * (omega_num * t).cos(), 0.0]
            })
            .collect();
        let (phase, amplitude) = phase_and_amplitude(&records, omega).unwrap();
        let expected = (omega_num - omega) * records.last().unwrap()[0];
        assert!(
            (phase - expected).abs() < 1e-3 * expected,
            "{phase} against {expected}"
        );
        // The fit at ω of a cosine at ω' drifting by 2π·1e-4 over the
        // window overestimates its amplitude by about 5e-5 of it.
        assert!((amplitude - 0.5).abs() < 1e-4, "{amplitude}");
    }

    #[test]
    fn a_phase_beyond_pi_is_unwrapped() {
        // 1 % fast: 2π after 100 periods, far beyond the ±π of atan2.
        let omega = 3.0;
        let omega_num = omega * 1.01;
        let period = 2.0 * std::f64::consts::PI / omega;
        let records: Vec<[f64; 3]> = (0..=((100.0 * period / 2e-3) as usize))
            .map(|k| {
                let t = k as f64 * 2e-3;
                [t, (omega_num * t).cos(), 0.0]
            })
            .collect();
        let (phase, _) = phase_and_amplitude(&records, omega).unwrap();
        let expected = (omega_num - omega) * records.last().unwrap()[0];
        assert!(
            (phase - expected).abs() < 1e-2 * expected,
            "{phase} against {expected}"
        );
    }
}
