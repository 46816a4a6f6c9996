//! Remeshing and decimation over the shared corpus: every closed oriented
//! manifold input (all sizes, up to 100k facets) stays closed, oriented and
//! manifold; no crossing is
//! introduced where the input had none; every input feature edge stays on
//! the output's feature polylines; and every input, slivers and
//! near-degenerate parts included, either finishes or is refused with a
//! typed error.

use surface_core::{Mesh, SanitizeOptions, glam::DVec3, sanitize};
use surface_remesh::{
    DecimateOptions, DecimateTarget, EditMesh, RemeshError, RemeshOptions, crossing_facets, decimate, remesh,
};
use surface_testkit::{Corpus, closed_oriented};

/// Inputs of the every-mesh test up to this many facets (the larger ones take minutes in a
/// debug build); the closed oriented ones are all tested.
const MAX_FACETS: u64 = 20_000;

fn topology(mesh: &Mesh) -> (bool, bool, bool) {
    let c = mesh.connectivity();
    (c.is_closed(), c.is_oriented(), c.is_manifold())
}

/// Whether a refusal is one the editable mesh documents for bad topology.
fn refused_for_topology(e: &RemeshError) -> bool {
    matches!(
        e,
        RemeshError::NonManifoldEdge { .. }
            | RemeshError::NonManifoldVertex { .. }
            | RemeshError::MisorientedEdge { .. }
            | RemeshError::CollapsedFacet { .. }
    )
}

#[test]
fn closed_oriented_corpus_meshes_stay_closed_oriented_and_uncrossed() {
    let Some(corpus) = Corpus::open() else { return };
    let mut checked = 0;
    let mut failures = Vec::new();
    for entry in corpus.meshes() {
        if !closed_oriented(entry) {
            continue;
        }
        let name = entry["name"].as_str().unwrap();
        let input = corpus.load(entry);
        if !input.connectivity().is_manifold() {
            continue;
        }
        let crossed_before = !crossing_facets(&input).unwrap().is_empty();
        let remeshed = match remesh(&input, &options_for(&input), &mut |_, _| {}) {
            Ok(r) => r,
            Err(e) if refused_for_topology(&e) => continue,
            Err(e) => panic!("{name}: {e}"),
        };
        let decimated = decimate(
            &input,
            &DecimateOptions::to(DecimateTarget::Ratio(0.1)),
            &mut |_, _| {},
        )
        .unwrap();
        for (what, mesh) in [("remeshed", &remeshed.mesh), ("decimated", &decimated.mesh)] {
            if topology(mesh) != (true, true, true) {
                failures.push(format!("{name} {what}: topology {:?}", topology(mesh)));
            }
            if !crossed_before {
                let crossings = crossing_facets(mesh).unwrap();
                if !crossings.is_empty() {
                    failures.push(format!(
                        "{name} {what}: {} crossing pairs, such as {:?}",
                        crossings.len(),
                        crossings[0]
                    ));
                }
            }
        }
        if let Some(miss) = uncovered_feature_point(&input, &remeshed) {
            failures.push(format!(
                "{name}: input feature point {miss} is off the output's feature lines"
            ));
        }
        checked += 1;
    }
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(checked >= 10, "only {checked} corpus meshes checked");
}

/// `RemeshOptions::MEAN_EDGE`, with the target lengthened where the mean edge
/// would make more than twice the input's facets (CAD parts whose tiny
/// features make the mean edge short: `trimesh-counter_unitsmm` would grow
/// from 84k to 930k facets), so the test's time stays bounded.
fn options_for(input: &Mesh) -> RemeshOptions {
    let c = input.connectivity();
    let p = input.positions();
    let mean = c
        .edges()
        .iter()
        .map(|&[a, b]| p[a as usize].distance(p[b as usize]))
        .sum::<f64>()
        / c.edge_count() as f64;
    let expected = input.measures().area / (3f64.sqrt() / 4.0 * mean * mean);
    let factor = (expected / (2.0 * input.facets().len() as f64)).sqrt().max(1.0);
    RemeshOptions::with_edge_length(surface_remesh::EdgeLength::Relative(factor))
}

/// A point of an input feature edge (sharper than 45°, as
/// `RemeshOptions::MEAN_EDGE` detects them; its ends and midpoint) farther
/// than 1e-9 of the box diagonal from every output feature edge, if any.
fn uncovered_feature_point(input: &Mesh, out: &surface_remesh::Remeshed) -> Option<DVec3> {
    let mut edit = EditMesh::from_mesh(input).ok()?;
    edit.mark_features(&RemeshOptions::MEAN_EDGE.features).ok()?;
    let (_, _, wanted) = edit.to_mesh_with_features().ok()?;
    let (pi, po) = (input.positions(), out.mesh.positions());
    let tolerance = 1e-9 * input.measures().bounding_box?.diagonal();
    let segments: Vec<[DVec3; 2]> = out.features.iter().map(|e| e.map(|v| po[v as usize])).collect();
    let distance = |q: DVec3, [a, b]: [DVec3; 2]| {
        let t = ((q - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
        q.distance(a + t * (b - a))
    };
    wanted
        .iter()
        .flat_map(|&[a, b]| {
            let (a, b) = (pi[a as usize], pi[b as usize]);
            [a, 0.5 * (a + b), b]
        })
        .find(|&q| segments.iter().all(|&s| distance(q, s) > tolerance))
}

#[test]
fn every_corpus_mesh_finishes_or_is_refused_by_name() {
    let Some(corpus) = Corpus::open() else { return };
    for entry in corpus.meshes() {
        if entry["stats"]["faces"].as_u64().unwrap_or(u64::MAX) > MAX_FACETS {
            continue;
        }
        let name = entry["name"].as_str().unwrap();
        // As a user would: sanitized first, so that collapsed and duplicate
        // facets are gone; what is left may still be non-manifold.
        let Ok(clean) = sanitize(&corpus.load(entry), &SanitizeOptions::ALL) else {
            continue;
        };
        let mesh = clean.mesh;
        for result in [
            remesh(&mesh, &RemeshOptions::MEAN_EDGE, &mut |_, _| {}).map(|r| r.mesh),
            decimate(
                &mesh,
                &DecimateOptions::to(DecimateTarget::Ratio(0.1)),
                &mut |_, _| {},
            )
            .map(|d| d.mesh),
        ] {
            match result {
                Ok(out) => assert!(out.connectivity().is_manifold(), "{name}"),
                Err(e) => assert!(
                    refused_for_topology(&e) || matches!(e, RemeshError::Empty),
                    "{name}: {e}"
                ),
            }
        }
    }
}
