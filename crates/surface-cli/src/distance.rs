//! `surface distance MESH --points FILE`: the distance from every point to
//! the surface (signed with `--signed`), then the closest point and facet.

use std::path::PathBuf;

use surface::Prepare;
use surface::bvh::{ClosestPoint, SignMethod, SignOptions, SignedClosestPoint};

use crate::points::read_points;
use crate::timings::{Stage, Timings};

/// Where the sign comes from (with `--signed`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum SignArg {
    /// The pseudo-normal on closed, oriented meshes (reversed when they face inward), else the winding number.
    Auto,
    /// The angle-weighted pseudo-normal at the closest point.
    Pseudo,
    /// The generalized winding number (inside when w > 0.5).
    Winding,
}

/// Arguments of `surface distance`.
#[derive(clap::Args)]
pub(crate) struct Args {
    /// The STL file (ASCII or binary).
    mesh: PathBuf,
    /// The query points: `x y z` or `x,y,z` per line; `-` for standard input.
    #[arg(long, value_name = "FILE")]
    points: PathBuf,
    /// Print signed distances (negative inside).
    #[arg(long)]
    signed: bool,
    /// How the sign is decided (with --signed).
    #[arg(long, value_enum, default_value_t = SignArg::Auto, requires = "signed")]
    sign_method: SignArg,
    #[command(flatten)]
    timings: crate::timings::Arg,
    #[command(flatten)]
    limits: crate::file::Limits,
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    let mut timings = Timings::new("distance", args.timings);
    let phase = crate::progress::Phase::start("reading");
    let surface = crate::file::load_queryable(&args.mesh, args.limits, &mut timings)?;
    let points = timings.time(Stage::Read, || read_points(&args.points, args.limits.max_bytes))?;
    drop(phase);
    let failed = |e| crate::file::line(&args.mesh, &e);
    let rows: Vec<Option<(f64, ClosestPoint)>>;
    let method;
    if args.signed {
        let (wanted, prepare) = match args.sign_method {
            SignArg::Auto => (SignMethod::Auto, Prepare::SIGNED),
            SignArg::Pseudo => (SignMethod::PseudoNormal, Prepare::PSEUDO_NORMAL),
            SignArg::Winding => (SignMethod::WindingNumber, Prepare::WINDING),
        };
        let options = SignOptions::AUTO.with_method(wanted);
        timings.time(Stage::Setup, || surface.prepare(&prepare));
        let mut out: Vec<Option<SignedClosestPoint>> = vec![None; points.len()];
        timings
            .time(Stage::Algorithm, || {
                crate::progress::batched(points.len(), "signed distances", |r| {
                    surface.signed_closest_points_into(&points[r.clone()], &options, &mut out[r])
                })
            })
            .map_err(failed)?;
        method = Some(surface.sign_method(wanted));
        rows = out
            .iter()
            .map(|r| r.map(|s| (s.signed_distance, s.closest)))
            .collect();
    } else {
        timings.time(Stage::Setup, || surface.prepare(&Prepare::UNSIGNED));
        let mut out: Vec<Option<ClosestPoint>> = vec![None; points.len()];
        timings
            .time(Stage::Algorithm, || {
                crate::progress::batched(points.len(), "distances", |r| {
                    surface.closest_points_into(&points[r.clone()], &mut out[r])
                })
            })
            .map_err(failed)?;
        method = None;
        rows = out.iter().map(|r| r.map(|c| (c.distance(), c))).collect();
    }
    // A surface with facets has a closest point for every finite point.
    if let Some(i) = rows.iter().position(Option::is_none) {
        return Err(format!(
            "{}: point {}: no closest point",
            args.points.display(),
            i + 1
        ));
    }
    timings.time(Stage::Write, || {
        crate::points::print_lines(&rows, |w, row| match row {
            Some((d, c)) => {
                let p = c.point;
                writeln!(w, "{d:?} {:?} {:?} {:?} {}", p.x, p.y, p.z, c.facet)
            }
            None => Ok(()),
        })
    })?;
    let query_seconds = timings.spent(Stage::Algorithm).as_secs_f64();
    timings.note("points", points.len());
    timings.note("facets", surface.facet_count());
    timings.note("queries_per_second", points.len() as f64 / query_seconds);
    timings.note("sign_method", method.map(|m| format!("{m:?}")));
    timings.print();
    crate::file::leave_to_exit(surface);
    Ok(())
}
