//! Running the `surface` command from the integration tests.

#![allow(dead_code, reason = "each test file uses some of these")]

use std::io::Write;
use std::process::{Command, Output, Stdio};

/// The one stderr line of a run that failed with status 2 and printed
/// nothing on standard output (both checked).
pub(crate) fn failure_line(out: &Output) -> String {
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    assert!(out.stdout.is_empty(), "{out:?}");
    let stderr = String::from_utf8(out.stderr.clone()).expect("UTF-8");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    stderr.trim_end().to_owned()
}

/// Runs `surface args`, standard input empty.
pub(crate) fn surface(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_surface"))
        .args(args)
        .stdin(Stdio::null())
        .output()
        .expect("runs")
}

/// Runs `surface args` with `input` on standard input, written from another
/// thread so that a large input cannot block on a full pipe. A command that
/// stops reading (it refused its arguments, or met its `--max-bytes`) makes
/// the write fail with a broken pipe, which is not the test's concern.
pub(crate) fn surface_fed(args: &[&str], input: &[u8]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_surface"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    let mut stdin = child.stdin.take().expect("stdin");
    let input = input.to_vec();
    let writer = std::thread::spawn(move || {
        if let Err(e) = stdin.write_all(&input) {
            assert_eq!(e.kind(), std::io::ErrorKind::BrokenPipe, "{e}");
        }
    });
    let out = child.wait_with_output().expect("runs");
    writer.join().expect("the writer does not panic");
    out
}
