//! What smoothing does to noisy known shapes: Taubin keeps the volume and
//! removes the noise; explicit steps shrink.

use surface_core::Mesh;
use surface_smooth::{Explicit, Method, SmoothOptions, Taubin, smooth};

use crate::{icosphere, moved, noisy};

fn volume(mesh: &Mesh) -> f64 {
    mesh.measures().volume
}

/// RMS distance of the vertices from the sphere of radius `r` about the origin.
fn roughness(mesh: &Mesh, r: f64) -> f64 {
    let p = mesh.positions();
    (p.iter().map(|q| (q.length() - r).powi(2)).sum::<f64>() / p.len() as f64).sqrt()
}

#[test]
fn taubin_keeps_the_volume_of_a_noisy_icosphere_and_explicit_shrinks_it() {
    let clean = icosphere(4, 1.0);
    let input = noisy(&clean, 0.01, 7);
    let v0 = volume(&input);
    let taubin = Method::Taubin(Taubin::DEFAULT);
    let (p, report) = smooth(&input, &taubin, &SmoothOptions::NONE).unwrap();
    assert_eq!(report.laplacian_applications, 10);
    let after = moved(&input, p);
    let drift = (volume(&after) - v0).abs() / v0;
    assert!(drift < 0.01, "Taubin volume drift {drift}");
    // The noise is measurably reduced (mean radius kept near 1).
    let (before_rms, after_rms) = (roughness(&input, 1.0), roughness(&after, 1.0));
    assert!(
        after_rms < 0.5 * before_rms,
        "roughness {before_rms} -> {after_rms}"
    );
    // Explicit smoothing with the same number of applications loses clearly more.
    let explicit = Method::Explicit(Explicit::new(0.5, 10));
    let (q, _) = smooth(&input, &explicit, &SmoothOptions::NONE).unwrap();
    let shrink = (v0 - volume(&moved(&input, q))) / v0;
    assert!(
        shrink > 3.0 * drift && shrink > 0.01,
        "explicit lost {shrink}, Taubin drifted {drift}"
    );
}

#[test]
fn taubin_on_the_noisy_bunny_keeps_volume_and_drops_area_within_the_measured_band() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny.stl");
    let stl = surface_core::read_stl(path, surface_core::ReadOptions::STRICT).unwrap();
    let bunny = Mesh::from_stl(&stl, &surface_core::WeldOptions::EXACT).unwrap();
    let input = noisy(&bunny, 0.01, 1);
    let (v0, a0) = (volume(&input), input.measures().area);
    let (p, _) = smooth(&input, &Method::Taubin(Taubin::DEFAULT), &SmoothOptions::NONE).unwrap();
    let after = moved(&input, p);
    let drift = (volume(&after) - v0) / v0;
    let area_drop = (a0 - after.measures().area) / a0;
    assert!(drift.abs() < 0.01, "volume drift {drift}");
    // Measured on this fixture and seed: documented in docs/smoothing.md.
    assert!((0.10..0.30).contains(&area_drop), "area drop {area_drop}");
    let (q, _) = smooth(
        &input,
        &Method::Explicit(Explicit::new(0.5, 10)),
        &SmoothOptions::NONE,
    )
    .unwrap();
    let shrink = (v0 - volume(&moved(&input, q))) / v0;
    assert!(shrink > 3.0 * drift.abs(), "explicit lost {shrink}");
}
