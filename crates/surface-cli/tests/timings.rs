//! `--timings`: every subcommand prints one JSON object on stderr with the
//! same stages, which add up to no more than the whole.

mod common;

use common::{surface, surface_fed};
use serde_json::Value;
use surface_testkit::Scratch;

const STAGES: [&str; 7] = [
    "read_seconds",
    "weld_seconds",
    "connectivity_seconds",
    "measures_seconds",
    "setup_seconds",
    "algorithm_seconds",
    "write_seconds",
];

/// The timings object of a run's stderr (its last line), checked: every
/// stage present, non-negative, and the stages and `other_seconds` adding
/// up to `total_seconds`.
fn timings(out: &std::process::Output, command: &str) -> Value {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stderr = String::from_utf8(out.stderr.clone()).expect("UTF-8");
    let last = stderr.lines().last().expect("a line on stderr");
    let t: Value = serde_json::from_str(last).expect("one JSON object");
    assert_eq!(t["command"], command, "{t}");
    let mut sum = 0.0;
    for stage in STAGES {
        let s = t[stage].as_f64().unwrap_or_else(|| panic!("{stage} in {t}"));
        assert!(s >= 0.0, "{t}");
        sum += s;
    }
    let total = t["total_seconds"].as_f64().expect("total");
    let other = t["other_seconds"].as_f64().expect("other");
    assert!(sum <= total && other >= 0.0, "{t}");
    assert!((sum + other - total).abs() <= 1e-6 * total.max(1.0), "{t}");
    t
}

#[test]
fn every_subcommand_reports_its_stages() {
    let bunny = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny.stl");
    let dir = Scratch::new("timings");
    let out_stl = dir.path("out.stl");
    let out_csv = dir.path("out.csv");
    let (out_stl, out_csv) = (out_stl.to_str().unwrap(), out_csv.to_str().unwrap());

    let t = timings(&surface(&["info", bunny, "--json", "--timings"]), "info");
    // A binary file is read by the weld itself.
    assert_eq!(t["read_seconds"].as_f64(), Some(0.0), "{t}");
    assert!(t["weld_seconds"].as_f64().unwrap() > 0.0, "{t}");
    assert!(t["measures_seconds"].as_f64().unwrap() > 0.0, "{t}");
    // Text is read first, then welded.
    let ascii = dir.path("bunny-ascii.stl");
    surface(&["convert", bunny, "-o", ascii.to_str().unwrap(), "--to", "ascii"]);
    let t = timings(
        &surface(&["info", ascii.to_str().unwrap(), "--json", "--timings"]),
        "info",
    );
    assert!(t["read_seconds"].as_f64().unwrap() > 0.0, "{t}");
    assert_eq!(t["facets"], 3674, "{t}");

    let t = timings(&surface(&["smooth", bunny, "-o", out_stl, "--timings"]), "smooth");
    for stage in [
        "weld_seconds",
        "setup_seconds",
        "algorithm_seconds",
        "write_seconds",
    ] {
        assert!(t[stage].as_f64().unwrap() > 0.0, "{stage}: {t}");
    }

    let t = timings(
        &surface(&["convert", bunny, "-o", out_stl, "--timings"]),
        "convert",
    );
    assert_eq!(t["weld_seconds"].as_f64(), Some(0.0), "no welding: {t}");
    assert!(t["write_seconds"].as_f64().unwrap() > 0.0, "{t}");

    let t = timings(
        &surface(&["curvature", bunny, "-o", out_csv, "--timings"]),
        "curvature",
    );
    assert!(t["algorithm_seconds"].as_f64().unwrap() > 0.0, "{t}");

    for (args, command) in [
        (
            &["distance", bunny, "--points", "-", "--signed", "--timings"][..],
            "distance",
        ),
        (&["winding", bunny, "--points", "-", "--timings"][..], "winding"),
    ] {
        let out = surface_fed(args, b"0 0 0\n1,2,3\n");
        assert_eq!(std::str::from_utf8(&out.stdout).unwrap().lines().count(), 2);
        let t = timings(&out, command);
        assert_eq!(t["points"], 2, "{t}");
        assert!(t["setup_seconds"].as_f64().unwrap() > 0.0, "{t}");
        assert!(t["queries_per_second"].as_f64().unwrap() > 0.0, "{t}");
    }
}

#[test]
fn without_the_flag_nothing_is_printed_on_stderr() {
    let bunny = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny.stl");
    let out = surface(&["info", bunny, "--json"]);
    assert!(out.status.success() && out.stderr.is_empty(), "{out:?}");
}
