//! Remeshes and decimates an STL file with surface-remesh (and surface-core
//! to read it), printing what each did.
//!
//! `cargo run --release -p surface-remesh --example remesh -- [FILE.stl]`
//! (the bunny fixture by default).

use surface_core::{Mesh, ReadOptions, WeldOptions, read_stl};
use surface_remesh::{DecimateOptions, DecimateTarget, RemeshOptions, decimate, remesh};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny.stl").to_owned());
    let mesh = Mesh::from_stl(&read_stl(&path, ReadOptions::STRICT)?, &WeldOptions::EXACT)?;

    let r = remesh(&mesh, &RemeshOptions::MEAN_EDGE, &mut |_, _| {})?.report;
    let q = r.quality;
    println!(
        "remesh:   {} -> {} facets; {:.1}% of edges within [0.8, 1.33] x {:.4}; {:.1}% of facets with every angle >= 30 degrees; Hausdorff {:.3}% of the diagonal",
        r.facets_before,
        r.facets_after,
        100.0 * q.edges_in_band.unwrap_or(0.0),
        r.target_length,
        100.0 * q.min_angle_at_least_30,
        100.0 * r.hausdorff_relative
    );

    let d = decimate(
        &mesh,
        &DecimateOptions::to(DecimateTarget::Ratio(0.1)),
        &mut |_, _| {},
    )?
    .report;
    println!(
        "decimate: {} -> {} facets ({:?}); Hausdorff {:.3}% of the diagonal",
        d.facets_before,
        d.facets_after,
        d.stop,
        100.0 * d.hausdorff_relative
    );
    Ok(())
}
