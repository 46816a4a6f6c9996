//! [`Stack`]: a traversal stack kept in a fixed-size array on the call stack,
//! so that a query allocates nothing, with a vector for the rare tree too deep
//! for it.

use std::mem::MaybeUninit;

/// A stack of at most `N` entries in place, or of any number on the heap
/// when built for more. The array is not initialised up front: a query
/// writes only the few entries it pushes.
pub(crate) struct Stack<T: Copy, const N: usize> {
    /// `inline[..len]` have been written by `push` (while `heap` is `None`).
    inline: [MaybeUninit<T>; N],
    /// The number of entries in `inline`.
    len: usize,
    /// The entries, when more than `N` may be pushed.
    heap: Option<Vec<T>>,
}

impl<T: Copy, const N: usize> Stack<T, N> {
    /// A stack for up to `capacity` entries: in place when `capacity ≤ N`.
    #[inline(always)]
    pub(crate) fn with_capacity(capacity: usize) -> Self {
        Self {
            inline: [const { MaybeUninit::uninit() }; N],
            len: 0,
            heap: (capacity > N).then(|| Vec::with_capacity(capacity)),
        }
    }

    /// Pushes `v`; more than the capacity asked for panics when in place.
    #[inline(always)]
    pub(crate) fn push(&mut self, v: T) {
        match &mut self.heap {
            Some(items) => items.push(v),
            None => {
                self.inline[self.len].write(v);
                self.len += 1;
            }
        }
    }

    /// Pops the last entry pushed.
    #[inline(always)]
    pub(crate) fn pop(&mut self) -> Option<T> {
        match &mut self.heap {
            Some(items) => items.pop(),
            None if self.len == 0 => None,
            None => {
                self.len -= 1;
                // SAFETY: `inline[..len]` have been written (the invariant on
                // the field, kept by `push`; the fields are private).
                Some(unsafe { self.inline[self.len].assume_init() })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Stack;

    #[test]
    fn in_place_and_on_the_heap_pop_in_reverse_order() {
        for capacity in [3, 10] {
            let mut s: Stack<u32, 4> = Stack::with_capacity(capacity);
            assert!(s.heap.is_some() == (capacity > 4));
            for v in 0..capacity as u32 {
                s.push(v);
            }
            let popped: Vec<u32> = std::iter::from_fn(|| s.pop()).collect();
            assert_eq!(popped, (0..capacity as u32).rev().collect::<Vec<_>>());
        }
    }
}
