//! `surface remesh IN -o OUT` and `surface decimate IN -o OUT`: change a
//! surface's facets, keeping its shape, and report the result's quality.

use std::path::{Path, PathBuf};

use serde_json::{Value, json};
use surface::Surface;
use surface::core::StlFormat;
use surface::remesh::{
    AdaptiveSize, DecimateOptions, DecimateTarget, EdgeLength, Quality, RemeshError, RemeshOptions,
};

use crate::file::Common;
use crate::timings::{Stage, Timings};

impl Common {
    /// What `command` reads from `input`, writes to `output` and prints.
    fn io<'a>(&self, command: &'static str, input: &'a Path, output: &'a Path) -> Io<'a> {
        Io {
            command,
            input,
            output,
            format: if self.ascii {
                StlFormat::Ascii
            } else {
                StlFormat::Binary
            },
            limits: self.limits,
            timings: self.timings,
            json: self.json,
        }
    }
}

/// Arguments of `surface remesh`.
#[derive(clap::Args)]
pub(crate) struct RemeshArgs {
    /// The STL file to remesh (a manifold, consistently oriented surface).
    input: PathBuf,
    /// Where to write the result (replaced atomically).
    #[arg(short, long, value_name = "OUT")]
    output: PathBuf,
    /// The target edge length, in the file's units.
    #[arg(
        long,
        value_name = "L",
        conflicts_with = "relative",
        allow_negative_numbers = true
    )]
    edge_length: Option<f64>,
    /// The target edge length as a multiple of the input's mean edge length (default 1).
    #[arg(long, value_name = "R", allow_negative_numbers = true)]
    relative: Option<f64>,
    /// Keep edges whose facets meet at more than DEG degrees as feature lines (default 45); 180 keeps
    /// only the boundary.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    feature_angle: Option<f64>,
    /// Split-collapse-flip-relax iterations (default 10).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    iterations: Option<usize>,
    /// Size the edges by curvature, between MIN and MAX times the target length.
    #[arg(long, num_args = 2, value_names = ["MIN", "MAX"], allow_negative_numbers = true)]
    adaptive: Option<Vec<f64>>,
    #[command(flatten)]
    common: Common,
}

/// Arguments of `surface decimate`.
#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("target").required(true).args(["target_facets", "ratio", "max_error"])))]
pub(crate) struct DecimateArgs {
    /// The STL file to decimate (a manifold, consistently oriented surface).
    input: PathBuf,
    /// Where to write the result (replaced atomically).
    #[arg(short, long, value_name = "OUT")]
    output: PathBuf,
    /// Stop at this many facets or fewer.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    target_facets: Option<usize>,
    /// Stop at this share of the input's facets, in (0, 1].
    #[arg(long, value_name = "R", allow_negative_numbers = true)]
    ratio: Option<f64>,
    /// Stop before the first collapse whose error would exceed E times the bounding-box diagonal.
    #[arg(long, value_name = "E", allow_negative_numbers = true)]
    max_error: Option<f64>,
    /// Keep creases sharper than DEG degrees by constraint planes (default 70); 180 for none.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    feature_angle: Option<f64>,
    #[command(flatten)]
    common: Common,
}

/// The remeshing options the arguments ask for.
fn remesh_options(args: &RemeshArgs) -> Result<RemeshOptions, String> {
    let length = match (args.edge_length, args.relative) {
        (Some(l), _) => EdgeLength::Absolute(l),
        (None, Some(r)) => EdgeLength::Relative(r),
        (None, None) => EdgeLength::Relative(1.0),
    };
    let mut options = RemeshOptions::with_edge_length(length);
    if let Some(a) = args.feature_angle {
        options.features.angle_degrees = Some(a);
    }
    if let Some(n) = args.iterations {
        options.iterations = n;
    }
    if let Some(bounds) = &args.adaptive {
        options.adaptive = Some(AdaptiveSize::between(bounds[0], bounds[1]));
    }
    Ok(options)
}

/// The quality figures as JSON.
fn quality_json(q: &Quality) -> Value {
    json!({
        "edges": q.edges,
        "min_edge": q.min_edge,
        "mean_edge": q.mean_edge,
        "max_edge": q.max_edge,
        "edges_in_band": q.edges_in_band,
        "min_angle_degrees": q.min_angle_degrees,
        "min_angle_at_least_30": q.min_angle_at_least_30,
    })
}

/// What both subcommands read, write and print.
struct Io<'a> {
    /// The subcommand's name.
    command: &'static str,
    /// The input file.
    input: &'a Path,
    /// The output file (`-` for standard output).
    output: &'a Path,
    /// The output's encoding.
    format: StlFormat,
    /// The reading limits.
    limits: crate::file::Limits,
    /// Whether to print timings.
    timings: crate::timings::Arg,
    /// Whether to print JSON.
    json: bool,
}

/// Reads the input, runs `change` on it under a bar, writes the result, and
/// prints the summary (or JSON) that `describe` makes of the report.
fn reshape<R>(
    io: &Io<'_>,
    change: impl FnOnce(&mut Surface, &crate::progress::Steps) -> Result<R, surface::SurfaceError>,
    describe: impl FnOnce(&R, &Surface) -> (Value, Vec<String>),
) -> Result<(), String> {
    let Io {
        command,
        input,
        output,
        format,
        limits,
        json: json_wanted,
        ..
    } = *io;
    let mut timings = Timings::new(command, io.timings);
    let phase = crate::progress::Phase::start("reading");
    let mut surface = crate::file::load_surface(input, limits, &mut timings)?;
    drop(phase);
    let steps = crate::progress::Steps::start(command, 1);
    let report = timings
        .time(Stage::Algorithm, || change(&mut surface, &steps))
        .map_err(|e| match &e {
            surface::SurfaceError::Remesh(RemeshError::BadOption { option, .. }) => {
                format!("{}: {}", flag_of(option), crate::chain::one_line(&e))
            }
            _ => crate::file::line(input, &e),
        })?;
    drop(steps);
    timings.time(Stage::Write, || crate::file::save(&surface, output, format))?;
    let (mut value, lines) = describe(&report, &surface);
    let seconds = timings.spent(Stage::Algorithm).as_secs_f64();
    let to_stderr = crate::file::is_stdout(output);
    let say = |line: String| {
        if to_stderr {
            eprintln!("{line}");
        } else {
            println!("{line}");
        }
    };
    if json_wanted {
        value["input"] = json!(input.display().to_string());
        value["output"] = json!(output.display().to_string());
        value["seconds"] = json!(seconds);
        say(value.to_string());
    } else {
        say(format!("{} -> {} ({command})", input.display(), output.display()));
        for line in lines {
            say(format!("  {line}"));
        }
        say(format!("  time     {:.1} ms", seconds * 1e3));
    }
    timings.note("facets", surface.facet_count());
    timings.print();
    crate::file::leave_to_exit(surface);
    Ok(())
}

/// The summary's lines on angles and on the distance to the input.
fn angle_and_distance_lines(q: &Quality, hausdorff: f64, relative: f64) -> [String; 2] {
    [
        format!(
            "angles   {:.1}% of facets with every angle >= 30 degrees; smallest {:.2} degrees",
            100.0 * q.min_angle_at_least_30,
            q.min_angle_degrees
        ),
        format!(
            "distance Hausdorff {hausdorff:.6} ({:.4}% of the box diagonal)",
            100.0 * relative
        ),
    ]
}

/// The flag that sets the library's option named `option`.
fn flag_of(option: &str) -> &'static str {
    match option {
        "edge length" => "--edge-length/--relative",
        "feature angle" => "--feature-angle",
        "iterations and relaxation steps" => "--iterations",
        "adaptive size" => "--adaptive",
        "ratio" => "--ratio",
        "maximum error" => "--max-error",
        _ => "an option",
    }
}

pub(crate) fn run_remesh(args: &RemeshArgs) -> Result<(), String> {
    let options = remesh_options(args)?;
    let io = args.common.io("remesh", &args.input, &args.output);
    reshape(
        &io,
        |surface, steps| surface.remesh_observed(&options, &mut |done, total| steps.set(done, total)),
        |(report, map), surface| {
            let value = json!({
                "facets_before": report.facets_before,
                "facets_after": report.facets_after,
                "vertices_after": surface.vertex_count(),
                "created_vertices": map.created().len(),
                "target_length": report.target_length,
                "feature_edges": report.feature_edges,
                "corners": report.corners,
                "splits": report.splits,
                "collapses": report.collapses,
                "flips": report.flips,
                "iterations": report.iterations,
                "undone_for_crossings": report.undone_for_crossings,
                "frozen_for_crossings": report.frozen_for_crossings,
                "quality": quality_json(&report.quality),
                "hausdorff": report.hausdorff,
                "hausdorff_relative": report.hausdorff_relative,
                "closed": surface.is_closed(),
            });
            let q = &report.quality;
            let mut lines = vec![
                format!("facets   {} -> {}", report.facets_before, report.facets_after),
                format!(
                    "edges    target {:.6}: {:.1}% within [0.8, 1.33] x target; {:.4} .. {:.4}, mean {:.4}",
                    report.target_length,
                    100.0 * q.edges_in_band.unwrap_or(0.0),
                    q.min_edge,
                    q.max_edge,
                    q.mean_edge
                ),
                format!(
                    "features {} edges and {} corners kept",
                    report.feature_edges, report.corners
                ),
            ];
            lines.extend(angle_and_distance_lines(
                q,
                report.hausdorff,
                report.hausdorff_relative,
            ));
            (value, lines)
        },
    )
}

pub(crate) fn run_decimate(args: &DecimateArgs) -> Result<(), String> {
    let target = match (args.target_facets, args.ratio, args.max_error) {
        (Some(n), _, _) => DecimateTarget::Facets(n),
        (None, Some(r), _) => DecimateTarget::Ratio(r),
        (None, None, Some(e)) => DecimateTarget::MaxError(e),
        (None, None, None) => return Err("one of --target-facets, --ratio, --max-error is needed".to_owned()),
    };
    let mut options = DecimateOptions::to(target);
    if let Some(a) = args.feature_angle {
        options.features.angle_degrees = Some(a);
    }
    let io = args.common.io("decimate", &args.input, &args.output);
    reshape(
        &io,
        |surface, steps| surface.decimate_observed(&options, &mut |done, total| steps.set(done, total)),
        |(report, _), surface| {
            let value = json!({
                "facets_before": report.facets_before,
                "facets_after": report.facets_after,
                "target_facets": report.target_facets,
                "vertices_after": surface.vertex_count(),
                "collapses": report.collapses,
                "stop": format!("{:?}", report.stop).to_lowercase(),
                "max_collapse_error": report.max_collapse_error,
                "attempts": report.attempts,
                "crossings": report.crossings,
                "quality": quality_json(&report.quality),
                "hausdorff": report.hausdorff,
                "hausdorff_relative": report.hausdorff_relative,
                "closed": surface.is_closed(),
            });
            let q = &report.quality;
            let mut lines = vec![format!(
                "facets   {} -> {} (asked {}; stopped: {:?})",
                report.facets_before, report.facets_after, report.target_facets, report.stop
            )];
            lines.extend(angle_and_distance_lines(
                q,
                report.hausdorff,
                report.hausdorff_relative,
            ));
            (value, lines)
        },
    )
}
