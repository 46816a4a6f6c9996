//! Exact `f64` tests on one triangle: the closest point to a point (Ericson,
//! *Real-Time Collision Detection*, 2005, §5.1.5), the signed solid angle
//! (van Oosterom & Strackee, *The solid angle of a plane triangle*, IEEE TBME
//! 1983) and a watertight ray intersection (Woop, Benthin & Wald,
//! *Watertight ray/triangle intersection*, JCGT 2013).
//!
//! Each routine is the one and only implementation of its test: the tree
//! traversals and the brute-force references both call it, so their results
//! agree bit for bit.

use glam::DVec3;

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
pub(crate) use avx2::solid_angle_terms_avx2;

/// The part of a triangle that holds the closest point.
///
/// Corners are numbered 0, 1, 2 in the facet's order; side `s` runs from
/// corner `s` to corner `(s + 1) % 3`, as the half-edges of
/// [`surface_core::Connectivity`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Feature {
    /// A corner, `0..3`.
    Vertex(u8),
    /// A side, `0..3`, from corner `s` to corner `(s + 1) % 3`, excluding its ends.
    Edge(u8),
    /// The interior of the triangle.
    Face,
}

/// The closest point of one triangle to a query point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleClosest {
    /// The closest point on the triangle.
    pub point: DVec3,
    /// `|p − point|²`, computed as `(p − point) · (p − point)`.
    pub squared_distance: f64,
    /// The feature that holds `point`.
    pub feature: Feature,
}

/// `num / den` when `den > 0`, else 0 (the start of a zero-length side).
#[inline(always)]
pub(crate) fn ratio(num: f64, den: f64) -> f64 {
    if den > 0.0 {
        (num / den).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// The closest point of segment `a b` (side `side`) to `p`.
#[inline]
fn closest_on_side(p: DVec3, a: DVec3, b: DVec3, side: u8) -> (DVec3, Feature) {
    let ab = b - a;
    let t = ratio((p - a).dot(ab), ab.dot(ab));
    if t <= 0.0 {
        (a, Feature::Vertex(side))
    } else if t >= 1.0 {
        (b, Feature::Vertex((side + 1) % 3))
    } else {
        (a + ab * t, Feature::Edge(side))
    }
}

/// The dot products of a triangle's sides `ab = b − a` and `ac = c − a`
/// that the closest-point test uses for every query point, computed once
/// per triangle ([`Sides::of`]; the tree keeps them with its facets).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Sides {
    /// `ab · ab`.
    ab_ab: f64,
    /// `ab · ac`.
    ab_ac: f64,
    /// `ac · ac`.
    ac_ac: f64,
    /// The squared distance `|p − a|²` below which the signs of Ericson's
    /// `va`, `vb`, `vc` cannot be rounding noise (see `closest_feature`);
    /// negative for a triangle without area, NaN when not finite.
    trusted: f64,
}

impl Sides {
    /// The products of `[a, b, c]`'s sides.
    #[inline]
    pub(crate) fn of([a, b, c]: [DVec3; 3]) -> Self {
        let (ab, ac) = (b - a, c - a);
        let (ab_ab, ab_ac, ac_ac) = (ab.dot(ab), ab.dot(ac), ac.dot(ac));
        // The terms of `va + vb + vc` are at most |ab||ac|(3|ap| + L)², with
        // L = |ab| + |ac|, which is at most |ab||ac|(18|ap|² + 2L²); the sum
        // itself, |ab × ac|², exceeds four times `SLIVER` times that below
        // `trusted`, so rounding (a few ε of the terms) cannot flip it.
        let (lab, lac) = (ab_ab.sqrt(), ac_ac.sqrt());
        let area2 = ab.cross(ac).length_squared();
        let trusted = if area2 > 0.0 {
            (area2 / (4.0 * SLIVER * lab * lac) - 2.0 * (lab + lac).powi(2)) / 18.0
        } else {
            -1.0
        };
        Self {
            ab_ab,
            ab_ac,
            ac_ac,
            trusted,
        }
    }
}

/// The closest point of triangle `[a, b, c]` to `p`, by Voronoi regions
/// (Ericson 2005, `ClosestPtPointTriangle`).
///
/// Degenerate triangles (zero area, including repeated corners) are handled:
/// the closest point is then taken over the three sides.
#[must_use]
#[inline]
pub fn closest_point_on_triangle(p: DVec3, corners: [DVec3; 3]) -> TriangleClosest {
    closest_with_sides(p, corners, Sides::of(corners))
}

/// [`closest_point_on_triangle`] with the side products already computed
/// (`sides` must be `Sides::of(corners)`): the same operations, so the same
/// bits.
#[inline(always)]
pub(crate) fn closest_with_sides(p: DVec3, corners: [DVec3; 3], sides: Sides) -> TriangleClosest {
    let (point, feature) = closest_feature(p, corners, sides);
    let d = p - point;
    TriangleClosest {
        point,
        squared_distance: d.dot(d),
        feature,
    }
}

/// Ericson's region tests, with `ab · (p − b)`, `ac · (p − b)`,
/// `ab · (p − c)` and `ac · (p − c)` obtained from `ab · (p − a)` and
/// `ac · (p − a)` by subtracting the side products (`p − b = (p − a) − ab`).
///
/// The side and face regions rest on the signs of `va`, `vb`, `vc`, whose
/// sum is the doubled area squared. Within `Sides::trusted` of `a` those
/// signs are sound and Ericson's order of tests runs as it is. Farther, or on
/// a sliver, the corner regions (which rest on the dot products alone) are
/// tested first; then, when the sum is within rounding error of zero (the
/// signs are noise, as on a triangle without area), the nearest of the three
/// sides is taken, or the face point when its weights are valid and it is
/// nearer still.
#[inline(always)]
fn closest_feature(p: DVec3, [a, b, c]: [DVec3; 3], s: Sides) -> (DVec3, Feature) {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Feature::Vertex(0));
    }
    let d3 = d1 - s.ab_ab;
    let d4 = d2 - s.ab_ac;
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Feature::Vertex(1));
    }
    #[expect(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "NaN (a non-finite triangle) takes the guarded path"
    )]
    if !(ap.length_squared() < s.trusted) {
        return guarded(p, [a, b, c], [d1, d2, d3, d4, d1 - s.ab_ac, d2 - s.ac_ac]);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = ratio(d1, d1 - d3);
        return (a + ab * v, Feature::Edge(0));
    }
    let d5 = d1 - s.ab_ac;
    let d6 = d2 - s.ac_ac;
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Feature::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = ratio(d2, d2 - d6);
        return (a + ac * w, Feature::Edge(2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let w = ratio(d4 - d3, (d4 - d3) + (d5 - d6));
        return (b + (c - b) * w, Feature::Edge(1));
    }
    let sum = va + vb + vc;
    (a + ab * (vb / sum) + ac * (vc / sum), Feature::Face)
}

/// The rest of [`closest_feature`] where the signs of `va`, `vb`, `vc`
/// must be checked against their rounding error (`d` holds `d1 … d6`; the
/// corners `a` and `b` are already ruled out).
#[inline(never)]
fn guarded(p: DVec3, [a, b, c]: [DVec3; 3], [d1, d2, d3, d4, d5, d6]: [f64; 6]) -> (DVec3, Feature) {
    let (ab, ac) = (b - a, c - a);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Feature::Vertex(2));
    }
    let vc = d1 * d4 - d3 * d2;
    let vb = d5 * d2 - d1 * d6;
    let va = d3 * d6 - d5 * d4;
    let sum = va + vb + vc;
    let terms = (d1 * d4).abs()
        + (d3 * d2).abs()
        + (d5 * d2).abs()
        + (d1 * d6).abs()
        + (d3 * d6).abs()
        + (d5 * d4).abs();
    if !(sum > SLIVER * terms && sum.is_finite()) {
        let side = closest_on_sides(p, a, b, c);
        // With `va`, `vb`, `vc` all non-negative the weights below are a
        // convex combination: the face point is on the triangle, so it is an
        // upper bound, never nearer than the truth.
        if sum > 0.0 && sum.is_finite() && va >= 0.0 && vb >= 0.0 && vc >= 0.0 {
            let face = a + ab * (vb / sum) + ac * (vc / sum);
            if (p - face).length_squared() < (p - side.0).length_squared() {
                return (face, Feature::Face);
            }
        }
        return side;
    }
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return (a + ab * ratio(d1, d1 - d3), Feature::Edge(0));
    }
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return (a + ac * ratio(d2, d2 - d6), Feature::Edge(2));
    }
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let w = ratio(d4 - d3, (d4 - d3) + (d5 - d6));
        return (b + (c - b) * w, Feature::Edge(1));
    }
    (a + ab * (vb / sum) + ac * (vc / sum), Feature::Face)
}

/// `sum` below this fraction of the magnitude of its terms is rounding noise
/// (64 units of `f64` rounding: each term carries a few roundings of its own
/// factors).
const SLIVER: f64 = 64.0 * f64::EPSILON;

/// The closest point of the three sides of `[a, b, c]` to `p` (the nearest
/// side first found wins ties).
#[inline(never)]
fn closest_on_sides(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> (DVec3, Feature) {
    let mut best = closest_on_side(p, a, b, 0);
    let mut best_d2 = (p - best.0).length_squared();
    for (x, y, s) in [(b, c, 1), (c, a, 2)] {
        let cand = closest_on_side(p, x, y, s);
        let d2 = (p - cand.0).length_squared();
        if d2 < best_d2 {
            best = cand;
            best_d2 = d2;
        }
    }
    best
}

/// The signed solid angle of triangle `[a, b, c]` seen from `p`, in
/// steradians, in `[−2π, 2π]` (van Oosterom & Strackee 1983):
/// `Ω = 2 atan2(A · (B × C), |A||B||C| + (A·B)|C| + (B·C)|A| + (C·A)|B|)` with
/// `A = a − p`, … It is positive when `p` is behind the triangle (on the side
/// opposite to its right-hand normal), so the solid angles of a closed,
/// outward-oriented surface sum to 4π at an inside point.
#[must_use]
#[inline]
pub fn solid_angle(p: DVec3, corners: [DVec3; 3]) -> f64 {
    let (det, den) = solid_angle_terms(p, corners);
    2.0 * det.atan2(den)
}

/// [`solid_angle`] with the crate's own branch-free `atan2` (within a few
/// units in the last place of `f64::atan2`; the same bits in AVX2), for
/// the near leaves of the fast winding number.
#[inline]
pub(crate) fn solid_angle_fast(p: DVec3, corners: [DVec3; 3]) -> f64 {
    let (det, den) = solid_angle_terms(p, corners);
    2.0 * crate::atan::atan2(det, den)
}

/// The arguments `(det, den)` of the `atan2` in [`solid_angle`].
#[inline(always)]
fn solid_angle_terms(p: DVec3, [a, b, c]: [DVec3; 3]) -> (f64, f64) {
    let (a, b, c) = (a - p, b - p, c - p);
    let (la, lb, lc) = (a.length(), b.length(), c.length());
    let det = a.dot(b.cross(c));
    let den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    (det, den)
}

/// A hit of a ray with one triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TriangleHit {
    /// The ray parameter: the hit point is `origin + t · direction`.
    pub t: f64,
    /// The weights of corners 0, 1, 2 (non-negative, summing to 1 up to rounding).
    pub barycentric: [f64; 3],
}

/// The ray in the sheared frame of Woop et al. 2013: the axis permutation
/// and shear that map the direction to +z.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ShearedRay {
    origin: DVec3,
    k: [usize; 3],
    shear: DVec3,
}

impl ShearedRay {
    /// Prepares `origin + t · direction`; `None` for a zero or non-finite direction.
    pub(crate) fn new(origin: DVec3, direction: DVec3) -> Option<Self> {
        if !direction.is_finite() || !origin.is_finite() || direction == DVec3::ZERO {
            return None;
        }
        let abs = direction.abs();
        let kz = if abs.x >= abs.y && abs.x >= abs.z {
            0
        } else if abs.y >= abs.z {
            1
        } else {
            2
        };
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if direction[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let dz = direction[kz];
        Some(Self {
            origin,
            k: [kx, ky, kz],
            shear: DVec3::new(direction[kx] / dz, direction[ky] / dz, 1.0 / dz),
        })
    }

    /// The watertight intersection with triangle `[a, b, c]` for `t` in
    /// `[t_min, t_max]`, two-sided. Neighbouring triangles compute the edge
    /// functions of a shared side from the same operands with opposite signs,
    /// so a ray through a shared side or corner hits at least one of them.
    #[inline]
    pub(crate) fn intersect(&self, [a, b, c]: [DVec3; 3], t_min: f64, t_max: f64) -> Option<TriangleHit> {
        let [kx, ky, kz] = self.k;
        let s = self.shear;
        let (a, b, c) = (a - self.origin, b - self.origin, c - self.origin);
        let ax = a[kx] - s.x * a[kz];
        let ay = a[ky] - s.y * a[kz];
        let bx = b[kx] - s.x * b[kz];
        let by = b[ky] - s.y * b[kz];
        let cx = c[kx] - s.x * c[kz];
        let cy = c[ky] - s.y * c[kz];
        let u = cx * by - cy * bx;
        let v = ax * cy - ay * cx;
        let w = bx * ay - by * ax;
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let t_scaled = u * (s.z * a[kz]) + v * (s.z * b[kz]) + w * (s.z * c[kz]);
        let t = t_scaled / det;
        if !(t >= t_min && t <= t_max) {
            return None;
        }
        Some(TriangleHit {
            t,
            barycentric: [u / det, v / det, w / det],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: [DVec3; 3] = [DVec3::ZERO, DVec3::X, DVec3::Y];

    #[test]
    fn closest_point_regions_match_hand_computed_values() {
        let c = closest_point_on_triangle(DVec3::new(0.25, 0.25, 2.0), T);
        assert_eq!(
            (c.point, c.squared_distance, c.feature),
            (DVec3::new(0.25, 0.25, 0.0), 4.0, Feature::Face)
        );
        let c = closest_point_on_triangle(DVec3::new(-1.0, -1.0, 0.0), T);
        assert_eq!((c.point, c.feature), (DVec3::ZERO, Feature::Vertex(0)));
        let c = closest_point_on_triangle(DVec3::new(2.0, -0.5, 0.0), T);
        assert_eq!((c.point, c.feature), (DVec3::X, Feature::Vertex(1)));
        let c = closest_point_on_triangle(DVec3::new(0.5, -1.0, 0.0), T);
        assert_eq!(
            (c.point, c.squared_distance, c.feature),
            (DVec3::new(0.5, 0.0, 0.0), 1.0, Feature::Edge(0))
        );
        let c = closest_point_on_triangle(DVec3::new(1.0, 1.0, 0.0), T);
        assert_eq!(
            (c.point, c.feature),
            (DVec3::new(0.5, 0.5, 0.0), Feature::Edge(1))
        );
        let c = closest_point_on_triangle(DVec3::new(-1.0, 0.5, 0.0), T);
        assert_eq!(
            (c.point, c.feature),
            (DVec3::new(0.0, 0.5, 0.0), Feature::Edge(2))
        );
    }

    #[test]
    fn degenerate_triangles_give_the_closest_side() {
        let line = [DVec3::ZERO, DVec3::X, DVec3::X * 2.0];
        let c = closest_point_on_triangle(DVec3::new(1.5, 1.0, 0.0), line);
        assert_eq!((c.point, c.squared_distance), (DVec3::new(1.5, 0.0, 0.0), 1.0));
        let dot = [DVec3::ONE; 3];
        let c = closest_point_on_triangle(DVec3::ZERO, dot);
        assert_eq!((c.point, c.squared_distance), (DVec3::ONE, 3.0));
        // A repeated corner in any place: the closest point is on the segment.
        let (o, x, p) = (DVec3::ZERO, DVec3::X, DVec3::new(0.5, 1.0, 0.0));
        for corners in [[o, o, x], [o, x, o], [x, o, o], [o, x, x], [x, o, x], [x, x, o]] {
            let c = closest_point_on_triangle(p, corners);
            assert_eq!(
                (c.point, c.squared_distance),
                (DVec3::new(0.5, 0.0, 0.0), 1.0),
                "{corners:?}"
            );
        }
    }

    /// The distance from `p` to segment `a b`, by projection.
    fn segment_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
        let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
        p.distance(a + (b - a) * t)
    }

    #[test]
    fn slivers_are_as_near_as_their_nearest_side() {
        // Corners collinear up to a tiny offset: the triangle's distance is
        // within the offset of the nearest side's, an independent reference.
        let mut rng = surface_testkit::Rng::new(11);
        for round in 0..20_000 {
            let a = rng.cube();
            let b = rng.cube();
            let t = rng.unit() * 1.4 - 0.2;
            let offset = rng.direction() * (a.distance(b) * 10f64.powf(-9.0 - 7.0 * rng.unit()));
            let c = a + (b - a) * t + offset;
            let p = rng.cube() * 2.0;
            let got = closest_point_on_triangle(p, [a, b, c]);
            let side = segment_distance(p, a, b)
                .min(segment_distance(p, b, c))
                .min(segment_distance(p, c, a));
            let tol = 1e-12 * (1.0 + p.length());
            let d = got.squared_distance.sqrt();
            assert!(
                d <= side + tol && d >= side - offset.length() - tol,
                "round {round}: {d} against sides {side} ({a} {b} {c} {p})"
            );
        }
    }

    #[test]
    fn solid_angle_of_an_octant_is_an_eighth_of_the_sphere() {
        let oct = [DVec3::X, DVec3::Y, DVec3::Z];
        let omega = solid_angle(DVec3::ZERO, oct);
        assert!((omega - 4.0 * std::f64::consts::PI / 8.0).abs() < 1e-15);
        assert!((solid_angle(DVec3::ZERO, [DVec3::X, DVec3::Z, DVec3::Y]) + omega).abs() < 1e-15);
    }

    #[test]
    fn ray_hits_report_t_and_barycentrics() {
        let ray = ShearedRay::new(DVec3::new(0.25, 0.5, 1.0), -DVec3::Z).unwrap();
        let hit = ray.intersect(T, 0.0, f64::INFINITY).unwrap();
        assert_eq!(hit.t, 1.0);
        assert_eq!(hit.barycentric, [0.25, 0.25, 0.5]);
        assert!(ray.intersect(T, 0.0, 0.5).is_none());
        let miss = ShearedRay::new(DVec3::new(1.0, 1.0, 1.0), -DVec3::Z).unwrap();
        assert!(miss.intersect(T, 0.0, f64::INFINITY).is_none());
        assert!(ShearedRay::new(DVec3::ZERO, DVec3::ZERO).is_none());
    }
}
