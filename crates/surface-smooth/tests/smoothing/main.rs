//! Smoothing against independent references: Taubin's transfer function,
//! brute-force Laplacians, analytic curvature, Gauss–Bonnet, and the noise and
//! volume of known shapes.

#![allow(
    clippy::needless_range_loop,
    reason = "dense matrix code reads best with explicit indices"
)]

mod cache;
mod constraints;
mod curvature;
mod operators;
mod outcomes;
mod progress;
mod quality;
mod stability;
mod transfer;

use glam::DVec3;
use surface_core::Mesh;

pub(crate) use surface_testkit::{Rng, icosphere};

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
