//! The stages of a command around its algorithm: parse, weld,
//! connectivity, the three end to end, the measures, and writing (encoding
//! into memory, no disk).
//!
//! Inputs: the `icoL_noisy.stl` files of the peers' harness when
//! `SURFACE_BENCH_MESHES` names their folder (`bench_peers.py --meshes-only`
//! writes them), else the largest corpus mesh when the shared corpus is beside
//! the workspace, else a generated 327k-facet sphere.

use std::path::PathBuf;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use glam::DVec3;
use surface_core::{
    Connectivity, Facet, ReadOptions, StlFormat, VertexPool, WeldOptions, read_stl, read_welded_binary,
    stl::write_pool_to, write_stl,
};

fn inputs() -> Vec<(String, PathBuf)> {
    if let Some(dir) = std::env::var_os("SURFACE_BENCH_MESHES").map(PathBuf::from) {
        let found: Vec<_> = (5..=8)
            .map(|l| (format!("ico{l}_noisy"), dir.join(format!("ico{l}_noisy.stl"))))
            .filter(|(_, p)| p.is_file())
            .collect();
        if !found.is_empty() {
            return found;
        }
    }
    let corpus = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus/meshes/c3d-ogre.stl");
    if corpus.is_file() {
        return vec![("c3d-ogre".into(), corpus)];
    }
    let path = std::env::temp_dir().join("surface-bench-sphere.stl");
    let (rings, segments) = (320, 512);
    let at = |i: usize, j: usize| {
        let (t, p) = (
            std::f64::consts::PI * i as f64 / rings as f64,
            std::f64::consts::TAU * j as f64 / segments as f64,
        );
        DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos())
    };
    let facets = (0..rings).flat_map(|i| {
        (0..segments).flat_map(move |j| {
            [
                Facet::new(at(i, j), at(i + 1, j), at(i + 1, j + 1)),
                Facet::new(at(i, j), at(i + 1, j + 1), at(i, j + 1)),
            ]
        })
    });
    write_stl(&path, "sphere", facets.collect::<Vec<_>>(), StlFormat::Binary).expect("writes");
    vec![("sphere".into(), path)]
}

fn load(c: &mut Criterion) {
    let mut group = c.benchmark_group("load");
    group.sample_size(10).measurement_time(Duration::from_secs(4));
    for (name, path) in inputs() {
        let stl = read_stl(&path, ReadOptions::STRICT).expect("reads");
        let pool = VertexPool::weld_f32(&stl.facets, &WeldOptions::EXACT).expect("welds");
        group.throughput(Throughput::Elements(stl.facets.len() as u64));
        group.bench_with_input(BenchmarkId::new("read", &name), &path, |b, p| {
            b.iter(|| read_stl(p, ReadOptions::STRICT).expect("reads"));
        });
        group.bench_with_input(BenchmarkId::new("weld", &name), &stl, |b, s| {
            b.iter(|| VertexPool::weld_f32(&s.facets, &WeldOptions::EXACT).expect("welds"));
        });
        // Reading and welding as one stage: the records welded where they
        // lie (what `Surface::load` does with a binary file).
        group.bench_with_input(BenchmarkId::new("weld_in_place", &name), &path, |b, p| {
            b.iter(|| {
                read_welded_binary(p, None, &WeldOptions::EXACT)
                    .expect("a clean binary file")
                    .expect("welds")
            });
        });
        group.bench_with_input(BenchmarkId::new("connectivity", &name), &pool, |b, p| {
            b.iter(|| Connectivity::new(p));
        });
        let mesh = surface_core::Mesh::from_pool(pool.clone());
        group.bench_with_input(BenchmarkId::new("measures", &name), &mesh, |b, m| {
            b.iter(|| m.measures());
        });
        let mut out = Vec::with_capacity(84 + 50 * stl.facets.len());
        group.bench_with_input(BenchmarkId::new("write_binary", &name), &pool, |b, p| {
            b.iter(|| {
                out.clear();
                write_pool_to(&mut out, "bench", p, StlFormat::Binary).expect("writes");
            });
        });
        group.bench_with_input(BenchmarkId::new("read_weld_connect", &name), &path, |b, p| {
            b.iter(|| {
                let welded = read_welded_binary(p, None, &WeldOptions::EXACT)
                    .expect("a clean binary file")
                    .expect("welds");
                Connectivity::new(&welded.pool)
            });
        });
    }
    group.finish();
}

criterion_group!(benches, load);
criterion_main!(benches);
