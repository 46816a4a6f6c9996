//! Mutations of a [`Surface`], in two kinds.
//!
//! - **Position-only** ([`Surface::set_positions`] and everything built on
//!   it: smoothing and the rigid and affine transforms) keep the facets, the
//!   connectivity and every vertex's index; vertices that come to share a
//!   position stay distinct. Mirroring transforms ([`Surface::mirror`], a
//!   [`Surface::scale`] with an odd number of negative factors) also flip
//!   each facet's winding, in place: the numbering is kept.
//! - **Topology-changing** ([`Surface::sanitize`], [`Surface::weld`],
//!   [`Surface::adopt_facets`]) renumber vertices; the first two return a
//!   [`VertexMap`] saying where each went.
//!
//! Either way, everything derived from the old state is dropped, and a
//! refused call changes nothing.

use std::ops::ControlFlow;

use glam::{DMat3, DVec3};
use surface_core::{Facet, Mesh, SanitizeOptions, SanitizeReport, VertexMap, WeldOptions, sanitize};
use surface_smooth::{
    Curvature, CurvatureOptions, Method, Operators, Progress, SmoothOptions, SmoothReport, Smoother,
    SmootherCache, Status,
};

use crate::derived::Derived;
use crate::surface::out_of_range;
use crate::{Surface, SurfaceError};

/// A smoother of `mesh` taking `cache`; bad parameters are refused first, so
/// that they do not cost the cache.
fn smoother<'m>(
    mesh: &'m Mesh,
    cache: &mut SmootherCache,
    method: &Method,
    options: &SmoothOptions,
) -> Result<Smoother<'m>, SurfaceError> {
    method.validate()?;
    options.validate(mesh.positions().len())?;
    Ok(Smoother::with_cache(mesh, options, std::mem::take(cache))?)
}

/// The error for a transform parameter that is not what it must be.
fn bad(parameter: &'static str, requirement: &'static str) -> SurfaceError {
    SurfaceError::BadTransform {
        parameter,
        requirement,
    }
}

impl Surface {
    /// Every position mapped through `f`, in vertex order.
    fn moved(&self, f: impl Fn(DVec3) -> DVec3) -> Vec<DVec3> {
        self.positions().iter().map(|&q| f(q)).collect()
    }

    /// Moves the vertices to `positions` (one per vertex, in vertex order),
    /// keeping the facets, the connectivity and the numbering; drops only
    /// what depends on positions (measures, tree, pseudo-normals, winding
    /// expansions, the resolved automatic sign).
    ///
    /// # Errors
    /// [`SurfaceError::Mesh`] for a wrong count or a non-finite coordinate,
    /// [`SurfaceError::OutOfRange`] beyond ±3.4e38; the surface is then
    /// unchanged.
    pub fn set_positions(&mut self, positions: &[DVec3]) -> Result<(), SurfaceError> {
        if positions.len() == self.vertex_count()
            && let Some(vertex) = out_of_range(positions)
        {
            return Err(SurfaceError::OutOfRange { vertex });
        }
        self.mesh.set_positions(positions)?;
        self.derived = Derived::default();
        Ok(())
    }

    /// Moves the vertices to `positions` and flips every facet's winding
    /// (corners 1 and 2 swap), keeping the numbering.
    fn set_positions_flipped(&mut self, positions: Vec<DVec3>) -> Result<(), SurfaceError> {
        if let Some(vertex) = out_of_range(&positions) {
            return Err(SurfaceError::OutOfRange { vertex });
        }
        let facets = self.facets().iter().map(|&[a, b, c]| [a, c, b]).collect();
        self.mesh = Mesh::from_indexed(positions, facets)?;
        self.derived = Derived::default();
        self.smoothing = SmootherCache::new();
        Ok(())
    }

    /// Replaces the facets, welding them exactly, and numbers the vertices
    /// afresh in order of first use (FOSSIL's `adopt_facets`): per-vertex
    /// data kept by the caller does not carry over.
    ///
    /// # Errors
    /// [`SurfaceError::Mesh`] or [`SurfaceError::OutOfRange`]; the surface
    /// is then unchanged.
    pub fn adopt_facets(&mut self, facets: &[Facet]) -> Result<(), SurfaceError> {
        let mesh = Mesh::adopt_facets(facets, &WeldOptions::EXACT)?;
        *self = Self::from_mesh(self.name.clone(), mesh)?;
        Ok(())
    }

    /// Smooths the surface: a position-only mutation. Repeated calls on one
    /// topology reuse the smoother's vertex order, neighbour arrays and
    /// buffers (when the pinned vertices are the same), with the results of
    /// a smoother built afresh, bit for bit.
    ///
    /// # Errors
    /// [`SurfaceError::Smooth`] for bad parameters, [`SurfaceError::Diverged`]
    /// for a result that blew up; the surface is then unchanged.
    pub fn smooth(&mut self, method: &Method, options: &SmoothOptions) -> Result<SmoothReport, SurfaceError> {
        self.smooth_observed(method, options, &mut |_| ControlFlow::Continue(()))
    }

    /// [`Surface::smooth`], telling `observe` how far the run has come
    /// (see [`Smoother::smooth_observed`]); when it returns
    /// [`ControlFlow::Break`], the run stops with
    /// [`SmoothError::Interrupted`](surface_smooth::SmoothError::Interrupted)
    /// inside [`SurfaceError::Smooth`] and the surface is unchanged.
    ///
    /// # Errors
    /// As [`Surface::smooth`].
    pub fn smooth_observed(
        &mut self,
        method: &Method,
        options: &SmoothOptions,
        observe: &mut dyn FnMut(Progress) -> ControlFlow<()>,
    ) -> Result<SmoothReport, SurfaceError> {
        let smoother = smoother(&self.mesh, &mut self.smoothing, method, options)?;
        let mut positions = self.mesh.positions().to_vec();
        let result = smoother.smooth_observed(method, &mut positions, observe);
        self.smoothing = smoother.into_cache();
        let report = result?;
        if let Status::Diverged { growth } = report.status {
            return Err(SurfaceError::Diverged { growth });
        }
        self.set_positions(&positions)?;
        Ok(report)
    }

    /// Builds now what smoothing with `method` and `options` needs (the
    /// vertex order, neighbour arrays and buffers of the uniform methods),
    /// so that the next [`smooth`](Self::smooth) with them pays for the
    /// smoothing alone. Changes no position.
    ///
    /// # Errors
    /// [`SurfaceError::Smooth`] for bad parameters.
    pub fn prepare_smoothing(
        &mut self,
        method: &Method,
        options: &SmoothOptions,
    ) -> Result<(), SurfaceError> {
        let smoother = smoother(&self.mesh, &mut self.smoothing, method, options)?;
        smoother.prepare(method);
        self.smoothing = smoother.into_cache();
        Ok(())
    }

    /// Moves every vertex by `offset`: a position-only mutation.
    ///
    /// # Errors
    /// [`SurfaceError::BadTransform`] for a non-finite offset.
    pub fn translate(&mut self, offset: DVec3) -> Result<(), SurfaceError> {
        if !offset.is_finite() {
            return Err(bad("offset", "finite"));
        }
        let p = self.moved(|q| q + offset);
        self.set_positions(&p)
    }

    /// Rotates about `centre` by `rotation` (a rotation matrix: orthonormal,
    /// determinant +1, to 1e-9): a position-only mutation.
    ///
    /// # Errors
    /// [`SurfaceError::BadTransform`] when `rotation` is not a rotation or
    /// `centre` is not finite.
    pub fn rotate(&mut self, rotation: DMat3, centre: DVec3) -> Result<(), SurfaceError> {
        let orthogonal = (rotation.transpose() * rotation - DMat3::IDENTITY)
            .to_cols_array()
            .iter()
            .all(|x| x.abs() < 1e-9);
        if !(orthogonal && (rotation.determinant() - 1.0).abs() < 1e-9) {
            return Err(bad("rotation", "a rotation matrix (orthonormal, determinant +1)"));
        }
        if !centre.is_finite() {
            return Err(bad("centre", "finite"));
        }
        let p = self.moved(|q| centre + rotation * (q - centre));
        self.set_positions(&p)
    }

    /// Scales about `centre` by `factors` per axis, keeping the numbering. An
    /// odd number of negative factors mirrors the surface; each facet's
    /// winding is then flipped so that it keeps facing the same way (outward
    /// stays outward).
    ///
    /// # Errors
    /// [`SurfaceError::BadTransform`] for a zero or non-finite factor or a
    /// non-finite centre.
    pub fn scale(&mut self, factors: DVec3, centre: DVec3) -> Result<(), SurfaceError> {
        if !factors.is_finite() || factors.cmpeq(DVec3::ZERO).any() {
            return Err(bad("factors", "finite and non-zero"));
        }
        if !centre.is_finite() {
            return Err(bad("centre", "finite"));
        }
        let p = self.moved(|q| centre + factors * (q - centre));
        if factors.x * factors.y * factors.z < 0.0 {
            self.set_positions_flipped(p)
        } else {
            self.set_positions(&p)
        }
    }

    /// Mirrors across the plane through `point` with normal `normal`,
    /// keeping the numbering; each facet's winding is flipped so that the
    /// surface keeps facing the same way.
    ///
    /// # Errors
    /// [`SurfaceError::BadTransform`] for a zero or non-finite normal or a
    /// non-finite point.
    pub fn mirror(&mut self, normal: DVec3, point: DVec3) -> Result<(), SurfaceError> {
        let Some(n) = normal.try_normalize() else {
            return Err(bad("normal", "finite and non-zero"));
        };
        if !point.is_finite() {
            return Err(bad("point", "finite"));
        }
        let p = self.moved(|q| q - 2.0 * (q - point).dot(n) * n);
        self.set_positions_flipped(p)
    }

    /// Removes collapsed, degenerate and duplicate facets and orients the
    /// components, as `options` say. Vertices left unused are removed and
    /// the rest keep their relative order; the [`VertexMap`] says where each
    /// vertex went.
    ///
    /// # Errors
    /// [`SurfaceError::Sanitize`] for bad options; the surface is unchanged.
    pub fn sanitize(
        &mut self,
        options: &SanitizeOptions,
    ) -> Result<(SanitizeReport, VertexMap), SurfaceError> {
        let clean = sanitize(&self.mesh, options)?;
        *self = Self::from_mesh(self.name.clone(), clean.mesh)?;
        Ok((clean.report, clean.vertex_map))
    }

    /// Merges vertices closer than `relative` times the bounding-box
    /// diagonal (and vertices at one position), drops vertices used by no
    /// facet, and numbers the rest in order of first use by the facets; the
    /// [`VertexMap`] says where each vertex went.
    ///
    /// # Errors
    /// [`SurfaceError::Mesh`] for a negative or non-finite tolerance; the
    /// surface is unchanged.
    pub fn weld(&mut self, relative: f64) -> Result<VertexMap, SurfaceError> {
        let (welded, map) = self.mesh.weld(&WeldOptions::tolerance(relative))?;
        *self = Self::from_mesh(self.name.clone(), welded)?;
        Ok(map)
    }

    /// Per-vertex mean curvature (signed, positive where the surface bends
    /// away from its outward normal), `None` on the boundary, on non-manifold
    /// edges and vertices, and where a vertex has no area; see
    /// [`surface_smooth::mean_curvature`]. [`CurvatureOptions::DEFAULT`]
    /// divides by mixed Voronoi areas.
    #[must_use]
    pub fn mean_curvature(&self, options: &CurvatureOptions) -> Vec<Option<f64>> {
        surface_smooth::mean_curvature(&self.mesh, options)
    }

    /// Per-vertex Gaussian curvature, `None` where
    /// [`Surface::mean_curvature`] is; see
    /// [`surface_smooth::gaussian_curvature`].
    #[must_use]
    pub fn gaussian_curvature(&self, options: &CurvatureOptions) -> Vec<Option<f64>> {
        surface_smooth::gaussian_curvature(&self.mesh, options)
    }

    /// Per-vertex mean, Gaussian and principal curvatures `κ₁ ≥ κ₂` with the
    /// principal directions, in one pass; see [`surface_smooth::curvature`].
    #[must_use]
    pub fn curvature(&self, options: &CurvatureOptions) -> Vec<Option<Curvature>> {
        surface_smooth::curvature(&self.mesh, options)
    }

    /// The cotangent Laplacian `L` and the lumped mass `M`.
    #[must_use]
    pub fn cotangent_laplacian(&self) -> Operators {
        Operators::new(&self.mesh, SmoothOptions::NONE.degenerate_area)
    }
}
