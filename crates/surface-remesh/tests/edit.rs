//! The editable mesh: random sequences of splits, collapses and flips keep
//! every invariant (`validate`), and the mesh they leave is closed, oriented
//! and of the same Euler characteristic, checked by surface-core's own
//! connectivity (an independent reading of the result).

use proptest::prelude::*;
use surface_core::{Mesh, glam::DVec3};
use surface_remesh::{EditLimits, EditMesh, RemeshError};
use surface_testkit::icosphere;

/// An open mesh: a square of 2 × 2 quads, 8 facets, with a boundary.
fn grid() -> Mesh {
    let positions = (0..9)
        .map(|i| DVec3::new((i % 3) as f64, (i / 3) as f64, 0.0))
        .collect();
    let mut facets = Vec::new();
    for y in 0..2u32 {
        for x in 0..2u32 {
            let a = 3 * y + x;
            facets.push([a, a + 1, a + 4]);
            facets.push([a, a + 4, a + 3]);
        }
    }
    Mesh::from_indexed(positions, facets).unwrap()
}

/// One random edit: which kind, and which live edge (as a fraction of the
/// edges) to apply it to.
#[derive(Clone, Copy, Debug)]
enum Op {
    Split(f64, f64),
    Collapse(f64),
    Flip(f64),
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        (0.0..1.0f64, 0.1..0.9f64).prop_map(|(e, s)| Op::Split(e, s)),
        (0.0..1.0f64).prop_map(Op::Collapse),
        (0.0..1.0f64).prop_map(Op::Flip),
    ]
}

/// Applies `ops` to `edit` where each is allowed (the operation's own
/// checks decide), validating after each.
fn apply(edit: &mut EditMesh, ops: &[Op]) {
    for &op in ops {
        let edges: Vec<u32> = edit.edges().collect();
        let pick = |f: f64| edges[((f * edges.len() as f64) as usize).min(edges.len() - 1)];
        match op {
            Op::Split(e, s) => {
                let h = pick(e);
                let (a, b) = (edit.position(edit.tail(h)), edit.position(edit.head(h)));
                edit.split(h, a.lerp(b, s));
            }
            Op::Collapse(e) => {
                let h = pick(e);
                if edit.facet_count() > 8
                    && edit.collapse_is_topologically_ok(h)
                    && edit.collapse_is_geometrically_ok(h, edit.position(edit.head(h)), &EditLimits::DEFAULT)
                {
                    let p = edit.position(edit.head(h));
                    edit.collapse(h, p);
                }
            }
            Op::Flip(e) => {
                let h = pick(e);
                if edit.flip_is_topologically_ok(h) {
                    edit.flip(h);
                }
            }
        }
        edit.validate().unwrap_or_else(|e| panic!("after {op:?}: {e}"));
    }
}

/// The figures surface-core reads off a mesh: closed, oriented, manifold,
/// Euler characteristic.
fn topology(mesh: &Mesh) -> (bool, bool, bool, i64) {
    let c = mesh.connectivity();
    (
        c.is_closed(),
        c.is_oriented(),
        c.is_manifold(),
        c.euler_characteristic(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn random_edits_of_a_sphere_keep_it_a_closed_oriented_sphere(ops in prop::collection::vec(op(), 1..120)) {
        let sphere = icosphere(1, 1.0);
        let mut edit = EditMesh::from_mesh(&sphere).unwrap();
        apply(&mut edit, &ops);
        let (mesh, map) = edit.to_mesh().unwrap();
        prop_assert_eq!(topology(&mesh), (true, true, true, 2));
        prop_assert_eq!(map.old_count(), sphere.positions().len());
        prop_assert_eq!(map.new_count(), mesh.positions().len());
        // Every new vertex is a kept input vertex or a created one.
        let kept = map.iter().flatten().count();
        prop_assert_eq!(kept + map.created().len(), mesh.positions().len());
    }

    #[test]
    fn random_edits_of_an_open_grid_keep_one_boundary_loop(ops in prop::collection::vec(op(), 1..80)) {
        let mut edit = EditMesh::from_mesh(&grid()).unwrap();
        apply(&mut edit, &ops);
        let (mesh, _) = edit.to_mesh().unwrap();
        let (closed, oriented, manifold, euler) = topology(&mesh);
        prop_assert_eq!((closed, oriented, manifold, euler), (false, true, true, 1));
    }
}

#[test]
fn splitting_keeps_the_surface_and_collapsing_back_restores_the_facet_count() {
    let sphere = icosphere(2, 1.0);
    let mut edit = EditMesh::from_mesh(&sphere).unwrap();
    let facets = edit.facet_count();
    let h = edit.edges().next().unwrap();
    let (a, b) = (edit.tail(h), edit.head(h));
    let m = edit.split(h, 0.5 * (edit.position(a) + edit.position(b)));
    assert_eq!(edit.facet_count(), facets + 2);
    let back = edit
        .find_halfedge(m, b)
        .map(|g| {
            if edit.tail(g) == m {
                g
            } else {
                edit.twin(g).unwrap()
            }
        })
        .unwrap();
    assert!(edit.collapse_is_topologically_ok(back));
    let p = edit.position(b);
    edit.collapse(back, p);
    edit.validate().unwrap();
    assert_eq!(edit.facet_count(), facets);
    let (mesh, map) = edit.to_mesh().unwrap();
    assert!(map.created().is_empty());
    assert_eq!(mesh.measures().volume, sphere.measures().volume);
}

#[test]
fn flipping_an_edge_and_then_its_flip_gives_back_the_mesh() {
    let sphere = icosphere(1, 1.0);
    let mut edit = EditMesh::from_mesh(&sphere).unwrap();
    let h = edit.edges().nth(7).unwrap();
    let (a, b) = (edit.tail(h), edit.head(h));
    assert!(edit.flip_is_topologically_ok(h));
    edit.flip(h);
    edit.validate().unwrap();
    assert!(edit.find_halfedge(a, b).is_none());
    // The new diagonal, flipped again, restores the edge a-b and the surface.
    let diagonal = edit
        .edges()
        .find(|&g| {
            let mut copy = edit.clone();
            copy.flip_is_topologically_ok(g) && {
                copy.flip(g);
                copy.find_halfedge(a, b).is_some()
            }
        })
        .unwrap();
    edit.flip(diagonal);
    let (mesh, _) = edit.to_mesh().unwrap();
    assert!((mesh.measures().volume - sphere.measures().volume).abs() < 1e-15);
    assert_eq!(topology(&mesh), (true, true, true, 2));
}

#[test]
fn the_link_condition_refuses_a_collapse_that_would_pinch_a_tetrahedron() {
    let tetrahedron = Mesh::from_indexed(
        vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
        vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]],
    )
    .unwrap();
    let edit = EditMesh::from_mesh(&tetrahedron).unwrap();
    assert!(edit.edges().all(|h| !edit.collapse_is_topologically_ok(h)));
}

#[test]
fn non_manifold_input_is_refused_with_the_offending_element_named() {
    // Three facets on the edge 0-1.
    let fin = Mesh::from_indexed(
        vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::NEG_Y],
        vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]],
    )
    .unwrap();
    assert_eq!(
        EditMesh::from_mesh(&fin).unwrap_err(),
        RemeshError::NonManifoldEdge {
            edge: [0, 1],
            facets: 3
        }
    );
    // Two facets running the same way along 0-1.
    let flipped = Mesh::from_indexed(
        vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
        vec![[0, 1, 2], [0, 1, 3]],
    )
    .unwrap();
    assert_eq!(
        EditMesh::from_mesh(&flipped).unwrap_err(),
        RemeshError::MisorientedEdge { edge: [0, 1] }
    );
    // Two fans touching at vertex 0.
    let bowtie = Mesh::from_indexed(
        vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::NEG_X, DVec3::NEG_Y],
        vec![[0, 1, 2], [0, 3, 4]],
    )
    .unwrap();
    assert_eq!(
        EditMesh::from_mesh(&bowtie).unwrap_err(),
        RemeshError::NonManifoldVertex { vertex: 0 }
    );
    // A facet with a repeated vertex.
    let collapsed =
        Mesh::from_indexed(vec![DVec3::ZERO, DVec3::X, DVec3::Y], vec![[0, 1, 2], [0, 0, 1]]).unwrap();
    assert_eq!(
        EditMesh::from_mesh(&collapsed).unwrap_err(),
        RemeshError::CollapsedFacet { facet: 1 }
    );
}
