//! Signed distances, closest points and winding numbers on the bundled bunny,
//! with surface-core and surface-bvh alone:
//! `cargo run --release -p surface-bvh --example distance [-- FILE.stl]`.

use surface_bvh::{SignOptions, SignedDistance, WindingAccuracy, WindingNumbers};
use surface_core::{Mesh, ReadOptions, WeldOptions, read_stl};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny.stl").to_owned());
    let mesh = Mesh::from_stl(&read_stl(&path, ReadOptions::STRICT)?, &WeldOptions::EXACT)?;
    let measures = mesh.measures();
    let bounds = measures.bounding_box.ok_or("the file has no facets")?;

    // Pseudo-normal signs on a closed, outward-oriented surface; winding numbers otherwise.
    let sdf = SignedDistance::new(&mesh, &SignOptions::AUTO)?;
    println!(
        "{path}: {} facets, {} vertices, sign from {:?}",
        mesh.facets().len(),
        mesh.positions().len(),
        sdf.method()
    );

    let size = bounds.max - bounds.min;
    let queries = [
        ("centroid", measures.centroid),
        ("box centre", bounds.center()),
        ("a box corner", bounds.max),
        ("far away", bounds.center() + 10.0 * size),
        ("a vertex", mesh.positions()[0]),
    ];
    for (name, p) in queries {
        let s = sdf.signed_closest_point(p).ok_or("the point is not finite")?;
        println!(
            "{name:>13} {:>9.5?}: signed distance {:+.6}, closest point {:.5?} on facet {} ({:?})",
            p.to_array(),
            s.signed_distance,
            s.closest.point.to_array(),
            s.closest.facet,
            s.closest.feature
        );
    }

    // The winding numbers reuse the tree of the signed distance.
    let winding = WindingNumbers::from_bvh(sdf.bvh().clone());
    for (name, p) in [("centroid", measures.centroid), ("a box corner", bounds.max)] {
        println!(
            "{name:>13}: winding number {:.9} (exact), {:.9} (fast), inside {}",
            winding.winding_number(p, WindingAccuracy::EXACT),
            winding.winding_number(p, WindingAccuracy::FAST),
            winding.is_inside(p)
        );
    }
    Ok(())
}
