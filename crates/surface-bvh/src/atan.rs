//! `atan2` for the near leaves of the fast winding number, without branches
//! and the same in scalar code and in AVX2 intrinsics (the same operations
//! per lane, no fused multiply-add, so the same bits; a test checks).
//!
//! The first octant's `atan(t)`, `0 ≤ t ≤ 1`, is Cephes' (Moshier, *Methods
//! and programs for mathematical functions*, 1989): below 0.66 the rational
//! `t + t z P(z) / Q(z)` with `z = t²`, above it `π/4 + atan((t − 1) / (t +
//! 1))`; then the octant is unfolded by the signs and the order of `|y|` and
//! `|x|`. Within a few units in the last place of `f64::atan2` (a test
//! bounds it), with `atan2(±0, ±0)` as `f64::atan2` gives it.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// Cephes' numerator of `atan(t) = t + t z P(z) / Q(z)`, highest power first.
const P: [f64; 5] = [
    -0.8750608600031904,
    -16.157537187333652,
    -75.00855792314705,
    -122.88666844901361,
    -64.85021904942025,
];

/// Cephes' denominator (monic, the leading 1 left out), highest power first.
const Q: [f64; 5] = [
    24.858464901423062,
    165.02700983169885,
    432.88106049129027,
    485.3903996359137,
    194.5506571482614,
];

/// `π/2 − FRAC_PI_2`: the bits of `π/2` beyond `f64`.
const MORE_BITS: f64 = 6.123233995736766E-17;

/// Above this ratio of the smaller to the larger of `|y|`, `|x|`, the
/// argument is reduced about 1.
const REDUCE: f64 = 0.66;

/// The angle of `(x, y)` in `[−π, π]`, as `f64::atan2(y, x)` to a few units
/// in the last place; NaN if either is NaN or both are infinite.
#[inline]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let num = if swap { ax } else { ay };
    let den = if swap { ay } else { ax };
    let big = num > REDUCE * den;
    let a = if big { num - den } else { num };
    let b = if big { num + den } else { den };
    // `b` is 0 only when both are zero (NaN stays NaN).
    let t = if b == 0.0 { 0.0 } else { a / b };
    let z = t * t;
    let p = (((P[0] * z + P[1]) * z + P[2]) * z + P[3]) * z + P[4];
    let q = ((((z + Q[0]) * z + Q[1]) * z + Q[2]) * z + Q[3]) * z + Q[4];
    let r = t * (z * p / q) + t;
    let r = if big { FRAC_PI_4 + (r + 0.5 * MORE_BITS) } else { r };
    let r = if swap { FRAC_PI_2 - r + MORE_BITS } else { r };
    let r = if x.is_sign_negative() {
        PI - r + 2.0 * MORE_BITS
    } else {
        r
    };
    r.copysign(y)
}

#[cfg(target_arch = "x86_64")]
pub(crate) use avx2::atan2_avx2;

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use std::arch::x86_64::{
        __m256d, _CMP_EQ_OQ, _CMP_GT_OQ, _mm256_add_pd, _mm256_and_pd, _mm256_andnot_pd, _mm256_blendv_pd,
        _mm256_cmp_pd, _mm256_div_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_or_pd, _mm256_set1_pd,
        _mm256_setzero_pd, _mm256_storeu_pd, _mm256_sub_pd,
    };

    use super::{FRAC_PI_2, FRAC_PI_4, MORE_BITS, P, PI, Q, REDUCE};

    /// [`atan2`](super::atan2) of four lanes `y[l]`, `x[l]` in AVX2
    /// registers, equal to it bit for bit.
    ///
    /// # Safety
    /// The CPU has AVX2.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(crate) unsafe fn atan2_avx2(y: &[f64; 4], x: &[f64; 4]) -> [f64; 4] {
        // SAFETY: the loads and the store read and write four `f64` of
        // arrays of four; the caller guarantees AVX2.
        unsafe {
            let s = |v: f64| _mm256_set1_pd(v);
            let mul = |a: __m256d, b: __m256d| _mm256_mul_pd(a, b);
            let add = |a: __m256d, b: __m256d| _mm256_add_pd(a, b);
            let sub = |a: __m256d, b: __m256d| _mm256_sub_pd(a, b);
            // `if mask { a } else { b }`, lane by lane.
            let pick = |mask: __m256d, a: __m256d, b: __m256d| _mm256_blendv_pd(b, a, mask);
            let gt = |a: __m256d, b: __m256d| _mm256_cmp_pd::<_CMP_GT_OQ>(a, b);
            let (y, x) = (_mm256_loadu_pd(y.as_ptr()), _mm256_loadu_pd(x.as_ptr()));
            let sign = s(-0.0);
            let (ax, ay) = (_mm256_andnot_pd(sign, x), _mm256_andnot_pd(sign, y));
            let swap = gt(ay, ax);
            let num = pick(swap, ax, ay);
            let den = pick(swap, ay, ax);
            let big = gt(num, mul(s(REDUCE), den));
            let a = pick(big, sub(num, den), num);
            let b = pick(big, add(num, den), den);
            let zero = _mm256_setzero_pd();
            let t = pick(_mm256_cmp_pd::<_CMP_EQ_OQ>(b, zero), zero, _mm256_div_pd(a, b));
            let z = mul(t, t);
            let p = add(
                mul(
                    add(
                        mul(add(mul(add(mul(s(P[0]), z), s(P[1])), z), s(P[2])), z),
                        s(P[3]),
                    ),
                    z,
                ),
                s(P[4]),
            );
            let q = add(
                mul(
                    add(
                        mul(add(mul(add(mul(add(z, s(Q[0])), z), s(Q[1])), z), s(Q[2])), z),
                        s(Q[3]),
                    ),
                    z,
                ),
                s(Q[4]),
            );
            let r = add(mul(t, _mm256_div_pd(mul(z, p), q)), t);
            let r = pick(big, add(s(FRAC_PI_4), add(r, s(0.5 * MORE_BITS))), r);
            let r = pick(swap, add(sub(s(FRAC_PI_2), r), s(MORE_BITS)), r);
            // The sign bit of `x` set: the blend looks at that bit alone.
            let r = pick(x, add(sub(s(PI), r), s(2.0 * MORE_BITS)), r);
            let r = _mm256_or_pd(_mm256_andnot_pd(sign, r), _mm256_and_pd(sign, y));
            let mut out = [0.0; 4];
            _mm256_storeu_pd(out.as_mut_ptr(), r);
            out
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Angles to compare: every octant, magnitudes from 1e-300 to 1e300,
    /// ratios near the reduction points, zeros of both signs.
    fn cases() -> Vec<(f64, f64)> {
        let mut rng = surface_testkit::Rng::new(0x2c1b_3c6d_5a4f_1e27);
        let mut out = Vec::new();
        for round in 0..20_000 {
            let scale = 10f64.powi(round % 601 - 300);
            let y = (2.0 * rng.unit() - 1.0) * scale;
            let x = (2.0 * rng.unit() - 1.0) * scale * 10f64.powi(round % 7 - 3);
            out.push((y, x));
        }
        for t in [REDUCE, 1.0, 1.0 / REDUCE, 0.414_213_562_373_095_1, 1e-20] {
            for (sy, sx) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
                for k in -3..=3 {
                    let t = t * (1.0 + f64::from(k) * f64::EPSILON);
                    out.push((sy * t, sx));
                    out.push((sy, sx * t));
                }
            }
        }
        for y in [0.0, -0.0, 1.0, -1.0] {
            for x in [0.0, -0.0, 1.0, -1.0] {
                out.push((y, x));
            }
        }
        out
    }

    #[test]
    fn atan2_is_within_a_few_ulps_of_the_standard_one() {
        let mut worst = 0.0f64;
        for (y, x) in cases() {
            let (got, want) = (atan2(y, x), y.atan2(x));
            let ulps = (got - want).abs() / (want.abs() * f64::EPSILON).max(f64::MIN_POSITIVE);
            assert!(ulps <= 3.0, "atan2({y:e}, {x:e}) = {got:e}, not {want:e}");
            assert_eq!(
                got.is_sign_negative(),
                want.is_sign_negative(),
                "atan2({y:e}, {x:e})"
            );
            worst = worst.max(ulps);
        }
        eprintln!("worst {worst} ulps");
        assert!(atan2(f64::NAN, 1.0).is_nan() && atan2(1.0, f64::NAN).is_nan());
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_atan2_equals_the_scalar_one_bit_for_bit() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2: skipped");
            return;
        }
        let mut cases = cases();
        cases.push((f64::NAN, 1.0));
        cases.push((1.0, f64::INFINITY));
        for c in cases.chunks_exact(4) {
            let y: [f64; 4] = std::array::from_fn(|l| c[l].0);
            let x: [f64; 4] = std::array::from_fn(|l| c[l].1);
            // SAFETY: the CPU has AVX2, just checked.
            let simd = unsafe { atan2_avx2(&y, &x) };
            for l in 0..4 {
                let scalar = atan2(y[l], x[l]);
                if scalar.is_nan() {
                    assert!(simd[l].is_nan(), "{} {}", y[l], x[l]);
                } else {
                    assert_eq!(
                        scalar.to_bits(),
                        simd[l].to_bits(),
                        "atan2({:e}, {:e})",
                        y[l],
                        x[l]
                    );
                }
            }
        }
    }
}
