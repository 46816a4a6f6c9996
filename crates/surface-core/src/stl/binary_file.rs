//! A binary STL file welded in place: [`read_welded_binary`].
//!
//! Reading a file into its facets and then welding them holds both at once:
//! at 1.3M facets, 47 MB of `f32` corners beside the weld's arrays, all of it
//! fresh memory that the kernel zeroes page by page. Here the weld reads the
//! records itself, a chunk at a time with positioned reads into a small
//! buffer per thread, and the facets are never stored.

use std::cell::RefCell;
use std::fs::File;
use std::io::Read;
use std::ops::Range;
use std::path::Path;

use glam::{DVec3, Vec3};

use super::{ReadOptions, StlFormat, binary, input};
use crate::weld_exact::{Corners, key32};
use crate::{PoolError, VertexPool, WeldOptions};

/// What [`read_welded_binary`] read: the pool and the header's name.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct WeldedBinary {
    /// The welded pool, as [`VertexPool::weld_f32`] makes it from the file's
    /// facets.
    pub pool: VertexPool,
    /// The header's text up to its first NUL, trimmed (the solid's name).
    pub name: String,
    /// The number of facets read.
    pub facets: usize,
}

/// The records of a binary STL file, read where they lie.
struct Records {
    file: File,
    facets: usize,
}

const HEAD: usize = 84;
const RECORD: usize = 50;

thread_local! {
    /// Each thread's buffer for the records of one chunk (kept, not zeroed
    /// again, between chunks).
    static BUFFER: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
}

#[inline(always)]
fn f32_at(r: &[u8], at: usize) -> f32 {
    f32::from_le_bytes(r[at..at + 4].try_into().expect("four bytes"))
}

impl Corners for Records {
    type Key = [u32; 3];

    fn len(&self) -> usize {
        self.facets * 3
    }

    fn visit(&self, range: Range<usize>, mut f: impl FnMut(usize, [u32; 3], DVec3)) -> bool {
        let (first, end) = (range.start / 3, range.end.div_ceil(3));
        BUFFER.with_borrow_mut(|buffer| {
            let need = (end - first) * RECORD;
            if buffer.len() < need {
                buffer.resize(need, 0);
            }
            let bytes = &mut buffer[..need];
            if read_at(&self.file, bytes, (HEAD + first * RECORD) as u64).is_err() {
                return false;
            }
            for (i, record) in bytes.chunks_exact(RECORD).enumerate() {
                let facet = first + i;
                for k in 0..3 {
                    let c = 3 * facet + k;
                    if !range.contains(&c) {
                        continue;
                    }
                    let at = 12 + 12 * k;
                    let v = Vec3::new(f32_at(record, at), f32_at(record, at + 4), f32_at(record, at + 8));
                    // A non-finite corner is left to the reader, whose error
                    // or warning names its facet.
                    if !v.is_finite() {
                        return false;
                    }
                    f(c, key32(v), v.as_dvec3());
                }
            }
            true
        })
    }
}

#[cfg(unix)]
fn read_at(file: &File, bytes: &mut [u8], offset: u64) -> std::io::Result<()> {
    std::os::unix::fs::FileExt::read_exact_at(file, bytes, offset)
}

#[cfg(windows)]
fn read_at(file: &File, mut bytes: &mut [u8], mut offset: u64) -> std::io::Result<()> {
    while !bytes.is_empty() {
        match std::os::windows::fs::FileExt::seek_read(file, bytes, offset)? {
            0 => return Err(std::io::ErrorKind::UnexpectedEof.into()),
            n => {
                bytes = &mut bytes[n..];
                offset += n as u64;
            }
        }
    }
    Ok(())
}

#[cfg(not(any(unix, windows)))]
fn read_at(_: &File, _: &mut [u8], _: u64) -> std::io::Result<()> {
    Err(std::io::ErrorKind::Unsupported.into())
}

/// Reads and welds a binary STL file exactly as [`read_stl`](super::read_stl)
/// (`format` `None`) or [`read_stl_as`](super::read_stl_as) followed by
/// [`VertexPool::weld_f32`] would, without holding its facets.
///
/// It takes the files the reader takes as binary before looking further: a
/// regular file whose length is exactly `84 + 50 × count`. For any other
/// input, and for one with a non-finite coordinate or a read that fails
/// midway, it returns `None`: read that with [`read_stl`](super::read_stl),
/// whose errors and warnings name what is wrong. The result is the same pool
/// (the same positions and numbering) either way.
///
/// # Errors
/// `Some(Err)`: [`PoolError::BadTolerance`] or [`PoolError::TooLarge`].
#[must_use]
pub fn read_welded_binary(
    path: &Path,
    format: Option<StlFormat>,
    weld: &WeldOptions,
) -> Option<Result<WeldedBinary, PoolError>> {
    if format == Some(StlFormat::Ascii) {
        return None;
    }
    // Only a regular file, looked at before it is opened: anything else (a
    // pipe, a device) is opened and read once, by the reader.
    if !std::fs::metadata(path).ok()?.is_file() {
        return None;
    }
    let mut file = File::open(path).ok()?;
    let (size, _) = input::bounds(&file, ReadOptions::STRICT).ok()?;
    let size = size.filter(|&len| len >= HEAD as u64)?;
    let mut head = [0u8; HEAD];
    file.read_exact(&mut head).ok()?;
    let count = binary::declared_count(&head);
    if size != binary::exact_binary_len(count)? {
        return None;
    }
    let facets = count as usize;
    if let Err(e) = crate::weld::check_weld(weld, facets) {
        return Some(Err(e));
    }
    let records = Records { file, facets };
    let pool = VertexPool::try_weld_exact(&records)?;
    Some(pool.then_tolerance(weld).map(|pool| WeldedBinary {
        pool,
        name: binary::header_name(&head),
        facets,
    }))
}
