//! Per-vertex curvature from the cotangent operators (Meyer, Desbrun,
//! Schröder & Barr, "Discrete differential-geometry operators for triangulated
//! 2-manifolds", 2003).
//!
//! - Mean curvature `H_i = ½ ‖(M⁻¹ L V)_i‖`, positive where the surface bends
//!   away from its normal (a sphere with outward normals has `H = 1/r`).
//! - Gaussian curvature `K_i = (2π − Σ θ) / M_ii` at interior vertices, the
//!   angle defect over the vertex area; `(π − Σ θ) / M_ii` at boundary
//!   vertices. On a closed surface `Σ K_i M_ii = 2πχ` exactly (Descartes).
//!
//! Vertices with no area (isolated, or only degenerate facets) get `None`.

use std::f64::consts::PI;

use glam::DVec3;
use surface_core::Mesh;

use crate::cotangent::{Operators, min_area};

/// Per-vertex mean curvature (`None` where the vertex has no area).
#[must_use]
pub fn mean_curvature(mesh: &Mesh, relative_min_area: f64) -> Vec<Option<f64>> {
    let ops = Operators::new(mesh, relative_min_area);
    let p = mesh.positions();
    let columns: Vec<Vec<f64>> = (0..3)
        .map(|k| ops.apply(&p.iter().map(|v| v[k]).collect::<Vec<_>>()))
        .collect();
    // Area-weighted vertex normals give the sign.
    let mut normal = vec![DVec3::ZERO; p.len()];
    for f in mesh.facets() {
        let [a, b, c] = f.map(|v| p[v as usize]);
        let n = (b - a).cross(c - a);
        for &v in f {
            normal[v as usize] += n;
        }
    }
    (0..p.len())
        .map(|i| {
            let m = ops.mass[i];
            (m > 0.0).then(|| {
                let lv = DVec3::new(columns[0][i], columns[1][i], columns[2][i]) / m;
                // L V points against the normal where the surface is convex.
                let sign = if lv.dot(normal[i]) > 0.0 { -1.0 } else { 1.0 };
                sign * 0.5 * lv.length()
            })
        })
        .collect()
}

/// Per-vertex Gaussian curvature (`None` where the vertex has no area).
#[must_use]
pub fn gaussian_curvature(mesh: &Mesh, relative_min_area: f64) -> Vec<Option<f64>> {
    let p = mesh.positions();
    let tol = min_area(mesh, relative_min_area);
    let mut angle = vec![0.0f64; p.len()];
    let mut area = vec![0.0f64; p.len()];
    for f in mesh.facets() {
        let q = f.map(|v| p[v as usize]);
        let twice = (q[1] - q[0]).cross(q[2] - q[0]).length();
        if twice.is_nan() || twice <= 2.0 * tol {
            continue;
        }
        for k in 0..3 {
            let (o, u, v) = (q[k], q[(k + 1) % 3], q[(k + 2) % 3]);
            let (e1, e2) = (u - o, v - o);
            angle[f[k] as usize] += e1.cross(e2).length().atan2(e1.dot(e2));
            area[f[k] as usize] += twice / 6.0;
        }
    }
    let c = mesh.connectivity();
    let mut boundary = vec![false; p.len()];
    for (e, &[a, b]) in c.edges().iter().enumerate() {
        if c.edge_use_count(e) == 1 {
            boundary[a as usize] = true;
            boundary[b as usize] = true;
        }
    }
    (0..p.len())
        .map(|i| {
            let full = if boundary[i] { PI } else { 2.0 * PI };
            (area[i] > 0.0).then(|| (full - angle[i]) / area[i])
        })
        .collect()
}
