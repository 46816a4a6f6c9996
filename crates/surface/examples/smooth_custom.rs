//! Stronger Taubin smoothing (λ = 0.6, μ = −0.65, 10 pairs), then a request
//! that breaks the band-pass condition, refused with the surface unchanged:
//! `cargo run --release --example smooth_custom`.

use surface::prelude::*;

fn main() -> Result<(), SurfaceError> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny-noisy.stl");
    let mut bunny = Surface::load_from_file(path)?;
    let v0 = bunny.volume();
    let strong = Method::Taubin(Taubin::new(0.6, -0.65, 10));
    let report = bunny.smooth(&strong, &SmoothOptions::NONE)?;
    let v1 = bunny.volume();
    println!(
        "λ = 0.6, μ = −0.65, 10 pairs: {} applications, volume drift {:+.3}%",
        report.laplacian_applications,
        100.0 * (v1 - v0) / v0
    );
    let positions = bunny.positions().to_vec();
    let low_pass = Method::Taubin(Taubin::new(0.5, -0.4, 5));
    match bunny.smooth(&low_pass, &SmoothOptions::NONE) {
        Ok(_) => println!("unexpected: λ = 0.5, μ = −0.4 was accepted"),
        Err(e) => println!("λ = 0.5, μ = −0.4 refused: {e}"),
    }
    assert_eq!(
        bunny.positions(),
        positions.as_slice(),
        "a refused call changes nothing"
    );
    println!("surface unchanged: volume {:.6}", bunny.volume());
    Ok(())
}
