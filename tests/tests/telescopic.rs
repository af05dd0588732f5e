//! Length-variable beams: the telescopic arm of `scenes/telescopic-arm*.toml`
//! (docs/telescopic.md), and the physics of axially moving beams.
//!
//! Each test states its source. The model is FORMULATION.md sections 4-5:
//! segment k spans `[X_k, X_k + l_k(t)]`, its elements divide it evenly and
//! move with the profile, its material slides with `V_k = Σ_{j≤k} l̇_j`, and
//! d'Alembert's principle over the material now inside each element, with
//! material derivatives, gives the generated inertia and flow terms.

use flexbeam::model::IntegratorKind;
use flexbeam::model::ModelSpec;
use flexbeam::motion::Profile;
use flexbeam::scene::{self, SceneError};
use flexbeam::simulate::{Outcome, Record, Simulation};
use flexbeam::solve::{State, Step};
use flexbeam::system::{BeamSystem, EnergyBalance, LinearParts};
#[cfg(feature = "spatial")]
use flexbeam_generated::XyzCubicAxialSmallStrainO2;
use flexbeam_generated::{
    BeamElement, Field, XyCubicAxialSecondOrderO2, XyCubicAxialSecondOrderO4,
    XyCubicAxialSmallStrainO6,
};
use flexbeam_tests::support::{
    cantilever_model, global_unknowns, history_error, load_scene, max_abs_tip_v, run_records,
    scene_path, simulate_records, temp_dir,
};
use std::path::Path;

fn run(spec: &ModelSpec) -> Vec<Record> {
    let (result, rows) = simulate_records(spec);
    assert_eq!(result.outcome, Outcome::Completed, "{}", spec.title);
    eprintln!(
        "{} (order {}): {} records in {:.3} s, {:?}",
        spec.title, spec.order, result.records, result.wall_time, result.counters
    );
    rows
}

/// Difference of two runs in every recorded quantity (after `t`, in the
/// order of `Record::COLUMNS`), each relative to that quantity's largest
/// magnitude in `b`.
fn column_differences(a: &[Record], b: &[Record]) -> Vec<f64> {
    assert_eq!(a.len(), b.len());
    (1..Record::COLUMNS.len())
        .map(|c| {
            let scale = b.iter().map(|r| r.values()[c].abs()).fold(0.0, f64::max);
            let worst = a
                .iter()
                .zip(b)
                .map(|(x, y)| {
                    assert_eq!(x.t, y.t);
                    (x.values()[c] - y.values()[c]).abs()
                })
                .fold(0.0, f64::max);
            if scale == 0.0 { worst } else { worst / scale }
        })
        .collect()
}

/// The largest of [`column_differences`].
fn record_difference(a: &[Record], b: &[Record]) -> f64 {
    column_differences(a, b).into_iter().fold(0.0, f64::max)
}

/// Numbers in exponent notation, for the measurements printed.
fn sci(values: &[f64]) -> String {
    let parts: Vec<String> = values.iter().map(|v| format!("{v:.3e}")).collect();
    format!("[{}]", parts.join(", "))
}

// ---------------------------------------------------------------------------
// 1. Guards
// ---------------------------------------------------------------------------

/// A tube retracted to nothing is refused with its key and the time; one
/// whose elements become more than 20× shorter than its neighbour's is
/// refused with the segments and the time (runtime/src/scene/validate.rs, ELEMENT_RATIO_LIMIT);
/// a profile that is not C² is a warning naming the key, the jump and its
/// time. All three before anything runs.
#[test]
fn guards_name_the_segment_and_the_time() {
    let retract = "telescopic-arm-retract.toml";
    // Tube 3 slides in from 3.8 m towards −0.2 m over [2, 10] s: its
    // exposed length passes 0 at the step's s with S(s) = 3.8/4.0.
    let e = scene::load(&scene_path(retract), &[("segment.2.length.to", "-0.2")]).unwrap_err();
    let text = e.to_string();
    eprintln!("{text}");
    let SceneError::LengthNotPositive { time, .. } = e else {
        panic!("{text}")
    };
    assert!(
        text.contains("`segment[2].length` (a `smooth-step` profile) reaches 0 m at t = "),
        "{text}"
    );
    let step = Profile::SmoothStep {
        from: 3.8,
        to: -0.2,
        start: 2.0,
        duration: 8.0,
    }
    .build(Path::new("."))
    .unwrap();
    assert!(step.sample(time).value.abs() < 1e-9 && time > 2.0 && time < 10.0);

    // Tube 3 retracted to 0.04 m: its elements (0.01 m) become 20× shorter
    // than tube 2's (4.0 m / 4 = 1 m, then 0.25 m once tube 2 is in too)
    // while tube 2 is still out.
    let e = scene::load(&scene_path(retract), &[("segment.2.length.to", "0.04")]).unwrap_err();
    let text = e.to_string();
    eprintln!("{text}");
    let SceneError::ElementRatio {
        short, long, time, ..
    } = e
    else {
        panic!("{text}")
    };
    assert_eq!((short, long), (2, 1));
    assert!(time > 2.0 && time < 10.0, "{time}");
    assert!(
        text.contains("the elements of `segment[2]` (")
            && text.contains("become 20× shorter than those of `segment[1]`"),
        "{text}"
    );
    // With two elements in that tube the ratio stays below 20.
    assert!(
        scene::load(
            &scene_path(retract),
            &[("segment.2.length.to", "0.04"), ("segment.2.elements", "1")]
        )
        .is_ok()
    );

    // The shipped scenes are smooth; a table with sloped ends is not.
    for name in [
        "telescopic-arm.toml",
        "telescopic-arm-deploy.toml",
        "telescopic-arm-retract.toml",
    ] {
        assert!(scene::warnings(&load_scene(name, &[])).is_empty(), "{name}");
    }
    let dir = temp_dir("telescopic");
    std::fs::write(dir.join("tube3.csv"), "t,length\n2,1.0\n6,2.4\n10,3.8\n").unwrap();
    let text = std::fs::read_to_string(scene_path("telescopic-arm-deploy.toml"))
        .unwrap()
        .replace(
            "kind = \"smooth-step\"\nfrom = 1.0\nto = 3.8\nstart = 6.0\nduration = 8.0",
            "kind = \"table\"\nfile = \"tube3.csv\"",
        );
    std::fs::write(dir.join("deploy.toml"), text).unwrap();
    let warnings = scene::warnings(&scene::load(&dir.join("deploy.toml"), &[]).unwrap());
    eprintln!("{warnings:#?}");
    assert_eq!(warnings.len(), 2);
    assert!(
        warnings[0].starts_with("`segment[2].length`: not C² at t = 2 s: its rate jumps by 0.35")
    );
    assert!(
        warnings[1].starts_with("`segment[2].length`: not C² at t = 10 s: its rate jumps by -0.35")
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---------------------------------------------------------------------------
// 2. The shipped scenes
// ---------------------------------------------------------------------------

/// The three scenes run at orders 2 and 4. Once the spin Ω = 2 rad/s is
/// steady (t ≥ 20 s) the root tension is the centrifugal load of the arm
/// at its final length, Ω² Σ_k ρA_k (X_{k+1}² − X_k²)/2 (1019 N deployed,
/// 302 N retracted). While the tubes slide out of the spinning arm, the
/// Coriolis force −2ω × V e_x adds to the lag of the spin-up (Euler force
/// −ω̇ × x e_x): the tip bends back (v < 0). (Sliding in, the Coriolis
/// force opposes the lag.)
#[test]
fn shipped_scenes_run_at_orders_two_and_four() {
    let tubes = [(4.0, 1.8519e-3), (4.0, 1.4815e-3), (3.8, 1.1696e-3)];
    let tension = |lengths: [f64; 3]| {
        let mut x = 0.0;
        let mut sum = 0.0;
        for (l, (_, area)) in lengths.iter().zip(tubes) {
            sum += 2700.0 * area * ((x + l) * (x + l) - x * x) / 2.0;
            x += l;
        }
        4.0 * sum
    };
    for (name, lengths, coriolis) in [
        ("telescopic-arm.toml", [4.0, 4.0, 3.8], 0.0),
        ("telescopic-arm-deploy.toml", [4.0, 4.0, 3.8], -1.0),
        ("telescopic-arm-retract.toml", [4.0, 1.0, 1.0], 0.0),
    ] {
        for order in ["2", "4"] {
            let rows = run(&load_scene(name, &[("model.order", order)]));
            let last = rows.last().unwrap();
            assert!((last.length - lengths.iter().sum::<f64>()).abs() < 1e-12);
            let late: Vec<&Record> = rows.iter().filter(|r| r.t >= 20.0).collect();
            let mean = late.iter().map(|r| r.root_axial_force).sum::<f64>() / late.len() as f64;
            let expected = tension(lengths);
            eprintln!("{name}, order {order}: steady root tension {mean:.2} N ({expected:.2} N)");
            assert!((mean / expected - 1.0).abs() < 0.01, "{mean} vs {expected}");
            if coriolis != 0.0 {
                // The largest deflection while the tubes slide.
                let sliding = rows.iter().filter(|r| r.t > 3.0 && r.t < 13.0);
                let peak = sliding
                    .max_by(|a, b| a.tip[1].abs().total_cmp(&b.tip[1].abs()))
                    .unwrap();
                assert!(peak.tip[1] * coriolis > 0.01, "{name}: {}", peak.tip[1]);
            }
        }
    }
}

// ---------------------------------------------------------------------------
// 3a. Constant profiles
// ---------------------------------------------------------------------------

/// With constant profiles the results equal the fixed-length runtime: a
/// `constant` profile is the same model as a plain number (bit for bit),
/// and a varying profile that does not vary (a smooth step from 4 m to 4 m)
/// runs the length-variable path — mass and stiffness reassembled every
/// step, flow kernels evaluated with zero rates — to round-off.
#[test]
fn constant_length_profiles_equal_the_fixed_length_runtime() {
    for order in ["2", "4"] {
        let base = [("model.order", order), ("solver.t_end", "20")];
        let plain = load_scene("telescopic-arm.toml", &base);
        let fixed = run(&plain);
        let mut constant = base.to_vec();
        constant.extend([
            ("segment.0.length", "{ kind = \"constant\", value = 4.0 }"),
            ("segment.1.length", "{ kind = \"constant\", value = 4.0 }"),
            ("segment.2.length", "{ kind = \"constant\", value = 3.8 }"),
        ]);
        let as_constant = load_scene("telescopic-arm.toml", &constant);
        assert!(as_constant.segments.iter().all(|s| s.fixed_length()));
        assert_eq!(run(&as_constant), fixed, "order {order}: constant profiles");

        let mut still = base.to_vec();
        still.extend([
            (
                "segment.1.length",
                "{ kind = \"smooth-step\", from = 4.0, to = 4.0, start = 0.0, duration = 5.0 }",
            ),
            (
                "segment.2.length",
                "{ kind = \"smooth-step\", from = 3.8, to = 3.8, start = 0.0, duration = 5.0 }",
            ),
        ]);
        let varying = load_scene("telescopic-arm.toml", &still);
        assert!(!varying.segments[1].fixed_length());
        assert_eq!(
            flexbeam::report::plan(&varying)["flow_terms"],
            "evaluated (length varies)"
        );
        let difference = record_difference(&run(&varying), &fixed);
        eprintln!(
            "order {order}: length-variable path with zero rates differs by {difference:.3e}"
        );
        assert!(difference < 1e-10, "order {order}: {difference:e}");
    }
}

// ---------------------------------------------------------------------------
// 3b. A mesh that moves with its material
// ---------------------------------------------------------------------------

/// Without joint rotation, a beam whose every node moves with its material
/// is the same beam seen from a frame that moves with it.
///
/// In this model nothing flows through an element's ends when ẋ_a = V and
/// l̇ = 0 for every element: then ∂ξ/∂t|_x = −V/l and the material
/// derivative of N(ξ, l) q is exactly N q̇, so the generated flow terms
/// reduce to the acceleration V̇ of the sliding. A telescopic segment never
/// does this (its root is where material enters), but the whole arm does
/// when its root slides on a carriage along the joint's x axis,
/// X_1(t) = s(t), at constant tube lengths (`BeamSystem::slide_root`): the
/// mesh speeds, V_k and the flow kernels carry the motion. "The same beam
/// described without sliding" is the arm clamped at x = 0 of a joint frame
/// whose origin moves with s(t) (`motion.origin_x`): no flow terms, the
/// motion enters as a_G = s̈ e_x in the reference-motion kernels. With no
/// rotation the two frames differ by a translation along x (a Galilean
/// change of frame with a prescribed acceleration), so every relative
/// quantity — tip displacement, root forces, energies — and the inertial
/// tip position must agree to round-off, for any s(t). Gravity across the
/// arm makes the response nontrivial; s(t) = sin(0.4πt) m.
#[test]
fn a_beam_sliding_with_its_mesh_equals_the_beam_in_a_translating_frame() {
    fn compare<K: BeamElement>(order: &str) -> f64 {
        let base = [
            ("model.kinematics", K::KINEMATICS.name()),
            ("model.order", order),
            ("motion.omega_z", "0"),
            ("motion.gravity", "[0.0, -9.81, 0.0]"),
            ("solver.t_end", "10"),
            // Newton to round-off, so that what remains is round-off.
            ("solver.newton_tolerance", "1e-13"),
        ];
        let carriage = "{ kind = \"sine\", amplitude = 1.0, frequency = 0.2 }";
        let mut translating = base.to_vec();
        translating.push(("motion.origin_x", carriage));
        let frame = run(&load_scene("telescopic-arm.toml", &translating));

        let spec = load_scene("telescopic-arm.toml", &base);
        let place = Profile::Sine {
            amplitude: 1.0,
            frequency: 0.2,
            phase: 0.0,
            offset: 0.0,
        }
        .build(Path::new("."))
        .unwrap();
        let mut sim = Simulation::of::<K>(&spec).unwrap();
        sim.system().slide_root(Some(place.clone()));
        sim.initialize(spec.initial).unwrap();
        let (outcome, mut sliding) = run_records(&mut sim, spec.output.every);
        for r in &mut sliding {
            // The sliding arm's exposed length is counted from the joint.
            r.length -= place.sample(r.t).value;
        }
        assert_eq!(outcome, Outcome::Completed);
        eprintln!("order {order}: sliding root {:?}", sim.counters());
        assert!(max_abs_tip_v(&frame) > 0.5, "{}", max_abs_tip_v(&frame));
        let differences = column_differences(&sliding, &frame);
        let columns = &Record::COLUMNS[1..];
        eprintln!("order {order}: sliding mesh vs translating frame:");
        for (name, d) in columns.iter().zip(&differences) {
            eprintln!("  {name}: {d:.3e}");
        }
        // The state (the tip's displacement and place, the kinetic energy) to
        // round-off. The root forces and the strain energy are stiffness
        // times displacement: Newton stops the two runs at different
        // corrections below its tolerance (1e-13 of the length), and an
        // axial displacement difference δu shows as EA/h·δu in the root
        // tension, measured 1.2e-8 of it (1e-6 N), where the linear model
        // (one exact solve per step) agrees to round-off.
        // The kinetic energy is not compared: it is relative to the joint
        // frame, so the sliding arm's includes its motion along the axis
        // (½m ṡ² + ṡ·∫ρA u̇ dx) and the translating frame's does not; the
        // energy balance below checks the sliding kinetic energy. Nor are
        // the joint torques: they are moments about the joint origin, which
        // the sliding root leaves (the two differ by s e_x × the root's
        // shear force).
        let compared = |name: &&&str| {
            !matches!(
                **name,
                "kinetic_energy" | "joint_torque_x" | "joint_torque_y" | "joint_torque_z"
            )
        };
        let limit = |name: &str| match name {
            "root_axial_force" | "root_bending_moment" | "strain_energy" => 1e-7,
            _ => 1e-10,
        };
        for (name, d) in columns
            .iter()
            .zip(&differences)
            .filter(|(n, _)| compared(n))
        {
            assert!(*d < limit(name), "order {order}: {name} differs by {d:e}");
        }
        // The largest difference of the state columns (the kinetic energy's
        // cross term aside).
        columns
            .iter()
            .zip(&differences)
            .filter(|(n, _)| compared(n))
            .map(|(_, d)| *d)
            .fold(0.0, f64::max)
    }
    assert!(compare::<XyCubicAxialSecondOrderO2>("2") < 1e-10);
    compare::<XyCubicAxialSecondOrderO4>("4");
}

// ---------------------------------------------------------------------------
// 3c. Mesh refinement while the length varies
// ---------------------------------------------------------------------------

/// Tip-history errors of `scene` at model order `order` with 2, 4, 8 and
/// 16 elements in every tube, against 32 per tube at the same step.
fn refinement(scene: &str, order: &str) -> Vec<f64> {
    let spec = |n: usize| {
        let n = n.to_string();
        load_scene(
            scene,
            &[
                ("model.order", order),
                ("segment.0.elements", &n),
                ("segment.1.elements", &n),
                ("segment.2.elements", &n),
                ("solver.dt", "1e-3"),
                ("solver.t_end", "16"),
            ],
        )
    };
    let reference = run(&spec(32));
    let errors: Vec<f64> = [2, 4, 8, 16]
        .iter()
        .map(|&n| history_error(&run(&spec(n)), &reference))
        .collect();
    let rates: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    eprintln!(
        "{scene}, order {order}, 2/4/8/16 elements per tube: errors {}, rates {rates:.2?}",
        sci(&errors)
    );
    errors
}

/// The deploying arm (tubes 2 and 3 sliding out while the joint spins up):
/// the tip history converges as elements are added to every tube, against
/// 32 elements per tube at the same step (the step's error is common to all
/// meshes: at dt = 2.5e-4 the errors agree to 3 digits).
///
/// Order 2 converges at the cubic Hermite rate, 4, as on a fixed length.
/// Order 4 converges only to a floor near 1e-6 of the peak deflection, and
/// the fixed-length arm (`telescopic-arm.toml`) has the same floor, so it
/// is not the length variation's: it is the segment interfaces. The
/// cubic-axial element keeps its axial slope u_x on each side of an
/// interface (mesh.rs, FORMULATION.md section 3), and the order-4 curvature
/// `v'' − u'v'' − u''v'` then leaves, as the natural condition of each
/// side's u_x, `EI κ v' = 0` instead of a continuous section rotation — a
/// consistency error that refinement does not remove (a single 11.8 m tube,
/// no interface, converges at rate 4-5 to 6e-10; sharing u_x at the
/// interfaces restores rate 4 for this arm, measured, at the price of a
/// continuous axial strain where EA jumps). docs/telescopic.md reports it.
#[test]
fn tip_response_converges_with_elements_while_the_arm_deploys() {
    let linear = refinement("telescopic-arm-deploy.toml", "2");
    let rates: Vec<f64> = linear.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    assert!(rates.iter().all(|r| (3.5..4.6).contains(r)), "{rates:?}");
    assert!(linear[3] < 1e-8, "{:e}", linear[3]);

    let deploying = refinement("telescopic-arm-deploy.toml", "4");
    let fixed = refinement("telescopic-arm.toml", "4");
    assert!(
        deploying[0] > 3.0 * deploying[1] && deploying[1] < 2e-6,
        "{deploying:?}"
    );
    assert!(deploying.windows(2).all(|e| e[1] < e[0]), "{deploying:?}");
    // The floor is the fixed-length arm's, not the deployment's.
    for (d, f) in deploying[1..].iter().zip(&fixed[1..]) {
        assert!(*d < 1.5 * f, "deploying {d:e} vs fixed {f:e}");
    }
}

// ---------------------------------------------------------------------------
// 3d. Energy balance
// ---------------------------------------------------------------------------

/// A run driven step by step with the runtime's stepper (fixed steps of h,
/// no stop time, Newton to 1e-12), keeping the states (the energy kernels
/// need q̈).
struct Stepper {
    inner: flexbeam::solve::Stepper,
}

impl Stepper {
    fn new<K: BeamElement>(spec: &ModelSpec, h: f64, q: &[f64], q_dot: &[f64]) -> Self {
        let mut spec = spec.clone();
        spec.solver.integrator = IntegratorKind::GeneralizedAlpha;
        spec.solver.adaptive = false;
        spec.solver.dt = h;
        spec.solver.dt_max = h;
        spec.solver.newton_tolerance = 1e-12;
        spec.solver.max_iterations = 50;
        let mut inner = flexbeam::solve::Stepper::of::<K>(&spec).unwrap();
        inner.set_state(q, q_dot).unwrap();
        inner.set_stop_time(f64::INFINITY);
        Stepper { inner }
    }

    fn step(&mut self) {
        match self.inner.step() {
            Ok(Step::Accepted { .. }) => {}
            other => panic!("step from t = {}: {other:?}", self.inner.state().t),
        }
    }

    fn system(&mut self) -> &mut BeamSystem {
        self.inner.system()
    }

    fn state(&self) -> &State {
        self.inner.state()
    }

    fn parts(&mut self) -> &LinearParts {
        self.inner.system_and_parts().1
    }

    fn balance(&mut self) -> EnergyBalance {
        let (system, _, s) = self.inner.system_and_parts();
        system.energy_balance(s.t, &s.q, &s.q_dot, &s.q_ddot)
    }

    /// The global unknowns of the lateral field and its slope, with the
    /// place of their node at time t.
    fn lateral_dofs(&mut self, t: f64) -> Vec<(usize, &'static str, f64)> {
        global_unknowns(self.system(), t)
            .into_iter()
            .enumerate()
            .filter(|(_, u)| u.dof.field == Field::V)
            .map(|(g, u)| (g, u.dof.name, u.x))
            .collect()
    }
}

/// The lateral field `s(x) = a · (3x²L − x³)/(2L³)` (unit tip value at a, a
/// cubic, exact in the Hermite elements) and its slope on the mesh at t = 0.
fn cubic_shape(stepper: &mut Stepper, a: f64) -> Vec<f64> {
    let length = stepper.system().total_length();
    let mut q = vec![0.0; stepper.system().unknowns()];
    for (g, name, x) in stepper.lateral_dofs(0.0) {
        let l3 = 2.0 * length.powi(3);
        q[g] = a * match name {
            "v" => (3.0 * x * x * length - x * x * x) / l3,
            _ => (6.0 * x * length - 3.0 * x * x) / l3,
        };
    }
    q
}

/// What an energy-balance run measured.
#[derive(Debug)]
struct BalanceRun {
    /// Largest |ΔE − ∫P dt| over the run, J.
    residual: f64,
    /// Largest |ΔE|, J.
    change: f64,
    /// ∫ drive power, ∫ kinetic inflow, ∫ strain inflow at the end, J.
    works: [f64; 3],
}

/// Runs `spec` from the undeformed state with the lateral velocity
/// `cubic_shape(speed)` at step h to t_end, and compares the change of
/// T + U with the time integral of the power (composite Simpson rule over
/// pairs of steps, so that the quadrature's error, O(h⁴), stays below the
/// integrator's).
fn energy_balance_run<K: BeamElement>(spec: &ModelSpec, speed: f64, h: f64) -> BalanceRun {
    let n = BeamSystem::of::<K>(spec).unwrap().unknowns();
    let mut probe = Stepper::new::<K>(spec, h, &vec![0.0; n], &vec![0.0; n]);
    let q_dot = cubic_shape(&mut probe, speed);
    let mut s = Stepper::new::<K>(spec, h, &vec![0.0; n], &q_dot);
    let steps = 2 * (spec.solver.t_end / (2.0 * h)).round() as usize;
    let first = s.balance();
    let parts = |b: &EnergyBalance| [b.drive_power(), b.kinetic_inflow, b.strain_inflow];
    let (mut works, mut middle) = ([0.0; 3], [0.0; 3]);
    let mut start = parts(&first);
    let (mut residual, mut change) = (0.0f64, 0.0f64);
    for k in 1..=steps {
        s.step();
        let b = s.balance();
        if k % 2 == 1 {
            middle = parts(&b);
            continue;
        }
        let end = parts(&b);
        for i in 0..3 {
            works[i] += h / 3.0 * (start[i] + 4.0 * middle[i] + end[i]);
        }
        start = end;
        let delta = b.energy() - first.energy();
        residual = residual.max((delta - works.iter().sum::<f64>()).abs());
        change = change.max(delta.abs());
    }
    eprintln!(
        "order {}, h = {h:e}: residual {residual:.3e} J; largest change of T + U {change:.3e} J; \
         ∫ drive {:.4e} J, ∫ kinetic inflow {:.4e} J, ∫ strain inflow {:.4e} J ({:?})",
        K::ORDER,
        works[0],
        works[1],
        works[2],
        s.inner.counters()
    );
    BalanceRun {
        residual,
        change,
        works,
    }
}

/// The discrete energy balance of docs/telescopic.md, from the generated
/// virtual-work equations: d(T + U)/dt = P_drive + Φ_T + Φ_U with T the
/// kinetic energy ½∫ρA|ṗ|² of the material in the arm (sliding speeds
/// included), U the strain energy, P_drive the power of the reaction forces
/// that impose the sliding, Φ the kinetic and strain energy the material
/// carries in through element ends. Exact for every element given the
/// equations of motion (the generator's identities, codegen element.rs
/// tests); along a run only the integrator's error remains, and it must
/// fall with the step at generalized-α's second order. The deploying arm
/// without spin, from a lateral velocity, ρ∞ = 1: the second-order measures
/// at orders 2 and 4, the small-strain ones at order 6.
#[test]
fn energy_balance_of_a_deploying_arm_closes_to_the_integrator_accuracy() {
    fn study<K: BeamElement>(order: &str) {
        let spec = load_scene(
            "telescopic-arm-deploy.toml",
            &[
                ("model.kinematics", K::KINEMATICS.name()),
                ("model.order", order),
                ("motion.omega_z", "0"),
                ("solver.rho_inf", "1"),
                ("solver.t_end", "16"),
            ],
        );
        let runs: Vec<BalanceRun> = [4e-3, 2e-3, 1e-3, 5e-4]
            .iter()
            .map(|&h| energy_balance_run::<K>(&spec, 0.5, h))
            .collect();
        let relative: Vec<f64> = runs.iter().map(|r| r.residual / r.change).collect();
        let rates: Vec<f64> = relative.windows(2).map(|r| (r[0] / r[1]).log2()).collect();
        eprintln!(
            "order {order}: residual / largest change {}, rates {rates:.2?}",
            sci(&relative)
        );
        // Second order in the step, from 2.5e-5 of the energy change at 1 ms.
        assert!(rates.iter().all(|r| (1.8..2.4).contains(r)), "{rates:?}");
        assert!(relative[2] < 5e-5, "{relative:?}");
        // Every term counts: the inflows alone are 3.9 J, 5e4 times the
        // residual at 1 ms, and the drive's work is of the same size.
        let last = &runs[2];
        let inflow = last.works[1] + last.works[2];
        assert!(inflow.abs() > 1e4 * last.residual && last.works[0].abs() > 1e4 * last.residual);
    }
    study::<XyCubicAxialSecondOrderO2>("2");
    study::<XyCubicAxialSecondOrderO4>("4");
    // The default measures' whole energy: the same balance.
    study::<XyCubicAxialSmallStrainO6>("6");
    // A 2 kg payload at the tip (it moves with the tube's material: its
    // kinetic energy and its share of the drive power, no inflow).
    let payload = load_scene(
        "telescopic-arm-deploy.toml",
        &[
            ("model.order", "2"),
            ("motion.omega_z", "0"),
            ("solver.rho_inf", "1"),
            ("solver.t_end", "16"),
            ("tip.mass", "2.0"),
        ],
    );
    let runs: Vec<BalanceRun> = [2e-3, 1e-3]
        .iter()
        .map(|&h| energy_balance_run::<XyCubicAxialSecondOrderO2>(&payload, 0.5, h))
        .collect();
    let relative: Vec<f64> = runs.iter().map(|r| r.residual / r.change).collect();
    let rate = (relative[0] / relative[1]).log2();
    eprintln!("with a payload: {}, rate {rate:.2}", sci(&relative));
    assert!(
        (1.8..2.4).contains(&rate) && relative[1] < 5e-5,
        "{relative:?}"
    );
}

/// What a spatial energy-balance run measured.
#[cfg(feature = "spatial")]
#[derive(Debug)]
struct SpatialBalanceRun {
    /// Largest |ΔE − ∫P dt| over the run, J.
    residual: f64,
    /// The same with the rotary inertia's flow parts left out of P (the
    /// translational drive and inflow only), J.
    translational: f64,
    /// Largest |ΔE|, J.
    change: f64,
    /// ∫ the rotary inertia's drive and inflow parts at the end, J.
    rotary: f64,
}

/// The spatial arm `spec` from the undeformed state with the lateral
/// velocities `cubic_shape` of tip values `speed[0]` (v) and `speed[1]`
/// (w) and the twist rate `speed[2] x/L`, at step h to t_end: the change of
/// T + U against ∫P dt (Simpson over pairs of steps, as
/// [`energy_balance_run`]), P from the run's own kernels and, on the same
/// states, from a beam whose sections have no rotary inertia (its flow
/// kernels are the translational parts alone).
#[cfg(feature = "spatial")]
fn spatial_balance_run<K: BeamElement>(
    spec: &ModelSpec,
    speed: [f64; 3],
    h: f64,
) -> SpatialBalanceRun {
    let mut without = spec.clone();
    for segment in &mut without.segments {
        (
            segment.section.rho_ip,
            segment.section.rho_iy,
            segment.section.rho_iz,
        ) = (0.0, 0.0, 0.0);
    }
    let mut translational = BeamSystem::of::<K>(&without).unwrap();
    let n = translational.unknowns();
    let length = translational.total_length();
    let mut q_dot = vec![0.0; n];
    for (g, u) in global_unknowns(&translational, 0.0).into_iter().enumerate() {
        let x = u.x;
        let l3 = 2.0 * length.powi(3);
        let (value, slope) = (
            (3.0 * x * x * length - x * x * x) / l3,
            (6.0 * x * length - 3.0 * x * x) / l3,
        );
        q_dot[g] = match (u.dof.field, u.dof.derivative) {
            (Field::V, 0) => speed[0] * value,
            (Field::V, _) => speed[0] * slope,
            (Field::W, 0) => speed[1] * value,
            (Field::W, _) => speed[1] * slope,
            (Field::Phi, 0) => speed[2] * x / length,
            (Field::Phi, _) => speed[2] / length,
            _ => 0.0,
        };
    }
    let mut s = Stepper::new::<K>(spec, h, &vec![0.0; n], &q_dot);
    let steps = 2 * (spec.solver.t_end / (2.0 * h)).round() as usize;
    let mut balances = |s: &mut Stepper| {
        let b = s.balance();
        let st = s.state();
        let t = translational.energy_balance(st.t, &st.q, &st.q_dot, &st.q_ddot);
        let power = |b: &EnergyBalance| b.drive_power() + b.kinetic_inflow + b.strain_inflow;
        (b.energy(), [power(&b), power(&t)])
    };
    let (first, mut start) = balances(&mut s);
    let (mut works, mut middle) = ([0.0; 2], [0.0; 2]);
    let (mut residual, mut without, mut change) = (0.0f64, 0.0f64, 0.0f64);
    for k in 1..=steps {
        s.step();
        let (energy, power) = balances(&mut s);
        if k % 2 == 1 {
            middle = power;
            continue;
        }
        for i in 0..2 {
            works[i] += h / 3.0 * (start[i] + 4.0 * middle[i] + power[i]);
        }
        start = power;
        let delta = energy - first;
        residual = residual.max((delta - works[0]).abs());
        without = without.max((delta - works[1]).abs());
        change = change.max(delta.abs());
    }
    eprintln!(
        "spatial, order {}, h = {h:e}: residual {residual:.3e} J, without the rotary flow \
         {without:.3e} J; largest change of T + U {change:.3e} J; ∫P {:.4e} J, of it rotary {:.3e} J",
        K::ORDER,
        works[0],
        works[0] - works[1],
    );
    SpatialBalanceRun {
        residual,
        translational: without,
        change,
        rotary: works[0] - works[1],
    }
}

/// The balance of a spatial deploying arm with the sections' rotary inertia
/// (`model.rotary_inertia = true`, and the twist's polar part): the arm of
/// `telescopic-arm-maneuver.toml` with the joint at rest and no gravity,
/// from lateral velocities in both planes and a twist rate, ρ∞ = 1. T holds
/// the sections' rotational energy ½∫Ω_rᵀJ_sΩ_r, and P its drive and inflow
/// parts (codegen `rotary_flow_density`): the balance closes at the
/// integrator's second order; without those parts (the energy flow before
/// they were generated) it stalls at their work.
#[cfg(feature = "spatial")]
#[test]
fn energy_balance_of_a_deploying_spatial_arm_includes_the_rotary_inertia() {
    let mut spec = load_scene(
        "telescopic-arm-maneuver.toml",
        &[
            ("model.rotary_inertia", "true"),
            ("initial.state", "rest"),
            ("solver.rho_inf", "1"),
            ("solver.t_end", "16"),
        ],
    );
    spec.motion = Default::default();
    let runs: Vec<SpatialBalanceRun> = [2e-3, 1e-3, 5e-4, 2.5e-4]
        .iter()
        .map(|&h| spatial_balance_run::<XyzCubicAxialSmallStrainO2>(&spec, [0.5, 0.3, 0.05], h))
        .collect();
    let relative: Vec<f64> = runs.iter().map(|r| r.residual / r.change).collect();
    let without: Vec<f64> = runs.iter().map(|r| r.translational / r.change).collect();
    let rates: Vec<f64> = relative.windows(2).map(|r| (r[0] / r[1]).log2()).collect();
    eprintln!(
        "spatial: residual / largest change {}, rates {rates:.2?}; without the rotary flow {}",
        sci(&relative),
        sci(&without)
    );
    // Measured (largest change of T + U 3.22 J; the rotary drive and inflow
    // do 8.3e-5 J over the run): relative residual 1.47e-4, 3.70e-5,
    // 9.28e-6, 2.32e-6 at h = 2, 1, 0.5, 0.25 ms, rates 1.99, 2.00, 2.00;
    // without the rotary parts 1.73e-4, 6.27e-5, 3.49e-5, 2.79e-5: it
    // stalls at their work, 12 times the residual at 0.25 ms.
    assert!(rates.iter().all(|r| (1.8..2.4).contains(r)), "{rates:?}");
    assert!(relative[1] < 5e-5, "{relative:?}");
    let last = runs.last().unwrap();
    assert!(last.rotary.abs() > 8.0 * last.residual, "{last:?}");
    assert!(
        without[3] > 8.0 * relative[3],
        "{without:?} vs {relative:?}"
    );
}

// ---------------------------------------------------------------------------
// 3e. Axially moving beams: extension and retraction
// ---------------------------------------------------------------------------

/// Lateral vibration energy of the state (axial unknowns zeroed; order 2,
/// where bending and stretching are uncoupled), without the sliding's ½mV².
fn lateral_energy(s: &mut Stepper) -> f64 {
    let t = s.state().t;
    let keep = s.lateral_dofs(t);
    let only = |x: &[f64]| {
        let mut y = vec![0.0; x.len()];
        for (g, _, _) in &keep {
            y[*g] = x[*g];
        }
        y
    };
    let (q, qd, qdd) = (
        only(&s.state().q),
        only(&s.state().q_dot),
        only(&s.state().q_ddot),
    );
    let zero = vec![0.0; q.len()];
    let with = s.system().energy_balance(t, &q, &qd, &qdd);
    let rigid = s.system().energy_balance(t, &zero, &zero, &zero);
    with.energy() - rigid.energy()
}

/// One tube (tube 1 of the arm: EI = 2.14e5 N m², ρA = 5.0 kg/m) of
/// `elements` elements whose exposed length goes from `from` to `to` m by a
/// smooth step over [1, 11] s, the joint at rest, order 2, ρ∞ = 1 (no
/// numerical damping: at fixed length the trapezoidal rule keeps the
/// energy of a linear model), to t = 13 s.
fn sliding_tube(from: f64, to: f64, elements: usize) -> ModelSpec {
    let mut spec = cantilever_model(
        flexbeam_generated::Fields::Xy,
        flexbeam_generated::ElementKind::CubicAxial,
        2,
        elements,
        from,
    );
    let (e, rho, area, iz) = (7.0e10, 2700.0, 1.8519e-3, 3.0604e-6);
    spec.segments[0].section = flexbeam_generated::Section {
        ea: e * area,
        eiy: 0.0,
        eiz: e * iz,
        gj: 0.0,
        rho_a: rho * area,
        rho_ip: 0.0,
        rho_iy: 0.0,
        rho_iz: 0.0,
    };
    spec.segments[0].length = Profile::SmoothStep {
        from,
        to,
        start: 1.0,
        duration: 10.0,
    }
    .build(Path::new("."))
    .unwrap();
    spec.solver.rho_inf = 1.0;
    spec.solver.t_end = 13.0;
    spec
}

/// The first bending mode of the assembled system at t = 0 by inverse
/// iteration, scaled to a tip deflection `tip`.
fn first_mode(s: &mut Stepper, tip: f64) -> Vec<f64> {
    let mut stiffness = s.parts().stiffness.clone();
    stiffness.factor().unwrap();
    let tip_dof = s.system().mesh().tip_unknown(Field::V, 0).unwrap();
    let n = s.system().unknowns();
    let mut x: Vec<f64> = (0..n)
        .map(|i| if i == tip_dof { 1.0 } else { 0.0 })
        .collect();
    let mut y = vec![0.0; n];
    for _ in 0..40 {
        s.parts().mass.mul_vec(&x, &mut y);
        stiffness.solve(&mut y);
        let scale = tip / y[tip_dof];
        x.iter_mut().zip(&y).for_each(|(x, y)| *x = y * scale);
    }
    x
}

/// What a run of [`sliding_tube`] from its first mode measured: lateral
/// energy, tip and root-moment amplitudes before the length moves (t ≤ 1 s)
/// and after it stops (t ≥ 11 s), and the largest deviation of
/// `E(t)·l(t)²` from its start.
#[derive(Debug)]
struct Sliding {
    energy: [f64; 2],
    tip: [f64; 2],
    moment: [f64; 2],
    invariant_deviation: f64,
}

fn slide(from: f64, to: f64, elements: usize, h: f64) -> Sliding {
    type K = XyCubicAxialSecondOrderO2;
    let spec = sliding_tube(from, to, elements);
    let n = BeamSystem::of::<K>(&spec).unwrap().unknowns();
    let mut probe = Stepper::new::<K>(&spec, h, &vec![0.0; n], &vec![0.0; n]);
    let q = first_mode(&mut probe, 0.05);
    let mut s = Stepper::new::<K>(&spec, h, &q, &vec![0.0; n]);
    let tip_dof = s.system().mesh().tip_unknown(Field::V, 0).unwrap();
    let start = lateral_energy(&mut s) * from * from;
    let mut out = Sliding {
        energy: [start / (from * from), 0.0],
        tip: [0.0; 2],
        moment: [0.0; 2],
        invariant_deviation: 0.0,
    };
    let steps = (spec.solver.t_end / h).round() as usize;
    for _ in 0..steps {
        s.step();
        let t = s.state().t;
        let length = s.system().total_length();
        let e = lateral_energy(&mut s);
        out.invariant_deviation = out
            .invariant_deviation
            .max((e * length * length / start - 1.0).abs());
        let window = if t <= 1.0 {
            0
        } else if t >= 11.0 {
            1
        } else {
            continue;
        };
        let (q, qd, qdd) = (
            s.state().q.clone(),
            s.state().q_dot.clone(),
            s.state().q_ddot.clone(),
        );
        let moment = s.system().root_forces(&q, &qd, &qdd).bending;
        out.tip[window] = out.tip[window].max(q[tip_dof].abs());
        out.moment[window] = out.moment[window].max(moment.abs());
        out.energy[1] = e;
    }
    out
}

/// Tabarrok, Leech & Kim (1974), Wang & Wei (1987), Stylianou & Tabarrok
/// (1994): the lateral vibration of a beam that slides out of a clamping
/// sleeve loses energy while it extends and gains energy while it
/// retracts ("stable" in extension, "unstable" in retraction). The
/// continuum energy rate (docs/telescopic.md): with the sleeve at x = 0 and
/// the material sliding at V = l̇, dE/dt = −½ EI V v''(0, t)², whose average
/// over a period for a slowly varying length gives, for every cantilever
/// mode (Φ''(0) = 2λ² for modes normalized to ∫Φ² = 1), dE/E = −2 dl/l:
/// E·l² is an adiabatic invariant, the action E/ω of the mode (ω ∝ l⁻²;
/// Landau & Lifshitz, Mechanics, §49). So a 4 m → 8 m extension divides the
/// energy by 4 and a retraction 8 m → 4 m multiplies it by 4; the tip
/// amplitude goes as l^½ (it grows, by √2, while the beam extends: the
/// energy, not the tip deflection, is what decays) and the root moment as
/// l^(−3/2). No published numeric case was found in the material searched
/// (the cited papers state the effect; for the string, JVC 6(4) 2000,
/// doi:10.1177/107754630000600401, finds the energy growing without bound as
/// the length goes to zero while the amplitude stays bounded), so the
/// comparison is with this adiabatic law. The tube: 8 elements, the first
/// mode with a 5 cm tip deflection, l̇ ≤ 0.75 m/s, V/(ωl) ≤ 0.01.
#[test]
fn vibration_energy_decays_while_the_beam_extends_and_grows_while_it_retracts() {
    let h = 1e-3;
    let extend = slide(4.0, 8.0, 8, h);
    let retract = slide(8.0, 4.0, 8, h);
    for (name, r, ratio) in [
        ("extension", &extend, 2.0f64),
        ("retraction", &retract, 0.5),
    ] {
        let energy = r.energy[1] / r.energy[0];
        let tip = r.tip[1] / r.tip[0];
        let moment = r.moment[1] / r.moment[0];
        eprintln!(
            "{name} by {ratio}: energy × {energy:.4} (adiabatic {:.4}), tip amplitude × {tip:.4} ({:.4}), \
             root moment × {moment:.4} ({:.4}); E·l² deviates by up to {:.3e}",
            ratio.powi(-2),
            ratio.sqrt(),
            ratio.powf(-1.5),
            r.invariant_deviation
        );
        let close = |x: f64, y: f64| (x / y - 1.0).abs() < 2e-3;
        assert!(close(energy, ratio.powi(-2)), "{name}: energy × {energy}");
        assert!(close(tip, ratio.sqrt()), "{name}: tip × {tip}");
        assert!(close(moment, ratio.powf(-1.5)), "{name}: moment × {moment}");
        assert!(
            r.invariant_deviation < 0.015,
            "{name}: {}",
            r.invariant_deviation
        );
    }
    // The published direction: energy lost in extension, gained in retraction.
    assert!(extend.energy[1] < extend.energy[0] && retract.energy[1] > retract.energy[0]);
}
