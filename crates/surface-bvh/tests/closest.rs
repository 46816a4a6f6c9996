//! Closest points against brute force over all facets (the independent
//! reference): bit-identical squared distances, equal facets (ties go to the
//! lowest index in both), on corpus meshes and generated ones.

mod common;

use common::{corpus, cube, query_points, sphere};
use surface_bvh::{Bvh, ClosestPoint, closest_point_brute_force};
use surface_core::Mesh;
use surface_core::glam::DVec3;

fn assert_matches_brute_force(name: &str, mesh: &Mesh, points: &[DVec3]) {
    let bvh = Bvh::new(mesh).expect("builds");
    bvh.validate().expect("valid tree");
    let mut batch: Vec<Option<ClosestPoint>> = vec![None; points.len()];
    bvh.closest_points(points, &mut batch).expect("lengths match");
    for (p, got) in points.iter().zip(&batch) {
        let want = closest_point_brute_force(mesh, *p).expect("non-empty");
        let got = got.expect("non-empty");
        assert_eq!(
            got.squared_distance.to_bits(),
            want.squared_distance.to_bits(),
            "{name}: {p}: tree {got:?} brute force {want:?}"
        );
        assert_eq!(got, want, "{name}: {p}");
        assert_eq!(Some(got), bvh.closest_point(*p));
    }
}

#[test]
fn tree_equals_brute_force_on_corpus_meshes() {
    let Some((dir, entries)) = corpus() else { return };
    let mut checked = 0;
    for (k, e) in entries.iter().enumerate() {
        let faces = e["stats"]["faces"].as_u64().unwrap_or(0);
        // Every fourth mesh, and all with few facets: brute force is O(n) per point.
        if faces == 0 || (k % 4 != 0 && faces > 5_000) {
            continue;
        }
        let mesh = common::load(&dir, e);
        let per_kind = if faces > 50_000 { 40 } else { 150 };
        let points = query_points(&mesh, per_kind, per_kind, k as u64);
        assert_matches_brute_force(e["name"].as_str().unwrap(), &mesh, &points);
        checked += 1;
    }
    assert!(checked >= 20, "only {checked} meshes checked");
}

#[test]
fn tree_equals_brute_force_on_generated_meshes_with_exact_ties() {
    // The cube's centre and axis points are equidistant from several facets,
    // and sphere vertices are shared by many: ties must go to the lowest index.
    let cube = cube(&[]);
    let mut points = query_points(&cube, 300, 300, 7);
    points.extend([
        DVec3::splat(0.5),
        DVec3::new(0.5, 0.5, 2.0),
        DVec3::new(-1.0, -1.0, -1.0),
        DVec3::ONE,
    ]);
    assert_matches_brute_force("cube", &cube, &points);
    let sphere = sphere(48, 96);
    let mut points = query_points(&sphere, 500, 500, 8);
    points.extend([DVec3::ZERO, DVec3::new(0.0, 0.0, 3.0), DVec3::new(0.0, 0.0, -0.5)]);
    points.extend(sphere.positions().iter().step_by(37).map(|&v| v * 1.01));
    assert_matches_brute_force("sphere", &sphere, &points);
}

#[test]
fn empty_meshes_and_non_finite_points_give_none() {
    let empty = Mesh::from_indexed(Vec::new(), Vec::new()).unwrap();
    let bvh = Bvh::new(&empty).unwrap();
    bvh.validate().unwrap();
    assert_eq!(bvh.closest_point(DVec3::ZERO), None);
    let cube = Bvh::new(&cube(&[])).unwrap();
    assert_eq!(cube.closest_point(DVec3::new(f64::NAN, 0.0, 0.0)), None);
    assert_eq!(cube.closest_point(DVec3::splat(f64::INFINITY)), None);
    let mut out = vec![None; 2];
    assert!(cube.closest_points(&[DVec3::ZERO], &mut out).is_err());
}

#[test]
fn far_away_coordinates_keep_exactness() {
    // A cube translated by 1e6: rounding is relative to the coordinates.
    let base = cube(&[]);
    let shifted: Vec<DVec3> = base
        .positions()
        .iter()
        .map(|&p| p * 1e-3 + DVec3::splat(1e6))
        .collect();
    let mesh = Mesh::from_indexed(shifted, base.facets().to_vec()).unwrap();
    let points = query_points(&mesh, 400, 400, 11);
    assert_matches_brute_force("shifted cube", &mesh, &points);
}
