//! Query benchmarks: tree build (with pseudo-normals and winding-number
//! expansions), unsigned and signed distance, and fast winding numbers.
//!
//! Inputs: `icoL_taubin.stl` with the 100k-point `queries_box_icoL.txt` and
//! `queries_near_icoL.txt` of the peers' harness (`bench_peers.py
//! --meshes-only`) for L = 5 and 8 when `SURFACE_BENCH_MESHES` names their
//! folder, else a generated sphere with points made the same way.

use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use surface_bvh::{
    Bvh, ClosestPoint, PseudoNormals, SignOptions, SignedDistance, WindingAccuracy, WindingNumbers,
};
use surface_core::glam::DVec3;
use surface_core::{Mesh, ReadOptions, WeldOptions, read_stl};

struct Input {
    name: String,
    mesh: Mesh,
    queries: Vec<(&'static str, Vec<DVec3>)>,
}

fn read_points(path: &Path) -> Vec<DVec3> {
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

use surface_testkit::uv_sphere as sphere;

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

fn inputs() -> Vec<Input> {
    if let Some(dir) = std::env::var_os("SURFACE_BENCH_MESHES").map(PathBuf::from) {
        let found: Vec<Input> = [5, 8]
            .iter()
            .filter(|l| dir.join(format!("ico{l}_taubin.stl")).is_file())
            .map(|l| {
                let stl =
                    read_stl(dir.join(format!("ico{l}_taubin.stl")), ReadOptions::STRICT).expect("reads");
                Input {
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
    vec![Input {
        name: "sphere".into(),
        mesh: sphere(256, 512),
        queries: generated_queries(),
    }]
}

fn build(c: &mut Criterion, inputs: &[Input]) {
    let mut group = c.benchmark_group("build");
    group.sample_size(10).measurement_time(Duration::from_secs(6));
    for input in inputs {
        let mesh = &input.mesh;
        group.throughput(Throughput::Elements(mesh.facets().len() as u64));
        group.bench_function(BenchmarkId::new("tree", &input.name), |b| {
            b.iter(|| Bvh::new(mesh).expect("builds"))
        });
        group.bench_function(BenchmarkId::new("pseudo_normals", &input.name), |b| {
            b.iter(|| PseudoNormals::new(mesh))
        });
        group.bench_function(BenchmarkId::new("tree+expansions", &input.name), |b| {
            b.iter(|| WindingNumbers::new(mesh).expect("builds"))
        });
    }
    group.finish();
}

fn queries(c: &mut Criterion, inputs: &[Input]) {
    let mut group = c.benchmark_group("queries");
    group.sample_size(10).measurement_time(Duration::from_secs(6));
    for input in inputs {
        let mesh = &input.mesh;
        let pseudo = SignedDistance::new(mesh, &SignOptions::PSEUDO_NORMAL).expect("builds");
        let winding = WindingNumbers::from_bvh(pseudo.bvh().clone());
        for (kind, points) in &input.queries {
            let id = format!("{}/{kind}", input.name);
            group.throughput(Throughput::Elements(points.len() as u64));
            let mut closest: Vec<Option<ClosestPoint>> = vec![None; points.len()];
            group.bench_function(BenchmarkId::new("unsigned", &id), |b| {
                b.iter(|| {
                    pseudo
                        .bvh()
                        .closest_points(points, &mut closest)
                        .expect("lengths")
                })
            });
            let mut signed = vec![None; points.len()];
            group.bench_function(BenchmarkId::new("signed_pseudo_normal", &id), |b| {
                b.iter(|| {
                    pseudo
                        .signed_closest_points(points, &mut signed)
                        .expect("lengths")
                })
            });
            let mut w = vec![0.0; points.len()];
            group.bench_function(BenchmarkId::new("fast_winding_beta2", &id), |b| {
                b.iter(|| {
                    winding
                        .winding_numbers(points, WindingAccuracy::FAST, &mut w)
                        .expect("lengths")
                })
            });
        }
    }
    group.finish();
}

fn all(c: &mut Criterion) {
    let inputs = inputs();
    build(c, &inputs);
    queries(c, &inputs);
}

criterion_group!(benches, all);
criterion_main!(benches);
