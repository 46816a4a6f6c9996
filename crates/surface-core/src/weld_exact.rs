//! The exact weld's two parallel passes, over any source of corners: facets
//! in memory, or the records of a binary STL file read in place
//! ([`stl::read_welded_binary`](crate::stl::read_welded_binary)), so that a
//! load never holds the file's facets and the pool at once.
//!
//! 1. [`first_equal_corner`]: every corner is hashed and scattered with its
//!    key into buckets by the hash's top bits (a stable counting sort, in
//!    parallel over fixed chunks); each bucket is then resolved in corner
//!    order with a small open-addressing table, from memory it owns.
//! 2. [`number_vertices`]: vertices are numbered in order of first
//!    appearance, each chunk's new vertices taking a contiguous range.
//!
//! Both passes read the corners chunk by chunk, so a source that reads a
//! file reads it three times (to hash, to scatter, to fetch the first
//! corners' positions), each time in parallel and sequentially within a
//! chunk. A source that fails to read (an I/O error) makes the weld return
//! `None`; nothing is left half-initialised.

use std::ops::Range;

use glam::{DVec3, Vec3};
use rayon::prelude::*;

use crate::par::DisjointWriter;

/// Corners per chunk of the parallel passes.
pub(crate) const CHUNK: usize = 1 << 16;
const BUCKET_BITS: u32 = 10;

/// A per-corner welding key: bitwise coordinates with −0.0 mapped to +0.0.
pub(crate) trait Key: Copy + Eq + Send + Sync {
    fn hash(self) -> u64;
}

impl Key for [u32; 3] {
    fn hash(self) -> u64 {
        let lo = u64::from(self[0]) | (u64::from(self[1]) << 32);
        mix(mix(lo) ^ u64::from(self[2]))
    }
}

impl Key for [u64; 3] {
    fn hash(self) -> u64 {
        mix(mix(mix(self[0]) ^ self[1]) ^ self[2])
    }
}

/// A 64-bit finaliser (from the SplitMix64 generator): every input bit affects
/// every output bit.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The key of an `f32` corner.
pub(crate) fn key32(v: Vec3) -> [u32; 3] {
    // Adding +0.0 maps −0.0 to +0.0 and leaves every other value alone.
    (v + Vec3::ZERO).to_array().map(f32::to_bits)
}

/// The key of an `f64` corner.
pub(crate) fn key64(v: DVec3) -> [u64; 3] {
    (v + DVec3::ZERO).to_array().map(f64::to_bits)
}

/// Where a weld reads its corners (corner `3 f + k` is corner `k` of facet
/// `f`), a chunk at a time, from any thread.
pub(crate) trait Corners: Sync {
    /// The key type of the corners' coordinates.
    type Key: Key;
    /// The number of corners.
    fn len(&self) -> usize;
    /// Calls `f(c, key, position)` for every corner `c` of `range`, in
    /// order; `false` (having called `f` for none or some) when the corners
    /// could not be read.
    fn visit(&self, range: Range<usize>, f: impl FnMut(usize, Self::Key, DVec3)) -> bool;
}

/// Facets with `f32` corners, in memory.
pub(crate) struct F32Corners<'a>(pub &'a [[Vec3; 3]]);

impl Corners for F32Corners<'_> {
    type Key = [u32; 3];
    fn len(&self) -> usize {
        self.0.len() * 3
    }
    fn visit(&self, range: Range<usize>, mut f: impl FnMut(usize, [u32; 3], DVec3)) -> bool {
        for_each_corner(self.0, range, |c, &v| f(c, key32(v), v.as_dvec3()));
        true
    }
}

/// Facets with `f64` corners, in memory.
pub(crate) struct F64Corners<'a>(pub &'a [crate::Facet]);

impl Corners for F64Corners<'_> {
    type Key = [u64; 3];
    fn len(&self) -> usize {
        self.0.len() * 3
    }
    fn visit(&self, range: Range<usize>, mut f: impl FnMut(usize, [u64; 3], DVec3)) -> bool {
        let facets = &self.0[range.start / 3..range.end.div_ceil(3)];
        let first = range.start / 3;
        for (i, facet) in facets.iter().enumerate() {
            for (k, &v) in facet.vertices.iter().enumerate() {
                let c = 3 * (first + i) + k;
                if range.contains(&c) {
                    f(c, key64(v), v);
                }
            }
        }
        true
    }
}

/// Calls `f(c, corner)` for the corners `range` of `facets`, in order,
/// facet by facet (no division per corner).
#[inline(always)]
fn for_each_corner<T>(facets: &[[T; 3]], range: Range<usize>, mut f: impl FnMut(usize, &T)) {
    let first = range.start / 3;
    for (i, facet) in facets[first..range.end.div_ceil(3)].iter().enumerate() {
        for (k, v) in facet.iter().enumerate() {
            let c = 3 * (first + i) + k;
            if range.contains(&c) {
                f(c, v);
            }
        }
    }
}

fn chunk_range(k: usize, n: usize) -> Range<usize> {
    k * CHUNK..((k + 1) * CHUNK).min(n)
}

/// For each corner, the first corner with an equal key (itself if none
/// precedes it); `None` when the source failed to read.
///
/// Corners are scattered with their keys into buckets (a stable counting
/// sort by the hash's top bits, in parallel over fixed chunks), so that each
/// bucket is resolved from memory it owns, in cache, rather than by random
/// reads of the facets.
pub(crate) fn first_equal_corner<C: Corners>(corners: &C) -> Option<Vec<u32>> {
    let n = corners.len();
    let buckets = 1usize << BUCKET_BITS;
    let bucket_of = |h: u64| (h >> (64 - BUCKET_BITS)) as usize;
    let chunks = n.div_ceil(CHUNK);
    // Per-chunk histograms.
    let counted: Option<Vec<Vec<u32>>> = (0..chunks)
        .into_par_iter()
        .map(|k| {
            let mut counts = vec![0u32; buckets];
            let read = corners.visit(chunk_range(k, n), |_, key, _| counts[bucket_of(key.hash())] += 1);
            read.then_some(counts)
        })
        .collect();
    let counts = counted?;
    // Bucket starts, and for each chunk the slots where its run of each
    // bucket begins and ends (chunks in order within a bucket: the scatter
    // is stable).
    let mut start = vec![0u32; buckets + 1];
    let mut runs: Vec<Vec<(u32, u32)>> = vec![vec![(0, 0); buckets]; chunks];
    let mut running = 0u32;
    for b in 0..buckets {
        start[b] = running;
        for (k, counts) in counts.iter().enumerate() {
            runs[k][b] = (running, running + counts[b]);
            running += counts[b];
        }
    }
    start[buckets] = running;
    drop(counts);
    let mut sorted: Vec<(C::Key, u32)> = Vec::with_capacity(n);
    let complete = {
        let writer = DisjointWriter::new(&mut sorted.spare_capacity_mut()[..n]);
        runs.into_par_iter().enumerate().all(|(k, mut runs)| {
            let mut fits = true;
            let read = corners.visit(chunk_range(k, n), |c, key, _| {
                let (slot, end) = &mut runs[bucket_of(key.hash())];
                // A source that read other corners than it counted would
                // overrun its runs: the corner is dropped and the weld fails.
                if *slot < *end {
                    // SAFETY: the writer's `# Safety` contract (disjoint
                    // indices): chunk k writes only the slots of its own
                    // runs, `slot < end`, which tile 0..n across chunks and
                    // buckets.
                    unsafe { writer.write(*slot as usize, (key, c as u32)) };
                    *slot += 1;
                } else {
                    fits = false;
                }
            });
            read && fits && runs.iter().all(|&(slot, end)| slot == end)
        })
    };
    if !complete {
        return None;
    }
    // SAFETY: every run was filled to its end above, and the runs tile 0..n,
    // so every slot of 0..n was written exactly once.
    unsafe { sorted.set_len(n) };
    // Resolve each bucket in corner order.
    let mut first: Vec<u32> = Vec::with_capacity(n);
    {
        let writer = DisjointWriter::new(&mut first.spare_capacity_mut()[..n]);
        (0..buckets).into_par_iter().for_each(|b| {
            let members = &sorted[start[b] as usize..start[b + 1] as usize];
            let size = (members.len() * 2).next_power_of_two().max(4);
            let mask = size - 1;
            // Slots hold a member's local index + 1; 0 is empty.
            let mut table = vec![0u32; size];
            for (local, &(k, c)) in members.iter().enumerate() {
                let mut i = (k.hash() as usize) & mask;
                let f = loop {
                    let t = table[i];
                    if t == 0 {
                        table[i] = local as u32 + 1;
                        break c;
                    }
                    let (other, first) = members[t as usize - 1];
                    if other == k {
                        break first;
                    }
                    i = (i + 1) & mask;
                };
                // SAFETY: the writer's `# Safety` contract (disjoint indices):
                // each corner is in exactly one bucket, once.
                unsafe { writer.write(c as usize, f) };
            }
        });
    }
    // SAFETY: every corner 0..n was written exactly once above.
    unsafe { first.set_len(n) };
    Some(first)
}

/// Marks, in [`number_vertices`]' reuse of `first`, an entry that holds a
/// vertex number rather than a corner index (corners and vertices are below
/// 2³¹ by the pool's size limit).
const NUMBERED: u32 = 1 << 31;

/// The positions and facets of the pool that `first` describes: vertices
/// numbered in order of first appearance, in parallel over fixed chunks
/// (each chunk's new vertices take a contiguous range of numbers). `first`
/// is consumed: its entries for first corners become their vertex numbers.
/// `None` when the source failed to read.
pub(crate) fn number_vertices<C: Corners>(
    corners: &C,
    mut first: Vec<u32>,
) -> Option<(Vec<DVec3>, Vec<[u32; 3]>)> {
    let n = first.len();
    let chunks = n.div_ceil(CHUNK);
    let news: Vec<usize> = (0..chunks)
        .into_par_iter()
        .map(|k| chunk_range(k, n).filter(|&c| first[c] as usize == c).count())
        .collect();
    let total: usize = news.iter().sum();
    let mut positions = vec![DVec3::ZERO; total];
    let read = {
        // Split both outputs by chunk: chunk k owns its corners and its
        // range of new vertex numbers.
        let mut pos_rest: &mut [DVec3] = &mut positions;
        let mut first_rest: &mut [u32] = &mut first;
        let mut pieces = Vec::with_capacity(chunks);
        let mut base = 0usize;
        for (k, &count) in news.iter().enumerate() {
            let (p, pr) = pos_rest.split_at_mut(count);
            let (v, vr) = first_rest.split_at_mut(chunk_range(k, n).len());
            pieces.push((k, base, p, v));
            pos_rest = pr;
            first_rest = vr;
            base += count;
        }
        pieces.into_par_iter().all(|(k, base, pos, first)| {
            let range = chunk_range(k, n);
            let offset = range.start;
            // The chunk's first corners become vertices base, base + 1, ...
            let mut next = 0;
            for (i, slot) in first.iter_mut().enumerate() {
                if *slot as usize == offset + i {
                    *slot = (base + next) as u32 | NUMBERED;
                    next += 1;
                }
            }
            let mut next = 0;
            corners.visit(range, |c, _, p| {
                if first[c - offset] & NUMBERED != 0 {
                    pos[next] = p;
                    next += 1;
                }
            }) && next == pos.len()
        })
    };
    if !read {
        return None;
    }
    // A corner that repeats an earlier one takes its number.
    let number = |c: usize| {
        let f = first[c];
        if f & NUMBERED != 0 { f } else { first[f as usize] }
    };
    let facets = (0..n / 3)
        .into_par_iter()
        .with_min_len(CHUNK)
        .map(|k| [3 * k, 3 * k + 1, 3 * k + 2].map(|c| number(c) & !NUMBERED))
        .collect();
    Some((positions, facets))
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::{AtomicUsize, Ordering};

    use super::*;

    /// Corners of a grid of facets that share vertices, spread over several
    /// chunks, which fail to read on visit number `fail_at` or, from visit
    /// `shift_at` on, read other coordinates than before.
    struct Flaky {
        facets: Vec<[Vec3; 3]>,
        visits: AtomicUsize,
        fail_at: usize,
        shift_at: usize,
    }

    impl Corners for Flaky {
        type Key = [u32; 3];
        fn len(&self) -> usize {
            self.facets.len() * 3
        }
        fn visit(&self, range: Range<usize>, mut f: impl FnMut(usize, [u32; 3], DVec3)) -> bool {
            let visit = self.visits.fetch_add(1, Ordering::SeqCst);
            if visit == self.fail_at {
                return false;
            }
            let shift = if visit >= self.shift_at { 1.0 } else { 0.0 };
            for c in range {
                let v = self.facets[c / 3][c % 3] + Vec3::splat(shift * (c % 7) as f32);
                f(c, key32(v), v.as_dvec3());
            }
            true
        }
    }

    fn grid(n: usize) -> Vec<[Vec3; 3]> {
        let p = |i: usize, j: usize| Vec3::new(i as f32, j as f32, 0.0);
        (0..n * n)
            .map(|k| {
                let (i, j) = (k % n, k / n);
                [p(i, j), p(i + 1, j), p(i, j + 1)]
            })
            .collect()
    }

    fn weld(source: &impl Corners) -> Option<(Vec<DVec3>, Vec<[u32; 3]>)> {
        number_vertices(source, first_equal_corner(source)?)
    }

    #[test]
    fn a_source_that_fails_anywhere_fails_the_weld() {
        // 3 × 160² corners: two chunks and a part.
        let facets = grid(160);
        let chunks = (facets.len() * 3).div_ceil(CHUNK);
        assert_eq!(chunks, 2);
        let reference = weld(&F32Corners(&facets)).unwrap();
        let flaky = |fail_at, shift_at| Flaky {
            facets: facets.clone(),
            visits: AtomicUsize::new(0),
            fail_at,
            shift_at,
        };
        assert_eq!(weld(&flaky(usize::MAX, usize::MAX)), Some(reference));
        // Three passes of `chunks` visits each: a failure in any of them.
        for fail_at in 0..3 * chunks {
            assert_eq!(weld(&flaky(fail_at, usize::MAX)), None, "visit {fail_at}");
        }
        // Other keys in the scatter than in the histogram, or other
        // positions at the end: the runs do not fill, or differ.
        assert_eq!(weld(&flaky(usize::MAX, chunks)), None);
    }

    #[test]
    fn first_corners_become_numbered_vertices_in_order() {
        let facets = grid(3);
        let (positions, indices) = weld(&F32Corners(&facets)).unwrap();
        let corners: Vec<Vec3> = facets.iter().flatten().copied().collect();
        // Each vertex is numbered at its first corner, in order.
        let mut seen = Vec::new();
        for (c, &v) in indices.iter().flatten().enumerate() {
            if v as usize == seen.len() {
                seen.push(corners[c]);
            }
            assert_eq!(positions[v as usize], corners[c].as_dvec3());
        }
        assert_eq!(seen.len(), positions.len());
        assert_eq!(positions.len(), 15);
    }
}
