//! Winding numbers against analytic values (closed and open cube, far
//! field), brute force, and the fast expansion against the exact sum.

mod common;

use common::{corpus, cube, query_points, sphere};
use surface_bvh::{
    Bvh, SignMethod, SignOptions, SignedDistance, WindingAccuracy, WindingNumbers, winding_number_brute_force,
};
use surface_core::Mesh;
use surface_core::glam::DVec3;

const EXACT: WindingAccuracy = WindingAccuracy::EXACT;

#[test]
fn closed_cube_is_one_inside_and_zero_outside() {
    let w = WindingNumbers::new(&cube(&[])).unwrap();
    w.validate().unwrap();
    // Exact to rounding; fast within Barill et al.'s β = 2 accuracy.
    for (accuracy, tolerance) in [(EXACT, 1e-12), (WindingAccuracy::FAST, 1e-2)] {
        for p in [DVec3::splat(0.5), DVec3::new(0.1, 0.9, 0.2), DVec3::splat(0.999)] {
            assert!((w.winding_number(p, accuracy) - 1.0).abs() < tolerance, "{p}");
            assert!(w.is_inside(p));
        }
        for p in [
            DVec3::splat(1.5),
            DVec3::new(-0.01, 0.5, 0.5),
            DVec3::new(0.5, 0.5, 1.001),
        ] {
            assert!(w.winding_number(p, accuracy).abs() < tolerance, "{p}");
            assert!(!w.is_inside(p));
        }
    }
}

#[test]
fn open_cubes_have_the_solid_angle_fractions_of_their_faces() {
    // One face (the top, z = 1) removed: the centre sees five faces of six,
    // w = 5/6; the centre of the hole sees the rest of the cube as a closed
    // surface seen from its boundary, w = 1/2. Three faces meeting at a
    // corner removed: the centre sees half of the directions, w = 1/2.
    let open = WindingNumbers::new(&cube(&[2, 3])).unwrap();
    let centre = DVec3::splat(0.5);
    let hole = DVec3::new(0.5, 0.5, 1.0);
    let half_open = WindingNumbers::new(&cube(&[0, 1, 4, 5, 8, 9])).unwrap();
    for accuracy in [EXACT, WindingAccuracy::FAST] {
        assert!((open.winding_number(centre, accuracy) - 5.0 / 6.0).abs() < 1e-12);
        assert!((open.winding_number(hole, accuracy) - 0.5).abs() < 1e-12);
        assert!((half_open.winding_number(centre, accuracy) - 0.5).abs() < 1e-12);
    }
}

#[test]
fn far_field_is_zero() {
    let w = WindingNumbers::new(&sphere(32, 64)).unwrap();
    for p in [
        DVec3::new(1e3, 0.0, 0.0),
        DVec3::new(-50.0, 20.0, 7.0),
        DVec3::splat(1e8),
    ] {
        assert!(w.winding_number(p, EXACT).abs() < 1e-9, "{p}");
        assert!(w.winding_number(p, WindingAccuracy::FAST).abs() < 1e-9, "{p}");
    }
    assert!((w.winding_number(DVec3::ZERO, WindingAccuracy::FAST) - 1.0).abs() < 1e-2);
}

#[test]
fn exact_winding_equals_brute_force_and_fast_error_falls_with_beta() {
    let mesh = sphere(64, 128);
    let w = WindingNumbers::new(&mesh).unwrap();
    let points = query_points(&mesh, 300, 300, 3);
    let mut exact = vec![0.0; points.len()];
    w.winding_numbers(&points, EXACT, &mut exact).unwrap();
    for (p, e) in points.iter().zip(&exact) {
        assert!((e - winding_number_brute_force(&mesh, *p)).abs() < 1e-12);
    }
    let mut last = f64::INFINITY;
    for beta in [1.5, 2.0, 3.0, 5.0, 8.0] {
        let mut fast = vec![0.0; points.len()];
        w.winding_numbers(&points, WindingAccuracy::fast(beta).unwrap(), &mut fast)
            .unwrap();
        let err = fast
            .iter()
            .zip(&exact)
            .map(|(f, e)| (f - e).abs())
            .fold(0.0, f64::max);
        eprintln!("beta {beta}: max error {err:e}");
        // Order 2: the error falls roughly as β⁻³.
        // Order 2: the error falls about as β⁻⁴ here.
        assert!(err < 0.2 / beta.powi(4), "β = {beta}: error {err}");
        assert!(err <= last, "β = {beta}: error {err} above {last}");
        last = err;
    }
}

#[test]
fn bad_beta_is_an_error() {
    for beta in [0.5, -1.0, f64::NAN, f64::INFINITY] {
        assert!(WindingAccuracy::fast(beta).is_err(), "{beta}");
    }
    assert_eq!(WindingAccuracy::fast(2.0).unwrap(), WindingAccuracy::FAST);
    assert_eq!(WindingAccuracy::EXACT.beta(), None);
}

#[test]
fn pseudo_normal_and_winding_signs_agree_on_closed_oriented_corpus_meshes() {
    // Outward meshes of one component. Where closed components overlap
    // (trimesh-box has 10), a point inside one of them can be nearest to
    // another from its outside; on an inward mesh (c3d-horse, w = −1 inside)
    // the pseudo-normal gives the complement's sign: in both cases the two
    // signs differ by definition.
    let Some((dir, entries)) = corpus() else { return };
    let mut checked = 0;
    let single = |e: &serde_json::Value| {
        common::closed_oriented(e)
            && e["stats"]["components"] == 1
            && e["stats"]["volume"].as_f64().is_some_and(|v| v > 0.0)
    };
    for (k, e) in entries.iter().enumerate().filter(|(_, e)| single(e)) {
        let mesh = common::load(&dir, e);
        let name = e["name"].as_str().unwrap();
        let bvh = Bvh::new(&mesh).unwrap();
        let pseudo = SignedDistance::from_bvh(bvh.clone(), &mesh, &SignOptions::PSEUDO_NORMAL).unwrap();
        let winding = SignedDistance::from_bvh(bvh, &mesh, &SignOptions::WINDING_NUMBER).unwrap();
        assert_eq!(pseudo.method(), SignMethod::PseudoNormal);
        let w = winding.winding_numbers().expect("winding method");
        let points = query_points(&mesh, 100, 100, 100 + k as u64);
        let mut disagreements = 0;
        for p in &points {
            let exact = w.winding_number(*p, EXACT);
            // Only where the winding number is clearly 0 or 1: self-intersecting
            // or nested meshes have other values, where the signs differ by definition.
            if (exact - exact.round()).abs() > 1e-3 || !(exact.round() == 0.0 || exact.round() == 1.0) {
                continue;
            }
            let a = pseudo.signed_closest_point(*p).unwrap();
            let b = winding.signed_closest_point(*p).unwrap();
            assert_eq!(a.closest, b.closest);
            if a.signed_distance != b.signed_distance {
                eprintln!("{name}: {p} w {exact} {a:?} {b:?}");
                disagreements += 1;
            }
        }
        assert_eq!(
            disagreements, 0,
            "{name}: {disagreements} points with different signs"
        );
        checked += 1;
    }
    assert!(checked >= 25, "{checked}");
}

#[test]
fn an_empty_mesh_winds_zero_times_with_a_positive_zero() {
    let empty = Mesh::from_indexed(Vec::new(), Vec::new()).unwrap();
    let w = WindingNumbers::new(&empty).unwrap();
    let q = DVec3::new(0.5, -1.0, 2.0);
    for value in [
        w.winding_number(q, WindingAccuracy::EXACT),
        w.winding_number(q, WindingAccuracy::FAST),
        winding_number_brute_force(&empty, q),
    ] {
        assert_eq!(value.to_bits(), 0.0f64.to_bits());
    }
    assert!(!w.is_inside(q));
}
