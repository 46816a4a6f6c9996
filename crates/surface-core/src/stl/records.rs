//! What an STL file stores, kept for a conversion: [`StlRecords`], read by
//! [`read_stl_records`] with the decoders and rules of [`read_stl`](super::read_stl),
//! written by [`write_stl_records`].
//!
//! Binary → binary writes each 50-byte record as read (normal, corners,
//! attribute bytes, whatever their values, non-finite normals included) after
//! the 80-byte header as read and the count of records written: a clean file
//! comes out byte for byte the same; after a lenient reading that dropped
//! facets, the kept records and the corrected count.
//!
//! ASCII holds less than binary. Normals and corners are printed with the
//! shortest digits that read back to the same `f32` (`{:e}`), which the
//! reader parses straight to `f32`, so they survive bit for bit, `-0.0`
//! included; a non-finite normal is printed `NaN`, `inf` or `-inf`, which
//! the reader takes back (a NaN's sign and payload bits are lost). ASCII
//! cannot carry the 2 attribute bytes of a record (read back as 0) nor the
//! header bytes beyond its text: a binary file's solid is named by the
//! header up to its first NUL byte, trimmed (see [`Solid::name`]), and a
//! binary file written from ASCII gets a header made of the solid names,
//! joined by spaces (as [`write_stl`](super::write_stl) makes it). An ASCII
//! file of several solids keeps its solids and their names through ASCII.

use std::io::Write;
use std::path::{Path, PathBuf};

use glam::Vec3;

use super::write::{WriteError, header_from_name, one_line, with_path};
use super::{Decoded, ReadOptions, ReadWarning, Sink, Solid, StlError, StlFormat, read_bytes, read_path};
use crate::Facet;
use crate::output::write_atomically;

/// One facet as a file stores it: a binary record's three fields, or an
/// ASCII facet's normal and corners (its attribute is 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StlRecord {
    /// The stored normal, as stored (it may be zero, not unit, or not finite).
    pub normal: [f32; 3],
    /// The three corners, finite.
    pub corners: [Vec3; 3],
    /// The 2 attribute bytes of a binary record, little-endian (0 from ASCII).
    pub attribute: u16,
}

impl StlRecord {
    /// A record from its fields.
    #[must_use]
    pub const fn new(normal: [f32; 3], corners: [Vec3; 3], attribute: u16) -> Self {
        Self {
            normal,
            corners,
            attribute,
        }
    }

    /// The normal [`write_stl`](super::write_stl) stores for these corners:
    /// [`Facet::normal_or_zero`], computed in `f64` from the `f32` corners,
    /// rounded to `f32`.
    #[must_use]
    pub fn recomputed_normal(&self) -> [f32; 3] {
        let [a, b, c] = self.corners.map(Vec3::as_dvec3);
        Facet::new(a, b, c).normal_or_zero().as_vec3().to_array()
    }

    /// The 50 bytes of this record in a binary file.
    #[must_use]
    pub fn to_bytes(&self) -> [u8; 50] {
        let mut record = [0u8; 50];
        let floats = self
            .normal
            .into_iter()
            .chain(self.corners.iter().flat_map(|c| c.to_array()));
        for (k, x) in floats.enumerate() {
            record[4 * k..4 * k + 4].copy_from_slice(&x.to_le_bytes());
        }
        record[48..].copy_from_slice(&self.attribute.to_le_bytes());
        record
    }
}

impl Sink for Vec<StlRecord> {
    const KEEPS_RECORDS: bool = true;
    fn with_capacity(n: usize) -> Self {
        Vec::with_capacity(n)
    }
    fn push(&mut self, corners: [Vec3; 3], normal: [f32; 3], attribute: u16) {
        Vec::push(self, StlRecord::new(normal, corners, attribute));
    }
    fn len(&self) -> usize {
        Vec::len(self)
    }
    fn append(&mut self, mut other: Self) {
        Vec::append(self, &mut other);
    }
}

/// What an STL file stores (see the module docs): its records, its header,
/// its solids, and what the reading went past.
///
/// Compare records by [`StlRecord::to_bytes`] when normals may be NaN.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct StlRecords {
    /// The facets kept, in file order.
    pub records: Vec<StlRecord>,
    /// The encoding found (or asked for).
    pub format: StlFormat,
    /// The 80 header bytes of a binary file, as stored; `None` for ASCII.
    pub header: Option<[u8; 80]>,
    /// The solids, in file order; their ranges tile [`records`](Self::records).
    pub solids: Vec<Solid>,
    /// What the reading went past (empty for a clean file).
    pub warnings: Vec<ReadWarning>,
}

impl From<Decoded<Vec<StlRecord>>> for StlRecords {
    fn from(d: Decoded<Vec<StlRecord>>) -> Self {
        Self {
            records: d.facets,
            format: d.format,
            header: d.header,
            solids: d.solids,
            warnings: d.warnings,
        }
    }
}

/// Reads the records of an STL file, detecting its format as
/// [`read_stl`](super::read_stl) does (binary files are streamed).
///
/// # Errors
/// [`StlError`] naming the file and the problem, as [`read_stl`](super::read_stl).
pub fn read_stl_records(path: impl AsRef<Path>, options: ReadOptions) -> Result<StlRecords, StlError> {
    read_path(path.as_ref(), None, options).map(|(d, _)| StlRecords::from(d))
}

/// Reads the records of an STL file as `format`, skipping detection.
///
/// # Errors
/// [`StlError`] naming the file and the problem.
pub fn read_stl_records_as(
    path: impl AsRef<Path>,
    format: StlFormat,
    options: ReadOptions,
) -> Result<StlRecords, StlError> {
    read_path(path.as_ref(), Some(format), options).map(|(d, _)| StlRecords::from(d))
}

/// Reads the records of STL bytes, detecting the format.
///
/// # Errors
/// [`StlError`] naming the problem.
pub fn read_stl_records_bytes(bytes: &[u8], options: ReadOptions) -> Result<StlRecords, StlError> {
    read_bytes(bytes, None, options).map(|(d, _)| StlRecords::from(d))
}

/// Reads the records of STL bytes as `format`, skipping detection.
///
/// # Errors
/// [`StlError`] naming the problem.
pub fn read_stl_records_bytes_as(
    bytes: &[u8],
    format: StlFormat,
    options: ReadOptions,
) -> Result<StlRecords, StlError> {
    read_bytes(bytes, Some(format), options).map(|(d, _)| StlRecords::from(d))
}

/// Which normals [`write_stl_records`] writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Normals {
    /// Each record's stored normal, as read.
    Stored,
    /// Normals computed from the corners ([`StlRecord::recomputed_normal`]),
    /// as [`write_stl`](super::write_stl) writes them.
    Recomputed,
}

/// How [`write_stl_records`] writes: a preset ([`BINARY`](Self::BINARY),
/// [`ASCII`](Self::ASCII)), changed with [`with_normals`](Self::with_normals).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub struct RecordsWriteOptions {
    /// The encoding written.
    pub format: StlFormat,
    /// Stored or recomputed normals.
    pub normals: Normals,
}

impl RecordsWriteOptions {
    /// Binary, stored normals.
    pub const BINARY: Self = Self::new(StlFormat::Binary);
    /// ASCII, stored normals.
    pub const ASCII: Self = Self::new(StlFormat::Ascii);

    /// `format`, stored normals.
    #[must_use]
    pub const fn new(format: StlFormat) -> Self {
        Self {
            format,
            normals: Normals::Stored,
        }
    }

    /// These options writing `normals`.
    #[must_use]
    pub const fn with_normals(self, normals: Normals) -> Self {
        Self { normals, ..self }
    }
}

/// Writes records to `path` atomically, through
/// [`write_atomically`](crate::output::write_atomically): a failed save leaves
/// the destination as it was.
///
/// # Errors
/// [`WriteError`]; the destination is then as it was.
pub fn write_stl_records(
    path: impl AsRef<Path>,
    records: &StlRecords,
    options: &RecordsWriteOptions,
) -> Result<(), WriteError> {
    let path = path.as_ref();
    write_atomically(path, |mut out| {
        write_stl_records_to(&mut out, records, options).map_err(|e| with_path(e, path))
    })
}

/// Writes records to any writer (not atomic: use [`write_stl_records`] for
/// files); `out` is not flushed.
///
/// # Errors
/// [`WriteError`]: [`NotRepresentable`](WriteError::NotRepresentable) for a
/// non-finite corner, [`TooManyFacets`](WriteError::TooManyFacets),
/// [`SolidsDoNotTile`](WriteError::SolidsDoNotTile) (ASCII); the path of an
/// `Io` error is empty.
pub fn write_stl_records_to<W: Write + ?Sized>(
    out: &mut W,
    records: &StlRecords,
    options: &RecordsWriteOptions,
) -> Result<(), WriteError> {
    let io = |source| WriteError::Io {
        path: PathBuf::new(),
        source,
    };
    let all = &records.records;
    let normal = |i: usize, r: &StlRecord| {
        if !r.corners.iter().all(|c| c.is_finite()) {
            return Err(WriteError::NotRepresentable { facet: i });
        }
        Ok(match options.normals {
            Normals::Stored => r.normal,
            Normals::Recomputed => r.recomputed_normal(),
        })
    };
    match options.format {
        StlFormat::Binary => {
            let count =
                u32::try_from(all.len()).map_err(|_| WriteError::TooManyFacets { facets: all.len() })?;
            let header = records.header.unwrap_or_else(|| {
                let names: Vec<&str> = records.solids.iter().map(|s| s.name.as_str()).collect();
                header_from_name(&one_line(&names.join(" ")))
            });
            out.write_all(&header).map_err(io)?;
            out.write_all(&count.to_le_bytes()).map_err(io)?;
            for (i, r) in all.iter().enumerate() {
                let n = normal(i, r)?;
                out.write_all(&StlRecord { normal: n, ..*r }.to_bytes())
                    .map_err(io)?;
            }
        }
        StlFormat::Ascii => {
            let unnamed = [Solid {
                name: String::new(),
                facets: 0..all.len(),
            }];
            let solids = if records.solids.is_empty() {
                &unnamed[..]
            } else {
                &records.solids[..]
            };
            let mut next = 0;
            for (s, solid) in solids.iter().enumerate() {
                let range = solid.facets.clone();
                let last = s + 1 == solids.len();
                if range.start != next || range.end < range.start || (last && range.end != all.len()) {
                    return Err(WriteError::SolidsDoNotTile { solid: s });
                }
                let Some(facets) = all.get(range.clone()) else {
                    return Err(WriteError::SolidsDoNotTile { solid: s });
                };
                next = range.end;
                let name = one_line(&solid.name);
                writeln!(out, "solid {name}").map_err(io)?;
                for (i, r) in (range.start..).zip(facets) {
                    let n = normal(i, r)?;
                    let [a, b, c] = r.corners;
                    // `{:e}` prints the shortest digits that read back to the
                    // same f32; NaN and infinities as `NaN`, `inf`, `-inf`.
                    writeln!(
                        out,
                        "  facet normal {:e} {:e} {:e}\n    outer loop\n      vertex {:e} {:e} {:e}\n      vertex {:e} {:e} {:e}\n      vertex {:e} {:e} {:e}\n    endloop\n  endfacet",
                        n[0], n[1], n[2], a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z
                    )
                    .map_err(io)?;
                }
                writeln!(out, "endsolid {name}").map_err(io)?;
            }
        }
    }
    Ok(())
}
