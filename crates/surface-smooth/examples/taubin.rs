//! Taubin smoothing of positions and facets the caller already has, with
//! surface-core and surface-smooth alone:
//! `cargo run --release -p surface-smooth --example taubin`.
//!
//! The surface is a unit icosphere whose vertices were pushed in or out by
//! a deterministic pseudo-random amount; smoothing should bring them back
//! towards the sphere.

use std::collections::HashMap;

use surface_core::Mesh;
use surface_core::glam::DVec3;
use surface_smooth::{Method, SmoothOptions, Smoother, Taubin};

/// Subdivisions of the icosahedron: 10 · 4⁵ + 2 = 10,242 vertices.
const LEVELS: u32 = 5;
/// The largest radial displacement, as a fraction of the radius.
const NOISE: f64 = 0.01;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (sphere, facets) = icosphere(LEVELS);
    let noisy: Vec<DVec3> = sphere
        .iter()
        .enumerate()
        .map(|(i, &p)| p * (1.0 + NOISE * noise(i as u64)))
        .collect();
    let mesh = Mesh::from_indexed(noisy, facets)?;
    let topology = mesh.connectivity();
    println!(
        "icosphere of level {LEVELS}: {} vertices, {} facets, closed {}, oriented {}, volume {:.4} \
         (4π/3 = {:.4}), radial noise up to ±{NOISE}",
        mesh.positions().len(),
        mesh.facets().len(),
        topology.is_closed(),
        topology.is_oriented(),
        mesh.measures().volume,
        4.0 * std::f64::consts::PI / 3.0
    );

    // The smoother checks the options once and can then smooth any positions
    // of this mesh; here a copy of the noisy ones, in place.
    let smoother = Smoother::new(&mesh, &SmoothOptions::NONE)?;
    let taubin = Taubin::DEFAULT;
    let mut smoothed = mesh.positions().to_vec();
    let report = smoother.smooth(&Method::Taubin(taubin), &mut smoothed)?;
    println!("{taubin:?}\n{report:?}");

    let (before, after) = (radial_rms(mesh.positions()), radial_rms(&smoothed));
    println!("RMS distance to the unit sphere: {before:.6} before, {after:.6} after");
    if after >= before {
        return Err("smoothing did not bring the vertices closer to the sphere".into());
    }
    Ok(())
}

/// The root mean square of `|p| − 1` over `points`.
fn radial_rms(points: &[DVec3]) -> f64 {
    let sum: f64 = points.iter().map(|p| (p.length() - 1.0).powi(2)).sum();
    (sum / points.len() as f64).sqrt()
}

/// A number in `[-1, 1]` that looks random and depends on `i` alone: a few
/// rounds of xor-shift and multiply by an odd constant.
fn noise(i: u64) -> f64 {
    let mut x = i.wrapping_add(1).wrapping_mul(0xa076_1d64_78bd_642f);
    for _ in 0..3 {
        x ^= x >> 29;
        x = x.wrapping_mul(0xe703_7ed1_a0b4_28db);
    }
    x ^= x >> 32;
    // The top 53 bits as a fraction in [0, 1), then mapped onto [-1, 1].
    (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

/// A unit icosahedron split `levels` times, each triangle into four, with the
/// new vertices pushed onto the sphere; facets face outward.
fn icosphere(levels: u32) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut points: Vec<DVec3> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .into_iter()
    .map(|p| DVec3::from_array(p).normalize())
    .collect();
    let mut facets: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        // Each edge's midpoint is made once and shared by its two facets.
        let mut midpoints: HashMap<(u32, u32), u32> = HashMap::new();
        let mut midpoint = |a: u32, b: u32, points: &mut Vec<DVec3>| {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                points.push((points[a as usize] + points[b as usize]).normalize());
                (points.len() - 1) as u32
            })
        };
        facets = facets
            .iter()
            .flat_map(|&[a, b, c]| {
                let ab = midpoint(a, b, &mut points);
                let bc = midpoint(b, c, &mut points);
                let ca = midpoint(c, a, &mut points);
                [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
            })
            .collect();
    }
    (points, facets)
}
