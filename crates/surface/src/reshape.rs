//! Remeshing and decimation of a [`Surface`]: topology-changing mutations
//! that return a report and the [`VertexMap`] of where each vertex went.

use surface_core::VertexMap;
use surface_remesh::{DecimateOptions, DecimateReport, RemeshOptions, RemeshReport, decimate, remesh};

use crate::{Surface, SurfaceError};

impl Surface {
    /// Remeshes the surface isotropically (see [`surface_remesh::remesh`]):
    /// edges of the target length, feature polylines kept, vertices on the
    /// input. Vertices are renumbered; the map says where each went, and
    /// which are new.
    ///
    /// # Errors
    /// [`SurfaceError::Remesh`] for bad options or a non-manifold input
    /// (naming the edge or vertex); the surface is then unchanged.
    pub fn remesh(&mut self, options: &RemeshOptions) -> Result<(RemeshReport, VertexMap), SurfaceError> {
        self.remesh_observed(options, &mut |_, _| {})
    }

    /// [`Surface::remesh`], telling `progress` each finished iteration and
    /// the total.
    ///
    /// # Errors
    /// As [`Surface::remesh`].
    pub fn remesh_observed(
        &mut self,
        options: &RemeshOptions,
        progress: &mut dyn FnMut(usize, usize),
    ) -> Result<(RemeshReport, VertexMap), SurfaceError> {
        let out = remesh(&self.mesh, options, progress)?;
        *self = Self::from_mesh(self.name.clone(), out.mesh)?;
        Ok((out.report, out.map))
    }

    /// Decimates the surface by quadric edge collapse (see
    /// [`surface_remesh::decimate`]). Vertices are renumbered; the map says
    /// where each kept vertex went.
    ///
    /// # Errors
    /// [`SurfaceError::Remesh`] for bad options or a non-manifold input;
    /// the surface is then unchanged.
    pub fn decimate(
        &mut self,
        options: &DecimateOptions,
    ) -> Result<(DecimateReport, VertexMap), SurfaceError> {
        self.decimate_observed(options, &mut |_, _| {})
    }

    /// [`Surface::decimate`], telling `progress` the facets removed so far
    /// and the number to remove.
    ///
    /// # Errors
    /// As [`Surface::decimate`].
    pub fn decimate_observed(
        &mut self,
        options: &DecimateOptions,
        progress: &mut dyn FnMut(usize, usize),
    ) -> Result<(DecimateReport, VertexMap), SurfaceError> {
        let out = decimate(&self.mesh, options, progress)?;
        *self = Self::from_mesh(self.name.clone(), out.mesh)?;
        Ok((out.report, out.map))
    }
}
