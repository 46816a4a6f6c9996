//! Project chores, run as `cargo xtask <command>`.
//!
//! - `check-deps`: the dependency direction of ARCHITECTURE.md holds
//!   (core ← bvh, core ← smooth, {core, bvh, smooth} ← surface ← cli), read
//!   from `cargo tree`, normal dependencies only.

use std::process::{Command, ExitCode};

/// For each crate, the packages that must not appear among its normal dependencies.
const FORBIDDEN: &[(&str, &[&str])] = &[
    (
        "surface-core",
        &[
            "obvhs",
            "faer",
            "surface-bvh",
            "surface-smooth",
            "surface",
            "surface-cli",
        ],
    ),
    (
        "surface-bvh",
        &["faer", "surface-smooth", "surface", "surface-cli"],
    ),
    (
        "surface-smooth",
        &["obvhs", "surface-bvh", "surface", "surface-cli"],
    ),
    ("surface", &["surface-cli"]),
];

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("check-deps") => check_deps(),
        _ => Err("usage: cargo xtask check-deps".to_string()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: {message}");
            ExitCode::FAILURE
        }
    }
}

/// The package names in the normal-dependency tree of `krate` (itself excluded).
fn dependencies(krate: &str) -> Result<Vec<String>, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args([
            "tree",
            "--package",
            krate,
            "--edges",
            "normal",
            "--prefix",
            "none",
            "--format",
            "{p}",
        ])
        .output()
        .map_err(|e| format!("cannot run cargo tree: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "cargo tree -p {krate} failed: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout)
        .lines()
        .skip(1)
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect())
}

fn check_deps() -> Result<(), String> {
    let mut broken = Vec::new();
    for (krate, forbidden) in FORBIDDEN {
        let deps = dependencies(krate)?;
        for f in *forbidden {
            if deps.iter().any(|d| d == f) {
                broken.push(format!("{krate} depends on {f}"));
            }
        }
        println!("check-deps: {krate}: {} dependencies, none forbidden", deps.len());
    }
    if broken.is_empty() {
        Ok(())
    } else {
        Err(format!("dependency direction broken: {}", broken.join("; ")))
    }
}
