//! Saving a [`Surface`] as STL: to a file, atomically, or to any writer.

use std::io::Write;
use std::path::Path;

use surface_core::stl::write_pool_to;
use surface_core::{StlFormat, write_pool};

use crate::{Surface, SurfaceError};

impl Surface {
    /// Writes the surface to `path` atomically: a failed save leaves an
    /// existing file intact, a symbolic link stays and its target is
    /// replaced, permissions are kept, a device or FIFO is written into (see
    /// [`surface_core::output`]).
    ///
    /// # Errors
    /// [`SurfaceError::Write`].
    pub fn save_into_file(&self, path: impl AsRef<Path>, format: StlFormat) -> Result<(), SurfaceError> {
        write_pool(path, &self.name, self.mesh.pool(), format)?;
        Ok(())
    }

    /// Writes the surface as STL to `out` (standard output, a buffer, a
    /// socket), not atomically; `out` is not flushed.
    ///
    /// # Errors
    /// [`SurfaceError::Write`]; the path of an I/O error is empty.
    pub fn save_to_writer<W: Write>(&self, out: &mut W, format: StlFormat) -> Result<(), SurfaceError> {
        write_pool_to(out, &self.name, self.mesh.pool(), format)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use surface_core::{ReadOptions, read_stl_bytes};

    use super::*;
    use crate::glam::DVec3;

    #[test]
    fn a_surface_saved_to_a_writer_reads_back() {
        let tetra = [
            [DVec3::ZERO, DVec3::Y, DVec3::X],
            [DVec3::ZERO, DVec3::X, DVec3::Z],
            [DVec3::X, DVec3::Y, DVec3::Z],
            [DVec3::ZERO, DVec3::Z, DVec3::Y],
        ]
        .map(|[a, b, c]| surface_core::Facet::new(a, b, c));
        let mut surface = Surface::from_facets(&tetra).unwrap();
        surface.set_name("tetra");
        for format in [StlFormat::Ascii, StlFormat::Binary] {
            let mut bytes = Vec::new();
            surface.save_to_writer(&mut bytes, format).unwrap();
            let stl = read_stl_bytes(&bytes, ReadOptions::STRICT).unwrap();
            assert_eq!((stl.format, stl.facets.len()), (format, 4));
        }
    }
}
