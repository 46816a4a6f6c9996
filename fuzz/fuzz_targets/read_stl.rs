//! Fuzzes the STL reader with arbitrary bytes.
//!
//! Each input is read strictly and leniently. Every successful reading must
//! hold only finite coordinates, and its solids' facet ranges must tile the
//! facet list in order. Each reading is then welded exactly into a `Mesh`,
//! which must validate, and measured and sanitized (the sanitized mesh must
//! validate too). Finally the welded facets are written as ASCII and binary
//! STL, and the binary bytes must read back strictly with the same facets.
//!
//! Run from `fuzz/` (needs `cargo install cargo-fuzz` and a nightly toolchain):
//!
//! ```text
//! cargo +nightly fuzz run read_stl -- -max_total_time=600 -max_len=65536
//! ```
//!
//! Seed `fuzz/corpus/read_stl/` with small STL files first for a quicker start.

#![no_main]

use libfuzzer_sys::fuzz_target;
use surface_core::{
    Mesh, ReadOptions, SanitizeOptions, StlFile, StlFormat, WeldOptions, read_stl_bytes, sanitize,
    stl::write_stl_to,
};

fuzz_target!(|data: &[u8]| {
    for options in [ReadOptions::STRICT, ReadOptions::LENIENT] {
        if let Ok(stl) = read_stl_bytes(data, options) {
            check_reading(&stl);
            check_mesh(&stl);
        }
    }
});

/// The invariants of a successful reading.
fn check_reading(stl: &StlFile) {
    let mut next = 0;
    for (i, solid) in stl.solids.iter().enumerate() {
        assert_eq!(
            solid.facets.start, next,
            "solid {i} starts at {} instead of {next}",
            solid.facets.start
        );
        assert!(
            solid.facets.start <= solid.facets.end,
            "solid {i} has a reversed range {:?}",
            solid.facets
        );
        next = solid.facets.end;
    }
    assert_eq!(
        next,
        stl.facets.len(),
        "the solids cover 0..{next} but there are {} facets",
        stl.facets.len()
    );
    for (i, facet) in stl.facets.iter().enumerate() {
        assert!(
            facet.iter().all(|v| v.is_finite()),
            "facet {i} has a non-finite coordinate: {facet:?}"
        );
    }
}

/// Welding, measuring, sanitizing and writing back a successful reading.
fn check_mesh(stl: &StlFile) {
    let Ok(mesh) = Mesh::from_stl(stl, &WeldOptions::EXACT) else {
        return;
    };
    if let Err(e) = mesh.validate() {
        panic!("the welded mesh is invalid: {e}");
    }
    let pool = mesh.pool();
    assert_eq!(
        pool.facet_count(),
        stl.facets.len(),
        "welding changed the facet count"
    );

    std::hint::black_box(mesh.measures());
    let (clean, _report) = sanitize(&mesh, &SanitizeOptions::ALL).expect("the ALL preset is valid options");
    if let Err(e) = clean.validate() {
        panic!("the sanitized mesh is invalid: {e}");
    }

    // Every pool coordinate came from an f32, so both formats must accept it.
    let mut ascii = Vec::new();
    write_stl_to(&mut ascii, "f", pool.iter_facets(), StlFormat::Ascii).expect("writing ASCII STL failed");
    let mut binary = Vec::new();
    write_stl_to(&mut binary, "f", pool.iter_facets(), StlFormat::Binary).expect("writing binary STL failed");

    let back = match read_stl_bytes(&binary, ReadOptions::STRICT) {
        Ok(back) => back,
        Err(e) => panic!("the binary STL just written does not read back: {e}"),
    };
    assert_eq!(
        back.facets.len(),
        stl.facets.len(),
        "the binary round trip changed the facet count"
    );
    // f32 -> f64 -> f32 is exact, so the corners come back equal (-0.0 == 0.0).
    for (i, (read, written)) in back.facets.iter().zip(pool.iter_facets()).enumerate() {
        let written = written.vertices.map(|p| p.as_vec3());
        assert_eq!(*read, written, "facet {i} changed in the binary round trip");
    }
}
