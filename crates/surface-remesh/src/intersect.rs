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
    let c = mesh.connectivity();
    // Each edge once, against every facet it pierces that shares no vertex
    // with the facets on either side of it.
    let mut pairs: Vec<[u32; 2]> = (0..c.edge_count())
        .into_par_iter()
        .with_min_len(1024)
        .flat_map_iter(|e| {
            let [a, b] = c.edges()[e];
            let mut hits: Vec<RayHit> = Vec::new();
            tree.all_hits(&Ray::segment(p[a as usize], p[b as usize]), &mut hits);
            let sides = c.edge_halfedges().row(e);
            let mut found = Vec::new();
            for hit in &hits {
                let g = facets[hit.facet];
                for &h in sides {
                    let f = h / 3;
                    let t = facets[f as usize];
                    if !g.contains(&t[0]) && !g.contains(&t[1]) && !g.contains(&t[2]) {
                        let y = hit.facet as u32;
                        found.push([f.min(y), f.max(y)]);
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
