//! Fuzzes the STL reader with arbitrary bytes.
//!
//! Each input is read strictly and leniently. Every successful reading must
//! hold only finite coordinates, and its solids' facet ranges must tile the
//! facet list in order. Each reading is then welded exactly into a `Mesh`,
//! which must validate, and measured and sanitized (the sanitized mesh must
//! validate too). Finally the welded facets are written as ASCII and binary
//! STL, and the binary bytes must read back strictly with the same facets.
//! The records reading (what `convert` keeps) must give the same corners and
//! solids as the facets reading, and its records must come back bit for bit
//! through binary and, normals and corners, through ASCII.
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
use surface_core::stl::{read_stl_records_bytes, write_stl_records_to, write_stl_to};
use surface_core::{
    Mesh, ReadOptions, ReadWarning, RecordsWriteOptions, SanitizeOptions, StlFile, StlFormat, StlRecords, WeldOptions,
    read_stl_bytes, sanitize,
};

fuzz_target!(|data: &[u8]| {
    for options in [ReadOptions::STRICT, ReadOptions::LENIENT] {
        let stl = read_stl_bytes(data, options);
        let records = read_stl_records_bytes(data, options);
        match (&stl, &records) {
            (Ok(stl), Ok(records)) => {
                check_reading(stl);
                check_records(stl, records);
                check_mesh(stl);
            }
            (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "the two readings fail differently"),
            _ => panic!(
                "one reading failed and the other did not: {:?} / {:?}",
                stl.as_ref().err(),
                records.as_ref().err()
            ),
        }
    }
});

/// The records reading agrees with the facets reading, and survives writing.
fn check_records(stl: &StlFile, records: &StlRecords) {
    assert_eq!(records.format, stl.format);
    assert_eq!(records.solids, stl.solids, "the two readings see other solids");
    // The records reading also warns of normals it could not read, which the
    // facets reading skips unread; every other warning is the same.
    let other: Vec<_> = records
        .warnings
        .iter()
        .filter(|w| !matches!(w, ReadWarning::UnreadableNormal { .. }))
        .cloned()
        .collect();
    assert_eq!(other, stl.warnings, "the two readings warn differently");
    let corners: Vec<_> = records.records.iter().map(|r| r.corners).collect();
    assert_eq!(corners, stl.facets, "the two readings see other corners");
    let bits = |r: &StlRecords| -> Vec<([u32; 3], [[u32; 3]; 3])> {
        r.records
            .iter()
            .map(|r| (r.normal.map(f32::to_bits), r.corners.map(|c| c.to_array().map(f32::to_bits))))
            .collect()
    };
    // Binary: every record bit for bit, attribute included.
    let mut binary = Vec::new();
    write_stl_records_to(&mut binary, records, &RecordsWriteOptions::BINARY).expect("records write as binary");
    let back = read_stl_records_bytes(&binary, ReadOptions::STRICT).expect("written records read back");
    assert_eq!(back.records.len(), records.records.len());
    let same_binary = back.records.iter().zip(&records.records).all(|(a, b)| {
        a.attribute == b.attribute
            && a.corners.map(|c| c.to_array().map(f32::to_bits)) == b.corners.map(|c| c.to_array().map(f32::to_bits))
            && a.normal.map(f32::to_bits) == b.normal.map(f32::to_bits)
    });
    assert!(same_binary, "a record changed through binary");
    // ASCII: corners bit for bit, finite normals bit for bit, NaN stays NaN.
    let mut ascii = Vec::new();
    write_stl_records_to(&mut ascii, records, &RecordsWriteOptions::ASCII).expect("records write as ASCII");
    let back = read_stl_records_bytes(&ascii, ReadOptions::STRICT).expect("written ASCII reads back");
    assert_eq!(back.records.len(), records.records.len());
    for ((a, b), i) in bits(&back).iter().zip(bits(records)).zip(0..) {
        assert_eq!(a.1, b.1, "record {i}: corners changed through ASCII");
        for k in 0..3 {
            let (x, y) = (f32::from_bits(a.0[k]), f32::from_bits(b.0[k]));
            assert!(
                a.0[k] == b.0[k] || (x.is_nan() && y.is_nan()),
                "record {i}: normal {x} came back as {y}"
            );
        }
    }
}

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
    let clean = sanitize(&mesh, &SanitizeOptions::ALL)
        .expect("the ALL preset is valid options")
        .mesh;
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
