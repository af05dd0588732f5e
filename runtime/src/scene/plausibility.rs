//! What is valid but likely a mistake: material constants outside the
//! range of metals and composites (a modulus typed in GPa, a density in
//! g/cm³), a run whose time series would be huge, and a spin above the
//! stability limit of the chosen model ([`spin_above_stability`]). Each a sentence naming the key,
//! the value and the likely cause; [`super::warnings`] adds them to its own.

use super::error::number;
use crate::model::{Material, ModelSpec};
use crate::simulate::Record;
use flexbeam_generated::{Axis, Fields};

/// Young's modulus of metals and composites, Pa: from soft metals and
/// glass-fibre laminates (lead 16 GPa, GFRP ~20 GPa; polymers reach 1 GPa)
/// to diamond (1.05 TPa) (Ashby, Materials Selection in Mechanical Design,
/// 4th ed. 2011, chart 4.3).
const YOUNG_RANGE: (f64, f64) = (1e9, 1.2e12);
/// The shear modulus of metals and composites, Pa: from the in-plane shear
/// of laminates (~1 GPa) to tungsten (161 GPa) and diamond (~500 GPa).
const SHEAR_RANGE: (f64, f64) = (3e8, 6e11);
/// The density of metals and composites, kg/m³: from magnesium and
/// composites (1400-1800) down to the light polymers they are laminated
/// with (~900), up to osmium (22 590) (Ashby, chart 4.3).
const DENSITY_RANGE: (f64, f64) = (800.0, 23_000.0);

/// The number of time-series values (rows × columns) above which a run's
/// output is said to be large: about 400 MB of `timeseries.csv`.
const OUTPUT_VALUES_LIMIT: f64 = 2e7;
/// Bytes per value in `timeseries.csv`, for the size estimate: up to 17
/// significant digits, a sign, an exponent and a comma.
const BYTES_PER_VALUE: f64 = 20.0;

/// Elements a segment at most of the model whose modes give the linear
/// model's buckling spin.
const MODAL_ELEMENTS: usize = 16;

/// Samples over [0, t_end] of a spin profile for its largest magnitude.
const SPIN_SAMPLES: usize = 2000;

/// The warnings of this module, in the order: materials, output size,
/// spin.
pub(super) fn plausibility(model: &ModelSpec) -> Vec<String> {
    let mut out = Vec::new();
    for (k, segment) in model.segments.iter().enumerate() {
        if let Some(material) = &segment.material {
            materials(k, material, &mut out);
        }
    }
    out.extend(output_size(model));
    out.extend(spin_above_stability(model));
    out
}

/// A unit a value may have been given in, by mistake, and its factor to the
/// scene's unit.
struct Unit {
    name: &'static str,
    factor: f64,
}

/// The moduli's units a scene may have been written in instead of Pa.
const MODULUS_UNITS: &[Unit] = &[
    Unit {
        name: "GPa",
        factor: 1e9,
    },
    Unit {
        name: "MPa (N/mm², the mm-t-s system)",
        factor: 1e6,
    },
    Unit {
        name: "psi",
        factor: 6894.757,
    },
    Unit {
        name: "kPa",
        factor: 1e3,
    },
];

/// The density's units a scene may have been written in instead of kg/m³.
const DENSITY_UNITS: &[Unit] = &[
    Unit {
        name: "g/cm³",
        factor: 1e3,
    },
    Unit {
        name: "t/mm³ (the mm-t-s system)",
        factor: 1e12,
    },
    Unit {
        name: "lb/in³",
        factor: 27_679.9,
    },
    Unit {
        name: "kg/cm³",
        factor: 1e6,
    },
];

/// One constant against its range; the first unit that brings it into the
/// range is named as the likely mistake.
fn constant(
    key: &str,
    value: f64,
    unit: &str,
    what: &str,
    range: (f64, f64),
    units: &[Unit],
    out: &mut Vec<String>,
) {
    if (range.0..=range.1).contains(&value) {
        return;
    }
    let side = if value < range.0 { "below" } else { "above" };
    let cause = units
        .iter()
        .find(|u| (range.0..=range.1).contains(&(value * u.factor)))
        .map_or_else(String::new, |u| {
            format!(
                "; it looks like a value in {}: {} {} is {} {unit}",
                u.name,
                number(value),
                u.name.split(' ').next().unwrap_or(u.name),
                number(value * u.factor),
            )
        });
    out.push(format!(
        "`{key}` = {} {unit} is {side} the {what} of metals and composites ({} to {} {unit}){cause}. \
         The scene's units are SI (Pa, kg/m³, m).",
        number(value),
        number(range.0),
        number(range.1),
    ));
}

fn materials(k: usize, material: &Material, out: &mut Vec<String>) {
    constant(
        &format!("segment[{k}].E"),
        material.young,
        "Pa",
        "Young's modulus",
        YOUNG_RANGE,
        MODULUS_UNITS,
        out,
    );
    if let Some(shear) = material.shear {
        constant(
            &format!("segment[{k}].G"),
            shear,
            "Pa",
            "shear modulus",
            SHEAR_RANGE,
            MODULUS_UNITS,
            out,
        );
    }
    constant(
        &format!("segment[{k}].rho"),
        material.rho,
        "kg/m³",
        "density",
        DENSITY_RANGE,
        DENSITY_UNITS,
        out,
    );
}

/// The rows × columns of `timeseries.csv` when they exceed
/// [`OUTPUT_VALUES_LIMIT`], with the size in bytes.
fn output_size(model: &ModelSpec) -> Option<String> {
    let (t_end, every) = (model.solver.t_end, model.output.every);
    let rows = (t_end / every).floor() + 2.0;
    let columns = Record::columns(model.hub.is_some()).len() as f64;
    let values = rows * columns;
    if values <= OUTPUT_VALUES_LIMIT {
        return None;
    }
    Some(format!(
        "the time series would have about {} rows × {} columns ({} values, about {} of \
         timeseries.csv): `solver.t_end` = {} s with a row every `output.every` = {} s; \
         a larger `output.every` or a shorter `solver.t_end` makes it smaller (the summary's \
         extremes are taken over every step whatever the interval).",
        about(rows),
        columns,
        about(values),
        bytes(values * BYTES_PER_VALUE),
        number(t_end),
        number(every),
    ))
}

/// `x` to three significant digits, for a message.
fn about(x: f64) -> String {
    number(format!("{x:.2e}").parse().unwrap_or(x))
}

/// `3.2 GB`.
fn bytes(n: f64) -> String {
    let units = ["B", "kB", "MB", "GB", "TB", "PB"];
    let mut value = n;
    for unit in &units[..units.len() - 1] {
        if value < 1000.0 {
            return format!("{value:.0} {unit}");
        }
        value /= 1000.0;
    }
    format!("{} PB", number(value))
}

/// The spin of the joint over the run, sampled: `ω(t)` in joint components
/// at [`SPIN_SAMPLES`] + 1 times over [0, t_end], from the rate profiles
/// (`motion.omega_x/y/z`) or the angle profiles (`motion.rotation`) alike.
/// `None` when the motion cannot be built (an error reported elsewhere).
fn spin_history(model: &ModelSpec) -> Option<Vec<(f64, [f64; 3])>> {
    let motion = crate::reference::JointMotion::new(&model.motion).ok()?;
    let t_end = model.solver.t_end;
    Some(
        (0..=SPIN_SAMPLES)
            .map(|i| {
                let t = t_end * i as f64 / SPIN_SAMPLES as f64;
                (t, motion.at(t).omega)
            })
            .filter(|(_, w)| w.iter().all(|x| x.is_finite()))
            .collect(),
    )
}

/// The largest |ω_k| over the history and when it is reached.
fn peak(history: &[(f64, [f64; 3])], k: usize) -> (f64, f64) {
    history.iter().fold((0.0, 0.0), |(best, when), &(t, w)| {
        if w[k].abs() > best {
            (w[k].abs(), t)
        } else {
            (best, when)
        }
    })
}

/// The spins the chosen model cannot hold, with both values. Each rests on
/// the stiffness of the model linearized about its undeformed state, whose
/// lowest frequencies [`lowest_in_plane`] computes:
///
/// - **The linear model (order 2), a spin about y or z** (normal to the
///   beam): it has no geometric stiffening, so its stiffness in the plane
///   of the spin is K − Ω²M (the centrifugal softening, FORMULATION.md
///   section 2), which loses its definiteness at Ω = ω₁, the lowest
///   non-rotating frequency of the modes in that plane; beyond it the
///   linear response grows without bound (the divergence of the
///   "conventional" model in the Kane, Ryan & Banerjee 1987 spin-up; a
///   gyroscopic coupling cannot stabilize a single negative stiffness,
///   Thomson-Tait).
/// - **Any order, a spin about the beam's own axis x alone**: the
///   centrifugal force of a lateral displacement is lateral, with no axial
///   tension to stiffen the beam, so every model softens by Ω² in both
///   lateral directions. In a plane (`"xy"`, `"xz"`) the one lateral field
///   has no gyroscopic partner and buckles above its ω₁. In space
///   (`"xyz"`) the Coriolis force couples the two lateral fields: with
///   equal first frequencies they are stable at any spin (the undamped
///   beam is the non-rotating one seen from a turning frame), with unequal
///   ones unstable while the spin lies between them (the rotating
///   asymmetric shaft: Genta, Dynamics of Rotating Systems, 2005, section
///   4.8); a profile is continuous, so its spins fill [min, max] and the
///   band is met when that interval overlaps it.
///
/// What is not covered, and why:
///
/// - Orders 3, 4 and 6 under a spin about y or z: their linearization
///   about the undeformed state keeps the centrifugal tension's geometric
///   stiffening (the `½EA u'v'²` term, FORMULATION.md section 2), so the
///   undeformed state has no spin limit to warn of. Order 3 does fail on a
///   spin-up, but at any spin (the Kane spin-up near t = 1.5 s at
///   Ωs = 2, 4 and 6 rad/s alike, docs/scenes.md): the spurious compression
///   of its truncated energy at tip slopes of order r/L, a deflection
///   limit the run's model-range warnings watch
///   ([`crate::range_watch::deflection_range`]), not a spin limit.
/// - A spin about x combined with one about y or z, for orders above 2: the
///   tension of the latter stiffens what the former softens, and the
///   balance needs the modes under the combined spin, not a comparison of
///   two numbers.
/// - A hub (`[hub]`): its spin is not prescribed but the outcome of the
///   torque and the beam's reaction, unknown before the run.
/// - Damping: Rayleigh damping turning with the beam (stiffness-
///   proportional, internal) destabilizes a spin about x above the first
///   frequency even for a symmetric section; the undamped band is what is
///   warned of.
fn spin_above_stability(model: &ModelSpec) -> Vec<String> {
    if model.hub.is_some() {
        return Vec::new();
    }
    let Some(history) = spin_history(model) else {
        return Vec::new();
    };
    let key = |k: usize| {
        if model.motion.rotation.is_some() {
            "`motion.rotation`".to_owned()
        } else {
            format!("`motion.omega_{}`", ["x", "y", "z"][k])
        }
    };
    let about = |k: usize| {
        if model.motion.rotation.is_some() {
            format!(" about the joint's {} axis", ["x", "y", "z"][k])
        } else {
            String::new()
        }
    };
    let length = if model.length_varies() {
        " (of the beam at its t = 0 lengths)"
    } else {
        ""
    };
    // The planes the fields carry: the normal axis and its lateral field.
    let planes: Vec<(usize, Axis)> = match model.fields {
        Fields::Xy => vec![(2, Axis::Z)],
        Fields::Xz => vec![(1, Axis::Y)],
        Fields::Xyz => vec![(1, Axis::Y), (2, Axis::Z)],
    };
    let mut out = Vec::new();
    if model.order == 2 {
        for &(k, axis) in &planes {
            let (spin, when) = peak(&history, k);
            if spin == 0.0 {
                continue;
            }
            let Some(critical) = lowest_in_plane(model, axis) else {
                continue;
            };
            if spin <= critical {
                continue;
            }
            out.push(format!(
                "{} reaches {} rad/s{} (at t = {} s), above {} rad/s, the spin at which \
                 the linear model (`model.order` = 2) buckles in the plane of the spin: it has no \
                 geometric stiffening, so the centrifugal softening −Ω²M cancels the stiffness of \
                 its lowest mode in that plane at Ω = that mode's non-rotating frequency{length} \
                 (FORMULATION.md section 2); beyond it the response grows without bound. \
                 Orders 4 and 6 have the stiffening (`model.order` = 4 or 6).",
                key(k),
                number(spin),
                about(k),
                number(when),
                number(critical),
            ));
        }
    }
    let (axial, when) = peak(&history, 0);
    let normal = peak(&history, 1).0.max(peak(&history, 2).0);
    if axial > 0.0 && normal == 0.0 {
        let frequencies: Vec<f64> = planes
            .iter()
            .filter_map(|&(_, axis)| lowest_in_plane(model, axis))
            .collect();
        let slowest = history
            .iter()
            .map(|(_, w)| w[0].abs())
            .fold(f64::INFINITY, f64::min);
        let tail = "a spin about the beam's own axis has no axial tension to stiffen it, so \
                    every model order softens by Ω² laterally";
        match (model.fields, frequencies.as_slice()) {
            (Fields::Xy | Fields::Xz, &[critical]) if axial > critical => out.push(format!(
                "{} reaches {} rad/s{} (at t = {} s), above {} rad/s, the lowest lateral \
                 frequency of the beam{length}: {tail}, and in a plane nothing holds the \
                 lateral field beyond it (the beam buckles whatever `model.order`); \
                 `model.fields` = \"xyz\" has the gyroscopic coupling of the two lateral \
                 directions.",
                key(0),
                number(axial),
                about(0),
                number(when),
                number(critical),
            )),
            (Fields::Xyz, &[w_y, w_z]) => {
                let (lo, hi) = (w_y.min(w_z), w_y.max(w_z));
                if hi - lo > 1e-6 * hi && axial > lo && slowest < hi {
                    out.push(format!(
                        "{} reaches {} rad/s{} (at t = {} s), within or through the band \
                         from {} to {} rad/s between the lowest bending frequencies of the two \
                         lateral directions{length}: {tail}, and with unequal frequencies the \
                         beam is unstable while the spin lies between them (the rotating \
                         asymmetric shaft), whatever `model.order`.",
                        key(0),
                        number(axial),
                        about(0),
                        number(when),
                        number(lo),
                        number(hi),
                    ));
                }
            }
            _ => {}
        }
    }
    out
}

/// The lowest non-rotating frequency of the modes that move in the plane
/// normal to `axis` (the axial and that plane's lateral field), rad/s.
fn lowest_in_plane(model: &ModelSpec, axis: Axis) -> Option<f64> {
    let mut still = model.clone();
    // Cubic Hermite elements converge on the lowest modes at h⁴: 16 a
    // segment give them to ~1e-7, and a fine mesh costs the modal
    // analysis its dense matrices.
    for segment in &mut still.segments {
        segment.elements = segment.elements.min(MODAL_ELEMENTS);
    }
    still.motion = Default::default();
    still.loads.clear();
    still.tip_load = Default::default();
    // The lowest in-plane mode lies among the lowest few (below it at most
    // the modes of the other bending plane and the twist).
    let count = crate::modal::unknowns(&still).ok()?.min(24);
    let result = crate::modal::modes_about(&still, axis, 0.0, count).ok()?;
    // The fields of the plane normal to the axis.
    let plane: [&str; 2] = if axis == Axis::Z {
        ["u", "v"]
    } else {
        ["u", "w"]
    };
    let share = |mode: &crate::modal::Mode| {
        let squares = |field: &str| {
            mode.amplitudes
                .get(field)
                .map_or(0.0, |a| a.iter().map(|x| x * x).sum::<f64>())
        };
        let all: f64 = ["u", "v", "w", "phi"].into_iter().map(squares).sum();
        plane.into_iter().map(squares).sum::<f64>() / all
    };
    result
        .modes
        .iter()
        .filter(|m| m.omega > 0.0 && share(m) > 0.5)
        .map(|m| m.omega)
        .next()
}
