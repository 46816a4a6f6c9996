//! Quadric decimation: Garland & Heckbert, "Surface simplification using
//! quadric error metrics" (SIGGRAPH 1997), on an [`EditMesh`].
//!
//! Each vertex carries the quadric of its facets' planes, one weight per
//! plane as in the paper (measured on the corpus, area weights gave larger
//! Hausdorff distances on scans); boundary and feature edges add, for each
//! facet along them, a heavily weighted plane through the edge
//! perpendicular to the facet, so that outlines and creases stay where
//! they were. Every edge's collapse is
//! priced at the point that minimises the summed quadric (or, when that
//! point is ill-defined, the best of the two endpoints and the midpoint),
//! and collapses are taken cheapest first from a binary heap with lazy
//! updates: an entry whose endpoints changed since it was priced is
//! skipped when it comes up. A collapse is refused when it breaks the link
//! condition, folds or spoils a facet ([`EditLimits`]), or takes a boundary
//! vertex off the boundary (creases are kept by their constraint planes
//! alone); ties go to the lower half-edge index, so the run is
//! deterministic. A refused collapse is priced again only when one of its
//! ends changes, so a run can stop short of its target with collapses that
//! a later change around them made possible.

use std::cmp::Ordering;

use glam::DVec3;
use surface_bvh::Bvh;
use surface_core::{Mesh, VertexMap};

use crate::edit::{EditMesh, prev};
use crate::heap::QuadHeap;
use crate::ops::EditLimits;
use crate::quadric::Quadric;
use crate::quality::{Quality, hausdorff};
use crate::{FeatureOptions, RemeshError};

/// When a decimation stops.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum DecimateTarget {
    /// At this many facets or fewer.
    Facets(usize),
    /// At this share of the input's facets (in (0, 1]).
    Ratio(f64),
    /// Before the first collapse whose error would exceed this share of the
    /// input's bounding-box diagonal: the root-mean-square distance to the
    /// planes gathered into its two vertices (those of every facet they
    /// replaced, and the boundary and crease constraint planes, each
    /// weighing 50 facets' planes).
    MaxError(f64),
}

/// How to decimate.
#[derive(Clone, Debug, PartialEq)]
pub struct DecimateOptions {
    /// When to stop.
    pub target: DecimateTarget,
    /// Which edges are features (the boundary always is): they add
    /// constraint planes to their vertices' quadrics. Cone vertices are
    /// locked.
    pub features: FeatureOptions,
    /// The geometric limits of every collapse.
    pub limits: EditLimits,
    /// When the input has no crossing facets, make sure the result has none
    /// either: where a run leaves some, the input vertices behind them are
    /// locked and the decimation runs again (at most 4 runs in all).
    pub prevent_crossings: bool,
}

impl DecimateOptions {
    /// Down to `target`, keeping the boundary and creases sharper than 70°
    /// by constraint planes.
    #[must_use]
    pub fn to(target: DecimateTarget) -> Self {
        Self {
            target,
            features: FeatureOptions {
                angle_degrees: Some(70.0),
                cone_degrees: None,
                marked: Vec::new(),
            },
            limits: EditLimits::DEFAULT,
            prevent_crossings: true,
        }
    }

    /// The options' checks.
    fn validate(&self) -> Result<(), RemeshError> {
        self.features.validate()?;
        let bad = |option, requirement| Err(RemeshError::BadOption { option, requirement });
        match self.target {
            DecimateTarget::Ratio(r) if !(r > 0.0 && r <= 1.0) => bad("ratio", "in (0, 1]"),
            DecimateTarget::MaxError(e) if !(e.is_finite() && e >= 0.0) => {
                bad("maximum error", "finite and ≥ 0")
            }
            _ => Ok(()),
        }
    }
}

/// Why a decimation stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Stop {
    /// The facet target was reached.
    Target,
    /// The next collapse would have exceeded the error bound.
    MaxError,
    /// No collapse that keeps the mesh valid is left.
    NoValidCollapse,
}

/// What a decimation did, and how good its result is.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct DecimateReport {
    /// Facets before.
    pub facets_before: usize,
    /// Facets after.
    pub facets_after: usize,
    /// The facet count asked for (the input's for an error bound).
    pub target_facets: usize,
    /// Edge collapses performed.
    pub collapses: usize,
    /// Why it stopped.
    pub stop: Stop,
    /// The largest collapse error taken (root-mean-square plane distance),
    /// as a share of the input's bounding-box diagonal.
    pub max_collapse_error: f64,
    /// Edge lengths and angles of the result.
    pub quality: Quality,
    /// The two-sided Hausdorff distance between input and result (vertices
    /// of each to the other's surface).
    pub hausdorff: f64,
    /// `hausdorff` divided by the input's bounding-box diagonal.
    pub hausdorff_relative: f64,
    /// Pairs of facets of the result that cross, counted when
    /// `prevent_crossings` is on (`Some(0)` unless every run left some);
    /// `None` when not counted (the option off, or the input crossing
    /// itself).
    pub crossings: Option<usize>,
    /// How many decimations ran (more than one when the first left
    /// crossings).
    pub attempts: usize,
}

/// A decimated mesh, the map of its vertices, and the report.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct Decimated {
    /// The result.
    pub mesh: Mesh,
    /// Where each input vertex went (`None` for those collapsed away, and
    /// for input vertices no facet used); the kept vertices moved to their
    /// collapses' positions.
    pub map: VertexMap,
    /// What was done.
    pub report: DecimateReport,
}

/// The weight of a boundary or feature constraint plane, against 1 for a
/// facet's plane (measured on the corpus: 50 keeps the creases of CAD parts
/// without stiffening scans).
const CONSTRAINT_WEIGHT: f64 = 50.0;

/// A priced collapse in the heap: 16 bytes, since heap operations are much
/// of a run's time (the position is priced again when the entry comes up).
#[derive(Clone, Copy, Debug)]
struct Entry {
    /// Mean squared plane distance of the collapse.
    cost: f64,
    /// The half-edge to collapse (its tail is removed).
    h: u32,
    /// The run's clock when priced (the low 31 bits: the entry is stale once
    /// either end has changed since), and in the top bit whether the price
    /// is of a position checked against fold-overs.
    priced_at: u32,
}

/// The bit of [`Entry::priced_at`] that marks a checked price.
const CHECKED: u32 = 1 << 31;

impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    /// Reversed, so the heap's top is the cheapest (then the lowest index).
    fn cmp(&self, o: &Self) -> Ordering {
        o.cost.total_cmp(&self.cost).then(o.h.cmp(&self.h))
    }
}

/// The state of one decimation run.
struct Run<'a> {
    /// The mesh under edit.
    edit: EditMesh,
    /// Per vertex, its quadric (relative to `centre`).
    quadrics: Vec<Quadric>,
    /// Per vertex, the clock when it last moved or its quadric changed.
    changed_at: Vec<u32>,
    /// Advanced by every collapse.
    clock: u32,
    /// Coordinates are taken relative to this point in the quadrics.
    centre: DVec3,
    /// The limits of every collapse.
    limits: &'a EditLimits,
}

impl Run<'_> {
    /// The best collapse of the edge of `h`, in whichever direction the
    /// features allow (the lower-numbered vertex kept when both do); with
    /// `checked`, the best whose position folds no facet.
    fn price(&self, h: u32, checked: bool) -> Option<(Entry, DVec3)> {
        let e = &self.edit;
        // A collapse removes its half-edge's tail; a boundary edge has one
        // half-edge, so one direction only.
        let mut allowed = [Some(h), e.twin(h)]
            .into_iter()
            .flatten()
            .filter(|&g| removable_along(e, g));
        let g = match (allowed.next(), allowed.next()) {
            (Some(a), Some(b)) => {
                if e.tail(a) > e.tail(b) {
                    a
                } else {
                    b
                }
            }
            (Some(a), None) => a,
            _ => return None,
        };
        let (u, v) = (e.tail(g), e.head(g));
        let q = self.quadrics[u as usize] + self.quadrics[v as usize];
        let (pu, pv) = (e.position(u) - self.centre, e.position(v) - self.centre);
        // Candidates, cheapest first: the quadric's minimum (when it is
        // defined and near the edge), the kept endpoint, the removed one's
        // place, the midpoint; the first that folds no facet wins.
        let mut candidates = [None; 4];
        let pinned = e.is_locked(v);
        if pinned {
            candidates[0] = Some(pv);
        } else {
            let mid = 0.5 * (pu + pv);
            let near = |x: DVec3| x.distance(mid) <= pu.distance(pv);
            candidates = [q.minimum().filter(|&x| near(x)), Some(pv), Some(pu), Some(mid)];
            candidates[1..].sort_by(|a, b| {
                let value = |x: &Option<DVec3>| x.map_or(f64::INFINITY, |x| q.value(x));
                value(a).total_cmp(&value(b))
            });
        }
        // Unchecked, the cheapest candidate; the check is made when the entry
        // comes up, and a refused one is priced again, checked.
        let p = if checked {
            candidates
                .into_iter()
                .flatten()
                .find(|&x| e.collapse_is_geometrically_ok(g, x + self.centre, self.limits))?
        } else {
            candidates.into_iter().flatten().next()?
        };
        let cost = q.value(p) / q.area.max(f64::MIN_POSITIVE);
        let entry = Entry {
            cost,
            h: g,
            priced_at: self.clock | if checked { CHECKED } else { 0 },
        };
        Some((entry, p + self.centre))
    }
}

/// Whether the tail of `h` may go by collapsing `h`: an unlocked vertex,
/// and along the boundary when it is on it (so the boundary stays one
/// curve). Features are kept by their quadrics alone.
fn removable_along(edit: &EditMesh, h: u32) -> bool {
    let u = edit.tail(h);
    if edit.is_locked(u) {
        return false;
    }
    !edit.is_boundary_vertex(u) || edit.is_boundary_edge(h)
}

/// The quadric of every vertex of `edit`: its facets' planes, one weight
/// each, plus the constraint planes of its feature edges.
fn vertex_quadrics(edit: &EditMesh, centre: DVec3) -> Vec<Quadric> {
    let mut q = vec![Quadric::default(); edit.positions.len()];
    for f in 0..edit.facet_alive.len() as u32 {
        if !edit.is_facet_alive(f) {
            continue;
        }
        let [a, b, c] = edit.facet_vertices(f);
        let (pa, pb, pc) = (
            edit.position(a) - centre,
            edit.position(b) - centre,
            edit.position(c) - centre,
        );
        let n = (pb - pa).cross(pc - pa).normalize_or_zero();
        if n == DVec3::ZERO {
            continue;
        }
        let plane = Quadric::plane(n, pa, 1.0, 1.0);
        for v in [a, b, c] {
            q[v as usize] += plane;
        }
        for h in 3 * f..3 * f + 3 {
            if !edit.is_feature(h) {
                continue;
            }
            let (u, v) = (edit.tail(h), edit.head(h));
            let (pu, pv) = (edit.position(u) - centre, edit.position(v) - centre);
            let m = (pv - pu).cross(n).normalize_or_zero();
            if m != DVec3::ZERO {
                let w = CONSTRAINT_WEIGHT;
                let constraint = Quadric::plane(m, pu, w, 0.0);
                q[u as usize] += constraint;
                q[v as usize] += constraint;
            }
        }
    }
    q
}

/// Decimates `mesh` (see the module docs); `progress` is told the facets
/// removed so far and the number to remove.
///
/// # Errors
/// [`RemeshError`] for bad options or a non-manifold or misoriented input
/// (naming the edge or vertex).
pub fn decimate(
    mesh: &Mesh,
    options: &DecimateOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Decimated, RemeshError> {
    options.validate()?;
    if mesh.facets().is_empty() {
        return Err(RemeshError::Empty);
    }
    let tree = Bvh::new(mesh).map_err(|e| RemeshError::Tree(e.to_string()))?;
    // Whether the input crosses is asked only when a result does.
    let mut input_uncrossed: Option<bool> = None;
    let mut locked = vec![false; mesh.positions().len()];
    let mut attempts = 0;
    let (out, map, mut report) = loop {
        attempts += 1;
        let (out, map, report) = run(mesh, options, &locked, progress)?;
        let mut crossings = if options.prevent_crossings {
            crate::crossing_facets(&out)?
        } else {
            Vec::new()
        };
        if !crossings.is_empty()
            && !*input_uncrossed.get_or_insert_with(|| crate::crossing_facets_with(mesh, &tree).is_empty())
        {
            crossings.clear();
        }
        let guard = options.prevent_crossings && input_uncrossed != Some(false);
        if crossings.is_empty() || attempts == MAX_ATTEMPTS {
            let crossings = guard.then_some(crossings.len());
            break (out, map, DecimateReport { crossings, ..report });
        }
        // Lock the input vertices behind the crossing facets, and their
        // neighbours, and decimate again from the input.
        let mut old_of_new = vec![u32::MAX; out.positions().len()];
        for (old, new) in map.iter().enumerate() {
            if let Some(new) = new {
                old_of_new[new] = old as u32;
            }
        }
        let neighbours = mesh.vertex_neighbours();
        for pair in crossings {
            for f in pair {
                for v in out.facets()[f as usize] {
                    let old = old_of_new[v as usize];
                    if old != u32::MAX {
                        locked[old as usize] = true;
                        for &w in neighbours.row(old as usize) {
                            locked[w as usize] = true;
                        }
                    }
                }
            }
        }
    };
    let h = hausdorff(mesh, &tree, &out)?;
    let diagonal = mesh.measures().bounding_box.map_or(0.0, |b| b.diagonal());
    report.attempts = attempts;
    report.hausdorff = h;
    report.hausdorff_relative = if diagonal > 0.0 { h / diagonal } else { 0.0 };
    Ok(Decimated {
        mesh: out,
        map,
        report,
    })
}

/// The most decimations [`decimate`] runs to avoid crossings.
const MAX_ATTEMPTS: usize = 4;

/// One decimation of `mesh` with the input vertices marked in `locked`
/// kept; the report's Hausdorff distance is left for the caller.
fn run(
    mesh: &Mesh,
    options: &DecimateOptions,
    locked: &[bool],
    progress: &mut dyn FnMut(usize, usize),
) -> Result<(Mesh, VertexMap, DecimateReport), RemeshError> {
    let measures = mesh.measures();
    let diagonal = measures.bounding_box.map_or(0.0, |b| b.diagonal());
    let centre = measures.bounding_box.map_or(DVec3::ZERO, |b| b.center());
    let mut edit = EditMesh::from_mesh(mesh)?;
    edit.mark_feature_edges(&options.features)?;
    if let Some(cone) = options.features.cone_degrees {
        edit.lock_cones(cone.to_radians());
    }
    for (v, &l) in locked.iter().enumerate() {
        if l {
            edit.set_locked(v as u32, true);
        }
    }
    let before = mesh.facets().len();
    let (target_facets, max_error) = match options.target {
        DecimateTarget::Facets(n) => (n, f64::INFINITY),
        DecimateTarget::Ratio(r) => ((r * before as f64).round() as usize, f64::INFINITY),
        DecimateTarget::MaxError(e) => (0, e * diagonal),
    };
    let max_cost = max_error * max_error;
    let mut run = Run {
        quadrics: vertex_quadrics(&edit, centre),
        changed_at: vec![0; edit.positions.len()],
        clock: 1,
        // (The clock stays below the checked bit: one tick per collapse.)
        centre,
        limits: &options.limits,
        edit,
    };
    let mut heap = QuadHeap::from_vec(
        run.edit
            .edges()
            .filter_map(|h| run.price(h, false))
            .map(|(e, _)| e)
            .collect(),
    );
    let (mut collapses, mut worst) = (0usize, 0.0f64);
    let to_remove = before.saturating_sub(target_facets);
    let mut stop = Stop::NoValidCollapse;
    let mut reported = 0;
    let mut around: Vec<u32> = Vec::new();
    while let Some(entry) = heap.pop() {
        if run.edit.facet_count() <= target_facets {
            stop = Stop::Target;
            break;
        }
        let h = entry.h;
        if !run.edit.is_halfedge_alive(h) {
            continue;
        }
        let (u, v) = (run.edit.tail(h), run.edit.head(h));
        if run.changed_at[u as usize].max(run.changed_at[v as usize]) >= entry.priced_at & !CHECKED {
            continue;
        }
        if entry.cost > max_cost {
            stop = Stop::MaxError;
            break;
        }
        if !removable_along(&run.edit, h) || !run.edit.collapse_is_topologically_ok(h) {
            continue;
        }
        // The same state, so the same price and position as when it went in.
        let checked = entry.priced_at & CHECKED != 0;
        let Some((_, p)) = run.price(h, checked) else {
            continue;
        };
        if !checked && !run.edit.collapse_is_geometrically_ok(h, p, run.limits) {
            // Priced again among the positions that pass, and back in line.
            if let Some((again, _)) = run.price(h, true) {
                heap.push(again);
            }
            continue;
        }
        run.edit.collapse(h, p);
        collapses += 1;
        worst = worst.max(entry.cost);
        let merged = run.quadrics[u as usize] + run.quadrics[v as usize];
        run.quadrics[v as usize] = merged;
        run.changed_at[v as usize] = run.clock;
        run.clock += 1;
        around.clear();
        around.extend(run.edit.outgoing(v));
        for &g in &around {
            // Each edge at v, once: the outgoing half-edge, and the incoming
            // boundary one.
            for e in [g, prev(g)] {
                if e == g || run.edit.is_boundary_edge(e) {
                    if let Some((entry, _)) = run.price(e, false) {
                        heap.push(entry);
                    }
                }
            }
        }
        let removed = before - run.edit.facet_count();
        if removed >= reported + 1024 || removed >= to_remove {
            reported = removed;
            progress(removed.min(to_remove), to_remove);
        }
    }
    if run.edit.facet_count() <= target_facets {
        stop = Stop::Target;
    }
    let (out, map) = run.edit.to_mesh()?;
    let report = DecimateReport {
        facets_before: before,
        facets_after: out.facets().len(),
        target_facets: if max_error.is_finite() {
            before
        } else {
            target_facets
        },
        collapses,
        stop,
        max_collapse_error: if diagonal > 0.0 {
            worst.sqrt() / diagonal
        } else {
            0.0
        },
        quality: Quality::of(&out, None),
        hausdorff: 0.0,
        hausdorff_relative: 0.0,
        crossings: None,
        attempts: 1,
    };
    Ok((out, map, report))
}
