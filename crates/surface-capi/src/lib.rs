//! `surface-capi`: the [`surface`] facade behind a C ABI, for C, C++ and
//! Fortran programs (the Fortran module `bindings/fortran/surface_fortran.f90`
//! is built on it).
//!
//! A program holds an opaque [`SurfaceHandle`] made by [`surface_new`] or
//! [`surface_new_from_file`] and released by [`surface_free`]. Every other
//! call returns a [`SurfaceStatus`] ([`SURFACE_OK`] or one of the
//! `SURFACE_ERROR_*` codes) and writes its results through pointers the
//! caller owns: the library never hands out memory that the caller must free
//! with anything but [`surface_free`]. After a failure,
//! [`surface_last_error`] copies the message into a caller buffer: the
//! handle's last failure, or, for a null handle, the calling thread's last
//! failure of a call that had no handle to keep it in.
//!
//! Outputs are written by plain copies once every input has been read, so
//! an output may be uninitialised memory and may overlap the inputs
//! (`surface_closest_points` can project points in place). Flags passed in
//! are bytes (0 false, anything else true), so that every compiler's `true`
//! reads alike; flags passed out are C `bool`s (1 or 0).
//!
//! The guarantees are those of the facade: a failed call changes nothing, a
//! position-only mutation ([`surface_smooth`], [`surface_set_positions`])
//! keeps the vertex numbering, a save is atomic. On top of them: no panic
//! crosses the boundary (one is caught and returned as
//! [`SURFACE_ERROR_PANIC`] with its message), and a handle may be used from
//! several threads at once: queries share it, mutations wait for them.
//!
//! Points are `n × 3` arrays of `double` (`x0 y0 z0 x1 y1 z1 …`: a Fortran
//! `real(c_double) :: points(3, n)`), facets `n × 3` arrays of 0-based
//! `uint32_t`. The array queries run in parallel and give, for each point,
//! exactly what the one-point call gives.
//!
//! ```
//! use std::ffi::CString;
//! use surface_capi::*;
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny.stl");
//! let path = CString::new(path).unwrap();
//! let mut handle = std::ptr::null_mut();
//! // SAFETY: `path` is NUL-terminated and `handle` is writable.
//! let status = unsafe { surface_new_from_file(path.as_ptr(), SURFACE_FORMAT_GUESS, &mut handle) };
//! assert_eq!(status, SURFACE_OK);
//! let mut volume = 0.0;
//! // SAFETY: `handle` came from `surface_new_from_file`; `volume` is writable.
//! assert_eq!(unsafe { surface_volume(handle, &mut volume) }, SURFACE_OK);
//! assert!(volume > 0.0);
//! // SAFETY: `handle` is freed once and not used after.
//! unsafe { surface_free(handle) };
//! ```
//!
//! The C declarations are `bindings/c/surface.h`, generated from this crate
//! by `cargo xtask bindings` (and checked by `cargo xtask bindings --check`).

#![deny(missing_docs)]

mod guard;
mod handle;
mod measures;
mod query;
mod smooth;

pub use guard::{SurfaceStatus, surface_status_name};
pub use handle::{
    SURFACE_FORMAT_ASCII, SURFACE_FORMAT_BINARY, SURFACE_FORMAT_GUESS, SurfaceHandle, surface_clone,
    surface_free, surface_last_error, surface_load, surface_new, surface_new_from_arrays,
    surface_new_from_file, surface_save,
};
pub use measures::{
    surface_area, surface_bounding_box, surface_centroid, surface_facet_count, surface_facets,
    surface_gaussian_curvature, surface_is_closed, surface_is_manifold, surface_is_oriented,
    surface_mean_curvature, surface_positions, surface_set_positions, surface_vertex_count, surface_volume,
};
pub use query::{
    surface_closest_point, surface_closest_points, surface_contains, surface_distance, surface_distances,
    surface_is_inside, surface_signed_distance, surface_signed_distances, surface_winding_number,
    surface_winding_numbers,
};
pub use smooth::{
    SURFACE_SMOOTH_COLLAPSED, SURFACE_SMOOTH_DEGENERATE, SURFACE_SMOOTH_EXPLICIT, SURFACE_SMOOTH_IMPLICIT,
    SURFACE_SMOOTH_OK, SURFACE_SMOOTH_TAUBIN, SURFACE_SMOOTH_VOLUME_NOT_PRESERVED, SurfaceSmoothParams,
    SurfaceSmoothReport, surface_smooth, surface_smooth_params_default,
};

/// The call succeeded.
pub const SURFACE_OK: SurfaceStatus = 0;
/// The handle, or a pointer argument that must not be null, is null.
pub const SURFACE_ERROR_NULL_POINTER: SurfaceStatus = 1;
/// An argument is not usable: an unknown format or method code, a path that
/// is not UTF-8, an array of the wrong length, a point that is not finite.
pub const SURFACE_ERROR_INVALID_ARGUMENT: SurfaceStatus = 2;
/// The file could not be read as STL (missing, unreadable or malformed; the
/// message names the file and where).
pub const SURFACE_ERROR_READ: SurfaceStatus = 3;
/// The file could not be written; an existing file is intact.
pub const SURFACE_ERROR_WRITE: SurfaceStatus = 4;
/// The facets or positions are not a valid mesh (a count that does not
/// match, a coordinate that is not finite or beyond ±3.4e38).
pub const SURFACE_ERROR_MESH: SurfaceStatus = 5;
/// Smoothing refused its parameters (λ outside `(0, 1]`, μ ≥ −λ, a Taubin
/// pair that grows the highest frequency, τ ≤ 0, no iterations, a feature
/// angle outside `[0, 180]`, volume preservation on an open surface).
pub const SURFACE_ERROR_BAD_PARAMETERS: SurfaceStatus = 6;
/// Smoothing blew the surface up; the result was not kept.
pub const SURFACE_ERROR_DIVERGED: SurfaceStatus = 7;
/// The surface has no facets, so it has no distance, box or smoothing.
pub const SURFACE_ERROR_EMPTY: SurfaceStatus = 8;
/// A panic inside the library was caught; the surface is unchanged.
pub const SURFACE_ERROR_PANIC: SurfaceStatus = 9;
/// A failure of a kind this version of the ABI has no code for.
pub const SURFACE_ERROR_OTHER: SurfaceStatus = 10;
