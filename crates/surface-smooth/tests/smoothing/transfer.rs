//! One (λ, μ) pair scales an eigenvector of `K = I − W` with eigenvalue `k` by
//! `(1 − λk)(1 − μk)` (Taubin 1995), checked with eigenvectors from a dense
//! Jacobi eigensolver on meshes whose `W` is symmetric (every vertex has the
//! same number of neighbours).

use glam::DVec3;
use surface_core::Mesh;
use surface_smooth::{Method, SmoothOptions, Smoother, Taubin};

use crate::icosphere;

/// Eigenvalues and eigenvectors (columns) of a symmetric matrix, by cyclic Jacobi rotations.
fn jacobi(mut a: Vec<Vec<f64>>) -> (Vec<f64>, Vec<Vec<f64>>) {
    let n = a.len();
    let mut v: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| f64::from(u8::from(i == j))).collect())
        .collect();
    for _ in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum();
        if off < 1e-30 {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if a[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let (c, s) = (1.0 / (t * t + 1.0).sqrt(), t / (t * t + 1.0).sqrt());
                for k in 0..n {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for row in v.iter_mut() {
                    let (vkp, vkq) = (row[p], row[q]);
                    row[p] = c * vkp - s * vkq;
                    row[q] = s * vkp + c * vkq;
                }
            }
        }
    }
    let values = (0..n).map(|i| a[i][i]).collect();
    let vectors = (0..n).map(|j| (0..n).map(|i| v[i][j]).collect()).collect();
    (values, vectors)
}

/// `K = I − W` of the uniform Laplacian, dense.
fn k_matrix(mesh: &Mesh) -> Vec<Vec<f64>> {
    let g = mesh.vertex_neighbours();
    let n = mesh.positions().len();
    let mut k = vec![vec![0.0; n]; n];
    for i in 0..n {
        k[i][i] = 1.0;
        for &j in g.row(i) {
            k[i][j as usize] -= 1.0 / g.row_len(i) as f64;
        }
    }
    k
}

/// A torus grid of `m × n` quads split into triangles: every vertex has 6 neighbours.
fn torus(m: usize, n: usize) -> Mesh {
    let mut p = Vec::new();
    for i in 0..m {
        for j in 0..n {
            let (u, v) = (
                std::f64::consts::TAU * i as f64 / m as f64,
                std::f64::consts::TAU * j as f64 / n as f64,
            );
            p.push(DVec3::new(
                (2.0 + v.cos()) * u.cos(),
                (2.0 + v.cos()) * u.sin(),
                v.sin(),
            ));
        }
    }
    let at = |i: usize, j: usize| ((i % m) * n + j % n) as u32;
    let mut f = Vec::new();
    for i in 0..m {
        for j in 0..n {
            f.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            f.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    Mesh::from_indexed(p, f).unwrap()
}

fn check_transfer(mesh: &Mesh, lambda: f64, mu: f64) {
    let k = k_matrix(mesh);
    for row in 0..k.len() {
        for col in 0..k.len() {
            assert!(
                (k[row][col] - k[col][row]).abs() < 1e-15,
                "W must be symmetric here"
            );
        }
    }
    let (values, vectors) = jacobi(k.clone());
    for (kv, x) in values.iter().zip(&vectors) {
        let n = x.len();
        let res: f64 = (0..n)
            .map(|i| ((0..n).map(|j| k[i][j] * x[j]).sum::<f64>() - kv * x[i]).abs())
            .fold(0.0, f64::max);
        assert!(res < 1e-12, "eigen residual {res} for {kv}");
    }
    let method = Method::Taubin(Taubin::new(lambda, mu, 1));
    let smoother = Smoother::new(mesh, &SmoothOptions::NONE).unwrap();
    // The operator is linear and acts per coordinate: smoothing the mesh with
    // a small multiple of the eigenvector added to x changes the result's x
    // by the same multiple of the filtered eigenvector. (The mesh's own
    // coordinates keep every triangle away from degeneracy.)
    let mut base = mesh.positions().to_vec();
    assert_eq!(
        smoother.smooth(&method, &mut base).unwrap().status,
        surface_smooth::Status::Ok
    );
    let eps = 0.1;
    for (kv, x) in values.iter().zip(&vectors) {
        let mut p: Vec<DVec3> = mesh
            .positions()
            .iter()
            .zip(x)
            .map(|(q, &xi)| *q + DVec3::X * (eps * xi))
            .collect();
        let report = smoother.smooth(&method, &mut p).unwrap();
        assert_eq!(report.status, surface_smooth::Status::Ok, "k = {kv}");
        let gain = (1.0 - lambda * kv) * (1.0 - mu * kv);
        for ((q, b), &xi) in p.iter().zip(&base).zip(x) {
            let filtered = (q.x - b.x) / eps;
            assert!(
                (filtered - gain * xi).abs() < 1e-10,
                "k = {kv}: {filtered} vs {}",
                gain * xi
            );
        }
    }
}

#[test]
fn one_pair_scales_eigenvectors_by_taubins_transfer_function() {
    check_transfer(&icosphere(0, 1.0), 0.5, -0.53);
    check_transfer(&icosphere(0, 1.0), 0.7, -0.75);
    check_transfer(&torus(6, 8), 0.5, -0.53);
}
