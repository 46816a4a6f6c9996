//! Smoothing against independent references: Taubin's transfer function,
//! brute-force Laplacians, analytic curvature, Gauss–Bonnet, and the noise and
//! volume of known shapes.

#![allow(
    clippy::needless_range_loop,
    reason = "dense matrix code reads best with explicit indices"
)]

mod cache;
mod constraints;
mod operators;
mod outcomes;
mod quality;
mod stability;
mod transfer;

use glam::DVec3;
use surface_core::Mesh;

pub(crate) use surface_testkit::Rng;

/// The unit icosahedron subdivided `levels` times, projected on the sphere of `radius`.
pub(crate) fn icosphere(levels: u32, radius: f64) -> Mesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut p: Vec<DVec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| DVec3::new(x, y, z).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid = std::collections::HashMap::new();
        let mut midpoint = |a: u32, b: u32, p: &mut Vec<DVec3>| {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                p.push(((p[a as usize] + p[b as usize]) / 2.0).normalize());
                (p.len() - 1) as u32
            })
        };
        let mut next = Vec::with_capacity(f.len() * 4);
        for &[a, b, c] in &f {
            let (ab, bc, ca) = (
                midpoint(a, b, &mut p),
                midpoint(b, c, &mut p),
                midpoint(c, a, &mut p),
            );
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = next;
    }
    Mesh::from_indexed(p.into_iter().map(|q| q * radius).collect(), f).unwrap()
}

/// Every vertex moved by N(0, σ) along a random direction, σ = `relative` × box diagonal.
pub(crate) fn noisy(mesh: &Mesh, relative: f64, seed: u64) -> Mesh {
    let diagonal = surface_core::Aabb::of_points(mesh.positions())
        .unwrap()
        .diagonal();
    let mut rng = Rng::new(seed);
    let p = mesh
        .positions()
        .iter()
        .map(|&q| q + rng.direction() * (rng.normal() * relative * diagonal))
        .collect();
    Mesh::from_indexed(p, mesh.facets().to_vec()).unwrap()
}

/// The same facets at other positions.
pub(crate) fn moved(mesh: &Mesh, positions: Vec<DVec3>) -> Mesh {
    Mesh::from_indexed(positions, mesh.facets().to_vec()).unwrap()
}

/// A mesh of the shared corpus, if present (required when `SURFACE_REQUIRE_CORPUS=1`).
pub(crate) fn corpus_mesh(name: &str) -> Option<Mesh> {
    let corpus = surface_testkit::Corpus::open()?;
    Some(corpus.load(corpus.entry(name.trim_end_matches(".stl"))))
}
