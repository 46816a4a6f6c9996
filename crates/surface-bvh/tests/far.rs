//! Points far from the mesh, up to the end of the `f64` range: closest
//! points against brute force and against the support of the vertices in
//! the point's direction (the independent reference: far away, the closest
//! point is where the mesh reaches farthest towards the point), distances
//! against `|p − c|` computed here, signs by every method on outward and
//! inward closed surfaces, and winding numbers against 0.

mod common;

use common::{corpus, sphere};
use surface_bvh::{
    Bvh, ClosestPoint, SignMethod, SignOptions, SignedDistance, WindingAccuracy, WindingNumbers,
    closest_point_brute_force, winding_number_brute_force,
};
use surface_core::glam::DVec3;
use surface_core::{Aabb, Facet, Mesh, WeldOptions};

/// `|d|` by its own route: scaled by the largest coordinate.
fn length(d: DVec3) -> f64 {
    let m = d.abs().max_element();
    if m == 0.0 || !m.is_finite() {
        m
    } else {
        (d / m).length() * m
    }
}

/// Every facet flipped: the same surface facing the other way.
fn flipped(mesh: &Mesh) -> Mesh {
    let facets = mesh.facets().iter().map(|&[a, b, c]| [a, c, b]).collect();
    Mesh::from_indexed(mesh.positions().to_vec(), facets).unwrap()
}

/// Points along the axes, the diagonals and mixed directions, at 10¹⁶,
/// 10¹⁰⁰, 10¹⁵⁴ (where squares start to overflow), 10³⁰⁰, and near the
/// largest finite coordinates.
fn far_points() -> Vec<DVec3> {
    let mut directions = vec![
        DVec3::X,
        DVec3::Y,
        DVec3::Z,
        DVec3::new(1.0, -2.0, 0.5),
        DVec3::new(-0.3, 0.7, -1.0),
    ];
    for i in 0..8 {
        directions.push(DVec3::new(
            if i & 1 == 0 { 1.0 } else { -1.0 },
            if i & 2 == 0 { 1.0 } else { -1.0 },
            if i & 4 == 0 { 1.0 } else { -1.0 },
        ));
    }
    let mut points = Vec::new();
    for d in &directions {
        for scale in [1e16, 1e100, 1e154, 1e300, -1e300] {
            points.push(*d * scale);
        }
    }
    // The last finite coordinates: along an axis, and on a diagonal whose
    // length (√3 × 10³⁰⁸) is still finite.
    points.extend([
        DVec3::new(f64::MAX, 0.0, 0.0),
        DVec3::new(0.0, -f64::MAX, 0.0),
        DVec3::splat(1e308),
        DVec3::new(-1e308, 1e308, -1e308),
    ]);
    points
}

/// The unit sphere of `uv_sphere`, welded across its seam (where `sin 2π`
/// is not 0) so that it is closed.
fn closed_sphere() -> Mesh {
    let open = sphere(24, 48);
    let facets: Vec<Facet> = (0..open.facets().len()).map(|i| open.facet(i)).collect();
    let mesh = Mesh::adopt_facets(&facets, &WeldOptions::tolerance(1e-12)).unwrap();
    let topology = mesh.connectivity();
    assert!(topology.is_closed() && topology.is_oriented());
    mesh
}

/// What every sign method must say about a far point of `mesh` (closed up
/// to rounding; `outward`: its facets face outward; `auto`: what `Auto`
/// resolves to on it), with its reference closest point.
fn check_far(name: &str, mesh: &Mesh, outward: bool, auto: SignMethod) {
    let bounds = Aabb::of_points(mesh.positions()).unwrap();
    let diag = bounds.diagonal();
    let bvh = Bvh::new(mesh).unwrap();
    let signed = |method: SignMethod| {
        SignedDistance::from_bvh(bvh.clone(), mesh, &SignOptions::AUTO.with_method(method)).unwrap()
    };
    let auto_method = auto;
    let auto = signed(SignMethod::Auto);
    let pseudo = signed(SignMethod::PseudoNormal);
    let reversed = signed(SignMethod::ReversedPseudoNormal);
    let winding = signed(SignMethod::WindingNumber);
    assert_eq!(auto.method(), auto_method, "{name}");
    let w = WindingNumbers::from_bvh(bvh.clone());
    let points = far_points();
    let mut batch: Vec<Option<ClosestPoint>> = vec![None; points.len()];
    bvh.closest_points(&points, &mut batch).unwrap();
    for (p, got) in points.iter().zip(&batch) {
        let want = closest_point_brute_force(mesh, *p).unwrap();
        // Brute force finds the closest point: far away it is where the mesh
        // reaches farthest towards p (up to |x|² / 2|p|, below 10⁻¹⁶ here).
        let u = (*p / p.abs().max_element()).normalize();
        let support = mesh
            .positions()
            .iter()
            .map(|v| u.dot(*v))
            .fold(f64::MIN, f64::max);
        assert!(
            u.dot(want.point) >= support - 1e-12 * diag,
            "{name} {p}: closest {want:?} reaches {} of {support}",
            u.dot(want.point)
        );
        assert_eq!(*got, Some(want), "{name} {p}: tree and brute force");
        assert_eq!(bvh.closest_point(*p), Some(want), "{name} {p}");
        // The distance is finite where |p − c| is, and agrees with it; the
        // square is what it says, +∞ when it overflows.
        let d = *p - want.point;
        let reference = length(d);
        assert_eq!(want.distance.is_finite(), reference.is_finite(), "{name} {p}");
        assert!(
            (want.distance - reference).abs() <= 1e-12 * reference,
            "{name} {p}: {} vs {reference}",
            want.distance
        );
        assert_eq!(want.distance, want.distance(), "{name} {p}");
        assert_eq!(want.squared_distance.to_bits(), d.dot(d).to_bits(), "{name} {p}");
        // Outside a closed surface, whichever way it faces, `Auto` is
        // positive; the explicit methods follow the facets: an inward surface
        // is the boundary of its complement, which holds every far point.
        let sign = |sdf: &SignedDistance| {
            let s = sdf.signed_closest_point(*p).unwrap();
            assert_eq!(s.closest, want, "{name} {p}");
            assert_eq!(s.signed_distance.abs(), want.distance, "{name} {p}");
            s.signed_distance.signum()
        };
        assert_eq!(sign(&auto), 1.0, "{name} {p}: Auto");
        assert_eq!(
            sign(&pseudo),
            if outward { 1.0 } else { -1.0 },
            "{name} {p}: pseudo-normal"
        );
        assert_eq!(
            sign(&reversed),
            if outward { -1.0 } else { 1.0 },
            "{name} {p}: reversed"
        );
        assert_eq!(sign(&winding), 1.0, "{name} {p}: winding number");
        // Winding numbers tend to 0: below (diagonal / distance)², the order
        // of one facet's solid angle, and 0 once that underflows.
        let bound = (diag / length(*p)).powi(2).max(f64::MIN_POSITIVE);
        for (kind, value) in [
            ("exact", w.winding_number(*p, WindingAccuracy::EXACT)),
            ("fast", w.winding_number(*p, WindingAccuracy::FAST)),
            (
                "fast β = 8",
                w.winding_number(*p, WindingAccuracy::fast(8.0).unwrap()),
            ),
            ("brute force", winding_number_brute_force(mesh, *p)),
        ] {
            assert!(
                value.abs() <= bound && value.abs() < 1e-6,
                "{name} {p}: {kind} w = {value:e}"
            );
        }
    }
}

/// `Auto` on a closed mesh facing outward (`true`) or inward.
fn auto_for(outward: bool) -> SignMethod {
    if outward {
        SignMethod::PseudoNormal
    } else {
        SignMethod::ReversedPseudoNormal
    }
}

#[test]
fn far_points_of_the_unit_sphere_either_way() {
    let mesh = closed_sphere();
    check_far("sphere", &mesh, true, auto_for(true));
    check_far("inverted sphere", &flipped(&mesh), false, auto_for(false));
    // As generated, with a crack of 10⁻¹⁶ at the seam: not closed, so `Auto`
    // takes the winding number.
    let open = sphere(24, 48);
    check_far("open sphere", &open, true, SignMethod::WindingNumber);
    check_far(
        "open inverted sphere",
        &flipped(&open),
        false,
        SignMethod::WindingNumber,
    );
}

#[test]
fn far_points_of_closed_corpus_meshes_either_way() {
    let Some((dir, entries)) = corpus() else { return };
    let entry = |name: &str| entries.iter().find(|e| e["name"] == name).unwrap();
    for name in ["trimesh-unit_sphere", "bunny-npm"] {
        let mesh = common::load(&dir, entry(name));
        check_far(name, &mesh, true, auto_for(true));
        check_far(
            &format!("{name} flipped"),
            &flipped(&mesh),
            false,
            auto_for(false),
        );
    }
    let horse = entry("c3d-horse");
    assert!(horse["stats"]["volume"].as_f64().unwrap() < 0.0);
    check_far("c3d-horse", &common::load(&dir, horse), false, auto_for(false));
}

#[test]
fn the_sphere_at_ten_to_the_sixteen_is_outside() {
    // `surface distance sph.stl --points - --signed` with "1e16 1e16 1e16":
    // negative before, as the closest facet was lost in the rounding of
    // squared distances of 3 × 10³².
    let mesh = closed_sphere();
    let sdf = SignedDistance::new(&mesh, &SignOptions::AUTO).unwrap();
    assert_eq!(sdf.method(), SignMethod::PseudoNormal);
    for p in [DVec3::splat(1e16), DVec3::splat(1e154), DVec3::splat(1e300)] {
        let s = sdf.signed_closest_point(p).unwrap();
        let want = length(p) - 1.0;
        assert!(
            (s.signed_distance - want).abs() <= 1e-14 * want,
            "{p}: {} vs {want}",
            s.signed_distance
        );
        // On the side facing p (a vertex at 0.98 of the radius in its
        // direction), not anywhere on the sphere.
        assert!(
            s.closest.point.dot(DVec3::ONE.normalize()) > 0.95,
            "{p}: {:?}",
            s.closest
        );
    }
}

#[test]
fn near_and_far_paths_meet_at_the_threshold() {
    // Either side of 2¹⁶ half-extents the two searches see almost the same
    // point: distances differ by at most the step (the triangle inequality),
    // signs and winding numbers agree.
    let mesh = closed_sphere();
    let sdf = SignedDistance::new(&mesh, &SignOptions::AUTO).unwrap();
    let winding = SignedDistance::new(&mesh, &SignOptions::WINDING_NUMBER).unwrap();
    let w = winding.winding_numbers().unwrap();
    let threshold = 65536.0;
    for d in [DVec3::X, DVec3::new(1.0, 0.6, -0.3), DVec3::new(-0.2, 1.0, 0.9)] {
        let inner = d * threshold * (1.0 - 1e-9) / d.abs().max_element();
        let outer = d * threshold * (1.0 + 1e-9) / d.abs().max_element();
        let (a, b) = (
            sdf.signed_closest_point(inner).unwrap(),
            sdf.signed_closest_point(outer).unwrap(),
        );
        let step = inner.distance(outer);
        assert!(a.signed_distance > 0.0 && b.signed_distance > 0.0, "{d}");
        assert!(
            (a.signed_distance - b.signed_distance).abs() <= step * (1.0 + 1e-6),
            "{d}: {a:?} {b:?}"
        );
        for accuracy in [WindingAccuracy::EXACT, WindingAccuracy::FAST] {
            let (wa, wb) = (
                w.winding_number(inner, accuracy),
                w.winding_number(outer, accuracy),
            );
            assert!(wa.abs() < 1e-9 && wb.abs() < 1e-9, "{d}: {wa:e} {wb:e}");
        }
        assert!(winding.signed_closest_point(outer).unwrap().signed_distance > 0.0);
    }
}

#[test]
fn batches_mixing_near_and_far_points_equal_single_queries() {
    // Packets of four winding-number queries take far points out of the
    // shared walk; sorted batches seed each query with the last one's facet.
    let mesh = sphere(24, 48);
    let pseudo = SignedDistance::new(&mesh, &SignOptions::PSEUDO_NORMAL).unwrap();
    let w = WindingNumbers::new(&mesh).unwrap();
    let mut rng = common::Rng::new(17);
    let far = far_points();
    let points: Vec<DVec3> = (0..5000)
        .map(|k| {
            if k % 3 == 0 {
                far[k % far.len()]
            } else {
                rng.cube() * 1.5
            }
        })
        .collect();
    let mut signed = vec![None; points.len()];
    pseudo.signed_closest_points(&points, &mut signed).unwrap();
    for accuracy in [WindingAccuracy::FAST, WindingAccuracy::EXACT] {
        let mut winding = vec![0.0; points.len()];
        w.winding_numbers(&points, accuracy, &mut winding).unwrap();
        for (k, p) in points.iter().enumerate() {
            assert_eq!(
                winding[k].to_bits(),
                w.winding_number(*p, accuracy).to_bits(),
                "{p}"
            );
        }
    }
    for (k, p) in points.iter().enumerate() {
        assert_eq!(signed[k], pseudo.signed_closest_point(*p), "{p}");
    }
}

#[test]
fn the_centroid_of_an_inward_surface_is_inside_it_by_auto_alone() {
    // Inside-out: at the centroid of a closed surface whose facets face
    // inward, w = −1; `Auto` says inside, the methods that follow the
    // facets say outside (the pseudo-normal describes the complement).
    let mut meshes = vec![("inverted sphere".to_string(), flipped(&closed_sphere()))];
    if let Some((dir, entries)) = corpus() {
        let horse = entries.iter().find(|e| e["name"] == "c3d-horse").unwrap();
        meshes.push(("c3d-horse".into(), common::load(&dir, horse)));
        let bunny = entries.iter().find(|e| e["name"] == "bunny-npm").unwrap();
        meshes.push(("bunny-npm flipped".into(), flipped(&common::load(&dir, bunny))));
    }
    for (name, mesh) in &meshes {
        let measures = mesh.measures();
        assert!(measures.volume < 0.0, "{name}");
        let centre = measures.centroid;
        let exact = winding_number_brute_force(mesh, centre);
        assert!((exact + 1.0).abs() < 1e-9, "{name}: w = {exact}");
        let want = closest_point_brute_force(mesh, centre).unwrap().distance;
        assert!(want > 1e-3 * measures.bounding_box.unwrap().diagonal(), "{name}");
        for (method, inside) in [
            (SignMethod::Auto, true),
            (SignMethod::ReversedPseudoNormal, true),
            (SignMethod::PseudoNormal, false),
            (SignMethod::WindingNumber, false),
        ] {
            let sdf = SignedDistance::new(mesh, &SignOptions::AUTO.with_method(method)).unwrap();
            let got = sdf.signed_closest_point(centre).unwrap().signed_distance;
            assert_eq!(got, if inside { -want } else { want }, "{name} {method:?}");
        }
    }
}
