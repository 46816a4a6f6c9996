//! `surface smooth IN -o OUT`: denoise a surface and report what changed.

use std::path::PathBuf;

use serde_json::json;
use surface::SurfaceError;

use crate::timings::{Stage, Timings};
use surface::core::StlFormat;
use surface::smooth::{
    Boundary, Explicit, Implicit, Method, Parameter, SmoothError, SmoothOptions, Status, Taubin,
};

/// The smoothers, by name.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub(crate) enum MethodName {
    /// λ|μ pairs: a low-pass filter with a pass band, little shrinkage (the default).
    Taubin,
    /// Uniform-Laplacian steps: shrinks; a building block.
    Explicit,
    /// (M − τh²L)V' = MV with the cotangent Laplacian: stable for any τ up to 1e6.
    Implicit,
}

/// Arguments of `surface smooth`.
#[derive(clap::Args)]
pub(crate) struct Args {
    /// The STL file to smooth.
    input: PathBuf,
    /// Where to write the result (replaced atomically).
    #[arg(short, long, value_name = "OUT")]
    output: PathBuf,
    /// The smoother.
    #[arg(long, value_enum, default_value = "taubin")]
    method: MethodName,
    /// Step size λ in (0, 1] (taubin, explicit; default 0.5).
    #[arg(long, allow_negative_numbers = true)]
    lambda: Option<f64>,
    /// Inflating step μ < −λ with |(1 − 2λ)(1 − 2μ)| ≤ 1 (taubin; default
    /// -0.53).
    #[arg(long, allow_negative_numbers = true)]
    mu: Option<f64>,
    /// Pairs (taubin), steps (explicit) or solves (implicit); default 5 pairs
    /// or steps, and 1 solve for implicit (each solve is a full stable step:
    /// its strength is --tau).
    #[arg(long)]
    iterations: Option<u32>,
    /// Time step in units of the mean edge length squared, in (0, 1e6]
    /// (implicit; default 1).
    #[arg(long, allow_negative_numbers = true)]
    tau: Option<f64>,
    /// Keep the vertices on boundary edges exactly in place.
    #[arg(long)]
    fix_boundary: bool,
    /// Pin vertices on edges sharper than DEG degrees (the smoothing leaves them in place; a volume
    /// rescale, on by default for closed surfaces, still moves every vertex: add
    /// --no-preserve-volume to keep them exactly).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    feature_angle: Option<f64>,
    /// Rescale afterwards to the volume before; an error if the surface
    /// encloses no volume. Without this flag or --no-preserve-volume, closed
    /// and consistently oriented surfaces are rescaled and others are not.
    #[arg(long, conflicts_with = "no_preserve_volume")]
    preserve_volume: bool,
    /// Leave the volume as the filter leaves it, even on a closed surface.
    #[arg(long)]
    no_preserve_volume: bool,
    #[command(flatten)]
    common: crate::file::Common,
}

fn method(args: &Args) -> Method {
    match args.method {
        MethodName::Taubin => Method::Taubin(Taubin::new(
            args.lambda.unwrap_or(Taubin::DEFAULT.lambda),
            args.mu.unwrap_or(Taubin::DEFAULT.mu),
            args.iterations.unwrap_or(Taubin::DEFAULT.iterations),
        )),
        MethodName::Explicit => Method::Explicit(Explicit::new(
            args.lambda.unwrap_or(Explicit::DEFAULT.lambda),
            args.iterations.unwrap_or(Explicit::DEFAULT.iterations),
        )),
        MethodName::Implicit => Method::Implicit(Implicit::new(
            args.tau.unwrap_or(Implicit::DEFAULT.tau),
            args.iterations.unwrap_or(Implicit::DEFAULT.iterations),
        )),
    }
}

/// Refuses an option the chosen method does not use: `--lambda` (taubin,
/// explicit), `--mu` (taubin), `--tau` (implicit).
fn options_of_the_method(args: &Args) -> Result<(), String> {
    let name = match args.method {
        MethodName::Taubin => "taubin",
        MethodName::Explicit => "explicit",
        MethodName::Implicit => "implicit",
    };
    let unused =
        |flag: &str, users: &str| Err(format!("{flag}: used by {users} only, not by --method {name}"));
    match args.method {
        MethodName::Implicit if args.lambda.is_some() => {
            unused("--lambda", "--method taubin and --method explicit")
        }
        MethodName::Explicit | MethodName::Implicit if args.mu.is_some() => unused("--mu", "--method taubin"),
        MethodName::Taubin | MethodName::Explicit if args.tau.is_some() => {
            unused("--tau", "--method implicit")
        }
        _ => Ok(()),
    }
}

/// The flag that sets `parameter`, if the command has one.
fn flag_for(parameter: Parameter) -> Option<&'static str> {
    match parameter {
        Parameter::Lambda => Some("--lambda"),
        Parameter::Mu => Some("--mu"),
        Parameter::Tau => Some("--tau"),
        Parameter::Iterations => Some("--iterations"),
        Parameter::FeatureAngle => Some("--feature-angle"),
        Parameter::PreserveVolume => Some("--preserve-volume"),
        // The command sets no mask and no degenerate-area factor, and the
        // positions are the input file's.
        _ => None,
    }
}

/// A library error as one line: prefixed by the flag it is about, or by the input file.
fn explain(args: &Args, e: &SmoothError) -> String {
    match e.parameter().and_then(flag_for) {
        Some(flag) => format!("{flag}: {e}"),
        None => format!("{}: {e}", args.input.display()),
    }
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    options_of_the_method(args)?;
    let method = method(args);
    // Parameters are checked before any file is read or written.
    method.validate().map_err(|e| explain(args, &e))?;
    let mut options = SmoothOptions::NONE.with_boundary(if args.fix_boundary {
        Boundary::Fixed
    } else {
        Boundary::Free
    });
    options.feature_angle = args.feature_angle;
    let mut timings = Timings::new("smooth", args.common.timings);
    let phase = crate::progress::Phase::start("reading");
    let mut surface = crate::file::load_surface(&args.input, args.common.limits, &mut timings)?;
    drop(phase);
    let before = timings.time(Stage::Measures, || surface.measures().clone());
    let c = surface.mesh().connectivity();
    let options = options.with_preserve_volume(
        args.preserve_volume
            || (!args.no_preserve_volume && c.is_closed() && c.is_oriented() && before.volume != 0.0),
    );
    let phase = crate::progress::Phase::start("preparing");
    let explain_surface = |e: SurfaceError| match e {
        SurfaceError::Smooth(e) => explain(args, &e),
        SurfaceError::Diverged { .. } => {
            format!(
                "{}: {}; nothing was written",
                args.input.display(),
                crate::chain::one_line(&e)
            )
        }
        other => crate::chain::one_line(&other),
    };
    // The smoother's set-up (vertex order, neighbour arrays, buffers) apart
    // from the smoothing itself.
    timings
        .time(Stage::Setup, || surface.prepare_smoothing(&method, &options))
        .map_err(explain_surface)?;
    let setup = timings.spent(Stage::Setup).as_secs_f64();
    drop(phase);
    let total = match method {
        Method::Taubin(t) => 2 * t.iterations as usize,
        Method::Explicit(e) => e.iterations as usize,
        Method::Implicit(i) => i.iterations as usize,
        _ => 0,
    };
    let steps = crate::progress::Steps::start(method.name(), total);
    let report = timings
        .time(Stage::Algorithm, || {
            surface.smooth_observed(&method, &options, &mut |p| steps.observe(p))
        })
        .map_err(explain_surface)?;
    let seconds = timings.spent(Stage::Algorithm).as_secs_f64();
    drop(steps);
    let format = if args.common.ascii {
        StlFormat::Ascii
    } else {
        StlFormat::Binary
    };
    let replacing = crate::file::is_same_file(&args.input, &args.output);
    // The measures after smoothing are computed while the save waits for
    // the disk (its sync): their time is inside the write stage's.
    let (saved, after) = timings.time(Stage::Write, || {
        rayon::join(
            || crate::file::save(&surface, &args.output, format),
            || surface.measures().clone(),
        )
    });
    saved?;
    if replacing {
        crate::file::note_replaced_input(&args.output);
    }
    let drift = 100.0 * (after.volume - before.volume) / before.volume;
    // Preserved only if the rescale was made and the volume measured after
    // it is the one before, to the library's tolerance.
    let preserved = options.preserve_volume
        && report.volume_scale.is_some()
        && (after.volume - before.volume).abs() <= Status::VOLUME_TOLERANCE * before.volume.abs();
    let drop = 100.0 * (before.area - after.area) / before.area;
    // With the surface on standard output (`-o -`), the summary goes to
    // standard error, so that the output stays a valid STL file.
    let to_stderr = crate::file::is_stdout(&args.output);
    let say = |line: String| {
        if to_stderr {
            eprintln!("{line}");
        } else {
            println!("{line}");
        }
    };
    if args.common.json {
        say(format!(
            "{}",
            json!({
                "input": args.input.display().to_string(),
                "output": args.output.display().to_string(),
                "method": method.name(),
                "volume_before": before.volume,
                "volume_after": after.volume,
                "volume_drift_percent": drift,
                "area_before": before.area,
                "area_after": after.area,
                "area_drop_percent": drop,
                "area_change_percent": -drop,
                "status": report.status.as_str(),
                "degenerate_triangles": report.status.degenerate_triangles(),
                "laplacian_applications": report.laplacian_applications,
                "solves": report.solves,
                "pinned_vertices": report.pinned_vertices,
                "volume_preserved": preserved,
                "volume_scale": report.volume_scale,
                "closed": surface.is_closed(),
                "setup_seconds": setup,
                "seconds": seconds,
            })
        ));
    } else {
        say(format!(
            "{} -> {} ({})",
            args.input.display(),
            args.output.display(),
            method.name()
        ));
        let rescaled = match (options.preserve_volume, preserved) {
            (true, true) => "  (rescaled to the volume before)",
            (true, false) => "  (not preserved: see the status)",
            (false, _) => "",
        };
        say(format!(
            "  volume  {} -> {}  ({drift:+.4}%){rescaled}",
            before.volume, after.volume
        ));
        say(format!(
            "  area    {} -> {}  ({:+.4}%)",
            before.area, after.area, -drop
        ));
        say(format!(
            "  status  {} ({} degenerate facets), {} Laplacian applications, {} solves, {} pinned vertices",
            report.status.as_str(),
            report.status.degenerate_triangles(),
            report.laplacian_applications,
            report.solves,
            report.pinned_vertices
        ));
        say(format!(
            "  time    set-up {:.2} ms, smoothing {:.2} ms",
            setup * 1e3,
            seconds * 1e3
        ));
        if !surface.is_closed() {
            say("  note    the surface is not closed: its volume depends on the reference point".to_string());
        }
    }
    timings.note("facets", surface.facet_count());
    timings.print();
    crate::file::leave_to_exit(surface);
    Ok(())
}
