//! `surface convert IN -o OUT`: ASCII ↔ binary STL, facets kept bit for bit.

use std::path::PathBuf;

use surface::LoadOptions;
use surface::core::StlFormat;

/// The output encodings.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub(crate) enum FormatArg {
    /// Text STL.
    Ascii,
    /// Binary STL.
    Binary,
}

/// Arguments of `surface convert`.
#[derive(clap::Args)]
pub(crate) struct Args {
    /// The STL file to convert.
    input: PathBuf,
    /// Where to write (replaced atomically); `-` for standard output.
    #[arg(short, long, value_name = "OUT")]
    output: PathBuf,
    /// The output encoding; by default the other one.
    #[arg(long, value_enum)]
    to: Option<FormatArg>,
    /// Read what can be read from a broken file.
    #[arg(long)]
    lenient: bool,
    #[command(flatten)]
    limits: crate::file::Limits,
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    let options = if args.lenient {
        LoadOptions::LENIENT
    } else {
        LoadOptions::STRICT
    };
    // Unwelded: every corner is written back as read, f32 -> f64 -> f32
    // being exact, down to the sign of a zero (which welding merges).
    let mut loaded = crate::file::load(&args.input, &options.without_weld(), args.limits)?;
    for w in &loaded.warnings {
        eprintln!("surface: warning: {}: {w}", args.input.display());
    }
    let format = match args.to {
        Some(FormatArg::Ascii) => StlFormat::Ascii,
        Some(FormatArg::Binary) => StlFormat::Binary,
        None if loaded.format == StlFormat::Ascii => StlFormat::Binary,
        None => StlFormat::Ascii,
    };
    let name = loaded
        .solids
        .iter()
        .map(|s| s.name.as_str())
        .collect::<Vec<_>>()
        .join(" ");
    loaded.surface.set_name(name);
    crate::file::save(&loaded.surface, &args.output, format)?;
    let summary = format!(
        "{} ({}) -> {} ({format}), {} facets",
        args.input.display(),
        loaded.format,
        args.output.display(),
        loaded.facets_read
    );
    // Standard output holds the surface when it is the destination.
    if crate::file::is_stdout(&args.output) {
        eprintln!("{summary}");
    } else {
        println!("{summary}");
    }
    Ok(())
}
