//! The terms of [`solid_angle`](super::solid_angle) for four points and one
//! triangle with explicit AVX2 intrinsics: the same operations in the same
//! order per lane, with no fused multiply-add, so the same bits.

use std::arch::x86_64::{
    __m256d, _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_sqrt_pd, _mm256_storeu_pd,
    _mm256_sub_pd,
};

use glam::DVec3;

/// The arguments `(det, den)` of the `atan2` in
/// [`solid_angle`](super::solid_angle) for the points `(x[l], y[l], z[l])`
/// and the triangle `t`: `solid_angle(q[l], t) == 2.0 * det[l].atan2(den[l])`
/// bit for bit.
///
/// # Safety
/// The CPU has AVX2.
#[inline]
#[target_feature(enable = "avx2")]
pub(crate) unsafe fn solid_angle_terms_avx2(
    x: &[f64; 4],
    y: &[f64; 4],
    z: &[f64; 4],
    t: &[DVec3; 3],
) -> ([f64; 4], [f64; 4]) {
    // SAFETY: the loads and the stores read and write four `f64` of arrays
    // of four; the caller guarantees AVX2.
    unsafe {
        let (px, py, pz) = (
            _mm256_loadu_pd(x.as_ptr()),
            _mm256_loadu_pd(y.as_ptr()),
            _mm256_loadu_pd(z.as_ptr()),
        );
        let s = |v: f64| _mm256_set1_pd(v);
        let mul = |a: __m256d, b: __m256d| _mm256_mul_pd(a, b);
        let add = |a: __m256d, b: __m256d| _mm256_add_pd(a, b);
        let sub = |a: __m256d, b: __m256d| _mm256_sub_pd(a, b);
        let rel = |c: DVec3| (sub(s(c.x), px), sub(s(c.y), py), sub(s(c.z), pz));
        let dot = |u: (__m256d, __m256d, __m256d), v: (__m256d, __m256d, __m256d)| {
            add(add(mul(u.0, v.0), mul(u.1, v.1)), mul(u.2, v.2))
        };
        let (a, b, c) = (rel(t[0]), rel(t[1]), rel(t[2]));
        let (la, lb, lc) = (
            _mm256_sqrt_pd(dot(a, a)),
            _mm256_sqrt_pd(dot(b, b)),
            _mm256_sqrt_pd(dot(c, c)),
        );
        // b × c as glam computes it.
        let bc = (
            sub(mul(b.1, c.2), mul(c.1, b.2)),
            sub(mul(b.2, c.0), mul(c.2, b.0)),
            sub(mul(b.0, c.1), mul(c.0, b.1)),
        );
        let det = dot(a, bc);
        let den = add(
            add(add(mul(mul(la, lb), lc), mul(dot(a, b), lc)), mul(dot(b, c), la)),
            mul(dot(c, a), lb),
        );
        let mut out = ([0.0; 4], [0.0; 4]);
        _mm256_storeu_pd(out.0.as_mut_ptr(), det);
        _mm256_storeu_pd(out.1.as_mut_ptr(), den);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solid_angle;

    #[test]
    fn avx2_solid_angles_equal_the_scalar_ones_bit_for_bit() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2: skipped");
            return;
        }
        let mut rng = surface_testkit::Rng::new(0x2545_f491_4f6c_dd1d);
        // Uniform in [-1, 1).
        let mut unit = move || 2.0 * rng.unit() - 1.0;
        for round in 0..2000 {
            let scale = 10f64.powi(round % 7 - 3);
            let mut v = || DVec3::new(unit(), unit(), unit()) * scale;
            let t = [v(), v(), v()];
            let mut q: [DVec3; 4] = std::array::from_fn(|_| v());
            if round % 13 == 0 {
                // A point on a corner and one on an edge.
                q[0] = t[1];
                q[1] = 0.5 * (t[0] + t[2]);
            }
            let (x, y, z) = (q.map(|p| p.x), q.map(|p| p.y), q.map(|p| p.z));
            // SAFETY: the CPU has AVX2, just checked.
            let (det, den) = unsafe { solid_angle_terms_avx2(&x, &y, &z, &t) };
            for l in 0..4 {
                let scalar = solid_angle(q[l], t);
                let simd = 2.0 * det[l].atan2(den[l]);
                assert_eq!(scalar.to_bits(), simd.to_bits(), "{round} {l}");
            }
        }
    }
}
