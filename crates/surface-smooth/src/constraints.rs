//! The vertices a [`Smoother`](crate::Smoother) keeps in place: the mask,
//! the fixed boundary and the feature lock.

use glam::DVec3;
use rayon::prelude::*;
use surface_core::Mesh;

use crate::{Boundary, SmoothOptions};

/// Facets or edges per parallel task.
const MIN_LEN: usize = 1 << 12;

/// The vertices that stay in place under `options` (original indices).
///
/// Every smoother computes them again, since feature-angle pins depend on
/// the positions; with a feature angle, the facet normals are computed once
/// each (an edge reads two) and the edges are judged in parallel.
pub(crate) fn pins(mesh: &Mesh, options: &SmoothOptions) -> Vec<bool> {
    let n = mesh.positions().len();
    let mut pinned: Vec<bool> = match &options.mask {
        Some(mask) => mask.iter().map(|&m| !m).collect(),
        None => vec![false; n],
    };
    if options.boundary == Boundary::Free && options.feature_angle.is_none() {
        // No edge pins anything.
        return pinned;
    }
    let c = mesh.connectivity();
    let cos_limit = options.feature_angle.map(|deg| deg.to_radians().cos());
    // Per facet: its unit normal, and for each side whether it runs from
    // the lower vertex index to the higher, together so that an edge reads
    // each of its two facets once.
    let facets: Vec<(Option<DVec3>, u8)> = if cos_limit.is_some() {
        mesh.facets()
            .par_iter()
            .enumerate()
            .with_min_len(MIN_LEN)
            .map(|(f, t)| {
                let rising = (0..3).fold(0u8, |bits, s| bits | u8::from(t[s] < t[(s + 1) % 3]) << s);
                (mesh.facet(f).try_normal(), rising)
            })
            .collect()
    } else {
        Vec::new()
    };
    let halfedges = c.edge_halfedges();
    let pins_ends: Vec<bool> = (0..c.edges().len())
        .into_par_iter()
        .with_min_len(MIN_LEN)
        .map(|e| {
            let halves = halfedges.row(e);
            match halves.len() {
                1 => options.boundary == Boundary::Fixed,
                2 => cos_limit.is_some_and(|limit| {
                    let [h, k] = [halves[0], halves[1]].map(|h| h as usize);
                    let ((nf, rf), (ng, rg)) = (facets[h / 3], facets[k / 3]);
                    match (nf, ng) {
                        (Some(nf), Some(ng)) => {
                            // Two facets that run the edge the same way are
                            // misoriented: compare against the flipped normal.
                            let same_way = (rf >> (h % 3)) & 1 == (rg >> (k % 3)) & 1;
                            let ng = if same_way { -ng } else { ng };
                            nf.dot(ng) < limit
                        }
                        _ => false,
                    }
                }),
                _ => cos_limit.is_some(),
            }
        })
        .collect();
    for (&[a, b], _) in c.edges().iter().zip(&pins_ends).filter(|(_, pin)| **pin) {
        pinned[a as usize] = true;
        pinned[b as usize] = true;
    }
    pinned
}

#[cfg(test)]
mod tests {
    use surface_testkit::{jittered, uv_sphere};

    use super::*;

    /// The pins edge by edge, one facet normal at a time: the reference.
    fn reference(mesh: &Mesh, options: &SmoothOptions) -> Vec<bool> {
        let c = mesh.connectivity();
        let mut pinned: Vec<bool> = match &options.mask {
            Some(mask) => mask.iter().map(|&m| !m).collect(),
            None => vec![false; mesh.positions().len()],
        };
        let cos_limit = options.feature_angle.map(|deg| deg.to_radians().cos());
        for (e, &[a, b]) in c.edges().iter().enumerate() {
            let halves = c.edge_halfedges().row(e);
            let pin = match halves.len() {
                1 => options.boundary == Boundary::Fixed,
                2 => cos_limit.is_some_and(|limit| {
                    let [h, k] = [halves[0] as usize, halves[1] as usize];
                    let (Some(nf), Some(ng)) =
                        (mesh.facet(h / 3).try_normal(), mesh.facet(k / 3).try_normal())
                    else {
                        return false;
                    };
                    let rises = |h: usize| {
                        let t = mesh.facets()[h / 3];
                        t[h % 3] < t[(h % 3 + 1) % 3]
                    };
                    let ng = if rises(h) == rises(k) { -ng } else { ng };
                    nf.dot(ng) < limit
                }),
                _ => cos_limit.is_some(),
            };
            if pin {
                pinned[a as usize] = true;
                pinned[b as usize] = true;
            }
        }
        pinned
    }

    #[test]
    fn pins_match_the_edge_by_edge_reference() {
        // A noisy sphere with a hole, a flipped facet, a fin on one edge (a
        // non-manifold edge) and a facet collapsed to a point.
        let base = uv_sphere(30, 40);
        let mut p = jittered(&base, 0.01, 4);
        let mut f = base.facets().to_vec();
        f.remove(7);
        let flipped = f.len() / 3;
        f[flipped].swap(0, 1);
        let [a, b, _] = f[f.len() / 2];
        p.push(DVec3::splat(3.0));
        f.push([a, b, (p.len() - 1) as u32]);
        f.push([a, a, a]);
        let mesh = Mesh::from_indexed(p, f).unwrap();
        let n = mesh.positions().len();
        let mask: Vec<bool> = (0..n).map(|v| v % 11 != 0).collect();
        let mut pinning = 0;
        for boundary in [Boundary::Free, Boundary::Fixed] {
            for angle in [None, Some(0.0), Some(5.0), Some(20.0), Some(90.0), Some(180.0)] {
                for mask in [None, Some(mask.clone())] {
                    let mut options = SmoothOptions::NONE.with_boundary(boundary);
                    options.feature_angle = angle;
                    options.mask = mask;
                    let pins = pins(&mesh, &options);
                    assert_eq!(pins, reference(&mesh, &options), "{boundary:?} {angle:?}");
                    pinning += usize::from(pins.iter().any(|&p| p));
                }
            }
        }
        assert!(pinning >= 20, "most cases pin something");
    }
}
