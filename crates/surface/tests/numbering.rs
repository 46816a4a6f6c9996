//! Vertex numbering is part of the API: position-only mutations keep the
//! facets and every vertex's index, and answer every query exactly as a
//! surface built afresh at the new positions; topology-changing mutations
//! return a `VertexMap` that agrees with the positions.

use std::collections::HashMap;

use surface::prelude::*;
use surface_testkit::Rng;

const NOISY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny-noisy.stl");

fn bunny() -> Surface {
    Surface::load_from_file(NOISY).unwrap()
}

/// Points in and around the bunny's box, and points near its surface.
fn probes(s: &Surface) -> Vec<DVec3> {
    let b = s.bounding_box().unwrap();
    let (c, h) = (b.center(), (b.max - b.min) * 0.6);
    let mut rng = Rng::new(7);
    let mut points: Vec<DVec3> = (0..60).map(|_| c + rng.cube() * h).collect();
    let scale = b.diagonal() * 1e-3;
    points.extend((0..40).map(|k| s.positions()[k * 37 % s.vertex_count()] + rng.cube() * scale));
    points
}

/// Everything the queries say, as bits, so that equality means bit for bit.
fn answers(s: &Surface, points: &[DVec3]) -> Vec<u64> {
    let mut a = Vec::new();
    let m = s.measures();
    a.extend([m.area, m.volume, m.centroid.x, m.centroid.y, m.centroid.z].map(f64::to_bits));
    a.extend([s.is_closed(), s.is_oriented(), s.is_manifold()].map(u64::from));
    for &p in points {
        let c = s.closest_point(p).unwrap();
        a.extend([c.squared_distance.to_bits(), c.facet as u64]);
        a.extend(c.point.to_array().map(f64::to_bits));
        a.push(s.signed_distance(p).unwrap().to_bits());
        for method in [SignMethod::PseudoNormal, SignMethod::WindingNumber] {
            let options = SignOptions::AUTO.with_method(method);
            a.push(s.signed_distance_with(p, &options).unwrap().to_bits());
        }
        a.push(s.winding_number(p).to_bits());
        a.push(s.winding_number_with(p, WindingAccuracy::EXACT).to_bits());
        a.push(u64::from(s.is_inside(p)));
    }
    a.extend(
        s.mean_curvature(&surface::smooth::CurvatureOptions::DEFAULT)
            .iter()
            .map(|k| k.map_or(u64::MAX, f64::to_bits)),
    );
    a.extend(
        s.gaussian_curvature(&surface::smooth::CurvatureOptions::DEFAULT)
            .iter()
            .map(|k| k.map_or(u64::MAX, f64::to_bits)),
    );
    a
}

type Mutation = (&'static str, fn(&mut Surface));

#[test]
fn position_only_mutations_keep_numbering_and_match_a_fresh_surface() {
    let mutations: Vec<Mutation> = vec![
        ("taubin", |s| {
            s.smooth(&Method::default(), &SmoothOptions::NONE).unwrap();
        }),
        ("explicit", |s| {
            s.smooth(&Method::Explicit(Explicit::DEFAULT), &SmoothOptions::NONE)
                .unwrap();
        }),
        ("implicit", |s| {
            s.smooth(&Method::Implicit(Implicit::DEFAULT), &SmoothOptions::NONE)
                .unwrap();
        }),
        ("translate", |s| s.translate(DVec3::new(1.5, -0.5, 0.25)).unwrap()),
        ("rotate", |s| {
            s.rotate(DMat3::from_rotation_y(0.7), DVec3::new(0.0, 4.0, 0.0))
                .unwrap()
        }),
        ("scale", |s| {
            s.scale(DVec3::new(1.2, 0.8, 1.1), DVec3::new(0.0, 4.0, 0.0))
                .unwrap()
        }),
        ("set_positions", |s| {
            let mut rng = Rng::new(3);
            let p: Vec<DVec3> = s.positions().iter().map(|&q| q + rng.cube() * 0.01).collect();
            s.set_positions(&p).unwrap();
        }),
    ];
    for (name, mutate) in mutations {
        let mut s = bunny();
        let points = probes(&s);
        let (facets, vertices) = (s.facets().to_vec(), s.vertex_count());
        // Every derived structure exists before the mutation, so that a stale
        // one would answer below.
        s.prepare(&Prepare::ALL);
        let before = answers(&s, &points);
        mutate(&mut s);
        assert_eq!(s.facets(), &facets[..], "{name}: facets");
        assert_eq!(s.vertex_count(), vertices, "{name}: vertex count");
        let fresh = Surface::from_indexed(s.positions().to_vec(), facets.clone()).unwrap();
        assert_eq!(s.mesh(), fresh.mesh(), "{name}: connectivity");
        let now = answers(&s, &points);
        assert_ne!(now, before, "{name} changed nothing the queries see");
        assert_eq!(now, answers(&fresh, &points), "{name}: queries");
    }
}

#[test]
fn mirroring_flips_each_facet_in_place() {
    type Mirror = (&'static str, fn(&mut Surface));
    let mirrors: [Mirror; 2] = [
        ("mirror", |s| {
            s.mirror(DVec3::new(1.0, 0.2, 0.0), DVec3::X).unwrap()
        }),
        ("scale -1", |s| {
            s.scale(DVec3::new(1.0, -1.0, 1.0), DVec3::Y).unwrap()
        }),
    ];
    for (name, mutate) in mirrors {
        let mut s = bunny();
        let points = probes(&s);
        s.prepare(&Prepare::ALL);
        let flipped: Vec<[u32; 3]> = s.facets().iter().map(|&[a, b, c]| [a, c, b]).collect();
        let vertices = s.vertex_count();
        mutate(&mut s);
        assert_eq!(s.facets(), &flipped[..], "{name}: facets");
        assert_eq!(s.vertex_count(), vertices, "{name}: vertex count");
        assert!(s.volume() > 0.0, "{name}: still outward");
        let fresh = Surface::from_indexed(s.positions().to_vec(), flipped).unwrap();
        assert_eq!(answers(&s, &points), answers(&fresh, &points), "{name}: queries");
    }
}

#[test]
fn coincident_vertices_stay_distinct() {
    let mut s = bunny();
    let mut p = s.positions().to_vec();
    let (a, b) = (s.facets()[0][0] as usize, s.facets()[0][1] as usize);
    p[b] = p[a];
    s.set_positions(&p).unwrap();
    assert_eq!(s.positions().len(), p.len());
    assert_eq!(s.positions()[a], s.positions()[b]);
    assert_eq!(s.mesh().connectivity().collapsed_facet_count(), 0);
}

#[test]
fn refused_positions_change_nothing() {
    let mut s = bunny();
    let points = probes(&s);
    let before = answers(&s, &points);
    let n = s.vertex_count();
    let mut bad = s.positions().to_vec();
    bad[n / 2].y = f64::NAN;
    assert!(matches!(
        s.set_positions(&bad),
        Err(SurfaceError::Mesh(PoolError::NonFiniteVertex { vertex })) if vertex == n / 2
    ));
    bad[n / 2].y = 1e39;
    assert!(matches!(s.set_positions(&bad), Err(SurfaceError::OutOfRange { vertex }) if vertex == n / 2));
    assert!(matches!(
        s.set_positions(&bad[1..]),
        Err(SurfaceError::Mesh(PoolError::PositionCount { .. }))
    ));
    assert_eq!(answers(&s, &points), before);
}

/// The facets of `s` as sorted vertex triples, counted.
fn facet_multiset(facets: impl Iterator<Item = [u32; 3]>) -> HashMap<[u32; 3], usize> {
    let mut m = HashMap::new();
    for mut f in facets {
        f.sort_unstable();
        *m.entry(f).or_default() += 1;
    }
    m
}

#[test]
fn sanitize_maps_every_kept_vertex_to_its_position() {
    // A bunny with an isolated vertex, a collapsed facet, a duplicate and
    // two flipped facets.
    let b = bunny();
    let mut positions = b.positions().to_vec();
    positions.insert(5, DVec3::splat(100.0));
    let shift = |v: u32| if v >= 5 { v + 1 } else { v };
    let mut facets: Vec<[u32; 3]> = b.facets().iter().map(|f| f.map(shift)).collect();
    facets[10] = [facets[10][0], facets[10][2], facets[10][1]];
    facets[20] = [facets[20][0], facets[20][2], facets[20][1]];
    facets.push(facets[50]);
    facets.push([facets[60][0], facets[60][0], facets[60][1]]);
    let mut s = Surface::from_indexed(positions.clone(), facets.clone()).unwrap();
    let (report, map) = s.sanitize(&SanitizeOptions::ALL).unwrap();
    map.validate().unwrap();
    assert_eq!(
        (map.old_count(), map.new_count()),
        (positions.len(), s.vertex_count())
    );
    assert_eq!(map.new_index(5), None, "the isolated vertex is removed");
    assert_eq!(report.removed_vertices, 1);
    for (old, new) in map.iter().enumerate() {
        if let Some(new) = new {
            assert_eq!(s.positions()[new], positions[old], "vertex {old}");
        }
    }
    assert_eq!(map.carry(&positions).unwrap(), s.positions());
    // The kept facets, mapped, are the new facets (up to winding).
    let kept = facets[..facets.len() - 2]
        .iter()
        .take(b.facet_count())
        .map(|f| f.map(|v| map.new_index(v as usize).unwrap() as u32));
    assert_eq!(facet_multiset(kept), facet_multiset(s.facets().iter().copied()));
    assert!(s.is_closed() && s.is_oriented() && s.volume() > 0.0);
}

#[test]
fn weld_maps_every_vertex_into_its_cluster() {
    // The smoothed bunny with one vertex split in two near copies, and a
    // vertex no facet uses.
    let mut s = bunny();
    let mut positions = s.positions().to_vec();
    let mut facets = s.facets().to_vec();
    let diagonal = s.bounding_box().unwrap().diagonal();
    let v = facets[0][0];
    positions.push(positions[v as usize] + DVec3::splat(1e-9 * diagonal));
    facets[0][0] = positions.len() as u32 - 1;
    positions.push(DVec3::splat(-50.0));
    s = Surface::from_indexed(positions.clone(), facets.clone()).unwrap();
    assert!(!s.is_closed(), "split");
    let map = s.weld(1e-7).unwrap();
    map.validate().unwrap();
    assert!(s.is_closed(), "welded");
    assert_eq!(map.old_count(), positions.len());
    assert_eq!(map.new_count(), positions.len() - 2);
    assert_eq!(map.new_index(positions.len() - 1), None, "unused vertex");
    assert_eq!(map.new_index(positions.len() - 2), map.new_index(v as usize));
    for (old, new) in map.iter().enumerate() {
        if let Some(new) = new {
            let d = s.positions()[new].distance(positions[old]);
            assert!(d <= 1e-7 * diagonal, "vertex {old} moved {d}");
        }
    }
    // Facets keep their order: each new facet is the old one, mapped.
    for (f, (old, new)) in facets.iter().zip(s.facets()).enumerate() {
        assert_eq!(
            old.map(|v| map.new_index(v as usize).unwrap() as u32),
            *new,
            "facet {f}"
        );
    }
}
