//! Every malformed corpus file has a documented outcome: a strict reading that
//! succeeds with the reference reader's facet count, or a typed error; and a
//! lenient reading that keeps what the reference reader keeps (less facets with
//! non-finite coordinates, which are dropped rather than read).

use surface_core::{ReadOptions, ReadWarning, StlErrorKind, read_stl};

use crate::{catalog, is_malformed};

/// What a strict reading of a malformed file gives.
#[derive(Debug)]
enum Strict {
    /// Reads, with this many facets.
    Facets(usize),
    /// Reads, with warnings (missing `endsolid`, stray trailing bytes).
    FacetsWithWarning(usize),
    /// Fails with an error of this kind.
    Error(fn(&StlErrorKind) -> bool),
}

fn documented(name: &str) -> Strict {
    use Strict::{Error, Facets, FacetsWithWarning};
    let mismatch = |k: &StlErrorKind| matches!(k, StlErrorKind::FacetCountMismatch { .. });
    let syntax = |k: &StlErrorKind| matches!(k, StlErrorKind::Syntax { .. });
    let non_finite = |k: &StlErrorKind| matches!(k, StlErrorKind::NonFinite { .. });
    match name {
        "gmio-file_empty" => Error(|k| matches!(k, StlErrorKind::Empty)),
        "derived-bin_truncated_header" => Error(|k| matches!(k, StlErrorKind::UnknownFormat { .. })),
        "derived-bin_count_too_large"
        | "derived-bin_count_too_small"
        | "derived-bin_count_zero_with_data"
        | "derived-bin_truncated_mid_facet"
        | "gmio-solid_4meshs-le.le_stlb"
        | "gmio-solid_header_no_facets.le_stlb"
        | "npstl-inline-binary_84_count35.stl"
        | "npstl-inline-binary_84_solid_header.stl"
        | "npstl-inline-binary_90.stl"
        | "npstl-inline-corrupt_ascii_count10.stl"
        | "stlio-inline-non_solid.stl" => Error(mismatch),
        "gmio-solid_one_facet-be.be_stlb" => Error(|k| {
            matches!(
                k,
                StlErrorKind::FacetCountMismatch {
                    byte_swapped_fits: true,
                    ..
                }
            )
        }),
        "gmio-solid_lack_z.stla"
        | "gmio-solid_4vertex.stla"
        | "npstl-inline-cut_82.stl"
        | "npstl-inline-cut_100.stl"
        | "npstl-inline-corrupt_ascii_hashes.stl"
        | "stlio-inline-trailing_comma.stl"
        | "stlio-inline-missing_vertex.stl" => Error(syntax),
        "derived-bin_nan_coordinate" | "derived-bin_inf_coordinate" | "derived-ascii_nan" => {
            Error(non_finite)
        }
        "npstl-HalfDonut-binary.stl" => FacetsWithWarning(288),
        "derived-ascii_truncated" => FacetsWithWarning(6),
        "derived-ascii_no_endsolid" => FacetsWithWarning(12),
        "npstl-inline-incomplete.stl" => FacetsWithWarning(0),
        _ => Facets(usize::MAX),
    }
}

#[test]
fn every_malformed_file_has_its_documented_outcome() {
    let Some(entries) = catalog() else { return };
    let mut checked = 0;
    for (path, e) in entries.iter().filter(|(_, e)| is_malformed(e)) {
        let name = e["name"].as_str().unwrap();
        let file = path.file_name().unwrap().to_string_lossy().into_owned();
        let expect = documented(&file).or_name(documented(name));
        // Files the reference reader reads without stats hold no facets.
        let reference =
            (e["read"]["format"] != "unreadable").then(|| e["stats"]["faces"].as_u64().unwrap_or(0) as usize);
        let non_finite = e["stats"]["nonfinite_faces"].as_u64().unwrap_or(0) as usize;
        let strict = read_stl(path, ReadOptions::STRICT);
        match (&expect, &strict) {
            (Strict::Facets(_), Ok(f)) => {
                assert_eq!(Some(f.facets.len()), reference, "{name}");
                assert!(f.warnings.is_empty(), "{name}: {:?}", f.warnings);
            }
            (Strict::FacetsWithWarning(n), Ok(f)) => {
                assert_eq!(f.facets.len(), *n, "{name}");
                assert_eq!(Some(*n), reference, "{name}");
                assert!(!f.warnings.is_empty(), "{name}");
            }
            (Strict::Error(is), Err(err)) => {
                assert!(is(err.kind()), "{name}: {err}");
                assert!(
                    err.to_string().contains(&file),
                    "the message names the file: {err}"
                );
            }
            _ => panic!("{name}: expected {expect:?}, got {strict:?}"),
        }
        let lenient = read_stl(path, ReadOptions::LENIENT);
        match (reference, lenient) {
            (Some(n), Ok(f)) => {
                assert_eq!(
                    f.facets.len(),
                    n - non_finite,
                    "{name}: lenient keeps the reference's facets"
                );
                let dropped = f
                    .warnings
                    .iter()
                    .filter(|w| matches!(w, ReadWarning::NonFiniteFacet { .. }))
                    .count();
                assert_eq!(dropped, non_finite, "{name}");
                if strict.is_err() {
                    assert!(!f.warnings.is_empty(), "{name}: lenient says what it skipped");
                }
            }
            (None, Err(_)) => {}
            (r, l) => panic!("{name}: reference {r:?}, lenient {l:?}"),
        }
        checked += 1;
    }
    assert_eq!(checked, 60, "the corpus has 60 malformed files");
}

trait OrName {
    fn or_name(self, other: Strict) -> Strict;
}

impl OrName for Strict {
    fn or_name(self, other: Strict) -> Strict {
        match self {
            Strict::Facets(usize::MAX) => other,
            s => s,
        }
    }
}
