//! Scratch runner: remesh and decimate a file, print the reports.
use surface_core::{Mesh, ReadOptions, WeldOptions, read_stl};
use surface_remesh::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = &args[1];
    let angle: Option<f64> = args.get(2).and_then(|a| a.parse().ok()).or(Some(45.0));
    let steps: usize = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(3);
    let stl = read_stl(path, ReadOptions::STRICT).unwrap();
    let mesh = Mesh::from_stl(&stl, &WeldOptions::EXACT).unwrap();
    let mut o = RemeshOptions::MEAN_EDGE;
    o.features.angle_degrees = angle;
    o.relaxation_steps = steps;
    if std::env::var_os("NO_GRADE").is_some() {
        o.grading = None;
    }
    if let Some(g) = std::env::var("GRADE").ok().and_then(|g| g.parse().ok()) {
        o.grading = Some(g);
    }
    o.features.cone_degrees = args.get(6).and_then(|a| a.parse().ok()).or(Some(45.0));
    if let Some(d) = args.get(5).and_then(|a| a.parse::<f64>().ok()) {
        o.limits.max_deviation = d;
    }
    let t = std::time::Instant::now();
    match remesh(&mesh, &o, &mut |_, _| {}) {
        Ok(r) => {
            let q = r.report.quality;
            hist(&r.mesh, r.report.target_length);
            println!(
                "remesh {:?} facets {} feat {} corners {} band {:.4} ge30 {:.4} minang {:.2} H {:.5} closed {}",
                t.elapsed(),
                r.report.facets_after,
                r.report.feature_edges,
                r.report.corners,
                q.edges_in_band.unwrap(),
                q.min_angle_at_least_30,
                q.min_angle_degrees,
                r.report.hausdorff_relative,
                r.mesh.connectivity().is_closed()
            );
            if let Some(out) = args.get(4).filter(|a| a.ends_with(".stl")) {
                surface_core::write_pool(out, "remeshed", r.mesh.pool(), surface_core::StlFormat::Binary)
                    .unwrap();
            }
        }
        Err(e) => println!("remesh error {e}"),
    }
    let t = std::time::Instant::now();
    let mut dopt = DecimateOptions::to(DecimateTarget::Ratio(0.1));
    if let Some(q) = std::env::var("QFLOOR").ok().and_then(|g| g.parse().ok()) {
        dopt.limits.min_quality = q;
    }
    if let Some(q) = std::env::var("TURN").ok().and_then(|g| g.parse::<f64>().ok()) {
        dopt.limits.max_normal_turn = q.to_radians();
    }
    match decimate(&mesh, &dopt, &mut |_, _| {}) {
        Ok(d) => println!(
            "decimate {:?} facets {} H {:.5} ge30 {:.3} stop {:?}",
            t.elapsed(),
            d.report.facets_after,
            d.report.hausdorff_relative,
            d.report.quality.min_angle_at_least_30,
            d.report.stop
        ),
        Err(e) => println!("decimate error {e}"),
    }
}
#[allow(dead_code)]
fn hist(mesh: &Mesh, l: f64) {
    let p = mesh.positions();
    let mut b = [0usize; 8];
    let edges = mesh.connectivity().edges();
    for &[x, y] in edges {
        let r = p[x as usize].distance(p[y as usize]) / l;
        let i = if r < 0.5 {
            0
        } else if r < 0.8 {
            1
        } else if r < 1.0 {
            2
        } else if r < 1.2 {
            3
        } else if r <= 1.33 {
            4
        } else if r < 1.6 {
            5
        } else if r < 2.0 {
            6
        } else {
            7
        };
        b[i] += 1;
    }
    let n = edges.len() as f64;
    eprintln!(
        "<0.5 {:.3} <0.8 {:.3} <1 {:.3} <1.2 {:.3} <=1.33 {:.3} <1.6 {:.3} <2 {:.3} >2 {:.3}",
        b[0] as f64 / n,
        b[1] as f64 / n,
        b[2] as f64 / n,
        b[3] as f64 / n,
        b[4] as f64 / n,
        b[5] as f64 / n,
        b[6] as f64 / n,
        b[7] as f64 / n
    );
}
