//! Shared test helpers: the corpus catalog, meshes made by hand and a
//! bit-stable random generator.

#![allow(dead_code, reason = "each test binary uses a different subset")]

use std::path::PathBuf;

use serde_json::Value;
use surface_core::glam::DVec3;
use surface_core::{Mesh, ReadOptions, WeldOptions, read_stl};

/// The corpus folder and its catalog entries for valid meshes, or `None`
/// (with a message) when absent; panics when absent and
/// `SURFACE_REQUIRE_CORPUS=1`.
pub(crate) fn corpus() -> Option<(PathBuf, Vec<Value>)> {
    surface_testkit::Corpus::open().map(|c| (c.dir.clone(), c.meshes().cloned().collect()))
}

/// Reads and welds (exactly) one corpus mesh.
pub(crate) fn load(dir: &std::path::Path, entry: &Value) -> Mesh {
    let path = dir.join(entry["file"].as_str().expect("file"));
    let stl = read_stl(&path, ReadOptions::STRICT).expect("reads");
    Mesh::from_stl(&stl, &WeldOptions::EXACT).expect("welds")
}

/// Whether the catalog says the mesh is closed and consistently oriented.
pub(crate) fn closed_oriented(entry: &Value) -> bool {
    entry["stats"]["closed"] == true && entry["stats"]["oriented"] == true
}

pub(crate) use surface_testkit::Rng;

/// Points uniform in the box enlarged 1.2×, and points near the surface
/// (facet samples offset by up to 1% of the diagonal).
pub(crate) fn query_points(mesh: &Mesh, boxed: usize, near: usize, seed: u64) -> Vec<DVec3> {
    let b = surface_core::Aabb::of_points(mesh.positions()).expect("non-empty");
    let (c, half, diag) = (b.center(), 0.6 * (b.max - b.min), b.diagonal());
    let mut rng = Rng(seed);
    let mut points: Vec<DVec3> = (0..boxed).map(|_| c + half * rng.cube()).collect();
    let n = mesh.facets().len() as u64;
    for _ in 0..near {
        let f = mesh.facet((rng.next_u64() % n) as usize);
        let (u, v) = (rng.unit(), rng.unit());
        let (u, v) = if u + v > 1.0 { (1.0 - u, 1.0 - v) } else { (u, v) };
        let [a, b2, c2] = f.vertices;
        points.push(a + (b2 - a) * u + (c2 - a) * v + rng.cube() * 0.01 * diag);
    }
    points
}

/// The unit cube [0, 1]³ of `surface_testkit::unit_cube`, outward oriented;
/// `without` facets left out.
pub(crate) fn cube(without: &[usize]) -> Mesh {
    let whole = surface_testkit::unit_cube();
    let facets = whole
        .facets()
        .iter()
        .enumerate()
        .filter(|(i, _)| !without.contains(i))
        .map(|(_, &f)| f)
        .collect();
    Mesh::from_indexed(whole.positions().to_vec(), facets).expect("valid")
}

#[allow(unused_imports, reason = "each test binary uses a different subset")]
pub(crate) use surface_testkit::uv_sphere as sphere;
