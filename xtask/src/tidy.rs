//! `cargo xtask tidy`: rules of the code base that the compiler and clippy
//! do not check, each with its reason in ARCHITECTURE.md ("Conventions").
//!
//! 1. Every `unsafe` block and `unsafe impl` has a `// SAFETY:` comment, on
//!    its line or in the comment lines right above it, that names what it
//!    relies on. A bare "as above" or "the caller's promise" does not count:
//!    the comment must say which invariant holds, or point at the `# Safety`
//!    section or the `validate()` check it relies on.
//! 2. Every `unsafe fn` has a `# Safety` section in its doc comment.
//! 3. No source file passes 700 lines unless `xtask/long-files.txt` gives a
//!    reason, and that list names no file that is short again.
//! 4. No doc comment (`///`, `//!`) carries a timing or a speed-up: figures
//!    drift with machines and belong in `docs/benchmarks.md`.

use std::fs;
use std::path::{Path, PathBuf};

/// The line count past which a file needs a listed reason.
const MAX_LINES: usize = 700;
/// The list of long files and their reasons, relative to the workspace.
const LONG_FILES: &str = "xtask/long-files.txt";
/// The folders whose `.rs` files are checked.
const ROOTS: &[&str] = &["crates", "xtask", "fuzz/fuzz_targets"];
/// SAFETY comments that say nothing on their own.
const VAGUE: &[&str] = &[
    "as above",
    "see above",
    "same as above",
    "the caller's promise",
    "the caller promises",
    "caller's promise",
    "the caller guarantees it",
    "trust me",
    "this is safe",
    "safe",
];
/// The fewest words a SAFETY comment takes to name an invariant.
const MIN_SAFETY_WORDS: usize = 5;

/// One broken rule: where, and what.
#[derive(Debug, PartialEq, Eq)]
pub(crate) struct Finding {
    pub(crate) file: String,
    pub(crate) line: usize,
    pub(crate) message: String,
}

/// Runs every rule over the workspace at `root`.
pub(crate) fn tidy(root: &Path) -> Result<(), String> {
    let mut files = Vec::new();
    for dir in ROOTS {
        collect(&root.join(dir), &mut files).map_err(|e| format!("{dir}: {e}"))?;
    }
    files.sort();
    let listed = fs::read_to_string(root.join(LONG_FILES)).map_err(|e| format!("{LONG_FILES}: {e}"))?;
    let long = long_file_reasons(&listed)?;
    let mut findings = Vec::new();
    for path in &files {
        let text = fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let name = path
            .strip_prefix(root)
            .unwrap_or(path)
            .to_string_lossy()
            .replace('\\', "/");
        findings.extend(check_file(&name, &text, long.iter().any(|(f, _)| *f == name)));
    }
    for (file, _) in &long {
        let lines = fs::read_to_string(root.join(file)).map_or(0, |t| t.lines().count());
        if lines <= MAX_LINES {
            findings.push(Finding {
                file: LONG_FILES.to_string(),
                line: 0,
                message: format!("{file} has {lines} lines: no longer long, remove it from the list"),
            });
        }
    }
    if findings.is_empty() {
        println!("tidy: {} files, no finding", files.len());
        return Ok(());
    }
    for f in &findings {
        eprintln!("{}:{}: {}", f.file, f.line, f.message);
    }
    Err(format!("tidy: {} finding(s)", findings.len()))
}

/// Every `.rs` file under `dir`, skipping build output.
fn collect(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    for entry in fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n == "target") {
                continue;
            }
            collect(&path, out)?;
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
    Ok(())
}

/// `path: reason` lines (blank lines and `#` comments skipped).
fn long_file_reasons(text: &str) -> Result<Vec<(String, String)>, String> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        match line.split_once(':') {
            Some((file, reason)) if !reason.trim().is_empty() => {
                out.push((file.trim().to_string(), reason.trim().to_string()));
            }
            _ => return Err(format!("{LONG_FILES}:{}: expected `path: reason`", i + 1)),
        }
    }
    Ok(out)
}

/// The code of a line, without a trailing `//` comment and string contents
/// (a rough cut, enough for the keywords looked for).
fn code_of(line: &str) -> String {
    let mut code = String::new();
    let mut in_string = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' => in_string = !in_string,
            '\\' if in_string => {
                chars.next();
            }
            '/' if !in_string && chars.peek() == Some(&'/') => break,
            _ if in_string => {}
            _ => code.push(c),
        }
    }
    code
}

/// The words of `code` (identifier characters).
fn words(code: &str) -> Vec<&str> {
    code.split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .filter(|w| !w.is_empty())
        .collect()
}

/// The rules for one file, `long_ok` when it is listed as long.
pub(crate) fn check_file(name: &str, text: &str, long_ok: bool) -> Vec<Finding> {
    let lines: Vec<&str> = text.lines().collect();
    let mut findings = Vec::new();
    let mut found = |line: usize, message: String| {
        findings.push(Finding {
            file: name.to_string(),
            line,
            message,
        });
    };
    if lines.len() > MAX_LINES && !long_ok {
        found(
            lines.len(),
            format!(
                "{} lines, more than {MAX_LINES}: split it, or give a reason in {LONG_FILES}",
                lines.len()
            ),
        );
    }
    // Brace depth, and the depth outside the `unsafe impl` being read: the
    // `unsafe fn`s of an unsafe trait's impl are documented by the trait.
    let (mut depth, mut unsafe_impl) = (0usize, None::<usize>);
    for (i, line) in lines.iter().enumerate() {
        let code = code_of(line);
        let w = words(&code);
        if w.windows(2).any(|p| p == ["unsafe", "impl"]) {
            unsafe_impl = Some(depth);
        }
        let in_unsafe_impl = unsafe_impl.is_some_and(|d| depth > d);
        for (k, word) in w.iter().enumerate() {
            if *word != "unsafe" {
                continue;
            }
            let next = w.get(k + 1).copied();
            if next == Some("fn")
                || (next == Some("extern") && w.get(k + 3..).is_some_and(|r| r.contains(&"fn")))
            {
                if !in_unsafe_impl && !has_safety_section(&lines, i) {
                    found(
                        i + 1,
                        "an `unsafe fn` without a `# Safety` section in its docs".into(),
                    );
                }
            } else if (next == Some("impl") || code.contains("unsafe {") || next.is_none())
                && let Err(why) = safety_comment(&lines, i)
            {
                found(i + 1, why);
            }
        }
        for c in code.chars() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth = depth.saturating_sub(1);
                    if unsafe_impl.is_some_and(|d| depth <= d) {
                        unsafe_impl = None;
                    }
                }
                _ => {}
            }
        }
        if let Some(figure) = doc_text(line).and_then(timing_in) {
            found(
                i + 1,
                format!("a timing in rustdoc (`{figure}`): figures belong in docs/benchmarks.md"),
            );
        }
    }
    findings
}

/// The text of a doc-comment line, if it is one.
fn doc_text(line: &str) -> Option<&str> {
    let t = line.trim_start();
    t.strip_prefix("///").or_else(|| t.strip_prefix("//!"))
}

/// Whether the doc comment above line `at` (past attributes) has `# Safety`.
fn has_safety_section(lines: &[&str], at: usize) -> bool {
    lines[..at]
        .iter()
        .rev()
        .map(|l| l.trim_start())
        .take_while(|l| l.starts_with("///") || l.starts_with("#[") || l.starts_with("//"))
        .any(|l| l.starts_with("///") && l.trim_start_matches('/').trim() == "# Safety")
}

/// The SAFETY comment of the unsafe code on line `at`, judged.
fn safety_comment(lines: &[&str], at: usize) -> Result<(), String> {
    // The comment on the line itself, else the comment lines right above
    // (attributes may stand between).
    let own = lines[at].split_once("// SAFETY:").map(|(_, t)| t.to_string());
    let text = own.or_else(|| {
        let above: Vec<&str> = lines[..at]
            .iter()
            .rev()
            .map(|l| l.trim_start())
            .take_while(|l| (l.starts_with("//") && !l.starts_with("///")) || l.starts_with("#["))
            .filter(|l| l.starts_with("//"))
            .collect();
        let block: Vec<&str> = above
            .into_iter()
            .rev()
            .map(|l| l.trim_start_matches('/').trim())
            .collect();
        let start = block.iter().position(|l| l.starts_with("SAFETY:"))?;
        let joined = block[start..].join(" ");
        Some(joined.trim_start_matches("SAFETY:").to_string())
    });
    let Some(text) = text else {
        return Err("unsafe code without a `// SAFETY:` comment right above it".into());
    };
    let plain = text.trim().trim_end_matches('.').to_lowercase();
    if VAGUE.contains(&plain.as_str()) || words(&plain).len() < MIN_SAFETY_WORDS {
        return Err(format!(
            "the SAFETY comment `{}` names no invariant: say what holds, or point at the `# Safety` section or `validate()` it relies on",
            text.trim()
        ));
    }
    Ok(())
}

/// The first timing or speed-up figure in `doc`: a number followed by a
/// unit of time or throughput (nanoseconds to seconds, bytes or items per
/// second), or by `×` or `x` and "faster" or "slower". A bare `×` is a
/// factor or a shape, not a timing.
fn timing_in(doc: &str) -> Option<String> {
    const UNITS: &[&str] = &[
        "ns", "µs", "us", "ms", "seconds", "GB/s", "MB/s", "M/s", "faster", "slower",
    ];
    let chars: Vec<char> = doc.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        if !chars[i].is_ascii_digit() || (i > 0 && (chars[i - 1].is_alphanumeric() || chars[i - 1] == '_')) {
            i += 1;
            continue;
        }
        let start = i;
        while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
            i += 1;
        }
        let number: String = chars[start..i].iter().collect();
        let decimal = number.contains('.');
        // A speed-up: `7×` or `7x`, then "faster" or "slower".
        let rest: String = chars[i..].iter().collect();
        let after = rest.trim_start();
        let after = after
            .strip_prefix('×')
            .or_else(|| after.strip_prefix('x'))
            .map_or(after, str::trim_start);
        for unit in UNITS {
            if let Some(tail) = after.strip_prefix(unit)
                && !tail.starts_with(|c: char| c.is_alphanumeric())
            {
                return Some(format!("{number} {unit}"));
            }
        }
        if decimal
            && (after.starts_with("s ") || after == "s" || after.starts_with("s,") || after.starts_with("s)"))
        {
            return Some(format!("{number} s"));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn messages(text: &str) -> Vec<String> {
        check_file("x.rs", text, false)
            .into_iter()
            .map(|f| f.message)
            .collect()
    }

    #[test]
    fn an_unsafe_block_needs_a_safety_comment_that_names_something() {
        assert_eq!(messages("fn f() { unsafe { g() } }").len(), 1);
        assert_eq!(messages("// SAFETY: as above.\nlet x = unsafe { g() };").len(), 1);
        assert_eq!(
            messages("// SAFETY: the caller's promise\nunsafe { g() }").len(),
            1
        );
        assert!(
            messages("// SAFETY: `i < len`, checked by `validate()` at build.\nunsafe { g() }").is_empty()
        );
        assert!(
            messages("let x = unsafe { g(i) }; // SAFETY: i is below the length checked above").is_empty()
        );
        // A comment several lines long, with an attribute between.
        let long = "// SAFETY: every index of `order` is below `n`\n// (see `Order::validate`).\n#[allow(clippy::x)]\nunsafe impl Send for W {}";
        assert!(messages(long).is_empty());
        // Words in strings and comments are not code.
        assert!(messages("let s = \"unsafe { }\"; // unsafe { }").is_empty());
    }

    #[test]
    fn an_unsafe_fn_needs_a_safety_section() {
        assert_eq!(messages("/// Does it.\nunsafe fn f() {}").len(), 1);
        assert!(
            messages("/// Does it.\n///\n/// # Safety\n/// `p` is valid.\n#[inline]\nunsafe fn f() {}")
                .is_empty()
        );
        // The methods of an unsafe trait's impl are documented by the trait.
        let alloc = "// SAFETY: each call goes to the system allocator unchanged.\nunsafe impl GlobalAlloc for A {\n    unsafe fn alloc(&self) {}\n}\nunsafe fn g() {}";
        assert_eq!(messages(alloc).len(), 1, "only `g` lacks a section");
    }

    #[test]
    fn long_files_need_a_listed_reason() {
        let text = "fn f() {}\n".repeat(MAX_LINES + 1);
        assert_eq!(messages(&text).len(), 1);
        assert!(check_file("x.rs", &text, true).is_empty());
        assert!(messages(&"fn f() {}\n".repeat(MAX_LINES)).is_empty());
        assert!(long_file_reasons("# list\na.rs: tables\n\n").is_ok());
        assert!(long_file_reasons("a.rs\n").is_err());
    }

    #[test]
    fn rustdoc_timings_are_found_and_shapes_are_not() {
        for doc in [
            "/// 1.25 → 0.77 ms at ico8",
            "/// they cost 0.5 ms",
            "//! about 12 µs per query",
            "/// 7× faster than before",
            "/// 3x slower",
            "/// took 1.5 s on the VM",
            "/// 2.5x faster",
            "/// reads at 3 GB/s",
        ] {
            assert_eq!(messages(doc).len(), 1, "{doc}");
        }
        for doc in [
            "/// a 3×3 matrix",
            "/// in the box enlarged 1.2×",
            "/// weighs 1× or 3× against 2×",
            "/// 10 applications in 5 steps",
            "/// vertices 0..n (ms is a name here)",
            "/// f64 values, u32 indices, 2 sides",
            "/// at 1e-12 relative",
        ] {
            assert!(messages(doc).is_empty(), "{doc}");
        }
        // Ordinary comments may keep figures.
        assert!(messages("// 0.5 ms at ico8").is_empty());
    }
}
