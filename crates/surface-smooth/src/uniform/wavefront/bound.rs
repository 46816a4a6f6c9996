//! The ring bound of [`super`] as code: the planner checks, once per plan,
//! the premises under which a sweep's ring reads stay inside the values the
//! ring still holds, and plans plain applications when they fail.

use super::{TILE, Tiles};

impl Tiles {
    /// Whether a sweep of `k ≥ 2` applications may use rings of `ring`
    /// vertices: O(tiles).
    ///
    /// The statement. Application `a` processes tile `t − a · lag` at step
    /// `t`; application `a ≥ 1` of tile `u` reads tiles `lo[u] ..= hi[u]` of
    /// the ring that application `a − 1` writes. If
    ///
    /// 1. every tile's neighbours lie within `lag` tiles of it
    ///    (`u − lo[u] ≤ lag` and `hi[u] − u ≤ lag`),
    /// 2. the ring is whole tiles and at least [`Tiles::ring_len`]`(k)` =
    ///    `(k · lag + 1)` tiles long, and
    /// 3. every tile's neighbour span fits the ring
    ///    (`(hi[u] − lo[u] + 1) · TILE ≤ ring`),
    ///
    /// then each read finds the value the plain application would read: by
    /// 1, that value was written at most `lag` steps after the step of `u`'s
    /// own writer, and by 2 no later write to the same ring has reached its
    /// entry yet (the argument of [`Tiles::ring_len`]); by 3, the span starts
    /// in the period of the ring that [`Tiles::period`] picks (`start ≤
    /// lo[u] · TILE < start + ring`) and ends before `start + 2 · ring`, so
    /// [`Ring`](super::Ring) and [`Window`](super::Window) address it
    /// without two of its vertices sharing an entry. (3 follows from 1 and
    /// 2, since `2 · lag + 1 ≤ k · lag + 1`; it is checked all the same, as
    /// it is what the reads rely on.)
    pub(in crate::uniform) fn ring_fits(&self, k: usize, ring: usize) -> bool {
        let lag = self.lag;
        k >= 2
            && ring % TILE == 0
            && k.checked_mul(lag)
                .and_then(|x| x.checked_add(1))
                .and_then(|x| x.checked_mul(TILE))
                .is_some_and(|least| ring >= least)
            && self.lo.iter().zip(&self.hi).enumerate().all(|(u, (&lo, &hi))| {
                let (lo, hi) = (lo as usize, hi as usize);
                lo <= u && u <= hi && u - lo <= lag && hi - u <= lag && (hi - lo + 1) * TILE <= ring
            })
    }
}

#[cfg(test)]
mod tests {
    use surface_testkit::uv_sphere;

    use super::super::Limits;
    use super::*;
    use crate::uniform::Uniform;

    /// Limits under which any mesh sweeps.
    const EVERYWHERE: Limits = Limits {
        ring_bytes: usize::MAX,
        cached_bytes: 0,
        max_halo: f64::INFINITY,
    };

    #[test]
    fn the_check_rejects_too_small_rings_and_the_planner_then_stays_plain() {
        let mesh = uv_sphere(120, 160);
        let mut u = Uniform::new(&mesh, &vec![false; mesh.positions().len()]);
        let lag = u.tiles.lag;
        assert!(lag >= 2, "neighbours beyond the next tile");
        for k in [2, 3, 10] {
            let ring = u.tiles.ring_len(k);
            assert!(u.tiles.ring_fits(k, ring), "{k}");
            assert!(!u.tiles.ring_fits(k, ring - TILE), "one tile short, {k}");
            assert!(!u.tiles.ring_fits(k, ring + 1), "not whole tiles, {k}");
        }
        assert!(
            !u.tiles.ring_fits(1, u.tiles.ring_len(1)),
            "a sweep makes two applications or more"
        );
        assert_eq!(u.plan(10, 2, EVERYWHERE, Vec::new()).block, 10);
        // Understate the lag: the planner's rings, of `k · lag + 1` tiles for
        // that lag, are then too small for the tiles whose neighbours lie
        // further away, and it plans plain applications.
        u.tiles.lag = 1;
        let ring = u.tiles.ring_len(3);
        assert!(!u.tiles.ring_fits(3, ring));
        for threads in [1, 2] {
            let plan = u.plan(10, threads, EVERYWHERE, Vec::new());
            assert_eq!(plan.block, 1, "{threads} threads");
            assert!(plan.parts.is_empty() && plan.rings.is_empty());
        }
    }
}
