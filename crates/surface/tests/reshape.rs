//! Remeshing and decimation through the facade: the surface is re-adopted
//! (its queries answer for the new mesh), the vertex map describes the
//! change, and a refused call leaves everything as it was.

use surface::prelude::*;
use surface_testkit::fixture;

fn bunny() -> Surface {
    Surface::load_from_file(fixture("bunny.stl")).unwrap()
}

#[test]
fn a_remeshed_surface_answers_for_its_new_mesh() {
    let mut s = bunny();
    let before = (s.facet_count(), s.vertex_count(), s.volume());
    let inside = s.centroid();
    assert!(s.is_inside(inside));
    let (report, map) = s
        .remesh(&RemeshOptions::with_edge_length(EdgeLength::Relative(1.5)))
        .unwrap();
    assert_eq!(report.facets_before, before.0);
    assert_eq!(report.facets_after, s.facet_count());
    assert!(s.facet_count() < before.0);
    assert_eq!((map.old_count(), map.new_count()), (before.1, s.vertex_count()));
    // Queries are of the new mesh: a vertex of it is at distance 0.
    let v = s.positions()[0];
    assert_eq!(s.signed_distance(v).unwrap(), 0.0);
    assert!(s.is_inside(inside));
    assert!((s.volume() - before.2).abs() < 0.02 * before.2);
}

#[test]
fn a_decimated_surface_maps_each_kept_vertex_to_where_it_went() {
    let mut s = bunny();
    let old_count = s.vertex_count();
    let input = bunny();
    let (report, map) = s
        .decimate(&DecimateOptions::to(DecimateTarget::Ratio(0.25)))
        .unwrap();
    assert!(report.facets_after <= report.facets_before / 4 + 1);
    assert_eq!(map.old_count(), old_count);
    assert!(map.created().is_empty());
    // Per-vertex data carries over to the kept vertices.
    let ids: Vec<usize> = (0..old_count).collect();
    let carried = map.carry(&ids).unwrap();
    assert_eq!(carried.len(), s.vertex_count());
    for (new, &old) in carried.iter().enumerate() {
        assert_eq!(map.new_index(old), Some(new));
        // Each kept vertex is within the reported Hausdorff distance of the input.
        let d = input.signed_distance(s.positions()[new]).unwrap().abs();
        assert!(
            d <= report.hausdorff * (1.0 + 1e-12),
            "{d} > {}",
            report.hausdorff
        );
    }
}

#[test]
fn a_refused_remesh_or_decimation_changes_nothing() {
    let mut s = bunny();
    let (positions, facets) = (s.positions().to_vec(), s.facets().to_vec());
    let err = s
        .remesh(&RemeshOptions::with_edge_length(EdgeLength::Absolute(-1.0)))
        .unwrap_err();
    assert!(
        matches!(err, SurfaceError::Remesh(RemeshError::BadOption { .. })),
        "{err}"
    );
    let err = s
        .decimate(&DecimateOptions::to(DecimateTarget::Ratio(2.0)))
        .unwrap_err();
    assert!(
        matches!(err, SurfaceError::Remesh(RemeshError::BadOption { .. })),
        "{err}"
    );
    assert_eq!((s.positions(), s.facets()), (&positions[..], &facets[..]));
}
