//! [`SmoothOptions`], [`SmoothReport`] and [`Status`].

use std::fmt;

use crate::{Parameter, SmoothError};

/// What happens on the border of an open surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Boundary {
    /// Boundary vertices move like the others (FOSSIL's behaviour).
    #[default]
    Free,
    /// Vertices on boundary edges stay exactly where they are.
    Fixed,
}

/// Constraints on a smoothing run; every one is off in [`SmoothOptions::NONE`].
///
/// Built from [`SmoothOptions::NONE`] with the `with_*` setters:
///
/// ```
/// use surface_smooth::{Boundary, SmoothOptions};
///
/// let cad = SmoothOptions::NONE.with_boundary(Boundary::Fixed).with_feature_angle(40.0);
/// assert_eq!(cad.feature_angle, Some(40.0));
/// assert!(cad.mask.is_none() && !cad.preserve_volume);
/// ```
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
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
    /// A triangle whose area is at most this factor times the squared
    /// bounding-box diagonal (or not a number) is degenerate, the rule of
    /// [`surface_core::DegenerateRule`]: it contributes no edges (uniform
    /// steps) and no entries (cotangent operators). Finite, `≥ 0`.
    pub degenerate_area: f64,
}

impl SmoothOptions {
    /// No constraint: every vertex moves, degenerate at most 1e-14 · diagonal².
    pub const NONE: Self = Self {
        boundary: Boundary::Free,
        mask: None,
        feature_angle: None,
        preserve_volume: false,
        degenerate_area: 1e-14,
    };
}

impl SmoothOptions {
    /// The same with `boundary`.
    #[must_use]
    pub const fn with_boundary(mut self, boundary: Boundary) -> Self {
        self.boundary = boundary;
        self
    }

    /// The same with only the vertices marked `true` in `mask` moving.
    #[must_use]
    pub fn with_mask(self, mask: Vec<bool>) -> Self {
        Self {
            mask: Some(mask),
            ..self
        }
    }

    /// The same with the vertices on edges sharper than `degrees` pinned.
    #[must_use]
    pub const fn with_feature_angle(mut self, degrees: f64) -> Self {
        self.feature_angle = Some(degrees);
        self
    }

    /// The same with the volume preserved or not.
    #[must_use]
    pub const fn with_preserve_volume(mut self, preserve: bool) -> Self {
        self.preserve_volume = preserve;
        self
    }

    /// The same with the degenerate-area factor `factor`.
    #[must_use]
    pub const fn with_degenerate_area(mut self, factor: f64) -> Self {
        self.degenerate_area = factor;
        self
    }
}

impl Default for SmoothOptions {
    fn default() -> Self {
        Self::NONE
    }
}

/// How far a run has come, as [`Smoother::smooth_observed`](crate::Smoother::smooth_observed)
/// tells its observer.
///
/// A step is one Laplacian application for the explicit and Taubin methods
/// (a Taubin iteration is two) and one linear solve for the implicit method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub struct Progress {
    /// Steps made.
    pub done: usize,
    /// Steps the run makes in all.
    pub total: usize,
}

/// How a smoothing run ended.
///
/// Its [`Display`](fmt::Display) is `ok`, `degenerate (N triangles in M
/// steps)`, `collapsed (N degenerate triangles)`, `diverged (grew G-fold)`
/// or `volume not preserved (the reason)`. When several apply, a divergence
/// is reported first, then a collapse, then a volume that could not be
/// preserved, then degenerate triangles.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Status {
    /// No degenerate triangle was met, none is left, nothing collapsed and
    /// the volume, if asked for, was preserved.
    Ok,
    /// Some steps met degenerate triangles and went on without them, or some
    /// are degenerate at the end (by the rule of
    /// [`SmoothOptions::degenerate_area`], relative to the mesh's box).
    Degenerate {
        /// The largest number of degenerate triangles met in one step or
        /// left at the end.
        triangles: usize,
        /// In how many steps any were met (0 if they appear at the end only).
        steps: usize,
    },
    /// The result shrank to nothing: the bounding-box diagonal of the
    /// smoothed positions (before any volume rescale) is below
    /// [`Status::COLLAPSE`] times the input's or not finite, or every facet
    /// is degenerate there (uniform steps leave the edges of degenerate
    /// facets out, so a shape shrinking to a point stops at about the
    /// degenerate size, a little above the diagonal rule). Such a result
    /// is not rescaled ([`SmoothReport::volume_scale`] is `None`): what is
    /// left of the shape is at the scale of round-off.
    Collapsed {
        /// Degenerate triangles at the end.
        triangles: usize,
    },
    /// The result blew up: its bounding-box diagonal is not finite or more
    /// than [`Status::DIVERGENCE`] times the input's. The parameters amplify
    /// some frequency of the surface (for Taubin's λ|μ, the transfer
    /// function `(1 − λk)(1 − μk)` exceeds 1 in magnitude somewhere on
    /// `0 ≤ k ≤ 2`, compounding with every iteration); the positions are
    /// meaningless and were not rescaled.
    Diverged {
        /// The diagonal's growth factor (infinite when a coordinate is not finite).
        growth: f64,
    },
    /// [`SmoothOptions::preserve_volume`] was asked for and could not be
    /// honoured.
    VolumeNotPreserved {
        /// Why.
        reason: VolumeFailure,
        /// Degenerate triangles at the end.
        triangles: usize,
    },
}

/// Why the volume could not be preserved ([`Status::VolumeNotPreserved`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum VolumeFailure {
    /// The smoothed volume is zero or of the other sign than the input's:
    /// no scale brings it back. Nothing was rescaled.
    SignChanged,
    /// The rescale factor `∛(V₀/V₁)` is not finite. Nothing was rescaled.
    NotFinite,
    /// The rescale was applied but the volume after it differs from the
    /// input's by more than [`Status::VOLUME_TOLERANCE`] of it (the smoothed
    /// volume was lost in round-off).
    Inexact,
}

impl VolumeFailure {
    /// A few words: `the volume changed sign`, `the rescale factor is not
    /// finite`, `the rescaled volume is off`.
    #[must_use]
    pub const fn as_str(&self) -> &'static str {
        match self {
            Self::SignChanged => "the volume changed sign",
            Self::NotFinite => "the rescale factor is not finite",
            Self::Inexact => "the rescaled volume is off",
        }
    }
}

impl Status {
    /// The collapse threshold: a result whose bounding-box diagonal is below
    /// this fraction of the input's is [`Status::Collapsed`]. At a millionth
    /// of its size the shape lives in the last digits of its coordinates
    /// (one part in 10¹⁰ of a double's 16); a sphere shrunk by implicit
    /// smoothing at the largest τ accepted keeps well above it.
    pub const COLLAPSE: f64 = 1e-6;

    /// The divergence threshold: a result whose bounding-box diagonal grew
    /// beyond this many times the input's is [`Status::Diverged`]. No
    /// smoothing method enlarges a shape (each is a low-pass filter, and the
    /// volume rescale only restores the input's size), so tenfold growth is
    /// amplified noise, not a smoothed surface.
    pub const DIVERGENCE: f64 = 10.0;

    /// The relative volume error allowed after the rescale of
    /// [`SmoothOptions::preserve_volume`]: beyond, the status is
    /// [`Status::VolumeNotPreserved`] with [`VolumeFailure::Inexact`].
    pub const VOLUME_TOLERANCE: f64 = 1e-9;

    /// `"ok"`, `"degenerate"`, `"collapsed"`, `"diverged"` or `"volume not preserved"`.
    #[must_use]
    pub const fn as_str(&self) -> &'static str {
        match self {
            Self::Ok => "ok",
            Self::Degenerate { .. } => "degenerate",
            Self::Collapsed { .. } => "collapsed",
            Self::Diverged { .. } => "diverged",
            Self::VolumeNotPreserved { .. } => "volume not preserved",
        }
    }

    /// The degenerate triangles the status counts: the largest number met in
    /// one step or left at the end (0 when `Ok` or `Diverged`).
    #[must_use]
    pub const fn degenerate_triangles(&self) -> usize {
        match self {
            Self::Ok | Self::Diverged { .. } => 0,
            Self::Degenerate { triangles, .. }
            | Self::Collapsed { triangles }
            | Self::VolumeNotPreserved { triangles, .. } => *triangles,
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let plural = |n: usize| if n == 1 { "" } else { "s" };
        match *self {
            Self::Ok => f.write_str("ok"),
            Self::Degenerate { triangles, steps } => {
                write!(
                    f,
                    "degenerate ({triangles} triangle{} in {steps} step{})",
                    plural(triangles),
                    plural(steps)
                )
            }
            Self::Collapsed { triangles } => {
                write!(
                    f,
                    "collapsed ({triangles} degenerate triangle{})",
                    plural(triangles)
                )
            }
            Self::Diverged { growth } if growth.is_finite() => {
                write!(f, "diverged (grew {growth:.3e}-fold)")
            }
            Self::Diverged { .. } => f.write_str("diverged (a coordinate is not finite)"),
            Self::VolumeNotPreserved { reason, .. } => {
                write!(f, "volume not preserved ({})", reason.as_str())
            }
        }
    }
}

/// What a smoothing run did.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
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
    /// The factor applied about the centroid when the volume was rescaled;
    /// `None` when it was not asked for or could not be applied (the
    /// [`Status`] then says why).
    pub volume_scale: Option<f64>,
    /// Degenerate triangles at the final positions (after any rescale), by
    /// the rule of [`SmoothOptions::degenerate_area`].
    pub degenerate_facets: usize,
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_displays_its_counts() {
        assert_eq!(Status::Ok.to_string(), "ok");
        let one = Status::Degenerate {
            triangles: 1,
            steps: 1,
        };
        assert_eq!(one.to_string(), "degenerate (1 triangle in 1 step)");
        let many = Status::Degenerate {
            triangles: 3,
            steps: 10,
        };
        assert_eq!(many.to_string(), "degenerate (3 triangles in 10 steps)");
        assert!(many.to_string().starts_with(many.as_str()));
        let gone = Status::Collapsed { triangles: 1280 };
        assert_eq!(gone.to_string(), "collapsed (1280 degenerate triangles)");
        assert_eq!(gone.degenerate_triangles(), 1280);
        let lost = Status::VolumeNotPreserved {
            reason: VolumeFailure::SignChanged,
            triangles: 0,
        };
        assert_eq!(lost.to_string(), "volume not preserved (the volume changed sign)");
        let blown = Status::Diverged { growth: 2.5e12 };
        assert_eq!(blown.to_string(), "diverged (grew 2.500e12-fold)");
        assert_eq!(
            Status::Diverged {
                growth: f64::INFINITY
            }
            .to_string(),
            "diverged (a coordinate is not finite)"
        );
        assert!(lost.to_string().starts_with(lost.as_str()));
    }

    #[test]
    fn setters_change_their_field_alone() {
        let mut expected = SmoothOptions::NONE;
        expected.boundary = Boundary::Fixed;
        expected.feature_angle = Some(40.0);
        expected.mask = Some(vec![true, false]);
        expected.preserve_volume = true;
        expected.degenerate_area = 1e-10;
        let built = SmoothOptions::NONE
            .with_boundary(Boundary::Fixed)
            .with_feature_angle(40.0)
            .with_mask(vec![true, false])
            .with_preserve_volume(true)
            .with_degenerate_area(1e-10);
        assert_eq!(built, expected);
        const CAD: SmoothOptions = SmoothOptions::NONE.with_feature_angle(30.0);
        assert_eq!(CAD.feature_angle, Some(30.0));
        assert_eq!(CAD.with_feature_angle(30.0), CAD);
    }
}
