//! Queries of a [`Surface`]: closest points, distances, signed distances,
//! winding numbers and inside tests, for one point and for batches.
//!
//! Each builds only what it needs, once per state: the tree for closest
//! points and unsigned distances; with it the pseudo-normals for
//! pseudo-normal signs, or the winding-number expansions for winding
//! numbers and winding-number signs. Batches run in parallel and give, for
//! every point, exactly what the single call gives.

use glam::DVec3;
use surface_bvh::{ClosestPoint, SignMethod, SignOptions, SignedClosestPoint, WindingAccuracy};

use crate::{Surface, SurfaceError};

/// Fails unless `out` has one slot per point.
fn check_len(points: usize, out: usize) -> Result<(), SurfaceError> {
    if points == out {
        Ok(())
    } else {
        Err(SurfaceError::LengthMismatch { points, out })
    }
}

impl Surface {
    /// Fails when a distance cannot be had for every point: no facets, or a
    /// point that is not finite.
    fn check_distance_points(&self, points: &[DVec3]) -> Result<(), SurfaceError> {
        if self.facet_count() == 0 {
            return Err(SurfaceError::EmptySurface);
        }
        match points.iter().position(|p| !p.is_finite()) {
            Some(index) => Err(SurfaceError::NonFinitePoint { index }),
            None => Ok(()),
        }
    }

    /// The closest point of the surface to `p` (`None` for a surface without
    /// facets or a non-finite `p`). Builds the tree alone.
    #[must_use]
    pub fn closest_point(&self, p: DVec3) -> Option<ClosestPoint> {
        self.derived.bvh(&self.mesh).closest_point(p)
    }

    /// The unsigned distance from `p` to the surface (`None` as for
    /// [`closest_point`](Self::closest_point)).
    #[must_use]
    pub fn distance(&self, p: DVec3) -> Option<f64> {
        self.closest_point(p).map(|c| c.distance())
    }

    /// The signed distance (negative inside) with [`SignOptions::AUTO`]:
    /// pseudo-normal signs on a closed, oriented surface (reversed when it
    /// faces inward), fast winding-number signs otherwise (the choice is made
    /// once per state).
    #[must_use]
    pub fn signed_distance(&self, p: DVec3) -> Option<f64> {
        self.signed_distance_with(p, &SignOptions::AUTO)
    }

    /// The signed distance with explicit sign options.
    #[must_use]
    pub fn signed_distance_with(&self, p: DVec3, options: &SignOptions) -> Option<f64> {
        self.signed_closest_point_with(p, options)
            .map(|s| s.signed_distance)
    }

    /// The signed distance with the closest point it comes from, with
    /// explicit sign options.
    #[must_use]
    pub fn signed_closest_point_with(&self, p: DVec3, options: &SignOptions) -> Option<SignedClosestPoint> {
        let method = self.sign_method(options.method);
        self.derived
            .signed(&self.mesh, method, options.winding)
            .signed_closest_point(p)
    }

    /// What `method` resolves to on this surface: [`SignMethod::Auto`]
    /// becomes [`SignMethod::PseudoNormal`],
    /// [`SignMethod::ReversedPseudoNormal`] or [`SignMethod::WindingNumber`]
    /// (decided once per state); the others are returned as they are.
    #[must_use]
    pub fn sign_method(&self, method: SignMethod) -> SignMethod {
        self.derived.resolve(&self.mesh, method)
    }

    /// The generalized winding number at `p` (fast, β = 2): about 1 inside
    /// a closed outward surface, 0 outside. NaN for a non-finite `p`.
    #[must_use]
    pub fn winding_number(&self, p: DVec3) -> f64 {
        self.winding_number_with(p, WindingAccuracy::FAST)
    }

    /// The generalized winding number at `p` with an explicit accuracy.
    #[must_use]
    pub fn winding_number_with(&self, p: DVec3, accuracy: WindingAccuracy) -> f64 {
        self.derived.winding(&self.mesh).winding_number(p, accuracy)
    }

    /// Whether `p` is inside (fast winding number above 0.5): robust on open
    /// and non-manifold surfaces, where ray parity fails.
    #[must_use]
    pub fn is_inside(&self, p: DVec3) -> bool {
        self.derived.winding(&self.mesh).is_inside(p)
    }

    /// [`closest_point`](Self::closest_point) of every point, in parallel.
    #[must_use]
    pub fn closest_points(&self, points: &[DVec3]) -> Vec<Option<ClosestPoint>> {
        let mut out = vec![None; points.len()];
        self.closest_points_into(points, &mut out)
            .expect("one slot per point");
        out
    }

    /// [`closest_point`](Self::closest_point) of every point into `out`, in
    /// parallel.
    ///
    /// # Errors
    /// [`SurfaceError::LengthMismatch`] unless `out` has one slot per point;
    /// `out` is then untouched.
    pub fn closest_points_into(
        &self,
        points: &[DVec3],
        out: &mut [Option<ClosestPoint>],
    ) -> Result<(), SurfaceError> {
        check_len(points.len(), out.len())?;
        self.derived
            .bvh(&self.mesh)
            .closest_points(points, out)
            .expect("lengths checked");
        Ok(())
    }

    /// [`distance`](Self::distance) of every point, in parallel.
    ///
    /// # Errors
    /// [`SurfaceError::EmptySurface`] or [`SurfaceError::NonFinitePoint`]
    /// (the first such point), when some point has no distance.
    pub fn distances(&self, points: &[DVec3]) -> Result<Vec<f64>, SurfaceError> {
        let mut out = vec![0.0; points.len()];
        self.distances_into(points, &mut out)?;
        Ok(out)
    }

    /// [`distance`](Self::distance) of every point into `out`, in parallel.
    ///
    /// # Errors
    /// As [`distances`](Self::distances), and
    /// [`SurfaceError::LengthMismatch`]; `out` is then untouched.
    pub fn distances_into(&self, points: &[DVec3], out: &mut [f64]) -> Result<(), SurfaceError> {
        check_len(points.len(), out.len())?;
        self.check_distance_points(points)?;
        let closest = self.closest_points(points);
        for (o, c) in out.iter_mut().zip(&closest) {
            *o = c.expect("finite points on a surface with facets").distance();
        }
        Ok(())
    }

    /// [`signed_closest_point_with`](Self::signed_closest_point_with) of
    /// every point, in parallel.
    #[must_use]
    pub fn signed_closest_points(
        &self,
        points: &[DVec3],
        options: &SignOptions,
    ) -> Vec<Option<SignedClosestPoint>> {
        let mut out = vec![None; points.len()];
        self.signed_closest_points_into(points, options, &mut out)
            .expect("one slot per point");
        out
    }

    /// [`signed_closest_point_with`](Self::signed_closest_point_with) of
    /// every point into `out`, in parallel.
    ///
    /// # Errors
    /// [`SurfaceError::LengthMismatch`] unless `out` has one slot per point;
    /// `out` is then untouched.
    pub fn signed_closest_points_into(
        &self,
        points: &[DVec3],
        options: &SignOptions,
        out: &mut [Option<SignedClosestPoint>],
    ) -> Result<(), SurfaceError> {
        check_len(points.len(), out.len())?;
        let method = self.sign_method(options.method);
        self.derived
            .signed(&self.mesh, method, options.winding)
            .signed_closest_points(points, out)
            .expect("lengths checked");
        Ok(())
    }

    /// [`signed_distance_with`](Self::signed_distance_with) of every point,
    /// in parallel.
    ///
    /// # Errors
    /// [`SurfaceError::EmptySurface`] or [`SurfaceError::NonFinitePoint`]
    /// (the first such point), when some point has no distance.
    pub fn signed_distances(
        &self,
        points: &[DVec3],
        options: &SignOptions,
    ) -> Result<Vec<f64>, SurfaceError> {
        let mut out = vec![0.0; points.len()];
        self.signed_distances_into(points, options, &mut out)?;
        Ok(out)
    }

    /// [`signed_distance_with`](Self::signed_distance_with) of every point
    /// into `out`, in parallel.
    ///
    /// # Errors
    /// As [`signed_distances`](Self::signed_distances), and
    /// [`SurfaceError::LengthMismatch`]; `out` is then untouched.
    pub fn signed_distances_into(
        &self,
        points: &[DVec3],
        options: &SignOptions,
        out: &mut [f64],
    ) -> Result<(), SurfaceError> {
        check_len(points.len(), out.len())?;
        self.check_distance_points(points)?;
        let signed = self.signed_closest_points(points, options);
        for (o, s) in out.iter_mut().zip(&signed) {
            *o = s.expect("finite points on a surface with facets").signed_distance;
        }
        Ok(())
    }

    /// [`winding_number_with`](Self::winding_number_with) of every point, in
    /// parallel.
    #[must_use]
    pub fn winding_numbers(&self, points: &[DVec3], accuracy: WindingAccuracy) -> Vec<f64> {
        let mut out = vec![0.0; points.len()];
        self.winding_numbers_into(points, accuracy, &mut out)
            .expect("one slot per point");
        out
    }

    /// [`winding_number_with`](Self::winding_number_with) of every point into
    /// `out`, in parallel.
    ///
    /// # Errors
    /// [`SurfaceError::LengthMismatch`] unless `out` has one slot per point;
    /// `out` is then untouched.
    pub fn winding_numbers_into(
        &self,
        points: &[DVec3],
        accuracy: WindingAccuracy,
        out: &mut [f64],
    ) -> Result<(), SurfaceError> {
        check_len(points.len(), out.len())?;
        self.derived
            .winding(&self.mesh)
            .winding_numbers(points, accuracy, out)
            .expect("lengths checked");
        Ok(())
    }

    /// [`is_inside`](Self::is_inside) of every point, in parallel.
    #[must_use]
    pub fn contains(&self, points: &[DVec3]) -> Vec<bool> {
        let mut out = vec![false; points.len()];
        self.contains_into(points, &mut out).expect("one slot per point");
        out
    }

    /// [`is_inside`](Self::is_inside) of every point into `out`, in parallel.
    ///
    /// # Errors
    /// [`SurfaceError::LengthMismatch`] unless `out` has one slot per point;
    /// `out` is then untouched.
    pub fn contains_into(&self, points: &[DVec3], out: &mut [bool]) -> Result<(), SurfaceError> {
        check_len(points.len(), out.len())?;
        let w = self.winding_numbers(points, WindingAccuracy::FAST);
        for (o, w) in out.iter_mut().zip(w) {
            *o = w > 0.5;
        }
        Ok(())
    }
}
