//! `Surface::load` against the STL reader and the welder called directly:
//! the same format, solids, warnings and errors, every facet kept in file
//! order, and the corners as read. The corpus tests skip when the corpus is
//! absent unless `SURFACE_REQUIRE_CORPUS=1`.

use std::path::Path;

use surface::core::{Mesh, ReadOptions, Solid, StlFile, read_stl, read_stl_as};
use surface::prelude::*;
use surface_testkit::Corpus;

fn options(read: ReadOptions) -> LoadOptions {
    if read == ReadOptions::LENIENT {
        LoadOptions::LENIENT
    } else {
        LoadOptions::STRICT
    }
}

/// The corners of facet `f` of the surface.
fn corners(s: &Surface, f: usize) -> [DVec3; 3] {
    s.facets()[f].map(|v| s.positions()[v as usize])
}

/// Everything `loaded` says agrees with `stl`, read directly; the corners
/// agree in value (welding merges −0.0 with +0.0).
fn assert_agrees(loaded: &Loaded, stl: &StlFile, what: &str) {
    assert_eq!(loaded.format, stl.format, "{what}");
    assert_eq!(loaded.solids, stl.solids, "{what}");
    assert_eq!(loaded.warnings, stl.warnings, "{what}");
    assert_eq!(loaded.facets_read, stl.facets.len(), "{what}");
    let s = &loaded.surface;
    assert_eq!(s.facet_count(), stl.facets.len(), "{what}");
    assert_eq!(
        s.name(),
        stl.solids.first().map_or("", |solid| solid.name.as_str()),
        "{what}"
    );
    for (f, read) in stl.facets.iter().enumerate() {
        assert_eq!(corners(s, f), read.map(|c| c.as_dvec3()), "{what}: facet {f}");
    }
}

#[test]
fn every_corpus_file_loads_as_the_reader_reads_it_strictly_and_leniently() {
    let Some(corpus) = Corpus::open() else { return };
    let (mut read, mut refused) = (0, 0);
    for entry in &corpus.entries {
        let path = corpus.path(entry);
        for how in [ReadOptions::STRICT, ReadOptions::LENIENT] {
            let what = format!("{} ({how:?})", path.display());
            match (read_stl(&path, how), Surface::load(&path, &options(how))) {
                (Ok(stl), Ok(loaded)) => {
                    assert_agrees(&loaded, &stl, &what);
                    let welded = Mesh::from_stl(&stl, &WeldOptions::EXACT).unwrap();
                    assert_eq!(loaded.surface.mesh(), &welded, "{what}");
                    read += 1;
                }
                (Err(reference), Err(ours)) => {
                    assert!(matches!(ours, SurfaceError::Read(_)), "{what}: {ours:?}");
                    assert_eq!(ours.to_string(), reference.to_string(), "{what}");
                    refused += 1;
                }
                (reference, ours) => panic!("{what}: the reader gives {reference:?}, load {ours:?}"),
            }
        }
    }
    assert_eq!(read + refused, 2 * corpus.entries.len());
    assert!(
        refused > 0 && read > 2 * corpus.meshes().count(),
        "{read} read, {refused} refused"
    );
}

#[test]
fn a_lenient_load_of_a_malformed_file_reports_what_it_went_past() {
    let Some(corpus) = Corpus::open() else { return };
    let path = corpus.path(corpus.entry("derived-bin_count_too_large"));
    let strict = Surface::load(&path, &LoadOptions::STRICT).unwrap_err();
    assert_eq!(
        strict.to_string(),
        read_stl(&path, ReadOptions::STRICT).unwrap_err().to_string()
    );
    let loaded = Surface::load(&path, &LoadOptions::LENIENT).unwrap();
    let stl = read_stl(&path, ReadOptions::LENIENT).unwrap();
    assert_agrees(&loaded, &stl, "count too large");
    assert_eq!(loaded.format, StlFormat::Binary);
    assert_eq!(loaded.facets_read, 12);
    assert_eq!(
        loaded
            .warnings
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>(),
        ["the header declares 13 facets but 12 whole records are present; read 12"]
    );
    // A warning even of a strict load: the solid runs to the end of the file.
    let path = corpus.path(corpus.entry("derived-ascii_no_endsolid"));
    let loaded = Surface::load(&path, &LoadOptions::STRICT).unwrap();
    assert_agrees(
        &loaded,
        &read_stl(&path, ReadOptions::STRICT).unwrap(),
        "no endsolid",
    );
    assert_eq!(loaded.format, StlFormat::Ascii);
    assert_eq!(loaded.warnings.len(), 1);
}

#[test]
fn the_solids_of_multi_solid_files_are_named_and_tile_the_facets() {
    let Some(corpus) = Corpus::open() else { return };
    for (name, solids) in [
        ("gmio-solid_4meshs", &["mesh1", "mesh2", "mesh3", "mesh4"][..]),
        (
            "assimp-triangle_with_two_solids",
            &["testTriangle_1", "testTriangle_2"][..],
        ),
    ] {
        let path = corpus.path(corpus.entry(name));
        let loaded = Surface::load(&path, &LoadOptions::STRICT).unwrap();
        assert_agrees(&loaded, &read_stl(&path, ReadOptions::STRICT).unwrap(), name);
        let names: Vec<&str> = loaded.solids.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(names, solids, "{name}");
        assert_eq!(loaded.surface.name(), solids[0], "{name}");
        let mut next = 0;
        for Solid { facets, .. } in &loaded.solids {
            assert_eq!(facets.start, next, "{name}");
            next = facets.end;
        }
        assert_eq!(next, loaded.surface.facet_count(), "{name}");
    }
}

#[test]
fn a_format_asked_for_is_read_as_that_format() {
    let Some(corpus) = Corpus::open() else { return };
    // Binary, with a header that starts with `solid`.
    let path = corpus.path(corpus.entry("derived-bin_header_solid"));
    let detected = Surface::load(&path, &LoadOptions::STRICT).unwrap();
    assert_eq!(detected.format, StlFormat::Binary);
    let binary = Surface::load(&path, &LoadOptions::STRICT.with_format(StlFormat::Binary)).unwrap();
    assert_agrees(
        &binary,
        &read_stl_as(&path, StlFormat::Binary, ReadOptions::STRICT).unwrap(),
        "as binary",
    );
    let as_ascii = Surface::load(&path, &LoadOptions::STRICT.with_format(StlFormat::Ascii));
    let reference = read_stl_as(&path, StlFormat::Ascii, ReadOptions::STRICT);
    match (reference, as_ascii) {
        (Err(reference), Err(ours)) => assert_eq!(ours.to_string(), reference.to_string()),
        (Ok(stl), Ok(loaded)) => assert_agrees(&loaded, &stl, "as ASCII"),
        (reference, ours) => panic!("the reader gives {reference:?}, load {ours:?}"),
    }
    let shorthand = Surface::load_from_file_as(&path, StlFormat::Binary).unwrap();
    assert_eq!(shorthand.mesh(), binary.surface.mesh());
}

#[test]
fn an_unwelded_load_keeps_every_corner_bit_for_bit_where_welding_does_not() {
    let Some(corpus) = Corpus::open() else { return };
    // Its corners hold −0.0 and +0.0 at positions that welding merges.
    let path = corpus.path(corpus.entry("c3d-teapot"));
    let stl = read_stl(&path, ReadOptions::STRICT).unwrap();
    let unwelded = Surface::load(&path, &LoadOptions::STRICT.without_weld()).unwrap();
    assert_eq!(unwelded.surface.vertex_count(), 3 * stl.facets.len());
    let bits = |c: [DVec3; 3]| c.map(|v| v.to_array().map(f64::to_bits));
    let read_bits = |f: usize| bits(stl.facets[f].map(|c| c.as_dvec3()));
    for f in 0..stl.facets.len() {
        assert_eq!(
            unwelded.surface.facets()[f],
            [0, 1, 2].map(|k| (3 * f + k) as u32)
        );
        assert_eq!(bits(corners(&unwelded.surface, f)), read_bits(f), "facet {f}");
    }
    let welded = Surface::load(&path, &LoadOptions::STRICT).unwrap();
    assert_agrees(&welded, &stl, "welded");
    let changed = (0..stl.facets.len())
        .filter(|&f| bits(corners(&welded.surface, f)) != read_bits(f))
        .count();
    assert!(
        changed > 0,
        "welding kept every sign of zero: the unwelded load needs a new reason"
    );
}

#[test]
fn a_tolerance_weld_is_the_welder_s() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/bunny-noisy.stl");
    let stl = read_stl(&path, ReadOptions::STRICT).unwrap();
    let weld = WeldOptions::tolerance(1e-2);
    let loaded = Surface::load(&path, &LoadOptions::STRICT.with_weld(weld)).unwrap();
    let reference = Mesh::from_stl(&stl, &weld).unwrap();
    assert_eq!(loaded.surface.mesh(), &reference);
    assert!(
        loaded.surface.vertex_count()
            < Mesh::from_stl(&stl, &WeldOptions::EXACT)
                .unwrap()
                .positions()
                .len()
    );
    let shorthand = Surface::load_from_file_with(&path, ReadOptions::STRICT, &weld).unwrap();
    assert_eq!(shorthand.mesh(), &reference);
    let bad = Surface::load(
        &path,
        &LoadOptions::LENIENT.with_weld(WeldOptions::tolerance(-1.0)),
    );
    assert!(
        matches!(bad, Err(SurfaceError::Mesh(PoolError::BadTolerance(_)))),
        "{bad:?}"
    );
}

#[test]
fn the_fixture_loads_as_binary_without_warnings() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/bunny.stl");
    let loaded = Surface::load(&path, &LoadOptions::default()).unwrap();
    assert_agrees(&loaded, &read_stl(&path, ReadOptions::STRICT).unwrap(), "bunny");
    assert_eq!(loaded.format, StlFormat::Binary);
    assert_eq!(loaded.solids.len(), 1);
    assert!(loaded.warnings.is_empty());
    assert_eq!(
        Surface::load_from_file(&path).unwrap().mesh(),
        loaded.surface.mesh()
    );
}

#[test]
fn a_gzip_file_loads_as_the_plain_file_and_says_it_was_gzip() {
    use std::io::Write;
    let plain_path = surface_testkit::fixture("bunny.stl");
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    e.write_all(&std::fs::read(&plain_path).unwrap()).unwrap();
    let dir = std::env::temp_dir().join(format!("surface-load-gzip-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bunny.stl.gz");
    std::fs::write(&path, e.finish().unwrap()).unwrap();
    let plain = Surface::load(&plain_path, &LoadOptions::STRICT).unwrap();
    let packed = Surface::load(&path, &LoadOptions::STRICT).unwrap();
    assert_eq!(
        (plain.compression, packed.compression),
        (Compression::None, Compression::Gzip)
    );
    assert_eq!(packed.surface.positions(), plain.surface.positions());
    assert_eq!(packed.surface.facets(), plain.surface.facets());
    assert_eq!(
        (packed.format, packed.facets_read),
        (plain.format, plain.facets_read)
    );
    // The limit of the options reaches the reader: the decompressed bytes
    // are more than 1000.
    let err = Surface::load(&path, &LoadOptions::STRICT.with_max_bytes(1000)).unwrap_err();
    let SurfaceError::Read(read) = &err else {
        panic!("{err}")
    };
    assert!(
        matches!(
            read.kind(),
            surface::core::StlErrorKind::TooLong {
                limit: 1000,
                decompressed: true
            }
        ),
        "{err}"
    );
    assert!(err.to_string().starts_with(&path.display().to_string()), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
