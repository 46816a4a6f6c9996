//! `surface distance` and `surface winding` against the catalog's probe
//! points (brute-force float64 values from the corpus's `stlstats.py`) on
//! every closed, consistently oriented corpus mesh, as a user runs them.
//! Skips when the corpus is absent unless `SURFACE_REQUIRE_CORPUS=1`.

use std::path::PathBuf;

use serde_json::Value;

mod common;
use common::{surface, surface_fed};

fn corpus() -> Option<(PathBuf, Vec<Value>)> {
    surface_testkit::Corpus::open().map(|c| (c.dir, c.entries))
}

fn numbers(line: &str) -> Vec<f64> {
    line.split_whitespace()
        .map(|f| f.parse().expect("a number"))
        .collect()
}

#[test]
fn winding_exact_and_distance_reproduce_the_catalog_probes() {
    let Some((dir, entries)) = corpus() else { return };
    let mut checked = 0;
    for e in entries
        .iter()
        .filter(|e| e["malformed"] != true && e["stats"]["closed"] == true && e["stats"]["oriented"] == true)
    {
        let name = e["name"].as_str().unwrap();
        let mesh = dir.join(e["file"].as_str().unwrap());
        let mesh = mesh.to_str().unwrap();
        let probes: Vec<&Value> = e["probes"].as_object().expect("probes").values().collect();
        // Print with `{:?}` (shortest round trip) so the points are the catalog's exactly.
        let text: String = probes
            .iter()
            .map(|p| {
                let c: Vec<String> = p["point"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| format!("{:?}", v.as_f64().unwrap()))
                    .collect();
                c.join(" ") + "\n"
            })
            .collect();
        let out = surface_fed(&["winding", mesh, "--points", "-", "--exact"], text.as_bytes());
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let lines: Vec<&str> = std::str::from_utf8(&out.stdout).unwrap().lines().collect();
        assert_eq!(lines.len(), probes.len(), "{name}");
        for (line, p) in lines.iter().zip(&probes) {
            let (got, want) = (numbers(line)[0], p["winding_number"].as_f64().unwrap());
            assert!((got - want).abs() <= 1e-6, "{name}: winding {got} vs {want}");
        }
        for extra in [
            &[][..],
            &["--signed"][..],
            &["--signed", "--sign-method", "winding"][..],
        ] {
            let mut args = vec!["distance", mesh, "--points", "-"];
            args.extend_from_slice(extra);
            let out = surface_fed(&args, text.as_bytes());
            assert!(
                out.status.success(),
                "{name}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let lines: Vec<&str> = std::str::from_utf8(&out.stdout).unwrap().lines().collect();
            assert_eq!(lines.len(), probes.len(), "{name}");
            for (line, p) in lines.iter().zip(&probes) {
                let row = numbers(line);
                assert_eq!(row.len(), 5, "{name}: `{line}`: distance x y z facet");
                let (got, want) = (row[0], p["unsigned_distance"].as_f64().unwrap());
                assert!(
                    (got.abs() - want).abs() <= 1e-9 * want,
                    "{name} {extra:?}: distance {got} vs {want}"
                );
                let w = p["winding_number"].as_f64().unwrap();
                // The automatic sign takes a closed oriented mesh as the solid
                // it bounds, whichever way it faces (c3d-horse faces inward:
                // w = −1 inside); the winding-number sign is w > 0.5.
                let inside = if extra.len() == 1 { w.abs() } else { w };
                if extra.is_empty() {
                    assert!(got >= 0.0);
                } else if (inside - 0.5).abs() > 0.25 {
                    assert_eq!(
                        got < 0.0,
                        inside > 0.5,
                        "{name} {extra:?}: sign of {got} with w = {w}"
                    );
                }
                assert!(row[4] >= 0.0 && row[4].fract() == 0.0, "{name}: facet index");
            }
        }
        checked += 1;
    }
    assert!(checked >= 50, "{checked}");
}

#[test]
fn a_bad_points_line_is_an_error_naming_it_with_status_2() {
    let mesh = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny.stl");
    let file = std::env::temp_dir().join(format!("surface-bad-points-{}.txt", std::process::id()));
    std::fs::write(&file, "0 0 0\n1 2\n").unwrap();
    for sub in ["distance", "winding"] {
        let out = surface(&[sub, mesh, "--points", file.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{sub}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("line 2") && err.lines().count() == 1, "{sub}: {err}");
        assert!(out.stdout.is_empty());
    }
    let out = surface_fed(&["winding", mesh, "--points", "-", "--beta", "0.5"], b"0 0 0\n");
    assert_eq!(out.status.code(), Some(2));
    let _ = std::fs::remove_file(file);
}
