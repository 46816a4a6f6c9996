//! [`Bvh`]: a bounding-volume hierarchy over the facets of a mesh, built by
//! obvhs's PLOC builder (Meister & Bittner, *Parallel locally-ordered
//! clustering for bounding volume hierarchy construction*, IEEE TVCG 2018),
//! with reinsertion and leaf collapsing.
//!
//! obvhs works in `f32`. Each facet's box is rounded outward to `f32`, so every
//! node box contains its `f64` facets and box distances are true lower bounds.
//! The facets are copied in leaf order (obvhs's primitive-index remap is
//! applied once, here) with their original indices, so a leaf's facets lie
//! together in memory and no remap reaches the API.

use glam::{DVec3, Vec3A};
use obvhs::BvhBuildParams;
use obvhs::aabb::Aabb as Box32;
use obvhs::bvh2::Bvh2;
use obvhs::bvh2::node::Bvh2Node;
use rayon::prelude::*;
use surface_core::{Aabb, Mesh};

use crate::BuildError;
use crate::triangle::Sides;
use crate::wide::{MAX_LEAF, Wide};

/// Items per parallel task in builds and batches (fixed, so results never
/// depend on the thread count).
pub(crate) const CHUNK: usize = 1024;

/// A facet stored in leaf order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LeafFacet {
    /// Its three corners, in the facet's order.
    pub corners: [DVec3; 3],
    /// `Sides::of(corners)`, for closest points.
    pub sides: Sides,
    /// Its index in the mesh.
    pub facet: u32,
}

/// An AABB tree over the facets of a [`Mesh`]: closest points
/// ([`Bvh::closest_point`]), rays ([`Bvh::first_hit`]) and exact winding
/// numbers ([`Bvh::winding_number_exact`]).
///
/// It owns a copy of the facets, so it does not borrow the mesh; rebuild it
/// after the mesh changes.
#[derive(Clone)]
pub struct Bvh {
    /// obvhs's tree. `nodes[0]` is the root; an inner node's children are at
    /// `first_index` and `first_index + 1`; a leaf (`prim_count > 0`) covers
    /// `facets[first_index .. first_index + prim_count]` (already remapped).
    /// Leaves are numbered depth first, left child first, so the facets of
    /// every subtree are contiguous and a subtree's first facet is that of
    /// its leftmost leaf. Every node box contains its facets' `f64` corners
    /// and its children's boxes. Empty when the mesh has no facets.
    tree: Bvh2,
    /// The same tree collapsed to four children per node, for closest
    /// points; its leaves are `tree`'s leaves.
    wide: Wide,
    /// The facets in leaf order; their `facet` fields are a permutation of
    /// `0..facet_count`.
    facets: Vec<LeafFacet>,
    /// The number of nodes on the longest root-to-leaf path (0 when empty).
    depth: usize,
    /// The largest absolute corner coordinate: the scale of rounding errors.
    magnitude: f64,
    /// The `f64` box of all corners, `None` when there are no facets.
    bounds: Option<Aabb>,
}

impl std::fmt::Debug for Bvh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Bvh")
            .field("facets", &self.facets.len())
            .field("nodes", &self.tree.nodes.len())
            .field("depth", &self.depth)
            .finish_non_exhaustive()
    }
}

/// The largest `f32` not above `x`.
fn f32_down(x: f64) -> f32 {
    let y = x as f32;
    if f64::from(y) > x { next_toward_neg(y) } else { y }
}

/// The smallest `f32` not below `x`.
pub(crate) fn f32_up(x: f64) -> f32 {
    let y = x as f32;
    if f64::from(y) < x { -next_toward_neg(-y) } else { y }
}

/// The next `f32` toward −∞ (finite input).
fn next_toward_neg(y: f32) -> f32 {
    if y == 0.0 {
        -f32::from_bits(1)
    } else if y > 0.0 {
        f32::from_bits(y.to_bits() - 1)
    } else {
        f32::from_bits(y.to_bits() + 1)
    }
}

/// The `f32` box of a facet, rounded outward.
fn outward_box(c: &[DVec3; 3]) -> Box32 {
    let lo = c[0].min(c[1]).min(c[2]);
    let hi = c[0].max(c[1]).max(c[2]);
    Box32::new(
        Vec3A::new(f32_down(lo.x), f32_down(lo.y), f32_down(lo.z)),
        Vec3A::new(f32_up(hi.x), f32_up(hi.y), f32_up(hi.z)),
    )
}

impl Bvh {
    /// Builds the tree over the facets of `mesh`.
    ///
    /// # Errors
    /// [`BuildError::OutOfF32Range`] when a coordinate does not fit an `f32`
    /// box (beyond ±3.4 × 10³⁸).
    pub fn new(mesh: &Mesh) -> Result<Self, BuildError> {
        let positions = mesh.positions();
        // Corners are looked up where needed rather than copied out once:
        // a copy would be 72 bytes per facet to allocate and fault in.
        let corners = |f: usize| mesh.facets()[f].map(|v| positions[v as usize]);
        let limit = f64::from(f32::MAX);
        if let Some(vertex) = positions.iter().position(|p| p.abs().max_element() > limit) {
            return Err(BuildError::OutOfF32Range { vertex });
        }
        let boxes: Vec<Box32> = (0..mesh.facets().len())
            .into_par_iter()
            .with_min_len(CHUNK)
            .map(|f| outward_box(&corners(f)))
            .collect();
        let tree = if boxes.is_empty() {
            Bvh2::default()
        } else {
            // obvhs's quickest preset without its reinsertion pass: at ico8
            // (1.3M facets) the build takes 0.27 s against 0.32 s with it
            // (0.46-0.70 s with `fast_build`), and 100k signed queries near
            // the surface take the same time with the same answers.
            let mut params = BvhBuildParams::very_fast_build();
            params.reinsertion_batch_ratio = 0.0;
            params.max_prims_per_leaf = MAX_LEAF;
            params.collapse_traversal_cost = 1.0;
            let mut core_time = std::time::Duration::ZERO;
            obvhs::bvh2::builder::build_bvh2(&boxes, params, &mut core_time)
        };
        drop(boxes);
        let mut tree = tree;
        depth_first_leaves(&mut tree);
        let facets: Vec<LeafFacet> = tree
            .primitive_indices
            .par_iter()
            .with_min_len(CHUNK)
            .map(|&i| {
                let corners = corners(i as usize);
                LeafFacet {
                    corners,
                    sides: Sides::of(corners),
                    facet: i,
                }
            })
            .collect();
        let bounds = if mesh.facets().is_empty() {
            None
        } else {
            Aabb::of_points(positions)
        };
        let magnitude = bounds.map_or(0.0, |b| b.min.abs().max(b.max.abs()).max_element());
        let pad = pad_for(magnitude, bounds);
        tree.nodes.par_iter_mut().with_min_len(CHUNK).for_each(|n| {
            let lo = DVec3::from(n.min) - pad;
            let hi = DVec3::from(n.max) + pad;
            n.min = glam::Vec3::new(f32_down(lo.x), f32_down(lo.y), f32_down(lo.z));
            n.max = glam::Vec3::new(f32_up(hi.x), f32_up(hi.y), f32_up(hi.z));
        });
        let wide = Wide::new(&tree.nodes);
        let mut bvh = Self {
            depth: 0,
            wide,
            tree,
            facets,
            magnitude,
            bounds,
        };
        bvh.depth = bvh.measure_depth();
        debug_assert_eq!(bvh.validate(), Ok(()));
        Ok(bvh)
    }

    fn measure_depth(&self) -> usize {
        if self.tree.nodes.is_empty() {
            return 0;
        }
        let mut deepest = 0;
        let mut stack = vec![(0u32, 1usize)];
        while let Some((n, d)) = stack.pop() {
            deepest = deepest.max(d);
            let node = &self.tree.nodes[n as usize];
            if !node.is_leaf() {
                stack.push((node.first_index, d + 1));
                stack.push((node.first_index + 1, d + 1));
            }
        }
        deepest
    }

    /// The number of facets (that of the mesh it was built from).
    #[must_use]
    pub fn facet_count(&self) -> usize {
        self.facets.len()
    }

    /// The number of tree nodes, inner and leaves.
    #[must_use]
    pub fn node_count(&self) -> usize {
        self.tree.nodes.len()
    }

    /// The number of nodes on the longest root-to-leaf path (0 when empty).
    #[must_use]
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// The `f64` bounding box of the facets, `None` when there are none.
    #[must_use]
    pub fn bounding_box(&self) -> Option<Aabb> {
        self.bounds
    }

    /// The largest absolute corner coordinate (0 when empty).
    pub(crate) fn magnitude(&self) -> f64 {
        self.magnitude
    }

    pub(crate) fn nodes(&self) -> &[Bvh2Node] {
        &self.tree.nodes
    }

    pub(crate) fn wide(&self) -> &Wide {
        &self.wide
    }

    #[cfg(test)]
    pub(crate) fn wide_mut(&mut self) -> &mut Wide {
        &mut self.wide
    }

    pub(crate) fn obvhs(&self) -> &Bvh2 {
        &self.tree
    }

    pub(crate) fn leaf_facets(&self) -> &[LeafFacet] {
        &self.facets
    }

    /// Checks the invariants documented on the fields.
    ///
    /// # Errors
    /// A message naming the first broken invariant.
    pub fn validate(&self) -> Result<(), String> {
        let nodes = &self.tree.nodes;
        let n = self.facets.len();
        if n == 0 {
            return if nodes.is_empty() && self.depth == 0 && self.bounds.is_none() {
                Ok(())
            } else {
                Err("an empty tree has nodes, depth or bounds".into())
            };
        }
        let mut seen = vec![false; n];
        for f in &self.facets {
            let i = f.facet as usize;
            if i >= n || std::mem::replace(&mut seen[i], true) {
                return Err(format!("facet {i} is out of range or stored twice"));
            }
        }
        let mut covered = 0usize;
        let mut deepest = 0;
        let mut stack = vec![(0usize, 1usize)];
        while let Some((i, d)) = stack.pop() {
            deepest = deepest.max(d);
            let node = nodes.get(i).ok_or(format!("node {i} does not exist"))?;
            let (lo, hi) = (DVec3::from(node.min), DVec3::from(node.max));
            let inside = |p: DVec3| p.cmpge(lo).all() && p.cmple(hi).all();
            if node.is_leaf() {
                let range = node.first_index as usize..(node.first_index + node.prim_count) as usize;
                let leaf = self
                    .facets
                    .get(range)
                    .ok_or(format!("leaf {i} is out of range"))?;
                if let Some(f) = leaf.iter().find(|f| !f.corners.iter().all(|&c| inside(c))) {
                    return Err(format!("leaf {i}: facet {} sticks out of its box", f.facet));
                }
                covered += leaf.len();
            } else {
                for child in [node.first_index as usize, node.first_index as usize + 1] {
                    let c = nodes
                        .get(child)
                        .ok_or(format!("node {i}: child {child} does not exist"))?;
                    if !(inside(DVec3::from(c.min)) && inside(DVec3::from(c.max))) {
                        return Err(format!("node {child} is not inside its parent {i}"));
                    }
                    stack.push((child, d + 1));
                }
            }
        }
        if covered != n {
            return Err(format!("leaves cover {covered} facets of {n}"));
        }
        let mut next = 0u32;
        let mut stack = vec![0u32];
        while let Some(i) = stack.pop() {
            let node = &nodes[i as usize];
            if node.is_leaf() {
                if node.first_index != next {
                    return Err(format!("leaf {i} is not numbered depth first"));
                }
                next += node.prim_count;
            } else {
                stack.push(node.first_index + 1);
                stack.push(node.first_index);
            }
        }
        if deepest != self.depth {
            return Err(format!("depth is {} but the tree is {deepest} deep", self.depth));
        }
        self.wide.validate(nodes, &self.facets)
    }
}

/// Renumbers the leaves' facet ranges depth first, left child first (the
/// invariant on `Bvh::tree`), and `primitive_indices` with them.
fn depth_first_leaves(tree: &mut Bvh2) {
    if tree.nodes.is_empty() {
        return;
    }
    let mut order = Vec::with_capacity(tree.primitive_indices.len());
    let mut stack = vec![0u32];
    while let Some(i) = stack.pop() {
        let n = tree.nodes[i as usize];
        if n.is_leaf() {
            let start = n.first_index as usize;
            tree.nodes[i as usize].first_index = order.len() as u32;
            order.extend_from_slice(&tree.primitive_indices[start..start + n.prim_count as usize]);
        } else {
            stack.push(n.first_index + 1);
            stack.push(n.first_index);
        }
    }
    tree.primitive_indices = order;
}

/// `2⁻²⁰ × (coordinate magnitude + box diagonal)`: the padding of every node
/// box, larger than any rounding error of an `f32` slab test of a ray clipped
/// to the mesh box (see `ray`).
fn pad_for(magnitude: f64, bounds: Option<Aabb>) -> f64 {
    (magnitude + bounds.map_or(0.0, |b| b.diagonal())) / 1_048_576.0
}

/// The node-box padding of `bvh` (see `pad_for`).
pub(crate) fn ray_pad(bvh: &Bvh) -> f64 {
    pad_for(bvh.magnitude, bvh.bounds)
}

/// The corners (min, max) of a node box, in `f64` (exact).
pub(crate) fn box_of(node: &Bvh2Node) -> (DVec3, DVec3) {
    (DVec3::from(node.min), DVec3::from(node.max))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outward_rounding_contains_the_f64_value() {
        for x in [0.1f64, -0.1, 1e-30, -1e-30, 3.0, 1.0 / 3.0, -7.123456789e12, 0.0] {
            assert!(f64::from(f32_down(x)) <= x && f64::from(f32_up(x)) >= x, "{x}");
            assert!(
                f64::from(f32_up(x)) - f64::from(f32_down(x))
                    <= 2.0 * f64::from(f32::EPSILON) * x.abs().max(1e-40)
            );
        }
        assert_eq!(f32_down(1.0), 1.0);
        assert_eq!(f32_up(-2.0), -2.0);
    }
}
