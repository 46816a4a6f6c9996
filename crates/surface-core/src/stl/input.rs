//! The bytes of an input, bounded: a regular file by its size, anything else
//! (a pipe, standard input, a device) by [`ReadOptions::max_bytes`]; and a
//! gzip stream decompressed, its output bounded by the same limit.

use std::fs::File;
use std::io::{self, Read};

use super::{ReadOptions, StlErrorKind, binary};

/// The first two bytes of a gzip stream (RFC 1952).
pub(super) const GZIP_MAGIC: [u8; 2] = [0x1f, 0x8b];

/// Deflate's largest expansion is about 1032:1; the capacity reserved ahead
/// of a decompression never exceeds this many times the compressed size.
const DEFLATE_MAX_RATIO: u64 = 1032;

/// Bytes read per growth step at least (the buffer otherwise doubles).
const MIN_GROWTH: u64 = 64 * 1024;

/// How the bytes of an input were stored.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Compression {
    /// Plain STL.
    #[default]
    None,
    /// A gzip stream (RFC 1952, one or more members) holding STL.
    Gzip,
}

impl Compression {
    /// `"none"` or `"gzip"`.
    #[must_use]
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Gzip => "gzip",
        }
    }
}

/// Reads `reader` to its end into a buffer that starts with `start` and holds
/// at most `limit` bytes; `Ok(None)` when the input goes on past `limit`.
///
/// The buffer is reserved at `hint` bytes (a regular file's size) and, once
/// full, grows only when a small probe read finds more: by doubling, but
/// never beyond `limit + 1` bytes (the byte past the limit proves the input
/// too long).
pub(super) fn read_bounded(
    mut reader: impl Read,
    start: Vec<u8>,
    hint: u64,
    limit: u64,
) -> io::Result<Option<Vec<u8>>> {
    let ceiling = limit.saturating_add(1);
    let mut buf = start;
    let first = hint.min(ceiling).saturating_sub(buf.len() as u64);
    reserve(&mut buf, first)?;
    loop {
        let have = buf.len() as u64;
        if have >= ceiling {
            return Ok(None);
        }
        if buf.len() == buf.capacity() {
            // Probe before growing: an input read to its size ends here.
            let mut probe = [0u8; 32];
            let room = probe
                .len()
                .min(usize::try_from(ceiling - have).unwrap_or(usize::MAX));
            let n = read_some(&mut reader, &mut probe[..room])?;
            if n == 0 {
                return Ok(Some(buf));
            }
            reserve(&mut buf, have.max(MIN_GROWTH).min(ceiling - have))?;
            buf.extend_from_slice(&probe[..n]);
            continue;
        }
        let want = ((buf.capacity() - buf.len()) as u64).min(ceiling - have);
        let got = (&mut reader).take(want).read_to_end(&mut buf)? as u64;
        if got < want {
            return Ok(Some(buf));
        }
    }
}

/// Reserves exactly `more` bytes, or fails as a read would.
fn reserve(buf: &mut Vec<u8>, more: u64) -> io::Result<()> {
    let more = usize::try_from(more).unwrap_or(usize::MAX);
    buf.try_reserve_exact(more)
        .map_err(|e| io::Error::new(io::ErrorKind::OutOfMemory, e))
}

/// One read, retried when interrupted.
fn read_some(reader: &mut impl Read, buf: &mut [u8]) -> io::Result<usize> {
    loop {
        match reader.read(buf) {
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            other => return other,
        }
    }
}

/// Whether `bytes` are a gzip stream: the magic bytes, unless the length says
/// binary STL (whose free-form header may start with anything).
pub(super) fn is_gzip(bytes: &[u8]) -> bool {
    bytes.starts_with(&GZIP_MAGIC)
        && !(bytes.len() >= 84
            && binary::exact_binary_len(binary::declared_count(bytes)) == Some(bytes.len() as u64))
}

/// The decompressed contents of the gzip stream `bytes`, at most `limit` bytes.
pub(super) fn gunzip(bytes: &[u8], limit: u64) -> Result<Vec<u8>, StlErrorKind> {
    // The trailer stores the size modulo 2^32: a hint only, bounded by what
    // the compressed size can expand to.
    let stored = bytes.len().checked_sub(4).map_or(0, |at| {
        u32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]])
    });
    let hint = u64::from(stored).min((bytes.len() as u64).saturating_mul(DEFLATE_MAX_RATIO));
    let decoder = flate2::read::MultiGzDecoder::new(bytes);
    match read_bounded(decoder, Vec::new(), hint, limit) {
        Ok(Some(plain)) => Ok(plain),
        Ok(None) => Err(StlErrorKind::TooLong {
            limit,
            decompressed: true,
        }),
        Err(e) => Err(StlErrorKind::Gzip(e)),
    }
}

/// The size of `file` when it is a regular file, and the most bytes to read
/// from it: a regular file is read to its size (the limit still bounds one
/// that reports no size, as those of `/proc` do, or grows while read);
/// anything else, of unknown size, to [`ReadOptions::max_bytes`].
pub(super) fn bounds(file: &File, options: ReadOptions) -> io::Result<(Option<u64>, u64)> {
    let meta = file.metadata()?;
    Ok(if meta.is_file() {
        (Some(meta.len()), meta.len().max(options.max_bytes))
    } else {
        (None, options.max_bytes)
    })
}

/// The rest of `reader` after `start`, at most `limit` bytes in all.
pub(super) fn read_rest(
    reader: impl Read,
    start: Vec<u8>,
    hint: u64,
    limit: u64,
) -> Result<Vec<u8>, StlErrorKind> {
    read_bounded(reader, start, hint, limit)?.ok_or(StlErrorKind::TooLong {
        limit,
        decompressed: false,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_buffer_never_grows_past_the_limit() {
        let limit = 1_000_000;
        assert!(
            read_bounded(io::repeat(7), Vec::new(), 0, limit)
                .unwrap()
                .is_none()
        );
        let exact = read_bounded(io::repeat(7).take(limit), Vec::new(), 0, limit)
            .unwrap()
            .unwrap();
        assert_eq!(exact.len() as u64, limit);
        assert!(exact.capacity() as u64 <= limit + 1, "{}", exact.capacity());
    }

    #[test]
    fn an_input_of_known_size_gets_a_buffer_of_that_size() {
        let data = vec![3u8; 300_000];
        let hint = data.len() as u64;
        let got = read_bounded(&data[..], Vec::new(), hint, u64::MAX)
            .unwrap()
            .unwrap();
        assert_eq!((got.len(), got.capacity()), (data.len(), data.len()));
        // With a start (the 84 bytes of a binary header already read).
        let got = read_bounded(&data[84..], data[..84].to_vec(), hint, hint)
            .unwrap()
            .unwrap();
        assert_eq!((got.len(), got.capacity()), (data.len(), data.len()));
    }

    #[test]
    fn a_start_is_kept_and_counted() {
        let got = read_bounded(&b"cd"[..], b"ab".to_vec(), 0, 4).unwrap().unwrap();
        assert_eq!(got, b"abcd");
        assert!(read_bounded(&b"cde"[..], b"ab".to_vec(), 0, 4).unwrap().is_none());
        assert_eq!(read_bounded(&b""[..], Vec::new(), 0, 0).unwrap().unwrap(), b"");
    }

    #[test]
    fn an_exact_binary_length_is_not_gzip_whatever_its_header() {
        let mut b = vec![0u8; 84 + 50];
        b[..2].copy_from_slice(&GZIP_MAGIC);
        b[80] = 1;
        assert!(!is_gzip(&b));
        b.push(0);
        assert!(is_gzip(&b));
    }
}
