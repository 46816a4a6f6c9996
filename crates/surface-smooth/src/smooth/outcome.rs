//! How a run ended: the collapse and divergence rules, the volume rescale
//! and the count of degenerate facets at the final positions, which together
//! give a run its [`Status`].

use glam::DVec3;
use rayon::prelude::*;
use surface_core::DegenerateRule;
use surface_core::measure::{self, FACET_CHUNK};

use crate::{SmoothReport, Status, VolumeFailure};

/// Completes `report` from the smoothed `positions`, whose input had the
/// bounding-box diagonal `d0`: decides whether they diverged (the rule of
/// [`Status::Diverged`]) or collapsed (the rule of [`Status::Collapsed`]:
/// the diagonal below [`Status::COLLAPSE`] times `d0`, or every facet
/// degenerate), rescales them if `volume`
/// (`V₀`, the reference point of its sums, `V₁` and the centroid) asks
/// and they did not, counts the degenerate facets at the final positions
/// (one pass over the facets; two with a volume), and sets the status.
pub(super) fn finish(
    facets: &[[u32; 3]],
    rule: DegenerateRule,
    positions: &mut [DVec3],
    mut report: SmoothReport,
    d0: f64,
    volume: Option<(f64, DVec3, f64, DVec3)>,
) -> SmoothReport {
    let d1 = diagonal(positions.par_iter().copied());
    if let Some(growth) = divergence(d0, d1) {
        report.degenerate_facets = degenerate_and_volume(facets, positions, rule, None).0;
        report.status = Status::Diverged { growth };
        return report;
    }
    let mut collapsed = has_collapsed(d0, d1);
    let mut failure = None;
    if let Some((v0, r, v1, centre)) = volume {
        // Before a rescale, which would blow round-off up to full size.
        if !collapsed {
            collapsed = degenerate_and_volume(facets, positions, rule, None).0 == facets.len();
        }
        match if collapsed {
            Ok(None)
        } else {
            rescale_factor(v0, v1)
        } {
            Ok(Some(s)) => {
                positions
                    .par_iter_mut()
                    .for_each(|p| *p = centre + s * (*p - centre));
                report.volume_scale = Some(s);
            }
            Ok(None) => {}
            Err(why) => failure = Some(why),
        }
        let (remaining, v2) = degenerate_and_volume(facets, positions, rule, Some(r));
        report.degenerate_facets = remaining;
        if report.volume_scale.is_some() && (v2 - v0).abs() > Status::VOLUME_TOLERANCE * v0.abs() {
            failure = Some(VolumeFailure::Inexact);
        }
    } else {
        report.degenerate_facets = degenerate_and_volume(facets, positions, rule, None).0;
        collapsed |= report.degenerate_facets == facets.len();
    }
    let remaining = report.degenerate_facets;
    report.status = if collapsed {
        Status::Collapsed { triangles: remaining }
    } else if let Some(reason) = failure {
        Status::VolumeNotPreserved {
            reason,
            triangles: remaining,
        }
    } else {
        match report.status {
            Status::Degenerate { triangles, steps } => Status::Degenerate {
                triangles: triangles.max(remaining),
                steps,
            },
            _ if remaining > 0 => Status::Degenerate {
                triangles: remaining,
                steps: 0,
            },
            other => other,
        }
    };
    report
}

/// The scale that brings volume `v1` back to `v0`: none if they do not
/// have one sign or the factor is not finite.
pub(super) fn rescale_factor(v0: f64, v1: f64) -> Result<Option<f64>, VolumeFailure> {
    if !(v1 != 0.0 && v1.signum() == v0.signum()) {
        return Err(if v1.is_nan() {
            VolumeFailure::NotFinite
        } else {
            VolumeFailure::SignChanged
        });
    }
    let s = (v0 / v1).cbrt();
    if s.is_finite() {
        Ok(Some(s))
    } else {
        Err(VolumeFailure::NotFinite)
    }
}

/// The bounding-box diagonal of `points` (NaN if one is not finite, 0 for none).
pub(super) fn diagonal(points: impl ParallelIterator<Item = DVec3>) -> f64 {
    let (lo, hi) = points
        .fold(
            || (DVec3::INFINITY, DVec3::NEG_INFINITY),
            |(lo, hi), p| {
                if p.is_finite() {
                    (lo.min(p), hi.max(p))
                } else {
                    (DVec3::NAN, DVec3::NAN)
                }
            },
        )
        .reduce(
            || (DVec3::INFINITY, DVec3::NEG_INFINITY),
            |(a, b), (c, d)| {
                if a.is_nan() || c.is_nan() {
                    (DVec3::NAN, DVec3::NAN)
                } else {
                    (a.min(c), b.max(d))
                }
            },
        );
    if lo.is_nan() {
        f64::NAN
    } else if lo.x > hi.x {
        0.0
    } else {
        (hi - lo).length()
    }
}

/// The collapse rule of [`Status::Collapsed`]: the smoothed diagonal `d1`
/// is below [`Status::COLLAPSE`] times the input's `d0`.
pub(super) fn has_collapsed(d0: f64, d1: f64) -> bool {
    d1 < Status::COLLAPSE * d0
}

/// The divergence rule of [`Status::Diverged`]: the growth `d1 / d0` of
/// the bounding-box diagonal when `d1` is not finite (infinite growth) or
/// above [`Status::DIVERGENCE`] times `d0`; `None` otherwise. A surface of
/// one point (`d0 = 0`) cannot move, so it cannot diverge.
pub(super) fn divergence(d0: f64, d1: f64) -> Option<f64> {
    if !d1.is_finite() {
        Some(f64::INFINITY)
    } else if d0 > 0.0 && d1 > Status::DIVERGENCE * d0 {
        Some(d1 / d0)
    } else {
        None
    }
}

/// The facets degenerate at `positions` by `rule`, and, if `about` is set, the
/// signed volume summed about that point, in one pass over the facets: the
/// chunks and sums of [`measure::volume_and_centroid`], so the volume is the
/// same as its.
pub(super) fn degenerate_and_volume(
    facets: &[[u32; 3]],
    positions: &[DVec3],
    rule: DegenerateRule,
    about: Option<DVec3>,
) -> (usize, f64) {
    let r = about.unwrap_or(DVec3::ZERO);
    let (sums, counts) =
        measure::sum_in_chunks::<f64, usize>(facets.len().div_ceil(FACET_CHUNK), false, |c, sums| {
            let mut n = 0;
            for f in measure::chunk(facets, c) {
                let [p, q, s] = f.map(|i| positions[i as usize] - r);
                let twice = (q - p).cross(s - p).length();
                n += usize::from(rule.is_degenerate(twice));
                if about.is_some() {
                    sums.add(p, q, s);
                }
            }
            n
        });
    (counts.into_iter().sum(), sums.finish(r).volume)
}

/// The signed volume enclosed by the facets, summed about the reference
/// point `r`, and, if `centroid`, the area-weighted centroid of the surface:
/// [`measure::volume_and_centroid`] with plain sums.
pub(super) fn volume_and_centroid(
    facets: &[[u32; 3]],
    positions: &[DVec3],
    r: DVec3,
    centroid: bool,
) -> (f64, DVec3) {
    let v = measure::volume_and_centroid::<f64>(facets, positions, r, centroid);
    (v.volume, v.centroid)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rescale_factor_says_why_there_is_none() {
        assert_eq!(rescale_factor(8.0, 1.0), Ok(Some(2.0)));
        assert_eq!(rescale_factor(-8.0, -1.0), Ok(Some(2.0)));
        assert_eq!(rescale_factor(1.0, -1.0), Err(VolumeFailure::SignChanged));
        assert_eq!(rescale_factor(1.0, 0.0), Err(VolumeFailure::SignChanged));
        assert_eq!(rescale_factor(1.0, f64::NAN), Err(VolumeFailure::NotFinite));
        assert_eq!(rescale_factor(1e300, 1e-300), Err(VolumeFailure::NotFinite));
    }

    #[test]
    fn the_diagonal_is_the_boxes_and_nan_when_a_point_is_not_finite() {
        let p = [DVec3::ZERO, DVec3::new(3.0, 4.0, 0.0), DVec3::new(1.0, 1.0, 12.0)];
        assert_eq!(diagonal(p.par_iter().copied()), 13.0);
        assert!(diagonal([DVec3::ZERO, DVec3::NAN].into_par_iter()).is_nan());
        assert!(has_collapsed(1.0, 1e-7) && !has_collapsed(1.0, 1e-5) && !has_collapsed(1.0, f64::NAN));
        assert_eq!(divergence(1.0, f64::NAN), Some(f64::INFINITY));
        assert_eq!(divergence(1.0, f64::INFINITY), Some(f64::INFINITY));
        assert_eq!(divergence(2.0, 40.0), Some(20.0));
        assert_eq!(divergence(2.0, 2.0 * Status::DIVERGENCE), None);
        assert_eq!(divergence(0.0, 0.0), None);
    }
}
