//! The `surface` command.
//!
//! Thin by design: argument parsing, printing and exit codes. All work is done
//! by the library crates. Every failure prints one line to stderr and exits
//! with status 2; `SIGINT` and `SIGTERM` remove the temporary file of a save
//! in progress and exit with 130 and 143.

mod chain;
mod convert;
mod curvature;
mod distance;
mod file;
mod info;
mod points;
mod progress;
mod reshape;
mod smooth;
mod timings;
mod winding;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Inspect and prepare triangle surfaces (STL) for solvers.
#[derive(Parser)]
#[command(name = "surface", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Read an STL file and print its topology and measures.
    #[command(
        after_help = "Examples:\n  surface info part.stl\n  surface info scan.stl --json\n  surface info cad.stl --weld-tolerance 1e-6 --lenient"
    )]
    Info(info::Args),
    /// Print the distance from each point to the surface, then the closest point and facet.
    #[command(
        after_help = "Output: one line per point, in input order: `distance x y z facet`, the distance (signed with --signed: negative inside), the closest point of the surface, and the 0-based index of the facet it lies on, in file order (for a lenient reading, among the facets kept).\n\nExamples:\n  surface distance part.stl --points points.txt\n  surface distance part.stl --points - --signed < cells.xyz\n  surface distance scan.stl --points q.txt --signed --sign-method winding --timings"
    )]
    Distance(distance::Args),
    /// Print the generalized winding number of each point (1 inside, 0 outside).
    #[command(
        after_help = "Output: one line per point, in input order: its winding number (about 1 inside a closed outward surface, 0 outside, fractional near holes; -1 inside an inward one).\n\nExamples:\n  surface winding part.stl --points points.txt\n  surface winding soup.stl --points q.txt --exact\n  surface winding scan.stl --points - --beta 4 --timings < q.xyz"
    )]
    Winding(winding::Args),
    /// Smooth a noisy surface (Taubin by default) and write the result.
    #[command(
        after_help = "Examples:\n  surface smooth scan.stl -o smooth.stl\n  surface smooth scan.stl -o out.stl --lambda 0.6 --mu -0.65 --iterations 10 --json\n  surface smooth part.stl -o out.stl --method implicit --tau 2 --feature-angle 40\n  surface smooth shell.stl -o out.stl --method explicit --lambda 0.25 --fix-boundary"
    )]
    Smooth(smooth::Args),
    /// Write per-vertex mean, Gaussian and principal curvatures as CSV, or as a coloured PLY.
    #[command(
        after_help = "Examples:\n  surface curvature scan.stl -o curvature.csv\n  surface curvature part.stl -o curvature.ply\n  surface curvature scan.stl -o - --mass barycentric"
    )]
    Curvature(curvature::Args),
    /// Convert between ASCII and binary STL, keeping what each can store.
    #[command(
        after_help = "What is kept:\n  binary -> binary: every 50-byte record as stored (normal, corners, attribute\n    bytes) and the 80-byte header; a clean file is copied byte for byte, a lenient\n    reading that dropped facets writes the kept records and the corrected count.\n  through ASCII: normals and corners bit for bit (shortest round-trip digits;\n    a non-finite normal as NaN, inf or -inf, a NaN losing its sign and payload),\n    and every solid with its name (ASCII -> ASCII).\n  ASCII cannot carry the 2 attribute bytes of a binary record (0 once back in\n    binary) nor the header bytes past its text up to the first NUL (the solid\n    name); a binary file written from ASCII has a header of the solid names.\n  --recompute-normals writes normals computed from the corners instead.\n\nExamples:\n  surface convert part.stl -o part-ascii.stl\n  surface convert export.stl -o clean.stl --to binary --lenient\n  surface convert scan.stl -o fixed.stl --to binary --recompute-normals"
    )]
    Convert(convert::Args),
    /// Remesh isotropically to a target edge length, keeping feature lines and corners.
    #[command(
        after_help = "The input must be manifold and consistently oriented (`surface info` tells); its feature lines (the boundary, and edges sharper than --feature-angle) are kept exactly, their corners fixed.\n\nExamples:\n  surface remesh scan.stl -o remeshed.stl\n  surface remesh part.stl -o out.stl --edge-length 0.5 --feature-angle 30 --json\n  surface remesh scan.stl -o out.stl --relative 1.5 --adaptive 0.25 2"
    )]
    Remesh(reshape::RemeshArgs),
    /// Decimate by quadric edge collapse to a facet count, a ratio or an error bound.
    #[command(
        after_help = "The input must be manifold and consistently oriented; the result stays so, with its boundary kept.\n\nExamples:\n  surface decimate scan.stl -o small.stl --ratio 0.1\n  surface decimate part.stl -o out.stl --target-facets 5000 --json\n  surface decimate scan.stl -o out.stl --max-error 0.001"
    )]
    Decimate(reshape::DecimateArgs),
}

/// See the workspace's `Cargo.toml` for why the command does not use the
/// system allocator.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    timings::mark_start();
    // Errors are reported as values; should a bug still panic, the user sees
    // one line rather than a backtrace.
    std::panic::set_hook(Box::new(|info| {
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(ToString::to_string)
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_default();
        eprintln!("surface: internal error: {msg}");
    }));
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage_error(&e),
    };
    file::remove_temporary_files_on_signals();
    let result = std::panic::catch_unwind(|| match cli.command {
        Command::Info(args) => info::run(&args),
        Command::Distance(args) => distance::run(&args),
        Command::Winding(args) => winding::run(&args),
        Command::Smooth(args) => smooth::run(&args),
        Command::Curvature(args) => curvature::run(&args),
        Command::Convert(args) => convert::run(&args),
        Command::Remesh(args) => reshape::run_remesh(&args),
        Command::Decimate(args) => reshape::run_decimate(&args),
    });
    match result {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(message)) => {
            eprintln!("surface: {message}");
            ExitCode::from(2)
        }
        Err(_) => ExitCode::from(2),
    }
}

/// Help and version are printed as clap prints them; a usage error becomes
/// one line (clap's message and its tip, if any) and status 2, as every
/// other failure.
fn usage_error(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    if matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        let _ = e.print();
        return if e.use_stderr() {
            ExitCode::from(2)
        } else {
            ExitCode::SUCCESS
        };
    }
    eprintln!("surface: {}", one_usage_line(&e.render().to_string()));
    ExitCode::from(2)
}

/// Clap's usage message as one line: its `error:` paragraph (the message
/// and any lines listing what is missing), then its tip.
fn one_usage_line(rendered: &str) -> String {
    let all: Vec<&str> = rendered.lines().map(str::trim).collect();
    let lines: Vec<&str> = all.iter().copied().filter(|l| !l.is_empty()).collect();
    let mut line = match all.iter().position(|l| l.starts_with("error: ")) {
        Some(at) => all[at..]
            .iter()
            .take_while(|l| !l.is_empty())
            .map(|l| l.strip_prefix("error: ").unwrap_or(l))
            .collect::<Vec<_>>()
            .join(" "),
        None => "bad arguments".to_string(),
    };
    if let Some(tip) = lines.iter().find_map(|l| l.strip_prefix("tip: ")) {
        line.push_str("; ");
        line.push_str(tip);
    }
    line.push_str(" (see --help)");
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_usage_message_becomes_one_line_with_its_tip() {
        let rendered = "error: unexpected argument '--lamda' found\n\n  tip: a similar argument exists: '--lambda'\n\nUsage: surface smooth [OPTIONS] --output <OUT> <INPUT>\n\nFor more information, try '--help'.\n";
        assert_eq!(
            one_usage_line(rendered),
            "unexpected argument '--lamda' found; a similar argument exists: '--lambda' (see --help)"
        );
        let missing = "error: the following required arguments were not provided:\n  --output <OUT>\n  <INPUT>\n\nUsage: surface smooth --output <OUT> <INPUT>\n";
        assert_eq!(
            one_usage_line(missing),
            "the following required arguments were not provided: --output <OUT> <INPUT> (see --help)"
        );
        let plain = "error: invalid value 'x' for '--tau <TAU>': invalid float literal\n\nFor more information, try '--help'.\n";
        assert_eq!(
            one_usage_line(plain),
            "invalid value 'x' for '--tau <TAU>': invalid float literal (see --help)"
        );
    }
}
