//! The opaque handle: making, loading, saving, copying and freeing it, and
//! reading its last error.

use std::ffi::c_char;
use std::sync::{Mutex, PoisonError, RwLock, RwLockReadGuard, RwLockWriteGuard};

use surface::Surface;
use surface::core::StlFormat;

use crate::guard::{
    Failure, Out, SurfaceStatus, on_handle, path, points, slice, thread_error, triples, without_handle,
};
use crate::{SURFACE_ERROR_NULL_POINTER, SURFACE_OK};

/// Detect ASCII or binary from the file's content (loading only).
pub const SURFACE_FORMAT_GUESS: i32 = 0;
/// Binary STL.
pub const SURFACE_FORMAT_BINARY: i32 = 1;
/// ASCII STL.
pub const SURFACE_FORMAT_ASCII: i32 = 2;

/// A surface and its last error, behind an opaque pointer.
///
/// Queries take the surface shared and mutations take it exclusively, so
/// that one handle serves several threads; a mutation waits for the queries
/// in flight. The last error is the message of the handle's latest failed
/// call, whichever thread made it.
pub struct SurfaceHandle {
    /// The surface; a panic while it was held does not poison it for later
    /// calls, because every facade mutation assigns only once it succeeded.
    surface: RwLock<Surface>,
    /// The message of the latest failed call on this handle (empty before any).
    error: Mutex<String>,
}

impl SurfaceHandle {
    fn boxed(surface: Surface) -> *mut Self {
        Box::into_raw(Box::new(Self {
            surface: RwLock::new(surface),
            error: Mutex::new(String::new()),
        }))
    }

    /// The surface, shared with other queries.
    pub(crate) fn read(&self) -> RwLockReadGuard<'_, Surface> {
        self.surface.read().unwrap_or_else(PoisonError::into_inner)
    }

    /// The surface, alone.
    pub(crate) fn write(&self) -> RwLockWriteGuard<'_, Surface> {
        self.surface.write().unwrap_or_else(PoisonError::into_inner)
    }

    pub(crate) fn set_error(&self, message: String) {
        *self.error.lock().unwrap_or_else(PoisonError::into_inner) = message;
    }

    fn error(&self) -> String {
        self.error.lock().unwrap_or_else(PoisonError::into_inner).clone()
    }
}

/// The format a load asks for: `None` to detect it.
fn load_format(format: i32) -> Result<Option<StlFormat>, Failure> {
    match format {
        SURFACE_FORMAT_GUESS => Ok(None),
        SURFACE_FORMAT_BINARY => Ok(Some(StlFormat::Binary)),
        SURFACE_FORMAT_ASCII => Ok(Some(StlFormat::Ascii)),
        _ => Err(Failure::invalid(format!(
            "format {format} is none of SURFACE_FORMAT_GUESS (0), SURFACE_FORMAT_BINARY (1), SURFACE_FORMAT_ASCII (2)"
        ))),
    }
}

/// Loads the file at `file`, strictly, welded exactly.
///
/// # Safety
/// `file` is null or NUL-terminated.
unsafe fn load(file: *const c_char, format: i32) -> Result<Surface, Failure> {
    let format = load_format(format)?;
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    let file = unsafe { path(file) }?;
    Ok(match format {
        None => Surface::load_from_file(file)?,
        Some(format) => Surface::load_from_file_as(file, format)?,
    })
}

/// Makes a handle holding an empty surface (no facets) into `*out_handle`.
///
/// # Safety
/// `out_handle` is null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_new(out_handle: *mut *mut SurfaceHandle) -> SurfaceStatus {
    without_handle(|| {
        let slot = Out::new(out_handle, 1, "out_handle")?;
        let handle = SurfaceHandle::boxed(Surface::from_facets(&[])?);
        // SAFETY: `out_handle` is writable by this function's `# Safety` section.
        unsafe { slot.write(&[handle]) };
        Ok(())
    })
}

/// Loads an STL file into a new handle at `*out_handle`: `file` is a
/// NUL-terminated UTF-8 path, `format` one of `SURFACE_FORMAT_*`. Reading is
/// strict (a malformed file is refused with its line or byte named) and the
/// corners are welded exactly. On failure `*out_handle` is set to null and
/// [`surface_last_error`] with a null handle gives the message.
///
/// # Safety
/// `file` is null or NUL-terminated; `out_handle` is null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_new_from_file(
    file: *const c_char,
    format: i32,
    out_handle: *mut *mut SurfaceHandle,
) -> SurfaceStatus {
    without_handle(|| {
        let slot = Out::new(out_handle, 1, "out_handle")?;
        // SAFETY: `out_handle` is writable by this function's `# Safety` section.
        unsafe { slot.write(&[std::ptr::null_mut()]) };
        // SAFETY: `file` is null or NUL-terminated by this function's `# Safety` section.
        let handle = SurfaceHandle::boxed(unsafe { load(file, format) }?);
        // SAFETY: as for the first write.
        unsafe { slot.write(&[handle]) };
        Ok(())
    })
}

/// Makes a new handle at `*out_handle` from `vertex_count` positions
/// (`3 · vertex_count` doubles) and `facet_count` facets (`3 ·
/// facet_count` 0-based vertex indices), numbered as given (no welding).
/// Refused for an index out of range, a coordinate that is not finite or
/// beyond ±3.4e38; `*out_handle` is then null and [`surface_last_error`]
/// with a null handle gives the message.
///
/// # Safety
/// `positions` is null or readable for `3 · vertex_count` doubles, `facets`
/// null or readable for `3 · facet_count` values; `out_handle` is null or
/// writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_new_from_arrays(
    positions: *const f64,
    vertex_count: usize,
    facets: *const u32,
    facet_count: usize,
    out_handle: *mut *mut SurfaceHandle,
) -> SurfaceStatus {
    without_handle(|| {
        let slot = Out::new(out_handle, 1, "out_handle")?;
        // SAFETY: `out_handle` is writable by this function's `# Safety` section.
        unsafe { slot.write(&[std::ptr::null_mut()]) };
        // SAFETY: `positions` holds `3 · vertex_count` readable doubles by this
        // function's `# Safety` section.
        let positions = unsafe { points(positions, vertex_count, "positions") }?.to_vec();
        // SAFETY: `facets` holds `3 · facet_count` readable values by this
        // function's `# Safety` section.
        let flat = unsafe { slice(facets, triples(facet_count, "facets")?, "facets") }?;
        let facets = flat.chunks_exact(3).map(|f| [f[0], f[1], f[2]]).collect();
        let handle = SurfaceHandle::boxed(Surface::from_indexed(positions, facets)?);
        // SAFETY: as for the first write.
        unsafe { slot.write(&[handle]) };
        Ok(())
    })
}

/// Replaces the handle's surface by the file's (as
/// [`surface_new_from_file`]); on failure the surface is unchanged.
/// Vertices are numbered afresh: per-vertex data does not carry over.
///
/// # Safety
/// `handle` is null or live; `file` is null or NUL-terminated.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_load(
    handle: *mut SurfaceHandle,
    file: *const c_char,
    format: i32,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        on_handle(handle, |h| {
            let surface = load(file, format)?;
            *h.write() = surface;
            Ok(())
        })
    }
}

/// Saves the surface as STL, binary or ASCII (`SURFACE_FORMAT_BINARY` or
/// `SURFACE_FORMAT_ASCII`), atomically: on failure an existing file is
/// intact.
///
/// # Safety
/// `handle` is null or live; `file` is null or NUL-terminated.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_save(
    handle: *const SurfaceHandle,
    file: *const c_char,
    format: i32,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        on_handle(handle, |h| {
            let format = match load_format(format)? {
                Some(format) => format,
                None => {
                    return Err(Failure::invalid(
                        "a save needs SURFACE_FORMAT_BINARY or SURFACE_FORMAT_ASCII, not SURFACE_FORMAT_GUESS",
                    ));
                }
            };
            let file = path(file)?;
            h.read().save_into_file(file, format)?;
            Ok(())
        })
    }
}

/// Makes a new handle at `*out_handle` holding a copy of the surface, with
/// the same vertex numbering, facets and name; on failure `*out_handle` is
/// set to null.
///
/// # Safety
/// `handle` is null or live; `out_handle` is null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_clone(
    handle: *const SurfaceHandle,
    out_handle: *mut *mut SurfaceHandle,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        on_handle(handle, |h| {
            let slot = Out::new(out_handle, 1, "out_handle")?;
            slot.write(&[std::ptr::null_mut()]);
            let surface = h.read();
            let mut copy = Surface::from_indexed(surface.positions().to_vec(), surface.facets().to_vec())?;
            copy.set_name(surface.name());
            slot.write(&[SurfaceHandle::boxed(copy)]);
            Ok(())
        })
    }
}

/// Frees a handle made by this library; null is accepted and ignored.
///
/// # Safety
/// `handle` is null or live, and is not used again.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_free(handle: *mut SurfaceHandle) {
    if !handle.is_null() {
        // SAFETY: made by `Box::into_raw` in `SurfaceHandle::boxed`, freed once.
        drop(unsafe { Box::from_raw(handle) });
    }
}

/// Copies the last error's message, UTF-8 and NUL-terminated, into
/// `buffer` (`capacity` bytes, truncated at a character boundary to fit) and
/// its whole length in bytes, without the NUL, into `*length`. With a
/// handle, the message is the handle's latest failed call's; with a null
/// handle, the calling thread's latest failed call that had no handle: a
/// call given a null handle, or a failed [`surface_new`],
/// [`surface_new_from_file`], [`surface_new_from_arrays`] or
/// `surface_smooth_params_default`. Empty when there was none. `buffer` may be null when `capacity` is 0, and `length` may be null.
///
/// # Safety
/// `handle` is null or live; `buffer` is null or writable for `capacity`
/// bytes; `length` is null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_last_error(
    handle: *const SurfaceHandle,
    buffer: *mut c_char,
    capacity: usize,
    length: *mut usize,
) -> SurfaceStatus {
    // SAFETY: the caller passes null or a live handle.
    let message = match unsafe { handle.as_ref() } {
        Some(h) => h.error(),
        None => thread_error(),
    };
    // SAFETY: the caller passes null or a writable `usize`.
    if let Some(length) = unsafe { length.as_mut() } {
        *length = message.len();
    }
    if capacity == 0 {
        return SURFACE_OK;
    }
    if buffer.is_null() {
        return SURFACE_ERROR_NULL_POINTER;
    }
    let mut end = message.len().min(capacity - 1);
    while !message.is_char_boundary(end) {
        end -= 1;
    }
    // SAFETY: `buffer` holds `capacity > end` bytes by the caller's contract,
    // and does not overlap `message`, which this function owns.
    unsafe {
        std::ptr::copy_nonoverlapping(message.as_ptr().cast::<c_char>(), buffer, end);
        *buffer.add(end) = 0;
    }
    SURFACE_OK
}
