//! The spin-up of Kane, Ryan & Banerjee (1987), J. Guidance 10(2):139-151
//! (also Simo & Vu-Quoc 1986; ANSYS VM258): L = 10 m, ρA = 1.2 kg/m,
//! EA = 2.8e7 N, EI = 1.4e4 N m², hub radius 0, spun about the joint's z axis
//! (in-plane) with Ω(t) = (Ωs/Ts)(t − (Ts/2π) sin(2πt/Ts)), Ts = 15 s.
//!
//! Published behaviour (docs/VALIDATION.md): the linear model, with
//! centrifugal softening but no geometric stiffening, diverges for Ωs above
//! the first bending frequency 3.798 rad/s; the stiffened model stays bounded
//! with a tip deflection of a few tenths of a metre that peaks during the ramp
//! and becomes small once the spin is steady, its tip's axial displacement
//! negative while it bends (foreshortening), and the steady centrifugal
//! stretch at the tip is ρAΩ²L³/(3EA).

use flexbeam::simulate::{Outcome, Record};
use flexbeam_generated::ElementKind;
use flexbeam_tests::support::{history_error, kane_spin_up, max_abs_tip_v, simulate_records};

fn run(
    order: u8,
    element: ElementKind,
    elements: usize,
    spin: f64,
    dt: f64,
) -> (Outcome, Vec<Record>) {
    let mut m = kane_spin_up(order, element, elements, spin);
    m.solver.dt = dt;
    let (result, rows) = simulate_records(&m);
    eprintln!(
        "order {order}, {element:?} × {elements}, Ωs = {spin}, dt = {dt}: {:?} in {:.3} s, {:?}",
        result.outcome, result.wall_time, result.counters
    );
    (result.outcome, rows)
}

#[test]
fn spin_up_linear_model_diverges_above_the_first_bending_frequency() {
    for spin in [4.0, 6.0] {
        let (outcome, rows) = run(2, ElementKind::CubicAxial, 8, spin, 2e-3);
        // Centrifugal softening K − Ω²M without stiffening: once Ω exceeds
        // 3.798 rad/s the lateral motion grows exponentially. A bounded
        // answer would be a few tenths of a metre; the linear one passes 10 m
        // (or stops with a non-finite state).
        let grew = max_abs_tip_v(&rows);
        eprintln!("linear, Ωs = {spin}: max |v_tip| = {grew:.3e} m, {outcome:?}");
        assert!(
            grew > 10.0 || matches!(outcome, Outcome::Failed { .. }),
            "max |v| = {grew}"
        );
        // At small spin the two models agree (the stiffening is of relative
        // size Ω²/ω₁²: below 1 % for t ≤ 3 s, where Ω ≤ 0.3 rad/s);
        // they part as Ω grows, the linear one towards divergence.
        let omega = |t: f64| {
            (spin / 15.0)
                * (t - (15.0 / std::f64::consts::TAU) * (std::f64::consts::TAU * t / 15.0).sin())
        };
        let (_, stiffened) = run(4, ElementKind::CubicAxial, 8, spin, 2e-3);
        let early: Vec<(&Record, &Record)> = rows
            .iter()
            .zip(&stiffened)
            .filter(|(r, _)| r.t <= 3.0)
            .collect();
        let peak = early
            .iter()
            .map(|(_, s)| s.tip[1].abs())
            .fold(0.0, f64::max);
        let diff = early
            .iter()
            .map(|(r, s)| (r.tip[1] - s.tip[1]).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "linear vs order 4 for t ≤ 3 s (Ω ≤ {:.2} rad/s): max difference {diff:.3e} m of {peak:.3e} m",
            omega(3.0)
        );
        assert!(diff < 0.02 * peak, "{diff} vs {peak}");
    }
}

#[test]
fn spin_up_third_order_model_loses_stability_early() {
    for spin in [4.0, 6.0] {
        let (outcome, rows) = run(3, ElementKind::CubicAxial, 8, spin, 2e-3);
        // docs/FORMULATION.md section 2: with the spurious compression
        // −½EA v'² of the third-order model, an independent implementation
        // fails after 1.3-1.9 s at every mesh and step; the run must stop
        // with the time and the reason rather than print garbage.
        match outcome {
            Outcome::Failed { time, failure } => {
                let reason = failure.to_string();
                eprintln!("order 3, Ωs = {spin}: stopped at t = {time} s: {reason}");
                assert!((1.0..2.5).contains(&time), "stopped at {time}");
                assert!(
                    reason.contains("Newton") || reason.contains("finite"),
                    "{reason}"
                );
                // Every record up to the failure was delivered, and is finite.
                let last = rows.last().unwrap();
                assert!(last.t <= time + 1e-9 && time - last.t < 0.011);
                assert!(
                    rows.iter()
                        .all(|r| r.values().iter().all(|x| x.is_finite()))
                );
            }
            Outcome::Completed | Outcome::Stopped { .. } | Outcome::Interrupted { .. } => {
                panic!("order 3 completed the spin-up to {spin} rad/s")
            }
        }
    }
}

#[test]
fn spin_up_full_order_stays_bounded_and_foreshortens() {
    for spin in [4.0, 6.0] {
        let (outcome, rows) = run(4, ElementKind::CubicAxial, 8, spin, 2e-3);
        assert_eq!(outcome, Outcome::Completed);
        let peak = rows
            .iter()
            .max_by(|a, b| a.tip[1].abs().total_cmp(&b.tip[1].abs()))
            .unwrap();
        eprintln!(
            "order 4, Ωs = {spin}: peak v_tip = {:.4} m at t = {:.2} s, u_tip there {:.3e} m",
            peak.tip[1], peak.t, peak.tip[0]
        );
        // A few tenths of a metre, peaking during the ramp, lagging the spin.
        assert!(peak.tip[1] < -0.1 && peak.tip[1] > -1.0, "{}", peak.tip[1]);
        assert!(peak.t > 2.0 && peak.t < 15.0);
        // Foreshortening: the tip moves inwards while the beam bends.
        assert!(peak.tip[0] < 0.0);
        let late: Vec<&Record> = rows.iter().filter(|r| r.t >= 20.0).collect();
        let residual = late.iter().map(|r| r.tip[1].abs()).fold(0.0, f64::max);
        assert!(
            residual < 0.05 * peak.tip[1].abs(),
            "steady-spin vibration {residual}"
        );
        // Steady centrifugal stretch ρAΩ²L³/(3EA), to the residual vibration's
        // foreshortening and the (small) axial centrifugal softening.
        let stretch = 1.2 * spin * spin * 1000.0 / (3.0 * 2.8e7);
        let mean_u = late.iter().map(|r| r.tip[0]).sum::<f64>() / late.len() as f64;
        assert!(
            (mean_u / stretch - 1.0).abs() < 0.01,
            "mean u_tip {mean_u} vs {stretch}"
        );
        // Root tension at steady spin ρAΩ²L²/2.
        let tension = 1.2 * spin * spin * 100.0 / 2.0;
        let mean_n = late.iter().map(|r| r.root_axial_force).sum::<f64>() / late.len() as f64;
        assert!(
            (mean_n / tension - 1.0).abs() < 0.01,
            "root tension {mean_n} vs {tension}"
        );
    }
}

/// Mesh convergence of the default element against a converged run of the
/// same continuum model (64 cubic-axial elements, same step), and the
/// membrane locking of the plain element (docs/FORMULATION.md section 3:
/// rate ≈ 5 for the cubic axial field, 1.7e-5 with 8 elements; the plain
/// element's error is orders of magnitude larger and falls at rate ≈ 2).
#[test]
fn spin_up_converges_with_elements_and_the_plain_element_locks() {
    let dt = 5e-4;
    let (_, reference) = run(4, ElementKind::CubicAxial, 64, 4.0, dt);
    let cubic: Vec<f64> = [4, 8, 16]
        .iter()
        .map(|&n| history_error(&run(4, ElementKind::CubicAxial, n, 4.0, dt).1, &reference))
        .collect();
    let plain: Vec<f64> = [8, 16, 32]
        .iter()
        .map(|&n| history_error(&run(4, ElementKind::Plain, n, 4.0, dt).1, &reference))
        .collect();
    let rate = |e: &[f64], k: usize| (e[k] / e[k + 1]).log2();
    eprintln!(
        "cubic-axial 4/8/16: {cubic:?}, rates {:.2} {:.2}; plain 8/16/32: {plain:?}, rates {:.2} {:.2}",
        rate(&cubic, 0),
        rate(&cubic, 1),
        rate(&plain, 0),
        rate(&plain, 1)
    );
    assert!(cubic[1] < 5e-5, "8 cubic-axial elements: {:e}", cubic[1]);
    assert!(
        (4.0..6.5).contains(&rate(&cubic, 0)),
        "cubic rate {}",
        rate(&cubic, 0)
    );
    assert!(
        plain[0] > 100.0 * cubic[1],
        "plain 8 {:e} vs cubic 8 {:e}",
        plain[0],
        cubic[1]
    );
    assert!(rate(&plain, 0) < 3.0 && rate(&plain, 1) < 3.0);
}
