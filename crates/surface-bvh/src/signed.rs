//! Signed distance: the exact closest point of the [`Bvh`] with a sign from
//! the angle-weighted pseudo-normal (Bærentzen & Aanæs 2005) or from the
//! generalized winding number (Barill et al. 2018), negative inside.
//!
//! The pseudo-normal sign is exact and costs nothing beyond the closest
//! point, but only on a closed, manifold, consistently oriented surface that
//! does not cross itself: across a hole or a misoriented edge it flips
//! arbitrarily. The winding number (inside when `w > 0.5`) degrades
//! gracefully on open, non-manifold and self-intersecting meshes.
//!
//! Both follow the facets' orientation. On a closed surface oriented inward
//! (negative volume), the pseudo-normal gives the sign of the complement
//! (negative outside the shape, far away included) while the winding number
//! is −1 inside it, hence "outside" by `w > 0.5`. [`SignMethod::Auto`] does
//! not: on a closed, oriented mesh it takes the pseudo-normal with the sign
//! of the signed volume ([`SignMethod::PseudoNormal`] when positive,
//! [`SignMethod::ReversedPseudoNormal`] when negative), so a solid is
//! negative inside whichever way its facets face, and it agrees with
//! `|w| > 0.5`; on any other mesh it takes the winding number (`w > 0.5`).
//! Where closed components overlap, a point inside one component but
//! nearest to another one from its outside is inside by the winding number
//! and outside by the pseudo-normal.
//!
//! Far from the mesh (beyond 2¹⁶ half-extents of its box) the closest point,
//! the pseudo-normal test and the winding number are computed in scaled
//! coordinates (see `far`): the sign outside a closed surface stays
//! positive, and the distance finite, up to the end of the `f64` range.

use std::sync::Arc;

use glam::DVec3;
use surface_core::measure::{Compensated, volume_and_centroid};
use surface_core::{Aabb, Mesh};

use crate::batch::for_each_point;
use crate::closest::Seed;
use crate::far::facing;
use crate::{BuildError, Bvh, ClosestPoint, PseudoNormals, QueryError, WindingAccuracy, WindingNumbers};

/// Where the sign of a signed distance comes from.
///
/// The explicit methods follow the facets' orientation: on a closed surface
/// whose facets face inward, [`PseudoNormal`](Self::PseudoNormal) gives the
/// complement's sign (negative outside) and
/// [`WindingNumber`](Self::WindingNumber) sees `w = −1` inside, not above
/// 0.5, so positive there. [`Auto`](Self::Auto) signs a closed, oriented
/// surface by the solid it bounds, whichever way it faces.
///
/// ```
/// use surface_bvh::{SignMethod, SignOptions, SignedDistance};
/// use surface_core::{Mesh, glam::DVec3};
///
/// // A tetrahedron with every facet facing inward.
/// let positions = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
/// let mesh = Mesh::from_indexed(positions, vec![[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]])?;
/// assert_eq!(SignMethod::Auto.resolve(&mesh), SignMethod::ReversedPseudoNormal);
/// let inside = DVec3::new(0.1, 0.2, 0.3);
/// let sign = |options: &SignOptions| {
///     let sdf = SignedDistance::new(&mesh, options).unwrap();
///     sdf.signed_closest_point(inside).unwrap().signed_distance.signum()
/// };
/// assert_eq!(sign(&SignOptions::AUTO), -1.0);
/// assert_eq!(sign(&SignOptions::PSEUDO_NORMAL), 1.0); // the complement's sign
/// assert_eq!(sign(&SignOptions::WINDING_NUMBER), 1.0); // w = −1 is not > 0.5
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SignMethod {
    /// The angle-weighted pseudo-normal `n` at the closest point `q`: inside
    /// when `(p − q) · n < 0`. Exact on closed, manifold, consistently
    /// oriented surfaces that do not cross themselves; unreliable elsewhere.
    PseudoNormal,
    /// [`PseudoNormal`](Self::PseudoNormal) with the sign reversed (inside
    /// when `(p − q) · n > 0`): the sign of a closed surface whose facets
    /// face inward, as if every facet were flipped.
    ReversedPseudoNormal,
    /// The generalized winding number: inside when `w > 0.5`.
    WindingNumber,
    /// By the mesh: on a closed, consistently oriented one, the pseudo-normal
    /// with the sign of its signed volume ([`PseudoNormal`](Self::PseudoNormal)
    /// when positive, [`ReversedPseudoNormal`](Self::ReversedPseudoNormal)
    /// when negative), so negative inside the solid whichever way the facets
    /// face, as `|w| > 0.5` says; on any other mesh (or a volume of exactly
    /// 0), the [`WindingNumber`](Self::WindingNumber).
    Auto,
}

impl SignMethod {
    /// The method this one stands for on `mesh`: `Auto` resolved by its rule
    /// (closed, oriented and a positive signed volume give
    /// [`PseudoNormal`](Self::PseudoNormal), a negative one
    /// [`ReversedPseudoNormal`](Self::ReversedPseudoNormal), anything else
    /// [`WindingNumber`](Self::WindingNumber)); the others as they are.
    /// Costs one pass over the facets for `Auto` on a closed oriented mesh.
    #[must_use]
    pub fn resolve(self, mesh: &Mesh) -> Self {
        match self {
            Self::Auto => {
                let topology = mesh.connectivity();
                let volume = if topology.is_closed() && topology.is_oriented() {
                    let pool = mesh.pool();
                    let centre = Aabb::of_points(pool.positions()).map_or(DVec3::ZERO, |b| b.center());
                    volume_and_centroid::<Compensated>(pool.facets(), pool.positions(), centre, false).volume
                } else {
                    f64::NAN
                };
                if volume > 0.0 {
                    Self::PseudoNormal
                } else if volume < 0.0 {
                    Self::ReversedPseudoNormal
                } else {
                    Self::WindingNumber
                }
            }
            method => method,
        }
    }
}

/// How [`SignedDistance`] decides signs; use a preset, adjusted with the
/// `with_*` setters.
///
/// ```
/// use surface_bvh::{SignMethod, SignOptions, WindingAccuracy};
///
/// let exact = SignOptions::WINDING_NUMBER.with_winding(WindingAccuracy::EXACT);
/// assert_eq!(exact.method, SignMethod::WindingNumber);
/// assert_eq!(SignOptions::AUTO.with_method(SignMethod::PseudoNormal), SignOptions::PSEUDO_NORMAL);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct SignOptions {
    /// The sign method.
    pub method: SignMethod,
    /// The accuracy of the winding number, when it is used.
    pub winding: WindingAccuracy,
}

impl SignOptions {
    /// [`SignMethod::Auto`], with fast winding numbers (`β = 2`).
    pub const AUTO: Self = Self {
        method: SignMethod::Auto,
        winding: WindingAccuracy::FAST,
    };
    /// Always the pseudo-normal.
    pub const PSEUDO_NORMAL: Self = Self {
        method: SignMethod::PseudoNormal,
        winding: WindingAccuracy::FAST,
    };
    /// Always the fast winding number (`β = 2`).
    pub const WINDING_NUMBER: Self = Self {
        method: SignMethod::WindingNumber,
        winding: WindingAccuracy::FAST,
    };
}

impl SignOptions {
    /// These options with another sign method.
    #[must_use]
    pub const fn with_method(self, method: SignMethod) -> Self {
        Self { method, ..self }
    }

    /// These options with another winding-number accuracy (used when the
    /// sign comes from the winding number).
    #[must_use]
    pub const fn with_winding(self, winding: WindingAccuracy) -> Self {
        Self { winding, ..self }
    }
}

impl Default for SignOptions {
    fn default() -> Self {
        Self::AUTO
    }
}

/// A signed distance with the closest point it comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SignedClosestPoint {
    /// `±|p − closest.point|`: negative inside, positive outside (and `+0`
    /// on the surface).
    pub signed_distance: f64,
    /// The closest point, its facet and feature.
    pub closest: ClosestPoint,
}

/// The sign data: pseudo-normals (reversed or not) or winding-number
/// expansions, shared so that a holder of the tree (such as a facade) need
/// not build it twice.
#[derive(Clone, Debug)]
enum Sign {
    Pseudo(Arc<Bvh>, Arc<PseudoNormals>, Orientation),
    Winding(Arc<WindingNumbers>, WindingAccuracy),
}

/// Which way pseudo-normals point from the inside.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Orientation {
    /// Out of it: [`SignMethod::PseudoNormal`].
    Outward,
    /// Into it: [`SignMethod::ReversedPseudoNormal`].
    Inward,
}

/// Signed distances to a mesh: a [`Bvh`] and what its [`SignMethod`] needs.
///
/// ```
/// use surface_bvh::{SignMethod, SignOptions, SignedDistance};
/// use surface_core::{Mesh, glam::DVec3};
///
/// let positions = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
/// let mesh = Mesh::from_indexed(positions, vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])?;
/// let sdf = SignedDistance::new(&mesh, &SignOptions::AUTO)?;
/// assert_eq!(sdf.method(), SignMethod::PseudoNormal); // closed and oriented
/// let inside = sdf.signed_closest_point(DVec3::new(0.1, 0.2, 0.3)).unwrap();
/// assert!((inside.signed_distance + 0.1).abs() < 1e-15);
/// assert_eq!(sdf.signed_closest_point(DVec3::new(-2.0, 0.0, 0.0)).unwrap().signed_distance, 2.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct SignedDistance {
    /// The tree with the data for the resolved method (never `Auto`).
    sign: Sign,
}

impl SignedDistance {
    /// Builds the tree, then the pseudo-normals or the winding-number
    /// expansions, as `options.method` resolves on `mesh`
    /// ([`SignMethod::resolve`]).
    ///
    /// # Errors
    /// As [`Bvh::new`].
    pub fn new(mesh: &Mesh, options: &SignOptions) -> Result<Self, BuildError> {
        Self::from_bvh(Bvh::new(mesh)?, mesh, options)
    }

    /// Like [`new`](Self::new) with a tree already built from `mesh`.
    ///
    /// # Errors
    /// [`BuildError::OtherMesh`] when `bvh` has not as many facets as `mesh`.
    pub fn from_bvh(bvh: Bvh, mesh: &Mesh, options: &SignOptions) -> Result<Self, BuildError> {
        if bvh.facet_count() != mesh.facets().len() {
            return Err(BuildError::OtherMesh {
                tree: bvh.facet_count(),
                mesh: mesh.facets().len(),
            });
        }
        let orientation = match options.method.resolve(mesh) {
            SignMethod::PseudoNormal => Some(Orientation::Outward),
            SignMethod::ReversedPseudoNormal => Some(Orientation::Inward),
            _ => None,
        };
        let sign = match orientation {
            Some(o) => Sign::Pseudo(Arc::new(bvh), Arc::new(PseudoNormals::new(mesh)), o),
            None => Sign::Winding(Arc::new(WindingNumbers::from_bvh(bvh)), options.winding),
        };
        Ok(Self { sign })
    }

    /// Pseudo-normal signs ([`SignMethod::PseudoNormal`]) from a shared tree
    /// and the pseudo-normals of the same mesh (whatever the mesh's topology:
    /// the caller chose the method).
    ///
    /// # Errors
    /// [`BuildError::OtherMesh`] when the two have not as many facets.
    pub fn with_pseudo_normals(bvh: Arc<Bvh>, normals: Arc<PseudoNormals>) -> Result<Self, BuildError> {
        Self::pseudo(bvh, normals, Orientation::Outward)
    }

    /// Reversed pseudo-normal signs ([`SignMethod::ReversedPseudoNormal`],
    /// what `Auto` resolves to on a closed surface facing inward) from a
    /// shared tree and the pseudo-normals of the same mesh.
    ///
    /// # Errors
    /// [`BuildError::OtherMesh`] when the two have not as many facets.
    pub fn with_reversed_pseudo_normals(
        bvh: Arc<Bvh>,
        normals: Arc<PseudoNormals>,
    ) -> Result<Self, BuildError> {
        Self::pseudo(bvh, normals, Orientation::Inward)
    }

    fn pseudo(
        bvh: Arc<Bvh>,
        normals: Arc<PseudoNormals>,
        orientation: Orientation,
    ) -> Result<Self, BuildError> {
        if normals.facet_count() != bvh.facet_count() {
            return Err(BuildError::OtherMesh {
                tree: bvh.facet_count(),
                mesh: normals.facet_count(),
            });
        }
        Ok(Self {
            sign: Sign::Pseudo(bvh, normals, orientation),
        })
    }

    /// Winding-number signs from shared expansions, at `accuracy`.
    #[must_use]
    pub fn with_winding_numbers(winding: Arc<WindingNumbers>, accuracy: WindingAccuracy) -> Self {
        Self {
            sign: Sign::Winding(winding, accuracy),
        }
    }

    /// The method in use ([`SignMethod::PseudoNormal`],
    /// [`SignMethod::ReversedPseudoNormal`] or [`SignMethod::WindingNumber`],
    /// never `Auto`).
    #[must_use]
    pub fn method(&self) -> SignMethod {
        match self.sign {
            Sign::Pseudo(_, _, Orientation::Outward) => SignMethod::PseudoNormal,
            Sign::Pseudo(_, _, Orientation::Inward) => SignMethod::ReversedPseudoNormal,
            Sign::Winding(..) => SignMethod::WindingNumber,
        }
    }

    /// The tree.
    #[must_use]
    pub fn bvh(&self) -> &Bvh {
        match &self.sign {
            Sign::Pseudo(bvh, ..) => bvh,
            Sign::Winding(w, _) => w.bvh(),
        }
    }

    /// The winding numbers, when the method is [`SignMethod::WindingNumber`].
    #[must_use]
    pub fn winding_numbers(&self) -> Option<&WindingNumbers> {
        match &self.sign {
            Sign::Pseudo(..) => None,
            Sign::Winding(w, _) => Some(w.as_ref()),
        }
    }

    /// The signed distance from `p` to the surface with its closest point;
    /// `None` when the mesh has no facets or `p` is not finite. Finite for
    /// every finite `p` whose distance is (and exactly `±closest.distance`).
    #[must_use]
    pub fn signed_closest_point(&self, p: DVec3) -> Option<SignedClosestPoint> {
        self.signed_seeded(p, &mut Seed::default())
    }

    /// [`signed_closest_point`](Self::signed_closest_point) with the closest point
    /// seeded (`Bvh::closest_seeded`; the result does not depend on the seed).
    fn signed_seeded(&self, p: DVec3, seed: &mut Seed) -> Option<SignedClosestPoint> {
        let closest = self.bvh().closest_seeded(p, seed)?;
        let distance = closest.distance();
        let inside = match &self.sign {
            Sign::Pseudo(_, normals, orientation) => {
                let dot = facing(p - closest.point, normals.normal(closest.facet, closest.feature));
                match orientation {
                    Orientation::Outward => dot < 0.0,
                    Orientation::Inward => dot > 0.0,
                }
            }
            Sign::Winding(w, accuracy) => w.winding_number(p, *accuracy) > 0.5,
        };
        Some(SignedClosestPoint {
            signed_distance: if inside && distance > 0.0 {
                -distance
            } else {
                distance
            },
            closest,
        })
    }

    /// Signed distances of many points in parallel (in a cache-friendly order; the same
    /// for any thread count) into `out`.
    ///
    /// # Errors
    /// [`QueryError::LengthMismatch`] when `out` is not as long as `points`.
    pub fn signed_closest_points(
        &self,
        points: &[DVec3],
        out: &mut [Option<SignedClosestPoint>],
    ) -> Result<(), QueryError> {
        for_each_point(points, out, |p, seed: &mut Seed| self.signed_seeded(p, seed))
    }

    /// Checks the tree and the sign data.
    ///
    /// # Errors
    /// A message naming the first broken invariant.
    pub fn validate(&self) -> Result<(), String> {
        match &self.sign {
            Sign::Pseudo(bvh, normals, _) => {
                bvh.validate()?;
                if normals.facet_count() != bvh.facet_count() {
                    return Err("pseudo-normals and tree differ in facet count".into());
                }
                normals.validate()
            }
            Sign::Winding(w, _) => w.validate(),
        }
    }
}
