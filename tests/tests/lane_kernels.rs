//! The lane kernels (several elements per call, laid out for SIMD) against
//! the one-element prepared kernels, bit for bit, on every nonlinear planar
//! variant. Apart from tests/tests/kernels_cross_check.rs, whose checks
//! compare the kernels with the quadrature oracle and finite differences,
//! so that the two (each instantiating many kernels) compile side by side.

use flexbeam::system::LANE_WIDTH;
use flexbeam_generated::StrainModel as _;
use flexbeam_generated::{BeamElement, ElementInputs, Flow, Lanes, Motion, Variant, with_variant};
use flexbeam_tests::support::{Rng, each_planar_variant, random_inputs, state_amplitude};

/// The lane kernels of `L` elements against the one-element prepared
/// kernel on each: the same operations lane by lane, so equal bit for bit
/// (any difference, even of round-off, means a lane reads another's input
/// or the operations differ). Run on fresh outputs and on outputs already
/// holding values (every kernel adds).
fn lanes_equal_single<K: BeamElement, const L: usize>(v: &Variant, rng: &mut Rng) {
    let (n, nc) = (K::NDOF, K::Strain::STRAIN_COEFFICIENTS);
    let e: [ElementInputs; L] = std::array::from_fn(|_| {
        let mut e = random_inputs(rng);
        e.motion = Motion::default();
        e.flow = Flow::default();
        e
    });
    let c: Vec<Vec<f64>> = e
        .iter()
        .map(|e| {
            let mut c = vec![f64::NAN; nc];
            K::Strain::prepare_strain(e, &mut c);
            c
        })
        .collect();
    let q: Vec<Vec<f64>> = (0..L).map(|_| rng.vec(n, state_amplitude(v))).collect();
    let start: Vec<Vec<f64>> = (0..L).map(|_| rng.vec(n * n, 1.0)).collect();
    let lanes = |per: &[Vec<f64>], count: usize| -> Vec<Lanes<L>> {
        (0..count)
            .map(|i| Lanes(std::array::from_fn(|j| per[j][i])))
            .collect()
    };
    let (cl, ql) = (lanes(&c, nc), lanes(&q, n));
    let (mut rl, mut kl, mut rrl) = (lanes(&start, n), lanes(&start, n * n), lanes(&start, n));
    K::Strain::strain_nonlinear_lanes(&e, &cl, &ql, &mut rl, &mut kl);
    K::Strain::strain_nonlinear_residual_lanes(&e, &cl, &ql, &mut rrl);
    for j in 0..L {
        let (mut r, mut k, mut rr) = (
            start[j][..n].to_vec(),
            start[j].clone(),
            start[j][..n].to_vec(),
        );
        K::Strain::strain_nonlinear_prepared(&e[j], &c[j], &q[j], &mut r, &mut k);
        K::Strain::strain_nonlinear_residual_prepared(&e[j], &c[j], &q[j], &mut rr);
        for (what, lane, single) in [
            ("residual", &rl, &r),
            ("tangent", &kl, &k),
            ("residual alone", &rrl, &rr),
        ] {
            for (i, (x, y)) in lane.iter().zip(single).enumerate() {
                assert!(
                    x.0[j].to_bits() == y.to_bits(),
                    "{}: lane {j} of {L}, {what}[{i}] = {:e}, one element {y:e}",
                    v.name,
                    x.0[j]
                );
            }
        }
    }
}

/// Every nonlinear planar variant has lane kernels, which equal the
/// one-element prepared kernels lane by lane at the lane count the system
/// runs them at ([`LANE_WIDTH`]) and at 3, a count that is neither that
/// nor a power of two (the kernels are generic in it; each count is
/// another instantiation of every variant's kernels, about 27 s of an
/// optimized build, so only these two are compiled).
#[test]
fn lane_strain_kernels_equal_the_one_element_kernels_bit_for_bit() {
    let mut without = Vec::new();
    each_planar_variant(|v, rng| {
        if v.order == 2 {
            return;
        }
        with_variant!(v.fields, v.element, v.kinematics, v.order, K => {
            if !<K as BeamElement>::Strain::STRAIN_LANES {
                without.push(v.name);
            }
            for _ in 0..3 {
                lanes_equal_single::<K, LANE_WIDTH>(v, rng);
                lanes_equal_single::<K, 3>(v, rng);
            }
        })
        .unwrap();
    });
    assert!(
        without.is_empty(),
        "variants without lane kernels: {without:?}"
    );
}
