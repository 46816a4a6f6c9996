//! [`P4`]: a position padded to four `f64` lanes, so that one vector
//! instruction moves or combines a whole point.
//!
//! Every operation works lane by lane in a fixed order, as the `f64` operations
//! of [`DVec3`] do, so a result is the same bits whether the compiler emits
//! vector or scalar instructions. The portable kernels are written with them;
//! the AVX2 kernels make the same operations with intrinsics (see
//! [`kernel`](super::kernel)).

use std::marker::PhantomData;
use std::ops::{Add, AddAssign, Mul, Range, Sub};

use glam::DVec3;
use surface_core::par::DisjointWriter;

use super::kernel::slot;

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

/// The positions an application reads, addressed by slot (vertex index
/// times four, [`slot`](super::kernel::slot)): a whole buffer ([`Whole`]),
/// one period of a ring buffer ([`Window`]) or two consecutive periods
/// ([`Ring`]). The kernels are compiled for each, so that only the last
/// wraps.
pub(crate) trait Values: Copy {
    /// The number of vertices it can be asked for.
    fn covers(&self) -> usize;

    /// The first lane of the vertex at `slot`, unchecked.
    ///
    /// # Safety
    /// `slot` is a multiple of four and `slot / 4 < self.covers()`; for a
    /// [`Window`], its vertex is also in the window's period, and for a
    /// [`Ring`] in its two periods (`covers` says nothing for them).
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

    /// # Safety
    /// As for [`Values::ptr`]: `slot` is a multiple of four and
    /// `slot / 4 < self.0.len()`.
    #[inline(always)]
    unsafe fn ptr(&self, slot: u32) -> *const f64 {
        debug_assert!(slot % 4 == 0 && (slot / 4) < self.0.len() as u32);
        // SAFETY: `slot / 4 < len`, the caller's promise.
        unsafe { self.0.as_ptr().cast::<f64>().add(slot as usize) }
    }
}

/// Vertex `j` at `data[(j − start) mod len]`, for the vertices of two
/// consecutive periods of a ring, `start .. start + 2 len`: a tile whose
/// neighbours straddle the end of a period reads its ring this way, as a
/// [`Window`] on the first period with the second wrapped onto it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Ring<'a> {
    /// The first period.
    window: Window<'a>,
    /// `slot(start + len)`: slots from here on are wrapped.
    wrap: u32,
    /// `slot(len)`.
    len: u32,
}

impl<'a> Ring<'a> {
    /// The periods of `ring` that start at vertex `start`.
    ///
    /// # Panics
    /// If `start` is not a multiple of the ring's length or the slots of the
    /// two periods overflow a `u32`.
    pub(crate) fn new(ring: &'a [P4], start: usize) -> Self {
        let window = Window::new(ring, start);
        let slots = |v: usize| u32::try_from(v * 4).expect("the two periods' slots fit in a u32");
        // The end of the second period must have a slot too.
        let (wrap, len, _end) = (
            slots(start + ring.len()),
            slots(ring.len()),
            slots(start + 2 * ring.len()),
        );
        Self { window, wrap, len }
    }
}

impl Values for Ring<'_> {
    fn covers(&self) -> usize {
        usize::MAX
    }

    /// # Safety
    /// As for [`Values::ptr`]: `slot` is a multiple of four and its vertex
    /// lies in the two periods, `start .. start + 2 len` (the slots from
    /// `slot(start)` to below `wrap + len`); only the upper end is
    /// debug-asserted.
    #[inline(always)]
    unsafe fn ptr(&self, slot: u32) -> *const f64 {
        debug_assert!(slot < self.wrap + self.len);
        let slot = if slot >= self.wrap { slot - self.len } else { slot };
        // SAFETY: the slot's vertex is in the two periods (the caller's
        // promise), so the wrapped one is in the first.
        unsafe { self.window.ptr(slot) }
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

    /// # Safety
    /// As for [`Values::ptr`]: `slot` is a multiple of four and its vertex
    /// lies in the period, `start .. start + data.len()`.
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
/// positions or one period of a ring ([`Run`]), or the caller's positions in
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
    /// Where vertex 0 would be: `data` less `base` positions, in `f64`s,
    /// so that a vertex's address is one scaled add of its slot (the one its
    /// position was read at). Outside `data` unless `base` is 0: only ever
    /// offset back into it.
    origin: *mut f64,
    /// The vertices of `data`.
    vertices: Range<usize>,
    _data: PhantomData<&'a mut [P4]>,
}

impl<'a> Run<'a> {
    /// Vertices `base .. base + data.len()`.
    pub(crate) fn new(data: &'a mut [P4], base: usize) -> Self {
        Self {
            origin: data.as_mut_ptr().cast::<f64>().wrapping_sub(base * 4),
            vertices: base..base + data.len(),
            _data: PhantomData,
        }
    }
}

impl Sink for Run<'_> {
    /// # Safety
    /// As for [`Sink::put`]: `i` is in `base .. base + data.len()`, the
    /// vertices given to [`Run::new`].
    #[inline(always)]
    unsafe fn put(&mut self, i: usize, p: P4) {
        debug_assert!(self.vertices.contains(&i));
        // SAFETY: the caller's promise: `i` is in the run, so the offset
        // lands on its element of `data`.
        unsafe {
            self.origin
                .wrapping_add(slot(i as u32) as usize)
                .cast::<P4>()
                .write(p)
        };
    }
}

/// Vertex `i` at `positions[order[i]]`, in the caller's order: several
/// threads may each hold one, for distinct vertices.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scatter<'a> {
    positions: DisjointWriter<'a, DVec3>,
    /// A permutation of `0 .. positions.len()`.
    order: &'a [u32],
}

impl<'a> Scatter<'a> {
    /// # Safety
    /// `order` is a permutation of `0 .. positions.len()`, and each copy made
    /// of the result is used for vertices that no other copy is used for:
    /// then the writes go to disjoint elements, the contract of
    /// [`DisjointWriter`].
    pub(crate) unsafe fn new(positions: &'a mut [DVec3], order: &'a [u32]) -> Self {
        assert_eq!(positions.len(), order.len(), "one position per vertex");
        Self {
            positions: DisjointWriter::over(positions),
            order,
        }
    }
}

impl Sink for Scatter<'_> {
    /// # Safety
    /// As for [`Sink::put`]: `i < order.len()`, and no other copy of this
    /// sink writes vertex `i` (the contract of [`Scatter::new`]).
    #[inline(always)]
    unsafe fn put(&mut self, i: usize, p: P4) {
        debug_assert!(i < self.order.len());
        // SAFETY: `i` is a vertex (the `# Safety` contract of `Sink::put`),
        // so `order[i]` is an index of `positions` (a permutation), which
        // this holder alone writes (the `# Safety` contract of `Scatter::new`).
        unsafe {
            self.positions
                .write_unchecked(*self.order.get_unchecked(i) as usize, p.into())
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_and_rings_read_vertex_j_at_j_modulo_the_length() {
        // Six elements: not a power of two.
        let ring: Vec<P4> = (0..6).map(|k| P4([k as f64, 0.0, 0.0, 0.0])).collect();
        for start in [0, 6, 24] {
            let (window, wrapped) = (Window::new(&ring, start), Ring::new(&ring, start));
            for v in start..start + 12 {
                let slot = 4 * v as u32;
                let expected = ring[v % 6];
                // SAFETY: every slot's vertex is in the ring's two periods,
                // and in the window's one for the first six.
                assert_eq!(unsafe { wrapped.at(slot) }, expected);
                if v < start + 6 {
                    // SAFETY: the first six vertices from `start` are the
                    // window's one period.
                    assert_eq!(unsafe { window.at(slot) }, expected);
                }
            }
        }
    }

    #[test]
    fn a_run_writes_vertex_i_at_i_less_its_base() {
        let mut data = vec![P4::ZERO; 5];
        let mut run = Run::new(&mut data, 40);
        for i in 40..45 {
            // SAFETY: `i` is one of the run's vertices.
            unsafe { run.put(i, P4([i as f64; 4])) };
        }
        assert!(
            data.iter()
                .enumerate()
                .all(|(k, p)| *p == P4([(40 + k) as f64; 4]))
        );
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
