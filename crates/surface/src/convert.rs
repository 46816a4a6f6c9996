//! Converting an STL file to the other encoding (or the same one) without a
//! [`Surface`](crate::Surface): [`convert_file`] and [`convert_file_to`]
//! read what the file stores ([`read_stl_records`]) and write it back
//! ([`write_stl_records`]), with no welding and no connectivity.
//!
//! Binary → binary keeps every 50-byte record (normal, corners, attribute
//! bytes) and the 80-byte header: a clean file is copied byte for byte.
//! Through ASCII, normals and corners are kept bit for bit (a NaN normal
//! stays NaN, not its sign and payload); what ASCII cannot carry is lost:
//! the attribute bytes (0 when back in binary) and the header bytes past
//! its text up to the first NUL (the rules are those of [`StlRecords`]).

use std::io::Write;
use std::path::Path;
use std::time::{Duration, Instant};

use surface_core::stl::{read_stl_records_as, write_stl_records_to};
use surface_core::{
    Normals, ReadOptions, ReadWarning, RecordsWriteOptions, StlFormat, StlRecords, read_stl_records,
    write_stl_records,
};

use crate::SurfaceError;

/// How [`convert_file`] reads and writes: a preset ([`STRICT`](Self::STRICT),
/// [`LENIENT`](Self::LENIENT)) changed with the `with_*` methods.
///
/// ```
/// use surface::{ConvertOptions, Normals};
/// use surface::core::StlFormat;
///
/// let options = ConvertOptions::LENIENT
///     .with_output_format(StlFormat::Binary)
///     .with_normals(Normals::Recomputed);
/// assert_eq!(options.input_format, None);
/// assert_eq!(options.output_format, Some(StlFormat::Binary));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub struct ConvertOptions {
    /// Strict (the first problem is an error) or lenient (what can be read
    /// is read, each thing skipped a [`ReadWarning`]).
    pub read: ReadOptions,
    /// `None`: the input format is detected; `Some(format)`: the input is read as `format`.
    pub input_format: Option<StlFormat>,
    /// `None`: the other encoding than the input's; `Some(format)`: `format`.
    pub output_format: Option<StlFormat>,
    /// The normals written: stored (as read) or recomputed from the corners.
    pub normals: Normals,
}

impl ConvertOptions {
    /// Strict reading, detected input, the other encoding out, stored normals.
    pub const STRICT: Self = Self {
        read: ReadOptions::STRICT,
        input_format: None,
        output_format: None,
        normals: Normals::Stored,
    };
    /// [`STRICT`](Self::STRICT) but with lenient reading.
    pub const LENIENT: Self = Self {
        read: ReadOptions::LENIENT,
        ..Self::STRICT
    };

    /// These options, reading the input as `format` instead of detecting it.
    #[must_use]
    pub const fn with_input_format(self, format: StlFormat) -> Self {
        Self {
            input_format: Some(format),
            ..self
        }
    }

    /// These options, writing `format`.
    #[must_use]
    pub const fn with_output_format(self, format: StlFormat) -> Self {
        Self {
            output_format: Some(format),
            ..self
        }
    }

    /// These options, writing `normals`.
    #[must_use]
    pub const fn with_normals(self, normals: Normals) -> Self {
        Self { normals, ..self }
    }

    /// The encoding written for an input in `input`.
    #[must_use]
    pub const fn output_for(&self, input: StlFormat) -> StlFormat {
        match (self.output_format, input) {
            (Some(format), _) => format,
            (None, StlFormat::Ascii) => StlFormat::Binary,
            (None, StlFormat::Binary) => StlFormat::Ascii,
        }
    }
}

impl Default for ConvertOptions {
    /// [`ConvertOptions::STRICT`].
    fn default() -> Self {
        Self::STRICT
    }
}

/// What [`convert_file`] did.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct Converted {
    /// The input's format, detected or as asked.
    pub input_format: StlFormat,
    /// The format written.
    pub output_format: StlFormat,
    /// Facets written (after a lenient reading's skips).
    pub facets: usize,
    /// Solids written (one for binary output).
    pub solids: usize,
    /// What the reading went past (empty for a clean file).
    pub warnings: Vec<ReadWarning>,
    /// How long the reading took.
    pub read_time: Duration,
    /// How long the writing took.
    pub write_time: Duration,
}

fn read(input: &Path, options: &ConvertOptions) -> Result<StlRecords, SurfaceError> {
    Ok(match options.input_format {
        None => read_stl_records(input, options.read)?,
        Some(format) => read_stl_records_as(input, format, options.read)?,
    })
}

fn report(
    records: StlRecords,
    output_format: StlFormat,
    read_time: Duration,
    write_time: Duration,
) -> Converted {
    Converted {
        read_time,
        write_time,
        input_format: records.format,
        output_format,
        facets: records.records.len(),
        solids: match output_format {
            StlFormat::Binary => 1,
            StlFormat::Ascii => records.solids.len().max(1),
        },
        warnings: records.warnings,
    }
}

/// Converts the STL file `input` into `output`, replaced atomically (a
/// failed conversion leaves an existing `output` intact).
///
/// ```
/// use surface::{ConvertOptions, convert_file};
/// use surface::core::StlFormat;
///
/// let bunny = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny.stl");
/// let copy = std::env::temp_dir().join(format!("bunny-copy-{}.stl", std::process::id()));
/// let options = ConvertOptions::STRICT.with_output_format(StlFormat::Binary);
/// let converted = convert_file(bunny, &copy, &options)?;
/// assert_eq!(converted.input_format, StlFormat::Binary);
/// assert_eq!(std::fs::read(&copy)?, std::fs::read(bunny)?);
/// std::fs::remove_file(&copy)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`SurfaceError::Read`] naming the input and the problem;
/// [`SurfaceError::Write`] (an I/O error names `output`).
pub fn convert_file(
    input: impl AsRef<Path>,
    output: impl AsRef<Path>,
    options: &ConvertOptions,
) -> Result<Converted, SurfaceError> {
    let start = Instant::now();
    let records = read(input.as_ref(), options)?;
    let read_time = start.elapsed();
    let format = options.output_for(records.format);
    let write = RecordsWriteOptions::new(format).with_normals(options.normals);
    let start = Instant::now();
    write_stl_records(output, &records, &write)?;
    Ok(report(records, format, read_time, start.elapsed()))
}

/// Converts the STL file `input`, writing to `out` (standard output, a
/// buffer), not atomically; `out` is not flushed.
///
/// # Errors
/// [`SurfaceError::Read`] naming the input; [`SurfaceError::Write`] (the
/// path of an I/O error is empty).
pub fn convert_file_to<W: Write + ?Sized>(
    input: impl AsRef<Path>,
    out: &mut W,
    options: &ConvertOptions,
) -> Result<Converted, SurfaceError> {
    let start = Instant::now();
    let records = read(input.as_ref(), options)?;
    let read_time = start.elapsed();
    let format = options.output_for(records.format);
    let write = RecordsWriteOptions::new(format).with_normals(options.normals);
    let start = Instant::now();
    write_stl_records_to(out, &records, &write)?;
    Ok(report(records, format, read_time, start.elapsed()))
}
