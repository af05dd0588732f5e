//! Modal analysis of a beam spinning steadily about the joint's z axis.
//!
//! 1. Steady state: the static equilibrium `r(q, 0, 0) = 0` of the generated
//!    equations under the constant spin (and gravity along the spin axis),
//!    by Newton on the exact tangents with load stepping when a direct solve
//!    fails.
//! 2. Linearization about it: mass M, gyroscopic (Coriolis) and damping
//!    matrix C, tangent stiffness K_t (elastic, geometric stiffening from the
//!    steady stretch, centrifugal softening) — all from the generated parts.
//! 3. The quadratic eigenproblem `(λ²M + λC + K_t) x = 0` through its first-
//!    order form `A = [[0, I], [−M⁻¹K_t, −M⁻¹C]]`, dense (the beams here have
//!    at most a few hundred unknowns); mode shapes by inverse iteration.
//!
//! Undamped frequencies come from C = G (gyroscopic only), damped ones and
//! damping ratios from C = G + D. A mode is classified by the field of the
//! unknowns where its modal mass lies (the variant's `DOFS`): u (axial), v
//! (in the plane of rotation, "in-plane"), w (out of it, "out-of-plane") or
//! φ (torsion).
//!
//! # With a hub
//!
//! The hub angle θ is the last unknown, and M, G, K_t take the hub's
//! state-dependent terms (`BeamSystem::add_hub`) with their exact tangents
//! at the steady state: its ∂/∂q̈, ∂/∂q̇ and ∂/∂q. A spin about the hub's
//! own axis is the hub's rate θ̇ = Ω (the base at rest); about another axis
//! the base spins and the hub is at rest relative to it. A hub under PD
//! control has its angle solved for in the steady state; a free hub
//! (k_p = 0) is held at its initial angle (its row there is the constant
//! torque that holds the state: the bearing's damping at Ω, a prescribed
//! torque, a moment of gravity) and has a rigid-body mode, λ = 0 twice,
//! which is dropped (see [`RIGID_BELOW`]). K_t is then singular: the
//! eigenvalues come from the inverse of the first-order form shifted by a
//! real σ = 1/T (T = √(ρA L⁴/EI)), `λ = σ + ν` with
//! `ν²M + ν(C + 2σM) + (K_t + σC + σ²M) = 0`, whose stiffness is regular,
//! keeping the relative accuracy of the low modes. The hub unknown is not
//! a mesh unknown: classification, shape scaling and nodal amplitudes read
//! the mesh's unknowns only; [`Mode::hub_angle`] is its amplitude.

use crate::model::ModelSpec;
use crate::motion::MotionProfile;
use crate::solve::{Counters, NewtonSettings, State, static_equilibrium, steady_state};
use crate::system::{Assembly, BeamSystem, Builder, LinearParts, SetupError};
use flexbeam_generated::{Axis, BeamElement, Field};
use nalgebra::{Complex, DMatrix, DVector};
use std::collections::BTreeMap;

impl From<SetupError> for ModalError {
    fn from(e: SetupError) -> Self {
        match e {
            SetupError::Reference(e) => ModalError::Reference(e),
            SetupError::NotBuilt(e) => ModalError::NotBuilt(e),
            SetupError::NoVariant { .. } => ModalError::NoVariant,
        }
    }
}

/// Why a modal analysis could not be done.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModalError {
    /// The model cannot be set up.
    #[error(transparent)]
    Reference(#[from] crate::reference::ReferenceError),
    /// No steady state.
    #[error("no steady state at a spin of {omega} rad/s: {reason}")]
    NoSteadyState {
        /// Spin, rad/s.
        omega: f64,
        /// Why.
        reason: String,
    },
    /// Gravity that turns with the spinning joint has no steady state.
    #[error(
        "gravity {gravity:?} has a component perpendicular to the spin axis {axis}: with a spin of {omega} rad/s it turns in the joint frame and there is no steady state; put gravity along {axis} or analyse at zero spin"
    )]
    UnsteadyGravity {
        /// Gravity, m/s².
        gravity: [f64; 3],
        /// The spin axis.
        axis: &'static str,
        /// Spin, rad/s.
        omega: f64,
    },
    /// The model's variant is generated but not in this build.
    #[error(transparent)]
    NotBuilt(crate::system::NotBuilt),
    /// No generated variant.
    #[error("no generated variant for the model")]
    NoVariant,
    /// The mass matrix is singular.
    #[error("the mass matrix is singular")]
    SingularMass,
    /// The tangent stiffness is singular (a frequency is exactly zero).
    #[error(
        "the tangent stiffness at a spin of {omega} rad/s is singular: a frequency is exactly zero there"
    )]
    SingularStiffness {
        /// Spin, rad/s.
        omega: f64,
    },
}

/// What a mode mostly moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModeKind {
    /// The axial unknowns.
    Axial,
    /// Lateral motion in the plane of rotation (v, along y).
    InPlane,
    /// Lateral motion out of the plane of rotation (w, along z).
    OutOfPlane,
    /// Twist.
    Torsion,
    /// No kind holds [`COUPLED_BELOW`] of the modal mass: bending and twist
    /// (or both planes, or stretch and bending) together.
    Coupled,
}

/// The share of a mode's modal mass below which its dominant kind does not
/// name it and it is [`ModeKind::Coupled`].
pub const COUPLED_BELOW: f64 = 0.8;

/// One mode.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Mode {
    /// 1 for the lowest frequency.
    pub index: usize,
    /// Undamped (gyroscopic) natural frequency, rad/s; 0 for a divergent mode.
    pub omega: f64,
    /// The same in Hz.
    pub hz: f64,
    /// ω·sqrt(ρA L⁴/EI), root segment's ρA and EI of the bending plane, total length.
    pub nondimensional: f64,
    /// Classification.
    pub kind: ModeKind,
    /// Damped frequency (imaginary part of the eigenvalue with damping), rad/s.
    pub omega_damped: f64,
    /// Damping ratio −Re λ/|λ| with damping.
    pub damping_ratio: f64,
    /// Growth rate σ = Re λ > 0 of a divergent (buckled, ω = 0) or
    /// fluttering (ω > 0, under a follower load) mode, 1/s; 0 when stable.
    pub growth_rate: f64,
    /// Mode shape (displacement part, real, scaled to unit largest entry
    /// of the mesh's unknowns), by global unknown (a hub's angle last).
    #[serde(skip)]
    pub shape: Vec<f64>,
    /// With a hub: its angle's amplitude in the shape's scale, rad per unit
    /// of the largest mesh amplitude.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hub_angle: Option<f64>,
    /// The same shape as nodal amplitudes of each field (`u`, `v`, `w`,
    /// `phi`: the value unknowns), at the nodes of [`ModalResult::nodes`];
    /// 0 where the clamp holds a field.
    #[serde(rename = "shape")]
    pub amplitudes: BTreeMap<&'static str, Vec<f64>>,
}

/// The modes at one spin.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ModalResult {
    /// Spin about `axis`, rad/s.
    pub omega: f64,
    /// The spin axis of the joint, `"x"`, `"y"` or `"z"`.
    pub axis: &'static str,
    /// Places of the nodes along the undeformed axis, m, root first.
    pub nodes: Vec<f64>,
    /// The modes, lowest frequency first.
    pub modes: Vec<Mode>,
    /// Tip displacement in the steady state (u, v, w), m.
    #[serde(skip)]
    pub steady_tip: [f64; 3],
}

/// A linear state-space model about the steady state, `ẋ = A x + B u`,
/// `y = C x + D u`, x = (δq, δq̇), u = the joint's angular acceleration ω̇_z,
/// y = (tip axial, tip lateral displacement, elastic root bending moment).
/// With a hub (its angle the last unknown), u also holds the hub torque
/// (`hub_torque`, N m) and y the hub's angle and rate (`hub_angle`,
/// `hub_rate`) and, for a hub about an axis normal to the beam, the tip
/// position (`tip_position`, m: the tip's displacement along `e × e_x`, the
/// way the hub turns it, `x_tip δθ + δr_tip·(e × e_x)` with x_tip the
/// steady tip's place along the beam); the angular acceleration is then the
/// base's (about the hub's own axis, the hub's inertia feels it too).
/// [`StateSpace::zeros`] lists the transfer zeros from the hub torque.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StateSpace {
    /// Spin about the input's axis, rad/s.
    pub omega: f64,
    /// Names of the states: the unknowns after the mesh
    /// ([`crate::mesh::Mesh::unknown_names`], `v_x[3]`; a hub's angle
    /// `hub_angle`), then their rates (`v_x[3]_dot`, `hub_angle_dot`).
    pub states: Vec<String>,
    /// Names of the inputs.
    pub inputs: Vec<String>,
    /// Names of the outputs.
    pub outputs: Vec<String>,
    /// A, row-major rows.
    #[serde(rename = "A")]
    pub a: Vec<Vec<f64>>,
    /// B.
    #[serde(rename = "B")]
    pub b: Vec<Vec<f64>>,
    /// C.
    #[serde(rename = "C")]
    pub c: Vec<Vec<f64>>,
    /// D.
    #[serde(rename = "D")]
    pub d: Vec<Vec<f64>>,
    /// The transfer zeros from the hub torque to the hub angle and to the
    /// tip position (none without a hub).
    pub zeros: Vec<TransferZeros>,
}

/// The zeros of one transfer function of a [`StateSpace`]: the `s` at
/// which the free equations admit a motion with the output identically
/// zero, the input being whatever that motion needs.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TransferZeros {
    /// The input's name.
    pub input: String,
    /// The output's name.
    pub output: String,
    /// The zeros `[Re s, Im s]`, rad/s, one of each conjugate pair
    /// (Im s ≥ 0; a real pair ±σ lists both), lowest |s| first. Like the
    /// frequencies, the lowest are accurate and the highest are the mesh's.
    pub zeros: Vec<[f64; 2]>,
}

/// The model with its joint spinning by `omega_profile` about `axis`, the
/// rest of its motion removed.
fn spinning(spec: &ModelSpec, axis: Axis, omega_profile: MotionProfile) -> ModelSpec {
    let mut s = spec.clone();
    s.motion.omega = [None, None, None];
    s.motion.omega[axis_index(axis)] = Some(omega_profile);
    s.motion.rotation = None;
    s.motion.driven = None;
    s.motion.origin = [None, None, None];
    s
}

/// The model spinning steadily at `omega` about `axis` with, at t = 0, the
/// base's angular acceleration `acceleration` about it: without a hub
/// [`spinning`]; with a hub about `axis`, the hub turning at `omega` on a
/// base at rest (accelerating by `acceleration`); with a hub about another
/// axis, the base spinning and the hub at rest relative to it.
fn spinning_at(spec: &ModelSpec, axis: Axis, omega: f64, acceleration: f64) -> ModelSpec {
    let profile = |value: f64| {
        if acceleration == 0.0 {
            MotionProfile::constant(value)
        } else {
            MotionProfile::from_table(&[-1.0, 1.0], &[value - acceleration, value + acceleration])
                .expect("two points")
        }
    };
    let Some(hub) = &spec.hub else {
        return spinning(spec, axis, profile(omega));
    };
    let about_hub = hub.axis == axis_index(axis);
    let mut s = spinning(spec, axis, profile(if about_hub { 0.0 } else { omega }));
    if about_hub && acceleration == 0.0 {
        s.motion.omega = [None, None, None];
    }
    let h = s.hub.as_mut().expect("a hub");
    h.rate = if about_hub { omega } else { 0.0 };
    s
}

/// Whether the model has a hub turning about `axis`.
fn hub_about(spec: &ModelSpec, axis: Axis) -> bool {
    spec.hub
        .as_ref()
        .is_some_and(|h| h.axis == axis_index(axis))
}

/// 0, 1, 2 for x, y, z.
fn axis_index(axis: Axis) -> usize {
    match axis {
        Axis::X => 0,
        Axis::Y => 1,
        Axis::Z => 2,
    }
}

/// The axis's name, `"x"`, `"y"` or `"z"`.
pub fn axis_name(axis: Axis) -> &'static str {
    ["x", "y", "z"][axis_index(axis)]
}

fn dense(m: &crate::solve::banded::BandedMatrix) -> DMatrix<f64> {
    let n = m.n();
    DMatrix::from_fn(n, n, |i, j| m.get(i, j))
}

/// Steady state and linearization of the variant `K`.
struct Linearized {
    mass: DMatrix<f64>,
    gyroscopic: DMatrix<f64>,
    damping: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    q: Vec<f64>,
    /// The steady rates: zero but a hub's.
    q_dot: Vec<f64>,
    tip: [f64; 3],
}

fn linearize(
    build: Builder,
    spec: &ModelSpec,
    axis: Axis,
    omega: f64,
) -> Result<(Linearized, BeamSystem), ModalError> {
    let k = axis_index(axis);
    if omega != 0.0 && (0..3).any(|j| j != k && spec.motion.gravity[j] != 0.0) {
        return Err(ModalError::UnsteadyGravity {
            gravity: spec.motion.gravity,
            axis: axis_name(axis),
            omega,
        });
    }
    let s = spinning_at(spec, axis, omega, 0.0);
    let mut system = build(&s)?;
    let mut parts: LinearParts = system.new_parts();
    let n = system.unknowns();
    let mut state = State::rest(n, 0.0);
    let newton = NewtonSettings {
        tolerance: spec.solver.newton_tolerance,
        scale: system.total_length().max(1e-3),
        max_iterations: spec.solver.max_iterations.max(25),
    };
    let mut counters = Counters::default();
    let no_steady_state = |e: crate::solve::StepError| ModalError::NoSteadyState {
        omega,
        reason: e.to_string(),
    };
    let Some(hub) = &s.hub else {
        static_equilibrium(&mut system, &mut parts, &mut state, newton, &mut counters)
            .map_err(no_steady_state)?;
        system.assemble(0.0, &mut parts, Assembly::Everything);
        let mut k_t = system.new_matrix();
        k_t.add_scaled(1.0, &parts.stiffness);
        k_t.add_scaled(1.0, &parts.reference_stiffness);
        let mut scratch = vec![0.0; n];
        system.add_nonlinear(&state.q, &mut scratch, Some((&mut k_t, 1.0)));
        let tip = system.tip_displacement(&state.q);
        return Ok((
            Linearized {
                mass: dense(&parts.mass),
                gyroscopic: dense(&parts.gyroscopic),
                damping: dense(&parts.damping),
                stiffness: dense(&k_t),
                q: state.q,
                q_dot: state.q_dot,
                tip,
            },
            system,
        ));
    };
    let h = n - 1;
    let kp = hub.control.as_ref().map_or(0.0, |c| c.kp);
    if kp > 0.0 && hub.rate != 0.0 {
        return Err(ModalError::NoSteadyState {
            omega,
            reason: format!(
                "the hub's PD control (kp = {kp} N m/rad) holds its angle: it cannot turn steadily at {omega} rad/s about its own axis"
            ),
        });
    }
    state.q[h] = hub.angle;
    state.q_dot[h] = hub.rate;
    // A free hub's angle is held (no stiffness fixes it); a controlled one
    // settles where the PD law balances the moments.
    steady_state(
        &mut system,
        &mut parts,
        &mut state,
        newton,
        &mut counters,
        kp == 0.0,
    )
    .map_err(no_steady_state)?;
    system.assemble(0.0, &mut parts, Assembly::Everything);
    let zero = vec![0.0; n];
    let mut scratch = vec![0.0; n];
    // The hub's terms at the steady state: ∂/∂q̈, ∂/∂q̇ and ∂/∂q apart.
    let mut mass = system.new_matrix();
    mass.add_scaled(1.0, &parts.mass);
    let mut gyroscopic = system.new_matrix();
    gyroscopic.add_scaled(1.0, &parts.gyroscopic);
    let mut k_t = system.new_matrix();
    k_t.add_scaled(1.0, &parts.stiffness);
    k_t.add_scaled(1.0, &parts.reference_stiffness);
    system.add_hub_tangents(
        (&state.q, &state.q_dot, &zero),
        &mut scratch,
        [&mut mass, &mut gyroscopic, &mut k_t],
    );
    let mut nonlinear = vec![0.0; n];
    system.add_nonlinear(&state.q, &mut nonlinear, Some((&mut k_t, 1.0)));
    let tip = system.tip_displacement(&state.q);
    Ok((
        Linearized {
            mass: dense(&mass),
            gyroscopic: dense(&gyroscopic),
            damping: dense(&parts.damping),
            stiffness: dense(&k_t),
            q: state.q,
            q_dot: state.q_dot,
            tip,
        },
        system,
    ))
}

/// First-order form `[[0, I], [−M⁻¹K, −M⁻¹C]]`.
fn first_order(m_inv: &DMatrix<f64>, k: &DMatrix<f64>, c: &DMatrix<f64>) -> DMatrix<f64> {
    let n = k.nrows();
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
    }
    let mk = -(m_inv * k);
    let mc = -(m_inv * c);
    a.view_mut((n, 0), (n, n)).copy_from(&mk);
    a.view_mut((n, n), (n, n)).copy_from(&mc);
    a
}

/// The inverse of the first-order form, `A⁻¹ = [[−K⁻¹C, −K⁻¹M], [I, 0]]`:
/// its largest eigenvalues μ = 1/λ are the lowest modes, computed to a
/// relative accuracy that the stiff axial modes (|λ| up to 10⁵ times the
/// bending ones) do not spoil, as they would in A itself.
fn inverse_first_order(k_inv: &DMatrix<f64>, m: &DMatrix<f64>, c: &DMatrix<f64>) -> DMatrix<f64> {
    let n = m.nrows();
    let mut b = DMatrix::zeros(2 * n, 2 * n);
    b.view_mut((0, 0), (n, n)).copy_from(&(-(k_inv * c)));
    b.view_mut((0, n), (n, n)).copy_from(&(-(k_inv * m)));
    for i in 0..n {
        b[(n + i, i)] = 1.0;
    }
    b
}

/// Eigenvalues λ of the first-order form from those of its inverse `b`,
/// one per conjugate pair (Im ≥ 0), lowest |λ| first.
fn eigenvalues(b: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let mu = b.clone().complex_eigenvalues();
    let largest = mu.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let mut out: Vec<Complex<f64>> = mu
        .iter()
        .filter(|z| z.norm() > 1e-14 * largest)
        .map(|z| Complex::new(1.0, 0.0) / z)
        .filter(|z| z.im >= 0.0)
        .collect();
    out.sort_by(|x, y| x.norm().total_cmp(&y.norm()));
    out
}

/// Eigenvalues below this fraction of the shift σ = 1/T (T = √(ρA L⁴/EI))
/// are a free hub's rigid-body mode, dropped. That mode is λ = 0 twice and
/// defective (the angle grows linearly at a constant rate): rounding errors
/// of relative size ε (≈ 2e-16) in the shifted inverse, whose largest
/// eigenvalue is about 1/σ, split it into |λ| of order √ε σ ≈ 1.5e-8 σ
/// (an imaginary or a real ± pair; measured 1.7e-8 σ to 5.2e-8 σ for the
/// unit arm on hubs of 0 to 10 times its inertia), twenty times and more
/// below the threshold; an elastic mode lies at |λ| T = (βL)², of order 1
/// (0.05 with a tip mass a thousand times the beam's), far above it. (The
/// unshifted M⁻¹ form puts the rigid pair at |λ| ≈ 1e-4 σ to 1e-3 σ and
/// misses the elastic frequencies by up to 3e-3: the stiff axial modes'
/// rounding errors swamp them.)
pub const RIGID_BELOW: f64 = 1e-6;

/// The eigenvalues of the first-order form of `(λ²M + λC + K) x = 0` with
/// the real shift σ, one per conjugate pair (Im ≥ 0), lowest |λ| first,
/// |λ| < [`RIGID_BELOW`]·σ dropped, from the inverse `b` of the shifted
/// problem's form ([`shifted_inverse`]); and `b`.
fn shifted_eigenvalues(
    m: &DMatrix<f64>,
    c: &DMatrix<f64>,
    k: &DMatrix<f64>,
    sigma: f64,
    omega: f64,
) -> Result<(Vec<Complex<f64>>, DMatrix<f64>), ModalError> {
    let b = shifted_inverse(m, c, k, sigma).ok_or(ModalError::SingularStiffness { omega })?;
    let mu = b.clone().complex_eigenvalues();
    let largest = mu.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let mut out: Vec<Complex<f64>> = mu
        .iter()
        .filter(|z| z.norm() > 1e-14 * largest)
        .map(|z| Complex::new(1.0, 0.0) / z + sigma)
        .filter(|z| z.im >= 0.0 && z.norm() >= RIGID_BELOW * sigma)
        .collect();
    out.sort_by(|x, y| x.norm().total_cmp(&y.norm()));
    Ok((out, b))
}

/// The inverse of the first-order form of the problem shifted by σ,
/// `ν²M + ν(C + 2σM) + (K + σC + σ²M) = 0` with `λ = σ + ν`
/// ([`inverse_first_order`] of the shifted matrices); `None` if the shifted
/// stiffness is singular (σ an eigenvalue).
fn shifted_inverse(
    m: &DMatrix<f64>,
    c: &DMatrix<f64>,
    k: &DMatrix<f64>,
    sigma: f64,
) -> Option<DMatrix<f64>> {
    let c_shifted = c + m * (2.0 * sigma);
    let k_shifted = k + c * sigma + m * (sigma * sigma);
    let k_inv = k_shifted.try_inverse()?;
    Some(inverse_first_order(&k_inv, m, &c_shifted))
}

/// An eigenvector for the eigenvalue `lambda` of the first-order form, by
/// inverse iteration on its inverse `b` (eigenvalue 1/λ).
fn eigenvector(b: &DMatrix<f64>, lambda: Complex<f64>) -> DVector<Complex<f64>> {
    let n = b.nrows();
    let mu = Complex::new(1.0, 0.0) / lambda;
    let shift = mu * Complex::new(1.0 + 1e-10, 1e-10);
    let bc: DMatrix<Complex<f64>> = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(b[(i, j)], 0.0)
            - if i == j {
                shift
            } else {
                Complex::new(0.0, 0.0)
            }
    });
    let lu = bc.lu();
    let mut x = DVector::from_fn(n, |i, _| Complex::new(1.0 + 0.1 * i as f64, 0.3));
    for _ in 0..3 {
        if let Some(y) = lu.solve(&x) {
            let norm = y.norm();
            x = y / Complex::new(norm, 0.0);
        }
    }
    x
}

/// A mode's kind from the modal mass of the mesh's unknowns (the first
/// `dof_kind.len()`; a hub's angle after them does not count), and its
/// shape (all unknowns) made real and scaled to unit largest mesh entry.
fn classify(
    shape: &[Complex<f64>],
    mass: &DMatrix<f64>,
    dof_kind: &[ModeKind],
) -> (ModeKind, Vec<f64>) {
    let n = dof_kind.len();
    let mut share = [0.0f64; 4];
    for i in 0..n {
        let mut mx = Complex::new(0.0, 0.0);
        for j in 0..n {
            mx += shape[j] * mass[(i, j)];
        }
        let e = (shape[i].conj() * mx).re.abs();
        let k = match dof_kind[i] {
            ModeKind::Axial => 0,
            ModeKind::InPlane => 1,
            ModeKind::OutOfPlane => 2,
            ModeKind::Torsion | ModeKind::Coupled => 3,
        };
        share[k] += e;
    }
    let total: f64 = share.iter().sum();
    let best = (0..4)
        .max_by(|&a, &b| share[a].total_cmp(&share[b]))
        .unwrap();
    let kind = if share[best] < COUPLED_BELOW * total {
        ModeKind::Coupled
    } else {
        [
            ModeKind::Axial,
            ModeKind::InPlane,
            ModeKind::OutOfPlane,
            ModeKind::Torsion,
        ][best]
    };
    // A real shape: rotate so the largest entry is real, take the real part.
    let (k_max, _) = shape[..n]
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.norm().total_cmp(&b.1.norm()))
        .unwrap_or((0, &Complex::new(1.0, 0.0)));
    let phase = if n == 0 {
        Complex::new(1.0, 0.0)
    } else {
        shape[k_max].conj() / shape[k_max].norm().max(1e-300)
    };
    let real: Vec<f64> = shape.iter().map(|z| (z * phase).re).collect();
    let scale = real[..n]
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()))
        .max(1e-300);
    (kind, real.iter().map(|x| x / scale).collect())
}

impl ModeKind {
    /// What a mode whose modal mass lies in the unknowns of `field` moves.
    /// In-plane is in the plane of rotation that holds the beam's axis
    /// (x-y for a spin about z, x-z about y); about x, the beam's own axis,
    /// both lateral fields move in the plane of rotation.
    fn of(field: Field, axis: Axis) -> ModeKind {
        match (field, axis) {
            (Field::U, _) => ModeKind::Axial,
            (Field::Phi, _) => ModeKind::Torsion,
            (Field::V, Axis::Z | Axis::X) | (Field::W, Axis::Y | Axis::X) => ModeKind::InPlane,
            (Field::V | Field::W, _) => ModeKind::OutOfPlane,
        }
    }
}

/// The places of the nodes at t = 0 and, for a shape by global unknown, the
/// nodal amplitudes of each field's value unknowns.
fn nodal_amplitudes(
    system: &BeamSystem,
    shape: &[f64],
) -> (Vec<f64>, BTreeMap<&'static str, Vec<f64>>) {
    let mesh = system.mesh();
    let mut geometry = Vec::new();
    mesh.geometry(0.0, &mut geometry);
    let mut nodes: Vec<f64> = geometry.iter().map(|g| g.x_a).collect();
    nodes.extend(geometry.last().map(|g| g.x_a + g.l));
    let dofs = system.element_dofs();
    let per_node = dofs.len();
    let mut out: BTreeMap<&'static str, Vec<f64>> = dofs
        .iter()
        .filter(|d| d.derivative == 0)
        .map(|d| (d.field.name(), vec![0.0; nodes.len()]))
        .collect();
    for e in 0..mesh.element_count() {
        for (i, g) in mesh.dofs(e).iter().enumerate() {
            let dof = dofs[i % per_node];
            if let (0, Some(g), Some(values)) = (dof.derivative, g, out.get_mut(dof.field.name())) {
                values[e + i / per_node] = shape[*g];
            }
        }
    }
    (nodes, out)
}

/// The kind of each mesh unknown (a hub's angle, not a mesh unknown, has
/// none: the list stops before it).
fn dof_kinds(system: &BeamSystem, axis: Axis) -> Vec<ModeKind> {
    let dofs = system.element_dofs();
    let n = system.mesh().unknowns();
    let mut kinds = vec![ModeKind::Axial; n];
    for e in 0..system.mesh().element_count() {
        for (d, g) in system.mesh().dofs(e).iter().enumerate() {
            if let Some(g) = g {
                kinds[*g] = ModeKind::of(dofs[d % dofs.len()].field, axis);
            }
        }
    }
    kinds
}

/// `sqrt(ρA L⁴ / EI)` of the root section, EI of `lateral`'s bending.
fn nondimensional_scale(spec: &ModelSpec, lateral: Field) -> f64 {
    let root = &spec.segments[0].section;
    let ei = lateral
        .bending_stiffness(root)
        .expect("a lateral field bends the section");
    let length: f64 = spec
        .segments
        .iter()
        .map(|s| s.length.sample(0.0).value)
        .sum();
    (root.rho_a * length.powi(4) / ei).sqrt()
}

/// The lowest `count` modes of the model spinning at `omega` rad/s about z,
/// computed with the element variant `K` rather than the one the model
/// names (`spec.fields`, `spec.element` and `spec.order` are not read; the
/// variant's own fields and interpolation must suit the model's segments):
/// how a reference model outside the catalogue is analysed the same way.
///
/// # Errors
/// If there is no steady state or the model cannot be set up.
pub fn modes_of<K: BeamElement>(
    spec: &ModelSpec,
    omega: f64,
    count: usize,
) -> Result<ModalResult, ModalError> {
    modes_with(BeamSystem::of::<K>, spec, Axis::Z, omega, count)
}

/// [`modes_of`] spinning about any joint axis.
///
/// # Errors
/// If there is no steady state or the model cannot be set up.
pub fn modes_of_about<K: BeamElement>(
    spec: &ModelSpec,
    axis: Axis,
    omega: f64,
    count: usize,
) -> Result<ModalResult, ModalError> {
    modes_with(BeamSystem::of::<K>, spec, axis, omega, count)
}

/// The modes of the system `build` makes of the model spinning about
/// `axis`.
fn modes_with(
    build: Builder,
    spec: &ModelSpec,
    axis: Axis,
    omega: f64,
    count: usize,
) -> Result<ModalResult, ModalError> {
    let (lin, system) = linearize(build, spec, axis, omega)?;
    let n = lin.mass.nrows();
    let damped_c = &lin.gyroscopic + &lin.damping;
    let has_damping = lin.damping.iter().any(|x| *x != 0.0);
    // The eigenvalues of the inverse form `undamped` are 1/(λ − σ).
    let (undamped, lambdas, damped_lambdas, sigma) = if system.has_hub() {
        // K_t is singular with a free hub: shift by σ = 1/T.
        let sigma = 1.0 / nondimensional_scale(spec, system.bending_field());
        let (lambdas, undamped) =
            shifted_eigenvalues(&lin.mass, &lin.gyroscopic, &lin.stiffness, sigma, omega)?;
        let damped = if has_damping {
            Some(shifted_eigenvalues(&lin.mass, &damped_c, &lin.stiffness, sigma, omega)?.0)
        } else {
            None
        };
        (undamped, lambdas, damped, sigma)
    } else {
        let k_inv = lin
            .stiffness
            .clone()
            .try_inverse()
            .ok_or(ModalError::SingularStiffness { omega })?;
        let undamped = inverse_first_order(&k_inv, &lin.mass, &lin.gyroscopic);
        let damped = if has_damping {
            Some(inverse_first_order(&k_inv, &lin.mass, &damped_c))
        } else {
            None
        };
        let lambdas = eigenvalues(&undamped);
        let damped_lambdas = damped.as_ref().map(eigenvalues);
        (undamped, lambdas, damped_lambdas, 0.0)
    };
    // The damped eigenvalue of the k-th undamped one: by rank, or with a
    // hub the nearest (a free hub's bearing damping turns its rigid mode
    // into a real decaying one, which the undamped list does not have).
    let damped_of = |k: usize, lambda: Complex<f64>| -> Option<Complex<f64>> {
        let d = damped_lambdas.as_ref()?;
        if system.has_hub() {
            d.iter()
                .copied()
                .min_by(|a, b| (a - lambda).norm().total_cmp(&(b - lambda).norm()))
        } else {
            d.get(k).copied()
        }
    };
    let kinds = dof_kinds(&system, axis);
    let scale = nondimensional_scale(spec, system.bending_field());
    let mut modes = Vec::new();
    // A divergent mode shows as a real pair ±σ: keep the positive one once.
    let mut seen_real = Vec::new();
    for (k, lambda) in lambdas.iter().enumerate() {
        let oscillatory = lambda.im > 1e-9 * lambda.norm().max(1e-12);
        if !oscillatory {
            if lambda.re <= 0.0
                || seen_real
                    .iter()
                    .any(|r: &f64| (r - lambda.re).abs() <= 1e-9 * lambda.re)
            {
                continue;
            }
            seen_real.push(lambda.re);
        }
        let vector = eigenvector(&undamped, lambda - sigma);
        let displacement: Vec<Complex<f64>> = vector.iter().take(n).copied().collect();
        let (kind, shape) = classify(&displacement, &lin.mass, &kinds);
        let (_, amplitudes) = nodal_amplitudes(&system, &shape);
        let w = if oscillatory { lambda.im } else { 0.0 };
        let (omega_damped, damping_ratio) = damped_of(k, *lambda).map_or((w, 0.0), |z| {
            (
                z.im,
                if z.norm() > 0.0 {
                    -z.re / z.norm()
                } else {
                    0.0
                },
            )
        });
        modes.push(Mode {
            index: 0,
            omega: w,
            hz: w / std::f64::consts::TAU,
            nondimensional: w * scale,
            kind,
            omega_damped,
            damping_ratio,
            // A divergent mode (real λ > 0) or a fluttering one (complex λ
            // with Re λ > 0: a follower load's non-conservative stiffness).
            growth_rate: if lambda.re > 1e-9 * lambda.norm() {
                lambda.re
            } else {
                0.0
            },
            hub_angle: system.hub_index().map(|h| shape[h]),
            shape,
            amplitudes,
        });
        if modes.len() == count {
            break;
        }
    }
    modes.sort_by(|a, b| a.omega.total_cmp(&b.omega));
    for (i, m) in modes.iter_mut().enumerate() {
        m.index = i + 1;
    }
    let (nodes, _) = nodal_amplitudes(&system, &vec![0.0; n]);
    Ok(ModalResult {
        omega,
        axis: axis_name(axis),
        nodes,
        modes,
        steady_tip: lin.tip,
    })
}

/// The lowest `count` modes of the model spinning at `omega` rad/s about z.
///
/// # Errors
/// If there is no steady state or the model cannot be set up.
pub fn modes(spec: &ModelSpec, omega: f64, count: usize) -> Result<ModalResult, ModalError> {
    modes_about(spec, Axis::Z, omega, count)
}

/// The lowest `count` modes of the model spinning at `omega` rad/s about
/// the joint axis `axis`, of every field the scene names (a planar
/// reduction is undone, [`ModelSpec::unreduced`]: a plane's kernels have
/// neither the twist nor the bending out of the plane).
///
/// # Errors
/// If there is no steady state or the model cannot be set up.
pub fn modes_about(
    spec: &ModelSpec,
    axis: Axis,
    omega: f64,
    count: usize,
) -> Result<ModalResult, ModalError> {
    modes_with(BeamSystem::new, &spec.unreduced(), axis, omega, count)
}

/// The spin of a scene at t = 0 about z (the default of `flexbeam modes`),
/// from its rate profiles or its angle profiles; 0 when the motion cannot
/// be built.
pub fn initial_spin(spec: &ModelSpec) -> f64 {
    initial_spin_about(spec, Axis::Z)
}

/// The spin of a scene at t = 0 about `axis` (with a hub about `axis`, its
/// initial rate).
pub fn initial_spin_about(spec: &ModelSpec, axis: Axis) -> f64 {
    if let Some(hub) = spec.hub.as_ref().filter(|_| hub_about(spec, axis)) {
        return hub.rate;
    }
    crate::reference::JointMotion::new(&spec.motion)
        .map_or(0.0, |m| m.at(0.0).omega[axis_index(axis)])
}

/// Frequencies against spin: the modes at each spin.
///
/// # Errors
/// As [`modes`], at the first spin that fails.
pub fn campbell(
    spec: &ModelSpec,
    spins: &[f64],
    count: usize,
) -> Result<Vec<ModalResult>, ModalError> {
    campbell_about(spec, Axis::Z, spins, count)
}

/// [`campbell`] spinning about any joint axis.
///
/// # Errors
/// As [`modes_about`], at the first spin that fails.
pub fn campbell_about(
    spec: &ModelSpec,
    axis: Axis,
    spins: &[f64],
    count: usize,
) -> Result<Vec<ModalResult>, ModalError> {
    spins
        .iter()
        .map(|&w| modes_about(spec, axis, w, count))
        .collect()
}

/// The number of unknowns of the model's linearization (with a hub, its
/// angle included): the most modes [`modes_about`] can find.
///
/// # Errors
/// If the model cannot be set up.
pub fn unknowns(spec: &ModelSpec) -> Result<usize, ModalError> {
    let s = spinning_at(&spec.unreduced(), Axis::Z, 0.0, 0.0);
    Ok(BeamSystem::new(&s)?.unknowns())
}

/// What the modal analysis about `axis` leaves out of the scene, one
/// sentence each (empty when it models the scene whole): a planar model
/// spun about an axis in its plane (the spin's Coriolis forces out of the
/// plane are not modelled), a varying length (analysed at its t = 0
/// value), and the scene's motion other than the steady spin (replaced by
/// it).
pub fn limitations(spec: &ModelSpec, axis: Axis) -> Vec<String> {
    let spec = &spec.unreduced();
    let k = axis_index(axis);
    let name = axis_name(axis);
    let mut notes = Vec::new();
    let normal = match spec.fields {
        flexbeam_generated::Fields::Xy => Some(2),
        flexbeam_generated::Fields::Xz => Some(1),
        flexbeam_generated::Fields::Xyz => None,
    };
    if let Some(normal) = normal.filter(|&n| n != k) {
        notes.push(format!(
            "the planar fields \"{}\" hold the beam in its plane: a spin about {name} (in that plane) \
             loads it in the plane, but the Coriolis forces it puts out of the plane are not modelled, \
             nor any motion out of it; only a spin about {} is modelled whole (model.fields = \"xyz\" \
             models every axis)",
            spec.fields,
            ["x", "y", "z"][normal]
        ));
    }
    for (i, segment) in spec.segments.iter().enumerate() {
        if !segment.fixed_length() {
            notes.push(format!(
                "segment[{i}].length varies in time: the modes are those of the beam at its t = 0 \
                 length, {} m (no sliding, no flow terms)",
                segment.length.sample(0.0).value
            ));
        }
    }
    let other_rates = spec
        .motion
        .omega
        .iter()
        .enumerate()
        .any(|(j, p)| j != k && p.is_some());
    let varying_spin = spec.motion.omega[k]
        .as_ref()
        .is_some_and(|p| !p.is_constant());
    if spec.motion.rotation.is_some()
        || spec.motion.origin.iter().any(Option::is_some)
        || other_rates
    {
        notes.push(format!(
            "the scene's joint motion other than a spin about {name} (angle profiles, origin \
             motion, rates about other axes) is left out: the modes are about a steady spin \
             about {name}"
        ));
    } else if spec.motion.driven.is_some() {
        notes.push(format!(
            "the joint's rotation is driven by the program: the modes are about a steady spin \
             about {name} (--omega, default the driven rate at t = 0), not about its motion"
        ));
    } else if varying_spin {
        notes.push(format!(
            "motion.omega_{name} varies in time: the modes are about a steady spin at one rate \
             (--omega, default its value at t = 0), not about the varying one"
        ));
    }
    notes
}

/// The spins at which an in-plane frequency reaches zero (the linear model's
/// buckling), interpolated in the squared frequency between the last stable
/// and the first divergent spin of the lowest in-plane mode.
pub fn in_plane_zero_crossings(results: &[ModalResult]) -> Vec<f64> {
    let signed = |r: &ModalResult| {
        r.modes
            .iter()
            .filter(|m| m.kind == ModeKind::InPlane)
            .map(|m| {
                if m.growth_rate > 0.0 {
                    -m.growth_rate * m.growth_rate
                } else {
                    m.omega * m.omega
                }
            })
            .fold(f64::INFINITY, f64::min)
    };
    let mut out = Vec::new();
    for w in results.windows(2) {
        let (a, b) = (signed(&w[0]), signed(&w[1]));
        if a.is_finite() && b.is_finite() && a > 0.0 && b <= 0.0 {
            out.push(w[0].omega + (w[1].omega - w[0].omega) * a / (a - b));
        }
    }
    out
}

fn state_space_with(
    build: Builder,
    spec: &ModelSpec,
    axis: Axis,
    omega: f64,
) -> Result<StateSpace, ModalError> {
    let (lin, mut system) = linearize(build, spec, axis, omega)?;
    let n = lin.mass.nrows();
    let m_inv = lin
        .mass
        .clone()
        .try_inverse()
        .ok_or(ModalError::SingularMass)?;
    let c = &lin.gyroscopic + &lin.damping;
    let a = first_order(&m_inv, &lin.stiffness, &c);
    // ∂r/∂ω̇_z: the residual is linear in ω̇, so the difference of the
    // state-independent parts at ω̇ = 1 and ω̇ = 0 (same ω) is exact.
    let accelerating = spinning_at(spec, axis, omega, 1.0);
    let mut with = build(&accelerating)?;
    let mut steady = build(&spinning_at(spec, axis, omega, 0.0))?;
    let residual_at = |sys: &mut BeamSystem| {
        let mut parts = sys.new_parts();
        sys.assemble(0.0, &mut parts, Assembly::Everything);
        let zero = vec![0.0; n];
        let mut r = vec![0.0; n];
        sys.residual(&parts, &lin.q, &lin.q_dot, &zero, &mut r);
        r
    };
    let r1 = residual_at(&mut with);
    let r0 = residual_at(&mut steady);
    let b_force = DVector::from_iterator(n, r1.iter().zip(&r0).map(|(a, b)| a - b));
    // (With a hub about the axis, the residual's hub row holds the hub's own
    // `J_h e·ω̇_B` too.)
    let hub = system.hub_index();
    let b_acc = -(&m_inv * b_force);
    let inputs = 1 + usize::from(hub.is_some());
    let mut b = vec![vec![0.0; inputs]; 2 * n];
    for i in 0..n {
        b[n + i][0] = b_acc[i];
    }
    if let Some(h) = hub {
        // The torque enters the hub row as −τ: ∂q̈/∂τ = M⁻¹ e_h.
        for i in 0..n {
            b[n + i][1] = m_inv[(i, h)];
        }
    }
    let lateral = system.bending_field();
    let mut c_rows = vec![vec![0.0; 2 * n]; 3];
    if let Some(g) = system.mesh().tip_unknown(Field::U, 0) {
        c_rows[0][g] = 1.0;
    }
    if let Some(g) = system.mesh().tip_unknown(lateral, 0) {
        c_rows[1][g] = 1.0;
    }
    for (g, v) in system.root_moment_gradient(&lin.q) {
        c_rows[2][g] += v;
    }
    let mut names = system.mesh().unknown_names();
    if hub.is_some() {
        names.push("hub_angle".into());
    }
    let mut states = names.clone();
    states.extend(names.iter().map(|s| format!("{s}_dot")));
    let mut inputs = vec![format!("omega_dot_{}", axis_name(axis))];
    let mut outputs = vec![
        "tip_u".into(),
        format!("tip_{lateral}"),
        "root_bending_moment".into(),
    ];
    let mut zeros = Vec::new();
    if let Some(h) = hub {
        inputs.push("hub_torque".into());
        outputs.extend(["hub_angle".into(), "hub_rate".into()]);
        for g in [h, n + h] {
            let mut row = vec![0.0; 2 * n];
            row[g] = 1.0;
            c_rows.push(row);
        }
        let sigma = 1.0 / nondimensional_scale(spec, system.bending_field());
        let mut angle = DVector::zeros(n);
        angle[h] = 1.0;
        let mut outputs_zeros = vec![("hub_angle", angle)];
        if let Some(position) = tip_position(&system, &lin, h) {
            outputs.push("tip_position".into());
            let mut row = vec![0.0; 2 * n];
            for (i, v) in position.iter().enumerate() {
                row[i] = *v;
            }
            c_rows.push(row);
            outputs_zeros.push(("tip_position", position));
        }
        for (output, c_out) in outputs_zeros {
            let z = transfer_zeros(&lin.mass, &c, &lin.stiffness, h, &c_out, sigma, omega)?;
            zeros.push(TransferZeros {
                input: "hub_torque".into(),
                output: output.into(),
                zeros: z.iter().map(|z| [z.re, z.im]).collect(),
            });
        }
    }
    let d = vec![vec![0.0; inputs.len()]; outputs.len()];
    Ok(StateSpace {
        omega,
        states,
        inputs,
        outputs,
        a: (0..2 * n)
            .map(|i| (0..2 * n).map(|j| a[(i, j)]).collect())
            .collect(),
        b,
        c: c_rows,
        d,
        zeros,
    })
}

/// The tip position's gradient by the unknowns, with a hub (unknown `h`)
/// about an axis e normal to the beam: the tip's displacement along
/// d = e × e_x, `δy = x_tip δθ + d·δr_tip` (d·(e × p) = p·e_x for the
/// steady tip p); `None` for a hub about the beam's own axis.
fn tip_position(system: &BeamSystem, lin: &Linearized, h: usize) -> Option<DVector<f64>> {
    let e = system.hub_axis()?;
    // d = e × e_x = (0, e_z, −e_y).
    let d = [0.0, e[2], -e[1]];
    if d.iter().all(|x| *x == 0.0) {
        return None;
    }
    let mut row = DVector::zeros(lin.mass.nrows());
    row[h] = system.total_length() + lin.tip[0];
    for (field, weight) in [(Field::V, d[1]), (Field::W, d[2])] {
        if let Some(g) = system.mesh().tip_unknown(field, 0) {
            row[g] += weight;
        }
    }
    Some(row)
}

/// The zeros of the transfer from a force along `e_h` to the output `cᵀq`
/// of `M q̈ + C q̇ + K q = e_h τ`: with q = T z on cᵀq = 0 (T orthonormal,
/// a Householder reflection's columns) and the equations projected on
/// e_h's complement (the row h dropped, τ's row), the pencil
/// `s² M_z + s C_z + K_z` of size n − 1 (relative degree 2: cᵀM⁻¹e_h ≠ 0).
/// Its eigenvalues from the inverse form shifted by σ, as the modes'.
fn transfer_zeros(
    m: &DMatrix<f64>,
    c: &DMatrix<f64>,
    k: &DMatrix<f64>,
    h: usize,
    output: &DVector<f64>,
    sigma: f64,
    omega: f64,
) -> Result<Vec<Complex<f64>>, ModalError> {
    let n = m.nrows();
    let t = complement_basis(output);
    let project = |a: &DMatrix<f64>| {
        let at = a * &t;
        DMatrix::from_fn(n - 1, n - 1, |i, j| at[(if i < h { i } else { i + 1 }, j)])
    };
    let (mz, cz, kz) = (project(m), project(c), project(k));
    Ok(shifted_eigenvalues(&mz, &cz, &kz, sigma, omega)?.0)
}

/// An orthonormal basis (n × (n − 1)) of the complement of `v ≠ 0`: the
/// Householder reflection taking v to a multiple of its largest entry's
/// unit vector e_k, without column k (for v = e_k, the other unit vectors
/// exactly).
fn complement_basis(v: &DVector<f64>) -> DMatrix<f64> {
    let n = v.len();
    let k = v.iamax();
    let mut u = v / v.norm();
    u[k] += u[k].signum();
    let scale = 2.0 / u.norm_squared();
    let mut t = DMatrix::zeros(n, n - 1);
    for (col, j) in (0..n).filter(|j| *j != k).enumerate() {
        for i in 0..n {
            let identity = if i == j { 1.0 } else { 0.0 };
            t[(i, col)] = identity - scale * u[i] * u[j];
        }
    }
    t
}

/// The state-space model about the steady spin `omega`.
///
/// # Errors
/// As [`modes`].
pub fn state_space(spec: &ModelSpec, omega: f64) -> Result<StateSpace, ModalError> {
    state_space_about(spec, Axis::Z, omega)
}

/// [`state_space`] about a steady spin about any joint axis (the input is
/// the angular acceleration about it).
///
/// # Errors
/// As [`modes_about`].
pub fn state_space_about(
    spec: &ModelSpec,
    axis: Axis,
    omega: f64,
) -> Result<StateSpace, ModalError> {
    state_space_with(BeamSystem::new, &spec.unreduced(), axis, omega)
}
