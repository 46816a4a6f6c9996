//! Welding: turning a facet soup into a [`VertexPool`] of shared vertices.
//!
//! **Exact welding** (the default) merges corners whose coordinates are
//! bitwise equal after mapping −0.0 to +0.0. It hashes every corner, scatters
//! the corners into buckets by hash, and resolves each bucket in parallel with
//! a small open-addressing table; every corner then points at the first corner
//! with the same key. Vertices are numbered in order of first appearance in the
//! facet list. The work is O(n), and the result does not depend on the number
//! of threads: each bucket is resolved in corner order, and buckets are fixed
//! by the hash alone.
//!
//! **Tolerance welding** ([`WeldOptions::tolerance`]) further merges vertices
//! closer than `relative × bounding-box diagonal`, transitively (single
//! linkage), over a uniform grid with cells one tolerance wide. Each cluster
//! keeps the position of its first-seen member.

use glam::{DVec3, Vec3};
use rayon::prelude::*;

use crate::Facet;
use crate::par::DisjointWriter;

/// How corners are merged into vertices; use a preset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WeldOptions {
    /// `None`: exact welding only. `Some(r)`: also merge vertices closer than
    /// `r` times the bounding-box diagonal (`r ≥ 0`, finite).
    pub relative_tolerance: Option<f64>,
}

impl WeldOptions {
    /// Bitwise-equal coordinates only (−0.0 equals +0.0).
    pub const EXACT: Self = Self {
        relative_tolerance: None,
    };

    /// Exact welding, then merging of vertices within `relative` times the
    /// bounding-box diagonal.
    #[must_use]
    pub const fn tolerance(relative: f64) -> Self {
        Self {
            relative_tolerance: Some(relative),
        }
    }
}

/// Vertices shared by facets: positions and the facet-corner → vertex map.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexPool {
    /// Vertex positions, finite, in order of first appearance in the facet list
    /// (for a pool built from indexed input, in the caller's order).
    positions: Vec<DVec3>,
    /// For each facet, its three vertex indices; each is `< positions.len()`.
    facets: Vec<[u32; 3]>,
}

/// Why a pool could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PoolError {
    /// A corner coordinate is NaN or infinite.
    #[error("facet {facet}: a coordinate is not finite")]
    NonFinite {
        /// 0-based facet index.
        facet: usize,
    },
    /// A vertex position (indexed input) is NaN or infinite.
    #[error("vertex {vertex}: a coordinate is not finite")]
    NonFiniteVertex {
        /// 0-based vertex index.
        vertex: usize,
    },
    /// An index does not name a vertex.
    #[error("facet {facet}: vertex index {index} is out of range ({vertices} vertices)")]
    IndexOutOfRange {
        /// 0-based facet index.
        facet: usize,
        /// The offending index.
        index: u32,
        /// How many vertices there are.
        vertices: usize,
    },
    /// More facets or vertices than 32-bit indices can address.
    #[error("{count} {what}: more than this library's limit (715,827,882 facets or 2^32 - 1 vertices)")]
    TooLarge {
        /// What overflowed.
        what: &'static str,
        /// How many.
        count: usize,
    },
    /// The tolerance is negative or not finite.
    #[error("weld tolerance {0} must be finite and non-negative")]
    BadTolerance(f64),
    /// New positions are not one per vertex.
    #[error("{positions} positions given for {vertices} vertices")]
    PositionCount {
        /// How many positions were given.
        positions: usize,
        /// How many vertices the pool has.
        vertices: usize,
    },
}

/// A per-corner welding key: bitwise coordinates with −0.0 mapped to +0.0.
trait Key: Copy + Eq + Send + Sync {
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

fn key32(v: Vec3) -> [u32; 3] {
    // Adding +0.0 maps −0.0 to +0.0 and leaves every other value alone.
    (v + Vec3::ZERO).to_array().map(f32::to_bits)
}

fn key64(v: DVec3) -> [u64; 3] {
    (v + DVec3::ZERO).to_array().map(f64::to_bits)
}

const BUCKET_BITS: u32 = 10;
const CHUNK: usize = 1 << 16;

/// For each corner, the first corner with an equal key (itself if none precedes it).
///
/// Corners are scattered with their keys into buckets (a stable counting sort by
/// the hash's top bits, in parallel over fixed chunks), so that each bucket is
/// resolved from memory it owns, in cache, rather than by random reads of the
/// facet array.
fn first_equal_corner<K: Key>(n: usize, key: impl Fn(usize) -> K + Sync) -> Vec<u32> {
    let buckets = 1usize << BUCKET_BITS;
    let bucket_of = |h: u64| (h >> (64 - BUCKET_BITS)) as usize;
    let chunks = n.div_ceil(CHUNK);
    let chunk_range = |k: usize| k * CHUNK..((k + 1) * CHUNK).min(n);
    // Per-chunk histograms.
    let mut partial: Vec<Vec<u32>> = (0..chunks)
        .into_par_iter()
        .map(|k| {
            let mut counts = vec![0u32; buckets];
            for c in chunk_range(k) {
                counts[bucket_of(key(c).hash())] += 1;
            }
            counts
        })
        .collect();
    // Bucket starts, and for each chunk the slot where its run of each bucket
    // begins (chunks in order within a bucket: the scatter is stable).
    let mut start = vec![0u32; buckets + 1];
    let mut running = 0u32;
    for b in 0..buckets {
        start[b] = running;
        for counts in &mut partial {
            let here = counts[b];
            counts[b] = running;
            running += here;
        }
    }
    start[buckets] = running;
    let mut sorted: Vec<(K, u32)> = Vec::with_capacity(n);
    {
        let writer = DisjointWriter::new(&mut sorted.spare_capacity_mut()[..n]);
        partial.into_par_iter().enumerate().for_each(|(k, mut cursor)| {
            for c in chunk_range(k) {
                let kc = key(c);
                let slot = &mut cursor[bucket_of(kc.hash())];
                // SAFETY: the writer's `# Safety` contract (disjoint indices):
                // each chunk owns the slots cursor[b] .. of its own runs,
                // which tile 0..n across chunks and buckets.
                unsafe { writer.write(*slot as usize, (kc, c as u32)) };
                *slot += 1;
            }
        });
    }
    // SAFETY: every slot of 0..n was written exactly once above.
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
    first
}

impl VertexPool {
    /// Welds the facets of an STL file (`f32` corners) exactly.
    ///
    /// # Errors
    /// [`PoolError::NonFinite`] or [`PoolError::TooLarge`].
    pub fn weld_f32(facets: &[[Vec3; 3]], options: &WeldOptions) -> Result<Self, PoolError> {
        check_tolerance(options)?;
        check_count("facets", facets.len())?;
        if let Some(facet) = facets.iter().position(|t| !t.iter().all(|v| v.is_finite())) {
            return Err(PoolError::NonFinite { facet });
        }
        let corner = |c: usize| facets[c / 3][c % 3];
        let first = first_equal_corner(facets.len() * 3, |c| key32(corner(c)));
        let pool = Self::from_first(&first, |c| corner(c).as_dvec3());
        pool.then_tolerance(options)
    }

    /// Welds `f64` facets exactly (bitwise-equal `f64` coordinates): FOSSIL's
    /// `adopt_facets` step.
    ///
    /// # Errors
    /// [`PoolError::NonFinite`] or [`PoolError::TooLarge`].
    pub fn weld(facets: &[Facet], options: &WeldOptions) -> Result<Self, PoolError> {
        check_tolerance(options)?;
        check_count("facets", facets.len())?;
        if let Some(facet) = facets.iter().position(|f| !f.is_finite()) {
            return Err(PoolError::NonFinite { facet });
        }
        let corner = |c: usize| facets[c / 3].vertices[c % 3];
        let first = first_equal_corner(facets.len() * 3, |c| key64(corner(c)));
        let pool = Self::from_first(&first, corner);
        pool.then_tolerance(options)
    }

    /// A pool from positions and indices as given (no welding).
    ///
    /// # Errors
    /// [`PoolError::NonFiniteVertex`], [`PoolError::IndexOutOfRange`] or
    /// [`PoolError::TooLarge`].
    pub fn from_indexed(positions: Vec<DVec3>, facets: Vec<[u32; 3]>) -> Result<Self, PoolError> {
        check_count("vertices", positions.len())?;
        check_count("facets", facets.len())?;
        if let Some(vertex) = positions.iter().position(|p| !p.is_finite()) {
            return Err(PoolError::NonFiniteVertex { vertex });
        }
        for (facet, f) in facets.iter().enumerate() {
            if let Some(&index) = f.iter().find(|&&i| i as usize >= positions.len()) {
                return Err(PoolError::IndexOutOfRange {
                    facet,
                    index,
                    vertices: positions.len(),
                });
            }
        }
        Ok(Self { positions, facets })
    }

    /// Numbers vertices in order of first appearance, in parallel over fixed
    /// chunks: each chunk's new vertices take a contiguous range of numbers.
    fn from_first(first: &[u32], position: impl Fn(usize) -> DVec3 + Sync) -> Self {
        let n = first.len();
        let chunk_range = |k: usize| k * CHUNK..((k + 1) * CHUNK).min(n);
        let chunks = n.div_ceil(CHUNK);
        let news: Vec<usize> = (0..chunks)
            .into_par_iter()
            .map(|k| chunk_range(k).filter(|&c| first[c] as usize == c).count())
            .collect();
        let total: usize = news.iter().sum();
        let mut positions = vec![DVec3::ZERO; total];
        let mut vertex_of = vec![0u32; n];
        {
            // Split both outputs by chunk: chunk k owns its corners and its
            // range of new vertex numbers.
            let mut pos_rest: &mut [DVec3] = &mut positions;
            let mut vid_rest: &mut [u32] = &mut vertex_of;
            let mut pieces = Vec::with_capacity(chunks);
            let mut base = 0usize;
            for (k, &count) in news.iter().enumerate() {
                let (p, pr) = pos_rest.split_at_mut(count);
                let (v, vr) = vid_rest.split_at_mut(chunk_range(k).len());
                pieces.push((k, base, p, v));
                pos_rest = pr;
                vid_rest = vr;
                base += count;
            }
            pieces.into_par_iter().for_each(|(k, base, pos, vid)| {
                let mut next = 0;
                for (c, slot) in chunk_range(k).zip(vid.iter_mut()) {
                    if first[c] as usize == c {
                        *slot = (base + next) as u32;
                        pos[next] = position(c);
                        next += 1;
                    }
                }
            });
        }
        // Corners that repeat an earlier one take its number (`vertex_of` is
        // set for first corners only).
        let number = |c: usize| vertex_of[first[c] as usize];
        let facets = (0..n / 3)
            .into_par_iter()
            .with_min_len(CHUNK)
            .map(|k| [number(3 * k), number(3 * k + 1), number(3 * k + 2)])
            .collect();
        let pool = Self { positions, facets };
        debug_assert_eq!(pool.validate(), Ok(()));
        pool
    }

    fn then_tolerance(self, options: &WeldOptions) -> Result<Self, PoolError> {
        match options.relative_tolerance {
            None => Ok(self),
            Some(r) => {
                let (lo, hi) = bounds(&self.positions);
                Ok(self.merge_within((hi - lo).length() * r))
            }
        }
    }

    /// Merges vertices closer than `distance` (absolute), transitively; each
    /// cluster keeps its first member's position. Returns the pool unchanged
    /// when `distance` is zero.
    #[must_use]
    pub fn merge_within(self, distance: f64) -> Self {
        if distance.is_nan() || distance <= 0.0 || self.positions.len() < 2 {
            return self;
        }
        let n = self.positions.len();
        let (lo, _) = bounds(&self.positions);
        // Cell coordinates are clamped far inside i64 so that the ±1
        // neighbour offsets cannot overflow, even for a tiny distance.
        let limit = (1i64 << 60) as f64;
        let cell = |p: DVec3| {
            ((p - lo) / distance)
                .floor()
                .clamp(DVec3::splat(-limit), DVec3::splat(limit))
                .as_i64vec3()
        };
        let mut order: Vec<u32> = (0..n as u32).collect();
        let cells: Vec<glam::I64Vec3> = self.positions.par_iter().map(|&p| cell(p)).collect();
        order.par_sort_unstable_by_key(|&v| {
            let c = cells[v as usize];
            (c.x, c.y, c.z, v)
        });
        // Union-find whose root is the smallest index of its set.
        let mut parent: Vec<u32> = (0..n as u32).collect();
        fn find(parent: &mut [u32], mut v: u32) -> u32 {
            while parent[v as usize] != v {
                let p = parent[v as usize];
                parent[v as usize] = parent[p as usize];
                v = p;
            }
            v
        }
        let range_of = |key: glam::I64Vec3| {
            let from = order.partition_point(|&v| {
                let c = cells[v as usize];
                (c.x, c.y, c.z) < (key.x, key.y, key.z)
            });
            let to = order.partition_point(|&v| {
                let c = cells[v as usize];
                (c.x, c.y, c.z) <= (key.x, key.y, key.z)
            });
            from..to
        };
        let d2 = distance * distance;
        for v in 0..n as u32 {
            let c = cells[v as usize];
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        let r = range_of(c + glam::I64Vec3::new(dx, dy, dz));
                        for &w in &order[r] {
                            if w > v
                                && self.positions[v as usize].distance_squared(self.positions[w as usize])
                                    <= d2
                            {
                                let (a, b) = (find(&mut parent, v), find(&mut parent, w));
                                let (lo, hi) = (a.min(b), a.max(b));
                                parent[hi as usize] = lo;
                            }
                        }
                    }
                }
            }
        }
        let mut new_index = vec![u32::MAX; n];
        let mut positions = Vec::new();
        // Renumber in order of first use by the facets, then isolated vertices.
        let mut visit = |v: u32, parent: &mut [u32], positions: &mut Vec<DVec3>| {
            let root = find(parent, v) as usize;
            if new_index[root] == u32::MAX {
                new_index[root] = positions.len() as u32;
                positions.push(self.positions[root]);
            }
            new_index[root]
        };
        let facets: Vec<[u32; 3]> = self
            .facets
            .iter()
            .map(|f| f.map(|v| visit(v, &mut parent, &mut positions)))
            .collect();
        for v in 0..n as u32 {
            visit(v, &mut parent, &mut positions);
        }
        let pool = Self { positions, facets };
        debug_assert_eq!(pool.validate(), Ok(()));
        pool
    }

    /// The vertex positions.
    #[must_use]
    pub fn positions(&self) -> &[DVec3] {
        &self.positions
    }

    /// The facets as vertex-index triples (the facet-corner → vertex map).
    #[must_use]
    pub fn facets(&self) -> &[[u32; 3]] {
        &self.facets
    }

    /// The number of vertices.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// The number of facets.
    #[must_use]
    pub fn facet_count(&self) -> usize {
        self.facets.len()
    }

    /// Facet `i` with its corner positions.
    #[must_use]
    pub fn facet(&self, i: usize) -> Facet {
        let [a, b, c] = self.facets[i];
        Facet::new(
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        )
    }

    /// Every facet with its corner positions, in order.
    pub fn iter_facets(&self) -> impl ExactSizeIterator<Item = Facet> + '_ {
        (0..self.facets.len()).map(|i| self.facet(i))
    }

    /// Replaces the positions, one per vertex in the same order; the facets
    /// are kept.
    ///
    /// # Errors
    /// [`PoolError::PositionCount`] or [`PoolError::NonFiniteVertex`]; the
    /// pool is then unchanged.
    pub fn set_positions(&mut self, positions: &[DVec3]) -> Result<(), PoolError> {
        if positions.len() != self.positions.len() {
            return Err(PoolError::PositionCount {
                positions: positions.len(),
                vertices: self.positions.len(),
            });
        }
        if let Some(vertex) = positions.iter().position(|p| !p.is_finite()) {
            return Err(PoolError::NonFiniteVertex { vertex });
        }
        self.positions.copy_from_slice(positions);
        Ok(())
    }

    /// Splits the pool into positions and index triples.
    #[must_use]
    pub fn into_parts(self) -> (Vec<DVec3>, Vec<[u32; 3]>) {
        (self.positions, self.facets)
    }

    /// Checks the invariants documented on the fields.
    ///
    /// # Errors
    /// A message naming the first broken invariant.
    pub fn validate(&self) -> Result<(), String> {
        if let Some(v) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(format!("vertex {v} is not finite"));
        }
        let n = self.positions.len();
        if let Some(f) = self
            .facets
            .iter()
            .position(|f| f.iter().any(|&i| i as usize >= n))
        {
            return Err(format!("facet {f} has an index out of range"));
        }
        Ok(())
    }
}

fn check_count(what: &'static str, count: usize) -> Result<(), PoolError> {
    // Half-edges (three per facet) are indexed by 31 bits in the connectivity.
    let limit = if what == "facets" {
        i32::MAX as usize / 3
    } else {
        u32::MAX as usize - 1
    };
    if count > limit {
        return Err(PoolError::TooLarge { what, count });
    }
    Ok(())
}

fn check_tolerance(options: &WeldOptions) -> Result<(), PoolError> {
    match options.relative_tolerance {
        Some(r) if !(r.is_finite() && r >= 0.0) => Err(PoolError::BadTolerance(r)),
        _ => Ok(()),
    }
}

/// Component-wise minimum and maximum (zero vectors for no points).
pub(crate) fn bounds(points: &[DVec3]) -> (DVec3, DVec3) {
    if points.is_empty() {
        return (DVec3::ZERO, DVec3::ZERO);
    }
    points
        .par_chunks(CHUNK)
        .map(|c| {
            c.iter()
                .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), &p| {
                    (lo.min(p), hi.max(p))
                })
        })
        .reduce(
            || (DVec3::INFINITY, DVec3::NEG_INFINITY),
            |(a, b), (c, d)| (a.min(c), b.max(d)),
        )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_zero_welds_with_positive_zero() {
        let t = [
            [Vec3::new(-0.0, 0.0, 0.0), Vec3::X, Vec3::Y],
            [Vec3::ZERO, Vec3::Y, Vec3::NEG_X],
        ];
        let pool = VertexPool::weld_f32(&t, &WeldOptions::EXACT).unwrap();
        assert_eq!(pool.vertex_count(), 4);
        assert_eq!(pool.facets(), &[[0, 1, 2], [0, 2, 3]]);
    }

    #[test]
    fn tolerance_merges_near_vertices_only() {
        let e = 1e-7;
        let t = [
            Facet::new(DVec3::ZERO, DVec3::X, DVec3::Y),
            Facet::new(DVec3::new(e, 0.0, 0.0), DVec3::Y, DVec3::new(-1.0, e, 0.0)),
        ];
        let exact = VertexPool::weld(&t, &WeldOptions::EXACT).unwrap();
        assert_eq!(exact.vertex_count(), 5);
        let merged = VertexPool::weld(&t, &WeldOptions::tolerance(1e-6)).unwrap();
        assert_eq!(merged.vertex_count(), 4);
        assert_eq!(
            merged.positions()[0],
            DVec3::ZERO,
            "the first-seen position is kept"
        );
    }

    #[test]
    fn a_tiny_tolerance_merges_nothing_and_does_not_overflow() {
        let t = [Facet::new(DVec3::ZERO, DVec3::X, DVec3::Y)];
        let pool = VertexPool::weld(&t, &WeldOptions::tolerance(1e-300)).unwrap();
        assert_eq!(pool.vertex_count(), 3);
    }

    #[test]
    fn bad_input_is_named() {
        let t = [[Vec3::ZERO, Vec3::X, Vec3::new(f32::NAN, 0.0, 0.0)]];
        assert_eq!(
            VertexPool::weld_f32(&t, &WeldOptions::EXACT),
            Err(PoolError::NonFinite { facet: 0 })
        );
        assert_eq!(
            VertexPool::from_indexed(vec![DVec3::ZERO], vec![[0, 0, 1]]),
            Err(PoolError::IndexOutOfRange {
                facet: 0,
                index: 1,
                vertices: 1
            })
        );
    }
}
