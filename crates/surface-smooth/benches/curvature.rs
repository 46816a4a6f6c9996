//! Per-vertex curvature: `mean_curvature`, `gaussian_curvature` and the
//! one-pass `curvature` (principal curvatures and directions), with either
//! mass, on the icosahedron subdivided 6 times (40,962 vertices, 81,920
//! facets), generated so that the bench needs no file.

use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use surface_smooth::{CurvatureOptions, Mass, curvature, gaussian_curvature, mean_curvature};
use surface_testkit::icosphere;

fn bench(c: &mut Criterion) {
    let mesh = icosphere(6, 1.0);
    let name = format!("ico6_{}v", mesh.positions().len());
    let mut group = c.benchmark_group("curvature");
    group.sample_size(10).measurement_time(Duration::from_secs(5));
    group.throughput(Throughput::Elements(mesh.facets().len() as u64));
    for (label, mass) in [
        ("mixed_voronoi", Mass::MixedVoronoi),
        ("barycentric", Mass::Barycentric),
    ] {
        let options = CurvatureOptions::DEFAULT.with_mass(mass);
        group.bench_function(BenchmarkId::new(format!("mean_{label}"), &name), |b| {
            b.iter(|| mean_curvature(&mesh, &options));
        });
        group.bench_function(BenchmarkId::new(format!("gaussian_{label}"), &name), |b| {
            b.iter(|| gaussian_curvature(&mesh, &options));
        });
        group.bench_function(BenchmarkId::new(format!("principal_{label}"), &name), |b| {
            b.iter(|| curvature(&mesh, &options));
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
