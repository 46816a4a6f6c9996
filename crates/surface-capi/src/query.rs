//! Distances, signed distances, closest points, winding numbers and inside
//! tests, for one point and for arrays of points (in parallel, each value
//! exactly the one-point call's).
//!
//! Signs are the facade's automatic choice: pseudo-normals on a closed,
//! oriented surface, fast winding numbers otherwise; inside means a fast
//! winding number above ½. A point that is not finite is refused
//! ([`SURFACE_ERROR_INVALID_ARGUMENT`](crate::SURFACE_ERROR_INVALID_ARGUMENT),
//! naming its index), and so is a distance to a surface without facets
//! ([`SURFACE_ERROR_EMPTY`]); nothing is written then.

use surface::Surface;
use surface::bvh::{SignOptions, WindingAccuracy};
use surface::glam::DVec3;

use crate::SURFACE_ERROR_EMPTY;
use crate::guard::{Failure, Out, SurfaceStatus, on_handle, point, points};
use crate::handle::SurfaceHandle;

/// Fails unless every point is finite (and, for distances, the surface has
/// facets).
fn check(s: &Surface, points: &[DVec3], distance: bool) -> Result<(), Failure> {
    if distance && s.facet_count() == 0 {
        return Err(Failure::new(
            SURFACE_ERROR_EMPTY,
            "the surface has no facets, so no point has a distance to it",
        ));
    }
    match points.iter().position(|p| !p.is_finite()) {
        Some(index) => Err(Failure::invalid(format!(
            "query point {index}: a coordinate is not finite"
        ))),
        None => Ok(()),
    }
}

/// Runs `value` for the point at `xyz` and writes its result to `*result`.
///
/// # Safety
/// `handle` is null or live; `xyz` null or readable for 3 doubles; `result`
/// null or writable.
unsafe fn one<T: Copy>(
    handle: *const SurfaceHandle,
    xyz: *const f64,
    result: *mut T,
    distance: bool,
    value: impl FnOnce(&Surface, DVec3) -> T,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        on_handle(handle, |h| {
            let p = point(xyz)?;
            let slot = Out::new(result, 1, "the result pointer")?;
            let s = h.read();
            check(&s, &[p], distance)?;
            slot.write(&[value(&s, p)]);
            Ok(())
        })
    }
}

/// Runs `fill` for the `n` points at `xyz` and writes its `n` values to
/// `results` (which may overlap the points: they are read to the end first).
///
/// # Safety
/// `handle` is null or live; `xyz` null or readable for `3n` doubles;
/// `results` null or writable for `n` values.
unsafe fn many<T: Copy + Default>(
    handle: *const SurfaceHandle,
    xyz: *const f64,
    n: usize,
    results: *mut T,
    distance: bool,
    fill: impl FnOnce(&Surface, &[DVec3], &mut [T]) -> Result<(), Failure>,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        on_handle(handle, |h| {
            let ps = points(xyz, n, "the points")?;
            let out = Out::new(results, n, "the results")?;
            let s = h.read();
            check(&s, ps, distance)?;
            let mut values = vec![T::default(); n];
            fill(&s, ps, &mut values)?;
            out.write(&values);
            Ok(())
        })
    }
}

/// The unsigned distance from the point `xyz[0..3]` to the surface, into `*distance`.
///
/// # Safety
/// `handle` is null or live; `xyz` null or readable for 3 doubles;
/// `distance` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_distance(
    handle: *const SurfaceHandle,
    xyz: *const f64,
    distance: *mut f64,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        one(handle, xyz, distance, true, |s, p| {
            s.distance(p).expect("checked")
        })
    }
}

/// The signed distance (negative inside) from `xyz[0..3]`, into `*distance`.
///
/// # Safety
/// As for [`surface_distance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_signed_distance(
    handle: *const SurfaceHandle,
    xyz: *const f64,
    distance: *mut f64,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        one(handle, xyz, distance, true, |s, p| {
            s.signed_distance(p).expect("checked")
        })
    }
}

/// The closest point of the surface to `xyz[0..3]` into `closest[0..3]`,
/// and, for each that is not null, the 0-based index of the facet holding
/// it (the lowest among equally close facets) into `*facet` and the
/// distance into `*distance`.
///
/// # Safety
/// `handle` is null or live; `xyz` null or readable for 3 doubles;
/// `closest` null or writable for 3 doubles; `facet` and `distance` null or
/// writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_closest_point(
    handle: *const SurfaceHandle,
    xyz: *const f64,
    closest: *mut f64,
    facet: *mut usize,
    distance: *mut f64,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe { surface_closest_points(handle, xyz, 1, closest, facet, distance) }
}

/// The generalized winding number (fast, β = 2) at `xyz[0..3]` into
/// `*winding`: about 1 inside a closed outward surface, 0 outside, a
/// fraction near an open one.
///
/// # Safety
/// As for [`surface_distance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_winding_number(
    handle: *const SurfaceHandle,
    xyz: *const f64,
    winding: *mut f64,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe { one(handle, xyz, winding, false, |s, p| s.winding_number(p)) }
}

/// Whether `xyz[0..3]` is inside (fast winding number above ½: robust on
/// open and non-manifold surfaces), into `*inside`.
///
/// # Safety
/// As for [`surface_distance`], `inside` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_is_inside(
    handle: *const SurfaceHandle,
    xyz: *const f64,
    inside: *mut bool,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe { one(handle, xyz, inside, false, |s, p| s.is_inside(p)) }
}

/// The unsigned distances of the `n` points at `xyz` (`3n` doubles) into
/// `distances` (`n` doubles), in parallel.
///
/// # Safety
/// `handle` is null or live; `xyz` null or readable for `3n` doubles;
/// `distances` null or writable for `n` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_distances(
    handle: *const SurfaceHandle,
    xyz: *const f64,
    n: usize,
    distances: *mut f64,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        many(handle, xyz, n, distances, true, |s, ps, out| {
            Ok(s.distances_into(ps, out)?)
        })
    }
}

/// The signed distances of the `n` points at `xyz` into `distances`, in
/// parallel.
///
/// # Safety
/// As for [`surface_distances`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_signed_distances(
    handle: *const SurfaceHandle,
    xyz: *const f64,
    n: usize,
    distances: *mut f64,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        many(handle, xyz, n, distances, true, |s, ps, out| {
            Ok(s.signed_distances_into(ps, &SignOptions::AUTO, out)?)
        })
    }
}

/// The closest points of the `n` points at `xyz` into `closest` (`3n`
/// doubles), and, for each that is not null, the facet indices into
/// `facets` (`n` values) and the distances into `distances` (`n` doubles),
/// in parallel.
///
/// # Safety
/// `handle` is null or live; `xyz` null or readable for `3n` doubles;
/// `closest` null or writable for `3n` doubles; `facets` and `distances`
/// null or writable for `n` values each. An output may overlap the points
/// (`closest == xyz` projects them in place).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_closest_points(
    handle: *const SurfaceHandle,
    xyz: *const f64,
    n: usize,
    closest: *mut f64,
    facets: *mut usize,
    distances: *mut f64,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        on_handle(handle, |h| {
            let ps = points(xyz, n, "the points")?;
            let out = Out::new(closest.cast::<DVec3>(), n, "the closest points")?;
            let facets = Out::optional(facets, n, "the facets")?;
            let distances = Out::optional(distances, n, "the distances")?;
            let s = h.read();
            check(&s, ps, true)?;
            let found: Vec<_> = s
                .closest_points(ps)
                .into_iter()
                .map(|c| c.expect("checked"))
                .collect();
            out.write(&found.iter().map(|c| c.point).collect::<Vec<_>>());
            if let Some(f) = facets {
                f.write(&found.iter().map(|c| c.facet).collect::<Vec<_>>());
            }
            if let Some(d) = distances {
                d.write(&found.iter().map(|c| c.distance).collect::<Vec<_>>());
            }
            Ok(())
        })
    }
}

/// The fast winding numbers of the `n` points at `xyz` into `windings`, in
/// parallel.
///
/// # Safety
/// As for [`surface_distances`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_winding_numbers(
    handle: *const SurfaceHandle,
    xyz: *const f64,
    n: usize,
    windings: *mut f64,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        many(handle, xyz, n, windings, false, |s, ps, out| {
            Ok(s.winding_numbers_into(ps, WindingAccuracy::FAST, out)?)
        })
    }
}

/// Whether each of the `n` points at `xyz` is inside, into `inside` (`n`
/// flags), in parallel.
///
/// # Safety
/// As for [`surface_distances`], `inside` writable for `n` flags.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_contains(
    handle: *const SurfaceHandle,
    xyz: *const f64,
    n: usize,
    inside: *mut bool,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        many(handle, xyz, n, inside, false, |s, ps, out| {
            Ok(s.contains_into(ps, out)?)
        })
    }
}
