//! Smoothing of noisy triangle surfaces, on a [`surface_core::Mesh`].
//!
//! - [`Method`] picks the smoother: [`Explicit`] uniform-Laplacian steps,
//!   [`Taubin`] λ|μ band-pass pairs (the default: λ = 0.5, μ = −0.53, 5 pairs),
//!   or [`Implicit`] `(M − τL)V' = MV` solves with the cotangent Laplacian.
//! - [`SmoothOptions`] adds constraints, all off in [`SmoothOptions::NONE`]:
//!   a fixed [`Boundary`], a vertex mask, a feature lock by dihedral angle,
//!   volume preservation.
//! - [`Smoother`] runs a method on positions and returns a [`SmoothReport`]
//!   (its [`Status`] says whether degenerate triangles were met or remain,
//!   whether the result collapsed, whether the volume could be kept), or a
//!   [`SmoothError`] naming the bad input, and then the positions are untouched.
//! - [`SmootherCache`] holds what a [`Smoother`] built for one topology
//!   (vertex order, neighbour arrays, buffers), owned: a holder of a mesh
//!   keeps it between calls, and the next smoother of that topology skips
//!   the set-up ([`Smoother::with_cache`], [`Smoother::into_cache`]).
//! - [`Operators`] exposes the cotangent Laplacian `L` (a [`SparseMatrix`]
//!   of this crate; the cargo feature `faer` converts it to faer's) and the
//!   lumped mass `M` ([`Mass`]: barycentric or mixed Voronoi);
//!   [`mean_curvature`], [`gaussian_curvature`] and [`curvature`] (with the
//!   principal curvatures and directions) are built on them, with
//!   [`CurvatureOptions`] (mixed Voronoi areas in
//!   [`CurvatureOptions::DEFAULT`]).
//!
//! Why uniform weights for the explicit steps: the area-normalised cotangent
//! operator `M⁻¹L` has a huge largest eigenvalue on dense meshes (vertex areas
//! of 1e-6 on a 100k-facet scan), so explicit steps with it blow up unless λ
//! is tiny, while the uniform operator is stable for every λ ≤ 1. The implicit
//! method is stable for every τ and may use the cotangent weights.
//!
//! ```
//! use surface_core::{Mesh, glam::DVec3};
//! use surface_smooth::{Method, SmoothOptions, Taubin, smooth};
//!
//! // An octahedron whose top vertex sticks out.
//! let p = vec![DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z * 3.0, -DVec3::Z];
//! let f = vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
//! let mesh = Mesh::from_indexed(p, f)?;
//! let (smoothed, report) = smooth(&mesh, &Method::Taubin(Taubin::DEFAULT), &SmoothOptions::NONE)?;
//! assert_eq!(report.laplacian_applications, 10);
//! assert!(smoothed[4].z < 3.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! This crate depends on `surface-core` alone: never on `surface-bvh`.
//! `examples/taubin.rs` smooths a noisy sphere built in code.

#![deny(missing_docs)]

mod constraints;
mod cotangent;
mod curvature;
mod error;
mod implicit;
mod mass;
mod method;
mod options;
#[cfg(test)]
mod reference;
mod smooth;
mod sparse;
mod uniform;

pub use cotangent::Operators;
pub use curvature::{
    Curvature, CurvatureOptions, curvature, gaussian_curvature, mean_curvature, principal_values,
};
pub use error::{Parameter, SmoothError};
pub use mass::Mass;
pub use method::{Explicit, Implicit, Method, Taubin};
pub use options::{Boundary, Progress, SmoothOptions, SmoothReport, Status, VolumeFailure};
pub use smooth::{Smoother, SmootherCache, smooth};
pub use sparse::SparseMatrix;
