//! [`SmootherCache`]: what a [`Smoother`] keeps between runs on one
//! topology, so that a holder of a mesh can keep it between calls and a
//! later smoother skips the set-up.

use std::fmt;
use std::sync::{Mutex, OnceLock};

use surface_core::{DegenerateRule, Mesh, TopologyId};

use super::Smoother;
use crate::SmoothError;
use crate::SmoothOptions;
use crate::constraints::pins;
use crate::uniform::{Limits, MAX_VERTICES, Uniform, Work};

/// The arrays and buffers a [`Smoother`] built for one topology and one set
/// of pinned vertices, owned, to hand to the next smoother of that topology
/// ([`Smoother::with_cache`], [`Smoother::into_cache`]).
///
/// What it keeps depends on the facets and the pins alone: the vertex order
/// and neighbour arrays of the uniform methods, and their working buffers.
/// Everything that depends on the positions (the degenerate-area threshold
/// from the bounding box, the volume, the feature-angle pins) is computed
/// again by every smoother, so a smoother built with a cache gives the bits
/// of one built without. It is `Send` and `Sync`, and `Default` is empty.
///
/// ```
/// use surface_core::{Mesh, glam::DVec3};
/// use surface_smooth::{Method, SmoothOptions, Smoother, SmootherCache};
///
/// let p = vec![DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z * 3.0, -DVec3::Z];
/// let f = vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
/// let mut mesh = Mesh::from_indexed(p, f)?;
/// let mut cache = SmootherCache::default();
/// for _ in 0..3 {
///     let smoother = Smoother::with_cache(&mesh, &SmoothOptions::NONE, cache)?;
///     let mut positions = mesh.positions().to_vec();
///     smoother.smooth(&Method::default(), &mut positions)?;
///     cache = smoother.into_cache();
///     mesh.set_positions(&positions)?; // the same topology: the cache stays valid
/// }
/// assert_eq!(cache.topology(), Some(mesh.topology_id()));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Default)]
pub struct SmootherCache {
    /// The topology the rest was built for; `None` for an empty cache, whose
    /// other fields are then empty too.
    topology: Option<TopologyId>,
    /// Original vertex index → whether it stays in place, as the smoother
    /// that filled the cache found them: one entry per vertex of
    /// `topology`. `uniform`'s per-vertex flags were built from it.
    pinned: Vec<bool>,
    /// The uniform-Laplacian arrays for `topology` and `pinned`, if a run
    /// or [`Smoother::prepare`] built them.
    uniform: Option<Uniform>,
    /// The working buffers of the uniform methods: two engine-order position
    /// buffers of one entry per vertex, and the sweeps' rings (each plan
    /// checks their length before using them). Only present with `uniform`.
    work: Option<Work>,
}

impl SmootherCache {
    /// An empty cache, the same as `SmootherCache::default()`.
    #[must_use]
    pub const fn new() -> Self {
        Self {
            topology: None,
            pinned: Vec::new(),
            uniform: None,
            work: None,
        }
    }

    /// The topology it was filled for, `None` when it is empty.
    #[must_use]
    pub fn topology(&self) -> Option<TopologyId> {
        self.topology
    }

    /// Whether it holds the uniform-Laplacian arrays (it does once a smoother
    /// of the topology ran an explicit or Taubin method, or prepared one).
    #[must_use]
    pub fn holds_arrays(&self) -> bool {
        self.uniform.is_some()
    }

    /// Its arrays and buffers, if it was filled for `topology` with exactly
    /// `pinned`; else nothing (and the cache is dropped).
    fn take_for(self, topology: TopologyId, pinned: &[bool]) -> (Option<Uniform>, Option<Work>) {
        if self.topology == Some(topology) && self.pinned == pinned {
            (self.uniform, self.work)
        } else {
            (None, None)
        }
    }
}

impl fmt::Debug for SmootherCache {
    /// A summary: the arrays themselves are megabytes.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("SmootherCache")
            .field("topology", &self.topology)
            .field("vertices", &self.pinned.len())
            .field("pinned", &self.pinned.iter().filter(|&&p| p).count())
            .field("arrays", &self.uniform.is_some())
            .field("buffers", &self.work.is_some())
            .finish()
    }
}

impl<'m> Smoother<'m> {
    /// [`Smoother::new`], reusing what `cache` holds when it was filled for
    /// this mesh's topology ([`Mesh::topology_id`]) with the same pinned
    /// vertices as `options` give at the mesh's current positions; otherwise
    /// the cache is dropped and the smoother starts afresh. Either way the
    /// results are those of [`Smoother::new`], bit for bit.
    ///
    /// Pins from a feature angle depend on the positions: when they changed,
    /// the arrays are built again. A mesh rebuilt from the same facets has
    /// another topology identity, and does not reuse the cache either.
    ///
    /// # Errors
    /// [`SmoothError`] for an empty surface or bad options, as
    /// [`Smoother::new`]; the cache is then dropped (check the options with
    /// [`SmoothOptions::validate`] first to keep it on bad options).
    pub fn with_cache(
        mesh: &'m Mesh,
        options: &SmoothOptions,
        cache: SmootherCache,
    ) -> Result<Self, SmoothError> {
        if mesh.facets().is_empty() {
            return Err(SmoothError::EmptySurface);
        }
        let vertices = mesh.positions().len();
        if vertices > MAX_VERTICES {
            return Err(SmoothError::TooManyVertices {
                vertices,
                limit: MAX_VERTICES,
            });
        }
        options.validate(vertices)?;
        let pinned = pins(mesh, options);
        let (uniform, work) = cache.take_for(mesh.topology_id(), &pinned);
        debug_assert!(uniform.as_ref().is_none_or(|u| u.vertex_count() == vertices));
        let reused = uniform.is_some();
        Ok(Self {
            mesh,
            options: options.clone(),
            pinned,
            rule: DegenerateRule::of_points(options.degenerate_area, mesh.positions()),
            uniform: uniform.map_or_else(OnceLock::new, OnceLock::from),
            work: Mutex::new(work),
            limits: Limits::DEFAULT,
            reused,
        })
    }

    /// What this smoother built, for the next one of the same topology
    /// ([`Smoother::with_cache`]).
    #[must_use]
    pub fn into_cache(self) -> SmootherCache {
        let uniform = self.uniform.into_inner();
        let work = self
            .work
            .into_inner()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .filter(|_| uniform.is_some());
        SmootherCache {
            topology: Some(self.mesh.topology_id()),
            pinned: self.pinned,
            uniform,
            work,
        }
    }

    /// Whether [`Smoother::with_cache`] took the uniform-Laplacian arrays
    /// from its cache rather than leaving them to be built (always `false`
    /// for [`Smoother::new`]).
    #[must_use]
    pub fn reused_cache(&self) -> bool {
        self.reused
    }
}

#[cfg(test)]
mod tests {
    use surface_testkit::uv_sphere;

    use super::*;
    use crate::{Method, Taubin};

    #[test]
    fn a_reused_cache_holds_the_arrays_a_fresh_smoother_builds() {
        let mesh = uv_sphere(40, 60);
        let options = SmoothOptions::NONE;
        let first = Smoother::new(&mesh, &options).unwrap();
        first.prepare(&Method::Taubin(Taubin::DEFAULT));
        let cache = first.into_cache();
        assert!(cache.holds_arrays());
        let again = Smoother::with_cache(&mesh, &options, cache).unwrap();
        assert!(again.reused_cache());
        let fresh = Uniform::new(&mesh, &again.pinned);
        assert_eq!(again.uniform().validate(), Ok(()));
        assert!(format!("{:?}", again.uniform()) == format!("{fresh:?}"));
    }
}
