//! The inputs of the query benchmarks, shared by the tree's and the
//! facade's benches so that their figures are comparable.
//!
//! `icoL_taubin.stl` with the 100k-point `queries_box_icoL.txt` and
//! `queries_near_icoL.txt` of the peers' harness (`bench_peers.py
//! --meshes-only`) for L = 5 and 8 when `SURFACE_BENCH_MESHES` names their
//! folder, else a generated sphere with points made the same way.

use std::path::{Path, PathBuf};

use surface_core::glam::DVec3;
use surface_core::{Mesh, ReadOptions, WeldOptions, read_stl};

use crate::uv_sphere;

/// A mesh with named query sets.
pub struct QueryInput {
    /// `icoL_taubin` or `sphere`.
    pub name: String,
    /// The mesh, welded exactly.
    pub mesh: Mesh,
    /// `("box", points)` and `("near", points)`.
    pub queries: Vec<(&'static str, Vec<DVec3>)>,
}

/// Reads a text file of one `x y z` point per line.
///
/// # Panics
/// When the file cannot be read or a line is not three numbers.
#[must_use]
pub fn read_points(path: &Path) -> Vec<DVec3> {
    std::fs::read_to_string(path)
        .expect("reads the query file")
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l
                .split_whitespace()
                .map(|f| f.parse().expect("a number"))
                .collect();
            DVec3::new(v[0], v[1], v[2])
        })
        .collect()
}

/// 100k points uniform in the 1.2× box, and 100k near the unit sphere.
fn generated_queries() -> Vec<(&'static str, Vec<DVec3>)> {
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut unit = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut cube = || DVec3::new(unit(), unit(), unit()) * 2.0 - 1.0;
    let boxed = (0..100_000).map(|_| cube() * 1.2).collect();
    let near = (0..100_000)
        .map(|_| {
            let d = cube().normalize_or(DVec3::X);
            d + cube() * 0.035
        })
        .collect();
    vec![("box", boxed), ("near", near)]
}

/// The peers' icospheres at the given levels when `SURFACE_BENCH_MESHES`
/// holds them, else the generated sphere.
///
/// # Panics
/// When a file of the harness is there but unreadable.
#[must_use]
pub fn query_inputs(levels: &[u32]) -> Vec<QueryInput> {
    if let Some(dir) = std::env::var_os("SURFACE_BENCH_MESHES").map(PathBuf::from) {
        let found: Vec<QueryInput> = levels
            .iter()
            .filter(|l| dir.join(format!("ico{l}_taubin.stl")).is_file())
            .map(|l| {
                let stl =
                    read_stl(dir.join(format!("ico{l}_taubin.stl")), ReadOptions::STRICT).expect("reads");
                QueryInput {
                    name: format!("ico{l}_taubin"),
                    mesh: Mesh::from_stl(&stl, &WeldOptions::EXACT).expect("welds"),
                    queries: ["box", "near"]
                        .iter()
                        .map(|k| (*k, read_points(&dir.join(format!("queries_{k}_ico{l}.txt")))))
                        .collect(),
                }
            })
            .collect();
        if !found.is_empty() {
            return found;
        }
    }
    vec![QueryInput {
        name: "sphere".into(),
        mesh: uv_sphere(256, 512),
        queries: generated_queries(),
    }]
}
