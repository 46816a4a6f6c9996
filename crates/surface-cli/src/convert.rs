//! `surface convert IN -o OUT`: ASCII ↔ binary STL, facets kept bit for bit.

use std::path::PathBuf;

use surface::core::{Facet, ReadOptions, StlFormat, read_stl, write_stl};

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
    /// Where to write (replaced atomically).
    #[arg(short, long, value_name = "OUT")]
    output: PathBuf,
    /// The output encoding; by default the other one.
    #[arg(long, value_enum)]
    to: Option<FormatArg>,
    /// Read what can be read from a broken file.
    #[arg(long)]
    lenient: bool,
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    let options = if args.lenient {
        ReadOptions::LENIENT
    } else {
        ReadOptions::STRICT
    };
    let stl = read_stl(&args.input, options).map_err(|e| crate::chain::one_line(&e))?;
    for w in &stl.warnings {
        eprintln!("surface: warning: {}: {w}", args.input.display());
    }
    let format = match args.to {
        Some(FormatArg::Ascii) => StlFormat::Ascii,
        Some(FormatArg::Binary) => StlFormat::Binary,
        None if stl.format == StlFormat::Ascii => StlFormat::Binary,
        None => StlFormat::Ascii,
    };
    // The facets as stored (no welding): `f32 → f64 → f32` is exact.
    let name = stl
        .solids
        .iter()
        .map(|s| s.name.as_str())
        .collect::<Vec<_>>()
        .join(" ");
    let facets = stl
        .facets
        .iter()
        .map(|t| Facet::new(t[0].as_dvec3(), t[1].as_dvec3(), t[2].as_dvec3()));
    write_stl(&args.output, &name, facets.collect::<Vec<_>>(), format)
        .map_err(|e| crate::chain::one_line(&e))?;
    println!(
        "{} ({}) -> {} ({format}), {} facets",
        args.input.display(),
        stl.format,
        args.output.display(),
        stl.facets.len()
    );
    Ok(())
}
