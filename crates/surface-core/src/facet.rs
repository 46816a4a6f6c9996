//! [`Facet`]: one triangle with its own three corner positions.
//!
//! A facet is the unit of STL files and of FOSSIL's `adopt_facets`: it carries
//! positions, not vertex indices. Positions are `f64`; the `f32` of STL is only
//! an I/O format.

use glam::DVec3;

/// A triangle given by its three corners in counter-clockwise order seen from
/// outside (the right-hand rule gives the outward normal).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Facet {
    /// The corners `a`, `b`, `c`.
    pub vertices: [DVec3; 3],
}

impl Facet {
    /// A facet from its three corners.
    #[must_use]
    pub const fn new(a: DVec3, b: DVec3, c: DVec3) -> Self {
        Self { vertices: [a, b, c] }
    }

    /// `(b − a) × (c − a)`: twice the area times the unit normal.
    #[must_use]
    pub fn cross(&self) -> DVec3 {
        let [a, b, c] = self.vertices;
        (b - a).cross(c - a)
    }

    /// The area, `|(b − a) × (c − a)| / 2`.
    #[must_use]
    pub fn area(&self) -> f64 {
        0.5 * self.cross().length()
    }

    /// The unit normal, or `None` when the facet has zero area (or its cross
    /// product is not finite).
    #[must_use]
    pub fn try_normal(&self) -> Option<DVec3> {
        self.cross().try_normalize()
    }

    /// The unit normal.
    ///
    /// # Panics
    /// Panics when the facet is degenerate (zero area); use
    /// [`try_normal`](Self::try_normal) or [`normal_or_zero`](Self::normal_or_zero)
    /// when that can happen.
    #[must_use]
    pub fn normal(&self) -> DVec3 {
        self.try_normal()
            .expect("Facet::normal on a degenerate facet; use try_normal")
    }

    /// The unit normal, or the zero vector for a degenerate facet (what an STL
    /// writer stores for such a facet).
    #[must_use]
    pub fn normal_or_zero(&self) -> DVec3 {
        self.try_normal().unwrap_or(DVec3::ZERO)
    }

    /// The centroid `(a + b + c) / 3`.
    #[must_use]
    pub fn centroid(&self) -> DVec3 {
        let [a, b, c] = self.vertices;
        (a + b + c) / 3.0
    }

    /// The same triangle with the opposite winding (`a, c, b`).
    #[must_use]
    pub fn flipped(&self) -> Self {
        let [a, b, c] = self.vertices;
        Self::new(a, c, b)
    }

    /// Whether all nine coordinates are finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.vertices.iter().all(|v| v.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn right_triangle_matches_hand_computed_values() {
        let f = Facet::new(DVec3::ZERO, DVec3::X * 2.0, DVec3::Y * 3.0);
        assert_eq!(f.area(), 3.0);
        assert_eq!(f.normal(), DVec3::Z);
        assert_eq!(f.flipped().normal(), -DVec3::Z);
        assert_eq!(f.centroid(), DVec3::new(2.0 / 3.0, 1.0, 0.0));
    }

    #[test]
    fn degenerate_facet_has_no_normal() {
        let f = Facet::new(DVec3::ZERO, DVec3::X, DVec3::X * 2.0);
        assert_eq!(f.area(), 0.0);
        assert_eq!(f.try_normal(), None);
        assert_eq!(f.normal_or_zero(), DVec3::ZERO);
    }
}
