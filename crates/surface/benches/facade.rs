//! The facade's cost beside the engines it wraps, on the same points.
//!
//! - `first_query`: a fresh `Surface` answering one unsigned distance,
//!   beside building the tree alone (the first costs no more than the second
//!   when the facade builds nothing else).
//! - `queries`: the facade's signed distances (automatic sign) and fast
//!   winding numbers, point by point and in batches, beside
//!   `SignedDistance` and `WindingNumbers` of surface-bvh doing the same.
//!
//! - `smooth_setup`: `Surface::prepare_smoothing` for the default Taubin
//!   method on a fresh surface, beside the same on a surface smoothed once
//!   before and moved since (the second reuses the first's arrays).
//!
//! Inputs: `surface_testkit::bench::query_inputs` (the peers' ico8 with its
//! box and near query sets when `SURFACE_BENCH_MESHES` names their folder).

use std::time::Duration;

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use surface::Surface;
use surface::bvh::{Bvh, SignOptions, SignedDistance, WindingAccuracy, WindingNumbers};
use surface::glam::DVec3;
use surface::smooth::{Method, SmoothOptions};
use surface_testkit::bench::{QueryInput, query_inputs};

fn first_query(c: &mut Criterion, inputs: &[QueryInput]) {
    let mut group = c.benchmark_group("first_query");
    group.sample_size(10).measurement_time(Duration::from_secs(8));
    for input in inputs {
        let p = input.queries[0].1[0];
        group.bench_function(BenchmarkId::new("bvh_build", &input.name), |b| {
            b.iter(|| Bvh::new(&input.mesh).expect("builds"))
        });
        group.bench_function(BenchmarkId::new("surface_distance", &input.name), |b| {
            b.iter_batched(
                || Surface::from_mesh(String::new(), input.mesh.clone()).expect("in range"),
                // The surface is returned so that its drop is not timed (the
                // tree's is not timed beside it either).
                |s| {
                    let d = s.distance(p);
                    (s, d)
                },
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

fn queries(c: &mut Criterion, inputs: &[QueryInput]) {
    let mut group = c.benchmark_group("queries");
    group.sample_size(10).measurement_time(Duration::from_secs(8));
    for input in inputs {
        let surface = Surface::from_mesh(String::new(), input.mesh.clone()).expect("in range");
        let method = surface.sign_method(SignOptions::AUTO.method);
        let options = SignOptions::AUTO.with_method(method);
        let sdf = SignedDistance::new(&input.mesh, &options).expect("builds");
        let winding = WindingNumbers::new(&input.mesh).expect("builds");
        for (kind, points) in &input.queries {
            let id = format!("{}/{kind}", input.name);
            group.throughput(Throughput::Elements(points.len() as u64));
            let one_by_one = |f: &dyn Fn(DVec3) -> f64| points.iter().map(|&p| f(p)).sum::<f64>();
            group.bench_function(BenchmarkId::new("signed/bvh_single", &id), |b| {
                b.iter(|| one_by_one(&|p| sdf.signed_closest_point(p).map_or(0.0, |s| s.signed_distance)))
            });
            group.bench_function(BenchmarkId::new("signed/surface_single", &id), |b| {
                b.iter(|| one_by_one(&|p| surface.signed_distance(p).unwrap_or(0.0)))
            });
            let mut signed = vec![None; points.len()];
            group.bench_function(BenchmarkId::new("signed/bvh_batch", &id), |b| {
                b.iter(|| sdf.signed_closest_points(points, &mut signed).expect("lengths"))
            });
            let mut distances = vec![0.0; points.len()];
            group.bench_function(BenchmarkId::new("signed/surface_batch", &id), |b| {
                b.iter(|| {
                    surface
                        .signed_distances_into(points, &SignOptions::AUTO, &mut distances)
                        .expect("finite points")
                })
            });
            group.bench_function(BenchmarkId::new("winding/bvh_single", &id), |b| {
                b.iter(|| one_by_one(&|p| winding.winding_number(p, WindingAccuracy::FAST)))
            });
            group.bench_function(BenchmarkId::new("winding/surface_single", &id), |b| {
                b.iter(|| one_by_one(&|p| surface.winding_number(p)))
            });
            let mut w = vec![0.0; points.len()];
            group.bench_function(BenchmarkId::new("winding/bvh_batch", &id), |b| {
                b.iter(|| {
                    winding
                        .winding_numbers(points, WindingAccuracy::FAST, &mut w)
                        .expect("lengths")
                })
            });
            group.bench_function(BenchmarkId::new("winding/surface_batch", &id), |b| {
                b.iter(|| {
                    surface
                        .winding_numbers_into(points, WindingAccuracy::FAST, &mut w)
                        .expect("lengths")
                })
            });
        }
    }
    group.finish();
}

fn smooth_setup(c: &mut Criterion, inputs: &[QueryInput]) {
    let mut group = c.benchmark_group("smooth_setup");
    group.sample_size(10).measurement_time(Duration::from_secs(8));
    let (method, options) = (Method::default(), SmoothOptions::NONE);
    for input in inputs {
        let fresh = || Surface::from_mesh(String::new(), input.mesh.clone()).expect("in range");
        group.bench_function(BenchmarkId::new("first", &input.name), |b| {
            b.iter_batched(
                fresh,
                |mut s| {
                    s.prepare_smoothing(&method, &options).expect("valid");
                    s
                },
                BatchSize::LargeInput,
            )
        });
        let mut smoothed = fresh();
        smoothed.smooth(&method, &options).expect("valid");
        group.bench_function(BenchmarkId::new("second", &input.name), |b| {
            b.iter(|| smoothed.prepare_smoothing(&method, &options).expect("valid"))
        });
    }
    group.finish();
}

fn all(c: &mut Criterion) {
    let inputs = query_inputs(&[8]);
    smooth_setup(c, &inputs);
    first_query(c, &inputs);
    queries(c, &inputs);
}

criterion_group!(benches, all);
criterion_main!(benches);
