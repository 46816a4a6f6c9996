//! Five Taubin pairs at the defaults on the noisy bunny:
//! `cargo run --release --example smooth_taubin`.

use surface::prelude::*;

fn main() -> Result<(), SurfaceError> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny-noisy.stl");
    let mut bunny = Surface::load_from_file(path)?;
    let (v0, a0) = (bunny.volume(), bunny.area());
    let report = bunny.smooth(&Method::Taubin(Taubin::DEFAULT), &SmoothOptions::NONE)?;
    let (v1, a1) = (bunny.volume(), bunny.area());
    println!(
        "Taubin λ = 0.5, μ = −0.53, 5 pairs ({} Laplacian applications), status {}",
        report.laplacian_applications,
        report.status.as_str()
    );
    println!("volume {v0:.6} -> {v1:.6}  drift {:+.3}%", 100.0 * (v1 - v0) / v0);
    println!("area   {a0:.6} -> {a1:.6}  drop  {:.3}%", 100.0 * (a0 - a1) / a0);
    Ok(())
}
