//! The boundary itself: status codes and their messages, the wrapper that
//! keeps panics on this side, and checked readings of the caller's pointers.

use std::any::Any;
use std::cell::RefCell;
use std::error::Error;
use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

use surface::SurfaceError;
use surface::glam::DVec3;
use surface::smooth::SmoothError;

use crate::handle::SurfaceHandle;
use crate::{
    SURFACE_ERROR_BAD_PARAMETERS, SURFACE_ERROR_DIVERGED, SURFACE_ERROR_EMPTY,
    SURFACE_ERROR_INVALID_ARGUMENT, SURFACE_ERROR_MESH, SURFACE_ERROR_NULL_POINTER, SURFACE_ERROR_OTHER,
    SURFACE_ERROR_PANIC, SURFACE_ERROR_READ, SURFACE_ERROR_WRITE, SURFACE_OK,
};

/// What every call but `surface_free` returns:
/// [`SURFACE_OK`] or one of the `SURFACE_ERROR_*` codes. An `int32_t` in C,
/// an `integer(c_int32_t)` in Fortran.
pub type SurfaceStatus = i32;

/// A failed call: its status code and its message.
#[derive(Debug)]
pub(crate) struct Failure {
    pub(crate) status: SurfaceStatus,
    pub(crate) message: String,
}

impl Failure {
    pub(crate) fn new(status: SurfaceStatus, message: impl Into<String>) -> Self {
        Self {
            status,
            message: message.into(),
        }
    }

    /// A pointer argument named `what` is null.
    pub(crate) fn null(what: &str) -> Self {
        Self::new(SURFACE_ERROR_NULL_POINTER, format!("{what} is a null pointer"))
    }

    /// An argument that is not usable.
    pub(crate) fn invalid(message: impl Into<String>) -> Self {
        Self::new(SURFACE_ERROR_INVALID_ARGUMENT, message)
    }
}

impl From<SurfaceError> for Failure {
    fn from(error: SurfaceError) -> Self {
        let status = match &error {
            SurfaceError::Read(_) => SURFACE_ERROR_READ,
            SurfaceError::Write(_) => SURFACE_ERROR_WRITE,
            SurfaceError::Mesh(_) | SurfaceError::OutOfRange { .. } => SURFACE_ERROR_MESH,
            SurfaceError::Smooth(SmoothError::EmptySurface) | SurfaceError::EmptySurface => {
                SURFACE_ERROR_EMPTY
            }
            SurfaceError::Smooth(_) => SURFACE_ERROR_BAD_PARAMETERS,
            SurfaceError::Diverged { .. } => SURFACE_ERROR_DIVERGED,
            SurfaceError::Sanitize(_)
            | SurfaceError::BadTransform { .. }
            | SurfaceError::LengthMismatch { .. }
            | SurfaceError::NonFinitePoint { .. } => SURFACE_ERROR_INVALID_ARGUMENT,
            _ => SURFACE_ERROR_OTHER,
        };
        Self::new(status, chain(&error))
    }
}

/// `error`'s message followed by each source's that it does not already
/// contain, joined by `: `.
fn chain(error: &dyn Error) -> String {
    let mut message = error.to_string();
    let mut source = error.source();
    while let Some(s) = source {
        let text = s.to_string();
        if !message.contains(&text) {
            message.push_str(": ");
            message.push_str(&text);
        }
        source = s.source();
    }
    message
}

thread_local! {
    /// The calling thread's last failure of a call that had no handle to
    /// keep its message in (a null handle, a failed `surface_new_from_file`).
    static THREAD_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

/// Keeps `message` as the calling thread's handle-less failure.
pub(crate) fn record_thread_error(message: String) {
    THREAD_ERROR.with(|e| *e.borrow_mut() = message);
}

/// The calling thread's last handle-less failure (empty when none).
pub(crate) fn thread_error() -> String {
    THREAD_ERROR.with(|e| e.borrow().clone())
}

/// The text of a caught panic's payload.
fn panic_message(payload: &(dyn Any + Send)) -> &str {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s
    } else {
        "no message"
    }
}

/// Runs `body`, turning a panic into a [`SURFACE_ERROR_PANIC`] failure.
pub(crate) fn guarded(body: impl FnOnce() -> Result<(), Failure>) -> Result<(), Failure> {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or_else(|payload| {
        Err(Failure::new(
            SURFACE_ERROR_PANIC,
            format!(
                "internal error, please report it: a panic was caught ({})",
                panic_message(payload.as_ref())
            ),
        ))
    })
}

/// Runs `body` on the handle behind `handle`, keeping a failure's message in
/// the handle (or in the thread, for a null handle).
///
/// # Safety
/// `handle` is null or a live handle from this library.
pub(crate) unsafe fn on_handle(
    handle: *const SurfaceHandle,
    body: impl FnOnce(&SurfaceHandle) -> Result<(), Failure>,
) -> SurfaceStatus {
    // SAFETY: the caller passes null or a live handle.
    let Some(h) = (unsafe { handle.as_ref() }) else {
        record_thread_error("the surface handle is a null pointer".to_string());
        return SURFACE_ERROR_NULL_POINTER;
    };
    match guarded(|| body(h)) {
        Ok(()) => SURFACE_OK,
        Err(failure) => {
            h.set_error(failure.message);
            failure.status
        }
    }
}

/// Runs `body`, which has no handle: a failure's message is the thread's.
pub(crate) fn without_handle(body: impl FnOnce() -> Result<(), Failure>) -> SurfaceStatus {
    match guarded(body) {
        Ok(()) => SURFACE_OK,
        Err(failure) => {
            record_thread_error(failure.message);
            failure.status
        }
    }
}

/// A caller's output: `len` values of `T` at `ptr`, written only by
/// [`Out::write`], a plain copy. No reference to the caller's memory is ever
/// made, so it may be uninitialised, and every call computes its results
/// into memory of its own, reading its inputs to the end, before it writes:
/// an output may overlap an input (a projection in place, say).
pub(crate) struct Out<T> {
    ptr: *mut T,
    len: usize,
}

impl<T: Copy> Out<T> {
    /// The output at `ptr`, refused when null (for `len > 0`) or larger than
    /// memory can be.
    pub(crate) fn new(ptr: *mut T, len: usize, what: &str) -> Result<Self, Failure> {
        fits::<T>(len, what)?;
        if ptr.is_null() && len > 0 {
            return Err(Failure::null(what));
        }
        Ok(Self { ptr, len })
    }

    /// As [`Out::new`], but `None` for a null `ptr`: an output the caller
    /// does not want.
    pub(crate) fn optional(ptr: *mut T, len: usize, what: &str) -> Result<Option<Self>, Failure> {
        if ptr.is_null() {
            Ok(None)
        } else {
            Self::new(ptr, len, what).map(Some)
        }
    }

    /// Copies `values` (exactly `len` of them) to the output.
    ///
    /// # Safety
    /// The `ptr` given to [`Out::new`] is valid for writes of `len` values of
    /// `T`: the calling `extern "C"` function's `# Safety` contract.
    pub(crate) unsafe fn write(&self, values: &[T]) {
        assert_eq!(values.len(), self.len, "one value per output slot");
        if self.len > 0 {
            // SAFETY: `ptr` is writable for `len` values by this function's
            // contract, and `values` is memory of this library's own, so the
            // two do not overlap.
            unsafe { std::ptr::copy_nonoverlapping(values.as_ptr(), self.ptr, self.len) };
        }
    }
}

/// Fails unless `len` values of `T` fit in the address space (at most
/// `isize::MAX` bytes, what a slice may span).
fn fits<T>(len: usize, what: &str) -> Result<(), Failure> {
    match len.checked_mul(size_of::<T>()) {
        Some(bytes) if bytes <= isize::MAX as usize => Ok(()),
        _ => Err(Failure::invalid(format!("{len} {what} do not fit in memory"))),
    }
}

/// The UTF-8 path behind the NUL-terminated `path`.
///
/// # Safety
/// `path` is null or a NUL-terminated string that lives for `'a`.
pub(crate) unsafe fn path<'a>(path: *const c_char) -> Result<&'a str, Failure> {
    if path.is_null() {
        return Err(Failure::null("the file name"));
    }
    // SAFETY: non-null, and NUL-terminated by the caller's contract.
    let bytes = unsafe { CStr::from_ptr(path) };
    bytes
        .to_str()
        .map_err(|e| Failure::invalid(format!("the file name is not UTF-8 (byte {})", e.valid_up_to())))
}

/// The `len` values at `data`; null is accepted for an empty array.
///
/// # Safety
/// `data` is null or valid for reads of `len` values of `T` for `'a`, and
/// not written while the slice is in use.
pub(crate) unsafe fn slice<'a, T>(data: *const T, len: usize, what: &str) -> Result<&'a [T], Failure> {
    if len == 0 {
        return Ok(&[]);
    }
    fits::<T>(len, what)?;
    if data.is_null() {
        return Err(Failure::null(what));
    }
    // SAFETY: non-null, at most `isize::MAX` bytes (checked above), and `len`
    // readable values by the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(data, len) })
}

/// `3 · n`, refused when it overflows.
pub(crate) fn triples(n: usize, what: &str) -> Result<usize, Failure> {
    n.checked_mul(3)
        .ok_or_else(|| Failure::invalid(format!("{n} {what} do not fit in memory")))
}

// `DVec3` is three `f64` with no padding, so `n` points stored as `3n`
// doubles are `n` `DVec3`s in place.
const _: () = assert!(size_of::<DVec3>() == 3 * size_of::<f64>() && align_of::<DVec3>() == align_of::<f64>());

/// The `n` points stored as `3n` doubles at `xyz`.
///
/// # Safety
/// `xyz` is null or valid for reads of `3n` doubles for `'a`, and not
/// written while the slice is in use.
pub(crate) unsafe fn points<'a>(xyz: *const f64, n: usize, what: &str) -> Result<&'a [DVec3], Failure> {
    triples(n, what)?;
    // SAFETY: `3n` readable doubles by the caller's contract; the assertion
    // above makes them `n` `DVec3`s of the same alignment.
    unsafe { slice(xyz.cast::<DVec3>(), n, what) }
}

/// The point stored as three doubles at `xyz`.
///
/// # Safety
/// `xyz` is null or valid for reads of three doubles.
pub(crate) unsafe fn point(xyz: *const f64) -> Result<DVec3, Failure> {
    // SAFETY: three readable doubles by the caller's contract.
    let p = unsafe { points(xyz, 1, "the point") }?[0];
    if p.is_finite() {
        Ok(p)
    } else {
        Err(Failure::invalid(format!(
            "the point ({}, {}, {}) is not finite",
            p.x, p.y, p.z
        )))
    }
}

/// The name of a status code, such as `"SURFACE_ERROR_READ"`, as a static
/// NUL-terminated string (never to be freed); `"SURFACE_ERROR_UNKNOWN"` for
/// a code this library does not return.
#[unsafe(no_mangle)]
pub extern "C" fn surface_status_name(status: SurfaceStatus) -> *const c_char {
    let name: &'static CStr = match status {
        SURFACE_OK => c"SURFACE_OK",
        SURFACE_ERROR_NULL_POINTER => c"SURFACE_ERROR_NULL_POINTER",
        SURFACE_ERROR_INVALID_ARGUMENT => c"SURFACE_ERROR_INVALID_ARGUMENT",
        SURFACE_ERROR_READ => c"SURFACE_ERROR_READ",
        SURFACE_ERROR_WRITE => c"SURFACE_ERROR_WRITE",
        SURFACE_ERROR_MESH => c"SURFACE_ERROR_MESH",
        SURFACE_ERROR_BAD_PARAMETERS => c"SURFACE_ERROR_BAD_PARAMETERS",
        SURFACE_ERROR_DIVERGED => c"SURFACE_ERROR_DIVERGED",
        SURFACE_ERROR_EMPTY => c"SURFACE_ERROR_EMPTY",
        SURFACE_ERROR_PANIC => c"SURFACE_ERROR_PANIC",
        SURFACE_ERROR_OTHER => c"SURFACE_ERROR_OTHER",
        _ => c"SURFACE_ERROR_UNKNOWN",
    };
    name.as_ptr()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_becomes_a_status_and_a_message() {
        let failure = guarded(|| panic!("boom at facet 7")).unwrap_err();
        assert_eq!(failure.status, SURFACE_ERROR_PANIC);
        assert!(failure.message.contains("boom at facet 7"), "{}", failure.message);
    }

    #[test]
    fn a_null_handle_is_refused_and_named_in_the_thread() {
        // SAFETY: `on_handle` accepts a null handle and refuses it unread.
        let status = unsafe { on_handle(std::ptr::null(), |_| Ok(())) };
        assert_eq!(status, SURFACE_ERROR_NULL_POINTER);
        assert_eq!(thread_error(), "the surface handle is a null pointer");
    }

    #[test]
    fn every_code_has_its_name() {
        for code in 0..=10 {
            // SAFETY: `surface_status_name` returns a static NUL-terminated string.
            let name = unsafe { CStr::from_ptr(surface_status_name(code)) }
                .to_str()
                .unwrap();
            assert!(
                name.starts_with("SURFACE_") && !name.ends_with("UNKNOWN"),
                "{code}: {name}"
            );
        }
        // SAFETY: `surface_status_name` returns a static NUL-terminated string.
        let unknown = unsafe { CStr::from_ptr(surface_status_name(-1)) };
        assert_eq!(unknown, c"SURFACE_ERROR_UNKNOWN");
    }
}
