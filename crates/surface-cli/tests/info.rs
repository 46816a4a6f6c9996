//! `surface info` against the shared corpus catalog, as a user runs it.
//! Skips when the corpus is absent unless `SURFACE_REQUIRE_CORPUS=1`.

use std::path::PathBuf;

use serde_json::Value;

mod common;
use common::surface;

fn corpus() -> Option<(PathBuf, Vec<Value>)> {
    surface_testkit::Corpus::open().map(|c| (c.dir, c.entries))
}

#[test]
fn info_json_agrees_with_the_catalog_on_every_mesh() {
    let Some((dir, entries)) = corpus() else { return };
    let mut checked = 0;
    for e in entries.iter().filter(|e| e["malformed"] != true) {
        let path = dir.join(e["file"].as_str().unwrap());
        let out = surface(&["info", path.to_str().unwrap(), "--json"]);
        assert!(
            out.status.success(),
            "{}: {}",
            e["name"],
            String::from_utf8_lossy(&out.stderr)
        );
        let ours: Value = serde_json::from_slice(&out.stdout).unwrap();
        let s = &e["stats"];
        let name = &e["name"];
        for (key, theirs) in [
            ("faces", "faces"),
            ("vertices", "vertices_welded"),
            ("edges", "edges"),
            ("boundary_edges", "boundary_edges"),
            ("nonmanifold_edges", "nonmanifold_edges"),
            ("collapsed_faces", "collapsed_faces"),
            ("zero_area_faces", "zero_area_faces"),
            ("duplicate_faces", "duplicate_faces"),
            ("components", "components"),
            ("euler", "euler"),
            ("oriented", "oriented"),
            ("closed", "closed"),
            ("bbox_min", "bbox_min"),
            ("bbox_max", "bbox_max"),
        ] {
            assert_eq!(ours[key], s[theirs], "{name}: {key}");
        }
        assert_eq!(ours["format"], e["read"]["format"], "{name}");
        let rel = |a: &Value, b: &Value| {
            let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            (a - b).abs() / a.abs().max(b.abs())
        };
        assert!(rel(&ours["area"], &s["area"]) <= 1e-9, "{name}: area");
        if s["closed"] == true && s["oriented"] == true {
            assert!(rel(&ours["volume"], &s["volume"]) <= 1e-9, "{name}: volume");
        }
        checked += 1;
    }
    assert_eq!(checked, 110);
}

#[test]
fn info_on_malformed_files_reads_or_exits_2_with_one_line() {
    let Some((dir, entries)) = corpus() else { return };
    for e in entries.iter().filter(|e| e["malformed"] == true) {
        let path = dir.join(e["file"].as_str().unwrap());
        let out = surface(&["info", path.to_str().unwrap(), "--json"]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{}: {stderr}", e["name"]);
        match out.status.code() {
            Some(0) => {
                let ours: Value = serde_json::from_slice(&out.stdout).unwrap();
                let reference = e["stats"]["faces"].as_u64().unwrap_or(0);
                assert_eq!(ours["faces"].as_u64(), Some(reference), "{}", e["name"]);
            }
            Some(2) => {
                assert_eq!(stderr.lines().count(), 1, "{}: {stderr}", e["name"]);
                assert!(
                    stderr.contains(path.file_name().unwrap().to_str().unwrap()),
                    "{stderr}"
                );
                assert!(out.stdout.is_empty());
            }
            other => panic!("{}: exit {other:?}", e["name"]),
        }
    }
}

#[test]
fn bad_arguments_exit_2_naming_the_problem() {
    let out = surface(&["info", "no-such-file.stl"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no-such-file.stl"));
    let out = surface(&["info", "x.stl", "--weld-tolerance", "-1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--weld-tolerance"));
    // Usage errors are one line too, with clap's tip.
    for args in [
        &["smooth", "x.stl", "-o", "y.stl", "--lamda", "3"][..],
        &["smooth"],
        &[
            "distance",
            "x.stl",
            "--points",
            "p",
            "--sign-method",
            "nope",
            "--signed",
        ],
        &["no-such-command"],
    ] {
        let out = surface(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("surface: ") && err.trim_end().ends_with("(see --help)"),
            "{err}"
        );
    }
    let out = surface(&["smooth", "x.stl", "-o", "y.stl", "--lamda", "3"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("'--lambda'"));
}
