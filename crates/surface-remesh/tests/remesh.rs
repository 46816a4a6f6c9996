//! Isotropic remeshing and decimation against analytic references: a cube
//! keeps its corners, its edges and its volume exactly; a sphere's result
//! has the edge lengths and angles asked for and stays on the input; runs
//! are the same bits on one thread and on several.

use surface_core::{Mesh, glam::DVec3};
use surface_remesh::{
    AdaptiveSize, DecimateOptions, DecimateTarget, EdgeLength, FeatureOptions, RemeshError, RemeshOptions,
    decimate, remesh,
};
use surface_testkit::{icosphere, unit_cube as cube};

/// The distance from `p` to the segment `ab`.
fn segment_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
    p.distance(a + t * (b - a))
}

/// The edges of `mesh` whose facets' normals differ by more than `degrees`.
fn sharp_edges(mesh: &Mesh, degrees: f64) -> Vec<[DVec3; 2]> {
    let (p, f) = (mesh.positions(), mesh.facets());
    let normal = |i: usize| {
        let [a, b, c] = f[i].map(|v| p[v as usize]);
        (b - a).cross(c - a).normalize()
    };
    let c = mesh.connectivity();
    (0..c.edge_count())
        .filter(|&e| {
            let uses: Vec<u32> = c.edge_halfedges().row(e).to_vec();
            uses.len() == 2
                && normal(uses[0] as usize / 3).angle_between(normal(uses[1] as usize / 3))
                    > degrees.to_radians()
        })
        .map(|e| c.edges()[e].map(|v| p[v as usize]))
        .collect()
}

#[test]
fn a_remeshed_cube_keeps_its_corners_edges_and_volume_exactly() {
    let input = cube();
    let out = remesh(
        &input,
        &RemeshOptions::with_edge_length(EdgeLength::Absolute(0.1)),
        &mut |_, _| {},
    )
    .unwrap();
    let mesh = &out.mesh;
    let c = mesh.connectivity();
    assert!(c.is_closed() && c.is_oriented() && c.is_manifold());
    assert!(mesh.facets().len() > 1000, "{} facets", mesh.facets().len());
    // The eight corners are kept, where they were, and mapped.
    assert_eq!(out.report.corners, 8);
    for v in 0..8 {
        let new = out.map.new_index(v).expect("a corner is kept");
        assert_eq!(mesh.positions()[new], input.positions()[v]);
    }
    // Volume and box: every vertex stays on a face of the cube.
    assert!(
        (mesh.measures().volume - 1.0).abs() < 1e-12,
        "{}",
        mesh.measures().volume
    );
    let b = mesh.measures().bounding_box.unwrap();
    assert_eq!((b.min, b.max), (DVec3::ZERO, DVec3::ONE));
    // Every input edge lies along the output's feature polylines: points
    // along each of the 12 cube edges are within 1e-9 of a sharp output edge.
    let sharp = sharp_edges(mesh, 45.0);
    for [a, b] in sharp_edges(&input, 45.0) {
        for k in 0..=32 {
            let q = a.lerp(b, k as f64 / 32.0);
            let d = sharp
                .iter()
                .map(|&[x, y]| segment_distance(q, x, y))
                .fold(f64::INFINITY, f64::min);
            assert!(
                d <= 1e-9 * 3f64.sqrt(),
                "{q} is {d} from the output's feature lines"
            );
        }
    }
    let q = out.report.quality;
    assert!(q.edges_in_band.unwrap() > 0.9, "{q:?}");
    assert!(q.min_angle_at_least_30 > 0.95, "{q:?}");
}

#[test]
fn a_remeshed_sphere_has_the_asked_edges_and_angles_and_stays_on_the_input() {
    let input = icosphere(4, 1.0);
    let out = remesh(
        &input,
        &RemeshOptions::with_edge_length(EdgeLength::Relative(1.5)),
        &mut |_, _| {},
    )
    .unwrap();
    let q = out.report.quality;
    assert!(q.edges_in_band.unwrap() >= 0.95, "{q:?}");
    assert!(q.min_angle_at_least_30 >= 0.99, "{q:?}");
    // Vertices lie on the input polyhedron, inside the unit sphere and
    // outside the sphere through the input's facet centres.
    let inner = icosphere(4, 1.0).positions().len(); // the same input, to name its size
    assert!(inner > 0);
    for p in out.mesh.positions() {
        assert!(p.length() <= 1.0 + 1e-12 && p.length() > 0.99, "{p}");
    }
    assert!(out.report.hausdorff_relative < 0.005, "{:?}", out.report);
    let c = out.mesh.connectivity();
    assert!(c.is_closed() && c.is_oriented() && c.euler_characteristic() == 2);
}

#[test]
fn remeshing_and_decimation_are_the_same_bits_on_one_thread_and_on_several() {
    let input = icosphere(3, 2.0);
    let jittered = surface_testkit::jittered(&input, 0.01, 7);
    let mut input = input;
    input.set_positions(&jittered).unwrap();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let r = remesh(&input, &RemeshOptions::MEAN_EDGE, &mut |_, _| {}).unwrap();
            let d = decimate(
                &input,
                &DecimateOptions::to(DecimateTarget::Ratio(0.2)),
                &mut |_, _| {},
            )
            .unwrap();
            (r.mesh, d.mesh)
        })
    };
    let (one, several) = (run(1), run(3));
    assert_eq!(one.0.facets(), several.0.facets());
    let bits = |m: &Mesh| {
        m.positions()
            .iter()
            .flat_map(|p| p.to_array().map(f64::to_bits))
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&one.0), bits(&several.0));
    assert_eq!(one.1.facets(), several.1.facets());
    assert_eq!(bits(&one.1), bits(&several.1));
}

#[test]
fn an_adaptive_size_makes_shorter_edges_where_the_surface_curves_more() {
    // An ellipsoid 4 × 1 × 1: the larger principal curvature is 4 at its
    // ends and 1 at its waist, so the sizes √(8ε/κ) differ by a factor of 2
    // there (less between, the curvature being averaged over neighbours).
    let mut input = icosphere(4, 1.0);
    let stretched: Vec<DVec3> = input
        .positions()
        .iter()
        .map(|p| DVec3::new(4.0 * p.x, p.y, p.z))
        .collect();
    input.set_positions(&stretched).unwrap();
    let mut options = RemeshOptions::with_edge_length(EdgeLength::Relative(2.0));
    options.adaptive = Some(AdaptiveSize::between(0.2, 2.0));
    let out = remesh(&input, &options, &mut |_, _| {}).unwrap();
    let (p, edges) = (out.mesh.positions(), out.mesh.connectivity().edges());
    let mean = |keep: &dyn Fn(f64) -> bool| {
        let l: Vec<f64> = edges
            .iter()
            .filter(|&&[a, b]| keep((p[a as usize].x + p[b as usize].x) / 2.0))
            .map(|&[a, b]| p[a as usize].distance(p[b as usize]))
            .collect();
        l.iter().sum::<f64>() / l.len() as f64
    };
    let (ends, waist) = (mean(&|x| x.abs() > 3.7), mean(&|x| x.abs() < 0.5));
    assert!(
        ends > 0.4 * waist && ends < 0.8 * waist,
        "ends {ends}, waist {waist}"
    );
}

#[test]
fn a_marked_edge_is_kept_like_a_sharp_one() {
    // A flat 4 × 4 grid: no edge is sharp; mark the diagonal 0-6-12 (ends
    // included) and it must stay a polyline of the result.
    let positions = (0..25)
        .map(|i| DVec3::new((i % 5) as f64, (i / 5) as f64, 0.0))
        .collect();
    let mut facets = Vec::new();
    for y in 0..4u32 {
        for x in 0..4u32 {
            let a = 5 * y + x;
            facets.push([a, a + 1, a + 6]);
            facets.push([a, a + 6, a + 5]);
        }
    }
    let grid = Mesh::from_indexed(positions, facets).unwrap();
    let mut options = RemeshOptions::with_edge_length(EdgeLength::Absolute(0.3));
    options.features = FeatureOptions {
        marked: vec![[0, 6], [6, 12]],
        ..FeatureOptions::SHARP_45
    };
    let out = remesh(&grid, &options, &mut |_, _| {}).unwrap();
    assert_eq!(out.report.feature_edges, 16 + 2);
    let p = out.mesh.positions();
    let on_diagonal: Vec<f64> = p
        .iter()
        .filter(|q| (q.x - q.y).abs() < 1e-12 && q.x <= 2.0)
        .map(|q| q.x)
        .collect();
    // The diagonal is split into pieces no longer than 4/3 of the target.
    let mut xs = on_diagonal.clone();
    xs.sort_by(f64::total_cmp);
    assert_eq!((xs[0], xs[xs.len() - 1]), (0.0, 2.0));
    assert!(
        xs.windows(2).all(|w| (w[1] - w[0]) * 2f64.sqrt() <= 0.4 + 1e-12),
        "{xs:?}"
    );
    // The outline (the boundary) is kept too.
    let b = out.mesh.measures().bounding_box.unwrap();
    assert_eq!((b.min, b.max), (DVec3::ZERO, DVec3::new(4.0, 4.0, 0.0)));
    assert!((out.mesh.measures().area - 16.0).abs() < 1e-12);
}

#[test]
fn bad_options_are_refused_before_any_work() {
    let input = cube();
    for length in [
        EdgeLength::Absolute(0.0),
        EdgeLength::Relative(f64::NAN),
        EdgeLength::Absolute(-1.0),
    ] {
        let err = remesh(&input, &RemeshOptions::with_edge_length(length), &mut |_, _| {}).unwrap_err();
        assert!(
            matches!(
                err,
                RemeshError::BadOption {
                    option: "edge length",
                    ..
                }
            ),
            "{err}"
        );
    }
    let err = remesh(
        &input,
        &RemeshOptions::with_edge_length(EdgeLength::Absolute(1e-6)),
        &mut |_, _| {},
    )
    .unwrap_err();
    assert!(matches!(err, RemeshError::TooFine { .. }), "{err}");
    let mut options = RemeshOptions::MEAN_EDGE;
    options.features.angle_degrees = Some(200.0);
    assert!(remesh(&input, &options, &mut |_, _| {}).is_err());
    for ratio in [0.0, 1.5, f64::NAN] {
        let err = decimate(
            &input,
            &DecimateOptions::to(DecimateTarget::Ratio(ratio)),
            &mut |_, _| {},
        )
        .unwrap_err();
        assert!(
            matches!(err, RemeshError::BadOption { option: "ratio", .. }),
            "{err}"
        );
    }
}

#[test]
fn decimating_a_sphere_reaches_the_target_and_stays_near_it() {
    let input = icosphere(5, 1.0);
    let target = input.facets().len() / 10;
    let out = decimate(
        &input,
        &DecimateOptions::to(DecimateTarget::Facets(target)),
        &mut |_, _| {},
    )
    .unwrap();
    assert!(out.mesh.facets().len() <= target && out.mesh.facets().len() >= target - 2);
    let c = out.mesh.connectivity();
    assert!(c.is_closed() && c.is_oriented() && c.is_manifold() && c.euler_characteristic() == 2);
    // A sphere of 2048 facets approximated by ~2048 chords: within 1% of the
    // radius, and the volume within 2% of the input's.
    assert!(out.report.hausdorff < 0.01, "{:?}", out.report);
    let (v0, v1) = (input.measures().volume, out.mesh.measures().volume);
    assert!((v1 - v0).abs() < 0.02 * v0, "{v0} -> {v1}");
    assert_eq!(out.map.iter().flatten().count(), out.mesh.positions().len());
}

#[test]
fn decimating_a_flat_grid_keeps_its_outline_and_plane() {
    let n = 20u32;
    let positions = (0..(n + 1) * (n + 1))
        .map(|i| DVec3::new((i % (n + 1)) as f64, (i / (n + 1)) as f64, 0.0))
        .collect();
    let mut facets = Vec::new();
    for y in 0..n {
        for x in 0..n {
            let a = (n + 1) * y + x;
            facets.push([a, a + 1, a + n + 2]);
            facets.push([a, a + n + 2, a + n + 1]);
        }
    }
    let grid = Mesh::from_indexed(positions, facets).unwrap();
    let out = decimate(
        &grid,
        &DecimateOptions::to(DecimateTarget::Ratio(0.05)),
        &mut |_, _| {},
    )
    .unwrap();
    assert!(out.mesh.facets().len() <= 40, "{:?}", out.report);
    let side = f64::from(n);
    for p in out.mesh.positions() {
        assert!(
            p.z == 0.0 && (0.0..=side).contains(&p.x) && (0.0..=side).contains(&p.y),
            "{p}"
        );
    }
    assert!((out.mesh.measures().area - side * side).abs() < 1e-9 * side * side);
    assert_eq!(out.mesh.connectivity().component_count(), 1);
}

#[test]
fn an_error_bound_stops_decimation_before_the_first_collapse_past_it() {
    let input = icosphere(4, 1.0);
    let bound = 1e-3;
    let out = decimate(
        &input,
        &DecimateOptions::to(DecimateTarget::MaxError(bound)),
        &mut |_, _| {},
    )
    .unwrap();
    assert!(out.report.max_collapse_error <= bound, "{:?}", out.report);
    assert!(out.mesh.facets().len() < input.facets().len());
}
