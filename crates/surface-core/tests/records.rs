//! `read_stl_records` and `write_stl_records`: what a file stores survives a
//! conversion. The references are the files' own bytes (corpus meshes, when
//! present, and synthetic files built here byte by byte) and normals
//! computed here from the corners.

use surface_core::stl::{read_stl_records_bytes, read_stl_records_bytes_as, write_stl_records_to};
use surface_core::{
    Normals, ReadOptions, ReadWarning, RecordsWriteOptions, StlFormat, StlRecords, read_stl_records,
};
use surface_testkit::Rng;

fn write(records: &StlRecords, options: RecordsWriteOptions) -> Vec<u8> {
    let mut out = Vec::new();
    write_stl_records_to(&mut out, records, &options).unwrap();
    out
}

/// Binary → ASCII → binary.
fn through_ascii(records: &StlRecords) -> (Vec<u8>, StlRecords) {
    let ascii = write(records, RecordsWriteOptions::ASCII);
    let back = read_stl_records_bytes(&ascii, ReadOptions::STRICT).unwrap();
    assert_eq!(back.format, StlFormat::Ascii);
    (write(&back, RecordsWriteOptions::BINARY), back)
}

/// The 48 bytes of normal and corners of each record of a binary file (its
/// attribute bytes left out).
fn geometry_bytes(binary: &[u8]) -> Vec<&[u8]> {
    binary[84..].chunks_exact(50).map(|r| &r[..48]).collect()
}

/// A binary file: an 80-byte header of arbitrary bytes, random normals
/// (NaN, infinities, subnormals and zeros among them), random attributes and
/// random finite corners, -0.0 included.
fn synthetic_binary(facets: usize, seed: u64) -> Vec<u8> {
    let mut rng = Rng::new(seed);
    let mut bits = move || (rng.next_u64() >> 32) as u32;
    let mut b: Vec<u8> = (0..80).map(|_| bits() as u8).collect();
    b[..5].copy_from_slice(b"solid");
    b[40] = 0;
    b.extend_from_slice(&(facets as u32).to_le_bytes());
    let specials = [
        f32::NAN,
        -f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        -0.0,
        1e-45,
        0.0,
    ];
    for i in 0..facets {
        for k in 0..3 {
            let n = if (i + k) % 5 == 0 {
                specials[(i / 5 + k) % specials.len()]
            } else {
                f32::from_bits(bits())
            };
            b.extend_from_slice(&n.to_le_bytes());
        }
        for k in 0..9 {
            let mut x = f32::from_bits(bits());
            if !x.is_finite() {
                x = -0.0;
            }
            if (i + k) % 7 == 0 {
                x = -0.0;
            }
            b.extend_from_slice(&x.to_le_bytes());
        }
        b.extend_from_slice(&(bits() as u16).to_le_bytes());
    }
    b
}

#[test]
fn a_synthetic_binary_file_is_rewritten_byte_for_byte() {
    let original = synthetic_binary(3000, 7);
    let records = read_stl_records_bytes(&original, ReadOptions::STRICT).unwrap();
    assert_eq!(records.format, StlFormat::Binary);
    assert_eq!(records.records.len(), 3000);
    assert!(records.records.iter().any(|r| r.attribute != 0));
    assert!(records.records.iter().any(|r| r.normal[0].is_nan()));
    assert!(write(&records, RecordsWriteOptions::BINARY) == original);
}

#[test]
fn binary_through_ascii_keeps_normals_and_corners_and_loses_the_attributes() {
    let mut original = synthetic_binary(3000, 11);
    // A text, a NUL, then bytes that ASCII cannot carry.
    original[..40].copy_from_slice(b"solid exported by a CAD tool, release 9 ");
    let records = read_stl_records_bytes(&original, ReadOptions::STRICT).unwrap();
    let (binary, ascii) = through_ascii(&records);
    // What ASCII cannot carry: the attribute bytes and the header past its text.
    assert!(ascii.records.iter().all(|r| r.attribute == 0));
    assert_eq!(ascii.header, None);
    let name = "solid exported by a CAD tool, release 9";
    assert_eq!(ascii.solids[0].name, name);
    assert_eq!(&binary[..name.len()], name.as_bytes());
    assert!(binary[name.len()..80].iter().all(|&b| b == 0));
    assert!(original[41..80].iter().any(|&b| b != 0));
    assert!(binary[84..].chunks_exact(50).all(|r| r[48..] == [0, 0]));
    // Normals and corners bit for bit, but a NaN's sign and payload.
    let (before, after) = (geometry_bytes(&original), geometry_bytes(&binary));
    assert_eq!(before.len(), after.len());
    for (f, (a, b)) in before.iter().zip(&after).enumerate() {
        for k in 0..12 {
            let x = f32::from_le_bytes(a[4 * k..4 * k + 4].try_into().unwrap());
            let y = f32::from_le_bytes(b[4 * k..4 * k + 4].try_into().unwrap());
            let same = x.to_bits() == y.to_bits() || (k < 3 && x.is_nan() && y.is_nan());
            assert!(same, "facet {f}, float {k}: {x:e} became {y:e}");
        }
    }
}

#[test]
fn corpus_binary_files_are_rewritten_byte_for_byte_and_survive_ascii() {
    let Some(corpus) = surface_testkit::Corpus::open() else {
        return;
    };
    let mut checked = (0, 0);
    for entry in corpus.meshes() {
        let path = corpus.path(entry);
        let original = std::fs::read(&path).unwrap();
        let records = read_stl_records(&path, ReadOptions::STRICT).unwrap();
        let name = entry["name"].as_str().unwrap();
        match records.format {
            StlFormat::Binary => {
                assert!(
                    write(&records, RecordsWriteOptions::BINARY) == original,
                    "{name}: the binary copy differs"
                );
                let (binary, _) = through_ascii(&records);
                assert!(
                    geometry_bytes(&binary) == geometry_bytes(&original),
                    "{name}: normals or corners changed through ASCII"
                );
                checked.0 += 1;
            }
            StlFormat::Ascii => {
                // ASCII → binary → ASCII → binary: the second binary is the first.
                let binary = write(&records, RecordsWriteOptions::BINARY);
                let again = read_stl_records_bytes(&binary, ReadOptions::STRICT).unwrap();
                let (twice, ascii) = through_ascii(&again);
                assert!(binary == twice, "{name}: the binary copies differ");
                let names = |r: &StlRecords| r.solids.iter().map(|s| s.name.clone()).collect::<Vec<_>>();
                // ASCII → ASCII keeps the solids.
                let direct =
                    read_stl_records_bytes(&write(&records, RecordsWriteOptions::ASCII), ReadOptions::STRICT)
                        .unwrap();
                assert_eq!(names(&direct), names(&records), "{name}");
                assert_eq!(direct.solids, records.solids, "{name}");
                assert!(
                    direct
                        .records
                        .iter()
                        .map(|r| r.to_bytes())
                        .eq(records.records.iter().map(|r| r.to_bytes())),
                    "{name}: ASCII records changed"
                );
                assert_eq!(ascii.records.len(), records.records.len());
                checked.1 += 1;
            }
        }
    }
    assert!(checked.0 > 20 && checked.1 > 5, "{checked:?}");
}

#[test]
fn several_ascii_solids_keep_their_names_and_facets() {
    let facet = |z: &str| {
        format!(
            "facet normal 0 0 {z}\nouter loop\nvertex 0 0 0\nvertex 1 0 {z}\nvertex 0 1 0\nendloop\nendfacet\n"
        )
    };
    let text = format!(
        "solid first part\n{}{}endsolid first part\nsolid\nendsolid\nsolid third\n{}endsolid third\n",
        facet("1"),
        facet("-0.0"),
        facet("2.5e-3")
    );
    let records = read_stl_records_bytes(text.as_bytes(), ReadOptions::STRICT).unwrap();
    let again =
        read_stl_records_bytes(&write(&records, RecordsWriteOptions::ASCII), ReadOptions::STRICT).unwrap();
    let solids: Vec<_> = again
        .solids
        .iter()
        .map(|s| (s.name.as_str(), s.facets.clone()))
        .collect();
    assert_eq!(solids, [("first part", 0..2), ("", 2..2), ("third", 2..3)]);
    assert_eq!(again.records, records.records);
    assert_eq!(again.records[1].normal[2].to_bits(), (-0.0f32).to_bits());
    assert_eq!(again.records[2].normal, [0.0, 0.0, 2.5e-3]);
    // To binary: one solid, the header made of the names.
    let binary = write(&records, RecordsWriteOptions::BINARY);
    assert_eq!(&binary[..18], b"first part  third\0");
}

/// The unit normal of a facet computed here: (b − a) × (c − a) in f64 from
/// the f32 corners, times the reciprocal of its length, rounded to f32; zero
/// for a degenerate facet.
fn normal_of(corners: &[[f32; 3]; 3]) -> [f32; 3] {
    let [a, b, c] = corners.map(|p| p.map(f64::from));
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let n = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    let inv = 1.0 / (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if inv.is_finite() && inv > 0.0 {
        n.map(|x| (x * inv) as f32)
    } else {
        [0.0; 3]
    }
}

#[test]
fn recomputed_normals_are_those_of_the_corners() {
    let mut original = synthetic_binary(500, 3);
    // A degenerate facet: its normal is zero.
    original[84 + 12..84 + 48].copy_from_slice(&[0u8; 36]);
    let records = read_stl_records_bytes(&original, ReadOptions::STRICT).unwrap();
    for format in [StlFormat::Binary, StlFormat::Ascii] {
        let options = RecordsWriteOptions::new(format).with_normals(Normals::Recomputed);
        let written = read_stl_records_bytes(&write(&records, options), ReadOptions::STRICT).unwrap();
        for (f, (r, w)) in records.records.iter().zip(&written.records).enumerate() {
            let corners = r.corners.map(|c| c.to_array());
            let expected = normal_of(&corners);
            assert_eq!(
                w.normal.map(f32::to_bits),
                expected.map(f32::to_bits),
                "{format} facet {f}"
            );
            assert_eq!(
                w.corners.map(|c| c.to_array().map(f32::to_bits)),
                corners.map(|c| c.map(f32::to_bits))
            );
        }
        assert_eq!(written.records[0].normal, [0.0; 3]);
    }
}

#[test]
fn a_lenient_reading_of_a_truncated_file_writes_the_corrected_count() {
    let original = synthetic_binary(10, 5);
    // Cut in the middle of record 7: 7 whole records remain, 10 declared.
    let cut = &original[..84 + 50 * 7 + 23];
    assert!(read_stl_records_bytes(cut, ReadOptions::STRICT).is_err());
    let records = read_stl_records_bytes(cut, ReadOptions::LENIENT).unwrap();
    assert!(matches!(
        records.warnings[0],
        ReadWarning::FacetCountMismatch {
            declared: 10,
            present: 7,
            read: 7
        }
    ));
    let written = write(&records, RecordsWriteOptions::BINARY);
    assert_eq!(written.len(), 84 + 50 * 7);
    assert_eq!(u32::from_le_bytes(written[80..84].try_into().unwrap()), 7);
    assert_eq!(written[..80], original[..80]);
    assert_eq!(written[84..], original[84..84 + 50 * 7]);
    // The corpus's truncated file, the same way.
    let Some(corpus) = surface_testkit::Corpus::open() else {
        return;
    };
    let path = corpus.path(corpus.entry("derived-bin_truncated_mid_facet"));
    let bytes = std::fs::read(&path).unwrap();
    let records = read_stl_records(&path, ReadOptions::LENIENT).unwrap();
    let n = (bytes.len() - 84) / 50;
    assert!(u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize > n);
    let written = write(&records, RecordsWriteOptions::BINARY);
    assert_eq!(
        u32::from_le_bytes(written[80..84].try_into().unwrap()) as usize,
        n
    );
    assert_eq!(written[..80], bytes[..80]);
    assert_eq!(written[84..], bytes[84..84 + 50 * n]);
}

#[test]
fn non_finite_normals_are_written_as_text_the_readers_take_back() {
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&1u32.to_le_bytes());
    for x in [
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        0.0,
        0.0,
        0.0,
        1.0,
        0.0,
        0.0,
        0.0,
        1.0,
        0.0,
    ] {
        b.extend_from_slice(&x.to_le_bytes());
    }
    b.extend_from_slice(&[0, 0]);
    let records = read_stl_records_bytes(&b, ReadOptions::STRICT).unwrap();
    let ascii = write(&records, RecordsWriteOptions::ASCII);
    let text = String::from_utf8(ascii.clone()).unwrap();
    assert!(text.contains("facet normal NaN inf -inf"), "{text}");
    let back = read_stl_records_bytes_as(&ascii, StlFormat::Ascii, ReadOptions::STRICT).unwrap();
    let n = back.records[0].normal;
    assert!(n[0].is_nan() && n[1] == f32::INFINITY && n[2] == f32::NEG_INFINITY);
    // The reader of facets accepts it too, as does a lenient reading.
    assert_eq!(
        surface_core::read_stl_bytes(&ascii, ReadOptions::STRICT)
            .unwrap()
            .facets
            .len(),
        1
    );
    // A non-finite corner is still refused, naming the facet.
    let mut bad = b.clone();
    bad[84 + 12..84 + 16].copy_from_slice(&f32::NAN.to_le_bytes());
    let err = read_stl_records_bytes(&bad, ReadOptions::STRICT).unwrap_err();
    assert!(err.to_string().contains("facet 0"), "{err}");
    assert!(
        read_stl_records_bytes(&bad, ReadOptions::LENIENT)
            .unwrap()
            .records
            .is_empty()
    );
}

#[test]
fn an_unreadable_ascii_normal_is_zero_with_a_warning() {
    let text = "solid t\nfacet normal 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
    let records = read_stl_records_bytes(text.as_bytes(), ReadOptions::STRICT).unwrap();
    assert_eq!(records.records[0].normal, [0.0; 3]);
    assert_eq!(
        records.warnings,
        [ReadWarning::UnreadableNormal { facet: 0, line: 2 }]
    );
}

#[test]
fn a_failed_records_save_leaves_the_old_file_and_names_the_facet() {
    let dir = std::env::temp_dir().join(format!("surface-records-save-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("keep.stl");
    std::fs::write(&path, b"old contents").unwrap();
    let mut records = read_stl_records_bytes(&synthetic_binary(5, 9), ReadOptions::STRICT).unwrap();
    records.records[3].corners[1].y = f32::INFINITY;
    for options in [RecordsWriteOptions::BINARY, RecordsWriteOptions::ASCII] {
        let err = surface_core::write_stl_records(&path, &records, &options).unwrap_err();
        assert!(
            matches!(err, surface_core::WriteError::NotRepresentable { facet: 3 }),
            "{err}"
        );
        assert_eq!(std::fs::read(&path).unwrap(), b"old contents");
    }
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        1,
        "no temporary file left"
    );
    // Solids that do not tile the records are refused.
    records.records[3].corners[1].y = 0.0;
    records.solids[0].facets = 0..4;
    let err = surface_core::write_stl_records(&path, &records, &RecordsWriteOptions::ASCII).unwrap_err();
    assert!(
        matches!(err, surface_core::WriteError::SolidsDoNotTile { solid: 0 }),
        "{err}"
    );
    assert_eq!(std::fs::read(&path).unwrap(), b"old contents");
    std::fs::remove_dir_all(&dir).unwrap();
}
