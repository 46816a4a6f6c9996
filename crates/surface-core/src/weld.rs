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
use crate::weld_exact::{CHUNK, Corners, F32Corners, F64Corners, first_equal_corner, number_vertices};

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
        Self::weld_exact(&F32Corners(facets)).then_tolerance(options)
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
        Self::weld_exact(&F64Corners(facets)).then_tolerance(options)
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

    /// Welds corners that read without failing (in memory, always).
    fn weld_exact(corners: &impl Corners) -> Self {
        Self::try_weld_exact(corners).expect("corners in memory always read")
    }

    /// Welds `corners` exactly; `None` when they could not be read.
    pub(crate) fn try_weld_exact(corners: &impl Corners) -> Option<Self> {
        let first = first_equal_corner(corners)?;
        let (positions, facets) = number_vertices(corners, first)?;
        let pool = Self { positions, facets };
        debug_assert_eq!(pool.validate(), Ok(()));
        Some(pool)
    }

    /// Applies the tolerance of `options`, if any, to an exactly welded pool.
    pub(crate) fn then_tolerance(self, options: &WeldOptions) -> Result<Self, PoolError> {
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

/// The checks of a weld of `facets` facets with `options`, before any work.
pub(crate) fn check_weld(options: &WeldOptions, facets: usize) -> Result<(), PoolError> {
    check_tolerance(options)?;
    check_count("facets", facets)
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
