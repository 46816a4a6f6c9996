//! `surface`: triangle surfaces made fit for a solver, behind one type.
//!
//! [`Surface`] owns a welded mesh and everything derived from it: the
//! connectivity, and, each built on first need and on its own, the measures,
//! the AABB tree, the pseudo-normals and the winding-number expansions
//! ([`Surface::prepare`] builds chosen ones eagerly). Load it
//! ([`Surface::load_from_file`], or [`Surface::load`] for the format, solids
//! and warnings of the reading too), query it (volume, area,
//! [`Surface::signed_distance`], [`Surface::winding_number`], curvature, and
//! batches such as [`Surface::signed_distances`]), change it
//! ([`Surface::smooth`], transforms, [`Surface::sanitize`], [`Surface::weld`],
//! [`Surface::remesh`], [`Surface::decimate`])
//! and save it ([`Surface::save_into_file`], atomically, or
//! [`Surface::save_to_writer`]). [`convert_file`] changes a file's encoding
//! without a `Surface`, keeping what the file stores (stored normals,
//! attribute bytes, header) as far as the target encoding can hold it. Every mutation drops what it
//! invalidates, so no query can see stale data, and vertex numbering is part
//! of the API: a mutation that only moves vertices keeps every index, while
//! one that changes the topology returns a [`VertexMap`](core::VertexMap).
//!
//! The crates underneath are re-exported for direct use: [`core`] (STL I/O,
//! pool, connectivity, measures), [`bvh`] (the tree and its queries),
//! [`smooth`] (the smoothers and operators), [`remesh`] (remeshing and
//! decimation), and [`glam`] for the vectors.
//!
//! ```
//! use surface::prelude::*;
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny-noisy.stl");
//! let mut bunny = Surface::load_from_file(path)?;
//! let before = bunny.volume();
//! let report = bunny.smooth(&Method::default(), &SmoothOptions::NONE)?;
//! assert_eq!(report.laplacian_applications, 10);
//! assert!((bunny.volume() - before).abs() < 0.01 * before);
//! assert!(bunny.is_inside(bunny.centroid()));
//! # Ok::<(), surface::SurfaceError>(())
//! ```

#![deny(missing_docs)]

// The README's example runs as a doctest, so that it cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctest;

mod convert;
mod derived;
mod error;
mod load;
mod mutate;
mod query;
mod reshape;
mod save;
mod surface;

pub use convert::{ConvertOptions, Converted, convert_file, convert_file_to};
pub use derived::Prepare;
pub use error::SurfaceError;
pub use load::{LoadOptions, LoadTimings, Loaded};
pub use surface::Surface;
pub use surface_core::Normals;

pub use surface_bvh as bvh;
pub use surface_core as core;
pub use surface_core::glam;
pub use surface_remesh as remesh;
pub use surface_smooth as smooth;

/// The names most programs need.
pub mod prelude {
    pub use crate::bvh::{
        BuildError, ClosestPoint, QueryError, SignMethod, SignOptions, SignedClosestPoint, WindingAccuracy,
    };
    pub use crate::core::{
        Compression, Facet, PoolError, ReadOptions, ReadWarning, SanitizeError, SanitizeOptions, Solid,
        StlError, StlFormat, VertexMap, WeldOptions, WriteError,
    };
    pub use crate::glam::{DMat3, DQuat, DVec3};
    pub use crate::remesh::{
        AdaptiveSize, DecimateOptions, DecimateTarget, EdgeLength, FeatureOptions, RemeshError, RemeshOptions,
    };
    pub use crate::smooth::{
        Boundary, Curvature, CurvatureOptions, Explicit, Implicit, Mass, Method, SmoothError, SmoothOptions,
        Taubin,
    };
    pub use crate::{
        ConvertOptions, Converted, LoadOptions, Loaded, Normals, Prepare, Surface, SurfaceError,
    };
}
