//! STL writing, ASCII and binary, with normals computed from the corners.
//!
//! [`write_stl`] saves through [`write_atomically`](crate::output::write_atomically),
//! so it never leaves a damaged file behind: it writes a temporary file,
//! created exclusively in the destination's folder, syncs it to disk, then
//! renames it over the destination. A failure at any point removes the
//! temporary file and leaves an existing destination untouched. A destination
//! that is a symbolic link is written through (the file it names is replaced
//! or created, the link stays); an existing destination's permissions carry
//! over to the new file (without set-user-ID, set-group-ID and sticky bits;
//! best effort); a device or FIFO is written into, never replaced. Errors
//! name the destination, never the temporary file.

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use crate::Facet;
use crate::output::{OutputError, write_atomically};

use super::StlFormat;

/// A failed save; the destination is unchanged.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WriteError {
    /// The file system refused; the I/O error is the [`source`](std::error::Error::source).
    #[error("{}cannot write", destination(path))]
    Io {
        /// The destination, as the caller named it (empty from [`write_stl_to`]).
        path: PathBuf,
        /// The reason.
        #[source]
        source: io::Error,
    },
    /// A coordinate is not finite or does not fit in `f32`, the type STL stores.
    #[error("facet {facet}: a coordinate is not finite or exceeds the f32 range of STL")]
    NotRepresentable {
        /// 0-based index of the facet.
        facet: usize,
    },
    /// The solids of [`StlRecords`](super::StlRecords) do not tile its records.
    #[error("solid {solid}: its facet range does not follow the previous solid's within the records")]
    SolidsDoNotTile {
        /// 0-based index of the first solid out of place.
        solid: usize,
    },
    /// Binary STL counts facets in a `u32`.
    #[error("{facets} facets do not fit in a binary STL (at most 2^32 - 1)")]
    TooManyFacets {
        /// How many were given.
        facets: usize,
    },
}

/// `"PATH: "`, or nothing for the empty path of a writer.
fn destination(path: &Path) -> String {
    if path.as_os_str().is_empty() {
        String::new()
    } else {
        format!("{}: ", path.display())
    }
}

/// Writes facets to `path` in `format`, atomically (see the module docs).
///
/// `name` becomes the `solid` name (ASCII) or the 80-byte header (binary,
/// truncated at a character boundary); line breaks in it become spaces.
///
/// # Errors
/// [`WriteError`]; the destination is then as it was.
pub fn write_stl<I>(
    path: impl AsRef<Path>,
    name: &str,
    facets: I,
    format: StlFormat,
) -> Result<(), WriteError>
where
    I: IntoIterator<Item = Facet>,
    I::IntoIter: ExactSizeIterator,
{
    let path = path.as_ref();
    write_atomically(path, |mut out| {
        write_stl_to(&mut out, name, facets, format).map_err(|e| with_path(e, path))
    })
}

impl From<OutputError> for WriteError {
    fn from(e: OutputError) -> Self {
        let (path, source) = e.into_parts();
        WriteError::Io { path, source }
    }
}

pub(super) fn with_path(e: WriteError, path: &Path) -> WriteError {
    match e {
        WriteError::Io { source, .. } => WriteError::Io {
            path: path.to_path_buf(),
            source,
        },
        other => other,
    }
}

/// Writes facets to any writer (not atomic: use [`write_stl`] for files).
///
/// # Errors
/// [`WriteError`]; the path of an `Io` error is empty.
pub fn write_stl_to<W, I>(out: &mut W, name: &str, facets: I, format: StlFormat) -> Result<(), WriteError>
where
    W: Write,
    I: IntoIterator<Item = Facet>,
    I::IntoIter: ExactSizeIterator,
{
    let io = |source| WriteError::Io {
        path: PathBuf::new(),
        source,
    };
    let name = one_line(name);
    let facets = facets.into_iter();
    match format {
        StlFormat::Binary => {
            let count = u32::try_from(facets.len())
                .map_err(|_| WriteError::TooManyFacets { facets: facets.len() })?;
            out.write_all(&header_from_name(&name)).map_err(io)?;
            out.write_all(&count.to_le_bytes()).map_err(io)?;
            let mut record = [0u8; 50];
            for (i, facet) in facets.enumerate() {
                encode_record(&facet, i, &mut record)?;
                out.write_all(&record).map_err(io)?;
            }
        }
        StlFormat::Ascii => {
            writeln!(out, "solid {name}").map_err(io)?;
            for (i, facet) in facets.enumerate() {
                write_ascii_facet(out, &facet, i)?;
            }
            writeln!(out, "endsolid {name}").map_err(io)?;
        }
    }
    Ok(())
}

/// `name` with its line breaks made spaces (a solid name is one line).
pub(super) fn one_line(name: &str) -> String {
    name.chars()
        .map(|c| if c == '\n' || c == '\r' { ' ' } else { c })
        .collect()
}

/// The binary header of a file named `name`: its bytes, truncated to 80 at a
/// character boundary, padded with NULs.
pub(super) fn header_from_name(name: &str) -> [u8; 80] {
    let mut header = [0u8; 80];
    let mut end = name.len().min(80);
    while !name.is_char_boundary(end) {
        end -= 1;
    }
    header[..end].copy_from_slice(&name.as_bytes()[..end]);
    header
}

/// The corners as `f32`, or `None` when one is not finite after rounding.
/// The 50-byte binary record of `facet` (number `i`, for the error): the
/// normal computed from the corners, the corners as `f32`, attribute 0.
pub(super) fn encode_record(facet: &Facet, i: usize, record: &mut [u8]) -> Result<(), WriteError> {
    let corners = to_f32(facet).ok_or(WriteError::NotRepresentable { facet: i })?;
    let n = facet.normal_or_zero().as_vec3();
    for (k, v) in std::iter::once(n).chain(corners).enumerate() {
        for (j, x) in v.to_array().into_iter().enumerate() {
            let at = 12 * k + 4 * j;
            record[at..at + 4].copy_from_slice(&x.to_le_bytes());
        }
    }
    record[48..50].fill(0);
    Ok(())
}

/// The ASCII `facet … endfacet` block of `facet` (number `i`, for the
/// error), each number in the shortest digits that read back to the same
/// `f32`.
pub(super) fn write_ascii_facet(
    out: &mut (impl Write + ?Sized),
    facet: &Facet,
    i: usize,
) -> Result<(), WriteError> {
    let [a, b, c] = to_f32(facet).ok_or(WriteError::NotRepresentable { facet: i })?;
    let n = facet.normal_or_zero().as_vec3();
    writeln!(
        out,
        "  facet normal {:e} {:e} {:e}\n    outer loop\n      vertex {:e} {:e} {:e}\n      vertex {:e} {:e} {:e}\n      vertex {:e} {:e} {:e}\n    endloop\n  endfacet",
        n.x, n.y, n.z, a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z
    )
    .map_err(|source| WriteError::Io {
        path: PathBuf::new(),
        source,
    })
}

fn to_f32(facet: &Facet) -> Option<[glam::Vec3; 3]> {
    let v = facet.vertices.map(|p| p.as_vec3());
    v.iter().all(|p| p.is_finite()).then_some(v)
}

#[cfg(test)]
mod tests {
    use std::fs;

    use super::*;
    use glam::DVec3;

    #[test]
    fn failed_save_leaves_the_old_file_intact() {
        let dir = std::env::temp_dir().join(format!("surface-write-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let path = dir.join("keep.stl");
        fs::write(&path, b"old contents").unwrap();
        let good = Facet::new(DVec3::ZERO, DVec3::X, DVec3::Y);
        let bad = Facet::new(DVec3::ZERO, DVec3::X * 1e300, DVec3::Y);
        let err = write_stl(&path, "x", [good, bad], StlFormat::Binary).unwrap_err();
        assert!(matches!(err, WriteError::NotRepresentable { facet: 1 }));
        assert_eq!(fs::read(&path).unwrap(), b"old contents");
        let leftovers: Vec<_> = fs::read_dir(&dir).unwrap().collect();
        assert_eq!(leftovers.len(), 1, "the temporary file was removed");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn missing_folder_is_an_io_error_naming_the_destination() {
        let path = Path::new("/nonexistent-surface-dir/x.stl");
        let err = write_stl(path, "x", [], StlFormat::Ascii).unwrap_err();
        assert!(
            err.to_string().starts_with("/nonexistent-surface-dir/x.stl: "),
            "{err}"
        );
        assert!(!err.to_string().contains(".tmp"), "{err}");
    }

    #[cfg(unix)]
    #[test]
    fn a_linked_destination_keeps_its_link_and_permissions() {
        use std::os::unix::fs::{PermissionsExt, symlink};
        let dir = std::env::temp_dir().join(format!("surface-link-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let (target, link) = (dir.join("target.stl"), dir.join("link.stl"));
        fs::write(&target, b"old").unwrap();
        fs::set_permissions(&target, fs::Permissions::from_mode(0o640)).unwrap();
        symlink(&target, &link).unwrap();
        let facet = Facet::new(DVec3::ZERO, DVec3::X, DVec3::Y);
        write_stl(&link, "x", [facet], StlFormat::Binary).unwrap();
        assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
        assert_eq!(fs::metadata(&target).unwrap().len(), 84 + 50);
        assert_eq!(fs::metadata(&target).unwrap().permissions().mode() & 0o777, 0o640);
        // A dangling link, relative, is saved through: its target is created.
        let (missing, dangling) = (dir.join("new.stl"), dir.join("dangling.stl"));
        symlink("new.stl", &dangling).unwrap();
        write_stl(&dangling, "x", [facet], StlFormat::Binary).unwrap();
        assert!(fs::symlink_metadata(&dangling).unwrap().file_type().is_symlink());
        assert_eq!(fs::metadata(&missing).unwrap().len(), 84 + 50);
        // Set-user-ID is not inherited.
        fs::set_permissions(&target, fs::Permissions::from_mode(0o4755)).unwrap();
        write_stl(&target, "x", [facet], StlFormat::Binary).unwrap();
        assert_eq!(
            fs::metadata(&target).unwrap().permissions().mode() & 0o7777,
            0o755
        );
        fs::remove_dir_all(&dir).unwrap();
    }
}
