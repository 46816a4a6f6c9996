//! Per-vertex mean and Gaussian curvature from the cotangent operators
//! (Meyer, Desbrun, Schröder & Barr, "Discrete differential-geometry
//! operators for triangulated 2-manifolds", 2003, §3–4), with the principal
//! curvatures derived from them ([`principal`]) and the principal directions
//! of Cohen-Steiner & Morvan's edge tensor ([`tensor`]).
//!
//! - Mean curvature `H_i = ½ ‖(M⁻¹ L V)_i‖`, signed: positive where the
//!   surface bends away from its normal (a sphere with outward normals has
//!   `H = 1/r`; so has a torus on its outer equator, with
//!   `H = (R + 2r cos v) / (2r (R + r cos v))`, `v = 0` outside).
//! - Gaussian curvature `K_i = (2π − Σ θ) / M_ii`, the angle defect over the
//!   vertex area; its sign does not depend on the orientation (a torus has
//!   `K = cos v / (r (R + r cos v))`). On a closed surface
//!   `Σ K_i M_ii = 2πχ` exactly (Descartes), with either mass.
//!
//! `M_ii` is the vertex area by [`CurvatureOptions::mass`]: the mixed Voronoi
//! area by default. The cotangent sum and the angle defect are integrals of
//! `2Hn` and `K` over a region around the vertex; Meyer et al. show that the
//! Voronoi cell (clipped to the facet where an angle is obtuse) is the
//! region that gives the tightest error bounds of their averages. The
//! barycentric third of the facet areas is the other choice (the values of
//! this crate before the mass was an option, bit for bit); it is off by
//! several per cent where the triangles are not all alike.
//!
//! A vertex gets `None` where neither formula estimates a curvature:
//!
//! - it has no area (isolated, or only degenerate facets around it);
//! - it is on the boundary, on a non-manifold edge (an edge with other than
//!   two facets), or where separate fans of facets touch (a non-manifold
//!   vertex, whose angle sum counts each fan). At a boundary vertex
//!   `π − Σ θ` is the turning angle of the boundary curve (its geodesic
//!   curvature, a measure along the curve, not over an area), and `L V` adds
//!   the boundary's conormal to the mean-curvature normal: divided by an
//!   area, a flat plane would get `H` of 2 to 4 and `K` of 19 to 38 on its
//!   rim. Neither is a value of the surface's curvature, so none is given.

mod principal;
mod tensor;

use std::f64::consts::PI;

use glam::DVec3;
use surface_core::{DegenerateRule, Mesh};

pub use self::principal::{Curvature, curvature, principal_values};
use crate::cotangent::{Operators, facet_cotangents};
use crate::mass::{Mass, corner_areas};

/// What the curvature functions compute with.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct CurvatureOptions {
    /// The vertex area that curvature is divided by (and the mass of the
    /// operators it is built on).
    pub mass: Mass,
    /// Facets with area below `degenerate_area · diagonal²` (of the mesh's
    /// bounding box) are left out: their cotangents are unbounded. The same
    /// rule, and default, as [`crate::SmoothOptions::degenerate_area`].
    pub degenerate_area: f64,
}

impl CurvatureOptions {
    /// Mixed Voronoi areas, facets below `1e-14 · diagonal²` left out.
    pub const DEFAULT: Self = Self {
        mass: Mass::MixedVoronoi,
        degenerate_area: 1e-14,
    };

    /// Barycentric areas: the values of this crate before the mass was an
    /// option, bit for bit, at the vertices that have one.
    pub const BARYCENTRIC: Self = Self::DEFAULT.with_mass(Mass::Barycentric);

    /// The same options with another mass.
    #[must_use]
    pub const fn with_mass(mut self, mass: Mass) -> Self {
        self.mass = mass;
        self
    }

    /// The same options with another degenerate-area factor.
    #[must_use]
    pub const fn with_degenerate_area(mut self, factor: f64) -> Self {
        self.degenerate_area = factor;
        self
    }
}

impl Default for CurvatureOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The vertices at which curvature is defined by the formulas: not on an
/// edge with other than two facets, and with facets that make one fan (a
/// vertex where two closed fans touch has an angle sum near 4π that is no
/// curvature).
fn interior(mesh: &Mesh) -> Vec<bool> {
    let c = mesh.connectivity();
    let mut inside = vec![true; mesh.positions().len()];
    for (e, &[a, b]) in c.edges().iter().enumerate() {
        if c.edge_use_count(e) != 2 {
            inside[a as usize] = false;
            inside[b as usize] = false;
        }
    }
    let facets = mesh.facets();
    let (mut link, mut ends, mut parent) = (Vec::new(), Vec::new(), Vec::new());
    for (v, inside) in inside.iter_mut().enumerate() {
        if !*inside {
            continue;
        }
        // The link of `v`: the side opposite it in each of its facets. One
        // fan when those sides make one connected cycle: a union–find over
        // their ends.
        link.clear();
        for &f in mesh.vertex_facets().row(v) {
            let f = facets[f as usize];
            if let Some(k) = f.iter().position(|&w| w as usize == v) {
                link.push((f[(k + 1) % 3], f[(k + 2) % 3]));
            }
        }
        ends.clear();
        ends.extend(link.iter().flat_map(|&(a, b)| [a, b]));
        ends.sort_unstable();
        ends.dedup();
        parent.clear();
        parent.extend(0..ends.len());
        let find = |parent: &mut Vec<usize>, mut i: usize| {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        };
        let mut components = ends.len();
        for &(a, b) in &link {
            let index = |w: u32| ends.binary_search(&w).expect("an end of the link");
            let (ra, rb) = (find(&mut parent, index(a)), find(&mut parent, index(b)));
            if ra != rb {
                parent[ra] = rb;
                components -= 1;
            }
        }
        if components > 1 {
            *inside = false;
        }
    }
    inside
}

/// Area-weighted vertex normals (not normalised), from every facet.
fn area_normals(mesh: &Mesh) -> Vec<DVec3> {
    let p = mesh.positions();
    let mut normal = vec![DVec3::ZERO; p.len()];
    for f in mesh.facets() {
        let [a, b, c] = f.map(|v| p[v as usize]);
        let n = (b - a).cross(c - a);
        for &v in f {
            normal[v as usize] += n;
        }
    }
    normal
}

/// `H` at every vertex from assembled operators, `None` where `usable` is
/// false or the vertex has no mass.
fn mean_from(mesh: &Mesh, ops: &Operators, normal: &[DVec3], usable: &[bool]) -> Vec<Option<f64>> {
    let p = mesh.positions();
    let columns: Vec<Vec<f64>> = (0..3)
        .map(|k| ops.apply(&p.iter().map(|v| v[k]).collect::<Vec<_>>()))
        .collect();
    (0..p.len())
        .map(|i| {
            let m = ops.mass[i];
            (usable[i] && m > 0.0).then(|| {
                let lv = DVec3::new(columns[0][i], columns[1][i], columns[2][i]) / m;
                // L V points against the normal where the surface is convex.
                let sign = if lv.dot(normal[i]) > 0.0 { -1.0 } else { 1.0 };
                sign * 0.5 * lv.length()
            })
        })
        .collect()
}

/// The angle sum and the area by `mass` at every vertex.
fn angles_and_areas(mesh: &Mesh, mass: Mass, rule: DegenerateRule) -> (Vec<f64>, Vec<f64>) {
    let p = mesh.positions();
    let mut angle = vec![0.0f64; p.len()];
    let mut area = vec![0.0f64; p.len()];
    for f in mesh.facets() {
        let q = f.map(|v| p[v as usize]);
        let Some((w, facet_area)) = facet_cotangents(q, rule) else {
            continue;
        };
        let shares = corner_areas(mass, q, w, facet_area);
        for k in 0..3 {
            let (o, u, v) = (q[k], q[(k + 1) % 3], q[(k + 2) % 3]);
            let (e1, e2) = (u - o, v - o);
            angle[f[k] as usize] += e1.cross(e2).length().atan2(e1.dot(e2));
            area[f[k] as usize] += shares[k];
        }
    }
    (angle, area)
}

/// `K` at every vertex from angle sums and areas.
fn gaussian_from(angle: &[f64], area: &[f64], usable: &[bool]) -> Vec<Option<f64>> {
    (0..angle.len())
        .map(|i| (usable[i] && area[i] > 0.0).then(|| (2.0 * PI - angle[i]) / area[i]))
        .collect()
}

/// Per-vertex mean curvature `H` (signed; see the module docs), `None` on the
/// boundary, on non-manifold edges and vertices, and where the vertex has no
/// area.
#[must_use]
pub fn mean_curvature(mesh: &Mesh, options: &CurvatureOptions) -> Vec<Option<f64>> {
    let ops = Operators::with_mass(mesh, mesh.positions(), options.degenerate_area, options.mass);
    mean_from(mesh, &ops, &area_normals(mesh), &interior(mesh))
}

/// Per-vertex Gaussian curvature `K`, `None` on the boundary, on non-manifold
/// edges and vertices, and where the vertex has no area.
#[must_use]
pub fn gaussian_curvature(mesh: &Mesh, options: &CurvatureOptions) -> Vec<Option<f64>> {
    let rule = DegenerateRule::of_points(options.degenerate_area, mesh.positions());
    let (angle, area) = angles_and_areas(mesh, options.mass, rule);
    gaussian_from(&angle, &area, &interior(mesh))
}
