//! Smoothing benchmarks: set-up, Taubin (5 pairs), explicit (10 steps) and one
//! implicit step (assembly, factorisation and solve).
//!
//! Inputs: the `icoL_noisy.stl` files of the peers' harness when
//! `SURFACE_BENCH_MESHES` names their folder, else the bundled bunny.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use glam::DVec3;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use surface_core::{Mesh, ReadOptions, WeldOptions, read_stl};
use surface_smooth::{Explicit, Implicit, Method, SmoothOptions, Smoother, Taubin};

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
    vec![(
        "bunny".into(),
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/bunny.stl"),
    )]
}

/// The time of `iterations` runs of `run` on fresh copies of the mesh's
/// positions, the copies untimed (as the peers' harness leaves its input
/// copies out).
fn timed_runs<R>(iterations: u64, mesh: &Mesh, run: impl Fn(&mut [DVec3]) -> R) -> Duration {
    let mut p = mesh.positions().to_vec();
    let mut total = Duration::ZERO;
    for _ in 0..iterations {
        p.copy_from_slice(mesh.positions());
        let start = Instant::now();
        std::hint::black_box(run(&mut p));
        total += start.elapsed();
    }
    total
}

fn smooth(c: &mut Criterion) {
    let mut group = c.benchmark_group("smooth");
    group.sample_size(10).measurement_time(Duration::from_secs(5));
    for (name, path) in inputs() {
        let mesh = Mesh::from_stl(
            &read_stl(&path, ReadOptions::STRICT).unwrap(),
            &WeldOptions::EXACT,
        )
        .unwrap();
        let facets = mesh.facets().len() as u64;
        let taubin = Method::Taubin(Taubin::DEFAULT);
        group.throughput(Throughput::Elements(facets));
        group.bench_with_input(BenchmarkId::new("setup", &name), &mesh, |b, m| {
            b.iter(|| {
                let s = Smoother::new(m, &SmoothOptions::NONE).unwrap();
                s.prepare(&taubin);
                s
            });
        });
        let smoother = Smoother::new(&mesh, &SmoothOptions::NONE).unwrap();
        smoother.prepare(&taubin);
        group.throughput(Throughput::Elements(facets * 10));
        for (label, method) in [
            ("taubin_5_pairs", taubin),
            ("explicit_10_steps", Method::Explicit(Explicit::new(0.5, 10))),
        ] {
            group.bench_with_input(BenchmarkId::new(label, &name), &mesh, |b, m| {
                b.iter_custom(|iterations| {
                    timed_runs(iterations, m, |p| smoother.smooth(&method, p).unwrap())
                });
            });
        }
        if facets <= 400_000 {
            group.throughput(Throughput::Elements(facets));
            group.bench_with_input(BenchmarkId::new("implicit_one_step", &name), &mesh, |b, m| {
                b.iter_custom(|iterations| {
                    timed_runs(iterations, m, |p| {
                        smoother.smooth(&Method::Implicit(Implicit::DEFAULT), p).unwrap()
                    })
                });
            });
        }
    }
    group.finish();
}

criterion_group!(benches, smooth);
criterion_main!(benches);
