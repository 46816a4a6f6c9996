//! Reading the points files of `surface distance` and `surface winding`
//! (their format: [`surface::core::points`]); `-` reads standard input. A
//! regular file is read to its size; standard input or any other input of
//! unknown size at most `--max-bytes`.

use std::fs::File;
use std::io::{Read, Write};
use std::path::Path;

use surface::glam::DVec3;

/// Reads the points of `path` (`-` for standard input), at most `max_bytes`
/// of an input of unknown size.
///
/// # Errors
/// A message naming the file and the 1-based line of the first bad line,
/// the limit, or the I/O error.
pub(crate) fn read_points(path: &Path, max_bytes: u64) -> Result<Vec<DVec3>, String> {
    let stdin = path.as_os_str() == "-";
    let name = if stdin {
        "standard input".to_string()
    } else {
        path.display().to_string()
    };
    let bytes = if stdin {
        read_at_most(std::io::stdin().lock(), max_bytes)
    } else {
        File::open(path).and_then(|file| {
            if file.metadata()?.is_file() {
                let mut bytes = Vec::new();
                (&file).read_to_end(&mut bytes).map(|_| Some(bytes))
            } else {
                read_at_most(file, max_bytes)
            }
        })
    }
    .map_err(|e| format!("{name}: {e}"))?
    .ok_or_else(|| format!("{name}: {}", crate::file::too_long(max_bytes, false)))?;
    surface::core::points::parse_points(&bytes).map_err(|e| format!("{name}: {e}"))
}

/// All of `reader` if it holds at most `limit` bytes, else `None` (having
/// read `limit + 1`).
fn read_at_most(reader: impl Read, limit: u64) -> std::io::Result<Option<Vec<u8>>> {
    let mut bytes = Vec::new();
    reader.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    Ok((bytes.len() as u64 <= limit).then_some(bytes))
}

/// Prints one line per item of `rows` on standard output, as `line`
/// writes it.
///
/// # Errors
/// A message naming standard output and the I/O error.
pub(crate) fn print_lines<T>(
    rows: &[T],
    line: impl Fn(&mut dyn Write, &T) -> std::io::Result<()>,
) -> Result<(), String> {
    let stdout = std::io::stdout();
    let mut w = std::io::BufWriter::with_capacity(1 << 20, stdout.lock());
    let failed = |e: std::io::Error| format!("standard output: {e}");
    for row in rows {
        line(&mut w, row).map_err(failed)?;
    }
    w.flush().map_err(failed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_input_past_the_limit_is_refused() {
        assert_eq!(read_at_most(&b"1 2 3\n"[..], 6).unwrap().unwrap(), b"1 2 3\n");
        assert!(read_at_most(&b"1 2 3\n"[..], 5).unwrap().is_none());
        assert!(read_at_most(std::io::repeat(b' '), 1000).unwrap().is_none());
    }
}
