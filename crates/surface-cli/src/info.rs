//! `surface info FILE`: topology and measures of an STL file.

use std::path::PathBuf;

use serde_json::{Value, json};
use surface::core::WeldOptions;
use surface::{LoadOptions, Loaded};

use crate::timings::{Stage, Timings};

/// Arguments of `surface info`.
#[derive(clap::Args)]
pub(crate) struct Args {
    /// The STL file (ASCII or binary, the format detected; gzip-compressed
    /// files are read too).
    file: PathBuf,
    /// Print one JSON object instead of a summary.
    #[arg(long)]
    json: bool,
    /// Also merge vertices closer than REL times the bounding-box diagonal.
    #[arg(long, value_name = "REL", allow_negative_numbers = true)]
    weld_tolerance: Option<f64>,
    /// Read what can be read from a broken file and report what was skipped.
    #[arg(long)]
    lenient: bool,
    #[command(flatten)]
    limits: crate::file::Limits,
    #[command(flatten)]
    timings: crate::timings::Arg,
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    let weld = match args.weld_tolerance {
        None => WeldOptions::EXACT,
        Some(r) if r.is_finite() && r >= 0.0 => WeldOptions::tolerance(r),
        Some(r) => return Err(format!("--weld-tolerance {r}: must be a finite number >= 0")),
    };
    let options = if args.lenient {
        LoadOptions::LENIENT
    } else {
        LoadOptions::STRICT
    };
    let mut timings = Timings::new("info", args.timings);
    let phase = crate::progress::Phase::start("reading");
    let loaded = crate::file::load(&args.file, &options.with_weld(weld), args.limits)?;
    timings.add_load(&loaded.timings);
    timings.time(Stage::Measures, || loaded.surface.measures());
    let report = summary(&loaded);
    drop(phase);
    timings.time(Stage::Write, || {
        if args.json {
            println!("{report}");
        } else {
            print_text(&args.file, &report);
        }
    });
    for w in &loaded.warnings {
        eprintln!("surface: warning: {}: {w}", args.file.display());
    }
    timings.note("facets", loaded.surface.facet_count());
    timings.print();
    crate::file::leave_to_exit(loaded.surface);
    Ok(())
}

fn summary(loaded: &Loaded) -> Value {
    let surface = &loaded.surface;
    let c = surface.mesh().connectivity();
    let m = surface.measures();
    let bbox = |pick: fn(&surface::core::Aabb) -> surface::glam::DVec3| {
        m.bounding_box
            .as_ref()
            .map_or(Value::Null, |b| json!(pick(b).to_array()))
    };
    json!({
        "format": loaded.format.as_str(),
        "compression": loaded.compression.as_str(),
        "solids": loaded.solids.iter().map(|s| s.name.as_str()).collect::<Vec<_>>(),
        "faces": surface.facet_count(),
        "vertices": surface.vertex_count(),
        "edges": c.edge_count(),
        "boundary_edges": c.boundary_edge_count(),
        "nonmanifold_edges": c.nonmanifold_edge_count(),
        "misoriented_edges": c.misoriented_edge_count(),
        "collapsed_faces": m.collapsed_facets,
        "zero_area_faces": m.zero_area_facets,
        "duplicate_faces": m.duplicate_facets,
        "components": c.component_count(),
        "euler": c.euler_characteristic(),
        "oriented": c.is_oriented(),
        "closed": c.is_closed(),
        "manifold": c.is_manifold(),
        "area": m.area,
        "volume": m.volume,
        "centroid": m.centroid.to_array(),
        "bbox_min": bbox(|b| b.min),
        "bbox_max": bbox(|b| b.max),
        "warnings": loaded.warnings.iter().map(ToString::to_string).collect::<Vec<_>>(),
    })
}

fn print_text(file: &std::path::Path, r: &Value) {
    let yes = |k: &str| if r[k].as_bool() == Some(true) { "yes" } else { "no" };
    println!("{}", file.display());
    let gzip = if r["compression"] == "gzip" {
        ", gzip-compressed"
    } else {
        ""
    };
    println!(
        "  format      {}{gzip} ({} solid(s): {})",
        r["format"].as_str().unwrap_or(""),
        r["solids"].as_array().map_or(0, Vec::len),
        r["solids"]
    );
    println!(
        "  facets      {}   vertices {}   edges {}",
        r["faces"], r["vertices"], r["edges"]
    );
    println!(
        "  closed      {}   oriented {}   manifold {}",
        yes("closed"),
        yes("oriented"),
        yes("manifold")
    );
    println!(
        "  edges       boundary {}   non-manifold {}   misoriented {}",
        r["boundary_edges"], r["nonmanifold_edges"], r["misoriented_edges"]
    );
    println!(
        "  facets      collapsed {}   zero-area {}   duplicate {}",
        r["collapsed_faces"], r["zero_area_faces"], r["duplicate_faces"]
    );
    println!(
        "  components  {}   Euler characteristic {}",
        r["components"], r["euler"]
    );
    println!("  area        {}", r["area"]);
    let note = if r["closed"].as_bool() == Some(true) && r["oriented"].as_bool() == Some(true) {
        ""
    } else {
        "   (not closed and oriented: depends on the reference point)"
    };
    println!("  volume      {}{note}", r["volume"]);
    if r["bbox_min"].is_null() {
        println!("  bbox        none: the file holds no facets");
    } else {
        println!("  bbox        {} .. {}", r["bbox_min"], r["bbox_max"]);
    }
}
