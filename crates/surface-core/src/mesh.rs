//! [`Mesh`]: a welded [`VertexPool`] together with its [`Connectivity`].
//!
//! Building returns the queryable structure: there is no "analyse first" step,
//! and a mesh's connectivity always describes its pool.

use glam::{DVec3, Vec3};

use crate::{Connectivity, Facet, Measures, PoolError, StlFile, VertexPool, WeldOptions};

/// A welded triangle mesh with full connectivity.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    /// The vertices and the facet-corner → vertex map.
    pool: VertexPool,
    /// Derived from `pool`, never stale: the fields are private and every
    /// constructor builds both together.
    connectivity: Connectivity,
}

impl Mesh {
    /// Builds everything from a list of facets: welding, then connectivity
    /// (FOSSIL's `adopt_facets`).
    ///
    /// # Errors
    /// [`PoolError`] for non-finite coordinates or too many facets.
    pub fn adopt_facets(facets: &[Facet], weld: &WeldOptions) -> Result<Self, PoolError> {
        Ok(Self::from_pool(VertexPool::weld(facets, weld)?))
    }

    /// Builds everything from the `f32` facets of an STL file.
    ///
    /// # Errors
    /// [`PoolError`] for non-finite coordinates or too many facets.
    pub fn adopt_stl_facets(facets: &[[Vec3; 3]], weld: &WeldOptions) -> Result<Self, PoolError> {
        Ok(Self::from_pool(VertexPool::weld_f32(facets, weld)?))
    }

    /// Builds everything from an STL file's facets.
    ///
    /// # Errors
    /// [`PoolError`] for too many facets (a read file has only finite ones).
    pub fn from_stl(stl: &StlFile, weld: &WeldOptions) -> Result<Self, PoolError> {
        Self::adopt_stl_facets(&stl.facets, weld)
    }

    /// Builds from shared positions and index triples, as given (no welding;
    /// use [`Mesh::weld`] afterwards to merge coincident vertices).
    ///
    /// # Errors
    /// [`PoolError`] for non-finite positions or out-of-range indices.
    pub fn from_indexed(positions: Vec<DVec3>, facets: Vec<[u32; 3]>) -> Result<Self, PoolError> {
        Ok(Self::from_pool(VertexPool::from_indexed(positions, facets)?))
    }

    /// Derives the connectivity of a pool.
    #[must_use]
    pub fn from_pool(pool: VertexPool) -> Self {
        let connectivity = Connectivity::new(&pool);
        Self { pool, connectivity }
    }

    /// Re-welds this mesh's facets with `weld` (exactly or with a tolerance).
    ///
    /// # Errors
    /// [`PoolError::BadTolerance`].
    pub fn weld(&self, weld: &WeldOptions) -> Result<Self, PoolError> {
        let facets: Vec<Facet> = self.pool.iter_facets().collect();
        Self::adopt_facets(&facets, weld)
    }

    /// The vertex pool.
    #[must_use]
    pub fn pool(&self) -> &VertexPool {
        &self.pool
    }

    /// The connectivity.
    #[must_use]
    pub fn connectivity(&self) -> &Connectivity {
        &self.connectivity
    }

    /// The vertex positions.
    #[must_use]
    pub fn positions(&self) -> &[DVec3] {
        self.pool.positions()
    }

    /// The facets as vertex-index triples.
    #[must_use]
    pub fn facets(&self) -> &[[u32; 3]] {
        self.pool.facets()
    }

    /// Facet `i` with its corner positions.
    #[must_use]
    pub fn facet(&self, i: usize) -> Facet {
        self.pool.facet(i)
    }

    /// Every measure (area, volume, centroid, box, degenerate counts).
    #[must_use]
    pub fn measures(&self) -> Measures {
        Measures::of(&self.pool)
    }

    /// Takes the mesh apart.
    #[must_use]
    pub fn into_pool(self) -> VertexPool {
        self.pool
    }

    /// Checks the invariants of the pool and of the connectivity against it.
    ///
    /// # Errors
    /// A message naming the first broken invariant.
    pub fn validate(&self) -> Result<(), String> {
        self.pool.validate()?;
        if self.connectivity != Connectivity::new(&self.pool) {
            return Err("connectivity is stale".into());
        }
        self.connectivity.validate(&self.pool)
    }
}
