//! The errors of reading and writing, walked through `Error::source()`: no
//! link repeats a later link in its own message (so a chain printed as
//! `outer: inner: …` says everything once), the I/O error behind a failure is
//! a link of its own, and the top of the chain names the file.

use std::error::Error;
use std::fs;
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};

use surface_core::glam::DVec3;
use surface_core::stl::write_stl_to;
use surface_core::{
    Facet, ReadOptions, StlErrorKind, StlFormat, read_stl, read_stl_as, read_stl_from, write_stl,
};

/// The messages of `e` and of each of its sources, outermost first.
fn links(e: &(dyn Error + 'static)) -> Vec<String> {
    std::iter::successors(Some(e), |&e| e.source())
        .map(ToString::to_string)
        .collect()
}

/// [`links`], after checking that no message is empty or holds a later one.
fn checked_links(what: &str, e: &(dyn Error + 'static)) -> Vec<String> {
    let links = links(e);
    for (i, outer) in links.iter().enumerate() {
        assert!(!outer.is_empty(), "{what}: an empty message in {links:?}");
        for inner in &links[i + 1..] {
            assert!(
                !outer.contains(inner.as_str()),
                "{what}: {outer:?} repeats its source {inner:?}; chain {links:?}"
            );
        }
    }
    links
}

/// A fresh, empty folder for one test.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("surface-chains-{}-{test}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// What the operating system says when `path` is opened and read.
fn os_read_error(path: &Path) -> String {
    let mut bytes = Vec::new();
    fs::File::open(path)
        .and_then(|mut f| f.read_to_end(&mut bytes))
        .unwrap_err()
        .to_string()
}

fn triangle() -> Facet {
    Facet::new(DVec3::ZERO, DVec3::X, DVec3::Y)
}

#[test]
fn a_missing_file_is_named_once_and_the_os_reason_is_the_source() {
    let dir = scratch("missing");
    let path = dir.join("no-such.stl");
    let os = os_read_error(&path);
    for (what, err) in [
        ("read_stl", read_stl(&path, ReadOptions::STRICT).unwrap_err()),
        (
            "read_stl_as",
            read_stl_as(&path, StlFormat::Binary, ReadOptions::STRICT).unwrap_err(),
        ),
    ] {
        assert!(matches!(err.kind(), StlErrorKind::Io(_)), "{what}: {err:?}");
        let links = checked_links(what, &err);
        assert_eq!(
            links,
            [format!("{}: cannot read", path.display()), os.clone()],
            "{what}"
        );
    }
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_directory_as_input_is_an_io_error_with_its_source() {
    let dir = scratch("directory");
    let err = read_stl(&dir, ReadOptions::STRICT).unwrap_err();
    let links = checked_links("directory", &err);
    assert_eq!(
        links,
        [format!("{}: cannot read", dir.display()), os_read_error(&dir)]
    );
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn errors_without_a_cause_name_the_file_and_where() {
    let dir = scratch("format");
    let truncated = dir.join("truncated.stl");
    let mut bytes = vec![0u8; 80];
    bytes.extend_from_slice(&12u32.to_le_bytes());
    bytes.resize(84 + 50 * 5 + 23, 0);
    fs::write(&truncated, &bytes).unwrap();
    let bad_line = dir.join("bad-line.stl");
    fs::write(
        &bad_line,
        "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0\n",
    )
    .unwrap();
    let nan = dir.join("nan.stl");
    fs::write(
        &nan,
        "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n",
    )
    .unwrap();
    let empty = dir.join("empty.stl");
    fs::write(&empty, "").unwrap();
    for (path, says) in [
        (&truncated, "declares 12 facets but 5 whole 50-byte records"),
        (&bad_line, "line 4: "),
        (&nan, "facet 0 (line 5): a coordinate is not finite"),
        (&empty, "the file is empty"),
    ] {
        let err = read_stl(path, ReadOptions::STRICT).unwrap_err();
        let links = checked_links(says, &err);
        assert_eq!(links.len(), 1, "{links:?}");
        let top = &links[0];
        assert!(top.starts_with(&format!("{}: ", path.display())), "{top}");
        assert!(top.contains(says), "{top}");
    }
    fs::remove_dir_all(&dir).unwrap();
}

/// A reader or writer that fails with a message of its own.
struct Failing;

impl Read for Failing {
    fn read(&mut self, _: &mut [u8]) -> io::Result<usize> {
        Err(io::Error::other("the device went away"))
    }
}

impl Write for Failing {
    fn write(&mut self, _: &[u8]) -> io::Result<usize> {
        Err(io::Error::other("the device went away"))
    }

    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

#[test]
fn a_failing_reader_or_writer_without_a_path_is_what_then_why() {
    let err = read_stl_from(Failing, ReadOptions::STRICT).unwrap_err();
    assert_eq!(
        checked_links("reader", &err),
        ["cannot read", "the device went away"]
    );
    let err = write_stl_to(&mut Failing, "x", [triangle()], StlFormat::Ascii).unwrap_err();
    assert_eq!(
        checked_links("writer", &err),
        ["cannot write", "the device went away"]
    );
}

#[test]
fn a_write_into_a_missing_folder_names_the_destination_and_has_the_os_reason() {
    let dir = scratch("write");
    let path = dir.join("no-such-folder").join("out.stl");
    let os = fs::File::create(&path).unwrap_err().to_string();
    for format in [StlFormat::Binary, StlFormat::Ascii] {
        let err = write_stl(&path, "x", [triangle()], format).unwrap_err();
        assert_eq!(
            checked_links("write", &err),
            [format!("{}: cannot write", path.display()), os.clone()]
        );
    }
    let huge = Facet::new(DVec3::ZERO, DVec3::X * 1e300, DVec3::Y);
    let err = write_stl(dir.join("out.stl"), "x", [triangle(), huge], StlFormat::Binary).unwrap_err();
    assert_eq!(
        checked_links("not representable", &err),
        ["facet 1: a coordinate is not finite or exceeds the f32 range of STL"]
    );
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn every_malformed_corpus_file_that_fails_has_a_chain_without_repetition() {
    let Some(corpus) = surface_testkit::Corpus::open() else {
        return;
    };
    let mut failures = [0; 2];
    for entry in corpus.malformed() {
        let path = corpus.path(entry);
        for (n, options) in [ReadOptions::STRICT, ReadOptions::LENIENT]
            .into_iter()
            .enumerate()
        {
            if let Err(err) = read_stl(&path, options) {
                let links = checked_links(entry["name"].as_str().unwrap(), &err);
                assert!(
                    links[0].starts_with(&format!("{}: ", path.display())),
                    "{links:?}"
                );
                failures[n] += 1;
            }
        }
    }
    // The strict failures documented in `corpus/malformed.rs`; leniency
    // still fails on the empty file and the one too short for a header.
    assert_eq!(failures, [24, 2]);
}
