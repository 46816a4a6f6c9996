//! Small helpers for deterministic parallel loops.

/// A slice that several threads write at indices known to be disjoint.
///
/// The only unsafe code of the crate: scatters whose targets form a
/// permutation (each index written by exactly one iteration) cannot be
/// expressed with safe splits of a slice.
pub(crate) struct DisjointWriter<'a, T> {
    ptr: *mut T,
    len: usize,
    _slice: std::marker::PhantomData<&'a mut [T]>,
}

// SAFETY: writes go to disjoint indices (the contract of `write`), so sharing
// the pointer across threads is as safe as sending `&mut [T]` pieces.
unsafe impl<T: Send> Sync for DisjointWriter<'_, T> {}

impl<'a, T> DisjointWriter<'a, T> {
    pub(crate) fn new(slice: &'a mut [std::mem::MaybeUninit<T>]) -> Self {
        Self {
            ptr: slice.as_mut_ptr().cast(),
            len: slice.len(),
            _slice: std::marker::PhantomData,
        }
    }

    /// Writes `value` at `index`.
    ///
    /// # Safety
    /// No other call, on any thread, writes the same `index` while the writer lives.
    pub(crate) unsafe fn write(&self, index: usize, value: T) {
        assert!(index < self.len, "index {index} out of bounds {}", self.len);
        // SAFETY: in bounds (checked), and exclusive by the caller's contract.
        unsafe { self.ptr.add(index).write(value) }
    }
}

/// An initialised slice that several threads overwrite at disjoint indices.
pub(crate) struct DisjointSlice<'a, T> {
    ptr: *mut T,
    len: usize,
    _slice: std::marker::PhantomData<&'a mut [T]>,
}

// SAFETY: as for `DisjointWriter`.
unsafe impl<T: Send> Sync for DisjointSlice<'_, T> {}

impl<'a, T: Copy> DisjointSlice<'a, T> {
    pub(crate) fn new(slice: &'a mut [T]) -> Self {
        Self {
            ptr: slice.as_mut_ptr(),
            len: slice.len(),
            _slice: std::marker::PhantomData,
        }
    }

    /// Overwrites `index` with `value`.
    ///
    /// # Safety
    /// No other call, on any thread, writes the same `index` while the slice lives.
    pub(crate) unsafe fn write(&self, index: usize, value: T) {
        assert!(index < self.len, "index {index} out of bounds {}", self.len);
        // SAFETY: in bounds (checked), and exclusive by the caller's contract.
        unsafe { self.ptr.add(index).write(value) }
    }
}
