//! STL reading and writing.
//!
//! [`read_stl`], [`read_stl_from`] and [`read_stl_bytes`] return an [`StlFile`]:
//! the facets as stored (`f32`), the detected [`StlFormat`], the solids with their
//! names, and the [`ReadWarning`]s of a reading that went on past a problem.
//! [`write_stl`] replaces a file atomically.
//!
//! [`read_stl_records`] (and [`read_stl_records_bytes`]) returns instead what
//! the file stores, for a conversion that keeps it: an [`StlRecords`], with
//! each facet's stored normal and attribute bytes and the binary header;
//! [`write_stl_records`] writes it back, with the stored normals or
//! recomputed ones ([`Normals`]). Both readings share one decoder per
//! encoding and so the rules below; the facets of [`StlFile`] do not pay
//! for what they do not keep.
//!
//! # Format detection
//! The first word of a file is not trusted: binary files whose 80-byte header
//! starts with `solid` are common (SolidWorks writes them). The rules, in order:
//! 1. **Binary** when the file is at least 84 bytes long and its length equals
//!    `84 + 50 · count`, `count` being the little-endian `u32` at byte 80.
//! 2. **ASCII** when, after an optional UTF-8 byte-order mark (some Windows
//!    tools write one) and optional whitespace, it starts with `solid` in any
//!    case and holds no NUL byte (text STL never does; binary padding nearly
//!    always does).
//! 3. Otherwise, a file of at least 84 bytes is a binary file whose facet count
//!    disagrees with its length: [`StlErrorKind::FacetCountMismatch`], or with
//!    [`ReadOptions::lenient`] the `min(count, whole records present)` facets
//!    with a [`ReadWarning::FacetCountMismatch`]. One exception is accepted even
//!    when strict: exactly `count` whole records followed by fewer than 50 stray
//!    bytes (some writers append a newline); this gives [`ReadWarning::TrailingBytes`].
//! 4. Anything shorter is [`StlErrorKind::Empty`] or [`StlErrorKind::UnknownFormat`].
//!
//! # Bounded input
//! A regular file is read to its size (a binary file whose length matches its
//! count is streamed in blocks; anything else is read whole into a buffer
//! reserved at the file's size). Any other input, whose size is not known in
//! advance (a pipe, standard input through [`read_stl_from`], a device such as
//! `/dev/zero`), is read at most [`ReadOptions::max_bytes`] bytes (8 GiB unless
//! changed with [`ReadOptions::with_max_bytes`]) into a buffer that grows as
//! the bytes come and never past that limit; one byte more is
//! [`StlErrorKind::TooLong`]. Nothing is ever allocated for the facet count
//! of a binary header beyond the whole records actually present.
//!
//! # Gzip
//! An input starting with the gzip magic bytes `1f 8b` (a `.stl.gz` file,
//! whatever its name) is decompressed first, and detection runs on the
//! decompressed bytes; [`read_stl_with_compression`] tells that it was gzip.
//! The decompressed size is bounded by the same [`ReadOptions::max_bytes`]
//! (a gzip bomb is [`StlErrorKind::TooLong`]), and a corrupt stream is
//! [`StlErrorKind::Gzip`]. A file whose length matches its binary count is
//! binary even if its header starts with those two bytes.
//!
//! [`StlFile`] has no normals: the stored ones are skipped, and [`write_stl`]
//! computes them from the corners. [`StlRecords`] keeps them as stored,
//! non-finite ones included. Non-finite corner coordinates are rejected with
//! the facet index, and for ASCII the line of the `vertex`
//! ([`StlErrorKind::NonFinite`]); the lenient reading drops those facets instead.

mod ascii;
mod ascii_chunks;
mod binary;
mod binary_file;
mod detect;
mod input;
mod records;
mod write;
mod write_pool;

use std::error::Error;
use std::fmt;
use std::fs::File;
use std::io::{self, Read};
use std::ops::Range;
use std::path::{Path, PathBuf};

use detect::{Detected, detect, without_bom};
use glam::Vec3;

pub use binary_file::{WeldedBinary, read_welded_binary};
pub use input::Compression;
pub use records::{
    Normals, RecordsWriteOptions, StlRecord, StlRecords, read_stl_records, read_stl_records_as,
    read_stl_records_bytes, read_stl_records_bytes_as, write_stl_records, write_stl_records_to,
};
pub use write::{WriteError, write_stl, write_stl_to};
pub use write_pool::{write_pool, write_pool_to};

/// The two encodings of STL.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StlFormat {
    /// Text: `solid … facet normal … outer loop … vertex x y z … endsolid`.
    Ascii,
    /// An 80-byte header, a `u32` facet count and 50 bytes per facet.
    Binary,
}

impl StlFormat {
    /// `"ascii"` or `"binary"`.
    #[must_use]
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Ascii => "ascii",
            Self::Binary => "binary",
        }
    }
}

impl fmt::Display for StlFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// How a reader treats a file that breaks the format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Recovery {
    /// The first problem is an error.
    Strict,
    /// The documented best reading: keep every whole, finite facet and report
    /// each thing skipped as a [`ReadWarning`].
    Lenient,
}

/// Options of the STL readers; use a preset, changed with
/// [`with_max_bytes`](Self::with_max_bytes).
///
/// ```
/// use surface_core::ReadOptions;
///
/// let options = ReadOptions::LENIENT.with_max_bytes(512 << 20);
/// assert_eq!(options.max_bytes, 512 << 20);
/// assert_eq!(ReadOptions::STRICT.max_bytes, ReadOptions::DEFAULT_MAX_BYTES);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ReadOptions {
    /// What to do on a broken file.
    pub recovery: Recovery,
    /// The most bytes read from an input of unknown size (a pipe, standard
    /// input, a device) and the most a gzip stream may decompress to; past it
    /// the reading is [`StlErrorKind::TooLong`]. A regular file is read to its
    /// size whatever this is. [`DEFAULT_MAX_BYTES`](Self::DEFAULT_MAX_BYTES)
    /// in the presets.
    pub max_bytes: u64,
}

impl ReadOptions {
    /// The presets' [`max_bytes`](Self::max_bytes): 8 GiB, a binary STL of
    /// about 170 million facets.
    pub const DEFAULT_MAX_BYTES: u64 = 8 << 30;
    /// Errors on the first problem.
    pub const STRICT: Self = Self {
        recovery: Recovery::Strict,
        max_bytes: Self::DEFAULT_MAX_BYTES,
    };
    /// Reads what can be read and reports what was skipped.
    pub const LENIENT: Self = Self {
        recovery: Recovery::Lenient,
        ..Self::STRICT
    };

    /// These options, reading at most `max_bytes` from an input of unknown
    /// size or out of a gzip stream (see [`max_bytes`](Self::max_bytes)).
    #[must_use]
    pub const fn with_max_bytes(self, max_bytes: u64) -> Self {
        Self { max_bytes, ..self }
    }

    /// [`Self::STRICT`].
    #[must_use]
    pub const fn strict() -> Self {
        Self::STRICT
    }

    /// [`Self::LENIENT`].
    #[must_use]
    pub const fn lenient() -> Self {
        Self::LENIENT
    }

    pub(crate) fn is_lenient(self) -> bool {
        self.recovery == Recovery::Lenient
    }
}

/// One `solid … endsolid` block of an ASCII file (a binary file has one solid,
/// named by its header).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Solid {
    /// The name after `solid` (ASCII) or the header text (binary), trimmed;
    /// bytes that are not UTF-8 are replaced.
    pub name: String,
    /// The facets of this solid, as a range into [`StlFile::facets`] (or
    /// [`StlRecords::records`]).
    pub facets: Range<usize>,
}

/// What a reading met and went past.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ReadWarning {
    /// A solid reaches the end of the file without `endsolid`.
    MissingEndsolid {
        /// Index of the solid in [`StlFile::solids`].
        solid: usize,
        /// The line of its `solid` keyword (1-based).
        line: usize,
    },
    /// Stray bytes after the last whole binary record.
    TrailingBytes {
        /// How many.
        bytes: u64,
    },
    /// The binary facet count disagrees with the file length (lenient only).
    FacetCountMismatch {
        /// The count in the header.
        declared: u32,
        /// Whole 50-byte records present.
        present: u64,
        /// Facets read: `min(declared, present)`.
        read: u64,
    },
    /// A facet that could not be read was skipped (lenient only).
    SkippedFacet {
        /// The line where the problem was found (ASCII) or `None` (binary).
        line: Option<usize>,
        /// What was wrong.
        reason: String,
    },
    /// A line outside any facet that could not be understood was ignored (lenient only).
    IgnoredLine {
        /// The line (1-based).
        line: usize,
        /// What was wrong.
        reason: String,
    },
    /// A facet with a NaN or infinite coordinate was skipped (lenient only).
    NonFiniteFacet {
        /// Its index among the facets of the file, counting skipped ones.
        facet: usize,
    },
    /// An ASCII `normal` not followed by three numbers: stored as zero
    /// ([`read_stl_records`] only; the facet is kept).
    UnreadableNormal {
        /// Its index among the facets of the file, counting skipped ones.
        facet: usize,
        /// The line of `normal` (1-based).
        line: usize,
    },
}

impl fmt::Display for ReadWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::MissingEndsolid { solid, line } => {
                write!(f, "solid #{solid} (line {line}) has no endsolid")
            }
            Self::TrailingBytes { bytes } => {
                write!(f, "{bytes} stray byte(s) after the last facet were ignored")
            }
            Self::FacetCountMismatch {
                declared,
                present,
                read,
            } => write!(
                f,
                "the header declares {declared} facets but {present} whole records are present; read {read}"
            ),
            Self::SkippedFacet {
                line: Some(line),
                reason,
            } => write!(f, "line {line}: skipped a facet: {reason}"),
            Self::SkippedFacet { line: None, reason } => write!(f, "skipped a facet: {reason}"),
            Self::IgnoredLine { line, reason } => write!(f, "line {line}: ignored: {reason}"),
            Self::NonFiniteFacet { facet } => {
                write!(f, "facet {facet} has a non-finite coordinate and was skipped")
            }
            Self::UnreadableNormal { facet, line } => {
                write!(
                    f,
                    "line {line}: facet {facet}: the normal is not 3 numbers; stored as 0 0 0"
                )
            }
        }
    }
}

/// The contents of an STL file.
#[derive(Clone, Debug, PartialEq)]
pub struct StlFile {
    /// The facets as stored, three corners each, in file order.
    pub facets: Vec<[Vec3; 3]>,
    /// The encoding found.
    pub format: StlFormat,
    /// The solids, in file order; their facet ranges tile `facets`.
    pub solids: Vec<Solid>,
    /// What the reading went past (always empty for a clean file).
    pub warnings: Vec<ReadWarning>,
}

/// Where a decoder puts each facet it keeps: the corners alone (for
/// [`StlFile`]) or whole records (for [`StlRecords`]).
pub(crate) trait Sink: Send {
    /// Whether the stored normal and attribute are wanted; when not, the
    /// decoders do not even decode them and pass zeros.
    const KEEPS_RECORDS: bool;
    fn with_capacity(n: usize) -> Self;
    fn push(&mut self, corners: [Vec3; 3], normal: [f32; 3], attribute: u16);
    fn len(&self) -> usize;
    /// Appends `other`'s facets after these.
    fn append(&mut self, other: Self);
}

impl Sink for Vec<[Vec3; 3]> {
    const KEEPS_RECORDS: bool = false;
    fn with_capacity(n: usize) -> Self {
        Vec::with_capacity(n)
    }
    fn push(&mut self, corners: [Vec3; 3], _: [f32; 3], _: u16) {
        Vec::push(self, corners);
    }
    fn len(&self) -> usize {
        Vec::len(self)
    }
    fn append(&mut self, mut other: Self) {
        Vec::append(self, &mut other);
    }
}

/// What a decoder read, its facets in a [`Sink`].
pub(crate) struct Decoded<S> {
    pub(crate) facets: S,
    pub(crate) format: StlFormat,
    /// The 80 header bytes of a binary file.
    pub(crate) header: Option<[u8; 80]>,
    pub(crate) solids: Vec<Solid>,
    pub(crate) warnings: Vec<ReadWarning>,
}

impl From<Decoded<Vec<[Vec3; 3]>>> for StlFile {
    fn from(d: Decoded<Vec<[Vec3; 3]>>) -> Self {
        Self {
            facets: d.facets,
            format: d.format,
            solids: d.solids,
            warnings: d.warnings,
        }
    }
}

/// An STL reading that failed: what went wrong and, when known, in which file.
///
/// Its message is the file and the [`kind`](Self::kind) (`part.stl: line 7:
/// …`); the I/O error behind a failed read is its [`source`](Error::source),
/// not part of the message, so that a chain printed as `error: source` says
/// everything once.
#[derive(Debug)]
pub struct StlError {
    path: Option<PathBuf>,
    kind: StlErrorKind,
}

impl fmt::Display for StlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(path) = &self.path {
            write!(f, "{}: ", path.display())?;
        }
        fmt::Display::fmt(&self.kind, f)
    }
}

impl Error for StlError {
    /// The source of the kind (the I/O error of [`StlErrorKind::Io`]): the
    /// kind itself is already this error's message.
    fn source(&self) -> Option<&(dyn Error + 'static)> {
        self.kind.source()
    }
}

impl StlError {
    /// What went wrong.
    #[must_use]
    pub fn kind(&self) -> &StlErrorKind {
        &self.kind
    }

    /// The file, when the reading was given a path.
    #[must_use]
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    fn with_path(mut self, path: &Path) -> Self {
        self.path = Some(path.to_path_buf());
        self
    }
}

impl From<StlErrorKind> for StlError {
    fn from(kind: StlErrorKind) -> Self {
        Self { path: None, kind }
    }
}

/// The reasons an STL reading fails.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StlErrorKind {
    /// The file could not be read; the I/O error is the [`source`](Error::source).
    #[error("cannot read")]
    Io(#[from] io::Error),
    /// A 0-byte file, or one of whitespace (after an optional byte-order mark) only.
    #[error("the file is empty")]
    Empty,
    /// Neither ASCII (`solid …`) nor long enough for a binary header.
    #[error(
        "not an STL file: {bytes} bytes, too short for a binary header (84 bytes) and no 'solid' keyword"
    )]
    UnknownFormat {
        /// The file length.
        bytes: u64,
    },
    /// A binary file whose header count disagrees with its length.
    #[error(
        "binary STL declares {declared} facets but {present} whole 50-byte records are present ({bytes} bytes){}",
        if *byte_swapped_fits { "; the byte-swapped count fits: a big-endian file?" } else { "" }
    )]
    FacetCountMismatch {
        /// The count at byte 80.
        declared: u32,
        /// Whole records present after the header.
        present: u64,
        /// The file length.
        bytes: u64,
        /// Whether the count read big-endian matches the length exactly.
        byte_swapped_fits: bool,
    },
    /// An ASCII file breaks the grammar.
    #[error("line {line}: {message}")]
    Syntax {
        /// 1-based line number.
        line: usize,
        /// What was expected and what was found.
        message: String,
    },
    /// A facet has a NaN or infinite coordinate.
    #[error("facet {facet}{}: a coordinate is not finite", line.map(|l| format!(" (line {l})")).unwrap_or_default())]
    NonFinite {
        /// 0-based facet index in file order.
        facet: usize,
        /// The line of the first `vertex` with a non-finite coordinate (ASCII).
        line: Option<usize>,
    },
    /// An input of unknown size, or the decompressed contents of a gzip
    /// stream, goes on past [`ReadOptions::max_bytes`]; raise it with
    /// [`ReadOptions::with_max_bytes`] to read such an input.
    #[error(
        "{} past the limit of {limit} bytes; raise it with ReadOptions::with_max_bytes",
        if *decompressed { "the gzip stream decompresses" } else { "the input (of unknown size) goes on" }
    )]
    TooLong {
        /// The limit, [`ReadOptions::max_bytes`].
        limit: u64,
        /// Whether the limit was met decompressing a gzip stream.
        decompressed: bool,
    },
    /// The input starts as gzip but does not decompress; the error of the
    /// decompressor is the [`source`](Error::source).
    #[error("cannot decompress the gzip stream")]
    Gzip(#[source] io::Error),
    /// More facets than 32-bit indices can address.
    #[error("{facets} facets: more than this library's limit of 2^32 - 1")]
    TooLarge {
        /// How many facets the file holds.
        facets: u64,
    },
}

/// Reads an STL file, detecting its format (see the module docs).
///
/// Binary files are streamed in fixed-size blocks; ASCII files are read
/// whole; inputs that are not regular files are bounded by
/// [`ReadOptions::max_bytes`]; gzip is decompressed.
///
/// # Errors
/// [`StlError`] naming the file and the problem.
pub fn read_stl(path: impl AsRef<Path>, options: ReadOptions) -> Result<StlFile, StlError> {
    read_stl_with_compression(path, None, options).map(|(stl, _)| stl)
}

/// Reads an STL file as [`read_stl`] does (`format: None`) or as
/// [`read_stl_as`] does (`Some(format)`), also telling whether it was
/// gzip-compressed.
///
/// # Errors
/// [`StlError`] naming the file and the problem.
pub fn read_stl_with_compression(
    path: impl AsRef<Path>,
    format: Option<StlFormat>,
    options: ReadOptions,
) -> Result<(StlFile, Compression), StlError> {
    read_path(path.as_ref(), format, options).map(|(d, c)| (StlFile::from(d), c))
}

/// Reads `path` into `S`, as `format` or detected; errors name the file.
fn read_path<S: Sink>(
    path: &Path,
    format: Option<StlFormat>,
    options: ReadOptions,
) -> Result<(Decoded<S>, Compression), StlError> {
    read_path_unnamed(path, format, options).map_err(|e| e.with_path(path))
}

fn read_path_unnamed<S: Sink>(
    path: &Path,
    format: Option<StlFormat>,
    options: ReadOptions,
) -> Result<(Decoded<S>, Compression), StlError> {
    let mut file = File::open(path).map_err(StlErrorKind::Io)?;
    let (size, limit) = input::bounds(&file, options).map_err(StlErrorKind::Io)?;
    let mut start = Vec::new();
    if let Some(len) = size.filter(|&len| len >= 84 && format != Some(StlFormat::Ascii)) {
        let mut head = [0u8; 84];
        file.read_exact(&mut head).map_err(StlErrorKind::Io)?;
        let count = binary::declared_count(&head);
        if binary::exact_binary_len(count) == Some(len) {
            let decoded = binary::read_stream(&head, count, &mut file, options)?;
            return Ok((decoded, Compression::None));
        }
        start.extend_from_slice(&head);
    }
    let bytes = input::read_rest(&mut file, start, size.unwrap_or(0), limit)?;
    read_bytes(&bytes, format, options)
}

/// Reads STL from any reader: at most [`ReadOptions::max_bytes`] bytes, read
/// to the end first, since detection needs the length; gzip is decompressed.
///
/// # Errors
/// [`StlError`] naming the problem; [`StlErrorKind::TooLong`] for a reader
/// that goes on past the limit.
pub fn read_stl_from(reader: impl Read, options: ReadOptions) -> Result<StlFile, StlError> {
    let bytes = input::read_rest(reader, Vec::new(), 0, options.max_bytes)?;
    read_bytes(&bytes, None, options).map(|(d, _)| StlFile::from(d))
}

/// Reads STL from bytes in memory (decompressing gzip, at most
/// [`ReadOptions::max_bytes`] of it).
///
/// # Errors
/// [`StlError`] naming the problem.
pub fn read_stl_bytes(bytes: &[u8], options: ReadOptions) -> Result<StlFile, StlError> {
    read_bytes(bytes, None, options).map(|(d, _)| StlFile::from(d))
}

/// Reads an STL file as the given format, skipping detection (for a file
/// whose extension or origin says what it is, or to see why detection
/// disagrees); bounded and decompressed as [`read_stl`] is.
///
/// # Errors
/// [`StlError`] naming the file and the problem.
pub fn read_stl_as(
    path: impl AsRef<Path>,
    format: StlFormat,
    options: ReadOptions,
) -> Result<StlFile, StlError> {
    read_stl_with_compression(path, Some(format), options).map(|(stl, _)| stl)
}

/// Reads STL bytes as the given format, skipping detection (decompressing
/// gzip first).
///
/// # Errors
/// [`StlError`] naming the problem.
pub fn read_stl_bytes_as(bytes: &[u8], format: StlFormat, options: ReadOptions) -> Result<StlFile, StlError> {
    read_bytes(bytes, Some(format), options).map(|(d, _)| StlFile::from(d))
}

/// Decompresses gzip, then reads into `S` as `format` or as detected.
fn read_bytes<S: Sink>(
    bytes: &[u8],
    format: Option<StlFormat>,
    options: ReadOptions,
) -> Result<(Decoded<S>, Compression), StlError> {
    if !input::is_gzip(bytes) {
        return read_plain(bytes, format, options).map(|d| (d, Compression::None));
    }
    let plain = input::gunzip(bytes, options.max_bytes)?;
    if input::is_gzip(&plain) {
        let nested = io::Error::new(
            io::ErrorKind::InvalidData,
            "it holds another gzip stream: decompress the file first",
        );
        return Err(StlErrorKind::Gzip(nested).into());
    }
    read_plain(&plain, format, options).map(|d| (d, Compression::Gzip))
}

fn read_plain<S: Sink>(
    bytes: &[u8],
    format: Option<StlFormat>,
    options: ReadOptions,
) -> Result<Decoded<S>, StlError> {
    match format {
        None => read_detected(bytes, options),
        Some(StlFormat::Ascii) => ascii::read(bytes, options),
        Some(StlFormat::Binary) if bytes.len() < 84 => Err(StlErrorKind::UnknownFormat {
            bytes: bytes.len() as u64,
        }
        .into()),
        Some(StlFormat::Binary) => {
            let count = binary::declared_count(bytes);
            if binary::exact_binary_len(count) == Some(bytes.len() as u64) {
                binary::read_exact(bytes, count, options)
            } else {
                binary::read_mismatched(bytes, count, options)
            }
        }
    }
}

fn read_detected<S: Sink>(bytes: &[u8], options: ReadOptions) -> Result<Decoded<S>, StlError> {
    match detect(bytes) {
        Detected::Binary { count } => binary::read_exact(bytes, count, options),
        Detected::Ascii => ascii::read(bytes, options),
        Detected::BinaryMismatch { count } => binary::read_mismatched(bytes, count, options),
        Detected::Empty => Err(StlErrorKind::Empty.into()),
        Detected::Unknown => Err(StlErrorKind::UnknownFormat {
            bytes: bytes.len() as u64,
        }
        .into()),
    }
}
