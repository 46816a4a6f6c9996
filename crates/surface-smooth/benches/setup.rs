//! Set-up of a smoother, first against second: `Smoother::new` and
//! `prepare` for Taubin on a mesh never seen, against `Smoother::with_cache`
//! with the cache of an earlier smoother of the same topology, then
//! `prepare`, after the positions changed (as a holder of a mesh smoothing
//! it again would). Teardown (`into_cache`, or dropping) is left out of both.
//!
//! The mesh: the icosahedron subdivided 8 times (655,362 vertices, 1,310,720
//! facets), the size of ico8, the largest input of the `smooth` bench,
//! generated (`surface_testkit::icosphere`) so that the bench needs no file.

use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use surface_smooth::{Method, SmoothOptions, Smoother, Taubin};
use surface_testkit::icosphere;

fn setup(c: &mut Criterion) {
    let mut mesh = icosphere(8, 1.0);
    let name = format!("ico8_{}v", mesh.positions().len());
    let taubin = Method::Taubin(Taubin::DEFAULT);
    let mut group = c.benchmark_group("setup_reuse");
    group.sample_size(10).measurement_time(Duration::from_secs(5));
    for (label, options) in [
        ("none", SmoothOptions::NONE),
        ("feature_angle", SmoothOptions::NONE.with_feature_angle(40.0)),
    ] {
        group.bench_function(BenchmarkId::new(format!("first_{label}"), &name), |b| {
            b.iter_custom(|iterations| {
                let mut total = Duration::ZERO;
                for _ in 0..iterations {
                    let start = Instant::now();
                    let s = Smoother::new(&mesh, &options).unwrap();
                    s.prepare(&taubin);
                    total += start.elapsed();
                    drop(std::hint::black_box(s));
                }
                total
            });
        });
        // A cache from a smoother that ran, then positions of the same
        // topology: what a holder of the mesh sees on its next call.
        let filled = {
            let s = Smoother::new(&mesh, &options).unwrap();
            let mut p = mesh.positions().to_vec();
            s.smooth(&taubin, &mut p).unwrap();
            let cache = s.into_cache();
            mesh.set_positions(&p).unwrap();
            cache
        };
        let mut cache = Some(filled);
        group.bench_function(BenchmarkId::new(format!("second_{label}"), &name), |b| {
            b.iter_custom(|iterations| {
                let mut total = Duration::ZERO;
                for _ in 0..iterations {
                    let kept = cache.take().expect("a cache");
                    let start = Instant::now();
                    let s = Smoother::with_cache(&mesh, &options, kept).unwrap();
                    s.prepare(&taubin);
                    total += start.elapsed();
                    assert!(s.reused_cache(), "the arrays are reused");
                    cache = Some(s.into_cache());
                }
                total
            });
        });
    }
    group.finish();
}

criterion_group!(benches, setup);
criterion_main!(benches);
