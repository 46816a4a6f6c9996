//! The detection rules of the module docs ([`super`]): which encoding some
//! bytes are.

use super::binary;

/// What the detection rules of the module docs make of some bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Detected {
    Binary { count: u32 },
    Ascii,
    BinaryMismatch { count: u32 },
    Empty,
    Unknown,
}

/// `bytes` without a leading UTF-8 byte-order mark.
pub(super) fn without_bom(bytes: &[u8]) -> &[u8] {
    bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes)
}

pub(super) fn detect(bytes: &[u8]) -> Detected {
    let count = (bytes.len() >= 84).then(|| binary::declared_count(bytes));
    if let Some(count) = count {
        if binary::exact_binary_len(count) == Some(bytes.len() as u64) {
            return Detected::Binary { count };
        }
    }
    let text = without_bom(bytes).trim_ascii_start();
    if text.len() >= 5 && text[..5].eq_ignore_ascii_case(b"solid") && !bytes.contains(&0) {
        return Detected::Ascii;
    }
    match count {
        Some(count) => Detected::BinaryMismatch { count },
        None if text.is_empty() => Detected::Empty,
        None => Detected::Unknown,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stl::{ReadOptions, StlFormat, read_stl_bytes, read_stl_bytes_as};

    fn binary_with_header(header: &[u8], count: u32, records: usize) -> Vec<u8> {
        let mut b = vec![0u8; 80];
        b[..header.len()].copy_from_slice(header);
        b.extend_from_slice(&count.to_le_bytes());
        b.resize(84 + 50 * records, 0);
        b
    }

    #[test]
    fn binary_header_starting_with_solid_is_binary_by_size() {
        let b = binary_with_header(b"solid part\n", 2, 2);
        assert_eq!(detect(&b), Detected::Binary { count: 2 });
    }

    #[test]
    fn ascii_allows_leading_whitespace_and_any_case() {
        assert_eq!(detect(b"  \r\nSOLID x\nendsolid"), Detected::Ascii);
        assert_eq!(detect(b"Solid"), Detected::Ascii);
    }

    #[test]
    fn ascii_may_open_with_a_byte_order_mark() {
        let text = "\u{feff}solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n";
        assert_eq!(detect(text.as_bytes()), Detected::Ascii);
        let stl = read_stl_bytes(text.as_bytes(), ReadOptions::STRICT).unwrap();
        assert_eq!((stl.facets.len(), stl.solids[0].name.as_str()), (1, "x"));
        // A mark anywhere else is not skipped.
        let inside = text
            .replacen('\u{feff}', "", 1)
            .replacen("facet", "\u{feff}facet", 1);
        assert!(read_stl_bytes(inside.as_bytes(), ReadOptions::STRICT).is_err());
    }

    #[test]
    fn solid_text_with_nul_bytes_is_a_mismatched_binary() {
        let b = binary_with_header(b"solid test.stl", 35, 0);
        assert_eq!(detect(&b), Detected::BinaryMismatch { count: 35 });
    }

    #[test]
    fn an_explicit_format_skips_detection() {
        // Text that detection takes for ASCII, read as binary on request.
        let mut b = b"solid x\n".to_vec();
        b.resize(84 + 50, b' ');
        b[80..84].copy_from_slice(&1u32.to_le_bytes());
        assert_eq!(
            read_stl_bytes_as(&b, StlFormat::Binary, ReadOptions::STRICT)
                .unwrap()
                .facets
                .len(),
            1
        );
        assert!(read_stl_bytes_as(b"solid x\nendsolid x\n", StlFormat::Binary, ReadOptions::STRICT).is_err());
        let ascii =
            read_stl_bytes_as(b"solid x\nendsolid x\n", StlFormat::Ascii, ReadOptions::STRICT).unwrap();
        assert_eq!(ascii.solids[0].name, "x");
    }

    #[test]
    fn short_inputs_are_empty_or_unknown() {
        assert_eq!(detect(b""), Detected::Empty);
        assert_eq!(detect(b" \n\t"), Detected::Empty);
        assert_eq!(detect(b"hello"), Detected::Unknown);
    }
}
