//! [`Csr`]: compressed sparse rows, the layout of every one-to-many map here
//! (vertex → facets, vertex → neighbours, edge → half-edges).

use rayon::prelude::*;

use crate::par::DisjointWriter;

/// Rows of `u32` stored back to back: row `i` is `values[offsets[i]..offsets[i + 1]]`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Csr {
    /// Row starts; `offsets.len() == rows + 1`, `offsets[0] == 0`, non-decreasing,
    /// and the last entry equals `values.len()`.
    offsets: Vec<u32>,
    /// The concatenated rows.
    values: Vec<u32>,
}

impl Csr {
    /// Builds from parts; `None` if the offsets do not describe `values`.
    #[must_use]
    pub fn try_from_parts(offsets: Vec<u32>, values: Vec<u32>) -> Option<Self> {
        let csr = Self { offsets, values };
        csr.validate().ok().map(|()| csr)
    }

    /// Builds rows by counting: `row_of(item)` gives each item's row (or
    /// `None` to leave it out), items are visited in order `0..items` and kept
    /// in that order within each row, whose entry is `value_of(item)`. A
    /// stable counting sort, in parallel, the same for any thread count.
    ///
    /// ```
    /// use surface_core::Csr;
    ///
    /// // Items 0..6 by their remainder mod 3, item 4 left out.
    /// let rows = Csr::from_counting(3, 6, |i| (i != 4).then_some((i % 3) as u32), |i| i as u32);
    /// assert_eq!((rows.row(0), rows.row(1), rows.row(2)), (&[0, 3][..], &[1][..], &[2, 5][..]));
    /// ```
    ///
    /// # Panics
    /// If `row_of` gives a row `>= rows`.
    pub fn from_counting(
        rows: usize,
        items: usize,
        row_of: impl Fn(usize) -> Option<u32> + Sync,
        value_of: impl Fn(usize) -> u32 + Sync,
    ) -> Self {
        let (offsets, values) = counting_sort(rows, items, row_of, value_of);
        let csr = Self { offsets, values };
        debug_assert!(csr.validate().is_ok());
        csr
    }

    /// Splits into row starts and values.
    #[must_use]
    pub fn into_parts(self) -> (Vec<u32>, Vec<u32>) {
        (self.offsets, self.values)
    }

    /// The number of rows.
    #[must_use]
    #[inline]
    pub fn rows(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Row `i`.
    ///
    /// # Panics
    /// Panics when `i >= self.rows()`.
    #[must_use]
    #[inline]
    pub fn row(&self, i: usize) -> &[u32] {
        &self.values[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }

    /// The length of row `i`.
    #[must_use]
    #[inline]
    pub fn row_len(&self, i: usize) -> usize {
        (self.offsets[i + 1] - self.offsets[i]) as usize
    }

    /// The row starts (`rows() + 1` entries).
    #[must_use]
    pub fn offsets(&self) -> &[u32] {
        &self.offsets
    }

    /// All rows concatenated.
    #[must_use]
    #[inline]
    pub fn values(&self) -> &[u32] {
        &self.values
    }

    /// Iterates over the rows.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = &[u32]> + '_ {
        (0..self.rows()).map(move |i| self.row(i))
    }

    /// Checks the invariants documented on the fields.
    ///
    /// # Errors
    /// A message naming the first broken invariant.
    pub fn validate(&self) -> Result<(), String> {
        match self.offsets.first() {
            Some(0) => {}
            _ => return Err("offsets must start with 0".into()),
        }
        if let Some(i) = self.offsets.windows(2).position(|w| w[0] > w[1]) {
            return Err(format!("offsets decrease at row {i}"));
        }
        if *self.offsets.last().unwrap_or(&0) as usize != self.values.len() {
            return Err("last offset must equal the number of values".into());
        }
        Ok(())
    }
}

/// A stable counting sort of `0..items` by row, in parallel: each thread
/// counts and scatters one contiguous block of items. A stable sort has one
/// result, so the output does not depend on the number of blocks.
pub(crate) fn counting_sort<T: Send + Copy + Default>(
    rows: usize,
    items: usize,
    row_of: impl Fn(usize) -> Option<u32> + Sync,
    value_of: impl Fn(usize) -> T + Sync,
) -> (Vec<u32>, Vec<T>) {
    let blocks = rayon::current_num_threads()
        .clamp(1, 8)
        .min(items.div_ceil(1 << 15).max(1));
    let block = items.div_ceil(blocks).max(1);
    let range = |k: usize| (k * block).min(items)..((k + 1) * block).min(items);
    let mut counts: Vec<Vec<u32>> = (0..blocks)
        .into_par_iter()
        .map(|k| {
            let mut c = vec![0u32; rows];
            for i in range(k) {
                if let Some(r) = row_of(i) {
                    c[r as usize] += 1;
                }
            }
            c
        })
        .collect();
    let mut offsets = vec![0u32; rows + 1];
    let mut running = 0u32;
    for r in 0..rows {
        offsets[r] = running;
        for c in &mut counts {
            let here = c[r];
            c[r] = running;
            running += here;
        }
    }
    offsets[rows] = running;
    let total = running as usize;
    let mut values: Vec<T> = Vec::with_capacity(total);
    {
        let writer = DisjointWriter::new(&mut values.spare_capacity_mut()[..total]);
        counts.into_par_iter().enumerate().for_each(|(k, mut cursor)| {
            for i in range(k) {
                if let Some(r) = row_of(i) {
                    let slot = &mut cursor[r as usize];
                    // SAFETY: the writer's `# Safety` contract (disjoint
                    // indices): block k owns slots cursor[r].. of its runs,
                    // and the runs of all blocks and rows tile 0..total.
                    unsafe { writer.write(*slot as usize, value_of(i)) };
                    *slot += 1;
                }
            }
        });
    }
    // SAFETY: every slot of 0..total was written exactly once above.
    unsafe { values.set_len(total) };
    (offsets, values)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counting_keeps_item_order_within_rows() {
        let rows_of = [2u32, 0, 2, 1, 0];
        let csr = Csr::from_counting(4, 5, |i| Some(rows_of[i]), |i| i as u32 * 10);
        assert_eq!(csr.row(0), &[10, 40]);
        assert_eq!(csr.row(1), &[30]);
        assert_eq!(csr.row(2), &[0, 20]);
        assert_eq!(csr.row(3), &[] as &[u32]);
        assert!(Csr::try_from_parts(vec![0, 2, 1], vec![1]).is_none());
    }
}
