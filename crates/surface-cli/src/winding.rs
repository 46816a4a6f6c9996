//! `surface winding MESH --points FILE`: the generalized winding number of
//! every point, exact or fast (Barill et al. 2018, accuracy β).

use std::path::PathBuf;

use surface::Prepare;
use surface::bvh::WindingAccuracy;

use crate::points::read_points;
use crate::timings::{Stage, Timings};

/// Arguments of `surface winding`.
#[derive(clap::Args)]
pub(crate) struct Args {
    /// The STL file (ASCII or binary).
    mesh: PathBuf,
    /// The query points: `x y z` or `x,y,z` per line; `-` for standard input.
    #[arg(long, value_name = "FILE")]
    points: PathBuf,
    /// The exact sum of solid angles over all facets (slow on big meshes).
    #[arg(long, conflicts_with = "beta")]
    exact: bool,
    /// Accuracy of the fast expansion (≥ 1; larger is slower and more accurate).
    #[arg(long, value_name = "B", default_value_t = 2.0)]
    beta: f64,
    #[command(flatten)]
    timings: crate::timings::Arg,
    #[command(flatten)]
    limits: crate::file::Limits,
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    let accuracy = if args.exact {
        WindingAccuracy::EXACT
    } else {
        WindingAccuracy::fast(args.beta).map_err(|e| format!("--beta: {e}"))?
    };
    let mut timings = Timings::new("winding", args.timings);
    let surface = crate::file::load_queryable(&args.mesh, args.limits, &mut timings)?;
    let points = timings.time(Stage::Read, || read_points(&args.points, args.limits.max_bytes))?;
    timings.time(Stage::Setup, || surface.prepare(&Prepare::WINDING));
    let mut out = vec![0.0; points.len()];
    timings
        .time(Stage::Algorithm, || {
            crate::progress::batched(points.len(), "winding numbers", |r| {
                surface.winding_numbers_into(&points[r.clone()], accuracy, &mut out[r])
            })
        })
        .map_err(|e| crate::file::line(&args.mesh, &e))?;
    timings.time(Stage::Write, || {
        crate::points::print_lines(&out, |w, v| writeln!(w, "{v:?}"))
    })?;
    let query_seconds = timings.spent(Stage::Algorithm).as_secs_f64();
    timings.note("points", points.len());
    timings.note("facets", surface.facet_count());
    timings.note("queries_per_second", points.len() as f64 / query_seconds);
    timings.note("beta", accuracy.beta());
    timings.print();
    crate::file::leave_to_exit(surface);
    Ok(())
}
