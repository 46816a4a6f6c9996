//! The facade of the `surface` workspace: one dependency for solver codebases.
//!
//! It re-exports the crates of the workspace under short names:
//! [`core`] (STL I/O, vertex pool, connectivity, measures), [`bvh`] (spatial
//! queries) and [`smooth`] (smoothing), and [`glam`] for the vector types.
//!
//! ```
//! use surface::core::{Mesh, WeldOptions, Facet};
//! use surface::glam::DVec3;
//!
//! let facets = [Facet::new(DVec3::ZERO, DVec3::X, DVec3::Y)];
//! let mesh = Mesh::adopt_facets(&facets, &WeldOptions::EXACT)?;
//! assert_eq!(mesh.connectivity().boundary_edge_count(), 3);
//! # Ok::<(), surface::core::PoolError>(())
//! ```

#![deny(missing_docs)]

pub use surface_bvh as bvh;
pub use surface_core as core;
pub use surface_core::glam;
pub use surface_smooth as smooth;
