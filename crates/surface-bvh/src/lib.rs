//! Spatial queries on triangle surfaces, exact in `f64` and fast.
//!
//! - [`Bvh`]: an AABB tree over the facets of a [`surface_core::Mesh`], built
//!   by obvhs's PLOC builder. [`Bvh::closest_point`] returns a
//!   [`ClosestPoint`] (point, squared distance, distance, facet, [`Feature`])
//!   equal to brute force ([`closest_point_brute_force`]) bit for bit;
//!   [`Bvh::first_hit`], [`Bvh::any_hit`] and [`Bvh::all_hits`] trace a
//!   [`Ray`] to [`RayHit`]s with a watertight `f64` test;
//!   [`Bvh::winding_number_exact`] sums solid angles.
//! - [`SignedDistance`]: signed distance (negative inside) with the sign from
//!   [`PseudoNormals`] or from the winding number, as [`SignOptions`] says
//!   ([`SignMethod::Auto`]: pseudo-normals on closed oriented meshes,
//!   reversed when the facets face inward, so a solid is negative inside
//!   whichever way it is oriented; the winding number elsewhere).
//! - [`WindingNumbers`]: exact and fast (Barill et al. 2018) generalized
//!   winding numbers with [`WindingAccuracy`], and `is_inside`.
//!
//! Every batch method (`closest_points`, `signed_closest_points`,
//! `winding_numbers`) runs in parallel into a caller's slice, in an order of
//! its own (points sorted along a Morton curve, so that consecutive queries
//! share cached nodes), with no allocation per query; results are the same
//! for any order and any number of threads.
//!
//! ```
//! use surface_bvh::{SignOptions, SignedDistance, WindingAccuracy, WindingNumbers};
//! use surface_core::{Mesh, glam::DVec3};
//!
//! // The unit cube, outward oriented.
//! let positions = (0..8)
//!     .map(|i| DVec3::new((i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64))
//!     .collect();
//! let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
//! let facets = quads.iter().flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]]).collect();
//! let mesh = Mesh::from_indexed(positions, facets)?;
//!
//! let sdf = SignedDistance::new(&mesh, &SignOptions::AUTO)?;
//! let centre = DVec3::splat(0.5);
//! assert_eq!(sdf.signed_closest_point(centre).unwrap().signed_distance, -0.5);
//! let outside = sdf.signed_closest_point(DVec3::new(2.0, 0.5, 0.5)).unwrap();
//! assert_eq!((outside.signed_distance, outside.closest.point), (1.0, DVec3::new(1.0, 0.5, 0.5)));
//!
//! let w = WindingNumbers::new(&mesh)?;
//! assert!((w.winding_number(centre, WindingAccuracy::EXACT) - 1.0).abs() < 1e-12);
//! assert!(w.winding_number(DVec3::splat(10.0), WindingAccuracy::FAST).abs() < 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Points far from the mesh (more than 2¹⁶ half-extents of its bounding box
//! from the box's centre) are answered in coordinates scaled by a power of
//! two, so that closest points, signs and winding numbers stay right up to
//! the largest finite coordinates: the sign outside a closed surface stays
//! positive, the distance finite wherever the true one is
//! ([`ClosestPoint::squared_distance`] is +∞ where the square overflows),
//! and winding numbers tend to 0. Nearer points are answered as they always
//! were, bit for bit.
//!
//! This crate depends on `surface-core` alone; obvhs's `f32` boxes and
//! primitive-index remaps stay inside it. `examples/distance.rs` runs these
//! queries on a file read with `surface-core`.

#![deny(missing_docs)]

// The README's example runs as a doctest too, so that it cannot drift from the code.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

mod atan;
mod batch;
mod closest;
mod error;
mod expansion;
mod far;
mod pseudo_normal;
mod ray;
mod signed;
mod stack;
mod tree;
mod triangle;
mod wide;
mod winding;

pub use closest::{ClosestPoint, closest_point_brute_force};
pub use error::{BuildError, QueryError};
pub use pseudo_normal::PseudoNormals;
pub use ray::{Ray, RayHit};
pub use signed::{SignMethod, SignOptions, SignedClosestPoint, SignedDistance};
pub use tree::Bvh;
pub use triangle::{Feature, TriangleClosest, closest_point_on_triangle, solid_angle};
pub use winding::{WindingAccuracy, WindingNumbers, winding_number_brute_force};
