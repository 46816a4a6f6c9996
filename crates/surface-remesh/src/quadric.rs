//! Error quadrics: Garland & Heckbert, "Surface simplification using quadric
//! error metrics" (SIGGRAPH 1997).
//!
//! A quadric sums squared distances to planes, `Σ wᵢ (nᵢ·x + dᵢ)²`, as
//! `xᵀAx + 2bᵀx + c`; the sum of two is the quadric of the union of their
//! planes. Coordinates are taken relative to a centre near the mesh, so
//! that `c` does not swamp the other terms far from the origin.

use glam::{DMat3, DVec3};

/// A sum of weighted squared plane distances, and the area behind it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Quadric {
    /// The symmetric matrix `Σ w n nᵀ`.
    a: DMat3,
    /// `Σ w d n`.
    b: DVec3,
    /// `Σ w d²`.
    c: f64,
    /// The weight of the facet planes summed in (constraint planes add
    /// none), to turn the quadric's value into a mean squared distance.
    pub(crate) area: f64,
}

impl Default for Quadric {
    /// The quadric of no plane. (Not derived: glam's default matrix is the
    /// identity, not zero.)
    fn default() -> Self {
        Self {
            a: DMat3::ZERO,
            b: DVec3::ZERO,
            c: 0.0,
            area: 0.0,
        }
    }
}

impl Quadric {
    /// The quadric of the plane through `p` with unit normal `n`, weighted
    /// `w`, carrying `area` of surface.
    pub(crate) fn plane(n: DVec3, p: DVec3, w: f64, area: f64) -> Self {
        let d = -n.dot(p);
        Self {
            a: DMat3::from_cols(n * n.x, n * n.y, n * n.z) * w,
            b: n * (w * d),
            c: w * d * d,
            area,
        }
    }

    /// The weighted sum of squared distances from `x` to the planes.
    pub(crate) fn value(&self, x: DVec3) -> f64 {
        (x.dot(self.a * x) + 2.0 * self.b.dot(x) + self.c).max(0.0)
    }

    /// The point of least value, when the planes pin one down: `A` must be
    /// well conditioned (its determinant not tiny against its scale).
    pub(crate) fn minimum(&self) -> Option<DVec3> {
        let det = self.a.determinant();
        let scale = self.a.x_axis.x + self.a.y_axis.y + self.a.z_axis.z;
        // (NaN fails both comparisons, so an undefined matrix is refused too.)
        let defined = scale > 0.0 && det.abs() > 1e-9 * (scale / 3.0).powi(3);
        if !defined {
            return None;
        }
        let x = self.a.inverse() * -self.b;
        x.is_finite().then_some(x)
    }
}

impl std::ops::Add for Quadric {
    type Output = Self;

    fn add(self, o: Self) -> Self {
        Self {
            a: self.a + o.a,
            b: self.b + o.b,
            c: self.c + o.c,
            area: self.area + o.area,
        }
    }
}

impl std::ops::AddAssign for Quadric {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_quadric_is_zero_everywhere() {
        assert_eq!(Quadric::default().value(DVec3::new(3.0, -4.0, 5.0)), 0.0);
    }

    #[test]
    fn a_plane_quadric_is_the_squared_distance_times_the_weight() {
        let n = DVec3::new(1.0, 2.0, 2.0) / 3.0;
        let p = DVec3::new(0.5, -1.0, 2.0);
        let q = Quadric::plane(n, p, 2.0, 1.0);
        assert!(q.value(p).abs() < 1e-12, "{}", q.value(p));
        let x = p + 0.25 * n + DVec3::new(2.0, -1.0, 0.0);
        assert!((q.value(x) - 2.0 * 0.0625).abs() < 1e-12, "{}", q.value(x));
    }
}
