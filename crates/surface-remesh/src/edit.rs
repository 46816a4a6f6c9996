//! [`EditMesh`]: a triangle mesh that local operations can change in place.
//!
//! A corner table with opposites (Rossignac's corner table, in half-edge
//! words): corner `c = 3f + k` is corner `k` of facet `f`, and also the
//! half-edge that leaves that corner's vertex inside `f`. Its `next` and
//! `prev` are the other two corners of `f`; its `twin` is the half-edge of
//! the neighbouring facet that runs the other way along the same edge. Each
//! vertex keeps one outgoing half-edge (on the boundary, the one without a
//! twin), from which its whole fan is reached by rotation.
//!
//! Removed facets and vertices stay in the arrays, marked dead, until
//! [`EditMesh::to_mesh`] compacts them; indices of live elements therefore
//! never change during editing. The operations are in `ops.rs`.

use glam::DVec3;
use surface_core::{Mesh, VertexMap};

use crate::RemeshError;

/// The marker of "no half-edge" inside the arrays (never seen by users).
pub(crate) const NONE: u32 = u32::MAX;

/// The next corner of the same facet.
#[inline]
#[must_use]
pub(crate) fn next(h: u32) -> u32 {
    if h % 3 == 2 { h - 2 } else { h + 1 }
}

/// The previous corner of the same facet.
#[inline]
#[must_use]
pub(crate) fn prev(h: u32) -> u32 {
    if h % 3 == 0 { h + 2 } else { h - 1 }
}

/// A manifold, consistently oriented triangle mesh for local edits: edge
/// split, collapse and flip (see the crate docs), with a feature flag per
/// edge and a lock per vertex.
///
/// ```
/// use surface_core::{Mesh, glam::DVec3};
/// use surface_remesh::EditMesh;
///
/// // Two triangles sharing the edge 0-2 of a unit square.
/// let square = Mesh::from_indexed(
///     vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
///     vec![[0, 1, 2], [0, 2, 3]],
/// )?;
/// let mut edit = EditMesh::from_mesh(&square)?;
/// let diagonal = edit.find_halfedge(0, 2).unwrap();
/// edit.split(diagonal, DVec3::new(0.5, 0.5, 0.0));
/// assert_eq!(edit.facet_count(), 4);
/// edit.validate()?;
/// let (mesh, map) = edit.to_mesh()?;
/// assert_eq!(mesh.positions().len(), 5);
/// assert_eq!(map.created(), vec![4]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct EditMesh {
    /// Vertex positions, dead vertices included.
    pub(crate) positions: Vec<DVec3>,
    /// Per corner (= half-edge), its vertex. The three corners of a live
    /// facet hold three distinct live vertices.
    pub(crate) corner_vertex: Vec<u32>,
    /// Per half-edge, the half-edge of the other facet along the same edge,
    /// running the other way, or `NONE` on the boundary. Symmetric, and
    /// between live facets only: `twin[twin[h]] == h`.
    pub(crate) twin: Vec<u32>,
    /// Per vertex, one half-edge leaving it; for a vertex on the boundary,
    /// the one leaving it that has no twin (so that rotating from it reaches
    /// the whole fan). `NONE` for dead vertices.
    pub(crate) vertex_out: Vec<u32>,
    /// Per facet, whether it is live.
    pub(crate) facet_alive: Vec<bool>,
    /// Per half-edge, whether its edge is a feature (an edge kept as part of
    /// a polyline); the same on both half-edges of an edge.
    pub(crate) feature: Vec<bool>,
    /// Per vertex, whether it must not move or be removed (a feature corner).
    pub(crate) locked: Vec<bool>,
    /// Per vertex, whether its facets are left alone (a region where an
    /// edit made facets cross): it is locked, and no split, flip or
    /// collapse changes a facet at it. Every frozen vertex is locked.
    pub(crate) frozen: Vec<bool>,
    /// Per vertex, the index of the input vertex it is (kept through moves),
    /// or `NONE` for a vertex an edit created.
    pub(crate) origin: Vec<u32>,
    /// The number of live facets.
    pub(crate) live_facets: usize,
    /// The number of live vertices.
    pub(crate) live_vertices: usize,
}

impl EditMesh {
    /// Builds the editable form of `mesh`.
    ///
    /// # Errors
    /// [`RemeshError::CollapsedFacet`] for a facet with a repeated vertex,
    /// [`RemeshError::NonManifoldEdge`] for an edge of more than two facets,
    /// [`RemeshError::MisorientedEdge`] for two facets that run along an edge
    /// the same way, [`RemeshError::NonManifoldVertex`] for a vertex whose
    /// facets do not form one fan, [`RemeshError::TooLarge`] past `u32`
    /// half-edge indices.
    pub fn from_mesh(mesh: &Mesh) -> Result<Self, RemeshError> {
        let facets = mesh.facets();
        let corners = facets.len().checked_mul(3).filter(|&c| c < NONE as usize);
        let Some(corners) = corners else {
            return Err(RemeshError::TooLarge { facets: facets.len() });
        };
        let vertices = mesh.positions().len();
        let mut corner_vertex = Vec::with_capacity(corners);
        for (f, t) in facets.iter().enumerate() {
            if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
                return Err(RemeshError::CollapsedFacet { facet: f });
            }
            corner_vertex.extend_from_slice(t);
        }
        // Pair half-edges by sorting them on their unordered vertex pair.
        let mut keyed: Vec<(u64, u32)> = (0..corners as u32)
            .map(|h| {
                let (a, b) = (corner_vertex[h as usize], corner_vertex[next(h) as usize]);
                ((u64::from(a.min(b)) << 32) | u64::from(a.max(b)), h)
            })
            .collect();
        keyed.sort_unstable();
        let mut twin = vec![NONE; corners];
        let mut i = 0;
        while i < keyed.len() {
            let mut j = i + 1;
            while j < keyed.len() && keyed[j].0 == keyed[i].0 {
                j += 1;
            }
            let edge = [(keyed[i].0 >> 32) as u32, keyed[i].0 as u32];
            match j - i {
                1 => {}
                2 => {
                    let (h, g) = (keyed[i].1, keyed[i + 1].1);
                    if corner_vertex[h as usize] == corner_vertex[g as usize] {
                        return Err(RemeshError::MisorientedEdge { edge });
                    }
                    twin[h as usize] = g;
                    twin[g as usize] = h;
                }
                _ => return Err(RemeshError::NonManifoldEdge { edge, facets: j - i }),
            }
            i = j;
        }
        let mut vertex_out = vec![NONE; vertices];
        let mut degree = vec![0u32; vertices];
        for h in 0..corners as u32 {
            let v = corner_vertex[h as usize] as usize;
            degree[v] += 1;
            if vertex_out[v] == NONE || twin[h as usize] == NONE {
                vertex_out[v] = h;
            }
        }
        let live_vertices = degree.iter().filter(|&&d| d > 0).count();
        let edit = Self {
            positions: mesh.positions().to_vec(),
            corner_vertex,
            twin,
            vertex_out,
            facet_alive: vec![true; facets.len()],
            feature: vec![false; corners],
            locked: vec![false; vertices],
            frozen: vec![false; vertices],
            origin: (0..vertices as u32).collect(),
            live_facets: facets.len(),
            live_vertices,
        };
        for (v, &d) in degree.iter().enumerate() {
            if d > 0 && edit.fan_size(v as u32) != d as usize {
                return Err(RemeshError::NonManifoldVertex { vertex: v });
            }
        }
        debug_assert_eq!(edit.validate(), Ok(()));
        Ok(edit)
    }

    /// The number of facets reached by rotating around `v` from its
    /// outgoing half-edge (bounded by the number of corners).
    fn fan_size(&self, v: u32) -> usize {
        let mut count = 0;
        let mut h = self.vertex_out[v as usize];
        let start = h;
        while h != NONE && count <= self.corner_vertex.len() {
            count += 1;
            h = self.twin[prev(h) as usize];
            if h == start {
                break;
            }
        }
        count
    }

    /// The compacted mesh and, for each input vertex, where it went (`None`
    /// for the removed ones, and for input vertices no facet used). Live vertices keep their relative order,
    /// created ones follow; facets keep their relative order.
    ///
    /// # Errors
    /// [`RemeshError::Mesh`] when a position is not finite (an edit placed
    /// a vertex badly).
    pub fn to_mesh(&self) -> Result<(Mesh, VertexMap), RemeshError> {
        self.to_mesh_with_features().map(|(mesh, map, _)| (mesh, map))
    }

    /// [`EditMesh::to_mesh`], and the feature edges as vertex pairs of the
    /// compacted mesh (lower index first, sorted).
    ///
    /// # Errors
    /// As [`EditMesh::to_mesh`].
    pub fn to_mesh_with_features(&self) -> Result<(Mesh, VertexMap, Vec<[u32; 2]>), RemeshError> {
        let inputs = self.origin.iter().filter(|&&o| o != NONE).count();
        let input_count = self
            .origin
            .iter()
            .filter(|&&o| o != NONE)
            .map(|&o| o as usize + 1)
            .max();
        let input_count = input_count.unwrap_or(0).max(inputs);
        let mut new_index = vec![NONE; self.positions.len()];
        let mut positions = Vec::with_capacity(self.live_vertices);
        for (v, slot) in new_index.iter_mut().enumerate() {
            if self.vertex_out[v] != NONE {
                *slot = positions.len() as u32;
                positions.push(self.positions[v]);
            }
        }
        let mut facets = Vec::with_capacity(self.live_facets);
        for f in 0..self.facet_alive.len() {
            if self.facet_alive[f] {
                let c = 3 * f;
                facets.push([
                    new_index[self.corner_vertex[c] as usize],
                    new_index[self.corner_vertex[c + 1] as usize],
                    new_index[self.corner_vertex[c + 2] as usize],
                ]);
            }
        }
        let mut new_of_old = vec![None; input_count];
        for (&o, &new) in self.origin.iter().zip(&new_index) {
            if o != NONE && new != NONE {
                new_of_old[o as usize] = Some(new);
            }
        }
        let mut features: Vec<[u32; 2]> = self
            .edges()
            .filter(|&h| self.feature[h as usize])
            .map(|h| {
                let (a, b) = (new_index[self.tail(h) as usize], new_index[self.head(h) as usize]);
                [a.min(b), a.max(b)]
            })
            .collect();
        features.sort_unstable();
        let count = positions.len();
        let mesh = Mesh::from_indexed(positions, facets).map_err(RemeshError::Mesh)?;
        let map = VertexMap::from_new_indices(new_of_old, count).map_err(RemeshError::Internal)?;
        Ok((mesh, map, features))
    }

    /// The number of live facets.
    #[must_use]
    pub fn facet_count(&self) -> usize {
        self.live_facets
    }

    /// The number of live vertices.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.live_vertices
    }

    /// The position of vertex `v`.
    #[must_use]
    pub fn position(&self, v: u32) -> DVec3 {
        self.positions[v as usize]
    }

    /// Whether vertex `v` is live.
    #[must_use]
    pub fn is_vertex_alive(&self, v: u32) -> bool {
        (v as usize) < self.vertex_out.len() && self.vertex_out[v as usize] != NONE
    }

    /// Whether facet `f` is live.
    #[must_use]
    pub fn is_facet_alive(&self, f: u32) -> bool {
        self.facet_alive.get(f as usize).copied().unwrap_or(false)
    }

    /// The number of half-edge slots, dead ones included (live half-edges
    /// are those of live facets).
    #[must_use]
    pub fn halfedge_slots(&self) -> usize {
        self.corner_vertex.len()
    }

    /// Whether half-edge `h` belongs to a live facet.
    #[must_use]
    pub fn is_halfedge_alive(&self, h: u32) -> bool {
        self.is_facet_alive(h / 3)
    }

    /// The vertex half-edge `h` leaves.
    #[must_use]
    pub fn tail(&self, h: u32) -> u32 {
        self.corner_vertex[h as usize]
    }

    /// The vertex half-edge `h` reaches.
    #[must_use]
    pub fn head(&self, h: u32) -> u32 {
        self.corner_vertex[next(h) as usize]
    }

    /// The half-edge along the same edge in the other facet, `None` on the
    /// boundary.
    #[must_use]
    pub fn twin(&self, h: u32) -> Option<u32> {
        let t = self.twin[h as usize];
        (t != NONE).then_some(t)
    }

    /// Whether `h` is the representative of its edge: the lower-numbered of
    /// its two half-edges, or the only one on the boundary.
    #[must_use]
    pub fn is_canonical(&self, h: u32) -> bool {
        let t = self.twin[h as usize];
        t == NONE || h < t
    }

    /// Whether the edge of `h` is on the boundary.
    #[must_use]
    pub fn is_boundary_edge(&self, h: u32) -> bool {
        self.twin[h as usize] == NONE
    }

    /// Whether vertex `v` is on the boundary.
    #[must_use]
    pub fn is_boundary_vertex(&self, v: u32) -> bool {
        let h = self.vertex_out[v as usize];
        h != NONE && self.twin[h as usize] == NONE
    }

    /// Whether the edge of `h` is a feature.
    #[must_use]
    pub fn is_feature(&self, h: u32) -> bool {
        self.feature[h as usize]
    }

    /// Marks the edge of `h` (both half-edges) as a feature or not.
    pub fn set_feature(&mut self, h: u32, feature: bool) {
        self.feature[h as usize] = feature;
        if let Some(t) = self.twin(h) {
            self.feature[t as usize] = feature;
        }
    }

    /// Whether vertex `v` is locked (never moved or removed).
    #[must_use]
    pub fn is_locked(&self, v: u32) -> bool {
        self.locked[v as usize]
    }

    /// Locks or unlocks vertex `v` (a frozen vertex stays locked).
    pub fn set_locked(&mut self, v: u32, locked: bool) {
        self.locked[v as usize] = locked || self.frozen[v as usize];
    }

    /// Whether vertex `v` is frozen: locked, and no edge at it split or
    /// flipped.
    #[must_use]
    pub fn is_frozen(&self, v: u32) -> bool {
        self.frozen[v as usize]
    }

    /// Freezes vertex `v` (which locks it too).
    pub fn freeze(&mut self, v: u32) {
        self.frozen[v as usize] = true;
        self.locked[v as usize] = true;
    }

    /// The input vertex that `v` is, `None` for a created vertex.
    #[must_use]
    pub fn origin(&self, v: u32) -> Option<u32> {
        let o = self.origin[v as usize];
        (o != NONE).then_some(o)
    }

    /// Moves vertex `v` (no check: callers test for fold-overs first).
    pub fn set_position(&mut self, v: u32, p: DVec3) {
        self.positions[v as usize] = p;
    }

    /// The three vertices of facet `f`.
    #[must_use]
    pub fn facet_vertices(&self, f: u32) -> [u32; 3] {
        let c = 3 * f as usize;
        [
            self.corner_vertex[c],
            self.corner_vertex[c + 1],
            self.corner_vertex[c + 2],
        ]
    }

    /// The half-edges leaving `v`, in rotation order starting from its
    /// outgoing half-edge (the boundary one on the boundary).
    pub fn outgoing(&self, v: u32) -> Outgoing<'_> {
        let start = self.vertex_out[v as usize];
        Outgoing {
            mesh: self,
            start,
            next: start,
            left: self.corner_vertex.len(),
        }
    }

    /// The number of edges at `v`.
    #[must_use]
    pub fn valence(&self, v: u32) -> usize {
        let fans = self.outgoing(v).count();
        fans + usize::from(self.is_boundary_vertex(v))
    }

    /// The half-edge from `a` to `b`, or from `b` to `a` when only that one
    /// exists (a boundary edge), `None` when they share no edge.
    #[must_use]
    pub fn find_halfedge(&self, a: u32, b: u32) -> Option<u32> {
        if !self.is_vertex_alive(a) || !self.is_vertex_alive(b) {
            return None;
        }
        for h in self.outgoing(a) {
            if self.head(h) == b {
                return Some(h);
            }
            if self.tail(prev(h)) == b {
                return Some(prev(h));
            }
        }
        None
    }

    /// The vertices adjacent to `v`, in rotation order.
    pub fn neighbours(&self, v: u32) -> impl Iterator<Item = u32> + '_ {
        let boundary_last = self.is_boundary_vertex(v).then(|| {
            let last = self.outgoing(v).last().unwrap_or(NONE);
            self.tail(prev(last))
        });
        self.outgoing(v).map(|h| self.head(h)).chain(boundary_last)
    }

    /// The unit normal of facet `f`, zero when it has no area.
    #[must_use]
    pub fn facet_normal(&self, f: u32) -> DVec3 {
        let [a, b, c] = self.facet_vertices(f).map(|v| self.positions[v as usize]);
        (b - a).cross(c - a).normalize_or_zero()
    }

    /// The area-weighted normal at `v`, unit length (zero when its facets
    /// have no area).
    #[must_use]
    pub fn vertex_normal(&self, v: u32) -> DVec3 {
        let mut n = DVec3::ZERO;
        for h in self.outgoing(v) {
            let [a, b, c] = self.facet_vertices(h / 3).map(|w| self.positions[w as usize]);
            n += (b - a).cross(c - a);
        }
        n.normalize_or_zero()
    }

    /// Every live half-edge that represents its edge, in index order.
    pub fn edges(&self) -> impl Iterator<Item = u32> + '_ {
        (0..self.corner_vertex.len() as u32).filter(|&h| self.is_halfedge_alive(h) && self.is_canonical(h))
    }

    /// The length of the edge of `h`.
    #[must_use]
    pub fn edge_length(&self, h: u32) -> f64 {
        self.positions[self.tail(h) as usize].distance(self.positions[self.head(h) as usize])
    }

    /// Checks every invariant documented on the fields, and that each
    /// vertex's fan is one disc or half-disc (manifold), each edge appears
    /// at most twice.
    ///
    /// # Errors
    /// A message naming the first broken invariant.
    pub fn validate(&self) -> Result<(), String> {
        let n = self.positions.len();
        let lens = [
            self.vertex_out.len(),
            self.locked.len(),
            self.origin.len(),
            self.frozen.len(),
        ];
        if lens.iter().any(|&l| l != n) {
            return Err(format!("per-vertex arrays have lengths {lens:?}, not {n}"));
        }
        let corners = self.corner_vertex.len();
        if self.twin.len() != corners
            || self.feature.len() != corners
            || 3 * self.facet_alive.len() != corners
        {
            return Err("per-corner arrays have different lengths".to_owned());
        }
        let live = self.facet_alive.iter().filter(|&&a| a).count();
        if live != self.live_facets {
            return Err(format!(
                "{live} live facets counted, {} recorded",
                self.live_facets
            ));
        }
        let mut degree = vec![0usize; n];
        for f in 0..self.facet_alive.len() as u32 {
            if !self.facet_alive[f as usize] {
                continue;
            }
            let [a, b, c] = self.facet_vertices(f);
            if a == b || b == c || c == a {
                return Err(format!("facet {f} has a repeated vertex"));
            }
            for h in 3 * f..3 * f + 3 {
                let v = self.tail(h);
                if v as usize >= n || self.vertex_out[v as usize] == NONE {
                    return Err(format!("facet {f} uses dead vertex {v}"));
                }
                degree[v as usize] += 1;
                let t = self.twin[h as usize];
                if t == NONE {
                    continue;
                }
                if t as usize >= corners || !self.facet_alive[t as usize / 3] {
                    return Err(format!("half-edge {h} has a dead twin {t}"));
                }
                if self.twin[t as usize] != h {
                    return Err(format!("twin of half-edge {h} is {t}, whose twin is not {h}"));
                }
                if self.tail(t) != self.head(h) || self.head(t) != self.tail(h) {
                    return Err(format!("half-edge {h} and its twin {t} do not run opposite ways"));
                }
                if self.feature[t as usize] != self.feature[h as usize] {
                    return Err(format!(
                        "half-edge {h} and its twin {t} disagree on the feature flag"
                    ));
                }
            }
        }
        let mut on_boundary = vec![false; n];
        for g in 0..corners as u32 {
            if self.is_halfedge_alive(g) && self.twin[g as usize] == NONE {
                on_boundary[self.tail(g) as usize] = true;
            }
        }
        let mut live_vertices = 0;
        for v in 0..n as u32 {
            let h = self.vertex_out[v as usize];
            if h == NONE {
                if degree[v as usize] > 0 {
                    return Err(format!(
                        "vertex {v} is dead but used by {} facets",
                        degree[v as usize]
                    ));
                }
                continue;
            }
            live_vertices += 1;
            if !self.is_halfedge_alive(h) || self.tail(h) != v {
                return Err(format!(
                    "vertex {v}'s outgoing half-edge {h} is dead or leaves another vertex"
                ));
            }
            if self.twin[h as usize] != NONE && on_boundary[v as usize] {
                return Err(format!(
                    "vertex {v} is on the boundary but its outgoing half-edge {h} has a twin"
                ));
            }
            if self.fan_size(v) != degree[v as usize] {
                return Err(format!("vertex {v}'s facets do not form one fan"));
            }
            if !self.positions[v as usize].is_finite() {
                return Err(format!("vertex {v} has a non-finite position"));
            }
            if self.frozen[v as usize] && !self.locked[v as usize] {
                return Err(format!("vertex {v} is frozen but not locked"));
            }
        }
        if live_vertices != self.live_vertices {
            return Err(format!(
                "{live_vertices} live vertices counted, {} recorded",
                self.live_vertices
            ));
        }
        let mut keys: Vec<u64> = self
            .edges()
            .map(|h| {
                let (a, b) = (self.tail(h), self.head(h));
                (u64::from(a.min(b)) << 32) | u64::from(a.max(b))
            })
            .collect();
        keys.sort_unstable();
        if let Some(w) = keys.windows(2).find(|w| w[0] == w[1]) {
            return Err(format!(
                "edge {}-{} appears more than once",
                w[0] >> 32,
                w[0] as u32
            ));
        }
        Ok(())
    }
}

/// The half-edges leaving one vertex, in rotation order
/// ([`EditMesh::outgoing`]).
#[derive(Clone, Debug)]
pub struct Outgoing<'m> {
    /// The mesh.
    mesh: &'m EditMesh,
    /// Where the rotation began.
    start: u32,
    /// The half-edge to yield next, `NONE` when done.
    next: u32,
    /// A bound on the steps left, so that a corrupted mesh cannot loop.
    left: usize,
}

impl Iterator for Outgoing<'_> {
    type Item = u32;

    fn next(&mut self) -> Option<u32> {
        if self.next == NONE || self.left == 0 {
            return None;
        }
        self.left -= 1;
        let h = self.next;
        let t = self.mesh.twin[prev(h) as usize];
        self.next = if t == self.start { NONE } else { t };
        Some(h)
    }
}
