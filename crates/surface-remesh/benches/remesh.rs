//! Remeshing and decimation benchmarks, with meshoptimizer's `simplify` (an
//! index-only simplifier, the fastest published) on the same inputs as the
//! reference for decimation throughput.
//!
//! Inputs: the bunny fixture (3.7k facets), an icosphere of 82k facets with
//! 0.2% noise, and the corpus armadillo (86k facets) when the corpus is
//! present.

use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use surface_core::{Mesh, ReadOptions, WeldOptions, read_stl};
use surface_remesh::{DecimateOptions, DecimateTarget, RemeshOptions, decimate, remesh};
use surface_testkit::{Corpus, fixture, icosphere, jittered};

fn inputs() -> Vec<(String, Mesh)> {
    let read = |path: std::path::PathBuf| {
        Mesh::from_stl(
            &read_stl(path, ReadOptions::STRICT).expect("reads"),
            &WeldOptions::EXACT,
        )
        .expect("welds")
    };
    let mut out = vec![("bunny".to_owned(), read(fixture("bunny.stl")))];
    let mut sphere = icosphere(6, 1.0);
    let noisy = jittered(&sphere, 0.002, 6);
    sphere.set_positions(&noisy).expect("finite");
    out.push(("ico6_noisy".to_owned(), sphere));
    if let Some(corpus) = Corpus::open() {
        out.push(("armadillo".to_owned(), corpus.load(corpus.entry("igl-armadillo"))));
    }
    out
}

/// meshoptimizer's simplifier to `ratio` of the facets, no error bound.
fn meshopt_simplify(mesh: &Mesh, ratio: f64) -> Vec<u32> {
    let positions: Vec<[f32; 3]> = mesh.positions().iter().map(|p| p.as_vec3().to_array()).collect();
    let indices: Vec<u32> = mesh.facets().iter().flatten().copied().collect();
    let bytes = meshopt::typed_to_bytes(&positions);
    let adapter = meshopt::VertexDataAdapter::new(bytes, 12, 0).expect("a valid layout");
    let target = ((indices.len() / 3) as f64 * ratio) as usize * 3;
    meshopt::simplify(
        &indices,
        &adapter,
        target,
        1.0,
        meshopt::SimplifyOptions::None,
        None,
    )
}

fn benches(c: &mut Criterion) {
    let inputs = inputs();
    let mut group = c.benchmark_group("decimate_10_percent");
    group.sample_size(10).measurement_time(Duration::from_secs(5));
    for (name, mesh) in &inputs {
        group.throughput(Throughput::Elements(mesh.facets().len() as u64));
        group.bench_function(BenchmarkId::new("ours", name), |b| {
            b.iter(|| {
                decimate(
                    mesh,
                    &DecimateOptions::to(DecimateTarget::Ratio(0.1)),
                    &mut |_, _| {},
                )
                .expect("runs")
            })
        });
        group.bench_function(BenchmarkId::new("meshopt", name), |b| {
            b.iter(|| meshopt_simplify(mesh, 0.1))
        });
    }
    group.finish();
    let mut group = c.benchmark_group("remesh_mean_edge");
    group.sample_size(10).measurement_time(Duration::from_secs(8));
    for (name, mesh) in &inputs {
        group.throughput(Throughput::Elements(mesh.facets().len() as u64));
        group.bench_function(BenchmarkId::new("ours", name), |b| {
            b.iter(|| remesh(mesh, &RemeshOptions::MEAN_EDGE, &mut |_, _| {}).expect("runs"))
        });
    }
    group.finish();
}

criterion_group!(remeshing, benches);
criterion_main!(remeshing);
