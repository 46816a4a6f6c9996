//! The target edge length at each vertex: one length everywhere, or an
//! adaptive size from the input's curvature.
//!
//! The adaptive size follows the chord-error rule of Dunyach et al.,
//! "Adaptive remeshing for real-time mesh deformation" (Eurographics 2013),
//! which PMP's adaptive remeshing also uses: an edge of length `l` on a
//! circle of radius `r` deviates from it by `l² / (8 r)`, so the longest edge
//! that keeps the deviation below `ε` is `√(8 ε r)`. The curvature is the
//! larger principal curvature `|H| + √(H² − K)`, from the cotangent mean
//! curvature and the angle defect, averaged once over each vertex's
//! neighbours; feature vertices take their non-feature neighbours' value.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use glam::DVec3;
use surface_core::Mesh;

use crate::edit::{EditMesh, prev};

/// An edge length that follows the curvature, between bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveSize {
    /// The shortest edge, as a multiple of the target length.
    pub min_factor: f64,
    /// The longest edge, as a multiple of the target length.
    pub max_factor: f64,
    /// The largest deviation of an edge from the curved surface, as a
    /// multiple of the target length.
    pub tolerance_factor: f64,
}

impl AdaptiveSize {
    /// Between `min_factor` and `max_factor` times the target, with edges
    /// that leave the surface by at most 4% of the target (so that an edge
    /// of the target length fits a radius of about 3 target lengths).
    #[must_use]
    pub fn between(min_factor: f64, max_factor: f64) -> Self {
        Self {
            min_factor,
            max_factor,
            tolerance_factor: 0.04,
        }
    }

    /// The option's checks.
    pub(crate) fn validate(&self) -> Result<(), crate::RemeshError> {
        let ok = self.min_factor.is_finite()
            && self.min_factor > 0.0
            && self.max_factor.is_finite()
            && self.max_factor >= self.min_factor
            && self.tolerance_factor.is_finite()
            && self.tolerance_factor > 0.0;
        if ok {
            Ok(())
        } else {
            Err(crate::RemeshError::BadOption {
                option: "adaptive size",
                requirement: "0 < minimum ≤ maximum, both finite, and a positive tolerance",
            })
        }
    }
}

/// The target edge length per vertex of an [`EditMesh`] under edit.
#[derive(Clone, Debug)]
pub(crate) struct Sizing {
    /// The length everywhere, when the size is uniform.
    uniform: Option<f64>,
    /// Per vertex of the mesh under edit, its size (adaptive only).
    size: Vec<f64>,
    /// Per vertex of the input, its size (adaptive only), interpolated at
    /// projected positions.
    input_size: Vec<f64>,
}

impl Sizing {
    /// The sizing of `edit` (still the input, its corners locked) for
    /// `target`, graded away from short fixed feature edges by `grading`
    /// when given.
    pub(crate) fn new(
        edit: &EditMesh,
        target: f64,
        adaptive: Option<&AdaptiveSize>,
        grading: Option<f64>,
    ) -> Self {
        let n = edit.positions.len();
        let mut size = match adaptive {
            Some(a) => {
                let tolerance = a.tolerance_factor * target;
                let (lo, hi) = (a.min_factor * target, a.max_factor * target);
                max_curvature(edit)
                    .iter()
                    .map(|&k| {
                        if k > 0.0 {
                            (8.0 * tolerance / k).sqrt().clamp(lo, hi)
                        } else {
                            hi
                        }
                    })
                    .collect()
            }
            None => vec![target; n],
        };
        let forced = grading.is_some_and(|g| grade_from_fixed_edges(edit, &mut size, g));
        if adaptive.is_none() && !forced {
            return Self {
                uniform: Some(target),
                size: Vec::new(),
                input_size: Vec::new(),
            };
        }
        Self {
            uniform: None,
            input_size: size.clone(),
            size,
        }
    }

    /// The target length of the edge from `a` to `b`.
    #[inline]
    pub(crate) fn edge_target(&self, a: u32, b: u32) -> f64 {
        self.uniform
            .unwrap_or_else(|| 0.5 * (self.size[a as usize] + self.size[b as usize]))
    }

    /// Records the size of `m`, created at the midpoint of `a` and `b`.
    pub(crate) fn push_midpoint(&mut self, m: u32, a: u32, b: u32) {
        if self.uniform.is_none() {
            debug_assert_eq!(m as usize, self.size.len());
            let s = 0.5 * (self.size[a as usize] + self.size[b as usize]);
            self.size.push(s);
        }
    }

    /// Sets the size of `v`, projected to `point` on facet `facet` of the
    /// input, from the input's sizes at that facet's corners.
    pub(crate) fn project(&mut self, v: u32, input: &Mesh, facet: usize, point: DVec3) {
        if self.uniform.is_some() {
            return;
        }
        let [a, b, c] = input.facets()[facet];
        let p = input.positions();
        let w = barycentric(point, p[a as usize], p[b as usize], p[c as usize]);
        let s = &self.input_size;
        self.size[v as usize] = w[0] * s[a as usize] + w[1] * s[b as usize] + w[2] * s[c as usize];
    }
}

/// Lowers `size` near the feature edges that cannot change (both ends
/// locked) and are shorter than the size there: such an edge forces its
/// length on the facets along it, so the size grows from it by `grading`
/// times the distance (a multi-source Dijkstra over the edges), and the
/// facets between a short fixed edge and the target size keep their
/// angles. Returns whether any size was lowered.
fn grade_from_fixed_edges(edit: &EditMesh, size: &mut [f64], grading: f64) -> bool {
    let mut heap = BinaryHeap::new();
    for h in edit.edges() {
        let (a, b) = (edit.tail(h), edit.head(h));
        if edit.is_feature(h) && edit.is_locked(a) && edit.is_locked(b) {
            let l = edit.edge_length(h);
            for v in [a, b] {
                if l < size[v as usize] {
                    size[v as usize] = l;
                    heap.push(Reverse((Key(l), v)));
                }
            }
        }
    }
    let lowered = !heap.is_empty();
    while let Some(Reverse((Key(s), v))) = heap.pop() {
        if s > size[v as usize] {
            continue;
        }
        let p = edit.position(v);
        for w in edit.neighbours(v) {
            let candidate = s + grading * p.distance(edit.position(w));
            if candidate < size[w as usize] {
                size[w as usize] = candidate;
                heap.push(Reverse((Key(candidate), w)));
            }
        }
    }
    lowered
}

/// An `f64` ordered by `total_cmp`, for the heap.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Key(f64);

impl Eq for Key {}

impl PartialOrd for Key {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}

impl Ord for Key {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0)
    }
}

/// The barycentric coordinates of `p` (on or near the triangle) in `abc`,
/// clamped to the triangle; equal thirds for a degenerate one.
fn barycentric(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> [f64; 3] {
    let (v0, v1, v2) = (b - a, c - a, p - a);
    let (d00, d01, d11) = (v0.dot(v0), v0.dot(v1), v1.dot(v1));
    let (d20, d21) = (v2.dot(v0), v2.dot(v1));
    let denom = d00 * d11 - d01 * d01;
    if denom.is_nan() || denom <= 0.0 {
        return [1.0 / 3.0; 3];
    }
    let v = ((d11 * d20 - d01 * d21) / denom).clamp(0.0, 1.0);
    let w = ((d00 * d21 - d01 * d20) / denom).clamp(0.0, 1.0 - v);
    [1.0 - v - w, v, w]
}

/// Per vertex, the larger principal curvature magnitude (see the module
/// docs), 0 for dead vertices.
fn max_curvature(edit: &EditMesh) -> Vec<f64> {
    let n = edit.positions.len();
    let mut raw = vec![0.0; n];
    for v in 0..n as u32 {
        if !edit.is_vertex_alive(v) || edit.is_feature_vertex(v) {
            continue;
        }
        let p = edit.position(v);
        let (mut area, mut angle, mut laplace) = (0.0, 0.0, DVec3::ZERO);
        for h in edit.outgoing(v) {
            let (b, c) = (edit.position(edit.head(h)), edit.position(edit.tail(prev(h))));
            let (e1, e2) = (b - p, c - p);
            area += e1.cross(e2).length() / 6.0;
            angle += e1.angle_between(e2);
            // Cotangents of the angles at c (opposite p-b) and at b (opposite p-c).
            laplace += cot(p - c, b - c) * (b - p) + cot(p - b, c - b) * (c - p);
        }
        if area.is_nan() || area <= 0.0 {
            continue;
        }
        let defect = if edit.is_boundary_vertex(v) {
            std::f64::consts::PI
        } else {
            std::f64::consts::TAU
        };
        let k = (defect - angle) / area;
        let h = (laplace / (4.0 * area)).length();
        let kmax = h + (h * h - k).max(0.0).sqrt();
        raw[v as usize] = if kmax.is_finite() { kmax } else { 0.0 };
    }
    // One averaging pass; feature vertices take their plain neighbours' mean.
    (0..n as u32)
        .map(|v| {
            if !edit.is_vertex_alive(v) {
                return 0.0;
            }
            let own = (!edit.is_feature_vertex(v)).then(|| raw[v as usize]);
            let (mut sum, mut count) = (own.unwrap_or(0.0), usize::from(own.is_some()));
            for w in edit.neighbours(v) {
                if !edit.is_feature_vertex(w) {
                    sum += raw[w as usize];
                    count += 1;
                }
            }
            if count > 0 { sum / count as f64 } else { 0.0 }
        })
        .collect()
}

/// The cotangent of the angle between `a` and `b`, 0 when they are parallel.
fn cot(a: DVec3, b: DVec3) -> f64 {
    let s = a.cross(b).length();
    if s > 0.0 { a.dot(b) / s } else { 0.0 }
}
