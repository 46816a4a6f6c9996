//! Every mutation of a `Surface` is followed at once by queries, which must
//! agree with a freshly loaded copy of the saved result: a stale pool,
//! connectivity, tree or pseudo-normals would answer for the old shape.

use surface::bvh::WindingAccuracy;
use surface::prelude::*;

const NOISY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny-noisy.stl");

/// What the queries say about a surface.
#[derive(Debug)]
struct Answers {
    vertices: usize,
    facets: usize,
    closed: bool,
    oriented: bool,
    volume: f64,
    area: f64,
    distances: Vec<f64>,
    signed: Vec<f64>,
    winding: Vec<f64>,
    inside: Vec<bool>,
    curvature_sum: f64,
}

fn probes() -> Vec<DVec3> {
    // Inside, outside and near the bunny (its box is about 10 units wide).
    [
        (0.0, 4.0, 0.0),
        (8.0, 4.0, 1.0),
        (0.3, 9.0, -0.5),
        (-4.0, 1.0, 2.0),
        (2.0, 2.0, 2.0),
        (0.0, -3.0, 0.0),
    ]
    .iter()
    .map(|&(x, y, z)| DVec3::new(x, y, z))
    .collect()
}

fn answers(s: &Surface) -> Answers {
    let p = probes();
    Answers {
        vertices: s.positions().len(),
        facets: s.facets().len(),
        closed: s.is_closed(),
        oriented: s.is_oriented(),
        volume: s.volume(),
        area: s.area(),
        distances: p.iter().map(|&q| s.distance(q).unwrap()).collect(),
        signed: p.iter().map(|&q| s.signed_distance(q).unwrap()).collect(),
        winding: p
            .iter()
            .map(|&q| s.winding_number_with(q, WindingAccuracy::EXACT))
            .collect(),
        inside: p.iter().map(|&q| s.is_inside(q)).collect(),
        curvature_sum: s
            .gaussian_curvature(&surface::smooth::CurvatureOptions::DEFAULT)
            .iter()
            .flatten()
            .map(|k| k.abs())
            .sum(),
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
}

/// The saved file stores `f32`: agreement to that precision.
fn assert_agree(name: &str, now: &Answers, fresh: &Answers) {
    assert_eq!(
        (now.vertices, now.facets),
        (fresh.vertices, fresh.facets),
        "{name}: sizes"
    );
    assert_eq!(
        (now.closed, now.oriented),
        (fresh.closed, fresh.oriented),
        "{name}: topology"
    );
    assert!(
        close(now.volume, fresh.volume, 1e-5),
        "{name}: volume {} vs {}",
        now.volume,
        fresh.volume
    );
    assert!(close(now.area, fresh.area, 1e-5), "{name}: area");
    for (k, (a, b)) in now.distances.iter().zip(&fresh.distances).enumerate() {
        assert!(close(*a, *b, 1e-5), "{name}: distance {k}: {a} vs {b}");
    }
    for (k, (a, b)) in now.signed.iter().zip(&fresh.signed).enumerate() {
        assert!(close(*a, *b, 1e-5), "{name}: signed distance {k}: {a} vs {b}");
    }
    for (k, (a, b)) in now.winding.iter().zip(&fresh.winding).enumerate() {
        assert!((a - b).abs() < 1e-4, "{name}: winding {k}: {a} vs {b}");
    }
    assert_eq!(now.inside, fresh.inside, "{name}: inside");
    assert!(
        close(now.curvature_sum, fresh.curvature_sum, 1e-3),
        "{name}: curvature"
    );
}

/// A test surface: the noisy bunny, or a broken copy of it for the repairs.
fn bunny() -> Surface {
    Surface::load_from_file(NOISY).unwrap()
}

fn broken_bunny() -> Surface {
    let s = bunny();
    let mut facets: Vec<Facet> = (0..s.facets().len()).map(|i| s.mesh().facet(i)).collect();
    facets[10] = facets[10].flipped();
    facets[200] = facets[200].flipped();
    facets.push(facets[50]);
    Surface::from_facets(&facets).unwrap()
}

fn cracked_bunny() -> Surface {
    let s = bunny();
    let mut facets: Vec<Facet> = (0..s.facets().len()).map(|i| s.mesh().facet(i)).collect();
    facets[0].vertices[0] += DVec3::splat(1e-6);
    Surface::from_facets(&facets).unwrap()
}

type Mutation = (&'static str, fn() -> Surface, fn(&mut Surface));

#[test]
fn every_mutation_is_seen_by_the_very_next_query() {
    let mutations: Vec<Mutation> = vec![
        ("smooth", bunny, |s| {
            s.smooth(&Method::default(), &SmoothOptions::NONE).unwrap();
        }),
        ("smooth implicit", bunny, |s| {
            s.smooth(&Method::Implicit(Implicit::DEFAULT), &SmoothOptions::NONE)
                .unwrap();
        }),
        ("translate", bunny, |s| {
            s.translate(DVec3::new(1.5, -0.5, 0.25)).unwrap()
        }),
        ("rotate", bunny, |s| {
            s.rotate(DMat3::from_rotation_z(0.4), DVec3::new(0.0, 4.0, 0.0))
                .unwrap()
        }),
        ("scale", bunny, |s| {
            s.scale(DVec3::new(1.2, 0.8, 1.1), DVec3::new(0.0, 4.0, 0.0))
                .unwrap()
        }),
        ("scale mirrored", bunny, |s| {
            s.scale(DVec3::new(-1.0, 1.0, 1.0), DVec3::new(1.0, 0.0, 0.0))
                .unwrap()
        }),
        ("mirror", bunny, |s| {
            s.mirror(DVec3::new(1.0, 0.2, 0.0), DVec3::new(0.5, 0.0, 0.0))
                .unwrap()
        }),
        ("sanitize", broken_bunny, |s| {
            s.sanitize(&SanitizeOptions::ALL).unwrap();
        }),
        ("weld", cracked_bunny, |s| {
            s.weld(1e-6).unwrap();
        }),
    ];
    let dir = std::env::temp_dir().join(format!("surface-coherence-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, make, mutate) in mutations {
        let mut s = make();
        let before = answers(&s);
        mutate(&mut s);
        let now = answers(&s);
        // The mutation must change something the queries see, or the
        // comparison below could not catch staleness.
        let changed = now.volume != before.volume
            || now.distances != before.distances
            || now.vertices != before.vertices
            || now.oriented != before.oriented;
        assert!(changed, "{name} changed nothing visible");
        let path = dir.join(format!("{}.stl", name.replace(' ', "-")));
        s.save_into_file(&path, StlFormat::Binary).unwrap();
        let fresh = answers(&Surface::load_from_file(&path).unwrap());
        assert_agree(name, &now, &fresh);
        // Orientation-reversing transforms flip the winding: still outward.
        assert!(now.volume > 0.0, "{name}: volume {}", now.volume);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn rejected_mutations_change_nothing() {
    let mut s = bunny();
    let before = answers(&s);
    assert!(
        s.smooth(&Method::Taubin(Taubin::new(0.5, -0.4, 5)), &SmoothOptions::NONE)
            .is_err()
    );
    assert!(s.scale(DVec3::new(0.0, 1.0, 1.0), DVec3::ZERO).is_err());
    assert!(s.translate(DVec3::new(f64::NAN, 0.0, 0.0)).is_err());
    assert!(
        s.rotate(DMat3::from_diagonal(DVec3::new(2.0, 1.0, 1.0)), DVec3::ZERO)
            .is_err()
    );
    assert!(s.mirror(DVec3::ZERO, DVec3::ZERO).is_err());
    assert!(s.weld(-1.0).is_err());
    let after = answers(&s);
    assert_eq!(format!("{before:?}"), format!("{after:?}"));
}

#[test]
fn an_explicit_format_reads_what_detection_reads() {
    let detected = Surface::load_from_file(NOISY).unwrap();
    let binary = Surface::load_from_file_as(NOISY, StlFormat::Binary).unwrap();
    assert_eq!(detected.positions(), binary.positions());
    let err = Surface::load_from_file_as(NOISY, StlFormat::Ascii).unwrap_err();
    assert!(err.to_string().contains("bunny-noisy.stl"), "{err}");
}
