//! Building a [`Uniform`]: the locality order, the neighbour rows in it, and
//! who tests which facet.
//!
//! Every facet is tested by its lowest corner (in the new order), the
//! *owner*. Most owners test theirs inside their own update ([`Fused`]): the
//! row of a vertex begins with the other corners of one facet it owns, or of
//! two that share an edge (a wedge `a, x, b`: facets `(i, a, x)` and
//! `(i, x, b)`), and the rest of the row follows in ascending order. Facets
//! an owner cannot take that way (a third one, or any owned by a vertex that
//! does not move) go to its fallback list, [`Uniform::owned`]. In the
//! breadth-first order of a regular mesh almost every vertex owns exactly
//! one wedge: on the 655k-vertex icosphere, all but 1.5k facets are fused.

use rayon::prelude::*;
use surface_core::{Csr, Mesh};

use super::wavefront::TILE;
use super::{
    CHUNK, FLIPPED, Fused, MOVES, PREFETCH, SIX, Uniform, prefetch, prefetch_row, slot, vertex, wavefront,
};

// A run of `CHUNK` vertices is whole tiles.
const _: () = assert!(CHUNK % TILE == 0);

/// What a run of vertices owns, while [`Uniform::new`] builds.
struct OwnedPiece {
    /// [`Uniform::flags`] of the run.
    flags: Vec<u8>,
    /// [`Uniform::fused_origin`] of the run.
    fused_origin: Vec<[u32; 2]>,
    /// Fallback facets of each vertex of the run.
    counts: Vec<u32>,
    /// Their entries of [`Uniform::owned`], vertex after vertex.
    owned: Vec<[u32; 3]>,
    /// Their original indices.
    origin: Vec<u32>,
    /// The bounds of the run's tiles, read off its rows once they are in
    /// their final order ([`wavefront::bounds`]).
    tiles: Vec<(u32, u32)>,
}

/// Breadth-first order over the neighbour graph, each component from its
/// lowest vertex.
fn breadth_first_order(mesh: &Mesh) -> Vec<u32> {
    let graph = mesh.vertex_neighbours();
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

/// The facets a moving vertex tests in its update, chosen among those it
/// owns.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Choice {
    /// Their indices among the owned facets: one, or two for a wedge.
    which: [usize; 2],
    /// The corners its row starts with (slots): two, or three for a wedge.
    front: [u32; 3],
    /// 1 or 2 facets.
    count: usize,
}

/// [`Choice`] among the owned facets `[b, c]` (slots): a wedge if two share
/// exactly one corner, else the first facet.
fn choose_fused(owned: &[[u32; 2]]) -> Option<Choice> {
    for (x, &[b1, c1]) in owned.iter().enumerate() {
        for (y, &[b2, c2]) in owned.iter().enumerate().skip(x + 1) {
            let wedge = match () {
                () if b1 == b2 && c1 != c2 => Some([c1, b1, c2]),
                () if b1 == c2 && c1 != b2 => Some([c1, b1, b2]),
                () if c1 == b2 && b1 != c2 => Some([b1, c1, c2]),
                () if c1 == c2 && b1 != b2 => Some([b1, c1, b2]),
                () => None,
            };
            if let Some(front) = wedge {
                return Some(Choice {
                    which: [x, y],
                    front,
                    count: 2,
                });
            }
        }
    }
    owned.first().map(|&[b, c]| Choice {
        which: [0, 0],
        front: [b, c, 0],
        count: 1,
    })
}

/// Moves `front` (entries of `row`) to its start, in that order, keeping the
/// others in their order.
fn move_to_front(row: &mut [u32], front: &[u32]) {
    for (at, &s) in front.iter().enumerate() {
        let k = at
            + row[at..]
                .iter()
                .position(|&r| r == s)
                .expect("a fused corner is a neighbour");
        // Rows are short: a plain loop, not a call to `memmove`.
        for m in (at..k).rev() {
            row[m + 1] = row[m];
        }
        row[at] = s;
    }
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
        let graph = mesh.vertex_neighbours();
        let mut offsets: Vec<u32> = Vec::with_capacity(n + 1);
        offsets.push(0);
        for &old in &order {
            let last = *offsets.last().expect("starts with 0");
            offsets.push(last + graph.row_len(old as usize) as u32);
        }
        let mut neighbours = vec![0u32; graph.values().len()];
        split_rows(&offsets, &mut neighbours)
            .into_par_iter()
            .for_each(|(start, end, out)| {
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
        // Each vertex owns the facets of which it is the lowest corner, in
        // ascending facet order, with its other two corners (in its row) in
        // winding order; it tests one or two of them in its update and puts
        // their corners first in its row.
        // A vertex's own facets, ascending: each facet but a collapsed one
        // has one owner, its lowest corner.
        let owned_by = Csr::from_counting(
            n,
            ranked.len(),
            |f| {
                let r = &ranked[f];
                (!is_collapsed(r)).then(|| r[0].min(r[1]).min(r[2]))
            },
            |f| f as u32,
        );
        let pieces: Vec<OwnedPiece> = split_rows(&offsets, &mut neighbours)
            .into_par_iter()
            .map(|(start, end, rows)| {
                let olds = &order[start..end];
                let mut piece = OwnedPiece {
                    flags: Vec::with_capacity(olds.len()),
                    fused_origin: Vec::with_capacity(olds.len()),
                    counts: Vec::with_capacity(olds.len()),
                    owned: Vec::new(),
                    origin: Vec::new(),
                    tiles: Vec::with_capacity(olds.len().div_ceil(TILE)),
                };
                let (mut mine, mut from) = (Vec::new(), Vec::new());
                for (k, &old) in olds.iter().enumerate() {
                    let i = (start + k) as u32;
                    // The owned facets are read at random: ask for those a
                    // few vertices ahead.
                    if start + k + PREFETCH < end {
                        for &f in owned_by.row(start + k + PREFETCH) {
                            prefetch(&ranked[f as usize]);
                        }
                    }
                    mine.clear();
                    from.clear();
                    for &f in owned_by.row(i as usize) {
                        let r = ranked[f as usize];
                        let at = r.iter().position(|&v| v == i).expect("the owner is a corner");
                        mine.push([r[(at + 1) % 3], r[(at + 2) % 3]].map(slot));
                        from.push(f);
                    }
                    let row_at = (offsets[i as usize] - offsets[start]) as usize;
                    let row =
                        &mut rows[row_at..row_at + (offsets[i as usize + 1] - offsets[i as usize]) as usize];
                    let moves = !pinned[old as usize] && !row.is_empty();
                    let (mut fused, mut origin, mut flipped) = (0 as Fused, [0u32; 2], 0u8);
                    let mut taken: &[usize] = &[];
                    let chosen = if moves { choose_fused(&mine) } else { None };
                    if let Some(c) = &chosen {
                        move_to_front(row, &c.front[..c.count + 1]);
                        taken = &c.which[..c.count];
                        for (bit, &x) in taken.iter().enumerate() {
                            fused |= 1 << bit;
                            origin[bit] = from[x];
                            // The update takes the facet as `(i, front[bit],
                            // front[bit + 1])`: against its winding if that
                            // starts with its last corner.
                            if c.front[bit] != mine[x][0] {
                                flipped |= FLIPPED << bit;
                            }
                        }
                    }
                    let kind = match (moves, row.len()) {
                        (true, 6) => MOVES | SIX,
                        (true, _) => MOVES,
                        (false, _) => 0,
                    };
                    piece.flags.push(fused as u8 | flipped | kind);
                    piece.fused_origin.push(origin);
                    let before = piece.owned.len();
                    for (x, (&[b, c], &f)) in mine.iter().zip(&from).enumerate() {
                        if !taken.contains(&x) {
                            piece.owned.push([slot(i), b, c]);
                            piece.origin.push(f);
                        }
                    }
                    piece.counts.push((piece.owned.len() - before) as u32);
                }
                // The run's tiles, while its rows are in cache.
                for t in (start..end).step_by(TILE) {
                    let rows = (t..(t + TILE).min(end)).map(|i| {
                        let at = (offsets[i] - offsets[start]) as usize;
                        &rows[at..at + (offsets[i + 1] - offsets[i]) as usize]
                    });
                    piece.tiles.push(wavefront::bounds(t / TILE, rows));
                }
                piece
            })
            .collect();
        let mut owned_offsets = Vec::with_capacity(n + 1);
        owned_offsets.push(0u32);
        let (mut flags, mut fused_origin) = (Vec::with_capacity(n), Vec::with_capacity(n));
        let (mut owned, mut owned_origin) = (Vec::new(), Vec::new());
        let (mut lo, mut hi) = (
            Vec::with_capacity(n.div_ceil(TILE)),
            Vec::with_capacity(n.div_ceil(TILE)),
        );
        for piece in pieces {
            for (l, h) in piece.tiles {
                lo.push(l);
                hi.push(h);
            }
            for c in piece.counts {
                let last = *owned_offsets.last().expect("starts with 0");
                owned_offsets.push(last + c);
            }
            flags.extend_from_slice(&piece.flags);
            fused_origin.extend_from_slice(&piece.fused_origin);
            owned.extend_from_slice(&piece.owned);
            owned_origin.extend_from_slice(&piece.origin);
        }
        let tiles = wavefront::Tiles::from_bounds(lo, hi);
        let built = Self {
            order,
            rank,
            offsets,
            neighbours,
            flags,
            fused_origin,
            owned_offsets,
            owned,
            owned_origin,
            collapsed,
            facet_count: mesh.facets().len(),
            tiles,
        };
        debug_assert_eq!(built.validate(), Ok(()));
        built
    }
}

/// The rows of `CHUNK` vertices at a time: `(start, end, rows)` for vertices
/// `start..end`.
fn split_rows<'a>(offsets: &[u32], neighbours: &'a mut [u32]) -> Vec<(usize, usize, &'a mut [u32])> {
    let n = offsets.len() - 1;
    let mut pieces = Vec::with_capacity(n.div_ceil(CHUNK));
    let mut rest = neighbours;
    for start in (0..n).step_by(CHUNK) {
        let end = (start + CHUNK).min(n);
        let (head, tail) = rest.split_at_mut((offsets[end] - offsets[start]) as usize);
        pieces.push((start, end, head));
        rest = tail;
    }
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wedges_are_found_in_any_winding() {
        // Facets (i, 4, 8) and (i, 12, 8) share corner 8: a wedge 4, 8, 12.
        let c = choose_fused(&[[16, 20], [4, 8], [12, 8]]).unwrap();
        assert_eq!((c.which, c.front, c.count), ([1, 2], [4, 8, 12], 2));
        // Two facets on the same corners are not a wedge; no share, the first.
        let c = choose_fused(&[[4, 8], [8, 4]]).unwrap();
        assert_eq!((c.which[0], &c.front[..2], c.count), (0, &[4, 8][..], 1));
        assert_eq!(choose_fused(&[]), None);
        let mut row = [4, 8, 12, 16, 20];
        move_to_front(&mut row, &[16, 4, 20]);
        assert_eq!(row, [16, 4, 20, 8, 12]);
    }
}
