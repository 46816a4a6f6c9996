//! A 4-ary max-heap: the same order of pops as `std::collections::BinaryHeap`
//! for totally ordered items, with half the depth, so a pop touches half as
//! many cache lines of a large heap (most of a decimation's time went to
//! `BinaryHeap::pop` sifting through stale entries).

/// A max-heap with four children per node.
#[derive(Clone, Debug, Default)]
pub(crate) struct QuadHeap<T> {
    /// The heap array: the children of node `i` are `4i + 1 ..= 4i + 4`,
    /// none greater than `i`.
    items: Vec<T>,
}

impl<T: Ord + Copy> QuadHeap<T> {
    /// A heap of `items`, arranged in linear time.
    pub(crate) fn from_vec(items: Vec<T>) -> Self {
        let mut heap = Self { items };
        for i in (0..heap.items.len().div_ceil(4)).rev() {
            heap.sift_down(i);
        }
        heap
    }

    /// Adds `item`.
    pub(crate) fn push(&mut self, item: T) {
        self.items.push(item);
        let mut i = self.items.len() - 1;
        while i > 0 {
            let parent = (i - 1) / 4;
            if self.items[parent] >= item {
                break;
            }
            self.items[i] = self.items[parent];
            i = parent;
        }
        self.items[i] = item;
    }

    /// Removes and returns the greatest item.
    pub(crate) fn pop(&mut self) -> Option<T> {
        let last = self.items.pop()?;
        if self.items.is_empty() {
            return Some(last);
        }
        let top = self.items[0];
        self.items[0] = last;
        self.sift_down(0);
        Some(top)
    }

    /// Moves the item at `i` down until no child is greater.
    fn sift_down(&mut self, mut i: usize) {
        let n = self.items.len();
        let item = self.items[i];
        loop {
            let first = 4 * i + 1;
            if first >= n {
                break;
            }
            let mut best = first;
            for c in first + 1..(first + 4).min(n) {
                if self.items[c] > self.items[best] {
                    best = c;
                }
            }
            if self.items[best] <= item {
                break;
            }
            self.items[i] = self.items[best];
            i = best;
        }
        self.items[i] = item;
    }

    /// Checks the heap order documented on `items`.
    #[cfg(test)]
    pub(crate) fn validate(&self) -> Result<(), String> {
        for i in 1..self.items.len() {
            if self.items[i] > self.items[(i - 1) / 4] {
                return Err(format!("item {i} is greater than its parent"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BinaryHeap;

    use super::QuadHeap;

    /// A small deterministic generator (xorshift), enough for shuffles.
    fn numbers(seed: u64, n: usize) -> Vec<u32> {
        let mut x = seed;
        (0..n)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x % 1000) as u32
            })
            .collect()
    }

    #[test]
    fn pops_in_the_order_of_the_standard_binary_heap() {
        for seed in 1..20 {
            let start = numbers(seed, 300);
            let mut ours = QuadHeap::from_vec(start.clone());
            let mut reference: BinaryHeap<u32> = start.into_iter().collect();
            ours.validate().unwrap();
            for (step, x) in numbers(seed + 100, 600).into_iter().enumerate() {
                if step % 3 == 0 {
                    ours.push(x);
                    reference.push(x);
                } else {
                    assert_eq!(ours.pop(), reference.pop());
                }
                ours.validate().unwrap();
            }
            while let Some(x) = reference.pop() {
                assert_eq!(ours.pop(), Some(x));
            }
            assert_eq!(ours.pop(), None);
        }
    }
}
