//! Curvature against analytic values: the corpus's unit sphere, a fine
//! torus and a cylinder built here, a flat plane with a boundary; the
//! barycentric values against the formulas this crate used before the mass
//! was an option, bit for bit.

use std::f64::consts::{PI, TAU};

use glam::DVec3;
use surface_core::Mesh;
use surface_smooth::{
    Curvature, CurvatureOptions, Mass, Operators, curvature, gaussian_curvature, mean_curvature,
    principal_values,
};

use crate::{corpus_mesh, icosphere, noisy};

/// A grid of `nu × nv` vertices at `point(u, v)`, `u, v ∈ [0, 1)`, wrapped
/// around in `u` always and in `v` when `closed_v` (otherwise `v` runs to 1
/// inclusive), each quad split along the same diagonal, facets oriented by
/// `∂u × ∂v`.
fn grid(nu: usize, nv: usize, closed_v: bool, point: impl Fn(f64, f64) -> DVec3) -> Mesh {
    let rows = if closed_v { nv } else { nv + 1 };
    let mut p = Vec::with_capacity(nu * rows);
    for j in 0..rows {
        for i in 0..nu {
            p.push(point(i as f64 / nu as f64, j as f64 / nv as f64));
        }
    }
    let id = |i: usize, j: usize| ((j % rows) * nu + i % nu) as u32;
    let mut f = Vec::new();
    for j in 0..nv {
        for i in 0..nu {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    Mesh::from_indexed(p, f).unwrap()
}

const R: f64 = 2.0;
const TUBE: f64 = 0.5;

/// The torus of radii `R` and `TUBE` about the z axis; `v = 0` on the outer
/// equator.
fn torus(nu: usize, nv: usize) -> Mesh {
    grid(nu, nv, true, |u, v| {
        let (u, v) = (u * TAU, v * TAU);
        let rho = R + TUBE * v.cos();
        DVec3::new(rho * u.cos(), rho * u.sin(), TUBE * v.sin())
    })
}

/// `v` of a torus point, `(H, K)` there, and the unit meridian tangent (the
/// direction of `κ₁ = 1/TUBE`).
fn torus_truth(q: DVec3) -> (f64, f64, DVec3) {
    let rho = q.truncate().length();
    let v = q.z.atan2(rho - R);
    let h = (R + 2.0 * TUBE * v.cos()) / (2.0 * TUBE * (R + TUBE * v.cos()));
    let k = v.cos() / (TUBE * (R + TUBE * v.cos()));
    let radial = DVec3::new(q.x / rho, q.y / rho, 0.0);
    let meridian = -radial * v.sin() + DVec3::Z * v.cos();
    (h, k, meridian)
}

/// An open cylinder of radius `radius` about the z axis, height 2.
fn cylinder(radius: f64, around: usize, rows: usize) -> Mesh {
    grid(around, rows, false, |u, v| {
        let u = u * TAU;
        DVec3::new(radius * u.cos(), radius * u.sin(), 2.0 * v - 1.0)
    })
}

fn all(c: Vec<Option<Curvature>>) -> Vec<Curvature> {
    c.into_iter()
        .map(|c| c.expect("every vertex of a closed mesh has a value"))
        .collect()
}

/// The largest of `|got − want| / |want|`.
fn worst(pairs: impl Iterator<Item = (f64, f64)>) -> f64 {
    pairs.map(|(g, w)| (g - w).abs() / w.abs()).fold(0.0, f64::max)
}

#[test]
fn unit_sphere_within_a_percent_with_mixed_voronoi_areas() {
    let Some(mesh) = corpus_mesh("trimesh-unit_sphere.stl") else {
        return;
    };
    let c = all(curvature(&mesh, &CurvatureOptions::DEFAULT));
    let h = worst(c.iter().map(|c| (c.mean, 1.0)));
    let k = worst(c.iter().map(|c| (c.gaussian, 1.0)));
    let k1 = worst(c.iter().map(|c| (c.k1, 1.0)));
    let k2 = worst(c.iter().map(|c| (c.k2, 1.0)));
    eprintln!(
        "unit sphere, mixed Voronoi: max relative error H {h:.2e}, K {k:.2e}, k1 {k1:.2e}, k2 {k2:.2e}"
    );
    for (name, e) in [("H", h), ("K", k), ("k1", k1), ("k2", k2)] {
        assert!(e <= 0.01, "{name}: {e}");
    }
    // The barycentric areas are what made it worse: 0.996–1.143 for H.
    let bary = mean_curvature(&mesh, &CurvatureOptions::BARYCENTRIC);
    let bary = worst(bary.iter().map(|h| (h.unwrap(), 1.0)));
    eprintln!("unit sphere, barycentric: max relative error H {bary:.2e}");
    assert!(bary > 0.1, "{bary}");
    // The separate functions give the values of `curvature`, bit for bit.
    let (hs, ks) = (
        mean_curvature(&mesh, &CurvatureOptions::DEFAULT),
        gaussian_curvature(&mesh, &CurvatureOptions::DEFAULT),
    );
    for (i, c) in c.iter().enumerate() {
        assert_eq!(hs[i].unwrap().to_bits(), c.mean.to_bits());
        assert_eq!(ks[i].unwrap().to_bits(), c.gaussian.to_bits());
    }
}

#[test]
fn fine_torus_within_a_percent_with_mixed_voronoi_areas() {
    let mesh = torus(400, 100);
    let c = all(curvature(&mesh, &CurvatureOptions::DEFAULT));
    let truth: Vec<_> = mesh.positions().iter().map(|&q| torus_truth(q)).collect();
    // K (and κ₂) pass through 0 on the top and bottom circles, where a
    // relative error means nothing: their error is measured against the
    // largest |K| (|κ₂|) of the torus, 1/(TUBE (R + TUBE)) (1/(R − TUBE)).
    let k_scale = 1.0 / (TUBE * (R - TUBE));
    let k2_scale = 1.0 / (R - TUBE);
    let h = worst(c.iter().zip(&truth).map(|(c, t)| (c.mean, t.0)));
    let k = c
        .iter()
        .zip(&truth)
        .map(|(c, t)| (c.gaussian - t.1).abs() / k_scale)
        .fold(0.0, f64::max);
    let k1 = worst(c.iter().map(|c| (c.k1, 1.0 / TUBE)));
    let k2 = c
        .iter()
        .zip(&truth)
        .map(|(c, t)| (c.k2 - 2.0 * t.0 + 1.0 / TUBE).abs() / k2_scale)
        .fold(0.0, f64::max);
    // The direction of κ₁ is the meridian: the angle between them.
    let angle = c
        .iter()
        .zip(&truth)
        .map(|(c, t)| c.d1.dot(t.2).abs().min(1.0).acos().to_degrees())
        .fold(0.0, f64::max);
    let frame = c
        .iter()
        .zip(mesh.positions())
        .map(|(c, &q)| {
            let radial = DVec3::new(q.x, q.y, 0.0).normalize() * R;
            let n = (q - radial).normalize();
            (c.d1.length() - 1.0).abs() + c.d1.dot(n).abs() + (c.d2 - n.cross(c.d1)).length()
        })
        .fold(0.0, f64::max);
    eprintln!(
        "torus R {R} r {TUBE}, {} vertices, mixed Voronoi: max error H {h:.2e} (relative), \
         K {k:.2e} (of max |K|), k1 {k1:.2e} (relative), k2 {k2:.2e} (of max |k2|), d1 {angle:.2e} degrees",
        c.len()
    );
    for (name, e) in [("H", h), ("K", k), ("k1", k1), ("k2", k2)] {
        assert!(e <= 0.01, "{name}: {e}");
    }
    assert!(angle <= 1.0, "d1 is {angle} degrees off the meridian");
    assert!(frame <= 1e-3, "d1, d2 and the normal are orthonormal: {frame}");
}

#[test]
fn cylinder_bends_around_not_along() {
    let radius = 0.75;
    let mesh = cylinder(radius, 96, 40);
    let c = curvature(&mesh, &CurvatureOptions::DEFAULT);
    let p = mesh.positions();
    let mut inside = 0;
    for (i, c) in c.iter().enumerate() {
        let rim = (p[i].z.abs() - 1.0).abs() < 1e-12;
        assert_eq!(c.is_none(), rim, "vertex {i} at z = {}", p[i].z);
        let Some(c) = c else { continue };
        inside += 1;
        assert!((c.k1 * radius - 1.0).abs() <= 0.01, "k1 {} at {i}", c.k1);
        assert!(c.k2.abs() * radius <= 0.01, "k2 {} at {i}", c.k2);
        assert!(c.d1.z.abs() <= 1e-6, "d1 {} goes around at {i}", c.d1);
        assert!(
            c.d2.z.abs() >= 1.0 - 1e-9,
            "d2 {} runs along the axis at {i}",
            c.d2
        );
    }
    assert_eq!(inside, 96 * 39);
}

#[test]
fn flat_plane_has_zero_curvature_inside_and_no_value_on_the_boundary() {
    let Some(mesh) = corpus_mesh("igl-planexy.stl") else {
        return;
    };
    let c = mesh.connectivity();
    let mut rim = vec![false; mesh.positions().len()];
    for (e, &[a, b]) in c.edges().iter().enumerate() {
        if c.edge_use_count(e) == 1 {
            rim[a as usize] = true;
            rim[b as usize] = true;
        }
    }
    assert_eq!(rim.iter().filter(|&&r| !r).count(), 9, "a 5 × 5 grid");
    for options in [CurvatureOptions::DEFAULT, CurvatureOptions::BARYCENTRIC] {
        let (h, k) = (
            mean_curvature(&mesh, &options),
            gaussian_curvature(&mesh, &options),
        );
        let all = curvature(&mesh, &options);
        for i in 0..rim.len() {
            if rim[i] {
                assert_eq!((h[i], k[i], all[i]), (None, None, None), "boundary vertex {i}");
            } else {
                let (hi, ki, ci) = (h[i].unwrap(), k[i].unwrap(), all[i].unwrap());
                // Round-off of coordinates of size 1 and areas of size 1/8.
                assert!(
                    hi.abs() <= 1e-12 && ki.abs() <= 1e-12,
                    "vertex {i}: H {hi}, K {ki}"
                );
                assert!(ci.k1.abs() <= 1e-6 && ci.k2.abs() <= 1e-6, "{ci:?}");
            }
        }
    }
}

#[test]
fn principal_values_clamp_a_negative_discriminant() {
    assert_eq!(principal_values(1.0, 1.0), (1.0, 1.0));
    assert_eq!(principal_values(1.0, 1.0 + 1e-9), (1.0, 1.0));
    assert_eq!(principal_values(1.0, 0.0), (2.0, 0.0));
    assert_eq!(principal_values(0.0, -4.0), (2.0, -2.0));
    let (k1, k2) = principal_values(-0.3, 0.05);
    assert!(k1 >= k2);
    assert!(((k1 + k2) / 2.0 + 0.3).abs() < 1e-15 && (k1 * k2 - 0.05).abs() < 1e-15);
}

#[test]
fn mixed_voronoi_mass_sums_to_the_area_and_keeps_gauss_bonnet() {
    for mesh in [noisy(&icosphere(2, 1.0), 0.05, 11), torus(40, 12)] {
        let area = mesh.measures().area;
        let ops = Operators::with_mass(&mesh, mesh.positions(), 1e-14, Mass::MixedVoronoi);
        assert!(ops.mass.iter().all(|&m| m > 0.0));
        assert!((ops.mass.iter().sum::<f64>() - area).abs() <= 1e-12 * area);
        let k = gaussian_curvature(&mesh, &CurvatureOptions::DEFAULT);
        let total: f64 = k.iter().zip(&ops.mass).map(|(k, m)| k.unwrap() * m).sum();
        let expected = TAU * mesh.connectivity().euler_characteristic() as f64;
        assert!((total - expected).abs() <= 1e-9 * TAU, "{total} vs {expected}");
        // The Laplacian does not depend on the mass.
        let bary = Operators::new(&mesh, 1e-14);
        assert!(bary.laplacian.iter().eq(ops.laplacian.iter()));
    }
}

#[test]
fn mixed_voronoi_areas_of_one_acute_and_one_obtuse_triangle() {
    // Acute: the circumcentre is inside; each corner gets its Voronoi part.
    let acute = Mesh::from_indexed(
        vec![DVec3::ZERO, DVec3::X * 2.0, DVec3::new(0.8, 1.5, 0.0)],
        vec![[0, 1, 2]],
    )
    .unwrap();
    let m = Operators::with_mass(&acute, acute.positions(), 0.0, Mass::MixedVoronoi).mass;
    let p = acute.positions();
    let centre = {
        // Circumcentre of the planar triangle.
        let (a, b, c) = (p[0], p[1], p[2]);
        let d = 2.0 * (a.x * (b.y - c.y) + b.x * (c.y - a.y) + c.x * (a.y - b.y));
        let s = |q: DVec3| q.length_squared();
        DVec3::new(
            (s(a) * (b.y - c.y) + s(b) * (c.y - a.y) + s(c) * (a.y - b.y)) / d,
            (s(a) * (c.x - b.x) + s(b) * (a.x - c.x) + s(c) * (b.x - a.x)) / d,
            0.0,
        )
    };
    let tri = |a: DVec3, b: DVec3, c: DVec3| 0.5 * (b - a).cross(c - a).length();
    for i in 0..3 {
        let (a, b, c) = (p[i], p[(i + 1) % 3], p[(i + 2) % 3]);
        // The kite from the corner to the two side midpoints and the circumcentre.
        let kite = tri(a, (a + b) / 2.0, centre) + tri(a, centre, (a + c) / 2.0);
        assert!((m[i] - kite).abs() <= 1e-14, "corner {i}: {} vs {kite}", m[i]);
    }
    // Obtuse at vertex 2: half to it, a quarter to the others.
    let obtuse = Mesh::from_indexed(
        vec![DVec3::ZERO, DVec3::X * 2.0, DVec3::new(1.2, 0.3, 0.0)],
        vec![[0, 1, 2]],
    )
    .unwrap();
    let m = Operators::with_mass(&obtuse, obtuse.positions(), 0.0, Mass::MixedVoronoi).mass;
    assert_eq!(m, vec![0.075, 0.075, 0.15]);
}

/// The formulas of this crate before the mass was an option (and before the
/// boundary had no value), kept as the reference of the barycentric values.
mod before {
    use super::*;

    pub(super) fn mean(mesh: &Mesh, relative_min_area: f64) -> Vec<Option<f64>> {
        let ops = Operators::new(mesh, relative_min_area);
        let p = mesh.positions();
        let columns: Vec<Vec<f64>> = (0..3)
            .map(|k| ops.apply(&p.iter().map(|v| v[k]).collect::<Vec<_>>()))
            .collect();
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
                    let sign = if lv.dot(normal[i]) > 0.0 { -1.0 } else { 1.0 };
                    sign * 0.5 * lv.length()
                })
            })
            .collect()
    }

    pub(super) fn gaussian(mesh: &Mesh, relative_min_area: f64) -> Vec<Option<f64>> {
        let p = mesh.positions();
        let d = surface_core::Aabb::of_points(p).map_or(0.0, |b| b.diagonal());
        let tol = relative_min_area * d * d;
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
}

#[test]
fn barycentric_values_are_the_former_ones_bit_for_bit() {
    let mut meshes = vec![
        noisy(&icosphere(3, 1.0), 0.02, 5),
        torus(60, 20),
        cylinder(1.0, 30, 10),
    ];
    for name in [
        "bunny-npm.stl",
        "igl-planexy.stl",
        "igl-3holes.stl",
        "assimp-sphereWithHole.stl",
        "c3d-spot.stl",
    ] {
        match corpus_mesh(name) {
            Some(m) => meshes.push(m),
            None => return,
        }
    }
    for mesh in &meshes {
        let options = CurvatureOptions::BARYCENTRIC;
        let (h, k, all) = (
            mean_curvature(mesh, &options),
            gaussian_curvature(mesh, &options),
            curvature(mesh, &options),
        );
        let (h0, k0) = (
            before::mean(mesh, options.degenerate_area),
            before::gaussian(mesh, options.degenerate_area),
        );
        let mut compared = 0;
        for i in 0..h.len() {
            // A vertex keeps its former values, or now has none (the boundary).
            if let Some(v) = h[i] {
                assert_eq!(v.to_bits(), h0[i].unwrap().to_bits(), "H at {i}");
                assert_eq!(k[i].unwrap().to_bits(), k0[i].unwrap().to_bits(), "K at {i}");
                if let Some(c) = all[i] {
                    assert_eq!(
                        (c.mean.to_bits(), c.gaussian.to_bits()),
                        (v.to_bits(), k[i].unwrap().to_bits())
                    );
                }
                compared += 1;
            } else {
                assert!(k[i].is_none() && all[i].is_none());
            }
        }
        let c = mesh.connectivity();
        if c.is_closed() {
            assert_eq!(compared, h.len(), "a closed mesh keeps every value");
        }
        assert!(compared > 0);
    }
}

/// The torus with every vertex moved in `(u, v)` by up to `jitter` of a
/// cell, uniformly: an irregular triangulation of the same surface.
fn jittered_torus(nu: usize, nv: usize, jitter: f64, seed: u64) -> Mesh {
    let mut rng = crate::Rng::new(seed);
    let p = (0..nu * nv)
        .map(|k| {
            let (i, j) = ((k % nu) as f64, (k / nu) as f64);
            let u = (i + (rng.unit() - 0.5) * 2.0 * jitter) / nu as f64 * TAU;
            let v = (j + (rng.unit() - 0.5) * 2.0 * jitter) / nv as f64 * TAU;
            let rho = R + TUBE * v.cos();
            DVec3::new(rho * u.cos(), rho * u.sin(), TUBE * v.sin())
        })
        .collect();
    Mesh::from_indexed(p, torus(nu, nv).facets().to_vec()).unwrap()
}

#[test]
fn irregular_torus_directions_stay_near_the_meridian() {
    // Pointwise curvature does not converge on irregular meshes (with
    // either mass, H is off by up to ~50% here); the directions of the
    // one-ring tensor scatter too, but stay near the meridian.
    let mesh = jittered_torus(200, 50, 0.2, 7);
    let c = all(curvature(&mesh, &CurvatureOptions::DEFAULT));
    let mut angles: Vec<f64> = c
        .iter()
        .zip(mesh.positions())
        .map(|(c, &q)| c.d1.dot(torus_truth(q).2).abs().min(1.0).acos().to_degrees())
        .collect();
    angles.sort_by(f64::total_cmp);
    let (median, p99) = (angles[angles.len() / 2], angles[angles.len() * 99 / 100]);
    eprintln!(
        "jittered torus: d1 off the meridian by {median:.2} degrees (median), {p99:.2} (99th percentile)"
    );
    assert!(median <= 5.0 && p99 <= 15.0, "median {median}, p99 {p99}");
}

#[test]
fn a_vertex_where_two_closed_fans_touch_has_no_value() {
    // Two octahedra, one on top of the other, sharing one corner: every edge
    // has two facets, but the shared corner has two fans (angle sum ≈ 4π).
    let mut p = vec![DVec3::ZERO];
    let mut f: Vec<[u32; 3]> = Vec::new();
    for centre in [1.0, -1.0] {
        let base = p.len() as u32;
        let c = DVec3::Z * centre;
        p.extend([
            c + DVec3::X,
            c + DVec3::Y,
            c - DVec3::X,
            c - DVec3::Y,
            c + DVec3::Z * centre,
        ]);
        // Corner 0 is the shared one, at `c − centre · z`.
        let ring = [base, base + 1, base + 2, base + 3];
        let far = base + 4;
        for k in 0..4 {
            let (a, b) = (ring[k], ring[(k + 1) % 4]);
            if centre > 0.0 {
                f.extend([[a, b, far], [b, a, 0]]);
            } else {
                f.extend([[b, a, far], [a, b, 0]]);
            }
        }
    }
    let mesh = Mesh::from_indexed(p, f).unwrap();
    let c = mesh.connectivity();
    assert!(c.is_closed() && c.is_oriented());
    let (h, k) = (
        mean_curvature(&mesh, &CurvatureOptions::DEFAULT),
        gaussian_curvature(&mesh, &CurvatureOptions::DEFAULT),
    );
    assert_eq!((h[0], k[0]), (None, None));
    assert!(curvature(&mesh, &CurvatureOptions::DEFAULT)[0].is_none());
    assert!(
        h[1..]
            .iter()
            .zip(&k[1..])
            .all(|(h, k)| h.unwrap() > 0.0 && k.unwrap() > 0.0)
    );
}
