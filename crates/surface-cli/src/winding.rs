//! `surface winding MESH --points FILE`: the generalized winding number of
//! every point, exact or fast (Barill et al. 2018, accuracy β).

use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::time::Instant;

use surface::bvh::{WindingAccuracy, WindingNumbers};
use surface::core::{Mesh, ReadOptions, WeldOptions, read_stl};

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
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    let accuracy = if args.exact {
        WindingAccuracy::EXACT
    } else {
        WindingAccuracy::fast(args.beta).map_err(|e| format!("--beta: {e}"))?
    };
    let stl = read_stl(&args.mesh, ReadOptions::STRICT).map_err(|e| crate::chain::one_line(&e))?;
    let mesh =
        Mesh::from_stl(&stl, &WeldOptions::EXACT).map_err(|e| format!("{}: {e}", args.mesh.display()))?;
    let points = read_points(&args.points)?;
    let build = Instant::now();
    let winding = WindingNumbers::new(&mesh).map_err(|e| format!("{}: {e}", args.mesh.display()))?;
    let build_seconds = seconds(build);
    let mut out = vec![0.0; points.len()];
    let query = Instant::now();
    crate::progress::batched(points.len(), "winding numbers", |r| {
        winding.winding_numbers(&points[r.clone()], accuracy, &mut out[r])
    })
    .map_err(|e| e.to_string())?;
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
            "facets": mesh.facets().len(),
            "queries_per_second": points.len() as f64 / query_seconds,
            "beta": accuracy.beta(),
        });
        eprintln!("{timings}");
    }
    Ok(())
}
