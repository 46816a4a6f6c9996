//! Generalized winding numbers (Jacobson, Kavan & Sorkine-Hornung, *Robust
//! inside-outside segmentation using generalized winding numbers*, SIGGRAPH
//! 2013): exact, as the sum of signed solid angles (van Oosterom & Strackee
//! 1983), and fast, by the hierarchical dipole expansion of Barill, Dickson,
//! Schmidt, Levin & Jacobson, *Fast winding numbers for soups and clouds*
//! (SIGGRAPH 2018), to order 2 on the nodes of the [`Bvh`] (see `expansion`).
//!
//! A query at `q` uses a node's expansion when `|q − p̃| > β r`, descends
//! otherwise, and sums leaves exactly. The error falls as `β` grows (about
//! `β⁻³` at order 2).
//!
//! The fast traversal runs over its own copy of the tree's shape, laid out
//! for it: nodes in depth-first order (a node's first child right after it,
//! each node knowing where its subtree ends), so that a query walks the array
//! forward without a stack; subtrees of at most [`EXACT_LEAF`] facets are
//! leaves summed exactly when near; leaves of at most [`ALWAYS_EXACT`]
//! facets have no expansion at all (the exact sum costs about as much as
//! evaluating one); the far fields sit in a separate array, read only where
//! they are used. The near leaves' solid angles take the crate's own
//! branch-free `atan2` (`atan`, the same bits in AVX2 and in scalar code).
//!
//! Points far from the mesh (see the crate's `far`) sum solid angles and
//! evaluate far fields in scaled coordinates instead (`far` below), exactly
//! and fast alike, so that neither overflows and both tend to 0.

use std::f64::consts::PI;
use std::sync::Arc;

use glam::DVec3;
use rayon::prelude::*;
use surface_core::Mesh;

use crate::batch::for_each_packet;
use crate::expansion::{Expansion, FarField};
use crate::far::{is_far, solid_angle_far};
use crate::tree::{CHUNK, box_of};
use crate::triangle::solid_angle_fast;
use crate::{BuildError, Bvh, QueryError, solid_angle};

mod far;

/// How winding numbers are computed: exactly, or fast with accuracy `β`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindingAccuracy {
    /// `None`: the exact sum over all facets. `Some(β)`: Barill et al.'s
    /// expansion for nodes farther than `β` radii; finite and `≥ 1`.
    beta: Option<f64>,
}

impl WindingAccuracy {
    /// The exact sum of solid angles over all facets: O(facets) per query.
    pub const EXACT: Self = Self { beta: None };

    /// The fast expansion at Barill et al.'s default `β = 2`.
    pub const FAST: Self = Self { beta: Some(2.0) };

    /// The fast expansion with accuracy `beta` (larger is slower and more
    /// accurate).
    ///
    /// # Errors
    /// [`QueryError::BadBeta`] unless `beta` is finite and at least 1 (below 1
    /// the expansion does not converge).
    pub fn fast(beta: f64) -> Result<Self, QueryError> {
        if beta.is_finite() && beta >= 1.0 {
            Ok(Self { beta: Some(beta) })
        } else {
            Err(QueryError::BadBeta(beta))
        }
    }

    /// `β`, or `None` for [`EXACT`](Self::EXACT).
    #[must_use]
    pub fn beta(&self) -> Option<f64> {
        self.beta
    }
}

impl Default for WindingAccuracy {
    fn default() -> Self {
        Self::FAST
    }
}

/// Generalized winding numbers of a mesh: exact and fast (Barill et al. 2018)
/// on one [`Bvh`], with `is_inside` as `w > 0.5`, robust on open,
/// non-manifold and self-intersecting meshes where ray parity fails.
///
/// ```
/// use surface_bvh::{WindingAccuracy, WindingNumbers};
/// use surface_core::{Mesh, glam::DVec3};
///
/// // A tetrahedron, outward oriented.
/// let positions = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
/// let mesh = Mesh::from_indexed(positions, vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])?;
/// let w = WindingNumbers::new(&mesh)?;
/// let inside = DVec3::splat(0.1);
/// assert!((w.winding_number(inside, WindingAccuracy::EXACT) - 1.0).abs() < 1e-12);
/// assert!(w.is_inside(inside) && !w.is_inside(DVec3::splat(2.0)));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct WindingNumbers {
    /// The tree the expansions belong to (shared: a facade may hold the same
    /// tree for closest points).
    bvh: Arc<Bvh>,
    /// The fast traversal's nodes (see the module documentation).
    nodes: Vec<WindingNode>,
    /// The far fields of the nodes that have one (`WindingNode::far`).
    far: Vec<FarField>,
}

/// Subtrees of at most this many facets are leaves of the fast traversal.
pub(crate) const EXACT_LEAF: u32 = 4;

/// Leaves of at most this many facets are always summed exactly.
pub(crate) const ALWAYS_EXACT: u32 = 1;

/// Points per fast batch traversal (`WindingNumbers::fast_packet`).
const PACKET: usize = 4;

/// `WindingNode::far` of a node without a far field.
const NO_FAR: u32 = u32::MAX;

/// A node of the fast traversal, in depth-first order: an inner node's
/// children follow it (the first at the next index), and `next` is the
/// index right after its subtree.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct WindingNode {
    /// The expansion centre `p̃`.
    center: DVec3,
    /// The square of the `β`-free radius: the largest squared distance from
    /// `center` to a corner of the subtree's facets (so every facet point
    /// is within `√radius_squared` of it).
    radius_squared: f64,
    /// The index of the first node after this subtree (the node count for
    /// the last subtree).
    next: u32,
    /// Its far field's index in `WindingNumbers::far`, or [`NO_FAR`] for a
    /// leaf of at most [`ALWAYS_EXACT`] facets (and only then).
    far: u32,
    /// A leaf's first facet in the tree's leaf order (0 for inner nodes).
    first: u32,
    /// A leaf's facet count (at least 1), 0 for an inner node.
    count: u32,
}

impl WindingNumbers {
    /// Builds the tree and the expansions.
    ///
    /// # Errors
    /// As [`Bvh::new`].
    pub fn new(mesh: &Mesh) -> Result<Self, BuildError> {
        Ok(Self::from_bvh(Bvh::new(mesh)?))
    }

    /// Adds the expansions to a built tree.
    #[must_use]
    pub fn from_bvh(bvh: Bvh) -> Self {
        Self::from_shared_bvh(Arc::new(bvh))
    }

    /// Adds the expansions to a built tree that others share.
    #[must_use]
    pub fn from_shared_bvh(bvh: Arc<Bvh>) -> Self {
        let (nodes, far) = layout(&bvh);
        Self { bvh, nodes, far }
    }

    /// The tree.
    #[must_use]
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    /// The shared tree.
    #[must_use]
    pub fn shared_bvh(&self) -> &Arc<Bvh> {
        &self.bvh
    }

    /// Gives the tree back (a copy when others share it).
    #[must_use]
    pub fn into_bvh(self) -> Bvh {
        Arc::unwrap_or_clone(self.bvh)
    }

    /// The winding number at `q`: 1 inside a closed outward surface, 0
    /// outside, fractional near holes. NaN when `q` is not finite (0 on a
    /// mesh without facets, whatever `q`).
    #[must_use]
    pub fn winding_number(&self, q: DVec3, accuracy: WindingAccuracy) -> f64 {
        match accuracy.beta {
            None => self.bvh.winding_number_exact(q),
            Some(beta) => self.fast(q, beta),
        }
    }

    /// Whether `q` is inside: the fast winding number (`β = 2`) exceeds 0.5.
    #[must_use]
    pub fn is_inside(&self, q: DVec3) -> bool {
        self.winding_number(q, WindingAccuracy::FAST) > 0.5
    }

    /// Winding numbers of many points in parallel (in a cache-friendly order; the same
    /// for any thread count) into `out`.
    ///
    /// # Errors
    /// [`QueryError::LengthMismatch`] when `out` is not as long as `points`.
    pub fn winding_numbers(
        &self,
        points: &[DVec3],
        accuracy: WindingAccuracy,
        out: &mut [f64],
    ) -> Result<(), QueryError> {
        match accuracy.beta {
            None => for_each_packet(points, out, |q: &[DVec3; 1]| {
                q.map(|q| self.bvh.winding_number_exact(q))
            }),
            Some(beta) => for_each_packet(points, out, |q| self.fast_packet(q, beta)),
        }
    }

    /// Checks the tree and that the expansions match it.
    ///
    /// # Errors
    /// A message naming the first broken invariant.
    pub fn validate(&self) -> Result<(), String> {
        self.bvh.validate()?;
        let (nodes, far) = layout(&self.bvh);
        if (&self.nodes, &self.far) != (&nodes, &far) {
            return Err("the expansions do not belong to the tree".into());
        }
        Ok(())
    }
}

impl Bvh {
    /// The exact winding number at `q`: the sum of the signed solid angles of
    /// all facets over 4π, in leaf order. NaN when `q` is not finite (0 on a
    /// mesh without facets, whatever `q`). Far from the mesh (beyond 2¹⁶
    /// half-extents of its box) each solid angle is taken in scaled
    /// coordinates, so the sum neither overflows nor loses its precision.
    #[must_use]
    pub fn winding_number_exact(&self, q: DVec3) -> f64 {
        let angle = if is_far(self.bounding_box(), q) {
            solid_angle_far
        } else {
            solid_angle
        };
        self.leaf_facets()
            .iter()
            .map(|f| angle(q, f.corners))
            // From +0, so that no facets give +0 (`sum` starts from −0).
            .fold(0.0, |s, a| s + a)
            / (4.0 * PI)
    }
}

/// The exact winding number by brute force over the facets of `mesh`, in
/// facet order: an independent reference for tests (with the far-point
/// solid angles of [`Bvh::winding_number_exact`] where it takes them).
#[must_use]
pub fn winding_number_brute_force(mesh: &Mesh, q: DVec3) -> f64 {
    let positions = mesh.positions();
    let bounds = if mesh.facets().is_empty() {
        None
    } else {
        surface_core::Aabb::of_points(positions)
    };
    let angle = if is_far(bounds, q) {
        solid_angle_far
    } else {
        solid_angle
    };
    mesh.facets()
        .iter()
        .map(|f| angle(q, f.map(|v| positions[v as usize])))
        // From +0, so that no facets give +0 (`sum` starts from −0).
        .fold(0.0, |s, a| s + a)
        / (4.0 * PI)
}

/// The expansions of every node of `bvh`: leaves in parallel, then inner
/// nodes children-first.
fn expansions(bvh: &Bvh) -> Vec<Expansion> {
    let nodes = bvh.nodes();
    let facets = bvh.leaf_facets();
    let mut out: Vec<Expansion> = nodes
        .par_iter()
        .with_min_len(CHUNK)
        .map(|n| {
            if n.is_leaf() {
                let (lo, hi) = box_of(n);
                let start = n.first_index as usize;
                let range = &facets[start..start + n.prim_count as usize];
                Expansion::of_triangles(range.iter().map(|f| &f.corners), lo, hi)
            } else {
                Expansion::default()
            }
        })
        .collect();
    if nodes.is_empty() {
        return out;
    }
    let mut preorder = Vec::with_capacity(nodes.len());
    let mut stack = vec![0u32];
    while let Some(i) = stack.pop() {
        let n = &nodes[i as usize];
        if !n.is_leaf() {
            preorder.push(i);
            stack.push(n.first_index);
            stack.push(n.first_index + 1);
        }
    }
    for &i in preorder.iter().rev() {
        let n = &nodes[i as usize];
        let (lo, hi) = box_of(n);
        let c = n.first_index as usize;
        out[i as usize] = Expansion::merge(&out[c], &out[c + 1], lo, hi);
    }
    out
}

/// The fast traversal's nodes and far fields (see the module documentation).
fn layout(bvh: &Bvh) -> (Vec<WindingNode>, Vec<FarField>) {
    let tree = bvh.nodes();
    if tree.is_empty() {
        return (Vec::new(), Vec::new());
    }
    let e = expansions(bvh);
    // Per tree node: facets in its subtree and traversal nodes it becomes.
    let mut facets = vec![0u32; tree.len()];
    let mut size = vec![1u32; tree.len()];
    let mut preorder = Vec::with_capacity(tree.len());
    let mut stack = vec![0u32];
    while let Some(i) = stack.pop() {
        let n = &tree[i as usize];
        preorder.push(i);
        if n.is_leaf() {
            facets[i as usize] = n.prim_count;
        } else {
            stack.push(n.first_index + 1);
            stack.push(n.first_index);
        }
    }
    for &i in preorder.iter().rev() {
        let n = &tree[i as usize];
        if !n.is_leaf() {
            let c = n.first_index as usize;
            facets[i as usize] = facets[c] + facets[c + 1];
            if facets[i as usize] > EXACT_LEAF {
                size[i as usize] = 1 + size[c] + size[c + 1];
            }
        }
    }
    // Depth first again, stopping at the traversal's leaves.
    let mut nodes = Vec::with_capacity(size[0] as usize);
    let mut with_far = Vec::new();
    let mut ranges = Vec::with_capacity(size[0] as usize);
    let mut first = 0u32;
    stack.push(0);
    while let Some(i) = stack.pop() {
        let n = &tree[i as usize];
        let count = facets[i as usize];
        let leaf = n.is_leaf() || count <= EXACT_LEAF;
        let far = if leaf && count <= ALWAYS_EXACT {
            NO_FAR
        } else {
            with_far.push(i);
            with_far.len() as u32 - 1
        };
        let ex = &e[i as usize];
        ranges.push(first..first + count);
        nodes.push(WindingNode {
            center: ex.center,
            radius_squared: 0.0,
            next: nodes.len() as u32 + size[i as usize],
            far,
            first: if leaf { first } else { 0 },
            count: if leaf { count } else { 0 },
        });
        if leaf {
            first += count;
        } else {
            stack.push(n.first_index + 1);
            stack.push(n.first_index);
        }
    }
    // The tightest radius: the farthest corner of the subtree's facets.
    let leaf_facets = bvh.leaf_facets();
    nodes
        .par_iter_mut()
        .zip(ranges)
        .with_min_len(CHUNK / 8)
        .for_each(|(n, range)| {
            n.radius_squared = leaf_facets[range.start as usize..range.end as usize]
                .iter()
                .flat_map(|f| f.corners)
                .map(|x| (x - n.center).length_squared())
                .fold(0.0, f64::max);
        });
    let far = with_far
        .par_iter()
        .with_min_len(CHUNK)
        .map(|&i| FarField::of(&e[i as usize]))
        .collect();
    (nodes, far)
}

impl WindingNumbers {
    /// Barill et al.'s traversal: expansions for far nodes, exact sums in
    /// near leaves; always in the same order for the same tree.
    fn fast(&self, q: DVec3, beta: f64) -> f64 {
        if self.nodes.is_empty() {
            return 0.0;
        }
        if !q.is_finite() {
            return f64::NAN;
        }
        if is_far(self.bvh.bounding_box(), q) {
            return self.fast_far(q, beta);
        }
        let nodes = &self.nodes[..];
        let facets = self.bvh.leaf_facets();
        let beta2 = beta * beta;
        let mut total = 0.0;
        let mut exact = 0.0;
        let mut i = 0;
        while let Some(n) = nodes.get(i) {
            if n.far != NO_FAR {
                let r = n.center - q;
                let d2 = r.length_squared();
                if d2 > beta2 * n.radius_squared {
                    total += self.far[n.far as usize].evaluate_xyz(r.x, r.y, r.z, d2);
                    i = n.next as usize;
                    continue;
                }
            }
            if n.count > 0 {
                let start = n.first as usize;
                for f in &facets[start..start + n.count as usize] {
                    exact += solid_angle_fast(q, f.corners);
                }
                i = n.next as usize;
            } else {
                i += 1;
            }
        }
        total + exact / (4.0 * PI)
    }

    /// [`fast`](Self::fast) for [`PACKET`] points at once, equal to it bit
    /// for bit: one walk over the nodes serves them all. Point `l` takes part
    /// at node `i` when `until[l] <= i`; where it uses a far field, it skips
    /// the subtree (`until[l]` is set past it), and the walk descends while
    /// any point takes part, else jumps to the first node where one does
    /// again. So each point meets the nodes that `fast` visits, in the same
    /// order, and sums the same terms in the same order; points close
    /// together share their node reads, and the far fields of the points
    /// that use one are evaluated side by side.
    fn fast_packet(&self, q: &[DVec3; PACKET], beta: f64) -> [f64; PACKET] {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2, just checked.
            return unsafe { self.fast_packet_avx2(q, beta) };
        }
        self.walk_packet::<false>(q, beta)
    }

    /// [`fast_packet`](Self::fast_packet) compiled for AVX2, with the far
    /// fields evaluated by explicit AVX2 intrinsics (no FMA: the same
    /// operations per lane, so the same bits).
    ///
    /// # Safety
    /// The CPU has AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn fast_packet_avx2(&self, q: &[DVec3; PACKET], beta: f64) -> [f64; PACKET] {
        self.walk_packet::<true>(q, beta)
    }

    /// The walk of [`fast_packet`](Self::fast_packet); `AVX2` only where
    /// the CPU has AVX2 (from [`fast_packet_avx2`](Self::fast_packet_avx2)).
    #[inline(always)]
    fn walk_packet<const AVX2: bool>(&self, q: &[DVec3; PACKET], beta: f64) -> [f64; PACKET] {
        if self.nodes.is_empty() {
            return [0.0; PACKET];
        }
        let nodes = &self.nodes[..];
        let end = nodes.len() as u32;
        let facets = self.bvh.leaf_facets();
        let beta2 = beta * beta;
        let mut total = [0.0; PACKET];
        let mut exact = [0.0; PACKET];
        // Far points (as non-finite ones) take no part in the walk: they
        // are computed on their own, as `fast` computes them.
        let bounds = self.bvh.bounding_box();
        let far = q.map(|p| is_far(bounds, p));
        let mut until = std::array::from_fn(|l| if q[l].is_finite() && !far[l] { 0 } else { end });
        let (qx, qy, qz) = (q.map(|p| p.x), q.map(|p| p.y), q.map(|p| p.z));
        let mut i = 0;
        while i < end {
            let n = &nodes[i as usize];
            if n.far != NO_FAR {
                let bound = beta2 * n.radius_squared;
                let c = n.center;
                let rx = qx.map(|v| c.x - v);
                let ry = qy.map(|v| c.y - v);
                let rz = qz.map(|v| c.z - v);
                let d2: [f64; PACKET] =
                    std::array::from_fn(|l| rx[l] * rx[l] + ry[l] * ry[l] + rz[l] * rz[l]);
                let field = &self.far[n.far as usize];
                far_step::<AVX2>(
                    field,
                    [&rx, &ry, &rz, &d2],
                    bound,
                    i,
                    n.next,
                    &mut until,
                    &mut total,
                );
            }
            let near: [bool; PACKET] = std::array::from_fn(|l| until[l] <= i);
            let any = near.contains(&true);
            if any && n.count > 0 {
                let start = n.first as usize;
                let leaf = &facets[start..start + n.count as usize];
                near_field::<AVX2>(leaf, q, [&qx, &qy, &qz], near, &mut exact);
            }
            i = if any {
                i + 1
            } else {
                until.into_iter().min().unwrap_or(end)
            };
        }
        std::array::from_fn(|l| {
            if far[l] {
                self.fast_far(q[l], beta)
            } else if q[l].is_finite() {
                total[l] + exact[l] / (4.0 * PI)
            } else {
                f64::NAN
            }
        })
    }
}

/// One far-field step of the walk at node `i` (see
/// [`FarField::far_step_avx2`], which it is in AVX2 intrinsics when `AVX2`,
/// only instantiated so where the CPU has AVX2): the lanes not skipping
/// (`until[l] <= i`) for which the node is far (`d2[l] > bound`) add its
/// field and skip to `next`.
#[inline(always)]
fn far_step<const AVX2: bool>(
    field: &FarField,
    [x, y, z, d2]: [&[f64; PACKET]; 4],
    bound: f64,
    i: u32,
    next: u32,
    until: &mut [u32; PACKET],
    total: &mut [f64; PACKET],
) {
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        // SAFETY: `AVX2` is true only in `fast_packet_avx2`, which runs only
        // where the CPU has AVX2.
        unsafe { field.far_step_avx2([x, y, z, d2], bound, i, next, until, total) };
        return;
    }
    let far: [bool; PACKET] = std::array::from_fn(|l| until[l] <= i && d2[l] > bound);
    if far.contains(&true) {
        let w = field.evaluate_lanes(x, y, z, d2);
        for l in 0..PACKET {
            if far[l] {
                total[l] += w[l];
                until[l] = next;
            }
        }
    }
}

/// Adds the solid angles of the facets `leaf` at the points `q[l]` with
/// `near[l]` to `exact[l]`, facet after facet (each lane in the order of
/// `leaf`, as the points alone); the `atan2` arguments in AVX2 intrinsics
/// when `AVX2` (only instantiated so where the CPU has AVX2).
#[inline(always)]
fn near_field<const AVX2: bool>(
    leaf: &[crate::tree::LeafFacet],
    q: &[DVec3; PACKET],
    [x, y, z]: [&[f64; PACKET]; 3],
    near: [bool; PACKET],
    exact: &mut [f64; PACKET],
) {
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        for f in leaf {
            // SAFETY: `AVX2` is true only in `fast_packet_avx2`, which runs
            // only where the CPU has AVX2.
            let angle = unsafe {
                let (det, den) = crate::triangle::solid_angle_terms_avx2(x, y, z, &f.corners);
                crate::atan::atan2_avx2(&det, &den)
            };
            for l in 0..PACKET {
                if near[l] {
                    exact[l] += 2.0 * angle[l];
                }
            }
        }
        return;
    }
    let _ = (x, y, z);
    for l in 0..PACKET {
        if near[l] {
            for f in leaf {
                exact[l] += solid_angle_fast(q[l], f.corners);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_avx2_walk_equals_the_scalar_walk_bit_for_bit() {
        let mut rng = surface_testkit::Rng::new(0x5851_f42d_4c95_7f2d);
        // Uniform in [-1, 1).
        let mut unit = move || 2.0 * rng.unit() - 1.0;
        // A soup of small triangles on a sphere, with points in and around it.
        let mut positions = Vec::new();
        for _ in 0..600 {
            let c = DVec3::new(unit(), unit(), unit()).normalize_or(DVec3::X);
            for _ in 0..3 {
                positions.push(c + 0.1 * DVec3::new(unit(), unit(), unit()));
            }
        }
        let facets = (0..600).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect();
        let w = WindingNumbers::new(&Mesh::from_indexed(positions, facets).unwrap()).unwrap();
        for _ in 0..500 {
            let q: [DVec3; PACKET] = std::array::from_fn(|_| 1.5 * DVec3::new(unit(), unit(), unit()));
            for beta in [1.0, 2.0, 3.5] {
                let scalar = w.walk_packet::<false>(&q, beta);
                let chosen = w.fast_packet(&q, beta);
                for l in 0..PACKET {
                    assert_eq!(scalar[l].to_bits(), chosen[l].to_bits(), "{l}");
                    assert_eq!(scalar[l].to_bits(), w.fast(q[l], beta).to_bits(), "{l}");
                }
            }
        }
    }
}
