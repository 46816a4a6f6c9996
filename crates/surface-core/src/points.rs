//! Text files of query points: [`parse_points`].
//!
//! One point per line as `x y z` or `x,y,z`: three numbers separated by
//! spaces, tabs or commas (with optional spaces around a comma). Blank
//! lines and everything after a `#` are skipped; a UTF-8 byte-order mark
//! may open the text (some Windows tools write one), nowhere else. Every
//! number must be finite: a query at NaN or infinity has no answer.
//!
//! ```
//! use surface_core::points::parse_points;
//!
//! let points = parse_points(b"# cells\n0 0 0\n1.5, -2, 3e-1\n")?;
//! assert_eq!(points.len(), 2);
//! assert_eq!(points[1].to_array(), [1.5, -2.0, 0.3]);
//! let bad = parse_points(b"0 0 0\n1 2\n").unwrap_err();
//! assert_eq!(bad.to_string(), "line 2: expected 3 numbers `x y z` or `x,y,z`, found 2 fields");
//! # Ok::<(), surface_core::points::PointsError>(())
//! ```

use std::fmt;

use glam::DVec3;

/// A points text that could not be read: the 1-based line and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PointsError {
    /// The 1-based line of the first problem.
    pub line: usize,
    /// What is wrong there.
    pub kind: PointsErrorKind,
}

/// What is wrong with a line of a points text.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum PointsErrorKind {
    /// The line does not hold three fields.
    FieldCount {
        /// How many it holds.
        fields: usize,
    },
    /// A field is not a finite number.
    NotANumber {
        /// The field (at most 40 characters of it).
        field: String,
    },
    /// The bytes are not UTF-8.
    NotUtf8 {
        /// The 1-based column of the first bad byte, counted in bytes.
        column: usize,
    },
}

impl fmt::Display for PointsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: ", self.line)?;
        match &self.kind {
            PointsErrorKind::FieldCount { fields } => {
                write!(f, "expected 3 numbers `x y z` or `x,y,z`, found {fields} fields")
            }
            PointsErrorKind::NotANumber { field } => write!(f, "`{field}` is not a finite number"),
            PointsErrorKind::NotUtf8 { column } => write!(f, "byte {column} is not UTF-8 text"),
        }
    }
}

impl std::error::Error for PointsError {}

/// The 1-based line and column of byte `at` of `bytes`.
fn place(bytes: &[u8], at: usize) -> (usize, usize) {
    let before = &bytes[..at];
    let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
    let start = before.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1);
    (line, at - start + 1)
}

/// Reads the points of a points text (see the module docs).
///
/// # Errors
/// [`PointsError`] naming the line of the first problem.
pub fn parse_points(bytes: &[u8]) -> Result<Vec<DVec3>, PointsError> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let (line, column) = place(bytes, e.valid_up_to());
        PointsError {
            line,
            kind: PointsErrorKind::NotUtf8 { column },
        }
    })?;
    let mut points = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let error = |kind| PointsError { line: i + 1, kind };
        let content = line.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let mut xyz = [0.0; 3];
        let mut fields = 0;
        for field in content
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|f| !f.is_empty())
        {
            if fields < 3 {
                xyz[fields] = field
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        error(PointsErrorKind::NotANumber {
                            field: field.chars().take(40).collect(),
                        })
                    })?;
            }
            fields += 1;
        }
        if fields != 3 {
            return Err(error(PointsErrorKind::FieldCount { fields }));
        }
        points.push(DVec3::from_array(xyz));
    }
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_separators_comments_and_blank_lines_are_read() {
        let pts = parse_points(b"1 2 3\n\n4,5,6  # a comment\n 7 ,\t8, 9e-1\r\n# only a comment\n").unwrap();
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
            parse_points(b"\xEF\xBB\xBF1 2 3\n").unwrap(),
            [DVec3::new(1.0, 2.0, 3.0)]
        );
        assert_eq!(
            parse_points("1 2 3\n\u{feff}4 5 6\n".as_bytes())
                .unwrap_err()
                .line,
            2
        );
    }

    #[test]
    fn bad_lines_are_named() {
        let line = |text: &[u8]| parse_points(text).unwrap_err().line;
        assert_eq!(line(b"1 2 3\n1 2\n"), 2);
        assert_eq!(line(b"1 2 x\n"), 1);
        assert_eq!(line(b"0 0 0\n\n1 nan 2\n"), 3);
        assert_eq!(line(b"1 2 inf\n"), 1);
        assert_eq!(
            parse_points(b"1 2 3 4\n").unwrap_err().kind,
            PointsErrorKind::FieldCount { fields: 4 }
        );
        // A field past the third is counted, not parsed.
        assert_eq!(
            parse_points(b"1 2 3 x y\n").unwrap_err().kind,
            PointsErrorKind::FieldCount { fields: 5 }
        );
    }

    #[test]
    fn bytes_that_are_not_utf8_are_placed() {
        let e = parse_points(b"1 2 3\n4 \xFF 6\n").unwrap_err();
        assert_eq!(
            e,
            PointsError {
                line: 2,
                kind: PointsErrorKind::NotUtf8 { column: 3 }
            }
        );
        assert_eq!(e.to_string(), "line 2: byte 3 is not UTF-8 text");
    }
}
