//! The C ABI's array queries beside the facade's batches on the same points
//! (the ABI should cost nothing measurable on top: it checks the pointers
//! and the points, then calls the batch).
//!
//! Inputs: `surface_testkit::bench::query_inputs(&[7])`, the peers' ico7
//! with its box and near query sets when `SURFACE_BENCH_MESHES` names their
//! folder, else a UV sphere.

use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use surface::Surface;
use surface::bvh::{SignOptions, WindingAccuracy};
use surface_capi::{
    SURFACE_OK, SurfaceHandle, surface_distances, surface_free, surface_new_from_arrays,
    surface_signed_distances, surface_winding_numbers,
};
use surface_testkit::bench::query_inputs;

/// A handle holding the same positions and facets as `surface`, made as a
/// C caller would make it.
fn handle_of(surface: &Surface) -> *mut SurfaceHandle {
    let mut handle = std::ptr::null_mut();
    let positions: Vec<f64> = surface.positions().iter().flat_map(|p| p.to_array()).collect();
    let facets = surface.facets().as_flattened();
    // SAFETY: the arrays hold 3 values per vertex and per facet; `handle` is writable.
    let status = unsafe {
        surface_new_from_arrays(
            positions.as_ptr(),
            surface.vertex_count(),
            facets.as_ptr(),
            surface.facet_count(),
            &mut handle,
        )
    };
    assert_eq!(status, SURFACE_OK);
    handle
}

fn queries(c: &mut Criterion) {
    let mut group = c.benchmark_group("capi_queries");
    group.sample_size(10).measurement_time(Duration::from_secs(8));
    for input in query_inputs(&[7]) {
        let surface = Surface::from_mesh(String::new(), input.mesh.clone()).expect("in range");
        let handle = handle_of(&surface);
        for (kind, points) in &input.queries {
            let id = format!("{}/{kind}", input.name);
            let n = points.len();
            let xyz: Vec<f64> = points.iter().flat_map(|p| p.to_array()).collect();
            let xyz = xyz.as_ptr();
            let mut out = vec![0.0; n];
            group.throughput(Throughput::Elements(n as u64));
            group.bench_function(BenchmarkId::new("signed/surface_batch", &id), |b| {
                b.iter(|| {
                    surface
                        .signed_distances_into(points, &SignOptions::AUTO, &mut out)
                        .expect("finite")
                })
            });
            group.bench_function(BenchmarkId::new("signed/capi_array", &id), |b| {
                // SAFETY: `xyz` holds 3n doubles, `out` n; `handle` is live.
                b.iter(|| unsafe { surface_signed_distances(handle, xyz, n, out.as_mut_ptr()) })
            });
            group.bench_function(BenchmarkId::new("unsigned/surface_batch", &id), |b| {
                b.iter(|| surface.distances_into(points, &mut out).expect("finite"))
            });
            group.bench_function(BenchmarkId::new("unsigned/capi_array", &id), |b| {
                // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
                b.iter(|| unsafe { surface_distances(handle, xyz, n, out.as_mut_ptr()) })
            });
            group.bench_function(BenchmarkId::new("winding/surface_batch", &id), |b| {
                b.iter(|| {
                    surface
                        .winding_numbers_into(points, WindingAccuracy::FAST, &mut out)
                        .expect("lengths")
                })
            });
            group.bench_function(BenchmarkId::new("winding/capi_array", &id), |b| {
                // SAFETY: the handle is live (made here, not yet freed) and each pointer covers the count passed with it.
                b.iter(|| unsafe { surface_winding_numbers(handle, xyz, n, out.as_mut_ptr()) })
            });
        }
        // SAFETY: the handle was made in this test and is freed once, never used after.
        unsafe { surface_free(handle) };
    }
    group.finish();
}

criterion_group!(benches, queries);
criterion_main!(benches);
