//! Bad input, pins, degenerate triangles and determinism.

use glam::DVec3;
use surface_core::Mesh;
use surface_smooth::{
    Boundary, Explicit, Implicit, Method, SmoothError, SmoothOptions, Smoother, Status, Taubin,
};

use crate::{icosphere, noisy};

/// A cube of side 2 whose faces are split into `n × n` quads.
fn cube(n: usize) -> Mesh {
    let mut facets = Vec::new();
    for axis in 0..3 {
        for side in [-1.0, 1.0] {
            let point = |i: usize, j: usize| {
                let (u, v) = (-1.0 + 2.0 * i as f64 / n as f64, -1.0 + 2.0 * j as f64 / n as f64);
                let mut c = [0.0; 3];
                c[axis] = side;
                c[(axis + 1) % 3] = u;
                c[(axis + 2) % 3] = v;
                DVec3::from_array(c)
            };
            for i in 0..n {
                for j in 0..n {
                    let (a, b, c, d) = (point(i, j), point(i + 1, j), point(i + 1, j + 1), point(i, j + 1));
                    let quad = if side > 0.0 {
                        [[a, b, c], [a, c, d]]
                    } else {
                        [[a, c, b], [a, d, c]]
                    };
                    for t in quad {
                        facets.push(surface_core::Facet::new(t[0], t[1], t[2]));
                    }
                }
            }
        }
    }
    Mesh::adopt_facets(&facets, &surface_core::WeldOptions::EXACT).unwrap()
}

fn bits(p: &[DVec3]) -> Vec<[u64; 3]> {
    p.iter().map(|q| q.to_array().map(f64::to_bits)).collect()
}

#[test]
fn a_cube_moves_every_corner_unless_the_feature_lock_holds_them() {
    let mesh = cube(1);
    assert!(mesh.connectivity().is_closed());
    // Every corner lies on 90° edges: a 30° lock pins all eight.
    let locked = SmoothOptions::NONE.with_feature_angle(30.0);
    for method in [Method::default(), Method::Implicit(Implicit::DEFAULT)] {
        let (p, report) = surface_smooth::smooth(&mesh, &method, &SmoothOptions::NONE).unwrap();
        assert_eq!(report.status, Status::Ok);
        assert_eq!(report.pinned_vertices, 0);
        for (v, (q, r)) in p.iter().zip(mesh.positions()).enumerate() {
            assert!(
                q.is_finite() && (*q - *r).length() > 1e-3 && q.length() < r.length(),
                "{method:?}: corner {v} moves inward, to {q}"
            );
        }
        let (p, report) = surface_smooth::smooth(&mesh, &method, &locked).unwrap();
        assert_eq!(report.pinned_vertices, 8, "{method:?}");
        assert_eq!(bits(&p), bits(mesh.positions()), "{method:?}: every corner stays");
    }
}

#[test]
fn every_bad_input_is_refused_and_leaves_positions_bit_identical() {
    let mesh = noisy(&icosphere(2, 1.0), 0.01, 3);
    let smoother = Smoother::new(&mesh, &SmoothOptions::NONE).unwrap();
    let bad = [
        Method::Explicit(Explicit::new(0.0, 1)),
        Method::Explicit(Explicit::new(1.5, 1)),
        Method::Explicit(Explicit::new(f64::NAN, 1)),
        Method::Explicit(Explicit::new(0.5, 0)),
        Method::Taubin(Taubin::new(0.5, -0.4, 5)),
        Method::Taubin(Taubin::new(0.5, -0.5, 5)),
        Method::Taubin(Taubin::new(0.5, f64::INFINITY, 5)),
        Method::Implicit(Implicit::new(0.0, 1)),
        Method::Implicit(Implicit::new(-1.0, 1)),
        Method::Implicit(Implicit::new(f64::NAN, 1)),
        Method::Implicit(Implicit::new(1.0, 0)),
    ];
    for method in bad {
        let mut p = mesh.positions().to_vec();
        let err = smoother.smooth(&method, &mut p).unwrap_err();
        assert_eq!(bits(&p), bits(mesh.positions()), "{method:?}: {err}");
    }
    let err = smoother
        .smooth(
            &Method::Taubin(Taubin::new(0.5, -0.4, 5)),
            &mut mesh.positions().to_vec(),
        )
        .unwrap_err();
    assert!(err.to_string().contains("band-pass"), "{err}");
    let empty = Mesh::from_indexed(vec![], vec![]).unwrap();
    assert_eq!(
        Smoother::new(&empty, &SmoothOptions::NONE).unwrap_err(),
        SmoothError::EmptySurface
    );
    let short_mask = SmoothOptions::NONE.with_mask(vec![true; 3]);
    assert!(matches!(
        Smoother::new(&mesh, &short_mask),
        Err(SmoothError::MaskLength { .. })
    ));
    let open = Mesh::from_indexed(vec![DVec3::ZERO, DVec3::X, DVec3::Y], vec![[0, 1, 2]]).unwrap();
    let keep = SmoothOptions::NONE.with_preserve_volume(true);
    let mut p = open.positions().to_vec();
    assert_eq!(
        Smoother::new(&open, &keep)
            .unwrap()
            .smooth(&Method::default(), &mut p),
        Err(SmoothError::NoVolume)
    );
}

#[test]
fn fixed_boundary_vertices_stay_bit_identical() {
    // A noisy open box: the cube without its top face.
    let cube = cube(6);
    let keep: Vec<[u32; 3]> = cube
        .facets()
        .iter()
        .copied()
        .filter(|f| !f.iter().all(|&v| cube.positions()[v as usize].z == 1.0))
        .collect();
    let open = noisy(
        &Mesh::from_indexed(cube.positions().to_vec(), keep).unwrap(),
        0.01,
        5,
    );
    let c = open.connectivity();
    assert!(c.boundary_edge_count() > 0);
    let options = SmoothOptions::NONE.with_boundary(Boundary::Fixed);
    for method in [Method::default(), Method::Implicit(Implicit::DEFAULT)] {
        let (p, report) = surface_smooth::smooth(&open, &method, &options).unwrap();
        assert!(report.pinned_vertices > 0);
        for (e, &[a, b]) in c.edges().iter().enumerate() {
            if c.edge_use_count(e) == 1 {
                for v in [a, b] {
                    assert_eq!(
                        p[v as usize].to_array().map(f64::to_bits),
                        open.positions()[v as usize].to_array().map(f64::to_bits)
                    );
                }
            }
        }
    }
}

#[test]
fn the_feature_lock_keeps_cube_corners_in_place() {
    let mesh = cube(4);
    let options = SmoothOptions::NONE.with_feature_angle(30.0);
    let (p, _) = surface_smooth::smooth(&mesh, &Method::default(), &options).unwrap();
    let (free, _) = surface_smooth::smooth(&mesh, &Method::default(), &SmoothOptions::NONE).unwrap();
    for (v, q) in mesh.positions().iter().enumerate() {
        if q.abs().cmpeq(DVec3::ONE).all() {
            assert_eq!(p[v], *q, "corner {q} is locked");
            assert_ne!(free[v], *q, "without the lock the corner moves");
        }
    }
}

#[test]
fn a_mask_moves_only_the_selected_vertices() {
    let mesh = noisy(&icosphere(2, 1.0), 0.02, 9);
    let mask: Vec<bool> = (0..mesh.positions().len()).map(|v| v % 3 == 0).collect();
    let options = SmoothOptions::NONE.with_mask(mask.clone());
    let (p, _) = surface_smooth::smooth(&mesh, &Method::default(), &options).unwrap();
    for (v, (&m, q)) in mask.iter().zip(mesh.positions()).enumerate() {
        assert_eq!(m, p[v] != *q, "vertex {v}");
    }
}

#[test]
fn degenerate_triangles_are_counted_and_never_give_nan() {
    // A sphere with one collapsed facet, one zero-area sliver and an isolated vertex.
    let base = icosphere(2, 1.0);
    let (mut p, mut f) = (base.positions().to_vec(), base.facets().to_vec());
    f.push([0, 0, 1]);
    let (a, b) = (p[f[5][0] as usize], p[f[5][1] as usize]);
    p.push((a + b) / 2.0);
    let mid = (p.len() - 1) as u32;
    f.push([f[5][0], mid, f[5][1]]);
    p.push(DVec3::new(5.0, 5.0, 5.0));
    let isolated = p.len() - 1;
    let mesh = Mesh::from_indexed(p, f).unwrap();
    let (q, report) = surface_smooth::smooth(&mesh, &Method::default(), &SmoothOptions::NONE).unwrap();
    assert!(q.iter().all(|x| x.is_finite()));
    assert_eq!(
        q[isolated],
        DVec3::new(5.0, 5.0, 5.0),
        "no pull toward the origin"
    );
    match report.status {
        Status::Degenerate { triangles, steps } => {
            assert!(triangles >= 2, "{triangles}");
            assert_eq!(steps, 10);
        }
        other => panic!("degenerate triangles were met, not {other}"),
    }
}

#[test]
fn positions_are_bit_identical_for_1_2_and_8_threads() {
    let mesh = noisy(&icosphere(5, 1.0), 0.01, 11);
    let run = |threads: usize, method: Method| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            bits(
                &surface_smooth::smooth(&mesh, &method, &SmoothOptions::NONE)
                    .unwrap()
                    .0,
            )
        })
    };
    for method in [
        Method::default(),
        Method::Explicit(Explicit::new(0.3, 4)),
        Method::Implicit(Implicit::DEFAULT),
    ] {
        let one = run(1, method);
        assert_eq!(run(2, method), one);
        assert_eq!(run(8, method), one);
        assert_eq!(run(2, method), one, "and again");
    }
}
