//! `read_welded_binary` against reading first and welding the facets: the
//! same pool, bit for bit, wherever it takes the file, and `None` wherever
//! the reader has something to say (an error or a warning).

use surface_core::{ReadOptions, StlFormat, VertexPool, WeldOptions, read_stl, read_welded_binary};

use crate::catalog;

fn bits(p: &VertexPool) -> Vec<u64> {
    p.positions()
        .iter()
        .flat_map(|v| v.to_array())
        .map(f64::to_bits)
        .collect()
}

#[test]
fn the_in_place_weld_is_the_weld_of_the_read_facets() {
    let Some(entries) = catalog() else { return };
    let (mut welded, mut declined) = (0, 0);
    for (path, e) in &entries {
        let small = e["bytes"].as_u64().unwrap() < 2_000_000;
        let tolerances: &[WeldOptions] = if small {
            &[WeldOptions::EXACT, WeldOptions::tolerance(1e-6)]
        } else {
            &[WeldOptions::EXACT]
        };
        let read = read_stl(path, ReadOptions::STRICT);
        for weld in tolerances {
            assert!(read_welded_binary(path, Some(StlFormat::Ascii), weld).is_none());
            let in_place = read_welded_binary(path, None, weld);
            let as_binary = read_welded_binary(path, Some(StlFormat::Binary), weld);
            match in_place {
                Some(in_place) => {
                    let in_place = in_place.unwrap();
                    let stl = read
                        .as_ref()
                        .unwrap_or_else(|err| panic!("{path:?}: welded in place, but {err}"));
                    assert_eq!(stl.format, StlFormat::Binary, "{path:?}");
                    assert!(stl.warnings.is_empty(), "{path:?}: {:?}", stl.warnings);
                    let reference = VertexPool::weld_f32(&stl.facets, weld).unwrap();
                    assert_eq!(in_place.facets, stl.facets.len(), "{path:?}");
                    assert_eq!(in_place.name, stl.solids[0].name, "{path:?}");
                    assert_eq!(in_place.pool.facets(), reference.facets(), "{path:?}");
                    assert_eq!(bits(&in_place.pool), bits(&reference), "{path:?}");
                    let as_binary = as_binary.expect("taken as binary too").unwrap();
                    assert_eq!(as_binary.pool, in_place.pool, "{path:?}");
                    welded += 1;
                }
                None => {
                    assert!(as_binary.is_none(), "{path:?}");
                    // Declined: not an exact-length binary file, or one the
                    // reader reports on.
                    let bytes = std::fs::read(path).unwrap();
                    let exact_len = bytes.len() >= 84
                        && 84
                            + 50 * u64::from(u32::from_le_bytes([
                                bytes[80], bytes[81], bytes[82], bytes[83],
                            ]))
                            == bytes.len() as u64;
                    let clean = read.as_ref().is_ok_and(|s| s.warnings.is_empty());
                    assert!(
                        !(exact_len && clean),
                        "{path:?}: a clean binary file was declined"
                    );
                    declined += 1;
                }
            }
        }
    }
    assert!(
        welded > 100 && declined > 50,
        "welded {welded}, declined {declined}"
    );
}
