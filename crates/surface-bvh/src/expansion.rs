//! The order-2 dipole expansion of Barill, Dickson, Schmidt, Levin &
//! Jacobson, *Fast winding numbers for soups and clouds* (SIGGRAPH 2018), for
//! one tree node: its moments ([`Expansion`], integrated exactly over each
//! triangle, merged up the tree) and the far field folded for evaluation
//! ([`FarField`]).
//!
//! For a node, in `f64`: the area-weighted centroid `p̃` and the moments
//! `∫ n dA`, `∫ (x − p̃) ⊗ n dA` and `∫ (x − p̃) ⊗ (x − p̃) ⊗ n dA`
//! (children's moments are shifted to the parent's centre).

use std::f64::consts::PI;

use glam::DVec3;

#[cfg(target_arch = "x86_64")]
mod avx2;

/// The order-2 expansion of one node.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Expansion {
    /// The expansion centre `p̃` (area-weighted centroid; the box centre when
    /// the node has no area).
    pub center: DVec3,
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
    /// No moments yet, about the area-weighted centre `weighted / area`, or
    /// the box centre when there is no area.
    fn empty_about(weighted: DVec3, area: f64, lo: DVec3, hi: DVec3) -> Self {
        Self {
            center: if area > 0.0 {
                weighted / area
            } else {
                0.5 * (lo + hi)
            },
            area,
            ..Self::default()
        }
    }

    /// The moments of some triangles about `center`.
    pub(crate) fn of_triangles<'a>(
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
        let mut e = Self::empty_about(weighted, area, lo, hi);
        let center = e.center;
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
    pub(crate) fn merge(a: &Self, b: &Self, lo: DVec3, hi: DVec3) -> Self {
        let mut e = Self::empty_about(a.area * a.center + b.area * b.center, a.area + b.area, lo, hi);
        let center = e.center;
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
#[cfg(test)]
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

/// `CUBIC_SLOT[p][i]`: the `CUBIC` monomial of axes `i` and `PAIRS[p]`
/// (the position of the sorted triple; checked by a test).
const CUBIC_SLOT: [[usize; 3]; 6] = [[0, 1, 2], [1, 3, 4], [2, 4, 5], [3, 6, 7], [4, 7, 8], [5, 8, 9]];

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
    /// `15/2 Σ T_{jki} r_i r_j r_k / 4π` as coefficients of the `CUBIC` monomials.
    c: [f64; 10],
}

impl FarField {
    pub(crate) fn of(e: &Expansion) -> Self {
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
                f.c[CUBIC_SLOT[p][i]] += 7.5 * k * multiplicity * value;
            }
        }
        f
    }

    /// The far-field winding number at `r = p̃ − q`.
    #[cfg(test)]
    pub(crate) fn evaluate(&self, r: DVec3) -> f64 {
        self.evaluate_xyz(r.x, r.y, r.z, r.length_squared())
    }

    /// [`evaluate`](Self::evaluate) at `r = (x, y, z)` with `d2 = r · r`
    /// given: one square root and one division, the powers of `1 / |r|`
    /// by products, and the three orders nested as
    /// `(o₀₁ + (m + c / |r|²) / |r|²) / |r|³`.
    #[inline(always)]
    pub(crate) fn evaluate_xyz(&self, x: f64, y: f64, z: f64, d2: f64) -> f64 {
        let inv = 1.0 / d2.sqrt();
        let inv2 = inv * inv;
        let inv3 = inv2 * inv;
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
        (order01 + (quad + cubic * inv2) * inv2) * inv3
    }

    /// The far field at `r = unit / s` for `unit` of about unit size and `s`
    /// a power of two (`far::unit_scaled`), for points so far that `r`'s
    /// powers overflow: the terms of degree −2, −3 and −4 in `r` are
    /// evaluated at `unit` and scaled by `s²`, `s³` and `s⁴` one factor at a
    /// time (so the smaller ones underflow to 0, never to NaN).
    pub(crate) fn evaluate_far(&self, unit: DVec3, s: f64) -> f64 {
        let (x, y, z) = (unit.x, unit.y, unit.z);
        let inv = 1.0 / unit.length();
        let inv2 = inv * inv;
        let inv3 = inv2 * inv;
        let [a0, a1, a2] = self.a;
        let [m0, m1, m2, m3, m4, m5] = self.m;
        let [g0, g1, g2] = self.g;
        let c = &self.c;
        let quadratic = x * (m0 * x + m1 * y + m2 * z) + y * (m3 * y + m4 * z) + m5 * z * z;
        let cubic = x * (x * (c[0] * x + c[1] * y + c[2] * z) + y * (c[3] * y + c[4] * z) + c[5] * z * z)
            + y * (y * (c[6] * y + c[7] * z) + c[8] * z * z)
            + c[9] * z * z * z;
        let degree2 = (a0 * x + a1 * y + a2 * z) * inv3;
        let degree3 = (self.t + quadratic * inv2) * inv3;
        let degree4 = (g0 * x + g1 * y + g2 * z + cubic * inv2) * inv2 * inv3;
        degree2 * s * s + degree3 * s * s * s + degree4 * s * s * s * s
    }

    /// [`evaluate_xyz`](Self::evaluate_xyz) for `P` points side by side
    /// (the same operations per lane, so the same results bit for bit).
    #[inline(always)]
    pub(crate) fn evaluate_lanes<const P: usize>(
        &self,
        x: &[f64; P],
        y: &[f64; P],
        z: &[f64; P],
        d2: &[f64; P],
    ) -> [f64; P] {
        let [a0, a1, a2] = self.a;
        let [m0, m1, m2, m3, m4, m5] = self.m;
        let [g0, g1, g2] = self.g;
        let c = &self.c;
        let mut out = [0.0; P];
        // One loop per step, so that the compiler keeps the lanes side by side.
        for l in 0..P {
            out[l] = 1.0 / d2[l].sqrt();
        }
        for l in 0..P {
            let (x, y, z, inv) = (x[l], y[l], z[l], out[l]);
            let inv2 = inv * inv;
            let inv3 = inv2 * inv;
            let order01 = a0 * x + a1 * y + a2 * z + self.t;
            let quad = x * (m0 * x + m1 * y + m2 * z)
                + y * (m3 * y + m4 * z)
                + m5 * z * z
                + g0 * x
                + g1 * y
                + g2 * z;
            let cubic = x * (x * (c[0] * x + c[1] * y + c[2] * z) + y * (c[3] * y + c[4] * z) + c[5] * z * z)
                + y * (y * (c[6] * y + c[7] * z) + c[8] * z * z)
                + c[9] * z * z * z;
            out[l] = (order01 + (quad + cubic * inv2) * inv2) * inv3;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solid_angle;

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
    fn scaled_far_fields_equal_the_plain_ones_and_scale_beyond_overflow() {
        let t = [
            DVec3::new(0.1, 0.0, 0.0),
            DVec3::new(1.0, 0.2, 0.1),
            DVec3::new(0.3, 0.9, -0.2),
        ];
        let f = FarField::of(&Expansion::of_triangles(
            [t].iter(),
            DVec3::splat(-1.0),
            DVec3::splat(1.0),
        ));
        for r in [
            DVec3::new(3.0, -5.0, 8.0),
            DVec3::new(-40.0, 0.5, 1.0),
            DVec3::splat(1e3),
        ] {
            let s = 2f64.powi(-(r.abs().max_element().log2().floor() as i32));
            let (plain, scaled) = (f.evaluate(r), f.evaluate_far(r * s, s));
            assert!(
                (plain - scaled).abs() <= 1e-12 * plain.abs(),
                "{r}: {plain:e} {scaled:e}"
            );
            // Far enough the leading term (degree −2) is all: w |r|² is the
            // same at 2²⁰⁰ and 2⁴⁵⁰ times the distance.
            let (m, n) = (2f64.powi(-200), 2f64.powi(-450));
            let (a, b) = (
                f.evaluate_far(r * s, s * m) / m / m,
                f.evaluate_far(r * s, s * n) / n / n,
            );
            assert!(a != 0.0 && (a - b).abs() <= 1e-12 * a.abs(), "{r}: {a:e} {b:e}");
        }
    }

    #[test]
    fn cubic_slots_are_the_sorted_triples() {
        for (p, &(j, l)) in PAIRS.iter().enumerate() {
            for i in 0..3 {
                let mut idx = [i, j, l];
                idx.sort_unstable();
                assert_eq!(CUBIC[CUBIC_SLOT[p][i]], idx, "{p} {i}");
            }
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
