//! [`VertexMap`]: where each vertex went when a mesh's topology changed.
//!
//! Position-only changes keep every vertex's index, so per-vertex data held
//! next to a mesh stays valid. Changes of topology (removing facets, welding)
//! renumber vertices; they return a `VertexMap` so that the data can be
//! carried across ([`VertexMap::carry`]).

/// For each vertex of a mesh before a topology change, its index after it,
/// or `None` when it was removed.
///
/// ```
/// use surface_core::VertexMap;
///
/// // Vertex 1 was removed; vertices 0 and 2 were merged into new vertex 0.
/// let map = VertexMap::from_new_indices(vec![Some(0), None, Some(0), Some(1)], 2)?;
/// assert_eq!(map.new_index(2), Some(0));
/// assert_eq!(map.carry(&["a", "b", "c", "d"]), Some(vec!["a", "d"]));
/// # Ok::<(), String>(())
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct VertexMap {
    /// Per old vertex: its new index, or `None` when it was removed. Every
    /// new index is below `new_count`.
    new_of_old: Vec<Option<u32>>,
    /// The number of vertices after the change. A new vertex that is the
    /// image of no old vertex was created by the change (a remeshing's edge
    /// splits); [`VertexMap::created`] lists those.
    new_count: usize,
}

impl VertexMap {
    /// The map of a change that kept every vertex where it was.
    #[must_use]
    pub fn identity(vertices: usize) -> Self {
        Self {
            new_of_old: (0..vertices as u32).map(Some).collect(),
            new_count: vertices,
        }
    }

    /// A map from each old vertex's new index.
    ///
    /// # Errors
    /// A message when an index is not below `new_count`.
    pub fn from_new_indices(new_of_old: Vec<Option<u32>>, new_count: usize) -> Result<Self, String> {
        let map = Self {
            new_of_old,
            new_count,
        };
        map.validate()?;
        Ok(map)
    }

    /// The map that matches corner `k` of old facet `f` with corner `k` of
    /// new facet `f` (the two facet lists correspond one to one); old
    /// vertices used by no facet map to `None`.
    pub(crate) fn from_corners(
        old_vertices: usize,
        old_facets: &[[u32; 3]],
        new_facets: &[[u32; 3]],
        new_count: usize,
    ) -> Self {
        debug_assert_eq!(old_facets.len(), new_facets.len());
        let mut new_of_old = vec![None; old_vertices];
        for (old, new) in old_facets.iter().zip(new_facets) {
            for k in 0..3 {
                new_of_old[old[k] as usize] = Some(new[k]);
            }
        }
        let map = Self {
            new_of_old,
            new_count,
        };
        debug_assert_eq!(map.validate(), Ok(()));
        map
    }

    /// The number of vertices before the change.
    #[must_use]
    pub fn old_count(&self) -> usize {
        self.new_of_old.len()
    }

    /// The number of vertices after the change.
    #[must_use]
    pub fn new_count(&self) -> usize {
        self.new_count
    }

    /// Where old vertex `old` went, `None` when it was removed (or when
    /// `old` is not below [`old_count`](Self::old_count)).
    #[must_use]
    pub fn new_index(&self, old: usize) -> Option<usize> {
        self.new_of_old.get(old).copied().flatten().map(|v| v as usize)
    }

    /// The new index of every old vertex, in old order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = Option<usize>> + '_ {
        self.new_of_old.iter().map(|v| v.map(|v| v as usize))
    }

    /// Whether every vertex kept its index.
    #[must_use]
    pub fn is_identity(&self) -> bool {
        self.new_count == self.new_of_old.len()
            && self
                .new_of_old
                .iter()
                .enumerate()
                .all(|(i, v)| *v == Some(i as u32))
    }

    /// The new vertices that are the image of no old vertex (created by the
    /// change), in increasing order.
    #[must_use]
    pub fn created(&self) -> Vec<usize> {
        let mut hit = vec![false; self.new_count];
        for new in self.new_of_old.iter().flatten() {
            hit[*new as usize] = true;
        }
        (0..self.new_count).filter(|&v| !hit[v]).collect()
    }

    /// Per-vertex data carried across the change: each new vertex takes the
    /// value of the lowest-numbered old vertex that went to it. `None` when
    /// `data` does not have one value per old vertex, or when the change
    /// created vertices (see [`VertexMap::carry_or`]).
    #[must_use]
    pub fn carry<T: Clone>(&self, data: &[T]) -> Option<Vec<T>> {
        if data.len() != self.new_of_old.len() {
            return None;
        }
        self.sources()
            .iter()
            .map(|&old| old.and_then(|old| data.get(old).cloned()))
            .collect()
    }

    /// [`VertexMap::carry`], giving `created` to each vertex the change
    /// created. `None` when `data` does not have one value per old vertex.
    #[must_use]
    pub fn carry_or<T: Clone>(&self, data: &[T], created: T) -> Option<Vec<T>> {
        if data.len() != self.new_of_old.len() {
            return None;
        }
        let carried = self
            .sources()
            .iter()
            .map(|&old| old.map_or_else(|| created.clone(), |old| data[old].clone()))
            .collect();
        Some(carried)
    }

    /// Per new vertex, the lowest-numbered old vertex that went to it.
    fn sources(&self) -> Vec<Option<usize>> {
        let mut source = vec![None; self.new_count];
        for (old, new) in self.new_of_old.iter().enumerate().rev() {
            if let Some(new) = new {
                source[*new as usize] = Some(old);
            }
        }
        source
    }

    /// Checks the invariants documented on the fields.
    ///
    /// # Errors
    /// A message naming the first broken invariant.
    pub fn validate(&self) -> Result<(), String> {
        for (old, new) in self.new_of_old.iter().enumerate() {
            if let Some(new) = *new
                && new as usize >= self.new_count
            {
                return Err(format!(
                    "old vertex {old} maps to {new}, beyond {}",
                    self.new_count
                ));
            }
        }
        Ok(())
    }
}
