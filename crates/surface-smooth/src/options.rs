//! [`SmoothOptions`], [`SmoothReport`] and [`Status`].

use crate::{Parameter, SmoothError};

/// What happens on the border of an open surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Boundary {
    /// Boundary vertices move like the others (FOSSIL's behaviour).
    #[default]
    Free,
    /// Vertices on boundary edges stay exactly where they are.
    Fixed,
}

/// Constraints on a smoothing run; every one is off in [`SmoothOptions::NONE`].
#[derive(Clone, Debug, PartialEq)]
pub struct SmoothOptions {
    /// Whether boundary vertices are pinned.
    pub boundary: Boundary,
    /// When set, only the vertices marked `true` move (one entry per vertex).
    pub mask: Option<Vec<bool>>,
    /// When set, vertices on edges whose dihedral angle exceeds this many
    /// degrees (and on non-manifold edges) are pinned, so that CAD edges and
    /// corners stop blurring. In `[0, 180]`.
    pub feature_angle: Option<f64>,
    /// Rescale about the centroid afterwards so that the volume is the one
    /// before smoothing. Needs a closed, consistently oriented surface. The
    /// rescaling moves every vertex, pinned ones included (pins hold during
    /// the smoothing steps).
    pub preserve_volume: bool,
    /// A triangle whose area is below this factor times the squared
    /// bounding-box diagonal is degenerate: it contributes no edges (uniform
    /// steps) and no entries (cotangent operators). Finite, `≥ 0`.
    pub degenerate_area: f64,
}

impl SmoothOptions {
    /// No constraint: every vertex moves, degenerate below 1e-14 · diagonal².
    pub const NONE: Self = Self {
        boundary: Boundary::Free,
        mask: None,
        feature_angle: None,
        preserve_volume: false,
        degenerate_area: 1e-14,
    };
}

impl Default for SmoothOptions {
    fn default() -> Self {
        Self::NONE
    }
}

/// How a smoothing run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// No degenerate triangle was met.
    Ok,
    /// Some steps met degenerate triangles and went on without them.
    Degenerate {
        /// The largest number of degenerate triangles met in one step.
        triangles: usize,
        /// In how many steps any were met.
        steps: usize,
    },
}

impl Status {
    /// `"ok"` or `"degenerate"`.
    #[must_use]
    pub const fn as_str(&self) -> &'static str {
        match self {
            Self::Ok => "ok",
            Self::Degenerate { .. } => "degenerate",
        }
    }

    /// The largest number of degenerate triangles met in one step (0 when `Ok`).
    #[must_use]
    pub const fn degenerate_triangles(&self) -> usize {
        match self {
            Self::Ok => 0,
            Self::Degenerate { triangles, .. } => *triangles,
        }
    }
}

/// What a smoothing run did.
#[derive(Clone, Debug, PartialEq)]
pub struct SmoothReport {
    /// Whether degenerate triangles were met.
    pub status: Status,
    /// Uniform-Laplacian applications made (0 for the implicit method).
    pub laplacian_applications: usize,
    /// Linear solves made (implicit method only).
    pub solves: usize,
    /// Vertices that did not move because of the boundary mode, the mask, the
    /// feature lock, or because they have no neighbour.
    pub pinned_vertices: usize,
    /// The factor applied about the centroid when the volume was preserved.
    pub volume_scale: Option<f64>,
}

impl SmoothOptions {
    /// Checks the options against a surface of `vertices` vertices.
    ///
    /// # Errors
    /// The first rule broken.
    pub fn validate(&self, vertices: usize) -> Result<(), SmoothError> {
        if let Some(mask) = &self.mask {
            if mask.len() != vertices {
                return Err(SmoothError::MaskLength {
                    mask: mask.len(),
                    vertices,
                });
            }
        }
        if let Some(angle) = self.feature_angle {
            if !angle.is_finite() {
                return Err(SmoothError::NotFinite {
                    parameter: Parameter::FeatureAngle,
                    value: angle,
                });
            }
            if !(0.0..=180.0).contains(&angle) {
                return Err(SmoothError::FeatureAngle(angle));
            }
        }
        if !(self.degenerate_area.is_finite() && self.degenerate_area >= 0.0) {
            return Err(SmoothError::DegenerateArea(self.degenerate_area));
        }
        Ok(())
    }
}
