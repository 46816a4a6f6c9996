//! The errors of building and querying.

/// Why a tree could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BuildError {
    /// A coordinate is beyond the `f32` range that the tree's boxes use.
    #[error("vertex {vertex}: a coordinate is beyond ±3.4e38, the range of the tree's f32 boxes")]
    OutOfF32Range {
        /// 0-based vertex index.
        vertex: usize,
    },
    /// A tree was paired with a mesh it was not built from.
    #[error("the tree has {tree} facets but the mesh has {mesh}: it was built from another mesh")]
    OtherMesh {
        /// Facets in the tree.
        tree: usize,
        /// Facets in the mesh.
        mesh: usize,
    },
}

/// Why a query could not run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum QueryError {
    /// A batch's output slice is not as long as its input.
    #[error("{points} points but room for {out} results")]
    LengthMismatch {
        /// Number of query points.
        points: usize,
        /// Length of the output slice.
        out: usize,
    },
    /// The winding-number accuracy β is not a finite number ≥ 1.
    #[error("winding-number accuracy beta = {0} must be finite and at least 1")]
    BadBeta(f64),
}
