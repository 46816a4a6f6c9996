//! Tangential relaxation with projection onto the input (the smoothing step
//! of Botsch & Kobbelt 2004).
//!
//! Each step moves every free vertex toward the area-weighted centroid of
//! its facets (as PMP's remesher does), within its tangent plane, and then to the closest point of the input
//! surface (surface-bvh's exact closest point). A vertex inside a feature
//! polyline moves to the midpoint of its two polyline neighbours, which
//! stays on the straight piece of input polyline they lie on; corners stay.
//! A vertex whose closest input point lies on a facet facing away from it
//! (across a wall thinner than the edges) does not move.
//! Targets are computed for all vertices at once (in parallel, so the
//! result does not depend on the thread count); moves are then applied in
//! vertex order, each only if no facet around the vertex folds.

use glam::DVec3;
use rayon::prelude::*;
use surface_bvh::Bvh;
use surface_core::Mesh;

use crate::edit::{EditMesh, prev};
use crate::ops::EditLimits;
use crate::sizing::Sizing;

/// Where a vertex should go in one step.
#[derive(Clone, Copy, Debug)]
enum Target {
    /// Nowhere: locked, dead, or nothing to do.
    Stay,
    /// Along its feature line, to this point.
    Feature(DVec3),
    /// To this point, on this facet of the input.
    Surface(DVec3, usize),
}

/// Runs `steps` relaxation steps.
pub(crate) fn relax(
    edit: &mut EditMesh,
    sizing: &mut Sizing,
    input: &Mesh,
    tree: &Bvh,
    steps: usize,
    limits: &EditLimits,
) {
    for _ in 0..steps {
        let targets: Vec<Target> = (0..edit.positions.len() as u32)
            .into_par_iter()
            .map(|v| target(edit, input, tree, v))
            .collect();
        for (v, t) in targets.into_iter().enumerate() {
            let v = v as u32;
            match t {
                Target::Stay => {}
                Target::Feature(q) => {
                    if move_is_ok(edit, v, q, limits) {
                        edit.set_position(v, q);
                    }
                }
                Target::Surface(q, facet) => {
                    if move_is_ok(edit, v, q, limits) {
                        edit.set_position(v, q);
                        sizing.project(v, input, facet, q);
                    }
                }
            }
        }
    }
}

/// Where vertex `v` should go (see the module docs).
fn target(edit: &EditMesh, input: &Mesh, tree: &Bvh, v: u32) -> Target {
    if !edit.is_vertex_alive(v) || edit.is_locked(v) {
        return Target::Stay;
    }
    let p = edit.position(v);
    if edit.is_feature_vertex(v) {
        let ends = edit.feature_neighbours(v);
        return match ends[..] {
            [a, b] => Target::Feature(0.5 * (edit.position(a) + edit.position(b))),
            _ => Target::Stay,
        };
    }
    // The area-weighted centroid of the facets around v.
    let (mut sum, mut weight) = (DVec3::ZERO, 0.0);
    for h in edit.outgoing(v) {
        let (b, c) = (edit.position(edit.head(h)), edit.position(edit.tail(prev(h))));
        let area = (b - p).cross(c - p).length();
        sum += area * (p + b + c) / 3.0;
        weight += area;
    }
    if weight.is_nan() || weight <= 0.0 {
        return Target::Stay;
    }
    let d = sum / weight - p;
    let n = edit.vertex_normal(v);
    let q = p + d - n * d.dot(n);
    // Onto the input, unless the closest point is on a facet facing away
    // (the other side of a wall thinner than the edges): the vertex stays.
    match tree.closest_point(q) {
        Some(c) if facing(input, c.facet, n) => Target::Surface(c.point, c.facet),
        _ => Target::Stay,
    }
}

/// Whether facet `f` of `input` faces the same way as `n` (within 90°).
fn facing(input: &Mesh, f: usize, n: DVec3) -> bool {
    let [a, b, c] = input.facets()[f].map(|v| input.positions()[v as usize]);
    (b - a).cross(c - a).dot(n) > 0.0
}

/// Whether moving `v` to `q` keeps every facet around it acceptable, and
/// its old place near the facets around it (`limits.max_deviation` is in
/// the mesh's units here).
fn move_is_ok(edit: &EditMesh, v: u32, q: DVec3, limits: &EditLimits) -> bool {
    let cos = limits.max_normal_turn.cos();
    edit.outgoing(v)
        .all(|h| edit.facet_survives_move(h, v, q, cos, limits.min_quality))
        && (limits.max_deviation.is_infinite()
            || edit.move_deviation(v, q, edit.position(v)) <= limits.max_deviation)
}
