//! The Pareto front of a work-precision study: the runs no other run beats
//! in both wall time and error. Runs nothing.

use super::cases::Integrator;

/// For each point `(wall time, error)`, whether it is on the front: no
/// other point has a wall time and an error as small, one of them smaller.
/// Points with a non-finite coordinate are never on it (and beat nothing).
pub(super) fn front(points: &[(f64, f64)]) -> Vec<bool> {
    let finite = |&(w, e): &(f64, f64)| w.is_finite() && e.is_finite();
    points
        .iter()
        .map(|p| {
            finite(p)
                && !points
                    .iter()
                    .any(|q| finite(q) && q.0 <= p.0 && q.1 <= p.1 && (q.0 < p.0 || q.1 < p.1))
        })
        .collect()
}

/// The front's points in order of wall time, for a curve.
pub(super) fn front_curve(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let on = front(points);
    let mut curve: Vec<(f64, f64)> = points
        .iter()
        .zip(on)
        .filter(|(_, on)| *on)
        .map(|(p, _)| *p)
        .collect();
    curve.sort_by(|a, b| a.0.total_cmp(&b.0));
    curve
}

/// The curves of a work-precision plot: the front of all `runs` first,
/// then each integrator's own front (the runs no other run of the same
/// integrator beats, over all its meshes and steps or tolerances), so that
/// one curve and one colour stand for each integrator. Integrators without
/// a finite point get no curve; every run stays in the study's tables.
pub(super) fn plot_curves(runs: &[(Integrator, (f64, f64))]) -> Vec<(String, Vec<(f64, f64)>)> {
    let all: Vec<(f64, f64)> = runs.iter().map(|&(_, p)| p).collect();
    let mut curves = vec![("Pareto front".to_owned(), front_curve(&all))];
    for integrator in Integrator::ALL {
        let own: Vec<(f64, f64)> = runs
            .iter()
            .filter(|(i, _)| *i == integrator)
            .map(|&(_, p)| p)
            .collect();
        let curve = front_curve(&own);
        if !curve.is_empty() {
            curves.push((integrator.label().to_owned(), curve));
        }
    }
    curves
}

/// The cheapest point on the front with an error at most `target`: its index.
pub(super) fn cheapest_within(points: &[(f64, f64)], target: f64) -> Option<usize> {
    let on = front(points);
    (0..points.len())
        .filter(|&i| on[i] && points[i].1 <= target)
        .min_by(|&a, &b| points[a].0.total_cmp(&points[b].0))
}

/// The relative errors the study chooses settings for.
pub(super) const TARGETS: [f64; 5] = [1e-3, 1e-4, 1e-5, 5e-6, 1e-6];

/// Prints, for each of `targets`, the cheapest run on the front that
/// reaches it (`describe` names a run by its index).
pub(super) fn print_cheapest(
    points: &[(f64, f64)],
    targets: &[f64],
    describe: &dyn Fn(usize) -> String,
) {
    println!("cheapest on the front for an error of at most:");
    for &target in targets {
        match cheapest_within(points, target) {
            Some(i) => println!("  {target:e}: {}, error {:.2e}", describe(i), points[i].1),
            None => println!("  {target:e}: no run of the study"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_front_keeps_what_nothing_beats() {
        let points = [
            (1.0, 1e-3),
            (2.0, 1e-4),
            (2.0, 1e-3), // beaten by the first (same error, dearer) and the second
            (3.0, 1e-6),
            (4.0, 1e-5), // beaten by the fourth
            (f64::NAN, 1e-9),
            (0.5, f64::NAN),
        ];
        assert_eq!(
            front(&points),
            [true, true, false, true, false, false, false]
        );
        assert_eq!(
            front_curve(&points),
            [(1.0, 1e-3), (2.0, 1e-4), (3.0, 1e-6)]
        );
        assert_eq!(cheapest_within(&points, 5e-4), Some(1));
        assert_eq!(cheapest_within(&points, 1e-7), None);
    }

    #[test]
    fn each_integrator_gets_its_own_front_after_the_overall_one() {
        let runs = [
            (Integrator::AlphaFixed, (1.0, 1e-3)),
            (Integrator::AlphaFixed, (2.0, 1e-3)), // beaten within gen-α
            (Integrator::RadauFixed, (0.5, 1e-2)),
            (Integrator::RadauFixed, (1.5, 1e-5)),
            (Integrator::Rk45, (f64::NAN, 1e-4)), // no finite point: no curve
        ];
        let curves = plot_curves(&runs);
        let labels: Vec<&str> = curves.iter().map(|(l, _)| l.as_str()).collect();
        assert_eq!(labels, ["Pareto front", "gen-α fixed", "radau5 fixed"]);
        assert_eq!(curves[0].1, [(0.5, 1e-2), (1.0, 1e-3), (1.5, 1e-5)]);
        assert_eq!(curves[1].1, [(1.0, 1e-3)]);
        assert_eq!(curves[2].1, [(0.5, 1e-2), (1.5, 1e-5)]);
    }

    #[test]
    fn equal_points_are_both_on_the_front() {
        assert_eq!(front(&[(1.0, 1.0), (1.0, 1.0)]), [true, true]);
    }
}
