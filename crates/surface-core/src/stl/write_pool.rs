//! Writing a [`VertexPool`] as STL in parallel: the facets are encoded in
//! blocks, each block's records (or ASCII text) formatted by all threads
//! into one buffer, then written in order. The bytes are those of
//! [`write_stl_to`](super::write_stl_to) given the pool's facets: the same
//! encoder formats each facet, and blocks are written in facet order, so
//! the file does not depend on the number of threads.

use std::io::Write;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::StlFormat;
use super::write::{WriteError, encode_record, header_from_name, one_line, with_path, write_ascii_facet};
use crate::VertexPool;
use crate::output::write_atomically;

/// Facets per block: a binary block is 3.2 MB, in cache for the write that
/// follows its encoding.
const BLOCK: usize = 1 << 16;
/// Facets per parallel task within a block.
const TASK: usize = 1 << 11;

/// Writes `pool` as STL to `path`, atomically, as
/// [`write_stl`](super::write_stl) writes its facets, the encoding done in
/// parallel.
///
/// ```
/// use surface_core::{Facet, ReadOptions, StlFormat, VertexPool, WeldOptions, read_stl, write_pool};
/// use glam::DVec3;
///
/// let facets = [Facet::new(DVec3::ZERO, DVec3::X, DVec3::Y)];
/// let pool = VertexPool::weld(&facets, &WeldOptions::EXACT)?;
/// let path = std::env::temp_dir().join(format!("write-pool-{}.stl", std::process::id()));
/// write_pool(&path, "one", &pool, StlFormat::Binary)?;
/// assert_eq!(read_stl(&path, ReadOptions::STRICT)?.facets.len(), 1);
/// std::fs::remove_file(&path)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`WriteError::Io`] naming `path`, or
/// [`WriteError::NotRepresentable`] for the first facet with a coordinate
/// beyond the `f32` range; the destination is then left as it was.
pub fn write_pool(
    path: impl AsRef<Path>,
    name: &str,
    pool: &VertexPool,
    format: StlFormat,
) -> Result<(), WriteError> {
    let path = path.as_ref();
    write_atomically(path, |mut out| {
        write_pool_to(&mut out, name, pool, format).map_err(|e| with_path(e, path))
    })
}

/// Writes `pool` as STL to `out`, not atomically; `out` is not flushed.
///
/// # Errors
/// As [`write_pool`]; the path of an I/O error is empty.
pub fn write_pool_to<W: Write + ?Sized>(
    out: &mut W,
    name: &str,
    pool: &VertexPool,
    format: StlFormat,
) -> Result<(), WriteError> {
    let io = |source| WriteError::Io {
        path: PathBuf::new(),
        source,
    };
    let name = one_line(name);
    let n = pool.facet_count();
    let mut buffer = Vec::new();
    match format {
        StlFormat::Binary => {
            let count = u32::try_from(n).map_err(|_| WriteError::TooManyFacets { facets: n })?;
            out.write_all(&header_from_name(&name)).map_err(io)?;
            out.write_all(&count.to_le_bytes()).map_err(io)?;
            for start in (0..n).step_by(BLOCK) {
                let end = (start + BLOCK).min(n);
                buffer.resize(50 * (end - start), 0);
                buffer
                    .par_chunks_mut(50 * TASK)
                    .enumerate()
                    .try_for_each(|(t, records)| {
                        let first = start + t * TASK;
                        records
                            .chunks_exact_mut(50)
                            .enumerate()
                            .try_for_each(|(k, r)| encode_record(&pool.facet(first + k), first + k, r))
                    })
                    .map_err(|_| first_unrepresentable(pool, start..end))?;
                out.write_all(&buffer).map_err(io)?;
            }
        }
        StlFormat::Ascii => {
            writeln!(out, "solid {name}").map_err(io)?;
            for start in (0..n).step_by(BLOCK) {
                let end = (start + BLOCK).min(n);
                let pieces: Vec<Vec<u8>> = (start..end)
                    .into_par_iter()
                    .step_by(TASK)
                    .map(|first| {
                        let mut text = Vec::with_capacity(TASK * 256);
                        for i in first..(first + TASK).min(end) {
                            write_ascii_facet(&mut text, &pool.facet(i), i)?;
                        }
                        Ok(text)
                    })
                    .collect::<Result<_, WriteError>>()
                    .map_err(|_| first_unrepresentable(pool, start..end))?;
                buffer.clear();
                for piece in &pieces {
                    buffer.extend_from_slice(piece);
                }
                out.write_all(&buffer).map_err(io)?;
            }
            writeln!(out, "endsolid {name}").map_err(io)?;
        }
    }
    Ok(())
}

/// The error of the first facet of `range` that STL cannot store (some
/// task found one; the tasks run in any order, so the first is looked up).
fn first_unrepresentable(pool: &VertexPool, range: std::ops::Range<usize>) -> WriteError {
    let facet = range
        .clone()
        .find(|&i| encode_record(&pool.facet(i), i, &mut [0u8; 50]).is_err())
        .unwrap_or(range.start);
    WriteError::NotRepresentable { facet }
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::*;
    use crate::stl::write_stl_to;

    /// A pool of `n` facets over a jittered grid, with a collapsed and a
    /// zero-area facet among them.
    fn pool(n: usize) -> VertexPool {
        let positions: Vec<DVec3> = (0..n + 2)
            .map(|i| {
                let t = i as f64;
                DVec3::new(t.sin() * 1e3, (t * 0.37).cos(), t * 1e-3 - 0.5)
            })
            .collect();
        let mut facets: Vec<[u32; 3]> = (0..n as u32).map(|i| [i, i + 1, i + 2]).collect();
        if n > 1 {
            facets[1] = [4, 4, 5];
        }
        VertexPool::from_indexed(positions, facets).unwrap()
    }

    #[test]
    fn the_bytes_are_the_sequential_writers_in_both_formats() {
        // More than one block, and a last block that is not whole.
        for n in [0, 1, 7, BLOCK + 3 * TASK + 5] {
            let p = pool(n);
            for format in [StlFormat::Binary, StlFormat::Ascii] {
                let (mut ours, mut reference) = (Vec::new(), Vec::new());
                write_pool_to(&mut ours, "name\nwith a break", &p, format).unwrap();
                write_stl_to(&mut reference, "name\nwith a break", p.iter_facets(), format).unwrap();
                assert!(ours == reference, "{n} facets, {format:?}");
            }
        }
    }

    #[test]
    fn the_first_unrepresentable_facet_is_named() {
        let mut positions: Vec<DVec3> = pool(BLOCK + 10).positions().to_vec();
        positions[BLOCK + 4] = DVec3::new(1e300, 0.0, 0.0);
        let facets = pool(BLOCK + 10).facets().to_vec();
        let p = VertexPool::from_indexed(positions, facets).unwrap();
        for format in [StlFormat::Binary, StlFormat::Ascii] {
            let err = write_pool_to(&mut Vec::new(), "", &p, format).unwrap_err();
            assert!(
                matches!(err, WriteError::NotRepresentable { facet } if facet == BLOCK + 2),
                "{err:?}"
            );
        }
    }
}
