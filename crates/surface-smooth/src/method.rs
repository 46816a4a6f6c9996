//! [`Method`]: which smoother runs, with its own parameters and defaults.

use crate::{Parameter, SmoothError};

/// `iterations` explicit steps `V ← V + λ ΔV` with the uniform Laplacian.
///
/// Shrinks the surface (and its volume) at every step: a building block, for
/// example one half-strength pass before saving. [`Explicit::DEFAULT`] is
/// λ = 0.5 and 5 steps.
///
/// ```
/// use surface_smooth::{Explicit, Method};
///
/// let one_pass = Method::Explicit(Explicit::DEFAULT.with_lambda(0.25).with_iterations(1));
/// assert_eq!(one_pass.laplacian_applications(), 1);
/// assert_eq!(Explicit::new(0.5, 5), Explicit::DEFAULT);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct Explicit {
    /// Step size, in `(0, 1]`.
    pub lambda: f64,
    /// Number of steps, at least 1.
    pub iterations: u32,
}

/// `iterations` pairs of a `λ` step then a `μ` step (Taubin 1995).
///
/// With `μ < −λ < 0` the pair is a low-pass filter with a pass band (Taubin's
/// words; FOSSIL says band-pass): it scales the
/// eigenvector of `K = I − W` with eigenvalue `k` by `(1 − λk)(1 − μk)`, which
/// is close to 1 for the low frequencies (the shape, the volume) and small for
/// the high ones (noise). [`Taubin::DEFAULT`] is λ = 0.5, μ = −0.53 and 5
/// pairs.
///
/// # Which pairs are accepted
///
/// The eigenvalues of the uniform `K = I − W` lie in `[0, 2]`, and one pair
/// scales frequency `k` by the transfer function
/// `f(k) = (1 − λk)(1 − μk) = 1 − (λ + μ)k + λμk²`. With `μ < −λ < 0`,
/// `λμ < 0`: `f` is a downward parabola with `f(0) = 1`, its maximum at
/// `k* = (λ + μ)/(2λμ) = (1/λ + 1/μ)/2 > 0`, where the peak gain is
/// `f(k*) = 1 + (λ + μ)²/(−4λμ)` (slightly above 1: 1.00085 for the
/// default, the pass band Taubin's filter is built with), and its minimum on
/// `[0, 2]` at an end. [`Method::validate`] bounds the top of the spectrum
/// only: it refuses a pair with
///
/// `|f(2)| = |(1 − 2λ)(1 − 2μ)| > 1`,
///
/// which grows the highest frequency (the noise) by that factor per pair
/// ([`SmoothError::HighFrequencyGrowth`]). For λ ≠ ½ this means
/// `μ ≥ μ_min(λ) = (1 − 1/|1 − 2λ|)/2` (`−λ/(1 − 2λ)` below ½,
/// `−(1 − λ)/(2λ − 1)` above), and at λ = ½ `f(2) = 0` for every μ. Together
/// with `μ < −λ` no μ is left once `λ ≥ 1/√2` (there `|f(2)| > 4λ² − 1 ≥ 1`),
/// and the error then names λ. The peak gain at `k*` is not bounded: for
/// λ < ½ a pair at the limit `μ = μ_min(λ)` has the peak gain
/// `1 + λ²/(1 − 2λ)` (1.8 at λ = 0.4, μ = −2), which grows the middle of the
/// spectrum over many pairs.
///
/// ```
/// use surface_smooth::{Method, Taubin};
///
/// let strong = Method::Taubin(Taubin::new(0.6307, -0.6732, 10));
/// assert_eq!(strong.laplacian_applications(), 20);
/// assert_eq!(Taubin::DEFAULT.with_iterations(10).mu, -0.53);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct Taubin {
    /// The shrinking step, in `(0, 1]`.
    pub lambda: f64,
    /// The inflating step, `< −λ` (the band-pass condition) and with
    /// `|(1 − 2λ)(1 − 2μ)| ≤ 1` (the highest frequency does not grow; see
    /// the type's notes).
    pub mu: f64,
    /// Number of `(λ, μ)` pairs, at least 1.
    pub iterations: u32,
}

/// `iterations` implicit steps `(M − τL) V' = M V` with the cotangent
/// Laplacian `L` and the lumped mass `M`, both frozen at the start (Desbrun et
/// al. 1999). Unconditionally stable. `M` is the barycentric mass
/// ([`crate::Mass::Barycentric`], as [`crate::Operators::new`] assembles it),
/// not the mixed Voronoi area that curvature divides by: it only weighs each
/// vertex's pull towards its old position, and keeping it keeps the results.
///
/// [`Implicit::DEFAULT`] is τ = 1 and **one** solve, not the 5 iterations
/// the explicit methods default to: each solve is a stable step whose
/// strength τ sets, so the default makes one step and leaves the strength to
/// τ (every solve damps every frequency once more: 5 solves at τ = 1 smooth
/// much more than one).
///
/// ```
/// use surface_smooth::{Implicit, Method};
///
/// let gentle = Method::Implicit(Implicit::new(0.5, 2));
/// assert_eq!(gentle, Method::Implicit(Implicit::DEFAULT.with_tau(0.5).with_iterations(2)));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct Implicit {
    /// The time step in units of the mean edge length squared, in
    /// `(0, TAU_MAX]` ([`Implicit::TAU_MAX`]).
    pub tau: f64,
    /// Number of solves, at least 1.
    pub iterations: u32,
}

impl Explicit {
    /// λ = 0.5, 5 steps (FOSSIL's default count, the same as Taubin's pairs).
    pub const DEFAULT: Self = Self::new(0.5, 5);

    /// `iterations` steps of size `lambda` (checked when a run starts, or by
    /// [`Method::validate`]).
    #[must_use]
    pub const fn new(lambda: f64, iterations: u32) -> Self {
        Self { lambda, iterations }
    }

    /// The same with step size `lambda`.
    #[must_use]
    pub const fn with_lambda(self, lambda: f64) -> Self {
        Self { lambda, ..self }
    }

    /// The same with `iterations` steps.
    #[must_use]
    pub const fn with_iterations(self, iterations: u32) -> Self {
        Self { iterations, ..self }
    }
}

impl Default for Explicit {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Taubin {
    /// λ = 0.5, μ = −0.53, 5 pairs (10 Laplacian applications).
    pub const DEFAULT: Self = Self::new(0.5, -0.53, 5);

    /// `iterations` pairs of steps `lambda` then `mu` (checked when a run
    /// starts, or by [`Method::validate`]).
    #[must_use]
    pub const fn new(lambda: f64, mu: f64, iterations: u32) -> Self {
        Self {
            lambda,
            mu,
            iterations,
        }
    }

    /// The same with the shrinking step `lambda`.
    #[must_use]
    pub const fn with_lambda(self, lambda: f64) -> Self {
        Self { lambda, ..self }
    }

    /// The same with the inflating step `mu`.
    #[must_use]
    pub const fn with_mu(self, mu: f64) -> Self {
        Self { mu, ..self }
    }

    /// The same with `iterations` pairs.
    #[must_use]
    pub const fn with_iterations(self, iterations: u32) -> Self {
        Self { iterations, ..self }
    }
}

impl Taubin {
    /// `f(2) = (1 − 2λ)(1 − 2μ)`: the factor by which one pair scales the
    /// highest frequency of the uniform Laplacian (see the type's notes).
    #[must_use]
    pub fn top_gain(lambda: f64, mu: f64) -> f64 {
        (1.0 - 2.0 * lambda) * (1.0 - 2.0 * mu)
    }
}

impl Default for Taubin {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Implicit {
    /// τ = 1 mean squared edge length, one solve (not 5: see the type's notes).
    pub const DEFAULT: Self = Self::new(1.0, 1);

    /// The largest τ accepted, 10⁶ mean edge lengths squared.
    ///
    /// The system `M − τh²L` (h the mean edge length) has the condition
    /// number `κ ≤ (m_max + τh²·λ_max(−L))/m_min`. On well-shaped triangles
    /// both are scale-free in units of h: a vertex's mass is about `0.87h²`
    /// (six equilateral facets, a third each) and Gershgorin bounds
    /// `λ_max(−L)` by `2·max L_ii ≈ 2·6·cot 60° ≈ 6.9`, so `κ ≈ 1 + 8τ`.
    /// The solve loses about `log₁₀ κ` of a double's 16 digits; at τ = 10⁶,
    /// κ ≈ 10⁷ ≤ 1/√ε: half the digits are left. Beyond, the result (which
    /// the flow shrinks towards a point, every solve dividing the shape's
    /// size by about `1 + τh²k₁`, `k₁ ~ 2/R²` on a sphere of radius R)
    /// drowns in round-off: on a decimated knight at τ = 10⁹ the volume
    /// rescaled afterwards is off by 98%.
    pub const TAU_MAX: f64 = 1e6;

    /// `iterations` solves with time step `tau` (checked when a run starts,
    /// or by [`Method::validate`]).
    #[must_use]
    pub const fn new(tau: f64, iterations: u32) -> Self {
        Self { tau, iterations }
    }

    /// The same with time step `tau`.
    #[must_use]
    pub const fn with_tau(self, tau: f64) -> Self {
        Self { tau, ..self }
    }

    /// The same with `iterations` solves.
    #[must_use]
    pub const fn with_iterations(self, iterations: u32) -> Self {
        Self { iterations, ..self }
    }
}

impl Default for Implicit {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The smoother to run.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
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
    /// An explicit step scales frequency `k ∈ [0, 2]` of `K = I − W` by
    /// `1 − λk`, whose largest magnitude is `max(1, |1 − 2λ|)`: for every
    /// λ in `(0, 1]`, `|1 − 2λ| ≤ 1`, so the range of λ is the whole rule
    /// and no explicit step grows any frequency. A Taubin pair must also keep
    /// `|(1 − 2λ)(1 − 2μ)| ≤ 1` ([`Taubin`]'s notes derive it).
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
                if Taubin::top_gain(lambda, mu).abs() > 1.0 {
                    return Err(SmoothError::HighFrequencyGrowth { lambda, mu });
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
                if tau > Implicit::TAU_MAX {
                    return Err(SmoothError::TauTooLarge {
                        tau,
                        limit: Implicit::TAU_MAX,
                    });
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
