//! What several test files and benchmarks share: the standard models, the
//! shipped scenes, runs that keep their records, the measures that compare
//! them, deterministic random element inputs, and scratch directories.
//!
//! Helpers only: no mechanics (that is in [`crate::oracle`]) and no checks
//! (every assertion stays in the test that states its source). A function
//! needed by more than one test, bench or runtime test file lives here once.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use flexbeam::model::{
    DampingSpec, InitialState, ModelSpec, OutputSpec, ReferenceMotionSpec, SegmentSpec, SolverSpec,
};
use flexbeam::motion::MotionProfile;
use flexbeam::scene;
use flexbeam::simulate::{Outcome, Record, RunOptions, RunResult, Simulation, simulate};
use flexbeam::system::BeamSystem;
use flexbeam_generated::{
    Dof, ElementInputs, ElementKind, Fields, Flow, GENERATED, Kinematics, Motion, Section, Variant,
};

// ---------------------------------------------------------------------------
// Models and scenes
// ---------------------------------------------------------------------------

/// The beam of Kane, Ryan & Banerjee (1987): L = 10 m, ρA = 1.2 kg/m,
/// EA = 2.8e7 N, EI = 1.4e4 N m², clamped to a hub of radius zero.
pub fn kane_section() -> Section {
    Section {
        ea: 2.8e7,
        eiy: 1.4e4,
        eiz: 1.4e4,
        gj: 1.0e4,
        rho_a: 1.2,
        rho_ip: 0.0,
        rho_iy: 0.0,
        rho_iz: 0.0,
    }
}

/// A model of one uniform segment with the generalized-α defaults
/// (ρ∞ = 0.9, fixed step) and the default small-strain measures, no
/// motion; adjust the fields as needed.
pub fn cantilever_model(
    fields: Fields,
    element: ElementKind,
    order: u8,
    elements: usize,
    length: f64,
) -> ModelSpec {
    ModelSpec {
        title: "test cantilever".into(),
        fields,
        kinematics: ModelSpec::DEFAULT_KINEMATICS,
        order,
        element,
        rotation_order: None,
        rotary_inertia: false,
        segments: vec![SegmentSpec {
            length: MotionProfile::constant(length),
            elements,
            section: kane_section(),
            material: None,
        }],
        motion: ReferenceMotionSpec::default(),
        damping: DampingSpec::default(),
        tip_mass: 0.0,
        tip_rotary_inertia: [0.0; 3],
        couplings: flexbeam_generated::ALL_COUPLINGS,
        tip_load: Default::default(),
        loads: Vec::new(),
        hub: None,
        initial: InitialState::Rest,
        // The scene defaults: generalized-α, ρ∞ = 0.9, fixed steps of 1 ms to
        // t = 1 s, a record every 0.01 s.
        solver: SolverSpec::default(),
        output: OutputSpec::default(),
        reduced_from: None,
    }
}

/// A unit beam (L = 1 m, ρA = 1 kg/m, EI = 1 N m²) so that γ = Ω and λ = ω,
/// with EA = 1e8 N: slender enough that extensibility moves the frequencies
/// by less than 1e-6 (the published tables are for inextensible
/// Euler-Bernoulli beams); cubic-axial elements.
pub fn unit_beam(fields: Fields, order: u8, elements: usize) -> ModelSpec {
    let mut m = cantilever_model(fields, ElementKind::CubicAxial, order, elements, 1.0);
    m.segments[0].section = Section {
        ea: 1e8,
        eiy: 1.0,
        eiz: 1.0,
        gj: 1.0,
        rho_a: 1.0,
        rho_ip: 0.0,
        rho_iy: 0.0,
        rho_iz: 0.0,
    };
    m
}

/// The unit cantilever of [`unit_beam`] with spatial fields: EI_y = EI_z =
/// 1 N m², GJ = 0.7 N m², EA = 1e6 N (EA L²/EI = 1e6, slender), the
/// twist's polar inertia ρI_p = 0.01 kg m, the measures `kinematics` at
/// `order`.
pub fn unit_spatial_beam(kinematics: Kinematics, order: u8, elements: usize) -> ModelSpec {
    let mut m = unit_beam(Fields::Xyz, order, elements);
    m.kinematics = kinematics;
    let s = &mut m.segments[0].section;
    s.ea = 1e6;
    s.gj = 0.7;
    s.rho_ip = 0.01;
    m
}

/// The Kane spin-up about the joint's z axis: Ω from 0 to `final_spin`
/// over Ts = 15 s (x-y fields: the in-plane, chordwise motion).
pub fn kane_spin_up(
    order: u8,
    element: ElementKind,
    elements: usize,
    final_spin: f64,
) -> ModelSpec {
    let mut m = cantilever_model(Fields::Xy, element, order, elements, 10.0);
    let spin = flexbeam::motion::Profile::SpinUp {
        final_value: final_spin,
        duration: 15.0,
    };
    m.motion.omega[2] = Some(spin.build(Path::new(".")).expect("valid profile"));
    m.solver.t_end = 30.0;
    m
}

/// The workspace's root directory (where `scenes/` lies).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the tests crate lies in the workspace")
        .to_path_buf()
}

/// Path of the shipped scene `scenes/<name>`.
pub fn scene_path(name: &str) -> PathBuf {
    workspace_root().join("scenes").join(name)
}

/// The shipped scene `scenes/<name>` with `overrides` (as `--set key=value`).
///
/// # Panics
/// If the scene does not load, with its name and the error.
pub fn load_scene(name: &str, overrides: &[(&str, &str)]) -> ModelSpec {
    scene::load(&scene_path(name), overrides).unwrap_or_else(|e| panic!("{name}: {e}"))
}

// ---------------------------------------------------------------------------
// Runs and their records
// ---------------------------------------------------------------------------

/// Runs `spec` with [`simulate`] (its variant picked at run time), keeping
/// every record.
///
/// # Panics
/// If the model cannot be set up.
pub fn simulate_records(spec: &ModelSpec) -> (RunResult, Vec<Record>) {
    let mut rows = Vec::new();
    let result = simulate(spec, RunOptions::default(), &mut |r| {
        rows.push(*r);
        ControlFlow::Continue(())
    })
    .unwrap_or_else(|e| panic!("{}: {e}", spec.title));
    (result, rows)
}

/// Runs `sim` from its state to its end time, a record every `every` s,
/// keeping every record.
pub fn run_records(sim: &mut Simulation, every: f64) -> (Outcome, Vec<Record>) {
    let mut rows = Vec::new();
    let outcome = sim.run(RunOptions::default().every(every), &mut |r| {
        rows.push(*r);
        ControlFlow::Continue(())
    });
    (outcome, rows)
}

/// Largest |v| of the tip over the records (the lateral tip displacement of
/// the x-y fields).
pub fn max_abs_tip_v(rows: &[Record]) -> f64 {
    rows.iter().map(|r| r.tip[1].abs()).fold(0.0, f64::max)
}

/// Largest |v − v_ref| of the tip between two runs recorded at the same
/// times: max_t |v(t) − v_ref(t)|.
///
/// # Panics
/// If the runs have different numbers of records or record times more
/// than 1e-9 s apart.
pub fn tip_v_difference(rows: &[Record], reference: &[Record]) -> f64 {
    assert_eq!(rows.len(), reference.len());
    rows.iter()
        .zip(reference)
        .map(|(a, b)| {
            assert!((a.t - b.t).abs() < 1e-9);
            (a.tip[1] - b.tip[1]).abs()
        })
        .fold(0.0, f64::max)
}

/// Error of the tip history against a reference, relative to the
/// reference's peak: max_t |v(t) − v_ref(t)| / max_t |v_ref(t)|.
pub fn history_error(rows: &[Record], reference: &[Record]) -> f64 {
    tip_v_difference(rows, reference) / max_abs_tip_v(reference)
}

// ---------------------------------------------------------------------------
// Numbers
// ---------------------------------------------------------------------------

/// Largest magnitude of the entries (0 for none).
pub fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Largest magnitude of the entrywise difference.
///
/// # Panics
/// If the lengths differ.
pub fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// A small deterministic generator (xorshift64*), so that failures
/// reproduce: the seed is the state, and must not be zero.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * x
    }

    /// `n` values uniform in `[−a, a)`.
    pub fn vec(&mut self, n: usize, a: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(-a, a)).collect()
    }

    /// Three values uniform in `[−a, a)`.
    pub fn vec3(&mut self, a: f64) -> [f64; 3] {
        [
            self.uniform(-a, a),
            self.uniform(-a, a),
            self.uniform(-a, a),
        ]
    }
}

/// Calls `check` on every planar variant of the catalogue (the spatial ones
/// have their own oracle: tests/tests/spatial_kernels.rs), each with a
/// generator seeded from its place in the catalogue.
pub fn each_planar_variant(mut check: impl FnMut(&Variant, &mut Rng)) {
    let planar = GENERATED.iter().filter(|v| !v.fields.is_spatial());
    for (k, v) in planar.enumerate() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15 ^ (k as u64 + 1));
        check(v, &mut rng);
    }
}

/// The amplitude of the random unknowns at which a planar variant is
/// compared with the quadrature oracle: 0.3 on elements of length 0.3-2
/// puts the slopes near 1 — strains of order one, far beyond any measure's
/// range, which exercises every monomial. The whole small-strain energy
/// (degree 6) sums thousands of such terms per tangent entry, and both
/// evaluations then lose up to 3e-11 of the result to round-off (measured:
/// the difference changed by erratic factors 0.6-94 under doubling of the
/// state, not by the fixed 2⁵ of a wrong degree-6 term, and was 1e-15 below
/// an amplitude of 0.1), so its variants are compared at 0.1: slopes up to
/// about 0.5, rotations of 30°, where every degree-6 term still weighs more
/// than 1e-3 of the result.
pub fn state_amplitude(v: &Variant) -> f64 {
    if v.order == 6 { 0.1 } else { 0.3 }
}

/// Random, well-scaled element inputs with every motion and flow input
/// nonzero.
pub fn random_inputs(rng: &mut Rng) -> ElementInputs {
    ElementInputs {
        l: rng.uniform(0.3, 2.0),
        x_a: rng.uniform(0.0, 3.0),
        section: Section {
            ea: rng.uniform(1.0, 3.0),
            eiy: rng.uniform(0.2, 1.0),
            eiz: rng.uniform(0.2, 1.0),
            gj: rng.uniform(0.2, 1.0),
            rho_a: rng.uniform(0.5, 2.0),
            rho_ip: 0.0,
            rho_iy: 0.0,
            rho_iz: 0.0,
        },
        motion: Motion {
            omega: rng.vec3(1.0),
            omega_dot: rng.vec3(1.0),
            a_g: rng.vec3(1.0),
            g: rng.vec3(1.0),
        },
        flow: Flow {
            l_dot: rng.uniform(-0.5, 0.5),
            l_ddot: rng.uniform(-0.5, 0.5),
            x_a_dot: rng.uniform(-0.5, 0.5),
            x_a_ddot: rng.uniform(-0.5, 0.5),
            v: rng.uniform(-0.5, 0.5),
            v_dot: rng.uniform(-0.5, 0.5),
        },
    }
}

// ---------------------------------------------------------------------------
// Meshes
// ---------------------------------------------------------------------------

/// One global unknown of a mesh: which nodal unknown of the variant it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlobalUnknown {
    /// The nodal unknown ([`Beam::element_dofs`](flexbeam::system::Beam::element_dofs)): its field, derivative and name.
    pub dof: Dof,
    /// Place of its node at the time asked for, m.
    pub x: f64,
}

/// Every global unknown of `system`'s mesh, by global index, with its nodal
/// unknown and its node's place at time `t`.
///
/// # Panics
/// If an unknown belongs to no element.
pub fn global_unknowns(system: &BeamSystem, t: f64) -> Vec<GlobalUnknown> {
    let (mesh, dofs) = (system.mesh(), system.element_dofs());
    let mut geometry = Vec::new();
    mesh.geometry(t, &mut geometry);
    let per_node = dofs.len();
    let mut unknowns: Vec<Option<GlobalUnknown>> = vec![None; mesh.unknowns()];
    for e in 0..mesh.element_count() {
        for (i, d) in mesh.dofs(e).iter().enumerate() {
            if let Some(g) = d {
                unknowns[*g].get_or_insert(GlobalUnknown {
                    dof: dofs[i % per_node],
                    x: geometry[e].x_a + (i / per_node) as f64 * geometry[e].l,
                });
            }
        }
    }
    unknowns
        .into_iter()
        .enumerate()
        .map(|(g, u)| u.unwrap_or_else(|| panic!("unknown {g} belongs to no element")))
        .collect()
}

// ---------------------------------------------------------------------------
// Files
// ---------------------------------------------------------------------------

/// A new, empty scratch directory `flexbeam-<name>-<process id>` under the
/// system's temporary directory (a leftover of an earlier run is removed).
/// The caller removes it when done.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("flexbeam-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("the temporary directory is writable");
    dir
}

/// Nanoseconds per call of `f`, measured over about `seconds` after a warm-up
/// (the benchmarks' tables, ratios taken in one run).
pub fn time_per_call(seconds: f64, mut f: impl FnMut()) -> f64 {
    for _ in 0..1000 {
        f();
    }
    let mut calls = 0u64;
    let start = std::time::Instant::now();
    while start.elapsed().as_secs_f64() < seconds {
        for _ in 0..1000 {
            f();
        }
        calls += 1000;
    }
    start.elapsed().as_secs_f64() * 1e9 / calls as f64
}
