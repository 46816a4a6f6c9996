//! The facade's query cost beside the engines it wraps, timed in alternation
//! so that a machine's slow stretches fall on both sides alike:
//! `cargo run --release -p surface --example query_overhead -- MESH.stl POINTS.txt [ROUNDS]`
//! (the peers' `ico8_taubin.stl` and `queries_box_ico8.txt`, say).
//!
//! Each round times the engine, then the facade, on the same points, for
//! signed distances and fast winding numbers, one by one and in a batch;
//! the report gives each side's median and the median of the per-round
//! ratios facade / engine.

use std::time::Instant;

use surface::Surface;
use surface::bvh::{SignOptions, SignedDistance, WindingAccuracy, WindingNumbers};
use surface::glam::DVec3;
use surface::smooth::{Method, SmoothOptions};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn seconds(f: impl FnOnce() -> f64) -> (f64, f64) {
    let t = Instant::now();
    let checksum = f();
    (t.elapsed().as_secs_f64(), checksum)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let usage = "usage: query_overhead MESH.stl POINTS.txt [ROUNDS]";
    let mesh_path = args.next().ok_or(usage)?;
    let points_path = args.next().ok_or(usage)?;
    let rounds: usize = args.next().map_or(Ok(15), |r| r.parse())?;
    let points: Vec<DVec3> = std::fs::read_to_string(&points_path)?
        .lines()
        .filter_map(|l| {
            let v: Vec<f64> = l.split_whitespace().filter_map(|x| x.parse().ok()).collect();
            (v.len() == 3).then(|| DVec3::new(v[0], v[1], v[2]))
        })
        .collect();
    let surface = Surface::load_from_file(&mesh_path)?;

    // The first query of a fresh surface against the tree build alone.
    let (mut first, mut tree) = (Vec::new(), Vec::new());
    for _ in 0..3 {
        let fresh = Surface::from_mesh(String::new(), surface.mesh().clone())?;
        tree.push(
            seconds(|| surface::bvh::Bvh::new(surface.mesh()).map_or(0.0, |b| b.facet_count() as f64)).0,
        );
        first.push(seconds(|| fresh.distance(points[0]).unwrap_or(0.0)).0);
    }
    println!(
        "first unsigned query {:.3} s, tree build {:.3} s",
        median(first),
        median(tree)
    );

    let options = SignOptions::AUTO.with_method(surface.sign_method(SignOptions::AUTO.method));
    let sdf = SignedDistance::new(surface.mesh(), &options)?;
    let winding = WindingNumbers::new(surface.mesh())?;
    surface.prepare(&surface::Prepare::SIGNED.and(&surface::Prepare::WINDING));
    let single = &points[..points.len().min(20_000)];
    type Pair<'a> = (&'a str, Box<dyn Fn() -> f64 + 'a>, Box<dyn Fn() -> f64 + 'a>);
    let pairs: Vec<Pair> = vec![
        (
            "signed, one by one",
            Box::new(|| {
                single
                    .iter()
                    .map(|&p| sdf.signed_closest_point(p).map_or(0.0, |s| s.signed_distance))
                    .sum()
            }),
            Box::new(|| {
                single
                    .iter()
                    .map(|&p| surface.signed_distance(p).unwrap_or(0.0))
                    .sum()
            }),
        ),
        (
            "signed, batch",
            Box::new(|| {
                let mut out = vec![None; points.len()];
                sdf.signed_closest_points(&points, &mut out)
                    .map_or(0.0, |()| out.len() as f64)
            }),
            Box::new(|| {
                surface
                    .signed_distances(&points, &SignOptions::AUTO)
                    .map_or(0.0, |d| d.len() as f64)
            }),
        ),
        (
            "winding, one by one",
            Box::new(|| {
                single
                    .iter()
                    .map(|&p| winding.winding_number(p, WindingAccuracy::FAST))
                    .sum()
            }),
            Box::new(|| single.iter().map(|&p| surface.winding_number(p)).sum()),
        ),
        (
            "winding, batch",
            Box::new(|| {
                let mut out = vec![0.0; points.len()];
                winding
                    .winding_numbers(&points, WindingAccuracy::FAST, &mut out)
                    .map_or(0.0, |()| out.len() as f64)
            }),
            Box::new(|| surface.winding_numbers(&points, WindingAccuracy::FAST).len() as f64),
        ),
    ];
    for (name, engine, facade) in &pairs {
        let (mut e, mut f, mut ratio) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..rounds {
            let (te, ce) = seconds(engine);
            let (tf, cf) = seconds(facade);
            assert_eq!(ce.to_bits(), cf.to_bits(), "{name}: the two sides disagree");
            e.push(te);
            f.push(tf);
            ratio.push(tf / te);
        }
        println!(
            "{name}: engine {:.1} ms, facade {:.1} ms, facade / engine {:.3} (median of {rounds} rounds)",
            median(e) * 1e3,
            median(f) * 1e3,
            median(ratio)
        );
    }

    // Smoothing set-up: the first on a fresh surface, the second after a run.
    let (method, smooth) = (Method::default(), SmoothOptions::NONE);
    let (mut firsts, mut seconds_) = (Vec::new(), Vec::new());
    for _ in 0..3 {
        let mut s = Surface::from_mesh(String::new(), surface.mesh().clone())?;
        let t = Instant::now();
        s.prepare_smoothing(&method, &smooth)?;
        firsts.push(t.elapsed().as_secs_f64());
        s.smooth(&method, &smooth)?;
        let t = Instant::now();
        s.prepare_smoothing(&method, &smooth)?;
        seconds_.push(t.elapsed().as_secs_f64());
    }
    let (a, b) = (median(firsts), median(seconds_));
    println!(
        "smoothing set-up: first {:.1} ms, second {:.2} ms ({:.1}%)",
        a * 1e3,
        b * 1e3,
        100.0 * b / a
    );
    Ok(())
}
