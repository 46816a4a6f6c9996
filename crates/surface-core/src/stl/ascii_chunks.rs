//! ASCII STL read in parallel chunks, with exactly the sequential reading's
//! result.
//!
//! The text is cut into chunks of about [`CHUNK_BYTES`] at lines whose first
//! word is `facet`. In a well-formed file the sequential parser is between
//! facets of an open solid there, so each chunk after the first is parsed
//! from that state, in parallel, and the facets are joined in order. The
//! join is taken only when it is provably the sequential result: every
//! chunk but the last ends between facets of an open solid, no later chunk
//! opens a solid, no chunk met a problem or a warning, and the end of the
//! file is reached as it would be sequentially. Anything else (an error, a
//! warning, several solids, a missing `endsolid`) reads the whole file again
//! sequentially, so errors name the same line and facet, and warnings are
//! the same, as ever. Chunks are cut by byte position alone: the result
//! does not depend on the number of threads.

use rayon::prelude::*;

use super::ascii::{ChunkParser, read_sequential};
use super::{Decoded, ReadOptions, Sink, StlError};

/// The length of a chunk: large enough that the cut and the join cost
/// nothing beside the parsing, small enough to balance two to a few dozen
/// threads on files of tens of megabytes.
pub(super) const CHUNK_BYTES: usize = 4 << 20;

/// Whether the line starting at `bytes[at]` has `facet` as its first word.
fn starts_with_facet(bytes: &[u8], at: usize) -> bool {
    let rest = &bytes[at..];
    let start = rest.iter().position(|b| !b.is_ascii_whitespace() || *b == b'\n');
    let Some(start) = start else { return false };
    let word = &rest[start..];
    word.len() >= 5
        && word[..5].eq_ignore_ascii_case(b"facet")
        && word.get(5).is_none_or(|b| b.is_ascii_whitespace())
}

/// The starts of the chunks of `bytes`: 0, then for each multiple of
/// `chunk` the first line after it that opens with `facet`.
fn cuts(bytes: &[u8], chunk: usize) -> Vec<usize> {
    let mut starts = vec![0];
    let mut nominal = chunk;
    while nominal < bytes.len() {
        let mut at = nominal.max(*starts.last().expect("starts with 0") + 1);
        let found = loop {
            match bytes[at..].iter().position(|&b| b == b'\n') {
                Some(newline) => at += newline + 1,
                None => break None,
            }
            if at >= bytes.len() {
                break None;
            }
            if starts_with_facet(bytes, at) {
                break Some(at);
            }
        };
        let Some(at) = found else { break };
        starts.push(at);
        nominal = at + chunk;
    }
    starts
}

/// Reads `bytes` (after the byte-order mark) as ASCII STL, in parallel
/// chunks of about `chunk` bytes when there are several, with the result of
/// [`read_sequential`] in every case.
pub(super) fn read<S: Sink>(
    bytes: &[u8],
    options: ReadOptions,
    chunk: usize,
) -> Result<Decoded<S>, StlError> {
    match joined(bytes, options, chunk) {
        Some(decoded) => Ok(decoded),
        None => read_sequential(bytes, options),
    }
}

/// The chunks of `bytes` parsed in parallel and joined, or `None` when
/// there is one chunk or the join could differ from the sequential reading.
fn joined<S: Sink>(bytes: &[u8], options: ReadOptions, chunk: usize) -> Option<Decoded<S>> {
    let starts = cuts(bytes, chunk);
    if starts.len() < 2 {
        return None;
    }
    let ends = starts.iter().skip(1).copied().chain([bytes.len()]);
    let ranges: Vec<(usize, usize)> = starts.iter().copied().zip(ends).collect();
    let parsed: Vec<Option<(ChunkParser<S>, usize)>> = ranges
        .par_iter()
        .enumerate()
        // Line numbers count from each chunk's start: they appear only in
        // problems and warnings, which send the file to the sequential
        // reading, so none of them is ever reported.
        .map(|(i, &(a, b))| ChunkParser::parse(&bytes[a..b], options, i == 0))
        .collect();
    let last = parsed.len() - 1;
    let mut joined: Option<(ChunkParser<S>, usize)> = None;
    for (i, chunk) in parsed.into_iter().enumerate() {
        // A chunk cut before a line ends with that line's newline, after
        // which it counts one empty line more than the file has there.
        let (parser, lines) = chunk?;
        if (i > 0 && parser.opened_a_solid()) || (i < last && !parser.between_facets_of_a_solid()) {
            return None;
        }
        joined = Some(match joined {
            None => (parser, lines),
            Some((mut first, before)) => {
                first.join(parser);
                (first, before - 1 + lines)
            }
        });
    }
    let (parser, last_line) = joined?;
    parser.finish_joined(last_line)
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::stl::StlFile;

    /// The sequential and the chunked readings of `text` (chunks of
    /// `chunk` bytes), as comparable text.
    fn both(text: &str, options: ReadOptions, chunk: usize) -> (String, String) {
        let show = |r: Result<Decoded<Vec<[Vec3; 3]>>, StlError>| match r {
            Ok(d) => format!("{:?}", StlFile::from(d)),
            Err(e) => format!("error: {e}"),
        };
        (
            show(read_sequential(text.as_bytes(), options)),
            show(read(text.as_bytes(), options, chunk)),
        )
    }

    fn facet(i: usize) -> String {
        format!(
            "  facet normal 0 0 1\n    outer loop\n      vertex {i} 0 0\n      vertex {i}.5 1e-3 0\n      vertex 0 {i} -2.5E+1\n    endloop\n  endfacet\n"
        )
    }

    fn solid(name: &str, facets: std::ops::Range<usize>) -> String {
        let body: String = facets.map(facet).collect();
        format!("solid {name}\n{body}endsolid {name}\n")
    }

    #[test]
    fn cuts_fall_on_facet_lines_only() {
        let text = solid("s", 0..50);
        let starts = cuts(text.as_bytes(), 100);
        assert!(starts.len() > 10);
        for &s in &starts[1..] {
            assert!(text[s..].trim_start().starts_with("facet"), "{s}");
            assert_eq!(text.as_bytes()[s - 1], b'\n');
        }
    }

    #[test]
    fn chunked_reading_is_the_sequential_one() {
        let one = solid("part", 0..40);
        let crlf = one.replace('\n', "\r\n");
        let two = format!("{}{}", solid("a", 0..20), solid("b", 20..40));
        let no_end = one.replace("endsolid part\n", "");
        let one_line: String = format!(
            "solid x\n{}endsolid x\n",
            (0..30)
                .map(|i| facet(i).replace('\n', " ") + "\n")
                .collect::<String>()
        );
        let bad_number = one.replacen("vertex 17 0 0", "vertex 17 O 0", 1);
        let non_finite = one.replacen("vertex 23 0 0", "vertex 23 nan 0", 1);
        let truncated = &one[..one.len() * 2 / 3];
        let stray = one.replacen("endfacet\n", "endfacet\nendfacet\n", 7);
        let upper = one.to_uppercase();
        for text in [
            &one,
            &crlf,
            &two,
            &no_end,
            &one_line,
            &bad_number,
            &non_finite,
            &truncated.to_string(),
            &stray,
            &upper,
        ] {
            for options in [ReadOptions::STRICT, ReadOptions::LENIENT] {
                for chunk in [1, 7, 64, 300, 1000, 1 << 20] {
                    let (sequential, chunked) = both(text, options, chunk);
                    assert_eq!(chunked, sequential, "chunk {chunk}, {options:?}, text:\n{text}");
                }
                // The well-formed single solids are joined from chunks (not
                // read again): the join is what is being tested.
                let single = [&one, &crlf, &one_line, &upper].contains(&text);
                let join = joined::<Vec<[Vec3; 3]>>(text.as_bytes(), options, 64);
                assert_eq!(join.is_some(), single, "{options:?}, text:\n{text}");
            }
        }
    }

    #[test]
    fn every_ascii_corpus_file_reads_the_same_in_chunks() {
        let Some(corpus) = surface_testkit::Corpus::open() else {
            return;
        };
        let mut ascii = 0;
        for entry in &corpus.entries {
            let bytes = std::fs::read(corpus.path(entry)).expect("a corpus file reads");
            let body = crate::stl::without_bom(&bytes);
            if !body
                .trim_ascii_start()
                .get(..5)
                .is_some_and(|w| w.eq_ignore_ascii_case(b"solid"))
            {
                continue;
            }
            ascii += 1;
            for options in [ReadOptions::STRICT, ReadOptions::LENIENT] {
                // Tiny chunks on small files, where every facet is a cut.
                let tiny = if body.len() < 200_000 { 97 } else { 65_536 };
                for chunk in [tiny, 4096] {
                    let show = |r: Result<Decoded<Vec<[Vec3; 3]>>, StlError>| match r {
                        Ok(d) => format!("{:?}", StlFile::from(d)),
                        Err(e) => format!("error: {e}"),
                    };
                    assert_eq!(
                        show(read(body, options, chunk)),
                        show(read_sequential(body, options)),
                        "{}, chunk {chunk}, {options:?}",
                        entry["file"]
                    );
                }
            }
        }
        assert!(ascii > 10, "only {ascii} ASCII files in the corpus");
    }
}
