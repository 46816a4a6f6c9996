//! Every valid corpus mesh against its catalog figures.

use surface_core::{Mesh, ReadOptions, StlFormat, WeldOptions, read_stl};

use crate::{catalog, close, is_malformed};

#[test]
fn every_corpus_mesh_matches_its_catalog_figures() {
    let Some(entries) = catalog() else { return };
    let mut checked = 0;
    let mut failures = Vec::new();
    for (path, e) in entries.iter().filter(|(_, e)| !is_malformed(e)) {
        let name = e["name"].as_str().unwrap();
        let s = &e["stats"];
        let stl = read_stl(path, ReadOptions::STRICT).unwrap_or_else(|err| panic!("{name}: {err}"));
        assert!(stl.warnings.is_empty(), "{name}: {:?}", stl.warnings);
        let mesh = Mesh::from_stl(&stl, &WeldOptions::EXACT).unwrap();
        mesh.validate().unwrap();
        let c = mesh.connectivity();
        let m = mesh.measures();
        assert_eq!(
            m,
            surface_core::Measures::of(mesh.pool()),
            "{name}: fast measures vs the reference"
        );
        let format = match stl.format {
            StlFormat::Ascii => "ascii",
            StlFormat::Binary => "binary",
        };
        let ints = [
            ("faces", mesh.facets().len() as i64),
            ("vertices_welded", mesh.positions().len() as i64),
            ("edges", c.edge_count() as i64),
            ("boundary_edges", c.boundary_edge_count() as i64),
            ("nonmanifold_edges", c.nonmanifold_edge_count() as i64),
            ("misoriented_edges", c.misoriented_edge_count() as i64),
            ("collapsed_faces", m.collapsed_facets as i64),
            ("zero_area_faces", m.zero_area_facets as i64),
            ("duplicate_faces", m.duplicate_facets as i64),
            ("components", c.component_count() as i64),
            ("euler", c.euler_characteristic()),
        ];
        for (key, ours) in ints {
            if s[key].as_i64() != Some(ours) {
                failures.push(format!("{name}: {key} {ours} vs catalog {}", s[key]));
            }
        }
        for (key, ours) in [("closed", c.is_closed()), ("oriented", c.is_oriented())] {
            if s[key].as_bool() != Some(ours) {
                failures.push(format!("{name}: {key} {ours} vs catalog {}", s[key]));
            }
        }
        if e["read"]["format"].as_str() != Some(format) {
            failures.push(format!("{name}: format {format} vs {}", e["read"]["format"]));
        }
        let area = s["area"].as_f64().unwrap();
        if !close(m.area, area, 1e-9, 0.0) {
            failures.push(format!("{name}: area {} vs {area}", m.area));
        }
        if c.is_closed() && c.is_oriented() {
            let volume = s["volume"].as_f64().unwrap();
            if !close(m.volume, volume, 1e-9, 0.0) {
                failures.push(format!("{name}: volume {} vs {volume}", m.volume));
            }
        }
        let b = m.bounding_box.expect("non-empty");
        let json = |v: &serde_json::Value| -> Vec<f64> {
            v.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        };
        if b.min.to_array().to_vec() != json(&s["bbox_min"])
            || b.max.to_array().to_vec() != json(&s["bbox_max"])
        {
            failures.push(format!(
                "{name}: bbox {b:?} vs {} {}",
                s["bbox_min"], s["bbox_max"]
            ));
        }
        if format == "ascii" {
            // The catalog decodes names as Latin-1; undo that to compare UTF-8.
            let expected: Vec<String> = e["read"]["solid_names"]
                .as_array()
                .unwrap()
                .iter()
                .map(|n| {
                    let bytes: Vec<u8> = n.as_str().unwrap().chars().map(|c| c as u32 as u8).collect();
                    String::from_utf8_lossy(&bytes).into_owned()
                })
                .collect();
            let ours: Vec<String> = stl.solids.iter().map(|s| s.name.clone()).collect();
            if ours != expected {
                failures.push(format!("{name}: solids {ours:?} vs {expected:?}"));
            }
        }
        checked += 1;
    }
    assert!(
        failures.is_empty(),
        "{} mismatches:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert_eq!(checked, 110, "the corpus has 110 meshes");
}

#[test]
fn tolerance_welding_closes_the_files_that_need_it() {
    let Some(entries) = catalog() else { return };
    // The catalog notes that these close only when nearby vertices merge.
    // admesh's test moves one corner by 0.1 per axis on a block of diagonal 6.8;
    // the sphere's shared corners differ in the sixth digit.
    for (name, tolerance) in [
        ("admesh-block-nearby-bad", 0.03),
        ("gmio-solid_jburkardt_sphere", 1e-5),
    ] {
        let (path, _) = entries.iter().find(|(_, e)| e["name"] == name).unwrap();
        let stl = read_stl(path, ReadOptions::STRICT).unwrap();
        let exact = Mesh::from_stl(&stl, &WeldOptions::EXACT).unwrap();
        assert!(!exact.connectivity().is_closed(), "{name}");
        let welded = Mesh::from_stl(&stl, &WeldOptions::tolerance(tolerance)).unwrap();
        let c = welded.connectivity();
        assert_eq!(c.boundary_edge_count(), 0, "{name}");
        assert!(welded.positions().len() < exact.positions().len(), "{name}");
    }
}

#[test]
fn sanitize_repairs_what_the_catalog_says_is_wrong() {
    use surface_core::{SanitizeOptions, sanitize};
    let Some(entries) = catalog() else { return };
    for (path, e) in entries.iter().filter(|(_, e)| !is_malformed(e)) {
        let name = e["name"].as_str().unwrap();
        let s = &e["stats"];
        let stl = read_stl(path, ReadOptions::STRICT).unwrap();
        let mesh = Mesh::from_stl(&stl, &WeldOptions::EXACT).unwrap();
        let surface_core::Sanitized {
            mesh: clean,
            report,
            vertex_map,
        } = sanitize(&mesh, &SanitizeOptions::ALL).unwrap();
        clean.validate().unwrap();
        // The vertex map carries every kept vertex to its own position.
        vertex_map.validate().unwrap();
        assert_eq!(vertex_map.new_count(), clean.positions().len(), "{name}");
        let removed = vertex_map.iter().filter(Option::is_none).count();
        assert_eq!(removed, report.removed_vertices, "{name}");
        for (old, new) in vertex_map.iter().enumerate() {
            if let Some(new) = new {
                assert_eq!(
                    clean.positions()[new],
                    mesh.positions()[old],
                    "{name}: vertex {old}"
                );
            }
        }
        let m = clean.measures();
        let c = clean.connectivity();
        // Nothing degenerate or repeated is left, and the removals add up.
        assert_eq!(
            (m.collapsed_facets, m.zero_area_facets, m.duplicate_facets),
            (0, 0, 0),
            "{name}"
        );
        assert_eq!(
            report.removed_collapsed,
            s["collapsed_faces"].as_u64().unwrap() as usize,
            "{name}"
        );
        assert_eq!(
            report.removed_collapsed + report.removed_degenerate,
            s["zero_area_faces"].as_u64().unwrap() as usize,
            "{name}"
        );
        assert!(
            report.removed_duplicates <= s["duplicate_faces"].as_u64().unwrap() as usize,
            "{name}"
        );
        // Meshes that were closed but misoriented (or inward) come out
        // oriented, outward, with the volume's magnitude preserved for those
        // only inverted as a whole.
        if s["closed"] == true && report.non_orientable_pieces == 0 {
            assert!(c.is_oriented(), "{name}");
            assert!(m.volume > 0.0, "{name}: {}", m.volume);
            if s["oriented"] == true {
                let v = s["volume"].as_f64().unwrap().abs();
                assert!(
                    crate::close(m.volume, v, 1e-9, 0.0),
                    "{name}: {} vs {v}",
                    m.volume
                );
            }
        }
        if report.is_unchanged() {
            assert_eq!(clean.facets(), mesh.facets(), "{name}");
        }
    }
}
