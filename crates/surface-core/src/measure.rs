//! Measures: area, signed volume, centroid, bounding box, per-facet values and
//! the counts of collapsed, zero-area and duplicate facets.
//!
//! Definitions follow the reference corpus (`CATALOG.md` of the shared corpus):
//! a facet is *collapsed* when a welded vertex repeats in it, *zero-area* when
//! `|(b − a) × (c − a)| == 0` in `f64` (collapsed ones included), and a
//! *duplicate* when its sorted vertex triple occurred earlier (either winding).
//!
//! The signed volume `Σ (a − r) · ((b − r) × (c − r)) / 6` is summed about
//! the centre `r` of the bounding box rather than the origin, so that far-off
//! coordinates do not cancel digits away; for a closed, consistently oriented
//! surface the value does not depend on `r`. Sums run over fixed-size chunks
//! with compensated (Neumaier) addition, so they are the same for any number
//! of threads.

use glam::DVec3;
use rayon::prelude::*;

use crate::VertexPool;

const CHUNK: usize = 1 << 14;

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

/// A compensated sum (Neumaier's variant of Kahan summation).
#[derive(Clone, Copy, Default)]
struct Sum {
    s: f64,
    c: f64,
}

impl Sum {
    fn add(&mut self, x: f64) {
        let t = self.s + x;
        if self.s.abs() >= x.abs() {
            self.c += (self.s - t) + x;
        } else {
            self.c += (x - t) + self.s;
        }
        self.s = t;
    }

    fn value(self) -> f64 {
        self.s + self.c
    }
}

/// Sums `f` over `0..n` deterministically (fixed chunks, compensated).
fn sum_over<const K: usize>(n: usize, f: impl Fn(usize) -> [f64; K] + Sync) -> [f64; K] {
    let chunks: Vec<[Sum; K]> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut s = [Sum::default(); K];
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                for (acc, x) in s.iter_mut().zip(f(i)) {
                    acc.add(x);
                }
            }
            s
        })
        .collect();
    let mut total = [Sum::default(); K];
    for s in chunks {
        for (t, x) in total.iter_mut().zip(s) {
            t.add(x.value());
        }
    }
    total.map(Sum::value)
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
    /// Computes every measure of `pool`.
    #[must_use]
    pub fn of(pool: &VertexPool) -> Self {
        let bounding_box = Aabb::of_points(pool.positions());
        let r = bounding_box.map_or(DVec3::ZERO, |b| b.center());
        let n = pool.facet_count();
        let [area, volume, cx, cy, cz, zero] = sum_over(n, |i| {
            let f = pool.facet(i);
            let [a, b, c] = f.vertices.map(|p| p - r);
            let twice = f.cross().length();
            let centre = f.centroid() * (0.5 * twice);
            [
                0.5 * twice,
                a.dot(b.cross(c)) / 6.0,
                centre.x,
                centre.y,
                centre.z,
                f64::from(u8::from(twice == 0.0)),
            ]
        });
        let centroid = if area > 0.0 {
            DVec3::new(cx, cy, cz) / area
        } else {
            r
        };
        let collapsed_facets = pool
            .facets()
            .iter()
            .filter(|f| f[0] == f[1] || f[1] == f[2] || f[0] == f[2])
            .count();
        Self {
            area,
            volume,
            centroid,
            bounding_box,
            collapsed_facets,
            zero_area_facets: zero as usize,
            duplicate_facets: duplicate_facet_count(pool.facets()),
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

/// The signed volume about `reference` (see the module docs).
#[must_use]
pub fn signed_volume_about(pool: &VertexPool, reference: DVec3) -> f64 {
    let [v] = sum_over(pool.facet_count(), |i| {
        let [a, b, c] = pool.facet(i).vertices.map(|p| p - reference);
        [a.dot(b.cross(c)) / 6.0]
    });
    v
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
}
