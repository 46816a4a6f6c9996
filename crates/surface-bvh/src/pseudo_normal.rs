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
    /// Per facet and side `s` (corner `s` to `(s + 1) % 3`): where its
    /// edge's pseudo-normal, the sum of the unit normals of the facets on
    /// the edge, comes from: [`Across::SelfEdge`] for the self-edge of a
    /// collapsed facet (the face normal), [`Across::Boundary`] for an edge
    /// of this facet alone, the half-edge across for an edge of two facets,
    /// and an index into `shared` for an edge of three or more. Summed
    /// where asked, the two-facet case needs no array per edge (47 MB at
    /// 1.3M facets).
    side: Vec<[u32; 3]>,
    /// The pseudo-normals of the edges of three or more facets.
    shared: Vec<DVec3>,
    /// Per facet: its vertex indices (into `vertex`).
    corners: Vec<[u32; 3]>,
    /// Per vertex: `Σ αᵢ nᵢ` over the facets using it, `αᵢ` the facet's angle
    /// at the vertex (collapsed facets contribute nothing).
    vertex: Vec<DVec3>,
}

/// How [`PseudoNormals::side`] encodes a side: a half-edge below
/// [`Across::SHARED`], or one of these.
struct Across;

impl Across {
    /// A side that joins a vertex to itself.
    const SELF_EDGE: u32 = u32::MAX;
    /// A side that no other facet shares.
    const BOUNDARY: u32 = u32::MAX - 1;
    /// This bit and an index into [`PseudoNormals::shared`] (half-edges
    /// are below 2³¹ by the pool's size limit).
    const SHARED: u32 = 1 << 31;
}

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
        // The edges of three or more facets, in edge order.
        let crowded: Vec<u32> = (0..topology.edge_count() as u32)
            .into_par_iter()
            .with_min_len(CHUNK)
            .filter(|&e| halfedges.row_len(e as usize) > 2)
            .collect();
        let shared: Vec<DVec3> = crowded
            .iter()
            .map(|&e| {
                halfedges
                    .row(e as usize)
                    .iter()
                    .map(|&h| face[h as usize / 3])
                    .sum()
            })
            .collect();
        let side: Vec<[u32; 3]> = (0..facets.len())
            .into_par_iter()
            .with_min_len(CHUNK)
            .map(|f| {
                std::array::from_fn(|s| {
                    let h = (3 * f + s) as u32;
                    let Some(e) = topology.halfedge_edge(h as usize) else {
                        return Across::SELF_EDGE;
                    };
                    match halfedges.row(e as usize) {
                        [_] => Across::BOUNDARY,
                        &[a, b] => {
                            if a == h {
                                b
                            } else {
                                a
                            }
                        }
                        _ => Across::SHARED | crowded.binary_search(&e).expect("a crowded edge") as u32,
                    }
                })
            })
            .collect();
        // Each vertex's sum in ascending facet order, as a walk over the
        // facets gives it: every thread walks all the facets and adds to its
        // own range of vertices only. No vertex → facets rows are needed, and
        // the sums are the same bits for any number of ranges.
        let ranges = rayon::current_num_threads().clamp(1, 64);
        let span = positions.len().div_ceil(ranges).max(1);
        let mut vertex = vec![DVec3::ZERO; positions.len()];
        vertex.par_chunks_mut(span).enumerate().for_each(|(r, sums)| {
            let lo = r * span;
            let hi = lo + sums.len();
            for (f, corners) in facets.iter().enumerate() {
                if !corners.iter().any(|&c| (lo..hi).contains(&(c as usize))) {
                    continue;
                }
                let repeated =
                    corners[0] == corners[1] || corners[1] == corners[2] || corners[0] == corners[2];
                let p = corners.map(|c| positions[c as usize]);
                for (k, &v) in corners.iter().enumerate() {
                    let v = v as usize;
                    // A vertex used twice by a facet takes nothing from it.
                    if !(lo..hi).contains(&v)
                        || (repeated && corners.iter().filter(|&&c| c as usize == v).count() > 1)
                    {
                        continue;
                    }
                    let alpha = angle_at(p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
                    sums[v - lo] += alpha * face[f];
                }
            }
        });
        let normals = Self {
            face,
            side,
            shared,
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
            Feature::Edge(s) => {
                // As the sum over the edge's half-edges in ascending order,
                // from zero, that the shared edges keep.
                let h = 3 * facet + s as usize;
                match self.side[facet][s as usize] {
                    Across::SELF_EDGE => self.face[facet],
                    Across::BOUNDARY => DVec3::ZERO + self.face[facet],
                    i if i & Across::SHARED != 0 => self.shared[(i & !Across::SHARED) as usize],
                    other => {
                        let (lo, hi) = (h.min(other as usize), h.max(other as usize));
                        DVec3::ZERO + self.face[lo / 3] + self.face[hi / 3]
                    }
                }
            }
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
        if self.side.len() != n || self.corners.len() != n {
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
        if let Some(e) = self.shared.iter().position(|e| !e.is_finite()) {
            return Err(format!("shared edge {e}: its normal is not finite"));
        }
        let valid = |f: usize, s: usize, a: u32| match a {
            Across::SELF_EDGE => self.corners[f][s] == self.corners[f][(s + 1) % 3],
            Across::BOUNDARY => true,
            i if i & Across::SHARED != 0 => ((i & !Across::SHARED) as usize) < self.shared.len(),
            h => {
                // The half-edge across joins the same two vertices.
                let (g, t) = (h as usize / 3, h as usize % 3);
                let ends = |f: usize, s: usize| {
                    let (a, b) = (self.corners[f][s], self.corners[f][(s + 1) % 3]);
                    (a.min(b), a.max(b))
                };
                g < n && g * 3 + t != 3 * f + s && ends(g, t) == ends(f, s)
            }
        };
        if let Some(f) = (0..n).find(|&f| (0..3).any(|s| !valid(f, s, self.side[f][s]))) {
            return Err(format!("facet {f}: a side names no edge of its vertices"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec3;
    use surface_core::Mesh;

    use super::*;

    /// An icosphere with a fin (a facet on an edge already shared by two), an
    /// open flap (boundary edges), a collapsed facet and a repeated facet.
    fn ugly() -> Mesh {
        let sphere = surface_testkit::icosphere(2, 1.0);
        let mut positions = surface_testkit::jittered(&sphere, 0.01, 7);
        let mut facets = sphere.facets().to_vec();
        let [a, b, _] = facets[0];
        let tip = positions.len() as u32;
        positions.push(DVec3::new(2.0, 0.5, 0.25));
        positions.push(DVec3::new(2.5, -0.5, 0.0));
        facets.push([a, b, tip]);
        facets.push([b, tip + 1, tip]);
        facets.push([a, a, b]);
        facets.push(facets[5]);
        Mesh::from_indexed(positions, facets).unwrap()
    }

    #[test]
    fn normals_are_the_sums_of_their_definitions() {
        let mesh = ugly();
        let normals = PseudoNormals::new(&mesh);
        normals.validate().unwrap();
        let (positions, facets, topology) = (mesh.positions(), mesh.facets(), mesh.connectivity());
        assert!(topology.nonmanifold_edge_count() > 0 && topology.boundary_edge_count() > 0);
        assert!(topology.collapsed_facet_count() > 0);
        let face = |f: usize| {
            let [a, b, c] = facets[f].map(|v| positions[v as usize]);
            (b - a).cross(c - a).try_normalize().unwrap_or(DVec3::ZERO)
        };
        let bits = |v: DVec3| v.to_array().map(f64::to_bits);
        for f in 0..facets.len() {
            assert_eq!(bits(normals.normal(f, Feature::Face)), bits(face(f)));
            for s in 0..3 {
                // The sum of the unit normals on the edge, in half-edge order.
                let expected = match topology.halfedge_edge(3 * f + s) {
                    None => face(f),
                    Some(e) => topology
                        .edge_halfedges()
                        .row(e as usize)
                        .iter()
                        .map(|&h| face(h as usize / 3))
                        .sum(),
                };
                assert_eq!(
                    bits(normals.normal(f, Feature::Edge(s as u8))),
                    bits(expected),
                    "{f} {s}"
                );
                // The angle-weighted sum over the facets using the vertex once,
                // in facet order.
                let v = facets[f][s];
                let mut sum = DVec3::ZERO;
                for (g, corners) in facets.iter().enumerate() {
                    if corners.iter().filter(|&&c| c == v).count() == 1 {
                        let k = corners.iter().position(|&c| c == v).unwrap();
                        let p = corners.map(|c| positions[c as usize]);
                        sum += angle_at(p[k], p[(k + 1) % 3], p[(k + 2) % 3]) * face(g);
                    }
                }
                assert_eq!(
                    bits(normals.normal(f, Feature::Vertex(s as u8))),
                    bits(sum),
                    "{f} {s}"
                );
            }
        }
    }
}
