//! Exact closest points: a nearest-child-first traversal of the [`Bvh`]'s
//! four-wide copy (see `wide`) with squared box-distance pruning, and the
//! leaf test of Ericson's *Real-Time Collision Detection* (2005, §5.1.5) in
//! `f64`.
//!
//! The result equals brute force over all facets ([`closest_point_brute_force`])
//! bit for bit: both run the test of [`closest_point_on_triangle`] (the tree
//! with the side products it keeps per facet), both keep the lowest
//! facet index among equal squared distances, and the traversal prunes a box
//! only when its distance exceeds the best one by more than any rounding error
//! of the leaf test and of the `f32` box distance can explain (a margin of
//! `2⁻²⁰` relative to the coordinate magnitude, far below the size of a leaf
//! box, so it hardly changes which boxes are visited).

use glam::{DVec3, Vec4};
use surface_core::Mesh;

use crate::batch::for_each_point;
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
    /// The squared distance from the query point to `point`.
    pub squared_distance: f64,
    /// The facet that holds `point` (the lowest index among equally close facets).
    pub facet: usize,
    /// Where on that facet `point` lies.
    pub feature: Feature,
}

impl ClosestPoint {
    /// The distance, `√squared_distance`.
    #[must_use]
    pub fn distance(&self) -> f64 {
        self.squared_distance.sqrt()
    }
}

/// The best candidate so far; `better` decides ties by the lowest facet index.
#[derive(Clone, Copy)]
struct Best {
    squared: f64,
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
        if c.squared_distance < self.squared || (c.squared_distance == self.squared && facet < self.facet) {
            *self = Self {
                squared: c.squared_distance,
                facet,
                at,
                point: c.point,
                feature: c.feature,
            };
            true
        } else {
            false
        }
    }

    fn result(self) -> Option<ClosestPoint> {
        (self.facet != u32::MAX).then_some(ClosestPoint {
            point: self.point,
            squared_distance: self.squared,
            facet: self.facet as usize,
            feature: self.feature,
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
    squared: f64::INFINITY,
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
        let wide = self.wide();
        let root = wide.root?;
        if !p.is_finite() {
            return None;
        }
        let facets = self.leaf_facets();
        let slack = (self.magnitude() + p.abs().max_element()) * SLACK_RELATIVE;
        let mut best = EMPTY;
        let mut bound = f32::INFINITY;
        if let Some(f) = facets.get(seed.0 as usize) {
            best.offer(closest_with_sides(p, f.corners, f.sides), f.facet, seed.0);
            bound = prune_bound(best.squared, slack);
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
                    bound = prune_bound(best.squared, slack);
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
        best.result()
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
#[must_use]
pub fn closest_point_brute_force(mesh: &Mesh, p: DVec3) -> Option<ClosestPoint> {
    if !p.is_finite() {
        return None;
    }
    let positions = mesh.positions();
    let mut best = EMPTY;
    for (i, f) in mesh.facets().iter().enumerate() {
        best.offer(
            closest_point_on_triangle(p, f.map(|v| positions[v as usize])),
            i as u32,
            i as u32,
        );
    }
    best.result()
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
