//! [`SmoothError`], and the [`Parameter`] each error is about.

use std::fmt;

/// A parameter of a smoothing run, as [`SmoothError::parameter`] names it:
/// a field of a [`Method`](crate::Method)'s parameters or of
/// [`SmoothOptions`](crate::SmoothOptions), or the positions given to a run.
///
/// Its [`Display`](fmt::Display) is the field's name ([`Parameter::name`]),
/// the word error messages start with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Parameter {
    /// λ of [`Explicit`](crate::Explicit) or [`Taubin`](crate::Taubin).
    Lambda,
    /// μ of [`Taubin`](crate::Taubin).
    Mu,
    /// τ of [`Implicit`](crate::Implicit).
    Tau,
    /// The iteration count of any method.
    Iterations,
    /// [`SmoothOptions::feature_angle`](crate::SmoothOptions::feature_angle).
    FeatureAngle,
    /// [`SmoothOptions::mask`](crate::SmoothOptions::mask).
    Mask,
    /// [`SmoothOptions::degenerate_area`](crate::SmoothOptions::degenerate_area).
    DegenerateArea,
    /// [`SmoothOptions::preserve_volume`](crate::SmoothOptions::preserve_volume).
    PreserveVolume,
    /// The positions given to [`Smoother::smooth`](crate::Smoother::smooth).
    Positions,
}

impl Parameter {
    /// The field's name: `lambda`, `mu`, `tau`, `iterations`,
    /// `feature_angle`, `mask`, `degenerate_area`, `preserve_volume` or
    /// `positions`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Lambda => "lambda",
            Self::Mu => "mu",
            Self::Tau => "tau",
            Self::Iterations => "iterations",
            Self::FeatureAngle => "feature_angle",
            Self::Mask => "mask",
            Self::DegenerateArea => "degenerate_area",
            Self::PreserveVolume => "preserve_volume",
            Self::Positions => "positions",
        }
    }
}

impl fmt::Display for Parameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a smoothing run was refused; the positions are then untouched.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SmoothError {
    /// The surface has no facets.
    #[error("the surface is empty: nothing to smooth")]
    EmptySurface,
    /// `iterations` is 0.
    #[error("iterations must be at least 1")]
    NoIterations,
    /// A parameter is NaN or infinite.
    #[error("{parameter} = {value} is not a finite number")]
    NotFinite {
        /// The parameter.
        parameter: Parameter,
        /// Its value.
        value: f64,
    },
    /// λ is outside `(0, 1]`.
    #[error("lambda = {0} must be in (0, 1]")]
    LambdaOutOfRange(f64),
    /// Taubin needs `μ < −λ`.
    #[error("mu = {mu} must be less than -lambda = {} (the band-pass condition of Taubin's filter)", -lambda)]
    NotBandPass {
        /// λ.
        lambda: f64,
        /// μ.
        mu: f64,
    },
    /// The Taubin pair grows the highest frequency of the uniform Laplacian:
    /// `|(1 − 2λ)(1 − 2μ)| > 1` (see [`Taubin`](crate::Taubin)). Names λ
    /// when `λ ≥ 1/√2`, where no `μ < −λ` passes, and μ otherwise.
    #[error("{}", high_frequency_message(*lambda, *mu))]
    HighFrequencyGrowth {
        /// λ.
        lambda: f64,
        /// μ.
        mu: f64,
    },
    /// τ must be positive.
    #[error("tau = {0} must be greater than 0")]
    TauNotPositive(f64),
    /// τ is above [`Implicit::TAU_MAX`](crate::Implicit::TAU_MAX), where the
    /// implicit solve stops being numerically meaningful.
    #[error(
        "tau = {tau:e} is too large: above {limit:e} (mean edge lengths squared) the implicit system \
         is too ill-conditioned for its solution to mean anything"
    )]
    TauTooLarge {
        /// τ.
        tau: f64,
        /// The largest τ accepted.
        limit: f64,
    },
    /// The implicit system `M − τL` was not positive definite in floating
    /// point (a pivot of its Cholesky factorisation was not positive): τ is
    /// too large for this surface's triangles.
    #[error(
        "tau = {0:e} is too large for this surface: the implicit system lost its positive definiteness in rounding"
    )]
    TauIllConditioned(f64),
    /// The mask does not have one entry per vertex.
    #[error("the mask has {mask} entries for {vertices} vertices")]
    MaskLength {
        /// Entries in the mask.
        mask: usize,
        /// Vertices of the surface.
        vertices: usize,
    },
    /// The feature angle is outside `[0, 180]` degrees.
    #[error("feature_angle = {0} must be between 0 and 180 degrees")]
    FeatureAngle(f64),
    /// The degenerate-area factor is negative or not finite.
    #[error("degenerate_area = {0} must be a finite number >= 0")]
    DegenerateArea(f64),
    /// Volume preservation asked for on a surface that encloses no volume.
    #[error("preserve_volume needs a closed, consistently oriented surface with a non-zero volume")]
    NoVolume,
    /// The positions given do not match the surface.
    #[error("{positions} positions given for {vertices} vertices")]
    PositionCount {
        /// Positions given.
        positions: usize,
        /// Vertices of the surface.
        vertices: usize,
    },
    /// The implicit system could not be assembled or analysed (out of
    /// memory, or more entries than the solver's indices hold); the text
    /// says which. A numeric failure is [`SmoothError::TauIllConditioned`].
    #[error("the implicit system could not be factored: {0}")]
    Factorization(String),
    /// The observer of [`Smoother::smooth_observed`](crate::Smoother::smooth_observed)
    /// stopped the run; the positions are untouched.
    #[error("stopped after {done} of {total} steps; nothing was changed")]
    Interrupted {
        /// Steps made (Laplacian applications, or implicit solves).
        done: usize,
        /// Steps the run would have made.
        total: usize,
    },
    /// The surface has more vertices than the smoother addresses.
    #[error("the surface has {vertices} vertices; the smoother takes at most {limit}")]
    TooManyVertices {
        /// Vertices of the surface.
        vertices: usize,
        /// The most the smoother takes.
        limit: usize,
    },
}

/// The message of [`SmoothError::HighFrequencyGrowth`], starting with the
/// parameter it names.
fn high_frequency_message(lambda: f64, mu: f64) -> String {
    let gain = crate::Taubin::top_gain(lambda, mu).abs();
    if lambda >= std::f64::consts::FRAC_1_SQRT_2 {
        format!(
            "lambda = {lambda} is too large for a Taubin pair: with mu = {mu} it grows the highest \
             frequency by |(1 - 2 lambda)(1 - 2 mu)| = {gain} > 1, and so does every mu < -lambda \
             once lambda >= 1/sqrt(2) = 0.7071"
        )
    } else {
        // The bound from |f(2)| <= 1; λ = ½ never gets here (f(2) = 0).
        let least = 0.5 * (1.0 - 1.0 / (1.0 - 2.0 * lambda).abs());
        format!(
            "mu = {mu} grows the highest frequency by |(1 - 2 lambda)(1 - 2 mu)| = {gain} > 1 \
             with lambda = {lambda}: mu must be in [{least}, {})",
            -lambda
        )
    }
}

impl SmoothError {
    /// The parameter the error is about, so that a caller can point at its
    /// own name for it (a command-line flag, a form field) without reading
    /// the message; `None` for errors about the surface itself (empty, too
    /// large) or the solver.
    ///
    /// A band-pass violation (`μ ≥ −λ`) names μ: λ is checked first, so
    /// it is μ that breaks the condition for a valid λ.
    #[must_use]
    pub const fn parameter(&self) -> Option<Parameter> {
        match self {
            Self::NoIterations => Some(Parameter::Iterations),
            Self::NotFinite { parameter, .. } => Some(*parameter),
            Self::LambdaOutOfRange(_) => Some(Parameter::Lambda),
            Self::NotBandPass { .. } => Some(Parameter::Mu),
            Self::HighFrequencyGrowth { lambda, .. } => Some(if *lambda >= std::f64::consts::FRAC_1_SQRT_2 {
                Parameter::Lambda
            } else {
                Parameter::Mu
            }),
            Self::TauNotPositive(_) | Self::TauTooLarge { .. } | Self::TauIllConditioned(_) => {
                Some(Parameter::Tau)
            }
            Self::MaskLength { .. } => Some(Parameter::Mask),
            Self::FeatureAngle(_) => Some(Parameter::FeatureAngle),
            Self::DegenerateArea(_) => Some(Parameter::DegenerateArea),
            Self::NoVolume => Some(Parameter::PreserveVolume),
            Self::PositionCount { .. } => Some(Parameter::Positions),
            Self::EmptySurface
            | Self::Factorization(_)
            | Self::TooManyVertices { .. }
            | Self::Interrupted { .. } => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_message_about_a_parameter_starts_with_its_name_or_names_it() {
        let errors = [
            SmoothError::NoIterations,
            SmoothError::NotFinite {
                parameter: Parameter::Tau,
                value: f64::NAN,
            },
            SmoothError::LambdaOutOfRange(2.0),
            SmoothError::NotBandPass {
                lambda: 0.5,
                mu: -0.4,
            },
            SmoothError::TauNotPositive(-1.0),
            SmoothError::TauTooLarge { tau: 1e9, limit: 1e6 },
            SmoothError::TauIllConditioned(1e5),
            SmoothError::HighFrequencyGrowth {
                lambda: 0.3,
                mu: -5.0,
            },
            SmoothError::HighFrequencyGrowth {
                lambda: 1.0,
                mu: -1.05,
            },
            SmoothError::FeatureAngle(190.0),
            SmoothError::DegenerateArea(-1.0),
            SmoothError::NoVolume,
        ];
        let expected = [
            Parameter::Iterations,
            Parameter::Tau,
            Parameter::Lambda,
            Parameter::Mu,
            Parameter::Tau,
            Parameter::Tau,
            Parameter::Tau,
            Parameter::Mu,
            Parameter::Lambda,
            Parameter::FeatureAngle,
            Parameter::DegenerateArea,
            Parameter::PreserveVolume,
        ];
        for (e, p) in errors.iter().zip(expected) {
            assert_eq!(e.parameter(), Some(p), "{e}");
            assert!(e.to_string().starts_with(&format!("{p} ")), "{e}");
        }
        // Counts put the number first.
        let mask = SmoothError::MaskLength { mask: 3, vertices: 4 };
        assert_eq!(mask.parameter(), Some(Parameter::Mask));
        assert!(mask.to_string().contains(" mask "), "{mask}");
        let positions = SmoothError::PositionCount {
            positions: 3,
            vertices: 4,
        };
        assert_eq!(positions.parameter(), Some(Parameter::Positions));
        assert!(positions.to_string().contains(" positions "), "{positions}");
        for e in [
            SmoothError::EmptySurface,
            SmoothError::Factorization("not positive definite".into()),
            SmoothError::TooManyVertices {
                vertices: 5,
                limit: 4,
            },
        ] {
            assert_eq!(e.parameter(), None, "{e}");
        }
    }
}
