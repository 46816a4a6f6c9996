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
//! Degenerate triangles are found in the same pass: each facet is owned by
//! its lowest vertex, which tests it inside its own update from the
//! differences `p − V_j` it has just computed (its row starts with the
//! facet's other corners; see [`build`]); the few it cannot take that way
//! are tested by each block of vertices in one flat loop over a contiguous
//! slice. The pass assumes no facet is degenerate; when some are, the few
//! vertices on the edges they invalidate are recomputed from the same input
//! buffer, which gives exactly the result of a pass that knew beforehand.
//! Collapsed facets (a repeated vertex) are degenerate in every step; the
//! edges that only they hold are left out of the neighbour arrays once.
//!
//! Long runs go through [`wavefront`], which makes several applications in one
//! sweep over memory with the same arithmetic.

use std::ops::Range;

use glam::DVec3;
use rayon::prelude::*;
use surface_core::par::prefetch;
use surface_core::{DegenerateRule, Mesh};

mod build;
mod kernel;
mod lanes;
mod run;
mod volume;
mod wavefront;

#[cfg(target_arch = "x86_64")]
use kernel::Avx2;
pub(crate) use kernel::MAX_VERTICES;
use kernel::{Fused, Kernel, Portable, below, slot, twice_area_squared, vertex};
use lanes::{P4, Ring, Run, Scatter, Sink, Values, Whole, Window};
pub(crate) use run::Work;
pub(crate) use wavefront::Limits;

/// Vertices per parallel task.
const CHUNK: usize = 8192;

/// The bit of [`Uniform::flags`] telling that a vertex moves.
const MOVES: u8 = 4;

/// The bit of [`Uniform::flags`] telling that a vertex moves and has six
/// neighbours, the most common degree: its update takes a path without the
/// row length.
const SIX: u8 = 8;

/// The bit of [`Uniform::flags`] telling that the facet of fused bit 0 is
/// taken against its winding (`FLIPPED << 1` for bit 1): the volume needs it.
const FLIPPED: u8 = 16;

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
    /// ([`slot`]): first the other corners of the facets it tests in its
    /// update (its [`Fused`] bits), then the rest in ascending order; except
    /// across edges held by collapsed facets alone.
    neighbours: Vec<u32>,
    /// Per vertex: its [`Fused`] bits (bit 0 needs two entries in its row,
    /// bit 1 also bit 0 and three entries), [`MOVES`] if it moves (it
    /// has a neighbour and is not pinned), [`SIX`] if it also has six
    /// neighbours, and [`FLIPPED`] bits for fused facets taken against their
    /// winding. A vertex that does not move tests nothing in its update.
    flags: Vec<u8>,
    /// Per vertex: the original index of the facet of each of its fused bits
    /// (meaningless where the bit is clear).
    fused_origin: Vec<[u32; 2]>,
    /// Row starts of `owned`, `order.len() + 1` entries.
    owned_offsets: Vec<u32>,
    /// For each vertex, the other non-collapsed facets it owns (it is their
    /// lowest corner), as `[owner, b, c]` (slots of new indices) in winding
    /// order: its fallback list, tested apart from its update.
    owned: Vec<[u32; 3]>,
    /// Original facet index of each entry of `owned`.
    owned_origin: Vec<u32>,
    /// Collapsed facets (original indices, ascending): degenerate in every step.
    collapsed: Vec<u32>,
    /// The mesh's facet count: each facet is fused, in `owned` or collapsed,
    /// exactly once.
    facet_count: usize,
    /// The tiles of the neighbour rows, for sweeps.
    tiles: wavefront::Tiles,
}

impl Uniform {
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

    /// The number of vertices.
    pub(crate) fn vertex_count(&self) -> usize {
        self.order.len()
    }

    /// Vertices that do not move (pinned or without neighbours).
    pub(crate) fn pinned_count(&self) -> usize {
        self.flags.iter().filter(|&&f| f & MOVES == 0).count()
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
    pub(crate) fn scatter(
        &self,
        ordered: &[P4],
        positions: &mut [DVec3],
        map: impl Fn(DVec3) -> DVec3 + Sync,
    ) {
        positions
            .par_chunks_mut(CHUNK)
            .zip(self.rank.par_chunks(CHUNK))
            .for_each(|(out, rank)| {
                for (k, (p, &r)) in out.iter_mut().zip(rank).enumerate() {
                    if let Some(&ahead) = rank.get(k + PREFETCH) {
                        prefetch(&ordered[ahead as usize]);
                    }
                    *p = map(ordered[r as usize].into());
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
    /// leaving out the edges whose facets are all degenerate at `cur` by
    /// `rule`. Returns those facets (original indices,
    /// ascending).
    pub(crate) fn step(
        &self,
        mesh: &Mesh,
        cur: &[P4],
        next: &mut [P4],
        factor: f64,
        rule: DegenerateRule,
    ) -> Vec<u32> {
        let limit = rule.twice_area() * rule.twice_area();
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
                // SAFETY: the chunk's vertices are below `n`, which `cur`
                // (asserted above) covers; the portable kernels need no CPU
                // feature (`step_chunk`'s `# Safety` section).
                unsafe { self.step_chunk::<Portable>(k * CHUNK, out, src, &scale, limit) }
            })
            .collect();
        let mut degenerate: Vec<u32> = found.into_iter().flatten().collect();
        if degenerate.is_empty() {
            // The edges of collapsed facets alone are out of the rows already.
            return self.collapsed.clone();
        }
        degenerate.extend_from_slice(&self.collapsed);
        degenerate.sort_unstable();
        let (invalid, affected) = self.invalid_edges(mesh, &degenerate);
        for (i, &hit) in affected.iter().enumerate() {
            if hit && self.moves(i) {
                next[i] = self.without(i, cur, &scale, &invalid);
            }
        }
        degenerate
    }

    /// One chunk of [`Uniform::step`]: the new positions of vertices
    /// `start .. start + out.len()` into `out`, and the facets they own that
    /// are degenerate at `src` (original indices).
    ///
    /// # Safety
    /// The chunk's vertices are vertices, `src` covers every vertex (the
    /// facets a vertex owns reach past the chunk) and, with [`Avx2`], the
    /// CPU has AVX2.
    #[inline(always)]
    unsafe fn step_chunk<K: Kernel>(
        &self,
        start: usize,
        out: &mut [P4],
        src: Whole<'_>,
        scale: &Factor,
        limit: f64,
    ) -> Vec<u32> {
        let vertices = start..start + out.len();
        // SAFETY: `vertices` and `src` as this function's `# Safety` section
        // states (AVX2 too, for `Avx2`), and `Run::new(out, start)` is made
        // for `start .. start + out.len()`, exactly `vertices`.
        let fused = unsafe { K::updates(self, vertices.clone(), src, scale, limit, Run::new(out, start)) };
        let mut degenerate = Vec::new();
        // SAFETY: `vertices.end` is a vertex count at most, `src` covers
        // every vertex (this function's `# Safety` section).
        if fused || unsafe { self.run_degenerate::<K>(vertices.clone(), src, limit) } {
            for i in vertices {
                // SAFETY: `i` is a vertex and `src` covers every vertex, as
                // this function's `# Safety` section states.
                unsafe { self.owned_degenerate(i, src, limit, |f| degenerate.push(f)) };
            }
        }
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
        // SAFETY: AVX2 is this function's `# Safety` section (`step` checks
        // it with `is_x86_feature_detected!`), the rest passed on unchanged.
        unsafe { self.step_chunk::<Avx2>(start, out, src, scale, limit) }
    }

    /// The facets collapsed to an edge or a point: degenerate in every step.
    pub(crate) fn collapsed(&self) -> &[u32] {
        &self.collapsed
    }

    /// Calls `found` with the original index of each facet owned by vertex
    /// `i` (fused or in its fallback list) whose doubled area squared is
    /// below `limit` (or NaN) at `src`. Its corners are neighbours of `i`, so
    /// their positions are in cache.
    ///
    /// # Safety
    /// `i` is a vertex and `src.covers()` is at least the vertex count.
    #[inline(always)]
    unsafe fn owned_degenerate(&self, i: usize, src: impl Values, limit: f64, mut found: impl FnMut(u32)) {
        // SAFETY: `i + 1 < owned_offsets.len()`, the offsets delimit `owned`
        // and its corners are vertices, and the fused bits have their corners
        // in the row, all by construction in `new` (and checked by `validate`
        // in debug builds); `src` covers them.
        unsafe {
            let p = src.at(slot(i as u32));
            let fused = Fused::from(*self.flags.get_unchecked(i) & 3);
            let row = *self.offsets.get_unchecked(i) as usize;
            for bit in 0..2 {
                if fused & (1 << bit) != 0 {
                    let [b, c] =
                        [row + bit, row + bit + 1].map(|k| src.at(*self.neighbours.get_unchecked(k)));
                    if below(twice_area_squared(p, b, c), limit) {
                        found(self.fused_origin.get_unchecked(i)[bit]);
                    }
                }
            }
            let (from, to) = (
                *self.owned_offsets.get_unchecked(i) as usize,
                *self.owned_offsets.get_unchecked(i + 1) as usize,
            );
            for k in from..to {
                let [_, a, b] = *self.owned.get_unchecked(k);
                if below(twice_area_squared(p, src.at(a), src.at(b)), limit) {
                    found(*self.owned_origin.get_unchecked(k));
                }
            }
        }
    }

    /// Whether vertex `i` moves.
    fn moves(&self, i: usize) -> bool {
        self.flags[i] & MOVES != 0
    }

    /// Whether a facet in the fallback list of one of `vertices` is
    /// degenerate at `src`, as one flat loop.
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

    /// The new positions of a run of vertices at `src`, written to `dst`. Returns whether one of their fused facets has a
    /// doubled area squared below `limit`, or NaN, at `src`.
    ///
    /// # Safety
    /// `vertices.end` is at most the vertex count, `src` covers them all and
    /// their neighbours (the rows, by `Uniform::new`, hold vertices) and
    /// `dst` was made for them; with [`Avx2`], the CPU has AVX2.
    #[inline(always)]
    unsafe fn updates<K: Kernel>(
        &self,
        vertices: Range<usize>,
        src: impl Values,
        factor: &Factor,
        limit: f64,
        mut dst: impl Sink,
    ) -> bool {
        debug_assert!(vertices.end <= self.order.len() && src.covers() >= vertices.end);
        let mut bad: Fused = 0;
        // SAFETY: `vertices.end < offsets.len()`, the offsets delimit
        // `neighbours`, which holds slots of vertices, and a vertex's fused
        // bits fit its row, all by construction in `new` (and checked by
        // `validate` in debug builds); `src` covers them. A moving vertex has
        // a neighbour. The caller vouches for `dst`.
        unsafe {
            let mut from = *self.offsets.get_unchecked(vertices.start) as usize;
            let q6 = factor.over(6);
            for i in vertices {
                let p = src.at(slot(i as u32));
                let flags = *self.flags.get_unchecked(i);
                let fused = Fused::from(flags & 3);
                let new = if flags & SIX != 0 {
                    let row = &*self
                        .neighbours
                        .get_unchecked(from..from + 6)
                        .as_ptr()
                        .cast::<[u32; 6]>();
                    from += 6;
                    let (new, found) = K::update6(p, row, src, q6, fused, limit);
                    bad |= found;
                    new
                } else {
                    let to = *self.offsets.get_unchecked(i + 1) as usize;
                    let new = if flags & MOVES != 0 {
                        let row = self.neighbours.get_unchecked(from..to);
                        let (new, found) = K::update(p, row, src, factor.over(to - from), fused, limit);
                        bad |= found;
                        new
                    } else {
                        p
                    };
                    from = to;
                    new
                };
                dst.put(i, new);
            }
        }
        bad != 0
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
        if self.flags.len() != n
            || self.fused_origin.len() != n
            || self.owned_origin.len() != self.owned.len()
        {
            return Err("per-vertex or per-facet arrays have the wrong length".into());
        }
        let mut tested: Vec<u32> = self.owned_origin.iter().chain(&self.collapsed).copied().collect();
        for i in 0..n {
            let row = &self.neighbours[self.offsets[i] as usize..self.offsets[i + 1] as usize];
            let flags = self.flags[i];
            let fused = Fused::from(flags & 3);
            let higher = |c: &u32| vertex(*c) > i;
            let mut sorted = row.to_vec();
            sorted.sort_unstable();
            if sorted.windows(2).any(|w| w[0] == w[1])
                || row
                    .iter()
                    .any(|&j| j % 4 != 0 || vertex(j) >= n || vertex(j) == i)
            {
                return Err(format!(
                    "vertex {i}: its neighbours are not distinct other vertices"
                ));
            }
            // Entries at the front of the row for each value of the bits.
            let front = [0, 2, usize::MAX, 3][fused as usize];
            if flags & !(FLIPPED << 1 | FLIPPED | SIX | MOVES | 3) != 0
                || Fused::from(flags / FLIPPED) & !fused != 0
                || (fused != 0 && flags & MOVES == 0)
                || (flags & SIX != 0) != (flags & MOVES != 0 && row.len() == 6)
                || row.len() < front
                || !row[..front].iter().all(higher)
                || !row[front..].is_sorted()
                || (flags & MOVES != 0 && row.is_empty())
            {
                return Err(format!("vertex {i}: its flags do not fit its row"));
            }
            for bit in 0..2 {
                if fused & (1 << bit) != 0 {
                    tested.push(self.fused_origin[i][bit]);
                }
            }
            let owned = &self.owned[self.owned_offsets[i] as usize..self.owned_offsets[i + 1] as usize];
            if owned.iter().any(|&[o, a, b]| {
                o != slot(i as u32) || [a, b].iter().any(|c| !higher(c) || !row.contains(c))
            }) {
                return Err(format!(
                    "vertex {i}: a facet it owns has a corner that is not a higher neighbour"
                ));
            }
        }
        tested.sort_unstable();
        if tested.len() != self.facet_count || tested.iter().enumerate().any(|(k, &f)| f as usize != k) {
            return Err("facets are not each tested exactly once".into());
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
        // SAFETY: the row holds slots of vertices, which `cur` covers; no
        // facet is tested.
        unsafe { Portable::update(p, &kept, Whole(cur), factor.over(kept.len()), 0, 0.0).0 }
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
