//! Measures: area, signed volume, centroid, bounding box, per-facet values and
//! the counts of collapsed, zero-area and duplicate facets.
//!
//! Definitions follow the reference corpus (`CATALOG.md` of the shared corpus):
//! a facet is *collapsed* when a welded vertex repeats in it, *zero-area* when
//! `|(b − a) × (c − a)| == 0` in `f64` (collapsed ones included), and a
//! *duplicate* when its sorted vertex triple occurred earlier (either winding).
//!
//! The signed volume and the centroid come from one routine,
//! [`volume_and_centroid`] (and [`sum_in_chunks`] with [`FacetSums`] for
//! callers that keep their facets in another order): the volume
//! `Σ (a − r) · ((b − r) × (c − r)) / 6` is summed about a reference point `r`
//! near the surface (the centre of the bounding box here) rather than the
//! origin, so that far-off coordinates do not cancel digits away; for a
//! closed, consistently oriented surface the value does not depend on `r`.
//! The centroid is area-weighted. Sums run over fixed chunks of facets, so
//! they are the same for any number of threads; [`Measures`] adds them with
//! compensated (Neumaier) addition ([`Compensated`]), the smoother with plain
//! `f64` addition, whose bits its volume rescale has always had.

use glam::DVec3;
use rayon::prelude::*;

use crate::{Mesh, VertexPool};

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// The minimum corner.
    pub min: DVec3,
    /// The maximum corner.
    pub max: DVec3,
}

impl Aabb {
    /// The box of some points, `None` when there are none.
    #[must_use]
    pub fn of_points(points: &[DVec3]) -> Option<Self> {
        (!points.is_empty()).then(|| {
            let (min, max) = crate::weld::bounds(points);
            Self { min, max }
        })
    }

    /// The centre.
    #[must_use]
    pub fn center(&self) -> DVec3 {
        0.5 * (self.min + self.max)
    }

    /// The length of the diagonal: the scale that relative tolerances multiply.
    #[must_use]
    pub fn diagonal(&self) -> f64 {
        (self.max - self.min).length()
    }
}

/// Facets per chunk of [`volume_and_centroid`]: the chunks, not the
/// threads, fix the order of the sums.
pub const FACET_CHUNK: usize = 1 << 14;

/// An accumulator of `f64` terms: plain addition (`f64` itself) or
/// [`Compensated`].
pub trait Summation: Copy + Default + Send {
    /// Adds `x`.
    fn add(&mut self, x: f64);
    /// The sum so far.
    #[must_use]
    fn value(self) -> f64;
}

impl Summation for f64 {
    #[inline(always)]
    fn add(&mut self, x: f64) {
        *self += x;
    }

    #[inline(always)]
    fn value(self) -> f64 {
        self
    }
}

/// A compensated sum (Neumaier's variant of Kahan summation).
#[derive(Clone, Copy, Debug, Default)]
pub struct Compensated {
    s: f64,
    c: f64,
}

impl Summation for Compensated {
    #[inline(always)]
    fn add(&mut self, x: f64) {
        let t = self.s + x;
        if self.s.abs() >= x.abs() {
            self.c += (self.s - t) + x;
        } else {
            self.c += (x - t) + self.s;
        }
        self.s = t;
    }

    #[inline(always)]
    fn value(self) -> f64 {
        self.s + self.c
    }
}

/// The signed volume, the area and the area-weighted centroid of some facets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeCentroid {
    /// The signed enclosed volume (positive for outward-facing closed
    /// surfaces); meaningful when the surface is closed and consistently
    /// oriented.
    pub volume: f64,
    /// The sum of facet areas; 0 unless the centroid was asked for.
    pub area: f64,
    /// The area-weighted centroid; the reference point when the area is zero
    /// or the centroid was not asked for.
    pub centroid: DVec3,
}

/// The running sums of a run of facets, from corners relative to a
/// reference point: `p · (q × s)` (six times the signed volume of the
/// tetrahedron on the reference point), and, if the centroid is asked for,
/// the doubled areas and the corner sums times the doubled areas. The
/// divisions come once, in [`FacetSums::finish`].
#[derive(Clone, Copy, Debug, Default)]
pub struct FacetSums<S: Summation = f64> {
    volume6: S,
    twice_area: S,
    weighted: [S; 3],
    centroid: bool,
}

impl<S: Summation> FacetSums<S> {
    /// Empty sums; `centroid` says whether to sum areas and the centroid.
    #[must_use]
    pub fn new(centroid: bool) -> Self {
        Self {
            centroid,
            ..Self::default()
        }
    }

    /// Adds the facet of corners `p, q, s` (in winding order, relative to
    /// the reference point).
    #[inline(always)]
    pub fn add(&mut self, p: DVec3, q: DVec3, s: DVec3) {
        self.volume6.add(p.dot(q.cross(s)));
        if self.centroid {
            let twice = (q - p).cross(s - p).length();
            self.twice_area.add(twice);
            let w = (p + q + s) * twice;
            for (acc, x) in self.weighted.iter_mut().zip(w.to_array()) {
                acc.add(x);
            }
        }
    }

    /// Adds the sums of another run, after these.
    pub fn merge(&mut self, other: Self) {
        self.volume6.add(other.volume6.value());
        self.twice_area.add(other.twice_area.value());
        for (acc, x) in self.weighted.iter_mut().zip(other.weighted) {
            acc.add(x.value());
        }
    }

    /// The volume, area and centroid, for the reference point `reference`
    /// the corners were taken relative to.
    #[must_use]
    pub fn finish(self, reference: DVec3) -> VolumeCentroid {
        let twice = self.twice_area.value();
        let centroid = if self.centroid && twice > 0.0 {
            let [x, y, z] = self.weighted.map(Summation::value);
            reference + DVec3::new(x, y, z) / (3.0 * twice)
        } else {
            reference
        };
        VolumeCentroid {
            volume: self.volume6.value() / 6.0,
            area: 0.5 * twice,
            centroid,
        }
    }
}

/// The chunk reduction behind [`volume_and_centroid`], for callers whose
/// facets come in their own order: `visit(c, sums)` adds the facets of chunk
/// `c` (of `chunks`) to `sums` and returns what else it counted; the chunks
/// run in parallel and their sums are merged in chunk order, so the result
/// does not depend on the number of threads.
pub fn sum_in_chunks<S: Summation, T: Send>(
    chunks: usize,
    centroid: bool,
    visit: impl Fn(usize, &mut FacetSums<S>) -> T + Sync,
) -> (FacetSums<S>, Vec<T>) {
    let parts: Vec<(FacetSums<S>, T)> = (0..chunks)
        .into_par_iter()
        .map(|c| {
            let mut sums = FacetSums::new(centroid);
            let other = visit(c, &mut sums);
            (sums, other)
        })
        .collect();
    let mut total = FacetSums::new(centroid);
    let others = parts
        .into_iter()
        .map(|(sums, other)| {
            total.merge(sums);
            other
        })
        .collect();
    (total, others)
}

/// The signed volume enclosed by `facets` at `positions`, summed about the
/// point `reference` (near the surface, for precision: the volume of a
/// closed, oriented surface does not depend on it), and, if `centroid`, the
/// area and the area-weighted centroid of the surface. The facets are taken
/// in chunks of [`FACET_CHUNK`] and added with `S` ([`f64`] or
/// [`Compensated`]), so the result does not depend on threads.
///
/// # Panics
/// If a facet names a vertex that `positions` does not hold.
#[must_use]
pub fn volume_and_centroid<S: Summation>(
    facets: &[[u32; 3]],
    positions: &[DVec3],
    reference: DVec3,
    centroid: bool,
) -> VolumeCentroid {
    let (sums, _) = sum_in_chunks::<S, ()>(facets.len().div_ceil(FACET_CHUNK), centroid, |c, sums| {
        for f in chunk(facets, c) {
            let [p, q, s] = f.map(|i| positions[i as usize] - reference);
            sums.add(p, q, s);
        }
    });
    sums.finish(reference)
}

/// Chunk `c` of `facets`, of [`FACET_CHUNK`] facets (the last may be shorter).
#[must_use]
pub fn chunk(facets: &[[u32; 3]], c: usize) -> &[[u32; 3]] {
    &facets[c * FACET_CHUNK..((c + 1) * FACET_CHUNK).min(facets.len())]
}

/// The measures of a welded mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Measures {
    /// The sum of facet areas.
    pub area: f64,
    /// The signed enclosed volume (positive for outward-facing closed surfaces);
    /// meaningful when the surface is closed and consistently oriented.
    pub volume: f64,
    /// The area-weighted centroid of the surface (the bounding-box centre when
    /// the area is zero).
    pub centroid: DVec3,
    /// The bounding box of the vertices, `None` for an empty pool.
    pub bounding_box: Option<Aabb>,
    /// Facets with a repeated vertex.
    pub collapsed_facets: usize,
    /// Facets with `|cross| == 0` (includes collapsed ones).
    pub zero_area_facets: usize,
    /// Extra copies of a facet (same vertex set, any winding).
    pub duplicate_facets: usize,
}

impl Measures {
    /// Computes every measure of `pool`: the plain reference that
    /// [`Measures::of_mesh`] is held to.
    #[must_use]
    pub fn of(pool: &VertexPool) -> Self {
        Self::with_counts(pool, |pool| {
            let collapsed = pool
                .facets()
                .iter()
                .filter(|f| f[0] == f[1] || f[1] == f[2] || f[0] == f[2])
                .count();
            (collapsed, duplicate_facet_count(pool.facets()))
        })
    }

    /// Computes every measure of a mesh, taking the collapsed facets from
    /// its connectivity and finding duplicate facets along its edges
    /// ([`duplicate_facet_count_by_edges`]) rather than by sorting every
    /// facet. Equal to [`Measures::of`] of the mesh's pool.
    #[must_use]
    pub fn of_mesh(mesh: &Mesh) -> Self {
        Self::with_counts(mesh.pool(), |_| {
            (
                mesh.connectivity().collapsed_facet_count(),
                duplicate_facet_count_by_edges(mesh),
            )
        })
    }

    /// The sums in one parallel pass, the box, and the collapsed and
    /// duplicate counts from `counts`.
    fn with_counts(pool: &VertexPool, counts: impl FnOnce(&VertexPool) -> (usize, usize)) -> Self {
        let bounding_box = Aabb::of_points(pool.positions());
        let r = bounding_box.map_or(DVec3::ZERO, |b| b.center());
        let (facets, positions) = (pool.facets(), pool.positions());
        let (sums, zero) =
            sum_in_chunks::<Compensated, usize>(facets.len().div_ceil(FACET_CHUNK), true, |c, sums| {
                let mut zero = 0;
                for (k, f) in chunk(facets, c).iter().enumerate() {
                    let [p, q, s] = f.map(|i| positions[i as usize] - r);
                    sums.add(p, q, s);
                    zero += usize::from(pool.facet(c * FACET_CHUNK + k).cross().length() == 0.0);
                }
                zero
            });
        let VolumeCentroid {
            volume,
            area,
            centroid,
        } = sums.finish(r);
        let (collapsed_facets, duplicate_facets) = counts(pool);
        Self {
            area,
            volume,
            centroid,
            bounding_box,
            collapsed_facets,
            zero_area_facets: zero.into_iter().sum(),
            duplicate_facets,
        }
    }
}

/// Extra copies of facets with the same vertex set.
#[must_use]
pub fn duplicate_facet_count(facets: &[[u32; 3]]) -> usize {
    let mut keys: Vec<u128> = facets
        .par_iter()
        .map(|f| {
            let mut s = *f;
            s.sort_unstable();
            (u128::from(s[0]) << 64) | (u128::from(s[1]) << 32) | u128::from(s[2])
        })
        .collect();
    keys.par_sort_unstable();
    keys.windows(2).filter(|w| w[0] == w[1]).count()
}

/// [`duplicate_facet_count`] of a mesh's facets, found along its edges:
/// facets with one vertex set share every edge, so a facet without a
/// repeated vertex is a copy when an earlier facet on the edge of its two
/// lowest vertices has its vertex set. Collapsed facets (rare) are counted
/// among themselves by sorting. One parallel pass over the facets, reading
/// each edge's few half-edges, instead of a sort of them all.
#[must_use]
pub fn duplicate_facet_count_by_edges(mesh: &Mesh) -> usize {
    let (facets, c) = (mesh.facets(), mesh.connectivity());
    let sorted = |f: &[u32; 3]| {
        let mut s = *f;
        s.sort_unstable();
        s
    };
    let copies = (0..facets.len())
        .into_par_iter()
        .with_min_len(1 << 12)
        .filter(|&f| {
            let t = facets[f];
            let s = sorted(&t);
            if s[0] == s[1] || s[1] == s[2] {
                return false;
            }
            // The side of `f` joining its two lowest vertices.
            let side = (0..3)
                .find(|&k| {
                    let (a, b) = (t[k], t[(k + 1) % 3]);
                    a.min(b) == s[0] && a.max(b) == s[1]
                })
                .expect("a facet without a repeated vertex has the edge of its two lowest");
            let e = c
                .halfedge_edge(3 * f + side)
                .expect("a side joining two vertices is an edge");
            c.edge_halfedges()
                .row(e as usize)
                .iter()
                .map(|&h| (h / 3) as usize)
                .any(|g| g < f && sorted(&facets[g]) == s)
        })
        .count();
    let collapsed: Vec<[u32; 3]> = facets
        .par_iter()
        .with_min_len(1 << 14)
        .filter(|f| f[0] == f[1] || f[1] == f[2] || f[0] == f[2])
        .copied()
        .collect();
    copies + duplicate_facet_count(&collapsed)
}

/// Per-facet areas.
#[must_use]
pub fn facet_areas(pool: &VertexPool) -> Vec<f64> {
    (0..pool.facet_count())
        .into_par_iter()
        .map(|i| pool.facet(i).area())
        .collect()
}

/// Per-facet unit normals; `None` for zero-area facets.
#[must_use]
pub fn facet_normals(pool: &VertexPool) -> Vec<Option<DVec3>> {
    (0..pool.facet_count())
        .into_par_iter()
        .map(|i| pool.facet(i).try_normal())
        .collect()
}

/// Per-facet centroids.
#[must_use]
pub fn facet_centroids(pool: &VertexPool) -> Vec<DVec3> {
    (0..pool.facet_count())
        .into_par_iter()
        .map(|i| pool.facet(i).centroid())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_cube(offset: DVec3) -> VertexPool {
        let p: Vec<DVec3> = (0..8)
            .map(|i| DVec3::new(f64::from(i & 1), f64::from((i >> 1) & 1), f64::from(i >> 2)) + offset)
            .collect();
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let f = quads
            .iter()
            .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .collect();
        VertexPool::from_indexed(p, f).unwrap()
    }

    #[test]
    fn unit_cube_far_from_origin_keeps_its_volume() {
        for offset in [DVec3::ZERO, DVec3::splat(1e7)] {
            let m = Measures::of(&unit_cube(offset));
            assert_eq!(m.area, 6.0);
            assert!((m.volume - 1.0).abs() < 1e-12, "{}", m.volume);
            assert_eq!(m.centroid, DVec3::splat(0.5) + offset);
        }
    }

    #[test]
    fn duplicates_count_either_winding() {
        assert_eq!(
            duplicate_facet_count(&[[0, 1, 2], [2, 1, 0], [1, 2, 0], [0, 1, 3]]),
            2
        );
    }

    #[test]
    fn duplicates_along_edges_equal_the_sorted_count() {
        // Copies in both windings, a triple copy, copies across a
        // non-manifold fan, collapsed facets with and without copies, and
        // facets that share two vertices but not the third.
        let facets = vec![
            [0, 1, 2],
            [2, 1, 0],
            [1, 2, 0],
            [0, 1, 3],
            [1, 0, 4],
            [4, 0, 1],
            [0, 1, 5],
            [5, 5, 0],
            [0, 5, 5],
            [5, 0, 5],
            [3, 3, 3],
            [3, 3, 3],
            [2, 2, 4],
            [2, 3, 4],
            [4, 3, 2],
        ];
        let positions = (0..6)
            .map(|i| DVec3::new(f64::from(i), f64::from(i * i), 1.0))
            .collect();
        let mesh = Mesh::from_indexed(positions, facets.clone()).unwrap();
        assert_eq!(
            duplicate_facet_count_by_edges(&mesh),
            duplicate_facet_count(&facets)
        );
        assert_eq!(duplicate_facet_count(&facets), 2 + 1 + 2 + 1 + 1);
        assert_eq!(Measures::of_mesh(&mesh), Measures::of(mesh.pool()));
    }
}
