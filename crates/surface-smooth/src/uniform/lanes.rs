//! [`P4`]: a position padded to four `f64` lanes, so that one vector
//! instruction moves or combines a whole point.
//!
//! Every operation works lane by lane in a fixed order, as the `f64` operations
//! of [`DVec3`] do, so a result is the same bits whether the compiler emits
//! vector or scalar instructions. The portable kernels are written with them;
//! the AVX2 kernels make the same operations with intrinsics (see
//! [`kernel`](super::kernel)).

use std::marker::PhantomData;
use std::ops::{Add, AddAssign, Mul, Sub};

use glam::DVec3;

/// A point or vector as `[x, y, z, 0]`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub(crate) struct P4(pub(crate) [f64; 4]);

impl P4 {
    /// The origin.
    pub(crate) const ZERO: Self = Self([0.0; 4]);

    #[inline(always)]
    fn map2(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let (a, b) = (self.0, other.0);
        Self([f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2]), f(a[3], b[3])])
    }

    /// The lanes rotated one step: `[y, z, x, w]`.
    #[inline(always)]
    #[must_use]
    pub(crate) fn yzx(self) -> Self {
        let a = self.0;
        Self([a[1], a[2], a[0], a[3]])
    }
}

impl From<DVec3> for P4 {
    #[inline(always)]
    fn from(v: DVec3) -> Self {
        Self([v.x, v.y, v.z, 0.0])
    }
}

impl From<P4> for DVec3 {
    #[inline(always)]
    fn from(p: P4) -> Self {
        DVec3::new(p.0[0], p.0[1], p.0[2])
    }
}

impl Add for P4 {
    type Output = Self;
    #[inline(always)]
    fn add(self, other: Self) -> Self {
        self.map2(other, |a, b| a + b)
    }
}

impl AddAssign for P4 {
    #[inline(always)]
    fn add_assign(&mut self, other: Self) {
        *self = *self + other;
    }
}

impl Sub for P4 {
    type Output = Self;
    #[inline(always)]
    fn sub(self, other: Self) -> Self {
        self.map2(other, |a, b| a - b)
    }
}

impl Mul for P4 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, other: Self) -> Self {
        self.map2(other, |a, b| a * b)
    }
}

impl Mul<f64> for P4 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: f64) -> Self {
        self.map2(Self([s; 4]), |a, b| a * b)
    }
}

/// The positions an application reads: a whole buffer ([`Whole`]) or a ring
/// of a power-of-two length ([`Ring`]), addressed by slot (vertex index times
/// four, [`slot`](super::kernel::slot)). The kernels are compiled for each,
/// so that reads from a whole buffer do no masking.
pub(crate) trait Values: Copy {
    /// The number of vertices it can be asked for.
    fn covers(&self) -> usize;

    /// The first lane of the vertex at `slot`, unchecked.
    ///
    /// # Safety
    /// `slot` is a multiple of four and `slot / 4 < self.covers()`; for a
    /// [`Window`], its vertex is also in the window's period.
    unsafe fn ptr(&self, slot: u32) -> *const f64;

    /// The vertex at `slot`.
    ///
    /// # Safety
    /// As for [`Values::ptr`].
    #[inline(always)]
    unsafe fn at(&self, slot: u32) -> P4 {
        // SAFETY: the caller's promise: the pointer is the start of a `P4`.
        unsafe { *self.ptr(slot).cast::<P4>() }
    }
}

/// Vertex `j` at `data[j]`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Whole<'a>(pub(crate) &'a [P4]);

impl Values for Whole<'_> {
    fn covers(&self) -> usize {
        self.0.len()
    }

    #[inline(always)]
    unsafe fn ptr(&self, slot: u32) -> *const f64 {
        debug_assert!(slot % 4 == 0 && (slot / 4) < self.0.len() as u32);
        // SAFETY: `slot / 4 < len`, the caller's promise.
        unsafe { self.0.as_ptr().cast::<f64>().add(slot as usize) }
    }
}

/// Vertex `j` at `data[j mod len]`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Ring<'a> {
    /// Its length is a power of two.
    data: &'a [P4],
    /// `slot(len − 1)`: a slot's wrap is one `and` with it.
    mask: u32,
}

impl<'a> Ring<'a> {
    /// # Panics
    /// If the length is not a power of two or its slots overflow a `u32`.
    pub(crate) fn new(data: &'a [P4]) -> Self {
        assert!(data.len().is_power_of_two(), "a ring's length is a power of two");
        let mask = u32::try_from(data.len() - 1)
            .ok()
            .and_then(|m| m.checked_mul(4))
            .expect("a ring's slots fit in a u32");
        Self { data, mask }
    }
}

impl Values for Ring<'_> {
    fn covers(&self) -> usize {
        usize::MAX
    }

    #[inline(always)]
    unsafe fn ptr(&self, slot: u32) -> *const f64 {
        debug_assert!(slot % 4 == 0);
        // SAFETY: `(slot & mask) / 4 < len`, whatever the slot.
        unsafe { self.data.as_ptr().cast::<f64>().add((slot & self.mask) as usize) }
    }
}

/// Vertex `j` at `data[j − start]`, for the vertices `start .. start +
/// len` of one period of a [`Ring`]: the same reads as the ring's for them,
/// without the wrap. A tile whose neighbours all lie in one period reads
/// its ring this way.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Window<'a> {
    /// The ring, whose first element is vertex `start`.
    data: &'a [P4],
    /// `slot(start)`.
    first: u32,
}

impl<'a> Window<'a> {
    /// The period of `ring` that starts at vertex `start`.
    ///
    /// # Panics
    /// If `start` is not a multiple of the ring's length or its slot
    /// overflows a `u32`.
    pub(crate) fn new(ring: &'a [P4], start: usize) -> Self {
        assert!(
            start % ring.len() == 0,
            "a period starts at a multiple of the ring's length"
        );
        let first = u32::try_from(start * 4).expect("slots fit in a u32");
        Self { data: ring, first }
    }
}

impl Values for Window<'_> {
    fn covers(&self) -> usize {
        usize::MAX
    }

    #[inline(always)]
    unsafe fn ptr(&self, slot: u32) -> *const f64 {
        debug_assert!(
            slot % 4 == 0 && slot >= self.first && ((slot - self.first) / 4) < self.data.len() as u32
        );
        // SAFETY: the slot's vertex is in the period (the caller's promise),
        // so the offset is inside the ring. Computed from the slot directly,
        // the address is one scaled add from a base that is outside the
        // ring unless the period is the first: `wrapping_sub` keeps that
        // intermediate pointer free of conditions.
        self.data
            .as_ptr()
            .cast::<f64>()
            .wrapping_sub(self.first as usize)
            .wrapping_add(slot as usize)
    }
}

/// Where an application writes the new positions: a run of engine-order
/// positions ([`Run`]), a ring ([`RingSink`]), or the caller's positions in
/// their own order ([`Scatter`]). The kernels are compiled for each.
pub(crate) trait Sink {
    /// Writes vertex `i`'s new position.
    ///
    /// # Safety
    /// `i` is one of the vertices the sink was made for.
    unsafe fn put(&mut self, i: usize, p: P4);
}

/// Vertices `base ..` at `data[i − base]`.
#[derive(Debug)]
pub(crate) struct Run<'a> {
    pub(crate) data: &'a mut [P4],
    pub(crate) base: usize,
}

impl Sink for Run<'_> {
    #[inline(always)]
    unsafe fn put(&mut self, i: usize, p: P4) {
        debug_assert!(i >= self.base && i - self.base < self.data.len());
        // SAFETY: the caller's promise: `i` is in the run.
        unsafe { *self.data.get_unchecked_mut(i - self.base) = p };
    }
}

/// Vertex `i` at `data[i mod len]`, for a power-of-two length.
#[derive(Debug)]
pub(crate) struct RingSink<'a> {
    data: &'a mut [P4],
    mask: usize,
}

impl<'a> RingSink<'a> {
    /// # Panics
    /// If the length is not a power of two.
    pub(crate) fn new(data: &'a mut [P4]) -> Self {
        assert!(data.len().is_power_of_two(), "a ring's length is a power of two");
        let mask = data.len() - 1;
        Self { data, mask }
    }
}

impl Sink for RingSink<'_> {
    #[inline(always)]
    unsafe fn put(&mut self, i: usize, p: P4) {
        // SAFETY: `i & mask < len`, whatever `i`.
        unsafe { *self.data.get_unchecked_mut(i & self.mask) = p };
    }
}

/// Vertex `i` at `positions[order[i]]`, in the caller's order: several
/// threads may each hold one, for distinct vertices.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scatter<'a> {
    positions: *mut DVec3,
    /// A permutation of `0 .. positions.len()`.
    order: &'a [u32],
    _positions: PhantomData<&'a mut [DVec3]>,
}

// SAFETY: a `Scatter` writes `positions[order[i]]` for the vertices `i` its
// holder was given; the holders of copies are given distinct vertices (the
// condition of `Scatter::new`), and `order` is a permutation, so no element is
// written by two threads.
unsafe impl Send for Scatter<'_> {}

impl<'a> Scatter<'a> {
    /// # Safety
    /// `order` is a permutation of `0 .. positions.len()`, and each copy made
    /// of the result is used for vertices that no other copy is used for.
    pub(crate) unsafe fn new(positions: &'a mut [DVec3], order: &'a [u32]) -> Self {
        assert_eq!(positions.len(), order.len(), "one position per vertex");
        Self {
            positions: positions.as_mut_ptr(),
            order,
            _positions: PhantomData,
        }
    }
}

impl Sink for Scatter<'_> {
    #[inline(always)]
    unsafe fn put(&mut self, i: usize, p: P4) {
        debug_assert!(i < self.order.len());
        // SAFETY: `i` is a vertex (the caller's promise), `order[i]` an index
        // of `positions` (a permutation), written by this holder alone.
        unsafe {
            self.positions
                .add(*self.order.get_unchecked(i) as usize)
                .write(p.into())
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_window_reads_what_its_ring_reads_in_its_period() {
        let ring: Vec<P4> = (0..8).map(|k| P4([k as f64, 0.0, 0.0, 0.0])).collect();
        for start in [0, 8, 24] {
            let (window, wrapped) = (Window::new(&ring, start), Ring::new(&ring));
            for v in start..start + 8 {
                let slot = 4 * v as u32;
                // SAFETY: every slot's vertex is in the window's period.
                assert_eq!(unsafe { window.at(slot) }, unsafe { wrapped.at(slot) });
            }
        }
    }

    #[test]
    fn operations_match_dvec3_bit_for_bit() {
        let a = DVec3::new(0.1, -2.7, 1e-9);
        let b = DVec3::new(3.3, 0.7, -1.1);
        let (pa, pb) = (P4::from(a), P4::from(b));
        assert_eq!(pa.yzx().0, [a.y, a.z, a.x, 0.0]);
        assert_eq!(DVec3::from(pa * pb), a * b);
        assert_eq!(DVec3::from(pa + pb), a + b);
        assert_eq!(DVec3::from(pa - pb), a - b);
        assert_eq!(DVec3::from(pa * 0.3), a * 0.3);
    }
}
