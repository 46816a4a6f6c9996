use std::io::Write;
use surface_testkit::Scratch;

use super::*;

fn put(bytes: &'static [u8]) -> impl FnOnce(&mut dyn Write) -> Result<(), OutputError> {
    |w| w.write_all(bytes).map_err(|e| OutputError::new("", e))
}

#[test]
fn names_are_unpredictable_and_beside_the_target() {
    let (a, b) = (
        temporary_name(Path::new("d/x.stl")),
        temporary_name(Path::new("d/x.stl")),
    );
    assert_ne!(a, b);
    assert_eq!(a.parent(), Some(Path::new("d")));
    let name = a.file_name().unwrap().to_str().unwrap();
    assert!(
        name.starts_with(&format!(".x.stl.{}.", std::process::id())),
        "{name}"
    );
    assert!(name.ends_with(".tmp"), "{name}");
}

#[cfg(unix)]
#[test]
fn a_planted_link_or_file_at_the_temporary_name_is_never_opened() {
    use std::os::unix::fs::symlink;
    let dir = Scratch::new("planted");
    let (victim, out) = (dir.path("victim"), dir.path("out.csv"));
    fs::write(&victim, b"precious").unwrap();
    // The first two names drawn are taken: a link to the victim, then a file.
    let (link, file) = (dir.path(".planted-link.tmp"), dir.path(".planted-file.tmp"));
    symlink(&victim, &link).unwrap();
    fs::write(&file, b"someone else's").unwrap();
    let mut drawn = vec![dir.path(".fresh.tmp"), file.clone(), link.clone()];
    let mut names = |_: &Path| drawn.pop().unwrap();
    write_with_names(&out, put(b"new"), &mut names).unwrap();
    assert_eq!(fs::read(&victim).unwrap(), b"precious");
    assert_eq!(fs::read(&file).unwrap(), b"someone else's");
    assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert_eq!(fs::read(&out).unwrap(), b"new");
    assert_eq!(
        dir.names(),
        [".planted-file.tmp", ".planted-link.tmp", "out.csv", "victim"]
    );
}

#[test]
fn no_free_name_is_an_error_naming_the_destination() {
    let dir = Scratch::new("taken");
    let taken = dir.path(".taken.tmp");
    fs::write(&taken, b"").unwrap();
    let out = dir.path("out.csv");
    let err = write_with_names(&out, put(b"new"), &mut |_| taken.clone()).unwrap_err();
    assert_eq!(err.path(), out);
    assert_eq!(err.io_error().kind(), io::ErrorKind::AlreadyExists);
    assert!(!out.exists());
}

#[cfg(unix)]
#[test]
fn an_existing_destination_keeps_its_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let dir = Scratch::new("mode");
    let out = dir.path("p.csv");
    fs::write(&out, b"old").unwrap();
    fs::set_permissions(&out, fs::Permissions::from_mode(0o600)).unwrap();
    let dir_path = dir.dir().to_path_buf();
    write_atomically(&out, |w| {
        // The temporary file is private from its creation.
        let tmp = fs::read_dir(&dir_path)
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| p.extension().is_some_and(|e| e == "tmp"))
            .unwrap();
        assert_eq!(fs::metadata(tmp).unwrap().permissions().mode() & 0o777, 0o600);
        w.write_all(b"new").map_err(|e| OutputError::new("", e))
    })
    .unwrap();
    assert_eq!(fs::read(&out).unwrap(), b"new");
    assert_eq!(fs::metadata(&out).unwrap().permissions().mode() & 0o7777, 0o600);
    // A read-only destination is replaced too, and stays read-only.
    fs::set_permissions(&out, fs::Permissions::from_mode(0o400)).unwrap();
    write_atomically(&out, put(b"again")).unwrap();
    assert_eq!(fs::read(&out).unwrap(), b"again");
    assert_eq!(fs::metadata(&out).unwrap().permissions().mode() & 0o7777, 0o400);
    // Set-user-ID is not inherited.
    fs::set_permissions(&out, fs::Permissions::from_mode(0o4750)).unwrap();
    write_atomically(&out, put(b"newer")).unwrap();
    assert_eq!(fs::metadata(&out).unwrap().permissions().mode() & 0o7777, 0o750);
    assert_eq!(dir.names(), ["p.csv"]);
}

#[cfg(unix)]
#[test]
fn a_linked_destination_is_written_through() {
    use std::os::unix::fs::symlink;
    let dir = Scratch::new("link");
    fs::create_dir(dir.path("real")).unwrap();
    let target = dir.path("real/target.csv");
    fs::write(&target, b"old").unwrap();
    // A chain: link -> hop (relative) -> real/target.csv.
    let (link, hop) = (dir.path("link.csv"), dir.path("hop.csv"));
    symlink("real/target.csv", &hop).unwrap();
    symlink(&hop, &link).unwrap();
    write_atomically(&link, put(b"new")).unwrap();
    assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert!(fs::symlink_metadata(&hop).unwrap().file_type().is_symlink());
    assert!(fs::symlink_metadata(&target).unwrap().file_type().is_file());
    assert_eq!(fs::read(&target).unwrap(), b"new");
    // The temporary file went in the target's folder and is gone.
    assert_eq!(dir.names(), ["hop.csv", "link.csv", "real"]);
    assert_eq!(fs::read_dir(dir.path("real")).unwrap().count(), 1);
    // A dangling link creates its target.
    let dangling = dir.path("dangling.csv");
    symlink("real/new.csv", &dangling).unwrap();
    write_atomically(&dangling, put(b"made")).unwrap();
    assert!(fs::symlink_metadata(&dangling).unwrap().file_type().is_symlink());
    assert_eq!(fs::read(dir.path("real/new.csv")).unwrap(), b"made");
}

#[cfg(unix)]
#[test]
fn a_fifo_is_written_into_not_replaced() {
    use std::io::Read;
    let dir = Scratch::new("fifo");
    let fifo = dir.path("pipe");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped: mkfifo is not available");
        return;
    }
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            File::open(&fifo).unwrap().read_to_end(&mut bytes).unwrap();
            bytes
        })
    };
    let big: &'static [u8] = vec![b'x'; 1 << 20].leak();
    write_atomically(&fifo, put(big)).unwrap();
    assert_eq!(reader.join().unwrap(), big);
    assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
    assert_eq!(dir.names(), ["pipe"]);
}

#[cfg(unix)]
use std::os::unix::fs::FileTypeExt;

#[cfg(unix)]
#[test]
fn dev_null_is_written_into_not_replaced_when_root() {
    use std::os::unix::fs::MetadataExt;
    let dir = Scratch::new("root");
    let probe = dir.path("probe");
    fs::write(&probe, b"").unwrap();
    if fs::metadata(&probe).unwrap().uid() != 0 {
        // Only root could replace /dev/null; for others the folder refuses.
        eprintln!("skipped: not running as root");
        return;
    }
    let null = Path::new("/dev/null");
    write_atomically(null, put(b"into the void")).unwrap();
    assert!(fs::metadata(null).unwrap().file_type().is_char_device());
    assert_eq!(fs::metadata(null).unwrap().len(), 0);
}

#[test]
fn a_folder_is_refused_before_writing() {
    let dir = Scratch::new("folder");
    let mut called = false;
    let err = write_atomically(dir.dir(), |_| {
        called = true;
        Ok::<(), OutputError>(())
    })
    .unwrap_err();
    assert!(!called);
    assert_eq!(err.path(), dir.dir());
    assert_eq!(err.to_string(), format!("{}: cannot write", dir.dir().display()));
}

#[test]
fn a_failure_midway_keeps_the_old_file_and_leaves_no_temporary() {
    let dir = Scratch::new("midway");
    let out = dir.path("keep.csv");
    fs::write(&out, b"old contents").unwrap();
    let err = write_atomically(&out, |w| {
        // Past the buffer, so that part of it reached the temporary file.
        w.write_all(&vec![b'y'; 3 << 20])
            .map_err(|e| OutputError::new("", e))?;
        Err(OutputError::new(&out, io::Error::other("gave up midway")))
    })
    .unwrap_err();
    assert_eq!(err.io_error().to_string(), "gave up midway");
    assert_eq!(fs::read(&out).unwrap(), b"old contents");
    assert_eq!(dir.names(), ["keep.csv"]);
    assert!(registry().live.iter().all(|p| !p.starts_with(dir.dir())));
}

#[test]
fn a_missing_folder_is_an_error_naming_the_destination() {
    let out = Path::new("/nonexistent-surface-dir/x.csv");
    let err = write_atomically(out, put(b"new")).unwrap_err();
    assert_eq!(err.path(), out);
    assert_eq!(err.io_error().kind(), io::ErrorKind::NotFound);
    assert!(!err.to_string().contains(".tmp"), "{err}");
}

#[test]
fn a_panic_while_writing_leaves_no_temporary_file() {
    let dir = Scratch::new("panic");
    let out = dir.path("keep.csv");
    fs::write(&out, b"old").unwrap();
    let caught = std::panic::catch_unwind(|| {
        let _: Result<(), OutputError> = write_atomically(&out, |w| {
            w.write_all(b"partial").map_err(|e| OutputError::new("", e))?;
            panic!("a bug in a writer");
        });
    });
    assert!(caught.is_err());
    assert_eq!(fs::read(&out).unwrap(), b"old");
    assert_eq!(dir.names(), ["keep.csv"]);
}
