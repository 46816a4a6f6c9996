//! `surface curvature MESH -o OUT`: per-vertex mean, Gaussian and principal
//! curvatures (with the direction of the larger one), as CSV or as a PLY
//! whose vertex colours map the mean curvature.

use std::io::Write;
use std::path::PathBuf;

use surface::Surface;
use surface::smooth::{Curvature, CurvatureOptions, Mass};

use crate::timings::{Stage, Timings};

/// The vertex areas that curvature is divided by, by name.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub(crate) enum MassName {
    /// Meyer et al.'s mixed Voronoi areas: the accurate one (the default).
    MixedVoronoi,
    /// A third of the area of each facet around a vertex.
    Barycentric,
}

impl MassName {
    fn mass(self) -> Mass {
        match self {
            Self::MixedVoronoi => Mass::MixedVoronoi,
            Self::Barycentric => Mass::Barycentric,
        }
    }
}

/// Arguments of `surface curvature`.
#[derive(clap::Args)]
pub(crate) struct Args {
    /// The STL file.
    mesh: PathBuf,
    /// Where to write: `.csv` (vertex, x, y, z, mean_curvature,
    /// gaussian_curvature, k1, k2 with k1 >= k2, and d1x, d1y, d1z the unit
    /// direction of k1, up to sign; empty cells on the boundary, at
    /// non-manifold edges and vertices, and where a vertex has no area) or `.ply` (ASCII
    /// PLY, vertices coloured by mean curvature, blue low to red high); `-`
    /// writes CSV to standard output.
    #[arg(short, long, value_name = "OUT")]
    output: PathBuf,
    /// The vertex area that curvature is divided by.
    #[arg(long, value_enum, default_value = "mixed-voronoi")]
    mass: MassName,
    #[command(flatten)]
    limits: crate::file::Limits,
    #[command(flatten)]
    timings: crate::timings::Arg,
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    let to_stdout = crate::file::is_stdout(&args.output);
    let ply = match args.output.extension().and_then(|e| e.to_str()) {
        _ if to_stdout => false,
        Some(e) if e.eq_ignore_ascii_case("ply") => true,
        Some(e) if e.eq_ignore_ascii_case("csv") => false,
        _ => {
            return Err(format!(
                "{}: the output must end in .csv or .ply",
                args.output.display()
            ));
        }
    };
    if crate::file::is_same_file(&args.mesh, &args.output) {
        return Err(format!(
            "{}: the output is the input surface; curvature would replace it with a table",
            args.output.display()
        ));
    }
    let mut timings = Timings::new("curvature", args.timings);
    let phase = crate::progress::Phase::start("curvature");
    let surface = crate::file::load_surface(&args.mesh, args.limits, &mut timings)?;
    let options = CurvatureOptions::DEFAULT.with_mass(args.mass.mass());
    let curvature = timings.time(Stage::Algorithm, || surface.curvature(&options));
    let h: Vec<Option<f64>> = curvature.iter().map(|c| c.map(|c| c.mean)).collect();
    let written = timings.time(Stage::Write, || {
        crate::file::write_output(&args.output, |w| {
            if ply {
                write_ply(w, &surface, &h)
            } else {
                write_csv(w, &surface, &curvature)
            }
        })
    });
    drop(phase);
    written?;
    let known: Vec<f64> = h.iter().flatten().copied().collect();
    let summary = format!(
        "{} vertices; mean curvature median {:?}; {} vertices without a value (boundary, non-manifold or no area)",
        h.len(),
        median(&known).unwrap_or(f64::NAN),
        h.len() - known.len()
    );
    // Standard output holds the data when it is the destination.
    if to_stdout {
        eprintln!("{summary}");
    } else {
        println!("{summary}");
    }
    timings.print();
    crate::file::leave_to_exit(surface);
    Ok(())
}

fn median(values: &[f64]) -> Option<f64> {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied()
}

/// The curvature columns of one vertex, or as many empty cells.
fn cells(c: Option<&Curvature>) -> String {
    c.map_or_else(
        || ",,,,,,".to_owned(),
        |c| {
            format!(
                "{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
                c.mean, c.gaussian, c.k1, c.k2, c.d1.x, c.d1.y, c.d1.z
            )
        },
    )
}

fn write_csv(w: &mut dyn Write, surface: &Surface, curvature: &[Option<Curvature>]) -> std::io::Result<()> {
    writeln!(
        w,
        "vertex,x,y,z,mean_curvature,gaussian_curvature,k1,k2,d1x,d1y,d1z"
    )?;
    for (i, p) in surface.positions().iter().enumerate() {
        writeln!(
            w,
            "{i},{:?},{:?},{:?},{}",
            p.x,
            p.y,
            p.z,
            cells(curvature[i].as_ref())
        )?;
    }
    Ok(())
}

/// Blue → white → red over the 5th..95th percentiles of the mean curvature.
fn write_ply(w: &mut dyn Write, surface: &Surface, h: &[Option<f64>]) -> std::io::Result<()> {
    let mut known: Vec<f64> = h.iter().flatten().copied().collect();
    known.sort_by(f64::total_cmp);
    let at = |q: f64| {
        known
            .get(((known.len() as f64 - 1.0) * q) as usize)
            .copied()
            .unwrap_or(0.0)
    };
    let (lo, hi) = (at(0.05), at(0.95));
    writeln!(
        w,
        "ply\nformat ascii 1.0\ncomment mean curvature, blue {lo:?} to red {hi:?}"
    )?;
    writeln!(w, "element vertex {}", surface.vertex_count())?;
    writeln!(w, "property double x\nproperty double y\nproperty double z")?;
    writeln!(
        w,
        "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty double mean_curvature"
    )?;
    writeln!(
        w,
        "element face {}\nproperty list uchar int vertex_indices\nend_header",
        surface.facet_count()
    )?;
    for (p, c) in surface.positions().iter().zip(h) {
        let t = c.map_or(0.5, |v| {
            if hi > lo {
                ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
            } else {
                0.5
            }
        });
        let byte = |x: f64| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
        let (r, g, b) = if t < 0.5 {
            (byte(2.0 * t), byte(2.0 * t), 255)
        } else {
            (255, byte(2.0 - 2.0 * t), byte(2.0 - 2.0 * t))
        };
        writeln!(
            w,
            "{:?} {:?} {:?} {r} {g} {b} {}",
            p.x,
            p.y,
            p.z,
            c.map_or("nan".to_string(), |v| format!("{v:?}"))
        )?;
    }
    for f in surface.facets() {
        writeln!(w, "3 {} {} {}", f[0], f[1], f[2])?;
    }
    Ok(())
}
