//! Tests against the shared corpus of real STL files and its catalog of
//! reference figures (computed independently, in float64, by the corpus's own
//! reader). Skips with a message when the corpus is absent, unless
//! `SURFACE_REQUIRE_CORPUS=1` (set by `.ci/run`), which makes absence a failure.

mod in_place;
mod malformed;
mod meshes;
mod round_trip;
mod stl_io_gaps;

use std::path::PathBuf;

use serde_json::Value;

/// The catalog entries, with their file paths resolved (`None` when the
/// corpus is absent; see `surface_testkit`).
pub(crate) fn catalog() -> Option<Vec<(PathBuf, Value)>> {
    let corpus = surface_testkit::Corpus::open()?;
    Some(
        corpus
            .entries
            .iter()
            .map(|e| (corpus.path(e), e.clone()))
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
