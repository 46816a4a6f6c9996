//! Loading a [`Surface`] from an STL file: [`Surface::load`] with
//! [`LoadOptions`], which also returns what the reading found besides the
//! surface ([`Loaded`]), and the shorthands `load_from_file*`.

use std::path::Path;
use std::time::{Duration, Instant};

use glam::Vec3;
use surface_core::{
    Compression, Mesh, PoolError, ReadOptions, ReadWarning, Solid, StlFile, StlFormat, VertexPool,
    WeldOptions, WeldedBinary, read_stl_with_compression, read_welded_binary,
};

use crate::{Surface, SurfaceError};

/// How [`Surface::load`] reads and welds a file: a preset
/// ([`STRICT`](Self::STRICT), [`LENIENT`](Self::LENIENT)), changed with
/// [`with_format`](Self::with_format), [`with_weld`](Self::with_weld),
/// [`without_weld`](Self::without_weld) or
/// [`with_max_bytes`](Self::with_max_bytes).
///
/// ```
/// use surface::prelude::*;
///
/// let options = LoadOptions::LENIENT.with_weld(WeldOptions::tolerance(1e-6));
/// assert_eq!(options.read, ReadOptions::LENIENT);
/// assert_eq!(options.format, None);
/// assert_eq!(options.weld, Some(WeldOptions::tolerance(1e-6)));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct LoadOptions {
    /// Strict (the first problem is an error) or lenient (what can be read
    /// is read, and each thing skipped is a [`ReadWarning`]), and the most
    /// bytes read from an input of unknown size or out of a gzip stream
    /// ([`ReadOptions::max_bytes`]).
    pub read: ReadOptions,
    /// `None`: the format is detected (see [`surface_core::stl`]);
    /// `Some(format)`: the file is read as `format`.
    pub format: Option<StlFormat>,
    /// How facet corners merge into vertices; `None`: they do not, and
    /// every corner is a vertex of its own (facet `f` uses vertices `3f`,
    /// `3f + 1`, `3f + 2`), so that saving writes each corner back exactly
    /// as read, down to the sign of a zero, which welding does not keep
    /// (it merges −0.0 with +0.0).
    pub weld: Option<WeldOptions>,
}

impl LoadOptions {
    /// Strict reading, detected format, exact welding.
    pub const STRICT: Self = Self {
        read: ReadOptions::STRICT,
        format: None,
        weld: Some(WeldOptions::EXACT),
    };
    /// Lenient reading, detected format, exact welding.
    pub const LENIENT: Self = Self {
        read: ReadOptions::LENIENT,
        ..Self::STRICT
    };

    /// These options, reading the file as `format` instead of detecting it.
    #[must_use]
    pub const fn with_format(self, format: StlFormat) -> Self {
        Self {
            format: Some(format),
            ..self
        }
    }

    /// These options, welding with `weld`.
    #[must_use]
    pub const fn with_weld(self, weld: WeldOptions) -> Self {
        Self {
            weld: Some(weld),
            ..self
        }
    }

    /// These options, reading at most `max_bytes` from an input of unknown
    /// size (a pipe, a device) or out of a gzip stream (see
    /// [`ReadOptions::max_bytes`]); past it the load fails with
    /// [`StlErrorKind::TooLong`](surface_core::StlErrorKind::TooLong).
    #[must_use]
    pub const fn with_max_bytes(self, max_bytes: u64) -> Self {
        Self {
            read: self.read.with_max_bytes(max_bytes),
            ..self
        }
    }

    /// These options without welding: every facet corner is a vertex of
    /// its own (see [`weld`](Self::weld)).
    #[must_use]
    pub const fn without_weld(self) -> Self {
        Self { weld: None, ..self }
    }
}

impl Default for LoadOptions {
    /// [`LoadOptions::STRICT`].
    fn default() -> Self {
        Self::STRICT
    }
}

/// A surface loaded by [`Surface::load`], with what the reading found
/// besides it.
///
/// Loading keeps every facet the reading gave, in file order: facet `i` of
/// [`surface`](Self::surface) is facet `i` of the file (after a lenient
/// reading's skips), so the ranges of [`solids`](Self::solids) are facet
/// indices of the surface.
#[derive(Debug)]
#[non_exhaustive]
pub struct Loaded {
    /// The surface, named after the first solid.
    pub surface: Surface,
    /// The format detected (or the one asked for).
    pub format: StlFormat,
    /// The solids in file order, their facet ranges tiling the facets (a
    /// binary file has one, named by its header).
    pub solids: Vec<Solid>,
    /// What the reading went past (empty for a clean file).
    pub warnings: Vec<ReadWarning>,
    /// Whether the file was gzip-compressed (and decompressed to be read).
    pub compression: Compression,
    /// How many facets the reading gave: the surface's facet count.
    pub facets_read: usize,
    /// How long each stage of the load took.
    pub timings: LoadTimings,
}

/// How long each stage of [`Surface::load`] took (wall-clock time).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct LoadTimings {
    /// Reading and parsing the file (and decompressing it). Zero for a
    /// binary file, which the weld reads where it lies.
    pub read: Duration,
    /// Merging corners into vertices (or numbering them, unwelded); for a
    /// binary file, reading its records too.
    pub weld: Duration,
    /// Deriving edges, incidences and components.
    pub connectivity: Duration,
}

impl Surface {
    /// Loads an STL file as `options` say, returning the surface with the
    /// format, the solids and the warnings of the reading.
    ///
    /// ```
    /// use surface::prelude::*;
    ///
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny.stl");
    /// let loaded = Surface::load(path, &LoadOptions::STRICT)?;
    /// assert_eq!(loaded.format, StlFormat::Binary);
    /// assert_eq!(loaded.compression, Compression::None);
    /// assert_eq!(loaded.facets_read, loaded.surface.facet_count());
    /// assert!(loaded.warnings.is_empty());
    /// # Ok::<(), surface::SurfaceError>(())
    /// ```
    ///
    /// # Errors
    /// [`SurfaceError::Read`] naming the file and the problem (among them
    /// an input of unknown size or a gzip stream longer than
    /// [`ReadOptions::max_bytes`]);
    /// [`SurfaceError::Mesh`] for a bad weld tolerance or too many facets.
    pub fn load(path: impl AsRef<Path>, options: &LoadOptions) -> Result<Loaded, SurfaceError> {
        let path = path.as_ref();
        // A binary file is welded where it lies (reading and welding are
        // one stage then, timed as the weld); anything else, or a binary
        // file with a problem to report, is read first.
        let start = Instant::now();
        if let Some(weld) = &options.weld
            && let Some(welded) = read_welded_binary(path, options.format, weld)
        {
            return Self::loaded_in_place(welded?, start.elapsed());
        }
        let start = Instant::now();
        let (stl, compression) = read_stl_with_compression(path, options.format, options.read)?;
        let read = start.elapsed();
        let start = Instant::now();
        let pool = match &options.weld {
            Some(weld) => VertexPool::weld_f32(&stl.facets, weld)?,
            None => unwelded(&stl.facets)?,
        };
        let weld = start.elapsed();
        let StlFile {
            facets,
            format,
            solids,
            warnings,
        } = stl;
        let facets_read = facets.len();
        // Freed before the connectivity is built, which reuses the memory.
        drop(facets);
        let start = Instant::now();
        let mesh = Mesh::from_pool(pool);
        let connectivity = start.elapsed();
        let name = solids.first().map(|s| s.name.clone()).unwrap_or_default();
        Ok(Loaded {
            surface: Self::from_mesh(name, mesh)?,
            format,
            solids,
            warnings,
            compression,
            facets_read,
            timings: LoadTimings {
                read,
                weld,
                connectivity,
            },
        })
    }

    /// What [`Surface::load`] returns for a binary file welded where it lies
    /// (the same surface, solids and numbering as reading it first).
    fn loaded_in_place(welded: WeldedBinary, weld: Duration) -> Result<Loaded, SurfaceError> {
        let WeldedBinary {
            pool, name, facets, ..
        } = welded;
        let start = Instant::now();
        let mesh = Mesh::from_pool(pool);
        let connectivity = start.elapsed();
        Ok(Loaded {
            surface: Self::from_mesh(name.clone(), mesh)?,
            format: StlFormat::Binary,
            solids: vec![Solid {
                name,
                facets: 0..facets,
            }],
            warnings: Vec::new(),
            compression: Compression::None,
            facets_read: facets,
            timings: LoadTimings {
                read: Duration::ZERO,
                weld,
                connectivity,
            },
        })
    }

    /// Loads an STL file, detecting ASCII or binary, strictly, with exact welding.
    ///
    /// # Errors
    /// [`SurfaceError::Read`] naming the file and the problem.
    pub fn load_from_file(path: impl AsRef<Path>) -> Result<Self, SurfaceError> {
        Ok(Self::load(path, &LoadOptions::STRICT)?.surface)
    }

    /// Loads an STL file with explicit reading and welding options.
    ///
    /// # Errors
    /// [`SurfaceError::Read`] or [`SurfaceError::Mesh`].
    pub fn load_from_file_with(
        path: impl AsRef<Path>,
        read: ReadOptions,
        weld: &WeldOptions,
    ) -> Result<Self, SurfaceError> {
        let options = LoadOptions {
            read,
            ..LoadOptions::STRICT.with_weld(*weld)
        };
        Ok(Self::load(path, &options)?.surface)
    }

    /// Loads an STL file as the given format (no detection), strictly, with
    /// exact welding.
    ///
    /// # Errors
    /// [`SurfaceError::Read`] naming the file and the problem.
    pub fn load_from_file_as(path: impl AsRef<Path>, format: StlFormat) -> Result<Self, SurfaceError> {
        Ok(Self::load(path, &LoadOptions::STRICT.with_format(format))?.surface)
    }
}

/// The facets with every corner a vertex of its own, in corner order.
fn unwelded(facets: &[[Vec3; 3]]) -> Result<VertexPool, PoolError> {
    // The pool's own limit on facets, which keeps `3 * facets` within `u32`.
    const MAX_FACETS: usize = i32::MAX as usize / 3;
    if facets.len() > MAX_FACETS {
        return Err(PoolError::TooLarge {
            what: "facets",
            count: facets.len(),
        });
    }
    let positions = facets.iter().flatten().map(|c| c.as_dvec3()).collect();
    let indices = (0..facets.len() as u32)
        .map(|f| [3 * f, 3 * f + 1, 3 * f + 2])
        .collect();
    VertexPool::from_indexed(positions, indices)
}
