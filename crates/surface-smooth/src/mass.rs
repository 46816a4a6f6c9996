//! Vertex areas, the diagonal of the lumped mass `M` (Meyer, Desbrun,
//! Schröder & Barr, "Discrete differential-geometry operators for
//! triangulated 2-manifolds", 2003, §3.3 and the mixed-area algorithm of
//! their Figure 4).
//!
//! Each facet gives a share of its area to each of its three corners; a
//! vertex's mass is the sum of its shares. Both rules share out exactly the
//! facet's area, so `Σ M_ii` is the surface area with either.

use glam::DVec3;

/// Which area a vertex gets from each facet around it: the lumped mass `M`
/// of the cotangent operators and the area that curvature is divided by.
/// `Mass::default()` is [`Mass::MixedVoronoi`], the default of
/// [`crate::CurvatureOptions`]; [`crate::Operators::new`] and the implicit
/// smoother use [`Mass::Barycentric`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Mass {
    /// One third of the facet's area to each corner (barycentric lumping,
    /// the row sums of the linear finite-element mass matrix). Positive for
    /// every facet, but curvature divided by it is off by several per cent
    /// where the triangles are not all alike (`H` from 0.996 to 1.143 on a
    /// unit icosphere of 1280 facets, against 1.000 with
    /// [`Mass::MixedVoronoi`]).
    Barycentric,
    /// Meyer et al.'s mixed Voronoi area: for a facet without an obtuse
    /// angle, the part of the facet nearer to the corner than to the others,
    /// `⅛ (|ab|² cot γ + |ac|² cot β)` at corner `a`; for an obtuse facet, half
    /// its area to the obtuse corner and a quarter to each other one (the
    /// Voronoi region would reach outside the facet). The region for which
    /// Meyer et al. bound the error of the averaged curvature most tightly,
    /// and the more accurate one for curvature; libigl's and PMP's default.
    #[default]
    MixedVoronoi,
}

/// The area each corner of a facet `p = [a, b, c]` gets, from the half
/// cotangents `w` opposite its sides (as [`crate::cotangent`] computes them:
/// `w[0]` opposite side `ab`, that is at `c`; `w[1]` at `a`; `w[2]` at `b`)
/// and its `area`.
pub(crate) fn corner_areas(mass: Mass, p: [DVec3; 3], w: [f64; 3], area: f64) -> [f64; 3] {
    match mass {
        Mass::Barycentric => [area / 3.0; 3],
        Mass::MixedVoronoi => {
            // An angle is obtuse where its cotangent is negative.
            let (at_a, at_b, at_c) = (w[1], w[2], w[0]);
            if at_a < 0.0 {
                [area / 2.0, area / 4.0, area / 4.0]
            } else if at_b < 0.0 {
                [area / 4.0, area / 2.0, area / 4.0]
            } else if at_c < 0.0 {
                [area / 4.0, area / 4.0, area / 2.0]
            } else {
                let [a, b, c] = p;
                let (ab, bc, ca) = (
                    (b - a).length_squared(),
                    (c - b).length_squared(),
                    (a - c).length_squared(),
                );
                // Each side's term `⅛ cot · |e|² = ¼ w · |e|²` goes to both
                // of its ends; the three corners sum to the area, since
                // `Σ cot · |e|² = 4 · area`.
                let (s_ab, s_bc, s_ca) = (0.25 * w[0] * ab, 0.25 * w[1] * bc, 0.25 * w[2] * ca);
                [s_ab + s_ca, s_ab + s_bc, s_bc + s_ca]
            }
        }
    }
}
