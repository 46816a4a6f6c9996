//! Generalized winding numbers (Jacobson, Kavan & Sorkine-Hornung, *Robust
//! inside-outside segmentation using generalized winding numbers*, SIGGRAPH
//! 2013): exact, as the sum of signed solid angles (van Oosterom & Strackee
//! 1983), and fast, by the hierarchical dipole expansion of Barill, Dickson,
//! Schmidt, Levin & Jacobson, *Fast winding numbers for soups and clouds*
//! (SIGGRAPH 2018), to order 2 on the nodes of the [`Bvh`].
//!
//! For every node, in `f64`: the area-weighted centroid `p̃`, a radius `r`
//! bounding every facet point's distance from `p̃` (the farthest corner of
//! the node box), and the moments `∫ n dA`, `∫ (x − p̃) ⊗ n dA` and
//! `∫ (x − p̃) ⊗ (x − p̃) ⊗ n dA`, integrated exactly over each triangle
//! (children's moments are shifted to the parent's centre). A query at `q`
//! uses a node's expansion when `|q − p̃| > β r`, descends otherwise, and sums
//! leaves exactly. The error falls as `β` grows (about `β⁻³` at order 2).

use std::f64::consts::PI;

use glam::DVec3;
use rayon::prelude::*;
use surface_core::Mesh;

use crate::closest::for_each_point;
use crate::tree::{CHUNK, Stack, box_of};
use crate::{BuildError, Bvh, QueryError, solid_angle};

/// How winding numbers are computed: exactly, or fast with accuracy `β`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindingAccuracy {
    /// `None`: the exact sum over all facets. `Some(β)`: Barill et al.'s
    /// expansion for nodes farther than `β` radii; finite and `≥ 1`.
    beta: Option<f64>,
}

impl WindingAccuracy {
    /// The exact sum of solid angles over all facets: O(facets) per query.
    pub const EXACT: Self = Self { beta: None };

    /// The fast expansion at Barill et al.'s default `β = 2`.
    pub const FAST: Self = Self { beta: Some(2.0) };

    /// The fast expansion with accuracy `beta` (larger is slower and more
    /// accurate).
    ///
    /// # Errors
    /// [`QueryError::BadBeta`] unless `beta` is finite and at least 1 (below 1
    /// the expansion does not converge).
    pub fn fast(beta: f64) -> Result<Self, QueryError> {
        if beta.is_finite() && beta >= 1.0 {
            Ok(Self { beta: Some(beta) })
        } else {
            Err(QueryError::BadBeta(beta))
        }
    }

    /// `β`, or `None` for [`EXACT`](Self::EXACT).
    #[must_use]
    pub fn beta(&self) -> Option<f64> {
        self.beta
    }
}

impl Default for WindingAccuracy {
    fn default() -> Self {
        Self::FAST
    }
}

/// The order-2 expansion of one node.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Expansion {
    /// The expansion centre `p̃` (area-weighted centroid; the box centre when
    /// the node has no area).
    center: DVec3,
    /// Every facet point lies within this distance of `center`.
    radius: f64,
    /// Total area (weights the centre when merging children).
    area: f64,
    /// `∫ n dA`.
    n0: DVec3,
    /// `m1[j][i] = ∫ (x − p̃)_j n_i dA`.
    m1: [[f64; 3]; 3],
    /// `t2[pair(j, k)][i] = ∫ (x − p̃)_j (x − p̃)_k n_i dA`, pairs 00 01 02 11 12 22.
    t2: [[f64; 3]; 6],
}

/// The (j, k) index pairs of the symmetric second moment.
const PAIRS: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];

/// `pair(j, k)` for `j, k` in `0..3`.
const PAIR_OF: [[usize; 3]; 3] = [[0, 1, 2], [1, 3, 4], [2, 4, 5]];

impl Expansion {
    /// The moments of some triangles about `center`.
    fn of_triangles<'a>(
        triangles: impl Iterator<Item = &'a [DVec3; 3]> + Clone,
        lo: DVec3,
        hi: DVec3,
    ) -> Self {
        let mut area = 0.0;
        let mut weighted = DVec3::ZERO;
        for t in triangles.clone() {
            let a = 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).length();
            area += a;
            weighted += a * (t[0] + t[1] + t[2]) / 3.0;
        }
        let center = if area > 0.0 {
            weighted / area
        } else {
            0.5 * (lo + hi)
        };
        let farthest = triangles
            .clone()
            .flatten()
            .map(|&x| (x - center).length())
            .fold(0.0, f64::max);
        let mut e = Self {
            center,
            radius: farthest.min(radius(center, lo, hi)),
            area,
            ..Self::default()
        };
        for t in triangles {
            let an = 0.5 * (t[1] - t[0]).cross(t[2] - t[0]);
            let d = t.map(|x| x - center);
            let s = d[0] + d[1] + d[2];
            e.n0 += an;
            for j in 0..3 {
                for i in 0..3 {
                    e.m1[j][i] += s[j] / 3.0 * an[i];
                }
            }
            for (p, &(j, k)) in PAIRS.iter().enumerate() {
                let second = (d[0][j] * d[0][k] + d[1][j] * d[1][k] + d[2][j] * d[2][k] + s[j] * s[k]) / 12.0;
                for i in 0..3 {
                    e.t2[p][i] += second * an[i];
                }
            }
        }
        e
    }

    /// The expansion of a parent from its children's, about their
    /// area-weighted centre.
    fn merge(a: &Self, b: &Self, lo: DVec3, hi: DVec3) -> Self {
        let area = a.area + b.area;
        let center = if area > 0.0 {
            (a.area * a.center + b.area * b.center) / area
        } else {
            0.5 * (lo + hi)
        };
        let children = [a, b].map(|c| (c.center - center).length() + c.radius);
        let mut e = Self {
            center,
            radius: radius(center, lo, hi).min(children[0].max(children[1])),
            area,
            ..Self::default()
        };
        for c in [a, b] {
            let delta = c.center - center;
            e.n0 += c.n0;
            for j in 0..3 {
                for i in 0..3 {
                    e.m1[j][i] += c.m1[j][i] + delta[j] * c.n0[i];
                }
            }
            for (p, &(j, k)) in PAIRS.iter().enumerate() {
                for i in 0..3 {
                    e.t2[p][i] += c.t2[p][i]
                        + delta[j] * c.m1[k][i]
                        + delta[k] * c.m1[j][i]
                        + delta[j] * delta[k] * c.n0[i];
                }
            }
        }
        e
    }
}

/// The monomials `x^a y^b z^c` of degree 3, as sorted axis triples.
const CUBIC: [[usize; 3]; 10] = [
    [0, 0, 0],
    [0, 0, 1],
    [0, 0, 2],
    [0, 1, 1],
    [0, 1, 2],
    [0, 2, 2],
    [1, 1, 1],
    [1, 1, 2],
    [1, 2, 2],
    [2, 2, 2],
];

/// The far field of a node, folded for evaluation: with `r = p̃ − q`,
/// `w ≈ (a·r + t) / |r|³ + (m(r) + g·r) / |r|⁵ + c(r) / |r|⁷`, where `m` and
/// `c` are the symmetric quadratic and cubic forms of the order-1 and order-2
/// terms (the Taylor expansion of `(x − q) / (4π |x − q|³)` about `p̃`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct FarField {
    /// `∫ n dA / 4π`.
    a: [f64; 3],
    /// `tr(M₁) / 4π`.
    t: f64,
    /// `−3 rᵀ M₁ r / 4π` as coefficients of xx xy xz yy yz zz.
    m: [f64; 6],
    /// `−3/2 (2 Σᵢ T_{i k i} + Σⱼ T_{j j k}) / 4π`, per `k`.
    g: [f64; 3],
    /// `15/2 Σ T_{jki} r_i r_j r_k / 4π` as coefficients of the [`CUBIC`] monomials.
    c: [f64; 10],
}

impl FarField {
    fn of(e: &Expansion) -> Self {
        let k = 1.0 / (4.0 * PI);
        let m1 = &e.m1;
        let t2 = &e.t2;
        let mut f = Self {
            a: (e.n0 * k).to_array(),
            t: (m1[0][0] + m1[1][1] + m1[2][2]) * k,
            ..Self::default()
        };
        for (p, &(j, i)) in PAIRS.iter().enumerate() {
            let sym = if i == j { m1[j][i] } else { m1[j][i] + m1[i][j] };
            f.m[p] = -3.0 * k * sym;
        }
        for kk in 0..3 {
            let u: f64 = (0..3).map(|i| t2[PAIR_OF[i][kk]][i]).sum();
            let v = t2[0][kk] + t2[3][kk] + t2[5][kk];
            f.g[kk] = -1.5 * k * (2.0 * u + v);
        }
        for (p, moment) in t2.iter().enumerate() {
            let (j, l) = PAIRS[p];
            // The unordered pair (j, l) stands for both orders when j ≠ l.
            let multiplicity = if j == l { 1.0 } else { 2.0 };
            for (i, &value) in moment.iter().enumerate() {
                let mut idx = [i, j, l];
                idx.sort_unstable();
                let slot = CUBIC.iter().position(|&c| c == idx).unwrap_or(0);
                f.c[slot] += 7.5 * k * multiplicity * value;
            }
        }
        f
    }

    /// The far-field winding number at `r = p̃ − q`.
    #[inline(always)]
    fn evaluate(&self, r: DVec3) -> f64 {
        let (x, y, z) = (r.x, r.y, r.z);
        let d2 = r.dot(r);
        let inv2 = 1.0 / d2;
        let inv3 = inv2 / d2.sqrt();
        let inv5 = inv3 * inv2;
        let inv7 = inv5 * inv2;
        let [a0, a1, a2] = self.a;
        let [m0, m1, m2, m3, m4, m5] = self.m;
        let [g0, g1, g2] = self.g;
        let c = &self.c;
        let order01 = a0 * x + a1 * y + a2 * z + self.t;
        let quad =
            x * (m0 * x + m1 * y + m2 * z) + y * (m3 * y + m4 * z) + m5 * z * z + g0 * x + g1 * y + g2 * z;
        let cubic = x * (x * (c[0] * x + c[1] * y + c[2] * z) + y * (c[3] * y + c[4] * z) + c[5] * z * z)
            + y * (y * (c[6] * y + c[7] * z) + c[8] * z * z)
            + c[9] * z * z * z;
        order01 * inv3 + quad * inv5 + cubic * inv7
    }
}

/// The distance from `center` to the farthest corner of box `[lo, hi]`.
fn radius(center: DVec3, lo: DVec3, hi: DVec3) -> f64 {
    (center - lo).abs().max((hi - center).abs()).length()
}

/// Generalized winding numbers of a mesh: exact and fast (Barill et al. 2018)
/// on one [`Bvh`], with `is_inside` as `w > 0.5`, robust on open,
/// non-manifold and self-intersecting meshes where ray parity fails.
///
/// ```
/// use surface_bvh::{WindingAccuracy, WindingNumbers};
/// use surface_core::{Mesh, glam::DVec3};
///
/// // A tetrahedron, outward oriented.
/// let positions = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
/// let mesh = Mesh::from_indexed(positions, vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])?;
/// let w = WindingNumbers::new(&mesh)?;
/// let inside = DVec3::splat(0.1);
/// assert!((w.winding_number(inside, WindingAccuracy::EXACT) - 1.0).abs() < 1e-12);
/// assert!(w.is_inside(inside) && !w.is_inside(DVec3::splat(2.0)));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct WindingNumbers {
    /// The tree the expansions belong to.
    bvh: Bvh,
    /// Per node of `bvh`, in node order: the expansion centre and `β`-free
    /// radius (`[x, y, z, r]`), read by every visit.
    spheres: Vec<[f64; 4]>,
    /// Per node: the far field, read only where it is used.
    far: Vec<FarField>,
}

impl WindingNumbers {
    /// Builds the tree and the expansions.
    ///
    /// # Errors
    /// As [`Bvh::new`].
    pub fn new(mesh: &Mesh) -> Result<Self, BuildError> {
        Ok(Self::from_bvh(Bvh::new(mesh)?))
    }

    /// Adds the expansions to a built tree.
    #[must_use]
    pub fn from_bvh(bvh: Bvh) -> Self {
        let (spheres, far) = far_fields(&bvh);
        Self { bvh, spheres, far }
    }

    /// The tree.
    #[must_use]
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    /// Gives the tree back.
    #[must_use]
    pub fn into_bvh(self) -> Bvh {
        self.bvh
    }

    /// The winding number at `q`: 1 inside a closed outward surface, 0
    /// outside, fractional near holes. NaN when `q` is not finite.
    #[must_use]
    pub fn winding_number(&self, q: DVec3, accuracy: WindingAccuracy) -> f64 {
        match accuracy.beta {
            None => self.bvh.winding_number_exact(q),
            Some(beta) => fast_winding(&self.bvh, &self.spheres, &self.far, q, beta),
        }
    }

    /// Whether `q` is inside: the fast winding number (`β = 2`) exceeds 0.5.
    #[must_use]
    pub fn is_inside(&self, q: DVec3) -> bool {
        self.winding_number(q, WindingAccuracy::FAST) > 0.5
    }

    /// Winding numbers of many points in parallel (fixed chunks; the same
    /// for any thread count) into `out`.
    ///
    /// # Errors
    /// [`QueryError::LengthMismatch`] when `out` is not as long as `points`.
    pub fn winding_numbers(
        &self,
        points: &[DVec3],
        accuracy: WindingAccuracy,
        out: &mut [f64],
    ) -> Result<(), QueryError> {
        for_each_point(points, out, |q| self.winding_number(q, accuracy))
    }

    /// Checks the tree and that the expansions match it.
    ///
    /// # Errors
    /// A message naming the first broken invariant.
    pub fn validate(&self) -> Result<(), String> {
        self.bvh.validate()?;
        if (self.spheres.clone(), self.far.clone()) != far_fields(&self.bvh) {
            return Err("the expansions do not belong to the tree".into());
        }
        Ok(())
    }
}

impl Bvh {
    /// The exact winding number at `q`: the sum of the signed solid angles of
    /// all facets over 4π, in leaf order. NaN when `q` is not finite.
    #[must_use]
    pub fn winding_number_exact(&self, q: DVec3) -> f64 {
        self.leaf_facets()
            .iter()
            .map(|f| solid_angle(q, f.corners))
            .sum::<f64>()
            / (4.0 * PI)
    }
}

/// The exact winding number by brute force over the facets of `mesh`, in
/// facet order: an independent reference for tests.
#[must_use]
pub fn winding_number_brute_force(mesh: &Mesh, q: DVec3) -> f64 {
    let positions = mesh.positions();
    mesh.facets()
        .iter()
        .map(|f| solid_angle(q, f.map(|v| positions[v as usize])))
        .sum::<f64>()
        / (4.0 * PI)
}

/// The expansions of every node of `bvh`: leaves in parallel, then inner
/// nodes children-first.
fn expansions(bvh: &Bvh) -> Vec<Expansion> {
    let nodes = bvh.nodes();
    let facets = bvh.leaf_facets();
    let mut out: Vec<Expansion> = nodes
        .par_iter()
        .with_min_len(CHUNK)
        .map(|n| {
            if n.is_leaf() {
                let (lo, hi) = box_of(n);
                let start = n.first_index as usize;
                let range = &facets[start..start + n.prim_count as usize];
                Expansion::of_triangles(range.iter().map(|f| &f.corners), lo, hi)
            } else {
                Expansion::default()
            }
        })
        .collect();
    if nodes.is_empty() {
        return out;
    }
    let mut preorder = Vec::with_capacity(nodes.len());
    let mut stack = vec![0u32];
    while let Some(i) = stack.pop() {
        let n = &nodes[i as usize];
        if !n.is_leaf() {
            preorder.push(i);
            stack.push(n.first_index);
            stack.push(n.first_index + 1);
        }
    }
    for &i in preorder.iter().rev() {
        let n = &nodes[i as usize];
        let (lo, hi) = box_of(n);
        let c = n.first_index as usize;
        out[i as usize] = Expansion::merge(&out[c], &out[c + 1], lo, hi);
    }
    out
}

/// The centres, radii and far fields of every node of `bvh`.
fn far_fields(bvh: &Bvh) -> (Vec<[f64; 4]>, Vec<FarField>) {
    let e = expansions(bvh);
    let spheres = e
        .iter()
        .map(|e| [e.center.x, e.center.y, e.center.z, e.radius])
        .collect();
    let far = e.par_iter().with_min_len(CHUNK).map(FarField::of).collect();
    (spheres, far)
}

/// Barill et al.'s traversal: expansions for far nodes, exact sums in near
/// leaves; always in the same order for the same tree.
pub(crate) fn fast_winding(bvh: &Bvh, spheres: &[[f64; 4]], far: &[FarField], q: DVec3, beta: f64) -> f64 {
    let nodes = bvh.nodes();
    if nodes.is_empty() {
        return 0.0;
    }
    if !q.is_finite() {
        return f64::NAN;
    }
    let facets = bvh.leaf_facets();
    let beta2 = beta * beta;
    let mut total = 0.0;
    let mut exact = 0.0;
    let mut stack: Stack<u32> = Stack::for_depth(bvh.depth() + 1);
    stack.push(0);
    while let Some(i) = stack.pop() {
        let [x, y, z, radius] = spheres[i as usize];
        let r = DVec3::new(x, y, z) - q;
        let n = &nodes[i as usize];
        if r.length_squared() > beta2 * radius * radius {
            total += far[i as usize].evaluate(r);
        } else if n.is_leaf() {
            let start = n.first_index as usize;
            for f in &facets[start..start + n.prim_count as usize] {
                exact += solid_angle(q, f.corners);
            }
        } else {
            stack.push(n.first_index + 1);
            stack.push(n.first_index);
        }
    }
    total + exact / (4.0 * PI)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expansion_of_one_triangle_converges_to_its_solid_angle() {
        let t = [
            DVec3::new(0.1, 0.0, 0.0),
            DVec3::new(1.0, 0.2, 0.1),
            DVec3::new(0.3, 0.9, -0.2),
        ];
        let e = Expansion::of_triangles([t].iter(), DVec3::splat(-1.0), DVec3::splat(1.0));
        let mut last = f64::INFINITY;
        for d in [4.0, 8.0, 16.0, 32.0] {
            let q = DVec3::new(0.3, -0.5, 0.8).normalize() * d;
            let exact = solid_angle(q, t) / (4.0 * PI);
            let approx = FarField::of(&e).evaluate(e.center - q);
            let rel = (approx - exact).abs() / exact.abs();
            // Order 2: the relative error falls as (r / d)³.
            assert!(
                rel < 0.05 * (1.0 / d).powi(3) * 64.0,
                "{d}: {exact:e} vs {approx:e}"
            );
            assert!(rel < last / 6.0, "{d}: {rel:e} after {last:e}");
            last = rel;
        }
    }

    #[test]
    fn merged_moments_equal_direct_moments() {
        let t1 = [
            DVec3::new(0.1, 0.0, 0.0),
            DVec3::new(1.0, 0.2, 0.1),
            DVec3::new(0.3, 0.9, -0.2),
        ];
        let t2 = [
            DVec3::new(2.1, 0.5, 0.0),
            DVec3::new(1.0, 1.2, 0.7),
            DVec3::new(1.3, -0.9, 0.2),
        ];
        let (lo, hi) = (DVec3::splat(-3.0), DVec3::splat(3.0));
        let a = Expansion::of_triangles([t1].iter(), lo, hi);
        let b = Expansion::of_triangles([t2].iter(), lo, hi);
        let m = Expansion::merge(&a, &b, lo, hi);
        let d = Expansion::of_triangles([t1, t2].iter(), lo, hi);
        assert!((m.center - d.center).length() < 1e-12);
        for j in 0..3 {
            for i in 0..3 {
                assert!((m.m1[j][i] - d.m1[j][i]).abs() < 1e-12);
            }
        }
        for p in 0..6 {
            for i in 0..3 {
                assert!((m.t2[p][i] - d.t2[p][i]).abs() < 1e-12, "{p} {i}");
            }
        }
    }
}
