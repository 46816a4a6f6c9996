//! Exact closest points: a nearest-child-first traversal of the [`Bvh`]'s
//! four-wide copy (see `wide`) with squared box-distance pruning, and the
//! leaf test of Ericson's *Real-Time Collision Detection* (2005, §5.1.5) in
//! `f64`. Points far from the mesh (see `far`) take a traversal of the
//! binary tree in a scaled frame instead, comparing candidates by a key that
//! keeps its precision at any distance.
//!
//! The result equals brute force over all facets ([`closest_point_brute_force`])
//! bit for bit: both run the test of [`closest_point_on_triangle`] (the tree
//! with the side products it keeps per facet), both keep the lowest
//! facet index among equal squared distances, and the traversal prunes a box
//! only when its distance exceeds the best one by more than any rounding error
//! of the leaf test and of the `f32` box distance can explain (a margin of
//! `2⁻²⁰` relative to the coordinate magnitude, far below the size of a leaf
//! box, so it hardly changes which boxes are visited). Far points: the same
//! holds with the far key in place of the squared distance, in both.

use glam::{DVec3, Vec4};
use obvhs::bvh2::node::Bvh2Node;
use surface_core::{Aabb, Mesh};

use crate::batch::for_each_point;
use crate::far::{self, FarClosest, Frame};
use crate::stack::Stack;
use crate::tree::f32_up;
use crate::triangle::closest_with_sides;
use crate::wide::{Child, splat};
use crate::{Bvh, Feature, QueryError, TriangleClosest, closest_point_on_triangle};

/// The closest point of a surface to a query point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosestPoint {
    /// The closest point on the surface.
    pub point: DVec3,
    /// The squared distance from the query point `p` to `point`, computed
    /// as `(p − point) · (p − point)`: +∞ when that overflows (beyond a
    /// distance of about `1.3 × 10¹⁵⁴`; `distance` is finite there), and
    /// rounded to 0 or a subnormal below about `1.5 × 10⁻¹⁵⁴`.
    pub squared_distance: f64,
    /// The distance `|p − point|`: `√squared_distance` when that is a normal
    /// number, else from `p − point` scaled by a power of two, so it is
    /// finite and accurate wherever the true distance is.
    pub distance: f64,
    /// The facet that holds `point` (the lowest index among equally close facets).
    pub facet: usize,
    /// Where on that facet `point` lies.
    pub feature: Feature,
}

impl ClosestPoint {
    /// The distance, the field [`distance`](Self::distance) (`√squared_distance`
    /// unless the square overflowed or underflowed).
    #[must_use]
    pub fn distance(&self) -> f64 {
        self.distance
    }
}

/// The best candidate so far; `offer` decides ties by the lowest facet index.
#[derive(Clone, Copy)]
struct Best {
    /// The squared distance (near queries) or the far key (far ones).
    key: f64,
    facet: u32,
    /// Where the facet was found: its position in the tree's leaf order (in
    /// the mesh for brute force).
    at: u32,
    point: DVec3,
    feature: Feature,
}

impl Best {
    #[inline(always)]
    fn offer(&mut self, c: TriangleClosest, facet: u32, at: u32) -> bool {
        self.offer_key(c.squared_distance, c.point, c.feature, facet, at)
    }

    #[inline(always)]
    fn offer_far(&mut self, c: FarClosest, facet: u32, at: u32) -> bool {
        self.offer_key(c.key, c.point, c.feature, facet, at)
    }

    #[inline(always)]
    fn offer_key(&mut self, key: f64, point: DVec3, feature: Feature, facet: u32, at: u32) -> bool {
        if key < self.key || (key == self.key && facet < self.facet) {
            *self = Self {
                key,
                facet,
                at,
                point,
                feature,
            };
            true
        } else {
            false
        }
    }

    /// The closest point of a near query from `p`, whose key is its squared
    /// distance.
    fn result(self, p: DVec3) -> Option<ClosestPoint> {
        (self.facet != u32::MAX).then(|| ClosestPoint {
            point: self.point,
            squared_distance: self.key,
            distance: far::distance(p - self.point, self.key),
            facet: self.facet as usize,
            feature: self.feature,
        })
    }

    /// The closest point of a far query from `p`.
    fn result_far(self, p: DVec3) -> Option<ClosestPoint> {
        (self.facet != u32::MAX).then(|| {
            let d = p - self.point;
            let squared = d.dot(d);
            ClosestPoint {
                point: self.point,
                squared_distance: squared,
                distance: far::distance(d, squared),
                facet: self.facet as usize,
                feature: self.feature,
            }
        })
    }
}

/// The leaf-order position of the facet closest to the previous query of a
/// batch (`u32::MAX`, none, at first).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Seed(u32);

impl Default for Seed {
    fn default() -> Self {
        Self(u32::MAX)
    }
}

const EMPTY: Best = Best {
    key: f64::INFINITY,
    facet: u32::MAX,
    at: u32::MAX,
    point: DVec3::ZERO,
    feature: Feature::Face,
};

/// `2⁻²⁰`: the pruning margin relative to the coordinate magnitude (`f32`
/// box distances err by less than `2⁻²²` of it, the `f64` leaf test by less
/// than `2⁻⁴⁸`).
const SLACK_RELATIVE: f64 = 1.0 / 1_048_576.0;

/// The pruning bound: boxes farther than this (squared) cannot hold a facet
/// whose computed squared distance is at most `best`.
#[inline(always)]
fn prune_bound(best: f64, slack: f64) -> f32 {
    let r = (best.sqrt() + slack) * (1.0 + SLACK_RELATIVE);
    f32_up(r * r)
}

impl Bvh {
    /// The closest point of the surface to `p`, `None` when the mesh has no
    /// facets or `p` is not finite.
    ///
    /// ```
    /// use surface_bvh::{Bvh, Feature};
    /// use surface_core::{Facet, Mesh, WeldOptions, glam::DVec3};
    ///
    /// let mesh = Mesh::adopt_facets(&[Facet::new(DVec3::ZERO, DVec3::X, DVec3::Y)], &WeldOptions::EXACT)?;
    /// let bvh = Bvh::new(&mesh)?;
    /// let c = bvh.closest_point(DVec3::new(0.25, 0.25, 2.0)).unwrap();
    /// assert_eq!((c.distance(), c.facet, c.feature), (2.0, 0, Feature::Face));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn closest_point(&self, p: DVec3) -> Option<ClosestPoint> {
        self.closest_seeded(p, &mut Seed::default())
    }

    /// [`closest_point`](Self::closest_point), starting from the facet that
    /// was closest to the previous query (`seed`, updated), whose distance
    /// bounds the search from the first node on. The result does not depend
    /// on the seed: the traversal visits every box that may hold a facet at
    /// most as far as the best so far, so the lowest-index closest facet is
    /// always found; a good seed only prunes sooner.
    pub(crate) fn closest_seeded(&self, p: DVec3, seed: &mut Seed) -> Option<ClosestPoint> {
        if !p.is_finite() {
            return None;
        }
        match Frame::of(self.bounding_box(), p) {
            Some(frame) => self.closest_far(p, &frame, seed),
            None => self.closest_near(p, seed).result(p),
        }
    }

    /// The best candidate of [`closest_seeded`](Self::closest_seeded) for a
    /// finite point that is not far: the four-wide traversal, in a function
    /// of its own so that the far path and the distance stay out of its
    /// loop's registers (a third fewer extra instructions per query than
    /// with both inlined).
    #[inline(never)]
    fn closest_near(&self, p: DVec3, seed: &mut Seed) -> Best {
        let wide = self.wide();
        let Some(root) = wide.root else {
            return EMPTY;
        };
        let facets = self.leaf_facets();
        let slack = (self.magnitude() + p.abs().max_element()) * SLACK_RELATIVE;
        let mut best = EMPTY;
        let mut bound = f32::INFINITY;
        if let Some(f) = facets.get(seed.0 as usize) {
            best.offer(closest_with_sides(p, f.corners, f.sides), f.facet, seed.0);
            bound = prune_bound(best.key, slack);
        }
        let q = splat(p.as_vec3a());
        // A wide node pushes at most three of its children: in place for
        // trees up to 63 wide levels deep (about 126 binary ones).
        let mut stack: Stack<(Child, f32), 190> = Stack::with_capacity(3 * wide.depth + 1);
        let mut current = Some(root);
        loop {
            let Some(child) = current.take() else {
                match stack.pop() {
                    Some((c, d2)) if d2 <= bound => current = Some(c),
                    Some(_) => {}
                    None => break,
                }
                continue;
            };
            if child.count > 0 {
                let start = child.first as usize;
                let mut improved = false;
                for (k, f) in facets[start..start + child.count as usize].iter().enumerate() {
                    improved |= best.offer(
                        closest_with_sides(p, f.corners, f.sides),
                        f.facet,
                        (start + k) as u32,
                    );
                }
                if improved {
                    bound = prune_bound(best.key, slack);
                }
                continue;
            }
            let quad = &wide.quads[child.first as usize];
            let d2 = quad.distances_squared(&q);
            let hits = d2.cmple(Vec4::splat(bound)).bitmask() & ((1 << quad.len) - 1);
            if hits == 0 {
                continue;
            }
            if hits & (hits - 1) == 0 {
                current = Some(quad.child(hits.trailing_zeros() as usize));
                continue;
            }
            // The children within the bound, nearest first (ties by slot),
            // sorted without branches: each key is the distance's bits (a
            // non-negative `f32` orders as its bits do) above the slot.
            let d2 = d2.to_array();
            let mut keys: [u64; 4] = std::array::from_fn(|s| {
                if hits >> s & 1 == 1 {
                    u64::from(d2[s].to_bits()) << 2 | s as u64
                } else {
                    u64::MAX
                }
            });
            sort4(&mut keys);
            let entry = |k: u64| (quad.child((k & 3) as usize), f32::from_bits((k >> 2) as u32));
            // Push keys n − 1, …, 1 (the farthest first), written as three
            // entries of which the first n − 1 count.
            let n = hits.count_ones() as usize;
            stack.push_first(
                [
                    entry(keys[(n + 3) & 3]),
                    entry(keys[(n + 2) & 3]),
                    entry(keys[(n + 1) & 3]),
                ],
                n - 1,
            );
            current = Some(entry(keys[0]).0);
        }
        seed.0 = best.at;
        best
    }

    /// [`closest_seeded`](Self::closest_seeded) for a far point (`frame` is
    /// its frame): a nearest-child-first walk of the binary tree, pruning
    /// a node when the least key over its box exceeds the best key by more
    /// than the frame's rounding margin, so that, as near, every facet that
    /// may tie or beat the best is tried.
    fn closest_far(&self, p: DVec3, frame: &Frame, seed: &mut Seed) -> Option<ClosestPoint> {
        let nodes = self.nodes();
        let root = nodes.first()?;
        let facets = self.leaf_facets();
        let bound = |n: &Bvh2Node| frame.box_key(DVec3::from(n.min), DVec3::from(n.max));
        let margin = frame.margin(DVec3::from(root.min), DVec3::from(root.max));
        let mut best = EMPTY;
        if let Some(f) = facets.get(seed.0 as usize) {
            best.offer_far(frame.closest(f.corners), f.facet, seed.0);
        }
        // A node pushes its two children and the walk pops one: at most one
        // waiting sibling per level.
        let mut stack: Stack<(u32, f64), 128> = Stack::with_capacity(self.depth() + 1);
        stack.push_first([(0, bound(root))], 1);
        while let Some((i, least)) = stack.pop() {
            if least > best.key + margin {
                continue;
            }
            let n = &nodes[i as usize];
            if n.is_leaf() {
                let start = n.first_index as usize;
                for (k, f) in facets[start..start + n.prim_count as usize].iter().enumerate() {
                    best.offer_far(frame.closest(f.corners), f.facet, (start + k) as u32);
                }
                continue;
            }
            let (l, r) = (n.first_index, n.first_index + 1);
            let (kl, kr) = (bound(&nodes[l as usize]), bound(&nodes[r as usize]));
            let (near, far) = if kl <= kr {
                ((l, kl), (r, kr))
            } else {
                ((r, kr), (l, kl))
            };
            stack.push_first([far, near], 2);
        }
        seed.0 = best.at;
        best.result_far(p)
    }

    /// The closest points of many points, in parallel (in a cache-friendly
    /// order, see `batch`; the result is the same for any thread count):
    /// `out[i]` receives
    /// [`closest_point`](Self::closest_point)`(points[i])`.
    ///
    /// # Errors
    /// [`QueryError::LengthMismatch`] when `out` is not as long as `points`.
    pub fn closest_points(
        &self,
        points: &[DVec3],
        out: &mut [Option<ClosestPoint>],
    ) -> Result<(), QueryError> {
        for_each_point(points, out, |p, seed: &mut Seed| self.closest_seeded(p, seed))
    }
}

/// Sorts four keys ascending with the five comparators of the optimal
/// network, as minima and maxima (no branches).
#[inline(always)]
fn sort4(k: &mut [u64; 4]) {
    for (i, j) in [(0, 1), (2, 3), (0, 2), (1, 3), (1, 2)] {
        let (a, b) = (k[i], k[j]);
        k[i] = a.min(b);
        k[j] = a.max(b);
    }
}

/// The closest point by brute force over all facets of `mesh`, in facet
/// order: the reference that [`Bvh::closest_point`] equals bit for bit.
/// `None` when the mesh has no facets or `p` is not finite.
///
/// Like the tree, it compares squared distances from
/// [`closest_point_on_triangle`] for points near the mesh, and for points
/// more than 2¹⁶ half-extents of its bounding box from the box's centre a
/// key that keeps its precision at any distance (where squared distances
/// no longer tell the nearest facet from the farthest one, and overflow
/// beyond 10¹⁵⁴).
#[must_use]
pub fn closest_point_brute_force(mesh: &Mesh, p: DVec3) -> Option<ClosestPoint> {
    if !p.is_finite() {
        return None;
    }
    let positions = mesh.positions();
    let corners = |f: &[u32; 3]| f.map(|v| positions[v as usize]);
    let bounds = if mesh.facets().is_empty() {
        None
    } else {
        Aabb::of_points(positions)
    };
    let mut best = EMPTY;
    if let Some(frame) = Frame::of(bounds, p) {
        for (i, f) in mesh.facets().iter().enumerate() {
            best.offer_far(frame.closest(corners(f)), i as u32, i as u32);
        }
        return best.result_far(p);
    }
    for (i, f) in mesh.facets().iter().enumerate() {
        best.offer(closest_point_on_triangle(p, corners(f)), i as u32, i as u32);
    }
    best.result(p)
}

#[cfg(test)]
mod tests {
    use super::sort4;

    #[test]
    fn the_network_sorts_every_order_of_four_keys() {
        let values = [3u64, 7, 7, u64::MAX];
        for a in 0..4 {
            for b in 0..4 {
                for c in 0..4 {
                    for d in 0..4 {
                        let mut k = [a, b, c, d].map(|i| values[i]);
                        let mut sorted = k;
                        sorted.sort_unstable();
                        sort4(&mut k);
                        assert_eq!(k, sorted);
                    }
                }
            }
        }
    }
}
