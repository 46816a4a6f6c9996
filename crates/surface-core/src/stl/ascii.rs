//! The ASCII encoding, read line by line with 1-based line numbers in every error.
//!
//! Keywords match in any case; tokens are separated by any ASCII whitespace
//! (tabs, CR of CRLF files); blank lines are skipped; `end solid` is taken for
//! `endsolid`. A file may hold several solids: all their facets are read, in
//! order, and each solid keeps its name (the rest of its `solid` line, trimmed).
//! A facet is complete at its `endloop`. The numbers after `facet normal` are
//! read only for a [`Sink`] that keeps them (the records of
//! [`read_stl_records`](super::read_stl_records)): three numbers, else the
//! normal is stored as zero with a [`ReadWarning::UnreadableNormal`]; the
//! facets of [`StlFile`](super::StlFile) skip them unparsed.
//!
//! Numbers (coordinates and normals) are parsed straight to `f32`, correctly
//! rounded (`str::parse::<f32>`): the shortest round-trip digits that
//! writers print (Rust's `{}` and `{:e}`) give back the very `f32` they came
//! from, and any other decimal text gives the `f32` nearest to it. Parsing
//! to `f64` first, then rounding, would round twice, and a decimal just past
//! the midpoint of two `f32`s (within 2⁻⁵³ of it) would land on the wrong
//! one. `nan`, `inf`, `infinity` (any case, signed) are numbers: a
//! non-finite normal is kept, a non-finite corner is
//! [`StlErrorKind::NonFinite`] at the line of its `vertex`.

use glam::Vec3;

use super::{Decoded, ReadOptions, ReadWarning, Sink, Solid, StlError, StlErrorKind, StlFormat};

/// Where the parser is inside the grammar.
#[derive(Clone, Copy, Debug, PartialEq)]
enum State {
    /// Between solids.
    Outside,
    /// Inside a solid, between facets.
    InSolid,
    /// After `facet`, before `outer loop`.
    InFacet,
    /// Inside `outer loop`, with this many vertices read.
    InLoop(usize),
    /// After `endloop`, before `endfacet`.
    LoopDone,
    /// Lenient recovery: skipping the rest of a broken facet.
    Skipping,
}

struct Parser<S> {
    lenient: bool,
    state: State,
    facets: S,
    corners: [Vec3; 3],
    /// The stored normal of the facet being read (records only).
    normal: [f32; 3],
    /// The line of the first `vertex` of the loop with a non-finite coordinate.
    non_finite_line: Option<usize>,
    /// Index of the facet being read, counting every facet met (skipped too).
    facet_index: usize,
    solids: Vec<Solid>,
    /// Line of the `solid` keyword of the open solid.
    open_solid_line: Option<usize>,
    warnings: Vec<ReadWarning>,
}

fn syntax(line: usize, message: String) -> StlErrorKind {
    StlErrorKind::Syntax { line, message }
}

fn shown(token: &[u8]) -> String {
    let s = String::from_utf8_lossy(token);
    if s.chars().count() > 40 {
        format!("{}…", s.chars().take(40).collect::<String>())
    } else {
        s.into_owned()
    }
}

// Inlined by hand: the parser has one copy per `Sink`, and the compiler then
// stopped inlining this hot comparison on its own (13% of an ASCII reading).
#[inline(always)]
fn is_kw(token: &[u8], keyword: &str) -> bool {
    token.eq_ignore_ascii_case(keyword.as_bytes())
}

/// Words that start a grammar element (numbers such as `nan` or `inf` are not among them).
fn is_keyword(token: &[u8]) -> bool {
    // Every keyword starts with a letter; a number seldom does (`nan`, `inf`).
    if !token.first().is_some_and(u8::is_ascii_alphabetic) {
        return false;
    }
    const WORDS: [&str; 10] = [
        "solid", "endsolid", "end", "facet", "normal", "outer", "loop", "vertex", "endloop", "endfacet",
    ];
    WORDS.iter().any(|w| is_kw(token, w))
}

/// The `f32` nearest to the decimal `token` (see the module docs: one rounding).
fn parse_number(token: &[u8]) -> Option<f32> {
    std::str::from_utf8(token).ok()?.parse::<f32>().ok()
}

/// One line's bytes, with the same line as text when the whole input is
/// valid UTF-8 (checked once for all of it), so that a number is parsed
/// without a UTF-8 check of its own.
#[derive(Clone, Copy)]
struct Line<'a> {
    raw: &'a [u8],
    text: Option<&'a str>,
}

impl Line<'_> {
    /// [`parse_number`] of `token`, a piece of this line.
    fn number(&self, token: &[u8]) -> Option<f32> {
        if let Some(text) = self.text {
            let start = token.as_ptr() as usize - self.raw.as_ptr() as usize;
            if let Some(t) = text.get(start..start + token.len()) {
                return t.parse::<f32>().ok();
            }
        }
        parse_number(token)
    }
}

/// The coordinates of a line that is `vertex` (in lower case) and three
/// numbers, each starting with a digit, a sign or a point, between any
/// whitespace; `None` for any other line, which the grammar then reads (and
/// reports on). The most common line, read without the general tokenizer.
fn plain_vertex(text: &Line<'_>) -> Option<[f32; 3]> {
    let raw = text.raw;
    let start = raw.iter().position(|b| !b.is_ascii_whitespace())?;
    let rest = raw[start..].strip_prefix(b"vertex")?;
    let mut at = 0;
    let mut xyz = [0f32; 3];
    for x in &mut xyz {
        let skip = rest[at..].iter().position(|b| !b.is_ascii_whitespace())?;
        // At least one space before each number.
        if skip == 0 {
            return None;
        }
        at += skip;
        if !matches!(rest[at], b'0'..=b'9' | b'-' | b'+' | b'.') {
            return None;
        }
        let len = rest[at..]
            .iter()
            .position(u8::is_ascii_whitespace)
            .unwrap_or(rest.len() - at);
        *x = text.number(&rest[at..at + len])?;
        at += len;
    }
    rest[at..].iter().all(u8::is_ascii_whitespace).then_some(xyz)
}

/// The lines of `body` (split at `\n`), each with its text when `body` is
/// UTF-8.
fn lines(body: &[u8]) -> impl Iterator<Item = Line<'_>> {
    let text = std::str::from_utf8(body).ok();
    body.split(|&b| b == b'\n').map(move |raw| Line {
        raw,
        text: text.and_then(|t| {
            let start = raw.as_ptr() as usize - body.as_ptr() as usize;
            t.get(start..start + raw.len())
        }),
    })
}

impl<S: Sink> Parser<S> {
    fn new(options: ReadOptions) -> Self {
        Self {
            lenient: options.is_lenient(),
            state: State::Outside,
            facets: S::with_capacity(0),
            corners: [Vec3::ZERO; 3],
            normal: [0.0; 3],
            non_finite_line: None,
            facet_index: 0,
            solids: Vec::new(),
            open_solid_line: None,
            warnings: Vec::new(),
        }
    }

    /// A problem on `line`: an error when strict; when lenient, a warning and a
    /// state from which reading can go on.
    fn problem(&mut self, line: usize, message: String) -> Result<(), StlErrorKind> {
        if !self.lenient {
            return Err(syntax(line, message));
        }
        match self.state {
            State::InFacet | State::InLoop(_) => {
                // The abandoned facet keeps its place in the numbering.
                self.facet_index += 1;
                self.warnings.push(ReadWarning::SkippedFacet {
                    line: Some(line),
                    reason: message,
                });
                self.state = State::Skipping;
            }
            State::Skipping => {}
            // The facet is complete (and kept); only its ending is off.
            State::LoopDone => {
                self.warnings.push(ReadWarning::IgnoredLine {
                    line,
                    reason: message,
                });
                self.state = State::InSolid;
            }
            State::Outside | State::InSolid => self.warnings.push(ReadWarning::IgnoredLine {
                line,
                reason: message,
            }),
        }
        Ok(())
    }

    fn open_solid(&mut self, line: usize, name: &[u8]) {
        self.solids.push(Solid {
            name: String::from_utf8_lossy(name.trim_ascii()).into_owned(),
            facets: self.facets.len()..self.facets.len(),
        });
        self.open_solid_line = Some(line);
        self.state = State::InSolid;
    }

    fn close_solid(&mut self) {
        if let Some(solid) = self.solids.last_mut() {
            solid.facets.end = self.facets.len();
        }
        self.open_solid_line = None;
        self.state = State::Outside;
    }

    fn flag_missing_endsolid(&mut self) {
        if let Some(line) = self.open_solid_line {
            self.warnings.push(ReadWarning::MissingEndsolid {
                solid: self.solids.len() - 1,
                line,
            });
            self.close_solid();
        }
    }

    fn in_facet(&self) -> bool {
        matches!(
            self.state,
            State::InFacet | State::InLoop(_) | State::LoopDone | State::Skipping
        )
    }

    /// Reads one line. Keywords may follow each other on a line (some writers
    /// put a whole facet on one); each takes its arguments from the same line.
    fn line(&mut self, line: usize, text: Line<'_>) -> Result<(), StlErrorKind> {
        if let State::InLoop(n @ 0..=2) = self.state
            && let Some(xyz) = plain_vertex(&text)
        {
            // What the grammar below does with this line.
            self.corners[n] = Vec3::from_array(xyz);
            if !self.corners[n].is_finite() && self.non_finite_line.is_none() {
                self.non_finite_line = Some(line);
            }
            self.state = State::InLoop(n + 1);
            return Ok(());
        }
        let raw = text.raw;
        let mut tokens = raw
            .split(u8::is_ascii_whitespace)
            .filter(|t| !t.is_empty())
            .peekable();
        while let Some(first) = tokens.next() {
            if is_kw(first, "solid")
                || is_kw(first, "endsolid")
                || (is_kw(first, "end") && tokens.peek().is_some_and(|t| is_kw(t, "solid")))
            {
                // The rest of the line is the name.
                let opening = is_kw(first, "solid");
                return if opening {
                    self.solid(line, raw)
                } else {
                    self.endsolid(line)
                };
            }
            // Up to four arguments are kept (a vertex needs three; a fourth
            // proves there are too many), without allocating.
            let mut args: [&[u8]; 4] = [&[]; 4];
            let mut count = 0;
            while let Some(t) = tokens.next_if(|t| !is_keyword(t)) {
                if count < args.len() {
                    args[count] = t;
                }
                count += 1;
            }
            self.keyword(line, text, first, &args[..count.min(4)], count)?;
        }
        Ok(())
    }

    fn solid(&mut self, line: usize, raw: &[u8]) -> Result<(), StlErrorKind> {
        if self.in_facet() {
            return self.problem(line, "'solid' inside a facet".into());
        }
        self.flag_missing_endsolid();
        let at = raw
            .windows(5)
            .position(|w| w.eq_ignore_ascii_case(b"solid"))
            .map_or(raw.len(), |p| p + 5);
        self.open_solid(line, &raw[at..]);
        Ok(())
    }

    fn endsolid(&mut self, line: usize) -> Result<(), StlErrorKind> {
        match self.state {
            State::InSolid => {
                self.close_solid();
                Ok(())
            }
            State::Outside => self.problem(line, "'endsolid' without an open solid".into()),
            _ => {
                let r = self.problem(line, "'endsolid' inside a facet".into());
                self.close_solid();
                r
            }
        }
    }

    /// One keyword with its first arguments `args` out of `count` on the line.
    fn keyword(
        &mut self,
        line: usize,
        text: Line<'_>,
        first: &[u8],
        args: &[&[u8]],
        count: usize,
    ) -> Result<(), StlErrorKind> {
        if self.state == State::Outside {
            return self.problem(line, format!("expected 'solid', found '{}'", shown(first)));
        }
        if is_kw(first, "facet") || is_kw(first, "normal") {
            // `facet normal nx ny nz`: the stored normal is read for records only.
            if is_kw(first, "normal") {
                if self.state != State::InFacet {
                    return self.problem(line, "'normal' outside 'facet'".into());
                }
                if S::KEEPS_RECORDS {
                    self.read_normal(line, text, args, count);
                }
                return Ok(());
            }
            if self.in_facet() && self.state != State::Skipping {
                // Lenient: the previous facet is dropped (or kept, if complete)
                // and this one is read.
                self.problem(line, "'facet' before the previous facet's 'endfacet'".into())?;
            }
            self.state = State::InFacet;
            self.normal = [0.0; 3];
            return Ok(());
        }
        if is_kw(first, "outer") || is_kw(first, "loop") {
            if is_kw(first, "outer") {
                return Ok(());
            }
            return match self.state {
                State::InFacet | State::InSolid => {
                    self.state = State::InLoop(0);
                    self.non_finite_line = None;
                    Ok(())
                }
                // The rest of a skipped facet stays skipped.
                State::Skipping => Ok(()),
                _ => self.problem(line, "'outer loop' inside a loop".into()),
            };
        }
        if is_kw(first, "vertex") {
            let n = match self.state {
                State::InLoop(n) => n,
                State::Skipping => return Ok(()),
                _ => return self.problem(line, "'vertex' outside 'outer loop'".into()),
            };
            if count != 3 {
                return self.problem(line, format!("a vertex needs 3 coordinates, found {count}"));
            }
            let mut xyz = [0f32; 3];
            for (x, t) in xyz.iter_mut().zip(args) {
                match text.number(t) {
                    Some(v) => *x = v,
                    None => return self.problem(line, format!("bad number '{}'", shown(t))),
                }
            }
            if n == 3 {
                return self.problem(line, "a loop with more than 3 vertices".into());
            }
            self.corners[n] = Vec3::from_array(xyz);
            if !self.corners[n].is_finite() && self.non_finite_line.is_none() {
                self.non_finite_line = Some(line);
            }
            self.state = State::InLoop(n + 1);
            return Ok(());
        }
        if !args.is_empty() && self.state != State::Skipping {
            return self.problem(
                line,
                format!("unexpected '{}' after '{}'", shown(args[0]), shown(first)),
            );
        }
        if is_kw(first, "endloop") {
            return match self.state {
                State::InLoop(3) => self.finish_facet(),
                State::InLoop(n) => self.problem(line, format!("a loop with {n} vertices, expected 3")),
                State::Skipping => Ok(()),
                _ => self.problem(line, "'endloop' outside a loop".into()),
            };
        }
        if is_kw(first, "endfacet") {
            return match self.state {
                State::LoopDone | State::Skipping => {
                    self.state = State::InSolid;
                    Ok(())
                }
                State::InFacet => self.problem(line, "a facet without 'outer loop'".into()),
                _ => self.problem(line, "'endfacet' outside a facet".into()),
            };
        }
        if self.state == State::Skipping {
            return Ok(());
        }
        self.problem(line, format!("unexpected '{}'", shown(first)))
    }

    /// The three numbers after `normal`; anything else stores a zero normal
    /// and warns, the corners being what a facet is read for.
    fn read_normal(&mut self, line: usize, text: Line<'_>, args: &[&[u8]], count: usize) {
        let parsed: Option<Vec<f32>> = args.iter().map(|t| text.number(t)).collect();
        match parsed {
            Some(n) if count == 3 => self.normal = [n[0], n[1], n[2]],
            _ => self.warnings.push(ReadWarning::UnreadableNormal {
                facet: self.facet_index,
                line,
            }),
        }
    }

    fn finish_facet(&mut self) -> Result<(), StlErrorKind> {
        let facet = self.facet_index;
        self.facet_index += 1;
        self.state = State::LoopDone;
        match self.non_finite_line {
            None => self.facets.push(self.corners, self.normal, 0),
            Some(_) if self.lenient => self.warnings.push(ReadWarning::NonFiniteFacet { facet }),
            Some(line) => {
                return Err(StlErrorKind::NonFinite {
                    facet,
                    line: Some(line),
                });
            }
        }
        Ok(())
    }

    fn finish(mut self, last_line: usize) -> Result<Decoded<S>, StlErrorKind> {
        if self.in_facet() && self.state != State::Skipping {
            let message = "the file ends inside a facet (truncated?)".to_string();
            if !self.lenient {
                return Err(syntax(last_line, message));
            }
            // A facet complete at its `endloop` is kept, as a reader that
            // stops there would keep it.
            if self.state != State::LoopDone {
                self.warnings.push(ReadWarning::SkippedFacet {
                    line: Some(last_line),
                    reason: message,
                });
            }
        }
        self.flag_missing_endsolid();
        if u32::try_from(self.facets.len()).is_err() {
            return Err(StlErrorKind::TooLarge {
                facets: self.facets.len() as u64,
            });
        }
        Ok(Decoded {
            facets: self.facets,
            format: StlFormat::Ascii,
            header: None,
            solids: self.solids,
            warnings: self.warnings,
        })
    }
}

/// Reads ASCII STL from bytes that start (after a UTF-8 byte-order mark and
/// whitespace, both optional) with `solid`: in parallel chunks when the file
/// is large (see [`ascii_chunks`](super::ascii_chunks)), with the sequential
/// reading's result.
pub(super) fn read<S: Sink>(bytes: &[u8], options: ReadOptions) -> Result<Decoded<S>, StlError> {
    super::ascii_chunks::read(
        super::without_bom(bytes),
        options,
        super::ascii_chunks::CHUNK_BYTES,
    )
}

/// Reads ASCII STL from `body` (the bytes after any byte-order mark), line
/// by line: the reference the chunked reading is held to.
pub(super) fn read_sequential<S: Sink>(body: &[u8], options: ReadOptions) -> Result<Decoded<S>, StlError> {
    let mut parser = Parser::<S>::new(options);
    let mut line = 0;
    for text in lines(body) {
        line += 1;
        parser.line(line, text)?;
    }
    Ok(parser.finish(line)?)
}

/// The parser of one chunk of a file cut at `facet` lines (see
/// [`ascii_chunks`](super::ascii_chunks)), and what the join needs of it.
pub(super) struct ChunkParser<S>(Parser<S>);

impl<S: Sink> ChunkParser<S> {
    /// Parses `chunk`, counting its lines from 1: from the file's start
    /// when `first`, else from between two facets of an open solid. `None`
    /// when it met a problem or a warning (the sequential reading then
    /// decides); else the parser and the number of lines it read.
    pub(super) fn parse(chunk: &[u8], options: ReadOptions, first: bool) -> Option<(Self, usize)> {
        let mut parser = Parser::<S>::new(options);
        if !first {
            parser.state = State::InSolid;
        }
        let mut line = 0;
        for text in lines(chunk) {
            line += 1;
            parser.line(line, text).ok()?;
        }
        parser.warnings.is_empty().then_some((Self(parser), line))
    }

    /// Whether the chunk ended between two facets of an open solid, the
    /// state the next chunk was parsed from.
    pub(super) fn between_facets_of_a_solid(&self) -> bool {
        self.0.state == State::InSolid
    }

    /// Whether the chunk opened a solid of its own.
    pub(super) fn opened_a_solid(&self) -> bool {
        !self.0.solids.is_empty()
    }

    /// Appends the next chunk, which started where this one ended (between
    /// facets of this one's open solid) and opened no solid; its
    /// `endsolid`, if any, closes that solid.
    pub(super) fn join(&mut self, next: Self) {
        let next = next.0;
        self.0.facets.append(next.facets);
        self.0.facet_index += next.facet_index;
        if next.state == State::Outside {
            self.0.close_solid();
        }
        self.0.state = next.state;
    }

    /// What the sequential reading ends with, when it ends without a
    /// problem or a warning.
    pub(super) fn finish_joined(self, last_line: usize) -> Option<Decoded<S>> {
        let decoded = self.0.finish(last_line).ok()?;
        decoded.warnings.is_empty().then_some(decoded)
    }
}

#[cfg(test)]
#[path = "ascii_tests.rs"]
mod tests;
