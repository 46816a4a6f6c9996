//! The enclosed volume and the surface centroid from the engine's own arrays,
//! for volume preservation: each facet once, from its owner, as the
//! degenerate test takes them (its fused facets, with the winding recorded in
//! [`FLIPPED`], then its fallback list), so that the reads follow the
//! locality order. In the caller's order the corners of consecutive facets lie
//! anywhere in memory, and the sums would cost more than the applications
//! (figures in `docs/benchmarks.md`).

use glam::DVec3;
use surface_core::measure;

use super::{CHUNK, FLIPPED, Fused, P4, Uniform, vertex};

impl Uniform {
    /// The signed volume enclosed by the facets at the engine-order positions
    /// `at`, summed about the reference point `r` (near the surface, for
    /// precision), and, if `centroid`, the area-weighted centroid of the
    /// surface (else `r`): the per-facet sums and chunk reduction of
    /// [`measure::volume_and_centroid`], over chunks of vertices in engine
    /// order. Collapsed facets, of zero volume and area, are left out.
    ///
    /// # Panics
    /// If `at` does not hold one position per vertex.
    pub(crate) fn volume(&self, at: &[P4], r: DVec3, centroid: bool) -> (f64, DVec3) {
        let n = self.order.len();
        assert_eq!(at.len(), n, "one position per vertex");
        let corner = |s: u32| DVec3::from(at[vertex(s)]) - r;
        let (sums, _) = measure::sum_in_chunks::<f64, ()>(n.div_ceil(CHUNK), centroid, |c, sums| {
            let start = c * CHUNK;
            for (k, &pi) in at[start..((c + 1) * CHUNK).min(n)].iter().enumerate() {
                let i = start + k;
                let p = DVec3::from(pi) - r;
                let flags = self.flags[i];
                let row = &self.neighbours[self.offsets[i] as usize..self.offsets[i + 1] as usize];
                for bit in 0..2 {
                    if Fused::from(flags) & (1 << bit) != 0 {
                        let (q, s) = (corner(row[bit]), corner(row[bit + 1]));
                        if flags & (FLIPPED << bit) != 0 {
                            sums.add(p, s, q);
                        } else {
                            sums.add(p, q, s);
                        }
                    }
                }
                for &[_, b, c] in
                    &self.owned[self.owned_offsets[i] as usize..self.owned_offsets[i + 1] as usize]
                {
                    sums.add(p, corner(b), corner(c));
                }
            }
        });
        let v = sums.finish(r);
        (v.volume, v.centroid)
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec3;
    use surface_testkit::{Rng, uv_sphere};

    use super::*;

    #[test]
    fn the_owners_sums_give_the_facets_volume_and_centroid() {
        // The facets shuffled and their corners rotated, so that owners meet
        // their wedges in both directions.
        let sphere = uv_sphere(40, 60);
        let mut rng = Rng::new(3);
        let mut facets = sphere.facets().to_vec();
        for k in (1..facets.len()).rev() {
            facets.swap(k, (rng.unit() * (k + 1) as f64) as usize % (k + 1));
            facets[k].rotate_left((rng.unit() * 3.0) as usize % 3);
        }
        let mesh =
            surface_core::Mesh::from_indexed(sphere.positions().to_vec(), facets).expect("a valid mesh");
        let n = mesh.positions().len();
        let noisy: Vec<DVec3> = mesh
            .positions()
            .iter()
            .map(|&p| 1.5 * p + 0.02 * rng.direction() + DVec3::new(3.0, -1.0, 2.0))
            .collect();
        // Pinned vertices test their facets in the fallback list, the others
        // mostly in their updates, against their winding or along it.
        for pinned_every in [0, 3] {
            let pinned: Vec<bool> = (0..n)
                .map(|v| pinned_every > 0 && v % pinned_every == 0)
                .collect();
            let u = Uniform::new(&mesh, &pinned);
            let mut at = vec![P4::ZERO; n];
            assert!(u.gather(&noisy, &mut at));
            let r = DVec3::new(3.1, -0.9, 2.2);
            // The reference: every facet of the mesh, in its winding.
            let (mut v6, mut a2, mut w) = (0.0, 0.0, DVec3::ZERO);
            for f in mesh.facets() {
                let [p, q, s] = f.map(|i| noisy[i as usize] - r);
                v6 += p.dot(q.cross(s));
                let twice = (q - p).cross(s - p).length();
                a2 += twice;
                w += (p + q + s) * twice;
            }
            let (volume, centre) = u.volume(&at, r, true);
            assert!(
                (volume - v6 / 6.0).abs() <= 1e-12 * volume.abs(),
                "{volume} against {}",
                v6 / 6.0
            );
            let expected = r + w / (3.0 * a2);
            assert!(
                (centre - expected).length() <= 1e-12 * 4.0,
                "{centre} against {expected}"
            );
            assert_eq!(u.volume(&at, r, false), (volume, r));
        }
    }
}
