//! Tests of the ASCII grammar and its number parsing.

use super::*;
use crate::stl::StlFile;

fn read_file(bytes: &[u8], options: ReadOptions) -> Result<StlFile, StlError> {
    read::<Vec<[Vec3; 3]>>(bytes, options).map(StlFile::from)
}

fn read_strict(text: &str) -> Result<StlFile, StlErrorKind> {
    read_file(text.as_bytes(), ReadOptions::STRICT).map_err(|e| match e.kind() {
        StlErrorKind::Syntax { line, message } => syntax(*line, message.clone()),
        StlErrorKind::NonFinite { facet, line } => StlErrorKind::NonFinite {
            facet: *facet,
            line: *line,
        },
        other => panic!("unexpected {other}"),
    })
}

const ONE: &str = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";

#[test]
fn reads_one_facet() {
    let f = read_strict(ONE).unwrap();
    assert_eq!(f.facets, vec![[Vec3::ZERO, Vec3::X, Vec3::Y]]);
    assert_eq!(f.solids[0].name, "t");
    assert!(f.warnings.is_empty());
}

#[test]
fn uppercase_tabs_crlf_and_exponents() {
    let t = "SOLID  my part \r\n\tFACET NORMAL 0 0 1\r\n\t\tOUTER LOOP\r\n\t\t\tVERTEX 0E0 0 0\r\n\t\t\tVERTEX 1.0e+00 0 0\r\n\t\t\tVERTEX 0 1E-0 0\r\n\t\tENDLOOP\r\n\tENDFACET\r\n\r\nEND SOLID\r\n";
    let f = read_strict(t).unwrap();
    assert_eq!(f.facets, vec![[Vec3::ZERO, Vec3::X, Vec3::Y]]);
    assert_eq!(f.solids[0].name, "my part");
}

#[test]
fn several_solids_keep_names_and_ranges() {
    let t = format!("{ONE}{}", ONE.replace(" t", " second"));
    let f = read_strict(&t).unwrap();
    assert_eq!(f.facets.len(), 2);
    assert_eq!(f.solids.len(), 2);
    assert_eq!(f.solids[1].name, "second");
    assert_eq!(f.solids[1].facets, 1..2);
}

#[test]
fn missing_endsolid_is_flagged() {
    let t = ONE.replace("endsolid t\n", "");
    let f = read_strict(&t).unwrap();
    assert_eq!(
        f.warnings,
        vec![ReadWarning::MissingEndsolid { solid: 0, line: 1 }]
    );
}

#[test]
fn errors_carry_the_line() {
    let t = ONE.replace("vertex 1 0 0", "vertex 1 0");
    match read_strict(&t) {
        Err(StlErrorKind::Syntax { line: 5, .. }) => {}
        other => panic!("{other:?}"),
    }
    let t = ONE.replace("vertex 1 0 0", "vertex 1 0 nan");
    match read_strict(&t) {
        Err(StlErrorKind::NonFinite {
            facet: 0,
            line: Some(5),
        }) => {}
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_non_finite_coordinate_is_reported_at_its_vertex_line() {
    // The second facet (index 1), its third vertex: line 13 of the file.
    let t = format!("{}{}", ONE.replace("endsolid t\n", ""), &ONE[8..]);
    let at = t.rfind("vertex 0 1 0").unwrap();
    let t = format!("{}vertex 0 -inf 0{}", &t[..at], &t[at + "vertex 0 1 0".len()..]);
    assert_eq!(t.lines().nth(12), Some("vertex 0 -inf 0"));
    match read_strict(&t) {
        Err(StlErrorKind::NonFinite {
            facet: 1,
            line: Some(13),
        }) => {}
        other => panic!("{other:?}"),
    }
    // Several bad vertices: the first one is named, on a one-line facet too.
    let t = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex NaN 0 0\nvertex 0 inf 0\nendloop\nendfacet\nendsolid t\n";
    assert!(matches!(
        read_strict(t),
        Err(StlErrorKind::NonFinite {
            facet: 0,
            line: Some(5)
        })
    ));
    let t = "solid t\nfacet normal 0 0 1 outer loop vertex 0 0 0 vertex nan 0 0 vertex 0 1 0 endloop endfacet\nendsolid t\n";
    assert!(matches!(
        read_strict(t),
        Err(StlErrorKind::NonFinite {
            facet: 0,
            line: Some(2)
        })
    ));
}

#[test]
fn plain_vertex_lines_are_read_and_others_left_to_the_grammar() {
    let line = |t: &'static str| Line {
        raw: t.as_bytes(),
        text: Some(t),
    };
    for (text, expected) in [
        ("      vertex 1 2 3", Some([1.0, 2.0, 3.0])),
        ("vertex\t-1.5e2 +0.25 .5\r", Some([-150.0, 0.25, 0.5])),
        ("vertex 1 2 3   ", Some([1.0, 2.0, 3.0])),
        ("vertex 1e40 2 3", Some([f32::INFINITY, 2.0, 3.0])),
        ("VERTEX 1 2 3", None),
        ("vertex 1 2", None),
        ("vertex 1 2 3 4", None),
        ("vertex 1 2 3 endloop", None),
        ("vertex nan 2 3", None),
        ("vertex 1 2 3x", None),
        ("vertex1 2 3", None),
        ("vertexes 1 2 3", None),
        ("vertex 1,2 3 4", None),
        ("endloop", None),
        ("", None),
    ] {
        assert_eq!(plain_vertex(&line(text)), expected, "{text:?}");
    }
}

#[test]
fn numbers_are_rounded_once_straight_to_f32() {
    // Just above the midpoint of 1 and the next f32: the nearest f32 is
    // the next one; via f64 the text lands on the midpoint itself, which
    // then rounds to even (1.0).
    let text = "1.00000005960464477539062500001";
    assert_eq!(text.parse::<f64>().unwrap() as f32, 1.0);
    assert_eq!(parse_number(text.as_bytes()), Some(f32::from_bits(0x3f80_0001)));
    // Shortest round-trip output gives every f32 back (a spread of bit patterns).
    let mut x = 0x9e37_79b9u32;
    for _ in 0..200_000 {
        x = x.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        let v = f32::from_bits(x);
        for s in [format!("{v:e}"), format!("{v}")] {
            let back = parse_number(s.as_bytes()).unwrap();
            assert!(
                back.to_bits() == v.to_bits() || (v.is_nan() && back.is_nan()),
                "{s}"
            );
        }
    }
}

#[test]
fn lenient_numbering_counts_skipped_facets_and_skipped_stays_skipped() {
    let broken = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
    let nan = "facet normal 0 0 1\nouter loop\nvertex 0 0 nan\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
    let f = read_file(format!("{broken}{nan}").as_bytes(), ReadOptions::LENIENT).unwrap();
    assert!(
        f.warnings.contains(&ReadWarning::NonFiniteFacet { facet: 1 }),
        "{:?}",
        f.warnings
    );
    // An error inside a facet skips the whole facet, even if a loop follows.
    let t = "solid t\nfacet normal 0 0 1\nendloop\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
    let f = read_file(t.as_bytes(), ReadOptions::LENIENT).unwrap();
    assert_eq!(f.facets.len(), 0);
    // A missing endfacet keeps the complete facet and reads the next one.
    let two = ONE.replace("endfacet\nendsolid t\n", "") + &ONE[8..];
    let f = read_file(two.as_bytes(), ReadOptions::LENIENT).unwrap();
    assert_eq!(f.facets.len(), 2, "{:?}", f.warnings);
}

#[test]
fn lenient_skips_the_broken_facet_only() {
    let broken = ONE.replace("vertex 1 0 0", "vertex 1 0 9,");
    let t = format!("{}{}", broken.replace("endsolid t\n", ""), &ONE[8..]);
    let f = read_file(t.as_bytes(), ReadOptions::LENIENT).unwrap();
    assert_eq!(f.facets.len(), 1);
    assert!(matches!(
        f.warnings[0],
        ReadWarning::SkippedFacet { line: Some(5), .. }
    ));
}
