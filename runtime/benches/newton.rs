//! What a Newton iteration of a fixed-length beam evaluates per element
//! that depends on the state: the strain residual beyond linear and its
//! tangent `∂r_nl/∂q` (the mass, the linear stiffness and the reference
//! motion's matrices do not depend on q, so a step evaluates them apart).
//! Each call zeroes its element buffers first, as the assembly does.
//!
//! Timed per element, for the planar variants with prepared kernels: the
//! ordinary kernels (`strain_nonlinear`, which recompute the length-only
//! coefficients every call) against the prepared ones
//! (`strain_nonlinear_prepared`, coefficients from `prepare_strain` once per
//! length), with and without the tangent. After the criterion runs, a
//! table prints the times and ratios measured in this run.

use flexbeam_generated::StrainModel as _;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use flexbeam_generated::{
    BeamElement, CATALOGUE, ElementInputs, Variant, XyCubicAxialSmallStrainO4,
    XyPlainSmallStrainO4, with_variant_at,
};
use flexbeam_tests::support::kane_section;

fn inputs() -> ElementInputs {
    ElementInputs {
        l: 1.25,
        x_a: 2.5,
        section: kane_section(),
        ..Default::default()
    }
}

fn state(n: usize, scale: f64) -> Vec<f64> {
    (0..n).map(|i| scale * ((i as f64 * 0.7).sin())).collect()
}

/// One element's buffers and its prepared coefficients.
struct Element {
    e: ElementInputs,
    c: Vec<f64>,
    q: Vec<f64>,
    r: Vec<f64>,
    k: Vec<f64>,
}

impl Element {
    fn new<K: BeamElement>() -> Self {
        let e = inputs();
        let mut c = vec![0.0; K::Strain::STRAIN_COEFFICIENTS];
        K::Strain::prepare_strain(&e, &mut c);
        Element {
            e,
            c,
            q: state(K::NDOF, 0.05),
            r: vec![0.0; K::NDOF],
            k: vec![0.0; K::NDOF * K::NDOF],
        }
    }
    fn tangent<K: BeamElement>(&mut self) {
        self.r.fill(0.0);
        self.k.fill(0.0);
        K::Strain::strain_nonlinear(
            black_box(&self.e),
            black_box(&self.q),
            &mut self.r,
            &mut self.k,
        );
    }
    fn tangent_prepared<K: BeamElement>(&mut self) {
        self.r.fill(0.0);
        self.k.fill(0.0);
        K::Strain::strain_nonlinear_prepared(
            &self.e,
            black_box(&self.c),
            black_box(&self.q),
            &mut self.r,
            &mut self.k,
        );
    }
    fn residual<K: BeamElement>(&mut self) {
        self.r.fill(0.0);
        K::Strain::strain_nonlinear_residual(black_box(&self.e), black_box(&self.q), &mut self.r);
    }
    fn residual_prepared<K: BeamElement>(&mut self) {
        self.r.fill(0.0);
        K::Strain::strain_nonlinear_residual_prepared(
            &self.e,
            black_box(&self.c),
            black_box(&self.q),
            &mut self.r,
        );
    }
    fn prepare<K: BeamElement>(&mut self) {
        K::Strain::prepare_strain(black_box(&self.e), &mut self.c);
    }
}

fn criterion_of<K: BeamElement>(c: &mut Criterion, name: &str) {
    let mut el = Element::new::<K>();
    let mut group = c.benchmark_group(format!("newton/{name}"));
    group.bench_function("tangent", |b| b.iter(|| el.tangent::<K>()));
    group.bench_function("tangent prepared", |b| {
        b.iter(|| el.tangent_prepared::<K>())
    });
    group.bench_function("residual", |b| b.iter(|| el.residual::<K>()));
    group.bench_function("residual prepared", |b| {
        b.iter(|| el.residual_prepared::<K>())
    });
    group.bench_function("prepare", |b| b.iter(|| el.prepare::<K>()));
    group.finish();
}

/// ns per call of `f`: the fastest of batches of 200 calls over 0.3 s. A
/// batch takes tens of microseconds, shorter than a time slice, so on a
/// machine shared with other work the fastest batch is the kernel's own
/// speed (the criterion figures above are means, which such sharing
/// inflates).
fn time(mut f: impl FnMut()) -> f64 {
    const BATCH: u32 = 200;
    for _ in 0..1000 {
        f();
    }
    let start = std::time::Instant::now();
    let mut best = f64::INFINITY;
    while start.elapsed().as_secs_f64() < 0.3 {
        let t = std::time::Instant::now();
        for _ in 0..BATCH {
            f();
        }
        best = best.min(t.elapsed().as_secs_f64() * 1e9 / f64::from(BATCH));
    }
    best
}

/// [tangent, tangent prepared, residual, residual prepared, prepare] in ns.
fn row<K: BeamElement>() -> [f64; 5] {
    let mut el = Element::new::<K>();
    [
        time(|| el.tangent::<K>()),
        time(|| el.tangent_prepared::<K>()),
        time(|| el.residual::<K>()),
        time(|| el.residual_prepared::<K>()),
        time(|| el.prepare::<K>()),
    ]
}

fn newton(c: &mut Criterion) {
    criterion_of::<XyCubicAxialSmallStrainO4>(c, "xy-cubic-axial-small-strain-o4");
    criterion_of::<XyPlainSmallStrainO4>(c, "xy-plain-small-strain-o4");
    let planar: Vec<&Variant> = CATALOGUE
        .iter()
        .filter(|v| !v.fields.is_spatial() && v.order > 2)
        .collect();
    println!(
        "\nstrain residual + tangent of one element at a fixed length, this run [ns, fastest batch]:"
    );
    println!(
        "{:<34} {:>4} {:>9} {:>9} {:>6} {:>9} {:>9} {:>6} {:>8}",
        "variant", "c", "tangent", "prepared", "ratio", "residual", "prepared", "ratio", "prepare"
    );
    for v in planar {
        let (count, t) =
            with_variant_at!(v.fields, v.element, v.kinematics, v.rotation_order, v.order, K =>
            (<K as BeamElement>::Strain::STRAIN_COEFFICIENTS, row::<K>()))
            .unwrap();
        println!(
            "{:<34} {:>4} {:>9.1} {:>9.1} {:>6.2} {:>9.1} {:>9.1} {:>6.2} {:>8.1}",
            v.name,
            count,
            t[0],
            t[1],
            t[0] / t[1],
            t[2],
            t[3],
            t[2] / t[3],
            t[4]
        );
    }
}

criterion_group!(benches, newton);
criterion_main!(benches);
