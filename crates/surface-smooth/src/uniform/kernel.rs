//! The two inner loops of an application: a vertex's new position, with the
//! degenerate test of the facets it tests in passing, and the degenerate test
//! over a run of facets.
//!
//! A vertex's update computes `p − V_j` for each neighbour `j`; when its row
//! starts with the other corners of facets it owns ([`Fused`]), those
//! differences are the edge vectors of the facets, and their areas cost a
//! cross product each, without reading anything more. The facets that cannot
//! be tested that way go through the flat loop.
//!
//! Each is written twice: with [`P4`]'s lane operations ([`Portable`]) and
//! with AVX2 intrinsics ([`Avx2`]). Both make the same IEEE operations in the
//! same order, without fused multiply-adds, so they give the same bits (the
//! engine's tests check it). The AVX2 version exists because the compiler,
//! left to itself, vectorises the facet test across four facets by gathering
//! their coordinates one `f64` at a time, and keeps the vertex loop's indices
//! in memory; written out, an application takes about a quarter fewer
//! instructions.
//!
//! Both read positions through *slots* ([`slot`]): a vertex index times four,
//! the offset in `f64`s of its [`P4`] in a buffer, so that an address is one
//! scaled add and a ring's wrap one `and`.

use std::ops::Range;

use super::lanes::{P4, Sink, Values};
use super::{Factor, Uniform};

/// Vertex `v`'s slot.
#[inline(always)]
pub(crate) const fn slot(v: u32) -> u32 {
    v * 4
}

/// The vertex of slot `s`.
#[inline(always)]
pub(crate) const fn vertex(s: u32) -> usize {
    (s / 4) as usize
}

/// The most vertices that slots can address (`4 · (n − 1)` fits in a `u32`).
pub(crate) const MAX_VERTICES: usize = 1 << 30;

/// Which of the facets `(p, row[0], row[1])` and `(p, row[1], row[2])` a
/// vertex's update tests: bit 0 for the first, bit 1 for the second.
pub(crate) type Fused = u32;

/// One implementation of the inner loops.
pub(crate) trait Kernel {
    /// `p − (Σ_k (p − V[row[k]])) · q`, the sum taken in two chains, over
    /// the even and the odd positions of `row`, added at the end. (With
    /// `q = factor / row.len()` this is `p + factor · ΔV`: negating every
    /// term of a sum negates it exactly, and writing `p − V` lets the load of
    /// `V` be an operand of the subtraction.)
    ///
    /// Also returns the bits of `fused` whose facet has a doubled area squared
    /// ([`twice_area_squared`]) at most `limit`, or NaN, at `src`.
    ///
    /// # Safety
    /// `row` (slots) is not empty and `src` covers all its vertices; bit 0 of
    /// `fused` needs two entries in `row`, bit 1 three, and `row.len() == 1`
    /// none; with [`Avx2`], the CPU has AVX2.
    unsafe fn update(p: P4, row: &[u32], src: impl Values, q: f64, fused: Fused, limit: f64) -> (P4, Fused);

    /// [`Kernel::update`] for a row of six, the most common length: the same
    /// operations without the length's branches.
    ///
    /// # Safety
    /// As for [`Kernel::update`].
    unsafe fn update6(
        p: P4,
        row: &[u32; 6],
        src: impl Values,
        q: f64,
        fused: Fused,
        limit: f64,
    ) -> (P4, Fused);

    /// Whether one of `facets` (`[a, b, c]` slots) has a doubled area squared
    /// ([`twice_area_squared`]) at most `limit`, or NaN, at `src`.
    ///
    /// # Safety
    /// `src` covers every corner; with [`Avx2`], the CPU has AVX2.
    unsafe fn any_degenerate(facets: &[[u32; 3]], src: impl Values, limit: f64) -> bool;

    /// [`Uniform::updates`] with this kernel.
    ///
    /// # Safety
    /// As for [`Uniform::updates`].
    #[inline(always)]
    unsafe fn updates(
        u: &Uniform,
        vertices: Range<usize>,
        src: impl Values,
        factor: &Factor,
        limit: f64,
        dst: impl Sink,
    ) -> bool
    where
        Self: Sized,
    {
        // SAFETY: `Uniform::updates` asks what this method's `# Safety`
        // section passes on unchanged: `vertices` within the vertex count,
        // `src` covering them and their rows, `dst` made for them, and AVX2
        // when `Self` is `Avx2`.
        unsafe { u.updates::<Self>(vertices, src, factor, limit, dst) }
    }
}

/// `|(a − b) × (a − c)|²`, the doubled area squared of triangle `abc`:
/// [`cross_squared`] of its edge vectors from `a`.
#[inline(always)]
#[must_use]
pub(crate) fn twice_area_squared(a: P4, b: P4, c: P4) -> f64 {
    cross_squared(a - b, a - c)
}

/// `|u × v|²`, with the cross product's components in the order `z, x, y`
/// (one lane rotation fewer) and summed `(z² + x²) + y²`.
#[inline(always)]
#[must_use]
pub(crate) fn cross_squared(u: P4, v: P4) -> f64 {
    let w = u * v.yzx() - u.yzx() * v;
    let s = (w * w).0;
    (s[0] + s[1]) + s[2]
}

/// The degenerate-facet rule ([`surface_core::degenerate`]) on a doubled
/// area squared `area2` and the threshold squared `limit`: at most `limit`,
/// or NaN, in one comparison.
#[inline(always)]
#[must_use]
pub(crate) fn below(area2: f64, limit: f64) -> bool {
    surface_core::degenerate::at_most(area2, limit)
}

/// The inner loops in portable lane operations.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Portable;

impl Kernel for Portable {
    /// # Safety
    /// As for [`Kernel::update`], without the CPU feature: `row` is not
    /// empty and `src` covers every slot in it (reads are unchecked). The
    /// `fused` condition only makes the returned bits meaningful: a bit
    /// without its entries tests a repeated difference, and reads nothing.
    #[inline(always)]
    unsafe fn update(p: P4, row: &[u32], src: impl Values, q: f64, fused: Fused, limit: f64) -> (P4, Fused) {
        debug_assert!(!row.is_empty());
        // SAFETY: `k < row.len()` below, and `src` covers the row (the
        // caller's promise).
        let d = |k: usize| p - unsafe { src.at(*row.get_unchecked(k)) };
        let n = row.len();
        let test = |d0: P4, d1: P4, d2: P4| {
            let bit = |u, v| Fused::from(below(cross_squared(u, v), limit));
            (bit(d0, d1) | bit(d1, d2) << 1) & fused
        };
        let (sum, bad) = if n == 6 {
            // SAFETY: the row has six entries.
            return unsafe { Self::update6(p, &*row.as_ptr().cast::<[u32; 6]>(), src, q, fused, limit) };
        } else if n == 1 {
            (d(0), 0)
        } else {
            let (d0, d1) = (d(0), d(1));
            let (mut even, mut odd) = (d0, d1);
            // Position 2 is an even one; with fewer entries, bit 1 is clear.
            let (d2, mut k) = if n > 2 { (d(2), 3) } else { (d1, 2) };
            if n > 2 {
                even += d2;
            }
            while k + 1 < n {
                odd += d(k);
                even += d(k + 1);
                k += 2;
            }
            if k < n {
                odd += d(k);
            }
            (even + odd, test(d0, d1, d2))
        };
        (p - sum * q, bad)
    }

    /// # Safety
    /// As for [`Kernel::update6`], without the CPU feature: `src` covers
    /// the six slots of `row`.
    #[inline(always)]
    unsafe fn update6(
        p: P4,
        row: &[u32; 6],
        src: impl Values,
        q: f64,
        fused: Fused,
        limit: f64,
    ) -> (P4, Fused) {
        // SAFETY: `src` covers the row (the caller's promise).
        let [d0, d1, d2, d3, d4, d5] = row.map(|s| p - unsafe { src.at(s) });
        // The loop's additions of `update`, written out.
        let sum = ((d0 + d2) + d4) + ((d1 + d3) + d5);
        let bit = |u, v| Fused::from(below(cross_squared(u, v), limit));
        (p - sum * q, (bit(d0, d1) | bit(d1, d2) << 1) & fused)
    }

    /// # Safety
    /// As for [`Kernel::any_degenerate`], without the CPU feature: `src`
    /// covers every corner of every facet.
    #[inline(always)]
    unsafe fn any_degenerate(facets: &[[u32; 3]], src: impl Values, limit: f64) -> bool {
        let mut bad = false;
        for &[a, b, c] in facets {
            // SAFETY: `a`, `b` and `c` are corners of one of `facets`, which
            // `src` covers by this method's `# Safety` section.
            let area2 = unsafe { twice_area_squared(src.at(a), src.at(b), src.at(c)) };
            bad |= below(area2, limit);
        }
        bad
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use avx2::Avx2;

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use std::arch::x86_64::{
        __m256d, _CMP_GT_OQ, _CMP_NGT_UQ, _mm256_add_pd, _mm256_castsi256_pd, _mm256_cmp_pd, _mm256_load_pd,
        _mm256_movemask_pd, _mm256_mul_pd, _mm256_or_pd, _mm256_permute2f128_pd, _mm256_permute4x64_pd,
        _mm256_set_epi64x, _mm256_set1_pd, _mm256_setzero_pd, _mm256_store_pd, _mm256_sub_pd,
        _mm256_testz_pd, _mm256_unpackhi_pd, _mm256_unpacklo_pd,
    };

    use std::ops::Range;

    use super::{Factor, Fused, Kernel, P4, Sink, Uniform, Values, below, twice_area_squared};

    /// The inner loops in AVX2 intrinsics.
    #[derive(Clone, Copy, Debug)]
    pub(crate) struct Avx2;

    impl Kernel for Avx2 {
        /// # Safety
        /// As for [`Kernel::update`]: the CPU has AVX2 (callers check it
        /// with `is_x86_feature_detected!`), `row` is not empty and `src`
        /// covers every slot in it.
        #[inline(always)]
        unsafe fn update(
            p: P4,
            row: &[u32],
            src: impl Values,
            q: f64,
            fused: Fused,
            limit: f64,
        ) -> (P4, Fused) {
            // SAFETY: the `update` function asks for this method's own
            // `# Safety` section (AVX2, a non-empty row that `src` covers).
            unsafe { update(p, row, src, q, fused, limit) }
        }

        /// # Safety
        /// As for [`Kernel::update6`]: the CPU has AVX2 and `src` covers
        /// the six slots of `row`.
        #[inline(always)]
        unsafe fn update6(
            p: P4,
            row: &[u32; 6],
            src: impl Values,
            q: f64,
            fused: Fused,
            limit: f64,
        ) -> (P4, Fused) {
            // SAFETY: the `update6` function asks for this method's own
            // `# Safety` section: AVX2, and `src` covering the row.
            unsafe { update6(p, row, src, q, fused, limit) }
        }

        /// # Safety
        /// As for [`Kernel::any_degenerate`]: the CPU has AVX2 and `src`
        /// covers every corner of every facet.
        #[inline(always)]
        unsafe fn any_degenerate(facets: &[[u32; 3]], src: impl Values, limit: f64) -> bool {
            // SAFETY: the `any_degenerate` function asks for this method's
            // own `# Safety` section: AVX2, and `src` covering every corner.
            unsafe { any_degenerate(facets, src, limit) }
        }

        /// # Safety
        /// As for [`Uniform::updates`] with [`Avx2`]: the CPU has AVX2,
        /// `vertices.end` is at most the vertex count, `src` covers them
        /// and their rows, and `dst` was made for them.
        #[inline(always)]
        unsafe fn updates(
            u: &Uniform,
            vertices: Range<usize>,
            src: impl Values,
            factor: &Factor,
            limit: f64,
            dst: impl Sink,
        ) -> bool {
            // SAFETY: the `updates` function asks for this method's own
            // `# Safety` section, `Uniform::updates`'s with AVX2.
            unsafe { updates(u, vertices, src, factor, limit, dst) }
        }
    }

    /// The loop of updates as a function of its own, so that its few values
    /// stay in registers (inlined into a sweep, they were spilled).
    ///
    /// # Safety
    /// As for [`Uniform::updates`].
    #[inline(never)]
    #[target_feature(enable = "avx2")]
    unsafe fn updates(
        u: &Uniform,
        vertices: Range<usize>,
        src: impl Values,
        factor: &Factor,
        limit: f64,
        dst: impl Sink,
    ) -> bool {
        // SAFETY: `Uniform::updates::<Avx2>` asks for this function's
        // `# Safety` section, AVX2 included, which its caller gives.
        unsafe { u.updates::<Avx2>(vertices, src, factor, limit, dst) }
    }

    /// The position at `slot`.
    ///
    /// # Safety
    /// `src` covers the slot's vertex; the CPU has AVX2.
    #[inline]
    #[target_feature(enable = "avx2")]
    unsafe fn load(src: impl Values, slot: u32) -> __m256d {
        // SAFETY: a covered slot points at a whole `P4`, aligned to 32 bytes.
        unsafe { _mm256_load_pd(src.ptr(slot)) }
    }

    /// [`Portable::update`](super::Portable::update)'s operations.
    ///
    /// # Safety
    /// As for [`Kernel::update`].
    #[inline(always)]
    unsafe fn update(p: P4, row: &[u32], src: impl Values, q: f64, fused: Fused, limit: f64) -> (P4, Fused) {
        // SAFETY: `k < row.len()` below, the caller's promises; `P4` is 32
        // bytes aligned to 32.
        unsafe {
            let pv = _mm256_load_pd(p.0.as_ptr());
            let d = |k: usize| _mm256_sub_pd(pv, load(src, *row.get_unchecked(k)));
            let add = |a, b| _mm256_add_pd(a, b);
            let n = row.len();
            let (sum, bad) = if n == 6 {
                return update6(p, &*row.as_ptr().cast::<[u32; 6]>(), src, q, fused, limit);
            } else if n == 1 {
                (d(0), 0)
            } else {
                let (d0, d1) = (d(0), d(1));
                let (mut even, mut odd) = (d0, d1);
                let (d2, mut k) = if n > 2 { (d(2), 3) } else { (d1, 2) };
                if n > 2 {
                    even = add(even, d2);
                }
                while k + 1 < n {
                    odd = add(odd, d(k));
                    even = add(even, d(k + 1));
                    k += 2;
                }
                if k < n {
                    odd = add(odd, d(k));
                }
                (add(even, odd), fused_test(d0, d1, d2, fused, limit))
            };
            let mut out = P4::ZERO;
            _mm256_store_pd(
                out.0.as_mut_ptr(),
                _mm256_sub_pd(pv, _mm256_mul_pd(sum, _mm256_set1_pd(q))),
            );
            (out, bad)
        }
    }

    /// [`Portable::update6`](super::Portable::update6)'s operations.
    ///
    /// # Safety
    /// As for [`Kernel::update`].
    #[inline(always)]
    unsafe fn update6(
        p: P4,
        row: &[u32; 6],
        src: impl Values,
        q: f64,
        fused: Fused,
        limit: f64,
    ) -> (P4, Fused) {
        // SAFETY: the caller's promises; `P4` is 32 bytes aligned to 32.
        unsafe {
            let pv = _mm256_load_pd(p.0.as_ptr());
            let d = |k: usize| _mm256_sub_pd(pv, load(src, row[k]));
            let add = |a, b| _mm256_add_pd(a, b);
            let [d0, d1, d2, d3, d4, d5] = [d(0), d(1), d(2), d(3), d(4), d(5)];
            let sum = add(add(add(d0, d2), d4), add(add(d1, d3), d5));
            let bad = fused_test(d0, d1, d2, fused, limit);
            let mut out = P4::ZERO;
            _mm256_store_pd(
                out.0.as_mut_ptr(),
                _mm256_sub_pd(pv, _mm256_mul_pd(sum, _mm256_set1_pd(q))),
            );
            (out, bad)
        }
    }

    /// `u ⊙ v.yzx − u.yzx ⊙ v`, squared lane by lane, with the rotations
    /// given.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn cross_lanes(u: __m256d, uy: __m256d, v: __m256d, vy: __m256d) -> __m256d {
        let w = _mm256_sub_pd(_mm256_mul_pd(u, vy), _mm256_mul_pd(uy, v));
        _mm256_mul_pd(w, w)
    }

    /// `[y, z, x, w]`: lanes 1, 2, 0, 3.
    const YZX: i32 = 0b11_00_10_01;

    /// [`Portable::update`](super::Portable::update)'s test of the facets
    /// with edge vectors `(d0, d1)` and `(d1, d2)`: the same decisions.
    ///
    /// Usually a squared component of each cross product is above the
    /// limit on its own, and then so is the sum that the exact test compares
    /// (adding a non-negative term never lowers a sum, rounding included), so
    /// the facets are decided without summing. Otherwise both squared cross
    /// products are summed `(0 + 1) + 2` side by side (lane 3 is `+0`, as in
    /// [`any_degenerate`]) and compared. A NaN is never above the limit,
    /// so it takes the exact way, which reports it.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn fused_test(d0: __m256d, d1: __m256d, d2: __m256d, fused: Fused, limit: f64) -> Fused {
        let [y0, y1, y2] = [d0, d1, d2].map(|d| _mm256_permute4x64_pd::<YZX>(d));
        let (s01, s12) = (cross_lanes(d0, y0, d1, y1), cross_lanes(d1, y1, d2, y2));
        let limits = _mm256_set1_pd(limit);
        // The sign bits of lanes 0, 1 and 2.
        let xyz = _mm256_castsi256_pd(_mm256_set_epi64x(0, -1, -1, -1));
        let large = |s| _mm256_testz_pd(_mm256_cmp_pd::<_CMP_GT_OQ>(s, limits), xyz) == 0;
        if large(s01) && large(s12) {
            return 0;
        }
        // [s01.0 + s01.1, s12.0 + s12.1, s01.2, s12.2].
        let h = _mm256_add_pd(_mm256_unpacklo_pd(s01, s12), _mm256_unpackhi_pd(s01, s12));
        let area2 = _mm256_add_pd(h, _mm256_permute2f128_pd::<0x01>(h, h));
        let below = _mm256_cmp_pd::<_CMP_NGT_UQ>(area2, limits);
        _mm256_movemask_pd(below) as Fused & fused
    }

    /// `(a − b) ⊙ (a − c).yzx − (a − b).yzx ⊙ (a − c)`, squared lane by lane.
    ///
    /// # Safety
    /// As for [`load`].
    #[inline]
    #[target_feature(enable = "avx2")]
    unsafe fn squares(src: impl Values, corners: [u32; 3]) -> __m256d {
        let [a, b, c] = corners.map(opaque);
        // SAFETY: `load` needs AVX2 and `src` covering each slot: `opaque`
        // returns the corners unchanged, which this function's `# Safety`
        // section (as for `load`) has `src` cover.
        unsafe {
            let a = load(src, a);
            let u = _mm256_sub_pd(a, load(src, b));
            let v = _mm256_sub_pd(a, load(src, c));
            cross_lanes(
                u,
                _mm256_permute4x64_pd::<YZX>(u),
                v,
                _mm256_permute4x64_pd::<YZX>(v),
            )
        }
    }

    /// `s`, from a register the compiler cannot see into. Without it, the
    /// compiler may load the slots of four facets as one vector, wrap them
    /// with one vector `and` and take them out lane by lane: the extractions
    /// compete with the cross products' lane rotations for the one port that
    /// shuffles, and the test is slower than with plain loads (figures in
    /// `docs/benchmarks.md`).
    #[inline(always)]
    fn opaque(mut s: u32) -> u32 {
        // SAFETY: an empty template: the register is left as it is.
        unsafe {
            std::arch::asm!("/* {0:e} */", inout(reg) s, options(pure, nomem, nostack, preserves_flags));
        }
        s
    }

    /// [`Portable::any_degenerate`](super::Portable::any_degenerate)'s
    /// decisions, four facets at a time: the lanes of the four squared vectors
    /// are summed `(0 + 1) + 2` after a transpose (lane 3 is `+0`, as every
    /// position's fourth lane is, and `x + 0 = x` for the non-negative `x`).
    ///
    /// # Safety
    /// As for [`Kernel::any_degenerate`].
    #[inline]
    #[target_feature(enable = "avx2")]
    unsafe fn any_degenerate(facets: &[[u32; 3]], src: impl Values, limit: f64) -> bool {
        let mut quads = facets.chunks_exact(4);
        let limits = _mm256_set1_pd(limit);
        let mut bad = _mm256_setzero_pd();
        for quad in &mut quads {
            // SAFETY: `quad[k]` is one of `facets`, whose corners `src`
            // covers, on a CPU with AVX2: this function's `# Safety` section.
            let [s0, s1, s2, s3] = std::array::from_fn(|k| unsafe { squares(src, quad[k]) });
            // [s0.0 + s0.1, s1.0 + s1.1, s0.2, s1.2] and the same for 2, 3.
            let h01 = _mm256_add_pd(_mm256_unpacklo_pd(s0, s1), _mm256_unpackhi_pd(s0, s1));
            let h23 = _mm256_add_pd(_mm256_unpacklo_pd(s2, s3), _mm256_unpackhi_pd(s2, s3));
            let area2 = _mm256_add_pd(
                _mm256_permute2f128_pd::<0x20>(h01, h23),
                _mm256_permute2f128_pd::<0x31>(h01, h23),
            );
            bad = _mm256_or_pd(bad, _mm256_cmp_pd::<_CMP_NGT_UQ>(area2, limits));
        }
        let mut found = _mm256_movemask_pd(bad) != 0;
        for &[a, b, c] in quads.remainder() {
            // SAFETY: `a`, `b` and `c` are corners of one of `facets`, which
            // `src` covers by this function's `# Safety` section.
            let area2 = unsafe { twice_area_squared(src.at(a), src.at(b), src.at(c)) };
            found |= below(area2, limit);
        }
        found
    }

    #[cfg(test)]
    mod tests {
        use super::super::Portable;
        use super::*;
        use crate::uniform::lanes::Whole;

        #[test]
        fn avx2_kernels_give_the_portable_bits() {
            if !std::arch::is_x86_feature_detected!("avx2") {
                eprintln!("no AVX2: skipped");
                return;
            }
            let mut rng = surface_testkit::Rng::new(41);
            for round in 0..500 {
                let scale = 10f64.powi(round % 9 - 4);
                let n = 1 + (round % 13) as usize;
                let mut points: Vec<P4> = (0..=n.max(3))
                    .map(|_| P4([rng.unit() * scale, rng.unit() * scale, rng.unit() * scale, 0.0]))
                    .collect();
                // Some exactly flat and some repeated corners.
                if round % 5 == 0 {
                    points[1] = points[0];
                }
                if round % 7 == 0 {
                    points[2] = (points[0] + points[3]) * 0.5;
                }
                let src = Whole(&points);
                let row: Vec<u32> = (1..=n as u32).map(super::super::slot).collect();
                let q = (rng.unit() - 0.5) / n as f64;
                // The fused facets' decisions, against the facet test's own
                // arithmetic, at limits on either side of their areas.
                let area = |k: usize| twice_area_squared(points[0], points[k + 1], points[(k + 2).min(n)]);
                let all: Fused = [0, 0, 1, 3][n.min(3)];
                for limit in [area(0), f64::from_bits(area(0).to_bits() + 1), area(1), 0.0] {
                    for fused in [0, 1, 3].into_iter().filter(|&f| f & all == f) {
                        // SAFETY: every slot is a point's; `fused` fits the
                        // row; the CPU has AVX2 (checked).
                        let (a, b) = unsafe {
                            (
                                Portable::update(points[0], &row, src, q, fused, limit),
                                Avx2::update(points[0], &row, src, q, fused, limit),
                            )
                        };
                        assert_eq!(a.0.0.map(f64::to_bits), b.0.0.map(f64::to_bits), "round {round}");
                        let expected = (0..2)
                            .filter(|&bit| fused & (1 << bit) != 0 && below(area(bit), limit))
                            .fold(0, |bits, bit| bits | 1 << bit);
                        assert_eq!((a.1, b.1), (expected, expected), "round {round}, limit {limit}");
                    }
                }
                // Each facet's decision in each lane of a quad, at its own
                // area and just above it (degenerate: at most the limit), and
                // at 0.
                let m = points.len();
                let facets: Vec<[u32; 3]> = (0..n)
                    .map(|k| [k, (k + 1) % m, (k + 2) % m].map(|v| super::super::slot(v as u32)))
                    .collect();
                let mut big = points.clone();
                big.extend([P4([0.0; 4]), P4([1e50, 0.0, 0.0, 0.0]), P4([0.0, 1e50, 0.0, 0.0])]);
                let good = [m, m + 1, m + 2].map(|v| super::super::slot(v as u32));
                let src = Whole(&big);
                for &f in &facets {
                    let [a, b, c] = f.map(|s| big[s as usize / 4]);
                    let area2 = twice_area_squared(a, b, c);
                    let above = f64::from_bits(area2.to_bits() + 1);
                    for limit in [area2, above, 0.0] {
                        for lane in 0..4 {
                            let mut quad = [good; 4];
                            quad[lane] = f;
                            // SAFETY: every slot of `quad` is one of `big`'s
                            // points, which `src` wraps; the CPU has AVX2
                            // (checked at the top of the test).
                            let (a, b) = unsafe {
                                (
                                    Portable::any_degenerate(&quad, src, limit),
                                    Avx2::any_degenerate(&quad, src, limit),
                                )
                            };
                            assert_eq!(a, b, "round {round}, limit {limit}, lane {lane}");
                            assert_eq!(a, below(area2, limit));
                        }
                    }
                }
            }
        }
    }
}
