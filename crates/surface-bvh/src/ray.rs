//! Ray queries: first hit, any hit and all hits, through obvhs's stackful
//! BVH2 traversal (`f32` slab tests) with a watertight `f64` leaf test
//! (Woop, Benthin & Wald, *Watertight ray/triangle intersection*, JCGT 2013).
//!
//! **Watertight.** obvhs's own triangle test is not (a ray through a vertex
//! shared by many triangles can miss them all), so it is not used. Leaves are
//! tested in `f64` by Woop et al.'s algorithm, whose edge functions on a side
//! shared by two facets are exact negatives of each other, so a ray through a
//! shared side or corner hits at least one of the facets around it. The
//! `f32` box tests are made conservative: the ray is first clipped in `f64` to
//! the mesh box, so the `f32` origin is near the mesh, and every node box is
//! padded by `2⁻²⁰` of the coordinate magnitude plus the mesh extent
//! ([`Bvh::new`]), which exceeds every rounding error of the slab test.
//! Tests are two-sided (facets are hit from the front and the back).

use glam::DVec3;
use obvhs::fast_stack;
use obvhs::ray::{Ray as Ray32, RayHit as RayHit32};

use crate::Bvh;
use crate::tree::{f32_up, ray_pad};
use crate::triangle::ShearedRay;

/// A ray `origin + t · direction` for `t` in `[0, max_t]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where the ray starts.
    pub origin: DVec3,
    /// Its direction (need not be unit length; `t` is measured in its units).
    pub direction: DVec3,
    /// The largest parameter considered (`f64::INFINITY` for an unbounded ray).
    pub max_t: f64,
}

impl Ray {
    /// An unbounded ray.
    #[must_use]
    pub const fn new(origin: DVec3, direction: DVec3) -> Self {
        Self {
            origin,
            direction,
            max_t: f64::INFINITY,
        }
    }

    /// The segment from `a` to `b` (`t` in `[0, 1]`).
    #[must_use]
    pub fn segment(a: DVec3, b: DVec3) -> Self {
        Self {
            origin: a,
            direction: b - a,
            max_t: 1.0,
        }
    }

    /// The point at parameter `t`.
    #[must_use]
    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + self.direction * t
    }
}

/// Where a ray meets a facet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayHit {
    /// The ray parameter of the hit.
    pub t: f64,
    /// The facet hit.
    pub facet: usize,
    /// The weights of the facet's corners 0, 1, 2 at the hit point.
    pub barycentric: [f64; 3],
}

/// A ray prepared for one traversal: the `f64` test and the clipped `f32` ray.
struct Prepared {
    sheared: ShearedRay,
    /// `f32` ray `origin + s · unit` with `t = t0 + s / scale`.
    ray32: Ray32,
    t0: f64,
    scale: f64,
    pad: f64,
    max_t: f64,
}

impl Prepared {
    /// `None` when the ray is invalid (non-finite, zero direction, NaN or
    /// negative `max_t`) or misses the padded mesh box.
    fn new(bvh: &Bvh, ray: &Ray) -> Option<Self> {
        let sheared = ShearedRay::new(ray.origin, ray.direction)?;
        let bounds = bvh.bounding_box()?;
        if ray.max_t.is_nan() || ray.max_t < 0.0 {
            return None;
        }
        let pad = 2.0 * ray_pad(bvh);
        let (lo, hi) = (bounds.min - pad, bounds.max + pad);
        let (mut t_in, mut t_out) = (0.0f64, ray.max_t);
        for k in 0..3 {
            let (o, d) = (ray.origin[k], ray.direction[k]);
            if d == 0.0 {
                if o < lo[k] || o > hi[k] {
                    return None;
                }
            } else {
                let (a, b) = ((lo[k] - o) / d, (hi[k] - o) / d);
                t_in = t_in.max(a.min(b));
                t_out = t_out.min(a.max(b));
            }
        }
        if t_in > t_out {
            return None;
        }
        let scale = ray.direction.abs().max_element();
        let unit = ray.direction / scale;
        let start = ray.at(t_in);
        let ray32 = Ray32::new(start.as_vec3a(), unit.as_vec3a(), 0.0, f32::INFINITY);
        let mut p = Self {
            sheared,
            ray32,
            t0: t_in,
            scale,
            pad,
            max_t: ray.max_t,
        };
        p.ray32.tmax = p.s_bound(ray.max_t);
        Some(p)
    }

    /// The `f32` traversal bound that keeps every box reaching `t`.
    fn s_bound(&self, t: f64) -> f32 {
        if t.is_finite() {
            f32_up((t - self.t0) * self.scale + 2.0 * self.pad)
        } else {
            f32::INFINITY
        }
    }
}

impl Bvh {
    /// The nearest hit of `ray` (the lowest facet index among hits at the
    /// same `t`), `None` for a miss or an invalid ray (non-finite, zero
    /// direction, negative or NaN `max_t`).
    ///
    /// ```
    /// use surface_bvh::{Bvh, Ray};
    /// use surface_core::{Facet, Mesh, WeldOptions, glam::DVec3};
    ///
    /// let mesh = Mesh::adopt_facets(&[Facet::new(DVec3::ZERO, DVec3::X, DVec3::Y)], &WeldOptions::EXACT)?;
    /// let bvh = Bvh::new(&mesh)?;
    /// let hit = bvh.first_hit(&Ray::new(DVec3::new(0.25, 0.5, 1.0), -DVec3::Z)).unwrap();
    /// assert_eq!((hit.t, hit.facet, hit.barycentric), (1.0, 0, [0.25, 0.25, 0.5]));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn first_hit(&self, ray: &Ray) -> Option<RayHit> {
        let mut prepared = Prepared::new(self, ray)?;
        let mut best: Option<RayHit> = None;
        let facets = self.leaf_facets();
        self.traverse(&mut prepared, |node_range, p, ray32| {
            for f in &facets[node_range] {
                let Some(h) = p.sheared.intersect(f.corners, 0.0, best.map_or(p.max_t, |b| b.t)) else {
                    continue;
                };
                let facet = f.facet as usize;
                if best.is_none_or(|b| h.t < b.t || (h.t == b.t && facet < b.facet)) {
                    best = Some(RayHit {
                        t: h.t,
                        facet,
                        barycentric: h.barycentric,
                    });
                    ray32.tmax = p.s_bound(h.t);
                }
            }
            true
        });
        best
    }

    /// Some hit of `ray` (whichever the traversal meets first), or `None`:
    /// the cheapest occlusion test.
    #[must_use]
    pub fn any_hit(&self, ray: &Ray) -> Option<RayHit> {
        let mut prepared = Prepared::new(self, ray)?;
        let mut found = None;
        let facets = self.leaf_facets();
        self.traverse(&mut prepared, |node_range, p, _| {
            for f in &facets[node_range] {
                if let Some(h) = p.sheared.intersect(f.corners, 0.0, p.max_t) {
                    found = Some(RayHit {
                        t: h.t,
                        facet: f.facet as usize,
                        barycentric: h.barycentric,
                    });
                    return false;
                }
            }
            true
        });
        found
    }

    /// Every hit of `ray`, sorted by `t` then facet, into `hits` (cleared
    /// first; reuse it across calls to avoid allocating). A ray through a
    /// side or corner shared by several facets reports each facet it hits.
    pub fn all_hits(&self, ray: &Ray, hits: &mut Vec<RayHit>) {
        hits.clear();
        let Some(mut prepared) = Prepared::new(self, ray) else {
            return;
        };
        let facets = self.leaf_facets();
        self.traverse(&mut prepared, |node_range, p, _| {
            for f in &facets[node_range] {
                if let Some(h) = p.sheared.intersect(f.corners, 0.0, p.max_t) {
                    hits.push(RayHit {
                        t: h.t,
                        facet: f.facet as usize,
                        barycentric: h.barycentric,
                    });
                }
            }
            true
        });
        hits.sort_unstable_by(|a, b| a.t.total_cmp(&b.t).then(a.facet.cmp(&b.facet)));
    }

    /// Runs obvhs's traversal; `leaf` gets each reached leaf's facet range,
    /// the prepared ray and the `f32` ray (to shorten), and returns `false` to stop.
    fn traverse(
        &self,
        prepared: &mut Prepared,
        mut leaf: impl FnMut(std::ops::Range<usize>, &Prepared, &mut Ray32) -> bool,
    ) {
        let ray32 = prepared.ray32;
        let p = &*prepared;
        let mut hit = RayHit32::none();
        let mut visit = |node: &obvhs::bvh2::node::Bvh2Node, ray: &mut Ray32, _: &mut RayHit32| {
            let start = node.first_index as usize;
            leaf(start..start + node.prim_count as usize, p, ray)
        };
        fast_stack!(u32, (64, 128), self.depth(), stack, {
            self.obvhs()
                .ray_traverse_dynamic(&mut stack, ray32, &mut hit, &mut visit);
        });
    }
}
