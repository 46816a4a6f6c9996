//! Several uniform-Laplacian applications in one sweep over memory: time
//! skewing (Wonnacott, "Using time skewing to eliminate idle time due to
//! memory bandwidth and network limitations", IPDPS 2000) over the vertices in
//! breadth-first order, with overlapped tiles for the threads (Krishnamoorthy
//! et al., "Effective automatic parallelization of stencil computations",
//! PLDI 2007).
//!
//! The vertices are cut into tiles of [`TILE`] consecutive indices. In the
//! breadth-first order a vertex's neighbours lie within [`Tiles::lag`] tiles
//! of its own, so application `k` of a block can process tile `u` as soon as
//! application `k − 1` has processed tile `u + lag`. A sweep therefore runs
//! all `K` applications of a block together, application `k` trailing `k · lag`
//! tiles behind the first, and the values in flight (a window of about
//! `K · lag` tiles) stay in the core's cache: memory sees one read of the
//! block's input and one write of its output instead of `K` of each.
//!
//! Each thread owns a contiguous run of tiles and, to stay independent of the
//! others, also computes the early applications on the tiles around it that
//! its later applications read (its halo). Every value is computed by the
//! same expression from the same inputs as in a plain application, so the
//! result is bit-identical to `K` plain applications, for any thread count.
//!
//! The sweep assumes that no facet is degenerate. Each facet is tested at
//! every application: inside its owner's update (also in halos, where it
//! costs nothing more and finds only what the owning thread finds too), or
//! in the fallback loop by the thread that owns its owner vertex. If one is
//! found, the sweep gives up and the caller redoes the block one plain
//! application at a time, which handles degenerate facets exactly.

use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use surface_core::DegenerateRule;

#[cfg(target_arch = "x86_64")]
use super::Avx2;
use glam::DVec3;

use super::{Factor, Kernel, P4, Portable, Ring, Run, Scatter, Sink, Uniform, Values, Whole, Window, vertex};

mod bound;

/// Vertices per tile.
pub(super) const TILE: usize = 128;

/// The most applications in one sweep.
const MAX_BLOCK: usize = 64;

/// When sweeps pay off.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Limits {
    /// Bytes allowed for a thread's two ring buffers of values in flight.
    pub(crate) ring_bytes: usize,
    /// Meshes whose values and neighbour arrays fit in this many bytes are
    /// cached anyway: plain applications are as fast and parallelise better.
    pub(crate) cached_bytes: usize,
    /// The largest share of halo work accepted, as extra tiles per owned tile.
    pub(crate) max_halo: f64,
}

impl Limits {
    /// For caches of 2–4 MiB per core: half of it for the values in flight,
    /// the rest for the neighbour arrays. Below 768 KiB (about 8.5k
    /// vertices, at some 90 bytes each) the mesh stays in cache and plain
    /// applications are as fast; above it sweeps win, though the mesh is
    /// cached either way, by fewer parallel dispatches (the measurements are
    /// in `docs/benchmarks.md`, engine design figures).
    pub(crate) const DEFAULT: Self = Self {
        ring_bytes: 1 << 20,
        cached_bytes: 768 << 10,
        max_halo: 0.25,
    };
}

/// The tile structure of a [`Uniform`].
#[derive(Clone, Debug)]
pub(super) struct Tiles {
    /// For each tile, the lowest tile holding a neighbour of one of its
    /// vertices, or the tile itself.
    lo: Vec<u32>,
    /// For each tile, the highest tile holding a neighbour of one of its
    /// vertices, or the tile itself.
    hi: Vec<u32>,
    /// The largest distance, in tiles, from a tile to a neighbour's tile
    /// (at least 1).
    lag: usize,
}

impl Tiles {
    /// Reads the tile bounds off the neighbour rows (slots).
    pub(super) fn new(offsets: &[u32], neighbours: &[u32]) -> Self {
        let n = offsets.len() - 1;
        let (lo, hi): (Vec<u32>, Vec<u32>) = (0..n.div_ceil(TILE))
            .into_par_iter()
            .map(|t| {
                let rows = (t * TILE..((t + 1) * TILE).min(n))
                    .map(|i| &neighbours[offsets[i] as usize..offsets[i + 1] as usize]);
                bounds(t, rows)
            })
            .unzip();
        Self::from_bounds(lo, hi)
    }

    /// The tiles with the given bounds, those [`bounds`] gives for each.
    pub(super) fn from_bounds(lo: Vec<u32>, hi: Vec<u32>) -> Self {
        let lag = lo
            .iter()
            .zip(&hi)
            .enumerate()
            .map(|(t, (&l, &h))| (t - l as usize).max(h as usize - t))
            .max()
            .unwrap_or(0)
            .max(1);
        Self { lo, hi, lag }
    }

    fn count(&self) -> usize {
        self.lo.len()
    }

    /// Checks the bounds against the rows they were read from.
    pub(super) fn validate(&self, offsets: &[u32], neighbours: &[u32]) -> Result<(), String> {
        let again = Self::new(offsets, neighbours);
        if (&again.lo, &again.hi, again.lag) == (&self.lo, &self.hi, self.lag) {
            Ok(())
        } else {
            Err("tile bounds do not match the neighbour rows".into())
        }
    }

    /// Tiles written by each application of a block of `k` for a thread
    /// owning `own`: the last application writes `own`, each earlier one the
    /// tiles the next one reads.
    fn ranges(&self, own: Range<usize>, k: usize) -> Vec<Range<usize>> {
        let mut ranges = vec![own; k];
        for a in (0..k.saturating_sub(1)).rev() {
            ranges[a] = self.grow(ranges[a + 1].clone());
        }
        ranges
    }

    /// The tiles that `tiles` reads, with `tiles` themselves.
    fn grow(&self, tiles: Range<usize>) -> Range<usize> {
        let lo = self.lo[tiles.clone()]
            .iter()
            .min()
            .map_or(tiles.start, |&l| l as usize);
        let hi = self.hi[tiles.clone()]
            .iter()
            .max()
            .map_or(tiles.end, |&h| h as usize + 1);
        lo.min(tiles.start)..hi.max(tiles.end)
    }

    /// For a ring of `len` vertices (a multiple of [`TILE`]): the first
    /// vertex of the period that holds the lowest neighbour of `tile`'s
    /// vertices, and whether that period holds the highest too (else the
    /// next one does: a tile's neighbours span at most `2 · lag + 1` tiles,
    /// fewer than a ring's [`Tiles::ring_len`]).
    fn period(&self, tile: usize, len: usize) -> (usize, bool) {
        let start = self.lo[tile] as usize * TILE / len * len;
        let hi = (self.hi[tile] as usize + 1) * TILE;
        (start, hi <= start + len)
    }

    /// Ring-buffer length (vertices) for blocks of `k`: `k · lag + 1` tiles.
    ///
    /// Application `a` processes tile `t − a · lag` at step `t`, the
    /// applications in order. Application `c + 1` reads tile `w` of the ring
    /// that application `c` writes for the tiles within `lag` of `w`, the
    /// last time at step `w + (c + 2) · lag`, after application 0 has written
    /// tile `w + (c + 2) · lag` to the even ring at that step (the odd ring's
    /// first writer, application 1, trails it). So the ring holds
    /// `(c + 2) · lag + 1` tiles, most for the last application that writes
    /// a ring, `c = k − 2`. (The sweep tests fail with one tile fewer.)
    fn ring_len(&self, k: usize) -> usize {
        (k * self.lag + 1) * TILE
    }
}

/// The lowest and the highest tile holding a neighbour of one of the
/// vertices of `tile`, whose rows (slots) are given, or the tile itself.
pub(super) fn bounds<'a>(tile: usize, rows: impl Iterator<Item = &'a [u32]>) -> (u32, u32) {
    let (mut lo, mut hi) = (tile as u32, tile as u32);
    for row in rows {
        if let (Some(&first), Some(&last)) = (row.iter().min(), row.iter().max()) {
            lo = lo.min((vertex(first) / TILE) as u32);
            hi = hi.max((vertex(last) / TILE) as u32);
        }
    }
    (lo, hi)
}

/// Each thread's two ring buffers.
pub(crate) type Rings = Vec<[Vec<P4>; 2]>;

/// How the applications of a run are grouped.
#[derive(Clone, Debug)]
pub(crate) struct Plan {
    /// Applications per block (1: plain applications, no sweep).
    pub(crate) block: usize,
    /// The tiles each thread owns (contiguous, in order, covering all).
    parts: Vec<Range<usize>>,
    /// Each thread's two ring buffers, of [`Tiles::ring_len`]`(block)`
    /// positions.
    rings: Rings,
}

impl Plan {
    /// Its ring buffers, for the next plan to reuse.
    pub(crate) fn into_rings(self) -> Rings {
        self.rings
    }
}

/// Where a sweep writes its result.
#[derive(Debug)]
pub(crate) enum Target<'a> {
    /// In engine order.
    Engine(&'a mut [P4]),
    /// Straight into the caller's positions, in their order: the last
    /// application of a run then needs no copy back.
    Caller(&'a mut [DVec3]),
}

/// Where one thread of a sweep writes its result.
enum Out<'a> {
    /// The engine-order positions of its tiles.
    Engine(&'a mut [P4]),
    /// The caller's positions.
    Caller(Scatter<'a>),
}

/// What one thread of a sweep owns.
struct Share<'a> {
    /// Its tiles.
    own: Range<usize>,
    /// The output positions of its tiles.
    out: Out<'a>,
    /// Its ring buffers, at least [`Tiles::ring_len`]`(k)` long for a block
    /// of `k`.
    rings: &'a mut [Vec<P4>; 2],
}

impl Uniform {
    /// The grouping for `applications` applications on `threads` threads,
    /// with the ring buffers of `spare` if they have the length it needs,
    /// so that a run does not allocate and map them again.
    pub(crate) fn plan(&self, applications: usize, threads: usize, limits: Limits, spare: Rings) -> Plan {
        let tiles = &self.tiles;
        let n = self.order.len();
        let bytes = n * (2 * size_of::<P4>() + 1) + self.neighbours.len() * 4 + self.owned.len() * 12;
        let t = tiles.count();
        let plain = |spare| Plan {
            block: 1,
            parts: Vec::new(),
            rings: spare,
        };
        if bytes <= limits.cached_bytes || applications < 2 || t == 0 {
            return plain(spare);
        }
        let threads = threads.clamp(1, t);
        let parts: Vec<Range<usize>> = (0..threads)
            .map(|p| t * p / threads..t * (p + 1) / threads)
            .collect();
        // The tiles each part's first application writes, for the block
        // length under consideration.
        let mut first = parts.clone();
        let mut block = 1;
        while block < applications.min(MAX_BLOCK) {
            let k = block + 1;
            first = first.into_iter().map(|r| tiles.grow(r)).collect();
            let work: usize = first.iter().map(ExactSizeIterator::len).sum();
            let ring = tiles.ring_len(k) * size_of::<P4>() * 2 <= limits.ring_bytes;
            if !ring || (work - t) as f64 > limits.max_halo * t as f64 {
                break;
            }
            block = k;
        }
        if block < 2 {
            return plain(spare);
        }
        let ring = tiles.ring_len(block);
        // The ring bound, stated on `Tiles::ring_fits`: each tile's
        // neighbours within `lag` tiles and its neighbour span inside the
        // ring, so that no read of a sweep overtakes a write or wraps onto
        // another vertex. Checked here once per plan, O(tiles), in release
        // builds too; if it fails, plain applications rather than a sweep.
        if !tiles.ring_fits(block, ring) {
            return plain(spare);
        }
        let fits = spare.len() == parts.len() && spare.iter().flatten().all(|r| r.len() == ring);
        let rings = if fits {
            spare
        } else {
            parts
                .iter()
                .map(|_| [vec![P4::ZERO; ring], vec![P4::ZERO; ring]])
                .collect()
        };
        Plan { block, parts, rings }
    }

    /// Applies `factors` (one per application) to `input`, writing the result
    /// to `output`, when no facet is degenerate on the way. Returns `false`
    /// (and `output` holds nothing useful: the caller's positions, if they
    /// are the target, are partly overwritten) when some facet is.
    ///
    /// # Panics
    /// If `plan` is for plain applications, or `factors` has fewer than two
    /// or more than `plan.block` entries.
    pub(crate) fn sweep(
        &self,
        plan: &mut Plan,
        input: &[P4],
        output: Target<'_>,
        factors: &[f64],
        rule: DegenerateRule,
    ) -> bool {
        assert!(
            plan.block >= 2 && (2..=plan.block).contains(&factors.len()),
            "a sweep makes 2 to `block` applications"
        );
        let n = self.order.len();
        let limit = rule.twice_area() * rule.twice_area();
        let mut pieces = Vec::with_capacity(plan.parts.len());
        match output {
            Target::Engine(output) => {
                let mut rest = output;
                for (own, rings) in plan.parts.iter().zip(&mut plan.rings) {
                    let len = (own.end * TILE).min(n) - own.start * TILE;
                    let (head, tail) = rest.split_at_mut(len);
                    pieces.push(Share {
                        own: own.clone(),
                        out: Out::Engine(head),
                        rings,
                    });
                    rest = tail;
                }
            }
            Target::Caller(positions) => {
                // SAFETY: `order` is a permutation of the vertices (checked by
                // `validate` in debug builds), and each part writes the
                // vertices of its own tiles alone, which are disjoint.
                let scatter = unsafe { Scatter::new(positions, &self.order) };
                for (own, rings) in plan.parts.iter().zip(&mut plan.rings) {
                    pieces.push(Share {
                        own: own.clone(),
                        out: Out::Caller(scatter),
                        rings,
                    });
                }
            }
        }
        let failed = AtomicBool::new(false);
        pieces
            .into_par_iter()
            .map(|share| {
                #[cfg(target_arch = "x86_64")]
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: the CPU has AVX2, just checked; `share` was built above.
                    return unsafe { self.sweep_part_avx2(input, share, factors, limit, &failed) };
                }
                // SAFETY: `share` was built above; portable kernels need no CPU feature.
                unsafe { self.sweep_part::<Portable>(input, share, factors, limit, &failed) }
            })
            .collect::<Vec<bool>>()
            .into_iter()
            .all(|ok| ok)
    }

    /// [`Uniform::sweep_part`] with the [`Avx2`] kernels (the same bits).
    ///
    /// # Safety
    /// The CPU has AVX2, and `share` is as [`Uniform::sweep_part`] asks.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn sweep_part_avx2(
        &self,
        input: &[P4],
        share: Share<'_>,
        factors: &[f64],
        limit: f64,
        failed: &AtomicBool,
    ) -> bool {
        // SAFETY: AVX2 and `share` as this function's `# Safety` section (AVX2
        // checked by `is_x86_feature_detected!` in `sweep`).
        unsafe { self.sweep_part::<Avx2>(input, share, factors, limit, failed) }
    }

    /// One thread's share of [`Uniform::sweep`].
    ///
    /// # Safety
    /// `share` is one `sweep` built: an engine `out` holds the vertices of
    /// `share.own`'s tiles from `own.start * TILE` on (unchecked here); with
    /// [`Avx2`], the CPU has AVX2.
    #[inline(always)]
    unsafe fn sweep_part<K: Kernel>(
        &self,
        input: &[P4],
        share: Share<'_>,
        factors: &[f64],
        limit: f64,
        failed: &AtomicBool,
    ) -> bool {
        let Share { own, mut out, rings } = share;
        let n = self.order.len();
        let k = factors.len();
        let scales: Vec<Factor> = factors.iter().map(|&f| Factor::new(f)).collect();
        let lag = self.tiles.lag;
        let ranges = self.tiles.ranges(own.clone(), k);
        let ring = rings[0].len();
        assert!(
            ring % TILE == 0 && ring >= self.tiles.ring_len(k) && rings[1].len() == ring,
            "rings long enough for the block"
        );
        assert_eq!(input.len(), n, "one position per vertex");
        let base = own.start * TILE;
        let (first, last) = (ranges[0].start, ranges[0].end + (k - 1) * lag);
        for time in first..last {
            // Another thread met a degenerate facet: the block is redone.
            if failed.load(Ordering::Relaxed) {
                return false;
            }
            for (a, range) in ranges.iter().enumerate() {
                let Some(tile) = time.checked_sub(a * lag) else {
                    break;
                };
                if !range.contains(&tile) {
                    continue;
                }
                let vertices = tile * TILE..((tile + 1) * TILE).min(n);
                // Each fallback facet is tested once, by its owner's thread.
                let test = own.contains(&tile);
                let factor = &scales[a];
                let [even, odd] = &mut *rings;
                let last = a + 1 == k;
                let (src, dst): (Option<&[P4]>, &mut [P4]) = match (a == 0, a % 2) {
                    (true, _) => (None, even),
                    (false, 1) => (Some(even), odd),
                    _ => (Some(odd), even),
                };
                // The last application writes the thread's own tiles, the
                // others their ring. A tile whose neighbours lie in one period
                // of the ring reads it without the wrap; the others straddle two.
                // SAFETY: the tile's vertices are vertices; `input` covers them
                // all (asserted above); `period`, from the bounds built in `new`
                // (`Tiles::validate`, debug builds), puts the neighbours in the
                // `Window`'s period or the `Ring`'s two (the rings are asserted
                // `ring_len` long above). The last application's tiles are the
                // thread's own, which `out` holds from `base` on (`sweep_part`'s
                // `# Safety`), or the caller's positions, all.
                let ok = unsafe {
                    let (v, f) = (vertices, factor);
                    macro_rules! into {
                        ($src:expr) => {
                            match (last, &mut out) {
                                (false, _) => {
                                    // The tile lies in one period of the ring.
                                    let base = tile * TILE / ring * ring;
                                    self.tile::<K>(v, $src, f, limit, test, Run::new(dst, base))
                                }
                                (true, Out::Engine(o)) => {
                                    self.tile::<K>(v, $src, f, limit, test, Run::new(o, base))
                                }
                                (true, Out::Caller(c)) => self.tile::<K>(v, $src, f, limit, test, *c),
                            }
                        };
                    }
                    match src {
                        None => into!(Whole(input)),
                        Some(r) => match self.tiles.period(tile, r.len()) {
                            (start, true) => into!(Window::new(r, start)),
                            (start, false) => into!(Ring::new(r, start)),
                        },
                    }
                };
                if !ok {
                    failed.store(true, Ordering::Relaxed);
                    return false;
                }
            }
        }
        true
    }

    /// One application on the vertices of a tile: writes their new positions
    /// to `dst`, testing their fused facets and, if
    /// `test`, their fallback facets against `limit`. Returns `false` if one
    /// is degenerate.
    ///
    /// # Safety
    /// `vertices` are vertices, `src` covers them and their neighbours and
    /// `dst` was made for them; with [`Avx2`], the CPU has AVX2.
    #[inline(always)]
    unsafe fn tile<K: Kernel>(
        &self,
        vertices: Range<usize>,
        src: impl Values,
        factor: &Factor,
        limit: f64,
        test: bool,
        dst: impl Sink,
    ) -> bool {
        // SAFETY: `run_degenerate` and `updates` ask for what this function's
        // `# Safety` section states: vertices, `src`, `dst`, and AVX2.
        unsafe {
            if test && self.run_degenerate::<K>(vertices.clone(), src, limit) {
                return false;
            }
            !K::updates(self, vertices, src, factor, limit, dst)
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec3;
    use surface_core::Mesh;
    use surface_testkit::{Rng, uv_sphere};

    use super::*;

    /// A noisy UV sphere of about 19k vertices (150 tiles) and its positions
    /// in engine order.
    fn sphere(pinned_every: usize) -> (Mesh, Uniform, Vec<P4>) {
        let mesh = uv_sphere(120, 160);
        let n = mesh.positions().len();
        let pinned: Vec<bool> = (0..n)
            .map(|v| pinned_every > 0 && v % pinned_every == 0)
            .collect();
        let u = Uniform::new(&mesh, &pinned);
        assert_eq!(u.validate(), Ok(()));
        let mut rng = Rng::new(7);
        let noisy: Vec<DVec3> = mesh
            .positions()
            .iter()
            .map(|&p| p + 0.01 * rng.direction())
            .collect();
        let mut cur = vec![P4::ZERO; n];
        assert!(u.gather(&noisy, &mut cur));
        (mesh, u, cur)
    }

    fn plain(mesh: &Mesh, u: &Uniform, start: &[P4], factors: &[f64]) -> Vec<P4> {
        let (mut cur, mut next) = (start.to_vec(), vec![P4::ZERO; start.len()]);
        for &f in factors {
            assert!(
                u.step(mesh, &cur, &mut next, f, DegenerateRule::new(0.5e-20, 1.0))
                    .is_empty()
            );
            std::mem::swap(&mut cur, &mut next);
        }
        cur
    }

    const EVERYWHERE: Limits = Limits {
        ring_bytes: usize::MAX,
        cached_bytes: 0,
        max_halo: f64::INFINITY,
    };

    #[test]
    fn a_sweep_equals_plain_applications_bit_for_bit() {
        for pinned_every in [0, 5] {
            let (mesh, u, start) = sphere(pinned_every);
            assert!(u.tiles.lag >= 2, "the test needs neighbours beyond the next tile");
            for threads in [1, 2, 3, 8] {
                for k in [2, 3, 7] {
                    let factors: Vec<f64> = (0..k).map(|a| if a % 2 == 0 { 0.5 } else { -0.53 }).collect();
                    let mut plan = u.plan(k, threads, EVERYWHERE, Vec::new());
                    assert_eq!(plan.block, k);
                    let mut out = vec![P4::ZERO; start.len()];
                    assert!(u.sweep(
                        &mut plan,
                        &start,
                        Target::Engine(&mut out),
                        &factors,
                        DegenerateRule::new(0.5e-20, 1.0)
                    ));
                    let expected = plain(&mesh, &u, &start, &factors);
                    assert!(out == expected, "{threads} threads, {k} applications");
                    // Into the caller's order: the same values, permuted.
                    let mut positions = vec![DVec3::NAN; start.len()];
                    assert!(u.sweep(
                        &mut plan,
                        &start,
                        Target::Caller(&mut positions),
                        &factors,
                        DegenerateRule::new(0.5e-20, 1.0)
                    ));
                    assert!(
                        (0..start.len()).all(|i| positions[u.order[i] as usize] == DVec3::from(expected[i])),
                        "{threads} threads, {k} applications, caller's order"
                    );
                }
            }
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx2_plain_step_gives_the_scalar_bits() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("skipped: no AVX2 (the AVX2 plain step is not compared with the scalar one)");
            return;
        }
        for pinned_every in [0, 5] {
            let (_, u, start) = sphere(pinned_every);
            let n = start.len();
            let (mut scalar, mut avx2) = (vec![P4::ZERO; n], vec![P4::ZERO; n]);
            let src = Whole(&start);
            let scale = Factor::new(-0.53);
            // SAFETY: vertices `0..n` are vertices and `start` covers them; the
            // CPU has AVX2 (checked above).
            let (a, b) = unsafe {
                (
                    u.step_chunk::<Portable>(0, &mut scalar, src, &scale, 1e-20),
                    u.step_chunk_avx2(0, &mut avx2, src, &scale, 1e-20),
                )
            };
            assert_eq!(a, b);
            assert!(
                scalar
                    .iter()
                    .zip(&avx2)
                    .all(|(x, y)| x.0.map(f64::to_bits) == y.0.map(f64::to_bits))
            );
            assert_ne!(scalar, start, "the step moved something");
        }
    }

    #[test]
    fn a_sweep_gives_up_on_a_degenerate_facet() {
        let (_, u, start) = sphere(0);
        // Flatten one facet: its owner moves onto the midpoint of the others.
        let fused = |i: usize| u.flags[i] & 1 != 0;
        let fallback = |i: usize| u.owned_offsets[i] < u.owned_offsets[i + 1];
        for in_update in [true, false] {
            let Some(owner) =
                (start.len() / 2..start.len()).find(|&i| if in_update { fused(i) } else { fallback(i) })
            else {
                assert!(!in_update, "most facets are fused");
                continue;
            };
            let [a, b] = if in_update {
                let row = u.offsets[owner] as usize;
                [u.neighbours[row], u.neighbours[row + 1]].map(vertex)
            } else {
                let [_, a, b] = u.owned[u.owned_offsets[owner] as usize];
                [a, b].map(vertex)
            };
            let mut flat = start.clone();
            flat[owner] = (start[a] + start[b]) * 0.5;
            let mut plan = u.plan(4, 2, EVERYWHERE, Vec::new());
            let mut out = vec![P4::ZERO; start.len()];
            assert!(!u.sweep(
                &mut plan,
                &flat,
                Target::Engine(&mut out),
                &[0.5, -0.53, 0.5, -0.53],
                DegenerateRule::new(0.5e-12, 1.0)
            ));
            assert!(u.sweep(
                &mut plan,
                &start,
                Target::Engine(&mut out),
                &[0.5, -0.53, 0.5, -0.53],
                DegenerateRule::new(0.5e-12, 1.0)
            ));
        }
    }

    #[test]
    fn plans_respect_the_limits() {
        let (_, u, _) = sphere(0);
        let cached = Limits {
            cached_bytes: usize::MAX,
            ..EVERYWHERE
        };
        assert_eq!(
            u.plan(10, 2, cached, Vec::new()).block,
            1,
            "a cached mesh: no sweep"
        );
        assert_eq!(u.plan(1, 2, EVERYWHERE, Vec::new()).block, 1);
        let bytes = |k: usize| u.tiles.ring_len(k) * size_of::<P4>() * 2;
        let tight = Limits {
            ring_bytes: bytes(3),
            ..EVERYWHERE
        };
        let block = u.plan(20, 2, tight, Vec::new()).block;
        assert!(block >= 3 && bytes(block) <= bytes(3) && bytes(block + 1) > bytes(3));
    }
}
