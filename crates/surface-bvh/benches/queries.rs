//! Query benchmarks: tree build (with pseudo-normals and winding-number
//! expansions), unsigned and signed distance, and fast winding numbers.
//!
//! Inputs: `surface_testkit::bench::query_inputs` (the peers' icospheres at
//! L = 5, 6 and 8 when `SURFACE_BENCH_MESHES` names their folder).

use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use surface_bvh::{
    Bvh, ClosestPoint, PseudoNormals, SignOptions, SignedDistance, WindingAccuracy, WindingNumbers,
};
use surface_testkit::bench::{QueryInput as Input, query_inputs};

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
    let inputs = query_inputs(&[5, 6, 8]);
    build(c, &inputs);
    queries(c, &inputs);
}

criterion_group!(benches, all);
criterion_main!(benches);
