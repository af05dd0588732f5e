//! What switching coupling groups off costs and saves: the strain residual
//! and tangent of one element (`strain_nonlinear`) of the whole energy's
//! kernel against the coupled kernel with every group kept, with each group
//! off and with all off, for the variants that have coupling groups at
//! model order 4. Prints nanoseconds per call and the ratios to the whole
//! kernel, measured in this run (`cargo bench -p flexbeam --bench
//! couplings`).

use flexbeam_generated::StrainModel as _;
use std::hint::black_box;

use flexbeam_generated::{
    ALL_COUPLINGS, AXIAL_BENDING, BENDING_BENDING, BENDING_TORSION, BeamElement, ElementInputs,
    Motion, XyCubicAxialSecondOrderO4, XyCubicAxialSmallStrainO4,
};
#[cfg(feature = "spatial")]
use flexbeam_generated::{
    XyzCubicAxialSecondOrderO4, XyzCubicAxialSmallStrainO4, XyzPlainSmallStrainO4,
};
use flexbeam_tests::support::kane_section;

fn time_per_call(f: impl FnMut()) -> f64 {
    flexbeam_tests::support::time_per_call(0.3, f)
}

fn row<K: BeamElement>(name: &str) {
    let n = K::NDOF;
    let mut section = kane_section();
    section.gj = section.eiz;
    section.eiy = section.eiz;
    let e = ElementInputs {
        l: 1.25,
        x_a: 2.5,
        section,
        motion: Motion::default(),
        flow: Default::default(),
    };
    let q: Vec<f64> = (0..n).map(|i| 0.05 * (i as f64 * 0.7).sin()).collect();
    let (mut r, mut k) = (vec![0.0; n], vec![0.0; n * n]);
    let whole = time_per_call(|| {
        K::Strain::strain_nonlinear(black_box(&e), black_box(&q), &mut r, &mut k);
    });
    let mut cells = vec![format!("{whole:.0}")];
    for kept in [
        ALL_COUPLINGS,
        ALL_COUPLINGS & !AXIAL_BENDING,
        ALL_COUPLINGS & !BENDING_BENDING,
        ALL_COUPLINGS & !BENDING_TORSION,
        0,
    ] {
        // A group the fields do not have cannot be switched off.
        if kept != ALL_COUPLINGS && K::FIELDS.coupling_groups() & !kept == 0 {
            cells.push("—".into());
            continue;
        }
        let t = time_per_call(|| {
            K::Strain::strain_nonlinear_coupled(black_box(&e), black_box(&q), kept, &mut r, &mut k);
        });
        cells.push(format!("{t:.0} ({:.2})", t / whole));
    }
    println!("| {name} | {} |", cells.join(" | "));
}

fn main() {
    println!(
        "| variant (order 4) | whole kernel, ns | coupled, all kept | axial-bending off | bending-bending off | bending-torsion off | all off |"
    );
    println!("|---|---|---|---|---|---|---|");
    row::<XyCubicAxialSmallStrainO4>("xy cubic-axial small-strain");
    row::<XyCubicAxialSecondOrderO4>("xy cubic-axial second-order");
    // The spatial rows when the spatial kernels are built.
    #[cfg(feature = "spatial")]
    {
        row::<XyzCubicAxialSmallStrainO4>("xyz cubic-axial small-strain");
        row::<XyzCubicAxialSecondOrderO4>("xyz cubic-axial second-order");
        row::<XyzPlainSmallStrainO4>("xyz plain small-strain");
    }
}
