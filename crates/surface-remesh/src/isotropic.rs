//! Isotropic remeshing: Botsch & Kobbelt, "A remeshing approach to
//! multiresolution modeling" (SGP 2004).
//!
//! Each of a fixed number of iterations splits the edges longer than 4/3 of
//! the target length at their midpoints, collapses those shorter than 4/5
//! of it (when no edge of the result is long), flips edges toward valence 6
//! (4 on the boundary), and relaxes the vertices tangentially, projecting
//! them back onto the input through its AABB tree. Feature polylines are
//! split and collapsed only along themselves, and their corners never move
//! (see `features.rs`). Every pass visits a snapshot of the edges, so every
//! loop is bounded.

use glam::DVec3;
use surface_bvh::Bvh;
use surface_core::{Mesh, VertexMap};

use crate::edit::EditMesh;
use crate::ops::EditLimits;
use crate::quality::{Quality, hausdorff, smallest_angle_degrees};
use crate::relax::relax;
use crate::sizing::{AdaptiveSize, Sizing};
use crate::{FeatureOptions, RemeshError};

/// The target edge length.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum EdgeLength {
    /// A length in the mesh's units.
    Absolute(f64),
    /// A multiple of the input's mean edge length.
    Relative(f64),
}

/// How to remesh.
#[derive(Clone, Debug, PartialEq)]
pub struct RemeshOptions {
    /// The target edge length.
    pub edge_length: EdgeLength,
    /// Which edges are kept as feature polylines.
    pub features: FeatureOptions,
    /// The number of split–collapse–flip–relax iterations.
    pub iterations: usize,
    /// Tangential relaxation steps per iteration.
    pub relaxation_steps: usize,
    /// A size from curvature instead of one length everywhere.
    pub adaptive: Option<AdaptiveSize>,
    /// Near a feature edge that must stay (both ends are corners) and is
    /// shorter than the target, the size is that edge's length, growing
    /// with the distance from it at this rate (0.5: by half the distance),
    /// so that the facets along it keep their angles; `None` for one size
    /// everywhere.
    pub grading: Option<f64>,
    /// The geometric limits of every edit.
    pub limits: EditLimits,
    /// The most facets the result may have; a target that would make more
    /// is refused before any work.
    pub max_facets: usize,
    /// When the input has no crossing facets, check after every iteration
    /// that the result has none either, undoing the iteration and stopping
    /// when it has.
    pub prevent_crossings: bool,
}

impl RemeshOptions {
    /// The input's mean edge length everywhere; features sharper than 45°,
    /// tips and the boundary kept ([`FeatureOptions::SHARP_45`]); 10
    /// iterations of 3 relaxation steps; no operation moving the surface by
    /// more than 0.2% of the box diagonal ([`EditLimits::REMESH`]).
    pub const MEAN_EDGE: Self = Self {
        edge_length: EdgeLength::Relative(1.0),
        features: FeatureOptions::SHARP_45,
        iterations: 10,
        relaxation_steps: 3,
        adaptive: None,
        grading: None,
        limits: EditLimits::REMESH,
        max_facets: 50_000_000,
        prevent_crossings: true,
    };

    /// [`RemeshOptions::MEAN_EDGE`] at another target length.
    #[must_use]
    pub fn with_edge_length(edge_length: EdgeLength) -> Self {
        Self {
            edge_length,
            ..Self::MEAN_EDGE
        }
    }

    /// The options' own checks (the length's range needs the mesh).
    fn validate(&self) -> Result<(), RemeshError> {
        self.features.validate()?;
        let bad = |option, requirement| Err(RemeshError::BadOption { option, requirement });
        match self.edge_length {
            EdgeLength::Absolute(l) | EdgeLength::Relative(l) if !(l.is_finite() && l > 0.0) => {
                return bad("edge length", "finite and positive");
            }
            _ => {}
        }
        if self.iterations > 1000 || self.relaxation_steps > 1000 {
            return bad("iterations and relaxation steps", "at most 1000");
        }
        if let Some(g) = self.grading
            && !(g.is_finite() && g > 0.0)
        {
            return bad("grading", "finite and positive");
        }
        if let Some(a) = &self.adaptive {
            a.validate()?;
        }
        if !(self.limits.max_normal_turn > 0.0 && self.limits.max_normal_turn <= std::f64::consts::PI) {
            return bad("maximum normal turn", "in (0, π] radians");
        }
        if !(0.0..1.0).contains(&self.limits.min_quality) {
            return bad("minimum quality", "in [0, 1)");
        }
        Ok(())
    }
}

/// What a remeshing did, and how good its result is.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct RemeshReport {
    /// Facets before.
    pub facets_before: usize,
    /// Facets after.
    pub facets_after: usize,
    /// The target edge length, in the mesh's units.
    pub target_length: f64,
    /// Feature edges of the input (boundary and marked ones included).
    pub feature_edges: usize,
    /// Locked vertices (feature corners) of the input.
    pub corners: usize,
    /// Edge splits, collapses and flips performed, over all iterations.
    pub splits: usize,
    /// See `splits`.
    pub collapses: usize,
    /// See `splits`.
    pub flips: usize,
    /// Iterations completed (fewer than asked when one was undone).
    pub iterations: usize,
    /// Whether an iteration (or the final angle pass) was undone because it
    /// still made facets cross after its retries; the run stopped there.
    pub undone_for_crossings: bool,
    /// Vertices frozen (left as they were, with their edges) because an
    /// iteration made facets cross near them; the iteration ran again.
    pub frozen_for_crossings: usize,
    /// Edge lengths and angles of the result, with the share of edges in
    /// [0.8, 1.33] × the target.
    pub quality: Quality,
    /// The two-sided Hausdorff distance between input and result, measured
    /// from the vertices of each to the other's surface.
    pub hausdorff: f64,
    /// `hausdorff` divided by the input's bounding-box diagonal.
    pub hausdorff_relative: f64,
}

/// A remeshed mesh, the map of its vertices, and the report.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct Remeshed {
    /// The result.
    pub mesh: Mesh,
    /// Where each input vertex went: kept corners and surviving vertices
    /// map to their new index (moved, except corners), collapsed ones (and
    /// input vertices no facet used) to `None`; split vertices are
    /// [`VertexMap::created`].
    pub map: VertexMap,
    /// The result's feature edges (boundary, sharp and marked edges kept
    /// as polylines), as vertex pairs, lower index first, sorted.
    pub features: Vec<[u32; 2]>,
    /// What was done, and the result's quality.
    pub report: RemeshReport,
}

/// Counts of the edits of one run.
#[derive(Clone, Copy, Debug, Default)]
struct Counts {
    /// Edge splits.
    splits: usize,
    /// Edge collapses.
    collapses: usize,
    /// Edge flips.
    flips: usize,
}

/// Remeshes `mesh` toward edges of one length (or of the adaptive size),
/// keeping its feature polylines; `progress` is told each finished
/// iteration and the total.
///
/// # Errors
/// [`RemeshError`] for bad options, a non-manifold or misoriented input
/// (naming the edge or vertex), or a target that would make more than
/// `max_facets` facets.
pub fn remesh(
    mesh: &Mesh,
    options: &RemeshOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Remeshed, RemeshError> {
    options.validate()?;
    if mesh.facets().is_empty() {
        return Err(RemeshError::Empty);
    }
    let mut edit = EditMesh::from_mesh(mesh)?;
    let feature_edges = edit.mark_features(&options.features)?;
    let corners = (0..edit.positions.len() as u32)
        .filter(|&v| edit.is_locked(v))
        .count();
    let mean = crate::quality::mean_edge_length(&edit);
    let target = match options.edge_length {
        EdgeLength::Absolute(l) => l,
        EdgeLength::Relative(r) => r * mean,
    };
    let area: f64 = mesh.measures().area;
    let expected = area / (3f64.sqrt() / 4.0 * target * target);
    let smallest = options.adaptive.as_ref().map_or(1.0, |a| a.min_factor);
    let expected_worst = expected / (smallest * smallest);
    if expected_worst.is_nan() || expected_worst > options.max_facets as f64 {
        return Err(RemeshError::TooFine {
            length: target * smallest,
            expected: expected_worst,
            limit: options.max_facets,
        });
    }
    let tree = Bvh::new(mesh).map_err(|e| RemeshError::Tree(e.to_string()))?;
    let diagonal = mesh.measures().bounding_box.map_or(0.0, |b| b.diagonal());
    // The deviation in the mesh's units from here on.
    let limits = EditLimits {
        max_deviation: options.limits.max_deviation * diagonal,
        ..options.limits
    };
    let mut sizing = Sizing::new(&edit, target, options.adaptive.as_ref(), options.grading);
    let run = Pass {
        input: mesh,
        tree: &tree,
        limits: &limits,
        relaxation_steps: options.relaxation_steps,
    };
    // Optimistically without a check per pass (most inputs never cross);
    // when the result crosses, again from the start, checking every pass.
    // (Whether the input itself crosses is asked only then.)
    let start = options.prevent_crossings.then(|| (edit.clone(), sizing.clone()));
    let mut outcome = run.all(&mut edit, &mut sizing, options.iterations, false, progress)?;
    if let Some((e, s)) = start
        && !crate::crossing_facets(&edit.to_mesh()?.0)?.is_empty()
        && crate::crossing_facets_with(mesh, &tree).is_empty()
    {
        (edit, sizing) = (e, s);
        outcome = run.all(&mut edit, &mut sizing, options.iterations, true, &mut |_, _| {})?;
    }
    let Outcome {
        counts,
        iterations,
        undone,
        frozen,
    } = outcome;
    let (out, map, features) = edit.to_mesh_with_features()?;
    let quality = Quality::of(&out, Some(target));
    let h = hausdorff(mesh, &tree, &out)?;
    let report = RemeshReport {
        facets_before: mesh.facets().len(),
        facets_after: out.facets().len(),
        target_length: target,
        feature_edges,
        corners,
        splits: counts.splits,
        collapses: counts.collapses,
        flips: counts.flips,
        iterations,
        undone_for_crossings: undone,
        frozen_for_crossings: frozen,
        quality,
        hausdorff: h,
        hausdorff_relative: if diagonal > 0.0 { h / diagonal } else { 0.0 },
    };
    Ok(Remeshed {
        mesh: out,
        map,
        features,
        report,
    })
}

/// What one pass of a run works with.
struct Pass<'a> {
    /// The input, which relaxation projects onto.
    input: &'a Mesh,
    /// The input's tree.
    tree: &'a Bvh,
    /// The limits of every edit, the deviation in the mesh's units.
    limits: &'a EditLimits,
    /// Relaxation steps per iteration.
    relaxation_steps: usize,
}

/// What a run of passes did.
struct Outcome {
    /// The edits.
    counts: Counts,
    /// Iterations completed.
    iterations: usize,
    /// Whether a pass was undone for crossings and the run stopped.
    undone: bool,
    /// Vertices frozen for crossings.
    frozen: usize,
}

impl Pass<'_> {
    /// `iterations` iterations and the final angle pass; with `check`, each
    /// pass that makes facets cross is undone and run again with the region
    /// of the crossings frozen, and after the last retry the run stops.
    fn all(
        &self,
        edit: &mut EditMesh,
        sizing: &mut Sizing,
        iterations: usize,
        check: bool,
        progress: &mut dyn FnMut(usize, usize),
    ) -> Result<Outcome, RemeshError> {
        let mut out = Outcome {
            counts: Counts::default(),
            iterations: 0,
            undone: false,
            frozen: 0,
        };
        'passes: for iteration in 0..=iterations {
            let last = iteration == iterations;
            let snapshot = check.then(|| (edit.clone(), sizing.clone(), out.counts));
            for attempt in 0..=MAX_RETRIES {
                self.apply(edit, sizing, &mut out.counts, last);
                debug_assert_eq!(edit.validate(), Ok(()));
                let Some((before, before_sizing, before_counts)) = &snapshot else {
                    break;
                };
                let (now, _) = edit.to_mesh()?;
                let crossings = crate::crossing_facets(&now)?;
                if crossings.is_empty() {
                    break;
                }
                let points: Vec<DVec3> = crossings
                    .iter()
                    .flatten()
                    .flat_map(|&f| now.facets()[f as usize].map(|v| now.positions()[v as usize]))
                    .collect();
                (*edit, *sizing, out.counts) = (before.clone(), before_sizing.clone(), *before_counts);
                if attempt == MAX_RETRIES {
                    out.undone = true;
                    break 'passes;
                }
                out.frozen += freeze_near(edit, &points)?;
            }
            if !last {
                out.iterations += 1;
                progress(out.iterations, iterations);
            }
        }
        Ok(out)
    }

    /// One iteration (split, collapse, flip, relax), or with `last` the
    /// final angle-improving flips.
    fn apply(&self, edit: &mut EditMesh, sizing: &mut Sizing, counts: &mut Counts, last: bool) {
        if last {
            counts.flips += improve_angles(edit, self.limits);
            return;
        }
        counts.splits += split_long_edges(edit, sizing);
        counts.collapses += collapse_short_edges(edit, sizing, self.limits);
        counts.flips += equalize_valences(edit, self.limits);
        relax(
            edit,
            sizing,
            self.input,
            self.tree,
            self.relaxation_steps,
            self.limits,
        );
    }
}

/// How many times a pass that made facets cross is tried again, each time
/// with more of the mesh frozen, before the run stops.
const MAX_RETRIES: usize = 4;

/// Freezes the vertices of the facets of `edit` nearest to `points`, and
/// their neighbours two edges out; returns how many were frozen anew.
fn freeze_near(edit: &mut EditMesh, points: &[DVec3]) -> Result<usize, RemeshError> {
    let (mesh, _) = edit.to_mesh()?;
    let live: Vec<u32> = (0..edit.positions.len() as u32)
        .filter(|&v| edit.is_vertex_alive(v))
        .collect();
    let tree = Bvh::new(&mesh).map_err(|e| RemeshError::Tree(e.to_string()))?;
    let mut ring: Vec<u32> = Vec::new();
    for &p in points {
        if let Some(c) = tree.closest_point(p) {
            ring.extend(mesh.facets()[c.facet].map(|v| live[v as usize]));
        }
    }
    for _ in 0..2 {
        let more: Vec<u32> = ring
            .iter()
            .flat_map(|&v| edit.neighbours(v).collect::<Vec<_>>())
            .collect();
        ring.extend(more);
    }
    ring.sort_unstable();
    ring.dedup();
    let fresh = ring.iter().filter(|&&v| !edit.is_frozen(v)).count();
    for v in ring {
        edit.freeze(v);
    }
    Ok(fresh)
}

/// Every edge as its two vertices: a snapshot that stays meaningful while
/// edits reuse half-edge slots (an edit may move an edge to another slot).
fn edge_pairs(edit: &EditMesh) -> Vec<[u32; 2]> {
    edit.edges().map(|h| [edit.tail(h), edit.head(h)]).collect()
}

/// The most passes of splitting in one iteration: each pass halves every
/// long edge, so 2⁴⁰ times the target is the longest edge it can bring
/// down; longer ones stay long (and the facet limit bounds the work).
const MAX_SPLIT_PASSES: usize = 40;

/// Splits every edge longer than 4/3 of its target at its midpoint, again
/// and again until none is (at most [`MAX_SPLIT_PASSES`] passes).
fn split_long_edges(edit: &mut EditMesh, sizing: &mut Sizing) -> usize {
    let mut splits = 0;
    for _ in 0..MAX_SPLIT_PASSES {
        let edges = edge_pairs(edit);
        let before = splits;
        for [a, b] in edges {
            let Some(h) = edit.find_halfedge(a, b) else {
                continue;
            };
            if touches_frozen(edit, h) {
                continue;
            }
            let limit = 4.0 / 3.0 * sizing.edge_target(a, b);
            if edit.edge_length(h) > limit {
                let mid = 0.5 * (edit.position(a) + edit.position(b));
                let m = edit.split(h, mid);
                sizing.push_midpoint(m, a, b);
                splits += 1;
            }
        }
        if splits == before {
            break;
        }
    }
    splits
}

/// Whether an edit of the edge of `h` (a split or a flip) would change the
/// facets of a frozen vertex: one at either end, or opposite it in either
/// facet.
fn touches_frozen(edit: &EditMesh, h: u32) -> bool {
    let opposite = |g: u32| edit.tail(crate::edit::prev(g));
    edit.is_frozen(edit.tail(h))
        || edit.is_frozen(edit.head(h))
        || edit.is_frozen(opposite(h))
        || edit.twin(h).is_some_and(|t| edit.is_frozen(opposite(t)))
}

/// Whether the tail of `h` may be removed by collapsing `h`, as far as
/// features and the boundary say: an unlocked tail, and along the edge's
/// own polyline when the tail lies on one.
fn collapse_respects_features(edit: &EditMesh, h: u32) -> bool {
    let u = edit.tail(h);
    if edit.is_locked(u) || edit.is_frozen(edit.head(h)) || edit.neighbours(u).any(|w| edit.is_frozen(w)) {
        return false;
    }
    if edit.is_feature_vertex(u) && !edit.is_feature(h) {
        return false;
    }
    !edit.is_boundary_vertex(u) || edit.is_boundary_edge(h)
}

/// Collapses the edges shorter than 4/5 of their target, where every edge
/// of the result stays below 4/3 of its target; one pass over the edges.
fn collapse_short_edges(edit: &mut EditMesh, sizing: &Sizing, limits: &EditLimits) -> usize {
    let mut collapses = 0;
    for [a, b] in edge_pairs(edit) {
        let Some(h) = edit.find_halfedge(a, b) else {
            continue;
        };
        if edit.edge_length(h) >= 4.0 / 5.0 * sizing.edge_target(a, b) {
            continue;
        }
        let reverse = edit.twin(h).unwrap_or(h);
        let candidates = if reverse == h {
            [Some(h), None]
        } else {
            [Some(h), Some(reverse)]
        };
        for g in candidates.into_iter().flatten() {
            let (u, v) = (edit.tail(g), edit.head(g));
            if !collapse_respects_features(edit, g) || !edit.collapse_is_topologically_ok(g) {
                continue;
            }
            // At the midpoint (as vcglib's remesher does: the new edges are
            // shorter, so more collapses pass), unless the kept vertex is
            // bound to a feature.
            let bound = edit.is_locked(v) || edit.is_feature_vertex(v) && !edit.is_feature(g);
            let p = if bound {
                edit.position(v)
            } else {
                0.5 * (edit.position(u) + edit.position(v))
            };
            let short = edit.neighbours(u).chain(edit.neighbours(v)).all(|w| {
                w == v || w == u || p.distance(edit.position(w)) <= 4.0 / 3.0 * sizing.edge_target(v, w)
            });
            let deviation = || {
                edit.collapse_deviation(g, p, edit.position(u))
                    .max(edit.collapse_deviation(g, p, edit.position(v)))
            };
            if short && edit.collapse_is_geometrically_ok(g, p, limits) && deviation() <= limits.max_deviation
            {
                edit.collapse(g, p);
                collapses += 1;
                break;
            }
        }
    }
    collapses
}

/// Flips the non-feature interior edges whose flip raises the smaller of
/// the two facets' smallest angles (a local Delaunay criterion; PMP's
/// remesher ends the same way, removing caps); a few passes, each over a
/// snapshot of the edges.
fn improve_angles(edit: &mut EditMesh, limits: &EditLimits) -> usize {
    let mut flips = 0;
    for _ in 0..3 {
        let before = flips;
        for [a, b] in edge_pairs(edit) {
            let Some(h) = edit.find_halfedge(a, b) else {
                continue;
            };
            let Some(t) = edit.twin(h) else { continue };
            if edit.is_feature(h) || touches_frozen(edit, h) {
                continue;
            }
            let (pa, pb) = (edit.position(a), edit.position(b));
            let (c, d) = (edit.tail(crate::edit::prev(h)), edit.tail(crate::edit::prev(t)));
            let (pc, pd) = (edit.position(c), edit.position(d));
            let now = smallest_angle_degrees(pa, pb, pc).min(smallest_angle_degrees(pb, pa, pd));
            let flipped = smallest_angle_degrees(pc, pa, pd).min(smallest_angle_degrees(pd, pb, pc));
            if flipped > now + 1e-9
                && edit.flip_is_topologically_ok(h)
                && edit.flip_is_geometrically_ok(h, limits)
                && edit.flip_deviation(h) <= limits.max_deviation
            {
                edit.flip(h);
                flips += 1;
            }
        }
        if flips == before {
            break;
        }
    }
    flips
}

/// The valence a vertex should have: 6 inside, 4 on the boundary.
fn target_valence(edit: &EditMesh, v: u32) -> i64 {
    if edit.is_boundary_vertex(v) { 4 } else { 6 }
}

/// Flips the non-feature interior edges whose flip brings the four
/// vertices' valences nearer their targets; one pass over the edges.
fn equalize_valences(edit: &mut EditMesh, limits: &EditLimits) -> usize {
    let mut flips = 0;
    for [a, b] in edge_pairs(edit) {
        let Some(h) = edit.find_halfedge(a, b) else {
            continue;
        };
        if edit.is_feature(h) || touches_frozen(edit, h) {
            continue;
        }
        let Some(t) = edit.twin(h) else { continue };
        let (a, b) = (edit.tail(h), edit.head(h));
        let (c, d) = (edit.tail(crate::edit::prev(h)), edit.tail(crate::edit::prev(t)));
        let deviation = |v: u32, change: i64| {
            let d = edit.valence(v) as i64 + change - target_valence(edit, v);
            d * d
        };
        let before = deviation(a, 0) + deviation(b, 0) + deviation(c, 0) + deviation(d, 0);
        let after = deviation(a, -1) + deviation(b, -1) + deviation(c, 1) + deviation(d, 1);
        if after < before
            && edit.flip_is_topologically_ok(h)
            && edit.flip_is_geometrically_ok(h, limits)
            && edit.flip_deviation(h) <= limits.max_deviation
        {
            edit.flip(h);
            flips += 1;
        }
    }
    flips
}
