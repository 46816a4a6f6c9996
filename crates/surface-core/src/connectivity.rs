//! [`Connectivity`]: edges, incidences and components derived from a [`VertexPool`].
//!
//! Half-edge `h = 3·f + s` of facet `f` runs from corner `s` to corner
//! `(s + 1) mod 3`. The half-edges of collapsed facets that join a vertex to
//! itself belong to no edge. Undirected edges are numbered in increasing
//! `(low vertex, high vertex)` order, so every array here is the same whatever
//! the thread count. Built in O(n) by counting sorts over vertices.

use rayon::prelude::*;

use crate::csr::counting_sort;
use crate::par::DisjointWriter;
use crate::{Csr, VertexPool};

/// Applies `f` to every row of a row-partitioned slice, in parallel.
fn for_each_row_mut<T: Send>(offsets: &[u32], values: &mut [T], f: impl Fn(&mut [T]) + Sync) {
    let rows = offsets.len() - 1;
    let block = 4096;
    let mut pieces = Vec::with_capacity(rows.div_ceil(block));
    let mut rest = values;
    for b in (0..rows).step_by(block) {
        let end = (b + block).min(rows);
        let (head, tail) = rest.split_at_mut((offsets[end] - offsets[b]) as usize);
        pieces.push((b, end, head));
        rest = tail;
    }
    pieces.into_par_iter().for_each(|(b, end, piece)| {
        let base = offsets[b];
        for r in b..end {
            f(&mut piece[(offsets[r] - base) as usize..(offsets[r + 1] - base) as usize]);
        }
    });
}

/// Marks a half-edge that belongs to no edge (the self-edge of a collapsed facet).
const NO_EDGE: u32 = u32::MAX;

/// The topology of a welded mesh: edges, incidences, components.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Connectivity {
    /// Number of vertices of the pool it was built from.
    vertex_count: usize,
    /// Unique undirected edges `[lo, hi]` with `lo < hi`, sorted increasingly.
    edges: Vec<[u32; 2]>,
    /// Edge → its half-edges, ascending. Row lengths are the incident-facet counts.
    edge_halfedges: Csr,
    /// Half-edge → its edge, or `NO_EDGE` for a self-edge; `3 · facets` entries.
    halfedge_edge: Vec<u32>,
    /// Facet → its component; components are numbered by their lowest facet.
    facet_component: Vec<u32>,
    /// Number of components (facets connected through shared edges).
    component_count: usize,
    /// Facets with a repeated vertex index.
    collapsed_facets: usize,
    /// Edges used by exactly one half-edge.
    boundary_edges: usize,
    /// Edges used by three or more half-edges.
    nonmanifold_edges: usize,
    /// Two-use edges traversed twice in the same direction.
    misoriented_edges: usize,
}

/// The kind of an edge by the number of half-edges on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EdgeKind {
    /// Used once: on the border of an open surface.
    Boundary,
    /// Used twice: the two facets meet like a surface.
    Manifold,
    /// Used three times or more.
    NonManifold,
}

impl Connectivity {
    /// Derives the connectivity of `pool`.
    #[must_use]
    pub fn new(pool: &VertexPool) -> Self {
        let facets = pool.facets();
        let nv = pool.vertex_count();
        let nh = facets.len() * 3;
        let ends = |h: usize| {
            let f = &facets[h / 3];
            (f[h % 3], f[(h % 3 + 1) % 3])
        };
        // Half-edges bucketed by their low vertex, each as the key
        // `high << 32 | h << 1 | forward` (h < 2^31 by the pool's size limit),
        // then sorted within each bucket: runs of equal `high` are the edges.
        let (offsets, mut keys) = counting_sort(
            nv,
            nh,
            |h| {
                let (a, b) = ends(h);
                (a != b).then_some(a.min(b))
            },
            |h| {
                let (a, b) = ends(h);
                (u64::from(a.max(b)) << 32) | ((h as u64) << 1) | u64::from(a < b)
            },
        );
        let row = |r: usize| offsets[r] as usize..offsets[r + 1] as usize;
        for_each_row_mut(&offsets, &mut keys, |k| k.sort_unstable());
        let high = |k: u64| (k >> 32) as u32;
        let half = |k: u64| ((k as u32) >> 1) as usize;
        let forward = |k: u64| k & 1 == 1;
        // Edges per low vertex, then their global numbering.
        let per_row: Vec<u32> = (0..nv)
            .into_par_iter()
            .with_min_len(4096)
            .map(|r| {
                let k = &keys[row(r)];
                k.iter()
                    .enumerate()
                    .filter(|&(i, &x)| i == 0 || high(x) != high(k[i - 1]))
                    .count() as u32
            })
            .collect();
        let mut edge_base = Vec::with_capacity(nv + 1);
        let mut total = 0usize;
        for &c in &per_row {
            edge_base.push(total);
            total += c as usize;
        }
        let ne = total;
        let mut edges: Vec<[u32; 2]> = Vec::with_capacity(ne);
        let mut edge_offsets: Vec<u32> = Vec::with_capacity(ne + 1);
        let mut halfedge_edge = vec![NO_EDGE; nh];
        let counts = {
            let edges_w = DisjointWriter::new(&mut edges.spare_capacity_mut()[..ne]);
            let offsets_w = DisjointWriter::new(&mut edge_offsets.spare_capacity_mut()[..ne]);
            let he = DisjointWriter::over(&mut halfedge_edge);
            (0..nv)
                .into_par_iter()
                .with_min_len(4096)
                .map(|r| {
                    let (from, k) = (offsets[r] as usize, &keys[row(r)]);
                    let mut e = edge_base[r];
                    let mut counts = [0usize; 3];
                    let mut i = 0;
                    while i < k.len() {
                        let mut j = i + 1;
                        while j < k.len() && high(k[j]) == high(k[i]) {
                            j += 1;
                        }
                        // SAFETY: the writers' `# Safety` contract (disjoint
                        // indices): edge numbers e of row r are its own
                        // (edge_base), and each half-edge is in exactly one run.
                        unsafe {
                            edges_w.write(e, [r as u32, high(k[i])]);
                            offsets_w.write(e, (from + i) as u32);
                            for &x in &k[i..j] {
                                he.write(half(x), e as u32);
                            }
                        }
                        match j - i {
                            1 => counts[0] += 1,
                            2 => counts[2] += usize::from(forward(k[i]) == forward(k[i + 1])),
                            _ => counts[1] += 1,
                        }
                        e += 1;
                        i = j;
                    }
                    counts
                })
                .reduce(|| [0; 3], |a, b| [a[0] + b[0], a[1] + b[1], a[2] + b[2]])
        };
        // SAFETY: every edge number 0..ne was written once above.
        unsafe {
            edges.set_len(ne);
            edge_offsets.set_len(ne);
        }
        edge_offsets.push(keys.len() as u32);
        let [boundary_edges, nonmanifold_edges, misoriented_edges] = counts;
        let sorted: Vec<u32> = keys
            .par_iter()
            .with_min_len(1 << 14)
            .map(|&k| half(k) as u32)
            .collect();
        drop(keys);
        let edge_halfedges =
            Csr::try_from_parts(edge_offsets, sorted).expect("edge runs tile the half-edges");

        let collapsed_facets = facets
            .par_iter()
            .with_min_len(1 << 14)
            .filter(|f| f[0] == f[1] || f[1] == f[2] || f[0] == f[2])
            .count();
        let (facet_component, component_count) = components(facets.len(), &edge_halfedges);
        let c = Self {
            vertex_count: nv,
            edges,
            edge_halfedges,
            halfedge_edge,
            facet_component,
            component_count,
            collapsed_facets,
            boundary_edges,
            nonmanifold_edges,
            misoriented_edges,
        };
        debug_assert_eq!(c.validate(pool), Ok(()));
        c
    }

    /// The unique undirected edges, `[lo, hi]` with `lo < hi`, sorted.
    #[must_use]
    pub fn edges(&self) -> &[[u32; 2]] {
        &self.edges
    }

    /// Edge → its half-edges (`3 · facet + side`). `row_len(e)` is the number
    /// of facet sides on edge `e`.
    #[must_use]
    pub fn edge_halfedges(&self) -> &Csr {
        &self.edge_halfedges
    }

    /// The number of facet sides on edge `e`.
    #[must_use]
    pub fn edge_use_count(&self, e: usize) -> usize {
        self.edge_halfedges.row_len(e)
    }

    /// The kind of edge `e`.
    #[must_use]
    pub fn edge_kind(&self, e: usize) -> EdgeKind {
        match self.edge_use_count(e) {
            1 => EdgeKind::Boundary,
            2 => EdgeKind::Manifold,
            _ => EdgeKind::NonManifold,
        }
    }

    /// The edge under half-edge `h = 3 · facet + side`, or `None` for the
    /// self-edge of a collapsed facet.
    #[must_use]
    pub fn halfedge_edge(&self, h: usize) -> Option<u32> {
        let e = self.halfedge_edge[h];
        (e != NO_EDGE).then_some(e)
    }

    /// The facet across side `side` of `facet` when that edge is manifold.
    #[must_use]
    pub fn opposite_facet(&self, facet: usize, side: usize) -> Option<u32> {
        let e = self.halfedge_edge(3 * facet + side)? as usize;
        match self.edge_halfedges.row(e) {
            &[a, b] => Some(if a as usize / 3 == facet { b / 3 } else { a / 3 }),
            _ => None,
        }
    }

    /// The facets sharing an edge with `facet` (across manifold and
    /// non-manifold edges), in edge order; a facet appears once per shared edge.
    pub fn facet_neighbours(&self, facet: usize) -> impl Iterator<Item = u32> + '_ {
        (0..3)
            .filter_map(move |s| self.halfedge_edge(3 * facet + s))
            .flat_map(move |e| self.edge_halfedges.row(e as usize).iter())
            .map(|&h| h / 3)
            .filter(move |&f| f as usize != facet)
    }

    /// Facet → its component index.
    #[must_use]
    pub fn facet_components(&self) -> &[u32] {
        &self.facet_component
    }

    /// The number of components (facets connected through shared edges).
    #[must_use]
    pub fn component_count(&self) -> usize {
        self.component_count
    }

    /// The number of edges.
    #[must_use]
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// Edges used by exactly one facet side.
    #[must_use]
    pub fn boundary_edge_count(&self) -> usize {
        self.boundary_edges
    }

    /// Edges used by three or more facet sides.
    #[must_use]
    pub fn nonmanifold_edge_count(&self) -> usize {
        self.nonmanifold_edges
    }

    /// Two-use edges whose facets traverse them in the same direction.
    #[must_use]
    pub fn misoriented_edge_count(&self) -> usize {
        self.misoriented_edges
    }

    /// Facets with a repeated vertex.
    #[must_use]
    pub fn collapsed_facet_count(&self) -> usize {
        self.collapsed_facets
    }

    /// `V − E + F`, counting every vertex of the pool.
    #[must_use]
    pub fn euler_characteristic(&self) -> i64 {
        self.vertex_count as i64 - self.edges.len() as i64 + self.facet_component.len() as i64
    }

    /// At least one facet, no boundary edges, no non-manifold edges and no
    /// collapsed facets. A surface without facets is not closed: it bounds
    /// nothing (its volume is 0 and no point is inside it).
    #[must_use]
    pub fn is_closed(&self) -> bool {
        !self.facet_component.is_empty()
            && self.boundary_edges == 0
            && self.nonmanifold_edges == 0
            && self.collapsed_facets == 0
    }

    /// No edge is used by three or more facet sides.
    #[must_use]
    pub fn is_manifold(&self) -> bool {
        self.nonmanifold_edges == 0
    }

    /// Every two-use edge is traversed once in each direction.
    #[must_use]
    pub fn is_oriented(&self) -> bool {
        self.misoriented_edges == 0
    }

    /// Checks the invariants documented on the fields against `pool`.
    ///
    /// # Errors
    /// A message naming the first broken invariant.
    pub fn validate(&self, pool: &VertexPool) -> Result<(), String> {
        let facets = pool.facets();
        if self.halfedge_edge.len() != facets.len() * 3 || self.facet_component.len() != facets.len() {
            return Err("sizes disagree with the pool".into());
        }
        if self.edges.windows(2).any(|w| w[0] >= w[1]) || self.edges.iter().any(|e| e[0] >= e[1]) {
            return Err("edges are not unique, sorted and low-high".into());
        }
        for (h, &e) in self.halfedge_edge.iter().enumerate() {
            let f = facets[h / 3];
            let (a, b) = (f[h % 3], f[(h % 3 + 1) % 3]);
            if e == NO_EDGE {
                if a != b {
                    return Err(format!("half-edge {h} has no edge"));
                }
            } else if self.edges[e as usize] != [a.min(b), a.max(b)]
                || !self.edge_halfedges.row(e as usize).contains(&(h as u32))
            {
                return Err(format!("half-edge {h} and edge {e} disagree"));
            }
        }
        if self
            .facet_component
            .iter()
            .any(|&c| c as usize >= self.component_count)
        {
            return Err("component index out of range".into());
        }
        Ok(())
    }
}

/// Vertex → the facets using it, ascending, each once (a vertex repeated in
/// a collapsed facet lists it once).
pub(crate) fn vertex_facets(pool: &VertexPool) -> Csr {
    let facets = pool.facets();
    Csr::from_counting(
        pool.vertex_count(),
        facets.len() * 3,
        |c| {
            let (f, s) = (&facets[c / 3], c % 3);
            (!f[..s].contains(&f[s])).then_some(f[s])
        },
        |c| (c / 3) as u32,
    )
}

/// Vertex → the vertices sharing an edge with it, ascending: lower
/// neighbours first (edges are sorted by their low end), then higher.
pub(crate) fn vertex_neighbours(c: &Connectivity) -> Csr {
    let (edges, ne) = (&c.edges, c.edges.len());
    Csr::from_counting(
        c.vertex_count,
        2 * ne,
        |i| Some(if i < ne { edges[i][1] } else { edges[i - ne][0] }),
        |i| if i < ne { edges[i][0] } else { edges[i - ne][1] },
    )
}

/// Facet components through shared edges, numbered by their lowest facet.
///
/// A concurrent union-find over the edges, in parallel: each set's root is
/// its lowest facet (a root is only ever linked under a lower root, by a
/// compare-and-swap that fails if another thread linked it first), and
/// paths are halved as they are walked (a parent only ever moves to an
/// ancestor). The sets, and so the labels, are those of any order of the
/// unions: [`components_reference`] is the plain sequential version.
fn components(nf: usize, edge_halfedges: &Csr) -> (Vec<u32>, usize) {
    use std::sync::atomic::{AtomicU32, Ordering::Relaxed};
    let parent: Vec<AtomicU32> = (0..nf as u32).into_par_iter().map(AtomicU32::new).collect();
    let find = |mut v: u32| loop {
        let p = parent[v as usize].load(Relaxed);
        if p == v {
            return v;
        }
        let q = parent[p as usize].load(Relaxed);
        if q != p {
            // Halving: `q` is an ancestor of `v` too.
            parent[v as usize].store(q, Relaxed);
        }
        v = q;
    };
    let union = |a: u32, b: u32| loop {
        let (ra, rb) = (find(a), find(b));
        if ra == rb {
            return;
        }
        let (lo, hi) = (ra.min(rb), ra.max(rb));
        if parent[hi as usize]
            .compare_exchange(hi, lo, Relaxed, Relaxed)
            .is_ok()
        {
            return;
        }
    };
    (0..edge_halfedges.rows())
        .into_par_iter()
        .with_min_len(1 << 14)
        .for_each(|e| {
            if let Some((&first, rest)) = edge_halfedges.row(e).split_first() {
                for &h in rest {
                    union(first / 3, h / 3);
                }
            }
        });
    // Each facet's root, then the roots (each set's lowest facet) numbered
    // in order, chunk by chunk, then each facet labelled by its root.
    let mut label: Vec<u32> = (0..nf as u32)
        .into_par_iter()
        .with_min_len(1 << 14)
        .map(find)
        .collect();
    drop(parent);
    const LABEL_CHUNK: usize = 1 << 16;
    let roots: Vec<u32> = label
        .par_chunks(LABEL_CHUNK)
        .enumerate()
        .map(|(k, chunk)| {
            let base = k * LABEL_CHUNK;
            chunk
                .iter()
                .enumerate()
                .filter(|&(i, &r)| r as usize == base + i)
                .count() as u32
        })
        .collect();
    let mut starts = Vec::with_capacity(roots.len());
    let mut count = 0u32;
    for r in roots {
        starts.push(count);
        count += r;
    }
    let mut number = vec![0u32; nf];
    number
        .par_chunks_mut(LABEL_CHUNK)
        .zip(label.par_chunks(LABEL_CHUNK))
        .zip(starts)
        .enumerate()
        .for_each(|(k, ((numbers, roots), mut next))| {
            for (i, (slot, &r)) in numbers.iter_mut().zip(roots).enumerate() {
                if r as usize == k * LABEL_CHUNK + i {
                    *slot = next;
                    next += 1;
                }
            }
        });
    label
        .par_iter_mut()
        .with_min_len(1 << 14)
        .for_each(|r| *r = number[*r as usize]);
    (label, count as usize)
}

/// [`components`] the plain way: a sequential union-find.
#[cfg(test)]
fn components_reference(nf: usize, edge_halfedges: &Csr) -> (Vec<u32>, usize) {
    let mut parent: Vec<u32> = (0..nf as u32).collect();
    fn find(parent: &mut [u32], mut v: u32) -> u32 {
        while parent[v as usize] != v {
            let p = parent[parent[v as usize] as usize];
            parent[v as usize] = p;
            v = p;
        }
        v
    }
    for row in edge_halfedges.iter() {
        if let Some((&first, rest)) = row.split_first() {
            let mut root = find(&mut parent, first / 3);
            for &h in rest {
                let other = find(&mut parent, h / 3);
                if other != root {
                    let (lo, hi) = (root.min(other), root.max(other));
                    parent[hi as usize] = lo;
                    root = lo;
                }
            }
        }
    }
    let mut label = vec![0u32; nf];
    let mut count = 0;
    for f in 0..nf {
        let r = find(&mut parent, f as u32) as usize;
        if r == f {
            label[f] = count;
            count += 1;
        } else {
            label[f] = label[r];
        }
    }
    (label, count as usize)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn tetra() -> VertexPool {
        let p = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
        VertexPool::from_indexed(p, vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]]).unwrap()
    }

    #[test]
    fn parallel_components_are_the_sequential_ones() {
        // Random facets over few vertices: many components, fins, repeats;
        // and over many vertices: many singletons. Enough facets for the
        // parallel passes to split.
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        let mut next = |n: u32| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % u64::from(n)) as u32
        };
        for (vertices, facets) in [(40_000, 100_000), (400_000, 100_000), (30, 5_000), (3, 10)] {
            let faces: Vec<[u32; 3]> = (0..facets)
                .map(|_| [next(vertices), next(vertices), next(vertices)])
                .collect();
            let positions = (0..vertices)
                .map(|i| DVec3::new(f64::from(i), 0.0, 0.0))
                .collect();
            let pool = VertexPool::from_indexed(positions, faces).unwrap();
            let c = Connectivity::new(&pool);
            let reference = components_reference(pool.facet_count(), c.edge_halfedges());
            assert_eq!((c.facet_components().to_vec(), c.component_count()), reference);
            assert!(reference.1 > 1);
        }
    }

    #[test]
    fn a_surface_without_facets_is_not_closed() {
        let pool = VertexPool::from_indexed(Vec::new(), Vec::new()).unwrap();
        let c = Connectivity::new(&pool);
        assert!(!c.is_closed() && c.is_manifold() && c.is_oriented());
        assert_eq!((c.edge_count(), c.euler_characteristic()), (0, 0));
    }

    #[test]
    fn tetrahedron_is_closed_oriented_sphere() {
        let pool = tetra();
        let c = Connectivity::new(&pool);
        assert_eq!(c.edge_count(), 6);
        assert_eq!(c.euler_characteristic(), 2);
        assert!(c.is_closed() && c.is_manifold() && c.is_oriented());
        assert_eq!(c.component_count(), 1);
        assert_eq!(vertex_neighbours(&c).row(0), &[1, 2, 3]);
        assert_eq!(vertex_facets(&pool).row(3), &[1, 2, 3]);
        let mut n: Vec<u32> = c.facet_neighbours(0).collect();
        n.sort_unstable();
        assert_eq!(n, vec![1, 2, 3]);
        assert_eq!(c.validate(&pool), Ok(()));
    }

    #[test]
    fn one_flipped_facet_gives_three_misoriented_edges() {
        let (p, mut f) = tetra().into_parts();
        f[0] = [0, 1, 2];
        let pool = VertexPool::from_indexed(p, f).unwrap();
        let c = Connectivity::new(&pool);
        assert_eq!(c.misoriented_edge_count(), 3);
        assert!(c.is_closed() && !c.is_oriented());
    }

    #[test]
    fn collapsed_facet_drops_its_self_edge() {
        let p = vec![DVec3::ZERO, DVec3::X, DVec3::Y];
        let pool = VertexPool::from_indexed(p, vec![[0, 1, 2], [0, 0, 1]]).unwrap();
        let c = Connectivity::new(&pool);
        assert_eq!(c.edge_count(), 3);
        assert_eq!(c.collapsed_facet_count(), 1);
        assert_eq!(c.halfedge_edge(3), None);
        // Edge {0,1}: side 0 of facet 0, sides 1 and 2 of facet 1.
        assert_eq!(c.edge_use_count(0), 3);
        assert_eq!(vertex_facets(&pool).row(0), &[0, 1]);
        assert!(!c.is_closed());
        assert_eq!(c.component_count(), 1);
    }
}
