//! The points files of `surface distance` and `surface winding`: one point
//! per line as `x y z` or `x,y,z` (spaces, tabs or commas, with optional
//! spaces around commas), blank lines and `#` comments skipped; `-` reads
//! standard input. A regular file is read to its size; standard input or
//! any other input of unknown size at most `--max-bytes`.

use std::fs::File;
use std::io::Read;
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
    let text = String::from_utf8(bytes).map_err(|_| format!("{name}: stream did not contain valid UTF-8"))?;
    parse_points(&text).map_err(|(line, why)| format!("{name}: line {line}: {why}"))
}

/// All of `reader` if it holds at most `limit` bytes, else `None` (having
/// read `limit + 1`).
fn read_at_most(reader: impl Read, limit: u64) -> std::io::Result<Option<Vec<u8>>> {
    let mut bytes = Vec::new();
    reader.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    Ok((bytes.len() as u64 <= limit).then_some(bytes))
}

/// Parses points; the error gives the 1-based line and what is wrong.
pub(crate) fn parse_points(text: &str) -> Result<Vec<DVec3>, (usize, String)> {
    // A byte-order mark (some Windows tools write one) opens the text only.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut points = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let content = line.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let fields: Vec<&str> = content
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|f| !f.is_empty())
            .collect();
        if fields.len() != 3 {
            return Err((
                i + 1,
                format!(
                    "expected 3 numbers `x y z` or `x,y,z`, found {} fields",
                    fields.len()
                ),
            ));
        }
        let mut xyz = [0.0; 3];
        for (v, f) in xyz.iter_mut().zip(&fields) {
            *v = f
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| (i + 1, format!("`{f}` is not a finite number")))?;
        }
        points.push(DVec3::from_array(xyz));
    }
    Ok(points)
}

/// Seconds since `start`.
pub(crate) fn seconds(start: std::time::Instant) -> f64 {
    start.elapsed().as_secs_f64()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_separators_comments_and_blank_lines_are_read() {
        let pts = parse_points("1 2 3\n\n4,5,6  # a comment\n 7 ,\t8, 9e-1\r\n# only a comment\n").unwrap();
        assert_eq!(
            pts,
            [
                DVec3::new(1.0, 2.0, 3.0),
                DVec3::new(4.0, 5.0, 6.0),
                DVec3::new(7.0, 8.0, 0.9)
            ]
        );
    }

    #[test]
    fn a_byte_order_mark_may_open_the_text_only() {
        assert_eq!(
            parse_points("\u{feff}1 2 3\n").unwrap(),
            [DVec3::new(1.0, 2.0, 3.0)]
        );
        assert_eq!(parse_points("1 2 3\n\u{feff}4 5 6\n").unwrap_err().0, 2);
    }

    #[test]
    fn an_input_past_the_limit_is_refused() {
        assert_eq!(read_at_most(&b"1 2 3\n"[..], 6).unwrap().unwrap(), b"1 2 3\n");
        assert!(read_at_most(&b"1 2 3\n"[..], 5).unwrap().is_none());
        assert!(read_at_most(std::io::repeat(b' '), 1000).unwrap().is_none());
    }

    #[test]
    fn bad_lines_are_named() {
        assert_eq!(parse_points("1 2 3\n1 2\n").unwrap_err().0, 2);
        assert_eq!(parse_points("1 2 x\n").unwrap_err().0, 1);
        assert_eq!(parse_points("0 0 0\n\n1 nan 2\n").unwrap_err().0, 3);
        assert_eq!(parse_points("1 2 3 4\n").unwrap_err().0, 1);
    }
}
