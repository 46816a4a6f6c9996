//! One half-strength explicit pass before saving, as a pipeline building block:
//! `cargo run --release --example smooth_explicit`.

use surface::prelude::*;

fn main() -> Result<(), SurfaceError> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny-noisy.stl");
    let mut bunny = Surface::load_from_file(path)?;
    let (v0, a0) = (bunny.volume(), bunny.area());
    bunny.smooth(&Method::Explicit(Explicit::new(0.25, 1)), &SmoothOptions::NONE)?;
    let out = std::env::temp_dir().join("bunny-explicit-pass.stl");
    bunny.save_into_file(&out, StlFormat::Binary)?;
    println!(
        "one explicit step, λ = 0.25: volume {:+.3}%, area {:+.3}%",
        100.0 * (bunny.volume() - v0) / v0,
        100.0 * (bunny.area() - a0) / a0
    );
    println!("saved {}", out.display());
    Ok(())
}
