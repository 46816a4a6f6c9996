//! Principal curvatures from the mean and Gaussian curvature (Meyer,
//! Desbrun, Schröder & Barr, "Discrete differential-geometry operators for
//! triangulated 2-manifolds", 2003, §5: `κ₁,₂ = H ± √Δ`, `Δ = H² − K`), and
//! the principal directions of Cohen-Steiner & Morvan's tensor
//! ([`super::tensor`]), all in one pass.
//!
//! For a smooth surface `H² − K = ((κ₁ − κ₂)/2)² ≥ 0`. The discrete `H` and
//! `K` are estimated apart, so near an umbilic (everywhere on a sphere)
//! `H² − K` comes out slightly negative; it is clamped to 0, which gives
//! `κ₁ = κ₂ = H` there, as Meyer et al. do.

use glam::DVec3;
use surface_core::{DegenerateRule, Mesh};

use super::{CurvatureOptions, angles_and_areas, area_normals, gaussian_from, interior, mean_from, tensor};
use crate::cotangent::Operators;

/// The curvature of a surface at one vertex.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct Curvature {
    /// The mean curvature `H = (κ₁ + κ₂)/2`, signed as in
    /// [`crate::mean_curvature`].
    pub mean: f64,
    /// The Gaussian curvature `K`, as in [`crate::gaussian_curvature`].
    pub gaussian: f64,
    /// The larger principal curvature, `H + √max(H² − K, 0)`.
    pub k1: f64,
    /// The smaller principal curvature, `H − √max(H² − K, 0)`.
    pub k2: f64,
    /// The direction in which the surface bends by `k1`: a unit tangent
    /// vector, up to sign (a principal direction is a line). Arbitrary at an
    /// umbilic, where every direction is principal.
    pub d1: DVec3,
    /// The direction of `k2`: `n × d1`, with `n` the unit vertex normal (the
    /// area-weighted mean of the facet normals), so `(d1, d2, n)` is
    /// right-handed.
    pub d2: DVec3,
}

/// `(κ₁, κ₂)`, `κ₁ ≥ κ₂`, from the mean curvature `H` and the Gaussian
/// curvature `K`: `H ± √max(H² − K, 0)` (see the module docs for the clamp).
#[must_use]
pub fn principal_values(mean: f64, gaussian: f64) -> (f64, f64) {
    let root = (mean * mean - gaussian).max(0.0).sqrt();
    (mean + root, mean - root)
}

/// The mean, Gaussian and principal curvatures and the principal directions
/// at every vertex, `None` where [`crate::mean_curvature`] is `None` (the
/// boundary, non-manifold edges and vertices, no area) and where the vertex normal
/// vanishes.
#[must_use]
pub fn curvature(mesh: &Mesh, options: &CurvatureOptions) -> Vec<Option<Curvature>> {
    let ops = Operators::with_mass(mesh, mesh.positions(), options.degenerate_area, options.mass);
    let normal = area_normals(mesh);
    let usable = interior(mesh);
    let h = mean_from(mesh, &ops, &normal, &usable);
    let rule = DegenerateRule::of_points(options.degenerate_area, mesh.positions());
    let (angle, area) = angles_and_areas(mesh, options.mass, rule);
    let k = gaussian_from(&angle, &area, &usable);
    let unit: Vec<DVec3> = normal.iter().map(|n| n.normalize_or_zero()).collect();
    let d1 = tensor::max_directions(mesh, &unit, &usable, rule);
    (0..h.len())
        .map(|i| {
            let (mean, gaussian, d1) = (h[i]?, k[i]?, d1[i]?);
            let (k1, k2) = principal_values(mean, gaussian);
            Some(Curvature {
                mean,
                gaussian,
                k1,
                k2,
                d1,
                d2: unit[i].cross(d1),
            })
        })
        .collect()
}
