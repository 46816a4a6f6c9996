//! The command loads, welds and saves through `surface::Surface` alone: no
//! file of its `src/` names the STL reader (`read_stl*`), the welder
//! (`Mesh::from_stl`, `Mesh::adopt_*`, `VertexPool::weld*`) or the writer
//! (`write_stl*`), not even in a comment, so that there is one loading path
//! and one error mapping.

use std::fs;
use std::path::{Path, PathBuf};

/// What no source file of the command may contain.
const FORBIDDEN: [&str; 7] = [
    "read_stl",
    "write_stl",
    "from_stl",
    "adopt_stl_facets",
    "Mesh::adopt_",
    "VertexPool::weld",
    "weld_f32",
];

/// Every `.rs` file under `dir`, sorted.
fn sources(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files.extend(sources(&path));
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
    files.sort();
    files
}

/// `line:name` for every forbidden name in `text`.
fn offences(text: &str) -> Vec<String> {
    text.lines()
        .enumerate()
        .flat_map(|(i, line)| {
            FORBIDDEN
                .iter()
                .filter(move |name| line.contains(*name))
                .map(move |name| format!("line {}: {name}", i + 1))
        })
        .collect()
}

#[test]
fn no_source_file_reads_welds_or_writes_stl_but_through_the_facade() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let files = sources(&src);
    let names: Vec<String> = files
        .iter()
        .map(|f| f.strip_prefix(&src).unwrap().display().to_string())
        .collect();
    for expected in [
        "main.rs",
        "info.rs",
        "convert.rs",
        "smooth.rs",
        "distance.rs",
        "winding.rs",
    ] {
        assert!(
            names.iter().any(|n| n == expected),
            "{expected} not among {names:?}"
        );
    }
    let mut found = Vec::new();
    for (file, name) in files.iter().zip(&names) {
        let text = fs::read_to_string(file).unwrap();
        found.extend(offences(&text).into_iter().map(|o| format!("src/{name}: {o}")));
    }
    assert!(
        found.is_empty(),
        "use surface::Surface instead:\n{}",
        found.join("\n")
    );
}

#[test]
fn the_scan_finds_each_forbidden_name() {
    let text = "let stl = surface::core::read_stl_as(p, f, o)?;\n\
                let m = Mesh::from_stl(&stl, &w)?;\n\
                let m = Mesh::adopt_facets(&f, &w)?;\n\
                let p = VertexPool::weld_f32(&f, &w)?;\n\
                surface::core::write_stl_to(&mut out, name, f, format)?;\n\
                let (welded, map) = surface.weld(1e-6)?;\n";
    assert_eq!(
        offences(text),
        [
            "line 1: read_stl",
            "line 2: from_stl",
            "line 3: Mesh::adopt_",
            "line 4: VertexPool::weld",
            "line 4: weld_f32",
            "line 5: write_stl",
        ]
    );
}
