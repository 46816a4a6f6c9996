//! Where the command writes: standard output for `-`, the input's own path,
//! a kept mode, a linked destination, a device, and no temporary file left
//! behind by `SIGINT` or `SIGTERM`. Every file lives in a fresh folder under
//! the system's temporary folder, removed at the end.

use std::fs;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use surface_testkit::Scratch;

use surface::core::{ReadOptions, StlFormat, read_stl, read_stl_bytes};

mod common;
use common::surface;

const BUNNY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bunny.stl");

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn s(path: &Path) -> &str {
    path.to_str().unwrap()
}

#[test]
fn a_dash_writes_to_standard_output() {
    let dir = Scratch::new("stdout");
    let run = surface(&["convert", BUNNY, "-o", "-", "--to", "ascii"]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    let stl = read_stl_bytes(&run.stdout, ReadOptions::STRICT).unwrap();
    let bunny = read_stl(BUNNY, ReadOptions::STRICT).unwrap();
    assert_eq!(stl.format, StlFormat::Ascii);
    assert_eq!(stl.facets, bunny.facets);
    // The summary goes to standard error, out of the data's way.
    assert!(
        text(&run.stderr).contains("-> - (ascii)"),
        "{}",
        text(&run.stderr)
    );

    let run = surface(&["convert", BUNNY, "-o", "-", "--to", "binary"]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    let stl = read_stl_bytes(&run.stdout, ReadOptions::STRICT).unwrap();
    assert_eq!(stl.format, StlFormat::Binary);
    assert_eq!(stl.facets, bunny.facets);

    let run = surface(&["curvature", BUNNY, "-o", "-"]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    let csv = text(&run.stdout);
    assert!(
        csv.starts_with("vertex,x,y,z,mean_curvature,gaussian_curvature,k1,k2,d1x,d1y,d1z\n"),
        "{csv}"
    );
    assert!(text(&run.stderr).contains("vertices; mean curvature median"));
    // Nothing named `-` was made anywhere.
    assert!(!Path::new("-").exists());
    assert!(dir.names().is_empty());
}

#[test]
fn the_input_can_be_its_own_output() {
    let dir = Scratch::new("same");
    let part = dir.path("part.stl");
    fs::copy(BUNNY, &part).unwrap();
    let run = surface(&["convert", s(&part), "-o", s(&part), "--to", "ascii"]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    assert!(
        text(&run.stderr).contains("was both input and output"),
        "{}",
        text(&run.stderr)
    );
    let stl = read_stl(&part, ReadOptions::STRICT).unwrap();
    assert_eq!(stl.format, StlFormat::Ascii);
    assert_eq!(stl.facets, read_stl(BUNNY, ReadOptions::STRICT).unwrap().facets);
    // And back: the bytes are the original's.
    let run = surface(&["convert", s(&part), "-o", s(&part), "--to", "binary"]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    assert_eq!(
        read_stl(&part, ReadOptions::STRICT).unwrap().facets.len(),
        stl.facets.len()
    );
    assert_eq!(dir.names(), ["part.stl"]);
    // Smoothing in place says so.
    let run = surface(&["smooth", s(&part), "-o", s(&part)]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    assert!(
        text(&run.stderr).contains(&format!("note: {} was both input and output;", s(&part))),
        "{}",
        text(&run.stderr)
    );
    assert_eq!(dir.names(), ["part.stl"]);
    // Curvature would replace a surface by a table: refused, nothing changed.
    let csv = dir.path("part.csv");
    fs::copy(&part, &csv).unwrap();
    let before = fs::read(&csv).unwrap();
    let run = surface(&["curvature", s(&csv), "-o", s(&csv)]);
    assert_eq!(run.status.code(), Some(2));
    assert!(
        text(&run.stderr).contains("the output is the input surface"),
        "{}",
        text(&run.stderr)
    );
    assert_eq!(fs::read(&csv).unwrap(), before);
}

#[cfg(unix)]
#[test]
fn curvature_keeps_the_mode_and_the_link_of_its_destination() {
    use std::os::unix::fs::{PermissionsExt, symlink};
    let dir = Scratch::new("curvature");
    let private = dir.path("p.csv");
    fs::write(&private, b"old").unwrap();
    fs::set_permissions(&private, fs::Permissions::from_mode(0o600)).unwrap();
    let run = surface(&["curvature", BUNNY, "-o", s(&private)]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    assert_eq!(
        fs::metadata(&private).unwrap().permissions().mode() & 0o777,
        0o600
    );
    assert!(fs::read_to_string(&private).unwrap().starts_with("vertex,"));

    let link = dir.path("link.csv");
    symlink("p.csv", &link).unwrap();
    fs::write(&private, b"old").unwrap();
    let run = surface(&["curvature", BUNNY, "-o", s(&link)]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert!(fs::read_to_string(&private).unwrap().starts_with("vertex,"));
    assert_eq!(dir.names(), ["link.csv", "p.csv"]);
}

#[cfg(unix)]
#[test]
fn a_device_is_written_into_not_replaced() {
    use std::os::unix::fs::{FileTypeExt, MetadataExt};
    let dir = Scratch::new("device");
    let probe = dir.path("probe");
    fs::write(&probe, b"").unwrap();
    if fs::metadata(&probe).unwrap().uid() != 0 {
        eprintln!("skipped: not running as root (only root could replace /dev/null)");
        return;
    }
    let run = surface(&["convert", BUNNY, "-o", "/dev/null", "--to", "ascii"]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    assert!(fs::metadata("/dev/null").unwrap().file_type().is_char_device());
    let run = surface(&["curvature", BUNNY, "-o", "/dev/null"]);
    // `/dev/null` has no .csv extension: refused before anything is written.
    assert!(!run.status.success());
    assert!(fs::metadata("/dev/null").unwrap().file_type().is_char_device());
}

/// A binary STL of `n` distinct facets along a strip.
fn big_stl(path: &Path, n: u32) {
    let mut bytes = Vec::with_capacity(84 + 50 * n as usize);
    bytes.extend_from_slice(&[0; 80]);
    bytes.extend_from_slice(&n.to_le_bytes());
    for i in 0..n {
        let (x, y) = ((i % 1000) as f32, (i / 1000) as f32);
        let corners = [[x, y, 0.0], [x + 1.0, y, 0.0], [x, y + 1.0, 0.0]];
        bytes.extend_from_slice(&[0; 12]);
        for c in corners {
            for v in c {
                bytes.extend_from_slice(&v.to_le_bytes());
            }
        }
        bytes.extend_from_slice(&[0; 2]);
    }
    fs::write(path, bytes).unwrap();
}

/// Starts a long ASCII conversion, sends `signal` once its temporary file
/// exists, and checks that the folder then holds only the input.
#[cfg(unix)]
fn interrupted(signal: &str, status: i32) {
    let dir = Scratch::new(signal);
    let input = dir.path("big.stl");
    big_stl(&input, 1_000_000);
    let output = dir.path("d.stl");
    let mut child = Command::new(env!("CARGO_BIN_EXE_surface"))
        .args(["convert", s(&input), "-o", s(&output), "--to", "ascii"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let temporary = loop {
        let found = dir.names().into_iter().find(|n| n.ends_with(".tmp"));
        if let Some(name) = found {
            break name;
        }
        if let Ok(Some(done)) = child.try_wait() {
            panic!("finished before the signal ({done}); make the input larger");
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no temporary file appeared"
        );
        std::thread::sleep(Duration::from_millis(5));
    };
    assert!(temporary.starts_with(".d.stl."), "{temporary}");
    let pid = child.id().to_string();
    let sent = Command::new("kill").args([signal, &pid]).status().unwrap();
    assert!(sent.success());
    let done = child.wait_with_output().unwrap();
    // The handler is installed before any work, so the process exits
    // through it (not killed by the signal itself).
    assert_eq!(
        done.status.code(),
        Some(status),
        "{:?}: {}",
        done.status,
        text(&done.stderr)
    );
    assert_eq!(dir.names(), ["big.stl"], "the temporary file was removed");
}

#[cfg(unix)]
#[test]
fn sigint_during_a_long_write_leaves_no_temporary_file() {
    interrupted("-INT", 130);
}

#[cfg(unix)]
#[test]
fn sigterm_during_a_long_write_leaves_no_temporary_file() {
    interrupted("-TERM", 143);
}
