//! Triangle surfaces from real STL files: reading and writing, a welded vertex
//! pool with full connectivity, measures, and sanitizing.
//!
//! - [`read_stl`] (or [`read_stl_bytes`], [`read_stl_from`]) returns an
//!   [`StlFile`]: `f32` facets as stored, the [`StlFormat`], named [`Solid`]s
//!   and any [`ReadWarning`]s; gzip input is decompressed, and an input of
//!   unknown size is read at most [`ReadOptions::max_bytes`] (see [`stl`]).
//!   [`write_stl`] saves atomically,
//!   through [`output::write_atomically`], which any other format can use too.
//!   [`read_stl_records`] returns what a file stores ([`StlRecords`]: stored
//!   normals, attribute bytes, the binary header), which
//!   [`write_stl_records`] writes back unchanged, for lossless conversion.
//! - [`Mesh`] welds facets into a [`VertexPool`] (f64 positions, facet-corner →
//!   vertex map) and derives its [`Connectivity`] (edges, boundary and
//!   non-manifold edges, components, orientation, Euler characteristic); the
//!   vertex → facets and vertex → neighbours [`Csr`] arrays are built on first
//!   use by [`Mesh::vertex_facets`] and [`Mesh::vertex_neighbours`].
//! - [`Measures`] gives area, signed volume, centroid, bounding box and the
//!   collapsed / zero-area / duplicate counts; [`sanitize`] repairs.
//!
//! ```
//! use surface_core::{Mesh, ReadOptions, WeldOptions, read_stl_bytes};
//!
//! let text = b"solid tetra
//! facet normal 0 0 0 outer loop vertex 0 0 0 vertex 0 1 0 vertex 1 0 0 endloop endfacet
//! facet normal 0 0 0 outer loop vertex 0 0 0 vertex 1 0 0 vertex 0 0 1 endloop endfacet
//! facet normal 0 0 0 outer loop vertex 1 0 0 vertex 0 1 0 vertex 0 0 1 endloop endfacet
//! facet normal 0 0 0 outer loop vertex 0 0 0 vertex 0 0 1 vertex 0 1 0 endloop endfacet
//! endsolid tetra";
//! let stl = read_stl_bytes(text, ReadOptions::STRICT)?;
//! let mesh = Mesh::from_stl(&stl, &WeldOptions::EXACT)?;
//! let topology = mesh.connectivity();
//! assert_eq!(mesh.pool().vertex_count(), 4);
//! assert!(topology.is_closed() && topology.is_oriented());
//! assert_eq!(topology.euler_characteristic(), 2);
//! assert!((mesh.measures().volume - 1.0 / 6.0).abs() < 1e-15);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! This crate knows nothing of trees, smoothing or solvers; it does no I/O
//! outside [`stl`] and [`output`] (the one file writer). `examples/load.rs` times each stage of loading a file.

#![deny(missing_docs)]

// The README's example runs as a doctest too, so that it cannot drift from the code.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

mod connectivity;
mod csr;
pub mod degenerate;
mod facet;
pub mod measure;
mod mesh;
pub mod output;
pub mod par;
pub mod points;
mod sanitize;
pub mod stl;
mod vertex_map;
mod weld;
mod weld_exact;

pub use connectivity::{Connectivity, EdgeKind};
pub use csr::Csr;
pub use degenerate::DegenerateRule;
pub use facet::Facet;
pub use measure::{Aabb, Measures};
pub use mesh::{Mesh, TopologyId};
pub use sanitize::{SanitizeError, SanitizeOptions, SanitizeReport, Sanitized, sanitize};
pub use stl::{
    Compression, Normals, ReadOptions, ReadWarning, RecordsWriteOptions, Recovery, Solid, StlError,
    StlErrorKind, StlFile, StlFormat, StlRecord, StlRecords, WeldedBinary, WriteError, read_stl, read_stl_as,
    read_stl_bytes, read_stl_bytes_as, read_stl_from, read_stl_records, read_stl_with_compression,
    read_welded_binary, write_pool, write_stl, write_stl_records,
};
pub use vertex_map::VertexMap;
pub use weld::{PoolError, VertexPool, WeldOptions};

/// Re-exported so that users name the same vector types.
pub use glam;
