//! [`Surface`]: a mesh and its derived structures, always coherent.

use glam::DVec3;
use surface_core::{Aabb, Facet, Measures, Mesh, WeldOptions};

use surface_smooth::SmootherCache;

use crate::derived::Derived;
use crate::{Prepare, SurfaceError};

/// A triangle surface: the welded mesh, its connectivity, and the structures
/// derived from them, each built on first need and on its own (measures,
/// tree, pseudo-normals, winding-number expansions, the resolved automatic
/// sign); [`Surface::prepare`] builds chosen ones eagerly.
///
/// Vertex numbering is part of the API. Position-only mutations
/// ([`set_positions`](Surface::set_positions), [`smooth`](Surface::smooth),
/// [`translate`](Surface::translate), [`rotate`](Surface::rotate),
/// [`scale`](Surface::scale), [`mirror`](Surface::mirror)) keep every
/// vertex's index, so per-vertex data held beside the surface stays valid;
/// mutations that change the topology ([`sanitize`](Surface::sanitize),
/// [`weld`](Surface::weld)) return a [`VertexMap`](surface_core::VertexMap)
/// saying where each vertex went.
#[derive(Debug)]
pub struct Surface {
    /// The solid name kept for saving.
    pub(crate) name: String,
    /// The welded mesh with its connectivity; every coordinate within
    /// ±[`RANGE`].
    pub(crate) mesh: Mesh,
    /// Derived from `mesh`'s current positions; replaced by every mutation.
    pub(crate) derived: Derived,
    /// What the last smoothing run built for `mesh`'s topology (vertex
    /// order, neighbour arrays, buffers), for the next run to reuse; kept by
    /// position-only mutations, emptied when the topology changes.
    pub(crate) smoothing: SmootherCache,
}

/// The largest coordinate the spatial tree's `f32` boxes hold.
pub(crate) const RANGE: f64 = f32::MAX as f64;

/// The first vertex with a coordinate beyond ±[`RANGE`].
pub(crate) fn out_of_range(positions: &[DVec3]) -> Option<usize> {
    positions.iter().position(|p| p.abs().max_element() > RANGE)
}

impl Surface {
    /// A surface from facets (welded exactly): FOSSIL's `adopt_facets`.
    ///
    /// # Errors
    /// [`SurfaceError::Mesh`] or [`SurfaceError::OutOfRange`].
    pub fn from_facets(facets: &[Facet]) -> Result<Self, SurfaceError> {
        Self::from_mesh(String::new(), Mesh::adopt_facets(facets, &WeldOptions::EXACT)?)
    }

    /// A surface from shared positions and index triples, numbered as given
    /// (no welding).
    ///
    /// # Errors
    /// [`SurfaceError::Mesh`] or [`SurfaceError::OutOfRange`].
    pub fn from_indexed(positions: Vec<DVec3>, facets: Vec<[u32; 3]>) -> Result<Self, SurfaceError> {
        Self::from_mesh(String::new(), Mesh::from_indexed(positions, facets)?)
    }

    /// A surface from a built mesh, numbered as the mesh is.
    ///
    /// # Errors
    /// [`SurfaceError::OutOfRange`] when a coordinate exceeds ±3.4e38.
    pub fn from_mesh(name: String, mesh: Mesh) -> Result<Self, SurfaceError> {
        if let Some(vertex) = out_of_range(mesh.positions()) {
            return Err(SurfaceError::OutOfRange { vertex });
        }
        Ok(Self {
            name,
            mesh,
            derived: Derived::default(),
            smoothing: SmootherCache::new(),
        })
    }

    /// Builds the structures `what` names now, rather than on first need,
    /// so that a solver pays for them before its time loop. Queries give the
    /// same results either way.
    pub fn prepare(&self, what: &Prepare) {
        self.derived.prepare(&self.mesh, what);
    }

    /// The welded mesh (pool and connectivity).
    #[must_use]
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// The solid name used when saving.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Sets the solid name used when saving.
    pub fn set_name(&mut self, name: impl Into<String>) {
        self.name = name.into();
    }

    /// The vertex positions.
    #[must_use]
    pub fn positions(&self) -> &[DVec3] {
        self.mesh.positions()
    }

    /// The facets as vertex-index triples.
    #[must_use]
    pub fn facets(&self) -> &[[u32; 3]] {
        self.mesh.facets()
    }

    /// The number of vertices.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.mesh.positions().len()
    }

    /// The number of facets.
    #[must_use]
    pub fn facet_count(&self) -> usize {
        self.mesh.facets().len()
    }

    /// Every measure at once (computed once per state).
    #[must_use]
    pub fn measures(&self) -> &Measures {
        self.derived.measures(&self.mesh)
    }

    /// The signed enclosed volume (meaningful when closed and oriented).
    #[must_use]
    pub fn volume(&self) -> f64 {
        self.measures().volume
    }

    /// The surface area.
    #[must_use]
    pub fn area(&self) -> f64 {
        self.measures().area
    }

    /// The area-weighted centroid of the surface.
    #[must_use]
    pub fn centroid(&self) -> DVec3 {
        self.measures().centroid
    }

    /// The bounding box, `None` when there are no vertices.
    #[must_use]
    pub fn bounding_box(&self) -> Option<Aabb> {
        self.measures().bounding_box
    }

    /// No boundary or non-manifold edges and no collapsed facets.
    #[must_use]
    pub fn is_closed(&self) -> bool {
        self.mesh.connectivity().is_closed()
    }

    /// No edge used by three or more facets.
    #[must_use]
    pub fn is_manifold(&self) -> bool {
        self.mesh.connectivity().is_manifold()
    }

    /// Consistent winding across every two-facet edge.
    #[must_use]
    pub fn is_oriented(&self) -> bool {
        self.mesh.connectivity().is_oriented()
    }
}
