//! The cotangent Laplacian `L` and the lumped mass `M` (Pinkall & Polthier
//! 1993; Meyer, Desbrun, Schröder & Barr 2003).
//!
//! `L_ij = ½ (cot α_ij + cot β_ij)` for every edge `ij`, with `α`, `β` the
//! angles opposite the edge, and `L_ii = −Σ_j L_ij`: symmetric, rows summing to
//! zero, negative semidefinite (it is minus the stiffness matrix of linear
//! finite elements). `M_ii` is the area of vertex `i` by the chosen [`Mass`]
//! rule: one third of the area of the facets around it (barycentric lumping,
//! what [`Operators::new`] and [`Operators::at`] assemble, and what the
//! implicit smoother uses) or its mixed Voronoi area (Meyer et al.'s, the
//! default of curvature); with either, `Σ M_ii` is the surface area.
//! Degenerate facets (by [`DegenerateRule`]: area at most `degenerate_area`
//! times the squared diagonal) contribute to neither: their
//! cotangents are unbounded.

use faer::sparse::{SparseColMat, Triplet};
use glam::DVec3;
use surface_core::{DegenerateRule, Mesh};

use crate::SparseMatrix;
use crate::mass::{Mass, corner_areas};

/// The cotangent Laplacian and the lumped mass of a mesh.
#[derive(Clone, Debug)]
pub struct Operators {
    /// `L`, symmetric, `n × n`, both triangles stored (with the cargo
    /// feature `faer`, it converts to faer's `SparseColMat`).
    pub laplacian: SparseMatrix,
    /// The diagonal of `M` (vertex areas by the [`Mass`] rule asked for;
    /// barycentric from [`Operators::new`] and [`Operators::at`]), `n`
    /// entries, each `≥ 0`.
    pub mass: Vec<f64>,
    /// Facets left out as degenerate.
    pub degenerate_facets: usize,
}

/// For each facet, the three half cotangents opposite its sides
/// (`[side 0 = (a,b), side 1 = (b,c), side 2 = (c,a)]`) and its area, or
/// `None` when the facet is degenerate.
pub(crate) fn facet_cotangents(p: [DVec3; 3], rule: DegenerateRule) -> Option<([f64; 3], f64)> {
    let [a, b, c] = p;
    let twice = (b - a).cross(c - a).length();
    if rule.is_degenerate(twice) {
        return None;
    }
    // cot of the angle at a corner = dot / |cross| of its two edges.
    let cot = |o: DVec3, u: DVec3, v: DVec3| (u - o).dot(v - o) / twice;
    Some((
        [0.5 * cot(c, a, b), 0.5 * cot(a, b, c), 0.5 * cot(b, c, a)],
        0.5 * twice,
    ))
}

impl Operators {
    /// Assembles `L` and the barycentric `M` at `positions` (one per vertex
    /// of `mesh`); facets with area below `degenerate_area · diagonal²`
    /// are left out.
    #[must_use]
    pub fn at(mesh: &Mesh, positions: &[DVec3], degenerate_area: f64) -> Self {
        Self::with_mass(mesh, positions, degenerate_area, Mass::Barycentric)
    }

    /// Assembles `L` and `M` with vertex areas by the `mass` rule at
    /// `positions` (one per vertex of `mesh`); facets with area below
    /// `degenerate_area · diagonal²` are left out. `L` does not depend on
    /// `mass`.
    #[must_use]
    pub fn with_mass(mesh: &Mesh, positions: &[DVec3], degenerate_area: f64, mass_rule: Mass) -> Self {
        let n = positions.len();
        let rule = DegenerateRule::of_points(degenerate_area, mesh.positions());
        let mut triplets = Vec::with_capacity(mesh.facets().len() * 12);
        let mut mass = vec![0.0; n];
        let mut degenerate_facets = 0;
        for f in mesh.facets() {
            let p = f.map(|v| positions[v as usize]);
            let Some((w, area)) = facet_cotangents(p, rule) else {
                degenerate_facets += 1;
                continue;
            };
            for (side, &wk) in w.iter().enumerate() {
                let (i, j) = (f[side] as usize, f[(side + 1) % 3] as usize);
                if i == j {
                    continue;
                }
                triplets.push(Triplet::new(i, j, wk));
                triplets.push(Triplet::new(j, i, wk));
                triplets.push(Triplet::new(i, i, -wk));
                triplets.push(Triplet::new(j, j, -wk));
            }
            for (&v, share) in f.iter().zip(corner_areas(mass_rule, p, w, area)) {
                mass[v as usize] += share;
            }
        }
        let laplacian = SparseColMat::try_new_from_triplets(n, n, &triplets).expect("indices are in range");
        Self {
            laplacian: SparseMatrix::from_faer(laplacian),
            mass,
            degenerate_facets,
        }
    }

    /// Assembles `L` and the barycentric `M` at the mesh's own positions.
    #[must_use]
    pub fn new(mesh: &Mesh, degenerate_area: f64) -> Self {
        Self::at(mesh, mesh.positions(), degenerate_area)
    }

    /// `L · x` for one coordinate column ([`SparseMatrix::mul_vec`]).
    ///
    /// # Panics
    /// If `x` does not have one entry per vertex.
    #[must_use]
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        self.laplacian.mul_vec(x)
    }
}
