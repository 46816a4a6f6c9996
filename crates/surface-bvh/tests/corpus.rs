//! The catalog's probe points (brute-force float64 winding numbers and
//! unsigned distances, computed by the corpus's `stlstats.py`) for every
//! closed, consistently oriented corpus mesh.

mod common;

use common::corpus;
use surface_bvh::{SignOptions, SignedDistance, WindingAccuracy, WindingNumbers};
use surface_core::glam::DVec3;

#[test]
fn probe_points_match_the_catalog_on_closed_oriented_meshes() {
    let Some((dir, entries)) = corpus() else { return };
    let mut checked = 0;
    let mut worst_fast = 0.0f64;
    for e in entries.iter().filter(|e| common::closed_oriented(e)) {
        let name = e["name"].as_str().unwrap();
        let mesh = common::load(&dir, e);
        let sdf = SignedDistance::new(&mesh, &SignOptions::AUTO).unwrap();
        sdf.validate().unwrap();
        let w = WindingNumbers::from_bvh(sdf.bvh().clone());
        let probes = e["probes"].as_object().expect("probes");
        for (label, probe) in probes {
            let p: Vec<f64> = probe["point"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            let p = DVec3::new(p[0], p[1], p[2]);
            let want_w = probe["winding_number"].as_f64().unwrap();
            let want_d = probe["unsigned_distance"].as_f64().unwrap();
            let got_w = w.winding_number(p, WindingAccuracy::EXACT);
            assert!(
                (got_w - want_w).abs() <= 1e-6,
                "{name} {label}: w {got_w} vs {want_w}"
            );
            let fast = w.winding_number(p, WindingAccuracy::FAST);
            worst_fast = worst_fast.max((fast - want_w).abs());
            let s = sdf.signed_closest_point(p).unwrap();
            let got_d = s.signed_distance.abs();
            assert!(
                (got_d - want_d).abs() <= 1e-9 * want_d.max(f64::MIN_POSITIVE),
                "{name} {label}: d {got_d} vs {want_d}"
            );
            // `Auto` signs a closed oriented mesh by the solid it bounds,
            // whichever way it faces: inside where the catalog's winding
            // number is ±1 (c3d-horse faces inward, w = −1 inside).
            if (want_w.abs() - 0.5).abs() > 0.25 && got_d > 0.0 {
                assert_eq!(
                    s.signed_distance < 0.0,
                    want_w.abs() > 0.5,
                    "{name} {label}: sign"
                );
            }
        }
        checked += 1;
    }
    eprintln!("{checked} closed oriented meshes checked; fast (β = 2) winding numbers within {worst_fast:e}");
    // Barill et al.'s β = 2 trades accuracy for speed; far from 0.5 still.
    assert!(worst_fast < 0.05, "{worst_fast}");
    assert!(checked >= 50, "{checked}");
}
