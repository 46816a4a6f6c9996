//! Quality figures of a result: edge lengths, angles, and the Hausdorff
//! distance to the input, defined as the peers' harness defines them so the
//! figures compare.

use glam::DVec3;
use rayon::prelude::*;
use surface_bvh::Bvh;
use surface_core::Mesh;

use crate::RemeshError;
use crate::edit::EditMesh;

/// Edge lengths and smallest angles of a mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct Quality {
    /// The number of edges.
    pub edges: usize,
    /// The shortest edge.
    pub min_edge: f64,
    /// The mean edge length.
    pub mean_edge: f64,
    /// The longest edge.
    pub max_edge: f64,
    /// The share of edges with length in [0.8, 1.33] × the target, when
    /// there is one.
    pub edges_in_band: Option<f64>,
    /// The smallest angle of any facet, in degrees.
    pub min_angle_degrees: f64,
    /// The share of facets whose smallest angle is at least 30°.
    pub min_angle_at_least_30: f64,
}

impl Quality {
    /// The figures of `mesh`, the band taken around `target` when given.
    #[must_use]
    pub fn of(mesh: &Mesh, target: Option<f64>) -> Self {
        let p = mesh.positions();
        let edges = mesh.connectivity().edges();
        let lengths: Vec<f64> = edges
            .iter()
            .map(|&[a, b]| p[a as usize].distance(p[b as usize]))
            .collect();
        let (mut min_edge, mut max_edge, mut sum) = (f64::INFINITY, 0.0f64, 0.0);
        for &l in &lengths {
            min_edge = min_edge.min(l);
            max_edge = max_edge.max(l);
            sum += l;
        }
        let edges_in_band = target.map(|t| {
            let inside = lengths.iter().filter(|&&l| l >= 0.8 * t && l <= 1.33 * t).count();
            share(inside, lengths.len())
        });
        let mut min_angle = 180.0f64;
        let mut good = 0;
        for &[a, b, c] in mesh.facets() {
            let m = smallest_angle_degrees(p[a as usize], p[b as usize], p[c as usize]);
            min_angle = min_angle.min(m);
            good += usize::from(m >= 30.0);
        }
        Self {
            edges: lengths.len(),
            min_edge: if lengths.is_empty() { 0.0 } else { min_edge },
            mean_edge: if lengths.is_empty() {
                0.0
            } else {
                sum / lengths.len() as f64
            },
            max_edge,
            edges_in_band,
            min_angle_degrees: if mesh.facets().is_empty() { 0.0 } else { min_angle },
            min_angle_at_least_30: share(good, mesh.facets().len()),
        }
    }
}

/// `part / whole`, 0 for an empty whole.
fn share(part: usize, whole: usize) -> f64 {
    if whole == 0 {
        0.0
    } else {
        part as f64 / whole as f64
    }
}

/// A triangle's smallest angle, in degrees (0 for a degenerate one).
#[must_use]
pub fn smallest_angle_degrees(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let angle = |p: DVec3, q: DVec3, r: DVec3| {
        let (u, v) = (q - p, r - p);
        u.cross(v).length().atan2(u.dot(v)).to_degrees()
    };
    angle(a, b, c).min(angle(b, c, a)).min(angle(c, a, b))
}

/// The mean length of the live edges of `edit`.
pub(crate) fn mean_edge_length(edit: &EditMesh) -> f64 {
    let (mut sum, mut count) = (0.0, 0usize);
    for h in edit.edges() {
        sum += edit.edge_length(h);
        count += 1;
    }
    if count == 0 { 0.0 } else { sum / count as f64 }
}

/// The largest distance from a vertex of `from` to the surface of `tree`.
fn one_sided(from: &Mesh, tree: &Bvh) -> f64 {
    from.positions()
        .par_iter()
        .map(|&p| tree.closest_point(p).map_or(0.0, |c| c.distance))
        .reduce(|| 0.0, f64::max)
}

/// The two-sided Hausdorff distance between `input` (with its tree) and
/// `output`: the largest distance from a vertex of either to the other's
/// surface.
///
/// # Errors
/// [`RemeshError::Tree`] when the output's tree cannot be built.
pub fn hausdorff(input: &Mesh, input_tree: &Bvh, output: &Mesh) -> Result<f64, RemeshError> {
    if output.facets().is_empty() {
        return Ok(0.0);
    }
    let output_tree = Bvh::new(output).map_err(|e| RemeshError::Tree(e.to_string()))?;
    Ok(one_sided(output, input_tree).max(one_sided(input, &output_tree)))
}
