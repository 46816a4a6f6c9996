//! Sanitizing: removing collapsed, degenerate and duplicate facets, orienting
//! every component consistently and turning closed components outward.
//!
//! Orientation spreads breadth-first over facet adjacency through manifold
//! edges (each piece is seeded at its lowest facet; a chain walk would stop at
//! the first branch). When a piece ends up with more facets flipped than kept,
//! the whole piece is inverted instead, so the fewest facets change. A piece
//! whose adjacency cannot be made consistent (a Möbius band) is counted as
//! non-orientable and keeps the orientation the traversal gave it.

use std::collections::VecDeque;

use glam::DVec3;

use crate::measure::FacetSums;
use crate::{Connectivity, DegenerateRule, Mesh, VertexMap, VertexPool};

/// What [`sanitize`] does; use a preset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SanitizeOptions {
    /// Remove facets with a repeated vertex.
    pub remove_collapsed: bool,
    /// Remove facets whose area is at most `degenerate_area` times the
    /// squared bounding-box diagonal (zero area when the factor is 0): the
    /// rule of [`DegenerateRule`].
    pub remove_degenerate: bool,
    /// The factor of `remove_degenerate`, finite and non-negative.
    pub degenerate_area: f64,
    /// Remove later copies of a facet (same vertex set, any winding).
    pub remove_duplicates: bool,
    /// Make the winding consistent within each component.
    pub orient: bool,
    /// Flip closed, oriented components whose volume is negative.
    pub outward: bool,
}

impl SanitizeOptions {
    /// Everything, with exact-zero area as the degenerate test.
    pub const ALL: Self = Self {
        remove_collapsed: true,
        remove_degenerate: true,
        degenerate_area: 0.0,
        remove_duplicates: true,
        orient: true,
        outward: true,
    };

    /// Only the removals; windings stay as they are.
    pub const REMOVE_ONLY: Self = Self {
        orient: false,
        outward: false,
        ..Self::ALL
    };
}

/// What [`sanitize`] changed.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SanitizeReport {
    /// Collapsed facets removed.
    pub removed_collapsed: usize,
    /// Degenerate (not collapsed) facets removed.
    pub removed_degenerate: usize,
    /// Duplicate facets removed.
    pub removed_duplicates: usize,
    /// Vertices no longer used by any facet, removed.
    pub removed_vertices: usize,
    /// Facets flipped to make their component consistent.
    pub flipped_to_orient: usize,
    /// Closed components flipped to face outward.
    pub components_turned_outward: usize,
    /// Facets flipped by those turns.
    pub flipped_outward: usize,
    /// Pieces that cannot be oriented consistently.
    pub non_orientable_pieces: usize,
}

impl SanitizeReport {
    /// Whether nothing changed.
    #[must_use]
    pub fn is_unchanged(&self) -> bool {
        self.removed_collapsed
            + self.removed_degenerate
            + self.removed_duplicates
            + self.removed_vertices
            + self.flipped_to_orient
            + self.flipped_outward
            == 0
    }
}

/// Why sanitizing was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SanitizeError {
    /// The degenerate-area factor is negative or not finite.
    #[error("degenerate_area {0} must be finite and non-negative")]
    BadTolerance(f64),
}

/// What [`sanitize`] returns: the clean mesh, what changed, and where each
/// vertex went.
#[derive(Clone, Debug, PartialEq)]
pub struct Sanitized {
    /// The clean mesh.
    pub mesh: Mesh,
    /// What changed.
    pub report: SanitizeReport,
    /// Old vertex → new vertex. Vertices left unused by the removals are
    /// removed; the others keep their relative order (no two merge), and
    /// flipping facets renumbers nothing.
    pub vertex_map: VertexMap,
}

/// Cleans `mesh` as `options` say and reports what changed.
///
/// # Errors
/// [`SanitizeError`] for bad options; nothing is computed then.
pub fn sanitize(mesh: &Mesh, options: &SanitizeOptions) -> Result<Sanitized, SanitizeError> {
    let tol = options.degenerate_area;
    if !(tol.is_finite() && tol >= 0.0) {
        return Err(SanitizeError::BadTolerance(tol));
    }
    let mut report = SanitizeReport::default();
    let pool = mesh.pool();
    let rule = DegenerateRule::of_points(tol, pool.positions());

    // 1. Removals, keeping the first copy of duplicates.
    let mut seen = std::collections::HashSet::new();
    let mut kept: Vec<[u32; 3]> = Vec::with_capacity(pool.facet_count());
    for (i, f) in pool.facets().iter().enumerate() {
        let collapsed = f[0] == f[1] || f[1] == f[2] || f[0] == f[2];
        if collapsed && options.remove_collapsed {
            report.removed_collapsed += 1;
            continue;
        }
        if !collapsed && options.remove_degenerate && rule.is_degenerate(pool.facet(i).cross().length()) {
            report.removed_degenerate += 1;
            continue;
        }
        if options.remove_duplicates {
            let mut key = *f;
            key.sort_unstable();
            if !seen.insert(key) {
                report.removed_duplicates += 1;
                continue;
            }
        }
        kept.push(*f);
    }
    let (positions, facets, vertex_map) = compact(pool.positions(), kept, &mut report);
    let mut pool = VertexPool::from_indexed(positions, facets).expect("indices were remapped");

    // 2. Consistent orientation.
    if options.orient {
        let c = Connectivity::new(&pool);
        let flips = orientation_flips(&pool, &c, &mut report);
        if report.flipped_to_orient > 0 {
            pool = flipped(pool, |f| flips[f]);
        }
    }

    // 3. Closed components outward.
    if options.outward {
        let c = Connectivity::new(&pool);
        let turn = outward_turns(&pool, &c, &mut report);
        if report.components_turned_outward > 0 {
            let comp = c.facet_components().to_vec();
            pool = flipped(pool, |f| turn[comp[f] as usize]);
        }
    }
    Ok(Sanitized {
        mesh: Mesh::from_pool(pool),
        report,
        vertex_map,
    })
}

/// Drops unused vertices, keeping the order of the rest; returns the old →
/// new map with them.
fn compact(
    positions: &[DVec3],
    facets: Vec<[u32; 3]>,
    report: &mut SanitizeReport,
) -> (Vec<DVec3>, Vec<[u32; 3]>, VertexMap) {
    let mut used = vec![false; positions.len()];
    for f in &facets {
        for &v in f {
            used[v as usize] = true;
        }
    }
    let mut new_index = vec![None; positions.len()];
    let mut kept = Vec::with_capacity(positions.len());
    for (v, &p) in positions.iter().enumerate() {
        if used[v] {
            new_index[v] = Some(kept.len() as u32);
            kept.push(p);
        }
    }
    report.removed_vertices = positions.len() - kept.len();
    let facets = facets
        .into_iter()
        .map(|f| f.map(|v| new_index[v as usize].expect("a used vertex")))
        .collect();
    let map =
        VertexMap::from_new_indices(new_index, kept.len()).expect("compaction maps onto the kept vertices");
    (kept, facets, map)
}

fn flipped(pool: VertexPool, flip: impl Fn(usize) -> bool) -> VertexPool {
    let (positions, mut facets) = pool.into_parts();
    for (i, f) in facets.iter_mut().enumerate() {
        if flip(i) {
            f.swap(1, 2);
        }
    }
    VertexPool::from_indexed(positions, facets).expect("same indices")
}

/// Whether half-edge `h` runs from its lower to its higher vertex.
fn forward(pool: &VertexPool, h: usize) -> bool {
    let f = pool.facets()[h / 3];
    f[h % 3] < f[(h % 3 + 1) % 3]
}

fn orientation_flips(pool: &VertexPool, c: &Connectivity, report: &mut SanitizeReport) -> Vec<bool> {
    let n = pool.facet_count();
    let mut flip = vec![false; n];
    let mut visited = vec![false; n];
    let mut queue = VecDeque::new();
    let mut piece = Vec::new();
    for seed in 0..n {
        if visited[seed] {
            continue;
        }
        visited[seed] = true;
        queue.push_back(seed);
        piece.clear();
        let mut conflict = false;
        while let Some(f) = queue.pop_front() {
            piece.push(f);
            for s in 0..3 {
                let h = 3 * f + s;
                let Some(e) = c.halfedge_edge(h) else { continue };
                let &[a, b] = c.edge_halfedges().row(e as usize) else {
                    continue;
                };
                let other = if a as usize == h { b } else { a } as usize;
                let g = other / 3;
                // Consistent when the two sides run in opposite directions.
                let want = forward(pool, other) == (forward(pool, h) ^ flip[f]);
                if visited[g] {
                    conflict |= want != flip[g];
                } else {
                    visited[g] = true;
                    flip[g] = want;
                    queue.push_back(g);
                }
            }
        }
        let flipped = piece.iter().filter(|&&f| flip[f]).count();
        if 2 * flipped > piece.len() {
            for &f in &piece {
                flip[f] = !flip[f];
            }
        }
        report.flipped_to_orient += piece.iter().filter(|&&f| flip[f]).count();
        report.non_orientable_pieces += usize::from(conflict);
    }
    flip
}

fn outward_turns(pool: &VertexPool, c: &Connectivity, report: &mut SanitizeReport) -> Vec<bool> {
    let k = c.component_count();
    let comp = c.facet_components();
    let mut closed = vec![true; k];
    for e in 0..c.edge_count() {
        let row = c.edge_halfedges().row(e);
        let g = comp[row[0] as usize / 3] as usize;
        let consistent = row.len() == 2 && forward(pool, row[0] as usize) != forward(pool, row[1] as usize);
        if !consistent {
            closed[g] = false;
        }
    }
    for (f, tri) in pool.facets().iter().enumerate() {
        if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
            closed[comp[f] as usize] = false;
        }
    }
    // Per-component box centres, then volumes about them (one pass each).
    let mut lo = vec![DVec3::INFINITY; k];
    let mut hi = vec![DVec3::NEG_INFINITY; k];
    for (f, tri) in pool.facets().iter().enumerate() {
        let g = comp[f] as usize;
        for &v in tri {
            let p = pool.positions()[v as usize];
            lo[g] = lo[g].min(p);
            hi[g] = hi[g].max(p);
        }
    }
    // The sums of `measure`, one per component (its volume alone).
    let mut volume = vec![FacetSums::<f64>::new(false); k];
    let mut size = vec![0usize; k];
    for (f, &g) in comp.iter().enumerate() {
        let g = g as usize;
        let r = 0.5 * (lo[g] + hi[g]);
        let [a, b, c] = pool.facet(f).vertices.map(|p| p - r);
        volume[g].add(a, b, c);
        size[g] += 1;
    }
    let volume: Vec<f64> = volume.into_iter().map(|s| s.finish(DVec3::ZERO).volume).collect();
    let turn: Vec<bool> = (0..k).map(|g| closed[g] && volume[g] < 0.0).collect();
    for g in (0..k).filter(|&g| turn[g]) {
        report.components_turned_outward += 1;
        report.flipped_outward += size[g];
    }
    turn
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tetra(facets: Vec<[u32; 3]>) -> Mesh {
        let p = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
        Mesh::from_indexed(p, facets).unwrap()
    }

    #[test]
    fn fixes_one_flipped_facet_and_an_inward_surface() {
        let good = vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];
        let mut bad = good.clone();
        bad[2] = [1, 3, 2];
        let Sanitized {
            mesh: m, report: r, ..
        } = sanitize(&tetra(bad), &SanitizeOptions::ALL).unwrap();
        assert_eq!(r.flipped_to_orient, 1);
        assert_eq!(m.facets(), good.as_slice());
        let inward: Vec<[u32; 3]> = good.iter().map(|f| [f[0], f[2], f[1]]).collect();
        let Sanitized {
            mesh: m, report: r, ..
        } = sanitize(&tetra(inward), &SanitizeOptions::ALL).unwrap();
        assert_eq!((r.flipped_to_orient, r.components_turned_outward), (0, 1));
        assert!(m.measures().volume > 0.0);
    }

    #[test]
    fn removes_collapsed_duplicate_and_unused() {
        let f = vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2], [2, 1, 0], [0, 0, 1]];
        let Sanitized {
            mesh: m, report: r, ..
        } = sanitize(&tetra(f), &SanitizeOptions::REMOVE_ONLY).unwrap();
        assert_eq!((r.removed_collapsed, r.removed_duplicates), (1, 1));
        assert_eq!(m.pool().facet_count(), 4);
        assert!(m.connectivity().is_closed());
    }
}
