//! The uniform-Laplacian smoothing of [`Explicit`](crate::Explicit) and
//! [`Taubin`](crate::Taubin) written plainly, independently of the engine
//! (`uniform.rs` and its modules): the specification that the property tests
//! of `smooth/against_reference.rs` hold the engine to.

use glam::DVec3;

/// What a run of the reference gives: the positions, and the numbers of
/// [`Status::Degenerate`](crate::Status::Degenerate) and
/// [`SmoothReport::pinned_vertices`](crate::SmoothReport::pinned_vertices).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Outcome {
    /// The positions after the last application.
    pub(crate) positions: Vec<DVec3>,
    /// The most facets degenerate at the input of one application.
    pub(crate) worst: usize,
    /// The applications whose input has a degenerate facet.
    pub(crate) steps: usize,
    /// The vertices that never move: pinned, or without a facet that
    /// repeats no vertex.
    pub(crate) still: usize,
}

/// The rule. One application per entry of `factors` (λ for every step of
/// the explicit method; λ, μ, λ, μ, … for Taubin), each from the positions
/// the previous one left, all vertices at once:
///
/// - A facet is *degenerate* at the current positions `x` when it repeats a
///   vertex (collapsed: then in every step), or when its doubled area
///   squared `|(x_a − x_b) × (x_a − x_c)|²` is NaN or at most
///   `(2 · degenerate_area · d²)²` (its area at most `degenerate_area · d²`),
///   `d` being the diagonal of the box of the *mesh's* positions (fixed for
///   the run). At `degenerate_area = 0` an exactly flat facet is therefore
///   degenerate.
/// - The neighbours `N(i)` of vertex `i` are the distinct other vertices that
///   share a non-degenerate facet with it: an edge counts once however many
///   facets hold it (boundary and non-manifold edges weigh as any other),
///   and not at all if only degenerate facets hold it.
/// - A vertex moves unless it is pinned (`pinned`, the mask, the fixed
///   boundary and the feature lock, computed once before the run) or `N(i)`
///   is empty (isolated vertices, and vertices whose every facet is
///   degenerate, stay put): `x_i ← x_i + f · (mean_{j ∈ N(i)} x_j − x_i)`.
pub(crate) fn smooth(
    facets: &[[u32; 3]],
    mesh_positions: &[DVec3],
    pinned: &[bool],
    factors: &[f64],
    degenerate_area: f64,
) -> Outcome {
    let (lo, hi) = mesh_positions
        .iter()
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), &p| {
            (lo.min(p), hi.max(p))
        });
    let d2 = (hi - lo).length_squared();
    let limit = (2.0 * degenerate_area * d2).powi(2);
    let collapsed = |[a, b, c]: [u32; 3]| a == b || b == c || a == c;
    let mut x = mesh_positions.to_vec();
    let mut out = Outcome {
        positions: Vec::new(),
        worst: 0,
        steps: 0,
        still: 0,
    };
    for &f in factors {
        let mut neighbours = vec![Vec::new(); x.len()];
        let mut degenerate = 0;
        for &t in facets {
            let [a, b, c] = t.map(|v| x[v as usize]);
            let area2 = (a - b).cross(a - c).length_squared();
            if collapsed(t) || area2.is_nan() || area2 <= limit {
                degenerate += 1;
                continue;
            }
            for (i, j) in [(0, 1), (1, 2), (2, 0)] {
                neighbours[t[i] as usize].push(t[j]);
                neighbours[t[j] as usize].push(t[i]);
            }
        }
        if degenerate > 0 {
            out.worst = out.worst.max(degenerate);
            out.steps += 1;
        }
        let next = (0..x.len())
            .map(|i| {
                let n = &mut neighbours[i];
                n.sort_unstable();
                n.dedup();
                if pinned[i] || n.is_empty() {
                    return x[i];
                }
                let mean = n.iter().map(|&j| x[j as usize]).sum::<DVec3>() / n.len() as f64;
                x[i] + f * (mean - x[i])
            })
            .collect();
        x = next;
    }
    let mut touched = vec![false; x.len()];
    for &v in facets.iter().filter(|&&t| !collapsed(t)).flatten() {
        touched[v as usize] = true;
    }
    out.still = (0..x.len()).filter(|&i| pinned[i] || !touched[i]).count();
    out.positions = x;
    out
}
