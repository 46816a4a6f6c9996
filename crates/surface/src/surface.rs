//! [`Surface`]: a mesh and its derived structures, always coherent.

use std::path::Path;
use std::sync::OnceLock;

use glam::{DMat3, DVec3};
use surface_bvh::{ClosestPoint, PseudoNormals, SignMethod, WindingAccuracy, WindingNumbers};
use surface_core::{
    Aabb, Facet, Measures, Mesh, ReadOptions, SanitizeOptions, SanitizeReport, StlFormat, WeldOptions,
    read_stl, sanitize, write_stl,
};
use surface_smooth::{Method, Operators, SmoothOptions, SmoothReport, Smoother};

use crate::SurfaceError;

/// The spatial structures of a surface, built together on first use.
#[derive(Debug)]
struct Spatial {
    /// The tree with the winding-number expansions.
    winding: WindingNumbers,
    /// Face, edge and vertex pseudo-normals.
    normals: PseudoNormals,
}

/// A triangle surface: the welded mesh, its connectivity, and (built on
/// first use after each change) its AABB tree, pseudo-normals and
/// winding-number expansions.
#[derive(Debug)]
pub struct Surface {
    /// The solid name kept for saving.
    name: String,
    /// The welded mesh with its connectivity.
    mesh: Mesh,
    /// Derived from `mesh`; emptied by every mutation ([`Surface::adopt_facets`]).
    spatial: OnceLock<Spatial>,
}

/// The largest coordinate the spatial tree's `f32` boxes hold.
const RANGE: f64 = f32::MAX as f64;

impl Surface {
    /// Loads an STL file, detecting ASCII or binary, strictly, with exact welding.
    ///
    /// # Errors
    /// [`SurfaceError::Read`] naming the file and the problem.
    pub fn load_from_file(path: impl AsRef<Path>) -> Result<Self, SurfaceError> {
        Self::load_from_file_with(path, ReadOptions::STRICT, &WeldOptions::EXACT)
    }

    /// Loads an STL file with explicit reading and welding options.
    ///
    /// # Errors
    /// [`SurfaceError::Read`] or [`SurfaceError::Mesh`].
    pub fn load_from_file_with(
        path: impl AsRef<Path>,
        read: ReadOptions,
        weld: &WeldOptions,
    ) -> Result<Self, SurfaceError> {
        let stl = read_stl(path, read)?;
        let name = stl.solids.first().map(|s| s.name.clone()).unwrap_or_default();
        let mesh = Mesh::from_stl(&stl, weld)?;
        Self::from_mesh(name, mesh)
    }

    /// Loads an STL file as the given format (no detection), strictly, with
    /// exact welding.
    ///
    /// # Errors
    /// [`SurfaceError::Read`] naming the file and the problem.
    pub fn load_from_file_as(path: impl AsRef<Path>, format: StlFormat) -> Result<Self, SurfaceError> {
        let stl = surface_core::read_stl_as(path, format, ReadOptions::STRICT)?;
        let name = stl.solids.first().map(|s| s.name.clone()).unwrap_or_default();
        let mesh = Mesh::from_stl(&stl, &WeldOptions::EXACT)?;
        Self::from_mesh(name, mesh)
    }

    /// A surface from facets (welded exactly): FOSSIL's `adopt_facets`.
    ///
    /// # Errors
    /// [`SurfaceError::Mesh`] or [`SurfaceError::OutOfRange`].
    pub fn from_facets(facets: &[Facet]) -> Result<Self, SurfaceError> {
        Self::from_mesh(String::new(), Mesh::adopt_facets(facets, &WeldOptions::EXACT)?)
    }

    /// A surface from shared positions and index triples (no welding).
    ///
    /// # Errors
    /// [`SurfaceError::Mesh`] or [`SurfaceError::OutOfRange`].
    pub fn from_indexed(positions: Vec<DVec3>, facets: Vec<[u32; 3]>) -> Result<Self, SurfaceError> {
        Self::from_mesh(String::new(), Mesh::from_indexed(positions, facets)?)
    }

    /// A surface from a built mesh.
    ///
    /// # Errors
    /// [`SurfaceError::OutOfRange`] when a coordinate exceeds ±3.4e38.
    pub fn from_mesh(name: String, mesh: Mesh) -> Result<Self, SurfaceError> {
        if let Some(vertex) = mesh
            .positions()
            .iter()
            .position(|p| p.abs().max_element() > RANGE)
        {
            return Err(SurfaceError::OutOfRange { vertex });
        }
        Ok(Self {
            name,
            mesh,
            spatial: OnceLock::new(),
        })
    }

    /// Writes the surface to `path` atomically (a failed save leaves an
    /// existing file intact).
    ///
    /// # Errors
    /// [`SurfaceError::Write`].
    pub fn save_into_file(&self, path: impl AsRef<Path>, format: StlFormat) -> Result<(), SurfaceError> {
        write_stl(path, &self.name, self.mesh.pool().iter_facets(), format)?;
        Ok(())
    }

    /// Replaces the facets, welding them exactly, and rebuilds everything
    /// derived (the spatial structures lazily). Every mutation ends here, so
    /// after a mutation vertices are numbered afresh in order of first use
    /// by the facets: isolated vertices are dropped and vertices that came to
    /// share a position are merged. Per-vertex data kept by the caller must be
    /// recomputed after a mutation.
    ///
    /// # Errors
    /// [`SurfaceError::Mesh`] or [`SurfaceError::OutOfRange`]; the surface
    /// is then unchanged.
    pub fn adopt_facets(&mut self, facets: &[Facet]) -> Result<(), SurfaceError> {
        let mesh = Mesh::adopt_facets(facets, &WeldOptions::EXACT)?;
        *self = Self::from_mesh(self.name.clone(), mesh)?;
        Ok(())
    }

    fn adopt_positions(&mut self, positions: &[DVec3], flip: bool) -> Result<(), SurfaceError> {
        let facets: Vec<Facet> = self
            .mesh
            .facets()
            .iter()
            .map(|f| {
                let [a, b, c] = f.map(|v| positions[v as usize]);
                if flip {
                    Facet::new(a, c, b)
                } else {
                    Facet::new(a, b, c)
                }
            })
            .collect();
        self.adopt_facets(&facets)
    }

    fn spatial(&self) -> &Spatial {
        self.spatial.get_or_init(|| Spatial {
            winding: WindingNumbers::new(&self.mesh)
                .expect("coordinates are checked against the tree's range"),
            normals: PseudoNormals::new(&self.mesh),
        })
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

    /// Every measure at once.
    #[must_use]
    pub fn measures(&self) -> Measures {
        self.mesh.measures()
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
        Aabb::of_points(self.positions())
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

    /// The closest point of the surface to `p` (`None` for an empty surface
    /// or a non-finite `p`).
    #[must_use]
    pub fn closest_point(&self, p: DVec3) -> Option<ClosestPoint> {
        self.spatial().winding.bvh().closest_point(p)
    }

    /// The unsigned distance from `p` to the surface.
    #[must_use]
    pub fn distance(&self, p: DVec3) -> Option<f64> {
        self.closest_point(p).map(|c| c.distance())
    }

    /// The signed distance (negative inside) with the sign chosen
    /// automatically: pseudo-normals on a closed, oriented, outward surface,
    /// the winding number otherwise.
    #[must_use]
    pub fn signed_distance(&self, p: DVec3) -> Option<f64> {
        self.signed_distance_with(p, SignMethod::Auto)
    }

    /// The signed distance with an explicit sign method.
    #[must_use]
    pub fn signed_distance_with(&self, p: DVec3, method: SignMethod) -> Option<f64> {
        let closest = self.closest_point(p)?;
        let pseudo = match method {
            SignMethod::PseudoNormal => true,
            SignMethod::WindingNumber => false,
            SignMethod::Auto => self.is_closed() && self.is_oriented() && self.volume() > 0.0,
        };
        let inside = if pseudo {
            let n = self.spatial().normals.normal(closest.facet, closest.feature);
            (p - closest.point).dot(n) < 0.0
        } else {
            self.is_inside(p)
        };
        let d = closest.distance();
        Some(if inside && d > 0.0 { -d } else { d })
    }

    /// The generalized winding number at `p` (fast, β = 2).
    #[must_use]
    pub fn winding_number(&self, p: DVec3) -> f64 {
        self.winding_number_with(p, WindingAccuracy::FAST)
    }

    /// The generalized winding number at `p` with an explicit accuracy.
    #[must_use]
    pub fn winding_number_with(&self, p: DVec3, accuracy: WindingAccuracy) -> f64 {
        self.spatial().winding.winding_number(p, accuracy)
    }

    /// Whether `p` is inside (winding number above 0.5): robust on open and
    /// non-manifold surfaces, where ray parity fails.
    #[must_use]
    pub fn is_inside(&self, p: DVec3) -> bool {
        self.spatial().winding.is_inside(p)
    }

    /// Per-vertex mean curvature (`None` where a vertex has no area).
    #[must_use]
    pub fn mean_curvature(&self) -> Vec<Option<f64>> {
        surface_smooth::mean_curvature(&self.mesh, SmoothOptions::NONE.degenerate_area)
    }

    /// Per-vertex Gaussian curvature (`None` where a vertex has no area).
    #[must_use]
    pub fn gaussian_curvature(&self) -> Vec<Option<f64>> {
        surface_smooth::gaussian_curvature(&self.mesh, SmoothOptions::NONE.degenerate_area)
    }

    /// The cotangent Laplacian `L` and the lumped mass `M`.
    #[must_use]
    pub fn cotangent_laplacian(&self) -> Operators {
        Operators::new(&self.mesh, SmoothOptions::NONE.degenerate_area)
    }

    /// Smooths the surface.
    ///
    /// # Errors
    /// [`SurfaceError::Smooth`] for bad parameters; the surface is unchanged.
    pub fn smooth(&mut self, method: &Method, options: &SmoothOptions) -> Result<SmoothReport, SurfaceError> {
        let smoother = Smoother::new(&self.mesh, options)?;
        let mut positions = self.positions().to_vec();
        let report = smoother.smooth(method, &mut positions)?;
        self.adopt_positions(&positions, false)?;
        Ok(report)
    }

    /// Moves every vertex by `offset`.
    ///
    /// # Errors
    /// [`SurfaceError::BadTransform`] for a non-finite offset.
    pub fn translate(&mut self, offset: DVec3) -> Result<(), SurfaceError> {
        if !offset.is_finite() {
            return Err(SurfaceError::BadTransform(format!(
                "translation {offset} is not finite"
            )));
        }
        let p: Vec<DVec3> = self.positions().iter().map(|&q| q + offset).collect();
        self.adopt_positions(&p, false)
    }

    /// Rotates about `centre` by `rotation` (a rotation matrix: orthonormal,
    /// determinant +1, to 1e-9).
    ///
    /// # Errors
    /// [`SurfaceError::BadTransform`] when `rotation` is not a rotation.
    pub fn rotate(&mut self, rotation: DMat3, centre: DVec3) -> Result<(), SurfaceError> {
        let orthogonal = (rotation.transpose() * rotation - DMat3::IDENTITY)
            .to_cols_array()
            .iter()
            .all(|x| x.abs() < 1e-9);
        if !(orthogonal && (rotation.determinant() - 1.0).abs() < 1e-9 && centre.is_finite()) {
            return Err(SurfaceError::BadTransform(
                "rotate needs a rotation matrix and a finite centre".into(),
            ));
        }
        let p: Vec<DVec3> = self
            .positions()
            .iter()
            .map(|&q| centre + rotation * (q - centre))
            .collect();
        self.adopt_positions(&p, false)
    }

    /// Scales about `centre` by `factors` per axis. An odd number of negative
    /// factors mirrors the surface; its winding is then flipped so that it
    /// keeps facing the same way (outward stays outward).
    ///
    /// # Errors
    /// [`SurfaceError::BadTransform`] for a zero or non-finite factor.
    pub fn scale(&mut self, factors: DVec3, centre: DVec3) -> Result<(), SurfaceError> {
        if !(factors.is_finite() && centre.is_finite()) || factors.cmpeq(DVec3::ZERO).any() {
            return Err(SurfaceError::BadTransform(format!(
                "scale factors {factors} must be finite and non-zero"
            )));
        }
        let flip = factors.x * factors.y * factors.z < 0.0;
        let p: Vec<DVec3> = self
            .positions()
            .iter()
            .map(|&q| centre + factors * (q - centre))
            .collect();
        self.adopt_positions(&p, flip)
    }

    /// Mirrors across the plane through `point` with normal `normal`; the
    /// winding is flipped so that the surface keeps facing the same way.
    ///
    /// # Errors
    /// [`SurfaceError::BadTransform`] for a zero or non-finite normal.
    pub fn mirror(&mut self, normal: DVec3, point: DVec3) -> Result<(), SurfaceError> {
        let Some(n) = normal.try_normalize().filter(|_| point.is_finite()) else {
            return Err(SurfaceError::BadTransform(format!(
                "mirror normal {normal} must be finite and non-zero"
            )));
        };
        let p: Vec<DVec3> = self
            .positions()
            .iter()
            .map(|&q| q - 2.0 * (q - point).dot(n) * n)
            .collect();
        self.adopt_positions(&p, true)
    }

    /// Removes collapsed, degenerate and duplicate facets and orients the
    /// components, as `options` say.
    ///
    /// # Errors
    /// [`SurfaceError::Sanitize`] for bad options; the surface is unchanged.
    pub fn sanitize(&mut self, options: &SanitizeOptions) -> Result<SanitizeReport, SurfaceError> {
        let (clean, report) = sanitize(&self.mesh, options)?;
        let facets: Vec<Facet> = clean.pool().iter_facets().collect();
        self.adopt_facets(&facets)?;
        Ok(report)
    }

    /// Merges vertices closer than `relative` times the bounding-box diagonal.
    ///
    /// # Errors
    /// [`SurfaceError::Mesh`] for a negative or non-finite tolerance.
    pub fn weld(&mut self, relative: f64) -> Result<(), SurfaceError> {
        // The tolerance weld rebuilds like `adopt_facets`, with merging.
        let welded = self.mesh.weld(&WeldOptions::tolerance(relative))?;
        *self = Self::from_mesh(self.name.clone(), welded)?;
        Ok(())
    }
}
