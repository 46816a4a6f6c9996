//! `cargo xtask docs-check`: the commands the docs show work, and the docs
//! name every option the command has.
//!
//! 1. Every `surface …` line of a `sh` code block in `README.md` and
//!    `docs/*.md`, and every example of every subcommand's `--help`, runs
//!    on the fixtures and exits with status 0. The placeholder files they
//!    name (`part.stl`, `scan.stl`, `cells.txt`, …) are made in a scratch
//!    folder from `fixtures/`; `producer | …` reads a fixture.
//! 2. Every option of every subcommand's `--help` appears in `README.md` or
//!    in `docs/*.md`.
//! 3. Every test a doc names in its claim tables (a backticked `snake_case`
//!    name with two underscores or more, on a table row) is a function of
//!    the workspace's sources.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The subcommands whose help is read.
const SUBCOMMANDS: &[&str] = &[
    "info",
    "distance",
    "winding",
    "smooth",
    "curvature",
    "convert",
    "remesh",
    "decimate",
];
/// Options every subcommand has, which need no mention in the docs.
const UNIVERSAL: &[&str] = &["--help", "--version"];

pub(crate) fn docs_check(root: &Path) -> Result<(), String> {
    let binary = build_command(root)?;
    let docs = doc_files(root)?;
    let mut commands = Vec::new();
    for (name, text) in &docs {
        for line in shell_lines(text) {
            commands.push((name.clone(), line));
        }
    }
    let mut helps = Vec::new();
    for sub in SUBCOMMANDS {
        let help = run_capture(&binary, &[sub, "--help"])?;
        for example in help_examples(&help) {
            commands.push((format!("surface {sub} --help"), example));
        }
        helps.push((*sub, help));
    }
    let scratch = root.join("target/docs-check");
    let _ = fs::remove_dir_all(&scratch);
    // The fixtures as the docs name them (`fixtures/bunny.stl`), copied, so
    // that no command can change the committed ones.
    fs::create_dir_all(scratch.join("fixtures")).map_err(|e| format!("{}: {e}", scratch.display()))?;
    for name in ["bunny.stl", "bunny-noisy.stl"] {
        fs::copy(
            root.join("fixtures").join(name),
            scratch.join("fixtures").join(name),
        )
        .map_err(|e| format!("fixtures/{name}: {e}"))?;
    }
    let mut failures = Vec::new();
    for (source, command) in &commands {
        make_placeholders(root, &scratch, command)?;
        let out = Command::new("sh")
            .arg("-c")
            .arg(command.replace("producer |", "cat part.stl |"))
            .current_dir(&scratch)
            .env("PATH", path_with(binary.parent().expect("a folder")))
            .output()
            .map_err(|e| format!("sh: {e}"))?;
        if !out.status.success() {
            failures.push(format!(
                "{source}: `{command}` failed: {}",
                String::from_utf8_lossy(&out.stderr).trim()
            ));
        }
    }
    let all_docs: String = docs.iter().map(|(_, t)| t.as_str()).collect();
    for (sub, help) in &helps {
        for (flag, short) in help_flags(help) {
            let named =
                mentions(&all_docs, &flag) || short.is_some_and(|s| mentions(&all_docs, &format!(" {s}")));
            if !UNIVERSAL.contains(&flag.as_str()) && !named {
                failures.push(format!("`surface {sub} {flag}` is in --help but in no doc"));
            }
        }
    }
    let functions = function_names(root)?;
    let mut named = 0;
    for (name, text) in &docs {
        for test in claimed_tests(text, name.ends_with("guarantees.md")) {
            named += 1;
            if !functions.contains(&test) {
                failures.push(format!(
                    "{name}: names the test `{test}`, which no source file defines"
                ));
            }
        }
    }
    if failures.is_empty() {
        println!(
            "docs-check: {} commands ran, every option documented, {named} named tests exist",
            commands.len()
        );
        return Ok(());
    }
    for f in &failures {
        eprintln!("{f}");
    }
    Err(format!("docs-check: {} problem(s)", failures.len()))
}

/// The test names on the rows of a Markdown text's claim tables (under a
/// heading that speaks of tests, or anywhere with `every_table`): backticked
/// `snake_case` words with at least two underscores.
fn claimed_tests(text: &str, every_table: bool) -> Vec<String> {
    let mut names = Vec::new();
    let mut in_claims = every_table;
    for line in text.lines() {
        if let Some(heading) = line.strip_prefix('#') {
            in_claims = every_table || heading.to_lowercase().contains("test");
            continue;
        }
        if !in_claims || !line.trim_start().starts_with('|') {
            continue;
        }
        for (i, part) in line.split('`').enumerate() {
            let is_name = i % 2 == 1
                && part.matches('_').count() >= 2
                && part
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
            if is_name {
                names.push(part.to_string());
            }
        }
    }
    names
}

/// The names of every `fn` in the `.rs` files under `crates/` and `xtask/`.
fn function_names(root: &Path) -> Result<std::collections::BTreeSet<String>, String> {
    fn walk(dir: &Path, out: &mut std::collections::BTreeSet<String>) -> std::io::Result<()> {
        for entry in fs::read_dir(dir)? {
            let path = entry?.path();
            if path.is_dir() {
                if path.file_name().is_some_and(|n| n != "target") {
                    walk(&path, out)?;
                }
            } else if path.extension().is_some_and(|e| e == "rs") {
                let text = fs::read_to_string(&path)?;
                for rest in text.split("fn ").skip(1) {
                    let name: String = rest
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect();
                    out.insert(name);
                }
            }
        }
        Ok(())
    }
    let mut names = std::collections::BTreeSet::new();
    for dir in ["crates", "xtask"] {
        walk(&root.join(dir), &mut names).map_err(|e| format!("{dir}: {e}"))?;
    }
    Ok(names)
}

/// Builds the command and returns its path.
fn build_command(root: &Path) -> Result<PathBuf, String> {
    let status = Command::new(env!("CARGO"))
        .args(["build", "--quiet", "-p", "surface-cli"])
        .current_dir(root)
        .status()
        .map_err(|e| format!("cargo build: {e}"))?;
    if !status.success() {
        return Err("cargo build -p surface-cli failed".into());
    }
    Ok(root.join("target/debug/surface"))
}

/// `README.md` and every `docs/*.md`, by name, in name order.
fn doc_files(root: &Path) -> Result<Vec<(String, String)>, String> {
    let mut names = vec![root.join("README.md")];
    let mut docs: Vec<PathBuf> = fs::read_dir(root.join("docs"))
        .map_err(|e| format!("docs: {e}"))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    names.extend(docs);
    names
        .into_iter()
        .map(|p| {
            let text = fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))?;
            let name = p.strip_prefix(root).unwrap_or(&p).display().to_string();
            Ok((name, text))
        })
        .collect()
}

/// The `surface` command lines of the `sh` blocks of a Markdown text, their
/// trailing `# comments` cut.
fn shell_lines(text: &str) -> Vec<String> {
    let mut lines = Vec::new();
    let mut in_sh = false;
    for line in text.lines() {
        let t = line.trim();
        if t.starts_with("```") {
            in_sh = !in_sh && t == "```sh";
            continue;
        }
        if !in_sh {
            continue;
        }
        let command = t.split(" #").next().unwrap_or("").trim();
        let runs_surface = command.starts_with("surface ") || command.starts_with("producer | surface ");
        if runs_surface {
            lines.push(command.to_string());
        }
    }
    lines
}

/// The example lines of a subcommand's help (after `Examples:`).
fn help_examples(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| l.trim() != "Examples:")
        .skip(1)
        .map(str::trim)
        .take_while(|l| !l.is_empty())
        .filter(|l| l.starts_with("surface "))
        .map(str::to_string)
        .collect()
}

/// The options a help text lists, by long name, each with its short form
/// if it has one (`-o, --output <OUT>`).
fn help_flags(help: &str) -> Vec<(String, Option<String>)> {
    let mut flags = Vec::new();
    for line in help.lines() {
        let t = line.trim_start();
        let (short, long) = match t.strip_prefix('-').filter(|r| !r.starts_with('-')) {
            Some(r) => match r.split_once(", ") {
                Some((s, long)) => (Some(format!("-{s}")), long),
                None => continue,
            },
            None => (None, t),
        };
        if let Some(rest) = long.strip_prefix("--") {
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '-')
                .collect();
            if !name.is_empty() {
                flags.push((format!("--{name}"), short));
            }
        }
    }
    flags.sort();
    flags.dedup();
    flags
}

/// Whether `text` names `flag` as a whole word (`--beta`, not `--betamax`).
fn mentions(text: &str, flag: &str) -> bool {
    text.match_indices(flag).any(|(at, _)| {
        !text[at + flag.len()..]
            .chars()
            .next()
            .is_some_and(|c| c.is_alphanumeric() || c == '-')
    })
}

/// Makes the files a command names that do not exist yet: STL inputs from
/// the fixtures (noisy for scans), a gzip file, and points files.
fn make_placeholders(root: &Path, scratch: &Path, command: &str) -> Result<(), String> {
    let words: Vec<&str> = command.split_whitespace().collect();
    for (i, word) in words.iter().enumerate() {
        let after = i.checked_sub(1).map(|j| words[j]);
        let written = matches!(after, Some("-o" | "--output"));
        let path = scratch.join(word.trim_start_matches('<'));
        if written || word.contains('/') || path.exists() {
            continue;
        }
        let fixture = if word.contains("scan") || word.contains("noisy") {
            "bunny-noisy.stl"
        } else {
            "bunny.stl"
        };
        let made = if word.ends_with(".stl") {
            fs::copy(root.join("fixtures").join(fixture), &path).map(|_| ())
        } else if word.ends_with(".stl.gz") {
            gzip(&root.join("fixtures").join(fixture), &path)
        } else if word.ends_with(".txt") || word.ends_with(".xyz") {
            fs::write(&path, "0 0 0\n0.01, 0.1, 0.02\n# a comment\n1 1 1\n")
        } else {
            Ok(())
        };
        made.map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(())
}

/// `input` compressed with the system's `gzip` into `output`.
fn gzip(input: &Path, output: &Path) -> std::io::Result<()> {
    let out = Command::new("gzip").arg("-c").arg(input).output()?;
    if !out.status.success() {
        return Err(std::io::Error::other("gzip failed"));
    }
    fs::write(output, out.stdout)
}

/// `PATH` with `dir` first.
fn path_with(dir: &Path) -> String {
    let rest = std::env::var("PATH").unwrap_or_default();
    format!("{}:{rest}", dir.display())
}

/// The standard output of `binary args`.
fn run_capture(binary: &Path, args: &[&str]) -> Result<String, String> {
    let out = Command::new(binary)
        .args(args)
        .output()
        .map_err(|e| format!("{}: {e}", binary.display()))?;
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn surface_lines_of_sh_blocks_are_found_without_comments() {
        let md = "text\n```sh\nsurface info a.stl   # what\ncargo test\nproducer | surface info /dev/stdin\n```\n```\nsurface not-sh\n```\n";
        assert_eq!(
            shell_lines(md),
            ["surface info a.stl", "producer | surface info /dev/stdin"]
        );
    }

    #[test]
    fn help_examples_and_flags_are_read() {
        let help = "Usage: surface smooth [OPTIONS]\n\nOptions:\n  -o, --output <OUT>\n          Where\n      --fix-boundary\n          Keep\n  -h, --help\n\nExamples:\n  surface smooth a.stl -o b.stl\n  surface smooth c.stl -o d.stl --json\n";
        assert_eq!(
            help_examples(help),
            [
                "surface smooth a.stl -o b.stl",
                "surface smooth c.stl -o d.stl --json"
            ]
        );
        let flags: Vec<_> = help_flags(help);
        assert_eq!(
            flags,
            [
                ("--fix-boundary".to_string(), None),
                ("--help".to_string(), Some("-h".to_string())),
                ("--output".to_string(), Some("-o".to_string()))
            ]
        );
    }

    #[test]
    fn tests_named_on_table_rows_are_found() {
        let md = "## Claims and their tests\n| claim | `crates/x.rs` `a_test_name_here`, `snake_case` `SomeType::new` |\nnot a row `other_test_name_here`\n## Timings\n| `filter_smooth_taubin` |\n";
        assert_eq!(claimed_tests(md, false), ["a_test_name_here"]);
        assert_eq!(
            claimed_tests(md, true),
            ["a_test_name_here", "filter_smooth_taubin"]
        );
    }

    #[test]
    fn a_flag_is_mentioned_as_a_whole_word() {
        assert!(mentions("use `--beta 4`", "--beta"));
        assert!(!mentions("use `--betamax`", "--beta"));
        assert!(!mentions("use `--beta-x`", "--beta"));
    }
}
