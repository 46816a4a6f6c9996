//! `surface convert IN -o OUT`: ASCII ↔ binary STL through
//! [`surface::convert_file`], keeping what the file stores as far as the
//! target encoding can hold it (see the command's help).

use std::io::{self, BufWriter, Write};
use std::path::PathBuf;

use surface::core::{StlFormat, WriteError};
use surface::{ConvertOptions, Normals, SurfaceError};

use crate::chain::one_line;
use crate::timings::{Stage, Timings};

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
    /// Write normals computed from the corners instead of the stored ones.
    #[arg(long)]
    recompute_normals: bool,
    #[command(flatten)]
    timings: crate::timings::Arg,
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    let mut timings = Timings::new("convert", args.timings);
    let mut options = if args.lenient {
        ConvertOptions::LENIENT
    } else {
        ConvertOptions::STRICT
    };
    if let Some(to) = args.to {
        options = options.with_output_format(match to {
            FormatArg::Ascii => StlFormat::Ascii,
            FormatArg::Binary => StlFormat::Binary,
        });
    }
    if args.recompute_normals {
        options = options.with_normals(Normals::Recomputed);
    }
    options.read = options.read.with_max_bytes(args.limits.max_bytes);
    let stdout = crate::file::is_stdout(&args.output);
    let replacing = crate::file::is_same_file(&args.input, &args.output);
    let converted = if stdout {
        let mut out = BufWriter::with_capacity(1 << 16, io::stdout().lock());
        surface::convert_file_to(&args.input, &mut out, &options)
            .and_then(|converted| {
                out.flush().map_err(|source| {
                    SurfaceError::Write(WriteError::Io {
                        path: PathBuf::new(),
                        source,
                    })
                })?;
                Ok(converted)
            })
            .map_err(|e| match e {
                SurfaceError::Read(_) => crate::file::line(&args.input, &e),
                _ => format!("standard output: {}", one_line(&e)),
            })?
    } else {
        surface::convert_file(&args.input, &args.output, &options).map_err(|e| match e {
            SurfaceError::Read(_) => crate::file::line(&args.input, &e),
            _ => crate::file::line(&args.output, &e),
        })?
    };
    timings.add(Stage::Read, converted.read_time);
    timings.add(Stage::Write, converted.write_time);
    timings.note("facets", converted.facets);
    for w in &converted.warnings {
        eprintln!("surface: warning: {}: {w}", args.input.display());
    }
    let summary = format!(
        "{} ({}) -> {} ({}), {} facets",
        args.input.display(),
        converted.input_format,
        args.output.display(),
        converted.output_format,
        converted.facets
    );
    // Standard output holds the surface when it is the destination.
    if stdout {
        eprintln!("{summary}");
    } else {
        println!("{summary}");
    }
    if replacing {
        crate::file::note_replaced_input(&args.output);
    }
    timings.print();
    Ok(())
}
