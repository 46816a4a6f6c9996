//! Principal directions from the edge-based curvature tensor of
//! Cohen-Steiner & Morvan ("Restricted Delaunay triangulations and normal
//! cycle", SoCG 2003), as PMP's `curvature` computes it with its tensor
//! option, over the one-ring.
//!
//! Each manifold edge `e` carries the tensor `β(e) |e| ē ēᵀ`, with `ē` its
//! unit direction and `β(e)` its signed dihedral angle (the angle between the
//! normals of its two facets, positive where the edge is convex). Summed
//! over the edges of a vertex (each with the half of its length inside the
//! vertex's region) and divided by the area, it estimates the shape operator
//! with its eigenvectors turned a quarter turn: an edge bends the surface
//! across itself, so the eigenvector of the largest eigenvalue is the
//! direction of least curvature. Only the directions are taken from it:
//! restricted to the tangent plane of the vertex normal, the eigenvector of
//! the smaller eigenvalue is the direction of `κ₁`. The scale (the `½` and
//! the area) does not change the eigenvectors and is left out.
//!
//! The dihedral sign needs consistently oriented facets around the edge.

use glam::{DMat3, DVec3};
use surface_core::{DegenerateRule, Mesh};

/// The direction of the larger principal curvature at every vertex where
/// `usable` and the unit normal `normal` is not zero; facets degenerate by
/// `rule`, or of infinite area, (and the edges they touch) are left out.
pub(super) fn max_directions(
    mesh: &Mesh,
    normal: &[DVec3],
    usable: &[bool],
    rule: DegenerateRule,
) -> Vec<Option<DVec3>> {
    let p = mesh.positions();
    let facets = mesh.facets();
    let c = mesh.connectivity();
    let facet_normal = |f: usize| {
        let [a, b, c] = facets[f].map(|v| p[v as usize]);
        let n = (b - a).cross(c - a);
        let twice = n.length();
        (twice.is_finite() && !rule.is_degenerate(twice)).then(|| n / twice)
    };
    let mut tensor = vec![DMat3::ZERO; p.len()];
    for (e, &[a, b]) in c.edges().iter().enumerate() {
        let (a, b) = (a as usize, b as usize);
        if !(usable[a] || usable[b]) {
            continue;
        }
        let &[h0, h1] = c.edge_halfedges().row(e) else {
            continue;
        };
        let (f0, f1) = (h0 as usize / 3, h1 as usize / 3);
        let (Some(n0), Some(n1)) = (facet_normal(f0), facet_normal(f1)) else {
            continue;
        };
        // The corner of f1 off the edge: above the plane of f0 on a concave edge.
        let side = h1 as usize % 3;
        let opposite = p[facets[f1][(side + 2) % 3] as usize];
        let magnitude = n0.cross(n1).length().atan2(n0.dot(n1));
        let beta = if n0.dot(opposite - p[a]) > 0.0 {
            -magnitude
        } else {
            magnitude
        };
        let edge = p[b] - p[a];
        let length = edge.length();
        let u = edge / length;
        let t = DMat3::from_cols(u * u.x, u * u.y, u * u.z) * (beta * length);
        for v in [a, b] {
            if usable[v] {
                tensor[v] += t;
            }
        }
    }
    (0..p.len())
        .map(|i| {
            let n = normal[i];
            if !usable[i] || n == DVec3::ZERO {
                return None;
            }
            let t1 = n.any_orthonormal_vector();
            let t2 = n.cross(t1);
            let m = tensor[i];
            let (a11, a12, a22) = (t1.dot(m * t1), t1.dot(m * t2), t2.dot(m * t2));
            // The eigenvector of the larger eigenvalue is at angle φ from t1,
            // tan 2φ = 2 a12 / (a11 − a22); the smaller one's is a quarter turn on.
            let phi = 0.5 * (2.0 * a12).atan2(a11 - a22) + std::f64::consts::FRAC_PI_2;
            Some(t1 * phi.cos() + t2 * phi.sin())
        })
        .collect()
}
