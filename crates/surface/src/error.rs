//! [`SurfaceError`]: every way a [`Surface`](crate::Surface) call can fail.

use surface_core::{PoolError, SanitizeError, StlError, WriteError};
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
    #[error("{0}")]
    BadTransform(String),
}
