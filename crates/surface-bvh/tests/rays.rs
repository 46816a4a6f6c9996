//! Ray queries: against a brute-force reference over all facets, analytic
//! hits on the cube, and watertightness through a vertex shared by many
//! facets and along shared edges.

mod common;

use common::{Rng, corpus, cube, sphere};
use surface_bvh::{Bvh, Ray, RayHit, closest_point_on_triangle};
use surface_core::glam::DVec3;
use surface_core::{Facet, Mesh, WeldOptions};

/// Möller–Trumbore over every facet (not watertight; generic rays only).
fn brute_force_first_hit(mesh: &Mesh, ray: &Ray) -> Option<(f64, usize)> {
    let mut best: Option<(f64, usize)> = None;
    for i in 0..mesh.facets().len() {
        let [a, b, c] = mesh.facet(i).vertices;
        let (e1, e2) = (b - a, c - a);
        let pv = ray.direction.cross(e2);
        let det = e1.dot(pv);
        if det == 0.0 {
            continue;
        }
        let tv = ray.origin - a;
        let u = tv.dot(pv) / det;
        let qv = tv.cross(e1);
        let v = ray.direction.dot(qv) / det;
        let t = e2.dot(qv) / det;
        if u >= 0.0
            && v >= 0.0
            && u + v <= 1.0
            && t >= 0.0
            && t <= ray.max_t
            && best.is_none_or(|(bt, _)| t < bt)
        {
            best = Some((t, i));
        }
    }
    best
}

fn check_hit(mesh: &Mesh, ray: &Ray, hit: &RayHit) {
    let p = ray.at(hit.t);
    let f = mesh.facet(hit.facet).vertices;
    let from_bary = f[0] * hit.barycentric[0] + f[1] * hit.barycentric[1] + f[2] * hit.barycentric[2];
    let scale = 1.0 + p.abs().max_element();
    assert!((from_bary - p).length() <= 1e-9 * scale, "{hit:?}");
    assert!(closest_point_on_triangle(p, f).squared_distance.sqrt() <= 1e-9 * scale);
}

#[test]
fn rays_agree_with_brute_force_on_corpus_meshes() {
    let Some((dir, entries)) = corpus() else { return };
    let mut rng = Rng(99);
    let mut hits = Vec::new();
    for e in entries.iter().step_by(7) {
        let mesh = common::load(&dir, e);
        let bvh = Bvh::new(&mesh).unwrap();
        let b = bvh.bounding_box().unwrap();
        for _ in 0..100 {
            let origin = b.center() + (b.max - b.min) * rng.cube();
            let ray = Ray::new(origin, rng.cube());
            let first = bvh.first_hit(&ray);
            let reference = brute_force_first_hit(&mesh, &ray);
            bvh.all_hits(&ray, &mut hits);
            assert_eq!(first.is_some(), bvh.any_hit(&ray).is_some());
            assert_eq!(first, hits.first().copied());
            if let (Some(h), Some((t, _))) = (first, reference) {
                assert!(
                    (h.t - t).abs() <= 1e-9 * t.max(1.0),
                    "{}: {h:?} vs {t}",
                    e["name"]
                );
                check_hit(&mesh, &ray, &h);
            } else {
                // A miss of one and a hit of the other can only be a graze.
                assert_eq!(first.is_some(), reference.is_some(), "{}: {ray:?}", e["name"]);
            }
        }
    }
}

#[test]
fn cube_rays_hit_where_expected() {
    let mesh = cube(&[]);
    let bvh = Bvh::new(&mesh).unwrap();
    let ray = Ray::new(DVec3::new(0.25, 0.5, -1.0), DVec3::Z);
    let hit = bvh.first_hit(&ray).unwrap();
    assert_eq!(hit.t, 1.0);
    let mut all = Vec::new();
    bvh.all_hits(&ray, &mut all);
    assert_eq!(all.iter().map(|h| h.t).collect::<Vec<_>>(), [1.0, 2.0]);
    assert!(bvh.first_hit(&Ray { max_t: 0.5, ..ray }).is_none());
    assert!(
        bvh.first_hit(&Ray::new(DVec3::new(3.0, 0.5, 0.5), DVec3::X))
            .is_none()
    );
    assert!(bvh.first_hit(&Ray::new(DVec3::ZERO, DVec3::ZERO)).is_none());
    assert!(
        bvh.first_hit(&Ray::segment(DVec3::splat(0.5), DVec3::new(0.5, 0.5, 3.0)))
            .is_some()
    );
}

#[test]
fn rays_through_shared_vertices_and_edges_do_not_leak() {
    // A fan of 64 triangles around an apex, and rays aimed at the apex and
    // along every spoke (shared edges): each must hit.
    let n = 64;
    let apex = DVec3::new(0.1, 0.2, 0.0);
    let rim = |k: usize| {
        let a = std::f64::consts::TAU * k as f64 / n as f64;
        apex + DVec3::new(a.cos(), a.sin(), 0.3 * (3.0 * a).sin())
    };
    let facets: Vec<Facet> = (0..n).map(|k| Facet::new(apex, rim(k), rim(k + 1))).collect();
    let mesh = Mesh::adopt_facets(&facets, &WeldOptions::EXACT).unwrap();
    let bvh = Bvh::new(&mesh).unwrap();
    for origin in [
        DVec3::new(0.3, -0.7, 2.0),
        DVec3::new(-1.0, 0.4, -3.0),
        DVec3::new(0.0, 0.0, 1.0),
    ] {
        let hit = bvh
            .first_hit(&Ray::new(origin, apex - origin))
            .expect("through the apex");
        assert!((hit.t - 1.0).abs() < 1e-12);
        for k in 0..n {
            let target = apex + (rim(k) - apex) * 0.37;
            assert!(
                bvh.first_hit(&Ray::new(origin, target - origin)).is_some(),
                "spoke {k}"
            );
        }
    }
    // From the centre of a closed sphere, every direction hits, including
    // those through its vertices.
    let sphere = sphere(24, 48);
    let bvh = Bvh::new(&sphere).unwrap();
    for &v in sphere.positions() {
        assert!(bvh.first_hit(&Ray::new(DVec3::ZERO, v)).is_some(), "vertex {v}");
    }
}
