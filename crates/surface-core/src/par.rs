//! Helpers for deterministic parallel loops, shared by the crates of the
//! workspace: [`DisjointWriter`], for scatters whose targets are disjoint,
//! and [`prefetch`], for loops whose reads are random.

use std::marker::PhantomData;
use std::mem::MaybeUninit;

/// A slice that several threads write at indices known to be disjoint.
///
/// Scatters whose targets form a permutation (each index written by exactly
/// one iteration) cannot be expressed with safe splits of a slice; this type
/// is the one place that shares a slice's pointer across threads for them.
/// It is `Copy`, so that each thread can hold its own.
///
/// # Safety
/// The contract of every write, on any thread and through any copy: no two
/// writes go to the same index while the writer (or a copy of it) lives.
/// The writes are then as safe as writes through `&mut` pieces of the slice.
/// [`DisjointWriter::write_unchecked`] also needs the index in bounds;
/// [`DisjointWriter::write`] checks that itself.
#[derive(Debug)]
pub struct DisjointWriter<'a, T> {
    ptr: *mut T,
    len: usize,
    _slice: PhantomData<&'a mut [T]>,
}

impl<T> Clone for DisjointWriter<'_, T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T> Copy for DisjointWriter<'_, T> {}

// SAFETY: writes go to disjoint indices (the `# Safety` contract of the
// type), so sharing the pointer across threads is as safe as sending
// `&mut [T]` pieces.
unsafe impl<T: Send> Sync for DisjointWriter<'_, T> {}

// SAFETY: as for `Sync`: a copy moved to another thread writes indices that
// no other copy writes (the `# Safety` contract of the type).
unsafe impl<T: Send> Send for DisjointWriter<'_, T> {}

impl<'a, T> DisjointWriter<'a, T> {
    /// A writer into uninitialised memory (for example a vector's spare
    /// capacity), whose every element the writes are meant to initialise.
    #[must_use]
    pub fn new(slice: &'a mut [MaybeUninit<T>]) -> Self {
        Self {
            ptr: slice.as_mut_ptr().cast(),
            len: slice.len(),
            _slice: PhantomData,
        }
    }

    /// The number of elements.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there is no element.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Writes `value` at `index` (without dropping what was there).
    ///
    /// # Safety
    /// The contract of the type: no other write, on any thread, goes to the
    /// same `index` while the writer lives.
    ///
    /// # Panics
    /// If `index` is out of bounds.
    pub unsafe fn write(&self, index: usize, value: T) {
        assert!(index < self.len, "index {index} out of bounds {}", self.len);
        // SAFETY: in bounds (just checked), and exclusive by the caller's
        // promise (the `# Safety` contract of the type).
        unsafe { self.ptr.add(index).write(value) }
    }

    /// [`DisjointWriter::write`] without the bounds check, for inner loops.
    ///
    /// # Safety
    /// `index < self.len()`, and the contract of the type.
    #[inline(always)]
    pub unsafe fn write_unchecked(&self, index: usize, value: T) {
        debug_assert!(index < self.len, "index {index} out of bounds {}", self.len);
        // SAFETY: in bounds and exclusive, the caller's promise.
        unsafe { self.ptr.add(index).write(value) }
    }
}

impl<'a, T: Copy> DisjointWriter<'a, T> {
    /// A writer over initialised elements, which the writes overwrite
    /// (`Copy`, so nothing is lost by not dropping them).
    #[must_use]
    pub fn over(slice: &'a mut [T]) -> Self {
        Self {
            ptr: slice.as_mut_ptr(),
            len: slice.len(),
            _slice: PhantomData,
        }
    }
}

/// Asks the cache for the line holding `x`: a hint that has no effect but on
/// speed, for loops that read memory in an order the hardware cannot guess.
#[inline(always)]
pub fn prefetch<T>(x: &T) {
    // SAFETY: SSE is part of the x86_64 baseline, and a prefetch neither
    // reads nor writes memory as far as the program can tell.
    #[cfg(target_arch = "x86_64")]
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(std::ptr::from_ref(x).cast());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = x;
}

#[cfg(test)]
mod tests {
    use rayon::prelude::*;

    use super::*;

    #[test]
    fn threads_fill_a_permutation_of_the_indices() {
        let n = 10_000;
        let mut out: Vec<u32> = Vec::with_capacity(n);
        let w = DisjointWriter::new(&mut out.spare_capacity_mut()[..n]);
        (0..n).into_par_iter().for_each(|i| {
            // SAFETY: `(7 i) mod n` is a permutation (7 and n coprime), so
            // each index is written once (the `# Safety` contract).
            unsafe { w.write(7 * i % n, i as u32) };
        });
        // SAFETY: every index of 0..n was written once above.
        unsafe { out.set_len(n) };
        assert!(out.iter().enumerate().all(|(k, &i)| 7 * i as usize % n == k));
        let mut over = vec![0u8; 4];
        let w = DisjointWriter::over(&mut over);
        // SAFETY: one thread, distinct indices in bounds (the `# Safety` contract).
        unsafe {
            w.write(1, 5);
            w.write_unchecked(3, 9);
        }
        assert_eq!(over, [0, 5, 0, 9]);
    }
}
