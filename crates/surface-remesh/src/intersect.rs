//! Facets that cross each other: the check that a remeshing or decimation
//! introduced no self-intersection.
//!
//! Two triangles that share no vertex cross when an edge of one passes
//! through the other (every transversal crossing has such an edge), so each
//! edge is traced as a segment through the mesh's AABB tree with
//! surface-bvh's watertight ray test. Coplanar overlaps are not reported.

use rayon::prelude::*;
use surface_bvh::{Bvh, Ray, RayHit};
use surface_core::Mesh;

use crate::RemeshError;

/// The pairs of facets (lower index first, sorted) that share no vertex
/// and yet cross, an edge of one passing through the other.
///
/// # Errors
/// [`RemeshError::Tree`] when the tree cannot be built.
pub fn crossing_facets(mesh: &Mesh) -> Result<Vec<[u32; 2]>, RemeshError> {
    if mesh.facets().is_empty() {
        return Ok(Vec::new());
    }
    let tree = Bvh::new(mesh).map_err(|e| RemeshError::Tree(e.to_string()))?;
    Ok(crossing_facets_with(mesh, &tree))
}

/// [`crossing_facets`] with the mesh's tree already built.
#[must_use]
pub fn crossing_facets_with(mesh: &Mesh, tree: &Bvh) -> Vec<[u32; 2]> {
    let facets = mesh.facets();
    let p = mesh.positions();
    let mut pairs: Vec<[u32; 2]> = (0..facets.len())
        .into_par_iter()
        .flat_map_iter(|f| {
            let t = facets[f];
            let mut hits: Vec<RayHit> = Vec::new();
            let mut found = Vec::new();
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                hits.clear();
                tree.all_hits(&Ray::segment(p[a as usize], p[b as usize]), &mut hits);
                for hit in &hits {
                    let g = facets[hit.facet];
                    if !g.contains(&t[0]) && !g.contains(&t[1]) && !g.contains(&t[2]) {
                        let (x, y) = (f as u32, hit.facet as u32);
                        found.push([x.min(y), x.max(y)]);
                    }
                }
            }
            found
        })
        .collect();
    pairs.sort_unstable();
    pairs.dedup();
    pairs
}
