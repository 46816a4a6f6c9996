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

    /// Pushes `items[..count]` (`count ≤ M`), without a branch on `count`
    /// when in place: all `M` items are written and `count` of them kept.
    /// More than the capacity asked for panics when in place.
    #[inline(always)]
    pub(crate) fn push_first<const M: usize>(&mut self, items: [T; M], count: usize) {
        debug_assert!(count <= M);
        match &mut self.heap {
            Some(all) => all.extend_from_slice(&items[..count]),
            None => {
                match self.inline.get_mut(self.len..self.len + M) {
                    Some(room) => {
                        for (slot, item) in room.iter_mut().zip(items) {
                            slot.write(item);
                        }
                    }
                    None => {
                        for (slot, item) in self.inline[self.len..self.len + count].iter_mut().zip(items) {
                            slot.write(item);
                        }
                    }
                }
                self.len += count;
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
                s.push_first([v], 1);
            }
            let popped: Vec<u32> = std::iter::from_fn(|| s.pop()).collect();
            assert_eq!(popped, (0..capacity as u32).rev().collect::<Vec<_>>());
        }
    }

    #[test]
    fn push_first_keeps_only_the_first_items() {
        for capacity in [5, 10] {
            let mut s: Stack<u32, 6> = Stack::with_capacity(capacity);
            s.push_first([1, 2, 3], 2);
            s.push_first([4, 5, 6], 0);
            s.push_first([7, 8, 9], 3);
            // Room for fewer than three more in place: only `count` written.
            s.push_first([10, 11, 12], 1);
            let popped: Vec<u32> = std::iter::from_fn(|| s.pop()).collect();
            assert_eq!(popped, [10, 9, 8, 7, 2, 1]);
        }
    }
}
