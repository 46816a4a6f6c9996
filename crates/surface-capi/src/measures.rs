//! Counts, measures, topology flags, curvature, and the vertex positions and
//! facets copied out (and positions copied in).

use surface::Surface;
use surface::smooth::CurvatureOptions;

use crate::SURFACE_ERROR_EMPTY;
use crate::guard::{Failure, Out, SurfaceStatus, on_handle, points, triples};
use crate::handle::SurfaceHandle;
use surface::glam::DVec3;

/// Runs `value` on the surface and writes its result to `*result`.
///
/// # Safety
/// `handle` is null or live; `result` is null or writable.
unsafe fn scalar<T: Copy>(
    handle: *const SurfaceHandle,
    result: *mut T,
    value: impl FnOnce(&Surface) -> Result<T, Failure>,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        on_handle(handle, |h| {
            let slot = Out::new(result, 1, "the result pointer")?;
            let v = value(&h.read())?;
            slot.write(&[v]);
            Ok(())
        })
    }
}

/// Fails for a surface without facets.
fn not_empty(s: &Surface, what: &str) -> Result<(), Failure> {
    if s.facet_count() == 0 {
        Err(Failure::new(
            SURFACE_ERROR_EMPTY,
            format!("the surface has no facets, so it has no {what}"),
        ))
    } else {
        Ok(())
    }
}

/// Fails unless `len` (the caller's count) is `expected`.
fn count_matches(len: usize, expected: usize, what: &str) -> Result<(), Failure> {
    if len == expected {
        Ok(())
    } else {
        Err(Failure::invalid(format!(
            "room for {len} {what} given, but the surface has {expected}"
        )))
    }
}

/// Writes the number of facets to `*count`.
///
/// # Safety
/// `handle` is null or live; `count` is null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_facet_count(
    handle: *const SurfaceHandle,
    count: *mut usize,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe { scalar(handle, count, |s| Ok(s.facet_count())) }
}

/// Writes the number of (welded) vertices to `*count`.
///
/// # Safety
/// `handle` is null or live; `count` is null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_vertex_count(
    handle: *const SurfaceHandle,
    count: *mut usize,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe { scalar(handle, count, |s| Ok(s.vertex_count())) }
}

/// Writes the signed volume (positive for a closed outward surface; the
/// divergence theorem's sum on an open one) to `*volume`.
///
/// # Safety
/// `handle` is null or live; `volume` is null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_volume(handle: *const SurfaceHandle, volume: *mut f64) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe { scalar(handle, volume, |s| Ok(s.volume())) }
}

/// Writes the total facet area to `*area`.
///
/// # Safety
/// `handle` is null or live; `area` is null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_area(handle: *const SurfaceHandle, area: *mut f64) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe { scalar(handle, area, |s| Ok(s.area())) }
}

/// Writes the area-weighted centroid to `centroid[0..3]`;
/// [`SURFACE_ERROR_EMPTY`] without facets.
///
/// # Safety
/// `handle` is null or live; `centroid` is null or writable for 3 doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_centroid(handle: *const SurfaceHandle, centroid: *mut f64) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        on_handle(handle, |h| {
            let slot = Out::new(centroid, 3, "the centroid")?;
            let s = h.read();
            not_empty(&s, "centroid")?;
            slot.write(&s.centroid().to_array());
            Ok(())
        })
    }
}

/// Writes the bounding box's corners to `min[0..3]` and `max[0..3]`;
/// [`SURFACE_ERROR_EMPTY`] without facets.
///
/// # Safety
/// `handle` is null or live; `min` and `max` are null or writable for 3
/// doubles each.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_bounding_box(
    handle: *const SurfaceHandle,
    min: *mut f64,
    max: *mut f64,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        on_handle(handle, |h| {
            let low = Out::new(min, 3, "min")?;
            let high = Out::new(max, 3, "max")?;
            let s = h.read();
            not_empty(&s, "bounding box")?;
            let b = s.bounding_box().expect("a surface with facets has a box");
            low.write(&b.min.to_array());
            high.write(&b.max.to_array());
            Ok(())
        })
    }
}

/// Writes whether every edge has two facets (no boundary) to `*closed`.
///
/// # Safety
/// `handle` is null or live; `closed` is null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_is_closed(handle: *const SurfaceHandle, closed: *mut bool) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe { scalar(handle, closed, |s| Ok(s.is_closed())) }
}

/// Writes whether no edge has more than two facets to `*manifold`.
///
/// # Safety
/// `handle` is null or live; `manifold` is null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_is_manifold(
    handle: *const SurfaceHandle,
    manifold: *mut bool,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe { scalar(handle, manifold, |s| Ok(s.is_manifold())) }
}

/// Writes whether every interior edge is used once in each direction (the
/// facets agree on their winding) to `*oriented`.
///
/// # Safety
/// `handle` is null or live; `oriented` is null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_is_oriented(
    handle: *const SurfaceHandle,
    oriented: *mut bool,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe { scalar(handle, oriented, |s| Ok(s.is_oriented())) }
}

/// Copies the vertex positions, in vertex order, into `positions` (`3 ·
/// vertex_count` doubles; `vertex_count` must be the surface's).
///
/// # Safety
/// `handle` is null or live; `positions` is null or writable for
/// `3 · vertex_count` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_positions(
    handle: *const SurfaceHandle,
    positions: *mut f64,
    vertex_count: usize,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        on_handle(handle, |h| {
            let out = Out::new(positions.cast::<DVec3>(), vertex_count, "positions")?;
            let s = h.read();
            count_matches(vertex_count, s.vertex_count(), "vertices")?;
            out.write(s.positions());
            Ok(())
        })
    }
}

/// Copies the facets' 0-based vertex indices, three per facet, into
/// `facets` (`3 · facet_count` values; `facet_count` must be the surface's).
///
/// # Safety
/// `handle` is null or live; `facets` is null or writable for
/// `3 · facet_count` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_facets(
    handle: *const SurfaceHandle,
    facets: *mut u32,
    facet_count: usize,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        on_handle(handle, |h| {
            let out = Out::new(facets, triples(facet_count, "facets")?, "facets")?;
            let s = h.read();
            count_matches(facet_count, s.facet_count(), "facets")?;
            out.write(s.facets().as_flattened());
            Ok(())
        })
    }
}

/// Moves the vertices to `positions` (`3 · vertex_count` doubles, in vertex
/// order): a position-only mutation, so the facets, the connectivity and the
/// numbering are kept. Refused, changing nothing, for a wrong count or a
/// coordinate that is not finite or beyond ±3.4e38.
///
/// # Safety
/// `handle` is null or live; `positions` is null or readable for
/// `3 · vertex_count` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_set_positions(
    handle: *mut SurfaceHandle,
    positions: *const f64,
    vertex_count: usize,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        on_handle(handle, |h| {
            let new = points(positions, vertex_count, "positions")?;
            h.write().set_positions(new)?;
            Ok(())
        })
    }
}

/// Writes one curvature value per vertex into `values` and, when `defined`
/// is not null, whether each vertex has one (a vertex without one gets NaN
/// and a false flag).
///
/// # Safety
/// `handle` is null or live; `values` is null or writable for
/// `vertex_count` doubles; `defined` is null or writable for `vertex_count`
/// flags.
unsafe fn curvature(
    handle: *const SurfaceHandle,
    values: *mut f64,
    defined: *mut bool,
    vertex_count: usize,
    compute: fn(&Surface) -> Vec<Option<f64>>,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        on_handle(handle, |h| {
            let out = Out::new(values, vertex_count, "values")?;
            let flags = Out::optional(defined, vertex_count, "defined")?;
            let s = h.read();
            count_matches(vertex_count, s.vertex_count(), "vertices")?;
            let computed = compute(&s);
            let v: Vec<f64> = computed.iter().map(|c| c.unwrap_or(f64::NAN)).collect();
            out.write(&v);
            if let Some(flags) = flags {
                let f: Vec<bool> = computed.iter().map(Option::is_some).collect();
                flags.write(&f);
            }
            Ok(())
        })
    }
}

/// The mean curvature at each vertex (signed, positive where the surface
/// bends away from its outward normal, as on a sphere; cotangent Laplacian
/// over mixed Voronoi areas) into `values` (`vertex_count` doubles), and
/// into `defined`, when not null, whether each vertex has one: boundary
/// vertices, vertices on non-manifold edges and vertices without area have
/// none, and NaN in `values`.
///
/// # Safety
/// As for the arrays: `values` writable for `vertex_count` doubles,
/// `defined` null or writable for `vertex_count` flags.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_mean_curvature(
    handle: *const SurfaceHandle,
    values: *mut f64,
    defined: *mut bool,
    vertex_count: usize,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        curvature(handle, values, defined, vertex_count, |s| {
            s.mean_curvature(&CurvatureOptions::DEFAULT)
        })
    }
}

/// The Gaussian curvature at each vertex (angle defect over mixed Voronoi
/// areas) into `values`, as [`surface_mean_curvature`].
///
/// # Safety
/// As for [`surface_mean_curvature`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_gaussian_curvature(
    handle: *const SurfaceHandle,
    values: *mut f64,
    defined: *mut bool,
    vertex_count: usize,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        curvature(handle, values, defined, vertex_count, |s| {
            s.gaussian_curvature(&CurvatureOptions::DEFAULT)
        })
    }
}
