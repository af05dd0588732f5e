//! Segments and elements: the global numbering of the unknowns, and the
//! geometry and speeds of every element at time t (FORMULATION.md section 5).
//!
//! Segment k spans `[X_k, X_k + l_k(t)]`, `X_1 = 0`, `X_{k+1} = X_k + l_k`,
//! divided into `n_k` equal elements that move with the length profile; its
//! material slides with `V_k = Σ_{j≤k} l̇_j`. Adjacent segments share the
//! interface node's unknowns that the variant marks [`Dof::shared`] (each
//! side keeps the axial slope `u_x` of the cubic-axial element: the axial
//! strain jumps where EA does). The joint clamps node 0: the unknowns marked
//! [`Dof::clamped`] (not `u_x`, the root's axial strain). What an unknown is
//! comes from the generated [`Dof`]s; this module reads no names and does no
//! mechanics.
//!
//! The root is at x = 0, unless [`Mesh::slide_root`] makes it slide along
//! the joint's x axis (`X_1(t)`, a carriage on a prismatic joint): then the
//! whole beam slides with it and every speed above gains `Ẋ_1`.

use crate::model::SegmentSpec;
use crate::motion::MotionProfile;
use flexbeam_generated::{Dof, Field, Flow};

/// Geometry and rates of one element at a time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ElementGeometry {
    /// Element length l, m.
    pub l: f64,
    /// Place of its first node x_a, m.
    pub x_a: f64,
    /// Rates (all zero for a fixed beam).
    pub flow: Flow,
}

/// The mesh of a beam: which global unknown each element unknown is.
#[derive(Clone, Debug)]
pub struct Mesh {
    node_dofs: Vec<Dof>,
    segments: Vec<SegmentSpec>,
    /// (segment, index within the segment) of each element.
    elements: Vec<(usize, usize)>,
    /// Global index of each element unknown, `None` where clamped.
    dof_map: Vec<Vec<Option<usize>>>,
    unknowns: usize,
    bandwidth: usize,
    /// Place of the root `X_1(t)` when it slides (`None`: fixed at x = 0).
    root: Option<MotionProfile>,
}

impl Mesh {
    /// Numbers the unknowns of `segments` for elements whose nodes carry
    /// `node_dofs` (the variant's `DOFS`).
    ///
    /// # Panics
    /// If there are no segments or a segment has no elements (the scene
    /// validation refuses both).
    pub fn new(node_dofs: &[Dof], segments: &[SegmentSpec]) -> Mesh {
        assert!(!segments.is_empty(), "a beam has at least one segment");
        let mut elements = Vec::new();
        for (k, s) in segments.iter().enumerate() {
            assert!(s.elements > 0, "segment {k} has no elements");
            elements.extend((0..s.elements).map(|i| (k, i)));
        }
        let nodes = elements.len() + 1;
        // Interface nodes: the last node of every segment but the last.
        let mut interface = vec![false; nodes];
        let mut node = 0;
        for s in &segments[..segments.len() - 1] {
            node += s.elements;
            interface[node] = true;
        }
        // Global index of (node, dof) seen from the element on its left
        // (`left == true`) or right.
        let mut index_left = vec![vec![None; node_dofs.len()]; nodes];
        let mut index_right = vec![vec![None; node_dofs.len()]; nodes];
        let mut next = 0;
        for j in 0..nodes {
            for (d, dof) in node_dofs.iter().enumerate() {
                if j == 0 && dof.clamped {
                    continue;
                }
                index_left[j][d] = Some(next);
                // An unknown the segments do not share: one on each side.
                if interface[j] && !dof.shared {
                    next += 1;
                }
                index_right[j][d] = Some(next);
                next += 1;
            }
        }
        let mut dof_map = Vec::with_capacity(elements.len());
        let mut bandwidth = 0;
        for e in 0..elements.len() {
            let mut map: Vec<Option<usize>> = index_right[e].clone();
            map.extend(index_left[e + 1].iter().copied());
            let used: Vec<usize> = map.iter().flatten().copied().collect();
            if let (Some(lo), Some(hi)) = (used.iter().min(), used.iter().max()) {
                bandwidth = bandwidth.max(hi - lo);
            }
            dof_map.push(map);
        }
        Mesh {
            node_dofs: node_dofs.to_vec(),
            segments: segments.to_vec(),
            elements,
            dof_map,
            unknowns: next,
            bandwidth,
            root: None,
        }
    }

    /// Makes the root slide along the joint's x axis to `X_1(t) = place(t)`
    /// (`None`: back to x = 0). The clamp moves with it, and so does the
    /// beam: with constant lengths every node moves with the material, and
    /// nothing flows through an element's ends.
    pub fn slide_root(&mut self, place: Option<MotionProfile>) {
        self.root = place;
    }

    /// Whether the root slides ([`Mesh::slide_root`]).
    pub fn root_slides(&self) -> bool {
        self.root.is_some()
    }

    /// Number of global unknowns.
    pub fn unknowns(&self) -> usize {
        self.unknowns
    }

    /// Largest distance between two coupled unknowns (kl = ku of the matrices).
    pub fn bandwidth(&self) -> usize {
        self.bandwidth
    }

    /// Number of elements.
    pub fn element_count(&self) -> usize {
        self.elements.len()
    }

    /// The segments.
    pub fn segments(&self) -> &[SegmentSpec] {
        &self.segments
    }

    /// Segment of element `e`.
    pub fn segment_of(&self, e: usize) -> usize {
        self.elements[e].0
    }

    /// Global unknowns of element `e` (`None` where clamped).
    pub fn dofs(&self, e: usize) -> &[Option<usize>] {
        &self.dof_map[e]
    }

    /// Index within an element of its first node's unknown of `field` and
    /// `derivative` (0 the value, 1 the slope); `None` if the variant has
    /// no such unknown.
    pub fn local_unknown(&self, field: Field, derivative: u8) -> Option<usize> {
        self.node_dofs
            .iter()
            .position(|d| d.field == field && d.derivative == derivative)
    }

    /// Global index of the tip node's unknown of `field` and `derivative`.
    pub fn tip_unknown(&self, field: Field, derivative: u8) -> Option<usize> {
        let d = self.local_unknown(field, derivative)?;
        self.dof_map.last()?[self.node_dofs.len() + d]
    }

    /// A name for every global unknown, `field[node]` after the variant's
    /// [`Dof::name`] (`v[3]`, `v_x[3]`, nodes from 0 at the root); an
    /// unknown that the segments do not share at an interface node is
    /// `u_x[4-]` on the element to its left and `u_x[4+]` on the right.
    pub fn unknown_names(&self) -> Vec<String> {
        let nd = self.node_dofs.len();
        let mut names = vec![String::new(); self.unknowns];
        for (e, map) in self.dof_map.iter().enumerate() {
            for (k, g) in map.iter().enumerate() {
                let Some(g) = *g else { continue };
                let (node, d) = (e + k / nd, k % nd);
                // The same node's unknown seen from the neighbouring element.
                let other = if k < nd {
                    e.checked_sub(1).and_then(|p| self.dof_map[p][nd + d])
                } else {
                    self.dof_map.get(e + 1).and_then(|m| m[d])
                };
                let side = match other {
                    Some(o) if o != g && k < nd => "+",
                    Some(o) if o != g => "-",
                    _ => "",
                };
                names[g] = format!("{}[{node}{side}]", self.node_dofs[d].name);
            }
        }
        names
    }

    /// Whether nothing moves along the axis: every segment has a constant
    /// length and the root does not slide. Then the element geometry is
    /// constant and every flow input zero.
    pub fn fixed_length(&self) -> bool {
        self.root.is_none() && self.segments.iter().all(|s| s.fixed_length())
    }

    /// Geometry and rates of every element at time `t`, into `out`.
    pub fn geometry(&self, t: f64, out: &mut Vec<ElementGeometry>) {
        out.clear();
        // Place, speed and acceleration of the segment's root X_k, and V_k.
        let root = self.root.as_ref().map(|p| p.sample(t)).unwrap_or_default();
        let (mut x, mut x_dot, mut x_ddot) = (root.value, root.rate, root.acceleration);
        for s in &self.segments {
            let len = s.length.sample(t);
            let n = s.elements as f64;
            let (l, l_dot, l_ddot) = (len.value / n, len.rate / n, len.acceleration / n);
            // The material of this segment slides with the speed of its tip.
            let (v, v_dot) = (x_dot + len.rate, x_ddot + len.acceleration);
            for i in 0..s.elements {
                let i = i as f64;
                out.push(ElementGeometry {
                    l,
                    x_a: x + i * l,
                    flow: Flow {
                        l_dot,
                        l_ddot,
                        x_a_dot: x_dot + i * l_dot,
                        x_a_ddot: x_ddot + i * l_ddot,
                        v,
                        v_dot,
                    },
                });
            }
            x += len.value;
            x_dot += len.rate;
            x_ddot += len.acceleration;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::MotionProfile;
    use flexbeam_generated::{
        BeamElement, Section, XyCubicAxialSecondOrderO2, XyPlainSecondOrderO2,
    };

    /// Per node [u, v, v_x].
    const PLAIN: &[Dof] = XyPlainSecondOrderO2::DOFS;
    /// Per node [u, u_x, v, v_x].
    const CUBIC_AXIAL: &[Dof] = XyCubicAxialSecondOrderO2::DOFS;

    fn segment(length: MotionProfile, elements: usize) -> SegmentSpec {
        SegmentSpec {
            length,
            elements,
            section: Section::default(),
            material: None,
        }
    }

    #[test]
    fn unknowns_are_node_major_with_the_root_clamped() {
        let m = Mesh::new(PLAIN, &[segment(MotionProfile::constant(2.0), 2)]);
        assert_eq!(m.unknowns(), 6);
        assert_eq!(m.dofs(0), &[None, None, None, Some(0), Some(1), Some(2)]);
        assert_eq!(
            m.dofs(1),
            &[Some(0), Some(1), Some(2), Some(3), Some(4), Some(5)]
        );
        assert_eq!(m.bandwidth(), 5);
        assert_eq!(m.tip_unknown(Field::V, 0), Some(4));
        assert_eq!(m.tip_unknown(Field::V, 1), Some(5));
        assert_eq!(m.tip_unknown(Field::W, 0), None);
    }

    #[test]
    fn axial_slope_is_not_shared_at_a_segment_interface() {
        let m = Mesh::new(
            CUBIC_AXIAL,
            &[
                segment(MotionProfile::constant(1.0), 1),
                segment(MotionProfile::constant(1.0), 1),
            ],
        );
        // The root keeps its u_x (index 0); node 1 is the interface: u, v,
        // v_x shared, u_x twice.
        assert_eq!(m.unknowns(), 10);
        assert_eq!(&m.dofs(0)[..4], &[None, Some(0), None, None]);
        assert_eq!(&m.dofs(0)[4..], &[Some(1), Some(2), Some(4), Some(5)]);
        assert_eq!(&m.dofs(1)[..4], &[Some(1), Some(3), Some(4), Some(5)]);
        assert_eq!(
            m.unknown_names(),
            [
                "u_x[0]", "u[1]", "u_x[1-]", "u_x[1+]", "v[1]", "v_x[1]", "u[2]", "u_x[2]", "v[2]",
                "v_x[2]"
            ]
        );
    }

    /// FORMULATION.md section 5: V_k = Σ_{j≤k} l̇_j, nodes move with the profiles.
    #[test]
    fn elements_follow_the_length_profiles() {
        let grow = MotionProfile::from_table(&[0.0, 10.0], &[1.0, 3.0]).unwrap();
        let m = Mesh::new(
            PLAIN,
            &[
                segment(MotionProfile::constant(2.0), 2),
                segment(grow.clone(), 2),
            ],
        );
        let mut g = Vec::new();
        m.geometry(5.0, &mut g);
        let s = grow.sample(5.0);
        assert_eq!(g.len(), 4);
        assert_eq!(g[0].flow, Flow::default());
        assert!((g[2].x_a - 2.0).abs() < 1e-15 && (g[3].x_a - (2.0 + s.value / 2.0)).abs() < 1e-15);
        assert!((g[3].flow.x_a_dot - s.rate / 2.0).abs() < 1e-15);
        assert!((g[3].flow.v - s.rate).abs() < 1e-15);
        assert!((g[3].flow.l_dot - s.rate / 2.0).abs() < 1e-15);
        assert!(!m.fixed_length());
    }

    /// Nothing flows through the element ends of a constant-length segment
    /// behind a varying one, nor anywhere in a beam whose root slides: every
    /// node moves with the material (ẋ_a = V, l̇ = 0).
    #[test]
    fn meshes_that_move_with_their_material() {
        let grow = MotionProfile::from_table(&[0.0, 10.0], &[1.0, 3.0]).unwrap();
        let mut m = Mesh::new(
            CUBIC_AXIAL,
            &[
                segment(grow.clone(), 2),
                segment(MotionProfile::constant(2.0), 3),
            ],
        );
        let mut g = Vec::new();
        m.geometry(4.0, &mut g);
        let s = grow.sample(4.0);
        for e in &g[2..] {
            assert_eq!(e.flow.x_a_dot, e.flow.v);
            assert_eq!(e.flow.x_a_ddot, e.flow.v_dot);
            assert_eq!((e.flow.l_dot, e.flow.l_ddot), (0.0, 0.0));
            assert_eq!(e.flow.v, s.rate);
        }
        let carriage = MotionProfile::from_table(&[0.0, 1.0, 3.0], &[0.0, 0.5, 0.2]).unwrap();
        m = Mesh::new(
            PLAIN,
            &[
                segment(MotionProfile::constant(1.0), 2),
                segment(MotionProfile::constant(2.0), 1),
            ],
        );
        assert!(m.fixed_length());
        m.slide_root(Some(carriage.clone()));
        assert!(m.root_slides() && !m.fixed_length());
        m.geometry(1.7, &mut g);
        let c = carriage.sample(1.7);
        assert_eq!(g[0].x_a, c.value);
        assert!((g[2].x_a - (c.value + 1.0)).abs() < 1e-15);
        for e in &g {
            assert_eq!((e.flow.x_a_dot, e.flow.v), (c.rate, c.rate));
            assert_eq!(
                (e.flow.x_a_ddot, e.flow.v_dot),
                (c.acceleration, c.acceleration)
            );
            assert_eq!((e.flow.l_dot, e.flow.l_ddot), (0.0, 0.0));
        }
    }
}
