//! Angle-weighted pseudo-normals (Bærentzen & Aanæs, *Signed distance
//! computation using the angle weighted pseudonormal*, IEEE TVCG 2005).
//!
//! For a closed, consistently oriented surface, the sign of `(p − q) · n`,
//! where `q` is the closest point and `n` the pseudo-normal of the feature
//! holding it, tells inside (negative) from outside: the face normal on a
//! face, the sum of the two incident face normals on an edge, and the sum of
//! the incident face normals weighted by their angles at a vertex.

use glam::DVec3;
use rayon::prelude::*;
use surface_core::Mesh;

use crate::Feature;
use crate::tree::CHUNK;

/// The pseudo-normals of every facet, edge and vertex of a mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct PseudoNormals {
    /// Per facet: its unit normal (zero for a zero-area facet).
    face: Vec<DVec3>,
    /// Per edge of the mesh: the sum of the unit normals of all facets on
    /// it.
    edge: Vec<DVec3>,
    /// Per facet and side `s` (corner `s` to `(s + 1) % 3`): its edge, an
    /// index into `edge`, or [`SELF_EDGE`] for the self-edge of a collapsed
    /// facet, whose pseudo-normal is the face normal. Stored per edge, the
    /// normals take a third of the memory that three per facet would.
    side_edge: Vec<[u32; 3]>,
    /// Per facet: its vertex indices (into `vertex`).
    corners: Vec<[u32; 3]>,
    /// Per vertex: `Σ αᵢ nᵢ` over the facets using it, `αᵢ` the facet's angle
    /// at the vertex (collapsed facets contribute nothing).
    vertex: Vec<DVec3>,
}

/// [`PseudoNormals::side_edge`] of a side that joins a vertex to itself.
const SELF_EDGE: u32 = u32::MAX;

/// The interior angle at `a` of triangle `a b c`, in `[0, π]` (0 when a side is empty).
fn angle_at(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let (u, v) = (b - a, c - a);
    let cross = u.cross(v).length();
    let dot = u.dot(v);
    if cross == 0.0 && dot == 0.0 {
        0.0
    } else {
        cross.atan2(dot)
    }
}

impl PseudoNormals {
    /// Computes every pseudo-normal of `mesh` (in parallel, deterministic).
    #[must_use]
    pub fn new(mesh: &Mesh) -> Self {
        let positions = mesh.positions();
        let facets = mesh.facets();
        let topology = mesh.connectivity();
        let face: Vec<DVec3> = facets
            .par_iter()
            .with_min_len(CHUNK)
            .map(|f| {
                let [a, b, c] = f.map(|v| positions[v as usize]);
                (b - a).cross(c - a).try_normalize().unwrap_or(DVec3::ZERO)
            })
            .collect();
        let halfedges = topology.edge_halfedges();
        let edge: Vec<DVec3> = (0..topology.edge_count())
            .into_par_iter()
            .with_min_len(CHUNK)
            .map(|e| halfedges.row(e).iter().map(|&h| face[h as usize / 3]).sum())
            .collect();
        let side_edge: Vec<[u32; 3]> = (0..facets.len())
            .into_par_iter()
            .with_min_len(CHUNK)
            .map(|f| std::array::from_fn(|s| topology.halfedge_edge(3 * f + s).unwrap_or(SELF_EDGE)))
            .collect();
        let incident = mesh.vertex_facets();
        let vertex: Vec<DVec3> = (0..positions.len())
            .into_par_iter()
            .with_min_len(CHUNK)
            .map(|v| {
                let mut sum = DVec3::ZERO;
                for &f in incident.row(v) {
                    let corners = facets[f as usize];
                    let Some(k) = corners.iter().position(|&c| c as usize == v) else {
                        continue;
                    };
                    if corners.iter().filter(|&&c| c as usize == v).count() > 1 {
                        continue;
                    }
                    let p = corners.map(|c| positions[c as usize]);
                    let alpha = angle_at(p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
                    sum += alpha * face[f as usize];
                }
                sum
            })
            .collect();
        let normals = Self {
            face,
            edge,
            side_edge,
            corners: facets.to_vec(),
            vertex,
        };
        debug_assert_eq!(normals.validate(), Ok(()));
        normals
    }

    /// The pseudo-normal of `feature` on facet `facet` (not unit length on
    /// edges and vertices; only its direction matters).
    ///
    /// # Panics
    /// Panics when `facet` is not a facet of the mesh or the feature's index
    /// is not in `0..3`.
    #[must_use]
    pub fn normal(&self, facet: usize, feature: Feature) -> DVec3 {
        match feature {
            Feature::Face => self.face[facet],
            Feature::Edge(s) => match self.side_edge[facet][s as usize] {
                SELF_EDGE => self.face[facet],
                e => self.edge[e as usize],
            },
            Feature::Vertex(k) => self.vertex[self.corners[facet][k as usize] as usize],
        }
    }

    /// The number of facets covered.
    #[must_use]
    pub fn facet_count(&self) -> usize {
        self.face.len()
    }

    /// Checks the invariants documented on the fields.
    ///
    /// # Errors
    /// A message naming the first broken invariant.
    pub fn validate(&self) -> Result<(), String> {
        let n = self.face.len();
        if self.side_edge.len() != n || self.corners.len() != n {
            return Err("per-facet arrays differ in length".into());
        }
        if let Some(f) = self
            .face
            .iter()
            .position(|v| !(v.length_squared() == 0.0 || (v.length() - 1.0).abs() < 1e-12))
        {
            return Err(format!("facet {f}: normal is neither unit nor zero"));
        }
        if let Some(f) = self
            .corners
            .iter()
            .position(|c| c.iter().any(|&v| v as usize >= self.vertex.len()))
        {
            return Err(format!("facet {f}: a vertex index is out of range"));
        }
        if let Some(v) = self.vertex.iter().position(|v| !v.is_finite()) {
            return Err(format!("vertex {v}: normal is not finite"));
        }
        if let Some(e) = self.edge.iter().position(|e| !e.is_finite()) {
            return Err(format!("edge {e}: its normal is not finite"));
        }
        if let Some(f) = self
            .side_edge
            .iter()
            .position(|s| s.iter().any(|&e| e != SELF_EDGE && e as usize >= self.edge.len()))
        {
            return Err(format!("facet {f}: an edge index is out of range"));
        }
        Ok(())
    }
}
