//! The simplified Newton of the time steps (`Newton::solve_reusing`,
//! runtime/src/solve/newton.rs) on a scalar equation whose root is known:
//! held factors serve while the contraction is fast, a diverging or slow
//! contraction refactors, and the answer is full Newton's.

use flexbeam::solve::banded::BandedMatrix;
use flexbeam::solve::newton::{REFACTOR_CONTRACTION, Restart, Reuse};
use flexbeam::solve::{Counters, Newton, NewtonProblem, NewtonSettings, weighted_norm};

/// `r(x) = x³ + x − b` in one unknown, from the start `x0`.
struct Cubic {
    x: f64,
    x0: f64,
    b: f64,
    /// The slope the held factors were formed with, when tangents are
    /// built (`None`: the exact one).
    slope: Option<f64>,
}

impl NewtonProblem for Cubic {
    fn residual(&mut self, r: &mut [f64]) {
        r[0] = self.x.powi(3) + self.x - self.b;
    }
    fn assemble_tangent(&mut self, matrix: &mut BandedMatrix, _: &mut [f64]) -> bool {
        matrix.zero();
        matrix.add(0, 0, self.slope.unwrap_or(3.0 * self.x * self.x + 1.0));
        true
    }
    fn apply(&mut self, fraction: f64, d: &[f64]) {
        self.x += fraction * d[0];
    }
    fn correction_norm(&self, d: &[f64], settings: &NewtonSettings) -> f64 {
        weighted_norm(d, &[self.x], settings.tolerance, settings.tolerance)
    }
    fn is_finite(&self) -> bool {
        self.x.is_finite()
    }
}

impl Restart for Cubic {
    fn restart(&mut self) {
        self.x = self.x0;
    }
}

const SETTINGS: NewtonSettings = NewtonSettings {
    tolerance: 1e-12,
    scale: 1.0,
    max_iterations: 25,
};

/// The root of x³ + x = b by bisection (r is increasing).
fn root(b: f64) -> f64 {
    let (mut lo, mut hi) = (-10.0f64, 10.0f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid.powi(3) + mid - b > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Factors held from a slope close to the solution's are reused: the
/// iterations contract fast, converge to the root without a new
/// factorization, and measure a small θ.
#[test]
fn held_factors_serve_while_the_contraction_is_fast() {
    let mut newton = Newton::new(BandedMatrix::new(1, 0, 0), SETTINGS, 0);
    let mut counters = Counters::default();
    let mut reuse = Reuse::default();
    // A first solve factors (full Newton) and holds its last factors.
    let mut first = Cubic {
        x: 0.9,
        x0: 0.9,
        b: 2.0,
        slope: None,
    };
    newton
        .solve_reusing(&mut first, &mut counters, &mut reuse)
        .unwrap();
    assert!(reuse.valid);
    assert!((first.x - 1.0).abs() < 1e-11, "{}", first.x);
    let factorizations = counters.factorizations;
    assert!(factorizations >= 1);
    // A nearby problem with the held factors of x ≈ 1 (slope 4).
    let b = 2.1;
    let mut next = Cubic {
        x: 1.0,
        x0: 1.0,
        b,
        slope: None,
    };
    newton
        .solve_reusing(&mut next, &mut counters, &mut reuse)
        .unwrap();
    assert_eq!(
        counters.factorizations, factorizations,
        "no new factorization"
    );
    assert!(
        reuse.theta > 0.0 && reuse.theta <= REFACTOR_CONTRACTION,
        "θ = {}",
        reuse.theta
    );
    assert!(
        (next.x - root(b)).abs() <= 1e-11 * root(b),
        "{} vs {}",
        next.x,
        root(b)
    );
}

/// Held factors whose slope is far from the problem's (a large sudden
/// change) make the simplified iterations diverge: the iterate goes back
/// to its start and full Newton solves it with new factorizations, to
/// the same root as full Newton alone.
#[test]
fn a_diverging_contraction_refactors_and_converges_as_full_newton() {
    let mut newton = Newton::new(BandedMatrix::new(1, 0, 0), SETTINGS, 0);
    let mut counters = Counters::default();
    // Factors of slope 1 (x = 0), then the root of x³ + x = 30 (x = 3,
    // slope 28): the simplified iteration x ← x − r(x) diverges.
    let mut reuse = Reuse::default();
    let mut rest = Cubic {
        x: 0.0,
        x0: 0.0,
        b: 0.0,
        slope: None,
    };
    newton
        .solve_reusing(&mut rest, &mut counters, &mut reuse)
        .unwrap();
    let before = counters.factorizations;
    let mut loaded = Cubic {
        x: 0.0,
        x0: 0.0,
        b: 30.0,
        slope: None,
    };
    newton
        .solve_reusing(&mut loaded, &mut counters, &mut reuse)
        .unwrap();
    assert!(
        counters.factorizations > before + 1,
        "refactored every iteration after the failure"
    );
    assert!(reuse.valid);
    let mut full = Cubic {
        x: 0.0,
        x0: 0.0,
        b: 30.0,
        slope: None,
    };
    Newton::new(BandedMatrix::new(1, 0, 0), SETTINGS, 0)
        .solve(&mut full, false, &mut Counters::default())
        .unwrap();
    assert!((loaded.x - 3.0).abs() <= 1e-11 * 3.0, "{}", loaded.x);
    assert!(
        (loaded.x - full.x).abs() <= 1e-11 * 3.0,
        "{} vs {}",
        loaded.x,
        full.x
    );
}

/// A contraction slower than [`REFACTOR_CONTRACTION`] that still
/// converges keeps its answer, decided on θ/(1 − θ)‖Δ‖ (not stopped
/// early), and makes the next solve start with a new factorization.
#[test]
fn a_slow_contraction_converges_honestly_and_refactors_next() {
    let mut newton = Newton::new(BandedMatrix::new(1, 0, 0), SETTINGS, 0);
    let mut counters = Counters::default();
    let mut reuse = Reuse::default();
    // Factors of slope 3 where the problem's slope at its root x = 1 is
    // 4: the simplified iteration contracts at θ = |1 − 4/3| = 1/3.
    let mut held = Cubic {
        x: 0.0,
        x0: 0.0,
        b: 0.0,
        slope: Some(3.0),
    };
    newton
        .solve_reusing(&mut held, &mut counters, &mut reuse)
        .unwrap();
    assert!(reuse.valid);
    let b = 2.0;
    let mut slow = Cubic {
        x: 0.999,
        x0: 0.999,
        b,
        slope: None,
    };
    let iterations = counters.newton_iterations;
    let factorizations = counters.factorizations;
    newton
        .solve_reusing(&mut slow, &mut counters, &mut reuse)
        .unwrap();
    assert_eq!(
        counters.factorizations, factorizations,
        "converged on the held factors"
    );
    assert!(
        counters.newton_iterations - iterations > 5,
        "a slow contraction iterates"
    );
    assert!(
        (reuse.theta - 1.0 / 3.0).abs() < 0.05,
        "θ = {}",
        reuse.theta
    );
    assert!((slow.x - 1.0).abs() <= 1e-11, "{}", slow.x);
    // The next solve starts fresh.
    let mut next = Cubic {
        x: 1.0,
        x0: 1.0,
        b: 2.05,
        slope: None,
    };
    newton
        .solve_reusing(&mut next, &mut counters, &mut reuse)
        .unwrap();
    assert!(counters.factorizations > factorizations);
}
