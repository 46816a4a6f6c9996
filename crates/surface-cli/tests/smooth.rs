//! `surface smooth` as a user runs it.

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

mod common;
use common::surface;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("surface-cli-smooth-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

const BUNNY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny.stl");

#[test]
fn json_reports_the_figures_and_the_output_reads_back() {
    let out = scratch("bunny.stl");
    let run = surface(&["smooth", BUNNY, "-o", out.to_str().unwrap(), "--json"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let r: Value = serde_json::from_slice(&run.stdout).unwrap();
    for key in [
        "volume_before",
        "volume_after",
        "area_before",
        "area_after",
        "status",
        "degenerate_triangles",
        "laplacian_applications",
        "setup_seconds",
        "seconds",
    ] {
        assert!(!r[key].is_null(), "{key} missing from {r}");
    }
    assert_eq!(r["laplacian_applications"], 10);
    assert_eq!(r["status"], "ok");
    let info = surface(&["info", out.to_str().unwrap(), "--json"]);
    let i: Value = serde_json::from_slice(&info.stdout).unwrap();
    let (reported, measured) = (r["volume_after"].as_f64().unwrap(), i["volume"].as_f64().unwrap());
    // The file stores f32: agreement to f32 precision.
    assert!(
        (reported - measured).abs() <= 1e-5 * reported,
        "{reported} vs {measured}"
    );
}

#[test]
fn iterations_default_to_5_pairs_or_steps_and_one_solve() {
    let out = scratch("defaults.stl");
    for (method, applications, solves) in [("taubin", 10, 0), ("explicit", 5, 0), ("implicit", 0, 1)] {
        let run = surface(&[
            "smooth",
            BUNNY,
            "-o",
            out.to_str().unwrap(),
            "--method",
            method,
            "--json",
        ]);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        let r: Value = serde_json::from_slice(&run.stdout).unwrap();
        assert_eq!(r["laplacian_applications"], applications, "{method}");
        assert_eq!(r["solves"], solves, "{method}");
    }
}

#[test]
fn a_band_pass_violation_exits_2_and_writes_nothing() {
    let out = scratch("never.stl");
    let run = surface(&["smooth", BUNNY, "-o", out.to_str().unwrap(), "--mu", "-0.4"]);
    assert_eq!(run.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("--mu") && stderr.contains("band-pass"),
        "{stderr}"
    );
    assert_eq!(stderr.lines().count(), 1);
    assert!(!out.exists());
    for bad in [
        ["--lambda", "0"],
        ["--lambda", "1.5"],
        ["--iterations", "0"],
        ["--feature-angle", "200"],
    ] {
        let run = surface(&["smooth", BUNNY, "-o", out.to_str().unwrap(), bad[0], bad[1]]);
        assert_eq!(run.status.code(), Some(2), "{bad:?}");
        assert!(String::from_utf8_lossy(&run.stderr).contains(bad[0]), "{bad:?}");
        assert!(!out.exists());
    }
    let run = surface(&["smooth", BUNNY, "-o", out.to_str().unwrap(), "--lambda", "2"]);
    assert_eq!(
        String::from_utf8_lossy(&run.stderr).trim_end(),
        "surface: --lambda: lambda = 2 must be in (0, 1]"
    );
    let run = surface(&[
        "smooth",
        BUNNY,
        "-o",
        out.to_str().unwrap(),
        "--method",
        "implicit",
        "--tau",
        "-1",
    ]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("--tau"));
    assert!(!out.exists());
}

/// The densely sampled closed meshes of the corpus (scans, subdivision and
/// fine CAD surfaces), for which the band-pass filter is meant: it keeps
/// their volume within 1% by itself. On coarse meshes (a 12-facet cube,
/// 100-facet CAD parts) every vertex is "high frequency" and any Laplacian
/// filter rounds the shape off, which is why the command rescales closed
/// surfaces unless `--no-preserve-volume` is given.
const DENSE: &[&str] = &[
    "bunny-npm",
    "c3d-horse",
    "c3d-spot",
    "c3d-nefertiti",
    "c3d-rocker-arm",
    "c3d-homer",
    "igl-bunny",
    "igl-fertility",
    "igl-armadillo",
    "igl-fandisk",
    "igl-3holes",
    "igl-bumpy",
    "igl-screwdriver",
    "igl-cheburashka",
    "trimesh-torus",
    "trimesh-unit_sphere",
    "trimesh-ballA",
    "trimesh-busted",
    "trimesh-quadknot",
    "fossil-cube-04",
    "fossil-cube-06",
    "npstl-bwb",
];

#[test]
fn defaults_keep_the_volume_of_closed_corpus_meshes() {
    let Some(corpus) = surface_testkit::Corpus::open() else {
        return;
    };
    let (dir, entries) = (corpus.dir.clone(), corpus.entries.clone());
    let out = scratch("corpus.stl");
    let (mut dense, mut all) = (0, 0);
    for e in entries.iter().filter(|e| e["malformed"] != true) {
        let s = &e["stats"];
        if s["closed"] != true || s["oriented"] != true {
            continue;
        }
        let path = dir.join(e["file"].as_str().unwrap());
        let drift = |extra: &[&str]| {
            let mut args = vec![
                "smooth",
                path.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
                "--json",
            ];
            args.extend_from_slice(extra);
            let run = surface(&args);
            assert!(
                run.status.success(),
                "{}: {}",
                e["name"],
                String::from_utf8_lossy(&run.stderr)
            );
            let r: Value = serde_json::from_slice(&run.stdout).unwrap();
            assert_eq!(r["volume_preserved"], !extra.contains(&"--no-preserve-volume"));
            r["volume_drift_percent"].as_f64().unwrap()
        };
        if DENSE.contains(&e["name"].as_str().unwrap()) {
            let d = drift(&["--no-preserve-volume"]);
            assert!(
                d.abs() < 1.0,
                "{}: volume drift {d}% of the filter alone",
                e["name"]
            );
            dense += 1;
        }
        let d = drift(&[]);
        assert!(d.abs() < 1e-9, "{}: drift {d}% with the defaults", e["name"]);
        all += 1;
    }
    assert_eq!(dense, DENSE.len());
    assert!(all > 50, "{all}");
}

#[test]
fn open_surfaces_are_not_rescaled_unless_asked_and_then_refused() {
    // A unit square of two facets, with a raised centre: open, no volume.
    let input = scratch("open.stl");
    let facets = [
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 0.5, 0.2]],
        [[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.5, 0.5, 0.2]],
        [[1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.5, 0.5, 0.2]],
        [[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.5, 0.5, 0.2]],
    ];
    let mut text = String::from("solid open\n");
    for f in facets {
        text.push_str(" facet normal 0 0 1\n  outer loop\n");
        for [x, y, z] in f {
            text.push_str(&format!("   vertex {x} {y} {z}\n"));
        }
        text.push_str("  endloop\n endfacet\n");
    }
    text.push_str("endsolid open\n");
    std::fs::write(&input, text).unwrap();
    let out = scratch("open-smooth.stl");
    let run = surface(&[
        "smooth",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let r: Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(r["volume_preserved"], false);
    assert!(r["volume_scale"].is_null());
    std::fs::remove_file(&out).unwrap();
    let run = surface(&[
        "smooth",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--preserve-volume",
    ]);
    assert_eq!(run.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("--preserve-volume"), "{stderr}");
    assert!(!out.exists());
    let both = surface(&[
        "smooth",
        BUNNY,
        "-o",
        out.to_str().unwrap(),
        "--preserve-volume",
        "--no-preserve-volume",
    ]);
    assert_eq!(both.status.code(), Some(2));
    assert!(!out.exists());
}

/// A corpus mesh's path, if the corpus is present.
fn corpus_file(name: &str) -> Option<String> {
    let corpus = surface_testkit::Corpus::open()?;
    Some(corpus.path(corpus.entry(name)).to_str()?.to_owned())
}

#[test]
fn implicit_tau_past_the_bound_is_an_error_in_our_words_and_below_it_is_honest() {
    let Some(sphere) = corpus_file("trimesh-unit_sphere") else {
        return;
    };
    let out = scratch("tau.stl");
    let o = out.to_str().unwrap();
    for tau in ["1e9", "1e20", "1e300"] {
        let run = surface(&[
            "smooth", &sphere, "-o", o, "--method", "implicit", "--tau", tau, "--json",
        ]);
        assert_eq!(run.status.code(), Some(2), "{tau}");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(
            stderr.starts_with(&format!("surface: --tau: tau = {tau} ")),
            "{stderr}"
        );
        assert!(
            stderr.contains("above 1e6 ") && !stderr.contains("Pivot"),
            "{stderr}"
        );
        assert_eq!(stderr.lines().count(), 1);
        assert!(!out.exists());
    }
    let run = surface(&[
        "smooth", &sphere, "-o", o, "--method", "implicit", "--tau", "1e5", "--json",
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let r: Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(r["status"], "ok");
    assert_eq!(r["degenerate_triangles"], 0);
    let (v0, v1) = (
        r["volume_before"].as_f64().unwrap(),
        r["volume_after"].as_f64().unwrap(),
    );
    // Preserved is claimed only within the tolerance, and here it holds.
    assert_eq!(r["volume_preserved"], true);
    assert!((v1 - v0).abs() <= 1e-9 * v0, "{v1} vs {v0}");
}

#[test]
fn taubin_pairs_that_grow_the_noise_are_refused_by_the_flag_to_blame() {
    let out = scratch("growth.stl");
    let o = out.to_str().unwrap();
    for (lambda, mu, iterations, flag) in [("1", "-1.05", "200", "--lambda"), ("0.3", "-5", "20", "--mu")] {
        let run = surface(&[
            "smooth",
            BUNNY,
            "-o",
            o,
            "--lambda",
            lambda,
            "--mu",
            mu,
            "--iterations",
            iterations,
        ]);
        assert_eq!(run.status.code(), Some(2), "{lambda} {mu}");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(stderr.starts_with(&format!("surface: {flag}: ")), "{stderr}");
        assert!(stderr.contains("highest frequency"), "{stderr}");
        assert_eq!(stderr.lines().count(), 1);
        assert!(!out.exists());
    }
}

#[test]
fn an_option_the_method_ignores_is_an_error_naming_the_method_that_uses_it() {
    let out = scratch("ignored.stl");
    let o = out.to_str().unwrap();
    let missing = scratch("no-such-input.stl");
    let missing = missing.to_str().unwrap();
    for (method, flag, value, expected) in [
        (
            "explicit",
            "--mu",
            "-0.6",
            "--mu: used by --method taubin only, not by --method explicit",
        ),
        (
            "implicit",
            "--mu",
            "-0.6",
            "--mu: used by --method taubin only, not by --method implicit",
        ),
        (
            "implicit",
            "--lambda",
            "0.5",
            "--lambda: used by --method taubin and --method explicit only, not by --method implicit",
        ),
        (
            "taubin",
            "--tau",
            "-1",
            "--tau: used by --method implicit only, not by --method taubin",
        ),
        (
            "explicit",
            "--tau",
            "2",
            "--tau: used by --method implicit only, not by --method explicit",
        ),
    ] {
        // Checked before any file is read: the same line for a missing input.
        for input in [BUNNY, missing] {
            let run = surface(&["smooth", input, "-o", o, "--method", method, flag, value]);
            assert_eq!(run.status.code(), Some(2), "{method} {flag}");
            let stderr = String::from_utf8_lossy(&run.stderr);
            assert_eq!(stderr.trim_end(), format!("surface: {expected}"));
            assert!(!out.exists());
        }
    }
    // The default method is taubin, and each method takes its own options.
    let run = surface(&["smooth", BUNNY, "-o", o, "--tau", "2"]);
    assert!(String::from_utf8_lossy(&run.stderr).contains("not by --method taubin"));
    for args in [
        &["--method", "taubin", "--lambda", "0.33", "--mu", "-0.34"][..],
        &["--method", "explicit", "--lambda", "0.25"][..],
        &["--method", "implicit", "--tau", "2"][..],
    ] {
        let mut all = vec!["smooth", BUNNY, "-o", o];
        all.extend_from_slice(args);
        let run = surface(&all);
        assert!(
            run.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        std::fs::remove_file(&out).unwrap();
    }
}

#[test]
fn to_standard_output_the_surface_is_alone_there_and_the_summary_goes_to_stderr() {
    let run = surface(&["smooth", BUNNY, "-o", "-", "--json"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    // A binary STL of the bunny's 3674 facets, and nothing else.
    assert_eq!(run.stdout.len(), 84 + 50 * 3674);
    let count = u32::from_le_bytes(run.stdout[80..84].try_into().unwrap());
    assert_eq!(count, 3674);
    let summary: Value = serde_json::from_slice(&run.stderr).unwrap();
    assert_eq!(summary["output"], "-");
    assert_eq!(summary["status"], "ok");
}

#[test]
fn a_run_that_blows_up_names_the_file_and_the_cause_and_writes_nothing() {
    // λ = ½ passes the rule at the top of the spectrum; the huge μ grows
    // the middle of it until a coordinate overflows.
    for mu in ["-1e30", "-3"] {
        let out = scratch(&format!("blown{mu}.stl"));
        let run = surface(&[
            "smooth",
            BUNNY,
            "-o",
            out.to_str().unwrap(),
            "--lambda",
            "0.5",
            "--mu",
            mu,
            "--iterations",
            "60",
        ]);
        assert_eq!(run.status.code(), Some(2));
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(
            err.starts_with(&format!(
                "surface: {BUNNY}: smoothing diverged: the surface grew "
            )),
            "{err}"
        );
        assert!(err.trim_end().ends_with("; nothing was written"), "{err}");
        assert!(!out.exists());
    }
}

#[cfg(unix)]
#[test]
fn a_long_run_interrupted_by_a_signal_writes_nothing() {
    let out = scratch("interrupted.stl");
    let mut child = Command::new(env!("CARGO_BIN_EXE_surface"))
        .args([
            "smooth",
            BUNNY,
            "-o",
            out.to_str().unwrap(),
            "--iterations",
            "100000000",
        ])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    assert!(!out.exists());
    let dir = out.parent().unwrap();
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(Result::ok)
        .filter(|e| e.file_name().to_string_lossy().contains("interrupted"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}
