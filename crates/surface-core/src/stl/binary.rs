//! The binary encoding: an 80-byte header, a little-endian `u32` count, then
//! 50-byte records (normal, three corners, a 2-byte attribute).
//!
//! One pass over the bytes, no allocation per facet. The stored normal and the
//! attribute bytes are decoded only for a [`Sink`] that keeps them (the
//! records of [`read_stl_records`](super::read_stl_records)); the facets of
//! [`StlFile`](super::StlFile) skip them.

use std::io::Read;

use glam::Vec3;

use super::{Decoded, ReadOptions, ReadWarning, Sink, Solid, StlErrorKind, StlFormat};
use crate::stl::StlError;

const HEADER: usize = 80;
const RECORD: usize = 50;
/// Records decoded per block when streaming from a reader.
const BLOCK_RECORDS: usize = 8192;

pub(super) fn declared_count(bytes: &[u8]) -> u32 {
    u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]])
}

/// The file length a binary STL with `count` facets has.
pub(super) fn exact_binary_len(count: u32) -> Option<u64> {
    Some(84 + 50 * u64::from(count))
}

pub(super) fn header_name(bytes: &[u8]) -> String {
    let header = &bytes[..HEADER];
    let end = header.iter().position(|&b| b == 0).unwrap_or(HEADER);
    String::from_utf8_lossy(&header[..end]).trim().to_string()
}

fn f32_at(r: &[u8], at: usize) -> f32 {
    f32::from_le_bytes([r[at], r[at + 1], r[at + 2], r[at + 3]])
}

/// The first 80 bytes, as stored.
fn header(bytes: &[u8]) -> [u8; HEADER] {
    let mut h = [0u8; HEADER];
    h.copy_from_slice(&bytes[..HEADER]);
    h
}

fn decode(record: &[u8]) -> [Vec3; 3] {
    let v = |k: usize| {
        let at = 12 + 12 * k;
        Vec3::new(f32_at(record, at), f32_at(record, at + 4), f32_at(record, at + 8))
    };
    [v(0), v(1), v(2)]
}

fn is_finite(t: &[Vec3; 3]) -> bool {
    t.iter().all(|v| v.is_finite())
}

/// Decodes records, dropping (lenient) or rejecting (strict) non-finite facets.
struct Decoder<S> {
    facets: S,
    warnings: Vec<ReadWarning>,
    next_index: usize,
    lenient: bool,
}

impl<S: Sink> Decoder<S> {
    fn new(capacity: usize, options: ReadOptions) -> Self {
        Self {
            facets: S::with_capacity(capacity),
            warnings: Vec::new(),
            next_index: 0,
            lenient: options.is_lenient(),
        }
    }

    fn push_records(&mut self, records: &[u8]) -> Result<(), StlErrorKind> {
        for record in records.chunks_exact(RECORD) {
            let t = decode(record);
            let index = self.next_index;
            self.next_index += 1;
            if is_finite(&t) {
                let (normal, attribute) = if S::KEEPS_RECORDS {
                    let n = [f32_at(record, 0), f32_at(record, 4), f32_at(record, 8)];
                    (n, u16::from_le_bytes([record[48], record[49]]))
                } else {
                    ([0.0; 3], 0)
                };
                self.facets.push(t, normal, attribute);
            } else if self.lenient {
                self.warnings.push(ReadWarning::NonFiniteFacet { facet: index });
            } else {
                return Err(StlErrorKind::NonFinite {
                    facet: index,
                    line: None,
                });
            }
        }
        Ok(())
    }

    fn finish(self, bytes: &[u8]) -> Decoded<S> {
        let n = self.facets.len();
        Decoded {
            facets: self.facets,
            format: StlFormat::Binary,
            header: Some(header(bytes)),
            solids: vec![Solid {
                name: header_name(bytes),
                facets: 0..n,
            }],
            warnings: self.warnings,
        }
    }
}

/// A binary file whose length matches its count.
pub(super) fn read_exact<S: Sink>(
    bytes: &[u8],
    count: u32,
    options: ReadOptions,
) -> Result<Decoded<S>, StlError> {
    let n = count as usize;
    let mut d = Decoder::<S>::new(n, options);
    d.push_records(&bytes[84..84 + RECORD * n])?;
    Ok(d.finish(bytes))
}

/// A binary file streamed from a reader positioned after the 84-byte `head`,
/// whose length is known to match `count`.
pub(super) fn read_stream<S: Sink>(
    head: &[u8; 84],
    count: u32,
    reader: &mut impl Read,
    options: ReadOptions,
) -> Result<Decoded<S>, StlError> {
    let n = count as usize;
    let mut d = Decoder::<S>::new(n, options);
    let mut block = vec![0u8; RECORD * BLOCK_RECORDS.min(n.max(1))];
    let mut left = n;
    while left > 0 {
        let take = left.min(BLOCK_RECORDS);
        let buf = &mut block[..take * RECORD];
        reader.read_exact(buf).map_err(StlErrorKind::Io)?;
        d.push_records(buf)?;
        left -= take;
    }
    Ok(d.finish(head))
}

/// A binary file whose count disagrees with its length.
pub(super) fn read_mismatched<S: Sink>(
    bytes: &[u8],
    declared: u32,
    options: ReadOptions,
) -> Result<Decoded<S>, StlError> {
    let len = bytes.len() as u64;
    let present = (len - 84) / RECORD as u64;
    let read = present.min(u64::from(declared));
    let trailing = len - 84 - RECORD as u64 * read;
    let clean_trailing = read == u64::from(declared) && trailing < RECORD as u64;
    if !options.is_lenient() && !clean_trailing {
        let swapped = u32::from_be_bytes(declared.to_le_bytes());
        return Err(StlErrorKind::FacetCountMismatch {
            declared,
            present,
            bytes: len,
            byte_swapped_fits: exact_binary_len(swapped) == Some(len),
        }
        .into());
    }
    let n = read as usize;
    let mut d = Decoder::<S>::new(n, options);
    d.push_records(&bytes[84..84 + RECORD * n])?;
    if clean_trailing {
        d.warnings
            .insert(0, ReadWarning::TrailingBytes { bytes: trailing });
    } else {
        d.warnings.insert(
            0,
            ReadWarning::FacetCountMismatch {
                declared,
                present,
                read,
            },
        );
    }
    Ok(d.finish(bytes))
}
