//! `surface winding MESH --points FILE`: the generalized winding number of
//! every point, exact or fast (Barill et al. 2018, accuracy β).

use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::time::Instant;

use surface::Prepare;
use surface::bvh::WindingAccuracy;

use crate::points::{read_points, seconds};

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
    /// Print {"build_seconds", "query_seconds", ...} as one JSON object to stderr.
    #[arg(long)]
    timings: bool,
    #[command(flatten)]
    limits: crate::file::Limits,
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    let accuracy = if args.exact {
        WindingAccuracy::EXACT
    } else {
        WindingAccuracy::fast(args.beta).map_err(|e| format!("--beta: {e}"))?
    };
    let surface = crate::file::load_queryable(&args.mesh, args.limits)?;
    let points = read_points(&args.points, args.limits.max_bytes)?;
    let build = Instant::now();
    surface.prepare(&Prepare::WINDING);
    let build_seconds = seconds(build);
    let mut out = vec![0.0; points.len()];
    let query = Instant::now();
    crate::progress::batched(points.len(), "winding numbers", |r| {
        surface.winding_numbers_into(&points[r.clone()], accuracy, &mut out[r])
    })
    .map_err(|e| crate::file::line(&args.mesh, &e))?;
    let query_seconds = seconds(query);
    let stdout = std::io::stdout();
    let mut w = BufWriter::new(stdout.lock());
    for v in &out {
        writeln!(w, "{v:?}").map_err(|e| format!("standard output: {e}"))?;
    }
    w.flush().map_err(|e| format!("standard output: {e}"))?;
    if args.timings {
        let timings = serde_json::json!({
            "build_seconds": build_seconds,
            "query_seconds": query_seconds,
            "points": points.len(),
            "facets": surface.facet_count(),
            "queries_per_second": points.len() as f64 / query_seconds,
            "beta": accuracy.beta(),
        });
        eprintln!("{timings}");
    }
    Ok(())
}
