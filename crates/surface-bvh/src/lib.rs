//! Spatial queries on triangle surfaces: an AABB tree over the facets of a
//! [`surface_core::Mesh`], exact closest points, pseudo-normal signed distance
//! and generalized winding numbers.
//!
//! The queries arrive with their own issue; until then this crate only fixes
//! its place in the dependency graph (it depends on `surface-core` alone, and
//! `surface-smooth` never depends on it).

#![deny(missing_docs)]
