//! Save and load again: ASCII and binary keep every `f32` coordinate bit for
//! bit and the solid name.

use surface_core::{Facet, ReadOptions, StlFormat, read_stl, write_stl};

use crate::{catalog, is_malformed};

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("surface-rt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn ascii_and_binary_round_trips_keep_every_bit() {
    let Some(entries) = catalog() else { return };
    let mut checked = 0;
    for (path, e) in entries.iter().filter(|(_, e)| !is_malformed(e)) {
        let bytes = e["bytes"].as_u64().unwrap();
        if bytes > 2_000_000 {
            continue;
        }
        let original = read_stl(path, ReadOptions::STRICT).unwrap();
        let facets: Vec<Facet> = original
            .facets
            .iter()
            .map(|t| Facet::new(t[0].as_dvec3(), t[1].as_dvec3(), t[2].as_dvec3()))
            .collect();
        for format in [StlFormat::Ascii, StlFormat::Binary] {
            let out = scratch(&format!("{}.{format}.stl", e["name"].as_str().unwrap()));
            write_stl(&out, "round trip", facets.iter().copied(), format).unwrap();
            let back = read_stl(&out, ReadOptions::STRICT).unwrap();
            assert_eq!(back.format, format);
            assert_eq!(back.solids[0].name, "round trip");
            let bits = |f: &[[glam::Vec3; 3]]| -> Vec<u32> {
                f.iter()
                    .flatten()
                    .flat_map(|v| v.to_array())
                    .map(f32::to_bits)
                    .collect()
            };
            assert_eq!(bits(&back.facets), bits(&original.facets), "{path:?} {format}");
            std::fs::remove_file(&out).unwrap();
        }
        checked += 1;
    }
    assert!(checked > 90, "{checked}");
}

#[test]
fn written_normals_come_from_the_geometry() {
    use glam::DVec3;
    let out = scratch("normals.stl");
    let f = Facet::new(DVec3::ZERO, DVec3::Y, DVec3::X);
    write_stl(&out, "n", [f], StlFormat::Binary).unwrap();
    let bytes = std::fs::read(&out).unwrap();
    let z = f32::from_le_bytes(bytes[92..96].try_into().unwrap());
    assert_eq!(z, -1.0);
    std::fs::remove_file(&out).unwrap();
}
