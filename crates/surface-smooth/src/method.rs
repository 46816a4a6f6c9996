//! [`Method`]: which smoother runs, with its own parameters and defaults.

use crate::{Parameter, SmoothError};

/// `iterations` explicit steps `V ← V + λ ΔV` with the uniform Laplacian.
///
/// Shrinks the surface (and its volume) at every step: a building block, for
/// example one half-strength pass before saving.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Explicit {
    /// Step size, in `(0, 1]`.
    pub lambda: f64,
    /// Number of steps, at least 1.
    pub iterations: u32,
}

/// `iterations` pairs of a `λ` step then a `μ` step (Taubin 1995).
///
/// With `μ < −λ < 0` the pair is a band-pass filter: it scales the
/// eigenvector of `K = I − W` with eigenvalue `k` by `(1 − λk)(1 − μk)`, which
/// is close to 1 for the low frequencies (the shape, the volume) and small for
/// the high ones (noise).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Taubin {
    /// The shrinking step, in `(0, 1]`.
    pub lambda: f64,
    /// The inflating step, `< −λ` (the band-pass condition).
    pub mu: f64,
    /// Number of `(λ, μ)` pairs, at least 1.
    pub iterations: u32,
}

/// `iterations` implicit steps `(M − τL) V' = M V` with the cotangent
/// Laplacian `L` and the lumped mass `M`, both frozen at the start (Desbrun et
/// al. 1999). Unconditionally stable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Implicit {
    /// The time step in units of the mean edge length squared, `> 0`.
    pub tau: f64,
    /// Number of solves, at least 1.
    pub iterations: u32,
}

impl Explicit {
    /// One full-strength step.
    pub const DEFAULT: Self = Self {
        lambda: 0.5,
        iterations: 1,
    };
}

impl Taubin {
    /// λ = 0.5, μ = −0.53, 5 pairs (10 Laplacian applications).
    pub const DEFAULT: Self = Self {
        lambda: 0.5,
        mu: -0.53,
        iterations: 5,
    };
}

impl Implicit {
    /// τ = 1 mean squared edge length, one solve.
    pub const DEFAULT: Self = Self {
        tau: 1.0,
        iterations: 1,
    };
}

/// The smoother to run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Uniform-Laplacian steps; see [`Explicit`].
    Explicit(Explicit),
    /// Band-pass λ|μ pairs; see [`Taubin`]. The default.
    Taubin(Taubin),
    /// Cotangent-Laplacian implicit steps; see [`Implicit`].
    Implicit(Implicit),
}

impl Default for Method {
    fn default() -> Self {
        Self::Taubin(Taubin::DEFAULT)
    }
}

fn lambda_ok(lambda: f64) -> Result<(), SmoothError> {
    if !lambda.is_finite() {
        return Err(SmoothError::NotFinite {
            parameter: Parameter::Lambda,
            value: lambda,
        });
    }
    if !(lambda > 0.0 && lambda <= 1.0) {
        return Err(SmoothError::LambdaOutOfRange(lambda));
    }
    Ok(())
}

fn iterations_ok(iterations: u32) -> Result<(), SmoothError> {
    if iterations == 0 {
        return Err(SmoothError::NoIterations);
    }
    Ok(())
}

impl Method {
    /// Checks the parameters against the rules documented on each field.
    ///
    /// # Errors
    /// The first rule broken, as a [`SmoothError`].
    pub fn validate(&self) -> Result<(), SmoothError> {
        match *self {
            Self::Explicit(Explicit { lambda, iterations }) => {
                lambda_ok(lambda)?;
                iterations_ok(iterations)
            }
            Self::Taubin(Taubin {
                lambda,
                mu,
                iterations,
            }) => {
                lambda_ok(lambda)?;
                if !mu.is_finite() {
                    return Err(SmoothError::NotFinite {
                        parameter: Parameter::Mu,
                        value: mu,
                    });
                }
                if mu >= -lambda {
                    return Err(SmoothError::NotBandPass { lambda, mu });
                }
                iterations_ok(iterations)
            }
            Self::Implicit(Implicit { tau, iterations }) => {
                if !tau.is_finite() {
                    return Err(SmoothError::NotFinite {
                        parameter: Parameter::Tau,
                        value: tau,
                    });
                }
                if tau <= 0.0 {
                    return Err(SmoothError::TauNotPositive(tau));
                }
                iterations_ok(iterations)
            }
        }
    }

    /// How many uniform-Laplacian applications the method makes (0 for implicit).
    #[must_use]
    pub fn laplacian_applications(&self) -> usize {
        match self {
            Self::Explicit(e) => e.iterations as usize,
            Self::Taubin(t) => 2 * t.iterations as usize,
            Self::Implicit(_) => 0,
        }
    }

    /// The lowercase name: `explicit`, `taubin` or `implicit`.
    #[must_use]
    pub const fn name(&self) -> &'static str {
        match self {
            Self::Explicit(_) => "explicit",
            Self::Taubin(_) => "taubin",
            Self::Implicit(_) => "implicit",
        }
    }
}
