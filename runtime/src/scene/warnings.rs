//! What runs but costs accuracy: profiles that are not twice continuously
//! differentiable inside the simulated time; and what runs but is likely a
//! mistake (`plausibility`: material constants outside the range of metals
//! and composites, a huge time series, a spin above the linear model's
//! buckling spin). A warning never stops a run; `flexbeam check` prints
//! them, `flexbeam run` prints them in its summary and `summary.json`
//! lists them.

use super::error::number;
use crate::model::ModelSpec;
use crate::motion::{Derivative, MotionProfile};

/// What the model's prescribed profiles do that the integrator does not
/// like, one sentence each, naming the key, the kind of discontinuity and
/// its time: a length, spin or origin profile that is not C² somewhere in
/// (0, `solver.t_end`) (a `table` whose ends are not flat: its rate jumps
/// where the table starts or ends). Such a scene runs, but a jump of a rate
/// is an impulsive load and a jump of an acceleration a jump of the load,
/// across which the integrator's accuracy drops. Then the plausibility warnings: a `segment[k].E`, `G` or
/// `rho` outside the range of metals and composites (with the unit it was
/// likely typed in: GPa, MPa, g/cm³, …), a time series of more than 2e7
/// values (rows × columns, with its estimated size), and a spin of the
/// linear model (`model.order` = 2) above the spin at which it buckles in
/// the plane of the spin (its lowest non-rotating in-plane frequency: it
/// has no geometric stiffening). Empty when every profile is smooth and
/// the scene plausible. `flexbeam check` prints them and
/// `summary.json` lists them.
pub fn warnings(model: &ModelSpec) -> Vec<String> {
    let t_end = model.solver.t_end;
    let mut out = Vec::new();
    let hint = "`smooth-step` and `spin-up` profiles are C²; a varying `table` has a rate jump \
                at its ends (made small by repeating its end values at nearby times), and with \
                `interpolation = \"pchip\"` an acceleration jump, with `\"linear\"` a rate jump, \
                at each of its rows.";
    let mut check = |key: String, profile: &MotionProfile, unit: &str, what: [&str; 2]| {
        let jumps: Vec<_> = profile
            .smoothness()
            .jumps
            .into_iter()
            .filter(|jump| jump.time > 0.0 && jump.time < t_end)
            .collect();
        // A table with a jump at every row: one warning for all of them.
        if jumps.len() > 3 {
            let rate = jumps.iter().any(|j| j.derivative == Derivative::Rate);
            let largest = jumps
                .iter()
                .filter(|j| rate == (j.derivative == Derivative::Rate))
                .max_by(|a, b| a.size.abs().total_cmp(&b.size.abs()))
                .expect("a jump");
            let (per, derivative, consequence) = if rate {
                ("/s", "rate", what[0])
            } else {
                ("/s²", "acceleration", what[1])
            };
            out.push(format!(
                "`{key}`: not C² at {} times in (0, {} s), from t = {} s to t = {} s: its {derivative} \
                 jumps by up to {} {unit}{per} (at t = {} s; {consequence}); the integrator's accuracy \
                 drops across each jump. {hint}",
                jumps.len(),
                number(t_end),
                number(jumps[0].time),
                number(jumps[jumps.len() - 1].time),
                number(largest.size),
                number(largest.time),
            ));
            return;
        }
        for jump in jumps {
            let (per, derivative, consequence) = match jump.derivative {
                Derivative::Rate => ("/s", "rate", what[0]),
                Derivative::Acceleration => ("/s²", "acceleration", what[1]),
            };
            out.push(format!(
                "`{key}`: not C² at t = {} s: its {derivative} jumps by {} {unit}{per} ({consequence}); \
                 the integrator's accuracy drops across the jump. {hint}",
                number(jump.time),
                number(jump.size),
            ));
        }
    };
    for (k, segment) in model.segments.iter().enumerate() {
        if !segment.fixed_length() {
            check(
                format!("segment[{k}].length"),
                &segment.length,
                "m",
                [
                    "the sliding speed jumps: an impulsive axial load on the sliding material",
                    "the flow loads (l̈, V̇) jump",
                ],
            );
        }
    }
    let axes = ["x", "y", "z"];
    for axis in 0..3 {
        if let Some(p) = &model.motion.omega[axis] {
            check(
                format!("motion.omega_{}", axes[axis]),
                p,
                "rad/s",
                [
                    "the angular acceleration ω̇ jumps: the Euler loads jump",
                    "the Euler loads' rate jumps",
                ],
            );
        }
        if let Some(r) = &model.motion.rotation {
            check(
                format!("motion.rotation.angles[{axis}]"),
                &r.angles[axis],
                "rad",
                [
                    "the angular velocity ω jumps: an impulsive load",
                    "the angular acceleration ω̇ jumps: the Euler loads jump",
                ],
            );
        }
        if let Some(p) = &model.motion.origin[axis] {
            check(
                format!("motion.origin_{}", axes[axis]),
                p,
                "m",
                [
                    "the joint's velocity jumps: an impulsive load",
                    "the joint's acceleration a_G jumps",
                ],
            );
        }
    }
    out.extend(super::plausibility::plausibility(model));
    out
}
