//! The degenerate-facet rule shared by the crates of the workspace.
//!
//! A facet is *degenerate* when its area is at most a relative factor times
//! the squared bounding-box diagonal of the surface, or not a number: the
//! factor is the option `degenerate_area` of sanitizing and of smoothing. A
//! factor of 0 makes exactly the facets of zero area (and NaN) degenerate.
//! The comparison is `<=` ("at most"), written `!(x > limit)` so that a NaN
//! is degenerate without a second test.
//!
//! Callers compare the doubled area `|(b − a) × (c − a)|` with
//! [`DegenerateRule::twice_area`]; the smoothing engine, which avoids the
//! square root, compares its square with the square of the threshold
//! ([`at_most`] on both), which decides the same up to the rounding of the
//! squares.

use glam::DVec3;

use crate::Aabb;

/// The threshold of the degenerate-facet rule for one surface (see the
/// module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DegenerateRule {
    twice_area: f64,
}

impl DegenerateRule {
    /// The rule for the factor `degenerate_area` on a surface whose bounding
    /// box has the diagonal `diagonal`: degenerate at most
    /// `degenerate_area · diagonal²` of area.
    #[must_use]
    pub fn new(degenerate_area: f64, diagonal: f64) -> Self {
        Self {
            twice_area: 2.0 * (degenerate_area * diagonal * diagonal),
        }
    }

    /// [`DegenerateRule::new`] with the diagonal of the box of `points` (0 for none).
    #[must_use]
    pub fn of_points(degenerate_area: f64, points: &[DVec3]) -> Self {
        Self::new(
            degenerate_area,
            Aabb::of_points(points).map_or(0.0, |b| b.diagonal()),
        )
    }

    /// The threshold on the doubled area `|(b − a) × (c − a)|`.
    #[must_use]
    pub fn twice_area(self) -> f64 {
        self.twice_area
    }

    /// Whether a facet of doubled area `twice_area` is degenerate.
    #[inline(always)]
    #[must_use]
    pub fn is_degenerate(self, twice_area: f64) -> bool {
        at_most(twice_area, self.twice_area)
    }
}

/// `x <= limit`, or `x` is NaN: the comparison of the rule, for callers that
/// compare another measure of the area (its square) with the matching limit.
#[inline(always)]
#[must_use]
#[expect(clippy::neg_cmp_op_on_partial_ord, reason = "NaN must count as degenerate")]
pub fn at_most(x: f64, limit: f64) -> bool {
    !(x > limit)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_most_the_threshold_or_nan_is_degenerate() {
        let rule = DegenerateRule::new(0.25, 2.0);
        assert_eq!(rule.twice_area(), 2.0);
        assert!(rule.is_degenerate(2.0) && rule.is_degenerate(f64::NAN) && !rule.is_degenerate(2.5));
        let zero = DegenerateRule::of_points(0.0, &[DVec3::ZERO, DVec3::ONE]);
        assert!(zero.is_degenerate(0.0) && !zero.is_degenerate(f64::MIN_POSITIVE));
    }
}
