//! The one way the subcommands load and save surfaces (through
//! [`Surface`]) and write other files (through
//! [`write_atomically`]), the one line a failure of the facade becomes, and
//! the removal of a save's temporary file on `SIGINT`/`SIGTERM`.
//!
//! An output named `-` is standard output. An input of unknown size (a
//! pipe, a device, standard input of the points) is read at most
//! `--max-bytes` ([`Limits`]).

use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use surface::core::output::{OutputError, write_atomically};
use surface::core::{StlErrorKind, StlFormat, WriteError};
use surface::{LoadOptions, Loaded, Surface, SurfaceError};

use crate::chain::one_line;
use crate::timings::Timings;

/// The option of every subcommand that reads: how much of an input of
/// unknown size it reads.
#[derive(Clone, Copy, Debug, clap::Args)]
pub(crate) struct Limits {
    /// Read at most BYTES (suffixes K, M, G, T: powers of 1024) from a pipe,
    /// a device or standard input, or out of a gzip file.
    #[arg(long, value_name = "BYTES", default_value = "8G", value_parser = parse_bytes)]
    pub(crate) max_bytes: u64,
}

/// The options of every subcommand that writes a surface, after its own:
/// the format of the output, JSON or a summary, the input's limit and the
/// timings line.
#[derive(Clone, Copy, Debug, clap::Args)]
pub(crate) struct Common {
    /// Write ASCII STL instead of binary.
    #[arg(long)]
    pub(crate) ascii: bool,
    /// Print one JSON object instead of a summary.
    #[arg(long)]
    pub(crate) json: bool,
    #[command(flatten)]
    pub(crate) limits: Limits,
    #[command(flatten)]
    pub(crate) timings: crate::timings::Arg,
}

/// `1000000`, `64K`, `512M`, `8G`, `1T` (powers of 1024, any case) as bytes.
fn parse_bytes(text: &str) -> Result<u64, String> {
    let bad = || format!("`{text}` is not a number of bytes such as 1000000, 512M or 8G");
    let (digits, shift) = match text.char_indices().last() {
        Some((at, c)) if c.is_ascii_alphabetic() => {
            let shift = match c.to_ascii_uppercase() {
                'K' => 10,
                'M' => 20,
                'G' => 30,
                'T' => 40,
                _ => return Err(bad()),
            };
            (&text[..at], shift)
        }
        _ => (text, 0),
    };
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return Err(bad());
    }
    let n: u64 = digits.parse().map_err(|_| bad())?;
    n.checked_mul(1 << shift)
        .ok_or_else(|| format!("`{text}` is more than {} bytes", u64::MAX))
}

/// Loads `path` as `options` say, read as `limits` allow, with what the
/// reading found.
pub(crate) fn load(path: &Path, options: &LoadOptions, limits: Limits) -> Result<Loaded, String> {
    Surface::load(path, &options.with_max_bytes(limits.max_bytes)).map_err(|e| line(path, &e))
}

/// Loads `path` strictly, welded exactly: the surface alone, the load's
/// stages added to `timings`.
pub(crate) fn load_surface(path: &Path, limits: Limits, timings: &mut Timings) -> Result<Surface, String> {
    let loaded = load(path, &LoadOptions::STRICT, limits)?;
    timings.add_load(&loaded.timings);
    Ok(loaded.surface)
}

/// What an input past `--max-bytes` says, `decompressed` when the limit was
/// met decompressing gzip.
pub(crate) fn too_long(limit: u64, decompressed: bool) -> String {
    let what = if decompressed {
        "the gzip stream decompresses"
    } else {
        "the input (of unknown size) goes on"
    };
    format!("{what} past the limit of {limit} bytes; raise it with --max-bytes BYTES")
}

/// Loads `path` as [`load_surface`] does, refusing a surface without facets
/// (what `distance` and `winding` measure points against).
pub(crate) fn load_queryable(path: &Path, limits: Limits, timings: &mut Timings) -> Result<Surface, String> {
    let surface = load_surface(path, limits, timings)?;
    if surface.facet_count() == 0 {
        return Err(format!(
            "{}: the surface has no facets: there is nothing to measure the points against",
            path.display()
        ));
    }
    Ok(surface)
}

/// Whether `output` names the file `input` is, by any path or link (so
/// that saving replaces the input). Checked before the save, which gives
/// the path a new file.
pub(crate) fn is_same_file(input: &Path, output: &Path) -> bool {
    if is_stdout(output) {
        return false;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (std::fs::metadata(input), std::fs::metadata(output)) {
            (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        matches!(
            (std::fs::canonicalize(input), std::fs::canonicalize(output)),
            (Ok(a), Ok(b)) if a == b
        )
    }
}

/// Says on stderr that the input `path` was replaced by the output.
pub(crate) fn note_replaced_input(path: &Path) {
    eprintln!(
        "surface: note: {} was both input and output; it was replaced only once the new file was complete",
        path.display()
    );
}

/// Leaves `surface` to the end of the process rather than dropping it:
/// the operating system takes a process's memory back at once, where
/// freeing a large surface's arrays one by one costs tens of milliseconds
/// at exit. Called by each subcommand once it has written its output.
pub(crate) fn leave_to_exit(surface: Surface) {
    std::mem::forget(surface);
}

/// Whether `path` names standard output (`-`).
pub(crate) fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Saves `surface` to `path` (atomically), or to standard output for `-`.
pub(crate) fn save(surface: &Surface, path: &Path, format: StlFormat) -> Result<(), String> {
    if is_stdout(path) {
        let mut out = BufWriter::with_capacity(1 << 16, io::stdout().lock());
        let saved = surface.save_to_writer(&mut out, format).and_then(|()| {
            out.flush().map_err(|source| {
                SurfaceError::Write(WriteError::Io {
                    path: PathBuf::new(),
                    source,
                })
            })
        });
        return saved.map_err(|e| format!("standard output: {}", one_line(&e)));
    }
    surface.save_into_file(path, format).map_err(|e| line(path, &e))
}

/// Writes `path` with what `write` puts out, atomically (see
/// [`write_atomically`]), or to standard output for `-`.
pub(crate) fn write_output(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), String> {
    if is_stdout(path) {
        let mut out = BufWriter::with_capacity(1 << 16, io::stdout().lock());
        return write(&mut out)
            .and_then(|()| out.flush())
            .map_err(|e| format!("standard output: cannot write: {e}"));
    }
    write_atomically(path, |w| write(w).map_err(|e| OutputError::new(path, e)))
        .map_err(|e: OutputError| one_line(&e))
}

/// From now on, `SIGINT` and `SIGTERM` remove the temporary file of any
/// save in progress, then end the process with status 128 + the signal's
/// number (130, 143). The library installs no handler itself.
pub(crate) fn remove_temporary_files_on_signals() {
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGINT, SIGTERM};
        let waiting = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]).and_then(|mut signals| {
            std::thread::Builder::new().name("signals".into()).spawn(move || {
                if let Some(signal) = signals.forever().next() {
                    surface::core::output::remove_temporary_files();
                    std::process::exit(128 + signal);
                }
            })
        });
        if let Err(e) = waiting {
            eprintln!("surface: warning: an interrupted save may leave a temporary file: {e}");
        }
    }
}

/// `e` as the line the command prints: its chain, each message once
/// ([`one_line`]), after `path` (the file it is about) unless the error
/// names its file itself.
pub(crate) fn line(path: &Path, e: &SurfaceError) -> String {
    if let SurfaceError::Read(read) = e {
        if let StlErrorKind::TooLong { limit, decompressed } = *read.kind() {
            let file = read.path().unwrap_or(path);
            return format!("{}: {}", file.display(), too_long(limit, decompressed));
        }
    }
    let names_its_file = match e {
        SurfaceError::Read(read) => read.path().is_some(),
        SurfaceError::Write(WriteError::Io { .. }) => true,
        _ => false,
    };
    if names_its_file {
        one_line(e)
    } else {
        format!("{}: {}", path.display(), one_line(e))
    }
}

#[cfg(test)]
mod tests {
    use surface::core::PoolError;
    use surface::core::ReadOptions;
    use surface::core::WeldOptions;

    use super::*;

    const DEFAULT: Limits = Limits {
        max_bytes: ReadOptions::DEFAULT_MAX_BYTES,
    };

    #[test]
    fn byte_counts_take_binary_suffixes() {
        assert_eq!(parse_bytes("1000000"), Ok(1_000_000));
        assert_eq!(parse_bytes("0"), Ok(0));
        assert_eq!(parse_bytes("64k"), Ok(64 << 10));
        assert_eq!(parse_bytes("512M"), Ok(512 << 20));
        assert_eq!(parse_bytes("8G"), Ok(ReadOptions::DEFAULT_MAX_BYTES));
        assert_eq!(parse_bytes("2T"), Ok(2 << 40));
        for bad in ["", "G", "1.5G", "-1", "8GB", "8X", " 8", "1e6"] {
            let err = parse_bytes(bad).unwrap_err();
            assert!(err.contains("not a number of bytes"), "{bad}: {err}");
        }
        assert!(parse_bytes("99999999999T").unwrap_err().contains("more than"));
    }

    #[test]
    fn an_error_naming_no_file_is_put_after_the_file() {
        let path = Path::new("part.stl");
        let err = SurfaceError::from(PoolError::BadTolerance(-1.0));
        assert_eq!(
            line(path, &err),
            "part.stl: weld tolerance -1 must be finite and non-negative"
        );
        let err = SurfaceError::from(WriteError::TooManyFacets { facets: 1 << 33 });
        assert_eq!(line(path, &err), format!("part.stl: {err}"));
    }

    #[test]
    fn a_failed_load_names_the_file_once() {
        let bunny = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/bunny.stl");
        let options = LoadOptions::STRICT.with_weld(WeldOptions::tolerance(f64::NAN));
        let line = load(&bunny, &options, DEFAULT).unwrap_err();
        assert_eq!(
            line,
            format!(
                "{}: weld tolerance NaN must be finite and non-negative",
                bunny.display()
            )
        );
        let missing = Path::new("/nonexistent-surface-dir/part.stl");
        let line = load_surface(
            missing,
            DEFAULT,
            &mut Timings::new("info", crate::timings::Arg { timings: false }),
        )
        .unwrap_err();
        assert_eq!(line.matches(missing.to_str().unwrap()).count(), 1, "{line}");
        assert!(
            line.starts_with("/nonexistent-surface-dir/part.stl: cannot read: "),
            "{line}"
        );
    }
}
