//! Queries far from the mesh: points more than [`FAR`] half-extents of the
//! mesh's bounding box from its centre (in the max norm).
//!
//! Near the mesh, closest points compare squared distances and prune with
//! `f32` boxes, and solid angles multiply three lengths: exact enough there,
//! and fast. Far away none of it holds. A squared distance `|p − x|² ≈ R²`
//! tells candidates apart only to about `ε R` (on a unit mesh at `R = 10¹⁶`,
//! not at all: the facet taken as closest may lie on the far side, and its
//! pseudo-normal gives the wrong sign); the pruning slack, relative to the
//! coordinates, grows with `R` until nothing is pruned; squares overflow from
//! `R ≈ 1.3 × 10¹⁵⁴` (where all candidates tie at +∞ and the lowest index
//! wins) and the solid angle's products of three lengths from `10¹⁰²`.
//!
//! Far queries work in a [`Frame`]: coordinates relative to the box centre,
//! scaled by a power of two (exactly) so that the mesh is about unit size and
//! the point at most `2⁹⁶¹` away. Candidates are compared by the key
//! `x · (x − 2p)`, which is `|p − x|² − |p|²` in the frame, with rounding
//! relative to `|x| |p|` rather than `|p|²`; tree nodes are pruned by the
//! key's exact minimum over their box; the triangle test is Ericson's with
//! its region determinants in a form linear in `p` (no product of two dot
//! products with `p`, whose cancellation is what fails near the mesh's scale).
//! The solid angle takes its determinant as `(a − q) · ((b − a) × (c − a))`,
//! free of the cancellation of `A · (B × C)`, from vectors scaled to unit
//! size. Distances come from the difference vector with a scaled length.
//!
//! Points within [`FAR`] half-extents take the near paths, bit for bit as
//! they always have.

use glam::DVec3;
use surface_core::Aabb;

use crate::Feature;
use crate::triangle::ratio;

/// Points farther than this many half-extents of the mesh's box from its
/// centre, in the max norm, take the far paths (`2¹⁶`: there a squared
/// distance still resolves `2⁻³⁵` of the mesh, and beyond it the `f32`
/// pruning of the near search fades).
pub(crate) const FAR: f64 = 65536.0;

/// `2^e` for `e` in `-1022..=1023`.
fn pow2(e: i32) -> f64 {
    debug_assert!((-1022..=1023).contains(&e));
    f64::from_bits(((e + 1023) as u64) << 52)
}

/// The binary exponent of a finite `x > 0` (`-1023` for subnormals).
fn exponent(x: f64) -> i32 {
    ((x.to_bits() >> 52) & 0x7ff) as i32 - 1023
}

/// The centre and half-extent (half the longest side) of `bounds`.
fn centre_and_half(bounds: &Aabb) -> (DVec3, f64) {
    (bounds.center(), 0.5 * (bounds.max - bounds.min).max_element())
}

/// Whether the finite point `p` is far from a mesh with these bounds (never
/// for a non-finite point or an empty mesh).
#[inline]
pub(crate) fn is_far(bounds: Option<Aabb>, p: DVec3) -> bool {
    bounds.is_some_and(|b| {
        let (centre, half) = centre_and_half(&b);
        p.is_finite() && (p - centre).abs().max_element() > FAR * half
    })
}

/// `|d|` without overflow or underflow of the squares.
#[must_use]
pub(crate) fn length(d: DVec3) -> f64 {
    let m = d.abs().max_element();
    if m > pow2(500) {
        (d * pow2(-600)).length() * pow2(600)
    } else if m < pow2(-500) {
        (d * pow2(600)).length() * pow2(-600)
    } else {
        d.length()
    }
}

/// The distance `|d|` given `squared = d · d`: `√squared` when that is a
/// normal number (so exactly as it always was), else [`length`] (when the
/// square overflowed, underflowed or is zero).
#[inline]
pub(crate) fn distance(d: DVec3, squared: f64) -> f64 {
    if squared.is_normal() {
        squared.sqrt()
    } else {
        length(d)
    }
}

/// The sign-bearing `d · n` of a pseudo-normal test, scaled down first
/// when the plain product overflows (the sign is that of the exact value
/// either way; a finite plain product is returned as it is).
#[inline]
pub(crate) fn facing(d: DVec3, n: DVec3) -> f64 {
    let dot = d.dot(n);
    if dot.is_finite() {
        dot
    } else {
        (d * pow2(-600)).dot(n)
    }
}

/// The coordinates of a far query: `x ↦ (x − centre) · scale`, with `scale`
/// a power of two.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Frame {
    /// The centre of the mesh's bounding box.
    centre: DVec3,
    /// `2^k`: about one over the half-extent, less when the point would
    /// lie beyond `2⁹⁶¹`.
    scale: f64,
    /// The query point in the frame.
    p: DVec3,
}

impl Frame {
    /// The frame of `p` for a mesh with these bounds, `None` when `p` is not
    /// far (see [`is_far`]).
    pub(crate) fn of(bounds: Option<Aabb>, p: DVec3) -> Option<Self> {
        if !is_far(bounds, p) {
            return None;
        }
        let (centre, half) = centre_and_half(&bounds?);
        let u = p - centre;
        let reach = exponent(u.abs().max_element());
        let k = if half > 0.0 {
            (-exponent(half)).min(960 - reach)
        } else {
            -reach
        };
        let scale = pow2(k.clamp(-1000, 1000));
        Some(Self {
            centre,
            scale,
            p: u * scale,
        })
    }

    /// `x` in the frame.
    #[inline(always)]
    pub(crate) fn map(&self, x: DVec3) -> DVec3 {
        (x - self.centre) * self.scale
    }

    /// The least key (see [`key`]) over the box `[lo, hi]` (mapped into the
    /// frame): the key is a sum over axes, each least at the point's
    /// coordinate clamped to the box.
    #[inline]
    pub(crate) fn box_key(&self, lo: DVec3, hi: DVec3) -> f64 {
        let z = self.p.clamp(self.map(lo), self.map(hi));
        key(z, self.p)
    }

    /// A bound on the rounding of keys and box keys inside the box `[lo,
    /// hi]` holding the whole mesh: with `A` its largest coordinate in the
    /// frame and `P` the point's, keys are sums of three terms of at most
    /// `A (A + 2P)`, rounded to a few units of `2⁻⁵³` of that, and points
    /// computed on a facet lie within a few units of `2⁻⁵³ A` of its box,
    /// where the key's gradient is at most `2 (A + P)` per axis; `2⁻⁴⁰ A (A +
    /// P)` is far above both.
    pub(crate) fn margin(&self, lo: DVec3, hi: DVec3) -> f64 {
        let a = self.map(lo).abs().max(self.map(hi).abs()).max_element();
        let p = self.p.abs().max_element();
        a * (a + p) / 1_099_511_627_776.0
    }

    /// The closest point of the triangle `corners` to the query point: the
    /// region found in the frame, the point placed on the original corners
    /// (a corner exactly), and its key.
    #[inline]
    pub(crate) fn closest(&self, corners: [DVec3; 3]) -> FarClosest {
        let mapped = corners.map(|x| self.map(x));
        let place = place(self.p, mapped);
        let x = place.at(&mapped);
        FarClosest {
            key: key(x, self.p),
            point: place.at(&corners),
            feature: place.feature(),
        }
    }
}

/// `x · (x − 2p) = |p − x|² − |p|²`: orders points of the frame by their
/// distance to `p`.
#[inline(always)]
fn key(x: DVec3, p: DVec3) -> f64 {
    x.dot(x - 2.0 * p)
}

/// The closest point of one triangle to a far point.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FarClosest {
    /// Its key in the frame (smaller is nearer).
    pub key: f64,
    /// The point, in the mesh's coordinates.
    pub point: DVec3,
    /// The feature that holds it.
    pub feature: Feature,
}

/// Where on a triangle a closest point lies, with what places it there.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Place {
    /// A corner.
    Corner(u8),
    /// Side `side`, at `t` of the way from corner `from` to corner `to`.
    Side { side: u8, from: u8, to: u8, t: f64 },
    /// The interior, at `c₀ + (c₁ − c₀) v + (c₂ − c₀) w`.
    Face { v: f64, w: f64 },
}

impl Place {
    /// The point on the triangle `c`.
    #[inline(always)]
    fn at(self, c: &[DVec3; 3]) -> DVec3 {
        match self {
            Self::Corner(k) => c[k as usize],
            Self::Side { from, to, t, .. } => c[from as usize] + (c[to as usize] - c[from as usize]) * t,
            Self::Face { v, w } => c[0] + (c[1] - c[0]) * v + (c[2] - c[0]) * w,
        }
    }

    fn feature(self) -> Feature {
        match self {
            Self::Corner(k) => Feature::Vertex(k),
            Self::Side { side, .. } => Feature::Edge(side),
            Self::Face { .. } => Feature::Face,
        }
    }
}

/// Below this fraction of `|ab|² |ac|²`, `|ab × ac|²` makes a sliver whose
/// face weights are not to be trusted.
const SLIVER: f64 = 64.0 * f64::EPSILON;

/// Ericson's Voronoi-region test (`ClosestPtPointTriangle`) in the frame,
/// with `vc = |ab|² d2 − (ab·ac) d1`, `vb = |ac|² d1 − (ab·ac) d2` and
/// `va = |ab × ac|² − vb − vc` (the same values as Ericson's products
/// `d1 d4 − d3 d2`, … expanded: linear in `p`, so their rounding is relative
/// to `|ab|² |ap|` and not to `|ap|²`). Slivers, triangles without area and
/// face weights outside the triangle take the nearest side by key.
fn place(p: DVec3, [a, b, c]: [DVec3; 3]) -> Place {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return Place::Corner(0);
    }
    let (ab_ab, ab_ac, ac_ac) = (ab.dot(ab), ab.dot(ac), ac.dot(ac));
    let d3 = d1 - ab_ab;
    let d4 = d2 - ab_ac;
    if d3 >= 0.0 && d4 <= d3 {
        return Place::Corner(1);
    }
    let d5 = d1 - ab_ac;
    let d6 = d2 - ac_ac;
    if d6 >= 0.0 && d5 <= d6 {
        return Place::Corner(2);
    }
    let det = ab.cross(ac).length_squared();
    if !(det > SLIVER * ab_ab * ac_ac && det.is_finite()) {
        return on_sides(p, [a, b, c]);
    }
    let vc = ab_ab * d2 - ab_ac * d1;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let t = ratio(d1, ab_ab);
        return Place::Side {
            side: 0,
            from: 0,
            to: 1,
            t,
        };
    }
    let vb = ac_ac * d1 - ab_ac * d2;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let t = ratio(d2, ac_ac);
        return Place::Side {
            side: 2,
            from: 0,
            to: 2,
            t,
        };
    }
    let va = det - vb - vc;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let t = ratio(d4 - d3, (d4 - d3) + (d5 - d6));
        return Place::Side {
            side: 1,
            from: 1,
            to: 2,
            t,
        };
    }
    let (v, w) = (vb / det, vc / det);
    if v >= 0.0 && w >= 0.0 && v + w <= 1.0 {
        Place::Face { v, w }
    } else {
        on_sides(p, [a, b, c])
    }
}

/// The nearest (by key) of the closest points of the three sides (the
/// first found wins ties).
fn on_sides(p: DVec3, c: [DVec3; 3]) -> Place {
    let mut best = (f64::INFINITY, Place::Corner(0));
    for (side, from, to) in [(0u8, 0u8, 1u8), (1, 1, 2), (2, 2, 0)] {
        let (x, y) = (c[from as usize], c[to as usize]);
        let t = ratio((p - x).dot(y - x), (y - x).dot(y - x));
        let place = if t <= 0.0 {
            Place::Corner(from)
        } else if t >= 1.0 {
            Place::Corner(to)
        } else {
            Place::Side { side, from, to, t }
        };
        let k = key(place.at(&c), p);
        if k < best.0 {
            best = (k, place);
        }
    }
    best.1
}

/// The signed solid angle of `[a, b, c]` seen from `q`, as
/// [`solid_angle`](crate::solid_angle) defines it, for a far `q`: the
/// vectors `a − q`, … scaled by a power of two to unit size (no overflow),
/// and the determinant as `(a − q) · ((b − a) × (c − a))` (no cancellation
/// of terms of size `|a − q|³`), so the angle keeps its relative accuracy
/// and tends to 0 with the distance, as an underflow to 0 at worst.
pub(crate) fn solid_angle_far(q: DVec3, [a, b, c]: [DVec3; 3]) -> f64 {
    let (ra, rb, rc) = (a - q, b - q, c - q);
    let m = ra.abs().max(rb.abs()).max(rc.abs()).max_element();
    if m == 0.0 {
        return 0.0;
    }
    let s = pow2((-exponent(m)).clamp(-1000, 1000));
    let (ra, rb, rc) = (ra * s, rb * s, rc * s);
    let normal = (b - a).cross(c - a);
    let det = ra.dot(normal) * s * s;
    let (la, lb, lc) = (ra.length(), rb.length(), rc.length());
    let den = la * lb * lc + ra.dot(rb) * lc + rb.dot(rc) * la + rc.dot(ra) * lb;
    2.0 * det.atan2(den)
}

/// `r` scaled by a power of two to a largest coordinate in `[1, 2)`, with
/// that power (`r` finite and not zero).
#[inline]
pub(crate) fn unit_scaled(r: DVec3) -> (DVec3, f64) {
    let s = pow2((-exponent(r.abs().max_element())).clamp(-1000, 1000));
    (r * s, s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{closest_point_on_triangle, solid_angle};

    #[test]
    fn lengths_and_distances_survive_overflow_and_underflow() {
        for scale in [1e-300, 1e-160, 1.0, 1e160, 1e300] {
            let d = DVec3::new(3.0, -4.0, 12.0) * scale;
            let want = 13.0 * scale;
            assert!((length(d) - want).abs() <= 4.0 * f64::EPSILON * want, "{scale}");
            assert!(
                (distance(d, d.dot(d)) - want).abs() <= 4.0 * f64::EPSILON * want,
                "{scale}"
            );
        }
        let d = DVec3::new(0.3, 0.1, -0.2);
        assert_eq!(distance(d, d.dot(d)).to_bits(), d.length().to_bits());
        assert_eq!(length(DVec3::ZERO), 0.0);
        assert!(facing(DVec3::splat(f64::MAX), DVec3::new(1.0, 1.0, -1.5)) > 0.0);
        assert!(facing(DVec3::splat(-f64::MAX), DVec3::new(1.0, 1.0, -1.5)) < 0.0);
    }

    #[test]
    fn only_points_beyond_far_half_extents_are_far() {
        let b = Some(Aabb {
            min: DVec3::new(-1.0, 0.0, 2.0),
            max: DVec3::new(1.0, 0.5, 2.0),
        });
        let c = DVec3::new(0.0, 0.25, 2.0);
        assert!(!is_far(b, c + DVec3::X * FAR));
        assert!(is_far(b, c + DVec3::X * FAR * 1.000_001));
        assert!(!is_far(b, DVec3::splat(f64::INFINITY)) && !is_far(None, DVec3::splat(1e300)));
        for p in [
            DVec3::splat(1e300),
            DVec3::new(-f64::MAX, 3.0, f64::MAX),
            c + DVec3::Z * 1e6,
        ] {
            let f = Frame::of(b, p).unwrap();
            assert!(f.p.is_finite() && f.p.abs().max_element() < pow2(962), "{p}");
            assert!(f.map(DVec3::new(1.0, 0.5, 2.0)).abs().max_element() <= 2.0);
        }
    }

    #[test]
    fn far_triangle_test_agrees_with_ericson_where_both_are_sound() {
        // At 10⁵·¹ to 10⁸ sizes away the near test still resolves distances
        // to 10⁻⁸ of the triangle, far below the gaps between regions.
        let mut rng = surface_testkit::Rng::new(0x51f1_5eed);
        let b = Some(Aabb {
            min: DVec3::splat(-1.0),
            max: DVec3::splat(1.0),
        });
        let mut regions = [0usize; 3];
        for round in 0..20_000 {
            let t = [rng.cube(), rng.cube(), rng.cube()];
            let p = rng.direction() * 10f64.powf(5.1 + 2.9 * rng.unit());
            // Now and then straight above the face or a side, where the
            // closest point is not a corner.
            let p = match round % 3 {
                0 => p,
                1 => {
                    let n = (t[1] - t[0]).cross(t[2] - t[0]).normalize();
                    (t[0] + t[1] + t[2]) / 3.0 + n * p.length()
                }
                _ => {
                    let m = 0.5 * (t[0] + t[1]);
                    let out = (m - t[2]).reject_from(t[1] - t[0]).normalize();
                    m + out * p.length()
                }
            };
            let frame = Frame::of(b, p).unwrap();
            let far = frame.closest(t);
            let near = closest_point_on_triangle(p, t);
            let scale = p.length();
            let (df, dn) = (length(p - far.point), near.squared_distance.sqrt());
            assert!((df - dn).abs() <= 1e-12 * scale, "{round}: {df} vs {dn}");
            assert!(
                far.point.distance(near.point) <= 1e-6,
                "{round}: {far:?} vs {near:?}"
            );
            regions[match far.feature {
                Feature::Vertex(_) => 0,
                Feature::Edge(_) => 1,
                Feature::Face => 2,
            }] += 1;
        }
        assert!(regions.iter().all(|&n| n > 1000), "{regions:?}");
    }

    #[test]
    fn far_solid_angles_agree_with_the_plain_formula_and_scale() {
        let mut rng = surface_testkit::Rng::new(0xa9_1e);
        for _ in 0..5_000 {
            let t = [rng.cube(), rng.cube(), rng.cube()];
            let q = rng.direction() * 10f64.powf(1.0 + 3.0 * rng.unit());
            let (near, far) = (solid_angle(q, t), solid_angle_far(q, t));
            assert!(
                (near - far).abs() <= 1e-13 * near.abs().max(1e-300) + 1e-15,
                "{near} {far}"
            );
            // Far enough, Ω falls as the inverse square of the distance, on
            // either side of where the plain formula overflows.
            let (m, n) = (2f64.powi(200), 2f64.powi(450));
            let (a, b) = (
                solid_angle_far(q * m, t) * m * m,
                solid_angle_far(q * n, t) * n * n,
            );
            assert!(a != 0.0 && (a - b).abs() <= 1e-12 * a.abs(), "{a} {b}");
        }
        assert_eq!(solid_angle_far(DVec3::ZERO, [DVec3::ZERO; 3]), 0.0);
    }
}
