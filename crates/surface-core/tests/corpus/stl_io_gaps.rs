//! Why our own reader and writer exist: each test pins a gap in stl_io 0.11 on
//! a real corpus file, and checks that on well-formed binary files the two
//! readers agree (stl_io is the independent reference there).

use std::fs::File;

use surface_core::{Mesh, ReadOptions, WeldOptions, read_stl};

use crate::{catalog, is_malformed};

fn corpus_file(name: &str) -> Option<std::path::PathBuf> {
    let entries = catalog()?;
    Some(entries.into_iter().find(|(_, e)| e["name"] == name).unwrap().0)
}

fn stl_io_read(path: &std::path::Path) -> std::io::Result<stl_io::IndexedMesh> {
    stl_io::read_stl(&mut File::open(path)?)
}

#[test]
fn binary_files_agree_with_stl_io_bit_for_bit() {
    let Some(entries) = catalog() else { return };
    let mut checked = 0;
    for (path, e) in entries.iter().filter(|(_, e)| !is_malformed(e)) {
        if e["read"]["format"] != "binary" || e["read"]["header_starts_solid"] == true {
            continue;
        }
        let reference = stl_io_read(path).unwrap();
        let ours = read_stl(path, ReadOptions::STRICT).unwrap();
        assert_eq!(ours.facets.len(), reference.faces.len());
        for (t, f) in ours.facets.iter().zip(&reference.faces) {
            for (v, &i) in t.iter().zip(&f.vertices) {
                let r = reference.vertices[i];
                assert_eq!(
                    v.to_array().map(f32::to_bits),
                    [r[0], r[1], r[2]].map(f32::to_bits)
                );
            }
        }
        checked += 1;
    }
    assert!(checked > 60, "{checked}");
}

#[test]
fn stl_io_misreads_binary_headers_that_start_with_a_solid_line() {
    // A real binary file with the header SolidWorks-style exporters write.
    let Some(path) = corpus_file("admesh-block-binary") else {
        return;
    };
    let mut bytes = std::fs::read(&path).unwrap();
    bytes[..80].fill(b' ');
    bytes[..11].copy_from_slice(b"solid part\n");
    assert!(
        stl_io::read_stl(&mut std::io::Cursor::new(&bytes)).is_err(),
        "stl_io takes it for ASCII"
    );
    let ours = surface_core::read_stl_bytes(&bytes, ReadOptions::STRICT).unwrap();
    assert_eq!(ours.facets.len(), 12);
    assert_eq!(ours.solids[0].name, "solid part");
}

#[test]
fn stl_io_rejects_ascii_with_a_leading_space() {
    let Some(path) = corpus_file("npstl-Cube-ascii") else {
        return;
    };
    assert!(stl_io_read(&path).is_err());
    assert_eq!(read_stl(&path, ReadOptions::STRICT).unwrap().facets.len(), 12);
}

#[test]
fn stl_io_rejects_uppercase_keywords() {
    let Some(path) = corpus_file("admesh-block") else {
        return;
    };
    assert!(stl_io_read(&path).is_err());
    assert_eq!(read_stl(&path, ReadOptions::STRICT).unwrap().facets.len(), 12);
}

#[test]
fn stl_io_reads_only_the_first_solid() {
    let Some(path) = corpus_file("gmio-solid_4meshs") else {
        return;
    };
    let theirs = stl_io_read(&path).unwrap();
    let ours = read_stl(&path, ReadOptions::STRICT).unwrap();
    assert!(theirs.faces.len() < 228);
    assert_eq!(ours.facets.len(), 228);
    assert_eq!(ours.solids.len(), 4);
}

#[test]
fn stl_io_accepts_nan_coordinates() {
    let Some(entries) = catalog() else { return };
    let (path, _) = entries
        .iter()
        .find(|(_, e)| e["name"] == "derived-bin_nan_coordinate")
        .unwrap();
    let theirs = stl_io_read(path).unwrap();
    assert!(theirs.vertices.iter().any(|v| v[0].is_nan()));
    assert!(read_stl(path, ReadOptions::STRICT).is_err());
}

#[test]
fn stl_io_welds_negative_zero_apart() {
    // Exact welding treats −0.0 and +0.0 as one coordinate; stl_io compares bits.
    let text = b"solid z\nfacet normal 0 0 0\nouter loop\nvertex -0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex -1 0 0\nendloop\nendfacet\nendsolid z\n";
    let theirs = stl_io::read_stl(&mut std::io::Cursor::new(&text[..])).unwrap();
    assert_eq!(theirs.vertices.len(), 5);
    let ours = surface_core::read_stl_bytes(text, ReadOptions::STRICT).unwrap();
    let mesh = Mesh::from_stl(&ours, &WeldOptions::EXACT).unwrap();
    assert_eq!(mesh.positions().len(), 4);
}

#[test]
fn stl_io_binary_writer_drops_the_solid_name() {
    let mut bytes = Vec::new();
    let t = stl_io::Triangle {
        normal: stl_io::Normal::new([0.0, 0.0, 1.0]),
        vertices: [
            stl_io::Vertex::new([0.0, 0.0, 0.0]),
            stl_io::Vertex::new([1.0, 0.0, 0.0]),
            stl_io::Vertex::new([0.0, 1.0, 0.0]),
        ],
    };
    stl_io::write_stl(&mut bytes, std::iter::once(&t)).unwrap();
    assert!(bytes[..80].iter().all(|&b| b == 0), "no way to keep a name");
    let mut ours = Vec::new();
    let f = surface_core::Facet::new(glam::DVec3::ZERO, glam::DVec3::X, glam::DVec3::Y);
    surface_core::stl::write_stl_to(&mut ours, "part-7", [f], surface_core::StlFormat::Binary).unwrap();
    assert_eq!(&ours[..6], b"part-7");
}
