//! [`RemeshError`]: why a mesh cannot be edited, remeshed or decimated.

use surface_core::PoolError;

/// Why an [`EditMesh`](crate::EditMesh) could not be built, or a remeshing
/// or decimation could not run. The input is never changed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RemeshError {
    /// A facet uses one vertex twice; `sanitize` removes such facets.
    #[error("facet {facet} has a repeated vertex (no area to remesh); sanitize the mesh first")]
    CollapsedFacet {
        /// The facet's index in the input.
        facet: usize,
    },
    /// An edge is shared by more than two facets.
    #[error("edge {}-{} is shared by {facets} facets; only manifold meshes can be edited", edge[0], edge[1])]
    NonManifoldEdge {
        /// The edge's two vertices in the input.
        edge: [u32; 2],
        /// How many facets share it.
        facets: usize,
    },
    /// Two facets run along an edge the same way: the orientation flips there.
    #[error("facets on both sides of edge {}-{} run along it the same way; orient the mesh first", edge[0], edge[1])]
    MisorientedEdge {
        /// The edge's two vertices in the input.
        edge: [u32; 2],
    },
    /// A vertex's facets form more than one fan (two cones touching at a
    /// point).
    #[error("vertex {vertex} joins facets that form more than one fan (a non-manifold vertex)")]
    NonManifoldVertex {
        /// The vertex's index in the input.
        vertex: usize,
    },
    /// More facets than 32-bit half-edge indices can number.
    #[error("{facets} facets are more than an editable mesh can index")]
    TooLarge {
        /// The number of facets asked for.
        facets: usize,
    },
    /// An option is out of its range.
    #[error("{option} must be {requirement}")]
    BadOption {
        /// The option's name.
        option: &'static str,
        /// What it must be.
        requirement: &'static str,
    },
    /// The target edge length would make more facets than allowed.
    #[error(
        "a target edge length of {length} would make about {expected} facets, more than the limit of {limit}; \
         choose a longer edge"
    )]
    TooFine {
        /// The target edge length.
        length: f64,
        /// About how many facets it would make.
        expected: f64,
        /// The limit.
        limit: usize,
    },
    /// The mesh has no facets.
    #[error("the mesh has no facets")]
    Empty,
    /// The result could not be made into a mesh.
    #[error(transparent)]
    Mesh(PoolError),
    /// The spatial index of the input could not be built.
    #[error("the input's spatial index could not be built: {0}")]
    Tree(String),
    /// A broken internal invariant (a bug; please report it).
    #[error("internal error: {0}")]
    Internal(String),
}
