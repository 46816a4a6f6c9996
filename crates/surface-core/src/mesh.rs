//! [`Mesh`]: a welded [`VertexPool`] together with its [`Connectivity`].
//!
//! Building returns the queryable structure: there is no "analyse first" step,
//! and a mesh's connectivity always describes its pool.

use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

use glam::{DVec3, Vec3};

use crate::{Connectivity, Csr, Facet, Measures, PoolError, StlFile, VertexMap, VertexPool, WeldOptions};

/// The identity of a mesh's topology (its facets and connectivity): a new
/// one for every mesh built, kept by clones and by
/// [`Mesh::set_positions`]. Structures derived from the topology alone
/// (neighbour orders, smoothing plans) record it to know when they can be
/// reused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TopologyId(u64);

impl TopologyId {
    /// An identity no other mesh of this process has.
    fn fresh() -> Self {
        static NEXT: AtomicU64 = AtomicU64::new(0);
        Self(NEXT.fetch_add(1, Ordering::Relaxed))
    }
}

/// A welded triangle mesh with full connectivity.
///
/// Two meshes compare equal when their pools and connectivities do, whatever
/// their [`TopologyId`]s.
#[derive(Clone, Debug)]
pub struct Mesh {
    /// The vertices and the facet-corner → vertex map.
    pool: VertexPool,
    /// Derived from `pool`, never stale: the fields are private and every
    /// constructor builds both together. It depends on the facets alone, so
    /// a change of positions keeps it.
    connectivity: Connectivity,
    /// Fresh for every facet list built; kept when only positions change.
    topology: TopologyId,
    /// Vertex → the facets using it, built on first need from `pool`'s
    /// facets (so, like `connectivity`, kept when only positions change).
    vertex_facets: OnceLock<Csr>,
    /// Vertex → its neighbours, built on first need from `connectivity`'s
    /// edges.
    vertex_neighbours: OnceLock<Csr>,
}

impl PartialEq for Mesh {
    fn eq(&self, other: &Self) -> bool {
        self.pool == other.pool && self.connectivity == other.connectivity
    }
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
        Self {
            pool,
            connectivity,
            topology: TopologyId::fresh(),
            vertex_facets: OnceLock::new(),
            vertex_neighbours: OnceLock::new(),
        }
    }

    /// Re-welds this mesh's facets with `weld` (exactly or with a
    /// tolerance): vertices at one position (or within the tolerance) merge,
    /// vertices used by no facet are dropped, and the rest are numbered in
    /// order of first use by the facets. The facets keep their order. The
    /// [`VertexMap`] says where each vertex went.
    ///
    /// # Errors
    /// [`PoolError::BadTolerance`].
    pub fn weld(&self, weld: &WeldOptions) -> Result<(Self, VertexMap), PoolError> {
        let facets: Vec<Facet> = self.pool.iter_facets().collect();
        let welded = Self::adopt_facets(&facets, weld)?;
        let map = VertexMap::from_corners(
            self.positions().len(),
            self.facets(),
            welded.facets(),
            welded.positions().len(),
        );
        Ok((welded, map))
    }

    /// Moves the vertices to `positions`, one per vertex in the same order,
    /// keeping the facets, the connectivity and the [`TopologyId`]. Vertices
    /// that come to share a position stay distinct.
    ///
    /// # Errors
    /// [`PoolError::PositionCount`] or [`PoolError::NonFiniteVertex`]; the
    /// mesh is then unchanged.
    pub fn set_positions(&mut self, positions: &[DVec3]) -> Result<(), PoolError> {
        self.pool.set_positions(positions)
    }

    /// The identity of the topology: equal for two meshes only when one is a
    /// clone of the other or came from it by [`set_positions`](Self::set_positions).
    #[must_use]
    pub fn topology_id(&self) -> TopologyId {
        self.topology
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

    /// Vertex → the facets using it, ascending, each once (built on first
    /// call: the commands that only report topology never pay for it).
    #[must_use]
    pub fn vertex_facets(&self) -> &Csr {
        self.vertex_facets
            .get_or_init(|| crate::connectivity::vertex_facets(&self.pool))
    }

    /// Vertex → the vertices sharing an edge with it, ascending (built on
    /// first call).
    #[must_use]
    pub fn vertex_neighbours(&self) -> &Csr {
        self.vertex_neighbours
            .get_or_init(|| crate::connectivity::vertex_neighbours(&self.connectivity))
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
        Measures::of_mesh(self)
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
        self.connectivity.validate(&self.pool)?;
        if self
            .vertex_facets
            .get()
            .is_some_and(|c| *c != crate::connectivity::vertex_facets(&self.pool))
        {
            return Err("vertex facets are stale".into());
        }
        let neighbours = self.vertex_neighbours();
        if neighbours.rows() != self.pool.vertex_count() {
            return Err("neighbour rows are not one per vertex".into());
        }
        for v in 0..neighbours.rows() {
            if neighbours.row(v).windows(2).any(|w| w[0] >= w[1]) {
                return Err(format!("neighbours of vertex {v} are not sorted"));
            }
        }
        Ok(())
    }
}
