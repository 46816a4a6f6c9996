//! STL writing, ASCII and binary, with normals computed from the corners.
//!
//! [`write_stl`] never leaves a damaged file behind: it writes a temporary file
//! in the destination's folder, flushes it to disk, then renames it over the
//! destination. A failure at any point removes the temporary file and leaves an
//! existing destination untouched. A destination that is a symbolic link is
//! followed (the file it names is replaced or created, the link stays), and
//! an existing destination's permissions carry over to the new file (without
//! set-user-ID, set-group-ID and sticky bits; best effort). Errors name the
//! destination, never the temporary file.

use std::fs::{self, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::Facet;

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
    let io = |source| WriteError::Io {
        path: path.to_path_buf(),
        source,
    };
    // A link is followed: its target, which need not exist yet, is what
    // gets replaced.
    let target = link_target(path).map_err(io)?;
    let permissions = fs::metadata(&target).ok().map(|m| m.permissions());
    let tmp = temporary_path(&target);
    let result = (|| {
        let file = OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
            .map_err(io)?;
        let mut out = BufWriter::with_capacity(1 << 20, file);
        write_stl_to(&mut out, name, facets, format).map_err(|e| with_path(e, path))?;
        let file = out.into_inner().map_err(|e| io(e.into_error()))?;
        file.sync_all().map_err(io)?;
        drop(file);
        fs::rename(&tmp, &target).map_err(io)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
        return result;
    }
    // Best effort: the data is saved; some file systems refuse modes.
    if let Some(permissions) = permissions {
        let _ = fs::set_permissions(&target, plain(permissions));
    }
    result
}

/// The most links followed from one destination (as Linux's limit).
const MAX_LINKS: usize = 40;

/// `path` with its symbolic links followed, the last target not required
/// to exist (a dangling link is saved through, creating its target).
fn link_target(path: &Path) -> io::Result<PathBuf> {
    let mut at = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match fs::symlink_metadata(&at) {
            Ok(m) if m.file_type().is_symlink() => {
                let next = fs::read_link(&at)?;
                at = match at.parent() {
                    Some(dir) if next.is_relative() => dir.join(next),
                    _ => next,
                };
            }
            _ => return Ok(at),
        }
    }
    Err(io::Error::other(format!("more than {MAX_LINKS} symbolic links")))
}

/// `permissions` without set-user-ID, set-group-ID and sticky bits, which
/// the new file must not inherit from the one it replaces.
fn plain(permissions: fs::Permissions) -> fs::Permissions {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        fs::Permissions::from_mode(permissions.mode() & 0o777)
    }
    #[cfg(not(unix))]
    {
        permissions
    }
}

fn with_path(e: WriteError, path: &Path) -> WriteError {
    match e {
        WriteError::Io { source, .. } => WriteError::Io {
            path: path.to_path_buf(),
            source,
        },
        other => other,
    }
}

/// A fresh name beside `path`: `.NAME.PID.N.tmp`.
fn temporary_path(path: &Path) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let file = path
        .file_name()
        .map_or_else(|| "surface".into(), |f| f.to_string_lossy().into_owned());
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty());
    let name = format!(".{file}.{}.{n}.tmp", std::process::id());
    dir.map_or_else(|| PathBuf::from(&name), |d| d.join(&name))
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
    let name: String = name
        .chars()
        .map(|c| if c == '\n' || c == '\r' { ' ' } else { c })
        .collect();
    let facets = facets.into_iter();
    match format {
        StlFormat::Binary => {
            let count = u32::try_from(facets.len())
                .map_err(|_| WriteError::TooManyFacets { facets: facets.len() })?;
            let mut header = [0u8; 80];
            let mut end = name.len().min(80);
            while !name.is_char_boundary(end) {
                end -= 1;
            }
            header[..end].copy_from_slice(&name.as_bytes()[..end]);
            out.write_all(&header).map_err(io)?;
            out.write_all(&count.to_le_bytes()).map_err(io)?;
            let mut record = [0u8; 50];
            for (i, facet) in facets.enumerate() {
                let corners = to_f32(&facet).ok_or(WriteError::NotRepresentable { facet: i })?;
                let n = facet.normal_or_zero().as_vec3();
                for (k, v) in std::iter::once(n).chain(corners).enumerate() {
                    for (j, x) in v.to_array().into_iter().enumerate() {
                        let at = 12 * k + 4 * j;
                        record[at..at + 4].copy_from_slice(&x.to_le_bytes());
                    }
                }
                out.write_all(&record).map_err(io)?;
            }
        }
        StlFormat::Ascii => {
            writeln!(out, "solid {name}").map_err(io)?;
            for (i, facet) in facets.enumerate() {
                let [a, b, c] = to_f32(&facet).ok_or(WriteError::NotRepresentable { facet: i })?;
                let n = facet.normal_or_zero().as_vec3();
                // `{:e}` prints the shortest digits that read back to the same f32.
                writeln!(
                    out,
                    "  facet normal {:e} {:e} {:e}\n    outer loop\n      vertex {:e} {:e} {:e}\n      vertex {:e} {:e} {:e}\n      vertex {:e} {:e} {:e}\n    endloop\n  endfacet",
                    n.x, n.y, n.z, a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z
                )
                .map_err(io)?;
            }
            writeln!(out, "endsolid {name}").map_err(io)?;
        }
    }
    Ok(())
}

/// The corners as `f32`, or `None` when one is not finite after rounding.
fn to_f32(facet: &Facet) -> Option<[glam::Vec3; 3]> {
    let v = facet.vertices.map(|p| p.as_vec3());
    v.iter().all(|p| p.is_finite()).then_some(v)
}

#[cfg(test)]
mod tests {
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
