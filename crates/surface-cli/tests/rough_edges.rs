//! Small cases a new user meets: an empty file, a points file with a
//! byte-order mark.

use std::path::PathBuf;

use serde_json::Value;

mod common;
use common::surface_fed;

/// A binary STL without facets: 80 header bytes and a count of 0.
fn empty_stl() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("surface-cli-rough-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("empty.stl");
    std::fs::write(&path, [0u8; 84]).unwrap();
    path
}

const BUNNY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny.stl");

#[test]
fn an_empty_file_is_not_closed_and_has_no_box() {
    let empty = empty_stl();
    let run = surface_fed(&["info", empty.to_str().unwrap(), "--json"], b"");
    assert!(run.status.success());
    let r: Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(
        (r["faces"].as_u64(), r["closed"].as_bool()),
        (Some(0), Some(false))
    );
    assert!(r["bbox_min"].is_null() && r["bbox_max"].is_null());
    let run = surface_fed(&["info", empty.to_str().unwrap()], b"");
    let text = String::from_utf8_lossy(&run.stdout);
    assert!(text.contains("closed      no"), "{text}");
    assert!(
        text.contains("bbox        none: the file holds no facets"),
        "{text}"
    );
}

#[test]
fn distance_and_winding_refuse_an_empty_surface_alike() {
    let empty = empty_stl();
    let e = empty.to_str().unwrap();
    let expected =
        format!("surface: {e}: the surface has no facets: there is nothing to measure the points against\n");
    for args in [
        vec!["distance", e, "--points", "-"],
        vec!["distance", e, "--points", "-", "--signed"],
        vec!["winding", e, "--points", "-"],
        vec!["winding", e, "--points", "-", "--exact"],
    ] {
        let run = surface_fed(&args, b"0 0 0\n");
        assert_eq!(run.status.code(), Some(2), "{args:?}");
        assert_eq!(String::from_utf8_lossy(&run.stderr), expected, "{args:?}");
        assert!(run.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn a_points_file_may_open_with_a_byte_order_mark() {
    let plain = surface_fed(&["winding", BUNNY, "--points", "-"], b"0 0 0\n1 2 3\n");
    let marked = surface_fed(
        &["winding", BUNNY, "--points", "-"],
        b"\xEF\xBB\xBF0 0 0\n1 2 3\n",
    );
    assert!(plain.status.success() && marked.status.success());
    assert_eq!(plain.stdout, marked.stdout);
    assert_eq!(String::from_utf8_lossy(&marked.stdout).lines().count(), 2);
}
