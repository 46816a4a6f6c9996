//! Smoothing of triangle surfaces: uniform-Laplacian explicit steps, Taubin
//! λ|μ band-pass filtering and the implicit `(M − τL)V = MV` solve, on a
//! [`surface_core::Mesh`].
//!
//! The smoothers arrive with their own issue; until then this crate only fixes
//! its place in the dependency graph (it depends on `surface-core` and never on
//! `surface-bvh`).

#![deny(missing_docs)]
