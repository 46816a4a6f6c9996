//! The one way the project writes a file: [`write_atomically`].
//!
//! A regular destination (or one that does not exist yet) is never seen
//! partly written. The bytes go to a temporary file `.NAME.PID.RANDOM.tmp`
//! in the destination's folder, created exclusively (`O_EXCL`: an existing
//! file or symbolic link at that name is never opened; another name is
//! drawn instead) with the permissions of an existing destination (without
//! set-user-ID, set-group-ID and sticky bits), through a buffer; the file is
//! flushed, synced to disk, then renamed over the destination. On any error the
//! temporary file is removed and the destination is as it was.
//!
//! - A destination that is a symbolic link is written through: the link
//!   stays, the file it names (which need not exist yet) is replaced, and
//!   the temporary file goes in that file's folder.
//! - A destination that exists and is not a regular file or a folder (a
//!   character or block device such as `/dev/null`, a FIFO) is written
//!   directly, streamed into as it is, never replaced. Such a write is not
//!   atomic: what a reader took before an error stays taken. A socket cannot
//!   be opened and gives an [`OutputError`].
//! - A folder is refused with an [`OutputError`] before anything is written.
//!
//! # Interruption
//!
//! Every temporary file is registered, from its creation to its rename, in
//! a process-wide list; [`remove_temporary_files`] deletes those and makes
//! later saves fail rather than commit. This library installs no signal
//! handler, which would change the behaviour of the program that uses it: a
//! program that wants no temporary file left behind on `SIGINT` or
//! `SIGTERM` calls [`remove_temporary_files`] from its own handler (outside
//! the signal context, e.g. on a thread that waits for signals), then exits.
//! The `surface` command does so.

use std::fs::{self, File, OpenOptions};
use std::hash::{BuildHasher, RandomState};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// A file could not be written; the destination is as it was (unless it is
/// a device or FIFO, which is written directly).
#[derive(Debug, thiserror::Error)]
#[error("{}: cannot write", path.display())]
pub struct OutputError {
    path: PathBuf,
    #[source]
    source: io::Error,
}

impl OutputError {
    /// `source` while writing `path`, for a writing closure's own I/O errors.
    #[must_use]
    pub fn new(path: impl Into<PathBuf>, source: io::Error) -> Self {
        Self {
            path: path.into(),
            source,
        }
    }

    /// The destination, as the caller named it.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The reason, also the [`source`](std::error::Error::source).
    #[must_use]
    pub fn io_error(&self) -> &io::Error {
        &self.source
    }

    /// The destination and the reason.
    #[must_use]
    pub fn into_parts(self) -> (PathBuf, io::Error) {
        (self.path, self.source)
    }
}

/// Writes `path` with what `write` puts into the writer it is given, as the
/// [module docs](self) say: atomically for a regular file, directly for a
/// device or FIFO.
///
/// `write` should report its own I/O errors as an [`OutputError`] naming
/// `path` ([`OutputError::new`]) or in its own error type.
///
/// # Errors
/// `E` from `write`, or an [`OutputError`] (converted into `E`) naming
/// `path` when the file system refuses; the temporary file is then removed.
pub fn write_atomically<E, F>(path: impl AsRef<Path>, write: F) -> Result<(), E>
where
    F: FnOnce(&mut dyn Write) -> Result<(), E>,
    E: From<OutputError>,
{
    write_with_names(path.as_ref(), write, &mut temporary_name)
}

/// A file whose written bytes the kernel is asked to start sending to the
/// disk every [`WriteBehind::STRIDE`] bytes, so that the disk works while
/// the rest is encoded and the closing sync waits only for the tail (on
/// Linux; elsewhere a plain file). The sync alone makes the save durable.
struct WriteBehind {
    file: File,
    /// Bytes written so far.
    written: u64,
    /// Bytes already handed to the kernel's write-back.
    started: u64,
}

impl WriteBehind {
    const STRIDE: u64 = 8 << 20;

    fn new(file: File) -> Self {
        Self {
            file,
            written: 0,
            started: 0,
        }
    }

    /// Starts write-back of the bytes written since the last call (a hint:
    /// its failure is the sync's to report).
    fn start_write_back(&mut self) {
        #[cfg(target_os = "linux")]
        {
            use std::os::fd::AsRawFd;
            let (from, len) = (self.started, self.written - self.started);
            // SAFETY: a system call on a file descriptor this value owns, with
            // no memory passed; it neither reads nor writes the process's
            // memory.
            unsafe {
                libc::sync_file_range(
                    self.file.as_raw_fd(),
                    from as libc::off64_t,
                    len as libc::off64_t,
                    libc::SYNC_FILE_RANGE_WRITE,
                );
            }
        }
        self.started = self.written;
    }
}

impl Write for WriteBehind {
    fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
        let n = self.file.write(bytes)?;
        self.written += n as u64;
        if self.written - self.started >= Self::STRIDE {
            self.start_write_back();
        }
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.file.flush()
    }
}

/// [`write_atomically`] with the temporary names drawn from `names`.
fn write_with_names<E, F>(path: &Path, write: F, names: &mut dyn FnMut(&Path) -> PathBuf) -> Result<(), E>
where
    F: FnOnce(&mut dyn Write) -> Result<(), E>,
    E: From<OutputError>,
{
    let fail = |source| E::from(OutputError::new(path, source));
    // A link is followed: its target, which need not exist yet, is what
    // gets replaced.
    let target = link_target(path).map_err(fail)?;
    let existing = match fs::metadata(&target) {
        Ok(m) => Some(m),
        Err(e) if e.kind() == io::ErrorKind::NotFound => None,
        Err(e) => return Err(fail(e)),
    };
    match &existing {
        Some(m) if m.is_dir() => {
            return Err(fail(io::Error::new(io::ErrorKind::IsADirectory, "is a folder")));
        }
        Some(m) if !m.is_file() => return write_directly(path, &target, write),
        _ => {}
    }
    let mode = existing.as_ref().map(|m| plain(m.permissions()));
    let (tmp, file) = create_temporary(&target, mode.as_ref(), names).map_err(fail)?;
    // Removes the temporary file on every way out but a rename: an error,
    // and a panic in `write` too.
    let mut guard = Temporary(Some(tmp));
    let mut out = BufWriter::with_capacity(1 << 20, WriteBehind::new(file));
    write(&mut out)?;
    let file = out.into_inner().map_err(|e| fail(e.into_error()))?.file;
    file.sync_all().map_err(fail)?;
    if let Some(mode) = mode {
        // Exactly, whatever the umask; best effort: some file systems
        // refuse modes.
        let _ = file.set_permissions(mode);
    }
    drop(file);
    let tmp = guard.0.take().unwrap_or_default();
    let committed = commit(&tmp, &target);
    if committed.is_err() {
        guard.0 = Some(tmp);
    }
    committed.map_err(fail)
}

/// A registered temporary file, removed and unregistered when dropped
/// unless taken out.
struct Temporary(Option<PathBuf>);

impl Drop for Temporary {
    fn drop(&mut self) {
        if let Some(tmp) = self.0.take() {
            let _ = fs::remove_file(&tmp);
            unregister(&tmp);
        }
    }
}

/// Streams into a device or FIFO, opened without creating or truncating.
fn write_directly<E, F>(path: &Path, target: &Path, write: F) -> Result<(), E>
where
    F: FnOnce(&mut dyn Write) -> Result<(), E>,
    E: From<OutputError>,
{
    let fail = |source| E::from(OutputError::new(path, source));
    let file = OpenOptions::new().write(true).open(target).map_err(fail)?;
    let mut out = BufWriter::with_capacity(1 << 16, file);
    write(&mut out)?;
    // No sync: devices and pipes refuse it, and there is nothing to rename.
    out.flush().map_err(fail)
}

/// The temporary files between their creation and their rename.
struct Registry {
    live: Vec<PathBuf>,
    /// Set by [`remove_temporary_files`]: no new file, no rename.
    abandoned: bool,
}

static REGISTRY: Mutex<Registry> = Mutex::new(Registry {
    live: Vec::new(),
    abandoned: false,
});

fn registry() -> MutexGuard<'static, Registry> {
    // A panic while holding the lock leaves the list itself valid.
    REGISTRY.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// The error of a save begun or finished after [`remove_temporary_files`].
fn abandoned() -> io::Error {
    io::Error::new(
        io::ErrorKind::Interrupted,
        "saving was stopped (the program is exiting)",
    )
}

/// Removes every temporary file that a save of this process has created
/// and not yet renamed, and makes every save still running, or begun
/// later, fail with the destination untouched. Meant for a program's
/// `SIGINT`/`SIGTERM` handling just before it exits (see the
/// [module docs](self)); call it from a normal thread, not from inside a
/// signal handler (it takes a lock).
pub fn remove_temporary_files() {
    let mut registry = registry();
    registry.abandoned = true;
    for tmp in registry.live.drain(..) {
        let _ = fs::remove_file(tmp);
    }
}

fn unregister(tmp: &Path) {
    registry().live.retain(|p| p != tmp);
}

/// Renames `tmp` over `target` unless saving was abandoned meanwhile.
fn commit(tmp: &Path, target: &Path) -> io::Result<()> {
    let mut registry = registry();
    if registry.abandoned {
        return Err(abandoned());
    }
    fs::rename(tmp, target)?;
    registry.live.retain(|p| p != tmp);
    Ok(())
}

/// How many names are tried before giving up.
const ATTEMPTS: usize = 100;

/// A new file beside `target`, created exclusively, and registered; with
/// `mode` (less the umask) from the start when given, so that a private
/// destination's data is never readable by others on its way.
fn create_temporary(
    target: &Path,
    mode: Option<&fs::Permissions>,
    names: &mut dyn FnMut(&Path) -> PathBuf,
) -> io::Result<(PathBuf, File)> {
    let mut options = OpenOptions::new();
    options.write(true).create_new(true);
    #[cfg(unix)]
    if let Some(mode) = mode {
        use std::os::unix::fs::{OpenOptionsExt, PermissionsExt};
        options.mode(mode.mode());
    }
    #[cfg(not(unix))]
    let _ = mode;
    for _ in 0..ATTEMPTS {
        let tmp = names(target);
        // Registered before it exists, under the lock, so that an
        // interruption cannot fall between creation and registration.
        let mut registry = registry();
        if registry.abandoned {
            return Err(abandoned());
        }
        match options.open(&tmp) {
            Ok(file) => {
                registry.live.push(tmp.clone());
                return Ok((tmp, file));
            }
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {}
            Err(e) => return Err(e),
        }
    }
    Err(io::Error::new(
        io::ErrorKind::AlreadyExists,
        format!("no free temporary name after {ATTEMPTS} attempts"),
    ))
}

/// A fresh, unpredictable name beside `target`: `.NAME.PID.RANDOM.tmp`.
fn temporary_name(target: &Path) -> PathBuf {
    // Each `RandomState` is seeded afresh from the system's randomness.
    let random = RandomState::new().hash_one(std::process::id());
    let file = target
        .file_name()
        .map_or_else(|| "surface".into(), |f| f.to_string_lossy().into_owned());
    let name = format!(".{file}.{}.{random:016x}.tmp", std::process::id());
    match target.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(dir) => dir.join(name),
        None => PathBuf::from(name),
    }
}

/// The most links followed from one destination (as Linux's limit).
const MAX_LINKS: usize = 40;

/// `path` with its symbolic links followed, the last target not required
/// to exist (a dangling link is saved through, creating its target).
fn link_target(path: &Path) -> io::Result<PathBuf> {
    let mut at = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match fs::symlink_metadata(&at) {
            Ok(m) if m.file_type().is_symlink() => {
                let next = fs::read_link(&at)?;
                at = match at.parent() {
                    Some(dir) if next.is_relative() => dir.join(next),
                    _ => next,
                };
            }
            _ => return Ok(at),
        }
    }
    Err(io::Error::other(format!("more than {MAX_LINKS} symbolic links")))
}

/// `permissions` without set-user-ID, set-group-ID and sticky bits, which
/// the new file must not inherit from the one it replaces.
fn plain(permissions: fs::Permissions) -> fs::Permissions {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        fs::Permissions::from_mode(permissions.mode() & 0o777)
    }
    #[cfg(not(unix))]
    {
        permissions
    }
}

#[cfg(test)]
#[path = "output_tests.rs"]
mod tests;
