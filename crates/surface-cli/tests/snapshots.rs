//! Snapshots of what the command prints, committed under `tests/snapshots/`:
//! `surface info --json` on the fixtures and on corpus meshes of every kind,
//! the help of the command and of each subcommand, and the stderr line and
//! exit status of `surface info` on every malformed corpus file.
//!
//! A snapshot that differs fails the test; outside CI insta also writes the
//! new output beside it as `.snap.new` for review (`cargo insta review`, or
//! rerun with `INSTA_UPDATE=always` to accept), and under CI (`CI` set) it
//! writes nothing. The corpus snapshots skip when the corpus is absent
//! unless `SURFACE_REQUIRE_CORPUS=1`.

use std::path::Path;

use serde_json::Value;

mod common;
use common::surface;

/// The stdout of a run that must succeed with nothing on stderr.
fn quiet_stdout(args: &[&str]) -> String {
    let out = surface(args);
    assert!(out.status.success(), "{args:?}: {out:?}");
    assert!(
        out.stderr.is_empty(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

/// `surface info FILE --json`, reprinted one field a line. The numbers keep
/// their digits: the command prints floats that round-trip and
/// `serde_json` (with `float_roundtrip`) reads them back exactly.
fn info_json(file: &Path) -> String {
    let stdout = quiet_stdout(&["info", file.to_str().unwrap(), "--json"]);
    let value: Value = serde_json::from_str(&stdout).expect("info --json prints JSON");
    let pretty = serde_json::to_string_pretty(&value).unwrap();
    let reread: Value = serde_json::from_str(&pretty).unwrap();
    assert_eq!(reread, value, "{}: reprinting changed a value", file.display());
    pretty
}

#[test]
fn info_json_of_the_fixtures() {
    for name in ["bunny", "bunny-noisy"] {
        let file = surface_testkit::fixture(&format!("{name}.stl"));
        insta::assert_snapshot!(format!("info-{name}"), info_json(&file));
    }
}

/// Small corpus meshes, one or more of each kind the reader and the
/// connectivity meet.
const MESHES: [&str; 14] = [
    "igl-2triangles",                       // binary, open, two facets
    "trimesh-joined_tetrahedra",            // non-manifold edges, a duplicate facet
    "npstl-triamid",                        // closed, not consistently oriented
    "npstl-Cube-ascii",                     // ASCII, a space before `solid`, CRLF
    "admesh-block",                         // ASCII, UPPERCASE keywords
    "trimesh-large_block",                  // large coordinates
    "igl-planexy",                          // open and planar: volume 0
    "trimesh-wallhole",                     // zero-area and duplicate facets, non-manifold
    "trimesh-soup",                         // 100 disconnected triangles
    "trimesh-two_objects_mixed_case_names", // ASCII, two solids
    "trimesh-multibody",                    // ASCII, two solids, one misoriented
    "gmio-solid_4meshs",                    // ASCII, four solids, non-manifold
    "npstl-Moon_Chinese",                   // a UTF-8 solid name
    "assimp-Spider_binary",                 // collapsed, zero-area and duplicate facets
];

#[test]
fn info_json_of_corpus_meshes() {
    let Some(corpus) = surface_testkit::Corpus::open() else {
        return;
    };
    for name in MESHES {
        let entry = corpus.entry(name);
        assert_ne!(entry["malformed"], true, "{name}");
        insta::assert_snapshot!(format!("info-{name}"), info_json(&corpus.path(entry)));
    }
}

/// The subcommands listed by `surface --help`, but `help`.
fn subcommands(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| *l != "Commands:")
        .skip(1)
        .take_while(|l| !l.is_empty())
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .map(str::to_owned)
        .collect()
}

#[test]
fn help_of_the_command_and_of_every_subcommand() {
    let top = quiet_stdout(&["--help"]);
    let commands = subcommands(&top);
    assert_eq!(
        commands,
        [
            "info",
            "distance",
            "winding",
            "smooth",
            "curvature",
            "convert",
            "remesh",
            "decimate"
        ]
    );
    insta::assert_snapshot!("help", top);
    for command in &commands {
        insta::assert_snapshot!(format!("help-{command}"), quiet_stdout(&[command, "--help"]));
    }
}

#[test]
fn info_on_every_malformed_corpus_file() {
    let Some(corpus) = surface_testkit::Corpus::open() else {
        return;
    };
    let mut files: Vec<_> = corpus.malformed().map(|e| corpus.path(e)).collect();
    files.sort();
    let dir = corpus.dir.display().to_string();
    let mut report = String::new();
    for file in &files {
        let out = surface(&["info", file.to_str().unwrap()]);
        let code = out.status.code().expect("exits");
        let stderr = String::from_utf8(out.stderr).expect("UTF-8");
        let name = file.file_name().unwrap().to_str().unwrap();
        assert!(code == 0 || stderr.lines().count() == 1, "{name}: {stderr}");
        report.push_str(&format!("{name}: exit {code}\n"));
        for line in stderr.lines() {
            report.push_str(&format!("    {}\n", line.replace(&dir, "[corpus]")));
        }
    }
    assert_eq!(files.len(), 60);
    insta::assert_snapshot!("info-malformed", report);
}
