//! Smoothing: the parameters and the report as C structs.

use surface::smooth::{Boundary, Explicit, Implicit, Method, SmoothOptions, SmoothReport, Status, Taubin};

use crate::SURFACE_ERROR_BAD_PARAMETERS;
use crate::guard::{Failure, Out, SurfaceStatus, on_handle, without_handle};
use crate::handle::SurfaceHandle;

/// Uniform-Laplacian explicit steps (`lambda`, `iterations` steps).
pub const SURFACE_SMOOTH_EXPLICIT: i32 = 0;
/// Taubin λ|μ band-pass pairs (`lambda`, `mu`, `iterations` pairs).
pub const SURFACE_SMOOTH_TAUBIN: i32 = 1;
/// Implicit cotangent steps `(M − τL)V = MV` (`tau`, `iterations` solves).
pub const SURFACE_SMOOTH_IMPLICIT: i32 = 2;

/// [`SurfaceSmoothReport::status`]: nothing degenerate met or left.
pub const SURFACE_SMOOTH_OK: i32 = 0;
/// Some steps met degenerate triangles and went on without them, or some
/// are left at the end.
pub const SURFACE_SMOOTH_DEGENERATE: i32 = 1;
/// The result shrank to nothing (kept, but not rescaled).
pub const SURFACE_SMOOTH_COLLAPSED: i32 = 2;
/// Volume preservation was asked for and could not be honoured.
pub const SURFACE_SMOOTH_VOLUME_NOT_PRESERVED: i32 = 3;

/// What to smooth with. Start from [`surface_smooth_params_default`] and
/// change the fields wanted: a field the method does not use is ignored.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceSmoothParams {
    /// `SURFACE_SMOOTH_EXPLICIT`, `SURFACE_SMOOTH_TAUBIN` or `SURFACE_SMOOTH_IMPLICIT`.
    pub method: i32,
    /// Explicit steps, Taubin pairs or implicit solves; at least 1.
    pub iterations: i32,
    /// λ of the explicit and Taubin methods, in `(0, 1]`.
    pub lambda: f64,
    /// μ of Taubin's method: `μ < −λ`, and `|(1 − 2λ)(1 − 2μ)| ≤ 1`.
    pub mu: f64,
    /// τ of the implicit method, in mean edge lengths squared: `0 < τ ≤ 1e6`.
    pub tau: f64,
    /// The dihedral angle in degrees, in `[0, 180]`, beyond which an edge's
    /// vertices are pinned; read only when `lock_features` is true.
    pub feature_angle: f64,
    /// Pin the vertices of boundary edges (any value but 0 is true: a
    /// byte, not a `bool`, so that every compiler's `true` is read alike).
    pub fixed_boundary: u8,
    /// Pin the vertices of edges sharper than `feature_angle` (and of
    /// non-manifold edges); any value but 0 is true.
    pub lock_features: u8,
    /// Rescale about the centroid afterwards to the volume before (closed,
    /// oriented surfaces only); any value but 0 is true.
    pub preserve_volume: u8,
}

/// What a smoothing run did.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceSmoothReport {
    /// `SURFACE_SMOOTH_OK`, `SURFACE_SMOOTH_DEGENERATE`,
    /// `SURFACE_SMOOTH_COLLAPSED` or `SURFACE_SMOOTH_VOLUME_NOT_PRESERVED`.
    pub status: i32,
    /// Uniform-Laplacian applications made (two per Taubin pair; 0 for implicit).
    pub laplacian_applications: u64,
    /// Linear solves made (implicit only).
    pub solves: u64,
    /// Vertices held in place by the boundary, the feature lock, or for
    /// want of a neighbour.
    pub pinned_vertices: u64,
    /// Degenerate triangles at the end.
    pub degenerate_facets: u64,
    /// The factor applied about the centroid to restore the volume; 1 when
    /// `volume_scaled` is false.
    pub volume_scale: f64,
    /// Whether the volume was rescaled.
    pub volume_scaled: bool,
}

/// The defaults, the same for every method's fields: Taubin, 5 pairs (or 5
/// explicit steps; 1 implicit solve), λ = 0.5, μ = −0.53, τ = 1, no
/// constraint (a feature angle of 40° once `lock_features` is set).
const DEFAULTS: SurfaceSmoothParams = SurfaceSmoothParams {
    method: SURFACE_SMOOTH_TAUBIN,
    iterations: Taubin::DEFAULT.iterations as i32,
    lambda: Taubin::DEFAULT.lambda,
    mu: Taubin::DEFAULT.mu,
    tau: Implicit::DEFAULT.tau,
    feature_angle: 40.0,
    fixed_boundary: 0,
    lock_features: 0,
    preserve_volume: 0,
};

/// Fills `*params` with the defaults of `method`: 5 Taubin pairs with
/// λ = 0.5, μ = −0.53; 5 explicit steps with λ = 0.5; 1 implicit solve with
/// τ = 1; no constraint.
///
/// # Safety
/// `params` is null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_smooth_params_default(
    method: i32,
    params: *mut SurfaceSmoothParams,
) -> SurfaceStatus {
    without_handle(|| {
        let slot = Out::new(params, 1, "params")?;
        let iterations = match method {
            SURFACE_SMOOTH_EXPLICIT => Explicit::DEFAULT.iterations,
            SURFACE_SMOOTH_TAUBIN => Taubin::DEFAULT.iterations,
            SURFACE_SMOOTH_IMPLICIT => Implicit::DEFAULT.iterations,
            _ => return Err(unknown_method(method)),
        };
        let defaults = SurfaceSmoothParams {
            method,
            iterations: iterations as i32,
            lambda: if method == SURFACE_SMOOTH_EXPLICIT {
                Explicit::DEFAULT.lambda
            } else {
                DEFAULTS.lambda
            },
            ..DEFAULTS
        };
        // SAFETY: `params` is writable by this function's `# Safety` section.
        unsafe { slot.write(&[defaults]) };
        Ok(())
    })
}

fn unknown_method(method: i32) -> Failure {
    Failure::invalid(format!(
        "method {method} is none of SURFACE_SMOOTH_EXPLICIT (0), SURFACE_SMOOTH_TAUBIN (1), SURFACE_SMOOTH_IMPLICIT (2)"
    ))
}

/// The method and options `params` ask for.
fn read_params(params: &SurfaceSmoothParams) -> Result<(Method, SmoothOptions), Failure> {
    let iterations = u32::try_from(params.iterations).map_err(|_| {
        Failure::new(
            SURFACE_ERROR_BAD_PARAMETERS,
            format!("iterations = {} must be at least 1", params.iterations),
        )
    })?;
    let method = match params.method {
        SURFACE_SMOOTH_EXPLICIT => Method::Explicit(Explicit::new(params.lambda, iterations)),
        SURFACE_SMOOTH_TAUBIN => Method::Taubin(Taubin::new(params.lambda, params.mu, iterations)),
        SURFACE_SMOOTH_IMPLICIT => Method::Implicit(Implicit::new(params.tau, iterations)),
        other => return Err(unknown_method(other)),
    };
    let mut options = SmoothOptions::NONE.with_preserve_volume(params.preserve_volume != 0);
    if params.fixed_boundary != 0 {
        options = options.with_boundary(Boundary::Fixed);
    }
    if params.lock_features != 0 {
        options = options.with_feature_angle(params.feature_angle);
    }
    Ok((method, options))
}

fn report_of(r: &SmoothReport) -> SurfaceSmoothReport {
    let status = match r.status {
        Status::Ok => SURFACE_SMOOTH_OK,
        Status::Collapsed { .. } => SURFACE_SMOOTH_COLLAPSED,
        Status::VolumeNotPreserved { .. } => SURFACE_SMOOTH_VOLUME_NOT_PRESERVED,
        // Degenerate, and any status of a later version: the run finished
        // with something to look at.
        _ => SURFACE_SMOOTH_DEGENERATE,
    };
    SurfaceSmoothReport {
        status,
        laplacian_applications: r.laplacian_applications as u64,
        solves: r.solves as u64,
        pinned_vertices: r.pinned_vertices as u64,
        degenerate_facets: r.degenerate_facets as u64,
        volume_scale: r.volume_scale.unwrap_or(1.0),
        volume_scaled: r.volume_scale.is_some(),
    }
}

/// Smooths the surface as `params` asks (null for the defaults: 5 Taubin
/// pairs, λ = 0.5, μ = −0.53), a position-only mutation that keeps the
/// vertex numbering, and fills `*report` when it is not null. Refused
/// parameters give [`SURFACE_ERROR_BAD_PARAMETERS`] (μ ≥ −λ among them), a
/// result that blew up `SURFACE_ERROR_DIVERGED`:
/// the surface is then unchanged.
///
/// # Safety
/// `handle` is null or live; `params` is null or readable; `report` is null
/// or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn surface_smooth(
    handle: *mut SurfaceHandle,
    params: *const SurfaceSmoothParams,
    report: *mut SurfaceSmoothReport,
) -> SurfaceStatus {
    // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
    unsafe {
        on_handle(handle, |h| {
            let report = Out::optional(report, 1, "report")?;
            // Every bit pattern is a valid `SurfaceSmoothParams` (integers,
            // floats and bytes), so any readable one may be read.
            let params = params.as_ref().copied().unwrap_or(DEFAULTS);
            let (method, options) = read_params(&params)?;
            let done = h.write().smooth(&method, &options)?;
            if let Some(slot) = report {
                slot.write(&[report_of(&done)]);
            }
            Ok(())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SURFACE_ERROR_NULL_POINTER;

    #[test]
    fn the_defaults_are_the_smoothers_own() {
        let mut p = DEFAULTS;
        for (code, method) in [
            (SURFACE_SMOOTH_EXPLICIT, Method::Explicit(Explicit::DEFAULT)),
            (SURFACE_SMOOTH_TAUBIN, Method::Taubin(Taubin::DEFAULT)),
            (SURFACE_SMOOTH_IMPLICIT, Method::Implicit(Implicit::DEFAULT)),
        ] {
            // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
            assert_eq!(unsafe { surface_smooth_params_default(code, &mut p) }, 0);
            let (read, options) = read_params(&p).unwrap();
            assert_eq!(read, method);
            assert_eq!(options, SmoothOptions::NONE);
        }
        // SAFETY: the pointers meet this function's `# Safety` section, the contract of the helpers it passes them to.
        assert_ne!(unsafe { surface_smooth_params_default(7, &mut p) }, 0);
        // SAFETY: null is accepted and refused.
        let null = unsafe { surface_smooth_params_default(1, std::ptr::null_mut()) };
        assert_eq!(null, SURFACE_ERROR_NULL_POINTER);
    }

    #[test]
    fn negative_iterations_are_bad_parameters() {
        let p = SurfaceSmoothParams {
            iterations: -3,
            ..DEFAULTS
        };
        let failure = read_params(&p).unwrap_err();
        assert_eq!(failure.status, SURFACE_ERROR_BAD_PARAMETERS);
        assert!(failure.message.contains("-3"));
    }
}
