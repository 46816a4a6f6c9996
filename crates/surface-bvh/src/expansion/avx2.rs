//! [`FarField::evaluate_lanes`] and the walk's far-field step for four
//! points with explicit AVX2 intrinsics: the same operations in the same
//! order per lane, with no fused multiply-add, so the same bits as the
//! scalar code.

use std::arch::x86_64::{
    __m128i, __m256d, _CMP_GT_OQ, _mm_andnot_si128, _mm_blendv_epi8, _mm_cmpgt_epi32, _mm_loadu_si128,
    _mm_set1_epi32, _mm_storeu_si128, _mm256_add_pd, _mm256_and_pd, _mm256_castpd_si256, _mm256_castsi256_pd,
    _mm256_castsi256_si128, _mm256_cmp_pd, _mm256_cvtepi32_epi64, _mm256_div_pd, _mm256_loadu_pd,
    _mm256_movemask_pd, _mm256_mul_pd, _mm256_permutevar8x32_epi32, _mm256_set_epi32, _mm256_set1_pd,
    _mm256_sqrt_pd, _mm256_storeu_pd,
};

use super::FarField;

impl FarField {
    /// [`evaluate_lanes`](Self::evaluate_lanes) for four lanes in AVX2
    /// registers, equal to it bit for bit.
    ///
    /// # Safety
    /// The CPU has AVX2.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(crate) unsafe fn evaluate_lanes_avx2(
        &self,
        x: &[f64; 4],
        y: &[f64; 4],
        z: &[f64; 4],
        d2: &[f64; 4],
    ) -> [f64; 4] {
        // SAFETY: the loads and the store read and write four `f64` of
        // arrays of four; the caller guarantees AVX2.
        unsafe {
            let (x, y, z) = (
                _mm256_loadu_pd(x.as_ptr()),
                _mm256_loadu_pd(y.as_ptr()),
                _mm256_loadu_pd(z.as_ptr()),
            );
            let s = |v: f64| _mm256_set1_pd(v);
            let mul = |a: __m256d, b: __m256d| _mm256_mul_pd(a, b);
            let add = |a: __m256d, b: __m256d| _mm256_add_pd(a, b);
            let inv = _mm256_div_pd(s(1.0), _mm256_sqrt_pd(_mm256_loadu_pd(d2.as_ptr())));
            let inv2 = mul(inv, inv);
            let inv3 = mul(inv2, inv);
            let [a0, a1, a2] = self.a.map(s);
            let [m0, m1, m2, m3, m4, m5] = self.m.map(s);
            let [g0, g1, g2] = self.g.map(s);
            let c = self.c.map(s);
            // a0 * x + a1 * y + a2 * z + t
            let order01 = add(add(add(mul(a0, x), mul(a1, y)), mul(a2, z)), s(self.t));
            // x * (m0 * x + m1 * y + m2 * z) + y * (m3 * y + m4 * z) + m5 * z * z
            //     + g0 * x + g1 * y + g2 * z
            let q0 = mul(x, add(add(mul(m0, x), mul(m1, y)), mul(m2, z)));
            let q1 = mul(y, add(mul(m3, y), mul(m4, z)));
            let q2 = mul(mul(m5, z), z);
            let quad = add(add(add(add(add(q0, q1), q2), mul(g0, x)), mul(g1, y)), mul(g2, z));
            // x * (x * (c0 x + c1 y + c2 z) + y * (c3 y + c4 z) + c5 z z)
            //     + y * (y * (c6 y + c7 z) + c8 z z) + c9 z z z
            let cx = mul(x, add(add(mul(c[0], x), mul(c[1], y)), mul(c[2], z)));
            let cy = mul(y, add(mul(c[3], y), mul(c[4], z)));
            let cz = mul(mul(c[5], z), z);
            let cubic_x = mul(x, add(add(cx, cy), cz));
            let dy = mul(y, add(mul(c[6], y), mul(c[7], z)));
            let dz = mul(mul(c[8], z), z);
            let cubic_y = mul(y, add(dy, dz));
            let cubic_z = mul(mul(mul(c[9], z), z), z);
            let cubic = add(add(cubic_x, cubic_y), cubic_z);
            // (order01 + (quad + cubic * inv2) * inv2) * inv3
            let w = mul(add(order01, mul(add(quad, mul(cubic, inv2)), inv2)), inv3);
            let mut out = [0.0; 4];
            _mm256_storeu_pd(out.as_mut_ptr(), w);
            out
        }
    }
}

impl FarField {
    /// One far-field step of a four-point walk at node `i`: the lanes with
    /// `until[l] <= i` and `d2[l] > bound` (the far ones) add this field at
    /// `(x, y, z)` to `total` and skip to `next` (`until[l] = next`); the
    /// others are left as they were, bit for bit (they add `+0`, and a sum
    /// that starts at `+0` is never `−0`). The masks are vector operations,
    /// not branches per lane (which mispredicted about 19 times per point
    /// in the ico5 box). Node indices are below `2³¹` (signed compares).
    ///
    /// # Safety
    /// The CPU has AVX2.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(crate) unsafe fn far_step_avx2(
        &self,
        [x, y, z, d2]: [&[f64; 4]; 4],
        bound: f64,
        i: u32,
        next: u32,
        until: &mut [u32; 4],
        total: &mut [f64; 4],
    ) {
        debug_assert!(i32::try_from(next.max(i)).is_ok() && until.iter().all(|&u| i32::try_from(u).is_ok()));
        // SAFETY: the loads and stores read and write whole arrays of four;
        // the caller guarantees AVX2.
        unsafe {
            let beyond = _mm256_cmp_pd::<_CMP_GT_OQ>(_mm256_loadu_pd(d2.as_ptr()), _mm256_set1_pd(bound));
            let u = _mm_loadu_si128(until.as_ptr().cast::<__m128i>());
            let skipping = _mm_cmpgt_epi32(u, _mm_set1_epi32(i as i32));
            let beyond32 = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(
                _mm256_castpd_si256(beyond),
                _mm256_set_epi32(7, 5, 3, 1, 6, 4, 2, 0),
            ));
            let far32 = _mm_andnot_si128(skipping, beyond32);
            let far = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(far32));
            if _mm256_movemask_pd(far) == 0 {
                return;
            }
            let w = _mm256_loadu_pd(self.evaluate_lanes_avx2(x, y, z, d2).as_ptr());
            let sum = _mm256_add_pd(_mm256_loadu_pd(total.as_ptr()), _mm256_and_pd(w, far));
            _mm256_storeu_pd(total.as_mut_ptr(), sum);
            let moved = _mm_blendv_epi8(u, _mm_set1_epi32(next as i32), far32);
            _mm_storeu_si128(until.as_mut_ptr().cast::<__m128i>(), moved);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn avx2_far_fields_equal_the_scalar_ones_bit_for_bit() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2: skipped");
            return;
        }
        let mut rng = surface_testkit::Rng::new(0x9e37_79b9_7f4a_7c15);
        // Uniform in [-1, 1).
        let mut unit = move || 2.0 * rng.unit() - 1.0;
        for round in 0..2000 {
            let scale = 10f64.powi(round % 7 - 3);
            let f = FarField {
                a: [unit(), unit(), unit()],
                t: unit(),
                m: std::array::from_fn(|_| unit()),
                g: [unit(), unit(), unit()],
                c: std::array::from_fn(|_| unit()),
            };
            let x: [f64; 4] = std::array::from_fn(|_| unit() * scale);
            let y: [f64; 4] = std::array::from_fn(|_| unit() * scale);
            let z: [f64; 4] = std::array::from_fn(|_| unit() * scale);
            let mut d2: [f64; 4] = std::array::from_fn(|l| x[l] * x[l] + y[l] * y[l] + z[l] * z[l]);
            if round % 11 == 0 {
                d2[round as usize % 4] = f64::NAN;
            }
            let scalar = f.evaluate_lanes(&x, &y, &z, &d2);
            // SAFETY: the CPU has AVX2, just checked.
            let simd = unsafe { f.evaluate_lanes_avx2(&x, &y, &z, &d2) };
            for l in 0..4 {
                let one = f.evaluate_xyz(x[l], y[l], z[l], d2[l]);
                if scalar[l].is_nan() {
                    // NaN payloads are not specified; NaN stays NaN.
                    assert!(simd[l].is_nan() && one.is_nan(), "{round} {l}");
                } else {
                    assert_eq!(scalar[l].to_bits(), simd[l].to_bits(), "{round} {l}");
                    assert_eq!(scalar[l].to_bits(), one.to_bits(), "{round} {l}");
                }
            }
        }
    }
}
