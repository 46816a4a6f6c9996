//! Inputs of unknown size (a device, a FIFO, standard input) are read at
//! most `--max-bytes` and refused past it with the limit named; gzip files
//! are read transparently, and a gzip stream that does not decompress or
//! decompresses past the limit is refused saying gzip.

use std::io::Write;
use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

use flate2::write::GzEncoder;
use serde_json::Value;

mod common;
use common::{failure_line, surface, surface_fed};

/// A fresh, empty folder for one test.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("surface-cli-bounded-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut e = GzEncoder::new(Vec::new(), flate2::Compression::default());
    e.write_all(bytes).unwrap();
    e.finish().unwrap()
}

fn bunny() -> PathBuf {
    surface_testkit::fixture("bunny.stl")
}

#[cfg(unix)]
#[test]
fn dev_zero_is_refused_quickly_at_the_limit() {
    let start = Instant::now();
    let line = failure_line(&surface(&["info", "/dev/zero", "--max-bytes", "1000000"]));
    assert!(start.elapsed() < Duration::from_secs(10), "{:?}", start.elapsed());
    assert_eq!(
        line,
        "surface: /dev/zero: the input (of unknown size) goes on past the limit of 1000000 bytes; \
         raise it with --max-bytes BYTES"
    );
    // Every subcommand that reads a surface takes the option.
    for args in [
        &["convert", "/dev/zero", "-o", "out.stl", "--max-bytes", "64K"][..],
        &["smooth", "/dev/zero", "-o", "out.stl", "--max-bytes", "64K"],
        &["curvature", "/dev/zero", "-o", "out.csv", "--max-bytes", "64K"],
        &[
            "distance",
            "/dev/zero",
            "--points",
            "/dev/null",
            "--max-bytes",
            "64K",
        ],
        &[
            "winding",
            "/dev/zero",
            "--points",
            "/dev/null",
            "--max-bytes",
            "64K",
        ],
    ] {
        let line = failure_line(&surface(args));
        assert!(line.contains("past the limit of 65536 bytes"), "{args:?}: {line}");
    }
    assert!(!std::path::Path::new("out.stl").exists());
}

#[cfg(unix)]
#[test]
fn a_fifo_is_read_up_to_the_limit() {
    let dir = scratch("fifo");
    let fifo = dir.join("in.stl");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let feed = |bytes: Vec<u8>, endless: bool| {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut f = std::fs::OpenOptions::new().write(true).open(fifo).unwrap();
            // A broken pipe once the reader has gone ends the writing.
            while f.write_all(&bytes).is_ok() && endless {}
        })
    };
    // Endless: refused at the limit.
    let writer = feed(vec![b' '; 65536], true);
    let line = failure_line(&surface(&["info", fifo.to_str().unwrap(), "--max-bytes", "1M"]));
    assert!(
        line.starts_with(&format!("surface: {}: ", fifo.display()))
            && line.contains("past the limit of 1048576 bytes")
            && line.contains("--max-bytes"),
        "{line}"
    );
    writer.join().unwrap();
    // A whole file within the limit is read as the file itself.
    let writer = feed(std::fs::read(bunny()).unwrap(), false);
    let out = surface(&["info", fifo.to_str().unwrap(), "--json", "--max-bytes", "1M"]);
    writer.join().unwrap();
    assert!(out.status.success(), "{out:?}");
    let json: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["faces"], 3674);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_gzip_file_is_read_and_reported() {
    let dir = scratch("gzip");
    let gz = dir.join("bunny.stl.gz");
    std::fs::write(&gz, gzip(&std::fs::read(bunny()).unwrap())).unwrap();
    let info = |path: &PathBuf| {
        let out = surface(&["info", path.to_str().unwrap(), "--json"]);
        assert!(out.status.success(), "{out:?}");
        serde_json::from_slice::<Value>(&out.stdout).unwrap()
    };
    let (mut packed, mut plain) = (info(&gz), info(&bunny()));
    assert_eq!(
        (packed["compression"].as_str(), plain["compression"].as_str()),
        (Some("gzip"), Some("none"))
    );
    packed["compression"] = Value::Null;
    plain["compression"] = Value::Null;
    assert_eq!(packed, plain);
    let out = surface(&["info", gz.to_str().unwrap()]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("format      binary, gzip-compressed ("), "{text}");
    // Convert writes plain STL.
    let ascii = dir.join("bunny-ascii.stl");
    let out = surface(&["convert", gz.to_str().unwrap(), "-o", ascii.to_str().unwrap()]);
    assert!(out.status.success(), "{out:?}");
    assert!(std::fs::read(&ascii).unwrap().starts_with(b"solid "));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_broken_or_oversized_gzip_is_refused_saying_gzip() {
    let dir = scratch("bad-gzip");
    let packed = gzip(&std::fs::read(bunny()).unwrap());
    let truncated = dir.join("truncated.stl.gz");
    std::fs::write(&truncated, &packed[..packed.len() / 2]).unwrap();
    let line = failure_line(&surface(&["info", truncated.to_str().unwrap(), "--lenient"]));
    assert!(
        line.starts_with(&format!(
            "surface: {}: cannot decompress the gzip stream: ",
            truncated.display()
        )),
        "{line}"
    );
    assert!(!line.contains("declares"), "{line}");
    // A bomb: 32 MiB of zeros in a few kilobytes, with a limit of 1 MiB.
    let bomb = dir.join("bomb.stl.gz");
    std::fs::write(&bomb, gzip(&vec![0u8; 32 << 20])).unwrap();
    let line = failure_line(&surface(&["info", bomb.to_str().unwrap(), "--max-bytes", "1M"]));
    assert_eq!(
        line,
        format!(
            "surface: {}: the gzip stream decompresses past the limit of 1048576 bytes; \
             raise it with --max-bytes BYTES",
            bomb.display()
        )
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn points_from_standard_input_past_the_limit_are_refused() {
    let bunny = bunny();
    let mesh = bunny.to_str().unwrap();
    let many = "1 2 3\n".repeat(100_000);
    for command in ["distance", "winding"] {
        // The command stops reading at the limit: a broken pipe for the writer.
        let out = surface_fed(
            &[command, mesh, "--points", "-", "--max-bytes", "1000"],
            many.as_bytes(),
        );
        assert_eq!(
            failure_line(&out),
            "surface: standard input: the input (of unknown size) goes on past the limit of 1000 \
             bytes; raise it with --max-bytes BYTES",
            "{command}"
        );
    }
    // Within the limit, the points are read.
    let out = surface_fed(
        &["winding", mesh, "--points", "-", "--max-bytes", "1000"],
        b"0 3 0\n100 0 0\n",
    );
    assert!(out.status.success(), "{out:?}");
    assert_eq!(String::from_utf8(out.stdout).unwrap().lines().count(), 2);
}

#[test]
fn a_bad_byte_count_is_a_usage_error() {
    let out = surface(&["info", bunny().to_str().unwrap(), "--max-bytes", "lots"]);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains("invalid value 'lots' for '--max-bytes <BYTES>'")
            && stderr.contains("not a number of bytes such as 1000000, 512M or 8G"),
        "{stderr}"
    );
}
