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
fn ratio(num: f64, den: f64) -> f64 {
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

/// The closest point of triangle `[a, b, c]` to `p`, by Voronoi regions
/// (Ericson 2005, `ClosestPtPointTriangle`).
///
/// Degenerate triangles (zero area, including repeated corners) are handled:
/// the closest point is then taken over the three sides.
#[must_use]
#[inline]
pub fn closest_point_on_triangle(p: DVec3, [a, b, c]: [DVec3; 3]) -> TriangleClosest {
    let (point, feature) = closest_feature(p, a, b, c);
    let d = p - point;
    TriangleClosest {
        point,
        squared_distance: d.dot(d),
        feature,
    }
}

#[inline(always)]
fn closest_feature(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> (DVec3, Feature) {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Feature::Vertex(0));
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Feature::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = ratio(d1, d1 - d3);
        return (a + ab * v, Feature::Edge(0));
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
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
    if sum > 0.0 && sum.is_finite() {
        let v = vb / sum;
        let w = vc / sum;
        return (a + ab * v + ac * w, Feature::Face);
    }
    // Zero area: the closest point lies on a side.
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
