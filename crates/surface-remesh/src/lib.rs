//! Remeshing and decimation of triangle surfaces.
//!
//! - [`EditMesh`]: a manifold mesh that local operations change in place
//!   (edge [`split`](EditMesh::split), [`collapse`](EditMesh::collapse),
//!   [`flip`](EditMesh::flip)), with a [`validate`](EditMesh::validate)
//!   that tests hold every edit to. It is built from a
//!   [`surface_core::Mesh`] (non-manifold input is refused, the offending
//!   edge or vertex named) and turned back into one with a
//!   [`VertexMap`](surface_core::VertexMap).
//! - [`remesh`]: isotropic remeshing (Botsch & Kobbelt 2004) to a target
//!   edge length, keeping feature polylines ([`FeatureOptions`]) and
//!   projecting onto the input through surface-bvh, with an optional
//!   [`AdaptiveSize`] from curvature.
//! - [`decimate`]: Garland–Heckbert quadric edge collapse to a facet count
//!   or an error bound, keeping the mesh manifold.
//!
//! Both return the result, its [`VertexMap`](surface_core::VertexMap) and a
//! report with the result's [`Quality`] and its Hausdorff distance to the
//! input. Both are deterministic: the same bits for any thread count.
//!
//! ```
//! use surface_core::{Mesh, glam::DVec3};
//! use surface_remesh::{EdgeLength, RemeshOptions, remesh};
//!
//! // The unit cube, outward oriented: two facets per side.
//! let positions = (0..8)
//!     .map(|i| DVec3::new((i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64))
//!     .collect();
//! let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
//! let facets = quads.iter().flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]]).collect();
//! let cube = Mesh::from_indexed(positions, facets)?;
//!
//! let options = RemeshOptions::with_edge_length(EdgeLength::Absolute(0.25));
//! let out = remesh(&cube, &options, &mut |_, _| {})?;
//! assert!(out.report.facets_after > 100);
//! assert_eq!(out.report.corners, 8); // the cube's corners stay where they are
//! assert!(out.mesh.connectivity().is_closed());
//! assert!((out.mesh.measures().volume - 1.0).abs() < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![deny(missing_docs)]

// The README's example runs as a doctest too, so that it cannot drift from the code.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

mod decimate;
mod edit;
mod error;
mod features;
mod heap;
mod intersect;
mod isotropic;
mod ops;
mod quadric;
mod quality;
mod relax;
mod sizing;

pub use decimate::{DecimateOptions, DecimateReport, DecimateTarget, Decimated, decimate};
pub use edit::{EditMesh, Outgoing};
pub use error::RemeshError;
pub use features::FeatureOptions;
pub use intersect::{crossing_facets, crossing_facets_with};
pub use isotropic::{EdgeLength, RemeshOptions, RemeshReport, Remeshed, remesh};
pub use ops::{EditLimits, triangle_quality};
pub use quality::{Quality, hausdorff, smallest_angle_degrees};
pub use sizing::AdaptiveSize;
