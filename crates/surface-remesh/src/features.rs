//! Feature edges and corners: what a remeshing or decimation must keep.
//!
//! An edge is a feature when it is on the boundary, when the user marked
//! it, or when the normals of its two facets differ by more than the
//! feature angle (a dihedral-angle test, as in Botsch & Kobbelt 2004 and
//! every remesher since). Feature edges form polylines; a vertex where a
//! polyline ends, branches or bends is a *corner* and is locked, so that
//! the output's feature polylines pass through the input's corners, and
//! between two corners run along a straight piece of the input's.

use glam::DVec3;

use crate::edit::EditMesh;

/// Which edges are features, besides the boundary (always one).
#[derive(Clone, Debug, PartialEq)]
pub struct FeatureOptions {
    /// Edges whose two facets' normals differ by more than this angle, in
    /// degrees, are features; `None` detects none by angle.
    pub angle_degrees: Option<f64>,
    /// Vertices where the surface comes to a point (tips, spikes, the
    /// apex of a cone), with an angle defect `|2π − Σ angles|` above this
    /// angle in degrees, are corners; `None` for none.
    pub cone_degrees: Option<f64>,
    /// Edges the caller marks as features, as vertex pairs of the input (in
    /// either order).
    pub marked: Vec<[u32; 2]>,
}

impl FeatureOptions {
    /// Edges whose facets meet at more than 45°, tips with an angle defect
    /// above 45°, and the boundary.
    pub const SHARP_45: Self = Self {
        angle_degrees: Some(45.0),
        cone_degrees: Some(45.0),
        marked: Vec::new(),
    };

    /// No feature detection by angle; the boundary (always a feature) and
    /// marked edges only.
    pub const BOUNDARY_ONLY: Self = Self {
        angle_degrees: None,
        cone_degrees: None,
        marked: Vec::new(),
    };

    /// The option's checks.
    pub(crate) fn validate(&self) -> Result<(), crate::RemeshError> {
        if let Some(a) = self.angle_degrees
            && !(a.is_finite() && (0.0..=180.0).contains(&a))
        {
            return Err(crate::RemeshError::BadOption {
                option: "feature angle",
                requirement: "between 0 and 180 degrees",
            });
        }
        if let Some(a) = self.cone_degrees
            && !(a.is_finite() && a >= 0.0)
        {
            return Err(crate::RemeshError::BadOption {
                option: "cone angle",
                requirement: "finite and ≥ 0 degrees",
            });
        }
        Ok(())
    }
}

/// The sine below which two consecutive feature edges count as one straight
/// line (the vertex between them is no corner).
const STRAIGHT_SINE: f64 = 1e-9;

impl EditMesh {
    /// Marks the feature edges `options` asks for and locks the corners;
    /// returns the number of feature edges.
    ///
    /// # Errors
    /// [`RemeshError::BadOption`](crate::RemeshError::BadOption) for an angle out of range; a
    /// marked pair that is no edge of the mesh is named in
    /// [`RemeshError::BadOption`](crate::RemeshError::BadOption) too.
    pub fn mark_features(&mut self, options: &FeatureOptions) -> Result<usize, crate::RemeshError> {
        let count = self.mark_feature_edges(options)?;
        self.lock_corners(true);
        if let Some(cone) = options.cone_degrees {
            self.lock_cones(cone.to_radians());
        }
        Ok(count)
    }

    /// Locks the interior vertices whose angle defect exceeds `limit`
    /// radians.
    pub(crate) fn lock_cones(&mut self, limit: f64) {
        for v in 0..self.positions.len() as u32 {
            if !self.is_vertex_alive(v) || self.is_boundary_vertex(v) {
                continue;
            }
            let p = self.position(v);
            let total: f64 = self
                .outgoing(v)
                .map(|h| {
                    let (b, c) = (
                        self.position(self.head(h)),
                        self.position(self.tail(crate::edit::prev(h))),
                    );
                    (b - p).angle_between(c - p)
                })
                .sum();
            if (std::f64::consts::TAU - total).abs() > limit {
                self.set_locked(v, true);
            }
        }
    }

    /// Marks the feature edges `options` asks for, locking nothing; returns
    /// their number.
    pub(crate) fn mark_feature_edges(
        &mut self,
        options: &FeatureOptions,
    ) -> Result<usize, crate::RemeshError> {
        options.validate()?;
        let cos = options.angle_degrees.map(|a| a.to_radians().cos());
        let edges: Vec<u32> = self.edges().collect();
        for &h in &edges {
            let sharp = match (self.twin(h), cos) {
                (None, _) => true,
                (Some(t), Some(cos)) => {
                    let (a, b) = (self.facet_normal(h / 3), self.facet_normal(t / 3));
                    a != DVec3::ZERO && b != DVec3::ZERO && a.dot(b) < cos
                }
                (Some(_), None) => false,
            };
            if sharp {
                self.set_feature(h, true);
            }
        }
        for &[a, b] in &options.marked {
            let h = self.find_halfedge(a, b).ok_or(crate::RemeshError::BadOption {
                option: "marked feature edges",
                requirement: "edges of the mesh (a marked pair shares no edge)",
            })?;
            self.set_feature(h, true);
        }
        Ok(edges.iter().filter(|&&h| self.is_feature(h)).count())
    }

    /// Locks every vertex where feature polylines end or branch, and, with
    /// `bends`, where they bend.
    pub(crate) fn lock_corners(&mut self, bends: bool) {
        for v in 0..self.positions.len() as u32 {
            if !self.is_vertex_alive(v) {
                continue;
            }
            let ends = self.feature_neighbours(v);
            let corner = match ends.len() {
                0 => false,
                2 if !bends => false,
                2 => {
                    let p = self.position(v);
                    let (a, b) = (self.position(ends[0]) - p, self.position(ends[1]) - p);
                    a.cross(b).length() > STRAIGHT_SINE * a.length() * b.length() || a.dot(b) > 0.0
                }
                _ => true,
            };
            if corner {
                self.set_locked(v, true);
            }
        }
    }

    /// The vertices joined to `v` by feature edges.
    #[must_use]
    pub fn feature_neighbours(&self, v: u32) -> Vec<u32> {
        let mut out = Vec::new();
        for h in self.outgoing(v) {
            if self.is_feature(h) {
                out.push(self.head(h));
            }
            let back = crate::edit::prev(h);
            if self.twin(back).is_none() && self.is_feature(back) {
                out.push(self.tail(back));
            }
        }
        out
    }

    /// Whether `v` lies on a feature polyline.
    #[must_use]
    pub fn is_feature_vertex(&self, v: u32) -> bool {
        self.outgoing(v)
            .any(|h| self.is_feature(h) || self.is_feature(crate::edit::prev(h)))
    }
}
