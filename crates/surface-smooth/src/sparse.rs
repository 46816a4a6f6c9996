//! [`SparseMatrix`]: the crate's own compressed sparse column matrix, so that
//! the public API names no solver's type (the implicit solve still factors
//! with faer inside; the cargo feature `faer` adds a conversion for callers
//! who want one).

/// A sparse `rows × cols` matrix of `f64` in compressed sparse column form
/// (CSC): the stored entries of column `j` are at
/// `col_offsets[j] .. col_offsets[j + 1]` of `row_indices` and `values`.
///
/// Invariants, checked by [`SparseMatrix::validate`] and by every
/// constructor: `col_offsets` has `cols + 1` entries, starts at 0, never
/// decreases and ends at the number of stored entries; `row_indices` and
/// `values` have one entry per stored entry; within a column the row indices
/// are strictly increasing (sorted, no duplicates) and below `rows`; the
/// values are finite. A stored entry may be zero (a sum that cancelled).
///
/// ```
/// use surface_smooth::SparseMatrix;
///
/// // [[2, 0], [1, 3]]
/// let m = SparseMatrix::try_from_csc(2, 2, vec![0, 2, 3], vec![0, 1, 1], vec![2.0, 1.0, 3.0])?;
/// assert_eq!(m.get(1, 0), Some(1.0));
/// assert_eq!(m.get(0, 1), None);
/// assert_eq!(m.mul_vec(&[1.0, 1.0]), vec![2.0, 4.0]);
/// # Ok::<(), String>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SparseMatrix {
    rows: usize,
    cols: usize,
    /// Where each column starts in `row_indices` and `values`, then their length.
    col_offsets: Vec<usize>,
    /// The row of each stored entry, strictly increasing within a column.
    row_indices: Vec<usize>,
    /// The value of each stored entry, finite.
    values: Vec<f64>,
}

impl SparseMatrix {
    /// The matrix of the given CSC arrays.
    ///
    /// # Errors
    /// The first invariant of the type that the arrays break.
    pub fn try_from_csc(
        rows: usize,
        cols: usize,
        col_offsets: Vec<usize>,
        row_indices: Vec<usize>,
        values: Vec<f64>,
    ) -> Result<Self, String> {
        let m = Self {
            rows,
            cols,
            col_offsets,
            row_indices,
            values,
        };
        m.validate()?;
        Ok(m)
    }

    /// The number of rows.
    #[must_use]
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The number of columns.
    #[must_use]
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// The number of stored entries.
    #[must_use]
    pub fn nnz(&self) -> usize {
        self.values.len()
    }

    /// Where each column starts in [`row_indices`](Self::row_indices) and
    /// [`values`](Self::values), then the number of stored entries.
    #[must_use]
    pub fn col_offsets(&self) -> &[usize] {
        &self.col_offsets
    }

    /// The row of each stored entry, column after column.
    #[must_use]
    pub fn row_indices(&self) -> &[usize] {
        &self.row_indices
    }

    /// The value of each stored entry, column after column.
    #[must_use]
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The stored entries of column `j` as `(row, value)`, rows ascending.
    ///
    /// # Panics
    /// If `j ≥ cols`.
    pub fn column(&self, j: usize) -> impl ExactSizeIterator<Item = (usize, f64)> + '_ {
        assert!(j < self.cols, "column {j} of a matrix of {} columns", self.cols);
        let range = self.col_offsets[j]..self.col_offsets[j + 1];
        self.row_indices[range.clone()]
            .iter()
            .copied()
            .zip(self.values[range].iter().copied())
    }

    /// Every stored entry as `(row, column, value)`, column after column.
    pub fn iter(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        (0..self.cols).flat_map(move |j| self.column(j).map(move |(i, v)| (i, j, v)))
    }

    /// The stored entry at row `i`, column `j`; `None` where nothing is
    /// stored (the entry is zero) or `(i, j)` is outside the matrix.
    #[must_use]
    pub fn get(&self, i: usize, j: usize) -> Option<f64> {
        if i >= self.rows || j >= self.cols {
            return None;
        }
        let range = self.col_offsets[j]..self.col_offsets[j + 1];
        let rows = &self.row_indices[range.clone()];
        rows.binary_search(&i).ok().map(|k| self.values[range.start + k])
    }

    /// `A · x`, summed column after column.
    ///
    /// # Panics
    /// If `x` does not have one entry per column.
    #[must_use]
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        assert_eq!(x.len(), self.cols, "one entry of x per column");
        let mut y = vec![0.0; self.rows];
        for (j, &xj) in x.iter().enumerate() {
            for (i, v) in self.column(j) {
                y[i] += v * xj;
            }
        }
        y
    }

    /// Checks the invariants documented on the type.
    ///
    /// # Errors
    /// A message naming the first one broken.
    pub fn validate(&self) -> Result<(), String> {
        let offsets = &self.col_offsets;
        if offsets.len() != self.cols + 1 {
            return Err(format!(
                "{} column offsets for {} columns (expected one more)",
                offsets.len(),
                self.cols
            ));
        }
        if offsets[0] != 0 {
            return Err(format!("the first column offset is {}, not 0", offsets[0]));
        }
        if let Some(j) = offsets.windows(2).position(|w| w[0] > w[1]) {
            return Err(format!("column offsets decrease at column {j}"));
        }
        let nnz = offsets[self.cols];
        if self.row_indices.len() != nnz || self.values.len() != nnz {
            return Err(format!(
                "the offsets end at {nnz} entries, with {} row indices and {} values",
                self.row_indices.len(),
                self.values.len()
            ));
        }
        for j in 0..self.cols {
            let rows = &self.row_indices[offsets[j]..offsets[j + 1]];
            if rows.windows(2).any(|w| w[0] >= w[1]) {
                return Err(format!(
                    "the row indices of column {j} are not strictly increasing"
                ));
            }
            if let Some(&i) = rows.last().filter(|&&i| i >= self.rows) {
                return Err(format!("column {j} has row {i} of {} rows", self.rows));
            }
        }
        if let Some(k) = self.values.iter().position(|v| !v.is_finite()) {
            return Err(format!("stored entry {k} is {}", self.values[k]));
        }
        Ok(())
    }

    /// Takes over a faer matrix assembled by this crate (its column
    /// structure sorted, as faer's triplet assembly leaves it).
    pub(crate) fn from_faer(m: faer::sparse::SparseColMat<usize, f64>) -> Self {
        let (symbolic, values) = m.into_parts();
        let (rows, cols, col_ptr, col_nnz, row_idx) = symbolic.into_parts();
        let built = match col_nnz {
            None => Self {
                rows,
                cols,
                col_offsets: col_ptr,
                row_indices: row_idx,
                values,
            },
            // Columns with room to spare: keep their first `col_nnz[j]` entries.
            Some(counts) => {
                let mut col_offsets = Vec::with_capacity(cols + 1);
                col_offsets.push(0);
                let (mut row_indices, mut kept) = (Vec::new(), Vec::new());
                for (j, &count) in counts.iter().enumerate() {
                    let range = col_ptr[j]..col_ptr[j] + count;
                    row_indices.extend_from_slice(&row_idx[range.clone()]);
                    kept.extend_from_slice(&values[range]);
                    col_offsets.push(row_indices.len());
                }
                Self {
                    rows,
                    cols,
                    col_offsets,
                    row_indices,
                    values: kept,
                }
            }
        };
        debug_assert_eq!(built.validate(), Ok(()));
        built
    }
}

/// The same matrix as faer's, for callers of faer's solvers (with the cargo
/// feature `faer`).
#[cfg(feature = "faer")]
impl From<&SparseMatrix> for faer::sparse::SparseColMat<usize, f64> {
    fn from(m: &SparseMatrix) -> Self {
        let symbolic = faer::sparse::SymbolicSparseColMat::new_checked(
            m.rows,
            m.cols,
            m.col_offsets.clone(),
            None,
            m.row_indices.clone(),
        );
        Self::new(symbolic, m.values.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `[[2, 0, 0], [1, 3, 0]]`: two rows, an empty last column.
    fn small() -> SparseMatrix {
        SparseMatrix::try_from_csc(2, 3, vec![0, 2, 3, 3], vec![0, 1, 1], vec![2.0, 1.0, 3.0]).unwrap()
    }

    #[test]
    fn entries_read_back_as_stored() {
        let m = small();
        assert_eq!((m.rows(), m.cols(), m.nnz()), (2, 3, 3));
        assert_eq!(m.get(0, 0), Some(2.0));
        assert_eq!(m.get(1, 0), Some(1.0));
        assert_eq!(m.get(1, 1), Some(3.0));
        assert_eq!(m.get(0, 1), None);
        assert_eq!(m.get(0, 2), None);
        assert_eq!(m.get(2, 0), None, "outside");
        assert_eq!(m.get(0, 3), None, "outside");
        assert_eq!(m.column(0).collect::<Vec<_>>(), vec![(0, 2.0), (1, 1.0)]);
        assert_eq!(m.column(2).len(), 0);
        assert_eq!(
            m.iter().collect::<Vec<_>>(),
            vec![(0, 0, 2.0), (1, 0, 1.0), (1, 1, 3.0)]
        );
        assert_eq!(m.mul_vec(&[1.0, 10.0, 100.0]), vec![2.0, 31.0]);
    }

    #[test]
    fn broken_arrays_are_refused() {
        let bad = [
            (vec![0, 2, 3], vec![0, 1, 1], vec![2.0, 1.0, 3.0]),
            (vec![1, 2, 3, 3], vec![0, 1, 1], vec![2.0, 1.0, 3.0]),
            (vec![0, 2, 1, 3], vec![0, 1, 1], vec![2.0, 1.0, 3.0]),
            (vec![0, 2, 3, 4], vec![0, 1, 1], vec![2.0, 1.0, 3.0]),
            (vec![0, 2, 3, 3], vec![0, 1, 1], vec![2.0, 1.0]),
            (vec![0, 2, 3, 3], vec![1, 0, 1], vec![2.0, 1.0, 3.0]),
            (vec![0, 2, 3, 3], vec![1, 1, 1], vec![2.0, 1.0, 3.0]),
            (vec![0, 2, 3, 3], vec![0, 2, 1], vec![2.0, 1.0, 3.0]),
            (vec![0, 2, 3, 3], vec![0, 1, 1], vec![2.0, f64::NAN, 3.0]),
            (vec![0, 2, 3, 3], vec![0, 1, 1], vec![2.0, 1.0, f64::INFINITY]),
        ];
        for (offsets, rows, values) in bad {
            let case = format!("{offsets:?} {rows:?} {values:?}");
            assert!(
                SparseMatrix::try_from_csc(2, 3, offsets, rows, values).is_err(),
                "{case}"
            );
        }
    }

    #[test]
    fn faer_matrices_come_over_entry_for_entry() {
        use faer::sparse::{SparseColMat, Triplet};
        // Duplicates are summed, and the columns come out sorted.
        let triplets = [
            Triplet::new(2, 1, 1.0),
            Triplet::new(0, 1, 2.0),
            Triplet::new(2, 1, 0.5),
            Triplet::new(1, 0, -1.0),
        ];
        let f = SparseColMat::<usize, f64>::try_new_from_triplets(3, 3, &triplets).unwrap();
        let m = SparseMatrix::from_faer(f);
        assert_eq!(m.validate(), Ok(()));
        assert_eq!(
            m.iter().collect::<Vec<_>>(),
            vec![(1, 0, -1.0), (0, 1, 2.0), (2, 1, 1.5)]
        );
    }

    #[cfg(feature = "faer")]
    #[test]
    fn the_faer_conversion_keeps_every_entry() {
        let m = small();
        let f = faer::sparse::SparseColMat::<usize, f64>::from(&m);
        let back = SparseMatrix::from_faer(f);
        assert_eq!(back, m);
    }
}
