//! The local operations of an [`EditMesh`]: edge split, collapse and flip,
//! each with the test that says whether it keeps the mesh valid.
//!
//! The topological conditions are those of Hoppe et al., "Mesh
//! optimization" (SIGGRAPH 1993): a collapse must satisfy the link
//! condition, a flip must not create an edge that already exists. The
//! geometric conditions (no fold-over, no sliver below a quality floor) are
//! checked on the facets the operation changes, nowhere else.

use glam::DVec3;
use surface_bvh::closest_point_on_triangle;

use crate::edit::{EditMesh, NONE, next, prev};

/// A triangle's shape quality, `4√3 · area / (sum of squared edge
/// lengths)`: 1 for an equilateral triangle, 0 for a degenerate one.
#[must_use]
pub fn triangle_quality(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let area2 = (b - a).cross(c - a).length();
    let sum = (b - a).length_squared() + (c - b).length_squared() + (a - c).length_squared();
    if sum > 0.0 {
        2.0 * 3f64.sqrt() * area2 / sum
    } else {
        0.0
    }
}

/// The geometric limits an operation must respect.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EditLimits {
    /// A changed facet's normal may turn by less than this angle, in
    /// radians (a fold-over turns it by more than 90°).
    pub max_normal_turn: f64,
    /// A changed facet's [`triangle_quality`] must be at least this, or at
    /// least that of the worst facet it replaces.
    pub min_quality: f64,
    /// The farthest an operation may move the surface, as a share of the
    /// bounding-box diagonal: the points it takes off the surface (a
    /// collapsed vertex, a flipped edge's midpoint, a relaxed vertex's old
    /// place) must lie this near the facets that replace them. Infinite
    /// for no check.
    pub max_deviation: f64,
}

impl EditLimits {
    /// No facet turns by 60° or more; no facet below quality 0.05 (a
    /// smallest angle of about 1.7°) unless it improves on the facets it
    /// replaces.
    pub const DEFAULT: Self = Self {
        max_normal_turn: std::f64::consts::FRAC_PI_3,
        min_quality: 0.05,
        max_deviation: f64::INFINITY,
    };

    /// [`EditLimits::DEFAULT`], and the surface moves by at most 0.2% of
    /// the bounding-box diagonal per operation (what a remeshing uses, so
    /// that tips and ridges survive).
    pub const REMESH: Self = Self {
        max_deviation: 2e-3,
        ..Self::DEFAULT
    };
}

impl EditMesh {
    /// Splits the edge of `h` at `p`, adding one vertex and one or two
    /// facets; both halves keep the edge's feature flag. Returns the new
    /// vertex.
    pub fn split(&mut self, h: u32, p: DVec3) -> u32 {
        let m = self.positions.len() as u32;
        self.positions.push(p);
        self.locked.push(false);
        self.frozen.push(false);
        self.origin.push(NONE);
        self.vertex_out.push(NONE);
        self.live_vertices += 1;
        let feature = self.feature[h as usize];
        let t = self.twin[h as usize];
        let (h1, h2) = (next(h), prev(h));
        let (a, b, c) = (self.tail(h), self.head(h), self.tail(h2));
        debug_assert!(a != m && b != m && c != m);
        // Facet f = (a, b, c) becomes (a, m, c); the new facet (m, b, c) follows.
        let n0 = self.add_facet([m, b, c]);
        let (n1, n2) = (n0 + 1, n0 + 2);
        self.corner_vertex[h1 as usize] = m;
        self.link(n1, self.twin[h1 as usize]);
        self.feature[n1 as usize] = self.feature[h1 as usize];
        self.feature[h1 as usize] = false;
        self.link(n2, h1);
        self.feature[n0 as usize] = feature;
        if self.vertex_out[b as usize] == h1 {
            self.vertex_out[b as usize] = n1;
        }
        if t == NONE {
            self.twin[h as usize] = NONE;
            self.twin[n0 as usize] = NONE;
            self.vertex_out[m as usize] = n0;
        } else {
            let (t1, t2) = (next(t), prev(t));
            let d = self.tail(t2);
            // Facet g = (b, a, d) becomes (b, m, d); the new facet (m, a, d) follows.
            let k0 = self.add_facet([m, a, d]);
            let (k1, k2) = (k0 + 1, k0 + 2);
            self.corner_vertex[t1 as usize] = m;
            self.link(k1, self.twin[t1 as usize]);
            self.feature[k1 as usize] = self.feature[t1 as usize];
            self.feature[t1 as usize] = false;
            self.link(k2, t1);
            self.feature[k0 as usize] = feature;
            if self.vertex_out[a as usize] == t1 {
                self.vertex_out[a as usize] = k1;
            }
            self.link(h, k0);
            self.link(n0, t);
            self.vertex_out[m as usize] = h1;
        }
        debug_assert_eq!(self.validate_around(m), Ok(()));
        m
    }

    /// Appends a live facet with corners `v` (twins unset, features off)
    /// and returns its first corner.
    fn add_facet(&mut self, v: [u32; 3]) -> u32 {
        let c = self.corner_vertex.len() as u32;
        self.corner_vertex.extend_from_slice(&v);
        self.twin.extend_from_slice(&[NONE; 3]);
        self.feature.extend_from_slice(&[false; 3]);
        self.facet_alive.push(true);
        self.live_facets += 1;
        c
    }

    /// Makes `h` and `t` twins (`t` may be `NONE`, leaving `h` on the boundary).
    fn link(&mut self, h: u32, t: u32) {
        self.twin[h as usize] = t;
        if t != NONE {
            self.twin[t as usize] = h;
        }
    }

    /// Whether collapsing `h` (removing its tail, keeping its head) keeps
    /// the mesh a manifold: the link condition, no interior edge between two
    /// boundary vertices, and more than a tetrahedron left of a closed part.
    #[must_use]
    pub fn collapse_is_topologically_ok(&self, h: u32) -> bool {
        let (u, v) = (self.tail(h), self.head(h));
        let t = self.twin[h as usize];
        if t != NONE && self.is_boundary_vertex(u) && self.is_boundary_vertex(v) {
            return false;
        }
        let c = self.tail(prev(h));
        let d = if t == NONE { NONE } else { self.tail(prev(t)) };
        // The link condition: u and v share no neighbour but c and d.
        let mut shared = 0;
        for w in self.neighbours(u) {
            if w != v && self.neighbours(v).any(|x| x == w) {
                if w != c && w != d {
                    return false;
                }
                shared += 1;
            }
        }
        let expected = if t == NONE { 1 } else { 2 };
        if shared != expected {
            return false;
        }
        // A facet whose other two edges are both on the boundary would leave
        // its opposite vertex dangling.
        if self.twin[next(h) as usize] == NONE && self.twin[prev(h) as usize] == NONE {
            return false;
        }
        if t != NONE && self.twin[next(t) as usize] == NONE && self.twin[prev(t) as usize] == NONE {
            return false;
        }
        // A closed tetrahedron has nothing left to collapse.
        !(self.valence(u) <= 3 && self.valence(v) <= 3 && t != NONE)
    }

    /// The distance from `point` to the nearest facet around `u` or `v`
    /// once the edge of `h` (tail `u`, head `v`) has collapsed to `p`.
    #[must_use]
    pub fn collapse_deviation(&self, h: u32, p: DVec3, point: DVec3) -> f64 {
        let (u, v) = (self.tail(h), self.head(h));
        let mut best = f64::INFINITY;
        for (w, other) in [(u, v), (v, u)] {
            self.for_each_moved_facet(w, other, |mesh, g| {
                let (b, c) = (mesh.position(mesh.head(g)), mesh.position(mesh.tail(prev(g))));
                best = best.min(closest_point_on_triangle(point, [p, b, c]).squared_distance);
            });
        }
        best.sqrt()
    }

    /// The distance from `point` to the nearest facet around `v` once `v`
    /// has moved to `p`.
    #[must_use]
    pub fn move_deviation(&self, v: u32, p: DVec3, point: DVec3) -> f64 {
        let mut best = f64::INFINITY;
        for g in self.outgoing(v) {
            let (b, c) = (self.position(self.head(g)), self.position(self.tail(prev(g))));
            best = best.min(closest_point_on_triangle(point, [p, b, c]).squared_distance);
        }
        best.sqrt()
    }

    /// The distance from the midpoint of the edge of `h` to the two facets
    /// that a flip of it would make.
    #[must_use]
    pub fn flip_deviation(&self, h: u32) -> f64 {
        let t = self.twin[h as usize];
        let (a, b) = (self.position(self.tail(h)), self.position(self.head(h)));
        let (c, d) = (
            self.position(self.tail(prev(h))),
            self.position(self.tail(prev(t))),
        );
        let m = 0.5 * (a + b);
        let first = closest_point_on_triangle(m, [c, a, d]).squared_distance;
        first
            .min(closest_point_on_triangle(m, [d, b, c]).squared_distance)
            .sqrt()
    }

    /// Whether moving `u` to `p` after collapsing `h` (tail `u`, head `v`)
    /// folds or spoils a facet: each facet around `u` that survives is
    /// tested against `limits`.
    #[must_use]
    pub fn collapse_is_geometrically_ok(&self, h: u32, p: DVec3, limits: &EditLimits) -> bool {
        let (u, v) = (self.tail(h), self.head(h));
        let cos = limits.max_normal_turn.cos();
        let mut ok = true;
        self.for_each_moved_facet(u, v, |mesh, g| {
            ok = ok && mesh.facet_survives_move(g, u, p, cos, limits.min_quality);
        });
        if !ok {
            return false;
        }
        self.for_each_moved_facet(v, u, |mesh, g| {
            ok = ok && mesh.facet_survives_move(g, v, p, cos, limits.min_quality);
        });
        ok
    }

    /// Calls `f` for every facet around `u` that does not contain `v`.
    fn for_each_moved_facet(&self, u: u32, v: u32, mut f: impl FnMut(&Self, u32)) {
        for g in self.outgoing(u) {
            let [a, b, c] = self.facet_vertices(g / 3);
            if a != v && b != v && c != v {
                f(self, g);
            }
        }
    }

    /// Whether the facet of corner `g` (at vertex `w`) stays acceptable when
    /// `w` moves to `p`: its normal turns by less than the angle whose
    /// cosine is `cos`, and its quality stays above `min_quality` (or does
    /// not drop).
    pub(crate) fn facet_survives_move(&self, g: u32, w: u32, p: DVec3, cos: f64, min_quality: f64) -> bool {
        debug_assert_eq!(self.tail(g), w);
        let (b, c) = (self.position(self.head(g)), self.position(self.tail(prev(g))));
        let a = self.position(w);
        let before = (b - a).cross(c - a);
        let after = (b - p).cross(c - p);
        let (nb, na) = (before.normalize_or_zero(), after.normalize_or_zero());
        if na == DVec3::ZERO {
            return false;
        }
        if nb != DVec3::ZERO && nb.dot(na) < cos {
            return false;
        }
        let q = triangle_quality(p, b, c);
        q >= min_quality || q >= triangle_quality(a, b, c)
    }

    /// Collapses the edge of `h`: its tail is removed, its head moves to
    /// `p`, and the one or two facets along the edge disappear. The caller
    /// checks [`EditMesh::collapse_is_topologically_ok`] first. A feature
    /// edge merged with another keeps the flag if either had it.
    pub fn collapse(&mut self, h: u32, p: DVec3) {
        debug_assert!(self.collapse_is_topologically_ok(h));
        let (u, v) = (self.tail(h), self.head(h));
        let t = self.twin[h as usize];
        // Relabel u's corners as v (the two facets to go included; they die next).
        let corners: Vec<u32> = self.outgoing(u).collect();
        for &g in &corners {
            self.corner_vertex[g as usize] = v;
        }
        // Per vertex whose outgoing half-edge may die: live half-edges leaving it.
        let mut touched: Vec<(u32, [u32; 2])> = Vec::with_capacity(4);
        for dying in [h, t] {
            if dying == NONE {
                continue;
            }
            let (d1, d2) = (next(dying), prev(dying));
            let x = self.twin[d1 as usize];
            let y = self.twin[d2 as usize];
            let feature = self.feature[d1 as usize] || self.feature[d2 as usize];
            self.link_or_clear(x, y);
            for e in [x, y] {
                if e != NONE {
                    self.feature[e as usize] = feature;
                }
            }
            let c = self.tail(d2);
            touched.push((v, [y, if x == NONE { NONE } else { next(x) }]));
            touched.push((c, [x, if y == NONE { NONE } else { next(y) }]));
            self.facet_alive[dying as usize / 3] = false;
            self.live_facets -= 1;
            for c in [dying, d1, d2] {
                self.twin[c as usize] = NONE;
            }
        }
        self.positions[v as usize] = p;
        self.vertex_out[u as usize] = NONE;
        self.live_vertices -= 1;
        for (w, hints) in touched {
            self.repair_out(w, hints);
        }
        debug_assert_eq!(self.validate_around(v), Ok(()));
    }

    /// Makes `x` and `y` twins, or puts either on the boundary when the other
    /// is `NONE`.
    fn link_or_clear(&mut self, x: u32, y: u32) {
        if x != NONE {
            self.twin[x as usize] = y;
        }
        if y != NONE {
            self.twin[y as usize] = x;
        }
    }

    /// Resets `w`'s outgoing half-edge to a live one, the boundary one when
    /// `w` is on the boundary; `hints` are half-edges that may leave it.
    fn repair_out(&mut self, w: u32, hints: [u32; 2]) {
        let leaves = |h: u32| h != NONE && self.is_halfedge_alive(h) && self.tail(h) == w;
        let mut start = self.vertex_out[w as usize];
        if !leaves(start) {
            start = hints.into_iter().find(|&h| leaves(h)).unwrap_or(NONE);
        }
        if start == NONE {
            start = self.find_live_outgoing(w);
        }
        // Rotate backwards (cw) to the boundary, if there is one.
        let mut h = start;
        for _ in 0..self.corner_vertex.len() {
            let t = self.twin[h as usize];
            if t == NONE {
                break;
            }
            let cw = next(t);
            if cw == start {
                break;
            }
            h = cw;
        }
        self.vertex_out[w as usize] = h;
    }

    /// Any live half-edge leaving `w`, by a scan (a fallback the hints of a
    /// collapse make unnecessary).
    fn find_live_outgoing(&self, w: u32) -> u32 {
        (0..self.corner_vertex.len() as u32)
            .rev()
            .find(|&g| self.is_halfedge_alive(g) && self.tail(g) == w)
            .unwrap_or(NONE)
    }

    /// Whether flipping the edge of `h` is possible: an interior edge whose
    /// flipped diagonal does not exist yet, between vertices that keep at
    /// least three edges.
    #[must_use]
    pub fn flip_is_topologically_ok(&self, h: u32) -> bool {
        let t = self.twin[h as usize];
        if t == NONE {
            return false;
        }
        let (a, b) = (self.tail(h), self.head(h));
        let (c, d) = (self.tail(prev(h)), self.tail(prev(t)));
        if c == d || self.valence(a) <= 3 || self.valence(b) <= 3 {
            return false;
        }
        !self.neighbours(c).any(|w| w == d)
    }

    /// Whether the two facets after flipping `h` respect `limits` (no
    /// fold-over against the facets they replace, no new sliver).
    #[must_use]
    pub fn flip_is_geometrically_ok(&self, h: u32, limits: &EditLimits) -> bool {
        let t = self.twin[h as usize];
        let (a, b) = (self.position(self.tail(h)), self.position(self.head(h)));
        let (c, d) = (
            self.position(self.tail(prev(h))),
            self.position(self.tail(prev(t))),
        );
        let old = [(b - a).cross(c - a), (a - b).cross(d - b)];
        let new = [(a - c).cross(d - c), (b - d).cross(c - d)];
        let old_n = (old[0] + old[1]).normalize_or_zero();
        for n in new {
            let n = n.normalize_or_zero();
            if n == DVec3::ZERO || (old_n != DVec3::ZERO && n.dot(old_n) < limits.max_normal_turn.cos()) {
                return false;
            }
        }
        let worst_old = triangle_quality(a, b, c).min(triangle_quality(b, a, d));
        let worst_new = triangle_quality(c, a, d).min(triangle_quality(d, b, c));
        worst_new >= limits.min_quality || worst_new >= worst_old
    }

    /// Flips the edge of `h` to join the two vertices opposite it. The
    /// caller checks [`EditMesh::flip_is_topologically_ok`] first. The new
    /// edge is not a feature.
    pub fn flip(&mut self, h: u32) {
        debug_assert!(self.flip_is_topologically_ok(h));
        let t = self.twin[h as usize];
        let (h1, h2, t1, t2) = (next(h), prev(h), next(t), prev(t));
        let (a, b) = (self.tail(h), self.head(h));
        let (c, d) = (self.tail(h2), self.tail(t2));
        let (tw_h1, tw_h2, tw_t1, tw_t2) = (
            self.twin[h1 as usize],
            self.twin[h2 as usize],
            self.twin[t1 as usize],
            self.twin[t2 as usize],
        );
        let (f_h1, f_h2, f_t1, f_t2) = (
            self.feature[h1 as usize],
            self.feature[h2 as usize],
            self.feature[t1 as usize],
            self.feature[t2 as usize],
        );
        // (a, b, c) becomes (c, a, d) and (b, a, d) becomes (d, b, c).
        for (corner, vertex) in [(h, c), (h1, a), (h2, d), (t, d), (t1, b), (t2, c)] {
            self.corner_vertex[corner as usize] = vertex;
        }
        self.link_or_clear(h, tw_h2);
        self.link_or_clear(h1, tw_t1);
        self.link_or_clear(t, tw_t2);
        self.link_or_clear(t1, tw_h1);
        self.link(h2, t2);
        for (corner, flag) in [
            (h, f_h2),
            (h1, f_t1),
            (t, f_t2),
            (t1, f_h1),
            (h2, false),
            (t2, false),
        ] {
            self.feature[corner as usize] = flag;
        }
        for (v, old, new) in [
            (a, [h, t1], h1),
            (b, [h1, t], t1),
            (c, [h2, h2], h),
            (d, [t2, t2], t),
        ] {
            if old.contains(&self.vertex_out[v as usize]) {
                self.vertex_out[v as usize] = new;
            }
        }
        debug_assert_eq!(self.validate_around(a), Ok(()));
    }

    /// A local check of the invariants near `v`, cheap enough for
    /// `debug_assert!` after every edit: the facets around `v` and their
    /// neighbours.
    pub(crate) fn validate_around(&self, v: u32) -> Result<(), String> {
        for h in self.outgoing(v) {
            for g in [h, next(h), prev(h)] {
                let t = self.twin[g as usize];
                if t != NONE && (self.twin[t as usize] != g || self.tail(t) != self.head(g)) {
                    return Err(format!("half-edge {g} and its twin {t} do not match"));
                }
                let w = self.tail(g);
                let out = self.vertex_out[w as usize];
                if out == NONE || !self.is_halfedge_alive(out) || self.tail(out) != w {
                    return Err(format!("vertex {w} has a bad outgoing half-edge"));
                }
            }
        }
        Ok(())
    }
}
