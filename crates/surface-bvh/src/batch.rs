//! Batches of independent point queries, run in parallel in an order that
//! keeps the tree in cache.
//!
//! Each query walks the tree from the root, and on large meshes the nodes
//! and leaves it reads are mostly cache misses when consecutive queries lie
//! far apart. A batch therefore runs its points sorted along a Morton
//! (Z-order) curve, so that neighbouring queries reuse the same nodes, and
//! writes every result back to its point's slot (in parallel, each slot
//! reading its result through the inverse of the order). Each query is computed on
//! its own, so the results are the same in any order and for any number of
//! threads; the sort only changes the speed (several times faster on random
//! points around a mesh of a million facets). In that order the points
//! themselves are read at random, so each query asks the cache for the point
//! a few queries ahead ([`prefetch`]), which keeps that miss off the start of
//! every query.

use glam::DVec3;
use rayon::prelude::*;
use surface_core::par::prefetch;

use crate::QueryError;
use crate::tree::CHUNK;

/// Batches up to this size run in their own order (sorting would not pay).
const SORT_MIN: usize = 2 * CHUNK;

/// Bits per axis of the Morton code.
const BITS: u32 = 21;

/// How many points ahead a sorted batch asks the cache for.
const AHEAD: usize = 4;

/// Runs `f` on every point in parallel and writes `out[i] = f(points[i], _)`.
/// `f` may keep a hint `S` from one query to the next (such as the closest
/// facet of the last point: the next one, a neighbour, is likely near it);
/// each chunk of [`CHUNK`] queries starts from `S::default()`, and the
/// results must not depend on the hint. Allocates per batch (the order and
/// the results), never per query.
///
/// # Errors
/// [`QueryError::LengthMismatch`] when `out` is not as long as `points`.
pub(crate) fn for_each_point<T: Copy + Send + Sync, S: Default>(
    points: &[DVec3],
    out: &mut [T],
    f: impl Fn(DVec3, &mut S) -> T + Sync,
) -> Result<(), QueryError> {
    if !sorts(points, out)? {
        points
            .par_chunks(CHUNK)
            .zip(out.par_chunks_mut(CHUNK))
            .for_each(|(ps, os)| {
                let mut hint = S::default();
                for (p, o) in ps.iter().zip(os) {
                    *o = f(*p, &mut hint);
                }
            });
        return Ok(());
    }
    let order = morton_order(points);
    let results: Vec<Vec<T>> = order
        .par_chunks(CHUNK)
        .map(|c| {
            let mut hint = S::default();
            c.iter()
                .enumerate()
                .map(|(k, &i)| {
                    if let Some(&ahead) = c.get(k + AHEAD) {
                        prefetch(&points[ahead as usize]);
                    }
                    f(points[i as usize], &mut hint)
                })
                .collect()
        })
        .collect();
    write_back(out, &order, |r| results[r / CHUNK][r % CHUNK]);
    Ok(())
}

/// Writes `out[order[k]] = result(k)` for every `k`, in parallel: each slot
/// reads its result through the inverse of `order`.
fn write_back<T: Copy + Send + Sync>(out: &mut [T], order: &[u32], result: impl Fn(usize) -> T + Sync) {
    let mut rank = vec![0; order.len()];
    for (k, &i) in order.iter().enumerate() {
        rank[i as usize] = k;
    }
    out.par_iter_mut()
        .zip(rank)
        .with_min_len(CHUNK)
        .for_each(|(o, r)| *o = result(r));
}

/// Whether a batch is sorted along the Morton curve (large enough to gain,
/// small enough for `u32` indices).
///
/// # Errors
/// [`QueryError::LengthMismatch`] when `out` is not as long as `points`.
fn sorts<T>(points: &[DVec3], out: &[T]) -> Result<bool, QueryError> {
    if points.len() != out.len() {
        return Err(QueryError::LengthMismatch {
            points: points.len(),
            out: out.len(),
        });
    }
    Ok(points.len() > SORT_MIN && points.len() <= u32::MAX as usize)
}

/// Like [`for_each_point`] for a query answered `P` points at a time:
/// `f` gets `P` points (neighbours along the Morton curve in large batches),
/// padded with NaN after the last one, and returns their results in order.
///
/// # Errors
/// [`QueryError::LengthMismatch`] when `out` is not as long as `points`.
pub(crate) fn for_each_packet<T: Copy + Send + Sync, const P: usize>(
    points: &[DVec3],
    out: &mut [T],
    f: impl Fn(&[DVec3; P]) -> [T; P] + Sync,
) -> Result<(), QueryError> {
    if !sorts(points, out)? {
        points
            .par_chunks(CHUNK)
            .zip(out.par_chunks_mut(CHUNK))
            .for_each(|(ps, os)| {
                for (p, o) in ps.chunks(P).zip(os.chunks_mut(P)) {
                    let mut q = [DVec3::NAN; P];
                    q[..p.len()].copy_from_slice(p);
                    o.copy_from_slice(&f(&q)[..o.len()]);
                }
            });
        return Ok(());
    }
    let order = morton_order(points);
    let results: Vec<Vec<[T; P]>> = order
        .par_chunks(CHUNK)
        .map(|c| {
            let packets = c.chunks(P);
            let next = c.chunks(P).skip(1).map(Some).chain(std::iter::once(None));
            packets
                .zip(next)
                .map(|(packet, next)| {
                    for &ahead in next.unwrap_or_default() {
                        prefetch(&points[ahead as usize]);
                    }
                    let mut q = [DVec3::NAN; P];
                    for (q, &i) in q.iter_mut().zip(packet) {
                        *q = points[i as usize];
                    }
                    f(&q)
                })
                .collect()
        })
        .collect();
    // CHUNK is a multiple of P: every chunk but the last holds CHUNK / P
    // full packets.
    const { assert!(CHUNK % P == 0, "packets do not straddle chunks") };
    write_back(out, &order, |r| results[r / CHUNK][r % CHUNK / P][r % P]);
    Ok(())
}

/// The indices of `points` sorted by the Morton code of each point in the
/// box of the finite points (ties by index, so the order is unique);
/// points that are not finite come last.
fn morton_order(points: &[DVec3]) -> Vec<u32> {
    let (lo, hi) = points
        .iter()
        .filter(|p| p.is_finite())
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), &p| {
            (lo.min(p), hi.max(p))
        });
    let extent = hi - lo;
    let cells = f64::from((1u32 << BITS) - 1);
    let scale = DVec3::select(extent.cmpgt(DVec3::ZERO), cells / extent, DVec3::ZERO);
    let mut keyed: Vec<(u64, u32)> = points
        .par_iter()
        .with_min_len(CHUNK)
        .enumerate()
        .map(|(i, &p)| {
            let code = if p.is_finite() {
                // In [0, cells] by construction; `as` saturates anyway.
                let c = ((p - lo) * scale).min(DVec3::splat(cells));
                spread(c.x as u64) | spread(c.y as u64) << 1 | spread(c.z as u64) << 2
            } else {
                u64::MAX
            };
            (code, i as u32)
        })
        .collect();
    keyed.par_sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

/// The low [`BITS`] bits of `x`, spaced three apart.
fn spread(x: u64) -> u64 {
    let mut x = x & ((1 << BITS) - 1);
    x = (x | x << 32) & 0x001f_0000_0000_ffff;
    x = (x | x << 16) & 0x001f_0000_ff00_00ff;
    x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
    x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
    x = (x | x << 2) & 0x1249_2492_4924_9249;
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_spaces_bits_three_apart() {
        for b in 0..BITS {
            assert_eq!(spread(1 << b), 1 << (3 * b));
        }
        assert_eq!(spread(u64::MAX), 0x1249_2492_4924_9249);
    }

    #[test]
    fn a_sorted_batch_writes_every_result_to_its_own_point() {
        let mut state = 7u64;
        let mut unit = move || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut points: Vec<DVec3> = (0..3 * SORT_MIN)
            .map(|_| DVec3::new(unit(), unit(), unit()) * 4.0 - 2.0)
            .collect();
        points[17] = DVec3::NAN;
        points[100] = DVec3::new(f64::INFINITY, 0.0, 0.0);
        points[101] = points[5];
        let mut out = vec![DVec3::ZERO; points.len()];
        for_each_point(&points, &mut out, |p, (): &mut ()| p * 2.0).unwrap();
        for (p, o) in points.iter().zip(&out) {
            assert!(p.is_nan() && o.is_nan() || *o == *p * 2.0, "{p} {o}");
        }
        let mut packed = vec![DVec3::ZERO; points.len()];
        for_each_packet(&points, &mut packed, |q: &[DVec3; 4]| q.map(|p| p * 2.0)).unwrap();
        assert!(
            packed
                .iter()
                .zip(&out)
                .all(|(a, b)| a == b || a.is_nan() && b.is_nan())
        );
        let order = morton_order(&points);
        let mut seen = order.clone();
        seen.sort_unstable();
        assert!(seen.iter().enumerate().all(|(i, &j)| i == j as usize));
        assert!(order[order.len() - 2..].iter().all(|&i| i == 17 || i == 100));
    }
}
