//! The point loads: dead and follower forces and moments at a place on the
//! mesh, their generalized forces and exact tangents.

use super::frame::{FrameRates, VARIABLES};
use crate::mesh::{ElementGeometry, Mesh};
use crate::model::{LoadPlace, LoadSpec, ModelSpec};
use crate::solve::banded::BandedMatrix;
use flexbeam_generated::{Axis, BeamElement, Field};

/// A point load ([`LoadSpec`]) placed on the mesh at the current time: its
/// element, the element's shape functions at its place and its factor.
///
/// In the plane of the fields, with `s` the lateral field and
/// `ψ = atan2(s', 1 + u')` the rotation of the section (the tangent
/// `r' = (1 + u', s')`), a dead force F does the work `F·p`, a moment (dead
/// and follower alike in a plane) `m ψ` with `m = sign·M` about the normal
/// axis (`sign` +1 for v, whose rotation about z takes x towards y; −1 for w,
/// about y), and a follower force the virtual work `F(ψ)·δp` with
/// `F(ψ) = (F_t cos ψ − F_s sin ψ, F_t sin ψ + F_s cos ψ)` from its section
/// components (F_t, F_s): not conservative, its tangent is not symmetric.
/// A linear model takes ψ ≈ s' (the follower force's constant part as a
/// load, its first-order part as a stiffness).
#[derive(Clone, Debug)]
pub(super) struct PlacedLoad {
    pub(super) spec: LoadSpec,
    /// The element it acts on.
    pub(super) element: usize,
    /// The place within the element, ξ ∈ [0, 1].
    pub(super) xi: f64,
    /// Shape functions `N_j` and `∂N_j/∂x` of the element at the place.
    pub(super) n: Vec<f64>,
    pub(super) n_x: Vec<f64>,
    /// The scale at the current time.
    pub(super) factor: f64,
    /// Its place among the scene's `[[load]]` tables (`None`: the tip load).
    pub(super) table: Option<usize>,
    /// A scale set from outside between steps, in place of the profile's.
    pub(super) input: Option<f64>,
}

/// The point loads of a system (the tip load and the `[[load]]` tables),
/// each placed on the mesh at the current time, with the layout of the
/// variant's unknowns they read, the load-stepping factor, and element
/// scratch of their own.
#[derive(Clone, Debug)]
pub(super) struct Loads {
    placed: Vec<PlacedLoad>,
    /// Where the fields of the local unknowns are.
    pub(super) layout: Layout,
    /// Fraction of the state-dependent loads applied by
    /// [`Loads::add_nonlinear`] (load stepping; 1 otherwise).
    pub(super) factor: f64,
    // Element scratch: unknowns, forces and their tangent.
    q_e: Vec<f64>,
    r_e: Vec<f64>,
    f_e: Vec<f64>,
    k_e: Vec<f64>,
}

impl Loads {
    /// The loads of `spec` for the variant `K` (the tip load only if it is
    /// not zero), not yet placed.
    pub(super) fn new<K: BeamElement>(spec: &ModelSpec) -> Self {
        let n = K::NDOF;
        let tip = LoadSpec::tip(&spec.tip_load);
        let placed = std::iter::once((None, tip))
            .filter(|(_, l)| l.force.iter().chain(&l.moment).any(|c| *c != 0.0))
            .chain(
                spec.loads
                    .iter()
                    .cloned()
                    .enumerate()
                    .map(|(i, l)| (Some(i), l)),
            )
            .map(|(table, spec)| PlacedLoad {
                spec,
                element: 0,
                xi: 1.0,
                n: vec![0.0; n],
                n_x: vec![0.0; n],
                factor: 1.0,
                table,
                input: None,
            })
            .collect();
        Loads {
            placed,
            layout: Layout::of::<K>(),
            factor: 1.0,
            q_e: vec![0.0; n],
            r_e: vec![0.0; n],
            f_e: vec![0.0; n],
            k_e: vec![0.0; n * n],
        }
    }

    /// The loads, placed.
    pub(super) fn iter(&self) -> std::slice::Iter<'_, PlacedLoad> {
        self.placed.iter()
    }

    /// Finds each load's element and its shape functions at time `t`.
    pub(super) fn place<K: BeamElement>(&mut self, geometry: &[ElementGeometry], t: f64) {
        let last = geometry.len() - 1;
        for load in &mut self.placed {
            let (e, xi) = match load.spec.at {
                LoadPlace::Tip => (last, 1.0),
                LoadPlace::At(x) => {
                    let e = geometry
                        .iter()
                        .position(|g| x <= g.x_a + g.l)
                        .unwrap_or(last);
                    let g = &geometry[e];
                    (e, ((x - g.x_a) / g.l).clamp(0.0, 1.0))
                }
            };
            load.element = e;
            load.xi = xi;
            K::shape_functions(xi, geometry[e].l, &mut load.n, &mut load.n_x);
            load.factor = load.input.unwrap_or_else(|| load.spec.factor(t));
        }
    }

    /// Whether every load is the same at all times.
    pub(super) fn constant(&self) -> bool {
        self.placed.iter().all(PlacedLoad::is_constant)
    }

    /// Sets the scale of the `[[load]]` table `table` from outside (`None`:
    /// its profile's again); whether the table exists. The loads are
    /// placed again by the caller.
    pub(super) fn set_scale(&mut self, table: usize, scale: Option<f64>) -> bool {
        let Some(load) = self.placed.iter_mut().find(|l| l.table == Some(table)) else {
            return false;
        };
        load.input = scale;
        true
    }

    /// Adds the state-independent generalized forces into `load` (global)
    /// and, for a linear model, a follower force's stiffness into
    /// `stiffness`.
    pub(super) fn assemble<K: BeamElement>(
        &mut self,
        mesh: &Mesh,
        load: &mut [f64],
        stiffness: &mut BandedMatrix,
    ) {
        for placed in &self.placed {
            let dofs = mesh.dofs(placed.element);
            self.f_e.fill(0.0);
            placed.add_constant(&self.layout, !K::NONLINEAR, &mut self.f_e);
            for (i, d) in dofs.iter().enumerate() {
                if let Some(g) = d {
                    load[*g] += self.f_e[i];
                }
            }
            if !K::NONLINEAR && placed.spec.follower {
                self.k_e.fill(0.0);
                placed.add_linear_stiffness(&self.layout, &mut self.k_e);
                stiffness.add_block(dofs, &self.k_e);
            }
        }
    }

    /// A nonlinear model's state-dependent load terms at `q`: `−factor·Q(q)`
    /// into `r` and, with a tangent `(matrix, c)`, `−c·factor·∂Q/∂q` into
    /// the matrix (global).
    pub(super) fn add_nonlinear(
        &mut self,
        mesh: &Mesh,
        q: &[f64],
        r: &mut [f64],
        tangent: &mut Option<(&mut BandedMatrix, f64)>,
    ) {
        for placed in &self.placed {
            if !placed.state_dependent(&self.layout) {
                continue;
            }
            let dofs = mesh.dofs(placed.element);
            for (i, d) in dofs.iter().enumerate() {
                self.q_e[i] = d.map_or(0.0, |g| q[g]);
            }
            self.r_e.fill(0.0);
            self.k_e.fill(0.0);
            let k = tangent.is_some().then_some(&mut self.k_e[..]);
            placed.add_nonlinear(&self.layout, self.factor, &self.q_e, &mut self.r_e, k);
            if let Some((matrix, factor)) = tangent.as_mut() {
                matrix.add_scaled_block(dofs, *factor, &self.k_e);
            }
            for (i, d) in dofs.iter().enumerate() {
                if let Some(g) = d {
                    r[*g] += self.r_e[i];
                }
            }
        }
    }

    /// Takes the loads on the first element out of its residual `r_e` at
    /// its unknowns `q_e` (local): the internal forces at the root balance
    /// them too.
    pub(super) fn remove_at_root<K: BeamElement>(&mut self, q_e: &[f64], r_e: &mut [f64]) {
        let n = q_e.len();
        for load in self.placed.iter().filter(|l| l.element == 0) {
            self.f_e.fill(0.0);
            load.add_constant(&self.layout, !K::NONLINEAR, &mut self.f_e);
            for (r, f) in r_e.iter_mut().zip(&self.f_e) {
                *r -= f;
            }
            if K::NONLINEAR {
                load.add_nonlinear(&self.layout, self.factor, q_e, r_e, None);
            } else if load.spec.follower {
                self.k_e.fill(0.0);
                load.add_linear_stiffness(&self.layout, &mut self.k_e);
                for i in 0..n {
                    r_e[i] += (0..n).map(|j| self.k_e[i * n + j] * q_e[j]).sum::<f64>();
                }
            }
        }
    }

    /// A dead load's place p (joint components) at `q` and its force and
    /// moment at the current factor.
    pub(super) fn at(
        &self,
        load: &PlacedLoad,
        geometry: &[ElementGeometry],
        mesh: &Mesh,
        q: &[f64],
    ) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let e = load.element;
        let x = geometry[e].x_a + geometry[e].l * load.xi;
        let factor = load.factor * self.factor;
        let mut p = [x, 0.0, 0.0];
        for (j, d) in mesh.dofs(e).iter().enumerate() {
            if let (Some(g), Some(k)) = (d, self.layout.components[j]) {
                p[k] += load.n[j] * q[*g];
            }
        }
        (
            p,
            load.spec.force.map(|c| c * factor),
            load.spec.moment.map(|c| c * factor),
        )
    }
}

/// Where the fields of a variant's local unknowns are: for a planar
/// variant which unknowns interpolate u and the lateral field s, the joint
/// component of s and the normal axis with the sign of its rotation; for
/// every variant the joint component each unknown displaces (`None` for
/// the twist) and the point quantity of `a = (1 + u', v', w', φ)` it
/// interpolates (the spatial loads, [`frame::FrameRates`]).
#[derive(Clone, Debug)]
pub(super) struct Layout {
    pub(super) axial: Vec<bool>,
    pub(super) lateral: Vec<bool>,
    lateral_component: usize,
    pub(super) normal: usize,
    pub(super) sign: f64,
    pub(super) components: Vec<Option<usize>>,
    /// The index into `a` of each local unknown.
    point: Vec<usize>,
    spatial: bool,
}

impl Layout {
    pub(super) fn of<K: BeamElement>() -> Self {
        let s = K::LATERAL[0];
        let per_node = K::DOFS.len();
        let field = |j: usize| K::DOFS[j % per_node].field;
        let (normal, sign) = match s.bending_axis() {
            Some(Axis::Y) => (1, -1.0),
            _ => (2, 1.0),
        };
        Layout {
            axial: (0..K::NDOF).map(|j| field(j) == Field::U).collect(),
            lateral: (0..K::NDOF).map(|j| field(j) == s).collect(),
            lateral_component: s.component().unwrap_or(1),
            normal,
            sign,
            components: (0..K::NDOF).map(|j| field(j).component()).collect(),
            point: (0..K::NDOF)
                .map(|j| field(j).component().unwrap_or(3))
                .collect(),
            spatial: K::FIELDS.is_spatial(),
        }
    }
}

impl PlacedLoad {
    /// Whether its scale is the same at all times: a constant profile and
    /// no scale set from outside (which may change between any two steps).
    pub(super) fn is_constant(&self) -> bool {
        self.input.is_none() && self.spec.is_constant()
    }

    /// `a = 1 + u'`, `b = s'` at the place, from the element's unknowns.
    fn tangent(&self, layout: &Layout, q_e: &[f64]) -> (f64, f64) {
        let (mut a, mut b) = (1.0, 0.0);
        for (j, q) in q_e.iter().enumerate() {
            if layout.axial[j] {
                a += self.n_x[j] * q;
            } else if layout.lateral[j] {
                b += self.n_x[j] * q;
            }
        }
        (a, b)
    }

    /// The state-independent generalized force (joint frame) into `f`
    /// (local): the dead force, and for a linear model the moment on s' and
    /// a follower force's constant part.
    pub(super) fn add_constant(&self, layout: &Layout, linear: bool, f: &mut [f64]) {
        let c = self.factor;
        let force = self.spec.force;
        if !self.spec.follower || linear {
            for (j, out) in f.iter_mut().enumerate() {
                if let Some(k) = layout.components[j] {
                    *out += c * force[k] * self.n[j];
                }
            }
        }
        if linear && layout.spatial {
            // About the straight state: the follower force's constant part
            // (Λ = I) and the moments on the virtual rotations there.
            self.add_spatial(layout, None, c, f, None, false);
            return;
        }
        if linear {
            let m = layout.sign * self.spec.moment[layout.normal];
            for (j, out) in f.iter_mut().enumerate() {
                if layout.lateral[j] {
                    *out += c * m * self.n_x[j];
                }
            }
        }
    }

    /// For a linear model: the follower force's first-order part
    /// `−(dF/dψ)(0)·N_j ∂ψ/∂q_k`, a load stiffness (row-major, local).
    pub(super) fn add_linear_stiffness(&self, layout: &Layout, k: &mut [f64]) {
        if !self.spec.follower {
            return;
        }
        let n = self.n.len();
        if layout.spatial {
            self.add_spatial(layout, None, -self.factor, &mut [], Some(k), false);
            return;
        }
        let (ft, fs) = (
            self.spec.force[0],
            self.spec.force[layout.lateral_component],
        );
        let g = [-fs, ft];
        for j in 0..n {
            let gj = g[usize::from(!layout.axial[j])] * self.n[j];
            for kk in 0..n {
                if layout.lateral[kk] {
                    k[j * n + kk] -= self.factor * gj * self.n_x[kk];
                }
            }
        }
    }

    /// The state-dependent generalized force of a nonlinear model: adds
    /// `−factor·Q(q)` into `r` and `−factor·∂Q/∂q` into `k` (local,
    /// row-major) for the moment and a follower force.
    pub(super) fn add_nonlinear(
        &self,
        layout: &Layout,
        factor: f64,
        q_e: &[f64],
        r: &mut [f64],
        k: Option<&mut [f64]>,
    ) {
        let n = q_e.len();
        if layout.spatial {
            self.add_spatial(layout, Some(q_e), -factor * self.factor, r, k, true);
            return;
        }
        let (a, b) = self.tangent(layout, q_e);
        let d = a * a + b * b;
        // ∂a/∂q_j, ∂b/∂q_j, and ∂ψ/∂q_j from ψ_a = −b/d, ψ_b = a/d (no
        // allocation: evaluated where needed).
        let da = |j: usize| if layout.axial[j] { self.n_x[j] } else { 0.0 };
        let db = |j: usize| if layout.lateral[j] { self.n_x[j] } else { 0.0 };
        let dpsi = |j: usize| (a * db(j) - b * da(j)) / d;
        let c = factor * self.factor;
        let m = layout.sign * self.spec.moment[layout.normal];
        let follower = self.spec.follower;
        let psi = b.atan2(a);
        let (ft, fs) = (
            self.spec.force[0],
            self.spec.force[layout.lateral_component],
        );
        let (cos, sin) = (psi.cos(), psi.sin());
        let f_plane = [ft * cos - fs * sin, ft * sin + fs * cos];
        let g_plane = [-ft * sin - fs * cos, ft * cos - fs * sin];
        for j in 0..n {
            r[j] -= c * m * dpsi(j);
            if follower {
                r[j] -= c * f_plane[usize::from(!layout.axial[j])] * self.n[j];
            }
        }
        let Some(k) = k else { return };
        let d2 = d * d;
        let (aa, bb, ab) = (2.0 * a * b / d2, -2.0 * a * b / d2, (b * b - a * a) / d2);
        for j in 0..n {
            for kk in 0..n {
                let hessian = aa * da(j) * da(kk)
                    + bb * db(j) * db(kk)
                    + ab * (da(j) * db(kk) + db(j) * da(kk));
                let mut value = -c * m * hessian;
                if follower {
                    value -= c * g_plane[usize::from(!layout.axial[j])] * self.n[j] * dpsi(kk);
                }
                k[j * n + kk] += value;
            }
        }
    }

    /// Whether its work depends on the state in a nonlinear model.
    pub(super) fn state_dependent(&self, layout: &Layout) -> bool {
        if layout.spatial {
            return self.spec.follower || self.spec.moment.iter().any(|m| *m != 0.0);
        }
        self.spec.follower || self.spec.moment[layout.normal] != 0.0
    }

    /// The spatial fields' moment and follower-force work at the element
    /// unknowns `q_e` (`None`: the straight state), without the load's
    /// factor: adds `scale·Q` into `r` (unless empty) and, if given,
    /// `scale·∂Q/∂q` (row-major) into `k`, both local.
    ///
    /// With `a = (1 + u', v', w', φ)` at the place, `Λ(a)` the section frame
    /// and `g_i` its virtual rotations ([`FrameRates`]), a moment m does
    /// the virtual work `m·Σ g_i δa_i` (m = M dead, in joint components, or
    /// `Λ M` follower, from section components) and a follower force `Λ F`
    /// the work `ΛF·δp`. Neither is conservative in 3-D: the tangent is not
    /// symmetric. Without `geometric` (a linear model about the straight
    /// state) the tangent keeps only the turning of the follower load with
    /// the section, `∂Λ/∂a_l`, as the planar linear models do.
    fn add_spatial(
        &self,
        layout: &Layout,
        q_e: Option<&[f64]>,
        scale: f64,
        r: &mut [f64],
        k: Option<&mut [f64]>,
        geometric: bool,
    ) {
        let n = self.n.len();
        // β_j: the shape function that carries unknown j into a_{point[j]}.
        let beta = |j: usize| {
            if layout.point[j] < 3 {
                self.n_x[j]
            } else {
                self.n[j]
            }
        };
        let mut a = [1.0, 0.0, 0.0, 0.0];
        for (j, q) in q_e.into_iter().flatten().enumerate() {
            a[layout.point[j]] += beta(j) * q;
        }
        let rates = FrameRates::at(a);
        let apply = |m: &[[f64; 3]; 3], v: &[f64; 3]| -> [f64; 3] {
            std::array::from_fn(|r| (0..3).map(|c| m[r][c] * v[c]).sum())
        };
        let dot = |x: &[f64; 3], y: &[f64; 3]| (0..3).map(|c| x[c] * y[c]).sum::<f64>();
        let follower = self.spec.follower;
        let moment = if follower {
            apply(&rates.frame, &self.spec.moment)
        } else {
            self.spec.moment
        };
        // The moment's conjugate of each a_i, and the follower force.
        let p: [f64; VARIABLES] = std::array::from_fn(|i| dot(&moment, &rates.spin[i]));
        let force = if follower {
            apply(&rates.frame, &self.spec.force)
        } else {
            [0.0; 3]
        };
        for (j, r) in r.iter_mut().enumerate() {
            let mut q = p[layout.point[j]] * beta(j);
            if let Some(c) = layout.components[j] {
                q += force[c] * self.n[j];
            }
            *r += scale * q;
        }
        let Some(k) = k else { return };
        // ∂p_i/∂a_l and ∂force/∂a_l.
        let mut dp = [[0.0; VARIABLES]; VARIABLES];
        let mut dforce = [[0.0; 3]; VARIABLES];
        for l in 0..VARIABLES {
            if follower {
                let turned = apply(&rates.frame_rate[l], &self.spec.moment);
                for i in 0..VARIABLES {
                    dp[i][l] += dot(&turned, &rates.spin[i]);
                }
                dforce[l] = apply(&rates.frame_rate[l], &self.spec.force);
            }
            if geometric {
                for i in 0..VARIABLES {
                    dp[i][l] += dot(&moment, &rates.spin_rate[i][l]);
                }
            }
        }
        for j in 0..n {
            for m in 0..n {
                let l = layout.point[m];
                let mut value = dp[layout.point[j]][l] * beta(j);
                if let Some(c) = layout.components[j] {
                    value += dforce[l][c] * self.n[j];
                }
                k[j * n + m] += scale * value * beta(m);
            }
        }
    }
}

// The tangents of the spatial loads, on a spatial variant.
#[cfg(all(test, feature = "spatial"))]
mod tests {
    use super::*;
    use flexbeam_generated::XyzCubicAxialSmallStrainO4 as K;

    /// The spatial generalized forces' tangent equals central differences,
    /// for each kind of load alone.
    #[test]
    fn spatial_tangents_equal_differences() {
        let layout = Layout::of::<K>();
        let n = K::NDOF;
        let pseudo = |k: usize| ((k as f64 * 0.7123).sin() * 43758.5453).fract();
        let base = PlacedLoad {
            spec: LoadSpec::tip(&Default::default()),
            element: 0,
            xi: 1.0,
            n: (0..n).map(pseudo).collect(),
            n_x: (0..n).map(|k| pseudo(k + 50)).collect(),
            factor: 1.0,
            table: None,
            input: None,
        };
        let q: Vec<f64> = (0..n).map(|k| 0.2 * pseudo(k + 100)).collect();
        for (moment, force, follower) in [
            ([0.3, -0.5, 0.7], [0.0; 3], false),
            ([0.3, -0.5, 0.7], [0.0; 3], true),
            ([0.0; 3], [0.2, -0.4, 0.6], true),
        ] {
            let mut load = base.clone();
            load.spec.moment = moment;
            load.spec.force = force;
            load.spec.follower = follower;
            let mut dq = vec![0.0; n * n];
            load.add_spatial(&layout, Some(&q), 1.0, &mut [], Some(&mut dq), true);
            let h = 1e-6;
            let mut worst: f64 = 0.0;
            for m in 0..n {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[m] += h;
                qm[m] -= h;
                let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
                load.add_spatial(&layout, Some(&qp), 1.0, &mut fp, None, true);
                load.add_spatial(&layout, Some(&qm), 1.0, &mut fm, None, true);
                for j in 0..n {
                    let d = (fp[j] - fm[j]) / (2.0 * h);
                    worst = worst.max((d - dq[j * n + m]).abs());
                }
            }
            assert!(worst < 1e-8, "{moment:?} {force:?} {follower}: {worst}");
        }
    }
}
