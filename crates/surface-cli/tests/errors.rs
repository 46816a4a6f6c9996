//! The errors the command reports say each thing once: the library's error
//! chains (as the facade returns them) repeat no link in another, and the one
//! line on stderr holds the operating system's reason exactly once, after
//! the file it is about.

use std::error::Error;
use std::fs;
use std::path::{Path, PathBuf};

use surface::SurfaceError;
use surface::core::{Facet, ReadOptions, StlFormat, read_stl, write_stl};
use surface::glam::DVec3;

mod common;
use common::{failure_line, surface};

/// A fresh, empty folder for one test.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("surface-cli-errors-{}-{test}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// The messages of `e` and its sources, after checking that none is empty
/// or holds a later one.
fn checked_links(e: &(dyn Error + 'static)) -> Vec<String> {
    let links: Vec<String> = std::iter::successors(Some(e), |&e| e.source())
        .map(ToString::to_string)
        .collect();
    for (i, outer) in links.iter().enumerate() {
        assert!(!outer.is_empty(), "an empty message in {links:?}");
        for inner in &links[i + 1..] {
            assert!(!outer.contains(inner.as_str()), "{outer:?} repeats {inner:?}");
        }
    }
    links
}

#[test]
fn facade_errors_of_real_failures_have_chains_without_repetition() {
    let dir = scratch("chains");
    let missing = dir.join("missing.stl");
    let truncated = dir.join("truncated.stl");
    let mut bytes = vec![0u8; 80];
    bytes.extend_from_slice(&3u32.to_le_bytes());
    bytes.resize(84 + 50 + 10, 0);
    fs::write(&truncated, bytes).unwrap();
    let bad_line = dir.join("bad-line.stl");
    fs::write(
        &bad_line,
        "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n",
    )
    .unwrap();
    let facet = Facet::new(DVec3::ZERO, DVec3::X, DVec3::Y);
    let unwritable = dir.join("no-such-folder/out.stl");
    let errors: Vec<(SurfaceError, usize)> = vec![
        (read_stl(&missing, ReadOptions::STRICT).unwrap_err().into(), 2),
        (read_stl(&dir, ReadOptions::STRICT).unwrap_err().into(), 2),
        (read_stl(&truncated, ReadOptions::STRICT).unwrap_err().into(), 1),
        (read_stl(&bad_line, ReadOptions::STRICT).unwrap_err().into(), 1),
        (
            write_stl(&unwritable, "x", [facet], StlFormat::Ascii)
                .unwrap_err()
                .into(),
            2,
        ),
    ];
    for (err, length) in &errors {
        let links = checked_links(err);
        assert_eq!(links.len(), *length, "{links:?}");
        assert!(links[0].starts_with(&dir.display().to_string()), "{links:?}");
    }
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_missing_file_gives_the_os_reason_once_after_the_file() {
    let dir = scratch("missing");
    let path = dir.join("no-such-file.stl");
    let os = fs::File::open(&path).unwrap_err().to_string();
    for command in ["info", "smooth", "convert", "curvature", "distance", "winding"] {
        let mut args = vec![command, path.to_str().unwrap()];
        match command {
            "smooth" | "convert" => args.extend(["-o", "out.stl"]),
            "curvature" => args.extend(["-o", "out.csv"]),
            "distance" | "winding" => args.extend(["--points", "/dev/null"]),
            _ => {}
        }
        let line = failure_line(&surface(&args));
        assert_eq!(line.matches(os.as_str()).count(), 1, "{command}: {line}");
        assert_eq!(
            line,
            format!("surface: {}: cannot read: {os}", path.display()),
            "{command}"
        );
    }
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_directory_as_input_names_it_and_the_os_reason_once() {
    let dir = scratch("directory");
    let os = fs::read(&dir).unwrap_err().to_string();
    let line = failure_line(&surface(&["info", dir.to_str().unwrap()]));
    assert_eq!(line, format!("surface: {}: cannot read: {os}", dir.display()));
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_write_into_a_missing_folder_names_the_destination_and_the_os_reason_once() {
    let dir = scratch("write");
    let out = dir.join("no-such-folder").join("out.stl");
    let os = fs::File::create(&out).unwrap_err().to_string();
    let bunny = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/bunny.stl");
    let line = failure_line(&surface(&[
        "convert",
        bunny.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]));
    assert_eq!(line, format!("surface: {}: cannot write: {os}", out.display()));
    assert_eq!(fs::read_dir(&dir).unwrap().count(), 0, "nothing left behind");
    fs::remove_dir_all(&dir).unwrap();
}
