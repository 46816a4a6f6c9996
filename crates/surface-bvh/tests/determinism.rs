//! Results are bit-identical for 1, 2 and 8 threads: builds, closest points,
//! signed distances (both sign methods) and fast winding numbers, near the
//! mesh and far from it.

mod common;

use common::{query_points, sphere};
use surface_bvh::{SignOptions, SignedClosestPoint, SignedDistance, WindingAccuracy, WindingNumbers};
use surface_core::Mesh;
use surface_core::glam::DVec3;

fn run(
    mesh: &Mesh,
    points: &[DVec3],
) -> (
    Vec<Option<SignedClosestPoint>>,
    Vec<Option<SignedClosestPoint>>,
    Vec<u64>,
) {
    let pseudo = SignedDistance::new(mesh, &SignOptions::PSEUDO_NORMAL).unwrap();
    let winding = SignedDistance::new(mesh, &SignOptions::WINDING_NUMBER).unwrap();
    let w = WindingNumbers::new(mesh).unwrap();
    let mut a = vec![None; points.len()];
    let mut b = vec![None; points.len()];
    let mut c = vec![0.0; points.len()];
    pseudo.signed_closest_points(points, &mut a).unwrap();
    winding.signed_closest_points(points, &mut b).unwrap();
    w.winding_numbers(points, WindingAccuracy::FAST, &mut c).unwrap();
    // Batches (sorted, in packets) equal one query at a time.
    for (k, p) in points.iter().enumerate() {
        assert_eq!(a[k], pseudo.signed_closest_point(*p), "{p}");
        assert_eq!(b[k], winding.signed_closest_point(*p), "{p}");
        assert_eq!(
            c[k].to_bits(),
            w.winding_number(*p, WindingAccuracy::FAST).to_bits(),
            "{p}"
        );
    }
    (a, b, c.iter().map(|v| v.to_bits()).collect())
}

#[test]
fn results_are_the_same_for_any_thread_count() {
    // Large enough for obvhs's parallel build paths (≥ 500k primitives).
    let mesh = sphere(400, 700);
    assert!(mesh.facets().len() >= 500_000);
    let mut points = query_points(&mesh, 5_000, 5_000, 5);
    // And far ones (10⁵ to 10³⁰⁰ away), which take paths of their own.
    let mut rng = common::Rng::new(6);
    points.extend((0..300).map(|_| rng.direction() * 10f64.powf(5.0 + 295.0 * rng.unit())));
    let results: Vec<_> = [1, 2, 8]
        .iter()
        .map(|&threads| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| run(&mesh, &points))
        })
        .collect();
    for r in &results[1..] {
        assert!(r.0 == results[0].0, "pseudo-normal signed distances differ");
        assert!(r.1 == results[0].1, "winding signed distances differ");
        assert!(r.2 == results[0].2, "fast winding numbers differ");
    }
}
