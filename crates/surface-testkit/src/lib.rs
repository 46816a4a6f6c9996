//! Test support shared by the crates of the workspace: where the shared
//! corpus lives, its catalog of reference figures, and the bundled fixtures.
//!
//! The corpus is optional on a user's machine: [`Corpus::open`] returns
//! `None` (and says so on stderr) when it is absent, unless the environment
//! sets `SURFACE_REQUIRE_CORPUS=1`, as `.ci/run` does, which makes absence a
//! failure. `SURFACE_CORPUS` overrides its location (default:
//! `../shared/corpus` beside the workspace).
//!
//! ```
//! if let Some(corpus) = surface_testkit::Corpus::open() {
//!     assert_eq!(corpus.meshes().count(), 110);
//! }
//! ```

#![deny(missing_docs)]

pub mod bench;

use std::path::{Path, PathBuf};

use serde_json::Value;
use surface_core::glam::DVec3;
use surface_core::{Mesh, ReadOptions, WeldOptions, read_stl};

/// The workspace root.
#[must_use]
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A file of `fixtures/`.
#[must_use]
pub fn fixture(name: &str) -> PathBuf {
    workspace().join("fixtures").join(name)
}

/// The shared corpus and its parsed catalog.
#[derive(Debug)]
pub struct Corpus {
    /// The corpus folder.
    pub dir: PathBuf,
    /// Every catalog entry (valid meshes and malformed files).
    pub entries: Vec<Value>,
}

impl Corpus {
    /// Opens the corpus; see the crate docs for absence.
    ///
    /// # Panics
    /// When the corpus is absent and `SURFACE_REQUIRE_CORPUS=1`, or when the
    /// catalog does not parse.
    #[must_use]
    pub fn open() -> Option<Self> {
        let dir = std::env::var_os("SURFACE_CORPUS")
            .map_or_else(|| workspace().join("../shared/corpus"), PathBuf::from);
        let Ok(text) = std::fs::read_to_string(dir.join("catalog.json")) else {
            assert!(
                std::env::var_os("SURFACE_REQUIRE_CORPUS").is_none_or(|v| v != "1"),
                "SURFACE_REQUIRE_CORPUS=1 but no corpus at {}",
                dir.display()
            );
            eprintln!("skipping: no corpus at {} (set SURFACE_CORPUS)", dir.display());
            return None;
        };
        let entries = serde_json::from_str(&non_finite_to_null(&text)).expect("catalog.json parses");
        Some(Self { dir, entries })
    }

    /// The entries of valid meshes.
    pub fn meshes(&self) -> impl Iterator<Item = &Value> {
        self.entries.iter().filter(|e| e["malformed"] != true)
    }

    /// The entries of malformed files.
    pub fn malformed(&self) -> impl Iterator<Item = &Value> {
        self.entries.iter().filter(|e| e["malformed"] == true)
    }

    /// The entry named `name` (without extension).
    ///
    /// # Panics
    /// When there is none.
    #[must_use]
    pub fn entry(&self, name: &str) -> &Value {
        self.entries
            .iter()
            .find(|e| e["name"] == name)
            .unwrap_or_else(|| panic!("no corpus entry {name}"))
    }

    /// The file of an entry.
    #[must_use]
    pub fn path(&self, entry: &Value) -> PathBuf {
        self.dir
            .join(entry["file"].as_str().expect("entries name their file"))
    }

    /// Reads an entry strictly and welds it exactly.
    ///
    /// # Panics
    /// When the file does not read (valid meshes always do).
    #[must_use]
    pub fn load(&self, entry: &Value) -> Mesh {
        let stl = read_stl(self.path(entry), ReadOptions::STRICT).expect("a corpus mesh reads");
        Mesh::from_stl(&stl, &WeldOptions::EXACT).expect("a corpus mesh welds")
    }
}

/// SplitMix64 with our own `u64 → f64` maps: test inputs that are the same
/// forever, on every platform (its `normal` uses `ln` and `cos`, so it is
/// for tests, not for the byte-stable doc figures).
#[derive(Clone, Debug)]
pub struct Rng(pub u64);

impl Rng {
    /// A generator from a seed.
    #[must_use]
    pub const fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in (0, 1): never 0, so its logarithm is finite.
    pub fn open_unit(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Uniform in [−1, 1)³.
    pub fn cube(&mut self) -> DVec3 {
        DVec3::new(self.unit(), self.unit(), self.unit()) * 2.0 - 1.0
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let (u, v) = (self.open_unit(), self.open_unit());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }

    /// A uniformly random unit vector.
    pub fn direction(&mut self) -> DVec3 {
        DVec3::new(self.normal(), self.normal(), self.normal()).normalize()
    }
}

/// The unit sphere as a closed, outward UV mesh: `rings` bands of
/// `segments` quads, the polar bands as triangle fans, welded exactly.
///
/// # Panics
/// Never for `rings ≥ 2` and `segments ≥ 3`.
#[must_use]
pub fn uv_sphere(rings: usize, segments: usize) -> Mesh {
    let at = |i: usize, j: usize| {
        if i == 0 || i == rings {
            return DVec3::new(0.0, 0.0, if i == 0 { 1.0 } else { -1.0 });
        }
        let (t, p) = (
            std::f64::consts::PI * i as f64 / rings as f64,
            std::f64::consts::TAU * j as f64 / segments as f64,
        );
        DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos())
    };
    let mut facets = Vec::new();
    for i in 0..rings {
        for j in 0..segments {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            if i + 1 < rings {
                facets.push(surface_core::Facet::new(a, b, c));
            }
            if i > 0 {
                facets.push(surface_core::Facet::new(a, c, d));
            }
        }
    }
    Mesh::adopt_facets(&facets, &WeldOptions::EXACT).expect("finite facets weld")
}

/// The positions of `mesh`, each moved by `amplitude` along a random unit
/// direction of `Rng::new(seed)` (a fixed distance, random directions).
#[must_use]
pub fn jittered(mesh: &Mesh, amplitude: f64, seed: u64) -> Vec<DVec3> {
    let mut rng = Rng::new(seed);
    mesh.positions()
        .iter()
        .map(|&x| x + amplitude * rng.direction())
        .collect()
}

/// The unit icosahedron subdivided `levels` times (each facet into four),
/// projected on the sphere of `radius`: `20 · 4^levels` facets, closed and
/// outward.
///
/// # Panics
/// Never.
#[must_use]
pub fn icosphere(levels: u32, radius: f64) -> Mesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut p: Vec<DVec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| DVec3::new(x, y, z).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid = std::collections::HashMap::new();
        let mut midpoint = |a: u32, b: u32, p: &mut Vec<DVec3>| {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                p.push(((p[a as usize] + p[b as usize]) / 2.0).normalize());
                (p.len() - 1) as u32
            })
        };
        let mut next = Vec::with_capacity(f.len() * 4);
        for &[a, b, c] in &f {
            let (ab, bc, ca) = (
                midpoint(a, b, &mut p),
                midpoint(b, c, &mut p),
                midpoint(c, a, &mut p),
            );
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = next;
    }
    Mesh::from_indexed(p.into_iter().map(|q| q * radius).collect(), f).expect("a valid mesh")
}

/// The unit cube [0, 1]³, outward oriented, two facets per side (12 facets,
/// 8 vertices: vertex `i` at `(i & 1, i >> 1 & 1, i >> 2)`).
///
/// # Panics
/// Never.
#[must_use]
pub fn unit_cube() -> Mesh {
    let positions = (0..8u32)
        .map(|i| DVec3::new(f64::from(i & 1), f64::from(i >> 1 & 1), f64::from(i >> 2)))
        .collect();
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let facets = quads
        .iter()
        .flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]])
        .collect();
    Mesh::from_indexed(positions, facets).expect("a valid mesh")
}

/// Whether the catalog says the mesh is closed and consistently oriented.
#[must_use]
pub fn closed_oriented(entry: &Value) -> bool {
    entry["stats"]["closed"] == true && entry["stats"]["oriented"] == true
}

/// Replaces the bare tokens `NaN`, `Infinity` and `-Infinity` (outside
/// strings) by `null`: Python's json writes them for the figures of files
/// with non-finite coordinates, and JSON has no such tokens.
#[must_use]
pub fn non_finite_to_null(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let (mut in_string, mut escaped) = (false, false);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_bare_tokens_become_null() {
        let text = r#"{"a": NaN, "b": [-Infinity, Infinity], "note": "x = NaN"}"#;
        assert_eq!(
            non_finite_to_null(text),
            r#"{"a": null, "b": [null, null], "note": "x = NaN"}"#
        );
    }
}

/// A new, empty folder under the system's temporary folder, removed with
/// everything in it when dropped: one per test, so that tests running at
/// once never share files.
#[derive(Debug)]
pub struct Scratch(PathBuf);

impl Scratch {
    /// A folder named after `what`, the process and a counter.
    ///
    /// # Panics
    /// When the folder cannot be made.
    #[must_use]
    pub fn new(what: &str) -> Self {
        static N: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("surface-test-{what}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("a scratch folder");
        Self(dir)
    }

    /// The folder.
    #[must_use]
    pub fn dir(&self) -> &Path {
        &self.0
    }

    /// `name` inside the folder.
    #[must_use]
    pub fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    /// The names in the folder, sorted.
    ///
    /// # Panics
    /// When the folder cannot be read.
    #[must_use]
    pub fn names(&self) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(&self.0)
            .expect("a readable scratch folder")
            .map(|e| e.expect("an entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}
