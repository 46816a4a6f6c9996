//! [`SurfaceError`]: every way a [`Surface`](crate::Surface) call can fail.

use surface_core::{PoolError, SanitizeError, StlError, WriteError};
use surface_remesh::RemeshError;
use surface_smooth::SmoothError;

/// A failed [`Surface`](crate::Surface) call; the surface is then unchanged.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SurfaceError {
    /// The file could not be read as STL.
    #[error(transparent)]
    Read(#[from] StlError),
    /// The file could not be written; an existing file is intact.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// The facets or positions are not a valid mesh.
    #[error(transparent)]
    Mesh(#[from] PoolError),
    /// Smoothing refused its parameters.
    #[error(transparent)]
    Smooth(#[from] SmoothError),
    /// Smoothing blew the surface up ([`Status::Diverged`](surface_smooth::Status::Diverged)):
    /// the result is not kept.
    #[error(
        "smoothing diverged: the surface grew {}, so the parameters amplify some frequency instead of \
         damping it (for Taubin: |(1 - lambda k)(1 - mu k)| > 1 for some k in [0, 2])",
        growth_words(*growth)
    )]
    Diverged {
        /// The growth of the bounding-box diagonal (infinite when a coordinate overflowed).
        growth: f64,
    },
    /// Sanitizing refused its options.
    #[error(transparent)]
    Sanitize(#[from] SanitizeError),
    /// A coordinate would leave the range the spatial tree can hold (±3.4e38).
    #[error("vertex {vertex}: a coordinate is beyond ±3.4e38, the range of the spatial tree")]
    OutOfRange {
        /// 0-based vertex index.
        vertex: usize,
    },
    /// A transform parameter is not usable.
    #[error("transform {parameter} must be {requirement}")]
    BadTransform {
        /// The parameter's name (`offset`, `rotation`, `centre`, `factors`,
        /// `normal`, `point`).
        parameter: &'static str,
        /// What it must be.
        requirement: &'static str,
    },
    /// A batch's output slice has not one slot per point.
    #[error("{points} points but room for {out} results")]
    LengthMismatch {
        /// Number of query points.
        points: usize,
        /// Length of the output slice.
        out: usize,
    },
    /// A distance was asked of a surface without facets.
    #[error("the surface has no facets, so no point has a distance to it")]
    EmptySurface,
    /// A query point is NaN or infinite.
    #[error("query point {index}: a coordinate is not finite")]
    NonFinitePoint {
        /// 0-based index of the point in the batch.
        index: usize,
    },
    /// Remeshing or decimation refused the options or the mesh.
    #[error(transparent)]
    Remesh(#[from] RemeshError),
}

/// `3.2e12-fold` or `until a coordinate overflowed`.
fn growth_words(growth: f64) -> String {
    if growth.is_finite() {
        format!("{growth:.2e}-fold")
    } else {
        "until a coordinate overflowed".to_string()
    }
}
