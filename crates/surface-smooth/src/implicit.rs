//! Implicit smoothing, `(M − τL) V' = M V` (Desbrun, Meyer, Schröder & Barr,
//! "Implicit fairing of irregular meshes using diffusion and curvature flow",
//! SIGGRAPH 1999), with faer's sparse Cholesky factorisation.
//!
//! `L` and `M` are assembled once at the starting positions and kept frozen,
//! so the matrix is the same for every iteration: it is analysed (fill-reducing
//! ordering, symbolic factorisation) and factored once, and each iteration is
//! one solve with three right-hand sides. Pinned vertices, and vertices
//! without area, are eliminated (their terms move to the right-hand side), so
//! that the system left is symmetric positive definite for any `τ > 0`.
//!
//! `M` is the barycentric mass ([`crate::Mass::Barycentric`], one third of
//! the area of the facets around a vertex: the row sums of the linear
//! finite-element mass matrix), the mass of this method since it was
//! written. The mixed Voronoi area, the more accurate one for curvature
//! ([`crate::CurvatureOptions`]), is not used: here `M` weighs each vertex's
//! pull towards its old position, both masses are positive on every
//! non-degenerate facet and sum to the area, and no measurement has shown
//! smoothing to gain from the other one, while changing it would change the
//! bits of every implicit result.

use std::ops::ControlFlow;

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::LltError;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{CreationError, FaerError, SparseColMat, Triplet};
use faer::{Mat, Side};
use glam::DVec3;
use surface_core::Mesh;

use crate::cotangent::Operators;
use crate::{Implicit, Progress, SmoothError};

/// The mean length of the unique edges at `positions`.
pub(crate) fn mean_edge_length(mesh: &Mesh, positions: &[DVec3]) -> f64 {
    let edges = mesh.connectivity().edges();
    if edges.is_empty() {
        return 0.0;
    }
    let total: f64 = edges
        .iter()
        .map(|&[a, b]| positions[a as usize].distance(positions[b as usize]))
        .sum();
    total / edges.len() as f64
}

/// A failure of faer's that is about resources, in our words.
fn resources(e: FaerError) -> SmoothError {
    SmoothError::Factorization(
        match e {
            FaerError::OutOfMemory => "out of memory",
            FaerError::IndexOverflow => "more entries than the solver's indices hold",
            _ => "the solver failed",
        }
        .to_owned(),
    )
}

/// A failed Cholesky factorisation: a pivot that is not positive names τ
/// (in the caller's units); the rest is about resources.
fn factor_error(e: LltError, tau: f64) -> SmoothError {
    match e {
        LltError::Numeric(_) => SmoothError::TauIllConditioned(tau),
        LltError::Generic(e) => resources(e),
    }
}

/// The system of one implicit run, factored.
pub(crate) struct System {
    /// Original vertex → its unknown, for free vertices.
    unknown: Vec<Option<usize>>,
    /// Free vertices in unknown order.
    free: Vec<usize>,
    /// `M_ii` of each free vertex.
    mass: Vec<f64>,
    /// The constant part of the right-hand side: `τ Σ_j∈pinned L_ij V_j`.
    pinned_terms: Vec<DVec3>,
    llt: Llt<usize, f64>,
    /// The lower triangle of `M_FF − τ L_FF`, kept for checks.
    #[cfg_attr(not(test), expect(dead_code, reason = "read by the tests only"))]
    matrix: SparseColMat<usize, f64>,
}

impl System {
    /// Assembles and factors the system at `positions`; `moving[v]` tells
    /// which vertices may move.
    pub(crate) fn new(
        mesh: &Mesh,
        positions: &[DVec3],
        moving: &[bool],
        tau: f64,
        degenerate_area: f64,
    ) -> Result<(Self, usize), SmoothError> {
        let ops = Operators::at(mesh, positions, degenerate_area);
        let h = mean_edge_length(mesh, positions);
        let tau_units = tau;
        let tau = tau * h * h;
        let n = positions.len();
        let mut unknown = vec![None; n];
        let mut free = Vec::new();
        for v in 0..n {
            if moving[v] && ops.mass[v] > 0.0 {
                unknown[v] = Some(free.len());
                free.push(v);
            }
        }
        let l = &ops.laplacian;
        let mut triplets = Vec::with_capacity(l.nnz());
        let mut pinned_terms = vec![DVec3::ZERO; free.len()];
        for j in 0..n {
            for (i, w) in l.column(j) {
                let Some(ui) = unknown[i] else { continue };
                match unknown[j] {
                    Some(uj) => {
                        if uj <= ui {
                            let diagonal = if ui == uj { ops.mass[i] } else { 0.0 };
                            triplets.push(Triplet::new(ui, uj, diagonal - tau * w));
                        }
                    }
                    None => pinned_terms[ui] += tau * w * positions[j],
                }
            }
        }
        let m = free.len();
        let matrix = SparseColMat::try_new_from_triplets(m, m, &triplets).map_err(|e| match e {
            CreationError::Generic(e) => resources(e),
            CreationError::OutOfBounds { .. } => unreachable!("the unknowns are in range"),
        })?;
        let symbolic = SymbolicLlt::try_new(matrix.symbolic(), Side::Lower).map_err(resources)?;
        let llt = Llt::try_new_with_symbolic(symbolic, matrix.as_ref(), Side::Lower)
            .map_err(|e| factor_error(e, tau_units))?;
        let mass = free.iter().map(|&v| ops.mass[v]).collect();
        Ok((
            Self {
                unknown,
                free,
                mass,
                pinned_terms,
                llt,
                matrix,
            },
            ops.degenerate_facets,
        ))
    }

    /// The right-hand side `M_F V_F + τ L_FP V_P` at `positions`.
    pub(crate) fn rhs(&self, positions: &[DVec3]) -> Mat<f64> {
        let mut b = Mat::<f64>::zeros(self.free.len(), 3);
        for (u, &v) in self.free.iter().enumerate() {
            let r = self.mass[u] * positions[v] + self.pinned_terms[u];
            for k in 0..3 {
                b[(u, k)] = r[k];
            }
        }
        b
    }

    /// One implicit step in place.
    pub(crate) fn step(&self, positions: &mut [DVec3]) {
        let mut b = self.rhs(positions);
        self.llt.solve_in_place(&mut b);
        for (u, &v) in self.free.iter().enumerate() {
            positions[v] = DVec3::new(b[(u, 0)], b[(u, 1)], b[(u, 2)]);
        }
    }

    /// Whether vertex `v` is an unknown of the system.
    pub(crate) fn is_free(&self, v: usize) -> bool {
        self.unknown[v].is_some()
    }
}

/// Runs `implicit.iterations` steps, telling `observe` after each solve but
/// the last; returns the facets left out as degenerate and the pinned count.
/// When `observe` stops the run, `positions` are put back as they were.
pub(crate) fn run(
    mesh: &Mesh,
    positions: &mut [DVec3],
    moving: &[bool],
    implicit: &Implicit,
    degenerate_area: f64,
    observe: &mut dyn FnMut(Progress) -> ControlFlow<()>,
) -> Result<(usize, usize), SmoothError> {
    let (system, degenerate) = System::new(mesh, positions, moving, implicit.tau, degenerate_area)?;
    let total = implicit.iterations as usize;
    // Kept to undo an interrupted run (one copy, small beside the factor).
    let original = (total > 1).then(|| positions.to_vec());
    for done in 1..=total {
        system.step(positions);
        if done < total && observe(crate::smooth::progress(done, total)).is_break() {
            if let Some(original) = &original {
                positions.copy_from_slice(original);
            }
            return Err(crate::smooth::interrupted(done, total));
        }
    }
    let pinned = (0..positions.len()).filter(|&v| !system.is_free(v)).count();
    Ok((degenerate, pinned))
}

#[cfg(test)]
#[allow(
    clippy::needless_range_loop,
    reason = "solver loops read best with explicit indices"
)]
mod tests {
    use super::*;

    /// `y = A x` for the lower triangle stored in `a` (A symmetric).
    fn symmetric_apply(a: &SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
        let a = a.as_ref();
        let mut y = vec![0.0; x.len()];
        for j in 0..x.len() {
            for (&i, &v) in a.symbolic().row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
                y[i] += v * x[j];
                if i != j {
                    y[j] += v * x[i];
                }
            }
        }
        y
    }

    /// Plain conjugate gradients, the independent reference for the factorisation.
    fn conjugate_gradient(a: &SparseColMat<usize, f64>, b: &[f64]) -> Vec<f64> {
        let dot = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(p, q)| p * q).sum::<f64>();
        let mut x = vec![0.0; b.len()];
        let mut r = b.to_vec();
        let mut p = r.clone();
        let mut rr = dot(&r, &r);
        let stop = 1e-30 * dot(b, b);
        for _ in 0..10 * b.len() {
            if rr <= stop {
                break;
            }
            let ap = symmetric_apply(a, &p);
            let alpha = rr / dot(&p, &ap);
            for i in 0..x.len() {
                x[i] += alpha * p[i];
                r[i] -= alpha * ap[i];
            }
            let next = dot(&r, &r);
            for i in 0..p.len() {
                p[i] = r[i] + (next / rr) * p[i];
            }
            rr = next;
        }
        x
    }

    #[test]
    fn a_pivot_that_is_not_positive_names_tau_in_our_words() {
        let e = factor_error(
            LltError::Numeric(faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index: 642 }),
            1e20,
        );
        assert_eq!(e, SmoothError::TauIllConditioned(1e20));
        assert_eq!(e.parameter(), Some(crate::Parameter::Tau));
        let text = e.to_string();
        assert!(text.starts_with("tau = 1e20 "), "{text}");
        assert!(!text.contains("Pivot"), "{text}");
        let oom = factor_error(LltError::Generic(FaerError::OutOfMemory), 1.0);
        assert_eq!(oom, SmoothError::Factorization("out of memory".into()));
    }

    #[test]
    fn cholesky_solve_agrees_with_conjugate_gradients() {
        // A bumpy closed surface: an octahedron refined by hand is enough here.
        let mut p = vec![DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z, -DVec3::Z];
        let mut f: Vec<[u32; 3]> = vec![
            [0, 2, 4],
            [2, 1, 4],
            [1, 3, 4],
            [3, 0, 4],
            [2, 0, 5],
            [1, 2, 5],
            [3, 1, 5],
            [0, 3, 5],
        ];
        for level in 0..3 {
            let mut mid = std::collections::HashMap::new();
            let mut next = Vec::new();
            for &[a, b, c] in &f {
                let mut m = |u: u32, v: u32| {
                    *mid.entry((u.min(v), u.max(v))).or_insert_with(|| {
                        let q = (p[u as usize] + p[v as usize]) * 0.5;
                        p.push(q * (1.0 + 0.05 * f64::from(level + 1) * (q.x * 7.0).sin()));
                        (p.len() - 1) as u32
                    })
                };
                let (ab, bc, ca) = (m(a, b), m(b, c), m(c, a));
                next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
            }
            f = next;
        }
        let mesh = Mesh::from_indexed(p, f).unwrap();
        let n = mesh.positions().len();
        let mut moving = vec![true; n];
        moving[0] = false; // one pinned vertex exercises the elimination
        let (system, _) = System::new(&mesh, mesh.positions(), &moving, 2.0, 1e-14).unwrap();
        let b = system.rhs(mesh.positions());
        let mut solved = mesh.positions().to_vec();
        system.step(&mut solved);
        for k in 0..3 {
            let column: Vec<f64> = (0..b.nrows()).map(|i| b[(i, k)]).collect();
            let reference = conjugate_gradient(&system.matrix, &column);
            for (u, &v) in system.free.iter().enumerate() {
                let (ours, cg) = (solved[v][k], reference[u]);
                assert!((ours - cg).abs() <= 1e-9 * cg.abs().max(1.0), "{ours} vs {cg}");
            }
        }
        assert_eq!(solved[0], mesh.positions()[0]);
    }
}
