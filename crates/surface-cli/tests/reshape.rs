//! `surface remesh` and `surface decimate` as a user runs them: the JSON
//! figures agree with the library's report and with `surface info` on the
//! written file; bad options are refused by flag, before anything is
//! written; a non-manifold input is refused naming the edge.

use std::path::PathBuf;

use serde_json::Value;
use surface::prelude::*;

mod common;
use common::{failure_line, surface};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("surface-cli-reshape-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

const BUNNY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny.stl");

fn json_of(args: &[&str]) -> Value {
    let run = surface(args);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    serde_json::from_slice(&run.stdout).unwrap()
}

#[test]
fn remesh_reports_the_library_figures_and_writes_what_it_reports() {
    let out = scratch("remeshed.stl");
    let r = json_of(&[
        "remesh",
        BUNNY,
        "-o",
        out.to_str().unwrap(),
        "--relative",
        "1.2",
        "--json",
    ]);
    // The library, on the same input and options, gives the same figures.
    let mut s = Surface::load_from_file(BUNNY).unwrap();
    let (report, _) = s
        .remesh(&RemeshOptions::with_edge_length(EdgeLength::Relative(1.2)))
        .unwrap();
    assert_eq!(r["facets_after"], report.facets_after);
    assert_eq!(r["hausdorff"], report.hausdorff);
    assert_eq!(
        r["quality"]["edges_in_band"],
        report.quality.edges_in_band.unwrap()
    );
    let info = json_of(&["info", out.to_str().unwrap(), "--json"]);
    assert_eq!(info["faces"], r["facets_after"]);
    assert_eq!(info["closed"], true);
    assert_eq!(info["nonmanifold_edges"], 0);
}

#[test]
fn decimate_reaches_the_ratio_and_the_file_holds_it() {
    let out = scratch("decimated.stl");
    let r = json_of(&[
        "decimate",
        BUNNY,
        "-o",
        out.to_str().unwrap(),
        "--ratio",
        "0.1",
        "--json",
    ]);
    assert_eq!(r["stop"], "target");
    let after = r["facets_after"].as_u64().unwrap();
    assert!(after <= r["target_facets"].as_u64().unwrap());
    let info = json_of(&["info", out.to_str().unwrap(), "--json"]);
    assert_eq!(info["faces"].as_u64(), Some(after));
    assert_eq!(
        (info["closed"].clone(), info["oriented"].clone()),
        (Value::Bool(true), Value::Bool(true))
    );
    let by_count = json_of(&[
        "decimate",
        BUNNY,
        "-o",
        out.to_str().unwrap(),
        "--target-facets",
        "500",
        "--json",
    ]);
    assert!(by_count["facets_after"].as_u64().unwrap() <= 500);
}

#[test]
fn bad_options_are_refused_by_flag_and_nothing_is_written() {
    let out = scratch("never.stl");
    for (args, flag) in [
        (
            vec!["remesh", "--edge-length", "-1"],
            "--edge-length/--relative: ",
        ),
        (vec!["remesh", "--relative", "0"], "--edge-length/--relative: "),
        (vec!["remesh", "--feature-angle", "200"], "--feature-angle: "),
        (vec!["remesh", "--adaptive", "2", "1"], "--adaptive: "),
        (vec!["decimate", "--ratio", "1.5"], "--ratio: "),
        (vec!["decimate", "--max-error", "-0.1"], "--max-error: "),
    ] {
        let mut full = args.clone();
        full.extend([BUNNY, "-o", out.to_str().unwrap()]);
        let line = failure_line(&surface(&full));
        assert!(line.starts_with(&format!("surface: {flag}")), "{args:?}: {line}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
    let line = failure_line(&surface(&["decimate", BUNNY, "-o", out.to_str().unwrap()]));
    assert!(line.contains("--target-facets"), "{line}");
}

#[test]
fn a_non_manifold_input_is_refused_naming_the_edge() {
    // Three facets on one edge, written as ASCII STL.
    let input = scratch("fin.stl");
    std::fs::write(
        &input,
        "solid fin\n\
         facet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n vertex 0 1 0\n endloop\nendfacet\n\
         facet normal 0 0 1\n outer loop\n vertex 1 0 0\n vertex 0 0 0\n vertex 0 0 1\n endloop\nendfacet\n\
         facet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n vertex 0 -1 0\n endloop\nendfacet\n\
         endsolid fin\n",
    )
    .unwrap();
    let out = scratch("fin-out.stl");
    for command in ["remesh", "decimate"] {
        let mut args = vec![command, input.to_str().unwrap(), "-o", out.to_str().unwrap()];
        if command == "decimate" {
            args.extend(["--ratio", "0.5"]);
        }
        let line = failure_line(&surface(&args));
        assert!(line.contains("edge 0-1 is shared by 3 facets"), "{line}");
        assert!(!out.exists());
    }
}
