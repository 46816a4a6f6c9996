//! The fast winding number at points far from the mesh (beyond the crate's
//! `far::FAR` half-extents of its box): the walk of `WindingNumbers::fast`
//! with its distances compared and its far fields evaluated in coordinates
//! scaled by a power of two (`FarField::evaluate_far`), and near leaves
//! summed by `solid_angle_far`. In plain coordinates the squared distance
//! overflows from `10¹⁵⁴` and the far field's cubic terms from `10¹⁰²`,
//! which made the winding number NaN.

use std::f64::consts::PI;

use glam::DVec3;

use super::{NO_FAR, WindingNumbers};
use crate::far::{solid_angle_far, unit_scaled};

impl WindingNumbers {
    /// `fast(q, beta)` for a far, finite `q`: the same nodes and terms in
    /// the same order, with a node taken as far when `|p̃ − q| > β r` as
    /// there, tested on `p̃ − q` scaled to unit size.
    pub(super) fn fast_far(&self, q: DVec3, beta: f64) -> f64 {
        let nodes = &self.nodes[..];
        let facets = self.bvh.leaf_facets();
        let beta2 = beta * beta;
        let mut total = 0.0;
        let mut exact = 0.0;
        let mut i = 0;
        while let Some(n) = nodes.get(i) {
            if n.far != NO_FAR {
                let r = n.center - q;
                if r != DVec3::ZERO {
                    let (unit, s) = unit_scaled(r);
                    if unit.length_squared() > beta2 * n.radius_squared * s * s {
                        total += self.far[n.far as usize].evaluate_far(unit, s);
                        i = n.next as usize;
                        continue;
                    }
                }
            }
            if n.count > 0 {
                let start = n.first as usize;
                for f in &facets[start..start + n.count as usize] {
                    exact += solid_angle_far(q, f.corners);
                }
                i = n.next as usize;
            } else {
                i += 1;
            }
        }
        total + exact / (4.0 * PI)
    }
}
