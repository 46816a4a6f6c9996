//! What a [`Surface`](crate::Surface) derives from its mesh, each piece
//! built on first need and on its own, and [`Prepare`] to build chosen
//! pieces eagerly.

use std::sync::{Arc, OnceLock};

use surface_bvh::{Bvh, PseudoNormals, SignMethod, SignedDistance, WindingAccuracy, WindingNumbers};
use surface_core::{Measures, Mesh};

/// Structures derived from a mesh's positions, each built once on first
/// need. A mutation replaces the whole set (`Derived::default()`), so
/// nothing here can describe old positions.
#[derive(Debug, Default)]
pub(crate) struct Derived {
    /// Area, volume, centroid, box and degenerate counts.
    measures: OnceLock<Measures>,
    /// The tree: all that unsigned distances and closest points need.
    bvh: OnceLock<Arc<Bvh>>,
    /// Pseudo-normals, for pseudo-normal signs only.
    normals: OnceLock<Arc<PseudoNormals>>,
    /// Winding-number expansions over the same tree, for winding numbers
    /// (and winding-number signs) only.
    winding: OnceLock<Arc<WindingNumbers>>,
    /// [`SignMethod::Auto`] resolved on this mesh (never `Auto`).
    auto_sign: OnceLock<SignMethod>,
    /// Signed distances with pseudo-normal signs, sharing `bvh` and `normals`.
    pseudo_signed: OnceLock<SignedDistance>,
    /// The same with reversed pseudo-normal signs (inward-facing surfaces).
    reversed_signed: OnceLock<SignedDistance>,
    /// Signed distances with fast winding-number signs, sharing `winding`.
    winding_signed: OnceLock<SignedDistance>,
}

impl Derived {
    pub(crate) fn measures(&self, mesh: &Mesh) -> &Measures {
        self.measures.get_or_init(|| mesh.measures())
    }

    pub(crate) fn bvh(&self, mesh: &Mesh) -> &Arc<Bvh> {
        self.bvh.get_or_init(|| {
            // Every constructor and mutation of `Surface` keeps coordinates
            // within the f32 range, the tree's only failure.
            Arc::new(Bvh::new(mesh).expect("coordinates are checked against the tree's range"))
        })
    }

    pub(crate) fn normals(&self, mesh: &Mesh) -> &Arc<PseudoNormals> {
        self.normals.get_or_init(|| Arc::new(PseudoNormals::new(mesh)))
    }

    pub(crate) fn winding(&self, mesh: &Mesh) -> &Arc<WindingNumbers> {
        self.winding
            .get_or_init(|| Arc::new(WindingNumbers::from_shared_bvh(Arc::clone(self.bvh(mesh)))))
    }

    /// `method` with `Auto` resolved (once per state).
    pub(crate) fn resolve(&self, mesh: &Mesh, method: SignMethod) -> SignMethod {
        match method {
            SignMethod::Auto => *self.auto_sign.get_or_init(|| SignMethod::Auto.resolve(mesh)),
            other => other,
        }
    }

    /// Signed distances for a resolved method (not `Auto`) at `accuracy`:
    /// the cached ones for pseudo-normals and fast winding numbers, a new
    /// one (sharing the expansions) for any other accuracy.
    pub(crate) fn signed(&self, mesh: &Mesh, method: SignMethod, accuracy: WindingAccuracy) -> Signed<'_> {
        match method {
            SignMethod::PseudoNormal => Signed::Cached(self.pseudo_signed.get_or_init(|| {
                SignedDistance::with_pseudo_normals(
                    Arc::clone(self.bvh(mesh)),
                    Arc::clone(self.normals(mesh)),
                )
                .expect("tree and pseudo-normals of one mesh")
            })),
            SignMethod::ReversedPseudoNormal => Signed::Cached(self.reversed_signed.get_or_init(|| {
                SignedDistance::with_reversed_pseudo_normals(
                    Arc::clone(self.bvh(mesh)),
                    Arc::clone(self.normals(mesh)),
                )
                .expect("tree and pseudo-normals of one mesh")
            })),
            _ if accuracy == WindingAccuracy::FAST => Signed::Cached(self.winding_signed.get_or_init(|| {
                SignedDistance::with_winding_numbers(Arc::clone(self.winding(mesh)), accuracy)
            })),
            _ => Signed::Owned(SignedDistance::with_winding_numbers(
                Arc::clone(self.winding(mesh)),
                accuracy,
            )),
        }
    }

    /// Builds what `what` asks for that is not built yet.
    pub(crate) fn prepare(&self, mesh: &Mesh, what: &Prepare) {
        if what.measures {
            self.measures(mesh);
        }
        if what.tree {
            self.bvh(mesh);
        }
        if what.winding_numbers {
            self.winding(mesh);
        }
        if what.pseudo_normals {
            self.normals(mesh);
        }
        if what.auto_sign {
            match self.resolve(mesh, SignMethod::Auto) {
                SignMethod::PseudoNormal | SignMethod::ReversedPseudoNormal => {
                    self.normals(mesh);
                }
                _ => {
                    self.winding(mesh);
                }
            }
        }
    }
}

/// A [`SignedDistance`] from the cache, or made for one call.
pub(crate) enum Signed<'a> {
    Cached(&'a SignedDistance),
    Owned(SignedDistance),
}

impl std::ops::Deref for Signed<'_> {
    type Target = SignedDistance;
    fn deref(&self) -> &SignedDistance {
        match self {
            Self::Cached(s) => s,
            Self::Owned(s) => s,
        }
    }
}

/// Which derived structures [`Surface::prepare`](crate::Surface::prepare)
/// builds now rather than on first need: a solver pays for them before its
/// time loop. Use a preset, or combine them with [`Prepare::and`].
///
/// ```
/// use surface::Prepare;
///
/// let both = Prepare::UNSIGNED.and(&Prepare::WINDING);
/// assert!(both.includes(&Prepare::UNSIGNED) && !both.includes(&Prepare::SIGNED));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct Prepare {
    /// Area, volume, centroid and the degenerate counts.
    pub measures: bool,
    /// The tree: unsigned distances and closest points.
    pub tree: bool,
    /// The pseudo-normals (for [`SignMethod::PseudoNormal`]).
    pub pseudo_normals: bool,
    /// The winding-number expansions (winding numbers, `is_inside`, and
    /// [`SignMethod::WindingNumber`]).
    pub winding_numbers: bool,
    /// Resolve [`SignMethod::Auto`] and build what it resolves to.
    pub auto_sign: bool,
}

impl Prepare {
    /// Nothing.
    pub const NOTHING: Self = Self {
        measures: false,
        tree: false,
        pseudo_normals: false,
        winding_numbers: false,
        auto_sign: false,
    };
    /// The measures.
    pub const MEASURES: Self = Self {
        measures: true,
        ..Self::NOTHING
    };
    /// Unsigned distances and closest points: the tree.
    pub const UNSIGNED: Self = Self {
        tree: true,
        ..Self::NOTHING
    };
    /// Signed distances with the automatic sign: the tree and what `Auto`
    /// resolves to.
    pub const SIGNED: Self = Self {
        tree: true,
        auto_sign: true,
        ..Self::NOTHING
    };
    /// Signed distances with [`SignMethod::PseudoNormal`]: the tree and the
    /// pseudo-normals.
    pub const PSEUDO_NORMAL: Self = Self {
        tree: true,
        pseudo_normals: true,
        ..Self::NOTHING
    };
    /// Winding numbers and inside tests: the tree and its expansions.
    pub const WINDING: Self = Self {
        tree: true,
        winding_numbers: true,
        ..Self::NOTHING
    };
    /// Everything.
    pub const ALL: Self = Self {
        measures: true,
        tree: true,
        pseudo_normals: true,
        winding_numbers: true,
        auto_sign: true,
    };

    /// Both sets.
    #[must_use]
    pub const fn and(&self, other: &Self) -> Self {
        Self {
            measures: self.measures || other.measures,
            tree: self.tree || other.tree,
            pseudo_normals: self.pseudo_normals || other.pseudo_normals,
            winding_numbers: self.winding_numbers || other.winding_numbers,
            auto_sign: self.auto_sign || other.auto_sign,
        }
    }

    /// Whether every structure of `other` is in this set.
    #[must_use]
    pub const fn includes(&self, other: &Self) -> bool {
        (self.measures || !other.measures)
            && (self.tree || !other.tree)
            && (self.pseudo_normals || !other.pseudo_normals)
            && (self.winding_numbers || !other.winding_numbers)
            && (self.auto_sign || !other.auto_sign)
    }
}
