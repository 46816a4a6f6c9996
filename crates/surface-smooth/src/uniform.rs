//! The uniform-Laplacian engine behind [`Explicit`](crate::Explicit) and
//! [`Taubin`](crate::Taubin) (Taubin, "A signal processing approach to fair
//! surface design", SIGGRAPH 1995).
//!
//! `ΔV_i = (1/|N(i)|) Σ_{j ∈ N(i)} (V_j − V_i)` over the *distinct* neighbours of
//! `i` (the unique undirected edges). On a closed manifold this equals the
//! per-triangle accumulation in which every edge is visited twice; where an
//! edge has one facet (a boundary) or three or more (non-manifold), the
//! per-triangle accumulation would weight that neighbour 1× or 3× against 2×
//! elsewhere, while here every neighbour weighs the same: the textbook operator.
//!
//! Speed comes from memory locality: the engine renumbers the vertices in
//! breadth-first order over the mesh (each component from its lowest vertex),
//! so that the neighbours read by a vertex lie in a narrow band of memory
//! around it, and keeps its own neighbour arrays in that order. Each
//! application is one parallel pass over the vertices, reading one buffer and
//! writing the other; every vertex sums its neighbours in a fixed order, so the
//! result is bit-identical for any number of threads.
//!
//! Degenerate triangles are found in the same pass: each facet is owned by its
//! lowest vertex, and each block of vertices first tests the facets it owns
//! (one flat loop over a contiguous slice; their corners are neighbours, so
//! the block's reads are in cache afterwards). The pass assumes no facet is
//! degenerate; when some are, the few vertices on the edges they invalidate
//! are recomputed from the same input buffer, which gives exactly the result
//! of a pass that knew beforehand.
//! Collapsed facets (a repeated vertex) are degenerate in every step; the
//! edges that only they hold are left out of the neighbour arrays once.
//!
//! Long runs go through [`wavefront`], which makes several applications in one
//! sweep over memory with the same arithmetic.

use std::ops::Range;

use glam::DVec3;
use rayon::prelude::*;
use surface_core::Mesh;

mod kernel;
mod lanes;
mod wavefront;

#[cfg(target_arch = "x86_64")]
use kernel::Avx2;
pub(crate) use kernel::MAX_VERTICES;
use kernel::{Kernel, Portable, below, slot, twice_area_squared, vertex};
pub(crate) use lanes::P4;
use lanes::{Ring, Values, Whole};
pub(crate) use wavefront::Limits;

/// Vertices per parallel task.
const CHUNK: usize = 8192;

/// Degrees below which [`Factor`] holds the quotient.
const SMALL_DEGREE: usize = 16;

/// A step factor with its quotients by the small degrees worked out once per
/// application: the kernel looks them up instead of dividing, same bits.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Factor {
    value: f64,
    /// `value / d` at index `d`.
    by_degree: [f64; SMALL_DEGREE],
}

impl Factor {
    pub(crate) fn new(value: f64) -> Self {
        Self {
            value,
            by_degree: std::array::from_fn(|d| value / d as f64),
        }
    }

    /// `value / degree`.
    #[inline(always)]
    fn over(&self, degree: usize) -> f64 {
        match self.by_degree.get(degree) {
            Some(&q) => q,
            None => self.value / degree as f64,
        }
    }
}

/// The uniform-Laplacian arrays of a mesh in locality order, with the pins.
#[derive(Clone, Debug)]
pub(crate) struct Uniform {
    /// New index → original vertex index (a permutation).
    order: Vec<u32>,
    /// Original vertex index → new index (the inverse of `order`).
    rank: Vec<u32>,
    /// Row starts of `neighbours`, `order.len() + 1` entries.
    offsets: Vec<u32>,
    /// Distinct neighbours of each vertex, as slots of new indices
    /// ([`slot`]), ascending, except across edges held by collapsed facets
    /// alone.
    neighbours: Vec<u32>,
    /// Whether each vertex (new index) moves.
    moving: Vec<bool>,
    /// Row starts of `owned`, `order.len() + 1` entries.
    owned_offsets: Vec<u32>,
    /// For each vertex, the non-collapsed facets it owns (it is their lowest
    /// corner), as `[owner, b, c]` (slots of new indices) in winding order.
    owned: Vec<[u32; 3]>,
    /// Original facet index of each entry of `owned`.
    owned_origin: Vec<u32>,
    /// Collapsed facets (original indices, ascending): degenerate in every step.
    collapsed: Vec<u32>,
    /// The tiles of the neighbour rows, for sweeps.
    tiles: wavefront::Tiles,
}

/// The facets owned by a run of vertices, while [`Uniform::new`] builds.
struct OwnedPiece {
    /// Facets owned by each vertex of the run.
    counts: Vec<u32>,
    /// Their entries of [`Uniform::owned`], vertex after vertex.
    owned: Vec<[u32; 3]>,
    /// Their original indices.
    origin: Vec<u32>,
}

/// Breadth-first order over the neighbour graph, each component from its
/// lowest vertex.
fn breadth_first_order(mesh: &Mesh) -> Vec<u32> {
    let graph = mesh.connectivity().vertex_neighbours();
    let n = graph.rows();
    let mut seen = vec![false; n];
    let mut order = Vec::with_capacity(n);
    for seed in 0..n {
        if seen[seed] {
            continue;
        }
        seen[seed] = true;
        let mut head = order.len();
        order.push(seed as u32);
        while head < order.len() {
            let v = order[head] as usize;
            // The rows are read in an order unrelated to their place in
            // memory: ask for the one a few vertices ahead in the queue.
            if let Some(&ahead) = order.get(head + 8) {
                prefetch_row(graph, ahead);
            }
            head += 1;
            for &w in graph.row(v) {
                if !seen[w as usize] {
                    seen[w as usize] = true;
                    order.push(w);
                }
            }
        }
    }
    order
}

impl Uniform {
    /// Builds the arrays; `pinned[v]` (original indices) keeps `v` in place.
    pub(crate) fn new(mesh: &Mesh, pinned: &[bool]) -> Self {
        let n = mesh.positions().len();
        let order = breadth_first_order(mesh);
        let mut rank = vec![0u32; n];
        for (new, &old) in order.iter().enumerate() {
            rank[old as usize] = new as u32;
        }
        let graph = mesh.connectivity().vertex_neighbours();
        let mut offsets: Vec<u32> = Vec::with_capacity(n + 1);
        offsets.push(0);
        for &old in &order {
            let last = *offsets.last().expect("starts with 0");
            offsets.push(last + graph.row_len(old as usize) as u32);
        }
        let mut neighbours = vec![0u32; graph.values().len()];
        {
            let mut pieces = Vec::with_capacity(n.div_ceil(CHUNK));
            let mut rest: &mut [u32] = &mut neighbours;
            for start in (0..n).step_by(CHUNK) {
                let end = (start + CHUNK).min(n);
                let (head, tail) = rest.split_at_mut((offsets[end] - offsets[start]) as usize);
                pieces.push((start, end, head));
                rest = tail;
            }
            pieces.into_par_iter().for_each(|(start, end, out)| {
                let mut at = 0;
                let olds = &order[start..end];
                for (k, &old) in olds.iter().enumerate() {
                    if let Some(&ahead) = olds.get(k + PREFETCH) {
                        prefetch_row(graph, ahead);
                    }
                    let row = &mut out[at..at + graph.row_len(old as usize)];
                    for (s, &j) in row.iter_mut().zip(graph.row(old as usize)) {
                        *s = slot(rank[j as usize]);
                    }
                    row.sort_unstable();
                    at += row.len();
                }
            });
        }
        // The facets in new indices; those with a repeated corner apart.
        let ranked: Vec<[u32; 3]> = mesh
            .facets()
            .par_iter()
            .map(|f| f.map(|v| rank[v as usize]))
            .collect();
        let is_collapsed = |r: &[u32; 3]| r[0] == r[1] || r[1] == r[2] || r[0] == r[2];
        let collapsed: Vec<u32> = ranked
            .par_iter()
            .enumerate()
            .filter(|(_, r)| is_collapsed(r))
            .map(|(k, _)| k as u32)
            .collect();
        // The edges that only collapsed facets hold leave the rows once.
        let lone = Self::edges_within(mesh, &collapsed, &rank);
        if !lone.is_empty() {
            let mut kept = Vec::with_capacity(neighbours.len());
            let mut starts = Vec::with_capacity(n + 1);
            starts.push(0u32);
            for i in 0..n {
                for &j in &neighbours[offsets[i] as usize..offsets[i + 1] as usize] {
                    let w = vertex(j) as u32;
                    let key = ((i as u32).min(w), (i as u32).max(w));
                    if lone.binary_search(&key).is_err() {
                        kept.push(j);
                    }
                }
                starts.push(kept.len() as u32);
            }
            (offsets, neighbours) = (starts, kept);
        }
        let moving: Vec<bool> = (0..n)
            .map(|i| !pinned[order[i] as usize] && offsets[i + 1] > offsets[i])
            .collect();
        // Each vertex owns the facets of which it is the lowest corner, in
        // ascending facet order, with its other two corners (in its row) in
        // winding order.
        let facets_of = mesh.connectivity().vertex_facets();
        let pieces: Vec<OwnedPiece> = order
            .par_chunks(CHUNK)
            .enumerate()
            .map(|(c, olds)| {
                let mut piece = OwnedPiece {
                    counts: Vec::with_capacity(olds.len()),
                    owned: Vec::with_capacity(2 * olds.len()),
                    origin: Vec::with_capacity(2 * olds.len()),
                };
                for (k, &old) in olds.iter().enumerate() {
                    // Two steps of random reads: the facet rows, then the facets.
                    if let Some(&far) = olds.get(k + 2 * PREFETCH) {
                        prefetch_row(facets_of, far);
                    }
                    if let Some(&near) = olds.get(k + PREFETCH) {
                        for &f in facets_of.row(near as usize) {
                            prefetch(&ranked[f as usize]);
                        }
                    }
                    let i = (c * CHUNK + k) as u32;
                    let before = piece.owned.len();
                    for &f in facets_of.row(old as usize) {
                        let r = ranked[f as usize];
                        if is_collapsed(&r) || r[0].min(r[1]).min(r[2]) != i {
                            continue;
                        }
                        let at = r.iter().position(|&v| v == i).expect("the owner is a corner");
                        piece.owned.push([i, r[(at + 1) % 3], r[(at + 2) % 3]].map(slot));
                        piece.origin.push(f);
                    }
                    piece.counts.push((piece.owned.len() - before) as u32);
                }
                piece
            })
            .collect();
        let mut owned_offsets = Vec::with_capacity(n + 1);
        owned_offsets.push(0u32);
        let total = pieces.iter().map(|p| p.owned.len()).sum();
        let (mut owned, mut owned_origin) = (Vec::with_capacity(total), Vec::with_capacity(total));
        for piece in pieces {
            for c in piece.counts {
                let last = *owned_offsets.last().expect("starts with 0");
                owned_offsets.push(last + c);
            }
            owned.extend_from_slice(&piece.owned);
            owned_origin.extend_from_slice(&piece.origin);
        }
        let tiles = wavefront::Tiles::new(&offsets, &neighbours);
        let built = Self {
            order,
            rank,
            offsets,
            neighbours,
            moving,
            owned_offsets,
            owned,
            owned_origin,
            collapsed,
            tiles,
        };
        debug_assert_eq!(built.validate(), Ok(()));
        built
    }

    /// The edges (new indices, `lo < hi`, sorted) all of whose facets are in
    /// `facets` (original indices, ascending).
    fn edges_within(mesh: &Mesh, facets: &[u32], rank: &[u32]) -> Vec<(u32, u32)> {
        let c = mesh.connectivity();
        let mut edges = Vec::new();
        for &f in facets {
            for s in 0..3 {
                let Some(e) = c.halfedge_edge(3 * f as usize + s) else {
                    continue;
                };
                let all = c
                    .edge_halfedges()
                    .row(e as usize)
                    .iter()
                    .all(|&h| facets.binary_search(&(h / 3)).is_ok());
                if all {
                    let [a, b] = c.edges()[e as usize].map(|v| rank[v as usize]);
                    edges.push((a.min(b), a.max(b)));
                }
            }
        }
        edges.sort_unstable();
        edges.dedup();
        edges
    }

    /// Vertices that do not move (pinned or without neighbours).
    pub(crate) fn pinned_count(&self) -> usize {
        self.moving.iter().filter(|&&m| !m).count()
    }

    /// Copies `positions` into `ordered` in the engine's order; returns
    /// whether they are all finite.
    pub(crate) fn gather(&self, positions: &[DVec3], ordered: &mut [P4]) -> bool {
        ordered
            .par_chunks_mut(CHUNK)
            .zip(self.order.par_chunks(CHUNK))
            .map(|(out, order)| {
                let mut finite = true;
                for (k, (o, &v)) in out.iter_mut().zip(order).enumerate() {
                    if let Some(&ahead) = order.get(k + PREFETCH) {
                        prefetch(&positions[ahead as usize]);
                    }
                    let p = positions[v as usize];
                    finite &= p.is_finite();
                    *o = P4::from(p);
                }
                finite
            })
            .reduce(|| true, |a, b| a && b)
    }

    /// Two buffers of engine-order positions, written once so that their
    /// pages are mapped.
    pub(crate) fn buffers(&self) -> [Vec<P4>; 2] {
        let n = self.order.len();
        [(); 2].map(|()| {
            let mut b = Vec::with_capacity(n);
            b.par_extend((0..n).into_par_iter().map(|_| P4::ZERO));
            b
        })
    }

    /// Writes engine-order positions back in the original order.
    pub(crate) fn scatter(&self, ordered: &[P4], positions: &mut [DVec3]) {
        positions
            .par_chunks_mut(CHUNK)
            .zip(self.rank.par_chunks(CHUNK))
            .for_each(|(out, rank)| {
                for (k, (p, &r)) in out.iter_mut().zip(rank).enumerate() {
                    if let Some(&ahead) = rank.get(k + PREFETCH) {
                        prefetch(&ordered[ahead as usize]);
                    }
                    *p = ordered[r as usize].into();
                }
            });
    }

    /// The edges (new indices, `lo < hi`) all of whose facets are degenerate,
    /// sorted, and a per-vertex flag for their endpoints.
    fn invalid_edges(&self, mesh: &Mesh, degenerate: &[u32]) -> (Vec<(u32, u32)>, Vec<bool>) {
        let invalid = Self::edges_within(mesh, degenerate, &self.rank);
        let mut affected = vec![false; self.order.len()];
        for &(a, b) in &invalid {
            affected[a as usize] = true;
            affected[b as usize] = true;
        }
        (invalid, affected)
    }

    /// One application `next = cur + factor · ΔV` over the moving vertices,
    /// leaving out the edges whose facets are all degenerate at `cur` (doubled
    /// area below `twice_min_area`). Returns those facets (original indices,
    /// ascending).
    pub(crate) fn step(
        &self,
        mesh: &Mesh,
        cur: &[P4],
        next: &mut [P4],
        factor: f64,
        twice_min_area: f64,
    ) -> Vec<u32> {
        let limit = twice_min_area * twice_min_area;
        let n = self.order.len();
        assert!(
            cur.len() == n && next.len() == n,
            "buffers of one position per vertex"
        );
        let src = Whole(cur);
        let scale = Factor::new(factor);
        let found: Vec<Vec<u32>> = next
            .par_chunks_mut(CHUNK)
            .enumerate()
            .map(|(k, out)| {
                #[cfg(target_arch = "x86_64")]
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: the CPU has AVX2, just checked; the chunk's
                    // vertices are vertices and `cur` covers them (checked above).
                    return unsafe { self.step_chunk_avx2(k * CHUNK, out, src, &scale, limit) };
                }
                // SAFETY: as above.
                unsafe { self.step_chunk::<Portable>(k * CHUNK, out, src, &scale, limit) }
            })
            .collect();
        let mut degenerate: Vec<u32> = found
            .into_iter()
            .flatten()
            .map(|at| self.owned_origin[at as usize])
            .collect();
        if degenerate.is_empty() {
            // The edges of collapsed facets alone are out of the rows already.
            return self.collapsed.clone();
        }
        degenerate.extend_from_slice(&self.collapsed);
        degenerate.sort_unstable();
        let (invalid, affected) = self.invalid_edges(mesh, &degenerate);
        for (i, &hit) in affected.iter().enumerate() {
            if hit && self.moving[i] {
                next[i] = self.without(i, cur, &scale, &invalid);
            }
        }
        degenerate
    }

    /// One chunk of [`Uniform::step`]: the new positions of vertices
    /// `start .. start + out.len()` into `out`, and the facets they own that
    /// are degenerate at `src` (indices into `owned`).
    ///
    /// # Safety
    /// The chunk's vertices are vertices and `src` covers them all.
    #[inline(always)]
    unsafe fn step_chunk<K: Kernel>(
        &self,
        start: usize,
        out: &mut [P4],
        src: Whole<'_>,
        scale: &Factor,
        limit: f64,
    ) -> Vec<u32> {
        let mut degenerate = Vec::new();
        // SAFETY (all three): the caller's promise.
        if unsafe { self.run_degenerate::<K>(start..start + out.len(), src, limit) } {
            for i in start..start + out.len() {
                unsafe { self.owned_degenerate(i, src, limit, |at| degenerate.push(at as u32)) };
            }
        }
        // SAFETY: as above; `out` holds the chunk's vertices from `start` on.
        unsafe { K::updates(self, start..start + out.len(), src, scale, out, |i| i - start) };
        degenerate
    }

    /// [`Uniform::step_chunk`] with the [`Avx2`] kernels (the same bits).
    ///
    /// # Safety
    /// The CPU has AVX2, and `step_chunk`'s own condition.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn step_chunk_avx2(
        &self,
        start: usize,
        out: &mut [P4],
        src: Whole<'_>,
        scale: &Factor,
        limit: f64,
    ) -> Vec<u32> {
        // SAFETY: the caller's promise.
        unsafe { self.step_chunk::<Avx2>(start, out, src, scale, limit) }
    }

    /// The facets collapsed to an edge or a point: degenerate in every step.
    pub(crate) fn collapsed(&self) -> &[u32] {
        &self.collapsed
    }

    /// Calls `found` with the index (into `owned`) of each facet owned by
    /// vertex `i` whose doubled area squared is below `limit` (or NaN) at
    /// `src`. Its corners are neighbours of `i`, so their positions are in
    /// cache.
    ///
    /// # Safety
    /// `i` is a vertex and `src.covers()` is at least the vertex count.
    #[inline(always)]
    unsafe fn owned_degenerate(&self, i: usize, src: impl Values, limit: f64, mut found: impl FnMut(usize)) {
        // SAFETY: `i + 1 < owned_offsets.len()`, the offsets delimit `owned`
        // and its corners are vertices, all by construction in `new` (and
        // checked by `validate` in debug builds); `src` covers them.
        unsafe {
            let p = src.at(slot(i as u32));
            let (from, to) = (
                *self.owned_offsets.get_unchecked(i) as usize,
                *self.owned_offsets.get_unchecked(i + 1) as usize,
            );
            for k in from..to {
                let [_, a, b] = *self.owned.get_unchecked(k);
                if below(twice_area_squared(p, src.at(a), src.at(b)), limit) {
                    found(k);
                }
            }
        }
    }

    /// Whether a facet owned by one of `vertices` is degenerate at `src`:
    /// [`Uniform::owned_degenerate`] over a run of vertices, as one flat loop.
    ///
    /// # Safety
    /// `vertices.end` is at most the vertex count and `src.covers()` at least;
    /// with [`Avx2`], the CPU has AVX2.
    #[inline(always)]
    unsafe fn run_degenerate<K: Kernel>(&self, vertices: Range<usize>, src: impl Values, limit: f64) -> bool {
        // SAFETY: as in `owned_degenerate`, for every vertex of the run.
        unsafe {
            let from = *self.owned_offsets.get_unchecked(vertices.start) as usize;
            let to = *self.owned_offsets.get_unchecked(vertices.end) as usize;
            K::any_degenerate(self.owned.get_unchecked(from..to), src, limit)
        }
    }

    /// The new positions of a run of vertices at `src`: vertex `i`'s goes to
    /// `dst[index(i)]`.
    ///
    /// # Safety
    /// `vertices.end` is at most the vertex count, `src` covers them all and
    /// `index(i) < dst.len()` for each; with [`Avx2`], the CPU has AVX2.
    #[inline(always)]
    unsafe fn updates<K: Kernel>(
        &self,
        vertices: Range<usize>,
        src: impl Values,
        factor: &Factor,
        dst: &mut [P4],
        index: impl Fn(usize) -> usize,
    ) {
        debug_assert!(vertices.end <= self.order.len() && src.covers() >= vertices.end);
        // SAFETY: `vertices.end < offsets.len()`, the offsets delimit
        // `neighbours`, which holds slots of vertices, all by construction in
        // `new` (and checked by `validate` in debug builds); `src` covers
        // them. A moving vertex has a neighbour. The caller vouches for
        // `index`.
        unsafe {
            let mut from = *self.offsets.get_unchecked(vertices.start) as usize;
            for i in vertices {
                let to = *self.offsets.get_unchecked(i + 1) as usize;
                let p = src.at(slot(i as u32));
                let new = if *self.moving.get_unchecked(i) {
                    K::update(
                        p,
                        self.neighbours.get_unchecked(from..to),
                        src,
                        factor.over(to - from),
                    )
                } else {
                    p
                };
                let at = index(i);
                debug_assert!(at < dst.len());
                *dst.get_unchecked_mut(at) = new;
                from = to;
            }
        }
    }

    /// Checks the invariants of the arrays that the unchecked reads of
    /// [`Uniform::update`] rely on, and the others documented on the fields.
    pub(crate) fn validate(&self) -> Result<(), String> {
        let n = self.order.len();
        let rows_ok = |offsets: &[u32], len: usize| {
            offsets.len() == n + 1
                && offsets[0] == 0
                && offsets.windows(2).all(|w| w[0] <= w[1])
                && offsets[n] as usize == len
        };
        if !rows_ok(&self.offsets, self.neighbours.len()) || !rows_ok(&self.owned_offsets, self.owned.len()) {
            return Err("row offsets do not delimit their arrays".into());
        }
        if self.rank.len() != n
            || self
                .order
                .iter()
                .enumerate()
                .any(|(i, &o)| self.rank[o as usize] as usize != i)
        {
            return Err("order and rank are not inverse permutations".into());
        }
        for i in 0..n {
            let row = &self.neighbours[self.offsets[i] as usize..self.offsets[i + 1] as usize];
            if row.windows(2).any(|w| w[0] >= w[1])
                || row
                    .iter()
                    .any(|&j| j % 4 != 0 || vertex(j) >= n || vertex(j) == i)
            {
                return Err(format!(
                    "vertex {i}: its neighbours are not distinct vertices in ascending order"
                ));
            }
            let owned = &self.owned[self.owned_offsets[i] as usize..self.owned_offsets[i + 1] as usize];
            if owned.iter().any(|&[o, a, b]| {
                o != slot(i as u32)
                    || [a, b]
                        .iter()
                        .any(|&c| vertex(c) <= i || row.binary_search(&c).is_err())
            }) {
                return Err(format!(
                    "vertex {i}: a facet it owns has a corner that is not a higher neighbour"
                ));
            }
        }
        if self.moving.len() != n || self.owned_origin.len() != self.owned.len() {
            return Err("per-vertex or per-facet arrays have the wrong length".into());
        }
        self.tiles.validate(&self.offsets, &self.neighbours)
    }

    /// Vertex `i`'s new position with the `invalid` edges left out.
    fn without(&self, i: usize, cur: &[P4], factor: &Factor, invalid: &[(u32, u32)]) -> P4 {
        let p = cur[i];
        let row = &self.neighbours[self.offsets[i] as usize..self.offsets[i + 1] as usize];
        let kept: Vec<u32> = row
            .iter()
            .copied()
            .filter(|&j| {
                let j = vertex(j) as u32;
                invalid
                    .binary_search(&((i as u32).min(j), (i as u32).max(j)))
                    .is_err()
            })
            .collect();
        if kept.is_empty() {
            return p;
        }
        // `update`'s kernel: with no edge left out, the same bits.
        // SAFETY: the row holds slots of vertices, which `cur` covers.
        unsafe { Portable::update(p, &kept, Whole(cur), factor.over(kept.len())) }
    }
}

/// How far ahead the permutations ask for the positions they will read: they
/// are random reads, each a cache miss.
const PREFETCH: usize = 16;

/// Asks the cache for the start of row `v` of `graph`.
#[inline(always)]
fn prefetch_row(graph: &surface_core::Csr, v: u32) {
    if let Some(first) = graph.row(v as usize).first() {
        prefetch(first);
    }
}

/// Asks the cache for the line holding `x`.
#[inline(always)]
fn prefetch<T>(x: &T) {
    // SAFETY: SSE is part of the x86_64 baseline, and a prefetch has no
    // effect but on the cache.
    #[cfg(target_arch = "x86_64")]
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(std::ptr::from_ref(x).cast());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = x;
}
