//! `Auto` signs on closed surfaces facing either way: against the exact
//! winding number's `|w| > 0.5` (the catalog's probe figures, with their
//! sign reversed for every mesh flipped here), and against the same
//! surface facing the other way (flipping every facet must not move a
//! sign).

mod common;

use common::{corpus, cube, query_points};
use surface_bvh::{
    Bvh, ClosestPoint, Feature, PseudoNormals, SignMethod, SignOptions, SignedDistance, WindingAccuracy,
    WindingNumbers,
};
use surface_core::Mesh;
use surface_core::glam::DVec3;

/// Every facet flipped: the same surface facing the other way.
fn flipped(mesh: &Mesh) -> Mesh {
    let facets = mesh.facets().iter().map(|&[a, b, c]| [a, c, b]).collect();
    Mesh::from_indexed(mesh.positions().to_vec(), facets).unwrap()
}

/// Whether the pseudo-normal of the closest feature nearly cancels: the
/// surface folds back on itself there (as on a fin of no thickness, such as
/// one at a vertex of c3d-horse), which the pseudo-normal's premise (a
/// surface that does not cross or touch itself) excludes and where its sign
/// is rounding noise. An edge folds when its two face normals nearly cancel,
/// a vertex when its angle-weighted normal is below a tenth of its angles'
/// sum.
fn folds(mesh: &Mesh, normals: &PseudoNormals, c: &ClosestPoint) -> bool {
    let n = normals.normal(c.facet, c.feature).length();
    match c.feature {
        Feature::Face => false,
        Feature::Edge(_) => n < 0.2,
        Feature::Vertex(k) => {
            let v = mesh.facets()[c.facet][k as usize];
            let angles: f64 = mesh
                .facets()
                .iter()
                .filter_map(|f| {
                    let k = f.iter().position(|&x| x == v)?;
                    let p = f.map(|x| mesh.positions()[x as usize]);
                    Some((p[(k + 1) % 3] - p[k]).angle_between(p[(k + 2) % 3] - p[k]))
                })
                .sum();
            n < 0.1 * angles
        }
    }
}

fn point(value: &serde_json::Value) -> DVec3 {
    let v: Vec<f64> = value
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    DVec3::new(v[0], v[1], v[2])
}

#[test]
fn auto_resolves_by_topology_and_the_sign_of_the_volume() {
    let outward = cube(&[]);
    assert_eq!(SignMethod::Auto.resolve(&outward), SignMethod::PseudoNormal);
    assert_eq!(
        SignMethod::Auto.resolve(&flipped(&outward)),
        SignMethod::ReversedPseudoNormal
    );
    // Open, inconsistently oriented, and closed and oriented with no volume
    // (a triangle and its back): the winding number.
    assert_eq!(SignMethod::Auto.resolve(&cube(&[3])), SignMethod::WindingNumber);
    let mut facets = outward.facets().to_vec();
    facets[5] = [facets[5][0], facets[5][2], facets[5][1]];
    let misoriented = Mesh::from_indexed(outward.positions().to_vec(), facets).unwrap();
    assert!(!misoriented.connectivity().is_oriented());
    assert_eq!(SignMethod::Auto.resolve(&misoriented), SignMethod::WindingNumber);
    let sheet =
        Mesh::from_indexed(vec![DVec3::ZERO, DVec3::X, DVec3::Y], vec![[0, 1, 2], [0, 2, 1]]).unwrap();
    assert!(sheet.connectivity().is_closed() && sheet.connectivity().is_oriented());
    assert_eq!(SignMethod::Auto.resolve(&sheet), SignMethod::WindingNumber);
    // The explicit methods resolve to themselves.
    for m in [
        SignMethod::PseudoNormal,
        SignMethod::ReversedPseudoNormal,
        SignMethod::WindingNumber,
    ] {
        assert_eq!(m.resolve(&outward), m);
        let sdf = SignedDistance::new(&outward, &SignOptions::AUTO.with_method(m)).unwrap();
        assert_eq!(sdf.method(), m);
    }
}

#[test]
fn shared_parts_give_what_auto_builds() {
    let inward = flipped(&cube(&[]));
    let bvh = std::sync::Arc::new(Bvh::new(&inward).unwrap());
    let normals = std::sync::Arc::new(PseudoNormals::new(&inward));
    let shared = SignedDistance::with_reversed_pseudo_normals(bvh.clone(), normals.clone()).unwrap();
    shared.validate().unwrap();
    let auto = SignedDistance::new(&inward, &SignOptions::AUTO).unwrap();
    assert_eq!(shared.method(), auto.method());
    let plain = SignedDistance::with_pseudo_normals(bvh, normals).unwrap();
    for p in query_points(&inward, 300, 300, 5) {
        let (a, b, c) = (
            shared.signed_closest_point(p).unwrap(),
            auto.signed_closest_point(p).unwrap(),
            plain.signed_closest_point(p).unwrap(),
        );
        assert_eq!(a, b, "{p}");
        // Reversed exactly where the distance is not 0.
        assert_eq!(a.signed_distance, -c.signed_distance + 0.0, "{p}");
    }
    let other = std::sync::Arc::new(PseudoNormals::new(&cube(&[0])));
    let bvh = std::sync::Arc::new(Bvh::new(&inward).unwrap());
    assert!(SignedDistance::with_reversed_pseudo_normals(bvh, other).is_err());
}

#[test]
fn auto_signs_the_catalog_probes_of_every_closed_oriented_mesh_either_way() {
    // The catalog's winding numbers are brute-force float64 sums; flipping
    // every facet negates them. `Auto` is negative where |w| is about 1,
    // positive where it is about 0, on both orientations.
    let Some((dir, entries)) = corpus() else { return };
    let mut checked = [0usize; 2];
    for e in entries.iter().filter(|e| common::closed_oriented(e)) {
        let Some(probes) = e["probes"].as_object().filter(|p| !p.is_empty()) else {
            continue;
        };
        let name = e["name"].as_str().unwrap();
        let volume = e["stats"]["volume"].as_f64().unwrap();
        let original = common::load(&dir, e);
        for (k, (mesh, sign)) in [(original.clone(), 1.0), (flipped(&original), -1.0)]
            .into_iter()
            .enumerate()
        {
            let sdf = SignedDistance::new(&mesh, &SignOptions::AUTO).unwrap();
            let expected = if volume * sign > 0.0 {
                SignMethod::PseudoNormal
            } else {
                SignMethod::ReversedPseudoNormal
            };
            assert_eq!(sdf.method(), expected, "{name} ({sign})");
            let w = WindingNumbers::from_bvh(sdf.bvh().clone());
            for (label, probe) in probes {
                let p = point(&probe["point"]);
                let want = sign * probe["winding_number"].as_f64().unwrap();
                let exact = w.winding_number(p, WindingAccuracy::EXACT);
                assert!(
                    (exact - want).abs() <= 1e-6,
                    "{name} ({sign}) {label}: {exact} vs {want}"
                );
                let s = sdf.signed_closest_point(p).unwrap();
                if (want.abs() - 0.5).abs() > 0.25 && s.signed_distance != 0.0 {
                    assert_eq!(
                        s.signed_distance < 0.0,
                        want.abs() > 0.5,
                        "{name} ({sign}) {label}: w {want}, {s:?}"
                    );
                }
            }
            checked[k] += 1;
        }
    }
    eprintln!("{checked:?} closed oriented meshes checked, as given and flipped");
    assert!(checked[0] >= 50 && checked[1] == checked[0], "{checked:?}");
}

#[test]
fn auto_agrees_with_the_winding_magnitude_inside_and_outside_inward_meshes() {
    // Inward meshes: c3d-horse as the corpus has it, and every closed
    // outward mesh of one component flipped. At points in and around them,
    // wherever the exact winding number is clearly 0 or −1, `Auto` says
    // inside exactly where |w| > 0.5 (but nearest to a fold, where no
    // pseudo-normal sign holds), and gives the sign the same surface facing
    // outward gets.
    let Some((dir, entries)) = corpus() else { return };
    let mut inward: Vec<(String, Mesh, Option<Mesh>)> = Vec::new();
    for e in entries
        .iter()
        .filter(|e| common::closed_oriented(e) && e["stats"]["components"] == 1)
    {
        let name = e["name"].as_str().unwrap().to_string();
        let mesh = common::load(&dir, e);
        if e["stats"]["volume"].as_f64().unwrap() < 0.0 {
            inward.push((name, mesh, None));
        } else {
            inward.push((format!("{name} flipped"), flipped(&mesh), Some(mesh)));
        }
    }
    assert!(inward.iter().any(|(name, ..)| name == "c3d-horse"));
    let (mut inside, mut outside, mut at_folds) = (0, 0, 0);
    for (k, (name, mesh, outward)) in inward.iter().enumerate() {
        let sdf = SignedDistance::new(mesh, &SignOptions::AUTO).unwrap();
        assert_eq!(sdf.method(), SignMethod::ReversedPseudoNormal, "{name}");
        let normals = PseudoNormals::new(mesh);
        let w = WindingNumbers::from_bvh(sdf.bvh().clone());
        let original = outward
            .as_ref()
            .map(|m| SignedDistance::new(m, &SignOptions::AUTO).unwrap());
        let diag = surface_core::Aabb::of_points(mesh.positions())
            .unwrap()
            .diagonal();
        for p in query_points(mesh, 60, 60, 700 + k as u64) {
            let exact = w.winding_number(p, WindingAccuracy::EXACT);
            if (exact - exact.round()).abs() > 1e-3 || !(exact.round() == 0.0 || exact.round() == -1.0) {
                continue;
            }
            let s = sdf.signed_closest_point(p).unwrap();
            if s.closest.distance() <= 1e-9 * diag {
                continue;
            }
            let is_inside = exact.abs() > 0.5;
            if (s.signed_distance < 0.0) != is_inside {
                // Only where the pseudo-normal is noise, by its definition.
                assert!(folds(mesh, &normals, &s.closest), "{name}: {p} w {exact} {s:?}");
                eprintln!("{name}: {p} (w = {exact:.1}) is nearest to a fold: {s:?}");
                at_folds += 1;
                continue;
            }
            if is_inside {
                inside += 1;
            } else {
                outside += 1;
            }
            if let Some(o) = &original {
                let t = o.signed_closest_point(p).unwrap();
                assert_eq!(
                    t.signed_distance.signum(),
                    s.signed_distance.signum(),
                    "{name}: {p}"
                );
            }
        }
    }
    eprintln!(
        "{} inward meshes: {inside} points inside, {outside} outside, {at_folds} nearest to a fold",
        inward.len()
    );
    assert!(
        inward.len() >= 25 && inside >= 500 && outside >= 500,
        "{inside} {outside}"
    );
    assert!(at_folds * 1000 <= inside + outside, "{at_folds}");
}
