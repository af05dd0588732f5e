//! The Newton part of the strain kernels (residual beyond linear and its
//! tangent, or the residual alone, from prepared coefficients at a fixed
//! length) over many elements: one element per call of the prepared
//! kernel against the lane kernels, which take L = 2, 4 or 8 elements per
//! call laid out side by side (one `Lanes<L>` per entry) for SIMD.
//!
//! Each pass evaluates `ELEMENTS` elements of different states, zeroing
//! their outputs first as the assembly does. "kernel" times the kernels on
//! inputs already in lanes; "packed" adds what the runtime does around a
//! lane kernel: gathering each element's unknowns into lanes and spreading
//! the lanes of r and k back to one-element buffers. After the criterion
//! runs, a table prints ns per element, fastest batch, measured in this run.

use flexbeam_generated::StrainModel as _;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use flexbeam_generated::{
    BeamElement, ElementInputs, Lanes, XyCubicAxialSmallStrainO4, XyPlainSmallStrainO4,
};
use flexbeam_tests::support::kane_section;

/// Elements per pass: a multiple of every lane count.
const ELEMENTS: usize = 16;

/// Element j's inputs: lengths differ so the coefficients do.
fn inputs(j: usize) -> ElementInputs {
    ElementInputs {
        l: 1.25 + 0.01 * j as f64,
        x_a: 2.5,
        section: kane_section(),
        ..Default::default()
    }
}

/// Element j's unknowns.
fn state(n: usize, j: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 0.05 * ((i as f64 * 0.7 + j as f64 * 0.3).sin()))
        .collect()
}

/// Lanes `[j0, j0 + L)` of per-element vectors.
fn pack<const L: usize>(per_element: &[Vec<f64>], j0: usize) -> Vec<Lanes<L>> {
    (0..per_element[0].len())
        .map(|i| Lanes(std::array::from_fn(|j| per_element[j0 + j][i])))
        .collect()
}

/// The elements once per element and once per group of L.
struct Batch<const L: usize> {
    e: Vec<ElementInputs>,
    c: Vec<Vec<f64>>,
    q: Vec<Vec<f64>>,
    r: Vec<Vec<f64>>,
    k: Vec<Vec<f64>>,
    c_lanes: Vec<Vec<Lanes<L>>>,
    q_lanes: Vec<Vec<Lanes<L>>>,
    r_lanes: Vec<Lanes<L>>,
    k_lanes: Vec<Lanes<L>>,
}

impl<const L: usize> Batch<L> {
    fn new<K: BeamElement>() -> Self {
        let e: Vec<ElementInputs> = (0..ELEMENTS).map(inputs).collect();
        let c: Vec<Vec<f64>> = e
            .iter()
            .map(|e| {
                let mut c = vec![0.0; K::Strain::STRAIN_COEFFICIENTS];
                K::Strain::prepare_strain(e, &mut c);
                c
            })
            .collect();
        let q: Vec<Vec<f64>> = (0..ELEMENTS).map(|j| state(K::NDOF, j)).collect();
        let groups = (0..ELEMENTS).step_by(L);
        Batch {
            c_lanes: groups.clone().map(|j| pack(&c, j)).collect(),
            q_lanes: groups.map(|j| pack(&q, j)).collect(),
            e,
            c,
            q,
            r: vec![vec![0.0; K::NDOF]; ELEMENTS],
            k: vec![vec![0.0; K::NDOF * K::NDOF]; ELEMENTS],
            r_lanes: vec![Lanes::ZERO; K::NDOF],
            k_lanes: vec![Lanes::ZERO; K::NDOF * K::NDOF],
        }
    }

    /// The prepared kernel, one element per call.
    fn single<K: BeamElement>(&mut self, tangent: bool) {
        for j in 0..ELEMENTS {
            self.r[j].fill(0.0);
            if tangent {
                self.k[j].fill(0.0);
                K::Strain::strain_nonlinear_prepared(
                    &self.e[j],
                    black_box(&self.c[j]),
                    black_box(&self.q[j]),
                    &mut self.r[j],
                    &mut self.k[j],
                );
            } else {
                K::Strain::strain_nonlinear_residual_prepared(
                    &self.e[j],
                    black_box(&self.c[j]),
                    black_box(&self.q[j]),
                    &mut self.r[j],
                );
            }
        }
        black_box(&self.r);
        black_box(&self.k);
    }

    /// The lane kernel on one group, its inputs in lanes already.
    fn group<K: BeamElement>(&mut self, g: usize, tangent: bool) {
        let e: [ElementInputs; L] = std::array::from_fn(|j| self.e[g * L + j]);
        self.r_lanes.fill(Lanes::ZERO);
        if tangent {
            self.k_lanes.fill(Lanes::ZERO);
            K::Strain::strain_nonlinear_lanes(
                &e,
                black_box(&self.c_lanes[g]),
                black_box(&self.q_lanes[g]),
                &mut self.r_lanes,
                &mut self.k_lanes,
            );
        } else {
            K::Strain::strain_nonlinear_residual_lanes(
                &e,
                black_box(&self.c_lanes[g]),
                black_box(&self.q_lanes[g]),
                &mut self.r_lanes,
            );
        }
        black_box(&self.r_lanes);
        black_box(&self.k_lanes);
    }

    /// The lane kernels on inputs in lanes.
    fn lanes<K: BeamElement>(&mut self, tangent: bool) {
        for g in 0..ELEMENTS / L {
            self.group::<K>(g, tangent);
        }
    }

    /// The lane kernels with the unknowns gathered into lanes and the
    /// outputs spread back to one buffer per element.
    fn packed<K: BeamElement>(&mut self, tangent: bool) {
        for g in 0..ELEMENTS / L {
            for (i, x) in self.q_lanes[g].iter_mut().enumerate() {
                for j in 0..L {
                    x.0[j] = black_box(self.q[g * L + j][i]);
                }
            }
            self.group::<K>(g, tangent);
            for j in 0..L {
                for (o, x) in self.r[g * L + j].iter_mut().zip(&self.r_lanes) {
                    *o = x.0[j];
                }
                if tangent {
                    for (o, x) in self.k[g * L + j].iter_mut().zip(&self.k_lanes) {
                        *o = x.0[j];
                    }
                }
            }
        }
        black_box(&self.r);
        black_box(&self.k);
    }
}

/// ns per element of `f` over `ELEMENTS` elements: the fastest of batches
/// of 50 passes over 0.3 s (a batch is shorter than a time slice, so on a
/// shared machine the fastest batch is the kernel's own speed).
fn time(mut f: impl FnMut()) -> f64 {
    const BATCH: u32 = 50;
    for _ in 0..200 {
        f();
    }
    let start = std::time::Instant::now();
    let mut best = f64::INFINITY;
    while start.elapsed().as_secs_f64() < 0.3 {
        let t = std::time::Instant::now();
        for _ in 0..BATCH {
            f();
        }
        best = best.min(t.elapsed().as_secs_f64() * 1e9 / f64::from(BATCH) / ELEMENTS as f64);
    }
    best
}

/// [kernel, packed] ns per element of the lane kernels of width L.
fn lane_row<K: BeamElement, const L: usize>(tangent: bool) -> [f64; 2] {
    let mut b = Batch::<L>::new::<K>();
    [
        time(|| b.lanes::<K>(tangent)),
        time(|| b.packed::<K>(tangent)),
    ]
}

fn criterion_of<K: BeamElement>(c: &mut Criterion, name: &str) {
    let mut group = c.benchmark_group(format!("lanes/{name}"));
    let mut one = Batch::<1>::new::<K>();
    group.bench_function("single", |b| b.iter(|| one.single::<K>(true)));
    let mut two = Batch::<2>::new::<K>();
    group.bench_function("lanes 2", |b| b.iter(|| two.packed::<K>(true)));
    let mut four = Batch::<4>::new::<K>();
    group.bench_function("lanes 4", |b| b.iter(|| four.packed::<K>(true)));
    group.finish();
}

fn table_of<K: BeamElement>(name: &str) {
    for tangent in [true, false] {
        let mut one = Batch::<1>::new::<K>();
        let single = time(|| one.single::<K>(tangent));
        let rows = [
            lane_row::<K, 1>(tangent),
            lane_row::<K, 2>(tangent),
            lane_row::<K, 4>(tangent),
            lane_row::<K, 8>(tangent),
        ];
        let what = if tangent { "tangent" } else { "residual" };
        print!("{name:<32} {what:<9} {single:>8.1}");
        for [kernel, packed] in rows {
            print!(" {kernel:>7.1} {packed:>7.1}");
        }
        println!(
            "   best/single {:.2}",
            rows.iter().map(|r| r[1]).fold(f64::INFINITY, f64::min) / single
        );
    }
}

fn lanes(c: &mut Criterion) {
    criterion_of::<XyPlainSmallStrainO4>(c, "xy-plain-small-strain-o4");
    criterion_of::<XyCubicAxialSmallStrainO4>(c, "xy-cubic-axial-small-strain-o4");
    println!(
        "\nstrain Newton part per element over {ELEMENTS} elements, this run [ns per element, fastest batch]"
    );
    println!("(lanes L: kernel = inputs already in lanes, packed = with gather and spread)");
    println!(
        "{:<32} {:<9} {:>8} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7}",
        "variant", "part", "single", "L1", "packed", "L2", "packed", "L4", "packed", "L8", "packed"
    );
    table_of::<XyPlainSmallStrainO4>("xy-plain-small-strain-o4");
    table_of::<XyCubicAxialSmallStrainO4>("xy-cubic-axial-small-strain-o4");
}

criterion_group!(benches, lanes);
criterion_main!(benches);
