//! The model-error table: how far each generated measure family and order
//! lies from the exact-kinematics model (`crate::oracle::exact`) on the
//! same mesh (the *model error*), beside how far it lies from itself on a
//! refined mesh (the *discretization error*). docs/model-error.md holds the
//! measured table; this module computes its rows so that new variants can
//! be added by one line each.

use crate::oracle::exact::ExactElement;
use crate::oracle::exact_variants::{ExactXyCubicAxial, ExactXzCubicAxial};
use crate::reference::elastica::Tip;
use crate::support::{cantilever_model, history_error, kane_section, kane_spin_up, run_records};
use crate::tip_load::{StrainModel, TipLoad, TipLoadedCantilever};
use flexbeam::modal::modes_of;
use flexbeam::simulate::{Outcome, Record, Simulation};
use flexbeam_generated::{BeamElement, ElementKind, Fields};

/// One row of the table.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelErrorRow {
    /// The case (load or motion) and its measure of error.
    pub case: String,
    /// The model measured.
    pub model: String,
    /// Distance to the exact-kinematics model on the same mesh (`None`
    /// where the model has no solution).
    pub model_error: Option<f64>,
    /// Distance to the same model on the refined mesh.
    pub discretization_error: Option<f64>,
}

/// Elements of the measured mesh and of its refinement.
pub const ELEMENTS: usize = 16;
/// Elements of the refined mesh.
pub const REFINED: usize = 64;

/// The static cases: a dead transverse tip force PL²/EI (first field) or a
/// tip moment ML/EI (second), on Kane's section and L = 10 m
/// (EA L²/EI = 2e5), with the load steps used.
pub const STATIC_CASES: [(f64, f64, usize); 11] = [
    (0.5, 0.0, 5),
    (1.0, 0.0, 10),
    (2.0, 0.0, 10),
    (3.0, 0.0, 10),
    (5.0, 0.0, 20),
    (10.0, 0.0, 40),
    (0.0, 0.5, 4),
    (0.0, 1.0, 8),
    (0.0, 2.0, 16),
    (0.0, std::f64::consts::PI, 26),
    (0.0, std::f64::consts::TAU, 51),
];

const LENGTH: f64 = 10.0;

/// The tip over L of the cantilever of `elements` cubic-axial elements
/// under a static case, or `None` without equilibrium.
pub fn static_tip<M: StrainModel + ?Sized>(
    model: &M,
    elements: usize,
    force: f64,
    moment: f64,
    steps: usize,
) -> Option<Tip> {
    let section = kane_section();
    let beam = TipLoadedCantilever {
        elements,
        length: LENGTH,
        section,
    };
    let load = TipLoad {
        axial: 0.0,
        lateral: force * section.eiz / (LENGTH * LENGTH),
        moment: moment * section.eiz / LENGTH,
    };
    beam.solve(model, load, steps).ok().map(|(_, tip)| Tip {
        u: tip.u / LENGTH,
        v: tip.s / LENGTH,
        rotation: tip.rotation,
    })
}

/// Largest tip displacement difference over L.
pub fn tip_distance(a: &Tip, b: &Tip) -> f64 {
    (a.u - b.u).abs().max((a.v - b.v).abs())
}

/// The static rows of one model (x-y, cubic-axial): tip displacement
/// difference over L at [`ELEMENTS`] elements to the exact model, and to
/// itself at [`REFINED`] elements.
pub fn static_rows<M: StrainModel + ?Sized>(name: &str, model: &M) -> Vec<ModelErrorRow> {
    let exact = ExactElement::new(Fields::Xy, ElementKind::CubicAxial);
    STATIC_CASES
        .iter()
        .map(|&(force, moment, steps)| {
            let case = if force != 0.0 {
                format!("tip force PL²/EI = {force}: tip displacement / L")
            } else {
                format!("tip moment ML/EI = {moment:.4}: tip displacement / L")
            };
            let reference = static_tip(&exact, ELEMENTS, force, moment, steps);
            let coarse = static_tip(model, ELEMENTS, force, moment, steps);
            let fine = static_tip(model, REFINED, force, moment, steps);
            ModelErrorRow {
                case,
                model: name.to_string(),
                model_error: reference.zip(coarse).map(|(r, c)| tip_distance(&r, &c)),
                discretization_error: coarse.zip(fine).map(|(c, f)| tip_distance(&c, &f)),
            }
        })
        .collect()
}

/// The rows as a Markdown table: one row per case, and per model its model
/// error and its discretization error in two columns (only the latter for
/// a model whose model errors are all zero: the reference).
pub fn markdown(rows: &[ModelErrorRow]) -> String {
    let mut cases: Vec<&str> = Vec::new();
    let mut models: Vec<&str> = Vec::new();
    for r in rows {
        if !cases.contains(&r.case.as_str()) {
            cases.push(&r.case);
        }
        if !models.contains(&r.model.as_str()) {
            models.push(&r.model);
        }
    }
    let reference = |m: &str| {
        rows.iter()
            .filter(|r| r.model == m)
            .all(|r| r.model_error == Some(0.0))
    };
    let cell = |x: Option<f64>| x.map_or("no solution".to_string(), |x| format!("{x:.1e}"));
    let mut header = String::from("| case |");
    let mut rule = String::from("|---|");
    for m in &models {
        if !reference(m) {
            header.push_str(&format!(" {m}: model error |"));
            rule.push_str("---|");
        }
        header.push_str(&format!(" {m}: discretization |"));
        rule.push_str("---|");
    }
    let mut out = format!("{header}\n{rule}\n");
    for c in &cases {
        out.push_str(&format!("| {c} |"));
        for m in &models {
            let row = rows.iter().find(|r| r.case == *c && r.model == *m);
            if !reference(m) {
                out.push_str(&format!(" {} |", cell(row.and_then(|r| r.model_error))));
            }
            out.push_str(&format!(
                " {} |",
                cell(row.and_then(|r| r.discretization_error))
            ));
        }
        out.push('\n');
    }
    out
}

/// The Kane spin-up (`kane_spin_up`: Ωs = `spin`, cubic-axial elements,
/// step `dt`, records every 0.01 s) run by the runtime with the variant `K`.
///
/// # Panics
/// If the model cannot be set up or the run does not complete.
pub fn spin_up_records<K: BeamElement>(spin: f64, elements: usize, dt: f64) -> Vec<Record> {
    try_spin_up_records::<K>(spin, elements, dt)
        .unwrap_or_else(|| panic!("spin-up Ωs = {spin}, {elements} elements did not complete"))
}

/// [`spin_up_records`], or `None` when the run stops early (order 3's
/// spurious compression, order 2's divergence) or its tip leaves 10 m.
pub fn try_spin_up_records<K: BeamElement>(
    spin: f64,
    elements: usize,
    dt: f64,
) -> Option<Vec<Record>> {
    let mut spec = kane_spin_up(4, ElementKind::CubicAxial, elements, spin);
    spec.solver.dt = dt;
    let mut sim = Simulation::of::<K>(&spec).expect("the spin-up model sets up");
    sim.initialize(spec.initial).ok()?;
    let (outcome, rows) = run_records(&mut sim, spec.output.every);
    let bounded = rows.iter().all(|r| r.tip[1].abs() < 10.0);
    (outcome == Outcome::Completed && bounded).then_some(rows)
}

/// Final spins of the spin-up rows, rad/s.
pub const SPINS: [f64; 3] = [2.0, 4.0, 6.0];
/// Time step of the spin-up rows, s.
pub const SPIN_UP_DT: f64 = 1e-3;

/// The exact-kinematics spin-ups the rows compare with: for each of
/// [`SPINS`], the runs at [`ELEMENTS`] and [`REFINED`] elements.
pub struct SpinUpReference {
    /// Ωs, rad/s.
    pub spin: f64,
    /// The exact model at [`ELEMENTS`] elements.
    pub exact: Vec<Record>,
    /// The exact model at [`REFINED`] elements.
    pub refined: Vec<Record>,
}

/// Runs the exact-kinematics spin-ups (minutes in release).
pub fn spin_up_references() -> Vec<SpinUpReference> {
    SPINS
        .iter()
        .map(|&spin| SpinUpReference {
            spin,
            exact: spin_up_records::<ExactXyCubicAxial>(spin, ELEMENTS, SPIN_UP_DT),
            refined: spin_up_records::<ExactXyCubicAxial>(spin, REFINED, SPIN_UP_DT),
        })
        .collect()
}

/// The spin-up rows of the variant `K` (x-y, cubic-axial): the max
/// tip-history deviation relative to the peak tip deflection, against the
/// exact model at [`ELEMENTS`] elements and against `K` at [`REFINED`].
pub fn spin_up_rows<K: BeamElement>(
    name: &str,
    references: &[SpinUpReference],
) -> Vec<ModelErrorRow> {
    references
        .iter()
        .map(|r| {
            let coarse = try_spin_up_records::<K>(r.spin, ELEMENTS, SPIN_UP_DT);
            let fine = coarse
                .as_ref()
                .and_then(|_| try_spin_up_records::<K>(r.spin, REFINED, SPIN_UP_DT));
            ModelErrorRow {
                case: format!("Kane spin-up Ωs = {}: tip history / peak", r.spin),
                model: name.to_string(),
                model_error: coarse.as_ref().map(|c| history_error(c, &r.exact)),
                discretization_error: coarse.zip(fine).map(|(c, f)| history_error(&c, &f)),
            }
        })
        .collect()
}

/// The exact model's own spin-up rows (its discretization error).
pub fn exact_spin_up_rows(references: &[SpinUpReference]) -> Vec<ModelErrorRow> {
    references
        .iter()
        .map(|r| ModelErrorRow {
            case: format!("Kane spin-up Ωs = {}: tip history / peak", r.spin),
            model: "exact kinematics".to_string(),
            model_error: Some(0.0),
            discretization_error: Some(history_error(&r.exact, &r.refined)),
        })
        .collect()
}

/// γ = Ω √(ρAL⁴/EI) of the frequency rows.
pub const GAMMAS: [f64; 3] = [2.0, 5.0, 10.0];

/// The first two nondimensional frequencies of the variant `K` on Kane's
/// beam (L = 10 m, EA L²/EI = 2e5) spinning at γ about z, with `elements`
/// cubic-axial elements: chordwise (x-y, with Coriolis coupling) or
/// flapwise (x-z) by the variant's fields.
///
/// # Panics
/// If the modal analysis fails.
pub fn kane_frequencies<K: BeamElement>(gamma: f64, elements: usize) -> [f64; 2] {
    let spec = cantilever_model(K::FIELDS, ElementKind::CubicAxial, 4, elements, 10.0);
    let s = kane_section();
    let omega = gamma / (s.rho_a * 1e4 / s.eiz).sqrt();
    let r = modes_of::<K>(&spec, omega, 2).expect("modal analysis");
    [r.modes[0].nondimensional, r.modes[1].nondimensional]
}

/// The frequency rows of the variant `K` against the exact variant `E` of
/// the same fields: the relative difference of λ₁ and λ₂ (the larger), at
/// [`ELEMENTS`] elements, and of `K` against itself at [`REFINED`].
pub fn frequency_rows<K: BeamElement, E: BeamElement>(name: &str) -> Vec<ModelErrorRow> {
    let plane = match K::FIELDS {
        Fields::Xy => "chordwise (Coriolis)",
        Fields::Xz => "flapwise",
        Fields::Xyz => panic!("the frequency rows are planar"),
    };
    GAMMAS
        .iter()
        .map(|&gamma| {
            let relative =
                |a: [f64; 2], b: [f64; 2]| (a[0] / b[0] - 1.0).abs().max((a[1] / b[1] - 1.0).abs());
            let coarse = kane_frequencies::<K>(gamma, ELEMENTS);
            ModelErrorRow {
                case: format!("{plane} λ₁, λ₂, Kane's beam, γ = {gamma}: relative"),
                model: name.to_string(),
                model_error: Some(relative(coarse, kane_frequencies::<E>(gamma, ELEMENTS))),
                discretization_error: Some(relative(coarse, kane_frequencies::<K>(gamma, REFINED))),
            }
        })
        .collect()
}

/// Frequency rows of an x-y variant (chordwise) against the exact x-y one.
pub fn chordwise_rows<K: BeamElement>(name: &str) -> Vec<ModelErrorRow> {
    frequency_rows::<K, ExactXyCubicAxial>(name)
}

/// Frequency rows of an x-z variant (flapwise) against the exact x-z one.
pub fn flapwise_rows<K: BeamElement>(name: &str) -> Vec<ModelErrorRow> {
    frequency_rows::<K, ExactXzCubicAxial>(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table pivots the rows: a column pair per model, one column for
    /// the reference, "no solution" where a model has none.
    #[test]
    fn markdown_puts_each_model_in_two_columns() {
        let row = |case: &str, model: &str, m: Option<f64>, d: Option<f64>| ModelErrorRow {
            case: case.into(),
            model: model.into(),
            model_error: m,
            discretization_error: d,
        };
        let rows = [
            row("a", "exact", Some(0.0), Some(1e-6)),
            row("a", "o4", Some(2.5e-3), Some(4.5e-7)),
            row("b", "exact", Some(0.0), Some(2e-6)),
            row("b", "o4", None, None),
        ];
        let table = markdown(&rows);
        let lines: Vec<&str> = table.lines().collect();
        assert_eq!(
            lines[0],
            "| case | exact: discretization | o4: model error | o4: discretization |"
        );
        assert_eq!(lines[2], "| a | 1.0e-6 | 2.5e-3 | 4.5e-7 |");
        assert_eq!(lines[3], "| b | 2.0e-6 | no solution | no solution |");
    }
}
