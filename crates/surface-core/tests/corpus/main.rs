//! Tests against the shared corpus of real STL files and its catalog of
//! reference figures (computed independently, in float64, by the corpus's own
//! reader). Skips with a message when the corpus is absent, unless
//! `SURFACE_REQUIRE_CORPUS=1` (set by `.ci/run`), which makes absence a failure.

mod malformed;
mod meshes;
mod round_trip;
mod stl_io_gaps;

use std::path::PathBuf;

use serde_json::Value;

/// The corpus folder: `$SURFACE_CORPUS`, or `../shared/corpus` beside the workspace.
pub(crate) fn corpus_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("SURFACE_CORPUS").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus"),
        PathBuf::from,
    );
    if dir.join("catalog.json").is_file() {
        return Some(dir);
    }
    assert!(
        std::env::var_os("SURFACE_REQUIRE_CORPUS").is_none_or(|v| v != "1"),
        "SURFACE_REQUIRE_CORPUS=1 but no corpus at {}",
        dir.display()
    );
    eprintln!("skipping: no corpus at {} (set SURFACE_CORPUS)", dir.display());
    None
}

/// The catalog entries, with their file paths resolved.
pub(crate) fn catalog() -> Option<Vec<(PathBuf, Value)>> {
    let dir = corpus_dir()?;
    let text = std::fs::read_to_string(dir.join("catalog.json")).expect("catalog.json");
    // Python's json writes NaN for the figures of files with non-finite
    // coordinates; JSON has no such token.
    let text = non_finite_to_null(&text);
    let entries: Vec<Value> = serde_json::from_str(&text).expect("catalog.json parses");
    Some(
        entries
            .into_iter()
            .map(|e| (dir.join(e["file"].as_str().expect("file")), e))
            .collect(),
    )
}

pub(crate) fn is_malformed(e: &Value) -> bool {
    e["malformed"].as_bool() == Some(true)
}

/// `|a − b| ≤ rel · max(|a|, |b|)`, or both tiny against `scale`.
pub(crate) fn close(a: f64, b: f64, rel: f64, scale: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(scale)
}

/// Replaces the bare tokens `NaN`, `Infinity` and `-Infinity` (outside strings) by `null`.
fn non_finite_to_null(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut in_string = false;
    let mut escaped = false;
    let mut rest = text;
    while let Some(c) = rest.chars().next() {
        if !in_string {
            if let Some(token) = ["-Infinity", "Infinity", "NaN"]
                .into_iter()
                .find(|t| rest.starts_with(t))
            {
                out.push_str("null");
                rest = &rest[token.len()..];
                continue;
            }
        }
        if in_string {
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                in_string = false;
            }
        } else if c == '"' {
            in_string = true;
        }
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    out
}
