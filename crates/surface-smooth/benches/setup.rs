//! Set-up of a smoother, first against second: `Smoother::new` and
//! `prepare` for Taubin on a mesh never seen, against `Smoother::with_cache`
//! with the cache of an earlier smoother of the same topology, then
//! `prepare`, after the positions changed (as a holder of a mesh smoothing
//! it again would). Teardown (`into_cache`, or dropping) is left out of both.
//!
//! The mesh: the icosahedron subdivided 8 times (655,362 vertices, 1,310,720
//! facets), the size of ico8, the largest input of the `smooth` bench,
//! generated here so that the bench needs no file.

use std::collections::HashMap;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use glam::DVec3;
use surface_core::Mesh;
use surface_smooth::{Method, SmoothOptions, Smoother, Taubin};

/// The unit icosahedron subdivided `levels` times, on the unit sphere.
fn icosphere(levels: u32) -> Mesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut p: Vec<DVec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| DVec3::new(x, y, z).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid = HashMap::new();
        let mut midpoint = |a: u32, b: u32, p: &mut Vec<DVec3>| {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                p.push(((p[a as usize] + p[b as usize]) / 2.0).normalize());
                (p.len() - 1) as u32
            })
        };
        let mut next = Vec::with_capacity(f.len() * 4);
        for &[a, b, c] in &f {
            let (ab, bc, ca) = (
                midpoint(a, b, &mut p),
                midpoint(b, c, &mut p),
                midpoint(c, a, &mut p),
            );
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = next;
    }
    Mesh::from_indexed(p, f).expect("a valid mesh")
}

fn setup(c: &mut Criterion) {
    let mut mesh = icosphere(8);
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
