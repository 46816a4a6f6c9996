//! Bounded input and gzip: an input of unknown size is read up to
//! `ReadOptions::max_bytes` and no further, nothing is allocated for a facet
//! count beyond the records present, and gzip is read transparently with its
//! decompressed size bounded by the same limit.
//!
//! A counting allocator measures the most bytes alive at once during each
//! reading; the tests take one lock, so that no other test's allocations are
//! counted.

use std::alloc::{GlobalAlloc, Layout, System};
use std::io::{self, Read, Write};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};

use flate2::Compression as Level;
use flate2::write::GzEncoder;
use surface_core::{
    Compression, ReadOptions, ReadWarning, StlErrorKind, StlFile, StlFormat, read_stl, read_stl_bytes,
    read_stl_from, read_stl_with_compression,
};

struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grew(bytes: usize) {
    let now = LIVE.fetch_add(bytes, Ordering::SeqCst) + bytes;
    PEAK.fetch_max(now, Ordering::SeqCst);
}

// SAFETY: every call is passed to the system allocator unchanged; only
// counters are updated besides.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: `GlobalAlloc::alloc`'s contract, which the caller upholds, is passed on to `System` unchanged.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: `alloc_zeroed`'s contract, upheld by the caller, is passed on to `System` unchanged.
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` through this allocator with `layout` (the caller's contract).
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::SeqCst);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: `ptr` came from `System` through this allocator with `layout` (the caller's contract).
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            // Counted as if the old and the new block were alive at once.
            PEAK.fetch_max(LIVE.load(Ordering::SeqCst) + new_size, Ordering::SeqCst);
            LIVE.fetch_add(new_size, Ordering::SeqCst);
            LIVE.fetch_sub(layout.size(), Ordering::SeqCst);
        }
        p
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

static SERIAL: Mutex<()> = Mutex::new(());

fn serial() -> MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(PoisonError::into_inner)
}

/// What `f` returns and the most bytes it had allocated at once, beyond
/// those alive before.
fn peak_of<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let base = LIVE.load(Ordering::SeqCst);
    PEAK.store(base, Ordering::SeqCst);
    let out = f();
    (out, PEAK.load(Ordering::SeqCst) - base)
}

const MIB: usize = 1 << 20;

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut e = GzEncoder::new(Vec::new(), Level::default());
    e.write_all(bytes).unwrap();
    e.finish().unwrap()
}

fn bunny() -> Vec<u8> {
    std::fs::read(surface_testkit::fixture("bunny.stl")).unwrap()
}

/// A binary STL declaring `count` facets followed by `records` records of zeros.
fn binary(count: u32, records: usize) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&count.to_le_bytes());
    b.resize(84 + 50 * records, 0);
    b
}

/// A fresh, empty folder for one test.
fn scratch(test: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("surface-core-bounded-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn an_endless_reader_is_refused_at_the_limit_with_bounded_memory() {
    let _serial = serial();
    let limit = 4 * MIB as u64;
    let options = ReadOptions::STRICT.with_max_bytes(limit);
    let (result, peak) = peak_of(|| read_stl_from(io::repeat(0), options));
    let err = result.unwrap_err();
    assert!(
        matches!(err.kind(), StlErrorKind::TooLong { limit: l, decompressed: false } if *l == limit),
        "{err}"
    );
    assert!(err.to_string().contains("4194304 bytes"), "{err}");
    assert!(err.to_string().contains("with_max_bytes"), "{err}");
    // The buffer stops at limit + 1 bytes; while it last grew, the old block
    // is counted as alive too.
    assert!(
        peak <= 2 * limit as usize + 64 * 1024,
        "peak {peak} bytes for a limit of {limit}"
    );
}

#[test]
fn a_reader_of_exactly_the_limit_is_read_and_one_byte_more_is_not() {
    let _serial = serial();
    let bytes = bunny();
    let plain = read_stl_bytes(&bytes, ReadOptions::STRICT).unwrap();
    let exact = ReadOptions::STRICT.with_max_bytes(bytes.len() as u64);
    assert_eq!(read_stl_from(&bytes[..], exact).unwrap(), plain);
    let short = ReadOptions::STRICT.with_max_bytes(bytes.len() as u64 - 1);
    let err = read_stl_from(&bytes[..], short).unwrap_err();
    assert!(matches!(err.kind(), StlErrorKind::TooLong { .. }), "{err}");
}

#[test]
fn a_huge_declared_count_allocates_only_for_the_records_present() {
    let _serial = serial();
    // 4e9 facets declared (200 GB), three records present.
    let bytes = binary(4_000_000_000, 3);
    let (strict, peak) = peak_of(|| read_stl_from(&bytes[..], ReadOptions::STRICT));
    assert!(matches!(
        strict.unwrap_err().kind(),
        StlErrorKind::FacetCountMismatch {
            declared: 4_000_000_000,
            present: 3,
            ..
        }
    ),);
    assert!(peak < 128 * 1024, "{peak}");
    let (lenient, peak) = peak_of(|| read_stl_from(&bytes[..], ReadOptions::LENIENT).unwrap());
    assert_eq!(lenient.facets.len(), 3);
    assert!(lenient.facets.capacity() <= 3, "{}", lenient.facets.capacity());
    assert!(matches!(
        lenient.warnings[0],
        ReadWarning::FacetCountMismatch {
            present: 3,
            read: 3,
            ..
        }
    ));
    assert!(peak < 128 * 1024, "{peak}");
}

#[test]
fn a_regular_file_read_whole_is_allocated_at_its_size() {
    let _serial = serial();
    let dir = scratch("regular");
    // A mismatched count: the whole file is read into memory (lenient). Just
    // over 1 MiB, where a buffer grown by doubling would reach 2 MiB.
    let records = 21_100;
    let bytes = binary(records as u32 + 7, records);
    let path = dir.join("mismatched.stl");
    std::fs::write(&path, &bytes).unwrap();
    let (stl, peak) = peak_of(|| read_stl(&path, ReadOptions::LENIENT).unwrap());
    assert_eq!(stl.facets.len(), records);
    // The file's bytes and the facets, each reserved once at its size.
    let expected = bytes.len() + std::mem::size_of::<[surface_core::glam::Vec3; 3]>() * records;
    assert!(
        peak < expected + 64 * 1024,
        "peak {peak}, expected about {expected}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn gzip_is_read_as_the_plain_file() {
    let _serial = serial();
    let dir = scratch("gzip");
    let bytes = bunny();
    let plain = read_stl_bytes(&bytes, ReadOptions::STRICT).unwrap();
    let packed = gzip(&bytes);
    assert_eq!(read_stl_bytes(&packed, ReadOptions::STRICT).unwrap(), plain);
    assert_eq!(read_stl_from(&packed[..], ReadOptions::STRICT).unwrap(), plain);
    // Any name: the magic bytes decide.
    for name in ["bunny.stl.gz", "bunny.stl"] {
        let path = dir.join(name);
        std::fs::write(&path, &packed).unwrap();
        let (stl, compression) = read_stl_with_compression(&path, None, ReadOptions::STRICT).unwrap();
        assert_eq!((stl, compression), (plain.clone(), Compression::Gzip));
    }
    let (_, compression) =
        read_stl_with_compression(surface_testkit::fixture("bunny.stl"), None, ReadOptions::STRICT).unwrap();
    assert_eq!(compression, Compression::None);
    // ASCII, and an explicit format, behind gzip too.
    let text = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
    let path = dir.join("t.stl.gz");
    std::fs::write(&path, gzip(text.as_bytes())).unwrap();
    let (stl, _) = read_stl_with_compression(&path, None, ReadOptions::STRICT).unwrap();
    assert_eq!((stl.format, stl.facets.len()), (StlFormat::Ascii, 1));
    let (stl, _) = read_stl_with_compression(&path, Some(StlFormat::Ascii), ReadOptions::STRICT).unwrap();
    assert_eq!(stl.solids[0].name, "t");
    // Several members, as `cat a.gz b.gz` makes, are one stream.
    let mut two = gzip(&bytes[..1000]);
    two.extend(gzip(&bytes[1000..]));
    assert_eq!(read_stl_bytes(&two, ReadOptions::STRICT).unwrap(), plain);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_gzip_bomb_is_refused_at_the_limit_with_bounded_memory() {
    let _serial = serial();
    let mut e = GzEncoder::new(Vec::new(), Level::best());
    let zeros = vec![0u8; MIB];
    for _ in 0..64 {
        e.write_all(&zeros).unwrap();
    }
    let bomb = e.finish().unwrap();
    assert!(bomb.len() < 100_000, "{}", bomb.len());
    drop(zeros);
    let limit = MIB as u64;
    let options = ReadOptions::STRICT.with_max_bytes(limit);
    let (result, peak) = peak_of(|| read_stl_bytes(&bomb, options));
    let err = result.unwrap_err();
    assert!(
        matches!(err.kind(), StlErrorKind::TooLong { limit: l, decompressed: true } if *l == limit),
        "{err}"
    );
    let message = err.to_string();
    assert!(
        message.contains("gzip") && message.contains("1048576 bytes"),
        "{message}"
    );
    assert!(peak < 3 * MIB, "peak {peak}");
    // Through a reader of unknown size, the same.
    let err = read_stl_from(&bomb[..], options).unwrap_err();
    assert!(
        matches!(
            err.kind(),
            StlErrorKind::TooLong {
                decompressed: true,
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn a_corrupt_gzip_stream_is_a_gzip_error() {
    let _serial = serial();
    let packed = gzip(&bunny());
    let mut flipped = packed.clone();
    let middle = flipped.len() / 2;
    for b in &mut flipped[middle..middle + 64] {
        *b ^= 0x5a;
    }
    let truncated = &packed[..packed.len() / 2];
    let mut bad_crc = packed.clone();
    let crc = bad_crc.len() - 8;
    bad_crc[crc] ^= 1;
    let bad_header = [0x1f, 0x8b, 0x99, 0x00, 0x00];
    for (what, bytes) in [
        ("flipped", &flipped[..]),
        ("truncated", truncated),
        ("bad crc", &bad_crc[..]),
        ("bad header", &bad_header[..]),
    ] {
        let err = read_stl_bytes(bytes, ReadOptions::LENIENT).unwrap_err();
        assert!(matches!(err.kind(), StlErrorKind::Gzip(_)), "{what}: {err}");
        assert!(err.to_string().contains("gzip"), "{what}: {err}");
        assert!(!err.to_string().contains("declares"), "{what}: {err}");
        assert!(std::error::Error::source(&err).is_some(), "{what}");
    }
    // Gzip inside gzip is refused, not decompressed without end.
    let err = read_stl_bytes(&gzip(&packed), ReadOptions::STRICT).unwrap_err();
    assert!(matches!(err.kind(), StlErrorKind::Gzip(_)), "{err}");
}

#[test]
fn a_binary_file_whose_header_starts_like_gzip_is_binary() {
    let _serial = serial();
    let mut bytes = binary(2, 2);
    bytes[..2].copy_from_slice(&[0x1f, 0x8b]);
    let stl: StlFile = read_stl_bytes(&bytes, ReadOptions::STRICT).unwrap();
    assert_eq!((stl.format, stl.facets.len()), (StlFormat::Binary, 2));
}

#[cfg(unix)]
#[test]
fn a_fifo_and_a_device_are_bounded_by_the_limit() {
    let _serial = serial();
    let dir = scratch("fifo");
    let fifo = dir.join("in.stl");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let writer = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            // Writes until the reader closes its end (a broken pipe).
            let mut f = std::fs::OpenOptions::new().write(true).open(fifo).unwrap();
            let block = vec![b' '; 65536];
            while f.write_all(&block).is_ok() {}
        })
    };
    let options = ReadOptions::STRICT.with_max_bytes(2 * MIB as u64);
    let err = read_stl(&fifo, options).unwrap_err();
    assert!(
        matches!(
            err.kind(),
            StlErrorKind::TooLong {
                decompressed: false,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().starts_with(&fifo.display().to_string()), "{err}");
    writer.join().unwrap();
    // A header declaring 4e9 facets (200 GB) with three records behind it.
    let bytes = binary(4_000_000_000, 3);
    let writer = {
        let (fifo, bytes) = (fifo.clone(), bytes.clone());
        std::thread::spawn(move || {
            let mut f = std::fs::OpenOptions::new().write(true).open(fifo).unwrap();
            f.write_all(&bytes).unwrap();
        })
    };
    let (stl, peak) = peak_of(|| read_stl(&fifo, ReadOptions::LENIENT).unwrap());
    writer.join().unwrap();
    assert_eq!(stl.facets.len(), 3);
    assert!(stl.facets.capacity() <= 3, "{}", stl.facets.capacity());
    assert!(peak < MIB, "{peak}");
    let err = read_stl("/dev/zero", options).unwrap_err();
    assert!(matches!(err.kind(), StlErrorKind::TooLong { .. }), "{err}");
    let err = surface_core::read_stl_as("/dev/zero", StlFormat::Binary, options).unwrap_err();
    assert!(matches!(err.kind(), StlErrorKind::TooLong { .. }), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The bytes an endless reader yields are never all kept: a reader that
/// counts what was taken from it stops a little past the limit.
#[test]
fn an_endless_reader_is_not_read_much_past_the_limit() {
    let _serial = serial();
    struct Counted(u64);
    impl Read for Counted {
        fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
            buf.fill(b' ');
            self.0 += buf.len() as u64;
            Ok(buf.len())
        }
    }
    let mut reader = Counted(0);
    let limit = 100_000;
    let err = read_stl_from(&mut reader, ReadOptions::STRICT.with_max_bytes(limit)).unwrap_err();
    assert!(matches!(err.kind(), StlErrorKind::TooLong { .. }), "{err}");
    assert_eq!(reader.0, limit + 1);
}
