//! The cotangent operators, curvature, the implicit solve and the Laplacian's
//! neighbour rule, against brute force, analytic values and Gauss–Bonnet.

use glam::DVec3;
use surface_core::Mesh;
use surface_smooth::{
    CurvatureOptions, Explicit, Implicit, Method, Operators, SmoothOptions, gaussian_curvature,
    mean_curvature, smooth,
};

use crate::{corpus_mesh, icosphere, moved, noisy};

fn dense(ops: &Operators) -> Vec<Vec<f64>> {
    let n = ops.mass.len();
    let mut m = vec![vec![0.0; n]; n];
    for (i, j, v) in ops.laplacian.iter() {
        m[i][j] += v;
    }
    m
}

#[test]
fn laplacian_entries_are_the_half_cotangents_of_the_opposite_angles() {
    let mesh = noisy(&icosphere(1, 1.0), 0.02, 6);
    let ops = Operators::new(&mesh, 1e-14);
    let l = &ops.laplacian;
    assert_eq!(l.validate(), Ok(()));
    let n = mesh.positions().len();
    assert_eq!((l.rows(), l.cols()), (n, n));
    // The reference: each angle from atan2, each cotangent from it.
    let p = mesh.positions();
    let mut expected = std::collections::BTreeMap::new();
    for f in mesh.facets() {
        for k in 0..3 {
            let (a, b, o) = (f[k] as usize, f[(k + 1) % 3] as usize, f[(k + 2) % 3] as usize);
            let (u, v) = (p[a] - p[o], p[b] - p[o]);
            let cot = 1.0 / u.cross(v).length().atan2(u.dot(v)).tan();
            *expected.entry((a.min(b), a.max(b))).or_insert(0.0) += 0.5 * cot;
        }
    }
    let mut diagonal = vec![0.0; n];
    for (&(a, b), &w) in &expected {
        for (i, j) in [(a, b), (b, a)] {
            let got = l.get(i, j).expect("an edge is stored");
            assert!(
                (got - w).abs() <= 1e-12 * w.abs().max(1.0),
                "({i}, {j}): {got} vs {w}"
            );
        }
        diagonal[a] -= w;
        diagonal[b] -= w;
    }
    for (i, &d) in diagonal.iter().enumerate() {
        let got = l.get(i, i).expect("the diagonal is stored");
        assert!(
            (got - d).abs() <= 1e-12 * d.abs().max(1.0),
            "({i}, {i}): {got} vs {d}"
        );
    }
    assert_eq!(
        l.nnz(),
        2 * expected.len() + n,
        "the edges, both ways, and the diagonal"
    );
    // `apply` is the product with the dense matrix of those entries.
    let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
    let y = ops.apply(&x);
    for i in 0..n {
        let mut reference = diagonal[i] * x[i];
        for (&(a, b), &w) in &expected {
            if a == i {
                reference += w * x[b];
            } else if b == i {
                reference += w * x[a];
            }
        }
        assert!(
            (y[i] - reference).abs() <= 1e-12,
            "row {i}: {} vs {reference}",
            y[i]
        );
    }
}

#[test]
fn laplacian_is_symmetric_with_zero_row_sums_and_mass_sums_to_area() {
    let mesh = noisy(&icosphere(2, 1.0), 0.02, 4);
    let ops = Operators::new(&mesh, 1e-14);
    let l = dense(&ops);
    let scale = l.iter().flatten().fold(0.0f64, |a, &x| a.max(x.abs()));
    for i in 0..l.len() {
        let row: f64 = l[i].iter().sum();
        assert!(row.abs() <= 1e-12 * scale, "row {i} sums to {row}");
        for j in 0..l.len() {
            assert!((l[i][j] - l[j][i]).abs() <= 1e-12 * scale);
        }
    }
    let area = mesh.measures().area;
    assert!((ops.mass.iter().sum::<f64>() - area).abs() <= 1e-12 * area);
}

#[test]
fn sphere_mean_curvature_is_one_over_the_radius() {
    for r in [1.0, 3.5] {
        let mesh = icosphere(4, r);
        let mut h: Vec<f64> = mean_curvature(&mesh, &CurvatureOptions::DEFAULT)
            .into_iter()
            .map(Option::unwrap)
            .collect();
        h.sort_by(f64::total_cmp);
        let median = h[h.len() / 2];
        assert!((median * r - 1.0).abs() < 0.02, "median H = {median} for r = {r}");
    }
}

#[test]
fn gauss_bonnet_holds_on_closed_corpus_meshes() {
    let names = [
        "bunny-npm.stl",
        "trimesh-torus.stl",
        "igl-fertility.stl",
        "igl-3holes.stl",
        "trimesh-unit_cube.stl",
        "c3d-spot.stl",
    ];
    for name in names {
        let Some(mesh) = corpus_mesh(name) else { return };
        let c = mesh.connectivity();
        assert!(c.is_closed(), "{name}");
        let area = Operators::new(&mesh, 0.0).mass;
        let k = gaussian_curvature(&mesh, &CurvatureOptions::BARYCENTRIC.with_degenerate_area(0.0));
        let total: f64 = k.iter().zip(&area).map(|(k, a)| k.unwrap_or(0.0) * a).sum();
        let expected = std::f64::consts::TAU * c.euler_characteristic() as f64;
        assert!(
            (total - expected).abs() <= 1e-9 * std::f64::consts::TAU,
            "{name}: {total} vs {expected}"
        );
    }
}

/// `x · L x` summed over the coordinates: twice minus the Dirichlet energy.
fn dirichlet(ops: &Operators, p: &[DVec3]) -> f64 {
    (0..3)
        .map(|k| {
            let x: Vec<f64> = p.iter().map(|q| q[k]).collect();
            let lx = ops.apply(&x);
            -0.5 * x.iter().zip(&lx).map(|(a, b)| a * b).sum::<f64>()
        })
        .sum()
}

#[test]
fn implicit_steps_lower_the_energy_and_stay_stable_at_huge_tau() {
    let mesh = noisy(&icosphere(3, 1.0), 0.01, 8);
    let ops = Operators::new(&mesh, 1e-14);
    let e0 = dirichlet(&ops, mesh.positions());
    let (p, report) = smooth(
        &mesh,
        &Method::Implicit(Implicit::new(1.0, 2)),
        &SmoothOptions::NONE,
    )
    .unwrap();
    assert_eq!(report.solves, 2);
    assert!(dirichlet(&ops, &p) < e0, "the frozen-operator energy decreases");
    let (q, _) = smooth(
        &mesh,
        &Method::Implicit(Implicit::new(1e6, 3)),
        &SmoothOptions::NONE,
    )
    .unwrap();
    let b = surface_core::Aabb::of_points(mesh.positions()).unwrap();
    for x in &q {
        assert!(x.is_finite());
        assert!(
            (*x - b.center()).length() <= b.diagonal(),
            "{x} stays near the mesh"
        );
    }
}

#[test]
fn the_laplacian_uses_distinct_neighbours() {
    // Closed manifold: equals the per-triangle accumulation (each edge twice).
    let closed = noisy(&icosphere(2, 1.0), 0.02, 2);
    let lambda = 0.37;
    let (p, _) = smooth(
        &closed,
        &Method::Explicit(Explicit::new(lambda, 1)),
        &SmoothOptions::NONE,
    )
    .unwrap();
    let per_triangle = |mesh: &Mesh| {
        let n = mesh.positions().len();
        let (mut sum, mut count) = (vec![DVec3::ZERO; n], vec![0usize; n]);
        for f in mesh.facets() {
            for s in 0..3 {
                let (a, b) = (f[s] as usize, f[(s + 1) % 3] as usize);
                let (pa, pb) = (mesh.positions()[a], mesh.positions()[b]);
                sum[a] += pb - pa;
                sum[b] += pa - pb;
                count[a] += 1;
                count[b] += 1;
            }
        }
        (0..n)
            .map(|i| mesh.positions()[i] + lambda * sum[i] / count[i] as f64)
            .collect::<Vec<_>>()
    };
    for (a, b) in p.iter().zip(per_triangle(&closed)) {
        assert!((*a - b).length() < 1e-12, "{a} vs {b}");
    }
    // An open fan: the per-triangle sum counts inner spokes twice and rim edges
    // once; the textbook operator weighs every neighbour the same.
    let fan = Mesh::from_indexed(
        vec![
            DVec3::ZERO,
            DVec3::X,
            DVec3::new(0.0, 1.0, 0.3),
            DVec3::new(-1.0, 0.2, 0.0),
        ],
        vec![[0, 1, 2], [0, 2, 3]],
    )
    .unwrap();
    let (p, _) = smooth(
        &fan,
        &Method::Explicit(Explicit::new(1.0, 1)),
        &SmoothOptions::NONE,
    )
    .unwrap();
    let q = fan.positions();
    assert!(
        (p[0] - (q[1] + q[2] + q[3]) / 3.0).length() < 1e-15,
        "vertex 0 goes to the mean of its 3 neighbours"
    );
    assert!(
        (p[0] - per_triangle(&fan)[0]).length() > 1e-3,
        "which the per-triangle rule does not give"
    );
    // Every vertex, the rim's included, goes to the mean of its distinct
    // neighbours (λ = 1): the rim vertices 1 and 3 have two, vertex 2 three.
    let after = moved(&fan, p);
    let neighbours: [&[usize]; 4] = [&[1, 2, 3], &[0, 2], &[0, 1, 3], &[0, 2]];
    for (v, row) in neighbours.iter().enumerate() {
        let mean = row.iter().map(|&j| q[j]).sum::<DVec3>() / row.len() as f64;
        assert!(
            (after.positions()[v] - mean).length() < 1e-15,
            "vertex {v}: {} vs {mean}",
            after.positions()[v]
        );
    }
}
